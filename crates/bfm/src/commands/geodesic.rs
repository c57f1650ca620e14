//! `bfm geodesic MESH (--source V | --all)`: geodesic distances.

use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

use bfm::geodesic::{distance_matrix, Dijkstra, DistanceSolver, FastMarching, HeatMethod, Source};
use bfm::io::{write_npy, DenseMatrix, NpyDtype};
use bfm::mesh::TriMesh;

use crate::error::CliError;

/// Distance solver (`--method`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Method {
    /// Fast marching (Kimmel–Sethian), first-order accurate.
    Fmm,
    /// Heat method (Crane et al. 2013), prefactored: fastest for many sources.
    Heat,
    /// Dijkstra on the edge graph (an upper bound).
    Dijkstra,
}

/// Arguments of `bfm geodesic`.
#[derive(Debug, clap::Args)]
#[command(group(clap::ArgGroup::new("sources").required(true).args(["source", "all"])))]
pub struct Args {
    /// Mesh file (.off, .ply or .obj).
    mesh: PathBuf,
    /// Source vertex (0-based): writes one distance per line.
    #[arg(long)]
    source: Option<usize>,
    /// All pairs: writes the n×n matrix as .npy (f32).
    #[arg(long)]
    all: bool,
    /// Distance solver.
    #[arg(long, value_enum, default_value_t = Method::Fmm)]
    method: Method,
    /// Refuse an all-pairs matrix larger than this many GiB.
    #[arg(long, default_value_t = 8.0)]
    max_memory_gib: f64,
    /// Output file.
    #[arg(long)]
    out: PathBuf,
}

/// Computes and writes the distances.
pub fn run(args: &Args) -> Result<(), CliError> {
    let mesh = bfm::io::read_mesh(&args.mesh)?;
    match args.method {
        Method::Fmm => compute(&FastMarching::from_mesh(&mesh)?, &mesh, args),
        Method::Heat => compute(&HeatMethod::from_mesh(&mesh)?, &mesh, args),
        Method::Dijkstra => compute(&Dijkstra::from_mesh(&mesh)?, &mesh, args),
    }
}

fn compute<S: DistanceSolver>(solver: &S, mesh: &TriMesh, args: &Args) -> Result<(), CliError> {
    let t = Instant::now();
    if let Some(v) = args.source {
        let distances = solver.distances(&[Source::vertex(v)])?;
        let mut text = String::with_capacity(distances.len() * 12);
        for d in &distances {
            text.push_str(&format!("{d}\n"));
        }
        std::fs::File::create(&args.out)
            .and_then(|mut f| f.write_all(text.as_bytes()))
            .map_err(|e| CliError::Invalid(format!("{}: {e}", args.out.display())))?;
    } else {
        let limit = (args.max_memory_gib * (1u64 << 30) as f64) as u64;
        let matrix = distance_matrix(solver, limit)?;
        let n = matrix.rows();
        let data = matrix.into_vec().into_iter().map(f64::from).collect();
        write_npy(
            &args.out,
            &DenseMatrix::from_row_major(n, n, data)?,
            NpyDtype::F32,
        )?;
    }
    println!(
        "{}: {} vertices, {} distances in {:.3} s, written to {}",
        solver.name(),
        mesh.n_vertices(),
        if args.all {
            "all-pairs"
        } else {
            "single-source"
        },
        t.elapsed().as_secs_f64(),
        args.out.display()
    );
    Ok(())
}
