//! The shape context every descriptor is computed from, and the object-safe view of a
//! geodesic solver it carries.

use bfm_geodesic::{distance_rows, DistanceSolver, GeodesicError, Source, DEFAULT_MEMORY_LIMIT};
use bfm_laplace::Mass;
use bfm_mesh::TriMesh;
use bfm_spectral::Basis;

use crate::error::DescriptorError;
use crate::graph::VertexGraph;

/// Geodesic distance fields from vertices: the object-safe face of a
/// [`DistanceSolver`], implemented for every solver of `bfm-geodesic` (and any other
/// [`DistanceSolver`]) by a blanket impl.
pub trait GeodesicDistances: Sync {
    /// Number of vertices of the mesh the solver was built for.
    fn vertex_count(&self) -> usize;

    /// One distance field (length `n`) per source vertex, in the order of `sources`.
    fn fields_from(&self, sources: &[usize]) -> Result<Vec<Vec<f64>>, GeodesicError>;
}

impl<S: DistanceSolver> GeodesicDistances for S {
    fn vertex_count(&self) -> usize {
        DistanceSolver::n_vertices(self)
    }

    fn fields_from(&self, sources: &[usize]) -> Result<Vec<Vec<f64>>, GeodesicError> {
        let sources: Vec<Source> = sources.iter().map(|&v| Source::vertex(v)).collect();
        let rows = distance_rows(self, &sources, DEFAULT_MEMORY_LIMIT)?;
        Ok((0..rows.rows())
            .map(|i| rows.row(i).iter().map(|&d| f64::from(d)).collect())
            .collect())
    }
}

/// Everything known about one shape: its mesh, a spectral basis on it and, for the
/// families that need distances (keypoint distance functions, matching), a geodesic solver.
#[derive(Clone, Copy)]
pub struct ShapeContext<'a> {
    mesh: &'a TriMesh,
    basis: &'a dyn Basis,
    geodesic: Option<&'a dyn GeodesicDistances>,
}

impl std::fmt::Debug for ShapeContext<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ShapeContext")
            .field("n_vertices", &self.mesh.n_vertices())
            .field("k", &self.basis.k())
            .field("geodesic", &self.geodesic.is_some())
            .finish()
    }
}

impl<'a> ShapeContext<'a> {
    /// A context without a geodesic solver; fails if the basis does not live on the mesh's
    /// vertices or holds non-finite values.
    pub fn new(mesh: &'a TriMesh, basis: &'a dyn Basis) -> Result<Self, DescriptorError> {
        if basis.n() != mesh.n_vertices() {
            return Err(DescriptorError::DimensionMismatch(format!(
                "the basis has {} rows, the mesh {} vertices",
                basis.n(),
                mesh.n_vertices()
            )));
        }
        if basis.k() == 0 {
            return Err(DescriptorError::DimensionMismatch(
                "the basis has no functions".into(),
            ));
        }
        crate::error::check_finite(basis.eigenvalues(), "basis eigenvalues")?;
        crate::error::check_finite(basis.eigenvectors().iter(), "basis eigenvectors")?;
        Ok(Self {
            mesh,
            basis,
            geodesic: None,
        })
    }

    /// The same context with a geodesic solver for this mesh.
    pub fn with_geodesic(
        self,
        geodesic: &'a dyn GeodesicDistances,
    ) -> Result<Self, DescriptorError> {
        if geodesic.vertex_count() != self.mesh.n_vertices() {
            return Err(DescriptorError::DimensionMismatch(format!(
                "the geodesic solver has {} vertices, the mesh {}",
                geodesic.vertex_count(),
                self.mesh.n_vertices()
            )));
        }
        Ok(Self {
            geodesic: Some(geodesic),
            ..self
        })
    }

    /// The mesh.
    pub fn mesh(&self) -> &'a TriMesh {
        self.mesh
    }

    /// The spectral basis.
    pub fn basis(&self) -> &'a dyn Basis {
        self.basis
    }

    /// The geodesic solver, or [`DescriptorError::MissingGeodesic`] naming `what` needs it.
    pub fn geodesic(
        &self,
        what: &'static str,
    ) -> Result<&'a dyn GeodesicDistances, DescriptorError> {
        self.geodesic.ok_or(DescriptorError::MissingGeodesic(what))
    }

    /// Number of vertices.
    pub fn n_vertices(&self) -> usize {
        self.mesh.n_vertices()
    }

    /// Total surface area of the mesh (the unit of geodesic normalization: lengths are
    /// divided by its square root).
    pub fn area(&self) -> f64 {
        self.mesh.total_area()
    }

    /// Total mass `1ᵀ M 1` of the basis' inner product (the surface area for a lumped-area
    /// mass, `n` for the identity mass): the unit of the scale normalization of HKS/WKS.
    pub fn mass_total(&self) -> f64 {
        self.basis.mass().total()
    }

    /// Per-vertex weights of area-weighted averages: the row sums of the mass.
    pub fn vertex_weights(&self) -> Vec<f64> {
        match self.basis.mass() {
            Mass::Diagonal(d) => d.clone(),
            Mass::Sparse(m) => m.row_iter().map(|r| r.values().iter().sum()).collect(),
        }
    }

    /// The vertex adjacency graph of the mesh (its edges).
    pub fn graph(&self) -> VertexGraph {
        VertexGraph::from_mesh(self.mesh)
    }
}
