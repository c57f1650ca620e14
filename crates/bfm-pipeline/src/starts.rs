//! Starting maps besides the descriptor solve — the sign search over the first
//! eigenfunctions and the oriented solve — and the screening that scores each candidate
//! ([`crate::choose`] picks one).

use bfm_assign::PointMapRecovery;
use bfm_descriptors::ConstraintSet;
use bfm_fmap::{fmap_from_pointmap, FmapProblem};
use bfm_mesh::PointMap;
use bfm_refine::ZoomOut;
use bfm_spectral::{Basis, SpectralBasis};
use ndarray::{Array2, ArrayView1};
use rayon::prelude::*;

use crate::candidate::{CandidateScore, Screened, Start, StartOrigin};
use crate::detail::{detail_residual, nn_step};
use crate::error::PipelineError;
use crate::extrinsic::ExtrinsicScore;
use crate::options::{MatchOptions, StartSearch};
use crate::pointmap::refine;
use crate::recovery::Recovery;
use crate::select::map_overlap;
use crate::shape::{subsample, PreparedShape};
use crate::solve::{fmap_problem_with, minimize, UserTerms};

/// The `max(search.sign_starts, search.sign_starts_widened)` sign starts of lowest energy, distinct
/// from each other (the pipeline screens the first `search.sign_starts`, and the rest when the
/// search widens, [`crate::SelectionRule::widen_below`]).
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
    let wanted = search.sign_starts.max(search.sign_starts_widened);
    lowest_sign_starts(a, b, problem, search, wanted)
}

/// The `wanted` sign starts of lowest energy, distinct from each other ([`sign_starts`]).
pub(crate) fn lowest_sign_starts(
    a: &PreparedShape,
    b: &PreparedShape,
    problem: &FmapProblem,
    search: &StartSearch,
    wanted: usize,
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
    reference: Option<&PointMap>,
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
pub(crate) fn scored(
    a: &PreparedShape,
    b: &PreparedShape,
    problem: &FmapProblem,
    (c, map): (Array2<f64>, PointMap),
    options: &MatchOptions,
    reference: Option<&PointMap>,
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
    map: &PointMap,
    options: &MatchOptions,
    reference: Option<&PointMap>,
    extrinsic: Option<&ExtrinsicScore>,
) -> Result<CandidateScore, PipelineError> {
    let (k_a, k_b) = problem.shape();
    let c = fmap_from_pointmap(&b.basis, &a.basis, map, k_a, k_b)?;
    let overlap = reference.map_or(1.0, |r| {
        map_overlap(b.mesh(), r, map, options.search.rule.overlap_radius)
    });
    Ok(CandidateScore {
        agreement: crate::orientation_agreement(a.mesh(), b.mesh(), map),
        energy: problem.value(c.view()),
        detail: detail_residual(a, b, map),
        overlap,
        coverage: map.coverage(),
        extrinsic: extrinsic.map(|e| e.residual(map)).transpose()?,
    })
}

/// The start of [`StartOrigin::Oriented`]: the descriptor solve again with the
/// orientation-preserving term at [`crate::StartSearch::widen_orientation`], the terms of
/// `user` included (`None` when that weight is 0 or the orientation term is off).
pub fn oriented_start(
    a: &PreparedShape,
    b: &PreparedShape,
    constraints: &ConstraintSet,
    options: &MatchOptions,
    user: &UserTerms,
) -> Result<Option<Start>, PipelineError> {
    let weight = options.search.widen_orientation;
    if weight <= 0.0 || !options.energy.orientation {
        return Ok(None);
    }
    oriented_solve(a, b, constraints, options, user, weight).map(Some)
}

/// The descriptor solve with the orientation-preserving term at `weight`, the terms of
/// `user` included ([`StartOrigin::Oriented`]).
pub(crate) fn oriented_solve(
    a: &PreparedShape,
    b: &PreparedShape,
    constraints: &ConstraintSet,
    options: &MatchOptions,
    user: &UserTerms,
    weight: f64,
) -> Result<Start, PipelineError> {
    let mut oriented = options.clone();
    oriented.energy.weights.orientation = weight;
    let problem = fmap_problem_with(a, b, constraints, &oriented, user)?;
    Ok(Start {
        c: minimize(&problem, &oriented)?,
        origin: StartOrigin::Oriented,
    })
}
