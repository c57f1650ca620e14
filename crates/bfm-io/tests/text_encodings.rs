//! Every text format reads the same with or without a UTF-8 byte-order mark and with
//! `\n`, `\r\n` or lone `\r` line breaks.

use bfm_io::{correspondence, obj, off, parse_map, parse_mesh, ply, IndexBase};

const BOM: &str = "\u{feff}";

/// `text` (written with `\n`) with each line break replaced by `eol`, with or
/// without a leading byte-order mark.
fn variants(text: &str) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    for (eol_name, eol) in [("LF", "\n"), ("CRLF", "\r\n"), ("CR", "\r")] {
        for bom in [false, true] {
            let body = text.replace('\n', eol);
            let bytes = if bom { format!("{BOM}{body}") } else { body };
            out.push((format!("{eol_name}, BOM {bom}"), bytes.into_bytes()));
        }
    }
    out
}

const SQUARE_OFF: &str =
    "OFF\n# a comment\n4 2 0\n\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n";
const SQUARE_OBJ: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\n# c\nv 0 1 0\n\nf 1 2 3\nf 1 3 4\n";
const SQUARE_PLY: &str = "ply\nformat ascii 1.0\ncomment c\nelement vertex 4\n\
    property float x\nproperty float y\nproperty float z\nelement face 2\n\
    property list uchar int vertex_indices\nend_header\n\
    0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n";

#[test]
fn meshes_read_the_same_with_any_bom_and_line_ending() {
    let reference = off::parse(SQUARE_OFF.as_bytes()).unwrap();
    assert_eq!(reference.faces(), &[[0, 1, 2], [0, 2, 3]]);
    for (name, text) in [
        ("square.off", SQUARE_OFF),
        ("square.obj", SQUARE_OBJ),
        ("square.ply", SQUARE_PLY),
    ] {
        for (variant, bytes) in variants(text) {
            match parse_mesh(name, &bytes) {
                Ok(mesh) => assert_eq!(mesh, reference, "{name}, {variant}"),
                Err(e) => panic!("{variant}: {e}"),
            }
        }
    }
}

#[test]
fn obj_with_bom_keeps_its_first_vertex() {
    let text = format!("{BOM}v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 5 5\nf 1 2 3\n");
    let mesh = obj::parse(text.as_bytes()).unwrap();
    assert_eq!(mesh.n_vertices(), 4);
    assert_eq!(mesh.faces(), &[[0, 1, 2]]);
    assert_eq!(mesh.vertices()[0].coords.norm(), 0.0);
}

#[test]
fn error_lines_count_every_line_ending_once() {
    let text = "OFF\n3 1 0\n0 0 0\n1 0 x\n0 1 0\n3 0 1 2\n";
    for (variant, bytes) in variants(text) {
        let err = parse_mesh("t.off", &bytes).unwrap_err();
        assert_eq!(
            err.to_string(),
            "t.off:4: expected a coordinate, found `x`",
            "{variant}"
        );
    }
}

#[test]
fn binary_ply_header_with_any_line_ending() {
    // The first coordinate's first byte is 0x0A (`\n`): after a header with lone `\r`
    // breaks it must not be taken for the second half of a `\r\n`.
    let x0 = f32::from_bits(0x3F80_000A);
    assert_eq!(x0.to_le_bytes()[0], b'\n');
    let header = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n\
        property float y\nproperty float z\nelement face 1\n\
        property list uchar int vertex_indices\nend_header\n";
    let mut payload = Vec::new();
    for c in [x0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0] {
        payload.extend(c.to_le_bytes());
    }
    payload.push(3);
    for i in [0i32, 1, 2] {
        payload.extend(i.to_le_bytes());
    }
    for (variant, mut bytes) in variants(header) {
        bytes.extend(&payload);
        let mesh = ply::parse(&bytes).unwrap_or_else(|e| panic!("{variant}: {e}"));
        assert_eq!(mesh.vertices()[0].x, f64::from(x0), "{variant}");
        assert_eq!(mesh.faces(), &[[0, 1, 2]], "{variant}");
    }
}

#[test]
fn correspondences_read_the_same_with_any_bom_and_line_ending() {
    for (variant, bytes) in variants("1\n5\n\n3\n2\n") {
        let map = correspondence::parse(&bytes, IndexBase::One, Some(5));
        assert_eq!(map.unwrap().as_slice(), [0, 4, 2, 1], "{variant}");
        let map = parse_map("m.map", &bytes, IndexBase::Zero, None).unwrap();
        assert_eq!(map.as_slice(), [1, 5, 3, 2], "{variant}");
        assert_eq!(map.n_target(), 6, "{variant}");
    }
    let err = parse_map("m.vts", b"1\r2\r0\r", IndexBase::One, None).unwrap_err();
    assert_eq!(
        err.to_string(),
        "m.vts:3: entry 2 is vertex 0, but the file is 1-based"
    );
}
