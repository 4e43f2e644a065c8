//! The paper's PID in z-form,
//! H_pid(z) = K [1 + (T/2τ_i)(z + 1)/(z − 1) + (τ_d/T)(z − 1)/z],
//! realised as difference equations: P_k = K e_k, D_k = K (τ_d/T)(e_k − e_{k−1}),
//! I_k = I_{k−1} + K (T/2τ_i)(e_k + e_{k−1}). With constant gains it is that
//! transfer function exactly. When the zone changes K or τ_d, the jump in
//! P + D is taken up by a transfer term that then decays with the transfer
//! time, so the demand has no bump and the new zone's gains act in full a
//! little later (and no permanent offset is left behind); when the
//! propulsors saturate, the integral stops (clamping anti-windup).

use serde::{Deserialize, Serialize};

/// Gains of one channel in one zone.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Gains {
    /// K: proportional gain, N per m (N·m per rad for the heading).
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
    i: f64,
    last_inc: f64,
    gains: Option<Gains>,
    u: f64,
    transfer: f64,
}

impl Pid {
    /// One sample: error in, demand out. `transfer_time` (s) is how fast
    /// the demand moves over to new gains after a zone change.
    pub fn step(&mut self, g: Gains, t: f64, e: f64, transfer_time: f64) -> f64 {
        let inc = g.k * t / (2.0 * g.ti) * (e + self.e1);
        self.i += inc;
        self.last_inc = inc;
        self.transfer *= if transfer_time > 0.0 {
            (-t / transfer_time).exp()
        } else {
            0.0
        };
        if let Some(old) = self.gains {
            if old != g {
                let u_old = old.k * e + old.k * old.td / t * (e - self.e1);
                let u_new = g.k * e + g.k * g.td / t * (e - self.e1);
                self.transfer += u_old - u_new;
            }
        }
        self.gains = Some(g);
        self.u = g.k * e + self.i + g.k * g.td / t * (e - self.e1) + self.transfer;
        self.e1 = e;
        self.u
    }
    /// Anti-windup: the propulsors could not give the demand; if this
    /// sample's integration pushed further that way, take it back.
    /// `excess` is demand minus achieved.
    pub fn saturated(&mut self, excess: f64) {
        if excess * self.last_inc > 0.0 {
            self.i -= self.last_inc;
            self.u -= self.last_inc;
            self.last_inc = 0.0;
        }
    }
    /// Current output.
    pub fn output(&self) -> f64 {
        self.u
    }
    /// Integral part.
    pub fn integral(&self) -> f64 {
        self.i
    }
    /// Start with this integral term (a warm start at the equilibrium of
    /// the mean loads: with zero error the output is the integral).
    pub fn set_integral(&mut self, i: f64) {
        self.i = i;
        self.u = i;
    }
}
