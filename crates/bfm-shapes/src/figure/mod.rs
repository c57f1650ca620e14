//! The articulated figure: skeleton and poses, implicit surface, meshing, ground truth.

mod field;
mod ground_truth;
mod mesher;
mod remesh;
mod skeleton;
mod tetra;

pub use ground_truth::{ground_truth, pose_pair, PosePair};
pub use mesher::{PosedMesh, EXTREMITIES, MAX_TARGET_VERTICES, MIN_TARGET_VERTICES};
pub use skeleton::{Bone, Figure, FigureParams, Limb, LimbPose, Pose, N_BONES};
