//! A scene of tiles, each showing colored meshes through its own camera, and its render.

use bfm_mesh::TriMesh;

use crate::camera::Camera;
use crate::color::{check_colors, Rgb};
use crate::error::RenderError;
use crate::image::{check_dimensions, Image};
use crate::raster::{Corner, Samples};
use crate::shading::{Lit, Shading};

/// Largest accepted supersampling factor.
pub const MAX_SUPERSAMPLING: u32 = 4;

/// A mesh and one color per vertex.
#[derive(Debug, Clone, Copy)]
pub struct ColoredMesh<'a> {
    /// The mesh.
    pub mesh: &'a TriMesh,
    /// Its vertex colors, `mesh.n_vertices()` of them.
    pub colors: &'a [Rgb],
}

/// A rectangle of the image showing meshes through one camera, with its own depth buffer
/// (meshes of one tile hide each other; tiles do not interact, later ones overwrite
/// earlier ones where they overlap).
#[derive(Debug, Clone)]
pub struct Tile<'a> {
    /// Left column in the image.
    pub x: u32,
    /// Top row in the image.
    pub y: u32,
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// The view; its visible rectangle is stretched onto the tile, so give it the tile's
    /// aspect ratio (as [`Camera::fit`] does).
    pub camera: Camera,
    /// What the tile shows.
    pub meshes: Vec<ColoredMesh<'a>>,
}

/// Everything [`render`] needs.
#[derive(Debug, Clone)]
pub struct Scene<'a> {
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Color of pixels no triangle covers.
    pub background: Rgb,
    /// Lighting of every mesh.
    pub shading: Shading,
    /// Samples per pixel side, `1..=`[`MAX_SUPERSAMPLING`] (2 = 4 samples per pixel,
    /// averaged: anti-aliased edges).
    pub supersampling: u32,
    /// The tiles, drawn in order.
    pub tiles: Vec<Tile<'a>>,
}

/// Renders a scene: orthographic projection, z-buffered triangles with Gouraud-interpolated
/// vertex colors times Lambert + ambient lighting, on the background color.
///
/// Fails on color lists of the wrong length, tiles outside the image, bad sizes or
/// lighting parameters.
pub fn render(scene: &Scene<'_>) -> Result<Image, RenderError> {
    validate(scene)?;
    let mut image = Image::new(scene.width, scene.height, scene.background)?;
    let factor = scene.supersampling as usize;
    let mut samples = Samples::new(0, 0, scene.background);
    for tile in &scene.tiles {
        samples.reset(
            tile.width as usize * factor,
            tile.height as usize * factor,
            scene.background,
        );
        for item in &tile.meshes {
            draw_mesh(&mut samples, &tile.camera, &scene.shading, item);
        }
        samples.resolve(factor, &mut image, tile.x, tile.y);
    }
    Ok(image)
}

fn validate(scene: &Scene<'_>) -> Result<(), RenderError> {
    check_dimensions("image", scene.width, scene.height, 1)?;
    if !(1..=MAX_SUPERSAMPLING).contains(&scene.supersampling) {
        return Err(RenderError::InvalidSize(format!(
            "supersampling {} is not in 1..={MAX_SUPERSAMPLING}",
            scene.supersampling
        )));
    }
    scene.shading.validate()?;
    for (t, tile) in scene.tiles.iter().enumerate() {
        let samples = scene.supersampling * scene.supersampling;
        check_dimensions(&format!("tile {t}"), tile.width, tile.height, samples)?;
        let fits = |start: u32, len: u32, total: u32| {
            u64::from(start) + u64::from(len) <= u64::from(total)
        };
        if !(fits(tile.x, tile.width, scene.width) && fits(tile.y, tile.height, scene.height)) {
            return Err(RenderError::TileOutside {
                tile: t,
                x: tile.x,
                y: tile.y,
                width: tile.width,
                height: tile.height,
                image_width: scene.width,
                image_height: scene.height,
            });
        }
        for (m, item) in tile.meshes.iter().enumerate() {
            check_colors(format!("mesh {m} of tile {t}"), item.colors, item.mesh)?;
        }
    }
    Ok(())
}

/// Projects, lights and rasterizes every face of one mesh.
fn draw_mesh(samples: &mut Samples, camera: &Camera, shading: &Shading, item: &ColoredMesh<'_>) {
    let (w, h) = (samples.width() as f64, samples.height() as f64);
    let mesh = item.mesh;
    let screen: Vec<[f64; 3]> = mesh
        .vertices()
        .iter()
        .map(|p| {
            let [x, y, depth] = camera.project(p);
            [0.5 * (x + 1.0) * w, 0.5 * (1.0 - y) * h, depth]
        })
        .collect();
    let lit = Lit::new(shading, camera, mesh);
    let vertices = mesh.vertices();
    for &face in mesh.faces() {
        let [a, b, c] = face.map(|v| vertices[v as usize]);
        let cross = (b - a).cross(&(c - a));
        let intensity = lit.face(face, &cross);
        let corners = std::array::from_fn(|k| {
            let v = face[k] as usize;
            let [x, y, depth] = screen[v];
            Corner {
                x,
                y,
                depth,
                color: item.colors[v].map(|ch| f64::from(ch) * intensity[k]),
            }
        });
        samples.draw(corners);
    }
}
