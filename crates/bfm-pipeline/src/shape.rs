//! One shape made ready for matching: its eigenbasis and its geodesic solver.

use bfm_descriptors::{Descriptor, ShapeContext, ShellDetail};
use bfm_geodesic::FastMarching;
use bfm_mesh::TriMesh;
use bfm_refine::{euclidean_farthest_points, Subsample};
use bfm_spectral::{Eigensolver, ShiftInvertLanczos, SpectralBasis};

use crate::error::PipelineError;
use crate::options::{MatchOptions, RefineKind};

/// A mesh with its spectral basis (`k_basis` eigenpairs), fast-marching solver and
/// farthest-point samples.
/// Computing it is the pipeline's main fixed cost; an evaluation over many pairs can
/// prepare each shape once.
pub struct PreparedShape<'m> {
    /// The mesh.
    pub mesh: &'m TriMesh,
    /// The Laplace–Beltrami eigenbasis.
    pub basis: SpectralBasis,
    /// Geodesic distances (keypoint distance functions and their matching).
    pub geodesic: FastMarching,
    /// Euclidean farthest-point samples, in order ([`euclidean_farthest_points`]): as many
    /// as the refinement and the start search of the options use.
    pub samples: Vec<usize>,
    /// The [`ShellDetail`] of `MatchOptions::detail_k` functions, one value per vertex,
    /// when the options use it ([`MatchOptions::uses_detail`]; empty otherwise).
    pub detail: Vec<f64>,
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
        // As many as the refinement and the start search take (none for what is off).
        let refined = options
            .refine_samples
            .filter(|_| options.refine != RefineKind::None)
            .unwrap_or(0);
        let searched = if options.start_search.is_on() {
            options.start_search.samples
        } else {
            0
        };
        let count = refined.max(searched);
        let detail = if options.uses_detail() {
            let context = ShapeContext::new(mesh, &basis)?;
            let shell = ShellDetail {
                k: options.detail_k,
            };
            shell.compute(&context)?.into_raw_vec_and_offset().0
        } else {
            Vec::new()
        };
        Ok(Self {
            mesh,
            basis,
            geodesic,
            samples: euclidean_farthest_points(mesh, count),
            detail,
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

/// `count` farthest-point samples of B (as M) and of A (as N), the refinement's
/// orientation: prefixes of the prepared samples, computed afresh past them.
pub(crate) fn subsample(a: &PreparedShape<'_>, b: &PreparedShape<'_>, count: usize) -> Subsample {
    let first = |shape: &PreparedShape<'_>| {
        if count <= shape.samples.len() {
            shape.samples[..count].to_vec()
        } else {
            euclidean_farthest_points(shape.mesh, count)
        }
    };
    Subsample {
        m: first(b),
        n: first(a),
    }
}
