//! The heat kernel signature (Sun, Ovsjanikov & Guibas 2009).

use bfm_spectral::Basis;
use ndarray::Array2;

use crate::context::ShapeContext;
use crate::descriptor::Descriptor;
use crate::error::{at_least_one, positive, DescriptorError};
use crate::spectrum::{diffusion_time_range, log_space, weighted_squares};

/// Parameters of the heat kernel signature `h(x, t) = Σ_k e^{−λ_k t} φ_k(x)²`.
///
/// Times: `n_times` values log-spaced over `[4 ln 10 / λ_max, 4 ln 10 / λ_1]` (λ_1 the
/// first non-zero eigenvalue), as in Sun et al. and pyFM.
///
/// With `normalize` (the default) each column is scaled to
/// `A · h(x, t) / Σ_k e^{−λ_k t}` (A = `1ᵀM1`, the area): the area-weighted mean of every
/// column is 1 (exactly so for a complete basis) and the descriptor is invariant under
/// uniform scaling of the shape (λ scales by s⁻², t by s², φ² by s⁻², A by s²). pyFM's
/// `scaled=True` divides by the heat trace only, which leaves a factor s⁻².
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hks {
    /// Number of diffusion times (columns). Default 16.
    pub n_times: usize,
    /// Scale normalization by heat trace and area. Default true.
    pub normalize: bool,
}

impl Default for Hks {
    fn default() -> Self {
        Self {
            n_times: 16,
            normalize: true,
        }
    }
}

impl Hks {
    /// The `n × n_times` descriptor of a basis (its eigenpairs and mass; no mesh needed).
    pub fn of_basis(&self, basis: &dyn Basis) -> Result<Array2<f64>, DescriptorError> {
        let times = self.times(basis.eigenvalues())?;
        heat_kernel_signature(basis, &times, self.normalize)
    }

    /// The diffusion times for a spectrum.
    pub fn times(&self, eigenvalues: &[f64]) -> Result<Vec<f64>, DescriptorError> {
        at_least_one("n_times", self.n_times)?;
        let (lo, hi) = diffusion_time_range(eigenvalues)?;
        Ok(log_space(lo, hi, self.n_times))
    }
}

/// The heat kernel signature at explicit diffusion times: an `n × times.len()` matrix,
/// normalized as described at [`Hks`] when `normalize` is set. It needs only the basis (its
/// eigenpairs and mass), not the mesh.
pub fn heat_kernel_signature(
    basis: &dyn Basis,
    times: &[f64],
    normalize: bool,
) -> Result<Array2<f64>, DescriptorError> {
    at_least_one("number of times", times.len())?;
    for &t in times {
        positive("diffusion time", t)?;
    }
    // clamp the (numerically ±ε) zero eigenvalues at 0
    let lambda: Vec<f64> = basis.eigenvalues().iter().map(|l| l.max(0.0)).collect();
    let weights = Array2::from_shape_fn((lambda.len(), times.len()), |(k, j)| {
        (-lambda[k] * times[j]).exp()
    });
    let mut h = weighted_squares(basis.eigenvectors(), &weights);
    if normalize {
        let area = basis.mass().total();
        for (j, mut column) in h.columns_mut().into_iter().enumerate() {
            let trace: f64 = weights.column(j).sum();
            column.mapv_inplace(|v| v * area / trace);
        }
    }
    Ok(h)
}

impl Descriptor for Hks {
    fn name(&self) -> &'static str {
        "hks"
    }

    fn compute(&self, context: &ShapeContext<'_>) -> Result<Array2<f64>, DescriptorError> {
        self.of_basis(context.basis())
    }
}
