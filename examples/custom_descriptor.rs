//! A descriptor family of one's own, appended to the matcher's constraints.
//!
//! ```sh
//! cargo run --release --example custom_descriptor [-- VERTICES]
//! ```
//!
//! `SmoothedCurvature` is the Gaussian curvature of the surface (the angle defect
//! `2π − Σ angles` at a vertex, `π − Σ angles` on the boundary, divided by the vertex's
//! barycentric area) low-passed to the first `k` eigenfunctions of the shape's basis for
//! each `k` of `scales`: `f_k = Φ_k Φ_kᵀ M K`. Gaussian curvature is intrinsic, so the
//! columns are invariant under isometric deformation (the low-pass tames the noise of the
//! discrete curvature); the matcher computes them on both conditioned shapes (unit area),
//! scales every column to unit norm and adds them to the descriptor-preservation term.
//!
//! The matcher (the `fast` preset: no start search, so the map starts from the descriptor
//! solve) is built with `Matcher::builder().descriptor(SmoothedCurvature { .. })`, once
//! beside the default families (WKS and the shell detail) and once as the only family
//! (`descriptors.kinds` empty). The example matches the built-in figure pair with each and
//! with the default families alone and prints the errors against the built-in ground
//! truth.

use std::collections::HashMap;

use bfm_descriptors::{Descriptor, DescriptorError, ShapeContext};
use bfm_mesh::{TriMesh, VertexAreaKind};
use bfm_pipeline::{MatchOptions, MatchResult, Matcher, Silent};
use bfm_spectral::ndarray::{s, Array2};

#[path = "common/figure.rs"]
mod figure;

/// Gaussian curvature low-passed to the first `k` basis functions, one column per `k`.
struct SmoothedCurvature {
    /// The basis sizes of the columns (each at most the basis' size).
    scales: Vec<usize>,
}

impl Descriptor for SmoothedCurvature {
    fn name(&self) -> &'static str {
        "curvature"
    }

    fn compute(&self, context: &ShapeContext<'_>) -> Result<Array2<f64>, DescriptorError> {
        let basis = context.basis();
        let curvature = gaussian_curvature(context.mesh());
        let n = curvature.len();
        let k_max = self
            .scales
            .iter()
            .copied()
            .max()
            .unwrap_or(0)
            .min(basis.k());
        // Coefficients of K on the basis (Φᵀ M K), then partial sums per scale.
        let column = Array2::from_shape_vec((n, 1), curvature).expect("n × 1");
        let coefficients = basis
            .project(column.view())
            .map_err(|e| DescriptorError::DimensionMismatch(e.to_string()))?;
        let phi = basis.eigenvectors();
        let mut out = Array2::zeros((n, self.scales.len()));
        for (c, &k) in self.scales.iter().enumerate() {
            let k = k.min(k_max);
            let smooth = phi.slice(s![.., ..k]).dot(&coefficients.slice(s![..k, ..]));
            out.column_mut(c).assign(&smooth.column(0));
        }
        Ok(out)
    }
}

/// The angle defect of every vertex divided by its barycentric area.
fn gaussian_curvature(mesh: &TriMesh) -> Vec<f64> {
    let (points, faces) = (mesh.vertices(), mesh.faces());
    let mut angle_sum = vec![0.0; points.len()];
    let mut edge_faces: HashMap<(u32, u32), u32> = HashMap::new();
    for face in faces {
        for corner in 0..3 {
            let (v, p, q) = (face[corner], face[(corner + 1) % 3], face[(corner + 2) % 3]);
            let (e1, e2) = (
                points[p as usize] - points[v as usize],
                points[q as usize] - points[v as usize],
            );
            angle_sum[v as usize] += e1.angle(&e2);
            *edge_faces.entry((v.min(p), v.max(p))).or_default() += 1;
        }
    }
    let mut on_boundary = vec![false; points.len()];
    for (&(i, j), &count) in &edge_faces {
        if count == 1 {
            on_boundary[i as usize] = true;
            on_boundary[j as usize] = true;
        }
    }
    let areas = mesh.vertex_areas(VertexAreaKind::Barycentric);
    (0..points.len())
        .map(|v| {
            let full = if on_boundary[v] {
                std::f64::consts::PI
            } else {
                2.0 * std::f64::consts::PI
            };
            if areas[v] > 0.0 {
                (full - angle_sum[v]) / areas[v]
            } else {
                0.0
            }
        })
        .collect()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (pair, scorer) = figure::scored_figure_pair("")?;
    let (a, b) = (pair.a.mesh(), pair.b.mesh());
    let report = |name: &str, result: &MatchResult| -> Result<(), Box<dyn std::error::Error>> {
        let error = scorer.mean_error(&result.map, name)?;
        let initial = scorer.mean_error(&result.initial_map, name)?;
        let columns: Vec<String> = result
            .constraints
            .columns
            .iter()
            .map(|(family, n)| format!("{family} {n}"))
            .collect();
        println!(
            "{name:<30} initial {initial:.4}  final {error:.4}  constraints: {}",
            columns.join(", ")
        );
        Ok(())
    };
    let curvature = || SmoothedCurvature {
        scales: vec![10, 20, 40, 80],
    };
    // Without the start search, so that the map starts from the descriptor solve, which
    // the constraints decide.
    let options = MatchOptions::fast();
    let default = Matcher::from(options.clone()).match_shapes(a, b, &mut Silent)?;
    report("default families", &default)?;
    let beside = Matcher::builder()
        .options(options.clone())
        .descriptor(curvature())
        .build();
    report(
        "default + curvature",
        &beside.match_shapes(a, b, &mut Silent)?,
    )?;
    let mut alone = options;
    alone.descriptors.kinds.clear();
    let alone = Matcher::builder()
        .options(alone)
        .descriptor(curvature())
        .build();
    report("curvature alone", &alone.match_shapes(a, b, &mut Silent)?)?;
    Ok(())
}
