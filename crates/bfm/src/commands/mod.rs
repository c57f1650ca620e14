//! Subcommands of the `bfm` tool, one module each.

mod demo;
mod geodesic;
mod info;
mod options;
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
}

/// Runs the parsed command line.
pub fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Info(args) => info::run(&args),
        Command::Demo(args) => demo::run(&args),
        Command::Spectrum(args) => spectrum::run(&args),
        Command::Geodesic(args) => geodesic::run(&args),
    }
}
