//! The charts of a run: `series.svg` (flux, airborne grains, q/m and field against time) and
//! `profiles.svg` (flux, q/m, field and wind against height, developing and steady), drawn from
//! what [`sim_driver::job`] keeps of the run.

use sim_driver::job::{ChartError, RunView, SeriesRow, mean_profile};
use sim_driver::output::OutDir;
use sim_driver::saltation::Output;

use super::{Chart, Series};

/// Draws `series.svg` and `profiles.svg` of a run into `out` (a [`sim_driver::job::Charts`], hence
/// its error type: the coupling library does not know this crate's).
pub fn charts(view: &RunView<'_>, out: &OutDir) -> Result<(), ChartError> {
    let (params, state, report) = (view.params, view.state, view.report);
    let developing = view.developing();
    let steady = view.steady();
    let heights = view.heights();
    // Plots: time series, and profiles developing / steady.
    let series = |label: &str, f: &dyn Fn(&SeriesRow) -> f64| {
        Series::line(label, state.series.iter().map(|r| (r.t, f(r))).collect())
    };
    let mut flux_t =
        Chart::new("sand flux", "t [s]", "Q [kg/m/s]").with(series("flux", &|r| r.flux));
    let mut qm_t = Chart::new(
        "charge-to-mass ratio of airborne grains",
        "t [s]",
        "q/m [µC/kg]",
    )
    .with(series("Σq/Σm", &|r| r.q_over_m * 1e6));
    let mut ey_t = Chart::new(
        format!("field E_y at {} m", params.field.heights()[0]),
        "t [s]",
        "E_y [kV/m]",
    )
    .with(series("E_y at L/2", &|r| r.ey_ref * 1e-3));
    let air_t = Chart::new("airborne grains (2D)", "t [s]", "count")
        .with(series("airborne", &|r| r.airborne));
    if let Some(t) = report.steady_since {
        for chart in [&mut flux_t, &mut qm_t, &mut ey_t] {
            chart.vlines.push((t, format!("steady from {t:.2} s")));
        }
    }
    out.write_bytes(
        "series.svg",
        super::render(&[flux_t, air_t, qm_t, ey_t], 2, (1300, 900))?.as_bytes(),
    )?;

    let profile =
        |label: &str, outputs: &[&Output], f: &dyn Fn(&Output) -> &Vec<f64>, scale: f64| {
            let v = mean_profile(outputs, f);
            Series::line(
                label,
                heights
                    .iter()
                    .zip(&v)
                    .map(|(h, x)| (x * scale, h * 100.0))
                    .collect(),
            )
        };
    let mut flux_y = Chart::new("horizontal mass flux", "M_h [kg/m²/s]", "height [cm]")
        .with(profile(
            "developing",
            &developing,
            &|o| &o.profiles.flux_h,
            1.0,
        ))
        .with(profile("steady", &steady, &|o| &o.profiles.flux_h, 1.0));
    flux_y.x_log = true;
    let qm_y = Chart::new("charge-to-mass ratio", "q/m [µC/kg]", "height [cm]")
        .with(profile(
            "developing",
            &developing,
            &|o| &o.profiles.q_over_m,
            1e6,
        ))
        .with(profile("steady", &steady, &|o| &o.profiles.q_over_m, 1e6));
    let e_y = Chart::new("electric field E_y", "E_y [kV/m]", "height [cm]")
        .with(profile(
            "developing, x = L/2",
            &developing,
            &|o| &o.ey,
            1e-3,
        ))
        .with(profile("steady, x = L/2", &steady, &|o| &o.ey, 1e-3))
        .with(profile(
            "steady, x-averaged",
            &steady,
            &|o| &o.ey_mean,
            1e-3,
        ));
    let mut u_y = Chart::new("wind", "u [m/s]", "height [cm]")
        .with(profile("developing", &developing, &|o| &o.wind, 1.0))
        .with(profile("steady", &steady, &|o| &o.wind, 1.0));
    u_y.y_log = true;
    out.write_bytes(
        "profiles.svg",
        super::render(&[flux_y, qm_y, e_y, u_y], 2, (1300, 1000))?.as_bytes(),
    )?;
    Ok(())
}
