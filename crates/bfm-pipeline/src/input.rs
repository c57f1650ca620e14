//! Input conditioning, the pipeline's first stage: each shape is matched as its repaired
//! largest component ([`bfm_mesh::repair`]), centred on its area-weighted centroid and
//! scaled to unit area ([`TriMesh::area_normalized`]); maps come back on the input's
//! vertices ([`ConditionedMesh::extend_map`]). A point cloud is first given the oriented
//! mesh of its local triangulations ([`point_cloud_mesh`]), which every later stage
//! works on beside the cloud's own Laplacian.
//!
//! After this stage no part of the pipeline sees the input's units: every radius, width,
//! time scale and tolerance downstream is taken on a unit-area shape, so a uniform scale,
//! a translation or a rigid motion of either input does not change the map (up to
//! rounding; a scale by a power of two leaves the conditioned mesh bit for bit the same).

use std::collections::HashMap;

use bfm_assign::KdTree;
use bfm_laplace::{point_cloud_mesh, CloudNeighbors};
use bfm_mesh::{repair, Point3, PointMap, PointMapError, RepairReport, ShapeRef, TriMesh};
use ndarray::Array2;

use crate::error::PipelineError;

/// One input mesh as the pipeline works on it, with the way back to the input's vertices.
#[derive(Debug, Clone, PartialEq)]
pub struct ConditionedMesh {
    /// The repaired mesh ([`bfm_mesh::repair`]: no degenerate or duplicate faces, no
    /// unreferenced vertices, the largest component by area), centred on its area-weighted
    /// centroid and scaled to unit total area.
    pub mesh: TriMesh,
    /// `kept.target(v)` is the input vertex that vertex `v` of [`ConditionedMesh::mesh`]
    /// is (ascending): the map from the conditioned mesh to the input.
    pub kept: PointMap,
    /// For every input vertex, the vertex of [`ConditionedMesh::mesh`] standing for it:
    /// itself when kept, otherwise the kept vertex nearest to it (straight-line distance in
    /// the input). The map from the input to the conditioned mesh.
    pub representative: PointMap,
    /// What the repair dropped ([`RepairReport::is_empty`] for a clean input).
    pub repair: RepairReport,
    /// When the input was a point cloud, the neighbours its local triangulations were
    /// built with: [`ConditionedMesh::mesh`] is then the mesh of those triangulations
    /// ([`point_cloud_mesh`]), and its Laplacian is the cloud's
    /// ([`bfm_laplace::Robust::assemble_cloud`] with the same neighbourhoods).
    pub cloud_neighbors: Option<CloudNeighbors>,
}

impl ConditionedMesh {
    /// Repairs and normalizes the mesh `input`; `label` (`'A'` or `'B'`) names the shape in
    /// errors (a mesh whose every face is degenerate has nothing to match).
    pub fn new(input: &TriMesh, label: char) -> Result<Self, PipelineError> {
        Self::condition(input, label, None)
    }

    /// [`ConditionedMesh::new`] for a mesh; a point cloud has its duplicate points merged
    /// (each stands for the first point at its position,
    /// [`RepairReport::duplicate_points`]) and is then meshed by [`point_cloud_mesh`] with
    /// the neighbourhoods `cloud_neighbors` (a cloud with not more distinct points than
    /// neighbours cannot be).
    pub fn of_shape<'s>(
        input: impl Into<ShapeRef<'s>>,
        cloud_neighbors: CloudNeighbors,
        label: char,
    ) -> Result<Self, PipelineError> {
        match input.into() {
            ShapeRef::Mesh(mesh) => Self::new(mesh, label),
            ShapeRef::Cloud(cloud) => {
                let (distinct, first) = distinct_points(cloud.points());
                let points: Vec<Point3<f64>> = distinct.iter().map(|i| cloud.points()[i]).collect();
                let mesh = point_cloud_mesh(&points, cloud_neighbors).map_err(|source| {
                    PipelineError::Laplace {
                        shape: label,
                        source,
                    }
                })?;
                let mut conditioned = Self::condition(&mesh, label, Some(cloud_neighbors))?;
                // From the distinct points back to the input's.
                conditioned.kept = conditioned.kept.compose(&distinct)?;
                conditioned.representative = first.compose(&conditioned.representative)?;
                conditioned.repair.duplicate_points = cloud.n_points() - distinct.len();
                Ok(conditioned)
            }
        }
    }

    fn condition(
        input: &TriMesh,
        label: char,
        cloud_neighbors: Option<CloudNeighbors>,
    ) -> Result<Self, PipelineError> {
        let repaired = repair(input).map_err(|source| PipelineError::Mesh {
            shape: label,
            source,
        })?;
        let kept = PointMap::new(repaired.kept, input.n_vertices())?;
        let representative = representatives(input, &kept)?;
        Ok(Self {
            mesh: repaired.mesh.area_normalized(),
            kept,
            representative,
            repair: repaired.report,
            cloud_neighbors,
        })
    }

    /// Number of vertices of the input.
    pub fn n_input_vertices(&self) -> usize {
        self.representative.len()
    }

    /// The vertex of [`ConditionedMesh::mesh`] standing for input vertex `v` (`None` when
    /// the input has no vertex `v`).
    pub fn conditioned_vertex(&self, v: usize) -> Option<usize> {
        (v < self.representative.len()).then(|| self.representative.target(v))
    }

    /// The input vertex of vertex `v` of [`ConditionedMesh::mesh`].
    pub fn input_vertex(&self, v: usize) -> usize {
        self.kept.target(v)
    }

    /// The point map `map` from this shape's conditioned mesh to `target`'s, on the input
    /// vertices of both: one entry per input vertex of this shape (a dropped vertex takes
    /// the image of its [`ConditionedMesh::representative`]), each an input vertex of
    /// `target`. Errors: `map` does not go from this conditioned mesh to `target`'s.
    pub fn extend_map(
        &self,
        map: &PointMap,
        target: &ConditionedMesh,
    ) -> Result<PointMap, PointMapError> {
        self.representative.compose(map)?.compose(&target.kept)
    }
}

/// The points at distinct positions (the first of each position, ascending), as a map from
/// the distinct points to all of them, and the map from every point to the first point at
/// its position among the distinct ones.
fn distinct_points(points: &[Point3<f64>]) -> (PointMap, PointMap) {
    let mut seen = HashMap::new();
    let mut distinct = Vec::new();
    let first: Vec<usize> = points
        .iter()
        .enumerate()
        .map(|(i, p)| {
            // −0.0 and 0.0 are one position.
            let key = p.coords.map(|x| (x + 0.0).to_bits());
            *seen.entry((key.x, key.y, key.z)).or_insert_with(|| {
                distinct.push(i);
                distinct.len() - 1
            })
        })
        .collect();
    let n_distinct = distinct.len();
    let distinct = PointMap::from_indices(distinct, points.len());
    let first = PointMap::from_indices(first, n_distinct);
    (
        distinct.expect("points of the cloud"),
        first.expect("indices among the distinct points"),
    )
}

/// For every vertex of `input`, its index among `kept` (ascending input vertices) when it is
/// one of them, otherwise the index of the kept vertex nearest to it, found with a kd-tree
/// on the coordinates divided by [`TriMesh::coordinate_unit`] (exact, so the squared
/// distances are representable at any scale).
fn representatives(input: &TriMesh, kept: &PointMap) -> Result<PointMap, PointMapError> {
    let n = input.n_vertices();
    let mut representative = vec![None; n];
    for (i, v) in kept.iter().enumerate() {
        representative[v] = Some(i);
    }
    if kept.len() == n {
        return PointMap::from_indices(representative.into_iter().flatten(), n);
    }
    let unit = input.coordinate_unit();
    let point = |v: usize| input.vertices()[v].coords / unit;
    let points = Array2::from_shape_fn((kept.len(), 3), |(i, d)| point(kept.target(i))[d]);
    let tree = KdTree::new(points.view());
    let targets = representative
        .iter()
        .enumerate()
        .map(|(v, r)| r.unwrap_or_else(|| tree.nearest(point(v).as_slice()).0));
    PointMap::from_indices(targets, kept.len())
}

/// `landmarks` (pairs of input vertices of A and B) as pairs of conditioned vertices: a
/// dropped vertex stands for its [`ConditionedMesh::representative`]. An
/// [`PipelineError::InvalidOption`] names a pair outside the inputs.
pub(crate) fn conditioned_landmarks(
    a: &ConditionedMesh,
    b: &ConditionedMesh,
    landmarks: &[(u32, u32)],
) -> Result<Vec<(u32, u32)>, PipelineError> {
    let conditioned =
        |shape: &ConditionedMesh, v: u32| shape.representative.as_slice().get(v as usize).copied();
    landmarks
        .iter()
        .map(|&(i, j)| match (conditioned(a, i), conditioned(b, j)) {
            (Some(ci), Some(cj)) => Ok((ci, cj)),
            _ => Err(PipelineError::InvalidOption(format!(
                "landmark ({i}, {j}) outside the shapes ({} and {} vertices)",
                a.n_input_vertices(),
                b.n_input_vertices()
            ))),
        })
        .collect()
}

/// What the input conditioning dropped of each shape.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Repairs {
    /// The repair of shape A: its dropped vertices map to the image of their nearest kept
    /// vertex.
    pub a: RepairReport,
    /// The repair of shape B: its dropped vertices are in no image.
    pub b: RepairReport,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dropped_vertices_stand_for_their_nearest_kept_vertex() {
        let sphere = bfm_shapes::icosphere(2);
        let mut vertices = sphere.vertices().to_vec();
        let stray = vertices[7] * 1.01;
        vertices.insert(0, stray);
        let faces = sphere.faces().iter().map(|f| f.map(|v| v + 1)).collect();
        let input = TriMesh::new(vertices, faces)
            .unwrap()
            .scaled(1e160)
            .unwrap();
        let conditioned = ConditionedMesh::new(&input, 'A').unwrap();
        assert_eq!(conditioned.repair.unreferenced_vertices, 1);
        assert_eq!(conditioned.mesh.n_vertices(), sphere.n_vertices());
        assert_eq!(conditioned.conditioned_vertex(0), Some(7));
        assert_eq!(conditioned.conditioned_vertex(8), Some(7));
        assert_eq!(conditioned.input_vertex(7), 8);
        assert!((conditioned.mesh.total_area() - 1.0).abs() < 1e-12);
        assert!(conditioned.mesh.centroid().coords.norm() < 1e-12);
        // The identity on the conditioned meshes, on the input vertices.
        let identity = PointMap::identity(conditioned.mesh.n_vertices());
        let map = conditioned.extend_map(&identity, &conditioned).unwrap();
        assert_eq!(
            (map.target(0), map.n_target()),
            (8, conditioned.n_input_vertices())
        );
        assert!((1..map.len()).all(|v| map.target(v) == v));
        let short = PointMap::identity(5);
        assert!(conditioned.extend_map(&short, &conditioned).is_err());
        let e = conditioned_landmarks(&conditioned, &conditioned, &[(0, 1), (1, 700)]);
        assert!(e.unwrap_err().to_string().contains("(1, 700)"));
        let pairs = conditioned_landmarks(&conditioned, &conditioned, &[(0, 1)]).unwrap();
        assert_eq!(pairs, vec![(7, 0)]);
    }

    #[test]
    fn a_cloud_is_meshed_with_its_duplicate_points_merged() {
        let sphere = bfm_shapes::icosphere(3);
        let mut points = sphere.vertices().to_vec();
        points.push(points[5]);
        points.insert(0, points[9] * 1.0);
        let cloud = bfm_mesh::PointCloud::new(points).unwrap();
        let conditioned =
            ConditionedMesh::of_shape(&cloud, CloudNeighbors::DEFAULT_ADAPTIVE, 'A').unwrap();
        assert_eq!(conditioned.repair.duplicate_points, 2);
        assert_eq!(conditioned.mesh.n_vertices(), sphere.n_vertices());
        assert_eq!(conditioned.n_input_vertices(), sphere.n_vertices() + 2);
        // Point 0 is the first at vertex 9's position; point 10 (vertex 9) stands for it.
        assert_eq!(conditioned.input_vertex(0), 0);
        let last = sphere.n_vertices() + 1;
        assert_eq!(conditioned.conditioned_vertex(10), Some(0));
        assert_eq!(
            conditioned.conditioned_vertex(last),
            conditioned.conditioned_vertex(6)
        );
        assert!((conditioned.mesh.total_area() - 1.0).abs() < 1e-12);
        assert!(conditioned
            .repair
            .to_string()
            .contains("2 duplicate points"));
    }
}
