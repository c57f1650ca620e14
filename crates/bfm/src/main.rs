//! The `bfm` command-line tool.

mod commands;
mod error;

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    // One OpenBLAS thread: bfm parallelizes with rayon (docs/experiments.md, "Start search").
    bfm_openblas::single_threaded_unless_configured();
    let cli = commands::Cli::parse();
    match commands::run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("bfm: error: {e}");
            ExitCode::FAILURE
        }
    }
}
