//! PLY meshes: ASCII, binary little endian and binary big endian.
//!
//! Reading takes `x`, `y`, `z` from the `vertex` element (any numeric type, converted to
//! `f64`) and the index list of the `face` element, named `vertex_indices` or
//! `vertex_index`, of any integer type; polygons are [triangulated](crate#polygon-faces)
//! and other properties and elements are skipped (but checked: every value must fit its
//! declared type). The header may start with a UTF-8 byte-order mark and its lines may
//! end in `\n`, `\r\n` or `\r`. The header is parsed here, with checked numbers and line
//! numbers, into `ply-rs` element definitions; `ply-rs` decodes the payload. An entry it
//! rejects is walked again here, so that errors name the line (header, ASCII payload) or
//! byte offset (binary payload), the element entry, the property and the offending
//! value, e.g.
//! `cat.ply:11: vertex 1 of 3: property `y`: expected a number (float), found `1,5``.
//! Writing (done here, because the binary list writer of `ply-rs` 0.1.3 writes wrong
//! list lengths) produces `double` coordinates, optional `uchar` `red`/`green`/`blue`
//! colors and `uchar`/`uint` index lists, in any of the three encodings.

mod header;
mod payload;
mod write;

use std::io::Read;

use bfm_mesh::{Shape, TriMesh};

use crate::error::IoError;
use crate::polygons::mesh_of;

pub use write::{write, write_shape, PlyEncoding};

/// Reads a PLY mesh from `reader`.
pub fn read<R: Read>(mut reader: R) -> Result<TriMesh, IoError> {
    let mut bytes = Vec::new();
    reader.read_to_end(&mut bytes)?;
    parse(&bytes)
}

/// Parses a PLY mesh held in memory; a file with vertices and no faces is an error
/// ([`parse_shape`] reads it as a point cloud).
pub fn parse(bytes: &[u8]) -> Result<TriMesh, IoError> {
    parse_shape(bytes).and_then(mesh_of)
}

/// Parses a PLY file held in memory: a mesh, or a point cloud when it has a `vertex`
/// element and no (or an empty) `face` element.
pub fn parse_shape(bytes: &[u8]) -> Result<Shape, IoError> {
    payload::read_shape(bytes)
}
