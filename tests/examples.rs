//! The examples of the extension points run on the built-in figure pair and print the
//! error of the map they build against the built-in ground truth.

use std::path::PathBuf;
use std::process::Command;

/// The example binary `name`, which `cargo test` builds beside the test binaries.
fn example(name: &str) -> PathBuf {
    let exe = std::env::current_exe().expect("the test binary's path");
    let profile_dir = exe
        .parent()
        .and_then(|deps| deps.parent())
        .expect("target/PROFILE/deps");
    let path = profile_dir.join("examples").join(name);
    assert!(
        path.is_file(),
        "{} not built (cargo test builds the examples)",
        path.display()
    );
    path
}

/// Runs `name` with `args`; returns its standard output.
fn run(name: &str, args: &[&str]) -> String {
    let output = Command::new(example(name)).args(args).output().unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout).into_owned();
    assert!(
        output.status.success(),
        "{name} failed:\n{stdout}\n{}",
        String::from_utf8_lossy(&output.stderr)
    );
    stdout
}

/// The number after `label` on the line that starts with `line`.
fn value(stdout: &str, line: &str, label: &str) -> f64 {
    let text = stdout
        .lines()
        .find(|l| l.starts_with(line))
        .unwrap_or_else(|| panic!("no line `{line}` in\n{stdout}"));
    let after = &text[text.find(label).expect(label) + label.len()..];
    after.split_whitespace().next().unwrap().parse().unwrap()
}

/// Runs the example `name` on the 1000-vertex figure pair and checks that each of `lines`
/// reports a final error below 0.1.
fn assert_final_errors_below_a_tenth(name: &str, lines: &[&str]) {
    let stdout = run(name, &["1000"]);
    for line in lines {
        let error = value(&stdout, line, "final");
        assert!(
            error.is_finite() && error < 0.1,
            "{line}: {error}\n{stdout}"
        );
    }
}

#[test]
fn custom_recovery_matches_the_figure_pair_with_its_own_recovery() {
    assert_final_errors_below_a_tenth(
        "custom_recovery",
        &["nearest neighbour (default)", "csls (this example)"],
    );
}

#[test]
fn precomputed_basis_matches_the_figure_pair_with_eigenpairs_read_from_npy() {
    assert_final_errors_below_a_tenth(
        "precomputed_basis",
        &["the pipeline's own basis", "basis read from .npy"],
    );
}

#[test]
fn custom_descriptor_matches_the_figure_pair_with_its_own_constraints() {
    assert_final_errors_below_a_tenth(
        "custom_descriptor",
        &["default families", "default + curvature", "curvature alone"],
    );
    let stdout = run("custom_descriptor", &["1000"]);
    let alone = stdout
        .lines()
        .find(|l| l.starts_with("curvature alone"))
        .unwrap();
    assert!(
        alone.ends_with("constraints: curvature 4"),
        "the user family is the only one: {alone}"
    );
}
