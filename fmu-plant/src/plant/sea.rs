//! The sea: the random long-crested wave components, their encounter
//! tables for the current, the phasors advanced from step midpoint to step
//! midpoint, the wave-frequency motions and the slowly varying drift
//! (Newman's approximation).

use super::lanes::{dot, dot_interp2x3, dot_interp_alternating, rotate, rotate_dot};
use super::*;

/// The vessel's tables as the encounter frequencies are looked up in them:
/// the grids of the RAO and drift tables' frequencies, and the drift
/// coefficients interpolated in direction onto the RAO tables' directions
/// (`drift_on_mu[q][j][i]`: quantity q, RAO direction j, drift frequency i;
/// the same for every wave component, so made once).
pub(super) struct EncounterTables {
    pub(super) rao_omega: dp_math::Grid,
    pub(super) drift_omega: dp_math::Grid,
    pub(super) drift_on_mu: [Vec<Vec<f64>>; 3],
}

impl EncounterTables {
    pub(super) fn new(v: &Vessel, mu_grid: &[f64]) -> EncounterTables {
        let d = &v.drift;
        let on_mu = |tab: &Vec<Vec<f64>>, shape: Option<fn(f64) -> f64>| -> Vec<Vec<f64>> {
            mu_grid
                .iter()
                .map(|mu| {
                    tab.iter()
                        .map(|row| match shape {
                            Some(w) => interp_shaped(&d.mu_deg, row, *mu, w),
                            None => interp(&d.mu_deg, row, *mu),
                        })
                        .collect()
                })
                .collect()
        };
        let cos2: fn(f64) -> f64 = |mu| mu.to_radians().cos().powi(2);
        let sin2: fn(f64) -> f64 = |mu| mu.to_radians().sin().powi(2);
        EncounterTables {
            rao_omega: dp_math::Grid::new(&v.motion_rao.omega),
            drift_omega: dp_math::Grid::new(&d.omega),
            drift_on_mu: [
                on_mu(&d.surge, Some(cos2)),
                on_mu(&d.sway, Some(sin2)),
                on_mu(&d.yaw, None),
            ],
        }
    }
}

/// A drift table's row interpolated in direction with the short-wave shape
/// of its component: D(μ) = w(μ)·S(μ), S = D/w interpolated linearly, so
/// between the table's directions the coefficient follows the wall-sided
/// body's angular law (surge cos²μ, sway sin²μ: Faltinsen 1990, 5.2, the
/// mean force of a reflected wave on a face goes as the square of the sine
/// of the angle between the wave and the face). Plain linear interpolation
/// on a 30° grid gives 0.5·D(150°) at 165° where the law gives 0.27·D(150°):
/// above the sway's full-reflection bound near head seas. Where the weight
/// vanishes (sway at 0° and 180°, surge at 90°) S takes its value at the
/// neighbouring direction; a row with a nonzero value there (no such shape)
/// is interpolated linearly. The table's own values are kept at its
/// directions.
fn interp_shaped(mu_deg: &[f64], row: &[f64], mu: f64, w: fn(f64) -> f64) -> f64 {
    const ZERO: f64 = 1e-9;
    let wt: Vec<f64> = mu_deg.iter().map(|m| w(*m)).collect();
    let weighted = |i: usize| wt[i] >= ZERO;
    if (0..wt.len()).any(|i| !weighted(i) && row[i] != 0.0) {
        return interp(mu_deg, row, mu);
    }
    let s: Vec<f64> = (0..wt.len())
        .map(|i| {
            // Where the weight vanishes, the nearer neighbour's (the one on
            // mu's side when there are two).
            let k = if weighted(i) {
                Some(i)
            } else {
                let left = (0..i).rev().find(|&k| weighted(k));
                let right = (i + 1..wt.len()).find(|&k| weighted(k));
                match (left, right) {
                    (Some(l), Some(r)) => Some(if mu < mu_deg[i] { l } else { r }),
                    (l, r) => l.or(r),
                }
            };
            k.map_or(0.0, |k| row[k] / wt[k])
        })
        .collect();
    w(mu) * interp(mu_deg, &s, mu)
}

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

/// Entries of the environment cache: an RK4 step takes the gusts at its
/// midpoint, the outputs at its end; four hold two steps.
pub(super) const ENV_CACHE_ENTRIES: usize = 4;

/// Gust values at recently used times, the last drift and wave-frequency
/// evaluations, and the phasors at the end of the newest step (made from
/// its midpoint's when the outputs or an acoustic fix ask for that instant):
/// the acoustic fix and the outputs ask for the wave-frequency motions of
/// the same instant, so each is evaluated once per time. A pure cache: the
/// numbers are the same as recomputed ones, and it is not part of the saved
/// FMU state. (The phasors at the midpoints are the grid's, which holds them
/// at its newest point.)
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
    /// The wave phasors half a step past the grid's midpoint `.0` (made at
    /// most once per step, in place: no allocation).
    pub(super) end_wave: (Option<u64>, Phasors),
    /// Scratch for the gust phasors half a step past a midpoint.
    pub(super) end_gust: Phasors,
}

impl EnvCache {
    /// Forget everything (the sea's tables or the wind changed).
    pub(super) fn clear(&mut self) {
        self.entries.clear();
        self.next = 0;
        self.slice = None;
        self.drift = None;
        self.wave = None;
        self.end_wave.0 = None;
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

/// A wave direction relative to the bow on the tables' direction grid:
/// between grid directions j and j1 (= j + 1, or j at the grid's end), at
/// fraction f; sign −1 for waves from port (the tables' starboard values
/// mirrored: sway and yaw change sign).
#[derive(Clone, Copy, Debug)]
pub(super) struct DirIndex {
    pub(super) j: usize,
    pub(super) j1: usize,
    pub(super) f: f64,
    pub(super) sign: f64,
}

/// The wave components' tables at directions j and j + 1 of the grid, laid
/// out contiguously, one array per quantity: a·H at j and a·(H_{j+1} − H_j)
/// for the motions (re, im of surge, sway, yaw), a√|D| at j and its
/// difference for the drift (surge, sway, yaw). Rebuilt when the ship turns
/// into another grid interval (rarely: the grid is 15° wide) or the sea's
/// tables change; derived data, not part of the saved state.
#[derive(Clone, Debug)]
pub(super) struct DirSlice {
    pub(super) j: usize,
    pub(super) a: Vec<f64>,
    pub(super) rao0: [Vec<f64>; 6],
    pub(super) drao: [Vec<f64>; 6],
    pub(super) amp0: [Vec<f64>; 3],
    pub(super) damp: [Vec<f64>; 3],
}

/// Unit phasors e^{iθ} as two arrays (cos θ, sin θ), so that rotating them
/// and summing over them run on vectors.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub(super) struct Phasors {
    pub(super) re: Vec<f64>,
    pub(super) im: Vec<f64>,
}

impl Phasors {
    /// e^{iθ} for each angle.
    fn of_angles(angles: impl Iterator<Item = f64>) -> Phasors {
        let (re, im) = angles
            .map(|x| {
                let (sn, cs) = x.sin_cos();
                (cs, sn)
            })
            .unzip();
        Phasors { re, im }
    }

    pub(super) fn len(&self) -> usize {
        self.re.len()
    }

    /// Multiply each phasor by the one of `by` (the complex product
    /// (c + is)(r + iq) = (cr − sq) + i(cq + sr)).
    fn rotate(&mut self, by: &Phasors) {
        rotate(&mut self.re, &mut self.im, &by.re, &by.im);
    }

    /// Become a copy of `from` (reusing this one's storage).
    fn copy_from(&mut self, from: &Phasors) {
        self.re.clear();
        self.re.extend_from_slice(&from.re);
        self.im.clear();
        self.im.extend_from_slice(&from.im);
    }
}

/// Wave and gust phasors on the grid of the internal steps' midpoints
/// t0 + (m + ½)·dt, advanced by rotation (one complex multiplication per
/// harmonic and step instead of a sine and a cosine), where the drift and the
/// gusts of an RK4 step are taken; a step's end (an output time) is half a
/// step further, made on demand by the half-step rotation. Part of the
/// state: the numbers depend on the grid points passed, which are the same
/// whatever the communication steps.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub(super) struct GridPhasors {
    pub(super) valid: bool,
    /// The midpoint the phasors are at.
    pub(super) m: u64,
    /// e^{i(ω_e t + ε)} per wave component.
    pub(super) wave: Phasors,
    /// e^{iω_e dt}, and e^{iω_e dt/2} for a step's end.
    pub(super) wave_rot: Phasors,
    pub(super) wave_half: Phasors,
    /// e^{i(ω t + φ)} per gust harmonic, longitudinal then transverse.
    pub(super) gust: Phasors,
    /// e^{iω dt}, and e^{iω dt/2} for a step's end.
    pub(super) gust_rot: Phasors,
    pub(super) gust_half: Phasors,
}

/// Where a time lies on the midpoint grid.
#[derive(Clone, Copy, Debug, PartialEq)]
enum OnGrid {
    /// At midpoint m.
    Mid(u64),
    /// At the end of the step whose midpoint is m (half a step later).
    End(u64),
    /// Elsewhere (a shorter step's times, the start).
    Off,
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
        let enc = &self.encounter_tabs;
        let nmu = self.mu_grid.len();
        let mut mean = vec![[0.0f64; 3]; nmu];
        for c in sea.comps.iter_mut() {
            // The ship moves through the water at −V_c: ω_e = ω + k V_c cos(ψ_wa − ψ_c).
            c.we = c.w + c.k * vc * (dir_w - dir_c).cos();
            let we = c.we.max(1e-3);
            // Finite depth: the tables are deep-water values (see depth_factors).
            let (motion_f, drift_f) = depth_factors(c.k, self.params.water_depth);
            // The frequency's place on each table's grid, once per component.
            let at = enc.rao_omega.place(we);
            c.rao = (0..nmu)
                .map(|j| {
                    let mut o = [0.0; 6];
                    let tabs = [
                        (&r.surge_amp, &r.surge_phase_deg),
                        (&r.sway_amp, &r.sway_phase_deg),
                        (&r.yaw_amp, &r.yaw_phase_deg),
                    ];
                    for (q, (amp, ph)) in tabs.iter().enumerate() {
                        let am = at.of(|i| amp[i][j]);
                        let pr = at.of(|i| ph[i][j]).to_radians();
                        o[2 * q] = motion_f * am * pr.cos();
                        o[2 * q + 1] = motion_f * am * pr.sin();
                    }
                    o
                })
                .collect();
            let at = enc.drift_omega.place(we);
            let wmin = d.omega[0];
            let coef: Vec<[f64; 3]> = (0..nmu)
                .map(|j| {
                    std::array::from_fn(|q| {
                        // The drift table in direction on the RAO grid, then in frequency.
                        let col = &enc.drift_on_mu[q][j];
                        drift_f
                            * if we < wmin {
                                col[0] * (we / wmin).powi(4)
                            } else {
                                at.of(|i| col[i])
                            }
                    })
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

    /// Where time t lies on the midpoint grid t0 + (m + ½)·dt.
    fn on_grid(e: &Environment, p: &Params, t: f64) -> OnGrid {
        let x = (t - e.t0) / p.dt;
        let whole = |y: f64| {
            let j = y.round();
            (j >= 0.0 && (y - j).abs() < 1e-9).then_some(j as u64)
        };
        if let Some(m) = whole(x - 0.5) {
            OnGrid::Mid(m)
        } else if let Some(m) = whole(x - 1.0) {
            OnGrid::End(m)
        } else {
            OnGrid::Off
        }
    }

    /// The grid's phasors at midpoint m: advanced by rotation from an
    /// earlier point, made directly where the grid is invalid or already
    /// past m (a pure restart: the numbers then follow from m alone).
    fn grid_at<'a>(
        &self,
        e: &'a Environment,
        p: &Params,
        m: u64,
    ) -> std::cell::RefMut<'a, GridPhasors> {
        self.grid_at_gusts(e, p, m).0
    }

    /// [`Plant::grid_at`], and the gust values at m when the last step to m
    /// was a rotation (the gust sums then come in the same pass, as
    /// [`gust_sum`] would give them).
    fn grid_at_gusts<'a>(
        &self,
        e: &'a Environment,
        p: &Params,
        m: u64,
    ) -> (std::cell::RefMut<'a, GridPhasors>, Option<[f64; 2]>) {
        let mut g = e.grid.borrow_mut();
        let mut sums = None;
        if !g.valid || g.m != m {
            // The end-of-step phasors made from an earlier point are stale.
            e.cache.borrow_mut().end_wave.0 = None;
        }
        if !g.valid || m < g.m {
            let t = e.t0 + (m as f64 + 0.5) * p.dt;
            let w = &e.wind;
            let rot = |scale: f64| {
                (
                    Phasors::of_angles(e.sea.comps.iter().map(|c| c.we * scale)),
                    Phasors::of_angles(w.u.omega.iter().chain(&w.v.omega).map(|x| x * scale)),
                )
            };
            let ((wave_rot, gust_rot), (wave_half, gust_half)) = (rot(p.dt), rot(0.5 * p.dt));
            *g = GridPhasors {
                valid: true,
                m,
                wave: direct_wave(e, t),
                wave_rot,
                wave_half,
                gust: direct_gust(e, t),
                gust_rot,
                gust_half,
            };
        }
        while g.m < m {
            let last = g.m + 1 == m;
            let GridPhasors {
                wave,
                wave_rot,
                gust,
                gust_rot,
                ..
            } = &mut *g;
            wave.rotate(wave_rot);
            if last && p.wind_gusts {
                sums = Some(rotate_gust_sums(e, gust, gust_rot));
            } else {
                gust.rotate(gust_rot);
            }
            g.m += 1;
        }
        (g, sums)
    }

    /// The gust values (longitudinal, transverse; m/s) at time t: cached,
    /// from the midpoint grid (at a midpoint, or half a step past the newest
    /// one), or directly off it.
    pub(super) fn gust_at(&self, e: &Environment, p: &Params, t: f64) -> [f64; 2] {
        if !p.wind_gusts {
            return [0.0, 0.0];
        }
        if let Some(g) = e.cache.borrow().gust(t) {
            return g;
        }
        let g = match Self::on_grid(e, p, t) {
            OnGrid::Mid(m) => match self.grid_at_gusts(e, p, m) {
                (_, Some(sums)) => sums,
                (g, None) => gust_sum(e, &g.gust),
            },
            OnGrid::End(m) if self.grid_is_at(e, m) => {
                let g = e.grid.borrow();
                let mut c = e.cache.borrow_mut();
                c.end_gust.copy_from(&g.gust);
                rotate_gust_sums(e, &mut c.end_gust, &g.gust_half)
            }
            _ => gust_sum(e, &direct_gust(e, t)),
        };
        e.cache.borrow_mut().keep_gust(t, g);
        g
    }

    /// Whether the grid holds the phasors of midpoint m.
    fn grid_is_at(&self, e: &Environment, m: u64) -> bool {
        let g = e.grid.borrow();
        g.valid && g.m == m
    }

    /// `f` of the wave phasors (cos, sin) at time t: the grid's at a
    /// midpoint, half a step past the newest midpoint from it, made
    /// directly elsewhere.
    fn with_waves<R>(
        &self,
        e: &Environment,
        p: &Params,
        t: f64,
        f: impl FnOnce(&Phasors) -> R,
    ) -> R {
        match Self::on_grid(e, p, t) {
            OnGrid::Mid(m) => {
                // The gusts of this grid point first, as they are made
                // together (a later request must find the same values).
                if e.cache.borrow().gust(t).is_none() {
                    self.gust_at(e, p, t);
                }
                f(&self.grid_at(e, p, m).wave)
            }
            OnGrid::End(m) if self.grid_is_at(e, m) => {
                {
                    let mut c = e.cache.borrow_mut();
                    if c.end_wave.0 != Some(m) {
                        let g = e.grid.borrow();
                        c.end_wave.1.copy_from(&g.wave);
                        c.end_wave.1.rotate(&g.wave_half);
                        c.end_wave.0 = Some(m);
                    }
                }
                f(&e.cache.borrow().end_wave.1)
            }
            _ => f(&direct_wave(e, t)),
        }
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
        let d = self.dir_index(p, psi);
        let f = d.f;
        let (mut out, zeta) = self.over_components(e, p, t, &d, |sl, w| {
            // Re{a H e^{i(ωt+ε)}} summed, a H interpolated in direction:
            // Σ Re(aH)·cos − Σ Im(aH)·sin per motion, in one pass.
            let s = dot_interp_alternating(slices(&sl.rao0), slices(&sl.drao), f, &w.re, &w.im);
            let motion = |q: usize| s[2 * q] - s[2 * q + 1];
            ([motion(0), motion(1), motion(2)], dot(&sl.a, &w.re))
        });
        out[1] *= d.sign;
        out[2] *= d.sign;
        e.cache.borrow_mut().wave = Some((key, (out, zeta)));
        (out, zeta)
    }

    /// Where the waves come from relative to the bow (wave direction less
    /// heading `psi`) on the tables' direction grid, which covers 0–180°
    /// (waves from port mirror those from starboard).
    fn dir_index(&self, p: &Params, psi: f64) -> DirIndex {
        let mu_deg = wrap(p.wave_dir - psi).to_degrees();
        let sign = if mu_deg < 0.0 { -1.0 } else { 1.0 };
        let m = mu_deg.abs();
        let g = &self.mu_grid;
        let n = g.len();
        if m >= g[n - 1] {
            return DirIndex {
                j: n - 1,
                j1: n - 1,
                f: 0.0,
                sign,
            };
        }
        let j = g.partition_point(|v| *v <= m).max(1) - 1;
        let f = (m - g[j]) / (g[j + 1] - g[j]);
        DirIndex {
            j,
            j1: (j + 1).min(n - 1),
            f,
            sign,
        }
    }

    /// `f` of the direction slice for heading `psi` and the wave phasors at
    /// time t (the sums over the components of the drift and the motions).
    fn over_components<R>(
        &self,
        e: &Environment,
        p: &Params,
        t: f64,
        d: &DirIndex,
        f: impl FnOnce(&DirSlice, &Phasors) -> R,
    ) -> R {
        self.ensure_slice(e, d.j);
        self.with_waves(e, p, t, |w| {
            let cache = e.cache.borrow();
            f(cache.slice.as_ref().expect("slice just made"), w)
        })
    }

    /// Make sure the cache holds the direction slice for grid interval j
    /// (refilled in place when the ship turns into another interval: no
    /// allocation once made).
    fn ensure_slice(&self, e: &Environment, j: usize) {
        let mut c = e.cache.borrow_mut();
        if c.slice.as_ref().is_some_and(|d| d.j == j) {
            return;
        }
        let j1 = (j + 1).min(self.mu_grid.len() - 1);
        let comps = &e.sea.comps;
        let sl = c.slice.get_or_insert_with(|| DirSlice {
            j,
            a: vec![],
            rao0: Default::default(),
            drao: Default::default(),
            amp0: Default::default(),
            damp: Default::default(),
        });
        sl.j = j;
        let fill = |v: &mut Vec<f64>, f: &dyn Fn(&WaveComp) -> f64| {
            v.clear();
            v.extend(comps.iter().map(f));
        };
        fill(&mut sl.a, &|w| w.a);
        for q in 0..6 {
            fill(&mut sl.rao0[q], &|w| w.a * w.rao[j][q]);
            fill(&mut sl.drao[q], &|w| w.a * (w.rao[j1][q] - w.rao[j][q]));
        }
        for q in 0..3 {
            fill(&mut sl.amp0[q], &|w| w.drift_amp[j][q]);
            fill(&mut sl.damp[q], &|w| w.drift_amp[j1][q] - w.drift_amp[j][q]);
        }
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
        let d = self.dir_index(p, psi);
        let z = self.over_components(e, p, t, &d, |sl, w| drift_sums(sl, w, d.f));
        let out = drift_force(e, z, &d);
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
        let DirIndex { j, j1, f, sign } = self.dir_index(p, psi);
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
        let DirIndex { j, j1, f, .. } = self.dir_index(p, psi);
        let mut v = [0.0; 3];
        for c in &sea.comps {
            let (r0, r1) = (&c.rao[j], &c.rao[j1]);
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
fn direct_gust(e: &Environment, t: f64) -> Phasors {
    let w = &e.wind;
    let h = |hm: &Harmonics| -> Vec<f64> {
        hm.omega
            .iter()
            .zip(&hm.phase)
            .map(|(x, ph)| x * t + ph)
            .collect()
    };
    let mut angles = h(&w.u);
    angles.extend(h(&w.v));
    Phasors::of_angles(angles.into_iter())
}

/// The wave phasors e^{i(ω_e (t − t0) + ε)} at time t, computed directly.
fn direct_wave(e: &Environment, t: f64) -> Phasors {
    Phasors::of_angles(e.sea.comps.iter().map(|w| w.we * (t - e.t0) + w.eps))
}

/// Rotate the gust phasors `g` by `rot` and give the gust values of the
/// rotated ones (as [`gust_sum`] would), in one pass.
fn rotate_gust_sums(e: &Environment, g: &mut Phasors, rot: &Phasors) -> [f64; 2] {
    let nu = e.wind.u.amp.len();
    let (ur, vr) = g.re.split_at_mut(nu);
    let (ui, vi) = g.im.split_at_mut(nu);
    let (urr, vrr) = rot.re.split_at(nu);
    let (uri, vri) = rot.im.split_at(nu);
    [
        rotate_dot(ur, ui, urr, uri, &e.wind.u.amp),
        rotate_dot(vr, vi, vrr, vri, &e.wind.v.amp),
    ]
}

/// The gust values (longitudinal, transverse) of the phasors `g`: the
/// harmonics' real parts times their amplitudes, summed by lanes.
fn gust_sum(e: &Environment, g: &Phasors) -> [f64; 2] {
    let nu = e.wind.u.amp.len();
    [
        dot(&e.wind.u.amp, &g.re[..nu]),
        dot(&e.wind.v.amp, &g.re[nu..]),
    ]
}

/// Newman's envelope sums Σ aᵢ√|D_q,i| e^{iθᵢ} (surge, sway, yaw; re, im),
/// the amplitudes interpolated at fraction `f` of the slice's interval.
fn drift_sums(sl: &DirSlice, w: &Phasors, f: f64) -> [[f64; 2]; 3] {
    dot_interp2x3(slices(&sl.amp0), slices(&sl.damp), f, &w.re, &w.im)
}

/// The tables of a slice as slices.
fn slices<const N: usize>(v: &[Vec<f64>; N]) -> [&[f64]; N] {
    std::array::from_fn(|i| &v[i][..])
}

/// The slowly varying drift force from the envelope sums `z`:
/// sign(Σ a²D)·|z|², the sign from the direction grid's means at d.j, d.j1
/// interpolated at d.f; sway and yaw mirrored by d.sign (waves from port).
fn drift_force(e: &Environment, z: [[f64; 2]; 3], d: &DirIndex) -> [f64; 3] {
    let DirIndex { j, j1, f, sign } = *d;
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
