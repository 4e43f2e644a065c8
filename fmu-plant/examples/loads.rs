//! Mean environmental loads on the Pelican held at rest in the paper's storm.
use dp_plant::data::Vessel;
use dp_plant::plant::{Params, Plant};
fn main() {
    let v = Vessel::load(std::path::Path::new(
        "fmu-plant/resources/vessels/pelican/vessel.toml",
    ))
    .unwrap();
    let p = Params::default();
    let plant = Plant::new(v, p.clone()).unwrap();
    let s0 = plant.init(0.0);
    let mut sum = [[0.0f64; 3]; 3];
    let n = 3000;
    for k in 0..n {
        let mut s = s0.clone();
        s.t = k as f64 * 3.6;
        let o = plant.outputs(&s, &p);
        for (acc, load) in sum
            .iter_mut()
            .zip([o.load_wind, o.load_current, o.load_drift])
        {
            for (a, l) in acc.iter_mut().zip(load) {
                *a += l / n as f64;
            }
        }
    }
    for (name, s) in ["wind", "current", "drift"].iter().zip(sum.iter()) {
        println!(
            "{name:8} X {:8.0} kN  Y {:8.0} kN  N {:8.0} kNm",
            s[0] / 1e3,
            s[1] / 1e3,
            s[2] / 1e3
        );
    }
}
