//! The left/right self-symmetry of every shape of a benchmark, as the pipeline finds it
//! ([`bfm_pipeline::intrinsic_symmetry`]: the sign search on the shape against itself),
//! scored against the dataset's symmetric ground truth: the mean geodesic error (÷ √area)
//! between where the symmetry sends each template point and where the mirrored template
//! puts it.
//!
//! ```text
//! cargo run --release --example intrinsic_symmetry -- --dataset ../shared/data/FAUST \
//!     --cache ~/.cache/bfm/geodesics/FAUST [--every 5]
//! ```

use std::path::PathBuf;
use std::time::Instant;

use bfm_eval::{score_map, Dataset, GeodesicCache, Shape};
use bfm_pipeline::{intrinsic_symmetry, MatchOptions, PreparedShape};
use clap::Parser;

#[derive(Parser)]
struct Args {
    /// Dataset folder (test_pairs.txt, vtx_5k/ with corres/*.sym.vts).
    #[arg(long)]
    dataset: PathBuf,
    /// Geodesic cache folder.
    #[arg(long)]
    cache: PathBuf,
    /// Every N-th shape of the test pairs (in order of first appearance).
    #[arg(long, default_value_t = 1)]
    every: usize,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = Args::parse();
    let dataset = Dataset::open(&args.dataset)?;
    let mut cache = GeodesicCache::new(&args.cache)?;
    let options = MatchOptions::default();
    let mut names: Vec<&str> = Vec::new();
    for pair in dataset.pairs() {
        for name in [pair.a.as_str(), pair.b.as_str()] {
            if !names.contains(&name) {
                names.push(name);
            }
        }
    }
    let (mut errors, mut seconds, mut missing) = (Vec::new(), Vec::new(), 0);
    for name in names.into_iter().step_by(args.every.max(1)) {
        let shape = dataset.load_shape(name)?;
        let Some(sym_vts) = shape.sym_vts.clone() else {
            return Err(format!("{name} has no symmetric ground truth").into());
        };
        let prepared = PreparedShape::new(&shape.mesh, &options, 'B')?;
        let start = Instant::now();
        let symmetry = intrinsic_symmetry(&prepared, &options)?;
        let elapsed = start.elapsed().as_secs_f64();
        let Some(symmetry) = symmetry else {
            println!("{name}: no orientation-reversing self-map found ({elapsed:.2} s)");
            missing += 1;
            continue;
        };
        // The self-map against the mirrored template: template point i of the shape goes
        // to point i of the mirror image.
        let mirror = Shape {
            vts: sym_vts,
            sym_vts: None,
            ..shape.clone()
        };
        let rows = cache.rows(&shape)?;
        let error = score_map(&shape, &mirror, rows, &symmetry, "symmetry")?
            .direct
            .mean;
        println!("{name}: symmetry error {error:.4} in {elapsed:.2} s");
        errors.push(error);
        seconds.push(elapsed);
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
    errors.sort_by(f64::total_cmp);
    println!(
        "{} shapes: mean error {:.4}, median {:.4}, above 0.05: {}, none found: {missing}, mean {:.2} s",
        errors.len(),
        mean(&errors),
        errors.get(errors.len() / 2).copied().unwrap_or(f64::NAN),
        errors.iter().filter(|&&e| e > 0.05).count(),
        mean(&seconds),
    );
    Ok(())
}
