//! [`DenseSolver`]: LAPACK's generalized symmetric eigensolver (`dsygv`) on dense copies of
//! W and M. O(n³): for small problems and as the test oracle.

use bfm_laplace::{LaplaceOperator, Mass};
use ndarray::{s, Array2};
use ndarray_linalg::{EighInto, UPLO};

use crate::basis::SpectralBasis;
use crate::error::SpectralError;
use crate::solver::{validate, Eigensolver};

/// Dense generalized eigensolver; refuses problems above `max_n` vertices.
#[derive(Debug, Clone, PartialEq)]
pub struct DenseSolver {
    /// Largest accepted problem size (memory grows as 3·8·n² bytes).
    pub max_n: usize,
}

impl Default for DenseSolver {
    fn default() -> Self {
        Self { max_n: 4000 }
    }
}

impl Eigensolver for DenseSolver {
    fn solve(&self, operator: &LaplaceOperator, k: usize) -> Result<SpectralBasis, SpectralError> {
        validate(operator, k)?;
        let n = operator.n();
        if n > self.max_n {
            return Err(SpectralError::TooLargeForDense { n, max: self.max_n });
        }
        let mut w = Array2::<f64>::zeros((n, n));
        for (i, j, &v) in operator.stiffness.triplet_iter() {
            w[[i, j]] += v;
        }
        let mut m = Array2::<f64>::zeros((n, n));
        match &operator.mass {
            Mass::Diagonal(d) => m.diag_mut().assign(&ndarray::ArrayView1::from(d)),
            Mass::Sparse(sparse) => {
                for (i, j, &v) in sparse.triplet_iter() {
                    m[[i, j]] += v;
                }
            }
        }
        let (values, (vectors, _)) = (w, m)
            .eigh_into(UPLO::Lower)
            .map_err(|e| SpectralError::Dense(e.to_string()))?;
        SpectralBasis::new(
            values.slice(s![..k]).to_vec(),
            vectors.slice(s![.., ..k]).to_owned(),
            operator.mass.clone(),
        )
    }
}
