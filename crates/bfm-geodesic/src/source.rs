//! Where distances are measured from: vertices or points inside faces, each with an
//! optional initial distance.

use bfm_mesh::IntrinsicMesh;

use crate::error::GeodesicError;
use crate::layout::{layout_triangle, norm, sub};

/// Tolerance on the sum of barycentric coordinates and on their sign.
const BARY_TOLERANCE: f64 = 1e-9;

/// The location of a source on the mesh.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SourcePoint {
    /// A mesh vertex.
    Vertex(usize),
    /// A point inside face `face` with barycentric coordinates `bary` (weights of the face's
    /// corners in order; finite, non-negative, summing to 1).
    Face {
        /// The face.
        face: usize,
        /// Barycentric coordinates.
        bary: [f64; 3],
    },
}

/// A distance source: a location and the distance already travelled to reach it.
///
/// The distance at every vertex is the minimum over sources of
/// `initial_distance + geodesic distance to the source`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Source {
    /// Where the source is.
    pub point: SourcePoint,
    /// Distance assigned to the source itself (finite, non-negative; 0 by default).
    pub initial_distance: f64,
}

impl Source {
    /// A source at vertex `v` with initial distance 0.
    pub fn vertex(v: usize) -> Self {
        Self {
            point: SourcePoint::Vertex(v),
            initial_distance: 0.0,
        }
    }

    /// A source inside face `face` at barycentric coordinates `bary`, initial distance 0.
    pub fn in_face(face: usize, bary: [f64; 3]) -> Self {
        Self {
            point: SourcePoint::Face { face, bary },
            initial_distance: 0.0,
        }
    }

    /// The same source with initial distance `d`.
    pub fn with_initial_distance(self, d: f64) -> Self {
        Self {
            initial_distance: d,
            ..self
        }
    }
}

/// A validated source: vertices with the distance each one starts from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Seed {
    /// One vertex with its initial distance.
    Vertex(u32, f64),
    /// A point inside a face: the face's three vertices with their exact in-face distances
    /// (plus the initial distance), and the barycentric weights.
    Face {
        vertices: [u32; 3],
        distances: [f64; 3],
        bary: [f64; 3],
    },
}

impl Seed {
    /// `(vertex, initial distance)` pairs to start a front from.
    pub(crate) fn vertices(&self) -> impl Iterator<Item = (u32, f64)> + '_ {
        let (vs, ds, k): ([u32; 3], [f64; 3], usize) = match *self {
            Seed::Vertex(v, d) => ([v, 0, 0], [d, 0.0, 0.0], 1),
            Seed::Face {
                vertices,
                distances,
                ..
            } => (vertices, distances, 3),
        };
        (0..k).map(move |i| (vs[i], ds[i]))
    }
}

/// Checks `sources` against `mesh` and converts each to a [`Seed`], calling `f` on each.
pub(crate) fn for_each_seed(
    mesh: &IntrinsicMesh,
    sources: &[Source],
    mut f: impl FnMut(Seed),
) -> Result<(), GeodesicError> {
    if sources.is_empty() {
        return Err(GeodesicError::NoSources);
    }
    for (k, s) in sources.iter().enumerate() {
        f(seed(mesh, k, s)?);
    }
    Ok(())
}

fn seed(mesh: &IntrinsicMesh, index: usize, s: &Source) -> Result<Seed, GeodesicError> {
    let d0 = s.initial_distance;
    if !(d0.is_finite() && d0 >= 0.0) {
        return Err(GeodesicError::InvalidInitialDistance {
            source_index: index,
            value: d0,
        });
    }
    match s.point {
        SourcePoint::Vertex(v) => {
            if v >= mesh.n_vertices() {
                return Err(GeodesicError::VertexOutOfRange {
                    vertex: v,
                    n_vertices: mesh.n_vertices(),
                });
            }
            Ok(Seed::Vertex(v as u32, d0))
        }
        SourcePoint::Face { face, bary } => {
            let n_faces = mesh.faces().len();
            if face >= n_faces {
                return Err(GeodesicError::FaceOutOfRange { face, n_faces });
            }
            let sum: f64 = bary.iter().sum();
            let valid = bary.iter().all(|b| b.is_finite() && *b >= -BARY_TOLERANCE)
                && (sum - 1.0).abs() <= BARY_TOLERANCE;
            if !valid {
                return Err(GeodesicError::InvalidBarycentric { face, bary });
            }
            let bary = bary.map(|b| b.max(0.0) / sum);
            let lengths = mesh.lengths()[face];
            let p = layout_triangle(lengths)
                .ok_or(GeodesicError::DegenerateSourceFace { face, lengths })?;
            let point = [
                bary[0] * p[0][0] + bary[1] * p[1][0] + bary[2] * p[2][0],
                bary[0] * p[0][1] + bary[1] * p[1][1] + bary[2] * p[2][1],
            ];
            Ok(Seed::Face {
                vertices: mesh.faces()[face],
                distances: p.map(|q| d0 + norm(sub(q, point))),
                bary,
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn right_triangle() -> IntrinsicMesh {
        IntrinsicMesh::new(3, vec![[0, 1, 2]], vec![[2f64.sqrt(), 1.0, 1.0]]).unwrap()
    }

    #[test]
    fn face_seed_has_euclidean_distances() {
        let m = right_triangle();
        let mut seeds = vec![];
        let src = Source::in_face(0, [0.5, 0.25, 0.25]).with_initial_distance(1.0);
        for_each_seed(&m, &[src], |s| seeds.push(s)).unwrap();
        // corners at (0,0), (1,0), (0,1); the point is (0.25, 0.25).
        let Seed::Face { distances, .. } = seeds[0] else {
            panic!("expected a face seed")
        };
        let expected = [0.125f64.sqrt(), 0.625f64.sqrt(), 0.625f64.sqrt()];
        for i in 0..3 {
            assert!((distances[i] - 1.0 - expected[i]).abs() < 1e-12);
        }
    }

    #[test]
    fn rejects_bad_sources() {
        let m = right_triangle();
        let check = |s: Source| for_each_seed(&m, &[s], |_| ()).unwrap_err();
        assert_eq!(
            for_each_seed(&m, &[], |_| ()).unwrap_err(),
            GeodesicError::NoSources
        );
        assert!(matches!(
            check(Source::vertex(3)),
            GeodesicError::VertexOutOfRange { vertex: 3, .. }
        ));
        assert!(matches!(
            check(Source::in_face(1, [1.0, 0.0, 0.0])),
            GeodesicError::FaceOutOfRange { .. }
        ));
        assert!(matches!(
            check(Source::in_face(0, [0.5, 0.6, -0.1])),
            GeodesicError::InvalidBarycentric { .. }
        ));
        assert!(matches!(
            check(Source::in_face(0, [0.5, 0.6, 0.1])),
            GeodesicError::InvalidBarycentric { .. }
        ));
        assert!(matches!(
            check(Source::vertex(0).with_initial_distance(f64::NAN)),
            GeodesicError::InvalidInitialDistance { .. }
        ));
        let flat = IntrinsicMesh::new(3, vec![[0, 1, 2]], vec![[2.0, 1.0, 1.0]]).unwrap();
        assert!(matches!(
            for_each_seed(&flat, &[Source::in_face(0, [0.2, 0.3, 0.5])], |_| ()),
            Err(GeodesicError::DegenerateSourceFace { .. })
        ));
    }
}
