//! bfm-descriptors on meshes: invariance of HKS/WKS, descriptor quality on the built-in
//! pose pair, keypoints at the figure's extremities, automatic keypoint and region matching.

use bfm_descriptors::ndarray::Array2;
use bfm_descriptors::{
    detect_keypoints, detect_regions, match_keypoints, match_regions, Descriptor, Hks,
    KeypointParams, MatchParams, RegionParams, RegionSet, ShapeContext, ShellDetail, Wks,
};
use bfm_geodesic::FastMarching;
use bfm_laplace::{AreaNormalizedCotangent, Discretization};
use bfm_mesh::{Point3, TriMesh};
use bfm_shapes::{pose_pair, PosedMesh};
use bfm_spectral::{DenseSolver, Eigensolver, ShiftInvertLanczos, SpectralBasis};

/// The mirror image of each extremity (head, left hand, right hand, left foot, right foot).
const MIRROR: [usize; 5] = [0, 2, 1, 4, 3];

struct Shape {
    mesh: TriMesh,
    basis: SpectralBasis,
    fmm: FastMarching,
}

impl Shape {
    fn new(mesh: TriMesh, k: usize, dense: bool) -> Self {
        let op = AreaNormalizedCotangent::default().assemble(&mesh).unwrap();
        let basis = if dense {
            DenseSolver::default().solve(&op, k).unwrap()
        } else {
            ShiftInvertLanczos::default().solve(&op, k).unwrap()
        };
        let fmm = FastMarching::from_mesh(&mesh).unwrap();
        Self { mesh, basis, fmm }
    }

    fn context(&self) -> ShapeContext<'_> {
        ShapeContext::new(&self.mesh, &self.basis)
            .unwrap()
            .with_geodesic(&self.fmm)
            .unwrap()
    }
}

/// A rotation about an oblique axis plus a translation, applied by hand.
fn rigid_motion(mesh: &TriMesh, scale: f64) -> TriMesh {
    let (c, s) = (0.6f64.cos(), 0.6f64.sin());
    let (c2, s2) = (1.1f64.cos(), 1.1f64.sin());
    let moved = mesh
        .vertices()
        .iter()
        .map(|p| {
            // about z, then about x
            let (x, y, z) = (c * p.x - s * p.y, s * p.x + c * p.y, p.z);
            let (y, z) = (c2 * y - s2 * z, s2 * y + c2 * z);
            Point3::new(scale * x + 0.3, scale * y - 1.2, scale * z + 2.0)
        })
        .collect();
    mesh.with_vertices(moved).unwrap()
}

fn max_relative_difference(a: &Array2<f64>, b: &Array2<f64>) -> f64 {
    assert_eq!(a.dim(), b.dim());
    let mut worst: f64 = 0.0;
    for (ca, cb) in a.columns().into_iter().zip(b.columns()) {
        let scale = ca.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (x, y) in ca.iter().zip(cb) {
            worst = worst.max((x - y).abs() / scale);
        }
    }
    worst
}

#[test]
fn hks_and_wks_are_invariant_under_rigid_motion_and_scaling() {
    let pair = pose_pair(1000, 1).unwrap();
    let mesh = pair.a.mesh().clone();
    let original = Shape::new(mesh.clone(), 40, true);
    let moved = Shape::new(rigid_motion(&mesh, 1.0), 40, true);
    let scaled = Shape::new(rigid_motion(&mesh, 2.5), 40, true);
    let raw_hks = Hks {
        normalize: false,
        ..Hks::default()
    };
    let raw_wks = Wks {
        normalize: false,
        ..Wks::default()
    };
    let descriptors: [(&dyn Descriptor, bool); 5] = [
        (&Hks::default(), true),
        (&Wks::default(), true),
        (&ShellDetail::default(), true),
        (&raw_hks, false),
        (&raw_wks, false),
    ];
    for (d, scale_invariant) in descriptors {
        let base = d.compute(&original.context()).unwrap();
        let rigid = max_relative_difference(&base, &d.compute(&moved.context()).unwrap());
        let scaling = max_relative_difference(&base, &d.compute(&scaled.context()).unwrap());
        println!(
            "{} (normalized {scale_invariant}): rigid {rigid:.2e}, scaling {scaling:.2e}",
            d.name()
        );
        assert!(rigid < 1e-6);
        if scale_invariant {
            assert!(scaling < 1e-6);
        } else {
            assert!(scaling > 0.5); // φ² scales by 1/2.5²
        }
    }
}

#[test]
fn shell_detail_of_a_sphere_is_its_radius_over_the_root_of_its_area() {
    // Low-passed to the constant function, the shell is the centroid: every vertex lies
    // one radius above it, and √area = 2√π radii. The first four functions (constant and
    // the three linear ones) reproduce the sphere itself: no detail left.
    let sphere = Shape::new(bfm_shapes::icosphere(3), 10, true);
    let detail = |k| ShellDetail { k }.compute(&sphere.context()).unwrap();
    let expected = 0.5 / std::f64::consts::PI.sqrt();
    let worst = |k, target: f64| {
        detail(k)
            .iter()
            .fold(0.0f64, |m, d| m.max((d - target).abs()))
    };
    println!(
        "k = 1: {:.2e}, k = 4: {:.2e}",
        worst(1, expected),
        worst(4, 0.0)
    );
    // The polyhedron's area is 0.5% short of the sphere's.
    assert!(worst(1, expected) < 5e-3 * expected);
    assert!(worst(4, 0.0) < 1e-3 * expected);
    for k in [0, 11] {
        assert!(ShellDetail { k }.compute(&sphere.context()).is_err(), "{k}");
    }
}

/// Row-wise descriptor distance after dividing each column by its mean over both shapes.
fn descriptor_distance(
    a: &Array2<f64>,
    b: &Array2<f64>,
    va: usize,
    vb: usize,
    scale: &[f64],
) -> f64 {
    a.row(va)
        .iter()
        .zip(b.row(vb))
        .zip(scale)
        .map(|((x, y), s)| ((x - y) / s).powi(2))
        .sum::<f64>()
        .sqrt()
}

#[test]
fn ground_truth_points_have_closer_descriptors_than_random_pairs() {
    let pair = pose_pair(2000, 3).unwrap();
    let a = Shape::new(pair.a.mesh().clone(), 60, false);
    let b = Shape::new(pair.b.mesh().clone(), 60, false);
    for d in [&Hks::default() as &dyn Descriptor, &Wks::default()] {
        let (fa, fb) = (
            d.compute(&a.context()).unwrap(),
            d.compute(&b.context()).unwrap(),
        );
        let scale: Vec<f64> = (0..fa.ncols())
            .map(|c| 0.5 * (fa.column(c).mean().unwrap() + fb.column(c).mean().unwrap()))
            .collect();
        let (mut truth, mut random) = (0.0, 0.0);
        let samples = 300;
        for s in 0..samples {
            let v = s * a.mesh.n_vertices() / samples;
            let r = (s * 7919 + 13) % b.mesh.n_vertices();
            truth += descriptor_distance(&fa, &fb, v, pair.a_to_b.target(v), &scale);
            random += descriptor_distance(&fa, &fb, v, r, &scale);
        }
        let ratio = truth / random;
        println!(
            "{}: mean distance ground truth / random = {ratio:.3}",
            d.name()
        );
        assert!(ratio < 0.3);
    }
}

/// Index of the extremity nearest to vertex `v`, and its distance relative to √area.
fn nearest_extremity(posed: &PosedMesh, v: usize) -> (usize, f64) {
    let mesh = posed.mesh();
    let p = mesh.vertices()[v];
    let scale = mesh.total_area().sqrt();
    posed
        .extremities()
        .iter()
        .enumerate()
        .map(|(e, &x)| (e, (mesh.vertices()[x as usize] - p).norm() / scale))
        .min_by(|x, y| x.1.total_cmp(&y.1))
        .unwrap()
}

/// Whether the pairs of extremity indices are all direct or all mirrored, covering all five.
fn consistent(pairs: &[(usize, usize)]) -> bool {
    let direct = pairs.iter().all(|&(e, f)| e == f);
    let mirrored = pairs.iter().all(|&(e, f)| MIRROR[e] == f);
    let mut seen: Vec<usize> = pairs.iter().map(|p| p.0).collect();
    seen.sort();
    seen.dedup();
    (direct || mirrored) && seen.len() == 5
}

#[test]
fn keypoints_are_the_extremities_and_match_across_poses() {
    for seed in [3, 5] {
        let pair = pose_pair(2000, seed).unwrap();
        let a = Shape::new(pair.a.mesh().clone(), 60, false);
        let b = Shape::new(pair.b.mesh().clone(), 60, false);
        let params = KeypointParams {
            count: 5,
            ..KeypointParams::default()
        };
        let ka = detect_keypoints(&a.context(), &params).unwrap();
        let kb = detect_keypoints(&b.context(), &params).unwrap();
        for (posed, keypoints) in [(&pair.a, &ka), (&pair.b, &kb)] {
            let hits: Vec<(usize, f64)> = keypoints
                .vertices()
                .iter()
                .map(|&v| nearest_extremity(posed, v))
                .collect();
            println!("seed {seed}: keypoint → (extremity, distance/√area) {hits:?}");
            let mut found: Vec<usize> = hits.iter().map(|h| h.0).collect();
            found.sort();
            assert_eq!(found, vec![0, 1, 2, 3, 4]);
            assert!(hits.iter().all(|h| h.1 < 0.05));
        }
        let matching = match_keypoints(
            &a.context(),
            &ka,
            &b.context(),
            &kb,
            &MatchParams::default(),
        )
        .unwrap();
        let pairs: Vec<(usize, usize)> = matching
            .pairs
            .iter()
            .map(|p| {
                (
                    nearest_extremity(&pair.a, ka.points[p.a].vertex).0,
                    nearest_extremity(&pair.b, kb.points[p.b].vertex).0,
                )
            })
            .collect();
        println!(
            "seed {seed}: matched extremities {pairs:?}, score {:.4}",
            matching.score
        );
        assert!(consistent(&pairs));
    }
}

/// The region holding each extremity, if any.
fn extremity_regions(posed: &PosedMesh, regions: &RegionSet) -> Vec<Option<usize>> {
    posed
        .extremities()
        .iter()
        .map(|&x| regions.labels[x as usize])
        .collect()
}

#[test]
fn limbs_and_head_are_matched_regions() {
    let pair = pose_pair(2000, 3).unwrap();
    let a = Shape::new(pair.a.mesh().clone(), 60, false);
    let b = Shape::new(pair.b.mesh().clone(), 60, false);
    let params = RegionParams::default();
    let ra = detect_regions(&a.context(), &params).unwrap();
    let rb = detect_regions(&b.context(), &params).unwrap();
    let (ea, eb) = (
        extremity_regions(&pair.a, &ra),
        extremity_regions(&pair.b, &rb),
    );
    for (set, e) in [(&ra, &ea), (&rb, &eb)] {
        let fractions: Vec<f64> = set.regions.iter().map(|r| r.area_fraction).collect();
        println!("regions: area fractions {fractions:.3?}, extremity regions {e:?}");
        let mut distinct: Vec<usize> = e
            .iter()
            .map(|r| r.expect("extremity in a region"))
            .collect();
        distinct.sort();
        distinct.dedup();
        assert_eq!(distinct.len(), 5);
        assert!(e
            .iter()
            .all(|r| set.regions[r.unwrap()].area_fraction < 0.25));
    }
    let matching = match_regions(
        &a.context(),
        &ra,
        &b.context(),
        &rb,
        &MatchParams::default(),
    )
    .unwrap();
    // extremity pairs implied by the region matching
    let pairs: Vec<(usize, usize)> = matching
        .pairs
        .iter()
        .filter_map(|p| {
            let e = ea.iter().position(|&r| r == Some(p.a))?;
            let f = eb.iter().position(|&r| r == Some(p.b))?;
            Some((e, f))
        })
        .collect();
    println!(
        "matched regions by extremity {pairs:?}, score {:.4}",
        matching.score
    );
    assert!(consistent(&pairs));
}
