//! Dijkstra's algorithm on the edge graph: shortest paths along mesh edges.

use bfm_mesh::{Edges, IntrinsicMesh, TriMesh};

use crate::error::GeodesicError;
use crate::front::FrontWorkspace;
use crate::solver::{check_index_range, check_output, DistanceSolver};
use crate::source::Source;

/// Shortest paths along the edges of the mesh: an upper bound on the geodesic distance
/// (exact only along straight edge chains), useful as a baseline.
#[derive(Debug, Clone)]
pub struct Dijkstra {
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
        let n = mesh.n_vertices();
        let mut offsets = vec![0u32; n + 1];
        for &[a, b] in edges.endpoints() {
            offsets[a as usize + 1] += 1;
            offsets[b as usize + 1] += 1;
        }
        for i in 0..n {
            offsets[i + 1] += offsets[i];
        }
        let mut next = offsets.clone();
        let mut neighbors = vec![(0, 0.0); 2 * edges.len()];
        for (e, &[a, b]) in edges.endpoints().iter().enumerate() {
            let (f, corner) = edges.faces_of(e)[0];
            let len = mesh.lengths()[f as usize][corner as usize];
            for (from, to) in [(a, b), (b, a)] {
                neighbors[next[from as usize] as usize] = (to, len);
                next[from as usize] += 1;
            }
        }
        Ok(Self {
            mesh: mesh.clone(),
            offsets,
            neighbors,
        })
    }

    /// A solver for the edge lengths of `mesh`.
    pub fn from_mesh(mesh: &TriMesh) -> Result<Self, GeodesicError> {
        Self::new(&mesh.intrinsic())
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
