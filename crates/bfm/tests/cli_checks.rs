//! Options, inputs and outputs checked before any work, messages in the words of the
//! command line, and the evaluation's geodesic cache: each case runs the binary and
//! asserts its exit code and message.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use bfm::mesh::PointMap;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("bfm-checks-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_bfm"))
        .args(args)
        .output()
        .unwrap()
}

/// Runs `bfm ARGS`: asserts a failure whose error line contains `needle` and shows that no
/// work started (no match header, no stage line); returns the error line.
fn fails_at_once(args: &[&str], needle: &str) -> String {
    let out = run(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{args:?}: {stderr}");
    assert!(!stderr.contains("panicked"), "{args:?} panicked: {stderr}");
    let line = stderr
        .lines()
        .find(|l| l.starts_with("bfm: error: "))
        .unwrap_or_else(|| panic!("{args:?}: no error line in {stderr}"));
    assert!(
        line.contains(needle),
        "{args:?}: {needle:?} not in {line:?}"
    );
    for started in ["bfm match:", "spectra", "bfm eval:"] {
        assert!(
            !stderr.contains(started),
            "{args:?} started working: {stderr}"
        );
    }
    line.to_string()
}

/// `base` followed by `extra`.
fn concat<'a>(base: &[&'a str], extra: &[&'a str]) -> Vec<&'a str> {
    base.iter().chain(extra).copied().collect()
}

/// The pose pair of about `n` vertices written as `a.off`, `b.off` in `dir`.
fn pose_files(dir: &Path, n: usize) -> (PathBuf, PathBuf, bfm::shapes::PosePair) {
    let pair = bfm::shapes::pose_pair(n, 4).unwrap();
    let (a, b) = (dir.join("a.off"), dir.join("b.off"));
    bfm::io::write_mesh(&a, pair.a.mesh()).unwrap();
    bfm::io::write_mesh(&b, pair.b.mesh()).unwrap();
    (a, b, pair)
}

#[test]
fn match_checks_its_options_and_paths_before_the_spectra() {
    let dir = scratch("match");
    let (a, b, _) = pose_files(&dir, 1000);
    let (a, b) = (a.to_str().unwrap(), b.to_str().unwrap());
    let out = dir.join("a_b.map");
    let out = out.to_str().unwrap();
    let base = ["match", a, b, "--out", out];
    let with = |extra: &[&'static str]| concat(&base, extra);
    // --k above the start search's samples: fitted maps need as many samples.
    let line = fails_at_once(
        &with(&["--k", "501"]),
        "--start-samples 500 is too few for --k 501",
    );
    assert!(line.contains("--sign-functions 0"), "{line}");
    let line = fails_at_once(
        &with(&[
            "--k",
            "600",
            "--start-samples",
            "600",
            "--refine-samples",
            "550",
        ]),
        "--refine-samples 550 is too few for --k 600",
    );
    assert!(!line.contains('`'), "{line}");
    fails_at_once(
        &with(&["--k", "2"]),
        "--k 2 is too small: the functional map needs --k-fmap 30 ≤ --k",
    );
    fails_at_once(&with(&["--k", "5000"]), "--k 5000 is too large");
    fails_at_once(
        &with(&["--w-descr", "NaN"]),
        "--w-descr NaN must be finite and non-negative",
    );
    fails_at_once(&with(&["--descriptors", ""]), "--descriptors is empty");
    fails_at_once(
        &with(&["--widen-below", "2"]),
        "--widen-below 2 must lie in [0, 1]",
    );
    fails_at_once(
        &with(&["--screen-k", "10"]),
        "--screen-k 10 is outside 30..=100 (--k-fmap..=--k)",
    );
    fails_at_once(
        &with(&["--detail-k", "0"]),
        "--detail-k 0 is outside 1..=100",
    );

    // Outputs: a missing folder, a folder, an input mesh.
    let missing = dir.join("no-such-folder").join("x.map");
    let line = fails_at_once(
        &["match", a, b, "--out", missing.to_str().unwrap()],
        "does not exist (create it first)",
    );
    assert!(line.contains("no-such-folder"), "{line}");
    fails_at_once(
        &["match", a, b, "--out", dir.to_str().unwrap()],
        "is a folder; give a file name",
    );
    let before = std::fs::read(a).unwrap();
    let line = fails_at_once(&["match", a, b, "--out", a], "would overwrite that file");
    assert!(
        line.starts_with(&format!("bfm: error: --out {a}: is the input")),
        "{line}"
    );
    assert_eq!(std::fs::read(a).unwrap(), before);

    // Inputs: a missing mesh, a missing landmark file.
    let nowhere = dir.join("nowhere.off");
    fails_at_once(
        &["match", a, nowhere.to_str().unwrap(), "--out", out],
        "mesh B",
    );
    fails_at_once(
        &with(&["--landmarks", "nowhere.txt"]),
        "--landmarks nowhere.txt: does not exist",
    );
    assert!(!Path::new(out).exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn mesh_errors_name_the_file_in_every_command() {
    let dir = scratch("mesh-errors");
    // A tetrahedron and a fifth vertex on no face: the mass matrix is singular there
    // (`match` repairs its input instead: tests/cli_input.rs).
    let lone = dir.join("lone.off");
    std::fs::write(
        &lone,
        "OFF\n5 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n5 5 5\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n",
    )
    .unwrap();
    let l = lone.to_str().unwrap();
    let out = dir.join("out.npy");
    let out = out.to_str().unwrap();
    for args in [
        vec!["spectrum", l, "--k", "3"],
        vec!["descriptors", l, "--kind", "hks", "--k", "3", "--out", out],
    ] {
        let out = run(&args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {stderr}");
        assert!(
            stderr.contains(&format!("bfm: error: {l}: ")) && stderr.contains("Laplace–Beltrami"),
            "{args:?}: {stderr}"
        );
    }
    fails_at_once(
        &["spectrum", l, "--k", "5"],
        &format!("--k 5 is too large: {l} has 5 vertices"),
    );
    fails_at_once(&["info", "nowhere.off"], "mesh nowhere.off: does not exist");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn geodesic_checks_its_numbers_and_writes_short_distances() {
    let dir = scratch("geodesic");
    let (a, _, pair) = pose_files(&dir, 1000);
    let a = a.to_str().unwrap();
    let out = dir.join("d.txt");
    let o = out.to_str().unwrap();
    for value in ["NaN", "-1", "0"] {
        fails_at_once(
            &[
                "geodesic",
                a,
                "--all",
                "--out",
                o,
                &format!("--max-memory-gib={value}"),
            ],
            &format!("--max-memory-gib {value} must be a positive number of GiB"),
        );
    }
    let n = pair.a.mesh().n_vertices();
    fails_at_once(
        &["geodesic", a, "--source", &n.to_string(), "--out", o],
        &format!("--source {n} is not a vertex of {a} ({n} vertices, numbered from 0)"),
    );
    let done = run(&["geodesic", a, "--source", "3", "--out", o]);
    assert!(
        done.status.success(),
        "{}",
        String::from_utf8_lossy(&done.stderr)
    );
    let text = std::fs::read_to_string(&out).unwrap();
    assert_eq!(text.lines().count(), n);
    for line in text.lines() {
        let d: f64 = line.parse().unwrap();
        assert!(d >= 0.0 && line.len() <= 25, "{line}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A dataset folder of the pose pair `a → b` (every 4th vertex of A a template point) with
/// a maps folder holding the ground-truth map and a map shifted by one vertex.
fn write_dataset(dir: &Path) -> (PathBuf, PathBuf) {
    let data = dir.join("data");
    let corres = data.join("vtx_5k").join("corres");
    std::fs::create_dir_all(&corres).unwrap();
    let pair = bfm::shapes::pose_pair(1000, 2).unwrap();
    for (name, mesh) in [("a", pair.a.mesh()), ("b", pair.b.mesh())] {
        bfm::io::write_mesh(data.join("vtx_5k").join(format!("{name}.off")), mesh).unwrap();
    }
    let (n_a, n_b) = (pair.a.mesh().n_vertices(), pair.b.mesh().n_vertices());
    let template = PointMap::from_indices((0..n_a).step_by(4), n_a).unwrap();
    let images = PointMap::from_indices(template.iter().map(|v| pair.a_to_b.target(v)), n_b);
    let images = images.unwrap();
    bfm::io::write_vts(corres.join("a.vts"), &template).unwrap();
    bfm::io::write_vts(corres.join("b.vts"), &images).unwrap();
    std::fs::write(data.join("test_pairs.txt"), "a\tb\n").unwrap();
    let maps = dir.join("maps").join("shifted");
    std::fs::create_dir_all(&maps).unwrap();
    let shifted = PointMap::from_indices(pair.a_to_b.iter().map(|v| (v + 1) % n_b), n_b);
    bfm::io::write_map(maps.join("a_b.map"), &shifted.unwrap()).unwrap();
    (data, dir.join("maps"))
}

#[test]
fn eval_checks_first_and_recomputes_a_damaged_cache_with_a_warning() {
    let dir = scratch("eval");
    let (data, maps) = write_dataset(&dir);
    let cache = dir.join("cache");
    let out = dir.join("out");
    let (d, m, c, o) = (
        data.to_str().unwrap(),
        maps.to_str().unwrap(),
        cache.to_str().unwrap(),
        out.to_str().unwrap(),
    );
    let eval = || {
        run(&[
            "eval",
            "--dataset",
            d,
            "--maps",
            m,
            "--cache",
            c,
            "--out",
            o,
        ])
    };
    for limit in ["NaN", "-1", "inf"] {
        let flag = format!("--max-mean-error={limit}");
        let args = ["eval", "--dataset", d, "--maps", m, "--out", o, &flag];
        fails_at_once(
            &args,
            &format!("--max-mean-error {limit} must be a finite non-negative"),
        );
    }

    let first = eval();
    assert!(
        first.status.success(),
        "{}",
        String::from_utf8_lossy(&first.stderr)
    );
    let file = cache.join("b.geodesic.bin");
    let mut bytes = std::fs::read(&file).unwrap();
    let middle = (bytes.len() / 2) & !3;
    bytes[middle..middle + 4].copy_from_slice(&6.7e33f32.to_le_bytes());
    std::fs::write(&file, &bytes).unwrap();
    let again = eval();
    let stderr = String::from_utf8_lossy(&again.stderr);
    assert!(again.status.success(), "{stderr}");
    assert!(
        stderr.contains("warning: geodesic cache") && stderr.contains("checksum mismatch"),
        "{stderr}"
    );
    assert_eq!(again.stdout, first.stdout, "the scores changed");
    // The file was rewritten: a third run reads it without a warning.
    let third = eval();
    assert!(!String::from_utf8_lossy(&third.stderr).contains("warning"));

    // A missing map is found before any distance is computed.
    std::fs::remove_dir_all(&cache).unwrap();
    std::fs::create_dir_all(maps.join("other")).unwrap();
    std::fs::write(maps.join("other").join("b_a.map"), "0\n").unwrap();
    let out = eval();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("missing map for pair a → b"), "{stderr}");
    assert!(!cache.join("b.geodesic.bin").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn sharded_evaluations_merge_into_the_unsharded_reports() {
    let dir = scratch("shards");
    let (data, maps) = write_dataset(&dir);
    // Three pairs, each with a map in the folder.
    std::fs::write(data.join("test_pairs.txt"), "a\tb\nb\ta\na\ta\n").unwrap();
    let (mesh_a, mesh_b) = (
        bfm::io::read_mesh(data.join("vtx_5k").join("a.off")).unwrap(),
        bfm::io::read_mesh(data.join("vtx_5k").join("b.off")).unwrap(),
    );
    let (n_a, n_b) = (mesh_a.n_vertices(), mesh_b.n_vertices());
    let folder = maps.join("shifted");
    let b_to_a = PointMap::from_indices((0..n_b).map(|v| (v * 7) % n_a), n_a).unwrap();
    bfm::io::write_map(folder.join("b_a.map"), &b_to_a).unwrap();
    bfm::io::write_map(folder.join("a_a.map"), &PointMap::identity(n_a)).unwrap();
    let (d, m, c) = (
        data.to_str().unwrap(),
        maps.to_str().unwrap(),
        dir.join("cache"),
    );
    let c = c.to_str().unwrap();
    let eval = |out: &Path, extra: &[&str]| {
        let o = out.to_str().unwrap();
        let mut args = vec![
            "eval",
            "--dataset",
            d,
            "--maps",
            m,
            "--cache",
            c,
            "--out",
            o,
        ];
        args.extend_from_slice(extra);
        let result = run(&args);
        assert!(
            result.status.success(),
            "{extra:?}: {}",
            String::from_utf8_lossy(&result.stderr)
        );
        result.stdout
    };
    let full = dir.join("full");
    let full_summary = eval(&full, &[]);
    let slices: Vec<PathBuf> = (0..2).map(|i| dir.join(format!("slice{i}"))).collect();
    for (i, slice) in slices.iter().enumerate() {
        eval(slice, &["--shard", &format!("{i}/2")]);
        assert!(slice.join("shard.json").exists());
    }
    let merged = dir.join("merged");
    let (s0, s1, o) = (
        slices[0].to_str().unwrap(),
        slices[1].to_str().unwrap(),
        merged.to_str().unwrap(),
    );
    // Any order of the slices.
    let out = run(&["eval", "--merge", s1, s0, "--out", o]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for file in ["pairs.csv", "pairs.json"] {
        assert_eq!(
            std::fs::read_to_string(merged.join(file)).unwrap(),
            std::fs::read_to_string(full.join(file)).unwrap(),
            "{file}"
        );
    }
    let summary = |stdout: &[u8]| {
        let text = String::from_utf8_lossy(stdout).into_owned();
        let kept: Vec<&str> = text.lines().filter(|l| !l.starts_with("wrote ")).collect();
        kept.join("\n")
    };
    assert_eq!(summary(&out.stdout), summary(&full_summary));
    // A missing slice, a slice given twice, more slices than pairs: refused.
    fails_at_once(&["eval", "--merge", s0, "--out", o], "slice 1/2 is missing");
    fails_at_once(&["eval", "--merge", s0, s0, "--out", o], "given twice");
    let too_many = dir.join("many");
    let args = [
        "eval",
        "--dataset",
        d,
        "--maps",
        m,
        "--out",
        too_many.to_str().unwrap(),
        "--shard",
        "0/4",
    ];
    fails_at_once(&args, "cannot fill 4 slices");
    let bad = run(&[
        "eval",
        "--dataset",
        d,
        "--maps",
        m,
        "--out",
        o,
        "--shard",
        "2/2",
    ]);
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("is not I/N"));
    std::fs::remove_dir_all(&dir).unwrap();
}
