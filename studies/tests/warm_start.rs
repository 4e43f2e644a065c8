//! Warm start (issue 9 item 6 of the fidelity list): the storm scenario
//! starts on station at the equilibrium of its mean loads, and the values
//! it carries are those the current models give.

use dp_master::scenario::{Scenario, ValueSpec};
use dp_tests::root;
use std::path::PathBuf;

fn storm() -> PathBuf {
    let p = root().join("scenarios/storm.toml");
    assert!(
        root().join("target/fmu/dp_plant.fmu").is_file(),
        "run `cargo xtask package` first (the test command does)"
    );
    p
}

/// The scenario's value of `instance.variable` as a number.
fn value(sc: &Scenario, inst: &str, var: &str) -> f64 {
    let i = sc.system.instances.iter().find(|i| i.name == inst).unwrap();
    match i.values.iter().find(|(k, _)| k == var) {
        Some((_, ValueSpec::Num(x, None))) => *x,
        other => panic!("{inst}.{var}: {other:?}"),
    }
}

#[test]
fn the_storm_scenarios_warm_start_is_current() {
    let w = dp_studies::warm_start(&storm(), &Default::default()).unwrap();
    let sc = Scenario::load(&storm()).unwrap();
    println!("{}", w.toml());
    assert!(w.balanced, "the storm at 330 deg has an equilibrium");
    // Pitch: 0.01 of P/D (the averaging noise is below 0.002); integral
    // terms: 10 % or 50 kN (5 MN·m for the yaw moment, 50 kN at 100 m):
    // the yaw moment is a small difference of large ones, and what a warm
    // start needs is to be near the equilibrium, which the pitch check
    // already pins down.
    for (k, v) in &w.plant {
        let s = value(&sc, "plant", k);
        assert!((s - v).abs() < 0.01, "plant.{k}: scenario {s}, models now {v}: rerun `dp-studies warm-start scenarios/storm.toml --write`");
    }
    for (k, v) in &w.controller {
        let s = value(&sc, "controller", k);
        let floor = if k.ends_with("psi") { 5e6 } else { 5e4 };
        assert!(
            (s - v).abs() < (0.1 * v.abs()).max(floor),
            "controller.{k}: scenario {s}, models now {v}: rerun `dp-studies warm-start scenarios/storm.toml --write`"
        );
    }
    // The equilibrium is "barely possible" (the paper): the most loaded
    // group needs a large share of its pitch range, but not all of it.
    let most = w.plant.values().cloned().fold(0.0, f64::max);
    assert!(
        (0.6..0.95).contains(&most),
        "most loaded group at P/D {most}"
    );
}

#[test]
fn a_warm_start_removes_the_start_up_transient() {
    let largest = |cold: bool| {
        let mut sc = Scenario::load(&storm()).unwrap();
        sc.system.stop = 300.0;
        sc.verdict = None;
        sc.plots.clear();
        sc.headlines.clear();
        sc.record.variables = Some(vec!["plant.ship.radial_error".into()]);
        let mut over = vec![];
        if cold {
            for k in ["init.integral_x", "init.integral_y", "init.integral_psi"] {
                over.push((format!("controller.{k}"), ValueSpec::Num(0.0, None)));
            }
            for u in [
                "prop_1", "prop_2", "bow_1", "bow_2", "bow_3", "stern_1", "stern_2",
            ] {
                over.push((format!("plant.init.pd_{u}"), ValueSpec::Num(0.0, None)));
            }
        }
        let d = tempfile::tempdir().unwrap();
        let r = dp_master::run::run_scenario(&sc, &over, d.path()).unwrap();
        r.summary.signals["plant.ship.radial_error"].max
    };
    let (warm, cold) = (largest(false), largest(true));
    println!(
        "largest radial error in the first 300 s: warm start {warm:.2} m, cold start {cold:.2} m"
    );
    // The cold start drifts 9-20 m off in the first minutes (the issue's
    // measurement); on station it stays within the drilling limit.
    assert!(cold > 8.0, "cold {cold}");
    assert!(warm < 6.0, "warm {warm}");
}

/// Beyond the headings where the propulsors can balance the mean loads
/// (the storm at +10 deg: the bow group short of full thrust), the settling
/// run drifts off and its means are no equilibrium: the warm start says so
/// and will not be written into a scenario as one.
#[test]
fn a_heading_without_an_equilibrium_gives_no_warm_start_to_write() {
    let heading = ["plant.init.heading", "controller.ref.heading"]
        .map(|k| (k.to_string(), ValueSpec::Num(10.0, Some("deg".into()))));
    let w = dp_studies::warm_start_with(&storm(), &Default::default(), &heading).unwrap();
    assert!(!w.balanced);
    assert!(w.toml().contains("# NOT AN EQUILIBRIUM: "), "{}", w.toml());
    let d = tempfile::tempdir().unwrap();
    let copy = d.path().join("storm.toml");
    std::fs::copy(storm(), &copy).unwrap();
    let before = std::fs::read_to_string(&copy).unwrap();
    let e = w.write_into(&copy, "plant", "controller").unwrap_err();
    assert!(e.contains("not written") && e.contains("drifts off"), "{e}");
    assert_eq!(
        std::fs::read_to_string(&copy).unwrap(),
        before,
        "the file is untouched"
    );
}

/// `--write` edits the scenario as TOML: each value in its own instance's
/// table (a key that another instance also sets is left alone there),
/// comments and layout kept, nothing else changed; a key the instance
/// lacks is refused and the file stays as it was.
#[test]
fn warm_start_values_are_written_into_their_own_instance_keeping_the_file() {
    let d = tempfile::tempdir().unwrap();
    let copy = d.path().join("storm.toml");
    // A second instance with a value of the same name (a line-prefix edit
    // found two and gave up).
    let text = std::fs::read_to_string(storm()).unwrap()
        + "\n[[instance]]\nname = \"other\"\nfmu = \"x.fmu\"\n[instance.values]\n\"init.pd_bow_1\" = 0.5 # its own\n";
    std::fs::write(&copy, &text).unwrap();
    let mut w = dp_studies::WarmStart {
        plant: [("init.pd_bow_1".to_string(), 0.25)].into(),
        controller: [("init.integral_x".to_string(), 1.5e5)].into(),
        loads: Default::default(),
        note: String::new(),
        balanced: true,
    };
    assert_eq!(w.write_into(&copy, "plant", "controller").unwrap(), 2);
    let after = std::fs::read_to_string(&copy).unwrap();
    let changed: Vec<(&str, &str)> = text
        .lines()
        .zip(after.lines())
        .filter(|(a, b)| a != b)
        .collect();
    // The scenario's own lines of the two values (the first of each: the
    // plant's and the controller's tables come before the added instance).
    let line = |key: &str| {
        text.lines()
            .find(|l| l.starts_with(&format!("\"{key}\" = ")))
            .unwrap()
    };
    assert_eq!(
        changed,
        vec![
            (line("init.pd_bow_1"), "\"init.pd_bow_1\" = 2.500000e-1"),
            (line("init.integral_x"), "\"init.integral_x\" = 1.500000e5"),
        ],
        "only the two values change"
    );
    assert_eq!(text.lines().count(), after.lines().count());
    assert!(
        after.ends_with("\"init.pd_bow_1\" = 0.5 # its own\n"),
        "{after}"
    );
    w.plant.insert("init.nothing".into(), 1.0);
    let e = w.write_into(&copy, "plant", "controller").unwrap_err();
    assert!(
        e.contains("init.nothing") && e.contains("instance plant"),
        "{e}"
    );
    assert_eq!(std::fs::read_to_string(&copy).unwrap(), after, "untouched");
}
