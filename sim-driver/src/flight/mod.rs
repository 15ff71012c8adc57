//! Grains in the air (DESIGN section 4): the drag law, the flight integrator and the `flight`
//! scene section. The DEM crate moves grains that may touch something; what moves through the air
//! alone is integrated here, with the wind and the field the driver owns.

pub mod drag;
pub mod integrator;

use serde::{Deserialize, Serialize};

pub use drag::DragLaw;
pub use integrator::FlightIntegrator;

/// Scene section `flight`: grains in the air.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FlightConfig {
    /// Flight step Δt1 (s) (default `1e-4`): the step of the wind, the field and every grain in
    /// free flight. Grains that may touch something within it are handed to the DEM's Δt2.
    pub dt: f64,
    /// Drag coefficient law (default `White`, the draft's; or `Cheng` for natural sand).
    pub drag_law: DragLaw,
    /// Integrator of free flight (default `Heun`, second order; or `Euler`, `Rk4`).
    pub integrator: FlightIntegrator,
}

impl Default for FlightConfig {
    fn default() -> Self {
        Self {
            dt: 1e-4,
            drag_law: DragLaw::White,
            integrator: FlightIntegrator::Heun,
        }
    }
}
