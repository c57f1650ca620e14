//! The paper's Fig. 2 experiment: how well each point-map recovery method turns the
//! ground-truth functional map into a point map, as the basis grows.
//!
//! ```text
//! cargo run --release --example gt_recovery -- --dataset DIR --class NAME --out FILE.csv
//!     [--ks 10,20,30,40,50,75,100,150,200,300] [--laplacians cws,ancws]
//!     [--recoveries nn,balanced,exact] [--pairs all|every:N|first:N]
//!     [--beta B] [--cache DIR] [--plot FILE.png]
//! ```
//!
//! For every test pair `A B` of the dataset whose shapes both belong to class `NAME` (the
//! name without its trailing digits, e.g. `cat` for `cat0`): the first `max(ks)`
//! eigenfunctions of both shapes for each discretization; for each `k`, the functional map
//! fitted to the ground truth, `C = Φ_A⁺ Π Φ_B` over the template points
//! (`bfm_fmap::fmap_from_correspondences`); the point map A → B recovered from `C` by each
//! method; its mean geodesic error on B over the template points, divided by `sqrt(area B)`.
//! The CSV has one row per (k, laplacian, recovery): `k,laplacian,recovery,ave`, AVE being the
//! mean error over all pairs, then `pairs` and `many_to_one` (mean number of vertices of A
//! sharing their image with another). The PNG (default: the CSV's path with `.png`) plots AVE
//! against k. Geodesic rows of the targets are cached in `--cache` (default
//! `target/gt-recovery-geodesics`), the same files `bfm eval --cache` uses.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

use bfm_assign::Balanced;
use bfm_eval::{
    load_pair_shapes, score_map, Curve, Dataset, GeodesicCache, LegendCorner, LinePlot, Pair,
    PairSelection, Shape,
};
use bfm_fmap::fmap_from_correspondences;
use bfm_fmap::ndarray::s;
use bfm_pipeline::{LaplacianKind, Recovery, RecoveryKind};
use bfm_spectral::{Basis, Eigensolver, ShiftInvertLanczos, SpectralBasis};
use clap::Parser;
use rayon::prelude::*;

/// Command-line arguments.
#[derive(Parser)]
#[command(about = "AVE of nn / balanced / exact recovery from the ground-truth functional map")]
struct Args {
    /// Dataset folder (vtx_5k/, vtx_5k/corres/, test_pairs.txt).
    #[arg(long)]
    dataset: PathBuf,
    /// Shape class: the test pairs whose two shapes are NAME followed by digits.
    #[arg(long)]
    class: String,
    /// Output CSV.
    #[arg(long)]
    out: PathBuf,
    /// Basis sizes.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "10,20,30,40,50,75,100,150,200,300"
    )]
    ks: Vec<usize>,
    /// Discretizations (cws, ancws, intrinsic).
    #[arg(long, value_delimiter = ',', default_value = "cws,ancws")]
    laplacians: Vec<LaplacianKind>,
    /// Recovery methods (nn, balanced, exact).
    #[arg(long, value_delimiter = ',', default_value = "nn,balanced,exact")]
    recoveries: Vec<RecoveryKind>,
    /// Which of the class's test pairs to use.
    #[arg(long, default_value = "all")]
    pairs: PairSelection,
    /// β of the balanced recovery (default: `Balanced::default()`'s).
    #[arg(long)]
    beta: Option<f64>,
    /// Cache folder of geodesic rows.
    #[arg(long, default_value = "target/gt-recovery-geodesics")]
    cache: PathBuf,
    /// Output PNG (default: the CSV's path with extension .png).
    #[arg(long)]
    plot: Option<PathBuf>,
}

/// The mean error and many-to-one count of one recovered map.
#[derive(Clone, Copy)]
struct Outcome {
    error: f64,
    many_to_one: f64,
}

/// One CSV row: an average over pairs.
type Key = (usize, LaplacianKind, RecoveryKind);

fn main() {
    if let Err(message) = run(Args::parse()) {
        eprintln!("gt_recovery: {message}");
        std::process::exit(1);
    }
}

/// `true` if `name` is `class` followed by one or more digits.
fn in_class(name: &str, class: &str) -> bool {
    name.strip_prefix(class)
        .is_some_and(|rest| !rest.is_empty() && rest.bytes().all(|b| b.is_ascii_digit()))
}

fn recovery(kind: RecoveryKind, beta: Option<f64>) -> Recovery {
    match (kind, beta) {
        (RecoveryKind::Balanced, Some(beta)) => Recovery::custom(Balanced {
            beta,
            ..Balanced::default()
        }),
        _ => Recovery::of(kind),
    }
}

fn run(args: Args) -> Result<(), String> {
    let k_max = *args.ks.iter().max().ok_or("--ks is empty")?;
    if args.ks.contains(&0) {
        return Err("--ks: every k must be at least 1".into());
    }
    let dataset = Dataset::open(&args.dataset).map_err(|e| e.to_string())?;
    let class_pairs: Vec<Pair> = dataset
        .pairs()
        .iter()
        .filter(|p| in_class(&p.a, &args.class) && in_class(&p.b, &args.class))
        .cloned()
        .collect();
    let pairs = args.pairs.select(&class_pairs);
    if pairs.is_empty() {
        return Err(format!(
            "no test pair of {} has two shapes of class {:?}",
            dataset.root().display(),
            args.class
        ));
    }
    let shapes = load_pair_shapes(&dataset, &pairs).map_err(|e| e.to_string())?;
    println!(
        "{} pairs of class {:?} ({} shapes), k up to {k_max}",
        pairs.len(),
        args.class,
        shapes.len()
    );

    let start = Instant::now();
    let mut bases: BTreeMap<(LaplacianKind, &str), SpectralBasis> = BTreeMap::new();
    for &laplacian in &args.laplacians {
        for (name, shape) in &shapes {
            bases.insert((laplacian, name.as_str()), basis(shape, laplacian, k_max)?);
        }
    }
    println!("bases: {:.1} s", start.elapsed().as_secs_f64());

    let methods: Vec<(RecoveryKind, Recovery)> = args
        .recoveries
        .iter()
        .map(|&kind| (kind, recovery(kind, args.beta)))
        .collect();
    let mut by_target: BTreeMap<&str, Vec<&Pair>> = BTreeMap::new();
    for pair in &pairs {
        by_target.entry(pair.b.as_str()).or_default().push(pair);
    }
    let mut cache = GeodesicCache::new(&args.cache).map_err(|e| e.to_string())?;
    let mut outcomes: BTreeMap<Key, Vec<Outcome>> = BTreeMap::new();
    for (target, target_pairs) in by_target {
        let shape_b = &shapes[target];
        let rows = cache.rows(shape_b).map_err(|e| e.to_string())?;
        let mut jobs: Vec<(&Pair, LaplacianKind, usize)> = Vec::new();
        for &pair in &target_pairs {
            for &laplacian in &args.laplacians {
                jobs.extend(args.ks.iter().map(|&k| (pair, laplacian, k)));
            }
        }
        // The least-squares fits call LAPACK, which must not run on several threads at
        // once (OpenBLAS 0.3.21's threaded dgetrf crashes then): fitted first, in order.
        let fits: Vec<_> = jobs
            .iter()
            .map(|&(pair, laplacian, k)| {
                fmap_from_correspondences(
                    &bases[&(laplacian, target)],
                    &bases[&(laplacian, pair.a.as_str())],
                    &shape_b.vts,
                    &shapes[&pair.a].vts,
                    k,
                    k,
                )
                .map_err(|e| format!("{pair}: {e}"))
            })
            .collect::<Result<_, String>>()?;
        let results: Vec<Vec<(Key, Outcome)>> = jobs
            .par_iter()
            .zip(&fits)
            .map(|(&(pair, laplacian, k), c)| {
                let shape_a = &shapes[&pair.a];
                let basis_a = &bases[&(laplacian, pair.a.as_str())];
                let basis_b = &bases[&(laplacian, target)];
                let phi_a = basis_a.eigenvectors().slice_move(s![.., ..k]);
                let phi_b = basis_b.eigenvectors().slice_move(s![.., ..k]);
                methods
                    .iter()
                    .map(|(kind, method)| {
                        let t = method
                            .method()
                            .recover(phi_b, phi_a, c.view())
                            .map_err(|e| format!("{pair}, {} at k = {k}: {e}", kind.name()))?;
                        let score = score_map(shape_a, shape_b, rows, &t, &pair.to_string())
                            .map_err(|e| e.to_string())?;
                        Ok((
                            (k, laplacian, *kind),
                            Outcome {
                                error: score.direct.mean,
                                many_to_one: t.many_to_one() as f64,
                            },
                        ))
                    })
                    .collect()
            })
            .collect::<Result<_, String>>()?;
        for (key, outcome) in results.into_iter().flatten() {
            outcomes.entry(key).or_default().push(outcome);
        }
        println!(
            "target {target}: {} pairs done, {:.1} s",
            target_pairs.len(),
            start.elapsed().as_secs_f64()
        );
    }

    write_outputs(&args, &outcomes)?;
    report_balanced_vs_nn(&args, &outcomes);
    Ok(())
}

/// The first `k` eigenpairs of `shape` under `laplacian`.
fn basis(shape: &Shape, laplacian: LaplacianKind, k: usize) -> Result<SpectralBasis, String> {
    let operator = laplacian
        .discretization()
        .assemble(&shape.mesh)
        .map_err(|e| format!("{}: {e}", shape.name))?;
    ShiftInvertLanczos::default()
        .solve(&operator, k)
        .map_err(|e| format!("{} ({} eigenpairs): {e}", shape.name, k))
}

fn mean(values: impl Iterator<Item = f64>) -> f64 {
    let (sum, n) = values.fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    sum / n as f64
}

fn write_outputs(args: &Args, outcomes: &BTreeMap<Key, Vec<Outcome>>) -> Result<(), String> {
    let mut csv = String::from("k,laplacian,recovery,ave,pairs,many_to_one\n");
    let mut curves: BTreeMap<(LaplacianKind, RecoveryKind), Vec<(f64, f64)>> = BTreeMap::new();
    println!(
        "{:>5} {:>10} {:>9} {:>9} {:>12}",
        "k", "laplacian", "recovery", "AVE", "many-to-one"
    );
    for (&(k, laplacian, recovery), list) in outcomes {
        let ave = mean(list.iter().map(|o| o.error));
        let m2o = mean(list.iter().map(|o| o.many_to_one));
        let _ = writeln!(
            csv,
            "{k},{},{},{ave:.6},{},{m2o:.1}",
            laplacian.name(),
            recovery.name(),
            list.len()
        );
        println!(
            "{k:>5} {:>10} {:>9} {ave:>9.5} {m2o:>12.1}",
            laplacian.name(),
            recovery.name()
        );
        curves
            .entry((laplacian, recovery))
            .or_default()
            .push((k as f64, ave));
    }
    std::fs::write(&args.out, csv).map_err(|e| format!("{}: {e}", args.out.display()))?;
    let y_max = curves
        .values()
        .flatten()
        .map(|&(_, y)| y)
        .fold(0.0f64, f64::max);
    let plot = LinePlot {
        title: format!(
            "{}: recovery from the ground-truth functional map",
            args.class
        ),
        x_desc: "number of basis functions k".into(),
        y_desc: "AVE (mean geodesic error / sqrt(area))".into(),
        x_range: (0.0, *args.ks.iter().max().unwrap_or(&1) as f64),
        y_range: (0.0, (1.1 * y_max).max(1e-6)),
        curves: curves
            .into_iter()
            .map(|((laplacian, recovery), mut points)| {
                points.sort_by(|a, b| a.0.total_cmp(&b.0));
                Curve {
                    label: format!("{} {}", laplacian.name(), recovery.name()),
                    points,
                }
            })
            .collect(),
        legend: LegendCorner::UpperRight,
    };
    let png = args
        .plot
        .clone()
        .unwrap_or_else(|| args.out.with_extension("png"));
    plot.write_png(&png).map_err(|e| e.to_string())?;
    println!("wrote {} and {}", args.out.display(), png.display());
    Ok(())
}

/// Prints, per discretization, whether balanced is at most nearest neighbour at every
/// k ≤ 100 (the paper's claim).
fn report_balanced_vs_nn(args: &Args, outcomes: &BTreeMap<Key, Vec<Outcome>>) {
    let ave = |key: &Key| outcomes.get(key).map(|l| mean(l.iter().map(|o| o.error)));
    for &laplacian in &args.laplacians {
        let worse: Vec<usize> = args
            .ks
            .iter()
            .copied()
            .filter(|&k| k <= 100)
            .filter(|&k| {
                match (
                    ave(&(k, laplacian, RecoveryKind::Balanced)),
                    ave(&(k, laplacian, RecoveryKind::Nn)),
                ) {
                    (Some(b), Some(n)) => b > n,
                    _ => false,
                }
            })
            .collect();
        println!(
            "{}: balanced ≤ nn at every k ≤ 100: {}",
            laplacian.name(),
            if worse.is_empty() {
                "yes".to_string()
            } else {
                format!("no (k = {worse:?})")
            }
        );
    }
}
