//! Starting maps besides the descriptor solve: the sign search over the first
//! eigenfunctions, and the rule that picks one refined candidate.

use bfm_assign::{NearestNeighbor, PointMapRecovery};
use bfm_fmap::{fmap_from_pointmap, FmapProblem};
use bfm_refine::{Subsample, ZoomOut};
use bfm_spectral::{Basis, SpectralBasis};
use ndarray::{Array2, ArrayView1};
use rayon::prelude::*;

use crate::error::PipelineError;
use crate::options::{MatchOptions, StartSearch};
use crate::pointmap::{point_map, refine};
use crate::shape::PreparedShape;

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
}

/// The `search.kept` sign starts of lowest energy.
///
/// Near-isometric shapes have nearly equal low eigenfunctions up to sign, so the map is
/// close to `diag(±1)` on the first `m = search.sign_functions` of them (after the
/// constant one). Each of the `2^m` sign choices is upsampled by ZoomOut to
/// `k_fmap × k_fmap` (`search.step` functions at a time) on `search.samples` Euclidean
/// farthest points, scored by the
/// functional-map energy `problem`, and the lowest-energy ones are kept (lowest first).
pub fn sign_starts(
    a: &PreparedShape<'_>,
    b: &PreparedShape<'_>,
    problem: &FmapProblem,
    search: &StartSearch,
) -> Result<Vec<Start>, PipelineError> {
    let (k, _) = problem.shape();
    let m = search.sign_functions.min(k.saturating_sub(1));
    if m == 0 || !search.is_on() {
        return Ok(Vec::new());
    }
    let zoomout = ZoomOut {
        k_final: k,
        step: search.step,
        subsample: Some(Subsample::euclidean_farthest_point(
            b.mesh,
            a.mesh,
            search.samples,
        )),
    };
    // The constant eigenfunctions may come out with either sign.
    let constant = constant_sign(&a.basis) * constant_sign(&b.basis);
    let step = NearestNeighbor::default();
    let mut scored = (0..1u32 << m)
        .into_par_iter()
        .map(|signs| {
            let mut c0 = Array2::<f64>::zeros((m + 1, m + 1));
            c0[[0, 0]] = constant;
            for j in 0..m {
                c0[[j + 1, j + 1]] = if signs >> j & 1 == 1 { -1.0 } else { 1.0 };
            }
            let c = zoomout.upsample(&b.basis, &a.basis, c0.view(), &step)?;
            Ok((problem.value(c.view()), signs, c))
        })
        .collect::<Result<Vec<_>, PipelineError>>()?;
    scored.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
    Ok(scored
        .into_iter()
        .take(search.kept)
        .map(|(_, signs, c)| Start {
            c,
            origin: StartOrigin::Signs(signs),
        })
        .collect())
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

/// The screening of `start`: its point map (by `method`) refined with
/// [`MatchOptions::screening`], and that map's score.
pub fn screen(
    a: &PreparedShape<'_>,
    b: &PreparedShape<'_>,
    problem: &FmapProblem,
    start: &Start,
    options: &MatchOptions,
    method: &dyn PointMapRecovery,
) -> Result<(Vec<usize>, CandidateScore), PipelineError> {
    let initial = point_map(a, b, start.c.view(), method)?;
    let (_, map) = refine(a, b, start.c.view(), &initial, &options.screening(), method)?;
    let score = CandidateScore::of_map(a, b, problem, &map)?;
    Ok((map, score))
}

/// How well a refined candidate scores.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CandidateScore {
    /// Its [`crate::orientation_agreement`].
    pub agreement: f64,
    /// The functional-map energy of the `k_fmap × k_fmap` map its point map induces.
    pub energy: f64,
}

impl CandidateScore {
    /// Scores the point map `map` (A → B).
    pub fn of_map(
        a: &PreparedShape<'_>,
        b: &PreparedShape<'_>,
        problem: &FmapProblem,
        map: &[usize],
    ) -> Result<Self, PipelineError> {
        let (k_a, k_b) = problem.shape();
        let c = fmap_from_pointmap(&b.basis, &a.basis, map, k_a, k_b)?;
        Ok(Self {
            agreement: crate::orientation_agreement(a.mesh, b.mesh, map),
            energy: problem.value(c.view()),
        })
    }
}

/// The index of the chosen candidate: among those whose orientation agreement is within
/// `tolerance` of the best one, the lowest energy (the first on ties).
///
/// The energy alone cannot tell a map from its left/right mirror image (intrinsic
/// descriptors are symmetric and the orientation term is weak), and the agreement alone
/// is too noisy to rank correct maps, hence the two steps. `None` for no candidates.
pub fn choose(scores: &[CandidateScore], tolerance: f64) -> Option<usize> {
    let best = scores
        .iter()
        .map(|s| s.agreement)
        .fold(f64::NEG_INFINITY, f64::max);
    scores
        .iter()
        .enumerate()
        .filter(|(_, s)| s.agreement >= best - tolerance)
        .min_by(|x, y| x.1.energy.total_cmp(&y.1.energy))
        .map(|(i, _)| i)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn score(agreement: f64, energy: f64) -> CandidateScore {
        CandidateScore { agreement, energy }
    }

    #[test]
    fn the_lowest_energy_among_the_well_oriented_wins() {
        // A mirror image with the lowest energy is passed over.
        let scores = [score(0.95, 3.0), score(0.10, 1.0), score(0.90, 2.0)];
        assert_eq!(choose(&scores, 0.1), Some(2));
        assert_eq!(choose(&scores, 0.0), Some(0));
        assert_eq!(choose(&scores, 1.0), Some(1));
        assert_eq!(choose(&[], 0.1), None);
        // Ties keep the first.
        assert_eq!(choose(&[score(0.9, 1.0), score(0.9, 1.0)], 0.1), Some(0));
    }
}
