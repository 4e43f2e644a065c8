//! The digital controller of the paper (section 2.5, figure 8): error
//! computation, filters, zoned PID per channel, wind feed-forward, thrust
//! allocation with heading priority, pitch commands. Plain Rust: no FMI.

use crate::alloc::{allocate, pitch_for, Allocation};
use crate::data::ControllerData;
use crate::data::UNITS;
use crate::filter::{FilterState, ZFilter};
use crate::pid::{Gains, Pid};
use serde::{Deserialize, Serialize};

/// The units as the allocation sees them: rated thrust reduced by the
/// group's loss allowance (a thrust t then needs the pitch that gives
/// t / (1 − loss) nominally). Shared with dp_controller_modern.
pub fn effective_units(units: &[crate::data::Unit], loss: [f64; 3]) -> [crate::data::Unit; UNITS] {
    use crate::data::Group;
    std::array::from_fn(|i| {
        let u = &units[i];
        let l = match u.group {
            Group::Main => loss[0],
            Group::Bow => loss[1],
            Group::Stern => loss[2],
        };
        crate::data::Unit {
            max_thrust: u.max_thrust * (1.0 - l),
            ..u.clone()
        }
    })
}

/// Tuning of one position channel with zones A, B, C.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ZonedGains {
    /// Zone A gain.
    pub k_a: f64,
    /// Zone A integral time (B too; C keeps K/τ_i).
    pub ti_a: f64,
    /// Zone A derivative time.
    pub td_a: f64,
    /// Zone B derivative time.
    pub td_b: f64,
    /// Zone C gain.
    pub k_c: f64,
    /// Zone C derivative time.
    pub td_c: f64,
    /// Zone A boundary |e| ≤ a, m.
    pub a: f64,
    /// Zone B boundary |e| ≤ b, m.
    pub b: f64,
    /// Time over which a zone change moves the demand to the new gains, s.
    pub transfer_time: f64,
}

impl ZonedGains {
    /// Zone (1 = A, 2 = B, 3 = C) for an error magnitude.
    pub fn zone(&self, e: f64) -> u8 {
        let e = e.abs();
        if e <= self.a {
            1
        } else if e <= self.b {
            2
        } else {
            3
        }
    }
    /// Gains in use in a zone: in B only τ_d grows; in C K and τ_d, with
    /// τ_i scaled so that K/τ_i is the same in all zones.
    pub fn gains(&self, zone: u8) -> Gains {
        match zone {
            1 => Gains {
                k: self.k_a,
                ti: self.ti_a,
                td: self.td_a,
            },
            2 => Gains {
                k: self.k_a,
                ti: self.ti_a,
                td: self.td_b,
            },
            _ => Gains {
                k: self.k_c,
                ti: self.ti_a * self.k_c / self.k_a,
                td: self.td_c,
            },
        }
    }
}

/// Parameters (all may change between samples except the period).
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    /// Sampling period T, s.
    pub period: f64,
    /// x channel.
    pub x: ZonedGains,
    /// y channel.
    pub y: ZonedGains,
    /// Heading channel.
    pub psi: Gains,
    /// Wave filters bypassed.
    pub filter_bypass: bool,
    /// Feed-forward on.
    pub ff_on: bool,
    /// Feed-forward gain H_w.
    pub ff_gain: f64,
    /// Wind filter on.
    pub ff_filter: bool,
    /// Heading priority on.
    pub hp_on: bool,
    /// Thrust-loss allowance per group (propellers, bow, stern): the
    /// allocation's limits and the pitch for a thrust use (1 − loss) ×
    /// the nominal thrust–pitch relation.
    pub thrust_loss: [f64; 3],
    /// Transponder relative to the well-head (north, east), m.
    pub transponder: [f64; 2],
    /// Unit availability.
    pub avail: [bool; UNITS],
}

/// Inputs at a sample.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Inputs {
    /// Acoustic position relative to the transponder, ship axes, m.
    pub pos: [f64; 2],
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
    /// Total demand (X, Y, N), PID plus feed-forward, before allocation.
    pub demand: [f64; 3],
    /// Feed-forward part.
    pub ff: [f64; 3],
    /// Raw errors (x, y in ship axes, heading), m, m, rad.
    pub err: [f64; 3],
    /// Filtered errors.
    pub err_filt: [f64; 3],
    /// Zone per axis (1 = A, 2 = B, 3 = C).
    pub zone: [u8; 2],
    /// Gains in use (K, τ_i, τ_d) for x and y.
    pub gains: [[f64; 3]; 2],
    /// Heading priority active.
    pub hp_active: bool,
    /// Saturated: propellers, bow, stern.
    pub saturated: [bool; 3],
    /// Thrust per unit requested, N.
    pub thrust: [f64; UNITS],
    /// Achieved (X, Y, N) after limits.
    pub achieved: [f64; 3],
}

/// The controller's dynamic state.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct State {
    filt: [FilterState; 3],
    wind_filt: [FilterState; 2],
    pid: [Pid; 3],
    /// Held outputs.
    pub out: Outputs,
    /// Samples taken.
    pub samples: u64,
    wind_started: bool,
}

impl State {
    /// Warm start: the integral terms of the x, y and heading channels.
    pub fn warm_start(&mut self, integral: [f64; 3]) {
        for (p, i) in self.pid.iter_mut().zip(integral) {
            p.set_integral(i);
        }
    }
}

/// The position and heading errors (reference minus actual; x and y in
/// ship axes) from an acoustic fix `pos` relative to a transponder at
/// `transponder` (north, east of the well-head), the heading and the
/// reference (north, east, heading). Shared with dp_controller_modern.
pub fn errors(transponder: [f64; 2], pos: [f64; 2], heading: f64, reference: [f64; 3]) -> [f64; 3] {
    let (s, c) = heading.sin_cos();
    let (tn, te) = (transponder[0], transponder[1]);
    // Ship position relative to the well-head, ship axes.
    let px = pos[0] + c * tn + s * te;
    let py = pos[1] - s * tn + c * te;
    let (rn, re) = (reference[0], reference[1]);
    let rx = c * rn + s * re;
    let ry = -s * rn + c * re;
    [rx - px, ry - py, wrap(reference[2] - heading)]
}

/// The relative wind vector (m/s, ship x and y) of a wind of `speed`
/// travelling at `dir` off the bow, through the wind filter `f` when
/// `filtered`; the filter settles on its first sample (`started` false),
/// so that a run starts without a transient. Shared with
/// dp_controller_modern.
pub fn wind_vector(
    filt: &mut [FilterState; 2],
    started: &mut bool,
    f: &ZFilter,
    speed: f64,
    dir: f64,
    filtered: bool,
) -> (f64, f64) {
    let (wx, wy) = (speed * dir.cos(), speed * dir.sin());
    if !filtered {
        return (wx, wy);
    }
    if !*started {
        filt[0].settle(f, wx);
        filt[1].settle(f, wy);
        *started = true;
    }
    (filt[0].step(f, wx), filt[1].step(f, wy))
}

/// The controller: its data and filters.
pub struct Controller {
    /// Data set.
    pub data: ControllerData,
    pos_filter: ZFilter,
    head_filter: ZFilter,
    wind_filter: ZFilter,
    /// The filter of `filter_bypass` (made once, not per sample).
    identity: ZFilter,
}

pub use dp_math::wrap;

impl Controller {
    /// Build from the data set.
    pub fn new(data: ControllerData) -> Controller {
        Controller {
            pos_filter: data.filter("position"),
            head_filter: data.filter("heading"),
            wind_filter: data.filter("wind"),
            identity: ZFilter::identity(),
            data,
        }
    }

    /// The filter on position errors.
    pub fn position_filter(&self) -> &ZFilter {
        &self.pos_filter
    }

    /// The filter on the heading error.
    pub fn heading_filter(&self) -> &ZFilter {
        &self.head_filter
    }

    /// The data set.
    pub fn data(&self) -> &ControllerData {
        &self.data
    }

    /// Wind force and moment from the controller's coefficient tables, for
    /// a relative wind of speed `v` travelling at `dir` off the bow.
    pub fn wind_estimate(&self, v: f64, dir: f64) -> [f64; 3] {
        self.data.wind_loads.estimate(v, dir)
    }

    /// The position and heading errors (reference minus actual), x and y in
    /// ship axes.
    pub fn errors(&self, p: &Params, i: &Inputs) -> [f64; 3] {
        errors(p.transponder, i.pos, i.heading, i.reference)
    }

    /// One sample: inputs in, held outputs updated.
    pub fn sample(&self, st: &mut State, p: &Params, i: &Inputs) {
        let t = p.period;
        let err = self.errors(p, i);
        let mut ef = [0.0; 3];
        for k in 0..3 {
            let f = if p.filter_bypass {
                &self.identity
            } else if k < 2 {
                &self.pos_filter
            } else {
                &self.head_filter
            };
            ef[k] = st.filt[k].step(f, err[k]);
        }
        let zx = p.x.zone(ef[0]);
        let zy = p.y.zone(ef[1]);
        let gx = p.x.gains(zx);
        let gy = p.y.gains(zy);
        let u = [
            st.pid[0].step(gx, t, ef[0], p.x.transfer_time),
            st.pid[1].step(gy, t, ef[1], p.y.transfer_time),
            st.pid[2].step(p.psi, t, ef[2], 0.0),
        ];

        // Wind feed-forward on the (optionally filtered) relative wind vector.
        let (fx, fy) = wind_vector(
            &mut st.wind_filt,
            &mut st.wind_started,
            &self.wind_filter,
            i.wind_speed,
            i.wind_dir,
            p.ff_filter,
        );
        let ff = if p.ff_on {
            let est = self.wind_estimate((fx * fx + fy * fy).sqrt(), fy.atan2(fx));
            est.map(|f| p.ff_gain * f)
        } else {
            [0.0; 3]
        };
        let demand = [u[0] + ff[0], u[1] + ff[1], u[2] + ff[2]];
        let units = effective_units(&self.data.unit, p.thrust_loss);
        let a: Allocation = allocate(&units, &p.avail, demand, p.hp_on);
        // Anti-windup: where the propulsors could not give the demand, the
        // integral does not grow further that way.
        for ((pid, d), got) in st.pid.iter_mut().zip(demand).zip(a.achieved) {
            let excess = d - got;
            if excess.abs() > 1e-9 * d.abs().max(1.0) {
                pid.saturated(excess);
            }
        }
        let tp = &self.data.thrust_pitch;
        let mut pitch = [0.0; UNITS];
        for (k, un) in units.iter().enumerate() {
            pitch[k] = if p.avail[k] {
                pitch_for(un, &tp.pd, &tp.thrust_fraction, a.thrust[k])
            } else {
                0.0
            };
        }
        st.out = Outputs {
            pitch,
            demand,
            ff,
            err,
            err_filt: ef,
            zone: [zx, zy],
            gains: [[gx.k, gx.ti, gx.td], [gy.k, gy.ti, gy.td]],
            hp_active: a.heading_priority,
            saturated: a.saturated,
            thrust: a.thrust,
            achieved: a.achieved,
        };
        st.samples += 1;
    }
}
