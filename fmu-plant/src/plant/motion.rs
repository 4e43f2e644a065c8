//! The equations of motion (paper section 3.2 in Fossen's matrix form),
//! their RK4 integration, the acoustic position fixes, and the linearised
//! and static views the studies use (mass and damping matrices, the force
//! at rest).

use super::*;

/// Loads from one evaluation of the equations.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Loads {
    pub(super) thrust: [f64; 3],
    /// The ideal-fluid part of the hydrodynamic loads of the relative flow:
    /// the added-mass Coriolis terms −C_A(ν_r)·ν_r, whose yaw part at
    /// r = 0 is the Munk moment −(a22 − a11)·u_r·v_r.
    pub(super) ideal: [f64; 3],
    pub(super) wind: [f64; 3],
    pub(super) current: [f64; 3],
    pub(super) drift: [f64; 3],
    pub(super) unit_thrust: [f64; UNITS],
    pub(super) wind_true: [f64; 2],
    pub(super) wind_rel: [f64; 2],
}

impl Plant {
    /// Derivatives of the state and the loads at (t, x): the paper's
    /// low-frequency equations of motion (section 3.2),
    ///
    /// ```text
    /// m(u̇ − rv) = X_u̇ u̇ + X_vr vr + X(U, β) + X_wind + X_prop(.., T_s) + X_thr_s(.., T_p) + X_thr_b + X_waves
    /// m(v̇ + ru) = Y_v̇ v̇ + Y_ṙ ṙ + Y(U, β, r) + Y_wind + Y_prop + Y_thr_s + Y_thr_b + Y_waves
    /// I_zz ṙ     = N_ṙ ṙ + N_v̇ v̇ + N(U, β, r) + N_wind + N_prop + N_thr_s + N_thr_b + N_waves
    /// ```
    ///
    /// written in Fossen's matrix form M ν̇_r + C_RB(ν)ν + C_A(ν_r)ν_r = τ
    /// on the velocity relative to the water ν_r = ν − ν_c. Term by term:
    ///
    /// | paper | here |
    /// |---|---|
    /// | m, I_zz; −X_u̇, −Y_v̇, −Y_ṙ, −N_v̇, −N_ṙ | `mass_matrix`: ship.mass, ship.iz; added_mass.a11, a22, a26 = a62, a66 (the left side) |
    /// | m r v, m r u | `crb`: the rigid-body Coriolis terms |
    /// | X_vr v r | `ca[0]` = −(a22 v_r + a26 r) r: the added-mass (Munk) coupling, with the relative sway velocity |
    /// | X(U, β), Y(U, β, r), N(U, β, r) | `ld.current`: the current tables at the drift angle β of the relative flow (cx, cy, cn), the cross-flow strips for the yaw rate, the faded linear damping; plus `ca` (the ideal-fluid Munk moment of the relative flow) |
    /// | X_wind(V_wr, ψ_wr) | `ld.wind`: the wind tables at the relative wind angle γ |
    /// | X_prop((P/D)_p, n_p, U, β, T_s) | the `Kind::Main` units: nominal thrust of the pitch, less the axial inflow loss (U cos β) and the stern thrusters' interaction (`stern_mean` is the paper's T_s as a share of rated thrust); the side force k_p·T·v/U_ref |
    /// | X_thr_s((P/D)_s, n_s, U, β, T_p) | the stern `Kind::Tunnel` units: crossflow loss, the propellers' wash (`prop_mean` is the paper's T_p as a share), the longitudinal force in axial flow |
    /// | X_thr_b((P/D)_b, n_b, U, β) | the bow tunnels: crossflow loss and longitudinal force |
    /// | X_waves(ψ_wa − ψ, S_ζζ) | `drift`: the slowly varying drift by Newman's approximation, F = sign(Σa²D)·|Σ a√|D| e^{iθ}|², held over the step |
    ///
    /// The first-order (wave-frequency) motions are not in these equations:
    /// the paper adds them afterwards (its figure 10), as `wave_frequency`
    /// does for the outputs.
    pub(super) fn deriv(
        &self,
        s: &State,
        p: &Params,
        t: f64,
        x: &[f64; NX],
        cmd: &Commands,
        (drift, wind_e): ([f64; 3], [f64; 2]),
    ) -> ([f64; NX], Loads) {
        let v = &self.vessel;
        let sh = &v.ship;
        let am = &v.added_mass;
        let pr = &v.propulsion;
        let (psi, u, vv, r) = (x[ix::PSI], x[ix::U], x[ix::V], x[ix::R]);
        let (sp, cp) = psi.sin_cos();
        let (vc, dc) = self.current_at(s, p, t);
        let uc = vc * (dc - psi).cos();
        let vcb = vc * (dc - psi).sin();
        let (ur, vr) = (u - uc, vv - vcb);
        let mut ld = Loads {
            drift,
            ..Default::default()
        };

        // Hydrodynamic current loads from the tables, plus the yaw-rate part
        // by cross-flow strips and the linear low-speed damping.
        let (l, tt, rho) = (sh.length, sh.draft, sh.rho_water);
        let uu2 = ur * ur + vr * vr;
        if uu2 > 0.0 {
            let beta = vr.atan2(ur).to_degrees();
            let sg = beta.signum();
            let b = beta.abs();
            let q = 0.5 * rho * uu2;
            ld.current[0] += q * l * tt * interp(&self.cur.beta, &self.cur.cx, b);
            ld.current[1] += q * l * tt * sg * interp(&self.cur.beta, &self.cur.cy, b);
            ld.current[2] += q * l * l * tt * sg * interp(&self.cur.beta, &self.cur.cn, b);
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
            ld.current[1] += y;
            ld.current[2] += nn;
        }
        let dm = &v.damping.linear;
        let fade = 1.0 / (1.0 + uu2 / (v.damping.fade_speed * v.damping.fade_speed));
        let nr = [ur, vr, r];
        for (c, row) in ld.current.iter_mut().zip(dm.iter()) {
            *c -= fade * (row[0] * nr[0] + row[1] * nr[1] + row[2] * nr[2]);
        }

        // Wind loads on the relative wind.
        let uw = cp * wind_e[0] + sp * wind_e[1];
        let vw = -sp * wind_e[0] + cp * wind_e[1];
        let (urw, vrw) = (u - uw, vv - vw);
        let vr2 = urw * urw + vrw * vrw;
        ld.wind_true = wind_e;
        ld.wind_rel = [vr2.sqrt(), (-vrw).atan2(-urw)];
        if vr2 > 0.0 {
            let wl = &v.wind_loads;
            let gamma = -(vrw.atan2(urw)).to_degrees();
            let sg = gamma.signum();
            let g = gamma.abs();
            let q = 0.5 * sh.rho_air * vr2;
            ld.wind[0] = q * wl.frontal_area * interp(&self.wind_tab[0], &self.wind_tab[1], g);
            ld.wind[1] = q * wl.lateral_area * sg * interp(&self.wind_tab[0], &self.wind_tab[2], g);
            ld.wind[2] = q
                * wl.lateral_area
                * wl.length
                * sg
                * interp(&self.wind_tab[0], &self.wind_tab[3], g);
        }

        // Propulsors.
        let mut dx = [0.0; NX];
        let units = &v.propulsor;
        let uref = pr.current_ref_speed;
        let mut nominal = [0.0; UNITS];
        for (i, un) in units.iter().enumerate() {
            let pd = x[ix::pitch(i)];
            let f = self.thrust_fraction(pd.abs() / un.pd_max);
            let t_nom = un.max_thrust * f * if pd < 0.0 { -un.reverse_ratio } else { 1.0 };
            nominal[i] = if p.avail[i] { t_nom } else { 0.0 };
        }
        // Mean load of a group: |nominal thrust| over rated thrust, summed.
        let mean_load = |g: &[usize]| {
            g.iter().map(|&i| nominal[i].abs()).sum::<f64>()
                / g.iter().map(|&i| units[i].max_thrust).sum::<f64>()
        };
        let prop_mean = mean_load(&self.props);
        let stern_mean = mean_load(&self.stern);
        for (i, un) in units.iter().enumerate() {
            let lim = p.limit[i] * un.max_thrust;
            let (fx, fy);
            match un.kind {
                Kind::Main => {
                    let mut t = nominal[i]
                        * (1.0 - pr.prop_axial_loss * ur / uref)
                            .clamp(0.0, MAX_AXIAL_THRUST_FACTOR);
                    t *= 1.0 - pr.prop_stern_interaction * stern_mean;
                    let t = t.clamp(-lim, lim);
                    let kp = pr.prop_lateral_low_pitch
                        + (pr.prop_lateral_high_pitch - pr.prop_lateral_low_pitch)
                            * (x[ix::pitch(i)].abs() / un.pd_max).min(1.0);
                    let vloc = vr + un.x * r;
                    fx = t;
                    fy = -kp * t.abs() * vloc / uref;
                    ld.unit_thrust[i] = t;
                }
                Kind::Tunnel => {
                    let mut t =
                        nominal[i] * (1.0 - pr.tunnel_crossflow_loss * (ur.abs() / uref).min(1.0));
                    let long = if un.name.starts_with("bow") {
                        pr.bow_longitudinal
                    } else {
                        pr.stern_longitudinal
                    };
                    if un.name.starts_with("stern") {
                        t *= 1.0 - pr.stern_prop_interaction * prop_mean;
                    }
                    let t = t.clamp(-lim, lim);
                    fy = t;
                    fx = -long * t.abs() * ur / uref;
                    ld.unit_thrust[i] = t;
                }
            }
            ld.thrust[0] += fx;
            ld.thrust[1] += fy;
            ld.thrust[2] += un.x * fy - un.y * fx;

            // Pitch servo: second order with a rate limit; tunnels on-off
            // with a dead zone (the valve state is set between steps).
            let (pd, q) = (x[ix::pitch(i)], x[ix::pitch_rate(i)]);
            let c = if p.avail[i] {
                cmd[i].clamp(-un.pd_max, un.pd_max)
            } else {
                pd
            };
            let rate = un.rate_limit;
            match un.kind {
                Kind::Main => {
                    dx[ix::pitch(i)] = q.clamp(-rate, rate);
                    dx[ix::pitch_rate(i)] = un.servo_wn * un.servo_wn * (c - pd)
                        - 2.0 * un.servo_zeta * un.servo_wn * q;
                }
                Kind::Tunnel => {
                    let valve = s.valve[i] as f64;
                    // Load correction: the stroke slows as the blades load up.
                    let load = if valve * pd > 0.0 {
                        1.0 - TUNNEL_STROKE_LOAD_SLOWDOWN * (pd.abs() / un.pd_max)
                    } else {
                        1.0
                    };
                    let target = valve * rate * load;
                    dx[ix::pitch(i)] = q;
                    dx[ix::pitch_rate(i)] = 2.0 * un.servo_zeta * un.servo_wn * (target - q);
                }
            }
        }

        // Equations of motion (Fossen's form in relative velocities; with a
        // constant earth-fixed current ν̇_c = (r v_c, −r u_c, 0)). The
        // paper's terms: see the table in this function's documentation.
        let m = sh.mass;
        let tau = [
            ld.thrust[0] + ld.wind[0] + ld.current[0] + ld.drift[0],
            ld.thrust[1] + ld.wind[1] + ld.current[1] + ld.drift[1],
            ld.thrust[2] + ld.wind[2] + ld.current[2] + ld.drift[2],
        ];
        let crb = [-m * r * vv, m * r * u, 0.0];
        let ca = [
            -(am.a22 * vr + am.a26 * r) * r,
            am.a11 * ur * r,
            (am.a22 * vr + am.a26 * r) * ur - am.a11 * ur * vr,
        ];
        ld.ideal = [-ca[0], -ca[1], -ca[2]];
        let nuc_dot = [r * vcb, -r * uc, 0.0];
        let ma_nuc = [
            am.a11 * nuc_dot[0],
            am.a22 * nuc_dot[1] + am.a26 * nuc_dot[2],
            am.a62 * nuc_dot[1] + am.a66 * nuc_dot[2],
        ];
        let rhs = [
            tau[0] - crb[0] - ca[0] + ma_nuc[0],
            tau[1] - crb[1] - ca[1] + ma_nuc[1],
            tau[2] - crb[2] - ca[2] + ma_nuc[2],
        ];
        for i in 0..3 {
            dx[ix::U + i] =
                self.minv[i][0] * rhs[0] + self.minv[i][1] * rhs[1] + self.minv[i][2] * rhs[2];
        }
        dx[ix::NORTH] = u * cp - vv * sp;
        dx[ix::EAST] = u * sp + vv * cp;
        dx[ix::PSI] = r;
        (dx, ld)
    }

    /// One RK4 step of length h from s.t. The environment of the stages:
    /// the drift force once per step (at its midpoint, with the step's
    /// starting heading: its fastest content turns by a few per cent of a
    /// cycle in a step, so the midpoint value is the step's mean to second
    /// order), the wind (with its gusts) at each stage's time, from the
    /// phasors on the half-step grid (t, t + h/2, t + h), which the stages
    /// share: stages 2 and 3 use the same environment, as RK4 evaluates
    /// both at the midpoint.
    pub(super) fn rk4(&self, s: &mut State, p: &Params, cmd: &Commands, h: f64) {
        let t = s.t;
        let tm = t + 0.5 * h;
        let te = t + h;
        // The slowly varying drift once per step, at its midpoint with the
        // heading of its start: its fastest content (difference frequencies
        // up to ω_max − ω_min) turns by a few per cent of a cycle in a step,
        // so the midpoint value is the step's mean to second order; the
        // wind, with its gusts, is taken at each stage.
        // (The phasors are asked for in time order, t before t + h/2: the
        // half-step grid advances by rotation, and a restored state must
        // take the same path as an uninterrupted run, bit for bit.)
        let x0 = s.x;
        let w1 = self.wind_at(s, p, t);
        let drift = self.drift(s, tm, x0[2], p);
        s.drift_step = drift;
        let env = |tt: f64, s: &State| (drift, self.wind_at(s, p, tt));
        let (k1, _) = self.deriv(s, p, t, &x0, cmd, (drift, w1));
        let mut x = x0;
        for i in 0..NX {
            x[i] = x0[i] + 0.5 * h * k1[i];
        }
        let (d2, w2) = env(tm, s);
        let (k2, _) = self.deriv(s, p, tm, &x, cmd, (d2, w2));
        for i in 0..NX {
            x[i] = x0[i] + 0.5 * h * k2[i];
        }
        let (k3, _) = self.deriv(s, p, tm, &x, cmd, (d2, w2));
        for i in 0..NX {
            x[i] = x0[i] + h * k3[i];
        }
        let (d4, w4) = env(te, s);
        let (k4, _) = self.deriv(s, p, te, &x, cmd, (d4, w4));
        for i in 0..NX {
            s.x[i] = x0[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        // Rate limit of the continuous servos holds the state too; the
        // blades stop at ±pd_max (the hub's mechanical stop): there the
        // stroke rate outwards is zero.
        for (i, un) in self.vessel.propulsor.iter().enumerate() {
            let q = s.x[ix::pitch_rate(i)].clamp(-un.rate_limit, un.rate_limit);
            let pd = s.x[ix::pitch(i)];
            if pd.abs() >= un.pd_max {
                s.x[ix::pitch(i)] = pd.clamp(-un.pd_max, un.pd_max);
                s.x[ix::pitch_rate(i)] = if q * pd > 0.0 { 0.0 } else { q };
            } else {
                s.x[ix::pitch_rate(i)] = q;
            }
        }
    }

    pub(super) fn acoustic_fix(&self, s: &mut State, p: &Params) {
        let t = s.t;
        let (wf, _) = self.wave_frequency(s, p, t, s.x[ix::PSI]);
        let psi = s.x[ix::PSI] + wf[2];
        let (sp, cp) = s.x[ix::PSI].sin_cos();
        let n = s.x[ix::NORTH] + cp * wf[0] - sp * wf[1] - p.transponder[0];
        let e = s.x[ix::EAST] + sp * wf[0] + cp * wf[1] - p.transponder[1];
        let (sp, cp) = psi.sin_cos();
        let idx = (s.k / self.acoustic_every) * 2;
        s.held_pos = [
            cp * n + sp * e + p.acoustic_noise * noise(p.seed, stream::ACOUSTIC, idx),
            -sp * n + cp * e + p.acoustic_noise * noise(p.seed, stream::ACOUSTIC, idx + 1),
        ];
        s.last_fix = t;
    }

    /// The state vector of the ship at rest at heading `psi` with the
    /// servos standing at `pitch`.
    pub(super) fn at_rest(s: &State, psi: f64, pitch: &Commands) -> [f64; NX] {
        let mut x = s.x;
        x[ix::PSI] = psi;
        x[ix::U] = 0.0;
        x[ix::V] = 0.0;
        x[ix::R] = 0.0;
        for (i, pd) in pitch.iter().enumerate() {
            x[ix::pitch(i)] = *pd;
            x[ix::pitch_rate(i)] = 0.0;
        }
        x
    }

    /// The generalised force M ν̇ (N, N, N·m, ship axes) on the ship at
    /// rest (ν = 0) at heading `psi` with the pitch per unit `pitch` held:
    /// the wind of the state's time (the mean wind when the gusts are
    /// off), the current, the given `drift` force, and the propulsors'
    /// thrust with its losses and side forces, all by the plant's own
    /// equations of motion. Zero at an equilibrium.
    pub fn force_at_rest(
        &self,
        s: &State,
        p: &Params,
        psi: f64,
        pitch: &Commands,
        drift: [f64; 3],
    ) -> [f64; 3] {
        let x = Self::at_rest(s, psi, pitch);
        let wind = self.wind_at(s, p, s.t);
        let (dx, _) = self.deriv(s, p, s.t, &x, pitch, (drift, wind));
        let m = self.mass_matrix();
        let mut f = [0.0; 3];
        for (fi, row) in f.iter_mut().zip(m.iter()) {
            *fi = row[0] * dx[ix::U] + row[1] * dx[ix::V] + row[2] * dx[ix::R];
        }
        f
    }

    /// The low-frequency mass matrix M = M_RB + M_A (surge, sway, yaw).
    pub fn mass_matrix(&self) -> [[f64; 3]; 3] {
        mass_matrix(&self.vessel)
    }

    /// Linear damping of the low-frequency motion at the state `s`: D =
    /// −∂(M ν̇)/∂ν by central differences of the very equations of motion
    /// the plant integrates (current loads on the relative flow, wind on
    /// the relative wind, propulsor side forces and thrust losses,
    /// Coriolis and Munk terms), with the pitch of `s`, the commands `cmd`
    /// and the wind of the state's time (the mean wind when the gusts are
    /// off). The drift force does not depend on ν and drops out. Rows:
    /// surge, sway, yaw force; columns: u, v, r.
    pub fn damping_matrix(&self, s: &State, p: &Params, cmd: &Commands) -> [[f64; 3]; 3] {
        let m = self.mass_matrix();
        let wind = self.wind_at(s, p, s.t);
        let env = ([0.0; 3], wind);
        let steps = [1e-3, 1e-3, 1e-5];
        let mut d = [[0.0; 3]; 3];
        for (j, h) in steps.iter().enumerate() {
            let (mut xp, mut xm) = (s.x, s.x);
            xp[ix::U + j] += h;
            xm[ix::U + j] -= h;
            let (fp, _) = self.deriv(s, p, s.t, &xp, cmd, env);
            let (fm, _) = self.deriv(s, p, s.t, &xm, cmd, env);
            for (i, row) in m.iter().enumerate() {
                let dnu: f64 = (0..3)
                    .map(|k| row[k] * (fp[ix::U + k] - fm[ix::U + k]) / (2.0 * h))
                    .sum();
                d[i][j] = -dnu;
            }
        }
        d
    }
}
