//! Decoding the PLY payload element by element with `ply-rs`, and naming what is wrong
//! where it fails.
//!
//! `ply-rs` decodes every entry with its declared types. An entry it rejects is walked
//! again here, value by value with the declared types, to name the element entry, the
//! property and the offending value, with the line (ASCII) or the file offset of the
//! value (binary). `ply-rs` reads ASCII list lengths as `usize`, without checking them
//! against their declared type, so an ASCII entry with a list longer than 127 (the
//! largest length every length type holds) is walked here as well.

use std::fmt;

use bfm_mesh::Shape;
use ply_rs::parser::Parser;
use ply_rs::ply::{ElementDef, Encoding, Property, PropertyAccess, PropertyType, ScalarType};

use super::header::{self, FACE_LISTS};
use crate::error::{plural, show_token, IoError, IoErrorKind};
use crate::number::{parse_f64, parse_i64};
use crate::polygons::{finite_vertex, Polygons};
use crate::text::Cursor;

/// Parses a whole PLY file: a mesh, or a cloud for a file without faces.
pub(crate) fn read_shape(bytes: &[u8]) -> Result<Shape, IoError> {
    let mut cursor = Cursor::new(bytes, None);
    let header = header::parse(&mut cursor, bytes)?;
    let mut body = match header.encoding {
        Encoding::Ascii => Body::Ascii(cursor),
        Encoding::BinaryLittleEndian | Encoding::BinaryBigEndian => Body::Binary {
            data: cursor.after_line(),
            file_len: bytes.len(),
            big_endian: header.encoding == Encoding::BinaryBigEndian,
        },
    };
    let mut vertices = Vec::new();
    let mut polygons = Polygons::with_capacity(0);
    for def in &header.elements {
        match def.name.as_str() {
            "vertex" => body.read_rows(def, |index, Xyz(xyz), line| {
                vertices.push(finite_vertex(xyz, index, line)?);
                Ok(())
            })?,
            "face" => body.read_rows(def, |_, Corners(corners), line| {
                polygons.push(&corners, line)
            })?,
            _ => body.read_rows(def, |_, Nothing, _| Ok(()))?,
        }
    }
    body.finish()?;
    polygons.into_shape(vertices)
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

/// What is kept of the properties of one entry.
trait Keep: Default {
    /// Takes the value of the scalar property `name`.
    fn scalar(&mut self, _name: &str, _value: f64) {}
    /// Takes the items of the integer list property `name`.
    fn list(&mut self, _name: &str, _items: impl Iterator<Item = i64>) {}
}

/// The coordinates of a `vertex` entry.
struct Xyz([f64; 3]);

impl Default for Xyz {
    fn default() -> Self {
        // The header check guarantees that `x`, `y` and `z` are set.
        Self([f64::NAN; 3])
    }
}

impl Keep for Xyz {
    fn scalar(&mut self, name: &str, value: f64) {
        match name {
            "x" => self.0[0] = value,
            "y" => self.0[1] = value,
            "z" => self.0[2] = value,
            _ => {}
        }
    }
}

/// The corner indices of a `face` entry.
#[derive(Default)]
struct Corners(Vec<i64>);

impl Keep for Corners {
    fn list(&mut self, name: &str, items: impl Iterator<Item = i64>) {
        if FACE_LISTS.contains(&name) {
            self.0 = items.collect();
        }
    }
}

/// An entry of an element this crate does not use.
#[derive(Default)]
struct Nothing;

impl Keep for Nothing {}

/// One decoded entry: what is kept of it, and the length of its longest list.
struct Row<K> {
    kept: K,
    longest_list: usize,
}

/// The longest ASCII list `ply-rs` may decode: every length type holds up to 127.
const LONGEST_UNCHECKED_LIST: usize = i8::MAX as usize;

impl<K: Keep> Row<K> {
    fn list<T: Into<i64>>(&mut self, name: &str, items: Vec<T>) {
        self.longest_list = self.longest_list.max(items.len());
        self.kept.list(name, items.into_iter().map(Into::into));
    }
}

impl<K: Keep> PropertyAccess for Row<K> {
    fn new() -> Self {
        Self {
            kept: K::default(),
            longest_list: 0,
        }
    }

    fn set_property(&mut self, name: String, property: Property) {
        match property {
            Property::Char(v) => self.kept.scalar(&name, v.into()),
            Property::UChar(v) => self.kept.scalar(&name, v.into()),
            Property::Short(v) => self.kept.scalar(&name, v.into()),
            Property::UShort(v) => self.kept.scalar(&name, v.into()),
            Property::Int(v) => self.kept.scalar(&name, v.into()),
            Property::UInt(v) => self.kept.scalar(&name, v.into()),
            Property::Float(v) => self.kept.scalar(&name, v.into()),
            Property::Double(v) => self.kept.scalar(&name, v),
            Property::ListChar(v) => self.list(&name, v),
            Property::ListUChar(v) => self.list(&name, v),
            Property::ListShort(v) => self.list(&name, v),
            Property::ListUShort(v) => self.list(&name, v),
            Property::ListInt(v) => self.list(&name, v),
            Property::ListUInt(v) => self.list(&name, v),
            // Lists of floats are never kept (the header check requires integer corners).
            Property::ListFloat(v) => self.longest_list = self.longest_list.max(v.len()),
            Property::ListDouble(v) => self.longest_list = self.longest_list.max(v.len()),
        }
    }
}

/// The payload still to be read.
enum Body<'a> {
    /// One entry per (non-blank) line.
    Ascii(Cursor<'a>),
    /// Packed binary entries.
    Binary {
        /// The bytes not read yet, up to the end of the file.
        data: &'a [u8],
        /// Length of the whole file, for offsets.
        file_len: usize,
        big_endian: bool,
    },
}

impl Body<'_> {
    /// Reads the `def.count` entries of one element with `ply-rs`, handing what `K`
    /// keeps of each to `each` with its index and (ASCII only) line.
    fn read_rows<K: Keep>(
        &mut self,
        def: &ElementDef,
        mut each: impl FnMut(usize, K, Option<usize>) -> Result<(), IoError>,
    ) -> Result<(), IoError> {
        let parser = Parser::<Row<K>>::new();
        for index in 0..def.count {
            let entry = Entry { def, index };
            match self {
                Body::Ascii(cursor) => {
                    if !cursor.next_line() {
                        return Err(cursor.error(IoErrorKind::Truncated(entry.to_string())));
                    }
                    let decoded = std::str::from_utf8(cursor.rest_of_line())
                        .ok()
                        .and_then(|line| parser.read_ascii_element(line, def).ok())
                        .filter(|row| row.longest_list <= LONGEST_UNCHECKED_LIST);
                    let row = match decoded {
                        Some(row) => row,
                        None => ascii_entry(cursor, &entry)?,
                    };
                    each(index, row.kept, Some(cursor.line()))?;
                }
                Body::Binary {
                    data,
                    file_len,
                    big_endian,
                } => {
                    let start = *data;
                    let row = if *big_endian {
                        parser.read_big_endian_element(data, def)
                    } else {
                        parser.read_little_endian_element(data, def)
                    };
                    let row = row.map_err(|_| {
                        binary_problem(&entry, start, *file_len - start.len(), *big_endian)
                    })?;
                    each(index, row.kept, None)?;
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
            Body::Binary { data, .. } if !data.is_empty() => {
                Err(IoError::new(IoErrorKind::Malformed(format!(
                    "{} of unexpected data after the last element",
                    plural(data.len(), "byte", "bytes")
                ))))
            }
            Body::Binary { .. } => Ok(()),
        }
    }
}

/// An ASCII value: integers are exact, floats as parsed for their declared type.
#[derive(Clone, Copy)]
enum Number {
    Int(i64),
    Float(f64),
}

/// What a value is, for the messages: a property value, a list length or a list item.
#[derive(Clone, Copy)]
enum Slot {
    Value,
    Length,
    Item { k: usize, n: usize },
}

/// Reads the ASCII entry on the cursor's line value by value: called for an entry
/// `ply-rs` did not decode, it names what is wrong.
///
/// An entry can also be valid although `ply-rs` rejects it: its line grammar takes only
/// numbers written like `-12.5e3`, separated by spaces or tabs, with nothing else on the
/// line, while files also hold `.5`, `5.`, `1E-3`, `nan`, `inf`, `-0` in an unsigned
/// property, vertical tabs or form feeds between values, or text after the last
/// property. Such an entry is decoded here, so this walk is the decoder for exactly
/// these lines; its rules equal those of `ply-rs` where both accept a value (`float` is
/// parsed as `f32`, `double` as `f64` with correct rounding, integers must fit their
/// type).
fn ascii_entry<K: Keep>(cursor: &mut Cursor<'_>, entry: &Entry<'_>) -> Result<Row<K>, IoError> {
    let mut row = Row::<K>::new();
    for (name, property) in &entry.def.properties {
        match &property.data_type {
            PropertyType::Scalar(t) => match ascii_value(cursor, entry, name, t, Slot::Value)? {
                Number::Int(i) => row.kept.scalar(name, i as f64),
                Number::Float(x) => row.kept.scalar(name, x),
            },
            PropertyType::List(count_type, item_type) => {
                let n = match ascii_value(cursor, entry, name, count_type, Slot::Length)? {
                    Number::Int(n) if n >= 0 => n as usize,
                    Number::Int(n) => {
                        let message = format!("property `{name}` has a negative list length, {n}");
                        return Err(ascii_error(cursor, entry, message));
                    }
                    // The header check guarantees an integer length type.
                    Number::Float(_) => 0,
                };
                let mut items = Vec::new();
                for k in 0..n {
                    if let Number::Int(i) =
                        ascii_value(cursor, entry, name, item_type, Slot::Item { k, n })?
                    {
                        items.push(i);
                    }
                }
                // Lists of floats are never kept, as in `Row::set_property`.
                if int_range(item_type).is_some() {
                    row.kept.list(name, items.into_iter());
                }
            }
        }
    }
    Ok(row)
}

/// The next ASCII value, of type `t`, or what is wrong with it.
fn ascii_value(
    cursor: &mut Cursor<'_>,
    entry: &Entry<'_>,
    name: &str,
    t: &ScalarType,
    slot: Slot,
) -> Result<Number, IoError> {
    let Some(token) = cursor.token() else {
        let message = match slot {
            Slot::Item { k, n } => {
                format!("property `{name}` has {n} entries, but the line ends after {k}")
            }
            Slot::Value | Slot::Length => format!("the line ends before property `{name}`"),
        };
        return Err(ascii_error(cursor, entry, message));
    };
    let value = match t {
        // Parsed as `f32`, exactly as a `float` is stored in a binary file.
        ScalarType::Float => std::str::from_utf8(token)
            .ok()
            .and_then(|text| text.parse::<f32>().ok())
            .map(|x| Number::Float(x.into())),
        ScalarType::Double => parse_f64(token).map(Number::Float),
        _ => int_range(t).and_then(|(lo, hi)| {
            parse_i64(token)
                .filter(|i| (lo..=hi).contains(i))
                .map(Number::Int)
        }),
    };
    value.ok_or_else(|| {
        let what = match (int_range(t), slot) {
            (None, _) => format!("a number ({})", type_name(t)),
            (Some((_, hi)), Slot::Length) => {
                format!("a list length from 0 to {hi} ({})", type_name(t))
            }
            (Some((lo, hi)), _) => format!("an integer from {lo} to {hi} ({})", type_name(t)),
        };
        let message = format!(
            "property `{name}`: expected {what}, found `{}`",
            show_token(token)
        );
        ascii_error(cursor, entry, message)
    })
}

/// An error about the ASCII `entry` at the cursor's line.
fn ascii_error(cursor: &Cursor<'_>, entry: &Entry<'_>, message: String) -> IoError {
    cursor.error(IoErrorKind::Malformed(format!("{entry}: {message}")))
}

/// What is wrong with a binary entry that `ply-rs` could not read from `data` (the bytes
/// from the entry's start, at file offset `offset`, on).
///
/// Every byte pattern is a valid value, and `ply-rs` takes a negative list length for a
/// huge one, so it fails only where the data runs out. Walking the entry with the sizes
/// of its declared types finds a negative list length first, if there is one, and names
/// it with its offset; otherwise the file ends inside the entry.
fn binary_problem(entry: &Entry<'_>, data: &[u8], offset: usize, big_endian: bool) -> IoError {
    let mut pos = 0usize;
    for (name, property) in &entry.def.properties {
        let (count_type, item_type) = match &property.data_type {
            PropertyType::Scalar(t) => {
                pos = pos.saturating_add(size_of(t));
                continue;
            }
            PropertyType::List(count_type, item_type) => (count_type, item_type),
        };
        let Some(bytes) = pos
            .checked_add(size_of(count_type))
            .and_then(|end| data.get(pos..end))
        else {
            break;
        };
        let n = binary_int(bytes, count_type, big_endian);
        if n < 0 {
            return IoError::new(IoErrorKind::Malformed(format!(
                "{entry} (byte {}): property `{name}` has a negative list length, {n}",
                offset + pos
            )));
        }
        let items = usize::try_from(n).map_or(usize::MAX, |n| n.saturating_mul(size_of(item_type)));
        pos = pos
            .saturating_add(size_of(count_type))
            .saturating_add(items);
    }
    IoError::new(IoErrorKind::Truncated(entry.to_string()))
}

/// A binary integer of type `t` from its `size_of(t)` bytes.
fn binary_int(bytes: &[u8], t: &ScalarType, big_endian: bool) -> i64 {
    macro_rules! decode {
        ($ty:ty) => {{
            let raw = bytes.try_into().unwrap_or_default();
            i64::from(if big_endian {
                <$ty>::from_be_bytes(raw)
            } else {
                <$ty>::from_le_bytes(raw)
            })
        }};
    }
    match t {
        ScalarType::Char => decode!(i8),
        ScalarType::UChar => decode!(u8),
        ScalarType::Short => decode!(i16),
        ScalarType::UShort => decode!(u16),
        ScalarType::Int => decode!(i32),
        ScalarType::UInt => decode!(u32),
        // The header check guarantees an integer length type.
        ScalarType::Float | ScalarType::Double => 0,
    }
}

/// The PLY name of a type.
fn type_name(t: &ScalarType) -> &'static str {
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
fn int_range(t: &ScalarType) -> Option<(i64, i64)> {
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
fn size_of(t: &ScalarType) -> usize {
    match t {
        ScalarType::Char | ScalarType::UChar => 1,
        ScalarType::Short | ScalarType::UShort => 2,
        ScalarType::Int | ScalarType::UInt | ScalarType::Float => 4,
        ScalarType::Double => 8,
    }
}
