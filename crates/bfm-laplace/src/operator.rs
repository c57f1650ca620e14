//! The assembled operator (stiffness and mass) and the trait every discretization implements.

use bfm_mesh::{IntrinsicMesh, TriMesh, VertexAreaKind};
use nalgebra_sparse::CsrMatrix;
use thiserror::Error;

use crate::mass::lumped_mass;
use crate::stiffness::cotangent_stiffness;

/// The mass matrix of a discretization.
#[derive(Debug, Clone, PartialEq)]
pub enum Mass {
    /// A diagonal (lumped) mass: one entry per vertex, all positive.
    Diagonal(Vec<f64>),
    /// A general sparse symmetric positive definite mass (e.g. a consistent FEM mass).
    Sparse(CsrMatrix<f64>),
}

impl Mass {
    /// The identity mass of size `n` (the paper's CWS: W φ = λ φ).
    pub fn identity(n: usize) -> Self {
        Mass::Diagonal(vec![1.0; n])
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        match self {
            Mass::Diagonal(d) => d.len(),
            Mass::Sparse(m) => m.nrows(),
        }
    }

    /// Whether the mass is empty.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// `M 1`: the mass each vertex carries (the diagonal of a lumped mass, the row sums of
    /// a general one); they sum to the total area.
    pub fn vertex_weights(&self) -> Vec<f64> {
        let mut weights = vec![0.0; self.len()];
        self.apply(&vec![1.0; self.len()], &mut weights);
        weights
    }

    /// The total mass `1ᵀ M 1` (the surface area for a lumped-area mass, `n` for the
    /// identity mass).
    pub fn total(&self) -> f64 {
        match self {
            Mass::Diagonal(d) => d.iter().sum(),
            Mass::Sparse(m) => m.values().iter().sum(),
        }
    }

    /// `factor · M` (the mass of the mesh scaled by `√factor` in every direction).
    pub fn scaled(&self, factor: f64) -> Self {
        match self {
            Mass::Diagonal(d) => Mass::Diagonal(d.iter().map(|v| v * factor).collect()),
            Mass::Sparse(m) => {
                let mut m = m.clone();
                m.values_mut().iter_mut().for_each(|v| *v *= factor);
                Mass::Sparse(m)
            }
        }
    }

    /// `y = M x`.
    pub fn apply(&self, x: &[f64], y: &mut [f64]) {
        match self {
            Mass::Diagonal(d) => {
                for ((yi, xi), di) in y.iter_mut().zip(x).zip(d) {
                    *yi = di * xi;
                }
            }
            Mass::Sparse(m) => {
                for (i, row) in m.row_iter().enumerate() {
                    y[i] = row
                        .col_indices()
                        .iter()
                        .zip(row.values())
                        .map(|(&j, v)| v * x[j])
                        .sum();
                }
            }
        }
    }
}

/// A discrete Laplace–Beltrami operator: `W φ = λ M φ`.
///
/// `stiffness` (W) is symmetric positive semi-definite with rows summing to zero; `mass` (M)
/// is symmetric positive definite.
#[derive(Debug, Clone, PartialEq)]
pub struct LaplaceOperator {
    /// The stiffness matrix W (CSR, symmetric, PSD, zero row sums).
    pub stiffness: CsrMatrix<f64>,
    /// The mass matrix M.
    pub mass: Mass,
}

impl LaplaceOperator {
    /// Number of vertices (rows of W).
    pub fn n(&self) -> usize {
        self.stiffness.nrows()
    }

    /// Cotangent stiffness and lumped mass (`areas`) of an intrinsic triangulation.
    pub(crate) fn lumped(
        mesh: &IntrinsicMesh,
        areas: VertexAreaKind,
    ) -> Result<Self, LaplaceError> {
        Ok(Self {
            mass: Mass::Diagonal(lumped_mass(mesh, areas)?),
            stiffness: cotangent_stiffness(mesh),
        })
    }

    /// The operator with stiffness and mass both multiplied by `factor` (the spectrum is
    /// unchanged, the eigenvectors' normalization changes by `1/√factor`).
    pub(crate) fn scaled(mut self, factor: f64) -> Self {
        self.stiffness
            .values_mut()
            .iter_mut()
            .for_each(|v| *v *= factor);
        match &mut self.mass {
            Mass::Diagonal(d) => d.iter_mut().for_each(|v| *v *= factor),
            Mass::Sparse(m) => m.values_mut().iter_mut().for_each(|v| *v *= factor),
        }
        self
    }
}

/// Errors of Laplacian assembly.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum LaplaceError {
    /// A vertex has zero area in every incident triangle, so the mass is singular.
    #[error("vertex {vertex} has zero area (isolated or surrounded by degenerate faces); the mass matrix would be singular")]
    ZeroVertexArea {
        /// The vertex.
        vertex: usize,
    },
    /// A vertex is used by no face, so it has no area and the mass would be singular.
    #[error("vertex {vertex} is used by no face ({count} such unreferenced vertices in all): it has no area, so the mass matrix would be singular; remove unreferenced vertices (the matcher drops them itself)")]
    UnreferencedVertex {
        /// The first unreferenced vertex.
        vertex: usize,
        /// How many vertices no face uses.
        count: usize,
    },
    /// The mesh cannot be processed by this discretization.
    #[error("{0}")]
    Unsupported(String),
    /// A gluing table given to [`crate::intrinsic_delaunay_glued`] is not a valid pairing of
    /// face sides.
    #[error("invalid gluing of face sides: side {side} is {problem}")]
    InvalidGluing {
        /// The first offending side (`3 · face + corner opposite it`).
        side: usize,
        /// What is wrong with it.
        problem: &'static str,
    },
    /// A mollification factor that is negative or not finite ([`crate::mollify`]).
    #[error("invalid mollification factor {0}: it must be finite and non-negative (the default is 1e-5)")]
    InvalidMollification(f64),
    /// Too few points for a point-cloud Laplacian.
    #[error("a point cloud needs at least 3 points for a Laplacian, got {count}")]
    TooFewPoints {
        /// Number of points given.
        count: usize,
    },
    /// A point has a NaN or infinite coordinate.
    #[error("point {index} has a non-finite coordinate ({}, {}, {})", .point[0], .point[1], .point[2])]
    NonFinitePoint {
        /// Index of the point.
        index: usize,
        /// Its coordinates.
        point: [f64; 3],
    },
    /// The number of neighbours of a point-cloud Laplacian is out of range.
    #[error("n_neighbors must be at least 2 and less than the number of points ({n_points}), got {n_neighbors}")]
    InvalidNeighborCount {
        /// The number asked for.
        n_neighbors: usize,
        /// Number of points of the cloud.
        n_points: usize,
    },
    /// Two points of a point cloud coincide, so their local triangulations would be
    /// degenerate; merge them first (the operator has one row per input point).
    #[error("points {first} and {second} coincide; merge duplicate points before building a point-cloud Laplacian")]
    DuplicatePoints {
        /// The lower index.
        first: usize,
        /// The higher index.
        second: usize,
    },
    /// All points of a point cloud lie on one line: there is no surface to triangulate.
    #[error("all {count} points lie on one line (within a relative {tolerance:e}): a point cloud needs a surface for a Laplacian")]
    CollinearPoints {
        /// Number of points.
        count: usize,
        /// The relative tolerance of the test ([`crate::COLLINEAR_TOLERANCE`]).
        tolerance: f64,
    },
    /// The mesh is outside what the assembly handles in `f64`
    /// ([`bfm_mesh::MeshError::Scale`], [`bfm_mesh::EDGE_LENGTH_RANGE`]).
    #[error(transparent)]
    Mesh(#[from] bfm_mesh::MeshError),
}

/// A discretization of the Laplace–Beltrami operator: the plug-in point for alternative
/// schemes.
pub trait Discretization {
    /// Short name, as used on the command line (`cws`, `ancws`, `intrinsic`, `robust`).
    fn name(&self) -> &'static str;

    /// Assembles the stiffness and mass matrices of `mesh`.
    fn assemble(&self, mesh: &TriMesh) -> Result<LaplaceOperator, LaplaceError>;
}
