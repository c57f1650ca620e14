//! The eigensolver plug-in trait and the input checks every solver shares.

use bfm_laplace::{LaplaceOperator, Mass};
use nalgebra_sparse::CsrMatrix;

use crate::basis::SpectralBasis;
use crate::error::SpectralError;

/// A solver for the `k` smallest eigenpairs of `W φ = λ M φ`.
pub trait Eigensolver {
    /// Computes the `k` smallest eigenpairs of `operator` (`1 ≤ k < n`).
    fn solve(&self, operator: &LaplaceOperator, k: usize) -> Result<SpectralBasis, SpectralError>;
}

/// Checks `k` and the operator: square finite symmetric W, finite symmetric positive mass of
/// matching size.
pub(crate) fn validate(operator: &LaplaceOperator, k: usize) -> Result<(), SpectralError> {
    let w = &operator.stiffness;
    let n = w.nrows();
    if w.ncols() != n {
        return Err(SpectralError::DimensionMismatch(format!(
            "stiffness is {}×{}, not square",
            n,
            w.ncols()
        )));
    }
    if operator.mass.len() != n {
        return Err(SpectralError::DimensionMismatch(format!(
            "mass has size {}, stiffness has {n} rows",
            operator.mass.len()
        )));
    }
    if k == 0 {
        return Err(SpectralError::ZeroK);
    }
    if k >= n {
        return Err(SpectralError::TooManyEigenpairs { k, n });
    }
    check_symmetric_finite(w, "stiffness matrix")?;
    match &operator.mass {
        Mass::Diagonal(d) => {
            for (index, &value) in d.iter().enumerate() {
                if !value.is_finite() {
                    return Err(SpectralError::NonFinite("mass"));
                }
                if value <= 0.0 {
                    return Err(SpectralError::NonPositiveMass { index, value });
                }
            }
        }
        Mass::Sparse(m) => check_symmetric_finite(m, "mass matrix")?,
    }
    Ok(())
}

/// Errors on a non-finite entry, or on an entry whose transpose differs by more than
/// `1e-12 · max|A|` (missing transposed entries count as 0).
fn check_symmetric_finite(a: &CsrMatrix<f64>, what: &'static str) -> Result<(), SpectralError> {
    let mut scale = 0.0f64;
    for &v in a.values() {
        if !v.is_finite() {
            return Err(SpectralError::NonFinite(what));
        }
        scale = scale.max(v.abs());
    }
    let tolerance = 1e-12 * scale;
    for (row, col, &value) in a.triplet_iter() {
        if col <= row {
            continue;
        }
        let transposed = a.get_entry(col, row).map_or(0.0, |e| e.into_value());
        if (value - transposed).abs() > tolerance {
            return Err(SpectralError::NotSymmetric {
                row,
                col,
                value,
                transposed,
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra_sparse::CooMatrix;

    fn csr(n: usize, entries: &[(usize, usize, f64)]) -> CsrMatrix<f64> {
        let mut coo = CooMatrix::new(n, n);
        for &(i, j, v) in entries {
            coo.push(i, j, v);
        }
        CsrMatrix::from(&coo)
    }

    fn op(w: CsrMatrix<f64>, mass: Mass) -> LaplaceOperator {
        LaplaceOperator { stiffness: w, mass }
    }

    #[test]
    fn rejects_bad_input() {
        let good = csr(3, &[(0, 0, 1.0), (0, 1, -1.0), (1, 0, -1.0), (1, 1, 1.0)]);
        assert_eq!(validate(&op(good.clone(), Mass::identity(3)), 2), Ok(()));
        assert_eq!(
            validate(&op(good.clone(), Mass::identity(3)), 0),
            Err(SpectralError::ZeroK)
        );
        assert_eq!(
            validate(&op(good.clone(), Mass::identity(3)), 3),
            Err(SpectralError::TooManyEigenpairs { k: 3, n: 3 })
        );
        assert!(matches!(
            validate(&op(good.clone(), Mass::identity(4)), 1),
            Err(SpectralError::DimensionMismatch(_))
        ));
        assert_eq!(
            validate(&op(good.clone(), Mass::Diagonal(vec![1.0, 0.0, 1.0])), 1),
            Err(SpectralError::NonPositiveMass {
                index: 1,
                value: 0.0
            })
        );
        assert_eq!(
            validate(&op(good, Mass::Diagonal(vec![1.0, f64::NAN, 1.0])), 1),
            Err(SpectralError::NonFinite("mass"))
        );
        let nan = csr(3, &[(0, 0, f64::NAN)]);
        assert_eq!(
            validate(&op(nan, Mass::identity(3)), 1),
            Err(SpectralError::NonFinite("stiffness matrix"))
        );
        let asym = csr(3, &[(0, 1, -1.0), (1, 0, -2.0)]);
        assert!(matches!(
            validate(&op(asym, Mass::identity(3)), 1),
            Err(SpectralError::NotSymmetric { row: 0, col: 1, .. })
        ));
    }
}
