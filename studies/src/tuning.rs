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
//! and τ_d × 1.25. The data set's previous default is ω_n 0.03 rad/s in
//! both axes with c = 1.5.

use crate::loop_analysis::Channel;
use dp_master::scenario::ValueSpec;
use std::path::Path;

/// The margins a candidate must keep (phase margin per zone, deg) and be
/// stable in every zone.
#[derive(Clone, Copy, Debug)]
pub struct Required {
    /// Zones A and B.
    pub phase_ab: f64,
    /// Zone C (the fast-recovery zone, far from the set point).
    pub phase_c: f64,
}

impl Default for Required {
    /// 30° in zones A and B, where the ship spends its time; 20° in zone C,
    /// which it enters only in large excursions and leaves again.
    fn default() -> Self {
        Required {
            phase_ab: 30.0,
            phase_c: 20.0,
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
    /// Within the required margins.
    pub feasible: bool,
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

    /// The controller's previous default tuning (before the search chose
    /// the present one; `scenarios/storm-previous-tuning.toml`).
    pub fn is_previous_default(&self) -> bool {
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
            let phase: Vec<(char, char, f64)> = crate::loop_analysis::analyse(&m)
                .iter()
                .filter(|k| k.channel != Channel::Psi)
                .map(|k| {
                    let axis = if k.channel == Channel::X { 'x' } else { 'y' };
                    let pm = if k.margins.stable {
                        k.margins.phase_margin
                    } else {
                        f64::NAN
                    };
                    (axis, k.zone, pm)
                })
                .collect();
            let feasible = phase.iter().all(|(_, z, pm)| {
                let need = if *z == 'C' { req.phase_c } else { req.phase_ab };
                !pm.is_nan() && *pm >= need
            });
            Ok(Candidate {
                wx,
                wy,
                zone_c: c,
                set,
                phase,
                feasible,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The previous default's point of the grid reproduces its gains
    /// (scenarios/storm-previous-tuning.toml: x k_a 15282, ti_a 333.333,
    /// td_a 53.3333, td_b 66.6667, k_c 22923) on the Pelican's surge mass
    /// 16.98e6 kg.
    #[test]
    fn the_previous_default_point_gives_its_gains() {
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
