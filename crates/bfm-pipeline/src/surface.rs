//! A mesh or a point cloud as the single-shape stages work on it: the mesh as it is, or the
//! cloud as the mesh of its local triangulations, which keeps the cloud's points as
//! vertices, in their order.

use bfm_geodesic::{GeodesicError, HeatMethod, HeatOptions};
use bfm_laplace::{point_cloud_mesh, CloudNeighbors, LaplaceError, LaplaceOperator, Robust};
use bfm_mesh::{Shape, TriMesh};

use crate::options::LaplacianKind;

/// A mesh, or a point cloud with its local triangulations ([`point_cloud_mesh`]).
#[derive(Debug, Clone)]
pub struct Surface {
    /// The mesh, or the cloud's mesh (the cloud's points as vertices, in order).
    pub mesh: TriMesh,
    /// For a cloud, the neighbourhoods it was triangulated with; its Laplacian is the
    /// point-cloud Laplacian with the same ones.
    pub cloud: Option<CloudNeighbors>,
}

impl Surface {
    /// A mesh as it is; a cloud triangulated with `neighbors`.
    pub fn new(shape: Shape, neighbors: CloudNeighbors) -> Result<Self, LaplaceError> {
        match shape {
            Shape::Mesh(mesh) => Ok(Self { mesh, cloud: None }),
            Shape::Cloud(cloud) => Ok(Self {
                mesh: point_cloud_mesh(cloud.points(), neighbors)?,
                cloud: Some(neighbors),
            }),
        }
    }

    /// The Laplace–Beltrami operator: `kind` of a mesh, the point-cloud Laplacian of a cloud.
    pub fn operator(&self, kind: LaplacianKind) -> Result<LaplaceOperator, LaplaceError> {
        laplace_operator(&self.mesh, self.cloud, kind)
    }

    /// The heat method of the mesh, or of a cloud's point-cloud Laplacian.
    pub fn heat_method(&self) -> Result<HeatMethod, GeodesicError> {
        match self.cloud {
            Some(neighbors) => {
                let cover = Robust::default()
                    .cloud_cover(self.mesh.vertices(), neighbors)
                    .map_err(GeodesicError::PointCloud)?;
                HeatMethod::from_cover(&cover, HeatOptions::default())
            }
            None => HeatMethod::from_mesh(&self.mesh),
        }
    }

    /// `N vertices`, or `N points (a cloud)`.
    pub fn counted(&self) -> String {
        match self.cloud {
            Some(_) => format!("{} points (a cloud)", self.mesh.n_vertices()),
            None => format!("{} vertices", self.mesh.n_vertices()),
        }
    }
}

/// The Laplace–Beltrami operator of `mesh`: `kind`, or, when `mesh` is a cloud's mesh
/// (`cloud` gives its neighbourhoods), the point-cloud Laplacian of its vertices.
pub fn laplace_operator(
    mesh: &TriMesh,
    cloud: Option<CloudNeighbors>,
    kind: LaplacianKind,
) -> Result<LaplaceOperator, LaplaceError> {
    match cloud {
        Some(neighbors) => Robust::default().assemble_cloud(mesh.vertices(), neighbors),
        None => kind.discretization().assemble(mesh),
    }
}
