//! # bfm-render
//!
//! A headless software rasterizer to look at shape correspondences: no GPU, no system
//! libraries, PNG output.
//!
//! * colors: [`position_colors`] gives a shape a smooth, distinct coloring from its vertex
//!   positions; [`transfer_colors`] carries it through a point map A → B, and
//!   [`transfer_colors_by_pairs`] through sparse ground-truth pairs;
//! * views: an orthographic [`Camera`] fitted to meshes' bounds, looking along a fixed
//!   direction (default -z, y up) or along the smallest principal axis
//!   ([`ViewDirection::Principal`]) so that a flat-ish figure is seen face-on;
//! * [`render`] draws a [`Scene`] of [`Tile`]s: z-buffered triangles with
//!   Gouraud-interpolated vertex colors, Lambert + ambient [`Shading`] from face or vertex
//!   normals, optional supersampling; [`render_side_by_side`] lays meshes out left to
//!   right, optionally under one shared camera;
//! * [`Image::write_png`] writes the result, errors naming the file.
//!
//! ```
//! use bfm_mesh::{Point3, TriMesh};
//! use bfm_render::{position_colors, render_side_by_side, transfer_colors, RenderOptions};
//!
//! // Shape B, a square in the xy plane, and shape A, the same square mirrored in x.
//! let corners = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)];
//! let b = TriMesh::new(
//!     corners.iter().map(|&(x, y)| Point3::new(x, y, 0.0)).collect(),
//!     vec![[0, 1, 2], [0, 2, 3]],
//! )?;
//! let a = TriMesh::new(
//!     corners.iter().map(|&(x, y)| Point3::new(1.0 - x, y, 0.0)).collect(),
//!     vec![[0, 2, 1], [0, 3, 2]],
//! )?;
//! // Ground truth: vertex v of A is vertex v of B.
//! let colors_b = position_colors(&b);
//! let colors_a = transfer_colors(&colors_b, &bfm_mesh::PointMap::identity(4))?;
//!
//! let image = render_side_by_side(
//!     &[(&a, &colors_a), (&b, &colors_b)],
//!     64,
//!     64,
//!     &RenderOptions::default(),
//! )?;
//! assert_eq!((image.width(), image.height()), (128, 64));
//! // The point of A at the right edge is the point of B at the left edge: same color.
//! let left_of_b = image.pixel(64 + 6, 32).unwrap();
//! let right_of_a = image.pixel(64 - 7, 32).unwrap();
//! assert!(left_of_b.iter().zip(right_of_a).all(|(p, q)| p.abs_diff(q) <= 8));
//! // White background around the squares.
//! assert_eq!(image.pixel(0, 0), Some([255, 255, 255]));
//!
//! let path = std::env::temp_dir().join(format!("bfm-render-doc-{}.png", std::process::id()));
//! image.write_png(&path)?;
//! std::fs::remove_file(&path)?;
//!
//! // One color per vertex, or an error.
//! assert!(render_side_by_side(&[(&a, &colors_a[..3])], 8, 8, &RenderOptions::default()).is_err());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod camera;
mod color;
mod error;
mod image;
mod layout;
mod raster;
mod scene;
mod shading;

pub use camera::{Camera, ViewDirection};
pub use color::{
    position_colors, transfer_colors, transfer_colors_by_pairs, Rgb, VertexColors, UNMATCHED,
};
pub use error::RenderError;
pub use image::{Image, MAX_DIMENSION, MAX_PIXELS};
pub use layout::{render_side_by_side, side_by_side_scene, RenderOptions};
pub use scene::{render, ColoredMesh, Scene, Tile, MAX_SUPERSAMPLING};
pub use shading::{Normals, Shading};
