//! Aerodynamic drag on a grain (the draft's eq. 5, corrected: DESIGN section 4).
//!
//! `F_D = ½ ρ_a C_D π R² |u − v| (u − v)`, with the grain Reynolds number `Re = 2 R |u − v| / ν`
//! (the draft drops the `R`). Two drag laws:
//!
//! - **White** (the draft's): `C_D = 24/Re + 6/(1 + √Re) + 0.4`, White (1974), for smooth spheres,
//!   within a few percent of the standard drag curve for `Re < 2·10⁵`.
//! - **Cheng** (1997): `C_D = ((32/Re)^{2/3} + 1)^{3/2}`, fitted to natural sand grains, whose
//!   irregular shapes drag about 10–40 % more than spheres at the `Re ~ 10–100` of saltation.
//! - **SchillerNaumann** (Schiller & Naumann 1933): `C_D = 24/Re (1 + 0.15 Re^0.687)` up to
//!   `Re = 1000`, `0.44` above: the smooth-sphere law of most CFD–DEM codes, within about 5 % of the
//!   standard drag curve below `Re = 800` (Clift, Grace & Weber 1978).

use glam::DVec2;
use serde::{Deserialize, Serialize};

/// The drag coefficient law (`flight.drag_law`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum DragLaw {
    /// White (1974), the draft's eq. 5: smooth spheres.
    #[default]
    White,
    /// Cheng (1997): natural sand grains.
    Cheng,
    /// Schiller & Naumann (1933): smooth spheres, the CFD–DEM codes' law.
    SchillerNaumann,
}

/// White's drag coefficient of a sphere at Reynolds number `re > 0`.
pub fn drag_coefficient_white(re: f64) -> f64 {
    24.0 / re + 6.0 / (1.0 + re.sqrt()) + 0.4
}

/// Cheng's drag coefficient of a natural sand grain at Reynolds number `re > 0`.
pub fn drag_coefficient_cheng(re: f64) -> f64 {
    ((32.0 / re).powf(2.0 / 3.0) + 1.0).powf(1.5)
}

/// Schiller & Naumann's drag coefficient of a sphere at Reynolds number `re > 0`: the Stokes
/// drag with a correction up to `Re = 1000`, the Newton-regime constant 0.44 above (the two meet
/// within 0.4 % at 1000).
pub fn drag_coefficient_schiller_naumann(re: f64) -> f64 {
    if re <= 1000.0 {
        24.0 / re * (1.0 + 0.15 * re.powf(0.687))
    } else {
        0.44
    }
}

impl DragLaw {
    /// The drag coefficient at Reynolds number `re > 0`.
    pub fn coefficient(self, re: f64) -> f64 {
        match self {
            Self::White => drag_coefficient_white(re),
            Self::Cheng => drag_coefficient_cheng(re),
            Self::SchillerNaumann => drag_coefficient_schiller_naumann(re),
        }
    }

    /// The drag force (N) on a sphere of radius `radius` moving at `relative = u − v` through air
    /// of density `air_density` and kinematic viscosity `viscosity`. Zero at zero relative speed
    /// (where `C_D Re` stays finite: the Stokes limit `F = 6π μ R (u − v)` is approached smoothly).
    pub fn force(self, radius: f64, relative: DVec2, air_density: f64, viscosity: f64) -> DVec2 {
        let speed = relative.length();
        if speed == 0.0 {
            return DVec2::ZERO;
        }
        let re = 2.0 * radius * speed / viscosity;
        0.5 * air_density
            * self.coefficient(re)
            * std::f64::consts::PI
            * radius
            * radius
            * speed
            * relative
    }

    /// The drag relaxation time `τ_r = 4 D ρ_p / (3 C_D ρ_a |u − v|)` (s) of a grain of density
    /// `density` (the time over which drag changes its velocity appreciably; DESIGN section 4).
    pub fn relaxation_time(
        self,
        radius: f64,
        density: f64,
        relative_speed: f64,
        air_density: f64,
        viscosity: f64,
    ) -> f64 {
        let speed = relative_speed.max(1e-12);
        let re = 2.0 * radius * speed / viscosity;
        4.0 * 2.0 * radius * density / (3.0 * self.coefficient(re) * air_density * speed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn white_approaches_stokes_at_low_reynolds_and_a_constant_at_high() {
        // Stokes: C_D Re -> 24 (plus the 6/(1+√Re) Re correction, which vanishes as Re -> 0).
        let re = 1e-6;
        assert!((drag_coefficient_white(re) * re - 24.0).abs() < 1e-4);
        // Newton regime: 0.4 + 6/(1+√Re) + 24/Re -> 0.4.
        assert!((drag_coefficient_white(1e12) - 0.4).abs() < 1e-5);
    }

    #[test]
    fn cheng_drags_more_than_white_in_the_saltation_range() {
        for re in [10.0, 30.0, 100.0] {
            assert!(
                drag_coefficient_cheng(re) > drag_coefficient_white(re),
                "Re = {re}"
            );
        }
        // Stokes limit of Cheng: (32/Re)^{2/3·3/2} = 32/Re.
        let re = 1e-6;
        assert!((drag_coefficient_cheng(re) * re / 32.0 - 1.0).abs() < 1e-3);
    }

    #[test]
    fn schiller_naumann_has_the_stokes_limit_and_the_standard_curve() {
        // Stokes: C_D Re -> 24 (the correction 0.15 Re^0.687 vanishes).
        let re = 1e-6;
        assert!((drag_coefficient_schiller_naumann(re) * re / 24.0 - 1.0).abs() < 1e-4);
        // The standard drag curve of a sphere (Clift, Grace & Weber 1978, table 5.2): C_D = 1.09
        // at Re = 100 and 0.47 at Re = 1000; the law is within 5 % of it below Re = 800.
        assert!((drag_coefficient_schiller_naumann(100.0) / 1.09 - 1.0).abs() < 0.05);
        // Continuous to 0.4 % where it switches to the Newton-regime constant (0.4383 against 0.44).
        let below = drag_coefficient_schiller_naumann(1000.0);
        let above = drag_coefficient_schiller_naumann(1000.0 * (1.0 + 1e-12));
        assert!((below / above - 1.0).abs() < 5e-3, "{below} vs {above}");
        assert_eq!(drag_coefficient_schiller_naumann(1e5), 0.44);
    }

    #[test]
    fn drag_points_along_the_relative_velocity_and_vanishes_with_it() {
        let f = DragLaw::White.force(1.25e-4, DVec2::new(3.0, -4.0), 1.22, 1.5e-5);
        assert!(f.x > 0.0 && f.y < 0.0);
        assert!((f.normalize() - DVec2::new(0.6, -0.8)).length() < 1e-14);
        assert_eq!(
            DragLaw::White.force(1.25e-4, DVec2::ZERO, 1.22, 1.5e-5),
            DVec2::ZERO
        );
    }

    #[test]
    fn stokes_force_at_low_speed() {
        // F -> 6 π μ R |u - v| with μ = ρ ν.
        let (r, rho, nu, v) = (1.25e-4, 1.22, 1.5e-5, 1e-7);
        let f = DragLaw::White.force(r, DVec2::new(v, 0.0), rho, nu).x;
        let stokes = 6.0 * std::f64::consts::PI * rho * nu * r * v;
        assert!((f / stokes - 1.0).abs() < 1e-3, "{}", f / stokes);
    }
}
