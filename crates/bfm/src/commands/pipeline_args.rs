//! The pipeline options shared by `bfm match`, `bfm eval` and `bfm demo`, the pipeline's
//! errors in the words of the command line (flags for option fields, files for shapes A
//! and B), and the progress display on stderr.

use std::path::Path;
use std::time::Duration;

use bfm::laplace::CloudNeighbors;
use bfm::mesh::ShapeRef;
use bfm::pipeline::{
    check_options, parse_descriptor_list, CandidateRank, EnergyWeights, FmapSolverKind,
    LaplacianKind, MatchOptions, PipelineError, Progress, RecoveryKind, RefineKind, Stage,
    StartSearch,
};
use indicatif::{ProgressBar, ProgressStyle};

use crate::error::CliError;

/// `on` / `off`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Switch {
    /// Enabled.
    On,
    /// Disabled.
    Off,
}

/// Every stage choice of the matching pipeline (defaults: docs/results.md).
#[derive(Debug, Clone, clap::Args)]
pub struct PipelineArgs {
    /// Eigenpairs per shape (the final size of ZoomOut).
    #[arg(long, default_value_t = MatchOptions::default().k_basis)]
    pub k: usize,
    /// Size of the initial functional map.
    #[arg(long, default_value_t = MatchOptions::default().k_fmap)]
    pub k_fmap: usize,
    /// Laplace–Beltrami discretization of meshes: cws, ancws, intrinsic or robust (a
    /// point cloud always has the point-cloud Laplacian).
    #[arg(long, default_value_t = MatchOptions::default().laplacian)]
    pub laplacian: LaplacianKind,
    /// Neighbours of each point in a point cloud's local triangulations: K, or MIN..MAX
    /// for the fewest in that range that settle each point's ring.
    #[arg(long, default_value_t = MatchOptions::default().cloud_neighbors)]
    pub cloud_neighbors: CloudNeighbors,
    /// Constraint families, comma-separated: hks, wks, keypoints, regions.
    #[arg(long, default_value_t = default_descriptors())]
    pub descriptors: String,
    /// Point-map recovery: balanced, nn or exact.
    #[arg(long, default_value_t = MatchOptions::default().recovery)]
    pub recovery: RecoveryKind,
    /// Refinement: none, icp or zoomout.
    #[arg(long, default_value_t = MatchOptions::default().refine)]
    pub refine: RefineKind,
    /// Orientation-preserving term (Ren et al. 2018).
    #[arg(long, value_enum, default_value_t = Switch::On)]
    pub orientation: Switch,
    /// Seed of the randomized steps (results are deterministic for a fixed seed).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Weight of the descriptor-preservation term.
    #[arg(long, default_value_t = EnergyWeights::default().descriptors)]
    pub w_descr: f64,
    /// Weight of the Laplacian-commutativity term.
    #[arg(long, default_value_t = EnergyWeights::default().laplacian)]
    pub w_lap: f64,
    /// Weight of the descriptor-commutativity term.
    #[arg(long, default_value_t = EnergyWeights::default().commutativity)]
    pub w_dcomm: f64,
    /// Weight of the orientation-preserving term (with `--orientation on`).
    #[arg(long, default_value_t = EnergyWeights::default().orientation)]
    pub w_orient: f64,
    /// Start search: screen the lowest-energy distinct ones of the 2^N sign starts on the
    /// first N eigenfunctions (--sign-starts) beside the descriptor solve and refine the
    /// chosen candidate (0: off, the descriptor solve alone, ≈ 0.3 s faster a pair;
    /// docs/experiments.md, "Start search").
    #[arg(long, default_value_t = StartSearch::default().sign_functions)]
    pub sign_functions: usize,
    /// Farthest-point samples per shape on which the sign starts are upsampled and the
    /// candidates screened.
    #[arg(long, default_value_t = StartSearch::default().samples)]
    pub start_samples: usize,
    /// Functions the screening's ZoomOut grows the starts to (0: k_basis).
    #[arg(long, default_value_t = StartSearch::default().screen_k.unwrap_or(0))]
    pub screen_k: usize,
    /// Distinct sign starts of lowest energy screened beside the descriptor solve.
    #[arg(long, default_value_t = StartSearch::default().kept)]
    pub sign_starts: usize,
    /// Sign starts screened in all when the search widens (--widen-below).
    #[arg(long, default_value_t = StartSearch::default().kept_widened)]
    pub sign_starts_widened: usize,
    /// Widen the search when the chosen candidate's orientation agreement lies below this
    /// (0: never; docs/experiments.md, "Widening").
    #[arg(long, default_value_t = StartSearch::default().widen_below)]
    pub widen_below: f64,
    /// When the search widens, also try the descriptor solve with the orientation term at
    /// this weight (0: not tried).
    #[arg(long, default_value_t = StartSearch::default().widen_orientation)]
    pub widen_orientation: f64,
    /// When the chosen candidate agrees below this (after the widening), refine the best
    /// candidates fully and choose among their final maps (0: never; docs/experiments.md,
    /// "Final round").
    #[arg(long, default_value_t = StartSearch::default().final_below)]
    pub final_below: f64,
    /// Candidates refined fully in the final round.
    #[arg(long, default_value_t = StartSearch::default().finalists)]
    pub finalists: usize,
    /// The descriptor solve and a sign start confirm the choice (no final round) when
    /// their screened maps agree on at least this fraction of A.
    #[arg(long, default_value_t = StartSearch::default().confirm_overlap)]
    pub confirm_overlap: f64,
    /// Every candidate competes (no overlap test against the descriptor solve) when the
    /// best orientation agreement among those that pass the test lies more than this below
    /// the best of all (1: never).
    #[arg(long, default_value_t = StartSearch::default().overlap_waiver)]
    pub overlap_waiver: f64,
    /// A sign start competes only if it sends at least this fraction of A where the
    /// descriptor solve's map does (0: every start competes; default 0.2, and 0 with
    /// --start-rank extrinsic).
    #[arg(long)]
    pub min_overlap: Option<f64>,
    /// In the final round, another candidate replaces the screened choice only when its
    /// final map ranks lower by more than this fraction.
    #[arg(long, default_value_t = StartSearch::default().final_margin)]
    pub final_margin: f64,
    /// Whether the final round also tries each finalist with its flipped parts repaired
    /// through B's left/right symmetry.
    #[arg(long, value_enum, default_value_t = Switch::On)]
    pub repair: Switch,
    /// Basis functions of A on which the final round's flip repair finds the flipped parts
    /// (at most --k; used when --repair is on and --final-below above 0).
    #[arg(long, default_value_t = StartSearch::default().repair_k)]
    pub repair_k: usize,
    /// What ranks the screened candidates that keep the orientation: detail-coverage (the
    /// detail residual divided by the fraction of B the map covers; folds cover less),
    /// detail (how well the map carries the extrinsic shell detail over; sees front/back
    /// rotations), energy, or extrinsic (the residual of the map's extrinsic alignment on
    /// the samples; sees animals turned head to tail; no overlap test unless --min-overlap
    /// says so). For animals of
    /// different species: --start-rank extrinsic --sign-starts 32 --sign-starts-widened 32
    /// --final-below 0 (`bfm eval`'s method bfm-extrinsic).
    #[arg(long, default_value_t = StartSearch::default().rank)]
    pub start_rank: CandidateRank,
    /// Weight of the shell detail in the nearest-neighbour steps that upsample the sign
    /// starts (relative to one basis function; 0: the spectral embedding alone).
    #[arg(long, default_value_t = StartSearch::default().detail_weight)]
    pub start_detail_weight: f64,
    /// Functions of the smooth shell of the extrinsic shell detail (--start-rank detail,
    /// --start-detail-weight, --detail-weight).
    #[arg(long, default_value_t = MatchOptions::default().detail_k)]
    pub detail_k: usize,
    /// Weight of the shell detail in ZoomOut's nearest-neighbour steps and the final
    /// nearest-neighbour map (relative to one basis function; 0: the spectral embedding
    /// alone).
    #[arg(long, default_value_t = MatchOptions::default().detail_weight)]
    pub detail_weight: f64,
    /// Weight of the 3D positions in the last stage, the extrinsic alignment of the refined
    /// map (spectral embedding beside the positions of both unit-area shapes, A carried
    /// onto B by a rigid fit and a smooth deformation; 0: off).
    #[arg(long, default_value_t = MatchOptions::default().extrinsic_weight)]
    pub extrinsic_weight: f64,
    /// Functional-map solver: direct (exact minimizer) or lbfgs.
    #[arg(long, default_value_t = MatchOptions::default().fmap_method)]
    pub fmap_solver: FmapSolverKind,
    /// Refinement iterates on this many farthest-point samples per shape (0: all vertices).
    #[arg(long, default_value_t = MatchOptions::default().refine_samples.unwrap_or(0))]
    pub refine_samples: usize,
    /// Functions added per ZoomOut iteration.
    #[arg(long, default_value_t = MatchOptions::default().zoomout_step)]
    pub zoomout_step: usize,
    /// After a start search, the final ZoomOut resumes from the chosen start's screened map
    /// and grows only its last N functions again ("off": from k_fmap).
    #[arg(long, default_value_t = Regrow(MatchOptions::default().regrow), value_parser = parse_regrow)]
    pub regrow: Regrow,
}

/// The value of `--regrow`: a function count, or `off`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Regrow(pub Option<usize>);

impl std::fmt::Display for Regrow {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.0 {
            Some(n) => write!(f, "{n}"),
            None => f.write_str("off"),
        }
    }
}

fn parse_regrow(value: &str) -> Result<Regrow, String> {
    if value.eq_ignore_ascii_case("off") {
        return Ok(Regrow(None));
    }
    value
        .parse()
        .map(|n| Regrow(Some(n)))
        .map_err(|_| format!("expected a function count or \"off\", got {value:?}"))
}

fn default_descriptors() -> String {
    MatchOptions::default()
        .descriptors
        .iter()
        .map(|k| k.name())
        .collect::<Vec<_>>()
        .join(",")
}

impl PipelineArgs {
    /// The library options these arguments name.
    pub fn options(&self) -> Result<MatchOptions, CliError> {
        let descriptors = parse_descriptor_list(&self.descriptors)
            .map_err(|e| CliError::Invalid(format!("--descriptors: {e}")))?;
        Ok(MatchOptions {
            k_basis: self.k,
            k_fmap: self.k_fmap,
            laplacian: self.laplacian,
            cloud_neighbors: self.cloud_neighbors,
            descriptors,
            recovery: self.recovery,
            refine: self.refine,
            orientation: self.orientation == Switch::On,
            seed: self.seed,
            weights: EnergyWeights {
                descriptors: self.w_descr,
                laplacian: self.w_lap,
                commutativity: self.w_dcomm,
                orientation: self.w_orient,
            },
            fmap_method: self.fmap_solver,
            start_search: StartSearch {
                sign_functions: self.sign_functions,
                samples: self.start_samples,
                kept: self.sign_starts,
                kept_widened: self.sign_starts_widened,
                widen_below: self.widen_below,
                widen_orientation: self.widen_orientation,
                final_below: self.final_below,
                finalists: self.finalists,
                confirm_overlap: self.confirm_overlap,
                overlap_waiver: self.overlap_waiver,
                min_overlap: self.min_overlap.unwrap_or(match self.start_rank {
                    CandidateRank::Extrinsic => 0.0,
                    _ => StartSearch::default().min_overlap,
                }),
                final_margin: self.final_margin,
                repair: self.repair == Switch::On,
                repair_k: self.repair_k,
                screen_k: (self.screen_k > 0).then_some(self.screen_k),
                rank: self.start_rank,
                detail_weight: self.start_detail_weight,
                ..StartSearch::default()
            },
            refine_samples: (self.refine_samples > 0).then_some(self.refine_samples),
            zoomout_step: self.zoomout_step,
            regrow: self.regrow.0,
            detail_k: self.detail_k,
            detail_weight: self.detail_weight,
            extrinsic_weight: self.extrinsic_weight,
            ..MatchOptions::default()
        })
    }
}

/// The flag of every option field that the pipeline's messages name
/// ([`bfm::pipeline::OPTION_FIELDS`]); the fields without a flag keep their defaults on
/// the command line, except `landmarks` (the `--landmarks` file).
pub const FIELD_FLAGS: &[(&str, &str)] = &[
    ("k_basis", "--k"),
    ("cloud_neighbors", "--cloud-neighbors"),
    ("k_fmap", "--k-fmap"),
    ("descriptors", "--descriptors"),
    ("landmarks", "--landmarks"),
    ("zoomout_step", "--zoomout-step"),
    ("refine_samples", "--refine-samples"),
    ("detail_k", "--detail-k"),
    ("detail_weight", "--detail-weight"),
    ("extrinsic_weight", "--extrinsic-weight"),
    ("weights.descriptors", "--w-descr"),
    ("weights.laplacian", "--w-lap"),
    ("weights.commutativity", "--w-dcomm"),
    ("weights.orientation", "--w-orient"),
    ("start_search.sign_functions", "--sign-functions"),
    ("start_search.samples", "--start-samples"),
    ("start_search.screen_k", "--screen-k"),
    ("start_search.widen_below", "--widen-below"),
    ("start_search.widen_orientation", "--widen-orientation"),
    ("start_search.final_below", "--final-below"),
    ("start_search.confirm_overlap", "--confirm-overlap"),
    ("start_search.overlap_waiver", "--overlap-waiver"),
    ("start_search.min_overlap", "--min-overlap"),
    ("start_search.finalists", "--finalists"),
    ("start_search.final_margin", "--final-margin"),
    ("start_search.repair_k", "--repair-k"),
    ("start_search.detail_weight", "--start-detail-weight"),
];

/// `message` of the pipeline with each `` `field` `` in its flag's name, and
/// `` `field` = value `` written `--flag value` (fields without a flag stay as they are).
pub fn flag_message(message: &str) -> String {
    let mut out = String::with_capacity(message.len());
    let mut rest = message;
    while let Some(open) = rest.find('`') {
        let Some(length) = rest[open + 1..].find('`') else {
            break;
        };
        let field = &rest[open + 1..open + 1 + length];
        out.push_str(&rest[..open]);
        rest = &rest[open + 2 + length..];
        match FIELD_FLAGS.iter().find(|(f, _)| *f == field) {
            Some((_, flag)) => {
                out.push_str(flag);
                if let Some(after) = rest.strip_prefix(" = ") {
                    out.push(' ');
                    rest = after;
                }
            }
            None => {
                out.push('`');
                out.push_str(field);
                out.push('`');
            }
        }
    }
    out.push_str(rest);
    out
}

/// A pipeline error of matching the mesh file `a` to the mesh file `b`, in the words of
/// the command line: option fields as flags, the failing shape as its file.
pub fn pipeline_error(error: PipelineError, a: &Path, b: &Path) -> CliError {
    let file = |shape: char| if shape == 'B' { b } else { a };
    match error {
        PipelineError::InvalidOption(message) => CliError::Invalid(flag_message(&message)),
        PipelineError::Laplace { shape, source } => {
            CliError::in_file(file(shape), "Laplace–Beltrami operator")(source)
        }
        PipelineError::Spectral { shape, source } => {
            CliError::in_file(file(shape), "eigenpairs")(source)
        }
        other => CliError::Invalid(format!(
            "matching {} to {}: {}",
            a.display(),
            b.display(),
            flag_message(&other.to_string())
        )),
    }
}

/// [`check_options`] of `options` on the meshes read from `a_path` and `b_path`, in the
/// words of the command line.
pub fn check_pipeline<'a, 'b>(
    (a, a_path): (impl Into<ShapeRef<'a>>, &Path),
    (b, b_path): (impl Into<ShapeRef<'b>>, &Path),
    options: &MatchOptions,
) -> Result<(), CliError> {
    check_options(a, b, options).map_err(|e| pipeline_error(e, a_path, b_path))
}

/// A spinner on stderr per stage, then one line with its time; nothing when quiet.
pub struct StageSpinner {
    bar: Option<ProgressBar>,
    quiet: bool,
}

impl StageSpinner {
    /// A display that prints (unless `quiet`).
    pub fn new(quiet: bool) -> Self {
        Self { bar: None, quiet }
    }
}

impl Progress for StageSpinner {
    fn started(&mut self, stage: Stage) {
        if self.quiet {
            return;
        }
        let bar = ProgressBar::new_spinner();
        bar.set_style(
            ProgressStyle::with_template("{spinner} {msg} {elapsed}").expect("valid template"),
        );
        bar.set_message(stage.name());
        bar.enable_steady_tick(Duration::from_millis(100));
        self.bar = Some(bar);
    }

    fn finished(&mut self, stage: Stage, seconds: f64) {
        if let Some(bar) = self.bar.take() {
            bar.finish_and_clear();
        }
        if !self.quiet {
            eprintln!("  {:<12} {seconds:>7.2} s", stage.name());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_become_flags_with_their_values() {
        assert_eq!(
            flag_message(
                "`k_basis` = 2 is too small: the functional map needs `k_fmap` = 30 ≤ `k_basis`"
            ),
            "--k 2 is too small: the functional map needs --k-fmap 30 ≤ --k"
        );
        assert_eq!(
            flag_message("`start_search.step` = 0: at least 1"),
            "`start_search.step` = 0: at least 1"
        );
        assert_eq!(flag_message("no field, `unclosed"), "no field, `unclosed");
    }

    #[test]
    fn every_flag_names_a_field_of_the_pipeline() {
        for (field, flag) in FIELD_FLAGS {
            assert!(
                bfm::pipeline::OPTION_FIELDS.contains(field),
                "{field} ({flag}) is no field the pipeline names"
            );
        }
    }
}
