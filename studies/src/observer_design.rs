//! `dp-studies observer-design`: the modern controller's estimator and
//! loop per axis (surge, sway, yaw), as `loop-analysis` does for the
//! paper's PID, and the choice of its default tuning.
//!
//! The controller is linear per axis at a fixed heading: the observer
//! (`dp_controller_modern::observer`, five states per axis) advanced over
//! a sample with the fix y_k and the previous sample's thrust u_{k−1}, and
//! the law u_k = −Kp η̂ − Kd ν̂ − β b̂. Both maps are identified from the
//! FMU's own code (its `update` applied to unit states and inputs, exact
//! because the code is linear there), so the study analyses what runs:
//!
//! ```text
//! x_k = Φ x_{k−1} + Γ_y y_k + Γ_τ u_{k−1},   u_k = F x_k
//!     ⇒ x_k = (Φ + Γ_τ F) x_{k−1} + Γ_y y_k,  u = F (I − A z⁻¹)⁻¹ Γ_y y
//! ```
//!
//! That transfer function (exact, as polynomials in z⁻¹ from the
//! characteristic polynomial and the Markov parameters) closes the same
//! loop as `loop_analysis` — one-sample delay, zero-order hold, the pitch
//! servo, the thrust gain, the ship's mass and damping linearised at the
//! warm start — and gives the same margins. Robustness: the true damping
//! × 0.2 … 3 and the mass × 0.8 … 1.25 with the controller unchanged.
//! The estimator alone (y → η̂ with the force known): its attenuation at
//! the wave peak and its phase lag at the control bandwidth.

use crate::loop_analysis::{log_grid, plant_axes, Loop, Margins, PlantAxis};
use crate::models::{ControllerModel, Models};
use dp_controller_modern::observer::{Estimate, Estimator, Measurement};
use nalgebra::{Complex, DMatrix};
use std::fmt::Write as _;

/// One axis of the controller as a linear sampled system (5 states:
/// ξ₁, ξ₂, η̂, b̂, ν̂).
#[derive(Clone, Debug)]
pub struct AxisController {
    /// Φ: the observer over one sample.
    pub phi: DMatrix<f64>,
    /// Γ_y: the fix's entry.
    pub gy: DMatrix<f64>,
    /// Γ_τ: the known force's entry.
    pub gt: DMatrix<f64>,
    /// F: the law u = F x.
    pub f: DMatrix<f64>,
    /// Sampling period, s.
    pub period: f64,
}

/// The state index of `what` (0 ξ₁, 1 ξ₂, 2 η, 3 b, 4 ν) of `axis`.
fn index(what: usize, axis: usize) -> usize {
    [axis, 3 + axis, 6 + axis, 9 + axis, 12 + axis][what]
}

fn set(x: &mut Estimate, i: usize, v: f64) {
    match i {
        0..=5 => x.xi[i] = v,
        6..=8 => x.eta[i - 6] = v,
        9..=11 => x.bias[i - 9] = v,
        _ => x.nu[i - 12] = v,
    }
}

fn get(x: &Estimate, i: usize) -> f64 {
    match i {
        0..=5 => x.xi[i],
        6..=8 => x.eta[i - 6],
        9..=11 => x.bias[i - 9],
        _ => x.nu[i - 12],
    }
}

/// The modern controller's axis `axis` (0 surge, 1 sway, 2 yaw) at
/// heading 0, identified from its code.
pub fn axis_controller(
    c: &dp_controller_modern::controller::Controller,
    p: &dp_controller_modern::controller::Params,
    axis: usize,
) -> AxisController {
    let obs = c.observer(p);
    let t = p.period;
    let run = |x0: &Estimate, y: [f64; 3], tau: [f64; 3]| {
        let mut x = *x0;
        obs.update(
            &mut x,
            &Measurement {
                y,
                tau,
                w: [1.0; 3],
                freeze_bias: false,
            },
            t,
        );
        x
    };
    let (eps, force) = (1e-3, 1e3);
    let mut phi = DMatrix::zeros(5, 5);
    for j in 0..5 {
        let mut x = Estimate::default();
        set(&mut x, index(j, axis), eps);
        let x1 = run(&x, [0.0; 3], [0.0; 3]);
        for i in 0..5 {
            phi[(i, j)] = get(&x1, index(i, axis)) / eps;
        }
    }
    let mut y = [0.0; 3];
    y[axis] = eps;
    let xy = run(&Estimate::default(), y, [0.0; 3]);
    let mut tau = [0.0; 3];
    tau[axis] = force;
    let xt = run(&Estimate::default(), [0.0; 3], tau);
    let gy = DMatrix::from_fn(5, 1, |i, _| get(&xy, index(i, axis)) / eps);
    let gt = DMatrix::from_fn(5, 1, |i, _| get(&xt, index(i, axis)) / force);
    let (kp, kd, _) = dp_controller_modern::control::gains(&p.law, &c.data.model.mass);
    let mut f = DMatrix::zeros(1, 5);
    f[(0, 2)] = -kp[axis];
    f[(0, 3)] = -p.law.bias_ff;
    f[(0, 4)] = -kd[axis];
    AxisController {
        phi,
        gy,
        gt,
        f,
        period: t,
    }
}

impl AxisController {
    /// A = Φ + Γ_τ F: the controller with its own thrust fed back.
    pub fn closed(&self) -> DMatrix<f64> {
        &self.phi + &self.gt * &self.f
    }

    /// u = (num/den) y in powers of z⁻¹ (degree 5 each), exactly: den the
    /// characteristic polynomial of A, num from the Markov parameters
    /// F Aᵏ Γ_y (Cayley–Hamilton ends the series).
    pub fn transfer(&self) -> (Vec<f64>, Vec<f64>) {
        let a = self.closed();
        let n = a.nrows();
        // det(zI − A) from the eigenvalues, real parts of the product.
        let mut den: Vec<Complex<f64>> = vec![Complex::new(1.0, 0.0)];
        for l in a.complex_eigenvalues().iter() {
            let mut next = vec![Complex::new(0.0, 0.0); den.len() + 1];
            for (i, c) in den.iter().enumerate() {
                next[i] += c;
                next[i + 1] -= c * l;
            }
            den = next;
        }
        let den: Vec<f64> = den.iter().map(|c| c.re).collect();
        let mut h = Vec::with_capacity(n + 1);
        let mut ak = DMatrix::identity(n, n);
        for _ in 0..=n {
            h.push((&self.f * &ak * &self.gy)[(0, 0)]);
            ak = &a * &ak;
        }
        let num = (0..=n)
            .map(|j| (0..=j).map(|i| den[i] * h[j - i]).sum())
            .collect();
        (num, den)
    }

    /// The estimator alone, y → η̂ with the force known: at z = e^{jωT}.
    pub fn estimator(&self, w: f64) -> Complex<f64> {
        let zi = Complex::from_polar(1.0, -w * self.period);
        let m = DMatrix::<Complex<f64>>::from_fn(5, 5, |i, j| {
            let id = if i == j { 1.0 } else { 0.0 };
            Complex::new(id, 0.0) - zi * self.phi[(i, j)]
        });
        let g = DMatrix::<Complex<f64>>::from_fn(5, 1, |i, _| Complex::new(self.gy[(i, 0)], 0.0));
        m.lu()
            .solve(&g)
            .map_or(Complex::new(f64::NAN, 0.0), |x| x[(2, 0)])
    }

    /// The loop with the plant side `a` (the loop's error is reference
    /// minus position, so its controller is −num/den).
    pub fn loop_with(&self, a: &PlantAxis) -> Loop {
        let (num, den) = self.transfer();
        Loop {
            period: self.period,
            filter: (vec![1.0], vec![1.0]),
            k: 1.0,
            ti: f64::INFINITY,
            td: 0.0,
            servo_wn: a.servo_wn,
            servo_zeta: a.servo_zeta,
            thrust_gain: a.thrust_gain,
            mass: a.mass,
            damping: a.damping,
            custom: Some((num.iter().map(|x| -x).collect(), den)),
        }
    }
}

/// A candidate tuning: closed-loop natural frequency of surge and yaw and
/// of sway, observer injection speed (k4, k3 × this from the data set's),
/// wave-model damping.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Candidate {
    /// ω_n of surge and yaw, rad/s.
    pub wn: f64,
    /// ω_n of sway, rad/s.
    pub wn_y: f64,
    /// Factor on the data set's k4 and k3.
    pub speed: f64,
    /// Wave-model relative damping λ.
    pub lambda: f64,
}

impl Candidate {
    /// The modern controller's parameters `p` with this candidate's tuning
    /// (what [`Candidate::set`] gives the FMU).
    pub fn applied(
        &self,
        p: &dp_controller_modern::controller::Params,
    ) -> dp_controller_modern::controller::Params {
        let mut p = p.clone();
        p.law.wn = [self.wn, self.wn_y, self.wn];
        p.observer.k4 *= self.speed;
        p.observer.k3 *= self.speed;
        p.observer.lambda = self.lambda;
        p
    }

    /// The FMU parameter values of this candidate (`controller.` prefixed).
    pub fn set(&self, k4: f64, k3: f64) -> Vec<(String, dp_master::scenario::ValueSpec)> {
        use dp_master::scenario::ValueSpec::Num;
        let mut v = vec![];
        for (a, w) in [("x", self.wn), ("y", self.wn_y), ("psi", self.wn)] {
            v.push((format!("controller.ctrl.wn_{a}"), Num(w, None)));
        }
        v.push(("controller.obs.k4".into(), Num(k4 * self.speed, None)));
        v.push(("controller.obs.k3".into(), Num(k3 * self.speed, None)));
        v.push(("controller.obs.lambda".into(), Num(self.lambda, None)));
        v
    }
}

/// One axis of one candidate.
#[derive(Clone, Debug)]
pub struct Row {
    /// 0 surge, 1 sway, 2 yaw.
    pub axis: usize,
    /// The candidate.
    pub cand: Candidate,
    /// Margins with the plant as linearised.
    pub nominal: Margins,
    /// The lowest phase margin over damping × 0.2…3 and mass × 0.8…1.25,
    /// and where (damping factor, mass factor).
    pub worst_pm: (f64, f64, f64),
    /// The lowest upper gain margin over the same (None: unstable there).
    pub worst_gm: Option<f64>,
    /// Estimator attenuation at the wave peak, dB.
    pub attenuation_db: f64,
    /// Estimator phase lag at ω_n, deg.
    pub lag_deg: f64,
}

/// The damping and mass factors of the robustness check.
pub const DAMPING_FACTORS: [f64; 5] = [0.2, 0.5, 1.0, 2.0, 3.0];
/// Mass factors.
pub const MASS_FACTORS: [f64; 3] = [0.8, 1.0, 1.25];

/// The rows of one candidate (the models' controller must be the modern one).
pub fn analyse(m: &Models, cand: &Candidate) -> Result<Vec<Row>, String> {
    let ControllerModel::Modern(mc) = &m.controller else {
        return Err(format!(
            "{}: the controller is {}; the observer-design study is of dp_controller_modern (for dp_controller: `dp-studies loop-analysis`)",
            m.scenario.display(),
            m.controller.name()
        ));
    };
    let p = cand.applied(&mc.params);
    let axes = plant_axes(m);
    let mut rows = vec![];
    for (axis, a) in axes.iter().enumerate() {
        let c = axis_controller(&mc.controller, &p, axis);
        let nominal = c.loop_with(a).margins();
        let mut worst_pm = (f64::INFINITY, 1.0, 1.0);
        let mut worst_gm: Option<f64> = Some(f64::INFINITY);
        for d in DAMPING_FACTORS {
            for mm in MASS_FACTORS {
                let q = PlantAxis {
                    damping: a.damping * d,
                    mass: a.mass * mm,
                    ..*a
                };
                let mg = c.loop_with(&q).margins();
                let pm = if mg.stable {
                    mg.phase_margin
                } else {
                    f64::NEG_INFINITY
                };
                if pm < worst_pm.0 {
                    worst_pm = (pm, d, mm);
                }
                worst_gm = match (worst_gm, mg.stable, mg.gain_up) {
                    (_, false, _) => None,
                    (Some(w), true, Some((g, _))) => Some(w.min(g)),
                    (w, true, None) => w,
                    (None, _, _) => None,
                };
            }
        }
        let e0 = c.estimator(p.observer.w0);
        let en = c.estimator(p.law.wn[axis]);
        rows.push(Row {
            axis,
            cand: *cand,
            nominal,
            worst_pm,
            worst_gm,
            attenuation_db: -20.0 * e0.norm().log10(),
            lag_deg: -en.arg().to_degrees(),
        });
    }
    Ok(rows)
}

/// The grid of candidates the study searches.
pub fn grid() -> Vec<Candidate> {
    let mut v = vec![];
    for wn in [0.05, 0.06, 0.08, 0.1, 0.12, 0.15] {
        for wn_y in [0.05, 0.1] {
            for speed in [1.0, 2.5] {
                for lambda in [0.1, 0.25] {
                    v.push(Candidate {
                        wn,
                        wn_y,
                        speed,
                        lambda,
                    });
                }
            }
        }
    }
    v
}

/// The margins a candidate must keep on every axis, nominal and in the
/// robustness grid: the loop-analysis test's minima for dp_controller's
/// zones A and B (30°, × 2) nominally, and 20° and × 1.4 (its zone C
/// minima) in the worst case of the grid.
pub struct Required {
    /// Nominal phase margin, deg.
    pub pm: f64,
    /// Nominal upper gain margin.
    pub gm: f64,
    /// Worst-case phase margin, deg.
    pub worst_pm: f64,
    /// Worst-case upper gain margin.
    pub worst_gm: f64,
}

impl Default for Required {
    fn default() -> Required {
        Required {
            pm: 30.0,
            gm: 2.0,
            worst_pm: 20.0,
            worst_gm: 1.4,
        }
    }
}

/// Whether a candidate's rows keep the required margins.
pub fn admissible(rows: &[Row], r: &Required) -> bool {
    rows.iter().all(|x| {
        x.nominal.stable
            && x.nominal.phase_margin >= r.pm
            && x.nominal.gain_up.is_none_or(|g| g.0 >= r.gm)
            && x.worst_pm.0 >= r.worst_pm
            && x.worst_gm.is_some_and(|g| g >= r.worst_gm)
    })
}

const AXES: [&str; 3] = ["surge", "sway", "yaw"];

/// The per-axis table of candidates (Markdown).
pub fn markdown(rows: &[Row], r: &Required, chosen: Option<Candidate>) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "| ω_n surge, yaw / sway [rad/s] | k4, k3 × | λ | axis | crossover [rad/s] | PM [°] | GM up | worst PM [°] (damping ×, mass ×) | worst GM up | |S| peak | attenuation at ω0 [dB] | lag at ω_n [°] | admissible |");
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    let mut by: Vec<(Candidate, Vec<&Row>)> = vec![];
    for x in rows {
        match by.iter_mut().find(|(c, _)| *c == x.cand) {
            Some((_, v)) => v.push(x),
            None => by.push((x.cand, vec![x])),
        }
    }
    for (c, v) in &by {
        let ok = admissible(&v.iter().map(|x| (*x).clone()).collect::<Vec<_>>(), r);
        for x in v {
            let mark = if Some(*c) == chosen && x.axis == 0 {
                " **chosen**"
            } else {
                ""
            };
            let _ = writeln!(
                s,
                "| {:.3} / {:.3} | {:.1} | {:.2} | {} | {:.4} | {:.1} | {} | {:.1} ({:.1}, {:.2}) | {} | {:.2} | {:.1} | {:.1} | {}{} |",
                c.wn,
                c.wn_y,
                c.speed,
                c.lambda,
                AXES[x.axis],
                x.nominal.crossover,
                x.nominal.phase_margin,
                x.nominal.gain_up.map_or("none".into(), |g| format!("×{:.2}", g.0)),
                x.worst_pm.0,
                x.worst_pm.1,
                x.worst_pm.2,
                x.worst_gm.map_or("unstable".into(), |g| if g.is_finite() { format!("×{g:.2}") } else { "none".into() }),
                x.nominal.sensitivity_peak.0,
                x.attenuation_db,
                x.lag_deg,
                if ok { "yes" } else { "no" },
                mark
            );
        }
    }
    s
}

/// A frequency response: (frequency rad/s, gain dB, phase deg) per point.
pub type Curve = Vec<(f64, f64, f64)>;

/// The estimator's frequency responses y → η̂ per axis of a candidate, for
/// the plot.
pub fn estimator_curves(m: &Models, cand: &Candidate) -> Result<Vec<Curve>, String> {
    let ControllerModel::Modern(mc) = &m.controller else {
        return Err("observer-design: not the modern controller".into());
    };
    let p = cand.applied(&mc.params);
    Ok((0..3)
        .map(|axis| {
            let c = axis_controller(&mc.controller, &p, axis);
            log_grid(0.003, 2.0, 200)
                .into_iter()
                .map(|w| {
                    let h = c.estimator(w);
                    (w, 20.0 * h.norm().log10(), h.arg().to_degrees())
                })
                .collect()
        })
        .collect())
}

/// A candidate's storms.
#[derive(Clone, Debug)]
pub struct StormCheck {
    /// The candidate (for the paper's controller: the first candidate's,
    /// unused).
    pub cand: Candidate,
    /// The paper's controller in its place (the reference row).
    pub paper: bool,
    /// Seeds within the limit (verdict pass), of `n`.
    pub pass: u64,
    /// Storms run.
    pub n: u64,
    /// Mean of the storms' largest radial errors, m.
    pub mean_max: f64,
    /// Its standard error, m.
    pub se_max: f64,
    /// Mean radial error, m.
    pub mean_r: f64,
    /// Mean power, kW.
    pub power: f64,
    /// Standard deviation of the sway demand in the wave-frequency band
    /// (0.3–1 rad/s), mean over the storms, N.
    pub wf_sway: f64,
}

/// Standard deviation of `x` (sampled every `dt` s) in the band
/// `w0`..`w1` rad/s: its Fourier components there (one-sided, mean removed).
pub fn band_std(x: &[f64], dt: f64, w0: f64, w1: f64) -> f64 {
    let n = x.len();
    if n < 2 {
        return 0.0;
    }
    let m = x.iter().sum::<f64>() / n as f64;
    let dw = 2.0 * std::f64::consts::PI / (n as f64 * dt);
    let (k0, k1) = ((w0 / dw).ceil() as usize, (w1 / dw).floor() as usize);
    let mut var = 0.0;
    for k in k0..=k1 {
        // The component by a rotating phasor (one sin_cos per bin).
        let (s1, c1) = (k as f64 * dw * dt).sin_cos();
        let (mut re, mut im, mut c, mut s) = (0.0, 0.0, 1.0, 0.0);
        for v in x {
            re += (v - m) * c;
            im += (v - m) * s;
            let cn = c * c1 - s * s1;
            s = s * c1 + c * s1;
            c = cn;
        }
        var += 2.0 * (re * re + im * im) / (n * n) as f64;
    }
    var.sqrt()
}

/// Each candidate on `seeds` storms of `duration` s of `scenario` (its
/// controller the modern one), `jobs` at a time; run folders under `out`.
/// With `paper`, the same storms with that controller FMU in the modern
/// one's place come last (the reference).
pub fn storm_check(
    scenario: &std::path::Path,
    cands: &[Candidate],
    paper: Option<&std::path::Path>,
    seeds: std::ops::RangeInclusive<u64>,
    duration: f64,
    jobs: usize,
    out: &std::path::Path,
) -> Result<Vec<StormCheck>, String> {
    use dp_master::scenario::{Scenario, ValueSpec};
    let mut sc = Scenario::load(scenario)?;
    sc.system.stop = sc.system.start + duration;
    sc.plots.clear();
    // The headlines and the verdict are computed on the recorded samples:
    // keep the scenario's interval (0.5 s), record only what they read.
    sc.record.variables = Some(
        [
            "plant.ship.radial_error",
            "plant.power.total",
            "controller.demand.fy",
        ]
        .map(String::from)
        .to_vec(),
    );
    let interval = sc.record.interval.unwrap_or(sc.system.base_step);
    let m = crate::models::from_scenario(scenario, &[], "plant", "controller")?;
    let ControllerModel::Modern(mc) = &m.controller else {
        return Err(format!("{}: not the modern controller", scenario.display()));
    };
    let (k4, k3) = (mc.params.observer.k4, mc.params.observer.k3);
    let mut sc_paper = sc.clone();
    if let Some(f) = paper {
        for inst in sc_paper
            .system
            .instances
            .iter_mut()
            .filter(|i| i.name == "controller")
        {
            inst.fmu = f.to_path_buf();
        }
    }
    let mut work = vec![];
    for (i, c) in cands.iter().enumerate() {
        for s in seeds.clone() {
            work.push((i, Some(*c), s));
        }
    }
    if paper.is_some() {
        for s in seeds.clone() {
            work.push((cands.len(), None, s));
        }
    }
    let results = crate::parallel_map(work, jobs, |(i, c, s)| {
        let mut over = c.map_or(vec![], |c| c.set(k4, k3));
        over.push(("plant.seed".into(), ValueSpec::Num(s as f64, None)));
        let dir = out.join(format!("cand{i:02}-seed{s:02}"));
        let scn = if c.is_some() { &sc } else { &sc_paper };
        let r = dp_master::run::run_scenario(scn, &over, &dir).map(|r| r.summary);
        let wf = crate::results_columns(&dir)
            .and_then(|mut c| c.remove("controller.demand.fy"))
            .map(|y| band_std(&y, interval, 0.3, 1.0))
            .unwrap_or(f64::NAN);
        (i, r.map(|s| (s, wf)))
    });
    let mut slots: Vec<(Candidate, bool)> = cands.iter().map(|c| (*c, false)).collect();
    if paper.is_some() {
        slots.push((
            cands.first().copied().unwrap_or(Candidate {
                wn: 0.0,
                wn_y: 0.0,
                speed: 0.0,
                lambda: 0.0,
            }),
            true,
        ));
    }
    let mut checks: Vec<StormCheck> = slots
        .iter()
        .map(|&(c, paper)| StormCheck {
            cand: c,
            paper,
            pass: 0,
            n: 0,
            mean_max: 0.0,
            se_max: 0.0,
            mean_r: 0.0,
            power: 0.0,
            wf_sway: 0.0,
        })
        .collect();
    for (i, r) in results {
        let (s, wf) = r.map_err(|e| e.to_string())?;
        checks[i].wf_sway += wf;
        if let Some(e) = &s.error {
            return Err(format!("observer-design storm: {e}"));
        }
        let c = &mut checks[i];
        c.n += 1;
        c.pass += u64::from(s.verdict.as_ref().is_some_and(|v| v.result == "pass"));
        let h = |k: &str| s.headline.get(k).copied().unwrap_or(f64::NAN);
        c.mean_max += h("largest radial error [m]");
        c.se_max += h("largest radial error [m]").powi(2);
        c.mean_r += h("mean radial error [m]");
        c.power += h("mean power [kW]");
    }
    for c in &mut checks {
        let n = c.n.max(1) as f64;
        c.mean_max /= n;
        // Sum of squares to the standard error of the mean.
        let var = (c.se_max / n - c.mean_max * c.mean_max).max(0.0) * n / (n - 1.0).max(1.0);
        c.se_max = (var / n).sqrt();
        c.mean_r /= n;
        c.power /= n;
        c.wf_sway /= n;
    }
    Ok(checks)
}

/// The choice (the one-standard-error rule of Breiman et al. 1984,
/// Classification and Regression Trees, §3.4.3): of the candidates that
/// keep no more wave-frequency sway demand than the paper's controller
/// (`paper_wf`, N), those whose mean largest radial error is within one
/// standard error of the smallest, and of these the one with the least
/// mean power (the least thrust spent on a difference the storms cannot
/// tell from their sampling). The pass count is reported, not used: a
/// share of 20 storms moves by 5 % with one storm at the line.
pub fn choose(checks: &[StormCheck], paper_wf: f64) -> Option<Candidate> {
    let ok: Vec<&StormCheck> = checks
        .iter()
        .filter(|c| !c.paper && c.wf_sway <= paper_wf)
        .collect();
    let best = ok.iter().min_by(|a, b| a.mean_max.total_cmp(&b.mean_max))?;
    ok.iter()
        .filter(|c| c.mean_max <= best.mean_max + best.se_max)
        .min_by(|a, b| a.power.total_cmp(&b.power))
        .map(|c| c.cand)
}

/// What the study runs.
pub struct Options {
    /// The scenario (its controller the modern one).
    pub scenario: std::path::PathBuf,
    /// Output folder.
    pub out: std::path::PathBuf,
    /// Seeds of the storm check (the report's are 1..N: these are others).
    pub seeds: std::ops::RangeInclusive<u64>,
    /// Length of each storm, s.
    pub duration: f64,
    /// Parallel runs.
    pub jobs: usize,
}

/// The whole study: the grid's margins, the storms of the admissible
/// candidates, the choice; writes observer.md, observer.csv and the
/// estimator's curves (estimator.svg), returns the Markdown.
pub fn study(o: &Options) -> Result<String, String> {
    use dp_master::scenario::ValueSpec;
    let m = crate::models::from_scenario(
        &o.scenario,
        &[("plant.env.wind_gusts".into(), ValueSpec::Bool(false))],
        "plant",
        "controller",
    )?;
    let req = Required::default();
    let mut rows = vec![];
    let mut ok = vec![];
    for c in grid() {
        let r = analyse(&m, &c)?;
        if admissible(&r, &req) {
            ok.push(c);
        }
        rows.extend(r);
    }
    std::fs::create_dir_all(&o.out).map_err(|e| format!("{}: {e}", o.out.display()))?;
    // The paper's controller beside the candidates: dp_controller.fmu in
    // the modern FMU's folder.
    let sc = dp_master::scenario::Scenario::load(&o.scenario)?;
    let paper_fmu = sc
        .system
        .instances
        .iter()
        .find(|i| i.name == "controller")
        .map(|i| i.fmu.with_file_name("dp_controller.fmu"))
        .ok_or_else(|| format!("{}: no instance \"controller\"", o.scenario.display()))?;
    let checks = storm_check(
        &o.scenario,
        &ok,
        Some(&paper_fmu),
        o.seeds.clone(),
        o.duration,
        o.jobs,
        &o.out.join("runs"),
    )?;
    let paper_wf = checks
        .iter()
        .find(|c| c.paper)
        .map_or(f64::INFINITY, |c| c.wf_sway);
    let chosen = choose(&checks, paper_wf);
    let mut s = format!(
        "# Observer design of {}\n\nCommand: `dp-studies observer-design {} --seeds {}-{}`. Per axis, dp_controller_modern's observer and law as the FMU runs them (identified from its code at heading 0: five states per axis, the previous sample's thrust fed back), in the loop of `loop-analysis`: one-sample delay, zero-order hold, the pitch servo, the thrust gain, the ship's mass m and damping d linearised at rest in the scenario's mean weather. Margins nominal and the worst over true damping × {:?} and mass × {:?} (the controller unchanged). The estimator alone (measurement to low-frequency estimate, the force known): its attenuation at the wave model's ω0 and its phase lag at ω_n. Candidates: ω_n (all axes), the injections k4, k3 × a factor on the data set's, the wave model's λ.\n\nRequired on every axis: phase margin ≥ {:.0}° and gain margin ≥ ×{:.1} nominally, ≥ {:.0}° and ×{:.1} in the worst case of the grid (the loop-analysis test's minima for dp_controller's zones A–B and C).\n\n",
        o.scenario.display(),
        o.scenario.display(),
        o.seeds.start(),
        o.seeds.end(),
        DAMPING_FACTORS,
        MASS_FACTORS,
        req.pm,
        req.gm,
        req.worst_pm,
        req.worst_gm
    );
    s.push_str(&markdown(&rows, &req, chosen));
    storm_table(&mut s, o, &checks, chosen);
    if let Some(c) = chosen {
        estimator_plot(&m, &c, &o.out)?;
    }
    std::fs::write(o.out.join("observer.md"), &s).map_err(|e| e.to_string())?;
    let mut csv = String::from(
        "wn,wn_y,speed,lambda,axis,crossover,pm,gm_up,worst_pm,worst_gm,attenuation_db,lag_deg\n",
    );
    for x in &rows {
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{},{},{},{},{},{},{}",
            x.cand.wn,
            x.cand.wn_y,
            x.cand.speed,
            x.cand.lambda,
            AXES[x.axis],
            x.nominal.crossover,
            x.nominal.phase_margin,
            x.nominal.gain_up.map_or(f64::INFINITY, |g| g.0),
            x.worst_pm.0,
            x.worst_gm.unwrap_or(0.0),
            x.attenuation_db,
            x.lag_deg
        );
    }
    std::fs::write(o.out.join("observer.csv"), csv).map_err(|e| e.to_string())?;
    Ok(s)
}

/// The storm table of the study and its choice (Markdown, onto `s`).
fn storm_table(s: &mut String, o: &Options, checks: &[StormCheck], chosen: Option<Candidate>) {
    let _ = writeln!(
        *s,
        "\n## The admissible candidates in the storm\n\nSeeds {}–{} ({:.0} h each; the report compares the controllers on seeds 1–N, so the choice is not fitted to them). Pass: the scenario's verdict (radial error within its limit); interval: Wilson 95 %.\n\n| controller | ω_n surge, yaw / sway [rad/s] | k4, k3 × | λ | within the limit | 95 % interval | mean largest R [m] (± SE) | mean R [m] | mean power [kW] | sway demand, wave band std [kN] |\n|---|---|---|---|---|---|---|---|---|---|",
        o.seeds.start(),
        o.seeds.end(),
        o.duration / 3600.0
    );
    for c in checks {
        let (lo, hi) = crate::stats::wilson(c.pass, c.n);
        let mark = if !c.paper && Some(c.cand) == chosen {
            " **chosen**"
        } else {
            ""
        };
        let tuning = if c.paper {
            "| dp_controller | (its own) | | ".to_string()
        } else {
            format!(
                "| modern | {:.3} / {:.3} | {:.1} | {:.2} ",
                c.cand.wn, c.cand.wn_y, c.cand.speed, c.cand.lambda
            )
        };
        let _ = writeln!(
            *s,
            "{tuning}| {} of {}{mark} | {:.0}–{:.0} % | {:.2} ± {:.2} | {:.3} | {:.0} | {:.1} |",
            c.pass,
            c.n,
            100.0 * lo,
            100.0 * hi,
            c.mean_max,
            c.se_max,
            c.mean_r,
            c.power,
            c.wf_sway / 1e3
        );
    }
    if let Some(c) = chosen {
        let _ = writeln!(
            *s,
            "\nChosen (of the candidates with no more wave-band sway demand than dp_controller's on the same storms, within one standard error of the smallest mean largest error, the least mean power; Breiman's one-standard-error rule): ω_n {:.3} rad/s (surge, yaw), {:.3} rad/s (sway), k4 and k3 × {:.1}, λ {:.2}. The data set's defaults (fmu-controller-modern/resources/controller_modern.toml) are this candidate.\n\n![estimator](estimator.svg)\n",
            c.wn, c.wn_y, c.speed, c.lambda
        );
    }
}

/// The estimator's gain curves of the chosen candidate (estimator.svg).
fn estimator_plot(m: &Models, c: &Candidate, out: &std::path::Path) -> Result<(), String> {
    let curves = estimator_curves(m, c)?;
    let series = curves
        .iter()
        .enumerate()
        .map(|(k, v)| dp_plot::Series {
            label: AXES[k].to_string(),
            points: v
                .iter()
                .map(|(w, db, _)| (*w, 10f64.powf(db / 20.0)))
                .collect(),
            colour: k,
            dashed: false,
        })
        .collect();
    dp_plot::lines(
        &out.join("estimator.svg"),
        &dp_plot::Lines {
            title: "Estimator: measured position to low-frequency estimate, |H(jω)|".into(),
            x_label: "ω [rad/s]".into(),
            y_label: "|H|".into(),
            log_x: true,
            log_y: true,
            range: None,
            equal: false,
            series,
            marks: vec![],
        },
    )?;
    Ok(())
}
