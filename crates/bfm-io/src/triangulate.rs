//! Splitting a polygon face into triangles that cover exactly its area.
//!
//! A polygon is triangulated in its best-fit plane, the plane perpendicular to its
//! Newell normal (for a planar polygon, the normal scaled by twice its area; for a
//! slightly warped one, a robust average). Seen from that normal the polygon runs
//! counter-clockwise, so every triangle made of its corners in polygon order keeps the
//! polygon's orientation.
//!
//! - A convex polygon is fan-triangulated from its first corner (`[0, 1, 2]`,
//!   `[0, 2, 3]`, ...), the cheapest choice and the one most writers expect.
//! - A simple non-convex polygon is ear-clipped: a corner whose triangle with its two
//!   neighbours is convex and contains no other corner is cut off, until a triangle is
//!   left. The triangles' areas add up to the polygon's.
//! - A polygon whose corners all lie on a line (or coincide) has no area; it is
//!   fan-triangulated into zero-area triangles, which keeps its vertices connected.
//! - A polygon that crosses or touches itself has no well-defined inside: it is
//!   rejected, as is a non-convex polygon of more than [`MAX_NON_CONVEX_CORNERS`]
//!   corners (ear clipping takes quadratic time).

use bfm_mesh::{Point3, Vector3};

/// The most corners of a non-convex polygon that is ear-clipped.
pub(crate) const MAX_NON_CONVEX_CORNERS: usize = 1000;

/// Relative tolerance: a twice-area or cross product below this times the polygon's
/// squared size counts as zero.
const EPS: f64 = 1e-12;

/// A polygon that crosses or touches itself.
pub(crate) const SELF_INTERSECTING: &str = "it crosses or touches itself";
/// The parts of a polygon cancel out (a symmetric bow tie or figure eight).
pub(crate) const CANCELLING: &str = "it crosses itself (its signed area is zero)";
/// Too many corners for ear clipping.
pub(crate) const TOO_LARGE: &str =
    "it is not convex and has more than 1000 corners (larger polygons are read only if convex)";
/// Ear clipping got stuck (only possible through rounding on nearly degenerate input).
pub(crate) const NO_EAR: &str = "no corner can be cut off (it is nearly degenerate)";

/// Reusable buffers for triangulating many polygons.
#[derive(Default)]
pub(crate) struct Triangulator {
    /// Corner positions in the polygon's plane.
    plane: Vec<[f64; 2]>,
    /// Edge vectors in the plane, for the convexity test.
    edges: Vec<[f64; 2]>,
    /// Polygon positions still to be cut off during ear clipping.
    remaining: Vec<usize>,
}

impl Triangulator {
    /// Appends the triangles of the polygon `corners` (vertex indices into `vertices`,
    /// all valid and distinct, coordinates finite) to `out`, or says why it cannot be
    /// triangulated.
    pub(crate) fn triangulate(
        &mut self,
        vertices: &[Point3<f64>],
        corners: &[u32],
        out: &mut Vec<[u32; 3]>,
    ) -> Result<(), &'static str> {
        let n = corners.len();
        let fan = |out: &mut Vec<[u32; 3]>| {
            out.extend(corners.windows(2).skip(1).map(|w| [corners[0], w[0], w[1]]));
        };
        if n <= 3 {
            fan(out);
            return Ok(());
        }
        // Scaled into [-1, 1] so that no product overflows, whatever the coordinates.
        let scale = corners
            .iter()
            .map(|&c| vertices[c as usize].coords.amax())
            .fold(0.0, f64::max);
        if !(scale > 0.0 && scale.is_finite()) {
            // All corners at the origin (no area), or not finite (not measurable).
            fan(out);
            return Ok(());
        }
        let at = |i: usize| vertices[corners[i] as usize].coords / scale;
        let origin = at(0);
        let mut normal = Vector3::zeros();
        let mut size2 = 0.0_f64;
        for i in 0..n {
            let (a, b) = (at(i) - origin, at((i + 1) % n) - origin);
            normal += a.cross(&b);
            size2 = size2.max(a.norm_squared());
        }
        let tol = EPS * size2;
        let area2 = normal.norm();
        if area2 <= tol || area2.is_nan() {
            // No usable plane: collinear corners have no area (a fan keeps it that
            // way); anything else has parts whose areas cancel.
            let collinear = (2..n).all(|i| {
                let (a, b) = (at(i - 1) - origin, at(i) - origin);
                a.cross(&b).norm() <= tol
            });
            return if collinear {
                fan(out);
                Ok(())
            } else {
                Err(CANCELLING)
            };
        }
        let (u, v) = plane_basis(&normal.normalize());
        self.plane.clear();
        self.plane.extend((0..n).map(|i| {
            let d = at(i) - origin;
            [d.dot(&u), d.dot(&v)]
        }));
        let q = &self.plane;
        if is_convex(q, &mut self.edges, tol) {
            fan(out);
            return Ok(());
        }
        if n > MAX_NON_CONVEX_CORNERS {
            return Err(TOO_LARGE);
        }
        if crosses_itself(q, tol) {
            return Err(SELF_INTERSECTING);
        }
        self.remaining.clear();
        self.remaining.extend(0..n);
        ear_clip(q, &mut self.remaining, tol, |[a, b, c]| {
            out.push([corners[a], corners[b], corners[c]]);
        })
    }
}

/// Two unit vectors spanning the plane perpendicular to the unit `normal`, with
/// `u × v = normal`.
fn plane_basis(normal: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let axis = if normal.x.abs() <= normal.y.abs() && normal.x.abs() <= normal.z.abs() {
        Vector3::x()
    } else if normal.y.abs() <= normal.z.abs() {
        Vector3::y()
    } else {
        Vector3::z()
    };
    let u = axis.cross(normal).normalize();
    (u, normal.cross(&u))
}

/// Twice the signed area of the triangle `a, b, c` (positive if counter-clockwise).
fn orient(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// The sign of `orient`, zero within the tolerance.
fn side(a: [f64; 2], b: [f64; 2], c: [f64; 2], tol: f64) -> i8 {
    let o = orient(a, b, c);
    if o > tol {
        1
    } else if o < -tol {
        -1
    } else {
        0
    }
}

/// Whether the counter-clockwise polygon `q` is convex: it never turns right or back,
/// and it goes around once. Zero-length edges (repeated positions) are ignored.
fn is_convex(q: &[[f64; 2]], edges: &mut Vec<[f64; 2]>, tol: f64) -> bool {
    let n = q.len();
    let edge = |i: usize| {
        let (a, b) = (q[i], q[(i + 1) % n]);
        [b[0] - a[0], b[1] - a[1]]
    };
    edges.clear();
    edges.extend(
        (0..n)
            .map(edge)
            .filter(|e| e[0] * e[0] + e[1] * e[1] > EPS * tol),
    );
    if edges.len() < 3 {
        return false;
    }
    let mut turning = 0.0;
    for (i, e) in edges.iter().enumerate() {
        let f = edges[(i + 1) % edges.len()];
        let cross = e[0] * f[1] - e[1] * f[0];
        let dot = e[0] * f[0] + e[1] * f[1];
        if cross < -tol || (cross <= tol && dot <= 0.0) {
            return false;
        }
        turning += cross.atan2(dot);
    }
    (turning - std::f64::consts::TAU).abs() < 1e-6
}

/// Whether two edges that are not neighbours in the polygon cross or touch.
fn crosses_itself(q: &[[f64; 2]], tol: f64) -> bool {
    let n = q.len();
    (0..n).any(|i| {
        // Edge j is a neighbour of edge i if they share a corner.
        (i + 2..n)
            .filter(|&j| (j + 1) % n != i)
            .any(|j| segments_meet([q[i], q[(i + 1) % n]], [q[j], q[(j + 1) % n]], tol))
    })
}

/// Whether the closed segments `s` and `t` have a point in common.
fn segments_meet(s: [[f64; 2]; 2], t: [[f64; 2]; 2], tol: f64) -> bool {
    let d1 = side(s[0], s[1], t[0], tol);
    let d2 = side(s[0], s[1], t[1], tol);
    let d3 = side(t[0], t[1], s[0], tol);
    let d4 = side(t[0], t[1], s[1], tol);
    if d1 * d2 < 0 && d3 * d4 < 0 {
        return true;
    }
    let within = |p: [f64; 2], seg: [[f64; 2]; 2]| {
        (0..2).all(|k| {
            let (lo, hi) = (seg[0][k].min(seg[1][k]), seg[0][k].max(seg[1][k]));
            p[k] >= lo - tol.sqrt() && p[k] <= hi + tol.sqrt()
        })
    };
    (d1 == 0 && within(t[0], s))
        || (d2 == 0 && within(t[1], s))
        || (d3 == 0 && within(s[0], t))
        || (d4 == 0 && within(s[1], t))
}

/// Whether `p` lies in the closed counter-clockwise triangle `a, b, c`.
fn in_triangle(p: [f64; 2], [a, b, c]: [[f64; 2]; 3], tol: f64) -> bool {
    side(a, b, p, tol) >= 0 && side(b, c, p, tol) >= 0 && side(c, a, p, tol) >= 0
}

/// Ear-clips the simple counter-clockwise polygon `q` whose positions are listed in
/// `remaining`, handing each triangle (as positions in `q`) to `emit`.
fn ear_clip(
    q: &[[f64; 2]],
    remaining: &mut Vec<usize>,
    tol: f64,
    mut emit: impl FnMut([usize; 3]),
) -> Result<(), &'static str> {
    let mut start = 0;
    while remaining.len() > 3 {
        let m = remaining.len();
        let corner = |k: usize| {
            let idx = [
                remaining[(k + m - 1) % m],
                remaining[k],
                remaining[(k + 1) % m],
            ];
            (idx, idx.map(|i| q[i]))
        };
        let is_ear = |k: usize| {
            let (idx, tri) = corner(k);
            side(tri[0], tri[1], tri[2], tol) > 0
                && remaining.iter().all(|&r| {
                    idx.contains(&r) || tri.contains(&q[r]) || !in_triangle(q[r], tri, tol)
                })
        };
        // A straight corner (its triangle has no area) is cut off only when no proper
        // ear exists: it removes a corner without changing the area.
        let is_straight = |k: usize| {
            let (_, tri) = corner(k);
            side(tri[0], tri[1], tri[2], tol) == 0
        };
        let order = (0..m).map(|s| (start + s) % m);
        let Some(k) = order
            .clone()
            .find(|&k| is_ear(k))
            .or_else(|| order.clone().find(|&k| is_straight(k)))
        else {
            return Err(NO_EAR);
        };
        emit(corner(k).0);
        remaining.remove(k);
        start = k % remaining.len();
    }
    emit([remaining[0], remaining[1], remaining[2]]);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn triangulate(points: &[[f64; 3]]) -> Result<Vec<[u32; 3]>, &'static str> {
        let vertices: Vec<_> = points.iter().map(|&p| Point3::from(p)).collect();
        let corners: Vec<u32> = (0..points.len() as u32).collect();
        let mut out = Vec::new();
        Triangulator::default().triangulate(&vertices, &corners, &mut out)?;
        assert_eq!(out.len(), points.len() - 2);
        Ok(out)
    }

    /// Signed area of the triangles about +z, and the sum of their absolute areas.
    fn areas(points: &[[f64; 3]], triangles: &[[u32; 3]]) -> (f64, f64) {
        let p = |i: u32| [points[i as usize][0], points[i as usize][1]];
        triangles.iter().fold((0.0, 0.0), |(s, a), &[i, j, k]| {
            let o = orient(p(i), p(j), p(k)) / 2.0;
            (s + o, a + o.abs())
        })
    }

    fn flat(points: &[[f64; 2]]) -> Vec<[f64; 3]> {
        points.iter().map(|&[x, y]| [x, y, 0.0]).collect()
    }

    #[test]
    fn convex_polygons_keep_the_fan() {
        let hexagon = flat(&[
            [2.0, 0.0],
            [3.0, 1.0],
            [3.0, 2.0],
            [2.0, 3.0],
            [0.0, 2.0],
            [0.0, 1.0],
        ]);
        let t = triangulate(&hexagon).unwrap();
        assert_eq!(t, vec![[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 5]]);
        // A straight corner and a repeated position do not make it non-convex.
        let square = flat(&[
            [0.0, 0.0],
            [1.0, 0.0],
            [2.0, 0.0],
            [2.0, 2.0],
            [2.0, 2.0],
            [0.0, 2.0],
        ]);
        assert_eq!(triangulate(&square).unwrap()[0], [0, 1, 2]);
        assert_eq!(areas(&square, &triangulate(&square).unwrap()), (4.0, 4.0));
    }

    /// An L-shaped hexagon of area 3, counter-clockwise.
    const L_SHAPE: [[f64; 2]; 6] = [
        [2.0, 0.0],
        [2.0, 1.0],
        [1.0, 1.0],
        [1.0, 2.0],
        [0.0, 2.0],
        [0.0, 0.0],
    ];

    #[test]
    fn concave_polygons_cover_their_area_once() {
        let l_shape = flat(&L_SHAPE);
        let t = triangulate(&l_shape).unwrap();
        assert_eq!(areas(&l_shape, &t), (3.0, 3.0));
        let star: Vec<[f64; 2]> = (0..10)
            .map(|i| {
                let r = if i % 2 == 0 { 2.0 } else { 0.7 };
                let a = f64::from(i) * std::f64::consts::PI / 5.0;
                [r * a.cos(), r * a.sin()]
            })
            .collect();
        let star = flat(&star);
        let t = triangulate(&star).unwrap();
        let (signed, total) = areas(&star, &t);
        let expected = 10.0 * 0.5 * 2.0 * 0.7 * (std::f64::consts::PI / 5.0).sin();
        assert!((signed - expected).abs() < 1e-12 && (total - expected).abs() < 1e-12);
    }

    #[test]
    fn clockwise_and_tilted_polygons_keep_their_orientation() {
        // The L shape clockwise, on a tilted plane: every triangle's normal points the
        // way of the polygon's own (Newell) normal.
        let mut points = flat(&L_SHAPE);
        points.reverse();
        let tilted: Vec<[f64; 3]> = points
            .iter()
            .map(|&[x, y, _]| [x, 0.6 * y, 0.8 * y])
            .collect();
        let vertices: Vec<_> = tilted.iter().map(|&p| Point3::from(p)).collect();
        let mut out = Vec::new();
        Triangulator::default()
            .triangulate(&vertices, &[0, 1, 2, 3, 4, 5], &mut out)
            .unwrap();
        let mut area = 0.0;
        for [a, b, c] in out {
            let [a, b, c] = [a, b, c].map(|i| vertices[i as usize].coords);
            let n = (b - a).cross(&(c - a));
            // Counter-clockwise the L would face x × (0, 0.6, 0.8) = (0, -0.8, 0.6).
            assert!(n.dot(&Vector3::new(0.0, 0.8, -0.6)) > 0.0, "{n}");
            area += n.norm() / 2.0;
        }
        assert!((area - 3.0).abs() < 1e-12);
    }

    #[test]
    fn degenerate_and_self_intersecting_polygons() {
        let line = flat(&[[0.0, 0.0], [1.0, 0.0], [3.0, 0.0], [2.0, 0.0]]);
        assert_eq!(triangulate(&line).unwrap(), vec![[0, 1, 2], [0, 2, 3]]);
        let same = [[1.0, 2.0, 3.0]; 4];
        assert!(triangulate(&same).is_ok());
        let bow_tie = flat(&[[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]]);
        assert_eq!(triangulate(&bow_tie), Err(CANCELLING));
        let lopsided = flat(&[[0.0, 0.0], [3.0, 2.0], [3.0, 0.0], [0.0, 1.0]]);
        assert_eq!(triangulate(&lopsided), Err(SELF_INTERSECTING));
        let pentagram: Vec<[f64; 2]> = (0..5)
            .map(|i| {
                let a = f64::from(i) * 4.0 * std::f64::consts::PI / 5.0;
                [a.cos(), a.sin()]
            })
            .collect();
        assert_eq!(triangulate(&flat(&pentagram)), Err(SELF_INTERSECTING));
        // Huge coordinates are measured as well as small ones.
        let huge: Vec<[f64; 3]> = L_SHAPE
            .iter()
            .map(|&[x, y]| [x * 1e300 - 1e300, y * 1e300, 0.0])
            .collect();
        assert_eq!(triangulate(&huge).unwrap().len(), 4);
        let tiny: Vec<[f64; 3]> = huge
            .iter()
            .map(|p| p.map(|c| c * 1e-300 * 1e-300))
            .collect();
        assert_eq!(triangulate(&tiny), triangulate(&huge));
    }

    #[test]
    fn large_non_convex_polygons_are_refused() {
        assert!(TOO_LARGE.contains(&format!("more than {MAX_NON_CONVEX_CORNERS} corners")));
        let n = MAX_NON_CONVEX_CORNERS + 1;
        let comb: Vec<[f64; 2]> = (0..n)
            .map(|i| {
                let x = i as f64;
                [x, if i % 2 == 0 { 0.0 } else { 1.0 }]
            })
            .chain([[n as f64, -5.0], [0.0, -5.0]])
            .collect();
        assert_eq!(triangulate(&flat(&comb)), Err(TOO_LARGE));
    }
}
