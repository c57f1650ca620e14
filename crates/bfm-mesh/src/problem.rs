//! Defects listed by [`crate::MeshReport::problems`], each with a one-line description.

use std::fmt;

use crate::report::NEEDLE_ANGLE;

/// At most this many indices are printed per problem.
const SHOWN: usize = 5;

/// One kind of defect found by [`crate::TriMesh::report`], borrowing its index list from the
/// report. `Display` gives one bounded line: the count and the first few indices, e.g.
/// `3 zero-area faces (first: 17, 204, 991)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Problem<'a> {
    /// The longest edge (this length) lies outside [`crate::EDGE_LENGTH_RANGE`]: areas and
    /// squared lengths overflow or underflow `f64`, and the Laplacians and geodesic solvers
    /// refuse the mesh.
    Scale(f64),
    /// No choice of face orientations makes every manifold edge consistent (Möbius-like).
    NonOrientable,
    /// The surface has this many (more than one) connected components.
    Disconnected(usize),
    /// Edges (sorted endpoints) with more than two faces.
    NonManifoldEdges(&'a [[u32; 2]]),
    /// Vertices whose faces form several fans.
    NonManifoldVertices(&'a [u32]),
    /// Manifold edges whose two faces traverse them in the same direction.
    InconsistentOrientation(&'a [[u32; 2]]),
    /// Faces repeating an earlier face's vertex set.
    DuplicateFaces(&'a [u32]),
    /// Faces of (relatively) zero area.
    ZeroAreaFaces(&'a [u32]),
    /// Faces with a nearly zero angle.
    NeedleFaces(&'a [u32]),
    /// Vertices used by no face.
    UnreferencedVertices(&'a [u32]),
}

impl Problem<'_> {
    /// Number of offending elements (1 for [`Problem::NonOrientable`] and
    /// [`Problem::Scale`], the number of components for [`Problem::Disconnected`]).
    pub fn count(&self) -> usize {
        match self {
            Problem::NonOrientable | Problem::Scale(_) => 1,
            Problem::Disconnected(n) => *n,
            Problem::NonManifoldEdges(e) | Problem::InconsistentOrientation(e) => e.len(),
            Problem::NonManifoldVertices(i)
            | Problem::DuplicateFaces(i)
            | Problem::ZeroAreaFaces(i)
            | Problem::NeedleFaces(i)
            | Problem::UnreferencedVertices(i) => i.len(),
        }
    }
}

impl fmt::Display for Problem<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let n = self.count();
        let noun = |one: &'static str, many: &'static str| if n == 1 { one } else { many };
        match self {
            Problem::Scale(longest) => {
                let range = crate::EDGE_LENGTH_RANGE;
                write!(
                    f,
                    "edges up to {longest:.1e} long, outside {:e}..={:e}: beyond f64 for Laplacians and geodesics; rescale the mesh",
                    range.start(),
                    range.end()
                )
            }
            Problem::NonOrientable => {
                write!(
                    f,
                    "not orientable: no consistent choice of face orientations"
                )
            }
            Problem::Disconnected(_) => write!(f, "{n} connected components"),
            Problem::NonManifoldEdges(e) => {
                let what = noun("non-manifold edge", "non-manifold edges");
                write_counted(f, what, edge_names(e))
            }
            Problem::InconsistentOrientation(e) => {
                let what = noun(
                    "inconsistently oriented edge",
                    "inconsistently oriented edges",
                );
                write_counted(f, what, edge_names(e))
            }
            Problem::NonManifoldVertices(i) => write_counted(
                f,
                noun("non-manifold vertex", "non-manifold vertices"),
                i.iter(),
            ),
            Problem::DuplicateFaces(i) => {
                write_counted(f, noun("duplicate face", "duplicate faces"), i.iter())
            }
            Problem::ZeroAreaFaces(i) => {
                write_counted(f, noun("zero-area face", "zero-area faces"), i.iter())
            }
            Problem::NeedleFaces(i) => {
                let what = noun("needle face", "needle faces");
                write_counted(
                    f,
                    &format!("{what} (an angle below {NEEDLE_ANGLE:e} rad)"),
                    i.iter(),
                )
            }
            Problem::UnreferencedVertices(i) => write_counted(
                f,
                noun("unreferenced vertex", "unreferenced vertices"),
                i.iter(),
            ),
        }
    }
}

/// An edge written as `a-b`.
struct EdgeName([u32; 2]);

impl fmt::Display for EdgeName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}-{}", self.0[0], self.0[1])
    }
}

fn edge_names(edges: &[[u32; 2]]) -> impl ExactSizeIterator<Item = EdgeName> + '_ {
    edges.iter().map(|&e| EdgeName(e))
}

/// `"{count} {what} (first: i, j, ...)"`.
fn write_counted<I>(f: &mut fmt::Formatter<'_>, what: &str, items: I) -> fmt::Result
where
    I: IntoIterator,
    I::IntoIter: ExactSizeIterator,
    I::Item: fmt::Display,
{
    let items = items.into_iter();
    write!(f, "{} {what} (first: ", items.len())?;
    write_list(f, items)?;
    write!(f, ")")
}

/// Writes the first [`SHOWN`] items comma-separated, then `, ...` if there are more.
pub(crate) fn write_list<I>(f: &mut fmt::Formatter<'_>, items: I) -> fmt::Result
where
    I: IntoIterator,
    I::IntoIter: ExactSizeIterator,
    I::Item: fmt::Display,
{
    let items = items.into_iter();
    let more = items.len() > SHOWN;
    for (k, item) in items.take(SHOWN).enumerate() {
        if k > 0 {
            write!(f, ", ")?;
        }
        write!(f, "{item}")?;
    }
    if more {
        write!(f, ", ...")?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_is_bounded() {
        let many: Vec<u32> = (0..1000).collect();
        let line = Problem::ZeroAreaFaces(&many).to_string();
        assert_eq!(line, "1000 zero-area faces (first: 0, 1, 2, 3, 4, ...)");
        let few = [17, 204, 991];
        assert_eq!(
            Problem::ZeroAreaFaces(&few).to_string(),
            "3 zero-area faces (first: 17, 204, 991)"
        );
        assert_eq!(
            Problem::NonManifoldEdges(&[[3, 7]]).to_string(),
            "1 non-manifold edge (first: 3-7)"
        );
    }
}
