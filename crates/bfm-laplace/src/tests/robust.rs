//! The robust Laplacian on manifold and non-manifold meshes: equal to intrinsic Delaunay on
//! closed manifolds, a proper Laplacian (symmetric, PSD, non-negative weights, one zero
//! eigenvalue per component) on every soup.

use bfm_mesh::{Components, Point3, TriMesh, VertexAreaKind};
use nalgebra::{DMatrix, SymmetricEigen};

use super::{apply, assert_laplacian, bumpy_sphere, dense, grid, mesh};
use crate::{
    mollify, Discretization, IntrinsicDelaunay, LaplaceError, LaplaceOperator, Mass, Robust,
    DEFAULT_MOLLIFICATION,
};

const KINDS: [VertexAreaKind; 2] = [VertexAreaKind::Barycentric, VertexAreaKind::MixedVoronoi];

fn lumped(op: &LaplaceOperator) -> &[f64] {
    match &op.mass {
        Mass::Diagonal(d) => d,
        Mass::Sparse(_) => panic!("lumped mass expected"),
    }
}

/// The octahedron, twice subdivided and pushed onto the unit sphere.
fn round_sphere() -> TriMesh {
    let b = bumpy_sphere();
    let vertices = b
        .vertices()
        .iter()
        .map(|p| Point3::from(p.coords.normalize()))
        .collect();
    b.with_vertices(vertices).unwrap()
}

#[test]
fn name_and_default() {
    let r = Robust::default();
    assert_eq!(r.name(), "robust");
    assert_eq!(r.areas, VertexAreaKind::Barycentric);
    assert_eq!(r.mollification, DEFAULT_MOLLIFICATION);
}

/// On a closed manifold mesh the cover is two copies of the mesh: the robust Laplacian is
/// the intrinsic Delaunay one, entry by entry.
#[test]
fn equals_intrinsic_delaunay_on_closed_manifolds() {
    for m in [round_sphere(), bumpy_sphere()] {
        // The margin is there already: mollification changes nothing.
        assert_eq!(
            mollify(&m.intrinsic(), DEFAULT_MOLLIFICATION)
                .unwrap()
                .delta,
            0.0
        );
        for areas in KINDS {
            let robust = Robust {
                areas,
                ..Robust::default()
            }
            .assemble(&m)
            .unwrap();
            let delaunay = IntrinsicDelaunay { areas }.assemble(&m).unwrap();
            for (a, b) in dense(&robust.stiffness)
                .iter()
                .zip(dense(&delaunay.stiffness))
            {
                assert!((a - b).abs() < 1e-10, "{a} vs {b}");
            }
            for (a, b) in lumped(&robust).iter().zip(lumped(&delaunay)) {
                assert!((a - b).abs() < 1e-12, "{a} vs {b}");
            }
        }
    }
}

/// Generalized eigenvalues of `W φ = λ M φ`, ascending (dense).
fn generalized_eigenvalues(op: &LaplaceOperator) -> Vec<f64> {
    let n = op.n();
    let mass = lumped(op);
    let w = dense(&op.stiffness);
    let s = DMatrix::from_fn(n, n, |i, j| w[i * n + j] / (mass[i] * mass[j]).sqrt());
    let mut values: Vec<f64> = SymmetricEigen::new(s).eigenvalues.iter().copied().collect();
    values.sort_by(f64::total_cmp);
    values
}

/// Everything a robust Laplacian guarantees, on any soup.
fn assert_robust(name: &str, m: &TriMesh) {
    for areas in KINDS {
        let op = Robust {
            areas,
            ..Robust::default()
        }
        .assemble(m)
        .unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(op.n(), m.n_vertices());
        assert_laplacian(&op.stiffness);
        let scale = op
            .stiffness
            .values()
            .iter()
            .fold(0.0f64, |a, v| a.max(v.abs()));
        for (i, j, v) in op.stiffness.triplet_iter() {
            assert!(i == j || *v <= 1e-10 * scale, "{name}: W[{i},{j}] = {v}");
        }
        let mass = lumped(&op);
        assert!(mass.iter().all(|&a| a > 0.0 && a.is_finite()), "{name}");
        // Flips keep the area: the mass is the (mollified) soup's area.
        let area: f64 = mollify(&m.intrinsic(), DEFAULT_MOLLIFICATION)
            .unwrap()
            .mesh
            .face_areas()
            .iter()
            .sum();
        let total: f64 = mass.iter().sum();
        assert!(
            (total - area).abs() < 1e-12 * area,
            "{name}: {total} vs {area}"
        );
        let values = generalized_eigenvalues(&op);
        assert!(
            values[0] > -1e-10 * values[values.len() - 1],
            "{name}: {values:?}"
        );
        let zeros = values
            .iter()
            .filter(|&&x| x.abs() < 1e-9 * values[values.len() - 1])
            .count();
        let components = Components::new(m.n_vertices(), m.faces()).count();
        assert_eq!(zeros, components, "{name}: {values:?}");
    }
}

/// Three triangles sharing the edge 0–1, a fourth hanging off one of them.
fn non_manifold_edge() -> TriMesh {
    mesh(
        &[
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.5, 0.8, 0.0],
            [0.5, -0.4, 0.7],
            [0.4, -0.3, -0.9],
            [1.2, 1.0, 0.1],
        ],
        &[[0, 1, 2], [1, 0, 3], [0, 1, 4], [2, 1, 5]],
    )
}

/// Two fans joined at vertex 0 only.
fn bow_tie() -> TriMesh {
    mesh(
        &[
            [0.0, 0.0, 0.0],
            [1.0, 0.2, 0.0],
            [1.0, -0.6, 0.1],
            [0.9, -1.0, 0.0],
            [-1.0, 0.3, 0.0],
            [-1.0, -0.5, 0.2],
        ],
        &[[0, 1, 2], [0, 2, 3], [0, 4, 5]],
    )
}

/// A jittered grid with a vertical fin standing on an interior diagonal.
fn fin() -> TriMesh {
    let g = grid(4, 0.3, |_, _| 0.0);
    let mut vertices = g.vertices().to_vec();
    let (a, b) = (6u32, 12u32); // the diagonal (1,1)–(2,2) of the 5 × 5 grid
    let top = (vertices[a as usize] + vertices[b as usize].coords) / 2.0;
    vertices.push(Point3::new(top.x, top.y, 0.4));
    let mut faces = g.faces().to_vec();
    assert!(faces.contains(&[a, 7, b]));
    faces.push([a, b, vertices.len() as u32 - 1]);
    TriMesh::new(vertices, faces).unwrap()
}

/// A Möbius strip of `n` quads (non-orientable, with boundary).
fn mobius(n: usize) -> TriMesh {
    let mut vertices = Vec::new();
    for k in 0..n {
        let t = std::f64::consts::TAU * k as f64 / n as f64;
        for s in [-0.3, 0.3] {
            let r = 1.0 + s * (t / 2.0).cos();
            vertices.push(Point3::new(r * t.cos(), r * t.sin(), s * (t / 2.0).sin()));
        }
    }
    let mut faces = Vec::new();
    for k in 0..n as u32 {
        let (a, b) = (2 * k, 2 * k + 1);
        // The last quad closes the strip with a half twist.
        let (c, d) = if k + 1 == n as u32 {
            (1, 0)
        } else {
            (a + 2, b + 2)
        };
        faces.push([a, c, d]);
        faces.push([a, d, b]);
    }
    TriMesh::new(vertices, faces).unwrap()
}

/// Three separate triangles, one of them flat (collinear corners, made valid by the
/// mollification), plus a pair of triangles of opposite orientations and a face listed
/// twice.
fn isolated_and_odd() -> TriMesh {
    mesh(
        &[
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [3.0, 0.0, 0.0],
            [4.0, 0.0, 0.0],
            [5.0, 0.0, 0.0],
            [0.0, 0.0, 3.0],
            [1.0, 0.0, 3.0],
            [0.3, 0.9, 3.0],
            [0.5, -0.8, 3.2],
        ],
        &[[0, 1, 2], [3, 4, 5], [6, 7, 8], [6, 7, 9], [0, 2, 1]],
    )
}

#[test]
fn non_manifold_soups_give_proper_laplacians() {
    assert_robust("non-manifold edge", &non_manifold_edge());
    assert_robust("bow tie", &bow_tie());
    assert_robust("fin", &fin());
    assert_robust("möbius", &mobius(12));
    assert_robust("isolated and odd", &isolated_and_odd());
    assert_robust("bumpy sphere", &bumpy_sphere());
}

/// On a flat mesh with boundary the operator is that of the flat doubled square: linear
/// functions are harmonic at vertices away from the boundary (an edge flipped across the
/// boundary reaches the reflected back sheet, where a linear function is not linear), and
/// every weight is non-negative, boundary edges included (unlike intrinsic Delaunay, whose
/// boundary edges never flip).
#[test]
fn flat_mesh_keeps_linear_precision() {
    let m = grid(8, 0.4, |_, _| 0.0);
    let f: Vec<f64> = m
        .vertices()
        .iter()
        .map(|p| 2.0 * p.x - 3.0 * p.y + 0.5)
        .collect();
    let op = Robust::default().assemble(&m).unwrap();
    let wf = apply(&op.stiffness, &f);
    for (v, p) in m.vertices().iter().enumerate() {
        // Two rings in from the boundary (the jitter is at most 0.05).
        let deep = p.x > 0.2 && p.y > 0.2 && p.x < 0.8 && p.y < 0.8;
        if deep {
            assert!(wf[v].abs() < 1e-12, "(Wf)[{v}] = {}", wf[v]);
        }
    }
    assert_robust("flat grid", &m);
}

#[test]
fn invalid_mollification_is_refused() {
    let m = bow_tie();
    let r = Robust {
        mollification: -1.0,
        ..Robust::default()
    };
    assert_eq!(
        r.assemble(&m),
        Err(LaplaceError::InvalidMollification(-1.0))
    );
}
