//! The initial functional map from the constraint functions.

use std::fmt;
use std::sync::Arc;

use bfm_descriptors::ConstraintSet;
use bfm_fmap::{
    multiplication_operator, DescriptorPreservation, EigenvalueScaling, Energy, FmapProblem,
    LaplacianCommutativity, OperatorCommutativity, OrientationOperators,
};
use bfm_mesh::TriMesh;
use bfm_spectral::Basis;
use ndarray::{Array2, ArrayView2, Axis};
use rayon::prelude::*;

use crate::error::PipelineError;
use crate::options::{EnergyWeights, FmapSolverKind, MatchOptions};
use crate::shape::PreparedShape;

/// A term of one's own in the functional-map energy ([`crate::MatcherBuilder::energy`]),
/// built for each pair beside the built-in terms of [`crate::EnergyWeights`].
pub trait EnergyTerm: Send + Sync {
    /// Short name, for reports.
    fn name(&self) -> &'static str;

    /// The term's weight in the energy (≥ 0).
    fn weight(&self) -> f64;

    /// The term on `k × k` maps `C` from coefficients on B to coefficients on A, for the
    /// prepared shapes `a`, `b` (their conditioned meshes and bases) and their normalized
    /// `constraints`.
    fn build(
        &self,
        a: &PreparedShape,
        b: &PreparedShape,
        constraints: &ConstraintSet,
        k: usize,
    ) -> Result<Box<dyn Energy>, PipelineError>;
}

/// The energy terms of one's own a matcher adds ([`EnergyTerm`]).
#[derive(Clone, Default)]
pub struct UserTerms(pub Vec<Arc<dyn EnergyTerm>>);

impl fmt::Debug for UserTerms {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_list()
            .entries(self.0.iter().map(|t| t.name()))
            .finish()
    }
}

/// The `k_fmap × k_fmap` map `C` from coefficients on B to coefficients on A (the spectral
/// form of the point map A → B) minimizing the energy of [`fmap_problem`].
pub fn solve_fmap(
    a: &PreparedShape,
    b: &PreparedShape,
    constraints: &ConstraintSet,
    options: &MatchOptions,
) -> Result<Array2<f64>, PipelineError> {
    minimize(&fmap_problem(a, b, constraints, options)?, options)
}

/// The minimizer of `problem` by `options.energy.solver`.
pub fn minimize(
    problem: &FmapProblem,
    options: &MatchOptions,
) -> Result<Array2<f64>, PipelineError> {
    let c = match options.energy.solver {
        FmapSolverKind::Direct => problem.solve(&options.energy.lbfgs)?.0,
        FmapSolverKind::Lbfgs => problem.lbfgs_from_separable(&options.energy.lbfgs)?.0,
    };
    Ok(c)
}

/// The weighted functional-map energy of `options` on `k_fmap × k_fmap` maps (B → A
/// coefficients): descriptor preservation, Laplacian commutativity, descriptor
/// commutativity of every constraint column, and (when on) the orientation-preserving
/// term of every column.
pub fn fmap_problem(
    a: &PreparedShape,
    b: &PreparedShape,
    constraints: &ConstraintSet,
    options: &MatchOptions,
) -> Result<FmapProblem, PipelineError> {
    fmap_problem_with(a, b, constraints, options, &UserTerms::default())
}

/// [`fmap_problem`] with the terms of `user` added, each at its own weight.
pub fn fmap_problem_with(
    a: &PreparedShape,
    b: &PreparedShape,
    constraints: &ConstraintSet,
    options: &MatchOptions,
    user: &UserTerms,
) -> Result<FmapProblem, PipelineError> {
    let meshes = options.energy.orientation.then(|| (a.mesh(), b.mesh()));
    let mut problem = fmap_energy(
        (&a.basis, &b.basis),
        (constraints.a.view(), constraints.b.view()),
        meshes,
        options.basis.k_fmap,
        options.energy.weights,
    )?;
    let k = options.basis.k_fmap;
    for term in &user.0 {
        problem.add(term.weight(), term.build(a, b, constraints, k)?)?;
    }
    Ok(problem)
}

/// The functional-map energy on `k × k` maps from coefficients on B to coefficients on A,
/// for any two bases: descriptor preservation of the corresponding columns of
/// `descriptors` (`n_A × d`, `n_B × d`), Laplacian commutativity (eigenvalues scaled by
/// the largest), the descriptor commutativity of every column and, when the `meshes` are
/// given, its orientation-preserving term, each with its weight of `weights` (0: off).
pub fn fmap_energy(
    (basis_a, basis_b): (&(dyn Basis + Sync), &(dyn Basis + Sync)),
    (descr_a, descr_b): (ArrayView2<'_, f64>, ArrayView2<'_, f64>),
    meshes: Option<(&TriMesh, &TriMesh)>,
    k: usize,
    w: EnergyWeights,
) -> Result<FmapProblem, bfm_fmap::FmapError> {
    // N = A (the shape whose vertices are mapped), M = B.
    let mut problem = FmapProblem::new(k, k);
    problem.add(
        w.descriptors,
        DescriptorPreservation::from_descriptors(basis_b, basis_a, descr_b, descr_a, k, k)?,
    )?;
    if w.laplacian > 0.0 {
        problem.add(
            w.laplacian,
            LaplacianCommutativity::from_bases(
                basis_b,
                basis_a,
                k,
                k,
                EigenvalueScaling::MaxEigenvalue,
            )?,
        )?;
    }
    // The operators of each constraint column, built in parallel and added in order.
    let orientation = meshes
        .filter(|_| w.orientation > 0.0)
        .map(|(mesh_a, mesh_b)| {
            Ok::<_, bfm_fmap::FmapError>((
                OrientationOperators::new(mesh_a, basis_a, k)?,
                OrientationOperators::new(mesh_b, basis_b, k)?,
            ))
        })
        .transpose()?;
    let columns: Vec<_> = descr_a
        .axis_iter(Axis(1))
        .zip(descr_b.axis_iter(Axis(1)))
        .collect();
    let operators = columns
        .into_par_iter()
        .map(|(fa, fb)| {
            let commutativity = (w.commutativity > 0.0)
                .then(|| {
                    let x = multiplication_operator(basis_b, fb, k)?;
                    let y = multiplication_operator(basis_a, fa, k)?;
                    OperatorCommutativity::new(x, y)
                })
                .transpose()?;
            let oriented = orientation
                .as_ref()
                .map(|(on_a, on_b)| {
                    OperatorCommutativity::new(on_b.operator(fb)?, on_a.operator(fa)?)
                })
                .transpose()?;
            Ok((commutativity, oriented))
        })
        .collect::<Result<Vec<_>, bfm_fmap::FmapError>>()?;
    for (commutativity, oriented) in operators {
        if let Some(term) = commutativity {
            problem.add(w.commutativity, term)?;
        }
        if let Some(term) = oriented {
            problem.add(w.orientation, term)?;
        }
    }
    Ok(problem)
}
