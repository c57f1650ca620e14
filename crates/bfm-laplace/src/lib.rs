//! # bfm-laplace
//!
//! Discretizations of the Laplace–Beltrami operator behind the [`Discretization`] trait,
//! each producing a [`LaplaceOperator`]: a stiffness matrix W and a [`Mass`] M such that
//! the eigenproblem is `W φ = λ M φ`. Everything is computed from edge lengths only
//! ([`bfm_mesh::IntrinsicMesh`]), so results are invariant under rigid motions.
//!
//! | scheme | name | W | M |
//! |---|---|---|---|
//! | [`Cotangent`] (CWS) | `cws` | cotangent | identity |
//! | [`AreaNormalizedCotangent`] (ANCWS) | `ancws` | cotangent | lumped vertex areas |
//! | [`IntrinsicDelaunay`] | `intrinsic` | cotangent of the intrinsic Delaunay triangulation | its lumped vertex areas |
//! | [`Robust`] | `robust` | cotangent of the intrinsic Delaunay tufted cover, halved | its lumped vertex areas, halved |
//!
//! **Stiffness.** `W_ij = −(cot α_ij + cot β_ij)/2` for an edge with opposite angles
//! `α_ij, β_ij` (one term on a boundary edge, every incident face at a non-manifold edge),
//! `W_ii = −Σ_j W_ij`. Convention: `fᵀ W f = ∫ |∇f|²` for the piecewise-linear `f`; the
//! Dirichlet energy `½ ∫ |∇f|²` is `½ fᵀ W f`. W is symmetric, positive semi-definite, with
//! zero row sums (see [`cotangent_stiffness`]).
//!
//! **Degenerate triangles.** A face with area at most [`DEGENERATE_AREA_RATIO`]` · ℓ_max²`
//! (collinear corners, slivers thinner than about 2·10⁻⁶, lengths violating the triangle
//! inequality) is skipped: it adds nothing to W nor to the mass. No entry is ever infinite
//! or NaN. A vertex left with zero area makes a lumped mass fail with
//! [`LaplaceError::ZeroVertexArea`], or [`LaplaceError::UnreferencedVertex`] when no face
//! uses it (no floor is applied). Meshes whose longest edge lies outside
//! [`bfm_mesh::EDGE_LENGTH_RANGE`] are refused ([`LaplaceError::Mesh`]).
//!
//! **Intrinsic Delaunay.** [`intrinsic_delaunay`] flips interior edges with
//! `α + β > π` until none remain (Fisher et al. 2006, Sharp & Crane 2020), giving
//! non-negative weights `cot α + cot β ≥ 0` on any mesh; boundary, non-manifold and
//! inconsistently oriented edges are never flipped.
//!
//! **Robust Laplacian.** The Laplacian of Sharp & Crane, "A Laplacian for Nonmanifold
//! Triangle Meshes" (SGP 2020; the `robust_laplacian` package), for any triangle soup:
//! non-manifold edges and vertices, inconsistent orientations, boundaries, isolated and
//! flat faces. [`robust_laplacian`] mollifies the lengths ([`mollify`]: every length grows
//! by the smallest `δ` giving every triangle the triangle inequality with margin
//! `10⁻⁵ ×` the mean length), builds the [`tufted_cover`] (every face doubled into a front
//! and a back sheet, the sheets glued in pairs around each edge following the angular
//! order of its faces: a closed, oriented, edge-manifold Δ-complex), flips it to intrinsic
//! Delaunay across every edge ([`intrinsic_delaunay_glued`]), and halves the cover's
//! cotangent stiffness and lumped mass (barycentric by default, as the package);
//! [`robust_cover`] stops before the last step and returns the flipped cover. The
//! weights are non-negative everywhere, boundary edges included; on a closed manifold mesh
//! the result is the [`IntrinsicDelaunay`] operator.
//!
//! **Point clouds.** [`point_cloud_laplacian`] (or [`Robust::assemble_point_cloud`]) builds
//! the paper's point-cloud Laplacian: per point, a tangent plane from its
//! [`DEFAULT_NEIGHBORS`] nearest neighbours (k-d tree, PCA), the Delaunay triangulation of
//! the projected neighbourhood, the triangles at the point; their union, with 3D lengths,
//! is a soup whose robust Laplacian, divided by 3 (a triangle is found from up to three of
//! its corners), is the operator. See `docs/spectral.md` for the choices made where the
//! paper is silent. [`Robust::point_cloud_cover`] gives the intrinsic triangulation behind
//! it (a [`RobustCover`]: the flipped tufted cover and the weight ⅙ of its faces), for
//! per-face computations on the cloud's surface such as the heat method's geodesics, and
//! [`point_cloud_neighbors`] the neighbourhoods.
//!
//! ```
//! use bfm_laplace::{AreaNormalizedCotangent, Discretization, Mass};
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
//! let op = AreaNormalizedCotangent::default().assemble(&square)?;
//! // The diagonal 0–2 is opposite two right angles: weight 0. Side 0–1: −cot(45°)/2.
//! assert!(op.stiffness.get_entry(0, 2).unwrap().into_value().abs() < 1e-12);
//! assert!((op.stiffness.get_entry(0, 1).unwrap().into_value() + 0.5).abs() < 1e-12);
//! // ∫ |∇x|² over the unit square is its area, 1.
//! let x = [0.0, 1.0, 1.0, 0.0];
//! let mut wx = [0.0; 4];
//! for (i, row) in op.stiffness.row_iter().enumerate() {
//!     wx[i] = row.col_indices().iter().zip(row.values()).map(|(&j, v)| v * x[j]).sum();
//! }
//! let energy: f64 = x.iter().zip(&wx).map(|(a, b)| a * b).sum();
//! assert!((energy - 1.0).abs() < 1e-12);
//! let Mass::Diagonal(areas) = &op.mass else { unreachable!() };
//! assert!((areas.iter().sum::<f64>() - 1.0).abs() < 1e-12);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod buckets;
mod cotan;
mod csr;
mod delaunay;
mod mass;
mod mollify;
mod operator;
mod pointcloud;
mod robust;
mod schemes;
mod stiffness;
#[cfg(test)]
mod tests;
mod tufted;

pub use cotan::{corner_cotangents, is_degenerate_triangle, DEGENERATE_AREA_RATIO};
pub use delaunay::{
    intrinsic_delaunay, intrinsic_delaunay_glued, DelaunayTriangulation, DELAUNAY_TOLERANCE,
    NO_TWIN,
};
pub use mass::lumped_mass;
pub use mollify::{mollify, Mollified, DEFAULT_MOLLIFICATION};
pub use operator::{Discretization, LaplaceError, LaplaceOperator, Mass};
pub use pointcloud::{
    orient_normals, point_cloud_laplacian, point_cloud_mesh, point_cloud_neighbors, CloudNeighbors,
    ADAPTIVE_STEP, COLLINEAR_TOLERANCE, DEFAULT_NEIGHBORS,
};
pub use robust::{robust_cover, robust_laplacian, RobustCover};
pub use schemes::{AreaNormalizedCotangent, Cotangent, IntrinsicDelaunay, Robust};
pub use stiffness::cotangent_stiffness;
pub use tufted::{tufted_cover, FaceOrder, TuftedCover};
