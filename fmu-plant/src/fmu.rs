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

variables! {
    /// Variables of dp_plant, in value-reference order.
    pub enum V in VARS {
        VesselData = Var::string("vessel.data", "Vessel data set (TOML): a path inside the FMU's resources, or an absolute path").param_str("vessels/pelican/vessel.toml"),
        Seed = Var::integer("seed", "Seed of the waves, gusts, current variation and sensor noise").param(1.0).range(0.0, 2147483647.0),
        Hs = Var::real("env.hs", "Significant wave height").param(4.9).range(0.0, 25.0).unit("m"),
        TMean = Var::real("env.t_mean", "Wave period: mean period T1 or zero-crossing period Tz (env.period_def)").param(12.0).range(2.0, 40.0).unit("s"),
        PeriodDef = Var::integer("env.period_def", "Which period env.t_mean is: 1 = mean period T1 (ITTC), 2 = zero-crossing period Tz").param(1.0).range(1.0, 2.0),
        WaveDir = Var::real("env.wave_dir", "Direction in which the waves travel, clockwise from north (ship heading north: 180 deg is head seas)").param(150.0 * DEG).range(-2.0 * PI, 2.0 * PI).units("rad", "deg"),
        WaveComponents = Var::integer("env.wave_components", "Number of wave components (one random frequency per bin; 400 over 0.2-2.0 rad/s resolves the slowly varying drift: see docs/report)").param(400.0).range(10.0, 5000.0),
        WaveOmegaMin = Var::real("env.wave_omega_min", "Lowest wave frequency").param(0.2).range(0.01, 10.0).unit("rad/s"),
        WaveOmegaMax = Var::real("env.wave_omega_max", "Highest wave frequency").param(2.0).range(0.02, 20.0).unit("rad/s"),
        CurrentSpeed = Var::real("env.current_speed", "Current speed over ground").param(2.0 * KT).range(0.0, 10.0).units("m/s", "kt").tunable(),
        CurrentDir = Var::real("env.current_dir", "Direction in which the current flows, clockwise from north").param(210.0 * DEG).range(-2.0 * PI, 2.0 * PI).units("rad", "deg").tunable(),
        CurrentVar = Var::real("env.current_var", "Slow current variation: standard deviation of speed (fraction) and direction (rad); 0 = constant").param(0.0).range(0.0, 1.0).unit("1"),
        CurrentTau = Var::real("env.current_tau", "Time constant of the slow current variation").param(1800.0).range(10.0, 1e6).unit("s"),
        WindSpeed = Var::real("env.wind_speed", "One-hour mean wind speed at env.wind_height").param(45.0 * KT).range(0.0, 80.0).units("m/s", "kt").tunable(),
        WindDir = Var::real("env.wind_dir", "Direction in which the wind travels, clockwise from north").param(150.0 * DEG).range(-2.0 * PI, 2.0 * PI).units("rad", "deg").tunable(),
        WindDirVar = Var::real("env.wind_dir_var", "Wind direction variation: the transverse gust keeps the direction within this band (3 sigma)").param(20.0 * DEG).range(0.0, 80.0 * DEG).units("rad", "deg"),
        WindGusts = Var::boolean("env.wind_gusts", "Gusts on (longitudinal and transverse, spectrum env.gust_spectrum)").param(1.0),
        GustSpectrum = Var::string("env.gust_spectrum", "Gust spectrum: davenport (1961, the paper's era; default), harris (1971) or npd (ISO 19901-1)").param_str("davenport"),
        WindHeight = Var::real("env.wind_height", "Reference height of the wind speed").param(10.0).range(1.0, 200.0).unit("m"),
        WaterDepth = Var::real("site.water_depth", "Water depth (wave dispersion; radial limit 6 % of it)").param(100.0).range(5.0, 5000.0).unit("m"),
        TransponderNorth = Var::real("transponder.north", "Seabed transponder north of the well-head").param(0.0).range(-1e4, 1e4).unit("m"),
        TransponderEast = Var::real("transponder.east", "Seabed transponder east of the well-head").param(0.0).range(-1e4, 1e4).unit("m"),
        InitNorth = Var::real("init.north", "Initial CoG position north of the well-head").param(0.0).range(-1e5, 1e5).unit("m"),
        InitEast = Var::real("init.east", "Initial CoG position east of the well-head").param(0.0).range(-1e5, 1e5).unit("m"),
        InitHeading = Var::real("init.heading", "Initial heading, clockwise from north").param(0.0).range(-2.0 * PI, 2.0 * PI).units("rad", "deg"),
        InitU = Var::real("init.u", "Initial surge velocity over ground").param(0.0).range(-10.0, 10.0).units("m/s", "kt"),
        InitV = Var::real("init.v", "Initial sway velocity over ground").param(0.0).range(-10.0, 10.0).units("m/s", "kt"),
        InitR = Var::real("init.r", "Initial yaw rate").param(0.0).range(-1.0, 1.0).units("rad/s", "deg/s"),
        InitPd_prop_1 = Var::real("init.pd_prop_1", "Initial pitch-diameter ratio of prop_1 (a restart with the propulsors already set)").param(0.0).range(-1.0, 1.0).unit("1"),
        InitPd_prop_2 = Var::real("init.pd_prop_2", "Initial pitch-diameter ratio of prop_2 (a restart with the propulsors already set)").param(0.0).range(-1.0, 1.0).unit("1"),
        InitPd_bow_1 = Var::real("init.pd_bow_1", "Initial pitch-diameter ratio of bow_1 (a restart with the propulsors already set)").param(0.0).range(-1.0, 1.0).unit("1"),
        InitPd_bow_2 = Var::real("init.pd_bow_2", "Initial pitch-diameter ratio of bow_2 (a restart with the propulsors already set)").param(0.0).range(-1.0, 1.0).unit("1"),
        InitPd_bow_3 = Var::real("init.pd_bow_3", "Initial pitch-diameter ratio of bow_3 (a restart with the propulsors already set)").param(0.0).range(-1.0, 1.0).unit("1"),
        InitPd_stern_1 = Var::real("init.pd_stern_1", "Initial pitch-diameter ratio of stern_1 (a restart with the propulsors already set)").param(0.0).range(-1.0, 1.0).unit("1"),
        InitPd_stern_2 = Var::real("init.pd_stern_2", "Initial pitch-diameter ratio of stern_2 (a restart with the propulsors already set)").param(0.0).range(-1.0, 1.0).unit("1"),
        Dt = Var::real("sim.dt", "Internal integration step (RK4); sensor periods must be multiples of it").param(0.1).range(0.001, 1.0).unit("s"),
        AcousticPeriod = Var::real("sensor.acoustic_period", "Acoustic position update period").param(0.5).range(0.001, 60.0).unit("s"),
        AcousticNoise = Var::real("sensor.acoustic_noise", "Acoustic position noise, standard deviation per axis").param(0.3).range(0.0, 100.0).unit("m"),
        GyroNoise = Var::real("sensor.gyro_noise", "Gyro-compass noise, standard deviation").param(0.05 * DEG).range(0.0, 0.5).units("rad", "deg"),
        WindSpeedNoise = Var::real("sensor.wind_speed_noise", "Anemometer speed noise, standard deviation").param(0.3).range(0.0, 20.0).units("m/s", "kt"),
        WindDirNoise = Var::real("sensor.wind_dir_noise", "Anemometer direction noise, standard deviation").param(2.0 * DEG).range(0.0, 1.0).units("rad", "deg"),
        Avail_prop_1 = Var::boolean("avail.prop_1", "Unit prop_1 available (false: failed or stopped, no thrust, no power)").param(1.0).tunable(),
        Avail_prop_2 = Var::boolean("avail.prop_2", "Unit prop_2 available (false: failed or stopped, no thrust, no power)").param(1.0).tunable(),
        Avail_bow_1 = Var::boolean("avail.bow_1", "Unit bow_1 available (false: failed or stopped, no thrust, no power)").param(1.0).tunable(),
        Avail_bow_2 = Var::boolean("avail.bow_2", "Unit bow_2 available (false: failed or stopped, no thrust, no power)").param(1.0).tunable(),
        Avail_bow_3 = Var::boolean("avail.bow_3", "Unit bow_3 available (false: failed or stopped, no thrust, no power)").param(1.0).tunable(),
        Avail_stern_1 = Var::boolean("avail.stern_1", "Unit stern_1 available (false: failed or stopped, no thrust, no power)").param(1.0).tunable(),
        Avail_stern_2 = Var::boolean("avail.stern_2", "Unit stern_2 available (false: failed or stopped, no thrust, no power)").param(1.0).tunable(),
        Limit_prop_1 = Var::real("limit.prop_1", "Thrust limit of prop_1, fraction of its rated thrust").param(1.0).range(0.0, 1.0).unit("1").tunable(),
        Limit_prop_2 = Var::real("limit.prop_2", "Thrust limit of prop_2, fraction of its rated thrust").param(1.0).range(0.0, 1.0).unit("1").tunable(),
        Limit_bow_1 = Var::real("limit.bow_1", "Thrust limit of bow_1, fraction of its rated thrust").param(1.0).range(0.0, 1.0).unit("1").tunable(),
        Limit_bow_2 = Var::real("limit.bow_2", "Thrust limit of bow_2, fraction of its rated thrust").param(1.0).range(0.0, 1.0).unit("1").tunable(),
        Limit_bow_3 = Var::real("limit.bow_3", "Thrust limit of bow_3, fraction of its rated thrust").param(1.0).range(0.0, 1.0).unit("1").tunable(),
        Limit_stern_1 = Var::real("limit.stern_1", "Thrust limit of stern_1, fraction of its rated thrust").param(1.0).range(0.0, 1.0).unit("1").tunable(),
        Limit_stern_2 = Var::real("limit.stern_2", "Thrust limit of stern_2, fraction of its rated thrust").param(1.0).range(0.0, 1.0).unit("1").tunable(),
        Cmd_prop_1 = Var::real("cmd.pd_prop_1", "Pitch-diameter ratio command of prop_1").input(0.0).range(-2.0, 2.0).unit("1"),
        Cmd_prop_2 = Var::real("cmd.pd_prop_2", "Pitch-diameter ratio command of prop_2").input(0.0).range(-2.0, 2.0).unit("1"),
        Cmd_bow_1 = Var::real("cmd.pd_bow_1", "Pitch-diameter ratio command of bow_1").input(0.0).range(-2.0, 2.0).unit("1"),
        Cmd_bow_2 = Var::real("cmd.pd_bow_2", "Pitch-diameter ratio command of bow_2").input(0.0).range(-2.0, 2.0).unit("1"),
        Cmd_bow_3 = Var::real("cmd.pd_bow_3", "Pitch-diameter ratio command of bow_3").input(0.0).range(-2.0, 2.0).unit("1"),
        Cmd_stern_1 = Var::real("cmd.pd_stern_1", "Pitch-diameter ratio command of stern_1").input(0.0).range(-2.0, 2.0).unit("1"),
        Cmd_stern_2 = Var::real("cmd.pd_stern_2", "Pitch-diameter ratio command of stern_2").input(0.0).range(-2.0, 2.0).unit("1"),
        SensorPosX = Var::real("sensor.pos_x", "Acoustic position of the CoG relative to the transponder, ship x axis (2 Hz, held)").output().discrete().unit("m"),
        SensorPosY = Var::real("sensor.pos_y", "Acoustic position of the CoG relative to the transponder, ship y axis (2 Hz, held)").output().discrete().unit("m"),
        SensorHeading = Var::real("sensor.heading", "Gyro-compass heading, -180..180 deg").output().units("rad", "deg"),
        SensorWindSpeed = Var::real("sensor.wind_speed", "Measured relative wind speed").output().units("m/s", "kt"),
        SensorWindDir = Var::real("sensor.wind_dir", "Measured relative wind direction: where the wind travels relative to the bow, clockwise (head wind 180 deg)").output().units("rad", "deg"),
        North = Var::real("ship.north", "CoG north of the well-head, low plus wave frequency").output().unit("m"),
        East = Var::real("ship.east", "CoG east of the well-head, low plus wave frequency").output().unit("m"),
        Heading = Var::real("ship.heading", "Heading, low plus wave frequency, -180..180 deg").output().units("rad", "deg"),
        NorthLf = Var::real("ship.north_lf", "Low-frequency CoG north").output().unit("m"),
        EastLf = Var::real("ship.east_lf", "Low-frequency CoG east").output().unit("m"),
        HeadingLf = Var::real("ship.heading_lf", "Low-frequency heading").output().units("rad", "deg"),
        SurgeWf = Var::real("ship.surge_wf", "Wave-frequency surge motion").output().unit("m"),
        SwayWf = Var::real("ship.sway_wf", "Wave-frequency sway motion").output().unit("m"),
        YawWf = Var::real("ship.yaw_wf", "Wave-frequency yaw motion").output().units("rad", "deg"),
        U = Var::real("ship.u", "Surge velocity over ground (low frequency)").output().units("m/s", "kt"),
        Vv = Var::real("ship.v", "Sway velocity over ground (low frequency)").output().units("m/s", "kt"),
        R = Var::real("ship.r", "Yaw rate (low frequency)").output().units("rad/s", "deg/s"),
        RadialError = Var::real("ship.radial_error", "Horizontal distance of the CoG from the well-head").output().unit("m"),
        Pitch_prop_1 = Var::real("pitch.prop_1", "Actual pitch-diameter ratio of prop_1").output().unit("1"),
        Pitch_prop_2 = Var::real("pitch.prop_2", "Actual pitch-diameter ratio of prop_2").output().unit("1"),
        Pitch_bow_1 = Var::real("pitch.bow_1", "Actual pitch-diameter ratio of bow_1").output().unit("1"),
        Pitch_bow_2 = Var::real("pitch.bow_2", "Actual pitch-diameter ratio of bow_2").output().unit("1"),
        Pitch_bow_3 = Var::real("pitch.bow_3", "Actual pitch-diameter ratio of bow_3").output().unit("1"),
        Pitch_stern_1 = Var::real("pitch.stern_1", "Actual pitch-diameter ratio of stern_1").output().unit("1"),
        Pitch_stern_2 = Var::real("pitch.stern_2", "Actual pitch-diameter ratio of stern_2").output().unit("1"),
        Thrust_prop_1 = Var::real("thrust.prop_1", "Thrust of prop_1 along its axis (x for propellers, y for tunnels)").output().units("N", "kN"),
        Thrust_prop_2 = Var::real("thrust.prop_2", "Thrust of prop_2 along its axis (x for propellers, y for tunnels)").output().units("N", "kN"),
        Thrust_bow_1 = Var::real("thrust.bow_1", "Thrust of bow_1 along its axis (x for propellers, y for tunnels)").output().units("N", "kN"),
        Thrust_bow_2 = Var::real("thrust.bow_2", "Thrust of bow_2 along its axis (x for propellers, y for tunnels)").output().units("N", "kN"),
        Thrust_bow_3 = Var::real("thrust.bow_3", "Thrust of bow_3 along its axis (x for propellers, y for tunnels)").output().units("N", "kN"),
        Thrust_stern_1 = Var::real("thrust.stern_1", "Thrust of stern_1 along its axis (x for propellers, y for tunnels)").output().units("N", "kN"),
        Thrust_stern_2 = Var::real("thrust.stern_2", "Thrust of stern_2 along its axis (x for propellers, y for tunnels)").output().units("N", "kN"),
        Power_prop_1 = Var::real("power.prop_1", "Shaft power of prop_1").output().units("W", "kW"),
        Power_prop_2 = Var::real("power.prop_2", "Shaft power of prop_2").output().units("W", "kW"),
        Power_bow_1 = Var::real("power.bow_1", "Shaft power of bow_1").output().units("W", "kW"),
        Power_bow_2 = Var::real("power.bow_2", "Shaft power of bow_2").output().units("W", "kW"),
        Power_bow_3 = Var::real("power.bow_3", "Shaft power of bow_3").output().units("W", "kW"),
        Power_stern_1 = Var::real("power.stern_1", "Shaft power of stern_1").output().units("W", "kW"),
        Power_stern_2 = Var::real("power.stern_2", "Shaft power of stern_2").output().units("W", "kW"),
        PowerTotal = Var::real("power.total", "Total shaft power of all propulsors (the paper's channel 8)").output().units("W", "kW"),
        ThrustX = Var::real("load.thrust_x", "Propulsor force, ship x").output().units("N", "kN"),
        ThrustY = Var::real("load.thrust_y", "Propulsor force, ship y").output().units("N", "kN"),
        ThrustN = Var::real("load.thrust_n", "Propulsor moment about z").output().units("N.m", "kN.m"),
        WindX = Var::real("load.wind_x", "Wind force, ship x").output().units("N", "kN"),
        WindY = Var::real("load.wind_y", "Wind force, ship y").output().units("N", "kN"),
        WindN = Var::real("load.wind_n", "Wind moment about z").output().units("N.m", "kN.m"),
        CurrentX = Var::real("load.current_x", "Hydrodynamic force of the flow relative to the hull (current tables, cross flow, damping, added-mass Coriolis), ship x").output().units("N", "kN"),
        CurrentY = Var::real("load.current_y", "Hydrodynamic force of the flow relative to the hull (current tables, cross flow, damping, added-mass Coriolis), ship y").output().units("N", "kN"),
        CurrentN = Var::real("load.current_n", "Hydrodynamic moment of the flow relative to the hull, including the Munk moment -(a22 - a11) u_r v_r").output().units("N.m", "kN.m"),
        DriftX = Var::real("load.drift_x", "Slowly varying wave drift force, ship x").output().units("N", "kN"),
        DriftY = Var::real("load.drift_y", "Slowly varying wave drift force, ship y").output().units("N", "kN"),
        DriftN = Var::real("load.drift_n", "Slowly varying wave drift moment about z").output().units("N.m", "kN.m"),
        WaveElevation = Var::real("wave.elevation", "Wave elevation at the CoG").output().unit("m"),
        WindTrueSpeed = Var::real("wind.speed", "True wind speed at the ship, with gusts").output().units("m/s", "kt"),
        WindTrueDir = Var::real("wind.dir", "True wind direction (where it travels), clockwise from north").output().units("rad", "deg"),
    }
}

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

const INIT_PD: [V; UNITS] = [
    V::InitPd_prop_1,
    V::InitPd_prop_2,
    V::InitPd_bow_1,
    V::InitPd_bow_2,
    V::InitPd_bow_3,
    V::InitPd_stern_1,
    V::InitPd_stern_2,
];
const AVAIL: [V; UNITS] = [
    V::Avail_prop_1,
    V::Avail_prop_2,
    V::Avail_bow_1,
    V::Avail_bow_2,
    V::Avail_bow_3,
    V::Avail_stern_1,
    V::Avail_stern_2,
];
const LIMIT: [V; UNITS] = [
    V::Limit_prop_1,
    V::Limit_prop_2,
    V::Limit_bow_1,
    V::Limit_bow_2,
    V::Limit_bow_3,
    V::Limit_stern_1,
    V::Limit_stern_2,
];
const CMD: [V; UNITS] = [
    V::Cmd_prop_1,
    V::Cmd_prop_2,
    V::Cmd_bow_1,
    V::Cmd_bow_2,
    V::Cmd_bow_3,
    V::Cmd_stern_1,
    V::Cmd_stern_2,
];
const PITCH: [V; UNITS] = [
    V::Pitch_prop_1,
    V::Pitch_prop_2,
    V::Pitch_bow_1,
    V::Pitch_bow_2,
    V::Pitch_bow_3,
    V::Pitch_stern_1,
    V::Pitch_stern_2,
];
const THRUST: [V; UNITS] = [
    V::Thrust_prop_1,
    V::Thrust_prop_2,
    V::Thrust_bow_1,
    V::Thrust_bow_2,
    V::Thrust_bow_3,
    V::Thrust_stern_1,
    V::Thrust_stern_2,
];
const POWER: [V; UNITS] = [
    V::Power_prop_1,
    V::Power_prop_2,
    V::Power_bow_1,
    V::Power_bow_2,
    V::Power_bow_3,
    V::Power_stern_1,
    V::Power_stern_2,
];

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
    p.avail = AVAIL.map(|a| v.get_bool(a));
    p.limit = LIMIT.map(|a| v.get(a));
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
        gyro_noise: v.get(V::GyroNoise),
        wind_speed_noise: v.get(V::WindSpeedNoise),
        wind_dir_noise: v.get(V::WindDirNoise),
        avail: AVAIL.map(|a| v.get_bool(a)),
        limit: LIMIT.map(|a| v.get(a)),
        init_pd: INIT_PD.map(|a| v.get(a)),
    })
}

fn write_outputs(o: &plant::Outputs, v: &mut Values) {
    let pairs = [
        (V::SensorPosX, o.sensor_pos[0]),
        (V::SensorPosY, o.sensor_pos[1]),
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
        // Tunable parameters are read anew each step; the fixed ones stay.
        let mut p = plant.params.clone();
        read_tunables(&mut p, v);
        let cmd = CMD.map(|c| v.get(c));
        if (s.t - t).abs() > 1e-9 * t.abs().max(1.0) {
            // A restored FMU state carries its own time; the layer checks
            // communication points, so this only guards model bugs.
            return Err(ModelError::error(format!(
                "dp_plant: internal time {} differs from the communication point {t}",
                s.t
            )));
        }
        plant.step(s, &p, &cmd, t + h);
        // The outputs (a second evaluation of the loads among them) are
        // written when the importer reads them: `write_outputs` below.
        Ok(())
    }

    fn write_outputs(&self, s: &plant::State, v: &mut Values, _ctx: &Context) {
        if let Some(plant) = self.plant.as_ref() {
            // The tunables in force: nothing was set since the step (a set
            // of a parameter writes the outputs first).
            let mut p = plant.params.clone();
            read_tunables(&mut p, v);
            write_outputs(&plant.outputs(s, &p), v);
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
        // What read_tunables reads: the environment's four, then the
        // units' availability and limit.
        let tunables: Vec<V> = [V::CurrentSpeed, V::CurrentDir, V::WindSpeed, V::WindDir]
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
