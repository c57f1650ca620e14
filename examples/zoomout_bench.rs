//! Timing of nearest-neighbour search (kd-tree, blocked brute force and ball tree, by
//! dimension) and of ZoomOut on a benchmark pair, with the start map fitted to the ground
//! truth. The kd-tree is timed up to 30 dimensions, and above 20 000 rows only from 20
//! dimensions (where it is slowest).
//!
//! ```text
//! cargo run --release --example zoomout_bench -- [DATASET_DIR] [A] [B] [K0] [NIT] [ROWS]
//! ```
//! ROWS (comma-separated row counts, `all` for every vertex): only the nearest-neighbour
//! tables, at these sizes.
//! Defaults: ../shared/data/TOSCA_Isometric, cat0, cat1, K0 = 20, NIT = 70 (pyFM's
//! `zoomout_refine(FM, nit=70, step=1)`: 20 → 90 functions). N = A, M = B; the start map
//! is the least-squares fit of the ground-truth template pairs at K0 functions.

use std::path::{Path, PathBuf};
use std::time::Instant;

use bfm_assign::{nearest_rows, NearestNeighbor, PointMapRecovery, Search};
use bfm_fmap::fmap_from_correspondences;
use bfm_fmap::ndarray::{s, Array2, Axis};
use bfm_io::{correspondence, read_mesh, IndexBase, PointMap, TriMesh};
use bfm_laplace::{AreaNormalizedCotangent, Discretization};
use bfm_refine::{Subsample, ZoomOut};
use bfm_spectral::{Basis, Eigensolver, ShiftInvertLanczos, SpectralBasis};

fn load(dir: &Path, name: &str) -> (TriMesh, PointMap) {
    let mesh = read_mesh(dir.join("vtx_5k").join(format!("{name}.off"))).expect("mesh");
    let file =
        std::fs::File::open(dir.join("vtx_5k/corres").join(format!("{name}.vts"))).expect("vts");
    let vts = correspondence::read(file, IndexBase::One, Some(mesh.n_vertices())).expect("vts");
    (mesh, vts)
}

/// Least squares `Φ_N[vts_N] C ≈ Φ_M[vts_M]` at `k` functions.
fn fit(
    basis_m: &SpectralBasis,
    basis_n: &SpectralBasis,
    vts_m: &PointMap,
    vts_n: &PointMap,
    k: usize,
) -> Array2<f64> {
    fmap_from_correspondences(basis_m, basis_n, vts_m, vts_n, k, k).expect("least squares")
}

fn error(mesh_m: &TriMesh, t: &PointMap, vts_m: &PointMap, vts_n: &PointMap) -> f64 {
    let v = mesh_m.vertices();
    let sum: f64 = vts_n
        .iter()
        .zip(vts_m.iter())
        .map(|(i, j)| (v[t.target(i)] - v[j]).norm())
        .sum();
    sum / vts_n.len() as f64 / mesh_m.total_area().sqrt()
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let dir = PathBuf::from(
        args.first()
            .map_or("../shared/data/TOSCA_Isometric", String::as_str),
    );
    let a = args.get(1).map_or("cat0", String::as_str);
    let b = args.get(2).map_or("cat1", String::as_str);
    let k0: usize = args.get(3).map_or(20, |s| s.parse().expect("K0"));
    let nit: usize = args.get(4).map_or(70, |s| s.parse().expect("NIT"));
    let (mesh_n, vts_n) = load(&dir, a);
    let (mesh_m, vts_m) = load(&dir, b);
    let k_final = k0 + nit;
    let t0 = Instant::now();
    let solve = |mesh: &TriMesh| {
        let op = AreaNormalizedCotangent::default()
            .assemble(mesh)
            .expect("operator");
        ShiftInvertLanczos::default()
            .solve(&op, k_final.max(100))
            .expect("basis")
    };
    let (basis_n, basis_m) = (solve(&mesh_n), solve(&mesh_m));
    println!(
        "{a} ({} vertices) → {b} ({} vertices): bases of {} functions in {:.2} s",
        mesh_n.n_vertices(),
        mesh_m.n_vertices(),
        basis_m.k(),
        t0.elapsed().as_secs_f64()
    );
    println!("threads: {}", rayon_threads());

    let all = mesh_n.n_vertices().min(mesh_m.n_vertices());
    if let Some(sizes) = args.get(5) {
        for rows in sizes.split(',') {
            let rows = if rows == "all" {
                all
            } else {
                rows.parse().expect("ROWS")
            };
            nn_table(&basis_m, &basis_n, &vts_m, &vts_n, rows.min(all));
        }
        return;
    }
    for rows in [all, 2000, 1000, 500] {
        nn_table(&basis_m, &basis_n, &vts_m, &vts_n, rows);
    }

    let c0 = fit(&basis_m, &basis_n, &vts_m, &vts_n, k0);
    let nn = NearestNeighbor::default();
    let start = nn
        .recover(
            basis_m.eigenvectors().slice_move(s![.., ..k0]),
            basis_n.eigenvectors().slice_move(s![.., ..k0]),
            c0.view(),
        )
        .expect("nn");
    println!(
        "\nstart map (nn at k = {k0}): mean Euclidean error / sqrt(area) {:.4}",
        error(&mesh_m, &start, &vts_m, &vts_n)
    );
    let zoom = ZoomOut {
        k_final,
        step: 1,
        subsample: None,
    };
    let run = |label: &str, zoom: &ZoomOut, recovery: &dyn PointMapRecovery| {
        let t = Instant::now();
        let r = zoom
            .refine(&basis_m, &basis_n, c0.view(), recovery)
            .expect("zoomout");
        println!(
            "{label}: {} iterations {k0} → {k_final} in {:.3} s, error {:.4}",
            r.iterations,
            t.elapsed().as_secs_f64(),
            error(&mesh_m, &r.t, &vts_m, &vts_n)
        );
    };
    run("zoomout nn (auto search)", &zoom, &nn);
    run(
        "zoomout nn (brute force)",
        &zoom,
        &NearestNeighbor {
            search: Search::BruteForce,
        },
    );
    for count in [1000, 1500, 2000, 2500] {
        let t = Instant::now();
        let sample = Subsample::euclidean_farthest_point(&mesh_m, &mesh_n, count);
        let sampling = t.elapsed().as_secs_f64();
        run(
            &format!("zoomout nn on {count} Euclidean fps samples ({sampling:.3} s sampling)"),
            &ZoomOut {
                subsample: Some(sample),
                ..zoom.clone()
            },
            &nn,
        );
    }
}

/// Nearest-neighbour timings by dimension, `rows` queries (evenly spread rows of N) into
/// `rows` points (evenly spread rows of M).
fn nn_table(
    basis_m: &SpectralBasis,
    basis_n: &SpectralBasis,
    vts_m: &PointMap,
    vts_n: &PointMap,
    rows: usize,
) {
    let spread = |n: usize| -> Vec<usize> { (0..rows).map(|i| i * n / rows).collect() };
    let (rows_m, rows_n) = (spread(basis_m.n()), spread(basis_n.n()));
    println!("\nnearest neighbour, {rows} queries into {rows} points (ms, best of 3):");
    println!(
        "{:>5} {:>10} {:>12} {:>10}",
        "dim", "kd-tree", "brute force", "ball tree"
    );
    for d in [5, 10, 15, 20, 25, 30, 40, 50, 60, 80, 100] {
        if rows > 20_000 && d < 20 {
            continue;
        }
        let c = fit(basis_m, basis_n, vts_m, vts_n, d);
        let targets = basis_m
            .eigenvectors()
            .slice_move(s![.., ..d])
            .select(Axis(0), &rows_m);
        let queries = basis_n
            .eigenvectors()
            .slice_move(s![.., ..d])
            .select(Axis(0), &rows_n)
            .dot(&c);
        let time = |search: Search| {
            (0..3)
                .map(|_| {
                    let t = Instant::now();
                    std::hint::black_box(nearest_rows(targets.view(), queries.view(), search));
                    t.elapsed().as_secs_f64() * 1e3
                })
                .fold(f64::INFINITY, f64::min)
        };
        let kd = if d <= 30 {
            format!("{:.1}", time(Search::KdTree))
        } else {
            "—".into()
        };
        println!(
            "{d:>5} {kd:>10} {:>12.1} {:>10.1}",
            time(Search::BruteForce),
            time(Search::BallTree)
        );
    }
}

fn rayon_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}
