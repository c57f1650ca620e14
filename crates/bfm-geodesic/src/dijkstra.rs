//! Dijkstra's algorithm on a graph: shortest paths along mesh edges or along the edges of a
//! point cloud's neighbour graph.

use bfm_laplace::point_cloud_neighbors;
use bfm_mesh::{Edges, IntrinsicMesh, Point3, TriMesh};

use crate::error::GeodesicError;
use crate::front::FrontWorkspace;
use crate::solver::{check_index_range, check_output, DistanceSolver};
use crate::source::Source;

/// Shortest paths along the edges of a graph — a mesh's edges, a point cloud's symmetrized
/// k-nearest-neighbour graph, or any graph with non-negative lengths: an upper bound on the
/// geodesic distance of a surface whose edges are geodesics (exact only along straight
/// edge chains), useful as a baseline.
#[derive(Debug, Clone)]
pub struct Dijkstra {
    /// What the sources refer to: the mesh, or a face-less mesh over the graph's vertices.
    mesh: IntrinsicMesh,
    offsets: Vec<u32>,
    /// `(neighbour, edge length)`, grouped by vertex.
    neighbors: Vec<(u32, f64)>,
}

impl Dijkstra {
    /// A solver for the edge graph of `mesh` (each edge weighted by the length given by its
    /// first incident face).
    pub fn new(mesh: &IntrinsicMesh) -> Result<Self, GeodesicError> {
        check_index_range("dijkstra", mesh)?;
        let edges = Edges::new(mesh.faces());
        let lengths: Vec<([u32; 2], f64)> = edges
            .endpoints()
            .iter()
            .enumerate()
            .map(|(e, &ends)| {
                let (f, corner) = edges.faces_of(e)[0];
                (ends, mesh.lengths()[f as usize][corner as usize])
            })
            .collect();
        Ok(Self::on_edges(mesh.clone(), &lengths))
    }

    /// A solver for the edge lengths of `mesh`.
    pub fn from_mesh(mesh: &TriMesh) -> Result<Self, GeodesicError> {
        Self::new(&mesh.intrinsic())
    }

    /// A solver for the undirected graph on `n_vertices` vertices with the edges
    /// `([a, b], length)` (lengths finite and non-negative; repeated edges and loops are
    /// allowed and change nothing). Sources are vertices: the graph has no faces, so
    /// [`Source::in_face`] gives [`GeodesicError::FaceOutOfRange`].
    ///
    /// ```
    /// use bfm_geodesic::{Dijkstra, DistanceSolver, Source};
    ///
    /// // A path 0 – 1 – 2 and a shortcut 0 – 2.
    /// let graph = Dijkstra::from_graph(3, &[([0, 1], 1.0), ([1, 2], 1.0), ([2, 0], 1.5)])?;
    /// assert_eq!(graph.distances(&[Source::vertex(0)])?, [0.0, 1.0, 1.5]);
    /// # Ok::<(), bfm_geodesic::GeodesicError>(())
    /// ```
    ///
    /// Errors: [`GeodesicError::InvalidMesh`] for an endpoint out of range, a negative or
    /// non-finite length, or more vertices than `u32` indices.
    pub fn from_graph(n_vertices: usize, edges: &[([u32; 2], f64)]) -> Result<Self, GeodesicError> {
        let invalid = |reason: String| GeodesicError::InvalidMesh {
            solver: "dijkstra",
            reason,
        };
        let mesh = IntrinsicMesh::new(n_vertices, Vec::new(), Vec::new())
            .map_err(|e| invalid(e.to_string()))?;
        check_index_range("dijkstra", &mesh)?;
        if let Some(([a, b], len)) = edges.iter().find(|&&([a, b], len)| {
            a as usize >= n_vertices || b as usize >= n_vertices || !(len >= 0.0 && len.is_finite())
        }) {
            return Err(invalid(format!(
                "edge {a}–{b} of length {len} (the graph has {n_vertices} vertices; lengths must be finite and non-negative)"
            )));
        }
        Ok(Self::on_edges(mesh, edges))
    }

    /// A solver for the point cloud `points`: shortest paths in the symmetrized graph of
    /// the `n_neighbors` nearest neighbours of every point
    /// ([`bfm_laplace::point_cloud_neighbors`]: `i` and `j` are joined when either is
    /// among the other's neighbours), each edge as long as the straight segment between its
    /// points. Never below the Euclidean distance; on a surface, above the geodesic
    /// distance up to the chords' shortfall (on a sphere of radius `r` an arc of angle `θ`
    /// has a chord shorter by the factor `sin(θ/2)/(θ/2) ≥ 1 − θ²/24`), and above it by
    /// the detours a graph with finitely many edge directions makes.
    ///
    /// Errors: [`GeodesicError::PointCloud`] with the checks of
    /// [`bfm_laplace::point_cloud_neighbors`] (fewer than 3 points, a non-finite coordinate,
    /// duplicate points, `n_neighbors` not in `2..points.len()`).
    ///
    /// ```
    /// use bfm_geodesic::{Dijkstra, DistanceSolver, Source};
    /// use bfm_mesh::Point3;
    ///
    /// // A 10 × 10 grid of spacing 1: with 8 neighbours, the graph of the 8 grid directions.
    /// let points: Vec<_> = (0..100).map(|k| Point3::new((k % 10) as f64, (k / 10) as f64, 0.0)).collect();
    /// let graph = Dijkstra::from_point_cloud(&points, 8)?;
    /// let d = graph.distances(&[Source::vertex(44)])?; // the point (4, 4)
    /// assert!((d[0] - 4.0 * 2f64.sqrt()).abs() < 1e-12); // along the diagonal
    /// assert!((d[56] - (1.0 + 2f64.sqrt())).abs() < 1e-12); // to (6, 5): a diagonal and an axis step
    /// # Ok::<(), bfm_geodesic::GeodesicError>(())
    /// ```
    pub fn from_point_cloud(
        points: &[Point3<f64>],
        n_neighbors: usize,
    ) -> Result<Self, GeodesicError> {
        let neighbors =
            point_cloud_neighbors(points, n_neighbors).map_err(GeodesicError::PointCloud)?;
        let mut pairs: Vec<[u32; 2]> = neighbors
            .iter()
            .enumerate()
            .flat_map(|(i, around)| {
                let i = i as u32;
                around.iter().map(move |&j| [i.min(j), i.max(j)])
            })
            .collect();
        pairs.sort_unstable();
        pairs.dedup();
        let edges: Vec<([u32; 2], f64)> = pairs
            .into_iter()
            .map(|[a, b]| ([a, b], (points[a as usize] - points[b as usize]).norm()))
            .collect();
        Self::from_graph(points.len(), &edges)
    }

    /// The solver for the edges `edges` (in range, lengths valid), sources on `mesh`.
    fn on_edges(mesh: IntrinsicMesh, edges: &[([u32; 2], f64)]) -> Self {
        let n = mesh.n_vertices();
        let mut offsets = vec![0u32; n + 1];
        for &([a, b], _) in edges {
            offsets[a as usize + 1] += 1;
            offsets[b as usize + 1] += 1;
        }
        for i in 0..n {
            offsets[i + 1] += offsets[i];
        }
        let mut next = offsets.clone();
        let mut neighbors = vec![(0, 0.0); 2 * edges.len()];
        for &([a, b], len) in edges {
            for (from, to) in [(a, b), (b, a)] {
                neighbors[next[from as usize] as usize] = (to, len);
                next[from as usize] += 1;
            }
        }
        Self {
            mesh,
            offsets,
            neighbors,
        }
    }
}

impl DistanceSolver for Dijkstra {
    type Workspace = FrontWorkspace;

    fn name(&self) -> &'static str {
        "dijkstra"
    }

    fn n_vertices(&self) -> usize {
        self.mesh.n_vertices()
    }

    fn workspace(&self) -> FrontWorkspace {
        FrontWorkspace::new(self.n_vertices())
    }

    fn solve_into(
        &self,
        front: &mut FrontWorkspace,
        sources: &[Source],
        dist: &mut [f64],
    ) -> Result<(), GeodesicError> {
        check_output(dist, self.n_vertices())?;
        front.start(&self.mesh, sources, dist)?;
        while let Some((u, du)) = front.pop() {
            let origin = front.origin(u);
            let range = self.offsets[u as usize] as usize..self.offsets[u as usize + 1] as usize;
            for &(v, len) in &self.neighbors[range] {
                if !front.is_accepted(v) {
                    front.relax(dist, v, du + len, origin);
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_diagonal_is_two_edges() {
        // unit square 0-1-2-3 split along 0–2
        let m = IntrinsicMesh::new(
            4,
            vec![[0, 1, 2], [0, 2, 3]],
            vec![[1.0, 2f64.sqrt(), 1.0], [1.0, 1.0, 2f64.sqrt()]],
        )
        .unwrap();
        let d = Dijkstra::new(&m).unwrap();
        let from1 = d.distances(&[Source::vertex(1)]).unwrap();
        assert_eq!(from1, vec![1.0, 0.0, 1.0, 2.0]);
        let from0 = d
            .distances(&[Source::vertex(0).with_initial_distance(0.5)])
            .unwrap();
        assert!((from0[2] - 0.5 - 2f64.sqrt()).abs() < 1e-15);
    }
}
