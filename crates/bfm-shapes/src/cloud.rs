//! A mesh's vertices as a shuffled point cloud, with the way back to the vertices.

use bfm_mesh::{PointCloud, TriMesh};
use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// The vertices of a mesh alone, in a shuffled order: a point cloud whose correspondence
/// with the mesh is known.
#[derive(Debug, Clone, PartialEq)]
pub struct VertexCloud {
    /// The points: point `i` is vertex `order[i]` of the mesh.
    pub cloud: PointCloud,
    /// The mesh vertex of each point (a permutation of the vertices).
    pub order: Vec<u32>,
    /// The point of each mesh vertex (the inverse permutation).
    pub point_of: Vec<u32>,
}

impl VertexCloud {
    /// The vertices of `mesh` in a random order drawn from `seed` (the same for the same
    /// seed).
    ///
    /// ```
    /// let sphere = bfm_shapes::icosphere(2);
    /// let shuffled = bfm_shapes::VertexCloud::new(&sphere, 3);
    /// assert_eq!(shuffled.cloud.n_points(), sphere.n_vertices());
    /// for (i, &v) in shuffled.order.iter().enumerate() {
    ///     assert_eq!(shuffled.cloud.points()[i], sphere.vertices()[v as usize]);
    ///     assert_eq!(shuffled.point_of[v as usize] as usize, i);
    /// }
    /// ```
    pub fn new(mesh: &TriMesh, seed: u64) -> Self {
        let mut order: Vec<u32> = (0..mesh.n_vertices() as u32).collect();
        order.shuffle(&mut ChaCha8Rng::seed_from_u64(seed));
        let points = order.iter().map(|&v| mesh.vertices()[v as usize]).collect();
        let mut point_of = vec![0; order.len()];
        for (i, &v) in order.iter().enumerate() {
            point_of[v as usize] = i as u32;
        }
        Self {
            cloud: PointCloud::new(points).expect("a mesh's vertices make a valid cloud"),
            order,
            point_of,
        }
    }

    /// A map from this cloud's points to `target`'s as a map between the meshes'
    /// vertices: `map[i]` is the point of `target` for point `i`; the result's entry `v`
    /// is the vertex of `target`'s mesh for vertex `v` of this one.
    pub fn to_vertex_map(&self, map: &[u32], target: &VertexCloud) -> Vec<u32> {
        let mut vertex_map = vec![0; map.len()];
        for (i, &j) in map.iter().enumerate() {
            vertex_map[self.order[i] as usize] = target.order[j as usize];
        }
        vertex_map
    }

    /// A map between the meshes' vertices (`map[v]` the vertex of `target`'s mesh for
    /// vertex `v`, such as a ground truth) as a map between the clouds' points.
    pub fn to_point_map(&self, map: &[u32], target: &VertexCloud) -> Vec<u32> {
        self.order
            .iter()
            .map(|&v| target.point_of[map[v as usize] as usize])
            .collect()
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
        let vertex_map: Vec<u32> = (0..a.n_vertices() as u32).rev().collect();
        let point_map = ca.to_point_map(&vertex_map, &cb);
        assert_eq!(ca.to_vertex_map(&point_map, &cb), vertex_map);
        for (i, &j) in point_map.iter().enumerate() {
            let (v, w) = (ca.order[i] as usize, cb.order[j as usize]);
            assert_eq!(vertex_map[v], w);
        }
        assert_eq!(VertexCloud::new(&a, 1), ca);
    }
}
