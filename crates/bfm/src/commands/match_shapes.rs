//! `bfm match A B --out A_B.map`: the fully automatic pipeline between two shapes, each a
//! mesh or a point cloud.

use std::path::PathBuf;
use std::time::Instant;

use bfm::descriptors::LandmarkPairs;
use bfm::io::write_map;
use bfm::mesh::Shape;
use bfm::pipeline::{match_shapes, MatchResult, COLLAPSE_COVERAGE};

use super::paths::{check_output_file, default_map_name, require_file};
use super::pipeline_args::{check_pipeline, pipeline_error, PipelineArgs, StageSpinner};
use crate::error::CliError;

/// Arguments of `bfm match`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Source shape A: a mesh (.off, .ply or .obj) or a point cloud (such a file without
    /// faces, .xyz, .pts, or an n×3 .npy).
    a: PathBuf,
    /// Target shape B (a mesh or a point cloud).
    b: PathBuf,
    /// Output map: line i = 0-based vertex (point) of B for vertex (point) i of A
    /// (default: A_B.map in the current directory, from the file stems). Its folder must
    /// exist, and it must not be one of the inputs.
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

/// Matches A to B and writes the map. Every option, input and the output are checked
/// before the matching starts.
pub fn run(args: &Args) -> Result<(), CliError> {
    let start = Instant::now();
    let mut options = args.pipeline.options()?;
    require_file(&args.a, "mesh A")?;
    require_file(&args.b, "mesh B")?;
    let mut inputs = vec![args.a.as_path(), args.b.as_path()];
    if let Some(path) = &args.landmarks {
        require_file(path, "--landmarks")?;
        inputs.push(path);
    }
    let out = match &args.out {
        Some(out) => {
            check_output_file(out, "--out", &inputs)?;
            out.clone()
        }
        None => {
            let out = default_map_name(&args.a, &args.b);
            check_output_file(&out, "the output map (default name; see --out)", &inputs)?;
            out
        }
    };
    let a = bfm::io::read_shape(&args.a)?;
    let b = bfm::io::read_shape(&args.b)?;
    if let Some(path) = &args.landmarks {
        let text = std::fs::read_to_string(path)
            .map_err(|e| CliError::Invalid(format!("--landmarks {}: {e}", path.display())))?;
        options.landmarks = LandmarkPairs::parse(&text, a.n_vertices(), b.n_vertices())
            .map_err(|e| CliError::Invalid(format!("--landmarks {}: {e}", path.display())))?
            .pairs;
    }
    check_pipeline((&a, &args.a), (&b, &args.b), &options)?;
    if !args.quiet {
        eprintln!(
            "bfm match: {} ({}) → {} ({})",
            args.a.display(),
            counted(&a),
            args.b.display(),
            counted(&b)
        );
    }
    let result = match_shapes(&a, &b, &options, &mut StageSpinner::new(args.quiet))
        .map_err(|e| pipeline_error(e, &args.a, &args.b))?;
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

/// `1234 vertices`, or `1234 points (a cloud)`.
fn counted(shape: &Shape) -> String {
    match shape {
        Shape::Mesh(mesh) => format!("{} vertices", mesh.n_vertices()),
        Shape::Cloud(cloud) => format!("{} points, a cloud", cloud.n_points()),
    }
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
