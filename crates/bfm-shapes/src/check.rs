//! The acceptance test of generated surfaces, on top of bfm-mesh's validation report.

use bfm_mesh::MeshReport;

/// Whether the report describes one closed, manifold, consistently oriented genus-0 surface.
pub(crate) fn is_sphere(report: &MeshReport) -> bool {
    report.is_closed_manifold()
        && report.is_consistently_oriented()
        && report.is_connected()
        && report.genus == Some(0)
}

/// A one-line topological summary for error messages.
pub(crate) fn summary(report: &MeshReport) -> String {
    format!(
        "χ = {}, {} components, {} boundary edges, {} non-manifold edges, {} non-manifold vertices, {} inconsistent edges",
        report.euler_characteristic,
        report.n_components,
        report.n_boundary_edges,
        report.non_manifold_edges.len(),
        report.non_manifold_vertices.len(),
        report.inconsistent_edges.len()
    )
}
