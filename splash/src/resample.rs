//! [`TableResampler`]: an impact's outcome is one measured shot of a [`SplashTable`] (see the
//! crate docs for why and how).

use rand::RngExt;
use rand_chacha::ChaCha8Rng;

use crate::{Coverage, Impact, Outcome, SplashFunction, SplashTable};

/// Draws measured shots.
#[derive(Clone, Debug)]
pub struct TableResampler {
    table: SplashTable,
    /// Per condition (speed-major), the shot indices in table order.
    cells: Vec<Vec<usize>>,
    /// Per shot, where it lies in the coordinates of the match within a condition: `ln r / σ`
    /// and the rolling fraction over its σ (the spreads over the table's shots; a coordinate
    /// without spread, as the spin of a table fired without spin, is left out: 0).
    coordinates: Vec<[f64; 2]>,
    /// The scales of those coordinates, `1/σ` (0 for a coordinate without spread).
    inverse_spread: [f64; 2],
    /// The slowest vertical rebound speed that clears the surface by a mean diameter,
    /// `√(2 g D̄)` [m/s]: the table's own criterion of a rebound.
    clearing_speed: f64,
}

/// Where `x` falls on an ascending grid `g`, as `(lower index, weight of the upper)` under the
/// coordinate `f` (ln for speeds, identity for angles); clamped, with whether it was.
fn bracket(g: &[f64], x: f64, f: impl Fn(f64) -> f64) -> (usize, f64, bool) {
    let n = g.len();
    if x <= g[0] {
        return (0, 0.0, x < g[0]);
    }
    if x >= g[n - 1] {
        return (n - 1, 0.0, x > g[n - 1]);
    }
    let k = g.partition_point(|v| *v <= x) - 1;
    let w = (f(x) - f(g[k])) / (f(g[k + 1]) - f(g[k]));
    (k, w, false)
}

/// `1/σ` of `values` (population standard deviation), 0 when they do not spread.
fn inverse_spread(values: impl Iterator<Item = f64> + Clone) -> f64 {
    let n = values.clone().count() as f64;
    if n < 2.0 {
        return 0.0;
    }
    let mean = values.clone().sum::<f64>() / n;
    let var = values.map(|v| (v - mean) * (v - mean)).sum::<f64>() / n;
    // A spread below rounding (every shot the same) is none.
    if var.sqrt() > 1e-9 * mean.abs().max(1e-9) {
        1.0 / var.sqrt()
    } else {
        0.0
    }
}

impl TableResampler {
    /// A resampler of `table` (as [`SplashTable::from_json`] or [`SplashTable::new`] checked it),
    /// under `gravity` [m/s²].
    pub fn new(table: SplashTable, gravity: f64) -> Self {
        let na = table.angles_deg.len();
        let mut cells = vec![Vec::new(); table.speeds.len() * na];
        for (k, s) in table.shots.iter().enumerate() {
            let a = table.speeds.iter().position(|v| *v == s.speed);
            let b = table.angles_deg.iter().position(|v| *v == s.angle_deg);
            if let (Some(a), Some(b)) = (a, b) {
                cells[a * na + b].push(k);
            }
        }
        let ln_r = table.shots.iter().map(|s| s.radius.ln());
        let rolling = table
            .shots
            .iter()
            .map(|s| crate::rolling_fraction(s.spin, s.radius, s.speed));
        let inverse = [
            inverse_spread(ln_r.clone()),
            inverse_spread(rolling.clone()),
        ];
        let coordinates = ln_r
            .zip(rolling)
            .map(|(a, b)| [a * inverse[0], b * inverse[1]])
            .collect();
        let clearing_speed = (2.0 * gravity * table.mean_diameter).sqrt();
        Self {
            table,
            cells,
            coordinates,
            inverse_spread: inverse,
            clearing_speed,
        }
    }

    /// The table.
    pub fn table(&self) -> &SplashTable {
        &self.table
    }

    /// The shot drawn for `impact`: its index and the coverage.
    fn draw(&self, impact: &Impact, rng: &mut ChaCha8Rng) -> (usize, Coverage) {
        let t = &self.table;
        let (mut a, wa, speed_out) = bracket(&t.speeds, impact.speed, f64::ln);
        let (mut b, wb, angle_out) = bracket(&t.angles_deg, impact.angle_deg, |x| x);
        if wa > 0.0 && rng.random::<f64>() < wa {
            a += 1;
        }
        if wb > 0.0 && rng.random::<f64>() < wb {
            b += 1;
        }
        let coverage = if speed_out && impact.speed > t.speeds[t.speeds.len() - 1] {
            Coverage::AboveSpeed
        } else if speed_out {
            Coverage::BelowSpeed
        } else if angle_out {
            Coverage::OutsideAngle
        } else {
            Coverage::Inside
        };
        // The third of the condition's shots nearest in impactor size and spin (at least one),
        // each coordinate in units of its spread over the table: a table fired with the spins a
        // saltating grain arrives with keeps how the spin changes the rebound, and matching the
        // size alone would average it away.
        let cell = &self.cells[a * t.angles_deg.len() + b];
        let k = cell.len().div_ceil(3).max(1);
        let here = [
            impact.radius.ln() * self.inverse_spread[0],
            impact.rolling_fraction() * self.inverse_spread[1],
        ];
        let mut near: Vec<(f64, usize)> = cell
            .iter()
            .map(|&i| {
                let c = self.coordinates[i];
                let d = (c[0] - here[0]).powi(2) + (c[1] - here[1]).powi(2);
                (d, i)
            })
            .collect();
        near.sort_by(|p, q| p.0.total_cmp(&q.0).then(p.1.cmp(&q.1)));
        (near[rng.random_range(0..k)].1, coverage)
    }
}

impl SplashFunction for TableResampler {
    fn splash(&self, impact: &Impact, rng: &mut ChaCha8Rng) -> Outcome {
        let (k, coverage) = self.draw(impact, rng);
        let shot = &self.table.shots[k];
        let scale = impact.speed / shot.speed;
        // A shot counts as a rebound only if the grain clears the surface by D̄ (vertical speed
        // at the surface of at least √(2 g D̄)); a rebound scaled below that (an impact slower
        // than the shot's) would not have cleared it: the grain stays. Without this rule a slow
        // grain hops on in ever shorter hops, each an impact, where the DEM bed holds it.
        let rebound = shot
            .rebound
            .map(|v| v * scale)
            .filter(|v| v.y >= self.clearing_speed);
        Outcome {
            rebound_spin: if rebound.is_some() {
                shot.rebound_spin * scale
            } else {
                0.0
            },
            rebound,
            // Below the slowest condition the impact has less energy than any measured one:
            // nothing is ejected (ejecta need a threshold impact energy).
            ejecta: if coverage == Coverage::BelowSpeed {
                Vec::new()
            } else {
                shot.ejecta.clone()
            },
            contacts: shot
                .contacts
                .iter()
                .map(|c| crate::Contact {
                    normal_speed: c.normal_speed * scale,
                    ..*c
                })
                .collect(),
            coverage,
        }
    }

    fn name(&self) -> &'static str {
        "table"
    }
}

#[cfg(test)]
mod tests {
    use rand::SeedableRng;

    use super::*;
    use crate::table::tiny;

    fn impact(speed: f64, angle_deg: f64) -> Impact {
        Impact {
            speed,
            angle_deg,
            radius: 1.21e-4,
            spin: 0.0,
        }
    }

    #[test]
    fn on_a_grid_point_the_draw_is_a_shot_of_that_condition() {
        let r = TableResampler::new(tiny(), 9.8);
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for _ in 0..200 {
            let o = r.splash(&impact(2.0, 30.0), &mut rng);
            assert_eq!(o.coverage, Coverage::Inside);
            // The nearest third (one shot of three) is the 1.21e-4 m impactor's, which rebounds.
            assert_eq!(o.rebound, Some(glam::DVec2::new(1.0, 0.4)));
            assert_eq!(o.ejecta[0].dx, 2e-4);
            assert_eq!(o.contacts[0].normal_speed, 1.6);
        }
    }

    #[test]
    fn between_grid_speeds_the_conditions_are_mixed_with_the_log_weights() {
        // A quarter of the way in ln v from 1 to 2 m/s: 2^¼. The rebound and contacts are scaled
        // to the impact speed either way; the ejecta are as measured, and the tiny table's
        // ejecta start 1e-4 m × (the condition's speed) from the impact: they tell which
        // condition was drawn.
        let r = TableResampler::new(tiny(), 9.8);
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let v = 2f64.powf(0.25);
        let n = 4000;
        let mut upper = 0;
        for _ in 0..n {
            let o = r.splash(&impact(v, 10.0), &mut rng);
            assert!((o.contacts[0].normal_speed - 0.8 * v).abs() < 1e-12);
            assert!((o.rebound.unwrap().x - 0.5 * v).abs() < 1e-12);
            upper += usize::from(o.ejecta[0].dx == 2e-4);
        }
        // Binomial(n, ¼): four standard deviations.
        let p = upper as f64 / n as f64;
        let sd = (0.25 * 0.75 / n as f64).sqrt();
        assert!((p - 0.25).abs() < 4.0 * sd, "{p}");
    }

    #[test]
    fn out_of_range_impacts_are_flagged_and_slow_ones_eject_nothing() {
        let r = TableResampler::new(tiny(), 9.8);
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let fast = r.splash(&impact(8.0, 30.0), &mut rng);
        assert_eq!(fast.coverage, Coverage::AboveSpeed);
        assert_eq!(fast.contacts[0].normal_speed, 0.8 * 8.0);
        let slow = r.splash(&impact(0.2, 30.0), &mut rng);
        assert_eq!(slow.coverage, Coverage::BelowSpeed);
        assert!(slow.ejecta.is_empty());
        let steep = r.splash(&impact(1.5, 80.0), &mut rng);
        assert_eq!(steep.coverage, Coverage::OutsideAngle);
        // Scaled to 0.3 m/s, the tiny table's rebound (v_y = 0.2 v) is 0.06 m/s up, short of
        // the √(2 g D̄) = 0.070 m/s that clears the surface by D̄: no rebound. At 0.4 m/s it is.
        for _ in 0..20 {
            assert_eq!(r.splash(&impact(0.3, 10.0), &mut rng).rebound, None);
            assert!(r.splash(&impact(0.4, 10.0), &mut rng).rebound.is_some());
        }
    }

    #[test]
    fn within_a_condition_the_draw_follows_the_impactors_spin() {
        // One condition, six shots of one size spinning from −1 to +1 of rolling, each rebounding
        // the higher the more it rolled the way it moved (as in the DEM bed), its rebound spin
        // telling which it was. An impact rolling at 0.9 draws from the nearest third: the two
        // shots at 0.6 and 1.0, with their rebound velocity and spin scaled to the impact speed;
        // one spinning the other way from the two at −1.0 and −0.6.
        let (v, r) = (1.0, 1.25e-4);
        let rolling = [-1.0, -0.6, -0.2, 0.2, 0.6, 1.0];
        let shots = rolling
            .iter()
            .map(|&f| crate::TableShot {
                speed: v,
                angle_deg: 15.0,
                radius: r,
                spin: -f * v / r,
                rebound: Some(glam::DVec2::new(0.4 * v, (0.35 + 0.1 * f) * v)),
                rebound_spin: -1000.0 * f,
                ejecta: Vec::new(),
                contacts: Vec::new(),
            })
            .collect();
        let table = SplashTable::new(
            Default::default(),
            2.5e-4,
            vec![v],
            vec![15.0],
            6,
            shots,
            0.0,
        )
        .unwrap();
        let resampler = TableResampler::new(table, 9.8);
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        for (f, allowed) in [(0.9, [0.6, 1.0]), (-0.9, [-1.0, -0.6])] {
            let speed = 1.5;
            let mut seen = [false; 2];
            for _ in 0..100 {
                let o = resampler.splash(
                    &Impact {
                        speed,
                        angle_deg: 15.0,
                        radius: r,
                        spin: -f * speed / r,
                    },
                    &mut rng,
                );
                let drawn = -o.rebound_spin / (1000.0 * speed / v);
                let k = allowed
                    .iter()
                    .position(|a| (a - drawn).abs() < 1e-9)
                    .unwrap_or_else(|| panic!("rolling {f}: drew the shot at {drawn}"));
                seen[k] = true;
                let want = (0.35 + 0.1 * allowed[k]) * speed;
                assert!((o.rebound.unwrap().y - want).abs() < 1e-12);
            }
            assert_eq!(seen, [true, true], "both of the nearest third are drawn");
        }
    }

    #[test]
    fn the_draw_is_a_function_of_the_stream() {
        let r = TableResampler::new(tiny(), 9.8);
        let draws = |seed| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            (0..50)
                .map(|k| r.splash(&impact(1.0 + 0.02 * k as f64, 20.0), &mut rng))
                .collect::<Vec<_>>()
        };
        assert_eq!(draws(1), draws(1));
    }
}
