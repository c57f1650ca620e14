//! Where a refinement iterates: all vertices (mass-weighted maps) or a vertex subsample
//! (unweighted least squares on the samples).

use bfm_assign::PointMapRecovery;
use bfm_fmap::{fmap_from_pointmap, least_squares_fmap_with_gram, Basis};
use bfm_mesh::PointMap;
use ndarray::{s, Array2, ArrayView2, Axis};

use crate::error::RefineError;
use crate::subsample::Subsample;

pub(crate) enum Domain<'a, BM: Basis + ?Sized, BN: Basis + ?Sized> {
    Full {
        basis_m: &'a BM,
        basis_n: &'a BN,
    },
    Sampled {
        phi_m: Array2<f64>,
        phi_n: Array2<f64>,
        /// `phi_nᵀ phi_n`, whose leading blocks every least-squares fit uses.
        gram_n: Array2<f64>,
    },
}

impl<'a, BM: Basis + ?Sized, BN: Basis + ?Sized> Domain<'a, BM, BN> {
    pub(crate) fn new(
        basis_m: &'a BM,
        basis_n: &'a BN,
        subsample: Option<&Subsample>,
    ) -> Result<Self, RefineError> {
        let Some(sample) = subsample else {
            return Ok(Domain::Full { basis_m, basis_n });
        };
        for (set, n, what) in [(&sample.m, basis_m.n(), "M"), (&sample.n, basis_n.n(), "N")] {
            if set.is_empty() {
                return Err(RefineError::InvalidParameter(format!(
                    "empty subsample of {what}"
                )));
            }
            if let Some(&v) = set.iter().find(|&&v| v >= n) {
                return Err(RefineError::DimensionMismatch(format!(
                    "subsample vertex {v} of {what}, which has {n} vertices"
                )));
            }
        }
        let phi_n = basis_n.eigenvectors().select(Axis(0), &sample.n);
        Ok(Domain::Sampled {
            phi_m: basis_m.eigenvectors().select(Axis(0), &sample.m),
            gram_n: bfm_spectral::par_dot_tn(phi_n.view(), phi_n.view()),
            phi_n,
        })
    }

    /// The first `k_m` / `k_n` columns of the embeddings of the domain.
    pub(crate) fn embeddings(
        &self,
        k_m: usize,
        k_n: usize,
    ) -> (ArrayView2<'_, f64>, ArrayView2<'_, f64>) {
        match self {
            Domain::Full { basis_m, basis_n } => (
                basis_m.eigenvectors().slice_move(s![.., ..k_m]),
                basis_n.eigenvectors().slice_move(s![.., ..k_n]),
            ),
            Domain::Sampled { phi_m, phi_n, .. } => {
                (phi_m.slice(s![.., ..k_m]), phi_n.slice(s![.., ..k_n]))
            }
        }
    }

    /// The point map of the domain (indices into the domain's vertices of M) for `c`.
    pub(crate) fn pointmap<R: PointMapRecovery + ?Sized>(
        &self,
        recovery: &R,
        c: ArrayView2<'_, f64>,
    ) -> Result<PointMap, RefineError> {
        let (phi_m, phi_n) = self.embeddings(c.ncols(), c.nrows());
        Ok(recovery.recover(phi_m, phi_n, c)?)
    }

    /// The `k_n × k_m` functional map of a point map of the domain.
    pub(crate) fn fmap(
        &self,
        t: &PointMap,
        k_n: usize,
        k_m: usize,
    ) -> Result<Array2<f64>, RefineError> {
        match self {
            Domain::Full { basis_m, basis_n } => {
                Ok(fmap_from_pointmap(*basis_m, *basis_n, t, k_n, k_m)?)
            }
            Domain::Sampled {
                phi_m,
                phi_n,
                gram_n,
            } => {
                let rows: Vec<usize> = t.iter().collect();
                let pulled = phi_m.slice(s![.., ..k_m]).select(Axis(0), &rows);
                Ok(least_squares_fmap_with_gram(
                    gram_n.slice(s![..k_n, ..k_n]),
                    phi_n.slice(s![.., ..k_n]),
                    pulled.view(),
                )?)
            }
        }
    }
}

/// Checks a starting map against the bases.
pub(crate) fn check_start<BM: Basis + ?Sized, BN: Basis + ?Sized>(
    basis_m: &BM,
    basis_n: &BN,
    c: ArrayView2<'_, f64>,
) -> Result<(), RefineError> {
    let (k_n, k_m) = c.dim();
    if k_n == 0 || k_m == 0 || k_n > basis_n.k() || k_m > basis_m.k() {
        return Err(RefineError::DimensionMismatch(format!(
            "C is {k_n}×{k_m}, the bases have {} (N) and {} (M) functions",
            basis_n.k(),
            basis_m.k()
        )));
    }
    if c.iter().any(|v| !v.is_finite()) {
        return Err(RefineError::InvalidParameter(
            "C has non-finite entries".into(),
        ));
    }
    Ok(())
}

/// Checks a ZoomOut's start and its growth (`name` names the refinement in the errors):
/// `c` fits the bases, `step ≥ 1`, and `k_final` lies between the size of `c` and the
/// bases' sizes.
pub(crate) fn check_growth<BM: Basis + ?Sized, BN: Basis + ?Sized>(
    basis_m: &BM,
    basis_n: &BN,
    c: ArrayView2<'_, f64>,
    k_final: usize,
    step: usize,
    name: &str,
) -> Result<(), RefineError> {
    check_start(basis_m, basis_n, c)?;
    if step == 0 {
        return Err(RefineError::InvalidParameter(format!(
            "{name} step must be at least 1"
        )));
    }
    let (k_n0, k_m0) = c.dim();
    if k_final < k_n0.max(k_m0) || k_final > basis_m.k().min(basis_n.k()) {
        return Err(RefineError::DimensionMismatch(format!(
            "k_final = {k_final} must lie between the size of C ({k_n0}×{k_m0}) and the bases' sizes ({}, {})",
            basis_m.k(),
            basis_n.k()
        )));
    }
    Ok(())
}
