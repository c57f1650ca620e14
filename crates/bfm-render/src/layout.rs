//! Several meshes side by side, one tile each, with fitted cameras.

use bfm_mesh::TriMesh;

use crate::camera::{Camera, ViewDirection};
use crate::color::Rgb;
use crate::error::RenderError;
use crate::image::Image;
use crate::scene::{render, ColoredMesh, Scene, Tile};
use crate::shading::Shading;

/// How [`render_side_by_side`] frames and lights its tiles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RenderOptions {
    /// View direction of every tile.
    pub view: ViewDirection,
    /// Fraction of a tile left empty on each side, in `[0, 0.5)`.
    pub margin: f64,
    /// One camera fitted to all meshes together (same direction and scale in every tile,
    /// so sizes and poses compare), instead of one per mesh filling its tile.
    pub same_view: bool,
    /// Lighting.
    pub shading: Shading,
    /// Samples per pixel side (see [`Scene::supersampling`]).
    pub supersampling: u32,
    /// Background color.
    pub background: Rgb,
}

impl Default for RenderOptions {
    /// Default view (-z, y up), 5 % margin, same view for all, default shading, 2×2
    /// supersampling, white background.
    fn default() -> Self {
        Self {
            view: ViewDirection::default(),
            margin: 0.05,
            same_view: true,
            shading: Shading::default(),
            supersampling: 2,
            background: [255; 3],
        }
    }
}

/// The scene of [`render_side_by_side`]: tile `i` at `x = i · tile_width`, showing mesh `i`.
pub fn side_by_side_scene<'a>(
    items: &[(&'a TriMesh, &'a [Rgb])],
    tile_width: u32,
    tile_height: u32,
    options: &RenderOptions,
) -> Result<Scene<'a>, RenderError> {
    if items.is_empty() {
        return Err(RenderError::InvalidParameter {
            what: "side-by-side items",
            problem: "no mesh to render".into(),
        });
    }
    let width = u32::try_from(items.len())
        .ok()
        .and_then(|n| n.checked_mul(tile_width))
        .ok_or_else(|| {
            RenderError::InvalidSize(format!("{} tiles of width {tile_width}", items.len()))
        })?;
    if tile_width == 0 || tile_height == 0 {
        return Err(RenderError::InvalidSize(format!(
            "tiles of {tile_width}x{tile_height} pixels"
        )));
    }
    let aspect = f64::from(tile_width) / f64::from(tile_height);
    let fit = |meshes: &[&TriMesh]| Camera::fit(meshes, &options.view, aspect, options.margin);
    let shared = if options.same_view {
        let all: Vec<&TriMesh> = items.iter().map(|(mesh, _)| *mesh).collect();
        Some(fit(&all)?)
    } else {
        None
    };
    let tiles = items
        .iter()
        .enumerate()
        .map(|(i, &(mesh, colors))| {
            Ok(Tile {
                x: i as u32 * tile_width,
                y: 0,
                width: tile_width,
                height: tile_height,
                camera: match shared {
                    Some(camera) => camera,
                    None => fit(&[mesh])?,
                },
                meshes: vec![ColoredMesh { mesh, colors }],
            })
        })
        .collect::<Result<_, RenderError>>()?;
    Ok(Scene {
        width,
        height: tile_height,
        background: options.background,
        shading: options.shading,
        supersampling: options.supersampling,
        tiles,
    })
}

/// Renders `items` (a mesh and its vertex colors each) side by side, left to right, each
/// in a `tile_width × tile_height` tile.
pub fn render_side_by_side(
    items: &[(&TriMesh, &[Rgb])],
    tile_width: u32,
    tile_height: u32,
    options: &RenderOptions,
) -> Result<Image, RenderError> {
    render(&side_by_side_scene(
        items,
        tile_width,
        tile_height,
        options,
    )?)
}
