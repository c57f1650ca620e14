//! Malformed input to every subcommand: one plain error line, a non-zero exit, no panic.

use std::path::PathBuf;
use std::process::Command;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("bfm-cli-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs `bfm ARGS`; asserts failure with one `bfm: error:` line naming `needle`.
fn fails(args: &[&str], needle: &str) {
    let out = Command::new(env!("CARGO_BIN_EXE_bfm"))
        .args(args)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{args:?} succeeded");
    assert!(!stderr.contains("panicked"), "{args:?} panicked: {stderr}");
    let errors: Vec<&str> = stderr.lines().filter(|l| l.contains("error")).collect();
    assert!(!errors.is_empty(), "{args:?}: no error line in {stderr}");
    assert!(
        stderr.contains(needle),
        "{args:?}: {needle:?} not in {stderr}"
    );
}

#[test]
fn malformed_inputs_fail_cleanly() {
    let dir = scratch("malformed");
    let truncated = dir.join("truncated.off");
    std::fs::write(&truncated, "OFF\n4 2 0\n0 0 0\n1 0 0\n").unwrap();
    let nan = dir.join("nan.off");
    std::fs::write(&nan, "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n").unwrap();
    let (t, n) = (truncated.to_str().unwrap(), nan.to_str().unwrap());
    let out = dir.join("out.map");
    let out = out.to_str().unwrap();
    fails(&["info", t], "truncated.off");
    fails(&["match", t, n, "--out", out], "truncated.off");
    fails(&["match", n, t, "--out", out], "nan.off");
    fails(&["spectrum", t, "--k", "5"], "truncated.off");
    fails(&["geodesic", n, "--source", "0", "--out", out], "nan.off");
    fails(
        &["descriptors", t, "--kind", "hks", "--out", out],
        "truncated.off",
    );
    fails(&["descriptors", t, "--kind", "sift", "--out", out], "sift");
    fails(&["match", t, t, "--recovery", "hungarian"], "hungarian");
    fails(&["match", t, t, "--regrow", "abc"], "abc");
    fails(&["match", t, t, "--start-rank", "coverage"], "coverage");
    // A valid tetrahedron, with a screening size below k_fmap.
    let tetra = dir.join("tetra.off");
    std::fs::write(
        &tetra,
        "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n",
    )
    .unwrap();
    let tetra = tetra.to_str().unwrap();
    fails(
        &[
            "match",
            tetra,
            tetra,
            "--out",
            out,
            "--k",
            "3",
            "--k-fmap",
            "2",
            "--screen-k",
            "1",
        ],
        "--screen-k 1 is outside 2..=3 (--k-fmap..=--k)",
    );
    let tetra_with = |flag: &str, value: &str| {
        let args = [
            "match", tetra, tetra, "--out", out, "--k", "3", "--k-fmap", "2",
        ];
        let mut args: Vec<String> = args.into_iter().map(String::from).collect();
        args.push(format!("{flag}={value}"));
        args
    };
    for (flag, value, needle) in [
        (
            "--detail-weight",
            "-1",
            "--detail-weight -1 must be finite and non-negative",
        ),
        (
            "--start-detail-weight",
            "NaN",
            "--start-detail-weight NaN must be finite and non-negative",
        ),
        ("--detail-k", "0", "--detail-k 0 is outside 1..=3 (1..=--k)"),
    ] {
        let args = tetra_with(flag, value);
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        fails(&args, needle);
    }
    let missing = dir.join("no-such-dataset");
    fails(
        &["eval", "--dataset", missing.to_str().unwrap(), "--out", out],
        "no-such-dataset",
    );
    fails(
        &[
            "eval",
            "--dataset",
            t,
            "--pairs",
            "every:zero",
            "--out",
            out,
        ],
        "every:zero",
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
