//! Scores a folder of published maps on a dataset and writes the reports.
//!
//! ```sh
//! cargo run --release -p bfm-eval --example score_published -- \
//!     DATASET_DIR MAPS_DIR SELECTION CACHE_DIR OUT_DIR [BASE]
//! # e.g. ../shared/data/TOSCA_Isometric out/wks_maps every:10 out/geo-cache out/eval-out 1
//! ```
//!
//! `MAPS_DIR` holds `A_B.map` files or one subfolder per method; `BASE` is the index base
//! of the map files (1 for the published maps, the default).

use std::path::PathBuf;
use std::time::Instant;

use bfm_eval::{
    discover_map_folders, plot_mr_curves, score_map_folders, summary_table, write_csv, write_json,
    Dataset, GeodesicCache, IndexBase, PairSelection,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() < 5 {
        return Err(
            "usage: score_published DATASET_DIR MAPS_DIR SELECTION CACHE_DIR OUT_DIR [BASE]".into(),
        );
    }
    let base = match args.get(5).map(String::as_str) {
        None | Some("1") => IndexBase::One,
        Some("0") => IndexBase::Zero,
        Some(other) => return Err(format!("BASE must be 0 or 1, not `{other}`").into()),
    };
    let start = Instant::now();
    let dataset = Dataset::open(&args[0])?;
    let selection: PairSelection = args[2].parse()?;
    let pairs = selection.select(dataset.pairs());
    let folders = discover_map_folders(&args[1])?;
    let mut cache = GeodesicCache::new(&args[3])?;
    let out = PathBuf::from(&args[4]);
    std::fs::create_dir_all(&out)?;
    println!(
        "{}: {} of {} pairs ({selection}), {} method(s)",
        dataset.name(),
        pairs.len(),
        dataset.pairs().len(),
        folders.len()
    );
    let records = score_map_folders(&dataset, &pairs, &folders, base, &mut cache, |r| {
        println!(
            "  {:<16} {:>10} -> {:<10} direct {:.4}",
            r.method, r.pair.a, r.pair.b, r.score.direct.mean
        )
    })?;
    for e in cache
        .events()
        .iter()
        .filter(|e| e.source != bfm_eval::CacheSource::Memory)
    {
        println!(
            "  geodesic rows {:<10} {:>5} rows  {:>7.2} s  {}",
            e.shape, e.rows, e.seconds, e.source
        );
    }
    let stem = dataset.name();
    write_csv(out.join(format!("{stem}.csv")), &records)?;
    write_json(out.join(format!("{stem}.json")), &records)?;
    plot_mr_curves(
        out.join(format!("{stem}_mr.png")),
        &format!("{stem} ({selection}): matching rate, direct error"),
        &records,
    )?;
    print!("{}", summary_table(&records));
    println!("total {:.2} s", start.elapsed().as_secs_f64());
    Ok(())
}
