//! The benchmark of BENCHMARKS.md (not a test): `cargo xtask package`, then
//! `cargo bench -p dp-tests --bench storm`. One run measures, on one core
//! (each timing the median of a few repetitions):
//!
//! 1. the three-hour storm through dp-master and the FMUs, recording every
//!    second; and the same with a baseline build's binary and FMUs if
//!    `DP_BENCH_BASELINE` names its checkout (both as child processes, so
//!    the ratio compares like with like);
//! 2. the same models in-process on the same scenario (the storm file's
//!    values resolved as the master resolves them, the controller's output
//!    applied one sample later as a Jacobi master applies it), computing
//!    the same outputs: once without a record, once writing the same record
//!    (every output of both models every second, with the master's own CSV
//!    writer) — the second is the master's job, checked by its record
//!    being byte-identical to the master's results.csv, so their ratio is
//!    the cost of the FMI boundary and the master;
//! 3. the master's cost per FMU step with trivial FMUs (two oscillators that
//!    hold their state, one sub-step: the step does nothing but the FMI
//!    bookkeeping), at the margin between two run lengths, against a Python
//!    loop over fmpy and against libcosim with the same FMUs and settings
//!    (tests/bench/overhead.py in the test venv, `.venv`); and with the
//!    oscillator integrating (four RK4 sub-steps, as the layer's tests run
//!    it), early and late in simulated time (a subnormal trap would show);
//! 4. cost against the number of wave components (50–400) and simulated time;
//! 5. a campaign of eight one-hour storms on 2 workers against 1;
//! 6. peak memory of a three-hour run with recording, against a one-hour one.
//!
//! Prints the figures, the ratios and each target's verdict.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn timed(reps: usize, f: impl FnMut()) -> f64 {
    timed_how(reps, false, f)
}

/// The median (or with `fastest` the minimum) wall time of `reps` runs.
fn timed_how(reps: usize, fastest: bool, mut f: impl FnMut()) -> f64 {
    let v: Vec<f64> = (0..reps)
        .map(|_| {
            let t0 = Instant::now();
            f();
            t0.elapsed().as_secs_f64()
        })
        .collect();
    summary(v, fastest)
}

/// The median of `times`, or with `fastest` their minimum.
fn summary(times: Vec<f64>, fastest: bool) -> f64 {
    if fastest {
        times.iter().copied().fold(f64::INFINITY, f64::min)
    } else {
        median(times)
    }
}

/// The storm scenario of a checkout at `root`, `hours` long, recording
/// every second, with absolute FMU paths; written into `dir`. Without
/// `plots`, its `[[plot]]` tables are left out (the same run and record,
/// no figures drawn).
fn storm_file(root: &Path, hours: f64, dir: &Path, plots: bool) -> PathBuf {
    storm_file_with(root, hours, dir, plots, "")
}

/// [`storm_file`] with `extra` lines added to the plant's start values.
fn storm_file_with(root: &Path, hours: f64, dir: &Path, plots: bool, extra: &str) -> PathBuf {
    let text = std::fs::read_to_string(root.join("scenarios/storm.toml")).unwrap();
    let hs = "\"env.hs\" = \"4.9 m\"\n";
    assert!(text.contains(hs));
    let text = text.replacen(hs, &format!("{hs}{extra}"), 1);
    let fmu = root.join("target/fmu");
    let mut text = text
        .replace("stop = 3600.0", &format!("stop = {}", hours * 3600.0))
        .replace("../target/fmu", &fmu.display().to_string())
        .replace("interval = 0.5", "interval = 1.0");
    if !plots {
        // Each [[plot]] table runs to the next table header.
        let mut kept = Vec::new();
        let mut in_plot = false;
        for line in text.lines() {
            if line.starts_with('[') {
                in_plot = line.trim() == "[[plot]]" || line.starts_with("[[plot.");
            }
            if !in_plot {
                kept.push(line);
            }
        }
        text = kept.join("\n") + "\n";
        assert!(!text.contains("[[plot]]"));
    }
    let p = dir.join(format!("storm-{hours}h-{plots}-{}.toml", extra.len()));
    std::fs::write(&p, text).unwrap();
    p
}

/// Wall time of `dp-master run` of a checkout on its storm.
fn child_run(root: &Path, hours: f64, reps: usize, plots: bool) -> f64 {
    child_run_with(root, hours, reps, plots, "")
}

/// The sea of the baseline checkouts before the convergence study: 200
/// components over 0.15–3.0 rad/s (today's default: 400 over 0.2–2.0).
const OLD_SEA: &str = "\"env.wave_components\" = 200\n\"env.wave_omega_min\" = \"0.15 rad/s\"\n\"env.wave_omega_max\" = \"3.0 rad/s\"\n";

/// [`child_run`] with `extra` plant start values.
fn child_run_with(root: &Path, hours: f64, reps: usize, plots: bool, extra: &str) -> f64 {
    let dir = tempfile::tempdir().unwrap();
    let sc = storm_file_with(root, hours, dir.path(), plots, extra);
    let bin = root.join("target/release/dp-master");
    timed(reps, || {
        dp_tests::succeeded(
            Command::new(&bin)
                .arg("run")
                .arg(&sc)
                .arg("--out")
                .arg(dir.path().join("out")),
        );
    })
}

/// The storm in-process: the same models, the same scenario values (the
/// storm file `dp-master run` runs, resolved as the master resolves it:
/// heading, warm start, reference) and the same work per step as through
/// the FMUs (the plant's outputs when they are read: every fifth plant
/// step, for the controller, whose samples also serve the recording).
/// With `record`, every output of both models is written every second into
/// a CSV by the master's own writer, as `dp-master run` records the storm.
/// With `setup` the models are built from the scenario and their data sets
/// inside the timing (the master's job), else only the simulation is timed
/// (for the cost against components and time). `extra`: more plant start
/// values, as for the child runs.
fn in_process(
    root: &Path,
    hours: f64,
    extra: &str,
    setup: bool,
    record: Option<&Path>,
    reps: usize,
) -> f64 {
    use dp_master::record::{CsvRecorder, Signal};
    use dp_master::slave::VarInfo;
    let dir = tempfile::tempdir().unwrap();
    let scenario = storm_file_with(root, hours, dir.path(), false, extra);
    let outputs = |vars: &'static [fmi2_export::Var]| -> Vec<usize> {
        (0..vars.len())
            .filter(|&i| vars[i].causality == fmi2_export::Causality::Output)
            .filter(|&i| vars[i].ty != fmi2_export::VarType::String)
            .collect()
    };
    let (pvars, cvars) = (dp_plant::fmu::VARS, dp_controller::fmu::VARS);
    let (pout, cout) = (outputs(pvars), outputs(cvars));
    let signals = || -> Vec<Signal> {
        let sig = |slave: usize, prefix: &str, v: &fmi2_export::Var, vr: usize| Signal {
            slave,
            var: VarInfo {
                name: v.name.to_string(),
                vr: vr as u32,
                ty: fmi2_import::VarType::Real,
                causality: v.causality,
                variability: v.variability,
                unit: v.unit.map(str::to_string),
            },
            column: format!("{prefix}.{}", v.name),
        };
        let a = pout.iter().map(|&i| sig(0, "plant", &pvars[i], i));
        let b = cout.iter().map(|&i| sig(1, "controller", &cvars[i], i));
        a.chain(b).collect()
    };
    // reps = 0: the fastest of five (the machine's noise only ever adds).
    let (n, fastest) = if reps == 0 { (5, true) } else { (reps, false) };
    let times: Vec<f64> = (0..n)
        .map(|_| {
            // With `setup`, the models are built from the scenario and their
            // data sets inside the timing, as the master and the FMU instances
            // build them; without, only the simulation is timed.
            let t_setup = Instant::now();
            let m =
                dp_studies::models::from_scenario(&scenario, &[], "plant", "controller").unwrap();
            let t0 = if setup { t_setup } else { Instant::now() };
            let paper = m.paper().unwrap();
            let (plant, p, ctrl, cp) =
                (&m.plant, &m.plant.params, &paper.controller, &paper.params);
            let mut s = plant.init(0.0);
            let mut cs = paper.state.clone();
            let mut o = plant.outputs(&s, p);
            let mut rec = record.map(|f| CsvRecorder::create(f, signals()).unwrap());
            let (mut pv, mut cv) = (
                fmi2_export::Values::from_table(pvars),
                fmi2_export::Values::from_table(cvars),
            );
            let mut row = Vec::with_capacity(pout.len() + cout.len());
            let n = (hours * 3600.0 / 0.5).round() as u64;
            for k in 0..=n {
                // As a Jacobi master steps the FMUs: at each 0.5 s the plant
                // steps with the commands the controller published then (its
                // sample of 0.5 s before: one sample of delay; none yet at the
                // start), while the controller samples the plant's outputs of
                // now; the record holds both as they are published.
                if let Some(r) = rec.as_mut().filter(|_| k % 2 == 0) {
                    use dp_master::algorithm::Observer;
                    dp_plant::fmu::write_outputs(&o, &mut pv);
                    dp_controller::fmu::write_outputs(&cs, &mut cv);
                    row.clear();
                    row.extend(pout.iter().map(|&i| pv.num[i]));
                    row.extend(cout.iter().map(|&i| cv.num[i]));
                    r.sample(k, k as f64 * 0.5, &row).unwrap();
                }
                if k == n {
                    break;
                }
                let cmd = cs.out.pitch;
                let inputs = dp_controller::controller::Inputs {
                    reference: m.reference,
                    ..dp_tests::sensor_inputs(&o)
                };
                ctrl.sample(&mut cs, cp, &inputs);
                for j in 1..=5 {
                    plant.step(&mut s, p, &cmd, (k * 5 + j) as f64 * 0.1);
                }
                // The outputs where the FMU path computes them: when they are
                // read (the controller's sample every 0.5 s; the recording
                // every 1 s falls on the same steps).
                o = plant.outputs(&s, p);
            }
            if let Some(r) = rec.as_mut() {
                use dp_master::algorithm::Observer;
                r.finish().unwrap();
            }
            std::hint::black_box(&o);
            t0.elapsed().as_secs_f64()
        })
        .collect();
    summary(times, fastest)
}

/// The ratio master / in-process of paired runs of the same job: the
/// median of the pairs' ratios with its quartiles, and the ratio of the
/// fastest run of each (the machine's noise only ever adds time, so the
/// fastest runs are the least disturbed).
fn boundary_summary(pairs: &[(f64, f64)]) -> String {
    let mut r: Vec<f64> = pairs.iter().map(|p| p.0 / p.1).collect();
    r.sort_by(f64::total_cmp);
    let fastest = |f: fn(&(f64, f64)) -> f64| pairs.iter().map(f).fold(f64::INFINITY, f64::min);
    let (m, i) = (fastest(|p| p.0), fastest(|p| p.1));
    format!(
        "master / in-process: median of {} paired ratios {:.3} (quartiles {:.3} to {:.3}); fastest runs {m:.3} s / {i:.3} s = {:.3}",
        r.len(),
        median(r.clone()),
        r[r.len() / 4],
        r[(3 * r.len()) / 4],
        m / i
    )
}

/// The same job through `dp-master run` (no plots) and in-process with the
/// record into `rec`, timed one after the other; the order alternates
/// with `k` (so that a drift of the machine's speed within a pair falls
/// on either side equally often). (master, in-process) seconds.
fn same_job_pair(root: &Path, hours: f64, rec: &Path, k: usize) -> (f64, f64) {
    if k.is_multiple_of(2) {
        let m = child_run(root, hours, 1, false);
        (m, in_process(root, hours, "", true, Some(rec), 1))
    } else {
        let i = in_process(root, hours, "", true, Some(rec), 1);
        (child_run(root, hours, 1, false), i)
    }
}

/// Whether the in-process loop's record `rec` is the master's: the same
/// storm through `dp-master run` (no plots), its results.csv compared with
/// `rec` byte for byte.
fn same_job(root: &Path, hours: f64, rec: &Path) -> String {
    let dir = tempfile::tempdir().unwrap();
    let sc = storm_file(root, hours, dir.path(), false);
    let out = dir.path().join("out");
    dp_tests::succeeded(
        Command::new(root.join("target/release/dp-master"))
            .arg("run")
            .arg(&sc)
            .arg("--out")
            .arg(&out),
    );
    let (a, b) = (
        std::fs::read(out.join("results.csv")).unwrap(),
        std::fs::read(rec).unwrap(),
    );
    if a == b {
        format!(
            "the same job: the in-process record equals the master's results.csv ({} bytes)",
            a.len()
        )
    } else {
        let line = a
            .split(|c| *c == b'\n')
            .zip(b.split(|c| *c == b'\n'))
            .position(|(x, y)| x != y);
        format!("NOT the same job: the in-process record differs from the master's results.csv (first at line {line:?}; {} and {} bytes)", b.len(), a.len())
    }
}

/// Seconds per FMU step of two oscillators through the master; `trivial`:
/// they hold their state with one sub-step (a step that does nothing but
/// the FMI bookkeeping), else they integrate with four RK4 sub-steps.
fn oscillators(ticks: u64, trivial: bool) -> f64 {
    let values = if trivial {
        "[instance.values]\nsubsteps = 1\nfrozen = true\n"
    } else {
        ""
    };
    let toml = format!(
        "stop = {}\nbase_step = 0.01\n[[instance]]\nname = \"a\"\nfmu = \"{{oscillator}}\"\n{values}[[instance]]\nname = \"b\"\nfmu = \"{{oscillator}}\"\n{values}[record]\ninterval = {}\nvariables = [\"a.x\"]\n",
        ticks as f64 * 0.01,
        ticks as f64 * 0.01
    );
    // The fastest of five: the per-step figures are differences of two
    // run lengths, and the machine's noise only ever adds.
    timed_how(5, true, || {
        dp_tests::run_toml(&toml);
    }) / (2 * ticks) as f64
}

/// Peak resident memory (kB) of a `dp-master run`, by /usr/bin/time.
fn peak_rss(root: &Path, hours: f64) -> Option<f64> {
    let dir = tempfile::tempdir().unwrap();
    let sc = storm_file(root, hours, dir.path(), true);
    let out = Command::new("/usr/bin/time")
        .arg("-v")
        .arg(root.join("target/release/dp-master"))
        .arg("run")
        .arg(&sc)
        .arg("--out")
        .arg(dir.path().join("out"))
        .output()
        .ok()?;
    String::from_utf8_lossy(&out.stderr)
        .lines()
        .find_map(|l| l.trim().strip_prefix("Maximum resident set size (kbytes):"))
        .and_then(|x| x.trim().parse().ok())
}

/// Wall time of a campaign of eight one-hour storms (eight seeds) on `jobs`
/// workers (each case a child process, as campaigns run them).
fn campaign(root: &Path, jobs: usize) -> f64 {
    let dir = tempfile::tempdir().unwrap();
    let sc = storm_file(root, 1.0, dir.path(), true);
    let file = dir.path().join("campaign.toml");
    std::fs::write(
        &file,
        format!(
            "scenario = \"{}\"\noutput = \"{}\"\nseed = 1\nseeds = 8\nseed_variables = [\"plant.seed\"]\n",
            sc.display(),
            dir.path().join("out").display()
        ),
    )
    .unwrap();
    timed(1, || {
        dp_tests::succeeded(
            Command::new(root.join("target/release/dp-master"))
                .args(["campaign", "run"])
                .arg(&file)
                .args(["--fresh", "--jobs", &jobs.to_string()]),
        );
    })
}

fn verdict(ok: bool) -> &'static str {
    if ok {
        "met"
    } else {
        "MISSED"
    }
}

/// The number of runs `DP_BENCH_REPS` asks for (the parts run alone), else
/// `default`.
fn bench_reps(default: usize) -> usize {
    std::env::var("DP_BENCH_REPS")
        .ok()
        .and_then(|r| r.parse().ok())
        .unwrap_or(default)
}

fn main() {
    let root = dp_tests::root();
    let hours = 3.0;
    let only = std::env::var("DP_BENCH_ONLY").ok();
    if only.as_deref() == Some("inproc") {
        // In-process with and without the record, in turn.
        let scratch = tempfile::tempdir().unwrap();
        let rec = scratch.path().join("results.csv");
        for _ in 0..4 {
            let a = in_process(&root, hours, "", true, None, 1);
            let b = in_process(&root, hours, "", true, Some(&rec), 1);
            println!("in-process without the record {a:.3} s, with it {b:.3} s");
        }
        println!("{}", same_job(&root, hours, &rec));
        return;
    }
    if only.as_deref() == Some("record") {
        // The in-process job with its record alone, five times (to profile
        // beside `dp-master run` of the same storm).
        let scratch = tempfile::tempdir().unwrap();
        let rec = scratch.path().join("results.csv");
        let reps = bench_reps(5);
        for _ in 0..reps {
            let b = in_process(&root, hours, "", true, Some(&rec), 1);
            println!("in-process with the record {b:.3} s");
        }
        return;
    }
    if only.as_deref() == Some("boundary") {
        // Section 2's pairs alone (for work on the FMI boundary and the master).
        let scratch = tempfile::tempdir().unwrap();
        let rec = scratch.path().join("results.csv");
        let reps = bench_reps(15);
        let pairs: Vec<(f64, f64)> = (0..reps)
            .map(|k| {
                let (m, i) = same_job_pair(&root, hours, &rec, k);
                println!(
                    "master without plots {m:.3} s, in-process with the record {i:.3} s: {:.3}",
                    m / i
                );
                (m, i)
            })
            .collect();
        println!("{}", boundary_summary(&pairs));
        return;
    }
    println!("== 1. the three-hour storm (recording every second)");
    // Five runs; with a baseline, this build and the baseline in turn (the
    // machine's speed drifts: each pair shares its moment) and the median of
    // the pairs' ratios.
    let baseline = std::env::var_os("DP_BENCH_BASELINE").map(PathBuf::from);
    let runs: Vec<(f64, Option<(f64, f64)>)> = (0..5)
        .map(|_| {
            let t = child_run(&root, hours, 1, true);
            let b = baseline.as_ref().map(|b| {
                (
                    child_run(b, hours, 1, true),
                    child_run_with(&root, hours, 1, true, OLD_SEA),
                )
            });
            (t, b)
        })
        .collect();
    let master = median(runs.iter().map(|r| r.0).collect());
    let fastest = runs.iter().map(|r| r.0).fold(f64::INFINITY, f64::min);
    println!(
        "dp-master run, this build:                  {master:.3} s ({:.0}x real time; fastest of 5 {fastest:.3} s)",
        hours * 3600.0 / master
    );
    let speedup = baseline.as_ref().map(|b| {
        let t = median(runs.iter().filter_map(|r| r.1.map(|x| x.0)).collect());
        let old = median(runs.iter().filter_map(|r| r.1.map(|x| x.1)).collect());
        let up = median(runs.iter().filter_map(|r| r.1.map(|x| x.0 / r.0)).collect());
        let like = median(runs.iter().filter_map(|r| r.1.map(|x| x.0 / x.1)).collect());
        println!("dp-master run, baseline {}: {t:.3} s", b.display());
        println!("this build on the baseline's sea (200 components, 0.15-3.0 rad/s): {old:.3} s");
        println!("speed-up over the baseline: {like:.2}x on the same sea, {up:.2}x with today's default sea of twice the components (medians of 5 paired runs)");
        (like, up)
    });
    if baseline.is_none() {
        println!("baseline: set DP_BENCH_BASELINE to a checkout with target/release/dp-master and target/fmu");
    }
    if only.as_deref() == Some("storm") {
        return;
    }
    println!("== 2. in-process, the same models and outputs");
    let inproc = in_process(&root, hours, "", true, None, 0);
    let scratch = tempfile::tempdir().unwrap();
    // The same job both ways, run in turn nine times (the machine's speed
    // drifts: each pair shares its moment), the median of the pairs' ratios.
    let rec = scratch.path().join("results.csv");
    let pairs: Vec<(f64, f64)> = (0..15)
        .map(|k| same_job_pair(&root, hours, &rec, k))
        .collect();
    let master_np = median(pairs.iter().map(|p| p.0).collect());
    let inproc_rec = median(pairs.iter().map(|p| p.1).collect());
    let boundary = median(pairs.iter().map(|p| p.0 / p.1).collect());
    let boundary_text = boundary_summary(&pairs);
    println!("in-process, no record:                      {inproc:.3} s (fastest of 5)");
    println!("{}", same_job(&root, hours, &rec));
    println!("in-process, the same record as the master:  {inproc_rec:.3} s");
    println!("dp-master run, the same without its plots:  {master_np:.3} s");
    println!(
        "through the master (no plots) / in-process with the record: {boundary:.3} (median of 15 paired runs, in alternating order); with the plots {:.3}; in-process without the record {:.3}",
        master / inproc_rec,
        master / inproc
    );
    println!("{boundary_text}");
    println!("== 3. the master per FMU step, two oscillators");
    // Per FMU step at the margin: the difference of two runs, so that the
    // fixed cost of a run (start-up, unpacking, files) is not spread over
    // the steps (the Python loops below time their stepping loop only).
    let total = |ticks: u64, trivial: bool| oscillators(ticks, trivial) * (2 * ticks) as f64;
    let (t1, t10) = (total(100_000, true), total(1_000_000, true));
    let early = (t10 - t1) / (2.0 * 900_000.0);
    // Slowdown with simulated time: the integrating oscillator (the one a
    // subnormal trap would slow), per step from tick 1e5 to 1e6 against
    // from 1e6 to 3e6 (to 30,000 s of simulated time).
    let (i1, i10, i30) = (
        total(100_000, false),
        total(1_000_000, false),
        total(3_000_000, false),
    );
    let integrating = (i10 - i1) / (2.0 * 900_000.0);
    let late = (i30 - i10) / (2.0 * 2_000_000.0);
    println!(
        "dp-master, trivial steps: {:.4} µs per FMU step from tick 1e5 to 1e6 (whole runs of 1e5 / 1e6 ticks {:.3} / {:.3} s); integrating (4 RK4 sub-steps): {:.4} µs from tick 1e5 to 1e6, {:.4} µs from 1e6 to 3e6 (ratio {:.2})",
        early * 1e6,
        t1,
        t10,
        integrating * 1e6,
        late * 1e6,
        late / integrating
    );
    let py = root.join(".venv/bin/python");
    let fmu = root.join("target/fmu/oscillator.fmu");
    let others = Command::new(&py)
        .arg(root.join("tests/bench/overhead.py"))
        .arg(&fmu)
        .arg("100000")
        .output()
        .ok()
        .filter(|o| o.status.success())
        .and_then(|o| {
            let s = String::from_utf8_lossy(&o.stdout).to_string();
            let v: serde_json::Value = serde_json::from_str(s.lines().last()?).ok()?;
            Some((
                v["fmpy_us_per_step"].as_f64()?,
                v["libcosim_us_per_fmu_step"].as_f64()?,
            ))
        });
    match others {
        Some((f, c)) => println!("trivial steps: fmpy loop {f:.3} µs per step ({:.0}x the master); libcosim {c:.3} µs per FMU step ({:.0}x)", f / (early * 1e6), c / (early * 1e6)),
        None => println!("fmpy/libcosim: not measured (needs {} from scripts/test.sh)", py.display()),
    }
    println!("== 4. cost against wave components and simulated time (in-process, the simulation alone: the models' set-up is a fixed cost, outside these timings)");
    // Five rounds over all the points in turn (the machine's slow phases
    // last seconds: each round meets them alike), the fastest per point
    // (noise only ever adds).
    let fastest_of_rounds = |points: &[(f64, String)]| -> Vec<f64> {
        let mut best = vec![f64::INFINITY; points.len()];
        for _ in 0..5 {
            for (b, (h, extra)) in best.iter_mut().zip(points) {
                *b = b.min(in_process(&root, *h, extra, false, None, 1));
            }
        }
        best
    };
    let counts = [50usize, 100, 200, 400];
    let sweep: Vec<(f64, String)> = counts
        .iter()
        .map(|n| (1.0, format!("\"env.wave_components\" = {n}\n")))
        .collect();
    let per_n: Vec<(f64, f64)> = counts
        .iter()
        .zip(fastest_of_rounds(&sweep))
        .map(|(n, t)| (*n as f64, t))
        .collect();
    for (n, t) in &per_n {
        println!("{n:>4} components: {t:.3} s per simulated hour (fastest of 5 rounds)");
    }
    // Linear: the 100 and 200 points on the line through 50 and 400.
    let (a, b) = (per_n[0], per_n[3]);
    let line = |n: f64| a.1 + (b.1 - a.1) * (n - a.0) / (b.0 - a.0);
    let dev = per_n[1..3]
        .iter()
        .map(|(n, t)| (t / line(*n) - 1.0).abs())
        .fold(0.0, f64::max);
    println!(
        "largest deviation from linear in the components: {:.1} %",
        100.0 * dev
    );
    // Linear in time: 2 h on the line through 1 h and 3 h (a fixed cost,
    // the line's intercept, allowed: the start's transient, caches).
    let lengths = [1.0, 2.0, 3.0];
    let runs: Vec<(f64, String)> = lengths.iter().map(|h| (*h, String::new())).collect();
    let per_h = fastest_of_rounds(&runs);
    let slope = (per_h[2] - per_h[0]) / 2.0;
    let time_dev = (per_h[1] / (per_h[0] + slope) - 1.0).abs();
    println!(
        "1 h / 2 h / 3 h in-process {:.3} / {:.3} / {:.3} s (fastest of 5 rounds): {slope:.3} s per hour plus {:.3} s; 2 h {:.1} % off the line through 1 h and 3 h",
        per_h[0],
        per_h[1],
        per_h[2],
        per_h[0] - slope,
        100.0 * time_dev
    );
    println!("== 5. a campaign of 8 one-hour storms");
    // 1 and 2 workers in turn, three pairs, the median of the ratios.
    let pairs: Vec<(f64, f64)> = (0..3)
        .map(|_| (campaign(&root, 1), campaign(&root, 2)))
        .collect();
    let (c1, c2) = (
        median(pairs.iter().map(|p| p.0).collect()),
        median(pairs.iter().map(|p| p.1).collect()),
    );
    let workers = median(pairs.iter().map(|p| p.0 / p.1).collect());
    println!(
        "1 worker {c1:.2} s, 2 workers {c2:.2} s: speed-up {workers:.2} (median of 3 paired runs)"
    );
    println!("== 6. peak memory of dp-master run, recording every second");
    let m1 = peak_rss(&root, 1.0);
    let m3 = peak_rss(&root, 3.0);
    println!("1 h: {:?} kB, 3 h: {:?} kB", m1, m3);
    println!("== targets (issue 14)");
    println!(
        "1. storm through the master < 0.54 s: {:.3} s, {}",
        master,
        verdict(master < 0.54)
    );
    if let Some((like, up)) = speedup {
        println!(
            "1. at least 3.2x faster than the baseline on the same storm: {like:.2}x, {} (with today's default sea, which has twice the components: {up:.2}x)",
            verdict(like >= 3.2)
        );
    }
    println!(
        "2. in-process and master, the same job (run and record), within 10 %: {:.1} % (median of the pairs), {}",
        100.0 * (boundary - 1.0),
        verdict((boundary - 1.0).abs() <= 0.1)
    );
    if let Some((f, c)) = others {
        println!(
            "3. 20x below fmpy, 100x below libcosim: {:.0}x, {:.0}x, {}",
            f / (early * 1e6),
            c / (early * 1e6),
            verdict(f / (early * 1e6) >= 20.0 && c / (early * 1e6) >= 100.0)
        );
    }
    println!(
        "3. no slowdown with simulated time: per step late/early {:.2}, {}",
        late / integrating,
        verdict(late / integrating < 1.2)
    );
    println!(
        "4. linear in components (within 15 %): {:.1} %, {}",
        100.0 * dev,
        verdict(dev < 0.15)
    );
    println!(
        "4. linear in simulated time (2 h within 10 % of the line through 1 h and 3 h): {:.1} %, {}",
        100.0 * time_dev,
        verdict(time_dev <= 0.1)
    );
    println!(
        "4. campaign on 2 workers at least 1.8x: {:.2}x, {}",
        workers,
        verdict(workers >= 1.8)
    );
    if let (Some(a), Some(b)) = (m1, m3) {
        println!("4. memory of a 3-h run < 50 MB and independent of duration: {:.1} MB (1 h {:.1} MB), {}", b / 1024.0, a / 1024.0, verdict(b < 50.0 * 1024.0 && b < 1.2 * a));
    }
}
