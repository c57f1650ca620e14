//! The `bfm` command-line tool.

mod commands;
mod error;

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    single_threaded_blas();
    let cli = commands::Cli::parse();
    match commands::run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("bfm: error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// Keeps OpenBLAS (behind the remaining ndarray products and LAPACK calls) on the calling
/// thread unless `OPENBLAS_NUM_THREADS` says otherwise: bfm parallelizes with rayon, and
/// OpenBLAS's own threads spin in `sched_yield` between calls, taking the cores from
/// rayon's workers (docs/experiments.md, "Start search", for the measurement).
#[allow(unsafe_code)]
fn single_threaded_blas() {
    if std::env::var_os("OPENBLAS_NUM_THREADS").is_some() {
        return;
    }
    extern "C" {
        fn openblas_set_num_threads(n: std::os::raw::c_int);
    }
    // SAFETY: OpenBLAS's documented setter of its thread count, with a valid count, called
    // before any other thread exists.
    unsafe { openblas_set_num_threads(1) }
}
