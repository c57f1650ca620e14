//! The end-to-end matcher on the built-in pose pair: accuracy against the built-in ground
//! truth, determinism, and clear errors for impossible options.

use bfm_eval::TruthScorer;
use bfm_mesh::PointMap;
use bfm_pipeline::{
    match_shapes, BasisOptions, DescriptorOptions, LaplacianKind, MatchOptions, PipelineError,
    RecoveryKind, RefineKind, RefineOptions, Silent, Stage,
};
use bfm_shapes::{pose_pair, VertexCloud};

/// Mean geodesic error / √area(B) of `map` on every 4th vertex of A.
fn error(pair: &bfm_shapes::PosePair, map: &PointMap) -> f64 {
    TruthScorer::new(pair.a.mesh(), pair.b.mesh(), &pair.a_to_b, 4)
        .and_then(|scorer| scorer.mean_error(map, "test"))
        .unwrap()
}

fn small() -> MatchOptions {
    MatchOptions {
        basis: BasisOptions::sized(60, 20),
        ..MatchOptions::default()
    }
}

#[test]
fn default_pipeline_matches_the_pose_pair_and_zoomout_helps() {
    let pair = pose_pair(2000, 1).unwrap();
    let (a, b) = (pair.a.mesh(), pair.b.mesh());
    let result = match_shapes(a, b, &small(), &mut Silent).unwrap();
    assert_eq!(result.map.len(), a.n_vertices());
    let (initial, refined) = (error(&pair, &result.initial_map), error(&pair, &result.map));
    // Measured: initial ≈ 0.03, refined ≈ 0.015 (a symmetric flip would be ≈ 0.3).
    assert!(refined < 0.04, "refined error {refined}");
    assert!(refined <= initial + 1e-9, "ZoomOut {initial} → {refined}");
    for stage in Stage::ALL {
        assert!(result.timings.seconds(stage) > 0.0, "{stage} not timed");
    }
}

#[test]
fn the_bijective_refinement_and_the_robust_laplacian_match_the_pose_pair() {
    let pair = pose_pair(2000, 1).unwrap();
    let (a, b) = (pair.a.mesh(), pair.b.mesh());
    for options in [
        MatchOptions {
            refine: RefineOptions {
                kind: RefineKind::Bijective,
                ..small().refine
            },
            ..small()
        },
        MatchOptions {
            basis: BasisOptions {
                laplacian: LaplacianKind::Robust,
                ..small().basis
            },
            ..small()
        },
    ] {
        let result = match_shapes(a, b, &options, &mut Silent).unwrap();
        let refined = error(&pair, &result.map);
        // As the default (≈ 0.015; a symmetric flip would be ≈ 0.3).
        assert!(
            refined < 0.04,
            "{} / {}: error {refined}",
            options.refine.kind,
            options.basis.laplacian
        );
    }
}

#[test]
fn the_default_constraints_are_wks_and_the_shell_detail() {
    let pair = pose_pair(1000, 5).unwrap();
    let (a, b) = (pair.a.mesh(), pair.b.mesh());
    let result = match_shapes(a, b, &small(), &mut Silent).unwrap();
    // Every 5th of the 100 WKS energies, and one detail column.
    assert_eq!(result.constraints.columns, vec![("wks", 20), ("detail", 1)]);
    // The detail alone is a valid (if weak) constraint set.
    let options = MatchOptions {
        descriptors: DescriptorOptions {
            kinds: vec![bfm_descriptors::DescriptorKind::Detail],
            ..small().descriptors
        },
        ..small()
    };
    let alone = match_shapes(a, b, &options, &mut Silent).unwrap();
    assert_eq!(alone.constraints.columns, vec![("detail", 1)]);
    assert_eq!(alone.map.n_target(), b.n_vertices());
}

#[test]
fn every_recovery_and_refinement_runs_and_results_are_deterministic() {
    let pair = pose_pair(1000, 2).unwrap();
    let (a, b) = (pair.a.mesh(), pair.b.mesh());
    let base = MatchOptions {
        basis: BasisOptions::sized(40, 15),
        ..MatchOptions::default()
    };
    let first = match_shapes(a, b, &base, &mut Silent).unwrap();
    let again = match_shapes(a, b, &base, &mut Silent).unwrap();
    assert_eq!(first.map, again.map);
    for recovery in [RecoveryKind::Balanced, RecoveryKind::Exact] {
        for refine in [RefineKind::None, RefineKind::Icp] {
            let mut options = MatchOptions {
                recovery,
                ..base.clone()
            };
            options.refine.kind = refine;
            let r = match_shapes(a, b, &options, &mut Silent).unwrap();
            assert_eq!(r.map.n_target(), b.n_vertices());
            if recovery == RecoveryKind::Exact && a.n_vertices() <= b.n_vertices() {
                assert_eq!(r.many_to_one, 0, "exact assignment is injective");
            }
        }
    }
}

#[test]
fn impossible_options_are_clear_errors() {
    let pair = pose_pair(1000, 3).unwrap();
    let (a, b) = (pair.a.mesh(), pair.b.mesh());
    let cases = [
        MatchOptions {
            basis: BasisOptions {
                k_fmap: 50,
                k: 40,
                ..BasisOptions::default()
            },
            ..MatchOptions::default()
        },
        MatchOptions {
            basis: BasisOptions {
                k: 5000,
                ..BasisOptions::default()
            },
            ..MatchOptions::default()
        },
        MatchOptions {
            descriptors: DescriptorOptions {
                kinds: Vec::new(),
                ..small().descriptors
            },
            ..small()
        },
        MatchOptions {
            descriptors: DescriptorOptions {
                landmarks: vec![(0, 99_999)],
                ..small().descriptors
            },
            ..small()
        },
    ];
    for options in cases {
        match match_shapes(a, b, &options, &mut Silent) {
            Err(PipelineError::InvalidOption(message)) => assert!(!message.is_empty()),
            other => panic!("expected an invalid-option error, got {other:?}"),
        }
    }
}

#[test]
fn the_pose_pair_given_as_shuffled_clouds_matches_as_well_as_the_meshes() {
    let pair = pose_pair(2000, 1).unwrap();
    let (a, b) = (pair.a.mesh(), pair.b.mesh());
    let (cloud_a, cloud_b) = (VertexCloud::new(a, 7), VertexCloud::new(b, 11));
    let meshes = error(
        &pair,
        &match_shapes(a, b, &small(), &mut Silent).unwrap().map,
    );
    let result = match_shapes(&cloud_a.cloud, &cloud_b.cloud, &small(), &mut Silent).unwrap();
    assert_eq!(result.map.len(), cloud_a.cloud.n_points());
    let map = cloud_a.to_vertex_map(&result.map, &cloud_b).unwrap();
    let clouds = error(&pair, &map);
    println!("pose pair (2000 vertices): meshes {meshes:.4}, shuffled vertex clouds {clouds:.4}");
    // Measured: meshes ≈ 0.015, clouds ≈ 0.009 (a symmetric flip would be ≈ 0.3).
    assert!(clouds < 0.04, "clouds: error {clouds} (meshes {meshes})");
    // A cloud too small for its neighbourhoods is refused before any work.
    let tiny = bfm_mesh::PointCloud::new(cloud_a.cloud.points()[..10].to_vec()).unwrap();
    let e = match_shapes(&tiny, b, &small(), &mut Silent).unwrap_err();
    assert!(
        e.to_string()
            .contains("`basis.cloud_neighbors` = 8..30 is outside 2..10"),
        "{e}"
    );
}

#[test]
fn four_pairs_matched_from_four_threads_at_once_give_the_sequential_maps() {
    // What the Python package allows (threads releasing the GIL): the whole pipeline,
    // OpenBLAS calls included, entered from several threads at the same time.
    bfm_openblas::set_num_threads(1);
    let pairs: Vec<_> = (1..=4).map(|seed| pose_pair(1000, seed).unwrap()).collect();
    let options = MatchOptions {
        basis: BasisOptions {
            k: 40,
            ..small().basis
        },
        ..small()
    };
    let run = |pair: &bfm_shapes::PosePair| {
        match_shapes(pair.a.mesh(), pair.b.mesh(), &options, &mut Silent)
            .unwrap()
            .map
    };
    let sequential: Vec<_> = pairs.iter().map(run).collect();
    let threaded: Vec<_> = std::thread::scope(|s| {
        let handles: Vec<_> = pairs.iter().map(|p| s.spawn(move || run(p))).collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert_eq!(sequential, threaded);
}
