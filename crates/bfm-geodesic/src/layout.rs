//! Planar layouts of triangles given by their edge lengths, and the small 2D vector algebra
//! the solvers need.

/// A point or vector in the plane.
pub(crate) type P2 = [f64; 2];

pub(crate) fn sub(a: P2, b: P2) -> P2 {
    [a[0] - b[0], a[1] - b[1]]
}

pub(crate) fn dot(a: P2, b: P2) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

/// z component of the 3D cross product of `a` and `b`.
pub(crate) fn cross(a: P2, b: P2) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

pub(crate) fn norm(a: P2) -> f64 {
    a[0].hypot(a[1])
}

/// Corner positions of a triangle with lengths `l` (`l[i]` opposite corner `i`): corner 0 at
/// the origin, corner 1 on the positive x axis, corner 2 in the upper half-plane (so the
/// layout is counter-clockwise). `None` if the triangle has zero area.
pub(crate) fn layout_triangle(l: [f64; 3]) -> Option<[P2; 3]> {
    let c = l[2]; // corner 0 – corner 1
    let x = (l[1] * l[1] + c * c - l[0] * l[0]) / (2.0 * c);
    let y2 = l[1] * l[1] - x * x;
    if !(c > 0.0 && y2 > 0.0 && y2.is_finite()) {
        return None;
    }
    Some([[0.0, 0.0], [c, 0.0], [x, y2.sqrt()]])
}

/// The point at distance `da` from `a` and `db` from `b` on the side of the line `a b` where
/// `cross(b - a, p - a)` has the sign of `side`. `None` if the three lengths violate the
/// triangle inequality or `a = b`.
pub(crate) fn place_apex(a: P2, b: P2, da: f64, db: f64, side: f64) -> Option<P2> {
    let ab = sub(b, a);
    let c = norm(ab);
    if c.is_nan() || c <= 0.0 {
        return None;
    }
    let e = [ab[0] / c, ab[1] / c];
    let x = (da * da - db * db + c * c) / (2.0 * c);
    let y2 = da * da - x * x;
    if y2.is_nan() || y2 <= 0.0 {
        return None;
    }
    let y = y2.sqrt().copysign(side);
    Some([a[0] + x * e[0] - y * e[1], a[1] + x * e[1] + y * e[0]])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layout_reproduces_lengths() {
        let l = [3.0, 4.0, 5.0];
        let p = layout_triangle(l).unwrap();
        for i in 0..3 {
            let d = norm(sub(p[(i + 1) % 3], p[(i + 2) % 3]));
            assert!((d - l[i]).abs() < 1e-12);
        }
        assert!(cross(sub(p[1], p[0]), sub(p[2], p[0])) > 0.0);
        assert!(layout_triangle([2.0, 1.0, 1.0]).is_none());
        assert!(layout_triangle([0.0, 0.0, 0.0]).is_none());
    }

    #[test]
    fn apex_on_requested_side() {
        let (a, b) = ([1.0, 1.0], [1.0, 3.0]);
        for side in [1.0, -1.0] {
            let p = place_apex(a, b, 2f64.sqrt(), 2f64.sqrt(), side).unwrap();
            assert!((norm(sub(p, a)) - 2f64.sqrt()).abs() < 1e-12);
            assert!((norm(sub(p, b)) - 2f64.sqrt()).abs() < 1e-12);
            assert!(cross(sub(b, a), sub(p, a)) * side > 0.0);
        }
        assert!(place_apex(a, b, 0.5, 0.5, 1.0).is_none());
    }
}
