//! The charts of `aeolian tradeoff` (`tradeoff_<stage>.svg`): one panel per [`ChartSpec`] of a
//! stage, log–log, one line per method through its successful points, failed points marked with a
//! cross (at the top edge when the method produced no error at all), the default circled, and
//! the bounds of a stability map drawn as dashed vertical lines.

use crate::Result;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;

use super::{color, plot_error};
use crate::tradeoff::{ChartKind, ChartSpec, Point, StageReport};

/// Pixel size of one panel.
const PANEL: (u32, u32) = (620, 430);

/// Renders every panel of `report` into one SVG, two panels per row.
pub fn render(report: &StageReport) -> Result<String> {
    let columns = report.charts.len().clamp(1, 2);
    let rows = report.charts.len().div_ceil(columns).max(1);
    let size = (PANEL.0 * columns as u32, PANEL.1 * rows as u32);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let areas = root.split_evenly((rows, columns));
        for (spec, area) in report.charts.iter().zip(areas.iter()) {
            draw_panel(area, spec, &report.points)?;
        }
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
}

/// The x of a point in a panel of this kind.
fn x_of(kind: &ChartKind, p: &Point) -> f64 {
    match kind {
        ChartKind::Tradeoff => p.wall_s,
        ChartKind::Map { .. } => p.setting,
    }
}

/// Pads a positive range by a factor on a log axis (and opens up a degenerate one).
fn pad_log(lo: f64, hi: f64) -> (f64, f64) {
    let (a, b) = (lo.log10(), hi.log10());
    let m = if b > a { 0.06 * (b - a) } else { 0.5 };
    (10f64.powf(a - m), 10f64.powf(b + m))
}

/// Compact tick labels: plain for moderate magnitudes, scientific otherwise.
fn tick(v: f64) -> String {
    if (1e-3..1e4).contains(&v.abs()) {
        let s = format!("{v:.4}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        format!("{v:.0e}")
    }
}

/// The corner of the plot area with the fewest points near it, for the legend.
fn legend_corner(
    xy: &[(f64, f64)],
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
    y_log: bool,
) -> SeriesLabelPosition {
    let fx = |x: f64| (x.ln() - x0.ln()) / (x1.ln() - x0.ln());
    let fy = |y: f64| {
        if y_log {
            (y.ln() - y0.ln()) / (y1.ln() - y0.ln())
        } else {
            (y - y0) / (y1 - y0)
        }
    };
    // The legend box is about 45 % wide and 35 % tall.
    let corners = [
        (SeriesLabelPosition::UpperRight, 0.55, 0.65),
        (SeriesLabelPosition::LowerLeft, 0.0, 0.0),
        (SeriesLabelPosition::UpperLeft, 0.0, 0.65),
        (SeriesLabelPosition::LowerRight, 0.55, 0.0),
    ];
    let mut best = (usize::MAX, SeriesLabelPosition::UpperRight);
    for (pos, cx, cy) in corners {
        let n = xy
            .iter()
            .filter(|&&(x, y)| {
                let (u, v) = (fx(x), fy(y));
                (cx..=cx + 0.45).contains(&u) && (cy..=cy + 0.35).contains(&v)
            })
            .count();
        if n < best.0 {
            best = (n, pos);
        }
    }
    best.1
}

fn draw_panel<DB>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    spec: &ChartSpec,
    all: &[Point],
) -> Result<()>
where
    DB: DrawingBackend,
    DB::ErrorType: 'static,
{
    let points: Vec<&Point> = all
        .iter()
        .filter(|p| p.error_measure == spec.measure)
        .collect();
    let ok_y = |y: f64| y.is_finite() && (!spec.y_log || y > 0.0);
    let xy: Vec<(f64, f64)> = points
        .iter()
        .map(|p| (x_of(&spec.kind, p), p.error))
        .filter(|&(x, y)| x.is_finite() && x > 0.0 && ok_y(y))
        .collect();
    if xy.is_empty() {
        area.draw(&Text::new(
            format!("{}: no data", spec.title),
            (20, 20),
            ("sans-serif", 16).into_font(),
        ))
        .map_err(plot_error::<DB::ErrorType>)?;
        return Ok(());
    }
    let bounds: &[(f64, String)] = match &spec.kind {
        ChartKind::Map { bounds, .. } => bounds,
        ChartKind::Tradeoff => &[],
    };
    let fold = |it: &mut dyn Iterator<Item = f64>| {
        it.fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(v), b.max(v)))
    };
    let (mut x0, mut x1) = fold(&mut xy.iter().map(|p| p.0));
    for &(b, _) in bounds {
        if b.is_finite() && b > 0.0 {
            x0 = x0.min(b);
            x1 = x1.max(b);
        }
    }
    // Failed points without an error sit at the top edge: include their x.
    for p in &points {
        let x = x_of(&spec.kind, p);
        if p.is_failed() && x.is_finite() && x > 0.0 {
            x0 = x0.min(x);
            x1 = x1.max(x);
        }
    }
    let (y0, y1) = fold(&mut xy.iter().map(|p| p.1));
    let x = pad_log(x0, x1);
    if spec.y_log {
        let y = pad_log(y0, y1);
        draw_axes(area, spec, &points, x, y, (y.0..y.1).log_scale())
    } else {
        let m = if y1 > y0 { 0.06 * (y1 - y0) } else { 0.5 };
        let y = (y0 - m, y1 + m);
        draw_axes(area, spec, &points, x, y, y.0..y.1)
    }
}

fn draw_axes<DB, YR>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    spec: &ChartSpec,
    points: &[&Point],
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
    y_range: YR,
) -> Result<()>
where
    DB: DrawingBackend,
    DB::ErrorType: 'static,
    YR: AsRangedCoord<Value = f64>,
    YR::CoordDescType: ValueFormatter<f64>,
{
    let err = plot_error::<DB::ErrorType>;
    let bounds: &[(f64, String)] = match &spec.kind {
        ChartKind::Map { bounds, .. } => bounds,
        ChartKind::Tradeoff => &[],
    };
    let x_label = match &spec.kind {
        ChartKind::Tradeoff => "wall time per point [s]",
        ChartKind::Map { x_label, .. } => x_label.as_str(),
    };
    let usable =
        |x: f64, y: f64| x.is_finite() && y.is_finite() && x > 0.0 && (!spec.y_log || y > 0.0);
    let mut ctx = ChartBuilder::on(area)
        .caption(&spec.title, ("sans-serif", 17))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(64)
        .build_cartesian_2d((x0..x1).log_scale(), y_range)
        .map_err(err)?;
    ctx.configure_mesh()
        .x_desc(x_label)
        .y_desc(&spec.y_label)
        .x_labels(8)
        .y_labels(8)
        .max_light_lines(4)
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .light_line_style(RGBColor(238, 238, 238))
        .draw()
        .map_err(err)?;

    let mut drawn: Vec<(f64, f64)> = Vec::new();
    for (k, (value, label)) in bounds.iter().enumerate() {
        let style = if k % 2 == 0 {
            RGBColor(110, 110, 110).stroke_width(2)
        } else {
            RGBColor(170, 60, 60).stroke_width(2)
        };
        ctx.draw_series(DashedLineSeries::new(
            vec![(*value, y0), (*value, y1)],
            6,
            4,
            style,
        ))
        .map_err(err)?
        .label(label.as_str())
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], style));
        drawn.push((*value, y0));
        drawn.push((*value, y1));
    }

    let mut methods: Vec<&str> = Vec::new();
    for p in points {
        if !methods.contains(&p.method.as_str()) {
            methods.push(&p.method);
        }
    }
    // Failed points without an error: just below the top edge.
    let top = if spec.y_log {
        y1 / 10f64.powf(0.04 * (y1.log10() - y0.log10()))
    } else {
        y1 - 0.04 * (y1 - y0)
    };
    for (k, method) in methods.iter().enumerate() {
        let c = color(k);
        let mut mine: Vec<&Point> = points
            .iter()
            .copied()
            .filter(|p| p.method == *method)
            .collect();
        if matches!(spec.kind, ChartKind::Map { .. }) {
            mine.sort_by(|a, b| a.setting.total_cmp(&b.setting));
        }
        let ok: Vec<(f64, f64)> = mine
            .iter()
            .filter(|p| !p.is_failed())
            .map(|p| (x_of(&spec.kind, p), p.error))
            .filter(|&(x, y)| usable(x, y))
            .collect();
        let failed: Vec<(f64, f64)> = mine
            .iter()
            .filter(|p| p.is_failed())
            .map(|p| {
                let x = x_of(&spec.kind, p);
                let y = if usable(x, p.error) {
                    p.error.min(y1)
                } else {
                    top
                };
                (x, y)
            })
            .filter(|&(x, _)| x.is_finite() && x > 0.0)
            .collect();
        if ok.is_empty() && failed.is_empty() {
            continue;
        }
        ctx.draw_series(LineSeries::new(ok.clone(), c.stroke_width(2)))
            .map_err(err)?
            .label(*method)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], c.stroke_width(2)));
        ctx.draw_series(ok.iter().map(|p| Circle::new(*p, 3, c.filled())))
            .map_err(err)?;
        ctx.draw_series(failed.iter().map(|p| Cross::new(*p, 6, c.stroke_width(2))))
            .map_err(err)?;
        drawn.extend(ok);
        drawn.extend(failed);
    }
    let defaults: Vec<(f64, f64)> = points
        .iter()
        .filter(|p| p.is_default)
        .map(|p| (x_of(&spec.kind, p), p.error))
        .filter(|&(x, y)| usable(x, y))
        .collect();
    if !defaults.is_empty() {
        ctx.draw_series(
            defaults
                .iter()
                .map(|p| Circle::new(*p, 9, BLACK.stroke_width(2))),
        )
        .map_err(err)?
        .label("default")
        .legend(|(x, y)| Circle::new((x + 8, y), 5, BLACK.stroke_width(2)));
    }
    if points.iter().any(|p| p.is_failed()) {
        // A legend entry for the crosses (nothing drawn on the plot).
        ctx.draw_series(std::iter::empty::<Cross<(f64, f64), i32>>())
            .map_err(err)?
            .label("failed / refused")
            .legend(|(x, y)| Cross::new((x + 8, y), 5, BLACK.stroke_width(2)));
    }
    ctx.configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(200, 200, 200))
        .position(legend_corner(&drawn, (x0, x1), (y0, y1), spec.y_log))
        .label_font(("sans-serif", 12))
        .draw()
        .map_err(err)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn renders_lines_failures_defaults_and_bounds() {
        let m = "e";
        let report = StageReport {
            stage: "demo",
            points: vec![
                Point::ok("A", "dt", 1e-3, 1e-4, 1e-2, m),
                Point::ok("A", "dt", 1e-4, 1e-3, 1e-3, m).default_setting(),
                Point::ok("B", "dt", 1e-2, 1e-5, f64::NAN, m).failed("refused"),
            ],
            charts: vec![
                ChartSpec::tradeoff("trade", m, "error"),
                ChartSpec::map("map", m, "error", "dt [s]", vec![(5e-3, "bound".into())]),
                ChartSpec::tradeoff("nothing", "other", "error"),
            ],
            notes: vec![],
        };
        let svg = render(&report).unwrap();
        assert!(svg.starts_with("<svg"));
        for text in ["trade", "map", "bound", "default", "failed", "no data"] {
            assert!(svg.contains(text), "missing {text}");
        }
    }
}
