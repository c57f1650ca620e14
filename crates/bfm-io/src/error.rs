//! The error type of every reader and writer: where it happened and what is wrong.

use std::fmt;
use std::path::{Path, PathBuf};

use bfm_mesh::MeshError;
use thiserror::Error;

/// A failed read or write.
///
/// It names the file (once known), the 1-based line for line-oriented text formats, and
/// what is wrong. Its `Display` is a single line such as
/// `cat0.off:12: face 3 refers to vertex 5001, but the file has 5000 vertices`.
/// Functions working on a reader or writer leave [`IoError::path`] empty (shown as
/// `<input>`); the path-based functions fill it in.
#[derive(Debug, Error)]
#[error("{}: {kind}", Location { path: self.path.as_deref(), line: self.line })]
pub struct IoError {
    /// The file, if the error came from a path-based function.
    pub path: Option<PathBuf>,
    /// The 1-based line number, for text formats.
    pub line: Option<usize>,
    /// What is wrong.
    pub kind: IoErrorKind,
}

/// What went wrong in an [`IoError`].
#[derive(Debug, Error)]
pub enum IoErrorKind {
    /// The operating system failed to read or write.
    #[error("{0}")]
    Io(#[from] std::io::Error),
    /// The file extension (or a format variant inside the file) is not supported.
    #[error("unsupported format: {0}")]
    Unsupported(String),
    /// The data ends before everything announced was read.
    #[error("file ends early: expected {0}")]
    Truncated(String),
    /// A token is not a number of the expected kind.
    #[error("expected {expected}, found `{token}`")]
    BadNumber {
        /// What kind of number was expected, e.g. "a vertex index".
        expected: &'static str,
        /// The offending text (shortened if long).
        token: String,
    },
    /// The file does not follow its format (bad header, wrong counts, extra data, ...).
    #[error("{0}")]
    Malformed(String),
    /// A required PLY property (or element) is absent.
    #[error("element `{element}` has no property {property}")]
    MissingProperty {
        /// The element, e.g. "vertex".
        element: String,
        /// The property or properties looked for.
        property: String,
    },
    /// A vertex coordinate is NaN or infinite.
    #[error("vertex {vertex} has a non-finite coordinate")]
    NonFinite {
        /// 0-based vertex number.
        vertex: usize,
    },
    /// A face refers to a vertex that does not exist.
    #[error("face {face} refers to vertex {index}, but the file has {n_vertices} vertices")]
    IndexOutOfRange {
        /// 0-based face number, counting polygons as written in the file.
        face: usize,
        /// The 0-based index (OBJ's 1-based and relative indices are converted).
        index: i64,
        /// Number of vertices in the file.
        n_vertices: usize,
    },
    /// A face uses the same vertex twice.
    #[error("face {face} uses vertex {index} more than once")]
    RepeatedVertex {
        /// 0-based face number.
        face: usize,
        /// The repeated 0-based vertex.
        index: u32,
    },
    /// A face has fewer than three vertices.
    #[error("face {face} has {corners} vertices, at least 3 are needed")]
    DegenerateFace {
        /// 0-based face number.
        face: usize,
        /// Its number of corners.
        corners: usize,
    },
    /// The mesh has no vertices or no faces, e.g.
    /// `the file has 1234 vertices and no faces: a point cloud, not a mesh (read it as a
    /// shape)` when a mesh was asked for.
    #[error("{}", empty_message(*vertices, *faces))]
    Empty {
        /// Number of vertices.
        vertices: usize,
        /// Number of faces.
        faces: usize,
    },
    /// A polygon face cannot be split into triangles (it crosses itself, or it is a
    /// very large non-convex polygon).
    #[error("face {face} ({corners} corners) cannot be triangulated: {reason}")]
    BadPolygon {
        /// 0-based face number, counting polygons as written in the file.
        face: usize,
        /// Its number of corners.
        corners: usize,
        /// Why, e.g. "it crosses or touches itself".
        reason: &'static str,
    },
    /// A correspondence entry names a vertex outside the target mesh.
    #[error(
        "entry {entry} is vertex {index} ({base}-based), but the target has {n_target} vertices"
    )]
    CorrespondenceOutOfRange {
        /// 0-based entry (line) number.
        entry: usize,
        /// The index as written in the file.
        index: u64,
        /// The file's index base (0 or 1).
        base: u32,
        /// Number of vertices of the target mesh.
        n_target: usize,
    },
    /// A matrix value is NaN or infinite.
    #[error("matrix entry ({row}, {col}) is not finite")]
    NonFiniteValue {
        /// 0-based row.
        row: usize,
        /// 0-based column.
        col: usize,
    },
    /// Two lengths that must agree do not.
    #[error("{what} has {found} entries, expected {expected}")]
    SizeMismatch {
        /// What was measured.
        what: &'static str,
        /// Its length.
        found: usize,
        /// The expected length.
        expected: usize,
    },
    /// The mesh validation of `bfm-mesh` failed.
    #[error("{0}")]
    Mesh(#[from] MeshError),
}

impl IoError {
    /// An error without a path or line.
    pub fn new(kind: impl Into<IoErrorKind>) -> Self {
        Self {
            path: None,
            line: None,
            kind: kind.into(),
        }
    }

    /// An error at a 1-based line.
    pub fn at_line(line: usize, kind: impl Into<IoErrorKind>) -> Self {
        Self {
            path: None,
            line: Some(line),
            kind: kind.into(),
        }
    }

    /// Attaches the file path (keeps an already attached one).
    pub fn in_file(mut self, path: &Path) -> Self {
        if self.path.is_none() {
            self.path = Some(path.to_path_buf());
        }
        self
    }
}

impl From<std::io::Error> for IoError {
    fn from(e: std::io::Error) -> Self {
        Self::new(IoErrorKind::Io(e))
    }
}

impl From<MeshError> for IoError {
    fn from(e: MeshError) -> Self {
        Self::new(IoErrorKind::Mesh(e))
    }
}

/// `1 vertex`, `2 vertices`: a count with its noun.
pub(crate) fn plural(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

/// The message of [`IoErrorKind::Empty`].
fn empty_message(vertices: usize, faces: usize) -> String {
    match (vertices, faces) {
        (0, 0) => "the file has no vertices and no faces".to_string(),
        (0, f) => format!(
            "the file has {} but no vertices",
            plural(f, "face", "faces")
        ),
        (v, _) => format!(
            "the file has {} and no faces: a point cloud, not a mesh (read it as a shape)",
            plural(v, "vertex", "vertices")
        ),
    }
}

/// `path:line`, `path` or `<input>:line`.
struct Location<'a> {
    path: Option<&'a Path>,
    line: Option<usize>,
}

impl fmt::Display for Location<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.path {
            Some(p) => write!(f, "{}", p.display())?,
            None => f.write_str("<input>")?,
        }
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
        }
        Ok(())
    }
}

/// A token for an error message, where it is shown between backticks: lossy UTF-8, at
/// most 40 characters, control characters replaced by `?` so the message stays on one
/// line and backticks by `'` so the quoted text ends where it seems to.
pub(crate) fn show_token(token: &[u8]) -> String {
    let text = String::from_utf8_lossy(token);
    let mut out: String = text
        .chars()
        .take(40)
        .map(|c| match c {
            '`' => '\'',
            c if c.is_control() => '?',
            c => c,
        })
        .collect();
    if text.chars().count() > 40 {
        out.push('…');
    }
    out
}
