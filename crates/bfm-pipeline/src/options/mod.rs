//! Every choice of the pipeline, grouped by stage: [`MatchOptions`] holds the basis, the
//! descriptors, the energy, the start search, the point-map recovery and the refinement,
//! each a plain struct; [`Preset`] names the variants worth comparing. The defaults are
//! the best measured on the tuning pairs (docs/results.md; how each was chosen:
//! docs/experiments.md). Every option reads and writes as TOML through serde, under the
//! field paths that the pipeline's messages use ([`crate::OPTION_FIELDS`]).

mod choice;
mod config;
mod names;
mod preset;
mod search;
pub(crate) mod text;

pub use choice::{
    descriptor_list, parse_count_or_off, parse_descriptor_list, FmapSolverKind, LaplacianKind,
    RecoveryKind, RefineKind, UnknownChoice,
};
pub use config::ConfigError;
pub use names::{option_key, option_name, OPTION_NAMES};
pub use preset::Preset;
pub use search::{CandidateRank, SelectionRule, StartSearch};

use bfm_descriptors::{DescriptorKind, ShellDetail};
use bfm_fmap::LbfgsOptions;
use bfm_laplace::CloudNeighbors;
use serde::{Deserialize, Serialize};

/// Every option of [`crate::match_shapes`], one struct per stage.
///
/// ```
/// use bfm_pipeline::{MatchOptions, RecoveryKind};
///
/// let mut options = MatchOptions::default();
/// options.basis.k = 60;
/// options.recovery = RecoveryKind::Exact;
/// assert_eq!(options.basis.k_fmap, 30);
/// assert!(MatchOptions::paper().search.sign_functions == 0);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MatchOptions {
    /// The Laplacian and the sizes of the basis and of the functional map.
    pub basis: BasisOptions,
    /// The constraint functions.
    pub descriptors: DescriptorOptions,
    /// The functional-map energy and its minimizer.
    pub energy: EnergyOptions,
    /// Starting maps besides the descriptor solve, and the choice among them.
    pub search: StartSearch,
    /// Point-map recovery (initial map and refinement steps).
    pub recovery: RecoveryKind,
    /// Refinement of the chosen map and the final extrinsic alignment.
    pub refine: RefineOptions,
    /// Seed of every randomized step (the eigensolver's start block).
    pub seed: u64,
}

/// The discretization and the sizes of the spectral basis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BasisOptions {
    /// Discretization of both shapes when they are meshes (a point cloud always has the
    /// point-cloud Laplacian, [`bfm_laplace::point_cloud_laplacian`]).
    pub laplacian: LaplacianKind,
    /// Nearest neighbours of each point of a point cloud in its local triangulation
    /// ([`bfm_laplace::Robust::assemble_cloud`], [`bfm_laplace::point_cloud_mesh`]):
    /// adaptive from 8 to 30 by default ([`CloudNeighbors::DEFAULT_ADAPTIVE`]), written
    /// `"K"` or `"MIN..MAX"`; unused for meshes.
    #[serde(with = "text")]
    pub cloud_neighbors: CloudNeighbors,
    /// Eigenpairs computed per shape (the final size of ZoomOut; `--k`).
    pub k: usize,
    /// Size of the initial functional map (`k_fmap × k_fmap`, on the first `k_fmap`
    /// eigenfunctions).
    pub k_fmap: usize,
}

impl BasisOptions {
    /// The default discretization with `k` eigenpairs and a `k_fmap × k_fmap` initial map.
    pub fn sized(k: usize, k_fmap: usize) -> Self {
        Self {
            k,
            k_fmap,
            ..Self::default()
        }
    }
}

impl Default for BasisOptions {
    fn default() -> Self {
        Self {
            laplacian: LaplacianKind::Ancws,
            cloud_neighbors: CloudNeighbors::DEFAULT_ADAPTIVE,
            k: 100,
            k_fmap: 30,
        }
    }
}

/// The constraint functions of the functional-map energy.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DescriptorOptions {
    /// Descriptor families used as constraints, each column at unit norm; written
    /// comma-separated (`"wks,detail"`).
    #[serde(with = "text::descriptors")]
    pub kinds: Vec<DescriptorKind>,
    /// WKS energies kept as constraints: every `wks_stride`-th of the 100.
    pub wks_stride: usize,
    /// User-given landmark pairs `(vertex of A, vertex of B)`, added as geodesic distance
    /// functions; `u32` indices, as in meshes and point maps.
    pub landmarks: Vec<(u32, u32)>,
    /// Width of the Gaussian distance functions of keypoints and landmarks, relative to
    /// `√area`.
    pub landmark_sigma: f64,
    /// Basis functions of the smooth shell of the extrinsic shell detail
    /// ([`bfm_descriptors::ShellDetail`]; 1 ≤ `detail_k` ≤ `basis.k`), which
    /// [`DescriptorKind::Detail`], the start search and
    /// [`RefineOptions::detail_weight`] use.
    pub detail_k: usize,
}

impl Default for DescriptorOptions {
    fn default() -> Self {
        Self {
            kinds: vec![DescriptorKind::Wks, DescriptorKind::Detail],
            wks_stride: 5,
            landmarks: Vec::new(),
            landmark_sigma: 0.1,
            detail_k: ShellDetail::default().k,
        }
    }
}

/// Weights of the functional-map energy.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EnergyWeights {
    /// Descriptor preservation `‖CA − B‖²`.
    pub descriptors: f64,
    /// Laplacian commutativity `‖CΛ_M − Λ_N C‖²` (eigenvalues scaled by the largest).
    pub laplacian: f64,
    /// Descriptor commutativity (Nogneng & Ovsjanikov 2017).
    pub commutativity: f64,
    /// Orientation-preserving term (Ren et al. 2018), used when
    /// [`EnergyOptions::orientation`] is on.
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

/// The functional-map energy and how it is minimized.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EnergyOptions {
    /// Weights of the terms.
    pub weights: EnergyWeights,
    /// Whether the orientation-preserving term is used.
    pub orientation: bool,
    /// Minimizer of the energy.
    pub solver: FmapSolverKind,
    /// Stopping rule of the L-BFGS minimizer (relative tolerances; the refinement
    /// follows, so the initial map needs no more than a few digits).
    #[serde(with = "LbfgsFields")]
    pub lbfgs: LbfgsOptions,
}

impl Default for EnergyOptions {
    fn default() -> Self {
        Self {
            weights: EnergyWeights::default(),
            orientation: true,
            solver: FmapSolverKind::Direct,
            lbfgs: LbfgsOptions {
                gradient_tolerance: 1e-4,
                value_tolerance: 1e-8,
                ..LbfgsOptions::default()
            },
        }
    }
}

/// [`LbfgsOptions`] as a TOML table.
#[derive(Serialize, Deserialize)]
#[serde(remote = "LbfgsOptions", deny_unknown_fields)]
struct LbfgsFields {
    memory: usize,
    max_iterations: usize,
    gradient_tolerance: f64,
    value_tolerance: f64,
}

/// The refinement of the chosen map and the final extrinsic alignment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RefineOptions {
    /// The refinement.
    pub kind: RefineKind,
    /// Functions added per ZoomOut iteration of the final refinement.
    pub zoomout_step: usize,
    /// ZoomOut and ICP iterate on this many Euclidean farthest-point samples per shape
    /// (`None`, written 0: on all vertices); the final point map is always on all
    /// vertices.
    #[serde(with = "text::zero_is_none")]
    pub samples: Option<usize>,
    /// With ZoomOut after a start search: the chosen start resumes from its screened map
    /// and grows only its last `regrow` functions again on the refinement sample
    /// ([`crate::refine_chosen`]); `None`, written `"off"`: it is refined from `k_fmap`.
    #[serde(with = "text::count_or_off")]
    pub regrow: Option<usize>,
    /// Weight of the shell detail in the nearest-neighbour steps of the final ZoomOut and
    /// in the final nearest-neighbour point map (relative to one basis function; 0: the
    /// spectral embedding alone; the screening never uses it). ICP and the balanced and
    /// exact recoveries do not use it.
    pub detail_weight: f64,
    /// Weight of the 3D positions in the last stage, the extrinsic alignment of the
    /// refined map ([`crate::extrinsic_alignment`], [`bfm_refine::ExtrinsicAlignment`]:
    /// the spectral embedding of `basis.k` functions beside the positions of both
    /// unit-area shapes, A carried onto B by a rigid fit and a smooth deformation; 0: off).
    pub extrinsic_weight: f64,
}

impl Default for RefineOptions {
    fn default() -> Self {
        Self {
            kind: RefineKind::Zoomout,
            zoomout_step: 2,
            samples: Some(2000),
            regrow: None,
            detail_weight: 3.0,
            extrinsic_weight: 2.0,
        }
    }
}

impl Default for MatchOptions {
    fn default() -> Self {
        Self {
            basis: BasisOptions::default(),
            descriptors: DescriptorOptions::default(),
            energy: EnergyOptions::default(),
            search: StartSearch::default(),
            recovery: RecoveryKind::Nn,
            refine: RefineOptions::default(),
            seed: 0,
        }
    }
}

impl MatchOptions {
    /// The paper's method ([`Preset::Paper`]).
    pub fn paper() -> Self {
        Preset::Paper.apply(&Self::default())
    }

    /// The fast variant ([`Preset::Fast`]).
    pub fn fast() -> Self {
        Preset::Fast.apply(&Self::default())
    }

    /// Whether the shapes need their shell detail ([`crate::PreparedShape::detail`]).
    pub fn uses_detail(&self) -> bool {
        self.search.uses_detail()
            || (self.refine.detail_weight > 0.0 && self.refine.kind == RefineKind::Zoomout)
    }

    /// These options with the refinement of the start search's screening: on
    /// `search.samples` points, `search.step` functions at a time, up to `search.screen_k`
    /// functions, without the shell detail or the extrinsic alignment (a cheap version of
    /// the final refinement that only has to tell good starts from bad ones).
    pub fn screening(&self) -> MatchOptions {
        MatchOptions {
            basis: BasisOptions {
                k: self.search.screen_k.unwrap_or(self.basis.k),
                ..self.basis.clone()
            },
            refine: RefineOptions {
                kind: match self.refine.kind {
                    RefineKind::Bijective => RefineKind::Zoomout,
                    other => other,
                },
                samples: Some(self.search.samples),
                zoomout_step: self.search.step,
                detail_weight: 0.0,
                extrinsic_weight: 0.0,
                ..self.refine.clone()
            },
            ..self.clone()
        }
    }
}

#[cfg(test)]
mod tests;
