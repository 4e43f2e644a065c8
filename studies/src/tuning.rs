//! The position loop's tuning chosen by design (the paper's section 2.5.1
//! meant the simulation for it): candidates on a grid of surge and sway
//! bandwidths and the zone-C gain ratio, each with its loop-analysis
//! margins; those within the stated margins are run in the storm, the best
//! is confirmed on seeds not used to choose it.
//!
//! A candidate's gains follow the pole placement the controller's data set
//! documents (`controller.toml`, [pid]): on the low-frequency mass M of the
//! axis (rigid body plus added mass of the plant's data), K = M ω_n²,
//! τ_d = 2ζ/ω_n with ζ 0.8, τ_i = 10/ω_n; zone B τ_d × 1.25; zone C K × c
//! and τ_d × 1.25. The data set's default is ω_n 0.03 rad/s in both axes
//! with c = 1.5.

use crate::loop_analysis::Channel;
use dp_master::scenario::ValueSpec;
use std::path::Path;

/// The margins a candidate must keep in every zone of surge and sway:
/// phase margin (deg) and upper gain margin (factor), and stable.
#[derive(Clone, Copy, Debug)]
pub struct Required {
    /// Phase margin in zones A and B.
    pub phase_ab: f64,
    /// Phase margin in zone C (the fast-recovery zone, far from the set point).
    pub phase_c: f64,
    /// Upper gain margin in zones A and B.
    pub gain_ab: f64,
    /// Upper gain margin in zone C.
    pub gain_c: f64,
}

impl Default for Required {
    /// A control engineer's usual minima, the loop analysis test's: 30°
    /// and × 2 in zones A and B, where the ship spends its time; 20° and
    /// × 1.4 in zone C, which it enters only in large excursions and
    /// leaves again.
    fn default() -> Self {
        Required {
            phase_ab: 30.0,
            phase_c: 20.0,
            gain_ab: 2.0,
            gain_c: 1.4,
        }
    }
}

/// One tuning.
#[derive(Clone, Debug)]
pub struct Candidate {
    /// Surge bandwidth ω_n, rad/s.
    pub wx: f64,
    /// Sway bandwidth ω_n, rad/s.
    pub wy: f64,
    /// Zone-C gain over zone A's.
    pub zone_c: f64,
    /// The controller values of a run.
    pub set: Vec<(String, ValueSpec)>,
    /// Phase margin per (axis x/y, zone A/B/C), deg (NaN: unstable).
    pub phase: Vec<(char, char, f64)>,
    /// Upper gain margin per (axis, zone) (NaN: unstable or none).
    pub gain: Vec<(char, char, f64)>,
    /// Within the required margins.
    pub feasible: bool,
    /// Within the required phase margins (the gain margins waived): what
    /// the search would choose without them, run to show what they cost.
    pub phase_only: bool,
}

impl Candidate {
    /// The smallest phase margin over axes and zones (deg).
    pub fn min_phase(&self) -> f64 {
        self.phase
            .iter()
            .map(|p| if p.2.is_nan() { f64::NEG_INFINITY } else { p.2 })
            .fold(f64::INFINITY, f64::min)
    }

    /// The label the report prints.
    pub fn label(&self) -> String {
        format!(
            "ω_x {:.4}, ω_y {:.4}, zone C × {}",
            self.wx, self.wy, self.zone_c
        )
    }

    /// The controller data set's default tuning.
    pub fn is_default(&self) -> bool {
        (self.wx - 0.03).abs() < 1e-9 && (self.wy - 0.03).abs() < 1e-9 && self.zone_c == 1.5
    }
}

/// The grid searched: surge ω_n 0.030–0.045, sway 0.030–0.0375 rad/s,
/// zone-C gain ratio 1, 1.25, 1.5.
pub fn grid() -> Vec<(f64, f64, f64)> {
    let mut g = Vec::new();
    for wx in [0.03, 0.0325, 0.035, 0.0375, 0.04, 0.045] {
        for wy in [0.03, 0.0375] {
            for c in [1.0, 1.25, 1.5] {
                g.push((wx, wy, c));
            }
        }
    }
    g
}

/// The controller values of a tuning on the plant's low-frequency masses
/// (`mx`, `my`: kg).
pub fn gains(mx: f64, my: f64, wx: f64, wy: f64, c: f64) -> Vec<(String, ValueSpec)> {
    let mut v = Vec::new();
    for (axis, m, w) in [("x", mx, wx), ("y", my, wy)] {
        let k = m * w * w;
        let td = 2.0 * 0.8 / w;
        for (name, x) in [
            ("k_a", k),
            ("ti_a", 10.0 / w),
            ("td_a", td),
            ("td_b", 1.25 * td),
            ("k_c", c * k),
            ("td_c", 1.25 * td),
        ] {
            v.push((
                format!("controller.pid.{axis}.{name}"),
                ValueSpec::Num(x, None),
            ));
        }
    }
    v
}

/// The candidates of the grid for `scenario`, each with its margins from
/// the loop analysis in the scenario's mean weather.
pub fn candidates(scenario: &Path, req: Required) -> Result<Vec<Candidate>, String> {
    let over = |set: &[(String, ValueSpec)]| {
        let mut o = set.to_vec();
        o.push(("plant.env.wind_gusts".into(), ValueSpec::Bool(false)));
        o
    };
    let m0 = crate::models::from_scenario(scenario, &over(&[]), "plant", "controller")?;
    let mm = m0.plant.mass_matrix();
    let (mx, my) = (mm[0][0], mm[1][1]);
    grid()
        .into_iter()
        .map(|(wx, wy, c)| {
            let set = gains(mx, my, wx, wy, c);
            let m = crate::models::from_scenario(scenario, &over(&set), "plant", "controller")?;
            let loops: Vec<_> = crate::loop_analysis::analyse(&m)?
                .into_iter()
                .filter(|k| k.channel != Channel::Psi)
                .collect();
            let axis =
                |k: &crate::loop_analysis::Case| if k.channel == Channel::X { 'x' } else { 'y' };
            let phase: Vec<(char, char, f64)> = loops
                .iter()
                .map(|k| {
                    let pm = if k.margins.stable {
                        k.margins.phase_margin
                    } else {
                        f64::NAN
                    };
                    (axis(k), k.zone, pm)
                })
                .collect();
            let gain: Vec<(char, char, f64)> = loops
                .iter()
                .map(|k| {
                    let gm = match (k.margins.stable, k.margins.gain_up) {
                        (true, Some((g, _))) => g,
                        _ => f64::NAN,
                    };
                    (axis(k), k.zone, gm)
                })
                .collect();
            let c_zone = |z: char, c: f64, ab: f64| if z == 'C' { c } else { ab };
            let phase_only = phase
                .iter()
                .all(|(_, z, pm)| !pm.is_nan() && *pm >= c_zone(*z, req.phase_c, req.phase_ab));
            let feasible = phase_only
                && gain
                    .iter()
                    .all(|(_, z, gm)| !gm.is_nan() && *gm >= c_zone(*z, req.gain_c, req.gain_ab));
            Ok(Candidate {
                wx,
                wy,
                zone_c: c,
                set,
                phase,
                gain,
                feasible,
                phase_only,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The default's point of the grid reproduces the data set's gains
    /// (controller.toml [pid.x]: k_a 15282, ti_a 333.333, td_a 53.3333,
    /// td_b 66.6667, k_c 22923) on the Pelican's surge mass 16.98e6 kg.
    #[test]
    fn the_default_point_gives_the_data_sets_gains() {
        let g = gains(15.6e6 + 1.38e6, 15.6e6 + 1.43e7, 0.03, 0.03, 1.5);
        let get = |n: &str| match g.iter().find(|(k, _)| k == n).map(|(_, v)| v) {
            Some(ValueSpec::Num(x, None)) => *x,
            _ => panic!("{n}"),
        };
        for (n, want) in [
            ("controller.pid.x.k_a", 15282.0),
            ("controller.pid.x.ti_a", 333.333),
            ("controller.pid.x.td_a", 53.3333),
            ("controller.pid.x.td_b", 66.6667),
            ("controller.pid.x.k_c", 22923.0),
            ("controller.pid.y.k_a", 26910.0),
            ("controller.pid.y.k_c", 40365.0),
        ] {
            let got = get(n);
            assert!((got / want - 1.0).abs() < 1e-4, "{n}: {got} vs {want}");
        }
        assert!(grid().contains(&(0.03, 0.03, 1.5)));
    }
}
