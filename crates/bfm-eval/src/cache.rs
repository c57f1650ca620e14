//! On-disk cache of geodesic rows, one file per target shape, with the current shape kept in
//! memory.

use std::fmt;
use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::dataset::Shape;
use crate::error::EvalError;
use crate::rows::{mesh_key, GeodesicRows};

/// Where the rows handed out by [`GeodesicCache::rows`] came from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum CacheSource {
    /// Already in memory.
    Memory,
    /// Read from the cache file.
    Disk,
    /// Computed, no cache file existed.
    Computed,
    /// Computed because the cache file was stale, damaged or of an earlier format (the
    /// reason).
    Recomputed(String),
}

impl fmt::Display for CacheSource {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CacheSource::Memory => f.write_str("memory"),
            CacheSource::Disk => f.write_str("disk"),
            CacheSource::Computed => f.write_str("computed"),
            CacheSource::Recomputed(why) => write!(f, "recomputed ({why})"),
        }
    }
}

/// One request to the cache: the shape, where its rows came from, and the seconds it took
/// (computing includes writing the file).
#[derive(Debug, Clone, PartialEq)]
pub struct CacheEvent {
    /// The shape.
    pub shape: String,
    /// Where its rows came from.
    pub source: CacheSource,
    /// Wall-clock seconds of the request.
    pub seconds: f64,
    /// Number of rows (distinct ground-truth vertices).
    pub rows: usize,
}

/// Geodesic rows of target shapes from every vertex of their ground truth (direct and
/// symmetric), stored as `DIR/NAME.geodesic.bin` and checked on load against the file's
/// own checksum, the mesh checksum, the source vertices and the solver options, and for
/// distances no solver writes (NaN, negative, not zero at the source, infinite on the
/// source's component or finite off it): stale or damaged files are recomputed
/// ([`CacheSource::Recomputed`] with the reason).
///
/// The rows of the last shape asked for stay in memory; asking for it again is free,
/// asking for another shape reads its file (or computes and writes it).
pub struct GeodesicCache {
    dir: PathBuf,
    current: Option<GeodesicRows>,
    events: Vec<CacheEvent>,
    listener: Option<Listener>,
}

/// What [`GeodesicCache::on_event`] calls.
type Listener = Box<dyn FnMut(&CacheEvent)>;

impl fmt::Debug for GeodesicCache {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("GeodesicCache")
            .field("dir", &self.dir)
            .field("current", &self.current.as_ref().map(GeodesicRows::shape))
            .field("events", &self.events)
            .field("listener", &self.listener.is_some())
            .finish()
    }
}

impl GeodesicCache {
    /// The default folder of a dataset's cache: `$XDG_CACHE_HOME/bfm/geodesics/DATASET`,
    /// else `~/.cache/bfm/geodesics/DATASET` (the system's temporary folder without a home).
    pub fn default_dir(dataset: &str) -> PathBuf {
        let home = std::env::var_os("XDG_CACHE_HOME")
            .map(PathBuf::from)
            .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cache")))
            .unwrap_or_else(std::env::temp_dir);
        home.join("bfm").join("geodesics").join(dataset)
    }

    /// A cache in `dir` (created if missing).
    pub fn new(dir: impl AsRef<Path>) -> Result<Self, EvalError> {
        let dir = dir.as_ref().to_path_buf();
        std::fs::create_dir_all(&dir).map_err(|e| EvalError::file(&dir, e))?;
        Ok(Self {
            dir,
            current: None,
            events: Vec::new(),
            listener: None,
        })
    }

    /// Calls `listener` with every request as it completes (for example to warn about a
    /// recomputed file while an evaluation runs); replaces any earlier listener.
    pub fn on_event(&mut self, listener: impl FnMut(&CacheEvent) + 'static) {
        self.listener = Some(Box::new(listener));
    }

    /// The cache folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The cache file of shape `name`.
    pub fn path_for(&self, name: &str) -> PathBuf {
        self.dir.join(format!("{name}.geodesic.bin"))
    }

    /// Every request so far, in order.
    pub fn events(&self) -> &[CacheEvent] {
        &self.events
    }

    /// The rows of `shape` from its ground-truth vertices: from memory, from its cache
    /// file, or computed (in parallel) and written to the cache file.
    pub fn rows(&mut self, shape: &Shape) -> Result<&GeodesicRows, EvalError> {
        let start = Instant::now();
        let key = mesh_key(&shape.mesh);
        let sources = shape.ground_truth_vertices();
        let fits = |rows: &GeodesicRows| -> Result<(), String> {
            if rows.n_vertices() != shape.mesh.n_vertices() {
                return Err(format!(
                    "{} vertices, the mesh has {}",
                    rows.n_vertices(),
                    shape.mesh.n_vertices()
                ));
            }
            if rows.mesh_key() != key {
                return Err("computed on a different mesh (checksum differs)".into());
            }
            if rows.sources() != sources.as_slice() {
                return Err("computed from other ground-truth vertices".into());
            }
            Ok(())
        };
        let in_memory = self
            .current
            .as_ref()
            .is_some_and(|r| r.shape() == shape.name && fits(r).is_ok());
        let source = if in_memory {
            CacheSource::Memory
        } else {
            self.current = None;
            let path = self.path_for(&shape.name);
            let loaded = if path.is_file() {
                Some(GeodesicRows::read(&path, &shape.name)?.and_then(|r| {
                    fits(&r)?;
                    r.check_reach(&shape.mesh)?;
                    Ok(r)
                }))
            } else {
                None
            };
            let (rows, source) = match loaded {
                Some(Ok(rows)) => (rows, CacheSource::Disk),
                Some(Err(reason)) => (
                    Self::compute(shape, &sources, &path)?,
                    CacheSource::Recomputed(reason),
                ),
                None => (
                    Self::compute(shape, &sources, &path)?,
                    CacheSource::Computed,
                ),
            };
            self.current = Some(rows);
            source
        };
        let rows = self.current.as_ref().map_or(0, |r| r.sources().len());
        let event = CacheEvent {
            shape: shape.name.clone(),
            source,
            seconds: start.elapsed().as_secs_f64(),
            rows,
        };
        if let Some(listener) = self.listener.as_mut() {
            listener(&event);
        }
        self.events.push(event);
        self.current
            .as_ref()
            .ok_or_else(|| EvalError::Empty("no rows in memory".into()))
    }

    fn compute(shape: &Shape, sources: &[u32], path: &Path) -> Result<GeodesicRows, EvalError> {
        let rows = GeodesicRows::compute(&shape.name, &shape.mesh, sources)?;
        rows.write(path)?;
        Ok(rows)
    }
}
