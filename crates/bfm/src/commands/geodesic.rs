//! `bfm geodesic SHAPE (--source V | --all)`: geodesic distances on a mesh, or on the
//! local triangulations of a point cloud.

use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

use bfm::geodesic::{distance_matrix, Dijkstra, DistanceSolver, FastMarching, Source};
use bfm::io::{write_npy, DenseMatrix, NpyDtype};
use bfm::mesh::TriMesh;

use super::paths::{check_output_file, require_file};
use super::{read_surface, CloudArgs};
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
    /// Mesh file (.off, .ply or .obj) or point cloud (such a file without faces, .xyz,
    /// .pts, or an n×3 .npy; fmm and dijkstra measure on its local triangulations, heat
    /// uses its point-cloud Laplacian).
    mesh: PathBuf,
    /// Source vertex (point) (0-based): writes one distance per line, each in the shortest text
    /// that reads back as the same number (`1e-160`, `0.25`, `inf` where unreachable).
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
    #[command(flatten)]
    cloud: CloudArgs,
}

/// Computes and writes the distances.
pub fn run(args: &Args) -> Result<(), CliError> {
    require_file(&args.mesh, "mesh")?;
    check_output_file(&args.out, "--out", &[&args.mesh])?;
    if !(args.max_memory_gib.is_finite() && args.max_memory_gib > 0.0) {
        return Err(CliError::Invalid(format!(
            "--max-memory-gib {} must be a positive number of GiB",
            args.max_memory_gib
        )));
    }
    let shape = read_surface(&args.mesh, &args.cloud)?;
    let mesh = &shape.mesh;
    if let Some(v) = args.source.filter(|&v| v >= mesh.n_vertices()) {
        return Err(CliError::Invalid(format!(
            "--source {v} is not a vertex of {} ({} vertices, numbered from 0)",
            args.mesh.display(),
            mesh.n_vertices()
        )));
    }
    let failed = CliError::in_file(&args.mesh, "geodesic distances");
    match args.method {
        Method::Fmm => compute(&FastMarching::from_mesh(mesh).map_err(&failed)?, mesh, args),
        Method::Heat => compute(&shape.heat_method().map_err(&failed)?, mesh, args),
        Method::Dijkstra => compute(&Dijkstra::from_mesh(mesh).map_err(&failed)?, mesh, args),
    }
}

/// The shortest text of `d` that reads back as the same `f64`: the plain decimal or the
/// exponent form (`1e-160` rather than 160 zeros), whichever is shorter.
pub fn shortest_text(d: f64) -> String {
    let plain = format!("{d}");
    let exponent = format!("{d:e}");
    if exponent.len() < plain.len() {
        exponent
    } else {
        plain
    }
}

fn compute<S: DistanceSolver>(solver: &S, mesh: &TriMesh, args: &Args) -> Result<(), CliError> {
    let t = Instant::now();
    let failed = CliError::in_file(&args.mesh, "geodesic distances");
    if let Some(v) = args.source {
        let distances = solver.distances(&[Source::vertex(v)]).map_err(&failed)?;
        let mut text = String::with_capacity(distances.len() * 12);
        for &d in &distances {
            text.push_str(&shortest_text(d));
            text.push('\n');
        }
        std::fs::File::create(&args.out)
            .and_then(|mut f| f.write_all(text.as_bytes()))
            .map_err(|e| CliError::Invalid(format!("--out {}: {e}", args.out.display())))?;
    } else {
        let limit = (args.max_memory_gib * (1u64 << 30) as f64) as u64;
        let matrix = distance_matrix(solver, limit).map_err(&failed)?;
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

#[cfg(test)]
mod tests {
    use super::shortest_text;

    #[test]
    fn distances_are_written_short_and_read_back_exactly() {
        for d in [
            0.0,
            0.25,
            1.5e-160,
            123456.75,
            1e21,
            f64::MIN_POSITIVE,
            0.1 + 0.2,
        ] {
            let text = shortest_text(d);
            assert_eq!(text.parse::<f64>().unwrap(), d, "{text}");
            assert!(text.len() <= 25, "{text}");
        }
        assert_eq!(shortest_text(1e-160), "1e-160");
        assert_eq!(shortest_text(0.5), "0.5");
        assert_eq!(shortest_text(f64::INFINITY), "inf");
    }
}
