//! Finds the system OpenBLAS with pkg-config and links it; falls back to `-lopenblas` on the
//! default search path (where pkg-config or its `.pc` file is missing), so a missing library
//! shows as a link error naming `openblas`.

fn main() {
    println!("cargo:rerun-if-env-changed=PKG_CONFIG_PATH");
    if std::env::var_os("DOCS_RS").is_some() {
        return;
    }
    match pkg_config::Config::new().probe("openblas") {
        Ok(_) => {}
        Err(e) => {
            println!(
                "cargo:warning=pkg-config found no openblas ({e}); linking -lopenblas from the \
                 default search path (Debian/Ubuntu: apt-get install libopenblas-dev)"
            );
            println!("cargo:rustc-link-lib=dylib=openblas");
        }
    }
}
