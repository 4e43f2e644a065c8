//! DNV-ST-0111 Level 3: the time-domain DP capability. For each direction
//! the weather comes from (off the bow) and each case (intact, and each
//! single unit lost from the start in plant and controller), the largest DP
//! capability number of the standard's Table 2-1 whose weather the vessel
//! holds within the acceptance limits in every realisation. The weather of
//! a number: its mean wind with the gust spectrum of the data file's
//! `[level3]`, long-crested waves of its Hs and Tp (the plant's ITTC
//! spectrum with T1 = 1.086 Tp / 1.4049, as Level 2), its current; all
//! from the same direction, the wind's direction variation off.
//!
//! Flow: for each (case, direction) a [`Search`] starts at the Level 2
//! number and steps up while the vessel holds, or down until it does. The
//! numbers the searches ask for are evaluated together, one round at a
//! time: each evaluation that has an equilibrium becomes `seeds` runs, and
//! a round's runs are one campaign (`dp_master::campaign`: parallel child
//! processes, resumable, the same case list a Slurm job array runs);
//! without a quasi-static equilibrium of the mean loads (the studies'
//! `equilibrium` balance with the controller's allocation) an evaluation is
//! "not held" without simulating. Each run starts at that equilibrium
//! (pitch, integral terms), counts from `discard` seconds, and ends early
//! once lost. Spot checks below the number at every 90° flag non-monotone
//! results.

use crate::capability::{Environment, Plot, Standard};
use dp_master::scenario::ValueSpec;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

pub use crate::capability::Level3Data;

/// The search of one (case, direction): the numbers evaluated so far.
#[derive(Clone, Debug, PartialEq)]
pub struct Search {
    /// The first number evaluated (the Level 2 number).
    pub start: u32,
    /// The largest number of the table.
    pub max: u32,
    /// Whether to spot-check the two numbers below the result.
    pub spot: bool,
    /// Evaluated numbers: held or not.
    pub results: BTreeMap<u32, bool>,
}

impl Search {
    /// A search from `start` (clamped to 1..=max: number 0, no weather, is
    /// held by definition).
    pub fn new(start: u32, max: u32, spot: bool) -> Search {
        Search {
            start: start.clamp(1, max.max(1)),
            max,
            spot,
            results: BTreeMap::new(),
        }
    }

    /// The next number of the walk (up from a held start while held, down
    /// from a failed one until held), None when it has ended.
    fn walk_next(&self) -> Option<u32> {
        let s = self.start;
        match self.results.get(&s) {
            None => Some(s),
            Some(true) => {
                let mut n = s;
                while n < self.max {
                    match self.results.get(&(n + 1)) {
                        None => return Some(n + 1),
                        Some(true) => n += 1,
                        Some(false) => return None,
                    }
                }
                None
            }
            Some(false) => {
                let mut n = s;
                while n > 1 {
                    match self.results.get(&(n - 1)) {
                        None => return Some(n - 1),
                        Some(false) => n -= 1,
                        Some(true) => return None,
                    }
                }
                None
            }
        }
    }

    /// The capability number once the walk has ended: the largest number
    /// held with every number between it and the start held as well.
    pub fn number(&self) -> Option<u32> {
        if self.walk_next().is_some() {
            return None;
        }
        let s = self.start;
        if self.results.get(&s) == Some(&true) {
            let mut n = s;
            while self.results.get(&(n + 1)) == Some(&true) {
                n += 1;
            }
            Some(n)
        } else {
            let mut n = s;
            while n > 0 && self.results.get(&n) == Some(&false) {
                n -= 1;
            }
            Some(n)
        }
    }

    /// The next number to evaluate: the walk's, then (with `spot`) the two
    /// below the result; None when done.
    pub fn next(&self) -> Option<u32> {
        if let Some(n) = self.walk_next() {
            return Some(n);
        }
        if !self.spot {
            return None;
        }
        let n = self.number()?;
        (n.saturating_sub(2).max(1)..n).find(|k| !self.results.contains_key(k))
    }

    /// Record an evaluation.
    pub fn record(&mut self, n: u32, held: bool) {
        self.results.insert(n, held);
    }

    /// A number below the result that was not held: the results are not
    /// monotone in the weather there.
    pub fn non_monotone(&self) -> bool {
        match self.number() {
            Some(n) => self.results.range(..n).any(|(_, held)| !held),
            None => false,
        }
    }
}

/// What a Level 3 study runs.
#[derive(Clone, Debug)]
pub struct Options {
    /// The base scenario (`scenarios/level3.toml`).
    pub scenario: PathBuf,
    /// The controller FMU, in place of the scenario's.
    pub controller: Option<PathBuf>,
    /// Output folder.
    pub out: PathBuf,
    /// Directions the weather comes from, deg off the bow.
    pub directions: Vec<f64>,
    /// The failure cases: None intact, Some(unit).
    pub cases: Vec<Option<String>>,
    /// Realisations per evaluation (default: the data file's).
    pub seeds: Option<u64>,
    /// Length of a realisation after the start-up, h (default: the data file's).
    pub hours: Option<f64>,
    /// Largest radial excursion, m (default: the data file's).
    pub max_position: Option<f64>,
    /// Largest heading deviation, deg (default: the data file's).
    pub max_heading: Option<f64>,
    /// Parallel runs.
    pub jobs: usize,
    /// Show progress.
    pub progress: bool,
    /// The dp-master binary that runs the cases.
    pub master: PathBuf,
    /// Plan each round's campaign and stop there unless its runs are all
    /// complete (a cluster runs them as a job array; the same command run
    /// again goes on to the next round): the error then starts with
    /// [`PENDING`].
    pub plan_only: bool,
}

/// How a `plan_only` study reports a round waiting for its runs.
pub const PENDING: &str = "level 3: round planned, its runs are not all done";

/// The limits and run lengths in force, and where they come from.
#[derive(Clone, Debug)]
pub struct Limits {
    /// m.
    pub max_position: f64,
    /// deg.
    pub max_heading: f64,
    /// h.
    pub hours: f64,
    /// Realisations.
    pub seeds: u64,
    /// The data file's values, for what was not overridden.
    pub data: Level3Data,
}

impl Limits {
    pub(crate) fn of(o: &Options, data: &Level3Data) -> Result<Limits, String> {
        let l = Limits {
            max_position: o.max_position.unwrap_or(data.max_position),
            max_heading: o.max_heading.unwrap_or(data.max_heading),
            hours: o.hours.unwrap_or(data.hours),
            seeds: o.seeds.unwrap_or(data.seeds),
            data: data.clone(),
        };
        for (what, x) in [
            ("--max-position", l.max_position),
            ("--max-heading", l.max_heading),
            ("--hours", l.hours),
        ] {
            if !(x.is_finite() && x > 0.0) {
                return Err(format!("level 3: {what} {x}; expected a positive number"));
            }
        }
        if l.seeds == 0 {
            return Err("level 3: --seeds 0; expected at least one realisation".into());
        }
        Ok(l)
    }

    /// How each value is qualified in the outputs.
    pub fn status(&self, overridden: bool) -> &'static str {
        if overridden {
            "set for this study"
        } else if self.data.verified {
            "verified"
        } else {
            "unverified"
        }
    }
}

/// One evaluation's runs, once done.
#[derive(Clone, Debug, Default)]
pub struct Evaluation {
    /// Held in every realisation.
    pub held: bool,
    /// Without a quasi-static equilibrium (not simulated).
    pub no_equilibrium: bool,
    /// Per seed: largest radial error (m; NaN when lost early), largest
    /// heading error (deg), verdict, saturation shares (props, bow,
    /// stern), mean power (kW), 20-minute block maxima of the radial
    /// error, the case folder.
    pub runs: Vec<Run>,
}

/// One realisation's figures.
#[derive(Clone, Debug, Default)]
pub struct Run {
    /// Plant seed.
    pub seed: u64,
    /// "pass", "fail", "lost", ...
    pub verdict: String,
    /// m.
    pub largest_position: f64,
    /// deg.
    pub largest_heading: f64,
    /// props, bow, stern.
    pub saturation: [f64; 3],
    /// kW.
    pub power: f64,
    /// 20-minute block maxima of the radial error (complete blocks).
    pub blocks: Vec<f64>,
    /// Folder, relative to the study's output.
    pub folder: String,
}

impl Run {
    /// A realisation's figures from its summary and folder (`out`: the
    /// study's folder, which the recorded path is relative to).
    fn of(
        sm: &dp_master::run::Summary,
        seed: u64,
        folder: &Path,
        out: &Path,
        discard: f64,
    ) -> Result<Run, String> {
        let h = |key: &str| sm.headline.get(key).copied().unwrap_or(f64::NAN);
        Ok(Run {
            seed,
            verdict: sm
                .verdict
                .as_ref()
                .map_or("no verdict".to_string(), |v| v.result.clone()),
            largest_position: h("largest radial error [m]"),
            largest_heading: h("largest heading error [deg]"),
            saturation: [
                h("share of time propellers saturated"),
                h("share of time bow group saturated"),
                h("share of time stern group saturated"),
            ],
            power: h("mean power [kW]"),
            blocks: blocks(folder, discard)?,
            folder: folder
                .strip_prefix(out)
                .unwrap_or(folder)
                .display()
                .to_string(),
        })
    }
}

/// The weather of a number from `dir_deg` off the bow (ship heading north,
/// so the weather travels towards dir + 180°), and the case's failures, as
/// run values.
pub fn weather(env: &Environment, st: &Standard, dir_deg: f64) -> RunValues {
    let to = (dir_deg + 180.0).rem_euclid(360.0);
    let t1 = if env.tp > 0.0 {
        1.086 * env.tp / st.tz_from_tp()
    } else {
        12.0
    };
    let deg = |x: f64| toml::Value::String(format!("{x} deg"));
    vec![
        ("plant.env.wind_speed".into(), toml::Value::Float(env.wind)),
        ("plant.env.wind_dir".into(), deg(to)),
        ("plant.env.hs".into(), toml::Value::Float(env.hs)),
        ("plant.env.t_mean".into(), toml::Value::Float(t1)),
        ("plant.env.wave_dir".into(), deg(to)),
        (
            "plant.env.current_speed".into(),
            toml::Value::Float(env.current),
        ),
        ("plant.env.current_dir".into(), deg(to)),
    ]
}

/// The values of a run as a campaign's `[[case]]` holds them (and as the
/// scenario's overrides read them, `ValueSpec::from_toml`).
pub type RunValues = Vec<(String, toml::Value)>;

/// The scenario's overrides of a run's values.
fn overrides(values: &[(String, toml::Value)]) -> Result<Vec<(String, ValueSpec)>, String> {
    values
        .iter()
        .map(|(k, v)| {
            Ok((
                k.clone(),
                ValueSpec::from_toml(v).map_err(|e| format!("{k}: {e}"))?,
            ))
        })
        .collect()
}

/// The start of a run at the quasi-static equilibrium of its mean loads:
/// pitch per unit and the controller's integral terms (demand less the
/// wind feed-forward), or None without an equilibrium.
pub fn equilibrium_start(
    scenario: &Path,
    values: &[(String, toml::Value)],
) -> Result<Option<RunValues>, String> {
    let mut over = overrides(values)?;
    over.push(("plant.env.wind_gusts".into(), ValueSpec::Bool(false)));
    let m = crate::models::from_scenario(scenario, &over, "plant", "controller")?;
    let p = &m.plant.params;
    let psi = p.init[2];
    let e = crate::equilibrium::solve(&m, p, psi);
    if !e.balanced {
        return Ok(None);
    }
    let ff = m.controller.feed_forward(p.wind_speed, p.wind_dir - psi);
    let mut out = Vec::new();
    for (i, u) in m.plant.vessel.propulsor.iter().enumerate() {
        out.push((
            format!("plant.init.pd_{}", u.name),
            toml::Value::Float(e.pitch[i]),
        ));
    }
    for (q, k) in ["x", "y", "psi"].iter().enumerate() {
        out.push((
            format!("controller.init.integral_{k}"),
            toml::Value::Float(e.demand[q] - ff[q]),
        ));
    }
    Ok(Some(out))
}

/// The campaign of one round: its runs (each the values of a case) into
/// `dir`, run by `o.master`; returns each run's summary.
pub(crate) fn run_round(
    o: &Options,
    scenario: &Path,
    dir: &Path,
    runs: &[RunValues],
) -> Result<(Vec<dp_master::run::Summary>, usize), String> {
    use std::fmt::Write as _;
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut t = format!(
        "# A round of the Level 3 study (dp-studies capability --level 3): one case per run.\nscenario = {:?}\noutput = \".\"\nmax_cases = {}\n",
        scenario.display().to_string(),
        runs.len().max(1)
    );
    for r in runs {
        t.push_str("\n[[case]]\n");
        for (k, v) in r {
            let _ = writeln!(t, "{k:?} = {v}");
        }
    }
    let file = dir.join("campaign.toml");
    dp_master::campaign::write_whole(&file, &t).map_err(|e| format!("{}: {e}", file.display()))?;
    let c = dp_master::campaign::Campaign::load(&file, None).map_err(|e| e.to_string())?;
    if o.plan_only && !c.cases.iter().all(|k| c.complete(k)) {
        c.plan()?;
        return Err(format!(
            "{PENDING}: {} cases in {} (run them, e.g. as a job array `dp-master campaign run {} --index $SLURM_ARRAY_TASK_ID` with --array=0-{}, then this command again)",
            c.cases.len(),
            file.display(),
            file.display(),
            c.cases.len() - 1
        ));
    }
    let (_, skipped, failures) = c.run_all(&o.master, o.jobs, o.progress, false)?;
    if !failures.is_empty() {
        return Err(format!(
            "{}: {} runs failed:\n{}",
            file.display(),
            failures.len(),
            failures.join("\n")
        ));
    }
    // Each case's summary as the campaign reads it (checked to be this
    // case's, not another's).
    let summaries = c
        .cases
        .iter()
        .map(|case| match c.state(case) {
            dp_master::campaign::CaseState::Done(s) => Ok(*s),
            _ => Err(format!(
                "{}: no summary of this case",
                c.case_dir(case).display()
            )),
        })
        .collect::<Result<Vec<_>, String>>()?;
    Ok((summaries, skipped))
}

/// The 20-minute block maxima of a run's radial error from its table (the
/// complete blocks after `from`), kept in `blocks.json` beside it; the
/// table is then removed (a full study would keep hundreds of MB). A
/// folder already reduced returns its kept blocks.
fn blocks(dir: &Path, from: f64) -> Result<Vec<f64>, String> {
    let kept = dir.join("blocks.json");
    if let Ok(t) = std::fs::read_to_string(&kept) {
        return serde_json::from_str(&t).map_err(|e| format!("{}: {e}", kept.display()));
    }
    let table = dir.join("results.csv");
    let mut r = csv::Reader::from_path(&table).map_err(|e| format!("{}: {e}", table.display()))?;
    let head = r
        .headers()
        .map_err(|e| format!("{}: {e}", table.display()))?
        .clone();
    let col = head
        .iter()
        .position(|h| h == "plant.ship.radial_error")
        .ok_or_else(|| format!("{}: no column plant.ship.radial_error", table.display()))?;
    const BLOCK: f64 = 1200.0;
    let mut out: Vec<f64> = Vec::new();
    let (mut cur, mut k_cur) = (f64::NEG_INFINITY, None::<u64>);
    let mut last_t = from;
    for rec in r.records() {
        let rec = rec.map_err(|e| format!("{}: {e}", table.display()))?;
        let t: f64 = rec[0]
            .parse()
            .map_err(|_| format!("{}: bad time", table.display()))?;
        let x: f64 = rec[col].parse().unwrap_or(f64::NAN);
        if t < from {
            continue;
        }
        let k = ((t - from) / BLOCK).floor() as u64;
        if k_cur != Some(k) {
            if k_cur.is_some() {
                out.push(cur);
            }
            cur = f64::NEG_INFINITY;
            k_cur = Some(k);
        }
        cur = cur.max(x);
        last_t = t;
    }
    // The last block only when complete.
    if let Some(k) = k_cur {
        if last_t >= from + (k + 1) as f64 * BLOCK - 1e-6 {
            out.push(cur);
        }
    }
    dp_master::campaign::write_whole(&kept, &serde_json::to_string(&out).unwrap())
        .map_err(|e| format!("{}: {e}", kept.display()))?;
    std::fs::remove_file(&table).map_err(|e| format!("{}: {e}", table.display()))?;
    Ok(out)
}

/// The scenario of the study: the base scenario with absolute FMU paths
/// (the controller's replaced when given) and the limits and length in
/// force, written into the output folder (so the campaigns' fingerprints
/// cover it).
/// For a Level 3-site study (`site`): the scenario's own weather, depth
/// and criterion are kept but for the length, the start-up time and the
/// early end when lost; nothing is recorded (1-s sampling), no plot.
pub(crate) fn study_scenario(o: &Options, l: &Limits, site: bool) -> Result<PathBuf, String> {
    let f = o.scenario.display();
    let text = std::fs::read_to_string(&o.scenario).map_err(|e| format!("{f}: {e}"))?;
    let mut doc: toml_edit::DocumentMut = text.parse().map_err(|e| format!("{f}: {e}"))?;
    let base = o.scenario.parent().unwrap_or(Path::new("."));
    if let Some(insts) = doc
        .get_mut("instance")
        .and_then(|i| i.as_array_of_tables_mut())
    {
        for inst in insts.iter_mut() {
            let name = inst
                .get("name")
                .and_then(|n| n.as_str())
                .unwrap_or("")
                .to_string();
            let fmu = inst
                .get("fmu")
                .and_then(|n| n.as_str())
                .unwrap_or("")
                .to_string();
            let path = match (&o.controller, name.as_str()) {
                (Some(c), "controller") => std::path::absolute(c),
                _ => std::path::absolute(base.join(&fmu)),
            }
            .map_err(|e| format!("{f}: {e}"))?;
            inst["fmu"] = toml_edit::value(path.display().to_string());
        }
    }
    doc["stop"] = toml_edit::value(l.data.discard + l.hours * 3600.0);
    doc["statistics_from"] = toml_edit::value(l.data.discard);
    if let Some(limits) = doc
        .get_mut("verdict")
        .and_then(|v| v.get_mut("limit"))
        .and_then(|v| v.as_array_of_tables_mut())
    {
        for lim in limits.iter_mut() {
            match lim.get("name").and_then(|n| n.as_str()) {
                Some("position") => {
                    lim["max"] = toml_edit::value(format!("{} m", l.max_position));
                    lim["lost"] = toml_edit::value(format!("{} m", l.data.lost));
                }
                Some("heading") => lim["max"] = toml_edit::value(format!("{} deg", l.max_heading)),
                _ => {}
            }
        }
    }
    let plant = doc
        .get_mut("instance")
        .and_then(|i| i.as_array_of_tables_mut())
        .and_then(|a| {
            a.iter_mut()
                .find(|t| t.get("name").and_then(|n| n.as_str()) == Some("plant"))
        })
        .ok_or_else(|| format!("{f}: no instance \"plant\""))?;
    let values = plant
        .entry("values")
        .or_insert(toml_edit::table())
        .as_table_mut()
        .ok_or_else(|| format!("{f}: plant values are not a table"))?;
    if !site {
        values["env.gust_spectrum"] = toml_edit::value(l.data.gust_spectrum.clone());
        values["site.water_depth"] = toml_edit::value(l.data.water_depth);
    }
    std::fs::create_dir_all(&o.out).map_err(|e| format!("{}: {e}", o.out.display()))?;
    let write = |name: &str, d: &toml_edit::DocumentMut| -> Result<PathBuf, String> {
        let p = std::path::absolute(o.out.join(name)).map_err(|e| e.to_string())?;
        dp_master::campaign::write_whole(&p, &d.to_string())
            .map_err(|e| format!("{}: {e}", p.display()))?;
        Ok(p)
    };
    if site {
        doc["verdict"]["stop_when_lost"] = toml_edit::value(true);
        // Sampled every second (the verdict's and headlines' sampling),
        // nothing recorded: the site study reads only the verdicts.
        let mut rec = toml_edit::Table::new();
        rec["interval"] = toml_edit::value(1.0);
        rec["variables"] = toml_edit::value(toml_edit::Array::new());
        doc["record"] = toml_edit::Item::Table(rec);
        doc.remove("plot");
        return write("scenario.toml", &doc);
    }
    // The footprints' copy records the positions and keeps the plot; the
    // search's draws nothing.
    let mut foot = doc.clone();
    let mut rec = toml_edit::Array::new();
    for v in [
        "plant.ship.radial_error",
        "plant.ship.north",
        "plant.ship.east",
        "plant.ship.north_lf",
        "plant.ship.east_lf",
    ] {
        rec.push(v);
    }
    foot["record"]["variables"] = toml_edit::value(rec);
    foot["verdict"]["stop_when_lost"] = toml_edit::value(false);
    write("footprint.toml", &foot)?;
    doc.remove("plot");
    write("scenario.toml", &doc)
}

/// The study's result.
pub struct Level3 {
    /// The limits in force.
    pub limits: Limits,
    /// The capability per direction and case, as Levels 1 and 2 give it.
    pub plot: Plot,
    /// Per (case index, direction index): the search with its evaluations.
    pub searches: Vec<Vec<Search>>,
    /// Per (case, direction, number): the evaluation.
    pub evaluations: BTreeMap<(usize, usize, u32), Evaluation>,
    /// Runs simulated, early stops, simulated hours, rounds.
    pub runs: usize,
    /// Runs that ended early, lost.
    pub early: usize,
    /// Simulated time, h.
    pub simulated_hours: f64,
    /// Rounds of campaigns.
    pub rounds: usize,
    /// Runs found complete in their folders (a resumed study), not run again.
    pub reused: usize,
}

/// An evaluation a search asks for, with the values of its runs (weather,
/// failure, equilibrium start).
struct Asked {
    case: usize,
    dir: usize,
    number: u32,
    values: RunValues,
}

/// The evaluations the searches ask for next. Each one's equilibrium start
/// is computed (in parallel, `o.jobs` threads); one without an
/// equilibrium is recorded as not held at once and its search asked again,
/// until every open search waits for runs.
fn ask(
    o: &Options,
    st: &Standard,
    scenario: &Path,
    searches: &mut [Vec<Search>],
    evaluations: &mut BTreeMap<(usize, usize, u32), Evaluation>,
) -> Result<Vec<Asked>, String> {
    let mut asked: Vec<Asked> = Vec::new();
    loop {
        let mut todo = Vec::new();
        for (c, row) in searches.iter().enumerate() {
            for (k, s) in row.iter().enumerate() {
                let Some(n) = s.next() else { continue };
                if asked.iter().any(|a| a.case == c && a.dir == k) {
                    continue;
                }
                let mut values = weather(&st.environment[n as usize], st, o.directions[k]);
                if let Some(u) = &o.cases[c] {
                    for inst in ["plant", "controller"] {
                        values.push((format!("{inst}.avail.{u}"), toml::Value::Boolean(false)));
                    }
                }
                todo.push(Asked {
                    case: c,
                    dir: k,
                    number: n,
                    values,
                });
            }
        }
        if todo.is_empty() {
            return Ok(asked);
        }
        let done = crate::parallel_map(todo, o.jobs, |a| {
            let r = equilibrium_start(scenario, &a.values);
            (a, r)
        });
        for (mut a, r) in done {
            match r? {
                None => {
                    searches[a.case][a.dir].record(a.number, false);
                    evaluations.insert(
                        (a.case, a.dir, a.number),
                        Evaluation {
                            held: false,
                            no_equilibrium: true,
                            runs: vec![],
                        },
                    );
                }
                Some(init) => {
                    a.values.extend(init);
                    asked.push(a);
                }
            }
        }
    }
}

/// Run the study: the searches of every (case, direction) from the Level 2
/// numbers `start` (per case index, per direction), round by round.
pub fn run(o: &Options, st: &Standard, start: &[Vec<u32>]) -> Result<Level3, String> {
    let limits = Limits::of(o, &st.level3)?;
    let scenario = study_scenario(o, &limits, false)?;
    let max = (st.environment.len() - 1) as u32;
    let mut searches: Vec<Vec<Search>> = (0..o.cases.len())
        .map(|c| {
            o.directions
                .iter()
                .enumerate()
                .map(|(k, d)| {
                    let spot = (d.rem_euclid(90.0)).abs() < 1e-9;
                    Search::new(start[c][k], max, spot)
                })
                .collect()
        })
        .collect();
    let mut evaluations = BTreeMap::new();
    let (mut runs, mut early, mut hours, mut rounds, mut reused) =
        (0usize, 0usize, 0.0f64, 0usize, 0usize);
    loop {
        // What the searches ask for; evaluations without an equilibrium
        // are decided here, without runs.
        let asked = ask(o, st, &scenario, &mut searches, &mut evaluations)?;
        if asked.is_empty() {
            break;
        }
        rounds += 1;
        let mut cases = Vec::new();
        for Asked { values, .. } in &asked {
            for seed in 1..=limits.seeds {
                let mut v = values.clone();
                v.push(("plant.seed".into(), toml::Value::Integer(seed as i64)));
                cases.push(v);
            }
        }
        eprintln!(
            "level 3: round {rounds}: {} evaluations ({} searches still open), {} runs of {} h",
            asked.len(),
            searches
                .iter()
                .flatten()
                .filter(|s| s.next().is_some())
                .count(),
            cases.len(),
            limits.hours
        );
        let dir = o.out.join(format!("round-{rounds:02}"));
        let (summaries, skipped) = run_round(o, &scenario, &dir, &cases)?;
        reused += skipped;
        for (
            a,
            Asked {
                case: c,
                dir: k,
                number: n,
                ..
            },
        ) in asked.iter().enumerate()
        {
            let mut e = Evaluation {
                held: true,
                ..Default::default()
            };
            for s in 0..limits.seeds as usize {
                let idx = a * limits.seeds as usize + s;
                let sm = &summaries[idx];
                let folder = dir.join("cases").join(format!("case-{idx:04}"));
                runs += 1;
                hours += sm.last_time / 3600.0;
                early += usize::from(sm.ended.is_some());
                let run = Run::of(sm, s as u64 + 1, &folder, &o.out, limits.data.discard)?;
                e.held &= run.verdict == "pass";
                e.runs.push(run);
            }
            searches[*c][*k].record(*n, e.held);
            evaluations.insert((*c, *k, *n), e);
        }
    }
    let number = |c: usize| -> Vec<u32> {
        searches[c]
            .iter()
            .map(|s| s.number().unwrap_or(0))
            .collect()
    };
    let intact = o.cases.iter().position(|c| c.is_none());
    let plot = Plot {
        dirs: o.directions.clone(),
        intact: intact.map(number).unwrap_or_default(),
        failures: o
            .cases
            .iter()
            .enumerate()
            .filter_map(|(c, u)| u.as_ref().map(|u| (u.clone(), number(c))))
            .collect(),
    };
    Ok(Level3 {
        limits,
        plot,
        searches,
        evaluations,
        runs,
        early,
        simulated_hours: hours,
        rounds,
        reused,
    })
}

/// The extreme-value figures of an evaluation: the 3-hour maximum's P50
/// and P90 from a Gumbel fit of its 20-minute block maxima over the seeds,
/// raised to the realisation's length, and the probability that a
/// realisation exceeds `limit` with its 95 % interval (Wilson's interval of
/// the share of blocks over the limit, raised the same way).
pub fn extremes(e: &Evaluation, limit: f64, hours: f64) -> Option<(f64, f64, f64, (f64, f64))> {
    let b: Vec<f64> = e
        .runs
        .iter()
        .flat_map(|r| r.blocks.iter().copied())
        .collect();
    if b.len() < 3 || b.iter().any(|x| !x.is_finite()) {
        return None;
    }
    let m = hours * 3.0;
    let g = crate::stats::Gumbel::fit(&b)?.of_blocks(m);
    let over = b.iter().filter(|x| **x > limit).count() as u64;
    let (lo, hi) = crate::stats::wilson(over, b.len() as u64);
    let raise = |p: f64| 1.0 - (1.0 - p).powf(m);
    Some((
        g.quantile(0.5),
        g.quantile(0.9),
        g.exceedance(limit),
        (raise(lo), raise(hi)),
    ))
}

/// The case names as the outputs print them.
pub fn case_name(c: &Option<String>) -> String {
    c.clone().unwrap_or_else(|| "intact".into())
}

/// A level's number at direction `d` for `case` (None: intact), 0 where
/// the plot has no such direction.
fn level_at(p: &Plot, d: f64, case: &Option<String>) -> u32 {
    let k = p.dirs.iter().position(|x| (x - d).abs() < 1e-9);
    match (k, case) {
        (None, _) => 0,
        (Some(k), None) => p.intact[k],
        (Some(k), Some(u)) => p.failures.iter().find(|f| &f.0 == u).map_or(0, |f| f.1[k]),
    }
}

/// A Level 1 or 2 plot at the study's directions and cases.
fn at_study(p: &Plot, o: &Options) -> Plot {
    let dirs = &o.directions;
    Plot {
        dirs: dirs.clone(),
        intact: dirs.iter().map(|d| level_at(p, *d, &None)).collect(),
        failures: o
            .cases
            .iter()
            .flatten()
            .map(|u| {
                (
                    u.clone(),
                    dirs.iter()
                        .map(|d| level_at(p, *d, &Some(u.clone())))
                        .collect(),
                )
            })
            .collect(),
    }
}

/// The polars of Levels 1–3, intact and worst single failure.
fn polars(o: &Options, s1: &Plot, s2: &Plot, r: &Level3) -> Result<(), String> {
    let dirs = &o.directions;
    let worst = |p: &Plot| -> Vec<u32> { p.worst().iter().map(|w| w.0).collect() };
    let trace = |label: &str, v: &[u32]| dp_plot::Trace {
        label: label.into(),
        points: dirs.iter().zip(v).map(|(d, n)| (*d, *n as f64)).collect(),
    };
    let polar = |file: &str, title: &str, v: [Vec<u32>; 3]| {
        dp_plot::polar(
            &o.out.join(file),
            &dp_plot::Polar {
                title: title.into(),
                traces: vec![
                    trace("Level 1", &v[0]),
                    trace("Level 2", &v[1]),
                    trace("Level 3", &v[2]),
                ],
                unit: "DP capability number, Beaufort".into(),
                closed: dirs.len() > 2,
                mark: None,
                r_max: Some(11.0),
            },
        )
    };
    if !r.plot.intact.is_empty() {
        polar(
            "level3-intact.svg",
            "DP capability, intact: Levels 1, 2 and 3 (weather from off the bow)",
            [s1.intact.clone(), s2.intact.clone(), r.plot.intact.clone()],
        )?;
    }
    if !r.plot.failures.is_empty() {
        polar(
            "level3-worst-failure.svg",
            "DP capability, worst single failure: Levels 1, 2 and 3",
            [worst(s1), worst(s2), worst(&r.plot)],
        )?;
    }
    Ok(())
}

/// The Markdown's head: what the study is, the limits and their status,
/// the summary numbers of the three levels, the polars.
fn head_md(o: &Options, st: &Standard, s1: &Plot, s2: &Plot, r: &Level3) -> String {
    use std::fmt::Write as _;
    let l = &r.limits;
    let dirs = &o.directions;
    let mut md = String::new();
    let _ = writeln!(md, "# DP capability Level 3 (DNV-ST-0111, time domain)\n");
    let status = |over: bool| l.status(over);
    let _ = writeln!(
        md,
        "For each direction the weather comes from (off the bow) and each case (intact; each single unit lost from the start in plant and controller), the largest DP capability number of the standard's Table 2-1 whose weather — mean wind with the {} gust spectrum, long-crested waves (Hs, Tp), current, all from that direction — the vessel holds in every one of {} realisations of {} h (after {} s of start-up, excluded) within the acceptance limits. Each run starts at the quasi-static equilibrium of its mean loads (the studies' balance with the controller's allocation); an evaluation without one is not held, not simulated. The search starts at the Level 2 number and steps up or down; at every 90° the two numbers below the result are run as a check of monotonicity.\n",
        l.data.gust_spectrum, l.seeds, l.hours, l.data.discard
    );
    let _ = writeln!(
        md,
        "Limits and lengths (`studies/data/dnv-st-0111.toml` [level3]; source: {}):\n",
        l.data.source
    );
    let _ = writeln!(md, "| value | used | status |\n|---|---|---|");
    for (what, used, set) in [
        (
            "largest radial excursion of the CoG",
            format!("{} m", l.max_position),
            o.max_position.is_some(),
        ),
        (
            "largest heading deviation",
            format!("{}°", l.max_heading),
            o.max_heading.is_some(),
        ),
        (
            "realisations per case",
            l.seeds.to_string(),
            o.seeds.is_some(),
        ),
        (
            "length of a realisation",
            format!("{} h", l.hours),
            o.hours.is_some(),
        ),
    ] {
        let _ = writeln!(md, "| {what} | {used} | {} |", status(set));
    }
    let _ = writeln!(
        md,
        "| lost (the run ends there) | {} m | the project's bound |",
        l.data.lost
    );
    let _ = writeln!(
        md,
        "| controller FMU | `{}` | |",
        o.controller
            .as_ref()
            .map_or("the base scenario's".to_string(), |c| c
                .display()
                .to_string())
    );
    let nums = |p: &Plot| p.numbers();
    let (n1, n2, n3) = (nums(s1), nums(s2), nums(&r.plot));
    let _ = writeln!(md, "\n| | A (±30° of the bow, intact) | B (all directions, intact) | C (±30°, worst single failure) | D (all, worst single failure) |\n|---|---|---|---|---|");
    for (name, n) in [
        ("DP capability-L1", n1),
        ("DP capability-L2", n2),
        ("DP capability-L3", n3),
    ] {
        let _ = writeln!(md, "| {name} | {} | {} | {} | {} |", n[0], n[1], n[2], n[3]);
    }
    let _ = writeln!(
        md,
        "\n(Over the directions of this study: {}. Level 2 carries the standard's dynamic allowance × {}, Level 3 none: its dynamics are simulated.)\n",
        dirs.iter().map(|d| format!("{d:.0}°")).collect::<Vec<_>>().join(", "),
        st.dynamic_factor
    );
    if !r.plot.intact.is_empty() {
        let _ = writeln!(md, "![intact](level3-intact.svg)");
    }
    if !r.plot.failures.is_empty() {
        let _ = writeln!(md, "![worst single failure](level3-worst-failure.svg)");
    }
    md
}

/// The intact case at its number at one direction, for the table: the
/// CSV figures (limiting seed, largest excursions, saturation, power,
/// P50, P90, P(exceed)), the interval, the first run's folder, the
/// Markdown cells (largest R and ψ, P50/P90, P(exceed), runs).
struct IntactAt {
    fig: Vec<String>,
    interval: (String, String),
    folder: String,
    cells: [String; 5],
    non_mono: bool,
}

fn intact_at(r: &Level3, intact: Option<usize>, k: usize) -> IntactAt {
    let l = &r.limits;
    let num = |x: f64| {
        if x.is_finite() {
            format!("{x}")
        } else {
            String::new()
        }
    };
    let mut out = IntactAt {
        fig: vec![String::new(); 10],
        interval: (String::new(), String::new()),
        folder: String::new(),
        cells: std::array::from_fn(|_| "—".to_string()),
        non_mono: false,
    };
    let Some(c) = intact else {
        return out;
    };
    let s = &r.searches[c][k];
    out.non_mono = s.non_monotone();
    let n = s.number().unwrap_or(0);
    out.fig[0] = r
        .evaluations
        .get(&(c, k, n + 1))
        .and_then(|e| e.runs.iter().find(|x| x.verdict != "pass"))
        .map(|x| x.seed.to_string())
        .unwrap_or_default();
    let Some(e) = r.evaluations.get(&(c, k, n)) else {
        if n == 0 {
            out.cells[4] = "none held".into();
        }
        return out;
    };
    let maxf = |f: &dyn Fn(&Run) -> f64| e.runs.iter().map(f).fold(f64::NEG_INFINITY, f64::max);
    let meanf =
        |f: &dyn Fn(&Run) -> f64| e.runs.iter().map(f).sum::<f64>() / e.runs.len().max(1) as f64;
    let lp = maxf(&|x| x.largest_position);
    let lh = maxf(&|x| x.largest_heading);
    out.fig[1] = num(lp);
    out.fig[2] = num(lh);
    out.fig[3] = num(meanf(&|x| x.saturation[0]));
    out.fig[4] = num(meanf(&|x| x.saturation[1]));
    out.fig[5] = num(meanf(&|x| x.saturation[2]));
    out.fig[6] = num(meanf(&|x| x.power));
    out.cells[0] = format!("{lp:.2}");
    out.cells[1] = format!("{lh:.2}");
    if let Some((p50, p90, pe, (lo, hi))) = extremes(e, l.max_position, l.hours) {
        out.fig[7] = num(p50);
        out.fig[8] = num(p90);
        out.fig[9] = num(pe);
        out.interval = (num(lo), num(hi));
        out.cells[2] = format!("{p50:.2} / {p90:.2}");
        out.cells[3] = format!(
            "{:.0} % ({:.0}–{:.0} %)",
            100.0 * pe,
            100.0 * lo,
            100.0 * hi
        );
    }
    out.folder = e.runs.first().map(|x| x.folder.clone()).unwrap_or_default();
    out.cells[4] = e
        .runs
        .iter()
        .map(|x| format!("[{}]({}/summary.json)", x.seed, x.folder))
        .collect::<Vec<_>>()
        .join(" ");
    out
}

/// The per-direction table (Markdown rows into `md`, CSV into `csv`):
/// each case's number, the Level 1 and 2 numbers, and the intact case at
/// its number (largest excursions, saturation, power, extremes, the
/// limiting seed, its runs). Returns the non-monotone flags.
fn direction_table(
    o: &Options,
    l1: &Plot,
    l2: &Plot,
    r: &Level3,
    md: &mut String,
    csv: &mut dp_master::table::Table,
) -> Vec<String> {
    use std::fmt::Write as _;
    let dirs = &o.directions;
    let at = level_at;
    let intact = o.cases.iter().position(|c| c.is_none());
    let w3 = r.plot.worst();
    let _ = writeln!(
        *md,
        "\nPer direction (intact at its number: the largest excursion and heading deviation over the seeds, saturation and power their means; P50/P90 of the 3-hour maximum from a Gumbel fit of the 20-minute block maxima over the seeds; P(exceed): the probability that a realisation exceeds the position limit, with its 95 % interval; the limiting seed is the first not held at the next number):\n"
    );
    let mut hdr = "| from [°] |".to_string();
    for c in &o.cases {
        let _ = write!(hdr, " {} |", case_name(c));
    }
    let _ = writeln!(
        md,
        "{hdr} L1 | L2 | largest R [m] | largest ψ [°] | P50 / P90 [m] | P(exceed) | runs |"
    );
    let _ = writeln!(md, "|{}", "---|".repeat(o.cases.len() + 8));
    let mut flags = Vec::new();
    for (k, d) in dirs.iter().enumerate() {
        let mut row: Vec<String> = vec![format!("{d}")];
        let mut line = format!("| {d:.0} |");
        for (c, _) in o.cases.iter().enumerate() {
            let s = &r.searches[c][k];
            let n = s.number().unwrap_or(0);
            if s.non_monotone() {
                flags.push(format!(
                    "{} at {d:.0}°: {:?}",
                    case_name(&o.cases[c]),
                    s.results
                ));
            }
            row.push(n.to_string());
            let _ = write!(line, " {n}{} |", if s.non_monotone() { " (!)" } else { "" });
        }
        row.push(w3[k].0.to_string());
        row.push(w3[k].1.to_string());
        row.push(at(l1, *d, &None).to_string());
        row.push(at(l2, *d, &None).to_string());
        // The intact case at its number, and the seed that limits it.
        let IntactAt {
            fig,
            interval,
            folder,
            cells,
            non_mono,
        } = intact_at(r, intact, k);
        row.extend(fig.iter().cloned());
        row.push(interval.0);
        row.push(interval.1);
        row.push(non_mono.to_string());
        row.push(folder);
        csv.row(row);
        let _ = writeln!(
            md,
            "{line} {} | {} | {} | {} | {} | {} | {} |",
            at(l1, *d, &None),
            at(l2, *d, &None),
            cells[0],
            cells[1],
            cells[2],
            cells[3],
            cells[4]
        );
    }
    flags
}

/// A failure case holding more than intact is flagged, not asserted away:
/// with the largest excursions of both at the number the failure case
/// holds and intact does not, so a reader sees how near the limit both are.
fn failure_flags(o: &Options, l2: &Plot, r: &Level3) -> Vec<String> {
    let l = &r.limits;
    let dirs = &o.directions;
    let at = level_at;
    let intact = o.cases.iter().position(|c| c.is_none());
    let mut flags = Vec::new();
    if let Some(c0) = intact {
        let largest = |c: usize, k: usize, n: u32| -> String {
            match r.evaluations.get(&(c, k, n)) {
                Some(e) if e.no_equilibrium => "no equilibrium".into(),
                Some(e) => e
                    .runs
                    .iter()
                    .map(|x| {
                        if x.largest_position.is_finite() {
                            format!("{:.2} m ({})", x.largest_position, x.verdict)
                        } else {
                            x.verdict.clone()
                        }
                    })
                    .collect::<Vec<_>>()
                    .join(", "),
                None => "not run".into(),
            }
        };
        for (c, u) in o.cases.iter().enumerate().filter(|(_, u)| u.is_some()) {
            for (k, d) in dirs.iter().enumerate() {
                let (a, b) = (r.searches[c0][k].number(), r.searches[c][k].number());
                if let (Some(a), Some(b)) = (a, b) {
                    if b > a {
                        flags.push(format!(
                            "{} lost at {d:.0}° holds {b} against {a} intact. At number {}, per seed: intact {}; {} lost {} (limit {} m). Level 2: {} with the unit lost, {} intact{}",
                            case_name(u),
                            a + 1,
                            largest(c0, k, a + 1),
                            case_name(u),
                            largest(c, k, a + 1),
                            l.max_position,
                            at(l2, *d, u),
                            at(l2, *d, &None),
                            if at(l2, *d, u) <= at(l2, *d, &None) {
                                ": the balance does not hold more with the unit lost, so the difference is in the realisations' maxima near the limit"
                            } else {
                                ""
                            }
                        ));
                    }
                }
            }
        }
    }
    flags
}

/// Write the study's outputs into `o.out`: `level3.csv` (per direction),
/// `level3.md` (the summary numbers of the three levels, the limits and
/// their status, the per-direction table, the flags), the polars of Levels
/// 1–3 intact and worst single failure. Returns the Markdown.
pub fn write(
    o: &Options,
    st: &Standard,
    l1: &Plot,
    l2: &Plot,
    r: &Level3,
    wall: f64,
) -> Result<String, String> {
    use std::fmt::Write as _;
    let (s1, s2) = (at_study(l1, o), at_study(l2, o));
    polars(o, &s1, &s2, r)?;
    // The table per direction.
    let mut head: Vec<String> = vec!["from_deg".into()];
    for c in &o.cases {
        head.push(format!("l3_{}", case_name(c)));
    }
    for h in [
        "l3_worst",
        "l3_worst_case",
        "l1_intact",
        "l2_intact",
        "limiting_seed",
        "largest_position_m",
        "largest_heading_deg",
        "sat_props",
        "sat_bow",
        "sat_stern",
        "mean_power_kw",
        "p50_m",
        "p90_m",
        "p_exceed",
        "p_exceed_lo",
        "p_exceed_hi",
        "non_monotone",
        "folder",
    ] {
        head.push(h.into());
    }
    let mut csv = dp_master::table::Table::new(head);
    let mut md = head_md(o, st, &s1, &s2, r);
    let mut flags = direction_table(o, l1, l2, r, &mut md, &mut csv);
    flags.extend(failure_flags(o, l2, r));
    let _ = writeln!(
        md,
        "\nFlags (non-monotone results `(!)`, failure cases above intact): {}\n",
        if flags.is_empty() {
            "none.".to_string()
        } else {
            format!("\n\n- {}", flags.join("\n- "))
        }
    );
    let _ = writeln!(
        md,
        "Runs: {} ({} rounds of campaigns, {} ended early when lost, {} found complete from an earlier run of the study), {:.0} simulated hours, {:.0} s wall time on {} parallel runs. Each run's folder holds its summary and case; `round-NN/campaign.toml` is the round's case list (a Slurm job array runs it with `dp-master campaign run --index`).\n",
        r.runs, r.rounds, r.early, r.reused, r.simulated_hours, wall, o.jobs
    );
    let p = o.out.join("level3.csv");
    dp_master::campaign::write_whole(&p, &csv.finish())
        .map_err(|e| format!("{}: {e}", p.display()))?;
    Ok(md)
}

/// Footprints at the limiting number: seed 1 of the intact case at up to
/// four directions (those at multiples of 90°), rerun with the positions
/// recorded, into `footprint-<dir>/`. Returns the Markdown lines.
pub fn footprints(o: &Options, st: &Standard, r: &Level3) -> Result<String, String> {
    use std::fmt::Write as _;
    let Some(c) = o.cases.iter().position(|c| c.is_none()) else {
        return Ok(String::new());
    };
    let sc = dp_master::scenario::Scenario::load(&o.out.join("footprint.toml"))?;
    let mut md = String::new();
    for (k, d) in o
        .directions
        .iter()
        .enumerate()
        .filter(|(_, d)| d.rem_euclid(90.0) < 1e-9)
        .take(4)
    {
        let n = r.searches[c][k].number().unwrap_or(0);
        if n == 0 {
            continue;
        }
        let mut values = weather(&st.environment[n as usize], st, *d);
        let Some(init) = equilibrium_start(&o.out.join("scenario.toml"), &values)? else {
            continue;
        };
        values.extend(init);
        values.push(("plant.seed".into(), toml::Value::Integer(1)));
        let over = overrides(&values)?;
        let dir = o.out.join(format!("footprint-{d:03.0}"));
        dp_master::run::run_scenario(&sc, &over, &dir)?;
        let _ = write!(
            md,
            "![footprint {d:.0}°, number {n}](footprint-{d:03.0}/footprint.svg) "
        );
    }
    Ok(md)
}

/// The whole study: Levels 1 and 2 of the base scenario's models, Level 3
/// from the Level 2 numbers, the outputs into `o.out` (`level3.md` with
/// the footprints). Returns the Markdown.
pub fn study(o: &Options) -> Result<(String, Level3), String> {
    let t0 = std::time::Instant::now();
    if o.directions.is_empty() || o.cases.is_empty() {
        return Err("level 3: no directions or no cases".into());
    }
    if let Some(d) = o
        .directions
        .iter()
        .find(|d| !(d.is_finite() && (0.0..360.0).contains(*d)))
    {
        return Err(format!(
            "level 3: --directions {d}; expected degrees in 0..360"
        ));
    }
    let st = Standard::load()?;
    let m = crate::models::from_scenario(&o.scenario, &[], "plant", "controller")?;
    if let Some(u) = o
        .cases
        .iter()
        .flatten()
        .find(|u| !m.plant.vessel.propulsor.iter().any(|p| &p.name == *u))
    {
        return Err(format!(
            "level 3: --cases {u}: no such unit (the vessel's: {})",
            m.plant
                .vessel
                .propulsor
                .iter()
                .map(|p| p.name.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    let l1 = crate::capability::level1(&st, &m.plant.vessel, 10.0);
    let l2 = crate::capability::level2(&st, &m, 10.0)?;
    let start: Vec<Vec<u32>> = o
        .cases
        .iter()
        .map(|c| {
            o.directions
                .iter()
                .map(|d| {
                    let k = l2.dirs.iter().position(|x| (x - d).abs() < 1e-9);
                    match (k, c) {
                        (None, _) => 1,
                        (Some(k), None) => l2.intact[k],
                        (Some(k), Some(u)) => {
                            l2.failures.iter().find(|f| &f.0 == u).map_or(1, |f| f.1[k])
                        }
                    }
                })
                .collect()
        })
        .collect();
    let r = run(o, &st, &start)?;
    let mut md = write(o, &st, &l1, &l2, &r, t0.elapsed().as_secs_f64())?;
    let foot = footprints(o, &st, &r)?;
    if !foot.is_empty() {
        md.push_str("Footprints at the limiting number (intact, seed 1; total and low-frequency motion against the position limit):\n\n");
        md.push_str(&foot);
        md.push('\n');
    }
    let p = o.out.join("level3.md");
    dp_master::campaign::write_whole(&p, &md).map_err(|e| format!("{}: {e}", p.display()))?;
    Ok((md, r))
}

/// The dp-master binary beside this one (or one folder up, as from a test
/// binary in `target/*/deps/`), else `$DP_MASTER`.
pub fn master_exe() -> Result<PathBuf, String> {
    if let Ok(p) = std::env::var("DP_MASTER") {
        return Ok(PathBuf::from(p));
    }
    let exe = std::env::current_exe().map_err(|e| e.to_string())?;
    let name = format!("dp-master{}", std::env::consts::EXE_SUFFIX);
    for dir in exe.ancestors().skip(1).take(2) {
        let p = dir.join(&name);
        if p.is_file() {
            return Ok(p);
        }
    }
    Err(format!(
        "level 3: no dp-master beside {} (cargo build --release -p dp-master, or set DP_MASTER)",
        exe.display()
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Run a search against an oracle to its end.
    fn drive(mut s: Search, held: &dyn Fn(u32) -> bool) -> Search {
        let mut guard = 0;
        while let Some(n) = s.next() {
            s.record(n, held(n));
            guard += 1;
            assert!(guard < 100);
        }
        s
    }

    /// The block maxima a resumed study reads back from `blocks.json` are
    /// the bits the first run computed from the table: a fresh and a
    /// resumed study give the same extremes to the last digit (the
    /// study's table is compared byte for byte). 3000 values that need all
    /// 17 digits.
    #[test]
    fn kept_block_maxima_come_back_bit_for_bit() {
        let d = tempfile::tempdir().unwrap();
        let mut t = String::from("\"time\",\"plant.ship.radial_error\"\n");
        let n = 3000;
        for i in 0..n {
            // 1200-s blocks of one sample each: every value is a block maximum.
            let x = 1.0 + (i as f64 * 0.618_033_988_749_894_9).fract() / 3.0;
            t.push_str(&format!("{},{x:?}\n", i as f64 * 1200.0));
        }
        std::fs::write(d.path().join("results.csv"), t).unwrap();
        let first = blocks(d.path(), 0.0).unwrap();
        assert_eq!(first.len(), n - 1, "the last block is incomplete");
        assert!(!d.path().join("results.csv").exists());
        let again = blocks(d.path(), 0.0).unwrap();
        assert_eq!(first.len(), again.len());
        let differ = first
            .iter()
            .zip(&again)
            .filter(|(a, b)| a.to_bits() != b.to_bits())
            .count();
        assert_eq!(
            differ,
            0,
            "{differ} of {} values came back with other bits",
            first.len()
        );
    }

    /// A monotone oracle (held up to 6): the number is 6 from any start,
    /// above or below it, and nothing is flagged.
    #[test]
    fn the_search_finds_the_number_from_any_start() {
        for start in 0..=11 {
            for spot in [false, true] {
                let s = drive(Search::new(start, 11, spot), &|n| n <= 6);
                assert_eq!(s.number(), Some(6), "start {start}");
                assert!(!s.non_monotone(), "start {start}");
                if spot {
                    assert!(s.results.contains_key(&5) && s.results.contains_key(&4));
                }
            }
        }
        // Everything held: the table's top; nothing held: 0.
        assert_eq!(
            drive(Search::new(3, 11, false), &|_| true).number(),
            Some(11)
        );
        assert_eq!(
            drive(Search::new(3, 11, false), &|_| false).number(),
            Some(0)
        );
    }

    /// A non-monotone oracle (4 fails, 5 and 6 hold): the walk from 6 ends
    /// at 6 and the spot check below finds the failure at 4 and flags it;
    /// without spot checks nothing would show it.
    #[test]
    fn a_non_monotone_result_is_flagged_by_the_spot_checks() {
        let held = |n: u32| n <= 6 && n != 4;
        let s = drive(Search::new(6, 11, true), &held);
        assert_eq!(s.number(), Some(6));
        assert!(s.non_monotone(), "{:?}", s.results);
        let s = drive(Search::new(6, 11, false), &held);
        assert!(!s.non_monotone());
    }
}
