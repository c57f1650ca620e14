//! Exact nearest-neighbour search between the rows of two matrices: a kd-tree for small
//! dimensions, a blocked matrix-product brute force (module `brute`) for large ones, a tree
//! of balls (module `balltree`) for many points, all parallel (rayon).

use ndarray::ArrayView2;
use rayon::prelude::*;

use crate::balltree::BallTree;
use crate::brute::{nearest_rows_brute_force, Rows};
use crate::kdtree::KdTree;

/// The dimension up to which [`Search::Auto`] uses the kd-tree for `n_targets` points: the
/// crossover with the single-precision brute force measured by `examples/zoomout_bench.rs`
/// at 500, 1000, 2000 and 5000 points (docs/algorithm.md). The tree prunes less the fewer
/// the points, so below about 750 the brute force wins at every dimension.
pub fn kd_tree_max_dim(n_targets: usize) -> usize {
    match n_targets {
        0..750 => 0,
        750..1500 => 5,
        1500..4000 => 8,
        _ => 15,
    }
}

/// The number of targets from which [`Search::Auto`] uses the ball tree in `dim` dimensions
/// (above 5): `500 · dim`, the crossover with the brute force (and with the kd-tree from
/// 10 dimensions) measured by `examples/zoomout_bench.rs` at 5 000 to 80 000 points
/// (docs/algorithm.md). The brute force's cost grows with the square of the points, the
/// tree's about linearly, and the tree prunes less the more dimensions.
pub fn ball_tree_min_targets(dim: usize) -> usize {
    if dim <= 5 {
        usize::MAX
    } else {
        500 * dim
    }
}

/// How nearest neighbours are found. Every strategy is exact.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Search {
    /// The ball tree from [`ball_tree_min_targets`] targets, else the kd-tree up to
    /// [`kd_tree_max_dim`] dimensions and the brute force above.
    #[default]
    Auto,
    /// Always the kd-tree.
    KdTree,
    /// Always the blocked brute force (`‖x‖² − 2 q·x` by single-precision matrix products,
    /// candidates the rounding cannot separate re-ranked in double precision).
    BruteForce,
    /// Always the tree of balls around Voronoi cells (best-first, exact): the brute force's
    /// result, bit for bit.
    BallTree,
}

/// For each row of `queries`, the index of the nearest row of `targets` (squared Euclidean
/// distance). Both have the same number of columns; `targets` has at least one row.
pub fn nearest_rows(
    targets: ArrayView2<'_, f64>,
    queries: ArrayView2<'_, f64>,
    search: Search,
) -> Vec<usize> {
    nearest_rows_of(Rows::new(targets), Rows::new(queries), search)
}

/// [`nearest_rows`] of rows that may carry appended columns.
pub(crate) fn nearest_rows_of(targets: Rows<'_>, queries: Rows<'_>, search: Search) -> Vec<usize> {
    let search = match search {
        Search::Auto if targets.nrows() >= ball_tree_min_targets(targets.ncols()) => {
            Search::BallTree
        }
        Search::Auto if targets.ncols() <= kd_tree_max_dim(targets.nrows()) => Search::KdTree,
        Search::Auto => Search::BruteForce,
        other => other,
    };
    match search {
        Search::BruteForce => return nearest_rows_brute_force(targets, queries),
        Search::BallTree => return BallTree::new(targets).nearest_rows(queries),
        _ => {}
    }
    let (targets, queries) = (targets.matrix(), queries.matrix());
    let tree = KdTree::new(targets.view());
    let rows: Vec<_> = queries.outer_iter().collect();
    rows.par_iter()
        .with_min_len(64)
        .map(|q| match q.as_slice() {
            Some(slice) => tree.nearest(slice).0,
            None => tree.nearest(&q.to_vec()).0,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::Array2;

    #[test]
    fn strategies_agree() {
        let mut rnd = crate::tests::uniform(99);
        for dim in [2, 7, 60] {
            let t = Array2::from_shape_simple_fn((300, dim), &mut rnd);
            let q = Array2::from_shape_simple_fn((257, dim), &mut rnd);
            let a = nearest_rows(t.view(), q.view(), Search::KdTree);
            let b = nearest_rows(t.view(), q.view(), Search::BruteForce);
            assert_eq!(a, b);
            assert_eq!(nearest_rows(t.view(), q.view(), Search::BallTree), b);
            // Queries equal to targets find themselves.
            let own = nearest_rows(t.view(), t.view(), Search::Auto);
            assert!(own.iter().enumerate().all(|(i, &j)| i == j));
        }
    }

    /// Uniform random points, where no tree prunes much, and duplicates: every strategy
    /// returns the brute force's indices, the first of equally near targets included.
    #[test]
    fn the_ball_tree_equals_the_brute_force_on_random_and_repeated_points() {
        let mut rnd = crate::tests::uniform(3);
        for (n, dim) in [(2000, 8), (1200, 40), (64, 3)] {
            let base = Array2::from_shape_simple_fn((n / 2, dim), &mut rnd);
            // Every point twice (the second copy a later index), then the queries.
            let t = ndarray::concatenate![ndarray::Axis(0), base, base];
            let q = Array2::from_shape_simple_fn((500, dim), &mut rnd);
            let brute = nearest_rows(t.view(), q.view(), Search::BruteForce);
            assert_eq!(nearest_rows(t.view(), q.view(), Search::BallTree), brute);
            assert!(brute.iter().all(|&j| j < n / 2));
        }
        assert_eq!(ball_tree_min_targets(5), usize::MAX);
        assert_eq!(ball_tree_min_targets(100), 50_000);
    }

    /// The single-precision products cannot tell these targets apart (they differ by 1e-9
    /// relative); the double-precision re-ranking must still find the exact nearest one.
    #[test]
    fn brute_force_is_exact_below_single_precision() {
        let mut rnd = crate::tests::uniform(7);
        let dim = 40;
        let base = Array2::from_shape_simple_fn((50, dim), &mut rnd);
        // Each base row repeated 8 times with tiny perturbations, plus exact duplicates.
        let mut targets = Array2::zeros((base.nrows() * 10, dim));
        for (i, row) in base.outer_iter().enumerate() {
            for copy in 0..10 {
                let mut r = targets.row_mut(i * 10 + copy);
                r.assign(&row);
                if copy < 8 {
                    r.mapv_inplace(|v| v * (1.0 + 1e-9 * (rnd() - 0.5)));
                }
            }
        }
        let queries = Array2::from_shape_fn((300, dim), |(i, l)| {
            base[[i % base.nrows(), l]] * (1.0 + 1e-9 * (rnd() - 0.5))
        });
        let (t, q) = (Rows::new(targets.view()), Rows::new(queries.view()));
        let naive: Vec<usize> = (0..queries.nrows())
            .map(|i| crate::brute::nearest_candidate(t, q, i, 0..targets.nrows()).unwrap())
            .collect();
        let brute = nearest_rows(targets.view(), queries.view(), Search::BruteForce);
        assert_eq!(brute, naive);
    }
}
