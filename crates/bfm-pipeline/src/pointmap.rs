//! Point maps from functional maps: the recovery method and the refinement (built in, or
//! one's own through [`Refinement`]).

use bfm_assign::{NearestNeighbor, PointMapRecovery};
use bfm_mesh::PointMap;
use bfm_refine::{BijectiveZoomOut, Features, Icp, ZoomOut};
use bfm_spectral::Basis;
use ndarray::{s, Array2, ArrayView2};

use crate::candidate::{Screened, Start};
use crate::detail::{detail_features, nn_step};
use crate::error::PipelineError;
use crate::options::{MatchOptions, RefineKind};
use crate::recovery::Recovery;
use crate::shape::{subsample, PreparedShape};

/// The point map A → B of `c` (`k × k`, coefficients on B to coefficients on A).
pub fn point_map(
    a: &PreparedShape,
    b: &PreparedShape,
    c: ArrayView2<'_, f64>,
    method: &dyn PointMapRecovery,
) -> Result<PointMap, PipelineError> {
    let (k_a, k_b) = c.dim();
    let phi_b = b.basis.eigenvectors();
    let phi_a = a.basis.eigenvectors();
    Ok(method.recover(phi_b.slice(s![.., ..k_b]), phi_a.slice(s![.., ..k_a]), c)?)
}

/// Refines `c` as `options.refine.kind` says; returns the refined map and its point map A → B
/// (by `recovery`; with no refinement, the point map of `c`).
///
/// The refinement iterates with nearest-neighbour point maps (the standard ICP/ZoomOut
/// step, and the only one cheap enough to run once per added function); `recovery`
/// recovers the final point map from the refined functional map, or with
/// [`Recovery::NearestNeighbor`] takes the refinement's own last step. ZoomOut's steps,
/// and a final nearest-neighbour map, match the shell detail too when
/// `options.refine.detail_weight > 0`.
pub fn refine(
    a: &PreparedShape,
    b: &PreparedShape,
    c: ArrayView2<'_, f64>,
    options: &MatchOptions,
    recovery: &Recovery,
) -> Result<(Array2<f64>, PointMap), PipelineError> {
    if options.refine.kind == RefineKind::None {
        return Ok((c.to_owned(), point_map(a, b, c, recovery.method())?));
    }
    let plain = NearestNeighbor::default();
    let subsample = options
        .refine
        .samples
        .filter(|&count| count < a.mesh().n_vertices().max(b.mesh().n_vertices()))
        .map(|count| subsample(a, b, count));
    let (refined, map) = if options.refine.kind == RefineKind::Icp {
        let refined = Icp {
            subsample,
            ..Icp::default()
        }
        .refine(&b.basis, &a.basis, c, &plain)?;
        (refined.c, Some(refined.t))
    } else if options.refine.kind == RefineKind::Bijective {
        let features = detail_features(a, b, options.refine.detail_weight);
        let refined = BijectiveZoomOut {
            k_final: options.basis.k,
            step: options.refine.zoomout_step,
            subsample,
        }
        .refine(
            &b.basis,
            &a.basis,
            c,
            features.as_ref().map(|(m, n)| Features {
                m: m.view(),
                n: n.view(),
            }),
        )?;
        (refined.forward.c, Some(refined.forward.t))
    } else {
        let step = nn_step(a, b, subsample.as_ref(), options.refine.detail_weight);
        let zoomout = ZoomOut {
            k_final: options.basis.k,
            step: options.refine.zoomout_step,
            subsample,
        };
        let refined = zoomout.upsample(&b.basis, &a.basis, c, step.as_ref())?;
        (refined, None)
    };
    let map = match (recovery, map) {
        (Recovery::NearestNeighbor, Some(t)) => t,
        (Recovery::NearestNeighbor, None) => {
            let last = nn_step(a, b, None, options.refine.detail_weight);
            point_map(a, b, refined.view(), last.as_ref())?
        }
        (Recovery::Method(method), _) => point_map(a, b, refined.view(), method.as_ref())?,
    };
    Ok((refined, map))
}

/// The final refinement of the chosen start ([`refine`]). With ZoomOut and
/// `options.refine.regrow = Some(r)`, a screened start resumes from the leading
/// `(basis.k − r) × (basis.k − r)` block of its screened map (at least `basis.k_fmap`, at most
/// the screened size, [`crate::StartSearch::screen_k`]), so that only the last functions
/// are grown again on the denser refinement sample; otherwise
/// the start is refined from its own size.
pub fn refine_chosen(
    a: &PreparedShape,
    b: &PreparedShape,
    start: &Start,
    screened: Option<&Screened>,
    options: &MatchOptions,
    recovery: &Recovery,
) -> Result<(Array2<f64>, PointMap), PipelineError> {
    refine_chosen_with(a, b, start, screened, options, recovery, &BuiltinRefinement)
}

/// [`refine_chosen`] by `refinement`.
pub(crate) fn refine_chosen_with(
    a: &PreparedShape,
    b: &PreparedShape,
    start: &Start,
    screened: Option<&Screened>,
    options: &MatchOptions,
    recovery: &Recovery,
    refinement: &dyn Refinement,
) -> Result<(Array2<f64>, PointMap), PipelineError> {
    match (screened, options.refine.regrow) {
        (Some(screened), Some(regrow)) if options.refine.kind.grows() => {
            let (k_rows, k_cols) = screened.c.dim();
            let k = options
                .basis
                .k
                .saturating_sub(regrow)
                .max(options.basis.k_fmap);
            let leading = screened.c.slice(s![..k.min(k_rows), ..k.min(k_cols)]);
            refinement.refine(a, b, leading, options, recovery)
        }
        _ => refinement.refine(a, b, start.c.view(), options, recovery),
    }
}

/// The refinement stage of the matcher, replaceable by one's own
/// ([`crate::MatcherBuilder::refinement`]): a functional map of the pair in, the refined
/// map and its point map A → B out. The matcher calls it on every candidate it refines —
/// the screening of the start search (with [`MatchOptions::screening`]'s reduced options),
/// the final round's entrants and the chosen start — so a refinement should honour
/// `options.refine` and `options.basis.k` (the size to grow to), and recover its point map
/// by `recovery` ([`point_map`]). The built-in is [`BuiltinRefinement`].
pub trait Refinement: Send + Sync {
    /// The refined functional map of `c` (`k_a × k_b`, coefficients on B to coefficients on
    /// A) and its point map A → B.
    fn refine(
        &self,
        a: &PreparedShape,
        b: &PreparedShape,
        c: ArrayView2<'_, f64>,
        options: &MatchOptions,
        recovery: &Recovery,
    ) -> Result<(Array2<f64>, PointMap), PipelineError>;
}

/// The built-in refinement: [`refine`] (ZoomOut, ICP, bijective ZoomOut or none, as
/// `options.refine.kind` names).
#[derive(Debug, Clone, Copy, Default)]
pub struct BuiltinRefinement;

impl Refinement for BuiltinRefinement {
    fn refine(
        &self,
        a: &PreparedShape,
        b: &PreparedShape,
        c: ArrayView2<'_, f64>,
        options: &MatchOptions,
        recovery: &Recovery,
    ) -> Result<(Array2<f64>, PointMap), PipelineError> {
        refine(a, b, c, options, recovery)
    }
}
