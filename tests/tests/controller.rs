//! dp_controller through its C ABI, alone and in closed loop with dp_plant.

use dp_tests::{root, run_toml, std, Series};
use std::f64::consts::PI;

fn ctrl_data() -> toml::Table {
    std::fs::read_to_string(root().join("fmu-controller/resources/controller.toml"))
        .unwrap()
        .parse()
        .unwrap()
}

fn start(name: &str) -> f64 {
    let info = dp_controller::model_info();
    match info.variables[info.index_of(name).unwrap()].start {
        fmi2_export::Start::Num(x) => x,
        _ => panic!("{name}"),
    }
}

/// Polynomial product (coefficients, highest power first).
fn pmul(a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut c = vec![0.0; a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            c[i + j] += x * y;
        }
    }
    c
}

/// Π(z − r) for complex roots given as [re, im] pairs, real coefficients.
fn from_roots(roots: &[(f64, f64)]) -> Vec<f64> {
    let mut p: Vec<(f64, f64)> = vec![(1.0, 0.0)];
    for &(rr, ri) in roots {
        let mut q = vec![(0.0, 0.0); p.len() + 1];
        for (i, &(a, b)) in p.iter().enumerate() {
            q[i].0 += a;
            q[i].1 += b;
            q[i + 1].0 -= a * rr - b * ri;
            q[i + 1].1 -= a * ri + b * rr;
        }
        p = q;
    }
    p.iter().map(|c| c.0).collect()
}

/// First `n` samples of the impulse response of N(z)/D(z) (deg N ≤ deg D),
/// by long division in powers of z⁻¹.
fn impulse(num: &[f64], den: &[f64], n: usize) -> Vec<f64> {
    let shift = den.len() - num.len();
    let mut b = vec![0.0; shift];
    b.extend_from_slice(num);
    let mut h = vec![0.0; n];
    for k in 0..n {
        let mut v = if k < b.len() { b[k] } else { 0.0 };
        for j in 1..den.len().min(k + 1) {
            v -= den[j] * h[k - j];
        }
        h[k] = v / den[0];
    }
    h
}

fn controller_alone(stop: f64, values: &str, events: &str, record: &[&str]) -> Series {
    let vars: Vec<String> = record.iter().map(|v| format!("\"c.{v}\"")).collect();
    run_toml(&format!(
        r#"stop = {stop}
base_step = 0.5
[[instance]]
name = "c"
fmu = "{{controller}}"
[instance.values]
{values}
{events}
[record]
variables = [{}]
"#,
        vars.join(", ")
    ))
}

#[test]
fn filter_and_pid_reproduce_the_z_transfer_functions() {
    // An impulse of 1 mm in the acoustic x position (x error −1 mm) through the
    // x channel, zone A throughout, no feed-forward; against the inverse
    // z-transform of H_filter(z)·H_pid(z) by long division.
    let s = controller_alone(
        100.0,
        "\"ff.on\" = false\n\"zone.x_a\" = 1000.0\n\"zone.x_b\" = 2000.0\n\"sensor.pos_x\" = 0.001",
        r#"[[event]]
time = 0.5
set = { "c.sensor.pos_x" = 0.0 }"#,
        &["demand.fx"],
    );
    let d = ctrl_data();
    let f = &d["filters"]["position"];
    let roots = |k: &str| -> Vec<(f64, f64)> {
        f[k].as_array()
            .unwrap()
            .iter()
            .map(|c| (c[0].as_float().unwrap(), c[1].as_float().unwrap()))
            .collect()
    };
    let kf = f["gain"].as_float().unwrap();
    let (k, ti, td, t) = (
        start("pid.x.k_a"),
        start("pid.x.ti_a"),
        start("pid.x.td_a"),
        start("ctrl.period"),
    );
    // H_pid = K [z(z−1) + a z(z+1) + b (z−1)²] / (z(z−1)), a = T/2τ_i, b = τ_d/T.
    let (a, b) = (t / (2.0 * ti), td / t);
    let pid_num: Vec<f64> = [1.0 + a + b, -1.0 + a - 2.0 * b, b]
        .iter()
        .map(|c| k * c)
        .collect();
    let pid_den = vec![1.0, -1.0, 0.0];
    let num: Vec<f64> = pmul(&from_roots(&roots("zeros")), &pid_num)
        .iter()
        .map(|c| kf * c)
        .collect();
    let den = pmul(&from_roots(&roots("poles")), &pid_den);
    let h = impulse(&num, &den, 200);
    // The master records at tick m the output computed from the sample at m−1.
    let got = s.col("c.demand.fx");
    let scale = h.iter().fold(0.0f64, |m, x| m.max(x.abs())) * 1e-3;
    let mut worst = 0.0f64;
    for kk in 0..199 {
        worst = worst.max((got[kk + 1] - (-1e-3 * h[kk])).abs());
    }
    println!(
        "impulse response: largest difference {:.2e} of a peak {scale:.3e} N",
        worst
    );
    assert!(worst <= 1e-9 * scale, "{worst} vs {scale}");
    assert!(
        h[50].abs() > 0.0 && got[10] != 0.0,
        "the response is not trivially zero"
    );
}

#[test]
fn zones_raise_the_gains_with_k_over_ti_constant_and_no_bump() {
    // Ship 3 m, then 8 m south of the reference: x error in zones B then C.
    let s = controller_alone(
        300.0,
        "\"ff.on\" = false\n\"sensor.pos_x\" = -1.0",
        r#"[[event]]
time = 100.0
set = { "c.sensor.pos_x" = -3.0 }
[[event]]
time = 200.0
set = { "c.sensor.pos_x" = -8.0 }"#,
        &[
            "zone.x",
            "gain.x.k",
            "gain.x.ti",
            "gain.x.td",
            "demand.fx",
            "err.x_filt",
        ],
    );
    let at = |t: f64, c: &str| s.col(c)[(t / 0.5) as usize];
    assert_eq!(at(90.0, "c.zone.x"), 1.0);
    assert_eq!(at(190.0, "c.zone.x"), 2.0);
    assert_eq!(at(290.0, "c.zone.x"), 3.0);
    let (ka, tia, tda, tdb, kc, tdc) = (
        start("pid.x.k_a"),
        start("pid.x.ti_a"),
        start("pid.x.td_a"),
        start("pid.x.td_b"),
        start("pid.x.k_c"),
        start("pid.x.td_c"),
    );
    assert_eq!(
        (
            at(90.0, "c.gain.x.k"),
            at(90.0, "c.gain.x.ti"),
            at(90.0, "c.gain.x.td")
        ),
        (ka, tia, tda)
    );
    assert_eq!(
        (
            at(190.0, "c.gain.x.k"),
            at(190.0, "c.gain.x.ti"),
            at(190.0, "c.gain.x.td")
        ),
        (ka, tia, tdb),
        "zone B: only τ_d grows"
    );
    assert_eq!(at(290.0, "c.gain.x.k"), kc);
    assert_eq!(at(290.0, "c.gain.x.td"), tdc);
    assert!(kc > ka && tdb > tda && tdc > tda);
    for t in [90.0, 190.0, 290.0] {
        let r = at(t, "c.gain.x.k") / at(t, "c.gain.x.ti");
        assert!((r - ka / tia).abs() < 1e-12 * r, "K/τ_i at {t} s: {r}");
    }
    // No bump at the switches: against runs that stay in the previous zone,
    // the demand is the same at the switching sample and departs smoothly
    // (the transfer term decays over zone.transfer_time = 20 s).
    let z = s.col("c.zone.x");
    let u = s.col("c.demand.fx");
    for (from, stay) in [
        (1.0, "\"zone.x_a\" = 1000.0\n\"zone.x_b\" = 2000.0"),
        (2.0, "\"zone.x_b\" = 1000.0"),
    ] {
        let r = controller_alone(
            300.0,
            &format!("\"ff.on\" = false\n\"sensor.pos_x\" = -1.0\n{stay}"),
            r#"[[event]]
time = 100.0
set = { "c.sensor.pos_x" = -3.0 }
[[event]]
time = 200.0
set = { "c.sensor.pos_x" = -8.0 }"#,
            &["demand.fx"],
        );
        let v = r.col("c.demand.fx");
        let k = (1..z.len())
            .find(|k| z[*k - 1] == from && z[*k] == from + 1.0)
            .expect("a zone change");
        // Record k holds the output of the sample at tick k−1, the first in the new zone.
        // Equal to rounding (1e-12 relative): the transfer term is the
        // difference of the two zones' P and D parts, added and subtracted.
        let same = u[..=k]
            .iter()
            .zip(&v[..=k])
            .all(|(a, b)| (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1.0));
        assert!(
            same,
            "bump at the switch from zone {from}: {} vs {}",
            u[k], v[k]
        );
        // One sample later the runs differ by exactly what the new gains do
        // with the new error increment, plus the decaying transfer term.
        let ef = s.col("c.err.x_filt");
        let (ko, to, kn, tn) = if from == 1.0 {
            (ka, tda, ka, tdb)
        } else {
            (ka, tdb, kc, tdc)
        };
        let gamma = (-0.5f64 / start("zone.transfer_time")).exp();
        let (e0, e1, de0, de1) = (ef[k], ef[k + 1], ef[k] - ef[k - 1], ef[k + 1] - ef[k]);
        let want = (kn - ko) * (e1 - gamma * e0) + (kn * tn - ko * to) / 0.5 * (de1 - gamma * de0);
        let d = u[k + 1] - v[k + 1];
        let bump = ((kn - ko) * e0 + (kn * tn - ko * to) / 0.5 * de0).abs();
        println!("zone {from} -> {}: demand equal at the switch (a bump would be {bump:.0} N); one sample later {d:.1} N apart, expected {want:.1} N", from + 1.0);
        assert!((d - want).abs() < 1e-6 * bump.max(1.0), "{d} vs {want}");
    }
}

/// Closed loop of dp_plant and dp_controller at 0.5 s.
fn closed(stop: f64, values: &str, events: &str, record: &[&str]) -> Series {
    dp_tests::closed_loop("{controller}", stop, values, events, record)
}

const CALM: &str = "\"plant.env.hs\" = 0.0\n\"plant.env.wind_gusts\" = false\n\"plant.sensor.acoustic_noise\" = 0.0\n\"plant.sensor.gyro_noise\" = 0.0\n\"plant.sensor.wind_speed_noise\" = 0.0\n\"plant.sensor.wind_dir_noise\" = 0.0";

#[test]
fn integral_action_removes_the_static_error_in_current_and_wind() {
    // 2 kt current and 45 kt mean wind (the storm's directions), no waves, no gusts, no noise.
    let s = closed(
        7200.0,
        CALM,
        "",
        &[
            "controller.err.x",
            "controller.err.y",
            "controller.err.heading",
        ],
    );
    // The tunnels' on-off servos have a dead zone (0.04 P/D): with integral
    // action the loop settles into a small limit cycle around the
    // reference instead of at it (the pitch moves only in steps of about
    // the dead zone). The static error is the mean over the last half
    // hour; the limit cycle's amplitude is bounded separately.
    let last = s.time.len() - 3600; // the last 1800 s
    let tail = |c: &str| &s.col(c)[last..];
    let mean = |c: &str| tail(c).iter().sum::<f64>() / tail(c).len() as f64;
    let worst = |c: &str| tail(c).iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let (mx, my, mh) = (
        mean("controller.err.x"),
        mean("controller.err.y"),
        mean("controller.err.heading").to_degrees(),
    );
    let (ex, ey, eh) = (
        worst("controller.err.x"),
        worst("controller.err.y"),
        worst("controller.err.heading").to_degrees(),
    );
    println!(
        "after 2 h: mean error x {mx:.4} m, y {my:.4} m, heading {mh:.4} deg; limit cycle |x| ≤ {ex:.3} m, |y| ≤ {ey:.3} m, |heading| ≤ {eh:.3} deg"
    );
    // Without integral action the mean errors would be metres (the storm's
    // mean loads over the proportional gains).
    assert!(mx.abs() < 0.1 && my.abs() < 0.1 && mh.abs() < 0.1);
    assert!(ex < 1.0 && ey < 1.0 && eh < 1.5);
}

fn step_response(err: &[f64], time: &[f64], t0: f64, size: f64, band: f64) -> (f64, f64) {
    // err = reference − actual: from `size` at the step towards 0.
    let k0 = time.iter().position(|t| *t >= t0).unwrap();
    let over = err[k0..]
        .iter()
        .map(|e| -e * size.signum())
        .fold(0.0f64, f64::max)
        / size.abs();
    let last_out = (k0..err.len())
        .rev()
        .find(|k| err[*k].abs() > band)
        .map_or(k0, |k| k + 1);
    (over, time[last_out.min(time.len() - 1)] - t0)
}

#[test]
fn new_references_are_reached_without_instability() {
    let ev = r#"[[event]]
time = 2400.0
set = { "controller.ref.north" = "10 m" }"#;
    let s = closed(
        6000.0,
        CALM,
        ev,
        &["controller.err.x", "controller.err.y", "plant.ship.north"],
    );
    // Settling into ±1 m: the dead-zone limit cycle (see the static-error
    // test) is about ±0.6 m; the position reached is the mean of the last
    // 1800 s.
    let (over, settle) = step_response(s.col("controller.err.x"), &s.time, 2400.5, 10.0, 1.0);
    println!(
        "10 m step north: overshoot {:.1} %, settling into ±1 m after {settle:.0} s",
        over * 100.0
    );
    let north = s.col("plant.ship.north");
    let k = north.len() - 3600;
    let n = north[k..].iter().sum::<f64>() / (north.len() - k) as f64;
    assert!((n - 10.0).abs() < 0.2, "reached the new position: {n}");
    assert!(over < 0.5 && settle < 2400.0);
    let ev = r#"[[event]]
time = 2400.0
set = { "controller.ref.heading" = "10 deg" }"#;
    let s = closed(
        6000.0,
        CALM,
        ev,
        &["controller.err.heading", "plant.ship.heading"],
    );
    let e: Vec<f64> = s
        .col("controller.err.heading")
        .iter()
        .map(|x| x.to_degrees())
        .collect();
    // ±1.5°: the heading's dead-zone limit cycle is about ±0.8°.
    let (over, settle) = step_response(&e, &s.time, 2400.5, 10.0, 1.5);
    println!(
        "10 deg heading step: overshoot {:.1} %, settling into ±1.5 deg after {settle:.0} s",
        over * 100.0
    );
    let hd = s.col("plant.ship.heading");
    let k = hd.len() - 3600;
    let h = (hd[k..].iter().sum::<f64>() / (hd.len() - k) as f64).to_degrees();
    assert!(
        (h - 10.0).abs() < 0.3,
        "reached the new heading (mean of the last 1800 s): {h}"
    );
    assert!(over < 0.5 && settle < 2400.0);
}

fn hf_power(x: &[f64], dt: f64, f_min: f64) -> f64 {
    let n = x.len();
    let m = x.iter().sum::<f64>() / n as f64;
    let mut p = 0.0;
    let df = 1.0 / (n as f64 * dt);
    let mut k = (f_min / df).ceil() as usize;
    while (k as f64) * df < 0.5 / dt {
        let w = 2.0 * PI * k as f64 * df * dt;
        let (mut re, mut im) = (0.0, 0.0);
        for (j, v) in x.iter().enumerate() {
            let (s, c) = (w * j as f64).sin_cos();
            re += (v - m) * c;
            im += (v - m) * s;
        }
        p += re * re + im * im;
        k += 1;
    }
    p
}

const STORM_REC: [&str; 5] = [
    "controller.demand.fx",
    "controller.demand.fy",
    "controller.demand.mz",
    "controller.err.x",
    "controller.err.y",
];

#[test]
fn the_wave_filter_keeps_wave_frequencies_out_of_the_thrust_demand() {
    let on = closed(3600.0, "", "", &STORM_REC);
    let off = closed(
        3600.0,
        "\"controller.filter.bypass\" = true",
        "",
        &STORM_REC,
    );
    for c in [
        "controller.demand.fx",
        "controller.demand.fy",
        "controller.demand.mz",
    ] {
        let (a, b) = (
            hf_power(on.col(c), 0.5, 0.05),
            hf_power(off.col(c), 0.5, 0.05),
        );
        println!(
            "{c}: power at >= 0.05 Hz with the filter / bypassed = 1 / {:.0}",
            b / a
        );
        assert!(b >= 10.0 * a, "{c}: {a} vs {b}");
    }
}

#[test]
fn wind_feed_forward_reduces_the_position_error() {
    let on = closed(3600.0, "", "", &STORM_REC);
    let off = closed(3600.0, "\"controller.ff.on\" = false", "", &STORM_REC);
    let r = |s: &Series| {
        let x = s.col("controller.err.x");
        let y = s.col("controller.err.y");
        (std(x).powi(2) + std(y).powi(2)).sqrt()
    };
    let ratio = r(&on) / r(&off);
    println!("storm: std of the position error with feed-forward / without = {ratio:.3} ({:.2} m / {:.2} m)", r(&on), r(&off));
    assert!(ratio < 1.0);
}

#[test]
fn heading_priority_keeps_the_heading_when_the_bow_group_saturates() {
    // 35 kt wind in the storm's sea and current with one bow thruster failed:
    // the bow group saturates from time to time.
    let case = "\"plant.env.wind_speed\" = \"35 kt\"\n\"plant.avail.bow_1\" = false\n\"controller.avail.bow_1\" = false";
    let rec = [
        "controller.err.heading",
        "controller.sat.bow",
        "controller.hp.active",
        "plant.ship.radial_error",
    ];
    let with = closed(
        1800.0,
        &format!("{case}\n\"controller.hp.on\" = true"),
        "",
        &rec,
    );
    let without = closed(
        1800.0,
        &format!("{case}\n\"controller.hp.on\" = false"),
        "",
        &rec,
    );
    // After the start-up from rest (the first 600 s, the same in both
    // runs: the bow group does not saturate before the loop has settled).
    let settled = |s: &Series, c: &str| -> Vec<f64> {
        s.time
            .iter()
            .zip(s.col(c))
            .filter(|(t, _)| **t >= 600.0)
            .map(|(_, x)| *x)
            .collect()
    };
    let worst = |s: &Series| {
        settled(s, "controller.err.heading")
            .iter()
            .fold(0.0f64, |m, x| m.max(x.abs()))
            .to_degrees()
    };
    let sat = |s: &Series| {
        let v = settled(s, "controller.sat.bow");
        v.iter().filter(|x| **x != 0.0).count() as f64 / v.len() as f64
    };
    println!("after 600 s: largest heading error with priority {:.1} deg (bow saturated {:.0} % of the time), without {:.1} deg ({:.0} %)", worst(&with), 100.0 * sat(&with), worst(&without), 100.0 * sat(&without));
    assert!(sat(&with) > 0.01, "the case must saturate the bow group");
    assert!(with.col("controller.hp.active").iter().any(|x| *x != 0.0));
    assert!(worst(&with) < worst(&without));
}

#[test]
fn sampling_at_period_t_whatever_the_communication_step() {
    use fmi2_import::Fmu;
    let f = Fmu::load(dp_tests::fmu("dp_controller")).unwrap();
    let vr = |n: &str| f.md.variable(n).unwrap().vr;
    // A step that divides T: samples exactly every 0.5 s, outputs held between.
    let run = |h: f64, n: usize| {
        let mut i = f.instantiate("c", true).unwrap();
        i.setup_experiment(0.0, None).unwrap();
        i.enter_initialization_mode().unwrap();
        i.exit_initialization_mode().unwrap();
        let _ = i.take_log();
        let mut samples = Vec::new();
        for k in 0..n {
            let t = k as f64 * h;
            i.do_step(t, h).unwrap();
            let mut s = [0];
            i.get_integer(&[vr("ctrl.samples")], &mut s).unwrap();
            samples.push((t, s[0]));
        }
        (samples, i.take_log())
    };
    let (s, log) = run(0.1, 30);
    // Sampled at t = 0, 0.5, 1.0, ...: after the step from t the count is floor(t/0.5)+1.
    for (t, n) in &s {
        assert_eq!(*n as f64, (t / 0.5 + 1e-9).floor() + 1.0, "t = {t}");
    }
    assert!(!log.iter().any(|r| r.message.contains("timing is degraded")));
    // A step of 0.3 s does not divide T: the sample happens at the first
    // communication point at or after each instant (0, 0.6, 1.2, 1.5, 2.1, 2.7, 3.0, ...),
    // and the degraded timing is logged once.
    let (s, log) = run(0.3, 12);
    let counts: Vec<i32> = s.iter().map(|x| x.1).collect();
    assert_eq!(counts, vec![1, 1, 2, 2, 3, 4, 4, 5, 5, 6, 7, 7]);
    let warnings: Vec<_> = log
        .iter()
        .filter(|r| r.message.contains("timing is degraded"))
        .collect();
    assert_eq!(warnings.len(), 1, "{log:?}");
    assert_eq!(warnings[0].category, "logStatusWarning");
}

#[test]
fn transponder_offset_and_heading_are_handled_in_ship_axes() {
    // The transponder 20 m north and 10 m west of the well-head, the ship
    // starting 5 m north of it at 30° heading, asked to hold 30° over the
    // well-head (no environment: the storm's weather 60° off the bow is
    // beyond the thrusters): the acoustic position (ship axes, relative to
    // the transponder) must be turned correctly.
    let v = format!(
        "{CALM}\n\"plant.env.wind_speed\" = 0.0\n\"plant.env.current_speed\" = 0.0\n\"plant.init.north\" = 5.0\n\"plant.transponder.north\" = 20.0\n\"plant.transponder.east\" = -10.0\n\"controller.transponder.north\" = 20.0\n\"controller.transponder.east\" = -10.0\n\"plant.init.heading\" = \"30 deg\"\n\"controller.ref.heading\" = \"30 deg\""
    );
    let s = closed(
        7200.0,
        &v,
        "",
        &["plant.ship.north", "plant.ship.east", "plant.ship.heading"],
    );
    // Means over the last 1800 s (the dead-zone limit cycle, see above).
    let mean = |c: &str| {
        let x = s.col(c);
        let k = x.len() - 3600;
        x[k..].iter().sum::<f64>() / (x.len() - k) as f64
    };
    let (n, e, h) = (
        mean("plant.ship.north"),
        mean("plant.ship.east"),
        mean("plant.ship.heading").to_degrees(),
    );
    println!(
        "held at north {n:.3} m, east {e:.3} m, heading {h:.3} deg (means of the last 1800 s)"
    );
    assert!(n.abs() < 0.1 && e.abs() < 0.1 && (h - 30.0).abs() < 0.1);
}
