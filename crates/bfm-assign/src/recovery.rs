//! The point-map recovery plug-in trait and the checks every method shares.

use bfm_mesh::PointMap;
use ndarray::{Array2, ArrayView2};

use crate::error::AssignError;

/// Recovers a point map `T: N → M` from the spectral embeddings of both shapes and a
/// functional map.
///
/// Arguments: `phi_m` (`n_M × k_M`) and `phi_n` (`n_N × k_N`) are the basis functions used
/// (typically the first columns of each eigenbasis), `c` (`k_N × k_M`) maps coefficients on
/// M to coefficients on N. The result has one entry per vertex of N: `t.target(i)` is the
/// vertex of M matched to vertex `i` of N, and its target is M (`t.n_target()` = `n_M`).
/// An implementation computing plain indices wraps them once with
/// [`PointMap::from_indices`], whose error converts into [`AssignError::PointMap`].
pub trait PointMapRecovery: Sync {
    /// Short name (`nn`, `exact`, `balanced`).
    fn name(&self) -> &'static str;

    /// The point map `T: N → M`.
    fn recover(
        &self,
        phi_m: ArrayView2<'_, f64>,
        phi_n: ArrayView2<'_, f64>,
        c: ArrayView2<'_, f64>,
    ) -> Result<PointMap, AssignError>;
}

/// Checks shapes and finiteness; returns the target embedding `Φ_M Cᵀ` (`n_M × k_N`), whose
/// rows are compared with the rows of `Φ_N` (the queries): vertex `i` of N goes near the
/// vertex `v` of M whose delta function, carried to N by `C`, has coefficients closest to
/// those of `δ_i`. This is the step of ZoomOut (Melzi et al. 2019) and pyFM's `FM_to_p2p`;
/// it equals comparing `Φ_N C` with `Φ_M` when `C` is orthogonal, and is more accurate
/// when it is not (e.g. the rectangular or shrinking maps of ZoomOut's iterations).
///
/// Every built-in [`PointMapRecovery`] starts from it; a new method can too, and gets the
/// same errors for mismatched sizes, empty shapes and non-finite entries.
pub fn target_embedding(
    phi_m: ArrayView2<'_, f64>,
    phi_n: ArrayView2<'_, f64>,
    c: ArrayView2<'_, f64>,
) -> Result<Array2<f64>, AssignError> {
    if phi_m.nrows() == 0 || phi_n.nrows() == 0 {
        return Err(AssignError::Empty("a shape has no vertex"));
    }
    if phi_m.ncols() == 0 || phi_n.ncols() == 0 {
        return Err(AssignError::Empty("an embedding has no basis function"));
    }
    if c.dim() != (phi_n.ncols(), phi_m.ncols()) {
        return Err(AssignError::DimensionMismatch(format!(
            "C is {}×{}, expected k_N × k_M = {}×{}",
            c.nrows(),
            c.ncols(),
            phi_n.ncols(),
            phi_m.ncols()
        )));
    }
    for (a, what) in [
        (phi_m, "basis of M"),
        (phi_n, "basis of N"),
        (c, "functional map"),
    ] {
        if !all_finite(a) {
            return Err(AssignError::NonFinite(what));
        }
    }
    Ok(bfm_spectral::par_dot(phi_m, c.t()))
}

/// Whether every entry of `a` is finite. Row by row, without stopping early, so that the
/// test vectorizes: the recoveries run it on both embeddings at every ZoomOut iteration,
/// where the element-wise iterator over a column slice cost as much as the product.
pub(crate) fn all_finite(a: ArrayView2<'_, f64>) -> bool {
    let finite = |values: &[f64]| values.iter().fold(true, |ok, v| ok & v.is_finite());
    a.rows().into_iter().all(|row| match row.as_slice() {
        Some(values) => finite(values),
        None => row.iter().all(|v| v.is_finite()),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::s;

    #[test]
    fn all_finite_finds_a_bad_entry_in_any_layout() {
        let mut a = Array2::from_shape_fn((7, 5), |(i, j)| (i * 5 + j) as f64);
        assert!(all_finite(a.view()));
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            a[[4, 3]] = bad;
            // Contiguous rows, a column slice (rows contiguous, strided apart), the
            // transpose (no contiguous row) and a slice that leaves the entry out.
            assert!(!all_finite(a.view()));
            assert!(!all_finite(a.slice(s![.., 1..4])));
            assert!(!all_finite(a.t()));
            assert!(all_finite(a.slice(s![.., ..3])));
            a[[4, 3]] = 0.0;
        }
        assert!(all_finite(Array2::<f64>::zeros((0, 3)).view()));
    }
}
