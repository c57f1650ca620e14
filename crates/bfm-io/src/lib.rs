//! # bfm-io
//!
//! File formats of bfm, with errors that say where and what:
//!
//! - meshes: [OFF](off) (ASCII), [PLY](ply) (ASCII, binary little and big endian) and
//!   [OBJ](obj), chosen by extension in [`read_mesh`] / [`write_mesh`];
//! - vertex correspondences: `.map` ([`read_map`] with an explicit [`IndexBase`],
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
//! ```
//! use bfm_io::{read_mesh, read_vts, write_mesh, write_vts, IoErrorKind};
//! use bfm_mesh::{Point3, TriMesh};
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
//! write_vts(dir.join("square.vts"), &[3, 0, 2])?; // 0-based in memory, 1-based on disk
//! assert_eq!(read_vts(dir.join("square.vts"), Some(4))?, vec![3, 0, 2]);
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
mod text;

pub use bfm_mesh::TriMesh;
pub use correspondence::IndexBase;
pub use error::{IoError, IoErrorKind};
pub use files::{
    read_map, read_mesh, read_npy, read_vts, write_map, write_mesh, write_npy, write_ply,
    write_vts, MeshFormat,
};
pub use npy::{DenseMatrix, NpyDtype};
pub use ply::PlyEncoding;
