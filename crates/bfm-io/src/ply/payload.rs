//! Decoding the PLY payload element by element with `ply-rs`.

use bfm_mesh::TriMesh;
use ply_rs::parser::Parser;
use ply_rs::ply::{ElementDef, Encoding, Property, PropertyAccess};

use super::header::{self, FACE_LISTS};
use crate::error::{one_line, IoError, IoErrorKind};
use crate::polygons::{finite_vertex, Polygons};
use crate::text::Cursor;

/// Parses a whole PLY file.
pub(crate) fn read_mesh(bytes: &[u8]) -> Result<TriMesh, IoError> {
    let mut cursor = Cursor::new(bytes, None);
    let header = header::parse(&mut cursor)?;
    let mut body = match header.encoding {
        Encoding::Ascii => Body::Ascii(cursor),
        Encoding::BinaryLittleEndian => Body::Binary {
            bytes: cursor.after_line(),
            big_endian: false,
        },
        Encoding::BinaryBigEndian => Body::Binary {
            bytes: cursor.after_line(),
            big_endian: true,
        },
    };
    let mut vertices = Vec::new();
    let mut polygons = Polygons::with_capacity(0);
    for element in &header.elements {
        match element.name.as_str() {
            "vertex" => body.read_rows(element, |i, row: VertexRow, line| {
                vertices.push(finite_vertex(row.0, i, line)?);
                Ok(())
            })?,
            "face" => {
                body.read_rows(element, |_, row: FaceRow, line| polygons.push(&row.0, line))?
            }
            _ => body.read_rows(element, |_, _: SkipRow, _| Ok(()))?,
        }
    }
    body.finish()?;
    polygons.into_mesh(vertices)
}

/// The payload still to be read.
enum Body<'a> {
    /// One element per (non-blank) line.
    Ascii(Cursor<'a>),
    /// Packed binary elements.
    Binary { bytes: &'a [u8], big_endian: bool },
}

impl Body<'_> {
    /// Reads the `def.count` entries of one element, handing each to `each` with its
    /// index and (ASCII only) line.
    fn read_rows<E: PropertyAccess>(
        &mut self,
        def: &ElementDef,
        mut each: impl FnMut(usize, E, Option<usize>) -> Result<(), IoError>,
    ) -> Result<(), IoError> {
        let parser = Parser::<E>::new();
        let which = |i: usize| format!("{} {i} of {}", def.name, def.count);
        for i in 0..def.count {
            match self {
                Body::Ascii(cursor) => {
                    if !cursor.next_line() {
                        return Err(cursor.error(IoErrorKind::Truncated(which(i))));
                    }
                    let row = std::str::from_utf8(cursor.rest_of_line())
                        .map_err(|_| "the line is not valid UTF-8".to_string())
                        .and_then(|text| {
                            parser
                                .read_ascii_element(text, def)
                                .map_err(|e| one_line(&e.to_string()))
                        })
                        .map_err(|message| {
                            cursor.error(IoErrorKind::Malformed(format!("{}: {message}", which(i))))
                        })?;
                    each(i, row, Some(cursor.line()))?;
                }
                Body::Binary { bytes, big_endian } => {
                    let row = if *big_endian {
                        parser.read_big_endian_element(bytes, def)
                    } else {
                        parser.read_little_endian_element(bytes, def)
                    };
                    // A failed read of a byte slice consumes it: empty means truncated.
                    let row = row.map_err(|e| {
                        IoError::new(if bytes.is_empty() {
                            IoErrorKind::Truncated(which(i))
                        } else {
                            IoErrorKind::Malformed(format!(
                                "{}: {}",
                                which(i),
                                one_line(&e.to_string())
                            ))
                        })
                    })?;
                    each(i, row, None)?;
                }
            }
        }
        Ok(())
    }

    /// Fails if data follows the last element.
    fn finish(mut self) -> Result<(), IoError> {
        match &mut self {
            Body::Ascii(cursor) => match cursor.next_line() {
                true => Err(cursor.error(IoErrorKind::Malformed(
                    "unexpected data after the last element".into(),
                ))),
                false => Ok(()),
            },
            Body::Binary { bytes, .. } if !bytes.is_empty() => {
                Err(IoError::new(IoErrorKind::Malformed(format!(
                    "{} bytes of unexpected data after the last element",
                    bytes.len()
                ))))
            }
            Body::Binary { .. } => Ok(()),
        }
    }
}

/// The coordinates of one `vertex` entry.
struct VertexRow([f64; 3]);

impl PropertyAccess for VertexRow {
    fn new() -> Self {
        Self([f64::NAN; 3])
    }

    fn set_property(&mut self, name: String, property: Property) {
        let axis = match name.as_str() {
            "x" => 0,
            "y" => 1,
            "z" => 2,
            _ => return,
        };
        self.0[axis] = match property {
            Property::Char(v) => v.into(),
            Property::UChar(v) => v.into(),
            Property::Short(v) => v.into(),
            Property::UShort(v) => v.into(),
            Property::Int(v) => v.into(),
            Property::UInt(v) => v.into(),
            Property::Float(v) => v.into(),
            Property::Double(v) => v,
            // The header check guarantees scalar coordinates.
            _ => f64::NAN,
        };
    }
}

/// The corner indices of one `face` entry.
struct FaceRow(Vec<i64>);

impl PropertyAccess for FaceRow {
    fn new() -> Self {
        Self(Vec::new())
    }

    fn set_property(&mut self, name: String, property: Property) {
        if !FACE_LISTS.contains(&name.as_str()) {
            return;
        }
        self.0 = match property {
            Property::ListChar(v) => v.into_iter().map(i64::from).collect(),
            Property::ListUChar(v) => v.into_iter().map(i64::from).collect(),
            Property::ListShort(v) => v.into_iter().map(i64::from).collect(),
            Property::ListUShort(v) => v.into_iter().map(i64::from).collect(),
            Property::ListInt(v) => v.into_iter().map(i64::from).collect(),
            Property::ListUInt(v) => v.into_iter().map(i64::from).collect(),
            // The header check guarantees an integer list.
            _ => Vec::new(),
        };
    }
}

/// An entry of an element this crate does not use.
struct SkipRow;

impl PropertyAccess for SkipRow {
    fn new() -> Self {
        SkipRow
    }
}
