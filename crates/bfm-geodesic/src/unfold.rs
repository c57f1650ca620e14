//! Kimmel–Sethian unfolding: the split vertex that divides an obtuse corner into two
//! non-obtuse virtual triangles.
//!
//! For an obtuse corner `T` of a face `T U V`, the *acute section* is the cone of directions
//! `d` from `T` with `d·(U − T) ≥ 0` and `d·(V − T) ≥ 0`; it lies inside the angle `U T V`.
//! The face across the edge `U V` is unfolded into the plane of `T U V`; if its far corner
//! `X` falls inside the section, the updates `T ← (U, X)` and `T ← (X, V)` have non-obtuse
//! angles at `T`, so the upwind condition of fast marching holds.
//!
//! Kimmel and Sethian continue the unfolding face after face along the strip crossed by the
//! section until a vertex falls inside it. We stop after the first face: on the TOSCA
//! meshes (60 % obtuse triangles, some long slivers) the longer walks gave virtual edges
//! several times the local edge length, whose two supports' distances arrive along
//! different routes; the point-source update through them then placed the source wrongly
//! and, with label correction, underestimates fed back into each other (distances below
//! the Euclidean distance in 3583 of the 25 million entries of cat0's matrix with up to 16
//! faces, up to 61 % below; none with one face, at +0.04 % mean error against exact
//! geodesics). See `docs/geodesic.md`, "Robustness".

use bfm_mesh::{Edges, IntrinsicMesh};

use crate::layout::{dot, place_apex, sub, P2};

/// For the obtuse corner `t` of face `f`, laid out at `p`, the far corner of the face across
/// the opposite edge and its unfolded position in the frame of `p`, if it lies in the acute
/// section; `None` if it does not, or the edge is a boundary or non-manifold.
pub(crate) fn split_vertex(
    mesh: &IntrinsicMesh,
    edges: &Edges,
    f: usize,
    t: usize,
    p: &[P2; 3],
) -> Option<(u32, P2)> {
    let faces = mesh.faces();
    let (u, v) = ((t + 1) % 3, (t + 2) % 3);
    let (g, xc) = face_across(edges, edges.face_edges()[f][t] as usize, f)?;
    let gf = faces[g];
    let x = gf[xc];
    if x == faces[f][t] {
        return None;
    }
    let iu = gf.iter().position(|&w| w == faces[f][u])?;
    let iv = gf.iter().position(|&w| w == faces[f][v])?;
    // the edge u–x is opposite v's corner in g, v–x opposite u's; x goes on the side of u–v
    // away from t (the layout is counter-clockwise, so t is on the left of u → v)
    let lengths = mesh.lengths()[g];
    let px = place_apex(p[u], p[v], lengths[iv], lengths[iu], -1.0)?;
    let d = sub(px, p[t]);
    (dot(d, sub(p[u], p[t])) >= 0.0 && dot(d, sub(p[v], p[t])) >= 0.0).then_some((x, px))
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
        // the same corner has no split vertex when the edge is a boundary
        let single = IntrinsicMesh::new(3, vec![[0, 1, 2]], vec![m.lengths()[0]]).unwrap();
        let e1 = Edges::new(single.faces());
        assert!(split_vertex(&single, &e1, 0, 0, &p).is_none());
    }
}
