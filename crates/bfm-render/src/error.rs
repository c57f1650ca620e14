//! Errors of color transfer, view setup, rendering and PNG output.

use std::path::PathBuf;

use thiserror::Error;

/// Everything that can go wrong in bfm-render.
#[derive(Debug, Error)]
pub enum RenderError {
    /// A color list does not have one entry per vertex.
    #[error("{what} has {found} colors, but the mesh has {expected} vertices")]
    ColorCount {
        /// Which color list.
        what: String,
        /// Its length.
        found: usize,
        /// The number of vertices it must cover.
        expected: usize,
    },
    /// A correspondence refers to a vertex that does not exist.
    #[error("{what}: entry {entry} is vertex {index}, but that shape has {n_vertices} vertices")]
    IndexOutOfRange {
        /// Which correspondence (map, pair list).
        what: &'static str,
        /// Position of the entry in its list.
        entry: usize,
        /// The offending 0-based vertex index.
        index: u64,
        /// Number of vertices of the shape it indexes.
        n_vertices: usize,
    },
    /// Image, tile or supersampling dimensions that cannot be rendered.
    #[error("invalid size: {0}")]
    InvalidSize(String),
    /// A view, lighting or layout parameter that cannot be used.
    #[error("invalid {what}: {problem}")]
    InvalidParameter {
        /// The parameter.
        what: &'static str,
        /// Why it is rejected.
        problem: String,
    },
    /// A tile does not lie inside the image.
    #[error("tile {tile} at ({x}, {y}) of size {width}x{height} does not fit in the {image_width}x{image_height} image")]
    TileOutside {
        /// Index of the tile in the scene.
        tile: usize,
        /// Left column of the tile.
        x: u32,
        /// Top row of the tile.
        y: u32,
        /// Tile width.
        width: u32,
        /// Tile height.
        height: u32,
        /// Image width.
        image_width: u32,
        /// Image height.
        image_height: u32,
    },
    /// Creating or writing an output file failed.
    #[error("{}: {source}", .path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating-system error.
        source: std::io::Error,
    },
    /// The PNG encoder failed.
    #[error("{}: PNG encoding failed: {source}", .path.display())]
    Png {
        /// The file.
        path: PathBuf,
        /// The encoder's error.
        source: png::EncodingError,
    },
}
