//! One shape made ready for matching: its eigenbasis and its geodesic solver.

use bfm_geodesic::FastMarching;
use bfm_mesh::TriMesh;
use bfm_spectral::{Eigensolver, ShiftInvertLanczos, SpectralBasis};

use crate::error::PipelineError;
use crate::options::MatchOptions;

/// A mesh with its spectral basis (`k_basis` eigenpairs) and fast-marching solver.
/// Computing it is the pipeline's main fixed cost; an evaluation over many pairs can
/// prepare each shape once.
pub struct PreparedShape<'m> {
    /// The mesh.
    pub mesh: &'m TriMesh,
    /// The Laplace–Beltrami eigenbasis.
    pub basis: SpectralBasis,
    /// Geodesic distances (keypoint distance functions and their matching).
    pub geodesic: FastMarching,
}

impl<'m> PreparedShape<'m> {
    /// Assembles the chosen Laplacian and solves its first `options.k_basis` eigenpairs.
    /// `label` (`'A'` or `'B'`) names the shape in errors.
    pub fn new(
        mesh: &'m TriMesh,
        options: &MatchOptions,
        label: char,
    ) -> Result<Self, PipelineError> {
        let operator = options
            .laplacian
            .discretization()
            .assemble(mesh)
            .map_err(|source| PipelineError::Laplace {
                shape: label,
                source,
            })?;
        let solver = ShiftInvertLanczos {
            seed: options.seed,
            ..Default::default()
        };
        let basis =
            solver
                .solve(&operator, options.k_basis)
                .map_err(|source| PipelineError::Spectral {
                    shape: label,
                    source,
                })?;
        let geodesic = FastMarching::from_mesh(mesh)?;
        Ok(Self {
            mesh,
            basis,
            geodesic,
        })
    }

    /// Both shapes, prepared in parallel.
    pub fn pair<'a, 'b>(
        a: &'a TriMesh,
        b: &'b TriMesh,
        options: &MatchOptions,
    ) -> Result<(PreparedShape<'a>, PreparedShape<'b>), PipelineError> {
        let (pa, pb) = rayon::join(
            || PreparedShape::new(a, options, 'A'),
            || PreparedShape::new(b, options, 'B'),
        );
        Ok((pa?, pb?))
    }
}
