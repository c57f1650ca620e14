//! The energy-term plug-in trait and the row-separable quadratic form behind the closed form.

use ndarray::{Array2, ArrayView2};

/// One term of a functional-map energy, a function of `C` (`k_n × k_m`).
pub trait Energy: Send + Sync {
    /// `(k_n, k_m)`: the shape of the `C` this term accepts.
    fn shape(&self) -> (usize, usize);

    /// The value of the term at `c`.
    fn value(&self, c: ArrayView2<'_, f64>) -> f64;

    /// The gradient with respect to `c` (same shape as `c`).
    fn gradient(&self, c: ArrayView2<'_, f64>) -> Array2<f64>;

    /// The term as a [`RowQuadratic`], when it decouples over the rows of `C` (the closed
    /// form); `None` otherwise.
    fn row_quadratic(&self) -> Option<RowQuadratic> {
        None
    }
}

/// A quadratic energy that decouples over the rows `c_i` of `C`:
/// `Σ_i c_iᵀ (S + diag(D_i)) c_i − 2 L_i · c_i + const`, with a `k_m × k_m` matrix `S`
/// shared by all rows and per-row diagonals `D` and linear parts `L` (both `k_n × k_m`).
#[derive(Debug, Clone, PartialEq)]
pub struct RowQuadratic {
    /// `S`, shared by every row (`k_m × k_m`, symmetric positive semi-definite).
    pub shared: Array2<f64>,
    /// Row `i` is the diagonal `D_i` added for row `i` (`k_n × k_m`, non-negative).
    pub diagonal: Array2<f64>,
    /// Row `i` is `L_i` (`k_n × k_m`).
    pub linear: Array2<f64>,
}

impl RowQuadratic {
    /// The zero form for a `k_n × k_m` map.
    pub fn zeros(k_n: usize, k_m: usize) -> Self {
        Self {
            shared: Array2::zeros((k_m, k_m)),
            diagonal: Array2::zeros((k_n, k_m)),
            linear: Array2::zeros((k_n, k_m)),
        }
    }

    /// `self += weight · other`.
    pub fn add_scaled(&mut self, weight: f64, other: &RowQuadratic) {
        self.shared.scaled_add(weight, &other.shared);
        self.diagonal.scaled_add(weight, &other.diagonal);
        self.linear.scaled_add(weight, &other.linear);
    }
}
