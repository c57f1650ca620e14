//! Fuzzes the reader of OFF meshes.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| bfm_fuzz::fuzz("fuzz.off", data));
