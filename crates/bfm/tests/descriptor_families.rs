//! Every descriptor family of `--descriptors` matches the built-in pose pair, alone and all
//! together, with the default orientation term: a valid map of sane error against the
//! built-in ground truth. `regions` through the command line too.

use std::process::Command;

use bfm::descriptors::DescriptorKind;
use bfm::eval::TruthScorer;
use bfm::mesh::PointMap;
use bfm::pipeline::{match_shapes, BasisOptions, DescriptorOptions, MatchOptions, Silent};
use bfm::shapes::PosePair;

/// The mean geodesic error (÷ √area of B) of `map` on every 5th vertex of A.
fn mean_error(pair: &PosePair, map: &PointMap) -> f64 {
    TruthScorer::new(pair.a.mesh(), pair.b.mesh(), &pair.a_to_b, 5)
        .and_then(|scorer| scorer.score(map, "map"))
        .unwrap()
        .direct
        .mean
}

fn small(descriptors: Vec<DescriptorKind>) -> MatchOptions {
    MatchOptions {
        basis: BasisOptions::sized(40, 15),
        descriptors: DescriptorOptions {
            kinds: descriptors,
            ..DescriptorOptions::default()
        },
        ..MatchOptions::default()
    }
}

#[test]
fn every_family_alone_and_all_together_match_the_pose_pair() {
    let pair = bfm::shapes::pose_pair(1000, 4).unwrap();
    let (a, b) = (pair.a.mesh(), pair.b.mesh());
    let mut cases: Vec<Vec<DescriptorKind>> =
        DescriptorKind::ALL.iter().map(|&k| vec![k]).collect();
    cases.push(DescriptorKind::ALL.to_vec());
    for descriptors in cases {
        let names: Vec<&str> = descriptors.iter().map(|k| k.name()).collect();
        let result = match_shapes(a, b, &small(descriptors.clone()), &mut Silent)
            .unwrap_or_else(|e| panic!("{names:?}: {e}"));
        assert_eq!(result.map.len(), a.n_vertices(), "{names:?}");
        assert_eq!(result.map.n_target(), b.n_vertices(), "{names:?}");
        let error = mean_error(&pair, &result.map);
        eprintln!("{names:?}: mean error {error:.4}");
        assert!(error < 0.1, "{names:?}: mean error {error}");
    }
}

#[test]
fn regions_match_from_the_command_line() {
    let dir = std::env::temp_dir().join(format!("bfm-regions-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let pair = bfm::shapes::pose_pair(1000, 4).unwrap();
    let (a, b, out) = (dir.join("a.off"), dir.join("b.off"), dir.join("a_b.map"));
    bfm::io::write_mesh(&a, pair.a.mesh()).unwrap();
    bfm::io::write_mesh(&b, pair.b.mesh()).unwrap();
    let done = Command::new(env!("CARGO_BIN_EXE_bfm"))
        .arg("match")
        .arg(&a)
        .arg(&b)
        .args([
            "--out",
            out.to_str().unwrap(),
            "--k",
            "40",
            "--k-fmap",
            "15",
        ])
        .args(["--descriptors", "regions", "--quiet"])
        .output()
        .unwrap();
    assert!(
        done.status.success(),
        "{}",
        String::from_utf8_lossy(&done.stderr)
    );
    let map = bfm::io::read_map(
        &out,
        bfm::io::IndexBase::Zero,
        Some(pair.b.mesh().n_vertices()),
    )
    .unwrap();
    assert_eq!(map.len(), pair.a.mesh().n_vertices());
    std::fs::remove_dir_all(&dir).unwrap();
}
