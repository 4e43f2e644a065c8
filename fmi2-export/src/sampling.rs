//! The sampling clock of a sampled-data model (the controllers): samples
//! at the instants t0 + j·T, each taken at the first communication point
//! at or after it, the outputs held between (zero-order hold); one
//! warning when the communication points miss the instants.

use serde::{Deserialize, Serialize};

/// Where a sampled model is in its sampling.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SampleClock {
    /// Index of the next sample instant t0 + j·T.
    pub next: u64,
    /// Start time.
    pub t0: f64,
    /// Degraded timing already logged.
    pub degraded_logged: bool,
}

impl SampleClock {
    /// The clock of a model started at `t0`.
    pub fn new(t0: f64) -> SampleClock {
        SampleClock {
            next: 0,
            t0,
            degraded_logged: false,
        }
    }

    /// Whether a sample is due at the communication point `t` (a step of
    /// `h` from it) with period `period`; when it is, the clock moves to
    /// the next instant strictly after `t`. `who` names the model in the
    /// one warning for degraded timing.
    pub fn due(&mut self, t: f64, h: f64, period: f64, ctx: &crate::Context, who: &str) -> bool {
        let eps = 1e-9 * period;
        let tj = self.t0 + self.next as f64 * period;
        if t < tj - eps {
            return false;
        }
        if (t > tj + eps || h > period + eps) && !self.degraded_logged {
            ctx.log.warning(&format!(
                "{who}: communication points do not meet the sampling instants (T = {period} s, step {h} s at t = {t} s): samples are taken at the first communication point at or after each instant; timing is degraded"
            ));
            self.degraded_logged = true;
        }
        self.next = (((t - self.t0) / period + 1e-9).floor() as u64) + 1;
        true
    }
}
