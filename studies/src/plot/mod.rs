//! Plots as SVG (plotters' SVG backend: no fonts or system libraries needed, opens in any browser
//! and in Inkscape for a paper figure).
//!
//! [`Chart`] describes a line/point chart as data (series, axes, reference lines) and
//! [`render`] draws one or several side by side. Every command's plots go through it, so they
//! share one look.

pub mod bed;
pub mod run;
pub mod tradeoff;

use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;

use crate::{Error, Result};

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Style {
    /// A line through the points.
    Line,
    /// Markers only.
    Points,
    /// A line with markers.
    LinePoints,
}

/// One series of a chart.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// `(x, y)` points; non-finite points are skipped (and on log axes, non-positive ones).
    pub points: Vec<(f64, f64)>,
    /// How it is drawn.
    pub style: Style,
    /// Half-heights of vertical error bars, one per point (empty: no bars; a non-finite or
    /// non-positive one: no bar at that point).
    pub errors: Vec<f64>,
}

impl Series {
    /// A series drawn as a line.
    pub fn line(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            label: label.into(),
            points,
            style: Style::Line,
            errors: Vec::new(),
        }
    }

    /// A series drawn as markers.
    pub fn points(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            label: label.into(),
            points,
            style: Style::Points,
            errors: Vec::new(),
        }
    }

    /// A series drawn as a line with markers.
    pub fn line_points(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            label: label.into(),
            points,
            style: Style::LinePoints,
            errors: Vec::new(),
        }
    }

    /// The series with vertical error bars of half-heights `errors` (one per point).
    pub fn with_errors(mut self, errors: Vec<f64>) -> Self {
        self.errors = errors;
        self
    }

    /// The error bars `(x, low, high)` of the usable points (see [`Series::errors`]).
    fn error_bars(&self) -> impl Iterator<Item = (f64, f64, f64)> + '_ {
        self.points
            .iter()
            .zip(&self.errors)
            .filter(|((x, y), e)| x.is_finite() && y.is_finite() && e.is_finite() && **e > 0.0)
            .map(|((x, y), e)| (*x, y - e, y + e))
    }
}

/// A chart: axes, series, reference lines.
#[derive(Clone, Debug, Default)]
pub struct Chart {
    /// Title above the plot.
    pub title: String,
    /// Label of the x axis (with unit).
    pub x_label: String,
    /// Label of the y axis (with unit).
    pub y_label: String,
    /// Logarithmic x axis.
    pub x_log: bool,
    /// Logarithmic y axis.
    pub y_log: bool,
    /// The series.
    pub series: Vec<Series>,
    /// Vertical reference lines `(x, label)`.
    pub vlines: Vec<(f64, String)>,
    /// Horizontal reference lines `(y, label)`.
    pub hlines: Vec<(f64, String)>,
}

impl Chart {
    /// A chart with a title and axis labels.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            ..Self::default()
        }
    }

    /// Adds a series.
    pub fn with(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }

    fn usable(&self, (x, y): (f64, f64)) -> bool {
        x.is_finite() && y.is_finite() && (!self.x_log || x > 0.0) && (!self.y_log || y > 0.0)
    }

    /// Data range of the usable points, padded; `None` without any.
    fn ranges(&self) -> Option<((f64, f64), (f64, f64))> {
        let mut pts: Vec<(f64, f64)> = self
            .series
            .iter()
            .flat_map(|s| s.points.iter().copied())
            .filter(|p| self.usable(*p))
            .collect();
        pts.extend(
            self.vlines
                .iter()
                .map(|(x, _)| (*x, f64::NAN))
                .filter(|(x, _)| x.is_finite()),
        );
        let xs = pts.iter().map(|p| p.0);
        // Error bars widen the y range (on a log axis, by their positive ends only).
        let bars: Vec<f64> = self
            .series
            .iter()
            .flat_map(Series::error_bars)
            .filter(|(x, _, _)| !self.x_log || *x > 0.0)
            .flat_map(|(_, lo, hi)| [lo, hi])
            .filter(|y| !self.y_log || *y > 0.0)
            .collect();
        let ys = pts
            .iter()
            .map(|p| p.1)
            .filter(|y| y.is_finite())
            .chain(bars)
            .chain(self.hlines.iter().map(|h| h.0));
        let (x0, x1) = xs.fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(x), b.max(x)));
        let (y0, y1) = ys.fold((f64::MAX, f64::MIN), |(a, b), y| (a.min(y), b.max(y)));
        if x0 > x1 || y0 > y1 {
            return None;
        }
        Some((pad(x0, x1, self.x_log), pad(y0, y1, self.y_log)))
    }
}

/// Pads a range by 5 % (a factor on log axes), and opens up a degenerate one.
fn pad(lo: f64, hi: f64, log: bool) -> (f64, f64) {
    if log {
        let (a, b) = (lo.log10(), hi.log10());
        let m = if b > a { 0.05 * (b - a) } else { 0.5 };
        (10f64.powf(a - m), 10f64.powf(b + m))
    } else {
        let m = if hi > lo {
            0.05 * (hi - lo)
        } else if lo != 0.0 {
            0.1 * lo.abs()
        } else {
            1.0
        };
        (lo - m, hi + m)
    }
}

/// A number for a label, without the binary rounding noise of a product such as `0.017 * 100.0`
/// (`1.7`, not `1.7000000000000002`): rounded to 9 significant digits.
pub fn short(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let scale = 10f64.powi(8 - x.abs().log10().floor() as i32);
    format!("{}", (x * scale).round() / scale)
}

/// A colour of the qualitative palette (Okabe–Ito, readable by colour-blind readers).
pub fn color(index: usize) -> RGBColor {
    const PALETTE: [RGBColor; 8] = [
        RGBColor(0, 114, 178),
        RGBColor(213, 94, 0),
        RGBColor(0, 158, 115),
        RGBColor(204, 121, 167),
        RGBColor(230, 159, 0),
        RGBColor(86, 180, 233),
        RGBColor(0, 0, 0),
        RGBColor(240, 228, 66),
    ];
    PALETTE[index % PALETTE.len()]
}

/// A plotters drawing error as this crate's: as text, since its type depends on the backend.
pub(crate) fn plot_error<E: std::error::Error + Send + Sync + 'static>(
    e: DrawingAreaErrorKind<E>,
) -> Error {
    Error::Plot(e.to_string())
}

/// Formats a tick value compactly (plain for moderate magnitudes, scientific otherwise).
fn tick(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if (1e-3..1e5).contains(&v.abs()) {
        let s = format!("{v:.4}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        format!("{v:.1e}")
    }
}

fn draw_one<DB, XR, YR>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    chart: &Chart,
    x: XR,
    y: YR,
) -> Result<()>
where
    DB: DrawingBackend,
    DB::ErrorType: 'static,
    XR: AsRangedCoord<Value = f64>,
    YR: AsRangedCoord<Value = f64>,
    XR::CoordDescType: ValueFormatter<f64>,
    YR::CoordDescType: ValueFormatter<f64>,
{
    let err = plot_error::<DB::ErrorType>;
    let mut ctx = ChartBuilder::on(area)
        .caption(&chart.title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(70)
        .build_cartesian_2d(x, y)
        .map_err(err)?;
    ctx.configure_mesh()
        .x_desc(&chart.x_label)
        .y_desc(&chart.y_label)
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(err)?;
    let ((x0, x1), (y0, y1)) = chart.ranges().expect("checked by render");
    for (value, label) in &chart.vlines {
        ctx.draw_series(LineSeries::new(
            vec![(*value, y0), (*value, y1)],
            RGBColor(120, 120, 120).stroke_width(1),
        ))
        .map_err(err)?
        .label(label.as_str())
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], RGBColor(120, 120, 120)));
    }
    for (value, label) in &chart.hlines {
        ctx.draw_series(LineSeries::new(
            vec![(x0, *value), (x1, *value)],
            RGBColor(160, 160, 160).stroke_width(1),
        ))
        .map_err(err)?
        .label(label.as_str())
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], RGBColor(160, 160, 160)));
    }
    for (k, s) in chart.series.iter().enumerate() {
        let c = color(k);
        let pts: Vec<(f64, f64)> = s
            .points
            .iter()
            .copied()
            .filter(|p| chart.usable(*p))
            .collect();
        let legend = move |(x, y): (i32, i32)| {
            PathElement::new(vec![(x, y), (x + 16, y)], c.stroke_width(2))
        };
        match s.style {
            Style::Line | Style::LinePoints => {
                let anno = ctx
                    .draw_series(LineSeries::new(pts.clone(), c.stroke_width(2)))
                    .map_err(err)?;
                if !s.label.is_empty() {
                    anno.label(s.label.as_str()).legend(legend);
                }
                if s.style == Style::LinePoints {
                    ctx.draw_series(pts.iter().map(|p| Circle::new(*p, 3, c.filled())))
                        .map_err(err)?;
                }
            }
            Style::Points => {
                let anno = ctx
                    .draw_series(pts.iter().map(|p| Circle::new(*p, 3, c.filled())))
                    .map_err(err)?;
                if !s.label.is_empty() {
                    anno.label(s.label.as_str())
                        .legend(move |(x, y)| Circle::new((x + 8, y), 3, c.filled()));
                }
            }
        }
        // Error bars: a vertical line with caps 1% of the x range wide, clipped to the y range.
        let cap = |x: f64, side: f64| {
            if chart.x_log {
                x * (x1 / x0).powf(0.006 * side)
            } else {
                x + 0.006 * side * (x1 - x0)
            }
        };
        for (x, lo, hi) in s.error_bars() {
            if chart.x_log && x <= 0.0 {
                continue;
            }
            let (lo, hi) = (lo.max(y0), hi.min(y1));
            if lo >= hi {
                continue;
            }
            let bar = vec![(x, lo), (x, hi)];
            let caps = [lo, hi].map(|y| vec![(cap(x, -1.0), y), (cap(x, 1.0), y)]);
            ctx.draw_series(
                std::iter::once(bar)
                    .chain(caps)
                    .map(|p| PathElement::new(p, c.stroke_width(1))),
            )
            .map_err(err)?;
        }
    }
    if chart.series.iter().any(|s| !s.label.is_empty())
        || !chart.vlines.is_empty()
        || !chart.hlines.is_empty()
    {
        ctx.configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(200, 200, 200))
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(err)?;
    }
    Ok(())
}

/// Renders charts side by side (`columns` per row) into one SVG document of `size` pixels.
pub fn render(charts: &[Chart], columns: usize, size: (u32, u32)) -> Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let columns = columns.max(1);
        let rows = charts.len().div_ceil(columns).max(1);
        let areas = root.split_evenly((rows, columns));
        for (chart, area) in charts.iter().zip(areas.iter()) {
            let Some(((x0, x1), (y0, y1))) = chart.ranges() else {
                area.draw(&Text::new(
                    format!("{}: no data", chart.title),
                    (20, 20),
                    ("sans-serif", 16).into_font(),
                ))
                .map_err(plot_error)?;
                continue;
            };
            match (chart.x_log, chart.y_log) {
                (false, false) => draw_one(area, chart, x0..x1, y0..y1)?,
                (true, false) => draw_one(area, chart, (x0..x1).log_scale(), y0..y1)?,
                (false, true) => draw_one(area, chart, x0..x1, (y0..y1).log_scale())?,
                (true, true) => draw_one(area, chart, (x0..x1).log_scale(), (y0..y1).log_scale())?,
            }
        }
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_drop_the_rounding_noise() {
        assert_eq!(short(0.017 * 100.0), "1.7");
        assert_eq!(short(0.5), "0.5");
        assert_eq!(short(-2.5e-4), "-0.00025");
        assert_eq!(short(123456.0), "123456");
        assert_eq!(short(0.0), "0");
    }

    #[test]
    fn renders_linear_and_log_charts_with_legends() {
        let a =
            Chart::new("linear", "x", "y").with(Series::line("a", vec![(0.0, 1.0), (1.0, 2.0)]));
        let mut b = Chart::new("log", "x", "y").with(Series::points(
            "b",
            vec![(1.0, 1e-3), (10.0, 1e-1), (-1.0, 1.0)],
        ));
        b.x_log = true;
        b.y_log = true;
        b.vlines.push((3.0, "bound".into()));
        let svg = render(&[a, b, Chart::new("empty", "x", "y")], 3, (900, 300)).unwrap();
        assert!(svg.starts_with("<svg"));
        for text in ["linear", "log", "bound", "no data"] {
            assert!(svg.contains(text), "missing {text}");
        }
    }

    #[test]
    fn error_bars_widen_the_range_and_are_drawn() {
        let plain = Chart::new("e", "x", "y").with(Series::line_points(
            "a",
            vec![(0.0, 1.0), (1.0, 2.0), (2.0, f64::NAN)],
        ));
        let mut barred = plain.clone();
        barred.series[0] = barred.series[0]
            .clone()
            .with_errors(vec![0.5, f64::NAN, 3.0]);
        let ((_, _), (y0, y1)) = barred.ranges().unwrap();
        // 1 - 0.5 and 2 + 0 (the second bar is NaN, the third point is NaN), padded by 5%.
        assert!((y0 - (0.5 - 0.075)).abs() < 1e-12 && (y1 - (2.0 + 0.075)).abs() < 1e-12);
        // Thin lines in the series' colour: one bar and its two caps.
        let count = |c: &Chart| {
            render(std::slice::from_ref(c), 1, (300, 300))
                .unwrap()
                .matches("stroke=\"#0072B2\" stroke-width=\"1\"")
                .count()
        };
        assert_eq!((count(&plain), count(&barred)), (0, 3));
    }
}
