//! The control law: PD on the observer's estimates with bias and wind
//! feed-forward (Fossen 2021, algorithm 15.2, "MIMO nonlinear PID
//! pole-placement"; bias feed-forward as in Sørensen 2011, "A survey of
//! dynamic positioning control systems", Annual Reviews in Control
//! 35(1):123–136), and a third-order reference filter (Fossen 2021,
//! §12.1.1) for set-point moves.
//!
//! ```text
//! ẽ   = [η̂_N − N_d, η̂_E − E_d, ssa(η̂_ψ − ψ_d)]
//! τ_c = −Kp Rᵀ(η̂_ψ) ẽ − Ki z − Kd (ν̂ − Rᵀ(η̂_ψ) η̇_d) − β Rᵀ(η̂_ψ) b̂ + k_w τ̂_w,   z' = Rᵀ(η̂_ψ) ẽ
//! Kp = M ω_n², Kd = 2 ζ ω_n M, Ki = ki_frac · ω_n · Kp
//! ```
//!
//! The rotation uses the low-frequency heading η̂_ψ, not the gyro, so that
//! the wave-frequency yaw does not modulate the demand. Kd is not reduced
//! by the model damping (the real damping is uncertain by a factor of
//! several).

use crate::observer::{ned_to_body, Estimate};
use dp_math::wrap;
use serde::{Deserialize, Serialize};

/// Control-law tuning per axis (surge, sway, yaw).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LawParams {
    /// Closed-loop natural frequency ω_n, rad/s.
    pub wn: [f64; 3],
    /// Relative damping ζ.
    pub zeta: [f64; 3],
    /// Bias feed-forward β (1: the full bias estimate).
    pub bias_ff: f64,
    /// Integral gain as a fraction of ω_n·Kp (0: none).
    pub ki_frac: f64,
    /// Reference filter on.
    pub ref_filter: bool,
    /// Reference filter natural frequency, rad/s.
    pub ref_wn: f64,
}

/// Gains for a mass.
pub fn gains(p: &LawParams, mass: &[f64; 3]) -> ([f64; 3], [f64; 3], [f64; 3]) {
    let kp: [f64; 3] = std::array::from_fn(|i| mass[i] * p.wn[i] * p.wn[i]);
    let kd: [f64; 3] = std::array::from_fn(|i| 2.0 * p.zeta[i] * p.wn[i] * mass[i]);
    let ki: [f64; 3] = std::array::from_fn(|i| p.ki_frac * p.wn[i] * kp[i]);
    (kp, kd, ki)
}

/// The reference filter's state: desired position/heading, its rate and
/// acceleration (NED), per axis.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RefState {
    /// η_d.
    pub pos: [f64; 3],
    /// η̇_d.
    pub vel: [f64; 3],
    /// η̈_d.
    pub acc: [f64; 3],
}

impl RefState {
    /// At rest at `r`.
    pub fn at(r: [f64; 3]) -> RefState {
        RefState {
            pos: r,
            ..RefState::default()
        }
    }

    /// Advance by `t` towards the set-point `r` (critically damped third
    /// order: (s + ω)³ between r and η_d); off: η_d = r at once.
    pub fn step(&mut self, r: [f64; 3], on: bool, w: f64, t: f64) {
        if !on {
            *self = RefState::at(r);
            return;
        }
        // Heading: move the set-point next to the filter's value first.
        let target = [r[0], r[1], self.pos[2] + wrap(r[2] - self.pos[2])];
        let n = 10;
        let h = t / n as f64;
        for _ in 0..n {
            // Semi-implicit Euler on the jerk, accurate at ω h = 0.0025.
            for i in 0..3 {
                let jerk = w * w * w * (target[i] - self.pos[i])
                    - 3.0 * w * self.acc[i]
                    - 3.0 * w * w * self.vel[i];
                self.acc[i] += h * jerk;
                self.vel[i] += h * self.acc[i];
                self.pos[i] += h * self.vel[i];
            }
        }
        self.pos[2] = wrap(self.pos[2]);
    }
}

/// The law's output, body axes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LawOutput {
    /// PD (and integral) part.
    pub pd: [f64; 3],
    /// Bias feed-forward part.
    pub bias: [f64; 3],
    /// The error ẽ in ship axes (x, y, heading): estimate minus desired.
    pub err_body: [f64; 3],
}

/// τ_c without the wind feed-forward, from the estimate and the desired
/// state; `z` the integral (advanced here by `t` unless `hold`).
pub fn law(
    p: &LawParams,
    mass: &[f64; 3],
    x: &Estimate,
    d: &RefState,
    z: &mut [f64; 3],
    hold: [bool; 3],
    t: f64,
) -> LawOutput {
    let (kp, kd, ki) = gains(p, mass);
    let psi = x.eta[2];
    let e = [
        x.eta[0] - d.pos[0],
        x.eta[1] - d.pos[1],
        wrap(x.eta[2] - d.pos[2]),
    ];
    let eb = ned_to_body(psi, e);
    let vd = ned_to_body(psi, d.vel);
    let bb = ned_to_body(psi, x.bias);
    let mut out = LawOutput {
        err_body: eb,
        ..LawOutput::default()
    };
    for i in 0..3 {
        if p.ki_frac != 0.0 && !hold[i] {
            z[i] += t * eb[i];
        }
        out.pd[i] = -kp[i] * eb[i] - ki[i] * z[i] - kd[i] * (x.nu[i] - vd[i]);
        out.bias[i] = -p.bias_ff * bb[i];
    }
    out
}
