//! The point-cloud Laplacian of a mesh's vertices against the mesh's own Laplacian: for a
//! fixed number of neighbours (as the `robust_laplacian` package) and for the adaptive
//! neighbourhoods, the total mass against the mesh's area, the connected components of
//! the cloud's local triangulations, the share of their area facing the wrong way, and
//! the first eigenvalues relative to the mesh's.
//!
//! ```text
//! cargo run --release --example cloud_laplacian -- [MESH_FILE ...]
//! ```
//! Without arguments it runs on the built-in figure (5000 vertices). Each mesh is scaled
//! to unit area first.

use std::time::Instant;

use bfm_laplace::{point_cloud_mesh, AreaNormalizedCotangent, CloudNeighbors, Discretization};
use bfm_mesh::{TriMesh, Vector3};
use bfm_spectral::{Basis, Eigensolver, ShiftInvertLanczos};

/// Eigenvalues compared (after the constant one).
const K: usize = 10;

fn main() {
    let paths: Vec<String> = std::env::args().skip(1).collect();
    let meshes: Vec<(String, TriMesh)> = if paths.is_empty() {
        let figure = bfm_shapes::pose_pair(5000, 1).expect("the built-in figure");
        vec![("built-in figure".into(), figure.a.mesh().clone())]
    } else {
        paths
            .iter()
            .map(|p| (p.clone(), bfm_io::read_mesh(p).expect("a readable mesh")))
            .collect()
    };
    let solver = ShiftInvertLanczos::default();
    for (name, mesh) in meshes {
        let mesh = mesh.area_normalized();
        let operator = AreaNormalizedCotangent::default()
            .assemble(&mesh)
            .expect("the mesh's Laplacian");
        let reference = solver
            .solve(&operator, K + 1)
            .expect("the mesh's eigenpairs");
        println!("{name}: {} vertices", mesh.n_vertices());
        println!(
            "  {:<8} {:>7} {:>6} {:>5} {:>9} {:>14} {:>14}",
            "nbrs", "seconds", "mass", "comps", "reversed", "median |dλ|/λ", "max |dλ|/λ"
        );
        for neighbors in [
            CloudNeighbors::Fixed(8),
            CloudNeighbors::Fixed(30),
            CloudNeighbors::DEFAULT_ADAPTIVE,
        ] {
            let t = Instant::now();
            let cloud = bfm_laplace::Robust::default()
                .assemble_cloud(mesh.vertices(), neighbors)
                .expect("the cloud's Laplacian");
            let seconds = t.elapsed().as_secs_f64();
            let mass: f64 = cloud.mass.vertex_weights().iter().sum();
            let basis = solver.solve(&cloud, K + 1).expect("the cloud's eigenpairs");
            let surface = point_cloud_mesh(mesh.vertices(), neighbors).expect("the cloud's mesh");
            let mut errors: Vec<f64> = (1..=K)
                .map(|i| {
                    let (a, b) = (basis.eigenvalues()[i], reference.eigenvalues()[i]);
                    (a - b).abs() / b
                })
                .collect();
            errors.sort_by(f64::total_cmp);
            println!(
                "  {:<8} {seconds:>7.2} {mass:>6.3} {:>5} {:>8.1}% {:>14.3} {:>14.3}",
                neighbors.to_string(),
                surface.report().n_components,
                100.0 * reversed_share(&surface, &mesh),
                errors[K / 2],
                errors[K - 1]
            );
        }
    }
}

/// The share of the area of `surface` (on the vertices of `mesh`) whose faces point
/// against the mesh's vertex normals at their corners.
fn reversed_share(surface: &TriMesh, mesh: &TriMesh) -> f64 {
    let normals = mesh.vertex_normals();
    let (mut reversed, mut total) = (0.0, 0.0);
    for (f, face) in surface.faces().iter().enumerate() {
        let [p, q, r] = surface.face_points(f);
        let n = (q - p).cross(&(r - p));
        let expected: Vector3<f64> = face.iter().map(|&v| normals[v as usize]).sum();
        total += n.norm();
        if n.dot(&expected) < 0.0 {
            reversed += n.norm();
        }
    }
    reversed / total
}
