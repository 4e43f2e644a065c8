//! The FMI face of the controller: its variable table and the adapter
//! between FMI values and [`crate::controller`], including the sampling
//! at period T with zero-order hold.

use crate::controller::{self, Controller, Inputs, Params, ZonedGains};
use crate::data::ControllerData;
use crate::data::UNITS;
use crate::pid::Gains;
use fmi2_export::{
    variables, Context, DefaultExperiment, Model, ModelError, ModelInfo, Values, Var,
    STANDARD_UNITS,
};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

mod defaults {
    include!(concat!(env!("OUT_DIR"), "/defaults.rs"));
}
use defaults::*;

include!(concat!(env!("OUT_DIR"), "/variables.rs"));

static INFO: ModelInfo = ModelInfo {
    model_name: "dp_controller",
    model_identifier: "dp_controller",
    description: "Digital position and heading controller of the drilling vessel Pelican: wave filters, zoned PID, wind feed-forward, thrust allocation with heading priority",
    author: "dp-sim developers",
    version: env!("CARGO_PKG_VERSION"),
    variables: VARS,
    units: STANDARD_UNITS,
    default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 3600.0, step_size: 0.5 },
    // Outputs are states (plant, oscillator) or samples held between
    // sampling instants (controller): no input reaches an output within a
    // communication point.
    direct_feedthrough: false,
};

/// The model description data of dp_controller.
pub fn model_info() -> &'static ModelInfo {
    &INFO
}

/// Read the parameters from FMI values.
pub fn params(v: &Values) -> Params {
    Params {
        period: v.get(V::Period),
        x: ZonedGains {
            k_a: v.get(V::XKA),
            ti_a: v.get(V::XTiA),
            td_a: v.get(V::XTdA),
            td_b: v.get(V::XTdB),
            k_c: v.get(V::XKC),
            td_c: v.get(V::XTdC),
            a: v.get(V::ZoneXA),
            b: v.get(V::ZoneXB),
            transfer_time: v.get(V::ZoneTransfer),
        },
        y: ZonedGains {
            k_a: v.get(V::YKA),
            ti_a: v.get(V::YTiA),
            td_a: v.get(V::YTdA),
            td_b: v.get(V::YTdB),
            k_c: v.get(V::YKC),
            td_c: v.get(V::YTdC),
            a: v.get(V::ZoneYA),
            b: v.get(V::ZoneYB),
            transfer_time: v.get(V::ZoneTransfer),
        },
        psi: Gains {
            k: v.get(V::PsiK),
            ti: v.get(V::PsiTi),
            td: v.get(V::PsiTd),
        },
        filter_bypass: v.get_bool(V::FilterBypass),
        ff_on: v.get_bool(V::FfOn),
        ff_gain: v.get(V::FfGain),
        ff_filter: v.get_bool(V::FfFilter),
        hp_on: v.get_bool(V::HpOn),
        thrust_loss: [v.get(V::LossProp), v.get(V::LossBow), v.get(V::LossStern)],
        transponder: [v.get(V::TransponderNorth), v.get(V::TransponderEast)],
        avail: AVAIL.map(|a| v.get_bool(a)),
    }
}

/// The controller's inputs from their FMI variables (public so that an
/// in-process loop takes the same reference).
pub fn inputs(v: &Values) -> Inputs {
    Inputs {
        pos: [v.get(V::PosX), v.get(V::PosY)],
        heading: v.get(V::HeadingIn),
        wind_speed: v.get(V::WindSpeedIn),
        wind_dir: v.get(V::WindDirIn),
        reference: [v.get(V::RefNorth), v.get(V::RefEast), v.get(V::RefHeading)],
    }
}

/// The controller's state at the start: the warm start's integral terms
/// from their parameters (public so that an in-process model starts alike).
pub fn start_state(v: &Values) -> controller::State {
    let mut ctrl = controller::State::default();
    ctrl.warm_start([
        v.get(V::InitIntegralX),
        v.get(V::InitIntegralY),
        v.get(V::InitIntegralPsi),
    ]);
    ctrl
}

/// The controller's held outputs into their FMI variables (what an
/// importer reads; public so that an in-process loop records the same).
pub fn write_outputs(c: &controller::State, v: &mut Values) {
    let o = &c.out;
    for k in 0..UNITS {
        v.set(CMD[k], o.pitch[k]);
        v.set(THR[k], o.thrust[k]);
    }
    let b = |x: bool| if x { 1.0 } else { 0.0 };
    let pairs = [
        (V::DemandFx, o.demand[0]),
        (V::DemandFy, o.demand[1]),
        (V::DemandMz, o.demand[2]),
        (V::FfFx, o.ff[0]),
        (V::FfFy, o.ff[1]),
        (V::FfMz, o.ff[2]),
        (V::AchFx, o.achieved[0]),
        (V::AchFy, o.achieved[1]),
        (V::AchMz, o.achieved[2]),
        (V::ErrX, o.err[0]),
        (V::ErrY, o.err[1]),
        (V::ErrHeading, o.err[2]),
        (V::ErrXF, o.err_filt[0]),
        (V::ErrYF, o.err_filt[1]),
        (V::ErrHeadingF, o.err_filt[2]),
        (V::ZoneX, o.zone[0] as f64),
        (V::ZoneY, o.zone[1] as f64),
        (V::GainXK, o.gains[0][0]),
        (V::GainXTi, o.gains[0][1]),
        (V::GainXTd, o.gains[0][2]),
        (V::GainYK, o.gains[1][0]),
        (V::GainYTi, o.gains[1][1]),
        (V::GainYTd, o.gains[1][2]),
        (V::HpActive, b(o.hp_active)),
        (V::SatProp, b(o.saturated[0])),
        (V::SatBow, b(o.saturated[1])),
        (V::SatStern, b(o.saturated[2])),
        (V::Samples, c.samples as f64),
    ];
    for (k, x) in pairs {
        v.set(k, x);
    }
}

/// State of the controller FMU: the controller's state and the sample clock.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct State {
    /// Controller state and held outputs.
    pub ctrl: controller::State,
    /// The sample clock.
    pub clock: fmi2_export::SampleClock,
}

/// dp_controller as an FMU model.
#[derive(Default)]
pub struct ControllerFmu {
    ctrl: Option<Controller>,
    /// The parameters in force, re-read only when one changes
    /// ([`Model::parameters_changed`]).
    params: Option<Params>,
}

impl Model for ControllerFmu {
    type State = State;

    fn info() -> &'static ModelInfo {
        &INFO
    }

    fn instantiate(_ctx: &Context) -> Result<Self, ModelError> {
        Ok(ControllerFmu::default())
    }

    /// Zone boundaries in order (A inside B) per channel, at
    /// initialization and for a set between samples alike.
    fn check_parameters(v: &Values) -> Result<(), String> {
        let p = params(v);
        for (n, a, b) in [("x", p.x.a, p.x.b), ("y", p.y.a, p.y.b)] {
            if a > b {
                return Err(format!(
                    "zone.{n}_a = {a} m must not exceed zone.{n}_b = {b} m"
                ));
            }
        }
        Ok(())
    }

    fn initialize(&mut self, v: &mut Values, t0: f64, ctx: &Context) -> Result<State, ModelError> {
        let path = ctx.resource_path(v.get_str(V::Data))?;
        let data = ControllerData::load(&path)
            .map_err(|e| ModelError::error(format!("ctrl.data: {e}")))?;
        self.ctrl = Some(Controller::new(data));
        let ctrl = start_state(v);
        let s = State {
            ctrl,
            clock: fmi2_export::SampleClock::new(t0),
        };
        write_outputs(&s.ctrl, v);
        Ok(s)
    }

    fn step(
        &self,
        s: &mut State,
        v: &mut Values,
        t: f64,
        h: f64,
        ctx: &Context,
    ) -> Result<(), ModelError> {
        let (Some(ctrl), Some(p)) = (self.ctrl.as_ref(), self.params.as_ref()) else {
            return Err(ModelError::error(
                "dp_controller: step before initialization",
            ));
        };
        if s.clock.due(t, h, p.period, ctx, "dp_controller") {
            ctrl.sample(&mut s.ctrl, p, &inputs(v));
        }
        // A step that ends before the next instant holds the outputs.
        write_outputs(&s.ctrl, v);
        Ok(())
    }

    fn parameters_changed(&mut self, v: &Values) {
        self.params = Some(params(v));
    }
}
