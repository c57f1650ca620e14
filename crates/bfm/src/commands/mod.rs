//! Subcommands of the `bfm` tool, one module each.

mod config;
mod demo;
mod descriptors;
mod eval;
mod geodesic;
mod info;
mod match_shapes;
mod paths;
mod pipeline_args;
mod spectrum;

use bfm::laplace::CloudNeighbors;
use bfm::mesh::TriMesh;
use bfm::pipeline::Surface;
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
    /// Print counts, area, topology and every validation problem of a mesh (of a point
    /// cloud: its points, extent and local triangulations).
    Info(info::Args),
    /// Generate the built-in pose pair of the articulated figure, write it with its ground
    /// truth, and print its statistics.
    #[command(after_help = EXPERT_OPTIONS)]
    Demo(demo::Args),
    /// Laplace–Beltrami eigenpairs of a mesh or point cloud: eigenvalues, residual,
    /// timings; optionally the eigenvectors and eigenvalues as .npy.
    Spectrum(spectrum::Args),
    /// Geodesic distances from one vertex (text) or between all vertices (.npy) of a mesh
    /// or point cloud.
    Geodesic(geodesic::Args),
    /// Match shape A to shape B fully automatically and write the point map A → B.
    #[command(after_help = EXPERT_OPTIONS)]
    Match(match_shapes::Args),
    /// One descriptor family of a mesh or point cloud (HKS, WKS, keypoints, salient
    /// regions, shell detail).
    Descriptors(descriptors::Args),
    /// Run the pipeline (or score external maps) on a benchmark's test pairs: geodesic
    /// errors, matching rates, maps, CSV/JSON and an MR-curve plot.
    #[command(after_help = EXPERT_OPTIONS)]
    Eval(eval::Args),
}

/// Where the options that `--help` does not list are documented.
const EXPERT_OPTIONS: &str = "Every other option (the energy weights, the start search, the \
refinement) is accepted as a flag or in a --config file: docs/options.md lists them, and \
`bfm match --print-config` prints the value of each in effect.";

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

/// How a point cloud given to a single-shape command is triangulated.
#[derive(Debug, Clone, clap::Args)]
pub struct CloudArgs {
    /// Neighbours of each point in a point cloud's local triangulations: K, or MIN..MAX
    /// for the fewest in that range that settle each point's ring.
    #[arg(long, default_value_t = CloudNeighbors::DEFAULT_ADAPTIVE)]
    pub cloud_neighbors: CloudNeighbors,
}

/// Reads the mesh or point cloud `path` as a [`Surface`]; a cloud is triangulated with
/// `cloud`.
pub fn read_surface(path: &std::path::Path, cloud: &CloudArgs) -> Result<Surface, CliError> {
    Surface::new(bfm::io::read_shape(path)?, cloud.cloud_neighbors)
        .map_err(CliError::in_file(path, "point-cloud triangulation"))
}

/// The Laplace–Beltrami operator of `surface` (read from `path`), errors naming the file.
pub fn surface_operator(
    surface: &Surface,
    laplacian: bfm::pipeline::LaplacianKind,
    path: &std::path::Path,
) -> Result<bfm::laplace::LaplaceOperator, CliError> {
    surface
        .operator(laplacian)
        .map_err(CliError::in_file(path, "Laplace–Beltrami operator"))
}

/// Checks `--k K` eigenpairs of the mesh read from `path`: at least 1, fewer than its
/// vertices.
fn check_k(k: usize, mesh: &TriMesh, path: &std::path::Path) -> Result<(), CliError> {
    let n = mesh.n_vertices();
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
