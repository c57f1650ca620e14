//! # bfm-descriptors
//!
//! Corresponding functions for functional maps (the constraints of "Balanced Functional
//! Maps for 3D Non-Rigid Shape Registration"): spectral descriptors, persistence-based
//! keypoints, scale-space salient regions, their automatic matching between two shapes,
//! and the assembly of a [`ConstraintSet`] in a consistent column order.
//!
//! Every family implements [`Descriptor`]: an `n × d` matrix from a [`ShapeContext`]
//! (a mesh, a spectral [`Basis`](bfm_spectral::Basis), optionally a geodesic solver).
//!
//! - [`Hks`]: heat kernel signature (Sun, Ovsjanikov & Guibas 2009), 16 log-spaced times
//!   in `[4 ln 10/λ_max, 4 ln 10/λ_1]`, normalized by heat trace and area (scale invariant).
//! - [`Wks`]: wave kernel signature (Aubry, Schlickewei & Cremers 2011), 100 log-energies,
//!   σ = 7·(e_max − e_min)/n, range shrunk by 2σ (as pyFM), normalized per energy.
//! - Keypoints ([`detect_keypoints`]): the most persistent maxima of a field (default the
//!   HKS at a small time), by 0-dimensional persistence of superlevel sets on the vertex
//!   graph ([`superlevel_persistence`]); as a descriptor, Gaussian geodesic distance
//!   functions from them.
//! - Regions ([`detect_regions`]): basins of persistent HKS maxima over several diffusion
//!   scales, kept where stable (intersection over union across scales); as a descriptor,
//!   their indicator functions.
//! - Matching ([`match_keypoints`], [`match_regions`], [`match_items`]): descriptor
//!   similarity plus consistency of geodesic distances, exact branch and bound for up to
//!   [`MAX_MATCH_ITEMS`] items; or user landmarks ([`LandmarkPairs::parse`]).
//! - [`ShellDetail`]: the signed offset of each vertex from the surface low-passed to the
//!   first basis functions: an extrinsic cue, a constraint column of the pipeline by default
//!   ([`DescriptorKind::Detail`]) and what its start search scores maps with.
//! - [`compute`]: one entry point per [`DescriptorKind`] for command lines.
//!
//! ```
//! use bfm_descriptors::{
//!     detect_keypoints, match_keypoints, ConstraintSet, Hks, KeypointParams, MatchParams,
//!     ShapeContext, Wks,
//! };
//! use bfm_geodesic::FastMarching;
//! use bfm_laplace::{AreaNormalizedCotangent, Discretization};
//! use bfm_mesh::{Point3, TriMesh};
//! use bfm_spectral::{DenseSolver, Eigensolver};
//! use nalgebra::{Isometry3, Vector3};
//!
//! // An elongated, bumpy octahedron, smoothed by Loop subdivision (258 vertices).
//! let corners = [[2.0, 0.0, 0.0], [-1.5, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, -0.8, 0.0],
//!                [0.0, 0.0, 0.6], [0.0, 0.0, -0.7]];
//! let faces = vec![[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4],
//!                  [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]];
//! let coarse = TriMesh::new(corners.iter().map(|c| Point3::from(*c)).collect(), faces)?;
//! let a = coarse.subdivide_loop().subdivide_loop().subdivide_loop();
//! // Shape B: the same surface moved rigidly.
//! let b = a.transformed(&Isometry3::new(Vector3::new(1.0, 2.0, 3.0), Vector3::new(0.3, 0.1, -0.2)))?;
//!
//! let basis = |m: &TriMesh| -> Result<_, Box<dyn std::error::Error>> {
//!     Ok(DenseSolver::default().solve(&AreaNormalizedCotangent::default().assemble(m)?, 30)?)
//! };
//! let (basis_a, basis_b) = (basis(&a)?, basis(&b)?);
//! let (fmm_a, fmm_b) = (FastMarching::from_mesh(&a)?, FastMarching::from_mesh(&b)?);
//! let ca = ShapeContext::new(&a, &basis_a)?.with_geodesic(&fmm_a)?;
//! let cb = ShapeContext::new(&b, &basis_b)?.with_geodesic(&fmm_b)?;
//!
//! // The tips of the octahedron are the keypoints, found at the same vertices on both.
//! let params = KeypointParams { count: 4, ..Default::default() };
//! let (ka, kb) = (detect_keypoints(&ca, &params)?, detect_keypoints(&cb, &params)?);
//! assert_eq!(ka.vertices(), kb.vertices());
//! let matching = match_keypoints(&ca, &ka, &cb, &kb, &MatchParams::default())?;
//! assert!(matching.pairs.iter().all(|p| ka.points[p.a].vertex == kb.points[p.b].vertex));
//!
//! // Constraints for the functional map: HKS, WKS and the matched keypoints' distances.
//! let mut constraints = ConstraintSet::new(a.n_vertices(), b.n_vertices());
//! constraints.add_descriptor(&Hks::default(), &ca, &cb)?;
//! constraints.add_descriptor(&Wks::default(), &ca, &cb)?;
//! let pairs = matching.vertex_pairs(&ka.vertices(), &kb.vertices());
//! constraints.add_landmarks(&ca, &cb, &pairs, 0.1)?;
//! assert_eq!(constraints.len(), 16 + 100 + pairs.len());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod constraints;
mod context;
mod descriptor;
mod error;
mod functions;
mod graph;
mod hks;
mod keypoints;
mod landmarks;
pub mod matching;
pub mod persistence;
mod regions;
mod shell;
mod spectrum;
mod wks;

pub use constraints::ConstraintSet;
pub use context::{GeodesicDistances, ShapeContext};
pub use descriptor::{compute, Descriptor, DescriptorKind, DescriptorParams, UnknownKind};
pub use error::{DescriptorError, LandmarkError};
pub use functions::{distance_functions, heat_smooth};
pub use graph::VertexGraph;
pub use hks::{heat_kernel_signature, Hks};
pub use keypoints::{
    detect_keypoints, hks_time, keypoints_of_field, Keypoint, KeypointField, KeypointList,
    KeypointParams,
};
pub use landmarks::LandmarkPairs;
pub use matching::{
    match_items, match_keypoints, match_regions, MatchItems, MatchParams, MatchedPair, Matching,
    MAX_MATCH_ITEMS,
};
pub use persistence::{superlevel_persistence, PersistencePair};
pub use regions::{detect_regions, region_indicators, Region, RegionParams, RegionSet};
pub use shell::ShellDetail;
pub use spectrum::{diffusion_time_range, eigenvalue_range, ZERO_EIGENVALUE_RATIO};
pub use wks::Wks;

/// The array crate of every matrix this crate returns.
pub use ndarray;
