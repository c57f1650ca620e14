//! The icosphere (a subdivided icosahedron projected onto the unit sphere) and the
//! Fibonacci lattice of points on the unit sphere.

use bfm_mesh::{Point3, TriMesh};

/// `n` quasi-uniform points on the unit sphere, the Fibonacci lattice: point `i` at height
/// `z = 1 − (2i + 1)/n` and longitude `i · π(3 − √5)` (the golden angle), so that every
/// point stands for the same area `4π/n`. A point cloud with known geometry (great-circle
/// distances, spherical harmonics); `n = 0` gives no points.
///
/// ```
/// let points = bfm_shapes::fibonacci_sphere(100);
/// assert_eq!(points.len(), 100);
/// assert!(points.iter().all(|p| (p.coords.norm() - 1.0).abs() < 1e-12));
/// ```
pub fn fibonacci_sphere(n: usize) -> Vec<Point3<f64>> {
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    (0..n)
        .map(|i| {
            let z = 1.0 - (2.0 * i as f64 + 1.0) / n as f64;
            let r = (1.0 - z * z).sqrt();
            let t = golden * i as f64;
            Point3::new(r * t.cos(), r * t.sin(), z)
        })
        .collect()
}

/// Unit icosphere after `subdivisions` rounds of midpoint subdivision with projection.
///
/// Vertex count is `10·4^s + 2`: 642 for 3, 2562 for 4, 10242 for 5, 40962 for 6.
/// Faces are oriented outward.
pub fn icosphere(subdivisions: u32) -> TriMesh {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let raw = [
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ];
    let faces = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    let project = |m: &TriMesh| {
        m.with_vertices(
            m.vertices()
                .iter()
                .map(|p| Point3::from(p.coords.normalize()))
                .collect(),
        )
        .expect("projected points are finite")
    };
    let vertices = raw.iter().map(|c| Point3::from(*c)).collect();
    let mut mesh = project(&TriMesh::new(vertices, faces).expect("icosahedron is valid"));
    for _ in 0..subdivisions {
        mesh = project(&mesh.subdivide_midpoint());
    }
    mesh
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_area_and_orientation() {
        let m = icosphere(3);
        assert_eq!(m.n_vertices(), 642);
        assert_eq!(m.n_faces(), 1280);
        let area = m.total_area();
        assert!((area - 4.0 * std::f64::consts::PI).abs() / area < 0.01);
        for (f, n) in m.face_normals().iter().enumerate() {
            let c = m.face_points(f)[0].coords;
            assert!(n.dot(&c) > 0.0, "face {f} points inward");
        }
    }
}
