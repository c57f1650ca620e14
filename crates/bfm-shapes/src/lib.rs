//! # bfm-shapes
//!
//! Built-in shapes with known geometry, for tests and the demo: no downloaded data needed.
//!
//! - [`icosphere`], [`grid`], [`jittered_grid`], [`torus`], [`cylinder`]: primitives with
//!   analytic areas and known topology; [`fibonacci_sphere`]: a point cloud on the unit
//!   sphere.
//! - [`Figure`]: a posable humanoid (torso, head, two-segment arms and legs) whose surface
//!   is a smooth union of capsules, meshed independently per pose ([`Figure::mesh`]), with
//!   a near-isometric ground-truth map between poses ([`ground_truth`], [`pose_pair`]).
//! - [`VertexCloud`]: a mesh's vertices as a shuffled point cloud, with the maps between
//!   points and vertices.
//!
//! ```
//! use bfm_shapes::{ground_truth, Figure, FigureParams, Pose};
//!
//! let sphere = bfm_shapes::icosphere(3);
//! assert_eq!(sphere.n_vertices(), 642);
//! let donut = bfm_shapes::torus(1.0, 0.25, 48, 16)?;
//! assert_eq!(donut.report().genus, Some(1));
//!
//! // Two poses of the figure, ~2000 vertices each, and the ground truth between them.
//! let pair = bfm_shapes::pose_pair(2000, 7)?;
//! assert_eq!(pair.a_to_b.len(), pair.a.mesh().n_vertices());
//! assert_ne!(pair.a.mesh().faces(), pair.b.mesh().faces());
//! assert_eq!(pair.b.mesh().report().genus, Some(0));
//!
//! // The same by hand, with a pose of our own.
//! let figure = Figure::new(FigureParams::default())?;
//! let mut pose = Pose::rest();
//! pose.limbs[0].bend = 1.0; // left elbow
//! let rest = figure.mesh(&Pose::rest(), 2000, 1)?;
//! let bent = figure.mesh(&pose, 2000, 2)?;
//! let map = ground_truth(&rest, &bent);
//! // the left hand goes to the left hand
//! let [_, left_hand, ..] = rest.extremities();
//! let image = bent.mesh().vertices()[map.target(left_hand as usize)];
//! let target = bent.mesh().vertices()[bent.extremities()[1] as usize];
//! assert!((image - target).norm() < 2.0 * bent.mesh().mean_edge_length());
//! # Ok::<(), bfm_shapes::ShapeError>(())
//! ```

mod check;
mod cloud;
mod cylinder;
mod error;
mod figure;
mod grid;
mod sphere;
mod torus;

pub use cloud::VertexCloud;
pub use cylinder::cylinder;
pub use error::ShapeError;
pub use figure::{
    ground_truth, pose_pair, Bone, Figure, FigureParams, Limb, LimbPose, Pose, PosePair, PosedMesh,
    EXTREMITIES, MAX_TARGET_VERTICES, MIN_TARGET_VERTICES, N_BONES,
};
pub use grid::{grid, jittered_grid};
pub use sphere::{fibonacci_sphere, icosphere};
pub use torus::torus;
