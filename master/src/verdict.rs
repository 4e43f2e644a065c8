//! The verdict of a run against its scenario's criteria: each limit holds
//! (pass), is exceeded within the statistics window (fail), or its "lost"
//! bound is passed at any time (lost: the ship left its station). The
//! verdict is separate from the run's status: status says whether the run
//! executed; a run that failed to finish can still have failed or lost,
//! and one that did not reach its stop time without either is
//! "incomplete", never "pass".

use crate::algorithm::Observer;
use crate::record::Signal;
use crate::scenario::{Built, LimitSpec, Scenario, ValueSpec};
use serde::{Deserialize, Serialize};

/// A bound as written: in the variable's unit, or a share of another
/// variable's value.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Bound {
    Value(f64),
    Share(f64),
}

/// One limit, resolved against the FMUs.
#[derive(Clone, Debug)]
struct Limit {
    spec: LimitSpec,
    signal: Signal,
    of: Option<Signal>,
    max: Bound,
    lost: Option<Bound>,
}

/// The result of one limit.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct LimitResult {
    /// Name of the limit.
    pub name: String,
    /// The variable judged.
    pub variable: String,
    /// Its unit (the variable's).
    pub unit: String,
    /// The limit, in that unit.
    #[serde(deserialize_with = "crate::record::f64_or_nan")]
    pub limit: f64,
    /// How the limit was given ("6 % of plant.site.water_depth = 100").
    pub limit_source: String,
    /// The "lost" bound, if any.
    pub lost_limit: Option<f64>,
    /// Largest value (or absolute value) in the statistics window.
    #[serde(deserialize_with = "crate::record::f64_or_nan")]
    pub largest: f64,
    /// When it occurred, s.
    #[serde(deserialize_with = "crate::record::f64_or_nan")]
    pub at: f64,
    /// Share of the window's samples over the limit.
    #[serde(deserialize_with = "crate::record::f64_or_nan")]
    pub share_over: f64,
    /// First time the "lost" bound was passed.
    pub lost_at: Option<f64>,
    /// "pass", "fail", "lost" or "not judged" (no sample in the window).
    pub result: String,
}

/// The verdict of a run.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Verdict {
    /// "pass", "fail", "lost" or "incomplete".
    pub result: String,
    /// Statistics window start, s.
    pub from: f64,
    /// Last time judged, s.
    pub to: f64,
    /// Per limit.
    pub limits: Vec<LimitResult>,
}

impl Verdict {
    /// Lines for a person: the result and each limit's figures.
    pub fn describe(&self) -> Vec<String> {
        let window = if self.to.is_finite() {
            format!("statistics from t = {} s to {} s", self.from, self.to)
        } else {
            format!("no sample judged from t = {} s on", self.from)
        };
        let mut v = vec![format!(
            "verdict: {} ({window})",
            self.result.to_uppercase()
        )];
        for l in &self.limits {
            let mut s = format!(
                "  {}: {}: largest {:.3} {} at t = {} s, limit {:.3} {} ({}), over the limit {:.1} % of the time",
                l.name,
                l.result,
                l.largest,
                l.unit,
                l.at,
                l.limit,
                l.unit,
                l.limit_source,
                100.0 * l.share_over
            );
            if let Some(t) = l.lost_at {
                s.push_str(&format!("; beyond the lost bound from t = {t} s"));
            }
            v.push(s);
        }
        v
    }
}

fn bound(v: &toml::Value, what: &str, spec: &LimitSpec, b: &Built) -> Result<Bound, String> {
    let (i, var) = b.lookup(&spec.variable)?;
    match ValueSpec::from_toml(v).map_err(|e| format!("{what}: {e}"))? {
        ValueSpec::Num(x, Some(u)) if u == "%" => {
            if spec.of.is_none() {
                return Err(format!(
                    "{what} = \"{x} %\" is a percentage; give `of` (the variable it is a share of)"
                ));
            }
            Ok(Bound::Share(x / 100.0))
        }
        ValueSpec::Num(x, None) => Ok(Bound::Value(x)),
        ValueSpec::Num(x, Some(u)) => {
            crate::units::to_si(x, &u, var.unit.as_deref(), &b.fmus[i].md)
                .map(Bound::Value)
                .map_err(|e| format!("{what}: {e}"))
        }
        other => Err(format!("{what}: {} is not a number", other.describe())),
    }
}

/// Judges a run as it goes (an observer): streaming, bounded memory.
pub struct Judge {
    limits: Vec<Limit>,
    from: f64,
    signals: Vec<Signal>,
    /// Per limit: resolved limit and lost bound (after the first sample).
    bounds: Vec<Option<(f64, Option<f64>, String)>>,
    largest: Vec<(f64, f64)>,
    over: Vec<u64>,
    n: u64,
    lost_at: Vec<Option<f64>>,
    last: f64,
    stop_when_lost: bool,
}

impl Judge {
    /// Resolve the scenario's criteria against the built system (every
    /// name, unit and percentage checked before the run).
    pub fn new(sc: &Scenario, b: &Built) -> Result<Option<Judge>, String> {
        let f = sc.file.display().to_string();
        let Some(v) = &sc.verdict else {
            return Ok(None);
        };
        if v.limit.is_empty() {
            return Err(format!("{f}: [verdict] has no [[verdict.limit]]"));
        }
        let mut limits = Vec::new();
        let mut signals = Vec::new();
        for spec in &v.limit {
            let ctx = |e: String| format!("{f}: verdict limit {:?}: {e}", spec.name);
            let (i, var) = b.lookup(&spec.variable).map_err(ctx)?;
            if var.ty == fmi2_import::VarType::String {
                return Err(ctx(format!("{} is a String variable", spec.variable)));
            }
            let signal = Signal {
                slave: i,
                var,
                column: spec.variable.clone(),
            };
            let of = match &spec.of {
                None => None,
                Some(o) => {
                    let (j, ov) = b.lookup(o).map_err(ctx)?;
                    Some(Signal {
                        slave: j,
                        var: ov,
                        column: o.clone(),
                    })
                }
            };
            let max = bound(&spec.max, "max", spec, b).map_err(ctx)?;
            let lost = match &spec.lost {
                None => None,
                Some(l) => Some(bound(l, "lost", spec, b).map_err(ctx)?),
            };
            signals.push(signal.clone());
            if let Some(o) = &of {
                signals.push(o.clone());
            }
            limits.push(Limit {
                spec: spec.clone(),
                signal,
                of,
                max,
                lost,
            });
        }
        let n = limits.len();
        Ok(Some(Judge {
            limits,
            from: statistics_from(sc, b)?,
            signals,
            bounds: vec![None; n],
            largest: vec![(f64::NEG_INFINITY, f64::NAN); n],
            over: vec![0; n],
            n: 0,
            lost_at: vec![None; n],
            last: f64::NAN,
            stop_when_lost: v.stop_when_lost,
        }))
    }

    /// The verdict so far; `complete` whether the run reached its stop time.
    pub fn verdict(&self, complete: bool) -> Verdict {
        let mut limits = Vec::new();
        for (k, l) in self.limits.iter().enumerate() {
            let (limit, lost_limit, source) =
                self.bounds[k]
                    .clone()
                    .unwrap_or((f64::NAN, None, "not evaluated".into()));
            let (largest, at) = if self.n > 0 {
                self.largest[k]
            } else {
                (f64::NAN, f64::NAN)
            };
            let result = if self.lost_at[k].is_some() {
                "lost"
            } else if self.over[k] > 0 {
                "fail"
            } else if self.n == 0 {
                // Nothing judged: no pass to claim.
                "not judged"
            } else {
                "pass"
            };
            limits.push(LimitResult {
                name: l.spec.name.clone(),
                variable: l.spec.variable.clone(),
                unit: l.signal.var.unit.clone().unwrap_or_default(),
                limit,
                limit_source: source,
                lost_limit,
                largest,
                at,
                share_over: if self.n > 0 {
                    self.over[k] as f64 / self.n as f64
                } else {
                    f64::NAN
                },
                lost_at: self.lost_at[k],
                result: result.into(),
            });
        }
        let result = if limits.iter().any(|l| l.result == "lost") {
            "lost"
        } else if limits.iter().any(|l| l.result == "fail") {
            "fail"
        } else if !complete || self.n == 0 {
            "incomplete"
        } else {
            "pass"
        };
        Verdict {
            result: result.into(),
            from: self.from,
            to: self.last,
            limits,
        }
    }
}

/// The statistics window's start: `statistics_from`, checked against the run.
pub fn statistics_from(sc: &Scenario, b: &Built) -> Result<f64, String> {
    let start = b.stepping.start;
    let stop = b.stepping.stop();
    match sc.statistics_from {
        None => Ok(start),
        Some(t) if t.is_finite() && t >= start && t < stop => Ok(t),
        Some(t) => Err(format!(
            "{}: statistics_from = {t} s must be a finite time from start = {start} s to before stop = {stop} s",
            sc.file.display()
        )),
    }
}

/// Whether a sample at `t` counts for statistics that start at `from`
/// (to rounding: the tick time of `from` itself counts).
pub fn in_window(t: f64, from: f64) -> bool {
    t >= from - 1e-9 * from.abs().max(1.0)
}

fn resolve_bound(b: Bound, of: Option<(f64, &str)>) -> (f64, String) {
    match (b, of) {
        (Bound::Value(x), _) => (x, "given".into()),
        (Bound::Share(s), Some((v, name))) => (s * v, format!("{} % of {name} = {v}", 100.0 * s)),
        (Bound::Share(s), None) => (f64::NAN, format!("{} % of nothing", 100.0 * s)),
    }
}

impl Observer for Judge {
    fn stop(&self) -> Option<String> {
        if !self.stop_when_lost {
            return None;
        }
        self.limits
            .iter()
            .zip(&self.lost_at)
            .find_map(|(l, t)| t.map(|t| (l, t)))
            .map(|(l, t)| {
                format!(
                    "the verdict became lost at t = {t} s ({} beyond its lost bound; [verdict] stop_when_lost)",
                    l.spec.name
                )
            })
    }
    fn signals(&self) -> Vec<Signal> {
        self.signals.clone()
    }
    fn sample(&mut self, _tick: u64, t: f64, row: &[f64]) -> Result<(), String> {
        let mut c = 0;
        let in_window = in_window(t, self.from);
        if in_window {
            self.n += 1;
        }
        for (k, l) in self.limits.iter().enumerate() {
            let x = row[c];
            c += 1;
            let of = if l.of.is_some() {
                let v = row[c];
                c += 1;
                Some(v)
            } else {
                None
            };
            if self.bounds[k].is_none() {
                let o = of.zip(l.spec.of.as_deref());
                let (lim, src) = resolve_bound(l.max, o);
                let lost = l.lost.map(|b| resolve_bound(b, o).0);
                self.bounds[k] = Some((lim, lost, src));
            }
            let (lim, lost, _) = self.bounds[k].clone().unwrap();
            let y = if l.spec.absolute { x.abs() } else { x };
            if let Some(lb) = lost {
                // NaN is beyond every bound.
                if self.lost_at[k].is_none() && (y.is_nan() || y > lb) {
                    self.lost_at[k] = Some(t);
                }
            }
            if in_window {
                if y > self.largest[k].0 || y.is_nan() {
                    self.largest[k] = (y, t);
                }
                if y.is_nan() || y > lim {
                    self.over[k] += 1;
                }
            }
        }
        self.last = t;
        Ok(())
    }
}
