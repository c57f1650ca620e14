//! The pipeline options shared by `bfm match`, `bfm eval` and `bfm demo`, the pipeline's
//! errors in the words of the command line (flags for option fields, files for shapes A
//! and B), and the progress display on stderr.

use std::path::{Path, PathBuf};
use std::time::Duration;

use bfm::laplace::CloudNeighbors;
use bfm::mesh::ShapeRef;
use bfm::pipeline::{
    check_options, option_name, parse_descriptor_list, CandidateRank, FmapSolverKind,
    LaplacianKind, MatchOptions, PipelineError, Preset, Progress, RecoveryKind, RefineKind, Stage,
};
use indicatif::{ProgressBar, ProgressStyle};

use super::config::apply_config;
use crate::error::CliError;

/// `on` / `off`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Switch {
    /// Enabled.
    On,
    /// Disabled.
    Off,
}

impl Switch {
    fn on(self) -> bool {
        self == Switch::On
    }
}

/// The pipeline's options: a preset, a configuration file on top of it, and flags on top of
/// both. The flags shown by `--help` are the main ones; the expert flags (hidden) are listed
/// in docs/options.md, and `bfm match --print-config` prints every value in effect.
#[derive(Debug, Clone, clap::Args)]
pub struct PipelineArgs {
    /// Options to start from: default (the best measured), fast (no start search), paper
    /// (the paper's method: intrinsic descriptors, balanced recovery, no refinement), or
    /// one of the variants of `bfm eval --methods` (docs/options.md).
    #[arg(long, default_value_t = Preset::Default)]
    pub preset: Preset,
    /// TOML file of options applied on top of the preset (any subset of what
    /// `bfm match --print-config` writes; docs/options.md).
    #[arg(long, value_name = "FILE.toml")]
    pub config: Option<PathBuf>,
    /// Eigenpairs per shape (the final size of ZoomOut).
    #[arg(long)]
    pub k: Option<usize>,
    /// Size of the initial functional map.
    #[arg(long, hide = true)]
    pub k_fmap: Option<usize>,
    /// Laplace–Beltrami discretization of meshes: cws, ancws, intrinsic or robust (a
    /// point cloud always has the point-cloud Laplacian).
    #[arg(long)]
    pub laplacian: Option<LaplacianKind>,
    /// Neighbours of each point in a point cloud's local triangulations: K, or MIN..MAX
    /// for the fewest in that range that settle each point's ring.
    #[arg(long, hide = true)]
    pub cloud_neighbors: Option<CloudNeighbors>,
    /// Constraint families, comma-separated: hks, wks, keypoints, regions, detail.
    #[arg(long)]
    pub descriptors: Option<String>,
    /// Point-map recovery: balanced, nn or exact.
    #[arg(long)]
    pub recovery: Option<RecoveryKind>,
    /// Refinement: none, icp, zoomout or bijective.
    #[arg(long)]
    pub refine: Option<RefineKind>,
    /// Orientation-preserving term (Ren et al. 2018).
    #[arg(long, value_enum)]
    pub orientation: Option<Switch>,
    /// Seed of the randomized steps (results are deterministic for a fixed seed).
    #[arg(long, hide = true)]
    pub seed: Option<u64>,
    /// Weight of the descriptor-preservation term.
    #[arg(long, hide = true)]
    pub w_descr: Option<f64>,
    /// Weight of the Laplacian-commutativity term.
    #[arg(long, hide = true)]
    pub w_lap: Option<f64>,
    /// Weight of the descriptor-commutativity term.
    #[arg(long, hide = true)]
    pub w_dcomm: Option<f64>,
    /// Weight of the orientation-preserving term (with `--orientation on`).
    #[arg(long, hide = true)]
    pub w_orient: Option<f64>,
    /// Start search on the signs of the first N eigenfunctions (0: off).
    #[arg(long, hide = true)]
    pub sign_functions: Option<usize>,
    /// Farthest-point samples per shape for the start search.
    #[arg(long, hide = true)]
    pub start_samples: Option<usize>,
    /// Functions the screening's ZoomOut grows the starts to (0: --k).
    #[arg(long, hide = true)]
    pub screen_k: Option<usize>,
    /// Distinct sign starts of lowest energy screened beside the descriptor solve.
    #[arg(long, hide = true)]
    pub sign_starts: Option<usize>,
    /// Sign starts screened in all when the search widens.
    #[arg(long, hide = true)]
    pub sign_starts_widened: Option<usize>,
    /// Widen the search below this orientation agreement (0: never).
    #[arg(long, hide = true)]
    pub widen_below: Option<f64>,
    /// Orientation weight of the descriptor solve tried when the search widens (0: none).
    #[arg(long, hide = true)]
    pub widen_orientation: Option<f64>,
    /// Final round below this orientation agreement (0: never).
    #[arg(long, hide = true)]
    pub final_below: Option<f64>,
    /// Candidates refined fully in the final round.
    #[arg(long, hide = true)]
    pub finalists: Option<usize>,
    /// Overlap at which the descriptor solve and a sign start confirm the choice.
    #[arg(long, hide = true)]
    pub confirm_overlap: Option<f64>,
    /// Orientation gap beyond which the overlap test is waived (1: never).
    #[arg(long, hide = true)]
    pub overlap_waiver: Option<f64>,
    /// Overlap with the descriptor solve a sign start needs to compete (0 with
    /// --start-rank extrinsic unless given).
    #[arg(long, hide = true)]
    pub min_overlap: Option<f64>,
    /// Margin by which a final-round candidate must rank lower to replace the choice.
    #[arg(long, hide = true)]
    pub final_margin: Option<f64>,
    /// Whether the final round also tries each finalist with its flips repaired.
    #[arg(long, value_enum, hide = true)]
    pub repair: Option<Switch>,
    /// Basis functions on which the flip repair finds the flipped parts.
    #[arg(long, hide = true)]
    pub repair_k: Option<usize>,
    /// What ranks the screened candidates: detail-coverage, detail, energy or extrinsic.
    #[arg(long, hide = true)]
    pub start_rank: Option<CandidateRank>,
    /// Weight of the shell detail in the sign starts' upsampling.
    #[arg(long, hide = true)]
    pub start_detail_weight: Option<f64>,
    /// Functions of the smooth shell of the extrinsic shell detail.
    #[arg(long, hide = true)]
    pub detail_k: Option<usize>,
    /// Weight of the shell detail in ZoomOut and the final nearest-neighbour map.
    #[arg(long, hide = true)]
    pub detail_weight: Option<f64>,
    /// Weight of the 3D positions in the final extrinsic alignment (0: off).
    #[arg(long, hide = true)]
    pub extrinsic_weight: Option<f64>,
    /// Functional-map solver: direct or lbfgs.
    #[arg(long, hide = true)]
    pub fmap_solver: Option<FmapSolverKind>,
    /// Refinement samples per shape (0: all vertices).
    #[arg(long, hide = true)]
    pub refine_samples: Option<usize>,
    /// Functions added per ZoomOut iteration.
    #[arg(long, hide = true)]
    pub zoomout_step: Option<usize>,
    /// Functions the final ZoomOut regrows from the chosen start's screened map ("off":
    /// from --k-fmap).
    #[arg(long, hide = true, value_parser = parse_regrow)]
    pub regrow: Option<Regrow>,
}

/// The value of `--regrow`: a function count, or `off`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Regrow(pub Option<usize>);

fn parse_regrow(value: &str) -> Result<Regrow, String> {
    bfm::pipeline::parse_count_or_off(value).map(Regrow)
}

/// `*target = value` when the flag was given.
fn set<T>(target: &mut T, value: Option<T>) {
    if let Some(value) = value {
        *target = value;
    }
}

impl PipelineArgs {
    /// The library options these arguments name: the preset, the configuration file on
    /// top of it, the flags on top of both.
    pub fn options(&self) -> Result<MatchOptions, CliError> {
        let mut o = self.preset.apply(&MatchOptions::default());
        if let Some(path) = &self.config {
            o = apply_config(&o, path)?;
        }
        let basis = &mut o.basis;
        set(&mut basis.k, self.k);
        set(&mut basis.k_fmap, self.k_fmap);
        set(&mut basis.laplacian, self.laplacian);
        set(&mut basis.cloud_neighbors, self.cloud_neighbors);
        if let Some(list) = &self.descriptors {
            o.descriptors.kinds = parse_descriptor_list(list)
                .map_err(|e| CliError::Invalid(format!("--descriptors: {e}")))?;
        }
        set(&mut o.descriptors.detail_k, self.detail_k);
        let energy = &mut o.energy;
        set(&mut energy.orientation, self.orientation.map(Switch::on));
        set(&mut energy.solver, self.fmap_solver);
        set(&mut energy.weights.descriptors, self.w_descr);
        set(&mut energy.weights.laplacian, self.w_lap);
        set(&mut energy.weights.commutativity, self.w_dcomm);
        set(&mut energy.weights.orientation, self.w_orient);
        let search = &mut o.search;
        set(&mut search.sign_functions, self.sign_functions);
        set(&mut search.samples, self.start_samples);
        set(
            &mut search.screen_k,
            self.screen_k.map(|k| (k > 0).then_some(k)),
        );
        set(&mut search.sign_starts, self.sign_starts);
        set(&mut search.sign_starts_widened, self.sign_starts_widened);
        set(&mut search.rule.widen_below, self.widen_below);
        set(&mut search.widen_orientation, self.widen_orientation);
        set(&mut search.rule.final_below, self.final_below);
        set(&mut search.finalists, self.finalists);
        set(&mut search.rule.confirm_overlap, self.confirm_overlap);
        set(&mut search.rule.overlap_waiver, self.overlap_waiver);
        set(&mut search.rule.final_margin, self.final_margin);
        set(&mut search.repair, self.repair.map(Switch::on));
        set(&mut search.repair_k, self.repair_k);
        set(&mut search.rule.rank, self.start_rank);
        set(&mut search.detail_weight, self.start_detail_weight);
        // The extrinsic rank keeps no overlap test unless one is asked for.
        let extrinsic = (self.start_rank == Some(CandidateRank::Extrinsic)).then_some(0.0);
        set(&mut search.rule.min_overlap, self.min_overlap.or(extrinsic));
        set(&mut o.recovery, self.recovery);
        let refine = &mut o.refine;
        set(&mut refine.kind, self.refine);
        set(
            &mut refine.samples,
            self.refine_samples.map(|n| (n > 0).then_some(n)),
        );
        set(&mut refine.zoomout_step, self.zoomout_step);
        set(&mut refine.regrow, self.regrow.map(|r| r.0));
        set(&mut refine.detail_weight, self.detail_weight);
        set(&mut refine.extrinsic_weight, self.extrinsic_weight);
        set(&mut o.seed, self.seed);
        Ok(o)
    }
}

/// The flag of the option at configuration key `key`: its short name
/// ([`bfm::pipeline::OPTION_NAMES`]) with dashes, `--sign-starts` for
/// `search.sign_starts` (`None` for the expert keys without a flag).
pub fn key_flag(key: &str) -> Option<String> {
    option_name(key).map(|name| format!("--{}", name.replace('_', "-")))
}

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
        match key_flag(field) {
            Some(flag) => {
                out.push_str(&flag);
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
                "`basis.k` = 2 is too small: the functional map needs `basis.k_fmap` = 30 ≤ `basis.k`"
            ),
            "--k 2 is too small: the functional map needs --k-fmap 30 ≤ --k"
        );
        assert_eq!(
            flag_message("`search.step` = 0: at least 1"),
            "`search.step` = 0: at least 1"
        );
        assert_eq!(flag_message("no field, `unclosed"), "no field, `unclosed");
    }

    #[test]
    fn every_option_name_is_a_flag_and_every_option_flag_a_name() {
        use clap::CommandFactory;
        let cli = crate::commands::Cli::command();
        let command = cli.find_subcommand("match").expect("bfm match");
        let flags: Vec<String> = command
            .get_arguments()
            .filter_map(|arg| arg.get_long().map(|l| l.replace('-', "_")))
            .collect();
        for (name, key) in bfm::pipeline::OPTION_NAMES {
            assert!(flags.iter().any(|f| f == name), "{name} ({key}) is no flag");
        }
        // The flags that are not options of the pipeline.
        let others = ["out", "preset", "config", "print_config", "help", "quiet"];
        for flag in &flags {
            assert!(
                others.contains(&flag.as_str()) || bfm::pipeline::option_key(flag).is_some(),
                "--{flag} sets no named option"
            );
        }
    }

    /// docs/options.md: its tables, as (first cell, second cell, third cell) per row.
    fn documented() -> Vec<(String, String, String)> {
        let text = include_str!("../../../../docs/options.md");
        text.lines()
            .filter(|l| l.starts_with("| `"))
            .map(|l| {
                let cells: Vec<&str> = l.trim_matches('|').split(" | ").collect();
                let cell = |i: usize| cells.get(i).map_or("", |c| c.trim()).to_string();
                (cell(0), cell(1), cell(2))
            })
            .collect()
    }

    #[test]
    fn every_flag_and_key_is_documented_with_its_default() {
        use clap::CommandFactory;
        let rows = documented();
        let cli = crate::commands::Cli::command();
        let command = cli.find_subcommand("match").expect("bfm match");
        for arg in command.get_arguments() {
            let Some(long) = arg.get_long() else { continue };
            if long == "help" {
                continue;
            }
            let flag = format!("`--{long}");
            assert!(
                rows.iter().any(|(f, _, _)| f.starts_with(&flag)),
                "--{long} is not in docs/options.md"
            );
        }
        let config: toml::Table = toml::from_str(&MatchOptions::default().to_toml()).unwrap();
        let mut keys = Vec::new();
        fn walk(prefix: &str, table: &toml::Table, keys: &mut Vec<(String, toml::Value)>) {
            for (k, v) in table {
                let key = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                match v {
                    toml::Value::Table(t) if key != "energy.lbfgs" => walk(&key, t, keys),
                    _ => keys.push((key, v.clone())),
                }
            }
        }
        walk("", &config, &mut keys);
        for (key, value) in keys {
            let (quoted, opening) = (format!("`{key}`"), format!("`{key}"));
            let row = rows
                .iter()
                .find(|(a, b, _)| *b == quoted || a.starts_with(&opening))
                .unwrap_or_else(|| panic!("{key} is not in docs/options.md"));
            // The first number in parentheses is the default, where one is given.
            let number = row.2.split('(').nth(1).and_then(|rest| {
                rest.split([';', ')', ':', ' '])
                    .next()
                    .and_then(|n| n.parse::<f64>().ok())
            });
            if let (Some(documented), Some(actual)) = (
                number,
                value.as_float().or(value.as_integer().map(|i| i as f64)),
            ) {
                assert_eq!(
                    documented, actual,
                    "{key}: docs/options.md says {documented}"
                );
            }
        }
    }
}
