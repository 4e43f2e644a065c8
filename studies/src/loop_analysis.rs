//! The controller design analysis of the paper's section 2.5.1, per
//! channel (x, y, heading) and per zone (A, B, C).
//!
//! The loop, for one channel with the others held (the channels couple only
//! through the sway–yaw added mass and the current's cross terms, which the
//! per-channel analysis leaves out, as the paper's does):
//!
//! ```text
//!  e_k ─► F(z) ─► PID(z) ─► z⁻¹ ─► ZOH ─► servo(s) ─► g ─► 1/(m s² + d s) ─► position
//!  (wave filter)  (zone gains) (one-sample       (pitch, and the    (mass with added mass,
//!                              computation delay) thrust–pitch map,  damping linearised at
//!                                                 inverted exactly)  the operating point)
//! ```
//!
//! - `F(z)`, `PID(z)`: the controller's own filter coefficients and its
//!   PID in the paper's z-form, K[1 + (T/2τ_i)(z+1)/(z−1) + (τ_d/T)(z−1)/z]
//!   (`dp_controller::pid`).
//! - `z⁻¹` and the zero-order hold: the controller samples at t_k and its
//!   command acts from t_{k+1} for one period (how the master steps it).
//! - The servo: the plant's second-order pitch servo (ω_n, ζ of the
//!   vessel data). The tunnels' on-off servo with its dead zone is taken
//!   as that linear servo; the dead zone adds a small limit cycle, not a
//!   phase lag of its own at the loop's frequencies.
//! - `g`: thrust delivered per thrust the allocation asks for, (1 − loss
//!   of the plant)/(1 − loss allowance of the allocation) at the operating
//!   point: 1 when the allowance matches (the warm start sets it so).
//! - `m`, `d`: the plant's mass matrix (rigid body plus added mass) and
//!   the damping −∂τ/∂ν of its own force code (current, wind, propulsor
//!   side forces) at the ship at rest in the scenario's mean weather. The
//!   quadratic current drag, linearised about the current, is what damps
//!   the real loop: without it (`d` = 0) the margins are those of the
//!   paper's undamped design model.
//!
//! Open loop L(jω) = C(e^{jωT})·(1 − e^{−jωT})/(jωT)·P(jω), exact for the
//! sampled loop up to aliasing (the loop's frequencies are far below the
//! Nyquist frequency π/T). The closed-loop roots and the gain margins are
//! computed exactly, from the discretised plant (matrix exponential) and
//! the controller's difference equations.

use nalgebra::{Complex, DMatrix};

/// One channel of the loop, ready to analyse.
#[derive(Clone, Debug)]
pub struct Loop {
    /// Sampling period T, s.
    pub period: f64,
    /// Wave filter, powers of z⁻¹ (b, a with a_0 = 1).
    pub filter: (Vec<f64>, Vec<f64>),
    /// PID gain K (N/m or N·m/rad).
    pub k: f64,
    /// Integral time τ_i, s.
    pub ti: f64,
    /// Derivative time τ_d, s.
    pub td: f64,
    /// Servo natural frequency, rad/s.
    pub servo_wn: f64,
    /// Servo damping ratio.
    pub servo_zeta: f64,
    /// Thrust delivered per thrust asked for.
    pub thrust_gain: f64,
    /// Mass with added mass, kg (kg·m² for heading).
    pub mass: f64,
    /// Linear damping, N·s/m (N·m·s/rad).
    pub damping: f64,
    /// Another controller in place of the filter and PID: u = (num/den) e
    /// in powers of z⁻¹ (e = reference − position), the one-sample delay
    /// not included (dp_controller_modern's observer and law,
    /// `observer_design`); with K scaled by the factor on num.
    pub custom: Option<(Vec<f64>, Vec<f64>)>,
}

/// Stability margins of a loop.
#[derive(Clone, Debug, PartialEq)]
pub struct Margins {
    /// Gain crossover |L| = 1, rad/s.
    pub crossover: f64,
    /// Phase margin at the crossover, deg.
    pub phase_margin: f64,
    /// Factor on K that makes the loop unstable upwards (exact), and
    /// the frequency of the oscillation there, rad/s.
    pub gain_up: Option<(f64, f64)>,
    /// Factor below 1 on K under which the loop is unstable (exact); the
    /// oscillation's frequency there.
    pub gain_down: Option<(f64, f64)>,
    /// Largest |S| = |1/(1 + L)| and its frequency.
    pub sensitivity_peak: (f64, f64),
    /// Closed-loop roots of the defaults.
    pub poles: Vec<Pole>,
    /// All closed-loop roots inside the unit circle.
    pub stable: bool,
}

/// A closed-loop root, z and its continuous equivalent s = ln z / T.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pole {
    /// |z|.
    pub z_abs: f64,
    /// Natural frequency |s|, rad/s.
    pub wn: f64,
    /// Damping ratio −Re s/|s|.
    pub zeta: f64,
}

fn polymul(a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut c = vec![0.0; a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            c[i + j] += x * y;
        }
    }
    c
}

fn eval_zinv(c: &[f64], zinv: Complex<f64>) -> Complex<f64> {
    // Horner in z⁻¹.
    c.iter()
        .rev()
        .fold(Complex::new(0.0, 0.0), |acc, x| acc * zinv + *x)
}

impl Loop {
    /// The controller C(z⁻¹) = z⁻¹·F·PID as (numerator, denominator) in
    /// powers of z⁻¹, with the gain K scaled by `kf`.
    pub fn controller(&self, kf: f64) -> (Vec<f64>, Vec<f64>) {
        if let Some((n, d)) = &self.custom {
            let mut num = vec![0.0];
            num.extend(n.iter().map(|x| x * kf));
            return (num, d.clone());
        }
        let k = self.k * kf;
        let c = self.period / (2.0 * self.ti);
        let d = self.td / self.period;
        let pid_num = [k * (1.0 + c + d), k * (-1.0 + c - 2.0 * d), k * d];
        let pid_den = [1.0, -1.0];
        let mut num = vec![0.0];
        num.extend(polymul(&self.filter.0, &pid_num));
        let den = polymul(&self.filter.1, &pid_den);
        (num, den)
    }

    /// The plant from the command to the position, P(s), at s = jω.
    pub fn plant(&self, w: f64) -> Complex<f64> {
        let s = Complex::new(0.0, w);
        let wn = self.servo_wn;
        let servo = wn * wn / (s * s + 2.0 * self.servo_zeta * wn * s + wn * wn);
        servo * self.thrust_gain / (s * s * self.mass + s * self.damping)
    }

    /// Open loop L(jω) with K scaled by `kf`.
    pub fn open_loop(&self, w: f64, kf: f64) -> Complex<f64> {
        let t = self.period;
        let zinv = Complex::new(0.0, -w * t).exp();
        let (n, d) = self.controller(kf);
        let c = eval_zinv(&n, zinv) / eval_zinv(&d, zinv);
        let zoh = (Complex::new(1.0, 0.0) - zinv) / Complex::new(0.0, w * t);
        c * zoh * self.plant(w)
    }

    /// The closed loop's state matrix (discrete, one period) with K
    /// scaled by `kf`.
    pub fn closed_loop_matrix(&self, kf: f64) -> DMatrix<f64> {
        let t = self.period;
        let wn = self.servo_wn;
        // Plant states: servo force f, its rate, velocity, position.
        let mut a = DMatrix::<f64>::zeros(5, 5);
        a[(0, 1)] = 1.0;
        a[(1, 0)] = -wn * wn;
        a[(1, 1)] = -2.0 * self.servo_zeta * wn;
        a[(1, 4)] = wn * wn * self.thrust_gain;
        a[(2, 0)] = 1.0 / self.mass;
        a[(2, 2)] = -self.damping / self.mass;
        a[(3, 2)] = 1.0;
        // Augmented with the held input (row 4 zero): exp gives Φ and Γ.
        let e = (a * t).exp();
        let phi = e.view((0, 0), (4, 4)).into_owned();
        let gamma = e.view((0, 4), (4, 1)).into_owned();
        let (num, den) = self.controller(kf);
        let n = den.len().max(num.len()) - 1;
        let coef = |v: &[f64], i: usize| v.get(i).copied().unwrap_or(0.0);
        // Observable canonical form of u = (num/den) e, num[0] = 0.
        let mut ac = DMatrix::<f64>::zeros(n, n);
        let mut bc = DMatrix::<f64>::zeros(n, 1);
        for i in 0..n {
            ac[(i, 0)] = -coef(&den, i + 1);
            if i + 1 < n {
                ac[(i, i + 1)] = 1.0;
            }
            bc[(i, 0)] = coef(&num, i + 1) - coef(&den, i + 1) * coef(&num, 0);
        }
        let mut m = DMatrix::<f64>::zeros(4 + n, 4 + n);
        // x_p' = Φ x_p + Γ u, u = x_c[0] + num0·e, e = −y = −x_p[3].
        m.view_mut((0, 0), (4, 4)).copy_from(&phi);
        for i in 0..4 {
            m[(i, 4)] += gamma[(i, 0)];
            m[(i, 3)] -= gamma[(i, 0)] * coef(&num, 0);
        }
        for i in 0..n {
            m[(4 + i, 3)] -= bc[(i, 0)];
        }
        m.view_mut((4, 4), (n, n)).copy_from(&ac);
        m
    }

    /// Closed-loop roots with K scaled by `kf`.
    pub fn poles(&self, kf: f64) -> Vec<Pole> {
        let t = self.period;
        let mut p: Vec<Pole> = self
            .closed_loop_matrix(kf)
            .complex_eigenvalues()
            .iter()
            .map(|z| {
                let s = z.ln() / t;
                let wn = s.norm();
                Pole {
                    z_abs: z.norm(),
                    wn,
                    zeta: if wn > 0.0 { -s.re / wn } else { 1.0 },
                }
            })
            .collect();
        p.sort_by(|a, b| a.wn.total_cmp(&b.wn));
        p
    }

    /// Largest |z| of the closed loop with K scaled by `kf`.
    pub fn spectral_radius(&self, kf: f64) -> f64 {
        self.closed_loop_matrix(kf)
            .complex_eigenvalues()
            .iter()
            .map(|z| z.norm())
            .fold(0.0, f64::max)
    }

    fn unstable(&self, kf: f64) -> bool {
        self.spectral_radius(kf) >= 1.0
    }

    /// The factor on K where stability is lost between `stable` and
    /// `unstable` (bisection in log K), and the frequency of the root
    /// that crosses the unit circle there.
    fn boundary(&self, mut stable: f64, mut unstable: f64) -> (f64, f64) {
        for _ in 0..60 {
            let mid = (stable * unstable).sqrt();
            if self.unstable(mid) {
                unstable = mid;
            } else {
                stable = mid;
            }
        }
        let w = self
            .closed_loop_matrix(unstable)
            .complex_eigenvalues()
            .iter()
            .max_by(|a, b| a.norm().total_cmp(&b.norm()))
            .map(|z| z.arg().abs() / self.period)
            .unwrap_or(0.0);
        (unstable, w)
    }

    /// From K × 1 in steps of `factor` up to `limit`: the first factor at
    /// which the loop is unstable, refined by bisection (a gain margin).
    fn scan(&self, factor: f64, limit: f64) -> Option<(f64, f64)> {
        let mut k = 1.0f64;
        while (limit - k) * (factor - 1.0) > 0.0 {
            let next = k * factor;
            if self.unstable(next) {
                return Some(self.boundary(k, next));
            }
            k = next;
        }
        None
    }

    /// Margins of the loop as it is (K factor 1).
    pub fn margins(&self) -> Margins {
        let stable = !self.unstable(1.0);
        let gain_up = if stable { self.scan(1.1, 1e3) } else { None };
        let gain_down = if stable {
            self.scan(1.0 / 1.1, 1e-3)
        } else {
            None
        };
        // Frequency sweep: crossover (first |L| = 1 from below going up in
        // frequency after the low-frequency region), phase there, |S| peak.
        let ws = log_grid(1e-4, 0.5 * std::f64::consts::PI / self.period, 4000);
        let mut crossover = f64::NAN;
        let mut pm = f64::NAN;
        let mut peak = (0.0f64, 0.0);
        let mut prev: Option<(f64, f64)> = None;
        for &w in &ws {
            let l = self.open_loop(w, 1.0);
            let s = (Complex::new(1.0, 0.0) + l).inv().norm();
            if s > peak.0 {
                peak = (s, w);
            }
            let m = l.norm();
            if let Some((w0, m0)) = prev {
                if m0 >= 1.0 && m < 1.0 {
                    // Last crossing downwards wins (the loop's bandwidth).
                    let f = (m0.ln()) / (m0.ln() - m.ln());
                    let wc = (w0.ln() + f * (w.ln() - w0.ln())).exp();
                    crossover = wc;
                    let lc = self.open_loop(wc, 1.0);
                    pm = 180.0 + lc.arg().to_degrees();
                    if pm > 180.0 {
                        pm -= 360.0;
                    }
                }
            }
            prev = Some((w, m));
        }
        Margins {
            crossover,
            phase_margin: pm,
            gain_up,
            gain_down,
            sensitivity_peak: peak,
            poles: self.poles(1.0),
            stable,
        }
    }
}

/// `n` frequencies spaced evenly in log from `a` to `b`.
pub fn log_grid(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| (a.ln() + (b.ln() - a.ln()) * i as f64 / (n - 1) as f64).exp())
        .collect()
}

/// A channel of the controller.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Channel {
    /// Surge position (ship x axis).
    X,
    /// Sway position (ship y axis).
    Y,
    /// Heading (yaw), rad.
    Psi,
}

impl Channel {
    /// Name as the controller's variables spell it.
    pub fn name(self) -> &'static str {
        match self {
            Channel::X => "x",
            Channel::Y => "y",
            Channel::Psi => "psi",
        }
    }
}

/// The analysis of one channel in one zone.
#[derive(Clone, Debug)]
pub struct Case {
    /// The channel: surge x, sway y or heading.
    pub channel: Channel,
    /// Zone (A, B, C; the heading channel has one, A).
    pub zone: char,
    /// The loop.
    pub lp: Loop,
    /// Its margins.
    pub margins: Margins,
    /// Phase margin of the same loop without damping (the paper's design
    /// model), deg.
    pub phase_margin_undamped: f64,
}

/// Thrust delivered per thrust nominal at the pitch, per group (props,
/// bow and stern together for the tunnels), at the models' state after
/// one step with the start pitch held.
fn delivered_share(m: &crate::models::Models) -> [f64; 2] {
    let plant = &m.plant;
    let v = &plant.vessel;
    let mut s = m.plant_state.clone();
    let cmd: [f64; dp_plant::plant::UNITS] = std::array::from_fn(|i| s.pitch(i));
    let p = &plant.params;
    let t1 = s.t + p.dt;
    plant.step(&mut s, p, &cmd, t1);
    let o = plant.outputs(&s, p);
    let (mut got, mut nom) = ([0.0; 2], [0.0; 2]);
    for (i, u) in v.propulsor.iter().enumerate() {
        let g = usize::from(u.kind == dp_plant::data::Kind::Tunnel);
        let f = dp_plant::data::interp(
            &v.propulsion.pd,
            &v.propulsion.thrust_fraction,
            o.pitch[i].abs() / u.pd_max,
        );
        let rev = if o.pitch[i] < 0.0 {
            u.reverse_ratio
        } else {
            1.0
        };
        got[g] += o.thrust[i].abs();
        nom[g] += u.max_thrust * f * rev;
    }
    [0, 1].map(|g| if nom[g] > 0.0 { got[g] / nom[g] } else { 1.0 })
}

/// The loops of a scenario's models: x and y in zones A, B, C, heading.
/// The plant side of one channel's loop: mass with added mass, damping
/// linearised at the operating point, the slowest servo of the group that
/// acts on it, and the thrust delivered per thrust asked for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlantAxis {
    /// Mass with added mass (kg, kg·m²).
    pub mass: f64,
    /// Linearised damping.
    pub damping: f64,
    /// Servo natural frequency, rad/s.
    pub servo_wn: f64,
    /// Servo damping ratio.
    pub servo_zeta: f64,
    /// Thrust delivered per thrust asked for.
    pub thrust_gain: f64,
}

/// The plant side of the surge, sway and yaw loops of a scenario's models
/// (at its warm start, in its mean weather), whichever the controller.
pub fn plant_axes(m: &crate::models::Models) -> [PlantAxis; 3] {
    let plant = &m.plant;
    let v = &plant.vessel;
    let p = &plant.params;
    let cmd: [f64; dp_plant::plant::UNITS] = std::array::from_fn(|i| m.plant_state.pitch(i));
    let mass = plant.mass_matrix();
    let damp = plant.damping_matrix(&m.plant_state, p, &cmd);
    let share = delivered_share(m);
    let servo = |tunnel: bool| {
        v.propulsor
            .iter()
            .filter(|u| (u.kind == dp_plant::data::Kind::Tunnel) == tunnel)
            // The slowest servo of the group governs.
            .map(|u| (u.servo_wn, u.servo_zeta))
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .unwrap_or((1.0, 1.0))
    };
    // Allowance per channel: surge by the propellers, sway and yaw by
    // both tunnel groups (their mean).
    let loss = m.controller.thrust_loss();
    let g_x = share[0] / (1.0 - loss[0]);
    let g_t = share[1] / (1.0 - 0.5 * (loss[1] + loss[2]));
    std::array::from_fn(|k| {
        let (wn, zeta) = servo(k > 0);
        PlantAxis {
            mass: mass[k][k],
            damping: damp[k][k],
            servo_wn: wn,
            servo_zeta: zeta,
            thrust_gain: if k == 0 { g_x } else { g_t },
        }
    })
}

/// The loops of a scenario's models: x and y in zones A, B, C, heading
/// (the paper's controller).
pub fn analyse(m: &crate::models::Models) -> Result<Vec<Case>, String> {
    let paper = m.paper()?;
    let axes = plant_axes(m);
    let cp = &paper.params;
    let identity = (vec![1.0], vec![1.0]);
    let filt = |f: &dp_controller::filter::ZFilter| {
        if cp.filter_bypass {
            identity.clone()
        } else {
            (f.b.clone(), f.a.clone())
        }
    };
    let pos_f = filt(paper.controller.position_filter());
    let head_f = filt(paper.controller.heading_filter());
    let mut out = vec![];
    let mut push =
        |channel, zone, g: dp_controller::pid::Gains, k: usize, f: &(Vec<f64>, Vec<f64>)| {
            let a: PlantAxis = axes[k];
            let lp = Loop {
                period: cp.period,
                filter: f.clone(),
                k: g.k,
                ti: g.ti,
                td: g.td,
                servo_wn: a.servo_wn,
                servo_zeta: a.servo_zeta,
                thrust_gain: a.thrust_gain,
                mass: a.mass,
                damping: a.damping,
                custom: None,
            };
            let undamped = Loop {
                damping: 0.0,
                ..lp.clone()
            };
            out.push(Case {
                channel,
                zone,
                margins: lp.margins(),
                phase_margin_undamped: undamped.margins().phase_margin,
                lp,
            });
        };
    for (z, zc) in [(1u8, 'A'), (2, 'B'), (3, 'C')] {
        push(Channel::X, zc, cp.x.gains(z), 0, &pos_f);
    }
    for (z, zc) in [(1u8, 'A'), (2, 'B'), (3, 'C')] {
        push(Channel::Y, zc, cp.y.gains(z), 1, &pos_f);
    }
    push(Channel::Psi, 'A', cp.psi, 2, &head_f);
    Ok(out)
}

/// The least damped closed-loop root of the loop itself: up to twice the
/// crossover frequency (above it lie the roots of the wave filter and the
/// servo, which the loop hardly moves).
pub fn dominant(m: &Margins) -> Option<Pole> {
    m.poles
        .iter()
        .filter(|p| p.wn <= 2.0 * m.crossover && p.wn > 1e-6)
        .min_by(|a, b| a.zeta.total_cmp(&b.zeta))
        .copied()
}

fn opt(x: Option<(f64, f64)>, f: impl Fn(f64, f64) -> String) -> String {
    x.map(|(a, b)| f(a, b)).unwrap_or_else(|| "none".into())
}

/// The table's columns for one case: (heading for people, CSV heading,
/// value for people, value for a CSV at full precision).
fn fields(c: &Case) -> Vec<(&'static str, &'static str, String, String)> {
    let m = &c.margins;
    let nan = (f64::NAN, f64::NAN);
    let (ku, wu) = m.gain_up.unwrap_or(nan);
    let (kd, wd) = m.gain_down.unwrap_or(nan);
    let dom = dominant(m);
    let (pw, pz) = dom.map(|p| (p.wn, p.zeta)).unwrap_or(nan);
    let num = |x: f64| format!("{x}");
    vec![
        (
            "channel",
            "channel",
            c.channel.name().into(),
            c.channel.name().into(),
        ),
        ("zone", "zone", c.zone.to_string(), c.zone.to_string()),
        ("K", "k", format!("{:.3e}", c.lp.k), num(c.lp.k)),
        ("τ_i [s]", "ti_s", format!("{:.0}", c.lp.ti), num(c.lp.ti)),
        ("τ_d [s]", "td_s", format!("{:.1}", c.lp.td), num(c.lp.td)),
        (
            "m [kg]",
            "mass",
            format!("{:.3e}", c.lp.mass),
            num(c.lp.mass),
        ),
        (
            "d [N·s/m]",
            "damping",
            format!("{:.3e}", c.lp.damping),
            num(c.lp.damping),
        ),
        (
            "g",
            "thrust_gain",
            format!("{:.3}", c.lp.thrust_gain),
            num(c.lp.thrust_gain),
        ),
        (
            "crossover [rad/s]",
            "crossover_rad_s",
            format!("{:.4}", m.crossover),
            num(m.crossover),
        ),
        (
            "phase margin [°]",
            "phase_margin_deg",
            format!("{:.1}", m.phase_margin),
            num(m.phase_margin),
        ),
        (
            "undamped [°]",
            "phase_margin_undamped_deg",
            format!("{:.1}", c.phase_margin_undamped),
            num(c.phase_margin_undamped),
        ),
        (
            "gain margin up",
            "gain_margin_up",
            opt(m.gain_up, |k, w| format!("×{k:.2} (at {w:.3} rad/s)")),
            num(ku),
        ),
        ("", "gain_margin_up_rad_s", String::new(), num(wu)),
        (
            "gain margin down",
            "gain_margin_down",
            opt(m.gain_down, |k, w| format!("×{k:.3} (at {w:.4} rad/s)")),
            num(kd),
        ),
        ("", "gain_margin_down_rad_s", String::new(), num(wd)),
        (
            "largest &#124;S&#124;",
            "sensitivity_peak",
            format!("{:.2} at {:.3}", m.sensitivity_peak.0, m.sensitivity_peak.1),
            num(m.sensitivity_peak.0),
        ),
        (
            "",
            "sensitivity_peak_rad_s",
            String::new(),
            num(m.sensitivity_peak.1),
        ),
        (
            "least damped root",
            "least_damped_wn",
            dom.map(|p| format!("ω_n {:.3}, ζ {:.2}", p.wn, p.zeta))
                .unwrap_or_else(|| "–".into()),
            num(pw),
        ),
        ("", "least_damped_zeta", String::new(), num(pz)),
        (
            "stable",
            "stable",
            (if m.stable { "yes" } else { "NO" }).into(),
            m.stable.to_string(),
        ),
    ]
}

/// The table as Markdown.
pub fn markdown(cases: &[Case]) -> String {
    let Some(first) = cases.first() else {
        return String::new();
    };
    // Columns with an empty heading are CSV-only (their value is in the
    // column before, for people).
    let keep: Vec<bool> = fields(first).iter().map(|f| !f.0.is_empty()).collect();
    let pick = |v: Vec<String>| -> String {
        v.into_iter()
            .zip(&keep)
            .filter(|(_, k)| **k)
            .map(|(x, _)| x)
            .collect::<Vec<_>>()
            .join(" | ")
    };
    let heads = pick(fields(first).into_iter().map(|f| f.0.to_string()).collect());
    let n = keep.iter().filter(|k| **k).count();
    let mut s = format!("| {heads} |\n|{}\n", "---|".repeat(n));
    for c in cases {
        s.push_str(&format!(
            "| {} |\n",
            pick(fields(c).into_iter().map(|f| f.2).collect())
        ));
    }
    s
}

/// The table as CSV.
pub fn csv(cases: &[Case]) -> String {
    let Some(first) = cases.first() else {
        return String::new();
    };
    let mut t = dp_master::table::Table::new(fields(first).iter().map(|f| f.1));
    for c in cases {
        t.row(fields(c).into_iter().map(|f| f.3));
    }
    t.finish()
}

/// Nyquist plot of one channel (its zones) around −1.
pub fn nyquist_plot(cases: &[Case], ch: Channel) -> dp_plot::Lines {
    use dp_plot::{Lines, Series};
    let mine: Vec<&Case> = cases.iter().filter(|c| c.channel == ch).collect();
    let ws = log_grid(1e-3, 1.0, 1500);
    let mut series: Vec<Series> = mine
        .iter()
        .enumerate()
        .map(|(k, c)| Series {
            label: format!("zone {}", c.zone),
            points: ws
                .iter()
                .map(|w| {
                    let l = c.lp.open_loop(*w, 1.0);
                    (l.re, l.im)
                })
                .collect(),
            colour: k,
            dashed: false,
        })
        .collect();
    series.push(Series {
        label: "unit circle".into(),
        points: (0..=360)
            .map(|d| {
                let a = (d as f64).to_radians();
                (a.cos(), a.sin())
            })
            .collect(),
        colour: 5,
        dashed: true,
    });
    let marks = mine
        .iter()
        .map(|c| {
            let l = c.lp.open_loop(c.margins.crossover, 1.0);
            (
                l.re,
                l.im,
                format!("{}: PM {:.0}°", c.zone, c.margins.phase_margin),
            )
        })
        .chain(std::iter::once((-1.0, 0.0, "−1".to_string())))
        .collect();
    Lines {
        title: format!(
            "Nyquist plot, {} channel (open loop L(jω), 0.001–1 rad/s)",
            ch.name()
        ),
        x_label: "Re L".into(),
        y_label: "Im L".into(),
        log_x: false,
        log_y: false,
        range: Some((-3.0, 1.5, -2.5, 1.5)),
        equal: true,
        series,
        marks,
    }
}

/// The channel's Nyquist and sensitivity plots into `out`
/// (`nyquist-<ch>.svg`, `sensitivity-<ch>.svg`).
pub fn write_plots(cases: &[Case], ch: Channel, out: &std::path::Path) -> Result<(), String> {
    let n = ch.name();
    dp_plot::lines(
        &out.join(format!("nyquist-{n}.svg")),
        &nyquist_plot(cases, ch),
    )?;
    dp_plot::lines(
        &out.join(format!("sensitivity-{n}.svg")),
        &sensitivity_plot(cases, ch),
    )
}

/// Disturbance reduction |1/(1 + L(jω))| of one channel against frequency.
pub fn sensitivity_plot(cases: &[Case], ch: Channel) -> dp_plot::Lines {
    use dp_plot::{Lines, Series};
    let ws = log_grid(1e-4, 2.0, 1200);
    let series = cases
        .iter()
        .filter(|c| c.channel == ch)
        .enumerate()
        .map(|(k, c)| Series {
            label: format!("zone {}", c.zone),
            points: ws
                .iter()
                .map(|w| {
                    let l = c.lp.open_loop(*w, 1.0);
                    (*w, (nalgebra::Complex::new(1.0, 0.0) + l).inv().norm())
                })
                .collect(),
            colour: k,
            dashed: false,
        })
        .collect();
    Lines {
        title: format!("Disturbance reduction |1/(1 + L)|, {} channel", ch.name()),
        x_label: "ω [rad/s]".into(),
        y_label: "|S(jω)|".into(),
        log_x: true,
        log_y: true,
        range: None,
        equal: false,
        series,
        marks: vec![],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A loop without filter, servo or damping: a PD on a mass, where
    /// the discrete roots can be checked by hand.
    fn simple() -> Loop {
        Loop {
            period: 0.5,
            filter: (vec![1.0], vec![1.0]),
            k: 1e5,
            ti: 1e9,
            td: 20.0,
            servo_wn: 50.0,
            servo_zeta: 0.9,
            thrust_gain: 1.0,
            mass: 1e6,
            damping: 0.0,
            custom: None,
        }
    }

    #[test]
    fn frequency_response_and_state_space_agree_on_stability() {
        // PD on a mass behind a slow servo: stable at K, unstable above;
        // the exact gain margin must sit where the Nyquist plot crosses −1
        // (there, at about 0.1 rad/s, the frequency response is exact
        // to within the aliasing of a 12.6 rad/s sampling rate).
        let mut l = simple();
        l.k = 1e3;
        l.servo_wn = 0.2;
        l.servo_zeta = 0.8;
        let m = l.margins();
        assert!(m.stable, "{m:?}");
        let (ku, wu) = m.gain_up.expect("a gain margin upwards");
        // At the oscillation frequency |L(kf = ku)| ≈ 1 and the phase ≈ −180°.
        let lc = l.open_loop(wu, ku);
        assert!(
            (lc.norm() - 1.0).abs() < 0.05,
            "|L| = {} at {wu}",
            lc.norm()
        );
        assert!(
            (lc.arg().to_degrees().abs() - 180.0).abs() < 3.0,
            "{}",
            lc.arg().to_degrees()
        );
    }

    #[test]
    fn the_undamped_pd_loop_has_the_hand_computed_crossover() {
        // |L| ≈ K√(1 + (ωτ_d)²)/(m ω²) far below the servo and the Nyquist
        // frequency. With K = 1e3, τ_d = 20 s, m = 1e6 kg, |L| = 1 gives
        // s² − 4e-4 s − 1e-6 = 0 for s = ω²: ω = 0.0349 rad/s.
        let mut l = simple();
        l.k = 1e3;
        let m = l.margins();
        let s = (4e-4 + (1.6e-7f64 + 4e-6).sqrt()) / 2.0;
        let w = s.sqrt();
        let check = (1e3 * (1.0 + (w * 20.0).powi(2)).sqrt() / (1e6 * w * w) - 1.0).abs();
        assert!(check < 1e-9, "hand value off: {check}");
        assert!((m.crossover - w).abs() / w < 0.01, "{} vs {w}", m.crossover);
        // Phase margin of a PD on a double integrator: atan(ω τ_d) less the
        // delay and the hold, 1.5 ω T rad (the servo at 50 rad/s and the
        // backward difference add less than 0.5°).
        let pm = (w * 20.0).atan().to_degrees() - (1.5 * w * 0.5).to_degrees();
        assert!(
            (m.phase_margin - pm).abs() < 1.0,
            "{} vs {pm}",
            m.phase_margin
        );
    }
}
