//! Scenarios: a system (inline in TOML, or an SSP 1.0 file) plus run
//! settings, events, recording and plots. Everything is checked against the
//! FMUs' model descriptions; an unknown name gets an error that lists the
//! closest names that exist.

use crate::algorithm::{Connection, Event, Method, Stepping, System};
use crate::fmi::{Fmu, VarType};
use crate::record::Signal;
use crate::slave::{FmuSlave, Slave, Value, VarInfo};
use crate::units;
use crate::util::closest;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// A value as written in a scenario: a number, a number with a unit in a
/// string ("45 kt"), a Boolean, or a string.
#[derive(Clone, Debug, PartialEq)]
pub enum ValueSpec {
    /// Number, with an optional unit.
    Num(f64, Option<String>),
    /// Boolean.
    Bool(bool),
    /// Text (for String variables).
    Text(String),
}

impl ValueSpec {
    /// From a TOML value.
    pub fn from_toml(v: &toml::Value) -> Result<ValueSpec, String> {
        match v {
            toml::Value::Float(x) => Ok(ValueSpec::Num(*x, None)),
            toml::Value::Integer(i) => Ok(ValueSpec::Num(*i as f64, None)),
            toml::Value::Boolean(b) => Ok(ValueSpec::Bool(*b)),
            toml::Value::String(s) if matches!(s.trim(), "true" | "false") => {
                Ok(ValueSpec::Bool(s.trim() == "true"))
            }
            toml::Value::String(s) => Ok(match units::split(s) {
                Ok((x, u)) => ValueSpec::Num(x, u),
                Err(_) => ValueSpec::Text(s.clone()),
            }),
            other => Err(format!(
                "{other} is not a number, \"number unit\", Boolean or string"
            )),
        }
    }
}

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
    /// File name (.svg) in the output folder.
    pub file: String,
    /// Title.
    pub title: Option<String>,
    /// Channels, top to bottom.
    pub channels: Vec<ChannelSpec>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ScenarioToml {
    name: Option<String>,
    description: Option<String>,
    start: Option<f64>,
    stop: f64,
    base_step: Option<f64>,
    method: Option<String>,
    order: Option<Vec<String>>,
    /// An SSP file (.ssd or .ssp) holding the system instead of [[instance]].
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
    #[serde(default)]
    plot: Vec<PlotSpec>,
    /// Headline figures: derived statistics for the summary.
    #[serde(default)]
    headline: Vec<HeadlineSpec>,
}

/// A headline figure for the summary.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HeadlineSpec {
    /// Name of the figure.
    pub name: String,
    /// "instance.variable".
    pub variable: String,
    /// max | mean | min | std | share_true (fraction of samples ≠ 0).
    pub stat: String,
    /// Display unit.
    pub unit: Option<String>,
}

/// An instance of the system description.
#[derive(Clone, Debug)]
pub struct InstanceSpec {
    /// Name.
    pub name: String,
    /// FMU path (resolved).
    pub fmu: PathBuf,
    /// Step multiple of the base step.
    pub step: u64,
    /// Rollback on discard.
    pub rollback: bool,
    /// Values by variable name.
    pub values: Vec<(String, ValueSpec)>,
}

/// A system: instances, connections, base step and times.
#[derive(Clone, Debug)]
pub struct SystemSpec {
    /// Name.
    pub name: String,
    /// Instances.
    pub instances: Vec<InstanceSpec>,
    /// Connections (from instance, variable; to instance, variable).
    pub connections: Vec<(String, String, String, String)>,
    /// Base step, s.
    pub base_step: f64,
    /// Start, s.
    pub start: f64,
    /// Stop, s.
    pub stop: f64,
    /// Connect outputs to inputs of equal name.
    pub connect_by_name: bool,
}

/// A scenario as read from its file, not yet instantiated.
#[derive(Clone, Debug)]
pub struct Scenario {
    /// The file.
    pub file: PathBuf,
    /// Description.
    pub description: String,
    /// The system.
    pub system: SystemSpec,
    /// Method: "jacobi" or "gauss-seidel".
    pub method: String,
    /// Gauss–Seidel order (instance names).
    pub order: Vec<String>,
    /// Extra values by "instance.variable".
    pub values: Vec<(String, ValueSpec)>,
    /// Events (time, "instance.variable", value).
    pub events: Vec<(f64, String, ValueSpec)>,
    /// Recording.
    pub record: RecordSpec,
    /// Plots.
    pub plots: Vec<PlotSpec>,
    /// Headline figures.
    pub headlines: Vec<HeadlineSpec>,
}

fn rel(base: &Path, p: &str) -> PathBuf {
    let q = Path::new(p);
    if q.is_absolute() {
        q.to_path_buf()
    } else {
        base.parent().unwrap_or(Path::new(".")).join(q)
    }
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

impl Scenario {
    /// Read a scenario file (TOML), or an SSP file as a bare system.
    pub fn load(path: &Path) -> Result<Scenario, String> {
        let f = path.display().to_string();
        let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
        if ext == "ssd" || ext == "ssp" {
            let system = crate::ssp::read(path)?;
            return Ok(Scenario {
                file: path.to_path_buf(),
                description: String::new(),
                system,
                method: "jacobi".into(),
                order: vec![],
                values: vec![],
                events: vec![],
                record: RecordSpec::default(),
                plots: vec![],
                headlines: vec![],
            });
        }
        let text = std::fs::read_to_string(path).map_err(|e| format!("{f}: cannot read: {e}"))?;
        Scenario::parse(&text, path)
    }

    /// Parse TOML text; `path` resolves relative FMU paths and names errors.
    pub fn parse(text: &str, path: &Path) -> Result<Scenario, String> {
        let f = path.display().to_string();
        let t: ScenarioToml = toml::from_str(text).map_err(|e| format!("{f}: {e}"))?;
        let mut system = if let Some(s) = &t.system {
            if !t.instance.is_empty() || !t.connection.is_empty() {
                return Err(format!("{f}: give the system either as `system = \"{s}\"` or as [[instance]]/[[connection]], not both"));
            }
            let mut sys = crate::ssp::read(&rel(path, s))?;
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
                connections.push((fi, fv, ti, tv));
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
            }
        };
        if t.connect_by_name.is_some() {
            system.connect_by_name = t.connect_by_name.unwrap_or(false);
        }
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
        Ok(Scenario {
            file: path.to_path_buf(),
            description: t.description.unwrap_or_default(),
            system,
            method: t.method.unwrap_or_else(|| "jacobi".into()),
            order: t.order.unwrap_or_default(),
            values: values_of(&t.values, &f)?,
            events,
            record: t.record.unwrap_or_default(),
            plots: t.plot,
            headlines: t.headline,
        })
    }
}

/// A scenario made into a runnable system.
pub struct Built {
    /// The system.
    pub system: System,
    /// Stepping.
    pub stepping: Stepping,
    /// Events.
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

fn to_value(spec: &ValueSpec, var: &VarInfo, fmu: &Fmu, what: &str) -> Result<Value, String> {
    let ctx = |m: String| format!("{what}: {m}");
    match (var.ty, spec) {
        (VarType::String, ValueSpec::Text(s)) => Ok(Value::String(s.clone())),
        (VarType::String, ValueSpec::Num(x, None)) => Ok(Value::String(format!("{x}"))),
        (VarType::Boolean, ValueSpec::Bool(b)) => Ok(Value::Boolean(*b)),
        (VarType::Boolean, ValueSpec::Num(x, None)) if *x == 0.0 || *x == 1.0 => {
            Ok(Value::Boolean(*x != 0.0))
        }
        (VarType::Integer | VarType::Enumeration, ValueSpec::Num(x, None)) if x.fract() == 0.0 => {
            Ok(Value::Integer(*x as i32))
        }
        (VarType::Real, ValueSpec::Num(x, u)) => {
            let si = match u {
                Some(u) => units::to_si(*x, u, var.unit.as_deref(), &fmu.md).map_err(ctx)?,
                None => *x,
            };
            Ok(Value::Real(si))
        }
        (t, s) => Err(ctx(format!("{s:?} does not fit a {t:?} variable"))),
    }
}

/// Load the FMUs, instantiate, wire and check everything.
pub fn build(sc: &Scenario, overrides: &[(String, ValueSpec)]) -> Result<Built, String> {
    let f = sc.file.display().to_string();
    let sys = &sc.system;
    let mut cache: BTreeMap<PathBuf, Arc<Fmu>> = BTreeMap::new();
    let mut fmus = Vec::new();
    let mut slaves: Vec<Box<dyn Slave>> = Vec::new();
    let names: Vec<String> = sys.instances.iter().map(|i| i.name.clone()).collect();
    for i in &sys.instances {
        let fmu = match cache.get(&i.fmu) {
            Some(x) => x.clone(),
            None => {
                let x = Arc::new(
                    Fmu::load(&i.fmu).map_err(|e| format!("{f}: instance {}: {e}", i.name))?,
                );
                cache.insert(i.fmu.clone(), x.clone());
                x
            }
        };
        let s = FmuSlave::new(fmu.clone(), &i.name, i.rollback)
            .map_err(|e| format!("{f}: instance {}: {e}", i.name))?;
        slaves.push(Box::new(s));
        fmus.push(fmu);
    }
    // Values: per instance, then scenario-wide, then overrides (campaigns).
    let mut start_values = Vec::new();
    let mut all: Vec<(String, ValueSpec)> = Vec::new();
    for i in &sys.instances {
        for (k, v) in &i.values {
            all.push((format!("{}.{k}", i.name), v.clone()));
        }
    }
    all.extend(sc.values.iter().cloned());
    all.extend(overrides.iter().cloned());
    for (k, v) in &all {
        let (i, var) = lookup(&names, &fmus, k).map_err(|e| format!("{f}: {e}"))?;
        if !matches!(var.causality.as_str(), "parameter" | "input") {
            return Err(format!(
                "{f}: {k} is a {} variable; only parameters and inputs can be given values",
                var.causality
            ));
        }
        let val = to_value(v, &var, &fmus[i], &format!("{f}: {k}"))?;
        start_values.push((i, var, val));
    }
    // Connections.
    let mut connections = Vec::new();
    for (fi, fv, ti, tv) in &sys.connections {
        let (a, av) = lookup(&names, &fmus, &format!("{fi}.{fv}"))
            .map_err(|e| format!("{f}: connection: {e}"))?;
        let (b, bv) = lookup(&names, &fmus, &format!("{ti}.{tv}"))
            .map_err(|e| format!("{f}: connection: {e}"))?;
        if av.causality != "output" || bv.causality != "input" {
            return Err(format!("{f}: connection {fi}.{fv} -> {ti}.{tv} must go from an output to an input (it goes from {} to {})", av.causality, bv.causality));
        }
        connections.push(Connection {
            from: a,
            from_var: av,
            to: b,
            to_var: bv,
        });
    }
    if sys.connect_by_name {
        for (b, fb) in fmus.iter().enumerate() {
            for inp in fb.md.variables.iter().filter(|v| v.causality == "input") {
                if connections
                    .iter()
                    .any(|c| c.to == b && c.to_var.name == inp.name)
                {
                    continue;
                }
                let src: Vec<usize> = (0..fmus.len())
                    .filter(|a| {
                        *a != b
                            && fmus[*a]
                                .md
                                .variable(&inp.name)
                                .is_some_and(|v| v.causality == "output")
                    })
                    .collect();
                if src.len() > 1 {
                    return Err(format!("{f}: connect_by_name: input {}.{} has several sources ({}); connect it explicitly", names[b], inp.name, src.iter().map(|a| names[*a].clone()).collect::<Vec<_>>().join(", ")));
                }
                if let Some(&a) = src.first() {
                    let av = VarInfo::from(fmus[a].md.variable(&inp.name).unwrap());
                    connections.push(Connection {
                        from: a,
                        from_var: av,
                        to: b,
                        to_var: VarInfo::from(inp),
                    });
                }
            }
        }
    }
    for (k, c) in connections.iter().enumerate() {
        if connections[..k]
            .iter()
            .any(|d| d.to == c.to && d.to_var.vr == c.to_var.vr && d.to_var.ty == c.to_var.ty)
        {
            return Err(format!(
                "{f}: input {}.{} is connected twice",
                names[c.to], c.to_var.name
            ));
        }
    }
    // Stepping.
    let base_ns = (sys.base_step * 1e9).round();
    if base_ns.is_nan()
        || base_ns < 1.0
        || ((base_ns / 1e9) - sys.base_step).abs() > 1e-12 * sys.base_step.max(1.0)
    {
        return Err(format!(
            "{f}: base_step = {} s must be a positive whole number of nanoseconds",
            sys.base_step
        ));
    }
    let base_ns = base_ns as u64;
    let span = (sys.stop - sys.start) * 1e9 / base_ns as f64;
    let ticks = span.round();
    if sys.stop.is_nan() || sys.stop <= sys.start || (span - ticks).abs() > 1e-6 {
        return Err(format!(
            "{f}: stop - start = {} s must be a positive whole multiple of base_step = {} s",
            sys.stop - sys.start,
            sys.base_step
        ));
    }
    let ratios: Vec<u64> = sys.instances.iter().map(|i| i.step.max(1)).collect();
    let method = match sc.method.as_str() {
        "jacobi" => Method::Jacobi,
        "gauss-seidel" | "gauss_seidel" => {
            let mut order = Vec::new();
            let names_in = if sc.order.is_empty() {
                names.clone()
            } else {
                sc.order.clone()
            };
            for n in &names_in {
                let i = names.iter().position(|x| x == n).ok_or_else(|| {
                    format!(
                        "{f}: order: unknown instance {n:?}; instances: {}",
                        names.join(", ")
                    )
                })?;
                order.push(i);
            }
            if order.len() != names.len() {
                return Err(format!(
                    "{f}: order must name every instance once ({})",
                    names.join(", ")
                ));
            }
            Method::GaussSeidel(order)
        }
        m => {
            return Err(format!(
                "{f}: method = {m:?}; expected \"jacobi\" or \"gauss-seidel\""
            ))
        }
    };
    let stepping = Stepping {
        start: sys.start,
        base_ns,
        ticks: ticks as u64,
        ratios,
        method,
    };
    // Events.
    let mut events = Vec::new();
    for (t, k, v) in &sc.events {
        let (i, var) = lookup(&names, &fmus, k).map_err(|e| format!("{f}: event at {t} s: {e}"))?;
        let tunable = var.causality == "input"
            || (var.causality == "parameter" && var.variability == "tunable");
        if !tunable {
            return Err(format!("{f}: event at {t} s: {k} is {} {}; only inputs and tunable parameters can change during a run", var.causality, var.variability));
        }
        let m = (t - sys.start) * 1e9 / base_ns as f64;
        if (m - m.round()).abs() > 1e-6 || m < 0.0 {
            return Err(format!(
                "{f}: event at {t} s is not on the base step grid ({} s)",
                sys.base_step
            ));
        }
        let value = to_value(v, &var, &fmus[i], &format!("{f}: event at {t} s: {k}"))?;
        events.push(Event {
            tick: m.round() as u64,
            slave: i,
            var,
            value,
        });
    }
    // Recording.
    let mut signals = Vec::new();
    match &sc.record.variables {
        Some(vs) => {
            for k in vs {
                let (i, var) = lookup(&names, &fmus, k).map_err(|e| format!("{f}: record: {e}"))?;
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
                    .filter(|v| v.causality == "output" && v.ty != VarType::String)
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
    let interval = match sc.record.interval {
        None => 1,
        Some(x) => {
            let m = x * 1e9 / base_ns as f64;
            if (m - m.round()).abs() > 1e-6 || m < 0.5 {
                return Err(format!(
                    "{f}: record.interval = {x} s must be a whole multiple of base_step = {} s",
                    sys.base_step
                ));
            }
            m.round() as u64
        }
    };
    Ok(Built {
        system: System {
            slaves,
            connections,
            start_values,
            fresh: vec![],
        },
        stepping,
        events,
        signals,
        interval,
        fmus,
        names,
    })
}
