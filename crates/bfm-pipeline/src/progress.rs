//! Stages of the pipeline, their timings, and a hook to report progress.

use std::fmt;
use std::time::Instant;

/// One stage of [`crate::match_shapes`], in running order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Stage {
    /// Laplacian assembly and eigenpairs of both shapes.
    Spectra,
    /// Geodesic solvers, descriptors, keypoints, regions and their matching.
    Descriptors,
    /// The initial functional map.
    FunctionalMap,
    /// The sign search for other starting maps ([`crate::sign_starts`]).
    StartSearch,
    /// The screening of the starting maps when there are several ([`crate::screen`]).
    Screening,
    /// The point map of the chosen starting map.
    PointMap,
    /// ICP or ZoomOut of the chosen starting map (and the final point map); of every
    /// finalist when the final round runs ([`crate::final_round`]).
    Refinement,
    /// The extrinsic alignment of the refined map ([`crate::extrinsic_alignment`]).
    Alignment,
}

impl Stage {
    /// Every stage, in running order.
    pub const ALL: [Stage; 8] = [
        Stage::Spectra,
        Stage::Descriptors,
        Stage::FunctionalMap,
        Stage::StartSearch,
        Stage::Screening,
        Stage::PointMap,
        Stage::Refinement,
        Stage::Alignment,
    ];

    /// Short name (column names of evaluation tables).
    pub fn name(self) -> &'static str {
        match self {
            Stage::Spectra => "spectra",
            Stage::Descriptors => "descriptors",
            Stage::FunctionalMap => "fmap",
            Stage::StartSearch => "starts",
            Stage::PointMap => "pointmap",
            Stage::Screening => "screening",
            Stage::Refinement => "refine",
            Stage::Alignment => "align",
        }
    }
}

impl fmt::Display for Stage {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Receives stage events (a progress bar, a log, or nothing).
pub trait Progress {
    /// `stage` starts.
    fn started(&mut self, stage: Stage);
    /// `stage` ended after `seconds`.
    fn finished(&mut self, stage: Stage, seconds: f64);
}

/// Ignores every event.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl Progress for Silent {
    fn started(&mut self, _: Stage) {}
    fn finished(&mut self, _: Stage, _: f64) {}
}

/// Seconds per stage, in running order (stages that did not run are absent).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Timings {
    /// `(stage, seconds)`.
    pub stages: Vec<(Stage, f64)>,
}

impl Timings {
    /// Seconds of one stage (0 when it did not run).
    pub fn seconds(&self, stage: Stage) -> f64 {
        self.stages
            .iter()
            .filter(|(s, _)| *s == stage)
            .map(|(_, t)| t)
            .sum()
    }

    /// Total seconds.
    pub fn total(&self) -> f64 {
        self.stages.iter().map(|(_, t)| t).sum()
    }
}

/// Runs `work` as `stage`: reports it and records its time.
pub(crate) fn timed<T>(
    stage: Stage,
    progress: &mut dyn Progress,
    timings: &mut Timings,
    work: impl FnOnce() -> T,
) -> T {
    progress.started(stage);
    let start = Instant::now();
    let out = work();
    let seconds = start.elapsed().as_secs_f64();
    timings.stages.push((stage, seconds));
    progress.finished(stage, seconds);
    out
}
