//! Small meshes built by hand, with known topology.
#![allow(dead_code)] // each test binary uses a subset

use bfm_mesh::{Point3, TriMesh};
use std::f64::consts::TAU;

/// A mesh from coordinate triples and faces (panics on invalid input: fixtures are valid).
pub fn mesh(vertices: Vec<[f64; 3]>, faces: Vec<[u32; 3]>) -> TriMesh {
    TriMesh::new(vertices.into_iter().map(Point3::from).collect(), faces).unwrap()
}

/// The two triangles of quad `(i, j)`, counter-clockwise in the `(i, j)` plane.
fn quad(idx: &impl Fn(usize, usize) -> u32, i: usize, j: usize) -> [[u32; 3]; 2] {
    let (a, b, c, d) = (idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1));
    [[a, b, c], [a, c, d]]
}

/// Regular tetrahedron centred at the origin, outward oriented.
pub fn tetrahedron() -> TriMesh {
    mesh(
        vec![
            [1.0, 1.0, 1.0],
            [1.0, -1.0, -1.0],
            [-1.0, 1.0, -1.0],
            [-1.0, -1.0, 1.0],
        ],
        vec![[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]],
    )
}

/// Unit cube, outward oriented.
pub fn cube() -> TriMesh {
    let v = (0..8)
        .map(|i| [(i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64])
        .collect();
    let f = vec![
        [0, 2, 1],
        [1, 2, 3],
        [4, 5, 6],
        [5, 7, 6],
        [0, 1, 4],
        [1, 5, 4],
        [2, 6, 3],
        [3, 6, 7],
        [0, 4, 2],
        [2, 4, 6],
        [1, 3, 5],
        [3, 7, 5],
    ];
    mesh(v, f)
}

/// Regular icosahedron inscribed in the unit sphere, outward oriented.
pub fn icosahedron() -> TriMesh {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let s = (1.0 + t * t).sqrt();
    let v = [
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ]
    .map(|p| p.map(|x| x / s));
    let f = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    mesh(v.to_vec(), f)
}

/// Flat grid of `nx × ny` unit quads in the plane z = 0 (vertex `(i, j)` has index
/// `j (nx + 1) + i`), keeping the quads for which `keep(i, j)`, faces facing +z.
pub fn plane_grid(nx: usize, ny: usize, keep: impl Fn(usize, usize) -> bool) -> TriMesh {
    let idx = |i: usize, j: usize| (j * (nx + 1) + i) as u32;
    let v = (0..=ny)
        .flat_map(|j| (0..=nx).map(move |i| [i as f64, j as f64, 0.0]))
        .collect();
    let f = (0..ny)
        .flat_map(|j| (0..nx).map(move |i| (i, j)))
        .filter(|&(i, j)| keep(i, j))
        .flat_map(|(i, j)| quad(&idx, i, j))
        .collect();
    mesh(v, f)
}

/// Open strip of `n` unit quads (a disk).
pub fn strip(n: usize) -> TriMesh {
    plane_grid(n, 1, |_, _| true)
}

/// Torus with `n × m` quads (wrap-around in both directions), radii 2 and 1.
pub fn torus(n: usize, m: usize) -> TriMesh {
    let idx = |i: usize, j: usize| ((j % m) * n + i % n) as u32;
    let v = (0..m)
        .flat_map(|j| {
            (0..n).map(move |i| {
                let (u, w) = (TAU * i as f64 / n as f64, TAU * j as f64 / m as f64);
                let r = 2.0 + w.cos();
                [r * u.cos(), r * u.sin(), w.sin()]
            })
        })
        .collect();
    let f = (0..m)
        .flat_map(|j| (0..n).map(move |i| (i, j)))
        .flat_map(|(i, j)| quad(&idx, i, j))
        .collect();
    mesh(v, f)
}

/// Open cylinder of `n` quads around and one quad high (an annulus).
pub fn cylinder(n: usize) -> TriMesh {
    let idx = |i: usize, j: usize| (j * n + i % n) as u32;
    let v = (0..2)
        .flat_map(|j| {
            (0..n).map(move |i| {
                let u = TAU * i as f64 / n as f64;
                [u.cos(), u.sin(), j as f64]
            })
        })
        .collect();
    mesh(v, (0..n).flat_map(|i| quad(&idx, i, 0)).collect())
}

/// Möbius strip of `n` quads: the last quad is glued to the first with a half twist.
pub fn moebius(n: usize) -> TriMesh {
    let idx = |i: usize, j: usize| {
        if i == n {
            (1 - j) as u32
        } else {
            (2 * i + j) as u32
        }
    };
    let v = (0..n)
        .flat_map(|i| {
            (0..2).map(move |j| {
                let u = TAU * i as f64 / n as f64;
                let s = j as f64 - 0.5;
                let r = 2.0 + s * (u / 2.0).cos();
                [r * u.cos(), r * u.sin(), s * (u / 2.0).sin()]
            })
        })
        .collect();
    mesh(v, (0..n).flat_map(|i| quad(&idx, i, 0)).collect())
}

/// Two triangles touching at vertex 0 only.
pub fn bow_tie() -> TriMesh {
    mesh(
        vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [-1.0, 0.0, 0.0],
            [-1.0, -1.0, 0.0],
        ],
        vec![[0, 1, 2], [0, 3, 4]],
    )
}

/// Three triangles sharing the edge 0–1 (a non-manifold "book").
pub fn book() -> TriMesh {
    mesh(
        vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.5, 1.0, 0.0],
            [0.5, -1.0, 0.0],
            [0.5, 0.0, 1.0],
        ],
        vec![[0, 1, 2], [1, 0, 3], [0, 1, 4]],
    )
}

/// The disjoint union of two meshes.
pub fn union(a: &TriMesh, b: &TriMesh) -> TriMesh {
    let n = a.n_vertices() as u32;
    let v = a.vertices().iter().chain(b.vertices()).copied().collect();
    let f = a
        .faces()
        .iter()
        .copied()
        .chain(b.faces().iter().map(|f| f.map(|i| i + n)))
        .collect();
    TriMesh::new(v, f).unwrap()
}
