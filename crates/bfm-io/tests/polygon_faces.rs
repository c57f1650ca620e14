//! Polygon faces are triangulated so that the triangles cover the polygon exactly once,
//! with its orientation, in every mesh format.

use bfm_io::{parse_mesh, IoErrorKind, TriMesh};
use bfm_mesh::Vector3;
use proptest::prelude::*;

/// An L-shaped hexagon of area 3 (a 2 × 2 square without its top right quarter),
/// counter-clockwise seen from +z, starting next to its reflex corner so that a fan
/// from the first corner overlaps itself (and would cover an area of 4).
const L_SHAPE: [[f64; 2]; 6] = [
    [2.0, 0.0],
    [2.0, 1.0],
    [1.0, 1.0],
    [1.0, 2.0],
    [0.0, 2.0],
    [0.0, 0.0],
];

/// The polygon `points` (at z = 0) as one face, in the format of `name`'s extension.
fn polygon_file(name: &str, points: &[[f64; 2]]) -> TriMesh {
    let n = points.len();
    let corners: Vec<String> = (0..n).map(|i| i.to_string()).collect();
    let text = if name.ends_with(".obj") {
        let mut t: String = points
            .iter()
            .map(|[x, y]| format!("v {x} {y} 0\n"))
            .collect();
        let one_based: Vec<String> = (1..=n).map(|i| i.to_string()).collect();
        t += &format!("f {}\n", one_based.join(" "));
        t
    } else {
        let mut t = if name.ends_with(".ply") {
            format!(
                "ply\nformat ascii 1.0\nelement vertex {n}\nproperty double x\n\
                 property double y\nproperty double z\nelement face 1\n\
                 property list uchar uint vertex_indices\nend_header\n"
            )
        } else {
            format!("OFF\n{n} 1 0\n")
        };
        t.extend(points.iter().map(|[x, y]| format!("{x} {y} 0\n")));
        t += &format!("{n} {}\n", corners.join(" "));
        t
    };
    parse_mesh(name, text.as_bytes()).unwrap_or_else(|e| panic!("{e}"))
}

/// Every triangle's normal, scaled by twice its area.
fn normals(mesh: &TriMesh) -> Vec<Vector3<f64>> {
    let p = mesh.vertices();
    mesh.faces()
        .iter()
        .map(|&[a, b, c]| {
            let [a, b, c] = [a, b, c].map(|i| p[i as usize].coords);
            (b - a).cross(&(c - a))
        })
        .collect()
}

#[test]
fn l_shaped_hexagon_has_area_three_in_every_format() {
    for name in ["l.off", "l.obj", "l.ply"] {
        let mesh = polygon_file(name, &L_SHAPE);
        assert_eq!(mesh.n_faces(), 4, "{name}");
        assert!(
            (mesh.total_area() - 3.0).abs() < 1e-12,
            "{name}: {}",
            mesh.total_area()
        );
        for n in normals(&mesh) {
            assert!(n.z > 0.0, "{name}: {n}");
        }
    }
}

#[test]
fn star_shaped_polygon_keeps_its_area_and_orientation() {
    let (outer, inner) = (2.0, 0.5);
    let star: Vec<[f64; 2]> = (0..14)
        .map(|i| {
            let r = if i % 2 == 0 { outer } else { inner };
            let a = f64::from(i) * std::f64::consts::PI / 7.0;
            [r * a.cos(), r * a.sin()]
        })
        .collect();
    let area = 14.0 * 0.5 * outer * inner * (std::f64::consts::PI / 7.0).sin();
    let mesh = polygon_file("star.off", &star);
    assert_eq!(mesh.n_faces(), 12);
    assert!((mesh.total_area() - area).abs() < 1e-12);
    assert!(normals(&mesh).iter().all(|n| n.z > 0.0));
    // The same star clockwise: every triangle turns the other way.
    let clockwise: Vec<[f64; 2]> = star.iter().rev().copied().collect();
    let mesh = polygon_file("star.obj", &clockwise);
    assert!((mesh.total_area() - area).abs() < 1e-12);
    assert!(normals(&mesh).iter().all(|n| n.z < 0.0));
}

#[test]
fn convex_polygons_are_fans_from_the_first_corner() {
    let quad = [[0.0, 0.0], [1.0, 0.0], [1.2, 1.0], [0.0, 0.8]];
    for name in ["q.off", "q.obj", "q.ply"] {
        let mesh = polygon_file(name, &quad);
        assert_eq!(mesh.faces(), &[[0, 1, 2], [0, 2, 3]], "{name}");
    }
    let pentagon: Vec<[f64; 2]> = (0..5)
        .map(|i| {
            let a = f64::from(i) * 0.4 * std::f64::consts::PI;
            [a.cos(), a.sin()]
        })
        .collect();
    let mesh = polygon_file("p.off", &pentagon);
    assert_eq!(mesh.faces(), &[[0, 1, 2], [0, 2, 3], [0, 3, 4]]);
}

#[test]
fn collinear_polygons_become_zero_area_triangles() {
    let line = [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [3.0, 0.0]];
    let mesh = polygon_file("line.off", &line);
    assert_eq!(mesh.faces(), &[[0, 1, 2], [0, 2, 3]]);
    assert_eq!(mesh.total_area(), 0.0);
}

#[test]
fn self_intersecting_polygons_are_refused_with_file_and_face() {
    let text = "OFF\n5 2 0\n0 0 0\n3 2 0\n3 0 0\n0 1 0\n9 9 9\n3 0 1 4\n4 0 1 2 3\n";
    let err = parse_mesh("bowtie.off", text.as_bytes()).unwrap_err();
    assert!(matches!(
        err.kind,
        IoErrorKind::BadPolygon {
            face: 1,
            corners: 4,
            ..
        }
    ));
    assert_eq!(
        err.to_string(),
        "bowtie.off:9: face 1 (4 corners) cannot be triangulated: it crosses or touches itself"
    );
    let symmetric = "v 0 0 0\nv 1 1 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 4\n";
    let err = parse_mesh("bowtie.obj", symmetric.as_bytes()).unwrap_err();
    assert_eq!(
        err.to_string(),
        "bowtie.obj:5: face 0 (4 corners) cannot be triangulated: it crosses itself (its \
         signed area is zero)"
    );
}

/// A random polygon that is star-shaped around the origin (so simple, and often
/// concave): corners at increasing angles, no gap wider than 0.8 π (the steps differ by
/// at most a factor 2 and there are at least 4), at random radii.
fn star_shaped() -> impl Strategy<Value = Vec<[f64; 2]>> {
    prop::collection::vec((0.5..1.0f64, 0.2..2.0f64), 4..40).prop_map(|steps| {
        let total: f64 = steps.iter().map(|(s, _)| s).sum();
        let mut angle = 0.0;
        steps
            .iter()
            .map(|&(step, r)| {
                angle += step / total * std::f64::consts::TAU;
                [r * angle.cos(), r * angle.sin()]
            })
            .collect()
    })
}

/// Twice the signed area of a planar polygon (shoelace formula).
fn shoelace(points: &[[f64; 2]]) -> f64 {
    let n = points.len();
    (0..n)
        .map(|i| {
            let ([x0, y0], [x1, y1]) = (points[i], points[(i + 1) % n]);
            x0 * y1 - x1 * y0
        })
        .sum()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Tilted into any plane and written in either direction, a simple polygon becomes
    /// `n - 2` triangles that cover its area once and all face the polygon's way.
    #[test]
    fn simple_polygons_are_covered_once(
        polygon in star_shaped(),
        clockwise in any::<bool>(),
        (yaw, pitch) in (0.0..6.3f64, -1.5..1.5f64),
    ) {
        let mut polygon = polygon;
        if clockwise {
            polygon.reverse();
        }
        let area = shoelace(&polygon) / 2.0;
        let n = polygon.len();
        // The plane's axes: u horizontal, v tilted by `pitch`; its normal u × v.
        let u = Vector3::new(yaw.cos(), yaw.sin(), 0.0);
        let v = Vector3::new(-yaw.sin() * pitch.cos(), yaw.cos() * pitch.cos(), pitch.sin());
        let normal = u.cross(&v);
        let mut text = format!("OFF\n{n} 1 0\n");
        for [x, y] in &polygon {
            let p = u * *x + v * *y + Vector3::new(10.0, -3.0, 0.5);
            text += &format!("{} {} {}\n", p.x, p.y, p.z);
        }
        text += &format!("{n}");
        for i in 0..n {
            text += &format!(" {i}");
        }
        let mesh = parse_mesh("p.off", text.as_bytes()).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert_eq!(mesh.n_faces(), n - 2);
        prop_assert!((mesh.total_area() - area.abs()).abs() < 1e-9 * area.abs().max(1.0));
        for t in normals(&mesh) {
            prop_assert!(t.dot(&normal) * area.signum() > -1e-9, "{} against {}", t, normal);
        }
    }
}
