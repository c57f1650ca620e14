//! A weighted sum of energy terms and its three solvers: the row-wise closed form, the direct
//! solve of the full quadratic form and L-BFGS.

use ndarray::{Array2, ArrayView2, Axis};

use crate::dense::spd_solve;
use crate::energy::{Energy, Quadratic, RowQuadratic};
use crate::error::FmapError;
use crate::lbfgs::{lbfgs, LbfgsOptions, LbfgsReport};

/// The energy `Σ_t w_t E_t(C)` over maps `C` of shape `k_n × k_m`.
pub struct FmapProblem {
    k_n: usize,
    k_m: usize,
    terms: Vec<(f64, Box<dyn Energy>)>,
}

/// Largest number of entries of `C` (`k_n k_m`) for which [`FmapProblem::solve`] factors
/// the full quadratic form (50 × 50: a 2500 × 2500 Cholesky, 50 MB); larger maps use L-BFGS.
pub const DIRECT_MAX_UNKNOWNS: usize = 2500;

/// Which solver [`FmapProblem::solve`] used.
#[derive(Debug, Clone, PartialEq)]
pub enum SolveMethod {
    /// Every term was row-separable: one `k_m × k_m` linear system per row of C.
    ClosedForm,
    /// Every term was quadratic: one `k_n k_m × k_n k_m` system for all of C.
    Direct,
    /// L-BFGS (warm-started from the closed form of the separable terms when it exists).
    Lbfgs(LbfgsReport),
}

impl FmapProblem {
    /// An empty problem for `k_n × k_m` maps.
    pub fn new(k_n: usize, k_m: usize) -> Self {
        Self {
            k_n,
            k_m,
            terms: Vec::new(),
        }
    }

    /// Adds `weight · term`; the term's shape must be `k_n × k_m`, the weight finite and
    /// non-negative.
    pub fn add(
        &mut self,
        weight: f64,
        term: impl Energy + 'static,
    ) -> Result<&mut Self, FmapError> {
        if term.shape() != (self.k_n, self.k_m) {
            return Err(FmapError::DimensionMismatch(format!(
                "term of shape {:?} added to a {}×{} problem",
                term.shape(),
                self.k_n,
                self.k_m
            )));
        }
        if !(weight.is_finite() && weight >= 0.0) {
            return Err(FmapError::InvalidParameter(format!("term weight {weight}")));
        }
        self.terms.push((weight, Box::new(term)));
        Ok(self)
    }

    /// `(k_n, k_m)`.
    pub fn shape(&self) -> (usize, usize) {
        (self.k_n, self.k_m)
    }

    /// The energy at `c`.
    pub fn value(&self, c: ArrayView2<'_, f64>) -> f64 {
        self.terms.iter().map(|(w, t)| w * t.value(c)).sum()
    }

    /// The gradient at `c`.
    pub fn gradient(&self, c: ArrayView2<'_, f64>) -> Array2<f64> {
        let mut g = Array2::zeros((self.k_n, self.k_m));
        for (w, t) in &self.terms {
            g.scaled_add(*w, &t.gradient(c));
        }
        g
    }

    /// Whether every term has a closed form.
    pub fn is_separable(&self) -> bool {
        self.terms.iter().all(|(_, t)| t.row_quadratic().is_some())
    }

    /// The exact minimizer when every term is row-separable: row `i` of C solves
    /// `(S + diag(D_i)) c_i = L_i` (see [`RowQuadratic`]).
    pub fn closed_form(&self) -> Result<Array2<f64>, FmapError> {
        if self.terms.is_empty() {
            return Err(FmapError::Empty);
        }
        let mut total = RowQuadratic::zeros(self.k_n, self.k_m);
        for (index, (w, t)) in self.terms.iter().enumerate() {
            let q = t.row_quadratic().ok_or(FmapError::NoClosedForm(index))?;
            total.add_scaled(*w, &q);
        }
        solve_rows(&total)
    }

    /// L-BFGS from `init` (zeros when `None`).
    pub fn lbfgs(
        &self,
        init: Option<ArrayView2<'_, f64>>,
        options: &LbfgsOptions,
    ) -> Result<(Array2<f64>, LbfgsReport), FmapError> {
        if self.terms.is_empty() {
            return Err(FmapError::Empty);
        }
        let shape = (self.k_n, self.k_m);
        let x0 = match init {
            Some(c) if c.dim() != shape => {
                return Err(FmapError::DimensionMismatch(format!(
                    "initial map {:?}, problem {:?}",
                    c.dim(),
                    shape
                )))
            }
            Some(c) => c.iter().copied().collect(),
            None => vec![0.0; self.k_n * self.k_m],
        };
        let objective = |x: &[f64]| {
            let c = ArrayView2::from_shape(shape, x).expect("length k_n·k_m");
            (self.value(c), self.gradient(c).iter().copied().collect())
        };
        let report = lbfgs(objective, x0, options);
        if !report.value.is_finite() {
            return Err(FmapError::NonFinite("energy during L-BFGS"));
        }
        let c = Array2::from_shape_vec(shape, report.x.clone()).expect("length k_n·k_m");
        Ok((c, report))
    }

    /// L-BFGS warm-started from the closed form of the separable terms alone (from zeros
    /// when there is none or its system is singular).
    pub fn lbfgs_from_separable(
        &self,
        options: &LbfgsOptions,
    ) -> Result<(Array2<f64>, LbfgsReport), FmapError> {
        let init = self.closed_form_of_separable_terms();
        self.lbfgs(init.as_ref().map(|c| c.view()), options)
    }

    /// The closed-form minimizer of the row-separable terms alone (L-BFGS's start), `None`
    /// when there is none or its system is singular.
    fn closed_form_of_separable_terms(&self) -> Option<Array2<f64>> {
        let mut separable = RowQuadratic::zeros(self.k_n, self.k_m);
        let mut any = false;
        for (w, t) in &self.terms {
            if let Some(q) = t.row_quadratic() {
                separable.add_scaled(*w, &q);
                any = true;
            }
        }
        any.then(|| solve_rows(&separable).ok()).flatten()
    }

    /// The whole energy as one quadratic form in the entries of `C`, when every term is
    /// quadratic (every built-in term is).
    pub fn quadratic(&self) -> Option<Quadratic> {
        let mut form = Quadratic::zeros(self.k_n, self.k_m);
        self.terms
            .iter()
            .all(|(w, t)| t.add_quadratic(*w, &mut form))
            .then_some(form)
    }

    /// The exact minimizer of a quadratic energy: `H x = b` for the row-major vector `x` of
    /// `C` (one `k_n k_m × k_n k_m` Cholesky factorization).
    pub fn direct(&self) -> Result<Array2<f64>, FmapError> {
        if self.terms.is_empty() {
            return Err(FmapError::Empty);
        }
        let form = self.quadratic().ok_or_else(|| {
            FmapError::InvalidParameter("the direct solver needs quadratic terms only".into())
        })?;
        let x = spd_solve(form.hessian.view(), form.linear.view().insert_axis(Axis(1)))
            .ok_or(FmapError::SingularEnergy)?;
        Ok(
            Array2::from_shape_vec((self.k_n, self.k_m), x.into_raw_vec_and_offset().0)
                .expect("length k_n·k_m"),
        )
    }

    /// The closed form when every term allows it; else the direct solver when every term is
    /// quadratic and `C` has at most [`DIRECT_MAX_UNKNOWNS`] entries (and the system is
    /// regular); else L-BFGS (warm-started from the closed form of the separable terms
    /// alone when that system is regular).
    pub fn solve(&self, options: &LbfgsOptions) -> Result<(Array2<f64>, SolveMethod), FmapError> {
        if self.is_separable() {
            return Ok((self.closed_form()?, SolveMethod::ClosedForm));
        }
        if self.k_n * self.k_m <= DIRECT_MAX_UNKNOWNS {
            if let Ok(c) = self.direct() {
                return Ok((c, SolveMethod::Direct));
            }
        }
        let (c, report) = self.lbfgs_from_separable(options)?;
        Ok((c, SolveMethod::Lbfgs(report)))
    }
}

/// Solves `(S + diag(D_i)) c_i = L_i` for every row `i` by Cholesky; a pivot below
/// `1e-12 ·` the largest diagonal entry marks the system as singular.
fn solve_rows(q: &RowQuadratic) -> Result<Array2<f64>, FmapError> {
    let (k_n, k_m) = q.diagonal.dim();
    let mut c = Array2::zeros((k_n, k_m));
    for i in 0..k_n {
        let mut system = q.shared.clone();
        for j in 0..k_m {
            system[[j, j]] += q.diagonal[[i, j]];
        }
        let rhs = q.linear.row(i).insert_axis(Axis(1));
        let row = spd_solve(system.view(), rhs).ok_or(FmapError::Singular { row: i })?;
        c.row_mut(i).assign(&row.column(0));
    }
    Ok(c)
}
