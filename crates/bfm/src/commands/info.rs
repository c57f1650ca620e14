//! `bfm info SHAPE`: counts, area, topology and validation problems of a mesh; of a point
//! cloud, its points, extent and the surface of its local triangulations.

use std::path::PathBuf;

use bfm::laplace::{point_cloud_mesh, CloudNeighbors, Robust};
use bfm::mesh::{BoundingBox, MeshReport, PointCloud, Shape, TriMesh};

use super::paths::require_file;
use super::CloudArgs;
use crate::error::CliError;

/// Arguments of `bfm info`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Mesh file (.off, .ply or .obj) or point cloud (such a file without faces, .xyz,
    /// .pts, or an n×3 .npy).
    mesh: PathBuf,
    #[command(flatten)]
    cloud: CloudArgs,
}

/// Reads the shape and prints its statistics and problems.
pub fn run(args: &Args) -> Result<(), CliError> {
    require_file(&args.mesh, "mesh")?;
    let shape = bfm::io::read_shape(&args.mesh)?;
    println!("{}", args.mesh.display());
    match &shape {
        Shape::Mesh(mesh) => print!("{}", describe(mesh, &mesh.report())),
        Shape::Cloud(cloud) => print!("{}", describe_cloud(cloud, args.cloud.cloud_neighbors)),
    }
    Ok(())
}

/// The statistics block of a point cloud: its points and extent, and the area and
/// components of the mesh of its local triangulations with `n_neighbors` neighbours (or
/// why the cloud cannot be triangulated).
fn describe_cloud(cloud: &PointCloud, n_neighbors: CloudNeighbors) -> String {
    let mut out = format!(
        "  kind:                point cloud (no faces)\n  points:              {}\n  \
         bounding box:        {}\n",
        cloud.n_points(),
        corners(&cloud.bounding_box()),
    );
    let surface = Robust::default()
        .assemble_cloud(cloud.points(), n_neighbors)
        .and_then(|operator| {
            point_cloud_mesh(cloud.points(), n_neighbors).map(|mesh| (operator, mesh))
        });
    match surface {
        Ok((operator, mesh)) => {
            let report = mesh.report();
            out.push_str(&format!(
                "  local triangulations ({n_neighbors} neighbours):\n    \
                 area:              {}\n    triangles:         {}\n    \
                 components:        {}\n  problems:            none\n",
                readable(operator.mass.vertex_weights().iter().sum(), 6),
                mesh.n_faces(),
                report.n_components,
            ));
        }
        Err(e) => out.push_str(&format!("  problems:            1\n    - {e}\n")),
    }
    out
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

/// `[x, y, z] – [x, y, z]`: the two corners of `bbox`, each coordinate [`readable`].
fn corners(bbox: &BoundingBox) -> String {
    let point = |p: &bfm::mesh::Point3<f64>| {
        format!(
            "[{}, {}, {}]",
            readable(p.x, 4),
            readable(p.y, 4),
            readable(p.z, 4)
        )
    };
    format!("{} – {}", point(&bbox.min), point(&bbox.max))
}

/// The statistics block printed by `bfm info` (and by `bfm demo` for its shapes).
pub fn describe(mesh: &TriMesh, report: &MeshReport) -> String {
    let genus = report
        .genus
        .map_or_else(|| "undefined".to_string(), |g| g.to_string());
    let mut out = format!(
        "  vertices:            {}\n  faces:               {}\n  edges:               {}\n  \
         area:                {}\n  bounding box:        {}\n  \
         components:          {}\n  boundary loops:      {}\n  \
         euler characteristic: {}\n  genus:               {}\n",
        report.n_vertices,
        report.n_faces,
        report.n_edges,
        readable(mesh.total_area(), 6),
        corners(&mesh.bounding_box()),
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
