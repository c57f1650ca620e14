//! Decoding the PLY payload, ASCII or binary, element entry by element entry.
//!
//! Every property is decoded with its declared type and checked (range of integers,
//! list lengths), so a bad value is reported with the element entry, the property and,
//! for ASCII files, the line; for binary files, the byte offset.

use std::fmt;

use super::header::{self, ElementDef, Encoding, PropertyType, ScalarType, FACE_LISTS};
use crate::error::{plural, show_token, IoError, IoErrorKind};
use crate::number::{parse_f64, parse_i64};
use crate::polygons::{finite_vertex, Polygons};
use crate::text::Cursor;
use bfm_mesh::TriMesh;

/// Parses a whole PLY file.
pub(crate) fn read_mesh(bytes: &[u8]) -> Result<TriMesh, IoError> {
    let mut cursor = Cursor::new(bytes, None);
    let header = header::parse(&mut cursor, bytes)?;
    let mut body = match header.encoding {
        Encoding::Ascii => Body::Ascii(cursor),
        Encoding::BinaryLittleEndian | Encoding::BinaryBigEndian => {
            let data = cursor.after_line();
            Body::Binary {
                data,
                pos: 0,
                last: 0,
                start: bytes.len() - data.len(),
                big_endian: header.encoding == Encoding::BinaryBigEndian,
            }
        }
    };
    let mut vertices = Vec::new();
    let mut polygons = Polygons::with_capacity(0);
    let mut row = Row::default();
    for def in &header.elements {
        let plan = Plan::new(def);
        for index in 0..def.count {
            let entry = Entry { def, index };
            body.read_entry(&entry, &plan, &mut row)?;
            match plan.role {
                Role::Vertices => vertices.push(finite_vertex(row.xyz, index, body.line())?),
                Role::Faces => polygons.push(&row.corners, body.line())?,
                Role::Other => {}
            }
        }
    }
    body.finish()?;
    polygons.into_mesh(vertices)
}

/// One entry of an element, for messages: `vertex 3 of 100`.
struct Entry<'d> {
    def: &'d ElementDef,
    index: usize,
}

impl fmt::Display for Entry<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} {} of {}", self.def.name, self.index, self.def.count)
    }
}

/// What an element is used for.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Role {
    Vertices,
    Faces,
    Other,
}

/// What is kept of one property.
#[derive(Clone, Copy)]
enum Keep {
    Nothing,
    /// A vertex coordinate: 0, 1, 2 for `x`, `y`, `z`.
    Axis(usize),
    /// The corner list of a face.
    Corners,
}

/// How the properties of an element are used, in file order.
struct Plan {
    role: Role,
    keep: Vec<Keep>,
}

impl Plan {
    fn new(def: &ElementDef) -> Self {
        let role = match def.name.as_str() {
            "vertex" => Role::Vertices,
            "face" => Role::Faces,
            _ => Role::Other,
        };
        let keep = def
            .properties
            .iter()
            .map(|p| match (role, p.name.as_str()) {
                (Role::Vertices, "x") => Keep::Axis(0),
                (Role::Vertices, "y") => Keep::Axis(1),
                (Role::Vertices, "z") => Keep::Axis(2),
                (Role::Faces, n) if FACE_LISTS.contains(&n) => Keep::Corners,
                _ => Keep::Nothing,
            })
            .collect();
        Self { role, keep }
    }
}

/// The values kept from one entry.
#[derive(Default)]
struct Row {
    xyz: [f64; 3],
    corners: Vec<i64>,
}

/// A decoded value.
#[derive(Clone, Copy)]
enum Number {
    Int(i64),
    Float(f64),
}

impl Number {
    fn as_f64(self) -> f64 {
        match self {
            Number::Int(i) => i as f64,
            Number::Float(x) => x,
        }
    }
}

/// What a value is, for the messages: a property value, a list length or a list item.
#[derive(Clone, Copy)]
enum Slot {
    Value,
    Length,
    Item { k: usize, n: usize },
}

/// The PLY name of a type.
fn type_name(t: ScalarType) -> &'static str {
    match t {
        ScalarType::Char => "char",
        ScalarType::UChar => "uchar",
        ScalarType::Short => "short",
        ScalarType::UShort => "ushort",
        ScalarType::Int => "int",
        ScalarType::UInt => "uint",
        ScalarType::Float => "float",
        ScalarType::Double => "double",
    }
}

/// The range of an integer type; `None` for floating-point types.
fn int_range(t: ScalarType) -> Option<(i64, i64)> {
    Some(match t {
        ScalarType::Char => (i8::MIN.into(), i8::MAX.into()),
        ScalarType::UChar => (0, u8::MAX.into()),
        ScalarType::Short => (i16::MIN.into(), i16::MAX.into()),
        ScalarType::UShort => (0, u16::MAX.into()),
        ScalarType::Int => (i32::MIN.into(), i32::MAX.into()),
        ScalarType::UInt => (0, u32::MAX.into()),
        ScalarType::Float | ScalarType::Double => return None,
    })
}

/// Bytes per value of a type.
fn size_of(t: ScalarType) -> usize {
    match t {
        ScalarType::Char | ScalarType::UChar => 1,
        ScalarType::Short | ScalarType::UShort => 2,
        ScalarType::Int | ScalarType::UInt | ScalarType::Float => 4,
        ScalarType::Double => 8,
    }
}

/// The payload still to be read.
enum Body<'a> {
    /// One entry per (non-blank) line.
    Ascii(Cursor<'a>),
    /// Packed binary entries.
    Binary {
        data: &'a [u8],
        /// Bytes of `data` already read.
        pos: usize,
        /// Where in `data` the last value read starts.
        last: usize,
        /// Offset of `data` in the file.
        start: usize,
        big_endian: bool,
    },
}

impl Body<'_> {
    /// The line of the entry just read (ASCII only).
    fn line(&self) -> Option<usize> {
        match self {
            Body::Ascii(cursor) => Some(cursor.line()),
            Body::Binary { .. } => None,
        }
    }

    /// An error about `entry`: at its line (ASCII) or at the 0-based file offset of the
    /// last value read (binary).
    fn error(&self, entry: &Entry<'_>, message: String) -> IoError {
        match self {
            Body::Ascii(cursor) => {
                cursor.error(IoErrorKind::Malformed(format!("{entry}: {message}")))
            }
            Body::Binary { last, start, .. } => IoError::new(IoErrorKind::Malformed(format!(
                "{entry} (byte {}): {message}",
                start + last
            ))),
        }
    }

    /// Reads one entry, keeping into `row` what `plan` asks for.
    fn read_entry(&mut self, entry: &Entry<'_>, plan: &Plan, row: &mut Row) -> Result<(), IoError> {
        if let Body::Ascii(cursor) = self {
            if !cursor.next_line() {
                return Err(cursor.error(IoErrorKind::Truncated(entry.to_string())));
            }
        }
        row.corners.clear();
        for (property, &keep) in entry.def.properties.iter().zip(&plan.keep) {
            let name = property.name.as_str();
            match property.data_type {
                PropertyType::Scalar(t) => {
                    let value = self.value(entry, name, t, Slot::Value)?;
                    if let Keep::Axis(axis) = keep {
                        row.xyz[axis] = value.as_f64();
                    }
                }
                PropertyType::List(count_type, item_type) => {
                    let n = match self.value(entry, name, count_type, Slot::Length)? {
                        Number::Int(n) if n >= 0 => n as usize,
                        Number::Int(n) => {
                            let message =
                                format!("property `{name}` has a negative list length, {n}");
                            return Err(self.error(entry, message));
                        }
                        // The header check guarantees an integer length type.
                        Number::Float(_) => 0,
                    };
                    for k in 0..n {
                        let item = self.value(entry, name, item_type, Slot::Item { k, n })?;
                        if let (Keep::Corners, Number::Int(i)) = (keep, item) {
                            row.corners.push(i);
                        }
                    }
                }
            }
        }
        Ok(())
    }

    /// Reads one value of type `t`.
    fn value(
        &mut self,
        entry: &Entry<'_>,
        name: &str,
        t: ScalarType,
        slot: Slot,
    ) -> Result<Number, IoError> {
        match self {
            Body::Ascii(cursor) => {
                let Some(token) = cursor.token() else {
                    let message = match slot {
                        Slot::Item { k, n } => format!(
                            "property `{name}` has {n} entries, but the line ends after {k}"
                        ),
                        Slot::Value | Slot::Length => {
                            format!("the line ends before property `{name}`")
                        }
                    };
                    return Err(self.error(entry, message));
                };
                match ascii_value(token, t) {
                    Some(value) => Ok(value),
                    None => {
                        let what = match (int_range(t), slot) {
                            (None, _) => format!("a number ({})", type_name(t)),
                            (Some((_, hi)), Slot::Length) => {
                                format!("a list length from 0 to {hi} ({})", type_name(t))
                            }
                            (Some((lo, hi)), _) => {
                                format!("an integer from {lo} to {hi} ({})", type_name(t))
                            }
                        };
                        let message = format!(
                            "property `{name}`: expected {what}, found `{}`",
                            show_token(token)
                        );
                        Err(self.error(entry, message))
                    }
                }
            }
            Body::Binary {
                data,
                pos,
                last,
                big_endian,
                ..
            } => {
                let size = size_of(t);
                let Some(bytes) = data.get(*pos..*pos + size) else {
                    return Err(IoError::new(IoErrorKind::Truncated(entry.to_string())));
                };
                *last = *pos;
                *pos += size;
                Ok(binary_value(bytes, t, *big_endian))
            }
        }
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
            Body::Binary { data, pos, .. } if *pos < data.len() => {
                Err(IoError::new(IoErrorKind::Malformed(format!(
                    "{} of unexpected data after the last element",
                    plural(data.len() - *pos, "byte", "bytes")
                ))))
            }
            Body::Binary { .. } => Ok(()),
        }
    }
}

/// An ASCII token as a value of type `t`, if it is one.
fn ascii_value(token: &[u8], t: ScalarType) -> Option<Number> {
    match t {
        // Parsed as `f32`, exactly as a `float` is stored in a binary file.
        ScalarType::Float => {
            let x: f32 = std::str::from_utf8(token).ok()?.parse().ok()?;
            Some(Number::Float(x.into()))
        }
        ScalarType::Double => parse_f64(token).map(Number::Float),
        _ => {
            let (lo, hi) = int_range(t)?;
            parse_i64(token)
                .filter(|i| (lo..=hi).contains(i))
                .map(Number::Int)
        }
    }
}

/// A binary value of type `t` from its `size_of(t)` bytes.
fn binary_value(bytes: &[u8], t: ScalarType, big_endian: bool) -> Number {
    macro_rules! decode {
        ($ty:ty) => {{
            let raw = bytes.try_into().unwrap_or_default();
            if big_endian {
                <$ty>::from_be_bytes(raw)
            } else {
                <$ty>::from_le_bytes(raw)
            }
        }};
    }
    match t {
        ScalarType::Char => Number::Int(decode!(i8).into()),
        ScalarType::UChar => Number::Int(decode!(u8).into()),
        ScalarType::Short => Number::Int(decode!(i16).into()),
        ScalarType::UShort => Number::Int(decode!(u16).into()),
        ScalarType::Int => Number::Int(decode!(i32).into()),
        ScalarType::UInt => Number::Int(decode!(u32).into()),
        ScalarType::Float => Number::Float(decode!(f32).into()),
        ScalarType::Double => Number::Float(decode!(f64)),
    }
}
