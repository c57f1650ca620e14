//! Dense products over many rows, split across threads.
//!
//! The pipeline keeps OpenBLAS on one thread (its idle threads spin and take the cores
//! from rayon), so a tall product such as `Φ Cᵀ` (thousands of vertices by `k`) would use
//! one core; these split its rows in two halves on rayon's pool, recursively while a half
//! has at least [`PARALLEL_ROWS`] rows.

use ndarray::{concatenate, s, Array2, ArrayView2, Axis};

/// Rows below which a product is computed in one piece.
pub const PARALLEL_ROWS: usize = 1024;

/// `a · b`, its rows computed in parallel.
pub fn par_dot(a: ArrayView2<'_, f64>, b: ArrayView2<'_, f64>) -> Array2<f64> {
    let rows = a.nrows();
    if rows < 2 * PARALLEL_ROWS {
        return a.dot(&b);
    }
    let (top, bottom) = a.split_at(Axis(0), rows / 2);
    let (x, y) = rayon::join(|| par_dot(top, b), || par_dot(bottom, b));
    concatenate![Axis(0), x, y]
}

/// `aᵀ · b` for `a` and `b` with the same (many) rows: the sum of the products of row
/// blocks, computed in parallel.
pub fn par_dot_tn(a: ArrayView2<'_, f64>, b: ArrayView2<'_, f64>) -> Array2<f64> {
    let rows = a.nrows();
    assert_eq!(rows, b.nrows(), "aᵀ b needs as many rows in a as in b");
    if rows < 2 * PARALLEL_ROWS {
        return a.t().dot(&b);
    }
    let half = rows / 2;
    let (x, y) = rayon::join(
        || par_dot_tn(a.slice(s![..half, ..]), b.slice(s![..half, ..])),
        || par_dot_tn(a.slice(s![half.., ..]), b.slice(s![half.., ..])),
    );
    x + y
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn split_products_equal_the_plain_ones() {
        let a = Array2::from_shape_fn((5 * PARALLEL_ROWS + 3, 7), |(i, j)| {
            ((i * 31 + j * 17) % 23) as f64 / 23.0 - 0.5
        });
        let b = Array2::from_shape_fn((7, 4), |(i, j)| (i as f64 - 2.0 * j as f64) / 7.0);
        let tall = Array2::from_shape_fn((a.nrows(), 3), |(i, j)| ((i + 5 * j) % 13) as f64);
        let close = |x: &Array2<f64>, y: &Array2<f64>| {
            x.dim() == y.dim()
                && (x - y)
                    .iter()
                    .all(|d| d.abs() < 1e-9 * (1.0 + y.len() as f64))
        };
        assert!(close(&par_dot(a.view(), b.view()), &a.dot(&b)));
        assert!(close(&par_dot_tn(a.view(), tall.view()), &a.t().dot(&tall)));
        // Small products are the plain ones exactly.
        let small = a.slice(s![..10, ..]);
        assert_eq!(par_dot(small, b.view()), small.dot(&b));
    }
}
