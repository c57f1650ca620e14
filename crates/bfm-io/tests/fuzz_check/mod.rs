//! What every reader must do on any input, shared by the seeded fuzz run of
//! `cargo test` (`tests/fuzz_corpus.rs`) and the `cargo fuzz` targets (`fuzz/`), which
//! include this file by path. It depends on `bfm_io` only.

use std::path::Path;

use bfm_io::{
    off, parse_map, parse_mesh, parse_npy, parse_shape, parse_vts, IndexBase, IoError, Shape,
};

/// The file extensions with a reader.
pub const EXTENSIONS: [&str; 8] = ["off", "obj", "ply", "map", "vts", "npy", "xyz", "pts"];

/// Runs the readers that the extension of `name` selects on `bytes`: for `.map` files
/// 0-based (checked against 4 target vertices) and then 1-based; for a shape format the
/// mesh reader (except for the point formats) and the shape reader; for `.npy` the
/// matrix and the point-cloud readers. A mesh or cloud is returned, other results are
/// dropped.
pub fn read(name: &str, bytes: &[u8]) -> Vec<Result<Option<Shape>, IoError>> {
    match Path::new(name).extension().and_then(|e| e.to_str()) {
        Some("map") => vec![
            parse_map(name, bytes, IndexBase::Zero, Some(4)).map(|_| None),
            parse_map(name, bytes, IndexBase::One, None).map(|_| None),
        ],
        Some("vts") => vec![parse_vts(name, bytes, Some(4)).map(|_| None)],
        Some("npy") => vec![
            parse_npy(name, bytes).map(|_| None),
            parse_shape(name, bytes).map(Some),
        ],
        Some("xyz" | "pts") => vec![parse_shape(name, bytes).map(Some)],
        _ => vec![
            parse_mesh(name, bytes).map(|mesh| Some(Shape::Mesh(mesh))),
            parse_shape(name, bytes).map(Some),
        ],
    }
}

/// Checks what the readers of [`read`] make of `bytes`: a valid result (an accepted
/// mesh or cloud must survive an OFF round trip unchanged) or a one-line error that starts with
/// `name` and contains no Rust debug text. Returns the first violation.
pub fn check(name: &str, bytes: &[u8]) -> Result<(), String> {
    read(name, bytes)
        .into_iter()
        .try_for_each(|result| match result {
            Ok(None) => Ok(()),
            Ok(Some(shape)) => round_trip(&shape),
            Err(e) => check_error(name, &e),
        })
}

/// Whether `shape` reads back unchanged after writing it as OFF.
fn round_trip(shape: &Shape) -> Result<(), String> {
    let mut text = Vec::new();
    off::write_shape(&mut text, shape).map_err(|e| format!("cannot write: {e}"))?;
    match off::parse_shape(&text) {
        Ok(again) if again == *shape => Ok(()),
        Ok(_) => Err("the OFF round trip changed the shape".into()),
        Err(e) => Err(format!("the written mesh does not read back: {e}")),
    }
}

/// Whether the error `e` of reading the file `name` is a proper message.
fn check_error(name: &str, e: &IoError) -> Result<(), String> {
    let text = e.to_string();
    if !text.starts_with(&format!("{name}:")) || text.len() <= name.len() + 2 {
        return Err(format!("the error does not name the file: {text:?}"));
    }
    if text.contains('\n') {
        return Err(format!("multi-line error: {text:?}"));
    }
    // Text from the file is quoted between backticks (and never contains one); what
    // is left is the message's own words.
    let parts: Vec<&str> = text.split('`').collect();
    if parts.len() % 2 == 0 {
        return Err(format!("unbalanced backticks: {text:?}"));
    }
    let own: String = parts.iter().step_by(2).copied().collect();
    match ["{", "}", "kind:"]
        .into_iter()
        .find(|debug| own.contains(debug))
    {
        Some(debug) => Err(format!("Rust debug text `{debug}` in {text:?}")),
        None => Ok(()),
    }
}
