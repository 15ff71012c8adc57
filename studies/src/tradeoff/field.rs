//! Stage `field`: the electric field solvers, Direct (with ±K images), Periodic, LayerAveraged.
//!
//! # The problem
//!
//! A saltation layer of [`AIRBORNE`] charged grains (seeded by the scene's seed): sizes from the
//! scene's distribution, x uniform over the period L, heights `R + Exp(1 cm)` above the bed
//! surface (the e-folding height of the flux), charges of a mass-specific charge uniform in
//! [−60, +20] µC/kg (negative on the whole, as measured for saltating sand), as line charges
//! `λ = η q / D̄` (the scene's η; relative errors do not depend on it). The boundary is the scene's (grounded by default); the free boundary
//! is measured too, because without the plane the image sums converge differently.
//!
//! Two fields, as the run uses them:
//!
//! - at the **measurement column** `(L/2, y_s + heights)` (default solver Periodic);
//! - on the **airborne grains**, for the force `qE` (default solver LayerAveraged).
//!
//! The reference is the exact periodic lattice sum evaluated pair by pair with the reference kernel
//! [`efield::field_line_charge_periodic`] (plus the mirror images over a grounded plane), a code
//! path independent of the solvers' fast kernels. Error: RMS |ΔE| over the targets / RMS |E|.
//!
//! The knob: `Direct` with the ±K nearest x-images of every grain added (K = 0 is the draft's
//! model). The symmetric partial sums of the image series converge as `1/K` (the tail of
//! `Σ 1/n²` for E_y; E_x's `1/n` terms cancel in ± pairs), so **order 1 in K**, at a cost
//! `(2K + 1)` times Direct's; Periodic sums all images in closed form at about one Direct's cost,
//! and LayerAveraged replaces the pointwise field by its x-average (what it misses is the
//! grain-scale fluctuation, which does not fall with any knob).

use crate::Result;
use efield::{
    Boundary, Direct, FieldSolver, Geometry, LayerAveraged, Periodic, Sources,
    field_line_charge_periodic,
};
use glam::DVec2;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::{ChartSpec, Context, Point, StageReport};

/// Airborne grains of the stage's layer (the default scene holds about 50 in steady saltation,
/// several hundred while the flux develops).
pub const AIRBORNE: usize = 200;
/// E-folding height of the layer (m).
pub const LAYER_HEIGHT: f64 = 0.01;

/// Error measure at the measurement column.
pub const COLUMN: &str =
    "field at the measurement column: RMS |dE| / RMS |E| vs the exact periodic sum (grounded)";
/// Error measure at the measurement column without the plane.
pub const COLUMN_FREE: &str =
    "field at the measurement column, free boundary: RMS |dE| / RMS |E| vs the exact periodic sum";
/// Error measure on the airborne grains.
pub const FORCE: &str = "field on the airborne grains (force qE): RMS |dE| / RMS |E| vs the exact periodic sum (grounded)";

/// A charged saltation layer and its geometry.
#[derive(Clone, Debug)]
pub struct Layer {
    /// Grain centres (m) (y above the bed surface, the plane at y = 0).
    pub positions: Vec<DVec2>,
    /// Line densities [C/m].
    pub line_densities: Vec<f64>,
    /// Radii (m).
    pub radii: Vec<f64>,
    /// Period L (m).
    pub period: f64,
    /// Permittivity [F/m].
    pub permittivity: f64,
}

impl Layer {
    /// The stage's layer of `n` grains for the scene.
    pub fn new(ctx: &Context<'_>, n: usize) -> Self {
        let p = ctx.params;
        let mut rng = ChaCha8Rng::seed_from_u64(p.seed);
        let period = p.bed.length;
        let mean_diameter = p.bed.sizes.mean_diameter();
        let (mut positions, mut line_densities, mut radii) = (vec![], vec![], vec![]);
        for _ in 0..n {
            let r = 0.5 * p.bed.sizes.sample(&mut rng);
            let x = rng.random_range(0.0..period);
            let u: f64 = rng.random_range(f64::EPSILON..1.0);
            let y = r - LAYER_HEIGHT * u.ln();
            let mass = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3) * p.material.density;
            let q_over_m = rng.random_range(-60e-6..20e-6);
            positions.push(DVec2::new(x, y));
            line_densities.push(p.lateral_factor * q_over_m * mass / mean_diameter);
            radii.push(r);
        }
        Self {
            positions,
            line_densities,
            radii,
            period,
            permittivity: p.scene.field.permittivity,
        }
    }

    /// The sources.
    pub fn sources(&self) -> Result<Sources<'_>> {
        Ok(Sources::new(
            &self.positions,
            &self.line_densities,
            &self.radii,
        )?)
    }

    /// The geometry with `grounded` plane at the bed surface (y = 0) or free.
    pub fn geometry(&self, grounded: bool) -> Result<Geometry> {
        let boundary = if grounded {
            Boundary::Grounded { height: 0.0 }
        } else {
            Boundary::Free
        };
        Ok(Geometry::new(self.period, boundary, self.permittivity)?)
    }

    /// The exact field at `targets`, pair by pair with the reference periodic kernel.
    pub fn reference(&self, targets: &[DVec2], grounded: bool) -> Vec<DVec2> {
        targets
            .iter()
            .map(|&t| {
                let mut e = DVec2::ZERO;
                for ((&p, &l), &r) in self
                    .positions
                    .iter()
                    .zip(&self.line_densities)
                    .zip(&self.radii)
                {
                    e += field_line_charge_periodic(t - p, l, r, self.period, self.permittivity);
                    if grounded {
                        let image = DVec2::new(p.x, -p.y);
                        e += field_line_charge_periodic(
                            t - image,
                            -l,
                            r,
                            self.period,
                            self.permittivity,
                        );
                    }
                }
                e
            })
            .collect()
    }

    /// The layer with the ±K nearest x-images of every grain added (for `Direct`).
    pub fn with_images(&self, k: usize) -> Layer {
        let mut out = Layer {
            positions: Vec::with_capacity(self.positions.len() * (2 * k + 1)),
            line_densities: Vec::new(),
            radii: Vec::new(),
            ..self.clone()
        };
        for n in -(k as i64)..=(k as i64) {
            let shift = DVec2::new(n as f64 * self.period, 0.0);
            out.positions
                .extend(self.positions.iter().map(|&p| p + shift));
            out.line_densities.extend_from_slice(&self.line_densities);
            out.radii.extend_from_slice(&self.radii);
        }
        out
    }

    /// The field of `solver` (over this layer) at `targets`.
    pub fn field(&self, solver: &dyn FieldSolver, targets: &[DVec2]) -> Result<Vec<DVec2>> {
        let mut out = vec![DVec2::ZERO; targets.len()];
        solver.field_at(&self.sources()?, targets, &mut out)?;
        Ok(out)
    }
}

/// `RMS |a − b| / RMS |b|`.
pub fn relative_rms(a: &[DVec2], b: &[DVec2]) -> f64 {
    let num: f64 = a
        .iter()
        .zip(b)
        .map(|(x, y)| (*x - *y).length_squared())
        .sum();
    let den: f64 = b.iter().map(|y| y.length_squared()).sum();
    (num / den).sqrt()
}

/// Image counts K of the Direct sweep.
pub fn image_counts(quick: bool) -> Vec<usize> {
    if quick {
        vec![0, 1, 4, 16, 64]
    } else {
        vec![0, 1, 2, 4, 8, 16, 32, 64, 128]
    }
}

/// Method label of Direct with images.
pub const DIRECT: &str = "Direct + K images each side";

/// Runs the stage.
pub fn measure_stage(ctx: &Context<'_>) -> Result<StageReport> {
    super::single_threaded(|| run_here(ctx))?
}

fn run_here(ctx: &Context<'_>) -> Result<StageReport> {
    let layer = Layer::new(ctx, AIRBORNE);
    let field = &ctx.params.field;
    let column: Vec<DVec2> = field
        .heights()
        .iter()
        .map(|&h| DVec2::new(0.5 * layer.period, h))
        .collect();
    let grounded_default = field.boundary_kind() == efield::BoundaryKind::Grounded;
    let mut report = StageReport {
        notes: vec![format!(
            "{AIRBORNE} airborne grains over L = {} m, heights R + Exp({LAYER_HEIGHT} m); column at x = L/2, \
             {} heights; reference: the periodic lattice sum pair by pair (reference kernel)",
            layer.period,
            column.len()
        )],
        ..StageReport::default()
    };
    let targets_of = |measure: &str| -> Vec<DVec2> {
        if measure == FORCE {
            layer.positions.clone()
        } else {
            column.clone()
        }
    };
    for (measure, grounded) in [(COLUMN, true), (COLUMN_FREE, false), (FORCE, true)] {
        let targets = targets_of(measure);
        let reference = layer.reference(&targets, grounded);
        let geometry = layer.geometry(grounded)?;
        let default_boundary = grounded == grounded_default;
        for &k in &image_counts(ctx.quick) {
            let images = layer.with_images(k);
            let direct = Direct::new(geometry);
            let (wall, e) = ctx.timing.measure(|| images.field(&direct, &targets));
            let periods = (2 * k + 1) as f64;
            let mut point = Point::ok(
                DIRECT,
                "periods 2K+1",
                periods,
                wall,
                relative_rms(&e?, &reference),
                measure,
            );
            // K = 0 is the draft's Direct.
            if k == 0
                && default_boundary
                && ((measure == FORCE
                    && field.force_solver_kind() == efield::ForceSolverKind::Direct)
                    || (measure != FORCE && field.solver_kind() == efield::SolverKind::Direct))
            {
                point = point.default_setting();
            }
            report.points.push(point);
        }
        let solvers: [(&str, Box<dyn FieldSolver>); 2] = [
            ("Periodic", Box::new(Periodic::new(geometry))),
            ("LayerAveraged", Box::new(LayerAveraged::new(geometry))),
        ];
        for (name, solver) in solvers {
            let sources = layer.sources()?;
            let mut out = vec![DVec2::ZERO; targets.len()];
            let (wall, r) = ctx.timing.measure(|| {
                if measure == FORCE {
                    solver.field_on_sources(&sources, &mut out)
                } else {
                    solver.field_on_column(&sources, 0.5 * layer.period, field.heights(), &mut out)
                }
            });
            r?;
            let mut point = Point::ok(
                name,
                "none",
                0.0,
                wall,
                relative_rms(&out, &reference),
                measure,
            );
            let is_default = default_boundary
                && if measure == FORCE {
                    matches!(
                        (field.force_solver_kind(), name),
                        (efield::ForceSolverKind::Periodic, "Periodic")
                            | (efield::ForceSolverKind::LayerAveraged, "LayerAveraged")
                    )
                } else {
                    field.solver_kind() == efield::SolverKind::Periodic && name == "Periodic"
                };
            if is_default {
                point = point.default_setting();
            }
            report.points.push(point);
        }
    }
    // Errors at rounding level (Periodic against the reference kernel) are drawn at 1e-16.
    for p in &mut report.points {
        if p.error < 1e-16 {
            p.error = 1e-16;
        }
    }
    let y = "RMS |dE| / RMS |E|";
    report.charts = vec![
        ChartSpec::tradeoff("field: measurement column (grounded)", COLUMN, y),
        ChartSpec::tradeoff("field: force on the grains (grounded)", FORCE, y),
        ChartSpec::tradeoff("field: measurement column (free)", COLUMN_FREE, y),
        ChartSpec::map(
            "field: Direct against its image count",
            COLUMN,
            y,
            "periods summed, 2K + 1 (1 = the draft's Direct)",
            vec![],
        ),
    ];
    Ok(report)
}
