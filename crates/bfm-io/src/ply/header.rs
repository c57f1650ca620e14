//! The PLY header, parsed here (line by line, with checked numbers) into `ply-rs` element
//! definitions, and validated for what a triangle mesh needs.

use ply_rs::ply::{Addable, ElementDef, Encoding, PropertyDef, PropertyType, ScalarType};

use crate::error::{show_token, IoError, IoErrorKind};
use crate::sniff;
use crate::text::Cursor;

/// Names accepted for the face index list.
pub(crate) const FACE_LISTS: [&str; 2] = ["vertex_indices", "vertex_index"];

/// A parsed header: payload encoding and elements in file order.
pub(crate) struct Header {
    pub(crate) encoding: Encoding,
    pub(crate) elements: Vec<ElementDef>,
}

/// Parses the header of the file `bytes`; `cursor` then stands on the `end_header` line.
pub(crate) fn parse(cursor: &mut Cursor<'_>, bytes: &[u8]) -> Result<Header, IoError> {
    if !cursor.next_line() {
        return Err(cursor.error(IoErrorKind::Truncated("a PLY header".into())));
    }
    if cursor.token() != Some(b"ply") || cursor.token().is_some() {
        let message = format!(
            "expected `ply` on the first line{}",
            sniff::hint(bytes, Some(sniff::Kind::Ply))
        );
        return Err(malformed(cursor, message));
    }
    let mut encoding = None;
    let mut elements: Vec<ElementDef> = Vec::new();
    loop {
        if !cursor.next_line() {
            return Err(cursor.error(IoErrorKind::Truncated("`end_header`".into())));
        }
        match cursor.token().unwrap_or_default() {
            b"format" => encoding = Some(format(cursor, cursor.clone().token())?),
            b"comment" | b"obj_info" => {}
            b"element" => {
                let name = name(cursor, cursor.clone().token())?;
                cursor.token();
                if elements.iter().any(|e| e.name == name) {
                    return Err(malformed(cursor, format!("element `{name}` defined twice")));
                }
                let mut element = ElementDef::new(name);
                element.count = usize::try_from(cursor.u64("an element count")?)
                    .map_err(|_| malformed(cursor, "element count too large".into()))?;
                elements.push(element);
            }
            b"property" => {
                let Some(element) = elements.last_mut() else {
                    return Err(malformed(cursor, "property before any element".into()));
                };
                let data_type = match cursor.token().unwrap_or_default() {
                    b"list" => {
                        let count = scalar(cursor, cursor.clone().token())?;
                        cursor.token();
                        if matches!(count, ScalarType::Float | ScalarType::Double) {
                            return Err(malformed(cursor, "list length must be an integer".into()));
                        }
                        let item = scalar(cursor, cursor.clone().token())?;
                        cursor.token();
                        PropertyType::List(count, item)
                    }
                    other => PropertyType::Scalar(scalar(cursor, Some(other))?),
                };
                let name = name(cursor, cursor.clone().token())?;
                if element.properties.contains_key(&name) {
                    return Err(malformed(
                        cursor,
                        format!("property `{name}` defined twice"),
                    ));
                }
                element.properties.add(PropertyDef::new(name, data_type));
            }
            b"end_header" => break,
            other => {
                let message = format!("unknown header keyword `{}`", show_token(other));
                return Err(malformed(cursor, message));
            }
        }
    }
    let Some(encoding) = encoding else {
        return Err(malformed(cursor, "the header has no `format` line".into()));
    };
    let header = Header { encoding, elements };
    validate(&header).map_err(|kind| cursor.error(kind))?;
    Ok(header)
}

/// Checks that the header describes a triangle mesh or a point cloud (no `face` element)
/// this crate can read.
fn validate(header: &Header) -> Result<(), IoErrorKind> {
    let element = |name: &str| {
        header
            .elements
            .iter()
            .find(|e| e.name == name)
            .ok_or_else(|| IoErrorKind::Malformed(format!("the header has no `{name}` element")))
    };
    let vertex = element("vertex")?;
    for axis in ["x", "y", "z"] {
        match vertex.properties.get(axis).map(|p| &p.data_type) {
            Some(PropertyType::Scalar(_)) => {}
            _ => {
                return Err(IoErrorKind::MissingProperty {
                    element: "vertex".into(),
                    property: format!("`{axis}` (a number)"),
                })
            }
        }
    }
    let lists: Vec<_> = match header.elements.iter().find(|e| e.name == "face") {
        Some(face) => FACE_LISTS
            .iter()
            .filter_map(|n| face.properties.get(*n))
            .collect(),
        None => return check_properties(header),
    };
    match lists.as_slice() {
        [p] => match p.data_type {
            PropertyType::List(_, ScalarType::Float | ScalarType::Double)
            | PropertyType::Scalar(_) => {
                return Err(IoErrorKind::Malformed(format!(
                    "face property `{}` must be a list of integers",
                    p.name
                )))
            }
            PropertyType::List(..) => {}
        },
        [] => {
            return Err(IoErrorKind::MissingProperty {
                element: "face".into(),
                property: "`vertex_indices` or `vertex_index`".into(),
            })
        }
        _ => {
            return Err(IoErrorKind::Malformed(
                "face has both `vertex_indices` and `vertex_index`".into(),
            ))
        }
    }
    check_properties(header)
}

/// Checks that every element with entries has properties.
fn check_properties(header: &Header) -> Result<(), IoErrorKind> {
    if let Some(e) = header
        .elements
        .iter()
        .find(|e| e.count > 0 && e.properties.is_empty())
    {
        return Err(IoErrorKind::Malformed(format!(
            "element `{}` has {} entries but no properties",
            e.name, e.count
        )));
    }
    Ok(())
}

fn format(cursor: &Cursor<'_>, token: Option<&[u8]>) -> Result<Encoding, IoError> {
    match token.unwrap_or_default() {
        b"ascii" => Ok(Encoding::Ascii),
        b"binary_little_endian" => Ok(Encoding::BinaryLittleEndian),
        b"binary_big_endian" => Ok(Encoding::BinaryBigEndian),
        other => Err(cursor.error(IoErrorKind::Unsupported(format!(
            "PLY format `{}`",
            show_token(other)
        )))),
    }
}

fn scalar(cursor: &Cursor<'_>, token: Option<&[u8]>) -> Result<ScalarType, IoError> {
    Ok(match token.unwrap_or_default() {
        b"char" | b"int8" => ScalarType::Char,
        b"uchar" | b"uint8" => ScalarType::UChar,
        b"short" | b"int16" => ScalarType::Short,
        b"ushort" | b"uint16" => ScalarType::UShort,
        b"int" | b"int32" => ScalarType::Int,
        b"uint" | b"uint32" => ScalarType::UInt,
        b"float" | b"float32" => ScalarType::Float,
        b"double" | b"float64" => ScalarType::Double,
        other => {
            let message = format!("unknown property type `{}`", show_token(other));
            return Err(malformed(cursor, message));
        }
    })
}

/// An element or property name: letters, digits, `_` and `-`.
fn name(cursor: &Cursor<'_>, token: Option<&[u8]>) -> Result<String, IoError> {
    match token {
        Some(t)
            if t.iter()
                .all(|b| b.is_ascii_alphanumeric() || b"_-".contains(b)) =>
        {
            Ok(String::from_utf8_lossy(t).into_owned())
        }
        Some(t) => Err(malformed(
            cursor,
            format!("invalid name `{}`", show_token(t)),
        )),
        None => Err(malformed(cursor, "missing name".into())),
    }
}

fn malformed(cursor: &Cursor<'_>, message: String) -> IoError {
    cursor.error(IoErrorKind::Malformed(message))
}
