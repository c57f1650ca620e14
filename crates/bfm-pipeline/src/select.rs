//! The rule that chooses among screened candidates: the overlap test against the
//! descriptor solve, the orientation tolerance, and the rank ([`SelectionRule`]).

use bfm_mesh::{PointMap, TriMesh};

use crate::candidate::CandidateScore;
use crate::options::SelectionRule;

/// The fraction of A's vertices that the point maps `x` and `y` (A → B) send within
/// `radius · √area(B)` of each other (straight-line distance on B).
pub fn map_overlap(b: &TriMesh, x: &PointMap, y: &PointMap, radius: f64) -> f64 {
    let points = b.vertices();
    let limit = radius * b.total_area().sqrt();
    let close = x
        .iter()
        .zip(y.iter())
        .filter(|&(i, j)| (points[i] - points[j]).norm() <= limit)
        .count();
    close as f64 / x.len().max(1) as f64
}

/// The index of the chosen candidate. Candidates that overlap the descriptor solve's map
/// on less than `rule.min_overlap` of A are out ([`eligible`]: unless the test is waived
/// because everything it admits is poorly oriented; `min_overlap = 0` turns the test off, as
/// [`crate::StartSearch::extrinsic`] does: its rank sees the turned maps the test keeps out);
/// among the rest, those whose orientation agreement is within
/// `rule.orientation_tolerance` of the best one compete, and the lowest `rule.rank`
/// wins (energy, detail residual, detail residual per covered fraction of B, or extrinsic
/// residual; the first on ties). `None` when no candidate is left.
///
/// The energy and the detail alone cannot tell a map from its left/right mirror image
/// (both are symmetric under it, and the orientation term is weak), and the agreement
/// alone is too noisy to rank correct maps, hence the two steps. The energy does not see a
/// rotation of a human body either (the left/right and front/back mirrors composed: the
/// orientation is kept, the energy the same), which the sign starts sometimes land on; the
/// detail does (docs/algorithm.md, "The shell detail"). A start that agrees with the
/// descriptor solve nowhere is far more often such a rotation than a repair, hence the
/// overlap. The detail residual varies by a few percent between nearly equal maps, and a
/// partial flip can carry the detail as well as the correct map (one leg onto the other);
/// it folds, though, and covers less of B, which [`crate::CandidateRank::DetailPerCoverage`]
/// counts.
pub fn choose(scores: &[CandidateScore], rule: &SelectionRule) -> Option<usize> {
    let rank = rule.rank;
    let eligible = eligible(scores, rule);
    let best = best_agreement(scores, &eligible);
    let key = |s: &CandidateScore| rank.key(s);
    scores
        .iter()
        .enumerate()
        .filter(|&(i, s)| eligible[i] && s.agreement >= best - rule.orientation_tolerance)
        .min_by(|x, y| key(x.1).total_cmp(&key(y.1)))
        .map(|(i, _)| i)
}

/// Which of `scores` may compete at all: those that pass the overlap test
/// ([`SelectionRule::min_overlap`]; none when none does), or every one when the test is
/// waived ([`SelectionRule::overlap_waiver`]).
pub fn eligible(scores: &[CandidateScore], rule: &SelectionRule) -> Vec<bool> {
    if overlap_waived(scores, rule) {
        vec![true; scores.len()]
    } else {
        overlap_passes(scores, rule)
    }
}

/// Whether the overlap test is waived for `scores` ([`SelectionRule::overlap_waiver`]): some
/// candidate passes it, and the best orientation agreement among those that do lies more
/// than the waiver below the best of all.
pub fn overlap_waived(scores: &[CandidateScore], rule: &SelectionRule) -> bool {
    let best_passing = best_agreement(scores, &overlap_passes(scores, rule));
    let best = best_agreement(scores, &vec![true; scores.len()]);
    best_passing.is_finite() && best_passing < best - rule.overlap_waiver
}

/// Which of `scores` pass the overlap test ([`SelectionRule::min_overlap`]; all when it is 0).
fn overlap_passes(scores: &[CandidateScore], rule: &SelectionRule) -> Vec<bool> {
    scores
        .iter()
        .map(|s| s.overlap >= rule.min_overlap)
        .collect()
}

/// The best orientation agreement among the `scores` marked in `among` (−∞ when none).
fn best_agreement(scores: &[CandidateScore], among: &[bool]) -> f64 {
    scores
        .iter()
        .zip(among)
        .filter(|(_, &marked)| marked)
        .map(|(s, _)| s.agreement)
        .fold(f64::NEG_INFINITY, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::options::{CandidateRank, StartSearch};

    /// The rule with this tolerance, minimum overlap and rank, the overlap never waived.
    fn rule(tolerance: f64, min_overlap: f64, rank: CandidateRank) -> SelectionRule {
        SelectionRule {
            orientation_tolerance: tolerance,
            min_overlap,
            rank,
            overlap_waiver: 1.0,
            ..SelectionRule::default()
        }
    }

    fn score(agreement: f64, energy: f64, detail: f64, overlap: f64) -> CandidateScore {
        CandidateScore {
            agreement,
            energy,
            detail,
            overlap,
            coverage: 0.6,
            extrinsic: None,
        }
    }

    #[test]
    fn the_lowest_rank_among_the_well_oriented_overlapping_wins() {
        let (energy, detail) = (CandidateRank::Energy, CandidateRank::Detail);
        // A mirror image with the lowest energy is passed over.
        let scores = [
            score(0.95, 3.0, 0.1, 1.0),
            score(0.10, 1.0, 0.1, 0.5),
            score(0.90, 2.0, 0.3, 0.5),
        ];
        assert_eq!(choose(&scores, &rule(0.1, 0.2, energy)), Some(2));
        assert_eq!(choose(&scores, &rule(0.1, 0.2, detail)), Some(0));
        assert_eq!(choose(&scores, &rule(0.0, 0.2, energy)), Some(0));
        assert_eq!(choose(&scores, &rule(1.0, 0.2, energy)), Some(1));
        // Too little overlap: out, whatever its scores.
        let rotated = [score(0.50, 3.0, 1.0, 1.0), score(0.95, 1.0, 0.1, 0.1)];
        assert_eq!(choose(&rotated, &rule(0.1, 0.2, energy)), Some(0));
        assert_eq!(choose(&rotated, &rule(0.1, 0.0, energy)), Some(1));
        assert_eq!(choose(&rotated, &rule(0.1, 0.0, detail)), Some(1));
        assert_eq!(choose(&rotated, &rule(0.1, 1.1, detail)), None);
        assert_eq!(choose(&[], &rule(0.1, 0.2, detail)), None);
        // Ties keep the first.
        let tie = [score(0.9, 1.0, 0.2, 1.0), score(0.9, 1.0, 0.2, 1.0)];
        assert_eq!(choose(&tie, &rule(0.1, 0.2, energy)), Some(0));
        assert_eq!(choose(&tie, &rule(0.1, 0.2, detail)), Some(0));
    }

    #[test]
    fn the_extrinsic_search_keeps_candidates_that_overlap_nothing() {
        let with = |agreement: f64, overlap: f64, extrinsic: f64| CandidateScore {
            extrinsic: Some(extrinsic),
            ..score(agreement, 1.0, 0.1, overlap)
        };
        // The descriptor solve turned around: the correct start overlaps it nowhere.
        let scores = [
            with(0.9, 1.0, 3e-3),
            with(0.9, 0.0, 1e-3),
            with(0.5, 0.0, 1e-4),
        ];
        let search = |tolerance: f64| SelectionRule {
            orientation_tolerance: tolerance,
            ..StartSearch::default().extrinsic().rule
        };
        assert_eq!(search(0.1).min_overlap, 0.0);
        assert_eq!(choose(&scores, &search(0.1)), Some(1));
        assert_eq!(choose(&scores, &search(1.0)), Some(2));
        // The rank alone keeps the overlap test.
        assert_eq!(
            choose(&scores, &rule(0.1, 0.2, CandidateRank::Extrinsic)),
            Some(0)
        );
        assert_eq!(
            choose(&scores, &rule(0.1, 0.2, CandidateRank::Detail)),
            Some(0)
        );
    }

    #[test]
    fn the_overlap_test_is_waived_when_all_it_admits_is_turned_inside_out() {
        // The descriptor solve (first) is partly turned inside out; the well-oriented
        // start overlaps it nowhere.
        let scores = [score(0.55, 1.0, 0.3, 1.0), score(0.90, 1.0, 0.2, 0.0)];
        let waived = |waiver: f64| SelectionRule {
            overlap_waiver: waiver,
            ..rule(0.1, 0.2, CandidateRank::Detail)
        };
        assert_eq!(eligible(&scores, &waived(0.2)), [true, true]);
        assert_eq!(choose(&scores, &waived(0.2)), Some(1));
        // Within the waiver the test holds.
        assert_eq!(eligible(&scores, &waived(0.4)), [true, false]);
        assert_eq!(choose(&scores, &waived(0.4)), Some(0));
        // A well-oriented descriptor solve keeps the test, whatever the rest.
        let kept = [score(0.88, 1.0, 0.3, 1.0), score(0.95, 1.0, 0.2, 0.0)];
        assert_eq!(choose(&kept, &waived(0.2)), Some(0));
    }

    #[test]
    fn the_coverage_rank_passes_over_a_fold_with_a_slightly_lower_detail() {
        let per_coverage = CandidateRank::DetailPerCoverage;
        let correct = score(0.90, 1.0, 0.40, 1.0);
        let folded = CandidateScore {
            coverage: 0.55,
            ..score(0.90, 1.0, 0.39, 0.8)
        };
        let scores = [correct, folded];
        assert_eq!(
            choose(&scores, &rule(0.1, 0.2, CandidateRank::Detail)),
            Some(1)
        );
        assert_eq!(choose(&scores, &rule(0.1, 0.2, per_coverage)), Some(0));
        // At equal coverage it is the detail rank.
        let even = [correct, score(0.90, 1.0, 0.39, 0.8)];
        assert_eq!(choose(&even, &rule(0.1, 0.2, per_coverage)), Some(1));
        // The orientation and overlap tests come first.
        let flipped = CandidateScore {
            coverage: 0.7,
            ..score(0.30, 1.0, 0.2, 1.0)
        };
        assert_eq!(
            choose(&[correct, flipped], &rule(0.1, 0.2, per_coverage)),
            Some(0)
        );
    }

    #[test]
    fn overlap_counts_the_vertices_mapped_close_together() {
        let b = bfm_shapes::grid(3);
        let x = PointMap::from_indices(0..8, 16).unwrap();
        let y = PointMap::from_indices((0..8).map(|v| if v == 0 { 15 } else { v }), 16);
        let y = y.unwrap(); // vertex 0 sent to the far corner
        assert_eq!(map_overlap(&b, &x, &x, 0.01), 1.0);
        assert_eq!(map_overlap(&b, &x, &y, 0.5), 7.0 / 8.0);
        assert_eq!(map_overlap(&b, &x, &y, 2.0), 1.0);
    }
}
