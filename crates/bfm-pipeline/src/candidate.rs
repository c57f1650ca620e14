//! The candidates of the start search: starting maps, where each came from, and what its
//! screening measured. Plain data, made by [`crate::sign_starts`] and [`crate::screen`],
//! chosen among by [`crate::choose`].

use bfm_mesh::PointMap;
use ndarray::Array2;

/// A starting functional map (`k_fmap × k_fmap`, coefficients on B to coefficients on A)
/// and where it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct Start {
    /// The map.
    pub c: Array2<f64>,
    /// Its origin.
    pub origin: StartOrigin,
}

/// Where a starting map came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StartOrigin {
    /// The minimizer of the functional-map energy (descriptors and regularizers).
    Descriptors,
    /// The sign search: bit `j` set means eigenfunction `j + 1` of A was matched to minus
    /// eigenfunction `j + 1` of B.
    Signs(u32),
    /// The minimizer of the functional-map energy with the orientation-preserving term at
    /// the weight [`crate::StartSearch::widen_orientation`] (tried when the search widens).
    Oriented,
    /// A finalist's screened map with its flipped parts composed with B's intrinsic
    /// symmetry ([`crate::repair_flips`]; tried in the final round, [`crate::final_round`],
    /// with [`crate::StartSearch::repair`]).
    Repaired,
}

/// A screened candidate: its refined functional map, point map and score.
#[derive(Debug, Clone, PartialEq)]
pub struct Screened {
    /// The functional map after the screening refinement (with ZoomOut, grown to
    /// [`crate::StartSearch::screen_k`] or `basis.k`).
    pub c: Array2<f64>,
    /// Its point map A → B on all vertices.
    pub map: PointMap,
    /// Its score.
    pub score: CandidateScore,
}

/// How well a screened candidate scores.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CandidateScore {
    /// Its [`crate::orientation_agreement`].
    pub agreement: f64,
    /// The functional-map energy of the `k_fmap × k_fmap` map its point map induces.
    pub energy: f64,
    /// Its [`crate::detail_residual`] (`NaN` when the shapes were prepared without their detail,
    /// [`crate::MatchOptions::uses_detail`]).
    pub detail: f64,
    /// Its [`crate::map_overlap`] with the descriptor solve's screened map (1 for that solve).
    pub overlap: f64,
    /// The fraction of B's vertices its point map hits ([`PointMap::coverage`]).
    pub coverage: f64,
    /// Its [`crate::ExtrinsicScore::residual`] (`None` when the rank does not use it,
    /// [`crate::CandidateRank::uses_extrinsic`]).
    pub extrinsic: Option<f64>,
}
