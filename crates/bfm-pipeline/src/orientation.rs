//! A map-level orientation check: does a point map keep the sides of the surface?
//!
//! Intrinsic quantities (the Laplacian, WKS, geodesics) cannot tell a shape from its mirror
//! image, so a functional map may come out left/right flipped, wholly or on some parts.
//! A flip shows extrinsically: a triangle of A carried through the map onto B's vertex
//! positions turns inside out. [`orientation_agreement`] measures how much of A's surface
//! keeps its orientation.

use bfm_mesh::{Point3, PointMap, TriMesh, Vector3};

/// The area-weighted fraction of A's triangles whose image under `map` keeps its
/// orientation: about 1 for an orientation-preserving map, about 0 for a left/right flip
/// (a mirror map), in between for partial flips.
///
/// For every triangle `(i, j, k)` of A, the mapped triangle `(map(i), map(j), map(k))` is
/// taken on B's vertex positions; its normal (right-hand rule) is compared with B's
/// surface normal there, the sum of B's area-weighted unit vertex normals at the three
/// mapped vertices. The triangle agrees when the two point the same way (positive dot
/// product) and counts with its area on A. Both meshes must be consistently oriented
/// (outward normals, as the benchmark meshes are); the score does not depend on their
/// placement, scale or rotation.
///
/// Skipped, counting neither way: triangles whose image collapses (two corners mapped to
/// the same vertex, common in many-to-one maps), whose image is degenerate (zero area up
/// to rounding) or sits where B's normals cancel, and triangles with a corner beyond
/// `map` or mapped outside B. When every triangle is skipped there is no evidence either
/// way and the result is 0.5.
///
/// ```
/// use bfm_pipeline::orientation_agreement;
///
/// let sphere = bfm_shapes::icosphere(2);
/// let identity = bfm_mesh::PointMap::identity(sphere.n_vertices());
/// assert_eq!(orientation_agreement(&sphere, &sphere, &identity), 1.0);
/// ```
pub fn orientation_agreement(a: &TriMesh, b: &TriMesh, map: &PointMap) -> f64 {
    let areas = a.face_areas();
    let (mut agree, mut total) = (0.0, 0.0);
    for (sign, area) in face_orientations(a, b, map).into_iter().zip(areas) {
        let Some(sign) = sign else {
            continue;
        };
        total += area;
        if sign {
            agree += area;
        }
    }
    if total > 0.0 {
        agree / total
    } else {
        0.5
    }
}

/// Per face of A, whether its image under `map` keeps its orientation on B (`Some(true)`),
/// turns inside out (`Some(false)`), or is skipped (`None`), as
/// [`orientation_agreement`] counts it.
pub fn face_orientations(a: &TriMesh, b: &TriMesh, map: &PointMap) -> Vec<Option<bool>> {
    let normals = b.vertex_normals();
    let positions = b.vertices();
    a.faces()
        .iter()
        .map(|face| {
            let image = mapped_face(face, map, b.n_vertices())?;
            image_orientation(image, positions, &normals)
        })
        .collect()
}

/// The three vertices of B a face of A maps to, or `None` when a corner is not mapped
/// into B or two corners share their image.
fn mapped_face(face: &[u32; 3], map: &PointMap, n_b: usize) -> Option<[usize; 3]> {
    let mut image = [0; 3];
    for (slot, &v) in image.iter_mut().zip(face) {
        let v = v as usize;
        *slot = (v < map.len())
            .then(|| map.target(v))
            .filter(|&w| w < n_b)?;
    }
    let [i, j, k] = image;
    (i != j && j != k && i != k).then_some(image)
}

/// Whether the triangle `image` of B's vertices turns the same way as B's surface there;
/// `None` when either normal is degenerate.
fn image_orientation(
    image: [usize; 3],
    positions: &[Point3<f64>],
    normals: &[Vector3<f64>],
) -> Option<bool> {
    let [p, q, r] = image.map(|v| positions[v]);
    let (e1, e2) = (q - p, r - p);
    let cross = e1.cross(&e2);
    // Zero area relative to the edge lengths (collinear corners, up to rounding).
    if cross.norm() <= 1e-12 * e1.norm_squared().max(e2.norm_squared()) {
        return None;
    }
    let surface: Vector3<f64> = image.iter().map(|&v| normals[v]).sum();
    let dot = cross.dot(&surface);
    if surface.norm() < 1e-12 || dot == 0.0 || !dot.is_finite() {
        return None;
    }
    Some(dot > 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `mesh` with every vertex moved by `f`, same faces.
    fn moved(mesh: &TriMesh, f: impl Fn(&Point3<f64>) -> Point3<f64>) -> TriMesh {
        mesh.with_vertices(mesh.vertices().iter().map(f).collect())
            .expect("same connectivity")
    }

    /// `mesh` reflected through the plane x = 0, faces re-wound so it stays outward.
    fn mirrored(mesh: &TriMesh) -> TriMesh {
        let reflected = moved(mesh, |p| Point3::new(-p.x, p.y, p.z));
        let (vertices, faces) = reflected.into_parts();
        let faces = faces.into_iter().map(|[i, j, k]| [i, k, j]).collect();
        TriMesh::new(vertices, faces).expect("a re-wound valid mesh is valid")
    }

    fn identity(mesh: &TriMesh) -> PointMap {
        PointMap::identity(mesh.n_vertices())
    }

    #[test]
    fn identity_map_agrees_everywhere() {
        let pair = bfm_shapes::pose_pair(1000, 1).unwrap();
        for mesh in [&bfm_shapes::icosphere(3), pair.a.mesh()] {
            assert_eq!(orientation_agreement(mesh, mesh, &identity(mesh)), 1.0);
        }
    }

    #[test]
    fn rigid_motion_and_scale_do_not_matter() {
        let mesh = bfm_shapes::pose_pair(1000, 1).unwrap().a.mesh().clone();
        // A quarter turn about z, a scale of 3 and a shift.
        let other = moved(&mesh, |p| {
            Point3::new(1.0 - 3.0 * p.y, 3.0 * p.x, 3.0 * p.z - 2.0)
        });
        assert_eq!(orientation_agreement(&mesh, &other, &identity(&mesh)), 1.0);
    }

    #[test]
    fn mirror_map_disagrees_everywhere() {
        let pair = bfm_shapes::pose_pair(1000, 1).unwrap();
        for mesh in [&bfm_shapes::icosphere(3), pair.a.mesh()] {
            let mirror = mirrored(mesh);
            // The mirrored copy is outward-oriented: its normals are the reflected ones.
            let (n, m) = (mesh.vertex_normals(), mirror.vertex_normals());
            assert!(n
                .iter()
                .zip(&m)
                .all(|(n, m)| (Vector3::new(-n.x, n.y, n.z) - m).norm() < 1e-9));
            assert_eq!(orientation_agreement(mesh, &mirror, &identity(mesh)), 0.0);
        }
    }

    #[test]
    fn ground_truth_between_poses_agrees_and_its_mirror_does_not() {
        // Independently meshed poses: the map is many-to-one in places and not a
        // simplicial map, so the score is near, not at, 1 (and 0).
        let pair = bfm_shapes::pose_pair(1500, 2).unwrap();
        let (a, b) = (pair.a.mesh(), pair.b.mesh());
        let map = &pair.a_to_b;
        let direct = orientation_agreement(a, b, map);
        let flipped = orientation_agreement(a, &mirrored(b), map);
        assert!(direct > 0.95, "{direct}");
        assert!(flipped < 0.05, "{flipped}");
    }

    #[test]
    fn a_half_flipped_map_scores_its_area_fraction() {
        // The sphere onto itself through the mirror x → −x on the half x > 0 only (the
        // icosphere is symmetric under it, so mirror images are vertices).
        let sphere = bfm_shapes::icosphere(4);
        let points = sphere.vertices();
        let map = points.iter().enumerate().map(|(v, p)| {
            if p.x <= 1e-9 {
                return v;
            }
            let q = Point3::new(-p.x, p.y, p.z);
            (0..points.len())
                .min_by(|&i, &j| {
                    (points[i] - q)
                        .norm_squared()
                        .total_cmp(&(points[j] - q).norm_squared())
                })
                .unwrap_or(v)
        });
        let map = PointMap::from_indices(map, points.len()).unwrap();
        let score = orientation_agreement(&sphere, &sphere, &map);
        assert!((score - 0.5).abs() < 0.05, "{score}");
    }

    #[test]
    fn collapsed_and_bad_maps_are_skipped_without_panicking() {
        let sphere = bfm_shapes::icosphere(2);
        let n = sphere.n_vertices();
        let onto_0 = PointMap::new(vec![0; n], n).unwrap();
        assert_eq!(orientation_agreement(&sphere, &sphere, &onto_0), 0.5);
        let empty = PointMap::new(vec![], n).unwrap();
        assert_eq!(orientation_agreement(&sphere, &sphere, &empty), 0.5);
        let outside = PointMap::from_indices(vec![n + 5; n], n + 6).unwrap();
        assert_eq!(orientation_agreement(&sphere, &sphere, &outside), 0.5);
        // Out-of-range corners only drop their own triangles.
        let mut map = identity(&sphere).into_vec();
        map[0] = u32::try_from(n).unwrap();
        let map = PointMap::new(map, n + 1).unwrap();
        assert_eq!(orientation_agreement(&sphere, &sphere, &map), 1.0);
    }
}
