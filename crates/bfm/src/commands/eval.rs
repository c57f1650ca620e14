//! `bfm eval --dataset DIR --out DIR`: runs the pipeline (or scores external maps) on a
//! benchmark's test pairs and reports geodesic errors and matching rates.

use std::path::PathBuf;

use bfm::eval::{
    check_map_files, discover_map_folders, merge_records, plot_mr_curves, read_json, run_methods,
    score_map_folders, summarize, summary_table, write_csv, write_json, CacheSource, Dataset,
    EvalError, GeodesicCache, IndexBase, Method, PairInputs, PairRecord, PairSelection, Shard,
    ShardInfo,
};
use bfm::io::write_map;

use super::paths::create_output_dir;
use super::pipeline_args::{check_pipeline, pipeline_error, PipelineArgs};
use crate::error::CliError;

/// Arguments of `bfm eval`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Dataset folder (test_pairs.txt, vtx_5k/*.off, vtx_5k/corres/*.vts).
    #[arg(long, required_unless_present = "merge")]
    dataset: Option<PathBuf>,
    /// Pairs to run: all, every:N, first:N, or a part of a split of the shapes:
    /// tuning:FILE (both shapes listed in FILE) or validation:FILE (every other pair);
    /// bench/splits/ holds the declared splits of the shared benchmarks. A+B selects B of
    /// the pairs A selects (tuning:FILE+every:4).
    #[arg(long, default_value = "all")]
    pairs: PairSelection,
    /// Methods to run, comma-separated: bfm (the pipeline as configured by the options
    /// below), bfm-init (the descriptor solve's map: no start search, no refinement),
    /// bfm-nostarts (no start search), bfm-extrinsic (every sign start, ranked by the
    /// residual of its extrinsic alignment: for animals of different species), bfm-noorient
    /// (no orientation term), bfm-balanced,
    /// bfm-exact (other recoveries), bfm-paper (the paper's BFM alone: all four descriptor
    /// families, balanced recovery, no orientation term, no refinement).
    #[arg(long, default_value = "bfm")]
    methods: String,
    /// Output folder: maps/METHOD/A_B.map, pairs.csv, pairs.json, mr.png (created with its
    /// parents if missing).
    #[arg(long)]
    out: PathBuf,
    /// Score the .map files of this folder (DIR/A_B.map or DIR/METHOD/A_B.map) instead of
    /// running the pipeline.
    #[arg(long)]
    maps: Option<PathBuf>,
    /// First vertex index of the files given with --maps (0 or 1).
    #[arg(long, default_value_t = 0, value_parser = clap::value_parser!(u8).range(0..=1))]
    base: u8,
    /// Geodesic cache folder (default: ~/.cache/bfm/geodesics/DATASET).
    #[arg(long)]
    cache: Option<PathBuf>,
    /// Fail (non-zero exit) when a method's mean direct error exceeds this value
    /// (regression check; finite and non-negative).
    #[arg(long)]
    max_mean_error: Option<f64>,
    /// Match every shape as a point cloud: its vertices alone, in a shuffled order (the
    /// same for the same shape name). The maps are written and scored on the meshes'
    /// vertices, so the errors compare with those of the meshes.
    #[arg(long)]
    as_clouds: bool,
    /// Run only slice I of N (0 ≤ I < N) of the selected pairs, for a batch scheduler (a
    /// Slurm job array: `--shard $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT`); the output
    /// folder also gets shard.json, and `--merge` combines the slices' folders.
    #[arg(long)]
    shard: Option<Shard>,
    /// Combine the output folders of the slices of one `--shard` run into --out: the maps,
    /// pairs.csv, pairs.json, mr.png and the summary of the unsharded run.
    #[arg(long, num_args = 1.., value_name = "DIR", conflicts_with_all = ["dataset", "maps", "shard", "as_clouds"])]
    merge: Vec<PathBuf>,
    #[command(flatten)]
    pipeline: PipelineArgs,
}

/// Runs the evaluation and writes its reports. The options, the methods, every shape and
/// map file of the selected pairs and the output folder are checked before any geodesic
/// distance or match is computed.
pub fn run(args: &Args) -> Result<(), CliError> {
    if let Some(limit) = args.max_mean_error {
        if !(limit.is_finite() && limit >= 0.0) {
            return Err(CliError::Invalid(format!(
                "--max-mean-error {limit} must be a finite non-negative error"
            )));
        }
    }
    if !args.merge.is_empty() {
        return merge(args);
    }
    let dataset_dir = args
        .dataset
        .as_deref()
        .expect("clap requires --dataset without --merge");
    let methods = match &args.maps {
        Some(_) => Vec::new(),
        None => methods(args)?,
    };
    let dataset = Dataset::open(dataset_dir)?;
    let selected = args.pairs.select(dataset.pairs());
    if selected.is_empty() {
        return Err(CliError::Invalid(format!(
            "--pairs {} selects no pair of {}",
            args.pairs,
            dataset_dir.display()
        )));
    }
    let pairs = match args.shard {
        Some(shard) if shard.count > selected.len() => {
            return Err(CliError::Invalid(format!(
                "--shard {shard}: the {} selected pairs cannot fill {} slices",
                selected.len(),
                shard.count
            )))
        }
        Some(shard) => shard.slice(&selected).to_vec(),
        None => selected.clone(),
    };
    let folders = match &args.maps {
        Some(maps) => {
            let folders = discover_map_folders(maps)?;
            check_map_files(&pairs, &folders)?;
            folders
        }
        None => Vec::new(),
    };
    // The maps' scoring loads its shapes itself (all before any distance).
    let inputs = if methods.is_empty() {
        None
    } else {
        Some(PairInputs::load(&dataset, &pairs, args.as_clouds)?)
    };
    if let Some(inputs) = &inputs {
        for method in &methods {
            for pair in &pairs {
                check_pipeline(
                    (inputs.input(&pair.a), inputs.path(&pair.a)),
                    (inputs.input(&pair.b), inputs.path(&pair.b)),
                    &method.options,
                )?;
            }
        }
    }
    create_output_dir(&args.out, "--out")?;
    for method in &methods {
        create_output_dir(&args.out.join("maps").join(&method.name), "--out")?;
    }
    let cache_dir = args
        .cache
        .clone()
        .unwrap_or_else(|| GeodesicCache::default_dir(&dataset.name()));
    let mut cache = GeodesicCache::new(&cache_dir)?;
    let warn_dir = cache_dir.clone();
    cache.on_event(move |event| {
        if let CacheSource::Recomputed(why) = &event.source {
            eprintln!(
                "bfm eval: warning: geodesic cache {}: {why}; recomputed",
                warn_dir
                    .join(format!("{}.geodesic.bin", event.shape))
                    .display()
            );
        }
    });
    eprintln!(
        "bfm eval: {} pairs of {} (geodesic cache: {})",
        pairs.len(),
        dataset.name(),
        cache_dir.display()
    );
    let started = std::time::Instant::now();
    let records = match &inputs {
        None => {
            let base = if args.base == 1 {
                IndexBase::One
            } else {
                IndexBase::Zero
            };
            score_map_folders(&dataset, &pairs, &folders, base, &mut cache, report_pair)?
        }
        Some(inputs) => {
            let maps = args.out.join("maps");
            run_methods(inputs, &pairs, &methods, &mut cache, |record, map| {
                let file = maps.join(&record.method).join(record.pair.map_file_name());
                write_map(&file, map).map_err(EvalError::from)?;
                report_pair(record);
                Ok(())
            })
            .map_err(|e| match e {
                EvalError::Pipeline { a, b, source } => pipeline_error(source, &a, &b),
                other => other.into(),
            })?
        }
    };
    let seconds = started.elapsed().as_secs_f64();
    eprintln!(
        "bfm eval: {} maps in {seconds:.1} s ({:.2} pairs per second)",
        records.len(),
        records.len() as f64 / seconds
    );
    let title = match args.shard {
        Some(shard) => {
            ShardInfo {
                dataset: dataset.name().to_string(),
                selection: args.pairs.to_string(),
                pairs: selected.len(),
                shard,
            }
            .write(&args.out)?;
            format!("{}: {} pairs, slice {shard}", dataset.name(), pairs.len())
        }
        None => format!("{}: {} pairs", dataset.name(), pairs.len()),
    };
    report(args, &records, &title)
}

/// Writes pairs.csv, pairs.json and mr.png, prints the summary and applies
/// `--max-mean-error`.
fn report(args: &Args, records: &[PairRecord], title: &str) -> Result<(), CliError> {
    write_csv(args.out.join("pairs.csv"), records)?;
    write_json(args.out.join("pairs.json"), records)?;
    plot_mr_curves(args.out.join("mr.png"), title, records)?;
    print!("{}", summary_table(records));
    println!("wrote {}/pairs.csv, pairs.json, mr.png", args.out.display());
    match args.max_mean_error {
        Some(limit) => check_regression(records, limit),
        None => Ok(()),
    }
}

/// `--merge DIR...`: the slices' records in the unsharded order, their maps copied.
fn merge(args: &Args) -> Result<(), CliError> {
    let mut parts = Vec::with_capacity(args.merge.len());
    for dir in &args.merge {
        if dir == &args.out {
            return Err(CliError::Invalid(format!(
                "--out {} is one of the folders to merge: give another",
                dir.display()
            )));
        }
        let info = ShardInfo::read(dir)?;
        let records = read_json(dir.join("pairs.json"))?;
        parts.push((dir.clone(), info, records));
    }
    let (info, records) = merge_records(parts)?;
    create_output_dir(&args.out, "--out")?;
    for dir in &args.merge {
        copy_maps(&dir.join("maps"), &args.out.join("maps"))?;
    }
    eprintln!(
        "bfm eval: merged {} slices: {} pairs of {}",
        args.merge.len(),
        info.pairs,
        info.dataset
    );
    let title = format!("{}: {} pairs", info.dataset, info.pairs);
    report(args, &records, &title)
}

/// Copies `from/METHOD/*.map` into `to/METHOD/` (nothing when `from` does not exist: a run
/// of `--maps` writes no maps).
fn copy_maps(from: &std::path::Path, to: &std::path::Path) -> Result<(), CliError> {
    let Ok(methods) = std::fs::read_dir(from) else {
        return Ok(());
    };
    let failed = |path: &std::path::Path, e: std::io::Error| {
        CliError::Invalid(format!("{}: {e}", path.display()))
    };
    for method in methods {
        let method = method.map_err(|e| failed(from, e))?.path();
        if !method.is_dir() {
            continue;
        }
        let target = to.join(method.file_name().expect("a folder entry has a name"));
        create_output_dir(&target, "--out")?;
        for map in std::fs::read_dir(&method).map_err(|e| failed(&method, e))? {
            let map = map.map_err(|e| failed(&method, e))?.path();
            if map.extension().is_some_and(|e| e == "map") {
                let name = map.file_name().expect("a file has a name");
                std::fs::copy(&map, target.join(name)).map_err(|e| failed(&map, e))?;
            }
        }
    }
    Ok(())
}

/// The methods of `--methods` with their options.
fn methods(args: &Args) -> Result<Vec<Method>, CliError> {
    let base = args.pipeline.options()?;
    let methods: Vec<Method> = args
        .methods
        .split(',')
        .map(str::trim)
        .filter(|m| !m.is_empty())
        .map(|m| Method::named(m, &base))
        .collect::<Result<_, EvalError>>()?;
    if methods.is_empty() {
        return Err(CliError::Invalid("--methods names no method".into()));
    }
    Ok(methods)
}

/// Fails when some method's mean direct error is above `limit`.
fn check_regression(records: &[PairRecord], limit: f64) -> Result<(), CliError> {
    for summary in summarize(records) {
        if summary.mean_direct.is_nan() || summary.mean_direct > limit {
            return Err(CliError::Invalid(format!(
                "regression: {} has mean direct error {:.4} over {} pairs, above the limit {limit}",
                summary.method, summary.mean_direct, summary.pairs
            )));
        }
        println!(
            "regression check: {} mean direct error {:.4} <= {limit}",
            summary.method, summary.mean_direct
        );
    }
    Ok(())
}

/// One progress line per scored pair on stderr.
fn report_pair(record: &PairRecord) {
    let seconds = record
        .total_seconds()
        .map_or_else(String::new, |s| format!(" in {s:.2} s"));
    eprintln!(
        "  {:<14} {} → {}: direct {:.4}{}",
        record.method, record.pair.a, record.pair.b, record.score.direct.mean, seconds
    );
}
