//! The discretizations: the paper's CWS and ANCWS, intrinsic Delaunay, and the robust
//! Laplacian of Sharp & Crane for non-manifold meshes.

use bfm_mesh::{IntrinsicMesh, TriMesh, VertexAreaKind};

use crate::delaunay::intrinsic_delaunay;
use crate::mollify::DEFAULT_MOLLIFICATION;
use crate::operator::{Discretization, LaplaceError, LaplaceOperator, Mass};
use crate::robust::robust_laplacian;
use crate::stiffness::cotangent_stiffness;
use crate::tufted::FaceOrder;

/// The paper's CWS: cotangent stiffness W with the identity mass (`W φ = λ φ`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Cotangent;

/// The paper's ANCWS: cotangent stiffness W with a lumped mass of vertex areas
/// (`W φ = λ M φ`).
///
/// "Area-normalized" is the paper's name for weighting each vertex by its area (the
/// generalized problem with the mass `M`), not a rescaling of the mesh to unit total area:
/// the eigenvalues scale as `1 / s²` when the mesh scales by `s`. The end-to-end matcher
/// scales every shape to unit area before this operator is assembled
/// (`bfm_pipeline::ConditionedMesh`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct AreaNormalizedCotangent {
    /// How face areas are shared among vertices.
    pub areas: VertexAreaKind,
}

/// Cotangent stiffness and lumped mass of the intrinsic Delaunay triangulation of the mesh
/// (see [`crate::intrinsic_delaunay`]): non-negative edge weights on any input mesh.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct IntrinsicDelaunay {
    /// How face areas of the intrinsic triangulation are shared among vertices.
    pub areas: VertexAreaKind,
}

/// The robust Laplacian of Sharp & Crane (SGP 2020, "A Laplacian for Nonmanifold Triangle
/// Meshes"; the `robust_laplacian` package): the intrinsic Delaunay operator of the
/// mollified tufted cover, halved ([`crate::robust_laplacian`], faces around each edge in
/// angular order). Defined on any triangle soup (non-manifold edges and vertices,
/// inconsistent orientations, boundaries, isolated faces) with non-negative weights; on a
/// closed manifold mesh it equals [`IntrinsicDelaunay`] with the same `areas`.
///
/// The default is the package's: barycentric lumped mass, mollification `1e-5`. For point
/// clouds see [`Robust::assemble_point_cloud`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Robust {
    /// How face areas of the flipped cover are shared among vertices.
    pub areas: VertexAreaKind,
    /// The relative mollification factor `ε` ([`crate::mollify`]).
    pub mollification: f64,
}

impl Default for Robust {
    fn default() -> Self {
        Self {
            areas: VertexAreaKind::Barycentric,
            mollification: DEFAULT_MOLLIFICATION,
        }
    }
}

/// The intrinsic view of `mesh`; [`LaplaceError::Mesh`] when its longest edge lies outside
/// [`bfm_mesh::EDGE_LENGTH_RANGE`] (squared lengths and areas would leave `f64`).
fn intrinsic(mesh: &TriMesh) -> Result<IntrinsicMesh, LaplaceError> {
    let intrinsic = mesh.intrinsic();
    intrinsic.check_scale()?;
    Ok(intrinsic)
}

impl Discretization for Cotangent {
    fn name(&self) -> &'static str {
        "cws"
    }

    fn assemble(&self, mesh: &TriMesh) -> Result<LaplaceOperator, LaplaceError> {
        Ok(LaplaceOperator {
            stiffness: cotangent_stiffness(&intrinsic(mesh)?),
            mass: Mass::identity(mesh.n_vertices()),
        })
    }
}

impl Discretization for AreaNormalizedCotangent {
    fn name(&self) -> &'static str {
        "ancws"
    }

    fn assemble(&self, mesh: &TriMesh) -> Result<LaplaceOperator, LaplaceError> {
        LaplaceOperator::lumped(&intrinsic(mesh)?, self.areas)
    }
}

impl Discretization for IntrinsicDelaunay {
    fn name(&self) -> &'static str {
        "intrinsic"
    }

    fn assemble(&self, mesh: &TriMesh) -> Result<LaplaceOperator, LaplaceError> {
        LaplaceOperator::lumped(&intrinsic_delaunay(&intrinsic(mesh)?)?.mesh, self.areas)
    }
}

impl Discretization for Robust {
    fn name(&self) -> &'static str {
        "robust"
    }

    fn assemble(&self, mesh: &TriMesh) -> Result<LaplaceOperator, LaplaceError> {
        robust_laplacian(
            &intrinsic(mesh)?,
            FaceOrder::Angular(mesh.vertices()),
            self.areas,
            self.mollification,
        )
    }
}
