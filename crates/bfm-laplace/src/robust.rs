//! The robust Laplacian of a triangle soup (Sharp & Crane 2020): mollify, build the tufted
//! cover, flip it to intrinsic Delaunay, and halve the cover's cotangent operator.

use bfm_mesh::{IntrinsicMesh, VertexAreaKind};

use crate::delaunay::intrinsic_delaunay_glued;
use crate::mass::lumped_mass;
use crate::mollify::mollify;
use crate::operator::{LaplaceError, LaplaceOperator, Mass};
use crate::stiffness::cotangent_stiffness;
use crate::tufted::{tufted_cover, FaceOrder};

/// The robust Laplacian of the triangle soup `soup`.
///
/// 1. [`mollify`] the lengths with the relative factor `mollification`;
/// 2. build the [`tufted_cover`], faces around each edge ordered by `order`;
/// 3. flip the cover to intrinsic Delaunay ([`intrinsic_delaunay_glued`]);
/// 4. take the cover's cotangent stiffness and lumped mass (`areas`), both divided by 2
///    since the cover counts every face twice.
///
/// The stiffness is symmetric, positive semi-definite, with zero row sums and non-positive
/// off-diagonal entries (non-negative weights `cot α + cot β ≥ 0` of a Delaunay
/// triangulation: the maximum principle holds). It has one zero eigenvalue per connected
/// component of the soup. On a closed, consistently oriented manifold mesh whose
/// triangles already have the mollification margin (so that mollifying changes nothing),
/// the cover is two copies of the mesh and the result is the [`crate::IntrinsicDelaunay`]
/// operator of the mesh. On a mesh with boundary the cover is the mesh doubled along its
/// boundary, so, unlike [`crate::IntrinsicDelaunay`], boundary edges flip too (an edge
/// facing an obtuse angle becomes interior to the double) and every weight is
/// non-negative.
///
/// Fails with [`LaplaceError::Mesh`] when the longest length lies outside
/// [`bfm_mesh::EDGE_LENGTH_RANGE`] or a face repeats a vertex, and with the errors of
/// [`mollify`], [`lumped_mass`] and [`intrinsic_delaunay_glued`].
pub fn robust_laplacian(
    soup: &IntrinsicMesh,
    order: FaceOrder<'_>,
    areas: VertexAreaKind,
    mollification: f64,
) -> Result<LaplaceOperator, LaplaceError> {
    soup.check_scale()?;
    let mollified = mollify(soup, mollification)?.mesh;
    let cover = tufted_cover(&mollified, order)?;
    let delaunay = intrinsic_delaunay_glued(&cover.mesh, &cover.twin)?.mesh;
    let operator = LaplaceOperator {
        mass: Mass::Diagonal(lumped_mass(&delaunay, areas)?),
        stiffness: cotangent_stiffness(&delaunay),
    };
    Ok(operator.scaled(0.5))
}
