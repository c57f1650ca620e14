//! The shifted operator `W − σM` and its sparse Cholesky factorization (faer, AMD ordering,
//! supernodal or simplicial as faer decides by the fill).

use std::cell::RefCell;

use bfm_laplace::{LaplaceOperator, Mass};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, LltRef, SymbolicCholesky,
    SymbolicCholeskyRaw, SymmetricOrdering,
};
use faer::sparse::{SparseColMat, SymbolicSparseColMat};
use faer::{Conj, MatMut, Par, Side};

use crate::error::SpectralError;

/// A Cholesky factorization `L Lᵀ = P (W − σM) Pᵀ` ready for repeated block solves.
///
/// Built on faer's low-level API so that the parallelism is chosen by the caller (faer's
/// high-level `Llt` always uses the process-global setting) and the solve workspace is
/// allocated once, not per solve.
pub(crate) struct ShiftedCholesky {
    symbolic: SymbolicCholesky<usize>,
    values: Vec<f64>,
    par: Par,
    /// Solve workspace, sized for `workspace_cols` right-hand sides.
    workspace: RefCell<(usize, MemBuffer)>,
}

impl ShiftedCholesky {
    /// Factors `W − σM` with parallelism `par`. Fails when it is not positive definite.
    pub(crate) fn new(
        operator: &LaplaceOperator,
        sigma: f64,
        par: Par,
    ) -> Result<Self, SpectralError> {
        let upper = shifted_upper(operator, sigma);
        let symbolic = factorize_symbolic_cholesky(
            upper.symbolic(),
            Side::Upper,
            SymmetricOrdering::Amd,
            CholeskySymbolicParams::default(),
        )
        .map_err(|e| SpectralError::Factorization(format!("symbolic analysis: {e:?}")))?;
        let mut values = vec![0.0; symbolic.len_val()];
        let mut scratch = MemBuffer::try_new(
            symbolic.factorize_numeric_llt_scratch::<f64>(par, Default::default()),
        )
        .map_err(|e| SpectralError::Factorization(format!("workspace: {e:?}")))?;
        symbolic
            .factorize_numeric_llt(
                &mut values,
                upper.as_ref(),
                Side::Upper,
                LltRegularization::default(),
                par,
                MemStack::new(&mut scratch),
                Default::default(),
            )
            .map_err(|e| {
                SpectralError::Factorization(format!(
                    "W − σM with σ = {sigma:e} is not positive definite ({e}): W must be \
                     positive semi-definite and σ below its spectrum"
                ))
            })?;
        Ok(Self {
            symbolic,
            values,
            par,
            workspace: RefCell::new((0, MemBuffer::new(faer::dyn_stack::StackReq::EMPTY))),
        })
    }

    /// Whether faer chose the supernodal (rather than simplicial) factorization.
    pub(crate) fn is_supernodal(&self) -> bool {
        matches!(self.symbolic.raw(), SymbolicCholeskyRaw::Supernodal(_))
    }

    /// Number of stored values of the factor L.
    pub(crate) fn factor_len(&self) -> usize {
        self.values.len()
    }

    /// Overwrites every column `b` of `rhs` with `(W − σM)⁻¹ b`.
    pub(crate) fn solve_in_place(&self, rhs: MatMut<'_, f64>) {
        let mut workspace = self.workspace.borrow_mut();
        let (cols, buffer) = &mut *workspace;
        if *cols < rhs.ncols() {
            *buffer = MemBuffer::new(
                self.symbolic
                    .solve_in_place_scratch::<f64>(rhs.ncols(), self.par),
            );
            *cols = rhs.ncols();
        }
        LltRef::new(&self.symbolic, &self.values).solve_in_place_with_conj(
            Conj::No,
            rhs,
            self.par,
            MemStack::new(buffer),
        );
    }
}

/// The upper triangle of `W − σM` in CSC form. W is symmetric, so row `i` of its CSR storage
/// restricted to columns `j ≤ i` is column `i` of the upper triangle.
fn shifted_upper(operator: &LaplaceOperator, sigma: f64) -> SparseColMat<usize, f64> {
    let w = &operator.stiffness;
    let n = w.nrows();
    let mut col_ptr = Vec::with_capacity(n + 1);
    let mut row_idx = Vec::with_capacity(w.nnz() / 2 + n);
    let mut values = Vec::with_capacity(w.nnz() / 2 + n);
    col_ptr.push(0);
    let mut merged: Vec<(usize, f64)> = Vec::new();
    for (i, row) in w.row_iter().enumerate() {
        merged.clear();
        merged.extend(
            row.col_indices()
                .iter()
                .zip(row.values())
                .filter(|(&j, _)| j <= i)
                .map(|(&j, &v)| (j, v)),
        );
        match &operator.mass {
            Mass::Diagonal(d) => merged.push((i, -sigma * d[i])),
            Mass::Sparse(m) => {
                let mrow = m.row(i);
                merged.extend(
                    mrow.col_indices()
                        .iter()
                        .zip(mrow.values())
                        .filter(|(&j, _)| j <= i)
                        .map(|(&j, &v)| (j, -sigma * v)),
                );
            }
        }
        merged.sort_by_key(|&(j, _)| j);
        let mut last = usize::MAX;
        for &(j, v) in &merged {
            if j == last {
                *values.last_mut().expect("an entry was pushed for this row") += v;
            } else {
                row_idx.push(j);
                values.push(v);
                last = j;
            }
        }
        col_ptr.push(row_idx.len());
    }
    SparseColMat::new(
        SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx),
        values,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::Mat;
    use nalgebra_sparse::{CooMatrix, CsrMatrix};

    #[test]
    fn solves_shifted_path_laplacian() {
        // path graph 0-1-2, mass diag(1,2,3), σ = −0.5
        let mut coo = CooMatrix::new(3, 3);
        for (i, j, v) in [
            (0, 0, 1.0),
            (0, 1, -1.0),
            (1, 0, -1.0),
            (1, 1, 2.0),
            (1, 2, -1.0),
            (2, 1, -1.0),
            (2, 2, 1.0),
        ] {
            coo.push(i, j, v);
        }
        let operator = LaplaceOperator {
            stiffness: CsrMatrix::from(&coo),
            mass: Mass::Diagonal(vec![1.0, 2.0, 3.0]),
        };
        let chol = ShiftedCholesky::new(&operator, -0.5, Par::Seq).unwrap();
        let x = [1.0, -2.0, 0.5];
        // b = (W + 0.5 M) x
        let a = [[1.5, -1.0, 0.0], [-1.0, 3.0, -1.0], [0.0, -1.0, 2.5]];
        let mut b = Mat::from_fn(3, 1, |i, _| (0..3).map(|j| a[i][j] * x[j]).sum());
        chol.solve_in_place(b.as_mut());
        for i in 0..3 {
            assert!((b[(i, 0)] - x[i]).abs() < 1e-14);
        }
        // σ above the lowest eigenvalue 0: W − σM is indefinite
        assert!(matches!(
            ShiftedCholesky::new(&operator, 0.5, Par::Seq),
            Err(SpectralError::Factorization(_))
        ));
    }
}
