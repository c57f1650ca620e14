//! Solver tests on graph Laplacians with known spectra.

use bfm_laplace::{LaplaceOperator, Mass};
use nalgebra_sparse::{CooMatrix, CsrMatrix};
use std::f64::consts::PI;

use crate::{
    orthonormality_error, relative_residual, subspace_sine, Basis, DenseSolver, Eigensolver, Shift,
    ShiftInvertLanczos, SpectralError,
};

/// Graph Laplacian from an edge list (unit weights).
fn graph_laplacian(n: usize, edges: &[(usize, usize)]) -> CsrMatrix<f64> {
    let mut coo = CooMatrix::new(n, n);
    for &(a, b) in edges {
        coo.push(a, a, 1.0);
        coo.push(b, b, 1.0);
        coo.push(a, b, -1.0);
        coo.push(b, a, -1.0);
    }
    CsrMatrix::from(&coo)
}

fn path(n: usize) -> Vec<(usize, usize)> {
    (0..n - 1).map(|i| (i, i + 1)).collect()
}

/// `rows × cols` grid graph, vertex `i + j·rows`.
fn grid(rows: usize, cols: usize) -> Vec<(usize, usize)> {
    let id = |i: usize, j: usize| i + j * rows;
    let mut e = Vec::new();
    for j in 0..cols {
        for i in 0..rows {
            if i + 1 < rows {
                e.push((id(i, j), id(i + 1, j)));
            }
            if j + 1 < cols {
                e.push((id(i, j), id(i, j + 1)));
            }
        }
    }
    e
}

/// Deterministic masses in [0.5, 1.5).
fn random_mass(n: usize) -> Mass {
    Mass::Diagonal(
        (0..n)
            .map(|i| 1.0 + 0.5 * ((i as f64 * 1.618).sin()))
            .collect(),
    )
}

fn lanczos(block_size: usize) -> ShiftInvertLanczos {
    ShiftInvertLanczos {
        block_size,
        ..Default::default()
    }
}

#[test]
fn path_graph_matches_analytic_spectrum() {
    let n = 400;
    let op = LaplaceOperator {
        stiffness: graph_laplacian(n, &path(n)),
        mass: Mass::identity(n),
    };
    for b in [1, 3, 4] {
        let basis = lanczos(b).solve(&op, 20).unwrap();
        for (j, &l) in basis.eigenvalues().iter().enumerate() {
            let exact = 2.0 - 2.0 * (PI * j as f64 / n as f64).cos();
            assert!((l - exact).abs() < 1e-12, "b={b} j={j}: {l} vs {exact}");
        }
        assert!(relative_residual(&op, &basis) < 1e-9);
        assert!(orthonormality_error(&basis) < 1e-12);
    }
}

#[test]
fn agrees_with_dense_on_grid_with_random_mass() {
    // 2D grid: eigenvalues (2−2cos πa/R)+(2−2cos πb/C) with multiplicities for R = C.
    let (r, c) = (15, 15);
    let n = r * c;
    let op = LaplaceOperator {
        stiffness: graph_laplacian(n, &grid(r, c)),
        mass: random_mass(n),
    };
    let dense = DenseSolver::default().solve(&op, 40).unwrap();
    for b in [1, 4] {
        let basis = lanczos(b).solve(&op, 40).unwrap();
        assert_eq!(basis.eigenvalues().len(), 40);
        let top = dense.eigenvalues()[39];
        for (a, d) in basis.eigenvalues().iter().zip(dense.eigenvalues()) {
            assert!((a - d).abs() < 1e-9 * top, "{a} vs {d}");
        }
        for cluster in clusters(dense.eigenvalues()) {
            assert!(
                subspace_sine(&dense, &basis, cluster.clone()) < 1e-6,
                "{cluster:?}"
            );
        }
        assert!(orthonormality_error(&basis) < 1e-12);
    }
}

/// Column ranges of (numerically) equal eigenvalues, excluding one cut off at the end.
fn clusters(values: &[f64]) -> Vec<std::ops::Range<usize>> {
    let same = |a: f64, b: f64| (a - b).abs() <= 1e-6 * b.abs().max(1e-3);
    let mut out = Vec::new();
    let mut start = 0;
    for i in 1..=values.len() {
        if i == values.len() || !same(values[i - 1], values[i]) {
            out.push(start..i);
            start = i;
        }
    }
    out.pop();
    out
}

#[test]
fn sparse_mass_agrees_with_dense() {
    // Path with a consistent (tridiagonal) P1 mass: h/6·[2 1; 1 2] per element.
    let n = 120;
    let h = 1.0 / (n - 1) as f64;
    let mut coo = CooMatrix::new(n, n);
    for (a, b) in path(n) {
        for (i, j, v) in [(a, a, 2.0), (b, b, 2.0), (a, b, 1.0), (b, a, 1.0)] {
            coo.push(i, j, v * h / 6.0);
        }
    }
    let mut w = CooMatrix::new(n, n);
    for (i, j, v) in graph_laplacian(n, &path(n)).triplet_iter() {
        w.push(i, j, v / h);
    }
    let op = LaplaceOperator {
        stiffness: CsrMatrix::from(&w),
        mass: Mass::Sparse(CsrMatrix::from(&coo)),
    };
    let dense = DenseSolver::default().solve(&op, 10).unwrap();
    let basis = ShiftInvertLanczos::default().solve(&op, 10).unwrap();
    for (j, (a, d)) in basis
        .eigenvalues()
        .iter()
        .zip(dense.eigenvalues())
        .enumerate()
    {
        assert!((a - d).abs() < 1e-9 * dense.eigenvalues()[9]);
        // FEM on [0,1] with Neumann ends: ≈ (πj)²
        assert!((a - (PI * j as f64).powi(2)).abs() < 0.01 * (PI * j as f64).powi(2) + 1e-9);
    }
    assert!(subspace_sine(&dense, &basis, 0..10) < 1e-7);
    assert!(orthonormality_error(&basis) < 1e-12);
}

#[test]
fn disconnected_graph_has_one_zero_per_component() {
    let n = 300;
    let mut edges = path(150);
    edges.extend(path(150).into_iter().map(|(a, b)| (a + 150, b + 150)));
    let op = LaplaceOperator {
        stiffness: graph_laplacian(n, &edges),
        mass: random_mass(n),
    };
    let basis = ShiftInvertLanczos::default().solve(&op, 6).unwrap();
    let l = basis.eigenvalues();
    assert!(l[0].abs() < 1e-10 && l[1].abs() < 1e-10, "{l:?}");
    assert!(l[2] > 1e-5);
    let dense = DenseSolver::default().solve(&op, 6).unwrap();
    assert!(subspace_sine(&dense, &basis, 0..2) < 1e-8);
}

#[test]
fn invariant_krylov_space_deflates() {
    // Complete graph K_60: eigenvalues 0 and 60 (multiplicity 59). A block of 4 spans an
    // invariant space after one step, so most new columns deflate.
    let n = 60;
    let edges: Vec<_> = (0..n)
        .flat_map(|a| (a + 1..n).map(move |b| (a, b)))
        .collect();
    let op = LaplaceOperator {
        stiffness: graph_laplacian(n, &edges),
        mass: Mass::identity(n),
    };
    let basis = lanczos(4).solve(&op, 8).unwrap();
    let l = basis.eigenvalues();
    assert!(l[0].abs() < 1e-10);
    assert!(l[1..].iter().all(|&x| (x - 60.0).abs() < 1e-9), "{l:?}");
    assert!(orthonormality_error(&basis) < 1e-12);
}

#[test]
fn deterministic_and_sign_convention() {
    let n = 200;
    let op = LaplaceOperator {
        stiffness: graph_laplacian(n, &grid(20, 10)),
        mass: random_mass(n),
    };
    let a = ShiftInvertLanczos::default().solve(&op, 12).unwrap();
    let b = ShiftInvertLanczos::default().solve(&op, 12).unwrap();
    assert_eq!(a, b);
    for col in a.eigenvectors().columns() {
        let max = col
            .iter()
            .fold(0.0f64, |m, &v| if v.abs() > m.abs() { v } else { m });
        assert!(max > 0.0);
    }
}

#[test]
fn small_problems_fall_back_to_dense_and_errors_are_clear() {
    let n = 12;
    let op = LaplaceOperator {
        stiffness: graph_laplacian(n, &path(n)),
        mass: Mass::identity(n),
    };
    let basis = ShiftInvertLanczos::default().solve(&op, 11).unwrap();
    assert!((basis.eigenvalues()[10] - (2.0 - 2.0 * (PI * 10.0 / 12.0).cos())).abs() < 1e-12);
    let solver = ShiftInvertLanczos::default();
    assert_eq!(solver.solve(&op, 0), Err(SpectralError::ZeroK));
    assert_eq!(
        solver.solve(&op, 12),
        Err(SpectralError::TooManyEigenpairs { k: 12, n: 12 })
    );
    assert_eq!(
        DenseSolver { max_n: 10 }.solve(&op, 2),
        Err(SpectralError::TooLargeForDense { n: 12, max: 10 })
    );
    let positive = ShiftInvertLanczos {
        shift: Shift::Absolute(0.5),
        ..Default::default()
    };
    let big = LaplaceOperator {
        stiffness: graph_laplacian(100, &path(100)),
        mass: Mass::identity(100),
    };
    assert!(matches!(
        positive.solve(&big, 3),
        Err(SpectralError::InvalidParameter(_))
    ));
    // −W is negative semi-definite: W − σM is not positive definite for small |σ|.
    let mut neg = CooMatrix::new(100, 100);
    for (i, j, v) in big.stiffness.triplet_iter() {
        neg.push(i, j, -v);
    }
    let indefinite = LaplaceOperator {
        stiffness: CsrMatrix::from(&neg),
        mass: Mass::identity(100),
    };
    let fixed = ShiftInvertLanczos {
        shift: Shift::Absolute(-0.01),
        ..Default::default()
    };
    assert!(matches!(
        fixed.solve(&indefinite, 3),
        Err(SpectralError::Factorization(_))
    ));
}

#[test]
fn stats_account_for_the_solve_and_threads_do_not_change_the_result() {
    // 40 × 40 grid: many clustered eigenvalues, several restarts at k = 60.
    let (r, c) = (40, 40);
    let n = r * c;
    let op = LaplaceOperator {
        stiffness: graph_laplacian(n, &grid(r, c)),
        mass: random_mass(n),
    };
    let k = 60;
    let (basis, stats) = ShiftInvertLanczos::default()
        .solve_with_stats(&op, k)
        .unwrap();
    assert!(!stats.dense);
    assert!(stats.factor_len >= n);
    assert!(stats.block_steps > 0 && stats.projection_passes >= stats.block_steps);
    let &(_, last_converged) = stats.rounds.last().unwrap();
    assert!(last_converged >= k);
    assert!(stats.rounds[..stats.rounds.len() - 1]
        .iter()
        .all(|&(_, c)| c < k));
    let phases = stats.factor + stats.apply + stats.orthogonalize + stats.rayleigh_ritz;
    assert!(phases + stats.rotate + stats.refine <= stats.total);
    assert!(relative_residual(&op, &basis) < 1e-11);
    assert!(orthonormality_error(&basis) < 1e-13);

    let two = ShiftInvertLanczos {
        threads: 2,
        ..Default::default()
    }
    .solve(&op, k)
    .unwrap();
    let top = basis.eigenvalues()[k - 1];
    for (a, b) in basis.eigenvalues().iter().zip(two.eigenvalues()) {
        assert!((a - b).abs() < 1e-11 * top, "{a} vs {b}");
    }
}

#[test]
fn sparse_mass_takes_the_unfused_projection_path() {
    // The same problem with its diagonal mass stored as a sparse matrix: identical spectrum.
    let n = 300;
    let op = LaplaceOperator {
        stiffness: graph_laplacian(n, &grid(20, 15)),
        mass: random_mass(n),
    };
    let Mass::Diagonal(d) = &op.mass else {
        unreachable!()
    };
    let mut coo = CooMatrix::new(n, n);
    for (i, &v) in d.iter().enumerate() {
        coo.push(i, i, v);
    }
    let sparse = LaplaceOperator {
        stiffness: op.stiffness.clone(),
        mass: Mass::Sparse(CsrMatrix::from(&coo)),
    };
    let a = ShiftInvertLanczos::default().solve(&op, 30).unwrap();
    let b = ShiftInvertLanczos::default().solve(&sparse, 30).unwrap();
    let top = a.eigenvalues()[29];
    for (x, y) in a.eigenvalues().iter().zip(b.eigenvalues()) {
        assert!((x - y).abs() < 1e-11 * top, "{x} vs {y}");
    }
    assert!(relative_residual(&sparse, &b) < 1e-11);
}
