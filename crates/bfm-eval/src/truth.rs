//! Scoring maps between two meshes against a known vertex-to-vertex ground truth (the
//! built-in pose pair's, or any map a caller trusts), without a dataset on disk.

use bfm_mesh::{PointMap, TriMesh};

use crate::dataset::Shape;
use crate::error::EvalError;
use crate::rows::GeodesicRows;
use crate::score::{score_map, validate_map, PairScore};

/// The geodesic error of maps A → B against `truth` (`truth.target(v)` is the vertex of B
/// of vertex `v` of A), scored on every `stride`-th vertex of A as `bfm eval` scores a
/// dataset's template points: distance on B between the mapped and the true vertex,
/// divided by √area(B). The geodesic rows of B are computed once, for every map scored.
///
/// ```
/// use bfm_eval::TruthScorer;
///
/// let pair = bfm_shapes::pose_pair(1000, 1)?;
/// let scorer = TruthScorer::new(pair.a.mesh(), pair.b.mesh(), &pair.a_to_b, 5)?;
/// assert_eq!(scorer.score(&pair.a_to_b, "truth")?.direct.mean, 0.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub struct TruthScorer {
    source: Shape,
    target: Shape,
    rows: GeodesicRows,
}

impl TruthScorer {
    /// The scorer of maps from `a` to `b`. Errors: `truth` has not one entry per vertex of
    /// A or does not map into the vertices of B, `stride` is 0, or B's geodesics fail.
    pub fn new(
        a: &TriMesh,
        b: &TriMesh,
        truth: &PointMap,
        stride: usize,
    ) -> Result<Self, EvalError> {
        validate_map(truth, a.n_vertices(), b.n_vertices(), "ground truth")?;
        if stride == 0 {
            return Err(EvalError::InvalidShape {
                shape: "A".into(),
                problem: "the scoring stride is 0".into(),
            });
        }
        let samples = (0..a.n_vertices()).step_by(stride);
        let template = PointMap::from_indices(samples.clone(), a.n_vertices())?;
        let images = PointMap::from_indices(samples.map(|v| truth.target(v)), b.n_vertices())?;
        let source = Shape::new("A", a.clone(), template, None)?;
        let target = Shape::new("B", b.clone(), images, None)?;
        let rows = GeodesicRows::compute("B", b, &target.ground_truth_vertices())?;
        Ok(Self {
            source,
            target,
            rows,
        })
    }

    /// The score of `map` (one vertex of B per vertex of A); `name` names it in errors.
    pub fn score(&self, map: &PointMap, name: &str) -> Result<PairScore, EvalError> {
        score_map(&self.source, &self.target, &self.rows, map, name)
    }

    /// The mean direct error of `map` (such as the pipeline's
    /// [`MatchResult::map`](bfm_pipeline::MatchResult::map)).
    pub fn mean_error(&self, map: &PointMap, name: &str) -> Result<f64, EvalError> {
        Ok(self.score(map, name)?.direct.mean)
    }

    /// How many vertices of A are scored.
    pub fn n_points(&self) -> usize {
        self.source.vts.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_wrong_truth_or_stride_is_refused_and_a_shifted_map_scores_above_zero() {
        let pair = bfm_shapes::pose_pair(1000, 2).unwrap();
        let (a, b) = (pair.a.mesh(), pair.b.mesh());
        let n_b = b.n_vertices();
        let short = PointMap::from_indices(pair.a_to_b.iter().skip(1), n_b).unwrap();
        assert!(matches!(
            TruthScorer::new(a, b, &short, 3),
            Err(EvalError::MapLength { .. })
        ));
        assert!(TruthScorer::new(a, b, &pair.a_to_b, 0).is_err());
        let larger = PointMap::new(pair.a_to_b.as_slice().to_vec(), n_b + 1).unwrap();
        assert!(TruthScorer::new(a, b, &larger, 1).is_err());
        let scorer = TruthScorer::new(a, b, &pair.a_to_b, 3).unwrap();
        assert_eq!(scorer.n_points(), a.n_vertices().div_ceil(3));
        let shifted = PointMap::from_indices(pair.a_to_b.iter().map(|v| (v + 7) % n_b), n_b);
        assert!(scorer.mean_error(&shifted.unwrap(), "shifted").unwrap() > 0.0);
        let three = PointMap::new(vec![0; 3], n_b).unwrap();
        assert!(scorer.mean_error(&three, "short").is_err());
    }
}
