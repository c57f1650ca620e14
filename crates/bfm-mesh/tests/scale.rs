//! Geometry at extreme coordinate scales: measurements stay correct wherever their values
//! are representable, never panic, and the report flags meshes beyond the intrinsic
//! algorithms' range.

mod common;

use bfm_mesh::{
    MeshError, Point3, Problem, TriMesh, VertexAreaKind, EDGE_LENGTH_RANGE, MAX_COORDINATE,
};
use common::*;

/// The scales of the regressions: beyond the square root of the largest `f64` and near the
/// square root of the smallest normal one.
const SCALES: [f64; 4] = [1e160, 1e200, 1e-22, 1e-20];

fn relative_error(x: f64, y: f64) -> f64 {
    (x - y).abs() / y.abs()
}

#[test]
fn lengths_and_the_intrinsic_view_scale_with_the_coordinates() {
    let unit = torus(8, 6);
    let reference = unit.intrinsic();
    for s in SCALES {
        let m = unit.scaled(s).unwrap();
        let intrinsic = m.intrinsic();
        for (l, r) in intrinsic.lengths().iter().zip(reference.lengths()) {
            for k in 0..3 {
                assert!(relative_error(l[k], r[k] * s) < 1e-14, "scale {s}");
            }
        }
        assert!(relative_error(m.longest_edge(), unit.longest_edge() * s) < 1e-14);
        assert!(relative_error(m.mean_edge_length(), unit.mean_edge_length() * s) < 1e-14);
        // The normals do not depend on the scale.
        for (n, r) in m.vertex_normals().iter().zip(unit.vertex_normals()) {
            assert!((n - r).norm() < 1e-12, "scale {s}");
        }
        assert!((m.centroid().coords / s - unit.centroid().coords).norm() < 1e-12);
    }
}

#[test]
fn areas_are_correct_where_representable_and_infinite_beyond() {
    let unit = icosahedron();
    let area = unit.total_area();
    for s in [1e-150, 1e-22, 1e-20, 1e100, 1e150] {
        let m = unit.scaled(s).unwrap();
        assert!(
            relative_error(m.total_area(), area * s * s) < 1e-13,
            "scale {s}"
        );
        let lumped: f64 = m.vertex_areas(VertexAreaKind::MixedVoronoi).iter().sum();
        assert!(relative_error(lumped, area * s * s) < 1e-13, "scale {s}");
    }
    for s in [1e160, 1e200] {
        let m = unit.scaled(s).unwrap();
        assert_eq!(m.total_area(), f64::INFINITY, "scale {s}");
        assert!(m.face_areas().iter().all(|a| *a == f64::INFINITY));
    }
}

#[test]
fn normalization_is_scale_safe_and_exact_for_powers_of_two() {
    let unit = torus(8, 6);
    let normalized = unit.area_normalized();
    assert!((normalized.total_area() - 1.0).abs() < 1e-12);
    assert!(normalized.centroid().coords.norm() < 1e-12);
    for s in SCALES.into_iter().chain([1e-300, 1e300]) {
        let m = unit.scaled(s).unwrap().area_normalized();
        for (p, q) in m.vertices().iter().zip(normalized.vertices()) {
            assert!((p - q).norm() < 1e-12, "scale {s}");
        }
    }
    // A far offset moves nothing but the rounding.
    let far = TriMesh::new(
        unit.vertices()
            .iter()
            .map(|p| p + nalgebra::Vector3::new(1e3, -2e3, 5e2))
            .collect(),
        unit.faces().to_vec(),
    )
    .unwrap();
    for (p, q) in far
        .area_normalized()
        .vertices()
        .iter()
        .zip(normalized.vertices())
    {
        assert!((p - q).norm() < 1e-9);
    }
    // Powers of two scale exactly, so the normalized meshes are identical.
    assert_eq!(unit.scaled(0.5).unwrap().area_normalized(), normalized);
    assert_eq!(
        unit.scaled(2f64.powi(600)).unwrap().area_normalized(),
        normalized
    );
}

#[test]
fn the_report_flags_meshes_beyond_the_edge_length_range() {
    for s in SCALES {
        let m = icosahedron().scaled(s).unwrap();
        let r = m.report();
        let flagged = r.problems().iter().any(|p| matches!(p, Problem::Scale(_)));
        assert_eq!(flagged, s > 1.0, "scale {s}");
        // Scale-free tests find no degenerate face at any scale.
        assert!(r.zero_area_faces.is_empty() && r.needle_faces.is_empty());
        assert_eq!(
            r.problems().len(),
            usize::from(flagged),
            "{:?}",
            r.problems()
        );
        assert_eq!(m.check_scale().is_err(), flagged);
    }
    // One triangle with coordinates of 1e200.
    let big = mesh(
        vec![[1e200, 0.0, 0.0], [0.0, 1e200, 0.0], [0.0, 0.0, 1e200]],
        vec![[0, 1, 2]],
    );
    let problems = big
        .report()
        .problems()
        .iter()
        .map(|p| p.to_string())
        .collect::<Vec<_>>();
    assert_eq!(problems.len(), 1, "{problems:?}");
    assert!(
        problems[0].starts_with("edges up to 1.4e200 long"),
        "{}",
        problems[0]
    );
    assert!(matches!(
        big.check_scale(),
        Err(MeshError::Scale { longest_edge }) if longest_edge > 1e200
    ));
    assert!(EDGE_LENGTH_RANGE.contains(&1.0));
}

#[test]
fn coordinates_beyond_the_bound_are_refused_on_construction() {
    let v = vec![
        Point3::new(0.0, 0.0, 0.0),
        Point3::new(1e308, 0.0, 0.0),
        Point3::new(0.0, 1.0, 0.0),
    ];
    let e = TriMesh::new(v, vec![[0, 1, 2]]).unwrap_err();
    assert!(matches!(e, MeshError::CoordinateTooLarge { vertex: 1, .. }));
    assert!(e.to_string().contains("rescale the mesh"), "{e}");
    // At the bound itself every length is finite.
    let edge = mesh(
        vec![
            [-MAX_COORDINATE, 0.0, 0.0],
            [MAX_COORDINATE, 0.0, 0.0],
            [0.0, MAX_COORDINATE, 0.0],
        ],
        vec![[0, 1, 2]],
    );
    assert!(edge.intrinsic().lengths()[0].iter().all(|l| l.is_finite()));
    assert!(edge.scaled(4.0).is_err());
}
