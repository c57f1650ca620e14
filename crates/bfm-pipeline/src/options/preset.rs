//! Named variants of the options: the presets of `bfm match --preset`, `bfm eval
//! --methods bfm-NAME` and the Python package's `preset=`.

use bfm_descriptors::DescriptorKind;

use super::choice::named_choice;
use super::{MatchOptions, RecoveryKind, RefineKind};

/// A named variant of a pipeline's options: what `bfm match --preset` starts from, what
/// `bfm eval --methods` compares (as `bfm-NAME`, `bfm` for the default) and what the
/// Python package's `preset=` names. A preset changes a few options of a base (the
/// defaults, or a configuration file); the options given beside it change it further.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Preset {
    /// The options as they are.
    #[default]
    Default,
    /// The descriptor solve's map alone: no start search, no refinement.
    Init,
    /// No start search.
    NoStarts,
    /// The default without its most expensive stages: no start search and no final round
    /// (the descriptor solve refined by ZoomOut and aligned).
    Fast,
    /// Every sign start, ranked by the extrinsic residual ([`crate::StartSearch::extrinsic`]): for
    /// animals of different species.
    Extrinsic,
    /// No orientation term.
    NoOrient,
    /// The balanced point-map recovery.
    Balanced,
    /// The exact (linear assignment) point-map recovery.
    Exact,
    /// The paper's method alone: the intrinsic descriptor families (WKS, HKS, keypoint
    /// distance functions, salient-region indicators), Laplacian and descriptor
    /// commutativity, the balanced recovery; no orientation term, no start search, no
    /// refinement, no extrinsic alignment.
    Paper,
}

named_choice!(Preset, "preset", {
    Default => "default",
    Init => "init",
    NoStarts => "nostarts",
    Fast => "fast",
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
                o.refine.kind = RefineKind::None;
                o.search.sign_functions = 0;
            }
            Preset::NoStarts | Preset::Fast => o.search.sign_functions = 0,
            Preset::Extrinsic => o.search = o.search.clone().extrinsic(),
            Preset::NoOrient => o.energy.orientation = false,
            Preset::Balanced => o.recovery = RecoveryKind::Balanced,
            Preset::Exact => o.recovery = RecoveryKind::Exact,
            Preset::Paper => {
                o.descriptors.kinds = DescriptorKind::INTRINSIC.to_vec();
                o.recovery = RecoveryKind::Balanced;
                o.energy.orientation = false;
                o.refine.kind = RefineKind::None;
                o.refine.extrinsic_weight = 0.0;
                o.search.sign_functions = 0;
            }
        }
        o
    }
}
