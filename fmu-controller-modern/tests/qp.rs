//! The allocation QP against an independent general solver (Clarabel, an
//! interior-point conic solver, given the problem in its original form:
//! thrust and slack variables, the force balance as equality constraints),
//! against reference cases, and its limits in the controller's loop.

#![allow(clippy::needless_range_loop)]

use dp_controller_modern::controller::{column, Controller, Inputs, Params};
use dp_controller_modern::data::{ModernData, UNITS};
use dp_controller_modern::qp::Problem;
use rand::{Rng, SeedableRng};

fn data() -> ModernData {
    let p = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/resources/controller_modern.toml"
    );
    ModernData::load(std::path::Path::new(p)).unwrap()
}

fn params() -> Params {
    let v = fmi2_export::Values::from_table(dp_controller_modern::fmu::VARS);
    dp_controller_modern::fmu::params(&v)
}

/// Clarabel on the problem with the residuals eliminated: minimise
/// vᵀ(I(1 + ρ) + B_sᵀQB_s)v − 2(B_sᵀQτ_s + ρ v_prev)ᵀv over the box (the
/// Hessian formed here from B_s and q, not by the code under test);
/// unavailable units (lb = ub) as equalities, since an interior-point
/// method needs a box with an interior. Beyond capacity the cost is large (the residuals' weights) and a
/// relative duality gap of 1e-8 lets a unit whose bound has a small
/// multiplier sit newtons off it (the cost there is of order 1e7). So the
/// oracle solves for the correction d = v − x0 from a point x0 (the box
/// QP's answer): the minimiser does not depend on the shift, which only
/// keeps the objective, and with it the duality gap, small; a wrong x0
/// comes back as a correction of that size.
/// The oracle's answer and whether it is certified: polished onto an
/// active set whose KKT conditions hold (then it is the exact optimum).
fn oracle(p: &Problem, x0: &[f64; UNITS]) -> ([f64; UNITS], bool) {
    // The shifted run, and (a correction of exactly zero at a bound can
    // stall it) runs shifted from points moved into the box by 1e-3 and
    // 1e-2 of its width, and the unshifted run: the first certified, else
    // the best of those that converge.
    let moved = |f: f64| -> [f64; UNITS] {
        std::array::from_fn(|i| {
            let mid = 0.5 * (p.lb[i] + p.ub[i]);
            x0[i] + f * (mid - x0[i]).signum() * (p.ub[i] - p.lb[i]).min(1.0)
        })
    };
    let runs = [
        clarabel_run(p, x0, 1e-10),
        clarabel_run(p, &moved(1e-3), 1e-10),
        clarabel_run(p, &moved(1e-2), 1e-10),
        clarabel_run(p, &[0.0; UNITS], 1e-12),
    ];
    if let Some(r) = runs.iter().flatten().find(|r| r.1) {
        return *r;
    }
    runs.into_iter()
        .flatten()
        .map(|(x, c)| (std::array::from_fn(|i| x[i].clamp(p.lb[i], p.ub[i])), c))
        .min_by(|a: &([f64; UNITS], bool), b| p.cost(&a.0).total_cmp(&p.cost(&b.0)))
        .expect("Clarabel solves the problem at least once")
}

fn clarabel_run(p: &Problem, x0: &[f64; UNITS], tol: f64) -> Option<([f64; UNITS], bool)> {
    use clarabel::algebra::*;
    use clarabel::solver::*;
    let hess = |i: usize, j: usize| {
        let mut s: f64 = (0..3).map(|k| p.b[k][i] * p.q[k] * p.b[k][j]).sum();
        if i == j {
            s += 1.0 + p.rho;
        }
        s
    };
    // Clarabel reads the upper triangle of P.
    let pm: Vec<Vec<f64>> = (0..UNITS)
        .map(|i| {
            (0..UNITS)
                .map(|j| if j >= i { 2.0 * hess(i, j) } else { 0.0 })
                .collect()
        })
        .collect();
    let q: Vec<f64> = (0..UNITS)
        .map(|i| {
            -2.0 * ((0..3).map(|k| p.b[k][i] * p.q[k] * p.tau[k]).sum::<f64>() + p.rho * p.prev[i])
                + (0..UNITS).map(|j| 2.0 * hess(i, j) * x0[j]).sum::<f64>()
        })
        .collect();
    let fixed: Vec<usize> = (0..UNITS).filter(|&i| p.lb[i] == p.ub[i]).collect();
    let boxed: Vec<usize> = (0..UNITS).filter(|&i| p.lb[i] < p.ub[i]).collect();
    let mut a = Vec::new();
    let mut b = Vec::new();
    let unit_row = |i: usize, s: f64| {
        let mut row = vec![0.0; UNITS];
        row[i] = s;
        row
    };
    for &i in &fixed {
        a.push(unit_row(i, 1.0));
        b.push(p.lb[i] - x0[i]);
    }
    for &i in &boxed {
        a.push(unit_row(i, 1.0));
        b.push(p.ub[i] - x0[i]);
        a.push(unit_row(i, -1.0));
        b.push(x0[i] - p.lb[i]);
    }
    let pm = CscMatrix::from(&pm);
    let am = CscMatrix::from(&a);
    let cones = [ZeroConeT(fixed.len()), NonnegativeConeT(2 * boxed.len())];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .tol_gap_abs(tol)
        .tol_gap_rel(tol)
        .tol_feas(tol)
        .build()
        .unwrap();
    let mut s = DefaultSolver::new(&pm, &q, &am, &b, &cones, settings).unwrap();
    s.solve();
    if !matches!(
        s.solution.status,
        SolverStatus::Solved | SolverStatus::AlmostSolved
    ) {
        return None;
    }
    let x: [f64; UNITS] = std::array::from_fn(|i| x0[i] + s.solution.x[i]);
    // Polishing (as OSQP polishes an ADMM answer): the active bounds are
    // those whose dual exceeds their slack; the stationarity equations of
    // the free units are then solved exactly (nalgebra's LU). Kept only if
    // the polished point is feasible and its bound multipliers have the
    // right signs; otherwise the interior-point answer stands.
    let mut at = [0i8; UNITS];
    for &i in &fixed {
        at[i] = 2;
    }
    let nf = fixed.len();
    for (k, &i) in boxed.iter().enumerate() {
        let (zu, su) = (s.solution.z[nf + 2 * k], s.solution.s[nf + 2 * k]);
        let (zl, sl) = (s.solution.z[nf + 2 * k + 1], s.solution.s[nf + 2 * k + 1]);
        if zu > su {
            at[i] = 1;
        } else if zl > sl {
            at[i] = -1;
        }
    }
    Some(match polish(p, &x, &at, &hess) {
        Some(v) => (v, true),
        None => (x, false),
    })
}

/// The exact minimiser on the active set `at` (−1 lower, 1 upper, 2 fixed,
/// 0 free), if it is feasible and optimal (bound multipliers of the right
/// sign).
fn polish(
    p: &Problem,
    x: &[f64; UNITS],
    at: &[i8; UNITS],
    hess: &dyn Fn(usize, usize) -> f64,
) -> Option<[f64; UNITS]> {
    let mut v = *x;
    for i in 0..UNITS {
        match at[i] {
            -1 | 2 => v[i] = p.lb[i],
            1 => v[i] = p.ub[i],
            _ => {}
        }
    }
    let lin =
        |i: usize| (0..3).map(|k| p.b[k][i] * p.q[k] * p.tau[k]).sum::<f64>() + p.rho * p.prev[i];
    let free: Vec<usize> = (0..UNITS).filter(|&i| at[i] == 0).collect();
    if !free.is_empty() {
        let n = free.len();
        let h = nalgebra::DMatrix::from_fn(n, n, |a, b| hess(free[a], free[b]));
        let r = nalgebra::DVector::from_fn(n, |a, _| {
            let i = free[a];
            lin(i)
                - (0..UNITS)
                    .filter(|j| at[*j] != 0)
                    .map(|j| hess(i, j) * v[j])
                    .sum::<f64>()
        });
        let sol = h.lu().solve(&r)?;
        for (a, &i) in free.iter().enumerate() {
            v[i] = sol[a];
        }
    }
    for i in 0..UNITS {
        if v[i] < p.lb[i] - 1e-12 || v[i] > p.ub[i] + 1e-12 {
            return None;
        }
        // Gradient of ½vᵀHv − linᵀv: at a lower bound it must be ≥ 0, at
        // an upper bound ≤ 0.
        let gr = (0..UNITS).map(|j| hess(i, j) * v[j]).sum::<f64>() - lin(i);
        let tol = 1e-9 * (1.0 + lin(i).abs());
        if (at[i] == -1 && gr < -tol) || (at[i] == 1 && gr > tol) {
            return None;
        }
    }
    Some(v)
}

/// The problem of a demand with every unit available, no rate limit, no
/// smoothing, nothing before (the reference cases' setting).
fn plain(ctrl: &Controller, p: &Params, demand: [f64; 3]) -> Problem {
    let units = dp_controller::controller::effective_units(&ctrl.data.unit, p.thrust_loss);
    ctrl.problem(p, &units, demand, &[0.0; UNITS], true)
}

fn achieved(ctrl: &Controller, v: &[f64; UNITS]) -> [f64; 3] {
    let mut a = [0.0; 3];
    for (k, u) in ctrl.data.unit.iter().enumerate() {
        for (ak, c) in a.iter_mut().zip(column(u)) {
            *ak += c * v[k] * u.max_thrust;
        }
    }
    a
}

#[test]
fn reference_cases_are_met() {
    let ctrl = Controller::new(data());
    let mut p = params();
    // Case 1: within every unit's capacity: the demand is met. The slack
    // weights make the residual (q = 1e3 on scaled forces) about 1e-4 of
    // the demand: 0.1 % is the test's tolerance.
    let d = [1e5, 2e5, 3e6];
    let s = plain(&ctrl, &p, d).solve();
    let a = achieved(&ctrl, &s.x);
    for k in 0..3 {
        assert!((a[k] - d[k]).abs() <= 1e-3 * d[k].abs(), "{a:?} vs {d:?}");
    }
    // Case 2: 800 kN of sway is beyond the tunnels (735 kN): with heading
    // priority the moment is kept, without it the moment is given up with
    // the sway force.
    let d = [0.0, 8e5, 1e7];
    let hp = achieved(&ctrl, &plain(&ctrl, &p, d).solve().x);
    p.q = [1e3, 1e3, 1e3];
    let eq = achieved(&ctrl, &plain(&ctrl, &p, d).solve().x);
    eprintln!("hp {hp:?} eq {eq:?}");
    assert!(
        hp[2] >= 0.99 * d[2],
        "heading priority keeps the moment: {hp:?}"
    );
    assert!(
        eq[2] <= 0.8 * hp[2],
        "equal weights give up at least 20 % of the moment: {eq:?} against {hp:?}"
    );
}

#[test]
fn active_set_agrees_with_the_general_solver_on_random_problems() {
    let ctrl = Controller::new(data());
    let base = params();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(26);
    let mut worst = 0.0f64;
    let mut uncertified = 0;
    for n in 0..10_000 {
        let mut p = base.clone();
        p.thrust_loss = [
            rng.gen_range(0.0..0.3),
            rng.gen_range(0.0..0.3),
            rng.gen_range(0.0..0.3),
        ];
        for a in p.avail.iter_mut() {
            *a = rng.gen_bool(0.9);
        }
        p.hp_on = rng.gen_bool(0.7);
        let units = dp_controller::controller::effective_units(&ctrl.data.unit, p.thrust_loss);
        let demand = [
            rng.gen_range(-8e5..8e5),
            rng.gen_range(-1e6..1e6),
            rng.gen_range(-6e7..6e7),
        ];
        let prev: [f64; UNITS] =
            std::array::from_fn(|i| rng.gen_range(-1.0..1.0) * units[i].max_thrust);
        let prob = ctrl.problem(&p, &units, demand, &prev, n % 10 == 0);
        let s = prob.solve();
        assert!(s.converged, "case {n}: not converged");
        let (o, certified) = oracle(&prob, &s.x);
        if !certified {
            // Not certified: the oracle found no better point.
            uncertified += 1;
            assert!(
                prob.cost(&s.x) <= prob.cost(&o) + 1e-12,
                "case {n}: the oracle's point costs less"
            );
            continue;
        }
        for i in 0..UNITS {
            let du = (s.x[i] - o[i]).abs() * units[i].max_thrust;
            worst = worst.max(du);
            assert!(
                du < 1.0,
                "case {n}: unit {i}: {} N against the oracle's {} N (cost {} vs {})",
                s.x[i] * units[i].max_thrust,
                o[i] * units[i].max_thrust,
                prob.cost(&s.x),
                prob.cost(&o)
            );
        }
    }
    assert!(
        uncertified <= 100,
        "{uncertified} of 10000 oracle answers not certified"
    );
    eprintln!("largest difference {worst:.3e} N; {uncertified} not certified");
}

/// A sequence of samples with demands that swing beyond capacity: no
/// unit's thrust changes by more than its rate limit from one sample to
/// the next, an unavailable unit gets no thrust and zero pitch.
#[test]
fn rate_limits_hold_and_an_unavailable_unit_gets_nothing() {
    let ctrl = Controller::new(data());
    let mut p = params();
    p.avail[3] = false; // bow_2
    let mut st = dp_controller_modern::controller::State::default();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let mut prev: Option<[f64; UNITS]> = None;
    let mut limited = 0;
    for k in 0..2000 {
        // Heading, position and wind jump about: the demand swings hard.
        let i = Inputs {
            pos: [rng.gen_range(-8.0..8.0), rng.gen_range(-8.0..8.0)],
            pos_valid: true,
            heading: rng.gen_range(-0.3..0.3),
            wind_speed: rng.gen_range(0.0..30.0),
            wind_dir: rng.gen_range(-3.0..3.0),
            reference: [0.0; 3],
        };
        ctrl.sample(&mut st, &p, &i);
        let t = st.out.thrust;
        assert_eq!(t[3], 0.0, "sample {k}: the unavailable unit's thrust");
        assert_eq!(
            st.out.pitch[3], 0.0,
            "sample {k}: the unavailable unit's pitch"
        );
        if let Some(q) = prev {
            for (u, un) in ctrl.data.unit.iter().enumerate() {
                let rate = if u < 2 { p.rate[0] } else { p.rate[1] };
                let step = rate * p.period * un.max_thrust;
                let d = (t[u] - q[u]).abs();
                assert!(
                    d <= step * (1.0 + 1e-12),
                    "sample {k}: {} moved {d} N, limit {step} N",
                    un.name
                );
                if d >= step * (1.0 - 1e-9) {
                    limited += 1;
                }
            }
        }
        prev = Some(t);
    }
    // Not vacuous: the rate limit was reached often.
    assert!(limited > 500, "the rate limit bound {limited} times");
}

/// With heading priority, a moment that the units can give on their own
/// is given (≥ 99 %) whatever lateral demand comes with it, up to far
/// beyond capacity; without it the moment suffers.
#[test]
fn heading_priority_delivers_a_feasible_moment() {
    let ctrl = Controller::new(data());
    let p = params();
    let mut off = p.clone();
    off.hp_on = false;
    let mut worst: f64 = 1.0;
    let mut worst_off: f64 = 1.0;
    for n in [2e6, 5e6, 1e7, 1.5e7, -1e7] {
        for y in [3e5, 6e5, 9e5, 1.2e6, -9e5] {
            for x in [0.0, 3e5, -4e5] {
                let d = [x, y, n];
                let a = achieved(&ctrl, &plain(&ctrl, &p, d).solve().x);
                worst = worst.min(a[2] / n);
                let b = achieved(&ctrl, &plain(&ctrl, &off, d).solve().x);
                worst_off = worst_off.min(b[2] / n);
            }
        }
    }
    // Each moment alone is feasible (the tunnels give 735 kN at ±50 m
    // lever arms: well over 15 MN·m).
    for n in [1.5e7, -1e7] {
        let a = achieved(&ctrl, &plain(&ctrl, &p, [0.0, 0.0, n]).solve().x);
        assert!((a[2] - n).abs() < 1e-3 * n.abs(), "{n} alone: {a:?}");
    }
    assert!(
        worst >= 0.99,
        "heading priority gave {:.4} of a feasible moment",
        worst
    );
    assert!(
        worst_off < 0.9,
        "without heading priority the moment suffers: {worst_off:.3}"
    );
}
