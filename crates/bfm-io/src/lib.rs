//! # bfm-io
//!
//! File formats of bfm, with errors that say where and what:
//!
//! - meshes: [OFF](off) (ASCII), [PLY](ply) (ASCII, binary little and big endian) and
//!   [OBJ](obj), chosen by extension in [`read_mesh`] / [`write_mesh`];
//! - shapes, a mesh or a point cloud ([`Shape`]): [`read_shape`] / [`write_shape`] read a
//!   PLY, OBJ or OFF file with vertices and no faces as a [`PointCloud`], and clouds as
//!   text ([`xyz`]: `.xyz`, `.pts`) or as an `n × 3` `.npy` array;
//! - vertex correspondences as [`PointMap`]s: `.map` ([`read_map`] with an explicit [`IndexBase`],
//!   [`write_map`] writes 0-based) and 1-based `.vts` ground truth ([`read_vts`]);
//! - dense matrices (eigenvectors, descriptors) as NumPy `.npy` ([`read_npy`],
//!   [`write_npy`]) in a plain row-major [`DenseMatrix`] (no BLAS, no ndarray).
//!
//! Every format module has `read` (any [`std::io::Read`]), `parse` (bytes in memory)
//! and `write` (any [`std::io::Write`]) functions; the root functions work on paths.
//! Readers never panic on bad input: they return an [`IoError`] naming the file, the
//! line for text formats, and the problem (truncation, wrong counts, bad numbers,
//! out-of-range indices, NaN coordinates, empty meshes, missing PLY properties, ...):
//!
//! ```text
//! cat0.off:12: face 3 refers to vertex 5001, but the file has 5000 vertices
//! ```
//!
//! Vertex order is always the file's, so correspondences stay valid.
//!
//! The text formats (OFF, OBJ, the PLY header and ASCII payload, `.map`/`.vts`) skip a
//! leading UTF-8 byte-order mark and accept `\n`, `\r\n` and lone `\r` line breaks. A
//! file that is not in the format its name says gets a message saying what it looks
//! like (`cat.obj: the file has no `v` (vertex) or `f` (face) lines, so it is not an
//! OBJ mesh; it looks like an OFF mesh`). Bytes already in memory are parsed with
//! [`parse_mesh`], [`parse_map`], [`parse_vts`] and [`parse_npy`], which take the path
//! only to choose the format and to name it in errors.
//!
//! # Polygon faces
//!
//! Faces with more than three corners are triangulated in the polygon's best-fit plane
//! (perpendicular to its Newell normal), keeping its orientation:
//!
//! - a convex polygon becomes a fan from its first corner (`[0, 1, 2]`, `[0, 2, 3]`, ...);
//! - a simple non-convex polygon (an L, a star) is ear-clipped, so the triangles cover
//!   it exactly once and their areas add up to its area;
//! - a polygon whose corners all lie on one line has no area and becomes a fan of
//!   zero-area triangles (its vertices stay connected);
//! - a polygon that crosses or touches itself, or a non-convex polygon of more than
//!   1000 corners, is an error naming the face:
//!   `bowtie.off:9: face 1 (4 corners) cannot be triangulated: it crosses or touches itself`.
//!
//! ```
//! use bfm_io::{read_mesh, read_vts, write_mesh, write_vts, IoErrorKind};
//! use bfm_mesh::{Point3, PointMap, TriMesh};
//!
//! let dir = std::env::temp_dir().join(format!("bfm-io-doc-{}", std::process::id()));
//! std::fs::create_dir_all(&dir)?;
//! let square = TriMesh::new(
//!     vec![
//!         Point3::new(0.0, 0.0, 0.0),
//!         Point3::new(1.0, 0.0, 0.0),
//!         Point3::new(1.0, 1.0, 0.0),
//!         Point3::new(0.0, 1.0, 0.1),
//!     ],
//!     vec![[0, 1, 2], [0, 2, 3]],
//! )?;
//! for name in ["square.off", "square.ply", "square.obj"] {
//!     write_mesh(dir.join(name), &square)?;
//!     assert_eq!(read_mesh(dir.join(name))?, square);
//! }
//!
//! let template = PointMap::new(vec![3, 0, 2], 4)?;
//! write_vts(dir.join("square.vts"), &template)?; // 0-based in memory, 1-based on disk
//! assert_eq!(read_vts(dir.join("square.vts"), Some(4))?, template);
//! let err = read_vts(dir.join("square.vts"), Some(3)).unwrap_err();
//! assert!(matches!(err.kind, IoErrorKind::CorrespondenceOutOfRange { .. }));
//! assert!(err.to_string().ends_with(
//!     "square.vts:1: entry 0 is vertex 4 (1-based), but the target has 3 vertices"
//! ));
//!
//! std::fs::write(dir.join("bad.off"), "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n")?;
//! let err = read_mesh(dir.join("bad.off")).unwrap_err();
//! assert!(err.to_string().ends_with(
//!     "bad.off:6: face 0 refers to vertex 7, but the file has 3 vertices"
//! ));
//! std::fs::remove_dir_all(&dir)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod correspondence;
mod error;
mod files;
pub mod npy;
mod number;
pub mod obj;
pub mod off;
pub mod ply;
mod polygons;
mod sniff;
mod text;
mod triangulate;
pub mod xyz;

pub use bfm_mesh::{PointCloud, PointMap, PointMapError, Shape, TriMesh};
pub use correspondence::IndexBase;
pub use error::{IoError, IoErrorKind};
pub use files::{
    parse_map, parse_mesh, parse_npy, parse_shape, parse_vts, read_map, read_mesh, read_npy,
    read_shape, read_vts, write_map, write_mesh, write_npy, write_ply, write_shape, write_vts,
    MeshFormat, ShapeFormat,
};
pub use npy::{DenseMatrix, NpyDtype};
pub use ply::PlyEncoding;
