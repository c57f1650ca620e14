//! Accuracy measures of a computed basis, used by tests, examples and benchmarks.

use bfm_laplace::LaplaceOperator;
use ndarray::{Array2, Axis};

use crate::basis::Basis;
use crate::mass::mass_times;

/// `‖WΦ − MΦΛ‖_F / ‖MΦΛ‖_F`: the relative residual of all eigenpairs together.
pub fn relative_residual(operator: &LaplaceOperator, basis: &impl Basis) -> f64 {
    let phi = basis.eigenvectors();
    let mut w_phi = Array2::<f64>::zeros(phi.raw_dim());
    for (i, row) in operator.stiffness.row_iter().enumerate() {
        let mut dst = w_phi.row_mut(i);
        for (&j, &v) in row.col_indices().iter().zip(row.values()) {
            dst.scaled_add(v, &phi.row(j));
        }
    }
    let mut m_phi_lambda = mass_times(&operator.mass, phi);
    for (mut col, &l) in m_phi_lambda.axis_iter_mut(Axis(1)).zip(basis.eigenvalues()) {
        col *= l;
    }
    let diff = (&w_phi - &m_phi_lambda).iter().map(|x| x * x).sum::<f64>();
    let reference = m_phi_lambda.iter().map(|x| x * x).sum::<f64>();
    (diff / reference).sqrt()
}

/// `max |ΦᵀMΦ − I|`: the loss of M-orthonormality.
pub fn orthonormality_error(basis: &impl Basis) -> f64 {
    let phi = basis.eigenvectors();
    let gram = phi.t().dot(&mass_times(basis.mass(), phi));
    gram.indexed_iter()
        .map(|((i, j), &g)| (g - if i == j { 1.0 } else { 0.0 }).abs())
        .fold(0.0, f64::max)
}

/// Sine of the largest principal angle between the spans of columns `columns` of two bases
/// on the same mass: `max_j ‖(I − P_a) φ_b,j‖_M` over those columns of `b`, with `P_a` the
/// M-orthogonal projector onto `a`'s columns. Eigenvectors of a repeated eigenvalue are not
/// unique; their span is, so this is how two solvers' eigenspaces are compared.
pub fn subspace_sine(a: &impl Basis, b: &impl Basis, columns: std::ops::Range<usize>) -> f64 {
    let pa = a.eigenvectors();
    let pa = pa.slice(ndarray::s![.., columns.clone()]);
    let pb = b.eigenvectors();
    let pb = pb.slice(ndarray::s![.., columns]);
    let coefficients = pa.t().dot(&mass_times(a.mass(), pb));
    let rest = &pb - &pa.dot(&coefficients);
    let m_rest = mass_times(a.mass(), rest.view());
    rest.axis_iter(Axis(1))
        .zip(m_rest.axis_iter(Axis(1)))
        .map(|(r, mr)| r.dot(&mr).max(0.0).sqrt())
        .fold(0.0, f64::max)
}
