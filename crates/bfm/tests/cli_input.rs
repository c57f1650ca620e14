//! Meshes at extreme scales and broken meshes on the command line: a reason instead of a
//! panic or NaN, and `bfm match` reports what it repaired.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use bfm::mesh::{Point3, TriMesh};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("bfm-cli-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs `bfm ARGS`; asserts that it did not panic.
fn run(args: &[&str]) -> Output {
    let out = Command::new(env!("CARGO_BIN_EXE_bfm"))
        .args(args)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{args:?} panicked: {stderr}");
    out
}

/// Asserts that `bfm ARGS` fails with `needle` (and the file `path`) on stderr.
fn fails_with(args: &[&str], path: &Path, needle: &str) {
    let out = run(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{args:?} succeeded");
    for expected in [needle, path.to_str().unwrap()] {
        assert!(
            stderr.contains(expected),
            "{args:?}: {expected:?} not in {stderr}"
        );
    }
}

fn written(dir: &Path, name: &str, mesh: &TriMesh) -> PathBuf {
    let path = dir.join(name);
    bfm::io::write_mesh(&path, mesh).unwrap();
    path
}

#[test]
fn huge_meshes_are_refused_with_the_reason_and_reported_by_info() {
    let dir = scratch("scale");
    let huge = written(
        &dir,
        "huge.off",
        &bfm::shapes::icosphere(2).scaled(1e160).unwrap(),
    );
    let h = huge.to_str().unwrap();
    let out = run(&["info", h]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success());
    assert!(stdout.contains("edges up to"), "{stdout}");
    assert!(!stdout.contains("NaN"), "{stdout}");
    fails_with(&["spectrum", h, "--k", "5"], &huge, "rescale the mesh");
    let out_file = dir.join("d.txt");
    let o = out_file.to_str().unwrap();
    let out = run(&["geodesic", h, "--source", "0", "--out", o]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("rescale the mesh"));
}

#[test]
fn unreferenced_vertices_are_named_by_spectrum_and_repaired_by_match() {
    let dir = scratch("repair");
    let sphere = bfm::shapes::icosphere(3);
    let mut vertices = sphere.vertices().to_vec();
    vertices.push(Point3::new(0.0, 0.0, 1.2));
    let stray = TriMesh::new(vertices, sphere.faces().to_vec()).unwrap();
    let a = written(&dir, "stray.off", &stray);
    let b = written(&dir, "sphere.off", &sphere);
    let (a_s, b_s) = (a.to_str().unwrap(), b.to_str().unwrap());
    fails_with(&["spectrum", a_s, "--k", "5"], &a, "used by no face");

    let map = dir.join("stray_sphere.map");
    let m = map.to_str().unwrap();
    let small = ["--k", "30", "--k-fmap", "10"];
    let out = run(&[&["match", a_s, b_s, "--out", m][..], &small].concat());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let line = format!(
        "A ({a_s}): dropped 1 unreferenced vertex; they map to their nearest matched vertex"
    );
    assert!(stderr.contains(&line), "{stderr}");
    assert!(!stderr.contains("B ("), "{stderr}");
    let lines = std::fs::read_to_string(&map).unwrap().lines().count();
    assert_eq!(lines, stray.n_vertices());
    // --quiet keeps the repair lines off stderr.
    let out = run(&[&["match", a_s, b_s, "--out", m, "--quiet"][..], &small].concat());
    assert!(out.status.success());
    assert!(!String::from_utf8_lossy(&out.stderr).contains("dropped"));
}
