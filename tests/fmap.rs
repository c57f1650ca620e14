//! Functional maps, point-map recovery and refinement on generated shapes: identities,
//! permutations, the posed figure with its ground truth.

use std::sync::OnceLock;

use bfm_assign::{Balanced, ExactAssignment, NearestNeighbor, PointMapRecovery};
use bfm_fmap::fmap_from_pointmap;
use bfm_fmap::ndarray::{s, Array2, ArrayView2};
use bfm_laplace::{AreaNormalizedCotangent, Discretization};
use bfm_mesh::{PointMap, TriMesh};
use bfm_refine::{BijectiveZoomOut, Features, Icp, Subsample, ZoomOut};
use bfm_shapes::pose_pair;
use bfm_spectral::{Basis, Eigensolver, ShiftInvertLanczos, SpectralBasis};

fn basis(mesh: &TriMesh, k: usize) -> SpectralBasis {
    let op = AreaNormalizedCotangent::default().assemble(mesh).unwrap();
    ShiftInvertLanczos::default().solve(&op, k).unwrap()
}

/// The posed pair: N = pose a, M = pose b, the ground truth T: N → M, bases with 60 functions.
struct Pair {
    mesh_m: TriMesh,
    mesh_n: TriMesh,
    truth: PointMap,
    basis_m: SpectralBasis,
    basis_n: SpectralBasis,
}

fn pair() -> &'static Pair {
    static PAIR: OnceLock<Pair> = OnceLock::new();
    PAIR.get_or_init(|| {
        let p = pose_pair(2500, 3).unwrap();
        let (mesh_n, mesh_m) = (p.a.mesh().clone(), p.b.mesh().clone());
        Pair {
            basis_m: basis(&mesh_m, 60),
            basis_n: basis(&mesh_n, 60),
            truth: p.a_to_b,
            mesh_m,
            mesh_n,
        }
    })
}

/// A copy of `mesh` with its vertices in another order: new vertex `i` of the copy is old
/// vertex `perm(i)`, and old vertex `v` is new vertex `inverse(v)`; `(copy, perm, inverse)`.
fn shuffled_copy(mesh: &TriMesh) -> (TriMesh, PointMap, PointMap) {
    let n = mesh.n_vertices();
    let perm = PointMap::from_indices((0..n).map(|i| (i * 7919 + 13) % n), n).unwrap();
    let inverse = perm.inverse().unwrap();
    let vertices = perm.iter().map(|old| mesh.vertices()[old]).collect();
    let faces = mesh
        .faces()
        .iter()
        .map(|f| f.map(|v| inverse.as_slice()[v as usize]))
        .collect();
    (TriMesh::new(vertices, faces).unwrap(), perm, inverse)
}

fn head(b: &SpectralBasis, k: usize) -> ArrayView2<'_, f64> {
    b.eigenvectors().slice_move(s![.., ..k])
}

/// Mean Euclidean distance on M between the images and the true images, over sqrt(area).
fn error(mesh_m: &TriMesh, t: &PointMap, truth: &PointMap) -> f64 {
    let v = mesh_m.vertices();
    let total: f64 = t
        .iter()
        .zip(truth.iter())
        .map(|(a, b)| (v[a] - v[b]).norm())
        .sum();
    total / t.len() as f64 / mesh_m.total_area().sqrt()
}

fn methods() -> Vec<Box<dyn PointMapRecovery>> {
    vec![
        Box::new(NearestNeighbor::default()),
        Box::new(ExactAssignment::default()),
        Box::new(Balanced::default()),
    ]
}

#[test]
fn a_mesh_against_itself_gives_the_identity() {
    let p = pair();
    let k = 30;
    let c = Array2::eye(k);
    let identity = PointMap::identity(p.mesh_n.n_vertices());
    for m in methods() {
        let t = m
            .recover(head(&p.basis_n, k), head(&p.basis_n, k), c.view())
            .unwrap();
        assert_eq!(t, identity, "{}", m.name());
    }
    let zoom = ZoomOut {
        k_final: 40,
        step: 5,
        subsample: None,
    };
    let refined = zoom
        .refine(
            &p.basis_n,
            &p.basis_n,
            c.view(),
            &NearestNeighbor::default(),
        )
        .unwrap();
    assert_eq!(refined.t, identity);
}

#[test]
fn a_shuffled_copy_gives_back_the_permutation() {
    let p = pair();
    let (copy, perm, _) = shuffled_copy(&p.mesh_n);
    let basis_copy = basis(&copy, 30);
    // N = the copy, M = the original: T(i) = perm(i).
    let k = 25;
    let c = fmap_from_pointmap(&p.basis_n, &basis_copy, &perm, k, k).unwrap();
    for m in methods() {
        let t = m
            .recover(head(&p.basis_n, k), head(&basis_copy, k), c.view())
            .unwrap();
        assert_eq!(t, perm, "{}", m.name());
    }
}

#[test]
fn recovery_on_the_posed_pair_from_the_ground_truth() {
    let p = pair();
    let k = 30;
    let c = fmap_from_pointmap(&p.basis_m, &p.basis_n, &p.truth, k, k).unwrap();
    let (phi_m, phi_n) = (head(&p.basis_m, k), head(&p.basis_n, k));
    let nn = NearestNeighbor::default()
        .recover(phi_m, phi_n, c.view())
        .unwrap();
    let balanced = Balanced::default().recover(phi_m, phi_n, c.view()).unwrap();
    let (e_nn, e_bal) = (
        error(&p.mesh_m, &nn, &p.truth),
        error(&p.mesh_m, &balanced, &p.truth),
    );
    let (m_nn, m_bal) = (nn.many_to_one(), balanced.many_to_one());
    println!(
        "nn: error {e_nn:.5}, many-to-one {m_nn}; balanced: error {e_bal:.5}, many-to-one {m_bal}"
    );
    assert!(m_bal < m_nn);
    assert!(e_bal <= e_nn);

    // The exact assignment: a bijection (equal counts) or injective, of cost at least the
    // unconstrained nearest neighbour and at most that of any other injective map tried.
    let exact = ExactAssignment::default()
        .recover(phi_m, phi_n, c.view())
        .unwrap();
    let queries = phi_n.dot(&c);
    let cost = |t: &PointMap| -> f64 {
        t.iter()
            .enumerate()
            .map(|(i, v)| (&phi_m.row(v) - &queries.row(i)).mapv(|x| x * x).sum())
            .sum()
    };
    let n_n = p.mesh_n.n_vertices();
    let n_m = p.mesh_m.n_vertices();
    if n_n <= n_m {
        assert_eq!(exact.many_to_one(), 0);
    } else {
        // every vertex of M is matched once; the n_N − n_M unmatched vertices of N collide
        assert_eq!(exact.many_to_one(), n_n - n_m);
    }
    assert!(cost(&exact) >= cost(&nn) - 1e-9);
    let e_exact = error(&p.mesh_m, &exact, &p.truth);
    println!(
        "exact: error {e_exact:.4}, cost {:.4} vs nn {:.4}",
        cost(&exact),
        cost(&nn)
    );
}

#[test]
fn zoomout_and_icp_lower_the_error_of_a_perturbed_map() {
    let p = pair();
    let k = 12;
    let truth_c = fmap_from_pointmap(&p.basis_m, &p.basis_n, &p.truth, k, k).unwrap();
    // Perturb: rotate the block of functions 4..8 and add a deterministic noise.
    let mut c = truth_c.clone();
    for ((i, j), v) in c.indexed_iter_mut() {
        *v += 0.15 * (((i * 31 + j * 17) % 11) as f64 / 5.0 - 1.0);
    }
    let nn = NearestNeighbor::default();
    let start = nn
        .recover(head(&p.basis_m, k), head(&p.basis_n, k), c.view())
        .unwrap();
    let e_start = error(&p.mesh_m, &start, &p.truth);
    let zoom = ZoomOut {
        k_final: 50,
        step: 1,
        subsample: None,
    };
    let refined = zoom.refine(&p.basis_m, &p.basis_n, c.view(), &nn).unwrap();
    let e_zoom = error(&p.mesh_m, &refined.t, &p.truth);
    let icp = Icp::default()
        .refine(&p.basis_m, &p.basis_n, c.view(), &nn)
        .unwrap();
    let e_icp = error(&p.mesh_m, &icp.t, &p.truth);
    let sample = Subsample::farthest_point(&p.mesh_m, &p.mesh_n, 300).unwrap();
    let fast = ZoomOut {
        k_final: 50,
        step: 1,
        subsample: Some(sample),
    };
    let e_fast = error(
        &p.mesh_m,
        &fast
            .refine(&p.basis_m, &p.basis_n, c.view(), &nn)
            .unwrap()
            .t,
        &p.truth,
    );
    let coarse = ZoomOut {
        k_final: 50,
        step: 5,
        subsample: None,
    };
    let balanced = coarse
        .refine(&p.basis_m, &p.basis_n, c.view(), &Balanced::default())
        .unwrap();
    let e_bal = error(&p.mesh_m, &balanced.t, &p.truth);
    println!("start {e_start:.4}, zoomout {e_zoom:.4}, fps zoomout {e_fast:.4}, balanced zoomout {e_bal:.4}, icp {e_icp:.4}");
    assert_eq!(refined.c.dim(), (50, 50));
    assert!(e_zoom < e_start);
    assert!(e_fast < e_start);
    assert!(e_bal < e_start);
    assert!(e_icp <= e_start);
}

#[test]
fn bijective_zoomout_gives_back_a_permutation_both_ways_and_lowers_the_error() {
    let p = pair();
    let (copy, perm, inverse) = shuffled_copy(&p.mesh_n);
    let basis_copy = basis(&copy, 30);
    // N = the copy, M = the original: T(i) = perm(i), and back T'(v) = inverse(v).
    let c = fmap_from_pointmap(&p.basis_n, &basis_copy, &perm, 20, 20).unwrap();
    let both = BijectiveZoomOut {
        k_final: 30,
        step: 2,
        subsample: None,
    }
    .refine(&p.basis_n, &basis_copy, c.view(), None)
    .unwrap();
    assert_eq!(both.forward.t, perm);
    assert_eq!(both.backward.t, inverse);
    assert_eq!(both.forward.c.dim(), (30, 30));
    assert_eq!(both.backward.c.dim(), (30, 30));

    // The perturbed map of the posed pair, as in the plain ZoomOut test, on samples and
    // with a zero feature column (it changes no distance).
    let k = 12;
    let mut c = fmap_from_pointmap(&p.basis_m, &p.basis_n, &p.truth, k, k).unwrap();
    for ((i, j), v) in c.indexed_iter_mut() {
        *v += 0.15 * (((i * 31 + j * 17) % 11) as f64 / 5.0 - 1.0);
    }
    let nn = NearestNeighbor::default();
    let start = nn
        .recover(head(&p.basis_m, k), head(&p.basis_n, k), c.view())
        .unwrap();
    let sample = Subsample::farthest_point(&p.mesh_m, &p.mesh_n, 300).unwrap();
    let zoom = BijectiveZoomOut {
        k_final: 50,
        step: 2,
        subsample: Some(sample),
    };
    let (fm, fn_) = (
        Array2::zeros((p.mesh_m.n_vertices(), 1)),
        Array2::zeros((p.mesh_n.n_vertices(), 1)),
    );
    let features = Features {
        m: fm.view(),
        n: fn_.view(),
    };
    let with = zoom
        .refine(&p.basis_m, &p.basis_n, c.view(), Some(features))
        .unwrap();
    let without = zoom.refine(&p.basis_m, &p.basis_n, c.view(), None).unwrap();
    assert_eq!(with, without);
    let e_start = error(&p.mesh_m, &start, &p.truth);
    let e_forward = error(&p.mesh_m, &with.forward.t, &p.truth);
    println!("start {e_start:.4}, bijective zoomout {e_forward:.4}");
    assert!(e_forward < e_start);
    // The backward map M → N nearly inverts the forward one: most of M's vertices come
    // back within a small distance of where they started.
    let round_trip = with.backward.t.compose(&with.forward.t).unwrap();
    let back: f64 = (round_trip.iter().enumerate())
        .map(|(v, w)| (p.mesh_m.vertices()[w] - p.mesh_m.vertices()[v]).norm())
        .sum::<f64>()
        / p.mesh_m.n_vertices() as f64
        / p.mesh_m.total_area().sqrt();
    assert!(back < 0.05, "round trip {back}");

    // Features that do not fit the shapes are refused.
    let short = Array2::zeros((3, 1));
    let wrong = Features {
        m: short.view(),
        n: fn_.view(),
    };
    assert!(zoom
        .refine(&p.basis_m, &p.basis_n, c.view(), Some(wrong))
        .is_err());
}
