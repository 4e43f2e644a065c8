//! The vessel data set: read from a TOML file in the FMU's resources, checked,
//! with every failure naming the file, the field, the value and what was
//! expected.

use serde::Deserialize;
use std::path::Path;

/// Rigid-body data.
#[derive(Clone, Debug, Deserialize)]
pub struct Ship {
    /// Mass, kg.
    pub mass: f64,
    /// Length, m.
    pub length: f64,
    /// Beam, m.
    pub beam: f64,
    /// Draft, m.
    pub draft: f64,
    /// Yaw moment of inertia about the CoG, kg m².
    pub iz: f64,
    /// Water density, kg/m³.
    pub rho_water: f64,
    /// Air density, kg/m³.
    pub rho_air: f64,
    /// Gravity, m/s².
    pub g: f64,
}

/// Positive added masses.
#[derive(Clone, Debug, Deserialize)]
pub struct AddedMass {
    /// −X_u̇.
    pub a11: f64,
    /// −Y_v̇.
    pub a22: f64,
    /// −Y_ṙ.
    pub a26: f64,
    /// −N_v̇.
    pub a62: f64,
    /// −N_ṙ.
    pub a66: f64,
}

/// Linear damping.
#[derive(Clone, Debug, Deserialize)]
pub struct Damping {
    /// 3×3 matrix on (u_r, v_r, r).
    pub linear: [[f64; 3]; 3],
    /// Relative speed at which the linear term has half its weight, m/s.
    pub fade_speed: f64,
}

/// Current load coefficients against drift angle.
#[derive(Clone, Debug, Deserialize)]
pub struct CurrentLoads {
    /// Drift angle grid, deg, 0..180.
    pub beta_deg: Vec<f64>,
    /// Surge coefficient.
    pub cx: Vec<f64>,
    /// Sway coefficient.
    pub cy: Vec<f64>,
    /// Yaw coefficient.
    pub cn: Vec<f64>,
    /// 2-D cross-flow drag coefficient for the yaw-rate part.
    pub cross_flow_cd: f64,
    /// Number of strips in the cross-flow integral.
    pub strips: usize,
}

/// Wind load coefficients against relative wind angle.
#[derive(Clone, Debug, Deserialize)]
pub struct WindLoads {
    /// Frontal projected area, m².
    pub frontal_area: f64,
    /// Lateral projected area, m².
    pub lateral_area: f64,
    /// Reference length, m.
    pub length: f64,
    /// Angle grid, deg, 0..180 (angle the wind comes from, off the bow).
    pub gamma_deg: Vec<f64>,
    /// Surge coefficient on A_F.
    pub cx: Vec<f64>,
    /// Sway coefficient on A_L.
    pub cy: Vec<f64>,
    /// Yaw coefficient on A_L L.
    pub cn: Vec<f64>,
}

/// Motion RAOs against frequency and relative wave direction.
#[derive(Clone, Debug, Deserialize)]
pub struct MotionRao {
    /// Frequencies, rad/s.
    pub omega: Vec<f64>,
    /// Relative directions, deg, 0..180.
    pub mu_deg: Vec<f64>,
    /// Surge amplitude, m/m.
    pub surge_amp: Vec<Vec<f64>>,
    /// Surge phase, deg.
    pub surge_phase_deg: Vec<Vec<f64>>,
    /// Sway amplitude, m/m.
    pub sway_amp: Vec<Vec<f64>>,
    /// Sway phase, deg.
    pub sway_phase_deg: Vec<Vec<f64>>,
    /// Yaw amplitude, rad/m.
    pub yaw_amp: Vec<Vec<f64>>,
    /// Yaw phase, deg.
    pub yaw_phase_deg: Vec<Vec<f64>>,
}

/// Mean drift coefficients.
#[derive(Clone, Debug, Deserialize)]
pub struct Drift {
    /// Frequencies, rad/s.
    pub omega: Vec<f64>,
    /// Relative directions, deg.
    pub mu_deg: Vec<f64>,
    /// Surge, N/m².
    pub surge: Vec<Vec<f64>>,
    /// Sway, N/m².
    pub sway: Vec<Vec<f64>>,
    /// Yaw, N m/m².
    pub yaw: Vec<Vec<f64>>,
}

/// Kind of propulsor.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Kind {
    /// Main controllable-pitch propeller (thrust along x).
    Main,
    /// Tunnel thruster (thrust along y).
    Tunnel,
}

/// One propulsor.
#[derive(Clone, Debug, Deserialize)]
pub struct Propulsor {
    /// Name: prop_1, prop_2, bow_1..3, stern_1..2.
    pub name: String,
    /// Main propeller (thrust along x) or tunnel thruster (along y).
    pub kind: Kind,
    /// Position from the CoG, m (x forward).
    pub x: f64,
    /// Position from the CoG, m (y starboard).
    pub y: f64,
    /// Rated thrust at full forward pitch in still water, N.
    pub max_thrust: f64,
    /// Reverse thrust / forward thrust.
    pub reverse_ratio: f64,
    /// Diameter, m.
    pub diameter: f64,
    /// Nominal rpm.
    pub rpm: f64,
    /// Shaft power at full pitch, W.
    pub max_power: f64,
    /// Largest pitch ratio.
    pub pd_max: f64,
    /// Servo natural frequency, rad/s.
    pub servo_wn: f64,
    /// Servo damping ratio.
    pub servo_zeta: f64,
    /// Pitch rate limit, (P/D)/s.
    pub rate_limit: f64,
    /// Dead zone of the on-off control (tunnels), P/D.
    pub dead_zone: f64,
}

/// Thrust–pitch relation and interaction coefficients.
#[derive(Clone, Debug, Deserialize)]
pub struct Propulsion {
    /// Pitch ratio grid.
    pub pd: Vec<f64>,
    /// Thrust fraction at each pitch ratio.
    pub thrust_fraction: Vec<f64>,
    /// Power at zero pitch, fraction of max.
    pub zero_pitch_power: f64,
    /// Exponent of the power law.
    pub power_exponent: f64,
    /// Flow speed at which the current coefficients apply, m/s.
    pub current_ref_speed: f64,
    /// Main propeller thrust loss per reference speed of axial inflow.
    pub prop_axial_loss: f64,
    /// Lateral/longitudinal force ratio of a main propeller at low pitch, in reference beam flow.
    pub prop_lateral_low_pitch: f64,
    /// Same at full pitch.
    pub prop_lateral_high_pitch: f64,
    /// Tunnel thrust loss in reference flow.
    pub tunnel_crossflow_loss: f64,
    /// Bow tunnel longitudinal force per thrust in reference axial flow.
    pub bow_longitudinal: f64,
    /// Stern tunnel longitudinal force per thrust in reference axial flow.
    pub stern_longitudinal: f64,
    /// Stern tunnel lateral force reduction at full propeller thrust.
    pub stern_prop_interaction: f64,
    /// Propeller thrust reduction at full stern tunnel thrust.
    pub prop_stern_interaction: f64,
}

/// A complete vessel data set.
#[derive(Clone, Debug, Deserialize)]
pub struct Vessel {
    /// The data set's name, logged when it is read ("Pelican (IHC Gusto, 1972), drilling vessel").
    pub name: String,
    /// Rigid body.
    pub ship: Ship,
    /// Added mass.
    pub added_mass: AddedMass,
    /// Linear damping.
    pub damping: Damping,
    /// Current loads.
    pub current_loads: CurrentLoads,
    /// Wind loads.
    pub wind_loads: WindLoads,
    /// Motion RAOs.
    pub motion_rao: MotionRao,
    /// Drift coefficients.
    pub drift: Drift,
    /// Propulsors, in the order prop_1, prop_2, bow_1..3, stern_1..2.
    pub propulsor: Vec<Propulsor>,
    /// Propulsion coefficients.
    pub propulsion: Propulsion,
}

// `UNIT_NAMES` and `UNITS`: the propulsors of the packaged data set, whose
// FMI variables the model description has (build.rs).
include!(concat!(env!("OUT_DIR"), "/units.rs"));

fn check_grid(file: &str, name: &str, g: &[f64], lo: f64, hi: f64) -> Result<(), String> {
    if g.len() < 2 {
        return Err(format!(
            "{file}: {name} has {} points; at least 2 are needed",
            g.len()
        ));
    }
    for w in g.windows(2) {
        if w[1] <= w[0] {
            return Err(format!(
                "{file}: {name} must increase strictly; {} is followed by {}",
                w[0], w[1]
            ));
        }
    }
    if g[0] < lo || g[g.len() - 1] > hi {
        return Err(format!(
            "{file}: {name} spans {}..{}; expected within {lo}..{hi}",
            g[0],
            g[g.len() - 1]
        ));
    }
    Ok(())
}

fn check_len(file: &str, name: &str, v: &[f64], n: usize) -> Result<(), String> {
    if v.len() != n {
        return Err(format!(
            "{file}: {name} has {} values; the grid has {n}",
            v.len()
        ));
    }
    if let Some(x) = v.iter().find(|x| !x.is_finite()) {
        return Err(format!(
            "{file}: {name} contains {x}; expected finite numbers"
        ));
    }
    Ok(())
}

fn check_table(
    file: &str,
    name: &str,
    t: &[Vec<f64>],
    rows: usize,
    cols: usize,
) -> Result<(), String> {
    if t.len() != rows {
        return Err(format!(
            "{file}: {name} has {} rows; the omega grid has {rows}",
            t.len()
        ));
    }
    for (i, r) in t.iter().enumerate() {
        check_len(file, &format!("{name} row {}", i + 1), r, cols)?;
    }
    Ok(())
}

fn positive(file: &str, name: &str, x: f64) -> Result<(), String> {
    if !(x > 0.0 && x.is_finite()) {
        return Err(format!("{file}: {name} = {x}; expected a positive number"));
    }
    Ok(())
}

impl Vessel {
    /// The propulsors' names, in the data set's order.
    pub fn unit_names(&self) -> Vec<String> {
        self.propulsor.iter().map(|u| u.name.clone()).collect()
    }

    /// Read and check a data set.
    pub fn load(path: &Path) -> Result<Vessel, String> {
        let file = path.display().to_string();
        let text = fmi2_export::read_data_file(path, "vessel data set")?;
        Vessel::parse(&text, &file)
    }

    /// Parse and check TOML text (`file` names it in messages).
    pub fn parse(text: &str, file: &str) -> Result<Vessel, String> {
        let v: Vessel = toml::from_str(text).map_err(|e| format!("{file}: {e}"))?;
        v.check(file)?;
        Ok(v)
    }

    /// Every rule the data set must meet, one after the other.
    /// Reads better whole: a flat list of checks, each a few lines naming the
    /// key, the value and what is expected, that a reader scans for the
    /// rule of a key.
    fn check(&self, f: &str) -> Result<(), String> {
        let s = &self.ship;
        for (n, x) in [
            ("ship.mass", s.mass),
            ("ship.length", s.length),
            ("ship.beam", s.beam),
            ("ship.draft", s.draft),
            ("ship.iz", s.iz),
            ("ship.rho_water", s.rho_water),
            ("ship.rho_air", s.rho_air),
            ("ship.g", s.g),
        ] {
            positive(f, n, x)?;
        }
        let a = &self.added_mass;
        for (n, x) in [
            ("added_mass.a11", a.a11),
            ("added_mass.a22", a.a22),
            ("added_mass.a66", a.a66),
        ] {
            if !(x >= 0.0 && x.is_finite()) {
                return Err(format!("{f}: {n} = {x}; expected a non-negative number"));
            }
        }
        if !(a.a26.is_finite() && a.a62.is_finite())
            || (a.a26 - a.a62).abs() > 1e-9 * a.a26.abs().max(a.a62.abs())
        {
            return Err(format!(
                "{f}: added_mass.a26 = {} and a62 = {} must be equal: the zero-speed added-mass matrix of an ideal fluid is symmetric (Newman 1977; Fossen 2011, 6.3.1)",
                a.a26, a.a62
            ));
        }
        positive(f, "damping.fade_speed", self.damping.fade_speed)?;
        let c = &self.current_loads;
        check_grid(f, "current_loads.beta_deg", &c.beta_deg, 0.0, 180.0)?;
        for (n, v) in [("cx", &c.cx), ("cy", &c.cy), ("cn", &c.cn)] {
            check_len(f, &format!("current_loads.{n}"), v, c.beta_deg.len())?;
        }
        if c.strips == 0 {
            return Err(format!(
                "{f}: current_loads.strips = 0; expected at least 1"
            ));
        }
        let w = &self.wind_loads;
        positive(f, "wind_loads.frontal_area", w.frontal_area)?;
        positive(f, "wind_loads.lateral_area", w.lateral_area)?;
        check_grid(f, "wind_loads.gamma_deg", &w.gamma_deg, 0.0, 180.0)?;
        for (n, v) in [("cx", &w.cx), ("cy", &w.cy), ("cn", &w.cn)] {
            check_len(f, &format!("wind_loads.{n}"), v, w.gamma_deg.len())?;
        }
        let r = &self.motion_rao;
        check_grid(f, "motion_rao.omega", &r.omega, 0.0, 100.0)?;
        check_grid(f, "motion_rao.mu_deg", &r.mu_deg, 0.0, 180.0)?;
        for (n, t) in [
            ("surge_amp", &r.surge_amp),
            ("surge_phase_deg", &r.surge_phase_deg),
            ("sway_amp", &r.sway_amp),
            ("sway_phase_deg", &r.sway_phase_deg),
            ("yaw_amp", &r.yaw_amp),
            ("yaw_phase_deg", &r.yaw_phase_deg),
        ] {
            check_table(
                f,
                &format!("motion_rao.{n}"),
                t,
                r.omega.len(),
                r.mu_deg.len(),
            )?;
        }
        let d = &self.drift;
        check_grid(f, "drift.omega", &d.omega, 0.0, 100.0)?;
        check_grid(f, "drift.mu_deg", &d.mu_deg, 0.0, 180.0)?;
        for (n, t) in [("surge", &d.surge), ("sway", &d.sway), ("yaw", &d.yaw)] {
            check_table(f, &format!("drift.{n}"), t, d.omega.len(), d.mu_deg.len())?;
        }
        let names: Vec<&str> = self.propulsor.iter().map(|p| p.name.as_str()).collect();
        if names != UNIT_NAMES {
            return Err(format!("{f}: [[propulsor]] names are {names:?}; expected exactly {UNIT_NAMES:?} in that order (the units this FMU was built with: its model description has their variables)"));
        }
        // The layout the interface and the interaction terms assume: main
        // propellers, tunnels forward of the CoG (bow) and aft of it (stern).
        for p in &self.propulsor {
            let ok = match p.name.split('_').next() {
                Some("prop") => p.kind == Kind::Main,
                Some("bow") => p.kind == Kind::Tunnel && p.x > 0.0,
                Some("stern") => p.kind == Kind::Tunnel && p.x < 0.0,
                _ => false,
            };
            if !ok {
                return Err(format!(
                    "{f}: propulsor {}: kind {:?} at x = {} m; expected prop_* to be main propellers, bow_* tunnels forward of the CoG (x > 0) and stern_* tunnels aft of it (x < 0)",
                    p.name, p.kind, p.x
                ));
            }
        }
        for p in &self.propulsor {
            let pre = format!("propulsor {}", p.name);
            for (n, x) in [
                ("max_thrust", p.max_thrust),
                ("max_power", p.max_power),
                ("pd_max", p.pd_max),
                ("servo_wn", p.servo_wn),
                ("servo_zeta", p.servo_zeta),
                ("rate_limit", p.rate_limit),
                ("diameter", p.diameter),
                ("rpm", p.rpm),
            ] {
                positive(f, &format!("{pre}: {n}"), x)?;
            }
            let want = if p.name.starts_with("prop") {
                Kind::Main
            } else {
                Kind::Tunnel
            };
            if p.kind != want {
                return Err(format!(
                    "{f}: {pre}: kind = {:?}; expected {want:?}",
                    p.kind
                ));
            }
            if !(0.0..=1.5).contains(&p.reverse_ratio) || !(0.0..p.pd_max).contains(&p.dead_zone) {
                return Err(format!(
                    "{f}: {pre}: reverse_ratio {} must be in 0..1.5 and dead_zone {} in 0..pd_max",
                    p.reverse_ratio, p.dead_zone
                ));
            }
        }
        let pr = &self.propulsion;
        check_grid(f, "propulsion.pd", &pr.pd, 0.0, 10.0)?;
        check_len(
            f,
            "propulsion.thrust_fraction",
            &pr.thrust_fraction,
            pr.pd.len(),
        )?;
        positive(f, "propulsion.current_ref_speed", pr.current_ref_speed)?;
        Ok(())
    }
}

pub use dp_math::interp;

/// Column `j` of a row-major table, as a vector over rows.
pub fn column(t: &[Vec<f64>], j: usize) -> Vec<f64> {
    t.iter().map(|r| r[j]).collect()
}
