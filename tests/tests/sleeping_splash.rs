//! Law: sleeping does not change the physics of a splash (DESIGN section 3: "sleeping must not
//! change the physics measurably"; issue 3: "sleeping on and off give the same splash statistics
//! within their statistical error").
//!
//! The experiment is `aeolian splash` (`studies::splash`): the same 16 shots, 2 m/s
//! at 15° (a typical saltation impact) at the same random x, into the same settled 2 cm strip of
//! the default bed (≈ 780 grains; a narrower strip is disturbed nearly whole by one shot, so
//! sleeping would have little to save), once with sleeping off (every grain integrated: the reference)
//! and once with the default `dem.sleeping` and `domain.active_depth`.
//!
//! Criterion: for each of the four statistics (rebound fraction, mean restitution, mean rebound
//! angle, mean number of ejecta), the two means differ by at most 3 combined standard errors,
//! |m_on − m_off| ≤ 3 √(se_on² + se_off²): a two-sided test at 0.27% per statistic (about 1% for
//! the four), treating the two runs as independent samples (the shots are in fact paired, which
//! only makes the test conservative). The test can fail: the same criterion flags the setting
//! the defaults replaced (deep layers frozen 4 D̄ below the surface, wake speed 5 mm/s), which
//! doubles the ejecta (see `docs/validation.md`, section "Splash"), and sleeping must also save
//! most of the work, or it would not be worth its risk.

use sim_driver::scene::SceneSource;
use studies::splash::{self, Condition, SampleMean, SplashOptions};

fn splash(set: &[&str]) -> Condition {
    let mut all = vec![
        "domain.length=0.02".to_string(),
        "init.injected=50".to_string(), // one grain on the 2 cm strip
    ];
    all.extend(set.iter().map(|s| s.to_string()));
    let params = SceneSource {
        set: all,
        ..SceneSource::default()
    }
    .params()
    .unwrap();
    let options = SplashOptions {
        speeds: vec![2.0],
        angles: vec![15.0],
        repeat: 16,
    };
    splash::compute(&params, &options).unwrap().conditions[0]
}

/// Standard error, with the binomial floor for a fraction at 0 or 1 (a sample of n all-equal
/// outcomes still has an uncertainty of about 1/(2n)).
fn se(e: &SampleMean, fraction: bool) -> f64 {
    if fraction {
        let n = e.n as f64;
        let p = e.mean.clamp(0.5 / n, 1.0 - 0.5 / n);
        (p * (1.0 - p) / n).sqrt()
    } else {
        e.se
    }
}

/// The four statistics' differences in combined standard errors.
fn z_scores(on: &Condition, off: &Condition) -> [(&'static str, f64); 4] {
    let z = |a: &SampleMean, b: &SampleMean, fraction: bool| {
        (a.mean - b.mean) / (se(a, fraction).powi(2) + se(b, fraction).powi(2)).sqrt()
    };
    [
        ("rebound fraction", z(&on.rebound, &off.rebound, true)),
        ("restitution", z(&on.restitution, &off.restitution, false)),
        (
            "rebound angle",
            z(&on.rebound_angle, &off.rebound_angle, false),
        ),
        ("ejecta", z(&on.ejecta, &off.ejecta, false)),
    ]
}

#[test]
fn sleeping_on_and_off_give_the_same_splash_statistics() {
    let off = splash(&["dem.sleeping.enabled=false"]);
    let on = splash(&[]);
    // A real splash: the grain rebounds and throws grains out.
    assert!(off.rebound.mean > 0.5 && off.ejecta.mean > 1.0, "{off:?}");
    for (name, z) in z_scores(&on, &off) {
        assert!(
            z.abs() <= 3.0,
            "{name}: sleeping on differs from off by {z:+.2} standard errors\n on: {on:?}\noff: {off:?}"
        );
    }
    // Sleeping is worth it: the shots cost a fraction of the grain-steps.
    assert!(
        on.particle_steps < 0.5 * off.particle_steps,
        "sleeping saves too little: {:.3e} vs {:.3e} grain-steps per shot",
        on.particle_steps,
        off.particle_steps
    );

    // The criterion detects a distortion: freezing the bed 4 D̄ below the surface with a low
    // wake speed (the former defaults) doubles the ejecta.
    let frozen = splash(&[
        "domain.active_depth=1e-3",
        "dem.sleeping.wake_speed=5e-3",
        "dem.sleeping.speed=1e-3",
        "dem.sleeping.time=Seconds(2e-3)",
    ]);
    let z = z_scores(&frozen, &off)[3].1;
    assert!(
        z > 3.0,
        "a frozen deep bed should change the ejecta: z = {z:+.2}"
    );
}
