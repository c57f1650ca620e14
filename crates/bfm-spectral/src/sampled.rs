//! A basis seen on a subset of its vertices: the cheap stand-in of the fast variants.

use bfm_laplace::Mass;
use ndarray::{s, Array2, ArrayView2, Axis};

use crate::basis::Basis;
use crate::error::SpectralError;

/// The first `k` functions of a basis restricted to `samples` (rows in the order given),
/// each sample standing for an equal share of the surface: the mass is diagonal with
/// `area / samples.len()` on every sample, `area` the total mass of the full basis.
///
/// For well-spread samples (farthest points), the mass inner product of the samples
/// approximates that of the surface, so the projections and least-squares fits of the
/// [`Basis`] methods approximate those of the full basis at `samples.len() / n` of the cost.
/// The functions are not exactly orthonormal in the sampled mass.
#[derive(Debug, Clone, PartialEq)]
pub struct SampledBasis {
    eigenvalues: Vec<f64>,
    eigenvectors: Array2<f64>,
    mass: Mass,
}

impl SampledBasis {
    /// The first `k` functions of `basis` on `samples` (vertex indices of the basis, at
    /// least one; repeats are allowed and count twice).
    pub fn new<B: Basis + ?Sized>(
        basis: &B,
        samples: &[usize],
        k: usize,
    ) -> Result<Self, SpectralError> {
        if k == 0 {
            return Err(SpectralError::ZeroK);
        }
        if k > basis.k() {
            return Err(SpectralError::DimensionMismatch(format!(
                "{k} sampled functions of a basis of {}",
                basis.k()
            )));
        }
        if samples.is_empty() {
            return Err(SpectralError::DimensionMismatch(
                "a sampled basis needs at least one sample".into(),
            ));
        }
        if let Some(&v) = samples.iter().find(|&&v| v >= basis.n()) {
            return Err(SpectralError::DimensionMismatch(format!(
                "sample {v} of a basis on {} vertices",
                basis.n()
            )));
        }
        let area: f64 = basis.mass().vertex_weights().iter().sum();
        let share = area / samples.len() as f64;
        Ok(Self {
            eigenvalues: basis.eigenvalues()[..k].to_vec(),
            eigenvectors: basis
                .eigenvectors()
                .slice(s![.., ..k])
                .select(Axis(0), samples),
            mass: Mass::Diagonal(vec![share; samples.len()]),
        })
    }
}

impl Basis for SampledBasis {
    fn eigenvalues(&self) -> &[f64] {
        &self.eigenvalues
    }

    fn eigenvectors(&self) -> ArrayView2<'_, f64> {
        self.eigenvectors.view()
    }

    fn mass(&self) -> &Mass {
        &self.mass
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::SpectralBasis;
    use ndarray::Array2;

    /// The cosine basis of `n` equal cells of [0, 1]: orthonormal in the mass `1/n`.
    fn cosines(n: usize, k: usize) -> SpectralBasis {
        let phi = Array2::from_shape_fn((n, k), |(i, j)| {
            let x = (i as f64 + 0.5) / n as f64;
            if j == 0 {
                1.0
            } else {
                2f64.sqrt() * (std::f64::consts::PI * j as f64 * x).cos()
            }
        });
        let values = (0..k).map(|j| (j * j) as f64).collect();
        SpectralBasis::new(values, phi, Mass::Diagonal(vec![1.0 / n as f64; n])).unwrap()
    }

    #[test]
    fn evenly_spread_samples_keep_the_low_functions_orthonormal() {
        let basis = cosines(300, 8);
        // The middle cell of every three: the midpoint rule on a grid of 100 cells, exact
        // for products of these low cosines (aliasing starts at frequency 200).
        let samples: Vec<usize> = (1..300).step_by(3).collect();
        let sampled = SampledBasis::new(&basis, &samples, 5).unwrap();
        assert_eq!((sampled.n(), sampled.k()), (100, 5));
        assert_eq!(sampled.eigenvalues(), &[0.0, 1.0, 4.0, 9.0, 16.0]);
        let gram = sampled.project(sampled.eigenvectors()).unwrap();
        let identity = Array2::<f64>::eye(5);
        assert!(
            (&gram - &identity).iter().all(|d| d.abs() < 1e-12),
            "{gram}"
        );
        // The mass of the samples is the area of the whole.
        let Mass::Diagonal(w) = sampled.mass() else {
            panic!("diagonal mass")
        };
        assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        assert_eq!(
            sampled.eigenvectors().row(3),
            basis.eigenvectors().slice(s![10, ..5])
        );
    }

    #[test]
    fn bad_requests_are_refused() {
        let basis = cosines(10, 3);
        assert!(SampledBasis::new(&basis, &[0, 1], 0).is_err());
        assert!(SampledBasis::new(&basis, &[0, 1], 4).is_err());
        assert!(SampledBasis::new(&basis, &[], 2).is_err());
        assert!(SampledBasis::new(&basis, &[0, 10], 2).is_err());
    }
}
