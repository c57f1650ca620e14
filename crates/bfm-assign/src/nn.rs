//! Nearest neighbour in the spectral embedding.

use ndarray::ArrayView2;

use crate::error::AssignError;
use crate::recovery::{target_embedding, PointMapRecovery};
use crate::search::{nearest_rows, Search};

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
    ) -> Result<Vec<usize>, AssignError> {
        let targets = target_embedding(phi_m, phi_n, c)?;
        Ok(nearest_rows(targets.view(), phi_n, self.search))
    }
}
