//! The whole pipeline: spectra → constraints → functional map → point map → refinement.

use bfm_assign::many_to_one;
use bfm_descriptors::ConstraintSet;
use bfm_mesh::TriMesh;
use bfm_spectral::Basis;
use ndarray::Array2;

use crate::constraints::{build_constraints, ConstraintSummary};
use crate::error::PipelineError;
use crate::options::MatchOptions;
use crate::orientation::orientation_agreement;
use crate::pointmap::{point_map, recovery, refine};
use crate::progress::{timed, Progress, Stage, Timings};
use crate::shape::PreparedShape;
use crate::solve::solve_fmap;

/// The result of matching A to B.
#[derive(Debug, Clone, PartialEq)]
pub struct MatchResult {
    /// The point map A → B: `map[v]` is the vertex of B matched to vertex `v` of A.
    pub map: Vec<usize>,
    /// The final functional map (coefficients on B to coefficients on A).
    pub fmap: Array2<f64>,
    /// The point map of the initial functional map, before refinement.
    pub initial_map: Vec<usize>,
    /// Vertices of A sharing their image with another vertex, in the final map.
    pub many_to_one: usize,
    /// The [`orientation_agreement`] of the final map: about 1 when it keeps the sides of
    /// the surface, about 0 when it is left/right flipped.
    pub orientation_agreement: f64,
    /// The orientation weight of the solve that gave the final map (the configured one
    /// unless [`MatchOptions::orientation_fallback`] replaced it; 0 when the term is off).
    pub orientation_weight: f64,
    /// What the automatic constraint matching found.
    pub constraints: ConstraintSummary,
    /// Seconds per stage.
    pub timings: Timings,
}

/// Matches two meshes fully automatically (every stage as `options` says).
pub fn match_shapes(
    a: &TriMesh,
    b: &TriMesh,
    options: &MatchOptions,
    progress: &mut dyn Progress,
) -> Result<MatchResult, PipelineError> {
    check_options(a, b, options)?;
    let mut timings = Timings::default();
    let (pa, pb) = timed(Stage::Spectra, progress, &mut timings, || {
        PreparedShape::pair(a, b, options)
    })?;
    let mut result = match_prepared(&pa, &pb, options, progress)?;
    timings.stages.append(&mut result.timings.stages);
    result.timings = timings;
    Ok(result)
}

/// Matches two prepared shapes (their spectra already computed with `options`).
pub fn match_prepared(
    a: &PreparedShape<'_>,
    b: &PreparedShape<'_>,
    options: &MatchOptions,
    progress: &mut dyn Progress,
) -> Result<MatchResult, PipelineError> {
    check_options(a.mesh, b.mesh, options)?;
    for (shape, label) in [(a, 'A'), (b, 'B')] {
        if shape.basis.eigenvalues().len() < options.k_basis {
            return Err(PipelineError::InvalidOption(format!(
                "shape {label} was prepared with {} eigenpairs, the options ask for {}",
                shape.basis.eigenvalues().len(),
                options.k_basis
            )));
        }
    }
    let mut timings = Timings::default();
    let (constraints, summary) = timed(Stage::Descriptors, progress, &mut timings, || {
        build_constraints(a, b, options)
    })?;
    let mut best = solve_and_refine(a, b, &constraints, options, progress, &mut timings)?;
    if let Some(fallback) = &options.orientation_fallback {
        if best.agreement < fallback.threshold {
            for &w in &fallback.weights {
                let mut candidate_options = options.clone();
                candidate_options.orientation = true;
                candidate_options.weights.orientation = w;
                let candidate = solve_and_refine(
                    a,
                    b,
                    &constraints,
                    &candidate_options,
                    progress,
                    &mut timings,
                )?;
                if candidate.agreement > best.agreement + fallback.margin {
                    best = candidate;
                }
            }
        }
    }
    Ok(MatchResult {
        many_to_one: many_to_one(&best.map),
        orientation_agreement: best.agreement,
        orientation_weight: best.orientation_weight,
        map: best.map,
        fmap: best.fmap,
        initial_map: best.initial_map,
        constraints: summary,
        timings,
    })
}

/// The orientation weight `options` solve with (0 when the term is off).
fn effective_orientation_weight(options: &MatchOptions) -> f64 {
    if options.orientation {
        options.weights.orientation
    } else {
        0.0
    }
}

/// One solve of the functional map, its point map and refinement, scored.
struct Solution {
    fmap: Array2<f64>,
    initial_map: Vec<usize>,
    map: Vec<usize>,
    agreement: f64,
    orientation_weight: f64,
}

/// Functional map → point map → refinement with `options`, and the final map's
/// orientation agreement.
fn solve_and_refine(
    a: &PreparedShape<'_>,
    b: &PreparedShape<'_>,
    constraints: &ConstraintSet,
    options: &MatchOptions,
    progress: &mut dyn Progress,
    timings: &mut Timings,
) -> Result<Solution, PipelineError> {
    let c = timed(Stage::FunctionalMap, progress, timings, || {
        solve_fmap(a, b, constraints, options)
    })?;
    let method = recovery(options.recovery);
    let initial_map = timed(Stage::PointMap, progress, timings, || {
        point_map(a, b, c.view(), method.as_ref())
    })?;
    let (fmap, map) = timed(Stage::Refinement, progress, timings, || {
        refine(a, b, c.view(), &initial_map, options, method.as_ref())
    })?;
    Ok(Solution {
        agreement: orientation_agreement(a.mesh, b.mesh, &map),
        fmap,
        initial_map,
        map,
        orientation_weight: effective_orientation_weight(options),
    })
}

/// Rejects options that cannot work on these meshes before any work is done.
fn check_options(a: &TriMesh, b: &TriMesh, options: &MatchOptions) -> Result<(), PipelineError> {
    let n = a.n_vertices().min(b.n_vertices());
    let invalid = |m: String| Err(PipelineError::InvalidOption(m));
    if options.k_fmap == 0 || options.k_fmap > options.k_basis {
        return invalid(format!(
            "k_fmap = {} must lie in 1..={} (k_basis)",
            options.k_fmap, options.k_basis
        ));
    }
    if options.k_basis >= n {
        return invalid(format!(
            "k_basis = {} must be below the vertex count of both shapes ({n})",
            options.k_basis
        ));
    }
    if options.zoomout_step == 0 {
        return invalid("the ZoomOut step must be at least 1".into());
    }
    if !(options.landmark_sigma.is_finite() && options.landmark_sigma > 0.0) {
        return invalid(format!("landmark sigma {}", options.landmark_sigma));
    }
    let w = options.weights;
    for (name, value) in [
        ("descriptor", w.descriptors),
        ("laplacian", w.laplacian),
        ("commutativity", w.commutativity),
        ("orientation", w.orientation),
    ] {
        if !(value.is_finite() && value >= 0.0) {
            return invalid(format!("{name} weight {value}"));
        }
    }
    if let Some(fallback) = &options.orientation_fallback {
        for (name, value) in [
            ("threshold", fallback.threshold),
            ("margin", fallback.margin),
        ] {
            if !(0.0..=1.0).contains(&value) {
                return invalid(format!(
                    "orientation fallback {name} {value} outside [0, 1]"
                ));
            }
        }
        if let Some(w) = fallback
            .weights
            .iter()
            .find(|w| !(w.is_finite() && **w >= 0.0))
        {
            return invalid(format!("orientation fallback weight {w}"));
        }
    }
    for &(i, j) in &options.landmarks {
        if i >= a.n_vertices() || j >= b.n_vertices() {
            return invalid(format!(
                "landmark ({i}, {j}) outside the shapes ({} and {} vertices)",
                a.n_vertices(),
                b.n_vertices()
            ));
        }
    }
    Ok(())
}
