//! The ring torus as a regular quad grid in its two angles.

use std::f64::consts::TAU;

use bfm_mesh::{Point3, TriMesh};

use crate::error::{at_least, positive, ShapeError};

/// Faces of a `n_u × n_v` grid of quads, each split into two triangles, with vertex
/// `(i, j)` at index `index(i, j)`; the grid is periodic in `u` (and in `v` if `wrap_v`),
/// and `(i, j) → (i+1, j) → (i+1, j+1)` is counter-clockwise seen from outside.
pub(crate) fn quad_strip_faces(
    n_u: usize,
    n_v: usize,
    wrap_v: bool,
    index: impl Fn(usize, usize) -> u32,
) -> Vec<[u32; 3]> {
    let rows = if wrap_v { n_v } else { n_v - 1 };
    let mut faces = Vec::with_capacity(2 * n_u * rows);
    for j in 0..rows {
        for i in 0..n_u {
            let (i1, j1) = ((i + 1) % n_u, (j + 1) % n_v);
            let (a, b, c, d) = (index(i, j), index(i1, j), index(i1, j1), index(i, j1));
            faces.push([a, b, c]);
            faces.push([a, c, d]);
        }
    }
    faces
}

/// Ring torus around the z axis: tube of radius `minor_radius` whose centre circle has
/// radius `major_radius` (`0 < minor < major`), sampled at `n_major` angles around the
/// z axis and `n_minor` around the tube (both at least 3). Genus 1, outward oriented.
///
/// The smooth torus has area `4π²·R·r`.
pub fn torus(
    major_radius: f64,
    minor_radius: f64,
    n_major: usize,
    n_minor: usize,
) -> Result<TriMesh, ShapeError> {
    let big = positive("major_radius", major_radius)?;
    let small = positive("minor_radius", minor_radius)?;
    if small >= big {
        return Err(ShapeError::InvalidParameter {
            name: "minor_radius",
            value: small,
            reason: format!("must be smaller than major_radius = {big}"),
        });
    }
    let n_u = at_least("n_major", n_major, 3)?;
    let n_v = at_least("n_minor", n_minor, 3)?;
    let mut vertices = Vec::with_capacity(n_u * n_v);
    for j in 0..n_v {
        let v = TAU * j as f64 / n_v as f64;
        for i in 0..n_u {
            let u = TAU * i as f64 / n_u as f64;
            let rho = big + small * v.cos();
            vertices.push(Point3::new(rho * u.cos(), rho * u.sin(), small * v.sin()));
        }
    }
    let faces = quad_strip_faces(n_u, n_v, true, |i, j| (i + j * n_u) as u32);
    Ok(TriMesh::new(vertices, faces)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn area_topology_orientation() {
        let (big, small) = (2.0, 0.5);
        let m = torus(big, small, 128, 64).unwrap();
        let exact = 4.0 * PI * PI * big * small;
        assert!((m.total_area() - exact).abs() / exact < 1e-3);
        let t = m.report();
        assert_eq!(t.euler_characteristic, 0);
        assert!(t.is_closed_manifold() && t.is_consistently_oriented());
        assert_eq!(t.genus, Some(1));
        // outward: normal points away from the tube's centre circle
        for (f, n) in m.face_normals().iter().enumerate() {
            let c = m
                .face_points(f)
                .iter()
                .fold(Point3::origin(), |s, p| s + p.coords / 3.0);
            let rim = c.coords.xy().normalize() * big;
            let out = c.coords - bfm_mesh::Vector3::new(rim.x, rim.y, 0.0);
            assert!(n.dot(&out) > 0.0, "face {f} points inward");
        }
    }

    #[test]
    fn rejects_bad_parameters() {
        assert!(torus(1.0, 1.0, 8, 8).is_err());
        assert!(torus(1.0, -0.1, 8, 8).is_err());
        assert!(torus(1.0, f64::NAN, 8, 8).is_err());
        assert!(torus(1.0, 0.5, 2, 8).is_err());
    }
}
