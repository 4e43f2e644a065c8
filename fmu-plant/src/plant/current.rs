//! The current: its tables and the slow variation of speed and direction.

use super::*;

/// Harmonics of the slow current variation (speed and direction each),
/// over [`CURRENT_BAND`] × 1/τ: the first-order spectrum's corner 1/τ sits
/// mid-band, two decades wide (0.1/τ to 10/τ).
pub(super) const CURRENT_HARMONICS: usize = 30;

/// The current variation's band in units of 1/τ (τ = `env.current_tau`).
pub(super) const CURRENT_BAND: (f64, f64) = (0.1, 10.0);

/// Three load coefficients (surge, sway, yaw) tabulated on one grid of
/// angles: the current's against the drift angle β, the wind's against the
/// relative wind angle γ (degrees, 0–180).
pub(super) struct CoefTables {
    pub(super) angle: dp_math::Grid,
    pub(super) c: [Vec<f64>; 3],
}

impl CoefTables {
    pub(super) fn new(angle_deg: &[f64], cx: &[f64], cy: &[f64], cn: &[f64]) -> CoefTables {
        CoefTables {
            angle: dp_math::Grid::new(angle_deg),
            c: [cx.to_vec(), cy.to_vec(), cn.to_vec()],
        }
    }

    /// The three coefficients at `deg`.
    pub(super) fn at(&self, deg: f64) -> [f64; 3] {
        let [x, y, n] = &self.c;
        self.angle.interp_many([x, y, n], deg)
    }
}

impl Plant {
    pub(super) fn current_at(&self, e: &Environment, p: &Params, t: f64) -> (f64, f64) {
        if p.current_var > 0.0 {
            let sp = p.current_speed * (1.0 + p.current_var * e.current_var[0].value(t)).max(0.0);
            let dir = p.current_dir + p.current_var * e.current_var[1].value(t);
            (sp, dir)
        } else {
            (p.current_speed, p.current_dir)
        }
    }
}

impl Plant {
    /// The hydrodynamic loads of the flow relative to the hull (surge,
    /// sway force, yaw moment; ship axes): the current tables X(U, β),
    /// Y(U, β), N(U, β) at the relative speed and angle, the yaw-rate part
    /// by cross-flow strips, and the linear low-speed damping faded out with
    /// speed. The paper's X_vr·v_r and X(U, β) terms (motion.rs's table).
    pub(super) fn current_loads(&self, ur: f64, vr: f64, r: f64) -> [f64; 3] {
        let v = &self.vessel;
        let sh = &v.ship;
        let mut f = [0.0; 3];
        let (l, tt, rho) = (sh.length, sh.draft, sh.rho_water);
        let uu2 = ur * ur + vr * vr;
        if uu2 > 0.0 {
            let beta = vr.atan2(ur).to_degrees();
            let sg = beta.signum();
            let b = beta.abs();
            let q = 0.5 * rho * uu2;
            let [cx, cy, cn] = self.cur.at(b);
            f[0] += q * l * tt * cx;
            f[1] += q * l * tt * sg * cy;
            f[2] += q * l * l * tt * sg * cn;
        }
        if r != 0.0 {
            let n = v.current_loads.strips;
            let dx = l / n as f64;
            let k = -0.5 * rho * tt * v.current_loads.cross_flow_cd * dx;
            let base = vr.abs() * vr;
            let (mut y, mut nn) = (0.0, 0.0);
            for i in 0..n {
                let xs = -l / 2.0 + (i as f64 + 0.5) * dx;
                let w = vr + xs * r;
                let dq = w.abs() * w - base;
                y += k * dq;
                nn += k * xs * dq;
            }
            f[1] += y;
            f[2] += nn;
        }
        let dm = &v.damping.linear;
        let fade = 1.0 / (1.0 + uu2 / (v.damping.fade_speed * v.damping.fade_speed));
        let nr = [ur, vr, r];
        for (c, row) in f.iter_mut().zip(dm.iter()) {
            *c -= fade * (row[0] * nr[0] + row[1] * nr[1] + row[2] * nr[2]);
        }

        f
    }
}
