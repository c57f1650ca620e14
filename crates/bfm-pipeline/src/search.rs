//! The start search run: its [`Round`]s one after the other, each adding candidates from
//! its sources, screening them (or refining them fully) and choosing among them.

use bfm_descriptors::ConstraintSet;
use bfm_fmap::FmapProblem;
use bfm_mesh::PointMap;
use rayon::prelude::*;

use crate::candidate::{CandidateScore, Screened, Start};
use crate::error::PipelineError;
use crate::extrinsic::ExtrinsicScore;
use crate::final_round::{final_round_with, unconfirmed, FinalRound};
use crate::options::MatchOptions;
use crate::pointmap::Refinement;
use crate::progress::{timed, Progress, Stage, Timings};
use crate::recovery::Recovery;
use crate::round::{CandidateSource, Round, RoundRefinement, RoundTrigger};
use crate::shape::PreparedShape;
use crate::solve::UserTerms;
use crate::starts::{lowest_sign_starts, oriented_solve, scored};

/// What a start search runs on: the pair, its functional-map problem and constraints, the
/// options, the recovery, the refinement and the user's energy terms.
pub(crate) struct Search<'a> {
    pub a: &'a PreparedShape,
    pub b: &'a PreparedShape,
    pub problem: &'a FmapProblem,
    pub constraints: &'a ConstraintSet,
    pub options: &'a MatchOptions,
    pub recovery: &'a Recovery,
    pub refinement: &'a dyn Refinement,
    pub terms: &'a UserTerms,
}

/// What a start search found.
pub(crate) struct SearchOutcome {
    /// Every screened start, the descriptor solve first (it alone when nothing was
    /// screened).
    pub starts: Vec<Start>,
    /// Their screenings, in the same order (empty when nothing was screened).
    pub screened: Vec<Screened>,
    /// The index of the screening's choice in `starts`.
    pub chosen: usize,
    /// What the full round chose, when one ran.
    pub full: Option<FinalRound>,
}

impl Search<'_> {
    /// Runs `rounds` from the descriptor solve's start `descriptor`. A round runs when its
    /// trigger holds for the choice so far (a trigger other than [`RoundTrigger::Always`]
    /// needs a screened choice); a round left with a single candidate and nothing screened
    /// chooses it without screening.
    pub(crate) fn run(
        &self,
        descriptor: Start,
        rounds: &[Round],
        progress: &mut dyn Progress,
        timings: &mut Timings,
    ) -> Result<SearchOutcome, PipelineError> {
        let mut outcome = SearchOutcome {
            starts: vec![descriptor],
            screened: Vec::new(),
            chosen: 0,
            full: None,
        };
        let mut signs = SignStarts::of(rounds);
        for round in rounds {
            if !self.triggered(round.when, &outcome) {
                continue;
            }
            match round.refinement {
                RoundRefinement::Screening => {
                    if round.sources.iter().any(CandidateSource::is_sign_starts) {
                        signs.load(self, progress, timings)?;
                    }
                    timed(Stage::Screening, progress, timings, || {
                        let new = self.generate(&round.sources, &signs)?;
                        outcome.starts.extend(new);
                        if outcome.starts.len() > 1 || !outcome.screened.is_empty() {
                            self.screen_new(&mut outcome)?;
                        }
                        Ok::<_, PipelineError>(())
                    })?;
                }
                RoundRefinement::Full => {
                    // The round's sources in the options the final round reads.
                    let mut options = self.options.clone();
                    (options.search.finalists, options.search.repair) = finals(&round.sources);
                    let full = timed(Stage::Refinement, progress, timings, || {
                        final_round_with(
                            self.a,
                            self.b,
                            self.problem,
                            &outcome.starts,
                            &outcome.screened,
                            outcome.chosen,
                            &options,
                            self.recovery,
                            self.refinement,
                        )
                    })?;
                    outcome.full = Some(full);
                    break;
                }
            }
        }
        Ok(outcome)
    }

    /// Whether a round with trigger `when` runs after `outcome`.
    fn triggered(&self, when: RoundTrigger, outcome: &SearchOutcome) -> bool {
        let Some(choice) = outcome.screened.get(outcome.chosen) else {
            return when == RoundTrigger::Always;
        };
        match when {
            RoundTrigger::Always => true,
            RoundTrigger::AgreementBelow(below) => choice.score.agreement < below,
            RoundTrigger::Unconfirmed(below) => unconfirmed(
                self.b.mesh(),
                &outcome.screened,
                outcome.chosen,
                &self.options.search.rule,
                below,
            ),
        }
    }

    /// The starts of a screening round's `sources`, in order (the sign starts from
    /// `signs`, loaded before).
    fn generate(
        &self,
        sources: &[CandidateSource],
        signs: &SignStarts,
    ) -> Result<Vec<Start>, PipelineError> {
        let mut starts = Vec::new();
        for source in sources {
            match *source {
                CandidateSource::SignStarts { from, to } => {
                    let all = signs.loaded();
                    starts.extend_from_slice(&all[from.min(all.len())..to.min(all.len())]);
                }
                CandidateSource::OrientedSolve { weight } if self.options.energy.orientation => {
                    starts.push(oriented_solve(
                        self.a,
                        self.b,
                        self.constraints,
                        self.options,
                        self.terms,
                        weight,
                    )?);
                }
                CandidateSource::OrientedSolve { .. } => {}
                CandidateSource::Finalists { .. } | CandidateSource::Repaired => {
                    return Err(PipelineError::InvalidOption(
                        "finalists and repairs need a start search round that refines fully".into(),
                    ));
                }
            }
        }
        Ok(starts)
    }

    /// Screens the starts of `outcome` not screened yet, side by side (the descriptor
    /// solve first: the reference of the others' overlaps), and chooses again among all.
    fn screen_new(&self, outcome: &mut SearchOutcome) -> Result<(), PipelineError> {
        let (a, b, options) = (self.a, self.b, self.options);
        let screening = options.screening();
        let extrinsic = ExtrinsicScore::for_rank(a, b, options)?;
        let new = &outcome.starts[outcome.screened.len()..];
        let refined = new
            .par_iter()
            .map(|start| {
                self.refinement
                    .refine(a, b, start.c.view(), &screening, self.recovery)
            })
            .collect::<Result<Vec<_>, PipelineError>>()?;
        let mut refined = refined.into_iter();
        let score = |candidate, reference: Option<&PointMap>| {
            scored(
                a,
                b,
                self.problem,
                candidate,
                options,
                reference,
                extrinsic.as_ref(),
            )
        };
        if outcome.screened.is_empty() {
            if let Some(first) = refined.next() {
                outcome.screened.push(score(first, None)?);
            }
        }
        let reference = outcome.screened[0].map.clone();
        let rest = refined
            .collect::<Vec<_>>()
            .into_par_iter()
            .map(|candidate| score(candidate, Some(&reference)))
            .collect::<Result<Vec<_>, PipelineError>>()?;
        outcome.screened.extend(rest);
        let scores: Vec<CandidateScore> = outcome.screened.iter().map(|c| c.score).collect();
        outcome.chosen = options.search.choose(&scores).unwrap_or(0);
        Ok(())
    }
}

/// The finalists' count and whether they are repaired, from a full round's sources.
fn finals(sources: &[CandidateSource]) -> (usize, bool) {
    let count = sources.iter().find_map(|s| match s {
        CandidateSource::Finalists { count } => Some(*count),
        _ => None,
    });
    let repair = sources.contains(&CandidateSource::Repaired);
    (count.unwrap_or(1), repair)
}

/// The sign starts of a search, enumerated once, when a round first needs them, for the
/// largest rank any round takes.
struct SignStarts {
    wanted: usize,
    starts: Option<Vec<Start>>,
}

impl SignStarts {
    fn of(rounds: &[Round]) -> Self {
        let wanted = rounds
            .iter()
            .flat_map(|r| &r.sources)
            .filter_map(|s| match s {
                CandidateSource::SignStarts { to, .. } => Some(*to),
                _ => None,
            })
            .max()
            .unwrap_or(0);
        Self {
            wanted,
            starts: None,
        }
    }

    /// Enumerates the sign starts unless done before.
    fn load(
        &mut self,
        search: &Search<'_>,
        progress: &mut dyn Progress,
        timings: &mut Timings,
    ) -> Result<(), PipelineError> {
        if self.starts.is_none() {
            let starts = timed(Stage::StartSearch, progress, timings, || {
                lowest_sign_starts(
                    search.a,
                    search.b,
                    search.problem,
                    &search.options.search,
                    self.wanted,
                )
            })?;
            self.starts = Some(starts);
        }
        Ok(())
    }

    /// The sign starts enumerated so far (none before [`SignStarts::load`]).
    fn loaded(&self) -> &[Start] {
        self.starts.as_deref().unwrap_or_default()
    }
}
