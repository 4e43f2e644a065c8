//! Where equilibrium is possible (the paper's section 4.2, figures 26–27):
//! can the propulsors, within a share of their effective thrust (the
//! paper's 80 % of maximum pitch), balance the mean wind, current and
//! wave-drift loads at a heading?
//!
//! The balance uses the plant's own equations of motion for the ship at
//! rest (`Plant::force_at_rest`: mean wind, current with its Munk moment,
//! the mean of the drift force the plant applies, thrust with its losses
//! and the propulsors' side forces) and the controller's own allocation
//! with heading priority and pitch map (`dp_controller::alloc`). It is
//! solved as the controller's integral action would: the demand moves by
//! the remaining force until nothing remains, so the pitch found is the
//! one the plant needs, losses included. The share of effective thrust a
//! unit uses is then its thrust–pitch fraction at that pitch: the loss
//! scales the thrust at every pitch alike.

use crate::models::Models;
use dp_plant::plant::Params;

/// The paper's criterion: 80 % of maximum pitch.
pub const PAPER_LIMIT: f64 = 0.8;

/// An equilibrium (or the attempt at one).
#[derive(Clone, Debug, PartialEq)]
pub struct Equilibrium {
    /// Pitch per unit.
    pub pitch: [f64; dp_plant::plant::UNITS],
    /// Share of effective thrust per group (propellers, bow, stern): the
    /// largest unit of the group.
    pub utilisation: [f64; 3],
    /// The loads balanced (ship axes; N, N, N·m): the mean drift.
    pub drift: [f64; 3],
    /// What remains unbalanced (N, N, N·m).
    pub residual: [f64; 3],
    /// The allocation's demand (ship axes; N, N, N·m) that gives the pitch:
    /// what the controller's integral and feed-forward hold together.
    pub demand: [f64; 3],
    /// The propulsors balance the loads within their full thrust.
    pub balanced: bool,
}

impl Equilibrium {
    /// The most loaded group (0 propellers, 1 bow, 2 stern) and its share.
    pub fn most_loaded(&self) -> (usize, f64) {
        (0..3)
            .map(|g| (g, self.utilisation[g]))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap_or((0, 0.0))
    }

    /// Balanced with every group within `limit` of its effective thrust.
    pub fn holds(&self, limit: f64) -> bool {
        self.balanced && self.most_loaded().1 <= limit + 1e-9
    }
}

/// Group names, as the report prints them.
pub const GROUPS: [&str; 3] = ["propellers", "bow", "stern"];

/// The equilibrium of `p`'s weather at heading `psi` (rad).
pub fn solve(m: &Models, p: &Params, psi: f64) -> Equilibrium {
    solve_with(m, p, psi, m.plant.mean_drift(&m.plant_state, p, psi))
}

/// [`solve`] with the mean drift given (zero: the balance without it).
pub fn solve_with(m: &Models, p: &Params, psi: f64, drift: [f64; 3]) -> Equilibrium {
    solve_parts(&m.plant, &m.plant_state, &m.controller, p, psi, drift)
}

/// [`solve`] for a plant, its state and a controller given apart.
fn solve_parts(
    plant: &dp_plant::plant::Plant,
    s: &dp_plant::plant::State,
    controller: &crate::models::ControllerModel,
    p: &Params,
    psi: f64,
    drift: [f64; 3],
) -> Equilibrium {
    let avail = p.avail;
    let scale = [1e3, 1e3, 1e5];
    let mut demand = [0.0f64; 3];
    let mut pitch = [0.0f64; dp_plant::plant::UNITS];
    let mut residual = [f64::INFINITY; 3];
    let mut balanced = false;
    let mut stuck = 0;
    for _ in 0..400 {
        let a = controller.allocate(&avail, demand);
        pitch = a.pitch;
        residual = plant.force_at_rest(s, p, psi, &pitch, drift);
        if (0..3).all(|q| residual[q].abs() < 1e-3 * scale[q]) {
            balanced = !a.saturated.iter().any(|x| *x);
            break;
        }
        // Saturated and the demand still pushing outwards: no equilibrium
        // within full thrust (give it a few steps: heading priority may
        // move the solution).
        if a.saturated.iter().any(|x| *x) {
            stuck += 1;
            if stuck > 20 {
                break;
            }
        } else {
            stuck = 0;
        }
        for q in 0..3 {
            demand[q] -= residual[q];
        }
    }
    let v = &plant.vessel;
    let mut utilisation = [0.0f64; 3];
    for (k, un) in v.propulsor.iter().enumerate() {
        let g = group_of(&un.name);
        let f = dp_plant::data::interp(
            &v.propulsion.pd,
            &v.propulsion.thrust_fraction,
            pitch[k].abs() / un.pd_max,
        );
        utilisation[g] = utilisation[g].max(f);
    }
    Equilibrium {
        pitch,
        utilisation,
        drift,
        residual,
        demand,
        balanced,
    }
}

/// Group index of a unit by its name (props, bow_*, stern_*).
pub fn group_of(name: &str) -> usize {
    if name.starts_with("bow") {
        1
    } else if name.starts_with("stern") {
        2
    } else {
        0
    }
}

/// A map of equilibria over two directions.
pub struct Map {
    /// Title drawn above the map.
    pub title: String,
    /// What the x and y axes vary (travel directions, deg from north).
    pub x_label: String,
    /// y axis.
    pub y_label: String,
    /// Directions of the axes, deg.
    pub xs: Vec<f64>,
    /// y directions, deg.
    pub ys: Vec<f64>,
    /// Equilibria, `cells[j][i]` at (`xs[i]`, `ys[j]`).
    pub cells: Vec<Vec<Equilibrium>>,
    /// A point to mark (situation A), deg.
    pub mark: Option<(f64, f64, String)>,
    /// Heading, deg.
    pub heading: f64,
}

/// What a map varies.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Axes {
    /// Wind direction (x) against wave direction (y), current as given.
    WindWave,
    /// Current direction (x) against wind-and-wave direction (y).
    CurrentWeather,
}

/// The map at heading `heading_deg` over directions 0..360 in `step_deg`.
/// A map's direction step: positive, at most 90°, dividing 360° into a
/// whole number of cells.
pub fn check_step(step_deg: f64) -> Result<(), String> {
    let n = 360.0 / step_deg;
    if !(step_deg.is_finite() && step_deg > 0.0 && step_deg <= 90.0 && (n - n.round()).abs() < 1e-9)
    {
        return Err(format!(
            "equilibrium: --step {step_deg}; expected a step in degrees that divides 360 (at most 90)"
        ));
    }
    Ok(())
}

pub fn map(m: &Models, base: &Params, heading_deg: f64, axes: Axes, step_deg: f64) -> Map {
    let d = std::f64::consts::PI / 180.0;
    let n = (360.0 / step_deg).round() as usize;
    let dirs: Vec<f64> = (0..n).map(|k| k as f64 * step_deg).collect();
    let mut cells = Vec::with_capacity(n);
    for &y in &dirs {
        let mut row = Vec::with_capacity(n);
        for &x in &dirs {
            let mut p = base.clone();
            match axes {
                Axes::WindWave => {
                    p.wind_dir = x * d;
                    p.wave_dir = y * d;
                }
                Axes::CurrentWeather => {
                    p.current_dir = x * d;
                    p.wind_dir = y * d;
                    p.wave_dir = y * d;
                }
            }
            row.push(solve(m, &p, heading_deg * d));
        }
        cells.push(row);
    }
    let (xl, yl, mark) = match axes {
        Axes::WindWave => (
            "wind direction (towards) [deg]",
            "wave direction (towards) [deg]",
            (base.wind_dir / d, base.wave_dir / d),
        ),
        Axes::CurrentWeather => (
            "current direction (towards) [deg]",
            "wind and wave direction (towards) [deg]",
            (base.current_dir / d, base.wind_dir / d),
        ),
    };
    Map {
        title: match axes {
            Axes::WindWave => format!(
                "Equilibrium at heading {heading_deg:.0}°: wind against wave direction (current towards {:.0}°)",
                base.current_dir / d
            ),
            Axes::CurrentWeather => format!(
                "Equilibrium at heading {heading_deg:.0}°: current against wind-and-wave direction"
            ),
        },
        x_label: xl.into(),
        y_label: yl.into(),
        xs: dirs.clone(),
        ys: dirs,
        cells,
        mark: Some((mark.0.rem_euclid(360.0), mark.1.rem_euclid(360.0), "A".into())),
        heading: heading_deg,
    }
}

impl Map {
    /// The shaded map for [`dp_plot::map`]: held within 80 % (light), held
    /// only above 80 % (middle), not held within full thrust (dark).
    pub fn plot(&self) -> dp_plot::Map {
        let class = |e: &Equilibrium| {
            if e.holds(PAPER_LIMIT) {
                0
            } else if e.balanced {
                1
            } else {
                2
            }
        };
        dp_plot::Map {
            title: self.title.clone(),
            x_label: self.x_label.clone(),
            y_label: self.y_label.clone(),
            xs: self.xs.clone(),
            ys: self.ys.clone(),
            cells: self
                .cells
                .iter()
                .map(|row| row.iter().map(class).collect())
                .collect(),
            classes: vec![
                (
                    (217, 240, 211),
                    "held within 80 % of effective thrust".into(),
                ),
                ((244, 211, 94), "held only above 80 %".into()),
                ((178, 24, 43), "not held within full thrust".into()),
            ],
            mark: self.mark.clone(),
            label_every: 30.0,
        }
    }

    /// The map as CSV: one row per cell.
    pub fn csv(&self) -> String {
        let mut t = dp_master::table::Table::new([
            "x_deg",
            "y_deg",
            "balanced",
            "holds_80",
            "most_loaded",
            "utilisation_props",
            "utilisation_bow",
            "utilisation_stern",
        ]);
        for (j, row) in self.cells.iter().enumerate() {
            for (i, e) in row.iter().enumerate() {
                t.row([
                    self.xs[i].to_string(),
                    self.ys[j].to_string(),
                    e.balanced.to_string(),
                    e.holds(PAPER_LIMIT).to_string(),
                    GROUPS[e.most_loaded().0].to_string(),
                    format!("{:.4}", e.utilisation[0]),
                    format!("{:.4}", e.utilisation[1]),
                    format!("{:.4}", e.utilisation[2]),
                ]);
            }
        }
        t.finish()
    }
}

/// The equilibrium with one load removed at a time, to tell which loads
/// set each group's share: (what was removed, the equilibrium). The first
/// row is the model as it is. Removed: the current's yaw-moment table (its
/// coefficients `cn` set to 0), the main propellers' side force in the
/// current, the stern tunnels' loss behind the propellers (stern–propeller
/// interaction), the tunnels' cross-flow loss, the mean wave drift, and
/// (through the plant's parameters) the wind and the current as a whole.
pub fn anatomy(m: &Models, psi: f64) -> Result<Vec<(&'static str, Equilibrium)>, String> {
    let p = &m.plant.params;
    let rebuilt = |v: dp_plant::data::Vessel, q: Params| -> Result<Equilibrium, String> {
        let plant = dp_plant::plant::Plant::new(v, q)?;
        let s = plant.init(m.plant_state.t);
        let drift = plant.mean_drift(&s, &plant.params, psi);
        Ok(solve_parts(
            &plant,
            &s,
            &m.controller,
            &plant.params,
            psi,
            drift,
        ))
    };
    let with_vessel = |f: &dyn Fn(&mut dp_plant::data::Vessel)| {
        let mut v = m.plant.vessel.clone();
        f(&mut v);
        rebuilt(v, p.clone())
    };
    let with_params = |f: &dyn Fn(&mut Params)| {
        let mut q = p.clone();
        f(&mut q);
        rebuilt(m.plant.vessel.clone(), q)
    };
    Ok(vec![
        ("as modelled", solve(m, p, psi)),
        (
            "without the current's yaw-moment table",
            with_vessel(&|v| v.current_loads.cn.iter_mut().for_each(|c| *c = 0.0))?,
        ),
        (
            "without the propellers' side force",
            with_vessel(&|v| {
                v.propulsion.prop_lateral_low_pitch = 0.0;
                v.propulsion.prop_lateral_high_pitch = 0.0;
            })?,
        ),
        (
            "without the stern-propeller interaction",
            with_vessel(&|v| v.propulsion.stern_prop_interaction = 0.0)?,
        ),
        (
            "without the tunnels' cross-flow loss",
            with_vessel(&|v| v.propulsion.tunnel_crossflow_loss = 0.0)?,
        ),
        (
            "without the mean wave drift",
            solve_with(m, p, psi, [0.0; 3]),
        ),
        ("without the wind", with_params(&|q| q.wind_speed = 0.0)?),
        (
            "without the current",
            with_params(&|q| q.current_speed = 0.0)?,
        ),
    ])
}

/// Equilibria of `p`'s weather over headings (deg).
pub fn over_headings(m: &Models, p: &Params, headings: &[f64]) -> Vec<(f64, Equilibrium)> {
    headings
        .iter()
        .map(|h| (*h, solve(m, p, h.to_radians())))
        .collect()
}

/// The least-loaded heading (smallest share of the most loaded group
/// among balanced equilibria) over `headings`.
pub fn least_loaded(eqs: &[(f64, Equilibrium)]) -> Option<(f64, &Equilibrium)> {
    eqs.iter()
        .filter(|(_, e)| e.balanced)
        .min_by(|a, b| a.1.most_loaded().1.total_cmp(&b.1.most_loaded().1))
        .map(|(h, e)| (*h, e))
}

/// Utilisation of each group against heading, as a line plot.
pub fn headings_plot(eqs: &[(f64, Equilibrium)], title: &str) -> dp_plot::Lines {
    use dp_plot::{Lines, Series};
    let mut series: Vec<Series> = (0..3)
        .map(|g| Series {
            label: GROUPS[g].into(),
            points: eqs
                .iter()
                .map(|(h, e)| {
                    (
                        *h,
                        if e.balanced {
                            100.0 * e.utilisation[g]
                        } else {
                            f64::NAN
                        },
                    )
                })
                .collect(),
            colour: g,
            dashed: false,
        })
        .collect();
    series.push(Series {
        label: "80 % (paper)".into(),
        points: vec![
            (eqs.first().map_or(0.0, |e| e.0), 80.0),
            (eqs.last().map_or(360.0, |e| e.0), 80.0),
        ],
        colour: 5,
        dashed: true,
    });
    Lines {
        title: title.into(),
        x_label: "heading [deg]".into(),
        y_label: "share of effective thrust [%] (gaps: not held)".into(),
        log_x: false,
        log_y: false,
        range: Some((
            eqs.first().map_or(0.0, |e| e.0),
            eqs.last().map_or(360.0, |e| e.0),
            0.0,
            105.0,
        )),
        equal: false,
        series,
        marks: vec![],
    }
}

/// The whole study into `out`: maps at the scenario's heading and at 0°,
/// the heading sweep, the least-loaded heading; returns the Markdown.
pub fn study(
    m: &Models,
    scenario: &std::path::Path,
    out: &std::path::Path,
    step: f64,
) -> Result<String, String> {
    use std::fmt::Write;
    check_step(step)?;
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let write = |name: &str, text: &str| {
        let p = out.join(name);
        std::fs::write(&p, text).map_err(|e| format!("{}: {e}", p.display()))
    };
    let p = &m.plant.params;
    let psi0 = p.init[2].to_degrees().rem_euclid(360.0);
    let mut md = format!(
        "# Equilibrium of the mean loads: {}\n\nWeather: wind {:.1} m/s towards {:.0}°, waves Hs {:.1} m towards {:.0}°, current {:.2} m/s towards {:.0}°. \
         The propulsors balance the mean wind, current (with its Munk moment) and wave-drift loads through the controller's allocation with heading priority, \
         with the plant's thrust losses and side forces (`Plant::force_at_rest`); the criterion is the paper's: every group within {:.0} % of its effective thrust.\n\n",
        scenario.display(),
        p.wind_speed,
        p.wind_dir.to_degrees(),
        p.hs,
        p.wave_dir.to_degrees(),
        p.current_speed,
        p.current_dir.to_degrees(),
        100.0 * PAPER_LIMIT
    );
    let here = solve(m, p, psi0.to_radians());
    let (g, u) = here.most_loaded();
    let _ = writeln!(
        md,
        "At the scenario's heading {psi0:.0}°: propellers {:.0} %, bow {:.0} %, stern {:.0} % of their effective thrust; the most loaded, the {}, at {:.0} %: {}.\n",
        100.0 * here.utilisation[0],
        100.0 * here.utilisation[1],
        100.0 * here.utilisation[2],
        GROUPS[g],
        100.0 * u,
        if here.holds(PAPER_LIMIT) {
            "equilibrium possible by the paper's criterion"
        } else if here.balanced {
            "balanced, but beyond the paper's 80 % line"
        } else {
            "no equilibrium within full thrust"
        }
    );
    let headings: Vec<f64> = (0..=180).map(|k| -180.0 + 2.0 * k as f64).collect();
    let eqs = over_headings(m, p, &headings);
    dp_plot::lines(
        &out.join("headings.svg"),
        &headings_plot(
            &eqs,
            "Share of effective thrust per group against heading (the scenario's weather)",
        ),
    )?;
    let mut csv = dp_master::table::Table::new([
        "heading_deg",
        "balanced",
        "utilisation_props",
        "utilisation_bow",
        "utilisation_stern",
    ]);
    for (h, e) in &eqs {
        csv.row([
            h.to_string(),
            e.balanced.to_string(),
            format!("{:.4}", e.utilisation[0]),
            format!("{:.4}", e.utilisation[1]),
            format!("{:.4}", e.utilisation[2]),
        ]);
    }
    write("headings.csv", &csv.finish())?;
    let held: Vec<f64> = eqs
        .iter()
        .filter(|(_, e)| e.holds(PAPER_LIMIT))
        .map(|(h, _)| *h)
        .collect();
    if let Some((h, e)) = least_loaded(&eqs) {
        let (g, u) = e.most_loaded();
        let _ = writeln!(
            md,
            "Least-loaded heading: {h:.0}° ({:.0}°), the most loaded group there the {} at {:.0} %. Headings held within 80 % ({} of {} in 2° steps): {}.\n",
            h.rem_euclid(360.0),
            GROUPS[g],
            100.0 * u,
            held.len(),
            eqs.len(),
            ranges(&held, 2.0)
        );
    }
    let _ = writeln!(md, "![utilisation against heading](headings.svg)\n");
    let _ = writeln!(md, "| map | heading [°] | held within 80 % | held above 80 % | not held | file |\n|---|---|---|---|---|---|");
    for heading in [psi0, 0.0] {
        for (axes, tag) in [
            (Axes::WindWave, "wind-wave"),
            (Axes::CurrentWeather, "current-weather"),
        ] {
            let mp = map(m, p, heading, axes, step);
            let name = format!("map-{tag}-heading{heading:03.0}");
            dp_plot::map(&out.join(format!("{name}.svg")), &mp.plot())?;
            write(&format!("{name}.csv"), &mp.csv())?;
            let all: Vec<&Equilibrium> = mp.cells.iter().flatten().collect();
            let ok = all.iter().filter(|e| e.holds(PAPER_LIMIT)).count();
            let bal = all.iter().filter(|e| e.balanced).count();
            let _ = writeln!(
                md,
                "| {} | {heading:.0} | {ok} | {} | {} | [{name}.svg]({name}.svg) |",
                mp.x_label.split(" (").next().unwrap_or("").to_string()
                    + " × "
                    + mp.y_label.split(" (").next().unwrap_or(""),
                bal - ok,
                all.len() - bal
            );
        }
    }
    write("equilibrium.md", &md)?;
    Ok(md)
}

/// Contiguous ranges of values spaced `step` apart, as text.
fn ranges(v: &[f64], step: f64) -> String {
    let mut out: Vec<String> = vec![];
    let mut i = 0;
    while i < v.len() {
        let mut j = i;
        while j + 1 < v.len() && (v[j + 1] - v[j] - step).abs() < 1e-9 {
            j += 1;
        }
        out.push(if i == j {
            format!("{:.0}°", v[i])
        } else {
            format!("{:.0}° to {:.0}°", v[i], v[j])
        });
        i = j + 1;
    }
    if out.is_empty() {
        "none".into()
    } else {
        out.join(", ")
    }
}
