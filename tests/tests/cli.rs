//! The command line where users carry habits from fmpy and cosim: whole
//! numbers in results, cosim's machine-readable progress and output-folder
//! option, help for every option, a verdict exit code, fmpy's ModelStructure
//! check, a hint for FMUs that expect their host's symbols, export-osp into
//! a new folder.

use dp_tests::{fmu, master_exe, master_output, repack, scratch};
use std::process::Command;

fn master(d: &std::path::Path, args: &[&str]) -> (bool, String) {
    master_output(d, args, &[])
}

/// Integer and Boolean columns are written as whole numbers, as the FMI
/// cross-check rules and fmpy write them (on the previous main: 1.0, 0.0).
#[test]
fn integers_and_booleans_are_whole_numbers_in_results() {
    let d = scratch("cli_whole");
    let o = fmu("oscillator");
    let (ok, out) = master(
        &d,
        &[
            "simulate",
            o.to_str().unwrap(),
            "--stop-time",
            "0.05",
            "--output",
            "s.csv",
        ],
    );
    assert!(ok, "{out}");
    let csv = std::fs::read_to_string(d.join("s.csv")).unwrap();
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let row: Vec<&str> = lines.nth(1).unwrap().split(',').collect();
    let col = |n: &str| row[head.iter().position(|h| *h == format!("\"{n}\"")).unwrap()];
    assert_eq!((col("steps"), col("moving")), ("1", "1"), "{csv}");
    assert!(col("x").contains('.'), "Reals stay as they were: {csv}");
}

fn osc_run(d: &std::path::Path, verdict_limit: f64) {
    std::fs::write(
        d.join("s.toml"),
        format!(
            "stop = 1.0\nbase_step = 0.1\n[[instance]]\nname = \"o\"\nfmu = \"{}\"\n[verdict]\n[[verdict.limit]]\nname = \"x\"\nvariable = \"o.x\"\nmax = {verdict_limit}\n",
            fmu("oscillator").display()
        ),
    )
    .unwrap();
}

/// cosim's `--mr-progress` ("@progress n t d" on stdout) and
/// `--output-dir`; `--fail-on-verdict` exits 5 when the verdict is not pass
/// and 0 when it is.
#[test]
fn run_speaks_cosims_progress_and_gates_on_its_verdict() {
    let d = scratch("cli_run");
    osc_run(&d, 0.5);
    let o = Command::new(master_exe())
        .args(["run", "s.toml", "--output-dir", "o", "--mr-progress=4"])
        .current_dir(&d)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    let lines: Vec<&str> = stdout
        .lines()
        .filter(|l| l.starts_with("@progress"))
        .collect();
    assert_eq!(
        lines,
        [
            "@progress 0 0.000000 0.000000",
            "@progress 1 0.300000 0.300000",
            "@progress 2 0.500000 0.500000",
            "@progress 3 0.800000 0.800000",
            "@progress 4 1.000000 1.000000"
        ],
        "{stdout}"
    );
    assert!(d.join("o/results.csv").is_file());
    let code = |args: &[&str]| {
        Command::new(master_exe())
            .args(args)
            .current_dir(&d)
            .output()
            .unwrap()
            .status
            .code()
    };
    // |x| reaches 1 > 0.5: fail.
    assert_eq!(
        code(&["run", "s.toml", "-o", "o", "--fail-on-verdict"]),
        Some(5)
    );
    assert_eq!(code(&["run", "s.toml", "-o", "o"]), Some(0));
    osc_run(&d, 5.0);
    assert_eq!(
        code(&["run", "s.toml", "-o", "o", "--fail-on-verdict"]),
        Some(0)
    );
}

/// Every option and positional of every command has a description (on the
/// previous main --start-time and --stop-time were blank, positionals
/// undescribed).
#[test]
fn every_option_has_help() {
    let cmds: [&[&str]; 9] = [
        &["simulate"],
        &["run"],
        &["export-ssp"],
        &["export-osp"],
        &["info"],
        &["validate"],
        &["campaign", "plan"],
        &["campaign", "run"],
        &["campaign", "collect"],
    ];
    for c in cmds {
        let mut args = c.to_vec();
        args.push("--help");
        let o = Command::new(master_exe()).args(&args).output().unwrap();
        let text = String::from_utf8_lossy(&o.stdout);
        let lines: Vec<&str> = text.lines().collect();
        let mut section = "";
        for (k, l) in lines.iter().enumerate() {
            if l.ends_with(':') && !l.starts_with(' ') {
                section = l;
                continue;
            }
            let t = l.trim_start();
            let entry = t.starts_with('-') || t.starts_with('<') || t.starts_with('[');
            if (section == "Arguments:" || section == "Options:") && entry {
                // "  --name <V>  description", or the description indented
                // on the next line.
                let same_line = t.contains("  ");
                let indent = l.len() - t.len();
                let next_line = lines.get(k + 1).is_some_and(|n| {
                    let nt = n.trim_start();
                    n.len() - nt.len() > indent && !nt.is_empty()
                });
                assert!(
                    same_line || next_line,
                    "{c:?}: {l:?} has no description:\n{text}"
                );
            }
        }
    }
}

/// `validate` checks ModelStructure/InitialUnknowns as fmpy does (on the
/// previous main an FMU without them passed, which fmpy rejects).
#[test]
fn validate_checks_the_initial_unknowns_as_fmpy() {
    let d = scratch("cli_validate");
    let bad = d.join("no-initial-unknowns.fmu");
    let edit = |name: &str, b: Vec<u8>| -> Option<Vec<u8>> {
        if name != "modelDescription.xml" {
            return Some(b);
        }
        let t = String::from_utf8(b).unwrap();
        let (a, rest) = t.split_once("<InitialUnknowns>").unwrap();
        let (_, c) = rest.split_once("</InitialUnknowns>").unwrap();
        Some(format!("{a}{c}").into_bytes())
    };
    repack(&fmu("oscillator"), &bad, &edit, &[]);
    let (ok, out) = master(&d, &["validate", bad.to_str().unwrap()]);
    assert!(!ok && out.contains("InitialUnknowns"), "{out}");
    let (ok, out) = master(&d, &["validate", fmu("oscillator").to_str().unwrap()]);
    assert!(ok && out.contains("0 problems"), "{out}");
}

/// A binary that needs symbols its host should provide (as a pythonfmu
/// FMU needs libpython's) fails to load with a hint at DP_MASTER_PRELOAD.
#[test]
fn a_missing_symbol_suggests_preloading() {
    let d = scratch("cli_preload");
    std::fs::write(
        d.join("needs.c"),
        "extern int host_provided;\nint uses_it(void) { return host_provided; }\n",
    )
    .unwrap();
    let so = d.join("needs.so");
    let st = Command::new("gcc")
        .args(["-shared", "-fPIC", "-o"])
        .arg(&so)
        .arg(d.join("needs.c"))
        .status()
        .unwrap();
    assert!(st.success());
    let lib = std::fs::read(&so).unwrap();
    let fmu2 = d.join("needs-host.fmu");
    let edit = |name: &str, b: Vec<u8>| -> Option<Vec<u8>> {
        Some(if name.ends_with(".so") {
            lib.clone()
        } else {
            b
        })
    };
    repack(&fmu("oscillator"), &fmu2, &edit, &[]);
    let (ok, out) = master(
        &d,
        &["simulate", fmu2.to_str().unwrap(), "--output", "x.csv"],
    );
    assert!(
        !ok && out.contains("undefined symbol") && out.contains("DP_MASTER_PRELOAD"),
        "{out}"
    );
}

/// `export-osp` makes its output folder, as `run --out` does.
#[test]
fn export_osp_makes_its_folder() {
    let d = scratch("cli_export_osp");
    osc_run(&d, 5.0);
    let (ok, out) = master(
        &d,
        &["export-osp", "s.toml", "new/dir/OspSystemStructure.xml"],
    );
    assert!(ok, "{out}");
    assert!(d.join("new/dir/OspSystemStructure.xml").is_file());
}

/// `--stop-when-lost` (and `[verdict] stop_when_lost`): the run ends at the
/// first sample beyond a "lost" bound, its verdict "lost" and its summary
/// saying when and why; without it the same run goes on to its stop time
/// with the same verdict; a run that only exceeds its limit is not ended.
#[test]
fn a_run_can_end_when_its_verdict_becomes_lost() {
    let d = scratch("cli_stop_lost");
    let scenario = |lost: &str, flag: &str| {
        std::fs::write(
            d.join("s.toml"),
            format!(
                "stop = 10.0\nbase_step = 0.1\n[[instance]]\nname = \"o\"\nfmu = \"{}\"\n[verdict]\n{flag}[[verdict.limit]]\nname = \"x\"\nvariable = \"o.x\"\nabsolute = true\nmax = 0.5\n{lost}",
                fmu("oscillator").display()
            ),
        )
        .unwrap();
    };
    let summary = |o: &str| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(d.join(o).join("summary.json")).unwrap())
            .unwrap()
    };
    scenario("lost = 0.8\n", "");
    let (ok, out) = master(&d, &["run", "s.toml", "-o", "full"]);
    assert!(ok, "{out}");
    let full = summary("full");
    assert_eq!(full["verdict"]["result"], "lost", "{full}");
    assert_eq!(full["last_time"], 10.0, "{full}");
    let (ok, out) = master(&d, &["run", "s.toml", "-o", "early", "--stop-when-lost"]);
    assert!(ok, "{out}");
    let early = summary("early");
    assert_eq!(early["verdict"]["result"], "lost", "{early}");
    let t_lost = early["verdict"]["limits"][0]["lost_at"].as_f64().unwrap();
    assert_eq!(early["last_time"].as_f64(), Some(t_lost), "{early}");
    assert!(t_lost < 10.0, "{early}");
    let ended = early["ended"].as_str().unwrap();
    assert!(
        ended.contains("master") && ended.contains("lost"),
        "{ended}"
    );
    // The scenario's own key does the same.
    scenario("lost = 0.8\n", "stop_when_lost = true\n");
    let (ok, out) = master(&d, &["run", "s.toml", "-o", "key"]);
    assert!(ok, "{out}");
    assert_eq!(summary("key")["last_time"].as_f64(), Some(t_lost));
    // Only over the limit, never lost: the run goes on.
    scenario("", "stop_when_lost = true\n");
    let (ok, out) = master(&d, &["run", "s.toml", "-o", "fail"]);
    assert!(ok, "{out}");
    let fail = summary("fail");
    assert_eq!(fail["verdict"]["result"], "fail", "{fail}");
    assert_eq!(fail["last_time"], 10.0, "{fail}");
}
