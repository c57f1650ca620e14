//! The errors a subcommand can end with; each prints as one plain line.

use std::fmt::Display;
use std::path::{Path, PathBuf};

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
    /// A point map does not fit the shapes it is carried between.
    #[error(transparent)]
    PointMap(#[from] bfm::mesh::PointMapError),
    /// Generating a built-in shape failed.
    #[error(transparent)]
    Shape(#[from] bfm::shapes::ShapeError),
    /// Evaluation failed (the message names the file or shape).
    #[error(transparent)]
    Eval(#[from] bfm::eval::EvalError),
    /// A step failed on one input file: the file, the step and the cause.
    #[error("{}: {message}", path.display())]
    InFile {
        /// The input file.
        path: PathBuf,
        /// What failed and why.
        message: String,
    },
    /// An argument is out of range or inconsistent with the input.
    #[error("{0}")]
    Invalid(String),
}

impl CliError {
    /// A converter of a step's error on the file `path` into [`CliError::InFile`], the
    /// message `step: cause` (e.g. `Laplace–Beltrami operator: vertex 3 has zero area`).
    pub fn in_file<'a, E: Display>(path: &'a Path, step: &'a str) -> impl Fn(E) -> CliError + 'a {
        move |e| CliError::InFile {
            path: path.to_path_buf(),
            message: format!("{step}: {e}"),
        }
    }
}
