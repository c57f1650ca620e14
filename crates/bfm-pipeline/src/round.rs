//! The start search as data: the rounds it runs, each a set of candidates from named
//! sources, refined, scored and chosen among by the [`crate::SelectionRule`].
//! [`rounds`] writes down the plan that [`crate::StartSearch`] describes;
//! [`crate::MatcherBuilder::rounds`] runs another.

use crate::error::PipelineError;
use crate::options::MatchOptions;

/// One round of the start search: when it runs, where its candidates come from, and how
/// they are refined before the rule chooses among them.
///
/// The descriptor solve is always the first candidate (the reference of the overlap test,
/// [`crate::SelectionRule::min_overlap`]); a round adds candidates to those of the rounds
/// before it, and a screening round chooses among all of them.
#[derive(Debug, Clone, PartialEq)]
pub struct Round {
    /// When the round runs, judged on the choice of the rounds before it.
    pub when: RoundTrigger,
    /// Where its candidates come from, in order.
    pub sources: Vec<CandidateSource>,
    /// How its candidates are refined before they are scored.
    pub refinement: RoundRefinement,
}

/// When a round runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RoundTrigger {
    /// Always.
    Always,
    /// When the choice so far has an orientation agreement below this (a map partly turned
    /// inside out; [`crate::SelectionRule::widen_below`] by default).
    AgreementBelow(f64),
    /// When the choice so far has an orientation agreement below this, no independent
    /// start confirms it and the overlap test was not waived ([`crate::needs_final_round`],
    /// with [`crate::SelectionRule::final_below`] by default).
    Unconfirmed(f64),
}

/// Where a round's candidates come from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CandidateSource {
    /// The sign starts ranked `from..to` by energy, distinct from each other
    /// ([`crate::sign_starts`]; the enumeration is run once, for the largest `to`).
    SignStarts {
        /// The first rank taken (0: the lowest energy).
        from: usize,
        /// One past the last rank taken.
        to: usize,
    },
    /// The descriptor solve again, with the orientation-preserving term at this weight
    /// ([`crate::oriented_start`], [`crate::StartOrigin::Oriented`]).
    OrientedSolve {
        /// The term's weight (1 weighs it like the descriptor term).
        weight: f64,
    },
    /// The best screened candidates so far: the choice, then the lowest
    /// [`crate::SelectionRule::rank`] among those that pass the overlap test, skipping any
    /// that nearly coincides with one before it ([`crate::SelectionRule::duplicate_overlap`]),
    /// `count` in all. Only in a [`RoundRefinement::Full`] round.
    Finalists {
        /// How many at most (at least the choice itself).
        count: usize,
    },
    /// Each finalist's screened map with its flipped parts composed with B's intrinsic
    /// symmetry ([`crate::repair_flips`], [`crate::StartOrigin::Repaired`]); it competes
    /// only if it covers about as much of B ([`crate::repair_competes`]). Only in a
    /// [`RoundRefinement::Full`] round, after [`CandidateSource::Finalists`].
    Repaired,
}

impl CandidateSource {
    /// Whether this source takes sign starts.
    pub fn is_sign_starts(&self) -> bool {
        matches!(self, Self::SignStarts { .. })
    }
}

/// How a round refines its candidates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RoundRefinement {
    /// Refined on the search's samples ([`crate::MatchOptions::screening`]), scored, and
    /// chosen among with the candidates of the rounds before; the chosen one is refined
    /// fully once the rounds are over.
    Screening,
    /// Refined fully ([`crate::final_round`]): the rule chooses among the final maps, and
    /// another replaces the screening's choice only by
    /// [`crate::SelectionRule::final_margin`]. The last round run.
    Full,
}

/// The rounds that `options.search` describes (none when the search is off):
///
/// 1. always: the first [`crate::StartSearch::sign_starts`] sign starts, screened;
/// 2. when the choice's agreement lies below [`crate::SelectionRule::widen_below`]: the
///    sign starts up to [`crate::StartSearch::sign_starts_widened`] and the oriented solve
///    ([`crate::StartSearch::widen_orientation`], when the orientation term is on),
///    screened;
/// 3. when the choice is still poorly oriented and unconfirmed
///    ([`crate::SelectionRule::final_below`]): the [`crate::StartSearch::finalists`] and,
///    with [`crate::StartSearch::repair`], their repairs, refined fully.
pub fn rounds(options: &MatchOptions) -> Vec<Round> {
    let search = &options.search;
    if !search.is_on() {
        return Vec::new();
    }
    let (first, widened) = (
        search.sign_starts,
        search.sign_starts.max(search.sign_starts_widened),
    );
    let mut widen = vec![CandidateSource::SignStarts {
        from: first,
        to: widened,
    }];
    if search.widen_orientation > 0.0 && options.energy.orientation {
        widen.push(CandidateSource::OrientedSolve {
            weight: search.widen_orientation,
        });
    }
    let mut finals = vec![CandidateSource::Finalists {
        count: search.finalists,
    }];
    if search.repair {
        finals.push(CandidateSource::Repaired);
    }
    vec![
        Round {
            when: RoundTrigger::Always,
            sources: vec![CandidateSource::SignStarts { from: 0, to: first }],
            refinement: RoundRefinement::Screening,
        },
        Round {
            when: RoundTrigger::AgreementBelow(search.rule.widen_below),
            sources: widen,
            refinement: RoundRefinement::Screening,
        },
        Round {
            when: RoundTrigger::Unconfirmed(search.rule.final_below),
            sources: finals,
            refinement: RoundRefinement::Full,
        },
    ]
}

/// Checks that `rounds` can run: a full round only last, with its finalists before any
/// repair; finalists and repairs only in a full round; sign-start ranks and weights in
/// range. The error names the round (from 1) and the problem.
pub fn check_rounds(rounds: &[Round]) -> Result<(), PipelineError> {
    let invalid = |i: usize, problem: &str| {
        Err(PipelineError::InvalidOption(format!(
            "start search round {}: {problem}",
            i + 1
        )))
    };
    for (i, round) in rounds.iter().enumerate() {
        let full = round.refinement == RoundRefinement::Full;
        if full && i + 1 != rounds.len() {
            return invalid(i, "a round that refines fully must be the last");
        }
        match round.when {
            RoundTrigger::AgreementBelow(x) | RoundTrigger::Unconfirmed(x)
                if !(0.0..=1.0).contains(&x) =>
            {
                return invalid(i, &format!("agreement threshold {x} is not in [0, 1]"));
            }
            _ => {}
        }
        let mut finalists = false;
        for source in &round.sources {
            match *source {
                CandidateSource::SignStarts { from, to } if from > to || to > 1 << 16 => {
                    return invalid(
                        i,
                        &format!("sign-start ranks {from}..{to} are not a range within 2^16"),
                    );
                }
                CandidateSource::OrientedSolve { weight }
                    if !(weight.is_finite() && weight > 0.0) =>
                {
                    return invalid(
                        i,
                        &format!("oriented solve weight {weight} is not positive"),
                    );
                }
                CandidateSource::Finalists { .. } | CandidateSource::Repaired if !full => {
                    return invalid(i, "finalists and repairs need a round that refines fully");
                }
                CandidateSource::SignStarts { .. } | CandidateSource::OrientedSolve { .. }
                    if full =>
                {
                    return invalid(
                        i,
                        "a round that refines fully takes finalists and repairs only",
                    );
                }
                CandidateSource::Finalists { .. } => finalists = true,
                CandidateSource::Repaired if !finalists => {
                    return invalid(i, "repairs need the finalists before them");
                }
                _ => {}
            }
        }
        if full && !finalists {
            return invalid(i, "a round that refines fully needs finalists");
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::options::StartSearch;

    #[test]
    fn the_default_search_runs_three_rounds_that_check() {
        let options = MatchOptions::default();
        let plan = rounds(&options);
        assert_eq!(plan.len(), 3);
        assert_eq!(plan[0].when, RoundTrigger::Always);
        assert_eq!(plan[2].refinement, RoundRefinement::Full);
        check_rounds(&plan).unwrap();
        let off = MatchOptions {
            search: StartSearch::off(),
            ..MatchOptions::default()
        };
        assert!(rounds(&off).is_empty());
    }

    #[test]
    fn the_widened_round_follows_the_options() {
        let mut options = MatchOptions::default();
        options.search.sign_starts = 3;
        options.search.sign_starts_widened = 1;
        options.energy.orientation = false;
        let plan = rounds(&options);
        assert_eq!(
            plan[1].sources,
            vec![CandidateSource::SignStarts { from: 3, to: 3 }]
        );
        options.search.repair = false;
        assert_eq!(
            rounds(&options)[2].sources,
            vec![CandidateSource::Finalists {
                count: options.search.finalists
            }]
        );
    }

    #[test]
    fn rounds_that_cannot_run_are_refused_by_number() {
        let plan = rounds(&MatchOptions::default());
        let message = |rounds: &[Round]| check_rounds(rounds).unwrap_err().to_string();
        // The full round before a screening one.
        let swapped = [plan[2].clone(), plan[0].clone()];
        assert!(message(&swapped).contains("round 1: a round that refines fully must be the last"));
        // Repairs in a screening round, or before the finalists.
        let mut repairs = plan[0].clone();
        repairs.sources.push(CandidateSource::Repaired);
        assert!(message(&[repairs]).contains("round 1: finalists and repairs"));
        let mut reversed = plan[2].clone();
        reversed.sources.reverse();
        assert!(message(&[plan[0].clone(), reversed]).contains("round 2: repairs need"));
        // Out-of-range ranks and thresholds.
        let mut ranks = plan[0].clone();
        ranks.sources = vec![CandidateSource::SignStarts { from: 4, to: 2 }];
        assert!(message(&[ranks]).contains("ranks 4..2"));
        let mut threshold = plan[1].clone();
        threshold.when = RoundTrigger::AgreementBelow(1.5);
        assert!(message(&[plan[0].clone(), threshold]).contains("threshold 1.5"));
    }
}
