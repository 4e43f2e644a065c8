//! The data set of dp_controller_modern (resources/controller_modern.toml):
//! the low-frequency model (masses, model damping) and the vessel data the
//! controller shares with dp_controller (wind filter, wind table,
//! thrust–pitch relation, units), read with dp_controller's own types.

use dp_controller::data::{FilterSpec, ThrustPitch, Unit, WindLoads};
use dp_controller::filter::ZFilter;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;

/// The observer's and the gains' low-frequency model, per axis (surge,
/// sway, yaw).
#[derive(Clone, Debug, Deserialize)]
pub struct LfModel {
    /// Mass with added mass (kg, kg, kg·m²): m + a11, m + a22, I_z + a66.
    pub mass: [f64; 3],
    /// Model damping (N·s/m, N·s/m, N·m·s/rad).
    pub damping: [f64; 3],
}

/// Allocation data that is not a parameter.
#[derive(Clone, Debug, Deserialize)]
pub struct AllocData {
    /// Scale of the residuals (N, N, N·m): the slack variables are s / scale.
    pub scale: [f64; 3],
}

/// The data set.
#[derive(Clone, Debug, Deserialize)]
pub struct ModernData {
    /// Low-frequency model.
    pub model: LfModel,
    /// Allocation scaling.
    pub allocation: AllocData,
    /// Filters: the wind filter.
    pub filters: BTreeMap<String, FilterSpec>,
    /// Wind coefficients (the feed-forward's load estimate).
    pub wind_loads: WindLoads,
    /// Thrust–pitch relation.
    pub thrust_pitch: ThrustPitch,
    /// Units in the order prop_1, prop_2, bow_1..3, stern_1..2.
    pub unit: Vec<Unit>,
}

// `UNIT_NAMES` and `UNITS` of the packaged data set (build.rs).
include!(concat!(env!("OUT_DIR"), "/units.rs"));

impl ModernData {
    /// Read and check: every number the controller divides by or takes a
    /// root of is checked here, with the file and key in the message.
    pub fn load(path: &Path) -> Result<ModernData, String> {
        let f = path.display().to_string();
        let text = fmi2_export::read_data_file(path, "controller data")?;
        let d: ModernData = toml::from_str(&text).map_err(|e| format!("{f}: {e}"))?;
        dp_controller::data::check_common(
            &f,
            &d.unit,
            &UNIT_NAMES,
            &d.thrust_pitch,
            &d.wind_loads,
        )?;
        for (key, vals) in [
            ("model.mass", d.model.mass),
            ("allocation.scale", d.allocation.scale),
        ] {
            if let Some(x) = vals.iter().find(|x| !(**x > 0.0 && x.is_finite())) {
                return Err(format!(
                    "{f}: {key} = {vals:?} holds {x}; expected positive finite numbers"
                ));
            }
        }
        if let Some(x) = d
            .model
            .damping
            .iter()
            .find(|x| !(**x >= 0.0 && x.is_finite()))
        {
            return Err(format!(
                "{f}: model.damping holds {x}; expected non-negative finite numbers"
            ));
        }
        let s = d
            .filters
            .get("wind")
            .ok_or_else(|| format!("{f}: [filters.wind] is missing"))?;
        ZFilter::new(s.gain, &s.zeros, &s.poles)
            .map_err(|e| format!("{f}: [filters.wind]: {e}"))?;
        Ok(d)
    }

    /// The wind filter.
    pub fn wind_filter(&self) -> ZFilter {
        let s = &self.filters["wind"];
        ZFilter::new(s.gain, &s.zeros, &s.poles).expect("checked at load")
    }
}
