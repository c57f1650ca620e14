//! # bfm-refine
//!
//! Refinement of functional maps, generic over the point-map recovery of `bfm-assign`
//! ([`PointMapRecovery`](bfm_assign::PointMapRecovery): nearest neighbour, exact assignment,
//! balanced):
//!
//! - [`Icp`]: orthogonal ICP (Ovsjanikov et al. 2012) at fixed size;
//! - [`ZoomOut`]: spectral upsampling from `k` to `k_final` functions, `step` at a time
//!   (Melzi et al. 2019);
//! - [`BijectiveZoomOut`]: ZoomOut in both directions at once, each point map also asked
//!   to invert the other direction's (the bijectivity term of Ren et al. 2021, "Discrete
//!   Optimization for Shape Matching");
//! - [`ExtrinsicAlignment`]: matching in the spectral embedding beside the 3D positions,
//!   N's positions carried onto M by a rigid motion and a smooth deformation fitted to the
//!   current map (coarse to fine, in the spirit of Smooth Shells).
//!
//! Both can iterate on a [`Subsample`] of the vertices (e.g. geodesic farthest points,
//! [`Subsample::farthest_point`]) and return the final point map on all vertices.
//! Conventions are those of `bfm-fmap`: `C` is `k_N × k_M`, the point map goes `N → M`.
//!
//! ```
//! use bfm_assign::NearestNeighbor;
//! use bfm_laplace::{Cotangent, Discretization};
//! use bfm_mesh::{Point3, TriMesh};
//! use bfm_refine::ZoomOut;
//! use bfm_spectral::{DenseSolver, Eigensolver};
//! use ndarray::Array2;
//!
//! // A 6 × 6 grid mapped to itself: from C = I of size 4, ZoomOut reaches C = I of size 10
//! // and the identity map.
//! let m = 6;
//! let vertices = (0..m * m).map(|i| Point3::new((i % m) as f64, (i / m) as f64 + 0.1 * (i % 3) as f64, 0.0)).collect();
//! let id = |x: usize, y: usize| (y * m + x) as u32;
//! let faces = (0..(m - 1) * (m - 1))
//!     .flat_map(|i| {
//!         let (x, y) = (i % (m - 1), i / (m - 1));
//!         [[id(x, y), id(x + 1, y), id(x + 1, y + 1)], [id(x, y), id(x + 1, y + 1), id(x, y + 1)]]
//!     })
//!     .collect();
//! let mesh = TriMesh::new(vertices, faces)?;
//! let basis = DenseSolver::default().solve(&Cotangent.assemble(&mesh)?, 12)?;
//! let zoom = ZoomOut { k_final: 10, step: 2, subsample: None };
//! let refined = zoom.refine(&basis, &basis, Array2::eye(4).view(), &NearestNeighbor::default())?;
//! assert_eq!(refined.c.dim(), (10, 10));
//! assert!((&refined.c - &Array2::<f64>::eye(10)).iter().all(|e| e.abs() < 1e-9));
//! assert_eq!(refined.t, bfm_mesh::PointMap::identity(m * m));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

// Links the system OpenBLAS behind ndarray-linalg's LAPACK calls.
use bfm_openblas as _;

mod align;
mod bijective;
mod domain;
mod error;
mod icp;
mod subsample;
mod zoomout;

pub use align::{fit_positions, fit_residual, rigid_fit, ExtrinsicAlignment};
pub use bijective::{BijectiveRefined, BijectiveZoomOut, Features};
pub use error::RefineError;
pub use icp::Icp;
pub use subsample::{euclidean_farthest_points, Subsample};
pub use zoomout::ZoomOut;

use bfm_mesh::PointMap;
use ndarray::Array2;

/// A refined functional map and its point map on all vertices.
#[derive(Debug, Clone, PartialEq)]
pub struct Refined {
    /// The refined map (`k_N × k_M`).
    pub c: Array2<f64>,
    /// The point map `N → M` recovered from it, on all vertices.
    pub t: PointMap,
    /// Iterations performed.
    pub iterations: usize,
}
