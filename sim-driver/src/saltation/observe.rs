//! What is measured (DESIGN section 8; the draft's eqs. 11–12): profiles in horizontal bins over the
//! whole length L, averaged over the flight steps of an output interval.
//!
//! A 2D grain stands for a row of `η / D̄` grains per metre across the wind, so a sum over the grains
//! of a bin of height `Δy` turns into a density per unit volume with the factor `η / (D̄ L Δy)`:
//!
//! - eq. 11: `M_h = η Σ m v_x / (L Δy D̄)` and `M_v = η Σ m v_y / (L Δy D̄)` [kg m⁻² s⁻¹] (net fluxes:
//!   the draft's `m→ẋ→ − m←ẋ←` with speeds as magnitudes), and the upward part of `M_v` alone;
//!   the total flux `Q = Σ M_h Δy` [kg m⁻¹ s⁻¹];
//! - eq. 12: the charge-to-mass ratio of the airborne grains per bin, as instruments measure it,
//!   `Σ q / Σ m` [C/kg], and the draft's per-volume quantity `η Σ (q/m) / (L Δy D̄)` [C kg⁻¹ m⁻³].

use serde::{Deserialize, Serialize};

/// One airborne grain as the observables see it.
#[derive(Clone, Copy, Debug)]
pub struct Sample {
    /// Height above the bed surface (m).
    pub height: f64,
    /// Mass (kg).
    pub mass: f64,
    /// Velocity [m/s].
    pub vx: f64,
    /// Vertical velocity [m/s].
    pub vy: f64,
    /// Charge (C).
    pub charge: f64,
    /// Diameter (m) (for the size classes).
    pub diameter: f64,
}

/// Sums over the samples of one output interval, per bin.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct ProfileAccumulator {
    bin_height: f64,
    samples: u64,
    momentum_x: Vec<f64>,
    momentum_y: Vec<f64>,
    momentum_up: Vec<f64>,
    mass: Vec<f64>,
    charge: Vec<f64>,
    q_over_m: Vec<f64>,
    count: Vec<f64>,
    /// Diameter edges of the size classes (m) (`k` edges, `k + 1` classes).
    size_edges: Vec<f64>,
    /// Charge per size class (C).
    size_charge: Vec<f64>,
    /// Mass per size class (kg).
    size_mass: Vec<f64>,
    /// Charge per size class and bin (C), class-major (`class * bins + bin`).
    size_bin_charge: Vec<f64>,
    /// Mass per size class and bin (kg), class-major.
    size_bin_mass: Vec<f64>,
}

/// Profiles and totals of one output interval.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Profiles {
    /// Bin centre heights above the bed surface (m).
    pub heights: Vec<f64>,
    /// Horizontal mass flux density `M_h` [kg m⁻² s⁻¹].
    pub flux_h: Vec<f64>,
    /// Net vertical mass flux density `M_v` [kg m⁻² s⁻¹].
    pub flux_v: Vec<f64>,
    /// Upward mass flux density [kg m⁻² s⁻¹].
    pub flux_up: Vec<f64>,
    /// Mass-weighted charge-to-mass ratio `Σq/Σm` [C/kg] (NaN in an empty bin).
    pub q_over_m: Vec<f64>,
    /// The draft's eq. 12, `η Σ(q/m) / (L Δy D̄)` [C kg⁻¹ m⁻³].
    pub q_over_m_per_volume: Vec<f64>,
    /// Mean number of airborne (2D) grains in the bin.
    pub airborne: Vec<f64>,
    /// Total flux `Q = Σ M_h Δy` [kg m⁻¹ s⁻¹].
    pub flux: f64,
    /// `Σq/Σm` over every airborne grain [C/kg] (NaN without any).
    pub q_over_m_total: f64,
    /// Mean number of airborne grains.
    pub airborne_total: f64,
    /// Mean mass of the airborne (2D) grains (kg).
    pub airborne_mass: f64,
    /// `Σq/Σm` per size class and bin [C/kg], `[class][bin]` (NaN in an empty bin): the
    /// profile of each class's charge, which a sieved or mixed sand's field follows.
    pub q_over_m_sizes: Vec<Vec<f64>>,
}

impl ProfileAccumulator {
    /// An accumulator of `bins` bins of height `bin_height` (m) from the bed surface up.
    pub fn new(bins: usize, bin_height: f64) -> Self {
        let zeros = vec![0.0; bins];
        Self {
            bin_height,
            samples: 0,
            momentum_x: zeros.clone(),
            momentum_y: zeros.clone(),
            momentum_up: zeros.clone(),
            mass: zeros.clone(),
            charge: zeros.clone(),
            q_over_m: zeros.clone(),
            count: zeros.clone(),
            size_edges: Vec::new(),
            size_charge: vec![0.0],
            size_mass: vec![0.0],
            size_bin_charge: zeros.clone(),
            size_bin_mass: zeros,
        }
    }

    /// The same, measuring q/m also in the size classes of the diameter `edges` (m) (ascending).
    pub fn with_size_classes(mut self, edges: &[f64]) -> Self {
        self.size_edges = edges.to_vec();
        self.size_charge = vec![0.0; edges.len() + 1];
        self.size_mass = vec![0.0; edges.len() + 1];
        let cells = self.count.len() * (edges.len() + 1);
        self.size_bin_charge = vec![0.0; cells];
        self.size_bin_mass = vec![0.0; cells];
        self
    }

    /// `Σq/Σm` of the airborne grains in each size class [C/kg] (NaN where none was), and the
    /// class's mean airborne mass per flight step (kg) (to weight intervals by).
    pub fn q_over_m_by_size(&self) -> Vec<(f64, f64)> {
        let n = self.samples.max(1) as f64;
        self.size_charge
            .iter()
            .zip(&self.size_mass)
            .map(|(q, m)| (if *m > 0.0 { q / m } else { f64::NAN }, m / n))
            .collect()
    }

    /// Adds one sample of the airborne grains (one flight step). Grains below the surface or
    /// above the top bin count in the totals' bins only where they fall: heights are clamped to
    /// the bins (a grain just below `y_s` counts in the lowest bin).
    pub fn add(&mut self, grains: impl IntoIterator<Item = Sample>) {
        let bins = self.count.len();
        for g in grains {
            let k = ((g.height / self.bin_height).max(0.0) as usize).min(bins - 1);
            self.momentum_x[k] += g.mass * g.vx;
            self.momentum_y[k] += g.mass * g.vy;
            if g.vy > 0.0 {
                self.momentum_up[k] += g.mass * g.vy;
            }
            self.mass[k] += g.mass;
            self.charge[k] += g.charge;
            self.q_over_m[k] += g.charge / g.mass;
            self.count[k] += 1.0;
            let c = self.size_edges.partition_point(|e| *e <= g.diameter);
            self.size_charge[c] += g.charge;
            self.size_mass[c] += g.mass;
            self.size_bin_charge[c * bins + k] += g.charge;
            self.size_bin_mass[c * bins + k] += g.mass;
        }
        self.samples += 1;
    }

    /// Number of samples added since the last reset.
    pub fn samples(&self) -> u64 {
        self.samples
    }

    /// The interval's profiles, with the lateral factor `eta / mean_diameter` and the domain
    /// length `length`.
    pub fn profiles(&self, eta: f64, mean_diameter: f64, length: f64) -> Profiles {
        let n = self.samples.max(1) as f64;
        let density = eta / (mean_diameter * length * self.bin_height) / n;
        let scale = |v: &Vec<f64>| v.iter().map(|s| s * density).collect::<Vec<_>>();
        let flux_h = scale(&self.momentum_x);
        let ratio = |q: f64, m: f64| if m > 0.0 { q / m } else { f64::NAN };
        let (q_all, m_all): (f64, f64) = (self.charge.iter().sum(), self.mass.iter().sum());
        Profiles {
            heights: (0..self.count.len())
                .map(|k| (k as f64 + 0.5) * self.bin_height)
                .collect(),
            flux: flux_h.iter().sum::<f64>() * self.bin_height,
            flux_h,
            flux_v: scale(&self.momentum_y),
            flux_up: scale(&self.momentum_up),
            q_over_m: self
                .charge
                .iter()
                .zip(&self.mass)
                .map(|(q, m)| ratio(*q, *m))
                .collect(),
            q_over_m_per_volume: scale(&self.q_over_m),
            airborne: self.count.iter().map(|c| c / n).collect(),
            q_over_m_total: ratio(q_all, m_all),
            airborne_total: self.count.iter().sum::<f64>() / n,
            airborne_mass: m_all / n,
            q_over_m_sizes: self
                .size_bin_charge
                .chunks(self.count.len())
                .zip(self.size_bin_mass.chunks(self.count.len()))
                .map(|(q, m)| q.iter().zip(m).map(|(q, m)| ratio(*q, *m)).collect())
                .collect(),
        }
    }

    /// The charge-to-mass ratio where an instrument at height `h` above the surface samples
    /// (Schmidt et al. 1998 at 5 cm): `Σq / Σm` over the bin that holds `h` and its two
    /// neighbours (±1 bin, so that a 2 mm bin's few grains are not the whole sample), and the
    /// interval's mean airborne mass in those bins per flight step (kg) (to weight intervals by).
    /// NaN where no grain was; a height above the top bin has no sample.
    pub fn q_over_m_near(&self, heights: &[f64]) -> Vec<(f64, f64)> {
        let bins = self.count.len();
        let n = self.samples.max(1) as f64;
        heights
            .iter()
            .map(|&h| {
                let k = (h / self.bin_height).floor();
                if !(k >= 0.0 && (k as usize) < bins) {
                    return (f64::NAN, 0.0);
                }
                let k = k as usize;
                let range = k.saturating_sub(1)..=(k + 1).min(bins - 1);
                let q: f64 = self.charge[range.clone()].iter().sum();
                let m: f64 = self.mass[range].iter().sum();
                (if m > 0.0 { q / m } else { f64::NAN }, m / n)
            })
            .collect()
    }

    /// Clears the sums for the next interval.
    pub fn reset(&mut self) {
        for v in [
            &mut self.momentum_x,
            &mut self.momentum_y,
            &mut self.momentum_up,
            &mut self.mass,
            &mut self.charge,
            &mut self.q_over_m,
            &mut self.count,
            &mut self.size_charge,
            &mut self.size_mass,
            &mut self.size_bin_charge,
            &mut self.size_bin_mass,
        ] {
            v.iter_mut().for_each(|x| *x = 0.0);
        }
        self.samples = 0;
    }
}

/// The e-folding height λ of an exponential `M_h ∝ exp(−y/λ)` fitted to a flux profile by least
/// squares on `ln M_h`, weighted by `M_h` (so empty, noisy high bins do not dominate); `None` with
/// fewer than three positive bins or a profile that does not decay.
pub fn e_folding_height(heights: &[f64], flux: &[f64]) -> Option<f64> {
    let pts: Vec<(f64, f64, f64)> = heights
        .iter()
        .zip(flux)
        .filter(|(_, f)| **f > 0.0 && f.is_finite())
        .map(|(y, f)| (*y, f.ln(), *f))
        .collect();
    if pts.len() < 3 {
        return None;
    }
    let w: f64 = pts.iter().map(|p| p.2).sum();
    let my = pts.iter().map(|p| p.2 * p.0).sum::<f64>() / w;
    let ml = pts.iter().map(|p| p.2 * p.1).sum::<f64>() / w;
    let cov: f64 = pts.iter().map(|p| p.2 * (p.0 - my) * (p.1 - ml)).sum();
    let var: f64 = pts.iter().map(|p| p.2 * (p.0 - my) * (p.0 - my)).sum();
    let slope = cov / var;
    (slope < 0.0).then(|| -1.0 / slope)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flux_of_one_grain_is_its_momentum_times_the_lateral_density() {
        let mut acc = ProfileAccumulator::new(10, 2e-3);
        let g = Sample {
            height: 5e-3,
            mass: 2e-8,
            vx: 3.0,
            vy: -1.0,
            charge: -1e-13,
            diameter: 2.5e-4,
        };
        acc.add([g]);
        acc.add([g]);
        let (eta, d, l) = (0.8, 2.5e-4, 0.5);
        let p = acc.profiles(eta, d, l);
        // Q = η m v_x / (D̄ L): one grain row of η/D̄ grains per metre across, spread over L.
        assert!((p.flux - eta * 2e-8 * 3.0 / (d * l)).abs() < 1e-18);
        assert_eq!(p.airborne[2], 1.0);
        assert!((p.q_over_m[2] - (-1e-13 / 2e-8)).abs() < 1e-18);
        assert!(p.q_over_m[0].is_nan());
        assert_eq!(p.flux_up[2], 0.0);
        assert!(p.flux_v[2] < 0.0);
    }

    #[test]
    fn q_over_m_at_a_height_weights_the_three_bins_around_it_by_mass() {
        let mut acc = ProfileAccumulator::new(10, 2e-3);
        let grain = |height: f64, mass: f64, charge: f64| Sample {
            height,
            mass,
            vx: 1.0,
            vy: 0.0,
            charge,
            diameter: 2.5e-4,
        };
        // Bins 2, 3, 4 around h = 7 mm (bin 3), one grain in bin 6 outside the window.
        acc.add([
            grain(5e-3, 1e-8, -1e-13),
            grain(7e-3, 3e-8, -4e-13),
            grain(9e-3, 2e-8, 1e-13),
            grain(13e-3, 1e-8, -9e-13),
        ]);
        let near = acc.q_over_m_near(&[7e-3, 1e-3, 0.5]);
        assert!((near[0].0 - (-4e-13 / 6e-8)).abs() < 1e-18, "{near:?}");
        assert!((near[0].1 - 6e-8).abs() < 1e-22);
        // At 1 mm (bin 0): bins 0 and 1 only, both empty.
        assert!(near[1].0.is_nan() && near[1].1 == 0.0);
        // Above the top bin: no sample.
        assert!(near[2].0.is_nan());
    }

    #[test]
    fn q_over_m_by_size_sums_each_class_and_an_edge_belongs_to_the_class_above() {
        let mut acc = ProfileAccumulator::new(10, 2e-3).with_size_classes(&[2e-4, 3e-4]);
        let grain = |diameter: f64, mass: f64, charge: f64| Sample {
            height: 5e-3,
            mass,
            vx: 1.0,
            vy: 0.0,
            charge,
            diameter,
        };
        acc.add([
            grain(1.5e-4, 1e-8, -1e-13),
            grain(2e-4, 2e-8, -6e-13),
            grain(2.5e-4, 2e-8, 2e-13),
            grain(4e-4, 5e-8, 5e-13),
        ]);
        acc.add([grain(1.5e-4, 1e-8, -3e-13)]);
        let by = acc.q_over_m_by_size();
        assert_eq!(by.len(), 3);
        assert!((by[0].0 - (-4e-13 / 2e-8)).abs() < 1e-18, "{by:?}");
        assert!(
            (by[0].1 - 1e-8).abs() < 1e-22,
            "mean mass per sample: {by:?}"
        );
        assert!((by[1].0 - (-4e-13 / 4e-8)).abs() < 1e-18, "{by:?}");
        assert!((by[2].0 - 1e-5).abs() < 1e-18, "{by:?}");
        // The classes partition the total: their mass-weighted ratios give Σq/Σm.
        let p = acc.profiles(0.8, 2.5e-4, 0.5);
        let q: f64 = by.iter().map(|(r, m)| r * m).sum();
        let m: f64 = by.iter().map(|(_, m)| m).sum();
        assert!((q / m - p.q_over_m_total).abs() < 1e-18);
        acc.reset();
        assert!(
            acc.q_over_m_by_size()
                .iter()
                .all(|(r, m)| r.is_nan() && *m == 0.0)
        );
    }

    #[test]
    fn the_size_profiles_put_each_grain_in_its_class_and_bin_and_add_up_to_the_profile() {
        let mut acc = ProfileAccumulator::new(4, 1e-3).with_size_classes(&[3e-4]);
        let grain = |height: f64, diameter: f64, mass: f64, charge: f64| Sample {
            height,
            mass,
            vx: 1.0,
            vy: 0.0,
            charge,
            diameter,
        };
        acc.add([
            grain(0.5e-3, 2e-4, 1e-8, -2e-13),
            grain(0.7e-3, 4e-4, 3e-8, 3e-13),
            grain(2.5e-3, 2e-4, 1e-8, -5e-13),
        ]);
        let p = acc.profiles(0.8, 2.5e-4, 0.5);
        let s = &p.q_over_m_sizes;
        assert_eq!((s.len(), s[0].len()), (2, 4));
        assert!(
            (s[0][0] - (-2e-5)).abs() < 1e-18 && (s[1][0] - 1e-5).abs() < 1e-18,
            "{s:?}"
        );
        assert!(
            (s[0][2] - (-5e-5)).abs() < 1e-18 && s[1][2].is_nan(),
            "{s:?}"
        );
        assert!(s[0][1].is_nan() && s[1][3].is_nan());
        // Bin 0 holds both classes: their mass-weighted ratios give the bin's Σq/Σm.
        assert!(((s[0][0] * 1e-8 + s[1][0] * 3e-8) / 4e-8 - p.q_over_m[0]).abs() < 1e-18);
        // Without classes the one class is the profile itself.
        let mut one = ProfileAccumulator::new(4, 1e-3);
        one.add([
            grain(0.5e-3, 2e-4, 1e-8, -2e-13),
            grain(2.5e-3, 4e-4, 3e-8, 3e-13),
        ]);
        let p = one.profiles(0.8, 2.5e-4, 0.5);
        assert_eq!(p.q_over_m_sizes.len(), 1);
        for (a, b) in p.q_over_m_sizes[0].iter().zip(&p.q_over_m) {
            assert!(a == b || (a.is_nan() && b.is_nan()));
        }
        acc.reset();
        let p = acc.profiles(0.8, 2.5e-4, 0.5);
        assert!(p.q_over_m_sizes.iter().flatten().all(|r| r.is_nan()));
    }

    #[test]
    fn the_e_folding_height_of_an_exponential_is_recovered() {
        let heights: Vec<f64> = (0..30).map(|k| (k as f64 + 0.5) * 2e-3).collect();
        let flux: Vec<f64> = heights.iter().map(|y| 0.5 * (-y / 0.011).exp()).collect();
        let lambda = e_folding_height(&heights, &flux).unwrap();
        assert!((lambda - 0.011).abs() < 1e-12, "{lambda}");
        assert_eq!(e_folding_height(&heights, &vec![0.0; 30]), None);
    }
}
