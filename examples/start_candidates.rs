//! The start search, candidate by candidate, against the ground truth: every start (the
//! descriptor solve, the `--kept` lowest-energy sign starts and, last, the widened search's
//! oriented solve) is screened (refined on the start search's samples) *and* refined fully;
//! the example prints how good each candidate is, how good the best of them would be (the
//! oracle), and what the selection rule picks for several orientation tolerances and
//! minimum overlaps, from the screened scores as the pipeline does (ranked by `--rank`, by
//! default the detail of a shell of `--detail-k` functions per covered fraction of B).
//! With `--repair`, every candidate's screened map is also repaired through B's intrinsic
//! symmetry and appended as one more candidate (the final round's entrants). The CSV
//! holds the screened scores, the scores of the full maps (`f_*` columns; with
//! `--screened-only`, the screened scores again) and, for the repaired candidates, the
//! fraction of A's area the repair sent through the symmetry (`flipped_area`) and, with
//! `--rank extrinsic`, the extrinsic residuals (`extrinsic`, `f_extrinsic`).
//!
//! ```text
//! cargo run --release --example start_candidates -- --dataset ../shared/data/FAUST \
//!     --pairs every:3 --kept 3 --cache ~/.cache/bfm/geodesics/FAUST [--csv FILE] \
//!     [--rank detail-coverage|detail|energy|extrinsic] [--detail-k 20] [--repair] [--screened-only]
//! ```
//! Pipeline options are the defaults (docs/experiments.md, "Start search").

use std::io::Write;
use std::path::PathBuf;

use bfm_eval::{score_map, Dataset, GeodesicCache, PairSelection};
use bfm_mesh::PointMap;
use bfm_pipeline::{
    build_constraints, candidate_score, choose, fmap_problem, intrinsic_symmetry, minimize,
    oriented_start, refine_chosen, repair_flips, repaired_start, screen, sign_starts,
    CandidateRank, CandidateScore, DescriptorOptions, ExtrinsicScore, MatchOptions, PreparedShape,
    Recovery, SelectionRule, Start, StartOrigin, StartSearch, UserTerms,
};
use clap::Parser;

#[derive(Parser)]
struct Args {
    /// Dataset folder (test_pairs.txt, vtx_5k/).
    #[arg(long)]
    dataset: PathBuf,
    /// Pairs: all, every:N or first:N.
    #[arg(long, default_value = "every:3")]
    pairs: PairSelection,
    /// Sign starts kept beside the descriptor solve.
    #[arg(long, default_value_t = 3)]
    kept: usize,
    /// Geodesic cache folder.
    #[arg(long)]
    cache: PathBuf,
    /// Per pair and candidate: errors and scores, as CSV.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Skip the full refinement of every candidate (full errors are then NaN; about three
    /// times faster).
    #[arg(long)]
    screened_only: bool,
    /// What ranks the candidates that keep the orientation: detail-coverage, detail,
    /// energy or extrinsic.
    #[arg(long, default_value_t = StartSearch::default().rule.rank)]
    rank: CandidateRank,
    /// Also screen every candidate repaired through B's intrinsic symmetry.
    #[arg(long)]
    repair: bool,
    /// Functions of the smooth shell whose detail is compared.
    #[arg(long, default_value_t = MatchOptions::default().descriptors.detail_k)]
    detail_k: usize,
}

/// One candidate of one pair.
struct Candidate {
    origin: StartOrigin,
    screened: CandidateScore,
    full: CandidateScore,
    screened_error: f64,
    full_error: f64,
    /// For a repaired candidate, the fraction of A's area the repair sent through the
    /// symmetry (`NaN` for the others).
    flipped_area: f64,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = Args::parse();
    let dataset = Dataset::open(&args.dataset)?;
    let mut cache = GeodesicCache::new(&args.cache)?;
    let options = MatchOptions {
        descriptors: DescriptorOptions {
            detail_k: args.detail_k,
            ..DescriptorOptions::default()
        },
        search: StartSearch {
            sign_starts: args.kept,
            sign_starts_widened: args.kept,
            rule: SelectionRule {
                rank: args.rank,
                ..StartSearch::default().rule
            },
            ..StartSearch::default()
        },
        ..MatchOptions::default()
    };
    let nn = Recovery::NearestNeighbor;
    let mut pairs: Vec<(String, Vec<Candidate>)> = Vec::new();
    for pair in args.pairs.select(dataset.pairs()) {
        let (a, b) = (dataset.load_shape(&pair.a)?, dataset.load_shape(&pair.b)?);
        let rows = cache.rows(&b)?;
        let (pa, pb) = PreparedShape::pair(&a.mesh, &b.mesh, &options)?;
        let (constraints, _) = build_constraints(&pa, &pb, &options)?;
        let problem = fmap_problem(&pa, &pb, &constraints, &options)?;
        let mut starts = vec![Start {
            c: minimize(&problem, &options)?,
            origin: StartOrigin::Descriptors,
        }];
        starts.extend(sign_starts(&pa, &pb, &problem, &options.search)?);
        let none = UserTerms::default();
        starts.extend(oriented_start(&pa, &pb, &constraints, &options, &none)?);
        let extrinsic = ExtrinsicScore::for_rank(&pa, &pb, &options)?;
        let error = |map: &PointMap| -> Result<f64, Box<dyn std::error::Error>> {
            Ok(score_map(&a, &b, rows, map, "candidate")?.direct.mean)
        };
        let mut candidates = Vec::new();
        let mut reference: Option<PointMap> = None;
        let symmetry = if args.repair {
            intrinsic_symmetry(&pb, &options)?
        } else {
            None
        };
        let originals = starts.len();
        let mut flipped_areas = vec![f64::NAN; originals];
        let mut i = 0;
        while i < starts.len() {
            let start = &starts[i].clone();
            i += 1;
            let screened = screen(&pa, &pb, &problem, start, &options, &nn, reference.as_ref())?;
            let (full_error, full) = if args.screened_only {
                (f64::NAN, screened.score)
            } else {
                let (_, full) = refine_chosen(&pa, &pb, start, Some(&screened), &options, &nn)?;
                let score = candidate_score(
                    &pa,
                    &pb,
                    &problem,
                    &full,
                    &options,
                    reference.as_ref(),
                    extrinsic.as_ref(),
                )?;
                (error(&full)?, score)
            };
            candidates.push(Candidate {
                origin: start.origin,
                screened: screened.score,
                full,
                screened_error: error(&screened.map)?,
                full_error,
                flipped_area: flipped_areas[i - 1],
            });
            // Each original candidate once; its repaired version is appended and screened
            // after all originals.
            if let Some(symmetry) = symmetry.as_ref().filter(|_| i <= originals) {
                let repaired =
                    repair_flips(&pa, &pb, &screened.map, symmetry, options.search.repair_k)?;
                starts.push(repaired_start(&pa, &pb, &repaired.map, &options)?);
                flipped_areas.push(repaired.flipped_area);
            }
            reference.get_or_insert(screened.map);
        }
        let line: Vec<String> = candidates
            .iter()
            .map(|c| format!("{:.3}", c.full_error))
            .collect();
        eprintln!("{} → {}: {}", pair.a, pair.b, line.join(" "));
        pairs.push((format!("{},{}", pair.a, pair.b), candidates));
    }
    if let Some(path) = &args.csv {
        write_csv(path, &pairs)?;
    }
    report(&pairs, args.kept, args.rank);
    Ok(())
}

fn mean(values: impl Iterator<Item = f64>) -> f64 {
    let (sum, n) = values.fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    sum / n as f64
}

fn report(pairs: &[(String, Vec<Candidate>)], kept: usize, rank: CandidateRank) {
    let count = pairs.iter().map(|p| p.1.len()).min().unwrap_or(0);
    println!(
        "{} pairs; candidate 0 = descriptor solve, i > 0 = i-th sign start",
        pairs.len()
    );
    println!("candidate  screened error  full error");
    for i in 0..count {
        println!(
            "{i:>9}  {:>14.4}  {:>10.4}",
            mean(pairs.iter().map(|p| p.1[i].screened_error)),
            mean(pairs.iter().map(|p| p.1[i].full_error)),
        );
    }
    let chosen = |k: usize, tolerance: f64, min_overlap: f64| {
        let value = mean(pairs.iter().map(|p| {
            let scores: Vec<CandidateScore> = p.1[..=k].iter().map(|c| c.screened).collect();
            let rule = SelectionRule {
                orientation_tolerance: tolerance,
                min_overlap,
                rank,
                ..SelectionRule::default()
            };
            p.1[choose(&scores, &rule).unwrap_or(0)].full_error
        }));
        format!("{value:.4}")
    };
    let overlaps = [0.0, 0.1, 0.2, 0.3, 0.5];
    let tolerances = [0.0, 0.05, 0.1, 0.2, 1.0];
    println!(
        "sign starts  oracle  chosen at tolerance 0.1, min overlap {overlaps:?}  |  at min overlap 0.2, tolerance {tolerances:?}"
    );
    for k in 0..=kept.min(count.saturating_sub(1)) {
        let oracle = mean(pairs.iter().map(|p| {
            p.1[..=k]
                .iter()
                .map(|c| c.full_error)
                .fold(f64::INFINITY, f64::min)
        }));
        let by_overlap: Vec<String> = overlaps.iter().map(|&o| chosen(k, 0.1, o)).collect();
        let by_tolerance: Vec<String> = tolerances.iter().map(|&t| chosen(k, t, 0.2)).collect();
        println!(
            "{k:>11}  {oracle:.4}  {}  |  {}",
            by_overlap.join(" "),
            by_tolerance.join(" ")
        );
    }
}

fn write_csv(
    path: &PathBuf,
    pairs: &[(String, Vec<Candidate>)],
) -> Result<(), Box<dyn std::error::Error>> {
    let mut file = std::fs::File::create(path)?;
    writeln!(
        file,
        "pair_a,pair_b,candidate,origin,agreement,energy,detail,overlap,screened_error,full_error,screened_coverage,f_agreement,f_detail,f_coverage,f_overlap,f_energy,flipped_area,extrinsic,f_extrinsic"
    )?;
    for (pair, candidates) in pairs {
        for (i, c) in candidates.iter().enumerate() {
            let origin = match c.origin {
                StartOrigin::Descriptors => "descriptors".to_string(),
                StartOrigin::Signs(bits) => format!("signs:{bits:05b}"),
                StartOrigin::Oriented => "oriented".to_string(),
                StartOrigin::Repaired => "repaired".to_string(),
            };
            writeln!(
                file,
                "{pair},{i},{origin},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                c.screened.agreement,
                c.screened.energy,
                c.screened.detail,
                c.screened.overlap,
                c.screened_error,
                c.full_error,
                c.screened.coverage,
                c.full.agreement,
                c.full.detail,
                c.full.coverage,
                c.full.overlap,
                c.full.energy,
                c.flipped_area,
                c.screened.extrinsic.unwrap_or(f64::NAN),
                c.full.extrinsic.unwrap_or(f64::NAN)
            )?;
        }
    }
    Ok(())
}
