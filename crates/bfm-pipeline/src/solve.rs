//! The initial functional map from the constraint functions.

use bfm_descriptors::ConstraintSet;
use bfm_fmap::{
    multiplication_operator, orientation_operator, DescriptorPreservation, EigenvalueScaling,
    FmapProblem, LaplacianCommutativity, OperatorCommutativity,
};
use ndarray::{Array2, Axis};
use rayon::prelude::*;

use crate::error::PipelineError;
use crate::options::{FmapSolverKind, MatchOptions};
use crate::shape::PreparedShape;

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

/// The minimizer of `problem` by `options.fmap_method`.
pub fn minimize(
    problem: &FmapProblem,
    options: &MatchOptions,
) -> Result<Array2<f64>, PipelineError> {
    let c = match options.fmap_method {
        FmapSolverKind::Direct => problem.solve(&options.fmap_solver)?.0,
        FmapSolverKind::Lbfgs => problem.lbfgs_from_separable(&options.fmap_solver)?.0,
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
    let k = options.k_fmap;
    let w = options.weights;
    // N = A (the shape whose vertices are mapped), M = B.
    let mut problem = FmapProblem::new(k, k);
    problem.add(
        w.descriptors,
        DescriptorPreservation::from_descriptors(
            &b.basis,
            &a.basis,
            constraints.b.view(),
            constraints.a.view(),
            k,
            k,
        )?,
    )?;
    if w.laplacian > 0.0 {
        problem.add(
            w.laplacian,
            LaplacianCommutativity::from_bases(
                &b.basis,
                &a.basis,
                k,
                k,
                EigenvalueScaling::MaxEigenvalue,
            )?,
        )?;
    }
    // The operators of each constraint column, built in parallel and added in order.
    let orientation = options.orientation && w.orientation > 0.0;
    let columns: Vec<_> = constraints
        .a
        .axis_iter(Axis(1))
        .zip(constraints.b.axis_iter(Axis(1)))
        .collect();
    let operators = columns
        .into_par_iter()
        .map(|(fa, fb)| {
            let commutativity = (w.commutativity > 0.0)
                .then(|| {
                    let x = multiplication_operator(&b.basis, fb, k)?;
                    let y = multiplication_operator(&a.basis, fa, k)?;
                    OperatorCommutativity::new(x, y)
                })
                .transpose()?;
            let oriented = orientation
                .then(|| {
                    let x = orientation_operator(b.mesh(), &b.basis, fb, k)?;
                    let y = orientation_operator(a.mesh(), &a.basis, fa, k)?;
                    OperatorCommutativity::new(x, y)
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
