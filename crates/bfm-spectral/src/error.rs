//! Errors of the eigensolvers and of basis operations.

use thiserror::Error;

/// Everything that can go wrong when computing or using a spectral basis.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SpectralError {
    /// `k = 0` eigenpairs were requested.
    #[error("k = 0 eigenpairs requested; ask for at least one")]
    ZeroK,
    /// More eigenpairs were requested than the problem can deliver (`k` must be below `n`).
    #[error("k = {k} eigenpairs requested for a problem with n = {n} vertices; k must be smaller than n")]
    TooManyEigenpairs {
        /// Requested number of eigenpairs.
        k: usize,
        /// Problem size.
        n: usize,
    },
    /// The stiffness matrix is not square, or the mass does not match it, or an input array
    /// has the wrong number of rows.
    #[error("dimension mismatch: {0}")]
    DimensionMismatch(String),
    /// An input contains NaN or infinity.
    #[error("non-finite value (NaN or infinity) in {0}")]
    NonFinite(&'static str),
    /// The stiffness matrix is not symmetric.
    #[error("stiffness matrix is not symmetric: W[{row},{col}] = {value} but W[{col},{row}] = {transposed}")]
    NotSymmetric {
        /// Row of the offending entry.
        row: usize,
        /// Column of the offending entry.
        col: usize,
        /// `W[row, col]`.
        value: f64,
        /// `W[col, row]` (0 if not stored).
        transposed: f64,
    },
    /// A diagonal mass entry is not strictly positive.
    #[error("mass entry {index} is {value}; the mass must be positive definite")]
    NonPositiveMass {
        /// Vertex index.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// The shifted matrix `W − σM` (or the mass, for the dense solver) could not be factored:
    /// W is not positive semi-definite, M is not positive definite, or σ is not below the spectrum.
    #[error("factorization failed: {0}")]
    Factorization(String),
    /// The problem is too large for the dense solver.
    #[error("n = {n} exceeds the dense solver's limit of {max} vertices; use ShiftInvertLanczos")]
    TooLargeForDense {
        /// Problem size.
        n: usize,
        /// Configured limit.
        max: usize,
    },
    /// The iteration did not converge within the restart budget.
    #[error("eigensolver did not converge: {converged} of {wanted} eigenpairs after {restarts} restarts")]
    NoConvergence {
        /// Eigenpairs converged.
        converged: usize,
        /// Eigenpairs requested.
        wanted: usize,
        /// Restarts performed.
        restarts: usize,
    },
    /// A solver parameter is invalid (e.g. a Krylov dimension too small for k).
    #[error("invalid solver parameter: {0}")]
    InvalidParameter(String),
    /// A dense LAPACK routine failed.
    #[error("dense eigensolver failed: {0}")]
    Dense(String),
}
