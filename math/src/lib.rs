//! # dp-math
//!
//! The numeric helpers the plant and the controller both use, written once
//! (model code, no FMI): linear table interpolation, angle wrapping and the
//! complex product on `[re, im]` pairs.

use std::f64::consts::PI;

/// Linear interpolation in a table with ascending `xs`; held constant
/// outside it (no extrapolation).
pub fn interp(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let n = xs.len();
    if x <= xs[0] {
        return ys[0];
    }
    if x >= xs[n - 1] {
        return ys[n - 1];
    }
    let i = xs.partition_point(|v| *v <= x) - 1;
    let t = (x - xs[i]) / (xs[i + 1] - xs[i]);
    ys[i] + t * (ys[i + 1] - ys[i])
}

/// Linear interpolation of several tables on the same ascending `xs` at
/// one `x`: the interval is found once; each value is what [`interp`]
/// gives for its table.
pub fn interp_many<const N: usize>(xs: &[f64], ys: [&[f64]; N], x: f64) -> [f64; N] {
    let n = xs.len();
    if x <= xs[0] {
        return ys.map(|y| y[0]);
    }
    if x >= xs[n - 1] {
        return ys.map(|y| y[n - 1]);
    }
    let i = xs.partition_point(|v| *v <= x) - 1;
    let t = (x - xs[i]) / (xs[i + 1] - xs[i]);
    ys.map(|y| y[i] + t * (y[i + 1] - y[i]))
}

/// An angle wrapped into (−π, π].
pub fn wrap(a: f64) -> f64 {
    let mut x = a % (2.0 * PI);
    if x <= -PI {
        x += 2.0 * PI;
    } else if x > PI {
        x -= 2.0 * PI;
    }
    x
}

/// The product of two complex numbers written `[re, im]`.
pub fn cmul(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] * b[0] - a[1] * b[1], a[0] * b[1] + a[1] * b[0]]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_is_linear_inside_and_held_outside() {
        let (xs, ys) = ([0.0, 1.0, 3.0], [10.0, 20.0, 0.0]);
        assert_eq!(interp(&xs, &ys, 0.5), 15.0);
        assert_eq!(interp(&xs, &ys, 2.0), 10.0);
        assert_eq!(interp(&xs, &ys, 1.0), 20.0);
        assert_eq!(interp(&xs, &ys, -5.0), 10.0);
        assert_eq!(interp(&xs, &ys, 9.0), 0.0);
    }

    #[test]
    fn interpolating_several_tables_at_once_is_interpolating_each() {
        let xs = [0.0, 1.0, 3.0, 7.5];
        let (a, b) = ([10.0, 20.0, 0.0, -3.0], [0.1, -0.7, 2.5, 9.0]);
        for x in [-1.0, 0.0, 0.3, 1.0, 2.2, 3.0, 7.4, 7.5, 8.0] {
            let [ia, ib] = interp_many(&xs, [&a, &b], x);
            assert_eq!(ia.to_bits(), interp(&xs, &a, x).to_bits(), "{x}");
            assert_eq!(ib.to_bits(), interp(&xs, &b, x).to_bits(), "{x}");
        }
    }

    #[test]
    fn angles_wrap_into_the_half_open_interval() {
        assert_eq!(wrap(PI), PI);
        assert!((wrap(-PI) - PI).abs() < 1e-15);
        assert!((wrap(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-15);
        assert!((wrap(-7.0) - (-7.0 + 2.0 * PI)).abs() < 1e-15);
        assert_eq!(wrap(0.25), 0.25);
    }

    #[test]
    fn the_complex_product() {
        assert_eq!(cmul([1.0, 2.0], [3.0, -1.0]), [5.0, 5.0]);
        assert_eq!(cmul([0.0, 1.0], [0.0, 1.0]), [-1.0, 0.0]);
    }
}
