//! `bfm demo`: the built-in example — two poses of the articulated figure and their
//! ground-truth map.

use std::path::{Path, PathBuf};
use std::time::Instant;

use bfm::io::{write_map, write_mesh};
use bfm::mesh::TriMesh;

use super::info::describe;
use crate::error::CliError;

/// Arguments of `bfm demo`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Directory for the generated files (created if missing).
    #[arg(long, default_value = "bfm-demo")]
    out: PathBuf,
    /// Approximate number of vertices of each pose.
    #[arg(long, default_value_t = 5000)]
    vertices: usize,
    /// Seed of the poses and of the meshing.
    #[arg(long, default_value_t = 1)]
    seed: u64,
}

/// Generates the pose pair, writes it, and prints its statistics.
pub fn run(args: &Args) -> Result<(), CliError> {
    let start = Instant::now();
    let pair = bfm::shapes::pose_pair(args.vertices, args.seed)?;
    let generated = start.elapsed().as_secs_f64();
    std::fs::create_dir_all(&args.out)
        .map_err(|e| CliError::Invalid(format!("cannot create {}: {e}", args.out.display())))?;
    for (name, mesh) in [("figure_a", pair.a.mesh()), ("figure_b", pair.b.mesh())] {
        let files = write_shape(&args.out, name, mesh)?;
        println!("{name}: {}", files.join(", "));
        print!("{}", describe(mesh, &mesh.report()));
    }
    let gt = args.out.join("figure_a_figure_b.gt.map");
    write_map(&gt, &pair.a_to_b)?;
    println!(
        "ground truth (vertex of figure_b for each vertex of figure_a, 0-based): {}",
        gt.display()
    );
    println!("generated both poses and the ground truth in {generated:.2} s");
    Ok(())
}

/// Writes `mesh` as OFF and PLY under `dir/name.*`; returns the written paths.
fn write_shape(dir: &Path, name: &str, mesh: &TriMesh) -> Result<Vec<String>, CliError> {
    ["off", "ply"]
        .iter()
        .map(|ext| {
            let path = dir.join(format!("{name}.{ext}"));
            write_mesh(&path, mesh)?;
            Ok(path.display().to_string())
        })
        .collect()
}
