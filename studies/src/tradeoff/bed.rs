//! Stage `bed`: AFT-MEP's `candidates` against packing and closeness to exact minimum energy.
//!
//! # The problem
//!
//! AFT-MEP places each disk at the lowest valid resting point among the `candidates` lowest gaps
//! of the front, ranked by their height for the *mean* radius; the exact minimum-energy placement
//! looks at every gap for the disk's own radius. Once `candidates` covers the whole front, the bed
//! is the exact minimum-energy bed, bit for bit. How many candidates that takes grows with the
//! front's length (a narrow pit that takes a small disk lowest ranks far down for the mean
//! radius), so the stage uses a strip of [`STRIP_DIAMETERS`] mean diameters (0.05 m at the default
//! sizes; 0.025 m in quick mode) with the scene's sizes and depth, where 1024 candidates (the
//! generator's maximum) are the exact bed: the stage checks that 512 and 1024 give the same bed.
//!
//! Errors against the exact bed, averaged over [`SEEDS`] seeds from the scene's (the beds of two
//! settings are different realizations of the same process, so one pair differs by realization
//! noise, ±0.002 in packing for 2000 disks):
//!
//! - **potential energy**: `(E − E_ref) / E_ref`, `E = Σ m_i g y_i` over the same disks (a fixed
//!   count, the same radii in the same order): what minimum-energy placement minimizes;
//! - **packing**: `φ_ref − φ`, the bulk area fraction;
//! - and, as a check rather than a chart, whether a setting reproduces the exact bed disk for disk
//!   ([`BedErrors::moved`]): any change of one placement changes the front and so almost every
//!   later one (about 90 % of the disks move), until the candidates cover the front and none does.
//!
//! No order of convergence is promised: the error falls with `candidates` until it reaches the
//! realization noise (a few tens of candidates), and vanishes once the front is covered.

use crate::{Error, Result};
use bed_gen::analysis;
use bed_gen::{AftMep, AftMepConfig, Bed, BedGenerator, BedSpec};

use super::{ChartSpec, Context, Point, StageReport};
use sim_driver::scene::GeneratorConfig;

/// Candidates of the reference bed: the generator's maximum, every gap of the stage's front.
pub const REFERENCE_CANDIDATES: usize = 1024;
/// Length of the stage's strip in mean diameters (quick mode: half).
pub const STRIP_DIAMETERS: f64 = 200.0;
/// Seeds averaged (quick mode: 2).
pub const SEEDS: u64 = 6;

/// Error measure: potential energy.
pub const ENERGY: &str = "potential energy: (E - E_exact) / E_exact (exact MEP: candidates = 1024)";
/// Error measure: packing fraction.
pub const PACKING: &str = "bulk packing fraction: phi_exact - phi (exact MEP: candidates = 1024)";

/// Method label.
pub const METHOD: &str = "AFT-MEP";

/// The candidates of the sweep.
pub fn candidate_counts(quick: bool) -> Vec<usize> {
    if quick {
        vec![1, 2, 4, 8, 32, 512]
    } else {
        vec![1, 2, 3, 4, 6, 8, 12, 16, 32, 64, 128, 256, 512]
    }
}

/// The stage's strip: the scene's sizes and depth on [`STRIP_DIAMETERS`] mean diameters (at most
/// the scene's length), with a fixed grain count (the expected count at packing 0.83), so that
/// every setting places the same disks.
pub fn spec(ctx: &Context<'_>) -> Result<BedSpec> {
    let p = ctx.params;
    let d = p.bed.sizes.mean_diameter();
    let length = (ctx.pick(1.0, 0.5) * STRIP_DIAMETERS * d).min(p.bed.length);
    let depth = p.bed.depth;
    let setup = |e: bed_gen::BedError| Error::setup("the strip of the bed trade-off")(e.into());
    let probe = BedSpec::new(length, depth, None, &p.scene.grains.size).map_err(setup)?;
    let count = probe
        .expected_count(sim_driver::scene::TYPICAL_PACKING)
        .floor() as usize;
    // Twice the depth: the count, not the depth, ends the bed.
    BedSpec::new(
        length,
        2.0 * depth,
        Some(count.max(1)),
        &p.scene.grains.size,
    )
    .map_err(setup)
}

/// A bed generated with `candidates`.
pub fn generate(spec: &BedSpec, seed: u64, candidates: usize) -> Result<Bed> {
    let generator = AftMep::try_from(&AftMepConfig { candidates })?;
    Ok(generator.generate(spec, seed, &mut |_| {})?)
}

/// `Σ r³ y`: the potential energy of the grains (spheres of mass `4/3 π r³ ρ_p`) in units of
/// `4/3 π ρ_p g` (m⁴): what minimum-energy placement minimizes.
pub fn potential_energy(bed: &Bed) -> f64 {
    bed.centers
        .iter()
        .zip(&bed.radii)
        .map(|(c, r)| r.powi(3) * c.y)
        .sum()
}

/// What a setting gives, averaged over the seeds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BedErrors {
    /// Mean relative excess of potential energy over the exact bed.
    pub energy: f64,
    /// Mean packing deficit against the exact bed.
    pub packing: f64,
    /// Mean fraction of disks placed elsewhere than in the exact bed.
    pub moved: f64,
}

/// The errors of `beds` against `reference` (one per seed, same order): the seed means, as
/// magnitudes (beyond a few tens of candidates the mean is realization noise of either sign).
pub fn errors(beds: &[Bed], reference: &[Bed]) -> BedErrors {
    let n = beds.len() as f64;
    let mut e = BedErrors {
        energy: 0.0,
        packing: 0.0,
        moved: 0.0,
    };
    for (b, r) in beds.iter().zip(reference) {
        let er = potential_energy(r);
        e.energy += (potential_energy(b) - er) / er / n;
        e.packing += (analysis::bulk_packing_fraction(r) - analysis::bulk_packing_fraction(b)) / n;
        e.moved += moved_fraction(b, r) / n;
    }
    e.energy = e.energy.abs();
    e.packing = e.packing.abs();
    e
}

/// The beds of every seed with `candidates`.
pub fn generate_all(spec: &BedSpec, seeds: &[u64], candidates: usize) -> Result<Vec<Bed>> {
    seeds
        .iter()
        .map(|&s| generate(spec, s, candidates))
        .collect()
}

/// The fraction of disks of `bed` whose centre differs from `reference`'s (same order).
pub fn moved_fraction(bed: &Bed, reference: &Bed) -> f64 {
    let n = bed.len().min(reference.len());
    let moved = bed
        .centers
        .iter()
        .zip(&reference.centers)
        .filter(|(a, b)| a != b)
        .count()
        + bed.len().abs_diff(reference.len());
    moved as f64 / n.max(1) as f64
}

/// Runs the stage.
pub fn measure_stage(ctx: &Context<'_>) -> Result<StageReport> {
    let spec = spec(ctx)?;
    let seeds: Vec<u64> = (0..ctx.pick(SEEDS, 2))
        .map(|k| ctx.params.seed + k)
        .collect();
    let per_bed = 1.0 / seeds.len() as f64;
    let default_candidates = match &ctx.params.scene.domain.generator {
        GeneratorConfig::AftMep(c) => c.candidates,
    };
    let (ref_wall, reference) = ctx
        .timing
        .measure(|| generate_all(&spec, &seeds, REFERENCE_CANDIDATES));
    let reference = reference?;
    let phi_ref = reference
        .iter()
        .map(analysis::bulk_packing_fraction)
        .sum::<f64>()
        * per_bed;
    let mut report = StageReport {
        notes: vec![format!(
            "strip of {} grains on L = {} m, {} seeds; exact MEP (candidates = {REFERENCE_CANDIDATES}): \
             packing {phi_ref:.5}, {:.3e} s per bed",
            reference[0].len(),
            spec.length,
            seeds.len(),
            ref_wall * per_bed
        )],
        ..StageReport::default()
    };
    let mut counts = candidate_counts(ctx.quick);
    if !counts.contains(&default_candidates) {
        counts.push(default_candidates);
        counts.sort_unstable();
    }
    let mut exact_from = None;
    for &c in &counts {
        let (wall, beds) = ctx.timing.measure(|| generate_all(&spec, &seeds, c));
        let wall = wall * per_bed;
        let e = errors(&beds?, &reference);
        if e.moved == 0.0 && exact_from.is_none() {
            exact_from = Some(c);
        } else if e.moved > 0.0 {
            exact_from = None;
        }
        let points = [
            Point::ok(METHOD, "candidates", c as f64, wall, e.energy, ENERGY),
            Point::ok(METHOD, "candidates", c as f64, wall, e.packing, PACKING),
        ];
        for mut p in points {
            if c == default_candidates {
                p = p.default_setting();
            }
            report.points.push(p);
        }
    }
    report.notes.push(match exact_from {
        Some(c) => format!("from candidates = {c} on, every bed is the exact MEP bed (every disk in place)"),
        None => format!(
            "no setting below {REFERENCE_CANDIDATES} reproduces the exact MEP bed: the front is longer than the sweep"
        ),
    });
    report.charts = vec![
        ChartSpec::tradeoff(
            "bed: potential energy above exact MEP",
            ENERGY,
            "(E - E_exact) / E_exact",
        ),
        ChartSpec::tradeoff("bed: packing below exact MEP", PACKING, "phi_exact - phi"),
        ChartSpec::map(
            "bed: packing against candidates",
            PACKING,
            "phi_exact - phi",
            "candidates",
            vec![],
        ),
    ];
    Ok(report)
}
