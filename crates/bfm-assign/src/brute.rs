//! Exact brute-force nearest neighbours by single-precision matrix products with a
//! double-precision re-ranking of the candidates the rounding cannot separate.
//!
//! For a query `q`, the nearest target minimizes `s_j = ‖x_j‖² − 2 q·x_j`. The scores of a
//! block of queries against all targets are one `f32` matrix product (faer, sequential inside
//! the parallel loop over blocks: twice the throughput of `f64`, and no nested BLAS threads)
//! of the targets with their squared norm appended, `[x_j, ‖x_j‖²]`, and the queries
//! `[−2q, 1]`. Rounding moves every score by at most `E = 2 (d + 3) u (2 ‖q‖ X + X²)`
//! (`u = 2⁻²⁴`, `d` the dimension, `X` the largest target norm; the `(d + 3) u` bound of a
//! `(d + 1)`-term dot product of rounded inputs, doubled for safety), so the true nearest
//! target has a single-precision score
//! within `2E` of the smallest one. Those candidates (almost always one) are ranked again by
//! their `f64` squared distance; the result is the exact nearest neighbour in `f64`, the first
//! index on ties, as a pure `f64` search would give.
//!
//! Both point sets are first scaled by one power of two (exact, and the nearest neighbours
//! do not change) that brings their largest entry to at most 1, so the single-precision
//! squares can neither overflow nor lose the small embeddings of a shape at an extreme
//! scale.

use faer::linalg::matmul::matmul;
use faer::{Accum, MatMut, MatRef, Par};
use ndarray::{concatenate, ArrayView2, Axis, CowArray, Ix2};
use rayon::prelude::*;

/// The rows of a matrix with more columns optionally appended (the features of
/// [`crate::AugmentedNearestNeighbor`]), read in place instead of concatenated.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Rows<'a> {
    head: ArrayView2<'a, f64>,
    tail: Option<ArrayView2<'a, f64>>,
}

impl<'a> Rows<'a> {
    /// The rows of `head`.
    pub(crate) fn new(head: ArrayView2<'a, f64>) -> Self {
        Self { head, tail: None }
    }

    /// The rows of `head` followed by those of `tail` (same row count).
    pub(crate) fn with_tail(head: ArrayView2<'a, f64>, tail: ArrayView2<'a, f64>) -> Self {
        debug_assert_eq!(head.nrows(), tail.nrows());
        Self {
            head,
            tail: Some(tail),
        }
    }

    pub(crate) fn nrows(&self) -> usize {
        self.head.nrows()
    }

    pub(crate) fn ncols(&self) -> usize {
        self.head.ncols() + self.tail.map_or(0, |t| t.ncols())
    }

    /// The rows as one matrix (borrowed when nothing is appended).
    pub(crate) fn matrix(&self) -> CowArray<'a, f64, Ix2> {
        match self.tail {
            None => CowArray::from(self.head),
            Some(tail) => concatenate(Axis(1), &[self.head, tail])
                .expect("same row count")
                .into(),
        }
    }

    /// The entries of row `i`.
    pub(crate) fn row(&self, i: usize) -> impl Iterator<Item = f64> + 'a {
        let tail = self.tail.map(|t| t.index_axis_move(Axis(0), i));
        let head = self.head.index_axis_move(Axis(0), i);
        head.into_iter().chain(tail.into_iter().flatten()).copied()
    }
}

/// Queries per block (a block of scores is `n_targets × BLOCK` single-precision values).
const BLOCK: usize = 256;

/// The single-precision scores `s_ij = ‖x_j‖² + o_j − 2 q_i·x_j` of every query `q_i`
/// against every target `x_j` (offsets `o_j`, zero unless given), evaluated a block of
/// queries at a time by one matrix product each, in parallel over the blocks.
///
/// Scores are in the scaled units of [`Scores::unit`] (both point sets are scaled by one
/// power of two, see the module doc); [`Scores::error_bound`] bounds the difference between
/// a single-precision score and the exact scaled one.
pub(crate) struct Scores {
    /// Targets as a row-major `f32` matrix of `rows × (d + 1)`: padded to whole lanes
    /// (zero rows of infinite last entry, which never come near a minimum), with
    /// `‖x_j‖² + o_j` as last column.
    x: Vec<f32>,
    /// Queries as columns (`(d + 1) × n_q`), scaled by −2, with a last entry 1.
    qt: Vec<f32>,
    q_norms: Vec<f64>,
    /// The largest target norm.
    x_max: f64,
    /// The largest offset magnitude.
    offset_max: f64,
    /// Target rows including the padding.
    rows: usize,
    d: usize,
    scale: f64,
}

impl Scores {
    /// Prepares the scores of `queries` against `targets` (same column count), with the
    /// per-target `offsets` (in the units of the inputs' squared distances) when given.
    pub(crate) fn new(targets: Rows<'_>, queries: Rows<'_>, offsets: Option<&[f64]>) -> Self {
        let (n, d) = (targets.nrows(), targets.ncols());
        let scale = unit_scale(targets, queries);
        let unit = scale * scale;
        let rows = n.next_multiple_of(LANES);
        let mut x = vec![0.0f32; rows * (d + 1)];
        let x_max = x
            .par_chunks_mut(d + 1)
            .with_min_len(64)
            .enumerate()
            .map(|(i, row)| {
                if i >= n {
                    row[d] = f32::INFINITY;
                    return 0.0;
                }
                let mut exact = 0.0f64;
                for (slot, v) in row.iter_mut().zip(targets.row(i).map(|v| v * scale)) {
                    *slot = v as f32;
                    exact += v * v;
                }
                row[d] = match offsets {
                    None => row[..d].iter().map(|v| v * v).sum(),
                    Some(o) => (exact + o[i] * unit) as f32,
                };
                exact
            })
            .reduce(|| 0.0f64, f64::max)
            .sqrt();
        let offset_max =
            offsets.map_or(0.0, |o| o.iter().fold(0.0f64, |m, v| m.max(v.abs())) * unit);
        let mut qt = vec![0.0f32; queries.nrows() * (d + 1)];
        let mut q_norms = vec![0.0f64; queries.nrows()];
        qt.par_chunks_mut(d + 1)
            .zip(q_norms.par_iter_mut())
            .with_min_len(64)
            .enumerate()
            .for_each(|(i, (column, norm))| {
                let mut squared = 0.0f64;
                for (slot, v) in column.iter_mut().zip(queries.row(i).map(|v| v * scale)) {
                    *slot = -2.0 * v as f32;
                    squared += v * v;
                }
                column[d] = 1.0;
                *norm = squared.sqrt();
            });
        Self {
            x,
            qt,
            q_norms,
            x_max,
            offset_max,
            rows,
            d,
            scale,
        }
    }

    /// The factor from the inputs' squared distances to the scores' units.
    pub(crate) fn unit(&self) -> f64 {
        self.scale * self.scale
    }

    /// A bound on `|s̃_ij − s_ij|` for query `i`, over all targets: rounding moves a score by
    /// at most `2 (d + 3) u (2 ‖q‖ X + X² + O)` (`u = 2⁻²⁴`, `X` the largest target norm,
    /// `O` the largest offset).
    pub(crate) fn error_bound(&self, query: usize) -> f64 {
        let unit = f64::from(f32::EPSILON) / 2.0;
        let slack = 2.0 * (self.d as f64 + 3.0) * unit;
        let x = self.x_max;
        slack * (2.0 * self.q_norms[query] * x + x * x + self.offset_max)
    }

    /// `f(query, scores)` for every query, in query order: `scores` holds one entry per
    /// target followed by padding entries (infinite, or NaN), `scores.len()` a multiple of
    /// [`LANES`].
    pub(crate) fn map<R: Send>(&self, f: impl Fn(usize, &[f32]) -> R + Sync) -> Vec<R> {
        let d = self.d;
        let x = MatRef::from_column_major_slice(&self.x, d + 1, self.rows).transpose();
        let n_q = self.q_norms.len();
        let qt = MatRef::from_column_major_slice(&self.qt, d + 1, n_q);
        let rows = self.rows;
        let blocks: Vec<Vec<R>> = (0..n_q.div_ceil(BLOCK))
            .into_par_iter()
            .map(|b| {
                let start = b * BLOCK;
                let len = BLOCK.min(n_q - start);
                PRODUCTS.with_borrow_mut(|buffer| {
                    // Every score is overwritten: the buffer only grows, and is never cleared.
                    if buffer.len() < rows * len {
                        buffer.resize(rows * BLOCK, 0.0);
                    }
                    let products = &mut buffer[..rows * len];
                    matmul(
                        MatMut::from_column_major_slice_mut(products, rows, len),
                        Accum::Replace,
                        x,
                        qt.subcols(start, len),
                        1.0,
                        Par::Seq,
                    );
                    products
                        .chunks_exact(rows)
                        .enumerate()
                        .map(|(c, scores)| f(start + c, scores))
                        .collect()
                })
            })
            .collect();
        blocks.into_iter().flatten().collect()
    }
}

/// For each row of `queries`, the index of the nearest row of `targets`.
pub(crate) fn nearest_rows_brute_force(targets: Rows<'_>, queries: Rows<'_>) -> Vec<usize> {
    let scores = Scores::new(targets, queries, None);
    let n = targets.nrows();
    scores.map(|query, s| {
        let cut = f64::from(min_score(s)) + 2.0 * scores.error_bound(query);
        let mut candidates = Vec::new();
        // The padding rows (index n and above) are no candidates, even when every score is
        // infinite.
        collect_below(s, cut, &mut candidates);
        candidates.retain(|&j| j < n);
        nearest_candidate(targets, queries, query, candidates.iter().copied()).unwrap_or(0)
    })
}

/// The power of two that brings the largest magnitude among the entries of `targets` and
/// `queries` (finite) to at most 1, within `2^±1000`.
fn unit_scale(targets: Rows<'_>, queries: Rows<'_>) -> f64 {
    let largest = |rows: Rows<'_>| {
        (0..rows.nrows())
            .flat_map(|i| rows.row(i))
            .fold(0.0f64, |m, v| m.max(v.abs()))
    };
    let largest = largest(targets).max(largest(queries));
    if largest > 0.0 && largest.is_finite() {
        2f64.powi(-(largest.log2().ceil().clamp(-1000.0, 1000.0) as i32))
    } else {
        1.0
    }
}

thread_local! {
    /// Each thread's block of scores (`n_targets × BLOCK` single-precision values), kept
    /// between searches: zeroing a fresh block for every search cost as much as a tenth of
    /// the products.
    static PRODUCTS: std::cell::RefCell<Vec<f32>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// Lane width of the vectorized loops.
pub(crate) const LANES: usize = 8;

/// The smallest score (infinity when all are NaN); `scores` has a whole number of lanes.
fn min_score(scores: &[f32]) -> f32 {
    let mut lanes = [f32::INFINITY; LANES];
    for chunk in scores.chunks_exact(LANES) {
        for (lane, &s) in lanes.iter_mut().zip(chunk) {
            *lane = if s < *lane { s } else { *lane };
        }
    }
    lanes
        .into_iter()
        .fold(f32::INFINITY, |a, b| if b < a { b } else { a })
}

/// Appends the indices of the scores at or below `cut`, in increasing order.
pub(crate) fn collect_below(scores: &[f32], cut: f64, out: &mut Vec<usize>) {
    // The largest f32 at or below `cut`: an f32 score is at most `cut` exactly when it is
    // at most this, so the scan compares in single precision (twice the lanes).
    let rounded = cut as f32;
    let cut = if f64::from(rounded) > cut {
        next_down(rounded)
    } else {
        rounded
    };
    for (k, chunk) in scores.chunks_exact(LANES).enumerate() {
        let hit = chunk.iter().fold(false, |hit, &s| hit | (s <= cut));
        if hit {
            out.extend(
                (0..LANES)
                    .filter(|&l| chunk[l] <= cut)
                    .map(|l| k * LANES + l),
            );
        }
    }
}

/// The largest `f32` below `x` (`f32::next_down`, stable only since Rust 1.86).
fn next_down(x: f32) -> f32 {
    if x.is_nan() || x == f32::NEG_INFINITY {
        x
    } else if x == 0.0 {
        -f32::from_bits(1)
    } else if x > 0.0 {
        f32::from_bits(x.to_bits() - 1)
    } else {
        f32::from_bits(x.to_bits() + 1)
    }
}

/// Among `candidates` (increasing indices), the row of `targets` nearest to row `query` of
/// `queries` by `f64` squared distance, the first on ties; `None` when there is no
/// `Σ (a_l − b_l)²` over two equally long sequences of coordinates.
pub(crate) fn squared_distance(
    a: impl IntoIterator<Item = f64>,
    b: impl IntoIterator<Item = f64>,
) -> f64 {
    a.into_iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

/// candidate.
pub(crate) fn nearest_candidate(
    targets: Rows<'_>,
    queries: Rows<'_>,
    query: usize,
    candidates: impl IntoIterator<Item = usize>,
) -> Option<usize> {
    let distance = |j: usize| squared_distance(targets.row(j), queries.row(query));
    let mut best: Option<(usize, f64)> = None;
    for j in candidates {
        let dj = distance(j);
        if best.map_or(true, |(_, d)| dj < d) {
            best = Some((j, dj));
        }
    }
    best.map(|(j, _)| j)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embeddings_of_any_magnitude_find_the_same_neighbours() {
        let mut rnd = crate::tests::uniform(5);
        let t = ndarray::Array2::from_shape_simple_fn((100, 12), &mut rnd);
        let q = ndarray::Array2::from_shape_simple_fn((37, 12), &mut rnd);
        let unit = nearest_rows_brute_force(Rows::new(t.view()), Rows::new(q.view()));
        // 1e22: the single-precision squares of the unscaled entries would overflow.
        for s in [1e22, 1e100, 1e-30, 1e-200] {
            let (ts, qs) = (&t * s, &q * s);
            let found = nearest_rows_brute_force(Rows::new(ts.view()), Rows::new(qs.view()));
            assert_eq!(found, unit, "scale {s}");
        }
    }

    #[test]
    fn next_down_is_the_preceding_float() {
        for x in [
            -3.5f32,
            -f32::MIN_POSITIVE,
            0.0,
            -0.0,
            1.0,
            1e30,
            f32::MAX,
            f32::INFINITY,
        ] {
            let down = next_down(x);
            assert!(down < x, "{x}");
            // Nothing lies strictly between: the midpoint rounds to one of the two.
            let mid = (f64::from(x) + f64::from(down)) / 2.0;
            assert!(mid as f32 == x || mid as f32 == down, "{x}");
        }
        assert_eq!(next_down(f32::NEG_INFINITY), f32::NEG_INFINITY);
        assert!(next_down(f32::NAN).is_nan());
    }

    #[test]
    fn the_single_precision_scan_matches_the_double_precision_cut() {
        let scores = [1.0f32, 1.0 + f32::EPSILON, 0.5, 3.0, 2.0, 1.0, 0.0, 7.0];
        for cut in [1.0f64, 1.0 + 1e-12, 1.0 - 1e-12, 0.5, -1.0, 10.0] {
            let mut got = Vec::new();
            collect_below(&scores, cut, &mut got);
            let want: Vec<usize> = (0..scores.len())
                .filter(|&i| f64::from(scores[i]) <= cut)
                .collect();
            assert_eq!(got, want, "cut {cut}");
        }
    }
}
