//! The plug-in point for distance solvers.

use bfm_mesh::IntrinsicMesh;

use crate::error::GeodesicError;
use crate::source::Source;

/// A geodesic distance solver prepared for one mesh.
///
/// The solver itself holds only immutable precomputed data (adjacency, factorizations) and
/// is shared between threads; everything a single solve mutates lives in a
/// [`DistanceSolver::Workspace`], one per thread, reused across solves so that no solve
/// allocates.
///
/// Distances are `f64::INFINITY` at vertices that no source can reach (other connected
/// components).
pub trait DistanceSolver: Sync {
    /// Per-thread mutable state of a solve.
    type Workspace: Send;

    /// Short name of the method (`fmm`, `dijkstra`, `heat`).
    fn name(&self) -> &'static str;

    /// Number of vertices of the mesh (length of every distance vector).
    fn n_vertices(&self) -> usize;

    /// A fresh workspace for this solver.
    fn workspace(&self) -> Self::Workspace;

    /// Writes the distance from the nearest of `sources` to every vertex into `out`
    /// (one entry per vertex).
    fn solve_into(
        &self,
        workspace: &mut Self::Workspace,
        sources: &[Source],
        out: &mut [f64],
    ) -> Result<(), GeodesicError>;

    /// Distances from `sources` to every vertex, with a temporary workspace.
    fn distances(&self, sources: &[Source]) -> Result<Vec<f64>, GeodesicError> {
        let mut out = vec![0.0; self.n_vertices()];
        self.solve_into(&mut self.workspace(), sources, &mut out)?;
        Ok(out)
    }
}

/// Checks that an output buffer has one entry per vertex.
pub(crate) fn check_output(out: &[f64], n_vertices: usize) -> Result<(), GeodesicError> {
    if out.len() == n_vertices {
        Ok(())
    } else {
        Err(GeodesicError::OutputSize {
            found: out.len(),
            expected: n_vertices,
        })
    }
}

/// [`GeodesicError::InvalidMesh`] when the longest edge of `mesh` lies outside
/// [`bfm_mesh::EDGE_LENGTH_RANGE`], where the solvers' squared lengths and areas stay
/// within `f64`.
pub(crate) fn check_scale(solver: &'static str, mesh: &IntrinsicMesh) -> Result<(), GeodesicError> {
    mesh.check_scale().map_err(|e| GeodesicError::InvalidMesh {
        solver,
        reason: e.to_string(),
    })
}

/// Rejects meshes whose vertex count does not fit the `u32` indices of the front.
pub(crate) fn check_index_range(
    solver: &'static str,
    mesh: &IntrinsicMesh,
) -> Result<(), GeodesicError> {
    if mesh.n_vertices() > u32::MAX as usize {
        return Err(GeodesicError::InvalidMesh {
            solver,
            reason: format!("{} vertices exceed u32 indices", mesh.n_vertices()),
        });
    }
    Ok(())
}
