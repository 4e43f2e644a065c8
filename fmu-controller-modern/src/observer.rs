//! State estimation: the nonlinear passive observer of Fossen & Strand
//! (1999), "Passive nonlinear observer design for ships using Lyapunov
//! methods: full-scale experiments with a supply vessel", Automatica
//! 35(1):3–16 (also Fossen 2021, Handbook of Marine Craft Hydrodynamics and
//! Motion Control, 2nd ed., ch. 13).
//!
//! Per axis i ∈ {north, east, heading}, with the wave-frequency states ξ,
//! the low-frequency position η̂ (NED), the bias b̂ (NED) and the body
//! velocity ν̂:
//!
//! ```text
//! ỹ   = y − η̂ − C_w ξ̂                      (heading: the smallest signed angle)
//! ξ̂'  = A_w ξ̂ + K1 ỹ                        A_w = [[0, I], [−ω0², −2λω0]], C_w = [0, I]
//! η̂'  = R(y_ψ) ν̂ + K2 ỹ                     K1 = [−2(ζn−λ)ωc/ω0; 2ω0(ζn−λ)], K2 = ωc
//! b̂'  = −b̂/T_b + R(y_ψ) M k3 Rᵀ(y_ψ) ỹ
//! M ν̂' = −D ν̂ + Rᵀ(y_ψ) b̂ + τ + M k4 Rᵀ(y_ψ) ỹ
//! ```
//!
//! τ is the thrust the allocation achieved at the previous sample plus the
//! wind feed-forward's own load estimate (so the bias holds only what no
//! model explains, and a saturated unit does not wind the bias up). The
//! position injections K3 = R M k3 Rᵀ and K4 = M k4 are written in ship
//! axes: they scale with the inertia (the low-frequency error dynamics per
//! axis are s³ + ωc s² + k4 s + k3 for the model's mass) and do not depend
//! on the heading. R uses the measured heading, as Fossen & Strand's proof
//! of global exponential stability does.
//!
//! Dead reckoning: the north and east injections are weighted by `w`
//! (0 on a lost reference, ramping back on re-acquisition) and the north
//! and east bias can be frozen; the heading injection stays.
//!
//! The equations are integrated over each sample with `substeps` classical
//! Runge–Kutta steps, holding y and τ (what the controller sees over the
//! sample).

use dp_math::wrap;
use serde::{Deserialize, Serialize};

/// Observer tuning (one set for all three axes; the gains scale with each
/// axis's mass).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObserverParams {
    /// Wave model peak frequency ω0, rad/s.
    pub w0: f64,
    /// Wave model relative damping λ.
    pub lambda: f64,
    /// Notch damping ζn.
    pub zeta_n: f64,
    /// Cut-off ωc as a multiple of ω0.
    pub wc_ratio: f64,
    /// Velocity injection per unit mass k4, 1/s².
    pub k4: f64,
    /// Bias injection per unit mass k3, 1/s³.
    pub k3: f64,
    /// Bias time constant T_b, s.
    pub t_bias: f64,
    /// Runge–Kutta steps per sample.
    pub substeps: u32,
}

/// The low-frequency model the observer integrates (per axis: surge,
/// sway, yaw).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObserverModel {
    /// Mass with added mass.
    pub mass: [f64; 3],
    /// Linear damping.
    pub damping: [f64; 3],
}

/// The observer's state.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Estimate {
    /// Wave-frequency states: ξ₁ (north, east, heading) then ξ₂ = the
    /// wave-frequency motion estimate.
    pub xi: [f64; 6],
    /// Low-frequency position north, east (m) and heading (rad), NED.
    pub eta: [f64; 3],
    /// Bias force north, east (N) and moment (N·m), NED.
    pub bias: [f64; 3],
    /// Body velocity u, v (m/s), r (rad/s).
    pub nu: [f64; 3],
}

impl Estimate {
    /// The wave-frequency motion estimate C_w ξ̂ (north, east, heading).
    pub fn wave(&self) -> [f64; 3] {
        [self.xi[3], self.xi[4], self.xi[5]]
    }
}

/// What one sample feeds the observer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measurement {
    /// Measured north, east (m) and heading (rad), NED.
    pub y: [f64; 3],
    /// Known force on the ship, body axes: achieved thrust plus the wind
    /// estimate (N, N, N·m).
    pub tau: [f64; 3],
    /// Weight of each axis's injection, 0..1 (dead reckoning: 0 for north
    /// and east).
    pub w: [f64; 3],
    /// The north and east bias held (dead reckoning).
    pub freeze_bias: bool,
}

/// An estimator behind which the passive observer (and an extended Kalman
/// filter, later) sit: one sample in, the estimate advanced by `period`.
pub trait Estimator {
    /// Advance `x` by one sample of length `period` with measurement `m`.
    fn update(&self, x: &mut Estimate, m: &Measurement, period: f64);
}

/// The passive observer: tuning and model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PassiveObserver {
    /// Tuning.
    pub p: ObserverParams,
    /// Model.
    pub model: ObserverModel,
}

fn rot(psi: f64, v: [f64; 3]) -> [f64; 3] {
    let (s, c) = psi.sin_cos();
    [c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]]
}

fn rot_t(psi: f64, v: [f64; 3]) -> [f64; 3] {
    let (s, c) = psi.sin_cos();
    [c * v[0] + s * v[1], -s * v[0] + c * v[1], v[2]]
}

/// R(ψ)·v, body to NED (north, east, heading components).
pub fn body_to_ned(psi: f64, v: [f64; 3]) -> [f64; 3] {
    rot(psi, v)
}

/// Rᵀ(ψ)·v, NED to body.
pub fn ned_to_body(psi: f64, v: [f64; 3]) -> [f64; 3] {
    rot_t(psi, v)
}

impl PassiveObserver {
    /// ωc, rad/s.
    pub fn wc(&self) -> f64 {
        self.p.wc_ratio * self.p.w0
    }

    /// The state's time derivative for a held measurement.
    fn deriv(&self, x: &Estimate, m: &Measurement) -> Estimate {
        let p = &self.p;
        let (w0, lam, wc) = (p.w0, p.lambda, self.wc());
        let k1a = -2.0 * (p.zeta_n - lam) * wc / w0;
        let k1b = 2.0 * w0 * (p.zeta_n - lam);
        let psi_m = m.y[2];
        let mut e = [0.0; 3];
        for i in 0..3 {
            let d = m.y[i] - x.eta[i] - x.xi[3 + i];
            e[i] = m.w[i] * if i == 2 { wrap(d) } else { d };
        }
        let mut dx = Estimate::default();
        for i in 0..3 {
            dx.xi[i] = x.xi[3 + i] + k1a * e[i];
            dx.xi[3 + i] = -w0 * w0 * x.xi[i] - 2.0 * lam * w0 * x.xi[3 + i] + k1b * e[i];
        }
        let vel = rot(psi_m, x.nu);
        let eb = rot_t(psi_m, e);
        let mk3 = [0, 1, 2].map(|i| self.model.mass[i] * p.k3 * eb[i]);
        let inj_b = rot(psi_m, mk3);
        let bb = rot_t(psi_m, x.bias);
        for i in 0..3 {
            dx.eta[i] = vel[i] + wc * e[i];
            let frozen = m.freeze_bias && i < 2;
            dx.bias[i] = if frozen {
                0.0
            } else {
                -x.bias[i] / p.t_bias + inj_b[i]
            };
            let mm = self.model.mass[i];
            dx.nu[i] = (-self.model.damping[i] * x.nu[i] + bb[i] + m.tau[i]) / mm + p.k4 * eb[i];
        }
        dx
    }
}

fn axpy(x: &Estimate, a: f64, d: &Estimate) -> Estimate {
    let f = |u: &[f64], v: &[f64], out: &mut [f64]| {
        for ((o, ui), vi) in out.iter_mut().zip(u).zip(v) {
            *o = ui + a * vi;
        }
    };
    let mut y = *x;
    f(&x.xi, &d.xi, &mut y.xi);
    f(&x.eta, &d.eta, &mut y.eta);
    f(&x.bias, &d.bias, &mut y.bias);
    f(&x.nu, &d.nu, &mut y.nu);
    y
}

impl Estimator for PassiveObserver {
    fn update(&self, x: &mut Estimate, m: &Measurement, period: f64) {
        let n = self.p.substeps.max(1);
        let h = period / n as f64;
        for _ in 0..n {
            let k1 = self.deriv(x, m);
            let k2 = self.deriv(&axpy(x, 0.5 * h, &k1), m);
            let k3 = self.deriv(&axpy(x, 0.5 * h, &k2), m);
            let k4 = self.deriv(&axpy(x, h, &k3), m);
            let sum = axpy(&axpy(&axpy(&k1, 2.0, &k2), 2.0, &k3), 1.0, &k4);
            *x = axpy(x, h / 6.0, &sum);
        }
        // Keep the heading estimate within (−π, π] with its wave part
        // (the innovation is an angle difference, so only the sum matters).
        x.eta[2] = wrap(x.eta[2]);
    }
}
