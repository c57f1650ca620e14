//! The figure's implicit surface: a smooth union (log-sum-exp minimum) of capsule distances.
//!
//! `f(p) = −k·ln Σᵢ exp(−dᵢ(p)/k)` with `dᵢ` the signed distance to capsule `i` and `k` the
//! blend radius. `f` is 1-Lipschitz, negative inside, and equals `min dᵢ` up to `k·ln 2`
//! where two parts meet. The softmax weights `exp(−dᵢ/k) / Σ` are both the gradient's
//! blend and the skinning weights of the ground truth.

use bfm_mesh::{Point3, Vector3};

use super::skeleton::{Capsule, N_BONES};

/// Most capsules a field can hold (the figure uses 13).
const MAX_CAPSULES: usize = 16;
/// Terms more than this many blend radii above the minimum are dropped (`e^−25 ≈ 1.4e−11`,
/// a jump of `k·e^−25 ≈ 2e−13` in the field).
const CUTOFF: f64 = 25.0;

/// Signed distance to each capsule with the unit direction away from its axis.
type Distances = [(f64, Vector3<f64>); MAX_CAPSULES];

/// The posed figure's implicit function.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Field {
    capsules: Vec<Capsule>,
    blend: f64,
}

impl Field {
    /// Field of world-space capsules blended with radius `blend`.
    pub fn new(capsules: Vec<Capsule>, blend: f64) -> Self {
        assert!(capsules.len() <= MAX_CAPSULES && !capsules.is_empty());
        Self { capsules, blend }
    }

    /// The capsules (world space).
    pub fn capsules(&self) -> &[Capsule] {
        &self.capsules
    }

    /// Distance to every capsule, the unit direction away from its axis (zero on the
    /// axis), and the minimum distance.
    fn distances(&self, p: &Point3<f64>) -> (Distances, f64) {
        let mut d = [(f64::INFINITY, Vector3::zeros()); MAX_CAPSULES];
        let mut min = f64::INFINITY;
        for (c, di) in self.capsules.iter().zip(d.iter_mut()) {
            let r = p - closest_on_segment(c, p);
            let norm = r.norm();
            let direction = if norm > 0.0 {
                r / norm
            } else {
                Vector3::zeros()
            };
            *di = (norm - c.radius, direction);
            min = min.min(di.0);
        }
        (d, min)
    }

    /// Softmax weight of each capsule at `p` (only capsules within the cutoff are non-zero),
    /// the field value, and the unit directions of the capsule distances.
    fn weights(&self, p: &Point3<f64>) -> ([f64; MAX_CAPSULES], f64, Distances) {
        let (d, min) = self.distances(p);
        let mut w = [0.0; MAX_CAPSULES];
        let mut sum = 0.0;
        for (wi, di) in w.iter_mut().zip(&d[..self.capsules.len()]) {
            let x = (di.0 - min) / self.blend;
            if x < CUTOFF {
                *wi = if x == 0.0 { 1.0 } else { (-x).exp() };
                sum += *wi;
            }
        }
        if sum == 1.0 {
            return (w, min, d); // a single part: no blending
        }
        w.iter_mut().for_each(|wi| *wi /= sum);
        (w, min - self.blend * sum.ln(), d)
    }

    /// Field value at `p`.
    pub fn value(&self, p: &Point3<f64>) -> f64 {
        self.weights(p).1
    }

    /// Field value where only its sign matters farther than `band` from the surface:
    /// exact within the band, otherwise a value of the correct sign (the minimum capsule
    /// distance, which bounds `f` within `k·ln n`).
    pub fn banded_value(&self, p: &Point3<f64>, band: f64) -> f64 {
        let (_, min) = self.distances(p);
        if min.abs() > band + self.blend * (self.capsules.len() as f64).ln() {
            min
        } else {
            self.value(p)
        }
    }

    /// Field value and gradient at `p`.
    pub fn value_gradient(&self, p: &Point3<f64>) -> (f64, Vector3<f64>) {
        let (w, f, d) = self.weights(p);
        let g = w
            .iter()
            .zip(&d)
            .fold(Vector3::zeros(), |g, (&wi, di)| g + di.1 * wi);
        (f, g)
    }

    /// Blend weight of every bone at `p` (sums to 1).
    pub fn bone_weights(&self, p: &Point3<f64>) -> [f64; N_BONES] {
        let (w, _, _) = self.weights(p);
        let mut bones = [0.0; N_BONES];
        for (c, &wi) in self.capsules.iter().zip(&w) {
            bones[c.bone.index()] += wi;
        }
        bones
    }

    /// Projects `p` onto the zero level set by Newton steps along the gradient.
    ///
    /// Stops when the residual is below `1e-10` or the gradient vanishes (deep on a bone
    /// axis, never near the surface).
    pub fn project(&self, p: &Point3<f64>) -> Point3<f64> {
        let mut q = *p;
        for _ in 0..8 {
            let (f, g) = self.value_gradient(&q);
            let g2 = g.norm_squared();
            if f.abs() < 1e-10 || g2 < 1e-6 {
                break;
            }
            q -= g * (f / g2);
        }
        q
    }
}

/// Closest point of capsule `c`'s axis segment to `p`.
fn closest_on_segment(c: &Capsule, p: &Point3<f64>) -> Point3<f64> {
    let ab = c.b - c.a;
    let len2 = ab.norm_squared();
    let t = if len2 > 0.0 {
        ((p - c.a).dot(&ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    c.a + ab * t
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figure::Bone;

    fn capsule(a: [f64; 3], b: [f64; 3], radius: f64) -> Capsule {
        Capsule {
            bone: Bone::Torso,
            a: Point3::from(a),
            b: Point3::from(b),
            radius,
        }
    }

    #[test]
    fn single_capsule_is_its_distance() {
        let f = Field::new(vec![capsule([0., 0., 0.], [0., 1., 0.], 0.5)], 0.01);
        assert!((f.value(&Point3::new(2.0, 0.5, 0.0)) - 1.5).abs() < 1e-12);
        assert!((f.value(&Point3::new(0.0, 3.0, 0.0)) - 1.5).abs() < 1e-12);
        let (_, g) = f.value_gradient(&Point3::new(0.0, 0.5, -2.0));
        assert!((g - Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-12);
        let q = f.project(&Point3::new(0.3, 0.2, 0.4));
        assert!(f.value(&q).abs() < 1e-10);
    }

    #[test]
    fn blend_is_smooth_union() {
        let f = Field::new(
            vec![
                capsule([0., 0., 0.], [1., 0., 0.], 0.2),
                capsule([0., 0., 0.], [0., 1., 0.], 0.2),
            ],
            0.02,
        );
        // far from the joint: the distance to the nearer part (other term ~e^−34)
        assert!((f.value(&Point3::new(1.5, -1.0, 0.0)) - (1.25f64.sqrt() - 0.2)).abs() < 1e-12);
        // equidistant: the minimum minus k·ln 2
        let p = Point3::new(1.0, 1.0, 0.0);
        assert!((f.value(&p) - (0.8 - 0.02 * 2f64.ln())).abs() < 1e-12);
        // gradient matches finite differences
        let q = Point3::new(0.31, 0.27, 0.05);
        let (_, g) = f.value_gradient(&q);
        let h = 1e-6;
        for k in 0..3 {
            let mut e = Vector3::zeros();
            e[k] = h;
            let fd = (f.value(&(q + e)) - f.value(&(q - e))) / (2.0 * h);
            assert!((fd - g[k]).abs() < 1e-6);
        }
    }
}
