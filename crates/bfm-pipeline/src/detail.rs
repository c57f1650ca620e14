//! The extrinsic shell detail in the pipeline: how well a point map carries it over
//! ([`detail_residual`]), and the nearest-neighbour step that matches it alongside the
//! spectral embedding ([`nn_step`]).

use bfm_assign::{AugmentedNearestNeighbor, NearestNeighbor, PointMapRecovery, Search};
use bfm_mesh::{PointMap, VertexAreaKind};
use bfm_refine::Subsample;
use ndarray::{Array2, Axis};

use crate::shape::PreparedShape;

/// How badly the point map `map` (A → B) carries the shell detail of A
/// ([`PreparedShape::detail`]) over to B: `Σ_v a_v (d_A(v) − d_B(map(v)))² / Σ_v a_v d_A(v)²`
/// with A's lumped vertex areas `a` (0 for a perfect transfer, about 2 for unrelated
/// details; 0 when neither shape has any). `NaN` when the shapes were prepared without
/// their detail.
///
/// A correct map and a rotation of a body that swaps its front and back have the same
/// intrinsic energy, but the rotation sends the face to the back of the head and the toes to
/// the heels, whose details differ.
pub fn detail_residual(a: &PreparedShape, b: &PreparedShape, map: &PointMap) -> f64 {
    if a.detail.len() != map.len() || b.detail.is_empty() {
        return f64::NAN;
    }
    let (areas, norm) = areas_and_norm(a);
    let residual: f64 = (a.detail.iter().zip(&areas).zip(map.iter()))
        .map(|((&d, &w), j)| w * (d - b.detail[j]).powi(2))
        .sum();
    if norm > 0.0 {
        residual / norm
    } else if residual > 0.0 {
        f64::INFINITY
    } else {
        0.0
    }
}

/// The lumped vertex areas `a` of `shape` and the squared norm `Σ_v a_v d(v)²` of its
/// detail.
fn areas_and_norm(shape: &PreparedShape) -> (Vec<f64>, f64) {
    let areas = shape.mesh().vertex_areas(VertexAreaKind::default());
    let norm = (shape.detail.iter().zip(&areas))
        .map(|(d, w)| w * d * d)
        .sum();
    (areas, norm)
}

/// The nearest-neighbour step between B (as M) and A (as N) on `sample` (`None`: all
/// vertices): with `weight > 0` and the shapes' detail, the spectral embedding plus the
/// shell detail of each shape scaled to unit `L²` norm on it (the norm of one basis
/// function) times `weight` ([`AugmentedNearestNeighbor`]); plain [`NearestNeighbor`]
/// otherwise.
pub(crate) fn nn_step(
    a: &PreparedShape,
    b: &PreparedShape,
    sample: Option<&Subsample>,
    weight: f64,
) -> Box<dyn PointMapRecovery> {
    let Some((features_m, features_n)) = detail_features(a, b, weight) else {
        return Box::new(NearestNeighbor::default());
    };
    let (features_m, features_n) = match sample {
        Some(s) => (
            features_m.select(Axis(0), &s.m),
            features_n.select(Axis(0), &s.n),
        ),
        None => (features_m, features_n),
    };
    Box::new(AugmentedNearestNeighbor {
        features_m,
        features_n,
        search: Search::Auto,
    })
}

/// The shell detail of B and of A on all their vertices, one column each, scaled to unit
/// `L²` norm on its shape (the norm of one basis function) times `weight`; `None` when
/// `weight` is 0 or a shape was prepared without its detail.
pub(crate) fn detail_features(
    a: &PreparedShape,
    b: &PreparedShape,
    weight: f64,
) -> Option<(Array2<f64>, Array2<f64>)> {
    if weight <= 0.0 || a.detail.is_empty() || b.detail.is_empty() {
        return None;
    }
    let column = |shape: &PreparedShape| {
        let norm = areas_and_norm(shape).1.sqrt();
        let scale = if norm > 0.0 { weight / norm } else { 0.0 };
        Array2::from_shape_fn((shape.detail.len(), 1), |(v, _)| scale * shape.detail[v])
    };
    Some((column(b), column(a)))
}
