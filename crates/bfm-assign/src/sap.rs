//! Square linear assignment on a sparse graph by shortest augmenting paths with dual
//! potentials: Dijkstra on reduced costs with a binary heap (the sparse form of the
//! Jonker–Volgenant / Crouse 2016 method), warm-startable, so that edges can be added
//! between solves.
//!
//! Invariants between calls (the dual feasibility and complementary slackness that make a
//! complete matching optimal on the graph): every *matched* row `i` has
//! `c_ij − u_i − v_j ≥ 0` on all its edges and `= 0` on its matched edge. A free row's
//! potential is unconstrained: its edges are the search's first labels, which may be
//! negative, and every edge met after them belongs to a matched row.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// Marks a free row or column.
const NONE: u32 = u32::MAX;

/// A row's search reached no free column: the rows it visited (all their columns are
/// matched among themselves) need more edges.
#[derive(Debug)]
pub(crate) struct Stuck {
    /// The rows the failed search visited, the starting row first.
    pub(crate) rows: Vec<usize>,
}

/// An `n × n` assignment problem on a growing set of edges, with its current matching and
/// dual potentials.
#[derive(Debug)]
pub(crate) struct SparseAssignment {
    /// Each row's edges: column and cost.
    edges: Vec<Vec<(u32, f64)>>,
    /// The total number of edges.
    edge_count: usize,
    /// Row potentials.
    pub(crate) u: Vec<f64>,
    /// Column potentials.
    pub(crate) v: Vec<f64>,
    col_of_row: Vec<u32>,
    row_of_col: Vec<u32>,
    // Search scratch, reset through the lists of what a search touched.
    shortest: Vec<f64>,
    path: Vec<u32>,
    done: Vec<bool>,
    labelled: Vec<u32>,
    scanned_cols: Vec<u32>,
    scanned_rows: Vec<u32>,
    heap: BinaryHeap<Label>,
}

/// A column's tentative distance in the heap (a min-heap by distance, free columns first
/// on ties: they end the search).
#[derive(Debug, Clone, Copy)]
struct Label {
    distance: f64,
    matched: bool,
    col: u32,
}

impl PartialEq for Label {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}

impl Eq for Label {}

impl PartialOrd for Label {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Label {
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .distance
            .total_cmp(&self.distance)
            .then(other.matched.cmp(&self.matched))
            .then(other.col.cmp(&self.col))
    }
}

impl SparseAssignment {
    /// An empty matching of `n` rows and columns with no edges and zero potentials.
    pub(crate) fn new(n: usize) -> Self {
        Self {
            edges: vec![Vec::new(); n],
            edge_count: 0,
            u: vec![0.0; n],
            v: vec![0.0; n],
            col_of_row: vec![NONE; n],
            row_of_col: vec![NONE; n],
            shortest: vec![f64::INFINITY; n],
            path: vec![NONE; n],
            done: vec![false; n],
            labelled: Vec::new(),
            scanned_cols: Vec::new(),
            scanned_rows: Vec::new(),
            heap: BinaryHeap::new(),
        }
    }

    /// The number of rows (and columns).
    pub(crate) fn n(&self) -> usize {
        self.edges.len()
    }

    /// The total number of edges.
    pub(crate) fn edge_count(&self) -> usize {
        self.edge_count
    }

    /// Whether row `i` has an edge to column `j`.
    pub(crate) fn has_edge(&self, i: usize, j: usize) -> bool {
        self.edges[i].iter().any(|&(k, _)| k as usize == j)
    }

    /// The column matched to row `i`, if any.
    pub(crate) fn col_of_row(&self, i: usize) -> Option<usize> {
        let j = self.col_of_row[i];
        (j != NONE).then_some(j as usize)
    }

    /// Adds the edge `(i, j)` of cost `c` unless the row has it already; returns whether it
    /// was added. A matched row whose new edge has a negative reduced cost is freed (its
    /// potential no longer bounds the new edge), to be augmented again.
    pub(crate) fn add_edge(&mut self, i: usize, j: usize, c: f64) -> bool {
        if self.has_edge(i, j) {
            return false;
        }
        self.edges[i].push((j as u32, c));
        self.edge_count += 1;
        if self.col_of_row[i] != NONE && c - self.u[i] - self.v[j] < 0.0 {
            let k = self.col_of_row[i] as usize;
            self.row_of_col[k] = NONE;
            self.col_of_row[i] = NONE;
        }
        true
    }

    /// The rows without a column.
    pub(crate) fn free_rows(&self) -> Vec<usize> {
        (0..self.n())
            .filter(|&i| self.col_of_row[i] == NONE)
            .collect()
    }

    /// Matches every free row whose cheapest edge (by reduced cost) goes to a free column,
    /// with the potential that makes that edge tight: a cheap start that keeps the
    /// invariants.
    pub(crate) fn match_cheapest(&mut self) {
        for i in 0..self.n() {
            if self.col_of_row[i] != NONE {
                continue;
            }
            let best = self.edges[i]
                .iter()
                .map(|&(j, c)| (j, c - self.v[j as usize]))
                .min_by(|a, b| a.1.total_cmp(&b.1));
            if let Some((j, reduced)) = best {
                if self.row_of_col[j as usize] == NONE {
                    self.u[i] = reduced;
                    self.col_of_row[i] = j;
                    self.row_of_col[j as usize] = i as u32;
                }
            }
        }
    }

    /// Matches the free row `start` by one shortest augmenting path, updating the
    /// potentials; fails when no free column can be reached over the edges.
    pub(crate) fn augment(&mut self, start: usize) -> Result<(), Stuck> {
        debug_assert_eq!(self.col_of_row[start], NONE);
        let result = self.search(start);
        let sink = match result {
            Ok(sink) => sink,
            Err(()) => {
                let rows = self.scanned_rows.iter().map(|&r| r as usize).collect();
                self.reset();
                return Err(Stuck { rows });
            }
        };
        let min_value = self.shortest[sink];
        // Dual update (Crouse 2016, Algorithm 1): the scanned rows and columns move by their
        // distance below the sink's, which keeps every reduced cost non-negative and makes
        // the path tight.
        self.u[start] += min_value;
        for &r in &self.scanned_rows {
            let r = r as usize;
            if r != start {
                let j = self.col_of_row[r] as usize;
                self.u[r] += min_value - self.shortest[j];
            }
        }
        for &c in &self.scanned_cols {
            let c = c as usize;
            self.v[c] -= min_value - self.shortest[c];
        }
        // Flip the path.
        let mut j = sink;
        loop {
            let r = self.path[j] as usize;
            self.row_of_col[j] = r as u32;
            let previous = std::mem::replace(&mut self.col_of_row[r], j as u32);
            if r == start {
                break;
            }
            j = previous as usize;
        }
        self.reset();
        Ok(())
    }

    /// Dijkstra from `start` over reduced costs until a free column is final; its column.
    fn search(&mut self, start: usize) -> Result<usize, ()> {
        let mut i = start;
        let mut distance = 0.0;
        loop {
            self.scanned_rows.push(i as u32);
            for &(j, c) in &self.edges[i] {
                let ju = j as usize;
                if self.done[ju] {
                    continue;
                }
                let label = distance + c - self.u[i] - self.v[ju];
                if label < self.shortest[ju] {
                    if self.shortest[ju] == f64::INFINITY {
                        self.labelled.push(j);
                    }
                    self.shortest[ju] = label;
                    self.path[ju] = i as u32;
                    self.heap.push(Label {
                        distance: label,
                        matched: self.row_of_col[ju] != NONE,
                        col: j,
                    });
                }
            }
            let j = loop {
                let Some(top) = self.heap.pop() else {
                    return Err(());
                };
                let j = top.col as usize;
                if !self.done[j] && top.distance == self.shortest[j] {
                    break j;
                }
            };
            self.done[j] = true;
            self.scanned_cols.push(j as u32);
            distance = self.shortest[j];
            if self.row_of_col[j] == NONE {
                return Ok(j);
            }
            i = self.row_of_col[j] as usize;
        }
    }

    /// Clears the search scratch through the lists of what the search touched.
    fn reset(&mut self) {
        for &j in &self.labelled {
            self.shortest[j as usize] = f64::INFINITY;
            self.path[j as usize] = NONE;
            self.done[j as usize] = false;
        }
        self.labelled.clear();
        self.scanned_cols.clear();
        self.scanned_rows.clear();
        self.heap.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On a complete graph the sparse solver reaches the dense optimum.
    #[test]
    fn complete_graphs_reach_the_dense_optimum() {
        let mut rnd = crate::tests::uniform(3);
        for n in [1, 2, 5, 9, 30] {
            for _ in 0..10 {
                let cost: Vec<f64> = (0..n * n).map(|_| (rnd() * 10.0).floor()).collect();
                let mut s = SparseAssignment::new(n);
                for i in 0..n {
                    for j in 0..n {
                        s.add_edge(i, j, cost[i * n + j]);
                    }
                }
                s.match_cheapest();
                for i in s.free_rows() {
                    s.augment(i).unwrap();
                }
                let got: f64 = (0..n).map(|i| cost[i * n + s.col_of_row(i).unwrap()]).sum();
                let want = crate::lsap::assign_rows(&cost, n, n);
                let want: f64 = want.iter().enumerate().map(|(i, &j)| cost[i * n + j]).sum();
                assert_eq!(got, want, "n = {n}");
            }
        }
    }

    /// Two rows that share their only column: the second search is stuck and names both.
    #[test]
    fn a_hall_violation_is_reported() {
        let mut s = SparseAssignment::new(2);
        s.add_edge(0, 0, 1.0);
        s.add_edge(1, 0, 2.0);
        s.match_cheapest();
        let stuck = s.augment(1).unwrap_err();
        let mut rows = stuck.rows;
        rows.sort_unstable();
        assert_eq!(rows, [0, 1]);
        // An edge to the free column resolves it, and the optimum follows.
        s.add_edge(0, 1, 1.5);
        s.augment(1).unwrap();
        assert_eq!((s.col_of_row(0), s.col_of_row(1)), (Some(1), Some(0)));
    }
}
