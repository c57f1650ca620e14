//! Fuzzes the reader of PLY meshes (ASCII and binary).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| bfm_fuzz::fuzz("fuzz.ply", data));
