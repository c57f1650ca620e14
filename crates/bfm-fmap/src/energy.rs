//! The energy-term plug-in trait, the row-separable quadratic form behind the closed form and
//! the full quadratic form behind the direct solver.

use ndarray::{s, Array1, Array2, ArrayView2};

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

    /// Adds `weight ·` the term, as a quadratic form in the entries of `C`, to `form` and
    /// returns `true`; returns `false` (leaving `form` as it was) when the term is not
    /// quadratic. The default uses [`Energy::row_quadratic`].
    fn add_quadratic(&self, weight: f64, form: &mut Quadratic) -> bool {
        match self.row_quadratic() {
            Some(rows) => {
                form.add_rows(weight, &rows);
                true
            }
            None => false,
        }
    }
}

/// A boxed term is a term (so that terms built at run time, `Box<dyn Energy>`, go into an
/// [`crate::FmapProblem`] like any other).
impl<E: Energy + ?Sized> Energy for Box<E> {
    fn shape(&self) -> (usize, usize) {
        (**self).shape()
    }

    fn value(&self, c: ArrayView2<'_, f64>) -> f64 {
        (**self).value(c)
    }

    fn gradient(&self, c: ArrayView2<'_, f64>) -> Array2<f64> {
        (**self).gradient(c)
    }

    fn row_quadratic(&self) -> Option<RowQuadratic> {
        (**self).row_quadratic()
    }

    fn add_quadratic(&self, weight: f64, form: &mut Quadratic) -> bool {
        (**self).add_quadratic(weight, form)
    }
}

/// A quadratic energy in the entries of `C` (`k_n × k_m`), `xᵀ H x − 2 bᵀ x + const` with
/// `x` the row-major vector of `C` (`x[i·k_m + j] = C[i, j]`).
#[derive(Debug, Clone, PartialEq)]
pub struct Quadratic {
    /// Rows of `C`.
    pub k_n: usize,
    /// Columns of `C`.
    pub k_m: usize,
    /// `H` (`k_n k_m × k_n k_m`, symmetric positive semi-definite).
    pub hessian: Array2<f64>,
    /// `b` (length `k_n k_m`).
    pub linear: Array1<f64>,
}

impl Quadratic {
    /// The zero form for a `k_n × k_m` map.
    pub fn zeros(k_n: usize, k_m: usize) -> Self {
        let size = k_n * k_m;
        Self {
            k_n,
            k_m,
            hessian: Array2::zeros((size, size)),
            linear: Array1::zeros(size),
        }
    }

    /// The `k_m × k_m` block of `H` coupling row `i` of `C` with row `p`.
    pub fn block_mut(&mut self, i: usize, p: usize) -> ndarray::ArrayViewMut2<'_, f64> {
        let k = self.k_m;
        self.hessian
            .slice_mut(s![i * k..(i + 1) * k, p * k..(p + 1) * k])
    }

    /// `self += weight · rows` (a row-separable form is block diagonal).
    pub fn add_rows(&mut self, weight: f64, rows: &RowQuadratic) {
        for i in 0..self.k_n {
            let mut block = self.block_mut(i, i);
            block.scaled_add(weight, &rows.shared);
            for (j, &d) in rows.diagonal.row(i).iter().enumerate() {
                block[[j, j]] += weight * d;
            }
        }
        for (b, &l) in self.linear.iter_mut().zip(rows.linear.iter()) {
            *b += weight * l;
        }
    }

    /// `xᵀ H x − 2 bᵀ x` at `c` (the energy up to its constant).
    pub fn value(&self, c: ArrayView2<'_, f64>) -> f64 {
        let x: Array1<f64> = c.iter().copied().collect();
        x.dot(&self.hessian.dot(&x)) - 2.0 * self.linear.dot(&x)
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
