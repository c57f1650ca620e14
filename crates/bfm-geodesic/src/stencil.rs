//! The precomputed update stencils of fast marching, grouped for the solve.
//!
//! For each corner `T` of a face `T U V` the stencil `T ← (U, V)` is seen from each of its
//! two supports; obtuse corners get the two extra stencils of their unfolding split. Seen
//! from support `s` with other support `o`, a stencil is an *update edge* `(s, o)` and a
//! *target* `T` laid out in the edge's frame (`s` at the origin, `o` at `(c, 0)`, `T` at
//! `(cx, cy)`, `cy > 0`).
//!
//! Stencils are stored by support (CSR rows, so a solve reads one contiguous run per
//! accepted vertex) and, within a row, grouped by update edge: the targets across the same
//! edge (typically the third corners of its two faces) share one fitted wavefront. Rows are
//! cut into *windows* of at most [`MAX_EDGES`] edges and [`MAX_TARGETS`] targets, so that a
//! solve keeps a window's wavefronts and candidates in fixed-size arrays on the stack.

use bfm_mesh::{Edges, IntrinsicMesh};

use crate::layout::{cross, dot, layout_triangle, norm, sub, P2};
use crate::unfold::split_vertex;

/// Cosine below which a corner counts as obtuse: right angles stay non-obtuse despite
/// rounding in the layout.
const RIGHT_ANGLE_TOLERANCE: f64 = 1e-9;

/// Most update edges in one window.
pub(crate) const MAX_EDGES: usize = 32;

/// Most targets in one window.
pub(crate) const MAX_TARGETS: usize = 64;

/// A target of an update edge, in the edge's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Target {
    /// Coordinate of the target along the edge.
    pub(crate) cx: f64,
    /// Height of the target above the edge; `0` marks a degenerate triangle (edge update
    /// only).
    pub(crate) cy: f64,
    /// Distance from the support to the target (the edge update).
    pub(crate) len: f64,
    /// The target vertex.
    pub(crate) vertex: u32,
    /// Index of the target's update edge within its window (below [`MAX_EDGES`]).
    pub(crate) edge: u32,
}

/// An update edge `(s, o)` seen from its support `s`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct UpdateEdge {
    /// Length `|s o|`; `0` for a degenerate edge (no two-point update).
    pub(crate) c: f64,
    /// The other support `o`.
    pub(crate) other: u32,
    /// Index of the edge's first target; its targets end where the next edge's begin.
    first: u32,
}

/// Counts of obtuse corners met while building the stencils.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct UnfoldStats {
    /// Obtuse corners of non-degenerate faces.
    pub obtuse: usize,
    /// Those split by a vertex found by unfolding (the others keep their own triangle).
    pub unfolded: usize,
}

/// All stencils of a mesh: rows by support, cut into windows of update edges with their
/// targets.
#[derive(Debug, Clone)]
pub(crate) struct StencilTable {
    /// `windows[rows[s]..rows[s + 1]]` are the windows of support `s`.
    rows: Vec<u32>,
    /// First update edge of each window, plus a sentinel (the number of edges).
    windows: Vec<u32>,
    /// Update edges in row order, plus a sentinel whose `first` is the number of targets.
    edges: Vec<UpdateEdge>,
    targets: Vec<Target>,
    stats: UnfoldStats,
}

impl StencilTable {
    /// The stencils of `mesh`, with obtuse corners split by unfolding if `unfold`.
    pub(crate) fn new(mesh: &IntrinsicMesh, unfold: bool) -> Self {
        let (mut all, stats) = collect(mesh, unfold);
        // by support, other support and edge length (the frame of an update edge: a split
        // vertex is also a neighbour, and must be at the same distance to share the frame);
        // stable, so the order within an edge is the mesh's
        all.sort_by(|a, b| {
            (a.support, a.other)
                .cmp(&(b.support, b.other))
                .then(a.c.total_cmp(&b.c))
        });
        let n = mesh.n_vertices();
        let mut rows = vec![0u32; n + 1];
        let mut windows = Vec::new();
        let mut edges: Vec<UpdateEdge> = Vec::new();
        let mut targets = Vec::with_capacity(all.len());
        // the support of the open window, and where its edges and targets start
        let mut open: Option<(u32, usize, usize)> = None;
        for run in edge_runs(&all) {
            let support = run[0].support;
            let full = |&(s, e0, t0): &(u32, usize, usize)| {
                s != support
                    || edges.len() - e0 == MAX_EDGES
                    || targets.len() - t0 + run.len() > MAX_TARGETS
            };
            let need_window = match &open {
                None => true,
                Some(window) => full(window),
            };
            if need_window {
                open = Some((support, edges.len(), targets.len()));
                windows.push(edges.len() as u32);
                rows[support as usize + 1] += 1;
            }
            let local = edges.len() - open.expect("a window is open").1;
            edges.push(UpdateEdge {
                c: run[0].c,
                other: run[0].other,
                first: targets.len() as u32,
            });
            targets.extend(run.iter().map(|r| Target {
                cx: r.cx,
                cy: r.cy,
                len: r.len,
                vertex: r.vertex,
                edge: local as u32,
            }));
        }
        for i in 0..n {
            rows[i + 1] += rows[i];
        }
        windows.push(edges.len() as u32);
        edges.push(UpdateEdge {
            c: 0.0,
            other: 0,
            first: targets.len() as u32,
        });
        Self {
            rows,
            windows,
            edges,
            targets,
            stats,
        }
    }

    /// The windows of support `s`: update edges and the targets across them.
    #[inline]
    pub(crate) fn windows(&self, s: u32) -> impl Iterator<Item = (&[UpdateEdge], &[Target])> + '_ {
        let range = self.rows[s as usize] as usize..self.rows[s as usize + 1] as usize;
        self.windows[range.start..range.end + 1]
            .windows(2)
            .map(|w| {
                let (e0, e1) = (w[0] as usize, w[1] as usize);
                let targets = self.edges[e0].first as usize..self.edges[e1].first as usize;
                (&self.edges[e0..e1], &self.targets[targets])
            })
    }

    /// How many obtuse corners were met and split.
    pub(crate) fn stats(&self) -> UnfoldStats {
        self.stats
    }
}

/// One stencil before grouping.
#[derive(Debug, Clone, Copy)]
struct Raw {
    support: u32,
    other: u32,
    vertex: u32,
    c: f64,
    cx: f64,
    cy: f64,
    len: f64,
}

/// Relative difference below which two stencils' edge lengths are the same edge (the two
/// faces of an edge lay it out with rounding differences).
const SAME_EDGE_TOLERANCE: f64 = 1e-12;

/// Runs of sorted stencils that share one update edge — support, other support and length
/// — each at most [`MAX_TARGETS`] long.
fn edge_runs(all: &[Raw]) -> impl Iterator<Item = &[Raw]> + '_ {
    let mut rest = all;
    std::iter::from_fn(move || {
        let first = rest.first()?;
        let same_edge = |r: &&Raw| {
            (r.support, r.other) == (first.support, first.other)
                && (r.c - first.c).abs() <= SAME_EDGE_TOLERANCE * first.c
        };
        let len = rest.iter().take(MAX_TARGETS).take_while(same_edge).count();
        let (run, tail) = rest.split_at(len);
        rest = tail;
        Some(run)
    })
}

/// Every stencil of the mesh.
fn collect(mesh: &IntrinsicMesh, unfold: bool) -> (Vec<Raw>, UnfoldStats) {
    let edges = Edges::new(mesh.faces());
    let mut out = Vec::with_capacity(mesh.faces().len() * 6);
    let mut stats = UnfoldStats::default();
    for (f, (face, &l)) in mesh.faces().iter().zip(mesh.lengths()).enumerate() {
        let Some(p) = layout_triangle(l) else {
            for t in 0..3 {
                for (k, o) in [(1, 2), (2, 1)] {
                    let (s, other) = (face[(t + k) % 3], face[(t + o) % 3]);
                    // the edge from s to t is opposite the third corner
                    out.push(degenerate(s, other, face[t], l[(t + o) % 3]));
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
            // the face's own stencil stays: a source inside the unfolded face reaches the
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

/// A stencil that only carries the edge update `support → target` of length `len`.
fn degenerate(support: u32, other: u32, target: u32, len: f64) -> Raw {
    Raw {
        support,
        other,
        vertex: target,
        c: 0.0,
        cx: 0.0,
        cy: 0.0,
        len,
    }
}

/// The stencil `target ← (a, b)` seen from `a` and from `b`.
fn push_pair(out: &mut Vec<Raw>, target: (u32, P2), a: (u32, P2), b: (u32, P2)) {
    out.push(seen_from(target, a, b));
    out.push(seen_from(target, b, a));
}

/// The stencil `target ← (s, other)` in the frame of the support `s`.
fn seen_from(target: (u32, P2), s: (u32, P2), other: (u32, P2)) -> Raw {
    let axis = sub(other.1, s.1);
    let c = norm(axis);
    let rel = sub(target.1, s.1);
    let len = norm(rel);
    if c.is_nan() || c <= 0.0 {
        return degenerate(s.0, other.0, target.0, len);
    }
    let e = [axis[0] / c, axis[1] / c];
    Raw {
        support: s.0,
        other: other.0,
        vertex: target.0,
        c,
        cx: dot(rel, e),
        cy: cross(e, rel).abs(),
        len,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> IntrinsicMesh {
        // unit square 0-1-2-3 split along 0–2
        IntrinsicMesh::new(
            4,
            vec![[0, 1, 2], [0, 2, 3]],
            vec![[1.0, 2f64.sqrt(), 1.0], [1.0, 1.0, 2f64.sqrt()]],
        )
        .unwrap()
    }

    #[test]
    fn rows_group_targets_by_edge() {
        let table = StencilTable::new(&square(), true);
        // from 0, the edge (0, 2) has targets 1 and 3
        let row: Vec<(u32, Vec<(u32, u32)>)> = table
            .windows(0)
            .flat_map(|(edges, targets)| {
                edges.iter().enumerate().map(move |(k, e)| {
                    let ts = targets.iter().filter(|t| t.edge as usize == k);
                    (e.other, ts.map(|t| (t.vertex, t.edge)).collect())
                })
            })
            .collect();
        assert_eq!(
            row,
            vec![
                (1, vec![(2, 0)]),
                (2, vec![(1, 1), (3, 1)]),
                (3, vec![(2, 2)])
            ]
        );
        for (edges, targets) in table.windows(0) {
            assert!(edges.iter().all(|e| e.c > 0.0));
            for t in targets {
                assert!(t.cy > 0.0 && (t.cx.hypot(t.cy) - t.len).abs() < 1e-12);
            }
        }
        assert_eq!(table.stats(), UnfoldStats::default());
        let total: usize = (0..4)
            .flat_map(|s| table.windows(s).map(|(_, t)| t.len()))
            .sum();
        assert_eq!(total, 12); // 2 faces × 3 corners × 2 supports
    }

    #[test]
    fn long_rows_are_cut_into_windows() {
        // a fan of 40 triangles around vertex 0: 80 stencils supported by 0 over 40 edges
        let k = 40;
        let side = 2.0 * (std::f64::consts::PI / k as f64).sin();
        let faces = (0..k)
            .map(|i| [0, 1 + i as u32, 1 + ((i + 1) % k) as u32])
            .collect();
        let fan = IntrinsicMesh::new(k + 1, faces, vec![[side, 1.0, 1.0]; k]).unwrap();
        let table = StencilTable::new(&fan, true);
        let windows: Vec<(usize, usize)> =
            table.windows(0).map(|(e, t)| (e.len(), t.len())).collect();
        assert!(windows.len() > 1);
        assert!(windows
            .iter()
            .all(|&(e, t)| e <= MAX_EDGES && t <= MAX_TARGETS));
        assert_eq!(windows.iter().map(|w| w.1).sum::<usize>(), 2 * k);
        for (edges, targets) in table.windows(0) {
            assert!(targets.iter().all(|t| (t.edge as usize) < edges.len()));
        }
    }
}
