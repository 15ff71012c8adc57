//! Where the saltation layer's high hops come from, and who carries its charge (issue 14's gaps,
//! docs/validation.md section 2.6): every hop of a coupled run, with what launched it, and every
//! impact on the bed, with what came back up, so that the coupled run's own splash can be set
//! beside the splash table's shots.
//!
//!     cargo run --release -p studies --example hop_origins -- \
//!         --out hops-dem [--from 1.0] [--set domain.length=0.05 --set run.t_max=2.0 ...]
//!
//! It runs the scene (the default scene with the `--set` overrides) through the run loop and, as
//! the loop's observer, looks at the airborne grains (DESIGN section 8) after every flight step.
//! A **hop** starts when a grain becomes airborne (it left its last contact) or when an airborne
//! grain's velocity jumps by more than gravity, drag and the field can change it in a flight step
//! ([`JUMP`]: a collision inside the step, or a splash bed's impact, which rebounds the grain
//! within the step); it ends when the grain touches something or jumps again. Each hop is written
//! with its launch velocity and height, its apex, the grain's charge at launch, the charging
//! contacts it made since it last landed on the bed, the apex of its previous hop, and its
//! **origin**:
//!
//! - `rebound`: the grain's previous hop ended at the bed (its bottom within one mean diameter
//!   D̄ of the surface, moving down) less than [`WINDOW`] ago: what a table shot measures;
//! - `midair`: its previous hop ended otherwise (in a collision in the air, or touching a grain
//!   while rising) less than [`WINDOW`] ago;
//! - `ejectum`: it had not been airborne for [`WINDOW`] (a bed grain lifted off).
//!
//! An **impact** is a hop of at least D̄ apex that ends at the bed; it is written with its speed,
//! angle, the grain's radius, its spin as a fraction of rolling (`topspin`) and its charge, and with the first hop of the same grain
//! within [`WINDOW`] whose apex clears D̄ (the table's rebound criterion): its launch velocity
//! carried ballistically to the surface height as the table records it, its charge then and the
//! charging contacts in between. Hops and impacts from `--from` on are written to
//! `<out>-hops.csv` and `<out>-impacts.csv`, and the charging contacts from then on are counted
//! by normal approach speed (printed); `docs/scripts/hop_origins.py` sets the files beside the
//! table.

use std::io::Write;

use glam::DVec2;
use sim_driver::saltation::executor::{Control, Executor, Observer};
use sim_driver::saltation::{Output, Simulation};
use sim_driver::scene::SceneSource;

/// Any error, printed by `main` (an example needs no error type of its own).
type Result<T> = std::result::Result<T, Box<dyn std::error::Error + Send + Sync>>;

/// How long after an impact a launch still counts as its outcome (s): the splash table's window
/// (`sim_driver::splash_shot::WINDOW`).
const WINDOW: f64 = sim_driver::splash_shot::WINDOW;
/// The velocity change in one flight step beyond which an airborne grain has collided (m/s). Drag
/// changes a 250 µm grain's velocity by ~2 mm/s per 0.1 ms step at 3 m/s relative speed, gravity
/// by 1 mm/s, the field by less than 0.01 mm/s: ten times the largest.
const JUMP: f64 = 0.02;
/// Bins of the charging contacts' normal approach speeds: factors of 2 from 1 cm/s.
const SPEED_BINS: usize = 10;

#[derive(Clone, Copy, PartialEq, Eq)]
enum Origin {
    Rebound,
    Midair,
    Ejectum,
}

impl Origin {
    fn name(self) -> &'static str {
        match self {
            Origin::Rebound => "rebound",
            Origin::Midair => "midair",
            Origin::Ejectum => "ejectum",
        }
    }
}

/// A hop in flight.
#[derive(Clone, Copy)]
struct Hop {
    t0: f64,
    origin: Origin,
    v0: DVec2,
    /// Bottom above the surface at launch (m).
    bottom0: f64,
    apex: f64,
    /// The impact (index into `impacts`) this hop may be the rebound of.
    after_impact: Option<usize>,
    /// The grain's charge at launch (C), and the charging contacts it made since it last landed.
    q0: f64,
    contacts0: u32,
    /// The apex of the grain's previous hop (m) (NaN: none since it was last at rest).
    apex_before: f64,
}

/// How a hop ended.
#[derive(Clone, Copy)]
struct Landing {
    t: f64,
    at_bed: bool,
}

/// A finished hop, as written.
struct HopRow {
    hop: Hop,
    duration: f64,
    radius: f64,
}

struct ImpactRow {
    t: f64,
    speed: f64,
    angle_deg: f64,
    radius: f64,
    /// The impactor's spin as the fraction of rolling it had, ω r / |v| signed so that rolling in
    /// the direction it moves is positive (topspin).
    topspin: f64,
    /// Charge at the impact (C).
    q_in: f64,
    rebound: Option<DVec2>,
    /// At the rebound's launch: the charge (C) and the charging contacts made since the impact.
    q_out: f64,
    contacts: u32,
}

/// The grains as they were at the end of the previous flight step.
#[derive(Default)]
struct Before {
    airborne: Vec<bool>,
    positions: Vec<DVec2>,
    velocities: Vec<DVec2>,
    charges: Vec<f64>,
    /// Angular velocities (rad/s).
    spins: Vec<f64>,
}

impl Before {
    fn of(sim: &Simulation) -> Self {
        let n = sim.bed().len();
        Self {
            airborne: (0..n).map(|i| sim.is_airborne(i)).collect(),
            positions: sim.bed().positions().to_vec(),
            velocities: sim.bed().velocities().to_vec(),
            charges: sim.charges().collect(),
            spins: sim.bed().spins().to_vec(),
        }
    }
}

/// The run loop's observer that follows the hops.
struct Recorder {
    from: f64,
    dt1: f64,
    gravity: f64,
    mean_diameter: f64,
    before: Before,
    /// Per grain: the hop in flight, how its last hop ended, the impact it may be rebounding
    /// from, its charging contacts since it last landed and in this step, its last hop's apex.
    hop: Vec<Option<Hop>>,
    landing: Vec<Option<Landing>>,
    open_impact: Vec<Option<usize>>,
    charged_since: Vec<u32>,
    charged_now: Vec<u32>,
    last_apex: Vec<f64>,
    hops: Vec<HopRow>,
    impacts: Vec<ImpactRow>,
    contact_speeds: [u64; SPEED_BINS],
}

impl Recorder {
    fn new(sim: &Simulation, from: f64, dt1: f64, gravity: f64) -> Self {
        Self {
            from,
            dt1,
            gravity,
            mean_diameter: sim.mean_diameter(),
            before: Before::of(sim),
            hop: Vec::new(),
            landing: Vec::new(),
            open_impact: Vec::new(),
            charged_since: Vec::new(),
            charged_now: Vec::new(),
            last_apex: Vec::new(),
            hops: Vec::new(),
            impacts: Vec::new(),
            contact_speeds: [0; SPEED_BINS],
        }
    }

    /// One flight step just ended (`sim` as it is now, `self.before` as it was).
    fn after_step(&mut self, sim: &Simulation) {
        let (t, dt1, g, d_mean) = (sim.time(), self.dt1, self.gravity, self.mean_diameter);
        let n = sim.bed().len();
        if n > self.hop.len() {
            self.hop.resize(n, None);
            self.landing.resize(n, None);
            self.open_impact.resize(n, None);
            self.charged_since.resize(n, 0);
            self.charged_now.resize(n, 0);
            self.last_apex.resize(n, f64::NAN);
        }
        let record = t >= self.from;
        self.charged_now.iter_mut().for_each(|c| *c = 0);
        for &(grain, hit) in sim.charged_impacts() {
            self.charged_now[grain] += 1;
            if record {
                let bin = ((hit.normal_speed / 0.01).log2().floor().max(0.0) as usize)
                    .min(SPEED_BINS - 1);
                self.contact_speeds[bin] += 1;
            }
        }
        let charges: Vec<f64> = sim.charges().collect();
        let surface = sim.surface();
        let b = &self.before;
        let n_before = b.airborne.len();
        for i in 0..n {
            let air = sim.is_airborne(i);
            let was = i < n_before && b.airborne[i];
            let (p, v, r) = (
                sim.bed().positions()[i],
                sim.bed().velocities()[i],
                sim.bed().radii()[i],
            );
            let bottom = p.y - r - surface;
            // Did the hop in flight end in this step (a contact, or a jump within the step)?
            let mut ended = None;
            if was {
                let expected = b.velocities[i] + DVec2::new(0.0, -g * dt1);
                let jumped = air && (v - expected).length() > JUMP;
                if !air || jumped {
                    let below = b.positions[i].y - r - surface;
                    ended = Some(Landing {
                        t,
                        at_bed: below < d_mean && b.velocities[i].y < 0.0,
                    });
                }
            }
            if let Some(l) = ended {
                if let Some(h) = self.hop[i].take() {
                    // The hop's last airborne velocity is its impact velocity.
                    let vin = b.velocities[i];
                    if l.at_bed && h.apex >= d_mean && record {
                        self.open_impact[i] = Some(self.impacts.len());
                        self.impacts.push(ImpactRow {
                            t,
                            speed: vin.length(),
                            angle_deg: (-vin.y).atan2(vin.x.abs()).to_degrees(),
                            radius: r,
                            // In the impact frame (+x the way it moves), as the table has it.
                            topspin: b.spins.get(i).map_or(0.0, |w| {
                                splash::rolling_fraction(vin.x.signum() * w, r, vin.length())
                            }),
                            // Before the step's contacts charged it.
                            q_in: b.charges.get(i).copied().unwrap_or(0.0),
                            rebound: None,
                            q_out: f64::NAN,
                            contacts: 0,
                        });
                    }
                    if record && h.t0 >= self.from {
                        self.hops.push(HopRow {
                            hop: h,
                            duration: t - h.t0,
                            radius: r,
                        });
                    }
                    self.last_apex[i] = h.apex;
                    if let Some(k) = h.after_impact
                        && h.apex >= d_mean
                        && self.impacts[k].rebound.is_none()
                    {
                        // Carried ballistically from the launch height to the surface.
                        let vy = (h.v0.y * h.v0.y + 2.0 * g * h.bottom0).max(0.0).sqrt();
                        let m = &mut self.impacts[k];
                        m.rebound = Some(DVec2::new(h.v0.x, vy));
                        m.q_out = h.q0;
                        m.contacts = h.contacts0;
                    }
                }
                self.landing[i] = Some(l);
                if l.at_bed {
                    // The count restarts with the landing step's own contacts.
                    self.charged_since[i] = 0;
                }
            }
            self.charged_since[i] += self.charged_now[i];
            // A new hop: airborne now, and either not before or its last one just ended.
            if air && (!was || ended.is_some()) {
                let origin = match self.landing[i] {
                    Some(l) if t - l.t <= WINDOW && l.at_bed => Origin::Rebound,
                    Some(l) if t - l.t <= WINDOW => Origin::Midair,
                    _ => Origin::Ejectum,
                };
                let after_impact = self.open_impact[i].filter(|&k| t - self.impacts[k].t <= WINDOW);
                self.hop[i] = Some(Hop {
                    t0: t,
                    origin,
                    v0: v,
                    bottom0: bottom,
                    apex: bottom,
                    after_impact,
                    q0: charges[i],
                    contacts0: self.charged_since[i],
                    apex_before: if origin == Origin::Ejectum {
                        f64::NAN
                    } else {
                        self.last_apex[i]
                    },
                });
            }
            if let Some(h) = self.hop[i].as_mut() {
                h.apex = h.apex.max(bottom);
            }
        }
        self.before = Before::of(sim);
    }
}

impl Observer for Recorder {
    fn interval(&mut self, sim: &Simulation, _output: Output) -> sim_driver::Result<Control> {
        if (sim.time() / 0.5).fract() < 0.01 {
            eprintln!(
                "t = {:.2} s, {} airborne, {} impacts recorded",
                sim.time(),
                sim.airborne_now(),
                self.impacts.len()
            );
        }
        Ok(Control::Continue)
    }

    fn step(&mut self, sim: &Simulation) -> sim_driver::Result<()> {
        self.after_step(sim);
        Ok(())
    }
}

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut overrides = Vec::new();
    let (mut out, mut from) = (String::from("hops"), 1.0);
    let mut k = 0;
    while k < args.len() {
        let value = args.get(k + 1).cloned().ok_or("every flag takes a value")?;
        match args[k].as_str() {
            "--set" => overrides.push(value),
            "--out" => out = value,
            "--from" => from = value.parse()?,
            other => return Err(format!("unknown flag {other}").into()),
        }
        k += 2;
    }
    let mut scene = SceneSource::default().params()?.scene;
    scene.apply_overrides(&overrides)?;
    let params = scene.validate()?;
    if sim_driver::splash_table::draws_from_table(&params) {
        sim_driver::splash_table::load_or_measure(&params, &|_, _| {})?;
    }
    let report = sim_driver::bed::build(&params, &mut |_| {})?;
    let mut sim = Simulation::new(&params, &report)?;
    let mut rec = Recorder::new(&sim, from, params.flight.dt, -params.dem.gravity().y);
    Executor::new(&params).run_intervals(&mut sim, &mut rec)?;

    let mut w = std::io::BufWriter::new(std::fs::File::create(format!("{out}-hops.csv"))?);
    writeln!(
        w,
        "t0,duration,origin,radius,v0x,v0y,bottom0,apex,q0,contacts0,apex_before"
    )?;
    for row in &rec.hops {
        let h = &row.hop;
        writeln!(
            w,
            "{},{},{},{},{},{},{},{},{},{},{}",
            h.t0,
            row.duration,
            h.origin.name(),
            row.radius,
            h.v0.x,
            h.v0.y,
            h.bottom0,
            h.apex,
            h.q0,
            h.contacts0,
            h.apex_before
        )?;
    }
    w.flush()?;
    let mut w = std::io::BufWriter::new(std::fs::File::create(format!("{out}-impacts.csv"))?);
    writeln!(
        w,
        "t,speed,angle_deg,radius,topspin,rebound,vout_x,vout_y,q_in,q_out,contacts"
    )?;
    for m in &rec.impacts {
        let (rb, vx, vy) = m.rebound.map_or((0, f64::NAN, f64::NAN), |v| (1, v.x, v.y));
        writeln!(
            w,
            "{},{},{},{},{},{rb},{vx},{vy},{},{},{}",
            m.t, m.speed, m.angle_deg, m.radius, m.topspin, m.q_in, m.q_out, m.contacts
        )?;
    }
    w.flush()?;
    let bins: Vec<String> = rec
        .contact_speeds
        .iter()
        .enumerate()
        .map(|(k, n)| format!("<{:.2}: {n}", 0.01 * 2f64.powi(k as i32 + 1)))
        .collect();
    eprintln!(
        "charging contacts from {from} s, by normal approach speed (m/s): {}",
        bins.join(", ")
    );
    let c = sim.counters();
    eprintln!(
        "{} impacts recorded; over the run {} lift-offs, {} bed impacts, {} mid-air collisions; wrote {out}-hops.csv, {out}-impacts.csv",
        rec.impacts.len(),
        c.lift_offs,
        c.bed_impacts,
        c.airborne_collisions
    );
    Ok(())
}
