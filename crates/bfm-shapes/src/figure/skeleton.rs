//! The figure's bones, proportions, poses and forward kinematics.

use bfm_mesh::{Point3, Vector3};
use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::error::{positive, ShapeError};

/// Number of bones of the figure.
pub const N_BONES: usize = 9;

/// A rigid part of the figure. The torso (with neck and head) is the root; each limb has
/// an upper and a lower bone.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[repr(u8)]
pub enum Bone {
    /// Torso, shoulders, hips, neck and head.
    Torso,
    /// Left upper arm (shoulder to elbow).
    LeftUpperArm,
    /// Left forearm (elbow to hand).
    LeftForearm,
    /// Right upper arm.
    RightUpperArm,
    /// Right forearm.
    RightForearm,
    /// Left thigh (hip to knee).
    LeftThigh,
    /// Left shin (knee to foot).
    LeftShin,
    /// Right thigh.
    RightThigh,
    /// Right shin.
    RightShin,
}

impl Bone {
    /// All bones, in index order.
    pub const ALL: [Bone; N_BONES] = [
        Bone::Torso,
        Bone::LeftUpperArm,
        Bone::LeftForearm,
        Bone::RightUpperArm,
        Bone::RightForearm,
        Bone::LeftThigh,
        Bone::LeftShin,
        Bone::RightThigh,
        Bone::RightShin,
    ];

    /// Index of the bone in [`Bone::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// The bone this one hangs from (`None` for the torso).
    pub fn parent(self) -> Option<Bone> {
        match self {
            Bone::Torso => None,
            Bone::LeftForearm => Some(Bone::LeftUpperArm),
            Bone::RightForearm => Some(Bone::RightUpperArm),
            Bone::LeftShin => Some(Bone::LeftThigh),
            Bone::RightShin => Some(Bone::RightThigh),
            _ => Some(Bone::Torso),
        }
    }
}

/// One of the four limbs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Limb {
    /// Left arm (on the +x side).
    LeftArm,
    /// Right arm.
    RightArm,
    /// Left leg (on the +x side).
    LeftLeg,
    /// Right leg.
    RightLeg,
}

impl Limb {
    /// All limbs, in the order used by [`Pose::limbs`].
    pub const ALL: [Limb; 4] = [Limb::LeftArm, Limb::RightArm, Limb::LeftLeg, Limb::RightLeg];

    /// Upper and lower bone of the limb.
    pub fn bones(self) -> [Bone; 2] {
        match self {
            Limb::LeftArm => [Bone::LeftUpperArm, Bone::LeftForearm],
            Limb::RightArm => [Bone::RightUpperArm, Bone::RightForearm],
            Limb::LeftLeg => [Bone::LeftThigh, Bone::LeftShin],
            Limb::RightLeg => [Bone::RightThigh, Bone::RightShin],
        }
    }

    fn is_arm(self) -> bool {
        matches!(self, Limb::LeftArm | Limb::RightArm)
    }

    /// +1 on the left (+x) side, −1 on the right.
    fn side(self) -> f64 {
        match self {
            Limb::LeftArm | Limb::LeftLeg => 1.0,
            _ => -1.0,
        }
    }
}

/// Joint angles of one limb, in radians. The limb hangs straight down (−y) when all are 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimbPose {
    /// Sideways rotation away from the body at the shoulder/hip.
    pub abduct: f64,
    /// Forward (+z) rotation at the shoulder/hip.
    pub flex: f64,
    /// Bend at the elbow (forearm moves forward) or knee (shin moves backward).
    pub bend: f64,
}

/// Joint angles of the whole figure (the torso is fixed: y up, x to the figure's left,
/// z forward).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// Angles of the limbs, in the order of [`Limb::ALL`].
    pub limbs: [LimbPose; 4],
}

/// Angle ranges `[abduct, flex, bend]` sampled by [`Pose::bent`], for arms and legs.
/// Bends stay moderate: the inner side of a bent capsule joint shortens by about
/// `2r·tan(θ/2)`, so larger bends make the poses measurably non-isometric.
const ARM_RANGE: [[f64; 2]; 3] = [[0.4, 1.6], [-0.5, 0.9], [0.0, 1.1]];
const LEG_RANGE: [[f64; 2]; 3] = [[0.07, 0.4], [-0.3, 0.8], [0.0, 0.9]];

impl Pose {
    /// The rest pose: arms 40° away from the body, legs slightly apart, all straight.
    pub fn rest() -> Self {
        let arm = LimbPose {
            abduct: 40f64.to_radians(),
            flex: 0.0,
            bend: 0.0,
        };
        let leg = LimbPose {
            abduct: 6f64.to_radians(),
            flex: 0.0,
            bend: 0.0,
        };
        Self {
            limbs: [arm, arm, leg, leg],
        }
    }

    /// A pseudo-random pose of `figure` without self-contact, deterministic in `seed`:
    /// shoulders, hips, elbows and knees bent within natural ranges.
    ///
    /// Samples that bring two body parts too close are drawn again, each redraw a little
    /// closer to [`Pose::rest`] (which is always valid), so this always succeeds.
    pub fn bent(figure: &Figure, seed: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let rest = Self::rest();
        const ATTEMPTS: usize = 200;
        for attempt in 0..ATTEMPTS {
            let shrink = 1.0 - attempt as f64 / ATTEMPTS as f64;
            let mut pose = rest;
            for (limb, angles) in Limb::ALL.iter().zip(pose.limbs.iter_mut()) {
                let range = if limb.is_arm() { ARM_RANGE } else { LEG_RANGE };
                let base = [angles.abduct, angles.flex, angles.bend];
                let mut sample = [0.0; 3];
                for k in 0..3 {
                    let x = rng.random_range(range[k][0]..range[k][1]);
                    sample[k] = base[k] + shrink * (x - base[k]);
                }
                *angles = LimbPose {
                    abduct: sample[0],
                    flex: sample[1],
                    bend: sample[2],
                };
            }
            if figure.check_pose(&pose).is_ok() {
                return pose;
            }
        }
        rest
    }

    /// Checks that every angle is finite.
    pub(crate) fn check_finite(&self) -> Result<(), ShapeError> {
        for l in &self.limbs {
            for (name, value) in [("abduct", l.abduct), ("flex", l.flex), ("bend", l.bend)] {
                if !value.is_finite() {
                    return Err(ShapeError::InvalidParameter {
                        name,
                        value,
                        reason: "joint angles must be finite".into(),
                    });
                }
            }
        }
        Ok(())
    }
}

/// A capsule (segment swept by a ball) attached to a bone, in the bone's local frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Capsule {
    pub bone: Bone,
    pub a: Point3<f64>,
    pub b: Point3<f64>,
    pub radius: f64,
}

impl Capsule {
    /// The capsule moved by `iso`.
    pub fn transformed(&self, iso: &Isometry3<f64>) -> Capsule {
        Capsule {
            a: iso * self.a,
            b: iso * self.b,
            ..*self
        }
    }
}

/// Proportions of the figure (lengths in metres of a ~1.7 m tall figure).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FigureParams {
    /// Scales the radius of every limb (1 = default proportions; 0.6–1.4 is sensible).
    pub limb_thickness: f64,
    /// Radius of the smooth minimum that blends the parts at joints and armpits (at most
    /// 0.03; default 0.015).
    pub blend: f64,
}

impl Default for FigureParams {
    fn default() -> Self {
        Self {
            limb_thickness: 1.0,
            blend: 0.015,
        }
    }
}

/// A posable humanoid: torso with shoulders, hips, neck and head, and four two-segment
/// limbs, each part a capsule; the surface is the smooth union of the capsules.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// Capsules in their bone's local frame.
    pub(crate) capsules: Vec<Capsule>,
    /// Shoulder/hip position of each limb in the torso frame.
    attach: [Vector3<f64>; 4],
    /// Length of the upper bone of each limb.
    upper_length: [f64; 4],
    /// Position of the top of the head in the torso frame.
    head_top: Point3<f64>,
    /// Smallest gap between parts that the blend keeps open.
    pub(crate) min_gap: f64,
    /// Smooth-minimum radius.
    pub(crate) blend: f64,
}

impl Figure {
    /// A figure with the given proportions.
    pub fn new(params: FigureParams) -> Result<Self, ShapeError> {
        let t = positive("limb_thickness", params.limb_thickness)?;
        let blend = positive("blend", params.blend)?;
        if !(0.5..=1.5).contains(&t) {
            return Err(ShapeError::InvalidParameter {
                name: "limb_thickness",
                value: t,
                reason: "must lie in [0.5, 1.5]".into(),
            });
        }
        if blend > 0.03 {
            return Err(ShapeError::InvalidParameter {
                name: "blend",
                value: blend,
                reason: "must be at most 0.03 (it would fill the gaps between limbs)".into(),
            });
        }
        let p = |x, y, z| Point3::new(x, y, z);
        let torso = |a, b, radius| Capsule {
            bone: Bone::Torso,
            a,
            b,
            radius,
        };
        let mut capsules = vec![
            torso(p(0.0, 0.97, 0.0), p(0.0, 1.33, 0.0), 0.15),
            torso(p(-0.17, 1.38, 0.0), p(0.17, 1.38, 0.0), 0.08),
            torso(p(-0.09, 0.95, 0.0), p(0.09, 0.95, 0.0), 0.11),
            torso(p(0.0, 1.42, 0.0), p(0.0, 1.55, 0.0), 0.05),
            torso(p(0.0, 1.63, 0.01), p(0.0, 1.67, 0.01), 0.1),
        ];
        let upper_length = [0.30, 0.30, 0.42, 0.42];
        // [upper radius, lower length, lower radius] for arms and legs
        let arm = [0.052 * t, 0.28, 0.045 * t];
        let leg = [0.075 * t, 0.42, 0.06 * t];
        for (l, limb) in Limb::ALL.iter().enumerate() {
            let [upper, lower] = limb.bones();
            let [ru, len_lower, rl] = if limb.is_arm() { arm } else { leg };
            let len_upper = upper_length[l];
            capsules.push(Capsule {
                bone: upper,
                a: Point3::origin(),
                b: p(0.0, -len_upper, 0.0),
                radius: ru,
            });
            capsules.push(Capsule {
                bone: lower,
                a: Point3::origin(),
                b: p(0.0, -len_lower, 0.0),
                radius: rl,
            });
        }
        let attach = Limb::ALL.map(|limb| {
            let s = limb.side();
            if limb.is_arm() {
                Vector3::new(0.2 * s, 1.38, 0.0)
            } else {
                Vector3::new(0.1 * s, 0.92, 0.0)
            }
        });
        Ok(Self {
            capsules,
            attach,
            upper_length,
            head_top: p(0.0, 1.77, 0.01),
            // the blend swells each surface by up to k·ln 2 where two parts are equidistant
            min_gap: 0.03 + 1.4 * blend,
            blend,
        })
    }

    /// World transform of every bone in `pose` (local frames: the bone hangs along −y from
    /// its joint at the origin).
    pub(crate) fn transforms(&self, pose: &Pose) -> [Isometry3<f64>; N_BONES] {
        let mut t = [Isometry3::identity(); N_BONES];
        for (l, limb) in Limb::ALL.iter().enumerate() {
            let angles = pose.limbs[l];
            let [upper, lower] = limb.bones();
            let root =
                UnitQuaternion::from_axis_angle(&Vector3::z_axis(), limb.side() * angles.abduct)
                    * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), -angles.flex);
            t[upper.index()] = Isometry3::from_parts(Translation3::from(self.attach[l]), root);
            let hinge_sign = if limb.is_arm() { -1.0 } else { 1.0 };
            let hinge = Isometry3::from_parts(
                Translation3::new(0.0, -self.upper_length[l], 0.0),
                UnitQuaternion::from_axis_angle(&Vector3::x_axis(), hinge_sign * angles.bend),
            );
            t[lower.index()] = t[upper.index()] * hinge;
        }
        t
    }

    /// Capsules in world coordinates for `pose`.
    pub(crate) fn posed_capsules(&self, pose: &Pose) -> Vec<Capsule> {
        let t = self.transforms(pose);
        self.capsules
            .iter()
            .map(|c| c.transformed(&t[c.bone.index()]))
            .collect()
    }

    /// Extremities in world coordinates: head top, left hand, right hand, left foot, right foot.
    pub(crate) fn extremities(&self, pose: &Pose) -> [Point3<f64>; 5] {
        let t = self.transforms(pose);
        let tip = |bone: Bone| {
            let c = self
                .capsules
                .iter()
                .find(|c| c.bone == bone)
                .expect("every bone has a capsule");
            t[bone.index()] * (c.b + Vector3::new(0.0, -c.radius, 0.0))
        };
        [
            self.head_top,
            tip(Bone::LeftForearm),
            tip(Bone::RightForearm),
            tip(Bone::LeftShin),
            tip(Bone::RightShin),
        ]
    }

    /// Checks that `pose` has finite angles and that no two parts that are not joined come
    /// closer than the gap the mesher needs (`0.03 + 1.4·blend`, 5 cm by default), which
    /// would change the surface's topology.
    ///
    /// Bones attached to the torso are checked on the distal 60% of their segment only,
    /// since their proximal end is meant to merge with the torso.
    pub fn check_pose(&self, pose: &Pose) -> Result<(), ShapeError> {
        pose.check_finite()?;
        let caps = self.posed_capsules(pose);
        let trimmed = |c: &Capsule| {
            if c.bone.parent() == Some(Bone::Torso) {
                (c.a + 0.4 * (c.b - c.a), c.b)
            } else {
                (c.a, c.b)
            }
        };
        for (i, ci) in caps.iter().enumerate() {
            for cj in &caps[i + 1..] {
                let joined = ci.bone == cj.bone
                    || ci.bone.parent() == Some(cj.bone)
                    || cj.bone.parent() == Some(ci.bone);
                if joined {
                    continue;
                }
                let (a0, a1) = trimmed(ci);
                let (b0, b1) = trimmed(cj);
                let gap = segment_distance(a0, a1, b0, b1) - ci.radius - cj.radius;
                if gap < self.min_gap {
                    return Err(ShapeError::SelfContact {
                        a: ci.bone,
                        b: cj.bone,
                        gap,
                        needed: self.min_gap,
                    });
                }
            }
        }
        Ok(())
    }
}

/// Distance between segments `[p0, p1]` and `[q0, q1]`.
fn segment_distance(p0: Point3<f64>, p1: Point3<f64>, q0: Point3<f64>, q1: Point3<f64>) -> f64 {
    let (d1, d2, r) = (p1 - p0, q1 - q0, p0 - q0);
    let (a, e, f) = (d1.norm_squared(), d2.norm_squared(), d2.dot(&r));
    let c = d1.dot(&r);
    let b = d1.dot(&d2);
    let denom = a * e - b * b;
    // closest parameters, clamped (Ericson, Real-Time Collision Detection, 5.1.9)
    let mut s = if denom > 1e-12 * a * e {
        ((b * f - c * e) / denom).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let mut t = if e > 0.0 { (b * s + f) / e } else { 0.0 };
    if t < 0.0 {
        t = 0.0;
        s = if a > 0.0 {
            (-c / a).clamp(0.0, 1.0)
        } else {
            0.0
        };
    } else if t > 1.0 {
        t = 1.0;
        s = if a > 0.0 {
            ((b - c) / a).clamp(0.0, 1.0)
        } else {
            0.0
        };
    }
    ((p0 + d1 * s) - (q0 + d2 * t)).norm()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segment_distances() {
        let p = |x, y, z| Point3::new(x, y, z);
        // crossing skew segments 1 apart
        assert!(
            (segment_distance(p(-1., 0., 0.), p(1., 0., 0.), p(0., -1., 1.), p(0., 1., 1.)) - 1.0)
                .abs()
                < 1e-12
        );
        // parallel, offset
        assert!(
            (segment_distance(p(0., 0., 0.), p(1., 0., 0.), p(0.5, 2., 0.), p(3., 2., 0.)) - 2.0)
                .abs()
                < 1e-12
        );
        // end to end
        assert!(
            (segment_distance(p(0., 0., 0.), p(1., 0., 0.), p(4., 4., 0.), p(2., 0., 0.)) - 1.0)
                .abs()
                < 1e-12
        );
    }

    #[test]
    fn forward_kinematics_keeps_bone_lengths() {
        let s = Figure::new(FigureParams::default()).unwrap();
        for seed in 0..5 {
            let pose = Pose::bent(&s, seed);
            assert!(s.check_pose(&pose).is_ok());
            let rest = s.posed_capsules(&Pose::rest());
            let bent = s.posed_capsules(&pose);
            for (a, b) in rest.iter().zip(&bent) {
                assert!(((a.b - a.a).norm() - (b.b - b.a).norm()).abs() < 1e-12);
            }
            // the elbow stays attached: forearm starts where the upper arm ends
            let t = s.transforms(&pose);
            let elbow = t[Bone::LeftUpperArm.index()] * Point3::new(0.0, -0.30, 0.0);
            assert!((t[Bone::LeftForearm.index()] * Point3::origin() - elbow).norm() < 1e-12);
        }
    }

    #[test]
    fn rest_pose_is_valid_and_contact_is_detected() {
        let s = Figure::new(FigureParams::default()).unwrap();
        assert!(s.check_pose(&Pose::rest()).is_ok());
        let mut crossed = Pose::rest();
        crossed.limbs[2].abduct = -0.3; // left leg through the right one
        crossed.limbs[3].abduct = -0.3;
        assert!(matches!(
            s.check_pose(&crossed),
            Err(ShapeError::SelfContact { .. })
        ));
        let mut nan = Pose::rest();
        nan.limbs[0].bend = f64::NAN;
        assert!(s.check_pose(&nan).is_err());
    }
}
