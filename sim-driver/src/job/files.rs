//! The files of a run: `series.csv` and `profiles.csv` (its tables), `summary.json`, the
//! snapshots, and the seam through which a caller draws its charts ([`Charts`]).

use serde_json::json;

use super::{LoopState, PROFILE_HEADER, RunReport, SERIES_HEADER};
use crate::Result;
use crate::output::OutDir;
use crate::saltation::observe::e_folding_height;
use crate::saltation::steady::LastToSettle;
use crate::saltation::{Output, Simulation};
use crate::scene::SceneParams;

/// What a run's charts are drawn from: its scene, its rows and outputs, its steady values.
pub struct RunView<'a> {
    /// The run's scene.
    pub params: &'a SceneParams,
    /// Its rows and outputs.
    pub state: &'a LoopState,
    /// Its steady values.
    pub report: &'a RunReport,
    /// Simulated time at the end (or the pause) (s).
    pub t_end: f64,
}

impl RunView<'_> {
    /// The outputs of the developing flow: the first steady window.
    pub fn developing(&self) -> Vec<&Output> {
        let window = self.params.run.steady_window;
        self.state
            .outputs
            .iter()
            .filter(|o| o.t <= window + 1e-12)
            .collect()
    }

    /// The outputs of the steady windows (or of the last window if the run did not settle).
    pub fn steady(&self) -> Vec<&Output> {
        let window = self.params.run.steady_window;
        let from = self
            .report
            .steady_since
            .unwrap_or((self.t_end - window).max(0.0));
        self.state
            .outputs
            .iter()
            .filter(|o| o.t > from + 1e-12)
            .collect()
    }

    /// The heights of the profile bins (m) (none before the first output).
    pub fn heights(&self) -> Vec<f64> {
        self.state
            .outputs
            .first()
            .map(|o| o.profiles.heights.clone())
            .unwrap_or_default()
    }
}

/// Draws a run's charts (`series.svg`, `profiles.svg`) into its folder. The plotting lives
/// outside this crate (the `studies` crate has the one the binary uses); a caller that wants no
/// charts passes `&|_, _| Ok(())`.
pub type Charts = dyn Fn(&RunView<'_>, &OutDir) -> Result<(), ChartError> + Sync;

/// The error of a caller's [`Charts`]: any error, as this crate does not know the plotting
/// crate's (it reaches the caller as [`crate::Error::Charts`], message and causes unchanged).
pub type ChartError = Box<dyn std::error::Error + Send + Sync>;

/// Shortest text that reads back to the same number (no long decimal expansions of tiny values).
pub fn num(x: f64) -> String {
    if x == 0.0 || !x.is_finite() || (1e-3..1e6).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// `snapshots/particles_<t>.csv` and `.vtk` (ParaView opens the VTK; pandas the CSV).
pub(crate) fn write_snapshot(dir: &OutDir, sim: &Simulation, t: f64) -> Result<()> {
    let name = format!("particles_{t:08.4}");
    dir.write_csv(
        &format!("{name}.csv"),
        &["x_m", "y_m", "r_m", "vx_m_s", "vy_m_s", "q_C", "airborne"],
        |w| {
            for (x, r, v, q, airborne) in sim.particles() {
                w.write_record(&[
                    num(x.x),
                    num(x.y),
                    num(r),
                    num(v.x),
                    num(v.y),
                    num(q),
                    u8::from(airborne).to_string(),
                ])?;
            }
            Ok(())
        },
    )?;
    dir.write_bytes(
        &format!("{name}.vtk"),
        crate::vtk::particles(sim.particles(), t).as_bytes(),
    )?;
    Ok(())
}

/// Means of the profile columns over a set of outputs.
pub fn mean_profile(outputs: &[&Output], f: impl Fn(&Output) -> &Vec<f64>) -> Vec<f64> {
    let Some(first) = outputs.first() else {
        return Vec::new();
    };
    let n = f(first).len();
    (0..n)
        .map(|k| {
            let v: Vec<f64> = outputs
                .iter()
                .map(|o| f(o)[k])
                .filter(|x| x.is_finite())
                .collect();
            if v.is_empty() {
                f64::NAN
            } else {
                v.iter().sum::<f64>() / v.len() as f64
            }
        })
        .collect()
}

/// The column of `series.csv` for q/m at output height `h` (m), e.g. `q_over_m_0.05m_C_kg`.
pub fn q_over_m_column(h: f64) -> String {
    format!("q_over_m_{}m_C_kg", num(h))
}

/// The columns of `series.csv` and `profiles.csv` for q/m in the size classes of the diameter
/// `edges` (m):
/// `q_over_m_d_lt_<e1>m_C_kg`, `q_over_m_d_<e1>_<e2>m_C_kg`, ..., `q_over_m_d_ge_<ek>m_C_kg`
/// (one column, `q_over_m_d_all_C_kg`, without edges).
pub fn size_class_columns(edges: &[f64]) -> Vec<String> {
    if edges.is_empty() {
        return vec!["q_over_m_d_all_C_kg".into()];
    }
    let mut c = vec![format!("q_over_m_d_lt_{}m_C_kg", num(edges[0]))];
    c.extend(
        edges
            .windows(2)
            .map(|w| format!("q_over_m_d_{}_{}m_C_kg", num(w[0]), num(w[1]))),
    );
    c.push(format!(
        "q_over_m_d_ge_{}m_C_kg",
        num(edges[edges.len() - 1])
    ));
    c
}

/// `series.csv` and `profiles.csv` from the rows so far.
pub(crate) fn write_tables(params: &SceneParams, out: &OutDir, state: &LoopState) -> Result<()> {
    let mut header: Vec<String> = SERIES_HEADER.iter().map(|s| s.to_string()).collect();
    header.extend(params.field.heights().iter().map(|h| q_over_m_column(*h)));
    header.extend(size_class_columns(&params.size_class_edges()));
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    out.write_csv("series.csv", &header, |w| {
        for r in &state.series {
            let mut record = vec![
                num(r.t),
                num(r.airborne),
                num(r.flux),
                num(r.q_over_m),
                num(r.ey_ref),
                num(r.u_ref),
                num(r.awake),
                num(r.wall_s),
            ];
            record.extend(r.q_over_m_heights.iter().map(|q| num(*q)));
            record.extend(r.q_over_m_sizes.iter().map(|q| num(*q)));
            w.write_record(&record)?;
        }
        Ok(())
    })?;
    let mut profile_header: Vec<String> = PROFILE_HEADER.iter().map(|s| s.to_string()).collect();
    profile_header.extend(size_class_columns(&params.size_class_edges()));
    let profile_header: Vec<&str> = profile_header.iter().map(String::as_str).collect();
    out.write_csv("profiles.csv", &profile_header, |w| {
        for o in &state.outputs {
            let p = &o.profiles;
            for k in 0..p.heights.len() {
                let mut record = vec![
                    num(o.t),
                    num(p.heights[k]),
                    num(p.flux_h[k]),
                    num(p.flux_v[k]),
                    num(p.q_over_m[k]),
                    num(o.ex[k]),
                    num(o.ey[k]),
                    num(o.wind[k]),
                    num(p.airborne[k]),
                    num(p.flux_up[k]),
                    num(p.q_over_m_per_volume[k]),
                    num(o.ey_mean[k]),
                ];
                record.extend(p.q_over_m_sizes.iter().map(|c| num(c[k])));
                w.write_record(&record)?;
            }
        }
        Ok(())
    })?;
    Ok(())
}

/// Every file of a run at its end (or at a pause): the tables, `summary.json`, and the charts
/// `charts` draws.
pub fn write_outputs(
    params: &SceneParams,
    sim: &Simulation,
    out: &OutDir,
    state: &LoopState,
    report: &RunReport,
    charts: &Charts,
) -> Result<()> {
    write_tables(params, out, state)?;
    let wall_s = state.wall_s();
    let view = RunView {
        params,
        state,
        report,
        t_end: sim.time(),
    };
    let steady = view.steady();
    let heights = view.heights();
    let flux_steady = mean_profile(&steady, |o| &o.profiles.flux_h);
    let saltation_height = e_folding_height(&heights, &flux_steady);

    let c = sim.counters();
    let summary = json!({
        "command": "run",
        "scene": params.scene.to_json(),
        "n_grains": sim.bed().len(),
        "bed_model": params.bed_model.model,
        "splash_coverage": sim.bed().splash_coverage(),
        "mean_diameter_m": sim.mean_diameter(),
        "steady": report.steady_since.is_some(),
        "t_steady_s": report.steady_since,
        "steady_last": state.steady_last.map(LastToSettle::name),
        "window_means": {
            "window_s": params.run.steady_window,
            "flux_kg_m_s": state.steady.window_means(),
            "q_over_m_C_kg": state.steady.q_over_m_means(),
        },
        "t_end_s": sim.time(),
        "bed_surface_m": sim.surface(),
        "flux_kg_m_s": report.flux,
        "q_over_m_C_kg": report.q_over_m,
        "q_over_m_heights_C_kg": report.q_over_m_heights,
        "size_class_edges_m": params.size_class_edges(),
        "q_over_m_sizes_C_kg": report.q_over_m_sizes,
        "saltation_height_m": saltation_height,
        "e_heights_m": params.field.heights(),
        "ey_V_m": report.ey,
        "ex_V_m": report.ex,
        "wall_s": wall_s,
        "stage_wall_s": sim.stage_times(),
        "particle_steps": c.particle_steps,
        "particle_steps_per_s": c.particle_steps as f64 / wall_s.max(1e-9),
        "flight_steps": c.flight_steps,
        "dem_substeps": c.substeps,
        "bed_impacts": c.bed_impacts,
        "airborne_collisions": c.airborne_collisions,
        "lift_offs": c.lift_offs,
        "rests": c.rests,
        "drag_impulse_grains_N_s_m": c.drag_impulse_grains,
        "drag_impulse_air_N_s_m": c.drag_impulse_air,
        "electric_impulse_N_s_m": c.electric_impulse,
        "contact_impulse_N_s_m": c.contact_impulse,
        "momentum_slept_N_s_m": c.momentum_slept,
        "far_field_impulse_N_s_m": c.far_field_impulse,
        "surface_impulse_N_s_m": c.surface_impulse,
        "worst_overlap_ratio": c.worst_overlap_ratio,
        "charge_from_impacts_C": c.charge_from_impacts,
        "charge_neutralized_C": c.charge_neutralized,
        "charge_leaked_C": c.charge_leaked,
        "charge_exchanged_in_air_C": c.charge_exchanged_in_air,
        "charge_counters": sim.charge_counters(),
        "warnings": report.warnings,
    });
    out.write_json("summary.json", &summary)?;
    charts(&view, out).map_err(crate::Error::Charts)
}
