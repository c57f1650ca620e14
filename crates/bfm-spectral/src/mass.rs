//! Products with the mass matrix on dense blocks of functions.

use bfm_laplace::Mass;
use ndarray::{Array2, ArrayView2};

/// `M F` for an `n × d` block of functions `F` (rows = vertices).
pub(crate) fn mass_times(mass: &Mass, f: ArrayView2<'_, f64>) -> Array2<f64> {
    match mass {
        Mass::Diagonal(d) => {
            let mut out = f.to_owned();
            for (mut row, &di) in out.rows_mut().into_iter().zip(d) {
                row *= di;
            }
            out
        }
        Mass::Sparse(m) => {
            let mut out = Array2::zeros(f.raw_dim());
            for (i, row) in m.row_iter().enumerate() {
                let mut dst = out.row_mut(i);
                for (&j, &v) in row.col_indices().iter().zip(row.values()) {
                    dst.scaled_add(v, &f.row(j));
                }
            }
            out
        }
    }
}

/// Sum of the diagonal of the mass (its total area for a lumped mass).
pub(crate) fn mass_trace(mass: &Mass) -> f64 {
    match mass {
        Mass::Diagonal(d) => d.iter().sum(),
        Mass::Sparse(m) => m
            .triplet_iter()
            .filter(|(i, j, _)| i == j)
            .map(|(_, _, v)| v)
            .sum(),
    }
}
