//! # dp-math
//!
//! The numeric helpers the plant and the controller both use, written once
//! (model code, no FMI): linear table interpolation, angle wrapping and the
//! complex product on `[re, im]` pairs, and [`Grid`], a table's abscissae
//! with the interval found in constant time where they are evenly spaced.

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

/// A table's ascending abscissae, prepared for lookups: where they are
/// evenly spaced (the plant's and the controller's tables: pitch in steps
/// of 0.1, angles in steps of 10°), the interval of an `x` is computed from
/// the spacing and then checked against its neighbours, instead of a binary
/// search with its unpredictable branches. The interval found is the one
/// [`interp`] finds, so [`Grid::interp`] and [`Grid::interp_many`] give
/// [`interp`]'s and [`interp_many`]'s values bit for bit (tested); uneven
/// abscissae fall back to the binary search.
#[derive(Clone, Debug)]
pub struct Grid {
    xs: Vec<f64>,
    /// 1 / spacing when the abscissae are evenly spaced, else 0.
    inv_step: f64,
}

impl Grid {
    /// The grid of ascending abscissae `xs` (at least one).
    pub fn new(xs: &[f64]) -> Grid {
        assert!(!xs.is_empty(), "a table needs at least one abscissa");
        let n = xs.len();
        let mut inv_step = 0.0;
        if n >= 2 {
            let step = (xs[n - 1] - xs[0]) / (n - 1) as f64;
            let even = step > 0.0
                && xs
                    .iter()
                    .enumerate()
                    .all(|(i, x)| (x - (xs[0] + i as f64 * step)).abs() <= 1e-6 * step);
            if even {
                inv_step = 1.0 / step;
            }
        }
        Grid {
            xs: xs.to_vec(),
            inv_step,
        }
    }

    /// The abscissae.
    pub fn xs(&self) -> &[f64] {
        &self.xs
    }

    /// The last i with xs[i] ≤ x, for xs[0] < x < xs[n − 1] (the interval
    /// [`interp`]'s binary search finds).
    #[inline]
    fn interval(&self, x: f64) -> usize {
        let xs = &self.xs;
        if self.inv_step == 0.0 {
            return xs.partition_point(|v| *v <= x) - 1;
        }
        let last = xs.len() - 2;
        let mut i = (((x - xs[0]) * self.inv_step) as usize).min(last);
        while i > 0 && xs[i] > x {
            i -= 1;
        }
        while i < last && xs[i + 1] <= x {
            i += 1;
        }
        i
    }

    /// [`interp`] of the table `ys` on this grid at `x`.
    #[inline]
    pub fn interp(&self, ys: &[f64], x: f64) -> f64 {
        let [y] = self.interp_many([ys], x);
        y
    }

    /// Where `x` falls on the grid, for tables laid out in other ways than
    /// one slice per quantity (a column of a matrix, say): a table's
    /// [`interp`] value at `x` is [`Place::of`] its entries.
    #[inline]
    pub fn place(&self, x: f64) -> Place {
        let xs = &self.xs;
        let n = xs.len();
        if x <= xs[0] {
            return Place::Held(0);
        }
        if x >= xs[n - 1] {
            return Place::Held(n - 1);
        }
        let i = self.interval(x);
        Place::Between(i, (x - xs[i]) / (xs[i + 1] - xs[i]))
    }

    /// [`interp_many`] of the tables `ys` on this grid at `x`.
    #[inline]
    pub fn interp_many<const N: usize>(&self, ys: [&[f64]; N], x: f64) -> [f64; N] {
        let at = self.place(x);
        ys.map(|y| at.of(|i| y[i]))
    }
}

/// Where a value falls on a [`Grid`]: held at an end (index 0 or n − 1), or
/// between points i and i + 1 at fraction t.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Place {
    /// Outside the grid (or on its end): the end's value.
    Held(usize),
    /// Inside interval i, at fraction t of it.
    Between(usize, f64),
}

impl Place {
    /// The interpolated value of a table whose entry at grid point i is
    /// `y(i)`: what [`interp`] gives, bit for bit.
    #[inline]
    pub fn of(self, y: impl Fn(usize) -> f64) -> f64 {
        match self {
            Place::Held(i) => y(i),
            Place::Between(i, t) => {
                let (a, b) = (y(i), y(i + 1));
                a + t * (b - a)
            }
        }
    }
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

    /// The grid's constant-time lookup finds the binary search's interval:
    /// the same values bit for bit, on even grids (at, between, just beside
    /// and outside the points, where rounding of the spacing could put the
    /// guess one off) and on uneven ones.
    #[test]
    fn a_grid_interpolates_as_the_binary_search_does() {
        let even: Vec<f64> = (0..19).map(|i| i as f64 * 10.0).collect();
        let tenths: Vec<f64> = (0..11).map(|i| i as f64 * 0.1).collect();
        let written = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0];
        let uneven = [0.0, 1.0, 3.0, 7.5, 7.5, 20.0];
        let single = [2.0];
        for xs in [&even[..], &tenths, &written, &uneven, &single] {
            let g = Grid::new(xs);
            assert_eq!(g.inv_step == 0.0, xs.len() < 3 || xs == uneven, "{xs:?}");
            let ys: Vec<f64> = (0..xs.len())
                .map(|i| ((i * 7919) % 13) as f64 - 6.5)
                .collect();
            let zs: Vec<f64> = ys.iter().map(|y| y * 1.37 + 0.1).collect();
            let mut probes = vec![-1e9, 1e9];
            for &x in xs {
                let up = f64::from_bits(x.to_bits() + 1);
                let down = if x == 0.0 {
                    -f64::MIN_POSITIVE
                } else {
                    f64::from_bits(x.to_bits() - 1)
                };
                probes.extend([x, up, down, x + 0.37, x - 0.0001]);
            }
            for k in 0..2000 {
                probes.push(xs[0] - 1.0 + (xs[xs.len() - 1] - xs[0] + 2.0) * k as f64 / 1999.0);
            }
            for x in probes {
                assert_eq!(
                    g.interp(&ys, x).to_bits(),
                    interp(xs, &ys, x).to_bits(),
                    "{xs:?} at {x}"
                );
                let [a, b] = g.interp_many([&ys, &zs], x);
                assert_eq!(
                    [a.to_bits(), b.to_bits()],
                    interp_many(xs, [&ys, &zs], x).map(f64::to_bits)
                );
            }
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
