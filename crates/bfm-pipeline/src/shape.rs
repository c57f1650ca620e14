//! One shape made ready for matching: its conditioned mesh, eigenbasis and geodesic solver.

use std::sync::Mutex;

use bfm_descriptors::{Descriptor, ShapeContext, ShellDetail};
use bfm_mesh::{PointMap, ShapeRef, TriMesh};
use bfm_refine::{euclidean_farthest_points, Subsample};
use bfm_spectral::{Basis, SpectralBasis};

use crate::error::PipelineError;
use crate::input::ConditionedMesh;
use crate::options::{LaplacianKind, MatchOptions, RefineKind};
use crate::parts::{Distances, ShapeParts};
use crate::surface::laplace_operator;

/// A mesh conditioned for matching ([`ConditionedMesh`]: repaired, centred, unit area)
/// with its spectral basis (`basis.k` eigenpairs), geodesic distance solver and
/// farthest-point samples, all on the conditioned mesh ([`PreparedShape::mesh`]); vertex indices of the
/// stages that take a `PreparedShape` are its vertices.
/// Computing it is the pipeline's main fixed cost; an evaluation over many pairs can
/// prepare each shape once.
pub struct PreparedShape {
    /// The conditioned mesh and the way back to the input's vertices.
    pub input: ConditionedMesh,
    /// The Laplace–Beltrami eigenbasis.
    pub basis: SpectralBasis,
    /// Geodesic distances (keypoint distance functions and their matching; fast marching
    /// unless the shape was prepared with another [`crate::DistanceMethod`]).
    pub geodesic: Distances,
    /// Euclidean farthest-point samples, in order ([`euclidean_farthest_points`]): as many
    /// as the refinement and the start search of the options use.
    pub samples: Vec<usize>,
    /// The [`ShellDetail`] of `DescriptorOptions::detail_k` functions, one value per vertex,
    /// when the options use it ([`MatchOptions::uses_detail`]; empty otherwise).
    pub detail: Vec<f64>,
    /// The options the shape was prepared with, as far as they shape what it holds.
    pub prepared: Preparation,
    /// Its intrinsic symmetry, once computed ([`crate::intrinsic_symmetry`]).
    pub(crate) symmetry: SymmetryCache,
}

/// A shape's intrinsic symmetry with the options it was computed with: a shape that is B
/// of many pairs ([`crate::final_round`]) finds it once.
#[derive(Debug, Default)]
pub(crate) struct SymmetryCache(Mutex<Option<(MatchOptions, Option<PointMap>)>>);

impl SymmetryCache {
    /// The symmetry computed with `options` (landmarks aside: they do not enter it), by
    /// `compute` unless it was computed with the same options before.
    pub(crate) fn get_or_compute(
        &self,
        options: &MatchOptions,
        compute: impl FnOnce() -> Result<Option<PointMap>, PipelineError>,
    ) -> Result<Option<PointMap>, PipelineError> {
        let mut key = options.clone();
        key.descriptors.landmarks.clear();
        let cached = |slot: &Option<(MatchOptions, Option<PointMap>)>| match slot {
            Some((with, symmetry)) if *with == key => Some(symmetry.clone()),
            _ => None,
        };
        if let Some(symmetry) = cached(&self.lock()) {
            return Ok(symmetry);
        }
        // Computed outside the lock: pairs sharing B may run side by side.
        let symmetry = compute()?;
        *self.lock() = Some((key, symmetry.clone()));
        Ok(symmetry)
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Option<(MatchOptions, Option<PointMap>)>> {
        // A poisoned lock only means another pair panicked: the value is still whole.
        self.0
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
    }
}

/// What a [`PreparedShape`] was prepared with: the options that decide its basis and shell
/// detail. [`Preparation::check`] refuses options that would need another preparation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Preparation {
    /// The mesh's Laplacian (`None` for a point cloud, always the point-cloud Laplacian of
    /// its neighbourhoods, [`crate::ConditionedMesh::cloud_neighbors`], for a basis
    /// computed elsewhere, [`PreparedShape::with_basis`], and for a discretization of
    /// one's own, [`crate::ShapeParts::discretization`]).
    pub laplacian: Option<LaplacianKind>,
    /// How many eigenpairs the basis holds.
    pub k_basis: usize,
    /// The shell detail's `detail_k`, when it was computed.
    pub detail_k: Option<usize>,
}

impl Preparation {
    /// Checks that a shape prepared like this can be matched with `options`: the same
    /// Laplacian, at least `options.basis.k` eigenpairs, the shell detail of the same
    /// `detail_k` when the options use it. `label` (`'A'` or `'B'`) names the shape; a
    /// point cloud's neighbourhoods are checked by [`PreparedShape::check`].
    pub fn check(&self, options: &MatchOptions, label: char) -> Result<(), PipelineError> {
        let refuse = |what: String| {
            Err(PipelineError::InvalidOption(format!(
                "shape {label} was prepared with {what}: prepare it again with these options"
            )))
        };
        if self.k_basis < options.basis.k {
            return refuse(format!(
                "{} eigenpairs, the options ask for {}",
                self.k_basis, options.basis.k
            ));
        }
        if let Some(laplacian) = self.laplacian.filter(|&l| l != options.basis.laplacian) {
            return refuse(format!(
                "the `{laplacian}` Laplacian, the options ask for `{}`",
                options.basis.laplacian
            ));
        }
        if options.uses_detail() && self.detail_k != Some(options.descriptors.detail_k) {
            let had = self.detail_k.map_or("no shell detail".to_string(), |k| {
                format!("the shell detail of {k} functions")
            });
            return refuse(format!(
                "{had}, the options use it with {} functions",
                options.descriptors.detail_k
            ));
        }
        Ok(())
    }
}

impl PreparedShape {
    /// Conditions `shape`, a mesh or a point cloud ([`ConditionedMesh::of_shape`] with
    /// `options.basis.cloud_neighbors`), assembles the chosen Laplacian of the conditioned mesh
    /// (of a cloud: the point-cloud Laplacian of its conditioned points, whatever
    /// `options.basis.laplacian` says) and solves its first `options.basis.k` eigenpairs. `label`
    /// (`'A'` or `'B'`) names the shape in errors. The built-in parts: the shift-invert
    /// Lanczos eigensolver and fast marching ([`PreparedShape::with_parts`] takes others).
    pub fn new<'s>(
        shape: impl Into<ShapeRef<'s>>,
        options: &MatchOptions,
        label: char,
    ) -> Result<Self, PipelineError> {
        Self::with_parts(shape, options, &ShapeParts::default(), label)
    }

    /// [`PreparedShape::new`] with the eigensolver and the distance method of `parts`.
    pub fn with_parts<'s>(
        shape: impl Into<ShapeRef<'s>>,
        options: &MatchOptions,
        parts: &ShapeParts,
        label: char,
    ) -> Result<Self, PipelineError> {
        let input = ConditionedMesh::of_shape(shape, options.basis.cloud_neighbors, label)?;
        let mesh = &input.mesh;
        let operator = match (&parts.discretization, input.cloud_neighbors) {
            (Some(discretization), None) => discretization.assemble(mesh),
            (_, cloud) => laplace_operator(mesh, cloud, options.basis.laplacian),
        }
        .map_err(|source| PipelineError::Laplace {
            shape: label,
            source,
        })?;
        let basis = parts
            .solver(options.seed)
            .solve(&operator, options.basis.k)
            .map_err(|source| PipelineError::Spectral {
                shape: label,
                source,
            })?;
        // A discretization of one's own is recorded as none: any options' is accepted.
        let laplacian = (input.cloud_neighbors.is_none() && parts.discretization.is_none())
            .then_some(options.basis.laplacian);
        Self::complete(input, basis, laplacian, options, parts)
    }

    /// Prepares the mesh `shape` with eigenpairs computed elsewhere on it (another tool, a
    /// learned basis): `basis` has one row per input vertex and at least `options.basis.k`
    /// eigenpairs, orthonormal for its own mass. The input conditioning scales the mesh to
    /// unit area, so the basis is carried to the conditioned mesh as the eigenproblem
    /// `W φ = λ M φ` scales (the cotangent stiffness `W` does not change): eigenvalues times
    /// the input area `A`, eigenvectors times `√A`, the mass divided by `A`.
    ///
    /// Errors: a point cloud; a mesh the conditioning repairs (a basis of the input is then
    /// not one of the mesh matched: repair the input first, e.g. `bfm info` lists what is
    /// wrong); a basis of another size or with fewer eigenpairs than `options.basis.k`.
    /// [`PreparedShape::prepared`] records no Laplacian: any discretization's basis is
    /// accepted.
    /// The distance method is that of `parts`.
    pub fn with_basis<'s>(
        shape: impl Into<ShapeRef<'s>>,
        basis: &SpectralBasis,
        options: &MatchOptions,
        parts: &ShapeParts,
        label: char,
    ) -> Result<Self, PipelineError> {
        let shape = shape.into();
        let refuse = |problem: String| {
            Err(PipelineError::InvalidOption(format!(
                "the basis of shape {label}: {problem}"
            )))
        };
        let ShapeRef::Mesh(mesh) = shape else {
            return refuse("a point cloud takes the pipeline's own basis".into());
        };
        let (rows, k) = basis.eigenvectors().dim();
        if rows != mesh.n_vertices() {
            return refuse(format!(
                "{rows} rows, the mesh has {} vertices",
                mesh.n_vertices()
            ));
        }
        if k < options.basis.k {
            return refuse(format!(
                "{k} eigenpairs, the options ask for {}",
                options.basis.k
            ));
        }
        let input = ConditionedMesh::of_shape(shape, options.basis.cloud_neighbors, label)?;
        if !input.repair.is_empty() {
            return refuse(format!(
                "the input conditioning repairs the mesh ({}), so it is not the mesh matched",
                input.repair
            ));
        }
        let area = mesh.total_area();
        let eigenvalues = basis.eigenvalues().iter().map(|l| l * area).collect();
        let eigenvectors = basis.eigenvectors().mapv(|v| v * area.sqrt());
        let mass = basis.mass().scaled(1.0 / area);
        let conditioned =
            SpectralBasis::new(eigenvalues, eigenvectors, mass).map_err(|source| {
                PipelineError::Spectral {
                    shape: label,
                    source,
                }
            })?;
        Self::complete(input, conditioned, None, options, parts)
    }

    /// The rest of a preparation once the basis is known: the geodesic solver, the samples
    /// and the shell detail the options use.
    fn complete(
        input: ConditionedMesh,
        basis: SpectralBasis,
        laplacian: Option<LaplacianKind>,
        options: &MatchOptions,
        parts: &ShapeParts,
    ) -> Result<Self, PipelineError> {
        let mesh = &input.mesh;
        let geodesic = parts.distances.build(mesh)?;
        // As many as the refinement and the start search take (none for what is off).
        let refined = options
            .refine
            .samples
            .filter(|_| options.refine.kind != RefineKind::None)
            .unwrap_or(0);
        let searched = if options.search.is_on() {
            options.search.samples
        } else {
            0
        };
        let count = refined.max(searched);
        let detail = if options.uses_detail() {
            let context = ShapeContext::new(mesh, &basis)?;
            let shell = ShellDetail {
                k: options.descriptors.detail_k,
            };
            shell.compute(&context)?.into_raw_vec_and_offset().0
        } else {
            Vec::new()
        };
        let samples = euclidean_farthest_points(mesh, count);
        let prepared = Preparation {
            laplacian,
            k_basis: basis.eigenvalues().len(),
            detail_k: options
                .uses_detail()
                .then_some(options.descriptors.detail_k),
        };
        Ok(Self {
            input,
            basis,
            geodesic,
            samples,
            detail,
            prepared,
            symmetry: SymmetryCache::default(),
        })
    }

    /// Checks that this shape can be matched with `options` ([`Preparation::check`]) and,
    /// for a point cloud, that it was meshed with the options' neighbourhoods.
    pub fn check(&self, options: &MatchOptions, label: char) -> Result<(), PipelineError> {
        self.prepared.check(options, label)?;
        match self.input.cloud_neighbors {
            Some(used) if used != options.basis.cloud_neighbors => {
                Err(PipelineError::InvalidOption(format!(
                    "shape {label} was prepared with {used} cloud neighbours, the options ask \
                     for {}: prepare it again with these options",
                    options.basis.cloud_neighbors
                )))
            }
            _ => Ok(()),
        }
    }

    /// The conditioned mesh that every stage works on.
    pub fn mesh(&self) -> &TriMesh {
        &self.input.mesh
    }

    /// Both shapes (meshes or clouds), prepared in parallel with the built-in parts.
    pub fn pair<'a, 'b>(
        a: impl Into<ShapeRef<'a>>,
        b: impl Into<ShapeRef<'b>>,
        options: &MatchOptions,
    ) -> Result<(PreparedShape, PreparedShape), PipelineError> {
        Self::pair_with(a, b, options, &ShapeParts::default())
    }

    /// Both shapes, prepared in parallel with `parts`.
    pub fn pair_with<'a, 'b>(
        a: impl Into<ShapeRef<'a>>,
        b: impl Into<ShapeRef<'b>>,
        options: &MatchOptions,
        parts: &ShapeParts,
    ) -> Result<(PreparedShape, PreparedShape), PipelineError> {
        let (a, b) = (a.into(), b.into());
        let (pa, pb) = rayon::join(
            || PreparedShape::with_parts(a, options, parts, 'A'),
            || PreparedShape::with_parts(b, options, parts, 'B'),
        );
        Ok((pa?, pb?))
    }
}

/// `count` farthest-point samples of B (as M) and of A (as N), the refinement's
/// orientation: prefixes of the prepared samples, computed afresh past them.
pub(crate) fn subsample(a: &PreparedShape, b: &PreparedShape, count: usize) -> Subsample {
    let first = |shape: &PreparedShape| {
        if count <= shape.samples.len() {
            shape.samples[..count].to_vec()
        } else {
            euclidean_farthest_points(shape.mesh(), count)
        }
    };
    Subsample {
        m: first(b),
        n: first(a),
    }
}
