//! Fuzzes the reader of `.xyz` point clouds.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| bfm_fuzz::fuzz("fuzz.xyz", data));
