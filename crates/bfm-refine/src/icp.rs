//! Orthogonal ICP refinement (Ovsjanikov et al. 2012).

use bfm_assign::PointMapRecovery;
use bfm_fmap::Basis;
use ndarray::{Array2, ArrayView2};

use crate::domain::{check_start, Domain};
use crate::error::RefineError;
use crate::subsample::{orthogonalize, Subsample};
use crate::Refined;

/// ICP in the spectral domain: alternate a point map from `C` and the nearest orthonormal
/// map (`U Vᵀ` of the SVD) of the map it induces, at fixed size, until the point map
/// stops changing or `iterations` rounds have run.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Icp {
    /// Maximum number of rounds.
    pub iterations: usize,
    /// Iterate on these vertices only (the final point map is on all vertices).
    pub subsample: Option<Subsample>,
}

impl Default for Icp {
    fn default() -> Self {
        Self {
            iterations: 10,
            subsample: None,
        }
    }
}

impl Icp {
    /// Refines `c` (`k_n × k_m`); the result has the same size.
    pub fn refine<BM, BN, R>(
        &self,
        basis_m: &BM,
        basis_n: &BN,
        c: ArrayView2<'_, f64>,
        recovery: &R,
    ) -> Result<Refined, RefineError>
    where
        BM: Basis + ?Sized,
        BN: Basis + ?Sized,
        R: PointMapRecovery + ?Sized,
    {
        check_start(basis_m, basis_n, c)?;
        let domain = Domain::new(basis_m, basis_n, self.subsample.as_ref())?;
        let (k_n, k_m) = c.dim();
        let mut c: Array2<f64> = c.to_owned();
        let mut previous = None;
        let mut iterations = 0;
        for _ in 0..self.iterations {
            let t = domain.pointmap(recovery, c.view())?;
            if previous.as_ref() == Some(&t) {
                break;
            }
            c = orthogonalize(domain.fmap(&t, k_n, k_m)?.view())?;
            previous = Some(t);
            iterations += 1;
        }
        let full = Domain::new(basis_m, basis_n, None)?;
        let t = full.pointmap(recovery, c.view())?;
        Ok(Refined { c, t, iterations })
    }
}
