//! The observer-design study of dp_controller_modern: its controller,
//! identified from the FMU's code, against the controller's own samples;
//! the margins of the default tuning and the check's teeth; the data set's
//! defaults against the study's documented choice.

use dp_master::scenario::ValueSpec;
use dp_studies::models::ControllerModel;
use dp_studies::observer_design::{admissible, analyse, axis_controller, Candidate, Required};

fn root() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

fn models() -> dp_studies::models::Models {
    dp_studies::models::from_scenario(
        &root().join("scenarios/storm-modern.toml"),
        &[("plant.env.wind_gusts".into(), ValueSpec::Bool(false))],
        "plant",
        "controller",
    )
    .unwrap()
}

/// The default candidate: the data set's own values.
fn default_candidate(m: &dp_studies::models::Models) -> Candidate {
    let ControllerModel::Modern(mc) = &m.controller else {
        panic!()
    };
    Candidate {
        wn: mc.params.law.wn[0],
        wn_y: mc.params.law.wn[1],
        speed: 1.0,
        lambda: mc.params.observer.lambda,
    }
}

#[test]
fn the_identified_controller_is_the_one_that_samples() {
    let m = models();
    let ControllerModel::Modern(mc) = &m.controller else {
        panic!()
    };
    let (c, p) = (&mc.controller, &mc.params);
    for axis in 0..2 {
        let lin = axis_controller(c, p, axis);
        let (num, den) = lin.transfer();
        // Eight whole periods in the fitted second half (1500 s).
        let w = 2.0 * std::f64::consts::PI * 8.0 / 1500.0;
        // A small sinusoidal fix, heading 0, no wind: the controller's own
        // samples (its allocation far from any limit gives the demand).
        let mut st = dp_controller_modern::controller::State::default();
        let mut q = p.clone();
        q.ff_on = false;
        let n = 6000;
        let mut rows: Vec<[f64; 5]> = vec![];
        for k in 0..n {
            let t = k as f64 * p.period;
            let y = 0.5 * (w * t).sin();
            let mut pos = [0.0; 2];
            pos[axis] = y;
            let i = dp_controller_modern::controller::Inputs {
                pos,
                pos_valid: true,
                heading: 0.0,
                wind_speed: 0.0,
                wind_dir: 0.0,
                reference: [0.0; 3],
            };
            c.sample(&mut st, &q, &i);
            if k >= n / 2 {
                rows.push([
                    (w * t).sin(),
                    (w * t).cos(),
                    1.0,
                    t / 1e3,
                    st.out.demand[axis],
                ]);
            }
        }
        // Least squares u = a sin + b cos + c + d t over the second half
        // (the line takes the bias mode's slow decay, 1/T_b = 1e-4 rad/s).
        let a_m = nalgebra::DMatrix::from_fn(rows.len(), 4, |i, j| rows[i][j]);
        let u_v = nalgebra::DVector::from_fn(rows.len(), |i, _| rows[i][4]);
        let x = (a_m.transpose() * &a_m)
            .lu()
            .solve(&(a_m.transpose() * u_v))
            .unwrap();
        let (a, b) = (x[0], x[1]);
        let got = nalgebra::Complex::new(a, b) / 0.5;
        let zi = nalgebra::Complex::from_polar(1.0, -w * p.period);
        let ev = |v: &[f64]| {
            v.iter()
                .rev()
                .fold(nalgebra::Complex::new(0.0, 0.0), |acc, x| acc * zi + *x)
        };
        let want = ev(&num) / ev(&den);
        let rel = (got - want).norm() / want.norm();
        println!(
            "axis {axis}: sampled {got:.4e}, identified {want:.4e}, relative difference {rel:.2e}"
        );
        // Tolerance 1 %: the sine fit over 50 periods and the QP's
        // residual (1e-4 of the demand) are far inside it; a wrong sign or
        // a missing state of the law is not.
        assert!(rel < 0.01);
    }
}

#[test]
fn the_default_tuning_keeps_the_margins_and_the_check_has_teeth() {
    let m = models();
    let r = Required::default();
    let c = default_candidate(&m);
    let rows = analyse(&m, &c).unwrap();
    for x in &rows {
        println!(
            "axis {}: PM {:.1} deg, worst {:.1} deg; GM up {:?}, worst {:?}; attenuation {:.1} dB",
            x.axis,
            x.nominal.phase_margin,
            x.worst_pm.0,
            x.nominal.gain_up,
            x.worst_gm,
            x.attenuation_db
        );
    }
    assert!(admissible(&rows, &r));
    assert!(rows.iter().all(|x| x.attenuation_db >= 18.0));
    // Faster injections at the same bandwidth lose the margins.
    let fast = analyse(&m, &Candidate { speed: 2.5, ..c }).unwrap();
    assert!(!admissible(&fast, &r));
    // The paper's controller is refused with the alternative named.
    let paper = dp_studies::models::from_scenario(
        &root().join("scenarios/storm.toml"),
        &[],
        "plant",
        "controller",
    )
    .unwrap();
    let e = analyse(&paper, &c).unwrap_err();
    assert!(e.contains("loop-analysis"), "{e}");
}

#[test]
fn the_data_set_holds_the_study_s_choice() {
    let md =
        std::fs::read_to_string(root().join("docs/studies/observer-design/observer.md")).unwrap();
    let line = md
        .lines()
        .find(|l| l.starts_with("Chosen"))
        .expect("the study's choice");
    let m = models();
    let c = default_candidate(&m);
    let want = format!(
        "ω_n {:.3} rad/s (surge, yaw), {:.3} rad/s (sway), k4 and k3 × 1.0, λ {:.2}",
        c.wn, c.wn_y, c.lambda
    );
    assert_eq!(
        c.wn,
        mc_wn(&m, 2),
        "surge and yaw share a bandwidth in the study's grid"
    );
    assert!(
        line.contains(&want),
        "docs say {line:?}; the data set has {want}"
    );
}

fn mc_wn(m: &dp_studies::models::Models, axis: usize) -> f64 {
    let ControllerModel::Modern(mc) = &m.controller else {
        panic!()
    };
    mc.params.law.wn[axis]
}

#[test]
fn the_storm_check_runs_and_counts() {
    let m = models();
    let c = default_candidate(&m);
    let out = root().join("target/test-scratch/observer-design");
    let _ = std::fs::remove_dir_all(&out);
    let checks = dp_studies::observer_design::storm_check(
        &root().join("scenarios/storm-modern.toml"),
        &[c, Candidate { wn: 0.05, ..c }],
        None,
        1..=2,
        600.0,
        2,
        &out,
    )
    .unwrap();
    assert_eq!(checks.len(), 2);
    assert!(checks
        .iter()
        .all(|k| k.n == 2 && k.pass <= 2 && k.mean_max > 0.0));
    // The slow candidate gives a different storm (the parameters reach the runs).
    assert_ne!(checks[0].mean_max, checks[1].mean_max);
}
