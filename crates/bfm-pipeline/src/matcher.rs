//! The whole pipeline: input conditioning → spectra → constraints → functional map → point
//! map → refinement → the map on the input's vertices; [`Matcher`] holds the options and
//! the plugged-in parts, the free functions run it with the built-in parts.

use std::sync::Arc;

use bfm_mesh::ShapeRef;
use bfm_spectral::SpectralBasis;

use crate::candidate::{CandidateScore, Start, StartOrigin};
use crate::constraints::{build_constraints_with, UserDescriptors};
use crate::coverage::collapsed;
use crate::error::PipelineError;
use crate::extrinsic::extrinsic_alignment;
use crate::input::{conditioned_landmarks, Repairs};
use crate::options::MatchOptions;
use crate::orientation::orientation_agreement;
use crate::parts::ShapeParts;
use crate::pointmap::{point_map, refine_chosen_with, BuiltinRefinement, Refinement};
use crate::progress::{timed, Progress, Stage, Timings};
use crate::recovery::Recovery;
use crate::result::MatchResult;
use crate::round::{check_rounds, rounds, Round};
use crate::search::{Search, SearchOutcome};
use crate::shape::PreparedShape;
use crate::solve::{fmap_problem_with, minimize, UserTerms};
use crate::validate::check_matcher;

/// The end-to-end matcher: the options and the parts plugged into the stages. Built by
/// [`crate::MatcherBuilder`] (`Matcher::builder()`), or from options alone
/// (`Matcher::from(options)`: the built-in parts they name).
///
/// ```
/// use bfm_assign::Balanced;
/// use bfm_pipeline::{BasisOptions, MatchOptions, Matcher, Silent};
///
/// let pair = bfm_shapes::pose_pair(1000, 1)?;
/// let options = MatchOptions { basis: BasisOptions::sized(40, 20), ..Default::default() };
/// let matcher = Matcher::builder()
///     .options(options)
///     .recovery(Balanced { beta: 0.5, ..Default::default() })
///     .build();
/// let result = matcher.match_shapes(pair.a.mesh(), pair.b.mesh(), &mut Silent)?;
/// assert_eq!(result.map.len(), pair.a.mesh().n_vertices());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
pub struct Matcher {
    pub(crate) options: MatchOptions,
    pub(crate) recovery: Recovery,
    pub(crate) plugged: Plugged,
}

/// The parts of one's own a matcher runs with besides the recovery (each empty or built-in
/// by default).
#[derive(Debug, Clone, Default)]
pub(crate) struct Plugged {
    pub(crate) descriptors: UserDescriptors,
    pub(crate) terms: UserTerms,
    pub(crate) parts: ShapeParts,
    /// The start search's rounds, in place of those the options describe.
    pub(crate) rounds: Option<Vec<Round>>,
    /// The refinement, in place of the built-in one.
    pub(crate) refinement: Option<PluggedRefinement>,
}

/// A refinement of one's own, as the matcher holds it.
#[derive(Clone)]
pub(crate) struct PluggedRefinement(pub(crate) Arc<dyn Refinement>);

impl std::fmt::Debug for PluggedRefinement {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Refinement(plugged in)")
    }
}

impl Matcher {
    /// The options every match uses.
    pub fn options(&self) -> &MatchOptions {
        &self.options
    }

    /// The point-map recovery every match uses.
    pub fn recovery(&self) -> &Recovery {
        &self.recovery
    }

    /// The eigensolver and distance method every shape is prepared with.
    pub fn shape_parts(&self) -> &ShapeParts {
        &self.plugged.parts
    }

    /// The rounds of the start search every match runs: those plugged in
    /// ([`crate::MatcherBuilder::rounds`]) or those the options describe ([`rounds`]); an error
    /// when they cannot run ([`check_rounds`]).
    pub fn rounds(&self) -> Result<Vec<Round>, PipelineError> {
        let plan = match &self.plugged.rounds {
            Some(plugged) => plugged.clone(),
            None => rounds(&self.options),
        };
        check_rounds(&plan)?;
        if !plan.is_empty() && !self.options.search.is_on() {
            return Err(PipelineError::InvalidOption(
                "start search rounds were given but the search is off (`search.sign_functions` \
                 or `search.sign_starts` is 0)"
                    .into(),
            ));
        }
        Ok(plan)
    }

    /// The refinement every candidate and the final map are refined by: the plugged-in one
    /// ([`crate::MatcherBuilder::refinement`]) or [`BuiltinRefinement`].
    pub fn refinement(&self) -> &dyn Refinement {
        match &self.plugged.refinement {
            Some(refinement) => refinement.0.as_ref(),
            None => &BuiltinRefinement,
        }
    }

    /// The descriptor families of one's own appended to the options' built-in ones.
    pub fn descriptors(&self) -> &UserDescriptors {
        &self.plugged.descriptors
    }

    /// Prepares one shape for [`Matcher::match_prepared`] ([`PreparedShape::new`] with the
    /// matcher's options); `label` (`'A'` or `'B'`) names it in errors.
    pub fn prepare<'s>(
        &self,
        shape: impl Into<ShapeRef<'s>>,
        label: char,
    ) -> Result<PreparedShape, PipelineError> {
        PreparedShape::with_parts(shape, &self.options, &self.plugged.parts, label)
    }

    /// Prepares the mesh `shape` with eigenpairs computed elsewhere on it
    /// ([`PreparedShape::with_basis`]: one row per input vertex, orthonormal for the basis'
    /// own mass); `label` names it in errors.
    pub fn prepare_with_basis<'s>(
        &self,
        shape: impl Into<ShapeRef<'s>>,
        basis: &SpectralBasis,
        label: char,
    ) -> Result<PreparedShape, PipelineError> {
        PreparedShape::with_basis(shape, basis, &self.options, &self.plugged.parts, label)
    }

    /// Matches two shapes fully automatically: conditions and prepares both
    /// ([`PreparedShape::pair`]), then [`Matcher::match_prepared`]. Either shape may be a
    /// mesh (`&TriMesh`) or a point cloud (`&PointCloud`; a `&Shape` is either). The map
    /// is on the input vertices (points); a uniform scale, translation or rigid motion of
    /// either shape leaves it unchanged (up to rounding).
    pub fn match_shapes<'a, 'b>(
        &self,
        a: impl Into<ShapeRef<'a>>,
        b: impl Into<ShapeRef<'b>>,
        progress: &mut dyn Progress,
    ) -> Result<MatchResult, PipelineError> {
        let (a, b) = (a.into(), b.into());
        let options = &self.options;
        check_matcher(a, b, options, self.plugged.descriptors.0.len())?;
        self.rounds()?;
        let mut timings = Timings::default();
        let (pa, pb) = timed(Stage::Spectra, progress, &mut timings, || {
            PreparedShape::pair_with(a, b, options, &self.plugged.parts)
        })?;
        let mut result = self.match_prepared(&pa, &pb, progress)?;
        timings.stages.append(&mut result.timings.stages);
        result.timings = timings;
        Ok(result)
    }

    /// Matches two prepared shapes (their spectra already computed with the matcher's
    /// options). The landmarks of the options and the maps of the result are on the input
    /// vertices.
    pub fn match_prepared(
        &self,
        a: &PreparedShape,
        b: &PreparedShape,
        progress: &mut dyn Progress,
    ) -> Result<MatchResult, PipelineError> {
        let options = &self.options;
        let mut conditioned = options.clone();
        conditioned.descriptors.landmarks =
            conditioned_landmarks(&a.input, &b.input, &options.descriptors.landmarks)?;
        let mut result = match_conditioned(a, b, &conditioned, self, progress)?;
        let (to_a, to_b) = (&a.input, &b.input);
        result.map = to_a.extend_map(&result.map, to_b)?;
        result.initial_map = to_a.extend_map(&result.initial_map, to_b)?;
        result.many_to_one = result.map.many_to_one();
        for (i, j) in &mut result.constraints.keypoints {
            (*i, *j) = (to_a.input_vertex(*i), to_b.input_vertex(*j));
        }
        result.repairs = Repairs {
            a: to_a.repair,
            b: to_b.repair,
        };
        Ok(result)
    }
}

impl Default for Matcher {
    /// The matcher of the default options.
    fn default() -> Self {
        Matcher::from(MatchOptions::default())
    }
}

impl From<MatchOptions> for Matcher {
    /// The matcher of `options` with the built-in parts they name
    /// ([`Recovery::of`]`(options.recovery)`).
    fn from(options: MatchOptions) -> Self {
        let recovery = Recovery::of(options.recovery);
        Matcher {
            options,
            recovery,
            plugged: Plugged::default(),
        }
    }
}

/// Matches two shapes fully automatically with the built-in parts `options` names
/// ([`Matcher::match_shapes`] of `Matcher::from(options)`).
pub fn match_shapes<'a, 'b>(
    a: impl Into<ShapeRef<'a>>,
    b: impl Into<ShapeRef<'b>>,
    options: &MatchOptions,
    progress: &mut dyn Progress,
) -> Result<MatchResult, PipelineError> {
    Matcher::from(options.clone()).match_shapes(a, b, progress)
}

/// Matches two prepared shapes (their spectra already computed with `options`) with the
/// built-in parts `options` names ([`Matcher::match_prepared`]).
pub fn match_prepared(
    a: &PreparedShape,
    b: &PreparedShape,
    options: &MatchOptions,
    progress: &mut dyn Progress,
) -> Result<MatchResult, PipelineError> {
    Matcher::from(options.clone()).match_prepared(a, b, progress)
}

/// [`match_prepared`] on the conditioned meshes: the landmarks of `options` and the maps of
/// the result are on their vertices.
fn match_conditioned(
    a: &PreparedShape,
    b: &PreparedShape,
    options: &MatchOptions,
    matcher: &Matcher,
    progress: &mut dyn Progress,
) -> Result<MatchResult, PipelineError> {
    let recovery = &matcher.recovery;
    check_matcher(
        a.mesh().into(),
        b.mesh().into(),
        options,
        matcher.plugged.descriptors.0.len(),
    )?;
    a.check(options, 'A')?;
    b.check(options, 'B')?;
    let mut timings = Timings::default();
    let (constraints, summary) = timed(Stage::Descriptors, progress, &mut timings, || {
        build_constraints_with(a, b, options, &matcher.plugged.descriptors)
    })?;
    let (problem, c) = timed(Stage::FunctionalMap, progress, &mut timings, || {
        let problem = fmap_problem_with(a, b, &constraints, options, &matcher.plugged.terms)?;
        let c = minimize(&problem, options)?;
        Ok::<_, PipelineError>((problem, c))
    })?;
    let descriptor = Start {
        c,
        origin: StartOrigin::Descriptors,
    };
    let search = Search {
        a,
        b,
        problem: &problem,
        constraints: &constraints,
        options,
        recovery,
        refinement: matcher.refinement(),
        terms: &matcher.plugged.terms,
    };
    let SearchOutcome {
        mut starts,
        screened,
        chosen: index,
        full,
    } = search.run(descriptor, &matcher.rounds()?, progress, &mut timings)?;
    let scores: Vec<CandidateScore> = screened.iter().map(|c| c.score).collect();
    let candidates = starts.iter().map(|s| s.origin).zip(scores).collect();
    let initial = |start: &Start, progress: &mut dyn Progress, timings: &mut Timings| {
        timed(Stage::PointMap, progress, timings, || {
            point_map(a, b, start.c.view(), recovery.method())
        })
    };
    let (chosen, initial_map, fmap, map, finalists) = if let Some(round) = full {
        let initial_map = initial(&round.start, progress, &mut timings)?;
        let finalists = round
            .finalists
            .iter()
            .map(|(start, score)| (start.origin, *score))
            .collect();
        (round.start, initial_map, round.fmap, round.map, finalists)
    } else {
        let chosen = starts.swap_remove(index);
        let initial_map = initial(&chosen, progress, &mut timings)?;
        let (fmap, map) = timed(Stage::Refinement, progress, &mut timings, || {
            refine_chosen_with(
                a,
                b,
                &chosen,
                screened.get(index),
                options,
                recovery,
                matcher.refinement(),
            )
        })?;
        (chosen, initial_map, fmap, map, Vec::new())
    };
    let (fmap, map) = timed(Stage::Alignment, progress, &mut timings, || {
        extrinsic_alignment(a, b, &map, options)
    })?
    .map_or((fmap, map), |aligned| (aligned.c, aligned.t));
    Ok(MatchResult {
        many_to_one: map.many_to_one(),
        orientation_agreement: orientation_agreement(a.mesh(), b.mesh(), &map),
        coverage: map.coverage(),
        collapsed: collapsed(&map),
        repairs: Repairs::default(),
        start: chosen.origin,
        candidates,
        finalists,
        map,
        fmap,
        initial_map,
        constraints: summary,
        timings,
    })
}
