//! Point clouds as text: `.xyz` and `.pts` files, one point per line.
//!
//! A line holds `x y z` and optionally further columns (normals, colours, intensity),
//! which are ignored; `#` starts a comment, blank lines are skipped, a leading UTF-8
//! byte-order mark is skipped and lines may end in `\n`, `\r\n` or `\r`. A first line
//! holding a single integer is a point count (as `.pts` files from laser scanners
//! start), which must then match the points that follow. Points keep the file's order.
//!
//! ```
//! let cloud = bfm_io::xyz::parse(b"2\n0 0 0 255 0 0\n1.5 2 -3 0 255 0\n")?;
//! assert_eq!(cloud.n_points(), 2);
//! assert_eq!(cloud.points()[1], bfm_mesh::Point3::new(1.5, 2.0, -3.0));
//! let err = bfm_io::xyz::parse(b"0 0 0\n1 2\n").unwrap_err();
//! assert_eq!(err.to_string(), "<input>:2: line ends early: expected a coordinate");
//! # Ok::<(), bfm_io::IoError>(())
//! ```

use std::io::{BufWriter, Read, Write};

use bfm_mesh::PointCloud;

use crate::error::{plural, IoError, IoErrorKind};
use crate::number::{parse_u64, write_values};
use crate::polygons::finite_vertex;
use crate::sniff;
use crate::text::Cursor;

/// Reads a point cloud from `reader`.
pub fn read<R: Read>(mut reader: R) -> Result<PointCloud, IoError> {
    let mut bytes = Vec::new();
    reader.read_to_end(&mut bytes)?;
    parse(&bytes)
}

/// Parses a point cloud held in memory.
pub fn parse(bytes: &[u8]) -> Result<PointCloud, IoError> {
    let mut cursor = Cursor::new(bytes, Some(b'#'));
    let mut points = Vec::new();
    let mut announced = None;
    let mut first = true;
    while cursor.next_line() {
        if first {
            first = false;
            if let Some(count) = point_count(&cursor) {
                announced = Some((count, cursor.line()));
                continue;
            }
        }
        let mut xyz = [0.0; 3];
        for c in &mut xyz {
            *c = cursor.f64("a coordinate").map_err(|e| {
                if points.is_empty() {
                    not_a_cloud(e, bytes)
                } else {
                    e
                }
            })?;
        }
        points.push(finite_vertex(xyz, points.len(), Some(cursor.line()))?);
    }
    if let Some((count, line)) = announced {
        if count != points.len() as u64 {
            return Err(IoError::at_line(
                line,
                IoErrorKind::Malformed(format!(
                    "the first line announces {count} points, but the file has {}",
                    plural(points.len(), "point", "points")
                )),
            ));
        }
    }
    if points.is_empty() {
        return Err(IoError::new(IoErrorKind::Malformed(format!(
            "the file has no points (lines of `x y z`){}",
            sniff::hint(bytes, None)
        ))));
    }
    Ok(PointCloud::new(points)?)
}

/// The count of a first line holding a single unsigned integer.
fn point_count(cursor: &Cursor<'_>) -> Option<u64> {
    let mut probe = cursor.clone();
    let token = probe.token()?;
    let count = parse_u64(token)?;
    probe.token().is_none().then_some(count)
}

/// A parse error on the first point line, with what the file looks like if it is another
/// format.
fn not_a_cloud(error: IoError, bytes: &[u8]) -> IoError {
    let hint = sniff::hint(bytes, None);
    if hint.is_empty() {
        return error;
    }
    IoError {
        kind: IoErrorKind::Malformed(format!(
            "{}, so it is not an x y z point list{hint}",
            error.kind
        )),
        ..error
    }
}

/// Writes `cloud` as text, one `x y z` line per point (exact, round-trip coordinates).
pub fn write<W: Write>(writer: W, cloud: &PointCloud) -> Result<(), IoError> {
    let mut out = BufWriter::new(writer);
    for p in cloud.points() {
        write_values(&mut out, p.coords.as_slice())?;
        out.write_all(b"\n")?;
    }
    out.flush()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_comments_and_extra_columns() {
        let text = b"\xEF\xBB\xBF# scan\r\n3\r\n0 0 0 1 2 3\r\n\r\n1 0 0 # corner\r\n0 1 0\r\n";
        let cloud = parse(text).unwrap();
        assert_eq!(cloud.n_points(), 3);
        assert_eq!(cloud.points()[1], bfm_mesh::Point3::new(1.0, 0.0, 0.0));
        let e = parse(b"4\n0 0 0\n1 0 0\n").unwrap_err();
        assert_eq!(
            e.to_string(),
            "<input>:1: the first line announces 4 points, but the file has 2 points"
        );
        let e = parse(b"0 0 0\n1 nan 0\n").unwrap_err();
        assert_eq!(
            e.to_string(),
            "<input>:2: vertex 1 has a non-finite coordinate"
        );
        let e = parse(b"0 0 0\n1 x 0\n").unwrap_err();
        assert_eq!(e.to_string(), "<input>:2: expected a coordinate, found `x`");
        let e = parse(b"# nothing\n").unwrap_err();
        assert_eq!(
            e.to_string(),
            "<input>: the file has no points (lines of `x y z`)"
        );
        let e = parse(b"OFF\n3 1 0\n").unwrap_err();
        assert_eq!(
            e.to_string(),
            "<input>:1: expected a coordinate, found `OFF`, so it is not an x y z point list; \
             it looks like an OFF mesh"
        );
    }

    #[test]
    fn writing_and_reading_gives_the_same_points() {
        let cloud = PointCloud::new(vec![
            bfm_mesh::Point3::new(0.1, -2.5e-300, 3.0),
            bfm_mesh::Point3::new(1e300, 0.0, -0.0),
        ])
        .unwrap();
        let mut bytes = Vec::new();
        write(&mut bytes, &cloud).unwrap();
        assert_eq!(parse(&bytes).unwrap(), cloud);
    }
}
