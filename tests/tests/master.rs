//! The master through its command line: systems in TOML and SSP, integer
//! time, multi-rate, bad input, campaigns.

use dp_tests::{fmu, master, read_csv, root, scratch};
use std::path::Path;

fn write(dir: &Path, name: &str, text: &str) -> std::path::PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn closed_loop_toml(stop: f64) -> String {
    let plant = fmu("dp_plant");
    let ctrl = fmu("dp_controller");
    format!(
        r#"
stop = {stop}
base_step = 0.1
connect_by_name = true
[[instance]]
name = "plant"
fmu = "{}"
[instance.values]
"env.wind_speed" = "45 kt"
"env.wave_dir" = "150 deg"
"seed" = 3
[[instance]]
name = "controller"
fmu = "{}"
step = 5
[record]
interval = 0.5
variables = ["plant.ship.north", "plant.ship.east", "plant.ship.heading", "controller.demand.fy", "controller.cmd.pd_bow_1"]
"#,
        plant.display(),
        ctrl.display()
    )
}

#[test]
fn toml_and_ssp_give_identical_results() {
    let d = scratch("toml_ssp");
    let sc = write(&d, "loop.toml", &closed_loop_toml(120.0));
    let (ok, _, err) = master(&["run", sc.to_str().unwrap(), "--out", "a"], &d);
    assert!(ok, "{err}");
    for ext in ["ssd", "ssp"] {
        let ssp = format!("loop.{ext}");
        let (ok, _, err) = master(&["export-ssp", sc.to_str().unwrap(), &ssp], &d);
        assert!(ok, "{err}");
        // The same run settings, the system from the SSP file.
        let sc2 = write(
            &d,
            &format!("loop_{ext}.toml"),
            &format!(
                r#"stop = 120.0
system = "{ssp}"
[record]
interval = 0.5
variables = ["plant.ship.north", "plant.ship.east", "plant.ship.heading", "controller.demand.fy", "controller.cmd.pd_bow_1"]
"#
            ),
        );
        let out = format!("b_{ext}");
        let (ok, _, err) = master(&["run", sc2.to_str().unwrap(), "--out", &out], &d);
        assert!(ok, "{err}");
        let a = std::fs::read_to_string(d.join("a/results.csv")).unwrap();
        let b = std::fs::read_to_string(d.join(&out).join("results.csv")).unwrap();
        assert_eq!(a.lines().count(), 242, "header and 241 samples");
        assert!(a == b, "TOML and {ext} runs differ");
    }
    // The SSP file carries the libcosim prefixes and the multi-rate steps.
    let ssd = std::fs::read_to_string(d.join("loop.ssd")).unwrap();
    for needle in [
        "<ssd:SystemStructureDescription",
        "<ssc:Annotation type=\"com.opensimulationplatform\">",
        "<osp:FixedStepAlgorithm baseStepSize=\"0.1\"/>",
        "<osp:StepSizeHint value=\"0.5\"/>",
        "<ssv:Parameter name=\"env.wind_speed\"><ssv:Real value=\"23.15",
    ] {
        assert!(ssd.contains(needle), "{needle} missing in\n{ssd}");
    }
}

#[test]
fn multi_rate_and_integer_time_for_a_day() {
    let d = scratch("day");
    let sc = write(
        &d,
        "day.toml",
        &format!(
            r#"stop = 86400.0
base_step = 0.1
[[instance]]
name = "o"
fmu = "{}"
[instance.values]
"c" = 0.5
[record]
interval = 3600.0
variables = ["o.steps"]
"#,
            fmu("oscillator").display()
        ),
    );
    let (ok, _, err) = master(&["run", sc.to_str().unwrap(), "--out", "out"], &d);
    assert!(ok, "{err}");
    let (_, rows) = read_csv(&d.join("out/results.csv"));
    assert_eq!(rows.len(), 25);
    assert_eq!(
        rows.last().unwrap()[0],
        86400.0,
        "ends exactly on the stop time"
    );
    assert_eq!(
        rows.last().unwrap()[1],
        864000.0,
        "exactly 864000 steps of 0.1 s"
    );
    // Multi-rate: the controller samples every 0.5 s while the plant steps at 0.1 s.
    let sc = write(
        &d,
        "loop.toml",
        &closed_loop_toml(10.0)
            .replace("interval = 0.5", "interval = 0.1")
            .replace(
                "variables = [",
                "variables = [\"controller.ctrl.samples\", ",
            ),
    );
    let (ok, _, err) = master(&["run", sc.to_str().unwrap(), "--out", "loop"], &d);
    assert!(ok, "{err}");
    let (h, rows) = read_csv(&d.join("loop/results.csv"));
    assert_eq!(h[1], "controller.ctrl.samples");
    assert_eq!(rows.len(), 101);
    let samples: Vec<f64> = rows.iter().map(|r| r[1]).collect();
    assert_eq!(samples[5], 1.0);
    assert_eq!(samples[9], 1.0, "held between samples");
    assert_eq!(samples[10], 2.0);
    assert_eq!(*samples.last().unwrap(), 20.0);
}

#[test]
fn bad_input_gives_clear_errors_and_keeps_results() {
    let d = scratch("bad");
    // Truncated FMU.
    let bytes = std::fs::read(fmu("oscillator")).unwrap();
    std::fs::write(d.join("trunc.fmu"), &bytes[..bytes.len() / 2]).unwrap();
    let (ok, _, err) = master(&["simulate", "trunc.fmu", "--stop-time", "1"], &d);
    assert!(!ok);
    assert!(
        err.contains("trunc.fmu: not a valid FMU (zip) archive"),
        "{err}"
    );
    // Missing binary: an FMU with only a win64 folder.
    let unpacked = d.join("nobin");
    let z = zip::ZipArchive::new(std::fs::File::open(fmu("oscillator")).unwrap());
    z.unwrap().extract(&unpacked).unwrap();
    std::fs::remove_dir_all(unpacked.join("binaries/linux64")).unwrap();
    std::fs::create_dir_all(unpacked.join("binaries/win64")).unwrap();
    let (ok, _, err) = master(&["simulate", "nobin", "--stop-time", "1"], &d);
    assert!(!ok);
    assert!(
        err.contains("nobin: binaries/linux64/oscillator.so missing; platforms present: win64"),
        "{err}"
    );
    // Malformed model description.
    let md = unpacked.join("modelDescription.xml");
    let text = std::fs::read_to_string(&md).unwrap();
    std::fs::write(
        &md,
        text.replace(
            "causality=\"output\" variability=\"continuous\">\n      <Real unit=\"m\"/>",
            "causality=\"output\" variability=\"fixed\">\n      <Real unit=\"m\"/>",
        ),
    )
    .unwrap();
    let (ok, _, err) = master(&["simulate", "nobin", "--stop-time", "1"], &d);
    assert!(!ok);
    assert!(
        err.contains("variable x: causality=\"output\" with variability=\"fixed\" is not allowed"),
        "{err}"
    );
    std::fs::write(&md, "<fmiModelDescription").unwrap();
    let (ok, _, err) = master(&["simulate", "nobin", "--stop-time", "1"], &d);
    assert!(
        !ok && err.contains("modelDescription.xml is not well-formed XML"),
        "{err}"
    );
    // Unknown variable in a scenario, with the closest names.
    let osc = fmu("oscillator");
    let sc = write(
        &d,
        "unknown.toml",
        &format!(
            r#"stop = 1.0
base_step = 0.1
[[instance]]
name = "o"
fmu = "{}"
[instance.values]
"masss" = 2.0
"#,
            osc.display()
        ),
    );
    let (ok, _, err) = master(&["run", sc.to_str().unwrap(), "--out", "u"], &d);
    assert!(!ok);
    assert!(
        err.contains("unknown variable \"masss\" in instance o (oscillator); closest: mass"),
        "{err}"
    );
    // A unit that does not fit.
    let sc = write(
        &d,
        "unit.toml",
        &format!(
            r#"stop = 1.0
base_step = 0.1
[[instance]]
name = "o"
fmu = "{}"
[instance.values]
"x0" = "3 kt"
"#,
            osc.display()
        ),
    );
    let (ok, _, err) = master(&["run", sc.to_str().unwrap(), "--out", "u"], &d);
    assert!(!ok);
    assert!(
        err.contains("o.x0: unit kt does not fit the variable's unit m"),
        "{err}"
    );
    // An FMU that returns fmi2Error mid-run: message names instance, call and time; results kept.
    let sc = write(
        &d,
        "err.toml",
        &format!(
            r#"stop = 10.0
base_step = 0.1
[[instance]]
name = "o"
fmu = "{}"
[instance.values]
"test.error_time" = 5.0
[record]
variables = ["o.x"]
"#,
            osc.display()
        ),
    );
    let (ok, _, err) = master(&["run", sc.to_str().unwrap(), "--out", "e"], &d);
    assert!(!ok);
    assert!(
        err.contains("o: fmi2DoStep returned fmi2Error at t = 4.9")
            && err.contains("test.error_time = 5 reached"),
        "{err}"
    );
    let (_, rows) = read_csv(&d.join("e/results.csv"));
    assert_eq!(rows.len(), 50, "samples 0 .. 4.9 s are on disk");
    assert_eq!(rows.last().unwrap()[0], 4.9);
    let summary = std::fs::read_to_string(d.join("e/summary.json")).unwrap();
    assert!(summary.contains("\"status\": \"error\""), "{summary}");
    // A panic is fatal but the master reports it like an error.
    let (ok, _, err) = master(
        &[
            "simulate",
            osc.to_str().unwrap(),
            "--stop-time",
            "2",
            "--step-size",
            "0.1",
            "--start-value",
            "test.panic_time=1",
            "--output",
            "p.csv",
        ],
        &d,
    );
    assert!(!ok);
    assert!(
        err.contains("fmi2Fatal") && err.contains("panic inside fmi2DoStep"),
        "{err}"
    );
    assert_eq!(read_csv(&d.join("p.csv")).1.len(), 10);
}

#[test]
fn discarded_steps_are_retried_from_the_saved_state() {
    let d = scratch("discard");
    let osc = fmu("oscillator");
    let mk = |rollback: bool| {
        format!(
            r#"stop = 2.0
base_step = 0.2
[[instance]]
name = "o"
fmu = "{}"
rollback = {rollback}
[instance.values]
"test.discard_step" = 0.06
[record]
variables = ["o.x", "o.steps"]
"#,
            osc.display()
        )
    };
    let sc = write(&d, "d.toml", &mk(true));
    let (ok, _, err) = master(&["run", sc.to_str().unwrap(), "--out", "r"], &d);
    assert!(ok, "{err}");
    let (_, rows) = read_csv(&d.join("r/results.csv"));
    // Each 0.2 s step was split into halves twice (0.05 s steps): 4 FMU steps per master step.
    assert_eq!(rows.last().unwrap()[2], 40.0);
    // The result equals a run at 0.05 s without discards.
    let sc = write(
        &d,
        "ref.toml",
        &format!(
            r#"stop = 2.0
base_step = 0.05
[[instance]]
name = "o"
fmu = "{}"
[record]
interval = 0.2
variables = ["o.x"]
"#,
            osc.display()
        ),
    );
    let (ok, _, err) = master(&["run", sc.to_str().unwrap(), "--out", "ref"], &d);
    assert!(ok, "{err}");
    let (_, refr) = read_csv(&d.join("ref/results.csv"));
    assert_eq!(
        refr.last().unwrap()[1].to_bits(),
        rows.last().unwrap()[1].to_bits()
    );
    // Without rollback the discard stops the run with a clear message.
    let sc = write(&d, "d2.toml", &mk(false));
    let (ok, _, err) = master(&["run", sc.to_str().unwrap(), "--out", "nr"], &d);
    assert!(!ok && err.contains("fmi2Discard"), "{err}");
}

#[test]
fn campaigns_run_in_parallel_resume_and_split_across_machines() {
    let d = scratch("campaign");
    let osc = fmu("oscillator");
    write(
        &d,
        "base.toml",
        &format!(
            r#"stop = 5.0
base_step = 0.01
[[instance]]
name = "o"
fmu = "{}"
[record]
interval = 0.1
variables = ["o.x", "o.energy"]
[[headline]]
name = "max x"
variable = "o.x"
stat = "max"
[[headline]]
name = "final energy std"
variable = "o.energy"
stat = "std"
"#,
            osc.display()
        ),
    );
    let camp = r#"scenario = "base.toml"
output = "c"
seed = 7
[grid]
"o.c" = [0.1, 0.5]
"o.x0" = ["1 m", "2 m", "300 cm"]
"#;
    write(&d, "camp.toml", camp);
    let (ok, out, err) = master(&["campaign", "run", "camp.toml", "--jobs", "2"], &d);
    assert!(ok, "{out}{err}");
    assert!(
        out.contains("6 cases run, 0 already complete, 0 failed"),
        "{out}"
    );
    let table = std::fs::read_to_string(d.join("c/summary.csv")).unwrap();
    assert_eq!(table.lines().count(), 7);
    assert!(table.lines().skip(1).all(|l| l.contains(",ok,")), "{table}");
    // A rerun skips all complete cases.
    let (ok, out, _) = master(&["campaign", "run", "camp.toml"], &d);
    assert!(
        ok && out.contains("0 cases run, 6 already complete"),
        "{out}"
    );
    // A killed campaign: remove two finished cases (as if never done) and leave a stale temp folder.
    std::fs::remove_dir_all(d.join("c/cases/case-0002")).unwrap();
    std::fs::remove_dir_all(d.join("c/cases/case-0005")).unwrap();
    std::fs::create_dir_all(d.join("c/cases/.case-0002.tmp-999")).unwrap();
    let t_before = std::fs::metadata(d.join("c/cases/case-0000/summary.json"))
        .unwrap()
        .modified()
        .unwrap();
    let (ok, out, _) = master(&["campaign", "run", "camp.toml"], &d);
    assert!(
        ok && out.contains("2 cases run, 4 already complete"),
        "{out}"
    );
    let t_after = std::fs::metadata(d.join("c/cases/case-0000/summary.json"))
        .unwrap()
        .modified()
        .unwrap();
    assert_eq!(t_before, t_after, "finished cases are not redone");
    assert_eq!(
        std::fs::read_to_string(d.join("c/summary.csv")).unwrap(),
        table,
        "resumed campaign gives the same table"
    );
    // The same campaign as a job array: plan, each index separately, collect.
    let (ok, out, _) = master(&["campaign", "plan", "camp.toml", "--out", "c2"], &d);
    assert!(ok && out.contains("6 cases"), "{out}");
    // Issue 12, item 8: collect with cases missing says so and does not
    // exit 0 (it did); a case run by index says what it did (it printed
    // nothing).
    let (ok, _, err) = master(&["campaign", "collect", "camp.toml", "--out", "c2"], &d);
    assert!(
        !ok && err.contains("6 of 6 cases have no results yet: 0, 1, 2, 3, 4, 5"),
        "{err}"
    );
    for i in 0..6 {
        let (ok, out, err) = master(
            &[
                "campaign",
                "run",
                "camp.toml",
                "--out",
                "c2",
                "--index",
                &i.to_string(),
            ],
            &d,
        );
        assert!(ok, "{err}");
        assert!(
            out.contains(&format!("case {i}: ok")) && out.contains("case-"),
            "{out}"
        );
    }
    let (ok, _, _) = master(&["campaign", "collect", "camp.toml", "--out", "c2"], &d);
    assert!(ok);
    assert_eq!(
        std::fs::read_to_string(d.join("c2/summary.csv")).unwrap(),
        table
    );
    // A failing case is reported and does not stop the others.
    write(
        &d,
        "camp_fail.toml",
        r#"scenario = "base.toml"
output = "cf"
[grid]
"o.test.error_time" = [-1.0, 2.0, -1.0]
"#,
    );
    let (ok, out, err) = master(&["campaign", "run", "camp_fail.toml"], &d);
    assert!(!ok, "a failed case makes the exit code non-zero");
    // Its own code, 4: not 1 (an error) nor 2 (a usage error, clap's).
    let code = |args: &[&str]| {
        std::process::Command::new(dp_tests::master_exe())
            .args(args)
            .current_dir(&d)
            .status()
            .unwrap()
            .code()
    };
    assert_eq!(
        code(&["campaign", "run", "camp_fail.toml"]),
        Some(4),
        "a campaign with failed cases"
    );
    assert_eq!(code(&["run", "--no-such-option"]), Some(2), "a usage error");
    assert_eq!(code(&["run", "no-such-file.toml"]), Some(1), "an error");
    assert!(
        out.contains("3 cases run, 0 already complete, 1 failed"),
        "{out}{err}"
    );
    let t = std::fs::read_to_string(d.join("cf/summary.csv")).unwrap();
    assert_eq!(t.lines().filter(|l| l.contains(",ok,")).count(), 2, "{t}");
    assert!(t.contains("test.error_time = 2 reached"), "{t}");
    // A case whose FMU crashes the process (abort) is reported; the others finish.
    write(
        &d,
        "camp_crash.toml",
        r#"scenario = "base.toml"
output = "cc"
[grid]
"o.test.abort_time" = [-1.0, 1.0, -1.0]
"#,
    );
    let (ok, out, err) = master(&["campaign", "run", "camp_crash.toml"], &d);
    assert!(!ok);
    assert!(
        out.contains("3 cases run, 0 already complete, 1 failed"),
        "{out}{err}"
    );
    let t = std::fs::read_to_string(d.join("cc/summary.csv")).unwrap();
    assert_eq!(t.lines().filter(|l| l.contains(",ok,")).count(), 2, "{t}");
    assert!(
        t.lines().nth(2).unwrap().contains(",error,") && t.contains("signal"),
        "the crash is reported: {t}"
    );
    let _ = root();
}

/// Typed errors at the library's entry points (issue 13 item 6): a caller
/// can tell an FMU that does not load (which instance, and why) from a
/// scenario that does not make sense; both messages name the file.
#[test]
fn library_errors_say_what_kind_of_thing_went_wrong() {
    let path = dp_tests::root().join("tests/inline.toml");
    let sc = dp_master::scenario::Scenario::parse(
        r#"stop = 1.0
base_step = 0.1
[[instance]]
name = "ghost"
fmu = "no/such.fmu"
"#,
        &path,
    )
    .unwrap();
    match dp_master::scenario::build(&sc, &[]) {
        Err(dp_master::Error::Fmu { instance, file, .. }) => {
            assert_eq!(instance, "ghost");
            assert!(file.ends_with("inline.toml"), "{file}");
        }
        other => panic!("expected Error::Fmu, got {:?}", other.err()),
    }
    match dp_master::scenario::Scenario::parse("stop = \"soon\"\n", &path) {
        Err(dp_master::Error::Input(m)) => assert!(m.contains("inline.toml"), "{m}"),
        other => panic!("expected Error::Input, got {:?}", other.err()),
    }
}
