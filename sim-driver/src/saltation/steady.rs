//! Steady-state detection of the sand flux and the charge-to-mass ratio (DESIGN section 8).
//!
//! A quantity is steady when its mean over a window (`run.steady_window`, default 0.5 s) changes
//! between two consecutive windows by less than a relative tolerance (`run.steady_tolerance`,
//! default 3 %) **or by less than the statistics of the window can resolve**. The run is steady
//! when the flux **and** q/m of the airborne grains are steady over the same pair of windows: a
//! q/m that still drifts (the grains' charge builds up over many hops, more slowly than the flux
//! saturates) keeps the run going. Windows do not overlap and start at t = 0, but a window that
//! starts before `run.steady_after` (default 0.5 s) is never compared: the start-up burst of the
//! initial disturbance (the injected grains' impacts, the splash they raise and the wind's
//! answer, over within 0.5 s on every strip of docs/validation.md) can make a developing window
//! look like a later one by chance. The steady values are the averages over the two windows, and
//! `t_steady` is the start of the first of them. A flux that vanishes (the saltation died out:
//! u* below the threshold, or too few grains injected) is never steady; q/m may be zero
//! (charging off) and is steady then.
//!
//! Why the second clause (an addition to DESIGN's rule): the flux of a periodic strip fluctuates
//! as its few airborne grains come and go, by ±3–15 % between 0.5 s windows on 2–5 cm strips
//! (docs/validation.md), so a 3 % rule alone never calls a narrow strip steady, however long it
//! runs. The noise is measured in the later window, from [`BATCHES`] batch means (50 ms each by
//! default) about their least-squares line, so that a trend inside the window is not mistaken for
//! noise; the standard error of the window mean is then `s / √BATCHES`, that of the difference of
//! two windows `√2` times it, and a difference under Student's `t_0.975` (8 degrees of freedom)
//! times that is not a change the data can show. Batches shorter than the flux's correlation time
//! (a hop, 50–100 ms) make the estimate low, which errs on the side of "not steady yet"; fewer,
//! longer batches would leave too few degrees of freedom to resolve a trend. The earlier window's
//! own scatter is not used, so the overshoot of a developing flux inside it cannot widen the test.

/// Batches per window for the noise estimate.
pub const BATCHES: usize = 10;

/// Student's `t_0.975` for the `BATCHES − 2` = 8 degrees of freedom of a line fitted to the
/// batch means.
const T_975: f64 = 2.306;

/// Which quantity settled last (in `summary.json` as `steady_last`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum LastToSettle {
    /// The flux was still changing one comparison earlier; q/m was not.
    Flux,
    /// q/m was still changing one comparison earlier; the flux was not.
    QOverM,
    /// Both became steady at the same comparison.
    Both,
}

impl LastToSettle {
    /// The name in `summary.json`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Flux => "flux",
            Self::QOverM => "q_over_m",
            Self::Both => "flux and q_over_m",
        }
    }
}

/// The detector's verdict after a window closes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Verdict {
    /// Not steady yet.
    Developing,
    /// Steady: the last two windows agree in flux and in q/m.
    Steady {
        /// Start of the first steady window (s).
        since: f64,
        /// Mean flux over the two windows [kg/m/s].
        flux: f64,
        /// Mean q/m over the two windows [C/kg].
        q_over_m: f64,
        /// The quantity that settled last.
        last: LastToSettle,
    },
}

/// Whether a quantity must stay positive to be steady.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
enum Sign {
    /// The flux: a vanishing one means the saltation died, never steady.
    Positive,
    /// q/m: either sign, zero included; the tolerance is relative to its magnitude.
    Any,
}

/// Running means of one quantity over consecutive windows.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
struct WindowSeries {
    sign: Sign,
    /// Sums and counts of the samples of the open window, per batch.
    batch_sums: [f64; BATCHES],
    batch_counts: [u64; BATCHES],
    /// Means of the closed windows, in order (NaN for a window without a sample).
    means: Vec<f64>,
    /// Standard error of each closed window's mean (NaN when too few batches had samples).
    errors: Vec<f64>,
}

impl WindowSeries {
    fn new(sign: Sign) -> Self {
        Self {
            sign,
            batch_sums: [0.0; BATCHES],
            batch_counts: [0; BATCHES],
            means: Vec::new(),
            errors: Vec::new(),
        }
    }

    /// Adds a sample to batch `batch` of the open window (a NaN sample, e.g. q/m with no grain
    /// airborne, is left out).
    fn add(&mut self, batch: usize, value: f64) {
        if value.is_finite() {
            self.batch_sums[batch] += value;
            self.batch_counts[batch] += 1;
        }
    }

    /// Closes the open window: its mean over all its samples and the standard error of that
    /// mean from the scatter of its batch means about their least-squares line.
    fn close(&mut self) {
        let count: u64 = self.batch_counts.iter().sum();
        let mean = if count > 0 {
            self.batch_sums.iter().sum::<f64>() / count as f64
        } else {
            f64::NAN
        };
        let batches: Vec<(f64, f64)> = (0..BATCHES)
            .filter(|&k| self.batch_counts[k] > 0)
            .map(|k| (k as f64, self.batch_sums[k] / self.batch_counts[k] as f64))
            .collect();
        let error = if batches.len() == BATCHES {
            let n = BATCHES as f64;
            let (xm, ym) = (
                batches.iter().map(|b| b.0).sum::<f64>() / n,
                batches.iter().map(|b| b.1).sum::<f64>() / n,
            );
            let sxx: f64 = batches.iter().map(|b| (b.0 - xm).powi(2)).sum();
            let sxy: f64 = batches.iter().map(|b| (b.0 - xm) * (b.1 - ym)).sum();
            let slope = sxy / sxx;
            let residual: f64 = batches
                .iter()
                .map(|b| (b.1 - ym - slope * (b.0 - xm)).powi(2))
                .sum();
            (residual / (n - 2.0)).sqrt() / n.sqrt()
        } else {
            f64::NAN
        };
        self.batch_sums = [0.0; BATCHES];
        self.batch_counts = [0; BATCHES];
        self.means.push(mean);
        self.errors.push(error);
    }

    /// Whether the last two closed windows agree (within the tolerance or the noise).
    fn steady(&self, tolerance: f64) -> bool {
        let n = self.means.len();
        let [.., a, b] = self.means.as_slice() else {
            return false;
        };
        let usable = match self.sign {
            Sign::Positive => *a > 0.0 && *b > 0.0,
            Sign::Any => a.is_finite() && b.is_finite(),
        };
        if !usable {
            return false;
        }
        // NaN noise (too few batches) leaves the relative tolerance alone.
        let noise = T_975 * std::f64::consts::SQRT_2 * self.errors[n - 1];
        let allowed = (tolerance * a.abs()).max(if noise.is_nan() { 0.0 } else { noise });
        (b - a).abs() <= allowed
    }

    /// Mean of the last two closed windows.
    fn last_two_mean(&self) -> f64 {
        let n = self.means.len();
        0.5 * (self.means[n - 2] + self.means[n - 1])
    }
}

/// Running means of the flux and q/m over consecutive windows, and the verdict on them.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct SteadyDetector {
    window: f64,
    tolerance: f64,
    /// Windows that start before this time (s) are not compared (the start-up burst).
    after: f64,
    /// Index of the open window.
    index: u64,
    flux: WindowSeries,
    q_over_m: WindowSeries,
    /// Whether flux and q/m were each steady at the previous comparison.
    was_steady: [bool; 2],
}

impl SteadyDetector {
    /// A detector with window `window` (s), relative tolerance `tolerance`, comparing only
    /// windows that start at or after `after` (s).
    pub fn new(window: f64, tolerance: f64, after: f64) -> Self {
        Self {
            window,
            tolerance,
            after,
            index: 0,
            flux: WindowSeries::new(Sign::Positive),
            q_over_m: WindowSeries::new(Sign::Any),
            was_steady: [false; 2],
        }
    }

    /// Adds the flux and q/m sampled at time `t` (q/m NaN when no grain is airborne); returns
    /// the verdict when `t` closes a window: the sample at a window's end closes it at once (so
    /// that a run whose `t_max` is a window's end is judged on its last window), and a sample past
    /// the end closes the windows before it.
    pub fn push(&mut self, t: f64, flux: f64, q_over_m: f64) -> Option<Verdict> {
        // A sample at the window's end belongs to it (output times are multiples of the interval).
        let position = (t / self.window) * (1.0 - 1e-12);
        let window_of_t = position.floor() as u64;
        let mut verdict = None;
        if window_of_t > self.index {
            // Windows without a sample close empty (NaN), so both series stay aligned.
            while self.index < window_of_t {
                self.close();
            }
            verdict = Some(self.verdict());
        }
        let batch = (((position - window_of_t as f64) * BATCHES as f64) as usize).min(BATCHES - 1);
        self.flux.add(batch, flux);
        self.q_over_m.add(batch, q_over_m);
        let at_end = (t / self.window - (window_of_t + 1) as f64).abs() < 1e-9;
        if at_end {
            self.close();
            verdict = Some(self.verdict());
        }
        verdict
    }

    /// Closes the open window of both series.
    fn close(&mut self) {
        self.flux.close();
        self.q_over_m.close();
        self.index += 1;
    }

    /// Whether the last two closed windows may be compared: there are two, and the first starts
    /// after the start-up burst (`run.steady_after`).
    fn last_pair_comparable(&self) -> bool {
        let n = self.flux.means.len();
        n >= 2 && (n - 2) as f64 * self.window >= self.after - 1e-9 * self.window
    }

    /// The verdict on the closed windows (and the memory of it for "last to settle").
    fn verdict(&mut self) -> Verdict {
        if !self.last_pair_comparable() {
            return Verdict::Developing;
        }
        let first = (self.flux.means.len() - 2) as f64 * self.window;
        let now = [
            self.flux.steady(self.tolerance),
            self.q_over_m.steady(self.tolerance),
        ];
        let before = std::mem::replace(&mut self.was_steady, now);
        if !(now[0] && now[1]) {
            return Verdict::Developing;
        }
        let last = match before {
            [true, false] => LastToSettle::QOverM,
            [false, true] => LastToSettle::Flux,
            _ => LastToSettle::Both,
        };
        Verdict::Steady {
            since: first,
            flux: self.flux.last_two_mean(),
            q_over_m: self.q_over_m.last_two_mean(),
            last,
        }
    }

    /// Means of the flux over the closed windows.
    pub fn window_means(&self) -> &[f64] {
        &self.flux.means
    }

    /// Standard errors of the closed windows' flux means (from their batch means).
    pub fn window_errors(&self) -> &[f64] {
        &self.flux.errors
    }

    /// Means of q/m over the closed windows.
    pub fn q_over_m_means(&self) -> &[f64] {
        &self.q_over_m.means
    }

    /// The quantities that were still changing at the last comparison (none before the first).
    pub fn still_changing(&self) -> Vec<&'static str> {
        let [flux, q_over_m] = self.was_steady;
        if !self.last_pair_comparable() {
            return Vec::new();
        }
        let mut out = Vec::new();
        if !flux {
            out.push("the flux");
        }
        if !q_over_m {
            out.push("q/m");
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A constant q/m for the flux tests [C/kg].
    const Q_OVER_M: f64 = -2e-6;

    #[test]
    fn a_relaxing_flux_becomes_steady_once_two_windows_agree() {
        let mut d = SteadyDetector::new(0.5, 0.03, 0.0);
        let mut steady = None;
        for k in 1..=400 {
            let t = k as f64 * 0.01;
            // Relaxes to 0.02 over 0.4 s: the windows' means agree to 3 % after about 1.5 s.
            let flux = 0.02 * (1.0 - (-t / 0.4).exp());
            if let Some(Verdict::Steady { since, flux, .. }) = d.push(t, flux, Q_OVER_M) {
                steady = Some((t, since, flux));
                break;
            }
        }
        let (t, since, flux) = steady.expect("steady");
        // Window means of 0.02 (1 - e^{-t/0.4}): [1.5, 2) and [2, 2.5) differ by 1.7 % (< 3 %), the
        // pair before by 6 %; the verdict comes with the sample at 2.5 s, the window's end.
        assert!((t - 2.5).abs() < 1e-9, "steady at {t}");
        assert!((since - 1.5).abs() < 1e-9, "since {since}");
        assert!((flux - 0.02).abs() < 0.02 * 0.05, "flux {flux}");
    }

    #[test]
    fn a_dead_flux_is_never_steady() {
        let mut d = SteadyDetector::new(0.5, 0.03, 0.0);
        for k in 1..=300 {
            assert_ne!(
                d.push(k as f64 * 0.01, 0.0, Q_OVER_M)
                    .map(|v| matches!(v, Verdict::Steady { .. })),
                Some(true)
            );
        }
        // The sample at 3 s closes the sixth window.
        assert_eq!(d.window_means().len(), 6);
    }

    /// A deterministic noise in [-1, 1) (a 64-bit LCG), so the test needs no RNG crate.
    fn noise(state: &mut u64) -> f64 {
        *state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((*state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }

    #[test]
    fn a_stationary_noisy_flux_is_steady_though_its_windows_differ_by_more_than_the_tolerance() {
        // 0.015 kg/m/s with ±40 % uniform noise at 10 ms (sd 23 %, as the flux of a 2 cm strip
        // fluctuates): a window mean's standard error is 3.3 % of the mean, the difference of two
        // windows 4.6 %, so a 3 % rule alone waits for a lucky pair (about one in two); the
        // noise-aware rule accepts a pair within ~10 %.
        const AMPLITUDE: f64 = 0.4;
        let true_error = AMPLITUDE / 3f64.sqrt() / 50f64.sqrt();
        let mut beyond_tolerance = 0;
        for seed in 1..=10 {
            let mut state = seed;
            let mut d = SteadyDetector::new(0.5, 0.03, 0.0);
            let mut steady = None;
            for k in 1..=1000 {
                let t = k as f64 * 0.01;
                let flux = 0.015 * (1.0 + AMPLITUDE * noise(&mut state));
                if let Some(Verdict::Steady { since, .. }) = d.push(t, flux, Q_OVER_M) {
                    steady = Some(since);
                    break;
                }
            }
            let since = steady.expect("a stationary flux must become steady");
            assert!(since <= 3.0, "seed {seed}: steady only since {since} s");
            let m = d.window_means();
            if (m[m.len() - 1] - m[m.len() - 2]).abs() > 0.03 * m[m.len() - 2] {
                beyond_tolerance += 1;
            }
            // The batch-means error estimates the true one: with 8 degrees of freedom it falls
            // within [1/4, 5/2] of it but with probability 3e-5.
            for (m, e) in d.window_means().iter().zip(d.window_errors()) {
                let ratio = e / m / true_error;
                assert!(
                    (0.25..2.5).contains(&ratio),
                    "seed {seed}: error {ratio} of the true one"
                );
            }
        }
        // The noise clause is what made some of them steady: a 3 % rule alone would have waited.
        assert!(
            beyond_tolerance > 0,
            "every verdict fell within 3 %: the test shows nothing"
        );
    }

    #[test]
    fn a_noisy_ramp_is_not_steady_while_it_rises() {
        // The flux rises by half its start value per second (+25 % per window at first, +8 % by
        // 4.5 s) under ±10 % noise (a window mean's error 0.8 %, the difference's 1.2 %): every
        // change between windows is resolved by 5 standard errors or more, so none may be called
        // steady, whatever the seed.
        for seed in 1..=10 {
            let mut state = seed;
            let mut d = SteadyDetector::new(0.5, 0.03, 0.0);
            for k in 1..=500 {
                let t = k as f64 * 0.01;
                let flux = 0.01 * (1.0 + t / 2.0) * (1.0 + 0.1 * noise(&mut state));
                if let Some(v) = d.push(t, flux, Q_OVER_M) {
                    assert_eq!(
                        v,
                        Verdict::Developing,
                        "seed {seed}: declared steady at t = {t}"
                    );
                }
            }
            assert_eq!(d.window_means().len(), 10);
        }
    }

    #[test]
    fn a_drifting_q_over_m_keeps_a_steady_flux_going_and_is_named_last_to_settle() {
        // The flux is stationary with ±5 % noise (a window mean's error 0.4 %, so the 3 %
        // tolerance holds it steady at every comparison); q/m grows in magnitude by 40 % of its start
        // value per second (≥ 7 % per window, each change resolved by many standard errors of its
        // ±2 % noise) until t = 3 s, then stays. The run must not be steady before q/m stops; then
        // it is, and q/m is the quantity that settled last.
        for seed in 1..=10 {
            let mut state = seed;
            let mut d = SteadyDetector::new(0.5, 0.03, 0.5);
            let mut steady = None;
            for k in 1..=800 {
                let t = k as f64 * 0.01;
                let flux = 0.015 * (1.0 + 0.05 * noise(&mut state));
                let drift = 1.0 + 0.4 * t.min(3.0);
                let q_over_m = -1e-6 * drift * (1.0 + 0.02 * noise(&mut state));
                if let Some(Verdict::Steady { since, last, .. }) = d.push(t, flux, q_over_m) {
                    steady = Some((since, last));
                    break;
                }
            }
            let (since, last) = steady.expect("steady once q/m stops drifting");
            assert!(
                since >= 3.0,
                "seed {seed}: steady since {since} s, q/m drifts until 3 s"
            );
            assert_eq!(last, LastToSettle::QOverM, "seed {seed}");
        }
    }

    #[test]
    fn windows_of_the_start_up_burst_are_not_compared() {
        // The burst window [0, 0.5) has by chance the mean of [0.5, 1); the flux then doubles at
        // 1 s and stays. Compared from t = 0 the run is "steady" since 0 s, which it is not;
        // comparing only from 0.5 s waits for the two windows after the jump.
        let flux = |t: f64| if t <= 1.0 { 0.01 } else { 0.02 };
        let first_steady = |after: f64| {
            let mut d = SteadyDetector::new(0.5, 0.03, after);
            (1..=400).find_map(|k| {
                let t = k as f64 * 0.01;
                match d.push(t, flux(t), Q_OVER_M) {
                    Some(Verdict::Steady { since, .. }) => Some(since),
                    _ => None,
                }
            })
        };
        assert_eq!(first_steady(0.0), Some(0.0));
        assert_eq!(first_steady(0.5), Some(1.0));
    }

    #[test]
    fn q_over_m_of_no_grain_and_zero_q_over_m() {
        // Without charging q/m is 0: steady with the flux. Without airborne grains in a window,
        // q/m is NaN there and that window cannot be compared.
        let mut d = SteadyDetector::new(0.5, 0.03, 0.0);
        let verdicts: Vec<Verdict> = (1..=101)
            .filter_map(|k| d.push(k as f64 * 0.01, 0.01, 0.0))
            .collect();
        assert_eq!(verdicts[0], Verdict::Developing, "one window closed");
        assert!(
            matches!(
                verdicts[1],
                Verdict::Steady {
                    last: LastToSettle::Both,
                    ..
                }
            ),
            "{verdicts:?}"
        );
        let mut d = SteadyDetector::new(0.5, 0.03, 0.0);
        for k in 1..=300 {
            let q = if k <= 150 { f64::NAN } else { 0.0 };
            if let Some(v) = d.push(k as f64 * 0.01, 0.01, q) {
                let t = k as f64 * 0.01;
                assert!(
                    t > 2.0 || v == Verdict::Developing,
                    "steady at {t} with an empty q/m window"
                );
            }
        }
        assert!(d.q_over_m_means()[0].is_nan());
    }

    #[test]
    fn a_run_ending_at_a_window_boundary_is_judged_on_its_last_window() {
        // t_max = 1.5 s, steady from the start: windows [0.5, 1) and [1, 1.5) are compared with the
        // sample at 1.5 s (once the comparison needed a sample past 1.5 s, so a 1.5 s run with
        // run.steady_after = 0.5 could never be steady).
        let mut d = SteadyDetector::new(0.5, 0.03, 0.5);
        let last = (1..=150)
            .filter_map(|k| d.push(k as f64 * 0.01, 0.01, Q_OVER_M))
            .last();
        assert!(
            matches!(last, Some(Verdict::Steady { since, .. }) if (since - 0.5).abs() < 1e-12),
            "{last:?}"
        );
    }
}
