//! The shift-inverted operator `OP = (W − σM)⁻¹ M` on blocks of vectors, and the residual
//! estimate of its Ritz pairs in terms of the original problem `W φ = λ M φ`.

use bfm_laplace::{LaplaceOperator, Mass};
use faer::reborrow::ReborrowMut;
use faer::{Mat, MatMut};

use crate::factor::ShiftedCholesky;

/// `OP x = (W − σM)⁻¹ M x`, with what is needed to measure residuals of `W φ = λ M φ`.
pub(crate) struct ShiftInvert<'a> {
    operator: &'a LaplaceOperator,
    sigma: f64,
    cholesky: &'a ShiftedCholesky,
    /// `diag(M)`: the weights of the residual norm `‖r‖_{D⁻¹}`.
    mass_diagonal: Vec<f64>,
}

impl<'a> ShiftInvert<'a> {
    /// The operator for `operator` with shift σ, whose `W − σM` `cholesky` has factored.
    pub(crate) fn new(
        operator: &'a LaplaceOperator,
        sigma: f64,
        cholesky: &'a ShiftedCholesky,
    ) -> Self {
        let mass_diagonal = match &operator.mass {
            Mass::Diagonal(d) => d.clone(),
            Mass::Sparse(m) => {
                let diag = m.diagonal_as_csr();
                let mut d = vec![0.0; m.nrows()];
                for (i, _, &v) in diag.triplet_iter() {
                    d[i] = v;
                }
                d
            }
        };
        Self {
            operator,
            sigma,
            cholesky,
            mass_diagonal,
        }
    }

    /// The mass M.
    pub(crate) fn mass(&self) -> &'a Mass {
        &self.operator.mass
    }

    /// `dst = OP · src[:, cols]` (`dst` has `cols.len()` columns).
    pub(crate) fn apply(
        &self,
        src: &Mat<f64>,
        cols: std::ops::Range<usize>,
        mut dst: MatMut<'_, f64>,
    ) {
        for (c, s) in cols.enumerate() {
            self.mass()
                .apply(src.col_as_slice(s), column_mut(dst.rb_mut(), c));
        }
        self.cholesky.solve_in_place(dst);
    }

    /// `dst = W · src[:, cols]` (`dst` has `cols.len()` columns).
    pub(crate) fn stiffness_apply(
        &self,
        src: &Mat<f64>,
        cols: std::ops::Range<usize>,
        mut dst: MatMut<'_, f64>,
    ) {
        for (c, s) in cols.enumerate() {
            let src = src.col_as_slice(s);
            for (dst, row) in column_mut(dst.rb_mut(), c)
                .iter_mut()
                .zip(self.operator.stiffness.row_iter())
            {
                *dst = row
                    .col_indices()
                    .iter()
                    .zip(row.values())
                    .map(|(&j, v)| v * src[j])
                    .sum();
            }
        }
    }

    /// The Gram matrix `Gᵀ D⁻¹ G` (b × b) of `G = (W − σM) F`, `F = src[:, cols]`.
    ///
    /// With the Krylov relation `OP V = V H + F R Eᵀ`, the Ritz pair `(θ, V y)` is the
    /// eigenpair `(λ, φ) = (σ + 1/θ, V y)` of the original problem with residual
    /// `W φ − λ M φ = −(W − σM) F s / θ`, `s = R y_last`. Relative to `(λ − σ) ‖φ‖_M = 1/θ`
    /// that is `‖G s‖_{D⁻¹} = √(sᵀ (Gᵀ D⁻¹ G) s)`, a scale-free measure that, unlike the
    /// residual of OP, does not hide the high-frequency error that W amplifies.
    pub(crate) fn residual_gram(&self, src: &Mat<f64>, cols: std::ops::Range<usize>) -> Mat<f64> {
        let n = src.nrows();
        let b = cols.len();
        let w = &self.operator.stiffness;
        let mut g = Mat::<f64>::zeros(n, b);
        let mut mf = vec![0.0; n];
        for (c, s) in cols.enumerate() {
            let f = src.col_as_slice(s);
            self.mass().apply(f, &mut mf);
            let dst = g.col_as_slice_mut(c);
            for (i, row) in w.row_iter().enumerate() {
                let wf: f64 = row
                    .col_indices()
                    .iter()
                    .zip(row.values())
                    .map(|(&j, v)| v * f[j])
                    .sum();
                dst[i] = wf - self.sigma * mf[i];
            }
        }
        Mat::from_fn(b, b, |r, c| {
            g.col_as_slice(r)
                .iter()
                .zip(g.col_as_slice(c))
                .zip(&self.mass_diagonal)
                .map(|((x, y), d)| x * y / d)
                .sum()
        })
    }
}

/// Column `c` of a column-major block as a slice.
pub(crate) fn column_mut(m: MatMut<'_, f64>, c: usize) -> &mut [f64] {
    m.col_mut(c)
        .try_as_col_major_mut()
        .expect("blocks are column-major")
        .as_slice_mut()
}
