//! The extrinsic alignment refinement (`bfm_refine::ExtrinsicAlignment`) applied to the maps
//! of a folder, scored before and after against the ground truth: how much it changes maps
//! that another method made, for a grid of its parameters.
//!
//! ```text
//! cargo run --release --example extrinsic_refine -- --dataset ../shared/data/SMAL_r_train \
//!     --maps out/eval/maps/bfm --pairs tuning:bench/splits/SMAL_r_train.tuning.txt \
//!     --cache ~/.cache/bfm/geodesics/SMAL_r_train --weights 0.5,1,2 --deform 0,10,20
//! ```
//! Both shapes are centred and scaled to unit area, their bases are the first `--k`
//! eigenfunctions of the area-normalized cotangent Laplacian. Prints, per parameter
//! setting, the mean and median direct error over the pairs and the number of pairs made
//! better and worse by more than 0.01.

use std::path::PathBuf;

use bfm_eval::{score_map, Dataset, GeodesicCache, PairSelection};
use bfm_io::IndexBase;
use bfm_laplace::{AreaNormalizedCotangent, Discretization};
use bfm_refine::ExtrinsicAlignment;
use bfm_spectral::{Eigensolver, ShiftInvertLanczos, SpectralBasis};
use clap::Parser;

#[derive(Parser)]
struct Args {
    /// Dataset folder (test_pairs.txt, vtx_5k/).
    #[arg(long)]
    dataset: PathBuf,
    /// Folder of 0-based A_B.map files.
    #[arg(long)]
    maps: PathBuf,
    /// Pairs: all, every:N, first:N, tuning:FILE or validation:FILE.
    #[arg(long, default_value = "all")]
    pairs: PairSelection,
    /// Geodesic cache folder.
    #[arg(long)]
    cache: PathBuf,
    /// Basis size.
    #[arg(long, default_value_t = 100)]
    k: usize,
    /// Position weights to try, comma-separated.
    #[arg(long, default_value = "1", value_delimiter = ',')]
    weights: Vec<f64>,
    /// Final deformation basis sizes to try, comma-separated.
    #[arg(long, default_value = "20", value_delimiter = ',')]
    deform: Vec<usize>,
    /// Iterations.
    #[arg(long, default_value_t = 6)]
    iterations: usize,
}

fn basis(mesh: &bfm_mesh::TriMesh, k: usize) -> Result<SpectralBasis, String> {
    let op = AreaNormalizedCotangent::default()
        .assemble(mesh)
        .map_err(|e| e.to_string())?;
    ShiftInvertLanczos::default()
        .solve(&op, k)
        .map_err(|e| e.to_string())
}

fn positions(mesh: &bfm_mesh::TriMesh) -> Vec<[f64; 3]> {
    mesh.vertices().iter().map(|p| [p.x, p.y, p.z]).collect()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = Args::parse();
    let dataset = Dataset::open(&args.dataset)?;
    let mut cache = GeodesicCache::new(&args.cache)?;
    let settings: Vec<(f64, usize)> = args
        .weights
        .iter()
        .flat_map(|&w| args.deform.iter().map(move |&d| (w, d)))
        .collect();
    let mut errors = vec![Vec::new(); settings.len() + 1];
    for pair in args.pairs.select(dataset.pairs()) {
        let a = dataset.load_shape(&pair.a)?;
        let b = dataset.load_shape(&pair.b)?;
        let path = args.maps.join(format!("{}_{}.map", pair.a, pair.b));
        let map = bfm_io::read_map(&path, IndexBase::Zero, Some(b.mesh.n_vertices()))?;
        let (na, nb) = (a.mesh.area_normalized(), b.mesh.area_normalized());
        let (ba, bb) = rayon::join(|| basis(&na, args.k), || basis(&nb, args.k));
        let (ba, bb) = (ba?, bb?);
        let (xa, xb) = (positions(&na), positions(&nb));
        let rows = cache.rows(&b)?.clone();
        let before = score_map(&a, &b, &rows, &map, &pair.a)?.direct.mean;
        errors[0].push(before);
        let mut line = format!("{} → {}: {before:.4}", pair.a, pair.b);
        for (s, &(weight, k_deform)) in settings.iter().enumerate() {
            let align = ExtrinsicAlignment {
                k: args.k,
                k_deform,
                weight,
                iterations: args.iterations,
            };
            let refined = align.refine(&bb, &ba, &xb, &xa, &map)?;
            let after = score_map(&a, &b, &rows, &refined.t, &pair.a)?.direct.mean;
            errors[s + 1].push(after);
            line += &format!("  w{weight}/d{k_deform} {after:.4}");
        }
        println!("{line}");
    }
    let summary = |e: &[f64]| {
        let mut sorted = e.to_vec();
        sorted.sort_by(f64::total_cmp);
        let mean = e.iter().sum::<f64>() / e.len().max(1) as f64;
        (
            mean,
            sorted.get(sorted.len() / 2).copied().unwrap_or(f64::NAN),
        )
    };
    let (mean, median) = summary(&errors[0]);
    println!("start:           mean {mean:.4} median {median:.4}");
    for (s, &(weight, k_deform)) in settings.iter().enumerate() {
        let (mean, median) = summary(&errors[s + 1]);
        let better = errors[s + 1]
            .iter()
            .zip(&errors[0])
            .filter(|(a, b)| **a < **b - 0.01)
            .count();
        let worse = errors[s + 1]
            .iter()
            .zip(&errors[0])
            .filter(|(a, b)| **a > **b + 0.01)
            .count();
        println!("w {weight:4} d {k_deform:3}: mean {mean:.4} median {median:.4} better {better} worse {worse}");
    }
    Ok(())
}
