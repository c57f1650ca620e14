//! The tufted cover of a triangle soup (Sharp & Crane 2020): every face doubled
//! into a front and a back sheet, the sheets glued in pairs around every edge, giving a
//! closed, oriented, edge-manifold Δ-complex over the same vertices.

use bfm_mesh::{Edges, IntrinsicMesh, MeshError, Point3, Vector3};

use crate::delaunay::NO_TWIN;
use crate::operator::LaplaceError;

/// How the faces around an edge are ordered before their sheets are glued in that cyclic
/// order ([`tufted_cover`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FaceOrder<'a> {
    /// By face index: a canonical order for a purely intrinsic soup, with no positions to
    /// tell where the faces lie around a non-manifold edge. Any order gives a valid closed
    /// cover; at edges with one or two faces every order gives the same one. (Precisely:
    /// by index, except that a face oriented against the order of its vertices' indices
    /// along the edge counts its index negatively, so that copies of one face stack the
    /// same way at all three of their edges.)
    Index,
    /// By the angle of each face around the edge, from the vertex positions (one per vertex
    /// of the soup), as the paper and the `robust_laplacian` package do: the sheets facing
    /// each other across a wedge between two consecutive faces are glued, so the cover is
    /// the boundary of an infinitesimal thickening of the soup. Faces at the same angle
    /// (copies of one face) are stacked as by [`FaceOrder::Index`], the same way at their
    /// three edges, so that the result does not depend on which copy comes first; an edge
    /// whose angles cannot be computed (coincident endpoints) falls back to
    /// [`FaceOrder::Index`].
    Angular(&'a [Point3<f64>]),
}

/// The tufted cover of a triangle soup ([`tufted_cover`]).
#[derive(Debug, Clone, PartialEq)]
pub struct TuftedCover {
    /// The `2F` faces over the soup's vertices: face `f < F` is the soup's face `f`
    /// (front), face `F + f` its reversed copy `[v₀, v₂, v₁]` (back), with the same lengths.
    pub mesh: IntrinsicMesh,
    /// The gluing: `twin[3g + c]` is the side glued to side `c` of cover face `g` (the
    /// side opposite corner `c`), as [`crate::intrinsic_delaunay_glued`] takes it. Every
    /// side is glued: the cover is closed.
    pub twin: Vec<u32>,
}

/// The tufted cover of the triangle soup `soup`.
///
/// Each face is doubled into a front copy (the face as given) and a back copy (reversed).
/// Around an edge `ab` with incident faces `f₁, …, f_k` in the cyclic order `order` gives,
/// let `fᵢ⁺` be the copy of `fᵢ` whose side runs `a → b` and `fᵢ⁻` the one whose side runs
/// `b → a`; side `fᵢ⁺` is glued to side `fᵢ₊₁⁻` (indices mod k). So a boundary edge
/// (`k = 1`) glues the two copies of its face together, an interior manifold edge of a
/// consistently oriented surface glues fronts to fronts and backs to backs (the cover of a
/// closed oriented surface is two copies of it), and a non-manifold edge, an edge between
/// faces of opposite orientations, a bow-tie vertex or a Möbius strip all become manifold.
/// The cover has no boundary, every edge has exactly two sides and it is oriented; its
/// vertices are the soup's, not duplicated, so a vertex may be several cones at once (each
/// vertex of a closed surface is on both copies), which no Laplacian minds. Its metric is
/// the soup's: before flipping, `fᵀ W f` and the mass of the cover are exactly twice those
/// of the soup.
///
/// Edges are the soup's vertex pairs: faces sharing two vertices share that edge, whatever
/// their lengths say (a soup from a mesh has equal lengths there). Fails with
/// [`LaplaceError::Mesh`] for a face that uses a vertex twice
/// ([`MeshError::RepeatedIndex`]), which has no edge structure in a soup, or for positions
/// of the wrong count ([`MeshError::SizeMismatch`]).
pub fn tufted_cover(
    soup: &IntrinsicMesh,
    order: FaceOrder<'_>,
) -> Result<TuftedCover, LaplaceError> {
    let faces = soup.faces();
    if let Some((face, &indices)) = faces
        .iter()
        .enumerate()
        .find(|(_, f)| f[0] == f[1] || f[1] == f[2] || f[2] == f[0])
    {
        return Err(MeshError::RepeatedIndex { face, indices }.into());
    }
    if let FaceOrder::Angular(positions) = order {
        if positions.len() != soup.n_vertices() {
            return Err(MeshError::SizeMismatch {
                what: "vertex positions",
                found: positions.len(),
                expected: soup.n_vertices(),
            }
            .into());
        }
    }
    let n_faces = faces.len();
    // Corner `c` of a front face is corner `BACK_CORNER[c]` of its back copy [v₀, v₂, v₁],
    // so side c of the front and side BACK_CORNER[c] of the back are the same edge, reversed.
    const BACK_CORNER: [usize; 3] = [0, 2, 1];
    let back_side = |f: usize, c: usize| 3 * (n_faces + f) + BACK_CORNER[c];
    let mut cover_faces = faces.to_vec();
    cover_faces.extend(faces.iter().map(|&[a, b, c]| [a, c, b]));
    let mut lengths = soup.lengths().to_vec();
    lengths.extend(soup.lengths().iter().map(|&[x, y, z]| [x, z, y]));

    let edges = Edges::new(faces);
    let mut twin = vec![NO_TWIN; 6 * n_faces];
    let mut around = Vec::new();
    for e in 0..edges.len() {
        let [a, b] = edges.endpoints()[e];
        around.clear();
        around.extend(edges.faces_of(e).iter().map(|&(f, c)| {
            let (f, c) = (f as usize, c as usize);
            let (front, back) = (3 * f + c, back_side(f, c));
            let apex = faces[f][c];
            let (plus, minus) = if faces[f][(c + 1) % 3] == a {
                (front, back)
            } else {
                (back, front)
            };
            // Faces with the same vertices (a soup may list a face several times) sit at
            // the same angle: stack them in index order as seen from the side of the
            // orientation (sorted vertices), the same at their three edges. `a < b`, so
            // (a, b, apex) has that orientation unless a < apex < b.
            let stack = if a < apex && apex < b {
                -(f as i64)
            } else {
                f as i64
            };
            Incidence {
                plus,
                minus,
                apex,
                stack,
            }
        }));
        let angles = match order {
            FaceOrder::Angular(positions) => angles(&around, positions, a, b),
            FaceOrder::Index => None,
        };
        let angles = angles.unwrap_or_else(|| vec![0.0; around.len()]);
        let mut sorted: Vec<(f64, &Incidence)> = angles.into_iter().zip(&around).collect();
        sorted.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.stack.cmp(&y.1.stack)));
        let k = sorted.len();
        for i in 0..k {
            let (plus, minus) = (sorted[i].1.plus, sorted[(i + 1) % k].1.minus);
            twin[plus] = minus as u32;
            twin[minus] = plus as u32;
        }
    }
    let mesh = IntrinsicMesh::new(soup.n_vertices(), cover_faces, lengths)
        .expect("the cover reuses the soup's vertices and lengths");
    Ok(TuftedCover { mesh, twin })
}

/// A face at an edge `a → b`: its copies whose sides run `a → b` (`plus`) and `b → a`
/// (`minus`), its vertex opposite the edge, and its place in a stack of coincident faces.
struct Incidence {
    plus: usize,
    minus: usize,
    apex: u32,
    stack: i64,
}

/// The angle of every face around edge `a → b`, counter-clockwise about `a → b`; `None` if
/// one is not finite (coincident points).
fn angles(around: &[Incidence], positions: &[Point3<f64>], a: u32, b: u32) -> Option<Vec<f64>> {
    let origin = positions[a as usize];
    let axis = positions[b as usize] - origin;
    // u ⟂ axis, v = axiŝ × u: (u, v, axiŝ) is right-handed, so atan2(v·r, u·r) grows
    // counter-clockwise about a → b.
    let least = axis.iamin();
    let u = axis.cross(&Vector3::ith(least, 1.0)).normalize();
    let v = axis.normalize().cross(&u);
    let angles: Vec<f64> = around
        .iter()
        .map(|x| {
            let r = positions[x.apex as usize] - origin;
            v.dot(&r).atan2(u.dot(&r))
        })
        .collect();
    angles.iter().all(|x| x.is_finite()).then_some(angles)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tests::mesh;

    fn cover(m: &bfm_mesh::TriMesh, order: FaceOrder<'_>) -> TuftedCover {
        tufted_cover(&m.intrinsic(), order).unwrap()
    }

    /// Every side glued, mutually, to a reversed side of the same length in another face.
    fn assert_closed_gluing(c: &TuftedCover) {
        let faces = c.mesh.faces();
        let ends = |h: usize| {
            let f = faces[h / 3];
            (f[(h % 3 + 1) % 3], f[(h % 3 + 2) % 3])
        };
        let length = |h: usize| c.mesh.lengths()[h / 3][h % 3];
        assert_eq!(c.twin.len(), 3 * faces.len());
        for (h, &t) in c.twin.iter().enumerate() {
            assert_ne!(t, NO_TWIN, "side {h} unglued");
            let t = t as usize;
            assert_eq!(c.twin[t] as usize, h);
            assert_ne!(h / 3, t / 3);
            let ((a, b), (x, y)) = (ends(h), ends(t));
            assert_eq!((a, b), (y, x));
            assert_eq!(length(h), length(t));
        }
    }

    #[test]
    fn closed_oriented_surface_gives_two_copies() {
        let m = crate::tests::bumpy_sphere();
        let c = cover(&m, FaceOrder::Angular(m.vertices()));
        assert_closed_gluing(&c);
        let n = m.n_faces();
        // Fronts glued to fronts, backs to backs.
        for (h, &t) in c.twin.iter().enumerate() {
            assert_eq!(h / 3 < n, (t as usize) / 3 < n);
        }
        assert_eq!(c, cover(&m, FaceOrder::Index));
    }

    #[test]
    fn boundary_edges_glue_front_to_back() {
        let m = mesh(
            &[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
            &[[0, 1, 2]],
        );
        let c = cover(&m, FaceOrder::Index);
        assert_closed_gluing(&c);
        assert_eq!(c.mesh.faces(), [[0, 1, 2], [0, 2, 1]]);
        assert_eq!(c.twin, [3, 5, 4, 0, 2, 1]);
    }

    /// Four half-planes around the edge 0–1 (the z axis) towards +x, −x, +y, −y, listed in
    /// that order, with mixed orientations. Counter-clockwise they come as pages 0, 2, 1, 3:
    /// the angular order glues neighbouring pages, each sheet to the sheet that faces it
    /// across the wedge between them; the index order glues 0–1, 1–2, 2–3, 3–0.
    #[test]
    fn angular_order_glues_facing_sheets() {
        let v = [
            [0.0, 0.0, 0.0],
            [0.0, 0.0, 1.0],
            [1.0, 0.0, 0.5],
            [-1.0, 0.0, 0.5],
            [0.0, 1.0, 0.5],
            [0.0, -1.0, 0.5],
        ];
        let m = mesh(&v, &[[0, 1, 2], [1, 0, 3], [0, 1, 4], [1, 0, 5]]);
        let p = m.vertices();
        let apex = |page: usize| p[page + 2] - p[0];
        for (order, expected) in [
            (FaceOrder::Angular(p), [(0, 2), (0, 3), (1, 2), (1, 3)]),
            (FaceOrder::Index, [(0, 1), (0, 3), (1, 2), (2, 3)]),
        ] {
            let c = cover(&m, order);
            assert_closed_gluing(&c);
            let normal = |g: usize| {
                let [a, b, d] = c.mesh.faces()[g].map(|i| p[i as usize]);
                (b - a).cross(&(d - a))
            };
            let mut pairs = Vec::new();
            for (h, &t) in c.twin.iter().enumerate() {
                let f = c.mesh.faces()[h / 3];
                let ends = [f[(h % 3 + 1) % 3], f[(h % 3 + 2) % 3]];
                let (g, k) = (h / 3, t as usize / 3);
                if ends.contains(&0) && ends.contains(&1) && g < k {
                    pairs.push(((g % 4).min(k % 4), (g % 4).max(k % 4)));
                    if matches!(order, FaceOrder::Angular(_)) {
                        assert!(normal(g).dot(&apex(k % 4)) > 0.0, "sides {h}, {t}");
                        assert!(normal(k).dot(&apex(g % 4)) > 0.0, "sides {h}, {t}");
                    }
                }
            }
            pairs.sort();
            assert_eq!(pairs, expected);
        }
    }

    #[test]
    fn repeated_vertices_and_wrong_positions_are_refused() {
        let bad = IntrinsicMesh::new(3, vec![[0, 0, 1]], vec![[1.0, 1.0, 0.0]]).unwrap();
        assert!(matches!(
            tufted_cover(&bad, FaceOrder::Index),
            Err(LaplaceError::Mesh(MeshError::RepeatedIndex { face: 0, .. }))
        ));
        let m = mesh(
            &[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
            &[[0, 1, 2]],
        );
        assert!(matches!(
            tufted_cover(&m.intrinsic(), FaceOrder::Angular(&m.vertices()[..2])),
            Err(LaplaceError::Mesh(MeshError::SizeMismatch { .. }))
        ));
    }
}
