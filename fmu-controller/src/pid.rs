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

#[cfg(test)]
mod tests {
    use super::*;

    const G: Gains = Gains {
        k: 2.0,
        ti: 10.0,
        td: 4.0,
    };

    /// With constant gains the difference equations are the paper's
    /// H_pid(z): the response to a unit step is K (1 + τ_d/T) at the first
    /// sample, then K [1 + (T/2τ_i)(2k + 1)] (the trapezoidal integral).
    #[test]
    fn the_step_response_is_the_papers_z_transfer_function() {
        let t = 0.5;
        let mut p = Pid::default();
        let u0 = p.step(G, t, 1.0, 0.0);
        assert!(
            (u0 - G.k * (1.0 + G.td / t + t / (2.0 * G.ti))).abs() < 1e-12,
            "{u0}"
        );
        for k in 1..100 {
            let u = p.step(G, t, 1.0, 0.0);
            let want = G.k * (1.0 + t / (2.0 * G.ti) * (2 * k + 1) as f64);
            assert!((u - want).abs() < 1e-9, "k = {k}: {u} vs {want}");
        }
    }

    /// A zone change does not bump the demand: the P + D jump goes into the
    /// transfer term, which then decays with the transfer time.
    #[test]
    fn a_gain_change_is_bumpless() {
        let t = 0.5;
        let mut p = Pid::default();
        for _ in 0..10 {
            p.step(G, t, 0.8, 20.0);
        }
        let before = p.output();
        let g2 = Gains { k: 4.0, ..G };
        let after = p.step(g2, t, 0.8, 20.0);
        // Only the integral's own increment moves it.
        let inc = g2.k * t / (2.0 * g2.ti) * 1.6;
        assert!((after - before - inc).abs() < 1e-9, "{before} -> {after}");
        for _ in 0..400 {
            p.step(g2, t, 0.8, 20.0);
        }
        // 200 s later (10 transfer times) the new gains act in full.
        let settled = g2.k * 0.8 + p.integral();
        assert!((p.output() - settled).abs() < 1e-4 * settled.abs());
    }

    /// Clamping anti-windup: a saturated sample takes back its own
    /// integration when it pushed further into saturation, and only then.
    #[test]
    fn saturation_stops_the_integral() {
        let t = 0.5;
        let mut p = Pid::default();
        p.step(G, t, 1.0, 0.0);
        let i = p.integral();
        p.step(G, t, 1.0, 0.0);
        p.saturated(5.0); // demand above what was achieved, integral rising
        assert!((p.integral() - i).abs() < 1e-15, "{} vs {i}", p.integral());
        p.step(G, t, 1.0, 0.0);
        p.saturated(-5.0); // the other way: the integral may keep rising
        assert!(p.integral() > i);
    }
}
