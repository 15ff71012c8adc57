//! Gathering: the finished points' results into `sweep.csv` (one row per grid cell: the mean and
//! the standard deviation over the seeds), `points.csv` (one row per point) and `sweep.svg`.
//!
//! The files are made from the points' `point.done` markers only, never from memory, so a sweep
//! run in one go, resumed, or run on a cluster and gathered writes the same bytes (wall times
//! aside).

use super::plan::Sweep;
use super::point::{PointResult, finished};
use crate::plot::{self, Chart, Series};
use crate::{Error, Result};
use sim_driver::job::{num, q_over_m_column};

/// Mean and sample standard deviation of the finite values (a q/m with no grain airborne is
/// undefined and left out), with how many there were.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stat {
    /// Mean (NaN without a finite value).
    pub mean: f64,
    /// Sample standard deviation, `√(Σ(x − mean)² / (n − 1))` (NaN for fewer than two values).
    pub sd: f64,
    /// Number of finite values.
    pub n: usize,
}

impl Stat {
    /// The statistics of `values`, summed in their order (seed order: reproducible).
    pub fn of(values: impl IntoIterator<Item = f64>) -> Self {
        let v: Vec<f64> = values.into_iter().filter(|x| x.is_finite()).collect();
        let n = v.len();
        if n == 0 {
            return Self {
                mean: f64::NAN,
                sd: f64::NAN,
                n,
            };
        }
        let mean = v.iter().sum::<f64>() / n as f64;
        let sd = if n >= 2 {
            (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
        } else {
            f64::NAN
        };
        Self { mean, sd, n }
    }

    /// Half-width of the error bar: two standard errors, `2 sd / √n` (NaN without a spread).
    pub fn two_standard_errors(&self) -> f64 {
        2.0 * self.sd / (self.n as f64).sqrt()
    }
}

/// The quantities of a point, as the columns of `sweep.csv` list them after `steady`.
fn quantities(r: &PointResult) -> Vec<f64> {
    let mut q = vec![r.flux, r.q_over_m];
    q.extend(&r.ey);
    q.extend(&r.q_over_m_heights);
    q
}

/// Column names of [`quantities`].
fn quantity_columns(heights: &[f64], with_heights_q: bool) -> Vec<String> {
    let mut c = vec!["flux_kg_m_s".to_string(), "q_over_m_C_kg".into()];
    c.extend(heights.iter().map(|h| format!("ey_{h}_V_m")));
    if with_heights_q {
        c.extend(heights.iter().map(|h| q_over_m_column(*h)));
    }
    c
}

/// The value columns: `value`, then `value2` for a grid.
fn value_columns(sweep: &Sweep) -> Vec<String> {
    (0..sweep.plan.axes.len())
        .map(|k| {
            if k == 0 {
                "value".to_string()
            } else {
                format!("value{}", k + 1)
            }
        })
        .collect()
}

/// Writes `points.csv`: one row per point (index, values, seed, folder, then its results, empty
/// while it is not finished).
pub fn write_points_csv(
    sweep: &Sweep,
    heights: &[f64],
    results: &[Option<PointResult>],
) -> Result<()> {
    let mut header = vec!["index".to_string()];
    header.extend(value_columns(sweep));
    header.extend(["seed".to_string(), "folder".into(), "steady".into()]);
    header.extend(quantity_columns(heights, true));
    header.extend(["t_end_s".to_string(), "wall_s".into()]);
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    let blank = header.len() - 3 - sweep.plan.axes.len();
    sweep.dir.write_csv("points.csv", &header, |w| {
        for (p, r) in sweep.points.iter().zip(results) {
            let mut row = vec![p.index.to_string()];
            row.extend(p.values.iter().cloned());
            row.extend([p.seed.to_string(), p.folder.clone()]);
            match r {
                Some(r) => {
                    row.push(r.steady.to_string());
                    row.extend(quantities(r).into_iter().map(num));
                    row.extend([num(r.t_end), num(r.wall_s)]);
                }
                None => row.extend(std::iter::repeat_n(String::new(), blank)),
            }
            w.write_record(&row)?;
        }
        Ok(())
    })?;
    Ok(())
}

/// Writes `sweep.csv`. Without seeds, the columns of a one-run-per-value sweep:
/// `value[,value2],steady,flux_kg_m_s,q_over_m_C_kg,ey_<h>_V_m...,t_end_s,wall_s`; with seeds,
/// `seeds`, `steady` (how many seeds became steady), and every quantity (q/m at the output
/// heights too) as its mean with its `_sd` beside it, then the mean `t_end_s` and `wall_s`.
fn write_sweep_csv(sweep: &Sweep, heights: &[f64], results: &[PointResult]) -> Result<()> {
    let per_cell = sweep.plan.seeds_per_cell();
    let legacy = sweep.plan.legacy();
    let mut header = value_columns(sweep);
    if legacy {
        header.push("steady".into());
        header.extend(quantity_columns(heights, false));
    } else {
        header.extend(["seeds".to_string(), "steady".into()]);
        for c in quantity_columns(heights, true) {
            let sd = format!("{c}_sd");
            header.extend([c, sd]);
        }
    }
    header.extend(["t_end_s".to_string(), "wall_s".into()]);
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    sweep.dir.write_csv("sweep.csv", &header, |w| {
        for cell in 0..sweep.plan.cells() {
            let group = &results[cell * per_cell..(cell + 1) * per_cell];
            let mut row = sweep.plan.cell_values(cell);
            if legacy {
                // One run per cell: its values, written as a sweep always wrote them.
                let r = &group[0];
                row.push(r.steady.to_string());
                row.extend([r.flux.to_string(), r.q_over_m.to_string()]);
                row.extend(r.ey.iter().map(f64::to_string));
                row.extend([r.t_end.to_string(), r.wall_s.to_string()]);
            } else {
                row.push(per_cell.to_string());
                row.push(group.iter().filter(|r| r.steady).count().to_string());
                let q: Vec<Vec<f64>> = group.iter().map(quantities).collect();
                for k in 0..q[0].len() {
                    let s = Stat::of(q.iter().map(|v| v[k]));
                    row.extend([num(s.mean), num(s.sd)]);
                }
                row.push(num(Stat::of(group.iter().map(|r| r.t_end)).mean));
                row.push(num(Stat::of(group.iter().map(|r| r.wall_s)).mean));
            }
            w.write_record(&row)?;
        }
        Ok(())
    })?;
    Ok(())
}

/// `sweep.svg`: the field at each output height, q/m and the flux against the first parameter
/// (its values if they are all numbers, else their positions in `--values`); one line per value
/// of the second parameter; with seeds, the means with error bars of ±2 standard errors.
fn write_svg(sweep: &Sweep, heights: &[f64], results: &[PointResult]) -> Result<()> {
    let plan = &sweep.plan;
    let per_cell = plan.seeds_per_cell();
    let first = &plan.axes[0];
    let numeric: Option<Vec<f64>> = first.values.iter().map(|v| v.parse().ok()).collect();
    let (x, x_label) = match numeric {
        Some(x) => (x, first.param.clone()),
        None => (
            (0..first.values.len()).map(|i| i as f64).collect(),
            format!("{} (position in --values)", first.param),
        ),
    };
    let n2 = plan.axes.get(1).map_or(1, |a| a.values.len());
    // Statistics of quantity `k` (as in `quantities`) in cell (i, j).
    let stat = |i: usize, j: usize, k: usize| {
        let cell = i * n2 + j;
        Stat::of(
            results[cell * per_cell..(cell + 1) * per_cell]
                .iter()
                .map(|r| quantities(r)[k]),
        )
    };
    let series = |label: String, j: usize, k: usize, scale: f64| {
        let stats: Vec<Stat> = (0..x.len()).map(|i| stat(i, j, k)).collect();
        let s = Series::line_points(
            label,
            x.iter()
                .zip(&stats)
                .map(|(x, s)| (*x, s.mean * scale))
                .collect(),
        );
        if plan.seeds.is_some() {
            s.with_errors(
                stats
                    .iter()
                    .map(|s| s.two_standard_errors() * scale.abs())
                    .collect(),
            )
        } else {
            s
        }
    };
    let line_label = |j: usize, single: &str| match plan.axes.get(1) {
        Some(a) => format!("{} = {}", a.param, a.values[j]),
        None => single.to_string(),
    };
    let suffix = match plan.seeds {
        Some(n) => format!(" (mean ± 2 s.e., {n} seeds)"),
        None => String::new(),
    };
    let (ey0, qm, flux) = (2, 1, 0);
    let mut charts = Vec::new();
    if plan.axes.len() == 1 {
        let mut field = Chart::new(
            format!("steady field E_y{suffix}"),
            x_label.as_str(),
            "E_y [kV/m]",
        );
        for (h, height) in heights.iter().enumerate() {
            let label = format!("{} cm", plot::short(height * 100.0));
            field = field.with(series(label, 0, ey0 + h, 1e-3));
        }
        charts.push(field);
    } else {
        for (h, height) in heights.iter().enumerate() {
            let mut field = Chart::new(
                format!(
                    "steady field E_y at {} cm{suffix}",
                    plot::short(height * 100.0)
                ),
                x_label.as_str(),
                "E_y [kV/m]",
            );
            for j in 0..n2 {
                field = field.with(series(line_label(j, ""), j, ey0 + h, 1e-3));
            }
            charts.push(field);
        }
    }
    let mut q = Chart::new(
        format!("steady charge-to-mass ratio{suffix}"),
        x_label.as_str(),
        "q/m [µC/kg]",
    );
    let mut f = Chart::new(
        format!("steady flux{suffix}"),
        x_label.as_str(),
        "Q [kg/m/s]",
    );
    for j in 0..n2 {
        q = q.with(series(line_label(j, "Σq/Σm, airborne"), j, qm, 1e6));
        f = f.with(series(line_label(j, "Q"), j, flux, 1.0));
    }
    // The field first, then q/m and the flux, as a one-parameter sweep always drew them.
    charts.push(q);
    charts.push(f);
    let rows = charts.len().div_ceil(3) as u32;
    sweep.dir.write_bytes(
        "sweep.svg",
        plot::render(&charts, 3, (1600, 520 * rows))?.as_bytes(),
    )?;
    Ok(())
}

/// Collects every point's results into `sweep.csv`, `points.csv` and `sweep.svg`. If a point is
/// not finished, nothing is written and the error names the open points.
pub fn gather(sweep: &Sweep) -> Result<()> {
    let found: Vec<Option<PointResult>> = sweep.points.iter().map(|p| finished(sweep, p)).collect();
    let missing: Vec<String> = sweep
        .points
        .iter()
        .zip(&found)
        .filter(|(_, r)| r.is_none())
        .map(|(p, _)| {
            let state = if sweep.folder(p).join(sim_driver::job::CHECKPOINT).is_file() {
                "has a checkpoint"
            } else {
                "not started"
            };
            format!("{} in {}: {state}", p.describe(&sweep.plan), p.folder)
        })
        .collect();
    if !missing.is_empty() {
        let indices = sweep
            .points
            .iter()
            .zip(&found)
            .filter(|(_, r)| r.is_none())
            .map(|(p, _)| p.index)
            .collect();
        return Err(Error::Unfinished {
            open: missing,
            total: sweep.points.len(),
            dir: sweep.dir.path().to_path_buf(),
            indices,
        });
    }
    let results: Vec<PointResult> = found.into_iter().flatten().collect();
    let heights = sweep.points[0]
        .params(&sweep.plan)?
        .field
        .heights()
        .to_vec();
    write_points_csv(
        sweep,
        &heights,
        &results.iter().cloned().map(Some).collect::<Vec<_>>(),
    )?;
    write_sweep_csv(sweep, &heights, &results)?;
    write_svg(sweep, &heights, &results)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_and_sample_deviation_skip_undefined_values() {
        let s = Stat::of([1.0, 2.0, f64::NAN, 3.0]);
        assert_eq!((s.mean, s.n), (2.0, 3));
        assert!((s.sd - 1.0).abs() < 1e-15);
        assert!((s.two_standard_errors() - 2.0 / 3f64.sqrt()).abs() < 1e-15);
        let one = Stat::of([4.0]);
        assert_eq!(one.mean, 4.0);
        assert!(one.sd.is_nan() && one.two_standard_errors().is_nan());
        assert!(Stat::of([f64::NAN]).mean.is_nan());
    }
}
