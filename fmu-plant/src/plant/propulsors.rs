//! The propulsors: thrust against pitch, the tunnel servos' on/off valves,
//! and the thrust of a unit at rest.

use super::*;

/// Share of the dead zone by which an open valve stays open past the
/// command's side (hysteresis, so that it does not chatter at the switch).
pub(super) const VALVE_HYSTERESIS: f64 = 0.25;

/// The tunnel servo's stroke rate falls linearly with blade load, to this
/// share less at full pitch when moving further from zero (a hydraulic
/// on/off valve drives the blades against their hydrodynamic load; the
/// paper's servo, section 3.4, runs slower loaded than unloaded). A
/// modelling assumption with no measured source; no test isolates it.
pub(super) const TUNNEL_STROKE_LOAD_SLOWDOWN: f64 = 0.3;

/// The propellers' axial-flow thrust factor 1 − loss·u_r/U_ref is a linear
/// law fitted for inflow from ahead; for flow from astern (u_r < 0) it rises
/// above 1, and is not extrapolated beyond a 50 % gain.
pub(super) const MAX_AXIAL_THRUST_FACTOR: f64 = 1.5;

impl Plant {
    pub(super) fn thrust_fraction(&self, pd: f64) -> f64 {
        self.thrust_tab.0.interp(&self.thrust_tab.1, pd)
    }

    pub(super) fn update_valves(&self, s: &mut State, p: &Params, cmd: &Commands) {
        for (i, un) in self.vessel.propulsor.iter().enumerate() {
            if un.kind != Kind::Tunnel {
                continue;
            }
            let pd = s.x[ix::pitch(i)];
            let c = if p.avail[i] {
                cmd[i].clamp(-un.pd_max, un.pd_max)
            } else {
                pd
            };
            let e = c - pd;
            let v = s.valve[i];
            // After the valve closes the stroke rate decays with the
            // servo's time constant 1/(2ζω_n): the blades coast |q|·τ
            // further. The valve closes when that coast reaches the
            // command, so the pitch comes to rest inside the dead zone (an
            // on-off servo that settles, as the paper's does) instead of
            // overshooting it and hunting.
            let coast = s.x[ix::pitch_rate(i)].abs() / (2.0 * un.servo_zeta * un.servo_wn);
            s.valve[i] = if v == 0 {
                if e.abs() > un.dead_zone {
                    e.signum() as i8
                } else {
                    0
                }
            } else if e * v as f64 <= coast + VALVE_HYSTERESIS * un.dead_zone {
                0
            } else {
                v
            };
        }
    }

    /// The thrust each unit delivers (N, along its axis) on the ship at
    /// rest at heading `psi` with the pitch per unit `pitch` held: the
    /// nominal thrust of the pitch less the losses in `p`'s current and the
    /// interactions between the units (the plant's own thrust model).
    pub fn unit_thrust_at_rest(
        &self,
        s: &State,
        p: &Params,
        psi: f64,
        pitch: &Commands,
    ) -> [f64; UNITS] {
        let x = Self::at_rest(s, psi, pitch);
        let env = self.surroundings(s, p, [0.0; 3]);
        let mut ld = super::motion::Loads::default();
        self.deriv(s, p, &x, pitch, &env, &mut ld);
        ld.unit_thrust
    }
}

impl Plant {
    /// The propulsors' loads (surge, sway force, yaw moment; ship axes) and
    /// each unit's thrust along its axis at the pitch of `x`: the thrust
    /// against pitch with the losses the data set gives (axial inflow on the
    /// propellers, cross flow on the tunnels), the paper's propeller–stern
    /// thruster interaction X_prop(…, T_s) both ways, the limits, and the
    /// side forces of the propellers and tunnels in the relative flow.
    pub(super) fn thrust_loads(
        &self,
        p: &Params,
        x: &[f64; NX],
        ur: f64,
        vr: f64,
        r: f64,
    ) -> ([f64; 3], [f64; UNITS]) {
        let v = &self.vessel;
        let pr = &v.propulsion;
        let mut thrust = [0.0; 3];
        let mut unit_thrust = [0.0; UNITS];
        let units = &v.propulsor;
        let uref = pr.current_ref_speed;
        let mut nominal = [0.0; UNITS];
        // Units of a group usually stand at the same pitch (the same
        // command, the same servo): the previous unit's table value then
        // serves (the same number).
        let mut last: Option<(f64, f64)> = None;
        for (i, un) in units.iter().enumerate() {
            let pd = x[ix::pitch(i)];
            let rel = pd.abs() / un.pd_max;
            let f = match last {
                Some((r, f)) if r.to_bits() == rel.to_bits() => f,
                _ => self.thrust_fraction(rel),
            };
            last = Some((rel, f));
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
                    unit_thrust[i] = t;
                }
                Kind::Tunnel => {
                    let mut t =
                        nominal[i] * (1.0 - pr.tunnel_crossflow_loss * (ur.abs() / uref).min(1.0));
                    // A tunnel is a stern or a bow one (the data set's
                    // layout, checked when it is read).
                    let is_stern = self.stern.contains(&i);
                    let long = if is_stern {
                        pr.stern_longitudinal
                    } else {
                        pr.bow_longitudinal
                    };
                    if is_stern {
                        t *= 1.0 - pr.stern_prop_interaction * prop_mean;
                    }
                    let t = t.clamp(-lim, lim);
                    fy = t;
                    fx = -long * t.abs() * ur / uref;
                    unit_thrust[i] = t;
                }
            }
            thrust[0] += fx;
            thrust[1] += fy;
            thrust[2] += un.x * fy - un.y * fx;
        }
        (thrust, unit_thrust)
    }

    /// The pitch servos' derivatives into `dx`: second order with a rate
    /// limit for the propellers; on-off tunnels with a dead zone (the valve
    /// state is set between steps, [`Plant::update_valves`]) whose stroke
    /// slows as the blades load up.
    pub(super) fn servo_rates(
        &self,
        s: &State,
        p: &Params,
        x: &[f64; NX],
        cmd: &Commands,
        dx: &mut [f64; NX],
    ) {
        let units = &self.vessel.propulsor;
        for (i, un) in units.iter().enumerate() {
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
    }
}
