//! The metric on flat grids, where fast marching is exact along grid lines.

mod common;

use bfm_eval::{point_errors, score_map, EvalError, GeodesicCache, Shape};
use bfm_mesh::PointMap;
use common::{at, grid, grid_shape, map, mirror, temp_dir};

#[test]
fn identity_map_has_zero_error() {
    let dir = temp_dir("identity");
    let a = grid_shape("a", 6, 5, 0.5);
    let b = grid_shape("b", 6, 5, 0.5);
    let mut cache = GeodesicCache::new(&dir).unwrap();
    let rows = cache.rows(&b).unwrap();
    let identity = PointMap::identity(30);
    let s = score_map(&a, &b, rows, &identity, "identity").unwrap();
    assert_eq!(s.n_points, 30);
    assert_eq!(s.direct.mean, 0.0);
    assert_eq!(s.direct.mr, [1.0; 5]);
    assert!(s.direct.curve.iter().all(|&m| m == 1.0));
    let sym = s.symmetric.unwrap();
    assert_eq!((sym.mean, sym.mr[0]), (0.0, 1.0));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn one_step_shift_costs_step_over_sqrt_area() {
    let dir = temp_dir("shift");
    let (nx, ny, step) = (11, 7, 0.5);
    let a = grid_shape("a", nx, ny, step);
    let b = grid_shape("b", nx, ny, step);
    let area = ((nx - 1) as f64 * step) * ((ny - 1) as f64 * step);
    let expected = step / area.sqrt();
    let mut cache = GeodesicCache::new(&dir).unwrap();
    let rows = cache.rows(&b).unwrap();
    // Every vertex one step along x (the last column one step back), or along y.
    let n = nx * ny;
    let along_x = map(
        (0..n).map(|k| {
            let (x, y) = (k % nx, k / nx);
            at(nx, if x + 1 < nx { x + 1 } else { x - 1 }, y)
        }),
        n,
    );
    let along_y = map(
        (0..n).map(|k| {
            let (x, y) = (k % nx, k / nx);
            at(nx, x, if y + 1 < ny { y + 1 } else { y - 1 })
        }),
        n,
    );
    for map in [along_x, along_y] {
        let e = point_errors(&a, &b, rows, &map, "shift").unwrap();
        for err in &e.direct {
            assert!((err - expected).abs() < 1e-6, "{err} vs {expected}");
        }
        let s = score_map(&a, &b, rows, &map, "shift").unwrap();
        assert!((s.direct.mean - expected).abs() < 1e-6);
        assert!(expected > 0.1 && expected < 0.25);
        assert_eq!(s.direct.mr, [0.0, 0.0, 0.0, 0.0, 1.0]); // 0.1 < 0.129 ≤ 0.25
                                                            // The mirrored template is nowhere closer than one step.
        let sym = s.symmetric.unwrap();
        assert!((sym.mean - s.direct.mean).abs() < 1e-12);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn mirror_map_is_wrong_directly_but_right_symmetrically() {
    let dir = temp_dir("mirror");
    let (nx, ny) = (8, 4);
    let a = grid_shape("a", nx, ny, 1.0);
    let b = grid_shape("b", nx, ny, 1.0);
    let mut cache = GeodesicCache::new(&dir).unwrap();
    let rows = cache.rows(&b).unwrap();
    let mirrored = mirror(nx, nx * ny);
    let s = score_map(&a, &b, rows, &mirrored, "mirror").unwrap();
    // Point (x, y) lands at (7 - x, y): error |7 - 2x| / sqrt(7 * 3), mean 4 / sqrt(21).
    let expected = 4.0 / 21f64.sqrt();
    assert!((s.direct.mean - expected).abs() < 1e-6, "{}", s.direct.mean);
    assert_eq!(s.symmetric.unwrap().mean, 0.0);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn without_symmetric_truth_there_is_no_symmetric_score() {
    let dir = temp_dir("nosym");
    let mesh = grid(4, 4, 1.0);
    let a = Shape::new("a", mesh.clone(), map([0, 5, 15], 16), None).unwrap();
    let b = Shape::new("b", mesh, map([0, 5, 15], 16), None).unwrap();
    let mut cache = GeodesicCache::new(&dir).unwrap();
    let rows = cache.rows(&b).unwrap();
    assert_eq!(rows.sources(), &[0, 5, 15]);
    let s = score_map(&a, &b, rows, &PointMap::identity(16), "id").unwrap();
    assert_eq!(s.n_points, 3);
    assert!(s.symmetric.is_none());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_maps_and_mismatched_inputs_are_named() {
    let dir = temp_dir("badmap");
    let a = grid_shape("a", 4, 3, 1.0);
    let b = grid_shape("b", 4, 3, 1.0);
    let other = grid_shape("other", 4, 3, 2.0);
    let mut cache = GeodesicCache::new(&dir).unwrap();
    let rows = cache.rows(&b).unwrap().clone();
    let short = map(0..11, 12);
    let err = score_map(&a, &b, &rows, &short, "maps/a_b.map").unwrap_err();
    assert!(matches!(
        err,
        EvalError::MapLength {
            found: 11,
            expected: 12,
            ..
        }
    ));
    assert!(err.to_string().contains("maps/a_b.map"), "{err}");
    let far = map(0..12, 13);
    let err = score_map(&a, &b, &rows, &far, "maps/a_b.map").unwrap_err();
    assert!(matches!(
        err,
        EvalError::MapTarget {
            found: 13,
            n_target: 12,
            ..
        }
    ));
    assert!(err.to_string().contains("maps/a_b.map"), "{err}");
    // Rows of b used for another target; templates of different sizes.
    let identity = PointMap::identity(12);
    let onto_0 = map([0; 12], 12);
    let err = score_map(&a, &other, &rows, &onto_0, "m").unwrap_err();
    assert!(matches!(err, EvalError::RowsMismatch { .. }), "{err}");
    let fewer = Shape::new("few", a.mesh.clone(), map([0, 1], 12), None).unwrap();
    let err = score_map(&fewer, &b, &rows, &identity, "m").unwrap_err();
    assert!(matches!(err, EvalError::TemplateMismatch { .. }), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn shapes_reject_ground_truth_outside_the_mesh() {
    let mesh = grid(3, 3, 1.0);
    let err = Shape::new("s", mesh.clone(), map([0, 9], 10), None).unwrap_err();
    assert!(err.to_string().contains("maps into 10 vertices"), "{err}");
    let err = Shape::new("s", mesh, map([0, 1], 9), Some(map([0], 9))).unwrap_err();
    assert!(
        err.to_string()
            .contains("symmetric ground truth has 1 points"),
        "{err}"
    );
}
