//! Errors of descriptor computation, detection, matching and constraint assembly.

use bfm_geodesic::GeodesicError;
use bfm_spectral::SpectralError;
use thiserror::Error;

/// Why a descriptor, keypoint set, region set, matching or constraint set could not be
/// computed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum DescriptorError {
    /// Two inputs disagree in size (basis vs mesh, field vs graph, shape A vs shape B, ...).
    #[error("dimension mismatch: {0}")]
    DimensionMismatch(String),
    /// A parameter is out of its valid range.
    #[error("invalid parameter {name} = {value}: {reason}")]
    InvalidParameter {
        /// The parameter.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What is required of it.
        reason: &'static str,
    },
    /// The basis has no eigenvalue clearly above zero, so no diffusion time scale exists.
    #[error("the basis has no non-zero eigenvalue (eigenvalues {0:?}); use more basis functions")]
    NoPositiveEigenvalue(Vec<f64>),
    /// The basis has fewer than two distinct non-zero eigenvalues, so a descriptor that
    /// spreads over the spectrum has no range to spread over.
    #[error("{family} needs at least two distinct non-zero eigenvalues, but the basis of {eigenvalues} eigenpairs has fewer; use more basis functions")]
    NarrowSpectrum {
        /// The descriptor family.
        family: &'static str,
        /// The eigenpairs of the basis.
        eigenvalues: usize,
    },
    /// An input array or field contains NaN or infinity.
    #[error("non-finite value (NaN or infinity) in {0}")]
    NonFinite(&'static str),
    /// The operation needs geodesic distances but the context has no solver.
    #[error("{0} needs geodesic distances: give the shape context a distance solver")]
    MissingGeodesic(&'static str),
    /// Geodesic distances between two points of interest are infinite (different components).
    #[error(
        "vertices {0} and {1} lie in different connected components (infinite geodesic distance)"
    )]
    Disconnected(usize, usize),
    /// The geodesic solver failed.
    #[error("geodesic distances failed: {0}")]
    Geodesic(#[from] GeodesicError),
    /// A spectral basis operation failed.
    #[error("spectral basis operation failed: {0}")]
    Spectral(#[from] SpectralError),
}

/// Why a landmark file could not be read.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum LandmarkError {
    /// A line is not two non-negative integers.
    #[error("line {line}: expected two 0-based vertex indices `i j`, found {found:?}")]
    Syntax {
        /// 1-based line number.
        line: usize,
        /// The offending line (trimmed).
        found: String,
    },
    /// An index is beyond the vertices of its shape.
    #[error("line {line}: vertex {index} does not exist on shape {shape} ({n_vertices} vertices)")]
    OutOfRange {
        /// 1-based line number.
        line: usize,
        /// `'A'` or `'B'`.
        shape: char,
        /// The index.
        index: usize,
        /// Number of vertices of that shape.
        n_vertices: usize,
    },
    /// A vertex of shape A appears on two lines.
    #[error("line {line}: vertex {index} of shape A was already paired on line {first}")]
    Duplicate {
        /// 1-based line number of the repetition.
        line: usize,
        /// 1-based line number of the first occurrence.
        first: usize,
        /// The repeated vertex.
        index: usize,
    },
    /// The text contains no pair.
    #[error("no landmark pairs found")]
    Empty,
}

/// Checks that every entry of `values` is finite.
pub(crate) fn check_finite<'a>(
    values: impl IntoIterator<Item = &'a f64>,
    what: &'static str,
) -> Result<(), DescriptorError> {
    if values.into_iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(DescriptorError::NonFinite(what))
    }
}

/// Checks `value > 0` (finite).
pub(crate) fn positive(name: &'static str, value: f64) -> Result<(), DescriptorError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(DescriptorError::InvalidParameter {
            name,
            value,
            reason: "must be positive and finite",
        })
    }
}

/// Checks `count ≥ 1`.
pub(crate) fn at_least_one(name: &'static str, count: usize) -> Result<(), DescriptorError> {
    if count >= 1 {
        Ok(())
    } else {
        Err(DescriptorError::InvalidParameter {
            name,
            value: 0.0,
            reason: "must be at least 1",
        })
    }
}
