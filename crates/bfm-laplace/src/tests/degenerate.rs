//! The degeneracy rule: collapsed triangles, slivers, impossible lengths, zero vertex areas.

use bfm_mesh::{IntrinsicMesh, TriMesh, VertexAreaKind};

use super::{apply, assert_laplacian, dense, mesh};
use crate::{
    cotangent_stiffness, intrinsic_delaunay, is_degenerate_triangle, lumped_mass,
    AreaNormalizedCotangent, Cotangent, Discretization, IntrinsicDelaunay, LaplaceError, Mass,
};

const KINDS: [VertexAreaKind; 2] = [VertexAreaKind::Barycentric, VertexAreaKind::MixedVoronoi];

/// Points `o + t·u` (collinear up to rounding of non-representable coordinates) and an apex.
fn strip(apex_height: f64) -> Vec<[f64; 3]> {
    let o = [0.1, 0.2, 0.3];
    let u = [0.3, 0.7, 0.1];
    let v = [0.7, -0.3, 0.0]; // orthogonal to u
    let at = |t: f64, s: f64| std::array::from_fn(|k| o[k] + t * u[k] + s * v[k]);
    vec![
        at(0.0, 0.0),
        at(1.0 / 3.0, 0.0),
        at(1.1, -apex_height),
        at(0.5, 0.8),
    ]
}

/// Faces 0 and 1 are regular; face 2 spans vertices 0, 1, 2 (collinear when `apex_height`
/// is 0, a sliver otherwise).
const FACES: [[u32; 3]; 3] = [[0, 1, 3], [1, 2, 3], [0, 2, 1]];

#[test]
fn collapsed_triangle_is_skipped() {
    let with = mesh(&strip(0.0), &FACES);
    let without = mesh(&strip(0.0), &FACES[..2]);
    let lengths = with.intrinsic().lengths()[2];
    assert!(is_degenerate_triangle(lengths));
    let w = Cotangent.assemble(&with).unwrap().stiffness;
    assert_laplacian(&w);
    assert_eq!(
        dense(&w),
        dense(&Cotangent.assemble(&without).unwrap().stiffness)
    );
    for areas in KINDS {
        let a = AreaNormalizedCotangent { areas };
        assert_eq!(
            a.assemble(&with).unwrap().mass,
            a.assemble(&without).unwrap().mass
        );
        let op = IntrinsicDelaunay { areas }.assemble(&with).unwrap();
        assert_laplacian(&op.stiffness);
    }
}

#[test]
fn slivers() {
    // Thin but valid (height 1e-3 over a base of ~0.8): kept, large finite weights.
    let thin = mesh(&strip(1e-3), &FACES);
    assert!(!is_degenerate_triangle(thin.intrinsic().lengths()[2]));
    for s in [
        &Cotangent as &dyn Discretization,
        &AreaNormalizedCotangent::default(),
        &IntrinsicDelaunay::default(),
    ] {
        let op = s.assemble(&thin).unwrap();
        assert_laplacian(&op.stiffness);
        let Mass::Diagonal(m) = op.mass else { panic!() };
        assert!(m.iter().all(|&a| a.is_finite() && a > 0.0));
    }
    let w = Cotangent.assemble(&thin).unwrap().stiffness;
    assert!(w.get_entry(0, 1).unwrap().into_value() < -100.0);
    // Height 1e-9: degenerate, same as the collapsed triangle.
    let flat = mesh(&strip(1e-9), &FACES);
    assert!(is_degenerate_triangle(flat.intrinsic().lengths()[2]));
    let without = mesh(&strip(1e-9), &FACES[..2]);
    assert_eq!(
        dense(&Cotangent.assemble(&flat).unwrap().stiffness),
        dense(&Cotangent.assemble(&without).unwrap().stiffness)
    );
}

#[test]
fn impossible_lengths_are_degenerate() {
    // Face 1 violates the triangle inequality (3 > 1 + 1).
    let m = IntrinsicMesh::new(
        4,
        vec![[0, 1, 2], [1, 3, 2]],
        vec![[1.0, 1.0, 1.0], [3.0, 1.0, 1.0]],
    )
    .unwrap();
    let w = cotangent_stiffness(&m);
    assert_laplacian(&w);
    let third = 0.5 / 3f64.sqrt(); // ½ cot 60°
    assert!((w.get_entry(1, 2).unwrap().into_value() + third).abs() < 1e-15);
    assert_eq!(w.get_entry(1, 3).unwrap().into_value(), 0.0);
    // Vertex 3 lies only on the impossible face.
    assert_eq!(
        lumped_mass(&m, VertexAreaKind::MixedVoronoi),
        Err(LaplaceError::ZeroVertexArea { vertex: 3 })
    );
    // Flipping leaves the single interior edge alone or repairs it; never garbage.
    let flipped = intrinsic_delaunay(&m).unwrap().mesh;
    assert_laplacian(&cotangent_stiffness(&flipped));
}

#[test]
fn zero_vertex_area_is_an_error() {
    // Vertex 3 is isolated.
    let isolated = mesh(
        &[[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [5.0, 5.0, 5.0]],
        &[[0, 1, 2]],
    );
    // Vertex 2 is only on a collapsed face.
    let collapsed = mesh(
        &[[0.0; 3], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
        &[[0, 1, 3], [0, 2, 1]],
    );
    let unreferenced = LaplaceError::UnreferencedVertex {
        vertex: 3,
        count: 1,
    };
    let on_collapsed = LaplaceError::ZeroVertexArea { vertex: 2 };
    assert!(unreferenced.to_string().contains("used by no face"));
    for (m, error) in [(isolated, unreferenced), (collapsed, on_collapsed)] {
        let w = Cotangent.assemble(&m).unwrap().stiffness;
        assert_laplacian(&w);
        for areas in KINDS {
            for s in [
                &AreaNormalizedCotangent { areas } as &dyn Discretization,
                &IntrinsicDelaunay { areas },
            ] {
                assert_eq!(s.assemble(&m), Err(error.clone()));
            }
        }
    }
}

/// A diamond `A E B D` whose vertex `C` sits on the segment `AB`, hidden below by the
/// collapsed face `(A, B, C)`: the plain cotangent Laplacian loses linear precision at `C`,
/// the intrinsic Delaunay one flips `AB` into `CE` and recovers it.
#[test]
fn intrinsic_delaunay_repairs_a_collapsed_triangle() {
    let (a, b, c, d, e) = (0, 1, 2, 3, 4);
    let m: TriMesh = mesh(
        &[
            [0.0, 0.0, 0.0],
            [2.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [1.0, -1.0, 0.0],
        ],
        &[[a, e, b], [a, b, c], [a, c, d], [c, b, d]],
    );
    let y: Vec<f64> = m.vertices().iter().map(|p| p.y).collect();
    let cws = apply(&Cotangent.assemble(&m).unwrap().stiffness, &y);
    assert!(cws[c as usize].abs() > 0.1);
    let flipped = intrinsic_delaunay(&m.intrinsic()).unwrap();
    assert_eq!(flipped.flips, 1);
    assert!((flipped.mesh.face_areas().iter().sum::<f64>() - 2.0).abs() < 1e-14);
    let op = IntrinsicDelaunay::default().assemble(&m).unwrap();
    assert_laplacian(&op.stiffness);
    assert!(apply(&op.stiffness, &y)[c as usize].abs() < 1e-14);
    assert!(
        op.stiffness
            .get_entry(c as usize, e as usize)
            .unwrap()
            .into_value()
            < 0.0
    );
}
