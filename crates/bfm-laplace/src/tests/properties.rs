//! Properties of the three discretizations on regular, irregular, flat and curved meshes.

use bfm_mesh::{Point3, TriMesh, VertexAreaKind};

use super::{apply, assert_laplacian, bumpy_sphere, dense, grid, mesh, quadratic_form};
use crate::{
    AreaNormalizedCotangent, Cotangent, Discretization, IntrinsicDelaunay, LaplaceOperator, Mass,
};

const KINDS: [VertexAreaKind; 2] = [VertexAreaKind::Barycentric, VertexAreaKind::MixedVoronoi];

fn schemes() -> Vec<Box<dyn Discretization>> {
    let mut s: Vec<Box<dyn Discretization>> = vec![Box::new(Cotangent)];
    for areas in KINDS {
        s.push(Box::new(AreaNormalizedCotangent { areas }));
        s.push(Box::new(IntrinsicDelaunay { areas }));
    }
    s
}

fn test_meshes() -> Vec<TriMesh> {
    vec![
        grid(6, 0.0, |_, _| 0.0),
        grid(8, 0.4, |_, _| 0.0),
        grid(8, 0.4, |x, y| (3.0 * x).sin() * y),
        bumpy_sphere(),
    ]
}

fn diagonal(op: &LaplaceOperator) -> &[f64] {
    match &op.mass {
        Mass::Diagonal(d) => d,
        Mass::Sparse(_) => panic!("lumped mass expected"),
    }
}

#[test]
fn names() {
    let names: Vec<_> = schemes().iter().map(|s| s.name()).collect();
    assert_eq!(names, ["cws", "ancws", "intrinsic", "ancws", "intrinsic"]);
}

#[test]
fn stiffness_is_a_symmetric_psd_laplacian() {
    for m in test_meshes() {
        for s in schemes() {
            let op = s.assemble(&m).unwrap();
            assert_eq!(op.n(), m.n_vertices());
            assert_eq!(op.mass.len(), m.n_vertices());
            assert_laplacian(&op.stiffness);
        }
    }
}

#[test]
fn masses() {
    for m in test_meshes() {
        assert_eq!(
            Cotangent.assemble(&m).unwrap().mass,
            Mass::identity(m.n_vertices())
        );
        for areas in KINDS {
            for s in [
                &AreaNormalizedCotangent { areas } as &dyn Discretization,
                &IntrinsicDelaunay { areas },
            ] {
                let op = s.assemble(&m).unwrap();
                let d = diagonal(&op);
                assert!(d.iter().all(|&a| a > 0.0));
                let total: f64 = d.iter().sum();
                assert!((total - m.total_area()).abs() < 1e-12 * m.total_area());
            }
        }
    }
}

/// On a flat mesh the cotangent Laplacian of a linear function vanishes at interior
/// vertices, whatever the triangulation.
#[test]
fn linear_precision_on_flat_meshes() {
    let n = 8;
    let m = grid(n, 0.4, |_, _| 0.0);
    let f: Vec<f64> = m
        .vertices()
        .iter()
        .map(|p| 2.0 * p.x - 3.0 * p.y + 0.5)
        .collect();
    for s in schemes() {
        let wf = apply(&s.assemble(&m).unwrap().stiffness, &f);
        for (v, p) in m.vertices().iter().enumerate() {
            let interior = p.x > 1e-9 && p.y > 1e-9 && p.x < 1.0 - 1e-9 && p.y < 1.0 - 1e-9;
            if interior {
                assert!(wf[v].abs() < 1e-12, "{}: (Wf)[{v}] = {}", s.name(), wf[v]);
            }
        }
    }
}

/// `xᵀ W x = ∫ |∇x|² = area` on the flat unit square (so the Dirichlet energy
/// `½ ∫ |∇x|²` is ½).
#[test]
fn energy_of_a_coordinate_is_the_area() {
    for m in [grid(5, 0.0, |_, _| 0.0), grid(8, 0.4, |_, _| 0.0)] {
        let x: Vec<f64> = m.vertices().iter().map(|p| p.x).collect();
        for s in schemes() {
            let e = quadratic_form(&s.assemble(&m).unwrap().stiffness, &x);
            assert!((e - 1.0).abs() < 1e-12, "{}: {e}", s.name());
        }
    }
}

/// Two triangles forming a square: weights in closed form.
#[test]
fn square_weights() {
    let m = mesh(
        &[
            [0.0, 0.0, 0.0],
            [2.0, 0.0, 0.0],
            [2.0, 2.0, 0.0],
            [0.0, 2.0, 0.0],
        ],
        &[[0, 1, 2], [0, 2, 3]],
    );
    let w = dense(&Cotangent.assemble(&m).unwrap().stiffness);
    #[rustfmt::skip]
    let expected = [
         1.0, -0.5,  0.0, -0.5,
        -0.5,  1.0, -0.5,  0.0,
         0.0, -0.5,  1.0, -0.5,
        -0.5,  0.0, -0.5,  1.0,
    ];
    for (a, b) in w.iter().zip(expected) {
        assert!((a - b).abs() < 1e-15);
    }
}

#[test]
fn invariant_under_rigid_motion() {
    let m = bumpy_sphere();
    let (c, s) = (0.6f64, 0.8f64);
    let moved = m
        .with_vertices(
            m.vertices()
                .iter()
                .map(|p| {
                    // rotate in the yz plane, then in the xy plane, then translate
                    let (y, z) = (c * p.y - s * p.z, s * p.y + c * p.z);
                    Point3::new(c * p.x - s * y + 10.0, s * p.x + c * y - 3.0, z + 7.0)
                })
                .collect(),
        )
        .unwrap();
    for sch in schemes() {
        let (a, b) = (sch.assemble(&m).unwrap(), sch.assemble(&moved).unwrap());
        let (wa, wb) = (dense(&a.stiffness), dense(&b.stiffness));
        for (x, y) in wa.iter().zip(&wb) {
            assert!((x - y).abs() < 1e-9, "{}", sch.name());
        }
        let (Mass::Diagonal(ma), Mass::Diagonal(mb)) = (&a.mass, &b.mass) else {
            panic!("lumped mass expected")
        };
        for (x, y) in ma.iter().zip(mb) {
            assert!((x - y).abs() < 1e-12);
        }
    }
}
