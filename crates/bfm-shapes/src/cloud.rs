//! A mesh's vertices as a shuffled point cloud, with the way back to the vertices.

use bfm_mesh::{PointCloud, PointMap, PointMapError, TriMesh};
use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// The vertices of a mesh alone, in a shuffled order: a point cloud whose correspondence
/// with the mesh is known.
#[derive(Debug, Clone, PartialEq)]
pub struct VertexCloud {
    /// The points: point `i` is vertex `order.target(i)` of the mesh.
    pub cloud: PointCloud,
    /// The mesh vertex of each point (a permutation of the vertices).
    pub order: PointMap,
    /// The point of each mesh vertex (the inverse permutation).
    pub point_of: PointMap,
}

impl VertexCloud {
    /// The vertices of `mesh` in a random order drawn from `seed` (the same for the same
    /// seed).
    ///
    /// ```
    /// let sphere = bfm_shapes::icosphere(2);
    /// let shuffled = bfm_shapes::VertexCloud::new(&sphere, 3);
    /// assert_eq!(shuffled.cloud.n_points(), sphere.n_vertices());
    /// for (i, v) in shuffled.order.iter().enumerate() {
    ///     assert_eq!(shuffled.cloud.points()[i], sphere.vertices()[v]);
    ///     assert_eq!(shuffled.point_of.target(v), i);
    /// }
    /// ```
    pub fn new(mesh: &TriMesh, seed: u64) -> Self {
        let n = mesh.n_vertices();
        let mut order = PointMap::identity(n).into_vec();
        order.shuffle(&mut ChaCha8Rng::seed_from_u64(seed));
        let order = PointMap::new(order, n).expect("a permutation of the vertices");
        let points = order.iter().map(|v| mesh.vertices()[v]).collect();
        Self {
            cloud: PointCloud::new(points).expect("a mesh's vertices make a valid cloud"),
            point_of: order.inverse().expect("a permutation has an inverse"),
            order,
        }
    }

    /// A map from this cloud's points to `target`'s as a map between the meshes'
    /// vertices: `map.target(i)` is the point of `target` for point `i`; the result sends
    /// vertex `v` of this mesh to the vertex of `target`'s mesh. Errors: `map` does not
    /// have one entry per point of this cloud and one target per point of `target`.
    pub fn to_vertex_map(
        &self,
        map: &PointMap,
        target: &VertexCloud,
    ) -> Result<PointMap, PointMapError> {
        self.point_of.compose(map)?.compose(&target.order)
    }

    /// A map between the meshes' vertices (`map.target(v)` the vertex of `target`'s mesh
    /// for vertex `v`, such as a ground truth) as a map between the clouds' points.
    /// Errors: `map` does not go from this mesh's vertices to `target`'s.
    pub fn to_point_map(
        &self,
        map: &PointMap,
        target: &VertexCloud,
    ) -> Result<PointMap, PointMapError> {
        self.order.compose(map)?.compose(&target.point_of)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_two_ways_between_points_and_vertices_undo_each_other() {
        let (a, b) = (crate::icosphere(1), crate::icosphere(1));
        let (ca, cb) = (VertexCloud::new(&a, 1), VertexCloud::new(&b, 2));
        assert_ne!(ca.order, cb.order);
        let n = a.n_vertices();
        let vertex_map = PointMap::from_indices((0..n).rev(), b.n_vertices()).unwrap();
        let point_map = ca.to_point_map(&vertex_map, &cb).unwrap();
        assert_eq!(ca.to_vertex_map(&point_map, &cb).unwrap(), vertex_map);
        for (i, j) in point_map.iter().enumerate() {
            let (v, w) = (ca.order.target(i), cb.order.target(j));
            assert_eq!(vertex_map.target(v), w);
        }
        assert!(ca.to_vertex_map(&PointMap::identity(n - 1), &cb).is_err());
        assert_eq!(VertexCloud::new(&a, 1), ca);
    }
}
