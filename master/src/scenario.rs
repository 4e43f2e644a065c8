//! Scenarios: a system (inline in TOML, or an SSP 1.0 file) plus run
//! settings, events, recording and plots. Everything is checked against the
//! FMUs' model descriptions; an unknown name gets an error that lists the
//! closest names that exist.

use crate::algorithm::{Connection, Event, Method, Stepping, System};
use crate::record::Signal;
use crate::slave::{FmuSlave, Slave, Value, VarInfo};
pub use crate::spec::{InstanceSpec, SystemSpec, ValueSpec};
use crate::units;
use fmi2_import::util::closest;
use fmi2_import::{Causality, Fmu, VarType};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct InstanceToml {
    name: String,
    fmu: String,
    /// Step as a multiple of the base step (default 1).
    step: Option<u64>,
    /// Save state before each step and retry halves on fmi2Discard.
    rollback: Option<bool>,
    #[serde(default)]
    values: BTreeMap<String, toml::Value>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ConnectionToml {
    from: String,
    to: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct EventToml {
    time: f64,
    set: BTreeMap<String, toml::Value>,
}

/// Recording settings.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecordSpec {
    /// Interval, s (a multiple of the base step; default: the base step).
    pub interval: Option<f64>,
    /// Variables ("instance.variable"); default all outputs.
    pub variables: Option<Vec<String>>,
}

/// One channel of a plot.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChannelSpec {
    /// "instance.variable".
    pub variable: String,
    /// Label (default: the variable).
    pub label: Option<String>,
    /// Display unit (converted from the SI unit).
    pub unit: Option<String>,
}

/// A plot.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlotSpec {
    /// File name in the output folder: `.svg` or `.png`.
    pub file: String,
    /// Title drawn above the plot (default: the scenario's description).
    pub title: Option<String>,
    /// What kind of plot (default: stacked time histories).
    #[serde(default)]
    pub kind: PlotKind,
    /// Stacked: the channels, top to bottom. Footprint: pairs of (north,
    /// east) channels, one trace per pair (e.g. the total and the
    /// low-frequency position), labelled by the pair's first label. Polar:
    /// pairs of (bearing, radius) channels; a bearing is shown in degrees.
    pub channels: Vec<ChannelSpec>,
    /// Footprint and polar: a circle to draw, the name of a verdict limit
    /// (`"radial error"`: its resolved limit, e.g. 6 % of the water depth)
    /// or a value with a unit (`"6 m"`).
    pub limit: Option<String>,
}

/// The kinds of plot a scenario can ask for.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PlotKind {
    /// Time histories in strips over a common time axis (the paper's figure 31).
    #[default]
    Stacked,
    /// North–east position traces with equal scales, the well-head and a
    /// limit circle.
    Footprint,
    /// Radius against compass bearing (0° up, clockwise).
    Polar,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ScenarioToml {
    name: Option<String>,
    description: Option<String>,
    start: Option<f64>,
    stop: f64,
    base_step: Option<f64>,
    method: Option<MethodSpec>,
    order: Option<Vec<String>>,
    /// A system file holding the system instead of [[instance]]: SSP
    /// (.ssd or .ssp) or an OspSystemStructure (.xml).
    system: Option<String>,
    #[serde(default)]
    instance: Vec<InstanceToml>,
    #[serde(default)]
    connection: Vec<ConnectionToml>,
    connect_by_name: Option<bool>,
    /// Values by "instance.variable", applied after the instances' own.
    #[serde(default)]
    values: BTreeMap<String, toml::Value>,
    #[serde(default)]
    event: Vec<EventToml>,
    record: Option<RecordSpec>,
    /// How much of the FMUs' logging to show: error, warning (default), info, debug.
    log_level: Option<fmi2_import::LogLevel>,
    #[serde(default)]
    plot: Vec<PlotSpec>,
    /// Headline figures: derived statistics for the summary.
    #[serde(default)]
    headline: Vec<HeadlineSpec>,
    /// Statistics (headlines and verdict limits) count samples from this time, s.
    statistics_from: Option<f64>,
    /// Criteria the run is judged against.
    verdict: Option<VerdictSpec>,
}

/// The criteria a run is judged against (`[verdict]` with `[[verdict.limit]]`).
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VerdictSpec {
    /// The limits; the run passes when every one holds.
    #[serde(default)]
    pub limit: Vec<LimitSpec>,
    /// End the run at the first sample at which a limit's "lost" bound is
    /// passed (the verdict is then "lost" whatever follows; the summary
    /// says when and why the run ended). Runs that only exceed a limit go
    /// on: their largest values are what a study's statistics need.
    #[serde(default)]
    pub stop_when_lost: bool,
}

/// One limit of a verdict: the largest value (or largest absolute value) of
/// a variable over the statistics window must stay within `max`; beyond
/// `lost`, at any time, the run is "lost" (the ship left its station).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LimitSpec {
    /// Name in the summary ("radial error").
    pub name: String,
    /// "instance.variable".
    pub variable: String,
    /// Compare the largest absolute value (default: the largest value).
    #[serde(default)]
    pub absolute: bool,
    /// The limit: a number in the variable's unit, a number with a unit
    /// ("6 m", "3 deg"), or a percentage of `of` ("6 %").
    pub max: toml::Value,
    /// Beyond this (same forms as `max`) the run is "lost".
    pub lost: Option<toml::Value>,
    /// "instance.variable" whose value (read at the start) a percentage
    /// refers to, e.g. "plant.site.water_depth".
    pub of: Option<String>,
}

/// The coupling method as a scenario names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
pub enum MethodSpec {
    /// "jacobi": all instances step at once, then exchange.
    #[serde(rename = "jacobi")]
    Jacobi,
    /// "gauss-seidel": one after another in `order`.
    #[serde(rename = "gauss-seidel", alias = "gauss_seidel")]
    GaussSeidel,
}

/// The statistic a headline figure takes of its signal's samples.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Stat {
    /// Largest value.
    Max,
    /// Smallest value.
    Min,
    /// Mean.
    Mean,
    /// Standard deviation (population).
    Std,
    /// Largest absolute value.
    MaxAbs,
    /// Fraction of samples that are not 0 (for Booleans: share of time true).
    ShareTrue,
}

/// A headline figure for the summary.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HeadlineSpec {
    /// Name of the figure.
    pub name: String,
    /// "instance.variable".
    pub variable: String,
    /// The statistic: max, min, mean, std, max_abs or share_true.
    pub stat: Stat,
    /// Display unit.
    pub unit: Option<String>,
}

/// A scenario as read from its file, not yet instantiated.
#[derive(Clone, Debug)]
pub struct Scenario {
    /// The file.
    pub file: PathBuf,
    /// Every file the scenario was read from: the scenario itself and the
    /// SSP system file it names (the FMUs are in `system.instances`).
    pub sources: Vec<PathBuf>,
    /// What the scenario is, in a sentence (the default plot title).
    pub description: String,
    /// The system.
    pub system: SystemSpec,
    /// Coupling method.
    pub method: MethodSpec,
    /// Gauss–Seidel order (instance names).
    pub order: Vec<String>,
    /// Extra values by "instance.variable".
    pub values: Vec<(String, ValueSpec)>,
    /// Events (time, "instance.variable", value).
    pub events: Vec<(f64, String, ValueSpec)>,
    /// What results.csv records, and how often.
    pub record: RecordSpec,
    /// The plots drawn into the output folder after the run.
    pub plots: Vec<PlotSpec>,
    /// Headline figures.
    pub headlines: Vec<HeadlineSpec>,
    /// Statistics (headlines, verdict limits) count samples at t ≥ this, s.
    pub statistics_from: Option<f64>,
    /// Criteria the run is judged against.
    pub verdict: Option<VerdictSpec>,
    /// How much of the FMUs' logging the run shows (`log_level`; the
    /// command line's `--log-level` overrides it).
    pub log_level: fmi2_import::LogLevel,
    /// Progress output on stderr as the run goes (set by the command line,
    /// not by the file).
    pub progress: crate::progress::ProgressOutput,
}

fn rel(base: &Path, p: &str) -> PathBuf {
    let q = Path::new(p);
    if q.is_absolute() {
        q.to_path_buf()
    } else {
        crate::util::normalize(&base.parent().unwrap_or(Path::new(".")).join(q))
    }
}

/// Names the run writes itself; a plot may not take them.
pub const RESERVED_OUTPUTS: &[&str] = &["results.csv", "summary.json"];

/// A plot's `file` is a plain `.svg` file name inside the output folder:
/// no folder part, no `..`, not absolute, not hidden, not one of the
/// run's own files, not used twice.
pub fn check_plot_files(plots: &[PlotSpec]) -> Result<(), String> {
    let mut seen: Vec<&str> = Vec::new();
    for p in plots {
        let name = p.file.as_str();
        let plain = !name.is_empty()
            && !name.starts_with('.')
            && !name.contains(['/', '\\', '\0'])
            && Path::new(name).file_name().is_some_and(|n| n == name);
        if !plain {
            return Err(format!(
                "plot file {name:?} must be a plain file name inside the output folder (no folders, no \"..\", not absolute, not hidden)"
            ));
        }
        if RESERVED_OUTPUTS
            .iter()
            .any(|r| r.eq_ignore_ascii_case(name))
        {
            return Err(format!(
                "plot file {name:?} would overwrite the run's own {name}"
            ));
        }
        if dp_plot::Format::of(Path::new(name)).is_none() {
            return Err(format!("plot file {name:?} must end in .svg or .png"));
        }
        if p.kind != PlotKind::Stacked
            && (p.channels.is_empty() || !p.channels.len().is_multiple_of(2))
        {
            return Err(format!(
                "plot {name:?} ({:?}): channels come in pairs ({}), {} given",
                p.kind,
                if p.kind == PlotKind::Footprint {
                    "north, east"
                } else {
                    "bearing, radius"
                },
                p.channels.len()
            ));
        }
        if p.kind == PlotKind::Stacked && p.limit.is_some() {
            return Err(format!(
                "plot {name:?}: `limit` is for footprint and polar plots"
            ));
        }
        if seen.iter().any(|s| s.eq_ignore_ascii_case(name)) {
            return Err(format!("plot file {name:?} is used by two plots"));
        }
        seen.push(name);
    }
    Ok(())
}

fn values_of(
    m: &BTreeMap<String, toml::Value>,
    ctx: &str,
) -> Result<Vec<(String, ValueSpec)>, String> {
    m.iter()
        .map(|(k, v)| {
            ValueSpec::from_toml(v)
                .map(|x| (k.clone(), x))
                .map_err(|e| format!("{ctx}: {k}: {e}"))
        })
        .collect()
}

/// A system file: SSP (`.ssd`, `.ssp`) or an OspSystemStructure (`.xml`).
fn read_system(path: &Path) -> Result<SystemSpec, String> {
    match path.extension().and_then(|e| e.to_str()) {
        Some("xml") => Ok(crate::osp::read(path)?),
        _ => Ok(crate::ssp::read(path)?),
    }
}

impl Scenario {
    /// Read a scenario file (TOML), or a system file as a bare system: SSP
    /// (`.ssd`, `.ssp`) or OspSystemStructure (`.xml`).
    pub fn load(path: &Path) -> Result<Scenario, crate::Error> {
        Self::load_text(path).map_err(crate::Error::Input)
    }

    fn load_text(path: &Path) -> Result<Scenario, String> {
        let f = path.display().to_string();
        let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
        if ext == "ssd" || ext == "ssp" || ext == "xml" {
            let system = read_system(path)?;
            return Ok(Scenario {
                file: path.to_path_buf(),
                sources: vec![path.to_path_buf()],
                description: String::new(),
                system,
                method: MethodSpec::Jacobi,
                order: vec![],
                values: vec![],
                events: vec![],
                record: RecordSpec::default(),
                plots: vec![],
                headlines: vec![],
                log_level: Default::default(),
                progress: Default::default(),
                statistics_from: None,
                verdict: None,
            });
        }
        let text = std::fs::read_to_string(path).map_err(|e| format!("{f}: cannot read: {e}"))?;
        Scenario::parse_text(&text, path)
    }

    /// Parse TOML text; `path` resolves relative FMU paths and names errors.
    pub fn parse(text: &str, path: &Path) -> Result<Scenario, crate::Error> {
        Self::parse_text(text, path).map_err(crate::Error::Input)
    }

    fn parse_text(text: &str, path: &Path) -> Result<Scenario, String> {
        let f = path.display().to_string();
        let t: ScenarioToml = toml::from_str(text).map_err(|e| format!("{f}: {e}"))?;
        let mut system = if let Some(s) = &t.system {
            if !t.instance.is_empty() || !t.connection.is_empty() {
                return Err(format!("{f}: give the system either as `system = \"{s}\"` or as [[instance]]/[[connection]], not both"));
            }
            let mut sys = read_system(&rel(path, s))?;
            sys.start = t.start.unwrap_or(sys.start);
            sys.stop = t.stop;
            if let Some(b) = t.base_step {
                sys.base_step = b;
            }
            sys
        } else {
            if t.instance.is_empty() {
                return Err(format!(
                    "{f}: no [[instance]] and no `system = \"file.ssd\"`"
                ));
            }
            let mut instances = Vec::new();
            for i in &t.instance {
                if i.name.contains('.') || i.name.is_empty() {
                    return Err(format!(
                        "{f}: instance name {:?} must be non-empty and contain no '.'",
                        i.name
                    ));
                }
                if instances.iter().any(|x: &InstanceSpec| x.name == i.name) {
                    return Err(format!("{f}: instance name {:?} is used twice", i.name));
                }
                instances.push(InstanceSpec {
                    name: i.name.clone(),
                    fmu: rel(path, &i.fmu),
                    step: i.step.unwrap_or(1),
                    rollback: i.rollback.unwrap_or(false),
                    values: values_of(&i.values, &format!("{f}: instance {}", i.name))?,
                });
            }
            let mut connections = Vec::new();
            for c in &t.connection {
                let split = |s: &str| -> Result<(String, String), String> {
                    s.split_once('.')
                        .map(|(a, b)| (a.to_string(), b.to_string()))
                        .ok_or_else(|| {
                            format!("{f}: connection end {s:?} must be \"instance.variable\"")
                        })
                };
                let (fi, fv) = split(&c.from)?;
                let (ti, tv) = split(&c.to)?;
                connections.push(crate::spec::ConnectionSpec::new(fi, fv, ti, tv));
            }
            SystemSpec {
                name: t.name.clone().unwrap_or_else(|| {
                    path.file_stem()
                        .map(|s| s.to_string_lossy().to_string())
                        .unwrap_or_default()
                }),
                instances,
                connections,
                base_step: t
                    .base_step
                    .ok_or_else(|| format!("{f}: base_step is missing"))?,
                start: t.start.unwrap_or(0.0),
                stop: t.stop,
                connect_by_name: t.connect_by_name.unwrap_or(false),
                unpacked: None,
            }
        };
        if t.connect_by_name.is_some() {
            system.connect_by_name = t.connect_by_name.unwrap_or(false);
        }
        check_plot_files(&t.plot).map_err(|e| format!("{f}: {e}"))?;
        let mut events = Vec::new();
        for e in &t.event {
            for (k, v) in &e.set {
                events.push((
                    e.time,
                    k.clone(),
                    ValueSpec::from_toml(v)
                        .map_err(|x| format!("{f}: event at {}: {k}: {x}", e.time))?,
                ));
            }
        }
        let mut sources = vec![path.to_path_buf()];
        if let Some(s) = &t.system {
            sources.push(rel(path, s));
        }
        Ok(Scenario {
            file: path.to_path_buf(),
            sources,
            description: t.description.unwrap_or_default(),
            system,
            method: t.method.unwrap_or(MethodSpec::Jacobi),
            order: t.order.unwrap_or_default(),
            values: values_of(&t.values, &f)?,
            events,
            record: t.record.unwrap_or_default(),
            plots: t.plot,
            headlines: t.headline,
            statistics_from: t.statistics_from,
            verdict: t.verdict,
            log_level: t.log_level.unwrap_or_default(),
            progress: Default::default(),
        })
    }
}

/// A scenario made into a runnable system.
pub struct Built {
    /// The system.
    pub system: System,
    /// Start, base step, ticks and each instance's step ratio.
    pub stepping: Stepping,
    /// Timed value changes, resolved to ticks and value references.
    pub events: Vec<Event>,
    /// Recorded signals.
    pub signals: Vec<Signal>,
    /// Recording interval in base ticks.
    pub interval: u64,
    /// Loaded FMUs by instance.
    pub fmus: Vec<Arc<Fmu>>,
    /// Instance names.
    pub names: Vec<String>,
}

impl Built {
    /// Find "instance.variable"; the error lists the closest names.
    pub fn lookup(&self, full: &str) -> Result<(usize, VarInfo), String> {
        lookup(&self.names, &self.fmus, full)
    }
}

fn lookup(names: &[String], fmus: &[Arc<Fmu>], full: &str) -> Result<(usize, VarInfo), String> {
    let Some((inst, var)) = full.split_once('.') else {
        return Err(format!(
            "{full:?} must be \"instance.variable\" (instances: {})",
            names.join(", ")
        ));
    };
    let Some(i) = names.iter().position(|n| n == inst) else {
        return Err(format!(
            "unknown instance {inst:?} in {full:?}; instances: {}",
            names.join(", ")
        ));
    };
    match fmus[i].md.variable(var) {
        Some(v) => Ok((i, VarInfo::from(v))),
        None => Err(format!(
            "unknown variable {var:?} in instance {inst} ({}); closest: {}",
            fmus[i].md.model_identifier,
            closest(var, fmus[i].md.variables.iter().map(|v| v.name.as_str()), 4).join(", ")
        )),
    }
}

/// The largest number of base ticks a run may have: times stay exact in
/// f64 (2^53) and tick·base_ns fits in u64 nanoseconds.
const MAX_TICKS: f64 = 9_007_199_254_740_992.0;

fn to_value(spec: &ValueSpec, var: &VarInfo, fmu: &Fmu, what: &str) -> Result<Value, String> {
    let v = to_value_unchecked(spec, var, fmu, what)?;
    // The model description's range, checked here so that a campaign's
    // plan finds it (the FMU checks it again).
    let x = match &v {
        Value::Real(x) => *x,
        Value::Integer(i) => *i as f64,
        _ => return Ok(v),
    };
    if let Some(sv) = fmu.md.variable(&var.name) {
        let below = sv.min.is_some_and(|m| x < m);
        let above = sv.max.is_some_and(|m| x > m);
        if below || above || x.is_nan() {
            let unit = var
                .unit
                .as_deref()
                .map(|u| format!(" {u}"))
                .unwrap_or_default();
            return Err(format!(
                "{what}: {}{unit} is outside the range of {} [{}, {}]",
                x,
                var.name,
                sv.min.map_or("-inf".into(), |m| m.to_string()),
                sv.max.map_or("+inf".into(), |m| m.to_string())
            ));
        }
    }
    Ok(v)
}

fn to_value_unchecked(
    spec: &ValueSpec,
    var: &VarInfo,
    fmu: &Fmu,
    what: &str,
) -> Result<Value, String> {
    let ctx = |m: String| format!("{what}: {m}");
    let kind = var.ty.name();
    match (var.ty, spec) {
        (VarType::String, ValueSpec::Text(s)) => {
            if s.contains('\0') {
                return Err(ctx(format!(
                    "the text {s:?} holds a NUL character, which a C string cannot carry"
                )));
            }
            Ok(Value::String(s.clone()))
        }
        (VarType::String, ValueSpec::Num(x, None)) => Ok(Value::String(format!("{x}"))),
        (VarType::Boolean, ValueSpec::Bool(b)) => Ok(Value::Boolean(*b)),
        (VarType::Boolean, ValueSpec::Num(x, None)) if *x == 0.0 || *x == 1.0 => {
            Ok(Value::Boolean(*x != 0.0))
        }
        (VarType::Boolean, ValueSpec::Text(t)) => crate::spec::parse_bool(t)
            .map(Value::Boolean)
            .ok_or_else(|| {
                ctx(format!(
                    "{t:?} is not a Boolean for {}: expected true, false, 1 or 0 (any case)",
                    var.name
                ))
            }),
        (VarType::Integer | VarType::Enumeration, ValueSpec::Num(x, None)) => {
            if x.fract() != 0.0 || !x.is_finite() {
                return Err(ctx(format!(
                    "{x} is not a whole number; {} is an {kind} variable",
                    var.name
                )));
            }
            if *x < i32::MIN as f64 || *x > i32::MAX as f64 {
                return Err(ctx(format!(
                    "{x} is outside the range of an FMI {kind} ({} to {})",
                    i32::MIN,
                    i32::MAX
                )));
            }
            Ok(Value::Integer(*x as i32))
        }
        (VarType::Real, ValueSpec::Num(x, u)) => {
            let si = match u {
                Some(u) => units::to_si(*x, u, var.unit.as_deref(), &fmu.md).map_err(ctx)?,
                None => *x,
            };
            Ok(Value::Real(si))
        }
        (_, s) => Err(ctx(format!(
            "{} does not fit {} variable {}",
            s.describe(),
            var.ty.article_name(),
            var.name
        ))),
    }
}

/// Step 1 of [`build`]: load each instance's FMU (each file once).
pub fn load_fmus(sc: &Scenario) -> Result<Vec<Arc<Fmu>>, crate::Error> {
    let f = sc.file.display().to_string();
    let mut cache: BTreeMap<PathBuf, Arc<Fmu>> = BTreeMap::new();
    let mut fmus = Vec::new();
    for i in &sc.system.instances {
        let fmu = match cache.get(&i.fmu) {
            Some(x) => x.clone(),
            None => {
                let x = Arc::new(Fmu::load(&i.fmu).map_err(|source| crate::Error::Fmu {
                    file: f.clone(),
                    instance: i.name.clone(),
                    source,
                })?);
                cache.insert(i.fmu.clone(), x.clone());
                x
            }
        };
        fmus.push(fmu);
    }
    Ok(fmus)
}

/// A scenario checked against its FMUs, before anything is instantiated:
/// every value, connection, time, event and recorded signal resolved.
pub struct Resolved {
    /// Start values (instance, variable, value).
    pub start_values: Vec<(usize, VarInfo, Value)>,
    /// Output-to-input connections, checked for type and unit.
    pub connections: Vec<Connection>,
    /// Start, base step, ticks and each instance's step ratio.
    pub stepping: Stepping,
    /// Timed value changes, resolved to ticks and value references.
    pub events: Vec<Event>,
    /// Recorded signals.
    pub signals: Vec<Signal>,
    /// Recording interval in base ticks.
    pub interval: u64,
    /// Instance names.
    pub names: Vec<String>,
}

/// Step 2 of [`build`]: check the scenario with `overrides` against the
/// loaded FMUs. Everything that can be wrong in a scenario fails here,
/// before the first step.
pub fn resolve(
    sc: &Scenario,
    overrides: &[(String, ValueSpec)],
    fmus: &[Arc<Fmu>],
) -> Result<Resolved, String> {
    let f = sc.file.display().to_string();
    let names: Vec<String> = sc.system.instances.iter().map(|i| i.name.clone()).collect();
    let start_values =
        resolve_values(sc, overrides, &names, fmus).map_err(|e| format!("{f}: {e}"))?;
    let connections = resolve_connections(sc, &names, fmus).map_err(|e| format!("{f}: {e}"))?;
    let stepping = resolve_stepping(sc, &names).map_err(|e| format!("{f}: {e}"))?;
    let events = resolve_events(sc, &names, fmus, &stepping, &connections)
        .map_err(|e| format!("{f}: {e}"))?;
    let signals = resolve_signals(sc, &names, fmus).map_err(|e| format!("{f}: record: {e}"))?;
    let interval = match sc.record.interval {
        None => 1,
        Some(x) => {
            let m = x * 1e9 / stepping.base_ns as f64;
            if !(x.is_finite() && m >= 0.5 && (m - m.round()).abs() <= 1e-6) {
                return Err(format!(
                    "{f}: record.interval = {x} s must be a positive whole multiple of base_step = {} s",
                    sc.system.base_step
                ));
            }
            m.round() as u64
        }
    };
    Ok(Resolved {
        start_values,
        connections,
        stepping,
        events,
        signals,
        interval,
        names,
    })
}

/// Values: per instance, then scenario-wide, then overrides (campaigns).
fn resolve_values(
    sc: &Scenario,
    overrides: &[(String, ValueSpec)],
    names: &[String],
    fmus: &[Arc<Fmu>],
) -> Result<Vec<(usize, VarInfo, Value)>, String> {
    let mut all: Vec<(String, ValueSpec)> = Vec::new();
    for i in &sc.system.instances {
        for (k, v) in &i.values {
            all.push((format!("{}.{k}", i.name), v.clone()));
        }
    }
    all.extend(sc.values.iter().cloned());
    all.extend(overrides.iter().cloned());
    let mut start_values = Vec::new();
    for (k, v) in &all {
        let (i, var) = lookup(names, fmus, k)?;
        if !matches!(var.causality, Causality::Parameter | Causality::Input) {
            return Err(format!(
                "{k} is {} variable; only parameters and inputs can be given values",
                fmi2_import::util::with_article(var.causality.xml_name())
            ));
        }
        let val = to_value(v, &var, &fmus[i], k)?;
        start_values.push((i, var, val));
    }
    Ok(start_values)
}

/// One connection checked: from an output to an input of one type, with
/// its linear transformation or the unit conversion between the two.
fn connection(
    names: &[String],
    fmus: &[Arc<Fmu>],
    (a, av): (usize, VarInfo),
    (b, bv): (usize, VarInfo),
    linear: Option<(f64, f64)>,
) -> Result<Connection, String> {
    let what = format!(
        "connection {}.{} -> {}.{}",
        names[a], av.name, names[b], bv.name
    );
    if av.causality != Causality::Output || bv.causality != Causality::Input {
        return Err(format!(
            "{what} must go from an output to an input (it goes from {} to {})",
            fmi2_import::util::with_article(av.causality.xml_name()),
            fmi2_import::util::with_article(bv.causality.xml_name())
        ));
    }
    let compatible = av.ty == bv.ty
        || matches!(
            (av.ty, bv.ty),
            (VarType::Integer, VarType::Enumeration) | (VarType::Enumeration, VarType::Integer)
        );
    if !compatible {
        return Err(format!(
            "{what}: {} {} cannot feed {} {} (SSP and libcosim connect only variables of one type)",
            av.ty.article_name(),
            av.name,
            bv.ty.article_name(),
            bv.name
        ));
    }
    let convert = if let Some((factor, offset)) = linear {
        if !(factor.is_finite() && offset.is_finite()) {
            return Err(format!(
                "{what}: LinearTransformation factor {factor}, offset {offset}: expected finite numbers"
            ));
        }
        if av.ty != VarType::Real {
            return Err(format!(
                "{what}: a LinearTransformation needs Real variables ({} {})",
                av.ty.article_name(),
                av.name
            ));
        }
        Some((factor, offset))
    } else if av.ty == VarType::Real {
        units::connection_conversion(
            av.unit.as_deref(),
            &fmus[a].md,
            bv.unit.as_deref(),
            &fmus[b].md,
        )
        .map_err(|e| format!("{what}: {e}"))?
    } else {
        None
    };
    Ok(Connection {
        from: a,
        from_var: av,
        to: b,
        to_var: bv,
        convert,
    })
}

/// Connections: explicit ones and, with `connect_by_name`, outputs to
/// inputs of the same name; each checked for causality, type and unit.
fn resolve_connections(
    sc: &Scenario,
    names: &[String],
    fmus: &[Arc<Fmu>],
) -> Result<Vec<Connection>, String> {
    let mut connections = Vec::new();
    let mut add = |a: usize, av: VarInfo, b: usize, bv: VarInfo, linear: Option<(f64, f64)>| {
        connections.push(connection(names, fmus, (a, av), (b, bv), linear)?);
        Ok::<(), String>(())
    };
    for c in &sc.system.connections {
        let (a, av) = lookup(names, fmus, &format!("{}.{}", c.from, c.from_var))
            .map_err(|e| format!("connection: {e}"))?;
        let (b, bv) = lookup(names, fmus, &format!("{}.{}", c.to, c.to_var))
            .map_err(|e| format!("connection: {e}"))?;
        add(a, av, b, bv, c.linear)?;
    }
    let explicit: Vec<(usize, String)> = sc
        .system
        .connections
        .iter()
        .filter_map(|c| {
            names
                .iter()
                .position(|n| *n == c.to)
                .map(|b| (b, c.to_var.clone()))
        })
        .collect();
    if sc.system.connect_by_name {
        for (b, fb) in fmus.iter().enumerate() {
            for inp in fb
                .md
                .variables
                .iter()
                .filter(|v| v.causality == Causality::Input)
            {
                if explicit.iter().any(|(t, n)| *t == b && *n == inp.name) {
                    continue;
                }
                let src: Vec<usize> = (0..fmus.len())
                    .filter(|a| {
                        *a != b
                            && fmus[*a]
                                .md
                                .variable(&inp.name)
                                .is_some_and(|v| v.causality == Causality::Output)
                    })
                    .collect();
                if src.len() > 1 {
                    return Err(format!("connect_by_name: input {}.{} has several sources ({}); connect it explicitly", names[b], inp.name, src.iter().map(|a| names[*a].clone()).collect::<Vec<_>>().join(", ")));
                }
                if let Some(&a) = src.first() {
                    let av = VarInfo::from(fmus[a].md.variable(&inp.name).unwrap());
                    add(a, av, b, VarInfo::from(inp), None)?;
                }
            }
        }
    }
    for (k, c) in connections.iter().enumerate() {
        if connections[..k].iter().any(|d| d.feeds(c.to, &c.to_var)) {
            return Err(format!(
                "input {}.{} is connected twice",
                names[c.to], c.to_var.name
            ));
        }
    }
    Ok(connections)
}

/// Times: finite, positive where they must be, on the nanosecond grid,
/// representable as an integer tick count; every instance's step divides
/// the span; the coupling method and its order.
fn resolve_stepping(sc: &Scenario, names: &[String]) -> Result<Stepping, String> {
    let sys = &sc.system;
    if sys.base_step.is_nan() {
        // Not a number, or none given (an SSD read without an
        // osp:FixedStepAlgorithm annotation holds NaN).
        return Err(
            "base_step = NaN s must be a positive, finite whole number of nanoseconds (a system file without an osp:FixedStepAlgorithm baseStepSize gives none: give it with `run --base-step H` or `base_step` in a scenario)".into(),
        );
    }
    let base_ns = (sys.base_step * 1e9).round();
    if !(sys.base_step.is_finite()
        && (1.0..MAX_TICKS).contains(&base_ns)
        && ((base_ns / 1e9) - sys.base_step).abs() <= 1e-12 * sys.base_step.max(1.0))
    {
        return Err(format!(
            "base_step = {} s must be a positive, finite whole number of nanoseconds",
            sys.base_step
        ));
    }
    if !sys.start.is_finite() {
        return Err(format!("start = {} s must be a finite number", sys.start));
    }
    let span = (sys.stop - sys.start) * 1e9 / base_ns;
    let ticks = span.round();
    if !(sys.stop.is_finite() && sys.stop > sys.start) {
        return Err(format!(
            "stop = {} s must be a finite time after start = {} s",
            sys.stop, sys.start
        ));
    }
    if ticks.is_nan() || ticks >= MAX_TICKS || ticks * base_ns >= u64::MAX as f64 {
        return Err(format!(
            "stop - start = {} s is {ticks:e} base steps of {} s, more than a run can count exactly ({MAX_TICKS:e})",
            sys.stop - sys.start,
            sys.base_step
        ));
    }
    if (span - ticks).abs().is_nan() || (span - ticks).abs() > 1e-6 || ticks < 1.0 {
        return Err(format!(
            "stop - start = {} s must be a positive whole multiple of base_step = {} s",
            sys.stop - sys.start,
            sys.base_step
        ));
    }
    // The FMUs' rule (fmi2_export::step_representable): at the run's
    // largest time a base step must still be a distinct, faithful step.
    let far = sys.start.abs().max(sys.stop.abs());
    let d = (far + sys.base_step) - far;
    if !(d > 0.0 && (d - sys.base_step).abs() <= 1e-3 * sys.base_step) {
        return Err(format!(
            "at t = {far} s a base step of {} s cannot be represented (t + h - t = {d} s): the times are too large for the step; start nearer 0",
            sys.base_step
        ));
    }
    let ticks = ticks as u64;
    let mut ratios = Vec::new();
    for i in &sys.instances {
        if i.step == 0 {
            return Err(format!(
                "instance {}: step = 0; it must be a whole number of base steps, at least 1",
                i.name
            ));
        }
        if !ticks.is_multiple_of(i.step) {
            return Err(format!(
                "instance {}: its step ({} × base_step = {} s) does not divide stop - start = {} s ({ticks} base steps); choose a stop time that is a multiple of it",
                i.name,
                i.step,
                i.step as f64 * base_ns / 1e9,
                sys.stop - sys.start
            ));
        }
        ratios.push(i.step);
    }
    let method = match sc.method {
        MethodSpec::Jacobi => {
            if !sc.order.is_empty() {
                return Err("order is given but method is jacobi (all instances step at once); remove order or set method = \"gauss-seidel\"".into());
            }
            Method::Jacobi
        }
        MethodSpec::GaussSeidel => {
            let names_in = if sc.order.is_empty() {
                names.to_vec()
            } else {
                sc.order.clone()
            };
            let mut order = Vec::new();
            for n in &names_in {
                let i = names.iter().position(|x| x == n).ok_or_else(|| {
                    format!(
                        "order: unknown instance {n:?}; instances: {}",
                        names.join(", ")
                    )
                })?;
                if order.contains(&i) {
                    return Err(format!("order names instance {n:?} twice"));
                }
                order.push(i);
            }
            if order.len() != names.len() {
                return Err(format!(
                    "order must name every instance once ({})",
                    names.join(", ")
                ));
            }
            Method::GaussSeidel(order)
        }
    };
    Ok(Stepping {
        start: sys.start,
        base_ns: base_ns as u64,
        ticks,
        ratios,
        method,
    })
}

/// Events: on the base grid, within the run, on a variable that can
/// change during a run and that no connection overwrites.
fn resolve_events(
    sc: &Scenario,
    names: &[String],
    fmus: &[Arc<Fmu>],
    st: &Stepping,
    connections: &[Connection],
) -> Result<Vec<Event>, String> {
    let mut events = Vec::new();
    for (t, k, v) in &sc.events {
        let ctx = format!("event at {t} s");
        if !t.is_finite() || *t < st.start || *t > st.stop() {
            return Err(format!(
                "{ctx}: the time must be a finite time from start = {} s to stop = {} s",
                st.start,
                st.stop()
            ));
        }
        let (i, var) = lookup(names, fmus, k).map_err(|e| format!("{ctx}: {e}"))?;
        let tunable = var.causality == Causality::Input
            || (var.causality == Causality::Parameter
                && var.variability == fmi2_import::Variability::Tunable);
        if !tunable {
            return Err(format!(
                "{ctx}: {k} is {} {}; only inputs and tunable parameters can change during a run",
                var.causality, var.variability
            ));
        }
        if connections.iter().any(|c| c.feeds(i, &var)) {
            return Err(format!(
                "{ctx}: {k} is connected to an output, which sets it before every step; the event would have no effect"
            ));
        }
        let m = (t - st.start) * 1e9 / st.base_ns as f64;
        if (m - m.round()).abs() > 1e-6 {
            return Err(format!(
                "{ctx} is not on the base step grid ({} s)",
                st.base()
            ));
        }
        let value = to_value(v, &var, &fmus[i], &format!("{ctx}: {k}"))?;
        events.push(Event {
            tick: m.round() as u64,
            slave: i,
            var,
            value,
        });
    }
    Ok(events)
}

/// Recorded signals: the listed variables, or every non-String output.
fn resolve_signals(
    sc: &Scenario,
    names: &[String],
    fmus: &[Arc<Fmu>],
) -> Result<Vec<Signal>, String> {
    let mut signals = Vec::new();
    match &sc.record.variables {
        Some(vs) => {
            for k in vs {
                let (i, var) = lookup(names, fmus, k)?;
                if var.ty == VarType::String {
                    return Err(format!(
                        "{k} is a String variable; results.csv records numbers (Real, Integer, Boolean)"
                    ));
                }
                signals.push(Signal {
                    slave: i,
                    var,
                    column: k.clone(),
                });
            }
        }
        None => {
            for (i, fm) in fmus.iter().enumerate() {
                for v in fm
                    .md
                    .variables
                    .iter()
                    .filter(|v| v.causality == Causality::Output && v.ty != VarType::String)
                {
                    signals.push(Signal {
                        slave: i,
                        var: VarInfo::from(v),
                        column: format!("{}.{}", names[i], v.name),
                    });
                }
            }
        }
    }
    Ok(signals)
}

/// Load the FMUs, check everything ([`resolve`]), then instantiate.
pub fn build(sc: &Scenario, overrides: &[(String, ValueSpec)]) -> Result<Built, crate::Error> {
    let fmus = load_fmus(sc)?;
    let r = resolve(sc, overrides, &fmus)?;
    Ok(instantiate(sc, r, fmus)?)
}

/// Step 3 of [`build`]: one slave per instance.
pub fn instantiate(sc: &Scenario, r: Resolved, fmus: Vec<Arc<Fmu>>) -> Result<Built, String> {
    let f = sc.file.display().to_string();
    let mut slaves: Vec<Box<dyn Slave>> = Vec::new();
    for (i, fmu) in sc.system.instances.iter().zip(&fmus) {
        let s = FmuSlave::with_log(fmu.clone(), &i.name, i.rollback, sc.log_level)
            .map_err(|e| format!("{f}: instance {}: {e}", i.name))?;
        slaves.push(Box::new(s));
    }
    Ok(Built {
        system: System {
            slaves,
            connections: r.connections,
            start_values: r.start_values,
        },
        stepping: r.stepping,
        events: r.events,
        signals: r.signals,
        interval: r.interval,
        fmus,
        names: r.names,
    })
}
