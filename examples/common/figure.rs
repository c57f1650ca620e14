//! The built-in figure pair of the matcher's examples, at the vertex count of the first
//! command-line argument (default 2000).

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
