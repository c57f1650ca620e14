//! The error type of the evaluation harness: which file or input, and what is wrong.

use std::path::PathBuf;

use bfm_geodesic::GeodesicError;
use bfm_io::IoError;
use bfm_mesh::PointMapError;
use bfm_pipeline::PipelineError;
use thiserror::Error;

/// Why an evaluation step failed.
#[derive(Debug, Error)]
pub enum EvalError {
    /// Reading a mesh, `.vts` or `.map` file failed (the message names the file and line).
    #[error(transparent)]
    Io(#[from] IoError),
    /// A point map does not fit the shapes it is carried between (a map of the matcher
    /// taken from the points of clouds to the vertices of their meshes).
    #[error(transparent)]
    PointMap(#[from] PointMapError),
    /// The operating system failed on a file the harness reads or writes itself.
    #[error("{}: {source}", path.display())]
    File {
        /// The file or folder.
        path: PathBuf,
        /// The system error.
        source: std::io::Error,
    },
    /// A line of a pair list does not hold exactly two shape names.
    #[error("{}:{line}: expected two shape names separated by a tab, found {found}", path.display())]
    BadPairLine {
        /// The pair list.
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// What the line holds, described.
        found: String,
    },
    /// A pair list without any pair.
    #[error("{}: the pair list has no pairs", path.display())]
    NoPairs {
        /// The pair list.
        path: PathBuf,
    },
    /// A shape name that is not in the dataset.
    #[error("unknown shape `{name}`: {} does not exist", path.display())]
    UnknownShape {
        /// The name asked for.
        name: String,
        /// The mesh file looked for.
        path: PathBuf,
    },
    /// The ground truth of a shape is inconsistent with another file.
    #[error("{}: {problem}", path.display())]
    GroundTruth {
        /// The `.vts` or `.sym.vts` file.
        path: PathBuf,
        /// What is wrong.
        problem: String,
    },
    /// A shape whose ground truth does not fit its mesh.
    #[error("shape `{shape}`: {problem}")]
    InvalidShape {
        /// The shape.
        shape: String,
        /// What is wrong.
        problem: String,
    },
    /// A pair selection string that does not parse.
    #[error("invalid pair selection `{input}`: {problem} (expected `all`, `every:N` or `first:N` with N ≥ 1, or `tuning:FILE` / `validation:FILE`)")]
    BadSelection {
        /// The string given.
        input: String,
        /// What is wrong with it.
        problem: String,
    },
    /// A point map with the wrong number of entries.
    #[error("map {map}: has {found} entries, but the source shape has {expected} vertices")]
    MapLength {
        /// The map's file or name.
        map: String,
        /// Its length.
        found: usize,
        /// The source shape's vertex count.
        expected: usize,
    },
    /// A point map into a target of another size than the target shape.
    #[error("map {map}: maps into {found} vertices, but the target shape has {n_target} vertices")]
    MapTarget {
        /// The map's file or name.
        map: String,
        /// The number of target vertices of the map.
        found: usize,
        /// The target shape's vertex count.
        n_target: usize,
    },
    /// A map file expected for a pair is absent.
    #[error("missing map for pair {pair_a} → {pair_b}: {} does not exist", path.display())]
    MissingMap {
        /// Source shape.
        pair_a: String,
        /// Target shape.
        pair_b: String,
        /// The file looked for.
        path: PathBuf,
    },
    /// A folder without any `.map` file, directly or in method subfolders.
    #[error("{}: no .map files, neither directly nor in method subfolders", path.display())]
    NoMaps {
        /// The folder.
        path: PathBuf,
    },
    /// Source and target ground truth list different numbers of template points.
    #[error("ground truth of {source_shape} has {source_points} points but that of {target_shape} has {target_points}")]
    TemplateMismatch {
        /// Source shape.
        source_shape: String,
        /// Its template point count.
        source_points: usize,
        /// Target shape.
        target_shape: String,
        /// Its template point count.
        target_points: usize,
    },
    /// Geodesic rows that were not computed for the target shape being scored.
    #[error("geodesic rows of `{rows_shape}` do not fit target `{target_shape}`: {problem}")]
    RowsMismatch {
        /// The shape the rows belong to.
        rows_shape: String,
        /// The target being scored.
        target_shape: String,
        /// What does not fit.
        problem: String,
    },
    /// A target mesh with zero (or non-finite) area: errors cannot be normalized.
    #[error("target shape `{shape}` has area {area}, errors cannot be normalized")]
    DegenerateArea {
        /// The shape.
        shape: String,
        /// Its area.
        area: f64,
    },
    /// The geodesic solver failed on a mesh.
    #[error("geodesic distances on `{shape}`: {source}")]
    Geodesic {
        /// The shape.
        shape: String,
        /// The solver's error.
        source: GeodesicError,
    },
    /// Rendering the matching-rate plot failed.
    #[error("{}: cannot draw the plot: {message}", path.display())]
    Plot {
        /// The PNG file.
        path: PathBuf,
        /// The drawing library's message.
        message: String,
    },
    /// A report or shard file that bfm did not write, or that does not fit the others.
    #[error("{}: {problem}", path.display())]
    BadReport {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        problem: String,
    },
    /// A method name that [`crate::Method::named`] does not know.
    #[error("unknown method {name:?}: expected {expected}")]
    UnknownMethod {
        /// The name given.
        name: String,
        /// The names known, comma-separated.
        expected: String,
    },
    /// The pipeline failed on a pair (its mesh files named).
    #[error("matching {} to {}: {source}", a.display(), b.display())]
    Pipeline {
        /// The source shape's mesh file.
        a: PathBuf,
        /// The target shape's mesh file.
        b: PathBuf,
        /// The pipeline's error.
        source: PipelineError,
    },
    /// Nothing to report (no records, or no records of the kind asked for).
    #[error("nothing to report: {0}")]
    Empty(String),
}

impl EvalError {
    /// An operating-system error on `path`.
    pub(crate) fn file(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Self::File {
            path: path.into(),
            source,
        }
    }
}
