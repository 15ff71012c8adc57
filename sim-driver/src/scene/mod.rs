//! The scene file: one RON struct per module, every field optional, unknown fields rejected.
//!
//! A scene goes through three stages, each with its own type:
//!
//! 1. [`Scene`]: what the user wrote (parsed from RON, or [`Scene::default`], the embedded default
//!    scene, which `scenes/default.ron` writes out; a test keeps them equal);
//! 2. the same [`Scene`] after `--set PATH=VALUE` overrides ([`Scene::apply_overrides`]);
//! 3. [`SceneParams`]: validated once, with derived numbers, built by [`Scene::validate`]. Every
//!    command works from `SceneParams`; nothing downstream re-validates.
//!
//! RON is read with the `UNWRAP_VARIANT_NEWTYPES` and `IMPLICIT_SOME` extensions, so a
//! distribution reads `Lognormal(median: 2.5e-4, gsd: 1.2)` and an optional value is written bare.

mod bed_section;
mod derived;
pub(crate) mod error;
mod overrides;
mod sections;
mod source;
mod validate;

use std::path::Path;

use serde::{Deserialize, Serialize};

pub use bed_section::{BedConfig, BedModelKind, SplashConfig, SplashSource};
pub use derived::Derived;
pub use error::SceneError;
pub use sections::{
    DomainConfig, GeneratorConfig, GrainsConfig, InitConfig, ModulesConfig, OutputConfig, RunConfig,
};
pub use source::SceneSource;
pub use validate::{MAX_GRAINS, Material, SceneParams, TYPICAL_PACKING};

/// A scene as written by the user (all SI; humidity in %).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Scene {
    /// Seed of every random number of a run (default `1`). Same seed, same results, whatever
    /// the thread count.
    pub seed: u64,
    /// The periodic strip and the bed in it.
    pub domain: DomainConfig,
    /// Material and sizes of the grains.
    pub grains: GrainsConfig,
    /// The bed model (DESIGN section 4b): the DEM bed, or a statistical splash bed.
    pub bed: BedConfig,
    /// The air: relative humidity and temperature.
    pub env: charging::EnvConfig,
    /// The collision-charging model.
    pub charging: charging::ChargingConfig,
    /// The wind column.
    pub wind: wind::WindConfig,
    /// The electric field solvers and measurement heights.
    pub field: efield::FieldConfig,
    /// Contact mechanics and the contact step Δt2.
    pub dem: dem::DemConfig,
    /// Grains in free flight: the flight step Δt1, the drag law, the integrator.
    pub flight: crate::flight::FlightConfig,
    /// η: a 2D grain stands for a row of η/D̄ grains per metre across the wind, 0 < η ≤ 1
    /// (default `0.8`). Turns 2D sums into 3D densities (fluxes, charge densities, the force on the
    /// air, the line charge density of the field).
    pub lateral_factor: f64,
    /// The initial disturbance.
    pub init: InitConfig,
    /// Switches for whole modules.
    pub modules: ModulesConfig,
    /// What is written, and how often.
    pub output: OutputConfig,
    /// How long a run lasts and when it is steady.
    pub run: RunConfig,
}

impl Default for Scene {
    /// The embedded default scene (DESIGN section 10), written out in `scenes/default.ron`.
    fn default() -> Self {
        Self {
            seed: 1,
            domain: DomainConfig::default(),
            grains: GrainsConfig::default(),
            bed: BedConfig::default(),
            env: charging::EnvConfig::default(),
            charging: charging::ChargingConfig::default(),
            // The quasi-steady column rather than the wind crate's default backward Euler: a 0.5 m
            // column started at the clean-air profile relaxes over ~15 s (4.8 H/(κu*)), and for
            // seconds the air's stored momentum feeds a flux ten times the steady one; the
            // equilibrium boundary layer (far-field stress passed down at once, relaxed over
            // `wind.relaxation`) reaches the steady state the study is about within a second.
            wind: wind::WindConfig {
                scheme: wind::Scheme::QuasiSteady,
                ..wind::WindConfig::default()
            },
            field: efield::FieldConfig::default(),
            dem: dem::DemConfig::default(),
            flight: crate::flight::FlightConfig::default(),
            lateral_factor: 0.8,
            init: InitConfig::default(),
            modules: ModulesConfig::default(),
            output: OutputConfig::default(),
            run: RunConfig::default(),
        }
    }
}

/// The RON options every scene is read and written with.
pub fn ron_options() -> ron::Options {
    use ron::extensions::Extensions;
    ron::Options::default()
        .with_default_extension(Extensions::UNWRAP_VARIANT_NEWTYPES | Extensions::IMPLICIT_SOME)
}

impl Scene {
    /// Parses a scene from RON text; `origin` names it in error messages (a file name).
    pub fn from_ron_str(text: &str, origin: &str) -> Result<Self, SceneError> {
        let options = ron_options();
        match options.from_str::<Self>(text) {
            Ok(scene) => Ok(scene),
            Err(spanned) => {
                // ron knows where; serde_path_to_error knows which field. Say both.
                let path = ron::Deserializer::from_str_with_options(text, &options)
                    .ok()
                    .and_then(|mut de| serde_path_to_error::deserialize::<_, Self>(&mut de).err())
                    .map(|e| e.path().to_string())
                    .filter(|p| p != "." && !p.is_empty());
                let message = match path {
                    Some(path) => format!("{path}: {}", spanned.code),
                    None => spanned.code.to_string(),
                };
                Err(SceneError::Syntax {
                    origin: origin.to_string(),
                    line: spanned.span.start.line,
                    column: spanned.span.start.col,
                    message,
                })
            }
        }
    }

    /// Reads a scene file, or returns the embedded default scene when `path` is `None`.
    pub fn load(path: Option<&Path>) -> Result<Self, SceneError> {
        match path {
            None => Ok(Self::default()),
            Some(path) => {
                let text = std::fs::read_to_string(path).map_err(|source| SceneError::Read {
                    path: path.to_path_buf(),
                    source,
                })?;
                Self::from_ron_str(&text, &path.display().to_string())
            }
        }
    }

    /// The scene as pretty RON (what `aeolian check --print-scene` shows).
    pub fn to_ron(&self) -> String {
        let pretty = ron::ser::PrettyConfig::default()
            .struct_names(false)
            .indentor("    ".to_string());
        ron_options()
            .to_string_pretty(self, pretty)
            .expect("a scene always serializes")
    }

    /// Applies `--set PATH=VALUE` overrides in order (see the `overrides` module).
    pub fn apply_overrides(&mut self, overrides: &[String]) -> Result<(), SceneError> {
        for argument in overrides {
            overrides::apply(self, argument)?;
        }
        Ok(())
    }

    /// Validates the scene once into [`SceneParams`].
    pub fn validate(&self) -> Result<SceneParams, SceneError> {
        SceneParams::new(self)
    }

    /// The scene as JSON, for `summary.json`.
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::to_value(self).expect("a scene always serializes")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_scene_round_trips_through_ron() {
        let text = Scene::default().to_ron();
        assert_eq!(
            Scene::from_ron_str(&text, "round trip").unwrap(),
            Scene::default()
        );
    }

    #[test]
    fn unknown_fields_name_the_line_the_column_and_the_path() {
        let err =
            Scene::from_ron_str("(\n  grains: (\n    densty: 2650,\n  ),\n)", "s.ron").unwrap_err();
        let text = err.to_string();
        assert!(text.starts_with("s.ron:3:"), "{text}");
        assert!(text.contains("densty"), "{text}");
        assert!(text.contains("grains"), "{text}");
    }

    #[test]
    fn wrong_types_name_the_path() {
        let err = Scene::from_ron_str("(domain: (length: \"long\"))", "s.ron").unwrap_err();
        let text = err.to_string();
        assert!(text.contains("domain.length"), "{text}");
    }

    #[test]
    fn a_partial_scene_keeps_the_defaults_elsewhere() {
        let scene = Scene::from_ron_str(
            "(seed: 7, grains: (size: Monodisperse(diameter: 3e-4)))",
            "s",
        )
        .unwrap();
        assert_eq!(scene.seed, 7);
        assert_eq!(scene.domain, DomainConfig::default());
        assert_eq!(
            scene.grains.size,
            bed_gen::SizeDistribution::Monodisperse(bed_gen::size::MonodisperseConfig {
                diameter: 3e-4
            })
        );
    }
}
