//! End-to-end properties of the rasterizer: coverage, depth order, color transfer, PNG.

use std::io::BufReader;

use bfm_mesh::{Point3, PointMap, TriMesh, Vector3};
use bfm_render::{
    position_colors, render, render_side_by_side, transfer_colors, Camera, ColoredMesh, Image,
    Normals, RenderError, RenderOptions, Rgb, Scene, Shading, Tile, ViewDirection,
};

const WHITE: Rgb = [255; 3];

/// Unlit shading: every pixel shows its interpolated vertex color exactly.
fn unlit() -> Shading {
    Shading {
        normals: Normals::Face,
        ambient: 1.0,
        diffuse: 0.0,
        light: Vector3::z(),
    }
}

/// A `size × size` image of `meshes` under a camera looking along -z that maps world x, y
/// in `[0, size]` onto the pixels (world y up, image rows down).
fn render_pixels(meshes: &[(&TriMesh, &[Rgb])], size: u32, supersampling: u32) -> Image {
    let half = f64::from(size) / 2.0;
    let camera = Camera::new(
        Point3::new(half, half, 0.0),
        &ViewDirection::default(),
        half,
        half,
    )
    .unwrap();
    let scene = Scene {
        width: size,
        height: size,
        background: WHITE,
        shading: unlit(),
        supersampling,
        tiles: vec![Tile {
            x: 0,
            y: 0,
            width: size,
            height: size,
            camera,
            meshes: meshes
                .iter()
                .map(|&(mesh, colors)| ColoredMesh { mesh, colors })
                .collect(),
        }],
    };
    render(&scene).unwrap()
}

fn triangle(p: [[f64; 3]; 3]) -> TriMesh {
    TriMesh::new(
        p.iter().map(|&c| Point3::from(c)).collect(),
        vec![[0, 1, 2]],
    )
    .unwrap()
}

/// Whether `(x, y)` is strictly inside the 2D triangle `p`.
fn inside(p: &[[f64; 3]; 3], x: f64, y: f64) -> bool {
    let e = |a: [f64; 3], b: [f64; 3]| (b[0] - a[0]) * (y - a[1]) - (b[1] - a[1]) * (x - a[0]);
    let w = [e(p[1], p[2]), e(p[2], p[0]), e(p[0], p[1])];
    w.iter().all(|&v| v > 0.0) || w.iter().all(|&v| v < 0.0)
}

const TRI: [[f64; 3]; 3] = [[10.31, 7.13, 0.0], [88.77, 21.94, 0.0], [37.29, 91.42, 0.0]];

fn tri_area() -> f64 {
    let [a, b, c] = TRI;
    0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])).abs()
}

#[test]
fn single_triangle_fills_the_pixels_whose_centres_it_contains() {
    let mesh = triangle(TRI);
    let colors = vec![[0, 0, 0]; 3];
    let image = render_pixels(&[(&mesh, &colors)], 100, 1);
    let mut covered = 0;
    for row in 0..100 {
        for col in 0..100 {
            // Pixel centre in world coordinates (y up).
            let (x, y) = (f64::from(col) + 0.5, 100.0 - (f64::from(row) + 0.5));
            let drawn = image.pixel(col, row) != Some(WHITE);
            assert_eq!(drawn, inside(&TRI, x, y), "pixel ({col}, {row})");
            covered += usize::from(drawn);
        }
    }
    let area = tri_area();
    assert!(
        (covered as f64 - area).abs() < 0.02 * area,
        "{covered} pixels for area {area}"
    );
}

#[test]
fn supersampled_coverage_matches_the_area_closely() {
    let mesh = triangle(TRI);
    let colors = vec![[0, 0, 0]; 3];
    let image = render_pixels(&[(&mesh, &colors)], 100, 4);
    // Black on white: each pixel's darkness is its covered fraction (16 samples).
    let coverage: f64 = image
        .as_bytes()
        .chunks_exact(3)
        .map(|p| 1.0 - f64::from(p[0]) / 255.0)
        .sum();
    let area = tri_area();
    assert!(
        (coverage - area).abs() < 0.002 * area,
        "{coverage} vs {area}"
    );
    // Edge pixels are partly covered: anti-aliasing happened.
    let grays = image
        .as_bytes()
        .chunks_exact(3)
        .filter(|p| p[0] != 0 && p[0] != 255)
        .count();
    assert!(grays > 100, "{grays} partly covered pixels");
}

#[test]
fn vertex_colors_are_interpolated() {
    let mesh = triangle(TRI);
    let colors = vec![[255, 0, 0], [0, 255, 0], [0, 0, 255]];
    let image = render_pixels(&[(&mesh, &colors)], 100, 1);
    // The pixel containing the centroid shows about the mean color.
    let cx = (TRI[0][0] + TRI[1][0] + TRI[2][0]) / 3.0;
    let cy = (TRI[0][1] + TRI[1][1] + TRI[2][1]) / 3.0;
    let p = image.pixel(cx as u32, (100.0 - cy) as u32).unwrap();
    assert!(p.iter().all(|&c| (c as i32 - 85).abs() < 12), "{p:?}");
    // Near corner 0 red dominates.
    let q = image.pixel(13, 100 - 10).unwrap();
    assert!(q[0] > 200 && q[1] < 60 && q[2] < 60, "{q:?}");
}

#[test]
fn z_buffer_keeps_the_nearer_triangle_in_any_order() {
    // Two overlapping triangles in one mesh; the camera looks along -z, so z = 1 is nearer.
    let near: [[f64; 3]; 3] = [[10.0, 10.0, 1.0], [70.0, 10.0, 1.0], [10.0, 70.0, 1.0]];
    let far: [[f64; 3]; 3] = [[30.0, 30.0, 0.0], [90.0, 30.0, 0.0], [30.0, 90.0, 0.0]];
    let vertices: Vec<Point3<f64>> = near.iter().chain(&far).map(|&c| Point3::from(c)).collect();
    let colors = [[200, 0, 0]; 3]
        .into_iter()
        .chain([[0, 0, 200]; 3])
        .collect::<Vec<Rgb>>();
    for faces in [vec![[0, 1, 2], [3, 4, 5]], vec![[3, 4, 5], [0, 1, 2]]] {
        let mesh = TriMesh::new(vertices.clone(), faces).unwrap();
        let image = render_pixels(&[(&mesh, &colors)], 100, 1);
        // (35, 35) lies in both: the near (red) one wins; (50, 50) only in the far one.
        assert_eq!(image.pixel(35, 100 - 35), Some([200, 0, 0]));
        assert_eq!(image.pixel(50, 100 - 50), Some([0, 0, 200]));
        assert_eq!(image.pixel(20, 100 - 20), Some([200, 0, 0]));
    }
}

/// A wavy `n × n` grid over `[0, 1]²`.
fn wavy_grid(n: u32) -> TriMesh {
    let mut vertices = Vec::new();
    for j in 0..n {
        for i in 0..n {
            let (x, y) = (
                f64::from(i) / f64::from(n - 1),
                f64::from(j) / f64::from(n - 1),
            );
            vertices.push(Point3::new(x, y, 0.2 * (6.0 * x).sin() * (4.0 * y).cos()));
        }
    }
    let mut faces = Vec::new();
    for j in 0..n - 1 {
        for i in 0..n - 1 {
            let v = j * n + i;
            faces.push([v, v + 1, v + n + 1]);
            faces.push([v, v + n + 1, v + n]);
        }
    }
    TriMesh::new(vertices, faces).unwrap()
}

#[test]
fn colors_transferred_through_a_permutation_render_identically() {
    let b = wavy_grid(12);
    let n = b.n_vertices();
    // A is B with its vertices renumbered: vertex v of A is vertex perm(v) of B.
    let perm = PointMap::from_indices((0..n).map(|v| (v * 7 + 3) % n), n).unwrap();
    let inverse = perm.inverse().unwrap();
    let a = TriMesh::new(
        perm.iter().map(|bv| b.vertices()[bv]).collect(),
        b.faces()
            .iter()
            .map(|f| f.map(|v| inverse.as_slice()[v as usize]))
            .collect(),
    )
    .unwrap();
    let colors_b = position_colors(&b);
    let colors_a = transfer_colors(&colors_b, &perm).unwrap();
    // Round trip: back through the inverse map gives B's colors.
    assert_eq!(transfer_colors(&colors_a, &inverse).unwrap(), colors_b);
    let options = RenderOptions::default();
    let image_a = render_side_by_side(&[(&a, &colors_a)], 120, 90, &options).unwrap();
    let image_b = render_side_by_side(&[(&b, &colors_b)], 120, 90, &options).unwrap();
    assert_eq!(image_a, image_b);
    assert!(image_a.count_not(WHITE) > 120 * 90 / 4);
}

#[test]
fn png_file_round_trip() {
    let mesh = wavy_grid(10);
    let colors = position_colors(&mesh);
    let options = RenderOptions {
        same_view: false,
        ..RenderOptions::default()
    };
    let image =
        render_side_by_side(&[(&mesh, &colors), (&mesh, &colors)], 50, 40, &options).unwrap();
    let path = std::env::temp_dir().join(format!("bfm-render-test-{}.png", std::process::id()));
    image.write_png(&path).unwrap();

    let file = BufReader::new(std::fs::File::open(&path).unwrap());
    let mut reader = png::Decoder::new(file).read_info().unwrap();
    let mut buffer = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buffer).unwrap();
    std::fs::remove_file(&path).unwrap();
    assert_eq!((info.width, info.height), (100, 40));
    assert_eq!(
        (info.color_type, info.bit_depth),
        (png::ColorType::Rgb, png::BitDepth::Eight)
    );
    assert_eq!(&buffer[..info.buffer_size()], image.as_bytes());
}

#[test]
fn mismatched_colors_and_bad_layouts_are_errors() {
    let mesh = wavy_grid(4);
    let colors = position_colors(&mesh);
    let options = RenderOptions::default();
    let err = render_side_by_side(
        &[(&mesh, &colors), (&mesh, &colors[..15])],
        10,
        10,
        &options,
    )
    .unwrap_err();
    assert!(matches!(
        err,
        RenderError::ColorCount {
            found: 15,
            expected: 16,
            ..
        }
    ));
    assert_eq!(
        err.to_string(),
        "mesh 0 of tile 1 has 15 colors, but the mesh has 16 vertices"
    );
    assert!(render_side_by_side(&[], 10, 10, &options).is_err());
    assert!(render_side_by_side(&[(&mesh, &colors)], 0, 10, &options).is_err());
    assert!(render_side_by_side(&[(&mesh, &colors)], u32::MAX, 10, &options).is_err());
    let bad = RenderOptions {
        supersampling: 0,
        ..options
    };
    assert!(render_side_by_side(&[(&mesh, &colors)], 10, 10, &bad).is_err());
    let camera = Camera::fit(&[&mesh], &ViewDirection::default(), 1.0, 0.0).unwrap();
    let scene = Scene {
        width: 20,
        height: 20,
        background: WHITE,
        shading: Shading::default(),
        supersampling: 1,
        tiles: vec![Tile {
            x: 15,
            y: 0,
            width: 10,
            height: 10,
            camera,
            meshes: vec![ColoredMesh {
                mesh: &mesh,
                colors: &colors,
            }],
        }],
    };
    let err = render(&scene).unwrap_err();
    assert!(
        matches!(err, RenderError::TileOutside { tile: 0, .. }),
        "{err}"
    );
}

#[test]
fn principal_view_sees_a_flat_figure_face_on() {
    // The grid stood up in the xz plane: edge-on from the default view (-z, y up) only
    // after a rotation that puts its thin axis along z.
    let grid = wavy_grid(20);
    let standing = grid
        .with_vertices(
            grid.vertices()
                .iter()
                .map(|p| Point3::new(2.0 * p.x, 0.1 * p.z, p.y))
                .collect(),
        )
        .unwrap();
    let colors = position_colors(&standing);
    let along_y = RenderOptions {
        view: ViewDirection::Along {
            forward: Vector3::z(),
            up: Vector3::y(),
        },
        ..RenderOptions::default()
    };
    let principal = RenderOptions {
        view: ViewDirection::Principal,
        ..RenderOptions::default()
    };
    let edge_on = render_side_by_side(&[(&standing, &colors)], 200, 100, &along_y).unwrap();
    let face_on = render_side_by_side(&[(&standing, &colors)], 200, 100, &principal).unwrap();
    let (edge, face) = (edge_on.count_not(WHITE), face_on.count_not(WHITE));
    // Face-on, the 2 × 1 sheet fills the 2:1 tile up to the 5 % margins.
    assert!(face as f64 > 0.75 * 200.0 * 100.0, "face-on {face}");
    assert!(
        (edge as f64) < 0.3 * face as f64,
        "edge-on {edge}, face-on {face}"
    );
}
