//! The paper's claims about its controller (section 2.5), checked on short
//! storms: each feature does what the paper says, and each test fails when
//! the feature is switched off (the comparison run).
//!
//! - Wind feed-forward reduces the position error in gusty wind.
//! - Heading priority keeps the ship from losing its position when the
//!   bow group saturates.
//! - The wave filter keeps thrust fluctuations at wave frequencies small.

use dp_master::scenario::{Scenario, ValueSpec};
use dp_tests::root;

/// Run a storm scenario for `stop` s with overrides; returns the summary
/// and the recorded columns.
fn storm(
    file: &str,
    stop: f64,
    set: &[(&str, ValueSpec)],
    record: &[&str],
) -> (dp_master::run::Summary, Vec<String>, Vec<Vec<f64>>) {
    assert!(
        root().join("target/fmu/dp_plant.fmu").is_file(),
        "run `cargo xtask package` first (the test command does)"
    );
    let mut sc = Scenario::load(&root().join("scenarios").join(file)).unwrap();
    sc.system.stop = stop;
    sc.plots.clear();
    sc.record.variables = Some(record.iter().map(|s| s.to_string()).collect());
    let over: Vec<(String, ValueSpec)> = set
        .iter()
        .map(|(k, v)| (k.to_string(), v.clone()))
        .collect();
    let d = tempfile::tempdir().unwrap();
    let r = dp_master::run::run_scenario(&sc, &over, d.path()).unwrap();
    let text = std::fs::read_to_string(d.path().join("results.csv")).unwrap();
    let mut lines = text.lines();
    let head: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|h| h.trim_matches('"').to_string())
        .collect();
    let mut cols = vec![vec![]; head.len()];
    for l in lines {
        for (c, x) in cols.iter_mut().zip(l.split(',')) {
            c.push(x.parse::<f64>().unwrap_or(f64::NAN));
        }
    }
    (r.summary, head, cols)
}

fn col<'a>(h: &[String], c: &'a [Vec<f64>], n: &str) -> &'a [f64] {
    &c[h.iter()
        .position(|x| x == n)
        .unwrap_or_else(|| panic!("{n}"))]
}

fn largest(v: &[f64]) -> f64 {
    v.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn wind_feed_forward_reduces_the_position_error() {
    let rec = ["plant.ship.radial_error"];
    let (_, h, on) = storm("storm.toml", 1800.0, &[], &rec);
    let (_, _, off) = storm(
        "storm.toml",
        1800.0,
        &[("controller.ff.on", ValueSpec::Bool(false))],
        &rec,
    );
    let (r_on, r_off) = (
        largest(col(&h, &on, rec[0])),
        largest(col(&h, &off, rec[0])),
    );
    println!("largest radial error over 30 min: feed-forward on {r_on:.2} m, off {r_off:.2} m");
    // The paper: feed-forward lets the propulsors answer the gusts before
    // the ship moves. Off, the PID alone must see the error first.
    assert!(r_off > 1.5 * r_on, "on {r_on}, off {r_off}");
}

#[test]
fn heading_priority_prevents_the_loss_of_position() {
    // At the paper's literal heading 0° the bow group saturates a fifth of
    // the time: without priority the heading is lost and with it the position.
    let rec = ["plant.ship.radial_error", "plant.ship.heading"];
    let (on, h, con) = storm("storm-heading0.toml", 3600.0, &[], &rec);
    let (off, _, coff) = storm(
        "storm-heading0.toml",
        3600.0,
        &[("controller.hp.on", ValueSpec::Bool(false))],
        &rec,
    );
    let (v_on, v_off) = (on.verdict.unwrap(), off.verdict.unwrap());
    let (r_on, r_off) = (
        largest(col(&h, &con, rec[0])),
        largest(col(&h, &coff, rec[0])),
    );
    println!(
        "heading 0, one hour: priority on {} ({r_on:.1} m), off {} ({r_off:.1} m)",
        v_on.result, v_off.result
    );
    assert_ne!(
        v_on.result, "lost",
        "with heading priority the position is held (within 25 % of depth)"
    );
    assert_eq!(v_off.result, "lost", "without it the ship is driven off");
    assert!(r_off > 3.0 * r_on);
}

/// Standard deviation of `x` above `f_min` Hz (sampled every `dt` s):
/// the signal minus its centred moving average over 1/f_min.
fn hf_std(x: &[f64], dt: f64, f_min: f64) -> f64 {
    let w = (1.0 / (f_min * dt)).round() as usize;
    let half = w / 2;
    let mut acc = 0.0;
    let mut n = 0;
    for k in half..x.len() - half {
        let m = x[k - half..k + half + 1].iter().sum::<f64>() / (2 * half + 1) as f64;
        acc += (x[k] - m).powi(2);
        n += 1;
    }
    (acc / n as f64).sqrt()
}

#[test]
fn the_wave_filter_keeps_wave_frequency_thrust_fluctuations_small() {
    let rec = ["controller.demand.fy", "controller.demand.fx"];
    // The default tuning, and the faster surge loop: the demand's
    // wave-frequency part grows with the gains (1.56 x the surge gain puts
    // 55 kN through the same filter; the 50 kN bound below is the default
    // tuning's).
    for file in ["storm.toml", "storm-fast-surge.toml"] {
        let (_, h, on) = storm(file, 1800.0, &[], &rec);
        let (_, _, off) = storm(
            file,
            1800.0,
            &[("controller.filter.bypass", ValueSpec::Bool(true))],
            &rec,
        );
        for n in rec {
            let (a, b) = (
                hf_std(col(&h, &on, n), 0.5, 0.05),
                hf_std(col(&h, &off, n), 0.5, 0.05),
            );
            println!(
                "{file}: {n}: std above 0.05 Hz with the wave filter {:.1} kN, without {:.1} kN",
                a / 1e3,
                b / 1e3
            );
            // The filter must take out most of what the wave-frequency motion
            // puts into the demand.
            assert!(b > 3.0 * a, "{file}: {n}: filter {a}, bypass {b}");
            // Issue 9 defect 4: the filter designed for the design sea (notch
            // at 0.42 rad/s, low-pass 0.25 rad/s) keeps the surge demand's
            // wave-frequency fluctuation below 50 kN with the tuning it was
            // designed with (the 0.5 rad/s notch let 60-75 kN through). Sway
            // stays about the same: what is left there above 0.05 Hz is
            // mostly the gusts' feed-forward.
            if n.ends_with("fx") && file == "storm.toml" {
                assert!(a < 50e3, "{n}: {a} N above 0.05 Hz");
            }
        }
    }
}

/// Issue 9, defect 5: the allocation used the nominal thrust although the
/// plant loses 10–36 % of it in the storm's current (crossflow past the
/// tunnels, propeller–thruster interaction), so the controller believed its
/// units gave thrust they did not, and saturated (and switched to heading
/// priority) late. With the loss allowance the warm start measures, the
/// thrust each group is asked for is the thrust it delivers.
#[test]
fn the_allocation_allows_for_the_thrust_the_units_lose() {
    let units = [
        "prop_1", "prop_2", "bow_1", "bow_2", "bow_3", "stern_1", "stern_2",
    ];
    let mut rec = vec![];
    for u in units {
        rec.push(format!("controller.thrust_req.{u}"));
        rec.push(format!("plant.thrust.{u}"));
    }
    let rec: Vec<&str> = rec.iter().map(String::as_str).collect();
    // Per group: 1 − mean |delivered| / mean |asked for|, after the first
    // 300 s (the fluctuations differ by the servo lag either way; the
    // systematic part is the loss).
    let shortfall = |set: &[(&str, ValueSpec)]| -> [f64; 3] {
        let (_, h, c) = storm("storm.toml", 1800.0, set, &rec);
        let t = col(&h, &c, "time");
        let from = t.iter().position(|x| *x >= 300.0).unwrap();
        let mut out = [0.0; 3];
        for (k, g) in ["prop", "bow", "stern"].iter().enumerate() {
            let (mut asked, mut got) = (0.0, 0.0);
            for u in units.iter().filter(|u| u.starts_with(g)) {
                let a = &col(&h, &c, &format!("controller.thrust_req.{u}"))[from..];
                let b = &col(&h, &c, &format!("plant.thrust.{u}"))[from..];
                asked += a.iter().map(|x| x.abs()).sum::<f64>();
                got += b.iter().map(|x| x.abs()).sum::<f64>();
            }
            out[k] = 1.0 - got / asked;
        }
        out
    };
    let with = shortfall(&[]);
    let zero = ValueSpec::Num(0.0, None);
    let without = shortfall(&[
        ("controller.alloc.loss_prop", zero.clone()),
        ("controller.alloc.loss_bow", zero.clone()),
        ("controller.alloc.loss_stern", zero),
    ]);
    println!("thrust shortfall (props, bow, stern): with the allowance {with:.3?}, without {without:.3?}");
    // Without the allowance each group falls short by its loss (8–36 %);
    // with it by what one factor per group cannot follow (the loss varies
    // with pitch and heading as the ship moves): within 4 %.
    for k in 0..3 {
        assert!(
            with[k].abs() < 0.04 && without[k] > 0.08,
            "group {k}: shortfall {:.3} with the allowance vs {:.3} without",
            with[k],
            without[k]
        );
    }
}
