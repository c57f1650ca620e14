//! Per-pair CSV and JSON reports of pair records.

use std::fmt::Write;
use std::path::Path;

use crate::json::Json;
use crate::record::{stage_names, PairRecord};
use crate::score::{curve_radii, ErrorSummary, MR_RADII};
use crate::summary::{summarize, MethodSummary};

/// The CSV text: one line per record, columns `method,pair_a,pair_b,direct,symmetric,
/// mr_0,mr_0.025,mr_0.05,mr_0.1,mr_0.25`, then `seconds_STAGE` for every stage named by
/// any record (empty cells where a value is not available).
pub fn csv_string(records: &[PairRecord]) -> String {
    let stages = stage_names(records);
    let mut out = String::from("method,pair_a,pair_b,direct,symmetric");
    for r in MR_RADII {
        let _ = write!(out, ",mr_{r}");
    }
    for s in &stages {
        let _ = write!(out, ",{}", csv_field(&format!("seconds_{s}")));
    }
    out.push('\n');
    for rec in records {
        let score = &rec.score;
        let _ = write!(
            out,
            "{},{},{},{},{}",
            csv_field(&rec.method),
            csv_field(&rec.pair.a),
            csv_field(&rec.pair.b),
            score.direct.mean,
            score
                .symmetric
                .as_ref()
                .map_or(String::new(), |s| s.mean.to_string())
        );
        for m in score.direct.mr {
            let _ = write!(out, ",{m}");
        }
        for s in &stages {
            let value = rec.seconds.iter().find(|(n, _)| n == s);
            let _ = write!(
                out,
                ",{}",
                value.map_or(String::new(), |(_, v)| v.to_string())
            );
        }
        out.push('\n');
    }
    out
}

/// A CSV field, quoted if it holds a comma, quote or line break.
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

fn summary_json(e: &ErrorSummary) -> Json {
    Json::object([
        ("mean", Json::Number(e.mean)),
        ("mr", Json::numbers(&e.mr)),
        ("curve", Json::numbers(&e.curve)),
    ])
}

fn record_json(rec: &PairRecord) -> Json {
    let s = &rec.score;
    Json::object([
        ("method", Json::String(rec.method.clone())),
        ("pair_a", Json::String(rec.pair.a.clone())),
        ("pair_b", Json::String(rec.pair.b.clone())),
        ("points", Json::Number(s.n_points as f64)),
        ("direct", summary_json(&s.direct)),
        (
            "symmetric",
            s.symmetric.as_ref().map_or(Json::Null, summary_json),
        ),
        (
            "seconds",
            Json::object(
                rec.seconds
                    .iter()
                    .map(|(n, v)| (n.clone(), Json::Number(*v))),
            ),
        ),
    ])
}

fn method_json(m: &MethodSummary) -> Json {
    Json::object([
        ("method", Json::String(m.method.clone())),
        ("pairs", Json::Number(m.pairs as f64)),
        ("mean_direct", Json::Number(m.mean_direct)),
        ("median_direct", Json::Number(m.median_direct)),
        ("mean_symmetric", Json::maybe(m.mean_symmetric)),
        ("mr", Json::numbers(&m.mr)),
        ("curve", Json::numbers(&m.curve)),
        (
            "symmetric_curve",
            m.symmetric_curve
                .as_deref()
                .map_or(Json::Null, Json::numbers),
        ),
        ("mean_seconds", Json::maybe(m.mean_seconds)),
        ("median_seconds", Json::maybe(m.median_seconds)),
    ])
}

/// The JSON text: `mr_radii`, `curve_radii`, one object per record (`direct` and
/// `symmetric` each with `mean`, `mr`, `curve`; `seconds` per stage) and the per-method
/// summaries. Non-finite numbers are written as `null`.
pub fn json_string(records: &[PairRecord]) -> String {
    Json::object([
        ("mr_radii", Json::numbers(&MR_RADII)),
        ("curve_radii", Json::numbers(&curve_radii())),
        (
            "records",
            Json::Array(records.iter().map(record_json).collect()),
        ),
        (
            "summary",
            Json::Array(summarize(records).iter().map(method_json).collect()),
        ),
    ])
    .to_pretty()
}

/// Writes [`csv_string`] to `path`.
pub fn write_csv(path: impl AsRef<Path>, records: &[PairRecord]) -> Result<(), crate::EvalError> {
    write_text(path.as_ref(), &csv_string(records))
}

/// Writes [`json_string`] to `path`.
pub fn write_json(path: impl AsRef<Path>, records: &[PairRecord]) -> Result<(), crate::EvalError> {
    write_text(path.as_ref(), &json_string(records))
}

fn write_text(path: &Path, text: &str) -> Result<(), crate::EvalError> {
    std::fs::write(path, text).map_err(|e| crate::EvalError::file(path, e))
}
