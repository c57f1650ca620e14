//! Exact linear assignment on the embedding distances: shortest augmenting paths on a
//! sparse candidate graph, certified against every pair and widened where the certificate
//! fails, so that the result is the optimum of the dense problem.
//!
//! 1. Candidates: each row's `candidates` nearest columns, each column's `candidates`
//!    nearest rows (single-precision scores) and two random columns per row (module
//!    constant `RANDOM_EDGES`). A heuristic: the certificate makes the result exact.
//! 2. Rectangular problems (`rows < cols`) are squared by `cols − rows` dummy rows of cost
//!    0 to every column; each starts with a window of the columns the real rows want least.
//! 3. The sparse problem is solved by shortest augmenting paths (module `sap`); a row that
//!    reaches no free column (a Hall violation of the graph) doubles the candidates of
//!    every row its search visited.
//! 4. Certificate: with the duals `u`, `v` of the sparse optimum, every pair of the dense
//!    problem must have a reduced cost `c_ij − u_i − v_j ≥ 0` (up to a relative `1e-12`).
//!    The real rows are checked by the blocked products of the nearest-neighbour search
//!    (offsets `−v_j`), the dummy rows directly. Violating pairs (at most `candidates` per
//!    row and round, the most negative) join the graph, their rows are matched again from
//!    the current duals, and the check repeats until no pair violates it.
//!
//! Dual feasibility on all pairs plus complementary slackness on the matching is the
//! linear-programming optimality condition of the assignment problem, so the returned
//! assignment is optimal for the dense cost, not only for the candidate graph.

use std::collections::BinaryHeap;

use bfm_mesh::PointMap;
use ndarray::{ArrayView2, Axis};

use crate::brute::{collect_below, squared_distance, Rows, Scores};
use crate::error::AssignError;
use crate::recovery::{all_finite, target_embedding, PointMapRecovery};
use crate::rng::Lcg;
use crate::sap::SparseAssignment;
use crate::search::{nearest_rows, Search};

/// Default number of nearest columns per row, and of nearest rows per column, in the
/// initial candidate graph (measured against 8 and 32: docs/experiments.md, 2026-12-22).
pub const DEFAULT_CANDIDATES: usize = 16;

/// Default bound on the candidate graph: 32·10⁶ pairs (512 MB).
pub const DEFAULT_MAX_EDGES: usize = 32_000_000;

/// Random columns per row in the initial graph. A bipartite graph in which every vertex
/// has two random neighbours has a perfect matching with high probability (Walkup 1980),
/// so these edges (costly, hence rarely in the optimum) keep searches from getting stuck
/// in clusters of rows that share their nearest columns.
const RANDOM_EDGES: usize = 2;

/// Relative tolerance of the certificate: a pair violates it when its reduced cost is
/// below `−TOLERANCE · (c_ij + |u_i| + |v_j|)`, far above the rounding of the potentials.
const TOLERANCE: f64 = 1e-12;

/// The injective point map minimizing `Σ_i ‖Φ_M[T(i)] − (Φ_N C)[i]‖²`, exactly: shortest
/// augmenting paths on a sparse candidate graph with a certificate of optimality for the
/// dense problem (module doc).
///
/// Equal vertex counts give a bijection. With `n_N < n_M` every vertex of N gets a
/// distinct vertex of M. With `n_N > n_M` the assignment matches every vertex of M to a
/// distinct vertex of N ([`ExactAssignment::assign`] returns that partial map); the
/// [`PointMapRecovery`] impl completes it by sending the unmatched vertices of N to their
/// nearest neighbour. A candidate graph above [`ExactAssignment::max_edges`] pairs fails
/// with [`AssignError::TooLarge`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ExactAssignment {
    /// Candidate columns per row at the start (at least 1).
    pub candidates: usize,
    /// Largest candidate graph allowed (pairs).
    pub max_edges: usize,
}

impl Default for ExactAssignment {
    fn default() -> Self {
        Self {
            candidates: DEFAULT_CANDIDATES,
            max_edges: DEFAULT_MAX_EDGES,
        }
    }
}

/// An optimal assignment of rows to columns and how it was certified.
#[derive(Debug, Clone, PartialEq)]
pub struct Assignment {
    /// The column of each row.
    pub col_of_row: Vec<usize>,
    /// The total squared distance.
    pub cost: f64,
    /// Certificate checks run (the last one passed).
    pub rounds: usize,
    /// Pairs in the final candidate graph, dummy rows included.
    pub edges: usize,
}

impl ExactAssignment {
    /// The one-to-one (partial when `n_N > n_M`) map: `Some(v)` for every matched vertex of N.
    pub fn assign(
        &self,
        phi_m: ArrayView2<'_, f64>,
        phi_n: ArrayView2<'_, f64>,
        c: ArrayView2<'_, f64>,
    ) -> Result<Vec<Option<usize>>, AssignError> {
        self.assign_to(target_embedding(phi_m, phi_n, c)?.view(), phi_n)
    }

    /// [`ExactAssignment::assign`] given the targets `Φ_M Cᵀ`.
    fn assign_to(
        &self,
        targets: ArrayView2<'_, f64>,
        phi_n: ArrayView2<'_, f64>,
    ) -> Result<Vec<Option<usize>>, AssignError> {
        let (n_n, n_m) = (phi_n.nrows(), targets.nrows());
        if n_n <= n_m {
            let a = self.solve(phi_n, targets)?;
            Ok(a.col_of_row.into_iter().map(Some).collect())
        } else {
            let a = self.solve(targets, phi_n)?;
            let mut t = vec![None; n_n];
            for (v, &i) in a.col_of_row.iter().enumerate() {
                t[i] = Some(v);
            }
            Ok(t)
        }
    }

    /// The assignment of every row of `rows` (`n_r × d`) to a distinct row of `cols`
    /// (`n_c × d`, `n_r ≤ n_c`) minimizing the total squared Euclidean distance, with its
    /// certificate. Errors: [`AssignError::DimensionMismatch`] for other column counts or
    /// `n_r > n_c`, [`AssignError::NonFinite`] for NaN or infinite entries,
    /// [`AssignError::InvalidParameter`] for squared distances beyond `f64` or no candidate,
    /// [`AssignError::TooLarge`] above [`ExactAssignment::max_edges`].
    pub fn solve(
        &self,
        rows: ArrayView2<'_, f64>,
        cols: ArrayView2<'_, f64>,
    ) -> Result<Assignment, AssignError> {
        let (n_r, n_c) = (rows.nrows(), cols.nrows());
        if rows.ncols() != cols.ncols() {
            return Err(AssignError::DimensionMismatch(format!(
                "rows have {} columns, columns {}",
                rows.ncols(),
                cols.ncols()
            )));
        }
        if n_r > n_c {
            return Err(AssignError::DimensionMismatch(format!(
                "{n_r} rows cannot go to distinct columns among {n_c}"
            )));
        }
        for (a, what) in [(rows, "rows"), (cols, "columns")] {
            if !all_finite(a) {
                return Err(AssignError::NonFinite(what));
            }
        }
        // Every pair's squared distance must be finite: an infinite cost is no edge to the
        // searches, and the certificate could not be met.
        let largest = |a: ArrayView2<'_, f64>| {
            a.rows()
                .into_iter()
                .map(|r| r.dot(&r).sqrt())
                .fold(0.0, f64::max)
        };
        let reach = largest(rows) + largest(cols);
        if !(reach * reach).is_finite() {
            return Err(AssignError::InvalidParameter(format!(
                "points up to {reach:e} apart: their squared distances overflow"
            )));
        }
        if self.candidates == 0 {
            return Err(AssignError::InvalidParameter(
                "exact assignment needs at least 1 candidate per row".into(),
            ));
        }
        if n_r == 0 {
            return Ok(Assignment {
                col_of_row: Vec::new(),
                cost: 0.0,
                rounds: 0,
                edges: 0,
            });
        }
        let mut problem = Problem::new(self, rows, cols)?;
        let mut rounds = 0;
        loop {
            rounds += 1;
            problem.match_free_rows()?;
            let violations = problem.violations();
            if violations.is_empty() || problem.add_pairs(&violations)? == 0 {
                break;
            }
        }
        let col_of_row: Vec<usize> = (0..n_r)
            .map(|i| problem.lap.col_of_row(i).expect("every row is matched"))
            .collect();
        let cost = col_of_row
            .iter()
            .enumerate()
            .map(|(i, &j)| problem.cost(i, j))
            .sum();
        Ok(Assignment {
            col_of_row,
            cost,
            rounds,
            edges: problem.lap.edge_count(),
        })
    }
}

/// The state of one certified solve: the square sparse problem (real rows, then dummy
/// rows) and each row's candidate count.
struct Problem<'a> {
    rows: ArrayView2<'a, f64>,
    cols: ArrayView2<'a, f64>,
    lap: SparseAssignment,
    /// Candidates of each row so far (real rows: its nearest columns; dummy rows: the width
    /// of its window).
    width: Vec<usize>,
    /// The columns from least to most wanted by the real rows: the dummy rows' windows.
    unwanted: Vec<usize>,
    /// Each real row's potential when it last passed the certificate (NaN: not yet).
    passed: Vec<f64>,
    /// Candidates added per row and round by the certificate.
    per_round: usize,
    max_edges: usize,
}

impl<'a> Problem<'a> {
    fn new(
        options: &ExactAssignment,
        rows: ArrayView2<'a, f64>,
        cols: ArrayView2<'a, f64>,
    ) -> Result<Self, AssignError> {
        let (n_r, n_c) = (rows.nrows(), cols.nrows());
        let k = options.candidates.min(n_c);
        check_edges(
            n_r,
            n_c,
            n_c.saturating_mul(2 * k + RANDOM_EDGES),
            options.max_edges,
        )?;
        let nearest_cols =
            Scores::new(Rows::new(cols), Rows::new(rows), None).map(|_, s| smallest(&s[..n_c], k));
        let nearest_rows = Scores::new(Rows::new(rows), Rows::new(cols), None)
            .map(|_, s| smallest(&s[..n_r], k.min(n_r)));
        let mut wanted = vec![0usize; n_c];
        nearest_cols
            .iter()
            .flatten()
            .for_each(|&j| wanted[j as usize] += 1);
        let mut unwanted: Vec<usize> = (0..n_c).collect();
        unwanted.sort_by_key(|&j| wanted[j]);
        let mut problem = Self {
            rows,
            cols,
            lap: SparseAssignment::new(n_c),
            width: vec![k; n_c],
            unwanted,
            passed: vec![f64::NAN; n_r],
            per_round: k,
            max_edges: options.max_edges,
        };
        let mut random = Lcg(0x9E37_79B9_7F4A_7C15);
        for (i, near) in nearest_cols.iter().enumerate() {
            let random = (0..RANDOM_EDGES).map(|_| random.below(n_c));
            for j in near.iter().map(|&j| j as usize).chain(random) {
                problem.add_real(i, j);
            }
        }
        for (j, near) in nearest_rows.iter().enumerate() {
            for &i in near {
                problem.add_real(i as usize, j);
            }
        }
        for t in n_r..n_c {
            problem.add_window(t, 0, k);
        }
        problem.lap.match_cheapest();
        Ok(problem)
    }

    /// Adds the pair of real row `i` and column `j` to the graph.
    fn add_real(&mut self, i: usize, j: usize) {
        let c = self.cost(i, j);
        self.lap.add_edge(i, j, c);
    }

    fn n_real(&self) -> usize {
        self.rows.nrows()
    }

    /// The squared distance of real row `i` to column `j`.
    fn cost(&self, i: usize, j: usize) -> f64 {
        squared_distance(
            self.rows.row(i).iter().copied(),
            self.cols.row(j).iter().copied(),
        )
    }

    /// Fails when `extra` more pairs would take the graph above `max_edges`.
    fn check_room(&self, extra: usize) -> Result<(), AssignError> {
        check_edges(
            self.n_real(),
            self.cols.nrows(),
            self.lap.edge_count() + extra,
            self.max_edges,
        )
    }

    /// The scores of the real rows `rows` against every column with the offsets `−v_j`:
    /// `c_ij − v_j − ‖a_i‖²` in the scores' units.
    fn reduced_scores(&self, rows: &[usize]) -> Scores {
        let queries = self.rows.select(Axis(0), rows);
        let offsets: Vec<f64> = self.lap.v.iter().map(|x| -x).collect();
        Scores::new(
            Rows::new(self.cols),
            Rows::new(queries.view()),
            Some(&offsets),
        )
    }

    /// Gives dummy row `t` the columns `from..to` of its window (cost 0).
    fn add_window(&mut self, t: usize, from: usize, to: usize) {
        let n_c = self.unwanted.len();
        let offset = t - self.n_real();
        for m in from..to.min(n_c) {
            let j = self.unwanted[(offset + m) % n_c];
            self.lap.add_edge(t, j, 0.0);
        }
    }

    /// Augments every free row, widening the candidates of stuck searches.
    fn match_free_rows(&mut self) -> Result<(), AssignError> {
        let mut queue = self.lap.free_rows();
        while let Some(i) = queue.pop() {
            if self.lap.col_of_row(i).is_some() {
                continue;
            }
            if let Err(stuck) = self.lap.augment(i) {
                self.widen(&stuck.rows)?;
                // Widening may have freed matched rows (new edges below their potential).
                queue = self.lap.free_rows();
            }
        }
        Ok(())
    }

    /// Doubles the candidates of the given rows: a dummy row's window, a real row's columns
    /// of lowest reduced cost `c_ij − v_j` under the current column potentials (where a
    /// search can go beyond the columns its rows share).
    fn widen(&mut self, stuck: &[usize]) -> Result<(), AssignError> {
        let n_c = self.cols.nrows();
        let mut real = Vec::new();
        for &r in stuck {
            let old = self.width[r];
            let new = (2 * old).min(n_c);
            if new == old {
                continue;
            }
            self.check_room(new - old)?;
            self.width[r] = new;
            if r >= self.n_real() {
                self.add_window(r, old, new);
            } else {
                real.push(r);
            }
        }
        if real.is_empty() {
            return Ok(());
        }
        let scores = self.reduced_scores(&real);
        let best = scores.map(|q, s| smallest(&s[..n_c], self.width[real[q]]));
        for (&r, columns) in real.iter().zip(best) {
            for j in columns {
                self.add_real(r, j as usize);
            }
        }
        Ok(())
    }

    /// The pairs whose reduced cost violates the certificate (at most `per_round` per row,
    /// the most negative): `(row, column, cost)`.
    ///
    /// Column potentials only decrease (module `sap`), which only raises reduced costs: a
    /// real row that passed its last check with the same potential passes again, and only
    /// the other rows are checked.
    fn violations(&mut self) -> Vec<(usize, usize, f64)> {
        let (n_r, n_c) = (self.n_real(), self.cols.nrows());
        let (u, v) = (&self.lap.u, &self.lap.v);
        let below = |c: f64, i: usize, j: usize| {
            c - u[i] - v[j] < -TOLERANCE * (c + u[i].abs() + v[j].abs())
        };
        let check: Vec<usize> = (0..n_r).filter(|&i| self.passed[i] != u[i]).collect();
        let scores = self.reduced_scores(&check);
        let unit = scores.unit();
        let real = scores.map(|q, s| {
            let i = check[q];
            let norm: f64 = self.rows.row(i).iter().map(|x| x * x).sum();
            let cut = (u[i] - norm) * unit + 2.0 * scores.error_bound(q);
            let mut candidates = Vec::new();
            collect_below(s, cut, &mut candidates);
            candidates.retain(|&j| j < n_c);
            let verify = |columns: &[usize]| -> Vec<(usize, f64)> {
                columns
                    .iter()
                    .map(|&j| (j, self.cost(i, j)))
                    .filter(|&(j, c)| below(c, i, j))
                    .collect()
            };
            // The lowest scores first: those are the most negative reduced costs up to
            // rounding, and verifying every candidate of a row far from feasible would
            // cost more than the products.
            let first = 2 * self.per_round;
            let mut found = Vec::new();
            if candidates.len() > first {
                candidates.select_nth_unstable_by(first, |&a, &b| s[a].total_cmp(&s[b]));
                found = verify(&candidates[..first]);
            }
            if found.is_empty() {
                found = verify(&candidates);
            }
            self.most_negative(i, found.into_iter())
        });
        for (&i, found) in check.iter().zip(&real) {
            self.passed[i] = if found.is_empty() { u[i] } else { f64::NAN };
        }
        // The dummy rows are interchangeable (cost 0 everywhere): the columns that violate
        // for the row of largest potential (a superset of every other's), most violated
        // first, are dealt out in turn, so that together the rows receive distinct columns.
        let dummies = n_r..n_c;
        let highest = dummies
            .clone()
            .map(|t| u[t])
            .fold(f64::NEG_INFINITY, f64::max);
        let mut open: Vec<usize> = (0..n_c).filter(|&j| -highest - v[j] < 0.0).collect();
        open.sort_by(|&a, &b| v[b].total_cmp(&v[a]));
        let d = dummies.len();
        let dummy = dummies.map(|t| {
            let violating: Vec<usize> =
                open.iter().copied().filter(|&j| below(0.0, t, j)).collect();
            let fresh = |j: &usize| !self.lap.has_edge(t, *j);
            let mut dealt: Vec<usize> = violating
                .iter()
                .copied()
                .skip(t - n_r)
                .step_by(d)
                .filter(fresh)
                .collect();
            if dealt.is_empty() {
                dealt = violating.into_iter().filter(fresh).collect();
            }
            self.most_negative(t, dealt.into_iter().map(|j| (j, 0.0)))
        });
        real.into_iter().chain(dummy).flatten().collect()
    }

    /// The `per_round` pairs of row `i` with the most negative reduced cost among `found`
    /// (column, cost), leaving out the pairs the graph has.
    fn most_negative(
        &self,
        i: usize,
        found: impl Iterator<Item = (usize, f64)>,
    ) -> Vec<(usize, usize, f64)> {
        let mut found: Vec<(usize, f64)> =
            found.filter(|&(j, _)| !self.lap.has_edge(i, j)).collect();
        let reduced = |&(j, c): &(usize, f64)| c - self.lap.u[i] - self.lap.v[j];
        found.sort_by(|a, b| reduced(a).total_cmp(&reduced(b)));
        found.truncate(self.per_round);
        found.into_iter().map(|(j, c)| (i, j, c)).collect()
    }

    /// Adds the pairs to the graph; returns how many were new.
    fn add_pairs(&mut self, pairs: &[(usize, usize, f64)]) -> Result<usize, AssignError> {
        self.check_room(pairs.len())?;
        Ok(pairs
            .iter()
            .filter(|&&(i, j, c)| self.lap.add_edge(i, j, c))
            .count())
    }
}

/// Fails with [`AssignError::TooLarge`] when `needed` candidate pairs exceed `limit`.
fn check_edges(rows: usize, cols: usize, needed: usize, limit: usize) -> Result<(), AssignError> {
    if needed > limit {
        return Err(AssignError::TooLarge {
            rows,
            cols,
            entries: needed,
            limit,
        });
    }
    Ok(())
}

/// The indices of the `k` smallest scores (`k ≤ scores.len()`), in no particular order.
fn smallest(scores: &[f32], k: usize) -> Vec<u32> {
    // Scores and indices packed in one integer whose order is the scores' total order.
    let key = |j: usize| {
        let bits = scores[j].to_bits();
        let ordered = if bits >> 31 == 1 {
            !bits
        } else {
            bits | 0x8000_0000
        };
        (u64::from(ordered) << 32) | j as u64
    };
    let mut heap: BinaryHeap<u64> = (0..k).map(key).collect();
    for j in k..scores.len() {
        let candidate = key(j);
        let mut top = heap.peek_mut().expect("k ≥ 1");
        if candidate < *top {
            *top = candidate;
        }
    }
    heap.into_iter().map(|key| key as u32).collect()
}

impl PointMapRecovery for ExactAssignment {
    fn name(&self) -> &'static str {
        "exact"
    }

    fn recover(
        &self,
        phi_m: ArrayView2<'_, f64>,
        phi_n: ArrayView2<'_, f64>,
        c: ArrayView2<'_, f64>,
    ) -> Result<PointMap, AssignError> {
        let targets = target_embedding(phi_m, phi_n, c)?;
        let partial = self.assign_to(targets.view(), phi_n)?;
        let n_m = phi_m.nrows();
        if partial.iter().all(Option::is_some) {
            return Ok(PointMap::from_indices(partial.into_iter().flatten(), n_m)?);
        }
        let nearest = nearest_rows(targets.view(), phi_n, Search::Auto);
        let t = partial
            .into_iter()
            .zip(nearest)
            .map(|(p, nn)| p.unwrap_or(nn));
        Ok(PointMap::from_indices(t, n_m)?)
    }
}
