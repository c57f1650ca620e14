//! The three discretizations of the paper: CWS, ANCWS and intrinsic Delaunay.

use bfm_mesh::{IntrinsicMesh, TriMesh, VertexAreaKind};

use crate::delaunay::intrinsic_delaunay;
use crate::mass::lumped_mass;
use crate::operator::{Discretization, LaplaceError, LaplaceOperator, Mass};
use crate::stiffness::cotangent_stiffness;

/// The paper's CWS: cotangent stiffness W with the identity mass (`W φ = λ φ`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Cotangent;

/// The paper's ANCWS: cotangent stiffness W with a lumped mass of vertex areas
/// (`W φ = λ M φ`).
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

/// The intrinsic view of `mesh`; [`LaplaceError::Mesh`] when its longest edge lies outside
/// [`bfm_mesh::EDGE_LENGTH_RANGE`] (squared lengths and areas would leave `f64`).
fn intrinsic(mesh: &TriMesh) -> Result<IntrinsicMesh, LaplaceError> {
    let intrinsic = mesh.intrinsic();
    intrinsic.check_scale()?;
    Ok(intrinsic)
}

/// Cotangent stiffness and lumped mass of an intrinsic triangulation.
fn lumped_operator(
    mesh: &IntrinsicMesh,
    areas: VertexAreaKind,
) -> Result<LaplaceOperator, LaplaceError> {
    Ok(LaplaceOperator {
        mass: Mass::Diagonal(lumped_mass(mesh, areas)?),
        stiffness: cotangent_stiffness(mesh),
    })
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
        lumped_operator(&intrinsic(mesh)?, self.areas)
    }
}

impl Discretization for IntrinsicDelaunay {
    fn name(&self) -> &'static str {
        "intrinsic"
    }

    fn assemble(&self, mesh: &TriMesh) -> Result<LaplaceOperator, LaplaceError> {
        lumped_operator(&intrinsic_delaunay(&intrinsic(mesh)?)?.mesh, self.areas)
    }
}
