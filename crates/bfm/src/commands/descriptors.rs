//! `bfm descriptors SHAPE --kind hks|wks|keypoints|regions|detail --out FILE`: one
//! descriptor family of a mesh or point cloud, as .npy (rows = vertices) or, for
//! keypoints, as text.

use std::path::PathBuf;
use std::time::Instant;

use bfm::descriptors::{compute, detect_keypoints, DescriptorKind, DescriptorParams, ShapeContext};
use bfm::geodesic::FastMarching;
use bfm::pipeline::LaplacianKind;

use super::paths::{check_output_file, require_file};
use super::{check_k, eigenpairs, read_surface, surface_operator, write_array, CloudArgs};
use crate::error::CliError;

/// Arguments of `bfm descriptors`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Mesh file (.off, .ply or .obj) or point cloud (such a file without faces, .xyz,
    /// .pts, or an n×3 .npy; its local triangulations stand for its surface).
    mesh: PathBuf,
    /// Family: hks, wks, keypoints (text: vertex, persistence, value per line) or regions
    /// (indicator functions of the salient regions, one column each) or detail (the
    /// extrinsic shell detail, one column).
    #[arg(long)]
    kind: DescriptorKind,
    /// Output file (.npy for hks, wks, regions and detail; text for keypoints).
    #[arg(long)]
    out: PathBuf,
    /// Eigenpairs of the Laplace–Beltrami basis the descriptors are computed from.
    #[arg(long, default_value_t = 100)]
    k: usize,
    /// Discretization of the Laplace–Beltrami operator of a mesh (a point cloud always has
    /// the point-cloud Laplacian).
    #[arg(long, default_value_t = LaplacianKind::Ancws)]
    laplacian: LaplacianKind,
    #[command(flatten)]
    cloud: CloudArgs,
}

/// Computes the family and writes it.
pub fn run(args: &Args) -> Result<(), CliError> {
    let start = Instant::now();
    require_file(&args.mesh, "mesh")?;
    check_output_file(&args.out, "--out", &[&args.mesh])?;
    let shape = read_surface(&args.mesh, &args.cloud)?;
    let mesh = &shape.mesh;
    check_k(args.k, mesh, &args.mesh)?;
    let operator = surface_operator(&shape, args.laplacian, &args.mesh)?;
    let basis = eigenpairs(&operator, args.k, &args.mesh)?;
    let fmm = FastMarching::from_mesh(mesh)
        .map_err(CliError::in_file(&args.mesh, "geodesic distances"))?;
    let step = format!("{} descriptors (--k {})", args.kind, args.k);
    let described = CliError::in_file(&args.mesh, &step);
    let context = ShapeContext::new(mesh, &basis)
        .and_then(|c| c.with_geodesic(&fmm))
        .map_err(&described)?;
    let params = DescriptorParams::default();
    let summary = match args.kind {
        DescriptorKind::Keypoints => {
            let list = detect_keypoints(&context, &params.keypoints).map_err(&described)?;
            std::fs::write(&args.out, list.to_string())
                .map_err(|e| CliError::Invalid(format!("--out {}: {e}", args.out.display())))?;
            format!(
                "{} keypoints (vertex, persistence, value per line)",
                list.len()
            )
        }
        kind => {
            let values = compute(kind, &context, &params).map_err(&described)?;
            write_array(&args.out, values.view())?;
            format!(
                "{} × {} matrix (rows = vertices)",
                values.nrows(),
                values.ncols()
            )
        }
    };
    println!(
        "{}: {} {} written to {} in {:.2} s",
        args.mesh.display(),
        args.kind,
        summary,
        args.out.display(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}
