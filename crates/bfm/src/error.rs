//! The errors a subcommand can end with; each prints as one plain line.

use thiserror::Error;

/// Why a subcommand failed.
#[derive(Debug, Error)]
pub enum CliError {
    /// Reading or writing a file failed (the message names the file).
    #[error(transparent)]
    Io(#[from] bfm::io::IoError),
    /// A mesh could not be built.
    #[error(transparent)]
    Mesh(#[from] bfm::mesh::MeshError),
    /// Generating a built-in shape failed.
    #[error(transparent)]
    Shape(#[from] bfm::shapes::ShapeError),
    /// Assembling a Laplacian failed.
    #[error(transparent)]
    Laplace(#[from] bfm::laplace::LaplaceError),
    /// An eigensolver failed.
    #[error(transparent)]
    Spectral(#[from] bfm::spectral::SpectralError),
    /// A distance solver failed.
    #[error(transparent)]
    Geodesic(#[from] bfm::geodesic::GeodesicError),
    /// The matching pipeline failed.
    #[error(transparent)]
    Pipeline(#[from] bfm::pipeline::PipelineError),
    /// Evaluation failed (the message names the file or shape).
    #[error(transparent)]
    Eval(#[from] bfm::eval::EvalError),
    /// An argument is out of range or inconsistent with the input.
    #[error("{0}")]
    Invalid(String),
}
