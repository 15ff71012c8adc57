//! The scene sections the driver owns: what the bed is made of and where it lies (`domain`,
//! `grains`), what is written (`output`) and how long it runs (`run`). The physics sections
//! (`env`, `charging`, ...) belong to their crates and are only collected in [`super::Scene`].

use std::path::{Path, PathBuf};

use bed_gen::{AftMepConfig, SizeDistribution};
use serde::{Deserialize, Serialize};

/// Scene section `domain`: the periodic strip and the bed in it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DomainConfig {
    /// Period L of the domain along the wind, x (m) (default `0.5`), at most 5e6 mean diameters.
    /// Grains, contacts and the electric field are periodic in x.
    pub length: f64,
    /// Depth of the generated bed (m) (default `2.5e-3`, ten mean diameters): grains are added
    /// while their resting centre lies below it.
    pub bed_depth: f64,
    /// Stop the bed at this many grains instead (default `None`: fill to `bed_depth`).
    pub grain_count: Option<usize>,
    /// The bed generator (default `AftMep(candidates: 4)`).
    pub generator: GeneratorConfig,
    /// Depth below the bed surface that impacts may disturb (m) (default `1.0`: deeper than any
    /// bed, so every grain may wake): grains deeper than this sleep for the whole run (DESIGN
    /// section 3: deep layers never wake). A frozen layer is rigid and reflects the impact's
    /// energy back up: 4 mean diameters down (1e-3) it doubles the ejecta of a splash, 8 down
    /// still adds 15–35% (`docs/validation.md`, "Splash"); the wake speed
    /// (`dem.sleeping.wake_speed`) already keeps deep grains asleep unless an impact reaches them.
    pub active_depth: f64,
    /// Start from a bed made elsewhere: a LAMMPS/LIGGGHTS `atom_style sphere` data file
    /// (default `None`: generate the bed). The period comes from the file's x bounds, which must
    /// match `domain.length`; the floor is y = 0; the grains keep the file's diameters,
    /// densities (which must equal `grains.density`), velocities and spins (`Velocities`
    /// section, if any); the contact step and broad phase cover the file's sizes as well as
    /// `grains.size` (which still sizes the injected grains). `bed_depth`, `grain_count` and
    /// `generator` are then unused. A relative path is resolved against the scene file's folder
    /// (against the working directory for `--set` and the embedded scene).
    pub bed_from: Option<PathBuf>,
}

impl DomainConfig {
    /// Resolves a relative `bed_from` against `folder` (the scene file's folder).
    pub fn resolve_bed_from(&mut self, folder: &Path) {
        if let Some(p) = &self.bed_from
            && p.is_relative()
        {
            self.bed_from = Some(folder.join(p));
        }
    }
}

impl Default for DomainConfig {
    fn default() -> Self {
        Self {
            length: 0.5,
            bed_depth: 2.5e-3,
            grain_count: None,
            generator: GeneratorConfig::default(),
            active_depth: 1.0,
            bed_from: None,
        }
    }
}

/// Which bed generator builds the bed (`domain.generator`).
///
/// To add one: implement `bed_gen::BedGenerator`, add a variant here, and a match arm in
/// [`crate::bed::generator`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum GeneratorConfig {
    /// Advancing front, minimum energy (DESIGN section 2): `AftMep(candidates: 4)`.
    AftMep(AftMepConfig),
}

impl Default for GeneratorConfig {
    fn default() -> Self {
        Self::AftMep(AftMepConfig::default())
    }
}

/// Scene section `grains`: the material and sizes of the sand.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GrainsConfig {
    /// Grain density ρ_p [kg/m³], in [10, 30000] (default `2650`, quartz). Sets the mass
    /// `4/3 π R³ ρ_p`.
    pub density: f64,
    /// Young's modulus E of the grain material (Pa) (default `7e10`, quartz). Used for the Hertz
    /// contact area of the charge model (not for the DEM spring, which is a modelling choice).
    pub youngs_modulus: f64,
    /// Poisson's ratio ν of the grain material (default `0.17`, quartz).
    pub poisson_ratio: f64,
    /// Size distribution of the diameters (default lognormal, median 250 µm, geometric sd 1.2,
    /// truncated to [150, 400] µm). Its diameters lie in [1 µm, 1 cm], dust to fine gravel.
    pub size: SizeDistribution,
}

impl Default for GrainsConfig {
    fn default() -> Self {
        Self {
            density: 2650.0,
            youngs_modulus: 7e10,
            poisson_ratio: 0.17,
            size: SizeDistribution::default(),
        }
    }
}

/// Scene section `output`: what is measured and written, and how often.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OutputConfig {
    /// Interval between output rows of `series.csv` and `profiles.csv` (s) (default `0.01`). A row
    /// averages whole flight steps, so the interval must be a whole number of them (`flight.dt`, to
    /// a relative 1e-9; the run would otherwise round it to the nearest, so it is refused rather
    /// than silently changed), at most `run.steady_window` and `run.t_max`, and give at most 1e5
    /// rows over `run.t_max`.
    pub interval: f64,
    /// Height of the horizontal bins of the profiles (m) (default `2e-3`).
    pub bin_height: f64,
    /// Interval between particle snapshots (s); `0` writes none (default `1.0`). Snapshots are taken
    /// at output rows: a non-zero interval is at least `interval`.
    pub snapshots: f64,
    /// Top of the profiles, above the bed surface (m) (default `0.2`, the highest default field
    /// height): `profiles.csv` has bins from the surface up to it, at least one and at most 1e4.
    pub profile_height: f64,
    /// Interval between checkpoints of a run, for `--resume` [s of simulated time] (default `0.25`).
    /// Checkpoints are written at output rows: at least `interval`.
    pub checkpoint: f64,
    /// Diameter edges of the size classes q/m is also measured in (m), ascending (default `[]`:
    /// from the sand: the geometric mean of a `Bidisperse` sand's two sizes, a `Table`'s inner
    /// sieve edges, a `Lognormal`'s median, a `Uniform`'s middle; one class for `Monodisperse`).
    pub size_classes: Vec<f64>,
}

impl OutputConfig {
    /// Top of the profile bins above the surface (m).
    pub fn profile_top(&self) -> f64 {
        self.profile_height
    }
}

impl Default for OutputConfig {
    fn default() -> Self {
        Self {
            interval: 0.01,
            bin_height: 2e-3,
            snapshots: 1.0,
            profile_height: 0.2,
            checkpoint: 0.25,
            size_classes: Vec::new(),
        }
    }
}

/// Scene section `run`: how long, when it is steady, and on how many threads.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RunConfig {
    /// Simulated time at which the run stops if it has not become steady (s) (default `5.0`): at
    /// most 1e9 flight steps (`flight.dt`).
    pub t_max: f64,
    /// Window of the running means of the flux and q/m for the steady-state test (s) (default
    /// `0.5`).
    pub steady_window: f64,
    /// Relative change of the windowed flux and q/m below which each is steady (default `0.03`);
    /// a change smaller than the windows' own statistics can resolve counts as steady too
    /// (`saltation::steady`: a narrow strip's flux fluctuates by more than 3 % between windows).
    pub steady_tolerance: f64,
    /// Windows that start before this time are not compared in the steady-state test (s)
    /// (default `0.5`): the start-up burst of the initial disturbance decays within it
    /// (DESIGN section 8; docs/validation.md section 2.2).
    pub steady_after: f64,
    /// Worker threads; `0` uses every core (default `0`). Results do not depend on it.
    pub threads: usize,
}

impl Default for RunConfig {
    fn default() -> Self {
        Self {
            t_max: 5.0,
            steady_window: 0.5,
            steady_tolerance: 0.03,
            steady_after: 0.5,
            threads: 0,
        }
    }
}

/// Scene section `init`: the initial disturbance, grains injected onto the bed at `t = 0` (the
/// draft's section 2.6 step 2).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct InitConfig {
    /// Grains injected per metre of strip (default `40`, i.e. 20 on the default 0.5 m strip:
    /// DESIGN section 9), so that a narrow strip starts as dense a disturbance as a wide one; the
    /// count is `⌈injected · L⌉` ([`InitConfig::count`]), at least one unless `injected = 0`.
    /// Their sizes follow `grains.size`.
    pub injected: f64,
    /// Smallest injection speed [m/s] (default `1.0`; the draft leaves the speeds open).
    pub speed_min: f64,
    /// Largest injection speed [m/s] (default `4.0`).
    pub speed_max: f64,
    /// Largest angle below the horizontal (degrees) (default `15`): angles are uniform in
    /// `(0, angle_max)`, pointing downwind and down.
    pub angle_max: f64,
    /// Height of the injected grains' centres above the bed surface (m) (default `0.005`).
    pub height: f64,
}

impl InitConfig {
    /// Number of grains injected on a strip of length `length` (m): `⌈injected · length⌉`, at least
    /// one for any `injected > 0` (a rounding of 1e-12 is forgiven, so that 800 per metre on 1 cm
    /// is 8 grains, not 9).
    pub fn count(&self, length: f64) -> usize {
        if self.injected > 0.0 {
            ((self.injected * length) * (1.0 - 1e-12)).ceil().max(1.0) as usize
        } else {
            0
        }
    }
}

impl Default for InitConfig {
    fn default() -> Self {
        Self {
            injected: 40.0,
            speed_min: 1.0,
            speed_max: 4.0,
            angle_max: 15.0,
            height: 0.005,
        }
    }
}

/// Scene section `modules`: switch whole physics modules off, to see what each contributes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ModulesConfig {
    /// The wind column (default `true`); off: no drag, grains move under gravity and contacts only.
    pub wind: bool,
    /// Collision charging (default `true`); off: every grain stays neutral.
    pub charging: bool,
    /// The electric field measurements (default `true`).
    pub field: bool,
    /// The force `qE` on airborne grains (default `true`); needs `field`.
    pub electric_force: bool,
    /// Multi-rate stepping (default `true`, DESIGN section 4); off: every awake grain at Δt2
    /// (brute force, the reference the multi-rate scheme is checked against).
    pub multirate: bool,
    /// Charging in collisions of two airborne grains (default `false`, as the draft: its model is
    /// for collisions with the bed); on: the charging model's grain–grain exchange
    /// (`ChargingModel::collide`; Zhang & Zhou 2020 include it), equal and opposite charges.
    pub airborne_charging: bool,
}

impl Default for ModulesConfig {
    fn default() -> Self {
        Self {
            wind: true,
            charging: true,
            field: true,
            electric_force: true,
            multirate: true,
            airborne_charging: false,
        }
    }
}
