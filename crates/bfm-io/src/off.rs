//! ASCII OFF (Object File Format) meshes.
//!
//! Reading accepts `#` comments and blank lines anywhere, the `OFF`, `COFF`, `NOFF`,
//! `CNOFF`, `STOFF`, ... keywords (extra per-vertex columns such as normals or colors are
//! skipped), a missing keyword, counts on the keyword's line or on the next one,
//! polygon faces ([triangulated](crate#polygon-faces)) and trailing per-face
//! color values (ignored), a leading UTF-8 byte-order mark and `\n`, `\r\n` or `\r`
//! line breaks. It rejects binary OFF and dimensions other than 3. Writing produces
//! plain `OFF` with exact (round-trip) coordinates.

use std::io::{BufWriter, Read, Write};

use bfm_mesh::{Point3, Shape, TriMesh};

use crate::error::{plural, show_token, IoError, IoErrorKind};
use crate::number::{parse_u64, write_values};
use crate::polygons::{finite_vertex, mesh_of, parts_of, Polygons};
use crate::sniff;
use crate::text::Cursor;

/// Reads an OFF mesh from `reader`.
pub fn read<R: Read>(mut reader: R) -> Result<TriMesh, IoError> {
    let mut bytes = Vec::new();
    reader.read_to_end(&mut bytes)?;
    parse(&bytes)
}

/// Parses an OFF mesh held in memory; a file with vertices and no faces is an error
/// ([`parse_shape`] reads it as a point cloud).
pub fn parse(bytes: &[u8]) -> Result<TriMesh, IoError> {
    parse_shape(bytes).and_then(mesh_of)
}

/// Parses an OFF file held in memory: a mesh, or a point cloud when the header announces
/// no faces.
pub fn parse_shape(bytes: &[u8]) -> Result<Shape, IoError> {
    let mut cursor = Cursor::new(bytes, Some(b'#'));
    let (n_vertices, n_faces) = header(&mut cursor, bytes)?;
    let mut vertices = Vec::with_capacity(n_vertices.min(bytes.len() / 6));
    for v in 0..n_vertices {
        next_line(&mut cursor, || format!("vertex {v} of {n_vertices}"))?;
        let xyz = [
            cursor.f64("a coordinate")?,
            cursor.f64("a coordinate")?,
            cursor.f64("a coordinate")?,
        ];
        vertices.push(finite_vertex(xyz, v, Some(cursor.line()))?);
    }
    let mut polygons = Polygons::with_capacity(n_faces.min(bytes.len() / 8));
    let mut corners = Vec::new();
    for f in 0..n_faces {
        next_line(&mut cursor, || format!("face {f} of {n_faces}"))?;
        let size = cursor.u64("a face size")?;
        corners.clear();
        for _ in 0..size {
            let index = cursor.u64("a vertex index")?;
            corners.push(i64::try_from(index).unwrap_or(i64::MAX));
        }
        polygons.push(&corners, Some(cursor.line()))?;
    }
    if cursor.next_line() {
        return Err(cursor.error(IoErrorKind::Malformed(format!(
            "unexpected data after the {} announced in the header",
            plural(n_faces, "face", "faces")
        ))));
    }
    polygons.into_shape(vertices)
}

/// Parses the keyword and the vertex and face counts of the file `bytes`.
fn header(cursor: &mut Cursor<'_>, bytes: &[u8]) -> Result<(usize, usize), IoError> {
    next_line(cursor, || "the OFF header".to_string())?;
    let keyword = cursor.clone().token().unwrap_or_default();
    // Without a keyword the first line holds the counts.
    if parse_u64(keyword).is_none() {
        check_keyword(cursor, keyword, bytes)?;
        cursor.token();
        if cursor.clone().token().is_none() {
            next_line(cursor, || "the vertex and face counts".to_string())?;
        }
    }
    let n_vertices = count(cursor, "the vertex count")?;
    let n_faces = count(cursor, "the face count")?;
    Ok((n_vertices, n_faces))
}

/// Accepts `[ST][C][N]OFF` keywords; rejects `4OFF`, `nOFF` and anything else (saying
/// what the file `bytes` look like instead).
fn check_keyword(cursor: &Cursor<'_>, keyword: &[u8], bytes: &[u8]) -> Result<(), IoError> {
    let Some(prefix) = keyword.strip_suffix(b"OFF") else {
        return Err(cursor.error(IoErrorKind::Malformed(format!(
            "expected an `OFF` header, found `{}`{}",
            show_token(keyword),
            sniff::hint(bytes, Some(sniff::Kind::Off))
        ))));
    };
    if prefix.iter().all(|b| b"STCN".contains(b)) {
        Ok(())
    } else {
        Err(cursor.error(IoErrorKind::Unsupported(format!(
            "OFF variant `{}` (only 3-D OFF is read)",
            show_token(keyword)
        ))))
    }
}

/// A count from the header, as `usize` within the `u32` index range.
fn count(cursor: &mut Cursor<'_>, what: &'static str) -> Result<usize, IoError> {
    let n = cursor.u64(what)?;
    match usize::try_from(n) {
        Ok(n) if n <= u32::MAX as usize => Ok(n),
        _ => Err(cursor.error(IoErrorKind::Malformed(format!(
            "count {n} exceeds the supported 2^32 - 1"
        )))),
    }
}

/// Moves to the next non-blank line, or fails with "file ends early".
fn next_line(cursor: &mut Cursor<'_>, expected: impl FnOnce() -> String) -> Result<(), IoError> {
    if cursor.next_line() {
        Ok(())
    } else {
        Err(cursor.error(IoErrorKind::Truncated(expected())))
    }
}

/// Writes `mesh` as ASCII OFF.
pub fn write<W: Write>(writer: W, mesh: &TriMesh) -> Result<(), IoError> {
    write_parts(writer, mesh.vertices(), mesh.faces())
}

/// Writes a mesh or a point cloud (no faces) as ASCII OFF.
pub fn write_shape<W: Write>(writer: W, shape: &Shape) -> Result<(), IoError> {
    let (vertices, faces) = parts_of(shape);
    write_parts(writer, vertices, faces)
}

fn write_parts<W: Write>(
    writer: W,
    vertices: &[Point3<f64>],
    faces: &[[u32; 3]],
) -> Result<(), IoError> {
    let mut out = BufWriter::new(writer);
    writeln!(out, "OFF\n{} {} 0", vertices.len(), faces.len())?;
    for p in vertices {
        write_values(&mut out, p.coords.as_slice())?;
        out.write_all(b"\n")?;
    }
    for [a, b, c] in faces {
        writeln!(out, "3 {a} {b} {c}")?;
    }
    out.flush()?;
    Ok(())
}
