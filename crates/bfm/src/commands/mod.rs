//! Subcommands of the `bfm` tool, one module each.

mod demo;
mod descriptors;
mod eval;
mod geodesic;
mod info;
mod match_shapes;
mod paths;
mod pipeline_args;
mod spectrum;

use clap::{Parser, Subcommand};

use crate::error::CliError;

/// Non-rigid 3D shape correspondence with balanced functional maps.
#[derive(Debug, Parser)]
#[command(name = "bfm", version, about)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Print counts, area, topology and every validation problem of a mesh.
    Info(info::Args),
    /// Generate the built-in pose pair of the articulated figure, write it with its ground
    /// truth, and print its statistics.
    Demo(demo::Args),
    /// Laplace–Beltrami eigenpairs: eigenvalues, residual, timings; optionally the
    /// eigenvectors as .npy.
    Spectrum(spectrum::Args),
    /// Geodesic distances from one vertex (text) or between all vertices (.npy).
    Geodesic(geodesic::Args),
    /// Match shape A to shape B fully automatically and write the point map A → B.
    Match(match_shapes::Args),
    /// One descriptor family of a mesh (HKS, WKS, keypoints, salient regions).
    Descriptors(descriptors::Args),
    /// Run the pipeline (or score external maps) on a benchmark's test pairs: geodesic
    /// errors, matching rates, maps, CSV/JSON and an MR-curve plot.
    Eval(eval::Args),
}

/// Runs the parsed command line.
pub fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Info(args) => info::run(&args),
        Command::Demo(args) => demo::run(&args),
        Command::Spectrum(args) => spectrum::run(&args),
        Command::Geodesic(args) => geodesic::run(&args),
        Command::Match(args) => match_shapes::run(&args),
        Command::Descriptors(args) => descriptors::run(&args),
        Command::Eval(args) => eval::run(&args),
    }
}

/// Checks `--k K` eigenpairs of the shape read from `path`, with `n` vertices (points): at
/// least 1, fewer than `n`.
fn check_k(k: usize, n: usize, path: &std::path::Path) -> Result<(), CliError> {
    if k == 0 {
        return Err(CliError::Invalid(
            "--k 0 is too small: ask for at least 1 eigenpair".into(),
        ));
    }
    if k >= n {
        return Err(CliError::Invalid(format!(
            "--k {k} is too large: {} has {n} vertices, the eigenpairs must be fewer",
            path.display()
        )));
    }
    Ok(())
}

/// The Laplace–Beltrami operator of `mesh` (read from `path`), errors naming the file.
fn assemble(
    laplacian: bfm::pipeline::LaplacianKind,
    mesh: &bfm::mesh::TriMesh,
    path: &std::path::Path,
) -> Result<bfm::laplace::LaplaceOperator, CliError> {
    laplacian
        .discretization()
        .assemble(mesh)
        .map_err(CliError::in_file(path, "Laplace–Beltrami operator"))
}

/// The first `k` eigenpairs of `operator` (of the mesh read from `path`), errors naming
/// the file.
fn eigenpairs(
    operator: &bfm::laplace::LaplaceOperator,
    k: usize,
    path: &std::path::Path,
) -> Result<bfm::spectral::SpectralBasis, CliError> {
    use bfm::spectral::Eigensolver;
    bfm::spectral::ShiftInvertLanczos::default()
        .solve(operator, k)
        .map_err(CliError::in_file(path, "eigenpairs"))
}

/// Writes an `n × d` array as a 2-D f64 .npy file.
fn write_array(
    path: &std::path::Path,
    values: bfm::descriptors::ndarray::ArrayView2<'_, f64>,
) -> Result<(), CliError> {
    let data = values.iter().copied().collect();
    let matrix = bfm::io::DenseMatrix::from_row_major(values.nrows(), values.ncols(), data)?;
    bfm::io::write_npy(path, &matrix, bfm::io::NpyDtype::F64)?;
    Ok(())
}
