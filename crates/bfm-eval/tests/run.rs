//! The pipeline's run over a dataset's pairs: the maps of `match_shapes` on every pair,
//! the records in the order of the methods and pairs, whichever shapes the pairs share.

mod common;

use bfm_eval::{run_methods, Dataset, EvalError, GeodesicCache, Method, PairInputs, PairSelection};
use bfm_mesh::{Point3, PointMap, TriMesh};
use bfm_pipeline::{match_shapes, BasisOptions, MatchOptions, Silent};

/// `mesh` scaled by `s` and moved by `t` (the same shape to the matcher).
fn moved(mesh: &TriMesh, s: f64, t: f64) -> TriMesh {
    let vertices = mesh
        .vertices()
        .iter()
        .map(|p| Point3::new(s * p.x + t, s * p.y, s * p.z - t))
        .collect();
    TriMesh::new(vertices, mesh.faces().to_vec()).unwrap()
}

#[test]
fn every_method_on_every_pair_gives_the_map_of_match_shapes() {
    let dir = common::temp_dir("run");
    let pose = bfm_shapes::pose_pair(1000, 3).unwrap();
    let (a, b) = (pose.a.mesh().clone(), pose.b.mesh().clone());
    let c = moved(&a, 2.5, 0.3);
    let (n_a, n_b) = (a.n_vertices(), b.n_vertices());
    let template = PointMap::from_indices((0..n_a).step_by(3), n_a).unwrap();
    let images = template.iter().map(|v| pose.a_to_b.target(v));
    let images = PointMap::from_indices(images, n_b).unwrap();
    let shapes = [
        bfm_eval::Shape::new("a", a, template.clone(), None).unwrap(),
        bfm_eval::Shape::new("b", b, images, None).unwrap(),
        bfm_eval::Shape::new("c", c, template, None).unwrap(),
    ];
    let data = dir.join("data");
    common::write_dataset(
        &data,
        &shapes.iter().collect::<Vec<_>>(),
        "a\tb\nb\ta\nc\tb\n",
    );
    let dataset = Dataset::open(&data).unwrap();
    let pairs = PairSelection::All.select(dataset.pairs());
    let base = MatchOptions {
        basis: BasisOptions {
            k: 30,
            ..BasisOptions::default()
        },
        ..MatchOptions::default()
    };
    // Two of the cheaper presets: what is checked is the run over pairs, not accuracy.
    let methods: Vec<Method> = ["bfm-nostarts", "bfm-init"]
        .iter()
        .map(|name| Method::named(name, &base).unwrap())
        .collect();
    let inputs = PairInputs::load(&dataset, &pairs, false).unwrap();
    let mut cache = GeodesicCache::new(dir.join("cache")).unwrap();
    let mut maps = Vec::new();
    let records = run_methods(&inputs, &pairs, &methods, &mut cache, |record, map| {
        maps.push((record.method.clone(), record.pair.clone(), map.clone()));
        Ok(())
    })
    .unwrap();

    // Method-major, then in the pairs' order.
    let order: Vec<(String, String, String)> = records
        .iter()
        .map(|r| (r.method.clone(), r.pair.a.clone(), r.pair.b.clone()))
        .collect();
    let mut expected = Vec::new();
    for m in &methods {
        for p in &pairs {
            expected.push((m.name.clone(), p.a.clone(), p.b.clone()));
        }
    }
    assert_eq!(order, expected);
    assert_eq!(maps.len(), records.len());
    for (method, pair, map) in &maps {
        let options = &methods.iter().find(|m| &m.name == method).unwrap().options;
        let alone = match_shapes(
            &inputs.shape(&pair.a).mesh,
            &inputs.shape(&pair.b).mesh,
            options,
            &mut Silent,
        )
        .unwrap();
        assert_eq!(&alone.map, map, "{method} on {pair}");
    }
    // The scaled, moved copy of A is matched as A is.
    let mean = |a: &str, b: &str| {
        records
            .iter()
            .find(|r| r.method == "bfm-nostarts" && r.pair.a == a && r.pair.b == b)
            .unwrap()
            .score
            .direct
            .mean
    };
    assert!((mean("a", "b") - mean("c", "b")).abs() < 1e-9);
    assert!(mean("a", "b") < 0.1, "{}", mean("a", "b"));
    for r in &records {
        assert_eq!(r.seconds[0].0, "spectra");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_unknown_method_lists_the_known_ones() {
    let err = Method::named("bfm-quick", &MatchOptions::default()).unwrap_err();
    assert!(matches!(err, EvalError::UnknownMethod { .. }));
    let message = err.to_string();
    for name in Method::names() {
        assert!(message.contains(&name), "{message}");
    }
    assert!(!message.contains("bfm-default"), "{message}");
    assert!(Method::named("bfm-default", &MatchOptions::default()).is_err());
    assert_eq!(Method::names()[0], "bfm");
}
