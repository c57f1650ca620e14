//! Writing PLY files.

use std::io::{BufWriter, Write};

use bfm_mesh::{Point3, Shape, TriMesh};

use crate::error::{IoError, IoErrorKind};
use crate::number::write_values;
use crate::polygons::parts_of;

/// How the payload of a written PLY file is encoded.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlyEncoding {
    /// Human-readable text, exact (round-trip) coordinates.
    Ascii,
    /// Binary, least significant byte first (the common choice).
    BinaryLittleEndian,
    /// Binary, most significant byte first.
    BinaryBigEndian,
}

/// Writes `mesh` as PLY, with one `[red, green, blue]` color per vertex if given.
pub fn write<W: Write>(
    writer: W,
    mesh: &TriMesh,
    colors: Option<&[[u8; 3]]>,
    encoding: PlyEncoding,
) -> Result<(), IoError> {
    write_parts(writer, mesh.vertices(), mesh.faces(), colors, encoding)
}

/// Writes a mesh, or a point cloud (a `vertex` element and no `face` element), as PLY.
pub fn write_shape<W: Write>(
    writer: W,
    shape: &Shape,
    colors: Option<&[[u8; 3]]>,
    encoding: PlyEncoding,
) -> Result<(), IoError> {
    let (vertices, faces) = parts_of(shape);
    write_parts(writer, vertices, faces, colors, encoding)
}

fn write_parts<W: Write>(
    writer: W,
    vertices: &[Point3<f64>],
    faces: &[[u32; 3]],
    colors: Option<&[[u8; 3]]>,
    encoding: PlyEncoding,
) -> Result<(), IoError> {
    if let Some(colors) = colors {
        if colors.len() != vertices.len() {
            return Err(IoError::new(IoErrorKind::SizeMismatch {
                what: "vertex colors",
                found: colors.len(),
                expected: vertices.len(),
            }));
        }
    }
    let mut out = BufWriter::new(writer);
    let format = match encoding {
        PlyEncoding::Ascii => "ascii",
        PlyEncoding::BinaryLittleEndian => "binary_little_endian",
        PlyEncoding::BinaryBigEndian => "binary_big_endian",
    };
    writeln!(out, "ply\nformat {format} 1.0\ncomment written by bfm-io")?;
    writeln!(out, "element vertex {}", vertices.len())?;
    for axis in ["x", "y", "z"] {
        writeln!(out, "property double {axis}")?;
    }
    if colors.is_some() {
        for channel in ["red", "green", "blue"] {
            writeln!(out, "property uchar {channel}")?;
        }
    }
    if !faces.is_empty() {
        writeln!(out, "element face {}", faces.len())?;
        writeln!(out, "property list uchar uint vertex_indices")?;
    }
    writeln!(out, "end_header")?;
    let color = |v: usize| colors.map(|c| c[v]);
    match encoding {
        PlyEncoding::Ascii => {
            for (v, p) in vertices.iter().enumerate() {
                write_values(&mut out, p.coords.as_slice())?;
                if let Some([r, g, b]) = color(v) {
                    write!(out, " {r} {g} {b}")?;
                }
                out.write_all(b"\n")?;
            }
            for [a, b, c] in faces {
                writeln!(out, "3 {a} {b} {c}")?;
            }
        }
        PlyEncoding::BinaryLittleEndian | PlyEncoding::BinaryBigEndian => {
            let big = encoding == PlyEncoding::BinaryBigEndian;
            for (v, p) in vertices.iter().enumerate() {
                for &x in p.coords.iter() {
                    out.write_all(&if big {
                        x.to_be_bytes()
                    } else {
                        x.to_le_bytes()
                    })?;
                }
                if let Some(rgb) = color(v) {
                    out.write_all(&rgb)?;
                }
            }
            for face in faces {
                out.write_all(&[3])?;
                for &i in face {
                    out.write_all(&if big {
                        i.to_be_bytes()
                    } else {
                        i.to_le_bytes()
                    })?;
                }
            }
        }
    }
    out.flush()?;
    Ok(())
}
