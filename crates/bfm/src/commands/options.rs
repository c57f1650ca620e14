//! Choices shared by several subcommands.

use bfm::laplace::{AreaNormalizedCotangent, Cotangent, Discretization, IntrinsicDelaunay};
use bfm::mesh::VertexAreaKind;

/// Laplace–Beltrami discretization (`--laplacian`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum LaplacianKind {
    /// Cotangent weights, identity mass (the paper's CWS: W φ = λ φ).
    Cws,
    /// Cotangent weights, lumped mixed-Voronoi mass (the paper's ANCWS: W φ = λ A φ).
    Ancws,
    /// Cotangent weights on the intrinsic Delaunay triangulation, lumped mass.
    Intrinsic,
}

impl LaplacianKind {
    /// The discretization this choice names.
    pub fn discretization(self) -> Box<dyn Discretization> {
        let areas = VertexAreaKind::MixedVoronoi;
        match self {
            LaplacianKind::Cws => Box::new(Cotangent),
            LaplacianKind::Ancws => Box::new(AreaNormalizedCotangent { areas }),
            LaplacianKind::Intrinsic => Box::new(IntrinsicDelaunay { areas }),
        }
    }
}
