//! Block Gram–Schmidt in the M-inner product and in-place basis rotation, done as dense
//! matrix products (faer GEMM).

use bfm_laplace::Mass;
use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatMut, MatRef, Par};

use crate::krylov_schur::SplitMix64;

/// M-norms of the columns of `z`; leaves `M z` in `mz`.
pub(crate) fn m_norms(mass: &Mass, z: &Mat<f64>, mz: &mut Mat<f64>) -> Vec<f64> {
    (0..z.ncols())
        .map(|c| {
            mass.apply(z.col_as_slice(c), mz.col_as_slice_mut(c));
            dot(z.col_as_slice(c), mz.col_as_slice(c)).max(0.0).sqrt()
        })
        .collect()
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Removes from the columns of `z` their M-projection onto the M-orthonormal `basis`.
/// Returns the accumulated coefficients `basisᵀ M z₀` and the number of passes; leaves
/// `M z` in `mz`.
///
/// The first pass only uses `basis[:, local..]`, the columns the new block couples to in
/// exact arithmetic (the previous block and itself, or after a restart the kept Ritz
/// vectors). Then classical Gram–Schmidt passes over the whole basis follow, repeated while
/// a pass shrinks a column below 1/√2 of its norm (DGKS), at most two. The basis is the
/// large operand (n × j against n × b), so the cost is streaming it: usually one full pass,
/// i.e. two reads of the basis per step instead of four for two full passes.
pub(crate) fn project_out(
    mass: &Mass,
    basis: MatRef<'_, f64>,
    local: usize,
    z: &mut Mat<f64>,
    mz: &mut Mat<f64>,
    par: Par,
) -> (Mat<f64>, usize) {
    let (j, b) = (basis.ncols(), z.ncols());
    let mut total = Mat::<f64>::zeros(j, b);
    m_norms(mass, z, mz);
    project_pass(
        basis.subcols(local, j - local),
        z,
        mz,
        total.as_mut().subrows_mut(local, j - local),
        par,
    );
    let mut before = m_norms(mass, z, mz);
    let mut passes = 1;
    while passes < 3 {
        passes += 1;
        project_pass(basis, z, mz, total.as_mut(), par);
        let after = m_norms(mass, z, mz);
        let enough = after
            .iter()
            .zip(&before)
            .all(|(a, b)| *a >= std::f64::consts::FRAC_1_SQRT_2 * b);
        if enough {
            break;
        }
        before = after;
    }
    (total, passes)
}

/// One classical Gram–Schmidt pass: `c = basisᵀ (M z)`, `z −= basis c`, `total += c`.
fn project_pass(
    basis: MatRef<'_, f64>,
    z: &mut Mat<f64>,
    mz: &Mat<f64>,
    mut total: MatMut<'_, f64>,
    par: Par,
) {
    let mut coeffs = Mat::<f64>::zeros(basis.ncols(), z.ncols());
    matmul(
        coeffs.as_mut(),
        Accum::Replace,
        basis.transpose(),
        mz.as_ref(),
        1.0,
        par,
    );
    matmul(z.as_mut(), Accum::Add, basis, coeffs.as_ref(), -1.0, par);
    total += &coeffs;
}

/// M-orthonormalizes the block `z` (already M-orthogonal to `v[:, ..start]`) column by column, writes it to `v[:, start..start + b]` and returns the triangular
/// factor R with `z = Q R`. A column that vanishes (below `1e-14 ·` its norm `scale` before
/// projection: the Krylov space became invariant) is replaced by a random vector orthogonal
/// to everything, with a zero column in R.
pub(crate) fn orthonormalize_block(
    mass: &Mass,
    v: &mut Mat<f64>,
    start: usize,
    z: &Mat<f64>,
    scale: &[f64],
    rng: &mut SplitMix64,
    par: Par,
) -> Mat<f64> {
    let b = z.ncols();
    let n = z.nrows();
    let mut r = Mat::<f64>::zeros(b, b);
    let mut one = Mat::<f64>::zeros(n, 1);
    let mut m_one = Mat::<f64>::zeros(n, 1);
    for c in 0..b {
        one.col_as_slice_mut(0).copy_from_slice(z.col_as_slice(c));
        let mut norm = intra_block_gram_schmidt(mass, v, start, c, &mut one, &mut m_one, |i, x| {
            r[(i, c)] += x
        });
        if norm <= 1e-14 * scale[c] || norm == 0.0 {
            // Deflation: continue with a fresh direction.
            loop {
                one.col_as_slice_mut(0)
                    .iter_mut()
                    .for_each(|x| *x = rng.next_signed());
                project_out(
                    mass,
                    v.as_ref().subcols(0, start),
                    0,
                    &mut one,
                    &mut m_one,
                    par,
                );
                norm = intra_block_gram_schmidt(mass, v, start, c, &mut one, &mut m_one, |_, _| ());
                if norm > 0.0 {
                    break;
                }
            }
            r[(c, c)] = 0.0;
        } else {
            r[(c, c)] = norm;
        }
        let dst = v.col_as_slice_mut(start + c);
        for (d, x) in dst.iter_mut().zip(one.col_as_slice(0)) {
            *d = x / norm;
        }
    }
    r
}

/// Two passes of modified Gram–Schmidt of `x` against `v[:, start..start + c]` in the M-inner
/// product, reporting each coefficient; returns the M-norm of the result (`M x` left in `mx`).
fn intra_block_gram_schmidt(
    mass: &Mass,
    v: &Mat<f64>,
    start: usize,
    c: usize,
    x: &mut Mat<f64>,
    mx: &mut Mat<f64>,
    mut report: impl FnMut(usize, f64),
) -> f64 {
    for _ in 0..2 {
        for i in 0..c {
            mass.apply(x.col_as_slice(0), mx.col_as_slice_mut(0));
            let q = v.col_as_slice(start + i);
            let coef = dot(q, mx.col_as_slice(0));
            for (xi, qi) in x.col_as_slice_mut(0).iter_mut().zip(q) {
                *xi -= coef * qi;
            }
            report(i, coef);
        }
    }
    m_norms(mass, x, mx)[0]
}

/// `v[:, l..l + p] ← v[:, l..j] · y` (y is (j − l) × p, p ≤ j − l), in place by row blocks so
/// only a small buffer is needed.
pub(crate) fn rotate_in_place(
    v: &mut Mat<f64>,
    cols: std::ops::Range<usize>,
    y: MatRef<'_, f64>,
    par: Par,
) {
    const ROWS: usize = 2048;
    let (n, p) = (v.nrows(), y.ncols());
    let mut tmp = Mat::<f64>::zeros(ROWS.min(n), p);
    for r0 in (0..n).step_by(ROWS) {
        let rows = ROWS.min(n - r0);
        let mut t: MatMut<'_, f64> = tmp.as_mut().submatrix_mut(0, 0, rows, p);
        matmul(
            t.as_mut(),
            Accum::Replace,
            v.as_ref().submatrix(r0, cols.start, rows, cols.len()),
            y,
            1.0,
            par,
        );
        v.as_mut()
            .submatrix_mut(r0, cols.start, rows, p)
            .copy_from(t.as_ref());
    }
}
