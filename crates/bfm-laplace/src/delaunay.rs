//! Intrinsic Delaunay triangulation by edge flips (Fisher, Springborn, Bobenko, Schröder
//! 2006; Sharp & Crane 2020).
//!
//! The triangulation is kept as per-face vertex triples and edge lengths (the
//! [`IntrinsicMesh`] convention: side `c` of a face is opposite corner `c`) plus a twin
//! table pairing the two sides of every flippable edge. Flipping changes connectivity and
//! lengths only, never the vertex set or the metric, so total area is preserved.

use std::collections::VecDeque;

use bfm_mesh::{triangle_area, IntrinsicMesh};

use crate::buckets::{stable_sort_by_key, Buckets};
use crate::operator::LaplaceError;

/// An edge is flipped when `sin(α + β) < −DELAUNAY_TOLERANCE`, `α`, `β` its opposite angles
/// (`sin(α + β) < 0 ⇔ α + β > π ⇔ cot α + cot β < 0`). The margin keeps cocircular quads
/// (e.g. a regular grid) untouched and rules out flipping back and forth on rounding noise.
pub const DELAUNAY_TOLERANCE: f64 = 1e-12;

/// In a gluing table ([`intrinsic_delaunay_glued`]): the side is glued to no other side (a
/// boundary edge; [`intrinsic_delaunay`] also leaves non-manifold and inconsistently
/// oriented edges unglued).
pub const NO_TWIN: u32 = u32::MAX;

/// The result of [`intrinsic_delaunay`].
#[derive(Debug, Clone, PartialEq)]
pub struct DelaunayTriangulation {
    /// The intrinsic Delaunay triangulation: same vertices, flipped faces and their lengths.
    /// It may be a Δ-complex (two edges joining the same pair of vertices, or a face using
    /// a vertex twice); the lengths describe the original surface's metric exactly.
    pub mesh: IntrinsicMesh,
    /// Number of edge flips performed.
    pub flips: usize,
}

/// Flips `mesh` to an intrinsic Delaunay triangulation.
///
/// Every interior manifold edge whose opposite angles sum to more than `π` (see
/// [`DELAUNAY_TOLERANCE`]) is flipped, with a work queue, until none remains; the new edge's
/// length comes from laying the two triangles out in the plane. Boundary edges never flip.
/// Edges with more than two incident face sides (non-manifold), or whose two faces
/// disagree in orientation, are kept fixed as if they were boundary edges: the mesh is
/// flipped to Delaunay on each side of them. To flip across such edges, glue the sides
/// explicitly and use [`intrinsic_delaunay_glued`] (the tufted cover,
/// [`crate::tufted_cover`], does).
///
/// Fails with [`LaplaceError::Unsupported`] only if flipping does not terminate within
/// `100 · edges + 1000` flips, which happens only through rounding on numerically degenerate
/// input.
pub fn intrinsic_delaunay(mesh: &IntrinsicMesh) -> Result<DelaunayTriangulation, LaplaceError> {
    flip_glued(mesh, pair_sides(mesh.n_vertices(), mesh.faces()))
}

/// Flips `mesh` to an intrinsic Delaunay triangulation of the surface obtained by gluing its
/// face sides as `twin` says.
///
/// `twin[3f + c]` is the side glued to side `c` of face `f` (the side opposite corner `c`,
/// directed from corner `c + 1` to corner `c + 2`), or [`NO_TWIN`] for a side glued to
/// nothing (a boundary). Unlike [`intrinsic_delaunay`], which pairs sides by their
/// endpoints, this works on any Δ-complex, e.g. one where several edges join the same two
/// vertices. Flipping is the same as in [`intrinsic_delaunay`]; edges whose two sides lie
/// in the same face never flip.
///
/// Fails with [`LaplaceError::InvalidGluing`] unless the table has one entry per side and
/// glues sides in mutual pairs of distinct sides joining the same two vertices in opposite
/// directions with the same length, and with [`LaplaceError::Unsupported`] as
/// [`intrinsic_delaunay`] does.
pub fn intrinsic_delaunay_glued(
    mesh: &IntrinsicMesh,
    twin: &[u32],
) -> Result<DelaunayTriangulation, LaplaceError> {
    check_gluing(mesh, twin)?;
    flip_glued(mesh, twin.to_vec())
}

/// [`LaplaceError::InvalidGluing`] at the first side that `twin` glues wrongly.
fn check_gluing(mesh: &IntrinsicMesh, twin: &[u32]) -> Result<(), LaplaceError> {
    let n_sides = 3 * mesh.faces().len();
    let invalid =
        |side: usize, problem: &'static str| Err(LaplaceError::InvalidGluing { side, problem });
    if twin.len() != n_sides {
        return invalid(
            twin.len().min(n_sides),
            "the gluing table must have one entry per face side (three per face)",
        );
    }
    let ends = |h: usize| side_ends(mesh.faces(), h);
    let length = |h: usize| mesh.lengths()[face_of(h)][corner_of(h)];
    for (h, &t) in twin.iter().enumerate() {
        if t == NO_TWIN {
            continue;
        }
        let t = t as usize;
        if t >= n_sides {
            return invalid(h, "glued to a side that does not exist");
        }
        if t == h {
            return invalid(h, "glued to itself");
        }
        if twin[t] as usize != h {
            return invalid(h, "glued to a side that is glued elsewhere");
        }
        let ((a, b), (c, d)) = (ends(h), ends(t));
        if (a, b) != (d, c) {
            return invalid(
                h,
                "glued to a side that does not join the same vertices in the opposite direction",
            );
        }
        if length(h) != length(t) {
            return invalid(h, "glued to a side of a different length");
        }
    }
    Ok(())
}

/// Flips `mesh`, glued by `twin` (already valid), to intrinsic Delaunay.
fn flip_glued(mesh: &IntrinsicMesh, twin: Vec<u32>) -> Result<DelaunayTriangulation, LaplaceError> {
    let mut t = FlipMesh::new(mesh, twin);
    let flips = t.flip_to_delaunay()?;
    Ok(DelaunayTriangulation {
        mesh: IntrinsicMesh::new(mesh.n_vertices(), t.faces, t.lengths)
            .expect("flips keep indices valid and lengths finite and non-negative"),
        flips,
    })
}

/// Queues the edge of side `h` unless it has no twin or one of its sides is queued already.
fn enqueue(h: usize, twin: &[u32], queued: &mut [bool], queue: &mut VecDeque<usize>) {
    let t = twin[h];
    if t != NO_TWIN && !queued[h] && !queued[t as usize] {
        queued[h] = true;
        queue.push_back(h);
    }
}

/// A triangulation under edge flips. Side `h = 3f + c` is the side of face `f` opposite
/// corner `c`, directed from corner `c + 1` to corner `c + 2`.
struct FlipMesh {
    faces: Vec<[u32; 3]>,
    lengths: Vec<[f64; 3]>,
    /// Area of every face, kept up to date by flips.
    areas: Vec<f64>,
    twin: Vec<u32>,
}

/// The twin of every side: the other side of its edge when exactly two sides join the same
/// two (distinct) vertices in opposite directions, [`NO_TWIN`] otherwise.
fn pair_sides(n_vertices: usize, faces: &[[u32; 3]]) -> Vec<u32> {
    let ends = |h: usize| side_ends(faces, h);
    let mut by_lower_end = Buckets::<u32>::new(n_vertices, || {
        (0..3 * faces.len()).map(|h| {
            let (a, b) = ends(h);
            (a.min(b) as usize, h as u32)
        })
    });
    let mut twin = vec![NO_TWIN; 3 * faces.len()];
    for v in 0..n_vertices {
        let sides = by_lower_end.bucket_mut(v);
        let upper_end = |&h: &u32| {
            let (a, b) = ends(h as usize);
            a.max(b)
        };
        stable_sort_by_key(sides, upper_end);
        for run in sides.chunk_by(|x, y| upper_end(x) == upper_end(y)) {
            if let &[h, t] = run {
                let (a, b) = ends(h as usize);
                if a != b && ends(t as usize) == (b, a) {
                    twin[h as usize] = t;
                    twin[t as usize] = h;
                }
            }
        }
    }
    twin
}

/// The vertices side `h` runs from and to.
fn side_ends(faces: &[[u32; 3]], h: usize) -> (u32, u32) {
    let face = faces[face_of(h)];
    let c = corner_of(h);
    (face[(c + 1) % 3], face[(c + 2) % 3])
}

fn face_of(h: usize) -> usize {
    h / 3
}

fn corner_of(h: usize) -> usize {
    h % 3
}

impl FlipMesh {
    fn new(mesh: &IntrinsicMesh, twin: Vec<u32>) -> Self {
        let faces = mesh.faces().to_vec();
        let lengths = mesh.lengths().to_vec();
        let areas = lengths.iter().map(|&l| triangle_area(l)).collect();
        Self {
            faces,
            lengths,
            areas,
            twin,
        }
    }

    /// `(A, N, ℓ_b ℓ_c)` for the corner opposite side `h` (length `ℓ_a`): the face area,
    /// `N = ℓ_b² + ℓ_c² − ℓ_a²` and the product of the two sides at the corner, so that
    /// `sin θ = 2A / ℓ_bℓ_c` and `cos θ = N / 2ℓ_bℓ_c`.
    fn opposite_corner(&self, h: usize) -> (f64, f64, f64) {
        let (f, c) = (face_of(h), corner_of(h));
        let l = self.lengths[f];
        let (a, b, d) = (l[c], l[(c + 1) % 3], l[(c + 2) % 3]);
        (self.areas[f], b * b + d * d - a * a, b * d)
    }

    /// Whether side `h` belongs to an interior edge that is flippable and not Delaunay.
    fn needs_flip(&self, h: usize) -> bool {
        let t = self.twin[h];
        if t == NO_TWIN || face_of(t as usize) == face_of(h) {
            return false;
        }
        let (a0, n0, p0) = self.opposite_corner(h);
        let (a1, n1, p1) = self.opposite_corner(t as usize);
        // sin(α + β) · ℓ_b0 ℓ_c0 ℓ_b1 ℓ_c1 = A0 N1 + A1 N0
        let scale = p0 * p1;
        self.lengths[face_of(h)][corner_of(h)] > 0.0
            && scale > 0.0
            && a0 * n1 + a1 * n0 < -DELAUNAY_TOLERANCE * scale
    }

    /// Flips side `h` (a flippable edge: twin in another face).
    ///
    /// Face 0 is `(k, a, b)` with `h` the side `a → b`; face 1 is `(l, b, a)`. They become
    /// `(k, a, l)` and `(l, b, k)`, whose outer sides keep their lengths and twins.
    fn flip(&mut self, h: usize) {
        let t = self.twin[h] as usize;
        let (f0, c0, f1, c1) = (face_of(h), corner_of(h), face_of(t), corner_of(t));
        let (k, a, b) = (
            self.faces[f0][c0],
            self.faces[f0][(c0 + 1) % 3],
            self.faces[f0][(c0 + 2) % 3],
        );
        let l = self.faces[f1][c1];
        let new_length = self.flipped_length(h, t);
        // Old outer sides and where they end up: (old side, new side).
        let moves = [
            (3 * f1 + (c1 + 1) % 3, 3 * f0),     // a – l, opposite k in (k, a, l)
            (3 * f0 + (c0 + 2) % 3, 3 * f0 + 2), // k – a, opposite l
            (3 * f0 + (c0 + 1) % 3, 3 * f1),     // b – k, opposite l in (l, b, k)
            (3 * f1 + (c1 + 2) % 3, 3 * f1 + 2), // l – b, opposite k
        ];
        let relocate = |s: usize| {
            moves
                .iter()
                .find(|&&(old, _)| old == s)
                .map_or(s, |&(_, new)| new)
        };
        let outer = moves.map(|(old, new)| {
            let tw = self.twin[old];
            let tw = if tw == NO_TWIN {
                NO_TWIN
            } else {
                relocate(tw as usize) as u32
            };
            (new, self.lengths[face_of(old)][corner_of(old)], tw)
        });
        self.faces[f0] = [k, a, l];
        self.faces[f1] = [l, b, k];
        for (new, length, tw) in outer {
            self.lengths[face_of(new)][corner_of(new)] = length;
            self.twin[new] = tw;
            if tw != NO_TWIN {
                self.twin[tw as usize] = new as u32;
            }
        }
        let (d0, d1) = (3 * f0 + 1, 3 * f1 + 1);
        self.lengths[f0][1] = new_length;
        self.lengths[f1][1] = new_length;
        self.areas[f0] = triangle_area(self.lengths[f0]);
        self.areas[f1] = triangle_area(self.lengths[f1]);
        self.twin[d0] = d1 as u32;
        self.twin[d1] = d0 as u32;
    }

    /// Length of the other diagonal of the quad formed by the faces of sides `h` and `t`,
    /// from a planar layout: `a` at the origin, `b` at `(ℓ_ab, 0)`, `k` above, `l` below.
    fn flipped_length(&self, h: usize, t: usize) -> f64 {
        let apex = |s: usize| {
            let l = self.lengths[face_of(s)];
            let c = corner_of(s);
            // In face (apex, from, to): side opposite `to` joins apex–from.
            let (base, from_apex, to_apex) = (l[c], l[(c + 2) % 3], l[(c + 1) % 3]);
            let x = (base * base + from_apex * from_apex - to_apex * to_apex) / (2.0 * base);
            (x, 2.0 * self.areas[face_of(s)] / base)
        };
        let (xk, yk) = apex(h); // measured from a, the start of h
        let (xl, yl) = apex(t); // measured from b, the start of t
        let base = self.lengths[face_of(h)][corner_of(h)];
        (xk - (base - xl)).hypot(yk + yl)
    }

    /// Flips until every flippable edge is Delaunay; returns the number of flips.
    fn flip_to_delaunay(&mut self) -> Result<usize, LaplaceError> {
        let mut queued = vec![false; self.twin.len()];
        let mut queue = VecDeque::new();
        for h in 0..self.twin.len() {
            enqueue(h, &self.twin, &mut queued, &mut queue);
        }
        let limit = 100 * (queue.len() + 10);
        let mut flips = 0;
        while let Some(h) = queue.pop_front() {
            queued[h] = false;
            if !self.needs_flip(h) {
                continue;
            }
            if flips == limit {
                return Err(LaplaceError::Unsupported(format!(
                    "intrinsic Delaunay flipping did not terminate after {flips} flips \
                     (numerically degenerate input?)"
                )));
            }
            let (f0, f1) = (face_of(h), face_of(self.twin[h] as usize));
            self.flip(h);
            flips += 1;
            for s in [3 * f0, 3 * f0 + 2, 3 * f1, 3 * f1 + 2] {
                enqueue(s, &self.twin, &mut queued, &mut queue);
            }
        }
        Ok(flips)
    }
}

#[cfg(test)]
mod tests {
    use bfm_mesh::{Edges, IntrinsicMesh, TriMesh};

    use super::*;
    use crate::cotangent_stiffness;
    use crate::tests::{assert_laplacian, bumpy_sphere, dense, grid, mesh};

    /// The flip mesh of `m` with sides paired by their endpoints.
    fn paired(m: &IntrinsicMesh) -> FlipMesh {
        FlipMesh::new(m, pair_sides(m.n_vertices(), m.faces()))
    }

    fn flipped(m: &TriMesh) -> (FlipMesh, usize) {
        let mut t = paired(&m.intrinsic());
        let flips = t.flip_to_delaunay().unwrap();
        (t, flips)
    }

    fn total_area(m: &IntrinsicMesh) -> f64 {
        m.face_areas().iter().sum()
    }

    /// Twins are mutual, join the same vertices in opposite directions, with equal lengths.
    fn assert_consistent(t: &FlipMesh) {
        let from = |h: usize| t.faces[face_of(h)][(corner_of(h) + 1) % 3];
        let to = |h: usize| t.faces[face_of(h)][(corner_of(h) + 2) % 3];
        let length = |h: usize| t.lengths[face_of(h)][corner_of(h)];
        for h in 0..t.twin.len() {
            let s = t.twin[h];
            if s != NO_TWIN {
                let s = s as usize;
                assert_eq!(t.twin[s] as usize, h);
                assert_eq!((from(h), to(h)), (to(s), from(s)));
                assert_eq!(length(h), length(s));
            }
        }
    }

    fn curved_meshes() -> Vec<TriMesh> {
        vec![
            grid(10, 0.45, |_, _| 0.0),
            grid(10, 0.45, |x, y| 0.5 * (4.0 * x).sin() * (3.0 * y).cos()),
            bumpy_sphere(),
        ]
    }

    #[test]
    fn every_interior_edge_is_delaunay_after_flipping() {
        for m in curved_meshes() {
            let (t, flips) = flipped(&m);
            assert!(flips > 0);
            assert_consistent(&t);
            assert!((0..t.twin.len()).all(|h| !t.needs_flip(h)));
        }
    }

    #[test]
    fn weights_are_non_negative_and_area_is_unchanged() {
        for m in curved_meshes() {
            let before = m.intrinsic();
            let d = intrinsic_delaunay(&before).unwrap();
            assert!((total_area(&d.mesh) - total_area(&before)).abs() < 1e-12);
            let w = cotangent_stiffness(&d.mesh);
            assert_laplacian(&w);
            // Interior edges only: a boundary edge never flips and may face an obtuse angle.
            let scale = w.values().iter().fold(0.0f64, |a, v| a.max(v.abs()));
            let edges = Edges::new(d.mesh.faces());
            for k in (0..edges.len()).filter(|&k| edges.valence(k) == 2) {
                let [i, j] = edges.endpoints()[k].map(|x| x as usize);
                let v = w.get_entry(i, j).unwrap().into_value();
                assert!(v <= 1e-12 * scale, "W[{i},{j}] = {v}");
            }
            // The plain cotangent Laplacian of these meshes has negative weights.
            let plain = cotangent_stiffness(&before);
            assert!(plain.triplet_iter().any(|(i, j, v)| i != j && *v > 1e-6));
        }
    }

    #[test]
    fn already_delaunay_mesh_is_untouched() {
        // Every quad of a regular grid is cocircular: no flip within the tolerance.
        let m = grid(6, 0.0, |_, _| 0.0).intrinsic();
        let d = intrinsic_delaunay(&m).unwrap();
        assert_eq!(d.flips, 0);
        assert_eq!(d.mesh, m);
        assert_eq!(cotangent_stiffness(&d.mesh), cotangent_stiffness(&m));
    }

    /// A rhombus cut along its long diagonal becomes the rhombus cut along the short one.
    #[test]
    fn rhombus_flips_to_its_short_diagonal() {
        let v = [
            [-1.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 0.3, 0.0],
            [0.0, -0.3, 0.0],
        ];
        let long = mesh(&v, &[[0, 1, 2], [1, 0, 3]]);
        let short = mesh(&v, &[[2, 0, 3], [3, 1, 2]]);
        let d = intrinsic_delaunay(&long.intrinsic()).unwrap();
        assert_eq!(d.flips, 1);
        let new_edge: Vec<f64> = d.mesh.lengths().iter().map(|l| l[1]).collect();
        assert!(new_edge.iter().all(|l| (l - 0.6).abs() < 1e-15));
        let (a, b) = (
            dense(&cotangent_stiffness(&d.mesh)),
            dense(&cotangent_stiffness(&short.intrinsic())),
        );
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).abs() < 1e-12);
        }
    }

    #[test]
    fn boundary_edges_never_flip() {
        let m = grid(10, 0.45, |x, y| x * y);
        let before = m.intrinsic();
        let after = intrinsic_delaunay(&before).unwrap().mesh;
        let boundary = |im: &IntrinsicMesh| {
            let e = Edges::new(im.faces());
            let mut b: Vec<_> = (0..e.len())
                .filter(|&k| e.is_boundary(k))
                .map(|k| {
                    let (f, c) = e.faces_of(k)[0];
                    (
                        e.endpoints()[k],
                        im.lengths()[f as usize][c as usize].to_bits(),
                    )
                })
                .collect();
            b.sort();
            b
        };
        assert_eq!(boundary(&before), boundary(&after));
        assert_eq!(boundary(&before).len(), 40);
    }

    /// Three fans glued along the edge 0–1 (non-manifold): that edge is kept, the others
    /// are flipped as usual.
    #[test]
    fn non_manifold_edge_is_kept() {
        let m = mesh(
            &[
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [0.5, 0.1, 0.0],
                [0.5, -0.1, 0.1],
                [0.5, 0.0, -0.1],
                [0.5, 1.0, 0.0],
            ],
            &[[0, 1, 2], [1, 0, 3], [0, 1, 4], [2, 1, 5]],
        );
        let (t, _) = flipped(&m);
        assert_consistent(&t);
        assert!((0..t.twin.len()).all(|h| !t.needs_flip(h)));
        let d = intrinsic_delaunay(&m.intrinsic()).unwrap();
        let e = Edges::new(d.mesh.faces());
        let k = e.endpoints().iter().position(|&p| p == [0, 1]).unwrap();
        assert_eq!(e.valence(k), 3);
        assert_laplacian(&cotangent_stiffness(&d.mesh));
    }

    /// An edge whose two faces disagree in orientation is not paired, hence never flipped.
    #[test]
    fn inconsistent_orientation_is_not_paired() {
        let v = [
            [-1.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 0.3, 0.0],
            [0.0, -0.3, 0.0],
        ];
        let m = mesh(&v, &[[0, 1, 2], [0, 1, 3]]);
        let t = paired(&m.intrinsic());
        assert!(t.twin.iter().all(|&s| s == NO_TWIN));
        assert_eq!(intrinsic_delaunay(&m.intrinsic()).unwrap().flips, 0);
    }

    /// With the table that pairs sides by their endpoints, the glued flips are the usual
    /// ones.
    #[test]
    fn explicit_gluing_by_endpoints_is_the_usual_flip() {
        for m in curved_meshes() {
            let im = m.intrinsic();
            let twin = pair_sides(im.n_vertices(), im.faces());
            assert_eq!(
                intrinsic_delaunay_glued(&im, &twin).unwrap(),
                intrinsic_delaunay(&im).unwrap()
            );
        }
    }

    #[test]
    fn invalid_gluings_are_refused() {
        let v = [
            [-1.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 0.3, 0.0],
            [0.0, -0.3, 0.0],
        ];
        let im = mesh(&v, &[[0, 1, 2], [1, 0, 3]]).intrinsic();
        let good = pair_sides(im.n_vertices(), im.faces());
        assert_eq!(good[0], NO_TWIN);
        assert_eq!(good[2], 5);
        let problem = |twin: &[u32]| match intrinsic_delaunay_glued(&im, twin) {
            Err(LaplaceError::InvalidGluing { side, problem }) => (side, problem),
            other => panic!("{other:?}"),
        };
        assert_eq!(problem(&good[..5]).0, 5);
        let mut t = good.clone();
        t[0] = 9;
        assert_eq!(problem(&t), (0, "glued to a side that does not exist"));
        t[0] = 0;
        assert_eq!(problem(&t), (0, "glued to itself"));
        t[0] = 5;
        assert_eq!(problem(&t), (0, "glued to a side that is glued elsewhere"));
        let mut t = vec![NO_TWIN; 6];
        (t[1], t[5]) = (5, 1); // 2 → 0 and 1 → 0
        assert!(problem(&t).1.contains("opposite direction"));
        let lengths = vec![im.lengths()[0], [0.6, 1.1, 0.9]];
        let other = IntrinsicMesh::new(4, im.faces().to_vec(), lengths).unwrap();
        assert!(matches!(
            intrinsic_delaunay_glued(&other, &good),
            Err(LaplaceError::InvalidGluing { side: 2, problem }) if problem.contains("length")
        ));
    }
}
