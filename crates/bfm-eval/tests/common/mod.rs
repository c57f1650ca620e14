//! Small generated shapes and a temporary dataset folder for the tests.

#![allow(dead_code)]

use std::path::{Path, PathBuf};

use bfm_eval::Shape;
use bfm_mesh::{Point3, PointMap, TriMesh};

/// A flat `nx × ny` vertex grid with spacing `step` in the z = 0 plane, vertex `y * nx + x`
/// at `(x step, y step)`, each square split along its rising diagonal.
pub fn grid(nx: usize, ny: usize, step: f64) -> TriMesh {
    let vertices = (0..nx * ny)
        .map(|k| Point3::new((k % nx) as f64 * step, (k / nx) as f64 * step, 0.0))
        .collect();
    let mut faces = Vec::new();
    for y in 0..ny - 1 {
        for x in 0..nx - 1 {
            let v = (y * nx + x) as u32;
            let up = nx as u32;
            faces.push([v, v + 1, v + up + 1]);
            faces.push([v, v + up + 1, v + up]);
        }
    }
    TriMesh::new(vertices, faces).unwrap()
}

/// Vertex `(x, y)` of an `nx`-wide grid.
pub fn at(nx: usize, x: usize, y: usize) -> usize {
    y * nx + x
}

/// The left-right mirror of each grid vertex, on a grid of `n` vertices.
pub fn mirror(nx: usize, n: usize) -> PointMap {
    PointMap::from_indices((0..n).map(|k| at(nx, nx - 1 - k % nx, k / nx)), n).unwrap()
}

/// The map of `targets` into the `n` vertices of a grid.
pub fn map(targets: impl IntoIterator<Item = usize>, n: usize) -> PointMap {
    PointMap::from_indices(targets, n).unwrap()
}

/// A grid shape whose template points are all vertices, mirrored template included.
pub fn grid_shape(name: &str, nx: usize, ny: usize, step: f64) -> Shape {
    let mesh = grid(nx, ny, step);
    let n = mesh.n_vertices();
    Shape::new(name, mesh, PointMap::identity(n), Some(mirror(nx, n))).unwrap()
}

/// A fresh empty temporary folder, unique per test.
pub fn temp_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("bfm-eval-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Writes a dataset folder with `shapes` and the pair list `pairs_text`.
pub fn write_dataset(dir: &Path, shapes: &[&Shape], pairs_text: &str) {
    let corres = dir.join("vtx_5k").join("corres");
    std::fs::create_dir_all(&corres).unwrap();
    for s in shapes {
        bfm_io::write_mesh(dir.join("vtx_5k").join(format!("{}.off", s.name)), &s.mesh).unwrap();
        bfm_io::write_vts(corres.join(format!("{}.vts", s.name)), &s.vts).unwrap();
        if let Some(sym) = &s.sym_vts {
            bfm_io::write_vts(corres.join(format!("{}.sym.vts", s.name)), sym).unwrap();
        }
    }
    std::fs::write(dir.join("test_pairs.txt"), pairs_text).unwrap();
}
