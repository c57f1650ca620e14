//! The wave kernel signature (Aubry, Schlickewei & Cremers 2011).

use bfm_spectral::Basis;
use ndarray::Array2;

use crate::context::ShapeContext;
use crate::descriptor::Descriptor;
use crate::error::{at_least_one, positive, DescriptorError};
use crate::spectrum::{eigenvalue_range, weighted_squares, ZERO_EIGENVALUE_RATIO};

/// Parameters of the wave kernel signature
/// `w(x, e) = Σ_k φ_k(x)² g_k(e) / Σ_k g_k(e)`, `g_k(e) = exp(−(e − ln λ_k)² / (2σ²))`,
/// summed over the non-zero eigenvalues.
///
/// Energies as in the original code and pyFM (`auto_WKS`): with `e_min = ln λ_1`,
/// `e_max = ln λ_max`, `σ = variance · (e_max − e_min) / n_energies`, the `n_energies`
/// values are evenly spaced over `[e_min + 2σ, e_max − 2σ]` (this needs
/// `n_energies > 4 · variance`, i.e. > 28 with the default variance).
///
/// With `normalize` (the default) every column is multiplied by the area `A = 1ᵀM1`,
/// which makes the descriptor invariant under uniform scaling (φ² scales by s⁻², the
/// energies shift by −2 ln s together with ln λ); without it, the values are pyFM's
/// `scaled=True` WKS.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wks {
    /// Number of energies (columns). Default 100 (pyFM's `n_descr`).
    pub n_energies: usize,
    /// σ in units of the energy spacing `(e_max − e_min) / n_energies`. Default 7.
    pub variance: f64,
    /// Scale normalization by the area. Default true.
    pub normalize: bool,
}

impl Default for Wks {
    fn default() -> Self {
        Self {
            n_energies: 100,
            variance: 7.0,
            normalize: true,
        }
    }
}

impl Wks {
    /// The log-energies and σ for a spectrum.
    pub fn energies(&self, eigenvalues: &[f64]) -> Result<(Vec<f64>, f64), DescriptorError> {
        at_least_one("n_energies", self.n_energies)?;
        positive("variance", self.variance)?;
        let (first, max) = eigenvalue_range(eigenvalues)?;
        let (e_min, e_max) = (first.ln(), max.ln());
        if e_max <= e_min {
            return Err(DescriptorError::NarrowSpectrum {
                family: "WKS",
                eigenvalues: eigenvalues.len(),
            });
        }
        let sigma = self.variance * (e_max - e_min) / self.n_energies as f64;
        let (lo, hi) = (e_min + 2.0 * sigma, e_max - 2.0 * sigma);
        if !(sigma > 0.0 && hi > lo) {
            return Err(DescriptorError::InvalidParameter {
                name: "n_energies",
                value: self.n_energies as f64,
                reason: "too few energies for the variance: [e_min + 2σ, e_max − 2σ] is empty (need n_energies > 4·variance)",
            });
        }
        let m = self.n_energies;
        let energies = (0..m)
            .map(|i| match m {
                1 => 0.5 * (lo + hi),
                _ => lo + (hi - lo) * i as f64 / (m - 1) as f64,
            })
            .collect();
        Ok((energies, sigma))
    }
}

impl Descriptor for Wks {
    fn name(&self) -> &'static str {
        "wks"
    }

    fn compute(&self, context: &ShapeContext<'_>) -> Result<Array2<f64>, DescriptorError> {
        self.of_basis(context.basis())
    }
}

impl Wks {
    /// The `n × n_energies` descriptor of a basis (its eigenpairs and mass; no mesh needed).
    pub fn of_basis(&self, basis: &dyn Basis) -> Result<Array2<f64>, DescriptorError> {
        let lambda = basis.eigenvalues();
        let (energies, sigma) = self.energies(lambda)?;
        let max = lambda.last().copied().unwrap_or(0.0);
        let weights = Array2::from_shape_fn((lambda.len(), energies.len()), |(k, j)| {
            let l = lambda[k];
            if l > ZERO_EIGENVALUE_RATIO * max && l > 0.0 {
                (-(energies[j] - l.ln()).powi(2) / (2.0 * sigma * sigma)).exp()
            } else {
                0.0
            }
        });
        let mut w = weighted_squares(basis.eigenvectors(), &weights);
        let scale = if self.normalize {
            basis.mass().total()
        } else {
            1.0
        };
        for (j, mut column) in w.columns_mut().into_iter().enumerate() {
            let total: f64 = weights.column(j).sum();
            if total.is_nan() || total <= 0.0 {
                return Err(DescriptorError::InvalidParameter {
                    name: "n_energies",
                    value: self.n_energies as f64,
                    reason: "an energy has no eigenvalue within reach of its Gaussian (weights underflow): use fewer energies",
                });
            }
            column.mapv_inplace(|v| v * scale / total);
        }
        Ok(w)
    }
}
