//! Errors of the distance solvers and helpers.

use thiserror::Error;

/// Why a distance computation could not be carried out.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum GeodesicError {
    /// No source was given.
    #[error("no source given: at least one source is needed")]
    NoSources,
    /// A source vertex does not exist.
    #[error("source vertex {vertex} does not exist: the mesh has {n_vertices} vertices")]
    VertexOutOfRange {
        /// The requested vertex.
        vertex: usize,
        /// Number of vertices of the mesh.
        n_vertices: usize,
    },
    /// A source face does not exist.
    #[error("source face {face} does not exist: the mesh has {n_faces} faces")]
    FaceOutOfRange {
        /// The requested face.
        face: usize,
        /// Number of faces of the mesh.
        n_faces: usize,
    },
    /// Barycentric coordinates that are not finite, negative, or do not sum to one.
    #[error(
        "barycentric coordinates {bary:?} in face {face} must be finite, non-negative and sum to 1"
    )]
    InvalidBarycentric {
        /// The face.
        face: usize,
        /// The coordinates given.
        bary: [f64; 3],
    },
    /// A source lies in a face of zero area, where in-face distances are undefined.
    #[error("source face {face} has zero area (edge lengths {lengths:?})")]
    DegenerateSourceFace {
        /// The face.
        face: usize,
        /// Its edge lengths.
        lengths: [f64; 3],
    },
    /// An initial distance that is negative, NaN or infinite.
    #[error("initial distance {value} of source {source_index} must be finite and non-negative")]
    InvalidInitialDistance {
        /// Position of the source in the list.
        source_index: usize,
        /// The value given.
        value: f64,
    },
    /// The solver cannot honour a feature of the request.
    #[error("{solver} does not support {what}")]
    Unsupported {
        /// The solver.
        solver: &'static str,
        /// What it cannot do.
        what: &'static str,
    },
    /// The output buffer has the wrong length.
    #[error("output buffer has {found} entries, expected one per vertex ({expected})")]
    OutputSize {
        /// Its length.
        found: usize,
        /// The number of vertices.
        expected: usize,
    },
    /// A distance matrix would exceed the configured memory limit.
    #[error("a {rows}×{cols} f32 distance matrix needs {needed} bytes ({:.2} GiB), over the limit of {limit} bytes ({:.2} GiB)", *.needed as f64 / GIB, *.limit as f64 / GIB)]
    MatrixTooLarge {
        /// Rows requested.
        rows: usize,
        /// Columns (vertices).
        cols: usize,
        /// Bytes the matrix would take.
        needed: u64,
        /// The configured limit in bytes.
        limit: u64,
    },
    /// More samples requested than there are vertices.
    #[error("cannot sample {requested} distinct vertices from a mesh with {n_vertices}")]
    TooManySamples {
        /// Samples requested.
        requested: usize,
        /// Number of vertices.
        n_vertices: usize,
    },
    /// A linear system of the heat method could not be factorized.
    #[error("the {system} system of the heat method could not be factorized: {reason}")]
    Factorization {
        /// Which system (heat flow or Poisson).
        system: &'static str,
        /// The solver's message.
        reason: String,
    },
    /// A point cloud from which no solver could be built (too few points, a non-finite
    /// coordinate, duplicate points, a neighbour count out of range, …).
    #[error("invalid point cloud: {0}")]
    PointCloud(bfm_laplace::LaplaceError),
    /// The mesh cannot be used by this solver.
    #[error("invalid mesh for {solver}: {reason}")]
    InvalidMesh {
        /// The solver.
        solver: &'static str,
        /// What is wrong.
        reason: String,
    },
}

const GIB: f64 = (1u64 << 30) as f64;
