//! DNV-ST-0111 Level 3 on short versions (a few directions, one seed, runs
//! of 20 minutes after the 10-minute start-up): what the numbers must obey
//! whatever the weather data — limits honoured, symmetry, reproducibility,
//! resumption — and the extreme-value figures on synthetic samples. The
//! search itself is unit-tested against stub oracles (`level3::tests`).

use dp_studies::level3::{extremes, study, Evaluation, Options, Run};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn short(out: &Path, dirs: &[f64], cases: &[Option<&str>]) -> Options {
    Options {
        scenario: root().join("scenarios/level3.toml"),
        controller: None,
        out: out.to_path_buf(),
        directions: dirs.to_vec(),
        cases: cases.iter().map(|c| c.map(str::to_string)).collect(),
        seeds: Some(1),
        hours: Some(1.0 / 3.0),
        max_position: None,
        max_heading: None,
        jobs: 2,
        progress: false,
        master: root().join("target/release/dp-master"),
        plan_only: false,
    }
}

fn numbers(r: &dp_studies::level3::Level3) -> Vec<u32> {
    let mut v = r.plot.intact.clone();
    for (_, f) in &r.plot.failures {
        v.extend(f);
    }
    v
}

/// The intact numbers are port–starboard symmetric within one number (the
/// Pelican's units sit on the centreline or at ±y in pairs, its load
/// tables are mirrored: only the realisation of the gusts and waves
/// differs between the two sides); the same study run again gives a
/// byte-identical table and runs nothing (every case found complete); the
/// failure case holds no more than intact by Level 2 (quasi-static: one
/// unit fewer cannot balance more).
#[test]
fn level3_is_symmetric_reproducible_and_resumable() {
    let d = tempfile::tempdir().unwrap();
    let dirs = [30.0, 90.0, 270.0, 330.0];
    let o = short(&d.path().join("a"), &dirs, &[None, Some("bow_1")]);
    let (md, r) = study(&o).unwrap();
    assert!(md.contains("unverified"), "{md}");
    let n = &r.plot.intact;
    for (a, b) in [(0, 3), (1, 2)] {
        assert!(
            n[a].abs_diff(n[b]) <= 1,
            "{}° {} against {}° {}",
            dirs[a],
            n[a],
            dirs[b],
            n[b]
        );
    }
    assert!(n.iter().all(|x| *x >= 1), "{n:?}");
    let csv = std::fs::read(o.out.join("level3.csv")).unwrap();
    // Resumed: the same folder, nothing run again, the same table.
    let (_, again) = study(&o).unwrap();
    assert_eq!(again.reused, again.runs, "every run found complete");
    assert_eq!(std::fs::read(o.out.join("level3.csv")).unwrap(), csv);
    // A fresh folder with the same seeds: the same bytes.
    let o2 = short(&d.path().join("b"), &dirs, &[None, Some("bow_1")]);
    study(&o2).unwrap();
    assert_eq!(std::fs::read(o2.out.join("level3.csv")).unwrap(), csv);
    // Level 2: no failure case above intact at any direction.
    let st = dp_studies::capability::Standard::load().unwrap();
    let m = dp_studies::models::from_scenario(&o.scenario, &[], "plant", "controller").unwrap();
    let l2 = dp_studies::capability::level2(&st, &m, 10.0).unwrap();
    for (u, f) in &l2.failures {
        for (k, x) in f.iter().enumerate() {
            assert!(
                *x <= l2.intact[k],
                "{u} at {}°: {x} > {}",
                l2.dirs[k],
                l2.intact[k]
            );
        }
    }
}

/// The limits are honoured: with the position and heading limits opened
/// wide (only the "lost" bound left) no number exceeds Level 2 without
/// its dynamic allowance by more than one (dynamics cannot hold a mean
/// load that statics cannot balance; one number for the quasi-static
/// balance's own margin), and tightening the position limit to 1.5 m
/// raises no number and lowers at least one.
#[test]
fn level3_honours_its_limits() {
    let d = tempfile::tempdir().unwrap();
    let dirs = [0.0, 60.0, 120.0];
    let wide = Options {
        max_position: Some(1000.0),
        max_heading: Some(180.0),
        ..short(&d.path().join("wide"), &dirs, &[None])
    };
    let (_, rw) = study(&wide).unwrap();
    let mut st = dp_studies::capability::Standard::load().unwrap();
    st.dynamic_factor = 1.0;
    let m = dp_studies::models::from_scenario(&wide.scenario, &[], "plant", "controller").unwrap();
    let l2 = dp_studies::capability::level2(&st, &m, 10.0).unwrap();
    for (k, dir) in dirs.iter().enumerate() {
        let j = l2.dirs.iter().position(|x| x == dir).unwrap();
        assert!(
            rw.plot.intact[k] <= l2.intact[j] + 1,
            "{dir}°: L3 {} against L2 without allowance {}",
            rw.plot.intact[k],
            l2.intact[j]
        );
    }
    let (_, r5) = study(&short(&d.path().join("five"), &dirs, &[None])).unwrap();
    let tight = Options {
        max_position: Some(1.5),
        ..short(&d.path().join("tight"), &dirs, &[None])
    };
    let (md, rt) = study(&tight).unwrap();
    assert!(md.contains("| 1.5 m | set for this study |"), "{md}");
    let (a, b) = (numbers(&r5), numbers(&rt));
    assert!(a.iter().zip(&b).all(|(x, y)| y <= x), "{a:?} then {b:?}");
    assert!(a.iter().zip(&b).any(|(x, y)| y < x), "{a:?} then {b:?}");
}

/// The extreme-value figures recover known quantiles: block maxima at the
/// plotting positions of a Gumbel distribution (location 3 m, scale 0.4 m:
/// 3 seeds × 9 blocks of 20 minutes, 300 each so the method of moments has
/// converged) give the 3-hour maximum's P50 and P90 of that distribution
/// raised to 9 blocks within 5 %.
#[test]
fn the_extreme_value_fit_recovers_known_quantiles() {
    let (mu, beta) = (3.0f64, 0.4f64);
    let n = 900;
    let q = |p: f64| mu - beta * (-p.ln()).ln();
    let blocks: Vec<f64> = (0..n).map(|i| q((i as f64 + 0.5) / n as f64)).collect();
    let e = Evaluation {
        held: true,
        no_equilibrium: false,
        runs: blocks
            .chunks(n / 3)
            .map(|b| Run {
                blocks: b.to_vec(),
                ..Default::default()
            })
            .collect(),
    };
    let (p50, p90, pe, (lo, hi)) = extremes(&e, 5.0, 3.0).unwrap();
    // Raised to m = 9 blocks: location mu + beta ln 9.
    let mu9 = mu + beta * 9f64.ln();
    let q9 = |p: f64| mu9 - beta * (-p.ln()).ln();
    for (got, want) in [(p50, q9(0.5)), (p90, q9(0.9))] {
        assert!((got / want - 1.0).abs() < 0.05, "{got} against {want}");
    }
    let want = 1.0 - (1.0 - (1.0 - (-(-(5.0 - mu) / beta).exp()).exp())).powi(9);
    assert!(
        (pe - want).abs() < 0.05 * want.max(0.01) + 0.005,
        "{pe} against {want}"
    );
    assert!(lo <= pe && pe <= hi, "{lo} {pe} {hi}");
}

/// The cluster path: with `plan_only` each round's campaign is written and
/// the study stops until its runs are done elsewhere (here by `dp-master
/// campaign run --index I`, one process per case as a job array's tasks
/// run them); run again it goes on, and the finished table equals a local
/// study's byte for byte.
#[test]
fn level3_rounds_run_elsewhere_give_the_local_table() {
    let d = tempfile::tempdir().unwrap();
    let dirs = [0.0, 90.0];
    let local = short(&d.path().join("local"), &dirs, &[None]);
    study(&local).unwrap();
    let planned = Options {
        plan_only: true,
        ..short(&d.path().join("array"), &dirs, &[None])
    };
    let mut rounds = 0;
    loop {
        match study(&planned) {
            Ok(_) => break,
            Err(e) => {
                assert!(e.starts_with(dp_studies::level3::PENDING), "{e}");
                rounds += 1;
                assert!(rounds < 20, "{e}");
                let file = planned.out.join(format!("round-{rounds:02}/campaign.toml"));
                let n: usize = e
                    .split(" cases in ")
                    .next()
                    .unwrap()
                    .rsplit(' ')
                    .next()
                    .unwrap()
                    .parse()
                    .unwrap();
                for i in 0..n {
                    let o = std::process::Command::new(&planned.master)
                        .args(["campaign", "run"])
                        .arg(&file)
                        .args(["--index", &i.to_string()])
                        .output()
                        .unwrap();
                    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
                }
            }
        }
    }
    assert!(rounds >= 2, "a search takes more than one round: {rounds}");
    assert_eq!(
        std::fs::read(planned.out.join("level3.csv")).unwrap(),
        std::fs::read(local.out.join("level3.csv")).unwrap()
    );
}

/// Level 3-site on the storm: per direction the bisection brackets the
/// limiting wind speed within its resolution (held below, not held above),
/// and a beam wind is limited well below a wind from the bow (the
/// Pelican's lateral wind area is 3.3 × its frontal one and the turned
/// current goes with it: the report's heading sweep loses the ship within
/// 40° of the storm's heading).
#[test]
fn level3_site_brackets_the_limiting_wind() {
    let d = tempfile::tempdir().unwrap();
    let o = Options {
        scenario: root().join("scenarios/storm.toml"),
        ..short(d.path(), &[0.0, 90.0], &[None])
    };
    let (md, s) = dp_studies::level3_site::study(&o, 50.0, 1.0).unwrap();
    assert!(md.contains("Pierson–Moskowitz"), "{md}");
    for (dir, b) in s.dirs.iter().zip(&s.bisections) {
        let hi = b
            .not_held
            .expect("a wind the ship does not hold below 50 m/s");
        assert!(hi > b.held && hi - b.held <= 1.0 + 1e-9, "{dir}°: {b:?}");
        assert!(
            b.results
                .iter()
                .all(|(u, h)| if *h { *u <= b.held } else { *u >= hi }),
            "{b:?}"
        );
    }
    assert!(
        s.bisections[1].held + 5.0 < s.bisections[0].held,
        "{:?}",
        s.bisections
    );
    assert!(d.path().join("site.csv").is_file() && d.path().join("site.svg").is_file());
}
