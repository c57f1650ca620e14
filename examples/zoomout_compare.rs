//! Rust half of `bench/zoomout_compare.sh`: bfm's ZoomOut from a ground-truth-fitted start,
//! with the start and the bases written out so that pyFM refines the very same start in the
//! very same basis.
//!
//! ```text
//! cargo run --release --example zoomout_compare -- DATASET_DIR A B OUT_DIR [K0] [K_FINAL] [SAMPLES]
//! ```
//! Defaults: K0 = 30, K_FINAL = 100 (pyFM's `zoomout_refine(nit=70, step=1)`), SAMPLES =
//! 1000 (the pipeline's `refine.samples`). Both shapes get the pipeline's basis (ANCWS,
//! `ShiftInvertLanczos::default()`, K_FINAL eigenpairs of the mesh as read). The start `C`
//! (K0 × K0, coefficients on B to coefficients on A, pyFM's `FM_12` with mesh1 = B,
//! mesh2 = A) is the least-squares fit of the ground-truth template pairs.
//!
//! Writes `OUT_DIR/A_B/{phi_a,phi_b,mass_a,c0,samples_a,samples_b}.npy` (samples: the
//! pipeline's Euclidean farthest points, as a column of vertex indices) and the maps A → B
//! (0-based) `OUT_DIR/maps/{start,bfm-zoomout,bfm-zoomout-full}/A_B.map`; prints one JSON
//! line with the seconds of each refinement. `bfm-zoomout` is the pipeline's refinement
//! (`bfm-pipeline`'s `pointmap::refine` with the default options: Euclidean farthest-point
//! sampling of SAMPLES vertices per shape, nearest-neighbour steps, final point map on all
//! vertices), timed from the sampling to the final point map; `bfm-zoomout-full` is the
//! same without sampling (pyFM's default). With `ZOOMOUT_REPEAT=R` each refinement runs R
//! times and the fastest time is printed.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use bfm_assign::{NearestNeighbor, PointMapRecovery};
use bfm_fmap::fmap_from_correspondences;
use bfm_fmap::ndarray::{s, Array2};
use bfm_io::{read_mesh, read_vts, write_map, write_npy, DenseMatrix, NpyDtype, PointMap, TriMesh};
use bfm_laplace::{AreaNormalizedCotangent, Discretization, Mass};
use bfm_pipeline::MatchOptions;
use bfm_refine::{Subsample, ZoomOut};
use bfm_spectral::{Basis, Eigensolver, ShiftInvertLanczos, SpectralBasis};

type Failure = Box<dyn std::error::Error>;

struct Shape {
    mesh: TriMesh,
    vts: PointMap,
    basis: SpectralBasis,
}

fn load(dir: &Path, name: &str, k: usize) -> Result<Shape, Failure> {
    let mesh_path = dir.join("vtx_5k").join(format!("{name}.off"));
    let mesh = read_mesh(&mesh_path)?;
    let vts_path = dir.join("vtx_5k/corres").join(format!("{name}.vts"));
    let vts = read_vts(&vts_path, Some(mesh.n_vertices()))?;
    let op = AreaNormalizedCotangent::default().assemble(&mesh)?;
    let basis = ShiftInvertLanczos::default().solve(&op, k)?;
    Ok(Shape { vts, mesh, basis })
}

fn npy(path: PathBuf, rows: usize, cols: usize, data: Vec<f64>) -> Result<(), Failure> {
    write_npy(
        path,
        &DenseMatrix::from_row_major(rows, cols, data)?,
        NpyDtype::F64,
    )?;
    Ok(())
}

fn matrix(path: PathBuf, m: &Array2<f64>) -> Result<(), Failure> {
    npy(path, m.nrows(), m.ncols(), m.iter().copied().collect())
}

fn column(path: PathBuf, values: impl IntoIterator<Item = f64>) -> Result<(), Failure> {
    let data: Vec<f64> = values.into_iter().collect();
    npy(path, data.len(), 1, data)
}

fn save_map(out: &Path, method: &str, pair: &str, map: &PointMap) -> Result<(), Failure> {
    let dir = out.join("maps").join(method);
    std::fs::create_dir_all(&dir)?;
    write_map(dir.join(format!("{pair}.map")), map)?;
    Ok(())
}

/// Runs `f` `repeat` times (at least once); the fastest wall time and the last result.
fn fastest<T>(repeat: usize, f: impl Fn() -> Result<T, Failure>) -> Result<(f64, T), Failure> {
    let t = Instant::now();
    let mut result = f()?;
    let mut best = t.elapsed().as_secs_f64();
    for _ in 1..repeat {
        let t = Instant::now();
        result = f()?;
        best = best.min(t.elapsed().as_secs_f64());
    }
    Ok((best, result))
}

fn run(args: &[String]) -> Result<(), Failure> {
    let [dataset, a, b, out, rest @ ..] = args else {
        return Err(
            "usage: zoomout_compare DATASET_DIR A B OUT_DIR [K0] [K_FINAL] [SAMPLES]".into(),
        );
    };
    let number = |i: usize, default: usize| -> Result<usize, Failure> {
        rest.get(i).map_or(Ok(default), |s| {
            s.parse().map_err(|e| format!("argument {s:?}: {e}").into())
        })
    };
    let default_samples = MatchOptions::default().refine.samples.unwrap_or(1000);
    let (k0, k_final, samples) = (number(0, 30)?, number(1, 100)?, number(2, default_samples)?);
    let (dataset, out) = (Path::new(dataset), Path::new(out));
    let pair = format!("{a}_{b}");
    let t = Instant::now();
    let (shape_a, shape_b) = (load(dataset, a, k_final)?, load(dataset, b, k_final)?);
    let bases_seconds = t.elapsed().as_secs_f64();

    // Pipeline convention: M = B, N = A; C maps coefficients on B to coefficients on A.
    let (basis_m, basis_n) = (&shape_b.basis, &shape_a.basis);
    let c0 = fmap_from_correspondences(basis_m, basis_n, &shape_b.vts, &shape_a.vts, k0, k0)?;
    let nn = NearestNeighbor::default();
    let start = nn.recover(
        basis_m.eigenvectors().slice_move(s![.., ..k0]),
        basis_n.eigenvectors().slice_move(s![.., ..k0]),
        c0.view(),
    )?;
    save_map(out, "start", &pair, &start)?;

    // Each refinement runs `repeat` times (ZOOMOUT_REPEAT, default 1); the fastest counts.
    let repeat: usize = match std::env::var("ZOOMOUT_REPEAT") {
        Ok(v) => v
            .parse()
            .map_err(|e| format!("ZOOMOUT_REPEAT={v:?}: {e}"))?,
        Err(_) => 1,
    };
    let zoom = |subsample: Option<Subsample>| ZoomOut {
        k_final,
        // pyFM's schedule, zoomout_refine(nit=70, step=1), not the pipeline's default.
        step: 1,
        subsample,
    };
    let (sampled_seconds, (sample, sampled)) = fastest(repeat, || {
        let sample = Subsample::euclidean_farthest_point(&shape_b.mesh, &shape_a.mesh, samples);
        let r = zoom(Some(sample.clone())).refine(basis_m, basis_n, c0.view(), &nn)?;
        Ok((sample, r))
    })?;
    save_map(out, "bfm-zoomout", &pair, &sampled.t)?;
    let (full_seconds, full) = fastest(repeat, || {
        Ok(zoom(None).refine(basis_m, basis_n, c0.view(), &nn)?)
    })?;
    save_map(out, "bfm-zoomout-full", &pair, &full.t)?;

    let dir = out.join(&pair);
    std::fs::create_dir_all(&dir)?;
    matrix(
        dir.join("phi_a.npy"),
        &shape_a.basis.eigenvectors().to_owned(),
    )?;
    matrix(
        dir.join("phi_b.npy"),
        &shape_b.basis.eigenvectors().to_owned(),
    )?;
    let Mass::Diagonal(mass_a) = shape_a.basis.mass() else {
        return Err("ANCWS should give a lumped mass".into());
    };
    column(dir.join("mass_a.npy"), mass_a.iter().copied())?;
    matrix(dir.join("c0.npy"), &c0)?;
    column(
        dir.join("samples_a.npy"),
        sample.n.iter().map(|&v| v as f64),
    )?;
    column(
        dir.join("samples_b.npy"),
        sample.m.iter().map(|&v| v as f64),
    )?;
    println!(
        "{{\"pair\": \"{pair}\", \"n_a\": {}, \"n_b\": {}, \"k0\": {k0}, \"k_final\": {k_final}, \
         \"samples\": {samples}, \"repeat\": {repeat}, \"threads\": {}, \"bases_seconds\": {bases_seconds:.4}, \
         \"bfm-zoomout\": {sampled_seconds:.4}, \"bfm-zoomout-full\": {full_seconds:.4}, \
         \"iterations\": {}}}",
        shape_a.mesh.n_vertices(),
        shape_b.mesh.n_vertices(),
        std::thread::available_parallelism().map_or(1, |n| n.get()),
        sampled.iterations,
    );
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("zoomout_compare: {e}");
            ExitCode::FAILURE
        }
    }
}
