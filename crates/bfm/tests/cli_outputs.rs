//! The subcommands' outputs on generated shapes: files of the documented layout.

use std::path::{Path, PathBuf};

use bfm::shapes::PosePair;
use std::process::Command;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("bfm-cli-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn bfm(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_bfm"))
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The built-in pose pair (1000 vertices) written into `dir` as the files `a` and `b`.
fn written_pair(dir: &Path, a: &str, b: &str) -> (PosePair, PathBuf, PathBuf) {
    let pair = bfm::shapes::pose_pair(1000, 4).unwrap();
    let (a, b) = (dir.join(a), dir.join(b));
    bfm::io::write_mesh(&a, pair.a.mesh()).unwrap();
    bfm::io::write_mesh(&b, pair.b.mesh()).unwrap();
    (pair, a, b)
}

#[test]
fn descriptors_and_match_write_their_files() {
    let dir = scratch("outputs");
    let (pair, a, b) = written_pair(&dir, "a.off", "b.ply");
    let (a_s, b_s) = (a.to_str().unwrap(), b.to_str().unwrap());
    let n_a = pair.a.mesh().n_vertices();

    // An .npy family of A on 30 eigenpairs: its (rows, columns).
    let family = |kind: &str| {
        let file = dir.join(format!("{kind}.npy"));
        let f = file.to_str().unwrap();
        bfm(&["descriptors", a_s, "--kind", kind, "--k", "30", "--out", f]);
        let values = bfm::io::read_npy(&file).unwrap();
        (values.rows(), values.cols())
    };
    assert_eq!(family("hks"), (n_a, 16));
    assert_eq!(family("detail"), (n_a, 1));

    let keypoints = dir.join("keypoints.txt");
    let kp = keypoints.to_str().unwrap();
    bfm(&[
        "descriptors",
        a_s,
        "--kind",
        "keypoints",
        "--k",
        "30",
        "--out",
        kp,
    ]);
    let text = std::fs::read_to_string(&keypoints).unwrap();
    let rows: Vec<&str> = text.lines().filter(|l| !l.starts_with('#')).collect();
    assert!(!rows.is_empty());
    for row in rows {
        let vertex: usize = row.split_whitespace().next().unwrap().parse().unwrap();
        assert!(vertex < n_a);
    }

    let map = dir.join("a_b.map");
    let m = map.to_str().unwrap();
    bfm(&[
        "match", a_s, b_s, "--out", m, "--k", "40", "--k-fmap", "15", "--quiet",
    ]);
    let map = bfm::io::read_map(
        &map,
        bfm::io::IndexBase::Zero,
        Some(pair.b.mesh().n_vertices()),
    )
    .unwrap();
    assert_eq!(map.len(), n_a);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn every_command_takes_point_clouds() {
    let dir = scratch("clouds");
    let pair = bfm::shapes::pose_pair(1000, 4).unwrap();
    let cloud_a = bfm::shapes::VertexCloud::new(pair.a.mesh(), 1);
    let cloud_b = bfm::shapes::VertexCloud::new(pair.b.mesh(), 2);
    let (a, b) = (dir.join("scan_a.ply"), dir.join("scan_b.xyz"));
    bfm::io::write_shape(&a, &bfm::mesh::Shape::Cloud(cloud_a.cloud.clone())).unwrap();
    bfm::io::write_shape(&b, &bfm::mesh::Shape::Cloud(cloud_b.cloud.clone())).unwrap();
    let (a_s, b_s) = (a.to_str().unwrap(), b.to_str().unwrap());
    let n_a = cloud_a.cloud.n_points();

    let info = bfm(&["info", a_s]);
    assert!(info.contains("point cloud (no faces)"), "{info}");
    assert!(
        info.contains(&format!("points:              {n_a}")),
        "{info}"
    );

    let values = dir.join("values.npy");
    let spectrum = bfm(&[
        "spectrum",
        a_s,
        "--k",
        "12",
        "--values",
        values.to_str().unwrap(),
    ]);
    assert!(
        spectrum.contains("point-cloud Laplacian, 8..30 neighbours"),
        "{spectrum}"
    );
    let values = bfm::io::read_npy(&values).unwrap();
    assert_eq!((values.rows(), values.cols()), (12, 1));
    assert!(values.data()[0].abs() < 1e-8 && values.data()[1] > 0.0);

    let wks = dir.join("wks.npy");
    bfm(&[
        "descriptors",
        b_s,
        "--kind",
        "wks",
        "--k",
        "30",
        "--out",
        wks.to_str().unwrap(),
    ]);
    assert_eq!(
        bfm::io::read_npy(&wks).unwrap().rows(),
        cloud_b.cloud.n_points()
    );

    let distances = dir.join("d.txt");
    bfm(&[
        "geodesic",
        a_s,
        "--source",
        "3",
        "--out",
        distances.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(&distances).unwrap();
    assert_eq!(text.lines().count(), n_a);

    // A face-less PLY to a text cloud: one line per point of A, each a point of B.
    let map = dir.join("a_b.map");
    let m = map.to_str().unwrap();
    bfm(&[
        "match", a_s, b_s, "--out", m, "--k", "40", "--k-fmap", "15", "--quiet",
    ]);
    let points = bfm::io::read_map(
        &map,
        bfm::io::IndexBase::Zero,
        Some(cloud_b.cloud.n_points()),
    )
    .unwrap();
    assert_eq!(points.len(), n_a);
}

#[test]
fn presets_and_config_files_choose_the_options_and_the_map() {
    let dir = scratch("presets");
    let (pair, a, b) = written_pair(&dir, "a.off", "b.off");
    let (a_s, b_s) = (a.to_str().unwrap(), b.to_str().unwrap());
    let path = |name: &str| dir.join(name).to_str().unwrap().to_string();

    // The paper's method, end to end: a complete map, its printed options those of the
    // preset with the flag on top.
    let paper = path("paper.map");
    bfm(&[
        "match", a_s, b_s, "--preset", "paper", "--k", "40", "--out", &paper, "--quiet",
    ]);
    let n_b = pair.b.mesh().n_vertices();
    let map = bfm::io::read_map(&paper, bfm::io::IndexBase::Zero, Some(n_b)).unwrap();
    assert_eq!(map.len(), pair.a.mesh().n_vertices());
    let printed = bfm(&["match", "--preset", "paper", "--k", "40", "--print-config"]);
    assert!(printed.contains("recovery = \"balanced\""), "{printed}");
    assert!(
        printed.contains("k = 40") && printed.contains("kind = \"none\""),
        "{printed}"
    );

    // The printed file reproduces the run's map exactly.
    let config = path("paper.toml");
    std::fs::write(&config, &printed).unwrap();
    let again = path("again.map");
    bfm(&[
        "match", a_s, b_s, "--config", &config, "--out", &again, "--quiet",
    ]);
    assert_eq!(
        std::fs::read_to_string(&paper).unwrap(),
        std::fs::read_to_string(&again).unwrap()
    );

    // A misspelt key fails at once, naming the file and the key.
    let bad = path("bad.toml");
    std::fs::write(&bad, "[search]\nkept = 3\n").unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_bfm"))
        .args(["match", a_s, b_s, "--config", &bad, "--out", &path("x.map")])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        stderr.contains("bad.toml") && stderr.contains("kept"),
        "{stderr}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
