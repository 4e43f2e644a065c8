//! Position-reference checks through the controller's sample: a frozen
//! fix, a single outlier, the validity flag, noise-free fixes at rest and
//! a long fix period (which must not trip the freeze test); and the data
//! set's agreement with dp_controller's and the plant's vessel data.

use dp_controller_modern::controller::{Controller, Inputs, Params, State};
use dp_controller_modern::data::ModernData;

fn root() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

fn ctrl() -> (Controller, Params) {
    let d =
        ModernData::load(&root().join("fmu-controller-modern/resources/controller_modern.toml"))
            .unwrap();
    let v = fmi2_export::Values::from_table(dp_controller_modern::fmu::VARS);
    (Controller::new(d), dp_controller_modern::fmu::params(&v))
}

/// A ship moving in a wave-frequency surge of 0.8 m at 0.4 rad/s and a
/// slow sway, the fix at sample k (every `every` samples a new fix: the
/// acoustic period over the controller's), optionally frozen from `freeze`.
fn fix(k: u64, every: u64, freeze: Option<u64>, amp: f64) -> [f64; 2] {
    let k = freeze.map_or(k, |f| k.min(f));
    let k = k - k % every;
    let t = k as f64 * 0.5;
    [amp * (0.4 * t).sin(), 0.5 * amp * (0.02 * t).sin()]
}

fn inputs(pos: [f64; 2], valid: bool) -> Inputs {
    Inputs {
        pos,
        pos_valid: valid,
        heading: 0.0,
        wind_speed: 0.0,
        wind_dir: 0.0,
        reference: [0.0; 3],
    }
}

/// Samples with fixes from `f`; the first sample (from 0) at which dead
/// reckoning is on, and the number of rejected fixes.
fn run(n: u64, f: impl Fn(u64) -> ([f64; 2], bool)) -> (Option<u64>, u64, State) {
    let (c, p) = ctrl();
    let mut st = State::default();
    let mut first = None;
    for k in 0..n {
        let (pos, valid) = f(k);
        c.sample(&mut st, &p, &inputs(pos, valid));
        if st.out.dr_active && first.is_none() {
            first = Some(k);
        }
    }
    let rejected = st.out.rejected;
    (first, rejected, st)
}

#[test]
fn a_frozen_fix_is_caught_and_a_held_one_of_a_slow_reference_is_not() {
    // Moving ship, fix frozen from sample 400 (t = 200 s): dead reckoning
    // after the freeze time (2 s = 4 samples) and at most one sample more.
    let (first, _, _) = run(440, |k| (fix(k, 1, Some(400), 0.8), true));
    let k = first.expect("the frozen fix is caught");
    assert!((404..=406).contains(&k), "dead reckoning from sample {k}");
    // A fix every 1.5 s (three samples the same) is not a freeze.
    let (first, _, _) = run(800, |k| (fix(k, 3, None, 0.8), true));
    assert_eq!(first, None, "a 1.5 s fix period tripped the freeze test");
    // A ship at rest with noise-free fixes: the same fix for ever.
    let (first, _, _) = run(800, |_| ([0.0, 0.0], true));
    assert_eq!(
        first, None,
        "noise-free fixes at rest tripped the freeze test"
    );
}

#[test]
fn a_single_outlier_is_rejected_without_dead_reckoning() {
    let (first, rejected, st) = run(600, |k| {
        let mut p = fix(k, 1, None, 0.8);
        if k == 400 {
            p[0] += 10.0;
        }
        (p, true)
    });
    assert_eq!(rejected, 1, "one fix rejected");
    assert_eq!(first, None, "no dead reckoning for one outlier");
    // The outlier did not move the estimate (it was not injected).
    assert!(st.est.eta[0].abs() < 1.0, "estimate {:?}", st.est.eta);
    // Not vacuous: three outliers in a row are a lost reference.
    let (first, rejected, _) = run(600, |k| {
        let mut p = fix(k, 1, None, 0.8);
        if (400..403).contains(&k) {
            p[0] += 10.0;
        }
        (p, true)
    });
    assert_eq!(rejected, 3);
    assert_eq!(first, Some(402));
}

#[test]
fn the_validity_flag_switches_dead_reckoning_within_a_sample_and_the_return_ramps() {
    let (c, p) = ctrl();
    let mut st = State::default();
    let mut on = vec![];
    let mut demand = vec![];
    for k in 0..1200u64 {
        let valid = !(400..520).contains(&k);
        c.sample(&mut st, &p, &inputs(fix(k, 1, None, 0.8), valid));
        on.push(st.out.dr_active);
        demand.push(st.out.demand[1]);
    }
    let first = on.iter().position(|x| *x).unwrap();
    let last = on.iter().rposition(|x| *x).unwrap();
    assert_eq!(
        (first, last),
        (400, 519),
        "dead reckoning exactly while invalid"
    );
    // The return: no step in the sway demand beyond 20 % of the tunnels'
    // 735 kN from one sample to the next.
    let jump = demand[518..560]
        .windows(2)
        .map(|w| (w[1] - w[0]).abs())
        .fold(0.0, f64::max);
    assert!(
        jump < 0.2 * 735e3,
        "sway demand jumps {jump} N on re-acquisition"
    );
}

#[test]
fn the_vessel_data_are_dp_controller_s_and_the_plant_s() {
    let read = |p: &str| -> toml::Table {
        std::fs::read_to_string(root().join(p))
            .unwrap()
            .parse()
            .unwrap()
    };
    let modern = read("fmu-controller-modern/resources/controller_modern.toml");
    let paper = read("fmu-controller/resources/controller.toml");
    for key in ["wind_loads", "thrust_pitch", "unit"] {
        assert_eq!(
            modern[key], paper[key],
            "[{key}] differs from controller.toml"
        );
    }
    assert_eq!(modern["filters"]["wind"], paper["filters"]["wind"]);
    let vessel = read("fmu-plant/resources/vessels/pelican/vessel.toml");
    let f = |t: &toml::Value, k: &str| t[k].as_float().unwrap();
    let (ship, am) = (&vessel["ship"], &vessel["added_mass"]);
    let want = [
        f(ship, "mass") + f(am, "a11"),
        f(ship, "mass") + f(am, "a22"),
        f(ship, "iz") + f(am, "a66"),
    ];
    let got: Vec<f64> = modern["model"]["mass"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_float().unwrap())
        .collect();
    for (g, w) in got.iter().zip(want) {
        assert!(
            (g - w).abs() <= 1e-9 * w,
            "model.mass {got:?} against the vessel's {want:?}"
        );
    }
}

#[test]
fn a_bad_data_set_is_refused_with_the_file_key_and_value() {
    let src = std::fs::read_to_string(
        root().join("fmu-controller-modern/resources/controller_modern.toml"),
    )
    .unwrap();
    let dir = std::env::temp_dir().join(format!("modern-data-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("bad.toml");
    let try_with = |text: &str| {
        std::fs::write(&f, text).unwrap();
        ModernData::load(&f).unwrap_err()
    };
    // A negative mass: the key, the values, what was expected.
    let e = try_with(&src.replace("mass = [1.698e7,", "mass = [-1.698e7,"));
    assert!(
        e.contains("bad.toml")
            && e.contains("model.mass")
            && e.contains("-16980000")
            && e.contains("positive"),
        "{e}"
    );
    // The wind filter missing.
    let e = try_with(&src.replace("[filters.wind]", "[filters.other]"));
    assert!(
        e.contains("bad.toml") && e.contains("[filters.wind] is missing"),
        "{e}"
    );
    // A unit renamed: the names found and expected.
    let e = try_with(&src.replace("name = \"bow_2\"", "name = \"bow_9\""));
    assert!(e.contains("bow_9") && e.contains("expected"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}
