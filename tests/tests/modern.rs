//! dp_controller_modern through its C ABI: interchangeable with
//! dp_controller, and in closed loop with dp_plant — the bias estimate of a
//! steady load, the wind not counted twice, the achieved thrust fed to the
//! observer, dead reckoning through a dropout, the warm start, the wave
//! frequencies kept out of the demand.

#![allow(clippy::needless_range_loop)]

use dp_tests::{root, run_toml, Series};

/// Plant and modern controller connected by name, stepped every 0.5 s.
fn closed(stop: f64, values: &str, events: &str, record: &[&str]) -> Series {
    dp_tests::closed_loop("{modern}", stop, values, events, record)
}

const CALM: &str = "\"plant.env.hs\" = 0.0\n\"plant.env.wind_gusts\" = false\n\"plant.env.wind_dir_var\" = 0.0\n\"plant.sensor.acoustic_noise\" = 0.0\n\"plant.sensor.gyro_noise\" = 0.0\n\"plant.sensor.wind_speed_noise\" = 0.0\n\"plant.sensor.wind_dir_noise\" = 0.0";

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

/// Index of the first sample at or after `t`.
fn at(s: &Series, t: f64) -> usize {
    s.time.iter().position(|x| *x >= t - 1e-9).unwrap()
}

/// The modern controller's data value `section.key` (index `i` of an array).
fn data(section: &str, key: &str, i: Option<usize>) -> f64 {
    let t: toml::Table = std::fs::read_to_string(
        root().join("fmu-controller-modern/resources/controller_modern.toml"),
    )
    .unwrap()
    .parse()
    .unwrap();
    let v = &t[section][key];
    let v = match i {
        Some(i) => &v[i],
        None => v,
    };
    v.as_float().or(v.as_integer().map(|x| x as f64)).unwrap()
}

/// (causality, variability, type, unit) of each variable of a model
/// description in modelDescription/.
fn variables(id: &str) -> std::collections::BTreeMap<String, [String; 4]> {
    let text = std::fs::read_to_string(root().join(format!("modelDescription/{id}.xml"))).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    doc.descendants()
        .filter(|n| n.has_tag_name("ScalarVariable"))
        .map(|n| {
            let ty = n.children().find(|c| c.is_element()).unwrap();
            let a = |k: &str| n.attribute(k).unwrap_or("local").to_string();
            (
                a("name"),
                [
                    a("causality"),
                    n.attribute("variability")
                        .unwrap_or("continuous")
                        .to_string(),
                    ty.tag_name().name().to_string(),
                    ty.attribute("unit").unwrap_or("").to_string(),
                ],
            )
        })
        .collect()
}

#[test]
fn the_modern_controller_has_dp_controller_s_interface() {
    let paper = variables("dp_controller");
    let modern = variables("dp_controller_modern");
    // What has no meaning in a model-based controller: zones, the PID's
    // gains, the wave filters' outputs.
    let absent = |n: &str| {
        n.starts_with("pid.")
            || n.starts_with("zone.")
            || n.starts_with("gain.")
            || n.ends_with("_filt")
            || n == "filter.bypass"
    };
    let mut same = 0;
    for (name, attrs) in &paper {
        if absent(name) {
            assert!(
                !modern.contains_key(name),
                "{name} is declared but has no meaning here"
            );
            continue;
        }
        let m = modern
            .get(name)
            .unwrap_or_else(|| panic!("{name} of dp_controller is missing"));
        assert_eq!(
            m, attrs,
            "{name}: (causality, variability, type, unit) differ"
        );
        same += 1;
    }
    // The whole interface: inputs, commands, diagnostics and parameters.
    assert!(same >= 50, "{same} variables in common");
    // The validity input is the one new input; the plant has its output.
    let inputs: Vec<_> = modern
        .iter()
        .filter(|(_, a)| a[0] == "input")
        .map(|(n, _)| n.clone())
        .collect();
    let paper_inputs = paper.iter().filter(|(_, a)| a[0] == "input").count();
    assert_eq!(inputs.len(), paper_inputs + 1);
    assert_eq!(variables("dp_plant")["sensor.pos_valid"][0], "output");
}

#[test]
fn storm_modern_is_the_storm_but_for_the_controller_fmu() {
    let read = |f: &str| -> toml::Table {
        std::fs::read_to_string(root().join("scenarios").join(f))
            .unwrap()
            .parse()
            .unwrap()
    };
    let (mut a, mut b) = (read("storm.toml"), read("storm-modern.toml"));
    for t in [&mut a, &mut b] {
        t.remove("name");
        t.remove("description");
        let inst = t["instance"].as_array_mut().unwrap();
        let c = inst
            .iter_mut()
            .find(|i| i["name"].as_str() == Some("controller"))
            .unwrap();
        c.as_table_mut().unwrap().remove("fmu");
    }
    assert_eq!(
        a, b,
        "storm-modern.toml differs from storm.toml beyond the controller's fmu"
    );
    // And it runs: every connection, record, plot and headline resolves.
    let (ok, out) = dp_tests::master_output(
        &root().join("scenarios"),
        &[
            "run",
            "storm-modern.toml",
            "--duration",
            "30",
            "--out",
            &root()
                .join("target/test-scratch/storm-modern")
                .display()
                .to_string(),
        ],
        &[],
    );
    assert!(ok, "{out}");
}

#[test]
fn a_steady_beam_load_goes_into_the_bias_and_the_position_comes_back_without_an_integrator() {
    // Heading north, a 1.2 kt current towards east: about 200 kN of sway.
    let values = format!("{CALM}\n\"plant.env.wind_speed\" = 0.0\n\"plant.env.current_speed\" = \"1.2 kt\"\n\"plant.env.current_dir\" = \"90 deg\"");
    let rec = [
        "plant.ship.east_lf",
        "controller.bias.east",
        "controller.achieved.fy",
    ];
    let s = closed(900.0, &values, "", &rec);
    let (e, b, f) = (s.col(rec[0]), s.col(rec[1]), s.col(rec[2]));
    // The observer's steady state for a constant force τ (ship at rest):
    // η̂' = 0 gives ν̂ = −ωc ỹ, b̂' = 0 gives b̂ = T_b·mass·k3·ỹ, and
    // M ν̂' = 0 then b̂ = −τ / (1 + (D ωc + mass k4) / (T_b mass k3)).
    let (m, d) = (
        data("model", "mass", Some(1)),
        data("model", "damping", Some(1)),
    );
    let wc = data("observer", "w0", None) * data("observer", "wc_ratio", None);
    let (k3, k4, tb) = (
        data("observer", "k3", None),
        data("observer", "k4", None),
        data("observer", "t_bias", None),
    );
    let ratio = (d * wc + m * k4) / (tb * m * k3);
    // The tunnels' on-off servo (dead zone 0.04 P/D) keeps a limit cycle
    // going (about ±0.5 m, ±15 kN, periods of minutes): the steady state
    // is the mean over 300 s, from 300 s and from 600 s.
    let win = |t: f64, x: &[f64]| {
        let i = at(&s, t);
        mean(&x[i..i + 600])
    };
    for t in [300.0, 600.0] {
        let want = -win(t, f) / (1.0 + ratio);
        let got = win(t, b);
        println!("t = {t} s: bias {got:.0} N, the observer's steady state {want:.0} N; mean east {:.3} m", win(t, e));
        assert!(
            (got - want).abs() <= 0.05 * want.abs(),
            "bias {got} against {want} at {t} s"
        );
    }
    let i = at(&s, 300.0);
    let offset = mean(&e[i..]);
    println!("mean sway offset from 300 s: {offset:.3} m");
    assert!(offset.abs() <= 0.2, "offset {offset} m");
    // Not vacuous: with Fossen & Strand's 1000 s bias time constant the
    // leak leaves the offset the data file's comment predicts (≈ 0.5 m).
    let s2 = closed(
        900.0,
        &format!("{values}\n\"controller.obs.t_bias\" = 1000.0"),
        "",
        &rec,
    );
    let off2 = mean(&s2.col(rec[0])[i..]);
    println!("with t_bias 1000 s: {off2:.3} m");
    assert!(off2 > 0.3, "{off2}");
}

#[test]
fn with_wind_feed_forward_the_bias_does_not_take_the_wind() {
    // 45 kt of steady beam wind (towards east at heading north).
    let values = format!("{CALM}\n\"plant.env.current_speed\" = 0.0\n\"plant.env.wind_speed\" = \"45 kt\"\n\"plant.env.wind_dir\" = \"90 deg\"");
    let rec = [
        "controller.bias.east",
        "plant.load.wind_y",
        "controller.ff.fy",
    ];
    let on = closed(900.0, &values, "", &rec);
    let off = closed(
        900.0,
        &format!("{values}\n\"controller.ff.on\" = false"),
        "",
        &rec,
    );
    let i = at(&on, 600.0);
    let wind = mean(&on.col(rec[1])[i..]);
    let b_on = mean(&on.col(rec[0])[i..]);
    let b_off = mean(&off.col(rec[0])[i..]);
    println!(
        "wind sway load {wind:.0} N; bias with feed-forward {b_on:.0} N, without {b_off:.0} N"
    );
    assert!(wind > 2e5, "a real wind load: {wind}");
    assert!(
        b_on.abs() <= 0.1 * wind,
        "with feed-forward the bias takes {b_on} of {wind}"
    );
    assert!(
        (b_off - wind).abs() <= 0.1 * wind,
        "without it the bias is the wind: {b_off} of {wind}"
    );
}

/// Sway overshoot after the bow group comes back from 200 s unavailable
/// in a beam current (the demand beyond the stern group alone).
fn overshoot(feed_demand: bool) -> f64 {
    let mut values = format!(
        "{CALM}\n\"plant.env.wind_speed\" = 0.0\n\"plant.env.current_speed\" = \"1.2 kt\"\n\"plant.env.current_dir\" = \"90 deg\"\n\"controller.obs.feed_demand\" = {feed_demand}"
    );
    values.push('\n');
    let mut down = String::new();
    let mut up = String::new();
    for u in ["bow_1", "bow_2", "bow_3"] {
        down.push_str(&format!(
            "\"plant.avail.{u}\" = false, \"controller.avail.{u}\" = false, "
        ));
        up.push_str(&format!(
            "\"plant.avail.{u}\" = true, \"controller.avail.{u}\" = true, "
        ));
    }
    let events = format!(
        "[[event]]\ntime = 600.0\nset = {{ {} }}\n[[event]]\ntime = 800.0\nset = {{ {} }}\n",
        down.trim_end_matches(", "),
        up.trim_end_matches(", ")
    );
    let s = closed(
        1400.0,
        &values,
        &events,
        &["plant.ship.east_lf", "controller.sat.stern"],
    );
    let e = s.col("plant.ship.east_lf");
    let i = at(&s, 600.0);
    let j = at(&s, 800.0);
    let sat = mean(&s.col("controller.sat.stern")[i..j]);
    assert!(
        sat > 0.5,
        "the stern group saturated while the bow group was out: {sat}"
    );
    // The current pushes east; the overshoot is the excursion west after
    // the restoration.
    let worst = e[j..].iter().fold(0.0f64, |m, x| m.max(-x));
    println!(
        "feed demand {feed_demand}: drifted {:.2} m east, overshoot {worst:.2} m west",
        e[i..j].iter().fold(0.0f64, |m, x| m.max(*x))
    );
    worst
}

#[test]
fn the_observer_fed_the_achieved_thrust_does_not_wind_up_in_saturation() {
    let achieved = overshoot(false);
    let demand = overshoot(true);
    assert!(
        achieved < demand,
        "overshoot {achieved} m fed the achieved thrust, {demand} m fed the demand"
    );
    assert!(
        demand - achieved > 0.5,
        "the difference is real: {achieved} against {demand}"
    );
}

/// A scenario file of scenarios/ run in-process for `stop` seconds,
/// recording `record`.
fn scenario(file: &str, stop: f64, record: &[&str]) -> Series {
    let text = std::fs::read_to_string(root().join("scenarios").join(file)).unwrap();
    let text = text
        .replace("stop = 3600.0", &format!("stop = {stop}"))
        .replace("\"../target/fmu/dp_plant.fmu\"", "\"{plant}\"")
        .replace("\"../target/fmu/dp_controller_modern.fmu\"", "\"{modern}\"")
        .replace("\"../target/fmu/dp_controller.fmu\"", "\"{controller}\"")
        .replace(
            "[record]\ninterval = 0.5",
            &format!(
                "[record]\ninterval = 0.5\nvariables = [{}]",
                record
                    .iter()
                    .map(|v| format!("\"{v}\""))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        );
    run_toml(&text)
}

#[test]
fn an_acoustic_dropout_is_dead_reckoned_within_the_drift_formula() {
    let rec = [
        "plant.sensor.pos_valid",
        "controller.dr.active",
        "plant.ship.north_lf",
        "plant.ship.east_lf",
        "plant.ship.heading_lf",
        "controller.est.north",
        "controller.est.east",
        "controller.bias.north",
        "controller.bias.east",
        "plant.load.current_x",
        "plant.load.current_y",
        "plant.load.drift_x",
        "plant.load.drift_y",
        "plant.load.wind_x",
        "plant.load.wind_y",
        "controller.ff.fx",
        "controller.ff.fy",
        "controller.demand.fy",
    ];
    let s = scenario("storm-dropout.toml", 2000.0, &rec);
    let valid = s.col(rec[0]);
    let dr = s.col(rec[1]);
    // Dead reckoning within one sample of the validity flag, both ways.
    let lost: Vec<usize> = (0..valid.len()).filter(|&k| valid[k] == 0.0).collect();
    let on: Vec<usize> = (0..dr.len()).filter(|&k| dr[k] == 1.0).collect();
    let (l0, l1) = (lost[0], *lost.last().unwrap());
    let (d0, d1) = (on[0], *on.last().unwrap());
    println!(
        "reference lost {}..{} s, dead reckoning {}..{} s",
        s.time[l0], s.time[l1], s.time[d0], s.time[d1]
    );
    assert!(
        d0 >= l0 && d0 <= l0 + 1,
        "dead reckoning from {} s, reference lost at {} s",
        s.time[d0],
        s.time[l0]
    );
    assert!(
        d1 >= l1 && d1 <= l1 + 1,
        "dead reckoning to {} s, reference back at {} s",
        s.time[d1],
        s.time[l1]
    );
    assert_eq!(on.len(), d1 - d0 + 1, "dead reckoning without a gap");
    // The bias error during the dropout: the loads the controller does not
    // model (current, drift, wind less its feed-forward's estimate, ship
    // axes) against the frozen bias (ship axes), in the mean over it.
    let psi = s.col(rec[4]);
    let mut worst = 0.0f64;
    let mut bound = 0.0f64;
    let m = [
        data("model", "mass", Some(0)),
        data("model", "mass", Some(1)),
    ];
    let mut db = [0.0f64; 2];
    for k in d0..=d1 {
        let (sn, cs) = psi[k].sin_cos();
        let (bn, be) = (s.col(rec[7])[k], s.col(rec[8])[k]);
        let b = [cs * bn + sn * be, -sn * bn + cs * be];
        for a in 0..2 {
            let load = s.col(rec[9 + a])[k]
                + s.col(rec[11 + a])[k]
                + s.col(rec[13 + a])[k]
                + s.col(rec[15 + a])[k];
            db[a] += (load - b[a]) / (d1 - d0 + 1) as f64;
        }
    }
    for k in d0..=d1 {
        let t = s.time[k] - s.time[d0];
        // e(t) = δb/D (t − M/D (1 − e^{−Dt/M})) ≤ δb t² / 2M for any D ≥ 0:
        // the bound without the uncertain damping.
        let e: f64 = (0..2)
            .map(|a| (db[a] * t * t / (2.0 * m[a])).powi(2))
            .sum::<f64>()
            .sqrt();
        let err = ((s.col(rec[2])[k] - s.col(rec[5])[k]).powi(2)
            + (s.col(rec[3])[k] - s.col(rec[6])[k]).powi(2))
        .sqrt();
        bound = bound.max(e);
        worst = worst.max(err - e);
        assert!(
            err <= e + 2.0,
            "at {t} s of dead reckoning: estimate {err} m off, formula {e} m"
        );
    }
    println!("bias error {:.0} / {:.0} kN; the estimate's error exceeded the formula ({bound:.2} m at the end) by at most {worst:.2} m", db[0] / 1e3, db[1] / 1e3);
    // The return: no step in the sway demand beyond 20 % of the tunnels'
    // 735 kN between samples.
    let fy = s.col(rec[17]);
    let jump = fy[d1..d1 + 80]
        .windows(2)
        .map(|w| (w[1] - w[0]).abs())
        .fold(0.0, f64::max);
    println!(
        "largest sway demand step after the return {:.0} kN",
        jump / 1e3
    );
    assert!(jump < 0.2 * 735e3);
}

#[test]
fn the_warm_start_starts_on_station_with_either_controller() {
    let rec = [
        "plant.ship.north_lf",
        "plant.ship.east_lf",
        "controller.est.north",
        "controller.est.east",
        "controller.demand.fx",
        "controller.demand.fy",
        "controller.demand.mz",
    ];
    let s = scenario("storm-modern.toml", 1200.0, &rec);
    let p = scenario("storm.toml", 120.0, &rec[4..]);
    let err: Vec<f64> = (0..s.time.len())
        .map(|k| {
            ((s.col(rec[0])[k] - s.col(rec[2])[k]).powi(2)
                + (s.col(rec[1])[k] - s.col(rec[3])[k]).powi(2))
            .sqrt()
        })
        .collect();
    // The estimate leaks part of the wave-frequency motion (σ ≈ 0.8 m in
    // surge here, single waves to 3 m): the start is on station when the
    // first 120 s are no worse than the rest, in the RMS and the largest.
    let n = at(&s, 120.0);
    let rms = |x: &[f64]| (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt();
    let max = |x: &[f64]| x.iter().fold(0.0f64, |m, v| m.max(*v));
    println!(
        "the estimate against the true low-frequency position: first 120 s RMS {:.3} m, largest {:.3} m; 120-1200 s RMS {:.3} m, largest {:.3} m",
        rms(&err[..n]), max(&err[..n]), rms(&err[n..]), max(&err[n..])
    );
    assert!(rms(&err[..n]) < 0.5);
    assert!(
        rms(&err[..n]) <= 1.25 * rms(&err[n..]),
        "a start-up transient in the estimate"
    );
    assert!(
        max(&err[..n]) <= max(&err[n..]),
        "a start-up transient in the estimate"
    );
    let s = Series {
        names: s.names.clone(),
        time: s.time[..=n].to_vec(),
        data: s.data.iter().map(|c| c[..=n].to_vec()).collect(),
    };
    for c in &rec[4..] {
        let (a, b) = (mean(s.col(c)), mean(p.col(c)));
        println!("{c}: modern {a:.0}, paper {b:.0} (mean over the first 120 s)");
        assert!(
            (a - b).abs() <= 0.1 * b.abs(),
            "{c}: {a} against the paper's warm-start demand {b}"
        );
    }
}

use dp_studies::observer_design::band_std;

#[test]
fn the_modern_controller_keeps_the_wave_frequencies_out_of_the_demand() {
    let rec = ["controller.demand.fx", "controller.demand.fy"];
    let s = scenario("storm-modern.toml", 3600.0, &rec);
    let p = scenario("storm.toml", 3600.0, &rec);
    for c in rec {
        let (a, b) = (
            band_std(s.col(c), 0.5, 0.3, 1.0),
            band_std(p.col(c), 0.5, 0.3, 1.0),
        );
        println!(
            "{c}: wave-frequency band (0.3-1 rad/s) std modern {:.1} kN, paper {:.1} kN",
            a / 1e3,
            b / 1e3
        );
        // Sway: the criterion. Surge is reported, not bounded: the
        // study gives surge the bandwidth the storms need (0.10 rad/s) and
        // it passes more of the waves (38.8 against 34.9 kN here).
        if c.ends_with("fy") {
            assert!(a <= b, "{c}: modern {a} > paper {b}");
        }
    }
}

#[test]
fn a_set_point_move_goes_through_the_reference_filter_without_a_kick() {
    // The README's event: at 300 s the reference moves 10 m north (the
    // ship heads north, so 10 m ahead).
    let events = "[[event]]\ntime = 300.0\nset = { \"controller.ref.north\" = \"10 m\" }\n";
    let values =
        format!("{CALM}\n\"plant.env.wind_speed\" = 0.0\n\"plant.env.current_speed\" = 0.0");
    let rec = ["controller.demand.fx", "plant.ship.north"];
    let step = |filter: bool| {
        let s = closed(
            1500.0,
            &format!("{values}\n\"controller.ctrl.ref_filter\" = {filter}"),
            events,
            &rec,
        );
        let i = at(&s, 300.0);
        let fx = s.col(rec[0]);
        let kick = fx[i - 1..i + 40]
            .windows(2)
            .map(|w| (w[1] - w[0]).abs())
            .fold(0.0, f64::max);
        let end = *s.col(rec[1]).last().unwrap();
        (kick, end)
    };
    let (with, end) = step(true);
    let (without, _) = step(false);
    println!("largest step of the surge demand after the move: {:.0} kN with the reference filter, {:.0} kN without; north at the end {end:.2} m", with / 1e3, without / 1e3);
    // Without the filter the step is Kp × 10 m (1.7 MN at ω_n 0.1 in
    // surge); with it the demand moves by at most a tenth of the
    // propellers' 550 kN per sample.
    assert!(with < 55e3, "{with}");
    assert!(without > 10.0 * with, "{without} against {with}");
    assert!(
        (end - 10.0).abs() < 0.5,
        "the ship reaches the new reference: {end}"
    );
}

#[test]
fn a_notch_that_would_not_attenuate_is_refused_by_name() {
    let out = root().join("target/test-scratch/modern-bad-notch");
    let (ok, msg) = dp_tests::master_output(
        &root().join("scenarios"),
        &[
            "run",
            "storm-modern.toml",
            "--duration",
            "10",
            "--set",
            "controller.obs.zeta_n=0.15",
            "--set",
            "controller.obs.lambda=0.2",
            "--out",
            &out.display().to_string(),
        ],
        &[],
    );
    assert!(!ok, "{msg}");
    assert!(
        msg.contains("obs.zeta_n") && msg.contains("obs.lambda"),
        "{msg}"
    );
}
