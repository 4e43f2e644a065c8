//! z-domain pole–zero filters H(z) = K_f Π(z − z_k) / Π(z − p_k), realised
//! as a difference equation (paper section 2.5.4).

use serde::{Deserialize, Serialize};

/// A complex number (re, im) as the data file writes it.
pub type C = [f64; 2];

/// Coefficients of Π(z − r_k), highest power first, as real numbers
/// (conjugate pairs must be complete).
pub fn poly(roots: &[C]) -> Result<Vec<f64>, String> {
    let mut p: Vec<C> = vec![[1.0, 0.0]];
    for r in roots {
        let mut q = vec![[0.0, 0.0]; p.len() + 1];
        for (i, c) in p.iter().enumerate() {
            q[i][0] += c[0];
            q[i][1] += c[1];
            let m = dp_math::cmul(*c, *r);
            q[i + 1][0] -= m[0];
            q[i + 1][1] -= m[1];
        }
        p = q;
    }
    let scale = p.iter().map(|c| c[0].abs()).fold(1.0, f64::max);
    if p.iter().any(|c| c[1].abs() > 1e-9 * scale) {
        return Err("complex poles and zeros must come in conjugate pairs".into());
    }
    Ok(p.iter().map(|c| c[0]).collect())
}

/// Filter coefficients in powers of z⁻¹: y_k = Σ b_i x_{k−i} − Σ_{i≥1} a_i y_{k−i}.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ZFilter {
    /// Numerator, b_0..b_N.
    pub b: Vec<f64>,
    /// Denominator, a_0 = 1, a_1..a_N.
    pub a: Vec<f64>,
}

impl ZFilter {
    /// The identity (a bypassed filter).
    pub fn identity() -> ZFilter {
        ZFilter {
            b: vec![1.0],
            a: vec![1.0],
        }
    }

    /// From gain, zeros and poles; needs at least as many poles as zeros
    /// (a causal filter) and poles inside the unit circle.
    pub fn new(gain: f64, zeros: &[C], poles: &[C]) -> Result<ZFilter, String> {
        if zeros.len() > poles.len() {
            return Err(format!(
                "{} zeros but only {} poles: the filter would not be causal",
                zeros.len(),
                poles.len()
            ));
        }
        if let Some(p) = poles
            .iter()
            .find(|p| (p[0] * p[0] + p[1] * p[1]).sqrt() >= 1.0)
        {
            return Err(format!(
                "pole {} {:+}i is not inside the unit circle: the filter would be unstable",
                p[0], p[1]
            ));
        }
        if !gain.is_finite() {
            return Err(format!("gain = {gain}; expected a finite number"));
        }
        let n = poles.len();
        let num = poly(zeros)?;
        let a = poly(poles)?;
        // K Π(z − z_k) / Π(z − p_k) = K z^{−(N−M)} Π(1 − z_k z⁻¹) / Π(1 − p_k z⁻¹)
        let mut b = vec![0.0; n + 1];
        for (i, c) in num.iter().enumerate() {
            b[n - zeros.len() + i] = gain * c;
        }
        Ok(ZFilter { b, a })
    }

    /// Gain at z = e^{iωT}.
    pub fn response(&self, w: f64, t: f64) -> (f64, f64) {
        let eval = |c: &[f64]| {
            let mut re = 0.0;
            let mut im = 0.0;
            for (i, x) in c.iter().enumerate() {
                let ph = -(i as f64) * w * t;
                re += x * ph.cos();
                im += x * ph.sin();
            }
            (re, im)
        };
        let (nr, ni) = eval(&self.b);
        let (dr, di) = eval(&self.a);
        let d = dr * dr + di * di;
        ((nr * dr + ni * di) / d, (ni * dr - nr * di) / d)
    }
}

/// State of a filter: past inputs and outputs.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct FilterState {
    x: Vec<f64>,
    y: Vec<f64>,
}

impl FilterState {
    /// Filter one sample.
    pub fn step(&mut self, f: &ZFilter, x: f64) -> f64 {
        let n = f.a.len().max(f.b.len());
        if self.x.len() != n {
            self.x = vec![0.0; n];
            self.y = vec![0.0; n];
        }
        self.x.rotate_right(1);
        self.y.rotate_right(1);
        self.x[0] = x;
        let mut y = 0.0;
        for (i, b) in f.b.iter().enumerate() {
            y += b * self.x[i];
        }
        for (i, a) in f.a.iter().enumerate().skip(1) {
            y -= a * self.y[i];
        }
        self.y[0] = y;
        y
    }
    /// Start at a steady state for a constant input (no start-up transient).
    pub fn settle(&mut self, f: &ZFilter, x: f64) {
        let n = f.a.len().max(f.b.len());
        let dc = f.b.iter().sum::<f64>() / f.a.iter().sum::<f64>();
        self.x = vec![x; n];
        self.y = vec![dc * x; n];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A second-order notch at ω₀ (zeros on the unit circle at e^{±iω₀T},
    /// poles at radius 0.9 on the same angle), normalised to unit DC gain.
    fn notch(w0: f64, t: f64) -> ZFilter {
        let (c, s) = ((w0 * t).cos(), (w0 * t).sin());
        let raw = ZFilter::new(
            1.0,
            &[[c, s], [c, -s]],
            &[[0.9 * c, 0.9 * s], [0.9 * c, -0.9 * s]],
        )
        .unwrap();
        let dc = raw.b.iter().sum::<f64>() / raw.a.iter().sum::<f64>();
        ZFilter::new(
            1.0 / dc,
            &[[c, s], [c, -s]],
            &[[0.9 * c, 0.9 * s], [0.9 * c, -0.9 * s]],
        )
        .unwrap()
    }

    #[test]
    fn the_difference_equation_is_the_transfer_function() {
        // A sinusoid through the filter settles to |H(e^{iωT})| and its
        // phase: the difference equations and `response` agree.
        let t = 0.5;
        let f = notch(0.6, t);
        for w in [0.05, 0.3, 0.6, 1.2] {
            let (re, im) = f.response(w, t);
            let (gain, phase) = (re.hypot(im), im.atan2(re));
            let mut st = FilterState::default();
            let n = 4000;
            let mut worst: f64 = 0.0;
            for k in 0..n {
                let y = st.step(&f, (w * t * k as f64).sin());
                if k > n / 2 {
                    let want = gain * (w * t * k as f64 + phase).sin();
                    worst = worst.max((y - want).abs());
                }
            }
            // Transients of poles at radius 0.9 die as 0.9^k: gone by k = 2000.
            assert!(worst < 1e-9, "ω = {w}: {worst:e}");
        }
        // The notch removes its own frequency and passes DC.
        let (re, im) = f.response(0.6, t);
        assert!(re.hypot(im) < 1e-12);
        let (re, im) = f.response(0.0, t);
        assert!((re - 1.0).abs() < 1e-12 && im.abs() < 1e-12);
    }

    #[test]
    fn settle_starts_at_the_steady_state() {
        let f = notch(0.6, 0.5);
        let mut st = FilterState::default();
        st.settle(&f, 3.0);
        for _ in 0..50 {
            assert!((st.step(&f, 3.0) - 3.0).abs() < 1e-12);
        }
    }

    #[test]
    fn unstable_or_non_causal_filters_are_refused() {
        let e = ZFilter::new(1.0, &[], &[[1.0, 0.0]]).unwrap_err();
        assert!(e.contains("not inside the unit circle"), "{e}");
        let e = ZFilter::new(1.0, &[[0.5, 0.0], [0.2, 0.0]], &[[0.1, 0.0]]).unwrap_err();
        assert!(e.contains("not be causal"), "{e}");
        let e = ZFilter::new(f64::NAN, &[], &[]).unwrap_err();
        assert!(e.contains("finite"), "{e}");
    }
}
