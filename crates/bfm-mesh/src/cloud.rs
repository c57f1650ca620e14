//! Point clouds, and the shapes a file can hold: a mesh or a cloud.

use nalgebra::Point3;

use crate::error::MeshError;
use crate::geometry::BoundingBox;
use crate::trimesh::{check_vertices, TriMesh};

/// A point cloud: positions without connectivity (a scan, or a mesh's vertices alone).
///
/// Built through [`PointCloud::new`], which guarantees that it is non-empty and that every
/// coordinate is finite and at most [`crate::MAX_COORDINATE`] in magnitude, as for a
/// [`TriMesh`]. Points keep their order, so correspondences given by index stay valid.
///
/// ```
/// use bfm_mesh::{MeshError, Point3, PointCloud};
/// let cloud = PointCloud::new(vec![Point3::new(0.0, 0.0, 0.0), Point3::new(2.0, 1.0, 0.0)])?;
/// assert_eq!(cloud.n_points(), 2);
/// assert_eq!(cloud.bounding_box().max, Point3::new(2.0, 1.0, 0.0));
/// let bad = PointCloud::new(vec![Point3::new(f64::NAN, 0.0, 0.0)]);
/// assert!(matches!(bad, Err(MeshError::NonFiniteVertex { vertex: 0, .. })));
/// # Ok::<(), MeshError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct PointCloud {
    points: Vec<Point3<f64>>,
}

impl PointCloud {
    /// A cloud of `points`, rejecting an empty list ([`MeshError::Empty`]), non-finite
    /// coordinates and coordinates beyond ±[`crate::MAX_COORDINATE`].
    pub fn new(points: Vec<Point3<f64>>) -> Result<Self, MeshError> {
        if points.is_empty() {
            return Err(MeshError::Empty {
                vertices: 0,
                faces: 0,
            });
        }
        check_vertices(&points)?;
        Ok(Self { points })
    }

    /// The points, in their input order.
    pub fn points(&self) -> &[Point3<f64>] {
        &self.points
    }

    /// Number of points.
    pub fn n_points(&self) -> usize {
        self.points.len()
    }

    /// Axis-aligned bounding box of the points.
    pub fn bounding_box(&self) -> BoundingBox {
        BoundingBox::of(&self.points)
    }

    /// Consumes the cloud and returns its points.
    pub fn into_points(self) -> Vec<Point3<f64>> {
        self.points
    }
}

/// The vertices of a mesh, as a cloud.
impl From<&TriMesh> for PointCloud {
    fn from(mesh: &TriMesh) -> Self {
        Self {
            points: mesh.vertices().to_vec(),
        }
    }
}

/// What a shape file holds: a triangle mesh, or points alone (a file with vertices and no
/// faces).
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// A triangle mesh.
    Mesh(TriMesh),
    /// A point cloud.
    Cloud(PointCloud),
}

impl Shape {
    /// The vertex (point) positions.
    pub fn vertices(&self) -> &[Point3<f64>] {
        match self {
            Shape::Mesh(mesh) => mesh.vertices(),
            Shape::Cloud(cloud) => cloud.points(),
        }
    }

    /// Number of vertices (points).
    pub fn n_vertices(&self) -> usize {
        self.vertices().len()
    }

    /// The mesh, unless the shape is a cloud.
    pub fn as_mesh(&self) -> Option<&TriMesh> {
        match self {
            Shape::Mesh(mesh) => Some(mesh),
            Shape::Cloud(_) => None,
        }
    }

    /// Whether the shape is a point cloud.
    pub fn is_cloud(&self) -> bool {
        matches!(self, Shape::Cloud(_))
    }

    /// Axis-aligned bounding box of the vertices.
    pub fn bounding_box(&self) -> BoundingBox {
        BoundingBox::of(self.vertices())
    }
}

impl From<TriMesh> for Shape {
    fn from(mesh: TriMesh) -> Self {
        Shape::Mesh(mesh)
    }
}

impl From<PointCloud> for Shape {
    fn from(cloud: PointCloud) -> Self {
        Shape::Cloud(cloud)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cloud_refuses_what_a_mesh_refuses() {
        assert!(matches!(
            PointCloud::new(vec![]),
            Err(MeshError::Empty { vertices: 0, .. })
        ));
        let huge = Point3::new(0.0, 1e308, 0.0);
        assert!(matches!(
            PointCloud::new(vec![Point3::origin(), huge]),
            Err(MeshError::CoordinateTooLarge { vertex: 1, .. })
        ));
    }

    #[test]
    fn a_mesh_shape_and_its_vertex_cloud_share_the_vertices() {
        let mesh = TriMesh::new(
            vec![
                Point3::new(0.0, 0.0, 0.0),
                Point3::new(1.0, 0.0, 0.0),
                Point3::new(0.0, 3.0, 0.0),
            ],
            vec![[0, 1, 2]],
        )
        .unwrap();
        let cloud = Shape::from(PointCloud::from(&mesh));
        let shape = Shape::from(mesh.clone());
        assert_eq!(shape.vertices(), cloud.vertices());
        assert_eq!(shape.bounding_box(), mesh.bounding_box());
        assert_eq!(cloud.bounding_box(), mesh.bounding_box());
        assert!(cloud.is_cloud() && !shape.is_cloud());
        assert_eq!(shape.as_mesh(), Some(&mesh));
        assert_eq!(cloud.as_mesh(), None);
        assert_eq!(cloud.n_vertices(), 3);
    }
}
