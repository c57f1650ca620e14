//! # bfm-geodesic
//!
//! Geodesic distances on triangle meshes and point clouds, behind one trait,
//! [`DistanceSolver`]: distances from a set of [`Source`]s — vertices or points inside faces,
//! each with an optional initial distance — to every vertex.
//!
//! - [`FastMarching`]: fast marching (Kimmel & Sethian 1998) from intrinsic edge lengths,
//!   obtuse corners split by unfolding; optionally the point-source update of Novotni & Klein
//!   (the default), exact on flat meshes. About O(n log n) per source, no allocation per solve.
//! - [`Dijkstra`]: shortest paths along edges (a baseline and an upper bound).
//! - [`HeatMethod`]: Crane, Weischedel & Wardetzky 2013, two prefactored sparse Cholesky
//!   solves per source.
//!
//! Point clouds: [`HeatMethod::from_point_cloud`] runs the heat method on the intrinsic
//! triangulation of the cloud's Laplacian (Sharp & Crane 2020,
//! [`bfm_laplace::Robust::point_cloud_cover`]), [`Dijkstra::from_point_cloud`] shortest paths
//! in its symmetrized k-nearest-neighbour graph; sources are points (`Source::vertex`).
//!
//! Helpers: [`distance_rows`] / [`distance_matrix`] compute many fields in parallel (rayon,
//! one workspace per task) into a [`DistanceMatrix`] (`f32`, or `f64` by [`distance_rows_as`])
//! under a memory limit, and
//! [`farthest_point_sampling`] spreads samples over the surface.
//!
//! ```
//! use bfm_geodesic::{distance_matrix, DistanceSolver, FastMarching, Source, DEFAULT_MEMORY_LIMIT};
//! use bfm_mesh::{Point3, TriMesh};
//!
//! // A unit square made of two triangles.
//! let square = TriMesh::new(
//!     vec![
//!         Point3::new(0.0, 0.0, 0.0),
//!         Point3::new(1.0, 0.0, 0.0),
//!         Point3::new(1.0, 1.0, 0.0),
//!         Point3::new(0.0, 1.0, 0.0),
//!     ],
//!     vec![[0, 1, 2], [0, 2, 3]],
//! )?;
//! let fmm = FastMarching::from_mesh(&square)?;
//! let d = fmm.distances(&[Source::vertex(1)])?;
//! assert!((d[3] - 2f64.sqrt()).abs() < 1e-12); // straight across the diagonal
//!
//! // From the centre of the square: exact in-face distances.
//! let d = fmm.distances(&[Source::in_face(0, [0.5, 0.0, 0.5])])?;
//! assert!(d.iter().all(|x| (x - 0.5f64.sqrt()).abs() < 1e-12));
//!
//! let all = distance_matrix(&fmm, DEFAULT_MEMORY_LIMIT)?;
//! assert_eq!((all.rows(), all.cols()), (4, 4));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod components;
mod dijkstra;
mod error;
mod fmm;
mod front;
mod heap;
mod heat;
mod layout;
mod matrix;
mod sampling;
mod solver;
mod source;
mod stencil;
mod unfold;
mod update;

pub use dijkstra::Dijkstra;
pub use error::GeodesicError;
pub use fmm::{FastMarching, FastMarchingOptions, UpdateRule};
pub use front::FrontWorkspace;
pub use heat::{HeatMethod, HeatOptions, HeatWorkspace};
pub use matrix::{
    distance_matrix, distance_rows, distance_rows_as, matrix_bytes, Distance, DistanceMatrix,
    DEFAULT_MEMORY_LIMIT,
};
pub use sampling::farthest_point_sampling;
pub use solver::DistanceSolver;
pub use source::{Source, SourcePoint};
pub use stencil::UnfoldStats;
