//! The plant model of the paper (sections 2.3, 2.4, 3): low-frequency
//! surge–sway–yaw equations in velocities relative to the water, first-order
//! wave motions superposed, waves, wave drift, wind, current, seven
//! controllable-pitch propulsors with their servos and interactions, and the
//! sensors. Plain Rust: no FMI here.

use crate::data::{column, interp, Kind, Vessel};
use crate::weather::*;
use dp_math::{cmul, wrap};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Number of propulsors.
pub const UNITS: usize = 7;
/// The state vector's layout: the low-frequency position and heading
/// (earth axes), the velocities (ship axes), then per propulsor its pitch
/// and the pitch's rate of change (the servo's second state).
mod ix {
    /// North of the well-head, m.
    pub const NORTH: usize = 0;
    /// East of the well-head, m.
    pub const EAST: usize = 1;
    /// Heading ψ, rad.
    pub const PSI: usize = 2;
    /// Surge velocity u over ground, m/s.
    pub const U: usize = 3;
    /// Sway velocity v over ground, m/s.
    pub const V: usize = 4;
    /// Yaw rate r, rad/s.
    pub const R: usize = 5;
    /// The first propulsor state.
    pub const PITCH0: usize = 6;
    /// Pitch-diameter ratio of propulsor `i`.
    pub const fn pitch(i: usize) -> usize {
        PITCH0 + 2 * i
    }
    /// Its rate of change, 1/s.
    pub const fn pitch_rate(i: usize) -> usize {
        PITCH0 + 2 * i + 1
    }
}
const NX: usize = ix::pitch(UNITS);

/// Parameters of a run. Defaults are the paper's storm (section 4.4).
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    /// Seed of every random process and noise source.
    pub seed: u64,
    /// Significant wave height, m.
    pub hs: f64,
    /// Wave period (T1 or Tz, see `period_def`), s.
    pub t_mean: f64,
    /// Which period `t_mean` is.
    pub period_def: PeriodDef,
    /// Direction the waves travel, rad from north.
    pub wave_dir: f64,
    /// Number of wave components. The slowly varying drift (Newman's
    /// approximation, a sum over pairs) needs a fine frequency spacing:
    /// 400 components over 0.2–2.0 rad/s (spacing 0.0045 rad/s) give the
    /// mean radial error of the storm within its seed sampling error (2 %)
    /// of 1600 components; 200 over 0.15–3.0 rad/s were 7 % low.
    pub wave_components: usize,
    /// Lowest wave frequency, rad/s (0.2: below it, an ITTC sea of mean
    /// period T1 holds the share exp(−691/(T1⁴·0.2⁴)) of its energy: 0.14 %
    /// at T1 = 16 s).
    pub wave_omega_min: f64,
    /// Highest wave frequency, rad/s (2.0: above it, an ITTC sea holds
    /// about 691/(T1⁴·2.0⁴) of its energy: 0.2 % at the storm's T1 = 12 s).
    pub wave_omega_max: f64,
    /// Current speed over ground, m/s.
    pub current_speed: f64,
    /// Direction the current flows, rad from north.
    pub current_dir: f64,
    /// Slow current variation: standard deviation as a fraction of the speed.
    pub current_var: f64,
    /// Time constant of the slow current variation, s.
    pub current_tau: f64,
    /// Mean wind speed at `wind_height`, m/s.
    pub wind_speed: f64,
    /// Direction the wind travels, rad from north.
    pub wind_dir: f64,
    /// Direction variation: the band ±wind_dir_var holds 3σ of the direction.
    pub wind_dir_var: f64,
    /// Gusts on.
    pub wind_gusts: bool,
    /// The gust spectrum.
    pub gust_spectrum: GustSpectrum,
    /// Reference height of the wind speed, m.
    pub wind_height: f64,
    /// Water depth, m.
    pub water_depth: f64,
    /// Transponder position relative to the well-head (north, east), m.
    pub transponder: [f64; 2],
    /// Initial low-frequency state: north, east, heading, u, v, r.
    pub init: [f64; 6],
    /// Internal integration step, s.
    pub dt: f64,
    /// Acoustic update period, s.
    pub acoustic_period: f64,
    /// Acoustic noise σ per axis, m.
    pub acoustic_noise: f64,
    /// Gyro noise σ, rad.
    pub gyro_noise: f64,
    /// Wind speed sensor noise σ, m/s.
    pub wind_speed_noise: f64,
    /// Wind direction sensor noise σ, rad.
    pub wind_dir_noise: f64,
    /// Unit availability.
    pub avail: [bool; UNITS],
    /// Unit thrust limit, fraction of rated.
    pub limit: [f64; UNITS],
    /// Initial pitch ratio per unit.
    pub init_pd: [f64; UNITS],
}

// `Params::default()` is the variable table's start values: it is
// implemented in `fmu.rs`, next to the table (one source of truth).

/// Everything the plant reports at a communication point.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Outputs {
    /// Acoustic position relative to the transponder, ship axes, m.
    pub sensor_pos: [f64; 2],
    /// Gyro heading, rad in (−π, π].
    pub sensor_heading: f64,
    /// Measured relative wind speed, m/s.
    pub sensor_wind_speed: f64,
    /// Measured relative wind direction (where it travels, off the bow), rad.
    pub sensor_wind_dir: f64,
    /// True position (LF + WF), north, east, m; heading, rad.
    pub pos: [f64; 3],
    /// Low-frequency north, east, heading.
    pub pos_lf: [f64; 3],
    /// Wave-frequency surge, sway (m), yaw (rad).
    pub wf: [f64; 3],
    /// Velocities over ground u, v (m/s), r (rad/s).
    pub vel: [f64; 3],
    /// Distance of the CoG from the well-head, m.
    pub radial_error: f64,
    /// Actual pitch ratio per unit.
    pub pitch: [f64; UNITS],
    /// Thrust per unit along its axis, N.
    pub thrust: [f64; UNITS],
    /// Shaft power per unit, W.
    pub power: [f64; UNITS],
    /// Total shaft power, W.
    pub power_total: f64,
    /// Propulsor force and moment (X, Y, N).
    pub load_thrust: [f64; 3],
    /// Wind force and moment.
    pub load_wind: [f64; 3],
    /// Current (hydrodynamic) force and moment, incl. damping.
    pub load_current: [f64; 3],
    /// Wave drift force and moment.
    pub load_drift: [f64; 3],
    /// Wave elevation at the CoG, m.
    pub wave_elevation: f64,
    /// True wind speed and direction at the ship (travel direction), m/s, rad.
    pub wind: [f64; 2],
}

/// Commands: pitch ratio per unit.
pub type Commands = [f64; UNITS];

/// One wave component with its tables on the direction grid.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct WaveComp {
    a: f64,
    w: f64,
    k: f64,
    eps: f64,
    /// Encounter frequency.
    we: f64,
    /// RAO (re, im) for surge, sway, yaw at each direction of the grid.
    rao: Vec<[f64; 6]>,
    /// Drift amplitudes a·√|D| for surge, sway, yaw at each direction
    /// of the grid (D: the mean drift coefficient at the encounter
    /// frequency); Newman's approximation sums these.
    drift_amp: Vec<[f64; 3]>,
}

/// The random sea and its current-dependent tables.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct Sea {
    comps: Vec<WaveComp>,
    /// Σ aᵢ² Dᵢ per direction of the grid (surge, sway, yaw): the sign
    /// of the slowly varying drift (linear in D, so interpolating these
    /// sums is interpolating the coefficients).
    drift_mean: Vec<[f64; 3]>,
    /// Current (speed, dir) the encounter frequencies were computed for.
    key: (f64, f64),
}

/// The gust field.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct Wind {
    /// Unit-amplitude-scaled longitudinal and transverse harmonics.
    u: Harmonics,
    v: Harmonics,
    /// Mean speed the amplitudes were built for.
    key: f64,
    seed: u64,
}

/// Entries of the environment cache: an RK4 step evaluates the environment
/// at three times (t, t + h/2, t + h) and the outputs at the step's end
/// reuse the last; four hold a step and the next one's start without
/// recomputing.
const ENV_CACHE_ENTRIES: usize = 4;

/// Wave phasors and gust values at recently used times: the RK4 stage at
/// t + h is the next step's start and the output time, so each set of
/// harmonics is evaluated once per time. A pure cache: the numbers are the
/// same as recomputed ones, and it is not part of the saved FMU state.
#[derive(Clone, Debug, Default)]
struct EnvCache {
    entries: Vec<(u64, Vec<[f64; 2]>, [f64; 2])>,
    next: usize,
    /// The wave tables at one pair of neighbouring directions of the grid,
    /// contiguous and premultiplied, for the sums over the components.
    slice: Option<DirSlice>,
}

/// The wave components' tables at directions j and j + 1 of the grid, laid
/// out contiguously: a·H at j and a·(H_{j+1} − H_j) for the motions, a√|D|
/// at j and its difference for the drift. Rebuilt when the ship turns into
/// another grid interval (rarely: the grid is 15° wide) or the sea's
/// tables change; derived data, not part of the saved state.
#[derive(Clone, Debug)]
struct DirSlice {
    j: usize,
    a: Vec<f64>,
    rao0: Vec<[f64; 6]>,
    drao: Vec<[f64; 6]>,
    amp0: Vec<[f64; 3]>,
    damp: Vec<[f64; 3]>,
}

/// Wave and gust phasors on the half-step grid t0 + j·dt/2, advanced by
/// rotation (one complex multiplication per harmonic and half step instead
/// of a sine and a cosine). Part of the state: the numbers depend on the
/// grid points passed, which are the same whatever the communication steps.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
struct GridPhasors {
    valid: bool,
    j: u64,
    /// e^{i(ω_e t + ε)} per wave component, (re, im).
    wave: Vec<[f64; 2]>,
    wave_rot: Vec<[f64; 2]>,
    /// e^{i(ω t + φ)} per gust harmonic, longitudinal then transverse.
    gust: Vec<[f64; 2]>,
    gust_rot: Vec<[f64; 2]>,
}

/// Share of the dead zone by which an open valve stays open past the
/// command's side (hysteresis, so that it does not chatter at the switch).
const VALVE_HYSTERESIS: f64 = 0.25;

/// The tunnel servo's stroke rate falls linearly with blade load, to this
/// share less at full pitch when moving further from zero (a hydraulic
/// on/off valve drives the blades against their hydrodynamic load; the
/// paper's servo, section 3.4, runs slower loaded than unloaded). A
/// modelling assumption with no measured source; no test isolates it.
const TUNNEL_STROKE_LOAD_SLOWDOWN: f64 = 0.3;

/// The propellers' axial-flow thrust factor 1 − loss·u_r/U_ref is a linear
/// law fitted for inflow from ahead; for flow from astern (u_r < 0) it rises
/// above 1, and is not extrapolated beyond a 50 % gain.
const MAX_AXIAL_THRUST_FACTOR: f64 = 1.5;

/// Harmonics per gust component (longitudinal, lateral) over
/// [`GUST_BAND`]: bins 2π·1.0/150 ≈ 0.042 rad/s wide, each harmonic at a
/// random frequency inside its bin, so the record does not repeat.
const GUST_HARMONICS: usize = 150;

/// Harmonics of the slow current variation (speed and direction each),
/// over [`CURRENT_BAND`] × 1/τ: the first-order spectrum's corner 1/τ sits
/// mid-band, two decades wide (0.1/τ to 10/τ).
const CURRENT_HARMONICS: usize = 30;
/// The current variation's band in units of 1/τ (τ = `env.current_tau`).
const CURRENT_BAND: (f64, f64) = (0.1, 10.0);

/// Random streams and noise channels, one per process, so that no two draw
/// the same numbers from one seed (ChaCha8 streams of the seed; the wind's
/// own seed is the plant seed mixed with [`WIND_SEED_MIX`]).
mod stream {
    /// The longitudinal gust phases and frequencies (of the wind seed).
    pub const GUST_U: u64 = 1;
    /// The lateral gust phases and frequencies (of the wind seed).
    pub const GUST_V: u64 = 2;
    /// The slow current variation (of the plant seed).
    pub const CURRENT: u64 = 3;
    /// Acoustic position noise (x at index 2k, y at 2k + 1).
    pub const ACOUSTIC: u64 = 10;
    /// Gyro noise.
    pub const GYRO: u64 = 11;
    /// Wind-speed sensor noise.
    pub const WIND_SPEED: u64 = 12;
    /// Wind-direction sensor noise.
    pub const WIND_DIR: u64 = 13;
}

/// The wind's seed from the plant seed: a multiplicative hash (the golden
/// ratio's 64-bit constant) plus an offset, so that the wind's phases are
/// not the waves' (which come from the plant seed itself).
const WIND_SEED_MIX: (u64, u64) = (0x9e37_79b9_7f4a_7c15, 17);

/// The dynamic state of the plant.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct State {
    /// Internal steps taken: the last grid point passed is t0 + k·dt.
    pub k: u64,
    /// Start time.
    pub t0: f64,
    /// Current time.
    pub t: f64,
    x: [f64; NX],
    valve: [i8; UNITS],
    sea: Sea,
    wind: Wind,
    current_var: [Harmonics; 2],
    held_pos: [f64; 2],
    /// Time of the last acoustic update.
    pub last_fix: f64,
    /// The drift force of the last step (at its midpoint), N, N·m.
    drift_step: [f64; 3],
    grid: std::cell::RefCell<GridPhasors>,
    #[serde(skip)]
    cache: std::cell::RefCell<EnvCache>,
}

/// Loads from one evaluation of the equations.
#[derive(Clone, Copy, Debug, Default)]
struct Loads {
    thrust: [f64; 3],
    /// The ideal-fluid part of the hydrodynamic loads of the relative flow:
    /// the added-mass Coriolis terms −C_A(ν_r)·ν_r, whose yaw part at
    /// r = 0 is the Munk moment −(a22 − a11)·u_r·v_r.
    ideal: [f64; 3],
    wind: [f64; 3],
    current: [f64; 3],
    drift: [f64; 3],
    unit_thrust: [f64; UNITS],
    wind_true: [f64; 2],
    wind_rel: [f64; 2],
}

/// The plant: vessel data plus the fixed parameters.
pub struct Plant {
    /// The vessel data set.
    pub vessel: Vessel,
    /// Fixed parameters (tunable ones are passed to each step).
    pub params: Params,
    minv: [[f64; 3]; 3],
    mu_grid: Vec<f64>,
    acoustic_every: u64,
    cur: CurrentTables,
    wind_tab: [Vec<f64>; 4],
    thrust_tab: (Vec<f64>, Vec<f64>),
    /// Indices of the main propellers and of the stern tunnels, from the
    /// data set's layout (checked when it is read): the paper's
    /// propeller–stern-thruster interaction X_prop(…, T_s).
    props: Vec<usize>,
    stern: Vec<usize>,
}

struct CurrentTables {
    beta: Vec<f64>,
    cx: Vec<f64>,
    cy: Vec<f64>,
    cn: Vec<f64>,
}

/// M = M_RB + M_A of a vessel (surge, sway, yaw).
fn mass_matrix(v: &Vessel) -> [[f64; 3]; 3] {
    let s = &v.ship;
    let a = &v.added_mass;
    [
        [s.mass + a.a11, 0.0, 0.0],
        [0.0, s.mass + a.a22, a.a26],
        [0.0, a.a62, s.iz + a.a66],
    ]
}

/// A standard normal number that depends only on (seed, channel, index):
/// counter-based, so noise does not depend on the step pattern.
pub fn noise(seed: u64, channel: u64, index: u64) -> f64 {
    let mut r = ChaCha8Rng::seed_from_u64(seed);
    r.set_stream(channel);
    r.set_word_pos(index as u128 * 64);
    r.sample(StandardNormal)
}

impl State {
    /// Pitch ratio of unit `i` (the servo's position).
    pub fn pitch(&self, i: usize) -> f64 {
        self.x[ix::pitch(i)]
    }

    /// Check that the vectors of a restored state fit together (a state
    /// read from bytes may be truncated or from another build).
    pub fn check_shape(&self) -> Result<(), String> {
        let h = |name: &str, x: &Harmonics| -> Result<(), String> {
            if x.amp.len() != x.omega.len() || x.amp.len() != x.phase.len() {
                return Err(format!(
                    "{name}: {} amplitudes, {} frequencies, {} phases",
                    x.amp.len(),
                    x.omega.len(),
                    x.phase.len()
                ));
            }
            Ok(())
        };
        h("gust (longitudinal)", &self.wind.u)?;
        h("gust (transverse)", &self.wind.v)?;
        h("current variation (speed)", &self.current_var[0])?;
        h("current variation (direction)", &self.current_var[1])?;
        let g = self.grid.borrow();
        if g.valid {
            let n = self.sea.comps.len();
            let m = self.wind.u.amp.len() + self.wind.v.amp.len();
            if g.wave.len() != n
                || g.wave_rot.len() != n
                || g.gust.len() != m
                || g.gust_rot.len() != m
            {
                return Err(format!(
                    "phasors: {} wave and {} gust phasors for {n} wave components and {m} gust harmonics",
                    g.wave.len(),
                    g.gust.len()
                ));
            }
        }
        if self.x.iter().any(|v| !v.is_finite()) {
            return Err("the state vector holds a value that is not finite".into());
        }
        Ok(())
    }
}

impl Plant {
    /// Check a restored state against this plant: its shape, and the
    /// direction grid of every wave component's RAO and drift tables.
    pub fn check_state(&self, s: &State) -> Result<(), String> {
        s.check_shape()?;
        let n = self.mu_grid.len();
        if let Some((i, _)) = s
            .sea
            .comps
            .iter()
            .enumerate()
            .find(|(_, c)| c.rao.len() != n || c.drift_amp.len() != n)
        {
            return Err(format!(
                "wave component {i} has tables for {} directions; the vessel data set has {n}",
                s.sea.comps[i].rao.len()
            ));
        }
        if s.sea.drift_mean.len() != n {
            return Err(format!(
                "the sea's drift sums cover {} directions; the vessel data set has {n}",
                s.sea.drift_mean.len()
            ));
        }
        Ok(())
    }

    /// Build the plant; checks the parameters that depend on each other.
    pub fn new(vessel: Vessel, params: Params) -> Result<Plant, String> {
        let p = &params;
        let ratio = p.acoustic_period / p.dt;
        if (ratio - ratio.round()).abs() > 1e-9 || ratio.round() < 1.0 {
            return Err(format!(
                "sensor.acoustic_period = {} s must be a whole multiple of sim.dt = {} s",
                p.acoustic_period, p.dt
            ));
        }
        if p.wave_omega_min >= p.wave_omega_max {
            return Err(format!(
                "env.wave_omega_min = {} must be below env.wave_omega_max = {}",
                p.wave_omega_min, p.wave_omega_max
            ));
        }
        let m = mass_matrix(&vessel);
        let det = m[1][1] * m[2][2] - m[1][2] * m[2][1];
        if det <= 0.0 {
            return Err("vessel data: the sway-yaw mass matrix is not positive definite".into());
        }
        let minv = [
            [1.0 / m[0][0], 0.0, 0.0],
            [0.0, m[2][2] / det, -m[1][2] / det],
            [0.0, -m[2][1] / det, m[1][1] / det],
        ];
        let c = &vessel.current_loads;
        let cur = CurrentTables {
            beta: c.beta_deg.clone(),
            cx: c.cx.clone(),
            cy: c.cy.clone(),
            cn: c.cn.clone(),
        };
        let w = &vessel.wind_loads;
        let wind_tab = [
            w.gamma_deg.clone(),
            w.cx.clone(),
            w.cy.clone(),
            w.cn.clone(),
        ];
        let thrust_tab = (
            vessel.propulsion.pd.clone(),
            vessel.propulsion.thrust_fraction.clone(),
        );
        let mu_grid = vessel.motion_rao.mu_deg.clone();
        let group = |prefix: &str| -> Vec<usize> {
            (0..vessel.propulsor.len())
                .filter(|&i| vessel.propulsor[i].name.starts_with(prefix))
                .collect()
        };
        Ok(Plant {
            props: group("prop_"),
            stern: group("stern_"),
            acoustic_every: ratio.round() as u64,
            minv,
            mu_grid,
            cur,
            wind_tab,
            thrust_tab,
            vessel,
            params,
        })
    }

    fn build_sea(&self, p: &Params, rng: &mut ChaCha8Rng) -> Sea {
        let spec = IttcSpectrum::new(p.hs, p.t_mean, p.period_def);
        let n = p.wave_components;
        let (lo, hi) = (p.wave_omega_min, p.wave_omega_max);
        let dw = (hi - lo) / n as f64;
        let g = self.vessel.ship.g;
        let comps = (0..n)
            .map(|i| {
                let w = lo + dw * (i as f64 + rng.gen::<f64>());
                let eps = 2.0 * PI * rng.gen::<f64>();
                let a = (2.0 * spec.density(w) * dw).sqrt();
                WaveComp {
                    a,
                    w,
                    k: wave_number(w, p.water_depth, g),
                    eps,
                    we: w,
                    rao: vec![],
                    drift_amp: vec![],
                }
            })
            .collect();
        let mut sea = Sea {
            comps,
            drift_mean: vec![],
            key: (f64::NAN, f64::NAN),
        };
        self.encounter(&mut sea, p.current_speed, p.current_dir, p.wave_dir);
        sea
    }

    /// Encounter frequencies for the ship at rest over ground in a current,
    /// and the per-component tables at those frequencies.
    fn encounter(&self, sea: &mut Sea, vc: f64, dir_c: f64, dir_w: f64) {
        let r = &self.vessel.motion_rao;
        let d = &self.vessel.drift;
        let nmu = self.mu_grid.len();
        let mut mean = vec![[0.0f64; 3]; nmu];
        for c in sea.comps.iter_mut() {
            // The ship moves through the water at −V_c: ω_e = ω + k V_c cos(ψ_wa − ψ_c).
            c.we = c.w + c.k * vc * (dir_w - dir_c).cos();
            let we = c.we.max(1e-3);
            c.rao = (0..nmu)
                .map(|j| {
                    let mut o = [0.0; 6];
                    let tabs = [
                        (&r.surge_amp, &r.surge_phase_deg),
                        (&r.sway_amp, &r.sway_phase_deg),
                        (&r.yaw_amp, &r.yaw_phase_deg),
                    ];
                    for (q, (amp, ph)) in tabs.iter().enumerate() {
                        let am = interp(&r.omega, &column(amp, j), we);
                        let pr = interp(&r.omega, &column(ph, j), we).to_radians();
                        o[2 * q] = am * pr.cos();
                        o[2 * q + 1] = am * pr.sin();
                    }
                    o
                })
                .collect();
            let coef: Vec<[f64; 3]> = self
                .mu_grid
                .iter()
                .map(|mu| {
                    let mut o = [0.0; 3];
                    for (q, tab) in [&d.surge, &d.sway, &d.yaw].iter().enumerate() {
                        // Interpolate the drift table in direction onto the RAO grid, then in frequency.
                        let col: Vec<f64> =
                            tab.iter().map(|row| interp(&d.mu_deg, row, *mu)).collect();
                        let wmin = d.omega[0];
                        o[q] = if we < wmin {
                            col[0] * (we / wmin).powi(4)
                        } else {
                            interp(&d.omega, &col, we)
                        };
                    }
                    o
                })
                .collect();
            for (j, d) in coef.iter().enumerate() {
                for q in 0..3 {
                    mean[j][q] += c.a * c.a * d[q];
                }
            }
            c.drift_amp = coef
                .iter()
                .map(|d| d.map(|x| c.a * x.abs().sqrt()))
                .collect();
        }
        sea.drift_mean = mean;
        sea.key = (vc, dir_c);
    }

    fn build_wind(&self, p: &Params, seed: u64) -> Wind {
        let mut w = Wind {
            u: Harmonics::default(),
            v: Harmonics::default(),
            key: f64::NAN,
            seed,
        };
        self.scale_wind(&mut w, p);
        w
    }

    /// (Re)build gust amplitudes for the mean speed; frequencies and phases
    /// come from the seed, so a speed change keeps the same realisation.
    fn scale_wind(&self, w: &mut Wind, p: &Params) {
        let u0 = p.wind_speed.max(0.1);
        let z = p.wind_height;
        let mut r1 = ChaCha8Rng::seed_from_u64(w.seed);
        r1.set_stream(stream::GUST_U);
        let (lo, hi) = GUST_BAND;
        let spec = p.gust_spectrum;
        w.u = Harmonics::from_spectrum(
            |x| spec.density(x, u0, z),
            lo,
            hi,
            GUST_HARMONICS,
            true,
            &mut r1,
        );
        let mut r2 = ChaCha8Rng::seed_from_u64(w.seed);
        r2.set_stream(stream::GUST_V);
        let v = Harmonics::from_spectrum(
            |x| spec.density(x, u0, z),
            lo,
            hi,
            GUST_HARMONICS,
            true,
            &mut r2,
        );
        let sigma_v = p.wind_speed * p.wind_dir_var.tan() / 3.0;
        let var = v.variance();
        w.v = v.scaled(if var > 0.0 { sigma_v / var.sqrt() } else { 0.0 });
        w.key = p.wind_speed;
    }

    /// The initial state.
    pub fn init(&self, t0: f64) -> State {
        let p = &self.params;
        let mut rng = ChaCha8Rng::seed_from_u64(p.seed);
        let sea = self.build_sea(p, &mut rng);
        let wind = self.build_wind(
            p,
            p.seed
                .wrapping_mul(WIND_SEED_MIX.0)
                .wrapping_add(WIND_SEED_MIX.1),
        );
        let mut r3 = ChaCha8Rng::seed_from_u64(p.seed);
        r3.set_stream(stream::CURRENT);
        let (lo, hi) = (
            CURRENT_BAND.0 / p.current_tau,
            CURRENT_BAND.1 / p.current_tau,
        );
        let cs = Harmonics::from_spectrum(
            |w| first_order_density(w, 1.0, p.current_tau),
            lo,
            hi,
            CURRENT_HARMONICS,
            true,
            &mut r3,
        );
        let cd = Harmonics::from_spectrum(
            |w| first_order_density(w, 1.0, p.current_tau),
            lo,
            hi,
            CURRENT_HARMONICS,
            true,
            &mut r3,
        );
        let mut x = [0.0; NX];
        x[..ix::PITCH0].copy_from_slice(&p.init);
        for i in 0..UNITS {
            x[ix::pitch(i)] = p.init_pd[i];
        }
        let mut s = State {
            k: 0,
            t0,
            t: t0,
            x,
            valve: [0; UNITS],
            sea,
            wind,
            current_var: [cs, cd],
            held_pos: [0.0; 2],
            last_fix: t0,
            drift_step: [0.0; 3],
            grid: Default::default(),
            cache: Default::default(),
        };
        s.drift_step = self.drift(&s, t0, s.x[ix::PSI], p);
        self.acoustic_fix(&mut s, p);
        s
    }

    fn current_at(&self, s: &State, p: &Params, t: f64) -> (f64, f64) {
        if p.current_var > 0.0 {
            let sp = p.current_speed * (1.0 + p.current_var * s.current_var[0].value(t)).max(0.0);
            let dir = p.current_dir + p.current_var * s.current_var[1].value(t);
            (sp, dir)
        } else {
            (p.current_speed, p.current_dir)
        }
    }

    /// Index of the cache entry for time t (computed if missing).
    fn env_entry(&self, s: &State, p: &Params, t: f64) -> usize {
        let mut c = s.cache.borrow_mut();
        let key = t.to_bits();
        if let Some(i) = c.entries.iter().position(|e| e.0 == key) {
            return i;
        }
        // ENV_CACHE_ENTRIES entries, reused in turn (their buffers too: no
        // allocation per time once they exist).
        let i = if c.entries.len() < ENV_CACHE_ENTRIES {
            c.entries.push((key, Vec::new(), [0.0; 2]));
            c.entries.len() - 1
        } else {
            let i = c.next;
            c.next = (i + 1) % ENV_CACHE_ENTRIES;
            i
        };
        let mut buf = std::mem::take(&mut c.entries[i].1);
        let gust = self.phasors(s, p, t, &mut buf);
        c.entries[i] = (key, buf, gust);
        i
    }

    /// Wave phasors (cos, sin) into `wave` and the gust values at t: by
    /// rotation on the half-step grid, directly elsewhere.
    fn phasors(&self, s: &State, p: &Params, t: f64, wave: &mut Vec<[f64; 2]>) -> [f64; 2] {
        let half = 0.5 * p.dt;
        let x = (t - s.t0) / half;
        let j = x.round();
        let on_grid = j >= 0.0 && (x - j).abs() < 1e-9;
        let gusts = |g: &[[f64; 2]]| -> [f64; 2] {
            if !p.wind_gusts {
                return [0.0, 0.0];
            }
            let nu = s.wind.u.amp.len();
            let su: f64 = s
                .wind
                .u
                .amp
                .iter()
                .zip(&g[..nu])
                .map(|(a, q)| a * q[0])
                .sum();
            let sv: f64 = s
                .wind
                .v
                .amp
                .iter()
                .zip(&g[nu..])
                .map(|(a, q)| a * q[0])
                .sum();
            [su, sv]
        };
        let direct_gust = |t: f64| -> Vec<[f64; 2]> {
            let h = |hm: &Harmonics| {
                hm.omega
                    .iter()
                    .zip(&hm.phase)
                    .map(|(w, ph)| {
                        let (sn, cs) = (w * t + ph).sin_cos();
                        [cs, sn]
                    })
                    .collect::<Vec<_>>()
            };
            let mut v = h(&s.wind.u);
            v.extend(h(&s.wind.v));
            v
        };
        let direct_wave = |t: f64| -> Vec<[f64; 2]> {
            s.sea
                .comps
                .iter()
                .map(|w| {
                    let (sn, cs) = (w.we * (t - s.t0) + w.eps).sin_cos();
                    [cs, sn]
                })
                .collect()
        };
        if !on_grid {
            let g = direct_gust(t);
            *wave = direct_wave(t);
            return gusts(&g);
        }
        let j = j as u64;
        let mut g = s.grid.borrow_mut();
        if !g.valid || j < g.j {
            let rot = |w: f64| {
                let (sn, cs) = (w * half).sin_cos();
                [cs, sn]
            };
            *g = GridPhasors {
                valid: true,
                j,
                wave: direct_wave(t),
                wave_rot: s.sea.comps.iter().map(|w| rot(w.we)).collect(),
                gust: direct_gust(t),
                gust_rot: s
                    .wind
                    .u
                    .omega
                    .iter()
                    .chain(&s.wind.v.omega)
                    .map(|w| rot(*w))
                    .collect(),
            };
        }
        while g.j < j {
            let GridPhasors {
                wave,
                wave_rot,
                gust,
                gust_rot,
                ..
            } = &mut *g;
            for (q, r) in wave.iter_mut().zip(wave_rot.iter()) {
                *q = cmul(*q, *r);
            }
            for (q, r) in gust.iter_mut().zip(gust_rot.iter()) {
                *q = cmul(*q, *r);
            }
            g.j += 1;
        }
        wave.clear();
        wave.extend_from_slice(&g.wave);
        gusts(&g.gust)
    }

    fn wind_at(&self, s: &State, p: &Params, t: f64) -> [f64; 2] {
        let k = self.env_entry(s, p, t);
        let [du, dv] = s.cache.borrow().entries[k].2;
        let along = p.wind_speed + du;
        let (sn, cs) = p.wind_dir.sin_cos();
        [along * cs - dv * sn, along * sn + dv * cs]
    }

    /// First-order motions (surge, sway, yaw) and the elevation at time t.
    fn wave_frequency(&self, s: &State, p: &Params, t: f64, psi: f64) -> ([f64; 3], f64) {
        let mu = wrap(p.wave_dir - psi).to_degrees();
        let (j, f, sign) = self.mu_index(mu);
        let mut out = [0.0; 3];
        let mut zeta = 0.0;
        let k = self.env_entry(s, p, t);
        self.ensure_slice(s, j);
        let cache = s.cache.borrow();
        let sl = cache.slice.as_ref().expect("slice just made");
        for (((a, r0), dr), &[cs, sn]) in
            sl.a.iter()
                .zip(&sl.rao0)
                .zip(&sl.drao)
                .zip(&cache.entries[k].1)
        {
            zeta += a * cs;
            for q in 0..3 {
                // Re{a H e^{i(ωt+ε)}}, a H interpolated in direction.
                let re = r0[2 * q] + f * dr[2 * q];
                let im = r0[2 * q + 1] + f * dr[2 * q + 1];
                out[q] += re * cs - im * sn;
            }
        }
        out[1] *= sign;
        out[2] *= sign;
        (out, zeta)
    }

    fn mu_index(&self, mu_deg: f64) -> (usize, f64, f64) {
        let sign = if mu_deg < 0.0 { -1.0 } else { 1.0 };
        let m = mu_deg.abs();
        let g = &self.mu_grid;
        let n = g.len();
        if m >= g[n - 1] {
            return (n - 1, 0.0, sign);
        }
        let j = g.partition_point(|v| *v <= m).max(1) - 1;
        (j, (m - g[j]) / (g[j + 1] - g[j]), sign)
    }

    /// Make sure the cache holds the direction slice for grid interval j.
    fn ensure_slice(&self, s: &State, j: usize) {
        let mut c = s.cache.borrow_mut();
        if c.slice.as_ref().is_some_and(|d| d.j == j) {
            return;
        }
        let j1 = (j + 1).min(self.mu_grid.len() - 1);
        let comps = &s.sea.comps;
        c.slice = Some(DirSlice {
            j,
            a: comps.iter().map(|w| w.a).collect(),
            rao0: comps.iter().map(|w| w.rao[j].map(|x| w.a * x)).collect(),
            drao: comps
                .iter()
                .map(|w| std::array::from_fn(|q| w.a * (w.rao[j1][q] - w.rao[j][q])))
                .collect(),
            amp0: comps.iter().map(|w| w.drift_amp[j]).collect(),
            damp: comps
                .iter()
                .map(|w| std::array::from_fn(|q| w.drift_amp[j1][q] - w.drift_amp[j][q]))
                .collect(),
        });
    }

    /// Slowly varying drift (Newman's approximation, O(N) envelope form):
    /// F_q = sign(Σ aᵢ² D_q,i)·|Σ aᵢ √|D_q,i| e^{iθᵢ}|², the amplitudes aᵢ√|D|
    /// interpolated linearly in direction between the grid's tables.
    fn drift(&self, s: &State, t: f64, psi: f64, p: &Params) -> [f64; 3] {
        let mu = wrap(p.wave_dir - psi).to_degrees();
        let (j, f, sign) = self.mu_index(mu);
        let j1 = (j + 1).min(self.mu_grid.len() - 1);
        let mut z = [[0.0f64; 2]; 3];
        let k = self.env_entry(s, p, t);
        self.ensure_slice(s, j);
        let cache = s.cache.borrow();
        let sl = cache.slice.as_ref().expect("slice just made");
        for ((g0, dg), &[cs, sn]) in sl.amp0.iter().zip(&sl.damp).zip(&cache.entries[k].1) {
            for q in 0..3 {
                let amp = g0[q] + f * dg[q];
                z[q][0] += amp * cs;
                z[q][1] += amp * sn;
            }
        }
        let (m0, m1) = (s.sea.drift_mean[j], s.sea.drift_mean[j1]);
        let mut out = [0.0; 3];
        for q in 0..3 {
            let mean = m0[q] + f * (m1[q] - m0[q]);
            out[q] = mean.signum() * (z[q][0] * z[q][0] + z[q][1] * z[q][1]);
        }
        out[1] *= sign;
        out[2] *= sign;
        out
    }

    fn thrust_fraction(&self, pd: f64) -> f64 {
        interp(&self.thrust_tab.0, &self.thrust_tab.1, pd)
    }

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
    fn deriv(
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

    fn update_valves(&self, s: &mut State, p: &Params, cmd: &Commands) {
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

    /// One RK4 step of length h from s.t. The environment of the stages:
    /// the drift force once per step (at its midpoint, with the step's
    /// starting heading: its fastest content turns by a few per cent of a
    /// cycle in a step, so the midpoint value is the step's mean to second
    /// order), the wind (with its gusts) at each stage's time, from the
    /// phasors on the half-step grid (t, t + h/2, t + h), which the stages
    /// share: stages 2 and 3 use the same environment, as RK4 evaluates
    /// both at the midpoint.
    fn rk4(&self, s: &mut State, p: &Params, cmd: &Commands, h: f64) {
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

    fn acoustic_fix(&self, s: &mut State, p: &Params) {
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

    /// The state's sea with its encounter tables for `p`'s current and
    /// wave direction: the state's own when they are the ones it was made
    /// for, else a copy with the tables made anew.
    fn sea_for<'a>(&self, s: &'a State, p: &Params) -> std::borrow::Cow<'a, Sea> {
        if s.sea.key == (p.current_speed, p.current_dir) && p.wave_dir == self.params.wave_dir {
            return std::borrow::Cow::Borrowed(&s.sea);
        }
        let mut sea = s.sea.clone();
        self.encounter(&mut sea, p.current_speed, p.current_dir, p.wave_dir);
        std::borrow::Cow::Owned(sea)
    }

    /// The time mean of the slowly varying drift force the plant applies
    /// at heading `psi` (ship axes; N, N, N·m): Newman's approximation
    /// sign(Σ aᵢ² Dᵢ)·|Σ aᵢ √|Dᵢ| e^{iθᵢ}|² averages to sign(Σ aᵢ² Dᵢ)·Σ aᵢ² |Dᵢ|,
    /// with the drift coefficients Dᵢ at the wave direction relative to
    /// the bow and at the encounter frequencies of `p`'s current and wave
    /// direction (which may differ from the state's: the tables are made
    /// anew for them).
    pub fn mean_drift(&self, s: &State, p: &Params, psi: f64) -> [f64; 3] {
        let sea = self.sea_for(s, p);
        let mu = wrap(p.wave_dir - psi).to_degrees();
        let (j, f, sign) = self.mu_index(mu);
        let j1 = (j + 1).min(self.mu_grid.len() - 1);
        let mut abs = [0.0f64; 3];
        for c in &sea.comps {
            let (g0, g1) = (&c.drift_amp[j], &c.drift_amp[j1]);
            for q in 0..3 {
                let g = g0[q] + f * (g1[q] - g0[q]);
                abs[q] += g * g;
            }
        }
        let (m0, m1) = (sea.drift_mean[j], sea.drift_mean[j1]);
        let mut out = [0.0; 3];
        for q in 0..3 {
            out[q] = (m0[q] + f * (m1[q] - m0[q])).signum() * abs[q];
        }
        out[1] *= sign;
        out[2] *= sign;
        out
    }

    /// Variance of the wave-frequency surge, sway (m²) and yaw (rad²)
    /// the plant's realised wave components give at heading `psi`:
    /// Σ ½ aᵢ² |Hᵢ|², with the RAOs at the encounter frequencies of `p`'s
    /// current and wave direction (the time-domain record's variance, up
    /// to the finite record).
    pub fn wave_motion_variance(&self, s: &State, p: &Params, psi: f64) -> [f64; 3] {
        let sea = self.sea_for(s, p);
        let mu = wrap(p.wave_dir - psi).to_degrees();
        let (j, f, _) = self.mu_index(mu);
        let mut v = [0.0; 3];
        for c in &sea.comps {
            let (r0, r1) = (&c.rao[j], &c.rao[(j + 1).min(c.rao.len() - 1)]);
            for (q, vq) in v.iter_mut().enumerate() {
                let re = r0[2 * q] + f * (r1[2 * q] - r0[2 * q]);
                let im = r0[2 * q + 1] + f * (r1[2 * q + 1] - r0[2 * q + 1]);
                *vq += 0.5 * c.a * c.a * (re * re + im * im);
            }
        }
        v
    }

    /// The state vector of the ship at rest at heading `psi` with the
    /// servos standing at `pitch`.
    fn at_rest(s: &State, psi: f64, pitch: &Commands) -> [f64; NX] {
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

    /// Advance from `s.t` to `t_end` with commands held: whole internal
    /// steps on the grid t0 + k·dt, a shorter step where `t_end` is off it.
    pub fn step(&self, s: &mut State, p: &Params, cmd: &Commands, t_end: f64) {
        // Tunable environment: rebuild what depends on it.
        if s.sea.key != (p.current_speed, p.current_dir) {
            let mut sea = std::mem::replace(
                &mut s.sea,
                Sea {
                    comps: vec![],
                    drift_mean: vec![],
                    key: (0.0, 0.0),
                },
            );
            self.encounter(&mut sea, p.current_speed, p.current_dir, p.wave_dir);
            s.sea = sea;
            s.cache.borrow_mut().entries.clear();
            s.cache.borrow_mut().slice = None;
            s.grid.borrow_mut().valid = false;
        }
        if s.wind.key != p.wind_speed {
            let mut w = s.wind.clone();
            self.scale_wind(&mut w, p);
            s.wind = w;
            s.cache.borrow_mut().entries.clear();
            s.grid.borrow_mut().valid = false;
        }
        let dt = p.dt;
        let eps = 1e-9 * dt;
        loop {
            let next = s.t0 + (s.k + 1) as f64 * dt;
            if next <= t_end + eps {
                if s.k == 0 && (s.t - s.t0).abs() <= eps {
                    self.update_valves(s, p, cmd);
                }
                self.rk4(s, p, cmd, next - s.t);
                s.k += 1;
                s.t = next;
                if s.k.is_multiple_of(self.acoustic_every) {
                    self.acoustic_fix(s, p);
                }
                // The on-off valves switch at grid points only, whatever the
                // communication steps are.
                self.update_valves(s, p, cmd);
            } else {
                if t_end - s.t > eps {
                    self.rk4(s, p, cmd, t_end - s.t);
                    s.t = t_end;
                }
                break;
            }
        }
    }

    /// The outputs at the current time.
    pub fn outputs(&self, s: &State, p: &Params) -> Outputs {
        let t = s.t;
        let x = &s.x;
        // The drift force of the step that ended here (what moved the ship).
        let (drift, wind_e) = (s.drift_step, self.wind_at(s, p, t));
        let (_, ld) = self.deriv(s, p, t, x, &[0.0; UNITS], (drift, wind_e));
        let (wf, zeta) = self.wave_frequency(s, p, t, x[ix::PSI]);
        let (sp, cp) = x[ix::PSI].sin_cos();
        let north = x[ix::NORTH] + cp * wf[0] - sp * wf[1];
        let east = x[ix::EAST] + sp * wf[0] + cp * wf[1];
        let heading = wrap(x[ix::PSI] + wf[2]);
        let pr = &self.vessel.propulsion;
        let mut o = Outputs {
            sensor_pos: s.held_pos,
            pos: [north, east, heading],
            pos_lf: [x[ix::NORTH], x[ix::EAST], wrap(x[ix::PSI])],
            wf,
            vel: [x[ix::U], x[ix::V], x[ix::R]],
            radial_error: (north * north + east * east).sqrt(),
            load_thrust: ld.thrust,
            load_wind: ld.wind,
            load_current: [
                ld.current[0] + ld.ideal[0],
                ld.current[1] + ld.ideal[1],
                ld.current[2] + ld.ideal[2],
            ],
            load_drift: ld.drift,
            wave_elevation: zeta,
            wind: [
                (ld.wind_true[0].powi(2) + ld.wind_true[1].powi(2)).sqrt(),
                ld.wind_true[1].atan2(ld.wind_true[0]),
            ],
            thrust: ld.unit_thrust,
            ..Default::default()
        };
        for (i, un) in self.vessel.propulsor.iter().enumerate() {
            let pd = x[ix::pitch(i)];
            o.pitch[i] = pd;
            o.power[i] = if p.avail[i] {
                un.max_power
                    * (pr.zero_pitch_power
                        + (1.0 - pr.zero_pitch_power)
                            * (pd.abs() / un.pd_max).powf(pr.power_exponent))
            } else {
                0.0
            };
        }
        o.power_total = o.power.iter().sum();
        let k = s.k;
        o.sensor_heading = wrap(heading + p.gyro_noise * noise(p.seed, stream::GYRO, k));
        o.sensor_wind_speed =
            (ld.wind_rel[0] + p.wind_speed_noise * noise(p.seed, stream::WIND_SPEED, k)).max(0.0);
        o.sensor_wind_dir =
            wrap(ld.wind_rel[1] + p.wind_dir_noise * noise(p.seed, stream::WIND_DIR, k));
        o
    }
}

#[cfg(test)]
mod tests {
    //! The plain-Rust model without FMI: the equations of motion's
    //! structure and symmetries (the physics against independent figures
    //! is tests/tests/plant.rs, through the packaged FMU).
    use super::*;

    fn vessel() -> Vessel {
        Vessel::load(
            &std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("resources/vessels/pelican/vessel.toml"),
        )
        .unwrap()
    }

    fn calm() -> Params {
        Params {
            hs: 0.0,
            wind_speed: 0.0,
            current_speed: 0.0,
            wind_gusts: false,
            ..Params::default()
        }
    }

    #[test]
    fn the_mass_matrix_is_rigid_body_plus_added_mass_and_symmetric() {
        let v = vessel();
        let m = mass_matrix(&v);
        assert_eq!(m[0][0], v.ship.mass + v.added_mass.a11);
        assert_eq!(m[1][1], v.ship.mass + v.added_mass.a22);
        for (i, row) in m.iter().enumerate() {
            for (j, x) in row.iter().enumerate() {
                assert_eq!(*x, m[j][i], "M[{i}][{j}]");
            }
        }
        // Positive definite: the leading minors are positive.
        let d2 = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        let d3 = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
        assert!(m[0][0] > 0.0 && d2 > 0.0 && d3 > 0.0);
    }

    /// In calm water with the propulsors at zero pitch nothing acts: the
    /// ship stays exactly where it is.
    #[test]
    fn a_ship_at_rest_in_calm_water_stays_at_rest() {
        let p = calm();
        let plant = Plant::new(vessel(), p.clone()).unwrap();
        let mut s = plant.init(0.0);
        let zero: Commands = [0.0; UNITS];
        for k in 1..=100 {
            plant.step(&mut s, &p, &zero, k as f64);
        }
        let o = plant.outputs(&s, &p);
        assert_eq!(o.pos_lf[0], 0.0);
        assert_eq!(o.pos_lf[1], 0.0);
        assert!(o.pos_lf[2].abs() < 1e-15, "heading {}", o.pos_lf[2]);
        assert_eq!(plant.force_at_rest(&s, &p, 0.0, &zero, [0.0; 3]), [0.0; 3]);
    }

    /// The hull is symmetric about its centre plane: a current from
    /// starboard gives the mirror image of one from port (surge force the
    /// same, sway force and yaw moment opposite).
    #[test]
    fn current_loads_mirror_about_the_centre_plane() {
        let zero: Commands = [0.0; UNITS];
        let f = |dir_deg: f64| {
            let p = Params {
                current_speed: 1.0,
                current_dir: dir_deg.to_radians(),
                current_var: 0.0,
                ..calm()
            };
            let plant = Plant::new(vessel(), p.clone()).unwrap();
            let s = plant.init(0.0);
            plant.force_at_rest(&s, &p, 0.0, &zero, [0.0; 3])
        };
        for a in [30.0, 60.0, 90.0, 135.0] {
            let (l, r) = (f(a), f(-a));
            let tol = 1e-9 * l[0].abs().max(l[1].abs()).max(1.0);
            assert!((l[0] - r[0]).abs() < tol, "{a}: surge {} vs {}", l[0], r[0]);
            assert!((l[1] + r[1]).abs() < tol, "{a}: sway {} vs {}", l[1], r[1]);
            assert!(
                (l[2] + r[2]).abs() < 1e3 * tol,
                "{a}: yaw {} vs {}",
                l[2],
                r[2]
            );
            assert!(l[1].abs() > 1e3, "{a}: the current acts ({} N)", l[1]);
        }
    }

    /// The layout comes from the data set, and a data set with another one
    /// (a stern tunnel forward of the CoG, a propeller as a tunnel) is
    /// refused by name, not run with the wrong interaction terms.
    #[test]
    fn a_data_set_with_another_layout_is_refused() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("resources/vessels/pelican/vessel.toml");
        let text = std::fs::read_to_string(&path).unwrap();
        Vessel::parse(&text, "pelican").unwrap();
        let moved = text.replacen(
            "name = \"stern_1\"\nkind = \"tunnel\"\nx = -50.0",
            "name = \"stern_1\"\nkind = \"tunnel\"\nx = 50.0",
            1,
        );
        assert_ne!(moved, text);
        let e = Vessel::parse(&moved, "moved.toml").unwrap_err();
        assert!(
            e.contains("moved.toml: propulsor stern_1") && e.contains("aft of it (x < 0)"),
            "{e}"
        );
        let plant = Plant::new(vessel(), calm()).unwrap();
        assert_eq!(
            (plant.props.clone(), plant.stern.clone()),
            (vec![0, 1], vec![5, 6])
        );
    }
}
