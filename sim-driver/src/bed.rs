//! The bed of a scene: generated (the `domain.generator` match) or read from a LAMMPS data file
//! (`domain.bed_from`), and measured.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use bed_gen::analysis::{self, CONTACT_TOLERANCE, Coordination};
use bed_gen::{Bed, BedGenerator};
use glam::DVec2;

use crate::Result;
use crate::io::lammps::{self, LammpsData};
use crate::scene::{MAX_GRAINS, SceneError, SceneParams};

/// A bed and what it is like.
#[derive(Clone, Debug)]
pub struct BedReport {
    /// The grains.
    pub bed: Bed,
    /// Bulk area fraction.
    pub packing_fraction: f64,
    /// Contacts (tolerance [`CONTACT_TOLERANCE`]).
    pub coordination: Coordination,
    /// Measured surface height y_s (m) (DESIGN section 1).
    pub surface: f64,
    /// Mean diameter D̄ of the grains (m).
    pub mean_diameter: f64,
    /// Wall time of the generation (s).
    pub wall_s: f64,
    /// What an imported bed brings besides positions and radii: the grains' velocities, spins
    /// and densities. `None` for a generated bed (at rest, density `grains.density`).
    pub imported: Option<ImportedGrains>,
}

/// The per-grain state of an imported bed, aligned with [`BedReport::bed`].
#[derive(Clone, Debug, PartialEq)]
pub struct ImportedGrains {
    /// The file.
    pub source: PathBuf,
    /// Velocities (vx, vy) [m/s] (zero when the file has no `Velocities` section).
    pub velocities: Vec<DVec2>,
    /// Angular velocities about z [rad/s].
    pub spins: Vec<f64>,
    /// Densities [kg/m³] (equal to `grains.density` within 1e-6, the file's exact values).
    pub densities: Vec<f64>,
}

/// A bed read from a LAMMPS/LIGGGHTS data file (`domain.bed_from`), checked against the scene.
#[derive(Clone)]
pub struct ImportedBed {
    /// The file.
    pub path: PathBuf,
    /// Its contents.
    pub data: Arc<LammpsData>,
    /// Smallest radius (m).
    pub r_min: f64,
    /// Largest radius (m).
    pub r_max: f64,
    /// Mean diameter (m).
    pub mean_diameter: f64,
}

impl std::fmt::Debug for ImportedBed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ImportedBed")
            .field("path", &self.path)
            .field("atoms", &self.data.atoms.len())
            .field("r_min", &self.r_min)
            .field("r_max", &self.r_max)
            .finish()
    }
}

/// Relative tolerance of the period and density checks: the file's decimal digits, not physics.
const FILE_TOLERANCE: f64 = 1e-6;

impl ImportedBed {
    /// Reads `path` and checks it against the scene: the period `xhi − xlo` equals `length`
    /// (`domain.length`), every density equals `density` (`grains.density`), the bed is 2D
    /// (z = 0) and above the floor y = 0 (centres at least half a radius up, as the DEM requires).
    /// Errors name the scene field to change, the atom and its line.
    pub fn load(path: &Path, length: f64, density: f64) -> Result<Self, SceneError> {
        let shown = path.display().to_string();
        let data = lammps::read(path)
            .map_err(|e| SceneError::invalid("domain.bed_from", &shown, e.to_string()))?;
        let bad = |reason: String| SceneError::invalid("domain.bed_from", &shown, reason);
        let period = data.period();
        if (period - length).abs() > FILE_TOLERANCE * length {
            return Err(SceneError::invalid(
                "domain.length",
                length,
                format!(
                    "the bed file {shown} is periodic over x in [{}, {}], a period of {period} m: \
                     set domain.length = {period}",
                    data.x_bounds[0], data.x_bounds[1]
                ),
            ));
        }
        if data.atoms.is_empty() {
            return Err(bad("the file has no atoms".into()));
        }
        if data.atoms.len() as f64 > MAX_GRAINS {
            return Err(bad(format!(
                "{} atoms is more than the {MAX_GRAINS:.0e} grains the driver accepts",
                data.atoms.len()
            )));
        }
        let at = |a: &lammps::SphereAtom| format!("atom {} (line {})", a.id, a.line);
        let (mut r_min, mut r_max, mut d_sum) = (f64::INFINITY, 0.0_f64, 0.0);
        let [xlo, xhi] = data.x_bounds;
        for a in &data.atoms {
            if (a.density - density).abs() > FILE_TOLERANCE * density {
                return Err(SceneError::invalid(
                    "grains.density",
                    density,
                    format!(
                        "{} of the bed file {shown} has density {} kg/m³: set grains.density to the file's \
                         (beds of mixed densities are not supported)",
                        at(a),
                        a.density
                    ),
                ));
            }
            let r = 0.5 * a.diameter;
            let [x, y, z] = a.position;
            if z.abs() > FILE_TOLERANCE * length {
                return Err(bad(format!(
                    "{} is at z = {z} m: the bed must be 2D (z = 0, LAMMPS `dimension 2`)",
                    at(a)
                )));
            }
            let slack = FILE_TOLERANCE * length;
            if x < xlo - slack || x > xhi + slack {
                return Err(bad(format!(
                    "{} is at x = {x} m, outside the box [{xlo}, {xhi}]",
                    at(a)
                )));
            }
            if y < 0.5 * r {
                return Err(bad(format!(
                    "{} has its centre at y = {y} m with radius {r} m: the floor is y = 0, and a \
                     grain must be at least half a radius above it (shift the file's y so the floor wall is at 0)",
                    at(a)
                )));
            }
            r_min = r_min.min(r);
            r_max = r_max.max(r);
            d_sum += a.diameter;
        }
        Ok(Self {
            path: path.to_path_buf(),
            mean_diameter: d_sum / data.atoms.len() as f64,
            data: Arc::new(data),
            r_min,
            r_max,
        })
    }

    /// The bed (x moved to `[0, L)` from `xlo`) and the grains' velocities, spins and densities.
    pub fn grains(&self) -> (Bed, ImportedGrains) {
        let d = &self.data;
        let length = d.period();
        let mut bed = Bed::new(length);
        let n = d.atoms.len();
        let mut imported = ImportedGrains {
            source: self.path.clone(),
            velocities: Vec::with_capacity(n),
            spins: Vec::with_capacity(n),
            densities: Vec::with_capacity(n),
        };
        for a in &d.atoms {
            let x = (a.position[0] - d.x_bounds[0]).rem_euclid(length);
            bed.push(DVec2::new(x, a.position[1]), 0.5 * a.diameter);
            imported
                .velocities
                .push(DVec2::new(a.velocity[0], a.velocity[1]));
            imported.spins.push(a.angular_velocity[2]);
            imported.densities.push(a.density);
        }
        (bed, imported)
    }
}

/// The generator the scene asks for. To add one, add a `domain.generator` variant and an arm here.
pub fn generator(params: &SceneParams) -> &dyn BedGenerator {
    &params.generator
}

/// The scene's bed, generated (or read, with `domain.bed_from`) and measured;
/// `progress(placed)` is called now and then during a generation.
pub fn build(params: &SceneParams, progress: &mut dyn FnMut(usize)) -> Result<BedReport> {
    let start = Instant::now();
    let (bed, imported) = match &params.bed_from {
        Some(file) => {
            let (bed, grains) = file.grains();
            (bed, Some(grains))
        }
        None => (
            generator(params).generate(&params.bed, params.seed, progress)?,
            None,
        ),
    };
    let wall_s = start.elapsed().as_secs_f64();
    Ok(BedReport {
        packing_fraction: analysis::bulk_packing_fraction(&bed),
        coordination: analysis::coordination(&bed, CONTACT_TOLERANCE),
        surface: analysis::surface_height(&bed),
        mean_diameter: bed.mean_diameter(),
        wall_s,
        bed,
        imported,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn anchor() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../shared/anchors/lammps-bed10k/bed10k_settled.data")
    }

    #[test]
    fn the_anchor_bed_is_imported_with_its_velocities() {
        let b = ImportedBed::load(&anchor(), 0.05, 2650.0).unwrap();
        assert_eq!(b.data.atoms.len(), 10_000);
        assert!(b.r_min >= 1e-4 && b.r_max <= 1.5e-4, "{b:?}");
        let (bed, g) = b.grains();
        assert_eq!(bed.len(), 10_000);
        assert_eq!(g.velocities.len(), 10_000);
        assert!(g.spins.iter().any(|w| *w != 0.0));
        assert!(bed.centers.iter().all(|c| (0.0..0.05).contains(&c.x)));
        // LAMMPS's settled bed: surface 12.33 mm, bulk packing 0.817 (its README, 1 mm columns);
        // ours measures it with its own bins, so only the order is compared.
        let s = analysis::surface_height(&bed);
        assert!((0.0115..0.013).contains(&s), "surface {s}");
    }

    #[test]
    fn a_mismatched_scene_is_refused_naming_the_field_to_change() {
        let e = ImportedBed::load(&anchor(), 0.5, 2650.0).unwrap_err();
        assert!(
            matches!(&e, SceneError::Invalid { path, reason, .. } if path == "domain.length" && reason.contains("0.05")),
            "{e}"
        );
        let e = ImportedBed::load(&anchor(), 0.05, 2500.0).unwrap_err();
        assert!(
            matches!(&e, SceneError::Invalid { path, reason, .. } if path == "grains.density" && reason.contains("line")),
            "{e}"
        );
        let e = ImportedBed::load(Path::new("/nonexistent.data"), 0.05, 2650.0).unwrap_err();
        assert!(
            matches!(&e, SceneError::Invalid { path, .. } if path == "domain.bed_from"),
            "{e}"
        );
    }
}
