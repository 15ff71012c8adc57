//! [`SplashTable`]: the shots a DEM fired into a bed over a grid of impact speeds and angles, as
//! a `Splash` bed draws from them, and its file.
//!
//! The file is JSON (`pandas.json_normalize(json.load(f)["shots"])` reads it), versioned
//! ([`FORMAT`]) and checksummed (CRC-32 of the shots' canonical JSON), so a truncated or edited
//! file is refused with the reason instead of being drawn from. A table is keyed by what
//! determines it: [`SplashTable::key`], a map from scene path (`grains.size`, `dem.k_n`, ...) to
//! value; [`SplashTable::check_key`] names every entry that differs from the scene's.

use std::collections::BTreeMap;

use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::{Contact, Ejectum};

/// The file format's version (refused if different).
pub const FORMAT: u32 = 2;

/// Why a table cannot be used.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum TableError {
    /// The bytes are not a table (truncated, or not JSON of a table).
    #[error(
        "not a splash table ({0}); it may be truncated: measure it again with `aeolian splash --table`"
    )]
    Unreadable(String),
    /// Another format version.
    #[error(
        "splash table format {found}, this build reads format {FORMAT}: measure it again with `aeolian splash --table`"
    )]
    Format {
        /// The file's version.
        found: u32,
    },
    /// The shots do not match their checksum.
    #[error(
        "the splash table's checksum does not match its shots (stored {stored:08x}, computed {computed:08x}): the file was altered or corrupted; measure it again"
    )]
    Checksum {
        /// Stored in the file.
        stored: u32,
        /// Computed from its shots.
        computed: u32,
    },
    /// A value the table cannot hold.
    #[error("splash table: {0}")]
    Invalid(String),
    /// Made for another sand, contact law or packing.
    #[error("the splash table was made for another scene: {}; measure one for this scene with `aeolian splash --table` (or leave bed.splash.table unset: the run then measures and caches one)", .0.join("; "))]
    OtherScene(Vec<String>),
}

/// One measured shot.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TableShot {
    /// Nominal impact speed (a grid speed) [m/s].
    pub speed: f64,
    /// Nominal impact angle below the horizontal (a grid angle) (degrees).
    pub angle_deg: f64,
    /// Impactor radius (m).
    pub radius: f64,
    /// The impactor's angular velocity at impact (rad/s, counter-clockwise positive, impact
    /// frame; −speed/radius is rolling the way it moves).
    pub spin: f64,
    /// Velocity at the surface when it rebounded (impact frame) [m/s]; `None`: it stayed.
    pub rebound: Option<DVec2>,
    /// Angular velocity when it rebounded (rad/s, impact frame; 0 when it stayed).
    pub rebound_spin: f64,
    /// The bed grains it ejected.
    pub ejecta: Vec<Ejectum>,
    /// Its contacts with bed grains until it rebounded (or the end of the shot).
    pub contacts: Vec<Contact>,
}

/// A measured splash table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SplashTable {
    /// File format version ([`FORMAT`]).
    pub format: u32,
    /// What determines the statistics: scene path → value (the sand, the contact law and its
    /// parameters, the bed's packing, gravity, the shot protocol).
    pub key: BTreeMap<String, String>,
    /// Mean diameter of the bed the shots were fired into (m).
    pub mean_diameter: f64,
    /// Grid impact speeds, ascending [m/s].
    pub speeds: Vec<f64>,
    /// Grid impact angles, ascending (degrees).
    pub angles_deg: Vec<f64>,
    /// Shots per condition.
    pub repeat: u32,
    /// The shots, condition by condition.
    pub shots: Vec<TableShot>,
    /// CRC-32 of the shots' JSON.
    pub checksum: u32,
    /// Wall time the measurement took (s) (information).
    pub wall_s: f64,
}

fn checksum_of(shots: &[TableShot]) -> u32 {
    // serde_json writes floats with exact round trips and in a fixed field order: canonical.
    let bytes = serde_json::to_vec(shots).unwrap_or_default();
    crc32fast::hash(&bytes)
}

impl SplashTable {
    /// A table of `shots` with its checksum, checked ([`SplashTable::validate`]).
    pub fn new(
        key: BTreeMap<String, String>,
        mean_diameter: f64,
        speeds: Vec<f64>,
        angles_deg: Vec<f64>,
        repeat: u32,
        shots: Vec<TableShot>,
        wall_s: f64,
    ) -> Result<Self, TableError> {
        let checksum = checksum_of(&shots);
        let table = Self {
            format: FORMAT,
            key,
            mean_diameter,
            speeds,
            angles_deg,
            repeat,
            shots,
            checksum,
            wall_s,
        };
        table.validate()?;
        Ok(table)
    }

    /// The table as JSON bytes.
    pub fn to_json(&self) -> Vec<u8> {
        serde_json::to_vec_pretty(self).expect("a table of finite numbers serializes")
    }

    /// Reads a table from JSON bytes, refusing a truncated, altered or invalid one.
    pub fn from_json(bytes: &[u8]) -> Result<Self, TableError> {
        #[derive(Deserialize)]
        struct Version {
            format: u32,
        }
        let version: Version =
            serde_json::from_slice(bytes).map_err(|e| TableError::Unreadable(e.to_string()))?;
        if version.format != FORMAT {
            return Err(TableError::Format {
                found: version.format,
            });
        }
        let table: Self =
            serde_json::from_slice(bytes).map_err(|e| TableError::Unreadable(e.to_string()))?;
        let computed = checksum_of(&table.shots);
        if computed != table.checksum {
            return Err(TableError::Checksum {
                stored: table.checksum,
                computed,
            });
        }
        table.validate()?;
        Ok(table)
    }

    /// Checks what a sampler relies on: ascending positive speeds, angles in (0, 90], every shot
    /// on the grid with finite values, and every condition measured.
    pub fn validate(&self) -> Result<(), TableError> {
        let bad = |m: String| Err(TableError::Invalid(m));
        if !(self.mean_diameter.is_finite() && self.mean_diameter > 0.0) {
            return bad(format!(
                "mean_diameter = {}: must be > 0",
                self.mean_diameter
            ));
        }
        if self.speeds.is_empty() || self.angles_deg.is_empty() {
            return bad("no speeds or no angles".into());
        }
        let ascending = |v: &[f64]| v.windows(2).all(|w| w[0] < w[1]);
        if !ascending(&self.speeds) || !self.speeds.iter().all(|v| v.is_finite() && *v > 0.0) {
            return bad(format!(
                "speeds {:?}: must be positive and ascending",
                self.speeds
            ));
        }
        if !ascending(&self.angles_deg)
            || !self
                .angles_deg
                .iter()
                .all(|a| a.is_finite() && *a > 0.0 && *a <= 90.0)
        {
            return bad(format!(
                "angles {:?}: must be ascending in (0, 90] degrees",
                self.angles_deg
            ));
        }
        let mut counts = vec![0usize; self.speeds.len() * self.angles_deg.len()];
        for (k, s) in self.shots.iter().enumerate() {
            let (Some(a), Some(b)) = (
                self.speeds.iter().position(|v| *v == s.speed),
                self.angles_deg.iter().position(|v| *v == s.angle_deg),
            ) else {
                return bad(format!(
                    "shot {k} at {} m/s, {}° is not on the grid",
                    s.speed, s.angle_deg
                ));
            };
            counts[a * self.angles_deg.len() + b] += 1;
            let finite = s.radius.is_finite()
                && s.radius > 0.0
                && s.spin.is_finite()
                && s.rebound_spin.is_finite()
                && s.rebound.is_none_or(|v| v.is_finite())
                && s.ejecta.iter().all(|e| {
                    e.radius.is_finite()
                        && e.radius > 0.0
                        && e.velocity.is_finite()
                        && e.dx.is_finite()
                        && e.spin.is_finite()
                })
                && s.contacts.iter().all(|c| {
                    c.normal_speed.is_finite()
                        && c.normal_speed >= 0.0
                        && c.partner_radius.is_finite()
                        && c.partner_radius > 0.0
                });
            if !finite {
                return bad(format!("shot {k} has a non-finite or non-positive value"));
            }
        }
        if let Some(empty) = counts.iter().position(|c| *c == 0) {
            let (a, b) = (empty / self.angles_deg.len(), empty % self.angles_deg.len());
            return bad(format!(
                "no shot at {} m/s, {}°",
                self.speeds[a], self.angles_deg[b]
            ));
        }
        Ok(())
    }

    /// Refuses the table for a scene whose key differs, naming every difference. Only the
    /// scene's entries are compared: a table may record more (how it was measured).
    pub fn check_key(&self, scene: &BTreeMap<String, String>) -> Result<(), TableError> {
        let mut differences = Vec::new();
        for (path, want) in scene {
            match self.key.get(path) {
                Some(have) if have == want => {}
                Some(have) => differences.push(format!("{path} = {have} (the scene has {want})")),
                None => differences.push(format!("{path} is not recorded (the scene has {want})")),
            }
        }
        if differences.is_empty() {
            Ok(())
        } else {
            Err(TableError::OtherScene(differences))
        }
    }

    /// The shots of condition (speed index `a`, angle index `b`).
    pub fn condition(&self, a: usize, b: usize) -> impl Iterator<Item = &TableShot> {
        let (v, th) = (self.speeds[a], self.angles_deg[b]);
        self.shots
            .iter()
            .filter(move |s| s.speed == v && s.angle_deg == th)
    }
}

/// A small table for the crate's tests: 2 speeds × 2 angles × 3 shots, the third of each
/// condition without rebound; no spins.
#[cfg(test)]
pub(crate) fn tiny() -> SplashTable {
    let mut shots = Vec::new();
    for &v in &[1.0, 2.0] {
        for &a in &[10.0, 30.0] {
            for k in 0..3 {
                shots.push(TableShot {
                    speed: v,
                    angle_deg: a,
                    radius: 1.2e-4 + 1e-6 * k as f64,
                    spin: 0.0,
                    rebound: (k != 2).then(|| DVec2::new(0.5 * v, 0.2 * v)),
                    rebound_spin: 0.0,
                    ejecta: vec![Ejectum {
                        radius: 1.3e-4,
                        velocity: DVec2::new(0.05, 0.3),
                        dx: 1e-4 * v,
                        spin: 0.0,
                    }],
                    contacts: vec![Contact {
                        normal_speed: 0.8 * v,
                        partner_radius: 1.25e-4,
                    }],
                });
            }
        }
    }
    let key = BTreeMap::from([
        ("dem.k_n".to_string(), "2000".to_string()),
        ("grains.size".to_string(), "Lognormal".to_string()),
    ]);
    SplashTable::new(key, 2.5e-4, vec![1.0, 2.0], vec![10.0, 30.0], 3, shots, 1.0).unwrap()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_table_round_trips_exactly() {
        let t = tiny();
        assert_eq!(SplashTable::from_json(&t.to_json()).unwrap(), t);
    }

    #[test]
    fn truncated_altered_and_foreign_tables_are_refused_with_the_reason() {
        let t = tiny();
        let bytes = t.to_json();
        let cut = SplashTable::from_json(&bytes[..bytes.len() / 2]).unwrap_err();
        assert!(matches!(cut, TableError::Unreadable(_)), "{cut}");
        assert!(cut.to_string().contains("truncated"));
        // One digit of one shot changed: still JSON of a table, but not the measured one.
        let text = String::from_utf8(bytes.clone()).unwrap();
        let altered = text.replacen("0.00013", "0.00014", 1);
        assert_ne!(altered, text);
        let e = SplashTable::from_json(altered.as_bytes()).unwrap_err();
        assert!(matches!(e, TableError::Checksum { .. }), "{e}");
        let other = text.replacen("\"format\": 2", "\"format\": 7", 1);
        assert_eq!(
            SplashTable::from_json(other.as_bytes()).unwrap_err(),
            TableError::Format { found: 7 }
        );
        let mut scene = t.key.clone();
        scene.insert("dem.k_n".into(), "600".into());
        let e = t.check_key(&scene).unwrap_err().to_string();
        assert!(e.contains("dem.k_n = 2000 (the scene has 600)"), "{e}");
        assert!(t.check_key(&t.key).is_ok());
    }

    #[test]
    fn a_grid_with_an_empty_condition_or_a_shot_off_the_grid_is_invalid() {
        let t = tiny();
        // The tiny table's grid with other shots.
        let with = |shots: Vec<TableShot>| {
            SplashTable::new(
                t.key.clone(),
                2.5e-4,
                t.speeds.clone(),
                t.angles_deg.clone(),
                3,
                shots,
                0.0,
            )
        };
        let mut shots = t.shots.clone();
        shots.retain(|s| !(s.speed == 2.0 && s.angle_deg == 30.0));
        let e = with(shots).unwrap_err();
        assert!(e.to_string().contains("no shot at 2 m/s, 30°"), "{e}");
        let mut shots = t.shots.clone();
        shots[0].speed = 1.5;
        let e = with(shots).unwrap_err();
        assert!(e.to_string().contains("not on the grid"), "{e}");
        let mut shots = t.shots.clone();
        shots[1].rebound = Some(DVec2::new(f64::NAN, 0.0));
        assert!(with(shots).is_err());
    }
}
