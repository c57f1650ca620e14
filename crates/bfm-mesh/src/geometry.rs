//! Extrinsic geometry of a [`TriMesh`]: areas, normals, lengths, bounds, normalization.

use nalgebra::{Isometry3, Point3, Vector3};

use crate::intrinsic::{IntrinsicMesh, VertexAreaKind};
use crate::topology::Edges;
use crate::trimesh::TriMesh;

/// Axis-aligned bounding box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoundingBox {
    /// Minimum corner.
    pub min: Point3<f64>,
    /// Maximum corner.
    pub max: Point3<f64>,
}

impl BoundingBox {
    /// Length of the diagonal.
    pub fn diagonal(&self) -> f64 {
        (self.max - self.min).norm()
    }
}

impl TriMesh {
    /// Twice-area vector (unnormalized normal) of face `f`.
    fn face_cross(&self, f: usize) -> Vector3<f64> {
        let [a, b, c] = self.face_points(f);
        (b - a).cross(&(c - a))
    }

    /// Area of every face.
    pub fn face_areas(&self) -> Vec<f64> {
        (0..self.n_faces())
            .map(|f| 0.5 * self.face_cross(f).norm())
            .collect()
    }

    /// Total surface area.
    pub fn total_area(&self) -> f64 {
        self.face_areas().iter().sum()
    }

    /// Unit normal of every face (right-hand rule on the corner order); zero for
    /// zero-area faces.
    pub fn face_normals(&self) -> Vec<Vector3<f64>> {
        (0..self.n_faces())
            .map(|f| {
                self.face_cross(f)
                    .try_normalize(0.0)
                    .unwrap_or_else(Vector3::zeros)
            })
            .collect()
    }

    /// Area-weighted unit vertex normals; zero for vertices with no non-degenerate face.
    pub fn vertex_normals(&self) -> Vec<Vector3<f64>> {
        let mut normals = vec![Vector3::zeros(); self.n_vertices()];
        for (f, face) in self.faces().iter().enumerate() {
            let n = self.face_cross(f);
            for &v in face {
                normals[v as usize] += n;
            }
        }
        normals
            .into_iter()
            .map(|n| n.try_normalize(0.0).unwrap_or_else(Vector3::zeros))
            .collect()
    }

    /// Lumped vertex areas (see [`VertexAreaKind`]).
    pub fn vertex_areas(&self, kind: VertexAreaKind) -> Vec<f64> {
        self.intrinsic().vertex_areas(kind)
    }

    /// Unique undirected edges.
    pub fn edges(&self) -> Edges {
        Edges::new(self.faces())
    }

    /// Length of every edge of `edges` (which must come from this mesh's faces).
    pub fn edge_lengths(&self, edges: &Edges) -> Vec<f64> {
        let v = self.vertices();
        edges
            .endpoints()
            .iter()
            .map(|&[a, b]| (v[a as usize] - v[b as usize]).norm())
            .collect()
    }

    /// Mean edge length.
    pub fn mean_edge_length(&self) -> f64 {
        let lengths = self.edge_lengths(&self.edges());
        lengths.iter().sum::<f64>() / lengths.len() as f64
    }

    /// The intrinsic view: connectivity plus the length of the edge opposite each corner.
    pub fn intrinsic(&self) -> IntrinsicMesh {
        let lengths = (0..self.n_faces())
            .map(|f| {
                let p = self.face_points(f);
                [
                    (p[1] - p[2]).norm(),
                    (p[2] - p[0]).norm(),
                    (p[0] - p[1]).norm(),
                ]
            })
            .collect();
        IntrinsicMesh::new(self.n_vertices(), self.faces().to_vec(), lengths)
            .expect("a validated TriMesh has finite lengths and valid indices")
    }

    /// Axis-aligned bounding box of the vertices.
    pub fn bounding_box(&self) -> BoundingBox {
        let mut min = self.vertices()[0];
        let mut max = min;
        for p in self.vertices() {
            for k in 0..3 {
                min[k] = min[k].min(p[k]);
                max[k] = max[k].max(p[k]);
            }
        }
        BoundingBox { min, max }
    }

    /// Area-weighted centroid of the surface (vertex mean if the area is zero).
    pub fn centroid(&self) -> Point3<f64> {
        let mut sum = Vector3::zeros();
        let mut total = 0.0;
        for f in 0..self.n_faces() {
            let [a, b, c] = self.face_points(f);
            let area = 0.5 * self.face_cross(f).norm();
            sum += area * (a.coords + b.coords + c.coords) / 3.0;
            total += area;
        }
        if total > 0.0 {
            Point3::from(sum / total)
        } else {
            let mean = self
                .vertices()
                .iter()
                .fold(Vector3::zeros(), |s, p| s + p.coords);
            Point3::from(mean / self.n_vertices() as f64)
        }
    }

    /// The mesh with every vertex mapped by `f` (which must return finite points).
    fn map_vertices(&self, f: impl Fn(&Point3<f64>) -> Point3<f64>) -> TriMesh {
        self.with_vertices(self.vertices().iter().map(f).collect())
            .expect("the map of finite points is finite")
    }

    /// The mesh translated so that its area-weighted centroid is at the origin.
    pub fn centered(&self) -> TriMesh {
        let c = self.centroid().coords;
        self.map_vertices(|p| p - c)
    }

    /// The mesh scaled about the origin by `factor` (finite, non-zero).
    pub fn scaled(&self, factor: f64) -> TriMesh {
        assert!(factor.is_finite() && factor != 0.0, "invalid scale factor");
        self.map_vertices(|p| p * factor)
    }

    /// The mesh centered and scaled to unit total area (unchanged scale if the area is zero).
    pub fn area_normalized(&self) -> TriMesh {
        let area = self.total_area();
        let centered = self.centered();
        if area > 0.0 {
            centered.scaled(1.0 / area.sqrt())
        } else {
            centered
        }
    }

    /// The mesh moved by a rigid motion.
    pub fn transformed(&self, iso: &Isometry3<f64>) -> TriMesh {
        self.map_vertices(|p| iso * p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion};

    /// A unit cube's 12 triangles, outward oriented.
    pub(crate) fn cube() -> TriMesh {
        let v = (0..8)
            .map(|i| Point3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64))
            .collect();
        let f = vec![
            [0, 2, 1],
            [1, 2, 3],
            [4, 5, 6],
            [5, 7, 6],
            [0, 1, 4],
            [1, 5, 4],
            [2, 6, 3],
            [3, 6, 7],
            [0, 4, 2],
            [2, 4, 6],
            [1, 3, 5],
            [3, 7, 5],
        ];
        TriMesh::new(v, f).unwrap()
    }

    #[test]
    fn cube_measurements() {
        let m = cube();
        assert!((m.total_area() - 6.0).abs() < 1e-12);
        for kind in [VertexAreaKind::Barycentric, VertexAreaKind::MixedVoronoi] {
            let a: f64 = m.vertex_areas(kind).iter().sum();
            assert!((a - 6.0).abs() < 1e-12);
        }
        let c = m.centroid();
        assert!((c - Point3::new(0.5, 0.5, 0.5)).norm() < 1e-12);
        // outward normals: the normal of vertex 7 points along (1,1,1)
        let n = m.vertex_normals()[7];
        assert!((n - Vector3::new(1.0, 1.0, 1.0).normalize()).norm() < 1e-12);
        assert_eq!(m.edges().len(), 18);
        assert!((m.bounding_box().diagonal() - 3f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn normalization_and_rigid_motion() {
        let m = cube().area_normalized();
        assert!((m.total_area() - 1.0).abs() < 1e-12);
        assert!(m.centroid().coords.norm() < 1e-12);
        let iso = Isometry3::from_parts(
            Translation3::new(1.0, -2.0, 3.0),
            UnitQuaternion::from_euler_angles(0.3, -0.2, 1.1),
        );
        let moved = m.transformed(&iso);
        let a = m.intrinsic();
        let b = moved.intrinsic();
        for (x, y) in a.lengths().iter().zip(b.lengths()) {
            for k in 0..3 {
                assert!((x[k] - y[k]).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn intrinsic_area_matches_extrinsic() {
        let m = cube();
        let i = m.intrinsic();
        for (x, y) in m.face_areas().iter().zip(i.face_areas()) {
            assert!((x - y).abs() < 1e-12);
        }
    }
}
