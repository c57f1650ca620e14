//! The type stubs (`python/bfm/_bfm.pyi`) declare every function and class that the
//! extension module registers, under its Python name: a stub that lags behind the module
//! misleads type checkers and editors.

/// The Python name of the Rust function `rust_name` defined in `source`: the `name = ".."`
/// of its `#[pyo3(...)]` attribute, else the Rust name.
fn python_name(source: &str, rust_name: &str) -> String {
    let definition = format!("fn {rust_name}");
    let Some(at) = source
        .find(&format!("{definition}("))
        .or_else(|| source.find(&format!("{definition}<")))
    else {
        panic!("no definition of {rust_name}");
    };
    let attributes = source[..at].rsplit("\n\n").next().unwrap_or_default();
    attributes
        .split("name = \"")
        .nth(1)
        .and_then(|rest| rest.split('"').next())
        .unwrap_or(rust_name)
        .to_string()
}

#[test]
fn the_stubs_declare_every_registered_function_and_class() {
    let sources = [
        ("stages", include_str!("../src/stages.rs")),
        ("matching", include_str!("../src/matching.rs")),
        ("shapes", include_str!("../src/shapes.rs")),
        ("batch", include_str!("../src/batch.rs")),
    ];
    let module = include_str!("../src/lib.rs");
    let stubs = include_str!("../python/bfm/_bfm.pyi");
    let mut declared = 0;
    for line in module.lines().map(str::trim) {
        let (path, stub) = if let Some(rest) = line.split("wrap_pyfunction!(").nth(1) {
            let path = rest.split(',').next().unwrap_or_default();
            let (file, rust_name) = path.split_once("::").expect("a function path mod::name");
            let source = sources
                .iter()
                .find(|(name, _)| *name == file)
                .unwrap_or_else(|| panic!("module {file} is not listed here"))
                .1;
            (path, format!("def {}(", python_name(source, rust_name)))
        } else if let Some(rest) = line.split("add_class::<").nth(1) {
            let path = rest.split('>').next().unwrap_or_default();
            let class = path.rsplit("::").next().unwrap_or(path);
            (path, format!("class {class}"))
        } else {
            continue;
        };
        assert!(
            stubs.lines().any(|l| l.starts_with(&stub)),
            "_bfm.pyi lacks a top-level `{stub}` (registered as {path})"
        );
        declared += 1;
    }
    assert!(
        declared >= 15,
        "only {declared} registrations found in src/lib.rs"
    );
}
