//! dp_plant through its C ABI (the packaged FMU driven by the master's
//! library): force balance, waves, drift, wind, servos, sensors,
//! determinism. Expectations are computed here from the data set and the
//! spectra, independently of the plant's code.

use dp_tests::{mean, run_toml, std, vessel};
use std::f64::consts::PI;

/// `"name" = value` lines and variable names of the instance `p`, for the
/// scenario-wide [values] (applied after the calm defaults) and [record].
fn for_instance_p(values: &str, record: &[&str]) -> (String, Vec<String>) {
    let values = values
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| format!("\"p.{}\n", l.trim().trim_start_matches('"')))
        .collect();
    (
        values,
        record.iter().map(|v| format!("\"p.{v}\"")).collect(),
    )
}

/// A plant-only scenario: calm unless `values` says otherwise.
fn plant(stop: f64, base: f64, values: &str, record: &[&str], interval: f64) -> dp_tests::Series {
    let (values, vars) = for_instance_p(values, record);
    run_toml(&format!(
        r#"stop = {stop}
base_step = {base}
[[instance]]
name = "p"
fmu = "{{plant}}"
[instance.values]
"env.hs" = 0.0
"env.wind_speed" = 0.0
"env.current_speed" = 0.0
"env.wind_gusts" = false
"sensor.acoustic_noise" = 0.0
"sensor.gyro_noise" = 0.0
"sensor.wind_speed_noise" = 0.0
"sensor.wind_dir_noise" = 0.0
[values]
{values}
[record]
interval = {interval}
variables = [{}]
"#,
        vars.join(", ")
    ))
}

/// The plant held on station and heading by dp_controller (so that the
/// relative wave direction stays put), both at 0.5 s.
fn held(stop: f64, values: &str, record: &[&str]) -> dp_tests::Series {
    let (values, vars) = for_instance_p(values, record);
    run_toml(&format!(
        r#"stop = {stop}
base_step = 0.5
connect_by_name = true
[[instance]]
name = "p"
fmu = "{{plant}}"
[instance.values]
"env.wind_speed" = 0.0
"env.current_speed" = 0.0
"env.wind_gusts" = false
[[instance]]
name = "c"
fmu = "{{controller}}"
[values]
{values}
[record]
interval = 0.5
variables = [{}]
"#,
        vars.join(", ")
    ))
}

#[test]
fn constant_force_balance_and_decay() {
    let v = vessel();
    let (m, a) = (v.ship.mass, &v.added_mass);
    // Equal full thrust on all five tunnels from t = 0 (init.pd), everything else calm.
    let vals = "\"init.pd_bow_1\" = 1.0\n\"init.pd_bow_2\" = 1.0\n\"init.pd_bow_3\" = 1.0\n\"init.pd_stern_1\" = 1.0\n\"init.pd_stern_2\" = 1.0\n\"cmd.pd_bow_1\" = 1.0\n\"cmd.pd_bow_2\" = 1.0\n\"cmd.pd_bow_3\" = 1.0\n\"cmd.pd_stern_1\" = 1.0\n\"cmd.pd_stern_2\" = 1.0";
    let s = plant(
        0.1,
        0.01,
        vals,
        &["ship.v", "load.thrust_y", "load.thrust_n"],
        0.01,
    );
    let f: f64 = v.propulsor[2..].iter().map(|p| p.max_thrust).sum();
    assert!(
        (s.col("p.load.thrust_y")[0] - f).abs() < 1e-6 * f,
        "full thrust of five tunnels = {f}"
    );
    let accel = s.col("p.ship.v")[1] / 0.01;
    // F / (m + added mass), corrected for the sway–yaw added-mass coupling
    // (the tunnels' moment N and the off-diagonal terms a26, a62).
    let n: f64 = v.propulsor[2..].iter().map(|p| p.x * p.max_thrust).sum();
    let (m22, m23, m32, m33) = (m + a.a22, a.a26, a.a62, v.ship.iz + a.a66);
    let det = m22 * m33 - m23 * m32;
    let expected = (m33 * f - m23 * n) / det;
    println!(
        "sway acceleration {accel:.6} m/s2; F/(m+A22) = {:.6}; with the yaw coupling {expected:.6}",
        f / m22
    );
    // 1 %: in the first 0.01 s the speed (2.5e-4 m/s) makes damping forces ~1e-4 of F.
    assert!(
        (accel - expected).abs() < 0.01 * expected,
        "{accel} vs {expected}"
    );
    assert!(
        (accel - f / m22).abs() < 0.03 * f / m22,
        "the coupling is a few per cent at most"
    );
    // Decay without thrust from 0.05 m/s sway: v(t) = v0 exp(−t/τ), τ = M22 / D22.
    let s = plant(120.0, 0.5, "\"init.v\" = 0.05", &["ship.v"], 0.5);
    let vs = s.col("p.ship.v");
    // Fit ln v over the first 60 s.
    let pts: Vec<(f64, f64)> = s
        .time
        .iter()
        .zip(vs)
        .filter(|(t, _)| **t <= 60.0)
        .map(|(t, v)| (*t, v.ln()))
        .collect();
    let (mt, ml) = (
        pts.iter().map(|p| p.0).sum::<f64>() / pts.len() as f64,
        pts.iter().map(|p| p.1).sum::<f64>() / pts.len() as f64,
    );
    let slope = pts.iter().map(|p| (p.0 - mt) * (p.1 - ml)).sum::<f64>()
        / pts.iter().map(|p| (p.0 - mt).powi(2)).sum::<f64>();
    let tau = -1.0 / slope;
    let tau_d = m22 / v.damping.linear[1][1];
    println!("sway decay time constant {tau:.1} s; M22/D22 = {tau_d:.1} s");
    // 10 %: the linear damping fades by 1/(1+(v/0.3)^2) (≤ 2.8 % here), the
    // sway–yaw coupling of D and M and the quadratic cross-flow drag add a few per cent.
    assert!((tau - tau_d).abs() < 0.10 * tau_d, "{tau} vs {tau_d}");
}

fn ittc(hs: f64, t: f64, tz: bool, w: f64) -> f64 {
    let (a, b) = if tz {
        (123.0 * hs * hs / t.powi(4), 495.0 / t.powi(4))
    } else {
        (173.0 * hs * hs / t.powi(4), 691.0 / t.powi(4))
    };
    a / w.powi(5) * (-b / w.powi(4)).exp()
}

#[test]
fn waves_have_the_asked_height_period_and_motions() {
    // Three hours, zero-crossing period definition: Hs and Tz from the record itself.
    let s = plant(10800.0, 0.5, "\"env.hs\" = 4.9\n\"env.t_mean\" = 12.0\n\"env.period_def\" = 2\n\"env.wave_dir\" = \"180 deg\"\n\"seed\" = 11", &["wave.elevation", "ship.surge_wf", "ship.sway_wf"], 0.5);
    let z = s.col("p.wave.elevation");
    let hs = 4.0 * std(z);
    let ups = z.windows(2).filter(|w| w[0] < 0.0 && w[1] >= 0.0).count();
    let tz = 10800.0 / ups as f64;
    println!("Hs {hs:.3} m (4.9), Tz {tz:.2} s (12)");
    // 3 %: a 3-hour record of a sum of 200 harmonics with fixed amplitudes has a
    // variance within ~1 % of the spectrum's; Tz also loses the tail above 3 rad/s (~1 %).
    assert!((hs - 4.9).abs() < 0.03 * 4.9);
    assert!((tz - 12.0).abs() < 0.03 * 12.0);
    // Mean period T1 from the record's periodogram, period definition T1.
    let s1 = held(
        10800.0,
        "\"env.hs\" = 4.9\n\"env.t_mean\" = 12.0\n\"env.wave_dir\" = \"180 deg\"\n\"seed\" = 12",
        &["wave.elevation", "ship.surge_wf"],
    );
    let z = s1.col("p.wave.elevation");
    let n = z.len();
    let dw = 2.0 * PI / (n as f64 * 0.5);
    let (mut m0, mut m1) = (0.0, 0.0);
    let mut k = 1;
    while k as f64 * dw < 4.0 {
        let w = k as f64 * dw;
        let (mut re, mut im) = (0.0, 0.0);
        for (j, x) in z.iter().enumerate() {
            let (sn, cs) = (w * 0.5 * j as f64).sin_cos();
            re += x * cs;
            im += x * sn;
        }
        let p = re * re + im * im;
        m0 += p;
        m1 += p * w;
        k += 1;
    }
    let t1 = 2.0 * PI * m0 / m1;
    let hs1 = 4.0 * std(z);
    println!("Hs {hs1:.3} m, T1 {t1:.2} s (12)");
    assert!((hs1 - 4.9).abs() < 0.03 * 4.9);
    assert!((t1 - 12.0).abs() < 0.03 * 12.0);
    // Wave-frequency motions against the spectral integral of the RAOs (head seas: surge; beam: sway).
    let v = vessel();
    let r = &v.motion_rao;
    let col = |tab: &Vec<Vec<f64>>, mu: f64| -> Vec<f64> {
        let j = r.mu_deg.iter().position(|m| *m == mu).unwrap();
        tab.iter().map(|row| row[j]).collect()
    };
    // The RAOs are deep-water values; in the plant's default 100 m of water
    // the surface orbit's horizontal axis is coth(kh) times the deep-water
    // one (k from ω² = g k tanh kh, solved here by bisection).
    let coth_kh = |w: f64| {
        let (g, h) = (9.81f64, 100.0f64);
        let (mut lo, mut hi) = (1e-6f64, 10.0f64);
        for _ in 0..200 {
            let k = 0.5 * (lo + hi);
            if g * k * (k * h).tanh() > w * w {
                hi = k;
            } else {
                lo = k;
            }
        }
        1.0 / (0.5 * (lo + hi) * h).tanh()
    };
    let sigma = |amp: Vec<f64>, tz: bool, seed_run: &[f64]| {
        let mut var = 0.0;
        let (lo, hi, nn) = (0.15, 3.0, 20000);
        for i in 0..nn {
            let w = lo + (hi - lo) * (i as f64 + 0.5) / nn as f64;
            let h = dp_plant::data::interp(&r.omega, &amp, w) * coth_kh(w);
            var += h * h * ittc(4.9, 12.0, tz, w) * (hi - lo) / nn as f64;
        }
        (var.sqrt(), std(seed_run))
    };
    let (want, got) = sigma(col(&r.surge_amp, 180.0), false, s1.col("p.ship.surge_wf"));
    println!("surge WF sigma {got:.3} m, spectral {want:.3} m (head seas)");
    assert!((got - want).abs() < 0.05 * want);
    let sb = held(
        10800.0,
        "\"env.hs\" = 4.9\n\"env.t_mean\" = 12.0\n\"env.wave_dir\" = \"90 deg\"\n\"seed\" = 13",
        &["ship.sway_wf", "ship.yaw_wf"],
    );
    let (want, got) = sigma(col(&r.sway_amp, 90.0), false, sb.col("p.ship.sway_wf"));
    println!("sway WF sigma {got:.3} m, spectral {want:.3} m (beam seas)");
    assert!((got - want).abs() < 0.05 * want);
    let sq = held(
        10800.0,
        "\"env.hs\" = 4.9\n\"env.t_mean\" = 12.0\n\"env.wave_dir\" = \"135 deg\"\n\"seed\" = 14",
        &["ship.yaw_wf"],
    );
    let (want, got) = sigma(col(&r.yaw_amp, 135.0), false, sq.col("p.ship.yaw_wf"));
    println!(
        "yaw WF sigma {:.3} deg, spectral {:.3} deg (bow-quartering)",
        got.to_degrees(),
        want.to_degrees()
    );
    assert!((got - want).abs() < 0.05 * want);
}

#[test]
fn first_order_sway_force_in_beam_waves_is_of_the_papers_order() {
    // (m + A22) ω² |H_sway(ω, 90°)| for 1 m amplitude, from the data set.
    let v = vessel();
    let r = &v.motion_rao;
    let j = r.mu_deg.iter().position(|m| *m == 90.0).unwrap();
    let amp: Vec<f64> = r.sway_amp.iter().map(|row| row[j]).collect();
    for period in [10.0, 11.0, 12.0] {
        let w = 2.0 * PI / period;
        let h = dp_plant::data::interp(&r.omega, &amp, w);
        let f_t = (v.ship.mass + v.added_mass.a22) * w * w * h / 9806.65;
        println!(
            "T = {period} s: first-order sway force amplitude {f_t:.0} t (paper: about 1400 t)"
        );
        assert!((700.0..=2800.0).contains(&f_t), "{f_t} t at {period} s");
    }
}

#[test]
fn slowly_varying_drift_in_a_narrow_band_sea() {
    // Beam seas in a narrow band 0.55..0.65 rad/s, 40 components, 20 hours.
    let vals = "\"env.hs\" = 4.9\n\"env.t_mean\" = 12.0\n\"env.wave_dir\" = \"90 deg\"\n\"env.wave_omega_min\" = 0.55\n\"env.wave_omega_max\" = 0.65\n\"env.wave_components\" = 40\n\"sim.dt\" = 0.5\n\"seed\" = 5";
    let s = held(72000.0, vals, &["load.drift_y"]);
    let f = s.col("p.load.drift_y");
    // Spectral mean drift 2 ∫ S(ω) D(ω, 90°) dω over the band, from the data.
    let v = vessel();
    let d = &v.drift;
    let j = d.mu_deg.iter().position(|m| *m == 90.0).unwrap();
    let dcol: Vec<f64> = d.sway.iter().map(|row| row[j]).collect();
    let mut mean_spec = 0.0;
    let nn = 2000;
    for i in 0..nn {
        let w = 0.55 + 0.1 * (i as f64 + 0.5) / nn as f64;
        mean_spec +=
            2.0 * ittc(4.9, 12.0, false, w) * dp_plant::data::interp(&d.omega, &dcol, w) * 0.1
                / nn as f64;
    }
    let m = mean(f);
    let sd = std(f);
    let mut sorted = f.to_vec();
    sorted.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let p95 = sorted[(0.95 * sorted.len() as f64) as usize];
    println!(
        "drift: mean {:.1} kN (spectral {:.1}), std/mean {:.3}, P95/mean {:.2} (paper: 1 and 3)",
        m / 1e3,
        mean_spec / 1e3,
        sd / m,
        p95 / m
    );
    // The envelope's correlation time is ~2π/Δω ≈ 60 s: 20 h give ~1200
    // independent samples, a sampling error of ~3 % on the mean and the
    // standard deviation; the tolerances are the issue's (5 %, 15 %) and
    // ±15 % on the 95 % value (3 = ln 20 for an exponential distribution).
    assert!(
        (m - mean_spec).abs() < 0.05 * mean_spec,
        "{m} vs {mean_spec}"
    );
    assert!((sd - m).abs() < 0.15 * m);
    assert!((p95 / m - 3.0).abs() < 0.45);
}

#[test]
fn wind_gusts_follow_the_spectrum() {
    use dp_plant::weather::GustSpectrum;
    let u0 = 45.0 * 0.514_444_444_444_444_5;
    for (name, spec) in GustSpectrum::NAMES {
        let vals = format!("\"env.wind_speed\" = \"45 kt\"\n\"env.wind_gusts\" = true\n\"env.gust_spectrum\" = \"{name}\"\n\"env.wave_components\" = 10\n\"seed\" = 21");
        let s = plant(36000.0, 0.5, &vals, &["wind.speed"], 0.5);
        let w = s.col("p.wind.speed");
        let sigma = spec.band_variance(u0, 10.0).sqrt();
        // Share of the variance at periods above 5 minutes: NPD's long-period
        // energy, which Davenport and Harris lack.
        let (lo, _) = dp_plant::weather::GUST_BAND;
        let slow = {
            let (a, b, n) = (lo, 2.0 * std::f64::consts::PI / 300.0, 4000);
            (0..n)
                .map(|i| {
                    let x = a * (b / a).powf((i as f64 + 0.5) / n as f64);
                    let dx = a * (b / a).powf((i + 1) as f64 / n as f64)
                        - a * (b / a).powf(i as f64 / n as f64);
                    spec.density(x, u0, 10.0) * dx
                })
                .sum::<f64>()
                / (sigma * sigma)
        };
        println!(
            "{name}: wind mean {:.2} m/s ({u0:.2}), std {:.2} m/s (spectrum over the band {sigma:.2}), {:.0} % of the variance above 300 s",
            mean(w),
            std(w),
            100.0 * slow
        );
        // 5 %: over 10 h the slowest harmonics (~80 min) average out to
        // ~1 %, and |V| adds σ_v²/2U (< 1 %) to the mean.
        assert!((mean(w) - u0).abs() < 0.05 * u0, "{name}");
        assert!((std(w) - sigma).abs() < 0.05 * sigma, "{name}");
        // docs/modelling-data.md section 3: σ_u ≈ 3.2 m/s (NPD), ≈ 3.0 m/s (Davenport, Harris).
        let expect = if spec == GustSpectrum::Npd { 3.2 } else { 3.0 };
        assert!((sigma - expect).abs() < 0.25, "{name}: σ {sigma}");
        // NPD 18 % (the issue's figure), Harris about half of it, Davenport
        // almost none: bounds halfway between them.
        let (lo_s, hi_s) = match spec {
            GustSpectrum::Npd => (0.14, 0.22),
            GustSpectrum::Harris => (0.05, 0.13),
            GustSpectrum::Davenport => (0.0, 0.04),
        };
        assert!((lo_s..=hi_s).contains(&slow), "{name}: {slow}");
        // Largest 3-s gust in each of the ten hours: between 52 and 70 kt
        // (paper: gusts to 65 kt).
        for h in 0..10 {
            let seg = &w[h * 7200..(h + 1) * 7200];
            let g = seg
                .windows(6)
                .map(|x| x.iter().sum::<f64>() / 6.0)
                .fold(0.0, f64::max)
                / 0.514_444_444_444_444_5;
            assert!((52.0..=70.0).contains(&g), "{name} hour {h}: {g} kt");
        }
    }
    // An unknown spectrum is refused at initialization, with the names.
    let e = dp_plant::weather::GustSpectrum::parse("karman").unwrap_err();
    assert!(e.contains("npd, davenport or harris"), "{e}");
}

#[test]
fn pitch_servos_thrust_and_interactions() {
    // Main propeller: a step 0 → 0.8 follows the rate limit, then settles.
    let v = vessel();
    let rate = v.propulsor[0].rate_limit;
    let s = plant(
        60.0,
        0.1,
        "\"cmd.pd_prop_1\" = 0.8\n\"cmd.pd_bow_1\" = 0.03\n\"cmd.pd_bow_2\" = 0.5",
        &["pitch.prop_1", "pitch.bow_1", "pitch.bow_2"],
        0.1,
    );
    let p = s.col("p.pitch.prop_1");
    let slope = (p[50] - p[30]) / 2.0;
    println!("prop pitch rate {slope:.4}/s (limit {rate:.4}/s)");
    assert!(
        (slope - rate).abs() < 1e-9,
        "during the ramp the rate is the limit"
    );
    assert!(
        (p.last().unwrap() - 0.8).abs() < 1e-3,
        "settles at the command"
    );
    let over = p.iter().cloned().fold(0.0, f64::max) - 0.8;
    assert!(
        over < 0.02 * 0.8,
        "overshoot {over} of a damped second-order servo"
    );
    // Tunnel: a command inside the dead zone (0.04) does not move the blades; one outside
    // does, and the on-off servo stops within the dead zone of it.
    assert!(s.col("p.pitch.bow_1").iter().all(|x| *x == 0.0));
    let b = *s.col("p.pitch.bow_2").last().unwrap();
    assert!(
        (b - 0.5).abs() <= v.propulsor[3].dead_zone && b != 0.5,
        "{b}"
    );
    // Rated thrust at full pitch in still water; less in current as the data say.
    let full = "\"init.pd_bow_1\" = 1.0\n\"cmd.pd_bow_1\" = 1.0\n\"init.pd_prop_1\" = 1.0\n\"cmd.pd_prop_1\" = 1.0";
    let s = plant(0.1, 0.1, full, &["thrust.bow_1", "thrust.prop_1"], 0.1);
    assert_eq!(s.col("p.thrust.bow_1")[0], v.propulsor[2].max_thrust);
    assert_eq!(s.col("p.thrust.prop_1")[0], v.propulsor[0].max_thrust);
    let pr = &v.propulsion;
    let s = plant(
        0.1,
        0.1,
        &format!("{full}\n\"env.current_speed\" = \"2 kt\"\n\"env.current_dir\" = \"180 deg\""),
        &["thrust.bow_1", "thrust.prop_1"],
        0.1,
    );
    let uref = pr.current_ref_speed;
    let ur = 2.0 * 0.514_444_444_444_444_5;
    let want_bow =
        v.propulsor[2].max_thrust * (1.0 - pr.tunnel_crossflow_loss * (ur / uref).min(1.0));
    let want_prop = v.propulsor[0].max_thrust * (1.0 - pr.prop_axial_loss * ur / uref);
    println!(
        "in 2 kt head current: bow tunnel {:.1} kN (rated {:.1}), propeller {:.1} kN",
        s.col("p.thrust.bow_1")[0] / 1e3,
        v.propulsor[2].max_thrust / 1e3,
        s.col("p.thrust.prop_1")[0] / 1e3
    );
    assert!((s.col("p.thrust.bow_1")[0] - want_bow).abs() < 1e-6 * want_bow);
    assert!((s.col("p.thrust.prop_1")[0] - want_prop).abs() < 1e-6 * want_prop);
    // Propellers in a 2 kt beam current: a lateral force of 20–55 % of their thrust.
    for (pd, expect) in [
        (1.0, pr.prop_lateral_high_pitch),
        (
            0.5,
            0.5 * (pr.prop_lateral_low_pitch + pr.prop_lateral_high_pitch),
        ),
    ] {
        let s = plant(0.1, 0.1, &format!("\"init.pd_prop_1\" = {pd}\n\"cmd.pd_prop_1\" = {pd}\n\"init.pd_prop_2\" = {pd}\n\"cmd.pd_prop_2\" = {pd}\n\"env.current_speed\" = 1.0289\n\"env.current_dir\" = \"90 deg\""), &["load.thrust_x", "load.thrust_y"], 0.1);
        let ratio = s.col("p.load.thrust_y")[0].abs() / s.col("p.load.thrust_x")[0];
        println!("P/D {pd}: propeller lateral/longitudinal force in 2 kt beam current {ratio:.3}");
        assert!((0.2 - 1e-9..=0.55 + 1e-9).contains(&ratio));
        assert!((ratio - expect).abs() < 1e-3, "{ratio} vs {expect}");
    }
    // Stern tunnels lose up to 30 % with the propellers at full thrust.
    let st = "\"init.pd_stern_1\" = 1.0\n\"cmd.pd_stern_1\" = 1.0";
    let a = plant(0.1, 0.1, st, &["thrust.stern_1"], 0.1).col("p.thrust.stern_1")[0];
    let b = plant(0.1, 0.1, &format!("{st}\n\"init.pd_prop_1\" = 1.0\n\"cmd.pd_prop_1\" = 1.0\n\"init.pd_prop_2\" = 1.0\n\"cmd.pd_prop_2\" = 1.0"), &["thrust.stern_1"], 0.1).col("p.thrust.stern_1")[0];
    println!(
        "stern tunnel {:.1} kN alone, {:.1} kN with the propellers at full thrust",
        a / 1e3,
        b / 1e3
    );
    assert!((b / a - (1.0 - pr.stern_prop_interaction)).abs() < 1e-9);
    // A failed unit gives nothing.
    let f = plant(
        0.1,
        0.1,
        &format!("{full}\n\"avail.bow_1\" = false"),
        &["thrust.bow_1", "power.bow_1"],
        0.1,
    );
    assert_eq!(f.col("p.thrust.bow_1")[0], 0.0);
    assert_eq!(f.col("p.power.bow_1")[0], 0.0);
}

#[test]
fn sensors_update_at_two_hertz_with_the_set_noise() {
    let vals = "\"sensor.acoustic_noise\" = 0.3\n\"sensor.gyro_noise\" = \"0.05 deg\"\n\"init.v\" = 0.2\n\"seed\" = 4";
    let s = plant(
        3600.0,
        0.1,
        vals,
        &[
            "sensor.pos_x",
            "sensor.pos_y",
            "ship.north",
            "ship.east",
            "ship.heading",
            "sensor.heading",
        ],
        0.1,
    );
    let x = s.col("p.sensor.pos_x");
    // Changes only at multiples of 0.5 s, and at every one of them (noise on).
    for k in 1..x.len() {
        let on_fix = (k % 5) == 0;
        assert_eq!(x[k] != x[k - 1], on_fix, "t = {}", s.time[k]);
    }
    // Noise: measured minus true (ship axes; heading 0, transponder at the well-head).
    // True position in ship axes (the transponder is at the well-head).
    let (n, e, h) = (
        s.col("p.ship.north"),
        s.col("p.ship.east"),
        s.col("p.ship.heading"),
    );
    let ex: Vec<f64> = (0..x.len())
        .step_by(5)
        .map(|k| x[k] - (h[k].cos() * n[k] + h[k].sin() * e[k]))
        .collect();
    let ey: Vec<f64> = (0..x.len())
        .step_by(5)
        .map(|k| s.col("p.sensor.pos_y")[k] - (-h[k].sin() * n[k] + h[k].cos() * e[k]))
        .collect();
    let eh: Vec<f64> = (0..x.len())
        .map(|k| s.col("p.sensor.heading")[k] - s.col("p.ship.heading")[k])
        .collect();
    println!(
        "acoustic noise std {:.4} / {:.4} m (0.3), gyro {:.4} deg (0.05)",
        std(&ex),
        std(&ey),
        std(&eh).to_degrees()
    );
    // 7200 fixes: the standard deviation is estimated to within ~1 %; 5 % allowed.
    assert!((std(&ex) - 0.3).abs() < 0.05 * 0.3 && (std(&ey) - 0.3).abs() < 0.05 * 0.3);
    assert!(mean(&ex).abs() < 4.0 * 0.3 / (ex.len() as f64).sqrt());
    assert!((std(&eh).to_degrees() - 0.05).abs() < 0.05 * 0.05);
}

/// Issue 22 item 4: the acoustic fix's error grows with the slant range, so
/// with `sensor.acoustic_noise` = 0.3 m stated at 100 m of water the noise is
/// 0.15 m at 50 m and 0.9 m at 300 m; `sensor.acoustic_noise_depth` = 0 keeps
/// it constant. The ship is held still (calm, no initial speed) so measured
/// minus true is the noise alone.
#[test]
fn acoustic_noise_grows_with_water_depth() {
    let measure = |depth: f64, at: f64| {
        let vals = format!(
            "\"sensor.acoustic_noise\" = 0.3\n\"sensor.acoustic_noise_depth\" = {at}\n\"site.water_depth\" = {depth}\n\"seed\" = 7"
        );
        let s = plant(
            1000.0,
            0.5,
            &vals,
            &[
                "sensor.pos_x",
                "sensor.pos_y",
                "ship.north",
                "ship.east",
                "ship.heading",
            ],
            0.5,
        );
        let (x, y) = (s.col("p.sensor.pos_x"), s.col("p.sensor.pos_y"));
        let (n, e, h) = (
            s.col("p.ship.north"),
            s.col("p.ship.east"),
            s.col("p.ship.heading"),
        );
        let mut err: Vec<f64> = (1..x.len())
            .map(|k| x[k] - (h[k].cos() * n[k] + h[k].sin() * e[k]))
            .collect();
        err.extend((1..y.len()).map(|k| y[k] - (-h[k].sin() * n[k] + h[k].cos() * e[k])));
        std(&err)
    };
    // 4000 samples (2000 fixes, two axes): the standard deviation is estimated
    // to within ~1.1 % (1/sqrt(2N)); 5 % allowed.
    for (depth, at, want) in [
        (50.0, 100.0, 0.15),
        (100.0, 100.0, 0.3),
        (300.0, 100.0, 0.9),
        (300.0, 0.0, 0.3),
    ] {
        let got = measure(depth, at);
        println!("depth {depth} m (noise stated at {at} m): std {got:.4} m, expected {want}");
        assert!(
            (got - want).abs() < 0.05 * want,
            "depth {depth} m: acoustic noise std {got:.4} m, expected {want} m"
        );
    }
}

#[test]
fn runs_are_deterministic_across_step_patterns_and_seeds_matter() {
    let storm = "\"env.hs\" = 4.9\n\"env.wind_speed\" = \"45 kt\"\n\"env.current_speed\" = \"2 kt\"\n\"env.wind_gusts\" = true\n\"sensor.acoustic_noise\" = 0.3\n\"cmd.pd_bow_1\" = 0.4\n\"cmd.pd_prop_1\" = 0.6";
    let names = [
        "ship.north",
        "ship.east",
        "ship.heading",
        "sensor.pos_x",
        "sensor.heading",
        "load.drift_y",
        "wind.speed",
        "pitch.bow_1",
        "power.total",
    ];
    let a = plant(300.0, 0.1, storm, &names, 0.5);
    let b = plant(300.0, 0.1, storm, &names, 0.5);
    let c = plant(300.0, 0.5, storm, &names, 0.5);
    for n in names {
        let col = format!("p.{n}");
        let bits =
            |s: &dp_tests::Series| s.col(&col).iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&a), bits(&b), "{n}: run to run");
        assert_eq!(
            bits(&a),
            bits(&c),
            "{n}: 0.1 s against 0.5 s communication steps"
        );
    }
    let d = plant(300.0, 0.5, &format!("{storm}\n\"seed\" = 2"), &names, 0.5);
    assert_ne!(
        a.col("p.ship.north"),
        d.col("p.ship.north"),
        "another seed, another sea"
    );
    // A communication step off the internal grid still lands on the right times.
    let e = plant(7.0, 0.07, storm, &["ship.north"], 0.07);
    assert_eq!(e.time.len(), 101);
    let f = plant(7.0, 0.01, storm, &["ship.north"], 0.07);
    // 0.07 s steps end between grid points (shorter last sub-steps): close to, not equal to, 0.1-grid runs.
    let (x, y) = (e.col("p.ship.north"), f.col("p.ship.north"));
    let worst = x
        .iter()
        .zip(y)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    println!("off-grid steps: largest difference {worst:.3e} m");
    // Both are RK4 solutions with steps of at most 0.1 s of a system forced up
    // to 1 Hz (the gust band): they differ by the integration error (~1e-6 m
    // here). Dropped or doubled partial steps would differ by v·Δt ~ mm–cm.
    assert!(worst < 1e-4, "off-grid steps are integrated consistently");
}

/// Issue 9, fidelity defect 3: the on-off tunnel servo settles inside its
/// dead zone for a constant command (no limit cycle), and no pitch passes
/// its mechanical limit.
#[test]
fn on_off_servos_settle_and_pitch_stays_within_its_limits() {
    let v = vessel();
    let dz = v.propulsor[3].dead_zone;
    for cmd in [0.5, -0.3, 0.97] {
        let vals = format!("\"cmd.pd_bow_2\" = {cmd}\n\"cmd.pd_stern_1\" = {cmd}");
        let s = plant(
            120.0,
            0.1,
            &vals,
            &["pitch.bow_2", "pitch.stern_1", "thrust.bow_2"],
            0.1,
        );
        for name in ["p.pitch.bow_2", "p.pitch.stern_1"] {
            let x = s.col(name);
            let tail = &x[x.len() - 300..]; // the last 30 s
            let (lo, hi) = tail
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| {
                    (a.min(*y), b.max(*y))
                });
            println!("{name}, command {cmd}: last 30 s between {lo:.4} and {hi:.4}");
            // Settled: constant to rounding, within the dead zone of the command.
            assert!(
                hi - lo < 1e-9,
                "{name} hunts for command {cmd}: {lo} .. {hi}"
            );
            assert!(
                (tail[0] - cmd).abs() <= dz,
                "{name}: settled at {} for {cmd}",
                tail[0]
            );
        }
        let t = s.col("p.thrust.bow_2");
        let tail = &t[t.len() - 300..];
        let spread = tail.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
            - tail.iter().cloned().fold(f64::INFINITY, f64::min);
        // The hunting servo swung the thrust by ±10 %; what is left is the
        // crossflow loss as the free ship starts to move (about 0.1 %).
        assert!(
            spread < 1e-2 * v.propulsor[3].max_thrust,
            "thrust steady: spread {spread} N"
        );
    }
    // Full commands: every pitch stays within ±pd_max (the blades' stop).
    let vals = "\"cmd.pd_bow_1\" = 1.0\n\"cmd.pd_stern_2\" = -1.0\n\"cmd.pd_prop_1\" = 1.0\n\"cmd.pd_prop_2\" = -1.0";
    let names = [
        "pitch.bow_1",
        "pitch.stern_2",
        "pitch.prop_1",
        "pitch.prop_2",
    ];
    let s = plant(60.0, 0.1, vals, &names, 0.1);
    for n in names {
        let worst = s
            .col(&format!("p.{n}"))
            .iter()
            .map(|x| x.abs())
            .fold(0.0, f64::max);
        println!("{n}: largest |P/D| {worst:.6}");
        assert!(worst <= 1.0, "{n} passes its limit: {worst}");
    }
}

/// Issue 9, fidelity defect 5: the recorded loads balance. Held on station
/// in a steady current at 30° off the bow (calm sea, no wind), the mean
/// of thrust + current (+ wind + drift) is zero in x, y and yaw: the
/// current moment includes the ideal-fluid (Munk) moment the equations of
/// motion apply through the added-mass Coriolis terms.
#[test]
fn recorded_loads_balance_on_station() {
    let vals = "\"env.hs\" = 0.0\n\"env.current_speed\" = \"2 kt\"\n\"env.current_dir\" = \"210 deg\"\n\"sensor.acoustic_noise\" = 0.0\n\"sensor.gyro_noise\" = 0.0";
    let names = [
        "load.thrust_x",
        "load.thrust_y",
        "load.thrust_n",
        "load.current_x",
        "load.current_y",
        "load.current_n",
        "load.wind_x",
        "load.wind_y",
        "load.wind_n",
        "load.drift_x",
        "load.drift_y",
        "load.drift_n",
    ];
    let s = held(2400.0, vals, &names);
    let tail = |n: &str| {
        let c = s.col(&format!("p.{n}"));
        let k = c.len() - 1200; // the last 600 s
        c[k..].iter().sum::<f64>() / (c.len() - k) as f64
    };
    for q in ["x", "y", "n"] {
        let parts: Vec<f64> = ["thrust", "current", "wind", "drift"]
            .iter()
            .map(|l| tail(&format!("load.{l}_{q}")))
            .collect();
        let sum: f64 = parts.iter().sum();
        let scale = parts.iter().map(|x| x.abs()).fold(0.0, f64::max);
        println!(
            "{q}: thrust {:.4e}, current {:.4e}, wind {:.4e}, drift {:.4e}; sum {sum:.3e}",
            parts[0], parts[1], parts[2], parts[3]
        );
        // 1 %: on station the ship's residual motion (mm/s) leaves the
        // inertial and Coriolis terms far below that.
        assert!(
            sum.abs() < 0.01 * scale,
            "{q}: loads do not balance: sum {sum:.3e} of {scale:.3e}"
        );
    }
}

/// Issue 9, fidelity defect 2: the mean sway drift coefficients stay within
/// the wall-sided full-reflection limit ½ρgL·sin²μ (the S175's roll peaks
/// are not the Pelican's), and the storm's mean sway drift grows smoothly
/// from bow seas to beam seas, beam-on within docs/modelling-data.md's 120–530 kN (section 4).
#[test]
fn drift_coefficients_respect_the_reflection_limit() {
    let v = vessel();
    let d = &v.drift;
    let wall = 0.5 * v.ship.rho_water * v.ship.g * v.ship.length;
    for (i, row) in d.sway.iter().enumerate() {
        for (j, mu) in d.mu_deg.iter().enumerate() {
            let lim = wall * mu.to_radians().sin().powi(2);
            assert!(
                row[j].abs() <= lim * (1.0 + 1e-9) + 1e-6,
                "sway drift at ω = {} rad/s, μ = {mu}°: {:.0} N/m² above the limit {lim:.0}",
                d.omega[i],
                row[j]
            );
        }
    }
    // Spectral mean 2 ∫ S D dω in the storm's sea (Hs 4.9 m, T1 12 s).
    let mean_at = |mu: f64| {
        let j = d.mu_deg.iter().position(|m| *m == mu).unwrap();
        let col: Vec<f64> = d.sway.iter().map(|r| r[j]).collect();
        let (a, b, n) = (d.omega[0], *d.omega.last().unwrap(), 4000);
        (0..n)
            .map(|k| {
                let w = a + (b - a) * (k as f64 + 0.5) / n as f64;
                2.0 * ittc(4.9, 12.0, false, w)
                    * dp_plant::data::interp(&d.omega, &col, w)
                    * (b - a)
                    / n as f64
            })
            .sum::<f64>()
    };
    let (f150, f120, f90) = (mean_at(150.0), mean_at(120.0), mean_at(90.0));
    println!(
        "mean sway drift in the storm sea: 150° {:.0} kN, 120° {:.0} kN, 90° {:.0} kN",
        f150 / 1e3,
        f120 / 1e3,
        f90 / 1e3
    );
    assert!(f150 < f120 && f120 < f90);
    assert!((120e3..=530e3).contains(&f90), "beam-on {f90}");
    // No jump: 120° is three quarters of beam (sin²), not more.
    assert!(f120 <= 0.76 * f90, "120° {f120} vs beam {f90}");
}

/// The linearised damping the loop analysis uses is the plant's own: in
/// still water and air with zero pitch it is the data's linear low-speed
/// damping (the quadratic loads have no slope at zero flow, the
/// propulsors give no side force without thrust). In the storm's 2 kt
/// current the linear term fades (the data's low-speed model) and the
/// slope of the quadratic drag takes over: still damping (positive), but
/// not the calm-water value.
#[test]
fn linearised_damping_is_the_plants_own() {
    use dp_plant::plant::{Params, Plant};
    let calm = Params {
        current_speed: 0.0,
        wind_speed: 0.0,
        hs: 0.0,
        wind_gusts: false,
        ..Params::default()
    };
    let p = Plant::new(vessel(), calm.clone()).unwrap();
    let s = p.init(0.0);
    let d = p.damping_matrix(&s, &calm, &[0.0; dp_plant::plant::UNITS]);
    let lin = &vessel().damping.linear;
    for i in 0..3 {
        for j in 0..3 {
            // The central difference of a quadratic load |u|u over ±δ
            // gives a slope of order ρLT·δ (δ = 1e-3 m/s): within 1e-3 of
            // the diagonal.
            let tol = 1e-3 * lin[i][i].abs();
            assert!(
                (d[i][j] - lin[i][j]).abs() <= tol,
                "D[{i}][{j}] = {} vs the data's {}",
                d[i][j],
                lin[i][j]
            );
        }
    }
    let storm = Params {
        wind_gusts: false,
        ..Params::default()
    };
    let p = Plant::new(vessel(), storm.clone()).unwrap();
    let s = p.init(0.0);
    let d2 = p.damping_matrix(&s, &storm, &[0.0; dp_plant::plant::UNITS]);
    println!("damping in calm water {:.3e} / {:.3e} / {:.3e}, in the storm's current {:.3e} / {:.3e} / {:.3e}", d[0][0], d[1][1], d[2][2], d2[0][0], d2[1][1], d2[2][2]);
    for i in 0..3 {
        assert!(d2[i][i] > 0.0, "D[{i}][{i}] = {} in the current", d2[i][i]);
        assert!((d2[i][i] - d[i][i]).abs() > 0.05 * d[i][i]);
    }
}

/// Tunable parameters set between steps (a failed unit, a wind change:
/// what a scenario's events do) reach the plant at its next step, through
/// the export layer's notice to the model ([`fmi2_export::Model::parameters_changed`]):
/// the plant keeps its parameters between steps and re-reads them only then.
#[test]
fn tunables_set_mid_run_take_effect_at_the_next_step() {
    let s = run_toml(
        r#"stop = 10.0
base_step = 0.1
[[instance]]
name = "p"
fmu = "{plant}"
[instance.values]
"env.hs" = 0.0
"env.wind_speed" = 0.0
"env.current_speed" = 0.0
"env.wind_gusts" = false
"init.pd_bow_1" = 1.0
"cmd.pd_bow_1" = 1.0
[[event]]
time = 5.0
set = { "p.avail.bow_1" = false, "p.env.wind_speed" = 20.0 }
[record]
interval = 0.1
variables = ["p.thrust.bow_1", "p.load.wind_x", "p.load.wind_y"]
"#,
    );
    let (thrust, wx, wy) = (
        s.col("p.thrust.bow_1"),
        s.col("p.load.wind_x"),
        s.col("p.load.wind_y"),
    );
    for (k, &t) in s.time.iter().enumerate() {
        let wind = wx[k].hypot(wy[k]);
        if t < 5.0 - 1e-9 {
            assert!(
                thrust[k].abs() > 1e3,
                "t = {t}: bow_1 gives {} N",
                thrust[k]
            );
            assert!(
                wind < 1e3,
                "t = {t}: wind load {wind} N in calm air (the ship's own speed only)"
            );
        } else if t > 5.0 + 1e-9 {
            assert_eq!(thrust[k], 0.0, "t = {t}: bow_1 failed at 5 s");
            assert!(wind > 1e3, "t = {t}: wind load {wind} N in 20 m/s");
        }
    }
}
