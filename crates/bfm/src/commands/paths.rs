//! Checks of the input and output paths, done before any computation: every input exists,
//! every output can be written and overwrites no input.
//!
//! An output file's folder must exist already (it is not created: a mistyped folder
//! should not silently appear); output folders (`bfm eval --out`, `bfm demo --out`) are
//! created with their parents.

use std::ffi::OsString;
use std::path::{Path, PathBuf};

use crate::error::CliError;

/// Fails unless `path` is an existing file; `what` says what the file is for (e.g.
/// `mesh A`, `--landmarks`).
pub fn require_file(path: &Path, what: &str) -> Result<(), CliError> {
    if path.is_file() {
        return Ok(());
    }
    let problem = if path.is_dir() {
        "is a folder, not a file"
    } else {
        "does not exist"
    };
    Err(CliError::Invalid(format!(
        "{what} {}: {problem}",
        path.display()
    )))
}

/// Checks that the file output `out` (given with `flag`) can be written before any work
/// is done: its folder exists and accepts new files, it is not a folder itself, and it is
/// none of `inputs`.
pub fn check_output_file(out: &Path, flag: &str, inputs: &[&Path]) -> Result<(), CliError> {
    let invalid = |problem: String| {
        Err(CliError::Invalid(format!(
            "{flag} {}: {problem}",
            out.display()
        )))
    };
    if out.is_dir() {
        return invalid("is a folder; give a file name".into());
    }
    for input in inputs {
        if same_file(out, input) {
            return invalid(format!(
                "is the input {}; writing it would overwrite that file",
                input.display()
            ));
        }
    }
    let folder = folder_of(out);
    if !folder.is_dir() {
        return invalid(format!(
            "the folder {} does not exist (create it first)",
            folder.display()
        ));
    }
    check_writable(&folder).or_else(invalid)
}

/// Creates the output folder `dir` (given with `flag`) and its parents, and checks that it
/// accepts new files.
pub fn create_output_dir(dir: &Path, flag: &str) -> Result<(), CliError> {
    let invalid = |problem: String| {
        Err(CliError::Invalid(format!(
            "{flag} {}: {problem}",
            dir.display()
        )))
    };
    if dir.exists() && !dir.is_dir() {
        return invalid("is a file, not a folder".into());
    }
    if let Err(e) = std::fs::create_dir_all(dir) {
        return invalid(format!("cannot create the folder: {e}"));
    }
    check_writable(dir).or_else(invalid)
}

/// The folder `path` lies in (`.` for a bare file name).
fn folder_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// Whether `folder` accepts new files: creates and removes a probe file in it.
fn check_writable(folder: &Path) -> Result<(), String> {
    let probe = folder.join(format!(".bfm-write-check-{}", std::process::id()));
    match std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&probe)
    {
        Ok(file) => {
            drop(file);
            let _ = std::fs::remove_file(&probe);
            Ok(())
        }
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => Ok(()),
        Err(e) => Err(format!("cannot write in {}: {e}", folder.display())),
    }
}

/// Whether `a` and `b` name the same existing file (through links and relative paths).
fn same_file(a: &Path, b: &Path) -> bool {
    match (std::fs::canonicalize(a), std::fs::canonicalize(b)) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    }
}

/// The default map file of `bfm match A B`: `STEM(A)_STEM(B).map` in the current folder,
/// built from the file names as the operating system gives them (a name that is not
/// UTF-8 stays as it is).
pub fn default_map_name(a: &Path, b: &Path) -> PathBuf {
    let stem = |path: &Path| {
        path.file_stem()
            .map_or_else(|| OsString::from("shape"), |s| s.to_os_string())
    };
    let mut name = stem(a);
    name.push("_");
    name.push(stem(b));
    name.push(".map");
    PathBuf::from(name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_names_come_from_the_stems() {
        assert_eq!(
            default_map_name(Path::new("x/cat0.off"), Path::new("cat1.ply")),
            PathBuf::from("cat0_cat1.map")
        );
        assert_eq!(
            default_map_name(Path::new("/"), Path::new("b.obj")),
            PathBuf::from("shape_b.map")
        );
    }

    #[cfg(unix)]
    #[test]
    fn a_name_that_is_not_utf8_is_kept_byte_for_byte() {
        use std::os::unix::ffi::{OsStrExt, OsStringExt};
        let a = PathBuf::from(OsString::from_vec(b"caf\xe9.off".to_vec()));
        let name = default_map_name(&a, Path::new("b.off"));
        assert_eq!(name.as_os_str().as_bytes(), b"caf\xe9_b.map");
    }

    #[test]
    fn bare_file_names_lie_in_the_current_folder() {
        assert_eq!(folder_of(Path::new("a.map")), PathBuf::from("."));
        assert_eq!(folder_of(Path::new("d/a.map")), PathBuf::from("d"));
    }
}
