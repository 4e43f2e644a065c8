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

variables! {
    /// Variables of dp_controller, in value-reference order.
    pub enum V in VARS {
        Data = Var::string("ctrl.data", "Controller data set (TOML): filters, wind coefficients, thrust-pitch data; a path inside the FMU's resources or absolute").param_str("controller.toml"),
        Period = Var::real("ctrl.period", "Sampling and computation period T").param(PERIOD).range(0.01, 10.0).unit("s"),
        XKA = Var::real("pid.x.k_a", "x channel gain K, zone A (and B)").param(X_K_A).range(0.0, 1e9).units("N/m", "kN/m").tunable(),
        XTiA = Var::real("pid.x.ti_a", "x channel integral time tau_i, zones A and B (zone C keeps K/tau_i)").param(X_TI_A).range(0.1, 1e6).unit("s").tunable(),
        XTdA = Var::real("pid.x.td_a", "x channel derivative time tau_d, zone A").param(X_TD_A).range(0.0, 1e4).unit("s").tunable(),
        XTdB = Var::real("pid.x.td_b", "x channel derivative time tau_d, zone B").param(X_TD_B).range(0.0, 1e4).unit("s").tunable(),
        XKC = Var::real("pid.x.k_c", "x channel gain K, zone C").param(X_K_C).range(0.0, 1e9).units("N/m", "kN/m").tunable(),
        XTdC = Var::real("pid.x.td_c", "x channel derivative time tau_d, zone C").param(X_TD_C).range(0.0, 1e4).unit("s").tunable(),
        YKA = Var::real("pid.y.k_a", "y channel gain K, zone A (and B)").param(Y_K_A).range(0.0, 1e9).units("N/m", "kN/m").tunable(),
        YTiA = Var::real("pid.y.ti_a", "y channel integral time tau_i, zones A and B (zone C keeps K/tau_i)").param(Y_TI_A).range(0.1, 1e6).unit("s").tunable(),
        YTdA = Var::real("pid.y.td_a", "y channel derivative time tau_d, zone A").param(Y_TD_A).range(0.0, 1e4).unit("s").tunable(),
        YTdB = Var::real("pid.y.td_b", "y channel derivative time tau_d, zone B").param(Y_TD_B).range(0.0, 1e4).unit("s").tunable(),
        YKC = Var::real("pid.y.k_c", "y channel gain K, zone C").param(Y_K_C).range(0.0, 1e9).units("N/m", "kN/m").tunable(),
        YTdC = Var::real("pid.y.td_c", "y channel derivative time tau_d, zone C").param(Y_TD_C).range(0.0, 1e4).unit("s").tunable(),
        PsiK = Var::real("pid.psi.k", "Heading channel gain K").param(PSI_K).range(0.0, 1e13).units("N.m/rad", "kN.m/deg").tunable(),
        PsiTi = Var::real("pid.psi.ti", "Heading channel integral time tau_i").param(PSI_TI).range(0.1, 1e6).unit("s").tunable(),
        PsiTd = Var::real("pid.psi.td", "Heading channel derivative time tau_d").param(PSI_TD).range(0.0, 1e4).unit("s").tunable(),
        ZoneXA = Var::real("zone.x_a", "Zone boundary x_A (zone A: |x| <= x_A)").param(ZONE_X_A).range(0.0, 1e4).unit("m").tunable(),
        ZoneXB = Var::real("zone.x_b", "Zone boundary x_B (zone C: |x| > x_B)").param(ZONE_X_B).range(0.0, 1e4).unit("m").tunable(),
        ZoneYA = Var::real("zone.y_a", "Zone boundary y_A (zone A: |y| <= y_A)").param(ZONE_Y_A).range(0.0, 1e4).unit("m").tunable(),
        ZoneYB = Var::real("zone.y_b", "Zone boundary y_B (zone C: |y| > y_B)").param(ZONE_Y_B).range(0.0, 1e4).unit("m").tunable(),
        ZoneTransfer = Var::real("zone.transfer_time", "Time over which the demand moves to the new zone's gains (no bump at the switch)").param(ZONE_TRANSFER).range(0.0, 1e4).unit("s").tunable(),
        FilterBypass = Var::boolean("filter.bypass", "Bypass the position and heading wave filters (for studies)").param(0.0).tunable(),
        FfOn = Var::boolean("ff.on", "Wind feed-forward on").param(FF_ON).tunable(),
        FfGain = Var::real("ff.gain", "Wind feed-forward gain H_w (about -1)").param(FF_GAIN).range(-5.0, 5.0).unit("1").tunable(),
        FfFilter = Var::boolean("ff.filter", "Low-pass filter on the measured wind").param(FF_FILTER).tunable(),
        HpOn = Var::boolean("hp.on", "Heading control priority when the bow or stern group saturates").param(HP_ON).tunable(),
        LossProp = Var::real("alloc.loss_prop", "Share of the propellers' nominal thrust lost in service that the allocation allows for (limits and pitch use (1 - loss) x nominal)").param(LOSS_PROP).range(0.0, 0.9).unit("1").tunable(),
        LossBow = Var::real("alloc.loss_bow", "Share of the bow thrusters' nominal thrust lost in service that the allocation allows for").param(LOSS_BOW).range(0.0, 0.9).unit("1").tunable(),
        LossStern = Var::real("alloc.loss_stern", "Share of the stern thrusters' nominal thrust lost in service that the allocation allows for").param(LOSS_STERN).range(0.0, 0.9).unit("1").tunable(),
        TransponderNorth = Var::real("transponder.north", "Seabed transponder north of the well-head").param(0.0).range(-1e4, 1e4).unit("m").tunable(),
        TransponderEast = Var::real("transponder.east", "Seabed transponder east of the well-head").param(0.0).range(-1e4, 1e4).unit("m").tunable(),
        InitIntegralX = Var::real("init.integral_x", "Warm start: initial integral term of the x channel (the surge force it holds at equilibrium, ship axes)").param(0.0).range(-1e8, 1e8).units("N", "kN"),
        InitIntegralY = Var::real("init.integral_y", "Warm start: initial integral term of the y channel (the sway force it holds at equilibrium, ship axes)").param(0.0).range(-1e8, 1e8).units("N", "kN"),
        InitIntegralPsi = Var::real("init.integral_psi", "Warm start: initial integral term of the heading channel (the yaw moment it holds at equilibrium)").param(0.0).range(-1e10, 1e10).units("N.m", "kN.m"),
        Avail_prop_1 = Var::boolean("avail.prop_1", "Unit prop_1 available to the allocation").param(1.0).tunable(),
        Avail_prop_2 = Var::boolean("avail.prop_2", "Unit prop_2 available to the allocation").param(1.0).tunable(),
        Avail_bow_1 = Var::boolean("avail.bow_1", "Unit bow_1 available to the allocation").param(1.0).tunable(),
        Avail_bow_2 = Var::boolean("avail.bow_2", "Unit bow_2 available to the allocation").param(1.0).tunable(),
        Avail_bow_3 = Var::boolean("avail.bow_3", "Unit bow_3 available to the allocation").param(1.0).tunable(),
        Avail_stern_1 = Var::boolean("avail.stern_1", "Unit stern_1 available to the allocation").param(1.0).tunable(),
        Avail_stern_2 = Var::boolean("avail.stern_2", "Unit stern_2 available to the allocation").param(1.0).tunable(),
        PosX = Var::real("sensor.pos_x", "Acoustic position relative to the transponder, ship x axis").input(0.0).range(-1e5, 1e5).unit("m"),
        PosY = Var::real("sensor.pos_y", "Acoustic position relative to the transponder, ship y axis").input(0.0).range(-1e5, 1e5).unit("m"),
        HeadingIn = Var::real("sensor.heading", "Gyro-compass heading").input(0.0).range(-4.0 * PI, 4.0 * PI).units("rad", "deg"),
        WindSpeedIn = Var::real("sensor.wind_speed", "Measured relative wind speed").input(0.0).range(0.0, 200.0).units("m/s", "kt"),
        WindDirIn = Var::real("sensor.wind_dir", "Measured relative wind direction (where it travels, off the bow, clockwise)").input(PI).range(-4.0 * PI, 4.0 * PI).units("rad", "deg"),
        RefNorth = Var::real("ref.north", "Reference position north of the well-head").input(0.0).range(-1e5, 1e5).unit("m"),
        RefEast = Var::real("ref.east", "Reference position east of the well-head").input(0.0).range(-1e5, 1e5).unit("m"),
        RefHeading = Var::real("ref.heading", "Reference heading").input(0.0).range(-4.0 * PI, 4.0 * PI).units("rad", "deg"),
        Cmd_prop_1 = Var::real("cmd.pd_prop_1", "Pitch-diameter ratio command of prop_1").output().discrete().unit("1"),
        Cmd_prop_2 = Var::real("cmd.pd_prop_2", "Pitch-diameter ratio command of prop_2").output().discrete().unit("1"),
        Cmd_bow_1 = Var::real("cmd.pd_bow_1", "Pitch-diameter ratio command of bow_1").output().discrete().unit("1"),
        Cmd_bow_2 = Var::real("cmd.pd_bow_2", "Pitch-diameter ratio command of bow_2").output().discrete().unit("1"),
        Cmd_bow_3 = Var::real("cmd.pd_bow_3", "Pitch-diameter ratio command of bow_3").output().discrete().unit("1"),
        Cmd_stern_1 = Var::real("cmd.pd_stern_1", "Pitch-diameter ratio command of stern_1").output().discrete().unit("1"),
        Cmd_stern_2 = Var::real("cmd.pd_stern_2", "Pitch-diameter ratio command of stern_2").output().discrete().unit("1"),
        ThrustReq_prop_1 = Var::real("thrust_req.prop_1", "Thrust requested from prop_1 by the allocation").output().discrete().units("N", "kN"),
        ThrustReq_prop_2 = Var::real("thrust_req.prop_2", "Thrust requested from prop_2 by the allocation").output().discrete().units("N", "kN"),
        ThrustReq_bow_1 = Var::real("thrust_req.bow_1", "Thrust requested from bow_1 by the allocation").output().discrete().units("N", "kN"),
        ThrustReq_bow_2 = Var::real("thrust_req.bow_2", "Thrust requested from bow_2 by the allocation").output().discrete().units("N", "kN"),
        ThrustReq_bow_3 = Var::real("thrust_req.bow_3", "Thrust requested from bow_3 by the allocation").output().discrete().units("N", "kN"),
        ThrustReq_stern_1 = Var::real("thrust_req.stern_1", "Thrust requested from stern_1 by the allocation").output().discrete().units("N", "kN"),
        ThrustReq_stern_2 = Var::real("thrust_req.stern_2", "Thrust requested from stern_2 by the allocation").output().discrete().units("N", "kN"),
        DemandFx = Var::real("demand.fx", "Total surge force demand (PID plus feed-forward)").output().discrete().units("N", "kN"),
        DemandFy = Var::real("demand.fy", "Total sway force demand (PID plus feed-forward)").output().discrete().units("N", "kN"),
        DemandMz = Var::real("demand.mz", "Total yaw moment demand (PID plus feed-forward)").output().discrete().units("N.m", "kN.m"),
        FfFx = Var::real("ff.fx", "Feed-forward part of the surge demand").output().discrete().units("N", "kN"),
        FfFy = Var::real("ff.fy", "Feed-forward part of the sway demand").output().discrete().units("N", "kN"),
        FfMz = Var::real("ff.mz", "Feed-forward part of the yaw demand").output().discrete().units("N.m", "kN.m"),
        AchFx = Var::real("achieved.fx", "Surge force the allocation could give").output().discrete().units("N", "kN"),
        AchFy = Var::real("achieved.fy", "Sway force the allocation could give").output().discrete().units("N", "kN"),
        AchMz = Var::real("achieved.mz", "Yaw moment the allocation could give").output().discrete().units("N.m", "kN.m"),
        ErrX = Var::real("err.x", "Position error x (reference minus actual), ship axes").output().discrete().unit("m"),
        ErrY = Var::real("err.y", "Position error y (reference minus actual), ship axes").output().discrete().unit("m"),
        ErrHeading = Var::real("err.heading", "Heading error (reference minus actual), -180..180 deg").output().discrete().units("rad", "deg"),
        ErrXF = Var::real("err.x_filt", "Filtered position error x").output().discrete().unit("m"),
        ErrYF = Var::real("err.y_filt", "Filtered position error y").output().discrete().unit("m"),
        ErrHeadingF = Var::real("err.heading_filt", "Filtered heading error").output().discrete().units("rad", "deg"),
        ZoneX = Var::integer("zone.x", "Active control zone in x: 1 = A, 2 = B, 3 = C").output(),
        ZoneY = Var::integer("zone.y", "Active control zone in y: 1 = A, 2 = B, 3 = C").output(),
        GainXK = Var::real("gain.x.k", "x gain K in use").output().discrete().units("N/m", "kN/m"),
        GainXTi = Var::real("gain.x.ti", "x integral time in use").output().discrete().unit("s"),
        GainXTd = Var::real("gain.x.td", "x derivative time in use").output().discrete().unit("s"),
        GainYK = Var::real("gain.y.k", "y gain K in use").output().discrete().units("N/m", "kN/m"),
        GainYTi = Var::real("gain.y.ti", "y integral time in use").output().discrete().unit("s"),
        GainYTd = Var::real("gain.y.td", "y derivative time in use").output().discrete().unit("s"),
        HpActive = Var::boolean("hp.active", "Heading priority is shaping the lateral allocation").output(),
        SatProp = Var::boolean("sat.prop", "Propeller group saturated").output(),
        SatBow = Var::boolean("sat.bow", "Bow thruster group saturated").output(),
        SatStern = Var::boolean("sat.stern", "Stern thruster group saturated").output(),
        Samples = Var::integer("ctrl.samples", "Samples computed so far").output(),
    }
}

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

const AVAIL: [V; UNITS] = [
    V::Avail_prop_1,
    V::Avail_prop_2,
    V::Avail_bow_1,
    V::Avail_bow_2,
    V::Avail_bow_3,
    V::Avail_stern_1,
    V::Avail_stern_2,
];
const CMD: [V; UNITS] = [
    V::Cmd_prop_1,
    V::Cmd_prop_2,
    V::Cmd_bow_1,
    V::Cmd_bow_2,
    V::Cmd_bow_3,
    V::Cmd_stern_1,
    V::Cmd_stern_2,
];
const THR: [V; UNITS] = [
    V::ThrustReq_prop_1,
    V::ThrustReq_prop_2,
    V::ThrustReq_bow_1,
    V::ThrustReq_bow_2,
    V::ThrustReq_bow_3,
    V::ThrustReq_stern_1,
    V::ThrustReq_stern_2,
];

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

fn inputs(v: &Values) -> Inputs {
    Inputs {
        pos: [v.get(V::PosX), v.get(V::PosY)],
        heading: v.get(V::HeadingIn),
        wind_speed: v.get(V::WindSpeedIn),
        wind_dir: v.get(V::WindDirIn),
        reference: [v.get(V::RefNorth), v.get(V::RefEast), v.get(V::RefHeading)],
    }
}

fn write_outputs(s: &State, v: &mut Values) {
    let o = &s.ctrl.out;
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
        (V::Samples, s.ctrl.samples as f64),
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
    /// Index of the next sample instant t0 + j·T.
    pub next: u64,
    /// Start time.
    pub t0: f64,
    /// Degraded timing already logged.
    pub degraded_logged: bool,
}

/// dp_controller as an FMU model.
#[derive(Default)]
pub struct ControllerFmu {
    ctrl: Option<Controller>,
}

impl Model for ControllerFmu {
    type State = State;

    fn info() -> &'static ModelInfo {
        &INFO
    }

    fn instantiate(_ctx: &Context) -> Result<Self, ModelError> {
        Ok(ControllerFmu::default())
    }

    fn initialize(&mut self, v: &mut Values, t0: f64, ctx: &Context) -> Result<State, ModelError> {
        let path = ctx.resource_path(v.get_str(V::Data))?;
        let data = ControllerData::load(&path)
            .map_err(|e| ModelError::error(format!("ctrl.data: {e}")))?;
        let p = params(v);
        for (n, a, b) in [("x", p.x.a, p.x.b), ("y", p.y.a, p.y.b)] {
            if a > b {
                return Err(ModelError::error(format!(
                    "zone.{n}_a = {a} m must not exceed zone.{n}_b = {b} m"
                )));
            }
        }
        self.ctrl = Some(Controller::new(data));
        let mut ctrl = controller::State::default();
        ctrl.warm_start([
            v.get(V::InitIntegralX),
            v.get(V::InitIntegralY),
            v.get(V::InitIntegralPsi),
        ]);
        let s = State {
            ctrl,
            next: 0,
            t0,
            degraded_logged: false,
        };
        write_outputs(&s, v);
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
        let Some(ctrl) = self.ctrl.as_ref() else {
            return Err(ModelError::error(
                "dp_controller: step before initialization",
            ));
        };
        let p = params(v);
        let period = p.period;
        let eps = 1e-9 * period;
        let tj = s.t0 + s.next as f64 * period;
        if t >= tj - eps {
            if (t > tj + eps || h > period + eps) && !s.degraded_logged {
                ctx.log.warning(&format!(
                    "dp_controller: communication points do not meet the sampling instants (T = {period} s, step {h} s at t = {t} s): samples are taken at the first communication point at or after each instant; timing is degraded"
                ));
                s.degraded_logged = true;
            }
            ctrl.sample(&mut s.ctrl, &p, &inputs(v));
            // Next instant strictly after t.
            s.next = (((t - s.t0) / period + 1e-9).floor() as u64) + 1;
        }
        // A step that ends before the next instant holds the outputs.
        write_outputs(s, v);
        Ok(())
    }
}
