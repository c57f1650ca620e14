//! The cotangent stiffness matrix of an intrinsic triangulation.

use bfm_mesh::IntrinsicMesh;
use nalgebra_sparse::CsrMatrix;

use crate::cotan::corner_cotangents;
use crate::csr::weighted_laplacian;

/// The cotangent stiffness matrix: `W_ij = −½ Σ cot θ` over the corners opposite edge `ij`
/// (`−(cot α_ij + cot β_ij)/2` inside a manifold, one term on a boundary, all terms at a
/// non-manifold edge) and `W_ii = −Σ_j W_ij`.
///
/// `fᵀ W f = ∫ |∇f|²` for the piecewise-linear interpolant `f`, so W is symmetric positive
/// semi-definite with zero row sums. Degenerate faces
/// ([`crate::is_degenerate_triangle`]) contribute nothing, so every entry is finite. The
/// sparsity pattern is the diagonal plus every mesh edge (explicit zeros included).
pub fn cotangent_stiffness(mesh: &IntrinsicMesh) -> CsrMatrix<f64> {
    let half_cotangents: Vec<[f64; 3]> = mesh
        .lengths()
        .iter()
        .map(|&l| corner_cotangents(l).map_or([0.0; 3], |c| c.map(|x| 0.5 * x)))
        .collect();
    weighted_laplacian(mesh.n_vertices(), mesh.faces(), &half_cotangents)
}
