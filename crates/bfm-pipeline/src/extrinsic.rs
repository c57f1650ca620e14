//! The extrinsic alignment ([`bfm_refine::ExtrinsicAlignment`]) in the pipeline: the last
//! stage on all vertices ([`extrinsic_alignment`]), and the score of the start search on
//! farthest-point samples ([`ExtrinsicScore`]).

use bfm_assign::{nearest_rows, Search};
use bfm_mesh::PointMap;
use bfm_refine::{fit_residual, ExtrinsicAlignment, Refined};
use bfm_spectral::SampledBasis;
use ndarray::Array2;

use crate::error::PipelineError;
use crate::options::MatchOptions;
use crate::shape::{subsample, PreparedShape};

/// [`ExtrinsicAlignment`] of `map` (A → B) with weight `options.refine.extrinsic_weight` on the
/// first `basis.k` functions: the point map A → B (`t`) and its `basis.k × basis.k`
/// functional map (`c`); `None` when the weight is 0.
///
/// The positions are those of the prepared meshes, which the input conditioning has
/// centred and scaled to unit area, so the weight means the same at every scale.
pub fn extrinsic_alignment(
    a: &PreparedShape,
    b: &PreparedShape,
    map: &PointMap,
    options: &MatchOptions,
) -> Result<Option<Refined>, PipelineError> {
    if options.refine.extrinsic_weight <= 0.0 {
        return Ok(None);
    }
    let refined = alignment(options, options.refine.extrinsic_weight).refine(
        &b.basis,
        &a.basis,
        &positions(b, None),
        &positions(a, None),
        map,
    )?;
    Ok(Some(refined))
}

/// The alignment of `options`: `basis.k` functions, the default deformation (at most
/// `basis.k` functions) and iterations, weight `weight`.
fn alignment(options: &MatchOptions, weight: f64) -> ExtrinsicAlignment {
    let defaults = ExtrinsicAlignment::default();
    ExtrinsicAlignment {
        k: options.basis.k,
        k_deform: defaults.k_deform.min(options.basis.k),
        weight,
        ..defaults
    }
}

/// The conditioned positions of `shape`, on `samples` (`None`: every vertex).
fn positions(shape: &PreparedShape, samples: Option<&[usize]>) -> Vec<[f64; 3]> {
    let vertices = shape.mesh().vertices();
    let point = |v: usize| [vertices[v].x, vertices[v].y, vertices[v].z];
    match samples {
        Some(samples) => samples.iter().map(|&v| point(v)).collect(),
        None => (0..vertices.len()).map(point).collect(),
    }
}

/// The extrinsic score of a candidate point map A → B ([`crate::CandidateRank::Extrinsic`]):
/// the map, restricted to `search.samples` farthest points of each shape, aligned as
/// the last stage aligns (same weight, deformation and iterations, on
/// [`SampledBasis`]es), and the [`fit_residual`] of the aligned map. With the last stage
/// off (`extrinsic_weight` 0) the score aligns at the default weight.
///
/// The residual is small when a rigid motion and a smooth deformation of A carry it onto
/// B where the map says; a map that turns a body around (head to tail, left to right: the
/// orientation kept, the intrinsic energy about the same) needs a large deformation to do
/// so, and a partial flip tears A apart. Built once per pair, it scores each candidate in
/// `O(samples² · k)`.
#[derive(Debug, Clone)]
pub struct ExtrinsicScore {
    basis_a: SampledBasis,
    basis_b: SampledBasis,
    x_a: Vec<[f64; 3]>,
    x_b: Vec<[f64; 3]>,
    samples_a: Vec<usize>,
    /// For each vertex of B, the index of its nearest sample (straight-line distance).
    nearest_b: PointMap,
    align: ExtrinsicAlignment,
}

impl ExtrinsicScore {
    /// The score of `options` for the pair.
    pub fn new(
        a: &PreparedShape,
        b: &PreparedShape,
        options: &MatchOptions,
    ) -> Result<Self, PipelineError> {
        let sample = subsample(a, b, options.search.samples);
        let weight = match options.refine.extrinsic_weight {
            w if w > 0.0 => w,
            _ => MatchOptions::default().refine.extrinsic_weight,
        };
        let align = alignment(options, weight);
        let (x_a, x_b) = (positions(a, Some(&sample.n)), positions(b, Some(&sample.m)));
        let rows =
            |points: &[[f64; 3]]| Array2::from_shape_fn((points.len(), 3), |(v, j)| points[v][j]);
        let nearest_b = nearest_rows(
            rows(&x_b).view(),
            rows(&positions(b, None)).view(),
            Search::Auto,
        );
        let nearest_b = PointMap::from_indices(nearest_b, x_b.len())?;
        let sampled = |shape: &PreparedShape, samples: &[usize], label: char| {
            SampledBasis::new(&shape.basis, samples, align.k).map_err(|source| {
                PipelineError::Spectral {
                    shape: label,
                    source,
                }
            })
        };
        Ok(Self {
            basis_a: sampled(a, &sample.n, 'A')?,
            basis_b: sampled(b, &sample.m, 'B')?,
            x_a,
            x_b,
            samples_a: sample.n,
            nearest_b,
            align,
        })
    }

    /// The score of `options` when their rank uses it
    /// ([`crate::CandidateRank::uses_extrinsic`] with the start search on), else `None`.
    pub fn for_rank(
        a: &PreparedShape,
        b: &PreparedShape,
        options: &MatchOptions,
    ) -> Result<Option<Self>, PipelineError> {
        let search = &options.search;
        if search.is_on() && search.rule.rank.uses_extrinsic() {
            Ok(Some(Self::new(a, b, options)?))
        } else {
            Ok(None)
        }
    }

    /// The residual of the aligned `map` (A → B, one entry per vertex of A): the mean
    /// squared distance, on the unit-area shapes, between A's samples fitted by a rigid
    /// motion and a smooth deformation and their images.
    pub fn residual(&self, map: &PointMap) -> Result<f64, PipelineError> {
        if map.n_target() != self.nearest_b.len() {
            return Err(PipelineError::InvalidOption(format!(
                "a candidate map goes into {} vertices, B has {}",
                map.n_target(),
                self.nearest_b.len()
            )));
        }
        let start = self
            .samples_a
            .iter()
            .map(|&v| self.nearest_b.target(map.target(v)));
        let start = PointMap::from_indices(start, self.nearest_b.n_target())?;
        let (basis_a, basis_b) = (&self.basis_a, &self.basis_b);
        let aligned = self
            .align
            .refine(basis_b, basis_a, &self.x_b, &self.x_a, &start)?;
        let d = self.align.k_deform;
        Ok(fit_residual(basis_a, &self.x_a, &self.x_b, &aligned.t, d)?)
    }
}
