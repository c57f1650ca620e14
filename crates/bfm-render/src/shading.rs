//! Lambert + ambient lighting of a mesh seen by a camera.

use bfm_mesh::{TriMesh, Vector3};

use crate::camera::Camera;
use crate::error::RenderError;

/// Which normals light the surface.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Normals {
    /// One normal per face: flat facets.
    Face,
    /// Area-weighted vertex normals, lit at the vertices and interpolated (Gouraud).
    #[default]
    Vertex,
}

/// Lighting: `intensity = ambient + diffuse · max(0, n · light)`, two-sided (a face seen
/// from behind is lit with its flipped normal), multiplying the interpolated vertex colors.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shading {
    /// Face or vertex normals.
    pub normals: Normals,
    /// Light received everywhere, in `[0, 1]`-ish units (1 = full vertex color).
    pub ambient: f64,
    /// Weight of the directional (Lambert) term.
    pub diffuse: f64,
    /// Direction towards the light in camera coordinates (x right, y up, z towards the
    /// viewer); need not be unit length.
    pub light: Vector3<f64>,
}

impl Default for Shading {
    /// Vertex normals, ambient 0.35, diffuse 0.7, light from the upper left behind the
    /// viewer.
    fn default() -> Self {
        Self {
            normals: Normals::Vertex,
            ambient: 0.35,
            diffuse: 0.7,
            light: Vector3::new(-0.3, 0.5, 1.0),
        }
    }
}

impl Shading {
    /// Checks the parameters: finite non-negative weights, a non-zero light direction.
    pub fn validate(&self) -> Result<(), RenderError> {
        for (what, w) in [
            ("ambient light", self.ambient),
            ("diffuse light", self.diffuse),
        ] {
            if !(w.is_finite() && w >= 0.0) {
                return Err(RenderError::InvalidParameter {
                    what,
                    problem: format!("{w} is not a non-negative finite number"),
                });
            }
        }
        if !(self.light.iter().all(|c| c.is_finite()) && self.light.norm() > 0.0) {
            return Err(RenderError::InvalidParameter {
                what: "light direction",
                problem: format!("{:?} has no direction", self.light),
            });
        }
        Ok(())
    }
}

/// The lighting of one mesh under one camera, ready for per-face queries.
pub(crate) struct Lit {
    shading: Shading,
    /// Unit light direction in world coordinates.
    light: Vector3<f64>,
    /// Unit towards-the-viewer direction in world coordinates.
    to_viewer: Vector3<f64>,
    /// `n_v · light` per vertex (vertex normals only).
    vertex_dots: Vec<f64>,
}

impl Lit {
    /// Precomputes the light direction and, for vertex normals, every vertex's term.
    pub(crate) fn new(shading: &Shading, camera: &Camera, mesh: &TriMesh) -> Self {
        let l = shading.light.normalize();
        let light = camera.right() * l.x + camera.up() * l.y - camera.forward() * l.z;
        let vertex_dots = match shading.normals {
            Normals::Vertex => mesh
                .vertex_normals()
                .iter()
                .map(|n| n.dot(&light))
                .collect(),
            Normals::Face => Vec::new(),
        };
        Self {
            shading: *shading,
            light,
            to_viewer: -camera.forward(),
            vertex_dots,
        }
    }

    /// Light intensity at the three corners of face `f`, whose unnormalized normal is
    /// `cross`.
    pub(crate) fn face(&self, f: [u32; 3], cross: &Vector3<f64>) -> [f64; 3] {
        let side = if cross.dot(&self.to_viewer) < 0.0 {
            -1.0
        } else {
            1.0
        };
        let term = |dot: f64| self.shading.ambient + self.shading.diffuse * (side * dot).max(0.0);
        match self.shading.normals {
            Normals::Face => {
                let n = cross.try_normalize(0.0).unwrap_or_else(Vector3::zeros);
                [term(n.dot(&self.light)); 3]
            }
            Normals::Vertex => f.map(|v| term(self.vertex_dots[v as usize])),
        }
    }
}
