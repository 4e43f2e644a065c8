//! `dp-studies report`: the paper's question answered for a scenario —
//! does the ship keep station? Seeds of the full storm at the scenario's
//! depth, the same at other depths (the smallest that holds), the variant
//! at the paper's literal heading, and a Markdown report whose every number
//! traces to a case folder, with the command, seeds and versions behind it.

use dp_master::run::{run_scenario, Summary};
use dp_master::scenario::{Scenario, ValueSpec};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// What the report runs.
#[derive(Clone, Debug)]
pub struct ReportOptions {
    /// The scenario (situation A).
    pub scenario: PathBuf,
    /// The literal-heading variant, if any.
    pub variant: Option<PathBuf>,
    /// Output folder.
    pub out: PathBuf,
    /// Seeds 1..=seeds.
    pub seeds: u64,
    /// Length of each storm, s.
    pub duration: f64,
    /// Water depths of the depth study, m.
    pub depths: Vec<f64>,
    /// Parallel runs.
    pub jobs: usize,
    /// Run the convergence study (plant step 0.05 s, 200, 800, 1600 and
    /// 3200 wave components, seeds N+1..2N).
    pub convergence: bool,
    /// Seeds of the failure study (0: none).
    pub failure_seeds: u64,
    /// Headings of the heading sweep, deg (each warm-started at its own
    /// equilibrium), and the seeds each runs.
    pub headings: Vec<f64>,
    /// Seeds per heading of the sweep.
    pub heading_seeds: u64,
    /// Seeds per variant of the design-parameter study (0: none).
    pub design_seeds: u64,
    /// Seeds per end of each estimate's range in the sensitivity study
    /// (0: none).
    pub sensitivity_seeds: u64,
    /// Seeds per candidate of the tuning search (0: none); the chosen
    /// tuning is confirmed on seeds N+1..2N.
    pub tuning_seeds: u64,
    /// A second controller FMU (the modern one) run on the same storms
    /// (situation A, the depths, the headings, the failures, the events)
    /// in the controller instance's place, and compared (none: no
    /// comparison).
    pub compare: Option<PathBuf>,
    /// Scenarios of events (an acoustic dropout, a wind-sensor failure)
    /// run with both controllers on the failure study's seeds.
    pub events: Vec<PathBuf>,
}

impl ReportOptions {
    /// The options checked before anything runs: at least one seed, a
    /// positive duration, positive finite depths, finite headings, and as
    /// many cases as a run can hold.
    pub fn check(&self) -> Result<(), String> {
        if self.seeds == 0 {
            return Err("report: --seeds 0; the answer needs at least one seed".into());
        }
        if !(self.duration.is_finite() && self.duration > 0.0) {
            return Err(format!(
                "report: --hours {}; expected a positive number",
                self.duration / 3600.0
            ));
        }
        if let Some(d) = self.depths.iter().find(|d| !(d.is_finite() && **d > 0.0)) {
            return Err(format!(
                "report: --depths {d}; expected positive depths in metres"
            ));
        }
        if let Some(h) = self.headings.iter().find(|h| !h.is_finite()) {
            return Err(format!(
                "report: --headings {h}; expected finite headings in degrees"
            ));
        }
        // Per seed at most: situation A, depths, convergence and failures,
        // headings, design variants and the sensitivity's two ends of its
        // estimates (the data set has 17).
        let per_seed = (1 + self.depths.len() as u64 + 7 + self.headings.len() as u64) * 2
            + 64
            + 40
            + 40
            + 2 * self.events.len() as u64;
        if self.seeds.saturating_mul(per_seed) > dp_master::campaign::MAX_CASES as u64 {
            return Err(format!(
                "report: --seeds {} gives more than {} runs (the campaign limit)",
                self.seeds,
                dp_master::campaign::MAX_CASES
            ));
        }
        Ok(())
    }
}

/// One variant of the design-parameter study.
pub struct Design {
    /// What changes.
    pub label: String,
    set: Vec<(String, ValueSpec)>,
    steps: Vec<(String, u64)>,
}

/// The design-parameter variants, scaled from the controller FMU's own
/// defaults (its model description's start values): position bandwidth
/// (K ∝ ω_n², τ_i and τ_d ∝ 1/ω_n, all zones), integral and derivative
/// times, zone boundaries, feed-forward and its filter, heading priority,
/// the wave filter, the sampling period, the gust spectrum.
fn design_variants(
    base: &Scenario,
    fmus: &[std::sync::Arc<fmi2_import::Fmu>],
) -> Result<Vec<Design>, String> {
    let ci = base
        .system
        .instances
        .iter()
        .position(|i| i.name == "controller")
        .ok_or("the scenario has no instance \"controller\"")?;
    let md = &fmus[ci].md;
    let start = |n: &str| -> Result<f64, String> {
        md.variable(n)
            .and_then(|v| v.start.as_deref())
            .and_then(|s| s.parse().ok())
            .ok_or_else(|| format!("controller: no numeric start value for {n}"))
    };
    let scaled = |names: &[&str], f: f64| -> Result<Vec<(String, ValueSpec)>, String> {
        names
            .iter()
            .map(|n| {
                Ok((
                    format!("controller.{n}"),
                    ValueSpec::Num(start(n)? * f, None),
                ))
            })
            .collect()
    };
    let xy =
        |p: &str| -> Vec<String> { ["x", "y"].iter().map(|c| format!("pid.{c}.{p}")).collect() };
    let k_names: Vec<String> = xy("k_a").into_iter().chain(xy("k_c")).collect();
    let ti_names: Vec<String> = xy("ti_a")
        .into_iter()
        .chain(["pid.psi.ti".to_string()])
        .collect();
    let td_names: Vec<String> = xy("td_a")
        .into_iter()
        .chain(xy("td_b"))
        .chain(xy("td_c"))
        .chain(["pid.psi.td".to_string()])
        .collect();
    fn refs(v: &[String]) -> Vec<&str> {
        v.iter().map(String::as_str).collect()
    }
    let mut out = Vec::new();
    for r in [0.8, 1.25, 1.5] {
        let mut set = scaled(&refs(&k_names), r * r)?;
        set.extend(scaled(&refs(&xy("ti_a")), 1.0 / r)?);
        set.extend(scaled(
            &refs(
                &xy("td_a")
                    .into_iter()
                    .chain(xy("td_b"))
                    .chain(xy("td_c"))
                    .collect::<Vec<_>>(),
            ),
            1.0 / r,
        )?);
        out.push(Design {
            label: format!("position bandwidth × {r} (surge and sway ω_n)"),
            set,
            steps: vec![],
        });
    }
    for f in [0.5, 2.0] {
        out.push(Design {
            label: format!("integral times × {f}"),
            set: scaled(&refs(&ti_names), f)?,
            steps: vec![],
        });
    }
    for f in [0.7, 1.4] {
        out.push(Design {
            label: format!("derivative times × {f}"),
            set: scaled(&refs(&td_names), f)?,
            steps: vec![],
        });
    }
    for f in [0.5, 2.0] {
        out.push(Design {
            label: format!("zone boundaries × {f}"),
            set: scaled(&["zone.x_a", "zone.x_b", "zone.y_a", "zone.y_b"], f)?,
            steps: vec![],
        });
    }
    let flag = |label: &str, n: &str, b: bool| Design {
        label: label.into(),
        set: vec![(format!("controller.{n}"), ValueSpec::Bool(b))],
        steps: vec![],
    };
    out.push(flag("wind feed-forward off", "ff.on", false));
    out.push(flag(
        "feed-forward without its wind filter",
        "ff.filter",
        false,
    ));
    out.push(flag("heading priority off", "hp.on", false));
    out.push(flag("wave filter bypassed", "filter.bypass", true));
    out.push(Design {
        label: "sampling period 1.0 s".into(),
        set: vec![("controller.ctrl.period".into(), ValueSpec::Num(1.0, None))],
        steps: vec![("controller".into(), 10)],
    });
    for g in ["harris", "npd"] {
        out.push(Design {
            label: format!("gust spectrum {g}"),
            set: vec![("plant.env.gust_spectrum".into(), ValueSpec::Text(g.into()))],
            steps: vec![],
        });
    }
    Ok(out)
}

/// The failures studied: one unit of each kind, and each whole group.
const FAILURES: [(&str, &[&str]); 6] = [
    ("prop_1", &["prop_1"]),
    ("bow_1", &["bow_1"]),
    ("stern_1", &["stern_1"]),
    ("props", &["prop_1", "prop_2"]),
    ("bow", &["bow_1", "bow_2", "bow_3"]),
    ("stern", &["stern_1", "stern_2"]),
];

/// One run of the report.
#[derive(Clone, Debug)]
struct Case {
    name: String,
    scenario: PathBuf,
    seed: u64,
    depth: Option<f64>,
    plots: bool,
    /// Further values ("plant.sim.dt" = 0.05).
    set: Vec<(String, ValueSpec)>,
    /// Units lost at this time (plant and controller both told: the DP
    /// system detects a failed propulsor).
    failure: Option<(f64, Vec<String>)>,
    /// Instance steps to change (instance, multiple of the base step).
    steps: Vec<(String, u64)>,
    /// Another controller FMU in the controller instance's place.
    controller: Option<PathBuf>,
    /// The scenario's headlines kept (None: all of them).
    headlines: Option<Vec<String>>,
}

impl Case {
    /// A case of `scenario` with `seed` and nothing changed.
    fn new(name: String, scenario: &Path, seed: u64) -> Case {
        Case {
            name,
            scenario: scenario.to_path_buf(),
            seed,
            depth: None,
            plots: false,
            set: vec![],
            failure: None,
            steps: vec![],
            controller: None,
            headlines: None,
        }
    }
}

/// A finished case.
struct Done {
    case: Case,
    summary: Summary,
}

fn run_case(c: &Case, o: &ReportOptions) -> Result<Summary, String> {
    let mut sc = Scenario::load(&c.scenario)?;
    sc.system.stop = sc.system.start + o.duration;
    sc.record.variables = Some(EXCURSION_SIGNALS.iter().map(|s| s.to_string()).collect());
    if !c.plots {
        sc.plots.clear();
    }
    let mut over = vec![(
        "plant.seed".to_string(),
        ValueSpec::Num(c.seed as f64, None),
    )];
    if let Some(d) = c.depth {
        over.push(("plant.site.water_depth".into(), ValueSpec::Num(d, None)));
    }
    over.extend(c.set.iter().cloned());
    for (inst, step) in &c.steps {
        for i in sc.system.instances.iter_mut().filter(|i| &i.name == inst) {
            i.step = *step;
        }
    }
    if let Some(f) = &c.controller {
        for i in sc
            .system
            .instances
            .iter_mut()
            .filter(|i| i.name == "controller")
        {
            i.fmu = f.clone();
        }
    }
    if let Some(keep) = &c.headlines {
        sc.headlines.retain(|h| keep.contains(&h.name));
    }
    // An event scenario's events keep their spacing, moved so that the
    // first falls at mid-storm (where the failure study fails its units).
    if c.name.contains("ev-") {
        if let Some(t0) = sc.events.iter().map(|e| e.0).reduce(f64::min) {
            let mid = sc.system.start + (o.duration / 2.0 / 0.5).round() * 0.5;
            for e in sc.events.iter_mut() {
                e.0 += mid - t0;
            }
        }
    }
    if let Some((t, units)) = &c.failure {
        for u in units {
            for inst in ["plant", "controller"] {
                sc.events
                    .push((*t, format!("{inst}.avail.{u}"), ValueSpec::Bool(false)));
            }
        }
    }
    let dir = o.out.join("cases").join(&c.name);
    // The scenario's own plots (figure 31 and the footprint with the
    // verdict's limit circle) when the case keeps them.
    let r = run_scenario(&sc, &over, &dir)?;
    Ok(r.summary)
}

/// Mean of a headline figure over cases.
fn mean_fig(rows: &[&Done], key: &str) -> f64 {
    rows.iter().map(|d| fig(&d.summary, key)).sum::<f64>() / rows.len().max(1) as f64
}

/// Largest value of a headline figure over cases.
fn worst_fig(rows: &[&Done], key: &str) -> f64 {
    rows.iter()
        .map(|d| fig(&d.summary, key))
        .fold(f64::NEG_INFINITY, f64::max)
}

fn fig(s: &Summary, key: &str) -> f64 {
    s.headline.get(key).copied().unwrap_or(f64::NAN)
}

fn verdict(s: &Summary) -> String {
    match (&s.error, &s.verdict) {
        (Some(e), _) => format!("error: {e}"),
        (None, Some(v)) => v.result.clone(),
        (None, None) => "no criteria".into(),
    }
}

/// The storm's cases: situation A per seed, the literal heading, the other
/// depths, the convergence variants, the failures.
fn storm_cases(o: &ReportOptions, depth0: f64, base: &Scenario) -> Vec<Case> {
    let mut cases = Vec::new();
    for seed in 1..=o.seeds {
        cases.push(Case {
            plots: seed == 1,
            ..Case::new(format!("a-seed{seed:02}"), &o.scenario, seed)
        });
    }
    if let Some(v) = &o.variant {
        for seed in 1..=o.seeds {
            cases.push(Case {
                plots: seed == 1,
                ..Case::new(format!("heading0-seed{seed:02}"), v, seed)
            });
        }
    }
    for &d in o.depths.iter().filter(|d| (**d - depth0).abs() > 1e-9) {
        for seed in 1..=o.seeds {
            cases.push(Case {
                depth: Some(d),
                ..Case::new(format!("depth{d:.0}-seed{seed:02}"), &o.scenario, seed)
            });
        }
    }
    if o.convergence {
        let variants: [(&str, &str, f64); 5] = [
            ("dt005", "plant.sim.dt", 0.05),
            ("comp200", "plant.env.wave_components", 200.0),
            ("comp800", "plant.env.wave_components", 800.0),
            ("comp1600", "plant.env.wave_components", 1600.0),
            ("comp3200", "plant.env.wave_components", 3200.0),
        ];
        // Both halves of the seeds, so an effect of a variant can be told
        // from the sampling of its sea: a real one repeats on other seeds.
        for (tag, var, x) in variants {
            for seed in 1..=2 * o.seeds {
                cases.push(Case {
                    set: vec![(var.to_string(), ValueSpec::Num(x, None))],
                    ..Case::new(format!("conv-{tag}-seed{seed:02}"), &o.scenario, seed)
                });
            }
        }
        for seed in o.seeds + 1..=2 * o.seeds {
            cases.push(Case::new(format!("a-seed{seed:02}"), &o.scenario, seed));
        }
    }
    let t_fail = base.system.start + (o.duration / 2.0 / 0.5).round() * 0.5;
    for (tag, units) in FAILURES {
        for seed in 1..=o.failure_seeds.min(o.seeds) {
            cases.push(Case {
                failure: Some((t_fail, units.iter().map(|u| u.to_string()).collect())),
                ..Case::new(format!("fail-{tag}-seed{seed:02}"), &o.scenario, seed)
            });
        }
    }
    cases
}

/// The compared controller's twins of the storms (situation A's seeds, the
/// depths, the literal heading, the heading sweep, the failures: the same
/// case with the other FMU, named "m-…"), and the event scenarios with
/// both controllers ("ev-…" the paper's, "m-ev-…" the other).
fn compared_cases(o: &ReportOptions, base: &Scenario, cases: &mut Vec<Case>) -> Result<(), String> {
    let Some(other) = &o.compare else {
        return Ok(());
    };
    let twin = |c: &Case| {
        (c.name.starts_with("a-") && c.seed <= o.seeds)
            || c.name.starts_with("depth")
            || c.name.starts_with("heading")
            || c.name.starts_with("fail-")
    };
    let twins: Vec<Case> = cases
        .iter()
        .filter(|c| twin(c))
        .map(|c| Case {
            name: format!("m-{}", c.name),
            controller: Some(other.clone()),
            plots: c.plots && c.name.starts_with("a-"),
            ..c.clone()
        })
        .collect();
    cases.extend(twins);
    let paper = base
        .system
        .instances
        .iter()
        .find(|i| i.name == "controller")
        .map(|i| i.fmu.clone())
        .ok_or_else(|| format!("{}: no instance \"controller\"", o.scenario.display()))?;
    for e in &o.events {
        let stem = e.file_stem().map_or("event".into(), |s| {
            s.to_string_lossy().replace("storm-", "")
        });
        for (prefix, fmu) in [("ev", &paper), ("m-ev", other)] {
            let keep = headlines_of(e, fmu)?;
            for seed in 1..=o.failure_seeds.min(o.seeds) {
                cases.push(Case {
                    controller: Some(fmu.clone()),
                    headlines: Some(keep.clone()),
                    ..Case::new(format!("{prefix}-{stem}-seed{seed:02}"), e, seed)
                });
            }
        }
    }
    Ok(())
}

/// The headlines of `scenario` that resolve with `fmu` as its controller:
/// an event scenario's dead-reckoning share has no variable in the paper's
/// controller (read once per scenario and FMU, not per run).
fn headlines_of(scenario: &Path, fmu: &Path) -> Result<Vec<String>, String> {
    let mut sc = Scenario::load(scenario)?;
    let k = sc
        .system
        .instances
        .iter()
        .position(|i| i.name == "controller")
        .ok_or_else(|| format!("{}: no instance \"controller\"", scenario.display()))?;
    sc.system.instances[k].fmu = fmu.to_path_buf();
    let md = dp_master::scenario::load_fmus(&sc)?;
    let vars = &md[k].md.variables;
    Ok(sc
        .headlines
        .iter()
        .filter(|h| {
            h.variable
                .strip_prefix("controller.")
                .is_none_or(|v| vars.iter().any(|x| x.name == v))
        })
        .map(|h| h.name.clone())
        .collect())
}

/// Run the cases on `o.jobs` threads; every case's summary, or the failures.
fn run_cases(cases: &[Case], o: &ReportOptions) -> Result<Vec<Done>, String> {
    let results = crate::parallel_map(cases.to_vec(), o.jobs, |c| {
        let r = run_case(&c, o);
        (c, r)
    });
    let mut done = Vec::new();
    let mut errors = Vec::new();
    for (c, r) in results {
        match r {
            Ok(summary) => done.push(Done { case: c, summary }),
            Err(e) => errors.push(format!("{}: {e}", c.name)),
        }
    }
    if !errors.is_empty() {
        return Err(format!("report cases failed:\n{}", errors.join("\n")));
    }
    Ok(done)
}

/// Run everything and write `report.md`; returns its path.
pub fn report(o: &ReportOptions) -> Result<PathBuf, String> {
    o.check()?;
    let t0 = std::time::Instant::now();
    std::fs::create_dir_all(&o.out).map_err(|e| format!("{}: {e}", o.out.display()))?;
    let base = Scenario::load(&o.scenario)?;
    let fmus = dp_master::scenario::load_fmus(&base)?;
    let guids: Vec<String> = fmus
        .iter()
        .zip(&base.system.instances)
        .map(|(f, i)| format!("{} = {} {}", i.name, f.md.model_identifier, f.md.guid))
        .collect();
    let depth0 = base
        .system
        .instances
        .iter()
        .find(|i| i.name == "plant")
        .and_then(|i| i.values.iter().find(|(k, _)| k == "site.water_depth"))
        .and_then(|(_, v)| match v {
            ValueSpec::Num(x, _) => Some(*x),
            _ => None,
        })
        .unwrap_or(100.0);
    let mut cases = storm_cases(o, depth0, &base);
    let mut equilibria = Vec::new();
    for &h in &o.headings {
        let heading = vec![
            (
                "plant.init.heading".to_string(),
                ValueSpec::Num(h, Some("deg".into())),
            ),
            (
                "controller.ref.heading".to_string(),
                ValueSpec::Num(h, Some("deg".into())),
            ),
        ];
        let w = crate::warm_start_with(&o.scenario, &Default::default(), &heading)?;
        let mut set = heading.clone();
        set.extend(w.overrides("plant", "controller"));
        for seed in 1..=o.heading_seeds.min(o.seeds) {
            cases.push(Case {
                set: set.clone(),
                ..Case::new(format!("heading{h:+04.0}-seed{seed:02}"), &o.scenario, seed)
            });
        }
        equilibria.push((h, w));
    }
    compared_cases(o, &base, &mut cases)?;
    // The in-process models of situation A: its equilibrium's utilisation
    // and the loop analysis (mean weather: gusts off).
    let models = crate::models::from_scenario(
        &o.scenario,
        &[("plant.env.wind_gusts".into(), ValueSpec::Bool(false))],
        "plant",
        "controller",
    )?;
    let loops = crate::loop_analysis::analyse(&models)?;
    for ch in [
        crate::loop_analysis::Channel::X,
        crate::loop_analysis::Channel::Y,
        crate::loop_analysis::Channel::Psi,
    ] {
        crate::loop_analysis::write_plots(&loops, ch, &o.out)?;
    }
    let designs = if o.design_seeds > 0 {
        design_variants(&base, &fmus)?
    } else {
        vec![]
    };
    for (k, d) in designs.iter().enumerate() {
        for seed in 1..=o.design_seeds.min(o.seeds) {
            cases.push(Case {
                set: d.set.clone(),
                steps: d.steps.clone(),
                ..Case::new(format!("design{k:02}-seed{seed:02}"), &o.scenario, seed)
            });
        }
    }
    let sensitivity = sensitivity_cases(o, &base, &fmus, &mut cases)?;
    let candidates = if o.tuning_seeds > 0 {
        crate::tuning::candidates(&o.scenario, crate::tuning::Required::default())?
    } else {
        vec![]
    };
    for (k, c) in candidates.iter().enumerate().filter(|(_, c)| c.phase_only) {
        for seed in 1..=o.tuning_seeds.min(o.seeds) {
            cases.push(Case {
                set: c.set.clone(),
                ..Case::new(format!("tune{k:02}-seed{seed:02}"), &o.scenario, seed)
            });
        }
    }
    let done = run_cases(&cases, o)?;
    // The compared controller's runs (and both controllers' event runs)
    // apart: every other section reads the scenario's controller only.
    let (mut compared, mut done): (Vec<Done>, Vec<Done>) =
        done.into_iter().partition(|d| d.case.controller.is_some());
    let (chosen, fast) = tuning_confirmation(o, &candidates, &mut done)?;
    done.sort_by(|a, b| a.case.name.cmp(&b.case.name));
    compared.sort_by(|a, b| a.case.name.cmp(&b.case.name));
    write_report(
        o,
        &Findings {
            depth0,
            done: &done,
            compared: &compared,
            wall: t0.elapsed().as_secs_f64(),
            guids: &guids,
            equilibria: &equilibria,
            designs: &designs,
            sensitivity: &sensitivity,
            tuning: (&candidates, chosen, fast),
            models: &models,
            loops: &loops,
        },
    )
}

/// The sensitivity study's variants (none without `sensitivity_seeds`)
/// and their cases, added to `cases`.
#[allow(clippy::type_complexity)]
fn sensitivity_cases(
    o: &ReportOptions,
    base: &Scenario,
    fmus: &[std::sync::Arc<fmi2_import::Fmu>],
    cases: &mut Vec<Case>,
) -> Result<
    (
        Vec<crate::sensitivity::Estimate>,
        Vec<crate::sensitivity::Variant>,
    ),
    String,
> {
    let sensitivity = if o.sensitivity_seeds > 0 {
        let pi = base
            .system
            .instances
            .iter()
            .position(|i| i.name == "plant")
            .ok_or("the scenario has no instance \"plant\"")?;
        let data = base.system.instances[pi]
            .values
            .iter()
            .find(|(k, _)| k == "vessel.data")
            .and_then(|(_, v)| match v {
                ValueSpec::Text(s) => Some(s.clone()),
                _ => None,
            })
            .or_else(|| {
                fmus[pi]
                    .md
                    .variable("vessel.data")
                    .and_then(|v| v.start.clone())
            })
            .ok_or("plant: no value for vessel.data")?;
        crate::sensitivity::prepare(&o.scenario, &fmus[pi].dir, &data, &o.out, o.jobs)?
    } else {
        (vec![], vec![])
    };
    for v in &sensitivity.1 {
        for seed in 1..=o.sensitivity_seeds.min(o.seeds) {
            cases.push(Case {
                set: v.set.clone(),
                ..Case::new(
                    format!(
                        "{}-seed{seed:02}",
                        crate::sensitivity::tag(v.estimate, v.high)
                    ),
                    &o.scenario,
                    seed,
                )
            });
        }
    }
    Ok(sensitivity)
}

/// The tuning's confirmation on seeds not used to choose it: the chosen
/// candidate, the data set's default and the best on the phase margins
/// alone, run on seeds N+1..2N (added to `done`). Returns the chosen and
/// the phase-margin-only candidates.
fn tuning_confirmation(
    o: &ReportOptions,
    candidates: &[crate::tuning::Candidate],
    done: &mut Vec<Done>,
) -> Result<(Option<usize>, Option<usize>), String> {
    let chosen = choose_tuning(candidates, done, |c| c.feasible);
    let fast = choose_tuning(candidates, done, |c| c.phase_only).filter(|k| Some(*k) != chosen);
    if let Some(best) = chosen {
        let default = candidates.iter().position(|c| c.is_default());
        let mut more = Vec::new();
        for seed in o.seeds + 1..=2 * o.seeds {
            for (tag, k) in [("best", Some(best)), ("default", default), ("fast", fast)] {
                if let Some(k) = k.filter(|k| Some(*k) != default || tag == "default") {
                    more.push(Case {
                        set: candidates[k].set.clone(),
                        ..Case::new(format!("tune-{tag}-seed{seed:02}"), &o.scenario, seed)
                    });
                }
            }
            let name = format!("a-seed{seed:02}");
            if !done.iter().any(|d| d.case.name == name) {
                more.push(Case::new(name, &o.scenario, seed));
            }
        }
        done.extend(run_cases(&more, o)?);
    }
    Ok((chosen, fast))
}

/// The design-parameter study as a dot chart: one row per variant, the
/// seeds' largest radial errors as dots, their mean as a bar, the limit
/// dashed.
fn design_plot(groups: &[(String, Vec<&Done>)], limit: f64) -> dp_plot::Dots {
    let rows: Vec<(String, Vec<f64>)> = groups
        .iter()
        .map(|(label, rows)| {
            let v = rows
                .iter()
                .map(|d| fig(&d.summary, "largest radial error [m]"))
                .collect();
            (label.clone(), v)
        })
        .collect();
    let hi = rows
        .iter()
        .flat_map(|r| r.1.iter())
        .copied()
        .filter(|x| x.is_finite())
        .fold(limit, f64::max);
    // The axis ends at the next 5 m above the largest (capped: lost runs
    // are drawn at the edge with their value written).
    let x_max = ((hi.min(4.0 * limit) / 5.0).ceil() * 5.0).max(5.0);
    dp_plot::Dots {
        title: "Design parameters: largest radial error per seed".into(),
        x_label: "largest radial error over the storm [m]".into(),
        rows,
        limit: Some((limit, format!("limit {limit:.1} m"))),
        x_max,
    }
}

/// Share of each group's effective thrust (nominal at full pitch less the
/// loss the allocation allows for) that a pitch per unit gives: the
/// thrust–pitch relation of the vessel data at |P/D|, the largest unit of
/// the group. Groups: propellers, bow, stern.
fn utilisation(m: &crate::models::Models, pitch: &dyn Fn(&str) -> f64) -> [f64; 3] {
    let v = &m.plant.vessel;
    let mut u = [0.0f64; 3];
    for un in &v.propulsor {
        let g = if un.name.starts_with("bow") {
            1
        } else if un.name.starts_with("stern") {
            2
        } else {
            0
        };
        let f = dp_plant::data::interp(
            &v.propulsion.pd,
            &v.propulsion.thrust_fraction,
            pitch(&un.name).abs() / un.pd_max,
        );
        u[g] = u[g].max(f);
    }
    u
}

fn table(out: &mut String, rows: &[&Done]) {
    let _ = writeln!(out, "| case | seed | largest R [m] | mean R [m] | over limit | bow sat. | stern sat. | props sat. | mean power [kW] | verdict |");
    let _ = writeln!(out, "|---|---|---|---|---|---|---|---|---|---|");
    for d in rows {
        let s = &d.summary;
        let over = s
            .verdict
            .as_ref()
            .and_then(|v| v.limits.first())
            .map_or(f64::NAN, |l| l.share_over);
        let _ = writeln!(
            out,
            "| [{0}](cases/{0}/summary.json) | {1} | {2:.2} | {3:.2} | {4:.1} % | {5:.1} % | {6:.1} % | {7:.1} % | {8:.0} | {9} |",
            d.case.name,
            d.case.seed,
            fig(s, "largest radial error [m]"),
            fig(s, "mean radial error [m]"),
            100.0 * over,
            100.0 * fig(s, "share of time bow group saturated"),
            100.0 * fig(s, "share of time stern group saturated"),
            100.0 * fig(s, "share of time propellers saturated"),
            fig(s, "mean power [kW]"),
            verdict(s)
        );
    }
}

/// What each case records: the radial error and the position (figure 31's
/// first channel, the footprint), and what the excursion anatomy reads:
/// heading, the slowly varying surge drift, the wind speed, the groups'
/// saturation.
const EXCURSION_SIGNALS: [&str; 9] = [
    "plant.ship.radial_error",
    "plant.ship.north",
    "plant.ship.east",
    "plant.ship.heading",
    "plant.load.drift_x",
    "plant.wind.speed",
    "controller.sat.prop",
    "controller.sat.bow",
    "controller.sat.stern",
];

/// One storm's largest excursion and what came before it.
struct Excursion {
    seed: u64,
    t: f64,
    r: f64,
    /// Position in ship axes at the peak (x forward, y starboard), m.
    x: f64,
    y: f64,
    /// Slowly varying surge drift: its mean over the 120 s before the
    /// peak and over the whole storm, N.
    drift_before: f64,
    drift_mean: f64,
    /// The largest wind speed in the 120 s before, m/s.
    wind_max: f64,
    /// Share of the 120 s before with each group saturated.
    sat: [f64; 3],
    /// Share of the final rise (from the last sample under `half` to the
    /// peak) with each group saturated, and its length, s.
    sat_rise: [f64; 3],
    rise_s: f64,
}

fn excursion(d: &Done, dir: &Path, half: f64) -> Option<Excursion> {
    let c = crate::results_columns(dir)?;
    let (t, r) = (c.get("time")?, c.get("plant.ship.radial_error")?);
    let k = (0..r.len()).max_by(|a, b| r[*a].total_cmp(&r[*b]))?;
    let (n, e, psi) = (
        c.get("plant.ship.north")?[k],
        c.get("plant.ship.east")?[k],
        c.get("plant.ship.heading")?[k],
    );
    let before: Vec<usize> = (0..=k).filter(|&i| t[i] >= t[k] - 120.0).collect();
    let mean_of = |name: &str, idx: &[usize]| -> Option<f64> {
        let v = c.get(name)?;
        Some(idx.iter().map(|&i| v[i]).sum::<f64>() / idx.len().max(1) as f64)
    };
    let all: Vec<usize> = (0..t.len()).collect();
    let start = (0..=k).rev().find(|&i| r[i] < half).unwrap_or(0);
    let rise: Vec<usize> = (start..=k).collect();
    let wind = c.get("plant.wind.speed")?;
    Some(Excursion {
        seed: d.case.seed,
        t: t[k],
        r: r[k],
        x: n * psi.cos() + e * psi.sin(),
        y: -n * psi.sin() + e * psi.cos(),
        drift_before: mean_of("plant.load.drift_x", &before)?,
        drift_mean: mean_of("plant.load.drift_x", &all)?,
        wind_max: before
            .iter()
            .map(|&i| wind[i])
            .fold(f64::NEG_INFINITY, f64::max),
        sat: [
            mean_of("controller.sat.prop", &before)?,
            mean_of("controller.sat.bow", &before)?,
            mean_of("controller.sat.stern", &before)?,
        ],
        sat_rise: [
            mean_of("controller.sat.prop", &rise)?,
            mean_of("controller.sat.bow", &rise)?,
            mean_of("controller.sat.stern", &rise)?,
        ],
        rise_s: t[k] - t[start],
    })
}

/// The anatomy of each storm's largest excursion: where it went, what the
/// drift and the wind did in the two minutes before, which groups
/// saturated; the sentence on its axis counts the table's rows.
fn excursions(r: &mut String, rows: &[&Done], o: &ReportOptions, limit: f64) -> Result<(), String> {
    let ex: Vec<Excursion> = rows
        .iter()
        .filter_map(|d| excursion(d, &o.out.join("cases").join(&d.case.name), 0.5 * limit))
        .collect();
    if ex.is_empty() {
        return Ok(());
    }
    let _ = writeln!(r, "\n### The largest excursions\n\nEach storm's largest radial error: when, where in ship axes (x forward, y to starboard), the slowly varying surge drift over the 120 s before it against its storm mean, the largest wind speed in those 120 s, and the share of them each group was saturated.\n");
    let _ = writeln!(r, "| seed | t [s] | R [m] | x [m] | y [m] | surge drift, 120 s before [kN] | storm mean [kN] | wind max [m/s] | props sat. | bow sat. | stern sat. |\n|---|---|---|---|---|---|---|---|---|---|---|");
    for e in &ex {
        let _ = writeln!(
            r,
            "| {} | {:.0} | {:.2} | {:.2} | {:.2} | {:.0} | {:.0} | {:.1} | {:.0} % | {:.0} % | {:.0} % |",
            e.seed,
            e.t,
            e.r,
            e.x,
            e.y,
            e.drift_before / 1e3,
            e.drift_mean / 1e3,
            e.wind_max,
            100.0 * e.sat[0],
            100.0 * e.sat[1],
            100.0 * e.sat[2]
        );
    }
    let n = ex.len();
    let surge = ex.iter().filter(|e| e.x.abs() > e.y.abs()).count();
    let aft = ex
        .iter()
        .filter(|e| e.x.abs() > e.y.abs() && e.x < 0.0)
        .count();
    let gusty = ex
        .iter()
        .filter(|e| e.drift_before.abs() > e.drift_mean.abs())
        .count();
    let _ = writeln!(
        r,
        "\nRead off this table: the largest excursion is mainly along x (surge) in {surge} of {n} storms ({aft} of them aft), and in {gusty} of {n} the surge drift of the two minutes before exceeded its storm mean (a wave group).\n"
    );
    // The worst storm's excursion with its drivers.
    let worst = ex.iter().max_by(|a, b| a.r.total_cmp(&b.r)).unwrap();
    let d = rows.iter().find(|d| d.case.seed == worst.seed).unwrap();
    if let Some(c) = crate::results_columns(&o.out.join("cases").join(&d.case.name)) {
        let t = &c["time"];
        let idx: Vec<usize> = (0..t.len())
            .filter(|&i| t[i] >= worst.t - 300.0 && t[i] <= worst.t + 60.0)
            .collect();
        let pick = |name: &str, f: f64| idx.iter().map(|&i| c[name][i] * f).collect::<Vec<f64>>();
        let ch = |label: &str, unit: &str, values: Vec<f64>| dp_plot::Channel {
            label: label.into(),
            unit: unit.into(),
            values,
        };
        let path = o.out.join("excursion.svg");
        dp_plot::stacked(
            &path,
            &format!(
                "The largest excursion (seed {}) and its drivers",
                worst.seed
            ),
            &idx.iter().map(|&i| t[i]).collect::<Vec<f64>>(),
            &[
                ch("R", "m", pick("plant.ship.radial_error", 1.0)),
                ch("surge drift", "kN", pick("plant.load.drift_x", 1e-3)),
                ch("wind speed", "m/s", pick("plant.wind.speed", 1.0)),
                ch("props saturated", "", pick("controller.sat.prop", 1.0)),
                ch("stern saturated", "", pick("controller.sat.stern", 1.0)),
            ],
        )?;
        let _ = writeln!(r, "The worst storm's excursion with its drivers, 300 s before to 60 s after: [excursion.svg](excursion.svg).\n");
    }
    Ok(())
}

/// After the failure time: the largest radial error and when it first
/// passed `limit` (from the case's results.csv).
fn after_failure(dir: &Path, t_f: f64, limit: f64) -> Option<(f64, Option<f64>)> {
    let text = std::fs::read_to_string(dir.join("results.csv")).ok()?;
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next()?.split(',').collect();
    let k = head
        .iter()
        .position(|h| h.trim_matches('"') == "plant.ship.radial_error")?;
    let mut worst = f64::NEG_INFINITY;
    let mut first = None;
    for l in lines {
        let v: Vec<f64> = l
            .split(',')
            .map(|x| x.parse().unwrap_or(f64::NAN))
            .collect();
        let (t, x) = (v[0], *v.get(k)?);
        if t >= t_f {
            worst = worst.max(x);
            if first.is_none() && x > limit {
                first = Some(t);
            }
        }
    }
    Some((worst, first))
}

fn git_commit() -> String {
    git_commit_in(Path::new("."))
}

/// The commit of the git work tree at `dir`, marked when tracked files
/// differ from it.
fn git_commit_in(dir: &Path) -> String {
    let git = |args: &[&str]| {
        std::process::Command::new("git")
            .arg("-C")
            .arg(dir)
            .args(args)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
    };
    let Some(head) = git(&["rev-parse", "--short", "HEAD"]) else {
        return "unknown".into();
    };
    // A report made from changed sources must not name the commit alone.
    match git(&["status", "--porcelain", "--untracked-files=no"]) {
        Some(changes) if changes.is_empty() => head,
        Some(_) => format!("{head} with uncommitted changes"),
        None => format!("{head} (whether the tree had changes is unknown)"),
    }
}

/// What the report is written from.
struct Findings<'a> {
    depth0: f64,
    done: &'a [Done],
    /// The compared controller's runs and the event runs.
    compared: &'a [Done],
    wall: f64,
    guids: &'a [String],
    equilibria: &'a [(f64, crate::WarmStart)],
    designs: &'a [Design],
    sensitivity: &'a (
        Vec<crate::sensitivity::Estimate>,
        Vec<crate::sensitivity::Variant>,
    ),
    models: &'a crate::models::Models,
    loops: &'a [crate::loop_analysis::Case],
    /// The tuning search's candidates, the chosen one's index, and the one
    /// the search would choose with the phase margins only.
    tuning: (&'a [crate::tuning::Candidate], Option<usize>, Option<usize>),
}

/// The runs each section reads: situation A at the scenario's depth (the
/// first `seeds`), and the paper's literal heading 0°.
struct Sets<'a> {
    a: Vec<&'a Done>,
    h0: Vec<&'a Done>,
}

/// How many of `v` pass.
fn pass_count(v: &[&Done]) -> usize {
    v.iter().filter(|d| verdict(&d.summary) == "pass").count()
}

/// The report, section by section (each a function named after it).
fn write_report(o: &ReportOptions, f: &Findings) -> Result<PathBuf, String> {
    let mut r = String::new();
    let sets = Sets {
        a: f.done
            .iter()
            .filter(|d| d.case.name.starts_with("a-") && d.case.seed <= o.seeds)
            .collect(),
        h0: f
            .done
            .iter()
            .filter(|d| d.case.name.starts_with("heading0-"))
            .collect(),
    };
    for section in [
        answer,
        situation_a,
        water_depth,
        literal_heading,
        heading,
        design_parameters,
        sensitivity,
        tuning,
        numerical_convergence,
        failure_consequence,
        modern_comparison,
        loop_analysis,
        sources,
    ] {
        section(&mut r, o, f, &sets)?;
    }
    let p = o.out.join("report.md");
    std::fs::write(&p, r).map_err(|e| format!("{}: {e}", p.display()))?;
    Ok(p)
}

/// The answer: the pass count at the scenario's depth and the equilibrium of the mean loads.
fn answer(r: &mut String, o: &ReportOptions, f: &Findings, sets: &Sets) -> Result<(), String> {
    let &Findings { depth0, models, .. } = f;
    let Sets { a, .. } = sets;
    let pass = pass_count;
    let _ = writeln!(r, "# Does the Pelican keep station in the storm?\n");
    let _ = writeln!(
        r,
        "Situation A of the paper (section 4.4, figure 31): `{}`, {} seeds of {} h each at {depth0} m water depth. \
         Criterion (stated in the scenario): the radial error of the CoG from the well-head, low- plus wave-frequency, \
         within 6 % of the water depth; beyond 25 % the position counts as lost.\n",
        o.scenario.display(),
        o.seeds,
        o.duration / 3600.0
    );
    let _ = writeln!(
        r,
        "**Answer: {} seeds keep station** (verdict `pass`; the interval is Wilson's, for the share of storms that keep station); the largest radial error over all seeds is {:.2} m against a limit of {:.2} m.\n",
        crate::stats::count(pass(a) as u64, a.len() as u64),
        worst_fig(a, "largest radial error [m]"),
        0.06 * depth0
    );
    extremes(r, a, 0.06 * depth0, o.duration);
    {
        let st = &models.plant_state;
        let names = models.plant.vessel.unit_names();
        let u = utilisation(models, &|n: &str| {
            names
                .iter()
                .position(|x| x == n)
                .map_or(0.0, |i| st.pitch(i))
        });
        let loss = models.controller.thrust_loss();
        let groups = ["propellers", "bow group", "stern group"];
        let k = (0..3).max_by(|a, b| u[*a].total_cmp(&u[*b])).unwrap_or(0);
        let _ = writeln!(
            r,
            "Equilibrium of the mean loads (the scenario's warm start): the propellers need {:.0} %, the bow group {:.0} % and the stern group {:.0} % of their effective thrust (rated thrust less the loss in this weather, which the allocation allows for: {:.0} %, {:.0} %, {:.0} %). The most loaded, the {}, {} the paper's 80 % line of \"equilibrium barely possible\".\n",
            100.0 * u[0],
            100.0 * u[1],
            100.0 * u[2],
            100.0 * loss[0],
            100.0 * loss[1],
            100.0 * loss[2],
            groups[k],
            if u[k] > 0.8 { format!("is {:.0} points beyond", 100.0 * (u[k] - 0.8)) } else if u[k] >= 0.6 { "is within 60–80 %, on".to_string() } else { "is well below".to_string() }
        );
        load_anatomy(r, models, k, groups[k])?;
    }
    Ok(())
}

/// Which loads set the groups' shares: the quasi-static balance with each
/// load removed (`equilibrium::anatomy`), as a table, and the causal
/// sentence read off it for the most loaded group `k`.
fn load_anatomy(
    r: &mut String,
    models: &crate::models::Models,
    k: usize,
    group: &str,
) -> Result<(), String> {
    let rows = crate::equilibrium::anatomy(models, models.plant.params.init[2])?;
    let _ = writeln!(r, "What sets these shares: the same balance with one load removed at a time (`dp-studies` `equilibrium::anatomy`; quasi-static, the allocation's loss allowances as above):\n");
    let _ = writeln!(
        r,
        "| balance | props [%] | bow [%] | stern [%] | equilibrium |\n|---|---|---|---|---|"
    );
    for (what, e) in &rows {
        let _ = writeln!(
            r,
            "| {what} | {:.0} | {:.0} | {:.0} | {} |",
            100.0 * e.utilisation[0],
            100.0 * e.utilisation[1],
            100.0 * e.utilisation[2],
            if e.balanced { "yes" } else { "no" }
        );
    }
    let base = rows[0].1.utilisation[k];
    // The single loads (not the whole wind or current), by their effect.
    let mut single: Vec<(&str, f64)> = rows[1..]
        .iter()
        .filter(|(w, _)| *w != "without the wind" && *w != "without the current")
        .map(|(w, e)| (w.trim_start_matches("without "), e.utilisation[k] - base))
        .collect();
    single.sort_by(|a, b| a.1.total_cmp(&b.1));
    let loads: Vec<String> = single
        .iter()
        .filter(|(_, d)| *d < -0.005)
        .map(|(w, d)| format!("{w} (without it {:.0} %)", 100.0 * (base + d)))
        .collect();
    let relieves: Vec<String> = single
        .iter()
        .rev()
        .filter(|(_, d)| *d > 0.005)
        .map(|(w, d)| format!("{w} (without it {:.0} %)", 100.0 * (base + d)))
        .collect();
    let _ = writeln!(
        r,
        "\nRead off this table, for the {group} at {:.0} %: what loads it, most first: {}; what relieves it: {}.\n",
        100.0 * base,
        if loads.is_empty() { "none of these".to_string() } else { loads.join(", ") },
        if relieves.is_empty() { "none of these".to_string() } else { relieves.join(", ") }
    );
    Ok(())
}

/// The storms' largest radial errors as extremes: a Gumbel fit of the
/// seeds' maxima (one per storm: block maxima of the storm's length), its
/// P50 and P90 of a storm's maximum and its probability of exceeding the
/// limit, beside the observed share.
fn extremes(r: &mut String, rows: &[&Done], limit: f64, duration: f64) {
    let maxima: Vec<f64> = rows
        .iter()
        .map(|d| fig(&d.summary, "largest radial error [m]"))
        .collect();
    let Some(g) = crate::stats::Gumbel::fit(&maxima) else {
        return;
    };
    let over = maxima.iter().filter(|x| **x > limit).count() as u64;
    let (lo, hi) = crate::stats::wilson(over, maxima.len() as u64);
    let _ = writeln!(
        r,
        "As extremes (a Gumbel fit of the {} storms' largest radial errors, method of moments; `studies/src/stats.rs`): the largest error of a {:.0}-hour storm is {:.2} m at P50 and {:.2} m at P90, and exceeds the {limit:.2} m limit with probability {:.0} % by the fit ({:.0} % observed, 95 % interval {:.0}–{:.0} %).\n",
        maxima.len(),
        duration / 3600.0,
        g.quantile(0.5),
        g.quantile(0.9),
        100.0 * g.exceedance(limit),
        100.0 * over as f64 / maxima.len().max(1) as f64,
        100.0 * lo,
        100.0 * hi
    );
}

/// Situation A at the scenario's depth: the table per seed.
fn situation_a(r: &mut String, o: &ReportOptions, f: &Findings, sets: &Sets) -> Result<(), String> {
    let &Findings { depth0, .. } = f;
    let Sets { a, .. } = sets;
    let _ = writeln!(r, "## Situation A, {depth0} m\n");
    table(r, a);
    let _ = writeln!(
        r,
        "\nRecording of seed 1 in the layout of the paper's figure 31: [figure31.svg](cases/a-seed01/figure31.svg); footprint: [footprint.svg](cases/a-seed01/footprint.svg).\n"
    );
    excursions(r, a, o, 0.06 * f.depth0)?;
    Ok(())
}

/// Water depth: the same seeds at each depth.
fn water_depth(r: &mut String, o: &ReportOptions, f: &Findings, sets: &Sets) -> Result<(), String> {
    let &Findings {
        depth0,
        done,
        models,
        ..
    } = f;
    let Sets { a, .. } = sets;
    let pass = pass_count;
    // The plant's own rule, on the scenario's sensor parameters.
    let sigma_at = |d: f64| {
        let mut p = models.plant.params.clone();
        p.water_depth = d;
        p.acoustic_sigma()
    };
    // How deep the water is for the sea's peak wave: k·h from the
    // finite-depth dispersion relation (deep water above about π).
    let kh_at = |d: f64| {
        let p = &models.plant.params;
        let w = dp_plant::weather::IttcSpectrum::new(p.hs, p.t_mean, p.period_def).peak();
        dp_plant::weather::wave_number(w, d, models.plant.vessel.ship.g) * d
    };
    // The plant's own finite-depth factors at the peak (motions, drift).
    let factors_at = |d: f64| dp_plant::weather::depth_factors(kh_at(d) / d, d);
    if !o.depths.is_empty() {
        let _ = writeln!(r, "## Water depth\n");
        let _ = writeln!(r, "The criterion scales with depth (6 %). In the model, depth enters in four more places, each per wave component with its finite-depth wave number k (ω² = gk tanh kh): the acoustic position noise grows in proportion to depth (the slant range of the fix; its σ per axis in the table); the current's Doppler shift of the encounter frequency; the wave-frequency surge, sway and yaw scale with the surface orbit's horizontal axis, coth kh; the mean and slowly varying drift with 1 + 2kh/sinh 2kh, the finite-depth factor of a reflected wave's mean force (docs/modelling-data.md section 4; the table gives both at the sea's peak wave, k·h above about π being deep water). Not modelled: the growth of added mass and damping in shallow water, the shift of the Froude–Krylov weighting with the shorter wavelength, the second-order set-down. Every depth runs the same seeds; the mean of the seeds' largest errors (R_max) measures the depth's effect more sharply than the single largest.\n");
        let _ = writeln!(
            r,
            "| depth [m] | limit [m] | acoustic σ [m] | k·h at the peak | motions × | drift × | seeds that pass | mean R_max [m] | largest R [m] |"
        );
        let _ = writeln!(r, "|---|---|---|---|---|---|---|---|---|");
        let mut smallest = None;
        let mut depths = o.depths.clone();
        depths.sort_by(|a, b| a.partial_cmp(b).unwrap());
        for d in depths {
            let rows: Vec<&Done> = if (d - depth0).abs() < 1e-9 {
                a.clone()
            } else {
                done.iter().filter(|x| x.case.depth == Some(d)).collect()
            };
            let p = pass(&rows);
            let worst = worst_fig(&rows, "largest radial error [m]");
            if p == rows.len() && smallest.is_none() && !rows.is_empty() {
                smallest = Some(d);
            }
            let (fm, fd) = factors_at(d);
            let _ = writeln!(
                r,
                "| {d:.0} | {:.1} | {:.2} | {:.2} | {fm:.2} | {fd:.2} | {} | {:.2} | {worst:.2} |",
                0.06 * d,
                sigma_at(d),
                kh_at(d),
                crate::stats::count(p as u64, rows.len() as u64),
                mean_fig(&rows, "largest radial error [m]")
            );
        }
        let _ = writeln!(
            r,
            "\nSmallest depth of those run at which every seed passes: {}.\n",
            smallest.map_or("none".to_string(), |d| format!("{d:.0} m"))
        );
    }
    Ok(())
}

/// The paper's literal heading 0°.
fn literal_heading(
    r: &mut String,
    o: &ReportOptions,
    f: &Findings,
    sets: &Sets,
) -> Result<(), String> {
    let &Findings { models, .. } = f;
    let Sets { h0, .. } = sets;
    let pass = pass_count;
    if !h0.is_empty() {
        let _ = writeln!(r, "## The paper's literal heading 0°\n");
        let _ = writeln!(
            r,
            "Wind and waves 30° on the port bow, current 30° on the starboard bow (`{}`): {} seeds pass. \
             At this heading the bow group carries the mean yaw moment of wind and drift at {:.0} % of its effective thrust \
             (the quasi-static equilibrium), so gusts saturate it and heading priority gives up position to hold the heading.\n",
            o.variant.as_ref().map(|p| p.display().to_string()).unwrap_or_default(),
            crate::stats::count(pass(h0) as u64, h0.len() as u64),
            100.0 * crate::equilibrium::solve(models, &models.plant.params, 0.0).utilisation[1]
        );
        table(r, h0);
    }
    Ok(())
}

/// Heading: the sweep of headings with their equilibria.
fn heading(r: &mut String, o: &ReportOptions, f: &Findings, _sets: &Sets) -> Result<(), String> {
    let &Findings {
        done,
        equilibria,
        models,
        ..
    } = f;
    let pass = pass_count;
    if !equilibria.is_empty() {
        let _ = writeln!(r, "\n## Heading\n");
        let _ = writeln!(
            r,
            "Each heading starts at its own equilibrium of the mean loads (warm start); the pitch there shows how loaded each group is (P/D; the paper's equilibrium criterion is 80 % pitch). Where the quasi-static balance (below) finds no equilibrium within full thrust, there is none to start from: the warm start's means are those of a run that drifts off, so they are not shown (—), and the runs start from them all the same. Seeds 1–{} per heading.\n",
            o.heading_seeds.min(o.seeds)
        );
        let _ = writeln!(r, "| heading [deg] | P/D props | P/D bow | P/D stern | most loaded group [% of effective thrust] | seeds that pass | largest R [m] | bow sat. | stern sat. | props sat. |");
        let _ = writeln!(r, "|---|---|---|---|---|---|---|---|---|---|");
        for (h, w) in equilibria {
            let pd = |u: &str| {
                w.plant
                    .get(&format!("init.pd_{u}"))
                    .copied()
                    .unwrap_or(f64::NAN)
            };
            let pd = &pd;
            let rows: Vec<&Done> = done
                .iter()
                .filter(|d| d.case.name.starts_with(&format!("heading{h:+04.0}-")))
                .collect();
            let mean = |k: &str| mean_fig(&rows, k);
            let worst = worst_fig(&rows, "largest radial error [m]");
            let u = utilisation(models, &pd);
            let k = (0..3).max_by(|a, b| u[*a].total_cmp(&u[*b])).unwrap_or(0);
            let (pitch, load) = if w.balanced {
                (
                    format!(
                        "{:.2} | {:.2} | {:.2}",
                        pd("prop_1"),
                        pd("bow_1"),
                        pd("stern_1")
                    ),
                    format!("{} {:.0}", ["props", "bow", "stern"][k], 100.0 * u[k]),
                )
            } else {
                ("— | — | —".to_string(), "no equilibrium".to_string())
            };
            let _ = writeln!(
                r,
                "| {h:.0} | {pitch} | {load} | {} | {worst:.2} | {:.1} % | {:.1} % | {:.1} % |",
                crate::stats::count(pass(&rows) as u64, rows.len() as u64),
                100.0 * mean("share of time bow group saturated"),
                100.0 * mean("share of time stern group saturated"),
                100.0 * mean("share of time propellers saturated"),
            );
        }
        let _ = writeln!(r, "\nHeading 0° is the paper's literal heading, −30° (330°) heads into the mean wind and waves (situation A).\n");
        {
            let hs: Vec<f64> = (0..=90).map(|k| -90.0 + 2.0 * k as f64).collect();
            let eqs = crate::equilibrium::over_headings(models, &models.plant.params, &hs);
            let held: Vec<f64> = eqs
                .iter()
                .filter(|(_, e)| e.holds(crate::equilibrium::PAPER_LIMIT))
                .map(|(h, _)| *h)
                .collect();
            let balanced: Vec<f64> = eqs
                .iter()
                .filter(|(_, e)| e.balanced)
                .map(|(h, _)| *h)
                .collect();
            let span = |v: &[f64]| match (v.first(), v.last()) {
                (Some(a), Some(b)) => format!("{a:.0}° to {b:.0}°"),
                _ => "none".into(),
            };
            let least = crate::equilibrium::least_loaded(&eqs)
                .map(|(h, e)| {
                    let (g, u) = e.most_loaded();
                    format!(
                        "{h:.0}° ({} at {:.0} %)",
                        crate::equilibrium::GROUPS[g],
                        100.0 * u
                    )
                })
                .unwrap_or_else(|| "none".into());
            let _ = writeln!(
                r,
                "The equilibrium limits by the quasi-static balance (`dp-studies equilibrium`, −90° to 90° in 2° steps): every group within 80 % of its effective thrust from {}; balanced within full thrust from {}; least-loaded heading {least}. The time domain agrees at the edges: lost beyond the balanced band, and held (if not always within 6 m) inside it.\n",
                span(&held),
                span(&balanced)
            );
        }
        let _ = writeln!(r, "The mean yaw moments the propulsors balance at each equilibrium (kN·m; ship axes, positive clockwise seen from above) explain which group carries the load: the tunnels make the moment, the bow group with the longer lever (— where there is no equilibrium).\n");
        let _ = writeln!(r, "| heading [deg] | wind | current | wave drift | sum (= −thrust) | sway force sum [kN] |");
        let _ = writeln!(r, "|---|---|---|---|---|---|");
        for (h, w) in equilibria {
            if !w.balanced {
                let _ = writeln!(r, "| {h:.0} | — | — | — | — | — |");
                continue;
            }
            let l = |k: &str| w.loads.get(k).copied().unwrap_or(f64::NAN);
            let n = l("wind_n") + l("current_n") + l("drift_n");
            let y = l("wind_y") + l("current_y") + l("drift_y");
            let _ = writeln!(
                r,
                "| {h:.0} | {:.0} | {:.0} | {:.0} | {:.0} | {:.0} |",
                l("wind_n") / 1e3,
                l("current_n") / 1e3,
                l("drift_n") / 1e3,
                n / 1e3,
                y / 1e3
            );
        }
    }
    Ok(())
}

/// Design parameters: the variants of the controller and the plant.
fn design_parameters(
    r: &mut String,
    o: &ReportOptions,
    f: &Findings,
    sets: &Sets,
) -> Result<(), String> {
    let &Findings {
        depth0,
        done,
        designs,
        ..
    } = f;
    let Sets { a, .. } = sets;
    let pass = pass_count;
    if !designs.is_empty() {
        let _ = writeln!(r, "\n## Design parameters\n");
        let _ = writeln!(
            r,
            "The paper's purpose for the simulation: vary the controller's design parameters and see what they do. Each variant changes one thing against the defaults (seeds 1–{} of situation A; the warm start is the default one).\n",
            o.design_seeds.min(o.seeds)
        );
        let _ = writeln!(r, "| variant | mean largest R [m] | worst [m] | seeds that pass | bow sat. | stern sat. | props sat. | mean power [kW] |");
        let _ = writeln!(r, "|---|---|---|---|---|---|---|---|");
        let seeds = o.design_seeds.min(o.seeds);
        let base_rows: Vec<&Done> = a.iter().copied().filter(|d| d.case.seed <= seeds).collect();
        let line = |r: &mut String, label: &str, rows: &[&Done]| {
            let mean = |k: &str| mean_fig(rows, k);
            let worst = worst_fig(rows, "largest radial error [m]");
            let _ = writeln!(
                r,
                "| {label} | {:.2} | {worst:.2} | {} | {:.1} % | {:.1} % | {:.1} % | {:.0} |",
                mean("largest radial error [m]"),
                crate::stats::count(pass(rows) as u64, rows.len() as u64),
                100.0 * mean("share of time bow group saturated"),
                100.0 * mean("share of time stern group saturated"),
                100.0 * mean("share of time propellers saturated"),
                mean("mean power [kW]")
            );
        };
        line(r, "defaults", &base_rows);
        // The plot: per variant the seeds' largest R (dots), their mean
        // (a bar from the axis) and the limit; variants top to bottom.
        let mut groups: Vec<(String, Vec<&Done>)> = vec![("defaults".into(), base_rows.clone())];
        for (k, d) in designs.iter().enumerate() {
            let rows: Vec<&Done> = done
                .iter()
                .filter(|x| x.case.name.starts_with(&format!("design{k:02}-")))
                .collect();
            line(r, &d.label, &rows);
            groups.push((d.label.clone(), rows));
        }
        let path = o.out.join("design.svg");
        dp_plot::dots(&path, &design_plot(&groups, 0.06 * depth0))?;

        let _ = writeln!(
            r,
            "\nLargest radial error per seed (dots) and its mean (bar) for each variant, with the limit: [design.svg](design.svg).\n"
        );
    }
    Ok(())
}

/// Sensitivity to the estimated data: each estimate at the two ends of its
/// range, ranked by what it does to the storms' largest radial error
/// (paired with situation A's seeds), with the pass count and its interval,
/// the balance at the scenario's heading and the least-loaded heading.
fn sensitivity(
    r: &mut String,
    o: &ReportOptions,
    f: &Findings,
    _sets: &Sets,
) -> Result<(), String> {
    let (estimates, variants) = f.sensitivity;
    if variants.is_empty() {
        return Ok(());
    }
    let n = o.sensitivity_seeds.min(o.seeds);
    let limit = 0.06 * f.depth0;
    let key = "largest radial error [m]";
    let runs = |v: &crate::sensitivity::Variant| -> Vec<&Done> {
        let tag = crate::sensitivity::tag(v.estimate, v.high);
        f.done
            .iter()
            .filter(|d| d.case.name.starts_with(&format!("{tag}-")))
            .collect()
    };
    let reference = variants
        .iter()
        .find(|v| v.estimate.is_none())
        .ok_or("sensitivity: no reference variant")?;
    let base = runs(reference);
    let base_r = |seed: u64| {
        base.iter()
            .find(|d| d.case.seed == seed)
            .map_or(f64::NAN, |d| fig(&d.summary, key))
    };
    // Per variant: its runs, the paired change of the largest R (mean, SE).
    struct End<'a> {
        v: &'a crate::sensitivity::Variant,
        rows: Vec<&'a Done>,
        delta: (f64, f64),
    }
    let ends: Vec<End> = variants
        .iter()
        .filter(|v| v.estimate.is_some())
        .map(|v| {
            let rows = runs(v);
            let d: Vec<f64> = rows
                .iter()
                .map(|d| fig(&d.summary, key) - base_r(d.case.seed))
                .collect();
            let (m, var) = crate::stats::mean_var(&d);
            End {
                v,
                rows,
                delta: (m, (var / d.len().max(1) as f64).sqrt()),
            }
        })
        .collect();
    let mut order: Vec<usize> = (0..estimates.len()).collect();
    let effect = |k: usize| {
        ends.iter()
            .filter(|e| e.v.estimate == Some(k))
            .map(|e| e.delta.0.abs())
            .fold(0.0, f64::max)
    };
    order.sort_by(|a, b| effect(*b).total_cmp(&effect(*a)));
    let _ = writeln!(r, "\n## Sensitivity to the estimated data\n");
    let _ = writeln!(
        r,
        "Each input the vessel data marks *estimate*, scaled to the two ends of the range its data file states (`estimates.toml` beside the vessel data in the plant FMU's resources; the plant's data only, the controller's own copies unchanged; an end at factor 1 is the data as it is and not run again), each end warm-started at its own equilibrium and run on seeds 1–{n} of situation A. Ranked by the larger change of the storms' largest radial error R_max against the same seeds with the data as it is, written and warm-started the same way (paired: mean change ± its standard error; the first row). Seeds within {limit:.1} m: count with Wilson's 95 % interval. Balance: the share of effective thrust per group at the scenario's heading (quasi-static, `equilibrium::solve`), and the least-loaded heading of that balance (every 2°) with its largest share.\n"
    );
    let (e0, opt0) = (&reference.equilibrium, reference.optimum);
    let (shares, heading) = (group_shares, least_loaded_md);
    let _ = writeln!(r, "| rank | estimate | factor | seeds within {limit:.1} m | change of R_max [m] | props / bow / stern [%] | least-loaded heading |\n|---|---|---|---|---|---|---|");
    let _ = writeln!(
        r,
        "| | as modelled (reference) | 1 | {} | — | {} | {} |",
        crate::stats::count(pass_count(&base) as u64, base.len() as u64),
        shares(e0),
        heading(opt0)
    );
    let mut significant = Vec::new();
    for (rank, &k) in order.iter().enumerate() {
        let mine: Vec<&End> = ends.iter().filter(|e| e.v.estimate == Some(k)).collect();
        for (i, e) in mine.iter().enumerate() {
            let (m, se) = e.delta;
            if m.abs() > 2.0 * se && !significant.contains(&k) {
                significant.push(k);
            }
            let _ = writeln!(
                r,
                "| {} | {} | {} | {} | {m:+.2} ± {se:.2} | {} | {} |",
                if i > 0 {
                    String::new()
                } else {
                    format!("{}", rank + 1)
                },
                if i > 0 {
                    ""
                } else {
                    estimates[k].name.as_str()
                },
                e.v.factor,
                crate::stats::count(pass_count(&e.rows) as u64, e.rows.len() as u64),
                shares(&e.v.equilibrium),
                heading(e.v.optimum)
            );
        }
    }
    // Per estimate, its ends' paired changes (mean, SE).
    let effects: Vec<Vec<(f64, f64)>> = (0..estimates.len())
        .map(|k| {
            ends.iter()
                .filter(|e| e.v.estimate == Some(k))
                .map(|e| e.delta)
                .collect()
        })
        .collect();
    sensitivity_reading(r, estimates, &order, &significant, &effects);
    Ok(())
}

/// An equilibrium's share of effective thrust per group, as the tables
/// print it ("66 / 60 / 86"), or that there is none.
fn group_shares(e: &crate::equilibrium::Equilibrium) -> String {
    if e.balanced {
        format!(
            "{:.0} / {:.0} / {:.0}",
            100.0 * e.utilisation[0],
            100.0 * e.utilisation[1],
            100.0 * e.utilisation[2]
        )
    } else {
        "no equilibrium".into()
    }
}

/// A least-loaded heading with its largest share ("344° (60 %)").
fn least_loaded_md(o: Option<(f64, f64)>) -> String {
    match o {
        Some((h, u)) => format!("{h:.0}° ({:.0} %)", 100.0 * u),
        None => "none".into(),
    }
}

/// The paired change of R_max of runs `a` against `b` over the seeds both
/// have: (mean, standard error), None without common seeds.
fn paired_change(a: &[&Done], b: &[&Done]) -> Option<(f64, f64)> {
    let key = "largest radial error [m]";
    let d: Vec<f64> = a
        .iter()
        .filter_map(|x| {
            b.iter()
                .find(|y| y.case.seed == x.case.seed)
                .map(|y| fig(&x.summary, key) - fig(&y.summary, key))
        })
        .collect();
    if d.is_empty() {
        return None;
    }
    let (m, var) = crate::stats::mean_var(&d);
    Some((m, (var / d.len() as f64).sqrt()))
}

/// How a paired change compares with twice its standard error.
fn scatter_word((m, se): (f64, f64)) -> &'static str {
    if m < -2.0 * se {
        "smaller, beyond the seeds' scatter"
    } else if m > 2.0 * se {
        "larger, beyond the seeds' scatter"
    } else {
        "not distinguishable from the seeds' scatter"
    }
}

/// The sensitivity table read off: the estimates the answer rests on (an
/// end moves R_max by more than 0.25 m beyond twice its standard error),
/// those measurable but smaller, those within the scatter (`order`: by
/// effect; `significant`: beyond twice the SE; `effects`: per estimate its
/// ends' paired changes), then the ranges with their reasons.
fn sensitivity_reading(
    r: &mut String,
    estimates: &[crate::sensitivity::Estimate],
    order: &[usize],
    significant: &[usize],
    effects: &[Vec<(f64, f64)>],
) {
    let names = |ks: &[usize]| -> String {
        ks.iter()
            .map(|k| estimates[*k].name.clone())
            .collect::<Vec<_>>()
            .join("; ")
    };
    // Material: an end moves R_max by more than a quarter metre (a tenth
    // of the spread between seeds) beyond twice its standard error.
    let material: Vec<usize> = order
        .iter()
        .copied()
        .filter(|k| effects[*k].iter().any(|(m, se)| m.abs() > 0.25 + 2.0 * se))
        .collect();
    let small: Vec<usize> = significant
        .iter()
        .copied()
        .filter(|k| !material.contains(k))
        .collect();
    let within: Vec<usize> = order
        .iter()
        .copied()
        .filter(|k| !significant.contains(k))
        .collect();
    let list = |ks: &[usize]| {
        if ks.is_empty() {
            "none".to_string()
        } else {
            names(ks)
        }
    };
    let _ = writeln!(
        r,
        "\nRead off this table, largest first: the answer rests on {} (an end of the range moves R_max by more than 0.25 m beyond twice its standard error); measurable but smaller (beyond twice the standard error): {}; within the seeds' scatter: {}.\n",
        list(&material),
        list(&small),
        list(&within)
    );
    let _ = writeln!(
        r,
        "The ranges and their reasons (the data file's own words):\n"
    );
    for e in estimates {
        let _ = writeln!(
            r,
            "- {} (`{}`{}) × {}–{}: {}",
            e.name,
            e.keys.join("`, `"),
            e.column_mu.map_or(String::new(), |m| format!(" at {m}°")),
            e.low,
            e.high,
            e.why
        );
    }
}

/// The runs of tuning candidate `k` in the search.
fn tuning_runs(done: &[Done], k: usize) -> Vec<&Done> {
    let tag = format!("tune{k:02}-");
    done.iter()
        .filter(|d| d.case.name.starts_with(&tag))
        .collect()
}

/// The best candidate of the search among those `allowed`: the most seeds
/// within the limit; among equals the larger smallest phase margin (the
/// more robust), then the smaller mean power, then the smaller mean
/// largest radial error.
fn choose_tuning(
    c: &[crate::tuning::Candidate],
    done: &[Done],
    allowed: impl Fn(&crate::tuning::Candidate) -> bool,
) -> Option<usize> {
    let score = |k: usize| {
        let rows = tuning_runs(done, k);
        (
            pass_count(&rows),
            c[k].min_phase(),
            -mean_fig(&rows, "mean power [kW]"),
            -mean_fig(&rows, "largest radial error [m]"),
        )
    };
    (0..c.len()).filter(|k| allowed(&c[*k])).max_by(|a, b| {
        let (sa, sb) = (score(*a), score(*b));
        sa.0.cmp(&sb.0)
            .then(sa.1.total_cmp(&sb.1))
            .then(sa.2.total_cmp(&sb.2))
            .then(sa.3.total_cmp(&sb.3))
    })
}

/// The tuning search: the grid with its margins and storm results, the
/// Pareto front (seeds within the limit against the smallest phase margin
/// and the mean power), the chosen point and its confirmation on seeds
/// not used to choose it.
fn tuning(r: &mut String, o: &ReportOptions, f: &Findings, _sets: &Sets) -> Result<(), String> {
    let (cands, chosen, fast) = f.tuning;
    let Some(best) = chosen else {
        return Ok(());
    };
    let req = crate::tuning::Required::default();
    let n = o.tuning_seeds.min(o.seeds);
    let key = "largest radial error [m]";
    let _ = writeln!(r, "\n## Tuning by design\n");
    let _ = writeln!(
        r,
        "The position loop's gains searched as the paper meant its simulation to be used (`studies/src/tuning.rs`): surge and sway bandwidths ω_x, ω_y and the zone-C gain ratio c on a grid, the gains by the data set's pole placement (K = M ω_n², τ_d = 1.6/ω_n, τ_i = 10/ω_n; zone B τ_d × 1.25; zone C K × c, τ_d × 1.25). Margins from the loop analysis in the mean weather (per axis and zone: phase margin in degrees and upper gain margin); required: {}° and × {} in zones A and B, {}° and × {} in zone C, stable everywhere (the loop analysis test's minima). Each candidate within them runs seeds 1–{n} of situation A (its warm start the default one: the integral terms are forces, the same for any gains).\n",
        req.phase_ab, req.gain_ab, req.phase_c, req.gain_c
    );
    let _ = writeln!(r, "| ω_x | ω_y | c | x A / B / C [°, ×] | y A / B / C [°, ×] | within margins | seeds within limit | mean R_max [m] | mean power [kW] | Pareto |\n|---|---|---|---|---|---|---|---|---|---|");
    let stat = |k: usize| {
        let rows = tuning_runs(f.done, k);
        (
            pass_count(&rows),
            rows.len(),
            mean_fig(&rows, key),
            mean_fig(&rows, "mean power [kW]"),
        )
    };
    let front: Vec<usize> = (0..cands.len())
        .filter(|k| cands[*k].feasible)
        .filter(|&k| {
            let (p, _, _, w) = stat(k);
            !(0..cands.len()).any(|j| {
                if j == k || !cands[j].feasible {
                    return false;
                }
                let (pj, _, _, wj) = stat(j);
                let (mk, mj) = (cands[k].min_phase(), cands[j].min_phase());
                pj >= p && mj >= mk && wj <= w && (pj > p || mj > mk || wj < w)
            })
        })
        .collect();
    for (k, c) in cands.iter().enumerate() {
        let pm = |a: char| -> String {
            c.phase
                .iter()
                .zip(&c.gain)
                .filter(|(p, _)| p.0 == a)
                .map(|(p, g)| {
                    if p.2.is_nan() {
                        "unstable".into()
                    } else {
                        format!("{:.0}, {:.2}", p.2, g.2)
                    }
                })
                .collect::<Vec<_>>()
                .join(" / ")
        };
        let (res, mean_r, power) = if c.phase_only {
            let (p, m, rr, w) = stat(k);
            (
                crate::stats::count(p as u64, m as u64),
                format!("{rr:.2}"),
                format!("{w:.0}"),
            )
        } else {
            ("not run".into(), "—".into(), "—".into())
        };
        let within = match (c.feasible, c.phase_only) {
            (true, _) => "yes",
            (false, true) => "phase only",
            _ => "no",
        };
        let mark = match (
            k == best,
            Some(k) == fast,
            front.contains(&k),
            c.is_default(),
        ) {
            (true, _, _, true) => "chosen (the default)",
            (true, _, _, false) => "chosen",
            (_, true, _, _) => "best on phase margins only",
            (_, _, true, true) => "front (the default)",
            (_, _, true, false) => "front",
            (_, _, false, true) => "the default",
            _ => "",
        };
        let _ = writeln!(
            r,
            "| {:.4} | {:.4} | {} | {} | {} | {within} | {res} | {mean_r} | {power} | {mark} |",
            c.wx,
            c.wy,
            c.zone_c,
            pm('x'),
            pm('y'),
        );
    }
    tuning_held_out(r, o, f, best, fast);
    Ok(())
}

/// The tuning's confirmation on the held-out seeds: the chosen, the
/// default and the phase-margin-only point, with the paired changes.
fn tuning_held_out(
    r: &mut String,
    o: &ReportOptions,
    f: &Findings,
    best: usize,
    fast: Option<usize>,
) {
    let cands = f.tuning.0;
    let key = "largest radial error [m]";
    // The confirmation on held-out seeds.
    let held = |prefix: &str| -> Vec<&Done> {
        f.done
            .iter()
            .filter(|d| d.case.name.starts_with(prefix) && d.case.seed > o.seeds)
            .collect()
    };
    let default = cands.iter().position(|c| c.is_default());
    let default_rows = held("tune-default-");
    let best_rows = if Some(best) == default {
        default_rows.clone()
    } else {
        held("tune-best-")
    };
    let fast_rows = held("tune-fast-");
    let _ = writeln!(
        r,
        "\nChosen within both margins (most seeds within the limit; among equals the larger smallest phase margin, then the smaller mean power and R_max): **{}**{}, smallest phase margin {:.0}°. Confirmed on seeds {}–{}, which did not take part in the choice, beside the data set's default and the point the search would choose on the phase margins alone (what the gain margins cost):\n",
        cands[best].label(),
        if Some(best) == default { " (the data set's default)" } else { "" },
        cands[best].min_phase(),
        o.seeds + 1,
        2 * o.seeds
    );
    let _ = writeln!(r, "| tuning | seeds within limit | mean R_max [m] | worst [m] | props sat. | mean power [kW] |\n|---|---|---|---|---|---|");
    let mut lines: Vec<(String, &Vec<&Done>)> = Vec::new();
    if Some(best) != default {
        lines.push((format!("chosen: {}", cands[best].label()), &best_rows));
    }
    if let Some(k) = default {
        lines.push((
            format!("the data set's default: {}", cands[k].label()),
            &default_rows,
        ));
    }
    if let Some(k) = fast {
        lines.push((
            format!(
                "phase margins only: {} (upper gain margins down to × {:.2})",
                cands[k].label(),
                cands[k]
                    .gain
                    .iter()
                    .map(|g| g.2)
                    .fold(f64::INFINITY, f64::min)
            ),
            &fast_rows,
        ));
    }
    for (label, rows) in lines {
        if rows.is_empty() {
            continue;
        }
        let _ = writeln!(
            r,
            "| {label} | {} | {:.2} | {:.2} | {:.1} % | {:.0} |",
            crate::stats::count(pass_count(rows) as u64, rows.len() as u64),
            mean_fig(rows, key),
            worst_fig(rows, key),
            100.0 * mean_fig(rows, "share of time propellers saturated"),
            mean_fig(rows, "mean power [kW]")
        );
    }
    let (paired, word) = (paired_change, scatter_word);
    let mut said = Vec::new();
    if Some(best) != default {
        if let Some(p) = paired(&best_rows, &default_rows) {
            said.push(format!(
                "the chosen tuning changes R_max by {:+.2} ± {:.2} m against the default ({})",
                p.0,
                p.1,
                word(p)
            ));
        }
    }
    if let Some(p) = paired(&fast_rows, &default_rows) {
        said.push(format!(
            "the phase-margin-only point by {:+.2} ± {:.2} m ({})",
            p.0,
            p.1,
            word(p)
        ));
    }
    if !said.is_empty() {
        let _ = writeln!(
            r,
            "\nPaired over those seeds (mean ± standard error): {}.\n",
            said.join("; ")
        );
    }
}

/// Numerical convergence: step sizes and component counts.
fn numerical_convergence(
    r: &mut String,
    o: &ReportOptions,
    f: &Findings,
    sets: &Sets,
) -> Result<(), String> {
    let &Findings { done, .. } = f;
    let Sets { a, .. } = sets;
    let pass = pass_count;
    if o.convergence {
        let _ = writeln!(r, "\n## Numerical convergence\n");
        let _ = writeln!(
            r,
            "Largest radial error over the storm, mean and range over the seeds, against the plant's integration step, the number of wave components and the number of seeds (the default: 0.1 s, 400 components over 0.2–2.0 rad/s, seeds 1–{}). The largest value of a three-hour record is a noisy statistic (its seed-to-seed spread is about 0.7 m); the mean radial error over the record, averaged over the seeds, shows the convergence more sharply (± its standard error over the seeds).\n",
            o.seeds
        );
        let _ = writeln!(
            r,
            "| variant | seeds | mean largest R [m] | range [m] | mean R [m] | seeds that pass |"
        );
        let _ = writeln!(r, "|---|---|---|---|---|---|");
        let row = |r: &mut String, label: &str, rows: &[&Done]| {
            let v: Vec<f64> = rows
                .iter()
                .map(|d| fig(&d.summary, "largest radial error [m]"))
                .collect();
            let n = v.len().max(1) as f64;
            let m = v.iter().sum::<f64>() / n;
            let lo = v.iter().cloned().fold(f64::INFINITY, f64::min);
            let hi = v.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
            let mr: Vec<f64> = rows
                .iter()
                .map(|d| fig(&d.summary, "mean radial error [m]"))
                .collect();
            let (mm, var) = crate::stats::mean_var(&mr);
            let se = (var / n).sqrt();
            let _ = writeln!(
                r,
                "| {label} | {} | {m:.2} | {lo:.2}–{hi:.2} | {mm:.3} ± {se:.3} | {} |",
                rows.len(),
                crate::stats::count(pass(rows) as u64, rows.len() as u64)
            );
        };
        let n = o.seeds;
        let half = |prefix: &str, second: bool| -> Vec<&Done> {
            done.iter()
                .filter(|d| d.case.name.starts_with(prefix) && (d.case.seed > n) == second)
                .collect()
        };
        let halves = |second: bool| {
            if second {
                format!("seeds {}–{}", n + 1, 2 * n)
            } else {
                format!("seeds 1–{n}")
            }
        };
        let mean_r = |rows: &[&Done]| {
            let mr: Vec<f64> = rows
                .iter()
                .map(|d| fig(&d.summary, "mean radial error [m]"))
                .collect();
            let (m, var) = crate::stats::mean_var(&mr);
            (m, (var / mr.len().max(1) as f64).sqrt())
        };
        row(r, &format!("default, {}", halves(false)), a);
        let second = half("a-", true);
        if !second.is_empty() {
            row(r, &format!("default, {}", halves(true)), &second);
        }
        let mut verdicts = Vec::new();
        for (tag, label) in [
            ("dt005", "plant step 0.05 s"),
            ("comp200", "200 wave components"),
            ("comp800", "800 wave components"),
            ("comp1600", "1600 wave components"),
            ("comp3200", "3200 wave components"),
        ] {
            let prefix = format!("conv-{tag}-");
            let mut repeat = Vec::new();
            for sec in [false, true] {
                let rows = half(&prefix, sec);
                let base = if sec { second.clone() } else { a.clone() };
                if rows.is_empty() || base.is_empty() {
                    continue;
                }
                row(r, &format!("{label}, {}", halves(sec)), &rows);
                let ((m, s), (m0, s0)) = (mean_r(&rows), mean_r(&base));
                repeat.push((m - m0, (s * s + s0 * s0).sqrt()));
            }
            if repeat.len() == 2 {
                let beyond = |(d, se): (f64, f64)| d.abs() > 2.0 * se;
                let same_sign = repeat[0].0.signum() == repeat[1].0.signum();
                verdicts.push(format!(
                    "{label}: {:+.3} and {:+.3} m on the two halves ({})",
                    repeat[0].0,
                    repeat[1].0,
                    match (beyond(repeat[0]) as u8 + beyond(repeat[1]) as u8, same_sign) {
                        (2, true) => "repeats beyond twice the standard error: an effect of the variant",
                        (1, true) => "the same sign on both halves, beyond twice the standard error on one: a small effect of the variant is not excluded",
                        (_, false) if beyond(repeat[0]) || beyond(repeat[1]) => "beyond twice the standard error on one half, the other way on the other: the sampling of the sea, not the variant",
                        _ => "within the sampling",
                    }
                ));
            }
        }
        let all: Vec<&Done> = done
            .iter()
            .filter(|d| d.case.name.starts_with("a-"))
            .collect();
        row(r, &format!("default, seeds 1–{}", 2 * n), &all);
        if !verdicts.is_empty() {
            let _ = writeln!(
                r,
                "\nThe mean radial error's change from the default on each half of the seeds (each variant's sea is drawn anew, so a change that is the variant's repeats on other seeds; the same seeds, paired only by number): {}.\n",
                verdicts.join("; ")
            );
        }
    }
    Ok(())
}

/// Failure consequence: a unit lost mid-storm.
fn failure_consequence(
    r: &mut String,
    o: &ReportOptions,
    f: &Findings,
    _sets: &Sets,
) -> Result<(), String> {
    let &Findings { depth0, done, .. } = f;
    if o.failure_seeds > 0 {
        let n = o.failure_seeds.min(o.seeds);
        let _ = writeln!(r, "\n## Failure consequence\n");
        let _ = writeln!(
            r,
            "A unit (or a whole group) fails in the middle of the storm (t = {:.0} s); plant and controller both know it (the unit's `avail` parameter). Excursion after the failure and the time until the limit is first exceeded, over seeds 1–{n}.\n",
            o.duration / 2.0
        );
        let _ = writeln!(
            r,
            "| lost | largest R after [m] | limit first exceeded after | verdicts |"
        );
        let _ = writeln!(r, "|---|---|---|---|");
        for (tag, units) in FAILURES {
            let rows: Vec<&Done> = done
                .iter()
                .filter(|d| d.case.name.starts_with(&format!("fail-{tag}-")))
                .collect();
            let mut worst = f64::NEG_INFINITY;
            let mut first: Option<f64> = None;
            let mut verdicts = Vec::new();
            for d in &rows {
                let t_f = d.case.failure.as_ref().map_or(0.0, |f| f.0);
                let dir = o.out.join("cases").join(&d.case.name);
                if let Some((w, t)) = after_failure(&dir, t_f, 0.06 * depth0) {
                    worst = worst.max(w);
                    if let Some(t) = t {
                        first = Some(first.map_or(t - t_f, |x: f64| x.min(t - t_f)));
                    }
                }
                verdicts.push(verdict(&d.summary));
            }
            let _ = writeln!(
                r,
                "| {} | {worst:.2} | {} | {} |",
                units.join(", "),
                first.map_or("not exceeded".into(), |t| format!(
                    "{t:.0} s (earliest seed)"
                )),
                verdicts.join(", ")
            );
        }
    }
    Ok(())
}

/// A run as the comparison reads it.
fn storm_of(d: &Done, o: &ReportOptions, limit: f64) -> crate::compare::Storm {
    crate::compare::Storm {
        seed: d.case.seed,
        pass: verdict(&d.summary) == "pass",
        figures: d.summary.headline.clone(),
        excursion: excursion(d, &o.out.join("cases").join(&d.case.name), 0.5 * limit).map(|e| {
            crate::compare::Excursion {
                at: [e.x, e.y],
                before: e.sat,
                rise: e.sat_rise,
                rise_s: e.rise_s,
            }
        }),
    }
}

/// The compared controller beside the paper's on the same storms: the
/// side-by-side table of situation A with the goal, then the depths, the
/// headings, the failures and the events.
fn modern_comparison(
    r: &mut String,
    o: &ReportOptions,
    f: &Findings,
    _sets: &Sets,
) -> Result<(), String> {
    let Some(other) = &o.compare else {
        return Ok(());
    };
    let b_name = other
        .file_stem()
        .map_or("the other controller".into(), |s| {
            s.to_string_lossy().to_string()
        });
    let names = crate::compare::Names {
        a: "dp_controller",
        b: &b_name,
    };
    let pick = |prefix: &str, n: u64| -> Vec<crate::compare::Storm> {
        f.done
            .iter()
            .chain(f.compared)
            .filter(|d| d.case.name.starts_with(prefix) && d.case.seed <= n)
            .map(|d| storm_of(d, o, 0.06 * d.case.depth.unwrap_or(f.depth0)))
            .collect()
    };
    let both = |p: &str, n: u64| (pick(p, n), pick(&format!("m-{p}"), n));
    let _ = writeln!(r, "\n## The modern controller beside the paper's\n");
    let _ = writeln!(r, "Runs: `cases/m-<case>/` (the compared controller's twin of each case of the sections above), `cases/ev-<event>-seedNN/` and `cases/m-ev-<event>-seedNN/` (the event scenarios with each controller).\n");
    let _ = writeln!(
        r,
        "The same storms (the same seed: the same sea, wind and current) with `{}` in the controller instance's place: an observer-based controller (the passive observer of Fossen & Strand 1999, PD on the estimates with bias and wind feed-forward, the thrust allocation as a quadratic program), tuned by `dp-studies observer-design` on other seeds ([observer design](../studies/observer-design/observer.md)); the scenario, the warm start and the thrust-loss allowances unchanged. Situation A at {:.0} m, seeds 1–{}:\n",
        other.display(),
        f.depth0,
        o.seeds
    );
    let (a, b) = both("a-seed", o.seeds);
    crate::compare::situation(r, &names, &a, &b, (0.9, 0.05));
    let mut rows = vec![];
    for &d in &o.depths {
        let (x, y) = if (d - f.depth0).abs() < 1e-9 {
            (a.clone(), b.clone())
        } else {
            both(&format!("depth{d:.0}-"), o.seeds)
        };
        rows.push((format!("{d:.0} m"), x, y));
    }
    let _ = writeln!(r, "Water depth (limit 6 % of it; seeds 1–{}):\n", o.seeds);
    crate::compare::rows_table(r, &names, "depth", &rows);
    let smallest = |k: usize| {
        rows.iter()
            .find(|row| {
                let s = if k == 0 { &row.1 } else { &row.2 };
                !s.is_empty() && s.iter().all(|x| x.pass)
            })
            .map_or("none of these".to_string(), |row| row.0.clone())
    };
    let _ = writeln!(
        r,
        "\nThe smallest depth of these at which every storm keeps within the limit: {} with dp_controller, {} with {b_name}.\n",
        smallest(0),
        smallest(1)
    );
    let mut rows = vec![];
    let (x, y) = both("heading0-", o.seeds);
    if !x.is_empty() {
        rows.push(("the paper's literal 0°".to_string(), x, y));
    }
    for &h in &o.headings {
        let (x, y) = both(&format!("heading{h:+04.0}-"), o.heading_seeds);
        rows.push((format!("{h:+.0}° (own equilibrium)"), x, y));
    }
    let _ = writeln!(
        r,
        "Heading (each at its own warm start; the sweep's seeds 1–{}):\n",
        o.heading_seeds
    );
    crate::compare::rows_table(r, &names, "heading", &rows);
    let mut rows = vec![];
    for (tag, units) in FAILURES {
        let (x, y) = both(&format!("fail-{tag}-"), o.failure_seeds);
        rows.push((format!("{} lost mid-storm", units.join(", ")), x, y));
    }
    for e in &o.events {
        let stem = e.file_stem().map_or("event".into(), |s| {
            s.to_string_lossy().replace("storm-", "")
        });
        let (x, y) = both(&format!("ev-{stem}-"), o.failure_seeds);
        rows.push((format!("`{}`", e.display()), x, y));
    }
    let _ = writeln!(r, "\nFailures and events (seeds 1–{}; the events: an acoustic dropout of 60 s at mid-storm, dead-reckoned by {b_name}, a frozen fix for dp_controller; the anemometer lost at mid-storm with the feed-forward left on):\n", o.failure_seeds.min(o.seeds));
    crate::compare::rows_table(r, &names, "case", &rows);
    Ok(())
}

/// Loop analysis (section 2.5.1): margins per channel and zone.
fn loop_analysis(
    r: &mut String,
    o: &ReportOptions,
    f: &Findings,
    _sets: &Sets,
) -> Result<(), String> {
    let &Findings { loops, .. } = f;
    if !loops.is_empty() {
        let _ = writeln!(r, "\n## Loop analysis (section 2.5.1)\n");
        let _ = writeln!(
            r,
            "The sampled loop per channel and zone, linearised in the storm's mean weather (`dp-studies loop-analysis {}`): wave filter, PID, one-sample delay and hold, pitch servo, thrust gain g, the ship's mass with added mass m and the plant's own damping d. \"undamped\": the same loop with d = 0, the paper's design model. Gain margins are factors on K at which a closed-loop root reaches the unit circle.\n",
            o.scenario.display()
        );
        r.push_str(&crate::loop_analysis::markdown(loops));
        let _ = writeln!(r, "\nNyquist plots: [x](nyquist-x.svg), [y](nyquist-y.svg), [heading](nyquist-psi.svg); disturbance reduction |1/(1 + L)|: [x](sensitivity-x.svg), [y](sensitivity-y.svg), [heading](sensitivity-psi.svg).");
    }
    Ok(())
}

/// Where the numbers come from: command, commit, FMUs, case folders.
fn sources(r: &mut String, o: &ReportOptions, f: &Findings, _sets: &Sets) -> Result<(), String> {
    let &Findings {
        done,
        compared,
        wall,
        guids,
        ..
    } = f;
    let _ = writeln!(r, "\n## Where the numbers come from\n");
    let mut flags = String::new();
    if o.convergence {
        flags.push_str(" --convergence");
    }
    if o.failure_seeds > 0 {
        flags.push_str(&format!(" --failure-seeds {}", o.failure_seeds));
    }
    if !o.headings.is_empty() {
        flags.push_str(&format!(
            " --headings {} --heading-seeds {}",
            o.headings
                .iter()
                .map(|h| format!("{h}"))
                .collect::<Vec<_>>()
                .join(","),
            o.heading_seeds
        ));
    }
    flags.push_str(&format!(
        " --design-seeds {} --sensitivity-seeds {} --tuning-seeds {}",
        o.design_seeds, o.sensitivity_seeds, o.tuning_seeds
    ));
    flags.push_str(&match &o.compare {
        Some(c) => format!(" --compare {}", c.display()),
        None => " --compare none".into(),
    });
    if !o.events.is_empty() {
        flags.push_str(&format!(
            " --events {}",
            o.events
                .iter()
                .map(|e| e.display().to_string())
                .collect::<Vec<_>>()
                .join(",")
        ));
    }
    let _ = writeln!(r, "- Counts: each with its 95 % Wilson score interval (`studies/src/stats.rs`), the share of storms of that configuration that keep station.");
    let _ = writeln!(r, "- Command: `dp-studies report {}{} --seeds {} --hours {} --depths {}{flags}` ({} runs, {:.0} s wall time).",
        o.scenario.display(),
        o.variant.as_ref().map(|v| format!(" --variant {}", v.display())).unwrap_or_default(),
        o.seeds,
        o.duration / 3600.0,
        o.depths.iter().map(|d| format!("{d:.0}")).collect::<Vec<_>>().join(","),
        done.len() + compared.len(),
        wall
    );
    let _ = writeln!(
        r,
        "- Source: commit {} of dp-sim, dp-studies {}.",
        git_commit(),
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(r, "- Every row links to its case folder (`cases/<case>/`: `summary.json` with the verdict and figures, `results.csv`); seeds are the `plant.seed` values 1 to {}.", o.seeds);
    let _ = writeln!(
        r,
        "- The models: the packaged FMUs the scenario names ({}); their data sets, with sources, are in the FMUs' resources.",
        guids.join("; ")
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The report's source line names the commit, and says so when the
    /// tracked files were changed since (a report made from uncommitted
    /// code must not pass for the commit's).
    #[test]
    fn the_source_commit_is_marked_when_the_tree_has_changes() {
        let d = tempfile::tempdir().unwrap();
        let git = |args: &[&str]| {
            let ok = std::process::Command::new("git")
                .arg("-C")
                .arg(d.path())
                .args(["-c", "user.name=t", "-c", "user.email=t@t"])
                .args(args)
                .output()
                .unwrap()
                .status
                .success();
            assert!(ok, "git {args:?}");
        };
        git(&["init", "-q"]);
        std::fs::write(d.path().join("a.txt"), "1").unwrap();
        git(&["add", "a.txt"]);
        git(&["commit", "-q", "-m", "one"]);
        let clean = git_commit_in(d.path());
        assert!(
            clean.len() >= 7 && clean.chars().all(|c| c.is_ascii_hexdigit()),
            "{clean}"
        );
        std::fs::write(d.path().join("a.txt"), "2").unwrap();
        assert_eq!(
            git_commit_in(d.path()),
            format!("{clean} with uncommitted changes")
        );
        assert_eq!(git_commit_in(&d.path().join("nowhere")), "unknown");
    }
}
