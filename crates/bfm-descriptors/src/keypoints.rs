//! Persistence-based keypoints: the most persistent maxima of a scalar field.

use std::fmt;

use ndarray::Array2;

use crate::context::ShapeContext;
use crate::descriptor::Descriptor;
use crate::error::{at_least_one, positive, DescriptorError};
use crate::functions::distance_functions;
use crate::graph::VertexGraph;
use crate::hks::heat_kernel_signature;
use crate::persistence::superlevel_persistence;
use crate::spectrum::{diffusion_time_range, log_interpolate};

/// The scalar field whose maxima become keypoints.
#[derive(Debug, Clone, PartialEq)]
pub enum KeypointField {
    /// The normalized HKS at the diffusion time a fraction `position ∈ [0, 1]` of the way
    /// (log scale) through `[4 ln 10 / λ_max, 4 ln 10 / λ_1]` (see [`crate::Hks`]).
    Hks {
        /// Position in the time range (0 = smallest time).
        position: f64,
    },
    /// Any field given per vertex.
    Values(Vec<f64>),
}

impl KeypointField {
    /// The field's values on the shape of `context`.
    pub fn evaluate(&self, context: &ShapeContext<'_>) -> Result<Vec<f64>, DescriptorError> {
        match self {
            KeypointField::Hks { position } => {
                let t = hks_time(context, *position)?;
                Ok(heat_kernel_signature(context.basis(), &[t], true)?
                    .column(0)
                    .to_vec())
            }
            KeypointField::Values(values) => {
                if values.len() != context.n_vertices() {
                    return Err(DescriptorError::DimensionMismatch(format!(
                        "the keypoint field has {} values, the mesh {} vertices",
                        values.len(),
                        context.n_vertices()
                    )));
                }
                Ok(values.clone())
            }
        }
    }
}

/// The diffusion time at fraction `position` of the HKS time range of the context's basis.
pub fn hks_time(context: &ShapeContext<'_>, position: f64) -> Result<f64, DescriptorError> {
    if !(0.0..=1.0).contains(&position) {
        return Err(DescriptorError::InvalidParameter {
            name: "position",
            value: position,
            reason: "must lie in [0, 1]",
        });
    }
    let (lo, hi) = diffusion_time_range(context.basis().eigenvalues())?;
    Ok(log_interpolate(lo, hi, position))
}

/// Parameters of keypoint detection.
///
/// As a [`Descriptor`], keypoints produce one column per keypoint: the geodesic distance
/// function `exp(−d(x, p)² / (2σ²))` with `σ = sigma · √A` (see [`distance_functions`]).
#[derive(Debug, Clone, PartialEq)]
pub struct KeypointParams {
    /// Number of keypoints returned (the most persistent maxima). Default 6.
    pub count: usize,
    /// The field. Default: the normalized HKS at position 0.3 of the time range.
    pub field: KeypointField,
    /// Width of the distance functions, relative to √area. Default 0.1.
    pub sigma: f64,
}

impl Default for KeypointParams {
    fn default() -> Self {
        Self {
            count: 6,
            field: KeypointField::Hks { position: 0.3 },
            sigma: 0.1,
        }
    }
}

/// One keypoint: a maximum of the field and its persistence.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Keypoint {
    /// The vertex.
    pub vertex: usize,
    /// The field's value there (the birth of its component).
    pub value: f64,
    /// Its persistence (for the essential class, the range of the field over its
    /// connected component; see [`crate::persistence`]).
    pub persistence: f64,
    /// Whether it is the global maximum of its connected component (essential class).
    pub essential: bool,
}

/// Keypoints, most persistent first. `Display` prints one line per keypoint:
/// `vertex persistence value` (a `#` header line first).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct KeypointList {
    /// The keypoints.
    pub points: Vec<Keypoint>,
}

impl KeypointList {
    /// The keypoint vertices, in order.
    pub fn vertices(&self) -> Vec<usize> {
        self.points.iter().map(|p| p.vertex).collect()
    }

    /// Number of keypoints.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }
}

impl fmt::Display for KeypointList {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "# vertex persistence value")?;
        for p in &self.points {
            writeln!(f, "{} {:.9e} {:.9e}", p.vertex, p.persistence, p.value)?;
        }
        Ok(())
    }
}

/// The `count` most persistent maxima of `field` on `graph` (fewer if the field has fewer).
pub fn keypoints_of_field(
    graph: &VertexGraph,
    field: &[f64],
    count: usize,
) -> Result<KeypointList, DescriptorError> {
    at_least_one("count", count)?;
    let points = superlevel_persistence(graph, field)?
        .into_iter()
        .take(count)
        .map(|p| Keypoint {
            vertex: p.vertex,
            value: p.birth,
            persistence: p.persistence(),
            essential: p.is_essential(),
        })
        .collect();
    Ok(KeypointList { points })
}

/// Keypoints of a shape: the most persistent maxima of `params.field`.
pub fn detect_keypoints(
    context: &ShapeContext<'_>,
    params: &KeypointParams,
) -> Result<KeypointList, DescriptorError> {
    let field = params.field.evaluate(context)?;
    keypoints_of_field(&context.graph(), &field, params.count)
}

impl Descriptor for KeypointParams {
    fn name(&self) -> &'static str {
        "keypoints"
    }

    fn compute(&self, context: &ShapeContext<'_>) -> Result<Array2<f64>, DescriptorError> {
        positive("sigma", self.sigma)?;
        let keypoints = detect_keypoints(context, self)?;
        distance_functions(context, &keypoints.vertices(), self.sigma)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn most_persistent_maxima_print_one_per_line() {
        // path 0–1–2–3–4 with peaks at 1 (value 3) and 3 (value 2)
        let g = VertexGraph::from_edges(5, &[[0, 1], [1, 2], [2, 3], [3, 4]]).unwrap();
        let list = keypoints_of_field(&g, &[0.0, 3.0, 1.0, 2.0, 0.5], 5).unwrap();
        assert_eq!(list.vertices(), vec![1, 3]);
        assert!(list.points[0].essential && !list.points[1].essential);
        assert_eq!(list.points[1].persistence, 1.0);
        let text = list.to_string();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 3);
        assert!(lines[2].starts_with("3 1.000000000e0 2.000000000e0"));
        assert!(keypoints_of_field(&g, &[0.0; 5], 0).is_err());
    }
}
