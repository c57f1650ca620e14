//! Assembly times of the four discretizations, and of the point-cloud Laplacian of the
//! vertices alone (release build):
//!
//! ```text
//! cargo run --release -p bfm-laplace --example assembly_timing [-- mesh.off ...]
//! ```
//!
//! Without arguments it times jittered closed meshes of about 16k, 66k and 262k vertices
//! made by midpoint subdivision of an octahedron. With arguments it reads each ASCII OFF
//! triangle mesh (minimal reader: `OFF`, counts, vertices, `3 i j k` faces).

use std::time::Instant;

use bfm_laplace::{
    cotangent_stiffness, intrinsic_delaunay, point_cloud_laplacian, AreaNormalizedCotangent,
    Cotangent, Discretization, IntrinsicDelaunay, Robust, DEFAULT_NEIGHBORS,
};
use bfm_mesh::{Point3, TriMesh, Vector3};
use nalgebra_sparse::CsrMatrix;

fn octahedron() -> TriMesh {
    let v = [
        [1.0, 0.0, 0.0],
        [-1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, -1.0, 0.0],
        [0.0, 0.0, 1.0],
        [0.0, 0.0, -1.0],
    ];
    let f = vec![
        [0, 2, 4],
        [2, 1, 4],
        [1, 3, 4],
        [3, 0, 4],
        [2, 0, 5],
        [1, 2, 5],
        [3, 1, 5],
        [0, 3, 5],
    ];
    TriMesh::new(v.iter().map(|&p| Point3::from(p)).collect(), f).expect("valid octahedron")
}

/// A deterministic pseudo-random number in `[-1, 1)` from an index.
fn hash_uniform(i: u64) -> f64 {
    let mut x = i.wrapping_add(0x9E37_79B9_7F4A_7C15);
    x = (x ^ (x >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    x ^= x >> 31;
    2.0 * ((x >> 11) as f64 / (1u64 << 53) as f64) - 1.0
}

/// The octahedron subdivided `rounds` times, with every vertex moved by up to 30% of the
/// edge length per axis (so many edges are not Delaunay).
fn jittered_sphere(rounds: u32) -> TriMesh {
    let mut m = octahedron();
    for _ in 0..rounds {
        m = m.subdivide_midpoint();
    }
    let h = 0.3 * m.mean_edge_length();
    let v = m
        .vertices()
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let i = 3 * i as u64;
            p + h * Vector3::new(hash_uniform(i), hash_uniform(i + 1), hash_uniform(i + 2))
        })
        .collect();
    m.with_vertices(v).expect("finite jitter")
}

fn read_off(path: &str) -> Result<TriMesh, Box<dyn std::error::Error>> {
    let text = std::fs::read_to_string(path)?;
    let mut tokens = text
        .lines()
        .map(|l| l.split('#').next().unwrap_or(""))
        .flat_map(str::split_whitespace)
        .skip(1); // "OFF"
    let mut next = || tokens.next().ok_or("truncated OFF file");
    let (nv, nf): (usize, usize) = (next()?.parse()?, next()?.parse()?);
    next()?; // edge count
    let mut coords = Vec::with_capacity(nv);
    for _ in 0..nv {
        coords.push([next()?.parse()?, next()?.parse()?, next()?.parse()?]);
    }
    let mut faces = Vec::with_capacity(nf);
    for _ in 0..nf {
        if next()? != "3" {
            return Err("only triangle faces are supported".into());
        }
        faces.push([next()?.parse()?, next()?.parse()?, next()?.parse()?]);
    }
    Ok(TriMesh::from_raw(&coords, &faces)?)
}

/// Best wall time of `repeats` runs, in milliseconds.
fn best_ms(repeats: usize, mut f: impl FnMut()) -> f64 {
    (0..repeats)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64() * 1e3
        })
        .fold(f64::INFINITY, f64::min)
}

/// Number of edges with a negative weight (positive off-diagonal entry).
fn negative_weights(w: &CsrMatrix<f64>) -> usize {
    w.triplet_iter()
        .filter(|&(i, j, v)| i < j && *v > 0.0)
        .count()
}

fn report(label: &str, mesh: &TriMesh) {
    let repeats = if mesh.n_vertices() > 100_000 { 3 } else { 10 };
    let delaunay = intrinsic_delaunay(&mesh.intrinsic()).expect("flips terminate");
    print!(
        "{label:>24}  V={:>7}  F={:>7}  flips={:>6}  negative weights {:>6} -> {:>3}",
        mesh.n_vertices(),
        mesh.n_faces(),
        delaunay.flips,
        negative_weights(&cotangent_stiffness(&mesh.intrinsic())),
        negative_weights(&cotangent_stiffness(&delaunay.mesh)),
    );
    let schemes: [&dyn Discretization; 4] = [
        &Cotangent,
        &AreaNormalizedCotangent::default(),
        &IntrinsicDelaunay::default(),
        &Robust::default(),
    ];
    for s in schemes {
        let ms = best_ms(repeats, || {
            std::hint::black_box(s.assemble(mesh).expect("assembly succeeds"));
        });
        print!("  {}={ms:.2} ms", s.name());
    }
    // The vertices alone, as a point cloud.
    let ms = best_ms(repeats.min(3), || {
        std::hint::black_box(
            point_cloud_laplacian(mesh.vertices(), DEFAULT_NEIGHBORS).expect("assembly succeeds"),
        );
    });
    print!("  point cloud={ms:.2} ms");
    println!();
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let paths: Vec<String> = std::env::args().skip(1).collect();
    if paths.is_empty() {
        for rounds in [6, 7, 8] {
            report(
                &format!("octahedron/{rounds}+jitter"),
                &jittered_sphere(rounds),
            );
        }
    }
    for path in &paths {
        let name = std::path::Path::new(path)
            .file_name()
            .map_or(path.clone(), |n| n.to_string_lossy().into_owned());
        report(&name, &read_off(path)?);
    }
    Ok(())
}
