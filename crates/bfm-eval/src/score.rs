//! The benchmark metric: normalized geodesic error per template point, its mean and its
//! matching-rate curve.

use bfm_mesh::PointMap;

use crate::dataset::Shape;
use crate::error::EvalError;
use crate::rows::{mesh_key, GeodesicRows};

/// Radii of the reported matching rates.
pub const MR_RADII: [f64; 5] = [0.0, 0.025, 0.05, 0.1, 0.25];
/// Largest radius of the matching-rate curve.
pub const CURVE_MAX: f64 = 0.25;
/// Number of radii of the curve (evenly spaced from 0 to [`CURVE_MAX`], step 0.0025).
pub const CURVE_POINTS: usize = 101;

/// The radii of the matching-rate curve: `CURVE_POINTS` values from 0 to `CURVE_MAX`.
pub fn curve_radii() -> Vec<f64> {
    (0..CURVE_POINTS)
        .map(|i| CURVE_MAX * i as f64 / (CURVE_POINTS - 1) as f64)
        .collect()
}

/// The fraction of `sorted` (ascending) errors that are at most `r`.
pub fn matching_rate(sorted: &[f64], r: f64) -> f64 {
    if sorted.is_empty() {
        return 0.0;
    }
    sorted.partition_point(|&e| e <= r) as f64 / sorted.len() as f64
}

/// Mean error and matching rates of one set of per-point errors.
#[derive(Debug, Clone, PartialEq)]
pub struct ErrorSummary {
    /// Mean error.
    pub mean: f64,
    /// Matching rate at each of [`MR_RADII`].
    pub mr: [f64; 5],
    /// Matching rate at each of [`curve_radii`].
    pub curve: Vec<f64>,
}

impl ErrorSummary {
    /// Summarizes per-point errors (NaN-free; infinite for unreachable points).
    pub fn from_errors(errors: &[f64]) -> Self {
        let mut sorted = errors.to_vec();
        sorted.sort_unstable_by(f64::total_cmp);
        let mean = if errors.is_empty() {
            f64::NAN
        } else {
            errors.iter().sum::<f64>() / errors.len() as f64
        };
        Self {
            mean,
            mr: MR_RADII.map(|r| matching_rate(&sorted, r)),
            curve: curve_radii()
                .into_iter()
                .map(|r| matching_rate(&sorted, r))
                .collect(),
        }
    }
}

/// Per-point errors of a map, direct and (if the target has symmetric ground truth)
/// symmetric-aware.
#[derive(Debug, Clone, PartialEq)]
pub struct PointErrors {
    /// `d_B(T(a_i), b_i) / sqrt(area B)` for each template point `i`.
    pub direct: Vec<f64>,
    /// `min(direct_i, d_B(T(a_i), b'_i) / sqrt(area B))`, `b'` the symmetric ground truth.
    pub symmetric: Option<Vec<f64>>,
}

/// The score of one map: summaries of its direct and symmetric-aware errors.
#[derive(Debug, Clone, PartialEq)]
pub struct PairScore {
    /// Number of template points scored.
    pub n_points: usize,
    /// Direct error.
    pub direct: ErrorSummary,
    /// Symmetric-aware error, if the target has symmetric ground truth.
    pub symmetric: Option<ErrorSummary>,
}

impl From<&PointErrors> for PairScore {
    fn from(e: &PointErrors) -> Self {
        Self {
            n_points: e.direct.len(),
            direct: ErrorSummary::from_errors(&e.direct),
            symmetric: e.symmetric.as_deref().map(ErrorSummary::from_errors),
        }
    }
}

/// Checks a point map from `source` to `target`: one entry per source vertex, into the
/// target's vertices. `map_name` names the map in errors.
pub fn validate_map(
    map: &PointMap,
    n_source: usize,
    n_target: usize,
    map_name: &str,
) -> Result<(), EvalError> {
    if map.len() != n_source {
        return Err(EvalError::MapLength {
            map: map_name.into(),
            found: map.len(),
            expected: n_source,
        });
    }
    if map.n_target() != n_target {
        return Err(EvalError::MapTarget {
            map: map_name.into(),
            found: map.n_target(),
            n_target,
        });
    }
    Ok(())
}

/// The per-point errors of `map` (`source → target`) against the ground truth of
/// both shapes, with `rows` the geodesic rows of `target` from its ground-truth vertices
/// (see [`crate::GeodesicCache`]).
pub fn point_errors(
    source: &Shape,
    target: &Shape,
    rows: &GeodesicRows,
    map: &PointMap,
    map_name: &str,
) -> Result<PointErrors, EvalError> {
    validate_map(
        map,
        source.mesh.n_vertices(),
        target.mesh.n_vertices(),
        map_name,
    )?;
    if source.vts.len() != target.vts.len() {
        return Err(EvalError::TemplateMismatch {
            source_shape: source.name.clone(),
            source_points: source.vts.len(),
            target_shape: target.name.clone(),
            target_points: target.vts.len(),
        });
    }
    let mismatch = |problem: String| EvalError::RowsMismatch {
        rows_shape: rows.shape().into(),
        target_shape: target.name.clone(),
        problem,
    };
    if rows.n_vertices() != target.mesh.n_vertices() || rows.mesh_key() != mesh_key(&target.mesh) {
        return Err(mismatch("computed on a different mesh".into()));
    }
    let area = target.mesh.total_area();
    if !(area.is_finite() && area > 0.0) {
        return Err(EvalError::DegenerateArea {
            shape: target.name.clone(),
            area,
        });
    }
    let scale = 1.0 / area.sqrt();
    let errors = |truth: &PointMap| -> Result<Vec<f64>, EvalError> {
        source
            .vts
            .iter()
            .zip(truth.as_slice())
            .map(|(a, &b)| {
                let d = rows.distance(b, map.as_slice()[a]).ok_or_else(|| {
                    mismatch(format!(
                        "ground-truth vertex {b} is not a source of the rows"
                    ))
                })?;
                Ok(f64::from(d) * scale)
            })
            .collect()
    };
    let direct = errors(&target.vts)?;
    let symmetric = match &target.sym_vts {
        Some(sym) => Some(
            errors(sym)?
                .into_iter()
                .zip(&direct)
                .map(|(s, &d)| s.min(d))
                .collect(),
        ),
        None => None,
    };
    Ok(PointErrors { direct, symmetric })
}

/// Scores `map` (`source → target`): [`point_errors`] summarized.
pub fn score_map(
    source: &Shape,
    target: &Shape,
    rows: &GeodesicRows,
    map: &PointMap,
    map_name: &str,
) -> Result<PairScore, EvalError> {
    Ok(PairScore::from(&point_errors(
        source, target, rows, map, map_name,
    )?))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matching_rate_counts_errors_at_most_r() {
        let sorted = [0.0, 0.0, 0.1, 0.2];
        assert_eq!(matching_rate(&sorted, 0.0), 0.5);
        assert_eq!(matching_rate(&sorted, 0.1), 0.75);
        assert_eq!(matching_rate(&sorted, 1.0), 1.0);
        assert_eq!(matching_rate(&[], 1.0), 0.0);
    }

    #[test]
    fn summary_of_known_errors() {
        let s = ErrorSummary::from_errors(&[0.2, 0.0, 0.04, f64::INFINITY]);
        assert_eq!(s.mean, f64::INFINITY);
        assert_eq!(s.mr, [0.25, 0.25, 0.5, 0.5, 0.75]);
        assert_eq!(s.curve.len(), CURVE_POINTS);
        assert_eq!(s.curve[0], 0.25);
        assert_eq!(*s.curve.last().unwrap(), 0.75);
        assert!(s.curve.windows(2).all(|w| w[0] <= w[1]));
        let radii = curve_radii();
        assert_eq!((radii[0], radii[CURVE_POINTS - 1]), (0.0, CURVE_MAX));
        assert!((radii[1] - 0.0025).abs() < 1e-15);
    }
}
