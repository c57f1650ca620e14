//! Times `TriMesh::report` and `subdivide_loop` on a large generated torus.
//!
//! ```text
//! cargo run --release -p bfm-mesh --example report_bench [n_quads_around] [n_quads_across] [off_path]
//! ```
//! Defaults give a 600 × 500 torus: 300,000 vertices, 600,000 faces. If `off_path` is given,
//! the mesh is also written there as OFF (to time other tools on the same input).

use std::f64::consts::TAU;
use std::io::Write;
use std::time::Instant;

use bfm_mesh::{Point3, TriMesh};

fn torus(n: usize, m: usize) -> TriMesh {
    let idx = |i: usize, j: usize| ((j % m) * n + i % n) as u32;
    let mut vertices = Vec::with_capacity(n * m);
    for j in 0..m {
        for i in 0..n {
            let (u, w) = (TAU * i as f64 / n as f64, TAU * j as f64 / m as f64);
            let r = 2.0 + w.cos();
            vertices.push(Point3::new(r * u.cos(), r * u.sin(), w.sin()));
        }
    }
    let mut faces = Vec::with_capacity(2 * n * m);
    for j in 0..m {
        for i in 0..n {
            let (a, b, c, d) = (idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1));
            faces.push([a, b, c]);
            faces.push([a, c, d]);
        }
    }
    TriMesh::new(vertices, faces).expect("a torus grid is valid")
}

/// Best of `runs` wall-clock times of `f`, in milliseconds, and its last result.
fn best_of<T>(runs: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut best = f64::INFINITY;
    let mut out = None;
    for _ in 0..runs {
        let t = Instant::now();
        let r = f();
        best = best.min(t.elapsed().as_secs_f64() * 1e3);
        out = Some(r);
    }
    (best, out.expect("runs > 0"))
}

fn write_off(mesh: &TriMesh, path: &str) -> std::io::Result<()> {
    let mut w = std::io::BufWriter::new(std::fs::File::create(path)?);
    writeln!(w, "OFF\n{} {} 0", mesh.n_vertices(), mesh.n_faces())?;
    for p in mesh.vertices() {
        writeln!(w, "{} {} {}", p.x, p.y, p.z)?;
    }
    for [a, b, c] in mesh.faces() {
        writeln!(w, "3 {a} {b} {c}")?;
    }
    w.flush()
}

fn main() -> std::io::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let arg =
        |k: usize, default: usize| args.get(k).and_then(|s| s.parse().ok()).unwrap_or(default);
    let mesh = torus(arg(1, 600), arg(2, 500));
    if let Some(path) = args.get(3) {
        write_off(&mesh, path)?;
    }
    println!(
        "torus: {} vertices, {} faces",
        mesh.n_vertices(),
        mesh.n_faces()
    );
    let (t_edges, edges) = best_of(5, || mesh.edges());
    println!("edges ({}):            {t_edges:8.1} ms", edges.len());
    let (t_report, report) = best_of(5, || mesh.report());
    println!("report:                {t_report:8.1} ms");
    println!("{report}");
    let (t_loop, fine) = best_of(3, || mesh.subdivide_loop());
    println!(
        "subdivide_loop ({} vertices): {t_loop:8.1} ms",
        fine.n_vertices()
    );
    Ok(())
}
