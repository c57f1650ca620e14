//! The intrinsic stages at extreme scales: inside `EDGE_LENGTH_RANGE` the Laplacian, its
//! spectrum and fast marching scale as they should; outside it they refuse the mesh with
//! an error that says to rescale it, and nothing panics. (The matcher normalizes its input
//! and works at any scale: tests/input.rs.)

use bfm_geodesic::{DistanceSolver, FastMarching, Source};
use bfm_laplace::{AreaNormalizedCotangent, Discretization, LaplaceError};
use bfm_mesh::{MeshError, TriMesh, EDGE_LENGTH_RANGE};
use bfm_spectral::{relative_residual, Basis, Eigensolver, ShiftInvertLanczos};

/// The first eigenvalues and the relative residual of `mesh`'s ANCWS spectrum.
fn spectrum(mesh: &TriMesh) -> Result<(Vec<f64>, f64), LaplaceError> {
    let operator = AreaNormalizedCotangent::default().assemble(mesh)?;
    let basis = ShiftInvertLanczos::default().solve(&operator, 10).unwrap();
    Ok((
        basis.eigenvalues().to_vec(),
        relative_residual(&operator, &basis),
    ))
}

/// Geodesic distances from vertex 0.
fn distances(mesh: &TriMesh) -> Vec<f64> {
    let fmm = FastMarching::from_mesh(mesh).unwrap();
    fmm.distances(&[Source::vertex(0)]).unwrap()
}

#[test]
fn inside_the_range_spectra_and_distances_scale() {
    let unit = bfm_shapes::icosphere(3);
    let (values, residual) = spectrum(&unit).unwrap();
    assert!(residual < 1e-8, "{residual}");
    let reference = distances(&unit);
    let longest = unit.longest_edge();
    // The regression scales below 1, and the ends of the range.
    let ends = [
        0.99 * EDGE_LENGTH_RANGE.end() / longest,
        1.01 * EDGE_LENGTH_RANGE.start() / longest,
    ];
    for s in [1e-22, 1e-20].into_iter().chain(ends) {
        let mesh = unit.scaled(s).unwrap();
        let (scaled, residual) = spectrum(&mesh).unwrap();
        assert!(residual < 1e-8, "scale {s}: residual {residual}");
        for (x, y) in scaled.iter().zip(&values).skip(1) {
            assert!((x * s * s / y - 1.0).abs() < 1e-8, "scale {s}: {x} vs {y}");
        }
        for (x, y) in distances(&mesh).iter().zip(&reference) {
            assert!((x / s - y).abs() < 1e-9 * (1.0 + y), "scale {s}");
        }
    }
}

#[test]
fn outside_the_range_the_mesh_is_refused_with_a_reason() {
    let unit = bfm_shapes::icosphere(3);
    let longest = unit.longest_edge();
    let ends = [
        1.01 * EDGE_LENGTH_RANGE.end() / longest,
        0.99 * EDGE_LENGTH_RANGE.start() / longest,
    ];
    for s in [1e160, 1e200, 1e77, 1e-77, 1e-200].into_iter().chain(ends) {
        let mesh = unit.scaled(s).unwrap();
        let e = spectrum(&mesh).unwrap_err();
        assert!(
            matches!(e, LaplaceError::Mesh(MeshError::Scale { .. })),
            "scale {s}: {e}"
        );
        assert!(e.to_string().contains("rescale the mesh"), "{e}");
        let e = FastMarching::from_mesh(&mesh).unwrap_err();
        assert!(e.to_string().contains("rescale the mesh"), "{e}");
    }
}
