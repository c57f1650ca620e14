//! Path-based reading and writing; errors carry the path.

use std::fs::File;
use std::path::Path;

use bfm_mesh::TriMesh;

use crate::correspondence::{self, IndexBase};
use crate::error::{IoError, IoErrorKind};
use crate::npy::{self, DenseMatrix, NpyDtype};
use crate::ply::{self, PlyEncoding};
use crate::{obj, off};

/// A mesh file format, chosen by file extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeshFormat {
    /// `.off`: ASCII Object File Format.
    Off,
    /// `.ply`: Stanford polygon format (ASCII or binary).
    Ply,
    /// `.obj`: Wavefront OBJ.
    Obj,
}

impl MeshFormat {
    /// The format of `path` from its (case-insensitive) extension.
    pub fn from_path(path: &Path) -> Result<Self, IoError> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("off") => Ok(Self::Off),
            Some("ply") => Ok(Self::Ply),
            Some("obj") => Ok(Self::Obj),
            other => Err(IoError::new(IoErrorKind::Unsupported(format!(
                "mesh extension `{}` (expected .off, .ply or .obj)",
                other.unwrap_or("")
            )))
            .in_file(path)),
        }
    }
}

/// Reads a mesh, the format chosen by the file extension.
pub fn read_mesh(path: impl AsRef<Path>) -> Result<TriMesh, IoError> {
    let path = path.as_ref();
    let format = MeshFormat::from_path(path)?;
    with_bytes(path, |bytes| match format {
        MeshFormat::Off => off::parse(bytes),
        MeshFormat::Ply => ply::parse(bytes),
        MeshFormat::Obj => obj::parse(bytes),
    })
}

/// Writes a mesh, the format chosen by the file extension (PLY: binary little endian,
/// no colors; see [`write_ply`] for the options).
pub fn write_mesh(path: impl AsRef<Path>, mesh: &TriMesh) -> Result<(), IoError> {
    let path = path.as_ref();
    let format = MeshFormat::from_path(path)?;
    with_file(path, |file| match format {
        MeshFormat::Off => off::write(file, mesh),
        MeshFormat::Ply => ply::write(file, mesh, None, PlyEncoding::BinaryLittleEndian),
        MeshFormat::Obj => obj::write(file, mesh),
    })
}

/// Writes a PLY file with optional per-vertex colors.
pub fn write_ply(
    path: impl AsRef<Path>,
    mesh: &TriMesh,
    colors: Option<&[[u8; 3]]>,
    encoding: PlyEncoding,
) -> Result<(), IoError> {
    with_file(path.as_ref(), |file| {
        ply::write(file, mesh, colors, encoding)
    })
}

/// Reads a `.map` correspondence counted from `base`, checked against `n_target`
/// target vertices if given; returns 0-based indices.
pub fn read_map(
    path: impl AsRef<Path>,
    base: IndexBase,
    n_target: Option<usize>,
) -> Result<Vec<u32>, IoError> {
    with_bytes(path.as_ref(), |b| correspondence::parse(b, base, n_target))
}

/// Writes a 0-based correspondence as a 0-based `.map` file.
pub fn write_map(path: impl AsRef<Path>, map: &[u32]) -> Result<(), IoError> {
    with_file(path.as_ref(), |f| {
        correspondence::write(f, map, IndexBase::Zero)
    })
}

/// Reads a 1-based `.vts` ground-truth file; returns 0-based indices.
pub fn read_vts(path: impl AsRef<Path>, n_target: Option<usize>) -> Result<Vec<u32>, IoError> {
    read_map(path, IndexBase::One, n_target)
}

/// Writes 0-based indices as a 1-based `.vts` file.
pub fn write_vts(path: impl AsRef<Path>, vertices: &[u32]) -> Result<(), IoError> {
    with_file(path.as_ref(), |f| {
        correspondence::write(f, vertices, IndexBase::One)
    })
}

/// Reads a 2-D `.npy` matrix.
pub fn read_npy(path: impl AsRef<Path>) -> Result<DenseMatrix, IoError> {
    with_bytes(path.as_ref(), npy::parse)
}

/// Writes a matrix as `.npy`.
pub fn write_npy(
    path: impl AsRef<Path>,
    matrix: &DenseMatrix,
    dtype: NpyDtype,
) -> Result<(), IoError> {
    with_file(path.as_ref(), |f| npy::write(f, matrix, dtype))
}

/// Reads the whole file and parses it, attaching the path to any error.
fn with_bytes<T>(
    path: &Path,
    parse: impl FnOnce(&[u8]) -> Result<T, IoError>,
) -> Result<T, IoError> {
    let bytes = std::fs::read(path).map_err(|e| IoError::from(e).in_file(path))?;
    parse(&bytes).map_err(|e| e.in_file(path))
}

/// Creates the file and writes it, attaching the path to any error.
fn with_file(path: &Path, write: impl FnOnce(File) -> Result<(), IoError>) -> Result<(), IoError> {
    let file = File::create(path).map_err(|e| IoError::from(e).in_file(path))?;
    write(file).map_err(|e| e.in_file(path))
}
