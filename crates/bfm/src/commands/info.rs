//! `bfm info MESH`: counts, area, topology and validation problems.

use std::path::PathBuf;

use bfm::mesh::{MeshReport, TriMesh};

use super::paths::require_file;
use crate::error::CliError;

/// Arguments of `bfm info`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Mesh file (.off, .ply or .obj).
    mesh: PathBuf,
}

/// Reads the mesh and prints its statistics and problems.
pub fn run(args: &Args) -> Result<(), CliError> {
    require_file(&args.mesh, "mesh")?;
    let mesh = bfm::io::read_mesh(&args.mesh)?;
    println!("{}", args.mesh.display());
    print!("{}", describe(&mesh, &mesh.report()));
    Ok(())
}

/// The statistics block printed by `bfm info` (and by `bfm demo` for its shapes).
pub fn describe(mesh: &TriMesh, report: &MeshReport) -> String {
    let bbox = mesh.bounding_box();
    let genus = report
        .genus
        .map_or_else(|| "undefined".to_string(), |g| g.to_string());
    let mut out = format!(
        "  vertices:            {}\n  faces:               {}\n  edges:               {}\n  \
         area:                {:.6}\n  bounding box:        [{:.4}, {:.4}, {:.4}] – [{:.4}, {:.4}, {:.4}]\n  \
         components:          {}\n  boundary loops:      {}\n  \
         euler characteristic: {}\n  genus:               {}\n",
        report.n_vertices,
        report.n_faces,
        report.n_edges,
        mesh.total_area(),
        bbox.min.x,
        bbox.min.y,
        bbox.min.z,
        bbox.max.x,
        bbox.max.y,
        bbox.max.z,
        report.n_components,
        report.boundary_loops.len(),
        report.euler_characteristic,
        genus,
    );
    let problems = report.problems();
    if problems.is_empty() {
        out.push_str("  problems:            none\n");
    } else {
        out.push_str(&format!("  problems:            {}\n", problems.len()));
        for p in problems {
            out.push_str(&format!("    - {p}\n"));
        }
    }
    out
}
