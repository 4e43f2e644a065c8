//! The plant and the controller of a scenario, in-process: the model
//! crates' own Rust code with the scenario's values, for the studies that
//! are not time-domain runs (loop analysis, equilibrium, capability). The
//! values go through the same variable tables and the same `params`
//! functions as in the FMUs, and the data sets are the packaged FMUs'
//! resources, so a study and a run of the FMUs see the same model; the
//! packaged FMUs must be this build's (same GUID), or the study refuses.

use dp_master::scenario::{Scenario, ValueSpec};
use dp_master::slave::Value;
use fmi2_export::Values;
use std::path::Path;

/// The scenario's plant and controller, built in-process.
pub struct Models {
    /// The plant with the scenario's parameters.
    pub plant: dp_plant::plant::Plant,
    /// Its initial state (the warm start's pitch, the ship at rest).
    pub plant_state: dp_plant::plant::State,
    /// The controller with its data set.
    pub controller: dp_controller::controller::Controller,
    /// The controller's parameters from the scenario.
    pub controller_params: dp_controller::controller::Params,
    /// Its state at the start: the warm start's integral terms, as the
    /// controller FMU sets them at instantiation.
    pub controller_state: dp_controller::controller::State,
    /// The position and heading reference the scenario sets (north, east,
    /// heading: the controller's `ref.*` inputs).
    pub reference: [f64; 3],
}

fn values_of(r: &dp_master::scenario::Resolved, inst: usize, vars: &[fmi2_export::Var]) -> Values {
    let mut v = Values::from_table(vars);
    for (i, info, val) in &r.start_values {
        if *i != inst {
            continue;
        }
        let k = info.vr as usize;
        match val {
            Value::Real(x) => v.num[k] = *x,
            Value::Integer(x) => v.num[k] = *x as f64,
            Value::Boolean(b) => v.num[k] = if *b { 1.0 } else { 0.0 },
            Value::String(s) => v.strings[k] = s.clone(),
        }
    }
    v
}

/// Build the models of `scenario` (instances `plant` and `controller`)
/// with `overrides` applied.
pub fn from_scenario(
    scenario: &Path,
    overrides: &[(String, ValueSpec)],
    plant: &str,
    controller: &str,
) -> Result<Models, String> {
    let f = scenario.display();
    let sc = Scenario::load(scenario)?;
    let fmus = dp_master::scenario::load_fmus(&sc)?;
    let r = dp_master::scenario::resolve(&sc, overrides, &fmus)?;
    let index = |name: &str| {
        r.names
            .iter()
            .position(|n| n == name)
            .ok_or_else(|| format!("{f}: no instance {name:?}"))
    };
    let (pi, ci) = (index(plant)?, index(controller)?);
    for (i, want, what) in [
        (pi, dp_plant::fmu::model_info().guid(), "dp_plant"),
        (ci, dp_controller::fmu::model_info().guid(), "dp_controller"),
    ] {
        let got = &fmus[i].md.guid;
        if *got != want {
            return Err(format!(
                "{f}: instance {:?} is {} with GUID {got}, but this study was built with {what} {want}: package the FMUs of this build (`cargo xtask package`) or rebuild the study",
                r.names[i],
                fmus[i].source.display()
            ));
        }
    }
    let resources = |i: usize| fmus[i].dir.join("resources");
    // The plant.
    let pv = values_of(&r, pi, dp_plant::fmu::VARS);
    let pp = dp_plant::fmu::params(&pv).map_err(|e| format!("{f}: {plant}: {e}"))?;
    let vessel_file = resources(pi).join(pv.get_str(dp_plant::fmu::V::VesselData));
    let vessel = dp_plant::data::Vessel::load(&vessel_file)
        .map_err(|e| format!("{}: {e}", vessel_file.display()))?;
    let p = dp_plant::plant::Plant::new(vessel, pp).map_err(|e| format!("{f}: {plant}: {e}"))?;
    let plant_state = p.init(sc.system.start);
    // The controller.
    let cv = values_of(&r, ci, dp_controller::fmu::VARS);
    let cp = dp_controller::fmu::params(&cv);
    let data_file = resources(ci).join(cv.get_str(dp_controller::fmu::V::Data));
    let data = dp_controller::data::ControllerData::load(&data_file)
        .map_err(|e| format!("{}: {e}", data_file.display()))?;
    Ok(Models {
        plant: p,
        plant_state,
        controller: dp_controller::controller::Controller::new(data),
        controller_params: cp,
        controller_state: dp_controller::fmu::start_state(&cv),
        reference: dp_controller::fmu::inputs(&cv).reference,
    })
}
