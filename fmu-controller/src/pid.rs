//! The paper's PID in z-form,
//! H_pid(z) = K [1 + (T/2τ_i)(z + 1)/(z − 1) + (τ_d/T)(z − 1)/z],
//! realised in velocity (incremental) form: with constant gains it is that
//! transfer function exactly; when the zone changes K and τ_d, only the
//! increments change, so the demand has no bump; and the output can be
//! re-conditioned to what the propulsors achieved (anti-windup).

use serde::{Deserialize, Serialize};

/// Gains of one channel in one zone.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Gains {
    /// K.
    pub k: f64,
    /// τ_i, s.
    pub ti: f64,
    /// τ_d, s.
    pub td: f64,
}

/// PID state.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Pid {
    e1: f64,
    e2: f64,
    u: f64,
    started: u8,
}

impl Pid {
    /// One sample: error in, demand out.
    pub fn step(&mut self, g: Gains, t: f64, e: f64) -> f64 {
        // Before two past errors exist they are zero (the impulse response
        // of the transfer function starts from rest).
        let a = t / (2.0 * g.ti);
        let b = g.td / t;
        let du = g.k * ((e - self.e1) + a * (e + self.e1) + b * (e - 2.0 * self.e1 + self.e2));
        self.u += du;
        self.e2 = self.e1;
        self.e1 = e;
        self.started = self.started.saturating_add(1);
        self.u
    }
    /// Set the output to what was achieved (conditioning anti-windup).
    pub fn condition(&mut self, u: f64) {
        self.u = u;
    }
    /// Current output.
    pub fn output(&self) -> f64 {
        self.u
    }
}
