//! Fast marching on triangle meshes (Kimmel & Sethian 1998) from intrinsic edge lengths,
//! with obtuse corners split by unfolding.

use bfm_mesh::{Edges, IntrinsicMesh, TriMesh};

use crate::error::GeodesicError;
use crate::front::FrontWorkspace;
use crate::layout::{cross, dot, layout_triangle, norm, sub, P2};
use crate::solver::{check_index_range, check_output, DistanceSolver};
use crate::source::Source;
use crate::unfold::split_vertex;

/// The two-neighbour update of a vertex from two accepted vertices of a triangle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum UpdateRule {
    /// Kimmel–Sethian: the distance is locally linear in the triangle (a planar wavefront)
    /// with unit gradient; first-order accurate.
    PlanarFront,
    /// The two known distances locate a virtual point source in the unfolded plane (a
    /// circular wavefront, as in Novotni & Klein 2002); exact for point sources on flat
    /// meshes, and markedly more accurate near sources on curved ones.
    #[default]
    PointSource,
}

/// Options of [`FastMarching`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FastMarchingOptions {
    /// The triangle update.
    pub update: UpdateRule,
    /// Split obtuse corners by unfolding (Kimmel–Sethian); when off, obtuse triangles are
    /// updated like the others.
    pub unfold_obtuse: bool,
}

impl Default for FastMarchingOptions {
    fn default() -> Self {
        Self {
            update: UpdateRule::default(),
            unfold_obtuse: true,
        }
    }
}

/// Counts of obtuse corners met while building a [`FastMarching`] solver.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct UnfoldStats {
    /// Obtuse corners of non-degenerate faces.
    pub obtuse: usize,
    /// Those split by a vertex found by unfolding (the others keep their own triangle).
    pub unfolded: usize,
}

/// One update stencil seen from a supporting vertex `s`: when `s` is accepted, `target` gets
/// the edge update `d(s) + len` and, if `other` is accepted too, the two-neighbour update in
/// the frame where `s` is the origin, `other` is `(c, 0)` and `target` is `(cx, cy)`,
/// `cy > 0` (`cy = 0` marks a degenerate triangle: edge update only).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Stencil {
    target: u32,
    other: u32,
    c: f64,
    cx: f64,
    cy: f64,
    len: f64,
}

/// Fast marching distance solver (see the crate docs for the algorithm).
///
/// Precomputes, for every vertex, the update stencils it supports (CSR), so a solve does no
/// allocation and touches only the workspace and the output.
#[derive(Debug, Clone)]
pub struct FastMarching {
    mesh: IntrinsicMesh,
    options: FastMarchingOptions,
    offsets: Vec<u32>,
    stencils: Vec<Stencil>,
    stats: UnfoldStats,
}

impl FastMarching {
    /// A solver with default options for the intrinsic mesh `mesh`.
    pub fn new(mesh: &IntrinsicMesh) -> Result<Self, GeodesicError> {
        Self::with_options(mesh, FastMarchingOptions::default())
    }

    /// A solver with default options for the edge lengths of `mesh`.
    pub fn from_mesh(mesh: &TriMesh) -> Result<Self, GeodesicError> {
        Self::new(&mesh.intrinsic())
    }

    /// A solver with the given options.
    pub fn with_options(
        mesh: &IntrinsicMesh,
        options: FastMarchingOptions,
    ) -> Result<Self, GeodesicError> {
        check_index_range("fast marching", mesh)?;
        let (by_support, stats) = build_stencils(mesh, options.unfold_obtuse);
        let (offsets, stencils) = group_by_support(mesh.n_vertices(), by_support);
        Ok(Self {
            mesh: mesh.clone(),
            options,
            offsets,
            stencils,
            stats,
        })
    }

    /// The options the solver was built with.
    pub fn options(&self) -> FastMarchingOptions {
        self.options
    }

    /// How many obtuse corners the mesh has and how many were split by unfolding.
    pub fn unfold_stats(&self) -> UnfoldStats {
        self.stats
    }
}

impl DistanceSolver for FastMarching {
    type Workspace = FrontWorkspace;

    fn name(&self) -> &'static str {
        "fmm"
    }

    fn n_vertices(&self) -> usize {
        self.mesh.n_vertices()
    }

    fn workspace(&self) -> FrontWorkspace {
        FrontWorkspace::new(self.n_vertices())
    }

    fn solve_into(
        &self,
        front: &mut FrontWorkspace,
        sources: &[Source],
        dist: &mut [f64],
    ) -> Result<(), GeodesicError> {
        check_output(dist, self.n_vertices())?;
        front.start(&self.mesh, sources, dist)?;
        let rule = self.options.update;
        // label correction suits the point-source update, whose values are exact distances
        // to a reconstructed source; the planar front keeps Kimmel–Sethian's label setting
        let correct = rule == UpdateRule::PointSource;
        while let Some((s, ds)) = front.pop(dist) {
            let range = self.offsets[s as usize] as usize..self.offsets[s as usize + 1] as usize;
            let origin = front.origin(s);
            for st in &self.stencils[range] {
                let target_accepted = front.is_accepted(st.target);
                let mut d = ds + st.len;
                // two supports reached from different sources locate no single source
                if st.cy > 0.0 && front.is_accepted(st.other) && front.origin(st.other) == origin {
                    if let Some(t) = two_point(rule, ds, dist[st.other as usize], st) {
                        d = d.min(t);
                    }
                }
                if !target_accepted {
                    front.relax(dist, st.target, d, origin);
                } else if correct && d < dist[st.target as usize] * (1.0 - REOPEN_TOLERANCE) {
                    // accepted too early (its upwind triangle was not complete yet)
                    front.reopen(dist, st.target, d, origin);
                }
            }
        }
        Ok(())
    }
}

/// Relative improvement above which an accepted vertex is reopened.
const REOPEN_TOLERANCE: f64 = 1e-9;

/// Relative tolerance below zero on the squared height of the virtual source, which rounding
/// makes slightly negative when the source lies on the line through the two supports.
const SOURCE_ON_EDGE_TOLERANCE: f64 = 1e-10;

/// The two-neighbour update of `st.target` from its supporting vertex (distance `ds`, at the
/// origin) and `st.other` (distance `dother`, at `(c, 0)`); `None` when the characteristic
/// through the target does not cross the segment between them (the edge updates apply).
#[inline]
fn two_point(rule: UpdateRule, ds: f64, dother: f64, st: &Stencil) -> Option<f64> {
    let c = st.c;
    match rule {
        UpdateRule::PlanarFront => {
            let nx = (dother - ds) / c;
            let ny2 = 1.0 - nx * nx;
            if ny2.is_nan() || ny2 <= 0.0 {
                return None;
            }
            let ny = ny2.sqrt();
            let foot = st.cx - st.cy * nx / ny;
            (0.0..=c)
                .contains(&foot)
                .then_some(ds + nx * st.cx + ny * st.cy)
        }
        UpdateRule::PointSource => {
            let sx = 0.5 * ((ds * ds - dother * dother) / c + c);
            let sy2 = ds * ds - sx * sx;
            // a source on the line through both supports gives sy2 ≈ 0 up to rounding
            if sy2.is_nan() || sy2 < -SOURCE_ON_EDGE_TOLERANCE * ds * ds {
                return None;
            }
            let sy = -sy2.max(0.0).sqrt();
            let t = -sy / (st.cy - sy);
            let foot = sx + t * (st.cx - sx);
            (0.0..=c)
                .contains(&foot)
                .then(|| (st.cx - sx).hypot(st.cy - sy))
        }
    }
}

/// Cosine below which a corner counts as obtuse: right angles stay non-obtuse despite
/// rounding in the layout.
const RIGHT_ANGLE_TOLERANCE: f64 = 1e-9;

/// Every stencil of the mesh, paired with its supporting vertex.
fn build_stencils(mesh: &IntrinsicMesh, unfold: bool) -> (Vec<(u32, Stencil)>, UnfoldStats) {
    let edges = Edges::new(mesh.faces());
    let mut out = Vec::with_capacity(mesh.faces().len() * 6);
    let mut stats = UnfoldStats::default();
    for (f, (face, &l)) in mesh.faces().iter().zip(mesh.lengths()).enumerate() {
        let Some(p) = layout_triangle(l) else {
            for t in 0..3 {
                for (k, o) in [(1, 2), (2, 1)] {
                    let (s, other) = (face[(t + k) % 3], face[(t + o) % 3]);
                    // the edge from s to t is opposite the third corner
                    let len = l[(t + o) % 3];
                    out.push((s, degenerate_stencil(face[t], other, len)));
                }
            }
            continue;
        };
        for t in 0..3 {
            let (u, v) = ((t + 1) % 3, (t + 2) % 3);
            let (eu, ev) = (sub(p[u], p[t]), sub(p[v], p[t]));
            // right angles (cos = 0 up to rounding) are not obtuse
            let obtuse = dot(eu, ev) < -RIGHT_ANGLE_TOLERANCE * norm(eu) * norm(ev);
            stats.obtuse += obtuse as usize;
            let split = if obtuse && unfold {
                split_vertex(mesh, &edges, f, t, &p)
            } else {
                None
            };
            let target = (face[t], p[t]);
            // the face's own stencil stays: a source inside the unfolded strip reaches the
            // target through the edge u–v without crossing either virtual edge
            push_pair(&mut out, target, (face[u], p[u]), (face[v], p[v]));
            if let Some(x) = split {
                stats.unfolded += 1;
                push_pair(&mut out, target, (face[u], p[u]), x);
                push_pair(&mut out, target, x, (face[v], p[v]));
            }
        }
    }
    (out, stats)
}

fn degenerate_stencil(target: u32, other: u32, len: f64) -> Stencil {
    Stencil {
        target,
        other,
        c: 0.0,
        cx: 0.0,
        cy: 0.0,
        len,
    }
}

/// The stencil `target ← (a, b)` seen from `a` and from `b`.
fn push_pair(out: &mut Vec<(u32, Stencil)>, target: (u32, P2), a: (u32, P2), b: (u32, P2)) {
    out.push((a.0, stencil_from(target, a, b)));
    out.push((b.0, stencil_from(target, b, a)));
}

/// The stencil `target ← (s, other)` in the frame of the supporting vertex `s`.
fn stencil_from(target: (u32, P2), s: (u32, P2), other: (u32, P2)) -> Stencil {
    let axis = sub(other.1, s.1);
    let c = norm(axis);
    let rel = sub(target.1, s.1);
    let len = norm(rel);
    if c.is_nan() || c <= 0.0 {
        return degenerate_stencil(target.0, other.0, len);
    }
    let e = [axis[0] / c, axis[1] / c];
    Stencil {
        target: target.0,
        other: other.0,
        c,
        cx: dot(rel, e),
        cy: cross(e, rel).abs(),
        len,
    }
}

/// Sorts stencils into CSR rows by supporting vertex (counting sort, stable).
fn group_by_support(n: usize, by_support: Vec<(u32, Stencil)>) -> (Vec<u32>, Vec<Stencil>) {
    let mut offsets = vec![0u32; n + 1];
    for (s, _) in &by_support {
        offsets[*s as usize + 1] += 1;
    }
    for i in 0..n {
        offsets[i + 1] += offsets[i];
    }
    let mut next = offsets.clone();
    let mut stencils = vec![degenerate_stencil(0, 0, 0.0); by_support.len()];
    for (s, st) in by_support {
        stencils[next[s as usize] as usize] = st;
        next[s as usize] += 1;
    }
    (offsets, stencils)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stencil(cx: f64, cy: f64) -> Stencil {
        Stencil {
            target: 2,
            other: 1,
            c: 1.0,
            cx,
            cy,
            len: cx.hypot(cy),
        }
    }

    #[test]
    fn point_source_update_is_exact_for_a_point_source() {
        // source at (0.3, -0.8); supports at (0,0) and (1,0), target at (0.4, 0.9)
        let src = [0.3, -0.8];
        let d = |p: P2| norm(sub(p, src));
        let st = stencil(0.4, 0.9);
        let got = two_point(UpdateRule::PointSource, d([0.0, 0.0]), d([1.0, 0.0]), &st);
        assert!((got.unwrap() - d([0.4, 0.9])).abs() < 1e-12);
        // the characteristic misses the segment: no two-point update
        let far = stencil(3.0, 0.5);
        assert!(two_point(UpdateRule::PointSource, d([0.0, 0.0]), d([1.0, 0.0]), &far).is_none());
    }

    #[test]
    fn planar_update_is_exact_for_a_plane_wave() {
        let dir = [0.6, 0.8];
        let d = |p: P2| 2.0 + dot(p, dir);
        let st = stencil(0.7, 0.5);
        let got = two_point(UpdateRule::PlanarFront, d([0.0, 0.0]), d([1.0, 0.0]), &st);
        assert!((got.unwrap() - d([0.7, 0.5])).abs() < 1e-12);
        // |d(b) − d(a)| > |ab|: no planar front fits
        assert!(two_point(UpdateRule::PlanarFront, 0.0, 1.5, &st).is_none());
    }

    /// A regular fan of `k` triangles around a centre vertex 0.
    fn fan(k: usize) -> IntrinsicMesh {
        let side = 2.0 * (std::f64::consts::PI / k as f64).sin();
        let faces = (0..k)
            .map(|i| [0, 1 + i as u32, 1 + ((i + 1) % k) as u32])
            .collect();
        IntrinsicMesh::new(k + 1, faces, vec![[side, 1.0, 1.0]; k]).unwrap()
    }

    #[test]
    fn fan_distances() {
        let m = fan(6);
        let fmm = FastMarching::new(&m).unwrap();
        let d = fmm.distances(&[Source::vertex(0)]).unwrap();
        for x in &d[1..] {
            assert!((x - 1.0).abs() < 1e-12);
        }
        // from a rim vertex, the opposite rim vertex is 2 away (through the centre)
        let d = fmm.distances(&[Source::vertex(1)]).unwrap();
        assert!((d[4] - 2.0).abs() < 1e-9, "{}", d[4]);
        assert!((d[2] - 1.0).abs() < 1e-12 && (d[3] - 3f64.sqrt()).abs() < 1e-9);
    }

    #[test]
    fn unreachable_vertices_are_infinite_and_bad_output_is_rejected() {
        let mut faces = fan(6).faces().to_vec();
        let mut lengths = fan(6).lengths().to_vec();
        faces.push([7, 8, 9]);
        lengths.push([1.0; 3]);
        let m = IntrinsicMesh::new(10, faces, lengths).unwrap();
        let fmm = FastMarching::new(&m).unwrap();
        let d = fmm.distances(&[Source::vertex(0)]).unwrap();
        assert!(d[7..].iter().all(|x| x.is_infinite()));
        let mut short = vec![0.0; 3];
        assert!(matches!(
            fmm.solve_into(&mut fmm.workspace(), &[Source::vertex(0)], &mut short),
            Err(GeodesicError::OutputSize { .. })
        ));
    }
}
