//! Which pairs of a pair list to evaluate: `all`, `every:N`, `first:N`, one part of a
//! split, `tuning:FILE` / `validation:FILE`, or one selection of another's pairs
//! (`tuning:FILE+every:4`).

use std::fmt;
use std::path::{Path, PathBuf};
use std::str::FromStr;

use crate::dataset::Pair;
use crate::error::EvalError;

/// A subset of a pair list, parsed from `all`, `every:N` (items 0, N, 2N, ...), `first:N`
/// (the first N items), N ≥ 1, or a part of a [`Split`]: `tuning:FILE` (the pairs whose two
/// shapes are both listed in FILE) and `validation:FILE` (every other pair); `A+B` is
/// selection B of the pairs that A selects (`tuning:FILE+every:4`: every 4th tuning pair;
/// the text is split at its last `+`).
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum PairSelection {
    /// Every item.
    #[default]
    All,
    /// Items `0, n, 2n, ...`.
    Every(usize),
    /// The first `n` items (all of them if there are fewer).
    First(usize),
    /// One part of a split of the shapes.
    Split(Split, SplitPart),
    /// The second selection applied to the pairs the first selects.
    Then(Box<PairSelection>, Box<PairSelection>),
}

/// Which part of a [`Split`] a selection takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SplitPart {
    /// The pairs whose two shapes are both tuning shapes: every weight and threshold of the
    /// method is chosen on these.
    Tuning,
    /// Every other pair (at least one shape never tuned on): reported as validation.
    Validation,
}

/// A split of a collection's shapes into tuning shapes and the rest, read from a text
/// file: one shape name per line (without extension); blank lines and text after `#` are
/// ignored.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Split {
    /// The file it was read from.
    pub path: PathBuf,
    /// The tuning shapes, sorted.
    pub tuning: Vec<String>,
}

impl Split {
    /// Reads a split file.
    pub fn read(path: &Path) -> Result<Self, EvalError> {
        let text = std::fs::read_to_string(path).map_err(|e| EvalError::BadSelection {
            input: path.display().to_string(),
            problem: format!("cannot read the split file: {e}"),
        })?;
        Self::parse(path, &text)
    }

    /// Parses the text of a split file (`path` names it in errors).
    pub fn parse(path: &Path, text: &str) -> Result<Self, EvalError> {
        let mut tuning: Vec<String> = text
            .lines()
            .map(|line| line.split('#').next().unwrap_or("").trim())
            .filter(|name| !name.is_empty())
            .map(str::to_owned)
            .collect();
        if tuning.is_empty() {
            return Err(EvalError::BadSelection {
                input: path.display().to_string(),
                problem: "the split file lists no shape".into(),
            });
        }
        tuning.sort();
        tuning.dedup();
        Ok(Self {
            path: path.to_path_buf(),
            tuning,
        })
    }

    /// Whether `shape` is a tuning shape.
    pub fn is_tuning(&self, shape: &str) -> bool {
        self.tuning
            .binary_search_by(|s| s.as_str().cmp(shape))
            .is_ok()
    }

    /// The part of the split `pair` belongs to.
    pub fn part_of(&self, pair: &Pair) -> SplitPart {
        if self.is_tuning(&pair.a) && self.is_tuning(&pair.b) {
            SplitPart::Tuning
        } else {
            SplitPart::Validation
        }
    }
}

impl PairSelection {
    /// The selected positions of a list of `len` items, ascending; a split selects by
    /// shape names, so it needs [`PairSelection::select`] and selects nothing here.
    pub fn indices(&self, len: usize) -> Vec<usize> {
        match self {
            PairSelection::All => (0..len).collect(),
            PairSelection::Every(n) => (0..len).step_by((*n).max(1)).collect(),
            PairSelection::First(n) => (0..len.min(*n)).collect(),
            PairSelection::Split(..) => Vec::new(),
            PairSelection::Then(first, then) => {
                let kept = first.indices(len);
                then.indices(kept.len())
                    .into_iter()
                    .map(|i| kept[i])
                    .collect()
            }
        }
    }

    /// The selected items, in order, of a list that is not a pair list (a split selects
    /// nothing here: use [`PairSelection::select`]).
    pub fn apply<T: Clone>(&self, items: &[T]) -> Vec<T> {
        self.indices(items.len())
            .into_iter()
            .map(|i| items[i].clone())
            .collect()
    }

    /// The selected pairs, in order.
    pub fn select(&self, pairs: &[Pair]) -> Vec<Pair> {
        match self {
            PairSelection::Split(split, part) => pairs
                .iter()
                .filter(|pair| split.part_of(pair) == *part)
                .cloned()
                .collect(),
            PairSelection::Then(first, then) => then.select(&first.select(pairs)),
            positional => positional.apply(pairs),
        }
    }
}

impl FromStr for PairSelection {
    type Err = EvalError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = |problem: &str| EvalError::BadSelection {
            input: s.into(),
            problem: problem.into(),
        };
        let text = s.trim();
        if text == "all" {
            return Ok(PairSelection::All);
        }
        if let Some((first, then)) = text.rsplit_once('+') {
            return Ok(PairSelection::Then(
                Box::new(first.parse()?),
                Box::new(then.parse()?),
            ));
        }
        let (kind, count) = text
            .split_once(':')
            .ok_or_else(|| bad("unknown selection"))?;
        let part = match kind.trim() {
            "tuning" => Some(SplitPart::Tuning),
            "validation" => Some(SplitPart::Validation),
            _ => None,
        };
        if let Some(part) = part {
            let split = Split::read(Path::new(count.trim()))?;
            return Ok(PairSelection::Split(split, part));
        }
        let n: usize = count
            .trim()
            .parse()
            .map_err(|_| bad("N is not a whole number"))?;
        if n == 0 {
            return Err(bad("N must be at least 1"));
        }
        match kind.trim() {
            "every" => Ok(PairSelection::Every(n)),
            "first" => Ok(PairSelection::First(n)),
            _ => Err(bad("unknown selection")),
        }
    }
}

impl fmt::Display for PairSelection {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PairSelection::All => f.write_str("all"),
            PairSelection::Every(n) => write!(f, "every:{n}"),
            PairSelection::First(n) => write!(f, "first:{n}"),
            PairSelection::Split(split, SplitPart::Tuning) => {
                write!(f, "tuning:{}", split.path.display())
            }
            PairSelection::Split(split, SplitPart::Validation) => {
                write!(f, "validation:{}", split.path.display())
            }
            PairSelection::Then(first, then) => write!(f, "{first}+{then}"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_and_prints() {
        for (text, sel) in [
            ("all", PairSelection::All),
            ("every:10", PairSelection::Every(10)),
            ("first:3", PairSelection::First(3)),
            (" every: 2 ", PairSelection::Every(2)),
            (
                "first:10+every:3",
                PairSelection::Then(
                    Box::new(PairSelection::First(10)),
                    Box::new(PairSelection::Every(3)),
                ),
            ),
        ] {
            let parsed: PairSelection = text.parse().unwrap();
            assert_eq!(parsed, sel);
            assert_eq!(parsed.to_string().parse::<PairSelection>().unwrap(), sel);
        }
    }

    #[test]
    fn rejects_bad_strings_with_a_reason() {
        for (text, reason) in [
            ("every:0", "at least 1"),
            ("first:-1", "whole number"),
            ("every:x", "whole number"),
            ("some:3", "unknown selection"),
            ("", "unknown selection"),
            ("All", "unknown selection"),
        ] {
            let err = text.parse::<PairSelection>().unwrap_err();
            let msg = err.to_string();
            assert!(matches!(err, EvalError::BadSelection { .. }), "{msg}");
            assert!(msg.contains(reason), "{text}: {msg}");
            assert!(msg.contains(&format!("`{text}`")), "{msg}");
        }
    }

    #[test]
    fn selects_the_documented_items() {
        let items: Vec<u32> = (0..25).collect();
        assert_eq!(PairSelection::All.apply(&items), items);
        assert_eq!(PairSelection::Every(10).apply(&items), vec![0, 10, 20]);
        assert_eq!(PairSelection::First(3).apply(&items), vec![0, 1, 2]);
        assert_eq!(PairSelection::First(100).apply(&items).len(), 25);
        // 285 TOSCA pairs, every tenth: 29.
        assert_eq!(PairSelection::Every(10).indices(285).len(), 29);
    }

    #[test]
    fn a_split_selects_tuning_pairs_and_the_rest() {
        let split = Split::parse(
            Path::new("s.txt"),
            "cat0\n# comment\n cat1 # same class\n\n",
        )
        .unwrap();
        assert_eq!(split.tuning, ["cat0", "cat1"]);
        let pairs = [
            Pair::new("cat0", "cat1"),
            Pair::new("cat1", "cat2"),
            Pair::new("cat2", "cat0"),
            Pair::new("cat1", "cat0"),
        ];
        let every_other = PairSelection::Then(
            Box::new(PairSelection::Split(split.clone(), SplitPart::Tuning)),
            Box::new(PairSelection::Every(2)),
        );
        assert_eq!(every_other.select(&pairs), [pairs[0].clone()]);
        let items: Vec<u32> = (0..25).collect();
        let thinned = "first:10+every:3".parse::<PairSelection>().unwrap();
        assert_eq!(thinned.apply(&items), [0, 3, 6, 9]);
        let tuning = PairSelection::Split(split.clone(), SplitPart::Tuning).select(&pairs);
        let validation = PairSelection::Split(split, SplitPart::Validation).select(&pairs);
        assert_eq!(tuning, [pairs[0].clone(), pairs[3].clone()]);
        assert_eq!(validation, [pairs[1].clone(), pairs[2].clone()]);
        // Positional selections select pairs as they select any list.
        assert_eq!(PairSelection::First(1).select(&pairs), [pairs[0].clone()]);
    }

    #[test]
    fn split_selections_parse_from_their_file() {
        let dir = std::env::temp_dir().join(format!("bfm-split-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("tuning.txt");
        std::fs::write(&path, "a\nb\n").unwrap();
        let text = format!("validation:{}", path.display());
        let parsed: PairSelection = text.parse().unwrap();
        assert!(
            matches!(&parsed, PairSelection::Split(s, SplitPart::Validation) if s.tuning == ["a", "b"])
        );
        assert_eq!(parsed.to_string(), text);
        std::fs::write(&path, "# nothing\n").unwrap();
        let err = format!("tuning:{}", path.display())
            .parse::<PairSelection>()
            .unwrap_err();
        assert!(err.to_string().contains("lists no shape"), "{err}");
        let missing = "tuning:/nonexistent/split.txt"
            .parse::<PairSelection>()
            .unwrap_err();
        assert!(
            missing.to_string().contains("/nonexistent/split.txt"),
            "{missing}"
        );
        std::fs::remove_dir_all(&dir).ok();
    }
}
