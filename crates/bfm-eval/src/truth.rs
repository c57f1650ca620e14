//! Scoring maps between two meshes against a known vertex-to-vertex ground truth (the
//! built-in pose pair's, or any map a caller trusts), without a dataset on disk.

use bfm_mesh::TriMesh;

use crate::dataset::Shape;
use crate::error::EvalError;
use crate::rows::GeodesicRows;
use crate::score::{score_map, PairScore};

/// The geodesic error of maps A → B against `truth` (`truth[v]` is the vertex of B of
/// vertex `v` of A), scored on every `stride`-th vertex of A as `bfm eval` scores a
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
    /// A or names a vertex B does not have, `stride` is 0, or B's geodesics fail.
    pub fn new(a: &TriMesh, b: &TriMesh, truth: &[u32], stride: usize) -> Result<Self, EvalError> {
        if truth.len() != a.n_vertices() {
            return Err(EvalError::MapLength {
                map: "ground truth".into(),
                found: truth.len(),
                expected: a.n_vertices(),
            });
        }
        if stride == 0 {
            return Err(EvalError::InvalidShape {
                shape: "A".into(),
                problem: "the scoring stride is 0".into(),
            });
        }
        let template: Vec<u32> = (0..a.n_vertices() as u32).step_by(stride).collect();
        let images: Vec<u32> = template.iter().map(|&v| truth[v as usize]).collect();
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
    pub fn score(&self, map: &[u32], name: &str) -> Result<PairScore, EvalError> {
        score_map(&self.source, &self.target, &self.rows, map, name)
    }

    /// The mean direct error of a map of `usize` vertices (the pipeline's
    /// [`MatchResult::map`](bfm_pipeline::MatchResult::map)).
    pub fn mean_error(&self, map: &[usize], name: &str) -> Result<f64, EvalError> {
        let map: Vec<u32> = map
            .iter()
            .map(|&v| u32::try_from(v).unwrap_or(u32::MAX))
            .collect();
        Ok(self.score(&map, name)?.direct.mean)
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
        let short = &pair.a_to_b[1..];
        assert!(matches!(
            TruthScorer::new(a, b, short, 3),
            Err(EvalError::MapLength { .. })
        ));
        assert!(TruthScorer::new(a, b, &pair.a_to_b, 0).is_err());
        let mut outside = pair.a_to_b.clone();
        outside[0] = b.n_vertices() as u32;
        assert!(TruthScorer::new(a, b, &outside, 1).is_err());
        let scorer = TruthScorer::new(a, b, &pair.a_to_b, 3).unwrap();
        assert_eq!(scorer.n_points(), a.n_vertices().div_ceil(3));
        let n_b = b.n_vertices() as u32;
        let shifted: Vec<usize> = pair
            .a_to_b
            .iter()
            .map(|&v| ((v + 7) % n_b) as usize)
            .collect();
        assert!(scorer.mean_error(&shifted, "shifted").unwrap() > 0.0);
        assert!(scorer.mean_error(&[0; 3], "short").is_err());
    }
}
