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

use bfm::laplace::{point_cloud_mesh, CloudNeighbors, Robust};
use bfm::mesh::{Shape, TriMesh};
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
    Demo(demo::Args),
    /// Laplace–Beltrami eigenpairs of a mesh or point cloud: eigenvalues, residual,
    /// timings; optionally the eigenvectors and eigenvalues as .npy.
    Spectrum(spectrum::Args),
    /// Geodesic distances from one vertex (text) or between all vertices (.npy) of a mesh
    /// or point cloud.
    Geodesic(geodesic::Args),
    /// Match shape A to shape B fully automatically and write the point map A → B.
    Match(match_shapes::Args),
    /// One descriptor family of a mesh or point cloud (HKS, WKS, keypoints, salient
    /// regions, shell detail).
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

/// How a point cloud given to a single-shape command is triangulated.
#[derive(Debug, Clone, clap::Args)]
pub struct CloudArgs {
    /// Neighbours of each point in a point cloud's local triangulations: K, or MIN..MAX
    /// for the fewest in that range that settle each point's ring.
    #[arg(long, default_value_t = CloudNeighbors::DEFAULT_ADAPTIVE)]
    pub cloud_neighbors: CloudNeighbors,
}

/// A shape file as the single-shape commands work on it: a mesh as it is, or a point
/// cloud as the mesh of its local triangulations ([`point_cloud_mesh`]), which has the
/// cloud's points as vertices, in their order.
pub struct ShapeFile {
    /// The mesh, or the cloud's mesh.
    pub mesh: TriMesh,
    /// For a cloud, the neighbourhoods it was triangulated with (its Laplacian is the
    /// point-cloud Laplacian with the same).
    pub cloud: Option<CloudNeighbors>,
}

impl ShapeFile {
    /// Reads the mesh or point cloud `path`; a cloud is triangulated with `cloud`.
    pub fn read(path: &std::path::Path, cloud: &CloudArgs) -> Result<Self, CliError> {
        match bfm::io::read_shape(path)? {
            Shape::Mesh(mesh) => Ok(Self { mesh, cloud: None }),
            Shape::Cloud(points) => {
                let neighbors = cloud.cloud_neighbors;
                let mesh = point_cloud_mesh(points.points(), neighbors)
                    .map_err(CliError::in_file(path, "point-cloud triangulation"))?;
                Ok(Self {
                    mesh,
                    cloud: Some(neighbors),
                })
            }
        }
    }

    /// The Laplace–Beltrami operator: `laplacian` of a mesh, the point-cloud Laplacian of
    /// a cloud; errors name `path`.
    pub fn operator(
        &self,
        laplacian: bfm::pipeline::LaplacianKind,
        path: &std::path::Path,
    ) -> Result<bfm::laplace::LaplaceOperator, CliError> {
        match self.cloud {
            Some(neighbors) => Robust::default()
                .assemble_cloud(self.mesh.vertices(), neighbors)
                .map_err(CliError::in_file(path, "Laplace–Beltrami operator")),
            None => assemble(laplacian, &self.mesh, path),
        }
    }

    /// `N vertices`, or `N points (a cloud)`.
    pub fn counted(&self) -> String {
        match self.cloud {
            Some(_) => format!("{} points (a cloud)", self.mesh.n_vertices()),
            None => format!("{} vertices", self.mesh.n_vertices()),
        }
    }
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

/// The Laplace–Beltrami operator of `mesh` (read from `path`), errors naming the file.
fn assemble(
    laplacian: bfm::pipeline::LaplacianKind,
    mesh: &TriMesh,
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
