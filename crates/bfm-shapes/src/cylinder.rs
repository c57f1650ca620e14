//! The circular cylinder, open (a tube with two boundary loops) or capped (closed).

use std::f64::consts::TAU;

use bfm_mesh::{Point3, TriMesh};

use crate::error::{at_least, positive, ShapeError};
use crate::torus::quad_strip_faces;

/// Cylinder of `radius` around the z axis from `z = −height/2` to `z = height/2`, with
/// `n_around ≥ 3` vertices per ring and `n_height ≥ 1` bands of quads (each split into two
/// triangles), oriented outward.
///
/// Open (`capped = false`): a tube with two boundary loops (Euler characteristic 0). Capped:
/// each end is closed by a fan around a centre vertex, giving a closed genus-0 surface.
/// The smooth areas are `2π·r·h` (side) and `π·r²` per cap.
pub fn cylinder(
    radius: f64,
    height: f64,
    n_around: usize,
    n_height: usize,
    capped: bool,
) -> Result<TriMesh, ShapeError> {
    let r = positive("radius", radius)?;
    let h = positive("height", height)?;
    let n_u = at_least("n_around", n_around, 3)?;
    let n_v = at_least("n_height", n_height, 1)? + 1;
    let mut vertices = Vec::with_capacity(n_u * n_v + 2);
    for j in 0..n_v {
        let z = h * (j as f64 / (n_v - 1) as f64 - 0.5);
        for i in 0..n_u {
            let u = TAU * i as f64 / n_u as f64;
            vertices.push(Point3::new(r * u.cos(), r * u.sin(), z));
        }
    }
    let index = |i: usize, j: usize| (i + j * n_u) as u32;
    let mut faces = quad_strip_faces(n_u, n_v, false, index);
    if capped {
        let bottom = vertices.len() as u32;
        vertices.push(Point3::new(0.0, 0.0, -0.5 * h));
        vertices.push(Point3::new(0.0, 0.0, 0.5 * h));
        for i in 0..n_u {
            let i1 = (i + 1) % n_u;
            faces.push([bottom, index(i1, 0), index(i, 0)]);
            faces.push([bottom + 1, index(i, n_v - 1), index(i1, n_v - 1)]);
        }
    }
    Ok(TriMesh::new(vertices, faces)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// Area of the inscribed polygonal cylinder: side `n·2r·sin(π/n)·h`, cap `n/2·r²·sin(2π/n)`.
    fn polygonal_area(r: f64, h: f64, n: usize, capped: bool) -> f64 {
        let n = n as f64;
        let side = n * 2.0 * r * (PI / n).sin() * h;
        let caps = if capped {
            n * r * r * (TAU / n).sin()
        } else {
            0.0
        };
        side + caps
    }

    #[test]
    fn areas_match_analytic_values() {
        for capped in [false, true] {
            let (r, h) = (0.7, 2.5);
            let m = cylinder(r, h, 256, 10, capped).unwrap();
            let poly = polygonal_area(r, h, 256, capped);
            assert!((m.total_area() - poly).abs() < 1e-10 * poly);
            let smooth = TAU * r * h + if capped { 2.0 * PI * r * r } else { 0.0 };
            assert!((m.total_area() - smooth).abs() / smooth < 1e-4);
        }
    }

    #[test]
    fn topology_and_orientation() {
        let open = cylinder(1.0, 1.0, 12, 5, false).unwrap().report();
        assert_eq!(open.euler_characteristic, 0);
        assert_eq!(open.n_boundary_edges, 24);
        assert_eq!(open.boundary_loops.len(), 2);
        assert_eq!(open.n_components, 1);
        assert!(open.is_manifold() && open.is_consistently_oriented());
        let capped = cylinder(1.0, 1.0, 12, 5, true).unwrap();
        let closed = capped.report();
        assert_eq!(closed.euler_characteristic, 2);
        assert!(closed.is_closed_manifold() && closed.is_consistently_oriented());
        assert_eq!(closed.genus, Some(0));
        // outward: every face normal points away from the axis or along ±z at the caps
        for (f, n) in capped.face_normals().iter().enumerate() {
            let c = capped
                .face_points(f)
                .iter()
                .fold(bfm_mesh::Vector3::zeros(), |s, p| s + p.coords / 3.0);
            let out = if n.z.abs() > 0.5 {
                bfm_mesh::Vector3::new(0.0, 0.0, c.z)
            } else {
                bfm_mesh::Vector3::new(c.x, c.y, 0.0)
            };
            assert!(n.dot(&out) > 0.0, "face {f} points inward");
        }
    }

    #[test]
    fn rejects_bad_parameters() {
        assert!(cylinder(0.0, 1.0, 8, 1, true).is_err());
        assert!(cylinder(1.0, f64::INFINITY, 8, 1, true).is_err());
        assert!(cylinder(1.0, 1.0, 2, 1, true).is_err());
        assert!(cylinder(1.0, 1.0, 8, 0, false).is_err());
    }
}
