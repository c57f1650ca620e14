//! The corresponding functions of a pair: descriptors, matched keypoints and regions,
//! user landmarks — normalized column by column.

use std::fmt;
use std::sync::Arc;

use bfm_descriptors::{
    detect_keypoints, detect_regions, match_keypoints, match_regions, ConstraintSet, Descriptor,
    DescriptorKind, Hks, KeypointParams, MatchParams, RegionParams, ShapeContext, ShellDetail, Wks,
};
use bfm_spectral::{Basis, SpectralBasis};
use ndarray::{Array2, Axis};

use crate::error::PipelineError;
use crate::options::MatchOptions;
use crate::shape::PreparedShape;

/// What the automatic matching found, for reports.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ConstraintSummary {
    /// Columns per family, in order (`wks`, `hks`, `keypoints`, `regions`, `detail`,
    /// `landmarks`).
    pub columns: Vec<(&'static str, usize)>,
    /// Matched keypoints `(vertex of A, vertex of B)`.
    pub keypoints: Vec<(usize, usize)>,
    /// Number of matched regions.
    pub regions: usize,
}

/// Descriptor families of one's own, computed on both shapes and appended to the built-in
/// ones as constraint columns ([`crate::MatcherBuilder::descriptor`]).
///
/// Each is computed on the conditioned shapes ([`crate::ConditionedMesh`]: repaired,
/// centred, scaled to unit area), from the [`ShapeContext`] of each: its mesh, its
/// spectral basis and its geodesic solver. Its columns are scaled to unit norm like the
/// built-in families'.
#[derive(Clone, Default)]
pub struct UserDescriptors(pub Vec<Arc<dyn Descriptor + Send + Sync>>);

impl fmt::Debug for UserDescriptors {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_list()
            .entries(self.0.iter().map(|d| d.name()))
            .finish()
    }
}

/// The constraint functions of `options` on both shapes, each column scaled to unit
/// L²(mass) norm on its shape so that every family weighs alike.
pub fn build_constraints(
    a: &PreparedShape,
    b: &PreparedShape,
    options: &MatchOptions,
) -> Result<(ConstraintSet, ConstraintSummary), PipelineError> {
    build_constraints_with(a, b, options, &UserDescriptors::default())
}

/// [`build_constraints`] with the families of `user` after the built-in ones (before the
/// landmarks).
pub fn build_constraints_with(
    a: &PreparedShape,
    b: &PreparedShape,
    options: &MatchOptions,
    user: &UserDescriptors,
) -> Result<(ConstraintSet, ConstraintSummary), PipelineError> {
    let ca = ShapeContext::new(a.mesh(), &a.basis)?.with_geodesic(a.geodesic.as_ref())?;
    let cb = ShapeContext::new(b.mesh(), &b.basis)?.with_geodesic(b.geodesic.as_ref())?;
    let mut set = ConstraintSet::new(a.mesh().n_vertices(), b.mesh().n_vertices());
    let mut summary = ConstraintSummary::default();
    for &kind in &options.descriptors.kinds {
        let before = set.len();
        match kind {
            DescriptorKind::Wks => {
                let mut wks = ConstraintSet::new(set.a.nrows(), set.b.nrows());
                wks.add_descriptor(&Wks::default(), &ca, &cb)?;
                let keep: Vec<usize> = (0..wks.len())
                    .step_by(options.descriptors.wks_stride.max(1))
                    .collect();
                set.push(
                    wks.a.select(Axis(1), &keep),
                    wks.b.select(Axis(1), &keep),
                    keep.iter().map(|&c| wks.names[c].clone()).collect(),
                )?;
            }
            DescriptorKind::Hks => set.add_descriptor(&Hks::default(), &ca, &cb)?,
            DescriptorKind::Detail => {
                let shell = ShellDetail {
                    k: options.descriptors.detail_k,
                };
                set.add_descriptor(&shell, &ca, &cb)?
            }
            DescriptorKind::Keypoints => {
                let params = KeypointParams::default();
                let (ka, kb) = (
                    detect_keypoints(&ca, &params)?,
                    detect_keypoints(&cb, &params)?,
                );
                let matching = match_keypoints(&ca, &ka, &cb, &kb, &MatchParams::default())?;
                let pairs = matching.vertex_pairs(&ka.vertices(), &kb.vertices());
                set.add_landmarks(&ca, &cb, &pairs, options.descriptors.landmark_sigma)?;
                summary.keypoints = pairs;
            }
            DescriptorKind::Regions => {
                let params = RegionParams::default();
                let (ra, rb) = (detect_regions(&ca, &params)?, detect_regions(&cb, &params)?);
                let matching = match_regions(&ca, &ra, &cb, &rb, &MatchParams::default())?;
                set.add_regions((&ca, &ra), (&cb, &rb), &matching, params.smoothing)?;
                summary.regions = matching.pairs.len();
            }
        }
        summary.columns.push((kind.name(), set.len() - before));
    }
    for descriptor in &user.0 {
        let before = set.len();
        set.add_descriptor(descriptor.as_ref(), &ca, &cb)?;
        summary
            .columns
            .push((descriptor.name(), set.len() - before));
    }
    if !options.descriptors.landmarks.is_empty() {
        let before = set.len();
        let landmarks: Vec<(usize, usize)> = (options.descriptors.landmarks.iter())
            .map(|&(i, j)| (i as usize, j as usize))
            .collect();
        set.add_landmarks(&ca, &cb, &landmarks, options.descriptors.landmark_sigma)?;
        summary.columns.push(("landmarks", set.len() - before));
    }
    if set.is_empty() {
        return Err(PipelineError::InvalidOption(
            "no constraint functions: the `descriptors.kinds` gave none (no keypoints or \
             regions matched) and there are no `descriptors.landmarks`; add a descriptor \
             family or landmarks"
                .into(),
        ));
    }
    normalize_columns(&mut set.a, &a.basis);
    normalize_columns(&mut set.b, &b.basis);
    Ok((set, summary))
}

/// Scales every column to unit `√(fᵀ M f)`; columns that vanish stay zero.
fn normalize_columns(f: &mut Array2<f64>, basis: &SpectralBasis) {
    let mass = basis.mass();
    let mut weighted = vec![0.0; f.nrows()];
    for mut column in f.axis_iter_mut(Axis(1)) {
        let values = column.to_vec();
        mass.apply(&values, &mut weighted);
        let norm = values
            .iter()
            .zip(&weighted)
            .map(|(x, y)| x * y)
            .sum::<f64>()
            .sqrt();
        if norm > 0.0 && norm.is_finite() {
            column.mapv_inplace(|x| x / norm);
        }
    }
}
