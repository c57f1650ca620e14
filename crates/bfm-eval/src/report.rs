//! Per-pair CSV and JSON reports of pair records, and the JSON report read back.

use std::fmt::Write;
use std::path::Path;

use crate::dataset::Pair;
use crate::json::{parse, Json};
use crate::record::{stage_names, PairRecord};
use crate::score::{curve_radii, ErrorSummary, PairScore, MR_RADII};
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

/// Reads the records of a `pairs.json` that [`write_json`] wrote.
pub fn read_json(path: impl AsRef<Path>) -> Result<Vec<PairRecord>, crate::EvalError> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|e| crate::EvalError::file(path, e))?;
    records_from_json(&text).map_err(|problem| crate::EvalError::BadReport {
        path: path.to_path_buf(),
        problem,
    })
}

/// The records of a [`json_string`] text (its summaries are recomputed, not read).
pub fn records_from_json(text: &str) -> Result<Vec<PairRecord>, String> {
    let root = parse(text)?;
    let radii = root.get("curve_radii").map(|r| numbers(r, "curve_radii"));
    if radii.transpose()?.as_deref() != Some(&curve_radii()[..]) {
        return Err("its curve radii are not this version's".into());
    }
    let Some(Json::Array(records)) = root.get("records") else {
        return Err("no \"records\" array".into());
    };
    records
        .iter()
        .enumerate()
        .map(|(i, r)| record_from_json(r).map_err(|e| format!("record {i}: {e}")))
        .collect()
}

fn record_from_json(r: &Json) -> Result<PairRecord, String> {
    let text = |key: &str| match r.get(key) {
        Some(Json::String(s)) => Ok(s.clone()),
        _ => Err(format!("no string \"{key}\"")),
    };
    let points = match r.get("points") {
        Some(Json::Number(n)) if *n >= 0.0 && n.fract() == 0.0 => *n as usize,
        _ => return Err("no point count \"points\"".into()),
    };
    let direct = summary_from_json(r.get("direct"), "direct")?;
    let symmetric = match r.get("symmetric") {
        None | Some(Json::Null) => None,
        some => Some(summary_from_json(some, "symmetric")?),
    };
    let seconds = match r.get("seconds") {
        Some(Json::Object(fields)) => fields
            .iter()
            .map(|(k, v)| Ok((k.clone(), number(v, k)?)))
            .collect::<Result<_, String>>()?,
        _ => return Err("no object \"seconds\"".into()),
    };
    Ok(PairRecord {
        method: text("method")?,
        pair: Pair {
            a: text("pair_a")?,
            b: text("pair_b")?,
        },
        score: PairScore {
            n_points: points,
            direct,
            symmetric,
        },
        seconds,
    })
}

fn summary_from_json(v: Option<&Json>, what: &str) -> Result<ErrorSummary, String> {
    let v = v.ok_or_else(|| format!("no \"{what}\""))?;
    let field = |key: &str| v.get(key).ok_or_else(|| format!("no \"{what}.{key}\""));
    let mr: [f64; 5] = numbers(field("mr")?, "mr")?
        .try_into()
        .map_err(|_| format!("\"{what}.mr\" does not hold 5 rates"))?;
    Ok(ErrorSummary {
        mean: number(field("mean")?, "mean")?,
        mr,
        curve: numbers(field("curve")?, "curve")?,
    })
}

/// A number; `null` (what a non-finite number is written as) reads as NaN.
fn number(v: &Json, what: &str) -> Result<f64, String> {
    match v {
        Json::Number(x) => Ok(*x),
        Json::Null => Ok(f64::NAN),
        _ => Err(format!("\"{what}\" is not a number")),
    }
}

fn numbers(v: &Json, what: &str) -> Result<Vec<f64>, String> {
    match v {
        Json::Array(items) => items.iter().map(|x| number(x, what)).collect(),
        _ => Err(format!("\"{what}\" is not an array of numbers")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_json_report_reads_back_as_its_records() {
        let summary = |errors: &[f64]| ErrorSummary::from_errors(errors);
        let records = vec![
            PairRecord {
                method: "bfm".into(),
                pair: Pair {
                    a: "cat0".into(),
                    b: "cat \"1\"".into(),
                },
                score: PairScore {
                    n_points: 3,
                    direct: summary(&[0.01, 0.2, 0.03]),
                    symmetric: Some(summary(&[0.5, 0.1, 0.0])),
                },
                seconds: vec![("spectra".into(), 0.25), ("refine".into(), 1.0 / 3.0)],
            },
            PairRecord {
                method: "external".into(),
                pair: Pair {
                    a: "a".into(),
                    b: "b".into(),
                },
                score: PairScore {
                    n_points: 1,
                    direct: summary(&[0.7]),
                    symmetric: None,
                },
                seconds: vec![],
            },
        ];
        let text = json_string(&records);
        let back = records_from_json(&text).unwrap();
        assert_eq!(back, records);
        assert_eq!(json_string(&back), text);
        for bad in [
            "{}",
            "[]",
            "{\"records\": 1}",
            &text.replace("\"points\"", "\"p\""),
        ] {
            assert!(records_from_json(bad).is_err(), "{bad}");
        }
    }
}
