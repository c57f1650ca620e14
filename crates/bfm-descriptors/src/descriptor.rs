//! The plug-in trait of every descriptor family and the one-call entry point per kind.

use std::fmt;
use std::str::FromStr;

use ndarray::Array2;

use crate::context::ShapeContext;
use crate::error::DescriptorError;
use crate::hks::Hks;
use crate::keypoints::KeypointParams;
use crate::regions::RegionParams;
use crate::shell::ShellDetail;
use crate::wks::Wks;

/// A family of functions on a shape: `n × d` values (rows = vertices).
pub trait Descriptor {
    /// Short name (`hks`, `wks`, `keypoints`, `regions`, `detail`).
    fn name(&self) -> &'static str;

    /// The `n × d` matrix of the shape in `context`.
    fn compute(&self, context: &ShapeContext<'_>) -> Result<Array2<f64>, DescriptorError>;
}

/// The built-in families, for command lines and configuration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum DescriptorKind {
    /// [`Hks`].
    Hks,
    /// [`Wks`].
    Wks,
    /// Geodesic distance functions of the keypoints ([`KeypointParams`]).
    Keypoints,
    /// Indicator functions of the salient regions ([`RegionParams`]).
    Regions,
    /// The extrinsic [`ShellDetail`]: the one family that tells a body's front from its
    /// back (the intrinsic ones are symmetric under the rotation that swaps them).
    Detail,
}

impl DescriptorKind {
    /// All kinds.
    pub const ALL: [DescriptorKind; 5] = [
        Self::Hks,
        Self::Wks,
        Self::Keypoints,
        Self::Regions,
        Self::Detail,
    ];

    /// The families of the paper: all but the extrinsic [`DescriptorKind::Detail`].
    pub const INTRINSIC: [DescriptorKind; 4] =
        [Self::Hks, Self::Wks, Self::Keypoints, Self::Regions];

    /// The name used by [`FromStr`] and [`fmt::Display`].
    pub fn name(self) -> &'static str {
        match self {
            Self::Hks => "hks",
            Self::Wks => "wks",
            Self::Keypoints => "keypoints",
            Self::Regions => "regions",
            Self::Detail => "detail",
        }
    }
}

impl fmt::Display for DescriptorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// An unknown descriptor name.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown descriptor kind {0:?}: expected hks, wks, keypoints, regions or detail")]
pub struct UnknownKind(pub String);

impl FromStr for DescriptorKind {
    type Err = UnknownKind;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|k| k.name().eq_ignore_ascii_case(s))
            .ok_or_else(|| UnknownKind(s.to_string()))
    }
}

/// Parameters of every family (defaults: see each type).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DescriptorParams {
    /// HKS parameters.
    pub hks: Hks,
    /// WKS parameters.
    pub wks: Wks,
    /// Keypoint parameters.
    pub keypoints: KeypointParams,
    /// Region parameters.
    pub regions: RegionParams,
    /// Shell-detail parameters.
    pub detail: ShellDetail,
}

impl DescriptorParams {
    /// The parameters of one kind as a [`Descriptor`].
    pub fn descriptor(&self, kind: DescriptorKind) -> &dyn Descriptor {
        match kind {
            DescriptorKind::Hks => &self.hks,
            DescriptorKind::Wks => &self.wks,
            DescriptorKind::Keypoints => &self.keypoints,
            DescriptorKind::Regions => &self.regions,
            DescriptorKind::Detail => &self.detail,
        }
    }
}

/// The `n × d` matrix of one kind (the entry point of `bfm descriptors`).
pub fn compute(
    kind: DescriptorKind,
    context: &ShapeContext<'_>,
    params: &DescriptorParams,
) -> Result<Array2<f64>, DescriptorError> {
    params.descriptor(kind).compute(context)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kinds_round_trip_through_names() {
        for kind in DescriptorKind::ALL {
            assert_eq!(kind.to_string().parse::<DescriptorKind>(), Ok(kind));
        }
        assert_eq!("WKS".parse::<DescriptorKind>(), Ok(DescriptorKind::Wks));
        assert!("sift".parse::<DescriptorKind>().is_err());
        let params = DescriptorParams::default();
        assert_eq!(params.descriptor(DescriptorKind::Regions).name(), "regions");
        for kind in DescriptorKind::ALL {
            assert_eq!(params.descriptor(kind).name(), kind.name());
        }
        assert!(!DescriptorKind::INTRINSIC.contains(&DescriptorKind::Detail));
    }
}
