//! Z-buffered rasterization of triangles with interpolated colors into a sample buffer.

use crate::color::Rgb;
use crate::image::Image;

/// A triangle corner in sample coordinates: `x` right, `y` down (sample centres at
/// half-integers), `depth` larger = farther, `color` already lit (0–255 per channel).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Corner {
    pub x: f64,
    pub y: f64,
    pub depth: f64,
    pub color: [f64; 3],
}

/// Color and depth samples of one tile.
pub(crate) struct Samples {
    width: usize,
    height: usize,
    color: Vec<Rgb>,
    depth: Vec<f32>,
}

impl Samples {
    /// A `width × height` buffer of `background` at infinite depth.
    pub(crate) fn new(width: usize, height: usize, background: Rgb) -> Self {
        Self {
            width,
            height,
            color: vec![background; width * height],
            depth: vec![f32::INFINITY; width * height],
        }
    }

    /// Makes this a `width × height` buffer of `background` at infinite depth, reusing
    /// the allocation.
    pub(crate) fn reset(&mut self, width: usize, height: usize, background: Rgb) {
        let n = width * height;
        self.width = width;
        self.height = height;
        self.color.clear();
        self.color.resize(n, background);
        self.depth.clear();
        self.depth.resize(n, f32::INFINITY);
    }

    pub(crate) fn width(&self) -> usize {
        self.width
    }

    pub(crate) fn height(&self) -> usize {
        self.height
    }

    /// Draws a triangle: every sample whose centre is inside (top-left fill rule, so that
    /// triangles sharing an edge cover each sample once) and nearer than what is there
    /// takes the barycentric interpolation of the corner colors.
    pub(crate) fn draw(&mut self, corners: [Corner; 3]) {
        let Some(tri) = Setup::new(corners) else {
            return;
        };
        let [a, b, c] = &tri.corners;
        let Some((x0, x1)) = span(a.x.min(b.x).min(c.x), a.x.max(b.x).max(c.x), self.width) else {
            return;
        };
        let Some((y0, y1)) = span(a.y.min(b.y).min(c.y), a.y.max(b.y).max(c.y), self.height) else {
            return;
        };
        for y in y0..=y1 {
            let rows = tri.rows(y as f64 + 0.5);
            let row = y * self.width;
            for x in x0..=x1 {
                let Some(l) = tri.weights_in_row(&rows, x as f64 + 0.5) else {
                    continue;
                };
                let depth = (l[0] * a.depth + l[1] * b.depth + l[2] * c.depth) as f32;
                let i = row + x;
                if depth < self.depth[i] {
                    self.depth[i] = depth;
                    // Rounds: the lit colors are never negative.
                    let channel = |ch: usize| {
                        let v = l[0] * a.color[ch] + l[1] * b.color[ch] + l[2] * c.color[ch];
                        (v.clamp(0.0, 255.0) + 0.5) as u8
                    };
                    self.color[i] = [channel(0), channel(1), channel(2)];
                }
            }
        }
    }

    /// Averages each `factor × factor` block of samples into one pixel of `image`, the
    /// tile's top-left pixel being `(x0, y0)`.
    pub(crate) fn resolve(&self, factor: usize, image: &mut Image, x0: u32, y0: u32) {
        let out_width = self.width / factor;
        let n = (factor * factor) as u32;
        for py in 0..self.height / factor {
            let row = image.row_mut(x0, y0 + py as u32, out_width as u32);
            for px in 0..out_width {
                let mut sum = [0u32; 3];
                for sy in py * factor..(py + 1) * factor {
                    let start = sy * self.width + px * factor;
                    for sample in &self.color[start..start + factor] {
                        for ch in 0..3 {
                            sum[ch] += u32::from(sample[ch]);
                        }
                    }
                }
                for ch in 0..3 {
                    row[3 * px + ch] = ((sum[ch] + n / 2) / n) as u8;
                }
            }
        }
    }
}

/// A positively oriented triangle ready for inside tests.
struct Setup {
    corners: [Corner; 3],
    inv_area: f64,
    /// Edge `k` is opposite corner `k`; its function is corner `k`'s barycentric weight
    /// times twice the area.
    edges: [Edge; 3],
}

impl Setup {
    /// `None` for degenerate (zero or non-finite area) triangles.
    fn new(corners: [Corner; 3]) -> Option<Self> {
        let [a, mut b, mut c] = corners;
        let mut area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
        if !(area.is_finite() && area.abs() > 1e-12) {
            return None;
        }
        if area < 0.0 {
            std::mem::swap(&mut b, &mut c);
            area = -area;
        }
        let corners = [a, b, c];
        let edges = [0, 1, 2].map(|k| Edge::new(&corners[(k + 1) % 3], &corners[(k + 2) % 3]));
        Some(Self {
            corners,
            inv_area: 1.0 / area,
            edges,
        })
    }

    /// The per-row parts of the edge functions at sample row centre `y`.
    fn rows(&self, y: f64) -> [f64; 3] {
        self.edges.map(|e| e.row(y))
    }

    /// Barycentric coordinates of `(x, y)` if it is covered, `rows` being
    /// [`Setup::rows`]`(y)`.
    #[inline]
    fn weights_in_row(&self, rows: &[f64; 3], x: f64) -> Option<[f64; 3]> {
        let [e0, e1, e2] = &self.edges;
        let w0 = e0.at(rows[0], x);
        if !e0.admits(w0) {
            return None;
        }
        let w1 = e1.at(rows[1], x);
        if !e1.admits(w1) {
            return None;
        }
        let w2 = e2.at(rows[2], x);
        if !e2.admits(w2) {
            return None;
        }
        Some([w0 * self.inv_area, w1 * self.inv_area, w2 * self.inv_area])
    }

    /// Barycentric coordinates of `(x, y)` if it is covered.
    #[cfg(test)]
    fn weights(&self, x: f64, y: f64) -> Option<[f64; 3]> {
        self.weights_in_row(&self.rows(y), x)
    }
}

/// The edge function of a directed edge `p → q`: twice the signed area of `(p, q, s)`,
/// positive on the interior side of a positively oriented triangle.
///
/// It is evaluated from the lexicographically smaller endpoint and negated if that is `q`,
/// so that two triangles sharing an edge compute exactly opposite values and the fill rule
/// gives every sample on the edge to exactly one of them.
#[derive(Debug, Clone, Copy)]
struct Edge {
    origin: (f64, f64),
    delta: (f64, f64),
    sign: f64,
    /// With `y` down and positive orientation, a top edge runs horizontally to the right
    /// and a left edge runs upwards; samples exactly on them are inside.
    top_left: bool,
}

impl Edge {
    fn new(p: &Corner, q: &Corner) -> Self {
        let (dx, dy) = (q.x - p.x, q.y - p.y);
        let top_left = dy < 0.0 || (dy == 0.0 && dx > 0.0);
        let (from, to, sign) = if (p.x, p.y) <= (q.x, q.y) {
            (p, q, 1.0)
        } else {
            (q, p, -1.0)
        };
        Self {
            origin: (from.x, from.y),
            delta: (to.x - from.x, to.y - from.y),
            sign,
            top_left,
        }
    }

    fn row(&self, y: f64) -> f64 {
        self.delta.0 * (y - self.origin.1)
    }

    #[inline]
    fn at(&self, row: f64, x: f64) -> f64 {
        self.sign * (row - self.delta.1 * (x - self.origin.0))
    }

    /// Whether a sample with edge function value `w` is on the inner side (or on the edge
    /// of a top or left edge).
    #[inline]
    fn admits(&self, w: f64) -> bool {
        w > 0.0 || (w == 0.0 && self.top_left)
    }
}

/// Indices `i` in `0..n` whose sample centre `i + 0.5` lies in `[lo, hi]`, if any.
fn span(lo: f64, hi: f64, n: usize) -> Option<(usize, usize)> {
    let first = (lo - 0.5).ceil().max(0.0);
    let last = (hi - 0.5).floor().min(n as f64 - 1.0);
    (first <= last).then_some((first as usize, last as usize))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn corner(x: f64, y: f64, depth: f64, color: f64) -> Corner {
        Corner {
            x,
            y,
            depth,
            color: [color; 3],
        }
    }

    fn covered(s: &Samples) -> usize {
        s.depth.iter().filter(|d| d.is_finite()).count()
    }

    /// How many of `triangles` cover each sample centre of an `n × n` grid.
    fn cover_counts(triangles: &[[Corner; 3]], n: usize) -> Vec<usize> {
        let setups: Vec<Setup> = triangles.iter().filter_map(|t| Setup::new(*t)).collect();
        (0..n * n)
            .map(|i| {
                let (x, y) = ((i % n) as f64 + 0.5, (i / n) as f64 + 0.5);
                setups.iter().filter(|s| s.weights(x, y).is_some()).count()
            })
            .collect()
    }

    #[test]
    fn shared_edges_cover_each_sample_once() {
        // Squares split along a diagonal, with corners on integers (sample centres on the
        // diagonal only) and on half-integers (sample centres on every edge), both
        // windings: every sample of the square is covered exactly once.
        for offset in [0.0, 0.5] {
            let (lo, hi) = (2.0 + offset, 12.0 + offset);
            let p = [
                corner(lo, lo, 0.0, 0.0),
                corner(hi, lo, 0.0, 0.0),
                corner(hi, hi, 0.0, 0.0),
                corner(lo, hi, 0.0, 0.0),
            ];
            for tris in [
                [[p[0], p[1], p[2]], [p[0], p[2], p[3]]],
                [[p[3], p[1], p[0]], [p[3], p[2], p[1]]],
            ] {
                let counts = cover_counts(&tris, 20);
                assert!(counts.iter().all(|&c| c <= 1), "offset {offset}: overlap");
                assert_eq!(counts.iter().sum::<usize>(), 100, "offset {offset}");
            }
        }
    }

    #[test]
    fn slanted_shared_edges_through_sample_centres_cover_once() {
        // A quad split along p0–p2, which passes through the sample centres (2.5, 1.5)
        // and (4.5, 2.5), in both windings.
        let p = [
            corner(0.5, 0.5, 0.0, 0.0),
            corner(6.5, 0.2, 0.0, 0.0),
            corner(6.5, 3.5, 0.0, 0.0),
            corner(0.3, 4.1, 0.0, 0.0),
        ];
        for tris in [
            [[p[0], p[1], p[2]], [p[0], p[2], p[3]]],
            [[p[2], p[1], p[0]], [p[3], p[2], p[0]]],
        ] {
            let counts = cover_counts(&tris, 8);
            assert!(counts.iter().all(|&c| c <= 1));
            assert_eq!(counts[8 + 2], 1);
            assert_eq!(counts[2 * 8 + 4], 1);
        }
    }

    #[test]
    fn half_integer_edges_follow_the_top_left_rule() {
        // Square with sides through sample centres: the top and left rows are in, the
        // bottom and right ones out, so two adjacent squares tile without overlap.
        let mut s = Samples::new(10, 10, [255; 3]);
        let q = [
            corner(1.5, 1.5, 0.0, 0.0),
            corner(5.5, 1.5, 0.0, 0.0),
            corner(5.5, 5.5, 0.0, 0.0),
            corner(1.5, 5.5, 0.0, 0.0),
        ];
        s.draw([q[0], q[1], q[2]]);
        s.draw([q[0], q[3], q[2]]); // opposite winding on purpose
        assert_eq!(covered(&s), 16);
        assert!(s.depth[10 + 1].is_finite() && s.depth[4 * 10 + 4].is_finite());
        assert!(!s.depth[5 * 10 + 5].is_finite() && !s.depth[10 + 5].is_finite());
    }

    #[test]
    fn colors_interpolate_and_resolve_averages() {
        let mut s = Samples::new(4, 2, [0; 3]);
        // Covers the whole buffer; color = 10 · x.
        let big = [
            corner(-1.0, -1.0, 0.0, -10.0),
            corner(9.0, -1.0, 0.0, 90.0),
            corner(-1.0, 9.0, 0.0, -10.0),
        ];
        s.draw(big);
        assert_eq!(s.color[0], [5; 3]);
        assert_eq!(s.color[1], [15; 3]);
        let mut image = Image::new(2, 1, [255; 3]).unwrap();
        s.resolve(2, &mut image, 0, 0);
        assert_eq!(image.pixel(0, 0), Some([10; 3]));
    }

    #[test]
    fn degenerate_and_offscreen_triangles_draw_nothing() {
        let mut s = Samples::new(8, 8, [0; 3]);
        s.draw([
            corner(1.0, 1.0, 0.0, 0.0),
            corner(5.0, 5.0, 0.0, 0.0),
            corner(3.0, 3.0, 0.0, 0.0),
        ]);
        s.draw([
            corner(-9.0, 1.0, 0.0, 0.0),
            corner(-5.0, 1.0, 0.0, 0.0),
            corner(-7.0, 6.0, 0.0, 0.0),
        ]);
        s.draw([
            corner(f64::NAN, 1.0, 0.0, 0.0),
            corner(5.0, 1.0, 0.0, 0.0),
            corner(3.0, 6.0, 0.0, 0.0),
        ]);
        assert_eq!(covered(&s), 0);
    }
}
