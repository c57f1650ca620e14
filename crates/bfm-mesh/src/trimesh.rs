//! The validated triangle mesh shared by every bfm crate.

use nalgebra::Point3;

use crate::error::MeshError;

/// The largest coordinate magnitude of a [`TriMesh`], `2¹⁰²¹` (≈ 2.2·10³⁰⁷): two vertices
/// then differ by at most `2¹⁰²²` per coordinate, so every edge length (at most
/// `√3 · 2¹⁰²²`) is a finite `f64`.
pub const MAX_COORDINATE: f64 = 2.247_116_418_577_895e307;

/// A triangle mesh: vertex positions and faces as triples of vertex indices.
///
/// A `TriMesh` can only be built through [`TriMesh::new`] (or helpers calling it), which
/// guarantees that it is non-empty, that every coordinate is finite and at most
/// [`MAX_COORDINATE`] in magnitude (so that every edge length is a finite `f64`), and that
/// every face refers to three distinct, existing vertices. Everything else (zero-area faces,
/// non-manifold edges, boundaries, orientation) is allowed and reported by
/// [`TriMesh::report`].
///
/// ```
/// use bfm_mesh::{Point3, TriMesh};
/// let mesh = TriMesh::new(
///     vec![Point3::new(0.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0), Point3::new(0.0, 1.0, 0.0)],
///     vec![[0, 1, 2]],
/// )?;
/// assert_eq!(mesh.n_vertices(), 3);
/// assert!((mesh.total_area() - 0.5).abs() < 1e-12);
/// # Ok::<(), bfm_mesh::MeshError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct TriMesh {
    vertices: Vec<Point3<f64>>,
    faces: Vec<[u32; 3]>,
}

impl TriMesh {
    /// Builds a mesh, rejecting empty input, non-finite coordinates, coordinates beyond
    /// ±[`MAX_COORDINATE`], out-of-range indices and faces that repeat a vertex.
    pub fn new(vertices: Vec<Point3<f64>>, faces: Vec<[u32; 3]>) -> Result<Self, MeshError> {
        check_vertices(&vertices)?;
        check_faces(&faces, vertices.len())?;
        Ok(Self { vertices, faces })
    }

    /// Builds a mesh from coordinate triples and faces with indices of any integer width.
    ///
    /// Indices are checked against the vertex count before narrowing to `u32`.
    pub fn from_raw(coords: &[[f64; 3]], faces: &[[u64; 3]]) -> Result<Self, MeshError> {
        let vertices: Vec<Point3<f64>> = coords.iter().map(|c| Point3::from(*c)).collect();
        check_vertices(&vertices)?;
        let n = vertices.len() as u64;
        let mut narrowed = Vec::with_capacity(faces.len());
        for (f, face) in faces.iter().enumerate() {
            if let Some(&bad) = face.iter().find(|&&i| i >= n) {
                return Err(MeshError::IndexOutOfRange {
                    face: f,
                    index: bad,
                    n_vertices: vertices.len(),
                });
            }
            narrowed.push([face[0] as u32, face[1] as u32, face[2] as u32]);
        }
        Self::new(vertices, narrowed)
    }

    /// The same connectivity with new vertex positions (e.g. a deformation).
    pub fn with_vertices(&self, vertices: Vec<Point3<f64>>) -> Result<Self, MeshError> {
        if vertices.len() != self.vertices.len() {
            return Err(MeshError::SizeMismatch {
                what: "vertex positions",
                found: vertices.len(),
                expected: self.vertices.len(),
            });
        }
        check_vertices(&vertices)?;
        Ok(Self {
            vertices,
            faces: self.faces.clone(),
        })
    }

    /// Vertex positions.
    pub fn vertices(&self) -> &[Point3<f64>] {
        &self.vertices
    }

    /// Faces, each three vertex indices in counter-clockwise order seen from outside.
    pub fn faces(&self) -> &[[u32; 3]] {
        &self.faces
    }

    /// Number of vertices.
    pub fn n_vertices(&self) -> usize {
        self.vertices.len()
    }

    /// Number of faces.
    pub fn n_faces(&self) -> usize {
        self.faces.len()
    }

    /// The three corner positions of face `f`.
    pub fn face_points(&self, f: usize) -> [Point3<f64>; 3] {
        let [a, b, c] = self.faces[f];
        [
            self.vertices[a as usize],
            self.vertices[b as usize],
            self.vertices[c as usize],
        ]
    }

    /// Consumes the mesh and returns its vertices and faces.
    pub fn into_parts(self) -> (Vec<Point3<f64>>, Vec<[u32; 3]>) {
        (self.vertices, self.faces)
    }
}

pub(crate) fn check_vertices(vertices: &[Point3<f64>]) -> Result<(), MeshError> {
    if vertices.len() > u32::MAX as usize {
        return Err(MeshError::TooManyVertices(vertices.len()));
    }
    for (i, p) in vertices.iter().enumerate() {
        if !(p.x.is_finite() && p.y.is_finite() && p.z.is_finite()) {
            return Err(MeshError::NonFiniteVertex {
                vertex: i,
                x: p.x,
                y: p.y,
                z: p.z,
            });
        }
        if p.iter().any(|c| c.abs() > MAX_COORDINATE) {
            return Err(MeshError::CoordinateTooLarge {
                vertex: i,
                x: p.x,
                y: p.y,
                z: p.z,
            });
        }
    }
    Ok(())
}

fn check_faces(faces: &[[u32; 3]], n_vertices: usize) -> Result<(), MeshError> {
    if n_vertices == 0 || faces.is_empty() {
        return Err(MeshError::Empty {
            vertices: n_vertices,
            faces: faces.len(),
        });
    }
    for (f, face) in faces.iter().enumerate() {
        if let Some(&bad) = face.iter().find(|&&i| i as usize >= n_vertices) {
            return Err(MeshError::IndexOutOfRange {
                face: f,
                index: bad as u64,
                n_vertices,
            });
        }
        if face[0] == face[1] || face[1] == face[2] || face[0] == face[2] {
            return Err(MeshError::RepeatedIndex {
                face: f,
                indices: *face,
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tri() -> Vec<Point3<f64>> {
        vec![
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(0.0, 1.0, 0.0),
        ]
    }

    #[test]
    fn rejects_bad_input() {
        assert!(matches!(
            TriMesh::new(tri(), vec![]),
            Err(MeshError::Empty { .. })
        ));
        assert!(matches!(
            TriMesh::new(tri(), vec![[0, 1, 3]]),
            Err(MeshError::IndexOutOfRange {
                face: 0,
                index: 3,
                ..
            })
        ));
        assert!(matches!(
            TriMesh::new(tri(), vec![[0, 1, 1]]),
            Err(MeshError::RepeatedIndex { face: 0, .. })
        ));
        let mut v = tri();
        v[1].y = f64::NAN;
        assert!(matches!(
            TriMesh::new(v, vec![[0, 1, 2]]),
            Err(MeshError::NonFiniteVertex { vertex: 1, .. })
        ));
        assert!(matches!(
            TriMesh::from_raw(&[[0.0; 3]; 3], &[[0, 1, 1 << 40]]),
            Err(MeshError::IndexOutOfRange { .. })
        ));
    }

    #[test]
    fn with_vertices_checks_size() {
        let m = TriMesh::new(tri(), vec![[0, 1, 2]]).unwrap();
        assert!(m.with_vertices(tri()[..2].to_vec()).is_err());
        assert!(m.with_vertices(tri()).is_ok());
    }
}
