//! Errors of the refinement methods.

use bfm_assign::AssignError;
use bfm_fmap::FmapError;
use bfm_geodesic::GeodesicError;
use bfm_spectral::SpectralError;
use thiserror::Error;

/// Everything that can go wrong while refining a functional map.
#[derive(Debug, Error)]
pub enum RefineError {
    /// Building a functional map failed.
    #[error(transparent)]
    Fmap(#[from] FmapError),
    /// Recovering a point map failed.
    #[error(transparent)]
    Assign(#[from] AssignError),
    /// Projecting onto a basis failed.
    #[error(transparent)]
    Spectral(#[from] SpectralError),
    /// Geodesic sampling failed.
    #[error(transparent)]
    Geodesic(#[from] GeodesicError),
    /// Shapes of the inputs do not fit together.
    #[error("dimension mismatch: {0}")]
    DimensionMismatch(String),
    /// An invalid option value.
    #[error("invalid parameter: {0}")]
    InvalidParameter(String),
    /// A dense linear-algebra routine failed.
    #[error("linear algebra failed: {0}")]
    LinearAlgebra(String),
}
