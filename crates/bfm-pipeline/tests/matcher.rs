//! The matcher built from parts, from outside the crate: a plugged-in point-map recovery
//! is the one used (whatever its name), as are a plugged-in eigensolver, distance method
//! and energy term; a plugged-in refinement refines every candidate, plugged-in start
//! search rounds run as the options they describe, and the free functions equal the
//! matcher of their options.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

use bfm_assign::ndarray::{s, Array2, ArrayView2};
use bfm_assign::{AssignError, NearestNeighbor, PointMap, PointMapRecovery};
use bfm_descriptors::DescriptorKind;
use bfm_pipeline::{
    build_constraints, fmap_problem_with, match_prepared, match_shapes, minimize, BasisOptions,
    BuiltinDistances, DistanceMethod, EnergyTerm, MatchOptions, Matcher, MatcherBuilder,
    PreparedShape, Recovery, RecoveryKind, RefineOptions, Silent, UserTerms,
};
use bfm_spectral::Basis;

fn small() -> MatchOptions {
    MatchOptions {
        basis: BasisOptions::sized(40, 15),
        ..MatchOptions::default()
    }
}

/// [`small`] without the extrinsic alignment: the final map is then the refinement's (and
/// the recovery's) map of the final functional map.
fn small_unaligned() -> MatchOptions {
    MatchOptions {
        refine: RefineOptions {
            extrinsic_weight: 0.0,
            ..small().refine
        },
        ..small()
    }
}

/// Plain nearest neighbour under the built-in method's name, counting its calls.
struct CountingNearest {
    calls: Arc<AtomicUsize>,
}

impl PointMapRecovery for CountingNearest {
    fn name(&self) -> &'static str {
        "nn"
    }

    fn recover(
        &self,
        phi_m: ArrayView2<'_, f64>,
        phi_n: ArrayView2<'_, f64>,
        c: ArrayView2<'_, f64>,
    ) -> Result<PointMap, AssignError> {
        self.calls.fetch_add(1, Ordering::Relaxed);
        NearestNeighbor::default().recover(phi_m, phi_n, c)
    }
}

#[test]
fn a_plugged_in_recovery_gives_every_point_map_even_under_a_built_in_name() {
    let pair = bfm_shapes::pose_pair(1200, 2).unwrap();
    let (a, b) = (pair.a.mesh(), pair.b.mesh());
    let options = small_unaligned();
    let calls = Arc::new(AtomicUsize::new(0));
    let matcher = MatcherBuilder::default()
        .options(options.clone())
        .recovery(CountingNearest {
            calls: Arc::clone(&calls),
        })
        .build();
    assert!(matches!(matcher.recovery(), Recovery::Method(_)));
    let (pa, pb) = (
        matcher.prepare(a, 'A').unwrap(),
        matcher.prepare(b, 'B').unwrap(),
    );
    let result = matcher.match_prepared(&pa, &pb, &mut Silent).unwrap();
    // The initial map, the screened maps and the final map.
    assert!(calls.load(Ordering::Relaxed) >= 2);
    let k = options.basis.k;
    let (phi_a, phi_b) = (pa.basis.eigenvectors(), pb.basis.eigenvectors());
    let plain = NearestNeighbor::default()
        .recover(
            phi_b.slice(s![.., ..k]),
            phi_a.slice(s![.., ..k]),
            result.fmap.view(),
        )
        .unwrap();
    assert_eq!(result.map, pa.input.extend_map(&plain, &pb.input).unwrap());
    // The built-in nearest neighbour takes the refinement's last step, which also matches
    // the shell detail: another map from the same start.
    let builtin = match_prepared(&pa, &pb, &options, &mut Silent).unwrap();
    assert_eq!(builtin.start, result.start);
    assert_ne!(builtin.map, result.map);
}

#[test]
fn the_free_functions_are_the_matcher_of_their_options() {
    let pair = bfm_shapes::pose_pair(1000, 3).unwrap();
    let (a, b) = (pair.a.mesh(), pair.b.mesh());
    for kind in [RecoveryKind::Nn, RecoveryKind::Balanced] {
        let options = MatchOptions {
            recovery: kind,
            ..small()
        };
        let matcher = Matcher::from(options.clone());
        assert_eq!(matcher.recovery().method().name(), kind.to_string());
        assert_eq!(
            matcher.match_shapes(a, b, &mut Silent).unwrap().map,
            match_shapes(a, b, &options, &mut Silent).unwrap().map
        );
        // The builder without parts is the same matcher.
        let built = Matcher::builder().options(options.clone()).build();
        assert_eq!(built.recovery().method().name(), kind.to_string());
        assert_eq!(built.options(), &options);
    }
}

#[test]
fn a_shape_prepared_with_other_options_is_refused_with_what_differs() {
    let pair = bfm_shapes::pose_pair(1000, 1).unwrap();
    let (a, b) = (pair.a.mesh(), pair.b.mesh());
    // Prepared without the start search and the shell detail.
    let plain = MatchOptions {
        refine: RefineOptions {
            detail_weight: 0.0,
            ..small().refine
        },
        search: bfm_pipeline::StartSearch::off(),
        ..small()
    };
    assert!(!plain.uses_detail() && small().uses_detail());
    let (pa, pb) = bfm_pipeline::PreparedShape::pair(a, b, &plain).unwrap();
    assert_eq!(pa.prepared.k_basis, plain.basis.k);
    assert_eq!(pa.prepared.detail_k, None);
    assert!(match_prepared(&pa, &pb, &plain, &mut Silent).is_ok());
    let refused = |options: &MatchOptions| {
        match_prepared(&pa, &pb, options, &mut Silent)
            .expect_err("a mismatch is refused")
            .to_string()
    };
    let message = refused(&small());
    assert!(
        message.contains("shape A was prepared with no shell detail"),
        "{message}"
    );
    let more = MatchOptions {
        basis: BasisOptions {
            k: plain.basis.k + 10,
            ..plain.clone().basis
        },
        ..plain.clone()
    };
    assert!(refused(&more).contains("40 eigenpairs, the options ask for 50"));
    let other = if plain.basis.laplacian == bfm_pipeline::LaplacianKind::Cws {
        bfm_pipeline::LaplacianKind::Ancws
    } else {
        bfm_pipeline::LaplacianKind::Cws
    };
    let message = refused(&MatchOptions {
        basis: BasisOptions {
            laplacian: other,
            ..plain.clone().basis
        },
        ..plain.clone()
    });
    assert!(
        message.contains(&format!("Laplacian, the options ask for `{other}`")),
        "{message}"
    );
    // Fewer eigenpairs than prepared are a prefix of the basis: accepted.
    let fewer = MatchOptions {
        basis: BasisOptions {
            k: 30,
            ..plain.basis
        },
        ..plain
    };
    assert!(match_prepared(&pa, &pb, &fewer, &mut Silent).is_ok());
}

#[test]
fn a_basis_computed_on_the_input_is_carried_to_the_unit_area_mesh() {
    use bfm_laplace::{AreaNormalizedCotangent, Discretization};
    use bfm_mesh::{TriMesh, VertexAreaKind};
    use bfm_spectral::{Eigensolver, ShiftInvertLanczos};

    let pair = bfm_shapes::pose_pair(1000, 4).unwrap();
    // The input in other units: 7 times larger.
    let mesh = pair.a.mesh();
    let big: Vec<_> = mesh.vertices().iter().map(|p| p * 7.0).collect();
    let big = TriMesh::new(big, mesh.faces().to_vec()).unwrap();
    let options = small();
    let ancws = AreaNormalizedCotangent {
        areas: VertexAreaKind::MixedVoronoi,
    };
    let basis = ShiftInvertLanczos::default()
        .solve(&ancws.assemble(&big).unwrap(), options.basis.k)
        .unwrap();
    let matcher = Matcher::from(options.clone());
    let given = matcher.prepare_with_basis(&big, &basis, 'A').unwrap();
    let own = matcher.prepare(&big, 'A').unwrap();
    assert_eq!(given.prepared.laplacian, None);
    for (x, y) in given
        .basis
        .eigenvalues()
        .iter()
        .zip(own.basis.eigenvalues())
        .skip(1)
    {
        assert!((x - y).abs() <= 1e-6 * y, "{x} against {y}");
    }
    // The mass of the unit-area mesh: total 1.
    let total: f64 = given.basis.mass().vertex_weights().iter().sum();
    assert!((total - 1.0).abs() < 1e-9, "{total}");

    let refused = |result: Result<bfm_pipeline::PreparedShape, bfm_pipeline::PipelineError>| {
        result.map(|_| ()).expect_err("refused").to_string()
    };
    let other = pair.b.mesh();
    let message = refused(matcher.prepare_with_basis(other, &basis, 'B'));
    assert!(
        message.contains("the basis of shape B") && message.contains("rows"),
        "{message}"
    );
    let more = Matcher::from(MatchOptions {
        basis: BasisOptions {
            k: options.basis.k + 5,
            ..options.clone().basis
        },
        ..options.clone()
    });
    let message = refused(more.prepare_with_basis(&big, &basis, 'A'));
    assert!(
        message.contains("eigenpairs, the options ask for"),
        "{message}"
    );
}

/// The built-in eigensolver, counting its solves.
struct CountingSolver(Arc<AtomicUsize>);

impl bfm_spectral::Eigensolver for CountingSolver {
    fn solve(
        &self,
        operator: &bfm_laplace::LaplaceOperator,
        k: usize,
    ) -> Result<bfm_spectral::SpectralBasis, bfm_spectral::SpectralError> {
        self.0.fetch_add(1, Ordering::Relaxed);
        bfm_spectral::ShiftInvertLanczos::default().solve(operator, k)
    }
}

/// A built-in distance method, counting the solvers it builds.
struct CountingDistances(BuiltinDistances, Arc<AtomicUsize>);

impl DistanceMethod for CountingDistances {
    fn name(&self) -> &'static str {
        self.0.name()
    }

    fn build(
        &self,
        mesh: &bfm_mesh::TriMesh,
    ) -> Result<bfm_pipeline::Distances, bfm_geodesic::GeodesicError> {
        self.1.fetch_add(1, Ordering::Relaxed);
        self.0.build(mesh)
    }
}

#[test]
fn a_plugged_in_eigensolver_and_distance_method_prepare_both_shapes() {
    let pair = bfm_shapes::pose_pair(1200, 2).unwrap();
    let (a, b) = (pair.a.mesh(), pair.b.mesh());
    // The keypoints use the geodesic distances.
    let options = MatchOptions {
        descriptors: bfm_pipeline::DescriptorOptions {
            kinds: vec![DescriptorKind::Wks, DescriptorKind::Keypoints],
            ..small().descriptors
        },
        ..small()
    };
    let builtin = match_shapes(a, b, &options, &mut Silent).unwrap();
    let (solves, builds) = (Arc::new(AtomicUsize::new(0)), Arc::new(AtomicUsize::new(0)));
    let matcher = MatcherBuilder::default()
        .options(options.clone())
        .eigensolver(CountingSolver(solves.clone()))
        .distances(CountingDistances(
            BuiltinDistances::FastMarching,
            builds.clone(),
        ))
        .build();
    let same = matcher.match_shapes(a, b, &mut Silent).unwrap();
    assert_eq!(solves.load(Ordering::Relaxed), 2);
    assert_eq!(builds.load(Ordering::Relaxed), 2);
    // The same solver (seed 0) and the same distances: the same map.
    assert_eq!(same.map, builtin.map);
    // Another distance method gives another, still complete, map.
    for method in [BuiltinDistances::Dijkstra, BuiltinDistances::Heat] {
        let other = MatcherBuilder::default()
            .options(options.clone())
            .distances(method)
            .build();
        assert_eq!(other.shape_parts().distances.name(), method.name());
        let result = other.match_shapes(a, b, &mut Silent).unwrap();
        assert_eq!(result.map.len(), a.n_vertices());
        assert!(result
            .constraints
            .columns
            .iter()
            .any(|(f, _)| *f == "keypoints"));
    }
}

/// `weight · ‖C − target‖²`, a term of one's own.
struct Towards {
    target: Array2<f64>,
    weight: f64,
    builds: Arc<AtomicUsize>,
}

struct TowardsTerm(Array2<f64>);

impl bfm_fmap::Energy for TowardsTerm {
    fn shape(&self) -> (usize, usize) {
        self.0.dim()
    }

    fn value(&self, c: ArrayView2<'_, f64>) -> f64 {
        (&c - &self.0).mapv(|x| x * x).sum()
    }

    fn gradient(&self, c: ArrayView2<'_, f64>) -> Array2<f64> {
        (&c - &self.0) * 2.0
    }
}

impl EnergyTerm for Towards {
    fn name(&self) -> &'static str {
        "towards"
    }

    fn weight(&self) -> f64 {
        self.weight
    }

    fn build(
        &self,
        _a: &PreparedShape,
        _b: &PreparedShape,
        _constraints: &bfm_descriptors::ConstraintSet,
        k: usize,
    ) -> Result<Box<dyn bfm_fmap::Energy>, bfm_pipeline::PipelineError> {
        self.builds.fetch_add(1, Ordering::Relaxed);
        assert_eq!(self.target.dim(), (k, k));
        Ok(Box::new(TowardsTerm(self.target.clone())))
    }
}

#[test]
fn a_plugged_in_energy_term_enters_the_functional_map() {
    let pair = bfm_shapes::pose_pair(1200, 2).unwrap();
    let (a, b) = (pair.a.mesh(), pair.b.mesh());
    let options = MatchOptions {
        search: bfm_pipeline::StartSearch::off(),
        ..small()
    };
    let (pa, pb) = PreparedShape::pair(a, b, &options).unwrap();
    let (constraints, _) = build_constraints(&pa, &pb, &options).unwrap();
    let k = options.basis.k_fmap;
    // A heavy pull towards a target: the minimizer is the target.
    let target = Array2::from_shape_fn((k, k), |(i, j)| if i == j { 0.5 } else { 0.0 });
    let builds = Arc::new(AtomicUsize::new(0));
    let towards = |weight: f64| Towards {
        target: target.clone(),
        weight,
        builds: builds.clone(),
    };
    let user = UserTerms(vec![Arc::new(towards(1e9))]);
    let problem = fmap_problem_with(&pa, &pb, &constraints, &options, &user).unwrap();
    let c = minimize(&problem, &options).unwrap();
    let off = (&c - &target)
        .mapv(f64::abs)
        .fold(0.0_f64, |m, &x| m.max(x));
    assert!(off < 1e-3, "the minimizer is {off} away from the target");
    // The matcher builds the term once per pair and it changes the descriptor solve.
    let plain = Matcher::from(options.clone())
        .match_prepared(&pa, &pb, &mut Silent)
        .unwrap();
    let pulled = MatcherBuilder::default()
        .options(options)
        .energy(towards(1e3))
        .build()
        .match_prepared(&pa, &pb, &mut Silent)
        .unwrap();
    assert_eq!(builds.load(Ordering::Relaxed), 2);
    assert_ne!(plain.initial_map, pulled.initial_map);
}

#[test]
fn a_plugged_in_discretization_assembles_both_meshes() {
    let pair = bfm_shapes::pose_pair(1200, 2).unwrap();
    let (a, b) = (pair.a.mesh(), pair.b.mesh());
    let options = small();
    // The discretization the options name, plugged in as a part: the same map, and the
    // shapes record no Laplacian of the options'.
    let ancws = bfm_laplace::AreaNormalizedCotangent {
        areas: bfm_mesh::VertexAreaKind::MixedVoronoi,
    };
    assert_eq!(options.basis.laplacian, bfm_pipeline::LaplacianKind::Ancws);
    let matcher = MatcherBuilder::default()
        .options(options.clone())
        .discretization(ancws)
        .build();
    let pa = matcher.prepare(a, 'A').unwrap();
    assert_eq!(pa.prepared.laplacian, None);
    let plugged = matcher.match_shapes(a, b, &mut Silent).unwrap();
    let builtin = match_shapes(a, b, &options, &mut Silent).unwrap();
    assert_eq!(plugged.map, builtin.map);
    // Another discretization gives another basis.
    let cws = MatcherBuilder::default()
        .options(options)
        .discretization(bfm_laplace::Cotangent)
        .build();
    let pc = cws.prepare(a, 'A').unwrap();
    assert_ne!(pc.basis.eigenvalues(), pa.basis.eigenvalues());
}

#[test]
fn plugged_in_rounds_run_as_the_options_they_describe() {
    use bfm_pipeline::{rounds, CandidateSource, Round, RoundRefinement, RoundTrigger};
    let pair = bfm_shapes::pose_pair(1200, 2).unwrap();
    let (a, b) = (pair.a.mesh(), pair.b.mesh());
    let options = small();
    let by_options = match_shapes(a, b, &options, &mut Silent).unwrap();
    // The plan the options describe, plugged in, is the same search.
    let same = Matcher::builder()
        .options(options.clone())
        .rounds(rounds(&options))
        .build()
        .match_shapes(a, b, &mut Silent)
        .unwrap();
    assert_eq!(same.map, by_options.map);
    assert_eq!(same.candidates, by_options.candidates);
    // One round of six sign starts is the search with six sign starts that never widens
    // and never goes to a final round.
    let one_round = vec![Round {
        when: RoundTrigger::Always,
        sources: vec![CandidateSource::SignStarts { from: 0, to: 6 }],
        refinement: RoundRefinement::Screening,
    }];
    let plugged = Matcher::builder()
        .options(options.clone())
        .rounds(one_round)
        .build()
        .match_shapes(a, b, &mut Silent)
        .unwrap();
    let mut six = options.clone();
    six.search.sign_starts = 6;
    six.search.rule.widen_below = 0.0;
    six.search.rule.final_below = 0.0;
    let described = match_shapes(a, b, &six, &mut Silent).unwrap();
    assert_eq!(plugged.candidates.len(), 7);
    assert_eq!(plugged.candidates, described.candidates);
    assert_eq!(plugged.map, described.map);
    assert!(plugged.finalists.is_empty());
    // A plan that cannot run is refused before any work, by round.
    let mut backwards = rounds(&options);
    backwards.reverse();
    let error = Matcher::builder()
        .options(options)
        .rounds(backwards)
        .build()
        .match_shapes(a, b, &mut Silent)
        .unwrap_err()
        .to_string();
    assert!(
        error.contains("start search round 1: a round that refines fully must be the last"),
        "{error}"
    );
}

/// No refinement at all: the point map of the map given, counting its calls.
struct Unrefined {
    calls: Arc<AtomicUsize>,
}

impl bfm_pipeline::Refinement for Unrefined {
    fn refine(
        &self,
        a: &PreparedShape,
        b: &PreparedShape,
        c: ArrayView2<'_, f64>,
        _options: &MatchOptions,
        recovery: &Recovery,
    ) -> Result<(Array2<f64>, bfm_pipeline::PointMap), bfm_pipeline::PipelineError> {
        self.calls.fetch_add(1, Ordering::Relaxed);
        let map = bfm_pipeline::point_map(a, b, c, recovery.method())?;
        Ok((c.to_owned(), map))
    }
}

#[test]
fn a_plugged_in_refinement_refines_every_candidate_and_the_final_map() {
    use bfm_pipeline::RefineKind;
    let pair = bfm_shapes::pose_pair(1200, 2).unwrap();
    let (a, b) = (pair.a.mesh(), pair.b.mesh());
    let options = small_unaligned();
    let calls = Arc::new(AtomicUsize::new(0));
    let plugged = Matcher::builder()
        .options(options.clone())
        .refinement(Unrefined {
            calls: calls.clone(),
        })
        .build()
        .match_shapes(a, b, &mut Silent)
        .unwrap();
    // The same as the built-in matcher with no refinement, screening included.
    let none = MatchOptions {
        refine: RefineOptions {
            kind: RefineKind::None,
            ..options.refine.clone()
        },
        ..options
    };
    let unrefined = match_shapes(a, b, &none, &mut Silent).unwrap();
    assert_eq!(plugged.map, unrefined.map);
    assert_eq!(plugged.candidates, unrefined.candidates);
    // Called once per screened candidate and once per final map.
    let refined = plugged.candidates.len() + plugged.finalists.len().max(1);
    assert_eq!(calls.load(Ordering::Relaxed), refined);
}
