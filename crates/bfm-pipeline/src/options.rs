//! Every choice of the pipeline, with the defaults chosen by measurement
//! (docs/experiments.md; current numbers in docs/results.md).

use std::fmt;
use std::str::FromStr;

use bfm_descriptors::{DescriptorKind, ShellDetail};
use bfm_fmap::LbfgsOptions;
use bfm_laplace::{
    AreaNormalizedCotangent, CloudNeighbors, Cotangent, Discretization, IntrinsicDelaunay, Robust,
};
use bfm_mesh::VertexAreaKind;

/// A value that is not one of a choice's names.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown {what} {value:?}: expected one of {expected}")]
pub struct UnknownChoice {
    /// Which choice (`laplacian`, `recovery`, ...).
    pub what: &'static str,
    /// The rejected value.
    pub value: String,
    /// The accepted names, comma-separated.
    pub expected: String,
}

/// Implements `name()`, `Display` and `FromStr` (case-insensitive) for a choice enum.
macro_rules! named_choice {
    ($ty:ident, $what:literal, { $($variant:ident => $name:literal),+ $(,)? }) => {
        impl $ty {
            /// Every value, in documentation order.
            pub const ALL: &'static [$ty] = &[$($ty::$variant),+];

            /// The name used on command lines.
            pub fn name(self) -> &'static str {
                match self { $($ty::$variant => $name),+ }
            }
        }

        impl fmt::Display for $ty {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(self.name())
            }
        }

        impl FromStr for $ty {
            type Err = UnknownChoice;

            fn from_str(s: &str) -> Result<Self, Self::Err> {
                Self::ALL
                    .iter()
                    .copied()
                    .find(|v| v.name().eq_ignore_ascii_case(s.trim()))
                    .ok_or_else(|| UnknownChoice {
                        what: $what,
                        value: s.to_string(),
                        expected: Self::ALL.iter().map(|v| v.name()).collect::<Vec<_>>().join(", "),
                    })
            }
        }
    };
}

/// Laplace–Beltrami discretization.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum LaplacianKind {
    /// Cotangent weights, identity mass (the paper's CWS: W φ = λ φ).
    Cws,
    /// Cotangent weights, lumped mixed-Voronoi mass (the paper's ANCWS: W φ = λ A φ).
    Ancws,
    /// Cotangent weights on the intrinsic Delaunay triangulation, lumped mass.
    Intrinsic,
    /// The robust Laplacian of Sharp & Crane 2020 ([`bfm_laplace::Robust`]): the tufted
    /// cover of the faces, mollified and flipped to intrinsic Delaunay; defined on
    /// non-manifold meshes too, and equal to `intrinsic` (with barycentric areas) on a
    /// closed manifold mesh.
    Robust,
}

named_choice!(LaplacianKind, "laplacian", { Cws => "cws", Ancws => "ancws", Intrinsic => "intrinsic", Robust => "robust" });

impl LaplacianKind {
    /// The discretization this choice names.
    pub fn discretization(self) -> Box<dyn Discretization> {
        let areas = VertexAreaKind::MixedVoronoi;
        match self {
            LaplacianKind::Cws => Box::new(Cotangent),
            LaplacianKind::Ancws => Box::new(AreaNormalizedCotangent { areas }),
            LaplacianKind::Intrinsic => Box::new(IntrinsicDelaunay { areas }),
            LaplacianKind::Robust => Box::new(Robust::default()),
        }
    }
}

/// How a point map is recovered from a functional map.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum RecoveryKind {
    /// The paper's balanced maps (both directions, many-to-one penalty).
    Balanced,
    /// Nearest neighbour in the spectral embedding.
    Nn,
    /// Exact linear assignment (Jonker–Volgenant).
    Exact,
}

named_choice!(RecoveryKind, "recovery", { Balanced => "balanced", Nn => "nn", Exact => "exact" });

/// Refinement of the initial functional map.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum RefineKind {
    /// Keep the initial map.
    None,
    /// Spectral ICP at the initial size.
    Icp,
    /// ZoomOut from the initial size to the size of the bases.
    Zoomout,
    /// ZoomOut in both directions at once, each point map also asked to invert the other
    /// direction's ([`bfm_refine::BijectiveZoomOut`]; the bijectivity term of Ren et al.
    /// 2021). About four times the cost of [`RefineKind::Zoomout`]; the screening of the
    /// start search grows its candidates with plain ZoomOut.
    Bijective,
}

impl RefineKind {
    /// Whether this refinement grows the map to `k_basis` functions (ZoomOut, plain or
    /// bijective).
    pub fn grows(self) -> bool {
        matches!(self, Self::Zoomout | Self::Bijective)
    }
}

named_choice!(RefineKind, "refinement", { None => "none", Icp => "icp", Zoomout => "zoomout", Bijective => "bijective" });

/// How the functional-map energy is minimized.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FmapSolverKind {
    /// The exact minimizer: one Cholesky factorization of the energy's quadratic form
    /// (`k_fmap² × k_fmap²`; L-BFGS above `bfm_fmap::DIRECT_MAX_UNKNOWNS`).
    Direct,
    /// L-BFGS from the closed form of the separable terms, stopped by `fmap_solver`.
    Lbfgs,
}

named_choice!(FmapSolverKind, "functional-map solver", { Direct => "direct", Lbfgs => "lbfgs" });

/// Weights of the functional-map energy (defaults chosen on TOSCA and FAUST:
/// docs/experiments.md, "Energy weights").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnergyWeights {
    /// Descriptor preservation `‖CA − B‖²`.
    pub descriptors: f64,
    /// Laplacian commutativity `‖CΛ_M − Λ_N C‖²` (eigenvalues scaled by the largest).
    pub laplacian: f64,
    /// Descriptor commutativity (Nogneng & Ovsjanikov 2017).
    pub commutativity: f64,
    /// Orientation-preserving term (Ren et al. 2018), used when
    /// [`MatchOptions::orientation`] is on.
    pub orientation: f64,
}

impl Default for EnergyWeights {
    fn default() -> Self {
        Self {
            descriptors: 1.0,
            laplacian: 1e-1,
            commutativity: 1.0,
            orientation: 1e-1,
        }
    }
}

/// Starting maps tried besides the descriptor solve ([`crate::sign_starts`]), and the
/// rule that picks one of them ([`crate::choose`]).
///
/// The descriptor solve leaves part of the benchmark pairs partially flipped (limbs or
/// sides swapped), because intrinsic descriptors are symmetric and its orientation term is
/// the only left/right cue. The sign search starts from descriptor-free guesses instead.
/// Every start is *screened* — refined like the final map but on `samples` points and
/// `step` functions at a time — and scored by orientation agreement, overlap with the
/// descriptor solve's map, and shell-detail residual (or energy, [`StartSearch::rank`]);
/// only the chosen start gets the full refinement.
///
/// Measured on all test pairs (docs/experiments.md, "Start search", "Shell detail" and
/// "The defaults over time"): TOSCA's mean error 0.0505 → 0.0381, FAUST's 0.0874 → 0.0486
/// with the shell detail, for ≈ 0.3 s more per pair (`sign_functions = 0` turns it off).
#[derive(Debug, Clone, PartialEq)]
pub struct StartSearch {
    /// Eigenfunctions after the constant one whose signs are enumerated (`2^m` starts;
    /// 0 turns the search off; at most 16).
    pub sign_functions: usize,
    /// Farthest-point samples per shape for the sign starts' upsampling and the
    /// screening refinement (at least `k_fmap`).
    pub samples: usize,
    /// Functions added per ZoomOut iteration of the upsampling and the screening (≥ 1).
    pub step: usize,
    /// Size the screening's ZoomOut grows the maps to (between `k_fmap` and `k_basis`;
    /// `None`: `k_basis`, as the final refinement). 50 screens twice as fast but chose
    /// worse on FAUST (docs/experiments.md, "Two distinct sign starts").
    pub screen_k: Option<usize>,
    /// Sign starts of lowest energy screened beside the descriptor solve, distinct from
    /// each other ([`crate::DUPLICATE_START_DISTANCE`]).
    pub kept: usize,
    /// Sign starts screened in all when the search widens (see
    /// [`StartSearch::widen_below`]; at most `kept` of them otherwise).
    pub kept_widened: usize,
    /// When the chosen candidate's orientation agreement lies below this (a map partly
    /// turned inside out), the next sign starts by energy are screened too, up to
    /// [`StartSearch::kept_widened`], and the choice is made again among all (in `[0, 1]`;
    /// 0: never). Correct maps agree at 0.84–0.95 on TOSCA, 0.89–0.98 on FAUST (5th to
    /// 95th percentile), so the widening runs on few pairs (docs/experiments.md,
    /// "Widening").
    pub widen_below: f64,
    /// When the search widens, the descriptor solve is tried again with the
    /// orientation-preserving term at this weight ([`crate::StartOrigin::Oriented`]; ≥ 0,
    /// 0: not tried; ignored when [`MatchOptions::orientation`] is off). 1 weighs it like
    /// the descriptor term: on the pairs that widen it repairs more TOSCA flips than the
    /// default 0.1 (docs/experiments.md, "Widening"), but as the weight of every solve it
    /// breaks FAUST.
    pub widen_orientation: f64,
    /// When the chosen candidate's orientation agreement lies below this (after the
    /// widening), no independent start confirms it ([`StartSearch::confirm_overlap`]) and
    /// the overlap test was not waived ([`StartSearch::overlap_waiver`];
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
    /// Screened candidates refined fully in the final round: those that pass the overlap
    /// test, lowest [`StartSearch::rank`] first (≥ 1).
    pub finalists: usize,
    /// In the final round, another candidate replaces the screened choice only when its
    /// final map ranks lower by more than this fraction (in `[0, 1)`; 0, the default: any
    /// lower rank). A margin of 0.05 once protected good choices from repairs that fold;
    /// the coverage guard ([`crate::repair_competes`]) now keeps those out, and without the
    /// margin both benchmarks do better (docs/experiments.md, "Coverage guard").
    pub final_margin: f64,
    /// Whether the final round also refines each finalist's screened map with its flipped
    /// parts composed with B's left/right symmetry ([`crate::repair_flips`],
    /// [`crate::intrinsic_symmetry`]; [`crate::StartOrigin::Repaired`]).
    pub repair: bool,
    /// Basis functions of A to which the per-vertex orientation is low-passed to find the
    /// flipped parts ([`crate::repair_flips`]; ≥ 1).
    pub repair_k: usize,
    /// Screened candidates whose orientation agreement lies within this of the best one
    /// compete by [`StartSearch::rank`] (in `[0, 1]`).
    pub orientation_tolerance: f64,
    /// What the competing candidates are ranked by.
    pub rank: CandidateRank,
    /// Weight of the shell detail ([`MatchOptions::detail_k`]) in the nearest-neighbour
    /// steps of the sign starts' upsampling (relative to one basis function; 0: the
    /// spectral embedding alone). It steers the upsampled maps away from front/back
    /// rotations of a body.
    pub detail_weight: f64,
    /// Two maps send a vertex to the same place when their images lie within this
    /// fraction of `√area(B)` ([`crate::map_overlap`]; in `(0, 1]`).
    pub overlap_radius: f64,
    /// A sign start competes only if it sends at least this fraction of A to the same
    /// place as the descriptor solve (in `[0, 1]`), unless the test is waived
    /// ([`StartSearch::overlap_waiver`]).
    pub min_overlap: f64,
    /// The overlap test is waived, and every candidate competes, when the best orientation
    /// agreement among the candidates it admits lies more than this below the best of all
    /// (in `[0, 1]`; 1: never waived). The test assumes the descriptor solve is right up to
    /// local errors; when every candidate near it is partly turned inside out while another
    /// keeps the orientation, the descriptor solve itself is the turned map (animals of
    /// different species, head to tail), and the test would keep the correct starts out.
    /// Chosen on the tuning splits: 0.15–0.3 give the same maps on all three (0.1 turns a
    /// FAUST pair around, 0.4 keeps SMAL_r_train pairs turned; docs/experiments.md,
    /// "Overlap waiver").
    pub overlap_waiver: f64,
}

impl StartSearch {
    /// This search made for pairs of different species (animals of several kinds): every
    /// distinct sign start screened ([`StartSearch::kept`] and
    /// [`StartSearch::kept_widened`] 32, all of the default 2⁵), ranked by
    /// [`CandidateRank::Extrinsic`] with the overlap test off ([`StartSearch::min_overlap`]
    /// 0: the test keeps the correct starts out where the descriptor solve is turned, and
    /// the waiver alone does not let all of them back), no final round. On SMAL_r_train's tuning pairs it
    /// halves the error of turned-around animals; on FAUST's it turns some humans around
    /// (docs/results.md, "SMAL_r_train").
    /// `StartSearch::default().extrinsic()` is the search of `bfm eval`'s method
    /// `bfm-extrinsic`.
    pub fn extrinsic(self) -> Self {
        Self {
            kept: 32,
            kept_widened: 32,
            final_below: 0.0,
            rank: CandidateRank::Extrinsic,
            min_overlap: 0.0,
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
        self.sign_functions > 0 && self.kept > 0
    }

    /// Whether the search uses the shell detail ([`crate::PreparedShape::detail`]).
    pub fn uses_detail(&self) -> bool {
        self.is_on() && (self.rank.uses_detail() || self.detail_weight > 0.0)
    }

    /// The candidate these options choose among `scores` ([`crate::choose`]).
    pub fn choose(&self, scores: &[crate::CandidateScore]) -> Option<usize> {
        crate::choose(scores, self)
    }
}

impl Default for StartSearch {
    fn default() -> Self {
        Self {
            sign_functions: 5,
            samples: 500,
            step: 2,
            screen_k: None,
            kept: 2,
            kept_widened: 6,
            widen_below: 0.85,
            widen_orientation: 1.0,
            final_below: 0.95,
            confirm_overlap: 0.8,
            finalists: 8,
            final_margin: 0.0,
            repair: true,
            repair_k: 20,
            orientation_tolerance: 0.1,
            rank: CandidateRank::DetailPerCoverage,
            detail_weight: 6.0,
            overlap_radius: 0.1,
            min_overlap: 0.2,
            overlap_waiver: 0.2,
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
    /// part, as partial flips do, leaves part of B uncovered and ranks lower
    /// (docs/experiments.md, "Coverage in the rank").
    #[default]
    DetailPerCoverage,
    /// The residual of the candidate's extrinsic alignment on farthest-point samples
    /// ([`crate::ExtrinsicScore`]): how far a rigid motion and a smooth deformation of A
    /// are from carrying it onto B where the map says. A body turned around (head to
    /// tail and left to right, the orientation kept) needs a large deformation, whatever
    /// its intrinsic energy; on animals of different species the energy and the detail
    /// cannot tell it from the correct map (docs/experiments.md, "Extrinsic rank"). A
    /// human body turned around, though, fits about as well as the correct map (its front
    /// and back are alike at low frequency, and a change of pose costs the correct map
    /// more): not the default, see [`StartSearch::extrinsic`], which also turns the overlap
    /// test off ([`StartSearch::min_overlap`] 0).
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

/// Every option of [`crate::match_shapes`].
#[derive(Debug, Clone, PartialEq)]
pub struct MatchOptions {
    /// Discretization of both shapes when they are meshes (a point cloud always has the
    /// point-cloud Laplacian, [`bfm_laplace::point_cloud_laplacian`]).
    pub laplacian: LaplacianKind,
    /// Nearest neighbours of each point of a point cloud in its local triangulation
    /// ([`bfm_laplace::Robust::assemble_cloud`], [`bfm_laplace::point_cloud_mesh`]):
    /// adaptive from 8 to 30 by default ([`CloudNeighbors::DEFAULT_ADAPTIVE`]); unused for
    /// meshes.
    pub cloud_neighbors: CloudNeighbors,
    /// Eigenpairs computed per shape (the final size of ZoomOut).
    pub k_basis: usize,
    /// Size of the initial functional map (`k_fmap × k_fmap`).
    pub k_fmap: usize,
    /// Descriptor families used as constraints, each column at unit norm. The default, WKS
    /// and the shell detail ([`MatchOptions::detail_k`] functions), was chosen on TOSCA and
    /// FAUST (docs/experiments.md, "The detail as a constraint").
    pub descriptors: Vec<DescriptorKind>,
    /// WKS energies kept as constraints: every `wks_stride`-th of the 100.
    pub wks_stride: usize,
    /// User-given landmark pairs `(vertex of A, vertex of B)`, added as geodesic distance
    /// functions.
    pub landmarks: Vec<(usize, usize)>,
    /// Width of the Gaussian distance functions of keypoints and landmarks, relative to
    /// `√area`.
    pub landmark_sigma: f64,
    /// Energy weights.
    pub weights: EnergyWeights,
    /// Whether the orientation-preserving term is used.
    pub orientation: bool,
    /// Starting maps besides the descriptor solve and the choice among them.
    pub start_search: StartSearch,
    /// Stopping rule of the functional-map L-BFGS (relative tolerances; the refinement
    /// follows, so the initial map needs no more than a few digits).
    pub fmap_solver: LbfgsOptions,
    /// Minimizer of the functional-map energy.
    pub fmap_method: FmapSolverKind,
    /// Point-map recovery (initial map and refinement steps).
    pub recovery: RecoveryKind,
    /// Refinement.
    pub refine: RefineKind,
    /// Functions added per ZoomOut iteration of the final refinement. 2 (35 iterations from
    /// 30 to 100) is as accurate as 1 on TOSCA and FAUST in half the time
    /// (docs/experiments.md, "ZoomOut step 2").
    pub zoomout_step: usize,
    /// ZoomOut and ICP iterate on this many Euclidean farthest-point samples per shape
    /// (`None`: on all vertices); the final point map is always on all vertices.
    pub refine_samples: Option<usize>,
    /// With ZoomOut after a start search: the chosen start resumes from its screened map
    /// and grows only its last `regrow` functions again on the refinement sample
    /// ([`crate::refine_chosen`]); `None` refines it from `k_fmap` (docs/experiments.md,
    /// "Two distinct sign starts").
    pub regrow: Option<usize>,
    /// Basis functions of the smooth shell of the extrinsic shell detail
    /// ([`bfm_descriptors::ShellDetail`]; 1 ≤ `detail_k` ≤ `k_basis`), which
    /// [`MatchOptions::detail_weight`], the start search and [`DescriptorKind::Detail`] use.
    pub detail_k: usize,
    /// Weight of the shell detail in the nearest-neighbour steps of the final ZoomOut and
    /// in the final nearest-neighbour point map (relative to one basis function; 0: the
    /// spectral embedding alone; the screening never uses it). ICP and the balanced and
    /// exact recoveries do not use it.
    pub detail_weight: f64,
    /// Weight of the 3D positions in the last stage, the extrinsic alignment of the
    /// refined map ([`crate::extrinsic_alignment`], [`bfm_refine::ExtrinsicAlignment`]:
    /// the spectral embedding of `k_basis` functions beside the positions of both unit-area
    /// shapes, A carried onto B by a rigid fit and a smooth deformation; 0: off). Chosen on
    /// the tuning splits of all three benchmarks (docs/experiments.md, "Extrinsic
    /// alignment").
    pub extrinsic_weight: f64,
    /// Seed of every randomized step (the eigensolver's start block).
    pub seed: u64,
}

impl Default for MatchOptions {
    fn default() -> Self {
        Self {
            laplacian: LaplacianKind::Ancws,
            cloud_neighbors: CloudNeighbors::DEFAULT_ADAPTIVE,
            k_basis: 100,
            k_fmap: 30,
            descriptors: vec![DescriptorKind::Wks, DescriptorKind::Detail],
            wks_stride: 5,
            landmarks: Vec::new(),
            landmark_sigma: 0.1,
            weights: EnergyWeights::default(),
            orientation: true,
            start_search: StartSearch::default(),
            fmap_solver: LbfgsOptions {
                gradient_tolerance: 1e-4,
                value_tolerance: 1e-8,
                ..LbfgsOptions::default()
            },
            fmap_method: FmapSolverKind::Direct,
            recovery: RecoveryKind::Nn,
            refine: RefineKind::Zoomout,
            zoomout_step: 2,
            refine_samples: Some(2000),
            regrow: None,
            detail_k: ShellDetail::default().k,
            detail_weight: 3.0,
            extrinsic_weight: 2.0,
            seed: 0,
        }
    }
}

impl MatchOptions {
    /// Whether the shapes need their shell detail ([`crate::PreparedShape::detail`]).
    pub fn uses_detail(&self) -> bool {
        self.start_search.uses_detail()
            || (self.detail_weight > 0.0 && self.refine == RefineKind::Zoomout)
    }

    /// These options with the refinement of the start search's screening: on
    /// `start_search.samples` points, `start_search.step` functions at a time, up to
    /// `start_search.screen_k` functions, without the shell detail (a cheap version of the
    /// final refinement that only has to tell good starts from bad ones; with the detail it
    /// told them apart worse, docs/experiments.md, "Shell detail").
    pub fn screening(&self) -> MatchOptions {
        MatchOptions {
            refine_samples: Some(self.start_search.samples),
            zoomout_step: self.start_search.step,
            k_basis: self.start_search.screen_k.unwrap_or(self.k_basis),
            detail_weight: 0.0,
            extrinsic_weight: 0.0,
            refine: match self.refine {
                RefineKind::Bijective => RefineKind::Zoomout,
                other => other,
            },
            ..self.clone()
        }
    }
}

/// Parses a comma-separated descriptor list (`hks,wks,keypoints,regions,detail`).
pub fn parse_descriptor_list(list: &str) -> Result<Vec<DescriptorKind>, UnknownChoice> {
    let mut kinds = Vec::new();
    for item in list.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let kind = item.parse::<DescriptorKind>().map_err(|_| UnknownChoice {
            what: "descriptor",
            value: item.to_string(),
            expected: DescriptorKind::ALL.map(|k| k.name()).join(", "),
        })?;
        if !kinds.contains(&kind) {
            kinds.push(kind);
        }
    }
    Ok(kinds)
}

/// A named variant of a pipeline's options: what `bfm eval --methods` compares (as
/// `bfm-NAME`, `bfm` for the default) and what the Python package's `preset=` names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Preset {
    /// The options as they are.
    #[default]
    Default,
    /// The descriptor solve's map alone: no start search, no refinement.
    Init,
    /// No start search.
    NoStarts,
    /// Every sign start, ranked by the extrinsic residual ([`StartSearch::extrinsic`]): for
    /// animals of different species.
    Extrinsic,
    /// No orientation term.
    NoOrient,
    /// The balanced point-map recovery.
    Balanced,
    /// The exact (linear assignment) point-map recovery.
    Exact,
    /// The paper's BFM alone: the intrinsic descriptor families, the balanced recovery, no
    /// orientation term, no start search, no refinement.
    Paper,
}

named_choice!(Preset, "preset", {
    Default => "default",
    Init => "init",
    NoStarts => "nostarts",
    Extrinsic => "extrinsic",
    NoOrient => "noorient",
    Balanced => "balanced",
    Exact => "exact",
    Paper => "paper",
});

impl Preset {
    /// `base` changed as the preset says.
    pub fn apply(self, base: &MatchOptions) -> MatchOptions {
        let mut o = base.clone();
        match self {
            Preset::Default => {}
            Preset::Init => {
                o.refine = RefineKind::None;
                o.start_search.sign_functions = 0;
            }
            Preset::NoStarts => o.start_search.sign_functions = 0,
            Preset::Extrinsic => o.start_search = o.start_search.extrinsic(),
            Preset::NoOrient => o.orientation = false,
            Preset::Balanced => o.recovery = RecoveryKind::Balanced,
            Preset::Exact => o.recovery = RecoveryKind::Exact,
            Preset::Paper => {
                o.descriptors = DescriptorKind::INTRINSIC.to_vec();
                o.recovery = RecoveryKind::Balanced;
                o.orientation = false;
                o.refine = RefineKind::None;
                o.start_search.sign_functions = 0;
            }
        }
        o
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn choices_round_trip_through_their_names() {
        for &k in LaplacianKind::ALL {
            assert_eq!(k.to_string().parse::<LaplacianKind>(), Ok(k));
        }
        for &k in RecoveryKind::ALL {
            assert_eq!(k.to_string().parse::<RecoveryKind>(), Ok(k));
        }
        for &k in RefineKind::ALL {
            assert_eq!(k.to_string().parse::<RefineKind>(), Ok(k));
        }
        for &k in CandidateRank::ALL {
            assert_eq!(k.to_string().parse::<CandidateRank>(), Ok(k));
        }
        for &p in Preset::ALL {
            assert_eq!(p.to_string().parse::<Preset>(), Ok(p));
        }
        let base = MatchOptions::default();
        assert_eq!(Preset::Default.apply(&base), base);
        assert_eq!(Preset::Exact.apply(&base).recovery, RecoveryKind::Exact);
        assert_eq!(CandidateRank::default().name(), "detail-coverage");
        assert!(
            CandidateRank::DetailPerCoverage.uses_detail() && CandidateRank::Detail.uses_detail()
        );
        assert!(!CandidateRank::Energy.uses_detail());
        assert_eq!("ANCWS".parse::<LaplacianKind>(), Ok(LaplacianKind::Ancws));
        let e = "hungarian".parse::<RecoveryKind>().unwrap_err();
        assert!(e.to_string().contains("balanced, nn, exact"), "{e}");
    }

    #[test]
    fn descriptor_lists_parse_and_deduplicate() {
        assert_eq!(
            parse_descriptor_list("wks, hks,wks").unwrap(),
            vec![DescriptorKind::Wks, DescriptorKind::Hks]
        );
        assert!(parse_descriptor_list("wks,sift").is_err());
        assert!(parse_descriptor_list("").unwrap().is_empty());
    }
}
