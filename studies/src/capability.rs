//! DP capability as DNV-ST-0111 defines it: for each direction the
//! weather comes from (relative to the bow, 10° steps), the largest DP
//! capability number (Beaufort number of the standard's Table 2-1: wind,
//! waves and current together) whose loads, times the dynamic allowance,
//! the propulsors can balance; intact and with each single unit lost.
//!
//! - Level 1: the standard's own prescriptive load formulas and thrust
//!   (`data/dnv-st-0111.toml`, with what it leaves out), so the numbers
//!   compare with other vessels' Level 1 numbers.
//! - Level 2: the plant's own loads (`Plant::force_at_rest` with the mean
//!   drift of a sea built for each sea state) and its thrust with the
//!   losses in that current and the interactions (`Plant::unit_thrust_at_rest`
//!   at full pitch), the same dynamic allowance.
//!
//! The allocation is the optimisation the standard asks for: the smallest
//! largest utilisation u of any unit such that the units' forces balance
//! the load exactly (a linear programme, solved with `microlp`); the load
//! is held when u ≤ 1. Signs in this module are the plant's: x forward, y
//! to starboard, moments positive clockwise seen from above; the
//! standard's formulas (y to port) are converted where they are written.

use crate::models::Models;
use dp_plant::data::{Kind, Vessel};
use serde::Deserialize;

/// One row of the standard's Table 2-1.
#[derive(Clone, Copy, Debug, Deserialize)]
pub struct Environment {
    /// DP capability number (Beaufort).
    pub bf: u32,
    /// Mean wind 10 m above the sea, m/s.
    pub wind: f64,
    /// Significant wave height, m.
    pub hs: f64,
    /// Peak period, s.
    pub tp: f64,
    /// Current, m/s.
    pub current: f64,
}

#[derive(Clone, Debug, Deserialize)]
struct WindCoef {
    cx: f64,
    cy: f64,
    lever: f64,
}

#[derive(Clone, Debug, Deserialize)]
struct CurrentCoef {
    cx: f64,
    cy: f64,
    lever: f64,
    lever_min: f64,
    lever_max: f64,
}

#[derive(Clone, Debug, Deserialize)]
struct WaveCoef {
    a1: f64,
    a2: f64,
    b1: f64,
    cwl_min: f64,
    cwl_max: f64,
    c1: f64,
    c2: f64,
    c3: f64,
    c4: f64,
    kx: f64,
    sx: f64,
    ex: f64,
    ky: f64,
    sy: f64,
    ey: f64,
    m1: f64,
    m2: f64,
}

#[derive(Clone, Debug, Deserialize)]
struct ThrustCoef {
    eta1_propeller: f64,
    eta1_tunnel: f64,
    eta2_tunnel: f64,
    eta2_forward: f64,
    eta2_reverse_cpp_open: f64,
    eta_m_tunnel: f64,
    eta_m_shaft_line: f64,
}

/// The Pelican's Level 1 inputs beyond its vessel data.
#[derive(Clone, Debug, Deserialize)]
pub struct Hull {
    /// Centre of the lateral wind area, m forward of Lpp/2.
    pub xl_air: f64,
    /// Lateral underwater area, m².
    pub al_current: f64,
    /// Its centre, m.
    pub xl_current: f64,
    /// Longitudinal submerged length, m.
    pub los: f64,
    /// Its centre, m.
    pub x_los: f64,
    /// Waterline entrance angle, rad.
    pub bow_angle: f64,
    /// Waterplane area aft of Lpp/2, m².
    pub aw_laft: f64,
}

/// The `[level3]` table of the standard's data file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Level3Data {
    /// Largest radial excursion, m.
    pub max_position: f64,
    /// Largest heading deviation, deg.
    pub max_heading: f64,
    /// Length of a realisation after the start-up time, h.
    pub hours: f64,
    /// Realisations per evaluation.
    pub seeds: u64,
    /// Start-up time excluded from the statistics, s.
    pub discard: f64,
    /// The gust spectrum.
    pub gust_spectrum: String,
    /// Lost bound, m.
    pub lost: f64,
    /// Water depth of the runs, m.
    pub water_depth: f64,
    /// Whether the values were checked against the standard's text.
    pub verified: bool,
    /// Where they come from.
    pub source: String,
}

/// The standard's values (`data/dnv-st-0111.toml`).
#[derive(Clone, Debug, Deserialize)]
pub struct Standard {
    rho_air: f64,
    rho_water: f64,
    g: f64,
    tz_from_tp: f64,
    /// Dynamic allowance on the loads.
    pub dynamic_factor: f64,
    beta_misc: f64,
    /// Table 2-1.
    pub environment: Vec<Environment>,
    wind: WindCoef,
    current: CurrentCoef,
    wave: WaveCoef,
    thrust: ThrustCoef,
    /// The vessel's Level 1 inputs.
    pub pelican: Hull,
    /// Level 3's limits, lengths and their status.
    pub level3: Level3Data,
}

/// The data file, compiled in (its one copy is `studies/data/dnv-st-0111.toml`).
pub const DATA: &str = include_str!("../data/dnv-st-0111.toml");

impl Standard {
    /// Parse the data file.
    pub fn load() -> Result<Standard, String> {
        toml::from_str(DATA).map_err(|e| format!("studies/data/dnv-st-0111.toml: {e}"))
    }

    /// Tp over Tz of the standard's wave spectrum.
    pub fn tz_from_tp(&self) -> f64 {
        self.tz_from_tp
    }

    /// Level 1 loads (X, Y, N; plant's signs) of weather `env` coming from
    /// `d` rad clockwise off the bow, before the dynamic allowance.
    pub fn level1_loads(&self, v: &Vessel, env: &Environment, d: f64) -> [f64; 3] {
        use std::f64::consts::PI;
        let d = d.rem_euclid(2.0 * PI);
        let dir = if d <= PI { d } else { 2.0 * PI - d };
        let (lpp, b, t) = (v.ship.length, v.ship.beam, v.ship.draft);
        let h = &self.pelican;
        // [3.5] wind.
        let w = &self.wind;
        let q = 0.5 * self.rho_air * env.wind * env.wind;
        let wx = -w.cx * q * v.wind_loads.frontal_area * d.cos();
        let wy = w.cy * q * v.wind_loads.lateral_area * d.sin();
        let wn = wy * (h.xl_air + w.lever * (1.0 - 2.0 * dir / PI) * lpp);
        // [3.6] current.
        let c = &self.current;
        let q = 0.5 * self.rho_water * env.current * env.current;
        let cx = -c.cx * q * b * t * d.cos();
        let cy = c.cy * q * h.al_current * d.sin();
        let lever = (c.lever * (1.0 - 2.0 * dir / PI)).clamp(c.lever_min, c.lever_max);
        let cn = cy * (h.xl_current + lever * lpp);
        // [3.7] wave drift.
        let (mut fx, mut fy, mut fn_) = (0.0, 0.0, 0.0);
        if env.hs > 0.0 {
            let k = &self.wave;
            let q = 0.5 * self.rho_water * self.g * env.hs * env.hs;
            let tz = env.tp / self.tz_from_tp;
            let cwl = (h.aw_laft / (lpp / 2.0 * b)).clamp(k.cwl_min, k.cwl_max);
            let h1a = k.a1 * h.bow_angle.powf(k.a2);
            let h1b = k.b1 * cwl * cwl;
            let h1 = h1a + dir / PI * (h1b - h1a);
            let h2 = k.c1 + k.c2 * (k.c3 * (dir - k.c4)).atan();
            let f = |tt: f64| {
                if tt < 1.0 {
                    1.0
                } else {
                    tt.powi(-3) * (1.0 - tt.powi(-3)).exp()
                }
            };
            fx = q * b * k.kx * h1 * h2 * f(tz / (k.sx * lpp.powf(k.ex)));
            fy = q * h.los * k.ky * d.sin() * f(tz / (k.sy * b.powf(k.ey)));
            fn_ = fy * (h.x_los + (k.m1 - k.m2 * dir / PI) * h.los);
        }
        // The standard's y is to port and its moments counter-clockwise.
        [wx + cx + fx, -(wy + cy + fy), -(wn + cn + fn_)]
    }

    /// Level 1 effective thrust of each unit, forward and reverse, N:
    /// η1 η2 (D P η_M)^(2/3) β_misc, P in kW.
    pub fn level1_thrust(&self, v: &Vessel) -> Vec<(f64, f64)> {
        let k = &self.thrust;
        v.propulsor
            .iter()
            .map(|u| {
                let (e1, e2f, e2r, em) = match u.kind {
                    Kind::Tunnel => (k.eta1_tunnel, k.eta2_tunnel, k.eta2_tunnel, k.eta_m_tunnel),
                    Kind::Main => (
                        k.eta1_propeller,
                        k.eta2_forward,
                        k.eta2_reverse_cpp_open,
                        k.eta_m_shaft_line,
                    ),
                };
                let base =
                    (u.diameter * u.max_power / 1e3 * em).powf(2.0 / 3.0) * e1 * self.beta_misc;
                (base * e2f, base * e2r)
            })
            .collect()
    }
}

/// A unit as the allocation sees it: where it acts, along which axis,
/// its limits (N, forward and reverse, both ≥ 0).
#[derive(Clone, Debug, PartialEq)]
pub struct Unit {
    /// Unit name as the data set names it (prop_1, bow_2, ...).
    pub name: String,
    /// Position (x forward, y to starboard), m.
    pub x: f64,
    /// y, m.
    pub y: f64,
    /// Force along x (true) or y.
    pub along_x: bool,
    /// Largest forward thrust, N.
    pub fwd: f64,
    /// Largest reverse thrust, N.
    pub rev: f64,
}

impl Unit {
    /// Force and moment (X, Y, N) per newton of thrust.
    pub fn column(&self) -> [f64; 3] {
        if self.along_x {
            [1.0, 0.0, -self.y]
        } else {
            [0.0, 1.0, self.x]
        }
    }
}

/// The smallest largest utilisation u with which `units` balance the load
/// `tau` (they give −tau), and the thrusts; `None` if no u ≤ `u_max` does.
pub fn allocate(units: &[Unit], tau: [f64; 3], u_max: f64) -> Option<(f64, Vec<f64>)> {
    use microlp::{ComparisonOp, OptimizationDirection, Problem};
    let mut pb = Problem::new(OptimizationDirection::Minimize);
    let u = pb.add_var(1.0, (0.0, u_max));
    let t: Vec<_> = units
        .iter()
        .map(|un| pb.add_var(0.0, (-un.rev * u_max, un.fwd * u_max)))
        .collect();
    for (q, tq) in tau.iter().enumerate() {
        let expr: Vec<_> = units
            .iter()
            .zip(&t)
            .map(|(un, v)| (*v, un.column()[q]))
            .collect();
        pb.add_constraint(expr.as_slice(), ComparisonOp::Eq, -tq);
    }
    for (un, v) in units.iter().zip(&t) {
        pb.add_constraint([(*v, 1.0), (u, -un.fwd)].as_slice(), ComparisonOp::Le, 0.0);
        pb.add_constraint([(*v, -1.0), (u, -un.rev)].as_slice(), ComparisonOp::Le, 0.0);
    }
    let sol = pb.solve().ok()?;
    Some((sol[u], t.iter().map(|v| sol[*v]).collect()))
}

/// The units of a vessel with limits per unit.
pub fn units(v: &Vessel, limits: &[(f64, f64)]) -> Vec<Unit> {
    v.propulsor
        .iter()
        .zip(limits)
        .map(|(u, (f, r))| Unit {
            name: u.name.clone(),
            x: u.x,
            y: u.y,
            along_x: u.kind == Kind::Main,
            fwd: *f,
            rev: *r,
        })
        .collect()
}

/// Capability per direction: the DP capability number, and which
/// failure (unit lost) is the worst there.
#[derive(Clone, Debug)]
pub struct Plot {
    /// Directions the weather comes from, deg clockwise off the bow.
    pub dirs: Vec<f64>,
    /// Capability number (Beaufort) per direction, all units working.
    pub intact: Vec<u32>,
    /// Per unit lost: its name and the numbers.
    pub failures: Vec<(String, Vec<u32>)>,
}

impl Plot {
    /// The worst single failure per direction: number and unit.
    pub fn worst(&self) -> Vec<(u32, &str)> {
        (0..self.dirs.len())
            .map(|k| {
                self.failures
                    .iter()
                    .map(|(n, v)| (v[k], n.as_str()))
                    .min_by_key(|x| x.0)
                    .unwrap_or((self.intact[k], "none"))
            })
            .collect()
    }

    /// The standard's numbers: (A) lowest within ±30° of the bow and (B)
    /// over all directions, intact; (C), (D) the same for the worst
    /// single failure.
    pub fn numbers(&self) -> [u32; 4] {
        let near = |d: f64| d <= 30.0 + 1e-9 || d >= 330.0 - 1e-9;
        let worst: Vec<u32> = self.worst().iter().map(|w| w.0).collect();
        let min_where = |v: &[u32], f: &dyn Fn(f64) -> bool| {
            self.dirs
                .iter()
                .zip(v)
                .filter(|(d, _)| f(**d))
                .map(|(_, x)| *x)
                .min()
                .unwrap_or(0)
        };
        [
            min_where(&self.intact, &near),
            min_where(&self.intact, &|_| true),
            min_where(&worst, &near),
            min_where(&worst, &|_| true),
        ]
    }
}

/// The capability number at one direction: the largest BF such that it
/// and every lower one are held by `units` (u ≤ 1).
fn number(units: &[Unit], loads: &dyn Fn(usize) -> [f64; 3], n_env: usize) -> u32 {
    let mut best = 0;
    for k in 0..n_env {
        match allocate(units, loads(k), 10.0) {
            Some((u, _)) if u <= 1.0 + 1e-9 => best = k as u32,
            _ => break,
        }
    }
    best
}

/// Level 1 of the vessel.
pub fn level1(st: &Standard, v: &Vessel, step_deg: f64) -> Plot {
    let limits = st.level1_thrust(v);
    let dirs: Vec<f64> = (0..(360.0 / step_deg).round() as usize)
        .map(|k| k as f64 * step_deg)
        .collect();
    let run = |us: &[Unit]| -> Vec<u32> {
        dirs.iter()
            .map(|d| {
                let loads = |k: usize| {
                    st.level1_loads(v, &st.environment[k], d.to_radians())
                        .map(|x| x * st.dynamic_factor)
                };
                number(us, &loads, st.environment.len())
            })
            .collect()
    };
    let all = units(v, &limits);
    let intact = run(&all);
    let failures = (0..all.len())
        .map(|i| {
            let mut us = all.clone();
            let name = us.remove(i).name;
            (name, run(&us))
        })
        .collect();
    Plot {
        dirs,
        intact,
        failures,
    }
}

/// Level 2: the plant's own loads and thrust losses (one sea built per
/// capability number; the scenario's other parameters kept).
pub fn level2(st: &Standard, m: &Models, step_deg: f64) -> Result<Plot, String> {
    use std::f64::consts::PI;
    let v = &m.plant.vessel;
    let dirs: Vec<f64> = (0..(360.0 / step_deg).round() as usize)
        .map(|k| k as f64 * step_deg)
        .collect();
    // Per BF: the plant with that weather (T1 of the ITTC spectrum from the
    // standard's Tp: T1 = 1.086 Tz for Pierson–Moskowitz).
    let mut plants = vec![];
    for e in &st.environment {
        let mut p = m.plant.params.clone();
        p.hs = e.hs;
        p.t_mean = if e.tp > 0.0 {
            1.086 * e.tp / st.tz_from_tp
        } else {
            p.t_mean
        };
        p.wind_speed = e.wind;
        p.wind_gusts = false;
        p.current_speed = e.current;
        let plant = dp_plant::plant::Plant::new(v.clone(), p.clone())?;
        let s = plant.init(0.0);
        plants.push((plant, s, p));
    }
    // Loads and limits per (direction, BF).
    let n = v.propulsor.len();
    let mut table = vec![];
    for d in &dirs {
        let mut row = vec![];
        for (plant, s, p) in &plants {
            let mut p = p.clone();
            // The weather comes from d off the bow with the ship heading
            // north: it travels towards d + 180°.
            let to = d.to_radians() + PI;
            p.wind_dir = to;
            p.wave_dir = to;
            p.current_dir = to;
            let drift = plant.mean_drift(s, &p, 0.0);
            let tau = plant
                .force_at_rest(s, &p, 0.0, &[0.0; dp_plant::plant::UNITS], drift)
                .map(|x| x * st.dynamic_factor);
            let fwd = plant.unit_thrust_at_rest(
                s,
                &p,
                0.0,
                &std::array::from_fn(|i| v.propulsor[i].pd_max),
            );
            let rev = plant.unit_thrust_at_rest(
                s,
                &p,
                0.0,
                &std::array::from_fn(|i| -v.propulsor[i].pd_max),
            );
            let limits: Vec<(f64, f64)> = (0..n).map(|i| (fwd[i].abs(), rev[i].abs())).collect();
            row.push((tau, limits));
        }
        table.push(row);
    }
    let run = |skip: Option<usize>| -> Vec<u32> {
        table
            .iter()
            .map(|row| {
                let mut best = 0;
                for (k, (tau, limits)) in row.iter().enumerate() {
                    let mut us = units(v, limits);
                    if let Some(i) = skip {
                        us.remove(i);
                    }
                    match allocate(&us, *tau, 10.0) {
                        Some((u, _)) if u <= 1.0 + 1e-9 => best = k as u32,
                        _ => break,
                    }
                }
                best
            })
            .collect()
    };
    let intact = run(None);
    let failures = (0..n)
        .map(|i| (v.propulsor[i].name.clone(), run(Some(i))))
        .collect();
    Ok(Plot {
        dirs,
        intact,
        failures,
    })
}

/// A polar capability plot (up = bow, clockwise, the direction the weather
/// comes from; radius: DP capability number 0–11), drawn by the master's
/// polar plot into `path` (.svg or .png).
pub fn polar_plot(path: &std::path::Path, title: &str, plot: &Plot) -> Result<(), String> {
    let worst: Vec<u32> = plot.worst().iter().map(|w| w.0).collect();
    let trace = |label: &str, vals: &[u32]| dp_plot::Trace {
        label: label.into(),
        points: plot
            .dirs
            .iter()
            .zip(vals)
            .map(|(d, bf)| (*d, *bf as f64))
            .collect(),
    };
    dp_plot::polar(
        path,
        &dp_plot::Polar {
            title: format!("{title}, weather from off the bow"),
            traces: vec![
                trace("intact", &plot.intact),
                trace("worst single failure", &worst),
            ],
            unit: "DP capability number, Beaufort".into(),
            closed: true,
            mark: None,
            r_max: Some(11.0),
        },
    )
}

/// The study into `out`; returns the Markdown.
pub fn study(m: &Models, out: &std::path::Path) -> Result<String, String> {
    use std::fmt::Write;
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let st = Standard::load()?;
    let v = &m.plant.vessel;
    let l1 = level1(&st, v, 10.0);
    let l2 = level2(&st, m, 10.0)?;
    let write = |name: &str, text: &str| {
        let p = out.join(name);
        std::fs::write(&p, text).map_err(|e| format!("{}: {e}", p.display()))
    };
    polar_plot(
        &out.join("capability-level1.svg"),
        "DP capability Level 1 (DNV-ST-0111 formulas)",
        &l1,
    )?;
    polar_plot(
        &out.join("capability-level2.svg"),
        "DP capability Level 2 (the plant's loads and thrust losses)",
        &l2,
    )?;
    let n1 = l1.numbers();
    let n2 = l2.numbers();
    let mut md = format!(
        "# DP capability (DNV-ST-0111)\n\nFor each direction the weather comes from (off the bow, 10° steps), the largest DP capability number of the standard's Table 2-1 (wind, waves and current together, all from that direction) whose loads × {} the propulsors balance with no unit beyond its limit (the allocation minimises the largest utilisation, a linear programme). Level 1 uses the standard's formulas and thrust (`studies/data/dnv-st-0111.toml`, which says what it leaves out); Level 2 the plant's own loads (wind, current with its Munk moment, mean wave drift) and thrust with its losses in the current.\n\n\
         | | A (±30° of the bow, intact) | B (all directions, intact) | C (±30°, worst single failure) | D (all, worst single failure) |\n|---|---|---|---|---|\n\
         | DP capability-L1 | {} | {} | {} | {} |\n| DP capability-L2 | {} | {} | {} | {} |\n\n![Level 1](capability-level1.svg) ![Level 2](capability-level2.svg)\n\n",
        st.dynamic_factor, n1[0], n1[1], n1[2], n1[3], n2[0], n2[1], n2[2], n2[3]
    );
    let _ = writeln!(md, "| from [°] | L1 intact | L1 worst failure | L2 intact | L2 worst failure |\n|---|---|---|---|---|");
    let (w1, w2) = (l1.worst(), l2.worst());
    let mut csv = dp_master::table::Table::new([
        "from_deg",
        "l1_intact",
        "l1_worst",
        "l1_worst_unit",
        "l2_intact",
        "l2_worst",
        "l2_worst_unit",
    ]);
    for (k, d) in l1.dirs.iter().enumerate() {
        let _ = writeln!(
            md,
            "| {d:.0} | {} | {} ({}) | {} | {} ({}) |",
            l1.intact[k], w1[k].0, w1[k].1, l2.intact[k], w2[k].0, w2[k].1
        );
        csv.row([
            d.to_string(),
            l1.intact[k].to_string(),
            w1[k].0.to_string(),
            w1[k].1.to_string(),
            l2.intact[k].to_string(),
            w2[k].0.to_string(),
            w2[k].1.to_string(),
        ]);
    }
    let _ = writeln!(md, "\nEach failure named (its numbers A, B):\n\n| unit lost | L1 A | L1 B | L2 A | L2 B |\n|---|---|---|---|---|");
    for ((name, a), (_, b)) in l1.failures.iter().zip(&l2.failures) {
        let ab = |v: &[u32], dirs: &[f64]| {
            let near = dirs
                .iter()
                .zip(v)
                .filter(|(d, _)| **d <= 30.0 + 1e-9 || **d >= 330.0 - 1e-9)
                .map(|(_, x)| *x)
                .min()
                .unwrap_or(0);
            (near, v.iter().copied().min().unwrap_or(0))
        };
        let (a1, b1) = ab(a, &l1.dirs);
        let (a2, b2) = ab(b, &l2.dirs);
        let _ = writeln!(md, "| {name} | {a1} | {b1} | {a2} | {b2} |");
    }
    write("capability.csv", &csv.finish())?;
    write("capability.md", &md)?;
    Ok(md)
}
