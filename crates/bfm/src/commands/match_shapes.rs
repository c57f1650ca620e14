//! `bfm match A B --out A_B.map`: the fully automatic pipeline between two meshes.

use std::path::{Path, PathBuf};
use std::time::Instant;

use bfm::descriptors::LandmarkPairs;
use bfm::io::write_map;
use bfm::pipeline::{match_shapes, MatchResult, COLLAPSE_COVERAGE};

use super::pipeline_args::{PipelineArgs, StageSpinner};
use crate::error::CliError;

/// Arguments of `bfm match`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Source mesh A (.off, .ply or .obj).
    a: PathBuf,
    /// Target mesh B.
    b: PathBuf,
    /// Output map: line i = 0-based vertex of B for vertex i of A
    /// (default: A_B.map in the current directory, from the file stems).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Landmark pairs `i j` per line (0-based vertex of A, of B), added as constraints.
    #[arg(long)]
    landmarks: Option<PathBuf>,
    /// No progress on stderr.
    #[arg(long)]
    quiet: bool,
    #[command(flatten)]
    pipeline: PipelineArgs,
}

/// Matches A to B and writes the map.
pub fn run(args: &Args) -> Result<(), CliError> {
    let start = Instant::now();
    let a = bfm::io::read_mesh(&args.a)?;
    let b = bfm::io::read_mesh(&args.b)?;
    let mut options = args.pipeline.options()?;
    if let Some(path) = &args.landmarks {
        let text = std::fs::read_to_string(path)
            .map_err(|e| CliError::Invalid(format!("{}: {e}", path.display())))?;
        options.landmarks = LandmarkPairs::parse(&text, a.n_vertices(), b.n_vertices())
            .map_err(|e| CliError::Invalid(format!("{}: {e}", path.display())))?
            .pairs;
    }
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("{}_{}.map", stem(&args.a), stem(&args.b))));
    if !args.quiet {
        eprintln!(
            "bfm match: {} ({} vertices) → {} ({} vertices)",
            args.a.display(),
            a.n_vertices(),
            args.b.display(),
            b.n_vertices()
        );
    }
    let result = match_shapes(&a, &b, &options, &mut StageSpinner::new(args.quiet))?;
    let map: Vec<u32> = result.map.iter().map(|&v| v as u32).collect();
    write_map(&out, &map)?;
    if !args.quiet {
        report_repairs(args, &result);
    }
    if result.collapsed {
        eprintln!(
            "warning: the map has collapsed: it hits {:.1}% of the vertices of B ({}), fewer than {:.0}% of what a one-to-one map could reach; it is no correspondence (are A and B the same kind of shape?)",
            100.0 * result.coverage,
            args.b.display(),
            100.0 * COLLAPSE_COVERAGE
        );
    }
    if !args.quiet {
        eprintln!(
            "wrote {} ({} vertices of A, {} many-to-one) in {:.2} s",
            out.display(),
            map.len(),
            result.many_to_one,
            start.elapsed().as_secs_f64()
        );
    }
    Ok(())
}

/// One line on stderr per shape that the input conditioning repaired.
fn report_repairs(args: &Args, result: &MatchResult) {
    let repairs = &result.repairs;
    for (label, path, repair, fate) in [
        (
            'A',
            &args.a,
            &repairs.a,
            "they map to their nearest matched vertex",
        ),
        ('B', &args.b, &repairs.b, "they are in no image"),
    ] {
        if repair.is_empty() {
            continue;
        }
        let fate = if repair.dropped_vertices() > 0 {
            format!("; {fate}")
        } else {
            String::new()
        };
        eprintln!("{label} ({}): {repair}{fate}", path.display());
    }
}

/// The file name without directory and extension.
fn stem(path: &Path) -> String {
    path.file_stem()
        .map_or_else(|| "shape".into(), |s| s.to_string_lossy().into_owned())
}
