//! Spectral bases: the [`Basis`] plug-in trait and the computed [`SpectralBasis`].

use bfm_laplace::Mass;
use ndarray::{s, Array1, Array2, ArrayView1, ArrayView2, Axis};

use crate::error::SpectralError;
use crate::mass::mass_times;

/// A basis of functions on the `n` vertices of a shape, orthonormal in the inner product of
/// its mass `M`: the interface the functional-map crates consume.
///
/// Implement it to plug in a basis from elsewhere (e.g. one loaded from disk); the provided
/// methods then project and reconstruct functions with it.
pub trait Basis {
    /// The eigenvalues (frequencies) of the basis functions, ascending, one per column.
    fn eigenvalues(&self) -> &[f64];

    /// The basis functions as an `n × k` matrix (rows = vertices, columns = functions).
    fn eigenvectors(&self) -> ArrayView2<'_, f64>;

    /// The mass matrix defining the inner product `⟨f, g⟩ = fᵀ M g`.
    fn mass(&self) -> &Mass;

    /// Number of basis functions.
    fn k(&self) -> usize {
        self.eigenvectors().ncols()
    }

    /// Number of vertices.
    fn n(&self) -> usize {
        self.eigenvectors().nrows()
    }

    /// Spectral coefficients `Φᵀ M F` of an `n × d` block of functions: a `k × d` matrix.
    fn project(&self, functions: ArrayView2<'_, f64>) -> Result<Array2<f64>, SpectralError> {
        self.project_first(functions, self.k())
    }

    /// The coefficients on the first `k` basis functions only (the first `k` rows of
    /// [`Basis::project`], at `k / self.k()` of its cost).
    fn project_first(
        &self,
        functions: ArrayView2<'_, f64>,
        k: usize,
    ) -> Result<Array2<f64>, SpectralError> {
        if functions.nrows() != self.n() {
            return Err(SpectralError::DimensionMismatch(format!(
                "functions have {} rows, the basis has {} vertices",
                functions.nrows(),
                self.n()
            )));
        }
        if k > self.k() {
            return Err(SpectralError::DimensionMismatch(format!(
                "{k} coefficients asked of a basis of {} functions",
                self.k()
            )));
        }
        Ok(crate::par_dot_tn(
            self.eigenvectors().slice_move(s![.., ..k]),
            mass_times(self.mass(), functions).view(),
        ))
    }

    /// Spectral coefficients of a single function (length `n`): a vector of length `k`.
    fn project_function(
        &self,
        function: ArrayView1<'_, f64>,
    ) -> Result<Array1<f64>, SpectralError> {
        let column = function.insert_axis(Axis(1));
        Ok(self.project(column)?.remove_axis(Axis(1)))
    }

    /// Functions `Φ C` from a `k × d` matrix of coefficients: an `n × d` matrix.
    fn reconstruct(&self, coefficients: ArrayView2<'_, f64>) -> Result<Array2<f64>, SpectralError> {
        if coefficients.nrows() != self.k() {
            return Err(SpectralError::DimensionMismatch(format!(
                "coefficients have {} rows, the basis has {} functions",
                coefficients.nrows(),
                self.k()
            )));
        }
        Ok(self.eigenvectors().dot(&coefficients))
    }
}

/// The `k` lowest eigenpairs of `W φ = λ M φ`.
///
/// Invariants (established by the solvers of this crate and by [`SpectralBasis::new`]):
/// eigenvalues ascending; eigenvectors M-orthonormal (`ΦᵀMΦ = I`); each eigenvector's sign
/// fixed by [`fix_signs`] (its entry of largest magnitude is positive).
#[derive(Debug, Clone, PartialEq)]
pub struct SpectralBasis {
    eigenvalues: Vec<f64>,
    eigenvectors: Array2<f64>,
    mass: Mass,
}

impl SpectralBasis {
    /// Wraps eigenpairs computed elsewhere, checking shapes and finiteness, sorting by
    /// eigenvalue and applying the sign convention. M-orthonormality is the caller's promise.
    pub fn new(
        eigenvalues: Vec<f64>,
        eigenvectors: Array2<f64>,
        mass: Mass,
    ) -> Result<Self, SpectralError> {
        if eigenvalues.len() != eigenvectors.ncols() || mass.len() != eigenvectors.nrows() {
            return Err(SpectralError::DimensionMismatch(format!(
                "{} eigenvalues, {}×{} eigenvectors, mass of size {}",
                eigenvalues.len(),
                eigenvectors.nrows(),
                eigenvectors.ncols(),
                mass.len()
            )));
        }
        if eigenvalues
            .iter()
            .chain(eigenvectors.iter())
            .any(|v| !v.is_finite())
        {
            return Err(SpectralError::NonFinite("eigenpairs"));
        }
        let (eigenvalues, mut eigenvectors) = if eigenvalues.windows(2).all(|w| w[0] <= w[1]) {
            (eigenvalues, eigenvectors)
        } else {
            let mut order: Vec<usize> = (0..eigenvalues.len()).collect();
            order.sort_by(|&a, &b| eigenvalues[a].total_cmp(&eigenvalues[b]));
            (
                order.iter().map(|&i| eigenvalues[i]).collect(),
                eigenvectors.select(Axis(1), &order),
            )
        };
        fix_signs(&mut eigenvectors);
        Ok(Self {
            eigenvalues,
            eigenvectors,
            mass,
        })
    }

    /// The basis restricted to its first `k` functions (`1 ≤ k ≤ self.k()`).
    pub fn truncate(&self, k: usize) -> Result<SpectralBasis, SpectralError> {
        if k == 0 {
            return Err(SpectralError::ZeroK);
        }
        if k > self.k() {
            return Err(SpectralError::DimensionMismatch(format!(
                "cannot truncate a basis of {} functions to {k}",
                self.k()
            )));
        }
        Ok(SpectralBasis {
            eigenvalues: self.eigenvalues[..k].to_vec(),
            eigenvectors: self.eigenvectors.slice(s![.., ..k]).to_owned(),
            mass: self.mass.clone(),
        })
    }

    /// Consumes the basis, returning `(eigenvalues, eigenvectors, mass)`.
    pub fn into_parts(self) -> (Vec<f64>, Array2<f64>, Mass) {
        (self.eigenvalues, self.eigenvectors, self.mass)
    }
}

impl Basis for SpectralBasis {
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

/// The sign convention of this crate: every column is flipped so that its entry of largest
/// absolute value is positive; among entries of exactly equal magnitude the one with the
/// lowest vertex index decides.
pub fn fix_signs(vectors: &mut Array2<f64>) {
    for mut column in vectors.columns_mut() {
        let mut best = 0;
        for (i, v) in column.iter().enumerate() {
            if v.abs() > column[best].abs() {
                best = i;
            }
        }
        if column.get(best).is_some_and(|&v| v < 0.0) {
            column.mapv_inplace(|v| -v);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::array;

    fn basis() -> SpectralBasis {
        // Orthonormal in the mass diag(1, 2, 1): columns (1,1,1)/2 and (1,0,-1)/√2.
        let h = 0.5;
        let r = 1.0 / 2f64.sqrt();
        SpectralBasis::new(
            vec![3.0, 0.0],
            array![[r, h], [0.0, h], [-r, h]],
            Mass::Diagonal(vec![1.0, 2.0, 1.0]),
        )
        .unwrap()
    }

    #[test]
    fn new_sorts_and_fixes_signs() {
        let b = basis();
        assert_eq!(b.eigenvalues(), &[0.0, 3.0]);
        assert!(b.eigenvectors().column(0).iter().all(|&v| v == 0.5));
        // tie |r| = |−r|: lowest index decides, already positive
        assert!(b.eigenvectors()[[0, 1]] > 0.0);
        let mut flipped = array![[-1.0], [0.5]];
        fix_signs(&mut flipped);
        assert_eq!(flipped, array![[1.0], [-0.5]]);
    }

    #[test]
    fn project_reconstruct_round_trip() {
        let b = basis();
        let coeffs = array![[2.0, -1.0], [0.5, 4.0]];
        let f = b.reconstruct(coeffs.view()).unwrap();
        let back = b.project(f.view()).unwrap();
        assert!((&back - &coeffs).iter().all(|e| e.abs() < 1e-14));
        let single = b.project_function(f.column(1)).unwrap();
        assert!((single[0] + 1.0).abs() < 1e-14 && (single[1] - 4.0).abs() < 1e-14);
        let first = b.project_first(f.view(), 1).unwrap();
        assert_eq!(first, back.slice(s![..1, ..]));
        assert!(b.project_first(f.view(), 3).is_err());
    }

    #[test]
    fn truncate_and_shape_errors() {
        let b = basis();
        let t = b.truncate(1).unwrap();
        assert_eq!((t.k(), t.n()), (1, 3));
        assert_eq!(b.truncate(0), Err(SpectralError::ZeroK));
        assert!(b.truncate(3).is_err());
        assert!(b.project(Array2::zeros((2, 1)).view()).is_err());
        assert!(b.reconstruct(Array2::zeros((3, 1)).view()).is_err());
        let nan = SpectralBasis::new(vec![f64::NAN], Array2::zeros((3, 1)), Mass::identity(3));
        assert_eq!(nan, Err(SpectralError::NonFinite("eigenpairs")));
    }
}
