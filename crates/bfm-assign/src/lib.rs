//! # bfm-assign
//!
//! Point maps from functional maps. Every method implements [`PointMapRecovery`]: from the
//! embeddings `Φ_M` (`n_M × k_M`), `Φ_N` (`n_N × k_N`) and a functional map `C`
//! (`k_N × k_M`, coefficients on M → coefficients on N, see `bfm-fmap`) it returns
//! `T: N → M` as a [`PointMap`] (one vertex of M per vertex of N), comparing the rows of `Φ_N` with the
//! rows of `Φ_M Cᵀ` (the step of ZoomOut and pyFM's `FM_to_p2p`).
//!
//! - [`NearestNeighbor`]: exact nearest neighbour ([`Search`]: a run-time-dimension kd-tree
//!   up to [`kd_tree_max_dim`] dimensions, a blocked parallel brute force above, and from
//!   [`ball_tree_min_targets`] points a tree of balls around Voronoi cells; all give the
//!   same indices).
//! - [`AugmentedNearestNeighbor`]: the same with per-vertex feature columns appended to
//!   both embeddings.
//! - [`ExactAssignment`]: the optimal linear assignment of the squared distances (a
//!   bijection when `n_M = n_N`), by shortest augmenting paths on a sparse candidate graph
//!   with a certificate of optimality for the dense problem.
//! - [`Balanced`]: the balanced functional-map recovery (BFM): a pair of maps `N → M`,
//!   `M → N` fit to `C` and `C⁺` and pushed towards being mutual inverses, by exact
//!   alternating nearest-neighbour steps.
//!
//! ```
//! use bfm_assign::{Balanced, ExactAssignment, NearestNeighbor, PointMap, PointMapRecovery};
//! use ndarray::Array2;
//!
//! // A 1D "embedding" of 6 points on M, and N = the same points, shuffled.
//! let phi_m = Array2::from_shape_vec((6, 1), vec![0.0, 1.0, 2.0, 3.0, 4.0, 5.0]).unwrap();
//! let order = [3usize, 0, 5, 1, 4, 2];
//! let phi_n = Array2::from_shape_fn((6, 1), |(i, _)| phi_m[[order[i], 0]]);
//! let c = Array2::eye(1);
//! for method in [&NearestNeighbor::default() as &dyn PointMapRecovery,
//!                &ExactAssignment::default(), &Balanced::default()] {
//!     let t = method.recover(phi_m.view(), phi_n.view(), c.view())?;
//!     assert_eq!(t, PointMap::from_indices(order, 6).unwrap());
//!     assert_eq!(t.many_to_one(), 0);
//! }
//! # Ok::<(), bfm_assign::AssignError>(())
//! ```

// Links the system OpenBLAS behind ndarray-linalg's LAPACK calls.
use bfm_openblas as _;

mod balanced;
mod balltree;
mod brute;
mod error;
mod exact;
mod kdtree;
#[cfg(test)]
mod lsap;
mod nn;
mod recovery;
mod rng;
mod sap;
mod search;
#[cfg(test)]
mod tests;

pub use balanced::{Balanced, BalancedMaps, ReverseMap};
pub use bfm_mesh::{PointMap, PointMapError};
pub use error::AssignError;
pub use exact::{Assignment, ExactAssignment, DEFAULT_CANDIDATES, DEFAULT_MAX_EDGES};
pub use kdtree::KdTree;
/// The array crate of the trait's signatures, for implementations of [`PointMapRecovery`].
pub use ndarray;
pub use nn::{AugmentedNearestNeighbor, NearestNeighbor};
pub use recovery::{target_embedding, PointMapRecovery};
pub use search::{ball_tree_min_targets, kd_tree_max_dim, nearest_rows, Search};
