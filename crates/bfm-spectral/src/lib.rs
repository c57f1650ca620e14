//! # bfm-spectral
//!
//! Eigenbases of discrete Laplace–Beltrami operators: the `k` smallest eigenpairs of
//! `W φ = λ M φ` for a [`LaplaceOperator`](bfm_laplace::LaplaceOperator) from `bfm-laplace`.
//!
//! - [`ShiftInvertLanczos`] (the default): factors `W − σM` (σ slightly negative, see
//!   [`Shift`]) with faer's sparse Cholesky (AMD ordering) and runs a block Krylov–Schur
//!   (thick-restart) Lanczos iteration in the M-inner product with full re-orthogonalization.
//! - [`DenseSolver`]: LAPACK's dense generalized eigensolver, for small problems and as an
//!   oracle.
//!
//! Both implement [`Eigensolver`] and return a [`SpectralBasis`]: eigenvalues ascending,
//! eigenvectors M-orthonormal with a fixed sign convention ([`fix_signs`]). The [`Basis`]
//! trait is what the functional-map crates consume; implement it to plug in your own basis.
//!
//! ```
//! use bfm_laplace::{LaplaceOperator, Mass};
//! use bfm_spectral::{Basis, Eigensolver, ShiftInvertLanczos};
//! use nalgebra_sparse::{CooMatrix, CsrMatrix};
//!
//! // Laplacian of a cycle graph with 200 vertices: eigenvalues 2 − 2cos(2πj/200).
//! let n = 200;
//! let mut coo = CooMatrix::new(n, n);
//! for i in 0..n {
//!     coo.push(i, i, 2.0);
//!     coo.push(i, (i + 1) % n, -1.0);
//!     coo.push((i + 1) % n, i, -1.0);
//! }
//! let operator = LaplaceOperator { stiffness: CsrMatrix::from(&coo), mass: Mass::identity(n) };
//! let basis = ShiftInvertLanczos::default().solve(&operator, 5)?;
//! let expected = |j: f64| 2.0 - 2.0 * (2.0 * std::f64::consts::PI * j / n as f64).cos();
//! for (got, want) in basis.eigenvalues().iter().zip([0.0, 1.0, 1.0, 2.0, 2.0]) {
//!     assert!((got - expected(want)).abs() < 1e-10);
//! }
//! // Projecting the basis functions themselves gives the identity.
//! let coefficients = basis.project(basis.eigenvectors())?;
//! assert!((coefficients[[2, 2]] - 1.0).abs() < 1e-10);
//! # Ok::<(), bfm_spectral::SpectralError>(())
//! ```

// Links the system OpenBLAS behind ndarray-linalg's LAPACK calls.
use bfm_openblas as _;

mod basis;
mod dense;
mod error;
mod factor;
mod krylov_schur;
mod lanczos;
mod mass;
mod orthogonalize;
mod products;
mod refine;
mod residual;
mod sampled;
mod shift_invert;
mod solver;
mod stats;

pub use basis::{fix_signs, Basis, SpectralBasis};
pub use dense::DenseSolver;
pub use error::SpectralError;
pub use lanczos::{Shift, ShiftInvertLanczos};
/// The array crate of [`Basis`] and [`SpectralBasis`], for implementations of [`Basis`].
pub use ndarray;
pub use products::{par_dot, par_dot_tn, PARALLEL_ROWS};
pub use residual::{orthonormality_error, relative_residual, subspace_sine};
pub use sampled::SampledBasis;
pub use solver::Eigensolver;
pub use stats::SolveStats;

#[cfg(test)]
mod tests;
