//! What `aeolian check` prints: the numbers a validated scene derives ([`SceneParams::derived`]).

use super::SceneParams;
use super::validate::TYPICAL_PACKING;

impl SceneParams {
    /// The diameter edges of the size classes q/m is measured in (m): `output.size_classes`, or,
    /// when that is empty, from the sand (the geometric mean of a `Bidisperse` sand's sizes, a
    /// `Table`'s inner sieve edges, a `Lognormal`'s median, a `Uniform`'s middle; none for one
    /// size). `k` edges make `k + 1` classes, the first from 0, the last to infinity.
    pub fn size_class_edges(&self) -> Vec<f64> {
        use bed_gen::SizeDistribution as Size;
        if !self.output.size_classes.is_empty() {
            return self.output.size_classes.clone();
        }
        match &self.scene.grains.size {
            Size::Monodisperse(_) => Vec::new(),
            Size::Uniform(u) => vec![0.5 * (u.min + u.max)],
            Size::Lognormal(l) => vec![l.median],
            Size::Bidisperse(b) => vec![(b.small * b.large).sqrt()],
            Size::Table(t) => t.diameters[1..t.diameters.len().saturating_sub(1).max(1)].to_vec(),
        }
    }

    /// Mean grain diameter of the size distribution (m) (the bed's own mean is measured on it).
    pub fn expected_mean_diameter(&self) -> f64 {
        self.bed.sizes.mean_diameter()
    }

    /// Derived numbers for `aeolian check`, grouped by section: each row's numbers and how they
    /// read. Every number is finite for any scene that validates (`tests/scene_properties.rs`).
    pub fn derived(&self) -> Vec<Derived> {
        let sizes = &self.bed.sizes;
        let d = sizes.mean_diameter();
        let (d_min, d_max) = (sizes.min_diameter(), sizes.max_diameter());
        let mass = std::f64::consts::PI / 6.0 * d.powi(3) * self.material.density;
        let (length, depth) = (self.bed.length, self.bed.depth);
        let count = self.bed.expected_count(TYPICAL_PACKING);
        let (rh, t) = (self.env.rh(), self.env.temperature());
        let (pd0, xi0) = (self.charging.pd0(), self.charging.xi0_ev());
        let mut rows = vec![
            Derived::new("grains: mean diameter", [d], format!("{d:.4e} m")),
            Derived::new(
                "grains: diameter range",
                [d_min, d_max],
                format!("[{d_min:.4e}, {d_max:.4e}] m"),
            ),
            Derived::new(
                "grains: mass of a mean grain",
                [mass],
                format!("{mass:.4e} kg"),
            ),
            Derived::new(
                "domain: length",
                [length, length / d],
                format!("{length} m ({:.0} mean diameters)", length / d),
            ),
            Derived::new(
                "domain: bed depth",
                [depth, depth / d],
                format!("{depth} m ({:.1} mean diameters)", depth / d),
            ),
            Derived::new(
                "domain: grains (estimate)",
                [count],
                format!("{count:.0} (bulk packing {TYPICAL_PACKING})"),
            ),
            Derived::new("env: relative humidity", [rh], format!("{rh} %")),
            Derived::new(
                "env: temperature",
                [t, t - charging::vapour::ZERO_CELSIUS],
                format!("{t} K ({:.2} °C)", t - charging::vapour::ZERO_CELSIUS),
            ),
            Derived::new(
                "charging: P_D(0) at this humidity",
                [pd0],
                format!("{pd0:.6}"),
            ),
            Derived::new(
                "charging: adsorption energy xi0",
                [xi0],
                format!("{xi0:.6} eV"),
            ),
        ];
        if let Some(b) = &self.bed_from {
            let n = b.data.atoms.len();
            rows.push(Derived::new(
                "domain: bed from file",
                [n as f64, 2.0 * b.r_min, 2.0 * b.r_max],
                format!(
                    "{}: {n} grains, diameters [{:.4e}, {:.4e}] m (bed depth and estimate above unused)",
                    b.path.display(),
                    2.0 * b.r_min,
                    2.0 * b.r_max
                ),
            ));
        }
        if let Some(rh) = self.charging.half_donor_rh() {
            rows.push(Derived::new(
                "charging: humidity of P_D(0) = 1/2",
                [rh],
                format!("{rh:.3} %"),
            ));
        }
        let w = &self.wind;
        let grid = w.grid();
        let (y0, lowest) = (w.roughness(), grid.widths()[0]);
        let u_1cm = w.log_law(0.01);
        let bound = wind::ColumnState::new(w).explicit_stability_bound();
        let heights = &self.scene.field.heights;
        let (t_c, dt2, dt2_bound) = (self.dem.contact_time(), self.dem.dt(), self.dem.dt_bound());
        let quiet = self.dem.quiet_time();
        let (dt1, interval, t_max) = (self.flight.dt, self.output.interval, self.run.t_max);
        let substeps = self.dem.substeps(dt1) as f64;
        let steps_per_row = (interval / dt1).round().max(1.0);
        // As the run loop counts: rows until t_max, forgiving a rounding of the last one.
        let rows_over_t_max = (t_max / interval * (1.0 - 1e-9)).ceil();
        let bins = (self.output.profile_top() / self.output.bin_height)
            .ceil()
            .max(1.0);
        rows.extend([
            Derived::new(
                "wind: roughness y0",
                [y0],
                match self.scene.wind.roughness {
                    None => format!("{y0:.4e} m (D/30)"),
                    Some(_) => format!("{y0:.4e} m"),
                },
            ),
            Derived::new(
                "wind: cells, lowest cell",
                [w.cells() as f64, lowest],
                format!("{}, {lowest:.3e} m", w.cells()),
            ),
            Derived::new(
                "wind: clean-air u at 1 cm",
                [u_1cm],
                format!("{u_1cm:.4} m/s (log law)"),
            ),
            Derived::new(
                "wind: explicit-scheme step bound",
                [bound],
                format!("{bound:.3e} s (the implicit default has none)"),
            ),
            Derived::new(
                "field: measurement heights",
                heights.iter().copied(),
                format!("{heights:?} m above the surface"),
            ),
            Derived::new(
                "dem: contact time of the lightest pair",
                [t_c],
                format!("{t_c:.4e} s"),
            ),
            Derived::new(
                "dem: contact step dt2",
                [dt2, dt2_bound],
                format!(
                    "{dt2:.4e} s = t_c/{:.1} (accuracy budget t_c/{}; refused above t_c/{} = {dt2_bound:.4e} s)",
                    t_c / dt2,
                    dem::ACCURACY_STEPS,
                    self.scene.dem.min_steps_per_contact
                ),
            ),
            Derived::new(
                "dem: quiescence time before rest",
                [quiet],
                format!(
                    "{quiet:.3e} s = {:.0} t_c (a grain in contact slower than dem.sleeping.speed \
                     that long falls asleep; one accelerating from rest below {:.2} m/s² may)",
                    quiet / t_c,
                    self.scene.dem.sleeping.speed / quiet
                ),
            ),
            Derived::new(
                "flight: dt1, contact sub-steps per dt1",
                [dt1, substeps],
                format!("{dt1:.3e} s, {substeps:.0}"),
            ),
            Derived::new(
                "output: flight steps per row",
                [steps_per_row],
                format!("{steps_per_row:.0}"),
            ),
            Derived::new(
                "output: rows over run.t_max",
                [rows_over_t_max],
                format!("{rows_over_t_max:.0}"),
            ),
            Derived::new(
                "output: profile bins",
                [bins],
                format!("{bins:.0} of {} m", self.output.bin_height),
            ),
            Derived::new(
                "run: flight steps over run.t_max",
                [t_max / dt1],
                format!("{:.0}", t_max / dt1),
            ),
        ]);
        rows
    }
}

/// One row of `aeolian check`: a derived quantity, its numbers, and how they read.
#[derive(Clone, Debug, PartialEq)]
pub struct Derived {
    /// What is derived (`"dem: contact step dt2"`).
    pub quantity: &'static str,
    /// The numbers the row shows, in SI units.
    pub values: Vec<f64>,
    /// The row as printed, with its units.
    pub text: String,
}

impl Derived {
    fn new(quantity: &'static str, values: impl IntoIterator<Item = f64>, text: String) -> Self {
        Self {
            quantity,
            values: values.into_iter().collect(),
            text,
        }
    }
}
