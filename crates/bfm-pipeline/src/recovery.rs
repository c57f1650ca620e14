//! The point-map recovery of a match: the built-in methods of [`RecoveryKind`] or any
//! [`PointMapRecovery`] a caller plugs in.

use std::fmt;
use std::sync::Arc;

use bfm_assign::{Balanced, ExactAssignment, NearestNeighbor, PointMapRecovery, Search};

use crate::options::RecoveryKind;

/// How the matcher turns functional maps into point maps: the initial map of the chosen
/// start, the screened maps of the start search and the final map after refinement.
///
/// The refinement's own iterations always take nearest-neighbour steps (ZoomOut and ICP
/// are defined with them, and nothing else is cheap enough to run once per added
/// function); the recovery decides every other point map. The extrinsic alignment, when
/// on ([`crate::RefineOptions::extrinsic_weight`] above 0), starts from the recovered final
/// map and replaces it by the map of its aligned embedding.
#[derive(Clone)]
pub enum Recovery {
    /// Nearest neighbour in the spectral embedding ([`NearestNeighbor`]). After a
    /// refinement the final map is the refinement's own last nearest-neighbour step, which
    /// also matches the shell detail when [`crate::RefineOptions::detail_weight`] is above 0.
    NearestNeighbor,
    /// Any other method: it recovers the initial, screened and final maps from their
    /// functional maps. The built-in ones are [`Balanced`] and [`ExactAssignment`].
    Method(Arc<dyn PointMapRecovery + Send>),
}

impl Recovery {
    /// The built-in recovery a [`RecoveryKind`] names, with its default parameters.
    pub fn of(kind: RecoveryKind) -> Self {
        match kind {
            RecoveryKind::Nn => Recovery::NearestNeighbor,
            RecoveryKind::Balanced => Recovery::custom(Balanced::default()),
            RecoveryKind::Exact => Recovery::custom(ExactAssignment::default()),
        }
    }

    /// A caller's method (or a built-in one with other parameters).
    pub fn custom(method: impl PointMapRecovery + Send + 'static) -> Self {
        Recovery::Method(Arc::new(method))
    }

    /// The method that recovers a point map from a functional map.
    pub fn method(&self) -> &dyn PointMapRecovery {
        const NEAREST: NearestNeighbor = NearestNeighbor {
            search: Search::Auto,
        };
        match self {
            Recovery::NearestNeighbor => &NEAREST,
            Recovery::Method(method) => method.as_ref(),
        }
    }
}

impl fmt::Debug for Recovery {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Recovery::NearestNeighbor => f.write_str("NearestNeighbor"),
            Recovery::Method(method) => write!(f, "Method({})", method.name()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_kind_names_its_method() {
        for &kind in RecoveryKind::ALL {
            assert_eq!(Recovery::of(kind).method().name(), kind.to_string());
        }
    }
}
