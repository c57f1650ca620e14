//! Direct CSR assembly of a weighted graph Laplacian from per-face edge weights.

use nalgebra_sparse::CsrMatrix;

use crate::buckets::{stable_sort_by_key, Buckets};

/// The Laplacian `W` with `W_ab = −Σ w` over every face side joining `a ≠ b` and
/// `W_aa = −Σ_b W_ab`, where `weights[f][c]` is the weight of the side of face `f` opposite
/// corner `c`.
///
/// Sides joining a vertex to itself (possible in intrinsic triangulations) are skipped: they
/// carry no energy. The pattern holds the diagonal and every side, zero-weight ones
/// included. Contributions are bucketed by row in face order and each row is stably sorted,
/// so `W_ab` and `W_ba` are sums of the same terms in the same order: W is exactly
/// symmetric. Runs in linear time (rows are short).
pub(crate) fn weighted_laplacian(
    n: usize,
    faces: &[[u32; 3]],
    weights: &[[f64; 3]],
) -> CsrMatrix<f64> {
    // The two directed entries (row, (column, weight)) of every side, bucketed by row.
    let entries = || {
        faces.iter().zip(weights).flat_map(|(face, w)| {
            (0..6).filter_map(move |k| {
                let c = k / 2;
                let (a, b) = (face[(c + 1) % 3], face[(c + 2) % 3]);
                let (row, col) = if k % 2 == 0 { (a, b) } else { (b, a) };
                (a != b).then_some((row as usize, (col, w[c])))
            })
        })
    };
    let mut rows = Buckets::<(u32, f64)>::new(n, entries);
    let nnz_bound = rows.items.len() / 2 + n;
    let mut offsets = Vec::with_capacity(n + 1);
    offsets.push(0);
    let mut cols = Vec::with_capacity(nnz_bound);
    let mut vals = Vec::with_capacity(nnz_bound);
    // Per row: sort by column, sum duplicates, insert the diagonal.
    for i in 0..n {
        let row = rows.bucket_mut(i);
        stable_sort_by_key(row, |&(c, _)| c);
        let row_start = cols.len();
        let mut diag = None;
        let mut k = 0;
        while k < row.len() {
            let c = row[k].0 as usize;
            let mut sum = 0.0;
            while k < row.len() && row[k].0 as usize == c {
                sum += row[k].1;
                k += 1;
            }
            if diag.is_none() && c > i {
                diag = Some(cols.len());
                cols.push(i);
                vals.push(0.0);
            }
            cols.push(c);
            vals.push(-sum);
        }
        let d = diag.unwrap_or_else(|| {
            cols.push(i);
            vals.push(0.0);
            cols.len() - 1
        });
        vals[d] = -vals[row_start..].iter().sum::<f64>();
        offsets.push(cols.len());
    }
    CsrMatrix::try_from_csr_data(n, n, offsets, cols, vals)
        .expect("rows are sorted and columns in range by construction")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn duplicates_sum_and_loops_are_skipped() {
        // Faces 0 and 1 share side 1–2 (weights 1 and 2); face 2 has two sides 0–3
        // (weights 0.25 and 0.5) and a loop side 0–0 (weight 9, ignored).
        let faces = [[0, 1, 2], [3, 2, 1], [0, 0, 3]];
        let w = [[1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.25, 0.5, 9.0]];
        let m = weighted_laplacian(5, &faces, &w);
        let get = |i, j| m.get_entry(i, j).map(|e| e.into_value());
        assert_eq!(get(1, 2), Some(-3.0));
        assert_eq!(get(2, 1), Some(-3.0));
        assert_eq!(get(0, 3), Some(-0.75));
        assert_eq!(get(0, 0), Some(0.75));
        assert_eq!(get(1, 1), Some(3.0));
        assert_eq!(get(4, 4), Some(0.0)); // isolated vertex: explicit zero diagonal
        assert_eq!(get(0, 1), Some(0.0)); // zero-weight side kept in the pattern
        assert_eq!(m.nnz(), 5 + 2 * 6);
    }
}
