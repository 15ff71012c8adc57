//! A run's steady values ([`summarize`]) and the warnings the loop adds at its end.

use crate::saltation::{Output, Simulation};
use crate::scene::SceneParams;

use super::LoopState;

/// A splash bed's impacts outside its table's range: drawn from the nearest condition (the
/// counts are in `summary.json` as `splash_coverage`), said here with the share of all impacts.
pub(crate) fn splash_coverage_warning(c: crate::bed_model::CoverageCounts) -> Option<String> {
    let outside = c.outside();
    if outside == 0 {
        return None;
    }
    let total = outside + c.inside;
    Some(format!(
        "{outside} of {total} impacts ({:.2} %) were outside the splash table and were drawn from its \
         nearest condition: {} faster than its fastest speed (rebound scaled to the impact speed), \
         {} slower than its slowest (no ejecta; a rebound too slow to clear the surface stays), \
         {} at an angle outside its angles; widen bed.splash.speeds / angles if the share matters",
        100.0 * outside as f64 / total as f64,
        c.above_speed,
        c.below_speed,
        c.outside_angle
    ))
}

/// The largest overlap (a fraction of the pair's summed radii) at which the stiffness study saw
/// no observable move (DESIGN section 3: the soft-spring warning's threshold comes from it).
/// `aeolian tradeoff --stage stiffness` (docs/tradeoff.md, 2026-12-17): at k_n = 600 N/m the
/// runs' largest overlap was 0.057 and the splash, flux, q/m, field and layer height stayed within
/// the noise of a 2 kN/m reference; at 200 N/m (0.099) q/m moved by 25 % (5 standard errors).
/// Until then the bound was DESIGN section 11's 5 %.
pub const SOFT_SPRING_BOUND: f64 = 0.06;

/// DESIGN section 11, soft springs: a warning when the largest overlap of the run exceeded
/// [`SOFT_SPRING_BOUND`] of the pair's summed radii, with the stiffness that would have kept it
/// there. At a given impact speed the peak overlap scales as `k^(-1/2)` for the linear law
/// (`δ = v √(m*/k)`) and as `E^(-2/5)` for Hertz (`δ ∝ (m* v² / E*)^(2/5)`), so the fix is the
/// stiffness times `(worst / bound)^2`, or the modulus times `(worst / bound)^(5/2)`.
pub fn soft_spring_warning(params: &SceneParams, worst_overlap_ratio: f64) -> Option<String> {
    const BOUND: f64 = SOFT_SPRING_BOUND;
    if worst_overlap_ratio <= BOUND {
        return None;
    }
    let excess = worst_overlap_ratio / BOUND;
    let fix = match &params.dem.config().normal_law {
        dem::NormalLawConfig::Linear => {
            format!(
                "raise dem.k_n from {} to at least {:.3e} N/m",
                params.dem.config().k_n,
                params.dem.config().k_n * excess.powi(2)
            )
        }
        dem::NormalLawConfig::Hertz(h) => format!(
            "raise dem.normal_law's youngs_modulus from {:.3e} to at least {:.3e} Pa",
            h.youngs_modulus,
            h.youngs_modulus * excess.powf(2.5)
        ),
    };
    Some(format!(
        "soft springs: the largest overlap reached {:.1}% of the sum of radii (more than {:.0}%): {fix}",
        100.0 * worst_overlap_ratio,
        100.0 * BOUND
    ))
}

/// The steady (or last-window) values of a run.
#[derive(Clone, Debug, Default)]
pub struct RunReport {
    /// Start of the steady windows, if steady.
    pub steady_since: Option<f64>,
    /// Flux [kg/m/s].
    pub flux: f64,
    /// Σq/Σm of the airborne grains [C/kg].
    pub q_over_m: f64,
    /// Σq/Σm of the airborne grains within ±1 bin of each output height [C/kg].
    pub q_over_m_heights: Vec<f64>,
    /// Σq/Σm of the airborne grains in each size class [C/kg].
    pub q_over_m_sizes: Vec<f64>,
    /// E_y at the output heights [V/m].
    pub ey: Vec<f64>,
    /// E_x at the output heights [V/m].
    pub ex: Vec<f64>,
    /// Warnings.
    pub warnings: Vec<String>,
}

/// Steady values: averages over the steady windows, else over the last window.
pub fn summarize(params: &SceneParams, sim: &Simulation, state: &LoopState) -> RunReport {
    let from = state
        .steady_since
        .unwrap_or((sim.time() - params.run.steady_window).max(0.0));
    let chosen: Vec<&Output> = state
        .outputs
        .iter()
        .filter(|o| o.t > from + 1e-12)
        .collect();
    let mean = |f: &dyn Fn(&Output) -> f64| {
        let v: Vec<f64> = chosen
            .iter()
            .map(|o| f(o))
            .filter(|x| x.is_finite())
            .collect();
        if v.is_empty() {
            f64::NAN
        } else {
            v.iter().sum::<f64>() / v.len() as f64
        }
    };
    // Σq/Σm over the whole period: each interval's ratio weighted by its airborne mass.
    let (mut q, mut m) = (0.0, 0.0);
    for o in &chosen {
        if o.profiles.q_over_m_total.is_finite() {
            q += o.profiles.q_over_m_total * o.profiles.airborne_mass;
            m += o.profiles.airborne_mass;
        }
    }
    let nh = params.field.heights().len();
    // Each interval's ratio weighted by its airborne mass, as for the total.
    type Columns = dyn Fn(&Output) -> (&[f64], &[f64]);
    let weighted = |k: usize, of: &Columns| {
        let (mut q, mut m) = (0.0, 0.0);
        for o in &chosen {
            let (r, w) = of(o);
            if r[k].is_finite() {
                q += r[k] * w[k];
                m += w[k];
            }
        }
        if m > 0.0 { q / m } else { f64::NAN }
    };
    let q_over_m_heights = (0..nh)
        .map(|k| weighted(k, &|o| (&o.q_over_m_heights, &o.airborne_mass_heights)))
        .collect();
    let q_over_m_sizes = (0..params.size_class_edges().len() + 1)
        .map(|k| weighted(k, &|o| (&o.q_over_m_sizes, &o.airborne_mass_sizes)))
        .collect();
    RunReport {
        q_over_m_heights,
        q_over_m_sizes,
        steady_since: state.steady_since,
        flux: mean(&|o| o.profiles.flux),
        q_over_m: if m > 0.0 { q / m } else { f64::NAN },
        ey: (0..nh).map(|k| mean(&|o| o.ey_heights[k])).collect(),
        ex: (0..nh).map(|k| mean(&|o| o.ex_heights[k])).collect(),
        warnings: state.warnings.clone(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::SceneSource;

    fn params(set: &[&str]) -> SceneParams {
        SceneSource {
            set: set.iter().map(|s| s.to_string()).collect(),
            ..SceneSource::default()
        }
        .params()
        .unwrap()
    }

    #[test]
    fn the_soft_spring_warning_names_the_stiffness_that_fixes_the_overlap() {
        let linear = params(&[]);
        assert_eq!(soft_spring_warning(&linear, SOFT_SPRING_BOUND), None);
        // Twice the bound: the linear overlap falls as k^(-1/2), so four times the 2 kN/m default.
        let warning = soft_spring_warning(&linear, 2.0 * SOFT_SPRING_BOUND).unwrap();
        assert!(
            warning.contains("from 2000 to at least 8.000e3 N/m"),
            "{warning}"
        );

        let hertz = params(&["dem.normal_law=Hertz(youngs_modulus: 1e8)"]);
        // Hertz: δ ∝ E^(-2/5), so 2^(5/2) = 5.657 times the modulus.
        let warning = soft_spring_warning(&hertz, 2.0 * SOFT_SPRING_BOUND).unwrap();
        assert!(
            warning.contains("from 1.000e8 to at least 5.657e8 Pa"),
            "{warning}"
        );
    }
}
