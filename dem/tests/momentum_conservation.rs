//! Law: Newton's third law: the contact forces on the two grains of a pair are equal and opposite,
//! so every collision, with normal and tangential damping and friction, conserves the total
//! linear momentum exactly; only rounding remains.
//! Source: DESIGN section 3 (the pair kernel writes −F to the partner).
//! Tolerance: 1e-12 of Σ m|v|: a collision takes ~10³ steps of a few rounding errors
//! (ε = 1.1e-16) each in m·(F/m)·dt.

mod common;
use common::*;
use dem::{DemConfig, DemParams, Grain, World};
use glam::DVec2;
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]
    #[test]
    fn collisions_conserve_momentum_to_rounding(
        ra in 1.0e-4f64..1.5e-4, rb in 1.0e-4f64..1.5e-4,
        v in 0.05f64..5.0, b_frac in -0.9f64..0.9,
        wa in -2e4f64..2e4, wb in -2e4f64..2e4,
        e in 0.3f64..1.0, mu in 0.0f64..1.0, gamma_t in prop::option::of(0.0f64..2e4),
        hertz in proptest::bool::ANY,
    ) {
        // Both normal laws: Newton's third law is the pair kernel's, whatever the law.
        let normal_law = if hertz {
            dem::NormalLawConfig::Hertz(dem::HertzConfig::default())
        } else {
            dem::NormalLawConfig::Linear
        };
        let cfg = free_space(DemConfig {
            restitution: e, friction: mu, gamma_t: gamma_t.unwrap_or(0.0), normal_law,
            ..DemConfig::default()
        });
        let params = DemParams::new(&cfg, &scene(1.0e-4, 1.5e-4)).unwrap();
        let mut w = World::new(params);
        let offset = b_frac * (ra + rb);
        let (ma, mb) = (mass(ra), mass(rb));
        w.add_grain(Grain { position: DVec2::new(0.02, 0.05), velocity: DVec2::new(v, 0.0), angular_velocity: wa,
                            radius: ra, density: None }).unwrap();
        w.add_grain(Grain { position: DVec2::new(0.02 + (ra + rb) * 1.01, 0.05 + offset), velocity: DVec2::ZERO,
                            angular_velocity: wb, radius: rb, density: None }).unwrap();
        let p0 = w.velocities()[0] * ma + w.velocities()[1] * mb;
        let scale = ma * w.velocities()[0].length() + mb * w.velocities()[1].length();
        let mut touched = false;
        // 10⁴ steps: up to 7 ms at t_c/10, in which a grain at 5 m/s flies 35 mm; they start 50 mm
        // above the floor, which would add its impulse.
        for _ in 0..20 {
            w.run(500).unwrap();
            touched |= !w.events().impacts.is_empty();
            let p = w.velocities()[0] * ma + w.velocities()[1] * mb;
            prop_assert!((p - p0).length() <= 1e-12 * scale, "Δp = {:?} of {}", p - p0, scale);
        }
        prop_assert!(touched, "the grains never met");
    }
}
