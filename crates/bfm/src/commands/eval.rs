//! `bfm eval --dataset DIR --out DIR`: runs the pipeline (or scores external maps) on a
//! benchmark's test pairs and reports geodesic errors and matching rates.

use std::collections::HashMap;
use std::path::PathBuf;

use bfm::eval::{
    check_map_files, discover_map_folders, load_pair_shapes, merge_records, plot_mr_curves,
    read_json, score_map, score_map_folders, summarize, summary_table, write_csv, write_json,
    CacheSource, Dataset, GeodesicCache, IndexBase, Pair, PairRecord, PairSelection, Shape, Shard,
    ShardInfo,
};
use bfm::io::write_map;
use bfm::mesh::ShapeRef;
use bfm::pipeline::{match_shapes, MatchOptions, Preset, Silent};
use bfm::shapes::VertexCloud;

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
    let shapes = if methods.is_empty() {
        HashMap::new()
    } else {
        load_pair_shapes(&dataset, &pairs)?
    };
    let clouds: HashMap<String, VertexCloud> = if args.as_clouds {
        shapes
            .iter()
            .map(|(name, shape)| (name.clone(), VertexCloud::new(&shape.mesh, name_seed(name))))
            .collect()
    } else {
        HashMap::new()
    };
    let inputs = Inputs {
        shapes: &shapes,
        clouds: &clouds,
    };
    for (_, options) in &methods {
        for pair in &pairs {
            check_pipeline(
                (inputs.shape(&pair.a), &dataset.mesh_path(&pair.a)),
                (inputs.shape(&pair.b), &dataset.mesh_path(&pair.b)),
                options,
            )?;
        }
    }
    create_output_dir(&args.out, "--out")?;
    for (name, _) in &methods {
        create_output_dir(&args.out.join("maps").join(name), "--out")?;
    }
    let cache_dir = args
        .cache
        .clone()
        .unwrap_or_else(|| default_cache(&dataset));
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
    let records = if args.maps.is_some() {
        let base = if args.base == 1 {
            IndexBase::One
        } else {
            IndexBase::Zero
        };
        score_map_folders(&dataset, &pairs, &folders, base, &mut cache, report_pair)?
    } else {
        run_methods(args, &dataset, &pairs, &inputs, &methods, &mut cache)?
    };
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
fn methods(args: &Args) -> Result<Vec<(String, MatchOptions)>, CliError> {
    let base = args.pipeline.options()?;
    let methods: Vec<(String, MatchOptions)> = args
        .methods
        .split(',')
        .map(str::trim)
        .filter(|m| !m.is_empty())
        .map(|m| Ok((m.to_string(), preset(m, &base)?)))
        .collect::<Result<_, CliError>>()?;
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

/// The shapes of the selected pairs, and their vertex clouds when they are matched as
/// clouds (`--as-clouds`).
struct Inputs<'a> {
    shapes: &'a HashMap<String, Shape>,
    clouds: &'a HashMap<String, VertexCloud>,
}

impl Inputs<'_> {
    /// What the matcher is given for the shape `name`: its cloud, or its mesh.
    fn shape(&self, name: &str) -> ShapeRef<'_> {
        match self.clouds.get(name) {
            Some(cloud) => ShapeRef::Cloud(&cloud.cloud),
            None => ShapeRef::Mesh(&self.shapes[name].mesh),
        }
    }

    /// A map from the matcher (on the points of the clouds, or on the vertices) on the
    /// vertices of the meshes.
    fn vertex_map(&self, a: &str, b: &str, map: &[usize]) -> Vec<u32> {
        let map: Vec<u32> = map.iter().map(|&v| v as u32).collect();
        match (self.clouds.get(a), self.clouds.get(b)) {
            (Some(a), Some(b)) => a.to_vertex_map(&map, b),
            _ => map,
        }
    }
}

/// A seed of the shuffled order of the shape `name` (FNV-1a of the name).
fn name_seed(name: &str) -> u64 {
    name.bytes().fold(0xcbf2_9ce4_8422_2325, |hash, byte| {
        (hash ^ u64::from(byte)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// Runs every method on every pair and scores the maps.
fn run_methods(
    args: &Args,
    dataset: &Dataset,
    pairs: &[Pair],
    inputs: &Inputs<'_>,
    methods: &[(String, MatchOptions)],
    cache: &mut GeodesicCache,
) -> Result<Vec<PairRecord>, CliError> {
    let mut records = Vec::new();
    for (name, options) in methods {
        let dir = args.out.join("maps").join(name);
        for pair in pairs {
            let (a, b) = (&inputs.shapes[&pair.a], &inputs.shapes[&pair.b]);
            let (shape_a, shape_b) = (inputs.shape(&pair.a), inputs.shape(&pair.b));
            let result = match_shapes(shape_a, shape_b, options, &mut Silent).map_err(|e| {
                pipeline_error(e, &dataset.mesh_path(&pair.a), &dataset.mesh_path(&pair.b))
            })?;
            let map = inputs.vertex_map(&pair.a, &pair.b, &result.map);
            let file = dir.join(pair.map_file_name());
            write_map(&file, &map)?;
            let rows = cache.rows(b)?;
            let record = PairRecord {
                method: name.clone(),
                pair: pair.clone(),
                score: score_map(a, b, rows, &map, &file.display().to_string())?,
                seconds: result
                    .timings
                    .stages
                    .iter()
                    .map(|(stage, s)| (stage.name().to_string(), *s))
                    .collect(),
            };
            report_pair(&record);
            records.push(record);
        }
    }
    Ok(records)
}

/// The options of a named method (`bfm`, or `bfm-` and a [`Preset`]'s name), derived from
/// the configured pipeline.
fn preset(name: &str, base: &MatchOptions) -> Result<MatchOptions, CliError> {
    let preset = match name {
        "bfm" => Ok(Preset::Default),
        other => other
            .strip_prefix("bfm-")
            .filter(|p| *p != "default")
            .and_then(|p| p.parse::<Preset>().ok())
            .ok_or_else(|| {
                let names: Vec<String> = Preset::ALL
                    .iter()
                    .filter(|&&p| p != Preset::Default)
                    .map(|p| format!("bfm-{p}"))
                    .collect();
                CliError::Invalid(format!(
                    "unknown method {other:?}: expected bfm, {}",
                    names.join(", ")
                ))
            }),
    }?;
    Ok(preset.apply(base))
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

fn default_cache(dataset: &Dataset) -> PathBuf {
    let home = std::env::var_os("XDG_CACHE_HOME")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cache")))
        .unwrap_or_else(std::env::temp_dir);
    home.join("bfm").join("geodesics").join(dataset.name())
}
