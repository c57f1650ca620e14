//! bfm-laplace on the built-in shapes of bfm-shapes: analytic spectra and flat-domain
//! identities.

use bfm_laplace::{
    cotangent_stiffness, intrinsic_delaunay, AreaNormalizedCotangent, Cotangent, Discretization,
    IntrinsicDelaunay, LaplaceOperator, Mass, Robust,
};
use bfm_mesh::{Point3, TriMesh, Vector3, VertexAreaKind};
use bfm_shapes::{grid, icosphere, jittered_grid};

/// `W x` for the stiffness W of `op`.
fn apply(op: &LaplaceOperator, x: &[f64]) -> Vec<f64> {
    op.stiffness
        .row_iter()
        .map(|r| {
            r.col_indices()
                .iter()
                .zip(r.values())
                .map(|(&j, v)| v * x[j])
                .sum()
        })
        .collect()
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn lumped(op: &LaplaceOperator) -> &[f64] {
    match &op.mass {
        Mass::Diagonal(d) => d,
        Mass::Sparse(_) => panic!("lumped mass expected"),
    }
}

fn coordinate(m: &TriMesh, k: usize) -> Vec<f64> {
    m.vertices().iter().map(|p| p[k]).collect()
}

/// On the unit sphere the coordinate functions are eigenfunctions with eigenvalue 2.
#[test]
fn sphere_coordinates_have_eigenvalue_two() {
    let m = icosphere(4);
    for areas in [VertexAreaKind::Barycentric, VertexAreaKind::MixedVoronoi] {
        for s in [
            &AreaNormalizedCotangent { areas } as &dyn Discretization,
            &IntrinsicDelaunay { areas },
        ] {
            let op = s.assemble(&m).unwrap();
            let mass = lumped(&op);
            assert!((mass.iter().sum::<f64>() - m.total_area()).abs() < 1e-10);
            for k in 0..3 {
                let x = coordinate(&m, k);
                let wx = apply(&op, &x);
                let mx: Vec<f64> = x.iter().zip(mass).map(|(a, b)| a * b).collect();
                let rayleigh = dot(&x, &wx) / dot(&x, &mx);
                assert!((rayleigh - 2.0).abs() < 2e-3, "{}: {rayleigh}", s.name());
                let residual: Vec<f64> = wx.iter().zip(&mx).map(|(a, b)| a - 2.0 * b).collect();
                let rel = (dot(&residual, &residual) / dot(&mx, &mx)).sqrt() / 2.0;
                assert!(rel < 0.02, "{}: relative residual {rel}", s.name());
            }
        }
    }
}

/// The icosphere and the regular grid are already Delaunay: the intrinsic Laplacian is the
/// plain cotangent one.
#[test]
fn delaunay_shapes_are_not_flipped() {
    for m in [icosphere(3), grid(12)] {
        let im = m.intrinsic();
        let d = intrinsic_delaunay(&im).unwrap();
        assert_eq!(d.flips, 0);
        assert_eq!(cotangent_stiffness(&d.mesh), cotangent_stiffness(&im));
        assert_eq!(
            IntrinsicDelaunay::default().assemble(&m),
            AreaNormalizedCotangent::default().assemble(&m)
        );
    }
}

/// Flat unit squares: linear precision inside, `∫|∇x|² = 1`, unit total mass, and
/// non-negative interior weights after flipping.
#[test]
fn flat_squares() {
    let n = 16;
    for m in [grid(n), jittered_grid(n, 0.2, 3)] {
        assert!((m.total_area() - 1.0).abs() < 1e-12, "no folded triangle");
        let x = coordinate(&m, 0);
        let f: Vec<f64> = m.vertices().iter().map(|p| 0.5 - p.x + 2.0 * p.y).collect();
        for s in [
            &Cotangent as &dyn Discretization,
            &AreaNormalizedCotangent::default(),
            &IntrinsicDelaunay::default(),
        ] {
            let op = s.assemble(&m).unwrap();
            let e = dot(&x, &apply(&op, &x));
            assert!((e - 1.0).abs() < 1e-12, "{}: {e}", s.name());
            let wf = apply(&op, &f);
            for (v, p) in m.vertices().iter().enumerate() {
                if p.x > 0.0 && p.y > 0.0 && p.x < 1.0 && p.y < 1.0 {
                    assert!(wf[v].abs() < 1e-12, "{}: {}", s.name(), wf[v]);
                }
            }
            if s.name() != "cws" {
                assert!((lumped(&op).iter().sum::<f64>() - 1.0).abs() < 1e-12);
            }
        }
    }
    let m = jittered_grid(n, 0.2, 3);
    let d = intrinsic_delaunay(&m.intrinsic()).unwrap();
    assert!(d.flips > 0);
    let on_boundary = |v: usize| {
        let p = m.vertices()[v];
        p.x == 0.0 || p.y == 0.0 || p.x == 1.0 || p.y == 1.0
    };
    for (i, j, v) in cotangent_stiffness(&d.mesh).triplet_iter() {
        if i != j && !(on_boundary(i) && on_boundary(j)) {
            assert!(*v <= 1e-12, "W[{i},{j}] = {v}");
        }
    }
}

/// On closed manifold meshes the robust Laplacian (tufted cover of two copies, halved) is
/// the intrinsic Delaunay one, entry by entry, whatever the mass.
#[test]
fn robust_equals_intrinsic_delaunay_on_icospheres() {
    let bumpy = {
        let m = icosphere(3);
        let moved = m
            .vertices()
            .iter()
            .map(|p| {
                // A deterministic jitter of about a third of an edge, then a bumpy radius.
                let jitter = Vector3::new(
                    (17.0 * p.x + 3.0 * p.y).sin(),
                    (11.0 * p.y + 5.0 * p.z).cos(),
                    (13.0 * p.z + 7.0 * p.x).sin(),
                ) * 0.04;
                let d = (p.coords + jitter).normalize();
                Point3::from(d * (1.0 + 0.2 * (3.0 * d.x).sin() * (2.0 * d.y + d.z).cos()))
            })
            .collect();
        m.with_vertices(moved).unwrap()
    };
    assert!(intrinsic_delaunay(&bumpy.intrinsic()).unwrap().flips > 0);
    for m in [icosphere(3), bumpy] {
        for areas in [VertexAreaKind::Barycentric, VertexAreaKind::MixedVoronoi] {
            let robust = Robust {
                areas,
                ..Robust::default()
            }
            .assemble(&m)
            .unwrap();
            let delaunay = IntrinsicDelaunay { areas }.assemble(&m).unwrap();
            assert_eq!(robust.stiffness.nnz(), delaunay.stiffness.nnz());
            for (i, j, v) in robust.stiffness.triplet_iter() {
                let d = delaunay.stiffness.get_entry(i, j).unwrap().into_value();
                assert!((v - d).abs() < 1e-10, "W[{i},{j}]: {v} vs {d}");
            }
            for (a, b) in lumped(&robust).iter().zip(lumped(&delaunay)) {
                assert!((a - b).abs() < 1e-12, "{a} vs {b}");
            }
        }
    }
}
