//! Line charts as PNG (the matching-rate plot and any x–y curves), drawn with plotters.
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

/// One curve of a [`LinePlot`]: a legend label and its points in drawing order.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    /// Legend text.
    pub label: String,
    /// `(x, y)` points, joined by straight segments.
    pub points: Vec<(f64, f64)>,
}

/// Where a [`LinePlot`] puts its legend.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LegendCorner {
    /// Top right (for falling curves).
    UpperRight,
    /// Bottom right (for rising curves such as matching rates).
    LowerRight,
}

/// A line chart: title, axis descriptions and ranges, and the curves to draw.
#[derive(Debug, Clone, PartialEq)]
pub struct LinePlot {
    /// Caption above the chart.
    pub title: String,
    /// Description of the x axis.
    pub x_desc: String,
    /// Description of the y axis.
    pub y_desc: String,
    /// Range of the x axis.
    pub x_range: (f64, f64),
    /// Range of the y axis.
    pub y_range: (f64, f64),
    /// The curves, each in its own color of plotters' 99-color palette.
    pub curves: Vec<Curve>,
    /// Corner of the legend.
    pub legend: LegendCorner,
}

impl LinePlot {
    /// Draws the chart into the PNG `path` ([`PLOT_SIZE`] pixels).
    pub fn write_png(&self, path: impl AsRef<Path>) -> Result<(), EvalError> {
        let path = path.as_ref();
        if self.curves.is_empty() {
            return Err(EvalError::Empty("no curves to plot".into()));
        }
        let fail = |message: String| EvalError::Plot {
            path: path.to_path_buf(),
            message,
        };
        let ranges_ok = [self.x_range, self.y_range]
            .iter()
            .all(|&(lo, hi)| lo.is_finite() && hi.is_finite() && lo < hi);
        if !ranges_ok {
            return Err(fail(format!(
                "axis ranges {:?} × {:?} are not finite and increasing",
                self.x_range, self.y_range
            )));
        }
        ensure_font().map_err(fail)?;
        self.draw(path).map_err(|e| fail(e.to_string()))
    }

    fn draw(&self, path: &Path) -> Result<(), Box<dyn std::error::Error>> {
        let root = BitMapBackend::new(path, PLOT_SIZE).into_drawing_area();
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(&self.title, ("sans-serif", 24))
            .margin(20)
            .x_label_area_size(50)
            .y_label_area_size(60)
            .build_cartesian_2d(
                self.x_range.0..self.x_range.1,
                self.y_range.0..self.y_range.1,
            )?;
        chart
            .configure_mesh()
            .x_desc(&self.x_desc)
            .y_desc(&self.y_desc)
            .label_style(("sans-serif", 15))
            .axis_desc_style(("sans-serif", 17))
            .x_labels(11)
            .y_labels(11)
            .draw()?;
        for (i, curve) in self.curves.iter().enumerate() {
            let color = Palette99::pick(i).mix(1.0);
            chart
                .draw_series(LineSeries::new(
                    curve.points.iter().copied(),
                    color.stroke_width(2),
                ))?
                .label(curve.label.clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 24, y)], color.stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .position(match self.legend {
                LegendCorner::UpperRight => SeriesLabelPosition::UpperRight,
                LegendCorner::LowerRight => SeriesLabelPosition::LowerRight,
            })
            .label_font(("sans-serif", 16))
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .draw()?;
        root.present()?;
        Ok(())
    }
}

/// Draws the mean (over pairs) direct matching-rate curve of every method in `records`
/// on `r ∈ [0, 0.25]` into the PNG `path`, titled `title`; the legend gives each method's
/// mean direct error and pair count.
pub fn plot_mr_curves(
    path: impl AsRef<Path>,
    title: &str,
    records: &[PairRecord],
) -> Result<(), EvalError> {
    if records.is_empty() {
        return Err(EvalError::Empty("no records to plot".into()));
    }
    let radii = curve_radii();
    let curves = summarize(records)
        .iter()
        .map(|summary| Curve {
            label: format!(
                "{} (mean {:.4}, {} pairs)",
                summary.method, summary.mean_direct, summary.pairs
            ),
            points: radii
                .iter()
                .copied()
                .zip(summary.curve.iter().copied())
                .collect(),
        })
        .collect();
    LinePlot {
        title: title.into(),
        x_desc: "geodesic error r (normalized by sqrt(area))".into(),
        y_desc: "fraction of points with error <= r".into(),
        x_range: (0.0, CURVE_MAX),
        y_range: (0.0, 1.0),
        curves,
        legend: LegendCorner::LowerRight,
    }
    .write_png(path)
}
