//! Edge connectivity: unique undirected edges, the edges of each face, the faces of each edge.

/// Undirected edges of a face list.
///
/// Edges are numbered in lexicographic order of their sorted endpoints. For face `f`,
/// `face_edges()[f][i]` is the edge opposite corner `i` (matching the length convention of
/// [`crate::IntrinsicMesh`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Edges {
    endpoints: Vec<[u32; 2]>,
    face_edges: Vec<[u32; 3]>,
    /// CSR offsets into `incident`: faces of edge `e` are `incident[offsets[e]..offsets[e+1]]`.
    offsets: Vec<u32>,
    /// `(face, corner opposite the edge)` pairs, grouped by edge.
    incident: Vec<(u32, u8)>,
}

impl Edges {
    /// Builds the edge structure of a face list, in `O(F)` time plus the sorting of each
    /// vertex's few edges (half-edges are bucketed by their lower endpoint first).
    pub fn new(faces: &[[u32; 3]]) -> Self {
        let n_vertices = faces.iter().flatten().max().map_or(0, |&m| m as usize + 1);
        // Bucket the half-edges by lower endpoint (counting sort), as (upper endpoint,
        // corner 3 f + i opposite the edge): sorting each bucket then gives the
        // lexicographic order of (lower, upper, face, corner).
        let mut start = vec![0u32; n_vertices + 1];
        for face in faces {
            for i in 0..3 {
                let (a, b) = (face[(i + 1) % 3], face[(i + 2) % 3]);
                start[a.min(b) as usize + 1] += 1;
            }
        }
        for v in 0..n_vertices {
            start[v + 1] += start[v];
        }
        let mut fill = start.clone();
        let mut half = vec![(0u32, 0u32); faces.len() * 3];
        for (f, face) in faces.iter().enumerate() {
            for i in 0..3 {
                let (a, b) = (face[(i + 1) % 3], face[(i + 2) % 3]);
                let slot = &mut fill[a.min(b) as usize];
                half[*slot as usize] = (a.max(b), (3 * f + i) as u32);
                *slot += 1;
            }
        }
        let mut endpoints = Vec::with_capacity(half.len() / 2 + 1);
        let mut offsets = Vec::with_capacity(half.len() / 2 + 2);
        let mut incident = Vec::with_capacity(half.len());
        let mut face_edges = vec![[0u32; 3]; faces.len()];
        for a in 0..n_vertices {
            let bucket = &mut half[start[a] as usize..start[a + 1] as usize];
            bucket.sort_unstable();
            for (k, &(b, corner)) in bucket.iter().enumerate() {
                if k == 0 || bucket[k - 1].0 != b {
                    offsets.push(incident.len() as u32);
                    endpoints.push([a as u32, b]);
                }
                let (f, i) = (corner / 3, corner % 3);
                face_edges[f as usize][i as usize] = (endpoints.len() - 1) as u32;
                incident.push((f, i as u8));
            }
        }
        offsets.push(incident.len() as u32);
        Self {
            endpoints,
            face_edges,
            offsets,
            incident,
        }
    }

    /// Number of unique edges.
    pub fn len(&self) -> usize {
        self.endpoints.len()
    }

    /// Whether there are no edges.
    pub fn is_empty(&self) -> bool {
        self.endpoints.is_empty()
    }

    /// Sorted endpoints `[min, max]` of every edge.
    pub fn endpoints(&self) -> &[[u32; 2]] {
        &self.endpoints
    }

    /// For each face, the edge opposite each corner.
    pub fn face_edges(&self) -> &[[u32; 3]] {
        &self.face_edges
    }

    /// The `(face, corner opposite the edge)` pairs incident to edge `e`.
    pub fn faces_of(&self, e: usize) -> &[(u32, u8)] {
        &self.incident[self.offsets[e] as usize..self.offsets[e + 1] as usize]
    }

    /// Number of faces incident to edge `e` (1 on a boundary, 2 inside a manifold).
    pub fn valence(&self, e: usize) -> usize {
        (self.offsets[e + 1] - self.offsets[e]) as usize
    }

    /// Whether edge `e` has exactly one incident face.
    pub fn is_boundary(&self, e: usize) -> bool {
        self.valence(e) == 1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_triangles() {
        let e = Edges::new(&[[0, 1, 2], [2, 1, 3]]);
        assert_eq!(e.len(), 5);
        let shared = e.face_edges()[0][0]; // opposite corner 0 of face 0: edge 1–2
        assert_eq!(e.endpoints()[shared as usize], [1, 2]);
        assert_eq!(e.face_edges()[1][2], shared); // opposite corner 2 (vertex 3)
        assert_eq!(e.valence(shared as usize), 2);
        assert_eq!((0..e.len()).filter(|&k| e.is_boundary(k)).count(), 4);
    }

    #[test]
    fn edges_are_lexicographic_and_consistent() {
        let faces = [[4, 0, 2], [2, 0, 1], [3, 4, 2], [1, 3, 2], [0, 4, 1]];
        let e = Edges::new(&faces);
        assert!(e.endpoints().windows(2).all(|w| w[0] < w[1]));
        assert!(e.endpoints().iter().all(|&[a, b]| a < b));
        for (f, face) in faces.iter().enumerate() {
            for i in 0..3 {
                let (a, b) = (face[(i + 1) % 3], face[(i + 2) % 3]);
                let k = e.face_edges()[f][i] as usize;
                assert_eq!(e.endpoints()[k], [a.min(b), a.max(b)]);
                assert!(e.faces_of(k).contains(&(f as u32, i as u8)));
            }
        }
        for k in 0..e.len() {
            assert!(e.faces_of(k).windows(2).all(|w| w[0] < w[1]));
        }
        assert_eq!(e.valence(e.face_edges()[1][0] as usize), 2); // edge 0-1
    }
}
