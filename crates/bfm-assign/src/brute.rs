//! Exact brute-force nearest neighbours by single-precision matrix products with a
//! double-precision re-ranking of the candidates the rounding cannot separate.
//!
//! For a query `q`, the nearest target minimizes `s_j = ‖x_j‖² − 2 q·x_j`. The scores of a
//! block of queries against all targets are one `f32` matrix product (faer, sequential inside
//! the parallel loop over blocks: twice the throughput of `f64`, and no nested BLAS threads).
//! Rounding moves every score by at most `E = 2 (d + 2) u (2 ‖q‖ X + X²)` (`u = 2⁻²⁴`, `d` the
//! dimension, `X` the largest target norm; the `(d + 2) u` bound of a `d`-term dot product of
//! rounded inputs, doubled for safety), so the true nearest target has a single-precision score
//! within `2E` of the smallest one. Those candidates (almost always one) are ranked again by
//! their `f64` squared distance; the result is the exact nearest neighbour in `f64`, the first
//! index on ties, as a pure `f64` search would give.

use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, Par};
use ndarray::ArrayView2;
use rayon::prelude::*;

/// Queries per block (a block of scores is `n_targets × BLOCK` single-precision values).
const BLOCK: usize = 256;

/// For each row of `queries`, the index of the nearest row of `targets`.
pub(crate) fn nearest_rows_brute_force(
    targets: ArrayView2<'_, f64>,
    queries: ArrayView2<'_, f64>,
) -> Vec<usize> {
    let (n, d) = targets.dim();
    // Targets as a column-major f32 matrix padded to whole lanes (zero rows of infinite norm,
    // which never come near the minimum), queries transposed (d × n_q) so that a block of
    // queries is a block of columns and its scores are contiguous per query.
    let rows = n.next_multiple_of(LANES);
    let x = Mat::<f32>::from_fn(
        rows,
        d,
        |i, l| {
            if i < n {
                targets[[i, l]] as f32
            } else {
                0.0
            }
        },
    );
    let qt = Mat::<f32>::from_fn(d, queries.nrows(), |l, i| queries[[i, l]] as f32);
    let norms32: Vec<f32> = (0..rows)
        .map(|i| {
            if i < n {
                (0..d).map(|l| x[(i, l)] * x[(i, l)]).sum()
            } else {
                f32::INFINITY
            }
        })
        .collect();
    let x_max = targets
        .outer_iter()
        .map(|r| r.dot(&r))
        .fold(0.0f64, f64::max)
        .sqrt();
    let unit = f64::from(f32::EPSILON) / 2.0;
    let slack = 2.0 * (d as f64 + 2.0) * unit;
    let n_blocks = queries.nrows().div_ceil(BLOCK);
    let blocks: Vec<Vec<usize>> = (0..n_blocks)
        .into_par_iter()
        .map_init(
            || Mat::<f32>::zeros(rows, BLOCK),
            |products, b| {
                let start = b * BLOCK;
                let len = BLOCK.min(queries.nrows() - start);
                matmul(
                    products.as_mut().subcols_mut(0, len),
                    Accum::Replace,
                    x.as_ref(),
                    qt.as_ref().subcols(start, len),
                    1.0,
                    Par::Seq,
                );
                let mut candidates = Vec::new();
                (0..len)
                    .map(|c| {
                        let query = queries.row(start + c);
                        let scores = products.col_as_slice_mut(c);
                        let lowest = score_and_min(scores, &norms32);
                        let q_norm = query.dot(&query).sqrt();
                        let bound = slack * (2.0 * q_norm * x_max + x_max * x_max);
                        let cut = f64::from(lowest) + 2.0 * bound;
                        candidates.clear();
                        collect_below(scores, cut, &mut candidates);
                        nearest_candidate(targets, query, candidates.iter().copied()).unwrap_or(0)
                    })
                    .collect()
            },
        )
        .collect();
    blocks.concat()
}

/// Lane width of the vectorized loops.
const LANES: usize = 8;

/// Turns the products `q·x_j` into scores `‖x_j‖² − 2 q·x_j` in place and returns the
/// smallest (infinity when all are NaN). Both slices have a whole number of lanes.
fn score_and_min(scores: &mut [f32], norms: &[f32]) -> f32 {
    let mut lanes = [f32::INFINITY; LANES];
    for (s, nx) in scores
        .chunks_exact_mut(LANES)
        .zip(norms.chunks_exact(LANES))
    {
        for ((lane, s), &nx) in lanes.iter_mut().zip(s).zip(nx) {
            *s = nx - 2.0 * *s;
            *lane = if *s < *lane { *s } else { *lane };
        }
    }
    lanes
        .into_iter()
        .fold(f32::INFINITY, |a, b| if b < a { b } else { a })
}

/// Appends the indices of the scores at or below `cut`, in increasing order.
fn collect_below(scores: &[f32], cut: f64, out: &mut Vec<usize>) {
    // The smallest f32 at or above `cut`: an f32 score is at most `cut` exactly when it is
    // at most this, so the scan compares in single precision (twice the lanes).
    let rounded = cut as f32;
    let cut = if f64::from(rounded) < cut {
        rounded.next_up()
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

/// Among `candidates` (increasing indices), the row of `targets` nearest to `query` by
/// `f64` squared distance, the first on ties; `None` when there is no candidate.
pub(crate) fn nearest_candidate(
    targets: ArrayView2<'_, f64>,
    query: ndarray::ArrayView1<'_, f64>,
    candidates: impl IntoIterator<Item = usize>,
) -> Option<usize> {
    let distance = |j: usize| {
        targets
            .row(j)
            .iter()
            .zip(query)
            .map(|(x, q)| (x - q) * (x - q))
            .sum::<f64>()
    };
    let mut best: Option<(usize, f64)> = None;
    for j in candidates {
        let dj = distance(j);
        if best.map_or(true, |(_, d)| dj < d) {
            best = Some((j, dj));
        }
    }
    best.map(|(j, _)| j)
}
