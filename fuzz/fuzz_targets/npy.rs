//! Fuzzes the reader of .npy matrices.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| bfm_fuzz::fuzz("fuzz.npy", data));
