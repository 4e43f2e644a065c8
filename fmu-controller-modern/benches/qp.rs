//! The allocation QP's cost per solve (BENCHMARKS.md), not a test:
//! `cargo bench -p fmu-controller-modern --bench qp`. The same random
//! problems as the oracle test (every unit, loss allowances, previous
//! thrusts and availability drawn), solved by the active-set method the
//! controller runs and by Clarabel (the general conic solver the tests use
//! as the oracle), each the median of five rounds.

use dp_controller_modern::controller::Controller;
use dp_controller_modern::data::{ModernData, UNITS};
use dp_controller_modern::qp::Problem;
use rand::{Rng, SeedableRng};
use std::time::Instant;

fn problems(n: usize) -> Vec<Problem> {
    let p = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/resources/controller_modern.toml"
    );
    let ctrl = Controller::new(ModernData::load(std::path::Path::new(p)).unwrap());
    let v = fmi2_export::Values::from_table(dp_controller_modern::fmu::VARS);
    let base = dp_controller_modern::fmu::params(&v);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(26);
    (0..n)
        .map(|k| {
            let mut p = base.clone();
            p.thrust_loss = [
                rng.gen_range(0.0..0.3),
                rng.gen_range(0.0..0.3),
                rng.gen_range(0.0..0.3),
            ];
            let units = dp_controller::controller::effective_units(&ctrl.data.unit, p.thrust_loss);
            let demand = [
                rng.gen_range(-8e5..8e5),
                rng.gen_range(-1e6..1e6),
                rng.gen_range(-6e7..6e7),
            ];
            let prev: [f64; UNITS] =
                std::array::from_fn(|i| rng.gen_range(-1.0..1.0) * units[i].max_thrust);
            ctrl.problem(&p, &units, demand, &prev, k % 10 == 0)
        })
        .collect()
}

fn clarabel(p: &Problem) -> f64 {
    use clarabel::algebra::*;
    use clarabel::solver::*;
    let (h, g) = p.hessian_gradient();
    let pm: Vec<Vec<f64>> = (0..UNITS)
        .map(|i| {
            (0..UNITS)
                .map(|j| if j >= i { 2.0 * h[i][j] } else { 0.0 })
                .collect()
        })
        .collect();
    let q: Vec<f64> = g.iter().map(|x| 2.0 * x).collect();
    let mut a = vec![];
    let mut b = vec![];
    for i in 0..UNITS {
        let mut r = vec![0.0; UNITS];
        r[i] = 1.0;
        a.push(r.clone());
        b.push(p.ub[i]);
        r[i] = -1.0;
        a.push(r);
        b.push(-p.lb[i]);
    }
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .build()
        .unwrap();
    let mut s = DefaultSolver::new(
        &CscMatrix::from(&pm),
        &q,
        &CscMatrix::from(&a),
        &b,
        &[NonnegativeConeT(2 * UNITS)],
        settings,
    )
    .unwrap();
    s.solve();
    s.solution.x[0]
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let probs = problems(10_000);
    let mut sink = 0.0;
    let active = median(
        (0..5)
            .map(|_| {
                let t = Instant::now();
                for p in &probs {
                    sink += p.solve().x[0];
                }
                t.elapsed().as_secs_f64() / probs.len() as f64
            })
            .collect(),
    );
    let few = &probs[..1000];
    let general = median(
        (0..5)
            .map(|_| {
                let t = Instant::now();
                for p in few {
                    sink += clarabel(p);
                }
                t.elapsed().as_secs_f64() / few.len() as f64
            })
            .collect(),
    );
    let iters: Vec<f64> = probs.iter().map(|p| p.solve().iterations as f64).collect();
    println!(
        "allocation QP, 7 units: active set {:.2} µs per solve (median of 5 rounds of 10,000; {:.1} iterations on average, at most {}), Clarabel {:.0} µs per solve (1,000 problems, set-up included): {:.0}× (checksum {sink:.3e})",
        active * 1e6,
        iters.iter().sum::<f64>() / iters.len() as f64,
        iters.iter().fold(0.0f64, |m, x| m.max(*x)),
        general * 1e6,
        general / active
    );
}
