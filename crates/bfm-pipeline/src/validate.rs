//! The checks of [`MatchOptions`] against each other and against the two meshes, done
//! before any work so that a bad option fails at once instead of after the spectra.
//!
//! Messages name the options by their field paths in backticks (`` `basis.k` ``,
//! `` `search.samples` ``), written `` `field` = value `` where the value matters, so
//! that a front end can put its own names in their place ([`OPTION_FIELDS`] lists every
//! field a message can name).

use bfm_descriptors::DescriptorKind;
use bfm_mesh::ShapeRef;

use crate::error::PipelineError;
use crate::options::{MatchOptions, RefineKind};

/// Every option field that a message of [`check_options`] can name, as written in the
/// message between backticks.
pub const OPTION_FIELDS: &[&str] = &[
    "basis.k",
    "basis.cloud_neighbors",
    "basis.k_fmap",
    "descriptors.kinds",
    "descriptors.landmarks",
    "descriptors.landmark_sigma",
    "refine.zoomout_step",
    "refine.samples",
    "descriptors.detail_k",
    "refine.detail_weight",
    "refine.extrinsic_weight",
    "energy.weights.descriptors",
    "energy.weights.laplacian",
    "energy.weights.commutativity",
    "energy.weights.orientation",
    "search.sign_functions",
    "search.samples",
    "search.step",
    "search.screen_k",
    "search.rule.widen_below",
    "search.widen_orientation",
    "search.rule.final_below",
    "search.rule.confirm_overlap",
    "search.finalists",
    "search.rule.final_margin",
    "search.rule.final_orientation_slack",
    "search.rule.repair_coverage_slack",
    "search.rule.duplicate_overlap",
    "search.repair_k",
    "search.rule.orientation_tolerance",
    "search.detail_weight",
    "search.rule.overlap_radius",
    "search.rule.min_overlap",
    "search.rule.overlap_waiver",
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
    check_matcher(a.into(), b.into(), options, 0)
}

/// [`check_options`] for a matcher with `user_families` descriptor families of its own
/// besides the options' ([`crate::MatcherBuilder::descriptor`]).
pub(crate) fn check_matcher(
    a: ShapeRef<'_>,
    b: ShapeRef<'_>,
    options: &MatchOptions,
    user_families: usize,
) -> Result<(), PipelineError> {
    check_values(options)?;
    if options.descriptors.kinds.is_empty()
        && options.descriptors.landmarks.is_empty()
        && user_families == 0
    {
        return invalid(
            "`descriptors.kinds` is empty and there are no `descriptors.landmarks`: the \
             functional map needs at least one descriptor family or landmark"
                .into(),
        );
    }
    for (shape, label) in [(a, 'A'), (b, 'B')] {
        let (k, n) = (options.basis.cloud_neighbors, shape.n_vertices());
        if matches!(shape, ShapeRef::Cloud(_)) && !(2..n).contains(&k.max()) {
            return invalid(format!(
                "`basis.cloud_neighbors` = {k} is outside 2..{n}: shape {label} is a cloud of {n} \
                 points, each triangulated with up to that many of the others"
            ));
        }
        if !k.is_valid_range() {
            return invalid(format!(
                "`basis.cloud_neighbors` = {k}: an adaptive range needs 2 ≤ MIN ≤ MAX"
            ));
        }
    }
    check_sizes(a.n_vertices(), b.n_vertices(), options)?;
    check_samples(options)?;
    for &(i, j) in &options.descriptors.landmarks {
        if i as usize >= a.n_vertices() || j as usize >= b.n_vertices() {
            return invalid(format!(
                "`descriptors.landmarks`: the pair ({i}, {j}) is off the shapes (shape A has {} vertices, \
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
    let (k, k_fmap) = (options.basis.k, options.basis.k_fmap);
    if k_fmap == 0 {
        return invalid(
            "`basis.k_fmap` = 0 is too small: the functional map needs at least 1 function".into(),
        );
    }
    if k_fmap > k {
        return invalid(format!(
            "`basis.k` = {k} is too small: the functional map needs `basis.k_fmap` = {k_fmap} ≤ `basis.k`"
        ));
    }
    let n = n_a.min(n_b);
    if k >= n {
        return invalid(format!(
            "`basis.k` = {k} is too large: each shape needs more vertices than eigenpairs \
             (shape A has {n_a} vertices, shape B {n_b})"
        ));
    }
    let search = &options.search;
    if let Some(screen) = search.screen_k {
        if screen < k_fmap || screen > k {
            return invalid(format!(
                "`search.screen_k` = {screen} is outside {k_fmap}..={k} (`basis.k_fmap`..=`basis.k`): \
                 the screening grows the maps from `basis.k_fmap` functions up to it"
            ));
        }
    }
    let detail =
        options.uses_detail() || options.descriptors.kinds.contains(&DescriptorKind::Detail);
    if detail && (options.descriptors.detail_k == 0 || options.descriptors.detail_k > k) {
        return invalid(format!(
            "`descriptors.detail_k` = {} is outside 1..={k} (1..=`basis.k`): the shell detail smooths the \
             surface on that many basis functions",
            options.descriptors.detail_k
        ));
    }
    // The flip repair runs in the final round only.
    let repairs = search.is_on() && search.repair && search.rule.final_below > 0.0;
    if repairs && (search.repair_k == 0 || search.repair_k > k) {
        return invalid(format!(
            "`search.repair_k` = {} is outside 1..={k} (1..=`basis.k`): the flip repair \
             finds the flipped parts on that many basis functions",
            search.repair_k
        ));
    }
    Ok(())
}

/// Weights, fractions and counts, each on its own.
fn check_values(options: &MatchOptions) -> Result<(), PipelineError> {
    let search = &options.search;
    if options.refine.zoomout_step == 0 {
        return invalid(
            "`refine.zoomout_step` = 0: ZoomOut must add at least 1 function per iteration".into(),
        );
    }
    if search.step == 0 {
        return invalid(
            "`search.step` = 0: the screening's ZoomOut must add at least 1 function per \
             iteration"
                .into(),
        );
    }
    if !(options.descriptors.landmark_sigma.is_finite() && options.descriptors.landmark_sigma > 0.0)
    {
        return invalid(format!(
            "`descriptors.landmark_sigma` = {} must be finite and positive",
            options.descriptors.landmark_sigma
        ));
    }
    let w = options.energy.weights;
    for (name, value) in [
        ("energy.weights.descriptors", w.descriptors),
        ("energy.weights.laplacian", w.laplacian),
        ("energy.weights.commutativity", w.commutativity),
        ("energy.weights.orientation", w.orientation),
        ("search.detail_weight", search.detail_weight),
        ("search.widen_orientation", search.widen_orientation),
        ("refine.detail_weight", options.refine.detail_weight),
        ("refine.extrinsic_weight", options.refine.extrinsic_weight),
    ] {
        if !(value.is_finite() && value >= 0.0) {
            return invalid(format!(
                "`{name}` = {value} must be finite and non-negative"
            ));
        }
    }
    for (name, value) in [
        (
            "search.rule.orientation_tolerance",
            search.rule.orientation_tolerance,
        ),
        ("search.rule.min_overlap", search.rule.min_overlap),
        ("search.rule.overlap_waiver", search.rule.overlap_waiver),
        ("search.rule.widen_below", search.rule.widen_below),
        ("search.rule.final_below", search.rule.final_below),
        ("search.rule.confirm_overlap", search.rule.confirm_overlap),
        (
            "search.rule.final_orientation_slack",
            search.rule.final_orientation_slack,
        ),
        (
            "search.rule.repair_coverage_slack",
            search.rule.repair_coverage_slack,
        ),
        (
            "search.rule.duplicate_overlap",
            search.rule.duplicate_overlap,
        ),
    ] {
        if !(0.0..=1.0).contains(&value) {
            return invalid(format!("`{name}` = {value} must lie in [0, 1]"));
        }
    }
    if !(search.rule.overlap_radius > 0.0 && search.rule.overlap_radius <= 1.0) {
        return invalid(format!(
            "`search.rule.overlap_radius` = {} must lie in (0, 1]",
            search.rule.overlap_radius
        ));
    }
    if !(0.0..1.0).contains(&search.rule.final_margin) {
        return invalid(format!(
            "`search.rule.final_margin` = {} must lie in [0, 1)",
            search.rule.final_margin
        ));
    }
    if search.sign_functions > 16 {
        return invalid(format!(
            "`search.sign_functions` = {} is too large: the search enumerates 2^{} sign \
             starts, at most 16 functions",
            search.sign_functions, search.sign_functions
        ));
    }
    if search.finalists == 0 {
        return invalid(
            "`search.finalists` = 0: the final round needs at least one finalist".into(),
        );
    }
    Ok(())
}

/// The samples the refinements fit their maps on: a least-squares fit of `k` functions on
/// fewer than `k` points is singular, so each sample must be at least as large as the
/// maps fitted on it.
fn check_samples(options: &MatchOptions) -> Result<(), PipelineError> {
    let search = &options.search;
    let zoomout = options.refine.kind.grows();
    if search.is_on() {
        // The sign starts are upsampled to `basis.k_fmap` on the samples, and with ZoomOut the
        // screening grows them to `screen_k` (or `basis.k`) there.
        let (needed, what) = match (zoomout, search.screen_k) {
            (true, Some(screen)) => (screen, "`search.screen_k`"),
            (true, None) => (options.basis.k, "`basis.k`"),
            (false, _) => (options.basis.k_fmap, "`basis.k_fmap`"),
        };
        if search.samples < needed {
            return invalid(format!(
                "`search.samples` = {} is too few for {what} = {needed}: the start search \
                 fits maps of {what} functions on its samples, so it needs at least {what} of \
                 them (raise `search.samples`, or turn the start search off with \
                 `search.sign_functions` = 0)",
                search.samples
            ));
        }
    }
    if let Some(samples) = options.refine.samples {
        let (needed, what) = match options.refine.kind {
            RefineKind::Zoomout | RefineKind::Bijective => (options.basis.k, "`basis.k`"),
            RefineKind::Icp => (options.basis.k_fmap, "`basis.k_fmap`"),
            RefineKind::None => (0, ""),
        };
        if samples < needed {
            return invalid(format!(
                "`refine.samples` = {samples} is too few for {what} = {needed}: the refinement \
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
    use crate::options::BasisOptions;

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
            basis: BasisOptions {
                k: 2,
                ..BasisOptions::default()
            },
            ..MatchOptions::default()
        };
        assert_eq!(
            message(&o),
            "`basis.k` = 2 is too small: the functional map needs `basis.k_fmap` = 30 ≤ `basis.k`"
        );
        o.basis.k = 4000;
        assert!(message(&o).contains("shape B 4000"), "{}", message(&o));
    }

    #[test]
    fn the_search_and_refinement_samples_must_hold_the_maps_fitted_on_them() {
        let mut o = MatchOptions {
            basis: BasisOptions {
                k: 501,
                ..BasisOptions::default()
            },
            ..MatchOptions::default()
        };
        let m = message(&o);
        assert!(
            m.starts_with("`search.samples` = 500 is too few for `basis.k` = 501"),
            "{m}"
        );
        o.search.screen_k = Some(400);
        assert!(check_samples(&o).is_ok());
        o.search.screen_k = None;
        o.search.sign_functions = 0;
        assert!(check_samples(&o).is_ok());
        o.basis.k = 2001;
        assert!(message(&o).starts_with("`refine.samples` = 2000 is too few for `basis.k` = 2001"));
        o.refine.kind = RefineKind::None;
        assert!(check_samples(&o).is_ok());
    }
}
