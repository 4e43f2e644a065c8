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
    #[inline]
    pub(super) fn at(&self, deg: f64) -> [f64; 3] {
        let at = self.angle.place(deg);
        let [x, y, n] = &self.c;
        [at.of(|i| x[i]), at.of(|i| y[i]), at.of(|i| n[i])]
    }
}

/// The current at one time: its speed (m/s) and the sine and cosine of the
/// direction it sets towards (earth axes).
#[derive(Clone, Copy, Debug)]
pub(super) struct Current {
    pub(super) speed: f64,
    pub(super) sin: f64,
    pub(super) cos: f64,
}

impl Plant {
    /// The current at time t: the set speed and direction, with their slow
    /// variation when it is on.
    pub(super) fn current(&self, e: &Environment, p: &Params, t: f64) -> Current {
        let (speed, dir) = if p.current_var > 0.0 {
            let sp = p.current_speed * (1.0 + p.current_var * e.current_var[0].value(t)).max(0.0);
            let dir = p.current_dir + p.current_var * e.current_var[1].value(t);
            (sp, dir)
        } else {
            (p.current_speed, p.current_dir)
        };
        let (sin, cos) = dir.sin_cos();
        Current { speed, sin, cos }
    }

    /// The current at each of `times`: evaluated once when it does not
    /// vary (no slow variation), else at each time.
    pub(super) fn currents<const N: usize>(
        &self,
        e: &Environment,
        p: &Params,
        times: [f64; N],
    ) -> [Current; N] {
        if p.current_var > 0.0 {
            times.map(|t| self.current(e, p, t))
        } else {
            [self.current(e, p, times[0]); N]
        }
    }
}

/// The hull's cross-flow strips for the yaw-rate part of the current
/// loads: n strips of length dx = L/n centred at x_i (ascending), and the
/// sums of x_i⁰…x_i³ over the first j strips (j = 0…n), so that the strip
/// sums over any run of strips cost four subtractions.
pub(super) struct Strips {
    pub(super) dx: f64,
    xs: Vec<f64>,
    prefix: Vec<[f64; 4]>,
}

impl Strips {
    /// `n` strips over a hull of length `l` centred on the CoG.
    pub(super) fn new(l: f64, n: usize) -> Strips {
        let dx = l / n as f64;
        let xs: Vec<f64> = (0..n).map(|i| -l / 2.0 + (i as f64 + 0.5) * dx).collect();
        let mut prefix = vec![[0.0; 4]];
        for x in &xs {
            let last = prefix[prefix.len() - 1];
            prefix.push([
                last[0] + 1.0,
                last[1] + x,
                last[2] + x * x,
                last[3] + x * x * x,
            ]);
        }
        Strips { dx, xs, prefix }
    }

    /// The sums Σᵢ (wᵢ|wᵢ| − v|v|) and Σᵢ xᵢ·(wᵢ|wᵢ| − v|v|) over the
    /// strips, wᵢ = v + xᵢ·r the local cross-flow velocity (the yaw rate's
    /// part of the quadratic cross-flow drag: the force and moment less
    /// those of the pure sway v). In closed form: with σ the sign of v, a
    /// strip where wᵢ has σ's sign gives σ(wᵢ² − v²) = σ(2vr·xᵢ + r²xᵢ²),
    /// one on the other side of the flow's zero crossing x = −v/r (a run of
    /// strips at one end of the hull) σ(wᵢ² − v²) − 2σwᵢ²; so both sums are
    /// polynomials in the strips' Σxᵖ over all strips and over that run.
    /// The same sums as strip by strip, to round-off (tested).
    pub(super) fn sums(&self, v: f64, r: f64) -> (f64, f64) {
        let sigma = if v >= 0.0 { 1.0 } else { -1.0 };
        let n = self.xs.len();
        // Strips where σ·w < 0, i.e. x·σr < −|v|: a prefix when σr > 0, a
        // suffix when σr < 0.
        let sr = sigma * r;
        let (a, b) = if sr > 0.0 {
            let cut = -v.abs() / sr;
            (0, self.xs.partition_point(|x| *x < cut))
        } else if sr < 0.0 {
            let cut = -v.abs() / sr;
            (self.xs.partition_point(|x| *x <= cut), n)
        } else {
            (0, 0)
        };
        let all = self.prefix[n];
        let (pa, pb) = (self.prefix[a], self.prefix[b]);
        let o: [f64; 4] = std::array::from_fn(|q| pb[q] - pa[q]);
        let (vr2, r2, v2) = (2.0 * v * r, r * r, v * v);
        let y = sigma * (vr2 * all[1] + r2 * all[2])
            - 2.0 * sigma * (v2 * o[0] + vr2 * o[1] + r2 * o[2]);
        let nn = sigma * (vr2 * all[2] + r2 * all[3])
            - 2.0 * sigma * (v2 * o[1] + vr2 * o[2] + r2 * o[3]);
        (y, nn)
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
            let k = -0.5 * rho * tt * v.current_loads.cross_flow_cd * self.strips.dx;
            let (y, nn) = self.strips.sums(vr, r);
            f[1] += k * y;
            f[2] += k * nn;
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
