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

/// Entries of the environment cache: an RK4 step evaluates the environment
/// at three times (t, t + h/2, t + h) and the outputs at the step's end
/// reuse the last; four hold a step and the next one's start without
/// recomputing.
pub(super) const ENV_CACHE_ENTRIES: usize = 4;

/// Wave phasors and gust values at recently used times: the RK4 stage at
/// t + h is the next step's start and the output time, so each set of
/// harmonics is evaluated once per time. A pure cache: the numbers are the
/// same as recomputed ones, and it is not part of the saved FMU state.
#[derive(Clone, Debug, Default)]
pub(super) struct EnvCache {
    pub(super) entries: Vec<(u64, Vec<[f64; 2]>, [f64; 2])>,
    pub(super) next: usize,
    /// The wave tables at one pair of neighbouring directions of the grid,
    /// contiguous and premultiplied, for the sums over the components.
    pub(super) slice: Option<DirSlice>,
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

    /// Index of the cache entry for time t (computed if missing).
    pub(super) fn env_entry(&self, e: &Environment, p: &Params, t: f64) -> usize {
        let mut c = e.cache.borrow_mut();
        let key = t.to_bits();
        if let Some(i) = c.entries.iter().position(|e| e.0 == key) {
            return i;
        }
        // ENV_CACHE_ENTRIES entries, reused in turn (their buffers too: no
        // allocation per time once they exist).
        let i = if c.entries.len() < ENV_CACHE_ENTRIES {
            c.entries.push((key, Vec::new(), [0.0; 2]));
            c.entries.len() - 1
        } else {
            let i = c.next;
            c.next = (i + 1) % ENV_CACHE_ENTRIES;
            i
        };
        let mut buf = std::mem::take(&mut c.entries[i].1);
        let gust = self.phasors(e, p, t, &mut buf);
        c.entries[i] = (key, buf, gust);
        i
    }

    /// Wave phasors (cos, sin) into `wave` and the gust values at t: by
    /// rotation on the half-step grid, directly elsewhere.
    pub(super) fn phasors(
        &self,
        e: &Environment,
        p: &Params,
        t: f64,
        wave: &mut Vec<[f64; 2]>,
    ) -> [f64; 2] {
        let half = 0.5 * p.dt;
        let x = (t - e.t0) / half;
        let j = x.round();
        let on_grid = j >= 0.0 && (x - j).abs() < 1e-9;
        let gusts = |g: &[[f64; 2]]| -> [f64; 2] {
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
        };
        let direct_gust = |t: f64| -> Vec<[f64; 2]> {
            let h = |hm: &Harmonics| {
                hm.omega
                    .iter()
                    .zip(&hm.phase)
                    .map(|(w, ph)| {
                        let (sn, cs) = (w * t + ph).sin_cos();
                        [cs, sn]
                    })
                    .collect::<Vec<_>>()
            };
            let mut v = h(&e.wind.u);
            v.extend(h(&e.wind.v));
            v
        };
        let direct_wave = |t: f64| -> Vec<[f64; 2]> {
            e.sea
                .comps
                .iter()
                .map(|w| {
                    let (sn, cs) = (w.we * (t - e.t0) + w.eps).sin_cos();
                    [cs, sn]
                })
                .collect()
        };
        if !on_grid {
            let g = direct_gust(t);
            *wave = direct_wave(t);
            return gusts(&g);
        }
        let j = j as u64;
        let mut g = e.grid.borrow_mut();
        if !g.valid || j < g.j {
            let rot = |w: f64| {
                let (sn, cs) = (w * half).sin_cos();
                [cs, sn]
            };
            *g = GridPhasors {
                valid: true,
                j,
                wave: direct_wave(t),
                wave_rot: e.sea.comps.iter().map(|w| rot(w.we)).collect(),
                gust: direct_gust(t),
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
        wave.clear();
        wave.extend_from_slice(&g.wave);
        gusts(&g.gust)
    }

    /// First-order motions (surge, sway, yaw) and the elevation at time t.
    pub(super) fn wave_frequency(
        &self,
        e: &Environment,
        p: &Params,
        t: f64,
        psi: f64,
    ) -> ([f64; 3], f64) {
        let mu = wrap(p.wave_dir - psi).to_degrees();
        let (j, f, sign) = self.mu_index(mu);
        let mut out = [0.0; 3];
        let mut zeta = 0.0;
        let k = self.env_entry(e, p, t);
        self.ensure_slice(e, j);
        let cache = e.cache.borrow();
        let sl = cache.slice.as_ref().expect("slice just made");
        for (((a, r0), dr), &[cs, sn]) in
            sl.a.iter()
                .zip(&sl.rao0)
                .zip(&sl.drao)
                .zip(&cache.entries[k].1)
        {
            zeta += a * cs;
            for q in 0..3 {
                // Re{a H e^{i(ωt+ε)}}, a H interpolated in direction.
                let re = r0[2 * q] + f * dr[2 * q];
                let im = r0[2 * q + 1] + f * dr[2 * q + 1];
                out[q] += re * cs - im * sn;
            }
        }
        out[1] *= sign;
        out[2] *= sign;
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
        let mu = wrap(p.wave_dir - psi).to_degrees();
        let (j, f, sign) = self.mu_index(mu);
        let j1 = (j + 1).min(self.mu_grid.len() - 1);
        let mut z = [[0.0f64; 2]; 3];
        let k = self.env_entry(e, p, t);
        self.ensure_slice(e, j);
        let cache = e.cache.borrow();
        let sl = cache.slice.as_ref().expect("slice just made");
        for ((g0, dg), &[cs, sn]) in sl.amp0.iter().zip(&sl.damp).zip(&cache.entries[k].1) {
            for q in 0..3 {
                let amp = g0[q] + f * dg[q];
                z[q][0] += amp * cs;
                z[q][1] += amp * sn;
            }
        }
        let (m0, m1) = (e.sea.drift_mean[j], e.sea.drift_mean[j1]);
        let mut out = [0.0; 3];
        for q in 0..3 {
            let mean = m0[q] + f * (m1[q] - m0[q]);
            out[q] = mean.signum() * (z[q][0] * z[q][0] + z[q][1] * z[q][1]);
        }
        out[1] *= sign;
        out[2] *= sign;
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
