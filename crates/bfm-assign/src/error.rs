//! Errors of point-map recovery.

use bfm_mesh::PointMapError;
use thiserror::Error;

/// Everything that can go wrong when recovering a point map.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum AssignError {
    /// Array shapes do not fit together.
    #[error("dimension mismatch: {0}")]
    DimensionMismatch(String),
    /// An input contains NaN or infinity.
    #[error("non-finite value (NaN or infinity) in {0}")]
    NonFinite(&'static str),
    /// A shape has no vertex or the embedding has no dimension.
    #[error("empty input: {0}")]
    Empty(&'static str),
    /// The candidate graph of the exact assignment would exceed the configured limit.
    #[error("exact assignment of {rows} to {cols} points needs {entries} candidate pairs, above the limit of {limit}; use NearestNeighbor or Balanced, or raise ExactAssignment::max_edges")]
    TooLarge {
        /// Rows of the problem (the smaller side).
        rows: usize,
        /// Columns of the problem.
        cols: usize,
        /// Candidate pairs needed.
        entries: usize,
        /// The configured limit.
        limit: usize,
    },
    /// An invalid option value.
    #[error("invalid parameter: {0}")]
    InvalidParameter(String),
    /// A recovered map that is not a point map into the target (a [`PointMapRecovery`]
    /// implementation naming a vertex the target does not have).
    ///
    /// [`PointMapRecovery`]: crate::PointMapRecovery
    #[error(transparent)]
    PointMap(#[from] PointMapError),
}
