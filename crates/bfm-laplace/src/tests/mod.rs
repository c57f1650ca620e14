//! Crate-level tests: property checks on hand-built meshes.

mod degenerate;
mod pointcloud;
mod properties;
mod robust;

use bfm_mesh::{Point3, TriMesh};
use nalgebra_sparse::CsrMatrix;

/// A mesh from coordinate triples and faces.
pub(crate) fn mesh(vertices: &[[f64; 3]], faces: &[[u32; 3]]) -> TriMesh {
    TriMesh::new(
        vertices.iter().map(|&p| Point3::from(p)).collect(),
        faces.to_vec(),
    )
    .unwrap()
}

/// Deterministic uniform numbers in `[-1, 1)` (xorshift64*).
pub(crate) struct Rng(u64);

impl Rng {
    pub(crate) fn new(seed: u64) -> Self {
        Self(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }

    pub(crate) fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let bits = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11;
        2.0 * (bits as f64 / (1u64 << 53) as f64) - 1.0
    }

    pub(crate) fn vector(&mut self, n: usize) -> Vec<f64> {
        (0..n).map(|_| self.uniform()).collect()
    }
}

/// The unit square with `n × n` cells, each cut along the diagonal `(i,j)–(i+1,j+1)`;
/// interior vertices moved by up to `jitter / n` per axis, then lifted to `z = height(x, y)`.
pub(crate) fn grid(n: usize, jitter: f64, height: impl Fn(f64, f64) -> f64) -> TriMesh {
    let mut rng = Rng::new(n as u64);
    let h = 1.0 / n as f64;
    let mut vertices = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            let (mut x, mut y) = (i as f64 * h, j as f64 * h);
            if i > 0 && j > 0 && i < n && j < n {
                x += jitter * h * rng.uniform();
                y += jitter * h * rng.uniform();
            }
            vertices.push(Point3::new(x, y, height(x, y)));
        }
    }
    let id = |i: usize, j: usize| (i + j * (n + 1)) as u32;
    let mut faces = Vec::new();
    for j in 0..n {
        for i in 0..n {
            faces.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            faces.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    TriMesh::new(vertices, faces).unwrap()
}

/// A closed, non-convex, irregular surface: a twice-subdivided octahedron pushed onto a
/// bumpy radius, with jittered vertices.
pub(crate) fn bumpy_sphere() -> TriMesh {
    let octahedron = mesh(
        &[
            [1.0, 0.0, 0.0],
            [-1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, -1.0, 0.0],
            [0.0, 0.0, 1.0],
            [0.0, 0.0, -1.0],
        ],
        &[
            [0, 2, 4],
            [2, 1, 4],
            [1, 3, 4],
            [3, 0, 4],
            [2, 0, 5],
            [1, 2, 5],
            [3, 1, 5],
            [0, 3, 5],
        ],
    );
    let fine = octahedron.subdivide_midpoint().subdivide_midpoint();
    let mut rng = Rng::new(7);
    let vertices = fine
        .vertices()
        .iter()
        .map(|p| {
            let jitter = tangent_jitter(&mut rng);
            let d = (p.coords.normalize() + jitter).normalize();
            let r = 1.0 + 0.3 * (3.0 * d.x).sin() * (2.0 * d.y).cos() + 0.05 * rng.uniform();
            Point3::from(d * r)
        })
        .collect();
    fine.with_vertices(vertices).unwrap()
}

/// A random offset of up to 0.08 per axis.
fn tangent_jitter(rng: &mut Rng) -> bfm_mesh::Vector3<f64> {
    bfm_mesh::Vector3::new(rng.uniform(), rng.uniform(), rng.uniform()) * 0.08
}

/// `W x`.
pub(crate) fn apply(w: &CsrMatrix<f64>, x: &[f64]) -> Vec<f64> {
    w.row_iter()
        .map(|row| {
            row.col_indices()
                .iter()
                .zip(row.values())
                .map(|(&j, v)| v * x[j])
                .sum()
        })
        .collect()
}

/// `xᵀ W x`.
pub(crate) fn quadratic_form(w: &CsrMatrix<f64>, x: &[f64]) -> f64 {
    apply(w, x).iter().zip(x).map(|(a, b)| a * b).sum()
}

/// Dense row-major copy.
pub(crate) fn dense(w: &CsrMatrix<f64>) -> Vec<f64> {
    let n = w.ncols();
    let mut d = vec![0.0; w.nrows() * n];
    for (i, j, v) in w.triplet_iter() {
        d[i * n + j] += v;
    }
    d
}

/// Asserts the properties every stiffness matrix has: finite, exactly symmetric, zero row
/// sums, positive semi-definite on random vectors.
pub(crate) fn assert_laplacian(w: &CsrMatrix<f64>) {
    assert!(w.values().iter().all(|v| v.is_finite()));
    for (i, j, v) in w.triplet_iter() {
        assert_eq!(w.get_entry(j, i).unwrap().into_value(), *v, "W[{i},{j}]");
    }
    for (i, row) in w.row_iter().enumerate() {
        let scale: f64 = row.values().iter().map(|v| v.abs()).sum();
        let sum: f64 = row.values().iter().sum();
        assert!(sum.abs() <= 1e-13 * scale.max(1.0), "row {i} sums to {sum}");
    }
    let scale: f64 = w.values().iter().map(|v| v.abs()).sum();
    let mut rng = Rng::new(3);
    for _ in 0..20 {
        let x = rng.vector(w.nrows());
        assert!(quadratic_form(w, &x) >= -1e-12 * scale);
    }
}
