//! `bfm spectrum SHAPE --k K`: Laplace–Beltrami eigenpairs, residuals and timings, of a mesh
//! or (with `--laplacian robust`) a point cloud.

use std::path::PathBuf;
use std::time::Instant;

use bfm::spectral::{orthonormality_error, relative_residual, Basis};

use super::paths::{check_output_file, require_file};
use super::{assemble, check_k, eigenpairs, write_array};
use crate::error::CliError;
use bfm::io::Shape;
use bfm::pipeline::LaplacianKind;

/// Arguments of `bfm spectrum`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Mesh or point-cloud file (.off, .ply, .obj; a cloud also as .xyz, .pts or an n×3
    /// .npy; clouds need `--laplacian robust`).
    mesh: PathBuf,
    /// Number of eigenpairs (smallest eigenvalues).
    #[arg(long)]
    k: usize,
    /// Discretization of the Laplace–Beltrami operator.
    #[arg(long, default_value_t = LaplacianKind::Ancws)]
    laplacian: LaplacianKind,
    /// Write the n×k eigenvectors (rows = vertices) as .npy (f64).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Write the k eigenvalues as a .npy vector (f64).
    #[arg(long)]
    values: Option<PathBuf>,
}

/// Computes and reports the spectrum.
pub fn run(args: &Args) -> Result<(), CliError> {
    require_file(&args.mesh, "mesh")?;
    for (out, flag) in [(&args.out, "--out"), (&args.values, "--values")] {
        if let Some(out) = out {
            check_output_file(out, flag, &[&args.mesh])?;
        }
    }
    let t = Instant::now();
    let shape = bfm::io::read_shape(&args.mesh)?;
    let read = t.elapsed().as_secs_f64();
    check_k(args.k, shape.n_vertices(), &args.mesh)?;

    // A mesh with unreferenced vertices, or beyond the edge-length range, is refused with
    // the reason (the eigenvectors must have one row per vertex of the file, so nothing is
    // dropped here; `bfm match` repairs its input itself).
    let named =
        |e: &dyn std::fmt::Display| CliError::Invalid(format!("{}: {e}", args.mesh.display()));
    let t = Instant::now();
    let operator = match &shape {
        Shape::Mesh(mesh) => assemble(args.laplacian, mesh, &args.mesh)?,
        Shape::Cloud(cloud) => {
            if args.laplacian != LaplacianKind::Robust {
                return Err(named(&format!(
                    "a point cloud has no faces for --laplacian {}: use --laplacian robust",
                    args.laplacian
                )));
            }
            bfm::laplace::point_cloud_laplacian(cloud.points(), bfm::laplace::DEFAULT_NEIGHBORS)
                .map_err(CliError::in_file(&args.mesh, "point-cloud Laplacian"))?
        }
    };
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
    println!(
        "{}: {} {}, {} eigenpairs ({:?})",
        args.mesh.display(),
        shape.n_vertices(),
        if shape.is_cloud() {
            "points"
        } else {
            "vertices"
        },
        values.len(),
        args.laplacian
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
