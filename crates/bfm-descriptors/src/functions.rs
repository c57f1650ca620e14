//! Functions built from points and regions of interest: Gaussian geodesic distance
//! functions and heat-smoothed indicators.

use ndarray::Array2;

use crate::context::ShapeContext;
use crate::error::{positive, DescriptorError};

/// One column per vertex `p` of `sources`: `exp(−d(x, p)² / (2σ²))` with
/// `σ = sigma · √A` (A the surface area, d geodesic). Invariant under rigid motion and
/// uniform scaling; 0 on components that `p` cannot reach.
pub fn distance_functions(
    context: &ShapeContext<'_>,
    sources: &[usize],
    sigma: f64,
) -> Result<Array2<f64>, DescriptorError> {
    positive("sigma", sigma)?;
    let geodesic = context.geodesic("geodesic distance functions")?;
    let s = sigma * context.area().sqrt();
    let fields = geodesic.fields_from(sources)?;
    let mut out = Array2::zeros((context.n_vertices(), sources.len()));
    for (j, field) in fields.iter().enumerate() {
        for (x, &d) in field.iter().enumerate() {
            out[[x, j]] = (-(d * d) / (2.0 * s * s)).exp();
        }
    }
    Ok(out)
}

/// Heat diffusion of functions for time `time` (in units of 1/λ) within the basis:
/// `Φ e^{−Λt} Φᵀ M F`. Smooths indicators so that a functional map can transport them.
pub fn heat_smooth(
    context: &ShapeContext<'_>,
    functions: &Array2<f64>,
    time: f64,
) -> Result<Array2<f64>, DescriptorError> {
    positive("smoothing time", time)?;
    let basis = context.basis();
    let mut coefficients = basis.project(functions.view())?;
    for (row, &l) in coefficients.rows_mut().into_iter().zip(basis.eigenvalues()) {
        let w = (-l.max(0.0) * time).exp();
        row.into_iter().for_each(|c| *c *= w);
    }
    Ok(basis.reconstruct(coefficients.view())?)
}
