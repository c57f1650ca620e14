//! The built-in figure pair of the matcher's examples, at the vertex count of the first
//! command-line argument (default 2000), and its scorer against the built-in ground truth.

use bfm_eval::TruthScorer;
use bfm_shapes::PosePair;

/// The built-in pose pair at `VERTICES` (the first argument) vertices per shape.
pub fn figure_pair_from_args() -> Result<PosePair, Box<dyn std::error::Error>> {
    let vertices: usize = match std::env::args().nth(1) {
        Some(arg) => arg
            .parse()
            .map_err(|_| format!("VERTICES: `{arg}` is not a count"))?,
        None => 2000,
    };
    Ok(bfm_shapes::pose_pair(vertices, 1)?)
}

/// [`figure_pair_from_args`] with the scorer of maps A → B against its ground truth, after
/// printing what the errors the example reports are (`detail`, e.g. `", k = 100"`, after
/// the vertex counts).
pub fn scored_figure_pair(
    detail: &str,
) -> Result<(PosePair, TruthScorer), Box<dyn std::error::Error>> {
    let pair = figure_pair_from_args()?;
    let (a, b) = (pair.a.mesh(), pair.b.mesh());
    let scorer = TruthScorer::new(a, b, &pair.a_to_b, 1)?;
    println!(
        "built-in figure pair: {} → {} vertices{detail}; mean geodesic error / √area(B) over {} points",
        a.n_vertices(),
        b.n_vertices(),
        scorer.n_points()
    );
    Ok((pair, scorer))
}
