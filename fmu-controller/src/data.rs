//! The controller's data set (resources/controller.toml).

use crate::filter::{ZFilter, C};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;

/// A filter as the data file gives it.
#[derive(Clone, Debug, Deserialize)]
pub struct FilterSpec {
    /// K_f: the filter's gain (paper section 2.3).
    pub gain: f64,
    /// Zeros z_k.
    pub zeros: Vec<C>,
    /// Poles p_k.
    pub poles: Vec<C>,
}

/// Wind coefficients (the controller's own "wind tunnel data").
#[derive(Clone, Debug, Deserialize)]
pub struct WindLoads {
    /// Air density.
    pub rho_air: f64,
    /// Frontal area, m².
    pub frontal_area: f64,
    /// Lateral area, m².
    pub lateral_area: f64,
    /// Length, m.
    pub length: f64,
    /// Angle the wind comes from off the bow, deg, 0..180.
    pub gamma_deg: Vec<f64>,
    /// Surge force coefficient C_X at each angle (force = ½ρ_a V² A_T C_X).
    pub cx: Vec<f64>,
    /// Sway force coefficient C_Y at each angle (on A_L).
    pub cy: Vec<f64>,
    /// Yaw moment coefficient C_N at each angle (on A_L·L).
    pub cn: Vec<f64>,
}

impl WindLoads {
    /// Wind force and moment (X, Y, N) from these coefficient tables, for a
    /// relative wind of speed `v` travelling at `dir` off the bow (the
    /// feed-forward's load estimate; both controllers use it).
    pub fn estimate(&self, v: f64, dir: f64) -> [f64; 3] {
        // Ship velocity relative to the air is −v(cos dir, sin dir);
        // Fossen's angle γ = −atan2(v_rw, u_rw).
        let gamma = -((-v * dir.sin()).atan2(-v * dir.cos())).to_degrees();
        let s = gamma.signum();
        let g = gamma.abs();
        let q = 0.5 * self.rho_air * v * v;
        [
            q * self.frontal_area * interp(&self.gamma_deg, &self.cx, g),
            q * self.lateral_area * s * interp(&self.gamma_deg, &self.cy, g),
            q * self.lateral_area * self.length * s * interp(&self.gamma_deg, &self.cn, g),
        ]
    }
}

/// Thrust–pitch relation.
#[derive(Clone, Debug, Deserialize)]
pub struct ThrustPitch {
    /// Pitch ratio grid (fraction of pd_max).
    pub pd: Vec<f64>,
    /// Thrust fraction.
    pub thrust_fraction: Vec<f64>,
}

/// Group of a unit.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Group {
    /// Main propeller.
    Main,
    /// Bow tunnel.
    Bow,
    /// Stern tunnel.
    Stern,
}

/// A propulsor as the controller knows it.
#[derive(Clone, Debug, Deserialize)]
pub struct Unit {
    /// Unit name as the plant names it (prop_1, bow_2, ...): shared, so
    /// that copying a unit (the allocation's loss-reduced units, made each
    /// sample) copies no text.
    pub name: std::sync::Arc<str>,
    /// The allocation group it belongs to (propellers, bow or stern tunnels).
    pub group: Group,
    /// Position x, m.
    pub x: f64,
    /// Position y, m.
    pub y: f64,
    /// Rated thrust, N.
    pub max_thrust: f64,
    /// Reverse/forward thrust.
    pub reverse_ratio: f64,
    /// Largest pitch ratio.
    pub pd_max: f64,
}

/// The data set.
#[derive(Clone, Debug, Deserialize)]
pub struct ControllerData {
    /// Filters: position, heading, wind.
    pub filters: BTreeMap<String, FilterSpec>,
    /// Wind coefficients.
    pub wind_loads: WindLoads,
    /// Thrust–pitch relation.
    pub thrust_pitch: ThrustPitch,
    /// Units in the order prop_1, prop_2, bow_1..3, stern_1..2.
    pub unit: Vec<Unit>,
}

// `UNIT_NAMES` and `UNITS`: the units of the packaged data set; the
// interface (the FMU's variables, fixed in its model description) has one
// availability, command and requested thrust per name (build.rs).
include!(concat!(env!("OUT_DIR"), "/units.rs"));

impl ControllerData {
    /// Read and check.
    pub fn load(path: &Path) -> Result<ControllerData, String> {
        let f = path.display().to_string();
        let text = fmi2_export::read_data_file(path, "controller data")?;
        let d: ControllerData = toml::from_str(&text).map_err(|e| format!("{f}: {e}"))?;
        check_common(&f, &d.unit, &UNIT_NAMES, &d.thrust_pitch, &d.wind_loads)?;
        for name in ["position", "heading", "wind"] {
            let s = d
                .filters
                .get(name)
                .ok_or_else(|| format!("{f}: [filters.{name}] is missing"))?;
            ZFilter::new(s.gain, &s.zeros, &s.poles)
                .map_err(|e| format!("{f}: [filters.{name}]: {e}"))?;
        }
        Ok(d)
    }

    /// A filter by name.
    pub fn filter(&self, name: &str) -> ZFilter {
        let s = &self.filters[name];
        ZFilter::new(s.gain, &s.zeros, &s.poles).expect("checked at load")
    }
}

/// The checks of the parts both controllers' data sets share: the units
/// (the names `names` in order, the group each name gives, positive
/// ratings) and the thrust–pitch and wind tables (file `f` in messages).
pub fn check_common(
    f: &str,
    units: &[Unit],
    names_want: &[&str],
    tp: &ThrustPitch,
    w: &WindLoads,
) -> Result<(), String> {
    let names: Vec<&str> = units.iter().map(|u| &*u.name).collect();
    if names != names_want {
        return Err(format!(
                "{f}: [[unit]] names are {names:?}; expected {names_want:?} in that order (the units this FMU was built with: its model description has their variables)"
            ));
    }
    for u in units {
        // The group a unit's name gives it, as the plant's data set
        // names its propulsors (prop_*, bow_*, stern_*).
        let want = match u.name.split('_').next() {
            Some("prop") => Group::Main,
            Some("bow") => Group::Bow,
            _ => Group::Stern,
        };
        let positive = |x: f64| x > 0.0 && x.is_finite();
        if u.group != want
            || !positive(u.max_thrust)
            || !positive(u.pd_max)
            || !positive(u.reverse_ratio)
        {
            return Err(format!("{f}: unit {}: group must be {want:?} and max_thrust, pd_max, reverse_ratio positive", u.name));
        }
    }
    if tp.pd.len() != tp.thrust_fraction.len()
        || tp.pd.len() < 2
        || tp.thrust_fraction.windows(2).any(|w| w[1] <= w[0])
    {
        return Err(format!("{f}: thrust_pitch: pd and thrust_fraction must have the same length and thrust_fraction must increase strictly (it is inverted)"));
    }
    if [w.cx.len(), w.cy.len(), w.cn.len()]
        .iter()
        .any(|n| *n != w.gamma_deg.len())
    {
        return Err(format!(
            "{f}: wind_loads: cx, cy, cn must have as many values as gamma_deg ({})",
            w.gamma_deg.len()
        ));
    }
    Ok(())
}

pub use dp_math::interp;
