//! What a match returns: the point maps and what the matcher measured of them.

use bfm_mesh::PointMap;
use ndarray::Array2;

use crate::candidate::{CandidateScore, StartOrigin};
use crate::constraints::ConstraintSummary;
use crate::input::Repairs;
use crate::progress::Timings;

/// The result of matching A to B.
///
/// The point maps are on the input meshes: one entry per input vertex of A, each an input
/// vertex of B. Everything else was measured on the conditioned meshes
/// ([`crate::ConditionedMesh`]: repaired, centred, unit area): the functional map is in
/// their bases, the keypoints of [`MatchResult::constraints`] are input vertices again.
#[derive(Debug, Clone, PartialEq)]
pub struct MatchResult {
    /// The point map A → B: `map.target(v)` is the vertex of B matched to vertex `v` of A
    /// (its target is B's input vertices). A
    /// vertex of A that the input conditioning dropped ([`MatchResult::repairs`]) takes
    /// the image of its nearest kept vertex; a dropped vertex of B is no one's image.
    pub map: PointMap,
    /// The final functional map (coefficients on B to coefficients on A, in the bases of
    /// the conditioned meshes).
    pub fmap: Array2<f64>,
    /// The point map of the chosen starting map, before refinement (on the input
    /// vertices, as [`MatchResult::map`]).
    pub initial_map: PointMap,
    /// Vertices of A sharing their image with another vertex, in the final map.
    pub many_to_one: usize,
    /// The [`orientation_agreement`](crate::orientation_agreement) of the final map: about
    /// 1 when it keeps the sides of the surface, about 0 when it is left/right flipped.
    pub orientation_agreement: f64,
    /// The fraction of the kept vertices of B that the final map hits
    /// ([`PointMap::coverage`] on the conditioned meshes).
    pub coverage: f64,
    /// Whether the map has collapsed: it hits fewer than [`crate::COLLAPSE_COVERAGE`] of
    /// the vertices a one-to-one map could reach ([`crate::collapsed`]). Such a map is no
    /// correspondence (e.g. every vertex sent to one point of a shape of another kind).
    pub collapsed: bool,
    /// What the input conditioning dropped of A and of B (degenerate and duplicate faces,
    /// unreferenced vertices, small components).
    pub repairs: Repairs,
    /// Where the chosen starting map came from.
    pub start: StartOrigin,
    /// The screened candidates when the start search ran, in the order tried (the
    /// descriptor solve first), with their origins and scores; the chosen one is
    /// [`MatchResult::start`]. Empty when there was a single start.
    pub candidates: Vec<(StartOrigin, CandidateScore)>,
    /// When the final round ran ([`crate::SelectionRule::final_below`]), every finalist's
    /// origin and the score of its final map, in the order refined; empty otherwise.
    pub finalists: Vec<(StartOrigin, CandidateScore)>,
    /// What the automatic constraint matching found.
    pub constraints: ConstraintSummary,
    /// Seconds per stage.
    pub timings: Timings,
}
