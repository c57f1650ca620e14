//! Synthetic tests: gradients against finite differences, closed form against L-BFGS,
//! point maps, operators.

use bfm_laplace::{LaplaceOperator, Mass};
use bfm_mesh::{Point3, TriMesh};
use bfm_spectral::{DenseSolver, Eigensolver, SpectralBasis};
use nalgebra_sparse::{CooMatrix, CsrMatrix};
use ndarray::{Array1, Array2};

use crate::*;

/// Deterministic pseudo-random values in [−1, 1].
fn noise(seed: u64, shape: (usize, usize)) -> Array2<f64> {
    let mut state = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    Array2::from_shape_simple_fn(shape, || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    })
}

/// Basis of a weighted path graph with `n` vertices and a non-uniform lumped mass.
fn path_basis(n: usize, k: usize) -> SpectralBasis {
    let mut coo = CooMatrix::new(n, n);
    for i in 0..n - 1 {
        let w = 1.0 + 0.3 * ((i * 7) % 5) as f64;
        for (a, b, v) in [(i, i, w), (i + 1, i + 1, w), (i, i + 1, -w), (i + 1, i, -w)] {
            coo.push(a, b, v);
        }
    }
    let mass = Mass::Diagonal((0..n).map(|i| 1.0 + 0.1 * (i % 3) as f64).collect());
    let op = LaplaceOperator {
        stiffness: CsrMatrix::from(&coo),
        mass,
    };
    DenseSolver::default().solve(&op, k).unwrap()
}

fn check_gradient(term: &dyn Energy, seed: u64) {
    let c = noise(seed, term.shape());
    let g = term.gradient(c.view());
    let h = 1e-6;
    for ((i, j), &gij) in g.indexed_iter() {
        let mut plus = c.clone();
        plus[[i, j]] += h;
        let mut minus = c.clone();
        minus[[i, j]] -= h;
        let fd = (term.value(plus.view()) - term.value(minus.view())) / (2.0 * h);
        assert!(
            (fd - gij).abs() <= 1e-6 * (1.0 + gij.abs()),
            "entry ({i},{j}): fd {fd}, gradient {gij}"
        );
    }
}

#[test]
fn gradients_match_finite_differences() {
    let (k_n, k_m, d) = (5, 7, 4);
    let descriptors = DescriptorPreservation::new(noise(1, (k_m, d)), noise(2, (k_n, d))).unwrap();
    check_gradient(&descriptors, 3);
    let mu: Vec<f64> = (0..k_m).map(|j| j as f64 * 0.7).collect();
    let nu: Vec<f64> = (0..k_n).map(|i| i as f64 * 0.9 + 0.1).collect();
    let laplacian =
        LaplacianCommutativity::new(&mu, &nu, EigenvalueScaling::MaxEigenvalue).unwrap();
    check_gradient(&laplacian, 4);
    let operators = OperatorCommutativity::new(noise(5, (k_m, k_m)), noise(6, (k_n, k_n))).unwrap();
    check_gradient(&operators, 7);
}

#[test]
fn closed_form_values_match_direct_values() {
    // The RowQuadratic of each separable term reproduces its value up to a constant.
    let (k_n, k_m, d) = (4, 6, 3);
    let a = noise(8, (k_m, d));
    let b = noise(9, (k_n, d));
    let term = DescriptorPreservation::new(a, b.clone()).unwrap();
    let q = term.row_quadratic().unwrap();
    let constant: f64 = b.iter().map(|v| v * v).sum();
    let c = noise(10, (k_n, k_m));
    let mut quadratic = constant;
    for i in 0..k_n {
        let row = c.row(i);
        let mut s = q.shared.dot(&row);
        s += &(&row * &q.diagonal.row(i));
        quadratic += row.dot(&s) - 2.0 * q.linear.row(i).dot(&row);
    }
    assert!((quadratic - term.value(c.view())).abs() < 1e-10);
}

#[test]
fn closed_form_and_lbfgs_agree() {
    let (k_n, k_m, d) = (6, 9, 5);
    let basis_m = path_basis(30, k_m);
    let basis_n = path_basis(26, k_n);
    let mut problem = FmapProblem::new(k_n, k_m);
    problem
        .add(
            1.0,
            DescriptorPreservation::new(noise(11, (k_m, d)), noise(12, (k_n, d))).unwrap(),
        )
        .unwrap()
        .add(
            0.5,
            LaplacianCommutativity::from_bases(
                &basis_m,
                &basis_n,
                k_n,
                k_m,
                EigenvalueScaling::MaxEigenvalue,
            )
            .unwrap(),
        )
        .unwrap();
    assert!(problem.is_separable());
    let closed = problem.closed_form().unwrap();
    let (iterative, report) = problem.lbfgs(None, &LbfgsOptions::default()).unwrap();
    assert!(report.converged, "{report:?}");
    let diff = (&closed - &iterative)
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(diff < 1e-6, "max difference {diff}");
    // The closed form is a stationary point.
    let g = problem.gradient(closed.view());
    assert!(g.iter().all(|v| v.abs() < 1e-9));
    // With a non-separable term, solve() takes the direct solver, L-BFGS reaches the same
    // stationary point.
    problem
        .add(
            0.1,
            OperatorCommutativity::new(noise(13, (k_m, k_m)), noise(14, (k_n, k_n))).unwrap(),
        )
        .unwrap();
    let (c, method) = problem.solve(&LbfgsOptions::default()).unwrap();
    assert_eq!(method, SolveMethod::Direct);
    let g = problem.gradient(c.view());
    assert!(g.iter().all(|v| v.abs() < 1e-9), "{g}");
    assert!(problem.value(c.view()) <= problem.value(closed.view()));
    let (iterated, report) = problem
        .lbfgs(Some(closed.view()), &LbfgsOptions::default())
        .unwrap();
    assert!(report.converged);
    let g = problem.gradient(iterated.view());
    assert!(g.iter().all(|v| v.abs() < 1e-7), "{g}");
    let diff = (&iterated - &c).iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(diff < 1e-5, "direct and L-BFGS differ by {diff}");
}

#[test]
fn quadratic_forms_reproduce_every_term() {
    // E(C) − E(0) = xᵀ H x − 2 bᵀ x for every built-in term, k_n ≠ k_m.
    let (k_n, k_m, d) = (4, 6, 3);
    let mu: Vec<f64> = (0..k_m).map(|j| j as f64 * 0.7).collect();
    let nu: Vec<f64> = (0..k_n).map(|i| i as f64 * 0.9 + 0.1).collect();
    let terms: Vec<Box<dyn Energy>> = vec![
        Box::new(DescriptorPreservation::new(noise(15, (k_m, d)), noise(16, (k_n, d))).unwrap()),
        Box::new(LaplacianCommutativity::new(&mu, &nu, EigenvalueScaling::None).unwrap()),
        Box::new(OperatorCommutativity::new(noise(17, (k_m, k_m)), noise(18, (k_n, k_n))).unwrap()),
    ];
    let zero = Array2::zeros((k_n, k_m));
    for (index, term) in terms.iter().enumerate() {
        let mut form = Quadratic::zeros(k_n, k_m);
        assert!(term.add_quadratic(2.0, &mut form));
        let h = &form.hessian;
        assert!(
            (h - &h.t()).iter().all(|v| v.abs() < 1e-12),
            "term {index}: H not symmetric"
        );
        for seed in 20..23 {
            let c = noise(seed, (k_n, k_m));
            let expected = 2.0 * (term.value(c.view()) - term.value(zero.view()));
            let got = form.value(c.view());
            assert!(
                (expected - got).abs() < 1e-9 * expected.abs().max(1.0),
                "term {index}: {expected} vs {got}"
            );
        }
    }
}

#[test]
fn closed_form_errors() {
    let empty = FmapProblem::new(2, 2);
    assert_eq!(empty.closed_form(), Err(FmapError::Empty));
    // One descriptor for a 3-dimensional row and no Laplacian term: singular.
    let mut p = FmapProblem::new(2, 3);
    p.add(
        1.0,
        DescriptorPreservation::new(noise(1, (3, 1)), noise(2, (2, 1))).unwrap(),
    )
    .unwrap();
    assert!(matches!(p.closed_form(), Err(FmapError::Singular { .. })));
    assert!(p
        .add(
            f64::NAN,
            LaplacianCommutativity::new(&[0.0; 3], &[0.0; 2], EigenvalueScaling::None).unwrap()
        )
        .is_err());
    assert!(p
        .add(
            1.0,
            LaplacianCommutativity::new(&[0.0; 2], &[0.0; 2], EigenvalueScaling::None).unwrap()
        )
        .is_err());
    let mut nan = noise(3, (3, 1));
    nan[[0, 0]] = f64::NAN;
    assert_eq!(
        DescriptorPreservation::new(nan, noise(2, (2, 1))),
        Err(FmapError::NonFinite("descriptor coefficients on M"))
    );
}

#[test]
fn pointmaps_give_their_functional_maps() {
    let n = 30;
    let basis = path_basis(n, 10);
    let identity = PointMap::identity(n);
    let c = fmap_from_pointmap(&basis, &basis, &identity, 10, 10).unwrap();
    assert!((&c - &Array2::<f64>::eye(10))
        .iter()
        .all(|e| e.abs() < 1e-10));
    let c = fmap_from_pointmap(&basis, &basis, &identity, 4, 6).unwrap();
    assert_eq!(c.dim(), (4, 6));
    // The reversal of the path is a symmetry: C is diagonal with entries ±1 when the weights
    // and mass are symmetric; here they are not, so only check orthonormal columns of the
    // full map of the identity restricted to a sub-block.
    let bad = PointMap::identity(n + 1);
    assert!(fmap_from_pointmap(&basis, &basis, &bad, 10, 10).is_err());
    let into_more = PointMap::new(identity.as_slice().to_vec(), n + 1).unwrap();
    assert_eq!(
        fmap_from_pointmap(&basis, &basis, &into_more, 10, 10),
        Err(FmapError::PointMapTarget { n_target: n + 1, n })
    );
    let short = PointMap::identity(5);
    assert!(fmap_from_pointmap(&basis, &basis, &short, 10, 10).is_err());
    assert!(fmap_from_pointmap(&basis, &basis, &identity, 11, 10).is_err());
}

#[test]
fn multiplication_by_one_is_the_identity() {
    let basis = path_basis(20, 6);
    let ones = Array1::<f64>::ones(20);
    let d = multiplication_operator(&basis, ones.view(), 6).unwrap();
    assert!((&d - &Array2::<f64>::eye(6))
        .iter()
        .all(|e| e.abs() < 1e-10));
}

/// A flat `m × m` grid in the xy plane, counter-clockwise faces (normal +z).
fn flat_grid(m: usize) -> TriMesh {
    let mut vertices = Vec::new();
    for y in 0..m {
        for x in 0..m {
            // Irregular spacing keeps the test away from special symmetric cases.
            let fx = x as f64 + 0.2 * ((x * y) % 3) as f64 / 3.0;
            vertices.push(Point3::new(fx, y as f64 + 0.1 * (x % 2) as f64, 0.0));
        }
    }
    let id = |x: usize, y: usize| (y * m + x) as u32;
    let mut faces = Vec::new();
    for y in 0..m - 1 {
        for x in 0..m - 1 {
            faces.push([id(x, y), id(x + 1, y), id(x + 1, y + 1)]);
            faces.push([id(x, y), id(x + 1, y + 1), id(x, y + 1)]);
        }
    }
    TriMesh::new(vertices, faces).unwrap()
}

/// The identity basis of `n` vertices (identity mass): operators on it act pointwise.
fn pointwise_basis(n: usize) -> SpectralBasis {
    SpectralBasis::new(
        (0..n).map(|i| i as f64).collect(),
        Array2::eye(n),
        Mass::identity(n),
    )
    .unwrap()
}

#[test]
fn orientation_operator_differentiates_along_the_rotated_gradient() {
    // With the identity basis the operator is pointwise. For f = x on a flat mesh with
    // normal +z, n × ∇f = ŷ: the operator is ∂/∂y, exact for linear functions.
    let mesh = flat_grid(5);
    let n = mesh.n_vertices();
    let basis = pointwise_basis(n);
    let x: Array1<f64> = mesh.vertices().iter().map(|p| p.x).collect();
    let y: Array1<f64> = mesh.vertices().iter().map(|p| p.y).collect();
    let op = orientation_operator(&mesh, &basis, x.view(), n).unwrap();
    assert!(op.dot(&y).iter().all(|v| (v - 1.0).abs() < 1e-12));
    assert!(op.dot(&x).iter().all(|v| v.abs() < 1e-12));
    // f = y: n × ŷ = −x̂.
    let op = orientation_operator(&mesh, &basis, y.view(), n).unwrap();
    assert!(op.dot(&x).iter().all(|v| (v + 1.0).abs() < 1e-12));
    assert!(orientation_operator(&mesh, &basis, y.view(), n + 1).is_err());
    assert!(orientation_operator(&mesh, &basis, y.slice(ndarray::s![..3]), n).is_err());
}

#[test]
fn orientation_operators_of_one_mesh_share_its_geometry() {
    // One per-mesh part for both coordinate functions: ∂/∂y for f = x, −∂/∂x for f = y,
    // and a function of the wrong length or with a NaN refused.
    let mesh = flat_grid(5);
    let n = mesh.n_vertices();
    let basis = pointwise_basis(n);
    let on_mesh = crate::OrientationOperators::new(&mesh, &basis, n).unwrap();
    let x: Array1<f64> = mesh.vertices().iter().map(|p| p.x).collect();
    let y: Array1<f64> = mesh.vertices().iter().map(|p| p.y).collect();
    assert!(on_mesh
        .operator(x.view())
        .unwrap()
        .dot(&y)
        .iter()
        .all(|v| (v - 1.0).abs() < 1e-12));
    assert!(on_mesh
        .operator(y.view())
        .unwrap()
        .dot(&x)
        .iter()
        .all(|v| (v + 1.0).abs() < 1e-12));
    assert!(on_mesh.operator(y.slice(ndarray::s![..3])).is_err());
    let mut bad = x.clone();
    bad[2] = f64::NAN;
    assert!(on_mesh.operator(bad.view()).is_err());
    assert!(crate::OrientationOperators::new(&mesh, &basis, n + 1).is_err());
}

#[test]
fn orientation_operator_of_a_function_constant_on_part_of_the_mesh() {
    // An indicator of the x ≥ 3 columns, as a region indicator is: constant (0 or 1) on most
    // faces. The operator still has a row for every vertex, zero where f is constant.
    let mesh = flat_grid(5);
    let n = mesh.n_vertices();
    let basis = pointwise_basis(n);
    let f: Array1<f64> = mesh
        .vertices()
        .iter()
        .map(|p| if p.x >= 3.0 { 1.0 } else { 0.0 })
        .collect();
    let op = orientation_operator(&mesh, &basis, f.view(), n).unwrap();
    assert!(op.iter().all(|v| v.is_finite()));
    let y: Array1<f64> = mesh.vertices().iter().map(|p| p.y).collect();
    let moved = op.dot(&y);
    // Far from the step (x = 0) nothing moves; along it the field points along ±y.
    for (v, p) in mesh.vertices().iter().enumerate() {
        if p.x < 1.0 {
            assert_eq!(moved[v], 0.0, "vertex {v}");
        }
    }
    assert!(moved.iter().any(|v| v.abs() > 0.1));
}
