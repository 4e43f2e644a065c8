//! Print the uncontrolled Pelican drifting in the paper's storm.
use dp_plant::data::Vessel;
use dp_plant::plant::{Params, Plant};
fn main() {
    let v = Vessel::load(std::path::Path::new(
        "fmu-plant/resources/vessels/pelican/vessel.toml",
    ))
    .unwrap();
    let p = Params::default();
    let plant = Plant::new(v, p.clone()).unwrap();
    let mut s = plant.init(0.0);
    let t0 = std::time::Instant::now();
    for k in 1..=600 {
        plant.step(&mut s, &p, &[0.0; dp_plant::plant::UNITS], k as f64 * 1.0);
        if k % 60 == 0 {
            let o = plant.outputs(&s, &p);
            println!("t={:5} N={:8.2} E={:8.2} psi={:7.2} wf=({:6.2},{:6.2},{:6.2}) wind={:?} drift={:?} cur={:?} zeta={:.2} sens=({:.2},{:.2})",
                k, o.pos[0], o.pos[1], o.pos[2].to_degrees(), o.wf[0], o.wf[1], o.wf[2].to_degrees(),
                o.load_wind.map(|x| (x / 1e3).round()), o.load_drift.map(|x| (x / 1e3).round()), o.load_current.map(|x| (x / 1e3).round()), o.wave_elevation, o.sensor_pos[0], o.sensor_pos[1]);
        }
    }
    println!("600 s in {:?}", t0.elapsed());
}
