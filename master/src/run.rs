//! Running a scenario into a folder: `results.csv` (streamed), then
//! `summary.json` and the plots. Results up to the last good step are on
//! disk whatever happens.

use crate::algorithm::{run, Observer, RunError, System};
use crate::plot::{stacked_svg, Channel};
use crate::record::{CsvRecorder, SignalSummary};
use crate::scenario::{build, Scenario, ValueSpec};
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
        }
    }
}

/// Keeps what the plots and headlines need: only those signals are read.
struct Keep {
    /// For each kept signal, its index among all recorded signals.
    cols: Vec<usize>,
    time: Vec<f64>,
    data: Vec<Vec<f64>>,
    share: Vec<(usize, u64, u64)>,
    signals: Vec<crate::record::Signal>,
    row: Vec<f64>,
}

impl Observer for Keep {
    fn sample(&mut self, _tick: u64, t: f64, sys: &mut System) -> Result<(), String> {
        self.time.push(t);
        crate::record::read(sys, &self.signals, &mut self.row)?;
        for (d, x) in self.data.iter_mut().zip(&self.row) {
            d.push(*x);
        }
        for (c, n, on) in self.share.iter_mut() {
            *n += 1;
            if self.row[*c] != 0.0 {
                *on += 1;
            }
        }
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

fn display_factor(unit: Option<&str>, si: Option<&str>, md: &crate::fmi::ModelDescription) -> f64 {
    match unit {
        Some(u) => crate::units::to_si(1.0, u, si, md)
            .map(|x| 1.0 / x)
            .unwrap_or(1.0),
        None => 1.0,
    }
}

/// Run a scenario with optional overrides into `out`.
pub fn run_scenario(
    sc: &Scenario,
    overrides: &[(String, ValueSpec)],
    out: &Path,
) -> Result<RunOutput, String> {
    let t0 = std::time::Instant::now();
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let mut b = build(sc, overrides)?;
    let csv_path = out.join("results.csv");
    let mut csv = CsvRecorder::create(&csv_path, b.signals.clone())?;
    // Columns needed for plots and headlines (added to the recording if missing).
    let mut extra = Vec::new();
    let col_of = |name: &str,
                  b: &crate::scenario::Built,
                  extra: &mut Vec<crate::record::Signal>|
     -> Result<usize, String> {
        if let Some(i) = b.signals.iter().position(|s| s.column == name) {
            return Ok(i);
        }
        if let Some(i) = extra
            .iter()
            .position(|s: &crate::record::Signal| s.column == name)
        {
            return Ok(b.signals.len() + i);
        }
        let (i, var) = b
            .lookup(name)
            .map_err(|e| format!("{}: {e}", sc.file.display()))?;
        extra.push(crate::record::Signal {
            slave: i,
            var,
            column: name.to_string(),
        });
        Ok(b.signals.len() + extra.len() - 1)
    };
    let mut plot_cols = Vec::new();
    for p in &sc.plots {
        for c in &p.channels {
            plot_cols.push(col_of(&c.variable, &b, &mut extra)?);
        }
    }
    let mut head_cols = Vec::new();
    for h in &sc.headlines {
        head_cols.push(col_of(&h.variable, &b, &mut extra)?);
    }
    let all_signals: Vec<_> = b
        .signals
        .iter()
        .cloned()
        .chain(extra.iter().cloned())
        .collect();
    let mut keep_cols: Vec<usize> = plot_cols.iter().chain(&head_cols).copied().collect();
    keep_cols.sort();
    keep_cols.dedup();
    let share: Vec<(usize, u64, u64)> = sc
        .headlines
        .iter()
        .zip(&head_cols)
        .filter(|(h, _)| h.stat == "share_true")
        .map(|(_, c)| (keep_cols.iter().position(|x| x == c).unwrap(), 0, 0))
        .collect();
    let mut keep = Keep {
        cols: keep_cols.clone(),
        time: vec![],
        data: vec![vec![]; keep_cols.len()],
        share,
        signals: keep_cols.iter().map(|c| all_signals[*c].clone()).collect(),
        row: vec![],
    };
    let r = run(
        &mut b.system,
        &b.stepping,
        &b.events,
        &mut [&mut csv, &mut keep],
        b.interval,
    );
    let mut summary = Summary {
        scenario: sc.file.display().to_string(),
        status: "ok".into(),
        error: None,
        last_time: keep.time.last().copied().unwrap_or(b.stepping.start),
        samples: csv.rows,
        signals: csv
            .stats
            .iter()
            .map(|s| (s.name.clone(), s.summary()))
            .collect(),
        headline: BTreeMap::new(),
        wall_time: 0.0,
    };
    if let Err(e) = &r {
        summary.status = "error".into();
        summary.error = Some(match e {
            RunError::Call(c) => format!("{c}"),
            RunError::Observer(o) => format!("recording: {o}"),
        });
    }
    // Headlines.
    let series = |c: usize| -> Option<&Vec<f64>> {
        keep.cols
            .iter()
            .position(|x| *x == c)
            .map(|k| &keep.data[k])
    };
    let mut share_it = keep.share.iter();
    for (h, &c) in sc.headlines.iter().zip(&head_cols) {
        let s = &all_signals[c];
        let md = &b.fmus[s.slave].md;
        let k = display_factor(h.unit.as_deref(), s.var.unit.as_deref(), md);
        let v = if h.stat == "share_true" {
            let (_, n, on) = share_it.next().unwrap();
            if *n > 0 {
                *on as f64 / *n as f64
            } else {
                0.0
            }
        } else {
            let d = series(c).cloned().unwrap_or_default();
            let n = d.len().max(1) as f64;
            let mean = d.iter().sum::<f64>() / n;
            k * match h.stat.as_str() {
                "max" => d.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
                "min" => d.iter().cloned().fold(f64::INFINITY, f64::min),
                "mean" => mean,
                "std" => (d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n).sqrt(),
                "max_abs" => d.iter().map(|x| x.abs()).fold(0.0, f64::max),
                other => return Err(format!("{}: headline {}: stat {other:?}; expected max, min, mean, std, max_abs or share_true", sc.file.display(), h.name)),
            }
        };
        summary.headline.insert(h.name.clone(), v);
    }
    let mut files = vec![csv_path];
    // Plots.
    let mut pc = plot_cols.iter();
    for p in &sc.plots {
        let mut chans = Vec::new();
        for ch in &p.channels {
            let c = *pc.next().unwrap();
            let s = &all_signals[c];
            let md = &b.fmus[s.slave].md;
            let k = display_factor(ch.unit.as_deref(), s.var.unit.as_deref(), md);
            chans.push(Channel {
                label: ch.label.clone().unwrap_or_else(|| ch.variable.clone()),
                unit: ch
                    .unit
                    .clone()
                    .or_else(|| s.var.unit.clone())
                    .unwrap_or_default(),
                values: series(c)
                    .map(|d| d.iter().map(|x| x * k).collect())
                    .unwrap_or_default(),
            });
        }
        let svg = stacked_svg(
            p.title.as_deref().unwrap_or(&sc.description),
            &keep.time,
            &chans,
        );
        let path = out.join(&p.file);
        std::fs::write(&path, svg).map_err(|e| format!("{}: {e}", path.display()))?;
        files.push(path);
    }
    summary.wall_time = t0.elapsed().as_secs_f64();
    let sp = out.join("summary.json");
    let tmp = out.join(".summary.json.tmp");
    std::fs::write(&tmp, serde_json::to_string_pretty(&summary).unwrap())
        .map_err(|e| format!("{}: {e}", tmp.display()))?;
    std::fs::rename(&tmp, &sp).map_err(|e| format!("{}: {e}", sp.display()))?;
    files.push(sp);
    Ok(RunOutput { summary, files })
}
