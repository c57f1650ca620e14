//! An exact kd-tree for points of any dimension (chosen at run time).
//!
//! Splits on the dimension of largest spread at the median, leaves of up to [`LEAF`]
//! points stored contiguously; queries use incremental distances to the cells (Arya & Mount
//! 1993) and early abandoning inside leaves.

use ndarray::ArrayView2;

const LEAF: usize = 12;

enum Node {
    Leaf {
        start: usize,
        end: usize,
    },
    Split {
        dim: usize,
        value: f64,
        left: usize,
        right: usize,
    },
}

/// A kd-tree over the rows of a matrix.
pub struct KdTree {
    dim: usize,
    /// Points in leaf order, row-major.
    points: Vec<f64>,
    /// Original row of each stored point.
    ids: Vec<usize>,
    nodes: Vec<Node>,
}

impl KdTree {
    /// Builds the tree over the rows of `points` (`n × d`, `n ≥ 1`).
    pub fn new(points: ArrayView2<'_, f64>) -> Self {
        let (n, dim) = points.dim();
        let mut ids: Vec<usize> = (0..n).collect();
        let mut nodes = Vec::with_capacity(2 * n / LEAF + 1);
        build(&points, &mut ids, 0, n, &mut nodes);
        let mut stored = Vec::with_capacity(n * dim);
        for &i in &ids {
            stored.extend(points.row(i).iter());
        }
        Self {
            dim,
            points: stored,
            ids,
            nodes,
        }
    }

    /// The row nearest to `query` (smallest index among exact ties within a leaf, otherwise
    /// the first found) and its squared distance.
    pub fn nearest(&self, query: &[f64]) -> (usize, f64) {
        let mut best = (usize::MAX, f64::INFINITY);
        let mut offsets = vec![0.0; self.dim];
        self.search(0, query, &mut offsets, 0.0, &mut best);
        (self.ids[best.0], best.1)
    }

    fn search(&self, node: usize, q: &[f64], off: &mut [f64], rd: f64, best: &mut (usize, f64)) {
        match self.nodes[node] {
            Node::Leaf { start, end } => {
                for p in start..end {
                    let row = &self.points[p * self.dim..(p + 1) * self.dim];
                    let mut d = 0.0;
                    for (a, b) in row.chunks(8).zip(q.chunks(8)) {
                        d += a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>();
                        if d > best.1 {
                            break;
                        }
                    }
                    if d < best.1
                        || (d == best.1
                            && self.ids[p] < self.ids.get(best.0).copied().unwrap_or(usize::MAX))
                    {
                        *best = (p, d);
                    }
                }
            }
            Node::Split {
                dim,
                value,
                left,
                right,
            } => {
                let diff = q[dim] - value;
                let (near, far) = if diff <= 0.0 {
                    (left, right)
                } else {
                    (right, left)
                };
                self.search(near, q, off, rd, best);
                let old = off[dim];
                let far_rd = rd - old * old + diff * diff;
                if far_rd <= best.1 {
                    off[dim] = diff;
                    self.search(far, q, off, far_rd, best);
                    off[dim] = old;
                }
            }
        }
    }
}

fn build(
    points: &ArrayView2<'_, f64>,
    ids: &mut [usize],
    start: usize,
    end: usize,
    nodes: &mut Vec<Node>,
) -> usize {
    let here = nodes.len();
    let slice = &mut ids[start..end];
    if slice.len() <= LEAF {
        nodes.push(Node::Leaf { start, end });
        return here;
    }
    let d = points.ncols();
    let mut lo = vec![f64::INFINITY; d];
    let mut hi = vec![f64::NEG_INFINITY; d];
    for &i in slice.iter() {
        for (k, &v) in points.row(i).iter().enumerate() {
            lo[k] = lo[k].min(v);
            hi[k] = hi[k].max(v);
        }
    }
    let dim = (0..d)
        .max_by(|&a, &b| (hi[a] - lo[a]).total_cmp(&(hi[b] - lo[b])))
        .unwrap_or(0);
    if hi[dim] <= lo[dim] {
        // All points coincide: one leaf.
        nodes.push(Node::Leaf { start, end });
        return here;
    }
    let mid = slice.len() / 2;
    slice.select_nth_unstable_by(mid, |&a, &b| points[[a, dim]].total_cmp(&points[[b, dim]]));
    let value = points[[slice[mid], dim]];
    nodes.push(Node::Leaf { start, end }); // placeholder, replaced below
    let left = build(points, ids, start, start + mid, nodes);
    let right = build(points, ids, start + mid, end, nodes);
    nodes[here] = Node::Split {
        dim,
        value,
        left,
        right,
    };
    here
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::Array2;

    #[test]
    fn matches_brute_force() {
        let mut rnd = crate::tests::uniform(12345);
        for dim in [1, 3, 10] {
            let pts = Array2::from_shape_simple_fn((500, dim), &mut rnd);
            let tree = KdTree::new(pts.view());
            for _ in 0..100 {
                let q: Vec<f64> = (0..dim).map(|_| rnd()).collect();
                let (got, d) = tree.nearest(&q);
                let dist = |i: usize| {
                    pts.row(i)
                        .iter()
                        .zip(&q)
                        .map(|(a, b)| (a - b) * (a - b))
                        .sum::<f64>()
                };
                let best = (0..500)
                    .min_by(|&a, &b| dist(a).total_cmp(&dist(b)))
                    .unwrap();
                assert_eq!(got, best);
                assert!((d - dist(best)).abs() < 1e-12);
            }
        }
    }
}
