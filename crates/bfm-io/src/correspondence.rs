//! Vertex correspondence files: one target vertex number per line.
//!
//! `.map` files (a map A → B: line `i` is the vertex of B that vertex `i` of A maps to)
//! come 0- or 1-based depending on their producer, so reading takes an explicit
//! [`IndexBase`]; this crate writes them 0-based. `.vts` files (benchmark ground truth)
//! are 1-based. In memory a correspondence is always 0-based: a [`PointMap`], entry `i`
//! being the vertex of the target that vertex `i` of the source maps to.
//!
//! A leading UTF-8 byte-order mark is skipped and lines may end in `\n`, `\r\n` or `\r`.
//! If the first entry cannot be read and the file looks like something else (a mesh,
//! a `.npy` matrix, binary data), the message says so.

use std::io::{BufWriter, Read, Write};

use bfm_mesh::PointMap;

use crate::error::{IoError, IoErrorKind};
use crate::sniff;
use crate::text::Cursor;

/// How the vertex numbers in a correspondence file are counted.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IndexBase {
    /// The first vertex is 0.
    Zero,
    /// The first vertex is 1 (`.vts`, MATLAB-produced `.map` files).
    One,
}

impl IndexBase {
    fn offset(self) -> u32 {
        match self {
            IndexBase::Zero => 0,
            IndexBase::One => 1,
        }
    }
}

/// Reads a correspondence from `reader`, checking every entry against `n_target`
/// target vertices if given.
///
/// The map's [`PointMap::n_target`] is `n_target` when given. Without it the file alone
/// cannot tell how many vertices the target has, and the map's target is the smallest that
/// holds every entry: the largest entry + 1. Pass the target's vertex count whenever it is
/// known, so that scoring and composing see the real target.
pub fn read<R: Read>(
    mut reader: R,
    base: IndexBase,
    n_target: Option<usize>,
) -> Result<PointMap, IoError> {
    let mut bytes = Vec::new();
    reader.read_to_end(&mut bytes)?;
    parse(&bytes, base, n_target)
}

/// Parses a correspondence held in memory; see [`read`].
pub fn parse(bytes: &[u8], base: IndexBase, n_target: Option<usize>) -> Result<PointMap, IoError> {
    let offset = u64::from(base.offset());
    let limit = n_target.map_or(u64::from(u32::MAX) + 1, |n| n as u64);
    let mut map = Vec::with_capacity(bytes.len() / 5);
    let mut cursor = Cursor::new(bytes, None);
    while cursor.next_line() {
        let first = map.is_empty();
        let index = cursor
            .u64("a vertex number")
            .map_err(|e| with_hint(e, first, bytes))?;
        if let Some(extra) = cursor.token() {
            return Err(with_hint(
                cursor.bad("one vertex number per line", extra),
                first,
                bytes,
            ));
        }
        let entry = map.len();
        let zero_based = index.checked_sub(offset).ok_or_else(|| {
            cursor.error(IoErrorKind::Malformed(format!(
                "entry {entry} is vertex 0, but the file is 1-based"
            )))
        })?;
        let Some(target) = u32::try_from(zero_based)
            .ok()
            .filter(|_| zero_based < limit)
        else {
            return Err(cursor.error(IoErrorKind::CorrespondenceOutOfRange {
                entry,
                index,
                base: base.offset(),
                n_target: n_target.unwrap_or(u32::MAX as usize + 1),
            }));
        };
        map.push(target);
    }
    let Some(&largest) = map.iter().max() else {
        return Err(IoError::new(IoErrorKind::Malformed(
            "the correspondence file has no entries".into(),
        )));
    };
    let n_target = n_target.unwrap_or(largest as usize + 1);
    PointMap::new(map, n_target)
        .map_err(|e| IoError::new(IoErrorKind::Malformed(format!("the correspondence: {e}"))))
}

/// An error on the `first` entry, extended by what the file `bytes` look like if they
/// look like something else.
fn with_hint(error: IoError, first: bool, bytes: &[u8]) -> IoError {
    let hint = if first {
        sniff::hint(bytes, None)
    } else {
        String::new()
    };
    if hint.is_empty() {
        return error;
    }
    IoError {
        kind: IoErrorKind::Malformed(format!("{}{hint}", error.kind)),
        ..error
    }
}

/// Writes a correspondence, one vertex number per line, counted from `base`.
pub fn write<W: Write>(writer: W, map: &PointMap, base: IndexBase) -> Result<(), IoError> {
    let mut out = BufWriter::new(writer);
    for &v in map.as_slice() {
        writeln!(out, "{}", u64::from(v) + u64::from(base.offset()))?;
    }
    out.flush()?;
    Ok(())
}
