//! Errors raised by the validating constructors of [`crate::TriMesh`].

use thiserror::Error;

/// A problem that makes a vertex/face list unusable as a triangle mesh.
///
/// Softer problems (zero-area faces, non-manifold edges, boundaries, ...) do not
/// prevent construction; they are listed by [`crate::MeshReport`].
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MeshError {
    /// The mesh has no vertices or no faces.
    #[error("mesh is empty: {vertices} vertices, {faces} faces")]
    Empty {
        /// Number of vertices given.
        vertices: usize,
        /// Number of faces given.
        faces: usize,
    },
    /// A vertex coordinate is NaN or infinite.
    #[error("vertex {vertex} has a non-finite coordinate ({x}, {y}, {z})")]
    NonFiniteVertex {
        /// Index of the vertex.
        vertex: usize,
        /// x coordinate.
        x: f64,
        /// y coordinate.
        y: f64,
        /// z coordinate.
        z: f64,
    },
    /// A vertex coordinate exceeds [`crate::MAX_COORDINATE`] in magnitude, beyond which edge
    /// lengths stop being representable.
    #[error("vertex {vertex} has a coordinate beyond ±2^1021 ({x:e}, {y:e}, {z:e}): its edge lengths would overflow; rescale the mesh")]
    CoordinateTooLarge {
        /// Index of the vertex.
        vertex: usize,
        /// x coordinate.
        x: f64,
        /// y coordinate.
        y: f64,
        /// z coordinate.
        z: f64,
    },
    /// The mesh's longest edge lies outside [`crate::EDGE_LENGTH_RANGE`], where the
    /// intrinsic algorithms (Laplacians, geodesic distances) keep their squared lengths,
    /// areas and eigenvalues within `f64`.
    #[error("the longest edge is {longest_edge:.3e} long, outside {:e}..={:e}: areas and squared lengths would overflow or underflow f64; rescale the mesh", crate::EDGE_LENGTH_RANGE.start(), crate::EDGE_LENGTH_RANGE.end())]
    Scale {
        /// Length of the longest edge.
        longest_edge: f64,
    },
    /// Every face is degenerate, so nothing of the surface is left to work on.
    #[error("every face is degenerate ({faces} of them: zero area, or an area below {ratio:e} times the longest edge squared); nothing is left", ratio = crate::DEGENERATE_AREA_RATIO)]
    AllFacesDegenerate {
        /// Number of faces of the mesh.
        faces: usize,
    },
    /// A scale factor that is zero or not finite.
    #[error("invalid scale factor {0}: it must be finite and non-zero")]
    InvalidScale(f64),
    /// A face refers to a vertex that does not exist.
    #[error("face {face} refers to vertex {index}, but the mesh has {n_vertices} vertices")]
    IndexOutOfRange {
        /// Index of the face.
        face: usize,
        /// The offending vertex index.
        index: u64,
        /// Number of vertices of the mesh.
        n_vertices: usize,
    },
    /// A face uses the same vertex twice.
    #[error("face {face} repeats a vertex: [{}, {}, {}]", .indices[0], .indices[1], .indices[2])]
    RepeatedIndex {
        /// Index of the face.
        face: usize,
        /// The face's three vertex indices.
        indices: [u32; 3],
    },
    /// An intrinsic edge length is negative, NaN or infinite.
    #[error("face {face} has invalid edge lengths {lengths:?}")]
    InvalidLength {
        /// Index of the face.
        face: usize,
        /// Its three edge lengths.
        lengths: [f64; 3],
    },
    /// The mesh has more vertices than a `u32` index can address.
    #[error("mesh has {0} vertices, more than u32 indices can address")]
    TooManyVertices(usize),
    /// Two arrays that must have the same length do not.
    #[error("size mismatch: {what} has {found} entries, expected {expected}")]
    SizeMismatch {
        /// What was measured.
        what: &'static str,
        /// Its length.
        found: usize,
        /// The expected length.
        expected: usize,
    },
}
