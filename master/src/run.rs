//! Running a scenario into a folder: `results.csv` (streamed), then
//! `summary.json` and the plots. Results up to the last good step are on
//! disk whatever happens.

use crate::algorithm::{run, Observer, Outcome, RunError, System};
use crate::plot::{stacked_svg, Channel};
use crate::record::{CsvRecorder, SignalSummary};
use crate::scenario::{build, Scenario, Stat, ValueSpec};
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The JSON summary of a run.
#[derive(Debug, Serialize, serde::Deserialize, Clone, PartialEq)]
pub struct Summary {
    /// Scenario file.
    pub scenario: String,
    /// "ok" or "error".
    pub status: String,
    /// Error message if any.
    pub error: Option<String>,
    /// Last recorded time.
    #[serde(deserialize_with = "crate::record::f64_or_nan")]
    pub last_time: f64,
    /// Samples recorded.
    pub samples: u64,
    /// Statistics per recorded signal.
    pub signals: BTreeMap<String, SignalSummary>,
    /// Headline figures.
    #[serde(deserialize_with = "crate::record::map_f64_or_nan")]
    pub headline: BTreeMap<String, f64>,
    /// Wall-clock time of the run, s.
    pub wall_time: f64,
    /// Set when an FMU ended the simulation before the stop time (a normal
    /// end: the results up to `last_time` are complete).
    #[serde(default)]
    pub ended: Option<String>,
    /// The verdict against the scenario's criteria (separate from
    /// `status`: status says whether the run executed).
    #[serde(default)]
    pub verdict: Option<crate::verdict::Verdict>,
    /// Where the result came from: enough to run it again.
    #[serde(default)]
    pub provenance: Option<Provenance>,
}

/// Where a result came from: the master, the command, the times, each
/// FMU (file, GUID, SHA-256) and every value of every parameter (those
/// set by the scenario or on the command line, and the FMUs' defaults).
#[derive(Clone, Debug, Default, Serialize, serde::Deserialize, PartialEq)]
pub struct Provenance {
    /// dp-master's version.
    pub dp_master: String,
    /// The command line of the process that ran it.
    pub command: Vec<String>,
    /// Start time, s.
    pub start: f64,
    /// Stop time, s.
    pub stop: f64,
    /// Base step, s.
    pub base_step: f64,
    /// Per instance: its FMU.
    pub fmus: Vec<FmuSource>,
    /// "instance.variable" → value, for the values set (SI units).
    pub set: BTreeMap<String, serde_json::Value>,
    /// "instance.variable" → start value from the model description, for
    /// the parameters left at their defaults.
    pub defaults: BTreeMap<String, String>,
}

/// One instance's FMU in [`Provenance`].
#[derive(Clone, Debug, Default, Serialize, serde::Deserialize, PartialEq)]
pub struct FmuSource {
    /// Instance name.
    pub instance: String,
    /// The FMU file (or folder) as given.
    pub file: String,
    /// modelIdentifier.
    pub model_identifier: String,
    /// GUID.
    pub guid: String,
    /// SHA-256 of the file (of a folder: its files), hex.
    pub sha256: String,
}

/// The provenance of a built system.
pub fn provenance(b: &crate::scenario::Built) -> Provenance {
    use crate::slave::Value;
    let mut set = BTreeMap::new();
    for (i, var, v) in &b.system.start_values {
        let j = match v {
            Value::Real(x) => serde_json::json!(x),
            Value::Integer(x) => serde_json::json!(x),
            Value::Boolean(x) => serde_json::json!(x),
            Value::String(x) => serde_json::json!(x),
        };
        set.insert(format!("{}.{}", b.names[*i], var.name), j);
    }
    let mut defaults = BTreeMap::new();
    for (i, f) in b.fmus.iter().enumerate() {
        for v in &f.md.variables {
            let key = format!("{}.{}", b.names[i], v.name);
            if v.causality == "parameter" && !set.contains_key(&key) {
                if let Some(st) = &v.start {
                    defaults.insert(key, st.clone());
                }
            }
        }
    }
    Provenance {
        dp_master: env!("CARGO_PKG_VERSION").into(),
        command: std::env::args().collect(),
        start: b.stepping.start,
        stop: b.stepping.stop(),
        base_step: b.stepping.base(),
        fmus: b
            .fmus
            .iter()
            .zip(&b.names)
            .map(|(f, n)| FmuSource {
                instance: n.clone(),
                file: std::fs::canonicalize(&f.source)
                    .unwrap_or_else(|_| f.source.clone())
                    .display()
                    .to_string(),
                model_identifier: f.md.model_identifier.clone(),
                guid: f.md.guid.clone(),
                sha256: crate::campaign::file_digest(&f.source).unwrap_or_default(),
            })
            .collect(),
        set,
        defaults,
    }
}

impl Summary {
    /// The summary of a run that produced no results (it failed to start,
    /// or its process died).
    pub fn failed(scenario: &str, error: String) -> Summary {
        Summary {
            scenario: scenario.to_string(),
            status: "error".into(),
            error: Some(error),
            last_time: 0.0,
            samples: 0,
            signals: BTreeMap::new(),
            headline: BTreeMap::new(),
            wall_time: 0.0,
            ended: None,
            verdict: None,
            provenance: None,
        }
    }
}

/// The longest plot series kept: beyond it, samples are merged into
/// buckets that keep each bucket's first and last time and each channel's
/// minimum and maximum, so memory stays bounded for any duration and the
/// plot still shows every extreme.
pub const PLOT_POINTS: usize = 4000;

/// A plot series decimated as it arrives (see [`PLOT_POINTS`]).
#[derive(Default)]
struct Decimated {
    /// Raw samples per bucket (a power of two).
    width: u64,
    /// Samples in the open bucket.
    fill: u64,
    /// Per bucket: first and last time.
    time: Vec<[f64; 2]>,
    /// Per channel, per bucket: (min, max) and which came first.
    data: Vec<Vec<(f64, f64, bool)>>,
}

impl Decimated {
    fn new(channels: usize) -> Decimated {
        Decimated {
            width: 1,
            fill: 0,
            time: vec![],
            data: vec![vec![]; channels],
        }
    }
    fn push(&mut self, t: f64, row: &[f64]) {
        if self.fill == 0 {
            self.time.push([t, t]);
            for (d, x) in self.data.iter_mut().zip(row) {
                d.push((*x, *x, true));
            }
        } else {
            self.time.last_mut().unwrap()[1] = t;
            for (d, x) in self.data.iter_mut().zip(row) {
                let b = d.last_mut().unwrap();
                merge(b, (*x, *x, true));
            }
        }
        self.fill += 1;
        if self.fill == self.width {
            self.fill = 0;
            if self.time.len() >= PLOT_POINTS / 2 {
                self.halve();
            }
        }
    }
    /// Merge pairs of buckets.
    fn halve(&mut self) {
        let n = self.time.len() / 2;
        for k in 0..n {
            self.time[k] = [self.time[2 * k][0], self.time[2 * k + 1][1]];
        }
        self.time.truncate(n);
        for d in &mut self.data {
            for k in 0..n {
                let mut a = d[2 * k];
                merge(&mut a, d[2 * k + 1]);
                d[k] = a;
            }
            d.truncate(n);
        }
        self.width *= 2;
    }
    /// Times and per-channel values to draw: one point per sample while
    /// the series is short, else two per bucket (its extremes in the order
    /// they occurred).
    fn series(&self) -> (Vec<f64>, Vec<Vec<f64>>) {
        if self.width == 1 {
            let t = self.time.iter().map(|b| b[0]).collect();
            let d = self
                .data
                .iter()
                .map(|c| c.iter().map(|b| b.0).collect())
                .collect();
            return (t, d);
        }
        let t = self.time.iter().flat_map(|b| [b[0], b[1]]).collect();
        let d = self
            .data
            .iter()
            .map(|c| {
                c.iter()
                    .flat_map(|&(lo, hi, lo_first)| if lo_first { [lo, hi] } else { [hi, lo] })
                    .collect()
            })
            .collect();
        (t, d)
    }
}

/// Merge bucket `b` (later) into `a`: min, max, and which came first.
fn merge(a: &mut (f64, f64, bool), b: (f64, f64, bool)) {
    let lo = if b.0 < a.0 { b.0 } else { a.0 };
    let hi = if b.1 > a.1 { b.1 } else { a.1 };
    // The extreme that was set later decides the order.
    let lo_first = match (b.0 < a.0, b.1 > a.1) {
        (true, false) => false,
        (false, true) => true,
        (true, true) => b.2,
        (false, false) => a.2,
    };
    *a = (lo, hi, lo_first);
}

/// How a run shows its progress on stderr.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ProgressOutput {
    /// Nothing (a pipe, a campaign case, `simulate`).
    #[default]
    None,
    /// "N % complete, t = ... s" lines at each tenth of the run (`--progress`,
    /// as `cosim run --mr-progress`): for logs and pipes.
    Lines,
    /// A bar with the simulated time and the time left (the default on a
    /// terminal).
    Bar,
}

impl ProgressOutput {
    /// The command line's choice: lines when asked for, else a bar when
    /// stderr is a terminal, else nothing.
    pub fn choose(lines: bool, stderr_is_terminal: bool) -> ProgressOutput {
        match (lines, stderr_is_terminal) {
            (true, _) => ProgressOutput::Lines,
            (false, true) => ProgressOutput::Bar,
            (false, false) => ProgressOutput::None,
        }
    }
}

/// The progress observer: lines at each tenth, or a bar (at the sampling
/// ticks).
struct Progress {
    start: f64,
    stop: f64,
    next: u32,
    bar: Option<indicatif::ProgressBar>,
}

impl Progress {
    fn new(mode: ProgressOutput, st: &crate::algorithm::Stepping) -> Progress {
        let bar = (mode == ProgressOutput::Bar).then(|| {
            let b = indicatif::ProgressBar::new(st.ticks);
            b.set_style(
                indicatif::ProgressStyle::with_template(
                    "{bar:40} {percent:>3} % t = {msg} s, {elapsed} elapsed, eta {eta}",
                )
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            b.set_message(format!("{:.0}", st.start));
            b
        });
        Progress {
            start: st.start,
            stop: st.stop(),
            next: 1,
            bar,
        }
    }
}

impl Observer for Progress {
    fn sample(&mut self, tick: u64, t: f64, _sys: &mut System) -> Result<(), String> {
        if let Some(b) = &self.bar {
            b.set_position(tick);
            b.set_message(format!("{t:.0}"));
            return Ok(());
        }
        let span = (self.stop - self.start).max(f64::MIN_POSITIVE);
        let f = (t - self.start) / span;
        while self.next <= 10 && f >= self.next as f64 / 10.0 - 1e-9 {
            eprintln!("{} % complete, t = {t} s", 10 * self.next);
            self.next += 1;
        }
        Ok(())
    }
    fn finish(&mut self) -> Result<(), String> {
        if let Some(b) = self.bar.take() {
            b.finish_and_clear();
        }
        Ok(())
    }
}

/// A headline figure accumulated as the samples arrive.
struct Acc {
    stats: crate::record::Stats,
    max_abs: f64,
    nonzero: u64,
}

impl Acc {
    fn add(&mut self, x: f64) {
        self.stats.add(x);
        if x.abs() > self.max_abs || x.is_nan() {
            self.max_abs = x.abs();
        }
        if x != 0.0 {
            self.nonzero += 1;
        }
    }
    fn value(&self, stat: Stat, k: f64) -> f64 {
        if self.stats.n == 0 {
            return f64::NAN;
        }
        match stat {
            Stat::Max => k * self.stats.max,
            Stat::Min => k * self.stats.min,
            Stat::Mean => k * self.stats.mean,
            Stat::Std => k.abs() * self.stats.std(),
            Stat::MaxAbs => k.abs() * self.max_abs,
            Stat::ShareTrue => self.nonzero as f64 / self.stats.n as f64,
        }
    }
}

/// Keeps what the plots and headlines need, in bounded memory: only those
/// signals are read; headline statistics are streamed, plot series
/// decimated.
struct Keep {
    signals: Vec<crate::record::Signal>,
    row: Vec<f64>,
    /// Per headline, the index of its signal in `signals`.
    head: Vec<usize>,
    acc: Vec<Acc>,
    /// Per plot channel, the index of its signal in `signals`.
    plot: Vec<usize>,
    series: Decimated,
    plot_row: Vec<f64>,
    last_time: Option<f64>,
    /// Headline statistics count samples from this time.
    from: f64,
}

impl Observer for Keep {
    fn sample(&mut self, _tick: u64, t: f64, sys: &mut System) -> Result<(), String> {
        crate::record::read(sys, &self.signals, &mut self.row)?;
        if crate::verdict::in_window(t, self.from) {
            for (a, &c) in self.acc.iter_mut().zip(&self.head) {
                a.add(self.row[c]);
            }
        }
        self.plot_row.clear();
        self.plot_row.extend(self.plot.iter().map(|&c| self.row[c]));
        self.series.push(t, &self.plot_row);
        self.last_time = Some(t);
        Ok(())
    }
}

/// Output of a run.
pub struct RunOutput {
    /// The summary (also on disk).
    pub summary: Summary,
    /// Files written.
    pub files: Vec<PathBuf>,
}

/// Remove what an earlier run left in `out` that this run will write
/// again, so that a run killed midway never leaves old results beside new
/// ones.
fn clear_outputs(sc: &Scenario, out: &Path) -> Result<(), String> {
    let names = crate::scenario::RESERVED_OUTPUTS
        .iter()
        .map(|s| s.to_string())
        .chain([".summary.json.tmp".to_string()])
        .chain(sc.plots.iter().map(|p| p.file.clone()));
    for n in names {
        let p = out.join(n);
        match std::fs::remove_file(&p) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => {
                return Err(format!(
                    "{}: cannot remove the earlier run's file: {e}",
                    p.display()
                ))
            }
        }
    }
    Ok(())
}

/// Write `summary.json` atomically.
fn write_summary(out: &Path, summary: &Summary) -> Result<PathBuf, String> {
    let sp = out.join("summary.json");
    let tmp = out.join(".summary.json.tmp");
    std::fs::write(&tmp, serde_json::to_string_pretty(summary).unwrap())
        .map_err(|e| format!("{}: {e}", tmp.display()))?;
    std::fs::rename(&tmp, &sp).map_err(|e| format!("{}: {e}", sp.display()))?;
    Ok(sp)
}

/// Run a scenario with optional overrides into `out`.
///
/// Everything is checked before the first step; what the run computed is
/// never lost to a later failure: a run that stops early, or whose plots
/// cannot be written, still writes its `summary.json` with the error.
pub fn run_scenario(
    sc: &Scenario,
    overrides: &[(String, ValueSpec)],
    out: &Path,
) -> Result<RunOutput, String> {
    let t0 = std::time::Instant::now();
    let mut b = build(sc, overrides)?;
    let prov = provenance(&b);
    // Columns needed for plots and headlines, resolved before the run.
    let mut kept: Vec<crate::record::Signal> = Vec::new();
    let mut col_of = |name: &str| -> Result<usize, String> {
        if let Some(i) = kept.iter().position(|s| s.column == name) {
            return Ok(i);
        }
        let (i, var) = b
            .lookup(name)
            .map_err(|e| format!("{}: {e}", sc.file.display()))?;
        kept.push(crate::record::Signal {
            slave: i,
            var,
            column: name.to_string(),
        });
        Ok(kept.len() - 1)
    };
    let mut plot_cols = Vec::new();
    for p in &sc.plots {
        for c in &p.channels {
            plot_cols.push(col_of(&c.variable)?);
        }
    }
    let mut head_cols = Vec::new();
    for h in &sc.headlines {
        head_cols.push(col_of(&h.variable)?);
    }
    // Display factors, checked now (a unit that does not fit is an error,
    // not a figure under the wrong label).
    let factor =
        |what: &str, unit: Option<&str>, s: &crate::record::Signal| -> Result<f64, String> {
            match unit {
                Some(u) => crate::units::to_si(1.0, u, s.var.unit.as_deref(), &b.fmus[s.slave].md)
                    .map(|x| 1.0 / x)
                    .map_err(|e| format!("{}: {what}: {e}", sc.file.display())),
                None => Ok(1.0),
            }
        };
    let mut head_k = Vec::new();
    for (h, &c) in sc.headlines.iter().zip(&head_cols) {
        head_k.push(factor(
            &format!("headline {}", h.name),
            h.unit.as_deref(),
            &kept[c],
        )?);
    }
    let mut plot_k = Vec::new();
    let mut pc = plot_cols.iter();
    for p in &sc.plots {
        for ch in &p.channels {
            let c = *pc.next().unwrap();
            plot_k.push(factor(
                &format!("plot {}: {}", p.file, ch.variable),
                ch.unit.as_deref(),
                &kept[c],
            )?);
        }
    }
    let mut judge = crate::verdict::Judge::new(sc, &b)?;
    let from = crate::verdict::statistics_from(sc, &b)?;
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    clear_outputs(sc, out)?;
    let csv_path = out.join("results.csv");
    let mut csv = CsvRecorder::create(&csv_path, b.signals.clone())?;
    let mut keep = Keep {
        signals: kept.clone(),
        row: vec![],
        acc: head_cols
            .iter()
            .map(|&c| Acc {
                stats: crate::record::Stats::new(&kept[c].column),
                max_abs: 0.0,
                nonzero: 0,
            })
            .collect(),
        head: head_cols.clone(),
        series: Decimated::new(plot_cols.len()),
        plot: plot_cols.clone(),
        plot_row: vec![],
        last_time: None,
        from,
    };
    let mut interrupt = crate::signals::Interrupt;
    let mut progress = Progress::new(sc.progress, &b.stepping);
    let mut observers: Vec<&mut dyn Observer> = vec![&mut csv, &mut keep, &mut interrupt];
    if sc.progress != ProgressOutput::None {
        observers.push(&mut progress);
    }
    if let Some(j) = judge.as_mut() {
        observers.push(j);
    }
    let r = run(
        &mut b.system,
        &b.stepping,
        &b.events,
        &mut observers,
        b.interval,
    );
    drop(observers);
    let mut summary = Summary {
        scenario: sc.file.display().to_string(),
        status: "ok".into(),
        error: None,
        last_time: keep.last_time.unwrap_or(b.stepping.start),
        samples: csv.rows,
        signals: csv
            .stats
            .iter()
            .map(|s| (s.name.clone(), s.summary()))
            .collect(),
        headline: BTreeMap::new(),
        wall_time: 0.0,
        ended: None,
        verdict: judge
            .as_ref()
            .map(|j| j.verdict(matches!(&r, Ok(Outcome { ended: None })))),
        provenance: Some(prov),
    };
    if let Ok(Outcome { ended: Some(e) }) = &r {
        summary.ended = Some(format!(
            "instance {} ended the simulation at t = {} s{}",
            e.instance,
            e.time,
            if e.message.is_empty() {
                String::new()
            } else {
                format!(": {}", e.message)
            }
        ));
    }
    if let Err(e) = &r {
        summary.status = "error".into();
        summary.error = Some(match e {
            RunError::Call(c) => format!("{c}"),
            RunError::Observer(o) => format!("recording: {o}"),
        });
    }
    for ((h, a), k) in sc.headlines.iter().zip(&keep.acc).zip(&head_k) {
        summary.headline.insert(h.name.clone(), a.value(h.stat, *k));
    }
    let mut files = vec![csv_path];
    // Plots: a failure is reported in the summary, which is written anyway.
    let (time, data) = keep.series.series();
    let mut k = 0;
    for p in &sc.plots {
        let mut chans = Vec::new();
        for ch in &p.channels {
            let s = &kept[plot_cols[k]];
            let f = plot_k[k];
            chans.push(Channel {
                label: ch.label.clone().unwrap_or_else(|| ch.variable.clone()),
                unit: ch
                    .unit
                    .clone()
                    .or_else(|| s.var.unit.clone())
                    .unwrap_or_default(),
                values: data[k].iter().map(|x| x * f).collect(),
            });
            k += 1;
        }
        let svg = stacked_svg(p.title.as_deref().unwrap_or(&sc.description), &time, &chans);
        let path = out.join(&p.file);
        match std::fs::write(&path, svg) {
            Ok(()) => files.push(path),
            Err(e) => {
                if summary.error.is_none() {
                    summary.status = "error".into();
                    summary.error = Some(format!("{}: cannot write the plot: {e}", path.display()));
                }
            }
        }
    }
    summary.wall_time = t0.elapsed().as_secs_f64();
    match write_summary(out, &summary) {
        Ok(p) => files.push(p),
        // The first failure is the one to report (a full disk fails the
        // CSV first, then everything after it).
        Err(e) => {
            return Err(match &summary.error {
                Some(first) => format!("{first} (then also: {e})"),
                None => e,
            })
        }
    }
    Ok(RunOutput { summary, files })
}
