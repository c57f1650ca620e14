//! The start search: sign starts, the choice among screened candidates, the orientation
//! score of the chosen map, and clear errors for impossible search options.

use bfm_mesh::{PointMap, TriMesh};
use bfm_pipeline::{
    build_constraints, detail_residual, final_round, fmap_problem, match_prepared, minimize,
    orientation_agreement, refine_chosen, screen, sign_starts, BasisOptions, CandidateRank,
    DescriptorOptions, ExtrinsicScore, MatchOptions, PipelineError, PreparedShape, Recovery,
    RefineOptions, Screened, SelectionRule, Silent, Stage, Start, StartOrigin, StartSearch,
    DUPLICATE_START_DISTANCE,
};

fn small() -> MatchOptions {
    MatchOptions {
        basis: BasisOptions::sized(40, 15),
        ..MatchOptions::default()
    }
}

/// Runs `check` on the pose pair of `seed`, prepared with [`small`].
fn on_pose_pair(seed: u64, check: impl FnOnce(&PreparedShape, &PreparedShape, &MatchOptions)) {
    let pair = bfm_shapes::pose_pair(1000, seed).unwrap();
    let options = small();
    let (pa, pb) = PreparedShape::pair(pair.a.mesh(), pair.b.mesh(), &options).unwrap();
    check(&pa, &pb, &options);
}

#[test]
fn results_report_the_screened_candidates_and_the_chosen_start() {
    on_pose_pair(2, |pa, pb, options| {
        let result = match_prepared(pa, pb, options, &mut Silent).unwrap();
        assert_eq!(
            result.orientation_agreement,
            orientation_agreement(pa.mesh(), pb.mesh(), &result.map)
        );
        // A correct map of the pose pair keeps the orientation almost everywhere.
        assert!(
            result.orientation_agreement > 0.8,
            "{}",
            result.orientation_agreement
        );
        // The descriptor solve and the kept sign starts were screened (more if the search
        // widened); the rule picked one.
        assert!(result.candidates.len() > options.search.sign_starts);
        assert_eq!(result.candidates[0].0, StartOrigin::Descriptors);
        assert!(matches!(result.candidates[1].0, StartOrigin::Signs(_)));
        let scores: Vec<_> = result.candidates.iter().map(|c| c.1).collect();
        let index = options.search.choose(&scores).unwrap();
        assert_eq!(result.candidates[0].1.overlap, 1.0);
        // The screened choice, unless a final round ran and chose among its finalists.
        if result.finalists.is_empty() {
            assert_eq!(result.start, result.candidates[index].0);
        } else {
            assert!(result.finalists.iter().any(|f| f.0 == result.start));
            assert_eq!(result.finalists[0].0, result.candidates[index].0);
        }
        let ran = |timings: &bfm_pipeline::Timings, stage| {
            timings.stages.iter().filter(|(s, _)| *s == stage).count()
        };
        for stage in [Stage::StartSearch, Stage::Screening, Stage::PointMap] {
            assert_eq!(ran(&result.timings, stage), 1, "{stage}");
        }

        // Without the search: the descriptor solve alone, nothing screened.
        let off = MatchOptions {
            search: StartSearch::off(),
            ..options.clone()
        };
        assert!(options.search.is_on(), "on by default");
        let plain = match_prepared(pa, pb, &off, &mut Silent).unwrap();
        // Ranked by energy, no detail in any step: the shapes carry none, the scores say
        // so.
        let by_energy = MatchOptions {
            refine: RefineOptions {
                detail_weight: 0.0,
                ..options.clone().refine
            },
            search: StartSearch {
                detail_weight: 0.0,
                rule: SelectionRule {
                    rank: CandidateRank::Energy,
                    ..options.search.clone().rule
                },
                ..options.search.clone()
            },
            ..options.clone()
        };
        let (ea, eb) = PreparedShape::pair(pa.mesh(), pb.mesh(), &by_energy).unwrap();
        assert!(ea.detail.is_empty() && eb.detail.is_empty());
        let energy = match_prepared(&ea, &eb, &by_energy, &mut Silent).unwrap();
        assert!(energy.candidates.iter().all(|c| c.1.detail.is_nan()));
        assert_eq!(pa.detail.len(), pa.mesh().n_vertices());
        assert_eq!(plain.start, StartOrigin::Descriptors);
        assert!(plain.candidates.is_empty());
        assert_eq!(ran(&plain.timings, Stage::Screening), 0);
    });
}

#[test]
fn a_widened_search_screens_more_starts_and_chooses_among_all() {
    on_pose_pair(2, |pa, pb, options| {
        let with = |widen_below: f64| {
            let options = MatchOptions {
                search: StartSearch {
                    sign_starts: 1,
                    sign_starts_widened: 3,
                    rule: SelectionRule {
                        widen_below,
                        ..options.search.clone().rule
                    },
                    ..options.search.clone()
                },
                ..options.clone()
            };
            let result = match_prepared(pa, pb, &options, &mut Silent).unwrap();
            (options, result)
        };
        let (_, narrow) = with(0.0);
        let (wide_options, wide) = with(1.0);
        assert_eq!(narrow.candidates.len(), 2);
        // Two more sign starts and the descriptor solve with the stronger orientation term.
        assert_eq!(wide.candidates.len(), 5);
        assert!(matches!(wide.candidates[3].0, StartOrigin::Signs(_)));
        assert_eq!(wide.candidates[4].0, StartOrigin::Oriented);
        // The first candidates are the same, screened the same way.
        assert_eq!(wide.candidates[..2], narrow.candidates[..]);
        let scores: Vec<_> = wide.candidates.iter().map(|c| c.1).collect();
        let index = wide_options.search.choose(&scores).unwrap();
        assert_eq!(wide.start, wide.candidates[index].0);
        // Below the chosen candidate's agreement, nothing widens.
        let chosen = narrow
            .candidates
            .iter()
            .find(|c| c.0 == narrow.start)
            .unwrap();
        let (_, unchanged) = with(chosen.1.agreement);
        assert_eq!(unchanged.candidates, narrow.candidates);
        assert_eq!(unchanged.map, narrow.map);
    });
}

#[test]
fn sign_starts_are_square_distinct_and_sorted_by_energy() {
    on_pose_pair(1, |pa, pb, options| {
        let (constraints, _) = build_constraints(pa, pb, options).unwrap();
        let problem = fmap_problem(pa, pb, &constraints, options).unwrap();
        let search = StartSearch {
            sign_functions: 4,
            sign_starts: 16,
            ..StartSearch::default()
        };
        let starts = sign_starts(pa, pb, &problem, &search).unwrap();
        // At most the 2^4 sign choices, fewer where several upsample to the same map.
        assert!((1..=16).contains(&starts.len()), "{}", starts.len());
        let energies: Vec<f64> = starts.iter().map(|s| problem.value(s.c.view())).collect();
        assert!(energies.windows(2).all(|w| w[0] <= w[1]), "{energies:?}");
        let mut origins: Vec<u32> = starts
            .iter()
            .map(|s| match s.origin {
                StartOrigin::Signs(bits) => bits,
                other => panic!("{other:?} among the sign starts"),
            })
            .collect();
        origins.sort_unstable();
        origins.dedup();
        assert_eq!(origins.len(), starts.len(), "one start per sign choice");
        let norm = |m: &ndarray::Array2<f64>| m.iter().map(|x| x * x).sum::<f64>().sqrt();
        for (i, x) in starts.iter().enumerate() {
            for y in &starts[..i] {
                assert!(norm(&(&x.c - &y.c)) > DUPLICATE_START_DISTANCE * norm(&y.c));
            }
        }
        // The lowest-energy start comes first whatever is kept.
        let one = StartSearch {
            sign_starts: 1,
            ..search.clone()
        };
        assert_eq!(sign_starts(pa, pb, &problem, &one).unwrap()[0], starts[0]);
        for start in &starts {
            assert_eq!(start.c.dim(), (options.basis.k_fmap, options.basis.k_fmap));
        }
        let none = StartSearch {
            sign_functions: 0,
            ..search
        };
        assert!(sign_starts(pa, pb, &problem, &none).unwrap().is_empty());
    });
}

#[test]
fn the_final_round_refines_the_finalists_and_keeps_a_clear_choice() {
    on_pose_pair(2, |pa, pb, options| {
        let (constraints, _) = build_constraints(pa, pb, options).unwrap();
        let problem = fmap_problem(pa, pb, &constraints, options).unwrap();
        let mut starts = vec![Start {
            c: minimize(&problem, options).unwrap(),
            origin: StartOrigin::Descriptors,
        }];
        starts.extend(sign_starts(pa, pb, &problem, &options.search).unwrap());
        let nn = Recovery::NearestNeighbor;
        let mut screened: Vec<Screened> = Vec::new();
        for start in &starts {
            let reference = screened.first().map(|s| &s.map);
            screened.push(screen(pa, pb, &problem, start, options, &nn, reference).unwrap());
        }
        for repair in [true, false] {
            let options = MatchOptions {
                search: StartSearch {
                    repair,
                    ..options.search.clone()
                },
                ..options.clone()
            };
            let round =
                final_round(pa, pb, &problem, &starts, &screened, 0, &options, &nn).unwrap();
            // The screened choice is refined first, as the pipeline would refine it.
            assert_eq!(round.finalists[0].0, starts[0]);
            let (_, alone) =
                refine_chosen(pa, pb, &starts[0], Some(&screened[0]), &options, &nn).unwrap();
            let first = orientation_agreement(pa.mesh(), pb.mesh(), &alone);
            assert_eq!(round.finalists[0].1.agreement, first);
            assert!(round.finalists.len() <= 2 * options.search.finalists);
            assert!(round.finalists.iter().any(|f| f.0 == round.start));
            assert_eq!(round.map.len(), pa.mesh().n_vertices());
            assert_eq!(round.fmap.dim(), (options.basis.k, options.basis.k));
            if !repair {
                assert!(round
                    .finalists
                    .iter()
                    .all(|f| f.0.origin != StartOrigin::Repaired));
            }
            // With an unreachable margin the screened choice stays.
            let strict = MatchOptions {
                search: StartSearch {
                    rule: SelectionRule {
                        final_margin: 0.99,
                        ..options.search.clone().rule
                    },
                    ..options.search.clone()
                },
                ..options.clone()
            };
            let kept = final_round(pa, pb, &problem, &starts, &screened, 0, &strict, &nn).unwrap();
            assert_eq!(kept.start, starts[0]);
            assert_eq!(kept.map, alone);
        }
    });
}

#[test]
fn a_relabelled_copy_is_matched_vertex_for_vertex() {
    // B is A with its vertices in another order: an exact isometry whose eigenvectors may
    // come out with other signs, which the sign search enumerates.
    let pair = bfm_shapes::pose_pair(1000, 3).unwrap();
    let a = pair.a.mesh();
    let n = a.n_vertices();
    let new_index = PointMap::from_indices((0..n).map(|v| (v * 7 + 3) % n), n).unwrap();
    let mut vertices = a.vertices().to_vec();
    for (v, p) in a.vertices().iter().zip(new_index.iter()) {
        vertices[p] = *v;
    }
    let faces = a
        .faces()
        .iter()
        .map(|f| f.map(|v| new_index.as_slice()[v as usize]))
        .collect();
    let b = TriMesh::new(vertices, faces).unwrap();
    let options = small();
    let (pa, pb) = PreparedShape::pair(a, &b, &options).unwrap();
    // Also when the final ZoomOut resumes from the screened map, and when the screening
    // stops short of k_basis.
    let resumed = MatchOptions {
        refine: RefineOptions {
            regrow: Some(10),
            ..options.clone().refine
        },
        ..options.clone()
    };
    let short = MatchOptions {
        refine: RefineOptions {
            regrow: Some(10),
            ..options.clone().refine
        },
        search: StartSearch {
            screen_k: Some(25),
            ..StartSearch::default()
        },
        ..options.clone()
    };
    // The shell detail is carried over exactly by the true map, badly by a scrambled one.
    let exact = detail_residual(&pa, &pb, &new_index);
    assert!(exact < 1e-9, "{exact}");
    let scrambled = (0..n).map(|v| new_index.target((v + n / 2) % n));
    let scrambled = PointMap::from_indices(scrambled, n).unwrap();
    let wrong = detail_residual(&pa, &pb, &scrambled);
    assert!(wrong > 0.5, "{wrong}");
    for options in [&options, &resumed, &short] {
        let result = match_prepared(&pa, &pb, options, &mut Silent).unwrap();
        assert!(result.candidates.iter().all(|c| c.1.detail.is_finite()));
        let exact = (0..n)
            .filter(|&v| result.map.target(v) == new_index.target(v))
            .count();
        assert!(
            exact as f64 >= 0.95 * n as f64,
            "{exact} of {n} vertices exact"
        );
        assert_eq!(result.fmap.dim(), (options.basis.k, options.basis.k));
    }
}

#[test]
fn impossible_search_options_are_rejected() {
    on_pose_pair(3, |pa, pb, options| {
        let base = StartSearch::default();
        let cases = [
            (
                StartSearch {
                    rule: SelectionRule {
                        orientation_tolerance: 1.5,
                        ..base.clone().rule
                    },
                    ..base.clone()
                },
                "`search.rule.orientation_tolerance`",
            ),
            (
                StartSearch {
                    rule: SelectionRule {
                        orientation_tolerance: f64::NAN,
                        ..base.clone().rule
                    },
                    ..base.clone()
                },
                "`search.rule.orientation_tolerance`",
            ),
            (
                StartSearch {
                    step: 0,
                    ..base.clone()
                },
                "`search.step`",
            ),
            (
                StartSearch {
                    sign_functions: 17,
                    ..base.clone()
                },
                "`search.sign_functions`",
            ),
            (
                StartSearch {
                    samples: 10,
                    ..base.clone()
                },
                "`search.samples`",
            ),
            (
                StartSearch {
                    screen_k: Some(10),
                    ..base.clone()
                },
                "`search.screen_k`",
            ),
            (
                StartSearch {
                    screen_k: Some(41),
                    ..base.clone()
                },
                "`search.screen_k`",
            ),
            (
                StartSearch {
                    widen_orientation: -1.0,
                    ..base.clone()
                },
                "`search.widen_orientation`",
            ),
            (
                StartSearch {
                    rule: SelectionRule {
                        widen_below: 1.5,
                        ..base.clone().rule
                    },
                    ..base.clone()
                },
                "`search.rule.widen_below`",
            ),
            (
                StartSearch {
                    detail_weight: -1.0,
                    ..base.clone()
                },
                "`search.detail_weight`",
            ),
            (
                StartSearch {
                    rule: SelectionRule {
                        final_below: -0.1,
                        ..base.clone().rule
                    },
                    ..base.clone()
                },
                "`search.rule.final_below`",
            ),
            (
                StartSearch {
                    rule: SelectionRule {
                        confirm_overlap: 2.0,
                        ..base.clone().rule
                    },
                    ..base.clone()
                },
                "`search.rule.confirm_overlap`",
            ),
            (
                StartSearch {
                    rule: SelectionRule {
                        final_margin: 1.0,
                        ..base.clone().rule
                    },
                    ..base.clone()
                },
                "`search.rule.final_margin`",
            ),
            (
                StartSearch {
                    finalists: 0,
                    ..base.clone()
                },
                "`search.finalists`",
            ),
            (
                StartSearch {
                    repair_k: 41,
                    ..base.clone()
                },
                "`search.repair_k`",
            ),
        ];
        for (search, expected) in cases {
            let bad = MatchOptions {
                search,
                ..options.clone()
            };
            let err = match_prepared(pa, pb, &bad, &mut Silent).unwrap_err();
            assert!(matches!(err, PipelineError::InvalidOption(_)), "{err}");
            assert!(err.to_string().contains(expected), "{err}");
        }
        let shells = [
            (0, "`descriptors.detail_k` = 0"),
            (41, "`descriptors.detail_k` = 41"),
        ];
        let weights = [(f64::NAN, "`refine.detail_weight` = NaN")];
        let bad_options = shells
            .iter()
            .map(|&(k, e)| {
                (
                    MatchOptions {
                        descriptors: DescriptorOptions {
                            detail_k: k,
                            ..options.clone().descriptors
                        },
                        ..options.clone()
                    },
                    e,
                )
            })
            .chain(weights.iter().map(|&(w, e)| {
                (
                    MatchOptions {
                        refine: RefineOptions {
                            detail_weight: w,
                            ..options.clone().refine
                        },
                        ..options.clone()
                    },
                    e,
                )
            }));
        for (bad, expected) in bad_options {
            let err = match_prepared(pa, pb, &bad, &mut Silent).unwrap_err();
            assert!(err.to_string().contains(expected), "{err}");
        }
    });
}

/// A's conditioned positions turned by 180° about the axis of least spread (the figure
/// turned upside down and around, its orientation kept), each sent to the nearest vertex
/// of B.
fn turned_map(a: &TriMesh, b: &TriMesh) -> PointMap {
    use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
    let points = |m: &TriMesh| -> Vec<Vector3<f64>> {
        m.vertices()
            .iter()
            .map(|p| Vector3::new(p.x, p.y, p.z))
            .collect()
    };
    let (xa, xb) = (points(a), points(b));
    let spread = xa
        .iter()
        .fold(Matrix3::zeros(), |s, p| s + p * p.transpose());
    let eigen = spread.symmetric_eigen();
    let axis = eigen
        .eigenvectors
        .column(eigen.eigenvalues.imin())
        .into_owned();
    let turn = Rotation3::from_axis_angle(&Unit::new_normalize(axis), std::f64::consts::PI);
    let nearest = xa.iter().map(|p| {
        let q = turn * p;
        (0..xb.len())
            .min_by(|&i, &j| (xb[i] - q).norm().total_cmp(&(xb[j] - q).norm()))
            .unwrap()
    });
    PointMap::from_indices(nearest, xb.len()).unwrap()
}

#[test]
fn the_extrinsic_score_tells_the_map_from_the_figure_turned_around() {
    let pair = bfm_shapes::pose_pair(1000, 1).unwrap();
    let options = MatchOptions {
        search: StartSearch::default().extrinsic(),
        ..small()
    };
    let (pa, pb) = PreparedShape::pair(pair.a.mesh(), pair.b.mesh(), &options).unwrap();
    assert_eq!(
        pa.mesh().n_vertices(),
        pair.a.mesh().n_vertices(),
        "nothing repaired"
    );
    let truth = &pair.a_to_b;
    let score = ExtrinsicScore::new(&pa, &pb, &options).unwrap();
    let correct = score.residual(truth).unwrap();
    let turned = score.residual(&turned_map(pa.mesh(), pb.mesh())).unwrap();
    assert!(correct.is_finite() && correct >= 0.0);
    assert!(correct < 0.5 * turned, "correct {correct}, turned {turned}");
    // A map outside B is an error, not a panic.
    let bad = PointMap::new(truth.as_slice().to_vec(), pb.mesh().n_vertices() + 1).unwrap();
    assert!(score.residual(&bad).is_err());

    // The search with the extrinsic rank scores every candidate, chooses the lowest
    // residual among the well-oriented ones, and finds the correct map.
    let result = match_prepared(&pa, &pb, &options, &mut Silent).unwrap();
    let scores: Vec<_> = result.candidates.iter().map(|c| c.1).collect();
    assert!(scores.len() > StartSearch::default().sign_starts_widened.min(8));
    assert!(scores
        .iter()
        .all(|s| s.extrinsic.is_some_and(f64::is_finite)));
    let index = options.search.choose(&scores).unwrap();
    assert_eq!(result.start, result.candidates[index].0);
    assert!(result.finalists.is_empty(), "no final round");
    let b_points = pb.mesh().vertices();
    let error: f64 = (result.map.iter().zip(truth.iter()))
        .map(|(i, j)| (b_points[i] - b_points[j]).norm())
        .sum::<f64>()
        / truth.len() as f64;
    assert!(error < 0.05, "mean error {error} of unit area");
}
