//! Issue 9, "a verdict in every run's summary": a scenario states limits;
//! the summary says pass, fail, lost or incomplete with the figures, apart
//! from the run's status, and a campaign table shows it per case.

use dp_tests::{fmu, master, scratch};
use std::path::Path;

fn scenario(dir: &Path, name: &str, extra: &str) -> String {
    // Undamped oscillator: x = cos(0.1 t) with x0 = 1 m, k = 0.01 N/m.
    let text = format!(
        r#"stop = 100.0
base_step = 0.1
{extra}
[[instance]]
name = "o"
fmu = "{}"
[instance.values]
c = 0.0
k = 0.01
[record]
variables = ["o.x"]
[[headline]]
name = "max x"
variable = "o.x"
stat = "max"
"#,
        fmu("oscillator").display()
    );
    std::fs::write(dir.join(name), &text).unwrap();
    name.to_string()
}

fn verdict_of(dir: &Path, out: &str) -> serde_json::Value {
    let s = std::fs::read_to_string(dir.join(out).join("summary.json")).unwrap();
    let v: serde_json::Value = serde_json::from_str(&s).unwrap();
    v["verdict"].clone()
}

#[test]
fn pass_fail_lost_and_incomplete() {
    let d = scratch("verdict");
    let limit = |max: &str, lost: &str| {
        format!(
            r#"[verdict]
[[verdict.limit]]
name = "excursion"
variable = "o.x"
absolute = true
max = {max}
{lost}of = "o.x0"
"#
        )
    };
    // |x| ≤ 1 m: within 1.5 m (150 % of x0) passes.
    let s = scenario(&d, "pass.toml", &limit("\"150 %\"", ""));
    let (ok, out, err) = master(&["run", &s, "--out", "p"], &d);
    assert!(ok, "{err}");
    assert!(out.contains("verdict: PASS"), "{out}");
    let v = verdict_of(&d, "p");
    assert_eq!(v["result"], "pass");
    let l = &v["limits"][0];
    assert!((l["limit"].as_f64().unwrap() - 1.5).abs() < 1e-12, "{l}");
    assert!((l["largest"].as_f64().unwrap() - 1.0).abs() < 1e-6, "{l}");
    assert_eq!(l["share_over"].as_f64().unwrap(), 0.0);
    // 0.5 m: fails, about 2/3 of the time over it (|cos| > 0.5).
    let s = scenario(&d, "fail.toml", &limit("\"0.5 m\"", ""));
    let (ok, out, _) = master(&["run", &s, "--out", "f"], &d);
    assert!(ok, "a failed verdict is not a failed run: {out}");
    assert!(out.contains("verdict: FAIL"), "{out}");
    let v = verdict_of(&d, "f");
    let share = v["limits"][0]["share_over"].as_f64().unwrap();
    assert!((share - 2.0 / 3.0).abs() < 0.05, "share over {share}");
    // Beyond the lost bound at some time: lost.
    let s = scenario(&d, "lost.toml", &limit("\"0.5 m\"", "lost = \"80 %\"\n"));
    let (ok, out, _) = master(&["run", &s, "--out", "l"], &d);
    assert!(ok && out.contains("verdict: LOST"), "{out}");
    let v = verdict_of(&d, "l");
    assert_eq!(v["result"], "lost");
    assert_eq!(v["limits"][0]["lost_at"].as_f64(), Some(0.0));
    // A run that stops early within its limits is incomplete, never pass.
    let s = scenario(&d, "inc.toml", &limit("\"150 %\"", ""));
    let (ok, _, _) = master(
        &["run", &s, "--out", "i", "--set", "o.test.error_time=50"],
        &d,
    );
    assert!(!ok);
    assert_eq!(verdict_of(&d, "i")["result"], "incomplete");
    // A bad limit fails before the run.
    let s = scenario(
        &d,
        "bad.toml",
        r#"[verdict]
[[verdict.limit]]
name = "e"
variable = "o.x"
max = "6 %"
"#,
    );
    let (ok, _, err) = master(&["run", &s, "--out", "b"], &d);
    assert!(!ok && err.contains("is a percentage; give `of`"), "{err}");
    assert!(!d.join("b/results.csv").exists());
}

#[test]
fn statistics_count_from_the_stated_time() {
    let d = scratch("verdict_from");
    // x = cos(0.1 t): from t = 20 s (x = cos 2 = -0.42) to 30 s (cos 3 =
    // -0.99) the largest x is cos(2); over the whole run it is 1.
    let text = |from: &str| format!("statistics_from = {from}\n");
    let s = scenario(&d, "all.toml", "");
    let (ok, out, err) = master(&["run", &s, "--out", "a"], &d);
    assert!(ok, "{err}");
    assert!(out.contains("max x: 1.0000"), "{out}");
    let s = scenario(&d, "from.toml", &text("20.0").replace("stop = 100.0", ""));
    let t = std::fs::read_to_string(d.join(&s))
        .unwrap()
        .replace("stop = 100.0", "stop = 30.0");
    std::fs::write(d.join(&s), t).unwrap();
    let (ok, out, err) = master(&["run", &s, "--out", "b"], &d);
    assert!(ok, "{err}");
    let expect = format!("max x: {:.4}", (2.0f64).cos());
    assert!(out.contains(&expect), "{expect} in {out}");
    let s = scenario(&d, "late.toml", &text("500.0"));
    let (ok, _, err) = master(&["run", &s, "--out", "c"], &d);
    assert!(
        !ok && err.contains("statistics_from = 500 s must be"),
        "{err}"
    );
}

#[test]
fn a_campaign_table_shows_each_cases_verdict() {
    let d = scratch("verdict_campaign");
    scenario(
        &d,
        "base.toml",
        r#"[verdict]
[[verdict.limit]]
name = "x"
variable = "o.x"
max = "1.5 m"
"#,
    );
    std::fs::write(
        d.join("camp.toml"),
        r#"scenario = "base.toml"
output = "c"
[grid]
"o.x0" = [1.0, 2.0]
"#,
    )
    .unwrap();
    let (ok, out, err) = master(&["campaign", "run", "camp.toml"], &d);
    assert!(ok, "{out}{err}");
    let t = std::fs::read_to_string(d.join("c/summary.csv")).unwrap();
    assert!(
        t.lines().next().unwrap().contains("\"status\",\"verdict\""),
        "{t}"
    );
    assert!(t.lines().nth(1).unwrap().contains(",ok,pass,"), "{t}");
    assert!(t.lines().nth(2).unwrap().contains(",ok,fail,"), "{t}");
}
