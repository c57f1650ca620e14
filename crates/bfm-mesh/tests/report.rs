//! `TriMesh::report` on hand-built meshes of known topology.

mod common;

use bfm_mesh::{MeshReport, Point3, Problem, TriMesh};
use common::*;
use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use proptest::prelude::*;

/// Asserts the invariants every report satisfies.
fn check_consistency(mesh: &TriMesh, r: &MeshReport) {
    assert_eq!(r.n_vertices, mesh.n_vertices());
    assert_eq!(r.n_faces, mesh.n_faces());
    assert_eq!(
        r.n_referenced_vertices + r.unreferenced_vertices.len(),
        r.n_vertices
    );
    assert_eq!(
        r.euler_characteristic,
        r.n_referenced_vertices as i64 - r.n_edges as i64 + r.n_faces as i64
    );
    // every boundary edge lies on exactly one loop or chain
    let edges = mesh.edges();
    let boundary: std::collections::HashSet<[u32; 2]> = (0..edges.len())
        .filter(|&e| edges.is_boundary(e))
        .map(|e| edges.endpoints()[e])
        .collect();
    assert_eq!(boundary.len(), r.n_boundary_edges);
    let mut seen = std::collections::HashSet::new();
    let closed = r
        .boundary_loops
        .iter()
        .flat_map(|l| (0..l.len()).map(move |k| sorted([l[k], l[(k + 1) % l.len()]])));
    let open = r
        .boundary_chains
        .iter()
        .flat_map(|c| c.windows(2).map(|w| sorted([w[0], w[1]])));
    for e in closed.chain(open) {
        assert!(boundary.contains(&e), "{e:?} is not a boundary edge");
        assert!(seen.insert(e), "{e:?} traced twice");
    }
    assert_eq!(seen.len(), r.n_boundary_edges);
    if r.non_manifold_edges.is_empty() {
        assert!(r.boundary_chains.is_empty());
    }
    if r.genus.is_some() {
        assert!(r.is_manifold() && r.orientable);
    }
    if !r.orientable {
        assert!(!r.inconsistent_edges.is_empty());
    }
    assert!(r.n_components >= 1);
    for p in r.problems() {
        assert!(p.count() > 0);
        assert!(p.to_string().len() < 120, "{p}");
    }
}

fn sorted([a, b]: [u32; 2]) -> [u32; 2] {
    [a.min(b), a.max(b)]
}

fn checked(mesh: &TriMesh) -> MeshReport {
    let r = mesh.report();
    check_consistency(mesh, &r);
    r
}

/// Asserts a clean closed orientable surface of the given counts and genus.
fn assert_closed(r: &MeshReport, (v, e, f): (usize, usize, usize), genus: usize) {
    assert_eq!((r.n_vertices, r.n_edges, r.n_faces), (v, e, f));
    assert!(r.is_closed_manifold() && r.orientable && r.is_consistently_oriented());
    assert_eq!(r.euler_characteristic, 2 - 2 * genus as i64);
    assert_eq!(r.genus, Some(genus));
    assert!(r.boundary_loops.is_empty());
    assert!(r.problems().is_empty(), "{:?}", r.problems());
}

#[test]
fn closed_surfaces() {
    assert_closed(&checked(&tetrahedron()), (4, 6, 4), 0);
    assert_closed(&checked(&cube()), (8, 18, 12), 0);
    assert_closed(&checked(&icosahedron()), (12, 30, 20), 0);
    assert_closed(&checked(&torus(5, 4)), (20, 60, 40), 1);
    assert_closed(&checked(&torus(3, 3)), (9, 27, 18), 1);
}

#[test]
fn punctured_torus_keeps_its_genus() {
    let (v, f) = torus(5, 4).into_parts();
    // Drop quad (0, 0).
    let r = checked(&TriMesh::new(v, f[2..].to_vec()).unwrap());
    // The hole runs opposite to the removed quad 0-1-6-5 (surface on the left).
    assert_eq!(r.boundary_loops, vec![vec![1, 0, 5, 6]]);
    assert_eq!((r.euler_characteristic, r.genus), (-1, Some(1)));
    assert!(r.is_manifold() && !r.is_closed() && r.problems().is_empty());
}

#[test]
fn genus_is_summed_over_components() {
    let r = checked(&union(&union(&torus(5, 4), &cube()), &torus(4, 3)));
    assert_eq!(r.n_components, 3);
    assert_eq!(r.euler_characteristic, 2); // torus 0 + cube 2 + torus 0
    assert_eq!(r.genus, Some(2));
    assert_eq!(r.problems(), vec![Problem::Disconnected(3)]);
}

#[test]
fn open_strip_is_a_disk() {
    let m = strip(3);
    let r = checked(&m);
    assert_eq!((r.n_vertices, r.n_edges, r.n_faces), (8, 13, 6));
    assert_eq!((r.euler_characteristic, r.genus), (1, Some(0)));
    assert_eq!(r.n_boundary_edges, 8);
    assert!(r.is_manifold() && !r.is_closed() && r.is_connected());
    assert_eq!(r.boundary_loops.len(), 1);
    let lp = &r.boundary_loops[0];
    assert_eq!(lp.len(), 8);
    // The faces face +z, so the loop runs counter-clockwise: positive signed area.
    let v = m.vertices();
    let twice_area: f64 = (0..lp.len())
        .map(|k| {
            let (p, q) = (v[lp[k] as usize], v[lp[(k + 1) % lp.len()] as usize]);
            p.x * q.y - q.x * p.y
        })
        .sum();
    assert!((twice_area - 2.0 * 3.0).abs() < 1e-12);
    assert!(r.problems().is_empty());
}

#[test]
fn cylinder_has_two_loops() {
    let r = checked(&cylinder(6));
    assert_eq!((r.euler_characteristic, r.genus), (0, Some(0)));
    let mut lengths: Vec<usize> = r.boundary_loops.iter().map(Vec::len).collect();
    lengths.sort();
    assert_eq!(lengths, vec![6, 6]);
}

#[test]
fn disjoint_triangles() {
    let m = mesh(
        vec![
            [0.0; 3],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [5.0, 0.0, 0.0],
            [6.0, 0.0, 0.0],
            [5.0, 1.0, 0.0],
        ],
        vec![[0, 1, 2], [3, 4, 5]],
    );
    let r = checked(&m);
    assert_eq!(r.n_components, 2);
    assert_eq!(r.boundary_loops, vec![vec![0, 1, 2], vec![3, 4, 5]]);
    assert_eq!((r.euler_characteristic, r.genus), (2, Some(0)));
    assert_eq!(r.problems(), vec![Problem::Disconnected(2)]);
}

#[test]
fn moebius_strip_is_not_orientable() {
    let r = checked(&moebius(5));
    assert!(!r.orientable && r.is_manifold());
    assert_eq!(r.euler_characteristic, 0);
    assert_eq!(r.genus, None);
    assert_eq!(r.boundary_loops.len(), 1);
    assert_eq!(r.boundary_loops[0].len(), 10);
    let problems = r.problems();
    assert_eq!(problems[0], Problem::NonOrientable);
    assert!(matches!(problems[1], Problem::InconsistentOrientation(e) if !e.is_empty()));
    assert_eq!(problems.len(), 2);
}

#[test]
fn flipped_face_is_inconsistent_but_orientable() {
    let (v, mut f) = cube().into_parts();
    f[3].swap(0, 1); // face 5-7-6 becomes 7-5-6
    let r = checked(&TriMesh::new(v, f).unwrap());
    assert!(r.orientable && r.is_closed_manifold());
    assert_eq!(r.inconsistent_edges, vec![[5, 6], [5, 7], [6, 7]]);
    assert_eq!(r.genus, Some(0));
    assert_eq!(
        r.problems()[0].to_string(),
        "3 inconsistently oriented edges (first: 5-6, 5-7, 6-7)"
    );
}

#[test]
fn bow_tie_vertex_is_non_manifold() {
    let r = checked(&bow_tie());
    assert_eq!(r.non_manifold_vertices, vec![0]);
    assert!(r.non_manifold_edges.is_empty() && !r.is_manifold());
    assert_eq!(r.n_components, 1);
    // Each triangle keeps its own boundary loop through the shared vertex.
    assert_eq!(r.boundary_loops, vec![vec![0, 1, 2], vec![0, 3, 4]]);
    assert_eq!(r.genus, None);
    assert_eq!(
        r.problems()[0].to_string(),
        "1 non-manifold vertex (first: 0)"
    );
}

#[test]
fn boundary_touching_itself_is_one_loop() {
    // 3×3 quads without the corner quad (0,0) and the centre quad (1,1): they touch at
    // vertex (1,1) = 5, where the outer rim and the hole's rim meet.
    let m = plane_grid(3, 3, |i, j| (i, j) != (0, 0) && (i, j) != (1, 1));
    let r = checked(&m);
    assert_eq!(r.non_manifold_vertices, vec![5]);
    assert_eq!(r.unreferenced_vertices, vec![0]);
    assert_eq!(r.boundary_loops.len(), 1);
    let lp = &r.boundary_loops[0];
    assert_eq!(lp.len(), 16);
    assert_eq!(lp.iter().filter(|&&v| v == 5).count(), 2);
    assert!(r.boundary_chains.is_empty());
}

#[test]
fn edge_with_three_faces() {
    let r = checked(&book());
    assert_eq!(r.non_manifold_edges, vec![[0, 1]]);
    assert!(r.non_manifold_vertices.is_empty());
    assert_eq!(r.genus, None);
    assert_eq!(r.n_boundary_edges, 6);
    // Vertices 0 and 1 each hold three boundary edges (an odd number): one open chain
    // runs from one to the other, through all six boundary edges.
    assert_eq!(r.boundary_chains, vec![vec![0, 2, 1, 3, 0, 4, 1]]);
    assert!(r.boundary_loops.is_empty());
    assert_eq!(r.problems(), vec![Problem::NonManifoldEdges(&[[0, 1]])]);
}

#[test]
fn duplicate_and_unreferenced() {
    let (mut v, mut f) = tetrahedron().into_parts();
    f.push([2, 1, 0]); // face 0 again, reversed
    v.push(Point3::new(9.0, 9.0, 9.0));
    let r = checked(&TriMesh::new(v, f).unwrap());
    assert_eq!(r.duplicate_faces, vec![4]);
    assert_eq!(r.unreferenced_vertices, vec![4]);
    assert_eq!(r.n_referenced_vertices, 4);
    assert_eq!(r.non_manifold_edges.len(), 3);
    assert_eq!(r.n_components, 1);
    let names: Vec<String> = r.problems().iter().map(ToString::to_string).collect();
    assert_eq!(
        names,
        vec![
            "3 non-manifold edges (first: 0-1, 0-2, 1-2)",
            "1 duplicate face (first: 4)",
            "1 unreferenced vertex (first: 4)",
        ]
    );
}

/// A fan with one collinear (zero-area) face and one needle.
fn degenerate_fan() -> TriMesh {
    mesh(
        vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [2.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [1.0, -1e-5, 0.0],
        ],
        vec![[0, 1, 3], [1, 2, 3], [0, 2, 1], [0, 4, 2]],
    )
}

#[test]
fn zero_area_and_needle_faces_are_scale_free() {
    for scale in [1.0, 1e-6, 1e6] {
        let r = checked(&degenerate_fan().scaled(scale).unwrap());
        assert_eq!(r.zero_area_faces, vec![2]);
        assert_eq!(r.needle_faces, vec![3]);
    }
    let lines: Vec<String> = checked(&degenerate_fan())
        .problems()
        .iter()
        .map(ToString::to_string)
        .collect();
    assert_eq!(
        lines,
        vec![
            "1 zero-area face (first: 2)",
            "1 needle face (an angle below 1e-4 rad) (first: 3)",
        ]
    );
}

#[test]
fn report_is_invariant_under_rigid_motion() {
    let m = torus(6, 5);
    let iso = Isometry3::from_parts(
        Translation3::new(3.0, -1.0, 2.0),
        UnitQuaternion::from_euler_angles(0.4, 1.2, -0.7),
    );
    let (a, mut b) = (m.report(), m.transformed(&iso).unwrap().report());
    assert!((a.longest_edge - b.longest_edge).abs() < 1e-12);
    b.longest_edge = a.longest_edge;
    assert_eq!(a, b);
}

#[test]
fn display_summary() {
    let text = strip(3).report().to_string();
    assert_eq!(
        text,
        "8 vertices (8 referenced), 6 faces, 13 edges\n\
         1 component(s), Euler characteristic 1, genus 0, orientable\n\
         8 boundary edges in 1 loop(s) of length 8\n\
         no problems found"
    );
    let text = moebius(5).report().to_string();
    assert!(text.contains("genus undefined, non-orientable"), "{text}");
    assert!(text.contains("\nproblem: not orientable"), "{text}");
}

/// Random faces with distinct indices over a few vertices, some coinciding or collinear.
fn random_mesh() -> impl Strategy<Value = TriMesh> {
    (3usize..9)
        .prop_flat_map(|n| {
            let point = prop::sample::select(vec![0.0, 1.0, 2.0]);
            let vertices = prop::collection::vec([point.clone(), point.clone(), point], n);
            let face = prop::sample::subsequence((0..n as u32).collect::<Vec<_>>(), 3)
                .prop_shuffle()
                .prop_map(|s| [s[0], s[1], s[2]]);
            (vertices, prop::collection::vec(face, 1..24))
        })
        .prop_map(|(v, f)| mesh(v, f))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn report_never_panics_and_is_consistent(m in random_mesh()) {
        let r = checked(&m);
        let _ = r.to_string();
        // Without duplicate faces (whose inner edges the split would merge), the 1-to-4
        // split is a homeomorphism: the topology is unchanged.
        let s = m.subdivide_loop();
        prop_assert_eq!(s.n_faces(), 4 * m.n_faces());
        if !r.duplicate_faces.is_empty() {
            return Ok(());
        }
        let rs = checked(&s);
        prop_assert_eq!(s.n_vertices(), m.n_vertices() + r.n_edges);
        prop_assert_eq!(rs.euler_characteristic, r.euler_characteristic);
        prop_assert_eq!(rs.n_components, r.n_components);
        prop_assert_eq!(rs.orientable, r.orientable);
        prop_assert_eq!(&rs.non_manifold_vertices, &r.non_manifold_vertices);
        prop_assert_eq!(rs.non_manifold_edges.len(), 2 * r.non_manifold_edges.len());
        prop_assert_eq!(rs.n_boundary_edges, 2 * r.n_boundary_edges);
        prop_assert_eq!(rs.boundary_chains.len(), r.boundary_chains.len());
        prop_assert_eq!(rs.genus, r.genus);
        if r.non_manifold_edges.is_empty() {
            prop_assert_eq!(rs.boundary_loops.len(), r.boundary_loops.len());
        }
    }
}
