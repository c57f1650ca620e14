//! Subdivision schemes: midpoint (1-to-4 split, linear) and Loop (smooth).

use nalgebra::{Point3, Vector3};

use crate::fans::Fans;
use crate::topology::Edges;
use crate::trimesh::TriMesh;

/// Splits every triangle into four; the new vertex on each edge is placed by `edge_point`.
///
/// Original vertices keep their indices (moved by `vertex_point`); the vertex of edge `e`
/// gets index `n_vertices + e`.
fn split_faces(
    mesh: &TriMesh,
    edges: &Edges,
    vertex_point: impl Fn(usize) -> Point3<f64>,
    edge_point: impl Fn(usize) -> Point3<f64>,
) -> TriMesh {
    let n = mesh.n_vertices() as u32;
    let mut vertices: Vec<Point3<f64>> = (0..mesh.n_vertices()).map(vertex_point).collect();
    vertices.extend((0..edges.len()).map(edge_point));
    let mut faces = Vec::with_capacity(mesh.n_faces() * 4);
    for (face, fe) in mesh.faces().iter().zip(edges.face_edges()) {
        // m[i] is the new vertex on the edge opposite corner i.
        let m = [n + fe[0], n + fe[1], n + fe[2]];
        faces.push([face[0], m[2], m[1]]);
        faces.push([face[1], m[0], m[2]]);
        faces.push([face[2], m[1], m[0]]);
        faces.push([m[0], m[1], m[2]]);
    }
    TriMesh::new(vertices, faces).expect("subdivision of a valid mesh is valid")
}

impl TriMesh {
    /// Midpoint subdivision: every triangle is split into four by its edge midpoints.
    /// The surface is unchanged; vertex count grows to `V + E`.
    pub fn subdivide_midpoint(&self) -> TriMesh {
        let edges = self.edges();
        let v = self.vertices();
        split_faces(self, &edges, |i| v[i], |e| edge_midpoint(v, &edges, e))
    }

    /// Loop subdivision (Loop 1987): the 1-to-4 split of [`TriMesh::subdivide_midpoint`] with
    /// smoothing masks, converging to a C² surface away from extraordinary vertices.
    ///
    /// * Interior edge `a–b` with opposite vertices `c`, `d`: `3/8 (a + b) + 1/8 (c + d)`.
    /// * Interior vertex of valence `n`: `(1 − n β) v + β Σ neighbours`, with Loop's original
    ///   `β = (5/8 − (3/8 + 1/4 cos(2π/n))²) / n`.
    /// * Boundary edge: its midpoint. Boundary vertex with boundary neighbours `a`, `b`:
    ///   `3/4 v + 1/8 (a + b)`, so boundaries are subdivided as cubic B-splines, independently
    ///   of the interior.
    /// * Non-manifold edges (three or more faces) get their midpoint, and vertices on such an
    ///   edge or with several fans (see [`crate::MeshReport::non_manifold_vertices`]) keep
    ///   their position, like corners. Unreferenced vertices stay where they are.
    ///
    /// Counts grow to `V + E` vertices and `4 F` faces; the topology (χ, boundaries,
    /// orientation) is unchanged, unless duplicate faces make the split merge their inner
    /// edges. Like every approximating scheme, it shrinks convex shapes.
    pub fn subdivide_loop(&self) -> TriMesh {
        let edges = self.edges();
        let v = self.vertices();
        let rings = VertexRings::new(self, &edges);
        let faces = self.faces();
        split_faces(
            self,
            &edges,
            |i| rings.loop_position(v, i),
            |e| match edges.faces_of(e) {
                &[(f, i), (g, j)] => {
                    let [a, b] = edges.endpoints()[e];
                    let c = faces[f as usize][i as usize];
                    let d = faces[g as usize][j as usize];
                    let p = |k: u32| v[k as usize].coords;
                    Point3::from((p(a) + p(b)) * 0.375 + (p(c) + p(d)) * 0.125)
                }
                _ => edge_midpoint(v, &edges, e),
            },
        )
    }
}

fn edge_midpoint(v: &[Point3<f64>], edges: &Edges, e: usize) -> Point3<f64> {
    let [a, b] = edges.endpoints()[e];
    nalgebra::center(&v[a as usize], &v[b as usize])
}

/// Loop's weight of each neighbour of an interior vertex of valence `n`.
fn loop_beta(n: usize) -> f64 {
    let n = n as f64;
    let c = 0.375 + 0.25 * (2.0 * std::f64::consts::PI / n).cos();
    (0.625 - c * c) / n
}

/// What Loop's vertex rule needs to know about the one-ring of each vertex.
struct VertexRings {
    /// Sum of the neighbours' positions and their number, over all edges.
    all: Vec<(Vector3<f64>, u32)>,
    /// The same over boundary edges only.
    boundary: Vec<(Vector3<f64>, u32)>,
    /// Vertices that stay fixed (on a non-manifold edge, or with several fans).
    fixed: Vec<bool>,
}

impl VertexRings {
    fn new(mesh: &TriMesh, edges: &Edges) -> Self {
        let n = mesh.n_vertices();
        let v = mesh.vertices();
        let fans = Fans::new(n, mesh.faces(), edges);
        let mut all = vec![(Vector3::zeros(), 0u32); n];
        let mut boundary = all.clone();
        let mut fixed: Vec<bool> = fans.per_vertex().iter().map(|&k| k > 1).collect();
        for (e, &[a, b]) in edges.endpoints().iter().enumerate() {
            let (a, b) = (a as usize, b as usize);
            for (x, y) in [(a, b), (b, a)] {
                all[x].0 += v[y].coords;
                all[x].1 += 1;
                if edges.is_boundary(e) {
                    boundary[x].0 += v[y].coords;
                    boundary[x].1 += 1;
                }
            }
            if edges.valence(e) > 2 {
                fixed[a] = true;
                fixed[b] = true;
            }
        }
        Self {
            all,
            boundary,
            fixed,
        }
    }

    /// New position of original vertex `i`.
    fn loop_position(&self, v: &[Point3<f64>], i: usize) -> Point3<f64> {
        let p = v[i].coords;
        let (ring, n) = self.all[i];
        let (rim, m) = self.boundary[i];
        // A single fan without non-manifold edges has zero or two boundary edges.
        let moved = match (self.fixed[i], m) {
            (false, 0) if n > 0 => {
                let beta = loop_beta(n as usize);
                p * (1.0 - n as f64 * beta) + ring * beta
            }
            (false, 2) => p * 0.75 + rim * 0.125,
            _ => p,
        };
        Point3::from(moved)
    }
}

#[cfg(test)]
mod tests {
    use crate::{Point3, TriMesh};

    #[test]
    fn midpoint_preserves_area_and_counts() {
        let m = TriMesh::new(
            vec![
                Point3::new(0.0, 0.0, 0.0),
                Point3::new(1.0, 0.0, 0.0),
                Point3::new(1.0, 1.0, 0.0),
                Point3::new(0.0, 1.0, 1.0),
            ],
            vec![[0, 1, 2], [0, 2, 3]],
        )
        .unwrap();
        let s = m.subdivide_midpoint();
        assert_eq!(s.n_vertices(), 4 + 5);
        assert_eq!(s.n_faces(), 8);
        assert!((s.total_area() - m.total_area()).abs() < 1e-12);
        // orientation kept: all face normals of the first (flat) triangle point to +z
        let normals = s.face_normals();
        for n in &normals[..4] {
            assert!(n.z > 0.99);
        }
    }
}
