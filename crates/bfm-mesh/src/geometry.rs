//! Extrinsic geometry of a [`TriMesh`]: areas, normals, lengths, bounds, normalization.

use nalgebra::{Isometry3, Point3, Vector3};

use crate::error::MeshError;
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
    /// The bounding box of `points` (non-empty).
    pub fn of(points: &[Point3<f64>]) -> Self {
        let mut min = points[0];
        let mut max = min;
        for p in points {
            for k in 0..3 {
                min[k] = min[k].min(p[k]);
                max[k] = max[k].max(p[k]);
            }
        }
        BoundingBox { min, max }
    }

    /// Length of the diagonal.
    pub fn diagonal(&self) -> f64 {
        (self.max - self.min).norm()
    }
}

impl TriMesh {
    /// The corners of face `f` divided by `unit` (a power of two, [`TriMesh::coordinate_unit`]).
    fn relative_points(&self, f: usize, unit: f64) -> [Point3<f64>; 3] {
        self.face_points(f).map(|p| p / unit)
    }

    /// Twice-area vector (unnormalized normal) of face `f`, in units of `unit²`.
    fn relative_cross(&self, f: usize, unit: f64) -> Vector3<f64> {
        let [a, b, c] = self.relative_points(f, unit);
        (b - a).cross(&(c - a))
    }

    /// The lengths of the edges of face `f` opposite its corners, in units of `unit`.
    pub(crate) fn relative_lengths(&self, f: usize, unit: f64) -> [f64; 3] {
        let p = self.relative_points(f, unit);
        [
            (p[1] - p[2]).norm(),
            (p[2] - p[0]).norm(),
            (p[0] - p[1]).norm(),
        ]
    }

    /// The area of every face in units of `unit²`.
    pub(crate) fn relative_face_areas(&self, unit: f64) -> Vec<f64> {
        (0..self.n_faces())
            .map(|f| 0.5 * self.relative_cross(f, unit).norm())
            .collect()
    }

    /// Area of every face (computed scale-safely: infinite only where the area itself
    /// exceeds `f64`).
    pub fn face_areas(&self) -> Vec<f64> {
        let unit = self.coordinate_unit();
        let mut areas = self.relative_face_areas(unit);
        areas.iter_mut().for_each(|a| *a = *a * unit * unit);
        areas
    }

    /// Total surface area (infinite when it exceeds `f64`, as from coordinates beyond
    /// about `10¹⁵⁴`).
    pub fn total_area(&self) -> f64 {
        let unit = self.coordinate_unit();
        self.relative_face_areas(unit).iter().sum::<f64>() * unit * unit
    }

    /// Unit normal of every face (right-hand rule on the corner order); zero for
    /// zero-area faces.
    pub fn face_normals(&self) -> Vec<Vector3<f64>> {
        let unit = self.coordinate_unit();
        (0..self.n_faces())
            .map(|f| {
                self.relative_cross(f, unit)
                    .try_normalize(0.0)
                    .unwrap_or_else(Vector3::zeros)
            })
            .collect()
    }

    /// Area-weighted unit vertex normals; zero for vertices with no non-degenerate face.
    pub fn vertex_normals(&self) -> Vec<Vector3<f64>> {
        let unit = self.coordinate_unit();
        let mut normals = vec![Vector3::zeros(); self.n_vertices()];
        for (f, face) in self.faces().iter().enumerate() {
            let n = self.relative_cross(f, unit);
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
        let unit = self.coordinate_unit();
        self.relative_edge_lengths(edges, unit)
            .into_iter()
            .map(|l| l * unit)
            .collect()
    }

    /// Length of every edge of `edges` in units of `unit`.
    pub(crate) fn relative_edge_lengths(&self, edges: &Edges, unit: f64) -> Vec<f64> {
        let v = self.vertices();
        edges
            .endpoints()
            .iter()
            .map(|&[a, b]| (v[a as usize] / unit - v[b as usize] / unit).norm())
            .collect()
    }

    /// Mean edge length.
    pub fn mean_edge_length(&self) -> f64 {
        let unit = self.coordinate_unit();
        let lengths = self.relative_edge_lengths(&self.edges(), unit);
        lengths.iter().sum::<f64>() / lengths.len() as f64 * unit
    }

    /// The intrinsic view: connectivity plus the length of the edge opposite each corner.
    pub fn intrinsic(&self) -> IntrinsicMesh {
        let unit = self.coordinate_unit();
        let lengths = (0..self.n_faces())
            .map(|f| self.relative_lengths(f, unit).map(|l| l * unit))
            .collect();
        IntrinsicMesh::new(self.n_vertices(), self.faces().to_vec(), lengths)
            .expect("coordinates within ±MAX_COORDINATE give finite lengths")
    }

    /// Axis-aligned bounding box of the vertices.
    pub fn bounding_box(&self) -> BoundingBox {
        BoundingBox::of(self.vertices())
    }

    /// Area-weighted centroid of the surface (vertex mean if the area is zero), computed
    /// scale-safely.
    pub fn centroid(&self) -> Point3<f64> {
        let unit = self.coordinate_unit();
        Point3::from(self.relative_centroid(unit) * unit)
    }

    /// [`TriMesh::centroid`] in units of `unit`.
    fn relative_centroid(&self, unit: f64) -> Vector3<f64> {
        let mut sum = Vector3::zeros();
        let mut total = 0.0;
        for f in 0..self.n_faces() {
            let [a, b, c] = self.relative_points(f, unit);
            let area = 0.5 * self.relative_cross(f, unit).norm();
            sum += area * (a.coords + b.coords + c.coords) / 3.0;
            total += area;
        }
        if total > 0.0 {
            sum / total
        } else {
            self.relative_vertex_mean(unit)
        }
    }

    /// The mean of the vertices, in units of `unit`.
    fn relative_vertex_mean(&self, unit: f64) -> Vector3<f64> {
        let sum = self
            .vertices()
            .iter()
            .fold(Vector3::zeros(), |s, p| s + p.coords / unit);
        sum / self.n_vertices() as f64
    }

    /// The mesh with every vertex mapped by `f`; [`MeshError`] if a mapped coordinate is
    /// not finite or exceeds [`crate::MAX_COORDINATE`].
    fn map_vertices(&self, f: impl Fn(&Point3<f64>) -> Point3<f64>) -> Result<TriMesh, MeshError> {
        self.with_vertices(self.vertices().iter().map(f).collect())
    }

    /// The mesh translated so that its area-weighted centroid is at the origin
    /// ([`MeshError`] only when a translated coordinate exceeds
    /// [`crate::MAX_COORDINATE`]).
    pub fn centered(&self) -> Result<TriMesh, MeshError> {
        let c = self.centroid().coords;
        self.map_vertices(|p| p - c)
    }

    /// The mesh scaled about the origin by `factor` (finite, non-zero); [`MeshError`] for
    /// another factor or a scaled coordinate that is not representable.
    pub fn scaled(&self, factor: f64) -> Result<TriMesh, MeshError> {
        if !(factor.is_finite() && factor != 0.0) {
            return Err(MeshError::InvalidScale(factor));
        }
        self.map_vertices(|p| p * factor)
    }

    /// The mesh centered (area-weighted centroid at the origin) and scaled to unit total
    /// area. Scale-safe at any coordinate magnitude: the mesh is first centred on its
    /// vertex mean in the frame of [`TriMesh::coordinate_unit`], divided by the power of
    /// two above its largest centred coordinate (both exact), and the centroid and area
    /// are measured in that frame, so nothing overflows or underflows. A uniform scale of
    /// the input by a power of two gives the same output bit for bit. A mesh of zero area
    /// is only centred, in a frame where its coordinates are at most about 1 in magnitude.
    pub fn area_normalized(&self) -> TriMesh {
        let unit = self.coordinate_unit();
        let mean = self.relative_vertex_mean(unit);
        let frame = self
            .map_vertices(|p| Point3::from(p.coords / unit - mean))
            .expect("coordinates within [-1, 1] minus their mean are within [-2, 2]");
        let unit = frame.coordinate_unit();
        let area: f64 = frame.relative_face_areas(unit).iter().sum();
        let centroid = frame.relative_centroid(unit);
        let scale = if area > 0.0 { 1.0 / area.sqrt() } else { 1.0 };
        frame
            .map_vertices(|p| Point3::from((p.coords / unit - centroid) * scale))
            .expect("at most 2 / √(smallest positive f64) ≈ 1e162 in magnitude")
    }

    /// The mesh moved by a rigid motion ([`MeshError`] only when a moved coordinate
    /// exceeds [`crate::MAX_COORDINATE`]).
    pub fn transformed(&self, iso: &Isometry3<f64>) -> Result<TriMesh, MeshError> {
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
        let moved = m.transformed(&iso).unwrap();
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
