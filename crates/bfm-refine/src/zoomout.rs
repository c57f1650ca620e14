//! ZoomOut (Melzi et al. 2019): spectral upsampling of a functional map.

use bfm_assign::PointMapRecovery;
use bfm_fmap::Basis;
use ndarray::{Array2, ArrayView2};

use crate::domain::{check_growth, Domain};
use crate::error::RefineError;
use crate::subsample::Subsample;
use crate::Refined;

/// ZoomOut: from `C` of size `k_n × k_m`, repeatedly recover a point map and compute the
/// map it induces with `step` more functions on each side (capped at `k_final`), until both
/// sizes reach `k_final`; the result is `k_final × k_final` with its point map.
///
/// pyFM's `zoomout_refine(FM, nit, step)` corresponds to `k_final = k + nit · step`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ZoomOut {
    /// Final size of the map (at most the size of both bases).
    pub k_final: usize,
    /// Functions added per iteration (≥ 1).
    pub step: usize,
    /// Iterate on these vertices only (the final point map is on all vertices).
    pub subsample: Option<Subsample>,
}

impl ZoomOut {
    /// Refines `c` up to `k_final × k_final`, with the final point map on all vertices.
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
        let (c, iterations) = self.iterate(basis_m, basis_n, c, recovery)?;
        let full = Domain::new(basis_m, basis_n, None)?;
        let t = full.pointmap(recovery, c.view())?;
        Ok(Refined { c, t, iterations })
    }

    /// The `k_final × k_final` map of [`ZoomOut::refine`] without its final point map (the
    /// iterations only touch the subsample, so this is much cheaper when one is set).
    pub fn upsample<BM, BN, R>(
        &self,
        basis_m: &BM,
        basis_n: &BN,
        c: ArrayView2<'_, f64>,
        recovery: &R,
    ) -> Result<Array2<f64>, RefineError>
    where
        BM: Basis + ?Sized,
        BN: Basis + ?Sized,
        R: PointMapRecovery + ?Sized,
    {
        Ok(self.iterate(basis_m, basis_n, c, recovery)?.0)
    }

    /// The iterations: the final map and their count.
    fn iterate<BM, BN, R>(
        &self,
        basis_m: &BM,
        basis_n: &BN,
        c: ArrayView2<'_, f64>,
        recovery: &R,
    ) -> Result<(Array2<f64>, usize), RefineError>
    where
        BM: Basis + ?Sized,
        BN: Basis + ?Sized,
        R: PointMapRecovery + ?Sized,
    {
        check_growth(basis_m, basis_n, c, self.k_final, self.step, "ZoomOut")?;
        let domain = Domain::new(basis_m, basis_n, self.subsample.as_ref())?;
        let mut c: Array2<f64> = c.to_owned();
        let mut iterations = 0;
        while c.nrows() < self.k_final || c.ncols() < self.k_final {
            let t = domain.pointmap(recovery, c.view())?;
            let k_n = (c.nrows() + self.step).min(self.k_final);
            let k_m = (c.ncols() + self.step).min(self.k_final);
            c = domain.fmap(&t, k_n, k_m)?;
            iterations += 1;
        }
        Ok((c, iterations))
    }
}
