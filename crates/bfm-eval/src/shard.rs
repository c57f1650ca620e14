//! Disjoint slices of an evaluation (`bfm eval --shard I/N`), for batch schedulers such as
//! a Slurm job array, and the merge of their reports into the unsharded run's.

use std::fmt;
use std::path::{Path, PathBuf};
use std::str::FromStr;

use crate::error::EvalError;
use crate::json::{parse, Json};
use crate::record::{method_names, PairRecord};

/// The file in a shard's output folder that says which slice it holds.
pub const SHARD_FILE: &str = "shard.json";

/// Slice `index` of `count` (0-based: `0/4` … `3/4`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This slice, `0 ≤ index < count`.
    pub index: usize,
    /// Number of slices, at least 1.
    pub count: usize,
}

impl Shard {
    /// The contiguous part of `items` this slice holds: slice `i` of `n` holds the items
    /// from `⌊i·len/n⌋` up to `⌊(i+1)·len/n⌋`, so the slices are disjoint, cover every
    /// item, differ in size by at most one, and concatenate in index order to `items`.
    pub fn slice<'a, T>(&self, items: &'a [T]) -> &'a [T] {
        let bound = |i: usize| i * items.len() / self.count;
        &items[bound(self.index)..bound(self.index + 1)]
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || format!("{s:?} is not I/N with 0 ≤ I < N (e.g. 0/4 … 3/4)");
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let (index, count) = (
            i.trim().parse::<usize>().map_err(|_| bad())?,
            n.trim().parse::<usize>().map_err(|_| bad())?,
        );
        if index >= count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

/// What a shard's output folder holds: its slice of which selection of which dataset.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ShardInfo {
    /// The dataset's name.
    pub dataset: String,
    /// The pair selection (as `--pairs` gave it) that was sliced.
    pub selection: String,
    /// Pairs in the whole selection.
    pub pairs: usize,
    /// The slice.
    pub shard: Shard,
}

impl ShardInfo {
    /// Writes [`SHARD_FILE`] into `dir`.
    pub fn write(&self, dir: &Path) -> Result<(), EvalError> {
        let text = Json::object([
            ("dataset", Json::String(self.dataset.clone())),
            ("selection", Json::String(self.selection.clone())),
            ("pairs", Json::Number(self.pairs as f64)),
            ("shard", Json::Number(self.shard.index as f64)),
            ("shards", Json::Number(self.shard.count as f64)),
        ])
        .to_pretty();
        let path = dir.join(SHARD_FILE);
        std::fs::write(&path, text).map_err(|e| EvalError::file(&path, e))
    }

    /// Reads the [`SHARD_FILE`] of `dir`.
    pub fn read(dir: &Path) -> Result<Self, EvalError> {
        let path = dir.join(SHARD_FILE);
        let text = std::fs::read_to_string(&path).map_err(|e| EvalError::file(&path, e))?;
        let bad = |problem: String| EvalError::BadReport {
            path: path.clone(),
            problem,
        };
        let root = parse(&text).map_err(bad)?;
        let text_field = |key: &str| match root.get(key) {
            Some(Json::String(s)) => Ok(s.clone()),
            _ => Err(bad(format!("no string \"{key}\""))),
        };
        let count_field = |key: &str| match root.get(key) {
            Some(Json::Number(n)) if *n >= 0.0 && n.fract() == 0.0 => Ok(*n as usize),
            _ => Err(bad(format!("no count \"{key}\""))),
        };
        let (index, count) = (count_field("shard")?, count_field("shards")?);
        if index >= count {
            return Err(bad(format!("shard {index} of {count}")));
        }
        Ok(ShardInfo {
            dataset: text_field("dataset")?,
            selection: text_field("selection")?,
            pairs: count_field("pairs")?,
            shard: Shard { index, count },
        })
    }
}

/// The records of every slice of one sharded run, in the order the unsharded run would
/// have written them (method by method as the first slice names them, then the pairs in
/// selection order). Fails unless the parts are the slices `0 … N−1` of one selection of
/// one dataset, each exactly once, with every pair of the selection scored by every method.
pub fn merge_records(
    parts: Vec<(PathBuf, ShardInfo, Vec<PairRecord>)>,
) -> Result<(ShardInfo, Vec<PairRecord>), EvalError> {
    let mut parts = parts;
    parts.sort_by_key(|(_, info, _)| info.shard.index);
    let Some((first_dir, first, _)) = parts.first() else {
        return Err(EvalError::Empty("no shard folders to merge".into()));
    };
    let (first_dir, first) = (first_dir.clone(), first.clone());
    let count = first.shard.count;
    for (i, (dir, info, _)) in parts.iter().enumerate() {
        let mismatch = |what: String| EvalError::BadReport {
            path: dir.join(SHARD_FILE),
            problem: what,
        };
        if (&info.dataset, &info.selection, info.pairs, info.shard.count)
            != (&first.dataset, &first.selection, first.pairs, count)
        {
            return Err(mismatch(format!(
                "slice {} of {} pairs of {} ({}) does not belong with {} (slice {} of {} pairs of {} ({}))",
                info.shard,
                info.pairs,
                info.dataset,
                info.selection,
                first_dir.display(),
                first.shard,
                first.pairs,
                first.dataset,
                first.selection
            )));
        }
        if info.shard.index != i {
            let problem = if info.shard.index < i {
                format!("slice {} is given twice", info.shard)
            } else {
                format!("slice {i}/{count} is missing")
            };
            return Err(mismatch(problem));
        }
    }
    if parts.len() != count {
        return Err(EvalError::BadReport {
            path: first_dir.join(SHARD_FILE),
            problem: format!(
                "{} of the {count} slices given; slice {}/{count} is missing",
                parts.len(),
                parts.len()
            ),
        });
    }
    let all: Vec<PairRecord> = parts.iter().flat_map(|(_, _, r)| r.clone()).collect();
    let methods = method_names(&parts[0].2);
    let mut merged = Vec::with_capacity(all.len());
    for method in &methods {
        merged.extend(all.iter().filter(|r| &r.method == method).cloned());
    }
    let expected = methods.len() * first.pairs;
    if merged.len() != all.len() || merged.len() != expected {
        return Err(EvalError::BadReport {
            path: first_dir.join(SHARD_FILE),
            problem: format!(
                "the slices hold {} records, {} methods × {} pairs make {expected}",
                all.len(),
                methods.len(),
                first.pairs
            ),
        });
    }
    let merged_info = ShardInfo {
        shard: Shard { index: 0, count: 1 },
        ..first
    };
    Ok((merged_info, merged))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dataset::Pair;
    use crate::score::{ErrorSummary, PairScore};

    #[test]
    fn slices_are_disjoint_cover_everything_and_concatenate_in_order() {
        for len in [0, 1, 5, 29, 100] {
            let items: Vec<usize> = (0..len).collect();
            for count in [1, 2, 3, 7, 40] {
                let mut joined = Vec::new();
                for index in 0..count {
                    let part = Shard { index, count }.slice(&items);
                    assert!(part.len() <= len / count + 1);
                    joined.extend_from_slice(part);
                }
                assert_eq!(joined, items, "{len} items in {count} slices");
            }
        }
    }

    #[test]
    fn shards_parse_and_print() {
        assert_eq!("2/5".parse(), Ok(Shard { index: 2, count: 5 }));
        assert_eq!(Shard { index: 2, count: 5 }.to_string(), "2/5");
        for bad in ["5/5", "1", "a/2", "-1/3", "0/0", ""] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
    }

    fn record(method: &str, a: &str) -> PairRecord {
        let summary = ErrorSummary::from_errors(&[0.1, 0.2]);
        PairRecord {
            method: method.into(),
            pair: Pair {
                a: a.into(),
                b: "z".into(),
            },
            score: PairScore {
                n_points: 2,
                direct: summary,
                symmetric: None,
            },
            seconds: vec![("match".into(), 1.0)],
        }
    }

    fn info(index: usize, count: usize) -> ShardInfo {
        ShardInfo {
            dataset: "D".into(),
            selection: "all".into(),
            pairs: 3,
            shard: Shard { index, count },
        }
    }

    #[test]
    fn merged_slices_are_the_unsharded_records_and_gaps_are_errors() {
        let pairs = ["p", "q", "r"];
        let unsharded: Vec<PairRecord> = ["m1", "m2"]
            .iter()
            .flat_map(|m| pairs.iter().map(|p| record(m, p)))
            .collect();
        let part = |index: usize| {
            let mine = Shard { index, count: 2 }.slice(&pairs);
            let records = ["m1", "m2"]
                .iter()
                .flat_map(|m| mine.iter().map(|p| record(m, p)))
                .collect();
            (PathBuf::from(format!("s{index}")), info(index, 2), records)
        };
        let (merged_info, merged) = merge_records(vec![part(1), part(0)]).unwrap();
        assert_eq!(merged, unsharded);
        assert_eq!(merged_info.shard, Shard { index: 0, count: 1 });
        let e = merge_records(vec![part(0)]).unwrap_err().to_string();
        assert!(e.contains("slice 1/2 is missing"), "{e}");
        let e = merge_records(vec![part(0), part(0)])
            .unwrap_err()
            .to_string();
        assert!(e.contains("given twice"), "{e}");
        let mut other = part(1);
        other.1.selection = "every:2".into();
        assert!(merge_records(vec![part(0), other]).is_err());
    }
}
