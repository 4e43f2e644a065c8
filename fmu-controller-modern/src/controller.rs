//! One sample of the modern controller (plain Rust: no FMI):
//!
//! 1. the acoustic fix to NED, the reference checks (`posref`);
//! 2. the observer advanced over the sample with the fix, the thrust the
//!    allocation achieved at the previous sample and the wind estimate
//!    (`observer`);
//! 3. the control law on the estimates with bias and wind feed-forward
//!    (`control`);
//! 4. the allocation QP (`qp`) and the pitch for each unit's thrust
//!    (dp_controller's inverse thrust–pitch relation and loss allowances);
//! 5. the achieved force kept for the next sample's observer update (never
//!    the demand: a saturated unit would wind the bias estimate up).

use crate::control::{self, LawParams, RefState};
use crate::data::{ModernData, UNITS};
use crate::observer::{
    body_to_ned, Estimate, Estimator, Measurement, ObserverModel, ObserverParams, PassiveObserver,
};
use crate::posref::{self, PosrefParams, PosrefState};
use crate::qp::{self, Problem};
use dp_controller::alloc::pitch_for;
use dp_controller::controller::{effective_units, errors, wind_vector};
use dp_controller::data::Group;
use dp_controller::filter::{FilterState, ZFilter};
use serde::{Deserialize, Serialize};

/// Parameters (all may change between samples except the period).
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    /// Sampling period T, s.
    pub period: f64,
    /// Observer tuning.
    pub observer: ObserverParams,
    /// Control law.
    pub law: LawParams,
    /// Reference checks.
    pub posref: PosrefParams,
    /// Feed the observer the demand instead of the achieved thrust (a
    /// study switch: it shows why the achieved thrust is fed).
    pub feed_demand: bool,
    /// Wind feed-forward on.
    pub ff_on: bool,
    /// Feed-forward gain k_w.
    pub ff_gain: f64,
    /// Wind filter on.
    pub ff_filter: bool,
    /// Heading priority (q_n as given; off: q_n = q_x).
    pub hp_on: bool,
    /// Thrust-loss allowance per group (propellers, bow, stern).
    pub thrust_loss: [f64; 3],
    /// Residual weights (surge, sway, yaw).
    pub q: [f64; 3],
    /// Smoothing weight ρ.
    pub rho: f64,
    /// Thrust rate limits, effective thrust per second (mains, tunnels).
    pub rate: [f64; 2],
    /// Transponder relative to the well-head (north, east), m.
    pub transponder: [f64; 2],
    /// Unit availability.
    pub avail: [bool; UNITS],
}

/// Inputs at a sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inputs {
    /// Acoustic position relative to the transponder, ship axes, m.
    pub pos: [f64; 2],
    /// The reference system's own validity flag.
    pub pos_valid: bool,
    /// Heading, rad.
    pub heading: f64,
    /// Relative wind speed, m/s.
    pub wind_speed: f64,
    /// Relative wind direction (travel, off the bow), rad.
    pub wind_dir: f64,
    /// Reference north, east (m) and heading (rad).
    pub reference: [f64; 3],
}

/// Outputs, held between samples.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Outputs {
    /// Pitch commands.
    pub pitch: [f64; UNITS],
    /// Total demand (X, Y, N) before allocation.
    pub demand: [f64; 3],
    /// Wind feed-forward part.
    pub ff: [f64; 3],
    /// Raw measured errors (reference minus actual; x, y ship axes), m, m, rad.
    pub err: [f64; 3],
    /// Thrust per unit requested, N.
    pub thrust: [f64; UNITS],
    /// Achieved (X, Y, N).
    pub achieved: [f64; 3],
    /// Saturated: propellers, bow, stern (a unit of the group at its
    /// thrust limit).
    pub saturated: [bool; 3],
    /// Heading priority shaping the solution.
    pub hp_active: bool,
    /// Dead reckoning on.
    pub dr_active: bool,
    /// Time in dead reckoning, s.
    pub dr_elapsed: f64,
    /// Rejected fixes so far.
    pub rejected: u64,
    /// Residual demand minus achieved (N, N, N·m).
    pub slack: [f64; 3],
    /// QP iterations.
    pub iterations: u32,
}

/// The controller's dynamic state.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct State {
    /// Observer state.
    pub est: Estimate,
    /// Reference filter.
    pub refs: RefState,
    /// Integral of the body error (only with an integral gain).
    pub z: [f64; 3],
    /// Reference checks.
    pub posref: PosrefState,
    wind_filt: [FilterState; 2],
    wind_started: bool,
    /// Warm start: the force (body) the integral terms of dp_controller
    /// would hold; the first sample maps it to the bias.
    pub init_force: [f64; 3],
    /// The previous sample's thrust per unit, N.
    pub prev_thrust: [f64; UNITS],
    /// Force fed to the observer at the next sample (achieved, body).
    pub tau_prev: [f64; 3],
    /// Wind estimate fed with it (body; 0 with the feed-forward off).
    pub wind_prev: [f64; 3],
    /// Held outputs.
    pub out: Outputs,
    /// Samples taken.
    pub samples: u64,
}

impl State {
    /// Warm start: the equilibrium demand less the wind feed-forward (ship
    /// axes), what dp_controller's integral terms hold.
    pub fn warm_start(&mut self, force: [f64; 3]) {
        self.init_force = force;
    }
}

/// The controller: its data.
pub struct Controller {
    /// Data set.
    pub data: ModernData,
    wind_filter: ZFilter,
}

impl Controller {
    /// Build from the data set.
    pub fn new(data: ModernData) -> Controller {
        Controller {
            wind_filter: data.wind_filter(),
            data,
        }
    }

    /// The observer of these parameters.
    pub fn observer(&self, p: &Params) -> PassiveObserver {
        PassiveObserver {
            p: p.observer,
            model: ObserverModel {
                mass: self.data.model.mass,
                damping: self.data.model.damping,
            },
        }
    }

    /// The measured position (north, east of the well-head) and heading.
    pub fn measured(p: &Params, i: &Inputs) -> [f64; 3] {
        let r = body_to_ned(i.heading, [i.pos[0], i.pos[1], i.heading]);
        [p.transponder[0] + r[0], p.transponder[1] + r[1], i.heading]
    }

    /// The wind feed-forward's load estimate (body), from the (filtered)
    /// relative wind vector.
    fn wind_load(&self, st: &mut State, p: &Params, i: &Inputs) -> [f64; 3] {
        let (fx, fy) = wind_vector(
            &mut st.wind_filt,
            &mut st.wind_started,
            &self.wind_filter,
            i.wind_speed,
            i.wind_dir,
            p.ff_filter,
        );
        self.data
            .wind_loads
            .estimate((fx * fx + fy * fy).sqrt(), fy.atan2(fx))
    }

    /// One sample: inputs in, held outputs updated.
    pub fn sample(&self, st: &mut State, p: &Params, i: &Inputs) {
        let t = p.period;
        let y = Self::measured(p, i);
        let wind = self.wind_load(st, p, i);
        if st.samples == 0 {
            // Start on the first fix, with the warm start's force as bias.
            st.est = Estimate {
                eta: y,
                bias: body_to_ned(y[2], st.init_force.map(|f| -f)),
                ..Estimate::default()
            };
            st.refs = RefState::at(i.reference);
        }
        let obs = self.observer(p);
        // Reference checks on this fix against the estimate before it.
        let wave = st.est.wave();
        let innov = ((y[0] - st.est.eta[0] - wave[0]).powi(2)
            + (y[1] - st.est.eta[1] - wave[1]).powi(2))
        .sqrt();
        let w0 = p.observer.w0;
        let wf_rate =
            |k: usize| -w0 * w0 * st.est.xi[k] - 2.0 * p.observer.lambda * w0 * st.est.xi[k + 3];
        let speed = st.est.nu[0].hypot(st.est.nu[1]) + wf_rate(0).hypot(wf_rate(1));
        let dec = posref::check(
            &mut st.posref,
            &p.posref,
            i.pos_valid,
            i.pos,
            [y[0], y[1]],
            innov,
            speed,
            t,
        );
        let m = Measurement {
            y,
            tau: std::array::from_fn(|k| st.tau_prev[k] + st.wind_prev[k]),
            w: [dec.weight, dec.weight, 1.0],
            freeze_bias: dec.freeze_bias,
        };
        obs.update(&mut st.est, &m, t);
        // Control law.
        st.refs.step(i.reference, p.law.ref_filter, p.law.ref_wn, t);
        let hold =
            std::array::from_fn(|k| st.out.slack[k].abs() > 1e-6 * st.out.demand[k].abs().max(1.0));
        let law = control::law(
            &p.law,
            &self.data.model.mass,
            &st.est,
            &st.refs,
            &mut st.z,
            hold,
            t,
        );
        let ff = if p.ff_on {
            wind.map(|f| p.ff_gain * f)
        } else {
            [0.0; 3]
        };
        let demand: [f64; 3] = std::array::from_fn(|k| law.pd[k] + law.bias[k] + ff[k]);
        // Allocation.
        let units = effective_units(&self.data.unit, p.thrust_loss);
        let first = st.samples == 0;
        let prob = self.problem(p, &units, demand, &st.prev_thrust, first);
        let sol = prob.solve();
        let mut thrust = [0.0; UNITS];
        let mut pitch = [0.0; UNITS];
        let mut achieved = [0.0; 3];
        let mut saturated = [false; 3];
        let tp = &self.data.thrust_pitch;
        for (k, un) in units.iter().enumerate() {
            if !p.avail[k] {
                continue;
            }
            let u = sol.x[k] * un.max_thrust;
            thrust[k] = u;
            pitch[k] = pitch_for(un, &tp.pd, &tp.thrust_fraction, u);
            let col = column(un);
            for (a, c) in achieved.iter_mut().zip(col) {
                *a += c * u;
            }
            let at_limit = sol.x[k] >= 1.0 - 1e-3 || sol.x[k] <= -un.reverse_ratio + 1e-3;
            if at_limit {
                saturated[group_index(un.group)] = true;
            }
        }
        let slack: [f64; 3] = std::array::from_fn(|k| demand[k] - achieved[k]);
        let pos_res = slack[0].abs() + slack[1].abs();
        let hp_active = p.hp_on
            && pos_res > 0.01 * (demand[0].abs() + demand[1].abs()) + 1e3
            && slack[2].abs() <= 0.01 * demand[2].abs() + 1e4;
        st.prev_thrust = thrust;
        st.tau_prev = if p.feed_demand { demand } else { achieved };
        st.wind_prev = if p.ff_on { wind } else { [0.0; 3] };
        st.out = Outputs {
            pitch,
            demand,
            ff,
            err: errors(p.transponder, i.pos, i.heading, i.reference),
            thrust,
            achieved,
            saturated,
            hp_active,
            dr_active: st.posref.dead_reckoning,
            dr_elapsed: if st.posref.dead_reckoning {
                st.posref.dr_elapsed
            } else {
                0.0
            },
            rejected: st.posref.rejected,
            slack,
            iterations: sol.iterations,
        };
        st.samples += 1;
    }

    /// The allocation problem of a sample in per-unit form: effective
    /// units `units` (loss allowances applied), `prev` the previous
    /// thrusts (N); `first`: no rate limit (the plant's pitch at the start
    /// is not known to the controller).
    pub fn problem(
        &self,
        p: &Params,
        units: &[dp_controller::data::Unit; UNITS],
        demand: [f64; 3],
        prev: &[f64; UNITS],
        first: bool,
    ) -> Problem {
        let f = self.data.allocation.scale;
        let mut b = [[0.0; UNITS]; 3];
        let mut lb = [0.0; UNITS];
        let mut ub = [0.0; UNITS];
        let mut v_prev = [0.0; UNITS];
        for (k, un) in units.iter().enumerate() {
            let col = column(un);
            for r in 0..3 {
                b[r][k] = col[r] * un.max_thrust / f[r];
            }
            if !p.avail[k] {
                continue;
            }
            let rev = un.reverse_ratio;
            v_prev[k] = (prev[k] / un.max_thrust).clamp(-rev, 1.0);
            let rate = if un.group == Group::Main {
                p.rate[0]
            } else {
                p.rate[1]
            } * p.period;
            if first {
                lb[k] = -rev;
                ub[k] = 1.0;
            } else {
                lb[k] = (v_prev[k] - rate).max(-rev);
                ub[k] = (v_prev[k] + rate).min(1.0);
            }
        }
        let q = if p.hp_on {
            p.q
        } else {
            [p.q[0], p.q[1], p.q[0]]
        };
        Problem {
            b,
            tau: std::array::from_fn(|r| demand[r] / f[r]),
            q,
            rho: if first { 0.0 } else { p.rho },
            prev: v_prev,
            lb,
            ub,
        }
    }
}

/// A unit's column of the effectiveness matrix (X, Y, N per newton):
/// mains along x at y, tunnels along y at x (plant signs).
pub fn column(u: &dp_controller::data::Unit) -> [f64; 3] {
    match u.group {
        Group::Main => [1.0, 0.0, -u.y],
        _ => [0.0, 1.0, u.x],
    }
}

fn group_index(g: Group) -> usize {
    match g {
        Group::Main => 0,
        Group::Bow => 1,
        Group::Stern => 2,
    }
}

pub use qp::BoxSolution;
