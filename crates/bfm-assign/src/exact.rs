//! Exact linear assignment on the embedding distances.

use ndarray::{s, Array1, ArrayView2, Axis};
use rayon::prelude::*;

use crate::error::AssignError;
use crate::lsap::assign_rows;
use crate::recovery::{target_embedding, PointMapRecovery};
use crate::search::{nearest_rows, Search};

/// Default bound on the dense cost matrix: 64·10⁶ entries (512 MB of `f64`, e.g. 8000 × 8000;
/// the benchmark shapes have 5000–5002 vertices).
pub const DEFAULT_MAX_ENTRIES: usize = 64_000_000;

/// The injective point map minimizing `Σ_i ‖Φ_M[T(i)] − (Φ_N C)[i]‖²` over a dense cost
/// matrix (linear assignment by shortest augmenting paths).
///
/// Equal vertex counts give a bijection. With `n_N < n_M` every vertex of N gets a
/// distinct vertex of M. With `n_N > n_M` the assignment matches every vertex of M to a
/// distinct vertex of N ([`ExactAssignment::assign`] returns that partial map); the
/// [`PointMapRecovery`] impl completes it by sending the unmatched vertices of N to their
/// nearest neighbour. Above [`ExactAssignment::max_entries`] cost entries it fails with
/// [`AssignError::TooLarge`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ExactAssignment {
    /// Largest dense cost matrix allowed (entries).
    pub max_entries: usize,
}

impl Default for ExactAssignment {
    fn default() -> Self {
        Self {
            max_entries: DEFAULT_MAX_ENTRIES,
        }
    }
}

impl ExactAssignment {
    /// The one-to-one (partial when `n_N > n_M`) map: `Some(v)` for every matched vertex of N.
    pub fn assign(
        &self,
        phi_m: ArrayView2<'_, f64>,
        phi_n: ArrayView2<'_, f64>,
        c: ArrayView2<'_, f64>,
    ) -> Result<Vec<Option<usize>>, AssignError> {
        let targets = target_embedding(phi_m, phi_n, c)?;
        let (n_n, n_m) = (phi_n.nrows(), targets.nrows());
        let entries = n_n.saturating_mul(n_m);
        if entries > self.max_entries {
            return Err(AssignError::TooLarge {
                rows: n_n,
                cols: n_m,
                entries,
                limit: self.max_entries,
            });
        }
        // Rows are the smaller side.
        let (rows, cols) = if n_n <= n_m {
            (phi_n, targets.view())
        } else {
            (targets.view(), phi_n)
        };
        let cost = squared_distances(rows, cols);
        let matched = assign_rows(&cost, rows.nrows(), cols.nrows());
        if n_n <= n_m {
            Ok(matched.into_iter().map(Some).collect())
        } else {
            let mut t = vec![None; n_n];
            for (v, &i) in matched.iter().enumerate() {
                t[i] = Some(v);
            }
            Ok(t)
        }
    }
}

impl PointMapRecovery for ExactAssignment {
    fn name(&self) -> &'static str {
        "exact"
    }

    fn recover(
        &self,
        phi_m: ArrayView2<'_, f64>,
        phi_n: ArrayView2<'_, f64>,
        c: ArrayView2<'_, f64>,
    ) -> Result<Vec<usize>, AssignError> {
        let partial = self.assign(phi_m, phi_n, c)?;
        if partial.iter().all(Option::is_some) {
            return Ok(partial.into_iter().flatten().collect());
        }
        let targets = target_embedding(phi_m, phi_n, c)?;
        let nearest = nearest_rows(targets.view(), phi_n, Search::Auto);
        Ok(partial
            .into_iter()
            .zip(nearest)
            .map(|(p, nn)| p.unwrap_or(nn))
            .collect())
    }
}

/// Row-major `‖a_i − b_j‖²` (`a.nrows() × b.nrows()`), clamped at 0, by blocked products.
fn squared_distances(a: ArrayView2<'_, f64>, b: ArrayView2<'_, f64>) -> Vec<f64> {
    let norms_b: Array1<f64> = b.outer_iter().map(|r| r.dot(&r)).collect();
    let cols = b.nrows();
    let mut cost = vec![0.0; a.nrows() * cols];
    const BLOCK: usize = 128;
    cost.par_chunks_mut(BLOCK * cols)
        .enumerate()
        .for_each(|(k, chunk)| {
            let start = k * BLOCK;
            let block = a.slice(s![start..start + chunk.len() / cols, ..]);
            let products = block.dot(&b.t());
            for ((row, p), dst) in block
                .outer_iter()
                .zip(products.axis_iter(Axis(0)))
                .zip(chunk.chunks_mut(cols))
            {
                let na = row.dot(&row);
                for ((d, &pq), &nb) in dst.iter_mut().zip(p.iter()).zip(&norms_b) {
                    *d = (na + nb - 2.0 * pq).max(0.0);
                }
            }
        });
    cost
}
