//! Errors of functional-map estimation.

use bfm_spectral::SpectralError;
use thiserror::Error;

/// Everything that can go wrong when building or solving for a functional map.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FmapError {
    /// Array shapes do not fit together.
    #[error("dimension mismatch: {0}")]
    DimensionMismatch(String),
    /// The mesh cannot carry the operator (a vertex without a face of positive area).
    #[error("degenerate mesh: {0}")]
    DegenerateMesh(String),
    /// An input contains NaN or infinity.
    #[error("non-finite value (NaN or infinity) in {0}")]
    NonFinite(&'static str),
    /// A point map into a target of another size than the shape it should map into.
    #[error("the point map maps into {n_target} vertices, but the shape has {n} vertices")]
    PointMapTarget {
        /// The number of target vertices of the point map.
        n_target: usize,
        /// Number of vertices of the shape it should map into.
        n: usize,
    },
    /// The closed-form system of one row of C is singular (too few descriptors and no
    /// regularizing term for that row).
    #[error(
        "closed-form system of row {row} of C is singular; add descriptors or a Laplacian term"
    )]
    Singular {
        /// Row of C.
        row: usize,
    },
    /// The quadratic form of the energy is singular (its minimizer is not unique).
    #[error("the energy's quadratic form is singular; add descriptors or a Laplacian term")]
    SingularEnergy,
    /// A least-squares fit of C whose correspondences do not determine it (too few or
    /// linearly dependent rows).
    #[error("least-squares fit of C is rank deficient: {0}")]
    RankDeficient(String),
    /// The closed form was requested but a term has none.
    #[error("term {0} has no closed form; use the L-BFGS solver")]
    NoClosedForm(usize),
    /// The problem has no energy term.
    #[error("the problem has no energy term")]
    Empty,
    /// An invalid option value.
    #[error("invalid parameter: {0}")]
    InvalidParameter(String),
    /// An error of the spectral basis.
    #[error(transparent)]
    Spectral(#[from] SpectralError),
}
