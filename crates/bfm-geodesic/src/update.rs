//! The two-neighbour updates of fast marching, in the frame of an update edge: the support
//! `s` at the origin, the other support `o` at `(c, 0)`, the target at `(cx, cy)`, `cy > 0`.
//!
//! A [`Wave`] is fitted once per update edge from the two known distances and evaluated at
//! each target across the edge. Both steps are branch-free: a wave that does not fit, or a target whose characteristic
//! misses the edge, evaluates to infinity (the comparisons with NaN are false), because the
//! outcome of these tests is as good as random in the solve loop and a mispredicted branch
//! costs more than the arithmetic it skips.

use crate::stencil::Target;

/// Relative tolerance below zero on the squared height of the virtual source, which rounding
/// makes slightly negative when the source lies on the line through the two supports.
const SOURCE_ON_EDGE_TOLERANCE: f64 = 1e-10;

/// OR-ed into the bits of any `f64`, makes it a quiet NaN.
const QUIET_NAN_BITS: u64 = 0x7ff8_0000_0000_0000;

/// `x`, or NaN unless `keep`: a select in integer arithmetic, because the compiler turns a
/// plain one into a branch, and these conditions are as good as random in the solve loop.
#[inline]
pub(crate) fn nan_unless(x: f64, keep: bool) -> f64 {
    f64::from_bits(x.to_bits() | (u64::from(!keep) * QUIET_NAN_BITS))
}

/// A local wavefront through two accepted supports.
pub(crate) trait Wave: Copy {
    /// The wave with distance `ds` at the origin and `d_other` at `(c, 0)`. When no wave of
    /// this kind fits (or `d_other` is NaN, the caller's "no second support"), the result
    /// evaluates to NaN everywhere.
    fn fit(ds: f64, d_other: f64, c: f64) -> Self;

    /// The distance at `t`; NaN when the characteristic through `t` does not cross the
    /// segment between the supports, when the target is degenerate (`cy = 0`) or when the
    /// wave did not fit (NaN compares false, so the caller's `if wave < edge` keeps the edge
    /// update).
    fn at(&self, t: &Target) -> f64;
}

/// Kimmel–Sethian: the distance is linear with unit gradient `(nx, ny)`, `ny > 0`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PlanarWave {
    ds: f64,
    nx: f64,
    ny: f64,
    c: f64,
}

impl Wave for PlanarWave {
    #[inline]
    fn fit(ds: f64, d_other: f64, c: f64) -> Self {
        let nx = (d_other - ds) / c;
        let ny2 = 1.0 - nx * nx;
        // ny2 ≤ 0 or NaN: NaN makes every crossing test false
        let ny = nan_unless(ny2, ny2 > 0.0).sqrt();
        Self { ds, nx, ny, c }
    }

    #[inline]
    fn at(&self, t: &Target) -> f64 {
        // the characteristic through the target meets the x axis at
        // foot = cx − cy·nx/ny; test 0 ≤ foot ≤ c without dividing
        let foot_ny = t.cx * self.ny - t.cy * self.nx;
        let d = self.ds + self.nx * t.cx + self.ny * t.cy;
        let crosses = (t.cy > 0.0) & (foot_ny >= 0.0) & (foot_ny <= self.c * self.ny);
        nan_unless(d, crosses)
    }
}

/// Novotni–Klein: the two distances locate a virtual point source `(sx, sy)`, `sy ≤ 0`, on
/// the far side of the edge; the distance is the distance to it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PointWave {
    sx: f64,
    /// NaN when the distances locate no source.
    sy: f64,
    c: f64,
}

impl Wave for PointWave {
    #[inline]
    fn fit(ds: f64, d_other: f64, c: f64) -> Self {
        let sx = 0.5 * ((ds * ds - d_other * d_other) / c + c);
        let sy2 = ds * ds - sx * sx;
        // a source on the line through both supports gives sy2 ≈ 0 up to rounding; below
        // that the distances violate the triangle inequality and locate no source
        let fits = sy2 >= -SOURCE_ON_EDGE_TOLERANCE * ds * ds;
        Self {
            sx,
            sy: nan_unless(-sy2.max(0.0).sqrt(), fits),
            c,
        }
    }

    #[inline]
    fn at(&self, t: &Target) -> f64 {
        // the segment from the source to the target meets the x axis at
        // foot = (sx·cy − sy·cx) / (cy − sy), with cy − sy > 0
        let foot_h = self.sx * t.cy - self.sy * t.cx;
        let (dx, dy) = (t.cx - self.sx, t.cy - self.sy);
        let crosses = (t.cy > 0.0) & (foot_h >= 0.0) & (foot_h <= self.c * dy);
        // NaN when the characteristic misses (or no wave): NaN compares false with the edge
        // candidate, which then wins
        nan_unless(dx * dx + dy * dy, crosses).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn target(cx: f64, cy: f64) -> Target {
        Target {
            cx,
            cy,
            len: cx.hypot(cy),
            vertex: 2,
            edge: 0,
        }
    }

    fn dist(p: [f64; 2], q: [f64; 2]) -> f64 {
        (p[0] - q[0]).hypot(p[1] - q[1])
    }

    #[test]
    fn point_wave_is_exact_for_a_point_source() {
        // source at (0.3, -0.8); supports at (0,0) and (1,0)
        let src = [0.3, -0.8];
        let w = PointWave::fit(dist([0.0, 0.0], src), dist([1.0, 0.0], src), 1.0);
        let got = w.at(&target(0.4, 0.9));
        assert!((got - dist([0.4, 0.9], src)).abs() < 1e-12);
        // the segment to the source misses the edge: no two-point update
        assert!(w.at(&target(3.0, 0.5)).is_nan());
        // a degenerate target takes the edge updates only
        assert!(w.at(&target(0.5, 0.0)).is_nan());
        // distances that violate the triangle inequality locate no source, nor does a
        // missing second support
        for w in [
            PointWave::fit(0.1, 2.0, 1.0),
            PointWave::fit(0.1, f64::NAN, 1.0),
        ] {
            assert!(w.at(&target(0.4, 0.9)).is_nan());
        }
    }

    #[test]
    fn planar_wave_is_exact_for_a_plane_wave() {
        let dir = [0.6, 0.8];
        let d = |p: [f64; 2]| 2.0 + p[0] * dir[0] + p[1] * dir[1];
        let w = PlanarWave::fit(d([0.0, 0.0]), d([1.0, 0.0]), 1.0);
        let got = w.at(&target(0.7, 0.5));
        assert!((got - d([0.7, 0.5])).abs() < 1e-12);
        // the characteristic through (−1, 0.5) meets the axis left of the edge
        assert!(w.at(&target(-1.0, 0.5)).is_nan());
        // |d(b) − d(a)| > |ab|: no planar front fits
        for w in [
            PlanarWave::fit(0.0, 1.5, 1.0),
            PlanarWave::fit(0.0, f64::NAN, 1.0),
        ] {
            assert!(w.at(&target(0.7, 0.5)).is_nan());
        }
    }
}
