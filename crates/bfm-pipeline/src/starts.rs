//! Starting maps besides the descriptor solve: the sign search over the first
//! eigenfunctions, and the rule that picks one refined candidate.

use bfm_assign::{coverage, PointMapRecovery};
use bfm_fmap::{fmap_from_pointmap, FmapProblem};
use bfm_mesh::TriMesh;
use bfm_refine::ZoomOut;
use bfm_spectral::{Basis, SpectralBasis};
use ndarray::{Array2, ArrayView1};
use rayon::prelude::*;

use crate::detail::{detail_residual, nn_step};
use crate::error::PipelineError;
use crate::extrinsic::ExtrinsicScore;
use crate::options::{MatchOptions, StartSearch};
use crate::pointmap::refine;
use crate::recovery::Recovery;
use crate::shape::{subsample, PreparedShape};

/// A starting functional map (`k_fmap × k_fmap`, coefficients on B to coefficients on A)
/// and where it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct Start {
    /// The map.
    pub c: Array2<f64>,
    /// Its origin.
    pub origin: StartOrigin,
}

/// Where a starting map came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StartOrigin {
    /// The minimizer of the functional-map energy (descriptors and regularizers).
    Descriptors,
    /// The sign search: bit `j` set means eigenfunction `j + 1` of A was matched to minus
    /// eigenfunction `j + 1` of B.
    Signs(u32),
    /// The minimizer of the functional-map energy with the orientation-preserving term at
    /// the weight [`StartSearch::widen_orientation`] (tried when the search widens).
    Oriented,
    /// A finalist's screened map with its flipped parts composed with B's intrinsic
    /// symmetry ([`crate::repair_flips`]; tried in the final round, [`crate::final_round`],
    /// with [`StartSearch::repair`]).
    Repaired,
}

/// The `max(search.sign_starts, search.sign_starts_widened)` sign starts of lowest energy, distinct
/// from each other (the pipeline screens the first `search.sign_starts`, and the rest when the
/// search widens, [`StartSearch::widen_below`]).
///
/// Near-isometric shapes have nearly equal low eigenfunctions up to sign, so the map is
/// close to `diag(±1)` on the first `m = search.sign_functions` of them (after the
/// constant one). Each of the `2^m` sign choices is upsampled by ZoomOut to
/// `k_fmap × k_fmap` (`search.step` functions at a time) on `search.samples` Euclidean
/// farthest points — its nearest-neighbour steps matching the shell detail too, with
/// weight `search.detail_weight` — scored by the functional-map energy `problem`, and the
/// lowest-energy ones are kept (lowest first), skipping any within
/// [`DUPLICATE_START_DISTANCE`] of one kept before it.
pub fn sign_starts(
    a: &PreparedShape,
    b: &PreparedShape,
    problem: &FmapProblem,
    search: &StartSearch,
) -> Result<Vec<Start>, PipelineError> {
    let (k, _) = problem.shape();
    let m = search.sign_functions.min(k.saturating_sub(1));
    if m == 0 || !search.is_on() {
        return Ok(Vec::new());
    }
    // The constant eigenfunctions may come out with either sign.
    let constant = constant_sign(&a.basis) * constant_sign(&b.basis);
    let upsampler = SignUpsampler::new(a, b, k, m, constant, search);
    let mut scored = (0..1u32 << m)
        .into_par_iter()
        .map(|signs| {
            let c = upsampler.upsample(a, b, signs)?;
            Ok((problem.value(c.view()), signs, c))
        })
        .collect::<Result<Vec<_>, PipelineError>>()?;
    scored.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
    let wanted = search.sign_starts.max(search.sign_starts_widened);
    let mut kept: Vec<Start> = Vec::with_capacity(wanted);
    for (_, signs, c) in scored {
        if kept.len() == wanted {
            break;
        }
        if kept.iter().all(|k| distinct(&k.c, &c)) {
            kept.push(Start {
                c,
                origin: StartOrigin::Signs(signs),
            });
        }
    }
    Ok(kept)
}

/// Upsamples the sign choices `diag(constant, ±1, …, ±1)` on the constant function and
/// the next `m` by ZoomOut to `k` functions, as the start search does: on `search.samples`
/// farthest points, `search.step` functions at a time, the nearest-neighbour steps matching
/// the shell detail with weight `search.detail_weight`.
pub(crate) struct SignUpsampler {
    zoomout: ZoomOut,
    step: Box<dyn PointMapRecovery>,
    m: usize,
    constant: f64,
}

impl SignUpsampler {
    /// The upsampler of maps from B to A.
    pub(crate) fn new(
        a: &PreparedShape,
        b: &PreparedShape,
        k: usize,
        m: usize,
        constant: f64,
        search: &StartSearch,
    ) -> Self {
        let sample = subsample(a, b, search.samples);
        let step = nn_step(a, b, Some(&sample), search.detail_weight);
        let zoomout = ZoomOut {
            k_final: k,
            step: search.step,
            subsample: Some(sample),
        };
        Self {
            zoomout,
            step,
            m,
            constant,
        }
    }

    /// The upsampled map of the sign choice `signs`: bit `j` set puts −1 on function `j + 1`.
    pub(crate) fn upsample(
        &self,
        a: &PreparedShape,
        b: &PreparedShape,
        signs: u32,
    ) -> Result<Array2<f64>, PipelineError> {
        let m = self.m;
        let mut c0 = Array2::<f64>::zeros((m + 1, m + 1));
        c0[[0, 0]] = self.constant;
        for j in 0..m {
            c0[[j + 1, j + 1]] = if signs >> j & 1 == 1 { -1.0 } else { 1.0 };
        }
        Ok(self
            .zoomout
            .upsample(&b.basis, &a.basis, c0.view(), self.step.as_ref())?)
    }
}

/// Relative Frobenius distance below which two upsampled sign starts count as one.
///
/// Sign choices that differ only on eigenfunctions the upsampling corrects converge to
/// the same map: on FAUST pairs the upsampled maps fall in clusters whose members lie
/// within 0.1–0.4 of each other while clusters lie 2.5–7.7 apart (`‖C‖ ≈ 5`), so the
/// threshold sits in a wide gap.
pub const DUPLICATE_START_DISTANCE: f64 = 0.2;

/// Whether `c` differs from `kept` by more than [`DUPLICATE_START_DISTANCE`] (relative to
/// `kept`).
fn distinct(kept: &Array2<f64>, c: &Array2<f64>) -> bool {
    let norm = |m: &Array2<f64>| m.iter().map(|x| x * x).sum::<f64>().sqrt();
    norm(&(kept - c)) > DUPLICATE_START_DISTANCE * norm(kept)
}

/// The sign of the sum of the first eigenfunction (the constant one).
fn constant_sign(basis: &SpectralBasis) -> f64 {
    let phi = basis.eigenvectors();
    let first: ArrayView1<'_, f64> = phi.column(0);
    if first.sum() < 0.0 {
        -1.0
    } else {
        1.0
    }
}

/// The screening of `start`: its refinement with [`MatchOptions::screening`] (point maps
/// by `recovery`), and the score of its point map; `reference` is the screened point map of
/// the descriptor solve (`None` when `start` is that solve).
pub fn screen(
    a: &PreparedShape,
    b: &PreparedShape,
    problem: &FmapProblem,
    start: &Start,
    options: &MatchOptions,
    recovery: &Recovery,
    reference: Option<&[usize]>,
) -> Result<Screened, PipelineError> {
    let (c, map) = refine(a, b, start.c.view(), &options.screening(), recovery)?;
    let extrinsic = ExtrinsicScore::for_rank(a, b, options)?;
    scored(
        a,
        b,
        problem,
        (c, map),
        options,
        reference,
        extrinsic.as_ref(),
    )
}

/// The screened candidate of a screening refinement `(c, map)`.
fn scored(
    a: &PreparedShape,
    b: &PreparedShape,
    problem: &FmapProblem,
    (c, map): (Array2<f64>, Vec<usize>),
    options: &MatchOptions,
    reference: Option<&[usize]>,
    extrinsic: Option<&ExtrinsicScore>,
) -> Result<Screened, PipelineError> {
    let score = candidate_score(a, b, problem, &map, options, reference, extrinsic)?;
    Ok(Screened { c, map, score })
}

/// The score of the point map `map` (A → B); `reference` is the descriptor solve's
/// screened map (`None`: `map` is that map); `extrinsic` the pair's extrinsic score
/// (`None`: [`CandidateScore::extrinsic`] is `None`; [`ExtrinsicScore::for_rank`] builds it
/// when the options' rank needs it).
pub fn candidate_score(
    a: &PreparedShape,
    b: &PreparedShape,
    problem: &FmapProblem,
    map: &[usize],
    options: &MatchOptions,
    reference: Option<&[usize]>,
    extrinsic: Option<&ExtrinsicScore>,
) -> Result<CandidateScore, PipelineError> {
    let (k_a, k_b) = problem.shape();
    let c = fmap_from_pointmap(&b.basis, &a.basis, map, k_a, k_b)?;
    let overlap = reference.map_or(1.0, |r| {
        map_overlap(b.mesh(), r, map, options.search.overlap_radius)
    });
    Ok(CandidateScore {
        agreement: crate::orientation_agreement(a.mesh(), b.mesh(), map),
        energy: problem.value(c.view()),
        detail: detail_residual(a, b, map),
        overlap,
        coverage: coverage(map, b.mesh().n_vertices()),
        extrinsic: extrinsic.map(|e| e.residual(map)).transpose()?,
    })
}

/// Screens `starts` in order (the descriptor solve first, the reference of the overlaps)
/// and [`choose`]s among them; when the chosen candidate's orientation agreement lies
/// below [`StartSearch::widen_below`], screens `reserve` too (appended to `starts`) and
/// chooses again among all. Returns the screened candidates, in the order of `starts`,
/// and the index of the chosen one (0 when no candidate passes the rule).
pub(crate) fn screen_and_choose(
    a: &PreparedShape,
    b: &PreparedShape,
    problem: &FmapProblem,
    starts: &mut Vec<Start>,
    reserve: impl FnOnce() -> Result<Vec<Start>, PipelineError>,
    options: &MatchOptions,
    recovery: &Recovery,
) -> Result<(Vec<Screened>, usize), PipelineError> {
    let search = &options.search;
    // The refinements are independent and small (500 samples), so they run side by side;
    // the scores need the descriptor solve's screened map, the first.
    let screening = options.screening();
    let extrinsic = ExtrinsicScore::for_rank(a, b, options)?;
    let screen_all = |starts: &[Start], screened: &mut Vec<Screened>| {
        let refined = starts
            .par_iter()
            .map(|start| refine(a, b, start.c.view(), &screening, recovery))
            .collect::<Result<Vec<_>, PipelineError>>()?;
        // The first is the reference of the others' overlaps.
        let mut refined = refined.into_iter();
        if screened.is_empty() {
            if let Some(first) = refined.next() {
                screened.push(scored(
                    a,
                    b,
                    problem,
                    first,
                    options,
                    None,
                    extrinsic.as_ref(),
                )?);
            }
        }
        let reference = screened.first().map(|s| s.map.clone());
        let rest = refined
            .collect::<Vec<_>>()
            .into_par_iter()
            .map(|candidate| {
                let reference = reference.as_deref();
                scored(
                    a,
                    b,
                    problem,
                    candidate,
                    options,
                    reference,
                    extrinsic.as_ref(),
                )
            })
            .collect::<Result<Vec<_>, PipelineError>>()?;
        screened.extend(rest);
        Ok::<_, PipelineError>(())
    };
    let chosen = |screened: &[Screened]| {
        let scores: Vec<CandidateScore> = screened.iter().map(|c| c.score).collect();
        search.choose(&scores).unwrap_or(0)
    };
    let mut screened: Vec<Screened> = Vec::with_capacity(starts.len());
    screen_all(starts, &mut screened)?;
    let mut index = chosen(&screened);
    if screened[index].score.agreement < search.widen_below {
        let mut more = reserve()?;
        screen_all(&more, &mut screened)?;
        starts.append(&mut more);
        index = chosen(&screened);
    }
    Ok((screened, index))
}

/// A screened candidate: its refined functional map, point map and score.
#[derive(Debug, Clone, PartialEq)]
pub struct Screened {
    /// The functional map after the screening refinement (with ZoomOut, grown to
    /// [`StartSearch::screen_k`] or `basis.k`).
    pub c: Array2<f64>,
    /// Its point map A → B on all vertices.
    pub map: Vec<usize>,
    /// Its score.
    pub score: CandidateScore,
}

/// The fraction of A's vertices that the point maps `x` and `y` (A → B) send within
/// `radius · √area(B)` of each other (straight-line distance on B).
pub fn map_overlap(b: &TriMesh, x: &[usize], y: &[usize], radius: f64) -> f64 {
    let points = b.vertices();
    let limit = radius * b.total_area().sqrt();
    let close = x
        .iter()
        .zip(y)
        .filter(|&(&i, &j)| (points[i] - points[j]).norm() <= limit)
        .count();
    close as f64 / x.len().max(1) as f64
}

/// How well a screened candidate scores.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CandidateScore {
    /// Its [`crate::orientation_agreement`].
    pub agreement: f64,
    /// The functional-map energy of the `k_fmap × k_fmap` map its point map induces.
    pub energy: f64,
    /// Its [`detail_residual`] (`NaN` when the shapes were prepared without their detail,
    /// [`MatchOptions::uses_detail`]).
    pub detail: f64,
    /// Its [`map_overlap`] with the descriptor solve's screened map (1 for that solve).
    pub overlap: f64,
    /// The fraction of B's vertices its point map hits ([`bfm_assign::coverage`]).
    pub coverage: f64,
    /// Its [`ExtrinsicScore::residual`] (`None` when the rank does not use it,
    /// [`crate::CandidateRank::uses_extrinsic`]).
    pub extrinsic: Option<f64>,
}

/// The index of the chosen candidate. Candidates that overlap the descriptor solve's map
/// on less than `search.min_overlap` of A are out ([`eligible`]: unless the test is waived
/// because everything it admits is poorly oriented; `min_overlap = 0` turns the test off, as
/// [`StartSearch::extrinsic`] does: its rank sees the turned maps the test keeps out);
/// among the rest, those whose orientation agreement is within
/// `search.orientation_tolerance` of the best one compete, and the lowest `search.rank`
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
pub fn choose(scores: &[CandidateScore], search: &StartSearch) -> Option<usize> {
    let rank = search.rank;
    let eligible = eligible(scores, search);
    let best = best_agreement(scores, &eligible);
    let key = |s: &CandidateScore| rank.key(s);
    scores
        .iter()
        .enumerate()
        .filter(|&(i, s)| eligible[i] && s.agreement >= best - search.orientation_tolerance)
        .min_by(|x, y| key(x.1).total_cmp(&key(y.1)))
        .map(|(i, _)| i)
}

/// Which of `scores` may compete at all: those that pass the overlap test
/// ([`StartSearch::min_overlap`]; none when none does), or every one when the test is
/// waived ([`StartSearch::overlap_waiver`]).
pub fn eligible(scores: &[CandidateScore], search: &StartSearch) -> Vec<bool> {
    if overlap_waived(scores, search) {
        vec![true; scores.len()]
    } else {
        overlap_passes(scores, search)
    }
}

/// Whether the overlap test is waived for `scores` ([`StartSearch::overlap_waiver`]): some
/// candidate passes it, and the best orientation agreement among those that do lies more
/// than the waiver below the best of all.
pub fn overlap_waived(scores: &[CandidateScore], search: &StartSearch) -> bool {
    let best_passing = best_agreement(scores, &overlap_passes(scores, search));
    let best = best_agreement(scores, &vec![true; scores.len()]);
    best_passing.is_finite() && best_passing < best - search.overlap_waiver
}

/// Which of `scores` pass the overlap test ([`StartSearch::min_overlap`]; all when it is 0).
fn overlap_passes(scores: &[CandidateScore], search: &StartSearch) -> Vec<bool> {
    scores
        .iter()
        .map(|s| s.overlap >= search.min_overlap)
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
    use crate::options::CandidateRank;

    /// The rule with this tolerance, minimum overlap and rank, the overlap never waived.
    fn rule(tolerance: f64, min_overlap: f64, rank: CandidateRank) -> StartSearch {
        StartSearch {
            orientation_tolerance: tolerance,
            min_overlap,
            rank,
            overlap_waiver: 1.0,
            ..StartSearch::default()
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
        let search = |tolerance: f64| StartSearch {
            orientation_tolerance: tolerance,
            ..StartSearch::default().extrinsic()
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
        let waived = |waiver: f64| StartSearch {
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
        let x: Vec<usize> = (0..8).collect();
        let mut y = x.clone();
        y[0] = 15; // the far corner
        assert_eq!(map_overlap(&b, &x, &x, 0.01), 1.0);
        assert_eq!(map_overlap(&b, &x, &y, 0.5), 7.0 / 8.0);
        assert_eq!(map_overlap(&b, &x, &y, 2.0), 1.0);
    }
}
