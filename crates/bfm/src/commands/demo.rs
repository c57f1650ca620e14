//! `bfm demo`: the built-in example, end to end — two poses of the articulated figure,
//! matched by the full pipeline, scored against their built-in ground truth, and shown
//! side by side with colors carried through the map. With `--cloud`, the poses are
//! matched as point clouds: their vertices alone, each in a shuffled order.

use std::path::{Path, PathBuf};
use std::time::Instant;

use bfm::eval::TruthScorer;
use bfm::io::{write_map, write_mesh, write_ply, write_shape, PlyEncoding};
use bfm::mesh::{PointMap, Shape, TriMesh};
use bfm::pipeline::match_shapes;
use bfm::render::{position_colors, render_side_by_side, transfer_colors, RenderOptions};
use bfm::shapes::VertexCloud;

use super::info::describe;
use super::paths::create_output_dir;
use super::pipeline_args::{check_pipeline, pipeline_error, PipelineArgs, StageSpinner};
use crate::error::CliError;

/// Every how many vertices of A a ground-truth point is scored.
const SCORE_STRIDE: usize = 5;

/// Arguments of `bfm demo`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Directory for the generated files (created if missing).
    #[arg(long, default_value = "bfm-demo")]
    out: PathBuf,
    /// Approximate number of vertices of each pose.
    #[arg(long, default_value_t = 5000)]
    vertices: usize,
    /// Seed of the poses and of the meshing.
    #[arg(long, default_value = "1")]
    pose_seed: u64,
    /// Match the poses as point clouds: each pose's vertices alone, shuffled (written as
    /// face-less PLY files); the map is scored and shown on the meshes.
    #[arg(long)]
    cloud: bool,
    #[command(flatten)]
    pipeline: PipelineArgs,
}

/// Generates the pose pair, matches it, scores and renders the result.
pub fn run(args: &Args) -> Result<(), CliError> {
    let start = Instant::now();
    let options = args.pipeline.options()?;
    create_output_dir(&args.out, "--out")?;
    let pair = bfm::shapes::pose_pair(args.vertices, args.pose_seed)?;
    let generated = start.elapsed().as_secs_f64();
    let (a, b) = (pair.a.mesh(), pair.b.mesh());
    // The shapes are matched as generated; their files name them in errors.
    let (a_file, b_file) = (args.out.join("figure_a.off"), args.out.join("figure_b.off"));
    check_pipeline((a, &a_file), (b, &b_file), &options)?;
    for (name, mesh) in [("figure_a", a), ("figure_b", b)] {
        let files = write_mesh_files(&args.out, name, mesh)?;
        println!("{name}: {}", files.join(", "));
        print!("{}", describe(mesh, &mesh.report()));
    }
    let gt_file = args.out.join("figure_a_figure_b.gt.map");
    write_map(&gt_file, &pair.a_to_b)?;
    println!("generated both poses and the ground truth in {generated:.2} s");

    let map_file = args.out.join("figure_a_figure_b.map");
    let (result, map, mut written) = if args.cloud {
        let clouds = [
            VertexCloud::new(a, args.pose_seed),
            VertexCloud::new(b, args.pose_seed + 1),
        ];
        let [cloud_a, cloud_b] = &clouds;
        let mut files = Vec::new();
        for (name, cloud) in [("figure_a_cloud", cloud_a), ("figure_b_cloud", cloud_b)] {
            let path = args.out.join(format!("{name}.ply"));
            write_shape(&path, &Shape::Cloud(cloud.cloud.clone()))?;
            println!(
                "{name}: {} ({} points, shuffled)",
                path.display(),
                cloud.cloud.n_points()
            );
            files.push(path);
        }
        let cloud_gt = args.out.join("figure_a_cloud_figure_b_cloud.gt.map");
        write_map(&cloud_gt, &cloud_a.to_point_map(&pair.a_to_b, cloud_b)?)?;
        files.push(cloud_gt);
        let (a_file, b_file) = (&files[0], &files[1]);
        let result = match_shapes(
            &cloud_a.cloud,
            &cloud_b.cloud,
            &options,
            &mut StageSpinner::new(true),
        )
        .map_err(|e| pipeline_error(e, a_file, b_file))?;
        let cloud_map = args.out.join("figure_a_cloud_figure_b_cloud.map");
        write_map(&cloud_map, &result.map)?;
        files.push(cloud_map);
        let map = cloud_a.to_vertex_map(&result.map, cloud_b)?;
        (result, map, files)
    } else {
        let result = match_shapes(a, b, &options, &mut StageSpinner::new(true))
            .map_err(|e| pipeline_error(e, &a_file, &b_file))?;
        let map = result.map.clone();
        (result, map, Vec::new())
    };
    write_map(&map_file, &map)?;

    let t = Instant::now();
    let score = score_against(a, b, &pair.a_to_b, &map)?;
    let scoring = t.elapsed().as_secs_f64();

    let colors_b = position_colors(b);
    let colors_a = transfer_colors(&colors_b, &map)
        .map_err(|e| CliError::Invalid(format!("coloring: {e}")))?;
    let ply_a = args.out.join("figure_a_colored.ply");
    let ply_b = args.out.join("figure_b_colored.ply");
    write_ply(&ply_a, a, Some(&colors_a), PlyEncoding::BinaryLittleEndian)?;
    write_ply(&ply_b, b, Some(&colors_b), PlyEncoding::BinaryLittleEndian)?;
    let png = args.out.join("figure_a_figure_b.png");
    render_side_by_side(
        &[(a, &colors_a[..]), (b, &colors_b[..])],
        800,
        800,
        &RenderOptions::default(),
    )
    .and_then(|image| image.write_png(&png))
    .map_err(|e| CliError::Invalid(format!("rendering: {e}")))?;

    let what = if args.cloud { " as point clouds" } else { "" };
    println!("matched figure_a → figure_b{what}:");
    for (stage, seconds) in &result.timings.stages {
        println!("  {:<12} {seconds:>7.2} s", stage.name());
    }
    println!(
        "  mean geodesic error / sqrt(area) against the built-in ground truth: {:.4} \
         ({} points, scored in {scoring:.2} s)",
        score.0, score.1
    );
    println!("  many-to-one vertices: {}", result.many_to_one);
    println!("files in {}:", args.out.display());
    written.extend([map_file, gt_file, ply_a, ply_b, png]);
    for file in &written {
        println!("  {}", file.display());
    }
    println!("total {:.2} s", start.elapsed().as_secs_f64());
    Ok(())
}

/// Mean geodesic error (÷ √area of B) of `map` on every `SCORE_STRIDE`-th vertex of A,
/// with the number of scored points.
fn score_against(
    a: &TriMesh,
    b: &TriMesh,
    truth: &PointMap,
    map: &PointMap,
) -> Result<(f64, usize), CliError> {
    let score = TruthScorer::new(a, b, truth, SCORE_STRIDE)?.score(map, "demo map")?;
    Ok((score.direct.mean, score.n_points))
}

/// Writes `mesh` as OFF and PLY under `dir/name.*`; returns the written paths.
fn write_mesh_files(dir: &Path, name: &str, mesh: &TriMesh) -> Result<Vec<String>, CliError> {
    ["off", "ply"]
        .iter()
        .map(|ext| {
            let path = dir.join(format!("{name}.{ext}"));
            write_mesh(&path, mesh)?;
            Ok(path.display().to_string())
        })
        .collect()
}
