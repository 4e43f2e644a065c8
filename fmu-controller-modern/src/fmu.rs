//! The FMI face of the modern controller: its variable table and the
//! adapter between FMI values and [`crate::controller`], with the sampling
//! at period T and zero-order hold (as dp_controller).

use crate::control::LawParams;
use crate::controller::{self, Controller, Inputs, Params};
use crate::data::{ModernData, UNITS};
use crate::observer::ObserverParams;
use crate::posref::PosrefParams;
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
    model_name: "dp_controller_modern",
    model_identifier: "dp_controller_modern",
    description: "Model-based DP controller for the drilling vessel Pelican: passive nonlinear observer, PD with bias and wind feed-forward, QP thrust allocation with rate limits and heading priority, dead reckoning; interchangeable with dp_controller",
    author: "dp-sim developers",
    version: env!("CARGO_PKG_VERSION"),
    variables: VARS,
    units: STANDARD_UNITS,
    default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 3600.0, step_size: 0.5 },
    // Outputs are samples held between sampling instants.
    direct_feedthrough: false,
};

/// The model description data of dp_controller_modern.
pub fn model_info() -> &'static ModelInfo {
    &INFO
}

/// Read the parameters from FMI values.
pub fn params(v: &Values) -> Params {
    Params {
        period: v.get(V::Period),
        observer: ObserverParams {
            w0: v.get(V::ObsW0),
            lambda: v.get(V::ObsLambda),
            zeta_n: v.get(V::ObsZetaN),
            wc_ratio: v.get(V::ObsWcRatio),
            k4: v.get(V::ObsK4),
            k3: v.get(V::ObsK3),
            t_bias: v.get(V::ObsTBias),
            substeps: v.get_int(V::ObsSubsteps).max(1) as u32,
        },
        law: LawParams {
            wn: [v.get(V::WnX), v.get(V::WnY), v.get(V::WnPsi)],
            zeta: [v.get(V::ZetaX), v.get(V::ZetaY), v.get(V::ZetaPsi)],
            bias_ff: v.get(V::BiasFf),
            ki_frac: v.get(V::KiFrac),
            ref_filter: v.get_bool(V::RefFilter),
            ref_wn: v.get(V::RefWn),
        },
        posref: PosrefParams {
            freeze_time: v.get(V::FreezeTime),
            freeze_speed: v.get(V::FreezeSpeed),
            max_innovation: v.get(V::MaxInnovation),
            reject_limit: v.get_int(V::RejectLimit).max(1) as u32,
            ramp_time: v.get(V::RampTime),
        },
        feed_demand: v.get_bool(V::ObsFeedDemand),
        ff_on: v.get_bool(V::FfOn),
        ff_gain: v.get(V::FfGain),
        ff_filter: v.get_bool(V::FfFilter),
        hp_on: v.get_bool(V::HpOn),
        thrust_loss: [v.get(V::LossProp), v.get(V::LossBow), v.get(V::LossStern)],
        q: [v.get(V::QX), v.get(V::QY), v.get(V::QN)],
        rho: v.get(V::Rho),
        rate: [v.get(V::RateMain), v.get(V::RateTunnel)],
        transponder: [v.get(V::TransponderNorth), v.get(V::TransponderEast)],
        avail: AVAIL.map(|a| v.get_bool(a)),
    }
}

/// The controller's inputs from their FMI variables.
pub fn inputs(v: &Values) -> Inputs {
    Inputs {
        pos: [v.get(V::PosX), v.get(V::PosY)],
        pos_valid: v.get_bool(V::PosValid),
        heading: v.get(V::HeadingIn),
        wind_speed: v.get(V::WindSpeedIn),
        wind_dir: v.get(V::WindDirIn),
        reference: [v.get(V::RefNorth), v.get(V::RefEast), v.get(V::RefHeading)],
    }
}

/// The controller's state at the start: the warm start's force from the
/// `init.integral_*` parameters (dp_controller's names and meaning).
pub fn start_state(v: &Values) -> controller::State {
    let mut c = controller::State::default();
    c.warm_start([
        v.get(V::InitIntegralX),
        v.get(V::InitIntegralY),
        v.get(V::InitIntegralPsi),
    ]);
    c
}

/// The held outputs into their FMI variables.
pub fn write_outputs(c: &controller::State, v: &mut Values) {
    let o = &c.out;
    for k in 0..UNITS {
        v.set(CMD[k], o.pitch[k]);
        v.set(THR[k], o.thrust[k]);
    }
    let b = |x: bool| if x { 1.0 } else { 0.0 };
    let wave = c.est.wave();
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
        (V::EstNorth, c.est.eta[0]),
        (V::EstEast, c.est.eta[1]),
        (V::EstHeading, c.est.eta[2]),
        (V::EstU, c.est.nu[0]),
        (V::EstV, c.est.nu[1]),
        (V::EstR, c.est.nu[2]),
        (V::EstWfN, wave[0]),
        (V::EstWfE, wave[1]),
        (V::EstWfPsi, wave[2]),
        (V::BiasN, c.est.bias[0]),
        (V::BiasE, c.est.bias[1]),
        (V::BiasMz, c.est.bias[2]),
        (V::DrActive, b(o.dr_active)),
        (V::DrElapsed, o.dr_elapsed),
        (V::Rejected, o.rejected as f64),
        (V::SlackX, o.slack[0]),
        (V::SlackY, o.slack[1]),
        (V::SlackN, o.slack[2]),
        (V::Iterations, o.iterations as f64),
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

/// State of the FMU: the controller's state and the sample clock.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct State {
    /// Controller state (observer, reference filter, checks, allocation
    /// memory) and held outputs.
    pub ctrl: controller::State,
    /// The sample clock.
    pub clock: fmi2_export::SampleClock,
}

/// dp_controller_modern as an FMU model.
#[derive(Default)]
pub struct ModernFmu {
    ctrl: Option<Controller>,
    params: Option<Params>,
}

impl Model for ModernFmu {
    type State = State;

    fn info() -> &'static ModelInfo {
        &INFO
    }

    fn instantiate(_ctx: &Context) -> Result<Self, ModelError> {
        Ok(ModernFmu::default())
    }

    /// The wave model's frequency band in order: ωc above ω0.
    fn check_parameters(v: &Values) -> Result<(), String> {
        let p = params(v);
        if p.observer.zeta_n <= p.observer.lambda {
            return Err(format!(
                "obs.zeta_n = {} must exceed obs.lambda = {} (the notch would not attenuate)",
                p.observer.zeta_n, p.observer.lambda
            ));
        }
        Ok(())
    }

    fn initialize(&mut self, v: &mut Values, t0: f64, ctx: &Context) -> Result<State, ModelError> {
        let path = ctx.resource_path(v.get_str(V::Data))?;
        let data =
            ModernData::load(&path).map_err(|e| ModelError::error(format!("ctrl.data: {e}")))?;
        self.ctrl = Some(Controller::new(data));
        let s = State {
            ctrl: start_state(v),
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
                "dp_controller_modern: step before initialization",
            ));
        };
        if s.clock.due(t, h, p.period, ctx, "dp_controller_modern") {
            ctrl.sample(&mut s.ctrl, p, &inputs(v));
        }
        write_outputs(&s.ctrl, v);
        Ok(())
    }

    fn parameters_changed(&mut self, v: &Values) {
        self.params = Some(params(v));
    }
}
