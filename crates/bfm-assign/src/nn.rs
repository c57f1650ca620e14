//! Nearest neighbour in the spectral embedding.

use bfm_mesh::PointMap;
use ndarray::{Array2, ArrayView2};

use crate::brute::Rows;
use crate::error::AssignError;
use crate::recovery::{all_finite, target_embedding, PointMapRecovery};
use crate::search::{nearest_rows, nearest_rows_of, Search};

/// Each vertex `i` of N goes to the vertex `v` of M minimizing `‖(Φ_M Cᵀ)[v] − Φ_N[i]‖`
/// (ZoomOut's step, pyFM's `FM_to_p2p`): exact, in parallel.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct NearestNeighbor {
    /// The search strategy.
    pub search: Search,
}

impl PointMapRecovery for NearestNeighbor {
    fn name(&self) -> &'static str {
        "nn"
    }

    fn recover(
        &self,
        phi_m: ArrayView2<'_, f64>,
        phi_n: ArrayView2<'_, f64>,
        c: ArrayView2<'_, f64>,
    ) -> Result<PointMap, AssignError> {
        let targets = target_embedding(phi_m, phi_n, c)?;
        let t = nearest_rows(targets.view(), phi_n, self.search);
        Ok(PointMap::from_indices(t, phi_m.nrows())?)
    }
}

/// [`NearestNeighbor`] in the spectral embedding extended by per-vertex feature columns:
/// vertex `i` of N goes to the vertex `v` of M minimizing
/// `‖(Φ_M Cᵀ)[v] − Φ_N[i]‖² + ‖F_M[v] − F_N[i]‖²`.
///
/// The features (the same `f` quantities on both shapes, scaled by the caller to weigh
/// against the embedding) carry what the spectral embedding cannot: the pipeline passes the
/// extrinsic shell detail, which tells the front of a body from its back. The rows of the
/// features are the rows of the embeddings the recovery is given (all vertices, or a
/// subsample in the same order).
#[derive(Debug, Clone, PartialEq)]
pub struct AugmentedNearestNeighbor {
    /// Features of M (`n_M × f`).
    pub features_m: Array2<f64>,
    /// Features of N (`n_N × f`).
    pub features_n: Array2<f64>,
    /// The search strategy.
    pub search: Search,
}

impl PointMapRecovery for AugmentedNearestNeighbor {
    fn name(&self) -> &'static str {
        "nn+features"
    }

    fn recover(
        &self,
        phi_m: ArrayView2<'_, f64>,
        phi_n: ArrayView2<'_, f64>,
        c: ArrayView2<'_, f64>,
    ) -> Result<PointMap, AssignError> {
        let (fm, fn_) = (&self.features_m, &self.features_n);
        if fm.nrows() != phi_m.nrows() || fn_.nrows() != phi_n.nrows() || fm.ncols() != fn_.ncols()
        {
            return Err(AssignError::DimensionMismatch(format!(
                "features {}×{} and {}×{} for embeddings of {} and {} rows",
                fm.nrows(),
                fm.ncols(),
                fn_.nrows(),
                fn_.ncols(),
                phi_m.nrows(),
                phi_n.nrows()
            )));
        }
        if !(all_finite(fm.view()) && all_finite(fn_.view())) {
            return Err(AssignError::NonFinite("features"));
        }
        let targets = target_embedding(phi_m, phi_n, c)?;
        let t = nearest_rows_of(
            Rows::with_tail(targets.view(), fm.view()),
            Rows::with_tail(phi_n, fn_.view()),
            self.search,
        );
        Ok(PointMap::from_indices(t, phi_m.nrows())?)
    }
}
