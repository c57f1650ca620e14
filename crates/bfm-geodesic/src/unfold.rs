//! Kimmel–Sethian unfolding: the split vertex that divides an obtuse corner into two
//! non-obtuse virtual triangles.
//!
//! For an obtuse corner `T` of a face `T U V`, the *acute section* is the cone of directions
//! `d` from `T` with `d·(U − T) ≥ 0` and `d·(V − T) ≥ 0`; it lies inside the angle `U T V`.
//! Unfolding the faces beyond the edge `U V` into the plane of `T U V`, one face at a time
//! along the strip crossed by the section, finds the first mesh vertex `X` inside it. The
//! updates `T ← (U, X)` and `T ← (X, V)` then have non-obtuse angles at `T`, so the upwind
//! condition of fast marching holds.

use bfm_mesh::{Edges, IntrinsicMesh};

use crate::layout::{cross, dot, place_apex, sub, P2};

/// How many faces the walk may unfold before giving up.
const MAX_UNFOLD_STEPS: usize = 16;

/// For the obtuse corner `t` of face `f`, laid out at `p`, the split vertex and its unfolded
/// position in the frame of `p`; `None` if the walk meets a boundary or non-manifold edge,
/// comes back to the corner, or takes more than [`MAX_UNFOLD_STEPS`] faces.
pub(crate) fn split_vertex(
    mesh: &IntrinsicMesh,
    edges: &Edges,
    f: usize,
    t: usize,
    p: &[P2; 3],
) -> Option<(u32, P2)> {
    let faces = mesh.faces();
    let apex = faces[f][t];
    let pt = p[t];
    let u_dir = sub(p[(t + 1) % 3], pt);
    let v_dir = sub(p[(t + 2) % 3], pt);
    // `a` is the end of the crossed edge on the U side of the section, `b` on the V side.
    let (mut a, mut pa) = (faces[f][(t + 1) % 3], p[(t + 1) % 3]);
    let (mut b, mut pb) = (faces[f][(t + 2) % 3], p[(t + 2) % 3]);
    let mut behind = pt; // apex of the last unfolded face, on the near side of edge a–b
    let mut face = f;
    let mut edge = edges.face_edges()[f][t] as usize;
    for _ in 0..MAX_UNFOLD_STEPS {
        let (g, xc) = face_across(edges, edge, face)?;
        let gf = faces[g];
        let x = gf[xc];
        let ia = gf.iter().position(|&w| w == a)?;
        let ib = gf.iter().position(|&w| w == b)?;
        if x == apex {
            return None;
        }
        let side = -cross(sub(pb, pa), sub(behind, pa));
        let lengths = mesh.lengths()[g];
        // the edge a–x is opposite b's corner, b–x opposite a's.
        let px = place_apex(pa, pb, lengths[ib], lengths[ia], side)?;
        let d = sub(px, pt);
        let (du, dv) = (dot(d, u_dir), dot(d, v_dir));
        if du >= 0.0 && dv >= 0.0 {
            return Some((x, px));
        }
        if du < 0.0 {
            // x lies beyond the section on the V side: the section leaves through a–x.
            behind = pb;
            (b, pb) = (x, px);
            edge = edges.face_edges()[g][ib] as usize;
        } else {
            behind = pa;
            (a, pa) = (x, px);
            edge = edges.face_edges()[g][ia] as usize;
        }
        face = g;
    }
    None
}

/// The face across `edge` from `face` and its corner opposite the edge, if the edge is
/// shared by exactly two faces.
fn face_across(edges: &Edges, edge: usize, face: usize) -> Option<(usize, usize)> {
    match edges.faces_of(edge) {
        &[(f0, c0), (f1, c1)] => {
            if f0 as usize == face {
                Some((f1 as usize, c1 as usize))
            } else {
                Some((f0 as usize, c0 as usize))
            }
        }
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::layout::{layout_triangle, norm};

    /// An obtuse triangle 0-1-2 (obtuse at 0) whose opposite edge 1–2 borders a triangle
    /// 2-1-3 with vertex 3 straight below the obtuse corner.
    fn kite() -> IntrinsicMesh {
        let pts = [[0.0, 0.2], [-1.0, 0.0], [1.0, 0.0], [0.0, -1.0]];
        let faces = vec![[0, 1, 2], [2, 1, 3]];
        let lengths = faces
            .iter()
            .map(|f: &[u32; 3]| {
                let q = f.map(|i| pts[i as usize]);
                [
                    norm(sub(q[1], q[2])),
                    norm(sub(q[2], q[0])),
                    norm(sub(q[0], q[1])),
                ]
            })
            .collect();
        IntrinsicMesh::new(4, faces, lengths).unwrap()
    }

    #[test]
    fn finds_vertex_below_obtuse_corner() {
        let m = kite();
        let e = Edges::new(m.faces());
        let p = layout_triangle(m.lengths()[0]).unwrap();
        let (x, px) = split_vertex(&m, &e, 0, 0, &p).unwrap();
        assert_eq!(x, 3);
        // unfolded distance from the obtuse corner to vertex 3 is 1.2
        assert!((norm(sub(px, p[0])) - 1.2).abs() < 1e-12);
        // the same corner has no split vertex when the strip ends at the boundary
        let single = IntrinsicMesh::new(3, vec![[0, 1, 2]], vec![m.lengths()[0]]).unwrap();
        let e1 = Edges::new(single.faces());
        assert!(split_vertex(&single, &e1, 0, 0, &p).is_none());
    }
}
