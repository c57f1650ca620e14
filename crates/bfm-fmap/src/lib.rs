//! # bfm-fmap
//!
//! Functional maps between two shapes M and N, each with a spectral [`Basis`]
//! (`Φ_M`: `n_M × k_M`, `Φ_N`: `n_N × k_N`, both orthonormal in their mass).
//!
//! **Conventions.** A functional map `C` maps spectral coefficients of functions on M to
//! coefficients on N: `C` is `k_N × k_M`. It is the spectral form of the pull-back `Π`
//! (`n_N × n_M`, `Π[i, T(i)] = 1`) of a point map `T: N → M`, a [`PointMap`] `t` with
//! `t.target(i) = T(i)`: `Φ_N C ≈ Π Φ_M`. [`fmap_from_pointmap`] computes the least-squares `C`
//! of any point map (ground truth included): `C = Φ_Nᵀ M_N Π Φ_M`. `k_M` and `k_N` may
//! differ. **Argument order**, in every public function of this crate and of `bfm-refine` and
//! `bfm-assign`: what belongs to M comes before what belongs to N (`basis_m, basis_n`,
//! `m_vertices, n_vertices`), and sizes come in the order of `C`'s shape, `k_n` (rows)
//! before `k_m` (columns).
//!
//! **Energies.** Terms implement [`Energy`] (value, gradient, and a [`RowQuadratic`] closed
//! form where one exists); [`FmapProblem`] sums weighted terms:
//! - [`DescriptorPreservation`] `‖CA − B‖²` (closed form);
//! - [`LaplacianCommutativity`] `‖CΛ_M − Λ_N C‖²`, eigenvalues scaled by the largest one
//!   ([`EigenvalueScaling`]; closed form);
//! - [`OperatorCommutativity`] `‖C X − Y C‖²` with [`multiplication_operator`]s (descriptor
//!   commutativity, Nogneng & Ovsjanikov 2017) or [`orientation_operator`]s (Ren et al.
//!   2018).
//!
//! With only closed-form terms, each row `c_i` of `C` solves its own `k_M × k_M` system;
//! otherwise, every built-in term being quadratic, [`FmapProblem::solve`] factors the whole
//! energy as one `k_N k_M × k_N k_M` system ([`Quadratic`], up to [`DIRECT_MAX_UNKNOWNS`]
//! entries of `C`), and runs the built-in L-BFGS ([`lbfgs`], strong-Wolfe line search) for
//! larger maps or terms that are not quadratic.
//!
//! ```
//! use bfm_fmap::{fmap_from_pointmap, DescriptorPreservation, EigenvalueScaling, FmapProblem,
//!                LaplacianCommutativity, LbfgsOptions};
//! use bfm_laplace::{LaplaceOperator, Mass};
//! use bfm_spectral::{Basis, DenseSolver, Eigensolver};
//! use nalgebra_sparse::{CooMatrix, CsrMatrix};
//! use ndarray::Array2;
//!
//! // The basis of a path graph with 40 vertices.
//! let n = 40;
//! let mut coo = CooMatrix::new(n, n);
//! for i in 0..n - 1 {
//!     for (a, b, v) in [(i, i, 1.0), (i + 1, i + 1, 1.0), (i, i + 1, -1.0), (i + 1, i, -1.0)] {
//!         coo.push(a, b, v);
//!     }
//! }
//! let op = LaplaceOperator { stiffness: CsrMatrix::from(&coo), mass: Mass::identity(n) };
//! let basis = DenseSolver::default().solve(&op, 8)?;
//!
//! // The identity point map induces C = I.
//! let identity = bfm_mesh::PointMap::identity(n);
//! let c = fmap_from_pointmap(&basis, &basis, &identity, 8, 8)?;
//! assert!((&c - &Array2::<f64>::eye(8)).iter().all(|e| e.abs() < 1e-10));
//!
//! // Descriptors (here: the first basis functions themselves, a few "heat" powers) + the
//! // Laplacian term give back the identity as well.
//! let f = Array2::from_shape_fn((n, 3), |(v, j)| ((v as f64 + 1.0) / n as f64).powi(j as i32 + 1));
//! let mut problem = FmapProblem::new(8, 8);
//! problem.add(1.0, DescriptorPreservation::from_descriptors(&basis, &basis, f.view(), f.view(), 8, 8)?)?;
//! problem.add(1e-1, LaplacianCommutativity::from_bases(&basis, &basis, 8, 8, EigenvalueScaling::MaxEigenvalue)?)?;
//! let (c, _) = problem.solve(&LbfgsOptions::default())?;
//! assert!((&c - &Array2::<f64>::eye(8)).iter().all(|e| e.abs() < 1e-8));
//! # Ok::<(), bfm_fmap::FmapError>(())
//! ```

mod dense;
mod energy;
mod error;
mod lbfgs;
mod orientation;
mod pointmap;
mod problem;
mod terms;
#[cfg(test)]
mod tests;

pub use bfm_mesh::PointMap;
pub use bfm_spectral::Basis;
pub use energy::{Energy, Quadratic, RowQuadratic};
pub use error::FmapError;
pub use lbfgs::{lbfgs, LbfgsOptions, LbfgsReport};
/// The array crate of the public API (re-exported so users need not match its version).
pub use ndarray;
pub use orientation::{orientation_operator, OrientationOperators};
pub use pointmap::{
    check_pointmap, fmap_from_correspondences, fmap_from_pointmap, least_squares_fmap,
    least_squares_fmap_with_gram,
};
pub use problem::{FmapProblem, SolveMethod, DIRECT_MAX_UNKNOWNS};
pub use terms::{
    multiplication_operator, DescriptorPreservation, EigenvalueScaling, LaplacianCommutativity,
    OperatorCommutativity,
};
