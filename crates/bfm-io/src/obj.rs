//! Wavefront OBJ meshes (positions and faces only).
//!
//! Reading keeps the file's vertex order, so vertex `i` of the mesh is the `i`-th `v`
//! statement: correspondence files stay valid. Faces may use `v`, `v/vt`, `v//vn` or
//! `v/vt/vn` corners and negative (relative) indices; polygons are
//! [triangulated](crate#polygon-faces). Statements without triangle geometry (`vt`,
//! `vn`, `g`, `o`, `s`, `usemtl`, `l`, `p`, ...) are skipped. Extra per-vertex values
//! (`w`, colors) are ignored. A leading UTF-8 byte-order mark is skipped and lines may
//! end in `\n`, `\r\n` or `\r`. A file without any `v` or `f` line is reported as not
//! being OBJ, saying what it looks like (an OFF or PLY mesh, binary data, ...).
//!
//! This is a small dedicated parser rather than `tobj`, because `tobj` renumbers
//! vertices in order of first use by a face and drops unreferenced ones, which would
//! break vertex correspondences, and its errors carry no line numbers.

use std::io::{BufWriter, Read, Write};

use bfm_mesh::{Point3, Shape, TriMesh};

use crate::error::{IoError, IoErrorKind};
use crate::number::{parse_i64, write_values};
use crate::polygons::{finite_vertex, mesh_of, parts_of, Polygons};
use crate::sniff;
use crate::text::Cursor;

/// Reads an OBJ mesh from `reader`.
pub fn read<R: Read>(mut reader: R) -> Result<TriMesh, IoError> {
    let mut bytes = Vec::new();
    reader.read_to_end(&mut bytes)?;
    parse(&bytes)
}

/// Parses an OBJ mesh held in memory; a file with `v` lines and no `f` lines is an error
/// ([`parse_shape`] reads it as a point cloud).
pub fn parse(bytes: &[u8]) -> Result<TriMesh, IoError> {
    parse_shape(bytes).and_then(mesh_of)
}

/// Parses an OBJ file held in memory: a mesh, or a point cloud when it has `v` lines and
/// no `f` lines.
pub fn parse_shape(bytes: &[u8]) -> Result<Shape, IoError> {
    let mut vertices = Vec::new();
    let mut polygons = Polygons::with_capacity(0);
    let mut corners = Vec::new();
    let mut cursor = Cursor::new(bytes, Some(b'#'));
    while cursor.next_line() {
        match cursor.token() {
            Some(b"v") => {
                let xyz = [
                    cursor.f64("a coordinate")?,
                    cursor.f64("a coordinate")?,
                    cursor.f64("a coordinate")?,
                ];
                vertices.push(finite_vertex(xyz, vertices.len(), Some(cursor.line()))?);
            }
            Some(b"f") => {
                corners.clear();
                while let Some(corner) = cursor.token() {
                    let position = corner.split(|&b| b == b'/').next().unwrap_or_default();
                    let index =
                        parse_i64(position).ok_or_else(|| cursor.bad("a vertex index", corner))?;
                    corners.push(match index {
                        0 => {
                            return Err(cursor.error(IoErrorKind::Malformed(
                                "vertex index 0 (OBJ indices start at 1)".to_string(),
                            )))
                        }
                        i if i > 0 => i - 1,
                        i => (vertices.len() as i64).saturating_add(i),
                    });
                }
                polygons.push(&corners, Some(cursor.line()))?;
            }
            _ => {}
        }
    }
    if vertices.is_empty() && polygons.len() == 0 {
        return Err(IoError::new(IoErrorKind::Malformed(format!(
            "the file has no `v` (vertex) or `f` (face) lines, so it is not an OBJ mesh{}",
            sniff::hint(bytes, Some(sniff::Kind::Obj))
        ))));
    }
    polygons.into_shape(vertices)
}

/// Writes `mesh` as OBJ (`v` and `f` statements, 1-based indices).
pub fn write<W: Write>(writer: W, mesh: &TriMesh) -> Result<(), IoError> {
    write_parts(writer, mesh.vertices(), mesh.faces())
}

/// Writes a mesh or a point cloud (`v` statements only) as OBJ.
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
    for p in vertices {
        out.write_all(b"v ")?;
        write_values(&mut out, p.coords.as_slice())?;
        out.write_all(b"\n")?;
    }
    for [a, b, c] in faces {
        writeln!(out, "f {} {} {}", a + 1, b + 1, c + 1)?;
    }
    out.flush()?;
    Ok(())
}
