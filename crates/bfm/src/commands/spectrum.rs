//! `bfm spectrum SHAPE --k K`: Laplace–Beltrami eigenpairs of a mesh or point cloud,
//! residuals and timings.

use std::path::PathBuf;
use std::time::Instant;

use bfm::spectral::{orthonormality_error, relative_residual, Basis};

use super::paths::{check_output_file, require_file};
use super::{check_k, eigenpairs, read_surface, surface_operator, write_array, CloudArgs};
use crate::error::CliError;
use bfm::pipeline::LaplacianKind;

/// Arguments of `bfm spectrum`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Mesh file (.off, .ply or .obj) or point cloud (such a file without faces, .xyz,
    /// .pts, or an n×3 .npy).
    mesh: PathBuf,
    /// Number of eigenpairs (smallest eigenvalues).
    #[arg(long)]
    k: usize,
    /// Discretization of the Laplace–Beltrami operator of a mesh (a point cloud always has
    /// the point-cloud Laplacian).
    #[arg(long, default_value_t = LaplacianKind::Ancws)]
    laplacian: LaplacianKind,
    /// Write the n×k eigenvectors (rows = vertices) as .npy (f64).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Write the k eigenvalues (ascending) as a k×1 .npy (f64).
    #[arg(long)]
    values: Option<PathBuf>,
    #[command(flatten)]
    cloud: CloudArgs,
}

/// Computes and reports the spectrum.
pub fn run(args: &Args) -> Result<(), CliError> {
    require_file(&args.mesh, "mesh")?;
    if let Some(out) = &args.out {
        check_output_file(out, "--out", &[&args.mesh])?;
    }
    if let Some(values) = &args.values {
        let mut inputs = vec![args.mesh.as_path()];
        inputs.extend(args.out.as_deref());
        check_output_file(values, "--values", &inputs)?;
    }
    let t = Instant::now();
    let shape = read_surface(&args.mesh, &args.cloud)?;
    let mesh = &shape.mesh;
    let read = t.elapsed().as_secs_f64();
    check_k(args.k, mesh, &args.mesh)?;

    // A mesh with unreferenced vertices, or beyond the edge-length range, is refused with
    // the reason (the eigenvectors must have one row per vertex of the file, so nothing is
    // dropped here; `bfm match` repairs its input itself).
    let named =
        |e: &dyn std::fmt::Display| CliError::Invalid(format!("{}: {e}", args.mesh.display()));
    let t = Instant::now();
    let operator = surface_operator(&shape, args.laplacian, &args.mesh)?;
    let assemble = t.elapsed().as_secs_f64();

    let t = Instant::now();
    let basis = eigenpairs(&operator, args.k, &args.mesh)?;
    let solve = t.elapsed().as_secs_f64();

    let residual = relative_residual(&operator, &basis);
    if !residual.is_finite() {
        return Err(named(&format!(
            "the eigenpairs' relative residual is {residual}: the mesh's numbers left f64; rescale it"
        )));
    }
    let values = basis.eigenvalues();
    let laplacian = match shape.cloud {
        Some(neighbors) => format!("point-cloud Laplacian, {neighbors} neighbours"),
        None => format!("{:?}", args.laplacian),
    };
    println!(
        "{}: {}, {} eigenpairs ({laplacian})",
        args.mesh.display(),
        shape.counted(),
        values.len(),
    );
    let shown = values.len().min(5);
    println!("  first eigenvalues: {}", list(&values[..shown]));
    println!(
        "  last eigenvalues:  {}",
        list(&values[values.len() - shown..])
    );
    println!(
        "  residual ‖WΦ − MΦΛ‖/‖MΦΛ‖ = {:.3e}, ‖ΦᵀMΦ − I‖ = {:.3e}",
        residual,
        orthonormality_error(&basis)
    );
    println!("  seconds: read {read:.3}, assemble {assemble:.3}, eigensolve {solve:.3}");
    if let Some(path) = &args.out {
        write_array(path, basis.eigenvectors())?;
        println!("  eigenvectors written to {}", path.display());
    }
    if let Some(path) = &args.values {
        let column = bfm::descriptors::ndarray::ArrayView2::from_shape((values.len(), 1), values)
            .expect("k values make a k × 1 column");
        write_array(path, column)?;
        println!("  eigenvalues written to {}", path.display());
    }
    Ok(())
}

fn list(values: &[f64]) -> String {
    values
        .iter()
        .map(|v| format!("{v:.6e}"))
        .collect::<Vec<_>>()
        .join(", ")
}
