//! User-given landmark pairs and their text format.
//!
//! One pair per line: `i j`, two 0-based vertex indices separated by whitespace, `i` on
//! shape A and `j` on shape B. Blank lines and everything after a `#` are ignored. A vertex
//! of A may appear only once.

use crate::error::LandmarkError;

/// Corresponding vertex pairs `(vertex of A, vertex of B)`, stored as `u32` like the
/// vertex indices of meshes and point maps.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct LandmarkPairs {
    /// The pairs, in file order.
    pub pairs: Vec<(u32, u32)>,
}

impl LandmarkPairs {
    /// Parses the text format above, checking indices against the vertex counts of A and B.
    pub fn parse(text: &str, n_a: usize, n_b: usize) -> Result<Self, LandmarkError> {
        let mut pairs = Vec::new();
        let mut first_line = std::collections::HashMap::new();
        // A leading UTF-8 byte-order mark is skipped; lines end at `\n`, `\r\n` or a lone `\r`.
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let lines = text
            .split('\n')
            .flat_map(|l| l.strip_suffix('\r').unwrap_or(l).split('\r'));
        for (k, raw) in lines.enumerate() {
            let line = k + 1;
            let content = raw.split('#').next().unwrap_or("").trim();
            if content.is_empty() {
                continue;
            }
            let syntax = || LandmarkError::Syntax {
                line,
                found: content.to_string(),
            };
            let fields: Vec<&str> = content.split_whitespace().collect();
            let [i, j] = fields[..] else {
                return Err(syntax());
            };
            let i: usize = i.parse().map_err(|_| syntax())?;
            let j: usize = j.parse().map_err(|_| syntax())?;
            for (shape, index, n_vertices) in [('A', i, n_a), ('B', j, n_b)] {
                if index >= n_vertices {
                    return Err(LandmarkError::OutOfRange {
                        line,
                        shape,
                        index,
                        n_vertices,
                    });
                }
            }
            if let Some(&first) = first_line.get(&i) {
                return Err(LandmarkError::Duplicate {
                    line,
                    first,
                    index: i,
                });
            }
            first_line.insert(i, line);
            let (Ok(i), Ok(j)) = (u32::try_from(i), u32::try_from(j)) else {
                return Err(syntax());
            };
            pairs.push((i, j));
        }
        if pairs.is_empty() {
            return Err(LandmarkError::Empty);
        }
        Ok(Self { pairs })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_comments_and_blank_lines() {
        let text = "# head, hands\n0 5\n\n  3\t7  # left hand\n2 2\n";
        let l = LandmarkPairs::parse(text, 4, 8).unwrap();
        assert_eq!(l.pairs, vec![(0, 5), (3, 7), (2, 2)]);
    }

    #[test]
    fn skips_a_byte_order_mark_and_reads_any_line_ending() {
        for text in ["\u{feff}0 5\n3 7\n", "0 5\r3 7\r", "0 5\r\n3 7\r\n"] {
            let l = LandmarkPairs::parse(text, 4, 8).unwrap();
            assert_eq!(l.pairs, vec![(0, 5), (3, 7)], "{text:?}");
        }
        let err = LandmarkPairs::parse("0 1\r1 x\r", 4, 8).unwrap_err();
        assert!(
            matches!(err, LandmarkError::Syntax { line: 2, .. }),
            "{err:?}"
        );
    }

    #[test]
    fn reports_line_numbers() {
        let err = |t: &str| LandmarkPairs::parse(t, 4, 8).unwrap_err();
        assert_eq!(
            err("0 1\n1 x\n"),
            LandmarkError::Syntax {
                line: 2,
                found: "1 x".into()
            }
        );
        assert!(matches!(
            err("0 1 2"),
            LandmarkError::Syntax { line: 1, .. }
        ));
        assert!(matches!(err("-1 2"), LandmarkError::Syntax { line: 1, .. }));
        assert_eq!(
            err("\n\n0 8"),
            LandmarkError::OutOfRange {
                line: 3,
                shape: 'B',
                index: 8,
                n_vertices: 8
            }
        );
        assert_eq!(
            err("1 1\n2 2\n1 3"),
            LandmarkError::Duplicate {
                line: 3,
                first: 1,
                index: 1
            }
        );
        assert_eq!(err("# nothing\n"), LandmarkError::Empty);
        assert!(err("0 1\n1 x\n").to_string().starts_with("line 2:"));
    }
}
