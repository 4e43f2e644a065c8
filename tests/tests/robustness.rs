//! Issue 11: what an attacker or a demanding user does to the master, and
//! what must hold: nothing lost or silently wrong, every bad input refused
//! before the first step with a message that names it.

use dp_tests::{fmu, master_exe, scratch};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// Run the master, killed after `secs` (a hang is a failure, not a stuck test).
fn master_within(args: &[&str], dir: &Path, secs: u64) -> (bool, String) {
    let mut child = Command::new(master_exe())
        .args(args)
        .current_dir(dir)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    loop {
        if child.try_wait().unwrap().is_some() {
            break;
        }
        if t0.elapsed() > Duration::from_secs(secs) {
            child.kill().unwrap();
            let _ = child.wait();
            panic!("dp-master {args:?} still running after {secs} s (killed)");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let o = child.wait_with_output().unwrap();
    (
        o.status.success(),
        format!(
            "{}{}",
            String::from_utf8_lossy(&o.stdout),
            String::from_utf8_lossy(&o.stderr)
        ),
    )
}

fn run(dir: &Path, args: &[&str]) -> (bool, String) {
    master_within(args, dir, 60)
}

/// A one-oscillator scenario; `extra` is appended.
fn osc_scenario(stop: &str, extra: &str) -> String {
    format!(
        "stop = {stop}\nbase_step = 0.01\n[[instance]]\nname = \"o\"\nfmu = \"{}\"\n[record]\ninterval = 0.1\nvariables = [\"o.x\", \"o.v\"]\n[[headline]]\nname = \"max x\"\nvariable = \"o.x\"\nstat = \"max\"\n{extra}",
        fmu("oscillator").display()
    )
}

/// Two oscillators, `a` feeding `b` through `from -> to`.
fn pair(from: &str, to: &str) -> String {
    let f = fmu("oscillator");
    format!(
        "stop = 1.0\nbase_step = 0.01\n[[instance]]\nname = \"a\"\nfmu = \"{0}\"\n[[instance]]\nname = \"b\"\nfmu = \"{0}\"\n[[connection]]\nfrom = \"a.{from}\"\nto = \"b.{to}\"\n",
        f.display()
    )
}

/// Item 1: a campaign resumed after its file, its scenario or an FMU
/// changed never answers with the old results under the new values.
#[test]
fn a_changed_campaign_never_reports_old_results() {
    let d = scratch("robust_campaign_change");
    write(&d, "base.toml", &osc_scenario("1.0", ""));
    write(
        &d,
        "camp.toml",
        "scenario = \"base.toml\"\noutput = \"c\"\nseed = 7\nseeds = 1\n[grid]\n\"o.x0\" = [1.0, 2.0]\n",
    );
    let (ok, out) = run(&d, &["campaign", "run", "camp.toml", "--jobs", "1"]);
    assert!(
        ok && out.contains("2 cases run, 0 already complete"),
        "{out}"
    );
    // The grid changes: case 0 is now x0 = 3.
    write(
        &d,
        "camp.toml",
        "scenario = \"base.toml\"\noutput = \"c\"\nseed = 7\nseeds = 1\n[grid]\n\"o.x0\" = [3.0, 2.0]\n",
    );
    let (ok, out) = run(&d, &["campaign", "run", "camp.toml", "--jobs", "1"]);
    assert!(!ok, "a resume over changed cases must refuse: {out}");
    assert!(
        out.contains("case-0000")
            && out.contains("o.x0 = 3.0 planned, 1.0 recorded")
            && !out.contains("case-0001:")
            && out.contains("--fresh"),
        "the message names the case, the difference and how to start afresh: {out}"
    );
    // collect shows the stale case as stale, never with the old figures.
    let (ok, out) = run(&d, &["campaign", "collect", "camp.toml"]);
    assert!(ok, "{out}");
    let table = std::fs::read_to_string(d.join("c/summary.csv")).unwrap();
    let row0 = table.lines().nth(1).unwrap();
    assert!(
        row0.contains(",stale,") && row0.contains("\"3.0\""),
        "{table}"
    );
    assert!(table.lines().nth(2).unwrap().contains(",ok,"), "{table}");
    // --fresh runs everything again, for the new values.
    let (ok, out) = run(
        &d,
        &["campaign", "run", "camp.toml", "--jobs", "1", "--fresh"],
    );
    assert!(
        ok && out.contains("2 cases run, 0 already complete"),
        "{out}"
    );
    let table = std::fs::read_to_string(d.join("c/summary.csv")).unwrap();
    let max_x: f64 = table
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .nth(5)
        .unwrap()
        .parse()
        .unwrap();
    assert!(
        (max_x - 3.0).abs() < 1e-9,
        "case 0 ran with x0 = 3: {table}"
    );
    // A changed scenario (same campaign file) is stale too.
    write(&d, "base.toml", &osc_scenario("2.0", ""));
    let (ok, out) = run(&d, &["campaign", "run", "camp.toml", "--jobs", "1"]);
    assert!(!ok && out.contains("the scenario file changed"), "{out}");
}

/// Item 2: a plot's file stays inside the output folder and never takes
/// the run's own files.
#[test]
fn plot_files_are_confined_to_the_output_folder() {
    let d = scratch("robust_plot_names");
    let outside = d.join("x.svg");
    let abs = d.join("abs.svg");
    for (name, why) in [
        ("results.csv", "overwrite"),
        ("summary.json", "overwrite"),
        ("../x.svg", "plain file name"),
        (abs.to_str().unwrap(), "plain file name"),
        ("sub/y.svg", "plain file name"),
        (".hidden.svg", "plain file name"),
        ("plot.png", "must end in .svg"),
    ] {
        let plot = format!("[[plot]]\nfile = \"{name}\"\n[[plot.channels]]\nvariable = \"o.x\"\n");
        write(&d, "s.toml", &osc_scenario("1.0", &plot));
        let (ok, out) = run(&d, &["run", "s.toml", "--out", "out/run"]);
        assert!(!ok, "plot file {name:?} must be refused: {out}");
        assert!(out.contains(name) && out.contains(why), "{name}: {out}");
        assert!(
            !d.join("out/run/results.csv").exists(),
            "{name}: refused before the run"
        );
    }
    assert!(
        !outside.exists() && !abs.exists(),
        "nothing written outside"
    );
    let two = "[[plot]]\nfile = \"a.svg\"\n[[plot.channels]]\nvariable = \"o.x\"\n[[plot]]\nfile = \"a.svg\"\n[[plot.channels]]\nvariable = \"o.v\"\n";
    write(&d, "s.toml", &osc_scenario("1.0", two));
    let (ok, out) = run(&d, &["run", "s.toml", "--out", "out/run"]);
    assert!(!ok && out.contains("used by two plots"), "{out}");
}

/// Item 3: connections are checked for type and unit.
#[test]
fn connections_are_checked_for_type_and_unit() {
    let d = scratch("robust_connections");
    for (from, to, expect) in [
        (
            "steps",
            "force",
            "an Integer steps cannot feed a Real force",
        ),
        (
            "moving",
            "force",
            "a Boolean moving cannot feed a Real force",
        ),
        (
            "label_out",
            "force",
            "a String label_out cannot feed a Real force",
        ),
        ("x", "force", "unit m does not convert to unit N"),
        ("v", "force", "unit m/s does not convert to unit N"),
    ] {
        write(&d, "p.toml", &pair(from, to));
        let (ok, out) = run(&d, &["run", "p.toml", "--out", "out"]);
        assert!(!ok, "{from} -> {to} must be refused: {out}");
        assert!(
            out.contains(&format!("connection a.{from} -> b.{to}")) && out.contains(expect),
            "{from} -> {to}: {out}"
        );
    }
}

/// Item 4: an Integer value outside the FMI range, or not whole, is an
/// error naming the value given (not the saturated one).
#[test]
fn integers_are_never_saturated_or_truncated() {
    let d = scratch("robust_integers");
    write(&d, "s.toml", &osc_scenario("1.0", ""));
    let (ok, out) = run(
        &d,
        &[
            "run",
            "s.toml",
            "--out",
            "o",
            "--set",
            "o.substeps=3000000000",
        ],
    );
    assert!(
        !ok && out.contains("3000000000") && out.contains("range of an FMI Integer"),
        "{out}"
    );
    assert!(!out.contains("2147483647 "), "{out}");
    let (ok, out) = run(
        &d,
        &["run", "s.toml", "--out", "o", "--set", "o.substeps=2.7"],
    );
    assert!(!ok && out.contains("2.7 is not a whole number"), "{out}");
    // A Real given outside the model description's range is refused up front.
    let (ok, out) = run(&d, &["run", "s.toml", "--out", "o", "--set", "o.c=-5"]);
    assert!(
        !ok && out.contains("-5") && out.contains("outside the range of c"),
        "{out}"
    );
}

/// Item 6: a run into a folder that holds an earlier run removes what it
/// will rewrite before it starts, so a run killed midway leaves no old
/// summary or plot beside its partial CSV.
#[test]
fn a_rerun_never_leaves_old_results_beside_new_ones() {
    let d = scratch("robust_rerun");
    let plot = "[[plot]]\nfile = \"fig.svg\"\n[[plot.channels]]\nvariable = \"o.x\"\n";
    write(&d, "s.toml", &osc_scenario("2.0", plot));
    let (ok, out) = run(&d, &["run", "s.toml", "--out", "out"]);
    assert!(ok, "{out}");
    assert!(d.join("out/summary.json").is_file() && d.join("out/fig.svg").is_file());
    // The same folder, a run whose FMU kills the process at 1 s.
    let (ok, _) = run(
        &d,
        &[
            "run",
            "s.toml",
            "--out",
            "out",
            "--set",
            "o.test.abort_time=1.0",
        ],
    );
    assert!(!ok, "the process was aborted");
    assert!(
        !d.join("out/summary.json").exists(),
        "old summary left beside the partial CSV"
    );
    assert!(
        !d.join("out/fig.svg").exists(),
        "old plot left beside the partial CSV"
    );
    let csv = std::fs::read_to_string(d.join("out/results.csv")).unwrap();
    assert!(csv.lines().count() < 15, "the CSV is the new, partial one");
}

/// Item 7: the whole scenario is checked before the first step.
#[test]
fn bad_scenarios_fail_before_the_first_step() {
    let d = scratch("robust_validate_first");
    let long = "1000000.0"; // 1e8 steps: minutes if it ever started
    let cases: Vec<(String, &str)> = vec![
        (
            osc_scenario(
                long,
                "[[headline]]\nname = \"h\"\nvariable = \"o.x\"\nstat = \"maxx\"\n",
            ),
            "unknown variant `maxx`",
        ),
        (
            osc_scenario(
                long,
                "[[plot]]\nfile = \"../p.svg\"\n[[plot.channels]]\nvariable = \"o.x\"\n",
            ),
            "plain file name",
        ),
        (
            osc_scenario(
                long,
                "[[headline]]\nname = \"h\"\nvariable = \"o.x\"\nstat = \"max\"\nunit = \"kt\"\n",
            ),
            "unit kt does not fit",
        ),
        (
            osc_scenario("1000000.05", "").replace("name = \"o\"\n", "name = \"o\"\nstep = 10\n"),
            "does not divide",
        ),
    ];
    for (text, expect) in cases {
        write(&d, "s.toml", &text);
        let (ok, out) = master_within(&["run", "s.toml", "--out", "out"], &d, 20);
        assert!(!ok && out.contains(expect), "expected {expect:?}: {out}");
        assert!(
            !d.join("out/results.csv").exists(),
            "{expect}: no run started"
        );
    }
}

/// Item 8: `campaign plan` checks every case, and names each bad one.
#[test]
fn campaign_plan_checks_every_case() {
    let d = scratch("robust_plan_all");
    write(&d, "base.toml", &osc_scenario("1.0", ""));
    write(
        &d,
        "camp.toml",
        "scenario = \"base.toml\"\noutput = \"c\"\n[grid]\n\"o.x0\" = [\"1 m\", \"2 kt\", \"3 m\"]\n\"o.c\" = [0.1, -2.0]\n",
    );
    let (ok, out) = run(&d, &["campaign", "plan", "camp.toml"]);
    assert!(!ok, "{out}");
    assert!(out.contains("4 of 6 cases are invalid"), "{out}");
    for bad in ["case-0001", "case-0003", "case-0004", "case-0005"] {
        assert!(out.contains(bad), "{bad} named: {out}");
    }
    assert!(
        !out.contains("case-0000 (") && !out.contains("case-0002 ("),
        "{out}"
    );
    let camp0 = "scenario = \"base.toml\"\nseeds = 0\n";
    write(&d, "camp0.toml", camp0);
    let (ok, out) = run(&d, &["campaign", "plan", "camp0.toml"]);
    assert!(!ok && out.contains("seeds = 0"), "{out}");
}

/// Item 10: every time and step is finite, positive where it must be, and
/// countable in integer ticks; NaN fails every check.
#[test]
fn times_and_steps_are_finite_and_countable() {
    let d = scratch("robust_times");
    for (stop, base, expect) in [
        ("inf", "0.01", "stop = inf s must be a finite time"),
        ("nan", "0.01", "stop = NaN s must be a finite time"),
        ("1e300", "0.01", "more than a run can count exactly"),
        ("1.0", "inf", "base_step = inf s must be a positive"),
        (
            "1.0",
            "1e-10",
            "base_step = 0.0000000001 s must be a positive",
        ),
        ("1.0", "nan", "base_step = NaN s must be a positive"),
    ] {
        let text =
            osc_scenario(stop, "").replace("base_step = 0.01", &format!("base_step = {base}"));
        write(&d, "s.toml", &text);
        let (ok, out) = master_within(&["run", "s.toml", "--out", "out"], &d, 20);
        assert!(
            !ok && out.contains(expect),
            "stop {stop}, base {base}: expected {expect:?}: {out}"
        );
    }
}

/// Item 25: coercions that silently changed a scenario are errors.
#[test]
fn silent_coercions_are_errors() {
    let d = scratch("robust_coercions");
    let f = fmu("oscillator");
    let cases: Vec<(String, &str)> = vec![
        (
            osc_scenario("1.0", "").replace("name = \"o\"\n", "name = \"o\"\nstep = 0\n"),
            "step = 0",
        ),
        (
            osc_scenario("1.0", "[[event]]\ntime = nan\nset = { \"o.force\" = 1.0 }\n"),
            "event at NaN s: the time must be a finite time",
        ),
        (
            osc_scenario("1.0", "[[event]]\ntime = 5.0\nset = { \"o.force\" = 1.0 }\n"),
            "event at 5 s: the time must be",
        ),
        (
            osc_scenario("1.0", "").replace("interval = 0.1", "interval = nan"),
            "record.interval = NaN s",
        ),
        (
            format!("order = [\"o\"]\n{}", osc_scenario("1.0", "")),
            "method is jacobi",
        ),
        (
            format!(
                "stop = 1.0\nbase_step = 0.01\nmethod = \"gauss-seidel\"\norder = [\"a\", \"a\"]\n[[instance]]\nname = \"a\"\nfmu = \"{0}\"\n[[instance]]\nname = \"b\"\nfmu = \"{0}\"\n",
                f.display()
            ),
            "names instance \"a\" twice",
        ),
        (
            format!(
                "stop = 1.0\nbase_step = 0.1\nconnect_by_name = true\n[[instance]]\nname = \"plant\"\nfmu = \"{}\"\n[[instance]]\nname = \"controller\"\nfmu = \"{}\"\n[[event]]\ntime = 0.5\nset = {{ \"controller.sensor.pos_y\" = 1.0 }}\n",
                fmu("dp_plant").display(),
                fmu("dp_controller").display()
            ),
            "the event would have no effect",
        ),
    ];
    for (text, expect) in cases {
        write(&d, "s.toml", &text);
        let (ok, out) = run(&d, &["run", "s.toml", "--out", "out"]);
        assert!(
            !ok && out.contains(expect),
            "expected {expect:?}: {out}\n---\n{text}"
        );
    }
}
