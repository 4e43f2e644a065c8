//! The FMI face of the plant: its variable table (the one source of truth
//! for the model description) and the adapter between FMI values and the
//! plain-Rust [`crate::plant`] model.

use crate::data::Vessel;
use crate::plant::{self, Params, Plant, UNITS};
use crate::weather::PeriodDef;
use fmi2_export::{
    variables, Context, DefaultExperiment, Model, ModelError, ModelInfo, Values, Var,
    STANDARD_UNITS,
};
use std::f64::consts::PI;

const DEG: f64 = PI / 180.0;
const KT: f64 = 0.514_444_444_444_444_5;

include!(concat!(env!("OUT_DIR"), "/variables.rs"));

static INFO: ModelInfo = ModelInfo {
    model_name: "dp_plant",
    model_identifier: "dp_plant",
    description: "The drilling vessel Pelican in wind, waves and current with seven controllable-pitch propulsors and its sensors (low- and wave-frequency motions)",
    author: "dp-sim developers",
    version: env!("CARGO_PKG_VERSION"),
    variables: VARS,
    units: STANDARD_UNITS,
    default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 3600.0, step_size: 0.1 },
    // Outputs are states (plant, oscillator) or samples held between
    // sampling instants (controller): no input reaches an output within a
    // communication point.
    direct_feedthrough: false,
};

/// The model description data of dp_plant.
pub fn model_info() -> &'static ModelInfo {
    &INFO
}

impl Default for Params {
    /// The variable table's start values (one source of truth: what an
    /// FMU instance starts with is what the plain-Rust model defaults to).
    fn default() -> Self {
        params(&Values::from_table(VARS)).expect("the table's start values are valid parameters")
    }
}

/// The tunable parameters of `v` into `p` (the fixed ones stay as they
/// were at initialization).
fn read_tunables(p: &mut Params, v: &Values) {
    p.current_speed = v.get(V::CurrentSpeed);
    p.current_dir = v.get(V::CurrentDir);
    p.wind_speed = v.get(V::WindSpeed);
    p.wind_dir = v.get(V::WindDir);
    p.acoustic_available = v.get_bool(V::AcousticAvailable);
    p.wind_available = v.get_bool(V::WindAvailable);
    for i in 0..UNITS {
        p.avail[i] = v.get_bool(AVAIL[i]);
        p.limit[i] = v.get(LIMIT[i]);
    }
}

/// Read the parameters from FMI values (an unknown gust spectrum name
/// is the one value that can be wrong after the table's range checks).
pub fn params(v: &Values) -> Result<Params, String> {
    Ok(Params {
        seed: v.get_int(V::Seed) as u64,
        hs: v.get(V::Hs),
        t_mean: v.get(V::TMean),
        period_def: if v.get_int(V::PeriodDef) == 2 {
            PeriodDef::Tz
        } else {
            PeriodDef::T1
        },
        wave_dir: v.get(V::WaveDir),
        wave_components: v.get_int(V::WaveComponents) as usize,
        wave_omega_min: v.get(V::WaveOmegaMin),
        wave_omega_max: v.get(V::WaveOmegaMax),
        current_speed: v.get(V::CurrentSpeed),
        current_dir: v.get(V::CurrentDir),
        current_var: v.get(V::CurrentVar),
        current_tau: v.get(V::CurrentTau),
        wind_speed: v.get(V::WindSpeed),
        wind_dir: v.get(V::WindDir),
        wind_dir_var: v.get(V::WindDirVar),
        wind_gusts: v.get_bool(V::WindGusts),
        gust_spectrum: crate::weather::GustSpectrum::parse(v.get_str(V::GustSpectrum))?,
        wind_height: v.get(V::WindHeight),
        water_depth: v.get(V::WaterDepth),
        transponder: [v.get(V::TransponderNorth), v.get(V::TransponderEast)],
        init: [
            v.get(V::InitNorth),
            v.get(V::InitEast),
            v.get(V::InitHeading),
            v.get(V::InitU),
            v.get(V::InitV),
            v.get(V::InitR),
        ],
        dt: v.get(V::Dt),
        acoustic_period: v.get(V::AcousticPeriod),
        acoustic_noise: v.get(V::AcousticNoise),
        acoustic_noise_depth: v.get(V::AcousticNoiseDepth),
        acoustic_available: v.get_bool(V::AcousticAvailable),
        wind_available: v.get_bool(V::WindAvailable),
        gyro_noise: v.get(V::GyroNoise),
        wind_speed_noise: v.get(V::WindSpeedNoise),
        wind_dir_noise: v.get(V::WindDirNoise),
        avail: AVAIL.map(|a| v.get_bool(a)),
        limit: LIMIT.map(|a| v.get(a)),
        init_pd: INIT_PD.map(|a| v.get(a)),
    })
}

/// The plant's outputs into their FMI variables (what an importer reads
/// after a step; public so that an in-process loop records the same).
pub fn write_outputs(o: &plant::Outputs, v: &mut Values) {
    let pairs = [
        (V::SensorPosX, o.sensor_pos[0]),
        (V::SensorPosY, o.sensor_pos[1]),
        (
            V::SensorPosValid,
            if o.sensor_pos_valid { 1.0 } else { 0.0 },
        ),
        (V::SensorHeading, o.sensor_heading),
        (V::SensorWindSpeed, o.sensor_wind_speed),
        (V::SensorWindDir, o.sensor_wind_dir),
        (V::North, o.pos[0]),
        (V::East, o.pos[1]),
        (V::Heading, o.pos[2]),
        (V::NorthLf, o.pos_lf[0]),
        (V::EastLf, o.pos_lf[1]),
        (V::HeadingLf, o.pos_lf[2]),
        (V::SurgeWf, o.wf[0]),
        (V::SwayWf, o.wf[1]),
        (V::YawWf, o.wf[2]),
        (V::U, o.vel[0]),
        (V::Vv, o.vel[1]),
        (V::R, o.vel[2]),
        (V::RadialError, o.radial_error),
        (V::PowerTotal, o.power_total),
        (V::ThrustX, o.load_thrust[0]),
        (V::ThrustY, o.load_thrust[1]),
        (V::ThrustN, o.load_thrust[2]),
        (V::WindX, o.load_wind[0]),
        (V::WindY, o.load_wind[1]),
        (V::WindN, o.load_wind[2]),
        (V::CurrentX, o.load_current[0]),
        (V::CurrentY, o.load_current[1]),
        (V::CurrentN, o.load_current[2]),
        (V::DriftX, o.load_drift[0]),
        (V::DriftY, o.load_drift[1]),
        (V::DriftN, o.load_drift[2]),
        (V::WaveElevation, o.wave_elevation),
        (V::WindTrueSpeed, o.wind[0]),
        (V::WindTrueDir, o.wind[1]),
    ];
    for (k, x) in pairs {
        v.set(k, x);
    }
    for i in 0..UNITS {
        v.set(PITCH[i], o.pitch[i]);
        v.set(THRUST[i], o.thrust[i]);
        v.set(POWER[i], o.power[i]);
    }
}

/// dp_plant as an FMU model.
#[derive(Default)]
pub struct PlantFmu {
    plant: Option<Plant>,
    /// The parameters in force: the plant's own (fixed at initialization)
    /// with the tunables as last set, re-read only when a parameter
    /// changes ([`Model::parameters_changed`]).
    params: Params,
}

impl PlantFmu {
    /// The plant (after initialization).
    pub fn plant(&self) -> Option<&Plant> {
        self.plant.as_ref()
    }
}

impl Model for PlantFmu {
    type State = plant::State;

    fn info() -> &'static ModelInfo {
        &INFO
    }

    fn instantiate(_ctx: &Context) -> Result<Self, ModelError> {
        Ok(PlantFmu::default())
    }

    fn initialize(
        &mut self,
        v: &mut Values,
        t0: f64,
        ctx: &Context,
    ) -> Result<plant::State, ModelError> {
        let p = params(v).map_err(ModelError::error)?;
        let path = ctx.resource_path(v.get_str(V::VesselData))?;
        let vessel =
            Vessel::load(&path).map_err(|e| ModelError::error(format!("vessel.data: {e}")))?;
        ctx.log.event(&format!(
            "dp_plant: vessel data set {:?} from {}",
            vessel.name,
            path.display()
        ));
        let plant = Plant::new(vessel, p).map_err(ModelError::error)?;
        let s = plant.init(t0);
        write_outputs(&plant.outputs(&s, &plant.params), v);
        self.plant = Some(plant);
        Ok(s)
    }

    fn check_state(&self, s: &plant::State, _v: &Values) -> Result<(), String> {
        match &self.plant {
            Some(p) => p.check_state(s),
            None => s.check_shape(),
        }
    }

    fn restore_state(&self, s: &mut plant::State, _v: &Values) {
        if let Some(p) = &self.plant {
            p.restore(s);
        }
    }

    fn check_state_shape(s: &plant::State, _v: &Values) -> Result<(), String> {
        s.check_shape()
    }

    fn step(
        &self,
        s: &mut plant::State,
        v: &mut Values,
        t: f64,
        h: f64,
        _ctx: &Context,
    ) -> Result<(), ModelError> {
        let Some(plant) = self.plant.as_ref() else {
            return Err(ModelError::error("dp_plant: step before initialization"));
        };
        // The tunables as last set (the layer re-reads them after a set);
        // the fixed parameters stay.
        let p = &self.params;
        let mut cmd = [0.0; UNITS];
        for (c, &k) in cmd.iter_mut().zip(&CMD) {
            *c = v.get(k);
        }
        if (s.t - t).abs() > 1e-9 * t.abs().max(1.0) + plant::GRID_SNAP * self.params.dt {
            // A restored FMU state carries its own time; the layer checks
            // communication points, so this only guards model bugs.
            return Err(ModelError::error(format!(
                "dp_plant: internal time {} differs from the communication point {t}",
                s.t
            )));
        }
        plant.step(s, p, &cmd, t + h);
        // The outputs (a second evaluation of the loads among them) are
        // written when the importer reads them: `write_outputs` below.
        Ok(())
    }

    fn write_outputs(&self, s: &plant::State, v: &mut Values, _ctx: &Context) {
        if let Some(plant) = self.plant.as_ref() {
            // The tunables in force at the step: nothing was set since (a
            // set of a parameter writes the outputs first).
            write_outputs(&plant.outputs(s, &self.params), v);
        }
    }

    fn parameters_changed(&mut self, v: &Values) {
        if let Some(plant) = self.plant.as_ref() {
            self.params.clone_from(&plant.params);
            read_tunables(&mut self.params, v);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Marking another variable tunable (env.hs, say) without reading it
    /// in `step` would compile and be ignored: this fails instead.
    #[test]
    fn the_step_reads_exactly_the_tables_tunables() {
        let tunable: Vec<&str> = VARS
            .iter()
            .filter(|v| {
                v.causality == fmi2_export::Causality::Parameter
                    && v.variability == fmi2_export::Variability::Tunable
            })
            .map(|v| v.name)
            .collect();
        // What read_tunables reads: the environment's four, the sensors'
        // two failures, then the units' availability and limit.
        let tunables: Vec<V> = [
            V::CurrentSpeed,
            V::CurrentDir,
            V::WindSpeed,
            V::WindDir,
            V::AcousticAvailable,
            V::WindAvailable,
        ]
        .into_iter()
        .chain(AVAIL)
        .chain(LIMIT)
        .collect();
        let read: Vec<&str> = tunables.iter().map(|&t| VARS[t as usize].name).collect();
        assert_eq!(tunable, read);
        // And read_tunables reads each: a changed value reaches the params.
        let mut v = Values::from_table(VARS);
        let base = Params::default();
        for &t in &tunables {
            let mut v2 = v.clone();
            // Another value of the right kind (a Boolean flips).
            let x = v.get(t);
            v2.set(
                t,
                if x == 0.0 {
                    1.0
                } else if x == 1.0 {
                    0.0
                } else {
                    0.5 * x
                },
            );
            let mut p = base.clone();
            read_tunables(&mut p, &v2);
            assert_ne!(
                format!("{p:?}"),
                format!("{base:?}"),
                "{} not read",
                VARS[t as usize].name
            );
        }
        v.set(V::Hs, 1.0);
        let mut p = base.clone();
        read_tunables(&mut p, &v);
        assert_eq!(p.hs, base.hs, "a fixed parameter is not reread");
    }

    #[test]
    fn the_defaults_are_the_tables_start_values() {
        let p = Params::default();
        assert_eq!(p.hs, 4.9);
        assert_eq!(p.wave_components, 400);
        assert!((p.wind_speed - 45.0 * 0.514_444_444_444_444_5).abs() < 1e-12);
    }
}
