//! A seeded, deterministic fuzz run over the tiny seed files in `tests/corpus/`, for
//! every reader (OFF, OBJ, PLY ASCII and binary, `.map`, `.vts`, `.npy`):
//!
//! - random bytes, alone and after a random-length prefix of a seed file;
//! - the seed files cut at every byte;
//! - random token substitutions, deletions and duplications, and random byte edits.
//!
//! Every input must give either a valid result or an error whose one-line message
//! starts with the file name and contains no Rust debug text; a mesh that is accepted
//! must survive an OFF round trip unchanged. A failing input is printed as an escaped
//! byte string, ready to paste into a regression test.

mod fuzz_check;

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Random cases per seed file and kind of mutation.
const CASES: usize = 500;

/// The seed files, with their names and contents.
fn seeds() -> Vec<(String, Vec<u8>)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/corpus");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("tests/corpus exists")
        .map(|entry| entry.expect("readable directory").path())
        .filter(|p| {
            let ext = p.extension().and_then(|e| e.to_str()).unwrap_or_default();
            fuzz_check::EXTENSIONS.contains(&ext)
        })
        .collect();
    files.sort();
    files
        .into_iter()
        .map(|p| {
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            (name, std::fs::read(&p).expect("readable seed"))
        })
        .collect()
}

/// Runs [`fuzz_check::check`] on `bytes` as the file `name`, failing with the input
/// on a panic or a violation.
fn check(name: &str, bytes: &[u8], what: &str) {
    let outcome = catch_unwind(AssertUnwindSafe(|| fuzz_check::check(name, bytes)));
    let problem = match outcome {
        Ok(Ok(())) => return,
        Ok(Err(problem)) => problem,
        Err(_) => "panic".to_string(),
    };
    panic!(
        "{problem} on {what} of {name}: b\"{}\"",
        bytes.escape_ascii()
    );
}

/// Splits `bytes` into alternating runs of whitespace and non-whitespace.
fn tokens(bytes: &[u8]) -> Vec<&[u8]> {
    let mut out = Vec::new();
    let mut start = 0;
    for i in 1..=bytes.len() {
        let boundary = i == bytes.len()
            || bytes[i].is_ascii_whitespace() != bytes[i - 1].is_ascii_whitespace();
        if boundary {
            out.push(&bytes[start..i]);
            start = i;
        }
    }
    out
}

/// Tokens that tend to find edge cases.
const SPECIAL: [&[u8]; 18] = [
    b"0",
    b"-1",
    b"3",
    b"255",
    b"256",
    b"4294967295",
    b"4294967296",
    b"99999999999999999999",
    b"1e309",
    b"nan",
    b"-inf",
    b"0.5",
    b"#",
    b"\r",
    b"\n",
    b"\xEF\xBB\xBF",
    b"\xFF\xFE",
    b"",
];

#[test]
fn seeds_are_valid() {
    let seeds = seeds();
    assert!(seeds.len() >= 10, "{} seed files", seeds.len());
    for (name, bytes) in &seeds {
        // Some reader of the extension (the mesh or the shape reader, the matrix or the
        // cloud reader) accepts every seed.
        let results = fuzz_check::read(name, bytes);
        if !results.iter().any(Result::is_ok) {
            panic!("seed {}", results[0].as_ref().unwrap_err());
        }
        check(name, bytes, "seed");
    }
}

#[test]
fn random_bytes() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for (name, seed) in seeds() {
        for _ in 0..CASES {
            let len = rng.random_range(0..400);
            let mut bytes: Vec<u8> = (0..len).map(|_| rng.random()).collect();
            check(&name, &bytes, "random bytes");
            // The same after a plausible start, to get past the first checks.
            let keep = rng.random_range(0..=seed.len());
            bytes.splice(0..0, seed[..keep].iter().copied());
            check(&name, &bytes, "random bytes after a seed prefix");
        }
    }
}

#[test]
fn every_truncation() {
    for (name, seed) in seeds() {
        for end in 0..seed.len() {
            check(&name, &seed[..end], "truncation");
        }
    }
}

#[test]
fn token_mutations() {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    for (name, seed) in seeds() {
        let original = tokens(&seed);
        for _ in 0..CASES {
            let mut toks = original.clone();
            for _ in 0..rng.random_range(1..=4) {
                let i = rng.random_range(0..toks.len());
                match rng.random_range(0..4) {
                    0 => toks[i] = SPECIAL[rng.random_range(0..SPECIAL.len())],
                    1 => toks[i] = original[rng.random_range(0..original.len())],
                    2 => {
                        toks.remove(i);
                    }
                    _ => toks.insert(i, toks[i]),
                }
                if toks.is_empty() {
                    break;
                }
            }
            check(&name, &toks.concat(), "token mutation");
        }
    }
}

#[test]
fn byte_mutations() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for (name, seed) in seeds() {
        for _ in 0..CASES {
            let mut bytes = seed.clone();
            for _ in 0..rng.random_range(1..=3) {
                let i = rng.random_range(0..=bytes.len());
                match rng.random_range(0..3) {
                    0 if i < bytes.len() => bytes[i] = rng.random(),
                    1 if i < bytes.len() => {
                        bytes.remove(i);
                    }
                    _ => bytes.insert(i, rng.random()),
                }
            }
            check(&name, &bytes, "byte mutation");
        }
    }
}
