//! Polygon faces as read from a file, validated and triangulated into a [`TriMesh`].
//!
//! Parsers collect vertices (checking finiteness as they go, where the line is known)
//! and polygons with the line each came from; [`Polygons::into_mesh`] then checks every
//! index against the final vertex count, so errors name the face and its line even for
//! formats (OBJ, PLY) where faces may precede vertices.

use bfm_mesh::{Point3, PointCloud, Shape, TriMesh};

use crate::error::{IoError, IoErrorKind};
use crate::triangulate::Triangulator;

/// Polygons with 0-based (possibly invalid) vertex indices.
#[derive(Default)]
pub(crate) struct Polygons {
    indices: Vec<i64>,
    /// Start of each polygon in `indices`, plus a final end marker.
    starts: Vec<usize>,
    /// Line of each polygon (empty for binary formats).
    lines: Vec<usize>,
}

impl Polygons {
    /// Room for about `n` triangles (capped: counts come from untrusted headers).
    pub(crate) fn with_capacity(n: usize) -> Self {
        let n = n.min(1 << 20);
        let mut starts = Vec::with_capacity(n + 1);
        starts.push(0);
        Self {
            indices: Vec::with_capacity(3 * n),
            starts,
            lines: Vec::new(),
        }
    }

    /// Number of polygons so far.
    pub(crate) fn len(&self) -> usize {
        self.starts.len() - 1
    }

    /// Adds a polygon; `line` is its 1-based line in a text format.
    pub(crate) fn push(&mut self, corners: &[i64], line: Option<usize>) -> Result<(), IoError> {
        let start = self.indices.len();
        self.indices.extend_from_slice(corners);
        let corners = self.indices.len() - start;
        let face = self.len();
        if corners < 3 {
            self.indices.truncate(start);
            let kind = IoErrorKind::DegenerateFace { face, corners };
            return Err(IoError {
                path: None,
                line,
                kind,
            });
        }
        self.starts.push(self.indices.len());
        if let Some(line) = line {
            self.lines.push(line);
        }
        Ok(())
    }

    /// The shape of `vertices` and these polygons: a [`PointCloud`] when there are
    /// vertices and no polygons, otherwise the mesh of [`Polygons::into_mesh`].
    pub(crate) fn into_shape(self, vertices: Vec<Point3<f64>>) -> Result<Shape, IoError> {
        if !vertices.is_empty() && self.len() == 0 {
            return Ok(Shape::Cloud(PointCloud::new(vertices)?));
        }
        self.into_mesh(vertices).map(Shape::Mesh)
    }

    /// Validates indices against the vertices, triangulates (see
    /// [`crate::triangulate`]) and builds the mesh.
    pub(crate) fn into_mesh(self, vertices: Vec<Point3<f64>>) -> Result<TriMesh, IoError> {
        let n_vertices = vertices.len();
        if n_vertices == 0 || self.len() == 0 {
            return Err(IoError::new(IoErrorKind::Empty {
                vertices: n_vertices,
                faces: self.len(),
            }));
        }
        let mut triangles = Vec::with_capacity(self.indices.len() - 2 * self.len());
        let mut corners = Vec::new();
        let mut triangulator = Triangulator::default();
        for face in 0..self.len() {
            let line = self.lines.get(face).copied();
            let fail = |kind| IoError {
                path: None,
                line,
                kind,
            };
            let polygon = &self.indices[self.starts[face]..self.starts[face + 1]];
            corners.clear();
            for &index in polygon {
                match u32::try_from(index) {
                    Ok(i) if (i as usize) < n_vertices => corners.push(i),
                    _ => {
                        return Err(fail(IoErrorKind::IndexOutOfRange {
                            face,
                            index,
                            n_vertices,
                        }))
                    }
                }
            }
            for (k, &c) in corners.iter().enumerate() {
                if corners[..k].contains(&c) {
                    return Err(fail(IoErrorKind::RepeatedVertex { face, index: c }));
                }
            }
            triangulator
                .triangulate(&vertices, &corners, &mut triangles)
                .map_err(|reason| {
                    fail(IoErrorKind::BadPolygon {
                        face,
                        corners: corners.len(),
                        reason,
                    })
                })?;
        }
        Ok(TriMesh::new(vertices, triangles)?)
    }
}

/// The mesh of a parsed shape; a point cloud is [`IoErrorKind::Empty`] (vertices, no
/// faces).
pub(crate) fn mesh_of(shape: Shape) -> Result<TriMesh, IoError> {
    match shape {
        Shape::Mesh(mesh) => Ok(mesh),
        Shape::Cloud(cloud) => Err(IoError::new(IoErrorKind::Empty {
            vertices: cloud.n_points(),
            faces: 0,
        })),
    }
}

/// The vertices and faces of `shape` (none for a cloud), for the writers.
pub(crate) fn parts_of(shape: &Shape) -> (&[Point3<f64>], &[[u32; 3]]) {
    match shape {
        Shape::Mesh(mesh) => (mesh.vertices(), mesh.faces()),
        Shape::Cloud(cloud) => (cloud.points(), &[]),
    }
}

/// Checks that a parsed vertex is finite, naming its line in a text format.
pub(crate) fn finite_vertex(
    xyz: [f64; 3],
    vertex: usize,
    line: Option<usize>,
) -> Result<Point3<f64>, IoError> {
    if xyz.iter().all(|c| c.is_finite()) {
        Ok(Point3::from(xyz))
    } else {
        Err(IoError {
            path: None,
            line,
            kind: IoErrorKind::NonFinite { vertex },
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> Vec<Point3<f64>> {
        [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
        ]
        .map(Point3::from)
        .to_vec()
    }

    #[test]
    fn fan_triangulates_convex_polygons() {
        let mut p = Polygons::with_capacity(1);
        p.push(&[0, 1, 2, 3], Some(1)).unwrap();
        let mesh = p.into_mesh(square()).unwrap();
        assert_eq!(mesh.faces(), &[[0, 1, 2], [0, 2, 3]]);
        assert!((mesh.total_area() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn reports_face_and_line() {
        let mut p = Polygons::with_capacity(2);
        p.push(&[0, 1, 2], Some(7)).unwrap();
        p.push(&[0, 2, 4], Some(8)).unwrap();
        let e = p.into_mesh(square()).unwrap_err();
        assert_eq!(
            e.to_string(),
            "<input>:8: face 1 refers to vertex 4, but the file has 4 vertices"
        );
        let mut p = Polygons::with_capacity(1);
        p.push(&[0, 2, 0], None).unwrap();
        let e = p.into_mesh(square()).unwrap_err();
        assert!(matches!(
            e.kind,
            IoErrorKind::RepeatedVertex { face: 0, index: 0 }
        ));
        let mut p = Polygons::with_capacity(1);
        let e = p.push(&[0, 1], Some(3)).unwrap_err();
        assert_eq!(e.line, Some(3));
        let e = Polygons::with_capacity(0).into_mesh(square()).unwrap_err();
        assert!(matches!(e.kind, IoErrorKind::Empty { faces: 0, .. }));
        let mut p = Polygons::with_capacity(2);
        p.push(&[0, 1, 2], Some(7)).unwrap();
        p.push(&[0, 2, 1, 3], Some(9)).unwrap();
        let e = p.into_mesh(square()).unwrap_err();
        assert_eq!(
            e.to_string(),
            "<input>:9: face 1 (4 corners) cannot be triangulated: it crosses itself (its signed area is zero)"
        );
    }
}
