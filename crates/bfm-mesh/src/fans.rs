//! Vertex fans: the faces around a vertex, grouped by edge adjacency.
//!
//! Two faces around vertex `v` are in the same fan when they are linked by a chain of faces
//! around `v`, each sharing an edge incident to `v` with the next. A manifold vertex has one
//! fan (a closed disk, or a half disk on the boundary); a "bow-tie" vertex where two pieces of
//! surface touch has several. As in libigl's `is_vertex_manifold`, faces sharing a
//! non-manifold edge at `v` are in the same fan: such vertices are flagged through the edge.

use crate::topology::Edges;
use crate::union_find::{Union, UnionFind};

/// Fan of every corner (corner `i` of face `f` has index `3 f + i`).
#[derive(Debug, Clone)]
pub(crate) struct Fans {
    /// Fan id of every corner, in `0..n_fans`.
    corner_fan: Vec<u32>,
    /// Number of fans at every vertex (0 for unreferenced vertices).
    per_vertex: Vec<u32>,
    n_fans: usize,
}

impl Fans {
    /// Groups the corners of `faces` (with their `edges`) into fans, in `O(F α(F))`.
    pub(crate) fn new(n_vertices: usize, faces: &[[u32; 3]], edges: &Edges) -> Self {
        let mut uf = UnionFind::new(faces.len() * 3);
        let mut per_vertex = vec![0u32; n_vertices];
        for face in faces {
            for &v in face {
                per_vertex[v as usize] += 1;
            }
        }
        for (e, &[a, b]) in edges.endpoints().iter().enumerate() {
            let incident = edges.faces_of(e);
            let Some((&(f0, i0), rest)) = incident.split_first() else {
                continue;
            };
            for &(f, i) in rest {
                for v in [a, b] {
                    let first = corner_at(faces, f0, i0, v);
                    let other = corner_at(faces, f, i, v);
                    if uf.union(first, other, false) == Union::Merged {
                        per_vertex[v as usize] -= 1;
                    }
                }
            }
        }
        let mut fan_of_root = vec![u32::MAX; faces.len() * 3];
        let mut corner_fan = Vec::with_capacity(faces.len() * 3);
        let mut n_fans = 0usize;
        for c in 0..faces.len() as u32 * 3 {
            let root = uf.find(c).0 as usize;
            if fan_of_root[root] == u32::MAX {
                fan_of_root[root] = n_fans as u32;
                n_fans += 1;
            }
            corner_fan.push(fan_of_root[root]);
        }
        Self {
            corner_fan,
            per_vertex,
            n_fans,
        }
    }

    /// Fan of corner `i` of face `f`.
    pub(crate) fn of_corner(&self, f: u32, i: usize) -> u32 {
        self.corner_fan[f as usize * 3 + i]
    }

    /// Number of fans at each vertex.
    pub(crate) fn per_vertex(&self) -> &[u32] {
        &self.per_vertex
    }

    /// Total number of fans.
    pub(crate) fn len(&self) -> usize {
        self.n_fans
    }
}

/// Corner index (`3 f + k`) of the corner of face `f` at vertex `v`, which must be one of the
/// two endpoints of the edge opposite corner `i`.
fn corner_at(faces: &[[u32; 3]], f: u32, i: u8, v: u32) -> u32 {
    let next = (i as usize + 1) % 3;
    let k = if faces[f as usize][next] == v {
        next
    } else {
        (i as usize + 2) % 3
    };
    f * 3 + k as u32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bow_tie_has_two_fans_at_the_shared_vertex() {
        // Triangles 0-1-2 and 0-3-4 touch only at vertex 0.
        let faces = [[0, 1, 2], [0, 3, 4]];
        let fans = Fans::new(5, &faces, &Edges::new(&faces));
        assert_eq!(fans.per_vertex(), &[2, 1, 1, 1, 1]);
        assert_eq!(fans.len(), 6);
        assert_ne!(fans.of_corner(0, 0), fans.of_corner(1, 0));
    }

    #[test]
    fn closed_fan_is_one() {
        // Four faces around vertex 0, closing up.
        let faces = [[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 1]];
        let fans = Fans::new(5, &faces, &Edges::new(&faces));
        assert_eq!(fans.per_vertex()[0], 1);
        assert_eq!(fans.per_vertex()[1], 1);
        assert_eq!(fans.of_corner(0, 0), fans.of_corner(2, 0));
    }
}
