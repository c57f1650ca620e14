//! Geodesic distance rows of one shape from its ground-truth vertices, and their file
//! format.
//!
//! File layout (all little endian): the magic `BFMGEOD2`; `u64` key of the solver options;
//! `u64` [`mesh_key`]; `u64` vertex count `n`; `u64` source count `s`; `u64` checksum;
//! `s` × `u32` source vertices (ascending); `s × n` × `f32` distances, row `k` from
//! source `k`. The checksum is a 64-bit FNV-1a over the four header words before it and
//! every byte after it, taken 8 bytes (one little-endian word) at a time, so a file
//! overwritten or damaged anywhere is detected on load. Files of the first version
//! (`BFMGEOD1`, no checksum) are reported as stale and recomputed.

use std::io::{BufWriter, Write};
use std::path::Path;

use bfm_geodesic::{distance_rows, FastMarching, FastMarchingOptions, Source};
use bfm_mesh::TriMesh;

use crate::error::EvalError;

const MAGIC: &[u8; 8] = b"BFMGEOD2";
/// The magics of earlier versions of the format, which are recomputed.
const OLD_MAGICS: [&[u8; 8]; 1] = [b"BFMGEOD1"];
/// Magic, four header words, checksum.
const HEADER_BYTES: usize = 8 + 5 * 8;
/// Where the checksum sits: after the magic and the four header words.
const CHECKSUM_AT: usize = 8 + 4 * 8;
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

    /// Hashes `bytes` one little-endian 8-byte word at a time (the tail byte by byte):
    /// eight times fewer multiplications than [`Fnv::bytes`] for the distance payload.
    fn words(mut self, bytes: &[u8]) -> Self {
        let mut chunks = bytes.chunks_exact(8);
        for chunk in &mut chunks {
            let mut word = [0u8; 8];
            word.copy_from_slice(chunk);
            self.0 ^= u64::from_le_bytes(word);
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
        self.bytes(chunks.remainder())
    }
}

/// The checksum of a rows file: header words before the checksum, and the payload after it.
fn file_checksum(header: &[u8], payload: &[u8]) -> u64 {
    Fnv::new().words(header).words(payload).0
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

    /// Checks that the distances are ones a solver writes: none NaN or negative, and each
    /// row zero at its source vertex (`+∞` marks vertices no source reaches; see
    /// [`GeodesicRows::check_reach`]).
    pub fn check_values(&self) -> Result<(), String> {
        for (k, &source) in self.sources.iter().enumerate() {
            let row = &self.data[k * self.n_vertices..(k + 1) * self.n_vertices];
            if let Some(v) = row.iter().position(|d| d.is_nan() || *d < 0.0) {
                return Err(format!(
                    "distance from vertex {source} to vertex {v} is {}",
                    row[v]
                ));
            }
            let at_source = row[source as usize];
            if at_source != 0.0 {
                return Err(format!(
                    "distance from vertex {source} to itself is {at_source}, not 0"
                ));
            }
        }
        Ok(())
    }

    /// Checks that each row is finite exactly on the connected component of its source in
    /// `mesh` (the mesh the rows are meant for): fast marching reaches every vertex of the
    /// source's component and no other.
    pub fn check_reach(&self, mesh: &TriMesh) -> Result<(), String> {
        if mesh.n_vertices() != self.n_vertices {
            return Err(format!(
                "{} vertices, the mesh has {}",
                self.n_vertices,
                mesh.n_vertices()
            ));
        }
        let components = mesh.components();
        for (k, &source) in self.sources.iter().enumerate() {
            let row = &self.data[k * self.n_vertices..(k + 1) * self.n_vertices];
            let home = components.label(source as usize);
            let wrong = row
                .iter()
                .enumerate()
                .position(|(v, d)| d.is_finite() != (components.label(v) == home));
            if let Some(v) = wrong {
                return Err(format!(
                    "distance from vertex {source} to vertex {v} is {}, but the vertices are {}",
                    row[v],
                    if components.label(v) == home {
                        "connected"
                    } else {
                        "in different components"
                    }
                ));
            }
        }
        Ok(())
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
        let mut header = Vec::with_capacity(HEADER_BYTES);
        header.extend_from_slice(MAGIC);
        for x in [
            solver_key(),
            self.mesh_key,
            self.n_vertices as u64,
            self.sources.len() as u64,
        ] {
            header.extend_from_slice(&x.to_le_bytes());
        }
        let mut payload = Vec::with_capacity(4 * (self.sources.len() + self.data.len()));
        for v in &self.sources {
            payload.extend_from_slice(&v.to_le_bytes());
        }
        for d in &self.data {
            payload.extend_from_slice(&d.to_le_bytes());
        }
        let checksum = file_checksum(&header[8..], &payload);
        header.extend_from_slice(&checksum.to_le_bytes());
        let mut out = BufWriter::new(std::fs::File::create(path)?);
        out.write_all(&header)?;
        out.write_all(&payload)?;
        out.flush()
    }

    /// Reads rows written by [`GeodesicRows::write`], naming them `shape`. `Ok(Err(reason))`
    /// when the file is readable but not a valid rows file of this format and solver: an
    /// earlier format version, a checksum that does not match the bytes (a damaged file),
    /// or distances that no solver writes (NaN, negative, or not zero at their source).
    pub fn read(path: &Path, shape: &str) -> Result<Result<Self, String>, EvalError> {
        let bytes = std::fs::read(path).map_err(|e| EvalError::file(path, e))?;
        Ok(parse(&bytes, shape))
    }
}

fn parse(bytes: &[u8], shape: &str) -> Result<GeodesicRows, String> {
    if bytes.len() >= 8 && OLD_MAGICS.iter().any(|m| &bytes[..8] == *m) {
        return Err("written by an earlier version of the cache format".into());
    }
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
    let stored = word(4);
    if file_checksum(&bytes[8..CHECKSUM_AT], &bytes[HEADER_BYTES..]) != stored {
        return Err("checksum mismatch: the file is damaged".into());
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
    let rows = GeodesicRows::from_parts(shape, key, n, sources, data)?;
    rows.check_values()?;
    Ok(rows)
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
        // Bytes overwritten in the distances, in the sources, in a header word.
        for at in [bytes.len() - 7, HEADER_BYTES + 1, 8 + 8 * 2] {
            let mut damaged = bytes.clone();
            damaged[at] ^= 0x5a;
            let why = parse(&damaged, "sq").unwrap_err();
            assert!(
                why.contains("checksum") || why.contains("bytes"),
                "byte {at}: {why}"
            );
        }
        let mut old = bytes.clone();
        old[..8].copy_from_slice(b"BFMGEOD1");
        assert!(parse(&old, "sq").unwrap_err().contains("earlier version"));
        bytes[0] = b'X';
        assert!(parse(&bytes, "sq").unwrap_err().contains("version"));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn distances_no_solver_writes_are_rejected_despite_a_valid_checksum() {
        let good = GeodesicRows::compute("sq", &square(), &[0, 2]).unwrap();
        let dir = std::env::temp_dir().join(format!("bfm-eval-values-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("sq.bin");
        let with = |k: usize, value: f32| {
            let mut data = good.data.clone();
            data[k] = value;
            let rows = GeodesicRows::from_parts("sq", good.mesh_key, 4, good.sources.clone(), data)
                .unwrap();
            rows.write(&path).unwrap();
            GeodesicRows::read(&path, "sq").unwrap().unwrap_err()
        };
        assert!(with(1, f32::NAN).contains("NaN"));
        assert!(with(5, -1.0).contains("-1"));
        assert!(with(0, 0.5).contains("not 0"));
        // Infinite distances only off the source's component.
        let mut data = good.data.clone();
        data[3] = f32::INFINITY;
        let rows =
            GeodesicRows::from_parts("sq", good.mesh_key, 4, good.sources.clone(), data).unwrap();
        assert!(rows.check_values().is_ok());
        assert!(rows
            .check_reach(&square())
            .unwrap_err()
            .contains("connected"));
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
