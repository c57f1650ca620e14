//! Loop subdivision: counts, topology, analytic stencils, limit positions, boundaries.

mod common;

use bfm_mesh::{Point3, TriMesh, Vector3};
use common::*;
use nalgebra::{Isometry3, Translation3, UnitQuaternion};

fn dist(a: &Point3<f64>, b: &Point3<f64>) -> f64 {
    (a - b).norm()
}

/// Loop's limit position of every vertex (Loop 1987; Hoppe et al. 1994): for an interior
/// vertex of valence n, `(1 − n χ) v + χ Σ neighbours` with `χ = 1 / (3 / (8 β) + n)`.
fn limit_positions(m: &TriMesh) -> Vec<Point3<f64>> {
    let mut ring = vec![(Vector3::zeros(), 0usize); m.n_vertices()];
    let v = m.vertices();
    for &[a, b] in m.edges().endpoints() {
        ring[a as usize].0 += v[b as usize].coords;
        ring[a as usize].1 += 1;
        ring[b as usize].0 += v[a as usize].coords;
        ring[b as usize].1 += 1;
    }
    ring.iter()
        .zip(v)
        .map(|(&(sum, n), p)| {
            let nf = n as f64;
            let c = 3.0 / 8.0 + (std::f64::consts::TAU / nf).cos() / 4.0;
            let beta = (5.0 / 8.0 - c * c) / nf;
            let chi = 1.0 / (3.0 / (8.0 * beta) + nf);
            Point3::from(p.coords * (1.0 - nf * chi) + sum * chi)
        })
        .collect()
}

#[test]
fn counts_and_topology_are_kept() {
    for m in [
        tetrahedron(),
        icosahedron(),
        torus(5, 4),
        strip(3),
        cylinder(5),
    ] {
        let r = m.report();
        let s = m.subdivide_loop();
        assert_eq!(s.n_vertices(), m.n_vertices() + r.n_edges);
        assert_eq!(s.n_faces(), 4 * m.n_faces());
        let rs = s.report();
        assert_eq!(rs.n_edges, 2 * r.n_edges + 3 * r.n_faces);
        assert_eq!(rs.is_closed_manifold(), r.is_closed_manifold());
        assert_eq!(rs.euler_characteristic, r.euler_characteristic);
        assert_eq!(rs.genus, r.genus);
        assert_eq!(rs.boundary_loops.len(), r.boundary_loops.len());
        assert!(rs.problems().is_empty(), "{:?}", rs.problems());
    }
}

#[test]
fn tetrahedron_stencils_are_exact() {
    // Centred regular tetrahedron: valence 3, β = 3/16, so an old vertex moves to
    // 7/16 v + 3/16 (−v) = v / 4, and the point of edge a–b is 3/8 (a+b) + 1/8 (c+d) = (a+b)/4.
    let m = tetrahedron();
    let s = m.subdivide_loop();
    let (v, w) = (m.vertices(), s.vertices());
    for i in 0..4 {
        assert!(dist(&w[i], &Point3::from(v[i].coords / 4.0)) < 1e-15);
    }
    for (e, &[a, b]) in m.edges().endpoints().iter().enumerate() {
        let expected = Point3::from((v[a as usize].coords + v[b as usize].coords) / 4.0);
        assert!(dist(&w[4 + e], &expected) < 1e-15);
    }
}

#[test]
fn tetrahedron_shrinks_toward_its_centroid() {
    let mut m = tetrahedron();
    let mut radius = 3f64.sqrt();
    for _ in 0..4 {
        m = m.subdivide_loop();
        assert!(m.centroid().coords.norm() < 1e-12);
        let r = m
            .vertices()
            .iter()
            .map(|p| p.coords.norm())
            .fold(0.0, f64::max);
        assert!(r < radius);
        radius = r;
    }
    // The first step maps the old vertices to a quarter of their radius.
    assert!(radius < 3f64.sqrt() / 2.0);
}

#[test]
fn limit_positions_are_invariant_and_approached() {
    let m0 = icosahedron();
    let limit = limit_positions(&m0);
    let mut m = m0.clone();
    let mut gap = f64::INFINITY;
    for _ in 0..5 {
        m = m.subdivide_loop();
        // The limit mask is a left eigenvector of the subdivision matrix: every level has
        // the same limit points.
        let level_limit = limit_positions(&m);
        let mut worst = 0.0f64;
        for i in 0..m0.n_vertices() {
            assert!(dist(&level_limit[i], &limit[i]) < 1e-12);
            worst = worst.max(dist(&m.vertices()[i], &limit[i]));
        }
        // ... and the control points converge to them geometrically.
        assert!(worst < 0.5 * gap, "{worst} vs {gap}");
        gap = worst;
    }
    assert!(gap < 1e-3);
    // The limit of the icosahedron is close to a sphere.
    let radii: Vec<f64> = m.vertices().iter().map(|p| p.coords.norm()).collect();
    let (lo, hi) = radii
        .iter()
        .fold((f64::MAX, 0.0f64), |(lo, hi), &r| (lo.min(r), hi.max(r)));
    assert!((hi - lo) / hi < 0.02, "radii in [{lo}, {hi}]");
}

#[test]
fn boundary_rules() {
    let m = strip(4); // 5 × 2 vertices on a line y = 0 and y = 1
    let s = m.subdivide_loop();
    // Planar stays planar.
    assert!(s.vertices().iter().all(|p| p.z == 0.0));
    let (v, w) = (m.vertices(), s.vertices());
    for i in 0..m.n_vertices() {
        let expected = match i % 5 {
            // corners: 3/4 v + 1/8 (neighbour along the rim + neighbour across)
            0 | 4 => {
                let along = if i % 5 == 0 { i + 1 } else { i - 1 };
                let across = if i < 5 { i + 5 } else { i - 5 };
                Point3::from(v[i].coords * 0.75 + (v[along].coords + v[across].coords) * 0.125)
            }
            // on a straight, evenly spaced rim the B-spline rule keeps the vertex in place
            _ => v[i],
        };
        assert!(dist(&w[i], &expected) < 1e-15, "vertex {i}");
    }
    // boundary edge points are midpoints
    let edges = m.edges();
    for (e, &[a, b]) in edges.endpoints().iter().enumerate() {
        if edges.is_boundary(e) {
            let mid = nalgebra::center(&v[a as usize], &v[b as usize]);
            assert!(dist(&w[m.n_vertices() + e], &mid) < 1e-15);
        }
    }
}

#[test]
fn non_manifold_edge_falls_back_to_midpoints() {
    let m = book();
    let s = m.subdivide_loop();
    let (v, w) = (m.vertices(), s.vertices());
    // vertices 0 and 1 (on the non-manifold edge) stay in place
    assert_eq!((w[0], w[1]), (v[0], v[1]));
    let edges = m.edges();
    let e = edges.endpoints().iter().position(|&e| e == [0, 1]).unwrap();
    assert!(dist(&w[5 + e], &nalgebra::center(&v[0], &v[1])) < 1e-15);
    // the bow-tie vertex stays too
    let b = bow_tie();
    assert_eq!(b.subdivide_loop().vertices()[0], b.vertices()[0]);
}

#[test]
fn commutes_with_rigid_motion() {
    let iso = Isometry3::from_parts(
        Translation3::new(1.0, 2.0, -3.0),
        UnitQuaternion::from_euler_angles(-0.5, 0.3, 2.0),
    );
    let m = torus(5, 4);
    let a = m.subdivide_loop().transformed(&iso).unwrap();
    let b = m.transformed(&iso).unwrap().subdivide_loop();
    assert_eq!(a.faces(), b.faces());
    for (p, q) in a.vertices().iter().zip(b.vertices()) {
        assert!(dist(p, q) < 1e-12);
    }
}
