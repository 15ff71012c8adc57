//! Where the saltation layer's high hops come from (issue 14's height gap, docs/validation.md
//! section 2.6): every hop of a coupled run, with what launched it, and every impact on the bed,
//! with what came back up, so that the coupled run's own splash can be set beside the splash
//! table's shots.
//!
//!     cargo run --release -p studies --example hop_origins -- \
//!         --out hops-dem [--from 1.0] [--set domain.length=0.05 --set run.t_max=2.0 ...]
//!
//! It runs the scene (the default scene with the `--set` overrides) one flight step at a time and
//! watches the airborne grains (DESIGN section 8). A **hop** starts when a grain becomes airborne
//! (it left its last contact) or when an airborne grain's velocity jumps by more than gravity,
//! drag and the field can change it in a flight step ([`JUMP`]: a collision inside the step, or
//! a splash bed's impact, which rebounds the grain within the step); it ends when the grain
//! touches something or jumps again. Each hop is written with its launch velocity and height,
//! its apex, and its **origin**:
//!
//! - `rebound`: the grain's previous hop ended at the bed (its bottom within one mean diameter
//!   D̄ of the surface, moving down) less than [`WINDOW`] ago: what a table shot measures;
//! - `midair`: its previous hop ended higher than that (a collision with another grain in the air);
//! - `ejectum`: it had not been airborne for [`WINDOW`] (a bed grain lifted off).
//!
//! For a DEM bed, a hop launched from a contact also gets the fastest grain it was touching at the
//! flight step before (the partner's speed, and whether the partner was itself airborne within
//! [`WINDOW`]): a rebound off a bed grain that is still moving is the "cooperative" splash a table
//! of shots into a quiet bed lacks.
//!
//! Each hop also carries the grain's charge at launch and the charging contacts it made since it
//! last landed on the bed.
//!
//! An **impact** is a hop of at least D̄ apex that ends at the bed; it is written with its speed,
//! angle, the grain's radius, its spin as a fraction of rolling (`topspin`, DEM bed only: the
//! splash bed's spins are not exposed) and its charge, and with the first hop of the same grain
//! within [`WINDOW`] whose apex clears D̄ (the table's rebound criterion): its launch velocity
//! carried ballistically to the surface height as the table records it, its charge then and the
//! charging contacts in between. Hops and impacts from `--from` on are written to
//! `<out>-hops.csv` and `<out>-impacts.csv`; `docs/scripts/hop_origins.py` sets them beside the
//! table.

use std::io::Write;

use glam::DVec2;
use sim_driver::saltation::Simulation;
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
    /// Fastest grain touched at the flight step before the launch, its speed (m/s) (NaN: none
    /// found, or a splash bed).
    partner_speed: f64,
    partner_airborne: bool,
    /// The impact (index into `impacts`) this hop may be the rebound of.
    after_impact: Option<usize>,
    /// The grain's charge at launch (C), and the charging contacts it made since it last landed.
    q0: f64,
    contacts0: u32,
}

/// How a hop ended.
#[derive(Clone, Copy)]
struct Landing {
    t: f64,
    at_bed: bool,
}

struct ImpactRow {
    t: f64,
    speed: f64,
    angle_deg: f64,
    radius: f64,
    /// The impactor's spin as the fraction of rolling it had, ω r / |v| signed so that rolling in
    /// the direction it moves is positive (topspin) (0 for a splash bed, which has no spin).
    topspin: f64,
    /// Charge at the impact (C).
    q_in: f64,
    rebound: Option<DVec2>,
    /// At the rebound's launch: the charge (C) and the charging contacts made since the impact.
    q_out: f64,
    contacts: u32,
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
    let dt1 = params.flight.dt;
    let g = -params.dem.gravity().y;
    let d_mean = sim.mean_diameter();
    let steps = (params.run.t_max / dt1).round() as u64;
    let is_dem = sim.dem_world().is_some();

    let n0 = sim.bed().len();
    let mut hop: Vec<Option<Hop>> = vec![None; n0];
    let mut landing: Vec<Option<Landing>> = vec![None; n0];
    let mut last_airborne = vec![f64::NEG_INFINITY; n0];
    let mut open_impact: Vec<Option<usize>> = vec![None; n0];
    let mut impacts: Vec<ImpactRow> = Vec::new();
    let mut hops = std::io::BufWriter::new(std::fs::File::create(format!("{out}-hops.csv"))?);
    writeln!(
        hops,
        "t0,duration,origin,radius,v0x,v0y,bottom0,apex,partner_speed,partner_airborne,q0,contacts0"
    )?;
    let (mut prev_air, mut prev_pos, mut prev_vel) = (Vec::new(), Vec::new(), Vec::new());
    let mut prev_contacts: Vec<u32> = Vec::new();
    let mut prev_spin: Vec<f64> = Vec::new();
    // Charging contacts of each grain since it last landed (the run's charged impacts).
    let mut charged_since: Vec<u32> = vec![0; n0];
    let mut charged_now: Vec<u32> = vec![0; n0];
    let (mut charges, mut prev_charges): (Vec<f64>, Vec<f64>) = (Vec::new(), Vec::new());
    for step in 0..steps {
        prev_air.clear();
        prev_pos.clear();
        prev_vel.clear();
        prev_contacts.clear();
        let n_prev = sim.bed().len();
        prev_air.extend((0..n_prev).map(|i| sim.is_airborne(i)));
        prev_pos.extend_from_slice(sim.bed().positions());
        prev_vel.extend_from_slice(sim.bed().velocities());
        prev_contacts.extend_from_slice(sim.bed().contact_counts());
        prev_charges.clear();
        prev_charges.extend(sim.charges());
        prev_spin.clear();
        if let Some(w) = sim.dem_world() {
            prev_spin.extend_from_slice(w.angular_velocities());
        }
        sim.step()?;
        let t = (step + 1) as f64 * dt1;
        let n = sim.bed().len();
        if n > hop.len() {
            hop.resize(n, None);
            landing.resize(n, None);
            last_airborne.resize(n, f64::NEG_INFINITY);
            open_impact.resize(n, None);
            charged_since.resize(n, 0);
            charged_now.resize(n, 0);
        }
        charged_now.iter_mut().for_each(|c| *c = 0);
        for &(g, _) in sim.charged_impacts() {
            charged_now[g] += 1;
        }
        charges.clear();
        charges.extend(sim.charges());
        let surface = sim.surface();
        let record = t >= from;
        for i in 0..n {
            let air = sim.is_airborne(i);
            let was = i < n_prev && prev_air[i];
            let (p, v, r) = (
                sim.bed().positions()[i],
                sim.bed().velocities()[i],
                sim.bed().radii()[i],
            );
            let bottom = p.y - r - surface;
            // Did the hop in flight end in this step (a contact, or a jump within the step)?
            let mut ended = None;
            if was {
                let expected = prev_vel[i] + DVec2::new(0.0, -g * dt1);
                let jumped = air && (v - expected).length() > JUMP;
                if !air || jumped {
                    let pb = prev_pos[i].y - r - surface;
                    ended = Some(Landing {
                        t,
                        at_bed: pb < d_mean && prev_vel[i].y < 0.0,
                    });
                }
            }
            if let Some(l) = ended {
                if let Some(h) = hop[i].take() {
                    // The hop's last airborne velocity is its impact velocity.
                    let vin = prev_vel[i];
                    if l.at_bed && h.apex >= d_mean && record {
                        open_impact[i] = Some(impacts.len());
                        impacts.push(ImpactRow {
                            t,
                            speed: vin.length(),
                            angle_deg: (-vin.y).atan2(vin.x.abs()).to_degrees(),
                            radius: r,
                            topspin: prev_spin
                                .get(i)
                                .map_or(0.0, |w| -w * r * vin.x.signum() / vin.length()),
                            // Before the step's contacts charged it.
                            q_in: prev_charges.get(i).copied().unwrap_or(0.0),
                            rebound: None,
                            q_out: f64::NAN,
                            contacts: 0,
                        });
                    }
                    if record && h.t0 >= from {
                        write_hop(&mut hops, &h, t, r)?;
                    }
                    if let Some(k) = h.after_impact
                        && h.apex >= d_mean
                        && impacts[k].rebound.is_none()
                    {
                        // Carried ballistically from the launch height to the surface.
                        let vy = (h.v0.y * h.v0.y + 2.0 * g * h.bottom0).max(0.0).sqrt();
                        impacts[k].rebound = Some(DVec2::new(h.v0.x, vy));
                        impacts[k].q_out = h.q0;
                        impacts[k].contacts = h.contacts0;
                    }
                }
                landing[i] = Some(l);
                if l.at_bed {
                    // The count restarts with the landing step's own contacts.
                    charged_since[i] = 0;
                }
            }
            charged_since[i] += charged_now[i];
            if air {
                last_airborne[i] = t;
            }
            // A new hop: airborne now, and either not before or its last one just ended.
            if air && (!was || ended.is_some()) {
                let origin = match landing[i] {
                    Some(l) if t - l.t <= WINDOW && l.at_bed => Origin::Rebound,
                    Some(l) if t - l.t <= WINDOW => Origin::Midair,
                    _ => Origin::Ejectum,
                };
                let (partner_speed, partner_airborne) = if is_dem && i < n_prev && !was {
                    partner(
                        i,
                        &prev_pos,
                        &prev_vel,
                        sim.bed().radii(),
                        &last_airborne,
                        t,
                    )
                } else {
                    (f64::NAN, false)
                };
                let after_impact = open_impact[i].filter(|&k| t - impacts[k].t <= WINDOW);
                hop[i] = Some(Hop {
                    t0: t,
                    origin,
                    v0: v,
                    bottom0: bottom,
                    apex: bottom,
                    partner_speed,
                    partner_airborne,
                    after_impact,
                    q0: charges[i],
                    contacts0: charged_since[i],
                });
            }
            if let Some(h) = hop[i].as_mut() {
                h.apex = h.apex.max(bottom);
            }
        }
        if step % 5000 == 0 {
            eprintln!(
                "t = {t:.2} s, {} airborne, {} impacts recorded",
                sim.airborne_now(),
                impacts.len()
            );
        }
    }
    hops.flush()?;
    let mut w = std::io::BufWriter::new(std::fs::File::create(format!("{out}-impacts.csv"))?);
    writeln!(
        w,
        "t,speed,angle_deg,radius,topspin,rebound,vout_x,vout_y,q_in,q_out,contacts"
    )?;
    for m in &impacts {
        let (rb, vx, vy) = m.rebound.map_or((0, f64::NAN, f64::NAN), |v| (1, v.x, v.y));
        writeln!(
            w,
            "{},{},{},{},{},{rb},{vx},{vy},{},{},{}",
            m.t, m.speed, m.angle_deg, m.radius, m.topspin, m.q_in, m.q_out, m.contacts
        )?;
    }
    w.flush()?;
    eprintln!(
        "{} impacts recorded; over the run {} lift-offs, {} bed impacts, {} mid-air collisions; wrote {out}-hops.csv, {out}-impacts.csv",
        impacts.len(),
        sim.counters().lift_offs,
        sim.counters().bed_impacts,
        sim.counters().airborne_collisions
    );
    Ok(())
}

fn write_hop(w: &mut impl Write, h: &Hop, t: f64, r: f64) -> std::io::Result<()> {
    writeln!(
        w,
        "{},{},{},{r},{},{},{},{},{},{},{},{}",
        h.t0,
        t - h.t0,
        h.origin.name(),
        h.v0.x,
        h.v0.y,
        h.bottom0,
        h.apex,
        h.partner_speed,
        u8::from(h.partner_airborne),
        h.q0,
        h.contacts0
    )
}

/// The fastest grain `i` touched at the previous flight step (positions `pos`, velocities `vel`):
/// its speed and whether it had been airborne within [`WINDOW`] before `t`.
fn partner(
    i: usize,
    pos: &[DVec2],
    vel: &[DVec2],
    radii: &[f64],
    last_airborne: &[f64],
    t: f64,
) -> (f64, bool) {
    let (mut best, mut airborne) = (f64::NAN, false);
    for j in 0..pos.len() {
        if j == i {
            continue;
        }
        // Periodic in x is ignored: a partner across the seam is missed (rare on a 5 cm strip).
        let d = (pos[i] - pos[j]).length();
        if d < radii[i] + radii[j] {
            let s = vel[j].length();
            if best.is_nan() || s > best {
                best = s;
                airborne = t - last_airborne[j] <= WINDOW;
            }
        }
    }
    (best, airborne)
}
