//! The standard energy terms: descriptor preservation, Laplacian commutativity and
//! commutativity with general operators (descriptor multiplication, orientation).

use bfm_spectral::Basis;
use ndarray::{Array1, Array2, ArrayView1, ArrayView2, Axis};

use crate::energy::{Energy, Quadratic, RowQuadratic};
use crate::error::FmapError;

/// Descriptor preservation `‖C A − B‖²`: `A` (`k_m × d`) and `B` (`k_n × d`) hold, column by
/// column, the spectral coefficients of corresponding descriptor functions on M and N.
#[derive(Debug, Clone, PartialEq)]
pub struct DescriptorPreservation {
    a: Array2<f64>,
    b: Array2<f64>,
}

impl DescriptorPreservation {
    /// From coefficient matrices `a` (`k_m × d`) and `b` (`k_n × d`).
    pub fn new(a: Array2<f64>, b: Array2<f64>) -> Result<Self, FmapError> {
        if a.ncols() != b.ncols() {
            return Err(FmapError::DimensionMismatch(format!(
                "{} descriptors on M, {} on N",
                a.ncols(),
                b.ncols()
            )));
        }
        check_finite(a.view(), "descriptor coefficients on M")?;
        check_finite(b.view(), "descriptor coefficients on N")?;
        Ok(Self { a, b })
    }

    /// Projects descriptor values (`n_M × d` and `n_N × d`, column `j` of both being
    /// corresponding functions) onto the first `k_m` / `k_n` functions of the bases (the
    /// sizes in the order of `C`'s shape, `k_n × k_m`).
    pub fn from_descriptors<BM: Basis + ?Sized, BN: Basis + ?Sized>(
        basis_m: &BM,
        basis_n: &BN,
        f_m: ArrayView2<'_, f64>,
        f_n: ArrayView2<'_, f64>,
        k_n: usize,
        k_m: usize,
    ) -> Result<Self, FmapError> {
        let a = basis_m.project(f_m)?;
        let b = basis_n.project(f_n)?;
        check_k(k_m, a.nrows(), "M")?;
        check_k(k_n, b.nrows(), "N")?;
        Self::new(
            a.slice_axis(Axis(0), (..k_m).into()).to_owned(),
            b.slice_axis(Axis(0), (..k_n).into()).to_owned(),
        )
    }
}

impl Energy for DescriptorPreservation {
    fn shape(&self) -> (usize, usize) {
        (self.b.nrows(), self.a.nrows())
    }

    fn value(&self, c: ArrayView2<'_, f64>) -> f64 {
        (&c.dot(&self.a) - &self.b).iter().map(|r| r * r).sum()
    }

    fn gradient(&self, c: ArrayView2<'_, f64>) -> Array2<f64> {
        let residual = &c.dot(&self.a) - &self.b;
        residual.dot(&self.a.t()) * 2.0
    }

    fn row_quadratic(&self) -> Option<RowQuadratic> {
        let (k_n, k_m) = self.shape();
        Some(RowQuadratic {
            shared: self.a.dot(&self.a.t()),
            diagonal: Array2::zeros((k_n, k_m)),
            linear: self.b.dot(&self.a.t()),
        })
    }
}

/// How eigenvalues are scaled before entering [`LaplacianCommutativity`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum EigenvalueScaling {
    /// Both spectra divided by the largest eigenvalue used (over M and N together), so that
    /// the term's weight does not depend on the size or resolution of the shapes (the
    /// normalization pyFM applies).
    #[default]
    MaxEigenvalue,
    /// Raw eigenvalues.
    None,
}

/// Laplacian commutativity `‖C Λ_M − Λ_N C‖² = Σ_ij C_ij² (μ_j − ν_i)²` with `μ` the
/// eigenvalues of M (`k_m`) and `ν` those of N (`k_n`), after [`EigenvalueScaling`].
#[derive(Debug, Clone, PartialEq)]
pub struct LaplacianCommutativity {
    /// `(μ_j − ν_i)²`, `k_n × k_m`.
    weights: Array2<f64>,
}

impl LaplacianCommutativity {
    /// From the first `k_m` eigenvalues of M and `k_n` of N.
    pub fn new(
        eigenvalues_m: &[f64],
        eigenvalues_n: &[f64],
        scaling: EigenvalueScaling,
    ) -> Result<Self, FmapError> {
        if eigenvalues_m.is_empty() || eigenvalues_n.is_empty() {
            return Err(FmapError::DimensionMismatch("empty spectrum".into()));
        }
        let all = eigenvalues_m.iter().chain(eigenvalues_n);
        if all.clone().any(|v| !v.is_finite()) {
            return Err(FmapError::NonFinite("eigenvalues"));
        }
        let scale = match scaling {
            EigenvalueScaling::None => 1.0,
            EigenvalueScaling::MaxEigenvalue => {
                let max = all.fold(0.0f64, |m, v| m.max(v.abs()));
                if max > 0.0 {
                    1.0 / max
                } else {
                    1.0
                }
            }
        };
        let weights =
            Array2::from_shape_fn((eigenvalues_n.len(), eigenvalues_m.len()), |(i, j)| {
                let d = (eigenvalues_m[j] - eigenvalues_n[i]) * scale;
                d * d
            });
        Ok(Self { weights })
    }

    /// From the first `k_m` / `k_n` eigenvalues of two bases (the sizes in the order of
    /// `C`'s shape, `k_n × k_m`).
    pub fn from_bases<BM: Basis + ?Sized, BN: Basis + ?Sized>(
        basis_m: &BM,
        basis_n: &BN,
        k_n: usize,
        k_m: usize,
        scaling: EigenvalueScaling,
    ) -> Result<Self, FmapError> {
        check_k(k_m, basis_m.k(), "M")?;
        check_k(k_n, basis_n.k(), "N")?;
        Self::new(
            &basis_m.eigenvalues()[..k_m],
            &basis_n.eigenvalues()[..k_n],
            scaling,
        )
    }
}

impl Energy for LaplacianCommutativity {
    fn shape(&self) -> (usize, usize) {
        self.weights.dim()
    }

    fn value(&self, c: ArrayView2<'_, f64>) -> f64 {
        c.iter().zip(&self.weights).map(|(x, w)| w * x * x).sum()
    }

    fn gradient(&self, c: ArrayView2<'_, f64>) -> Array2<f64> {
        &c * &self.weights * 2.0
    }

    fn row_quadratic(&self) -> Option<RowQuadratic> {
        let (k_n, k_m) = self.shape();
        Some(RowQuadratic {
            shared: Array2::zeros((k_m, k_m)),
            diagonal: self.weights.clone(),
            linear: Array2::zeros((k_n, k_m)),
        })
    }
}

/// Commutativity with a pair of operators: `‖C X − Y C‖²` for `X` acting on coefficients
/// of M (`k_m × k_m`) and `Y` on coefficients of N (`k_n × k_n`). With
/// [`multiplication_operator`]s this is descriptor commutativity (Nogneng & Ovsjanikov
/// 2017); with [`crate::orientation_operator`]s it is the orientation-preserving term of
/// Ren et al. 2018.
#[derive(Debug, Clone, PartialEq)]
pub struct OperatorCommutativity {
    x: Array2<f64>,
    y: Array2<f64>,
}

impl OperatorCommutativity {
    /// From `x` (`k_m × k_m`, operator on M) and `y` (`k_n × k_n`, operator on N).
    pub fn new(x: Array2<f64>, y: Array2<f64>) -> Result<Self, FmapError> {
        if !x.is_square() || !y.is_square() {
            return Err(FmapError::DimensionMismatch(format!(
                "operators must be square, got {:?} and {:?}",
                x.dim(),
                y.dim()
            )));
        }
        check_finite(x.view(), "operator on M")?;
        check_finite(y.view(), "operator on N")?;
        Ok(Self { x, y })
    }

    fn residual(&self, c: ArrayView2<'_, f64>) -> Array2<f64> {
        c.dot(&self.x) - self.y.dot(&c)
    }
}

impl Energy for OperatorCommutativity {
    fn shape(&self) -> (usize, usize) {
        (self.y.nrows(), self.x.nrows())
    }

    fn value(&self, c: ArrayView2<'_, f64>) -> f64 {
        self.residual(c).iter().map(|r| r * r).sum()
    }

    fn gradient(&self, c: ArrayView2<'_, f64>) -> Array2<f64> {
        let r = self.residual(c);
        (r.dot(&self.x.t()) - self.y.t().dot(&r)) * 2.0
    }

    /// With `x = vec(C)` row-major, `vec(C X − Y C) = (I ⊗ Xᵀ − Y ⊗ I) x`, so
    /// `H = I ⊗ X Xᵀ − Y ⊗ X − Yᵀ ⊗ Xᵀ + Yᵀ Y ⊗ I` and `b = 0`.
    fn add_quadratic(&self, weight: f64, form: &mut Quadratic) -> bool {
        let (x, y) = (&self.x, &self.y);
        let xxt = x.dot(&x.t());
        let yty = y.t().dot(y);
        for i in 0..y.nrows() {
            for p in 0..y.nrows() {
                let mut block = form.block_mut(i, p);
                block.scaled_add(-weight * y[[i, p]], x);
                block.scaled_add(-weight * y[[p, i]], &x.t());
                block.diag_mut().mapv_inplace(|v| v + weight * yty[[i, p]]);
                if i == p {
                    block.scaled_add(weight, &xxt);
                }
            }
        }
        true
    }
}

/// The multiplication operator `g ↦ f·g` of a function `f` (length `n`) in the first `k`
/// functions of `basis`: `Φᵀ M diag(f) Φ` (`k × k`).
pub fn multiplication_operator<B: Basis + ?Sized>(
    basis: &B,
    f: ArrayView1<'_, f64>,
    k: usize,
) -> Result<Array2<f64>, FmapError> {
    check_k(k, basis.k(), "the basis")?;
    if f.len() != basis.n() {
        return Err(FmapError::DimensionMismatch(format!(
            "function has {} values, the basis {} vertices",
            f.len(),
            basis.n()
        )));
    }
    check_finite(f.insert_axis(Axis(1)), "descriptor function")?;
    let phi = basis.eigenvectors();
    let phi = phi.slice_axis(Axis(1), (..k).into());
    let f: Array1<f64> = f.to_owned();
    let scaled = &phi * &f.insert_axis(Axis(1));
    Ok(basis.project_first(scaled.view(), k)?)
}

pub(crate) fn check_k(k: usize, available: usize, what: &str) -> Result<(), FmapError> {
    if k == 0 || k > available {
        return Err(FmapError::DimensionMismatch(format!(
            "k = {k} requested, {what} has {available} basis functions"
        )));
    }
    Ok(())
}

pub(crate) fn check_finite(a: ArrayView2<'_, f64>, what: &'static str) -> Result<(), FmapError> {
    if a.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(FmapError::NonFinite(what))
    }
}
