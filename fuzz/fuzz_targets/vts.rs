//! Fuzzes the reader of .vts correspondences.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| bfm_fuzz::fuzz("fuzz.vts", data));
