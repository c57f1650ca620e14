//! The final round: when the screening's choice is uncertain, the best candidates are
//! refined fully, with and without their flips repaired, and the rule chooses among their
//! final maps.

use bfm_fmap::FmapProblem;
use bfm_mesh::{PointMap, TriMesh};
use ndarray::Array2;
use rayon::prelude::*;

use crate::candidate::{CandidateScore, Screened, Start};
use crate::error::PipelineError;
use crate::extrinsic::ExtrinsicScore;
use crate::options::{MatchOptions, SelectionRule, StartSearch};
use crate::pointmap::{refine_chosen_with, BuiltinRefinement, Refinement};
use crate::recovery::Recovery;
use crate::select::{eligible, map_overlap, overlap_waived};
use crate::shape::PreparedShape;
use crate::starts::candidate_score;
use crate::symmetry::{intrinsic_symmetry, repair_flips, repaired_start};

/// What the final round chose.
#[derive(Debug, Clone, PartialEq)]
pub struct FinalRound {
    /// The start of the chosen final map.
    pub start: Start,
    /// The chosen final functional map.
    pub fmap: Array2<f64>,
    /// Its point map A → B.
    pub map: PointMap,
    /// Every finalist's start and the score of its final map, in the order refined.
    pub finalists: Vec<(Start, CandidateScore)>,
}

/// Refines the finalists among `screened` (the screened candidates of `starts`, the
/// descriptor solve first; `chosen` the screening's choice) fully, their final point maps
/// by `recovery`, and chooses among their final maps.
///
/// The finalists are the screening's choice and, up to [`crate::StartSearch::finalists`]
/// in all, the candidates of lowest rank among those that pass the overlap test, skipping
/// any whose screened map nearly coincides with one before it ([`SelectionRule::duplicate_overlap`]). With
/// [`crate::StartSearch::repair`], each finalist's screened map is also repaired through
/// B's intrinsic symmetry ([`crate::repair_flips`]) and refined from there; a repaired
/// final map competes only if it covers about as much of B as its finalist's
/// ([`repair_competes`]). Every final
/// map is scored like a screened one ([`candidate_score`], the overlap against the
/// descriptor solve's screened map) and [`crate::choose`] picks one, which replaces the
/// screening's choice only if its rank is lower by more than
/// [`crate::SelectionRule::final_margin`] and its orientation agreement at most half the
/// [`crate::SelectionRule::orientation_tolerance`] lower.
///
/// The screening refines on 500 samples and compares candidates before the last
/// refinement has settled them: on the FAUST pairs the screening gets wrong, the best
/// final map among the finalists is far better than the screened choice, and the rule
/// finds it more often on final maps than on screened ones (docs/experiments.md, "Final
/// round").
pub fn final_round(
    a: &PreparedShape,
    b: &PreparedShape,
    problem: &FmapProblem,
    starts: &[Start],
    screened: &[Screened],
    chosen: usize,
    options: &MatchOptions,
    recovery: &Recovery,
) -> Result<FinalRound, PipelineError> {
    final_round_with(
        a,
        b,
        problem,
        starts,
        screened,
        chosen,
        options,
        recovery,
        &BuiltinRefinement,
    )
}

/// [`final_round`] with the entrants refined by `refinement`.
pub(crate) fn final_round_with(
    a: &PreparedShape,
    b: &PreparedShape,
    problem: &FmapProblem,
    starts: &[Start],
    screened: &[Screened],
    chosen: usize,
    options: &MatchOptions,
    recovery: &Recovery,
    refinement: &dyn Refinement,
) -> Result<FinalRound, PipelineError> {
    let search = &options.search;
    let rank = search.rule.rank;
    let scores: Vec<CandidateScore> = screened.iter().map(|s| s.score).collect();
    let eligible = eligible(&scores, &search.rule);
    let mut order: Vec<usize> = (0..screened.len()).filter(|&i| eligible[i]).collect();
    order.sort_by(|&i, &j| {
        rank.key(&screened[i].score)
            .total_cmp(&rank.key(&screened[j].score))
            .then(i.cmp(&j))
    });
    order.retain(|&i| i != chosen);
    order.insert(0, chosen);
    // Candidates whose screened maps nearly coincide refine to nearly the same map.
    let mut distinct: Vec<usize> = Vec::new();
    for i in order {
        let map = &screened[i].map;
        if distinct
            .iter()
            .all(|&j| !same_map(b, map, &screened[j].map, search))
        {
            distinct.push(i);
        }
    }
    distinct.truncate(search.finalists.max(1));
    let symmetry = if search.repair {
        intrinsic_symmetry(b, options)?
    } else {
        None
    };
    let reference = screened.first().map(|s| &s.map);
    // Each finalist resumes from its screened map; each repaired one starts from its
    // repaired map and remembers the finalist (by position) it came from.
    let mut jobs: Vec<(Start, Option<&Screened>, Option<usize>)> = distinct
        .iter()
        .map(|&i| (starts[i].clone(), Some(&screened[i]), None))
        .collect();
    if let Some(symmetry) = &symmetry {
        for (original, &i) in distinct.iter().enumerate() {
            let map = repair_flips(a, b, &screened[i].map, symmetry, search.repair_k)?.map;
            if !distinct
                .iter()
                .any(|&j| same_map(b, &map, &screened[j].map, search))
            {
                jobs.push((repaired_start(a, b, &map, options)?, None, Some(original)));
            }
        }
    }
    // The refinements are independent: they run side by side, in the order above.
    let mut entrants = jobs
        .into_par_iter()
        .map(|(start, screened, original)| {
            let (c, map) =
                refine_chosen_with(a, b, &start, screened, options, recovery, refinement)?;
            Ok(Entrant {
                start,
                c,
                map,
                original,
            })
        })
        .collect::<Result<Vec<_>, PipelineError>>()?;
    let extrinsic = ExtrinsicScore::for_rank(a, b, options)?;
    let scores = entrants
        .par_iter()
        .map(|e| {
            candidate_score(
                a,
                b,
                problem,
                &e.map,
                options,
                reference,
                extrinsic.as_ref(),
            )
        })
        .collect::<Result<Vec<_>, PipelineError>>()?;
    let competing: Vec<usize> = (0..entrants.len())
        .filter(|&i| {
            entrants[i].original.map_or(true, |o| {
                repair_competes(&scores[i], &scores[o], &search.rule)
            })
        })
        .collect();
    let competing_scores: Vec<CandidateScore> = competing.iter().map(|&i| scores[i]).collect();
    // The screened choice (the first entrant) keeps its place unless another competing
    // final map ranks lower (by more than the margin) and keeps the orientation about as
    // well.
    let winner = search.choose(&competing_scores).map_or(0, |w| competing[w]);
    let replaces = |i: usize| {
        let (new, old) = (&scores[i], &scores[0]);
        rank.key(new) < (1.0 - search.rule.final_margin) * rank.key(old)
            && new.agreement >= old.agreement - search.rule.final_orientation_slack
    };
    let chosen = if replaces(winner) { winner } else { 0 };
    let finalists: Vec<(Start, CandidateScore)> = entrants
        .iter()
        .zip(&scores)
        .map(|(e, score)| (e.start.clone(), *score))
        .collect();
    let Entrant {
        start,
        c: fmap,
        map,
        ..
    } = entrants.swap_remove(chosen);
    Ok(FinalRound {
        start,
        fmap,
        map,
        finalists,
    })
}

/// A finalist's final map, or a repaired finalist's.
struct Entrant {
    start: Start,
    c: Array2<f64>,
    map: PointMap,
    /// For a repaired entrant, the index of the entrant it was repaired from.
    original: Option<usize>,
}

/// Whether a repaired finalist's final map (score `repaired`) competes in the final round
/// against the final map of the finalist it was repaired from (score `original`): only if
/// it covers at least as much of B, up to [`SelectionRule::repair_coverage_slack`].
///
/// A correct repair unfolds a part that was mapped onto its mirror image, so the map
/// covers more of B. Composing a correct part with the symmetry folds it onto the image
/// of its twin instead (one hand onto the other), and the coverage drops — while the
/// orientation agreement, which the repair raises by construction, and the detail
/// residual can both improve (docs/experiments.md, "Coverage guard").
pub fn repair_competes(
    repaired: &CandidateScore,
    original: &CandidateScore,
    rule: &SelectionRule,
) -> bool {
    repaired.coverage >= original.coverage - rule.repair_coverage_slack
}

/// Whether the screening's choice `chosen` among `screened` (the descriptor solve first)
/// goes to the final round: its orientation agreement lies below
/// [`crate::SelectionRule::final_below`] and the two independent kinds of start do not confirm each
/// other there — the descriptor solve's screened map and every other candidate's overlap
/// the chosen one on less than [`crate::SelectionRule::confirm_overlap`] of A (for the descriptor
/// solve chosen, every other candidate; for another chosen, the descriptor solve). Never
/// when the overlap test was waived ([`crate::overlap_waived`]): the confirmation and the
/// final round's rule lean on the descriptor solve, which the waiver has found turned.
pub fn needs_final_round(
    b: &TriMesh,
    screened: &[Screened],
    chosen: usize,
    search: &StartSearch,
) -> bool {
    search.is_on() && unconfirmed(b, screened, chosen, &search.rule, search.rule.final_below)
}

/// Whether the choice `chosen` among `screened` has an orientation agreement below
/// `below`, no independent start confirms it and the overlap test was not waived
/// ([`needs_final_round`] with another threshold).
pub(crate) fn unconfirmed(
    b: &TriMesh,
    screened: &[Screened],
    chosen: usize,
    rule: &SelectionRule,
    below: f64,
) -> bool {
    let Some(choice) = screened.get(chosen) else {
        return false;
    };
    if screened.len() < 2 || choice.score.agreement >= below {
        return false;
    }
    let scores: Vec<CandidateScore> = screened.iter().map(|s| s.score).collect();
    if overlap_waived(&scores, rule) {
        return false;
    }
    let overlap = |other: &Screened| map_overlap(b, &choice.map, &other.map, rule.overlap_radius);
    let confirmed = if chosen == 0 {
        screened[1..]
            .iter()
            .any(|other| overlap(other) >= rule.confirm_overlap)
    } else {
        overlap(&screened[0]) >= rule.confirm_overlap
    };
    !confirmed
}

/// Whether two point maps A → B send at least [`SelectionRule::duplicate_overlap`] of A within the
/// overlap radius of each other ([`map_overlap`]).
fn same_map(b: &PreparedShape, x: &PointMap, y: &PointMap, search: &StartSearch) -> bool {
    map_overlap(b.mesh(), x, y, search.rule.overlap_radius) >= search.rule.duplicate_overlap
}

#[cfg(test)]
mod tests {
    use super::*;

    fn screened(map: PointMap, agreement: f64) -> Screened {
        Screened {
            c: Array2::zeros((1, 1)),
            map,
            score: CandidateScore {
                agreement,
                energy: 0.0,
                detail: 0.1,
                overlap: 1.0,
                coverage: 0.5,
                extrinsic: None,
            },
        }
    }

    /// The 4 × 4 grid and two maps onto it that overlap nowhere: the identity and the
    /// reversal.
    fn grid_and_two_maps() -> (TriMesh, PointMap, PointMap) {
        let b = bfm_shapes::grid(3);
        let here = PointMap::identity(16);
        let elsewhere = PointMap::from_indices((0..16).map(|v| 15 - v), 16).unwrap();
        (b, here, elsewhere)
    }

    #[test]
    fn a_repair_that_covers_less_of_b_does_not_compete() {
        let original = screened(PointMap::identity(0), 0.8).score;
        let with = |coverage: f64| CandidateScore {
            coverage,
            agreement: 0.95,
            detail: 0.05,
            ..original
        };
        let rule = SelectionRule::default();
        let slack = rule.repair_coverage_slack;
        assert!(repair_competes(&with(0.55), &original, &rule));
        assert!(repair_competes(&with(0.5), &original, &rule));
        assert!(repair_competes(&with(0.5 - slack / 2.0), &original, &rule));
        assert!(!repair_competes(&with(0.5 - 2.0 * slack), &original, &rule));
    }

    #[test]
    fn an_unconfirmed_choice_below_the_agreement_goes_to_the_final_round() {
        let (b, here, elsewhere) = grid_and_two_maps();
        let search = StartSearch::default();
        let low = search.rule.final_below - 0.1;
        // The descriptor solve chosen, a sign start elsewhere: unconfirmed.
        let split = [
            screened(here.clone(), low),
            screened(elsewhere.clone(), low),
        ];
        assert!(needs_final_round(&b, &split, 0, &search));
        assert!(needs_final_round(&b, &split, 1, &search));
        // A sign start that lands on the descriptor solve's map confirms it, either way.
        let agreeing = [
            screened(here.clone(), low),
            screened(elsewhere.clone(), low),
            screened(here.clone(), low),
        ];
        assert!(!needs_final_round(&b, &agreeing, 0, &search));
        assert!(!needs_final_round(&b, &agreeing, 2, &search));
        // The chosen sign start is confirmed only by the descriptor solve.
        let signs_only = [
            screened(elsewhere.clone(), low),
            screened(here.clone(), low),
            screened(here.clone(), low),
        ];
        assert!(needs_final_round(&b, &signs_only, 1, &search));
        // A well-oriented choice, a single candidate, or the search off: no final round.
        let oriented = [screened(here.clone(), 0.99), screened(elsewhere, 0.99)];
        assert!(!needs_final_round(&b, &oriented, 0, &search));
        assert!(!needs_final_round(&b, &split[..1], 0, &search));
        assert!(!needs_final_round(&b, &split, 0, &StartSearch::off()));
        assert!(!needs_final_round(&b, &split, 5, &search));
    }

    #[test]
    fn no_final_round_when_the_overlap_test_was_waived() {
        let (b, here, elsewhere) = grid_and_two_maps();
        let search = StartSearch::default();
        // A poorly oriented descriptor solve and a well-oriented start that overlaps it
        // nowhere: the test is waived, the start chosen, and no final round runs.
        let mut turned = screened(elsewhere, 0.9);
        turned.score.overlap = 0.0;
        let waived = [screened(here, 0.5), turned];
        let scores: Vec<CandidateScore> = waived.iter().map(|s| s.score).collect();
        assert!(overlap_waived(&scores, &search.rule));
        assert_eq!(search.choose(&scores), Some(1));
        assert!(!needs_final_round(&b, &waived, 1, &search));
        // Without the waiver the same choice would go to the final round.
        let mut kept = search.clone();
        kept.rule.overlap_waiver = 1.0;
        assert!(!overlap_waived(&scores, &kept.rule));
        assert!(needs_final_round(&b, &waived, 1, &kept));
    }
}
