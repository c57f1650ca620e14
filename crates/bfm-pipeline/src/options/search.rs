//! The start search: the starting maps tried besides the descriptor solve, and the rule
//! that chooses among them.

use serde::{Deserialize, Serialize};

use super::choice::named_choice;

/// Starting maps tried besides the descriptor solve ([`crate::sign_starts`]), and the
/// rule that picks one of them ([`StartSearch::rule`], [`crate::choose`]).
///
/// The search runs in up to three rounds, each a set of candidates made here and chosen
/// among by the rule: the descriptor solve and the first `sign_starts` sign starts; when the
/// choice is poorly oriented ([`SelectionRule::widen_below`]), up to `sign_starts_widened`
/// sign starts and the descriptor solve with the orientation term at `widen_orientation`;
/// when it is still poorly oriented and unconfirmed ([`SelectionRule::final_below`]), the
/// `finalists` best refined fully, each also with its flips repaired (`repair`). The
/// rounds as data: [`crate::rounds`].
///
/// The descriptor solve leaves some pairs partially flipped (limbs or sides swapped),
/// because intrinsic descriptors are symmetric and its orientation term is the only
/// left/right cue. The sign search starts from descriptor-free guesses instead. Every
/// start is *screened* — refined like the final map but on `samples` points and `step`
/// functions at a time — and scored by orientation agreement, overlap with the descriptor
/// solve's map, and shell-detail residual (or energy, [`SelectionRule::rank`]); only the
/// chosen start gets the full refinement. `sign_functions = 0` turns the search off. How
/// each value was chosen: docs/experiments.md.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StartSearch {
    /// Eigenfunctions after the constant one whose signs are enumerated (`2^m` starts;
    /// 0 turns the search off; at most 16).
    pub sign_functions: usize,
    /// Farthest-point samples per shape for the sign starts' upsampling and the
    /// screening refinement (at least `basis.k_fmap`).
    pub samples: usize,
    /// Functions added per ZoomOut iteration of the upsampling and the screening (≥ 1).
    pub step: usize,
    /// Size the screening's ZoomOut grows the maps to (between `basis.k_fmap` and `basis.k`;
    /// `None`, written 0: the basis size, as the final refinement).
    #[serde(with = "super::text::zero_is_none")]
    pub screen_k: Option<usize>,
    /// Sign starts of lowest energy screened beside the descriptor solve, distinct from
    /// each other ([`crate::DUPLICATE_START_DISTANCE`]).
    pub sign_starts: usize,
    /// Sign starts screened in all when the search widens (see
    /// [`SelectionRule::widen_below`]; at most `sign_starts` of them otherwise).
    pub sign_starts_widened: usize,
    /// When the search widens, the descriptor solve is tried again with the
    /// orientation-preserving term at this weight ([`crate::StartOrigin::Oriented`]; ≥ 0,
    /// 0: not tried; ignored when [`crate::EnergyOptions::orientation`] is off; 1 weighs it
    /// like the descriptor term).
    pub widen_orientation: f64,
    /// Screened candidates refined fully in the final round: those that pass the overlap
    /// test, lowest [`SelectionRule::rank`] first (≥ 1).
    pub finalists: usize,
    /// Whether the final round also refines each finalist's screened map with its flipped
    /// parts composed with B's left/right symmetry ([`crate::repair_flips`],
    /// [`crate::intrinsic_symmetry`]; [`crate::StartOrigin::Repaired`]).
    pub repair: bool,
    /// Basis functions of A to which the per-vertex orientation is low-passed to find the
    /// flipped parts ([`crate::repair_flips`]; ≥ 1).
    pub repair_k: usize,
    /// Weight of the shell detail ([`crate::DescriptorOptions::detail_k`]) in the nearest-neighbour
    /// steps of the sign starts' upsampling (relative to one basis function; 0: the
    /// spectral embedding alone). It steers the upsampled maps away from front/back
    /// rotations of a body.
    pub detail_weight: f64,
    /// The thresholds and the rank by which the screened candidates are chosen, and when
    /// the search widens or goes to its final round.
    pub rule: SelectionRule,
}

impl StartSearch {
    /// This search made for pairs of different species (animals of several kinds): every
    /// distinct sign start screened ([`StartSearch::sign_starts`] and
    /// [`StartSearch::sign_starts_widened`] 32, all of the default 2⁵), ranked by
    /// [`CandidateRank::Extrinsic`] with the overlap test off ([`SelectionRule::min_overlap`]
    /// 0: the test keeps the correct starts out where the descriptor solve is turned, and
    /// the waiver alone does not let all of them back), no final round. It repairs animals
    /// turned head to tail, and turns some humans around (docs/results.md).
    /// `StartSearch::default().extrinsic()` is the search of `bfm eval`'s method
    /// `bfm-extrinsic`.
    pub fn extrinsic(self) -> Self {
        Self {
            sign_starts: 32,
            sign_starts_widened: 32,
            rule: SelectionRule {
                final_below: 0.0,
                rank: CandidateRank::Extrinsic,
                min_overlap: 0.0,
                ..self.rule
            },
            ..self
        }
    }

    /// No sign starts: the descriptor solve alone.
    pub fn off() -> Self {
        Self {
            sign_functions: 0,
            ..Self::default()
        }
    }

    /// Whether any sign start is tried.
    pub fn is_on(&self) -> bool {
        self.sign_functions > 0 && self.sign_starts > 0
    }

    /// Whether the search uses the shell detail ([`crate::PreparedShape::detail`]).
    pub fn uses_detail(&self) -> bool {
        self.is_on() && (self.rule.rank.uses_detail() || self.detail_weight > 0.0)
    }

    /// The candidate these options choose among `scores` ([`crate::choose`]).
    pub fn choose(&self, scores: &[crate::CandidateScore]) -> Option<usize> {
        crate::choose(scores, &self.rule)
    }
}

impl Default for StartSearch {
    fn default() -> Self {
        Self {
            sign_functions: 5,
            samples: 500,
            step: 2,
            screen_k: None,
            sign_starts: 2,
            sign_starts_widened: 6,
            widen_orientation: 1.0,
            finalists: 8,
            repair: true,
            repair_k: 20,
            detail_weight: 6.0,
            rule: SelectionRule::default(),
        }
    }
}

/// How the start search chooses: which screened candidates compete, what ranks them, and
/// when it widens or goes to a final round. Every threshold of the choice is a field here;
/// how the candidates are made is [`StartSearch`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SelectionRule {
    /// What the competing candidates are ranked by.
    pub rank: CandidateRank,
    /// Screened candidates whose orientation agreement lies within this of the best one
    /// compete by [`SelectionRule::rank`] (in `[0, 1]`).
    pub orientation_tolerance: f64,
    /// A sign start competes only if it sends at least this fraction of A to the same
    /// place as the descriptor solve (in `[0, 1]`), unless the test is waived
    /// ([`SelectionRule::overlap_waiver`]).
    pub min_overlap: f64,
    /// The overlap test is waived, and every candidate competes, when the best orientation
    /// agreement among the candidates it admits lies more than this below the best of all
    /// (in `[0, 1]`; 1: never waived). The test assumes the descriptor solve is right up to
    /// local errors; when every candidate near it is partly turned inside out while another
    /// keeps the orientation, the descriptor solve itself is the turned map (animals of
    /// different species, head to tail), and the test would keep the correct starts out.
    pub overlap_waiver: f64,
    /// Two maps send a vertex to the same place when their images lie within this
    /// fraction of `√area(B)` ([`crate::map_overlap`]; in `(0, 1]`).
    pub overlap_radius: f64,
    /// When the chosen candidate's orientation agreement lies below this (a map partly
    /// turned inside out), the next sign starts by energy are screened too, up to
    /// [`StartSearch::sign_starts_widened`], and the choice is made again among all (in
    /// `[0, 1]`; 0: never).
    pub widen_below: f64,
    /// When the chosen candidate's orientation agreement lies below this (after the
    /// widening), no independent start confirms it ([`SelectionRule::confirm_overlap`]) and
    /// the overlap test was not waived ([`SelectionRule::overlap_waiver`];
    /// [`crate::needs_final_round`]), the choice goes to a **final round**
    /// ([`crate::final_round`]): the
    /// [`StartSearch::finalists`] best eligible screened candidates, and each of them
    /// repaired through B's intrinsic symmetry ([`StartSearch::repair`]), are refined
    /// fully, and the rule chooses among their final maps (in `[0, 1]`; 0: never).
    pub final_below: f64,
    /// The descriptor solve and a sign start confirm each other when their screened maps
    /// send at least this fraction of A to the same place ([`crate::map_overlap`]; in
    /// `[0, 1]`); a confirmed choice skips the final round.
    pub confirm_overlap: f64,
    /// In the final round, another candidate replaces the screened choice only when its
    /// final map ranks lower by more than this fraction (in `[0, 1)`; 0, the default: any
    /// lower rank).
    pub final_margin: f64,
    /// In the final round, another candidate replaces the screened choice only when its
    /// final map's orientation agreement lies at most this below the choice's (in
    /// `[0, 1]`).
    pub final_orientation_slack: f64,
    /// A repaired finalist competes in the final round only when its final map covers at
    /// least the fraction of B that the finalist it was repaired from covers, less this
    /// ([`crate::repair_competes`]; in `[0, 1]`). A correct repair unfolds a part and
    /// covers more; a wrong one folds a part onto its twin and covers less, while its
    /// orientation agreement and detail residual can both improve. Refinements of nearly
    /// the same map differ in coverage by about 0.003, so a larger drop is a fold.
    pub repair_coverage_slack: f64,
    /// Two screened maps count as one finalist when they send at least this fraction of A
    /// within [`SelectionRule::overlap_radius`] of each other (in `[0, 1]`).
    pub duplicate_overlap: f64,
}

impl Default for SelectionRule {
    fn default() -> Self {
        Self {
            rank: CandidateRank::DetailPerCoverage,
            orientation_tolerance: 0.1,
            min_overlap: 0.2,
            overlap_waiver: 0.2,
            overlap_radius: 0.1,
            widen_below: 0.85,
            final_below: 0.95,
            confirm_overlap: 0.8,
            final_margin: 0.0,
            final_orientation_slack: 0.05,
            repair_coverage_slack: 0.01,
            duplicate_overlap: 0.9,
        }
    }
}

/// What ranks the screened candidates that pass the orientation and overlap tests
/// ([`crate::choose`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum CandidateRank {
    /// The functional-map energy of the candidate's point map. Blind to a rotation of a
    /// body that swaps front and back (the intrinsic descriptors are symmetric under it).
    Energy,
    /// How badly the point map carries the extrinsic shell detail of A over to B
    /// ([`crate::detail_residual`]): front and back differ in it (face, toes, chest).
    Detail,
    /// The detail residual divided by the fraction of B the point map covers
    /// ([`bfm_assign::coverage`]): a map that folds part of A onto the image of another
    /// part, as partial flips do, leaves part of B uncovered and ranks lower.
    #[default]
    DetailPerCoverage,
    /// The residual of the candidate's extrinsic alignment on farthest-point samples
    /// ([`crate::ExtrinsicScore`]): how far a rigid motion and a smooth deformation of A
    /// are from carrying it onto B where the map says. A body turned around (head to
    /// tail and left to right, the orientation kept) needs a large deformation, whatever
    /// its intrinsic energy; on animals of different species the energy and the detail
    /// cannot tell it from the correct map. A
    /// human body turned around, though, fits about as well as the correct map (its front
    /// and back are alike at low frequency, and a change of pose costs the correct map
    /// more): not the default, see [`StartSearch::extrinsic`], which also turns the overlap
    /// test off ([`SelectionRule::min_overlap`] 0).
    Extrinsic,
}

impl CandidateRank {
    /// The value this rank orders `score` by (lowest first).
    pub fn key(self, score: &crate::CandidateScore) -> f64 {
        match self {
            Self::Energy => score.energy,
            Self::Detail => score.detail,
            Self::DetailPerCoverage => score.detail / score.coverage,
            Self::Extrinsic => score.extrinsic.unwrap_or(f64::NAN),
        }
    }

    /// Whether this rank needs the [`crate::ExtrinsicScore`].
    pub fn uses_extrinsic(self) -> bool {
        self == Self::Extrinsic
    }

    /// Whether this rank needs the shell detail.
    pub fn uses_detail(self) -> bool {
        matches!(self, Self::Detail | Self::DetailPerCoverage)
    }
}

named_choice!(CandidateRank, "candidate rank", {
    Energy => "energy",
    Detail => "detail",
    DetailPerCoverage => "detail-coverage",
    Extrinsic => "extrinsic",
});
