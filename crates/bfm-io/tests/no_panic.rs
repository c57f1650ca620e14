//! Every parser returns `Ok` or a one-line `Err` on arbitrary bytes and on randomly
//! mutated valid files; it never panics or hangs.

mod common;

use bfm_io::{correspondence, npy, obj, off, ply, xyz, DenseMatrix, IndexBase, IoError, NpyDtype};
use common::wavy_grid;
use proptest::prelude::*;
use proptest::sample::Index;

/// Text that tends to hit edge cases when spliced into a file.
const TOKENS: [&[u8]; 10] = [
    b"9999999999",
    b"-1",
    b"nan",
    b"4294967295",
    b"\n",
    b" 0",
    b"1e308",
    b"99999999999999999999999",
    b"#",
    b"\xff\x00",
];

/// A valid file with a few random byte replacements, deletions, insertions, spliced
/// tokens or a truncation.
fn mutated(valid: Vec<u8>) -> impl Strategy<Value = Vec<u8>> {
    prop::collection::vec((any::<Index>(), 0u8..5, any::<u8>(), 0..TOKENS.len()), 1..6).prop_map(
        move |ops| {
            let mut bytes = valid.clone();
            for (at, op, byte, token) in ops {
                let i = at.index(bytes.len() + 1);
                match op {
                    0 if i < bytes.len() => bytes[i] = byte,
                    1 if i < bytes.len() => {
                        bytes.remove(i);
                    }
                    2 => bytes.insert(i, byte),
                    3 => {
                        bytes.splice(i..i, TOKENS[token].iter().copied());
                    }
                    _ => bytes.truncate(i),
                }
            }
            bytes
        },
    )
}

fn arbitrary_bytes() -> impl Strategy<Value = Vec<u8>> {
    prop::collection::vec(any::<u8>(), 0..600)
}

/// Arbitrary bytes after a plausible header, to get past the first checks.
fn with_prefix(prefix: &'static [u8]) -> impl Strategy<Value = Vec<u8>> {
    arbitrary_bytes().prop_map(move |tail| [prefix, &tail].concat())
}

/// Asserts that a failure is reported as a single line.
fn one_line<T>(result: Result<T, IoError>) -> Result<(), TestCaseError> {
    if let Err(e) = result {
        let text = e.to_string();
        prop_assert!(!text.contains('\n'), "multi-line error: {text:?}");
    }
    Ok(())
}

fn off_file() -> Vec<u8> {
    let mut bytes = b"# generated\n".to_vec();
    off::write(&mut bytes, &wavy_grid(3)).unwrap();
    bytes
}

fn ply_file(encoding: ply::PlyEncoding) -> Vec<u8> {
    let mesh = wavy_grid(3);
    let mut bytes = Vec::new();
    ply::write(&mut bytes, &mesh, Some(&[[1, 2, 3]; 9]), encoding).unwrap();
    bytes
}

fn obj_file() -> Vec<u8> {
    let mut bytes = b"o grid\nvt 0 0\nvn 0 0 1\n".to_vec();
    obj::write(&mut bytes, &wavy_grid(3)).unwrap();
    bytes.extend(b"f 1/1/1 2//1 -1/1 -2\n");
    bytes
}

fn ply_cloud_file() -> Vec<u8> {
    let cloud = bfm_io::Shape::Cloud(bfm_io::PointCloud::from(&wavy_grid(3)));
    let mut bytes = Vec::new();
    ply::write_shape(&mut bytes, &cloud, None, ply::PlyEncoding::Ascii).unwrap();
    bytes
}

fn npy_file() -> Vec<u8> {
    let m = DenseMatrix::from_row_major(3, 2, vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0]).unwrap();
    let mut bytes = Vec::new();
    npy::write(&mut bytes, &m, NpyDtype::F32).unwrap();
    bytes
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn off_never_panics(bytes in prop_oneof![arbitrary_bytes(), with_prefix(b"OFF\n3 1 0\n"), mutated(off_file())]) {
        one_line(off::parse(&bytes))?;
    }

    #[test]
    fn ply_never_panics(bytes in prop_oneof![
        arbitrary_bytes(),
        with_prefix(b"ply\nformat binary_little_endian 1.0\n"),
        mutated(ply_file(ply::PlyEncoding::Ascii)),
        mutated(ply_file(ply::PlyEncoding::BinaryLittleEndian)),
        mutated(ply_file(ply::PlyEncoding::BinaryBigEndian)),
    ]) {
        one_line(ply::parse(&bytes))?;
    }

    #[test]
    fn obj_never_panics(bytes in prop_oneof![arbitrary_bytes(), with_prefix(b"v 0 0 0\nf "), mutated(obj_file())]) {
        one_line(obj::parse(&bytes))?;
    }

    #[test]
    fn correspondence_never_panics(
        bytes in prop_oneof![arbitrary_bytes(), mutated(b"1\n5\n3\n\n2\n".to_vec())],
        one_based in any::<bool>(),
        n_target in prop::option::of(0usize..10),
    ) {
        let base = if one_based { IndexBase::One } else { IndexBase::Zero };
        one_line(correspondence::parse(&bytes, base, n_target))?;
    }

    #[test]
    fn npy_never_panics(bytes in prop_oneof![arbitrary_bytes(), with_prefix(b"\x93NUMPY\x01\x00"), mutated(npy_file())]) {
        one_line(npy::parse(&bytes))?;
        one_line(npy::parse_cloud(&bytes))?;
    }

    #[test]
    fn clouds_never_panic(bytes in prop_oneof![
        arbitrary_bytes(),
        with_prefix(b"3\n0 0 0\n"),
        mutated(b"2\n0 0 0 255\n1.5 -2 3e-7\n".to_vec()),
        mutated(ply_cloud_file()),
    ]) {
        one_line(xyz::parse(&bytes))?;
        one_line(ply::parse_shape(&bytes))?;
        one_line(obj::parse_shape(&bytes))?;
        one_line(off::parse_shape(&bytes))?;
    }
}
