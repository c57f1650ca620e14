//! Per-method aggregates of pair records, and the summary table printed on stdout.

use std::fmt::Write;

use crate::record::{method_names, PairRecord};
use crate::score::{CURVE_POINTS, MR_RADII};

/// The aggregate of one method over its pairs: every mean is over pairs (each pair's own
/// mean over template points, or its matching rate).
#[derive(Debug, Clone, PartialEq)]
pub struct MethodSummary {
    /// The method.
    pub method: String,
    /// Number of pairs.
    pub pairs: usize,
    /// Mean over pairs of the direct mean error.
    pub mean_direct: f64,
    /// Median over pairs of the direct mean error.
    pub median_direct: f64,
    /// Mean over pairs of the symmetric-aware error, if every pair has it.
    pub mean_symmetric: Option<f64>,
    /// Mean over pairs of the direct matching rate at each of [`MR_RADII`].
    pub mr: [f64; 5],
    /// Mean over pairs of the direct matching-rate curve.
    pub curve: Vec<f64>,
    /// Mean over pairs of the symmetric-aware curve, if every pair has it.
    pub symmetric_curve: Option<Vec<f64>>,
    /// Mean over pairs of the total stage seconds, if every pair has timings.
    pub mean_seconds: Option<f64>,
    /// Median over pairs of the total stage seconds, if every pair has timings.
    pub median_seconds: Option<f64>,
}

/// The mean of `values` (NaN if empty).
pub fn mean(values: &[f64]) -> f64 {
    values.iter().sum::<f64>() / values.len() as f64
}

/// The median of `values` (mean of the two middle values for an even count; NaN if
/// empty).
pub fn median(values: &[f64]) -> f64 {
    let mut v = values.to_vec();
    v.sort_unstable_by(f64::total_cmp);
    match v.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => v[n / 2],
        n => 0.5 * (v[n / 2 - 1] + v[n / 2]),
    }
}

/// The element-wise mean of equally long vectors.
fn mean_curve<'a>(curves: impl Iterator<Item = &'a [f64]>) -> Vec<f64> {
    let mut sum = vec![0.0; CURVE_POINTS];
    let mut count = 0usize;
    for c in curves {
        for (s, x) in sum.iter_mut().zip(c) {
            *s += x;
        }
        count += 1;
    }
    sum.iter().map(|s| s / count as f64).collect()
}

/// One summary per method, in order of first appearance.
pub fn summarize(records: &[PairRecord]) -> Vec<MethodSummary> {
    method_names(records)
        .into_iter()
        .map(|method| {
            let rs: Vec<&PairRecord> = records.iter().filter(|r| r.method == method).collect();
            let direct: Vec<f64> = rs.iter().map(|r| r.score.direct.mean).collect();
            let sym: Option<Vec<&crate::score::ErrorSummary>> =
                rs.iter().map(|r| r.score.symmetric.as_ref()).collect();
            let seconds: Option<Vec<f64>> = rs.iter().map(|r| r.total_seconds()).collect();
            let mut mr = [0.0; 5];
            for (k, m) in mr.iter_mut().enumerate() {
                *m = mean(&rs.iter().map(|r| r.score.direct.mr[k]).collect::<Vec<_>>());
            }
            MethodSummary {
                pairs: rs.len(),
                mean_direct: mean(&direct),
                median_direct: median(&direct),
                mean_symmetric: sym
                    .as_ref()
                    .map(|s| mean(&s.iter().map(|e| e.mean).collect::<Vec<_>>())),
                mr,
                curve: mean_curve(rs.iter().map(|r| r.score.direct.curve.as_slice())),
                symmetric_curve: sym.map(|s| mean_curve(s.iter().map(|e| e.curve.as_slice()))),
                mean_seconds: seconds.as_deref().map(mean),
                median_seconds: seconds.as_deref().map(median),
                method,
            }
        })
        .collect()
}

/// A fixed-width table, one line per method: pairs, mean and median direct error, mean
/// symmetric-aware error, mean matching rates, mean and median seconds per pair (`-` where
/// not available).
pub fn summary_table(records: &[PairRecord]) -> String {
    let summaries = summarize(records);
    let width = summaries
        .iter()
        .map(|s| s.method.chars().count())
        .chain(["method".len()])
        .max()
        .unwrap_or(6);
    let opt = |x: Option<f64>, digits: usize| match x {
        Some(v) => format!("{v:.digits$}"),
        None => "-".into(),
    };
    let mut out = String::new();
    let _ = write!(
        out,
        "{:<width$} {:>5} {:>8} {:>8} {:>8}",
        "method", "pairs", "direct", "median", "symm"
    );
    for r in MR_RADII {
        let _ = write!(out, " {:>8}", format!("MR@{r}"));
    }
    let _ = writeln!(out, " {:>8} {:>8}", "s/pair", "median s");
    for s in &summaries {
        let _ = write!(
            out,
            "{:<width$} {:>5} {:>8.4} {:>8.4} {:>8}",
            s.method,
            s.pairs,
            s.mean_direct,
            s.median_direct,
            opt(s.mean_symmetric, 4)
        );
        for m in s.mr {
            let _ = write!(out, " {m:>8.4}");
        }
        let _ = writeln!(
            out,
            " {:>8} {:>8}",
            opt(s.mean_seconds, 2),
            opt(s.median_seconds, 2)
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_and_median() {
        assert_eq!(mean(&[1.0, 2.0, 6.0]), 3.0);
        assert_eq!(median(&[6.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&[4.0, 1.0, 2.0, 3.0]), 2.5);
        assert!(median(&[]).is_nan());
    }
}
