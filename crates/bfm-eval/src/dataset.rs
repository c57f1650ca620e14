//! A benchmark folder: its pair list and its shapes with ground truth.
//!
//! Layout (TOSCA_Isometric and FAUST alike): `DIR/test_pairs.txt` (one `A<TAB>B` pair a
//! line), `DIR/vtx_5k/NAME.off`, `DIR/vtx_5k/corres/NAME.vts` and optionally
//! `DIR/vtx_5k/corres/NAME.sym.vts` (1-based on disk, 0-based in memory).

use std::fmt;
use std::path::{Path, PathBuf};

use bfm_mesh::{PointMap, TriMesh};

use crate::error::EvalError;

/// File name of the pair list inside a dataset folder.
pub const PAIRS_FILE: &str = "test_pairs.txt";
/// Folder of the meshes inside a dataset folder.
pub const MESH_DIR: &str = "vtx_5k";
/// Folder of the ground truth inside [`MESH_DIR`].
pub const CORRES_DIR: &str = "corres";

/// An ordered pair of shape names: maps go from `a` to `b`.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Pair {
    /// Source shape.
    pub a: String,
    /// Target shape.
    pub b: String,
}

impl Pair {
    /// The pair `a → b`.
    pub fn new(a: impl Into<String>, b: impl Into<String>) -> Self {
        Self {
            a: a.into(),
            b: b.into(),
        }
    }

    /// The file name of its map, `A_B.map`.
    pub fn map_file_name(&self) -> String {
        format!("{}_{}.map", self.a, self.b)
    }
}

impl fmt::Display for Pair {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} → {}", self.a, self.b)
    }
}

/// A shape of a dataset: its mesh and ground-truth template points.
#[derive(Debug, Clone)]
pub struct Shape {
    /// Name (file stem).
    pub name: String,
    /// The mesh.
    pub mesh: TriMesh,
    /// Template point `i` lands on vertex `vts.target(i)` (0-based): the map from the
    /// template to the mesh.
    pub vts: PointMap,
    /// The same for the left-right mirrored template, when the dataset has it.
    pub sym_vts: Option<PointMap>,
}

impl Shape {
    /// Builds a shape, checking that the ground truths map into the mesh's vertices and
    /// that the symmetric ground truth (if any) lists as many points as the direct one.
    pub fn new(
        name: impl Into<String>,
        mesh: TriMesh,
        vts: PointMap,
        sym_vts: Option<PointMap>,
    ) -> Result<Self, EvalError> {
        let name = name.into();
        let n = mesh.n_vertices();
        let invalid = |problem: String| EvalError::InvalidShape {
            shape: name.clone(),
            problem,
        };
        let lists = std::iter::once(("ground truth", &vts))
            .chain(sym_vts.iter().map(|s| ("symmetric ground truth", s)));
        for (what, list) in lists {
            if list.n_target() != n {
                return Err(invalid(format!(
                    "{what} maps into {} vertices, but the mesh has {n} vertices",
                    list.n_target()
                )));
            }
        }
        if let Some(sym) = &sym_vts {
            if sym.len() != vts.len() {
                return Err(invalid(format!(
                    "symmetric ground truth has {} points, the direct one {}",
                    sym.len(),
                    vts.len()
                )));
            }
        }
        Ok(Self {
            name,
            mesh,
            vts,
            sym_vts,
        })
    }

    /// Every distinct vertex named by the direct or symmetric ground truth, ascending.
    pub fn ground_truth_vertices(&self) -> Vec<u32> {
        let mut v: Vec<u32> = self
            .vts
            .as_slice()
            .iter()
            .chain(self.sym_vts.iter().flat_map(PointMap::as_slice))
            .copied()
            .collect();
        v.sort_unstable();
        v.dedup();
        v
    }
}

/// A benchmark folder.
#[derive(Debug, Clone)]
pub struct Dataset {
    root: PathBuf,
    pairs: Vec<Pair>,
}

impl Dataset {
    /// Opens `dir`: reads its pair list and checks that its mesh folder exists.
    pub fn open(dir: impl AsRef<Path>) -> Result<Self, EvalError> {
        let root = dir.as_ref().to_path_buf();
        let mesh_dir = root.join(MESH_DIR);
        if !mesh_dir.is_dir() {
            return Err(EvalError::file(
                mesh_dir,
                std::io::Error::new(std::io::ErrorKind::NotFound, "mesh folder not found"),
            ));
        }
        let pairs = read_pairs(&root.join(PAIRS_FILE))?;
        Ok(Self { root, pairs })
    }

    /// The dataset folder.
    pub fn root(&self) -> &Path {
        &self.root
    }

    /// The folder's last component (e.g. `TOSCA_Isometric`), for titles and file names.
    pub fn name(&self) -> String {
        self.root
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "dataset".into())
    }

    /// The test pairs in file order.
    pub fn pairs(&self) -> &[Pair] {
        &self.pairs
    }

    /// The mesh file of shape `name`.
    pub fn mesh_path(&self, name: &str) -> PathBuf {
        self.root.join(MESH_DIR).join(format!("{name}.off"))
    }

    /// The ground-truth file of shape `name`.
    pub fn vts_path(&self, name: &str) -> PathBuf {
        self.corres_dir().join(format!("{name}.vts"))
    }

    /// The symmetric ground-truth file of shape `name`.
    pub fn sym_vts_path(&self, name: &str) -> PathBuf {
        self.corres_dir().join(format!("{name}.sym.vts"))
    }

    /// The published maps folder, `DIR/vtx_5k/maps`.
    pub fn maps_dir(&self) -> PathBuf {
        self.root.join(MESH_DIR).join("maps")
    }

    fn corres_dir(&self) -> PathBuf {
        self.root.join(MESH_DIR).join(CORRES_DIR)
    }

    /// Loads shape `name`: mesh, ground truth, and symmetric ground truth if its file
    /// exists.
    pub fn load_shape(&self, name: &str) -> Result<Shape, EvalError> {
        let mesh_path = self.mesh_path(name);
        let plain = !name.is_empty() && !name.contains(['/', '\\']) && name != "..";
        if !plain || !mesh_path.is_file() {
            return Err(EvalError::UnknownShape {
                name: name.into(),
                path: mesh_path,
            });
        }
        let mesh = bfm_io::read_mesh(&mesh_path)?;
        let n = Some(mesh.n_vertices());
        let vts_path = self.vts_path(name);
        let vts = bfm_io::read_vts(&vts_path, n)?;
        let sym_path = self.sym_vts_path(name);
        let sym = if sym_path.is_file() {
            let sym = bfm_io::read_vts(&sym_path, n)?;
            if sym.len() != vts.len() {
                return Err(EvalError::GroundTruth {
                    path: sym_path,
                    problem: format!(
                        "{} points, but {} lists {}",
                        sym.len(),
                        vts_path.display(),
                        vts.len()
                    ),
                });
            }
            Some(sym)
        } else {
            None
        };
        Shape::new(name, mesh, vts, sym)
    }
}

/// Reads a pair list: one `A<TAB>B` pair a line (any whitespace separates), blank lines
/// skipped.
pub fn read_pairs(path: &Path) -> Result<Vec<Pair>, EvalError> {
    let text = std::fs::read_to_string(path).map_err(|e| EvalError::file(path, e))?;
    let mut pairs = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let fields: Vec<&str> = line.split_whitespace().collect();
        match fields.as_slice() {
            [] => {}
            [a, b] => pairs.push(Pair::new(*a, *b)),
            other => {
                return Err(EvalError::BadPairLine {
                    path: path.to_path_buf(),
                    line: i + 1,
                    found: format!("{} field(s)", other.len()),
                })
            }
        }
    }
    if pairs.is_empty() {
        return Err(EvalError::NoPairs {
            path: path.to_path_buf(),
        });
    }
    Ok(pairs)
}
