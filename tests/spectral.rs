//! bfm-spectral on meshes and point clouds: analytic spectra of the sphere and the
//! square, accuracy at k = 100, agreement with the dense oracle, disconnected meshes.

use bfm_laplace::{
    point_cloud_laplacian, AreaNormalizedCotangent, Discretization, LaplaceOperator,
    DEFAULT_NEIGHBORS,
};
use bfm_mesh::{Point3, TriMesh};
use bfm_shapes::{fibonacci_sphere, grid, icosphere, jittered_grid};
use bfm_spectral::{
    orthonormality_error, relative_residual, subspace_sine, Basis, DenseSolver, Eigensolver,
    ShiftInvertLanczos,
};
use std::f64::consts::PI;

fn ancws(mesh: &TriMesh) -> LaplaceOperator {
    AreaNormalizedCotangent::default().assemble(mesh).unwrap()
}

#[test]
fn icosphere_gives_spherical_harmonics() {
    let op = ancws(&icosphere(4));
    assert!(op.n() >= 2500);
    // l = 0..=5: eigenvalue l(l+1) with multiplicity 2l+1, 36 functions.
    let basis = ShiftInvertLanczos::default().solve(&op, 36).unwrap();
    let mut column = 0;
    for l in 0..=5usize {
        let exact = (l * (l + 1)) as f64;
        for _ in 0..2 * l + 1 {
            let got = basis.eigenvalues()[column];
            if l == 0 {
                assert!(got.abs() < 1e-8, "λ0 = {got}");
            } else {
                assert!((got - exact).abs() < 0.02 * exact, "l={l}: {got}");
            }
            column += 1;
        }
    }
    assert!(relative_residual(&op, &basis) < 1e-9);
}

#[test]
fn unit_square_gives_neumann_spectrum() {
    let op = ancws(&grid(40));
    let mut exact: Vec<f64> = (0..6)
        .flat_map(|a| (0..6).map(move |b| PI * PI * (a * a + b * b) as f64))
        .collect();
    exact.sort_by(f64::total_cmp);
    let k = 15;
    let basis = ShiftInvertLanczos::default().solve(&op, k).unwrap();
    assert!(basis.eigenvalues()[0].abs() < 1e-8);
    for (got, want) in basis.eigenvalues().iter().zip(&exact).skip(1) {
        assert!((got - want).abs() < 0.02 * want, "{got} vs {want}");
    }
}

#[test]
fn hundred_eigenpairs_are_accurate_on_a_5k_mesh() {
    let op = ancws(&jittered_grid(70, 0.3, 3));
    assert!(op.n() > 5000);
    let basis = ShiftInvertLanczos::default().solve(&op, 100).unwrap();
    assert_eq!((basis.n(), basis.k()), (op.n(), 100));
    assert!(relative_residual(&op, &basis) < 1e-8);
    assert!(orthonormality_error(&basis) < 1e-8);
    assert!(basis.eigenvalues().windows(2).all(|w| w[0] <= w[1]));
}

#[test]
fn lanczos_agrees_with_dense_on_small_meshes() {
    for mesh in [icosphere(2), jittered_grid(13, 0.3, 5)] {
        let op = ancws(&mesh);
        let k = 25;
        let dense = DenseSolver::default().solve(&op, k).unwrap();
        let lanczos = ShiftInvertLanczos::default().solve(&op, k).unwrap();
        let top = dense.eigenvalues()[k - 1];
        for (a, d) in lanczos.eigenvalues().iter().zip(dense.eigenvalues()) {
            assert!((a - d).abs() <= 1e-9 * top, "{a} vs {d}");
        }
        // Eigenspaces: group numerically equal eigenvalues (the icosphere keeps
        // multiplicities) and compare the spans.
        let values = dense.eigenvalues();
        let mut start = 0;
        for i in 1..=k {
            if i == k || values[i] - values[i - 1] > 1e-7 * top {
                assert!(
                    subspace_sine(&dense, &lanczos, start..i) < 1e-6,
                    "{start}..{i}"
                );
                start = i;
            }
        }
    }
}

#[test]
fn two_spheres_give_two_zero_eigenvalues() {
    let a = icosphere(3);
    let offset = a.n_vertices() as u32;
    let mut vertices = a.vertices().to_vec();
    vertices.extend(
        a.vertices()
            .iter()
            .map(|p| Point3::new(p.x + 3.0, p.y, p.z)),
    );
    let mut faces = a.faces().to_vec();
    faces.extend(a.faces().iter().map(|f| f.map(|i| i + offset)));
    let op = ancws(&TriMesh::new(vertices, faces).unwrap());
    let basis = ShiftInvertLanczos::default().solve(&op, 8).unwrap();
    let l = basis.eigenvalues();
    assert!(l[0].abs() < 1e-8 && l[1].abs() < 1e-8, "{l:?}");
    // then the l = 1 harmonics of both spheres: six eigenvalues ≈ 2
    assert!(
        l[2..].iter().all(|&x| (x - 2.0).abs() < 0.02 * 2.0),
        "{l:?}"
    );
}

/// The point-cloud Laplacian of 5000 points on the unit sphere has the spectrum of the
/// sphere: 0, then 2 (three times), then 6 (five times); its mass is the sphere's area.
/// (Measured: 1.9995–1.9998 and 5.989–5.999, area within 0.03 %.)
#[test]
fn point_cloud_sphere_gives_spherical_harmonics() {
    let op = point_cloud_laplacian(&fibonacci_sphere(5000), DEFAULT_NEIGHBORS).unwrap();
    let area: f64 = op.mass.vertex_weights().iter().sum();
    assert!((area - 4.0 * PI).abs() < 0.002 * 4.0 * PI, "area {area}");
    let basis = ShiftInvertLanczos::default().solve(&op, 9).unwrap();
    let l = basis.eigenvalues();
    println!("mass {area:.4} (4π = {:.4}), eigenvalues {l:?}", 4.0 * PI);
    assert!(l[0].abs() < 1e-8, "{l:?}");
    for (i, &got) in l.iter().enumerate().skip(1) {
        let exact = if i < 4 { 2.0 } else { 6.0 };
        assert!((got - exact).abs() < 0.01 * exact, "λ{i} = {got}: {l:?}");
    }
    assert!(relative_residual(&op, &basis) < 1e-9);
}
