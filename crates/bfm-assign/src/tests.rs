//! Synthetic tests of the recovery methods on random embeddings.

use ndarray::{Array2, ArrayView2};

use crate::rng::Lcg;
use crate::*;

fn noise(seed: u64, shape: (usize, usize)) -> Array2<f64> {
    let mut state = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    Array2::from_shape_simple_fn(shape, || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    })
}

/// A deterministic source of uniform numbers in `[0, 1)` (64-bit LCG), for the unit tests
/// of the search structures.
pub(crate) fn uniform(seed: u64) -> impl FnMut() -> f64 {
    let mut rng = Lcg(seed);
    move || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64
}

fn permutation(n: usize, seed: u64) -> Vec<usize> {
    let mut p: Vec<usize> = (0..n).collect();
    let mut rng = Lcg(seed | 1);
    for i in (1..n).rev() {
        p.swap(i, rng.below(i + 1));
    }
    p
}

fn cost(phi_m: ArrayView2<'_, f64>, queries: ArrayView2<'_, f64>, t: &[usize]) -> f64 {
    t.iter()
        .enumerate()
        .map(|(i, &v)| {
            phi_m
                .row(v)
                .iter()
                .zip(queries.row(i))
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<f64>()
        })
        .sum()
}

fn methods() -> Vec<Box<dyn PointMapRecovery>> {
    vec![
        Box::new(NearestNeighbor::default()),
        Box::new(NearestNeighbor {
            search: Search::BruteForce,
        }),
        Box::new(ExactAssignment::default()),
        Box::new(Balanced::default()),
    ]
}

#[test]
fn identity_and_permutations_are_recovered() {
    let phi = noise(1, (200, 8));
    let c = Array2::eye(8);
    let identity = PointMap::identity(200);
    let perm = permutation(200, 5);
    let shuffled = phi.select(ndarray::Axis(0), &perm);
    for m in methods() {
        assert_eq!(
            m.recover(phi.view(), phi.view(), c.view()).unwrap(),
            identity,
            "{}",
            m.name()
        );
        assert_eq!(
            m.recover(phi.view(), shuffled.view(), c.view()).unwrap(),
            PointMap::from_indices(perm.iter().copied(), 200).unwrap(),
            "{}",
            m.name()
        );
    }
}

#[test]
fn exact_is_a_cheaper_bijection() {
    // A noisy C: nearest neighbour is many-to-one, the assignment a bijection of no higher cost.
    let (n, k) = (300, 6);
    let phi_m = noise(2, (n, k));
    let phi_n = noise(3, (n, k));
    let c = Array2::eye(k) + noise(4, (k, k)) * 0.3;
    let targets = phi_m.dot(&c.t());
    let nn = NearestNeighbor::default()
        .recover(phi_m.view(), phi_n.view(), c.view())
        .unwrap();
    let exact = ExactAssignment::default()
        .recover(phi_m.view(), phi_n.view(), c.view())
        .unwrap();
    assert!(nn.many_to_one() > 0);
    assert_eq!(exact.many_to_one(), 0);
    let (nn, exact): (Vec<usize>, Vec<usize>) = (nn.iter().collect(), exact.iter().collect());
    let (cn, ce) = (
        cost(targets.view(), phi_n.view(), &nn),
        cost(targets.view(), phi_n.view(), &exact),
    );
    assert!(
        ce >= cn - 1e-9,
        "nearest neighbour is the unconstrained minimum"
    );
    // Optimality against a swap of any two assignments (2-opt).
    for a in 0..n {
        for b in a + 1..n {
            let mut swapped = exact.clone();
            swapped.swap(a, b);
            assert!(cost(targets.view(), phi_n.view(), &swapped) >= ce - 1e-9);
        }
    }
}

#[test]
fn exact_handles_rectangular_and_large_inputs() {
    let phi_m = noise(5, (50, 4));
    let phi_n = noise(6, (30, 4));
    let c = Array2::eye(4);
    // Fewer vertices on N: injective.
    let t = ExactAssignment::default()
        .recover(phi_m.view(), phi_n.view(), c.view())
        .unwrap();
    assert_eq!((t.len(), t.many_to_one(), t.n_target()), (30, 0, 50));
    // More vertices on N: every vertex of M used exactly once by the matched part.
    let partial = ExactAssignment::default()
        .assign(phi_n.view(), phi_m.view(), c.view())
        .unwrap();
    let mut used: Vec<usize> = partial.iter().flatten().copied().collect();
    assert_eq!(used.len(), 30);
    used.sort_unstable();
    used.dedup();
    assert_eq!(used.len(), 30);
    let small = ExactAssignment {
        max_edges: 100,
        ..ExactAssignment::default()
    };
    assert!(matches!(
        small.recover(phi_m.view(), phi_n.view(), c.view()),
        Err(AssignError::TooLarge {
            rows: 30,
            cols: 50,
            ..
        })
    ));
}

/// The dense optimum (reference solver) of the squared distances between the rows.
fn dense_optimum(rows: ArrayView2<'_, f64>, cols: ArrayView2<'_, f64>) -> f64 {
    let (n_r, n_c) = (rows.nrows(), cols.nrows());
    let cost: Vec<f64> = (0..n_r)
        .flat_map(|i| {
            (0..n_c).map(move |j| {
                rows.row(i)
                    .iter()
                    .zip(cols.row(j))
                    .map(|(a, b)| (a - b) * (a - b))
                    .sum::<f64>()
            })
        })
        .collect();
    let a = crate::lsap::assign_rows(&cost, n_r, n_c);
    a.iter().enumerate().map(|(i, &j)| cost[i * n_c + j]).sum()
}

/// The certified sparse solve equals the dense optimum on problems built to defeat a
/// candidate graph: embeddings collapsed onto few clusters (every row's nearest columns
/// are the same few, so the optimum uses far ones), rectangular problems, duplicated
/// points, many dummy rows, and a single candidate per row.
#[test]
fn certified_sparse_assignment_equals_the_dense_optimum() {
    let mut cases = Vec::new();
    for (seed, n_r, n_c, d) in [
        (1, 200, 200, 3),
        (2, 150, 180, 5),
        (3, 1, 7, 2),
        (4, 64, 64, 1),
    ] {
        cases.push((noise(seed, (n_r, d)), noise(seed + 100, (n_c, d))));
    }
    // Rows collapsed onto 3 points, columns spread: many-to-one in the extreme.
    let spread = noise(11, (120, 4));
    let collapsed = Array2::from_shape_fn((120, 4), |(i, l)| spread[[i % 3, l]] * 0.1);
    cases.push((collapsed.clone(), spread.clone()));
    // Duplicated columns (exact ties) and a rectangular collapsed problem.
    let dup = Array2::from_shape_fn((90, 2), |(i, l)| spread[[i / 3, l]]);
    cases.push((noise(12, (60, 2)), dup));
    cases.push((
        collapsed.slice(ndarray::s![..40, ..]).to_owned(),
        spread.clone(),
    ));
    // Many dummy rows whose potentials differ: 30 and 350 spare columns, random and with
    // the rows collapsed onto 5 points.
    cases.push((noise(13, (300, 3)), noise(14, (330, 3))));
    cases.push((noise(15, (50, 2)), noise(16, (400, 2))));
    let few = Array2::from_shape_fn((100, 4), |(i, l)| spread[[i % 5, l]] * 0.5);
    cases.push((few, noise(17, (200, 4))));
    for candidates in [1, 4, 16] {
        let solver = ExactAssignment {
            candidates,
            ..ExactAssignment::default()
        };
        for (rows, cols) in &cases {
            let a = solver.solve(rows.view(), cols.view()).unwrap();
            let mut used = a.col_of_row.clone();
            used.sort_unstable();
            used.dedup();
            assert_eq!(used.len(), rows.nrows(), "injective");
            let want = dense_optimum(rows.view(), cols.view());
            assert!(
                (a.cost - want).abs() <= 1e-9 * want.max(1e-300),
                "{} × {} with {candidates} candidates: {} against the dense {want}",
                rows.nrows(),
                cols.nrows(),
                a.cost
            );
        }
    }
}

#[test]
fn certified_sparse_assignment_rejects_bad_input() {
    let s = ExactAssignment::default();
    let (a, b) = (noise(1, (5, 2)), noise(2, (4, 2)));
    assert!(matches!(
        s.solve(a.view(), b.view()),
        Err(AssignError::DimensionMismatch(_))
    ));
    assert!(matches!(
        s.solve(b.view(), noise(3, (6, 3)).view()),
        Err(AssignError::DimensionMismatch(_))
    ));
    let mut nan = b.clone();
    nan[[2, 1]] = f64::NAN;
    assert_eq!(
        s.solve(nan.view(), a.view()),
        Err(AssignError::NonFinite("rows"))
    );
    let huge = a.mapv(|x| x * 1e160);
    assert!(matches!(
        s.solve(b.view(), huge.view()),
        Err(AssignError::InvalidParameter(_))
    ));
    let none = ExactAssignment { candidates: 0, ..s };
    assert!(matches!(
        none.solve(b.view(), a.view()),
        Err(AssignError::InvalidParameter(_))
    ));
}

#[test]
fn balanced_energy_never_increases_and_reduces_collisions() {
    let (n, k) = (400, 6);
    let phi_m = noise(7, (n, k));
    let phi_n = noise(8, (n + 20, k));
    let c = Array2::eye(k) + noise(9, (k, k)) * 0.2;
    let nn = NearestNeighbor::default()
        .recover(phi_m.view(), phi_n.view(), c.view())
        .unwrap();
    for reverse in [ReverseMap::Transpose, ReverseMap::PseudoInverse] {
        let maps = Balanced {
            beta: 1.0,
            reverse,
            ..Balanced::default()
        }
        .solve(phi_m.view(), phi_n.view(), c.view())
        .unwrap();
        assert!(
            maps.energies
                .windows(2)
                .all(|w| w[1] <= w[0] * (1.0 + 1e-12)),
            "{reverse:?}: {:?}",
            maps.energies
        );
        assert!(maps.energies.len() >= 2);
        assert!(maps.p.many_to_one() < nn.many_to_one(), "{reverse:?}");
        assert_eq!((maps.p.n_target(), maps.q.n_target()), (n, n + 20));
    }
    // β = 0 is nearest neighbour.
    let zero = Balanced {
        beta: 0.0,
        ..Balanced::default()
    };
    assert_eq!(
        zero.recover(phi_m.view(), phi_n.view(), c.view()).unwrap(),
        nn
    );
    assert!(Balanced {
        beta: -1.0,
        ..Balanced::default()
    }
    .recover(phi_m.view(), phi_n.view(), c.view())
    .is_err());
}

#[test]
fn bad_inputs_are_rejected() {
    let phi = noise(1, (10, 3));
    let nn = NearestNeighbor::default();
    assert!(matches!(
        nn.recover(phi.view(), phi.view(), Array2::eye(2).view()),
        Err(AssignError::DimensionMismatch(_))
    ));
    let mut nan = phi.clone();
    nan[[0, 0]] = f64::NAN;
    assert_eq!(
        nn.recover(nan.view(), phi.view(), Array2::eye(3).view()),
        Err(AssignError::NonFinite("basis of M"))
    );
    let empty = Array2::<f64>::zeros((0, 3));
    assert!(matches!(
        nn.recover(empty.view(), phi.view(), Array2::eye(3).view()),
        Err(AssignError::Empty(_))
    ));
}

#[test]
fn features_separate_points_the_embedding_cannot() {
    // M: pairs of points with the same embedding (a symmetric shape's mirror images),
    // told apart only by a feature; N: M shuffled.
    let n = 40;
    let phi_m = Array2::from_shape_fn((n, 3), |(i, j)| noise(7, (n / 2, 3))[[i / 2, j]]);
    let feature_m = Array2::from_shape_fn((n, 1), |(i, _)| (i % 2) as f64);
    let order = permutation(n, 5);
    let rows = |a: &Array2<f64>| Array2::from_shape_fn(a.dim(), |(i, j)| a[[order[i], j]]);
    let (phi_n, feature_n) = (rows(&phi_m), rows(&feature_m));
    let c = Array2::eye(3);
    let plain = NearestNeighbor::default()
        .recover(phi_m.view(), phi_n.view(), c.view())
        .unwrap();
    let augmented = AugmentedNearestNeighbor {
        features_m: feature_m.clone(),
        features_n: feature_n,
        search: Search::Auto,
    };
    let t = augmented
        .recover(phi_m.view(), phi_n.view(), c.view())
        .unwrap();
    assert_eq!(t.iter().collect::<Vec<_>>(), order);
    // Without the feature, each point lands on either twin.
    assert!(plain.iter().zip(&order).all(|(p, &o)| p / 2 == o / 2));
    // Features must match the embeddings' rows and be finite.
    let short = AugmentedNearestNeighbor {
        features_n: feature_m.slice(ndarray::s![..n - 1, ..]).to_owned(),
        ..augmented.clone()
    };
    assert!(matches!(
        short.recover(phi_m.view(), phi_n.view(), c.view()),
        Err(AssignError::DimensionMismatch(_))
    ));
    let mut nan = augmented.clone();
    nan.features_m[[0, 0]] = f64::NAN;
    assert!(matches!(
        nan.recover(phi_m.view(), phi_n.view(), c.view()),
        Err(AssignError::NonFinite(_))
    ));
}
