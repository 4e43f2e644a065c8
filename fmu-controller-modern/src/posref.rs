//! Position-reference handling: the acoustic fix's validity, a freeze test
//! and an innovation (jump) test for a reference without a validity signal,
//! dead reckoning on loss and a ramped return on re-acquisition.
//!
//! - Validity: the plant's `sensor.pos_valid` (a real reference system
//!   reports its own status); false is a lost reference at once.
//! - Freeze: the fix bit-for-bit unchanged for longer than `freeze_time`
//!   while the observer believes the ship moves faster than
//!   `freeze_speed` (low-frequency speed plus the wave-frequency motion's
//!   rate). A fix period longer than the controller's sample repeats fixes
//!   legitimately: `freeze_time` must exceed it. With noise-free fixes a
//!   ship at rest gives the same fix twice: the speed condition keeps the
//!   test quiet there (a ship moving at 2 cm/s moves 4 cm in 2 s; no fix
//!   repeats by chance).
//! - Jump: a fix farther than `max_innovation` from the estimate is
//!   rejected (that sample runs without position injection);
//!   `reject_limit` rejections in a row make the reference invalid. While
//!   invalid for that reason, fixes that agree with each other (within
//!   `max_innovation` of the previous one) for `reject_limit` samples are
//!   taken as the reference back, so a wrong estimate cannot lock the
//!   reference out for ever.
//! - Dead reckoning: the observer runs without north/east injection and
//!   with the north/east bias frozen; on re-acquisition the injection
//!   weight ramps from 0 to 1 over `ramp_time`.

use serde::{Deserialize, Serialize};

/// Tuning of the checks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PosrefParams {
    /// A fix unchanged for longer than this is frozen, s (0: no test).
    pub freeze_time: f64,
    /// ... when the ship is estimated to move faster than this, m/s.
    pub freeze_speed: f64,
    /// Largest accepted innovation, m (0: no test).
    pub max_innovation: f64,
    /// Rejections in a row that make the reference invalid.
    pub reject_limit: u32,
    /// Ramp of the position injection on re-acquisition, s.
    pub ramp_time: f64,
}

/// The checks' state.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PosrefState {
    /// Last fix seen (ship axes), and for how long it has stood, s.
    last_fix: Option<[f64; 2]>,
    unchanged_for: f64,
    /// Consecutive rejections, and consistent fixes while rejected.
    rejected_run: u32,
    consistent_run: u32,
    /// Total rejected samples.
    pub rejected: u64,
    /// Dead reckoning on.
    pub dead_reckoning: bool,
    /// Time in dead reckoning, s.
    pub dr_elapsed: f64,
    /// Time since re-acquisition, s (the ramp).
    since_return: f64,
    /// Previous NED fix (for the consistency test while rejected).
    last_ned: Option<[f64; 2]>,
}

/// What the checks decide for one sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Decision {
    /// Weight of the north/east injection, 0..1.
    pub weight: f64,
    /// Bias north/east frozen.
    pub freeze_bias: bool,
}

/// One sample of the checks: `valid_in` the reference's own flag, `fix`
/// the raw fix (ship axes), `ned` the same fix in NED, `innovation` its
/// horizontal distance from the estimate, `speed` the estimated speed,
/// `period` the sample.
#[allow(clippy::too_many_arguments)]
pub fn check(
    st: &mut PosrefState,
    p: &PosrefParams,
    valid_in: bool,
    fix: [f64; 2],
    ned: [f64; 2],
    innovation: f64,
    speed: f64,
    period: f64,
) -> Decision {
    // Freeze test.
    if st.last_fix == Some(fix) {
        st.unchanged_for += period;
    } else {
        st.unchanged_for = 0.0;
    }
    st.last_fix = Some(fix);
    let frozen = p.freeze_time > 0.0 && st.unchanged_for > p.freeze_time && speed > p.freeze_speed;
    // Jump test: not while the injection ramps back after a loss (the
    // estimate is then expected to be off by the drift of the loss).
    let ramping = st.dr_elapsed > 0.0 && st.since_return < p.ramp_time;
    let jump = p.max_innovation > 0.0 && innovation > p.max_innovation && !ramping;
    let consistent = st.last_ned.is_some_and(|q| {
        ((q[0] - ned[0]).powi(2) + (q[1] - ned[1]).powi(2)).sqrt() <= p.max_innovation
    });
    st.last_ned = Some(ned);
    let limit = p.reject_limit.max(1);
    let mut rejected_now = false;
    if jump && valid_in && !frozen {
        if st.rejected_run >= limit {
            // Invalid by rejections: the reference comes back once its
            // fixes agree with each other for reject_limit samples.
            st.consistent_run = if consistent { st.consistent_run + 1 } else { 0 };
            if st.consistent_run >= limit {
                st.rejected_run = 0;
                st.consistent_run = 0;
            } else {
                rejected_now = true;
            }
        } else {
            rejected_now = true;
        }
        if rejected_now {
            st.rejected_run += 1;
            st.rejected += 1;
        }
    } else {
        st.rejected_run = 0;
        st.consistent_run = 0;
    }
    let lost = !valid_in || frozen || st.rejected_run >= limit;
    if lost {
        if !st.dead_reckoning {
            st.dr_elapsed = 0.0;
        }
        st.dead_reckoning = true;
        st.dr_elapsed += period;
        st.since_return = 0.0;
        return Decision {
            weight: 0.0,
            freeze_bias: true,
        };
    }
    if st.dead_reckoning {
        st.dead_reckoning = false;
        st.since_return = 0.0;
    } else {
        st.since_return += period;
    }
    if rejected_now {
        // A single outlier: this sample without position injection, the
        // bias held; not dead reckoning.
        return Decision {
            weight: 0.0,
            freeze_bias: true,
        };
    }
    let ramping = st.dr_elapsed > 0.0 && st.since_return < p.ramp_time;
    let weight = if ramping && p.ramp_time > 0.0 {
        ((st.since_return + period) / p.ramp_time).min(1.0)
    } else {
        1.0
    };
    Decision {
        weight,
        freeze_bias: false,
    }
}
