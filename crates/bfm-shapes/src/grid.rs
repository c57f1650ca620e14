//! Flat triangulated unit squares, regular or with jittered interior vertices.

use bfm_mesh::{Point3, TriMesh};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Triangulation of the unit square `[0,1]²` (z = 0) with `n × n` cells, each split into
/// two triangles along alternating diagonals, oriented with normal `+z`.
///
/// Vertex `i + j·(n+1)` sits at `(i/n, j/n, 0)`. Requires `n ≥ 1`.
pub fn grid(n: usize) -> TriMesh {
    jittered_grid(n, 0.0, 0)
}

/// Like [`grid`], with every interior vertex moved by a uniform random offset of at most
/// `jitter · h` per axis (`h = 1/n`). `jitter < 0.25` keeps every triangle positively
/// oriented: the smallest height of a cell triangle is `h/√2` (to the diagonal), and a
/// corner and the opposite edge each move at most `√2·jitter·h` across that edge's line.
/// Deterministic for a fixed `seed`.
pub fn jittered_grid(n: usize, jitter: f64, seed: u64) -> TriMesh {
    assert!(n >= 1, "grid needs at least one cell");
    let h = 1.0 / n as f64;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut vertices = Vec::with_capacity((n + 1) * (n + 1));
    for j in 0..=n {
        for i in 0..=n {
            let (mut x, mut y) = (i as f64 * h, j as f64 * h);
            if jitter > 0.0 && i > 0 && j > 0 && i < n && j < n {
                x += rng.random_range(-jitter..jitter) * h;
                y += rng.random_range(-jitter..jitter) * h;
            }
            vertices.push(Point3::new(x, y, 0.0));
        }
    }
    let id = |i: usize, j: usize| (i + j * (n + 1)) as u32;
    let mut faces = Vec::with_capacity(2 * n * n);
    for j in 0..n {
        for i in 0..n {
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            if (i + j) % 2 == 0 {
                faces.push([a, b, c]);
                faces.push([a, c, d]);
            } else {
                faces.push([a, b, d]);
                faces.push([b, c, d]);
            }
        }
    }
    TriMesh::new(vertices, faces).expect("grid is valid")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_area_and_upward() {
        for m in [grid(10), jittered_grid(10, 0.24, 7)] {
            assert_eq!(m.n_vertices(), 121);
            assert!((m.total_area() - 1.0).abs() < 1e-12);
            assert!(m.face_normals().iter().all(|n| n.z > 0.999));
        }
        assert_eq!(jittered_grid(8, 0.3, 1), jittered_grid(8, 0.3, 1));
        assert_ne!(jittered_grid(8, 0.3, 1), jittered_grid(8, 0.3, 2));
    }
}
