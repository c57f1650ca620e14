//! Lumped (diagonal) mass matrices.

use bfm_mesh::{IntrinsicMesh, VertexAreaKind};

use crate::cotan::is_degenerate_triangle;
use crate::operator::LaplaceError;

/// Lumped vertex areas of the non-degenerate faces of `mesh` (degenerate ones, see
/// [`crate::is_degenerate_triangle`], are left out as in the stiffness matrix).
///
/// There is no floor: a vertex whose area is zero (isolated, or only on degenerate faces)
/// would make the mass singular and gives [`LaplaceError::ZeroVertexArea`].
pub fn lumped_mass(mesh: &IntrinsicMesh, kind: VertexAreaKind) -> Result<Vec<f64>, LaplaceError> {
    let degenerate: Vec<bool> = mesh
        .lengths()
        .iter()
        .map(|&l| is_degenerate_triangle(l))
        .collect();
    let areas = if degenerate.contains(&true) {
        let (faces, lengths) = mesh
            .faces()
            .iter()
            .zip(mesh.lengths())
            .zip(&degenerate)
            .filter(|(_, &skip)| !skip)
            .map(|((f, l), _)| (*f, *l))
            .unzip();
        IntrinsicMesh::new(mesh.n_vertices(), faces, lengths)
            .expect("a subset of a valid intrinsic mesh is valid")
            .vertex_areas(kind)
    } else {
        mesh.vertex_areas(kind)
    };
    match areas.iter().position(|&a| a <= 0.0) {
        Some(vertex) => Err(LaplaceError::ZeroVertexArea { vertex }),
        None => Ok(areas),
    }
}
