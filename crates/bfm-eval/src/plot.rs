//! The matching-rate plot: one curve per method (direct error), as a PNG.
//!
//! Text is drawn with an embedded subset of DejaVu Sans (printable ASCII, 20 KB; see
//! `assets/LICENSE-DejaVu.txt`) registered with plotters' `ab_glyph` backend as
//! `sans-serif`, so no system font library is needed.

use std::path::Path;
use std::sync::OnceLock;

use plotters::prelude::*;
use plotters::style::{register_font, FontStyle, Palette99};

use crate::error::EvalError;
use crate::record::PairRecord;
use crate::score::{curve_radii, CURVE_MAX};
use crate::summary::summarize;

/// Size of the PNG in pixels.
pub const PLOT_SIZE: (u32, u32) = (960, 640);

const FONT: &[u8] = include_bytes!("../assets/DejaVuSans-subset.ttf");

/// Registers the embedded font once per process.
fn ensure_font() -> Result<(), String> {
    static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            register_font("sans-serif", FontStyle::Normal, FONT)
                .map_err(|_| "the embedded font does not parse".to_string())
        })
        .clone()
}

/// Draws the mean (over pairs) direct matching-rate curve of every method in `records`
/// on `r ∈ [0, 0.25]` into the PNG `path`, titled `title`; the legend gives each method's
/// mean direct error and pair count.
pub fn plot_mr_curves(
    path: impl AsRef<Path>,
    title: &str,
    records: &[PairRecord],
) -> Result<(), EvalError> {
    let path = path.as_ref();
    if records.is_empty() {
        return Err(EvalError::Empty("no records to plot".into()));
    }
    let fail = |message: String| EvalError::Plot {
        path: path.to_path_buf(),
        message,
    };
    ensure_font().map_err(fail)?;
    draw(path, title, records).map_err(|e| fail(e.to_string()))
}

fn draw(
    path: &Path,
    title: &str,
    records: &[PairRecord],
) -> Result<(), Box<dyn std::error::Error>> {
    let root = BitMapBackend::new(path, PLOT_SIZE).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 24))
        .margin(20)
        .x_label_area_size(50)
        .y_label_area_size(60)
        .build_cartesian_2d(0f64..CURVE_MAX, 0f64..1f64)?;
    chart
        .configure_mesh()
        .x_desc("geodesic error r (normalized by sqrt(area))")
        .y_desc("fraction of points with error <= r")
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 17))
        .x_labels(11)
        .y_labels(11)
        .draw()?;
    let radii = curve_radii();
    for (i, summary) in summarize(records).iter().enumerate() {
        let color = Palette99::pick(i).mix(1.0);
        let points: Vec<(f64, f64)> = radii
            .iter()
            .copied()
            .zip(summary.curve.iter().copied())
            .collect();
        chart
            .draw_series(LineSeries::new(points, color.stroke_width(2)))?
            .label(format!(
                "{} (mean {:.4}, {} pairs)",
                summary.method, summary.mean_direct, summary.pairs
            ))
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 24, y)], color.stroke_width(2))
            });
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerRight)
        .label_font(("sans-serif", 16))
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    Ok(())
}
