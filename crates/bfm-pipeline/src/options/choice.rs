//! The named choices of the pipeline (`laplacian`, `recovery`, `refine`, ...): each an enum
//! with the name it has on command lines and in configuration files.

use std::str::FromStr;

use bfm_descriptors::DescriptorKind;
use bfm_laplace::{AreaNormalizedCotangent, Cotangent, Discretization, IntrinsicDelaunay, Robust};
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

/// Implements `name()`, `Display`, `FromStr` (case-insensitive) and serde (as the name)
/// for a choice enum.
macro_rules! named_choice {
    ($ty:ident, $what:literal, { $($variant:ident => $name:literal),+ $(,)? }) => {
        impl $ty {
            /// Every value, in documentation order.
            pub const ALL: &'static [$ty] = &[$($ty::$variant),+];

            /// The name used on command lines and in configuration files.
            pub fn name(self) -> &'static str {
                match self { $($ty::$variant => $name),+ }
            }
        }

        impl std::fmt::Display for $ty {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.name())
            }
        }

        impl std::str::FromStr for $ty {
            type Err = $crate::options::UnknownChoice;

            fn from_str(s: &str) -> Result<Self, Self::Err> {
                Self::ALL
                    .iter()
                    .copied()
                    .find(|v| v.name().eq_ignore_ascii_case(s.trim()))
                    .ok_or_else(|| $crate::options::UnknownChoice {
                        what: $what,
                        value: s.to_string(),
                        expected: Self::ALL.iter().map(|v| v.name()).collect::<Vec<_>>().join(", "),
                    })
            }
        }

        impl serde::Serialize for $ty {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.serialize_str(self.name())
            }
        }

        impl<'de> serde::Deserialize<'de> for $ty {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                $crate::options::text::deserialize(d)
            }
        }
    };
}
pub(crate) use named_choice;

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
    /// Exact linear assignment ([`bfm_assign::ExactAssignment`]).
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
    /// Whether this refinement grows the map to the basis size (ZoomOut, plain or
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
    /// L-BFGS from the closed form of the separable terms, stopped by
    /// [`crate::EnergyOptions::lbfgs`].
    Lbfgs,
}

named_choice!(FmapSolverKind, "functional-map solver", { Direct => "direct", Lbfgs => "lbfgs" });

/// Parses a comma-separated descriptor list (`hks,wks,keypoints,regions,detail`).
pub fn parse_descriptor_list(list: &str) -> Result<Vec<DescriptorKind>, UnknownChoice> {
    let mut kinds = Vec::new();
    for item in list.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let kind = DescriptorKind::from_str(item).map_err(|_| UnknownChoice {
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

/// The names of `kinds`, comma-separated (what [`parse_descriptor_list`] reads).
pub fn descriptor_list(kinds: &[DescriptorKind]) -> String {
    kinds.iter().map(|k| k.name()).collect::<Vec<_>>().join(",")
}

/// An optional count written as the count or `off` (`--regrow`, `refine.regrow`).
pub fn parse_count_or_off(text: &str) -> Result<Option<usize>, String> {
    if text.trim().eq_ignore_ascii_case("off") {
        return Ok(None);
    }
    text.trim()
        .parse()
        .map(Some)
        .map_err(|_| format!("expected a function count or \"off\", got {text:?}"))
}
