//! Connected components of the vertex–face graph.

use crate::intrinsic::IntrinsicMesh;
use crate::trimesh::TriMesh;
use crate::union_find::UnionFind;

/// The connected component of every vertex: two vertices are connected when a chain of
/// faces joins them. A vertex used by no face is a component of its own.
///
/// Components are numbered in order of their lowest vertex, so labels are deterministic.
///
/// ```
/// use bfm_mesh::Components;
/// // two separate triangles and an isolated vertex 6
/// let c = Components::new(7, &[[0, 1, 2], [3, 4, 5]]);
/// assert_eq!(c.count(), 3);
/// assert_eq!(c.label(4), 1);
/// assert_eq!(c.label(6), 2);
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Components {
    labels: Vec<u32>,
    count: usize,
}

impl Components {
    /// Components of `n_vertices` vertices joined by `faces` (indices must be in range).
    pub fn new(n_vertices: usize, faces: &[[u32; 3]]) -> Self {
        let mut uf = UnionFind::new(n_vertices);
        for &[a, b, c] in faces {
            uf.union(a, b, false);
            uf.union(a, c, false);
        }
        let mut label_of_root = vec![u32::MAX; n_vertices];
        let mut labels = vec![0; n_vertices];
        let mut count = 0;
        for v in 0..n_vertices {
            let root = uf.find(v as u32).0 as usize;
            if label_of_root[root] == u32::MAX {
                label_of_root[root] = count as u32;
                count += 1;
            }
            labels[v] = label_of_root[root];
        }
        Self { labels, count }
    }

    /// Number of components (isolated vertices included).
    pub fn count(&self) -> usize {
        self.count
    }

    /// The component of vertex `v`.
    pub fn label(&self, v: usize) -> usize {
        self.labels[v] as usize
    }

    /// The component of every vertex.
    pub fn labels(&self) -> &[u32] {
        &self.labels
    }
}

impl TriMesh {
    /// Connected components of the mesh (see [`Components`]).
    pub fn components(&self) -> Components {
        Components::new(self.n_vertices(), self.faces())
    }
}

impl IntrinsicMesh {
    /// Connected components of the mesh (see [`Components`]).
    pub fn components(&self) -> Components {
        Components::new(self.n_vertices(), self.faces())
    }
}
