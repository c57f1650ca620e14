//! Exact nearest neighbours among many points of a high-dimensional embedding: a tree of
//! balls around Voronoi cells.
//!
//! The rows of a spectral embedding lie near a two-dimensional surface curled through all
//! `d` coordinates. Cutting them by hyperplanes (a kd-tree, or a ball tree of halves) leaves
//! cells as wide as the whole set; the Voronoi cells of a few spread-out points do not. So
//! the targets are split recursively into the Voronoi cells of [`BRANCH`] of their points
//! (farthest-point samples of the node), down to leaves of at most [`LEAF`] points, and every
//! node keeps its centre `c` and the largest distance `r` of its points from it (a
//! hierarchical k-centres tree, as in the exact search of Fukunaga & Narendra 1975). A query
//! `q` takes the nodes in increasing order of a lower bound of their points' distances, the
//! larger of the ball bound `‖q − c‖ − r` and the distance to the bisector between the
//! node's centre and the query's nearest sibling centre, and stops when that bound exceeds
//! the distance of the best point found: exact, since no point of a node is nearer than its
//! bound. The centres are read in single precision, each distance widened to an interval
//! that holds the true one, and the bounds are loosened by a margin far above their
//! rounding error, so rounding never skips the nearest point.
//!
//! The distances compared are `Σ_l (q_l − x_l)²` in column order, the sums of the brute
//! force ([`crate::brute`]), and ties go to the first index: the result is the brute force's,
//! bit for bit. On the embeddings of an 80 000-vertex pair a query reads a few hundred
//! targets; on a few thousand points the brute force's matrix products are faster
//! ([`crate::search::ball_tree_min_targets`]).

use std::collections::BinaryHeap;

use rayon::prelude::*;

use crate::brute::Rows;

/// Points per leaf, at most.
const LEAF: usize = 48;

/// Children per inner node, at most.
const BRANCH: usize = 16;

/// The bound's rounding margin, relative to the extent of the points around the query.
const MARGIN: f64 = 1e-9;

/// Nodes of at least this many points build their children in parallel.
const PARALLEL: usize = 2048;

/// A node: a ball around a centre holding the points `start..end` (in leaf order).
struct Node {
    radius: f64,
    start: usize,
    end: usize,
    /// The centres of the children less the root's centre, in single precision, one row
    /// each (`children × d`, row-major, contiguous for the query's scan).
    child_centres: Vec<f32>,
    /// The norms of the children's centres less the root's centre (`f64`).
    child_norms: Vec<f64>,
    /// The distances between the children's centres (`children × children`, row-major).
    child_gaps: Vec<f64>,
    /// The Voronoi cells of the node's samples; none for a leaf.
    children: Vec<Node>,
}

/// The targets of a nearest-neighbour search, in a tree of balls (see the module doc).
pub(crate) struct BallTree {
    d: usize,
    /// The targets in leaf order (`n × d`, row-major).
    points: Vec<f64>,
    /// The original row of each stored target.
    ids: Vec<usize>,
    root_centre: Vec<f64>,
    root: Node,
    /// The scale of the single-precision centres (a power of two).
    unit: f64,
}

impl BallTree {
    /// The tree over the rows of `targets` (at least one, at least one column).
    pub(crate) fn new(targets: Rows<'_>) -> Self {
        let (n, d) = (targets.nrows(), targets.ncols());
        let mut rows = vec![0.0; n * d];
        rows.par_chunks_mut(d)
            .enumerate()
            .for_each(|(i, row)| row.iter_mut().zip(targets.row(i)).for_each(|(s, v)| *s = v));
        let mut ids: Vec<usize> = (0..n).collect();
        let mean = mean_of(&rows, d);
        // The single-precision centres are scaled by a power of two that brings the root's
        // radius to about 1 (no overflow or underflow of their squares).
        let radius = rows
            .par_chunks(d)
            .map(|x| squared(x, &mean))
            .reduce(|| 0.0, f64::max)
            .sqrt();
        let unit = if radius > 0.0 && radius.is_finite() {
            2f64.powi(-(radius.log2().ceil().clamp(-1000.0, 1000.0) as i32))
        } else {
            1.0
        };
        let root = build(&rows, d, &mut ids, 0, &mean, (&mean, unit));
        let points: Vec<f64> = ids
            .iter()
            .flat_map(|&i| rows[i * d..(i + 1) * d].iter().copied())
            .collect();
        Self {
            d,
            points,
            ids,
            root_centre: mean,
            root,
            unit,
        }
    }

    /// For each row of `queries` (the targets' column count), the index of its nearest
    /// target (the first on ties), in parallel.
    pub(crate) fn nearest_rows(&self, queries: Rows<'_>) -> Vec<usize> {
        (0..queries.nrows())
            .into_par_iter()
            .with_min_len(32)
            .map_init(
                || Scratch {
                    q: vec![0.0; self.d],
                    q32: vec![0.0; self.d],
                    queue: BinaryHeap::new(),
                    to_centre: vec![(0.0, 0.0); BRANCH],
                },
                |scratch, i| {
                    let q = &mut scratch.q;
                    q.iter_mut().zip(queries.row(i)).for_each(|(s, v)| *s = v);
                    self.nearest(scratch)
                },
            )
            .collect()
    }
}

/// A node waiting in a query's queue, by the lower bound of its points' distances.
struct Pending<'a> {
    bound: f64,
    node: &'a Node,
}

impl PartialEq for Pending<'_> {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other).is_eq()
    }
}

impl Eq for Pending<'_> {}

impl Ord for Pending<'_> {
    /// Reversed: the smallest bound first out of the max-heap (then the first points).
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        other
            .bound
            .total_cmp(&self.bound)
            .then(other.node.start.cmp(&self.node.start))
    }
}

impl PartialOrd for Pending<'_> {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl BallTree {
    /// The original index of the target nearest to `q`: the nodes in increasing order of
    /// their lower bound (best first), until the next bound exceeds the best distance
    /// found; the query is `scratch.q`.
    fn nearest<'a>(&'a self, scratch: &mut Scratch<'a>) -> usize {
        let Scratch {
            q,
            q32,
            queue,
            to_centre,
        } = scratch;
        let q: &[f64] = q;
        let unit = self.unit;
        for ((s, v), o) in q32.iter_mut().zip(q).zip(&self.root_centre) {
            *s = ((v - o) * unit) as f32;
        }
        let to_root = squared(&self.root_centre, q).sqrt();
        // The single-precision distances to the centres: relative rounding `γ` of the sum
        // (twice the `(d + 2) u` of a sum of `d` rounded squares of rounded differences,
        // `u = 2⁻²⁴`), and the rounding of the inputs to single precision, which moves the
        // difference vector by at most `u (‖q‖ + ‖c‖)` (doubled).
        let rounding = f64::from(f32::EPSILON) / 2.0;
        let gamma = 2.0 * (self.d as f64 + 2.0) * rounding;
        let shift = 2.0 * rounding;
        // Far below the scaled root radius (about 1): covers underflow.
        let floor = 1e-15;
        let slack = MARGIN * (to_root + self.root.radius);
        // Below the rounding of a squared distance among these points.
        let tiny = slack * slack;
        let mut best = (usize::MAX, f64::INFINITY);
        queue.clear();
        queue.push(Pending {
            bound: to_root - self.root.radius,
            node: &self.root,
        });
        while let Some(Pending { bound, node }) = queue.pop() {
            if bound - slack > best.1.sqrt() {
                break;
            }
            if node.children.is_empty() {
                let d = self.d;
                for p in node.start..node.end {
                    let x = &self.points[p * d..(p + 1) * d];
                    if squared(x, q) * (1.0 - MARGIN) - tiny > best.1 {
                        continue;
                    }
                    if let Some(squared) = distance_at_most(x, q, best.1) {
                        let id = self.ids[p];
                        if squared < best.1 || id < best.0 {
                            best = (id, squared);
                        }
                    }
                }
                continue;
            }
            let b = node.children.len();
            let to_centre = &mut to_centre[..b];
            for ((t, centre), &c_norm) in to_centre
                .iter_mut()
                .zip(node.child_centres.chunks_exact(self.d))
                .zip(&node.child_norms)
            {
                let s = f64::from(lane_squared(centre, &q32[..]));
                let widen = shift * (to_root + c_norm) * unit + floor;
                // The true distance lies in `[lower, upper]` (nothing known when the
                // single-precision square overflows).
                *t = if s.is_finite() {
                    let lower = ((s / (1.0 + gamma)).sqrt() - widen).max(0.0);
                    let upper = (s / (1.0 - gamma)).sqrt() + widen;
                    (lower / unit, upper / unit)
                } else {
                    (0.0, f64::INFINITY)
                };
            }
            let nearest = (0..b)
                .min_by(|&i, &j| to_centre[i].1.total_cmp(&to_centre[j].1))
                .unwrap_or(0);
            let near = to_centre[nearest].1;
            for (i, child) in node.children.iter().enumerate() {
                let (lower, upper) = to_centre[i];
                let ball = lower - child.radius;
                // The cell's points are on the far side of the bisector between its centre
                // and the query's nearest centre (up to the rounding of the assignment).
                let gap = node.child_gaps[i * b + nearest];
                let plane = if i == nearest || gap <= 0.0 {
                    f64::NEG_INFINITY
                } else {
                    let rounding =
                        MARGIN * (upper * upper + near * near + child.radius * child.radius) / gap;
                    (lower * lower - near * near) / (2.0 * gap) - rounding
                };
                let bound = ball.max(plane).max(bound);
                if bound - slack <= best.1.sqrt() {
                    queue.push(Pending { bound, node: child });
                }
            }
        }
        best.0
    }
}

/// The buffers of one thread's queries.
struct Scratch<'a> {
    q: Vec<f64>,
    /// The query less the root's centre, in single precision.
    q32: Vec<f32>,
    queue: BinaryHeap<Pending<'a>>,
    /// Per child of the node at hand, bounds `(lower, upper)` of its centre's distance.
    to_centre: Vec<(f64, f64)>,
}

/// `Σ_l (x_l − q_l)²` in column order when it is at most `best` (ties included), `None`
/// once a partial sum exceeds it (partial sums of non-negative terms never decrease, in
/// floating point too).
fn distance_at_most(x: &[f64], q: &[f64], best: f64) -> Option<f64> {
    let mut sum = 0.0;
    for (xs, qs) in x.chunks(8).zip(q.chunks(8)) {
        for (a, b) in xs.iter().zip(qs) {
            sum += (a - b) * (a - b);
        }
        if sum > best {
            return None;
        }
    }
    Some(sum)
}

/// `‖a − b‖²` summed in eight interleaved lanes (vectorized; not in column order, so
/// within a relative `d · 2⁻⁵²` or so of the column-order sum).
fn squared(a: &[f64], b: &[f64]) -> f64 {
    lane_squared(a, b)
}

/// `‖a − b‖²` in eight interleaved lanes, in the precision of the inputs.
fn lane_squared<T>(a: &[T], b: &[T]) -> T
where
    T: Copy
        + Default
        + std::ops::Add<Output = T>
        + std::ops::Sub<Output = T>
        + std::ops::Mul<Output = T>,
{
    let mut lanes = [T::default(); 8];
    let (ac, bc) = (a.chunks_exact(8), b.chunks_exact(8));
    let mut tail = T::default();
    for (&x, &y) in ac.remainder().iter().zip(bc.remainder()) {
        tail = tail + (x - y) * (x - y);
    }
    for (x, y) in ac.zip(bc) {
        for l in 0..8 {
            lanes[l] = lanes[l] + (x[l] - y[l]) * (x[l] - y[l]);
        }
    }
    lanes.iter().fold(T::default(), |s, &v| s + v) + tail
}

/// The mean of the rows of `rows` (`d` columns, row-major, at least one row).
fn mean_of(rows: &[f64], d: usize) -> Vec<f64> {
    let mut mean = vec![0.0; d];
    for row in rows.chunks_exact(d) {
        mean.iter_mut().zip(row).for_each(|(m, v)| *m += v);
    }
    let n = (rows.len() / d) as f64;
    mean.iter_mut().for_each(|m| *m /= n);
    mean
}

/// The node around `centre` over the rows `ids` of `rows` (`d` columns), whose first id is
/// the point `start` of the leaf order; reorders `ids` so that every node below holds a
/// contiguous range. An inner node's children are the Voronoi cells of [`BRANCH`]
/// farthest-point samples of its points (the first the point farthest from `centre`), each
/// around its sample.
fn build(
    rows: &[f64],
    d: usize,
    ids: &mut [usize],
    start: usize,
    centre: &[f64],
    (origin, unit): (&[f64], f64),
) -> Node {
    let row = |i: usize| &rows[i * d..(i + 1) * d];
    // The point farthest from the centre (the first sample) and its distance, the radius.
    let (mut far, radius) = ids
        .iter()
        .map(|&i| squared(row(i), centre))
        .enumerate()
        .fold(
            (0, 0.0f64),
            |(k, r), (j, s)| if s > r { (j, s) } else { (k, r) },
        );
    let radius = radius.sqrt();
    let end = start + ids.len();
    let leaf = || Node {
        radius,
        start,
        end,
        child_centres: Vec::new(),
        child_norms: Vec::new(),
        child_gaps: Vec::new(),
        children: Vec::new(),
    };
    if ids.len() <= LEAF {
        return leaf();
    }
    // Farthest-point samples, with every point's nearest sample so far.
    let mut nearest = vec![(f64::INFINITY, 0usize); ids.len()];
    let mut samples = Vec::with_capacity(BRANCH);
    while samples.len() < BRANCH {
        let s = ids[far];
        let cell = samples.len();
        samples.push(s);
        let (mut farthest, mut gap) = (far, -1.0);
        for (k, &i) in ids.iter().enumerate() {
            let dist = squared(row(i), row(s));
            if dist < nearest[k].0 {
                nearest[k] = (dist, cell);
            }
            if nearest[k].0 > gap {
                (farthest, gap) = (k, nearest[k].0);
            }
        }
        if gap <= 0.0 {
            break; // every point coincides with a sample
        }
        far = farthest;
    }
    if samples.len() < 2 {
        return leaf(); // all points coincide
    }
    // The cells in sample order, each contiguous (a stable counting sort).
    let mut counts = vec![0usize; samples.len() + 1];
    for &(_, cell) in &nearest {
        counts[cell + 1] += 1;
    }
    for c in 1..counts.len() {
        counts[c] += counts[c - 1];
    }
    let mut sorted = vec![0usize; ids.len()];
    let mut next = counts.clone();
    for (k, &(_, cell)) in nearest.iter().enumerate() {
        sorted[next[cell]] = ids[k];
        next[cell] += 1;
    }
    ids.copy_from_slice(&sorted);
    let mut cells = Vec::with_capacity(samples.len());
    let mut rest = &mut *ids;
    for (c, &s) in samples.iter().enumerate() {
        let (cell, tail) = rest.split_at_mut(counts[c + 1] - counts[c]);
        cells.push((cell, start + counts[c], row(s)));
        rest = tail;
    }
    let child_centres: Vec<f32> = samples
        .iter()
        .flat_map(|&s| {
            row(s)
                .iter()
                .zip(origin)
                .map(move |(v, o)| ((v - o) * unit) as f32)
        })
        .collect();
    let child_norms: Vec<f64> = samples
        .iter()
        .map(|&s| squared(row(s), origin).sqrt())
        .collect();
    let child_gaps: Vec<f64> = samples
        .iter()
        .flat_map(|&a| samples.iter().map(move |&b| (a, b)))
        .map(|(a, b)| squared(row(a), row(b)).sqrt())
        .collect();
    let children = if end - start >= PARALLEL {
        cells
            .into_par_iter()
            .map(|(cell, first, c)| build(rows, d, cell, first, c, (origin, unit)))
            .collect()
    } else {
        cells
            .into_iter()
            .map(|(cell, first, c)| build(rows, d, cell, first, c, (origin, unit)))
            .collect()
    };
    Node {
        radius,
        start,
        end,
        child_centres,
        child_norms,
        child_gaps,
        children,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brute::nearest_rows_brute_force;
    use ndarray::Array2;

    /// Points near a curled surface in `d` dimensions: `sin`/`cos` of two parameters at
    /// increasing frequencies, plus noise.
    fn surface(n: usize, d: usize, seed: u64) -> Array2<f64> {
        let mut rnd = crate::tests::uniform(seed);
        let params: Vec<(f64, f64)> = (0..n).map(|_| (rnd() * 6.0, rnd() * 3.0)).collect();
        Array2::from_shape_fn((n, d), |(i, l)| {
            let (u, v) = params[i];
            let f = 1.0 + (l / 2) as f64;
            let wave = if l % 2 == 0 {
                (f * u).sin()
            } else {
                (f * v).cos()
            };
            wave / f.sqrt() + 0.01 * (rnd() - 0.5)
        })
    }

    #[test]
    fn equals_the_brute_force() {
        for (n, d) in [(1, 3), (5, 2), (17, 1), (700, 3), (5000, 20), (900, 60)] {
            let t = surface(n, d, 1 + d as u64);
            let q = surface(400, d, 2 + d as u64);
            let (tr, qr) = (Rows::new(t.view()), Rows::new(q.view()));
            let tree = BallTree::new(tr);
            assert_eq!(
                tree.nearest_rows(qr),
                nearest_rows_brute_force(tr, qr),
                "{n} × {d}"
            );
            // Each target finds itself.
            let own = tree.nearest_rows(tr);
            assert!(own.iter().enumerate().all(|(i, &j)| i == j));
        }
    }

    #[test]
    fn any_magnitude_finds_the_same_neighbours() {
        let t = surface(3000, 24, 5);
        let q = surface(300, 24, 6);
        let unit = BallTree::new(Rows::new(t.view())).nearest_rows(Rows::new(q.view()));
        assert_eq!(
            unit,
            nearest_rows_brute_force(Rows::new(t.view()), Rows::new(q.view()))
        );
        // Powers of two, so that the double-precision distances scale exactly; the
        // single-precision squares of 2⁸⁰ overflow, those of 2⁻¹⁰⁰ underflow.
        for scale in [
            2f64.powi(80),
            2f64.powi(-100),
            2f64.powi(500),
            2f64.powi(-500),
        ] {
            let (ts, qs) = (&t * scale, &q * scale);
            let found = BallTree::new(Rows::new(ts.view())).nearest_rows(Rows::new(qs.view()));
            assert_eq!(found, unit, "scale {scale}");
        }
        // Queries far outside the targets (not so far that the double-precision distances
        // of different targets round to the same value).
        let far = &q * 100.0;
        let (tr, fr) = (Rows::new(t.view()), Rows::new(far.view()));
        assert_eq!(
            BallTree::new(tr).nearest_rows(fr),
            nearest_rows_brute_force(tr, fr)
        );
    }

    #[test]
    fn appended_columns_are_searched_too() {
        let t = surface(800, 12, 3);
        let q = surface(300, 12, 4);
        let (th, tt) = (t.slice(ndarray::s![.., ..9]), t.slice(ndarray::s![.., 9..]));
        let (qh, qt) = (q.slice(ndarray::s![.., ..9]), q.slice(ndarray::s![.., 9..]));
        let (tr, qr) = (Rows::with_tail(th, tt), Rows::with_tail(qh, qt));
        let whole = nearest_rows_brute_force(Rows::new(t.view()), Rows::new(q.view()));
        assert_eq!(BallTree::new(tr).nearest_rows(qr), whole);
    }

    #[test]
    fn ties_go_to_the_first_index_far_from_the_origin() {
        // Every target three times, the whole set far from the origin.
        let base = surface(200, 30, 9);
        let t = Array2::from_shape_fn((600, 30), |(i, l)| 1e6 + base[[i % 200, l]]);
        let q = Array2::from_shape_fn((200, 30), |(i, l)| 1e6 + base[[i, l]] + 1e-4);
        let (tr, qr) = (Rows::new(t.view()), Rows::new(q.view()));
        let found = BallTree::new(tr).nearest_rows(qr);
        assert_eq!(found, nearest_rows_brute_force(tr, qr));
        assert!(found.iter().all(|&j| j < 200));
        // All targets equal: the first.
        let same = Array2::from_elem((50, 4), 2.5);
        let one = Array2::from_elem((3, 4), 1.0);
        let found = BallTree::new(Rows::new(same.view())).nearest_rows(Rows::new(one.view()));
        assert_eq!(found, vec![0, 0, 0]);
        let found = BallTree::new(Rows::new(same.view())).nearest_rows(Rows::new(same.view()));
        assert!(found.iter().all(|&j| j == 0));
    }
}
