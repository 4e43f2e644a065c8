//! # dp-studies
//!
//! Studies of the drilling vessel built on the master (`dp-master`) and the
//! packaged FMUs. The master stays generic; what is specific to the Pelican
//! and the paper's questions lives here.
//!
//! [`warm_start`]: the equilibrium of the mean loads for a scenario's
//! weather and heading, as start values (pitch per unit for the plant,
//! integral terms for the controller), so a run starts on station instead
//! of at rest with zero pitch in the full storm; and the thrust the
//! units lose in that weather, as the allocation's loss allowances.

pub mod capability;
pub mod compare;
pub mod equilibrium;
pub mod level3;
pub mod level3_site;
pub mod loop_analysis;
pub mod models;
pub mod observer_design;
pub mod report;
pub mod sensitivity;
pub mod stats;
pub mod tuning;
pub mod wave_motions;

use dp_master::scenario::{Scenario, ValueSpec};
use std::collections::BTreeMap;
use std::path::Path;

/// `f` of every item on `jobs` threads (at least one), the results in the
/// items' order whatever the threads did: the one work queue of the
/// studies' parallel steps (the report's runs, the sensitivity variants'
/// warm starts, Level 3's equilibrium starts).
pub fn parallel_map<T: Send, R: Send>(
    items: Vec<T>,
    jobs: usize,
    f: impl Fn(T) -> R + Sync,
) -> Vec<R> {
    let n = items.len();
    let queue = std::sync::Mutex::new(items.into_iter().enumerate());
    let done = std::sync::Mutex::new(Vec::with_capacity(n));
    std::thread::scope(|s| {
        for _ in 0..jobs.max(1) {
            s.spawn(|| loop {
                let Some((i, item)) = queue.lock().unwrap().next() else {
                    break;
                };
                let r = f(item);
                done.lock().unwrap().push((i, r));
            });
        }
    });
    let mut done = done.into_inner().unwrap();
    done.sort_by_key(|(i, _)| *i);
    done.into_iter().map(|(_, r)| r).collect()
}

/// All the machine's cores (1 when that cannot be read).
pub fn all_cores() -> usize {
    std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1)
}

/// Options of [`warm_start`].
#[derive(Clone, Debug)]
pub struct WarmStartOptions {
    /// Name of the plant instance in the scenario.
    pub plant: String,
    /// Name of the controller instance.
    pub controller: String,
    /// Time for the loop to settle, s.
    pub settle: f64,
    /// Time averaged after settling, s.
    pub average: f64,
}

impl Default for WarmStartOptions {
    /// plant / controller, settle 2400 s (about ten closed-loop time
    /// constants at the default bandwidth), average 1200 s (many periods
    /// of the slowly varying drift).
    fn default() -> Self {
        WarmStartOptions {
            plant: "plant".into(),
            controller: "controller".into(),
            settle: 2400.0,
            average: 1200.0,
        }
    }
}

/// Warm-start values: for each instance, variable → value (SI).
#[derive(Clone, Debug, PartialEq)]
pub struct WarmStart {
    /// Plant start values: `init.pd_<unit>`.
    pub plant: BTreeMap<String, f64>,
    /// Controller values: the start values `init.integral_x`, `_y`, `_psi`
    /// and the thrust-loss allowances `alloc.loss_prop`, `_bow`, `_stern`.
    pub controller: BTreeMap<String, f64>,
    /// The mean loads at the equilibrium, ship axes: `wind_x`, `wind_y`,
    /// `wind_n`, `current_*`, `drift_*`, `thrust_*` (N, N·m): what the
    /// propulsors balance, for explaining which group is critical.
    pub loads: BTreeMap<String, f64>,
    /// What the values are the mean of.
    pub note: String,
    /// Whether the propulsors can balance the mean loads within their full
    /// thrust at the scenario's heading (the quasi-static equilibrium,
    /// [`equilibrium::solve`]). Without, there is no equilibrium: the
    /// values are means of a run that drifts off, and
    /// [`WarmStart::write_into`] refuses them.
    pub balanced: bool,
}

impl WarmStart {
    /// The values as overrides for a run ("plant.init.pd_bow_1", ...).
    pub fn overrides(&self, plant: &str, controller: &str) -> Vec<(String, ValueSpec)> {
        self.plant
            .iter()
            .map(|(k, v)| (format!("{plant}.{k}"), ValueSpec::Num(*v, None)))
            .chain(
                self.controller
                    .iter()
                    .map(|(k, v)| (format!("{controller}.{k}"), ValueSpec::Num(*v, None))),
            )
            .collect()
    }

    /// Set the values in a scenario file: the plant's in the `[[instance]]`
    /// named `plant`, the controller's in the one named `controller`, each
    /// key in its `[instance.values]`, where it must already be (add
    /// `"key" = 0.0` once first). The file is edited as TOML (`toml_edit`:
    /// its comments, order and layout stay; only the values change) and
    /// replaced whole (written beside it, then renamed), so a failed write
    /// leaves it as it was. Returns the number of values written.
    pub fn write_into(
        &self,
        scenario: &Path,
        plant: &str,
        controller: &str,
    ) -> Result<usize, String> {
        let f = scenario.display();
        if !self.balanced {
            return Err(format!("{f}: not written: {NO_EQUILIBRIUM}"));
        }
        let text = std::fs::read_to_string(scenario).map_err(|e| format!("{f}: {e}"))?;
        let mut doc: toml_edit::DocumentMut =
            text.parse().map_err(|e| format!("{f}: not TOML: {e}"))?;
        let mut n = 0;
        for (instance, values) in [(plant, &self.plant), (controller, &self.controller)] {
            let table = instance_values(&mut doc, instance).ok_or_else(|| {
                format!("{f}: no [[instance]] named {instance:?} with [instance.values]")
            })?;
            for (k, v) in values {
                let Some(old) = table.get_mut(k).and_then(|i| i.as_value_mut()) else {
                    return Err(format!(
                        "{f}: instance {instance}: no value \"{k}\"; add `\"{k}\" = 0.0` once to its values first"
                    ));
                };
                let mut new: toml_edit::Value = format!("{v:.6e}")
                    .parse()
                    .map_err(|e| format!("{f}: {k} = {v}: {e}"))?;
                *new.decor_mut() = old.decor().clone();
                *old = new;
                n += 1;
            }
        }
        let dir = scenario.parent().filter(|d| !d.as_os_str().is_empty());
        let mut tmp = tempfile::NamedTempFile::new_in(dir.unwrap_or(Path::new(".")))
            .map_err(|e| format!("{f}: cannot write beside it: {e}"))?;
        std::io::Write::write_all(&mut tmp, doc.to_string().as_bytes())
            .map_err(|e| format!("{f}: {e}"))?;
        tmp.persist(scenario).map_err(|e| format!("{f}: {e}"))?;
        Ok(n)
    }

    /// TOML lines to paste into the scenario's `[instance.values]`.
    pub fn toml(&self) -> String {
        let mut s = format!("# {}\n", self.note);
        if !self.balanced {
            s.push_str(&format!("# NOT AN EQUILIBRIUM: {NO_EQUILIBRIUM}\n"));
        }
        for (name, m) in [("plant", &self.plant), ("controller", &self.controller)] {
            s.push_str(&format!("# {name}:\n"));
            for (k, v) in m {
                s.push_str(&format!("\"{k}\" = {v:.6e}\n"));
            }
        }
        s.push_str("# mean loads at the equilibrium, ship axes (N, N.m):\n");
        for (k, v) in &self.loads {
            s.push_str(&format!("#   {k} = {v:.4e}\n"));
        }
        s
    }
}

/// The `[instance.values]` table of the `[[instance]]` named `name`.
fn instance_values<'a>(
    doc: &'a mut toml_edit::DocumentMut,
    name: &str,
) -> Option<&'a mut toml_edit::Table> {
    doc.get_mut("instance")?
        .as_array_of_tables_mut()?
        .iter_mut()
        .find(|t| t.get("name").and_then(|n| n.as_str()) == Some(name))?
        .get_mut("values")?
        .as_table_mut()
}

/// The prefix of the studies' temporary run folders: named after the
/// process, so that an interrupted study's folders are swept by the next.
const RUN_PREFIX: &str = "dp-studies-run-";

/// A temporary folder for a run (removed when dropped); the folders of
/// studies that were killed before they could remove theirs are swept.
pub fn run_folder() -> Result<tempfile::TempDir, String> {
    static SWEPT: std::sync::Once = std::sync::Once::new();
    SWEPT.call_once(|| fmi2_import::sweep_stale_folders(&[RUN_PREFIX]));
    tempfile::Builder::new()
        .prefix(&format!("{RUN_PREFIX}{}-", std::process::id()))
        .tempdir()
        .map_err(|e| format!("temporary folder: {e}"))
}

/// Why a warm start without a balance is no equilibrium.
const NO_EQUILIBRIUM: &str = "at this heading the propulsors cannot balance the mean loads within their full thrust (quasi-static equilibrium), so these are means of a run that drifts off";

/// The equilibrium of the mean loads, by simulation with the very models
/// of the FMUs: the scenario's weather with the gusts off (the mean wind),
/// the loop settles, then pitch and the controller's integral terms
/// (demand minus feed-forward) are averaged. The waves stay on: their mean
/// drift force is the average of the slowly varying one.
pub fn warm_start(scenario: &Path, o: &WarmStartOptions) -> Result<WarmStart, String> {
    warm_start_with(scenario, o, &[])
}

/// [`warm_start`] with further values (another heading, say) applied to
/// the scenario first.
///
/// Reads better whole: the settle-and-average run is one sequence
/// (models, overrides, settling, averaging, balance) whose steps share the
/// run's state.
pub fn warm_start_with(
    scenario: &Path,
    o: &WarmStartOptions,
    extra: &[(String, ValueSpec)],
) -> Result<WarmStart, String> {
    for (k, x) in [("settle", o.settle), ("average", o.average)] {
        if !(x.is_finite() && x > 0.0) {
            return Err(format!(
                "warm start: {k} = {x} s; expected a positive number of seconds"
            ));
        }
    }
    let mut sc = Scenario::load(scenario)?;
    let p = &o.plant;
    let c = &o.controller;
    let start = sc.system.start;
    sc.system.stop = start + o.settle + o.average;
    sc.statistics_from = None;
    sc.verdict = None;
    sc.plots.clear();
    sc.headlines.clear();
    sc.events.clear();
    let fmus = dp_master::scenario::load_fmus(&sc)?;
    let pi = sc
        .system
        .instances
        .iter()
        .position(|i| &i.name == p)
        .ok_or_else(|| format!("{}: no instance {p:?}", scenario.display()))?;
    let units: Vec<String> = fmus[pi]
        .md
        .variables
        .iter()
        .filter_map(|v| v.name.strip_prefix("init.pd_").map(str::to_string))
        .collect();
    let mut vars: Vec<String> = units.iter().map(|u| format!("{p}.pitch.{u}")).collect();
    for u in &units {
        vars.push(format!("{p}.thrust.{u}"));
        vars.push(format!("{c}.thrust_req.{u}"));
    }
    for q in ["fx", "fy", "mz"] {
        vars.push(format!("{c}.demand.{q}"));
        vars.push(format!("{c}.ff.{q}"));
    }
    for l in LOADS {
        vars.push(format!("{p}.load.{l}"));
    }
    sc.record.variables = Some(vars.clone());
    sc.record.interval = Some(1.0);
    let mut over = extra.to_vec();
    over.extend([
        (format!("{p}.env.wind_gusts"), ValueSpec::Bool(false)),
        // A cold start: whatever warm start the scenario has is not used.
        (format!("{c}.init.integral_x"), ValueSpec::Num(0.0, None)),
        (format!("{c}.init.integral_y"), ValueSpec::Num(0.0, None)),
        (format!("{c}.init.integral_psi"), ValueSpec::Num(0.0, None)),
    ]);
    let settle = |over: &[(String, ValueSpec)]| -> Result<BTreeMap<String, f64>, String> {
        let dir = run_folder()?;
        let r = dp_master::run::run_scenario(&sc, over, dir.path())?;
        if let Some(e) = r.summary.error {
            return Err(format!(
                "{}: the settling run failed: {e}",
                scenario.display()
            ));
        }
        means_after(&dir.path().join("results.csv"), start + o.settle)
    };
    // Pass 1, with the allocation's nominal thrust: what the units lose.
    let mut nominal = over.clone();
    for g in GROUPS {
        nominal.push((format!("{c}.alloc.loss_{g}"), ValueSpec::Num(0.0, None)));
    }
    let m1 = settle(&nominal)?;
    let get = |m: &BTreeMap<String, f64>, name: &str| -> Result<f64, String> {
        m.get(name)
            .copied()
            .ok_or_else(|| format!("{name} was not recorded"))
    };
    let mut controller = BTreeMap::new();
    for g in GROUPS {
        let (mut got, mut asked) = (0.0, 0.0);
        for u in units.iter().filter(|u| u.starts_with(g)) {
            got += get(&m1, &format!("{p}.thrust_abs.{u}"))?;
            asked += get(&m1, &format!("{c}.thrust_req_abs.{u}"))?;
        }
        let loss = if asked > 0.0 {
            (1.0 - got / asked).clamp(0.0, 0.9)
        } else {
            0.0
        };
        controller.insert(format!("alloc.loss_{g}"), loss);
    }
    // Pass 2, with those losses allowed for: pitch and integral terms.
    let mut allowed = over.clone();
    for (k, v) in &controller {
        allowed.push((format!("{c}.{k}"), ValueSpec::Num(*v, None)));
    }
    let m = settle(&allowed)?;
    let mut plant = BTreeMap::new();
    for u in &units {
        plant.insert(format!("init.pd_{u}"), get(&m, &format!("{p}.pitch.{u}"))?);
    }
    for (q, k) in [("fx", "x"), ("fy", "y"), ("mz", "psi")] {
        let d = get(&m, &format!("{c}.demand.{q}"))? - get(&m, &format!("{c}.ff.{q}"))?;
        controller.insert(format!("init.integral_{k}"), d);
    }
    let mut loads = BTreeMap::new();
    for l in LOADS {
        loads.insert(l.to_string(), get(&m, &format!("{p}.load.{l}"))?);
    }
    // Whether there is an equilibrium at all: the quasi-static balance of
    // the same models in the mean wind at the scenario's heading.
    let mut mean = extra.to_vec();
    mean.push((format!("{p}.env.wind_gusts"), ValueSpec::Bool(false)));
    let models = crate::models::from_scenario(scenario, &mean, p, c)?;
    let balanced =
        crate::equilibrium::solve(&models, &models.plant.params, models.plant.params.init[2])
            .balanced;
    Ok(WarmStart {
        plant,
        controller,
        loads,
        balanced,
        note: format!(
            "warm start for {}: means over {} s after {} s of settling in the mean wind (gusts off), waves and current as in the scenario; thrust losses from a first such run with the nominal allocation (1 - mean |delivered| / mean |requested| thrust per group)",
            scenario.display(),
            o.average,
            o.settle
        ),
    })
}

/// Thrust groups, as the units' names begin and the controller's
/// `alloc.loss_<group>` parameters end.
const GROUPS: [&str; 3] = ["prop", "bow", "stern"];

/// The mean loads recorded for [`WarmStart::loads`].
const LOADS: [&str; 12] = [
    "wind_x",
    "wind_y",
    "wind_n",
    "current_x",
    "current_y",
    "current_n",
    "drift_x",
    "drift_y",
    "drift_n",
    "thrust_x",
    "thrust_y",
    "thrust_n",
];

/// Column means of a results CSV over the rows from time `from` on; for
/// the `thrust.` and `thrust_req.` columns also the mean absolute value,
/// under `thrust_abs.` and `thrust_req_abs.`.
/// A run folder's results.csv as columns by name (a value that does not
/// parse reads NaN); None without a readable table.
pub fn results_columns(dir: &Path) -> Option<BTreeMap<String, Vec<f64>>> {
    let text = std::fs::read_to_string(dir.join("results.csv")).ok()?;
    let mut lines = text.lines();
    let head: Vec<String> = lines
        .next()?
        .split(',')
        .map(|h| h.trim_matches('"').to_string())
        .collect();
    let mut cols: Vec<Vec<f64>> = vec![Vec::new(); head.len()];
    for l in lines {
        for (c, x) in cols.iter_mut().zip(l.split(',')) {
            c.push(x.parse().unwrap_or(f64::NAN));
        }
    }
    Some(head.into_iter().zip(cols).collect())
}

fn means_after(csv: &Path, from: f64) -> Result<BTreeMap<String, f64>, String> {
    let f = csv.display();
    let text = std::fs::read_to_string(csv).map_err(|e| format!("{f}: {e}"))?;
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .unwrap_or("")
        .split(',')
        .map(|h| h.trim_matches('"').to_string())
        .collect();
    let mut sum = vec![0.0; header.len()];
    let mut abs = vec![0.0; header.len()];
    let mut n = 0usize;
    for (k, l) in lines.enumerate() {
        let row: Vec<f64> = l
            .split(',')
            .map(|x| x.parse().unwrap_or(f64::NAN))
            .collect();
        if row.len() != header.len() {
            return Err(format!(
                "{f}: row {} has {} fields, the header {}",
                k + 2,
                row.len(),
                header.len()
            ));
        }
        if row[0] >= from {
            for ((s, a), x) in sum.iter_mut().zip(abs.iter_mut()).zip(&row) {
                *s += x;
                *a += x.abs();
            }
            n += 1;
        }
    }
    if n == 0 {
        return Err(format!("{f}: no samples from t = {from} s to average"));
    }
    let mut m = BTreeMap::new();
    for (k, h) in header.iter().enumerate() {
        m.insert(h.clone(), sum[k] / n as f64);
        for (plain, absname) in [
            (".thrust.", ".thrust_abs."),
            (".thrust_req.", ".thrust_req_abs."),
        ] {
            if h.contains(plain) {
                m.insert(h.replacen(plain, absname, 1), abs[k] / n as f64);
            }
        }
    }
    Ok(m)
}
