//! Folders of external maps: `DIR/A_B.map`, or a maps folder with one subfolder per method.

use std::path::{Path, PathBuf};

use bfm_io::IndexBase;
use bfm_mesh::PointMap;

use crate::dataset::Pair;
use crate::error::EvalError;

/// The maps of one method: files `DIR/A_B.map`, one line per vertex of `A`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MapFolder {
    /// The method's name (the folder's name when discovered).
    pub method: String,
    /// The folder holding the `.map` files.
    pub dir: PathBuf,
}

impl MapFolder {
    /// The maps of `method` in `dir`.
    pub fn new(method: impl Into<String>, dir: impl Into<PathBuf>) -> Self {
        Self {
            method: method.into(),
            dir: dir.into(),
        }
    }

    /// The map file of `pair`.
    pub fn path(&self, pair: &Pair) -> PathBuf {
        self.dir.join(pair.map_file_name())
    }

    /// Reads the map of `pair`, counted from `base`, checked against `n_target` target
    /// vertices. A missing file is [`EvalError::MissingMap`].
    pub fn read(
        &self,
        pair: &Pair,
        base: IndexBase,
        n_target: usize,
    ) -> Result<PointMap, EvalError> {
        let path = self.path(pair);
        if !path.is_file() {
            return Err(EvalError::MissingMap {
                pair_a: pair.a.clone(),
                pair_b: pair.b.clone(),
                path,
            });
        }
        Ok(bfm_io::read_map(&path, base, Some(n_target))?)
    }
}

/// The map folders under `dir`: `dir` itself if it holds `.map` files (method named after
/// the folder), otherwise each subfolder that holds `.map` files (sorted by name).
pub fn discover_map_folders(dir: impl AsRef<Path>) -> Result<Vec<MapFolder>, EvalError> {
    let dir = dir.as_ref();
    let name_of = |p: &Path| {
        p.file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "maps".into())
    };
    if has_map_files(dir)? {
        return Ok(vec![MapFolder::new(name_of(dir), dir)]);
    }
    let mut subdirs = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(|e| EvalError::file(dir, e))? {
        let path = entry.map_err(|e| EvalError::file(dir, e))?.path();
        if path.is_dir() && has_map_files(&path)? {
            subdirs.push(path);
        }
    }
    subdirs.sort();
    if subdirs.is_empty() {
        return Err(EvalError::NoMaps {
            path: dir.to_path_buf(),
        });
    }
    Ok(subdirs
        .into_iter()
        .map(|p| MapFolder::new(name_of(&p), p))
        .collect())
}

fn has_map_files(dir: &Path) -> Result<bool, EvalError> {
    for entry in std::fs::read_dir(dir).map_err(|e| EvalError::file(dir, e))? {
        let path = entry.map_err(|e| EvalError::file(dir, e))?.path();
        if path.is_file() && path.extension().is_some_and(|x| x == "map") {
            return Ok(true);
        }
    }
    Ok(false)
}
