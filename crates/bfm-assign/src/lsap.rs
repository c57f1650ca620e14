//! Dense rectangular linear assignment by shortest augmenting paths (the Jonker–Volgenant
//! family, in the form of Crouse 2016 as used by scipy's `linear_sum_assignment`).

/// Assigns each of the `rows` rows of the row-major `cost` (`rows × cols`, `rows ≤ cols`,
/// finite entries) to a distinct column, minimizing the total cost. Returns the column of
/// each row.
pub(crate) fn assign_rows(cost: &[f64], rows: usize, cols: usize) -> Vec<usize> {
    debug_assert!(rows <= cols && cost.len() == rows * cols);
    const NONE: usize = usize::MAX;
    let mut u = vec![0.0; rows];
    let mut v = vec![0.0; cols];
    let mut col_of_row = vec![NONE; rows];
    let mut row_of_col = vec![NONE; cols];
    let mut path = vec![NONE; cols];
    let mut shortest = vec![f64::INFINITY; cols];
    let mut visited_row = vec![false; rows];
    let mut visited_col = vec![false; cols];
    let mut remaining: Vec<usize> = Vec::with_capacity(cols);
    for current in 0..rows {
        shortest.iter_mut().for_each(|s| *s = f64::INFINITY);
        visited_row.iter_mut().for_each(|s| *s = false);
        visited_col.iter_mut().for_each(|s| *s = false);
        remaining.clear();
        remaining.extend((0..cols).rev());
        let mut min_value = 0.0;
        let mut i = current;
        let sink = loop {
            visited_row[i] = true;
            let row = &cost[i * cols..(i + 1) * cols];
            let mut lowest = f64::INFINITY;
            let mut index = 0;
            for (it, &j) in remaining.iter().enumerate() {
                let reduced = min_value + row[j] - u[i] - v[j];
                if reduced < shortest[j] {
                    path[j] = i;
                    shortest[j] = reduced;
                }
                if shortest[j] < lowest || (shortest[j] == lowest && row_of_col[j] == NONE) {
                    lowest = shortest[j];
                    index = it;
                }
            }
            min_value = lowest;
            let j = remaining.swap_remove(index);
            visited_col[j] = true;
            if row_of_col[j] == NONE {
                break j;
            }
            i = row_of_col[j];
        };
        u[current] += min_value;
        for r in 0..rows {
            if visited_row[r] && r != current {
                u[r] += min_value - shortest[col_of_row[r]];
            }
        }
        for c in 0..cols {
            if visited_col[c] {
                v[c] -= min_value - shortest[c];
            }
        }
        let mut j = sink;
        loop {
            let r = path[j];
            row_of_col[j] = r;
            std::mem::swap(&mut col_of_row[r], &mut j);
            if r == current {
                break;
            }
        }
    }
    col_of_row
}

#[cfg(test)]
mod tests {
    use super::*;

    fn total(cost: &[f64], cols: usize, a: &[usize]) -> f64 {
        a.iter().enumerate().map(|(r, &c)| cost[r * cols + c]).sum()
    }

    /// Minimum over all injective row → column maps, by enumeration.
    fn brute(cost: &[f64], rows: usize, cols: usize) -> f64 {
        fn rec(cost: &[f64], rows: usize, cols: usize, r: usize, used: &mut Vec<bool>) -> f64 {
            if r == rows {
                return 0.0;
            }
            let mut best = f64::INFINITY;
            for c in 0..cols {
                if !used[c] {
                    used[c] = true;
                    best = best.min(cost[r * cols + c] + rec(cost, rows, cols, r + 1, used));
                    used[c] = false;
                }
            }
            best
        }
        rec(cost, rows, cols, 0, &mut vec![false; cols])
    }

    #[test]
    fn optimal_on_small_problems() {
        let mut rng = crate::rng::Lcg(7);
        for (rows, cols) in [
            (1, 1),
            (3, 3),
            (5, 5),
            (4, 6),
            (6, 7),
            (2, 5),
            (7, 7),
            (3, 8),
        ] {
            for _ in 0..20 {
                let cost: Vec<f64> = (0..rows * cols)
                    .map(|_| ((rng.next_u64() >> 40) % 10) as f64)
                    .collect();
                let a = assign_rows(&cost, rows, cols);
                let mut seen = a.clone();
                seen.sort_unstable();
                seen.dedup();
                assert_eq!(seen.len(), rows);
                assert!(a.iter().all(|&c| c < cols));
                assert_eq!(total(&cost, cols, &a), brute(&cost, rows, cols));
            }
        }
    }
}
