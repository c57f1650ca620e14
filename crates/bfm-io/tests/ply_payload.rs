//! PLY payloads beyond the plain case: number forms, separators and list lengths that
//! need a second look at an entry, and the messages they give.

use bfm_io::{ply, IoError, TriMesh};

/// A triangle header with `float` coordinates, a `uchar` `flag` per vertex and an index
/// list whose length type is `length`.
fn header(format: &str, length: &str, n_vertices: usize) -> String {
    format!(
        "ply\nformat {format} 1.0\nelement vertex {n_vertices}\nproperty float x\n\
         property float y\nproperty float z\nproperty uchar flag\nelement face 1\n\
         property list {length} uint vertex_indices\nend_header\n"
    )
}

fn ascii(length: &str, body: &str) -> Result<TriMesh, IoError> {
    ply::parse(format!("{}{body}", header("ascii", length, 3)).as_bytes())
}

fn message(result: Result<TriMesh, IoError>) -> String {
    result.map(|_| ()).unwrap_err().to_string()
}

#[test]
fn every_number_form_and_separator_reads() {
    let mesh = ascii(
        "uchar",
        "0 0 0 0\n1E0 .5 5. +1\n0\x0b1.5e-1\x0c-0.0 -0 trailing text\n3 0 1 2 # comment\n",
    )
    .unwrap();
    let coords: Vec<[f64; 3]> = mesh.vertices().iter().map(|p| [p.x, p.y, p.z]).collect();
    assert_eq!(
        coords,
        [
            [0.0, 0.0, 0.0],
            [1.0, 0.5, 5.0],
            [0.0, f64::from(0.15f32), -0.0]
        ]
    );
    assert_eq!(mesh.faces(), &[[0, 1, 2]]);
}

#[test]
fn non_finite_ascii_coordinates_are_named() {
    for token in ["nan", "inf", "-infinity", "1e39"] {
        assert_eq!(
            message(ascii(
                "uchar",
                &format!("0 0 0 0\n1 {token} 0 0\n0 1 0 0\n3 0 1 2\n")
            )),
            "<input>:12: vertex 1 has a non-finite coordinate",
            "{token}"
        );
    }
}

#[test]
fn list_lengths_are_checked_against_their_type() {
    let n = 200;
    let mut body = String::new();
    for i in 0..n {
        let angle = i as f64 / n as f64 * std::f64::consts::TAU;
        body.push_str(&format!("{} {} 0 0\n", angle.cos(), angle.sin()));
    }
    body.push_str(&n.to_string());
    for i in 0..n {
        body.push_str(&format!(" {i}"));
    }
    body.push('\n');
    let polygon = |length: &str| {
        let text = format!("{}{body}", header("ascii", length, n));
        ply::parse(text.as_bytes())
    };
    assert_eq!(polygon("uchar").unwrap().n_faces(), n - 2);
    assert_eq!(
        message(polygon("char")),
        "<input>:211: face 0 of 1: property `vertex_indices`: expected a list length from 0 \
         to 127 (char), found `200`"
    );
    assert_eq!(
        message(ascii("char", "0 0 0 0\n1 0 0 0\n0 1 0 0\n-1 0 1 2\n")),
        "<input>:14: face 0 of 1: property `vertex_indices` has a negative list length, -1"
    );
    assert_eq!(
        message(ascii("uchar", "0 0 0 0\n1 0 0 0\n0 1 0 0\n-1 0 1 2\n")),
        "<input>:14: face 0 of 1: property `vertex_indices`: expected a list length from 0 \
         to 255 (uchar), found `-1`"
    );
}

#[test]
fn values_must_fit_their_type() {
    assert_eq!(
        message(ascii("uchar", "0 0 0 0\n1 0 0 256\n0 1 0 0\n3 0 1 2\n")),
        "<input>:12: vertex 1 of 3: property `flag`: expected an integer from 0 to 255 \
         (uchar), found `256`"
    );
    assert_eq!(
        message(ascii(
            "uchar",
            "0 0 0 0\n1 0 0 0\n0 1 0 0\n3 0 1 4294967295\n"
        )),
        "<input>:14: face 0 refers to vertex 4294967295, but the file has 3 vertices"
    );
    assert_eq!(
        message(ascii(
            "uchar",
            "0 0 0 0\n1 0 0 0\n0 1 0 0\n3 0 1 4294967296\n"
        )),
        "<input>:14: face 0 of 1: property `vertex_indices`: expected an integer from 0 to \
         4294967295 (uint), found `4294967296`"
    );
}

#[test]
fn binary_big_endian_negative_length_names_its_offset() {
    let mut bytes = header("binary_big_endian", "short", 3).into_bytes();
    for xyz in [[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]] {
        for c in xyz {
            bytes.extend(c.to_be_bytes());
        }
        bytes.push(7);
    }
    let good = {
        let mut good = bytes.clone();
        good.extend(3i16.to_be_bytes());
        for i in [0u32, 1, 2] {
            good.extend(i.to_be_bytes());
        }
        good
    };
    assert_eq!(ply::parse(&good).unwrap().faces(), &[[0, 1, 2]]);
    let face_at = bytes.len();
    bytes.extend((-2i16).to_be_bytes());
    bytes.extend([0; 8]);
    assert_eq!(
        message(ply::parse(&bytes)),
        format!(
            "<input>: face 0 of 1 (byte {face_at}): property `vertex_indices` has a negative \
             list length, -2"
        )
    );
    assert_eq!(
        message(ply::parse(&good[..good.len() - 1])),
        "<input>: file ends early: expected face 0 of 1"
    );
}
