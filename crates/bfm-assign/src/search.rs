//! Exact nearest-neighbour search between the rows of two matrices: a kd-tree for small
//! dimensions, a blocked matrix-product brute force for large ones, both parallel (rayon).

use ndarray::{s, Array1, ArrayView2, Axis};
use rayon::prelude::*;

use crate::kdtree::KdTree;

/// Dimension up to which [`Search::Auto`] uses the kd-tree. Provisional: not yet measured
/// on 5k-vertex pairs; `examples/zoomout_bench.rs` prints both strategies per dimension
/// to set it (see docs/algorithm.md).
pub const KD_TREE_MAX_DIM: usize = 48;

/// Queries per block of the brute force (a block of distances is `BLOCK × n` values).
const BLOCK: usize = 128;

/// How nearest neighbours are found. Every strategy is exact.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Search {
    /// kd-tree up to [`KD_TREE_MAX_DIM`] dimensions, brute force above.
    #[default]
    Auto,
    /// Always the kd-tree.
    KdTree,
    /// Always the blocked brute force (`‖x‖² − 2 q·x` by matrix products).
    BruteForce,
}

/// For each row of `queries`, the index of the nearest row of `targets` (squared Euclidean
/// distance). Both have the same number of columns; `targets` has at least one row.
pub fn nearest_rows(
    targets: ArrayView2<'_, f64>,
    queries: ArrayView2<'_, f64>,
    search: Search,
) -> Vec<usize> {
    let use_tree = match search {
        Search::Auto => targets.ncols() <= KD_TREE_MAX_DIM,
        Search::KdTree => true,
        Search::BruteForce => false,
    };
    if use_tree {
        let tree = KdTree::new(targets);
        let rows: Vec<_> = queries.outer_iter().collect();
        rows.par_iter()
            .with_min_len(64)
            .map(|q| match q.as_slice() {
                Some(slice) => tree.nearest(slice).0,
                None => tree.nearest(&q.to_vec()).0,
            })
            .collect()
    } else {
        brute_force(targets, queries)
    }
}

fn brute_force(targets: ArrayView2<'_, f64>, queries: ArrayView2<'_, f64>) -> Vec<usize> {
    let norms: Array1<f64> = targets.outer_iter().map(|r| r.dot(&r)).collect();
    let targets_t = targets.t();
    let n_blocks = queries.nrows().div_ceil(BLOCK);
    (0..n_blocks)
        .into_par_iter()
        .flat_map_iter(|b| {
            let rows = b * BLOCK..((b + 1) * BLOCK).min(queries.nrows());
            let block = queries.slice(s![rows, ..]);
            let products = block.dot(&targets_t);
            products
                .axis_iter(Axis(0))
                .map(|p| argmin(p.iter().zip(&norms).map(|(pq, nx)| nx - 2.0 * pq)))
                .collect::<Vec<_>>()
        })
        .collect()
}

/// Index of the smallest value, the first on ties.
pub(crate) fn argmin(values: impl Iterator<Item = f64>) -> usize {
    let mut best = (0, f64::INFINITY);
    for (i, v) in values.enumerate() {
        if v < best.1 {
            best = (i, v);
        }
    }
    best.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::Array2;

    #[test]
    fn strategies_agree() {
        let mut state = 99u64;
        let mut rnd = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for dim in [2, 7, 60] {
            let t = Array2::from_shape_simple_fn((300, dim), &mut rnd);
            let q = Array2::from_shape_simple_fn((257, dim), &mut rnd);
            let a = nearest_rows(t.view(), q.view(), Search::KdTree);
            let b = nearest_rows(t.view(), q.view(), Search::BruteForce);
            assert_eq!(a, b);
            // Queries equal to targets find themselves.
            let own = nearest_rows(t.view(), t.view(), Search::Auto);
            assert!(own.iter().enumerate().all(|(i, &j)| i == j));
        }
    }
}
