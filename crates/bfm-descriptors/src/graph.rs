//! The vertex adjacency graph that persistence runs on.

use bfm_mesh::TriMesh;

use crate::error::DescriptorError;

/// An undirected graph on vertices `0..n` in compressed adjacency form.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct VertexGraph {
    offsets: Vec<usize>,
    neighbors: Vec<u32>,
}

impl VertexGraph {
    /// The graph of a mesh's edges.
    pub fn from_mesh(mesh: &TriMesh) -> Self {
        Self::build(mesh.n_vertices(), mesh.edges().endpoints())
    }

    /// A graph on `n` vertices from undirected edges `[a, b]`; fails on an index `≥ n` or
    /// a self-loop. Repeated edges are allowed (they change nothing).
    pub fn from_edges(n: usize, edges: &[[u32; 2]]) -> Result<Self, DescriptorError> {
        for &[a, b] in edges {
            if a as usize >= n || b as usize >= n || a == b {
                return Err(DescriptorError::DimensionMismatch(format!(
                    "edge [{a}, {b}] is not an edge between two distinct vertices of 0..{n}"
                )));
            }
        }
        Ok(Self::build(n, edges))
    }

    fn build(n: usize, edges: &[[u32; 2]]) -> Self {
        let mut degree = vec![0usize; n + 1];
        for &[a, b] in edges {
            degree[a as usize + 1] += 1;
            degree[b as usize + 1] += 1;
        }
        for i in 0..n {
            degree[i + 1] += degree[i];
        }
        let offsets = degree;
        let mut fill = offsets.clone();
        let mut neighbors = vec![0u32; offsets[n]];
        for &[a, b] in edges {
            neighbors[fill[a as usize]] = b;
            fill[a as usize] += 1;
            neighbors[fill[b as usize]] = a;
            fill[b as usize] += 1;
        }
        Self { offsets, neighbors }
    }

    /// Number of vertices.
    pub fn n_vertices(&self) -> usize {
        self.offsets.len() - 1
    }

    /// The neighbours of vertex `v`.
    pub fn neighbors(&self, v: usize) -> &[u32] {
        &self.neighbors[self.offsets[v]..self.offsets[v + 1]]
    }

    /// The connected component of `seed` within the vertices where `inside` holds
    /// (`seed` itself must satisfy it), in breadth-first order.
    pub fn component(&self, seed: usize, inside: impl Fn(usize) -> bool) -> Vec<usize> {
        let mut seen = vec![false; self.n_vertices()];
        let mut out = vec![seed];
        seen[seed] = true;
        let mut head = 0;
        while head < out.len() {
            let v = out[head];
            head += 1;
            for &w in self.neighbors(v) {
                let w = w as usize;
                if !seen[w] && inside(w) {
                    seen[w] = true;
                    out.push(w);
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn adjacency_and_components() {
        let g = VertexGraph::from_edges(5, &[[0, 1], [1, 2], [3, 4]]).unwrap();
        assert_eq!(g.neighbors(1), &[0, 2]);
        assert_eq!(g.component(0, |_| true), vec![0, 1, 2]);
        assert_eq!(g.component(0, |v| v != 1), vec![0]);
        assert_eq!(g.component(4, |_| true), vec![4, 3]);
        assert!(VertexGraph::from_edges(3, &[[0, 3]]).is_err());
        assert!(VertexGraph::from_edges(3, &[[1, 1]]).is_err());
    }
}
