//! # bfm-mesh
//!
//! The triangle mesh shared by every crate of bfm:
//!
//! * [`PointCloud`]: points alone, and [`Shape`], what a shape file holds (a mesh or a
//!   cloud);
//! * [`TriMesh`]: vertices and faces (`[u32; 3]`, counter-clockwise seen from outside),
//!   validated on construction (non-empty, finite coordinates, valid distinct indices);
//! * [`Edges`]: unique undirected edges, `face_edges()[f][i]` being the edge opposite corner
//!   `i` of face `f`, and the faces of each edge;
//! * extrinsic geometry on [`TriMesh`]: areas, normals, edge lengths, [`BoundingBox`],
//!   centering and normalization, rigid motions;
//! * [`IntrinsicMesh`]: connectivity plus edge lengths, for algorithms that need only
//!   intrinsic geometry, with lumped [`VertexAreaKind`] areas;
//! * [`TriMesh::report`]: a [`MeshReport`] with counts, components, boundary loops, Euler
//!   characteristic, genus, orientability and every defect as a [`Problem`] (non-manifold
//!   edges and vertices, inconsistent orientation, duplicate, zero-area and needle faces,
//!   unreferenced vertices), in `O(F log F)`;
//! * scale safety: every measurement divides the coordinates by a power of two
//!   ([`TriMesh::coordinate_unit`]) before squaring, so it is correct at any coordinate
//!   magnitude where its value is representable; the intrinsic algorithms check
//!   [`EDGE_LENGTH_RANGE`] ([`TriMesh::check_scale`]);
//! * [`PointMap`]: a vertex-to-vertex map from one shape to another, checked against the
//!   size of its target, with composition;
//! * [`repair`]: the largest clean connected piece of a scanned mesh (no degenerate or
//!   duplicate faces, no unreferenced vertices), with the kept vertices and a
//!   [`RepairReport`];
//! * subdivision: [`TriMesh::subdivide_midpoint`] (linear) and [`TriMesh::subdivide_loop`]
//!   (Loop's smooth scheme, with boundary rules).
//!
//! ```
//! use bfm_mesh::{Point3, TriMesh, VertexAreaKind};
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
//! assert!((square.total_area() - 1.0).abs() < 1e-12);
//! let areas = square.vertex_areas(VertexAreaKind::Barycentric);
//! assert!((areas.iter().sum::<f64>() - 1.0).abs() < 1e-12);
//!
//! // A disk: one component, one boundary loop of four vertices, χ = 1, genus 0.
//! let report = square.report();
//! assert_eq!(report.boundary_loops, vec![vec![0, 1, 2, 3]]);
//! assert_eq!((report.n_components, report.euler_characteristic), (1, 1));
//! assert_eq!(report.genus, Some(0));
//! assert!(report.problems().is_empty());
//!
//! // Loop subdivision: V + E vertices, 4 F faces, same topology.
//! let fine = square.subdivide_loop();
//! assert_eq!((fine.n_vertices(), fine.n_faces()), (4 + 5, 8));
//! assert_eq!(fine.report().euler_characteristic, 1);
//! # Ok::<(), bfm_mesh::MeshError>(())
//! ```

mod boundary;
mod cloud;
mod components;
mod error;
mod fans;
mod geometry;
mod intrinsic;
mod point_map;
mod problem;
mod repair;
mod report;
mod scale;
mod subdivision;
mod topology;
mod trimesh;
mod union_find;

pub use cloud::{PointCloud, Shape, ShapeRef};
pub use components::Components;
pub use error::MeshError;
pub use geometry::BoundingBox;
pub use intrinsic::{
    corner_angle, is_degenerate_triangle, triangle_area, IntrinsicMesh, VertexAreaKind,
    DEGENERATE_AREA_RATIO,
};
pub use nalgebra::{Point3, Vector3};
pub use point_map::{PointMap, PointMapError};
pub use problem::Problem;
pub use repair::{repair, RepairReport, Repaired};
pub use report::{MeshReport, NEEDLE_ANGLE, ZERO_AREA_TOLERANCE};
pub use scale::EDGE_LENGTH_RANGE;
pub use topology::Edges;
pub use trimesh::{TriMesh, MAX_COORDINATE};
pub use union_find::{Union, UnionFind};
