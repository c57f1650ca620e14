//! Geodesic distances on point clouds: the heat method on the cloud Laplacian's intrinsic
//! triangulation and Dijkstra on the k-nearest-neighbour graph, against exact distances on
//! the unit sphere (great circles) and the plane (straight lines); invariances; input
//! errors. `cargo test -p bfm-geodesic --test point_cloud -- --nocapture` prints the
//! measured errors.

use std::time::Instant;

use bfm_geodesic::{Dijkstra, DistanceSolver, GeodesicError, HeatMethod, HeatOptions, Source};
use bfm_laplace::{LaplaceError, DEFAULT_NEIGHBORS};
use bfm_mesh::{Point3, Vector3};
use bfm_shapes::{fibonacci_sphere, icosphere, jittered_grid};
use nalgebra::{Rotation3, Translation3, Unit};

/// The great-circle distance between two points of the unit sphere.
fn great_circle(a: &Point3<f64>, b: &Point3<f64>) -> f64 {
    let (a, b) = (a.coords.normalize(), b.coords.normalize());
    a.cross(&b).norm().atan2(a.dot(&b))
}

/// Mean and largest relative error of `d` against `exact` over the points with
/// `exact > min_exact` (away from the source, where relative errors are undefined).
fn relative_errors(d: &[f64], exact: &[f64], min_exact: f64) -> (f64, f64) {
    let errors: Vec<f64> = d
        .iter()
        .zip(exact)
        .filter(|(_, &e)| e > min_exact)
        .map(|(x, e)| (x - e).abs() / e)
        .collect();
    let mean = errors.iter().sum::<f64>() / errors.len() as f64;
    (mean, errors.iter().cloned().fold(0.0, f64::max))
}

/// The sources of the sphere tests: a pole, a point near the equator and one in between.
fn sphere_sources(n: usize) -> [usize; 3] {
    [0, n / 2, n / 5]
}

/// The heat method on a sphere cloud, mean relative error over `sources` (and the largest)
/// against great circles, for points more than 0.1 (radians) from the source.
fn sphere_heat_error(solver: &impl DistanceSolver, points: &[Point3<f64>]) -> (f64, f64) {
    let mut worst = (0.0, 0.0f64);
    let sources = sphere_sources(points.len());
    for s in sources {
        let d = solver.distances(&[Source::vertex(s)]).unwrap();
        let exact: Vec<f64> = points.iter().map(|p| great_circle(&points[s], p)).collect();
        let (mean, max) = relative_errors(&d, &exact, 0.1);
        worst = (worst.0 + mean / sources.len() as f64, worst.1.max(max));
    }
    worst
}

/// Heat distances on Fibonacci spheres and on the vertices of an icosphere taken as a cloud
/// are within a few percent of great circles (mean relative error); the mesh's own heat
/// method is printed beside the latter.
#[test]
fn heat_on_sphere_clouds_matches_great_circles() {
    for n in [2000, 5000] {
        let points = fibonacci_sphere(n);
        let start = Instant::now();
        let heat = HeatMethod::from_point_cloud(&points, DEFAULT_NEIGHBORS, HeatOptions::default())
            .unwrap();
        let built = start.elapsed().as_secs_f64();
        let start = Instant::now();
        let (mean, max) = sphere_heat_error(&heat, &points);
        let per_source = start.elapsed().as_secs_f64() / 3.0;
        println!(
            "heat, Fibonacci sphere of {n} points, {DEFAULT_NEIGHBORS} neighbours: mean relative \
             error {:.2} %, max {:.1} % (3 sources, points > 0.1 from the source); solver built \
             in {built:.2} s, {:.1} ms per source with the error computation",
            100.0 * mean,
            100.0 * max,
            1e3 * per_source
        );
        assert!(mean < 0.02, "mean relative error {mean}");
    }
    let mesh = icosphere(4);
    let cloud =
        HeatMethod::from_point_cloud(mesh.vertices(), DEFAULT_NEIGHBORS, HeatOptions::default())
            .unwrap();
    let on_mesh = HeatMethod::from_mesh(&mesh).unwrap();
    let (cloud_mean, cloud_max) = sphere_heat_error(&cloud, mesh.vertices());
    let (mesh_mean, mesh_max) = sphere_heat_error(&on_mesh, mesh.vertices());
    println!(
        "heat, icosphere(4) vertices ({}): as a cloud mean {:.2} % (max {:.1} %), on the mesh \
         mean {:.2} % (max {:.1} %)",
        mesh.n_vertices(),
        100.0 * cloud_mean,
        100.0 * cloud_max,
        100.0 * mesh_mean,
        100.0 * mesh_max
    );
    assert!(cloud_mean < 0.02, "mean relative error {cloud_mean}");
    // the cloud finds the mesh's triangles: it does as well as the mesh
    assert!((cloud_mean - mesh_mean).abs() < 0.002);
}

/// The vertices of a jittered grid of the unit square, as a cloud.
fn flat_cloud(n: usize) -> Vec<Point3<f64>> {
    jittered_grid(n, 0.2, 3).vertices().to_vec()
}

/// Heat distances on a flat jittered cloud against straight lines, from the centre and from
/// a corner.
#[test]
fn heat_on_flat_cloud_matches_euclidean() {
    let n = 50;
    let points = flat_cloud(n);
    let heat =
        HeatMethod::from_point_cloud(&points, DEFAULT_NEIGHBORS, HeatOptions::default()).unwrap();
    let h = 1.0 / n as f64;
    for (name, s) in [("centre", n / 2 * (n + 2)), ("corner", 0)] {
        let d = heat.distances(&[Source::vertex(s)]).unwrap();
        let exact: Vec<f64> = points.iter().map(|p| (p - points[s]).norm()).collect();
        let (mean, max) = relative_errors(&d, &exact, 2.0 * h);
        println!(
            "heat, flat jittered {0}×{0} grid cloud ({1} points), source at the {name}: mean \
             relative error {2:.2} %, max {3:.1} % (points > 2h from the source)",
            n + 1,
            points.len(),
            100.0 * mean,
            100.0 * max
        );
        assert!(mean < 0.03, "{name}: mean relative error {mean}");
    }
}

/// The length of the shortest path in the 8-neighbour graph of a unit grid between points
/// `(dx, dy)` apart: diagonal steps, then axis steps.
fn octile(dx: f64, dy: f64) -> f64 {
    let (a, b) = (dx.abs().max(dy.abs()), dx.abs().min(dy.abs()));
    a - b + b * 2f64.sqrt()
}

/// Dijkstra on a cloud's neighbour graph: on a regular grid with 8 neighbours, between the
/// straight line and the 8-direction path (whose ratio to the line is at most
/// `√(4 − 2√2) ≈ 1.082`); on a jittered grid never below the line; on the sphere never
/// below the great circle by more than the chords' shortfall `θ²/24`, `θ` the longest edge's
/// angle.
#[test]
fn dijkstra_on_clouds_stays_within_its_bounds() {
    let n = 30;
    let grid: Vec<Point3<f64>> = jittered_grid(n, 0.0, 0).vertices().to_vec();
    let graph = Dijkstra::from_point_cloud(&grid, 8).unwrap();
    let h = 1.0 / n as f64;
    let s = n / 3 * (n + 2);
    let d = graph.distances(&[Source::vertex(s)]).unwrap();
    let mut worst_ratio = 1.0f64;
    for (p, &x) in grid.iter().zip(&d) {
        let e = (p - grid[s]).norm();
        let bound = h * octile((p.x - grid[s].x) / h, (p.y - grid[s].y) / h);
        assert!(x >= e * (1.0 - 1e-12) && x <= bound * (1.0 + 1e-12));
        if e > 0.0 {
            worst_ratio = worst_ratio.max(x / e);
        }
    }
    assert!(worst_ratio <= (4.0 - 2.0 * 2f64.sqrt()).sqrt() + 1e-12);

    let jittered = flat_cloud(n);
    for k in [8, DEFAULT_NEIGHBORS] {
        let graph = Dijkstra::from_point_cloud(&jittered, k).unwrap();
        let d = graph.distances(&[Source::vertex(s)]).unwrap();
        let exact: Vec<f64> = jittered.iter().map(|p| (p - jittered[s]).norm()).collect();
        assert!(d.iter().zip(&exact).all(|(x, e)| *x >= e * (1.0 - 1e-12)));
        let (mean, max) = relative_errors(&d, &exact, 2.0 * h);
        println!(
            "dijkstra, flat jittered {}×{} grid cloud, {k} neighbours: mean overestimate \
             {:.2} %, max {:.1} % (regular grid, 8 neighbours: max {:.1} %, bound 8.2 %)",
            n + 1,
            n + 1,
            100.0 * mean,
            100.0 * max,
            100.0 * (worst_ratio - 1.0)
        );
        assert!(mean < if k == 8 { 0.05 } else { 0.01 }, "{k}: {mean}");
    }

    let points = fibonacci_sphere(5000);
    let graph = Dijkstra::from_point_cloud(&points, DEFAULT_NEIGHBORS).unwrap();
    let mut longest = 0.0f64;
    let neighbors = bfm_laplace::point_cloud_neighbors(&points, DEFAULT_NEIGHBORS).unwrap();
    for (i, around) in neighbors.iter().enumerate() {
        for &j in around {
            longest = longest.max(great_circle(&points[i], &points[j as usize]));
        }
    }
    let shortfall = 1.0 - longest * longest / 24.0;
    let (mut mean, mut max) = (0.0, 0.0f64);
    let sources = sphere_sources(points.len());
    for s in sources {
        let d = graph.distances(&[Source::vertex(s)]).unwrap();
        let exact: Vec<f64> = points.iter().map(|p| great_circle(&points[s], p)).collect();
        for (x, e) in d.iter().zip(&exact) {
            assert!(*x >= e * shortfall - 1e-12, "{x} below {e} · {shortfall}");
        }
        let (m, x) = relative_errors(&d, &exact, 0.1);
        mean += m / sources.len() as f64;
        max = max.max(x);
    }
    println!(
        "dijkstra, Fibonacci sphere of 5000 points, {DEFAULT_NEIGHBORS} neighbours: mean \
         relative error {:.2} %, max {:.1} %; lower bound factor 1 − θ²/24 = {shortfall:.6}",
        100.0 * mean,
        100.0 * max
    );
    assert!(mean < 0.01, "mean relative error {mean}");
}

/// Largest difference between `a` and `b` relative to the largest entry of `a`.
fn max_relative_difference(a: &[f64], b: &[f64]) -> f64 {
    let scale = a.iter().cloned().fold(0.0, f64::max);
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
        / scale
}

/// Heat distances on a cloud do not change under a rigid motion nor a permutation of the
/// points, and scale by `s` under a scaling by `s`.
#[test]
fn heat_on_clouds_is_invariant() {
    let points = fibonacci_sphere(1500);
    let options = HeatOptions::default();
    let solve = |cloud: &[Point3<f64>], source: usize| {
        HeatMethod::from_point_cloud(cloud, DEFAULT_NEIGHBORS, options)
            .unwrap()
            .distances(&[Source::vertex(source)])
            .unwrap()
    };
    let source = 321;
    let reference = solve(&points, source);

    let motion = Translation3::new(0.3, -2.0, 5.0)
        * Rotation3::from_axis_angle(&Unit::new_normalize(Vector3::new(1.0, 2.0, -0.5)), 0.7);
    let moved: Vec<_> = points.iter().map(|p| motion * p).collect();
    let rigid = max_relative_difference(&reference, &solve(&moved, source));

    // i ↦ 7919·i mod n is a permutation (7919 is a prime not dividing 1500)
    let n = points.len();
    let position: Vec<usize> = (0..n).map(|i| 7919 * i % n).collect();
    let mut permuted = vec![Point3::origin(); n];
    for (i, &p) in position.iter().enumerate() {
        permuted[p] = points[i];
    }
    let d = solve(&permuted, position[source]);
    let back: Vec<f64> = position.iter().map(|&p| d[p]).collect();
    let permutation = max_relative_difference(&reference, &back);

    let s = 3.7;
    let scaled: Vec<_> = points.iter().map(|p| p * s).collect();
    let unscaled: Vec<f64> = solve(&scaled, source).iter().map(|x| x / s).collect();
    let scaling = max_relative_difference(&reference, &unscaled);
    println!(
        "heat, Fibonacci sphere of {n} points: largest change relative to the largest distance \
         under a rigid motion {rigid:.1e}, a permutation {permutation:.1e}, a scaling by {s} \
         (divided out) {scaling:.1e}"
    );
    for change in [rigid, permutation, scaling] {
        assert!(change < 1e-12, "{change}");
    }
}

/// Clouds the solvers cannot use give the crate's errors, with the Laplacian's reason.
#[test]
fn bad_clouds_give_clear_errors() {
    let options = HeatOptions::default();
    let heat = |cloud: &[Point3<f64>], k| HeatMethod::from_point_cloud(cloud, k, options).err();
    let dijkstra = |cloud: &[Point3<f64>], k| Dijkstra::from_point_cloud(cloud, k).err();
    let mut cloud = fibonacci_sphere(50);
    let too_few = Some(GeodesicError::PointCloud(LaplaceError::TooFewPoints {
        count: 2,
    }));
    assert_eq!(heat(&cloud[..2], 1), too_few);
    assert_eq!(dijkstra(&cloud[..2], 1), too_few);
    for k in [1, 50] {
        let expected = Some(GeodesicError::PointCloud(
            LaplaceError::InvalidNeighborCount {
                n_neighbors: k,
                n_points: 50,
            },
        ));
        assert_eq!(heat(&cloud, k), expected);
        assert_eq!(dijkstra(&cloud, k), expected);
    }
    let mut twice = cloud.clone();
    twice.push(cloud[7]);
    let duplicate = Some(GeodesicError::PointCloud(LaplaceError::DuplicatePoints {
        first: 7,
        second: 50,
    }));
    assert_eq!(heat(&twice, 10), duplicate);
    assert_eq!(dijkstra(&twice, 10), duplicate);
    cloud[3].z = f64::NAN;
    for error in [heat(&cloud, 10), dijkstra(&cloud, 10)] {
        assert!(matches!(
            error,
            Some(GeodesicError::PointCloud(LaplaceError::NonFinitePoint {
                index: 3,
                ..
            }))
        ));
    }
    let message = heat(&cloud, 10).unwrap().to_string();
    assert!(
        message.starts_with("invalid point cloud: point 3"),
        "{message}"
    );
    // A line has no surface for the heat method; its graph is fine for Dijkstra.
    let line: Vec<_> = (0..10).map(|i| Point3::new(i as f64, 0.0, 0.0)).collect();
    assert!(matches!(
        heat(&line, 3),
        Some(GeodesicError::PointCloud(
            LaplaceError::CollinearPoints { .. }
        ))
    ));
    let d = Dijkstra::from_point_cloud(&line, 3)
        .unwrap()
        .distances(&[Source::vertex(0)])
        .unwrap();
    assert_eq!(d[9], 9.0);
    // The graph has no faces to put a source in.
    let sphere = fibonacci_sphere(50);
    let graph = Dijkstra::from_point_cloud(&sphere, 10).unwrap();
    assert_eq!(
        graph.distances(&[Source::in_face(0, [1.0, 0.0, 0.0])]),
        Err(GeodesicError::FaceOutOfRange {
            face: 0,
            n_faces: 0
        })
    );
    assert!(matches!(
        Dijkstra::from_graph(3, &[([0, 3], 1.0)]),
        Err(GeodesicError::InvalidMesh { .. })
    ));
    assert!(matches!(
        Dijkstra::from_graph(3, &[([0, 1], -1.0)]),
        Err(GeodesicError::InvalidMesh { .. })
    ));
    let time = HeatOptions {
        time_factor: 0.0,
        ..options
    };
    assert!(matches!(
        HeatMethod::from_point_cloud(&sphere, 10, time),
        Err(GeodesicError::InvalidMesh { .. })
    ));
}
