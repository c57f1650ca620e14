//! PLY meshes: ASCII, binary little endian and binary big endian.
//!
//! Reading takes `x`, `y`, `z` from the `vertex` element (any numeric type, converted to
//! `f64`) and the index list of the `face` element, named `vertex_indices` or
//! `vertex_index`, of any integer type; polygons are fan-triangulated and other
//! properties and elements are skipped. The header is parsed here with checked numbers
//! and line numbers; `ply-rs` decodes the element payload. Writing (done here, because
//! the binary list writer of `ply-rs` 0.1.3 writes wrong list lengths) produces `double`
//! coordinates, optional `uchar` `red`/`green`/`blue` colors and `uchar`/`uint` index
//! lists, in any of the three encodings.

mod header;
mod payload;
mod write;

use std::io::Read;

use bfm_mesh::TriMesh;

use crate::error::IoError;

pub use write::{write, PlyEncoding};

/// Reads a PLY mesh from `reader`.
pub fn read<R: Read>(mut reader: R) -> Result<TriMesh, IoError> {
    let mut bytes = Vec::new();
    reader.read_to_end(&mut bytes)?;
    parse(&bytes)
}

/// Parses a PLY mesh held in memory.
pub fn parse(bytes: &[u8]) -> Result<TriMesh, IoError> {
    payload::read_mesh(bytes)
}
