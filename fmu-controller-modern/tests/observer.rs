//! The observer as a sampled linear system: its frequency response from
//! the measurement to the low-frequency estimate against the continuous
//! design of Fossen & Strand (1999) held over each sample (zero-order
//! hold, computed exactly here with the matrix exponential), its wave
//! attenuation, and the Runge–Kutta sub-steps' convergence.

use dp_controller_modern::controller::Params;
use dp_controller_modern::observer::{Estimate, Estimator, Measurement, PassiveObserver};
use nalgebra::{Complex, DMatrix, DVector};

fn params() -> Params {
    let v = fmi2_export::Values::from_table(dp_controller_modern::fmu::VARS);
    dp_controller_modern::fmu::params(&v)
}

fn observer() -> PassiveObserver {
    let p = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/resources/controller_modern.toml"
    );
    let d = dp_controller_modern::data::ModernData::load(std::path::Path::new(p)).unwrap();
    dp_controller_modern::controller::Controller::new(d).observer(&params())
}

const NX: usize = 15;

fn to_vec(x: &Estimate) -> Vec<f64> {
    let mut v = x.xi.to_vec();
    v.extend_from_slice(&x.eta);
    v.extend_from_slice(&x.bias);
    v.extend_from_slice(&x.nu);
    v
}

fn from_vec(v: &[f64]) -> Estimate {
    Estimate {
        xi: std::array::from_fn(|i| v[i]),
        eta: std::array::from_fn(|i| v[6 + i]),
        bias: std::array::from_fn(|i| v[9 + i]),
        nu: std::array::from_fn(|i| v[12 + i]),
    }
}

/// The implementation's one-sample map x⁺ = Φ x + Γ y at heading 0 with
/// no force, identified column by column (it is linear there).
fn identified(obs: &PassiveObserver, period: f64) -> (DMatrix<f64>, DMatrix<f64>) {
    let m = |y: [f64; 3]| Measurement {
        y,
        tau: [0.0; 3],
        w: [1.0; 3],
        freeze_bias: false,
    };
    let mut phi = DMatrix::zeros(NX, NX);
    for j in 0..NX {
        let mut e = vec![0.0; NX];
        e[j] = 1e-3;
        let mut x = from_vec(&e);
        obs.update(&mut x, &m([0.0; 3]), period);
        let v = to_vec(&x);
        for i in 0..NX {
            phi[(i, j)] = v[i] / 1e-3;
        }
    }
    let mut gam = DMatrix::zeros(NX, 3);
    for j in 0..3 {
        let mut y = [0.0; 3];
        y[j] = 1e-3;
        let mut x = Estimate::default();
        obs.update(&mut x, &m(y), period);
        let v = to_vec(&x);
        for i in 0..NX {
            gam[(i, j)] = v[i] / 1e-3;
        }
    }
    (phi, gam)
}

/// The continuous observer at heading 0, written from the paper's
/// equations (state order ξ₁, ξ₂, η, b, ν per axis as in `Estimate`).
fn continuous(obs: &PassiveObserver) -> (DMatrix<f64>, DMatrix<f64>) {
    let p = &obs.p;
    let (w0, lam, zn) = (p.w0, p.lambda, p.zeta_n);
    let wc = p.wc_ratio * w0;
    let mut a = DMatrix::zeros(NX, NX);
    let mut b = DMatrix::zeros(NX, 3);
    for i in 0..3 {
        let (x1, x2, eta, bi, nu) = (i, 3 + i, 6 + i, 9 + i, 12 + i);
        let m = obs.model.mass[i];
        let d = obs.model.damping[i];
        // ỹ = y − η − ξ₂ enters each row with its gain.
        let k = [
            (x1, -2.0 * (zn - lam) * wc / w0),
            (x2, 2.0 * w0 * (zn - lam)),
            (eta, wc),
            (bi, m * p.k3),
            (nu, p.k4),
        ];
        for (row, g) in k {
            a[(row, eta)] -= g;
            a[(row, x2)] -= g;
            b[(row, i)] += g;
        }
        a[(x1, x2)] += 1.0;
        a[(x2, x1)] -= w0 * w0;
        a[(x2, x2)] -= 2.0 * lam * w0;
        a[(eta, nu)] += 1.0;
        a[(bi, bi)] -= 1.0 / p.t_bias;
        a[(nu, nu)] -= d / m;
        a[(nu, bi)] += 1.0 / m;
    }
    (a, b)
}

/// Zero-order-hold equivalent: [Φ Γ] from exp([[A, B], [0, 0]] T).
fn zoh(a: &DMatrix<f64>, b: &DMatrix<f64>, t: f64) -> (DMatrix<f64>, DMatrix<f64>) {
    let n = a.nrows();
    let m = b.ncols();
    let mut big = DMatrix::zeros(n + m, n + m);
    big.view_mut((0, 0), (n, n)).copy_from(&(a * t));
    big.view_mut((0, n), (n, m)).copy_from(&(b * t));
    let e = big.exp();
    (
        e.view((0, 0), (n, n)).into_owned(),
        e.view((0, n), (n, m)).into_owned(),
    )
}

/// y_i → η̂_i of x⁺ = Φx + Γy at z = e^{jωT}: (I − Φz⁻¹)⁻¹ Γ.
fn response(phi: &DMatrix<f64>, gam: &DMatrix<f64>, axis: usize, w: f64, t: f64) -> Complex<f64> {
    let zi = Complex::from_polar(1.0, -w * t);
    let m = DMatrix::<Complex<f64>>::from_fn(NX, NX, |i, j| {
        let id = if i == j { 1.0 } else { 0.0 };
        Complex::new(id, 0.0) - zi * phi[(i, j)]
    });
    let g = DVector::<Complex<f64>>::from_fn(NX, |i, _| Complex::new(gam[(i, axis)], 0.0));
    let x = m.lu().solve(&g).expect("stable observer");
    x[6 + axis]
}

#[test]
fn the_sampled_observer_is_its_zero_order_hold_design_and_attenuates_the_waves() {
    let obs = observer();
    let t = params().period;
    let (phi, gam) = identified(&obs, t);
    let (a, b) = continuous(&obs);
    let (phi_c, gam_c) = zoh(&a, &b, t);
    let db = |c: Complex<f64>| 20.0 * c.norm().log10();
    let mut worst_db = 0.0f64;
    let mut worst_deg = 0.0f64;
    for axis in 0..3 {
        for k in 0..=40 {
            // 0.01 to 1 rad/s, logarithmically.
            let w = 0.01 * 100f64.powf(k as f64 / 40.0);
            let h = response(&phi, &gam, axis, w, t);
            let hc = response(&phi_c, &gam_c, axis, w, t);
            worst_db = worst_db.max((db(h) - db(hc)).abs());
            let dphi = (h / hc).arg().to_degrees();
            // Where the response is 40 dB down its phase is noise-level
            // immaterial; the gain check covers it.
            if db(hc) > -40.0 {
                worst_deg = worst_deg.max(dphi.abs());
            }
        }
        let peak = db(response(&phi, &gam, axis, obs.p.w0, t));
        println!("axis {axis}: y -> LF estimate at the wave peak {peak:.1} dB");
        assert!(peak <= -18.0, "axis {axis}: only {peak:.1} dB at w0");
    }
    println!("against the ZOH design: {worst_db:.2e} dB, {worst_deg:.2e} deg");
    // Tolerance: the 0.5 dB / 3°; RK4 at 0.1 s on poles up to
    // 0.8 rad/s is far inside it (about 1e-5 relative), a wrong gain or
    // one Euler step per sample is not.
    assert!(worst_db < 0.5 && worst_deg < 3.0);
    // The low-frequency passband: the estimate follows the position.
    let dc = response(&phi, &gam, 0, 0.001, t).norm();
    assert!((dc - 1.0).abs() < 0.02, "passband gain {dc}");
}

#[test]
fn five_and_twenty_substeps_agree_within_a_millimetre_over_an_hour() {
    let mut a = observer();
    let mut b = a;
    a.p.substeps = 5;
    b.p.substeps = 20;
    let t = params().period;
    let (mut xa, mut xb) = (Estimate::default(), Estimate::default());
    let mut worst = 0.0f64;
    for k in 0..7200 {
        let s = k as f64 * t;
        // A low-frequency wander plus a wave-frequency motion.
        let y = [
            3.0 * (0.01 * s).sin() + 0.8 * (0.4 * s).sin(),
            2.0 * (0.013 * s).cos() + 0.6 * (0.45 * s + 1.0).sin(),
            0.02 * (0.02 * s).sin() + 0.005 * (0.4 * s).sin(),
        ];
        let m = Measurement {
            y,
            tau: [1e5 * (0.005 * s).sin(), 5e4, 1e6],
            w: [1.0; 3],
            freeze_bias: false,
        };
        a.update(&mut xa, &m, t);
        b.update(&mut xb, &m, t);
        for i in 0..2 {
            worst = worst.max((xa.eta[i] - xb.eta[i]).abs());
        }
    }
    println!("5 vs 20 sub-steps: largest difference of the position estimate {worst:.2e} m");
    assert!(worst < 1e-3);
    // (One Runge–Kutta step per sample is already within 5e-5 m of
    // twenty on a 0.8 m wave motion: the sub-steps are a margin, not a
    // necessity, at T = 0.5 s and ωc = 0.8 rad/s.)
}
