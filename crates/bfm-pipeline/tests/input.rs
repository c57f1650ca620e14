//! The input conditioning: the map does not depend on the units, position, pose or vertex
//! order of the inputs; broken meshes (unreferenced vertices, degenerate faces, detached
//! pieces) are matched as their repaired largest component and the map covers every input
//! vertex; extreme but finite coordinates are matched like any others.

use bfm_mesh::{Point3, PointMap, TriMesh, Vector3};
use bfm_pipeline::{match_shapes, BasisOptions, MatchOptions, MatchResult, Silent};
use nalgebra::{Isometry3, Translation3, UnitQuaternion};

/// Small bases, so that a match of the ~1000-vertex pose pair takes about a second.
fn small() -> MatchOptions {
    MatchOptions {
        basis: BasisOptions::sized(40, 15),
        ..MatchOptions::default()
    }
}

fn matched(a: &TriMesh, b: &TriMesh) -> MatchResult {
    match_shapes(a, b, &small(), &mut Silent).unwrap()
}

/// The fraction of entries on which two maps agree.
fn agreement(x: &PointMap, y: &PointMap) -> f64 {
    assert_eq!(x.len(), y.len());
    x.iter().zip(y.iter()).filter(|(i, j)| i == j).count() as f64 / x.len() as f64
}

/// Maps that differ by rounding only: the conditioned meshes differ in the last bits, so
/// a vertex whose two nearest candidates are nearly tied may flip. Measured: identical.
const SAME: f64 = 0.99;

#[test]
fn maps_do_not_depend_on_scale_position_pose_or_vertex_order() {
    let pair = bfm_shapes::pose_pair(1000, 1).unwrap();
    let (a, b) = (pair.a.mesh(), pair.b.mesh());
    let base = matched(a, b).map;
    assert_eq!(base.len(), a.n_vertices());
    for s in [1e-3, 0.5, 2.0, 1e3] {
        let scaled_a = matched(&a.scaled(s).unwrap(), b).map;
        assert!(agreement(&scaled_a, &base) >= SAME, "A × {s}");
        let scaled_b = matched(a, &b.scaled(s).unwrap()).map;
        assert!(agreement(&scaled_b, &base) >= SAME, "B × {s}");
        if s == 0.5 || s == 2.0 {
            // A power of two scales the conditioned mesh exactly: the very same map.
            assert_eq!(scaled_a, base, "A × {s}");
            assert_eq!(scaled_b, base, "B × {s}");
        }
    }
    let motion = Isometry3::from_parts(
        Translation3::new(40.0, -12.0, 7.5),
        UnitQuaternion::from_euler_angles(0.7, -1.1, 2.3),
    );
    let moved = matched(&a.transformed(&motion).unwrap(), b).map;
    assert!(agreement(&moved, &base) >= SAME, "rigid motion");

    // A' lists the vertices of A in the order `order`: vertex i of A' is order[i] of A.
    let n = a.n_vertices();
    let order: Vec<usize> = (0..n).map(|i| (i * 389 + 17) % n).collect();
    assert_eq!(gcd(389, n), 1, "a permutation");
    let mut position = vec![0; n];
    for (i, &v) in order.iter().enumerate() {
        position[v] = i;
    }
    let position = PointMap::from_indices(position, n).unwrap();
    let permuted = TriMesh::new(
        order.iter().map(|&v| a.vertices()[v]).collect(),
        a.faces()
            .iter()
            .map(|f| f.map(|v| position.as_slice()[v as usize]))
            .collect(),
    )
    .unwrap();
    let map = matched(&permuted, b).map;
    let order = PointMap::from_indices(order, n).unwrap();
    let expected = order.compose(&base).unwrap();
    assert!(agreement(&map, &expected) >= SAME, "vertex permutation");
}

fn gcd(a: usize, b: usize) -> usize {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

/// `mesh` with an unreferenced vertex inserted first, a zero-area face on a new vertex on
/// the edge of face 0 opposite its first corner, a copy of face 1 in reverse and a small
/// detached triangle near vertex 0 of `mesh`; also the input indices of the added
/// vertices. The vertices of `mesh` come after the stray one, in order.
fn broken(mesh: &TriMesh) -> (TriMesh, [usize; 5]) {
    let n = mesh.n_vertices() as u32;
    let p = mesh.vertices();
    let size = mesh.mean_edge_length();
    let [_, j, k] = mesh.faces()[0];
    let mut vertices = vec![p[5] + Vector3::new(0.3, 0.2, 0.1) * size];
    vertices.extend_from_slice(p);
    let on_edge = Point3::from(0.7 * p[j as usize].coords + 0.3 * p[k as usize].coords);
    let chip = p[0] + Vector3::new(0.0, 0.0, 1.5 * size);
    vertices.extend([
        on_edge,
        chip,
        chip + Vector3::new(size, 0.0, 0.0),
        chip + Vector3::new(0.0, size, 0.0),
    ]);
    let mut faces: Vec<[u32; 3]> = mesh.faces().iter().map(|f| f.map(|v| v + 1)).collect();
    faces.push([j + 1, n + 1, k + 1]); // collinear: zero area
    let [x, y, z] = faces[1];
    faces.push([z, y, x]);
    faces.push([n + 2, n + 3, n + 4]);
    let added = [
        0,
        1 + n as usize,
        2 + n as usize,
        3 + n as usize,
        4 + n as usize,
    ];
    (TriMesh::new(vertices, faces).unwrap(), added)
}

/// The vertex of `mesh` nearest to `p`.
fn nearest(mesh: &TriMesh, p: Point3<f64>) -> usize {
    let d = |v: &usize| (mesh.vertices()[*v] - p).norm();
    (0..mesh.n_vertices())
        .min_by(|x, y| d(x).total_cmp(&d(y)))
        .unwrap()
}

#[test]
fn broken_meshes_are_matched_on_their_largest_clean_piece() {
    // An icosphere with the defects of a scan, matched to the clean icosphere.
    let sphere = bfm_shapes::icosphere(3);
    let (a, added) = broken(&sphere);
    let result = matched(&a, &sphere);
    assert_eq!(result.map.len(), a.n_vertices());
    assert_eq!(result.map.n_target(), sphere.n_vertices());
    let repair = result.repairs.a;
    assert_eq!(repair.unreferenced_vertices, 1, "{repair:?}");
    assert_eq!(
        (repair.degenerate_faces, repair.degenerate_vertices),
        (1, 1)
    );
    assert_eq!(repair.duplicate_faces, 1);
    assert_eq!(
        (repair.dropped_components, repair.component_vertices),
        (1, 3)
    );
    assert!(result.repairs.b.is_empty());
    // Every added vertex takes the image of the nearest vertex of the sphere.
    for v in added {
        let kept = 1 + nearest(&sphere, a.vertices()[v]);
        assert_eq!(result.map.target(v), result.map.target(kept), "vertex {v}");
    }

    // On the pose pair, the kept vertices are matched exactly as without the defects
    // (the repaired mesh is the clean one), and a broken B is matched too.
    let pair = bfm_shapes::pose_pair(1000, 1).unwrap();
    let (clean_a, clean_b) = (pair.a.mesh(), pair.b.mesh());
    let base = matched(clean_a, clean_b).map;
    let (a, _) = broken(clean_a);
    let map = matched(&a, clean_b).map;
    assert_eq!(
        map.as_slice()[1..=clean_a.n_vertices()],
        base.as_slice()[..]
    );
    let (b, _) = broken(clean_b);
    let result = matched(clean_a, &b);
    assert!(result
        .map
        .iter()
        .all(|v| (1..=clean_b.n_vertices()).contains(&v)));
    let shifted = result.map.iter().map(|v| v - 1);
    assert_eq!(
        PointMap::from_indices(shifted, clean_b.n_vertices()).unwrap(),
        base
    );
    assert_eq!(result.repairs.b.dropped_vertices(), 5);
    assert!(
        !result.collapsed && result.coverage > 0.3,
        "{}",
        result.coverage
    );
}

#[test]
fn extreme_coordinates_are_matched_like_unit_ones() {
    let pair = bfm_shapes::pose_pair(1000, 1).unwrap();
    let (a, b) = (pair.a.mesh(), pair.b.mesh());
    let base = matched(a, b).map;
    for s in [1e160, 1e200, 1e-22, 1e-20] {
        let (sa, sb) = (a.scaled(s).unwrap(), b.scaled(s).unwrap());
        assert!(agreement(&matched(&sa, b).map, &base) >= SAME, "A × {s}");
        assert!(
            agreement(&matched(&sa, &sb).map, &base) >= SAME,
            "both × {s}"
        );
    }
}
