//! The environment: irregular long-crested waves, wind with gusts, current.
//! All random processes are sums of harmonics with seeded random phases and
//! a random frequency inside each bin, so a long run does not repeat and the
//! same seed gives the same bits.

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// A Gaussian process realised as a sum of harmonics.
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
pub struct Harmonics {
    /// Amplitude of each harmonic, in the unit of the process (m for waves, m/s for gusts).
    pub amp: Vec<f64>,
    /// Frequencies, rad/s.
    pub omega: Vec<f64>,
    /// Phases, rad.
    pub phase: Vec<f64>,
}

impl Harmonics {
    /// Realise a one-sided spectrum `s(ω)` (units²·s/rad) over `[lo, hi]`
    /// with `n` bins, log-spaced when `log` is true; a random frequency in
    /// each bin, a random phase.
    pub fn from_spectrum(
        s: impl Fn(f64) -> f64,
        lo: f64,
        hi: f64,
        n: usize,
        log: bool,
        rng: &mut ChaCha8Rng,
    ) -> Harmonics {
        let edge = |i: usize| {
            let f = i as f64 / n as f64;
            if log {
                lo * (hi / lo).powf(f)
            } else {
                lo + (hi - lo) * f
            }
        };
        let mut h = Harmonics::default();
        for i in 0..n {
            let (a, b) = (edge(i), edge(i + 1));
            let w = a + (b - a) * rng.gen::<f64>();
            let phase = 2.0 * PI * rng.gen::<f64>();
            h.amp.push((2.0 * s(w) * (b - a)).sqrt());
            h.omega.push(w);
            h.phase.push(phase);
        }
        h
    }
    /// Value at time t.
    pub fn value(&self, t: f64) -> f64 {
        let mut x = 0.0;
        for i in 0..self.amp.len() {
            x += self.amp[i] * (self.omega[i] * t + self.phase[i]).cos();
        }
        x
    }
    /// Variance of the realisation (Σ a²/2).
    pub fn variance(&self) -> f64 {
        self.amp.iter().map(|a| a * a / 2.0).sum()
    }
    /// Scale all amplitudes.
    pub fn scaled(mut self, k: f64) -> Harmonics {
        self.amp.iter_mut().for_each(|a| *a *= k);
        self
    }
}

/// Which period the wave spectrum's period parameter is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum PeriodDef {
    /// Mean period T1 = 2π m0/m1 (ITTC).
    T1,
    /// Zero up-crossing period Tz = 2π √(m0/m2).
    Tz,
}

/// The two-parameter ITTC spectrum S(ω) = A ω⁻⁵ exp(−B ω⁻⁴).
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
pub struct IttcSpectrum {
    /// A, m² s⁻⁴.
    pub a: f64,
    /// B, s⁻⁴.
    pub b: f64,
}

impl IttcSpectrum {
    /// From significant height and period.
    pub fn new(hs: f64, period: f64, def: PeriodDef) -> IttcSpectrum {
        let p4 = period.powi(4);
        match def {
            PeriodDef::T1 => IttcSpectrum {
                a: 173.0 * hs * hs / p4,
                b: 691.0 / p4,
            },
            PeriodDef::Tz => IttcSpectrum {
                a: 123.0 * hs * hs / p4,
                b: 495.0 / p4,
            },
        }
    }
    /// Spectral density, m² s/rad.
    pub fn density(&self, w: f64) -> f64 {
        if w <= 0.0 {
            return 0.0;
        }
        self.a / w.powi(5) * (-self.b / w.powi(4)).exp()
    }
    /// Peak frequency.
    pub fn peak(&self) -> f64 {
        (0.8 * self.b).powf(0.25)
    }
}

/// Wave number from the finite-depth dispersion relation ω² = g k tanh(k h).
pub fn wave_number(w: f64, depth: f64, g: f64) -> f64 {
    let mut k = w * w / g;
    for _ in 0..50 {
        let th = (k * depth).tanh();
        let f = g * k * th - w * w;
        let df = g * th + g * k * depth * (1.0 - th * th);
        let dk = f / df;
        k -= dk;
        if dk.abs() < 1e-14 * k {
            break;
        }
    }
    k
}

/// Finite-depth factors of a wave of wave number `k` in water of depth `h`,
/// relative to the deep-water values the vessel's tables hold (both 1 in
/// deep water):
///
/// - the horizontal particle motion at the surface, coth(k h): the surface
///   orbit's horizontal axis is a·cosh(kh)/sinh(kh) against a in deep water
///   (Dean & Dalrymple 1991, ch. 4); the first-order surge, sway and yaw of
///   a free-floating ship follow the water's horizontal motion, so their
///   transfer functions are scaled by it;
/// - the mean drift, 1 + 2kh/sinh(2kh) = 2 c_g/c: the mean force of a fully
///   reflected wave on a vertical wall is ½ρg a² (1 + 2kh/sinh 2kh)
///   (Longuet-Higgins 1977, the momentum flux of the standing wave), ½ρg a²
///   in deep water; the short-wave drift the tables hold is that reflection.
///
/// Returns (motion, drift). Exactly (1, 1) from k h = 25, where both
/// corrections are below the last bit of a double.
pub fn depth_factors(k: f64, h: f64) -> (f64, f64) {
    let kh = k * h;
    if kh >= 25.0 {
        return (1.0, 1.0);
    }
    (1.0 / kh.tanh(), 1.0 + 2.0 * kh / (2.0 * kh).sinh())
}

/// The NPD (ISO 19901-1, Frøya) gust spectrum as a one-sided density in
/// (m/s)² per rad/s, for one-hour mean speed `u0` at height `z`.
pub fn npd_density(w: f64, u0: f64, z: f64) -> f64 {
    let f = w / (2.0 * PI);
    let n = 0.468;
    let ft = 172.0 * f * (z / 10.0).powf(2.0 / 3.0) * (u0 / 10.0).powf(-0.75);
    let s_hz = 320.0 * (u0 / 10.0).powi(2) * (z / 10.0).powf(0.45)
        / (1.0 + ft.powf(n)).powf(5.0 / (3.0 * n));
    s_hz / (2.0 * PI)
}

/// Davenport's (1961) integral length scale, m: S(f) = 4 κ U² x² / (f (1 + x²)^(4/3)),
/// x = L f / U (A. G. Davenport, "The spectrum of horizontal gustiness near
/// the ground in high winds", Q. J. R. Meteorol. Soc. 87, 1961).
pub const DAVENPORT_L: f64 = 1200.0;
/// Harris's (1971) length scale, m: S(f) = 4 κ U² x / (f (2 + x²)^(5/6)),
/// x = L f / U (R. I. Harris, "The nature of the wind", CIRIA seminar, 1971).
pub const HARRIS_L: f64 = 1800.0;
/// Surface drag coefficient κ of the Davenport and Harris spectra over the
/// open sea (Davenport 1961: 0.0026; docs/modelling-data.md section 3).
pub const SURFACE_DRAG: f64 = 0.0026;

/// Which gust spectrum shapes the longitudinal wind (the transverse one is
/// scaled to the stated direction variation).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum GustSpectrum {
    /// NPD / ISO 19901-1 (Frøya measurements, 1980s–90s): much energy at
    /// periods above 5 minutes.
    Npd,
    /// Davenport (1961), the spectrum of the paper's time (its references
    /// \[3\], \[4\] on gust spectra predate NPD); the default.
    Davenport,
    /// Harris (1971), Davenport's form modified towards low frequencies.
    Harris,
}

impl GustSpectrum {
    /// The names a scenario gives.
    pub const NAMES: [(&'static str, GustSpectrum); 3] = [
        ("npd", GustSpectrum::Npd),
        ("davenport", GustSpectrum::Davenport),
        ("harris", GustSpectrum::Harris),
    ];
    /// Parse "npd", "davenport" or "harris" (case-insensitive).
    pub fn parse(s: &str) -> Result<GustSpectrum, String> {
        let l = s.trim().to_ascii_lowercase();
        Self::NAMES
            .iter()
            .find(|(n, _)| *n == l)
            .map(|(_, g)| *g)
            .ok_or_else(|| format!("env.gust_spectrum = {s:?}: expected npd, davenport or harris"))
    }
    /// One-sided density, (m/s)² per rad/s, for the mean speed `u0` at
    /// height `z` (Davenport and Harris are defined for the 10 m speed;
    /// `u0` is used as given).
    pub fn density(self, w: f64, u0: f64, z: f64) -> f64 {
        let f = w / (2.0 * PI);
        if f <= 0.0 {
            return 0.0;
        }
        let s_hz = match self {
            GustSpectrum::Npd => return npd_density(w, u0, z),
            GustSpectrum::Davenport => {
                let x = DAVENPORT_L * f / u0;
                4.0 * SURFACE_DRAG * u0 * u0 * x * x / (f * (1.0 + x * x).powf(4.0 / 3.0))
            }
            GustSpectrum::Harris => {
                let x = HARRIS_L * f / u0;
                4.0 * SURFACE_DRAG * u0 * u0 * x / (f * (2.0 + x * x).powf(5.0 / 6.0))
            }
        };
        s_hz / (2.0 * PI)
    }
    /// Variance over the realised band (numerical integral).
    pub fn band_variance(self, u0: f64, z: f64) -> f64 {
        let (lo, hi) = GUST_BAND;
        let n = 20000;
        let mut s = 0.0;
        for i in 0..n {
            let a = lo * (hi / lo).powf(i as f64 / n as f64);
            let b = lo * (hi / lo).powf((i + 1) as f64 / n as f64);
            s += self.density(0.5 * (a + b), u0, z) * (b - a);
        }
        s
    }
}

/// Frequency band of the realised gusts, rad/s.
pub const GUST_BAND: (f64, f64) = (2.0 * PI * 2e-4, 2.0 * PI * 1.0);

/// Variance of the NPD spectrum over the realised band (numerical integral).
pub fn npd_band_variance(u0: f64, z: f64) -> f64 {
    GustSpectrum::Npd.band_variance(u0, z)
}

/// First-order (Gauss–Markov) spectrum with variance σ² and time constant τ.
pub fn first_order_density(w: f64, sigma: f64, tau: f64) -> f64 {
    2.0 * sigma * sigma * tau / PI / (1.0 + (w * tau).powi(2))
}
