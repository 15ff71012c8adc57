//! The `wind` scene section ([`WindConfig`]) and its validated form ([`WindParams`]).

use serde::{Deserialize, Serialize};

use crate::error::WindError;
use crate::grid::Grid;

/// Time-stepping scheme of the column (`scene: wind.scheme`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Scheme {
    /// Backward Euler with Newton (or Picard) iteration and a tridiagonal solve: first order in time,
    /// unconditionally stable and L-stable (stiff near-bed modes are damped, not rung). The default.
    #[default]
    Implicit,
    /// Crank–Nicolson (trapezoidal) with the same iteration: second order in time, unconditionally
    /// stable but not L-stable: at steps far above the explicit bound the near-bed modes decay slowly
    /// with alternating sign. For accuracy studies at moderate steps.
    CrankNicolson,
    /// Forward Euler, for comparison: refuses any step above its stability bound (3e-7 s at the
    /// defaults, 340 times below the flight step). Ignores `iteration`, `tolerance`, `max_iterations`.
    Explicit,
    /// The steady profile under the current body force at every step: a boundary layer in
    /// equilibrium with its far field, which passes `ρ_a u*²` down at once (see
    /// `QuasiSteadyColumn`). No time scale of the column, no iteration.
    QuasiSteady,
}

/// The stress law of the air (`scene: wind.closure`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Closure {
    /// `τ/ρ_a = (κ y)² |∂u/∂y| ∂u/∂y`: the aerodynamically rough bed. The roughness height `y0`
    /// stands for the form drag of the bed grains, so molecular viscosity plays no part above it and
    /// the clean-air steady profile is exactly the log law `(u*/κ) ln(y/y0)`. The default.
    #[default]
    MixingLength,
    /// `τ/ρ_a = (ν + (κ y)² |∂u/∂y|) ∂u/∂y`, DESIGN section 6 literally (the draft's eq. 14 plus the
    /// mixing length). With `y0 = D̄/30` the viscous length `ν/(κ u*)` (94 µm at u* = 0.4 m/s) is ten
    /// times `y0`, so this puts a viscous sublayer on top of the roughness and the wind falls 20–30%
    /// short of the log law in the saltation layer (see the crate docs).
    MixingLengthViscous,
}

/// How the implicit schemes solve their nonlinear equations (`scene: wind.iteration`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Iteration {
    /// Newton on the stress (the tangent viscosity `ν + 2 ν_t` in the tridiagonal matrix), with a
    /// backtracking line search: quadratic convergence at any step. The default.
    #[default]
    Newton,
    /// Picard: freeze the eddy viscosity `ν_t = (κ y)²|∂u/∂y|` at the last iterate. Cheaper per
    /// iteration, but for the quadratic stress its error map has slope −1 wherever the step is stiff
    /// (dt far above the explicit bound, i.e. near the bed at the flight step), so it stalls there and
    /// the step reports `NotConverged`. Kept to show why Newton is the default.
    Picard,
}

/// The `wind` section of a scene: the column of air over the bed.
///
/// RON (all fields optional, shown with their defaults):
///
/// ```ron
/// wind: (
///     u_star: 0.4, height: 0.5, cells: 80, roughness: None, air_density: 1.22,
///     viscosity: 1.5e-5, kappa: 0.4, scheme: Implicit, closure: MixingLength,
///     first_cell: None, iteration: Newton, tolerance: 1e-10, max_iterations: 20, relaxation: 0.05,
/// )
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WindConfig {
    /// Far-field friction velocity `u*` [m/s] (default 0.4): the total stress `ρ_a u*²` enters at the
    /// top of the column.
    pub u_star: f64,
    /// Column height `H_w` above the bed surface \[m\] (default 0.5): the top face, where the stress is
    /// prescribed. Above it the wind continues as the log law of that stress.
    pub height: f64,
    /// Number of cells (default 80): the grid is stretched geometrically from `y0` to `H_w`.
    pub cells: usize,
    /// Roughness height `y0` \[m\] (default `None` = mean grain diameter / 30, Nikuradse's `k_s/30` with
    /// `k_s = D̄`): the height where the wind vanishes.
    pub roughness: Option<f64>,
    /// Air density `ρ_a` [kg/m³] (default 1.22): converts the grains' drag into an acceleration of
    /// the air and kinematic stresses into Pa.
    pub air_density: f64,
    /// Kinematic viscosity of air `ν` [m²/s] (default 1.5e-5): enters the stress only with
    /// `closure: MixingLengthViscous`.
    pub viscosity: f64,
    /// Von Kármán constant `κ` (default 0.4): mixing length `l = κ y`.
    pub kappa: f64,
    /// Time-stepping scheme (default `Implicit`, backward Euler).
    pub scheme: Scheme,
    /// Stress law (default `MixingLength`, the rough bed).
    pub closure: Closure,
    /// Height of the lowest cell \[m\] (default `None` = cells equally spaced in `ln y`, i.e. a
    /// geometric stretching with ratio `(H_w/y0)^(1/cells)`, first cell `y0 (ratio − 1)`). A value
    /// sets a geometric stretching with that first cell instead; it must leave the ratio ≥ 1.
    pub first_cell: Option<f64>,
    /// Nonlinear iteration of the implicit schemes (default `Newton`).
    pub iteration: Iteration,
    /// Convergence tolerance of the implicit iteration, relative to `u*` (default 1e-10): an
    /// iteration whose largest velocity change is below `tolerance · u*` ends the step.
    pub tolerance: f64,
    /// Iteration limit of an implicit step (default 20); past it the step fails with `NotConverged`.
    pub max_iterations: usize,
    /// Relaxation time of the `QuasiSteady` scheme (s) (default 0.05, the time momentum takes to
    /// diffuse across a 1 cm saltation layer, `h/(κ u*)`): each step moves the wind a fraction
    /// `1 − e^{−Δt/τ}` of the way to the steady profile under the current drag. `0` jumps there at
    /// once, which lets a single grain of a small domain swing the wind it feels (the coupling then
    /// oscillates). Ignored by the other schemes.
    pub relaxation: f64,
}

impl Default for WindConfig {
    fn default() -> Self {
        Self {
            u_star: 0.4,
            height: 0.5,
            cells: 80,
            roughness: None,
            air_density: 1.22,
            viscosity: 1.5e-5,
            kappa: 0.4,
            scheme: Scheme::Implicit,
            closure: Closure::MixingLength,
            first_cell: None,
            iteration: Iteration::Newton,
            tolerance: 1e-10,
            max_iterations: 20,
            relaxation: 0.05,
        }
    }
}

/// The validated `wind` section, with the roughness resolved.
#[derive(Clone, Debug, PartialEq)]
pub struct WindParams {
    pub(crate) u_star: f64,
    pub(crate) height: f64,
    pub(crate) cells: usize,
    pub(crate) roughness: f64,
    pub(crate) air_density: f64,
    pub(crate) viscosity: f64,
    pub(crate) kappa: f64,
    pub(crate) scheme: Scheme,
    pub(crate) closure: Closure,
    pub(crate) first_cell: Option<f64>,
    pub(crate) iteration: Iteration,
    pub(crate) tolerance: f64,
    pub(crate) max_iterations: usize,
    pub(crate) relaxation: f64,
}

/// Smallest and largest cell counts accepted.
const CELLS_RANGE: (usize, usize) = (4, 100_000);

fn invalid(field: &str, value: impl ToString, reason: impl Into<String>) -> WindError {
    WindError::InvalidParameter {
        field: field.into(),
        value: value.to_string(),
        reason: reason.into(),
    }
}

fn positive(field: &str, value: f64, what: &str) -> Result<f64, WindError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(invalid(
            field,
            value,
            format!("{what} must be finite and > 0"),
        ))
    }
}

impl WindParams {
    /// Validates `config`. `mean_diameter` \[m\] (the bed's `D̄`, from the grains section) sets the
    /// default roughness `D̄/30`; it is only checked when `roughness` is `None`. Error fields are the
    /// names of `WindConfig`'s fields.
    pub fn new(config: &WindConfig, mean_diameter: f64) -> Result<Self, WindError> {
        let u_star = positive("u_star", config.u_star, "the friction velocity [m/s]")?;
        let height = positive("height", config.height, "the column height [m]")?;
        let (lo, hi) = CELLS_RANGE;
        if !(lo..=hi).contains(&config.cells) {
            return Err(invalid(
                "cells",
                config.cells,
                format!(
                    "the column needs {lo} to {hi} cells (60-100 resolve the log law to rounding)"
                ),
            ));
        }
        let roughness = match config.roughness {
            Some(y0) => positive("roughness", y0, "the roughness height [m]")?,
            None => {
                if !(mean_diameter.is_finite() && mean_diameter > 0.0) {
                    return Err(invalid(
                        "roughness",
                        "None",
                        format!(
                            "defaults to the mean grain diameter / 30, but the mean diameter is {mean_diameter} m; \
                             give a roughness height or a valid grain size"
                        ),
                    ));
                }
                mean_diameter / 30.0
            }
        };
        if roughness >= height {
            return Err(invalid(
                "roughness",
                roughness,
                format!("the roughness height must be below the column height ({height} m)"),
            ));
        }
        let air_density = positive(
            "air_density",
            config.air_density,
            "the air density [kg/m^3]",
        )?;
        let viscosity = positive(
            "viscosity",
            config.viscosity,
            "the kinematic viscosity [m^2/s]",
        )?;
        if !(config.kappa.is_finite() && config.kappa > 0.0 && config.kappa < 1.0) {
            return Err(invalid(
                "kappa",
                config.kappa,
                "the von Karman constant must be in (0, 1) (measured 0.38-0.42)",
            ));
        }
        if let Some(first) = config.first_cell {
            positive("first_cell", first, "the first cell height [m]")?;
            let span = height - roughness;
            if first * config.cells as f64 > span {
                return Err(invalid(
                    "first_cell",
                    first,
                    format!(
                        "{} cells of this height exceed the column (height - roughness = {span} m): the \
                         stretching ratio would be < 1; use first_cell <= {} m",
                        config.cells,
                        span / config.cells as f64
                    ),
                ));
            }
        }
        if !(config.tolerance.is_finite() && config.tolerance > 0.0 && config.tolerance < 1e-2) {
            return Err(invalid(
                "tolerance",
                config.tolerance,
                "the iteration tolerance (relative to u*) must be in (0, 1e-2); 1e-10 costs one extra Newton iteration",
            ));
        }
        if !(config.relaxation.is_finite() && config.relaxation >= 0.0) {
            return Err(invalid(
                "relaxation",
                config.relaxation,
                "the relaxation time [s] must be finite and >= 0",
            ));
        }
        if config.max_iterations == 0 {
            return Err(invalid(
                "max_iterations",
                0,
                "an implicit step needs at least one iteration",
            ));
        }
        Ok(Self {
            u_star,
            height,
            cells: config.cells,
            roughness,
            air_density,
            viscosity,
            kappa: config.kappa,
            scheme: config.scheme,
            closure: config.closure,
            first_cell: config.first_cell,
            iteration: config.iteration,
            tolerance: config.tolerance,
            max_iterations: config.max_iterations,
            relaxation: config.relaxation,
        })
    }

    /// The grid these parameters describe.
    pub fn grid(&self) -> Grid {
        match self.first_cell {
            None => Grid::log_uniform(self.roughness, self.height, self.cells),
            Some(first) => Grid::geometric(self.roughness, self.height, self.cells, first),
        }
    }

    /// Far-field friction velocity `u*` [m/s].
    pub fn u_star(&self) -> f64 {
        self.u_star
    }
    /// Column height `H_w` \[m\].
    pub fn height(&self) -> f64 {
        self.height
    }
    /// Number of cells.
    pub fn cells(&self) -> usize {
        self.cells
    }
    /// Roughness height `y0` \[m\] (resolved).
    pub fn roughness(&self) -> f64 {
        self.roughness
    }
    /// Air density `ρ_a` [kg/m³].
    pub fn air_density(&self) -> f64 {
        self.air_density
    }
    /// Kinematic viscosity of air `ν` [m²/s] (whether or not the closure uses it).
    pub fn viscosity(&self) -> f64 {
        self.viscosity
    }
    /// Von Kármán constant `κ`.
    pub fn kappa(&self) -> f64 {
        self.kappa
    }
    /// Time-stepping scheme.
    pub fn scheme(&self) -> Scheme {
        self.scheme
    }
    /// Stress law.
    pub fn closure(&self) -> Closure {
        self.closure
    }
    /// Nonlinear iteration of the implicit schemes.
    pub fn iteration(&self) -> Iteration {
        self.iteration
    }
    /// Iteration tolerance relative to `u*`.
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }
    /// Iteration limit of an implicit step.
    pub fn max_iterations(&self) -> usize {
        self.max_iterations
    }

    /// Relaxation time of the quasi-steady scheme (s).
    pub fn relaxation(&self) -> f64 {
        self.relaxation
    }
    /// The viscosity that enters the stress [m²/s]: `ν` for `MixingLengthViscous`, 0 for `MixingLength`.
    pub fn closure_viscosity(&self) -> f64 {
        match self.closure {
            Closure::MixingLength => 0.0,
            Closure::MixingLengthViscous => self.viscosity,
        }
    }

    /// The clean-air log law `(u*/κ) ln(y/y0)` [m/s] (0 below `y0`).
    pub fn log_law(&self, y: f64) -> f64 {
        if y <= self.roughness {
            0.0
        } else {
            self.u_star / self.kappa * (y / self.roughness).ln()
        }
    }

    /// Roughness Reynolds number `u* y0 / ν`: below about 2 (here 0.22 at the defaults) a viscous
    /// sublayer would be thicker than `y0`, which is why the rough closure is the default.
    pub fn roughness_reynolds(&self) -> f64 {
        self.u_star * self.roughness / self.viscosity
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const D: f64 = 250e-6;

    fn field_of(config: &WindConfig, d: f64) -> String {
        match WindParams::new(config, d) {
            Err(WindError::InvalidParameter { field, reason, .. }) => {
                assert!(!reason.is_empty());
                field
            }
            other => panic!("expected InvalidParameter, got {other:?}"),
        }
    }

    #[test]
    fn defaults_are_the_documented_ones() {
        let p = WindParams::new(&WindConfig::default(), D).unwrap();
        assert_eq!(p.u_star(), 0.4);
        assert_eq!(p.height(), 0.5);
        assert_eq!(p.cells(), 80);
        assert!((p.roughness() - D / 30.0).abs() < 1e-20);
        assert_eq!(p.air_density(), 1.22);
        assert_eq!(p.viscosity(), 1.5e-5);
        assert_eq!(p.kappa(), 0.4);
        assert_eq!(p.scheme(), Scheme::Implicit);
        assert_eq!(p.closure(), Closure::MixingLength);
        assert_eq!(p.closure_viscosity(), 0.0);
        // u* y0 / nu = 0.4 * 8.33e-6 / 1.5e-5 = 0.222.
        assert!((p.roughness_reynolds() - 0.4 * D / 30.0 / 1.5e-5).abs() < 1e-12);
    }

    #[test]
    fn each_bad_value_names_its_field() {
        let base = WindConfig::default();
        let cases: Vec<(WindConfig, f64, &str)> = vec![
            (
                WindConfig {
                    u_star: 0.0,
                    ..base.clone()
                },
                D,
                "u_star",
            ),
            (
                WindConfig {
                    u_star: f64::NAN,
                    ..base.clone()
                },
                D,
                "u_star",
            ),
            (
                WindConfig {
                    height: -1.0,
                    ..base.clone()
                },
                D,
                "height",
            ),
            (
                WindConfig {
                    cells: 2,
                    ..base.clone()
                },
                D,
                "cells",
            ),
            (
                WindConfig {
                    roughness: Some(-1e-6),
                    ..base.clone()
                },
                D,
                "roughness",
            ),
            (
                WindConfig {
                    roughness: Some(0.6),
                    ..base.clone()
                },
                D,
                "roughness",
            ),
            (
                WindConfig {
                    roughness: None,
                    ..base.clone()
                },
                0.0,
                "roughness",
            ),
            (
                WindConfig {
                    air_density: 0.0,
                    ..base.clone()
                },
                D,
                "air_density",
            ),
            (
                WindConfig {
                    viscosity: f64::INFINITY,
                    ..base.clone()
                },
                D,
                "viscosity",
            ),
            (
                WindConfig {
                    kappa: 1.5,
                    ..base.clone()
                },
                D,
                "kappa",
            ),
            (
                WindConfig {
                    first_cell: Some(0.01),
                    ..base.clone()
                },
                D,
                "first_cell",
            ),
            (
                WindConfig {
                    first_cell: Some(0.0),
                    ..base.clone()
                },
                D,
                "first_cell",
            ),
            (
                WindConfig {
                    tolerance: 0.0,
                    ..base.clone()
                },
                D,
                "tolerance",
            ),
            (
                WindConfig {
                    max_iterations: 0,
                    ..base.clone()
                },
                D,
                "max_iterations",
            ),
        ];
        for (config, d, field) in cases {
            assert_eq!(field_of(&config, d), field, "{config:?}");
        }
        // The error reads as the driver will print it, after its `wind.` prefix.
        let e = WindParams::new(
            &WindConfig {
                u_star: -3.0,
                ..base
            },
            D,
        )
        .unwrap_err();
        assert_eq!(
            e.to_string(),
            "u_star = -3: the friction velocity [m/s] must be finite and > 0"
        );
    }

    #[test]
    fn explicit_roughness_ignores_the_grain_size() {
        let p = WindParams::new(
            &WindConfig {
                roughness: Some(1e-5),
                ..WindConfig::default()
            },
            f64::NAN,
        )
        .unwrap();
        assert_eq!(p.roughness(), 1e-5);
    }

    #[test]
    fn ron_shape_round_trips() {
        let text = "(u_star: 0.5, roughness: Some(1e-5), scheme: CrankNicolson, closure: MixingLengthViscous, \
                    first_cell: Some(2e-6), iteration: Picard)";
        let options = ron::Options::default()
            .with_default_extension(ron::extensions::Extensions::UNWRAP_VARIANT_NEWTYPES);
        let c: WindConfig = options.from_str(text).unwrap();
        assert_eq!(c.u_star, 0.5);
        assert_eq!(c.roughness, Some(1e-5));
        assert_eq!(c.scheme, Scheme::CrankNicolson);
        assert_eq!(c.closure, Closure::MixingLengthViscous);
        assert_eq!(c.iteration, Iteration::Picard);
        assert_eq!(c.cells, 80, "unset fields take their defaults");
        let back: WindConfig = options.from_str(&options.to_string(&c).unwrap()).unwrap();
        assert_eq!(back, c);
        assert!(
            options.from_str::<WindConfig>("(ustar: 0.4)").is_err(),
            "unknown fields are refused"
        );
    }
}
