//! The scale of a mesh: a power-of-two unit for its coordinates, its longest edge, and the
//! range of edge lengths within which the intrinsic algorithms stay inside `f64`.
//!
//! Squared lengths, areas and their products overflow or underflow `f64` long before the
//! coordinates do (`(10¹⁶⁰)² = ∞`). Measurements on a [`TriMesh`] therefore divide the
//! coordinates by a power of two ([`TriMesh::coordinate_unit`]) before squaring, which is
//! exact, and scale the result back: they are correct whenever the result itself is
//! representable (and infinite otherwise). Algorithms built on squared lengths of the
//! original units — cotangent Laplacians, their spectra, fast marching, the heat method —
//! check [`EDGE_LENGTH_RANGE`] instead ([`IntrinsicMesh::check_scale`]).

use std::ops::RangeInclusive;

use crate::error::MeshError;
use crate::intrinsic::IntrinsicMesh;
use crate::trimesh::TriMesh;

/// The longest edge of a mesh given to the intrinsic algorithms (Laplacians, spectra,
/// geodesic distances) must lie in this range: their quantities scale up to the sixth
/// power of the length (eigenvalues `∝ ℓ⁻²`, eigenvectors `∝ ℓ⁻¹`, residuals of their
/// products), which stays within `f64` (about `10^±308`) with a wide margin inside
/// `10^±30`. Outside it they fail with [`MeshError::Scale`]; rescale the mesh (the matcher
/// normalizes its input to unit area itself).
pub const EDGE_LENGTH_RANGE: RangeInclusive<f64> = 1e-30..=1e30;

/// The smallest power of two `u` with `|x| ≤ u`, at least `2⁻¹⁰²²` (the smallest normal
/// `f64`); `x` finite and at most `2¹⁰²²` in magnitude. Dividing by `u` is exact (short of
/// subnormal results) and brings `x` into `[−1, 1]`.
pub(crate) fn unit_above(x: f64) -> f64 {
    let x = x.abs();
    // The biased exponent e of x: x < 2^(e − 1023 + 1) (0 for zero and subnormals).
    let biased = ((x.to_bits() >> 52) & 0x7ff) as i32;
    let exponent = if x == power_of_two(biased - 1023) {
        biased - 1023
    } else {
        biased - 1023 + 1
    };
    power_of_two(exponent.max(-1022))
}

/// `2^e` for `−1022 ≤ e ≤ 1023`.
fn power_of_two(e: i32) -> f64 {
    f64::from_bits(((e.clamp(-1022, 1023) + 1023) as u64) << 52)
}

/// [`MeshError::Scale`] unless `longest_edge` lies in [`EDGE_LENGTH_RANGE`].
fn check_longest_edge(longest_edge: f64) -> Result<(), MeshError> {
    if EDGE_LENGTH_RANGE.contains(&longest_edge) {
        Ok(())
    } else {
        Err(MeshError::Scale { longest_edge })
    }
}

impl IntrinsicMesh {
    /// The longest edge length (0 for a mesh without faces).
    pub fn longest_edge(&self) -> f64 {
        self.lengths()
            .iter()
            .flatten()
            .fold(0.0, |m: f64, &l| m.max(l))
    }

    /// [`MeshError::Scale`] unless the longest edge lies in [`EDGE_LENGTH_RANGE`], the
    /// range the Laplacians and geodesic solvers accept.
    pub fn check_scale(&self) -> Result<(), MeshError> {
        check_longest_edge(self.longest_edge())
    }
}

impl TriMesh {
    /// The smallest power of two `u` (at least `2⁻¹⁰²²`) with every coordinate in
    /// `[−u, u]`: coordinates divided by `u` are exactly scaled copies in `[−1, 1]`, whose
    /// squared distances and areas never overflow.
    pub fn coordinate_unit(&self) -> f64 {
        let largest = self
            .vertices()
            .iter()
            .flat_map(|p| p.iter())
            .fold(0.0, |m: f64, &x| m.max(x.abs()));
        unit_above(largest)
    }

    /// The longest edge length of the faces (finite: see [`crate::MAX_COORDINATE`]).
    pub fn longest_edge(&self) -> f64 {
        let unit = self.coordinate_unit();
        let longest = (0..self.n_faces())
            .flat_map(|f| self.relative_lengths(f, unit))
            .fold(0.0, f64::max);
        longest * unit
    }

    /// [`MeshError::Scale`] unless the longest edge lies in [`EDGE_LENGTH_RANGE`], the
    /// range the Laplacians and geodesic solvers accept.
    pub fn check_scale(&self) -> Result<(), MeshError> {
        check_longest_edge(self.longest_edge())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_are_the_powers_of_two_above() {
        assert_eq!(unit_above(0.0), power_of_two(-1022));
        assert_eq!(unit_above(1.0), 1.0);
        assert_eq!(unit_above(-1.5), 2.0);
        assert_eq!(unit_above(0.3), 0.5);
        assert_eq!(unit_above(1e160), 2f64.powi(532));
        assert!(1e160 <= 2f64.powi(532) && 1e160 > 2f64.powi(531));
        assert_eq!(unit_above(1e-320), power_of_two(-1022));
        assert_eq!(unit_above(crate::MAX_COORDINATE), crate::MAX_COORDINATE);
        assert_eq!(crate::MAX_COORDINATE, 2f64.powi(1021));
    }
}
