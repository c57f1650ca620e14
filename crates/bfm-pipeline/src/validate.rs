//! The checks of [`MatchOptions`] against each other and against the two meshes, done
//! before any work so that a bad option fails at once instead of after the spectra.
//!
//! Messages name the options by their field paths in backticks (`` `k_basis` ``,
//! `` `start_search.samples` ``), written `` `field` = value `` where the value matters, so
//! that a front end can put its own names in their place ([`OPTION_FIELDS`] lists every
//! field a message can name).

use bfm_descriptors::DescriptorKind;
use bfm_mesh::ShapeRef;

use crate::error::PipelineError;
use crate::options::{MatchOptions, RefineKind};

/// Every option field that a message of [`check_options`] can name, as written in the
/// message between backticks.
pub const OPTION_FIELDS: &[&str] = &[
    "k_basis",
    "cloud_neighbors",
    "k_fmap",
    "descriptors",
    "landmarks",
    "landmark_sigma",
    "zoomout_step",
    "refine_samples",
    "detail_k",
    "detail_weight",
    "extrinsic_weight",
    "weights.descriptors",
    "weights.laplacian",
    "weights.commutativity",
    "weights.orientation",
    "start_search.sign_functions",
    "start_search.samples",
    "start_search.step",
    "start_search.screen_k",
    "start_search.widen_below",
    "start_search.widen_orientation",
    "start_search.final_below",
    "start_search.confirm_overlap",
    "start_search.finalists",
    "start_search.final_margin",
    "start_search.repair_k",
    "start_search.orientation_tolerance",
    "start_search.detail_weight",
    "start_search.overlap_radius",
    "start_search.min_overlap",
    "start_search.overlap_waiver",
];

/// Rejects options that cannot work on meshes `a` and `b` before any work is done: sizes
/// out of range or inconsistent with each other or with the vertex counts (the sizes of
/// the parts that are off, such as the shell detail or the flip repair, are not checked),
/// weights and fractions that are not finite or outside their range, landmarks off the
/// shapes.
/// [`crate::match_shapes`] and [`crate::match_prepared`] call it first; a front end can
/// call it as soon as the meshes are read.
pub fn check_options<'a, 'b>(
    a: impl Into<ShapeRef<'a>>,
    b: impl Into<ShapeRef<'b>>,
    options: &MatchOptions,
) -> Result<(), PipelineError> {
    let (a, b) = (a.into(), b.into());
    check_values(options)?;
    for (shape, label) in [(a, 'A'), (b, 'B')] {
        let (k, n) = (options.cloud_neighbors, shape.n_vertices());
        if matches!(shape, ShapeRef::Cloud(_)) && !(2..n).contains(&k.max()) {
            return invalid(format!(
                "`cloud_neighbors` = {k} is outside 2..{n}: shape {label} is a cloud of {n} \
                 points, each triangulated with up to that many of the others"
            ));
        }
        if !k.is_valid_range() {
            return invalid(format!(
                "`cloud_neighbors` = {k}: an adaptive range needs 2 ≤ MIN ≤ MAX"
            ));
        }
    }
    check_sizes(a.n_vertices(), b.n_vertices(), options)?;
    check_samples(options)?;
    for &(i, j) in &options.landmarks {
        if i >= a.n_vertices() || j >= b.n_vertices() {
            return invalid(format!(
                "`landmarks`: the pair ({i}, {j}) is off the shapes (shape A has {} vertices, \
                 shape B {})",
                a.n_vertices(),
                b.n_vertices()
            ));
        }
    }
    Ok(())
}

fn invalid(message: String) -> Result<(), PipelineError> {
    Err(PipelineError::InvalidOption(message))
}

/// The basis sizes against each other and against the vertex counts `n_a`, `n_b`.
fn check_sizes(n_a: usize, n_b: usize, options: &MatchOptions) -> Result<(), PipelineError> {
    let (k, k_fmap) = (options.k_basis, options.k_fmap);
    if k_fmap == 0 {
        return invalid(
            "`k_fmap` = 0 is too small: the functional map needs at least 1 function".into(),
        );
    }
    if k_fmap > k {
        return invalid(format!(
            "`k_basis` = {k} is too small: the functional map needs `k_fmap` = {k_fmap} ≤ `k_basis`"
        ));
    }
    let n = n_a.min(n_b);
    if k >= n {
        return invalid(format!(
            "`k_basis` = {k} is too large: each shape needs more vertices than eigenpairs \
             (shape A has {n_a} vertices, shape B {n_b})"
        ));
    }
    let search = &options.start_search;
    if let Some(screen) = search.screen_k {
        if screen < k_fmap || screen > k {
            return invalid(format!(
                "`start_search.screen_k` = {screen} is outside {k_fmap}..={k} (`k_fmap`..=`k_basis`): \
                 the screening grows the maps from `k_fmap` functions up to it"
            ));
        }
    }
    let detail = options.uses_detail() || options.descriptors.contains(&DescriptorKind::Detail);
    if detail && (options.detail_k == 0 || options.detail_k > k) {
        return invalid(format!(
            "`detail_k` = {} is outside 1..={k} (1..=`k_basis`): the shell detail smooths the \
             surface on that many basis functions",
            options.detail_k
        ));
    }
    // The flip repair runs in the final round only.
    let repairs = search.is_on() && search.repair && search.final_below > 0.0;
    if repairs && (search.repair_k == 0 || search.repair_k > k) {
        return invalid(format!(
            "`start_search.repair_k` = {} is outside 1..={k} (1..=`k_basis`): the flip repair \
             finds the flipped parts on that many basis functions",
            search.repair_k
        ));
    }
    if options.descriptors.is_empty() && options.landmarks.is_empty() {
        return invalid(
            "`descriptors` is empty and there are no `landmarks`: the functional map needs at \
             least one descriptor family or landmark"
                .into(),
        );
    }
    Ok(())
}

/// Weights, fractions and counts, each on its own.
fn check_values(options: &MatchOptions) -> Result<(), PipelineError> {
    let search = &options.start_search;
    if options.zoomout_step == 0 {
        return invalid(
            "`zoomout_step` = 0: ZoomOut must add at least 1 function per iteration".into(),
        );
    }
    if search.step == 0 {
        return invalid(
            "`start_search.step` = 0: the screening's ZoomOut must add at least 1 function per \
             iteration"
                .into(),
        );
    }
    if !(options.landmark_sigma.is_finite() && options.landmark_sigma > 0.0) {
        return invalid(format!(
            "`landmark_sigma` = {} must be finite and positive",
            options.landmark_sigma
        ));
    }
    let w = options.weights;
    for (name, value) in [
        ("weights.descriptors", w.descriptors),
        ("weights.laplacian", w.laplacian),
        ("weights.commutativity", w.commutativity),
        ("weights.orientation", w.orientation),
        ("start_search.detail_weight", search.detail_weight),
        ("start_search.widen_orientation", search.widen_orientation),
        ("detail_weight", options.detail_weight),
        ("extrinsic_weight", options.extrinsic_weight),
    ] {
        if !(value.is_finite() && value >= 0.0) {
            return invalid(format!(
                "`{name}` = {value} must be finite and non-negative"
            ));
        }
    }
    for (name, value) in [
        (
            "start_search.orientation_tolerance",
            search.orientation_tolerance,
        ),
        ("start_search.min_overlap", search.min_overlap),
        ("start_search.overlap_waiver", search.overlap_waiver),
        ("start_search.widen_below", search.widen_below),
        ("start_search.final_below", search.final_below),
        ("start_search.confirm_overlap", search.confirm_overlap),
    ] {
        if !(0.0..=1.0).contains(&value) {
            return invalid(format!("`{name}` = {value} must lie in [0, 1]"));
        }
    }
    if !(search.overlap_radius > 0.0 && search.overlap_radius <= 1.0) {
        return invalid(format!(
            "`start_search.overlap_radius` = {} must lie in (0, 1]",
            search.overlap_radius
        ));
    }
    if !(0.0..1.0).contains(&search.final_margin) {
        return invalid(format!(
            "`start_search.final_margin` = {} must lie in [0, 1)",
            search.final_margin
        ));
    }
    if search.sign_functions > 16 {
        return invalid(format!(
            "`start_search.sign_functions` = {} is too large: the search enumerates 2^{} sign \
             starts, at most 16 functions",
            search.sign_functions, search.sign_functions
        ));
    }
    if search.finalists == 0 {
        return invalid(
            "`start_search.finalists` = 0: the final round needs at least one finalist".into(),
        );
    }
    Ok(())
}

/// The samples the refinements fit their maps on: a least-squares fit of `k` functions on
/// fewer than `k` points is singular, so each sample must be at least as large as the
/// maps fitted on it.
fn check_samples(options: &MatchOptions) -> Result<(), PipelineError> {
    let search = &options.start_search;
    let zoomout = options.refine.grows();
    if search.is_on() {
        // The sign starts are upsampled to `k_fmap` on the samples, and with ZoomOut the
        // screening grows them to `screen_k` (or `k_basis`) there.
        let (needed, what) = match (zoomout, search.screen_k) {
            (true, Some(screen)) => (screen, "`start_search.screen_k`"),
            (true, None) => (options.k_basis, "`k_basis`"),
            (false, _) => (options.k_fmap, "`k_fmap`"),
        };
        if search.samples < needed {
            return invalid(format!(
                "`start_search.samples` = {} is too few for {what} = {needed}: the start search \
                 fits maps of {what} functions on its samples, so it needs at least {what} of \
                 them (raise `start_search.samples`, or turn the start search off with \
                 `start_search.sign_functions` = 0)",
                search.samples
            ));
        }
    }
    if let Some(samples) = options.refine_samples {
        let (needed, what) = match options.refine {
            RefineKind::Zoomout | RefineKind::Bijective => (options.k_basis, "`k_basis`"),
            RefineKind::Icp => (options.k_fmap, "`k_fmap`"),
            RefineKind::None => (0, ""),
        };
        if samples < needed {
            return invalid(format!(
                "`refine_samples` = {samples} is too few for {what} = {needed}: the refinement \
                 fits maps of {what} functions on its samples, so it needs at least {what} of \
                 them"
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn message(options: &MatchOptions) -> String {
        match check_values(options)
            .and_then(|()| check_sizes(5000, 4000, options))
            .and_then(|()| check_samples(options))
        {
            Err(PipelineError::InvalidOption(m)) => m,
            other => panic!("expected an invalid option, got {other:?}"),
        }
    }

    #[test]
    fn the_defaults_pass() {
        let o = MatchOptions::default();
        assert!(check_sizes(5000, 4000, &o).is_ok());
        assert!(check_values(&o).is_ok());
        assert!(check_samples(&o).is_ok());
    }

    #[test]
    fn sizes_are_named_with_both_fields() {
        let mut o = MatchOptions {
            k_basis: 2,
            ..MatchOptions::default()
        };
        assert_eq!(
            message(&o),
            "`k_basis` = 2 is too small: the functional map needs `k_fmap` = 30 ≤ `k_basis`"
        );
        o.k_basis = 4000;
        assert!(message(&o).contains("shape B 4000"), "{}", message(&o));
    }

    #[test]
    fn the_search_and_refinement_samples_must_hold_the_maps_fitted_on_them() {
        let mut o = MatchOptions {
            k_basis: 501,
            ..MatchOptions::default()
        };
        let m = message(&o);
        assert!(
            m.starts_with("`start_search.samples` = 500 is too few for `k_basis` = 501"),
            "{m}"
        );
        o.start_search.screen_k = Some(400);
        assert!(check_samples(&o).is_ok());
        o.start_search.screen_k = None;
        o.start_search.sign_functions = 0;
        assert!(check_samples(&o).is_ok());
        o.k_basis = 2001;
        assert!(message(&o).starts_with("`refine_samples` = 2000 is too few for `k_basis` = 2001"));
        o.refine = RefineKind::None;
        assert!(check_samples(&o).is_ok());
    }
}
