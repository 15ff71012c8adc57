//! Grain size distributions: what the scene file says (`SizeDistribution`), and the validated
//! sampler with its exact cumulative distribution (`SizeParams`).
//!
//! All distributions are of the grain **diameter**, by **number** (the fraction of grains, not of
//! mass), except the user `Table`, which is given as sieve classes with mass fractions, the way grain
//! sizes are measured. The exact CDF is kept next to the sampler so the tests can check the generated
//! beds against it (Kolmogorov–Smirnov) and `aeolian check` can print moments without sampling.

use rand::RngExt;
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};

use crate::error::BedError;

/// A grain size distribution, as written in the scene file (`grains.size`).
///
/// RON: `Monodisperse(diameter: 2.5e-4)`, `Uniform(min: 1.5e-4, max: 3.5e-4)`,
/// `Lognormal(median: 2.5e-4, gsd: 1.2, min: 1.5e-4, max: 4e-4)`,
/// `Bidisperse(small: 2e-4, large: 3e-4, large_fraction: 0.5)`,
/// `Table(diameters: [1.5e-4, 2e-4, 3e-4, 4e-4], mass_fractions: [0.2, 0.5, 0.3])`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum SizeDistribution {
    /// Every grain has the same diameter.
    Monodisperse(MonodisperseConfig),
    /// Diameters uniform (by number) in `[min, max]`.
    Uniform(UniformConfig),
    /// Log-normal diameters (by number), truncated to `[min, max]`.
    Lognormal(LognormalConfig),
    /// Two diameters mixed by number.
    Bidisperse(BidisperseConfig),
    /// A user table of sieve classes with mass fractions.
    Table(TableConfig),
}

impl Default for SizeDistribution {
    fn default() -> Self {
        Self::Lognormal(LognormalConfig::default())
    }
}

/// `Monodisperse(diameter: ..)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MonodisperseConfig {
    /// Grain diameter (m) (default `2.5e-4`).
    pub diameter: f64,
}

impl Default for MonodisperseConfig {
    fn default() -> Self {
        Self { diameter: 2.5e-4 }
    }
}

/// `Uniform(min: .., max: ..)`: diameters uniform by number.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct UniformConfig {
    /// Smallest diameter (m) (default `1.5e-4`).
    pub min: f64,
    /// Largest diameter (m) (default `3.5e-4`).
    pub max: f64,
}

impl Default for UniformConfig {
    fn default() -> Self {
        Self {
            min: 1.5e-4,
            max: 3.5e-4,
        }
    }
}

/// `Lognormal(median: .., gsd: .., min: .., max: ..)`: `ln d` normal with mean `ln median` and
/// standard deviation `ln gsd`, truncated to `[min, max]` (by rejection, which keeps the truncated
/// law exact).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LognormalConfig {
    /// Median diameter (m) (default `2.5e-4`).
    pub median: f64,
    /// Geometric standard deviation `exp(σ_ln d)`, > 1 (default `1.2`).
    pub gsd: f64,
    /// Truncation: smallest diameter (m) (default `1.5e-4`).
    pub min: f64,
    /// Truncation: largest diameter (m) (default `4.0e-4`).
    pub max: f64,
}

impl Default for LognormalConfig {
    fn default() -> Self {
        Self {
            median: 2.5e-4,
            gsd: 1.2,
            min: 1.5e-4,
            max: 4.0e-4,
        }
    }
}

/// `Bidisperse(small: .., large: .., large_fraction: ..)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BidisperseConfig {
    /// Small diameter (m) (default `2.0e-4`).
    pub small: f64,
    /// Large diameter (m) (default `3.0e-4`).
    pub large: f64,
    /// Number fraction of large grains, in [0, 1] (default `0.5`).
    pub large_fraction: f64,
}

impl Default for BidisperseConfig {
    fn default() -> Self {
        Self {
            small: 2.0e-4,
            large: 3.0e-4,
            large_fraction: 0.5,
        }
    }
}

/// `Table(diameters: [d0, d1, ..., dK], mass_fractions: [w1, ..., wK])`: K sieve classes
/// `[d_{k-1}, d_k]` holding mass fractions `w_k` (normalized if they do not sum to 1). Within a
/// class the mass is spread evenly over the diameter, i.e. the cumulative mass curve is the linear
/// interpolation of the sieve curve; the number density is then `∝ w_k / d³`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TableConfig {
    /// Class edges (m), strictly increasing, K + 1 values (default `[1.5e-4, 2.5e-4, 3.5e-4]`).
    pub diameters: Vec<f64>,
    /// Mass fraction of each class, K values, non-negative (default `[0.5, 0.5]`).
    pub mass_fractions: Vec<f64>,
}

impl Default for TableConfig {
    fn default() -> Self {
        Self {
            diameters: vec![1.5e-4, 2.5e-4, 3.5e-4],
            mass_fractions: vec![0.5, 0.5],
        }
    }
}

/// One sieve class of a validated table: edges, and the probability (by number) of the class.
#[derive(Clone, Debug, PartialEq)]
struct TableClass {
    lo: f64,
    hi: f64,
    /// Number probability of the class.
    prob: f64,
    /// Cumulative number probability up to (excluding) this class.
    cum: f64,
}

/// A validated size distribution: a sampler of diameters and its exact CDF.
#[derive(Clone, Debug, PartialEq)]
pub struct SizeParams {
    kind: Kind,
}

#[derive(Clone, Debug, PartialEq)]
enum Kind {
    Mono(f64),
    Uniform {
        min: f64,
        max: f64,
    },
    Lognormal {
        mu: f64,
        sigma: f64,
        min: f64,
        max: f64,
        cdf_min: f64,
        cdf_max: f64,
    },
    Bi {
        small: f64,
        large: f64,
        large_fraction: f64,
    },
    Table(Vec<TableClass>),
}

fn invalid(field: &str, value: impl std::fmt::Display, reason: &str) -> BedError {
    BedError::InvalidParameter {
        field: field.to_string(),
        value: value.to_string(),
        reason: reason.to_string(),
    }
}

fn positive_diameter(field: &str, d: f64) -> Result<(), BedError> {
    if d.is_finite() && d > 0.0 {
        Ok(())
    } else {
        Err(invalid(field, d, "a diameter must be finite and > 0 m"))
    }
}

fn ordered(min_field: &str, min: f64, max: f64) -> Result<(), BedError> {
    if min <= max {
        Ok(())
    } else {
        Err(invalid(
            min_field,
            min,
            &format!(
                "the smallest diameter must not exceed the largest ({max} m): the bounds are in the wrong order"
            ),
        ))
    }
}

/// Standard normal CDF, from `libm::erfc` (accurate in both tails).
fn normal_cdf(z: f64) -> f64 {
    0.5 * libm::erfc(-z / std::f64::consts::SQRT_2)
}

impl TryFrom<&SizeDistribution> for SizeParams {
    type Error = BedError;

    /// Validates a size distribution. Error fields are relative to the distribution
    /// (`"median"`, `"min"`, ...); the caller prefixes the scene path (`grains.size.`).
    fn try_from(config: &SizeDistribution) -> Result<Self, BedError> {
        let kind = match config {
            SizeDistribution::Monodisperse(c) => {
                positive_diameter("diameter", c.diameter)?;
                Kind::Mono(c.diameter)
            }
            SizeDistribution::Uniform(c) => {
                positive_diameter("min", c.min)?;
                positive_diameter("max", c.max)?;
                ordered("min", c.min, c.max)?;
                Kind::Uniform {
                    min: c.min,
                    max: c.max,
                }
            }
            SizeDistribution::Lognormal(c) => {
                positive_diameter("median", c.median)?;
                if !(c.gsd.is_finite() && c.gsd > 1.0) {
                    return Err(invalid(
                        "gsd",
                        c.gsd,
                        "the geometric standard deviation must be > 1 (1 would be monodisperse: use Monodisperse)",
                    ));
                }
                positive_diameter("min", c.min)?;
                positive_diameter("max", c.max)?;
                ordered("min", c.min, c.max)?;
                let mu = c.median.ln();
                let sigma = c.gsd.ln();
                let cdf_min = normal_cdf((c.min.ln() - mu) / sigma);
                let cdf_max = normal_cdf((c.max.ln() - mu) / sigma);
                // Rejection sampling needs a non-negligible acceptance probability.
                if cdf_max - cdf_min < 1e-3 {
                    return Err(invalid(
                        "min",
                        c.min,
                        &format!(
                            "the truncation [{}, {}] m keeps only {:.1e} of the distribution: widen it or move the median",
                            c.min,
                            c.max,
                            cdf_max - cdf_min
                        ),
                    ));
                }
                Kind::Lognormal {
                    mu,
                    sigma,
                    min: c.min,
                    max: c.max,
                    cdf_min,
                    cdf_max,
                }
            }
            SizeDistribution::Bidisperse(c) => {
                positive_diameter("small", c.small)?;
                positive_diameter("large", c.large)?;
                ordered("small", c.small, c.large)?;
                if !(0.0..=1.0).contains(&c.large_fraction) {
                    return Err(invalid(
                        "large_fraction",
                        c.large_fraction,
                        "a number fraction must be in [0, 1]",
                    ));
                }
                Kind::Bi {
                    small: c.small,
                    large: c.large,
                    large_fraction: c.large_fraction,
                }
            }
            SizeDistribution::Table(c) => Kind::Table(validate_table(c)?),
        };
        Ok(Self { kind })
    }
}

fn validate_table(c: &TableConfig) -> Result<Vec<TableClass>, BedError> {
    if c.diameters.len() < 2 {
        return Err(invalid(
            "diameters",
            format!("{:?}", c.diameters),
            "a table needs at least two class edges",
        ));
    }
    if c.mass_fractions.len() != c.diameters.len() - 1 {
        return Err(invalid(
            "mass_fractions",
            format!("{:?}", c.mass_fractions),
            &format!(
                "one mass fraction per class: {} edges make {} classes",
                c.diameters.len(),
                c.diameters.len() - 1
            ),
        ));
    }
    for (k, d) in c.diameters.iter().enumerate() {
        positive_diameter(&format!("diameters[{k}]"), *d)?;
        if k > 0 && *d <= c.diameters[k - 1] {
            return Err(invalid(
                &format!("diameters[{k}]"),
                d,
                "class edges must be strictly increasing",
            ));
        }
    }
    for (k, w) in c.mass_fractions.iter().enumerate() {
        if !(w.is_finite() && *w >= 0.0) {
            return Err(invalid(
                &format!("mass_fractions[{k}]"),
                w,
                "a mass fraction must be finite and >= 0",
            ));
        }
    }
    let total: f64 = c.mass_fractions.iter().sum();
    if total <= 0.0 {
        return Err(invalid(
            "mass_fractions",
            format!("{:?}", c.mass_fractions),
            "at least one class must hold mass",
        ));
    }
    // Number weight of class k: (w_k / Δd) ∫ d⁻³ dd over the class (mass spread evenly in d).
    let weights: Vec<f64> = c
        .mass_fractions
        .iter()
        .enumerate()
        .map(|(k, w)| {
            let (lo, hi) = (c.diameters[k], c.diameters[k + 1]);
            w / total / (hi - lo) * 0.5 * (lo.powi(-2) - hi.powi(-2))
        })
        .collect();
    let wsum: f64 = weights.iter().sum();
    let mut cum = 0.0;
    Ok(weights
        .iter()
        .enumerate()
        .map(|(k, w)| {
            let class = TableClass {
                lo: c.diameters[k],
                hi: c.diameters[k + 1],
                prob: w / wsum,
                cum,
            };
            cum += w / wsum;
            class
        })
        .collect())
}

/// Inverse CDF of the `d⁻³` density on `[lo, hi]`.
fn table_class_quantile(lo: f64, hi: f64, u: f64) -> f64 {
    let (a, b) = (lo.powi(-2), hi.powi(-2));
    (a - u * (a - b)).powf(-0.5).clamp(lo, hi)
}

impl SizeParams {
    /// Draws one diameter (m).
    pub fn sample(&self, rng: &mut impl rand::Rng) -> f64 {
        match &self.kind {
            Kind::Mono(d) => *d,
            Kind::Uniform { min, max } => {
                if min == max {
                    *min
                } else {
                    rng.random_range(*min..=*max)
                }
            }
            Kind::Lognormal {
                mu,
                sigma,
                min,
                max,
                ..
            } => {
                let normal = Normal::new(*mu, *sigma).expect("sigma validated > 0");
                loop {
                    let d = normal.sample(rng).exp();
                    if (*min..=*max).contains(&d) {
                        return d;
                    }
                }
            }
            Kind::Bi {
                small,
                large,
                large_fraction,
            } => {
                if rng.random::<f64>() < *large_fraction {
                    *large
                } else {
                    *small
                }
            }
            Kind::Table(classes) => {
                let u: f64 = rng.random();
                let k = classes.iter().rposition(|c| c.cum <= u).unwrap_or(0);
                let c = &classes[k];
                let v = if c.prob > 0.0 {
                    ((u - c.cum) / c.prob).clamp(0.0, 1.0)
                } else {
                    0.5
                };
                table_class_quantile(c.lo, c.hi, v)
            }
        }
    }

    /// The exact cumulative distribution function (by number) of the diameter.
    pub fn cdf(&self, d: f64) -> f64 {
        match &self.kind {
            Kind::Mono(d0) => f64::from(u8::from(d >= *d0)),
            Kind::Uniform { min, max } => {
                if d < *min {
                    0.0
                } else if d >= *max {
                    1.0
                } else {
                    (d - min) / (max - min)
                }
            }
            Kind::Lognormal {
                mu,
                sigma,
                min,
                max,
                cdf_min,
                cdf_max,
            } => {
                if d <= *min {
                    0.0
                } else if d >= *max {
                    1.0
                } else {
                    (normal_cdf((d.ln() - mu) / sigma) - cdf_min) / (cdf_max - cdf_min)
                }
            }
            Kind::Bi {
                small,
                large,
                large_fraction,
            } => {
                if d < *small {
                    0.0
                } else if d < *large {
                    1.0 - large_fraction
                } else {
                    1.0
                }
            }
            Kind::Table(classes) => {
                let mut f = 0.0;
                for c in classes {
                    if d >= c.hi {
                        f = c.cum + c.prob;
                    } else if d > c.lo {
                        let (a, b) = (c.lo.powi(-2), c.hi.powi(-2));
                        f = c.cum + c.prob * (a - d.powi(-2)) / (a - b);
                        break;
                    } else {
                        break;
                    }
                }
                f.min(1.0)
            }
        }
    }

    /// Smallest possible diameter (m).
    pub fn min_diameter(&self) -> f64 {
        match &self.kind {
            Kind::Mono(d) => *d,
            Kind::Uniform { min, .. } | Kind::Lognormal { min, .. } => *min,
            Kind::Bi {
                small,
                large,
                large_fraction,
            } => {
                if *large_fraction >= 1.0 {
                    *large
                } else {
                    *small
                }
            }
            Kind::Table(classes) => classes
                .iter()
                .find(|c| c.prob > 0.0)
                .map_or(classes[0].lo, |c| c.lo),
        }
    }

    /// Largest possible diameter (m).
    pub fn max_diameter(&self) -> f64 {
        match &self.kind {
            Kind::Mono(d) => *d,
            Kind::Uniform { max, .. } | Kind::Lognormal { max, .. } => *max,
            Kind::Bi {
                small,
                large,
                large_fraction,
            } => {
                if *large_fraction <= 0.0 {
                    *small
                } else {
                    *large
                }
            }
            Kind::Table(classes) => classes
                .iter()
                .rev()
                .find(|c| c.prob > 0.0)
                .map_or(classes[0].hi, |c| c.hi),
        }
    }

    /// The number-weighted moment `E[d^p]` [m^p], by quadrature of the exact CDF
    /// (a Stieltjes sum on a fine grid; exact for the discrete laws).
    pub fn moment(&self, p: i32) -> f64 {
        match &self.kind {
            Kind::Mono(d) => d.powi(p),
            Kind::Bi {
                small,
                large,
                large_fraction,
            } => (1.0 - large_fraction) * small.powi(p) + large_fraction * large.powi(p),
            _ => {
                let (lo, hi) = (self.min_diameter(), self.max_diameter());
                let n = 4096;
                let mut sum = 0.0;
                let mut f_prev = self.cdf(lo);
                for k in 1..=n {
                    let d1 = lo + (hi - lo) * k as f64 / n as f64;
                    let dm = lo + (hi - lo) * (k as f64 - 0.5) / n as f64;
                    let f1 = self.cdf(d1);
                    sum += (f1 - f_prev) * dm.powi(p);
                    f_prev = f1;
                }
                sum
            }
        }
    }

    /// Expected (number-mean) diameter (m).
    pub fn mean_diameter(&self) -> f64 {
        self.moment(1)
    }

    /// Whether the law is continuous (the Kolmogorov–Smirnov test applies exactly).
    pub fn is_continuous(&self) -> bool {
        !matches!(self.kind, Kind::Mono(_) | Kind::Bi { .. })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn params(d: SizeDistribution) -> SizeParams {
        SizeParams::try_from(&d).unwrap()
    }

    #[test]
    fn cdf_is_monotone_from_zero_to_one() {
        for dist in [
            SizeDistribution::Uniform(UniformConfig::default()),
            SizeDistribution::Lognormal(LognormalConfig::default()),
            SizeDistribution::Table(TableConfig::default()),
        ] {
            let p = params(dist);
            let (lo, hi) = (p.min_diameter(), p.max_diameter());
            assert_eq!(p.cdf(lo * 0.99), 0.0);
            assert!((p.cdf(hi) - 1.0).abs() < 1e-12);
            let mut prev = 0.0;
            for k in 0..=200 {
                let f = p.cdf(lo + (hi - lo) * k as f64 / 200.0);
                assert!(f >= prev - 1e-15, "CDF decreased");
                prev = f;
            }
        }
    }

    #[test]
    fn samples_stay_in_the_support() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let p = params(SizeDistribution::Lognormal(LognormalConfig::default()));
        for _ in 0..10_000 {
            let d = p.sample(&mut rng);
            assert!((1.5e-4..=4e-4).contains(&d));
        }
        let t = params(SizeDistribution::Table(TableConfig::default()));
        for _ in 0..10_000 {
            let d = t.sample(&mut rng);
            assert!((1.5e-4..=3.5e-4).contains(&d));
        }
    }

    #[test]
    fn table_mass_fractions_are_reproduced() {
        // Mass in class k ∝ ∫ d³ n(d) dd; sample many and compare with the requested fractions.
        let cfg = TableConfig {
            diameters: vec![1e-4, 2e-4, 4e-4],
            mass_fractions: vec![0.3, 0.7],
        };
        let p = params(SizeDistribution::Table(cfg));
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let (mut m_small, mut m_all) = (0.0, 0.0);
        for _ in 0..200_000 {
            let d = p.sample(&mut rng);
            let m = d * d * d;
            m_all += m;
            if d < 2e-4 {
                m_small += m;
            }
        }
        // 200 000 samples: the mass fraction's standard error is well below 0.005.
        assert!(
            (m_small / m_all - 0.3).abs() < 0.01,
            "mass fraction {}",
            m_small / m_all
        );
    }

    #[test]
    fn moments_of_lognormal_match_the_closed_form_without_truncation() {
        // Truncated far out in the tails, E[d] = median · exp(σ²/2).
        let cfg = LognormalConfig {
            median: 2.5e-4,
            gsd: 1.2,
            min: 1e-5,
            max: 1e-2,
        };
        let p = params(SizeDistribution::Lognormal(cfg));
        let sigma = 1.2f64.ln();
        let exact = 2.5e-4 * (0.5 * sigma * sigma).exp();
        // The quadrature grid spans [1e-5, 1e-2] with 4096 cells: ~2.4 µm per cell, second order.
        assert!((p.mean_diameter() / exact - 1.0).abs() < 1e-4);
    }

    #[test]
    fn bad_values_name_their_field() {
        let e = SizeParams::try_from(&SizeDistribution::Lognormal(LognormalConfig {
            min: 5e-4,
            max: 1e-4,
            ..Default::default()
        }))
        .unwrap_err();
        assert!(
            matches!(e, BedError::InvalidParameter { ref field, .. } if field == "min"),
            "{e}"
        );
        let e = SizeParams::try_from(&SizeDistribution::Monodisperse(MonodisperseConfig {
            diameter: -1.0,
        }))
        .unwrap_err();
        assert!(e.to_string().contains("diameter = -1"), "{e}");
        let e = SizeParams::try_from(&SizeDistribution::Table(TableConfig {
            diameters: vec![1e-4, 2e-4],
            mass_fractions: vec![0.5, 0.5],
        }))
        .unwrap_err();
        assert!(e.to_string().contains("mass_fractions"), "{e}");
    }
}
