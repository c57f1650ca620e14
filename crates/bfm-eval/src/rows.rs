//! Geodesic distance rows of one shape from its ground-truth vertices, and their file
//! format.
//!
//! File layout (all little endian): the magic `BFMGEOD1`; `u64` key of the solver options;
//! `u64` [`mesh_key`]; `u64` vertex count; `u64` source count `s`; `s` × `u32` source
//! vertices (ascending); `s × n` × `f32` distances, row `k` from source `k`.

use std::io::{BufWriter, Write};
use std::path::Path;

use bfm_geodesic::{distance_rows, FastMarching, FastMarchingOptions, Source};
use bfm_mesh::TriMesh;

use crate::error::EvalError;

const MAGIC: &[u8; 8] = b"BFMGEOD1";
const HEADER_BYTES: usize = 8 + 4 * 8;
const NO_ROW: u32 = u32::MAX;

/// FNV-1a, 64 bits.
#[derive(Debug, Clone, Copy)]
struct Fnv(u64);

impl Fnv {
    fn new() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }

    fn bytes(mut self, bytes: &[u8]) -> Self {
        for &b in bytes {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
        self
    }
}

/// A checksum of a mesh (vertex count, exact coordinate bits, faces): cached rows of a
/// different mesh under the same name are detected by it.
pub fn mesh_key(mesh: &TriMesh) -> u64 {
    let mut h = Fnv::new().bytes(&(mesh.n_vertices() as u64).to_le_bytes());
    for p in mesh.vertices() {
        for c in [p.x, p.y, p.z] {
            h = h.bytes(&c.to_bits().to_le_bytes());
        }
    }
    for f in mesh.faces() {
        for i in f {
            h = h.bytes(&i.to_le_bytes());
        }
    }
    h.0
}

/// A key of the distance solver's configuration (default fast marching), so that rows
/// computed with other options are recomputed.
fn solver_key() -> u64 {
    Fnv::new()
        .bytes(format!("fmm {:?}", FastMarchingOptions::default()).as_bytes())
        .0
}

/// Geodesic distances on one shape from a set of source vertices to every vertex, `f32`.
#[derive(Debug, Clone, PartialEq)]
pub struct GeodesicRows {
    shape: String,
    mesh_key: u64,
    n_vertices: usize,
    sources: Vec<u32>,
    row_of: Vec<u32>,
    data: Vec<f32>,
}

impl GeodesicRows {
    /// Computes the rows of `mesh` (named `shape`) from `sources` with default fast
    /// marching ([`bfm_geodesic::distance_rows`], parallel on the rayon pool). Sources are
    /// sorted and deduplicated.
    pub fn compute(shape: &str, mesh: &TriMesh, sources: &[u32]) -> Result<Self, EvalError> {
        let geodesic = |source| EvalError::Geodesic {
            shape: shape.into(),
            source,
        };
        let mut sources = sources.to_vec();
        sources.sort_unstable();
        sources.dedup();
        let fmm = FastMarching::from_mesh(mesh).map_err(geodesic)?;
        let seeds: Vec<Source> = sources
            .iter()
            .map(|&v| Source::vertex(v as usize))
            .collect();
        let matrix =
            distance_rows(&fmm, &seeds, bfm_geodesic::DEFAULT_MEMORY_LIMIT).map_err(geodesic)?;
        Self::from_parts(
            shape,
            mesh_key(mesh),
            mesh.n_vertices(),
            sources,
            matrix.into_vec(),
        )
        .map_err(|problem| EvalError::RowsMismatch {
            rows_shape: shape.into(),
            target_shape: shape.into(),
            problem,
        })
    }

    fn from_parts(
        shape: &str,
        mesh_key: u64,
        n_vertices: usize,
        sources: Vec<u32>,
        data: Vec<f32>,
    ) -> Result<Self, String> {
        if sources.len().checked_mul(n_vertices) != Some(data.len()) {
            return Err(format!(
                "{} distances for {} sources × {n_vertices} vertices",
                data.len(),
                sources.len()
            ));
        }
        let mut row_of = vec![NO_ROW; n_vertices];
        for (k, &v) in sources.iter().enumerate() {
            let slot = row_of
                .get_mut(v as usize)
                .ok_or_else(|| format!("source vertex {v} is not below {n_vertices}"))?;
            if *slot != NO_ROW || (k > 0 && sources[k - 1] >= v) {
                return Err("source vertices are not strictly ascending".into());
            }
            *slot = k as u32;
        }
        Ok(Self {
            shape: shape.into(),
            mesh_key,
            n_vertices,
            sources,
            row_of,
            data,
        })
    }

    /// The shape's name.
    pub fn shape(&self) -> &str {
        &self.shape
    }

    /// [`mesh_key`] of the mesh the rows were computed on.
    pub fn mesh_key(&self) -> u64 {
        self.mesh_key
    }

    /// Number of vertices (row length).
    pub fn n_vertices(&self) -> usize {
        self.n_vertices
    }

    /// The source vertices, ascending.
    pub fn sources(&self) -> &[u32] {
        &self.sources
    }

    /// Distances from source vertex `source` to every vertex, if it is a source.
    pub fn row(&self, source: u32) -> Option<&[f32]> {
        let k = *self.row_of.get(source as usize)?;
        (k != NO_ROW).then(|| {
            let start = k as usize * self.n_vertices;
            &self.data[start..start + self.n_vertices]
        })
    }

    /// The geodesic distance between source vertex `source` and vertex `vertex`, if
    /// `source` is a source and `vertex` exists.
    pub fn distance(&self, source: u32, vertex: u32) -> Option<f32> {
        self.row(source)?.get(vertex as usize).copied()
    }

    /// Writes the rows to `path` (through a temporary file renamed into place, so a reader
    /// never sees half a file).
    pub fn write(&self, path: &Path) -> Result<(), EvalError> {
        let tmp = path.with_extension(format!("tmp{}", std::process::id()));
        let result = self
            .write_to(&tmp)
            .and_then(|()| std::fs::rename(&tmp, path));
        result.map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            EvalError::file(path, e)
        })
    }

    fn write_to(&self, path: &Path) -> std::io::Result<()> {
        let mut out = BufWriter::new(std::fs::File::create(path)?);
        out.write_all(MAGIC)?;
        for x in [
            solver_key(),
            self.mesh_key,
            self.n_vertices as u64,
            self.sources.len() as u64,
        ] {
            out.write_all(&x.to_le_bytes())?;
        }
        for v in &self.sources {
            out.write_all(&v.to_le_bytes())?;
        }
        for d in &self.data {
            out.write_all(&d.to_le_bytes())?;
        }
        out.flush()
    }

    /// Reads rows written by [`GeodesicRows::write`], naming them `shape`. `Ok(Err(reason))`
    /// when the file is readable but not a valid rows file of this format and solver.
    pub fn read(path: &Path, shape: &str) -> Result<Result<Self, String>, EvalError> {
        let bytes = std::fs::read(path).map_err(|e| EvalError::file(path, e))?;
        Ok(parse(&bytes, shape))
    }
}

fn parse(bytes: &[u8], shape: &str) -> Result<GeodesicRows, String> {
    if bytes.len() < HEADER_BYTES || &bytes[..8] != MAGIC {
        return Err("not a geodesic rows file of this version".into());
    }
    let word = |i: usize| {
        let at = 8 + 8 * i;
        u64::from_le_bytes(bytes[at..at + 8].try_into().expect("8 bytes"))
    };
    if word(0) != solver_key() {
        return Err("computed with other solver options".into());
    }
    let (key, n, s) = (word(1), word(2), word(3));
    let expected = (n.checked_add(1))
        .and_then(|c| c.checked_mul(s))
        .and_then(|c| c.checked_mul(4))
        .and_then(|c| c.checked_add(HEADER_BYTES as u64));
    if expected != Some(bytes.len() as u64) {
        return Err(format!(
            "{} bytes, but the header announces {s} rows of {n} vertices",
            bytes.len()
        ));
    }
    let (s, n) = (s as usize, n as usize);
    let words = |from: usize, count: usize| {
        bytes[from..from + 4 * count]
            .chunks_exact(4)
            .map(|c| [c[0], c[1], c[2], c[3]])
    };
    let sources: Vec<u32> = words(HEADER_BYTES, s).map(u32::from_le_bytes).collect();
    let data: Vec<f32> = words(HEADER_BYTES + 4 * s, s * n)
        .map(f32::from_le_bytes)
        .collect();
    GeodesicRows::from_parts(shape, key, n, sources, data)
}

#[cfg(test)]
mod tests {
    use super::*;
    use bfm_mesh::Point3;

    fn square() -> TriMesh {
        TriMesh::new(
            vec![
                Point3::new(0.0, 0.0, 0.0),
                Point3::new(1.0, 0.0, 0.0),
                Point3::new(1.0, 1.0, 0.0),
                Point3::new(0.0, 1.0, 0.0),
            ],
            vec![[0, 1, 2], [0, 2, 3]],
        )
        .unwrap()
    }

    #[test]
    fn rows_hold_distances_from_sorted_sources() {
        let rows = GeodesicRows::compute("sq", &square(), &[3, 1, 3]).unwrap();
        assert_eq!(rows.sources(), &[1, 3]);
        assert!(rows.row(0).is_none());
        assert!((rows.distance(1, 3).unwrap() - 2f32.sqrt()).abs() < 1e-6);
        assert_eq!(rows.distance(3, 3), Some(0.0));
        assert_eq!(rows.distance(3, 4), None);
    }

    #[test]
    fn file_bytes_round_trip_and_corruption_is_reported() {
        let rows = GeodesicRows::compute("sq", &square(), &[0, 2]).unwrap();
        let dir = std::env::temp_dir().join(format!("bfm-eval-rows-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("sq.bin");
        rows.write(&path).unwrap();
        assert_eq!(GeodesicRows::read(&path, "sq").unwrap().unwrap(), rows);
        let mut bytes = std::fs::read(&path).unwrap();
        assert!(parse(&bytes[..bytes.len() - 1], "sq")
            .unwrap_err()
            .contains("bytes"));
        bytes[0] = b'X';
        assert!(parse(&bytes, "sq").unwrap_err().contains("version"));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn mesh_key_sees_coordinates_and_faces() {
        let a = square();
        let mut v = a.vertices().to_vec();
        v[2].z = 1e-9;
        let moved = a.with_vertices(v).unwrap();
        let flipped = TriMesh::new(a.vertices().to_vec(), vec![[0, 1, 3], [1, 2, 3]]).unwrap();
        assert_eq!(mesh_key(&a), mesh_key(&square()));
        assert_ne!(mesh_key(&a), mesh_key(&moved));
        assert_ne!(mesh_key(&a), mesh_key(&flipped));
    }
}
