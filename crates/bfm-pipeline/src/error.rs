//! Errors of the pipeline: one variant per stage crate, plus invalid options.

use bfm_assign::AssignError;
use bfm_descriptors::DescriptorError;
use bfm_fmap::FmapError;
use bfm_geodesic::GeodesicError;
use bfm_laplace::LaplaceError;
use bfm_mesh::{MeshError, PointMapError};
use bfm_refine::RefineError;
use bfm_spectral::SpectralError;

/// What went wrong while matching two shapes.
#[derive(Debug, thiserror::Error)]
pub enum PipelineError {
    /// An option is out of range or inconsistent with the shapes.
    #[error("invalid option: {0}")]
    InvalidOption(String),
    /// The input conditioning found nothing to match on a shape (every face degenerate).
    #[error("shape {shape}: {source}")]
    Mesh {
        /// `A` or `B`.
        shape: char,
        /// The cause.
        source: MeshError,
    },
    /// Assembling the Laplace–Beltrami operator failed.
    #[error("laplacian of shape {shape}: {source}")]
    Laplace {
        /// `A` or `B`.
        shape: char,
        /// The cause.
        source: LaplaceError,
    },
    /// The eigensolver failed.
    #[error("spectrum of shape {shape}: {source}")]
    Spectral {
        /// `A` or `B`.
        shape: char,
        /// The cause.
        source: SpectralError,
    },
    /// Building the geodesic solver failed.
    #[error("geodesics: {0}")]
    Geodesic(#[from] GeodesicError),
    /// Descriptors, keypoints, regions or their matching failed.
    #[error("descriptors: {0}")]
    Descriptor(#[from] DescriptorError),
    /// Solving the functional map failed.
    #[error("functional map: {0}")]
    Fmap(#[from] FmapError),
    /// Point-map recovery failed.
    #[error("point map: {0}")]
    Assign(#[from] AssignError),
    /// Refinement failed.
    #[error("refinement: {0}")]
    Refine(#[from] RefineError),
    /// A point map does not fit the shapes it goes between (a map carried from the
    /// conditioned meshes to the inputs, a symmetry or landmark outside a shape).
    #[error("point map: {0}")]
    PointMap(#[from] PointMapError),
}
