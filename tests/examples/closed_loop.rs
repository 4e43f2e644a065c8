//! In-process closed loop of the plant and controller models (no FMI), for
//! tuning: prints position and heading statistics of the paper's storm.
//!
//!     cargo run --release -p dp-tests --example closed_loop -- SECONDS [calm] [nofilter]
//!
//! Knobs (environment): CUR, WIND scale current and wind; TDS, TDPSI scale
//! the derivative times; FF=0 turns the feed-forward off; EVERY=n prints
//! every n samples; DBG prints errors, feed-forward and thrusts.
use dp_controller::controller::State as CState;
use dp_plant::plant::Params;

fn main() {
    let mut p = Params::default();
    let args: Vec<String> = std::env::args().collect();
    let dur: f64 = args.get(1).map(|s| s.parse().unwrap()).unwrap_or(1800.0);
    if args.get(2).map(|s| s == "calm").unwrap_or(false) {
        p.hs = 0.0;
        p.wind_gusts = false;
    }
    let envf = |k: &str, d: f64| {
        std::env::var(k)
            .ok()
            .and_then(|s| s.parse::<f64>().ok())
            .unwrap_or(d)
    };
    p.current_speed *= envf("CUR", 1.0);
    p.wind_speed *= envf("WIND", 1.0);
    let (plant, ctrl, mut cp) = dp_tests::models(p.clone());
    let mut s = plant.init(0.0);
    if args.get(3).map(|s| s == "nofilter").unwrap_or(false) {
        cp.filter_bypass = true;
    }
    let tds = envf("TDS", 1.0);
    for g in [&mut cp.x, &mut cp.y] {
        g.td_a *= tds;
        g.td_b *= tds;
        g.td_c *= tds;
    }
    cp.psi.td *= envf("TDPSI", 1.0);
    cp.ff_on = envf("FF", 1.0) > 0.5;
    let mut cs = CState::default();
    let mut cmd = [0.0; dp_plant::plant::UNITS];
    let n = (dur / 0.5) as u64;
    let every: u64 = std::env::var("EVERY")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(120);
    let (mut rmax, mut psimax, mut sum2) = (0.0f64, 0.0f64, 0.0);
    for k in 0..n {
        let o = plant.outputs(&s, &p);
        ctrl.sample(&mut cs, &cp, &dp_tests::sensor_inputs(&o));
        let next = cs.out.pitch;
        plant.step(&mut s, &p, &cmd, (k + 1) as f64 * 0.5);
        cmd = next;
        let o = plant.outputs(&s, &p);
        rmax = rmax.max(o.radial_error);
        psimax = psimax.max(o.pos[2].abs());
        sum2 += o.radial_error.powi(2);
        if std::env::var("DBG").is_ok() && k % every == 0 {
            println!(
                "  err={:?} filt={:?} ff={:?} thrust={:?} plant_thrust={:?}",
                cs.out.err.map(|x| (x * 100.0).round() / 100.0),
                cs.out.err_filt.map(|x| (x * 100.0).round() / 100.0),
                cs.out.ff.map(|x| (x / 1e3).round()),
                cs.out.thrust.map(|x| (x / 1e3).round()),
                o.thrust.map(|x| (x / 1e3).round())
            );
        }
        if k % every == 0 {
            println!("t={:6.0} N={:7.2} E={:7.2} psi={:6.2} R={:5.2} pitch={:?} dem=({:.0},{:.0},{:.0})kN sat={:?} zone={:?}",
                (k + 1) as f64 * 0.5, o.pos[0], o.pos[1], o.pos[2].to_degrees(), o.radial_error,
                cmd.map(|x| (x * 100.0).round() / 100.0), cs.out.demand[0] / 1e3, cs.out.demand[1] / 1e3, cs.out.demand[2] / 1e6, cs.out.saturated, cs.out.zone);
        }
    }
    println!(
        "max R {rmax:.2} m, rms R {:.2} m, max |psi| {:.2} deg",
        (sum2 / n as f64).sqrt(),
        psimax.to_degrees()
    );
}
