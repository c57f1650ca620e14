//! Which pairs of a pair list to evaluate: `all`, `every:N` or `first:N`.

use std::fmt;
use std::str::FromStr;

use crate::error::EvalError;

/// A subset of a pair list, parsed from `all`, `every:N` (items 0, N, 2N, ...) or `first:N`
/// (the first N items), N ≥ 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PairSelection {
    /// Every item.
    #[default]
    All,
    /// Items `0, n, 2n, ...`.
    Every(usize),
    /// The first `n` items (all of them if there are fewer).
    First(usize),
}

impl PairSelection {
    /// The selected positions of a list of `len` items, ascending.
    pub fn indices(&self, len: usize) -> Vec<usize> {
        match *self {
            PairSelection::All => (0..len).collect(),
            PairSelection::Every(n) => (0..len).step_by(n.max(1)).collect(),
            PairSelection::First(n) => (0..len.min(n)).collect(),
        }
    }

    /// The selected items, in order.
    pub fn apply<T: Clone>(&self, items: &[T]) -> Vec<T> {
        self.indices(items.len())
            .into_iter()
            .map(|i| items[i].clone())
            .collect()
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
        let (kind, count) = text
            .split_once(':')
            .ok_or_else(|| bad("unknown selection"))?;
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
}
