//! The plant's parameters, commands and outputs: the leaf the other parts
//! and the FMI layer (fmu.rs) read.

use super::*;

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
    /// Acoustic noise σ per axis at the depth `acoustic_noise_depth`, m.
    pub acoustic_noise: f64,
    /// The water depth at which `acoustic_noise` holds, m: the noise grows
    /// in proportion to depth (the slant range); 0: the same at every depth.
    pub acoustic_noise_depth: f64,
    /// The acoustic reference delivers fixes (false: it holds the last
    /// fix and reports itself invalid, a dropout).
    pub acoustic_available: bool,
    /// The anemometer works (false: it has failed and reads no wind, 0 m/s
    /// at 0 rad: a lost signal).
    pub wind_available: bool,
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

impl Params {
    /// The acoustic position noise σ per axis at this water depth, m:
    /// `acoustic_noise` × water depth / `acoustic_noise_depth` (a short- or
    /// ultra-short-baseline fix's error grows with the slant range), or the
    /// constant `acoustic_noise` when `acoustic_noise_depth` is 0.
    pub fn acoustic_sigma(&self) -> f64 {
        if self.acoustic_noise_depth > 0.0 {
            // The ratio first: at the stated depth it is exactly 1 and the
            // noise exactly `acoustic_noise`.
            self.acoustic_noise * (self.water_depth / self.acoustic_noise_depth)
        } else {
            self.acoustic_noise
        }
    }
}

/// Everything the plant reports at a communication point.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Outputs {
    /// Acoustic position relative to the transponder, ship axes, m.
    pub sensor_pos: [f64; 2],
    /// The acoustic reference's validity flag (false during a dropout).
    pub sensor_pos_valid: bool,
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
