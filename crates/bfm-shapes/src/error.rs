//! Errors of the shape generators.

use bfm_mesh::MeshError;
use thiserror::Error;

use crate::figure::Bone;

/// Why a shape could not be built.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ShapeError {
    /// A numeric parameter is out of its valid range.
    #[error("invalid parameter `{name}` = {value}: {reason}")]
    InvalidParameter {
        /// Name of the parameter.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What the valid range is.
        reason: String,
    },
    /// Two body parts of a pose touch or come too close, which would change the topology
    /// of the figure's surface.
    #[error(
        "pose brings {a:?} and {b:?} within {gap:.4} of each other (needs at least {needed:.4})"
    )]
    SelfContact {
        /// First bone.
        a: Bone,
        /// Second bone.
        b: Bone,
        /// Their surface gap in this pose.
        gap: f64,
        /// The smallest gap the mesher can resolve safely.
        needed: f64,
    },
    /// The meshed surface failed a final validity check (closed, manifold, oriented,
    /// genus 0, no degenerate faces).
    #[error("meshing produced an invalid surface: {0}")]
    InvalidSurface(String),
    /// The generated vertex/face lists were rejected by [`bfm_mesh::TriMesh::new`].
    #[error(transparent)]
    Mesh(#[from] MeshError),
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, ShapeError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ShapeError::InvalidParameter {
            name,
            value,
            reason: "must be finite and positive".into(),
        })
    }
}

/// Checks that a count is at least `min`.
pub(crate) fn at_least(name: &'static str, value: usize, min: usize) -> Result<usize, ShapeError> {
    if value >= min {
        Ok(value)
    } else {
        Err(ShapeError::InvalidParameter {
            name,
            value: value as f64,
            reason: format!("must be at least {min}"),
        })
    }
}
