//! A point-map recovery of one's own, plugged into the end-to-end matcher.
//!
//! ```sh
//! cargo run --release --example custom_recovery [-- VERTICES]
//! ```
//!
//! `Csls` is the nearest neighbour with the hubness correction of cross-domain similarity
//! local scaling (CSLS, Lample, Conneau, Denoyer, Ranzato, Jégou, "Word translation
//! without parallel data", ICLR 2018), written for squared Euclidean distances: vertex `i`
//! of N goes to the vertex `v` of M minimizing `‖y_v − x_i‖² − ρ(v) / 2`, where `y_v` is
//! row `v` of the target embedding `Φ_M Cᵀ`, `x_i` row `i` of `Φ_N` and `ρ(v)` the mean
//! squared distance from `y_v` to its `neighbors` nearest queries. A target that is near
//! many queries at once (a hub, the cause of many-to-one maps) has a small `ρ` and is
//! penalized against the others; for unit vectors this is CSLS's
//! `2 cos(x, y) − r(x) − r(y)` up to terms that do not change the argmin.
//!
//! The matcher is built with `Matcher::builder().recovery(Csls { .. })`: the recovery
//! gives the initial map of the chosen start, the screened maps of the start search and
//! the final map after ZoomOut. The example matches the built-in figure pair with it and
//! with the default (nearest neighbour) and prints both errors against the built-in
//! ground truth and how many vertices of A share their image.

use bfm_assign::ndarray::{s, Array1, Array2, ArrayView2, Axis};
use bfm_assign::{target_embedding, AssignError, PointMap, PointMapRecovery};
use bfm_pipeline::{MatchOptions, MatchResult, Matcher, Silent};
use rayon::prelude::*;

#[path = "common/figure.rs"]
mod figure;

/// Query rows per block of the brute-force distance products.
const BLOCK: usize = 256;

/// Nearest neighbour with the CSLS hubness correction (module documentation).
struct Csls {
    /// How many nearest queries define a target's neighbourhood distance `ρ`.
    neighbors: usize,
}

impl PointMapRecovery for Csls {
    fn name(&self) -> &'static str {
        "csls"
    }

    fn recover(
        &self,
        phi_m: ArrayView2<'_, f64>,
        phi_n: ArrayView2<'_, f64>,
        c: ArrayView2<'_, f64>,
    ) -> Result<PointMap, AssignError> {
        // The same checks and the same embedding as the built-in methods.
        let targets = target_embedding(phi_m, phi_n, c)?;
        let k = self.neighbors.clamp(1, phi_n.nrows());
        // ρ(v): the mean of the k smallest squared distances from target v to the queries.
        let rho: Vec<f64> = blocked_rows(targets.view(), phi_n, |row| {
            let mut row = row.to_vec();
            row.select_nth_unstable_by(k - 1, f64::total_cmp);
            row[..k].iter().sum::<f64>() / k as f64
        });
        let rho = Array1::from(rho);
        let t = blocked_rows(phi_n, targets.view(), |row| {
            let adjusted = row.iter().zip(&rho).map(|(&d, &r)| d - 0.5 * r);
            adjusted
                .enumerate()
                .min_by(|x, y| x.1.total_cmp(&y.1))
                .map_or(0, |(v, _)| v)
        });
        // One vertex of M per vertex of N, checked against M once.
        Ok(PointMap::from_indices(t, phi_m.nrows())?)
    }
}

/// For each row `x` of `rows`, `reduce` of its squared distances to every row of `others`
/// (`‖x‖² + ‖y‖² − 2 x·y`, by blocks of matrix products, the blocks in parallel).
fn blocked_rows<T: Send>(
    rows: ArrayView2<'_, f64>,
    others: ArrayView2<'_, f64>,
    reduce: impl Fn(&[f64]) -> T + Sync,
) -> Vec<T> {
    let norms = |m: ArrayView2<'_, f64>| m.map_axis(Axis(1), |r| r.dot(&r));
    let (row_norms, other_norms) = (norms(rows), norms(others));
    let starts: Vec<usize> = (0..rows.nrows()).step_by(BLOCK).collect();
    starts
        .into_par_iter()
        .flat_map_iter(|start| {
            let end = (start + BLOCK).min(rows.nrows());
            let mut d: Array2<f64> = rows.slice(s![start..end, ..]).dot(&others.t());
            for (i, mut row) in d.outer_iter_mut().enumerate() {
                let norm = row_norms[start + i];
                row.zip_mut_with(&other_norms, |x, &y| *x = (norm + y - 2.0 * *x).max(0.0));
            }
            d.outer_iter()
                .map(|row| reduce(row.as_slice().expect("a standard-layout row")))
                .collect::<Vec<_>>()
        })
        .collect()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (pair, scorer) = figure::scored_figure_pair("")?;
    let (a, b) = (pair.a.mesh(), pair.b.mesh());
    let options = MatchOptions::default();
    let report = |name: &str, result: &MatchResult| -> Result<(), Box<dyn std::error::Error>> {
        let error = scorer.mean_error(&result.map, name)?;
        let initial = scorer.mean_error(&result.initial_map, name)?;
        println!(
            "{name:<28} initial {initial:.4}  final {error:.4}  many-to-one {:>5} of {}",
            result.map.many_to_one(),
            result.map.len()
        );
        Ok(())
    };
    let default = Matcher::from(options.clone()).match_shapes(a, b, &mut Silent)?;
    report("nearest neighbour (default)", &default)?;
    let csls = Matcher::builder()
        .options(options)
        .recovery(Csls { neighbors: 10 })
        .build();
    let custom = csls.match_shapes(a, b, &mut Silent)?;
    report("csls (this example)", &custom)?;
    Ok(())
}
