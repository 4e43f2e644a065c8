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
        interp(&self.thrust_tab.0, &self.thrust_tab.1, pd)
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
        let wind = self.wind_at(s, p, s.t);
        self.deriv(s, p, s.t, &x, pitch, ([0.0; 3], wind))
            .1
            .unit_thrust
    }
}
