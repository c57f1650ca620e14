//! Lumped (diagonal) mass matrices.

use bfm_mesh::{IntrinsicMesh, VertexAreaKind};

use crate::cotan::is_degenerate_triangle;
use crate::operator::LaplaceError;

/// Lumped vertex areas of the non-degenerate faces of `mesh` (degenerate ones, see
/// [`crate::is_degenerate_triangle`], are left out as in the stiffness matrix).
///
/// There is no floor: a vertex whose area is zero would make the mass singular and gives
/// [`LaplaceError::UnreferencedVertex`] when no face uses it,
/// [`LaplaceError::ZeroVertexArea`] when its faces are all degenerate.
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
    let Some(vertex) = areas.iter().position(|&a| a <= 0.0) else {
        return Ok(areas);
    };
    let mut referenced = vec![false; mesh.n_vertices()];
    for face in mesh.faces() {
        face.iter().for_each(|&v| referenced[v as usize] = true);
    }
    match referenced.iter().position(|&r| !r) {
        Some(first) => Err(LaplaceError::UnreferencedVertex {
            vertex: first,
            count: referenced.iter().filter(|&&r| !r).count(),
        }),
        None => Err(LaplaceError::ZeroVertexArea { vertex }),
    }
}
