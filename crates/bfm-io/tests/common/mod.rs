//! Small generated meshes and files for the tests (no shared data, no other bfm crate).
// Each test binary uses a different subset of these helpers.
#![allow(dead_code)]

use bfm_io::TriMesh;
use bfm_mesh::Point3;

/// An `n × n` vertex grid over a wavy surface, with coordinates that need all 17
/// significant digits, plus extreme magnitudes to test exact text round trips.
pub fn wavy_grid(n: u32) -> TriMesh {
    let mut vertices = Vec::new();
    for j in 0..n {
        for i in 0..n {
            let (x, y) = (f64::from(i) / 3.0, f64::from(j) / 7.0);
            vertices.push(Point3::new(x - 0.5, y * 1e-3, (x * 1.7 + y).sin() * 1e5));
        }
    }
    vertices[0] = Point3::new(1e-300, -2.5e300, 0.0);
    vertices[1].z = -0.0;
    let mut faces = Vec::new();
    for j in 0..n - 1 {
        for i in 0..n - 1 {
            let v = j * n + i;
            faces.push([v, v + 1, v + n + 1]);
            faces.push([v, v + n + 1, v + n]);
        }
    }
    TriMesh::new(vertices, faces).expect("valid grid")
}

/// The unit square of two triangles, as OFF text would describe it.
pub fn unit_square() -> TriMesh {
    TriMesh::new(
        vec![
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(1.0, 1.0, 0.0),
            Point3::new(0.0, 1.0, 0.0),
        ],
        vec![[0, 1, 2], [0, 2, 3]],
    )
    .expect("valid square")
}

/// A `.npy` file as numpy would write it, with any header dict and data.
pub fn npy_file(version: u8, dict: &str, data: &[u8]) -> Vec<u8> {
    let mut bytes = b"\x93NUMPY".to_vec();
    bytes.extend([version, 0]);
    if version == 1 {
        bytes.extend((dict.len() as u16).to_le_bytes());
    } else {
        bytes.extend((dict.len() as u32).to_le_bytes());
    }
    bytes.extend(dict.as_bytes());
    bytes.extend(data);
    bytes
}
