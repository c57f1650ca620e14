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

/// `value` with `digits` decimals, in exponent form outside `[1e-3, 1e7)` (so that a mesh
/// in huge or tiny units does not print hundreds of digits).
fn readable(value: f64, digits: usize) -> String {
    let magnitude = value.abs();
    if value == 0.0 || !value.is_finite() || (1e-3..1e7).contains(&magnitude) {
        format!("{value:.digits$}")
    } else {
        format!("{value:.digits$e}")
    }
}

/// The statistics block printed by `bfm info` (and by `bfm demo` for its shapes).
pub fn describe(mesh: &TriMesh, report: &MeshReport) -> String {
    let bbox = mesh.bounding_box();
    let genus = report
        .genus
        .map_or_else(|| "undefined".to_string(), |g| g.to_string());
    let mut out = format!(
        "  vertices:            {}\n  faces:               {}\n  edges:               {}\n  \
         area:                {}\n  bounding box:        [{}, {}, {}] – [{}, {}, {}]\n  \
         components:          {}\n  boundary loops:      {}\n  \
         euler characteristic: {}\n  genus:               {}\n",
        report.n_vertices,
        report.n_faces,
        report.n_edges,
        readable(mesh.total_area(), 6),
        readable(bbox.min.x, 4),
        readable(bbox.min.y, 4),
        readable(bbox.min.z, 4),
        readable(bbox.max.x, 4),
        readable(bbox.max.y, 4),
        readable(bbox.max.z, 4),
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

#[cfg(test)]
mod tests {
    use super::readable;

    #[test]
    fn numbers_stay_short_at_any_scale() {
        assert_eq!(readable(1.5, 4), "1.5000");
        assert_eq!(readable(0.0, 4), "0.0000");
        assert_eq!(readable(-2.5e160, 4), "-2.5000e160");
        assert_eq!(readable(3e-22, 6), "3.000000e-22");
        assert_eq!(readable(f64::INFINITY, 6), "inf");
    }
}
