//! Accuracy and consistency of the geodesic distance solvers on shapes with known distances:
//! flat squares (Euclidean) and the unit sphere (great circles).

use bfm_geodesic::{
    distance_matrix, distance_rows, distance_rows_as, farthest_point_sampling, Dijkstra,
    DistanceMatrix, DistanceSolver, FastMarching, FastMarchingOptions, GeodesicError, HeatMethod,
    Source, UpdateRule, DEFAULT_MEMORY_LIMIT,
};
use bfm_mesh::{Point3, TriMesh};
use bfm_shapes::{grid, icosphere, jittered_grid};

/// Mean and max relative error of `d` against `exact`, over vertices where `keep` holds.
fn relative_errors(d: &[f64], exact: &[f64], keep: impl Fn(usize) -> bool) -> (f64, f64) {
    let errs: Vec<f64> = (0..d.len())
        .filter(|&i| keep(i))
        .map(|i| (d[i] - exact[i]).abs() / exact[i])
        .collect();
    let mean = errs.iter().sum::<f64>() / errs.len() as f64;
    (mean, errs.iter().cloned().fold(0.0, f64::max))
}

fn euclidean_from(mesh: &TriMesh, p: Point3<f64>) -> Vec<f64> {
    mesh.vertices().iter().map(|q| (q - p).norm()).collect()
}

/// The source vertex and its one-ring.
fn one_ring(mesh: &TriMesh, v: usize) -> Vec<bool> {
    let mut ring = vec![false; mesh.n_vertices()];
    for f in mesh.faces() {
        if f.contains(&(v as u32)) {
            for &w in f {
                ring[w as usize] = true;
            }
        }
    }
    ring
}

fn flat_meshes() -> Vec<(&'static str, TriMesh)> {
    vec![("grid", grid(30)), ("jittered", jittered_grid(30, 0.3, 11))]
}

fn great_circle(mesh: &TriMesh, v: usize) -> Vec<f64> {
    let p = mesh.vertices()[v].coords;
    mesh.vertices()
        .iter()
        .map(|q| p.dot(&q.coords).clamp(-1.0, 1.0).acos())
        .collect()
}

#[test]
fn fast_marching_is_euclidean_on_flat_grids() {
    for rule in [UpdateRule::PointSource, UpdateRule::PlanarFront] {
        for (name, mesh) in flat_meshes() {
            let options = FastMarchingOptions {
                update: rule,
                ..Default::default()
            };
            let fmm = FastMarching::with_options(&mesh.intrinsic(), options).unwrap();
            for v in [0, 465, 480, 960] {
                let d = fmm.distances(&[Source::vertex(v)]).unwrap();
                let exact = euclidean_from(&mesh, mesh.vertices()[v]);
                let ring = one_ring(&mesh, v);
                let (mean, max) = relative_errors(&d, &exact, |i| !ring[i]);
                println!("{rule:?} {name} v{v}: mean {mean:.2e} max {max:.2e}");
                // the planar front is first-order: its largest errors sit two or three rings
                // from the source, where the wavefront is far from planar
                let (mean_tol, max_tol) = match rule {
                    UpdateRule::PointSource => (0.01, 0.03),
                    UpdateRule::PlanarFront => (0.02, 0.25),
                };
                assert!(
                    mean < mean_tol && max < max_tol,
                    "{rule:?} {name} v{v}: {mean} {max}"
                );
            }
        }
    }
}

#[test]
fn fast_marching_matches_great_circles_on_the_sphere() {
    let mesh = icosphere(4);
    let fmm = FastMarching::from_mesh(&mesh).unwrap();
    for v in [0, 100, 1000, 2561] {
        let d = fmm.distances(&[Source::vertex(v)]).unwrap();
        let (mean, max) = relative_errors(&d, &great_circle(&mesh, v), |i| i != v);
        println!("sphere v{v}: mean {mean:.2e} max {max:.2e}");
        assert!(mean < 0.01, "v{v}: mean {mean}");
    }
}

#[test]
fn heat_method_is_within_its_bias_on_the_sphere() {
    let mesh = icosphere(4);
    let heat = HeatMethod::from_mesh(&mesh).unwrap();
    for v in [0, 1000] {
        let d = heat.distances(&[Source::vertex(v)]).unwrap();
        let (mean, _) = relative_errors(&d, &great_circle(&mesh, v), |i| i != v);
        println!("heat sphere v{v}: mean {mean:.2e}");
        assert!(mean < 0.05, "v{v}: mean {mean}");
    }
    assert!(matches!(
        heat.distances(&[Source::vertex(0).with_initial_distance(1.0)]),
        Err(GeodesicError::Unsupported { .. })
    ));
}

#[test]
fn heat_method_on_flat_grid() {
    let mesh = jittered_grid(30, 0.3, 3);
    let heat = HeatMethod::from_mesh(&mesh).unwrap();
    let v = 480;
    let d = heat.distances(&[Source::vertex(v)]).unwrap();
    let exact = euclidean_from(&mesh, mesh.vertices()[v]);
    let ring = one_ring(&mesh, v);
    let (mean, _) = relative_errors(&d, &exact, |i| !ring[i]);
    println!("heat grid: mean {mean:.2e}");
    assert!(mean < 0.05, "mean {mean}");
}

#[test]
fn distances_are_nearly_symmetric() {
    for mesh in [jittered_grid(20, 0.3, 5), icosphere(3)] {
        let fmm = FastMarching::from_mesh(&mesh).unwrap();
        let all = distance_matrix(&fmm, DEFAULT_MEMORY_LIMIT).unwrap();
        let n = mesh.n_vertices();
        let mut worst = 0.0f64;
        for i in 0..n {
            for j in 0..i {
                let (a, b) = (all.get(i, j) as f64, all.get(j, i) as f64);
                worst = worst.max((a - b).abs() / a.max(b));
            }
        }
        println!("asymmetry {worst:.2e}");
        assert!(worst < 0.02, "worst relative asymmetry {worst}");
    }
}

/// A jittered grid (obtuse triangles) lifted onto the paraboloid z = x² + 3y², stretched
/// `stretch` times along x (long slivers).
fn curved_jittered(stretch: f64) -> TriMesh {
    let g = jittered_grid(40, 0.3, 7);
    let vertices = g
        .vertices()
        .iter()
        .map(|p| {
            let (x, y) = (stretch * p.x, p.y);
            Point3::new(x, y, x * x + 3.0 * y * y)
        })
        .collect();
    TriMesh::new(vertices, g.faces().to_vec()).unwrap()
}

#[test]
fn fast_marching_never_undercuts_the_straight_line() {
    // a geodesic is never shorter than the chord; unfolding obtuse corners over several
    // faces once produced virtual edges whose point-source updates fed underestimates into
    // each other, down to 64 % of the chord on these meshes (in 36 and 69 of the 100 rows)
    for stretch in [1.0, 4.0] {
        let mesh = curved_jittered(stretch);
        let n = mesh.n_vertices();
        let picks: Vec<usize> = (0..100).map(|k| k * n / 100).collect();
        let sources: Vec<Source> = picks.iter().map(|&v| Source::vertex(v)).collect();
        for rule in [UpdateRule::PointSource, UpdateRule::PlanarFront] {
            let options = FastMarchingOptions {
                update: rule,
                ..Default::default()
            };
            let fmm = FastMarching::with_options(&mesh.intrinsic(), options).unwrap();
            let rows = distance_rows(&fmm, &sources, DEFAULT_MEMORY_LIMIT).unwrap();
            let p = mesh.vertices();
            let mut worst = f64::INFINITY;
            for (k, &i) in picks.iter().enumerate() {
                for j in (0..n).filter(|&j| j != i) {
                    worst = worst.min(rows.get(k, j) as f64 / (p[i] - p[j]).norm());
                }
            }
            println!("stretch {stretch} {rule:?}: min distance / chord {worst:.6}");
            assert!(worst > 1.0 - 1e-6, "stretch {stretch} {rule:?}: {worst}");
        }
    }
}

#[test]
fn multiple_sources_give_the_minimum() {
    let mesh = jittered_grid(24, 0.3, 2);
    let fmm = FastMarching::from_mesh(&mesh).unwrap();
    let dijkstra = Dijkstra::from_mesh(&mesh).unwrap();
    let picks = [
        Source::vertex(30),
        Source::vertex(400).with_initial_distance(0.1),
        Source::in_face(700, [0.2, 0.3, 0.5]),
    ];
    // fast marching: exact up to the edge updates used where the two sources' fronts meet
    for (name, tol) in [("fmm", 1e-3), ("dijkstra", 0.0)] {
        let solve = |s: &[Source]| match name {
            "fmm" => fmm.distances(s).unwrap(),
            _ => dijkstra.distances(s).unwrap(),
        };
        let joint = solve(&picks);
        let singles: Vec<Vec<f64>> = picks
            .iter()
            .map(|s| solve(std::slice::from_ref(s)))
            .collect();
        for i in 0..mesh.n_vertices() {
            let min = singles.iter().map(|d| d[i]).fold(f64::INFINITY, f64::min);
            assert!(
                (joint[i] - min).abs() <= tol * min.max(1e-3),
                "{name} vertex {i}: {} vs {min}",
                joint[i]
            );
        }
    }
}

#[test]
fn sources_inside_faces_are_exact_on_flat_meshes() {
    for (name, mesh) in flat_meshes() {
        let fmm = FastMarching::from_mesh(&mesh).unwrap();
        for (face, bary) in [
            (0, [0.2, 0.3, 0.5]),
            (871, [1.0 / 3.0; 3]),
            (1799, [0.05, 0.9, 0.05]),
        ] {
            let p = mesh.face_points(face);
            let point =
                Point3::from(bary[0] * p[0].coords + bary[1] * p[1].coords + bary[2] * p[2].coords);
            let d = fmm.distances(&[Source::in_face(face, bary)]).unwrap();
            let exact = euclidean_from(&mesh, point);
            let worst = d
                .iter()
                .zip(&exact)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            println!("{name} face {face}: max abs error {worst:.2e}");
            assert!(worst < 1e-9, "{name} face {face}: {worst}");
        }
    }
}

#[test]
fn dijkstra_bounds_fast_marching_and_euclidean_from_above() {
    for (name, mesh) in flat_meshes() {
        let fmm = FastMarching::from_mesh(&mesh).unwrap();
        let dijkstra = Dijkstra::from_mesh(&mesh).unwrap();
        for v in [0, 480] {
            let src = [Source::vertex(v)];
            let (f, g) = (
                fmm.distances(&src).unwrap(),
                dijkstra.distances(&src).unwrap(),
            );
            let exact = euclidean_from(&mesh, mesh.vertices()[v]);
            for i in 0..mesh.n_vertices() {
                assert!(
                    g[i] >= f[i] - 1e-12,
                    "{name} {v}->{i}: dijkstra {} < fmm {}",
                    g[i],
                    f[i]
                );
                assert!(g[i] >= exact[i] - 1e-12, "{name} {v}->{i}: below euclidean");
            }
        }
    }
}

#[test]
fn rows_match_single_solves_and_the_limit_is_enforced() {
    let mesh = icosphere(3);
    let fmm = FastMarching::from_mesh(&mesh).unwrap();
    let sources = [Source::vertex(3), Source::in_face(10, [0.5, 0.25, 0.25])];
    let rows = distance_rows(&fmm, &sources, DEFAULT_MEMORY_LIMIT).unwrap();
    for (k, s) in sources.iter().enumerate() {
        let single = fmm.distances(std::slice::from_ref(s)).unwrap();
        let row: Vec<f64> = rows.row(k).iter().map(|&x| x as f64).collect();
        assert!(row
            .iter()
            .zip(&single)
            .all(|(a, b)| (a - b).abs() <= 1e-6 * b.max(1.0)));
    }
    // In f64 the rows are the single solves exactly, and f32 is their rounding.
    let wide: DistanceMatrix<f64> = distance_rows_as(&fmm, &sources, DEFAULT_MEMORY_LIMIT).unwrap();
    for (k, s) in sources.iter().enumerate() {
        assert_eq!(
            wide.row(k),
            &fmm.distances(std::slice::from_ref(s)).unwrap()[..]
        );
        let rounded: Vec<f32> = wide.row(k).iter().map(|&d| d as f32).collect();
        assert_eq!(rows.row(k), &rounded[..]);
    }
    let n = mesh.n_vertices();
    assert!(matches!(
        distance_rows_as::<f64, _>(&fmm, &sources, (2 * n * 8 - 1) as u64),
        Err(GeodesicError::MatrixTooLarge { needed, .. }) if needed == (2 * n * 8) as u64
    ));
    assert!(matches!(
        distance_matrix(&fmm, (n * n * 4 - 1) as u64),
        Err(GeodesicError::MatrixTooLarge { needed, .. }) if needed == (n * n * 4) as u64
    ));
    assert!(matches!(
        distance_rows(&fmm, &[Source::vertex(n)], DEFAULT_MEMORY_LIMIT),
        Err(GeodesicError::VertexOutOfRange { .. })
    ));
}

#[test]
fn farthest_point_sampling_spreads_samples() {
    let mesh = grid(20);
    let fmm = FastMarching::from_mesh(&mesh).unwrap();
    // from corner 0 the farthest vertex is the opposite corner 440
    let s = farthest_point_sampling(&fmm, 4, Some(0)).unwrap();
    assert_eq!(&s[..2], &[0, 440]);
    let mut sorted = s.clone();
    sorted.sort_unstable();
    sorted.dedup();
    assert_eq!(sorted.len(), 4);
    // the deterministic start is the vertex farthest from vertex 0
    assert_eq!(farthest_point_sampling(&fmm, 1, None).unwrap(), vec![440]);
    // covering radius shrinks as samples are added
    let cover = |k: usize| {
        let s = farthest_point_sampling(&fmm, k, None).unwrap();
        let src: Vec<Source> = s.iter().map(|&v| Source::vertex(v)).collect();
        fmm.distances(&src).unwrap().into_iter().fold(0.0, f64::max)
    };
    let radii: Vec<f64> = [1, 4, 16, 64].into_iter().map(cover).collect();
    assert!(radii.windows(2).all(|w| w[1] < w[0]), "{radii:?}");
    assert!(matches!(
        farthest_point_sampling(&fmm, mesh.n_vertices() + 1, None),
        Err(GeodesicError::TooManySamples { .. })
    ));
}
