//! 0-dimensional persistence of the superlevel sets of a vertex function (union-find,
//! elder rule).
//!
//! Vertices are added in decreasing order of `f` (ties: smaller index first, so the order
//! is total and the result deterministic). A vertex with no processed neighbour is a local
//! maximum and starts a component, *born* at its value. A vertex joining several
//! components merges them; every component except the one with the highest birth dies
//! there, at the vertex's value (its *saddle*). Persistence = birth − death.
//!
//! Components that never die (one per connected component of the graph — the *essential*
//! classes, including the global maximum) are given the death value of their component's
//! minimum, so their persistence is the range of `f` over the component: finite, and at
//! least as large as that of any maximum of the same component. Maxima with zero
//! persistence (plateau artefacts of ties) are not reported.

use bfm_mesh::UnionFind;

use crate::error::{check_finite, DescriptorError};
use crate::graph::VertexGraph;

/// One maximum of the function and its lifetime in the superlevel-set filtration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PersistencePair {
    /// The local maximum (the vertex that created the component).
    pub vertex: usize,
    /// `f` at the maximum.
    pub birth: f64,
    /// `f` at the saddle where the component merged into an older one, or at the
    /// component's minimum for an essential class.
    pub death: f64,
    /// The vertex where the component died; `None` for an essential class.
    pub saddle: Option<usize>,
}

impl PersistencePair {
    /// `birth − death` (≥ 0).
    pub fn persistence(&self) -> f64 {
        self.birth - self.death
    }

    /// Whether the component never merged (it is the oldest of its connected component).
    pub fn is_essential(&self) -> bool {
        self.saddle.is_none()
    }
}

/// The persistence pairs of the maxima of `f` on `graph`, most persistent first (ties:
/// higher birth first, then smaller vertex index).
pub fn superlevel_persistence(
    graph: &VertexGraph,
    f: &[f64],
) -> Result<Vec<PersistencePair>, DescriptorError> {
    let n = graph.n_vertices();
    if f.len() != n {
        return Err(DescriptorError::DimensionMismatch(format!(
            "the field has {} values, the graph {n} vertices",
            f.len()
        )));
    }
    check_finite(f, "the persistence field")?;
    let order = descending_order(f);
    let mut rank = vec![0usize; n];
    for (r, &v) in order.iter().enumerate() {
        rank[v] = r;
    }
    let mut sets = UnionFind::new(n);
    // For each root: the maximum that created its component, and its lowest vertex so far.
    let mut peak = vec![usize::MAX; n];
    let mut lowest = vec![usize::MAX; n];
    let mut added = vec![false; n];
    let mut pairs = Vec::new();
    let mut roots: Vec<usize> = Vec::new();
    for &v in &order {
        added[v] = true;
        roots.clear();
        for &w in graph.neighbors(v) {
            if added[w as usize] {
                let r = sets.find(w).0 as usize;
                if !roots.contains(&r) {
                    roots.push(r);
                }
            }
        }
        let Some(&oldest) = roots.iter().min_by_key(|&&r| rank[peak[r]]) else {
            peak[v] = v;
            lowest[v] = v;
            continue;
        };
        let survivor_peak = peak[oldest];
        for &r in &roots {
            if r != oldest && f[peak[r]] > f[v] {
                pairs.push(PersistencePair {
                    vertex: peak[r],
                    birth: f[peak[r]],
                    death: f[v],
                    saddle: Some(v),
                });
            }
        }
        sets.union(oldest as u32, v as u32, false);
        for &r in &roots {
            sets.union(v as u32, r as u32, false);
        }
        let root = sets.find(v as u32).0 as usize;
        peak[root] = survivor_peak;
        lowest[root] = v;
    }
    for v in 0..n {
        if sets.find(v as u32).0 as usize == v {
            let (p, low) = (peak[v], lowest[v]);
            pairs.push(PersistencePair {
                vertex: p,
                birth: f[p],
                death: f[low],
                saddle: None,
            });
        }
    }
    pairs.retain(|p| p.persistence() > 0.0 || p.is_essential());
    pairs.sort_by(|a, b| {
        b.persistence()
            .total_cmp(&a.persistence())
            .then(b.birth.total_cmp(&a.birth))
            .then(a.vertex.cmp(&b.vertex))
    });
    Ok(pairs)
}

/// Vertex indices by decreasing value, ties by increasing index.
pub(crate) fn descending_order(f: &[f64]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..f.len()).collect();
    order.sort_by(|&a, &b| f[b].total_cmp(&f[a]).then(a.cmp(&b)));
    order
}

#[cfg(test)]
mod tests {
    use super::*;

    fn path(n: usize) -> VertexGraph {
        let edges: Vec<[u32; 2]> = (1..n as u32).map(|i| [i - 1, i]).collect();
        VertexGraph::from_edges(n, &edges).unwrap()
    }

    #[test]
    fn path_with_three_peaks() {
        // peaks 5 (v1), 3 (v3), 4 (v5); valleys 1 (v2), 2 (v4); ends 0 and 0.5
        let f = [0.0, 5.0, 1.0, 3.0, 2.0, 4.0, 0.5];
        let pairs = superlevel_persistence(&path(7), &f).unwrap();
        assert_eq!(pairs.len(), 3);
        // essential: born 5, dies at the minimum 0
        assert_eq!(pairs[0].vertex, 1);
        assert_eq!(
            (pairs[0].birth, pairs[0].death, pairs[0].saddle),
            (5.0, 0.0, None)
        );
        // v5 (4) meets v3 (3) at v4 (2): v3 dies there with persistence 1 ...
        // ... and v5's component (older) meets v1's at v2 (1): persistence 3.
        assert_eq!(pairs[1].vertex, 5);
        assert_eq!((pairs[1].death, pairs[1].saddle), (1.0, Some(2)));
        assert_eq!(pairs[1].persistence(), 3.0);
        assert_eq!(pairs[2].vertex, 3);
        assert_eq!((pairs[2].death, pairs[2].saddle), (2.0, Some(4)));
        assert_eq!(pairs[2].persistence(), 1.0);
    }

    #[test]
    fn star_merges_three_components_at_once() {
        // centre 0 (value 0) joined to three leaves-with-tails: 1–4 (9, 1), 2–5 (7, 2), 3–6 (8, 3)
        let edges = [[0, 4], [0, 5], [0, 6], [4, 1], [5, 2], [6, 3]];
        let g = VertexGraph::from_edges(7, &edges).unwrap();
        let f = [0.0, 9.0, 7.0, 8.0, 1.0, 2.0, 3.0];
        let pairs = superlevel_persistence(&g, &f).unwrap();
        let summary: Vec<(usize, f64, f64)> =
            pairs.iter().map(|p| (p.vertex, p.birth, p.death)).collect();
        assert_eq!(summary, vec![(1, 9.0, 0.0), (3, 8.0, 0.0), (2, 7.0, 0.0)]);
        assert!(pairs[0].is_essential());
        assert_eq!(pairs[1].saddle, Some(0));
    }

    #[test]
    fn components_plateaus_and_errors() {
        // two components: {0,1,2} with values 1,2,1 and {3,4} with a plateau 5,5
        let g = VertexGraph::from_edges(5, &[[0, 1], [1, 2], [3, 4]]).unwrap();
        let f = [1.0, 2.0, 1.0, 5.0, 5.0];
        let pairs = superlevel_persistence(&g, &f).unwrap();
        // the plateau gives one essential class of persistence 0, the other class 1
        assert_eq!(pairs.len(), 2);
        assert_eq!((pairs[0].vertex, pairs[0].persistence()), (1, 1.0));
        assert_eq!((pairs[1].vertex, pairs[1].persistence()), (3, 0.0));
        assert!(pairs.iter().all(|p| p.is_essential()));
        assert!(superlevel_persistence(&g, &f[..4]).is_err());
        assert!(superlevel_persistence(&g, &[f64::NAN; 5]).is_err());
    }
}
