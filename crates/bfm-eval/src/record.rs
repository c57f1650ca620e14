//! One scored map with its pair, method and stage timings; the unit of every report.

use crate::dataset::Pair;
use crate::score::PairScore;

/// The score of one method on one pair, with optional seconds per stage of the method
/// (supplied by the caller, e.g. `("spectrum", 1.2)`; empty for external maps).
#[derive(Debug, Clone, PartialEq)]
pub struct PairRecord {
    /// The method's name.
    pub method: String,
    /// The pair.
    pub pair: Pair,
    /// Its score.
    pub score: PairScore,
    /// Seconds per stage, in the method's order.
    pub seconds: Vec<(String, f64)>,
}

impl PairRecord {
    /// The total of the stage seconds, if any were given.
    pub fn total_seconds(&self) -> Option<f64> {
        (!self.seconds.is_empty()).then(|| self.seconds.iter().map(|(_, s)| s).sum())
    }
}

/// The stage names of `records` in order of first appearance.
pub fn stage_names(records: &[PairRecord]) -> Vec<String> {
    first_appearance(
        records
            .iter()
            .flat_map(|r| r.seconds.iter().map(|(n, _)| n)),
    )
}

/// The method names of `records` in order of first appearance.
pub fn method_names(records: &[PairRecord]) -> Vec<String> {
    first_appearance(records.iter().map(|r| &r.method))
}

fn first_appearance<'a>(names: impl Iterator<Item = &'a String>) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for name in names {
        if !out.contains(name) {
            out.push(name.clone());
        }
    }
    out
}
