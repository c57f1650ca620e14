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
    #[arg(required_unless_present = "print_config")]
    a: Option<PathBuf>,
    /// Target shape B (a mesh or a point cloud).
    #[arg(required_unless_present = "print_config")]
    b: Option<PathBuf>,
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
    /// Print the options in effect (the preset, --config and the flags) as a TOML file
    /// that --config reads, and match nothing.
    #[arg(long)]
    print_config: bool,
    #[command(flatten)]
    pipeline: PipelineArgs,
}

/// Matches A to B and writes the map. Every option, input and the output are checked
/// before the matching starts.
pub fn run(args: &Args) -> Result<(), CliError> {
    let start = Instant::now();
    let mut options = args.pipeline.options()?;
    if args.print_config {
        print!("{}", options.to_toml());
        return Ok(());
    }
    let (Some(a_path), Some(b_path)) = (&args.a, &args.b) else {
        return Err(CliError::Invalid(
            "bfm match needs shapes A and B (or --print-config)".into(),
        ));
    };
    require_file(a_path, "mesh A")?;
    require_file(b_path, "mesh B")?;
    let mut inputs = vec![a_path.as_path(), b_path.as_path()];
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
            let out = default_map_name(a_path, b_path);
            check_output_file(&out, "the output map (default name; see --out)", &inputs)?;
            out
        }
    };
    let a = bfm::io::read_shape(a_path)?;
    let b = bfm::io::read_shape(b_path)?;
    if let Some(path) = &args.landmarks {
        let text = std::fs::read_to_string(path)
            .map_err(|e| CliError::Invalid(format!("--landmarks {}: {e}", path.display())))?;
        options.descriptors.landmarks = LandmarkPairs::parse(&text, a.n_vertices(), b.n_vertices())
            .map_err(|e| CliError::Invalid(format!("--landmarks {}: {e}", path.display())))?
            .pairs;
    }
    check_pipeline((&a, a_path), (&b, b_path), &options)?;
    if !args.quiet {
        eprintln!(
            "bfm match: {} ({}) → {} ({})",
            a_path.display(),
            counted(&a),
            b_path.display(),
            counted(&b)
        );
    }
    let result = match_shapes(&a, &b, &options, &mut StageSpinner::new(args.quiet))
        .map_err(|e| pipeline_error(e, a_path, b_path))?;
    write_map(&out, &result.map)?;
    if !args.quiet {
        report_repairs((a_path, b_path), &result);
    }
    if result.collapsed {
        eprintln!(
            "warning: the map has collapsed: it hits {:.1}% of the vertices of B ({}), fewer than {:.0}% of what a one-to-one map could reach; it is no correspondence (are A and B the same kind of shape?)",
            100.0 * result.coverage,
            b_path.display(),
            100.0 * COLLAPSE_COVERAGE
        );
    }
    if !args.quiet {
        eprintln!(
            "wrote {} ({} vertices of A, {} many-to-one) in {:.2} s",
            out.display(),
            result.map.len(),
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
fn report_repairs((a, b): (&PathBuf, &PathBuf), result: &MatchResult) {
    let repairs = &result.repairs;
    for (label, path, repair, fate) in [
        (
            'A',
            a,
            &repairs.a,
            "they map to their nearest matched vertex",
        ),
        ('B', b, &repairs.b, "they are in no image"),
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
