//! The plant and the controller of a scenario, in-process: the model
//! crates' own Rust code with the scenario's values, for the studies that
//! are not time-domain runs (loop analysis, equilibrium, capability). The
//! values go through the same variable tables and the same `params`
//! functions as in the FMUs, and the data sets are the packaged FMUs'
//! resources, so a study and a run of the FMUs see the same model; the
//! packaged FMUs must be this build's (same GUID), or the study refuses.
//!
//! The controller is either FMU: the paper's `dp_controller` or
//! `dp_controller_modern`. What every controller has (its allocation, its
//! wind estimate, its loss allowances) is [`ControllerModel`]'s; the
//! studies of the paper's PID and filters (loop analysis, tuning) take the
//! paper's through [`Models::paper`], which says so for the other.

use dp_master::scenario::{Scenario, ValueSpec};
use dp_master::slave::Value;
use fmi2_export::Values;
use std::path::Path;

/// The paper's controller in-process.
pub struct Paper {
    /// The controller with its data set.
    pub controller: dp_controller::controller::Controller,
    /// The controller's parameters from the scenario.
    pub params: dp_controller::controller::Params,
    /// Its state at the start: the warm start's integral terms, as the
    /// controller FMU sets them at instantiation.
    pub state: dp_controller::controller::State,
}

/// The modern controller in-process.
pub struct Modern {
    /// The controller with its data set.
    pub controller: dp_controller_modern::controller::Controller,
    /// The controller's parameters from the scenario.
    pub params: dp_controller_modern::controller::Params,
}

/// The scenario's controller: either FMU's model.
pub enum ControllerModel {
    /// dp_controller.
    Paper(Box<Paper>),
    /// dp_controller_modern (both boxed: a model is built once per study).
    Modern(Box<Modern>),
}

/// A demand allocated by a controller's own allocation.
pub struct Allocated {
    /// Thrust per unit, N.
    pub thrust: [f64; dp_plant::plant::UNITS],
    /// Pitch per unit (the controller's inverse thrust–pitch relation).
    pub pitch: [f64; dp_plant::plant::UNITS],
    /// A group at its limit: propellers, bow, stern.
    pub saturated: [bool; 3],
}

impl ControllerModel {
    /// The FMU's model identifier.
    pub fn name(&self) -> &'static str {
        match self {
            ControllerModel::Paper(_) => "dp_controller",
            ControllerModel::Modern(_) => "dp_controller_modern",
        }
    }

    /// The controller's wind table (its feed-forward's load estimate).
    pub fn wind_loads(&self) -> &dp_controller::data::WindLoads {
        match self {
            ControllerModel::Paper(p) => &p.controller.data().wind_loads,
            ControllerModel::Modern(m) => &m.controller.data.wind_loads,
        }
    }

    /// The wind feed-forward (X, Y, N) for a relative wind of speed `v`
    /// travelling at `dir` off the bow: gain × the wind table's estimate,
    /// zero with the feed-forward off.
    pub fn feed_forward(&self, v: f64, dir: f64) -> [f64; 3] {
        let (on, gain) = match self {
            ControllerModel::Paper(p) => (p.params.ff_on, p.params.ff_gain),
            ControllerModel::Modern(m) => (m.params.ff_on, m.params.ff_gain),
        };
        if on {
            self.wind_loads().estimate(v, dir).map(|f| gain * f)
        } else {
            [0.0; 3]
        }
    }

    /// The thrust-loss allowances per group (propellers, bow, stern).
    pub fn thrust_loss(&self) -> [f64; 3] {
        match self {
            ControllerModel::Paper(p) => p.params.thrust_loss,
            ControllerModel::Modern(m) => m.params.thrust_loss,
        }
    }

    /// The units as the controller knows them (nominal thrust).
    pub fn units(&self) -> &[dp_controller::data::Unit] {
        match self {
            ControllerModel::Paper(p) => &p.controller.data().unit,
            ControllerModel::Modern(m) => &m.controller.data.unit,
        }
    }

    /// `demand` allocated to the nominal units available in `avail` by the
    /// controller's own rule: the paper's with heading priority, or the
    /// modern controller's QP (no rate limit, nothing before).
    pub fn allocate(&self, avail: &[bool; dp_plant::plant::UNITS], demand: [f64; 3]) -> Allocated {
        let (units, tp) = match self {
            ControllerModel::Paper(p) => {
                (&p.controller.data().unit, &p.controller.data().thrust_pitch)
            }
            ControllerModel::Modern(m) => {
                (&m.controller.data.unit, &m.controller.data.thrust_pitch)
            }
        };
        let (thrust, saturated) = match self {
            ControllerModel::Paper(_) => {
                let a = dp_controller::alloc::allocate(units, avail, demand, true);
                (a.thrust, a.saturated)
            }
            ControllerModel::Modern(m) => {
                let mut p = m.params.clone();
                p.avail = *avail;
                p.hp_on = true;
                let nominal: [dp_controller::data::Unit; dp_plant::plant::UNITS] =
                    std::array::from_fn(|i| units[i].clone());
                let prob = m.controller.problem(
                    &p,
                    &nominal,
                    demand,
                    &[0.0; dp_plant::plant::UNITS],
                    true,
                );
                let v = prob.solve().x;
                let mut sat = [false; 3];
                for (i, u) in units.iter().enumerate() {
                    if avail[i] && (v[i] >= 1.0 - 1e-3 || v[i] <= -u.reverse_ratio + 1e-3) {
                        sat[match u.group {
                            dp_controller::data::Group::Main => 0,
                            dp_controller::data::Group::Bow => 1,
                            dp_controller::data::Group::Stern => 2,
                        }] = true;
                    }
                }
                (
                    std::array::from_fn(|i| {
                        if avail[i] {
                            v[i] * units[i].max_thrust
                        } else {
                            0.0
                        }
                    }),
                    sat,
                )
            }
        };
        let pitch = std::array::from_fn(|k| {
            if avail[k] {
                dp_controller::alloc::pitch_for(&units[k], &tp.pd, &tp.thrust_fraction, thrust[k])
            } else {
                0.0
            }
        });
        Allocated {
            thrust,
            pitch,
            saturated,
        }
    }
}

/// The scenario's plant and controller, built in-process.
pub struct Models {
    /// The plant with the scenario's parameters.
    pub plant: dp_plant::plant::Plant,
    /// Its initial state (the warm start's pitch, the ship at rest).
    pub plant_state: dp_plant::plant::State,
    /// The controller, either FMU's.
    pub controller: ControllerModel,
    /// The position and heading reference the scenario sets (north, east,
    /// heading: the controller's `ref.*` inputs).
    pub reference: [f64; 3],
    /// The scenario file (for messages).
    pub scenario: std::path::PathBuf,
}

impl Models {
    /// The paper's controller, for the studies of its PID and filters; an
    /// error naming the scenario and the study's alternative otherwise.
    pub fn paper(&self) -> Result<&Paper, String> {
        match &self.controller {
            ControllerModel::Paper(p) => Ok(p),
            ControllerModel::Modern(_) => Err(format!(
                "{}: the controller is dp_controller_modern; this study analyses dp_controller's PID and wave filters (for the modern controller's observer and loop: `dp-studies observer-design`)",
                self.scenario.display()
            )),
        }
    }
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
    let check = |i: usize, want: String, what: &str| -> Result<(), String> {
        let got = &fmus[i].md.guid;
        if *got != want {
            return Err(format!(
                "{f}: instance {:?} is {} with GUID {got}, but this study was built with {what} {want}: package the FMUs of this build (`cargo xtask package`) or rebuild the study",
                r.names[i],
                fmus[i].source.display()
            ));
        }
        Ok(())
    };
    check(pi, dp_plant::fmu::model_info().guid(), "dp_plant")?;
    let resources = |i: usize| fmus[i].dir.join("resources");
    // The plant.
    let pv = values_of(&r, pi, dp_plant::fmu::VARS);
    let pp = dp_plant::fmu::params(&pv).map_err(|e| format!("{f}: {plant}: {e}"))?;
    let vessel_file = resources(pi).join(pv.get_str(dp_plant::fmu::V::VesselData));
    let vessel = dp_plant::data::Vessel::load(&vessel_file)
        .map_err(|e| format!("{}: {e}", vessel_file.display()))?;
    let p = dp_plant::plant::Plant::new(vessel, pp).map_err(|e| format!("{f}: {plant}: {e}"))?;
    let plant_state = p.init(sc.system.start);
    // The controller: whichever of the two FMUs the scenario names.
    let (model, reference) = if fmus[ci].md.model_identifier == "dp_controller_modern" {
        check(
            ci,
            dp_controller_modern::fmu::model_info().guid(),
            "dp_controller_modern",
        )?;
        let cv = values_of(&r, ci, dp_controller_modern::fmu::VARS);
        let data_file = resources(ci).join(cv.get_str(dp_controller_modern::fmu::V::Data));
        let data = dp_controller_modern::data::ModernData::load(&data_file)
            .map_err(|e| format!("{}: {e}", data_file.display()))?;
        (
            ControllerModel::Modern(Box::new(Modern {
                controller: dp_controller_modern::controller::Controller::new(data),
                params: dp_controller_modern::fmu::params(&cv),
            })),
            dp_controller_modern::fmu::inputs(&cv).reference,
        )
    } else {
        check(ci, dp_controller::fmu::model_info().guid(), "dp_controller")?;
        let cv = values_of(&r, ci, dp_controller::fmu::VARS);
        let data_file = resources(ci).join(cv.get_str(dp_controller::fmu::V::Data));
        let data = dp_controller::data::ControllerData::load(&data_file)
            .map_err(|e| format!("{}: {e}", data_file.display()))?;
        (
            ControllerModel::Paper(Box::new(Paper {
                controller: dp_controller::controller::Controller::new(data),
                params: dp_controller::fmu::params(&cv),
                state: dp_controller::fmu::start_state(&cv),
            })),
            dp_controller::fmu::inputs(&cv).reference,
        )
    };
    Ok(Models {
        plant: p,
        plant_state,
        controller: model,
        reference,
        scenario: scenario.to_path_buf(),
    })
}
