//! The point-cloud Laplacian: input errors, flat clouds, invariances.

use bfm_mesh::{MeshError, Point3, Vector3};

use super::{apply, assert_laplacian, dense, Rng};
use crate::{point_cloud_laplacian, LaplaceError, LaplaceOperator, Mass, DEFAULT_NEIGHBORS};

fn lumped(op: &LaplaceOperator) -> &[f64] {
    match &op.mass {
        Mass::Diagonal(d) => d,
        Mass::Sparse(_) => panic!("lumped mass expected"),
    }
}

/// `n` points of a bumpy closed surface: a Fibonacci sphere with a wavy radius, jittered.
fn bumpy_cloud(n: usize) -> Vec<Point3<f64>> {
    let mut rng = Rng::new(11);
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    (0..n)
        .map(|i| {
            let z = 1.0 - (2.0 * i as f64 + 1.0) / n as f64;
            let r = (1.0 - z * z).sqrt();
            let t = golden * i as f64 + 0.3 * rng.uniform();
            let d = Vector3::new(r * t.cos(), r * t.sin(), z);
            let radius = 1.0 + 0.2 * (3.0 * d.x).sin() * (2.0 * d.y).cos();
            Point3::from(d * radius)
        })
        .collect()
}

/// The unit square sampled by an `(n + 1)²` grid jittered by up to `0.3 / n` per axis
/// (inside only, so the hull is the square), in the plane `z = 0`.
fn flat_cloud(n: usize) -> Vec<Point3<f64>> {
    let mut rng = Rng::new(5);
    let h = 1.0 / n as f64;
    let mut points = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            let inside = i > 0 && j > 0 && i < n && j < n;
            let jitter = if inside { 0.3 * h } else { 0.0 };
            let (x, y) = (
                i as f64 * h + jitter * rng.uniform(),
                j as f64 * h + jitter * rng.uniform(),
            );
            points.push(Point3::new(x, y, 0.0));
        }
    }
    points
}

fn max_abs(values: &[f64]) -> f64 {
    values.iter().fold(0.0, |m, v| m.max(v.abs()))
}

/// Asserts `W_b = W_a` (up to `P`: `W_b[p(i), p(j)] = W_a[i, j]`) and `M_b = s² M_a`,
/// relative to the largest entry.
fn assert_same(a: &LaplaceOperator, b: &LaplaceOperator, p: &[usize], mass_factor: f64) {
    let n = a.n();
    let (wa, wb) = (dense(&a.stiffness), dense(&b.stiffness));
    let scale = max_abs(&wa);
    for i in 0..n {
        for j in 0..n {
            let (x, y) = (wa[i * n + j], wb[p[i] * n + p[j]]);
            assert!((x - y).abs() <= 1e-9 * scale, "W[{i},{j}]: {x} vs {y}");
        }
    }
    let (ma, mb) = (lumped(a), lumped(b));
    let scale = max_abs(ma) * mass_factor;
    for i in 0..n {
        let (x, y) = (ma[i] * mass_factor, mb[p[i]]);
        assert!((x - y).abs() <= 1e-9 * scale, "M[{i}]: {x} vs {y}");
    }
}

#[test]
fn bad_input_gives_clear_errors() {
    let p = |x: f64, y: f64, z: f64| Point3::new(x, y, z);
    let square = [
        p(0.0, 0.0, 0.0),
        p(1.0, 0.0, 0.0),
        p(0.0, 1.0, 0.0),
        p(1.0, 1.0, 0.0),
    ];
    assert_eq!(
        point_cloud_laplacian(&square[..2], 1),
        Err(LaplaceError::TooFewPoints { count: 2 })
    );
    let mut bad = square.to_vec();
    bad[2].y = f64::NAN;
    assert!(matches!(
        point_cloud_laplacian(&bad, 2),
        Err(LaplaceError::NonFinitePoint { index: 2, .. })
    ));
    bad[2].y = f64::NEG_INFINITY;
    assert!(matches!(
        point_cloud_laplacian(&bad, 2),
        Err(LaplaceError::NonFinitePoint { index: 2, .. })
    ));
    for k in [0, 1, 4, 9] {
        assert_eq!(
            point_cloud_laplacian(&square, k),
            Err(LaplaceError::InvalidNeighborCount {
                n_neighbors: k,
                n_points: 4
            })
        );
    }
    let mut twice = square.to_vec();
    twice.push(square[1]);
    assert_eq!(
        point_cloud_laplacian(&twice, 3),
        Err(LaplaceError::DuplicatePoints {
            first: 1,
            second: 4
        })
    );
    let line: Vec<_> = (0..10).map(|i| p(i as f64, 2.0 * i as f64, 1.0)).collect();
    assert!(matches!(
        point_cloud_laplacian(&line, 3),
        Err(LaplaceError::CollinearPoints { count: 10, .. })
    ));
    let huge: Vec<_> = square.iter().map(|q| q * 1e200).collect();
    assert!(matches!(
        point_cloud_laplacian(&huge, 2),
        Err(LaplaceError::Mesh(MeshError::Scale { .. }))
    ));
    let message = point_cloud_laplacian(&twice, 3).unwrap_err().to_string();
    assert!(message.contains("points 1 and 4 coincide"), "{message}");
}

#[test]
fn smallest_clouds_work() {
    let triangle = [
        Point3::new(0.0, 0.0, 0.0),
        Point3::new(1.0, 0.0, 0.0),
        Point3::new(0.0, 1.0, 0.0),
    ];
    let op = point_cloud_laplacian(&triangle, 2).unwrap();
    assert_laplacian(&op.stiffness);
    // The triangle is found from each of its corners: once, after dividing by 3.
    assert!((lumped(&op).iter().sum::<f64>() - 0.5).abs() < 1e-4);
}

/// On a closed curved cloud: a proper Laplacian with non-negative weights.
#[test]
fn curved_cloud_gives_a_proper_laplacian() {
    let points = bumpy_cloud(600);
    let op = point_cloud_laplacian(&points, DEFAULT_NEIGHBORS).unwrap();
    assert_eq!(op.n(), points.len());
    assert_laplacian(&op.stiffness);
    let scale = max_abs(op.stiffness.values());
    for (i, j, v) in op.stiffness.triplet_iter() {
        assert!(i == j || *v <= 1e-10 * scale, "W[{i},{j}] = {v}");
    }
    assert!(lumped(&op).iter().all(|&m| m > 0.0));
}

/// The points of a regular `(n + 1)²` grid of the unit square (exact right isosceles
/// triangles: no flip anywhere), in the plane `z = 0`.
fn regular_grid_cloud(n: usize) -> Vec<Point3<f64>> {
    (0..(n + 1) * (n + 1))
        .map(|k| {
            Point3::new(
                (k % (n + 1)) as f64 / n as f64,
                (k / (n + 1)) as f64 / n as f64,
                0.0,
            )
        })
        .collect()
}

/// `(f, W f)` for the linear function `f = 2x − 3y + ½`.
fn linear(points: &[Point3<f64>], op: &LaplaceOperator) -> (Vec<f64>, Vec<f64>) {
    let f: Vec<f64> = points.iter().map(|p| 2.0 * p.x - 3.0 * p.y + 0.5).collect();
    let wf = apply(&op.stiffness, &f);
    (f, wf)
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// On a regular grid nothing flips (right isosceles triangles): linear functions are
/// harmonic away from the boundary, exactly. But the four corners of every grid square are
/// cocircular, so the local triangulations of different points cut a square along
/// different diagonals and a triangle is found from fewer than three of its corners: the
/// mass, divided by 3, is short of the hull's area (by a third on this grid).
#[test]
fn regular_grid_cloud_has_linear_precision() {
    let points = regular_grid_cloud(20);
    let op = point_cloud_laplacian(&points, DEFAULT_NEIGHBORS).unwrap();
    let (_, wf) = linear(&points, &op);
    let scale = max_abs(op.stiffness.values());
    for (i, p) in points.iter().enumerate() {
        // Three rings in: the neighbourhood of a point nearer the boundary is one-sided.
        if p.x > 0.14 && p.x < 0.86 && p.y > 0.14 && p.y < 0.86 {
            assert!(wf[i].abs() < 1e-10 * scale, "(W f)[{i}] = {}", wf[i]);
        }
    }
    let area: f64 = lumped(&op).iter().sum();
    assert!((area - 2.0 / 3.0).abs() < 1e-9, "area {area}");
}

/// On a jittered flat cloud every point still finds the Delaunay triangles of the plane
/// (three times each), but the three copies of a triangle are glued to each other across
/// zero-angle wedges in the cover, and such a fold flips where the triangle is obtuse: the
/// weights stay non-negative at the price of exact linear precision. The Dirichlet energy
/// of linear functions stays within 2 % and the mass is the hull's area.
#[test]
fn jittered_flat_cloud_is_close_to_linear_precision() {
    let points = flat_cloud(20);
    let op = point_cloud_laplacian(&points, DEFAULT_NEIGHBORS).unwrap();
    let (f, wf) = linear(&points, &op);
    // ∫ |∇f|² = 13 over the unit square; 1 for f = x.
    let energy = dot(&f, &wf);
    assert!((energy - 13.0).abs() < 0.02 * 13.0, "energy {energy}");
    let x: Vec<f64> = points.iter().map(|p| p.x).collect();
    let energy_x = dot(&x, &apply(&op.stiffness, &x));
    assert!((energy_x - 1.0).abs() < 0.02, "energy {energy_x}");
    // Pointwise, W f is small against the terms it sums, away from the boundary.
    let (mut residual, mut terms) = (0.0, 0.0);
    for (i, row) in op.stiffness.row_iter().enumerate() {
        let p = points[i];
        if p.x > 0.2 && p.x < 0.8 && p.y > 0.2 && p.y < 0.8 {
            residual += wf[i] * wf[i];
            terms += row
                .col_indices()
                .iter()
                .zip(row.values())
                .map(|(&j, w)| (w * (f[j] - f[i])).powi(2))
                .sum::<f64>();
        }
    }
    let relative = (residual / terms).sqrt();
    assert!(relative < 0.1, "relative residual {relative}");
    let area: f64 = lumped(&op).iter().sum();
    println!(
        "energies {energy_x:.4} (x, exact 1) and {energy:.4} (2x − 3y, exact 13); \
         relative residual {relative:.4}; mass {area}"
    );
    assert!((area - 1.0).abs() < 1e-9, "area {area}");
}

#[test]
fn invariant_under_rigid_motion_and_scaling() {
    let points = bumpy_cloud(400);
    let k = 12;
    let op = point_cloud_laplacian(&points, k).unwrap();
    let identity: Vec<usize> = (0..points.len()).collect();
    let rotation = nalgebra::Rotation3::from_euler_angles(0.3, -1.1, 2.0);
    let shift = Vector3::new(5.0, -2.0, 0.5);
    let moved: Vec<_> = points.iter().map(|p| rotation * p + shift).collect();
    assert_same(
        &op,
        &point_cloud_laplacian(&moved, k).unwrap(),
        &identity,
        1.0,
    );
    let s = 3.7;
    let scaled: Vec<_> = points.iter().map(|p| p * s).collect();
    assert_same(
        &op,
        &point_cloud_laplacian(&scaled, k).unwrap(),
        &identity,
        s * s,
    );
}

#[test]
fn permuting_the_points_permutes_the_operator() {
    let points = bumpy_cloud(400);
    let k = 12;
    let n = points.len();
    // p: old index → new index.
    let p: Vec<usize> = (0..n).map(|i| (i * 157 + 31) % n).collect();
    let mut permuted = vec![Point3::origin(); n];
    for (i, &q) in p.iter().enumerate() {
        permuted[q] = points[i];
    }
    let a = point_cloud_laplacian(&points, k).unwrap();
    let b = point_cloud_laplacian(&permuted, k).unwrap();
    assert_same(&a, &b, &p, 1.0);
}

/// `nu × nv` points of the torus with radii 1 and `r` (jittered in both angles), with the
/// outward unit normal at each.
fn torus_cloud(nu: usize, nv: usize, r: f64) -> (Vec<Point3<f64>>, Vec<Vector3<f64>>) {
    let mut rng = Rng::new(3);
    let tau = std::f64::consts::TAU;
    let (mut points, mut normals) = (Vec::new(), Vec::new());
    for i in 0..nu {
        for j in 0..nv {
            let u = tau * (i as f64 + 0.3 * rng.uniform()) / nu as f64;
            let v = tau * (j as f64 + 0.3 * rng.uniform()) / nv as f64;
            let normal = Vector3::new(v.cos() * u.cos(), v.cos() * u.sin(), v.sin());
            let ring = Vector3::new(u.cos(), u.sin(), 0.0);
            points.push(Point3::from(ring + r * normal));
            normals.push(normal);
        }
    }
    (points, normals)
}

/// The share of the area of `mesh`'s faces whose normal points the way of the sum of the
/// `normals` at their corners.
fn outward_share(mesh: &bfm_mesh::TriMesh, normals: &[Vector3<f64>]) -> f64 {
    let (mut outward, mut total) = (0.0, 0.0);
    for (f, face) in mesh.faces().iter().enumerate() {
        let [p, q, r] = mesh.face_points(f);
        let n = (q - p).cross(&(r - p));
        let expected: Vector3<f64> = face.iter().map(|&v| normals[v as usize]).sum();
        total += n.norm();
        if n.dot(&expected) > 0.0 {
            outward += n.norm();
        }
    }
    outward / total
}

/// The faces of `mesh` as sorted vertex triples, renamed by `p` (vertex `v` → `p[v]`).
fn face_set(mesh: &bfm_mesh::TriMesh, p: &[usize]) -> std::collections::BTreeSet<[usize; 3]> {
    mesh.faces()
        .iter()
        .map(|f| {
            let mut t = f.map(|v| p[v as usize]);
            t.sort_unstable();
            t
        })
        .collect()
}

#[test]
fn the_cloud_mesh_of_a_torus_faces_outwards_and_moves_with_the_cloud() {
    let (points, normals) = torus_cloud(60, 24, 0.35);
    let mesh = crate::point_cloud_mesh(&points, crate::CloudNeighbors::DEFAULT_ADAPTIVE).unwrap();
    let share = outward_share(&mesh, &normals);
    let area = mesh.total_area() / (4.0 * std::f64::consts::PI.powi(2) * 0.35);
    println!("torus cloud (1440 points, adaptive neighbourhoods): {:.2}% of the area faces outwards, area {area:.3} of the torus's", 100.0 * share);
    assert!(share > 0.97, "outward share {share}");
    assert!((1.0..1.15).contains(&area), "area ratio {area}");

    // A rigid motion, a scaling by 8 and a reversal of the point order give the same faces.
    let rotation = nalgebra::Rotation3::from_euler_angles(0.3, -1.1, 2.0);
    let n = points.len();
    let moved: Vec<Point3<f64>> = (0..n)
        .rev()
        .map(|i| rotation * points[i] * 8.0 + Vector3::new(5.0, -2.0, 1.0))
        .collect();
    let again = crate::point_cloud_mesh(&moved, crate::CloudNeighbors::DEFAULT_ADAPTIVE).unwrap();
    let reversed: Vec<usize> = (0..n).map(|i| n - 1 - i).collect();
    let identity: Vec<usize> = (0..n).collect();
    assert_eq!(face_set(&again, &identity), face_set(&mesh, &reversed));
    let moved_normals: Vec<Vector3<f64>> = (0..n).rev().map(|i| rotation * normals[i]).collect();
    assert!(outward_share(&again, &moved_normals) > 0.97);
}

#[test]
fn every_component_of_a_cloud_is_oriented_outwards() {
    // Two spheres apart, one inside out in point order: both come out facing outwards.
    let sphere = |centre: Vector3<f64>, n: usize| -> Vec<Point3<f64>> {
        let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
        (0..n)
            .map(|i| {
                let z = 1.0 - (2 * i + 1) as f64 / n as f64;
                let t = golden * i as f64;
                let r = (1.0 - z * z).sqrt();
                Point3::from(centre + Vector3::new(r * t.cos(), r * t.sin(), z))
            })
            .collect()
    };
    let (a, b) = (Vector3::new(0.0, 0.0, 0.0), Vector3::new(5.0, 0.0, 0.0));
    let mut points = sphere(a, 300);
    points.extend(sphere(b, 200).into_iter().rev());
    let normals: Vec<Vector3<f64>> = points
        .iter()
        .enumerate()
        .map(|(i, p)| (p.coords - if i < 300 { a } else { b }).normalize())
        .collect();
    let mesh = crate::point_cloud_mesh(&points, crate::CloudNeighbors::DEFAULT_ADAPTIVE).unwrap();
    assert_eq!(mesh.report().n_components, 2);
    assert!(outward_share(&mesh, &normals) > 0.999);
}
