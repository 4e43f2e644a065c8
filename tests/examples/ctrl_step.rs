use dp_controller::controller::{Controller, Inputs, State};
use dp_controller::data::ControllerData;
fn main() {
    let cd =
        ControllerData::load(&dp_tests::root().join("fmu-controller/resources/controller.toml"))
            .unwrap();
    let c = Controller::new(cd);
    let vals = fmi2_export::Values::from_table(dp_controller::fmu::VARS);
    let p = dp_controller::fmu::params(&vals);
    let mut s = State::default();
    for k in 0..120 {
        let i = Inputs {
            pos: [0.0, 3.0],
            heading: 0.0,
            wind_speed: 0.0,
            wind_dir: std::f64::consts::PI,
            reference: [0.0; 3],
        };
        c.sample(&mut s, &p, &i);
        if k % 6 == 0 {
            println!(
                "{k} ef={:.3} u={:.0} zone={:?} gains={:?}",
                s.out.err_filt[1], s.out.demand[1], s.out.zone, s.out.gains[1]
            );
        }
    }
}
