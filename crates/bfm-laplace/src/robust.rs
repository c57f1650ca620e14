//! The robust Laplacian of a triangle soup (Sharp & Crane 2020): mollify, build the tufted
//! cover, flip it to intrinsic Delaunay, and halve the cover's cotangent operator.

use bfm_mesh::{IntrinsicMesh, VertexAreaKind};

use crate::delaunay::intrinsic_delaunay_glued;
use crate::mollify::mollify;
use crate::operator::{LaplaceError, LaplaceOperator};
use crate::tufted::{tufted_cover, FaceOrder};

/// The intrinsic triangulation a robust Laplacian lives on: its cotangent stiffness and
/// lumped mass, times [`RobustCover::weight`], are the operator ([`RobustCover::operator`]).
///
/// Built by [`robust_cover`] for a triangle soup and by [`crate::Robust::point_cloud_cover`]
/// for a point cloud. Whatever needs the operator's triangles (gradients and divergences per
/// face, as the heat method's) works on [`RobustCover::mesh`] with every face's area
/// multiplied by the weight.
#[derive(Debug, Clone, PartialEq)]
pub struct RobustCover {
    /// The mollified tufted cover of the soup flipped to intrinsic Delaunay: a closed,
    /// oriented Δ-complex over the soup's vertices (a face may use a vertex twice, two
    /// edges may join the same vertices), every cotangent weight non-negative.
    pub mesh: IntrinsicMesh,
    /// The factor of every face of `mesh`: ½ for a soup (the cover has every face twice),
    /// ⅙ for a point cloud (each triangle is also found from up to three of its corners).
    pub weight: f64,
}

impl RobustCover {
    /// The Laplacian: the cotangent stiffness and the lumped mass (`areas`) of
    /// [`RobustCover::mesh`], both multiplied by [`RobustCover::weight`].
    ///
    /// Fails with [`LaplaceError::ZeroVertexArea`] or [`LaplaceError::UnreferencedVertex`]
    /// when a vertex gets no area.
    pub fn operator(&self, areas: VertexAreaKind) -> Result<LaplaceOperator, LaplaceError> {
        Ok(LaplaceOperator::lumped(&self.mesh, areas)?.scaled(self.weight))
    }
}

/// The intrinsic triangulation of the robust Laplacian of the triangle soup `soup`
/// (steps 1–3 of [`robust_laplacian`]), with weight ½.
///
/// Fails with [`LaplaceError::Mesh`] when the longest length lies outside
/// [`bfm_mesh::EDGE_LENGTH_RANGE`] or a face repeats a vertex, and with the errors of
/// [`mollify`] and [`intrinsic_delaunay_glued`].
pub fn robust_cover(
    soup: &IntrinsicMesh,
    order: FaceOrder<'_>,
    mollification: f64,
) -> Result<RobustCover, LaplaceError> {
    soup.check_scale()?;
    let mollified = mollify(soup, mollification)?.mesh;
    let cover = tufted_cover(&mollified, order)?;
    Ok(RobustCover {
        mesh: intrinsic_delaunay_glued(&cover.mesh, &cover.twin)?.mesh,
        weight: 0.5,
    })
}

/// The robust Laplacian of the triangle soup `soup`.
///
/// 1. [`mollify`] the lengths with the relative factor `mollification`;
/// 2. build the [`tufted_cover`], faces around each edge ordered by `order`;
/// 3. flip the cover to intrinsic Delaunay ([`intrinsic_delaunay_glued`]);
/// 4. take the cover's cotangent stiffness and lumped mass (`areas`), both divided by 2
///    since the cover counts every face twice.
///
/// Steps 1–3 are [`robust_cover`], step 4 [`RobustCover::operator`].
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
/// [`mollify`], [`crate::lumped_mass`] and [`intrinsic_delaunay_glued`].
pub fn robust_laplacian(
    soup: &IntrinsicMesh,
    order: FaceOrder<'_>,
    areas: VertexAreaKind,
    mollification: f64,
) -> Result<LaplaceOperator, LaplaceError> {
    robust_cover(soup, order, mollification)?.operator(areas)
}
