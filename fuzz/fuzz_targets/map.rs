//! Fuzzes the reader of .map correspondences (0- and 1-based).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| bfm_fuzz::fuzz("fuzz.map", data));
