//! The wind: the gust field (harmonics of the gust spectrum, scaled to the
//! mean speed) and the true wind at the ship.

use super::*;

/// The gust field.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub(super) struct Wind {
    /// Unit-amplitude-scaled longitudinal and transverse harmonics.
    pub(super) u: Harmonics,
    pub(super) v: Harmonics,
    /// Mean speed the amplitudes were built for.
    pub(super) key: f64,
    pub(super) seed: u64,
}

/// Harmonics per gust component (longitudinal, lateral) over
/// [`GUST_BAND`]: bins 2π·1.0/150 ≈ 0.042 rad/s wide, each harmonic at a
/// random frequency inside its bin, so the record does not repeat.
pub(super) const GUST_HARMONICS: usize = 150;

/// The wind's seed from the plant seed: a multiplicative hash (the golden
/// ratio's 64-bit constant) plus an offset, so that the wind's phases are
/// not the waves' (which come from the plant seed itself).
pub(super) const WIND_SEED_MIX: (u64, u64) = (0x9e37_79b9_7f4a_7c15, 17);

impl Plant {
    pub(super) fn build_wind(&self, p: &Params, seed: u64) -> Wind {
        let mut w = Wind {
            u: Harmonics::default(),
            v: Harmonics::default(),
            key: f64::NAN,
            seed,
        };
        self.scale_wind(&mut w, p);
        w
    }

    /// (Re)build gust amplitudes for the mean speed; frequencies and phases
    /// come from the seed, so a speed change keeps the same realisation.
    pub(super) fn scale_wind(&self, w: &mut Wind, p: &Params) {
        let u0 = p.wind_speed.max(0.1);
        let z = p.wind_height;
        let mut r1 = ChaCha8Rng::seed_from_u64(w.seed);
        r1.set_stream(stream::GUST_U);
        let (lo, hi) = GUST_BAND;
        let spec = p.gust_spectrum;
        w.u = Harmonics::from_spectrum(
            |x| spec.density(x, u0, z),
            lo,
            hi,
            GUST_HARMONICS,
            true,
            &mut r1,
        );
        let mut r2 = ChaCha8Rng::seed_from_u64(w.seed);
        r2.set_stream(stream::GUST_V);
        let v = Harmonics::from_spectrum(
            |x| spec.density(x, u0, z),
            lo,
            hi,
            GUST_HARMONICS,
            true,
            &mut r2,
        );
        let sigma_v = p.wind_speed * p.wind_dir_var.tan() / 3.0;
        let var = v.variance();
        w.v = v.scaled(if var > 0.0 { sigma_v / var.sqrt() } else { 0.0 });
        w.key = p.wind_speed;
    }

    pub(super) fn wind_at(&self, e: &Environment, p: &Params, t: f64) -> [f64; 2] {
        let [du, dv] = self.gust_at(e, p, t);
        let along = p.wind_speed + du;
        let (sn, cs) = p.wind_dir.sin_cos();
        [along * cs - dv * sn, along * sn + dv * cs]
    }
}

impl Plant {
    /// The wind loads (surge, sway force, yaw moment; ship axes) on the wind
    /// relative to the ship moving at (u, v) with heading sin/cos `sc`, for
    /// the true wind `wind_e` (north, east, m/s), and the ship's velocity
    /// relative to the air (ship axes, m/s: the relative wind reversed; its
    /// speed and direction are taken only for the outputs, [`relative_wind`]).
    pub(super) fn wind_loads(
        &self,
        u: f64,
        vv: f64,
        (sp, cp): (f64, f64),
        wind_e: [f64; 2],
    ) -> ([f64; 3], [f64; 2]) {
        let v = &self.vessel;
        let sh = &v.ship;
        let uw = cp * wind_e[0] + sp * wind_e[1];
        let vw = -sp * wind_e[0] + cp * wind_e[1];
        let (urw, vrw) = (u - uw, vv - vw);
        let vr2 = urw * urw + vrw * vrw;
        let rel = [urw, vrw];
        let mut f = [0.0; 3];
        if vr2 > 0.0 {
            let wl = &v.wind_loads;
            let gamma = -(vrw.atan2(urw)).to_degrees();
            let sg = gamma.signum();
            let g = gamma.abs();
            let q = 0.5 * sh.rho_air * vr2;
            let [cx, cy, cn] = self.wind_tab.at(g);
            f[0] = q * wl.frontal_area * cx;
            f[1] = q * wl.lateral_area * sg * cy;
            f[2] = q * wl.lateral_area * wl.length * sg * cn;
        }

        (f, rel)
    }
}

/// The relative wind's speed (m/s) and the direction it travels off the bow
/// (rad, clockwise) from the ship's velocity relative to the air (ship axes).
pub(super) fn relative_wind([urw, vrw]: [f64; 2]) -> [f64; 2] {
    [(urw * urw + vrw * vrw).sqrt(), (-vrw).atan2(-urw)]
}
