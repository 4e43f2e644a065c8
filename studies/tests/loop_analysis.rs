//! The design analysis of section 2.5.1 on the default data (issue 10,
//! item 4): the defaults are stable with margins, and a gain the analysis
//! calls unstable makes the closed loop of the FMUs oscillate at the
//! predicted frequency, while a gain below the margin does not.

use dp_master::scenario::{Scenario, ValueSpec};
use dp_studies::loop_analysis::{analyse, Channel};
use dp_tests::root;
use std::path::PathBuf;

fn storm() -> PathBuf {
    root().join("scenarios/storm.toml")
}

fn gusts_off() -> Vec<(String, ValueSpec)> {
    vec![("plant.env.wind_gusts".into(), ValueSpec::Bool(false))]
}

#[test]
fn the_defaults_are_stable_with_margins() {
    let m =
        dp_studies::models::from_scenario(&storm(), &gusts_off(), "plant", "controller").unwrap();
    let cases = analyse(&m).unwrap();
    assert_eq!(cases.len(), 7);
    print!("{}", dp_studies::loop_analysis::markdown(&cases));
    for c in &cases {
        let g = &c.margins;
        assert!(g.stable, "{:?} zone {}: unstable", c.channel, c.zone);
        // Zone C is the fast, less damped recovery zone; A and B are
        // where the ship holds station. Usual minima of a control
        // engineer: 30° and ×2 where it works, 20° and ×1.4 at worst.
        let (pm, gm) = if c.zone == 'C' {
            (20.0, 1.4)
        } else {
            (30.0, 2.0)
        };
        assert!(
            g.phase_margin > pm,
            "{:?} {}: PM {}",
            c.channel,
            c.zone,
            g.phase_margin
        );
        let (ku, _) = g.gain_up.expect("a finite upper gain margin");
        assert!(ku > gm, "{:?} {}: GM {ku}", c.channel, c.zone);
        // The damping is what the undamped design model lacks.
        assert!(g.phase_margin > c.phase_margin_undamped);
    }
}

/// x channel, zone A everywhere (zone boundaries far out), calm sea
/// with the storm's current and mean wind: K × 0.8 GM settles, K × 1.3
/// GM oscillates at about the frequency the analysis predicts.
#[test]
fn a_gain_beyond_the_margin_makes_the_loop_oscillate_as_predicted() {
    let m =
        dp_studies::models::from_scenario(&storm(), &gusts_off(), "plant", "controller").unwrap();
    let cases = analyse(&m).unwrap();
    let xa = cases
        .iter()
        .find(|c| c.channel == Channel::X && c.zone == 'A')
        .unwrap();
    let (ku, wu) = xa.margins.gain_up.unwrap();
    let k = xa.lp.k;
    let run = |factor: f64| -> (f64, f64) {
        let mut sc = Scenario::load(&storm()).unwrap();
        sc.system.stop = 2400.0;
        sc.plots.clear();
        sc.verdict = None;
        sc.record.variables = Some(vec!["controller.err.x".into()]);
        let n = |x: f64| ValueSpec::Num(x, None);
        let mut over = gusts_off();
        over.extend([
            ("plant.env.hs".to_string(), n(0.0)),
            ("plant.sensor.acoustic_noise".into(), n(0.0)),
            ("plant.sensor.gyro_noise".into(), n(0.0)),
            ("plant.sensor.wind_speed_noise".into(), n(0.0)),
            ("plant.sensor.wind_dir_noise".into(), n(0.0)),
            ("plant.init.north".into(), n(2.0)),
            ("controller.zone.x_a".into(), n(1e4)),
            ("controller.zone.x_b".into(), n(1e4)),
            ("controller.pid.x.k_a".into(), n(factor * k)),
        ]);
        let d = tempfile::tempdir().unwrap();
        dp_master::run::run_scenario(&sc, &over, d.path()).unwrap();
        let text = std::fs::read_to_string(d.path().join("results.csv")).unwrap();
        let rows: Vec<(f64, f64)> = text
            .lines()
            .skip(1)
            .map(|l| {
                let mut f = l.split(',').map(|x| x.parse::<f64>().unwrap());
                (f.next().unwrap(), f.next().unwrap())
            })
            .filter(|(t, _)| *t >= 1200.0)
            .collect();
        let mean = rows.iter().map(|r| r.1).sum::<f64>() / rows.len() as f64;
        let std =
            (rows.iter().map(|r| (r.1 - mean).powi(2)).sum::<f64>() / rows.len() as f64).sqrt();
        // Frequency from the mean-crossings of the last 1200 s.
        let crossings = rows
            .windows(2)
            .filter(|w| (w[0].1 - mean) * (w[1].1 - mean) < 0.0)
            .count();
        let span = rows.last().unwrap().0 - rows[0].0;
        (std, std::f64::consts::PI * crossings as f64 / span)
    };
    let (s_ok, _) = run(0.8 * ku);
    let (s_bad, w_bad) = run(1.3 * ku);
    println!("x, zone A: predicted gain margin ×{ku:.2} at {wu:.3} rad/s; std of err.x over 1200-2400 s: {s_ok:.3} m at ×{:.2}, {s_bad:.3} m at ×{:.2} (oscillating at {w_bad:.3} rad/s)", 0.8 * ku, 1.3 * ku);
    assert!(s_ok < 0.1, "K × 0.8 GM should settle: std {s_ok}");
    assert!(
        s_bad > 10.0 * s_ok.max(0.01),
        "K × 1.3 GM should oscillate: std {s_bad}"
    );
    // The oscillation's frequency: near the predicted one (the limit
    // cycle sits where saturation bounds it, a little lower).
    assert!((w_bad - wu).abs() < 0.25 * wu, "{w_bad} vs {wu}");
}
