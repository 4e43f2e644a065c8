//! Benchmark (not a test): the paper's storm for three hours of simulated
//! time, (a) through dp-master and the packaged FMUs (the C ABI), (b) the
//! same models in-process without FMI, so that the cost of the FMI boundary
//! and of the master can be read off. `cargo bench -p dp-tests --bench storm`
//! (needs `cargo xtask package` first). Prints wall times; one core.

use dp_controller::controller::State as CState;
use dp_plant::plant::Params;
use std::time::Instant;

fn through_master(hours: f64) -> f64 {
    let storm = std::fs::read_to_string(dp_tests::root().join("scenarios/storm.toml")).unwrap();
    let text = storm
        .replace("statistics_from = 600.0", "statistics_from = 0.0")
        .replace("stop = 3600.0", &format!("stop = {}", hours * 3600.0))
        .replace("../target/fmu/dp_plant.fmu", "{plant}")
        .replace("../target/fmu/dp_controller.fmu", "{controller}")
        .replace(
            "interval = 0.5",
            "interval = 0.5\nvariables = [\"plant.ship.radial_error\"]",
        );
    let t0 = Instant::now();
    let s = dp_tests::run_toml(&text);
    let dt = t0.elapsed().as_secs_f64();
    assert_eq!(*s.time.last().unwrap(), hours * 3600.0);
    dt
}

fn in_process(hours: f64) -> f64 {
    let p = Params::default();
    let (plant, ctrl, cp) = dp_tests::models(p.clone());
    let t0 = Instant::now();
    let mut s = plant.init(0.0);
    let mut cs = CState::default();
    let mut cmd = [0.0; 7];
    let n = (hours * 3600.0 / 0.5) as u64;
    for k in 0..n {
        let o = plant.outputs(&s, &p);
        ctrl.sample(&mut cs, &cp, &dp_tests::sensor_inputs(&o));
        for j in 1..=5 {
            plant.step(&mut s, &p, &cmd, (k * 5 + j) as f64 * 0.1);
            let _ = plant.outputs(&s, &p);
        }
        cmd = cs.out.pitch;
    }
    t0.elapsed().as_secs_f64()
}

fn main() {
    let hours = 3.0;
    let a = through_master(hours);
    let b = in_process(hours);
    println!("three-hour storm through dp-master and the FMUs: {a:.3} s");
    println!("the same models in-process (no FMI, no master):  {b:.3} s");
    println!(
        "FMI boundary and master: {:.1} % of the total",
        100.0 * (a - b) / a
    );
}
