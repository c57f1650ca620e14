//! Hand-written broken files: each gives a precise error, never a panic or a mesh.

mod common;

use bfm_io::{
    correspondence, npy, obj, off, ply, read_mesh, write_mesh, DenseMatrix, IndexBase, IoError,
    IoErrorKind, NpyDtype,
};
use common::{npy_file, unit_square};

/// The error's one-line message.
fn message<T: std::fmt::Debug>(result: Result<T, IoError>) -> String {
    let text = result.unwrap_err().to_string();
    assert!(!text.contains('\n'), "multi-line error: {text}");
    text
}

const SQUARE: &str = "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n";

fn off_with(replace: &str, with: &str) -> Result<bfm_io::TriMesh, IoError> {
    off::parse(SQUARE.replacen(replace, with, 1).as_bytes())
}

#[test]
fn off_errors_name_line_and_problem() {
    assert_eq!(off::parse(SQUARE.as_bytes()).unwrap(), unit_square());
    let cases = [
        (
            "3 0 2 3\n",
            "",
            "<input>:7: file ends early: expected face 1 of 2",
        ),
        (
            "1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n",
            "1 1 0\n",
            "<input>:5: file ends early: expected vertex 3 of 4",
        ),
        (
            "4 2 0",
            "4 1 0",
            "<input>:8: unexpected data after the 1 face announced in the header",
        ),
        (
            "1 0 0",
            "1 zero 0",
            "<input>:4: expected a coordinate, found `zero`",
        ),
        (
            "1 0 0",
            "1 0",
            "<input>:4: line ends early: expected a coordinate",
        ),
        (
            "1 1 0",
            "1 nan 0",
            "<input>:5: vertex 2 has a non-finite coordinate",
        ),
        (
            "0 1 0",
            "0 1 -inf",
            "<input>:6: vertex 3 has a non-finite coordinate",
        ),
        (
            "3 0 2 3",
            "3 0 2 4",
            "<input>:8: face 1 refers to vertex 4, but the file has 4 vertices",
        ),
        (
            "3 0 2 3",
            "3 0 2 -3",
            "<input>:8: expected a vertex index, found `-3`",
        ),
        (
            "3 0 2 3",
            "3 0 2 `rm`",
            "<input>:8: expected a vertex index, found `'rm'`",
        ),
        (
            "3 0 2 3",
            "3 0 2 99999999999999999999",
            "<input>:8: expected a vertex index, found `99999999999999999999`",
        ),
        (
            "3 0 2 3",
            "3 0 3 3",
            "<input>:8: face 1 uses vertex 3 more than once",
        ),
        (
            "3 0 2 3",
            "2 0 2",
            "<input>:8: face 1 has 2 vertices, at least 3 are needed",
        ),
        (
            "3 0 2 3",
            "4 0 2 3",
            "<input>:8: line ends early: expected a vertex index",
        ),
        (
            "OFF",
            "4OFF",
            "<input>:1: unsupported format: OFF variant `4OFF` (only 3-D OFF is read)",
        ),
        (
            "OFF",
            "PLY",
            "<input>:1: expected an `OFF` header, found `PLY`",
        ),
        (
            "4 2 0",
            "4 x 0",
            "<input>:2: expected the face count, found `x`",
        ),
        (
            "4 2 0",
            "4 5000000000 0",
            "<input>:2: count 5000000000 exceeds the supported 2^32 - 1",
        ),
    ];
    for (replace, with, expected) in cases {
        assert_eq!(
            message(off_with(replace, with)),
            expected,
            "{replace} -> {with}"
        );
    }
    assert_eq!(
        message(off::parse(b"")),
        "<input>:1: file ends early: expected the OFF header"
    );
    assert_eq!(
        message(off::parse(b"OFF\n# only a comment\n")),
        "<input>:2: file ends early: expected the vertex and face counts"
    );
    assert_eq!(
        message(off::parse(b"OFF\n0 0 0\n")),
        "<input>: the file has no vertices and no faces"
    );
    assert_eq!(
        message(off::parse(b"OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n")),
        "<input>: the file has 3 vertices and no faces: a point cloud, not a mesh (read it as a shape)"
    );
}

#[test]
fn path_based_errors_name_the_file() {
    let dir = std::env::temp_dir().join(format!("bfm-io-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("cat0.off");
    std::fs::write(&path, SQUARE.replace("3 0 2 3", "3 0 2 5001")).unwrap();
    let err = read_mesh(&path).unwrap_err();
    assert_eq!(err.path.as_deref(), Some(path.as_path()));
    assert_eq!(err.line, Some(8));
    assert!(matches!(
        err.kind,
        IoErrorKind::IndexOutOfRange {
            face: 1,
            index: 5001,
            n_vertices: 4
        }
    ));
    assert_eq!(
        err.to_string(),
        format!(
            "{}:8: face 1 refers to vertex 5001, but the file has 4 vertices",
            path.display()
        )
    );
    let missing = dir.join("missing.off");
    let text = message(read_mesh(&missing));
    assert!(
        text.starts_with(&format!("{}: ", missing.display())),
        "{text}"
    );
    let text = message(write_mesh(dir.join("m.stl"), &unit_square()));
    assert!(
        text.ends_with(
            "m.stl: unsupported format: mesh extension `stl` (expected .off, .ply or .obj)"
        ),
        "{text}"
    );
    assert!(message(read_mesh(dir.join("noext"))).contains("mesh extension ``"));
    std::fs::remove_dir_all(dir).unwrap();
}

const PLY_HEAD: &str = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n\
    property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n\
    end_header\n";

fn ascii_ply(body: &str) -> Result<bfm_io::TriMesh, IoError> {
    ply::parse(format!("{PLY_HEAD}{body}").as_bytes())
}

#[test]
fn ply_header_errors() {
    assert!(ascii_ply("0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n").is_ok());
    let header_cases = [
        (
            "ply\n",
            "plx\n",
            "<input>:1: expected `ply` on the first line",
        ),
        (
            "format ascii",
            "format binary_middle_endian",
            "<input>:2: unsupported format: PLY format `binary_middle_endian`",
        ),
        (
            "format ascii 1.0\n",
            "",
            "<input>:8: the header has no `format` line",
        ),
        (
            "property float z\n",
            "",
            "<input>:8: element `vertex` has no property `z` (a number)",
        ),
        (
            "property float z",
            "property list uchar float z",
            "<input>:9: element `vertex` has no property `z` (a number)",
        ),
        (
            "vertex_indices",
            "corners",
            "<input>:9: element `face` has no property `vertex_indices` or `vertex_index`",
        ),
        (
            "uchar int vertex",
            "uchar float vertex",
            "<input>:9: face property `vertex_indices` must be a list of integers",
        ),
        (
            "list uchar",
            "list float",
            "<input>:8: list length must be an integer",
        ),
        (
            "element vertex 3",
            "element vertex 99999999999999999999999",
            "<input>:3: expected an element count, found `99999999999999999999999`",
        ),
        (
            "property float y",
            "property quad y",
            "<input>:5: unknown property type `quad`",
        ),
        (
            "property float y\n",
            "property float y\nproperty float y\n",
            "<input>:6: property `y` defined twice",
        ),
        (
            "element face 1",
            "element vertex 1",
            "<input>:7: element `vertex` defined twice",
        ),
        (
            "element face 1",
            "bogus line",
            "<input>:7: unknown header keyword `bogus`",
        ),
        (
            "element vertex 3\n",
            "property float w\nelement vertex 3\n",
            "<input>:3: property before any element",
        ),
        (
            "end_header",
            "element tag 2\nend_header",
            "<input>:10: element `tag` has 2 entries but no properties",
        ),
    ];
    let body = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    for (replace, with, expected) in header_cases {
        let text = format!("{PLY_HEAD}{body}").replacen(replace, with, 1);
        assert_eq!(
            message(ply::parse(text.as_bytes())),
            expected,
            "{replace} -> {with}"
        );
    }
    let no_end = PLY_HEAD.replace("end_header\n", "");
    assert_eq!(
        message(ply::parse(no_end.as_bytes())),
        "<input>:8: file ends early: expected `end_header`"
    );
    let face_only = PLY_HEAD.replace(
        "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n",
        "",
    );
    assert_eq!(
        message(ply::parse(face_only.as_bytes())),
        "<input>:5: the header has no `vertex` element"
    );
}

#[test]
fn ply_ascii_payload_errors_have_lines() {
    let cases = [
        (
            "0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n",
            "<input>:13: face 0 refers to vertex 5, but the file has 3 vertices",
        ),
        (
            "0 0 0\n1 0 0\n0 1 0\n",
            "<input>:12: file ends early: expected face 0 of 1",
        ),
        (
            "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n9\n",
            "<input>:14: unexpected data after the last element",
        ),
        (
            "0 0 0\n1 0 0\n0 1 0\n3 0 1 1\n",
            "<input>:13: face 0 uses vertex 1 more than once",
        ),
        (
            "0 0 0\n1 0 0\n0 1 0\n2 0 1\n",
            "<input>:13: face 0 has 2 vertices, at least 3 are needed",
        ),
    ];
    for (body, expected) in cases {
        assert_eq!(message(ascii_ply(body)), expected, "{body}");
    }
    let text = message(ascii_ply("0 0 0\n1 x 0\n0 1 0\n3 0 1 2\n"));
    assert!(text.starts_with("<input>:11: vertex 1 of 3: "), "{text}");
    let text = message(ascii_ply("0 0 0\n1 0 0\n0 1 0\n3 0 1\n"));
    assert!(text.starts_with("<input>:13: face 0 of 1: "), "{text}");
}

/// A binary little endian triangle with the given coordinates and indices.
fn binary_triangle(coords: [f32; 9], indices: [i32; 3]) -> Vec<u8> {
    let mut bytes = PLY_HEAD
        .replace("ascii", "binary_little_endian")
        .into_bytes();
    for c in coords {
        bytes.extend(c.to_le_bytes());
    }
    bytes.push(3);
    for i in indices {
        bytes.extend(i.to_le_bytes());
    }
    bytes
}

#[test]
fn ply_binary_payload_errors() {
    let coords = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0];
    let good = binary_triangle(coords, [0, 1, 2]);
    assert_eq!(ply::parse(&good).unwrap().n_faces(), 1);
    let header_len = PLY_HEAD.len() + "binary_little_endian".len() - "ascii".len();
    assert_eq!(
        message(ply::parse(&good[..good.len() - 2])),
        "<input>: file ends early: expected face 0 of 1"
    );
    assert_eq!(
        message(ply::parse(&good[..header_len + 20])),
        "<input>: file ends early: expected vertex 1 of 3"
    );
    let mut extra = good.clone();
    extra.extend([0, 0]);
    assert_eq!(
        message(ply::parse(&extra)),
        "<input>: 2 bytes of unexpected data after the last element"
    );
    let mut nan = coords;
    nan[4] = f32::NAN;
    assert_eq!(
        message(ply::parse(&binary_triangle(nan, [0, 1, 2]))),
        "<input>: vertex 1 has a non-finite coordinate"
    );
    assert_eq!(
        message(ply::parse(&binary_triangle(coords, [0, -1, 2]))),
        "<input>: face 0 refers to vertex -1, but the file has 3 vertices"
    );
}

#[test]
fn obj_errors() {
    let cases = [
        (
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n",
            "<input>:4: face 0 refers to vertex 3, but the file has 3 vertices",
        ),
        (
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n",
            "<input>:4: vertex index 0 (OBJ indices start at 1)",
        ),
        (
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n",
            "<input>:4: face 0 refers to vertex -1, but the file has 3 vertices",
        ),
        (
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x/1\n",
            "<input>:4: expected a vertex index, found `x/1`",
        ),
        (
            "v 0 0 0\nv 1 0\nv 0 1 0\nf 1 2 3\n",
            "<input>:2: line ends early: expected a coordinate",
        ),
        (
            "v 0 0 0\nv 1 0 inf\nv 0 1 0\nf 1 2 3\n",
            "<input>:2: vertex 1 has a non-finite coordinate",
        ),
        (
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n",
            "<input>:4: face 0 has 2 vertices, at least 3 are needed",
        ),
        (
            "v 0 0 0\nv 1 0 0\nv 0 1 0\n",
            "<input>: the file has 3 vertices and no faces: a point cloud, not a mesh (read it as a shape)",
        ),
        ("f 1 2 3\n", "<input>: the file has 1 face but no vertices"),
        (
            "",
            "<input>: the file has no `v` (vertex) or `f` (face) lines, so it is not an OBJ mesh",
        ),
    ];
    for (text, expected) in cases {
        assert_eq!(message(obj::parse(text.as_bytes())), expected, "{text}");
    }
}

#[test]
fn correspondence_errors() {
    let one = IndexBase::One;
    let cases = [
        ("1\n0\n", one, None, "<input>:2: entry 1 is vertex 0, but the file is 1-based"),
        ("1\n2\n5\n", one, Some(4), "<input>:3: entry 2 is vertex 5 (1-based), but the target has 4 vertices"),
        ("4\n", IndexBase::Zero, Some(4), "<input>:1: entry 0 is vertex 4 (0-based), but the target has 4 vertices"),
        ("1\n2 3\n", one, None, "<input>:2: expected one vertex number per line, found `3`"),
        ("1\n-2\n", one, None, "<input>:2: expected a vertex number, found `-2`"),
        ("1\n2.5\n", one, None, "<input>:2: expected a vertex number, found `2.5`"),
        ("\n\n", one, None, "<input>: the correspondence file has no entries"),
        ("4294967296\n", IndexBase::Zero, None, "<input>:1: entry 0 is vertex 4294967296 (0-based), but the target has 4294967296 vertices"),
    ];
    for (text, base, n, expected) in cases {
        assert_eq!(
            message(correspondence::parse(text.as_bytes(), base, n)),
            expected,
            "{text}"
        );
    }
    assert_eq!(
        correspondence::parse(b"4294967296\n", IndexBase::One, None)
            .unwrap()
            .as_slice(),
        [u32::MAX]
    );
}

#[test]
fn npy_errors() {
    let m = DenseMatrix::from_row_major(2, 2, vec![1.0, 2.0, 3.0, 4.0]).unwrap();
    let mut good = Vec::new();
    npy::write(&mut good, &m, NpyDtype::F64).unwrap();
    assert_eq!(
        message(npy::parse(b"PK\x03\x04")),
        "<input>: not a .npy file (missing \\x93NUMPY magic); it looks like a ZIP archive \
         (such as a NumPy .npz file)"
    );
    assert_eq!(
        message(npy::parse(&good[..good.len() - 3])),
        "<input>: file ends early: expected 4 values (32 bytes), found 29 bytes"
    );
    let mut extra = good.clone();
    extra.push(0);
    assert_eq!(
        message(npy::parse(&extra)),
        "<input>: 1 byte of unexpected data after the 4 values"
    );
    let data = [0u8; 32];
    let swap = |from: &str, to: &str| {
        let dict = "{'descr': '<f8', 'fortran_order': False, 'shape': (2, 2), }\n";
        npy::parse(&npy_file(1, &dict.replacen(from, to, 1), &data))
    };
    assert!(swap("", "").is_ok());
    assert_eq!(
        message(swap("'<f8'", "'<i8'")),
        "<input>: unsupported format: npy dtype `<i8` (float64 and float32 are read)"
    );
    assert_eq!(
        message(swap("(2, 2)", "(1, 2, 2)")),
        "<input>: unsupported format: 3-dimensional array (2-D expected)"
    );
    assert_eq!(
        message(swap("'shape'", "'shap'")),
        "<input>: header has no `shape` entry"
    );
    assert_eq!(
        message(swap("False", "0")),
        "<input>: bad header: expected a quoted string at `0, 'shape': (2, 2), }`"
    );
    assert_eq!(
        message(swap("False", "'no'")),
        "<input>: header entry `fortran_order` has the wrong type"
    );
    assert_eq!(
        message(swap("}", "")),
        "<input>: bad header: expected a quoted string at ``"
    );
    assert_eq!(
        message(npy::parse(&npy_file(
            1,
            "{'descr': '<f8', 'fortran_order': False, 'shape': (2, 2)}\n",
            &data[..8]
        ))),
        "<input>: file ends early: expected 4 values (32 bytes), found 8 bytes"
    );
    let mut future = good.clone();
    future[6] = 4;
    assert_eq!(
        message(npy::parse(&future)),
        "<input>: unsupported format: npy version 4.0"
    );
    let nan = DenseMatrix::from_row_major(1, 2, vec![1.0, f64::NAN]).unwrap();
    assert_eq!(
        message(npy::write(Vec::new(), &nan, NpyDtype::F64)),
        "<input>: matrix entry (0, 1) is not finite"
    );
    let huge = DenseMatrix::from_row_major(1, 1, vec![1e300]).unwrap();
    assert_eq!(
        message(npy::write(Vec::new(), &huge, NpyDtype::F32)),
        "<input>: matrix entry (0, 0) = 1e300 does not fit in f32"
    );
    let mut nan_file = Vec::new();
    npy::write(&mut nan_file, &m, NpyDtype::F64).unwrap();
    let at = nan_file.len() - 8;
    nan_file[at..].copy_from_slice(&f64::INFINITY.to_le_bytes());
    assert_eq!(
        message(npy::parse(&nan_file)),
        "<input>: matrix entry (1, 1) is not finite"
    );
    assert_eq!(
        message(DenseMatrix::from_row_major(2, 3, vec![0.0; 5])),
        "<input>: matrix data has 5 entries, expected 6"
    );
}

#[test]
fn ply_payload_errors_name_entry_property_and_value() {
    let cases = [
        (
            "0 0 0\n1 x 0\n0 1 0\n3 0 1 2\n",
            "<input>:11: vertex 1 of 3: property `y`: expected a number (float), found `x`",
        ),
        (
            "0 0 0\n1 0\n0 1 0\n3 0 1 2\n",
            "<input>:11: vertex 1 of 3: the line ends before property `z`",
        ),
        (
            "0 0 0\n1 0 0\n0 1 0\n3 0 1\n",
            "<input>:13: face 0 of 1: property `vertex_indices` has 3 entries, but the line \
             ends after 2",
        ),
        (
            "0 0 0\n1 0 0\n0 1 0\n3 0 1 2.5\n",
            "<input>:13: face 0 of 1: property `vertex_indices`: expected an integer from \
             -2147483648 to 2147483647 (int), found `2.5`",
        ),
        (
            "0 0 0\n1 0 0\n0 1 0\n300 0 1 2\n",
            "<input>:13: face 0 of 1: property `vertex_indices`: expected a list length from 0 \
             to 255 (uchar), found `300`",
        ),
    ];
    for (body, expected) in cases {
        let text = message(ascii_ply(body));
        assert_eq!(text, expected, "{body}");
        for debug in ["Error", "{", "kind:", "\t"] {
            assert!(!text.contains(debug), "{text}");
        }
    }
    let signed = PLY_HEAD
        .replace("list uchar int", "list char int")
        .replace("ascii", "binary_little_endian");
    let mut bytes = signed.into_bytes();
    for c in [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0] {
        bytes.extend(c.to_le_bytes());
    }
    let face_at = bytes.len();
    bytes.push(0xff);
    assert_eq!(
        message(bfm_io::parse_mesh("m.ply", &bytes)),
        format!(
            "m.ply: face 0 of 1 (byte {}): property `vertex_indices` has a negative list \
             length, -1",
            face_at
        )
    );
}

#[test]
fn files_in_the_wrong_format_say_what_they_look_like() {
    let tri_off = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    let tri_ply = format!("{PLY_HEAD}0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    let tri_obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    let cases = [
        (
            "cat.obj",
            tri_off.as_bytes(),
            "cat.obj: the file has no `v` (vertex) or `f` (face) lines, so it is not an OBJ \
             mesh; it looks like an OFF mesh",
        ),
        (
            "cat.obj",
            tri_ply.as_bytes(),
            "cat.obj: the file has no `v` (vertex) or `f` (face) lines, so it is not an OBJ \
             mesh; it looks like a PLY mesh",
        ),
        (
            "cat.obj",
            b"\x00\x01\x02\x03binary",
            "cat.obj: the file has no `v` (vertex) or `f` (face) lines, so it is not an OBJ \
             mesh; it looks like binary data, not text",
        ),
        (
            "cat.off",
            tri_ply.as_bytes(),
            "cat.off:1: expected an `OFF` header, found `ply`; it looks like a PLY mesh",
        ),
        (
            "cat.off",
            tri_obj.as_bytes(),
            "cat.off:1: expected an `OFF` header, found `v`; it looks like an OBJ mesh",
        ),
        (
            "cat.ply",
            tri_off.as_bytes(),
            "cat.ply:1: expected `ply` on the first line; it looks like an OFF mesh",
        ),
        (
            "cat.ply",
            b"solid cube\nfacet normal 0 0 1\n",
            "cat.ply:1: expected `ply` on the first line; it looks like an STL mesh (not \
             supported)",
        ),
    ];
    for (name, bytes, expected) in cases {
        assert_eq!(message(bfm_io::parse_mesh(name, bytes)), expected);
    }
    assert_eq!(
        message(bfm_io::parse_map(
            "cat.map",
            tri_off.as_bytes(),
            IndexBase::Zero,
            None
        )),
        "cat.map:1: expected a vertex number, found `OFF`; it looks like an OFF mesh"
    );
    assert_eq!(
        message(bfm_io::parse_vts("cat.vts", b"\x93NUMPY\x01\x00", None)),
        "cat.vts:1: expected a vertex number, found `\u{fffd}NUMPY??`; it looks like a NumPy .npy file"
    );
    assert_eq!(
        message(bfm_io::parse_npy("cat.npy", tri_off.as_bytes())),
        "cat.npy: not a .npy file (missing \\x93NUMPY magic); it looks like an OFF mesh"
    );
}

#[test]
fn meshes_without_faces_say_so() {
    let mut cloud = "OFF\n1234 0 0\n".to_string();
    for i in 0..1234 {
        cloud += &format!("{i} 0 0\n");
    }
    assert_eq!(
        message(bfm_io::parse_mesh("scan.off", cloud.as_bytes())),
        "scan.off: the file has 1234 vertices and no faces: a point cloud, not a mesh (read it as a shape)"
    );
    let ply_cloud = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n\
        property float y\nproperty float z\nelement face 0\n\
        property list uchar int vertex_indices\nend_header\n0 0 0\n";
    assert_eq!(
        message(bfm_io::parse_mesh("scan.ply", ply_cloud.as_bytes())),
        "scan.ply: the file has 1 vertex and no faces: a point cloud, not a mesh (read it as a shape)"
    );
}

#[test]
fn every_error_names_the_file() {
    let dir = std::env::temp_dir().join(format!("bfm-io-names-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let files: [(&str, &[u8]); 6] = [
        ("a.off", b"OFF\n3 1 0\n0 0 0\n"),
        ("a.obj", b"v 0 0 0\nf 1 2 3\n"),
        ("a.ply", b"ply\nformat ascii 1.0\n"),
        ("a.map", b"1\nx\n"),
        ("a.vts", b"0\n"),
        ("a.npy", b"\x93NUMPY\x01\x00\x05\x00{'de"),
    ];
    for (name, bytes) in files {
        let path = dir.join(name);
        std::fs::write(&path, bytes).unwrap();
        let err = match name.rsplit('.').next() {
            Some("map") => bfm_io::read_map(&path, IndexBase::Zero, None).map(|_| ()),
            Some("vts") => bfm_io::read_vts(&path, None).map(|_| ()),
            Some("npy") => bfm_io::read_npy(&path).map(|_| ()),
            _ => read_mesh(&path).map(|_| ()),
        };
        let text = message(err);
        assert!(
            text.starts_with(&format!("{}:", path.display())),
            "{name}: {text}"
        );
    }
    std::fs::remove_dir_all(dir).unwrap();
}
