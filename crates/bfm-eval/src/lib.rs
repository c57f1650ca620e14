//! # bfm-eval
//!
//! The evaluation harness of the shape-correspondence benchmarks (TOSCA_Isometric, FAUST,
//! in the layout of Ren et al. 2018): datasets, pair selections, cached geodesic
//! distances, the error metric, external map folders and the reports (CSV, JSON, summary
//! table, matching-rate PNG).
//!
//! ## The metric
//!
//! For a point map `T: A → B` (`T[v]` the 0-based vertex of `B` for vertex `v` of `A`) and
//! each template point `i` of the ground truth, with `a_i = A.vts.target(i)` and `b_i = B.vts.target(i)`:
//!
//! ```text
//! err_i = d_B(T(a_i), b_i) / sqrt(area(B))
//! ```
//!
//! where `d_B` is the geodesic distance on `B`, computed by default fast marching
//! ([`bfm_geodesic::FastMarching`]) from every distinct ground-truth vertex of `B` (rows
//! cached on disk by [`GeodesicCache`]). The **direct error** of the map is the mean of
//! `err_i` over template points. The **symmetric-aware error** takes per point
//! `min(err_i, d_B(T(a_i), B.sym_vts.target(i)) / sqrt(area(B)))` (the mirrored template also
//! counts as correct) and is reported separately, never instead of the direct error.
//! The **matching rate** `MR(r)` is the fraction of points with `err_i ≤ r`, reported at
//! [`MR_RADII`] (0, 0.025, 0.05, 0.1, 0.25) and on a curve of [`CURVE_POINTS`] radii
//! over `[0, 0.25]`. Aggregates over pairs ([`summarize`]) are means over pairs of these
//! per-pair values.
//!
//! ## Workflow
//!
//! [`Dataset::open`] → [`PairSelection`] on [`Dataset::pairs`] → per pair
//! [`Dataset::load_shape`], [`GeodesicCache::rows`] of the target, [`score_map`] →
//! [`PairRecord`]s → [`write_csv`], [`write_json`], [`summary_table`], [`plot_mr_curves`].
//! [`score_map_folders`] does the middle part for folders of published `.map` files
//! ([`discover_map_folders`]), [`run_methods`] for the pipeline's own maps (named
//! [`Method`]s on the shapes of [`PairInputs`], each shape prepared once per method).
//!
//! ```
//! use bfm_eval::{score_map, GeodesicCache, Pair, PairRecord, Shape, summary_table};
//! use bfm_mesh::{Point3, PointMap, TriMesh};
//!
//! // A flat 3 × 3 grid of unit squares (16 vertices), every vertex a template point.
//! let n = 4;
//! let vertices = (0..n * n).map(|k| Point3::new((k % n) as f64, (k / n) as f64, 0.0)).collect();
//! let mut faces = Vec::new();
//! for y in 0..n - 1 {
//!     for x in 0..n - 1 {
//!         let v = (y * n + x) as u32;
//!         faces.extend([[v, v + 1, v + n as u32 + 1], [v, v + n as u32 + 1, v + n as u32]]);
//!     }
//! }
//! let grid = TriMesh::new(vertices, faces)?;
//! let all = PointMap::identity(n * n);
//! let a = Shape::new("a", grid.clone(), all.clone(), None)?;
//! let b = Shape::new("b", grid, all.clone(), None)?;
//!
//! let dir = std::env::temp_dir().join(format!("bfm-eval-doc-{}", std::process::id()));
//! let mut cache = GeodesicCache::new(&dir)?;
//! let rows = cache.rows(&b)?; // computed, written to dir/b.geodesic.bin
//!
//! // The identity map is perfect; moving every point one step along x costs
//! // 1 / sqrt(area) = 1/3 per point.
//! let identity = score_map(&a, &b, rows, &all, "identity")?;
//! assert_eq!((identity.direct.mean, identity.direct.mr[0]), (0.0, 1.0));
//! let shifted = PointMap::from_indices(all.iter().map(|v| if v % 4 == 3 { v - 1 } else { v + 1 }), n * n)?;
//! let score = score_map(&a, &b, rows, &shifted, "shifted")?;
//! assert!((score.direct.mean - 1.0 / 3.0).abs() < 1e-6);
//!
//! let record = PairRecord { method: "shift".into(), pair: Pair::new("a", "b"), score, seconds: vec![] };
//! println!("{}", summary_table(&[record]));
//! std::fs::remove_dir_all(&dir)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod cache;
mod dataset;
mod error;
mod evaluate;
mod json;
mod maps;
mod plot;
mod record;
mod report;
mod rows;
mod run;
mod score;
mod selection;
mod shard;
mod summary;
mod truth;

pub use bfm_io::IndexBase;
pub use cache::{CacheEvent, CacheSource, GeodesicCache};
pub use dataset::{read_pairs, Dataset, Pair, Shape, CORRES_DIR, MESH_DIR, PAIRS_FILE};
pub use error::EvalError;
pub use evaluate::{check_map_files, load_pair_shapes, score_map_folders};
pub use maps::{discover_map_folders, MapFolder};
pub use plot::{plot_mr_curves, Curve, LegendCorner, LinePlot, PLOT_SIZE};
pub use record::{method_names, stage_names, PairRecord};
pub use report::{csv_string, json_string, read_json, records_from_json, write_csv, write_json};
pub use rows::{mesh_key, GeodesicRows};
pub use run::{run_methods, Method, PairInputs, PIPELINE_METHOD};
pub use score::{
    curve_radii, matching_rate, point_errors, score_map, validate_map, ErrorSummary, PairScore,
    PointErrors, CURVE_MAX, CURVE_POINTS, MR_RADII,
};
pub use selection::{PairSelection, Split, SplitPart};
pub use shard::{merge_records, Shard, ShardInfo, SHARD_FILE};
pub use summary::{mean, median, summarize, summary_table, MethodSummary};
pub use truth::TruthScorer;
