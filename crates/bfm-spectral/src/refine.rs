//! Final refinement of the converged Ritz vectors: one step of shift-inverted subspace
//! iteration followed by Rayleigh–Ritz with the original matrices.

use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, Par};
use ndarray::Array2;
use ndarray_linalg::{EighInto, UPLO};

use crate::error::SpectralError;
use crate::shift_invert::ShiftInvert;

/// Columns per block of the in-place passes (solves and sparse products).
const COLS: usize = 16;

/// With `Φ = basis[:, ..k]`: `X = OP Φ`, then the Rayleigh–Ritz pairs of `W φ = λ M φ` on
/// span X: solves `(XᵀWX) q = λ (XᵀMX) q` and returns `(λ ascending, X Q)` (M-orthonormal).
///
/// The Krylov basis carries rounding noise in every direction, including the high-frequency
/// ones that W amplifies by up to `λ_max / λ` in the residual; one application of OP damps
/// it by `(λ − σ)/(λ_max − σ)` and sharpens the unconverged remainder, at the cost of one
/// k-column solve and three `n × k × k` products. X overwrites `basis[:, ..k]`; the only
/// other n-sized storage is an n × 16 buffer and the returned vectors.
pub(crate) fn refine(
    op: &ShiftInvert<'_>,
    basis: &mut Mat<f64>,
    k: usize,
    par: Par,
) -> Result<(Vec<f64>, Array2<f64>), SpectralError> {
    let n = basis.nrows();
    let mut block = Mat::<f64>::zeros(n, COLS.min(k));
    for c0 in (0..k).step_by(COLS) {
        let w = COLS.min(k - c0);
        op.apply(basis, c0..c0 + w, block.as_mut().subcols_mut(0, w));
        basis
            .as_mut()
            .subcols_mut(c0, w)
            .copy_from(block.as_ref().subcols(0, w));
    }
    let mut projected_w = Mat::<f64>::zeros(k, k);
    let mut projected_m = Mat::<f64>::zeros(k, k);
    for c0 in (0..k).step_by(COLS) {
        let w = COLS.min(k - c0);
        let x = basis.as_ref().subcols(0, k);
        op.stiffness_apply(basis, c0..c0 + w, block.as_mut().subcols_mut(0, w));
        matmul(
            projected_w.as_mut().subcols_mut(c0, w),
            Accum::Replace,
            x.transpose(),
            block.as_ref().subcols(0, w),
            1.0,
            par,
        );
        for c in 0..w {
            op.mass()
                .apply(basis.col_as_slice(c0 + c), block.col_as_slice_mut(c));
        }
        matmul(
            projected_m.as_mut().subcols_mut(c0, w),
            Accum::Replace,
            x.transpose(),
            block.as_ref().subcols(0, w),
            1.0,
            par,
        );
    }
    let symmetric =
        |a: &Mat<f64>| Array2::from_shape_fn((k, k), |(r, c)| 0.5 * (a[(r, c)] + a[(c, r)]));
    let (values, (q, _)) = (symmetric(&projected_w), symmetric(&projected_m))
        .eigh_into(UPLO::Upper)
        .map_err(|e| SpectralError::Dense(format!("final Rayleigh–Ritz: {e}")))?;
    let q = Mat::<f64>::from_fn(k, k, |r, c| q[[r, c]]);
    // X Q by row blocks, straight into the (row-major) output.
    const ROWS: usize = 2048;
    let mut vectors = Array2::<f64>::zeros((n, k));
    let mut rows_buffer = Mat::<f64>::zeros(ROWS.min(n), k);
    for r0 in (0..n).step_by(ROWS) {
        let rows = ROWS.min(n - r0);
        matmul(
            rows_buffer.as_mut().subrows_mut(0, rows),
            Accum::Replace,
            basis.as_ref().submatrix(r0, 0, rows, k),
            q.as_ref(),
            1.0,
            par,
        );
        for r in 0..rows {
            for c in 0..k {
                vectors[[r0 + r, c]] = rows_buffer[(r, c)];
            }
        }
    }
    Ok((values.to_vec(), vectors))
}
