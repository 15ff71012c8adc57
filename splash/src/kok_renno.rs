//! [`KokRenno`]: the splash function of COMSALT (Kok & Renno 2009, J. Geophys. Res. 114, D17204),
//! as its author's code implements it (`jfkok/COMSALT`, commit 1031ed8, files named below), in
//! the 2D (x–z) form COMSALT itself uses; and the same forms with constants fitted to a measured
//! [`SplashTable`].
//!
//! Per impact of speed `v` by a grain of diameter `D_imp` on a bed of mean diameter `D̄`:
//!
//! - **rebound** with probability `P = B (1 − exp(−γ v))`, `B = 0.96`, `γ = 1 s/m`
//!   (`load_parameters.m` l. 13–14, after Anderson & Haff 1991); independent of the angle;
//! - **rebound speed** `α_R v`, where the kept energy fraction `α_R²` is normal with mean 0.45 and
//!   standard deviation 0.22, clipped to [0.01, 0.999] (`bounce_trajectory.m` l. 19); the
//!   **rebound angle** from the horizontal is exponential with mean 40°, clipped to [1°, 179°]
//!   (above 90°: backward; l. 10–18);
//! - **ejecta**, whether or not the impactor rebounds: `N = a v/√(g D̄) · D_imp Σ_s f_s/D_s` with
//!   `a = 0.02` and `f_s` the bed's mass fractions (`saltation_trajectory.m` l. 263; for one size,
//!   `a v/√(gD) · D_imp/D`), rounded up or down at random to an integer with the fraction as the
//!   probability; none if the impactor stays and `N < 1` (l. 264–266); each ejectum's size drawn
//!   with the weights `f_s/D_s` (l. 267–283);
//! - **ejecta speeds** exponential with mean `(α_ej/a) √(g D̄)`, `α_ej = 0.4 (1 − α_R)` (the
//!   momentum share of the ejecta; `α_R = 0` if the impactor stays), i.e. `20 (1 − α_R) √(g D̄)`
//!   (l. 259–260, 285–288); **ejecta angles** exponential with mean 50° from the horizontal,
//!   clipped to [1°, 179°] (`init_cond.m` l. 43–51);
//! - **a cap**: the rebound's and the ejecta's momenta (summed as speeds times masses, as COMSALT
//!   does) may not exceed the impact's, nor their kinetic energies its (l. 289–316). COMSALT lowers
//!   the ejecta's speeds one at a time until both hold; here all ejecta speeds are scaled by the
//!   one factor that makes both hold, which gives the same totals with one pass and no iteration
//!   limit (COMSALT stops with an error after 1000).
//!
//! The impactor's contact (for charging): one, with a bed grain drawn by number from the bed, at
//! the normal approach speed of a random impact parameter ([`crate::normal_speed_at_impact_parameter`]).
//!
//! What 2D changes: nothing in the forms (COMSALT is 2D); a 2D grain stands for a row of grains
//! across the wind in the driver, as in the DEM bed.

use std::f64::consts::PI;

use glam::DVec2;
use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::{Contact, Coverage, Ejectum, Impact, Outcome, SplashFunction, SplashTable};

/// The constants of the Kok & Renno forms.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct KokRennoParams {
    /// `B`: the rebound probability at high speed.
    pub rebound_max: f64,
    /// `γ` [s/m]: the rebound probability's rise with speed.
    pub rebound_rate: f64,
    /// Mean of the kept energy fraction `α_R²`.
    pub energy_fraction_mean: f64,
    /// Standard deviation of `α_R²`.
    pub energy_fraction_sd: f64,
    /// Mean rebound angle from the horizontal (degrees) (exponential distribution).
    pub rebound_angle_mean_deg: f64,
    /// `a`: ejecta per unit `v/√(g D̄)` (for an impactor of the bed's size).
    pub ejecta_per_speed: f64,
    /// The ejecta's share of the impact momentum per unit `(1 − α_R)` (COMSALT: 0.4).
    pub ejecta_momentum_share: f64,
    /// Mean ejecta angle from the horizontal (degrees) (exponential distribution).
    pub ejecta_angle_mean_deg: f64,
    /// Whether an impactor that stays in the bed ejects grains when `N < 1` (COMSALT: no; a
    /// fitted function: yes, since the fit is to the mean over all shots).
    pub stuck_impacts_eject: bool,
}

impl KokRennoParams {
    /// COMSALT's values (module docs).
    pub fn kok_renno_2009() -> Self {
        Self {
            rebound_max: 0.96,
            rebound_rate: 1.0,
            energy_fraction_mean: 0.45,
            energy_fraction_sd: 0.22,
            rebound_angle_mean_deg: 40.0,
            ejecta_per_speed: 0.02,
            ejecta_momentum_share: 0.4,
            ejecta_angle_mean_deg: 50.0,
            stuck_impacts_eject: false,
        }
    }

    /// The same forms fitted to a measured table (`gravity` [m/s²]):
    /// - `B`, `γ`: least squares of `B (1 − e^{−γv})` on the rebound fraction of each grid speed
    ///   (all angles pooled: the form has no angle), `γ` scanned over 0.05–50 s/m in 1 % steps,
    ///   `B` for each `γ` in closed form, clipped to [0, 1];
    /// - the mean and standard deviation of `α_R² = (|v_out|/|v_in|)²` over the rebounds;
    /// - the mean rebound and ejecta angles over the rebounds and the ejecta (the exponential's
    ///   mean is the sample mean: its maximum-likelihood estimate);
    /// - `a`: least squares through the origin of the ejecta per shot on `v/√(g D̄)`;
    /// - the momentum share: the mean ejecta speed over `√(g D̄) · (1 − α_R)` averaged over the
    ///   shots that ejected, times `a` (so that the mean speed formula reproduces the table's).
    ///
    /// Quantities the table has no sample of (no rebound, no ejecta) keep COMSALT's values.
    pub fn fitted(table: &SplashTable, gravity: f64) -> Self {
        let mut p = Self {
            stuck_impacts_eject: true,
            ..Self::kok_renno_2009()
        };
        let sqrt_gd = (gravity * table.mean_diameter).sqrt();
        // Rebound probability per speed.
        let per_speed: Vec<(f64, f64)> = table
            .speeds
            .iter()
            .map(|&v| {
                let shots: Vec<_> = table.shots.iter().filter(|s| s.speed == v).collect();
                let f = shots.iter().filter(|s| s.rebound.is_some()).count() as f64
                    / shots.len().max(1) as f64;
                (v, f)
            })
            .collect();
        let mut best = (f64::INFINITY, p.rebound_max, p.rebound_rate);
        let mut gamma = 0.05;
        while gamma <= 50.0 {
            let basis: Vec<f64> = per_speed
                .iter()
                .map(|(v, _)| 1.0 - (-gamma * v).exp())
                .collect();
            let num: f64 = basis.iter().zip(&per_speed).map(|(b, (_, f))| b * f).sum();
            let den: f64 = basis.iter().map(|b| b * b).sum();
            let b = if den > 0.0 {
                (num / den).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let sse: f64 = basis
                .iter()
                .zip(&per_speed)
                .map(|(x, (_, f))| (b * x - f).powi(2))
                .sum();
            if sse < best.0 {
                best = (sse, b, gamma);
            }
            gamma *= 1.01;
        }
        (p.rebound_max, p.rebound_rate) = (best.1, best.2);
        // Rebound energy fraction and angle.
        let rebounds: Vec<(f64, f64)> = table
            .shots
            .iter()
            .filter_map(|s| s.rebound.map(|u| (s.speed, u)))
            .map(|(v, u)| (u.length_squared() / (v * v), u.y.atan2(u.x).to_degrees()))
            .collect();
        if rebounds.len() > 1 {
            let n = rebounds.len() as f64;
            let mean = rebounds.iter().map(|r| r.0).sum::<f64>() / n;
            let var = rebounds.iter().map(|r| (r.0 - mean).powi(2)).sum::<f64>() / (n - 1.0);
            p.energy_fraction_mean = mean;
            p.energy_fraction_sd = var.sqrt();
            p.rebound_angle_mean_deg = rebounds.iter().map(|r| r.1).sum::<f64>() / n;
        }
        // Ejecta number.
        let (sxy, sxx) = table.shots.iter().fold((0.0, 0.0), |(a, b), s| {
            let x = s.speed / sqrt_gd * (2.0 * s.radius / table.mean_diameter);
            (a + x * s.ejecta.len() as f64, b + x * x)
        });
        if sxx > 0.0 {
            p.ejecta_per_speed = sxy / sxx;
        }
        // Ejecta speeds and angles.
        let ejecta: Vec<&Ejectum> = table.shots.iter().flat_map(|s| &s.ejecta).collect();
        let kept: Vec<f64> = table
            .shots
            .iter()
            .filter(|s| !s.ejecta.is_empty())
            .map(|s| 1.0 - s.rebound.map_or(0.0, |u| u.length() / s.speed).min(1.0))
            .collect();
        if !ejecta.is_empty() && p.ejecta_per_speed > 0.0 {
            let n = ejecta.len() as f64;
            let mean_speed = ejecta.iter().map(|e| e.velocity.length()).sum::<f64>() / n;
            let mean_kept = kept.iter().sum::<f64>() / kept.len().max(1) as f64;
            if mean_kept > 0.0 {
                p.ejecta_momentum_share = mean_speed / (sqrt_gd * mean_kept) * p.ejecta_per_speed;
            }
            p.ejecta_angle_mean_deg = ejecta
                .iter()
                .map(|e| e.velocity.y.atan2(e.velocity.x).to_degrees())
                .sum::<f64>()
                / n;
        }
        p
    }
}

/// The Kok & Renno splash function on a bed.
#[derive(Clone, Debug)]
pub struct KokRenno {
    params: KokRennoParams,
    name: &'static str,
    /// `√(g D̄)` [m/s].
    sqrt_gd: f64,
    /// Mean diameter D̄ (m).
    mean_diameter: f64,
    /// Bed radii (a sample, by number) (m).
    bed_radii: Vec<f64>,
    /// Cumulative weights `f_s/D_s ∝ r²` of the bed radii, for the ejecta's sizes.
    ejecta_weights: Vec<f64>,
    /// `D̄ Σ_s f_s/D_s` (1 for one size).
    size_factor: f64,
}

/// Exponentially distributed angle with `mean` degrees, clipped to [1°, 179°] (COMSALT).
fn exponential_angle(mean: f64, rng: &mut ChaCha8Rng) -> f64 {
    let u: f64 = rng.random();
    (-mean * (1.0 - u).ln()).clamp(1.0, 179.0)
}

impl KokRenno {
    /// On a bed of the grains `bed_radii` (m) (a number sample, e.g. the generated bed's), under
    /// `gravity` [m/s²]; `name` for logs ("kok-renno-2009", "fitted").
    pub fn new(
        params: KokRennoParams,
        bed_radii: Vec<f64>,
        gravity: f64,
        name: &'static str,
    ) -> Self {
        let n = bed_radii.len().max(1) as f64;
        let mean_diameter = 2.0 * bed_radii.iter().sum::<f64>() / n;
        let (s2, s3) = bed_radii
            .iter()
            .fold((0.0, 0.0), |(a, b), r| (a + r * r, b + r * r * r));
        // Σ_s f_s / D_s with f_s ∝ r³: Σ r³/(2r) / Σ r³.
        let size_factor = if s3 > 0.0 {
            mean_diameter * s2 / (2.0 * s3)
        } else {
            1.0
        };
        let mut acc = 0.0;
        let ejecta_weights = bed_radii
            .iter()
            .map(|r| {
                acc += r * r;
                acc
            })
            .collect();
        Self {
            params,
            name,
            sqrt_gd: (gravity * mean_diameter).sqrt(),
            mean_diameter,
            bed_radii,
            ejecta_weights,
            size_factor,
        }
    }

    /// The constants.
    pub fn params(&self) -> &KokRennoParams {
        &self.params
    }

    fn ejectum_radius(&self, rng: &mut ChaCha8Rng) -> f64 {
        let total = *self.ejecta_weights.last().unwrap_or(&0.0);
        if total <= 0.0 {
            return 0.5 * self.mean_diameter;
        }
        let u = rng.random::<f64>() * total;
        let k = self.ejecta_weights.partition_point(|w| *w <= u);
        self.bed_radii[k.min(self.bed_radii.len() - 1)]
    }
}

impl SplashFunction for KokRenno {
    fn splash(&self, impact: &Impact, rng: &mut ChaCha8Rng) -> Outcome {
        let p = &self.params;
        let v = impact.speed;
        let m_imp = impact.radius.powi(3);
        let rebounds = rng.random::<f64>() < p.rebound_max * (1.0 - (-p.rebound_rate * v).exp());
        let (rebound, alpha_r) = if rebounds {
            // Box–Muller for the normal energy fraction.
            let (u1, u2): (f64, f64) = (rng.random(), rng.random());
            let z = (-2.0 * (1.0 - u1).ln()).sqrt() * (2.0 * PI * u2).cos();
            let alpha = (p.energy_fraction_mean + p.energy_fraction_sd * z)
                .clamp(0.01, 0.999)
                .sqrt();
            let angle = exponential_angle(p.rebound_angle_mean_deg, rng).to_radians();
            (
                Some(alpha * v * DVec2::new(angle.cos(), angle.sin())),
                alpha,
            )
        } else {
            (None, 0.0)
        };
        let expected = p.ejecta_per_speed * v / self.sqrt_gd
            * (2.0 * impact.radius / self.mean_diameter)
            * self.size_factor;
        let mut n = expected.floor();
        if rng.random::<f64>() < expected - n {
            n += 1.0;
        }
        if !rebounds && expected < 1.0 && !p.stuck_impacts_eject {
            n = 0.0;
        }
        let mean_speed = p.ejecta_momentum_share * (1.0 - alpha_r) / p.ejecta_per_speed.max(1e-300)
            * self.sqrt_gd;
        let mut ejecta: Vec<Ejectum> = (0..n as usize)
            .map(|_| {
                let radius = self.ejectum_radius(rng);
                let u: f64 = rng.random();
                let speed = -mean_speed * (1.0 - u).ln();
                let angle = exponential_angle(p.ejecta_angle_mean_deg, rng).to_radians();
                Ejectum {
                    radius,
                    velocity: speed * DVec2::new(angle.cos(), angle.sin()),
                    dx: 0.0,
                    // Kok & Renno's function has no spin.
                    spin: 0.0,
                }
            })
            .collect();
        // The cap on momentum (as speeds) and energy, by one common factor on the ejecta speeds.
        let (out_p, out_e) = (m_imp * alpha_r * v, m_imp * (alpha_r * v).powi(2));
        let (ej_p, ej_e) = ejecta.iter().fold((0.0, 0.0), |(a, b), e| {
            let (m, s) = (e.radius.powi(3), e.velocity.length());
            (a + m * s, b + m * s * s)
        });
        let (in_p, in_e) = (m_imp * v, m_imp * v * v);
        let mut scale: f64 = 1.0;
        if ej_p > 0.0 && out_p + ej_p > in_p {
            scale = scale.min(((in_p - out_p) / ej_p).max(0.0));
        }
        if ej_e > 0.0 && out_e + ej_e > in_e {
            scale = scale.min(((in_e - out_e) / ej_e).max(0.0).sqrt());
        }
        if scale < 1.0 {
            ejecta.iter_mut().for_each(|e| e.velocity *= scale);
        }
        let partner = if self.bed_radii.is_empty() {
            0.5 * self.mean_diameter
        } else {
            self.bed_radii[rng.random_range(0..self.bed_radii.len())]
        };
        let s: f64 = rng.random();
        Outcome {
            rebound,
            rebound_spin: 0.0,
            ejecta,
            contacts: vec![Contact {
                normal_speed: crate::normal_speed_at_impact_parameter(v, s),
                partner_radius: partner,
            }],
            coverage: Coverage::Inside,
        }
    }

    fn name(&self) -> &'static str {
        self.name
    }
}

#[cfg(test)]
mod tests {
    use rand::SeedableRng;

    use super::*;

    fn comsalt() -> KokRenno {
        KokRenno::new(
            KokRennoParams::kok_renno_2009(),
            vec![1.25e-4; 10],
            9.8,
            "kok-renno-2009",
        )
    }

    fn impact(v: f64) -> Impact {
        Impact {
            speed: v,
            angle_deg: 12.0,
            radius: 1.25e-4,
            spin: 0.0,
        }
    }

    #[test]
    fn the_rebound_probability_and_the_ejecta_number_follow_the_published_forms() {
        let f = comsalt();
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let n = 20_000;
        for v in [0.5, 2.0] {
            let mut rebounds = 0;
            let mut ejecta = 0;
            for _ in 0..n {
                let o = f.splash(&impact(v), &mut rng);
                rebounds += usize::from(o.rebound.is_some());
                ejecta += o.ejecta.len();
            }
            let p = 0.96 * (1.0 - (-v).exp());
            let sd = (p * (1.0 - p) / n as f64).sqrt();
            let got = rebounds as f64 / n as f64;
            assert!((got - p).abs() < 4.0 * sd, "v = {v}: {got} against {p}");
            // Expected ejecta: a v/√(gD) (randomly rounded), except that a grain that stays
            // with N < 1 ejects nothing.
            let x = 0.02 * v / (9.8f64 * 2.5e-4).sqrt();
            let want = if x >= 1.0 { x } else { p * x };
            let got = ejecta as f64 / n as f64;
            // Each count is within 1 of its mean: variance ≤ ¼ + p(1 − p) x².
            let sd = ((0.25 + x * x) / n as f64).sqrt();
            assert!(
                (got - want).abs() < 4.0 * sd,
                "v = {v}: {got} against {want}"
            );
        }
    }

    #[test]
    fn no_outcome_carries_more_momentum_or_energy_than_the_impact() {
        let f = comsalt();
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        for k in 0..5000 {
            let v = 0.2 + 0.002 * k as f64;
            let o = f.splash(&impact(v), &mut rng);
            let m = 1.25e-4f64.powi(3);
            let (mut p, mut e) = (0.0, 0.0);
            if let Some(u) = o.rebound {
                p += m * u.length();
                e += m * u.length_squared();
            }
            for ej in &o.ejecta {
                let mj = ej.radius.powi(3);
                p += mj * ej.velocity.length();
                e += mj * ej.velocity.length_squared();
            }
            assert!(p <= m * v * (1.0 + 1e-12), "momentum at v = {v}");
            assert!(e <= m * v * v * (1.0 + 1e-12), "energy at v = {v}");
            let c = o.contacts[0];
            assert!(c.normal_speed <= v && c.normal_speed >= 0.0);
        }
    }

    #[test]
    fn the_fit_recovers_the_table_it_was_fitted_to() {
        // A table drawn from the published forms (with ejecta from every impact, as a fit
        // assumes): the fit must return their constants to within the sampling error.
        let params = KokRennoParams {
            stuck_impacts_eject: true,
            ..KokRennoParams::kok_renno_2009()
        };
        let f = KokRenno::new(params, vec![1.25e-4; 10], 9.8, "test");
        let speeds = vec![0.5, 1.0, 2.0, 4.0];
        let angles = vec![10.0, 30.0];
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        let mut shots = Vec::new();
        for &v in &speeds {
            for &a in &angles {
                for _ in 0..1500 {
                    let o = f.splash(
                        &Impact {
                            speed: v,
                            angle_deg: a,
                            radius: 1.25e-4,
                            spin: 0.0,
                        },
                        &mut rng,
                    );
                    shots.push(crate::TableShot {
                        speed: v,
                        angle_deg: a,
                        radius: 1.25e-4,
                        spin: 0.0,
                        rebound: o.rebound,
                        rebound_spin: o.rebound_spin,
                        ejecta: o.ejecta,
                        contacts: o.contacts,
                    });
                }
            }
        }
        let table =
            SplashTable::new(Default::default(), 2.5e-4, speeds, angles, 1500, shots, 0.0).unwrap();
        let fit = KokRennoParams::fitted(&table, 9.8);
        let want = params;
        assert!((fit.rebound_max - want.rebound_max).abs() < 0.03, "{fit:?}");
        assert!(
            (fit.rebound_rate / want.rebound_rate - 1.0).abs() < 0.1,
            "{fit:?}"
        );
        assert!(
            (fit.ejecta_per_speed / want.ejecta_per_speed - 1.0).abs() < 0.05,
            "{fit:?}"
        );
        // The clipping at [0.01, 0.999] and the cap move these a little off the constants.
        assert!(
            (fit.energy_fraction_mean - want.energy_fraction_mean).abs() < 0.05,
            "{fit:?}"
        );
        assert!(
            (fit.rebound_angle_mean_deg - want.rebound_angle_mean_deg).abs() < 3.0,
            "{fit:?}"
        );
        assert!(
            (fit.ejecta_angle_mean_deg - want.ejecta_angle_mean_deg).abs() < 3.0,
            "{fit:?}"
        );
    }
}
