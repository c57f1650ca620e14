//! Times meshing of the figure and ground-truth computation at several resolutions and
//! prints mesh statistics.
//!
//! Run: `cargo run --release -p bfm-shapes --example figure_timing [TARGET_VERTICES...]`
//! (default targets: 2000 5000 10000 20000 50000).

use std::time::Instant;

use bfm_shapes::{ground_truth, Figure, FigureParams, Pose};

fn main() -> Result<(), bfm_shapes::ShapeError> {
    let figure = Figure::new(FigureParams::default())?;
    println!("threads: {}", rayon::current_num_threads());
    println!("target   vertices  faces    mesh_ms  gt_ms  min_angle  max_angle  coverage");
    let mut targets: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    if targets.is_empty() {
        targets = vec![2_000, 5_000, 10_000, 20_000, 50_000];
    }
    for target in targets {
        let start = Instant::now();
        let a = figure.mesh(&Pose::bent(&figure, 1), target, 1)?;
        let mesh_ms = start.elapsed().as_secs_f64() * 1e3;
        let b = figure.mesh(&Pose::bent(&figure, 2), target, 2)?;
        let start = Instant::now();
        let map = ground_truth(&a, &b);
        let gt_ms = start.elapsed().as_secs_f64() * 1e3;
        let m = a.mesh();
        let intrinsic = m.intrinsic();
        let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
        for f in 0..m.n_faces() {
            for c in 0..3 {
                let angle = intrinsic.corner_angle(f, c).to_degrees();
                lo = lo.min(angle);
                hi = hi.max(angle);
            }
        }
        let coverage = map.coverage();
        println!(
            "{target:<8} {:<9} {:<8} {mesh_ms:<8.1} {gt_ms:<6.1} {lo:<10.1} {hi:<10.1} {coverage:.3}",
            m.n_vertices(),
            m.n_faces()
        );
    }
    Ok(())
}
