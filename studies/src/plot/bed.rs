//! The picture of a bed (`bed.svg`): a window of the bed with grains coloured by diameter, and the
//! area-fraction profile with the bulk value and the measured surface.

use crate::Result;
use bed_gen::Bed;
use plotters::prelude::*;

/// Viridis colour map at `t` in [0, 1] (perceptually uniform, colour-blind safe), by linear
/// interpolation of nine anchor colours of the matplotlib table.
pub fn viridis(t: f64) -> RGBColor {
    const ANCHORS: [(u8, u8, u8); 9] = [
        (68, 1, 84),
        (71, 44, 122),
        (59, 81, 139),
        (44, 113, 142),
        (33, 144, 141),
        (39, 173, 129),
        (92, 200, 99),
        (170, 220, 50),
        (253, 231, 37),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * (ANCHORS.len() - 1) as f64;
    let k = (x as usize).min(ANCHORS.len() - 2);
    let f = x - k as f64;
    let mix = |a: u8, b: u8| (f64::from(a) + f * (f64::from(b) - f64::from(a))).round() as u8;
    let (a, b) = (ANCHORS[k], ANCHORS[k + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// What the picture shows besides the grains.
pub struct BedPicture<'a> {
    /// The bed.
    pub bed: &'a Bed,
    /// Area-fraction profile `(height, fraction)`.
    pub profile: &'a [(f64, f64)],
    /// Bulk packing fraction.
    pub bulk: f64,
    /// Measured surface height (m).
    pub surface: f64,
}

/// Renders `bed.svg`: the first `window` metres of the bed (at most its length) on the left, the
/// profile on the right.
pub fn render(picture: &BedPicture<'_>, window: f64) -> Result<String> {
    let bed = picture.bed;
    let err = super::plot_error;
    let top = bed.top().max(1e-9);
    let width_m = window.min(bed.length);
    let (panel_w, panel_h) = (
        900u32,
        (900.0 * (top * 1.15) / width_m).clamp(180.0, 600.0) as u32 + 90,
    );
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (panel_w + 380, panel_h)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let (left, right) = root.split_horizontally(panel_w);
        let (dmin, dmax) = bed.radii.iter().fold((f64::MAX, f64::MIN), |(a, b), r| {
            (a.min(2.0 * r), b.max(2.0 * r))
        });
        let mm = 1e3;
        let mut chart = ChartBuilder::on(&left)
            .caption(
                format!(
                    "bed: {} grains, L = {} m (first {:.1} mm shown), coloured by diameter {:.0}–{:.0} µm",
                    bed.len(),
                    bed.length,
                    width_m * mm,
                    dmin * 1e6,
                    dmax * 1e6
                ),
                ("sans-serif", 16),
            )
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(50)
            .build_cartesian_2d(0.0..width_m * mm, 0.0..top * 1.15 * mm)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("x [mm]")
            .y_desc("y [mm]")
            .disable_mesh()
            .draw()
            .map_err(err)?;
        let scale = {
            let x = chart.plotting_area().get_pixel_range().0;
            f64::from(x.end - x.start) / (width_m * mm)
        };
        let span = (dmax - dmin).max(1e-30);
        chart
            .draw_series(
                bed.centers
                    .iter()
                    .zip(&bed.radii)
                    .filter(|(c, r)| c.x - **r < width_m)
                    .map(|(c, r)| {
                        let color = viridis((2.0 * r - dmin) / span);
                        EmptyElement::at((c.x * mm, c.y * mm))
                            + Circle::new((0, 0), (r * mm * scale).max(0.5), color.filled())
                    }),
            )
            .map_err(err)?;
        chart
            .draw_series(LineSeries::new(
                vec![
                    (0.0, picture.surface * mm),
                    (width_m * mm, picture.surface * mm),
                ],
                RED.stroke_width(1),
            ))
            .map_err(err)?
            .label("measured surface y_s")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], RED));
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(err)?;

        draw_profile(&right, picture)?;
        root.present().map_err(err)?;
    }
    Ok(svg)
}

fn draw_profile<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    picture: &BedPicture<'_>,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let err = super::plot_error::<DB::ErrorType>;
    let mm = 1e3;
    let top = picture.bed.top() * 1.15 * mm;
    let mut chart = ChartBuilder::on(area)
        .caption("area fraction profile", ("sans-serif", 16))
        .margin(12)
        .x_label_area_size(36)
        .y_label_area_size(50)
        .build_cartesian_2d(0.0..1.0, 0.0..top)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("area fraction")
        .y_desc("y [mm]")
        .draw()
        .map_err(err)?;
    chart
        .draw_series(LineSeries::new(
            picture.profile.iter().map(|(y, phi)| (*phi, y * mm)),
            super::color(0).stroke_width(2),
        ))
        .map_err(err)?
        .label("bins of D/4")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], super::color(0)));
    chart
        .draw_series(LineSeries::new(
            vec![(picture.bulk, 0.0), (picture.bulk, top)],
            RGBColor(120, 120, 120),
        ))
        .map_err(err)?
        .label(format!("bulk {:.3}", picture.bulk))
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], RGBColor(120, 120, 120)));
    chart
        .draw_series(LineSeries::new(
            vec![(0.0, picture.surface * mm), (1.0, picture.surface * mm)],
            RED,
        ))
        .map_err(err)?
        .label(format!("y_s = {:.3} mm", picture.surface * mm))
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], RED));
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .position(SeriesLabelPosition::LowerLeft)
        .draw()
        .map_err(err)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn viridis_runs_from_purple_to_yellow() {
        assert_eq!(viridis(0.0), RGBColor(68, 1, 84));
        assert_eq!(viridis(1.0), RGBColor(253, 231, 37));
        assert_eq!(viridis(f64::NAN), RGBColor(68, 1, 84));
    }
}
