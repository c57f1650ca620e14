//! The checks shared by the fuzz targets: each target hands its input to [`fuzz`]
//! under a file name whose extension selects the reader.

#[path = "../../crates/bfm-io/tests/fuzz_check/mod.rs"]
mod fuzz_check;

pub use fuzz_check::{check, read, EXTENSIONS};

/// Reads `data` as the file `name` and panics (which the fuzzer reports as a crash)
/// if a reader misbehaves: see `crates/bfm-io/tests/fuzz_check/mod.rs`.
pub fn fuzz(name: &str, data: &[u8]) {
    if let Err(problem) = fuzz_check::check(name, data) {
        panic!("{problem}");
    }
}
