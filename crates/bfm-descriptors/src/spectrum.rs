//! Spectral helpers shared by HKS and WKS: the usable eigenvalue range and `Σ_k w_k φ_k²`.

use ndarray::{Array2, ArrayView2};

use crate::error::DescriptorError;

/// Eigenvalues at most this fraction of the largest one count as zero (the constant
/// functions of each connected component).
pub const ZERO_EIGENVALUE_RATIO: f64 = 1e-8;

/// The smallest non-zero and the largest eigenvalue `(λ_1, λ_max)` of an ascending
/// spectrum.
pub fn eigenvalue_range(eigenvalues: &[f64]) -> Result<(f64, f64), DescriptorError> {
    let max = eigenvalues.last().copied().unwrap_or(0.0);
    let first = eigenvalues
        .iter()
        .copied()
        .find(|&l| l > ZERO_EIGENVALUE_RATIO * max && l > 0.0);
    match first {
        Some(first) => Ok((first, max)),
        None => Err(DescriptorError::NoPositiveEigenvalue(eigenvalues.to_vec())),
    }
}

/// The diffusion time range `[4 ln 10 / λ_max, 4 ln 10 / λ_1]` of Sun et al. 2009: at
/// `t_min` the heat kernel still sees every basis function (e^{−λ_max t} = 10⁻⁴), at `t_max`
/// only the first non-constant one has weight 10⁻⁴.
pub fn diffusion_time_range(eigenvalues: &[f64]) -> Result<(f64, f64), DescriptorError> {
    let (first, max) = eigenvalue_range(eigenvalues)?;
    let c = 4.0 * std::f64::consts::LN_10;
    Ok((c / max, c / first))
}

/// The point at fraction `s ∈ [0, 1]` of the way from `lo` to `hi` on a log scale.
pub fn log_interpolate(lo: f64, hi: f64, s: f64) -> f64 {
    lo * (hi / lo).powf(s)
}

/// `m` points log-spaced from `lo` to `hi` inclusive (`[lo]` for `m = 1`).
pub fn log_space(lo: f64, hi: f64, m: usize) -> Vec<f64> {
    if m == 1 {
        return vec![lo];
    }
    (0..m)
        .map(|i| log_interpolate(lo, hi, i as f64 / (m - 1) as f64))
        .collect()
}

/// `F[x, j] = Σ_k φ_k(x)² W[k, j]`: squared eigenvectors weighted by a `k × m` matrix.
pub fn weighted_squares(eigenvectors: ArrayView2<'_, f64>, weights: &Array2<f64>) -> Array2<f64> {
    eigenvectors.mapv(|v| v * v).dot(weights)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn range_skips_zero_modes() {
        assert_eq!(
            eigenvalue_range(&[-1e-14, 1e-13, 2.0, 5.0]).unwrap(),
            (2.0, 5.0)
        );
        assert!(eigenvalue_range(&[0.0, 0.0]).is_err());
        assert!(eigenvalue_range(&[]).is_err());
        let (lo, hi) = diffusion_time_range(&[0.0, 1.0, 10.0]).unwrap();
        assert!((lo * 10.0 - 4.0 * 10f64.ln()).abs() < 1e-12);
        assert!((hi - 4.0 * 10f64.ln()).abs() < 1e-12);
        let t = log_space(1.0, 100.0, 3);
        assert!((t[1] - 10.0).abs() < 1e-12 && (t[2] - 100.0).abs() < 1e-12);
    }
}
