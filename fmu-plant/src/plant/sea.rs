//! The sea: the random long-crested wave components, their encounter
//! tables for the current, the phasors advanced on the half-step grid, the
//! wave-frequency motions and the slowly varying drift (Newman's
//! approximation).

use super::*;

/// One wave component with its tables on the direction grid.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub(super) struct WaveComp {
    pub(super) a: f64,
    pub(super) w: f64,
    pub(super) k: f64,
    pub(super) eps: f64,
    /// Encounter frequency.
    pub(super) we: f64,
    /// RAO (re, im) for surge, sway, yaw at each direction of the grid.
    pub(super) rao: Vec<[f64; 6]>,
    /// Drift amplitudes a·√|D| for surge, sway, yaw at each direction
    /// of the grid (D: the mean drift coefficient at the encounter
    /// frequency); Newman's approximation sums these.
    pub(super) drift_amp: Vec<[f64; 3]>,
}

/// The random sea and its current-dependent tables. Derived data: the
/// components and tables follow from the seed, the fixed parameters and the
/// current they were made for (`key`), so a saved FMU state carries only
/// the key and [`Plant::restore`] rebuilds the rest (the same numbers).
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub(super) struct Sea {
    #[serde(skip)]
    pub(super) comps: Vec<WaveComp>,
    /// Σ aᵢ² Dᵢ per direction of the grid (surge, sway, yaw): the sign
    /// of the slowly varying drift (linear in D, so interpolating these
    /// sums is interpolating the coefficients).
    #[serde(skip)]
    pub(super) drift_mean: Vec<[f64; 3]>,
    /// Current (speed, dir) the encounter frequencies were computed for.
    pub(super) key: (f64, f64),
}

/// Entries of the environment cache: an RK4 step evaluates the gusts at
/// three times (t, t + h/2, t + h) and the outputs at the step's end reuse
/// the last; four hold a step and the next one's start without recomputing.
pub(super) const ENV_CACHE_ENTRIES: usize = 4;

/// Gust values at recently used times and the last drift and
/// wave-frequency evaluations: the RK4 stage at t + h is the next step's
/// start and the output time, and the acoustic fix and the outputs ask for
/// the wave-frequency motions of the same instant, so each is evaluated once
/// per time. A pure cache: the numbers are the same as recomputed ones, and
/// it is not part of the saved FMU state. (The wave phasors themselves are
/// read from the half-step grid, which holds them at its newest point.)
#[derive(Clone, Debug, Default)]
pub(super) struct EnvCache {
    /// (time's bits, gust values) in the order they were made.
    pub(super) entries: Vec<(u64, [f64; 2])>,
    pub(super) next: usize,
    /// The wave tables at one pair of neighbouring directions of the grid,
    /// contiguous and premultiplied, for the sums over the components.
    pub(super) slice: Option<DirSlice>,
    /// The last drift force: (time, heading, wave direction) bits and value.
    pub(super) drift: Option<([u64; 3], [f64; 3])>,
    /// The last wave-frequency motions and elevation, keyed the same way.
    pub(super) wave: Option<([u64; 3], WaveMotion)>,
}

impl EnvCache {
    /// Forget everything (the sea's tables or the wind changed).
    pub(super) fn clear(&mut self) {
        self.entries.clear();
        self.next = 0;
        self.slice = None;
        self.drift = None;
        self.wave = None;
    }

    fn gust(&self, t: f64) -> Option<[f64; 2]> {
        let key = t.to_bits();
        self.entries.iter().find(|e| e.0 == key).map(|e| e.1)
    }

    /// Keep the gust values of time t, replacing the oldest entry when full.
    fn keep_gust(&mut self, t: f64, g: [f64; 2]) {
        if self.entries.len() < ENV_CACHE_ENTRIES {
            self.entries.push((t.to_bits(), g));
        } else {
            let i = self.next;
            self.next = (i + 1) % ENV_CACHE_ENTRIES;
            self.entries[i] = (t.to_bits(), g);
        }
    }
}

/// The wave-frequency motions (surge, sway, yaw) and the elevation.
pub(super) type WaveMotion = ([f64; 3], f64);

/// The memo key of an evaluation at time t, heading psi, wave direction.
fn memo_key(t: f64, psi: f64, p: &Params) -> [u64; 3] {
    [t.to_bits(), psi.to_bits(), p.wave_dir.to_bits()]
}

/// The wave components' tables at directions j and j + 1 of the grid, laid
/// out contiguously: a·H at j and a·(H_{j+1} − H_j) for the motions, a√|D|
/// at j and its difference for the drift. Rebuilt when the ship turns into
/// another grid interval (rarely: the grid is 15° wide) or the sea's
/// tables change; derived data, not part of the saved state.
#[derive(Clone, Debug)]
pub(super) struct DirSlice {
    pub(super) j: usize,
    pub(super) a: Vec<f64>,
    pub(super) rao0: Vec<[f64; 6]>,
    pub(super) drao: Vec<[f64; 6]>,
    pub(super) amp0: Vec<[f64; 3]>,
    pub(super) damp: Vec<[f64; 3]>,
}

/// Wave and gust phasors on the half-step grid t0 + j·dt/2, advanced by
/// rotation (one complex multiplication per harmonic and half step instead
/// of a sine and a cosine). Part of the state: the numbers depend on the
/// grid points passed, which are the same whatever the communication steps.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub(super) struct GridPhasors {
    pub(super) valid: bool,
    pub(super) j: u64,
    /// e^{i(ω_e t + ε)} per wave component, (re, im).
    pub(super) wave: Vec<[f64; 2]>,
    pub(super) wave_rot: Vec<[f64; 2]>,
    /// e^{i(ω t + φ)} per gust harmonic, longitudinal then transverse.
    pub(super) gust: Vec<[f64; 2]>,
    pub(super) gust_rot: Vec<[f64; 2]>,
}

impl Plant {
    pub(super) fn build_sea(&self, p: &Params, rng: &mut ChaCha8Rng) -> Sea {
        let spec = IttcSpectrum::new(p.hs, p.t_mean, p.period_def);
        let n = p.wave_components;
        let (lo, hi) = (p.wave_omega_min, p.wave_omega_max);
        let dw = (hi - lo) / n as f64;
        let g = self.vessel.ship.g;
        let comps = (0..n)
            .map(|i| {
                let w = lo + dw * (i as f64 + rng.gen::<f64>());
                let eps = 2.0 * PI * rng.gen::<f64>();
                let a = (2.0 * spec.density(w) * dw).sqrt();
                WaveComp {
                    a,
                    w,
                    k: wave_number(w, p.water_depth, g),
                    eps,
                    we: w,
                    rao: vec![],
                    drift_amp: vec![],
                }
            })
            .collect();
        let mut sea = Sea {
            comps,
            drift_mean: vec![],
            key: (f64::NAN, f64::NAN),
        };
        self.encounter(&mut sea, p.current_speed, p.current_dir, p.wave_dir);
        sea
    }

    /// Encounter frequencies for the ship at rest over ground in a current,
    /// and the per-component tables at those frequencies.
    pub(super) fn encounter(&self, sea: &mut Sea, vc: f64, dir_c: f64, dir_w: f64) {
        let r = &self.vessel.motion_rao;
        let d = &self.vessel.drift;
        let nmu = self.mu_grid.len();
        let mut mean = vec![[0.0f64; 3]; nmu];
        for c in sea.comps.iter_mut() {
            // The ship moves through the water at −V_c: ω_e = ω + k V_c cos(ψ_wa − ψ_c).
            c.we = c.w + c.k * vc * (dir_w - dir_c).cos();
            let we = c.we.max(1e-3);
            c.rao = (0..nmu)
                .map(|j| {
                    let mut o = [0.0; 6];
                    let tabs = [
                        (&r.surge_amp, &r.surge_phase_deg),
                        (&r.sway_amp, &r.sway_phase_deg),
                        (&r.yaw_amp, &r.yaw_phase_deg),
                    ];
                    for (q, (amp, ph)) in tabs.iter().enumerate() {
                        let am = interp(&r.omega, &column(amp, j), we);
                        let pr = interp(&r.omega, &column(ph, j), we).to_radians();
                        o[2 * q] = am * pr.cos();
                        o[2 * q + 1] = am * pr.sin();
                    }
                    o
                })
                .collect();
            let coef: Vec<[f64; 3]> = self
                .mu_grid
                .iter()
                .map(|mu| {
                    let mut o = [0.0; 3];
                    for (q, tab) in [&d.surge, &d.sway, &d.yaw].iter().enumerate() {
                        // Interpolate the drift table in direction onto the RAO grid, then in frequency.
                        let col: Vec<f64> =
                            tab.iter().map(|row| interp(&d.mu_deg, row, *mu)).collect();
                        let wmin = d.omega[0];
                        o[q] = if we < wmin {
                            col[0] * (we / wmin).powi(4)
                        } else {
                            interp(&d.omega, &col, we)
                        };
                    }
                    o
                })
                .collect();
            for (j, d) in coef.iter().enumerate() {
                for q in 0..3 {
                    mean[j][q] += c.a * c.a * d[q];
                }
            }
            c.drift_amp = coef
                .iter()
                .map(|d| d.map(|x| c.a * x.abs().sqrt()))
                .collect();
        }
        sea.drift_mean = mean;
        sea.key = (vc, dir_c);
    }

    /// The half-step grid index of time t, if t is on the grid.
    fn grid_index(e: &Environment, p: &Params, t: f64) -> Option<u64> {
        let x = (t - e.t0) / (0.5 * p.dt);
        let j = x.round();
        (j >= 0.0 && (x - j).abs() < 1e-9).then_some(j as u64)
    }

    /// The grid's phasors at grid point j: advanced by rotation from an
    /// earlier point, made directly where the grid is invalid or already
    /// past j (a pure restart: the numbers then follow from j alone).
    fn grid_at<'a>(
        &self,
        e: &'a Environment,
        p: &Params,
        j: u64,
    ) -> std::cell::RefMut<'a, GridPhasors> {
        let mut g = e.grid.borrow_mut();
        if !g.valid || j < g.j {
            let half = 0.5 * p.dt;
            let t = e.t0 + j as f64 * half;
            let rot = |w: f64| {
                let (sn, cs) = (w * half).sin_cos();
                [cs, sn]
            };
            *g = GridPhasors {
                valid: true,
                j,
                wave: direct_wave(e, t),
                wave_rot: e.sea.comps.iter().map(|w| rot(w.we)).collect(),
                gust: direct_gust(e, t),
                gust_rot: e
                    .wind
                    .u
                    .omega
                    .iter()
                    .chain(&e.wind.v.omega)
                    .map(|w| rot(*w))
                    .collect(),
            };
        }
        while g.j < j {
            let GridPhasors {
                wave,
                wave_rot,
                gust,
                gust_rot,
                ..
            } = &mut *g;
            for (q, r) in wave.iter_mut().zip(wave_rot.iter()) {
                *q = cmul(*q, *r);
            }
            for (q, r) in gust.iter_mut().zip(gust_rot.iter()) {
                *q = cmul(*q, *r);
            }
            g.j += 1;
        }
        g
    }

    /// The gust values (longitudinal, transverse; m/s) at time t: cached,
    /// from the half-step grid, or directly off it.
    pub(super) fn gust_at(&self, e: &Environment, p: &Params, t: f64) -> [f64; 2] {
        if let Some(g) = e.cache.borrow().gust(t) {
            return g;
        }
        let g = match Self::grid_index(e, p, t) {
            Some(j) => gust_sum(e, p, &self.grid_at(e, p, j).gust),
            None => gust_sum(e, p, &direct_gust(e, t)),
        };
        e.cache.borrow_mut().keep_gust(t, g);
        g
    }

    /// `f` of the wave phasors (cos, sin) at time t: the grid's at its
    /// point, made directly off the grid.
    fn with_waves<R>(
        &self,
        e: &Environment,
        p: &Params,
        t: f64,
        f: impl FnOnce(&[[f64; 2]]) -> R,
    ) -> R {
        match Self::grid_index(e, p, t) {
            Some(j) => {
                // The gusts of this grid point first, as they are made
                // together (a later request must find the same values).
                if e.cache.borrow().gust(t).is_none() {
                    self.gust_at(e, p, t);
                }
                f(&self.grid_at(e, p, j).wave)
            }
            None => f(&direct_wave(e, t)),
        }
    }

    /// One RK4 step's environment on the grid, in one pass: from grid point
    /// j (time t) to j + 1 (the midpoint, where the drift is taken with
    /// heading `psi`) and j + 2 (the step's end), the gust values at both
    /// and the drift at the midpoint. The same operations in the same order
    /// as advancing one half step at a time and evaluating each quantity on
    /// its own (bit-identical), but each harmonic is read once and the
    /// independent sums run side by side. Does nothing where the step is not
    /// a whole step on the grid starting at the grid's newest point (the
    /// general path then serves).
    pub(super) fn prepare_step(&self, e: &Environment, p: &Params, t: f64, h: f64, psi: f64) {
        let (tm, te) = (t + 0.5 * h, t + h);
        let (Some(j), Some(jm), Some(je)) = (
            Self::grid_index(e, p, t),
            Self::grid_index(e, p, tm),
            Self::grid_index(e, p, te),
        ) else {
            return;
        };
        {
            let g = e.grid.borrow();
            if !g.valid || g.j != j || jm != j + 1 || je != j + 2 {
                return;
            }
        }
        let c = e.cache.borrow();
        if c.gust(tm).is_some() || c.gust(te).is_some() {
            return;
        }
        let w0 = c.gust(t);
        drop(c);
        if w0.is_none() {
            self.gust_at(e, p, t);
        }
        let mu = wrap(p.wave_dir - psi).to_degrees();
        let (dj, f, sign) = self.mu_index(mu);
        let dj1 = (dj + 1).min(self.mu_grid.len() - 1);
        self.ensure_slice(e, dj);
        let mut g = e.grid.borrow_mut();
        let GridPhasors {
            wave,
            wave_rot,
            gust,
            gust_rot,
            ..
        } = &mut *g;
        // Waves: rotate twice, the drift sums with the midpoint's phasors.
        let mut z = [[0.0f64; 2]; 3];
        {
            let cache = e.cache.borrow();
            let sl = cache.slice.as_ref().expect("slice just made");
            for (((q, r), g0), dg) in wave
                .iter_mut()
                .zip(wave_rot.iter())
                .zip(&sl.amp0)
                .zip(&sl.damp)
            {
                let [cs, sn] = cmul(*q, *r);
                for k in 0..3 {
                    let amp = g0[k] + f * dg[k];
                    z[k][0] += amp * cs;
                    z[k][1] += amp * sn;
                }
                *q = cmul([cs, sn], *r);
            }
        }
        // Gusts: rotate twice, the longitudinal and transverse sums at both
        // points (summed in the harmonics' order, as `gust_sum` does).
        let nu = e.wind.u.amp.len();
        let mut s = [-0.0f64; 4]; // u at jm, u at je, v at jm, v at je
        let amps = e.wind.u.amp.iter().chain(&e.wind.v.amp);
        for (i, ((q, r), a)) in gust.iter_mut().zip(gust_rot.iter()).zip(amps).enumerate() {
            let q1 = cmul(*q, *r);
            let q2 = cmul(q1, *r);
            let o = if i < nu { 0 } else { 2 };
            s[o] += a * q1[0];
            s[o + 1] += a * q2[0];
            *q = q2;
        }
        g.j = je;
        drop(g);
        let (gm, ge) = if p.wind_gusts {
            ([s[0], s[2]], [s[1], s[3]])
        } else {
            ([0.0; 2], [0.0; 2])
        };
        let (m0, m1) = (e.sea.drift_mean[dj], e.sea.drift_mean[dj1]);
        let mut out = [0.0; 3];
        for q in 0..3 {
            let mean = m0[q] + f * (m1[q] - m0[q]);
            out[q] = mean.signum() * (z[q][0] * z[q][0] + z[q][1] * z[q][1]);
        }
        out[1] *= sign;
        out[2] *= sign;
        let mut c = e.cache.borrow_mut();
        c.keep_gust(tm, gm);
        c.keep_gust(te, ge);
        c.drift = Some((memo_key(tm, psi, p), out));
    }

    /// First-order motions (surge, sway, yaw) and the elevation at time t.
    pub(super) fn wave_frequency(
        &self,
        e: &Environment,
        p: &Params,
        t: f64,
        psi: f64,
    ) -> ([f64; 3], f64) {
        let key = memo_key(t, psi, p);
        if let Some((k, v)) = e.cache.borrow().wave {
            if k == key {
                return v;
            }
        }
        let mu = wrap(p.wave_dir - psi).to_degrees();
        let (j, f, sign) = self.mu_index(mu);
        self.ensure_slice(e, j);
        let (mut out, zeta) = self.with_waves(e, p, t, |waves| {
            let mut out = [0.0; 3];
            let mut zeta = 0.0;
            let cache = e.cache.borrow();
            let sl = cache.slice.as_ref().expect("slice just made");
            for (((a, r0), dr), &[cs, sn]) in sl.a.iter().zip(&sl.rao0).zip(&sl.drao).zip(waves) {
                zeta += a * cs;
                for q in 0..3 {
                    // Re{a H e^{i(ωt+ε)}}, a H interpolated in direction.
                    let re = r0[2 * q] + f * dr[2 * q];
                    let im = r0[2 * q + 1] + f * dr[2 * q + 1];
                    out[q] += re * cs - im * sn;
                }
            }
            (out, zeta)
        });
        out[1] *= sign;
        out[2] *= sign;
        e.cache.borrow_mut().wave = Some((key, (out, zeta)));
        (out, zeta)
    }

    pub(super) fn mu_index(&self, mu_deg: f64) -> (usize, f64, f64) {
        let sign = if mu_deg < 0.0 { -1.0 } else { 1.0 };
        let m = mu_deg.abs();
        let g = &self.mu_grid;
        let n = g.len();
        if m >= g[n - 1] {
            return (n - 1, 0.0, sign);
        }
        let j = g.partition_point(|v| *v <= m).max(1) - 1;
        (j, (m - g[j]) / (g[j + 1] - g[j]), sign)
    }

    /// Make sure the cache holds the direction slice for grid interval j.
    pub(super) fn ensure_slice(&self, e: &Environment, j: usize) {
        let mut c = e.cache.borrow_mut();
        if c.slice.as_ref().is_some_and(|d| d.j == j) {
            return;
        }
        let j1 = (j + 1).min(self.mu_grid.len() - 1);
        let comps = &e.sea.comps;
        c.slice = Some(DirSlice {
            j,
            a: comps.iter().map(|w| w.a).collect(),
            rao0: comps.iter().map(|w| w.rao[j].map(|x| w.a * x)).collect(),
            drao: comps
                .iter()
                .map(|w| std::array::from_fn(|q| w.a * (w.rao[j1][q] - w.rao[j][q])))
                .collect(),
            amp0: comps.iter().map(|w| w.drift_amp[j]).collect(),
            damp: comps
                .iter()
                .map(|w| std::array::from_fn(|q| w.drift_amp[j1][q] - w.drift_amp[j][q]))
                .collect(),
        });
    }

    /// Slowly varying drift (Newman's approximation, O(N) envelope form):
    /// F_q = sign(Σ aᵢ² D_q,i)·|Σ aᵢ √|D_q,i| e^{iθᵢ}|², the amplitudes aᵢ√|D|
    /// interpolated linearly in direction between the grid's tables.
    pub(super) fn drift(&self, e: &Environment, t: f64, psi: f64, p: &Params) -> [f64; 3] {
        let key = memo_key(t, psi, p);
        if let Some((k, v)) = e.cache.borrow().drift {
            if k == key {
                return v;
            }
        }
        let mu = wrap(p.wave_dir - psi).to_degrees();
        let (j, f, sign) = self.mu_index(mu);
        let j1 = (j + 1).min(self.mu_grid.len() - 1);
        self.ensure_slice(e, j);
        let z = self.with_waves(e, p, t, |waves| {
            let mut z = [[0.0f64; 2]; 3];
            let cache = e.cache.borrow();
            let sl = cache.slice.as_ref().expect("slice just made");
            for ((g0, dg), &[cs, sn]) in sl.amp0.iter().zip(&sl.damp).zip(waves) {
                for q in 0..3 {
                    let amp = g0[q] + f * dg[q];
                    z[q][0] += amp * cs;
                    z[q][1] += amp * sn;
                }
            }
            z
        });
        let (m0, m1) = (e.sea.drift_mean[j], e.sea.drift_mean[j1]);
        let mut out = [0.0; 3];
        for q in 0..3 {
            let mean = m0[q] + f * (m1[q] - m0[q]);
            out[q] = mean.signum() * (z[q][0] * z[q][0] + z[q][1] * z[q][1]);
        }
        out[1] *= sign;
        out[2] *= sign;
        e.cache.borrow_mut().drift = Some((key, out));
        out
    }

    /// The state's sea with its encounter tables for `p`'s current and
    /// wave direction: the state's own when they are the ones it was made
    /// for, else a copy with the tables made anew.
    pub(super) fn sea_for<'a>(&self, e: &'a Environment, p: &Params) -> std::borrow::Cow<'a, Sea> {
        if e.sea.key == (p.current_speed, p.current_dir) && p.wave_dir == self.params.wave_dir {
            return std::borrow::Cow::Borrowed(&*e.sea);
        }
        let mut sea = (*e.sea).clone();
        self.encounter(&mut sea, p.current_speed, p.current_dir, p.wave_dir);
        std::borrow::Cow::Owned(sea)
    }

    /// The time mean of the slowly varying drift force the plant applies
    /// at heading `psi` (ship axes; N, N, N·m): Newman's approximation
    /// sign(Σ aᵢ² Dᵢ)·|Σ aᵢ √|Dᵢ| e^{iθᵢ}|² averages to sign(Σ aᵢ² Dᵢ)·Σ aᵢ² |Dᵢ|,
    /// with the drift coefficients Dᵢ at the wave direction relative to
    /// the bow and at the encounter frequencies of `p`'s current and wave
    /// direction (which may differ from the state's: the tables are made
    /// anew for them).
    pub fn mean_drift(&self, s: &State, p: &Params, psi: f64) -> [f64; 3] {
        let sea = self.sea_for(&s.env, p);
        let mu = wrap(p.wave_dir - psi).to_degrees();
        let (j, f, sign) = self.mu_index(mu);
        let j1 = (j + 1).min(self.mu_grid.len() - 1);
        let mut abs = [0.0f64; 3];
        for c in &sea.comps {
            let (g0, g1) = (&c.drift_amp[j], &c.drift_amp[j1]);
            for q in 0..3 {
                let g = g0[q] + f * (g1[q] - g0[q]);
                abs[q] += g * g;
            }
        }
        let (m0, m1) = (sea.drift_mean[j], sea.drift_mean[j1]);
        let mut out = [0.0; 3];
        for q in 0..3 {
            out[q] = (m0[q] + f * (m1[q] - m0[q])).signum() * abs[q];
        }
        out[1] *= sign;
        out[2] *= sign;
        out
    }

    /// Variance of the wave-frequency surge, sway (m²) and yaw (rad²)
    /// the plant's realised wave components give at heading `psi`:
    /// Σ ½ aᵢ² |Hᵢ|², with the RAOs at the encounter frequencies of `p`'s
    /// current and wave direction (the time-domain record's variance, up
    /// to the finite record).
    pub fn wave_motion_variance(&self, s: &State, p: &Params, psi: f64) -> [f64; 3] {
        let sea = self.sea_for(&s.env, p);
        let mu = wrap(p.wave_dir - psi).to_degrees();
        let (j, f, _) = self.mu_index(mu);
        let mut v = [0.0; 3];
        for c in &sea.comps {
            let (r0, r1) = (&c.rao[j], &c.rao[(j + 1).min(c.rao.len() - 1)]);
            for (q, vq) in v.iter_mut().enumerate() {
                let re = r0[2 * q] + f * (r1[2 * q] - r0[2 * q]);
                let im = r0[2 * q + 1] + f * (r1[2 * q + 1] - r0[2 * q + 1]);
                *vq += 0.5 * c.a * c.a * (re * re + im * im);
            }
        }
        v
    }
}

/// The gust phasors e^{i(ω t + φ)} at time t, computed directly
/// (longitudinal then transverse).
fn direct_gust(e: &Environment, t: f64) -> Vec<[f64; 2]> {
    fn h(hm: &Harmonics, t: f64) -> impl Iterator<Item = [f64; 2]> + '_ {
        hm.omega.iter().zip(&hm.phase).map(move |(w, ph)| {
            let (sn, cs) = (w * t + ph).sin_cos();
            [cs, sn]
        })
    }
    h(&e.wind.u, t).chain(h(&e.wind.v, t)).collect()
}

/// The wave phasors e^{i(ω_e (t − t0) + ε)} at time t, computed directly.
fn direct_wave(e: &Environment, t: f64) -> Vec<[f64; 2]> {
    e.sea
        .comps
        .iter()
        .map(|w| {
            let (sn, cs) = (w.we * (t - e.t0) + w.eps).sin_cos();
            [cs, sn]
        })
        .collect()
}

/// The gust values (longitudinal, transverse) of the phasors `g`: the
/// harmonics' real parts times their amplitudes, summed in order.
fn gust_sum(e: &Environment, p: &Params, g: &[[f64; 2]]) -> [f64; 2] {
    if !p.wind_gusts {
        return [0.0, 0.0];
    }
    let nu = e.wind.u.amp.len();
    let su: f64 = e
        .wind
        .u
        .amp
        .iter()
        .zip(&g[..nu])
        .map(|(a, q)| a * q[0])
        .sum();
    let sv: f64 = e
        .wind
        .v
        .amp
        .iter()
        .zip(&g[nu..])
        .map(|(a, q)| a * q[0])
        .sum();
    [su, sv]
}
