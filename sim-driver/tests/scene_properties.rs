//! No numeric scene value makes validation panic or derive a non-finite number (issue 12).
//!
//! Property: for every numeric field of the scene (the driver's sections and the physics crates'
//! config structs they embed, every variant of every enum that carries numbers), any value given
//! with `--set PATH=VALUE` (0, −0, negative, subnormal, tiny, huge, ±1e308, ±MAX, NaN and ±inf,
//! and random values of every magnitude) either validates, and then every number `aeolian check`
//! derives ([`SceneParams::derived`]) is finite, or is refused with an error that names PATH —
//! never a panic, never a refusal reported under another field's name only. A non-finite value,
//! which `--set` refuses, is also tried the way a scene file gives it. Validation only: no bed is
//! generated, nothing runs (about 2 500 scenes, a second or two in all; `PROPTEST_CASES=50000`
//! hunts longer).
//!
//! [`SceneParams::derived`]: sim_driver::scene::SceneParams::derived

use std::collections::BTreeSet;
use std::panic::{AssertUnwindSafe, catch_unwind};

use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use sim_driver::scene::SceneSource;
use sim_driver::scene::{Derived, Scene};

/// How a field's value is written.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    /// An `f64` (or an `Option<f64>`, written bare).
    Real,
    /// A `u64` / `usize` (or an `Option` of one).
    Integer,
}

/// One numeric field: the path that errors must name, how `--set` writes a value into it, and the
/// `--set` arguments that select the enum variants it lives in.
#[derive(Clone, Copy, Debug)]
struct Field {
    /// The field's path, as error messages name it (enum variants left out).
    path: &'static str,
    /// The `--set` argument, `{}` standing for the value.
    set: &'static str,
    /// Overrides applied first (the variant that holds the field).
    base: &'static [&'static str],
    kind: Kind,
}

const fn real(path: &'static str, set: &'static str) -> Field {
    Field {
        path,
        set,
        base: &[],
        kind: Kind::Real,
    }
}

const fn integer(path: &'static str, set: &'static str) -> Field {
    Field {
        path,
        set,
        base: &[],
        kind: Kind::Integer,
    }
}

const fn within(field: Field, base: &'static [&'static str]) -> Field {
    Field { base, ..field }
}

const MONODISPERSE: &[&str] = &["grains.size=Monodisperse(diameter: 2.5e-4)"];
const UNIFORM: &[&str] = &["grains.size=Uniform(min: 1.5e-4, max: 4e-4)"];
const BIDISPERSE: &[&str] =
    &["grains.size=Bidisperse(small: 2e-4, large: 3e-4, large_fraction: 0.5)"];
const SIEVE: &[&str] =
    &["grains.size=Table(diameters: [1.5e-4, 2.5e-4, 3.5e-4], mass_fractions: [0.5, 0.5])"];
const CONSTANT_DENSITY: &[&str] = &["charging.model=ConstantDensity(charge_density: -6.6e-4)"];
const TRAPPED_ELECTRON: &[&str] =
    &["charging.model=TrappedElectron(density: 1e14, transfer_probability: 1.0)"];
const LEAKAGE: &[&str] =
    &["charging.leakage=SurfaceConduction(tau_ref: 1000.0, rh_ref: 30.0, rh_per_decade: 15.0)"];
const ISOTHERM_TABLE: &[&str] =
    &["charging.isotherm=Table(points: [(0.0, 0.0), (50.0, 6e-10), (100.0, 3e-9)])"];
const HERTZ: &[&str] =
    &["dem.normal_law=Hertz(youngs_modulus: 7e10, poisson_ratio: 0.17, design_speed: 5.0)"];
const IMPLICIT_WIND: &[&str] = &["wind.scheme=Implicit"];
const ROLLING: &[&str] = &["dem.rolling=ElasticPlastic(mu_r: 0.1, damping_ratio: 0.0)"];
const SPLASH_BED: &[&str] = &["bed.model=Splash", "bed.splash.source=KokRenno2009"];

/// Every numeric field of the scene; [`the_field_list_covers_every_numeric_field`] keeps it
/// complete.
const FIELDS: &[Field] = &[
    integer("seed", "seed={}"),
    real("lateral_factor", "lateral_factor={}"),
    // domain
    real("domain.length", "domain.length={}"),
    real("domain.bed_depth", "domain.bed_depth={}"),
    integer("domain.grain_count", "domain.grain_count={}"),
    integer(
        "domain.generator.candidates",
        "domain.generator.candidates={}",
    ),
    real("domain.active_depth", "domain.active_depth={}"),
    // grains
    real("grains.density", "grains.density={}"),
    real("grains.youngs_modulus", "grains.youngs_modulus={}"),
    real("grains.poisson_ratio", "grains.poisson_ratio={}"),
    real("grains.size.median", "grains.size.median={}"),
    real("grains.size.gsd", "grains.size.gsd={}"),
    real("grains.size.min", "grains.size.min={}"),
    real("grains.size.max", "grains.size.max={}"),
    within(
        real("grains.size.diameter", "grains.size.diameter={}"),
        MONODISPERSE,
    ),
    within(real("grains.size.min", "grains.size.min={}"), UNIFORM),
    within(real("grains.size.max", "grains.size.max={}"), UNIFORM),
    within(
        real("grains.size.small", "grains.size.small={}"),
        BIDISPERSE,
    ),
    within(
        real("grains.size.large", "grains.size.large={}"),
        BIDISPERSE,
    ),
    within(
        real(
            "grains.size.large_fraction",
            "grains.size.large_fraction={}",
        ),
        BIDISPERSE,
    ),
    within(
        real(
            "grains.size.diameters",
            "grains.size.diameters=[1.5e-4, {}, 3.5e-4]",
        ),
        SIEVE,
    ),
    within(
        real(
            "grains.size.mass_fractions",
            "grains.size.mass_fractions=[0.5, {}]",
        ),
        SIEVE,
    ),
    // env
    real("env.rh", "env.rh={}"),
    real("env.temperature", "env.temperature={}"),
    // charging
    real("charging.alpha", "charging.alpha={}"),
    real("charging.alpha_decay", "charging.alpha_decay={}"),
    real(
        "charging.min_approach_speed",
        "charging.min_approach_speed={}",
    ),
    real("charging.rho0", "charging.rho0={}"),
    real("charging.site_area", "charging.site_area={}"),
    real("charging.carrier_mass", "charging.carrier_mass={}"),
    real("charging.carrier_charge", "charging.carrier_charge={}"),
    real(
        "charging.film_permittivity",
        "charging.film_permittivity={}",
    ),
    real(
        "charging.isotherm.monolayer",
        "charging.isotherm.monolayer={}",
    ),
    real("charging.isotherm.c", "charging.isotherm.c={}"),
    within(
        real(
            "charging.isotherm.points",
            "charging.isotherm.points=[(0.0, 0.0), ({}, 6e-10), (100.0, 3e-9)]",
        ),
        ISOTHERM_TABLE,
    ),
    within(
        real(
            "charging.isotherm.points",
            "charging.isotherm.points=[(0.0, 0.0), (50.0, {}), (100.0, 3e-9)]",
        ),
        ISOTHERM_TABLE,
    ),
    real("charging.xi0", "charging.xi0=PeakRh({})"),
    real("charging.xi0", "charging.xi0=Ev({})"),
    within(
        real(
            "charging.model.charge_density",
            "charging.model.charge_density={}",
        ),
        CONSTANT_DENSITY,
    ),
    within(
        real("charging.model.density", "charging.model.density={}"),
        TRAPPED_ELECTRON,
    ),
    within(
        real(
            "charging.model.transfer_probability",
            "charging.model.transfer_probability={}",
        ),
        TRAPPED_ELECTRON,
    ),
    within(
        real("charging.leakage.tau_ref", "charging.leakage.tau_ref={}"),
        LEAKAGE,
    ),
    within(
        real("charging.leakage.rh_ref", "charging.leakage.rh_ref={}"),
        LEAKAGE,
    ),
    within(
        real(
            "charging.leakage.rh_per_decade",
            "charging.leakage.rh_per_decade={}",
        ),
        LEAKAGE,
    ),
    // wind
    real("wind.u_star", "wind.u_star={}"),
    real("wind.height", "wind.height={}"),
    integer("wind.cells", "wind.cells={}"),
    real("wind.roughness", "wind.roughness={}"),
    real("wind.air_density", "wind.air_density={}"),
    real("wind.viscosity", "wind.viscosity={}"),
    real("wind.kappa", "wind.kappa={}"),
    real("wind.first_cell", "wind.first_cell={}"),
    real("wind.tolerance", "wind.tolerance={}"),
    integer("wind.max_iterations", "wind.max_iterations={}"),
    real("wind.relaxation", "wind.relaxation={}"),
    within(real("wind.u_star", "wind.u_star={}"), IMPLICIT_WIND),
    within(real("wind.height", "wind.height={}"), IMPLICIT_WIND),
    within(real("wind.viscosity", "wind.viscosity={}"), IMPLICIT_WIND),
    // field
    real("field.heights", "field.heights=[{}]"),
    real("field.heights", "field.heights=[0.005, {}]"),
    real("field.permittivity", "field.permittivity={}"),
    // dem
    real("dem.k_n", "dem.k_n={}"),
    real("dem.restitution", "dem.restitution={}"),
    real("dem.gamma_n", "dem.gamma_n={}"),
    real("dem.friction", "dem.friction={}"),
    real("dem.k_t", "dem.k_t={}"),
    real("dem.gamma_t", "dem.gamma_t={}"),
    real("dem.dt", "dem.dt={}"),
    real("dem.steps_per_contact", "dem.steps_per_contact={}"),
    real("dem.min_steps_per_contact", "dem.min_steps_per_contact={}"),
    real("dem.sleeping.speed", "dem.sleeping.speed={}"),
    real("dem.sleeping.time", "dem.sleeping.time=ContactTimes({})"),
    real("dem.sleeping.time", "dem.sleeping.time=Seconds({})"),
    real("dem.sleeping.wake_speed", "dem.sleeping.wake_speed={}"),
    real("dem.skin", "dem.skin=Fraction({})"),
    real("dem.skin", "dem.skin=Metres({})"),
    real("dem.gravity", "dem.gravity=({}, -9.8)"),
    real("dem.gravity", "dem.gravity=(0.0, {})"),
    real("dem.flight_margin", "dem.flight_margin={}"),
    within(real("dem.rolling.mu_r", "dem.rolling.mu_r={}"), ROLLING),
    within(
        real("dem.rolling.damping_ratio", "dem.rolling.damping_ratio={}"),
        ROLLING,
    ),
    // bed
    real("bed.rest_time", "bed.rest_time={}"),
    real("bed.splash.speeds", "bed.splash.speeds=[{}]"),
    real("bed.splash.speeds", "bed.splash.speeds=[0.5, {}]"),
    real("bed.splash.angles", "bed.splash.angles=[{}]"),
    real("bed.splash.angles", "bed.splash.angles=[10.0, {}]"),
    integer("bed.splash.repeat", "bed.splash.repeat={}"),
    real("bed.splash.rolling", "bed.splash.rolling=({}, 1.0)"),
    real("bed.splash.rolling", "bed.splash.rolling=(-1.0, {})"),
    integer("bed.splash.seed", "bed.splash.seed={}"),
    within(real("bed.splash.strip", "bed.splash.strip={}"), SPLASH_BED),
    within(
        real(
            "dem.normal_law.youngs_modulus",
            "dem.normal_law.youngs_modulus={}",
        ),
        HERTZ,
    ),
    within(
        real(
            "dem.normal_law.poisson_ratio",
            "dem.normal_law.poisson_ratio={}",
        ),
        HERTZ,
    ),
    within(
        real(
            "dem.normal_law.design_speed",
            "dem.normal_law.design_speed={}",
        ),
        HERTZ,
    ),
    // flight
    real("flight.dt", "flight.dt={}"),
    // init
    real("init.injected", "init.injected={}"),
    real("init.speed_min", "init.speed_min={}"),
    real("init.speed_max", "init.speed_max={}"),
    real("init.angle_max", "init.angle_max={}"),
    real("init.height", "init.height={}"),
    // output
    real("output.interval", "output.interval={}"),
    real("output.bin_height", "output.bin_height={}"),
    real("output.snapshots", "output.snapshots={}"),
    real("output.profile_height", "output.profile_height={}"),
    real("output.checkpoint", "output.checkpoint={}"),
    real("output.size_classes", "output.size_classes=[{}]"),
    real("output.size_classes", "output.size_classes=[2e-4, {}]"),
    // run
    real("run.t_max", "run.t_max={}"),
    real("run.steady_window", "run.steady_window={}"),
    real("run.steady_tolerance", "run.steady_tolerance={}"),
    real("run.steady_after", "run.steady_after={}"),
    integer("run.threads", "run.threads={}"),
];

/// The values every field is tried with.
const SPECIAL_REALS: &[f64] = &[
    0.0,
    -0.0,
    -1.0,
    1.0,
    0.5,
    2.0,
    1e-300,
    -1e-300,
    5e-324,
    2.2e-308,
    1e-12,
    1e12,
    1e300,
    1e308,
    -1e308,
    f64::MAX,
    f64::MIN,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
];

/// Integer values, as `--set` text (negative and fractional ones are type errors).
const SPECIAL_INTEGERS: &[&str] = &[
    "0",
    "1",
    "2",
    "7",
    "1000",
    "1000000",
    "4294967296",
    "9223372036854775807",
    "18446744073709551615",
    "-1",
    "1.5",
];

/// A real as `--set` (RON) text: shortest round-trip digits.
fn ron_real(v: f64) -> String {
    if v.is_nan() {
        "NaN".to_string()
    } else if v.is_infinite() {
        if v > 0.0 { "inf" } else { "-inf" }.to_string()
    } else {
        format!("{v:e}")
    }
}

/// What one value of one field gave, or `None` if it is what it should be.
fn problem(field: &Field, value: &str) -> Option<String> {
    let mut set: Vec<String> = field.base.iter().map(|s| s.to_string()).collect();
    set.push(field.set.replace("{}", value));
    let args = SceneSource {
        set: set.clone(),
        ..Default::default()
    };
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        args.params()
            .map(|p| p.derived())
            .map_err(|e| e.to_string())
    }));
    judge(field, &format!("--set {}", set.join(" --set ")), outcome)
}

/// Whether an error message names `field`: its path, or the enum it lives in (a constraint
/// between the fields of a size distribution, an isotherm or the leakage law is reported at one
/// of them).
fn names(message: &str, field: &Field) -> bool {
    const ENUMS: &[&str] = &[
        "grains.size",
        "charging.isotherm",
        "charging.model",
        "charging.leakage",
        "dem.normal_law",
    ];
    message.contains(field.path)
        || ENUMS
            .iter()
            .any(|e| field.path.starts_with(&format!("{e}.")) && message.contains(e))
}

fn judge(
    field: &Field,
    what: &str,
    outcome: std::thread::Result<Result<Vec<Derived>, String>>,
) -> Option<String> {
    match outcome {
        Err(_) => Some(format!("{what}: validation panicked")),
        Ok(Err(message)) if !names(&message, field) => Some(format!(
            "{what}: the error does not name `{}`: {message}",
            field.path
        )),
        Ok(Err(_)) => None,
        Ok(Ok(rows)) => {
            let bad: Vec<String> = rows
                .iter()
                .filter(|r| r.values.iter().any(|v| !v.is_finite()))
                .map(|r| format!("{} = {} {:?}", r.quantity, r.text, r.values))
                .collect();
            (!bad.is_empty()).then(|| {
                format!(
                    "{what}: valid, but derives non-finite numbers: {}",
                    bad.join("; ")
                )
            })
        }
    }
}

/// A non-finite value the way a scene file gives it (`--set` refuses it before validation): the
/// field is set to a marker through `--set`, the scene written as RON, and the marker replaced.
fn problem_in_file(field: &Field, value: f64) -> Option<String> {
    const MARKER: f64 = 1.234_567_890_123_456_7e-77;
    let mut scene = Scene::default();
    let mut set: Vec<String> = field.base.iter().map(|s| s.to_string()).collect();
    set.push(field.set.replace("{}", &ron_real(MARKER)));
    scene
        .apply_overrides(&set)
        .expect("the marker is a valid value");
    let marker = ron::to_string(&MARKER).unwrap();
    let text = scene.to_ron();
    assert!(
        text.contains(&marker),
        "{}: the marker is not in {text}",
        field.path
    );
    let text = text.replace(&marker, &ron_real(value));
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        Scene::from_ron_str(&text, "scene.ron")
            .and_then(|s| s.validate())
            .map(|p| p.derived())
            .map_err(|e| e.to_string())
    }));
    judge(
        field,
        &format!("scene file with {} = {}", field.path, ron_real(value)),
        outcome,
    )
}

#[test]
fn every_field_refuses_or_accepts_each_special_value_cleanly() {
    let mut problems = Vec::new();
    for field in FIELDS {
        match field.kind {
            Kind::Real => {
                for &v in SPECIAL_REALS {
                    problems.extend(problem(field, &ron_real(v)));
                    if !v.is_finite() {
                        problems.extend(problem_in_file(field, v));
                    }
                }
            }
            Kind::Integer => {
                for v in SPECIAL_INTEGERS {
                    problems.extend(problem(field, v));
                }
            }
        }
    }
    assert!(
        problems.is_empty(),
        "{} problems:\n{}",
        problems.len(),
        problems.join("\n")
    );
}

/// Reals of every magnitude and class: any bit pattern (NaN, ±inf, subnormal included), and
/// log-uniform magnitudes of either sign, dense where physical values lie.
fn any_real() -> impl Strategy<Value = f64> {
    prop_oneof![
        proptest::num::f64::ANY,
        (-320.0..308.0f64, any::<bool>()).prop_map(|(e, neg)| {
            let v = 10f64.powf(e);
            if neg { -v } else { v }
        }),
        (-8.0..4.0f64).prop_map(|e| 10f64.powf(e)),
        prop::sample::select(SPECIAL_REALS),
    ]
}

fn any_value(kind: Kind) -> BoxedStrategy<String> {
    match kind {
        Kind::Real => any_real().prop_map(ron_real).boxed(),
        Kind::Integer => prop_oneof![
            any::<u64>().prop_map(|v| v.to_string()),
            (0u64..200).prop_map(|v| v.to_string()),
            prop::sample::select(SPECIAL_INTEGERS).prop_map(str::to_string),
        ]
        .boxed(),
    }
}

/// The field's value in its base scene, if it is one number (`None` for lists, tuples and unset
/// options).
fn default_of(field: &Field) -> Option<f64> {
    let mut scene = Scene::default();
    let base: Vec<String> = field.base.iter().map(|s| s.to_string()).collect();
    scene.apply_overrides(&base).unwrap();
    let mut node = scene.to_json();
    for segment in field.path.split('.') {
        node = loop {
            let map = node.as_object()?;
            if let Some(child) = map.get(segment) {
                break child.clone();
            }
            // Step through an enum's variant (`size.median` is `size.Lognormal.median`).
            let (variant, inner) = map.iter().next().filter(|_| map.len() == 1)?;
            variant
                .starts_with(|c: char| c.is_ascii_uppercase())
                .then_some(())?;
            node = inner.clone();
        };
    }
    // A variant holding the number itself (`xi0: PeakRh(30.0)`, `skin: Fraction(0.1)`).
    if let Some(map) = node.as_object()
        && map.len() == 1
    {
        node = map.values().next()?.clone();
    }
    node.as_f64()
}

/// Values within a factor 100 of `default` either way, where most refusals that depend on another
/// field's value lie.
fn near(default: f64) -> impl Strategy<Value = String> {
    (-2.0..2.0f64).prop_map(move |e| {
        if default.fract() == 0.0 && default.abs() >= 1.0 && default.abs() < 1e15 {
            // An integer field: stay an integer.
            format!("{}", (default * 10f64.powf(e)).round())
        } else {
            ron_real(default * 10f64.powf(e))
        }
    })
}

fn any_field_value() -> impl Strategy<Value = (Field, String)> {
    prop::sample::select(FIELDS).prop_flat_map(|f| {
        let values = match default_of(&f) {
            Some(d) if d != 0.0 => prop_oneof![any_value(f.kind), near(d)].boxed(),
            _ => any_value(f.kind),
        };
        values.prop_map(move |v| (f, v))
    })
}

/// A runner of `cases` cases (`PROPTEST_CASES` overrides, for a longer hunt).
fn runner(cases: u32) -> TestRunner {
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(cases);
    TestRunner::new(Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    })
}

#[test]
fn any_value_of_any_field_is_refused_by_name_or_derives_finite_numbers() {
    runner(256)
        .run(&any_field_value(), |(field, value)| {
            if let Some(p) = problem(&field, &value) {
                return Err(TestCaseError::fail(p));
            }
            Ok(())
        })
        .unwrap();
}

/// Two fields at once: refusals that depend on another field (an interval against a step, a
/// height against a bin) still name one of the two.
#[test]
fn any_two_values_are_refused_by_name_or_derive_finite_numbers() {
    runner(256)
        .run(
            &(any_field_value(), any_field_value()),
            |((a, va), (b, vb))| {
                let mut set: Vec<String> =
                    a.base.iter().chain(b.base).map(|s| s.to_string()).collect();
                set.push(a.set.replace("{}", &va));
                set.push(b.set.replace("{}", &vb));
                let args = SceneSource {
                    set: set.clone(),
                    ..Default::default()
                };
                let what = format!("--set {}", set.join(" --set "));
                let outcome = catch_unwind(AssertUnwindSafe(|| {
                    args.params()
                        .map(|p| p.derived())
                        .map_err(|e| e.to_string())
                }));
                let p = match outcome {
                    Ok(Err(m)) if names(&m, &a) || names(&m, &b) => None,
                    other => judge(&a, &what, other),
                };
                match p {
                    Some(p) => Err(TestCaseError::fail(p)),
                    None => Ok(()),
                }
            },
        )
        .unwrap();
}

/// Every numeric leaf of the scene's tree, for each variant the list selects: its path with the
/// variant names left out.
fn numeric_leaves(value: &serde_json::Value, path: &str, out: &mut BTreeSet<String>) {
    use serde_json::Value;
    match value {
        Value::Number(_) | Value::Null => {
            out.insert(path.to_string());
        }
        Value::Array(items) if items.iter().all(|v| !v.is_object()) => {
            out.insert(path.to_string());
        }
        Value::Object(map) => {
            for (key, child) in map {
                let is_variant =
                    map.len() == 1 && key.starts_with(|c: char| c.is_ascii_uppercase());
                let child_path = if is_variant {
                    path.to_string()
                } else if path.is_empty() {
                    key.clone()
                } else {
                    format!("{path}.{key}")
                };
                numeric_leaves(child, &child_path, out);
            }
        }
        _ => {}
    }
}

#[test]
fn the_field_list_covers_every_numeric_field() {
    let bases: BTreeSet<&[&str]> = FIELDS.iter().map(|f| f.base).collect();
    let listed: BTreeSet<&str> = FIELDS.iter().map(|f| f.path).collect();
    let mut found = BTreeSet::new();
    for base in bases {
        let mut scene = Scene::default();
        scene
            .apply_overrides(&base.iter().map(|s| s.to_string()).collect::<Vec<_>>())
            .unwrap();
        numeric_leaves(&scene.to_json(), "", &mut found);
    }
    // Not numbers a user tunes: the bed file's and the splash table's paths are `None` here,
    // and so is the leakage of the
    // default scene (its numbers are listed with the `LEAKAGE` base).
    found.remove("domain.bed_from");
    found.remove("bed.splash.table");
    found.remove("charging.leakage");
    let missing: Vec<&String> = found
        .iter()
        .filter(|p| !listed.contains(p.as_str()))
        .collect();
    assert!(missing.is_empty(), "fields not in FIELDS: {missing:?}");
    let stale: Vec<&&str> = listed.iter().filter(|p| !found.contains(**p)).collect();
    assert!(
        stale.is_empty(),
        "FIELDS names fields the scene lacks: {stale:?}"
    );
}
