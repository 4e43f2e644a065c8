//! The plant model of the paper (sections 2.3, 2.4, 3): low-frequency
//! surge–sway–yaw equations in velocities relative to the water, first-order
//! wave motions superposed, waves, wave drift, wind, current, seven
//! controllable-pitch propulsors with their servos and interactions, and the
//! sensors. Plain Rust: no FMI here.
//!
//! Parts: [`params`] (parameters, commands, outputs), `sea` (wave
//! components, encounter tables, phasors, wave-frequency motions, drift),
//! `wind` (the gust field), `current` (tables and slow variation),
//! `propulsors` (thrust against pitch, the tunnel valves), `motion` (the
//! equations of motion, RK4, the acoustic fixes, the linearised and static
//! views); this file holds the plant, its state, the step and the outputs.

use crate::data::{interp, Kind, Vessel};
use crate::weather::*;
use dp_math::wrap;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

mod current;
mod lanes;
mod motion;
pub mod params;
mod propulsors;
mod sea;
mod wind;

use current::*;
pub use params::{Commands, Outputs, Params};
use sea::*;
use wind::*;

pub use crate::data::UNITS;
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

// `Params::default()` is the variable table's start values: it is
// implemented in `fmu.rs`, next to the table (one source of truth).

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

/// The dynamic state of the plant.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct State {
    /// Internal steps taken: the last grid point passed is t0 + k·dt.
    pub k: u64,
    /// Current time.
    pub t: f64,
    x: [f64; NX],
    valve: [i8; UNITS],
    /// The environment: what sea.rs, wind.rs and current.rs work on.
    env: Environment,
    held_pos: [f64; 2],
    /// Time of the last acoustic update.
    pub last_fix: f64,
    /// The drift force of the last step (at its midpoint), N, N·m.
    drift_step: [f64; 3],
}

/// The environment's part of the state, all that the sea, the wind and the
/// current work on (each of their functions takes this, not the whole
/// state): the sea (shared with snapshots, its tables rebuilt on restore),
/// the gust field, the current's slow variation, the wave and gust
/// phasors on the grid of the steps' midpoints and a cache of recent
/// evaluations.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct Environment {
    /// Start of the internal steps' grid t0 + k·dt (their midpoints are the
    /// phasors' grid): the run's start time.
    t0: f64,
    /// Shared with the snapshots taken of this state (copied only when the
    /// current changes); in a serialized state only its key.
    sea: std::sync::Arc<Sea>,
    wind: Wind,
    current_var: [Harmonics; 2],
    grid: std::cell::RefCell<GridPhasors>,
    #[serde(skip)]
    cache: std::cell::RefCell<EnvCache>,
}

/// The plant: vessel data plus the fixed parameters.
pub struct Plant {
    /// The vessel data set.
    pub vessel: Vessel,
    /// Fixed parameters (tunable ones are passed to each step).
    pub params: Params,
    minv: [[f64; 3]; 3],
    mu_grid: Vec<f64>,
    encounter_tabs: EncounterTables,
    acoustic_every: u64,
    cur: CoefTables,
    strips: Strips,
    wind_tab: CoefTables,
    /// Thrust fraction against |P/D| / (P/D)_max.
    thrust_tab: (dp_math::Grid, Vec<f64>),
    /// Indices of the main propellers and of the stern tunnels, from the
    /// data set's layout (checked when it is read): the paper's
    /// propeller–stern-thruster interaction X_prop(…, T_s).
    props: Vec<usize>,
    stern: Vec<usize>,
    /// The noise generator seeded with the plant's seed, copied for each
    /// draw ([`Plant::noise`]) instead of seeded anew.
    noise_seeded: ChaCha8Rng,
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
    noise_of(ChaCha8Rng::seed_from_u64(seed), channel, index)
}

/// [`noise`] from a generator seeded with the seed (and not yet used).
fn noise_of(mut r: ChaCha8Rng, channel: u64, index: u64) -> f64 {
    r.set_stream(channel);
    r.set_word_pos(index as u128 * 64);
    r.sample(StandardNormal)
}

impl Plant {
    /// [`noise`] of `p`'s seed: the plant's seeded generator copied when
    /// the seed is the plant's (the same numbers).
    fn noise(&self, p: &Params, channel: u64, index: u64) -> f64 {
        if p.seed == self.params.seed {
            noise_of(self.noise_seeded.clone(), channel, index)
        } else {
            noise(p.seed, channel, index)
        }
    }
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
        h("gust (longitudinal)", &self.env.wind.u)?;
        h("gust (transverse)", &self.env.wind.v)?;
        h("current variation (speed)", &self.env.current_var[0])?;
        h("current variation (direction)", &self.env.current_var[1])?;
        let g = self.env.grid.borrow();
        // (A deserialized state's sea is rebuilt after this check.)
        if g.valid && !self.env.sea.comps.is_empty() {
            let n = self.env.sea.comps.len();
            let m = self.env.wind.u.amp.len() + self.env.wind.v.amp.len();
            let sizes = |x: &Phasors| [x.re.len(), x.im.len()];
            if [&g.wave, &g.wave_rot, &g.wave_half]
                .iter()
                .any(|x| sizes(x) != [n; 2])
                || [&g.gust, &g.gust_rot, &g.gust_half]
                    .iter()
                    .any(|x| sizes(x) != [m; 2])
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
        if s.env.sea.comps.is_empty() {
            // A deserialized state: its sea is rebuilt from this plant's
            // data by `restore`.
            return Ok(());
        }
        let n = self.mu_grid.len();
        if let Some((i, _)) = s
            .env
            .sea
            .comps
            .iter()
            .enumerate()
            .find(|(_, c)| c.rao.len() != n || c.drift_amp.len() != n)
        {
            return Err(format!(
                "wave component {i} has tables for {} directions; the vessel data set has {n}",
                s.env.sea.comps[i].rao.len()
            ));
        }
        if s.env.sea.drift_mean.len() != n {
            return Err(format!(
                "the sea's drift sums cover {} directions; the vessel data set has {n}",
                s.env.sea.drift_mean.len()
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
        let cur = CoefTables::new(&c.beta_deg, &c.cx, &c.cy, &c.cn);
        let strips = Strips::new(vessel.ship.length, c.strips);
        let w = &vessel.wind_loads;
        let wind_tab = CoefTables::new(&w.gamma_deg, &w.cx, &w.cy, &w.cn);
        let thrust_tab = (
            dp_math::Grid::new(&vessel.propulsion.pd),
            vessel.propulsion.thrust_fraction.clone(),
        );
        let mu_grid = vessel.motion_rao.mu_deg.clone();
        let encounter_tabs = EncounterTables::new(&vessel, &mu_grid);
        let group = |prefix: &str| -> Vec<usize> {
            (0..vessel.propulsor.len())
                .filter(|&i| vessel.propulsor[i].name.starts_with(prefix))
                .collect()
        };
        Ok(Plant {
            noise_seeded: ChaCha8Rng::seed_from_u64(p.seed),
            props: group("prop_"),
            stern: group("stern_"),
            acoustic_every: ratio.round() as u64,
            minv,
            mu_grid,
            encounter_tabs,
            cur,
            strips,
            wind_tab,
            thrust_tab,
            vessel,
            params,
        })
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
            t: t0,
            x,
            valve: [0; UNITS],
            env: Environment {
                t0,
                sea: std::sync::Arc::new(sea),
                wind,
                current_var: [cs, cd],
                grid: Default::default(),
                cache: Default::default(),
            },
            held_pos: [0.0; 2],
            last_fix: t0,
            drift_step: [0.0; 3],
        };
        s.drift_step = self.drift(&s.env, t0, s.x[ix::PSI], p);
        self.acoustic_fix(&mut s, p);
        s
    }

    /// Complete a state restored from its serialized form: rebuild the sea's
    /// components and tables (derived data, not saved) for the current
    /// they were made for; the numbers are those of the saved state, bit for
    /// bit (the same seed, parameters and current). A state that has them
    /// (an in-memory snapshot) is left as it is.
    pub fn restore(&self, s: &mut State) {
        if s.env.sea.comps.len() == self.params.wave_components {
            return;
        }
        let (vc, dc) = s.env.sea.key;
        let p = Params {
            current_speed: vc,
            current_dir: dc,
            ..self.params.clone()
        };
        let mut rng = ChaCha8Rng::seed_from_u64(p.seed);
        s.env.sea = std::sync::Arc::new(self.build_sea(&p, &mut rng));
        s.env.cache.borrow_mut().clear();
    }

    /// Advance from `s.t` to `t_end` with commands held: whole internal
    /// steps on the grid t0 + k·dt, a shorter step where `t_end` is off it.
    pub fn step(&self, s: &mut State, p: &Params, cmd: &Commands, t_end: f64) {
        // Tunable environment: rebuild what depends on it.
        if s.env.sea.key != (p.current_speed, p.current_dir) {
            let sea = std::sync::Arc::make_mut(&mut s.env.sea);
            self.encounter(sea, p.current_speed, p.current_dir, p.wave_dir);
            s.env.cache.borrow_mut().clear();
            s.env.grid.borrow_mut().valid = false;
        }
        if s.env.wind.key != p.wind_speed {
            let mut w = s.env.wind.clone();
            self.scale_wind(&mut w, p);
            s.env.wind = w;
            s.env.cache.borrow_mut().clear();
            s.env.grid.borrow_mut().valid = false;
        }
        let dt = p.dt;
        let eps = 1e-9 * dt;
        // The grid made visible: an end within GRID_SNAP of a grid point is
        // that grid point (a tool that accumulates its time, or steps a
        // nanosecond past a point, gets the grid's state and outputs, not a
        // sliver of a step whose midpoint drift differs by percents).
        let t_end = snap_to_grid(t_end, s.env.t0, dt);
        loop {
            let next = s.env.t0 + (s.k + 1) as f64 * dt;
            if next <= t_end + eps {
                if s.k == 0 && (s.t - s.env.t0).abs() <= eps {
                    self.update_valves(s, p, cmd);
                }
                self.rk4(s, p, cmd, next - s.t);
                s.k += 1;
                s.t = next;
                // A dropout holds the last fix (the noise stream keeps its
                // place: the fixes after it are the ones without it).
                if s.k.is_multiple_of(self.acoustic_every) && p.acoustic_available {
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
        let env = self.surroundings(s, p, s.drift_step);
        let mut ld = motion::Loads::default();
        self.deriv(s, p, x, &[0.0; UNITS], &env, &mut ld);
        let (wf, zeta) = self.wave_frequency(&s.env, p, t, x[ix::PSI]);
        let (sp, cp) = x[ix::PSI].sin_cos();
        let north = x[ix::NORTH] + cp * wf[0] - sp * wf[1];
        let east = x[ix::EAST] + sp * wf[0] + cp * wf[1];
        let heading = wrap(x[ix::PSI] + wf[2]);
        let pr = &self.vessel.propulsion;
        let mut o = Outputs {
            sensor_pos: s.held_pos,
            sensor_pos_valid: p.acoustic_available,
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
        let wind_rel = relative_wind(ld.air_vel);
        o.sensor_heading = wrap(heading + p.gyro_noise * self.noise(p, stream::GYRO, k));
        o.sensor_wind_speed =
            (wind_rel[0] + p.wind_speed_noise * self.noise(p, stream::WIND_SPEED, k)).max(0.0);
        o.sensor_wind_dir =
            wrap(wind_rel[1] + p.wind_dir_noise * self.noise(p, stream::WIND_DIR, k));
        if !p.wind_available {
            o.sensor_wind_speed = 0.0;
            o.sensor_wind_dir = 0.0;
        }
        o
    }
}

/// How close to a point of the internal grid (sim.dt) a communication
/// point counts as that point: 1e-6 of the step.
pub const GRID_SNAP: f64 = 1e-6;

/// `t` moved onto the grid t0 + k·dt when it is within [`GRID_SNAP`]·dt of
/// a grid point, else unchanged.
pub fn snap_to_grid(t: f64, t0: f64, dt: f64) -> f64 {
    let k = ((t - t0) / dt).round();
    let g = t0 + k * dt;
    if (t - g).abs() <= GRID_SNAP * dt {
        g
    } else {
        t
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

    /// Finite depth (`depth_factors`): on a sea of one wave component in
    /// still water (no Doppler shift: only the depth differs), the mean
    /// drift at 50 m over that at 5000 m is 1 + 2kh/sinh 2kh and the
    /// wave-frequency motions' variance coth²(kh), with k from the
    /// finite-depth dispersion relation. The component's frequency is drawn
    /// in [0.40, 0.401] rad/s: over that band the two laws move by less than
    /// 0.2 %, the tolerance. Without the factors the ratios are 1 (the
    /// drift's law is 1.52 here, the motions' 1.61): the test fails.
    #[test]
    fn finite_depth_raises_the_drift_and_the_wave_motions_by_their_laws() {
        let sea = |h: f64| Params {
            hs: 4.9,
            wind_speed: 0.0,
            current_speed: 0.0,
            wind_gusts: false,
            wave_components: 1,
            wave_omega_min: 0.40,
            wave_omega_max: 0.401,
            water_depth: h,
            ..Params::default()
        };
        let at = |h: f64| {
            let p = sea(h);
            let plant = Plant::new(vessel(), p.clone()).unwrap();
            let s = plant.init(0.0);
            let psi = 30f64.to_radians();
            (
                plant.mean_drift(&s, &p, psi),
                plant.wave_motion_variance(&s, &p, psi),
            )
        };
        let (d50, v50) = at(50.0);
        let (d5000, v5000) = at(5000.0);
        let k = wave_number(0.4005, 50.0, vessel().ship.g);
        let kh = k * 50.0;
        let (motion, drift) = (1.0 / kh.tanh(), 1.0 + 2.0 * kh / (2.0 * kh).sinh());
        assert!((k * 50.0 - 1.05).abs() < 0.01, "kh {}", k * 50.0);
        for q in 0..3 {
            let r = d50[q] / d5000[q];
            assert!(
                (r / drift - 1.0).abs() < 2e-3,
                "drift {q}: ratio {r}, law {drift}"
            );
            let r = v50[q] / v5000[q];
            let law = motion * motion;
            assert!(
                (r / law - 1.0).abs() < 2e-3,
                "motion {q}: ratio {r}, law {law}"
            );
        }
        assert_eq!(depth_factors(0.05, 600.0), (1.0, 1.0));
    }

    /// The drift tables between their 30° directions follow the wall-sided
    /// law (`interp_shaped`): at 165° the sway coefficient is
    /// sin²165°/sin²150° of the 150° value (0.27), not half of it as linear
    /// interpolation gives, so it stays under the full-reflection bound
    /// ½ρgL sin²μ; at the table's directions the values are the table's.
    #[test]
    fn drift_between_table_directions_follows_the_wall_sided_law() {
        let v = vessel();
        let d = &v.drift;
        let grid: Vec<f64> = (0..=12).map(|j| 15.0 * j as f64).collect();
        let t = sea::EncounterTables::new(&v, &grid);
        let (j150, j165) = (10, 11);
        let rho_g_l = 0.5 * v.ship.rho_water * v.ship.g * v.ship.length;
        for (i, row) in d.sway.iter().enumerate() {
            let got = t.drift_on_mu[1][j165][i];
            let want = row[5] * (165f64.to_radians().sin() / 150f64.to_radians().sin()).powi(2);
            assert!(
                (got - want).abs() <= 1e-9 * want.abs().max(1.0),
                "row {i}: {got} vs {want}"
            );
            assert!(
                got <= rho_g_l * 165f64.to_radians().sin().powi(2) + 1e-6,
                "row {i}: {got}"
            );
            // At the table's direction: its value up to the round-off of D/w·w.
            let same = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs();
            assert!(same(t.drift_on_mu[1][j150][i], row[5]), "row {i}");
            assert!(same(t.drift_on_mu[0][j150][i], d.surge[i][5]), "row {i}");
        }
        assert_eq!(d.mu_deg[5], 150.0);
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

    /// An RK4 step takes the gusts at its midpoint and holds them over the
    /// step (`rk4`). For the storm's wind (the default 45 kt, 300
    /// harmonics up to 1 Hz) the impulse ∫ gust dt of each 0.1-s step by
    /// the midpoint value differs from the exact integral of the harmonics
    /// by (ωh)²/24 of each harmonic's: measured 0.20 % of the gusts' RMS
    /// impulse over an hour (the gusts' σ is about an eighth of the mean
    /// wind, so the wind load moves by about 0.05 % of its mean, far inside
    /// the wind tables' uncertainty); the bound is 0.5 %. Holding the value
    /// of the step's start instead, first order, is off by 6 %: the test
    /// asks for a factor of 20 between the two.
    #[test]
    fn holding_the_gusts_over_a_step_changes_the_wind_impulse_little() {
        let p = Params::default();
        assert!(p.wind_gusts && p.wind_speed > 20.0);
        let plant = Plant::new(vessel(), p.clone()).unwrap();
        let s = plant.init(0.0);
        let e = &s.env;
        let h = p.dt;
        let exact = |t0: f64, t1: f64| -> [f64; 2] {
            [&e.wind.u, &e.wind.v].map(|hm| {
                (0..hm.amp.len())
                    .map(|i| {
                        let (w, ph) = (hm.omega[i], hm.phase[i]);
                        hm.amp[i] / w * ((w * t1 + ph).sin() - (w * t0 + ph).sin())
                    })
                    .sum()
            })
        };
        let (mut sq, mut sq_mid, mut sq_start) = (0.0, 0.0, 0.0);
        for k in 0..(3600.0 / h) as u64 {
            let (t0, t1) = (k as f64 * h, (k + 1) as f64 * h);
            let ex = exact(t0, t1);
            let mid = plant.gust_at(e, &p, 0.5 * (t0 + t1));
            let start = plant.gust_at(e, &p, t0);
            for q in 0..2 {
                sq += ex[q] * ex[q];
                sq_mid += (mid[q] * h - ex[q]).powi(2);
                sq_start += (start[q] * h - ex[q]).powi(2);
            }
        }
        let (mid, start) = ((sq_mid / sq).sqrt(), (sq_start / sq).sqrt());
        assert!(mid < 5e-3, "midpoint: {mid:e} of the impulses");
        assert!(
            start > 20.0 * mid,
            "start {start:e} against midpoint {mid:e}"
        );
    }

    /// The strips' closed-form sums are the strip-by-strip sums: on both
    /// sides of the zero crossing, with it outside the hull, on a strip
    /// centre, and for either sign of v and r, to 1e-12 of the sum of the
    /// terms' magnitudes (the loop's own round-off is of that order).
    #[test]
    fn the_cross_flow_strip_sums_in_closed_form_are_the_strip_by_strip_ones() {
        let (l, n) = (100.0, 20);
        let st = Strips::new(l, n);
        let by_strip = |v: f64, r: f64| {
            let dx = l / n as f64;
            let (mut y, mut nn, mut mag) = (0.0, 0.0, 0.0);
            for i in 0..n {
                let xs = -l / 2.0 + (i as f64 + 0.5) * dx;
                let w = v + xs * r;
                let d = w.abs() * w - v.abs() * v;
                y += d;
                nn += xs * d;
                mag += (w * w + v * v) * (1.0 + xs.abs());
            }
            (y, nn, mag)
        };
        let mut cases = vec![
            (0.0, 0.01),
            (0.0, -0.01),
            (-0.0, 0.003),
            (0.5, 0.0),
            (0.2, 0.2 / 47.5),
            (-0.2, 0.2 / 47.5),
            (0.2, -0.2 / 22.5),
        ];
        for i in 0..400 {
            let a = (i as f64 * 0.7548776662).fract() * 2.0 - 1.0;
            let b = (i as f64 * 0.5698402910).fract() * 2.0 - 1.0;
            cases.push((a, b * 0.04));
            cases.push((a * 1e-3, b * 1e-4));
        }
        for (v, r) in cases {
            let (y, nn, mag) = by_strip(v, r);
            let (cy, cn) = st.sums(v, r);
            assert!(
                (cy - y).abs() <= 1e-12 * mag,
                "v {v}, r {r}: {cy} against {y}"
            );
            assert!(
                (cn - nn).abs() <= 1e-12 * mag,
                "v {v}, r {r}: {cn} against {nn}"
            );
        }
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

    /// The FMU's units (and so its per-unit variables) are the propulsors of
    /// the data set it was built with; a data set chosen at run time with
    /// other units is refused with both lists, not run with the wrong ones.
    #[test]
    fn the_units_are_those_of_the_packaged_data_set() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("resources/vessels/pelican/vessel.toml");
        let text = std::fs::read_to_string(&path).unwrap();
        let doc: toml::Table = text.parse().unwrap();
        let names: Vec<&str> = doc["propulsor"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| p["name"].as_str().unwrap())
            .collect();
        assert_eq!(names, crate::data::UNIT_NAMES);
        assert_eq!(UNITS, names.len());
        let last = text.rfind("[[propulsor]]").unwrap();
        let end = text[last..]
            .find("\n[")
            .map_or(text.len(), |e| last + e + 1);
        let extra = text[last..end].replacen("name = \"stern_2\"", "name = \"stern_3\"", 1);
        let eight = format!("{}{}{}", &text[..end], extra, &text[end..]);
        let e = Vessel::parse(&eight, "eight.toml").unwrap_err();
        assert!(
            e.contains("eight.toml: [[propulsor]] names are")
                && e.contains("\"stern_3\"")
                && e.contains("the units this FMU was built with"),
            "{e}"
        );
    }
}
