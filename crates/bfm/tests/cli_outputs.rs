//! The subcommands' outputs on generated shapes: files of the documented layout.

use std::path::PathBuf;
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

#[test]
fn descriptors_and_match_write_their_files() {
    let dir = scratch("outputs");
    let pair = bfm::shapes::pose_pair(1000, 4).unwrap();
    let (a, b) = (dir.join("a.off"), dir.join("b.ply"));
    bfm::io::write_mesh(&a, pair.a.mesh()).unwrap();
    bfm::io::write_mesh(&b, pair.b.mesh()).unwrap();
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
fn spectrum_of_a_point_cloud_writes_its_eigenvalues() {
    let dir = scratch("cloud-spectrum");
    let cloud = dir.join("sphere.xyz");
    let text: String = bfm::shapes::fibonacci_sphere(1000)
        .iter()
        .map(|p| format!("{} {} {}\n", p.x, p.y, p.z))
        .collect();
    std::fs::write(&cloud, text).unwrap();
    let values = dir.join("values.npy");
    let (c, v) = (cloud.to_str().unwrap(), values.to_str().unwrap());
    let printed = bfm(&[
        "spectrum",
        c,
        "--k",
        "4",
        "--laplacian",
        "robust",
        "--values",
        v,
    ]);
    assert!(printed.contains("1000 points"), "{printed}");
    // The unit sphere: 0, then the l = 1 harmonics at 2.
    let values = bfm::io::read_npy(&values).unwrap();
    assert_eq!((values.rows(), values.cols()), (4, 1));
    let values = values.data();
    assert!(values[0].abs() < 1e-8, "{values:?}");
    assert!(
        values[1..].iter().all(|l| (l - 2.0).abs() < 0.02),
        "{values:?}"
    );

    let out = Command::new(env!("CARGO_BIN_EXE_bfm"))
        .args(["spectrum", c, "--k", "4", "--laplacian", "ancws"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let message = String::from_utf8_lossy(&out.stderr);
    assert!(message.contains("--laplacian robust"), "{message}");
}
