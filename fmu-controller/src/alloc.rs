//! Thrust allocation (paper 2.5.4) and heading priority (2.5.3): surge
//! demand split evenly over the propellers; bow and stern groups share sway
//! and yaw so that a lateral demand makes no moment and a moment demand no
//! lateral force; failed units' shares go to the rest of their group.

use crate::data::UNITS;
use crate::data::{Group, Unit};

/// Result of an allocation.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Allocation {
    /// Thrust per unit, N.
    pub thrust: [f64; UNITS],
    /// Achieved force and moment (X, Y, N) with these thrusts.
    pub achieved: [f64; 3],
    /// A group saturated: propellers, bow, stern.
    pub saturated: [bool; 3],
    /// Heading priority changed the solution.
    pub heading_priority: bool,
}

/// The available units of a group (indices, in order), without a heap
/// allocation per sample.
struct Members {
    idx: [usize; UNITS],
    n: usize,
}

impl Members {
    fn as_slice(&self) -> &[usize] {
        &self.idx[..self.n]
    }
}

fn group_stats(units: &[Unit], avail: &[bool; UNITS], g: Group) -> (Members, f64, f64, f64) {
    let mut m = Members {
        idx: [0; UNITS],
        n: 0,
    };
    for i in (0..UNITS).filter(|i| units[*i].group == g && avail[*i]) {
        m.idx[m.n] = i;
        m.n += 1;
    }
    let idx = m.as_slice();
    if idx.is_empty() {
        return (m, 0.0, 0.0, 0.0);
    }
    let n = idx.len() as f64;
    let xbar = idx.iter().map(|i| units[*i].x).sum::<f64>() / n;
    // Equal shares: the group's limit is n times its weakest unit's.
    let fwd = n * idx
        .iter()
        .map(|i| units[*i].max_thrust)
        .fold(f64::INFINITY, f64::min);
    let rev = n * idx
        .iter()
        .map(|i| units[*i].max_thrust * units[*i].reverse_ratio)
        .fold(f64::INFINITY, f64::min);
    (m, xbar, fwd, rev)
}

/// Allocate (X, Y, N) demands to the seven units.
pub fn allocate(
    units: &[Unit],
    avail: &[bool; UNITS],
    demand: [f64; 3],
    heading_priority: bool,
) -> Allocation {
    let mut out = Allocation::default();
    // Propellers: even split, clipped.
    let (pm, _, pf, pr) = group_stats(units, avail, Group::Main);
    let pi = pm.as_slice();
    let fx = demand[0].clamp(-pr, pf);
    out.saturated[0] = fx != demand[0];
    let mut prop_moment = 0.0;
    for &i in pi {
        let t = fx / pi.len() as f64;
        out.thrust[i] = t;
        prop_moment += -units[i].y * t;
    }
    // Bow and stern: F_b + F_s = Y, x_b F_b + x_s F_s = N − (propeller moment).
    let (bm, xb, bf, br) = group_stats(units, avail, Group::Bow);
    let (sm, xs, sf, sr) = group_stats(units, avail, Group::Stern);
    let (bi, si) = (bm.as_slice(), sm.as_slice());
    let y = demand[1];
    let n = demand[2] - prop_moment;
    // With one tunnel group lost, the other gives either the lateral force
    // or the moment, not both: with heading priority the moment (the
    // paper's rule, 2.5.3: position is given up to hold the heading),
    // without it the force.
    let one_group = bi.is_empty() != si.is_empty();
    let (fb, fs) = if !bi.is_empty() && !si.is_empty() {
        let fb = (n - xs * y) / (xb - xs);
        (fb, y - fb)
    } else if !bi.is_empty() {
        (if heading_priority { n / xb } else { y }, 0.0)
    } else if !si.is_empty() {
        (0.0, if heading_priority { n / xs } else { y })
    } else {
        (0.0, 0.0)
    };
    if one_group && heading_priority {
        out.heading_priority = true;
    }
    let within = |f: f64, fwd: f64, rev: f64| f <= fwd * (1.0 + 1e-12) && f >= -rev * (1.0 + 1e-12);
    let bow_ok = within(fb, bf, br);
    let stern_ok = within(fs, sf, sr);
    out.saturated[1] = !bow_ok;
    out.saturated[2] = !stern_ok;
    let (fb, fs) = if bow_ok && stern_ok {
        (fb, fs)
    } else if heading_priority && !bi.is_empty() && !si.is_empty() {
        out.heading_priority = true;
        // Keep the moment: on the line x_b F_b + x_s F_s = n, find the F_b
        // inside both limits whose lateral force is closest to the demand.
        // F_s(F_b) = (n − x_b F_b)/x_s.
        let fs_of = |b: f64| (n - xb * b) / xs;
        let (mut lo, mut hi) = (-br, bf);
        // Stern limits mapped onto F_b (x_s < 0 < x_b assumed by the layout).
        let b1 = (n - xs * (-sr)) / xb;
        let b2 = (n - xs * sf) / xb;
        lo = lo.max(b1.min(b2));
        hi = hi.min(b1.max(b2));
        if lo <= hi {
            let b = fb.clamp(lo, hi);
            (b, fs_of(b))
        } else {
            // The moment alone is beyond the groups: give the most moment.
            let s = n.signum();
            let b = if s >= 0.0 { bf } else { -br };
            let st = if s >= 0.0 { -sr } else { sf };
            (b, st)
        }
    } else {
        (fb.clamp(-br, bf), fs.clamp(-sr, sf))
    };
    for &i in bi {
        out.thrust[i] = fb / bi.len() as f64;
    }
    for &i in si {
        out.thrust[i] = fs / si.len() as f64;
    }
    for (i, u) in units.iter().enumerate() {
        let t = out.thrust[i];
        match u.group {
            Group::Main => {
                out.achieved[0] += t;
                out.achieved[2] -= u.y * t;
            }
            _ => {
                out.achieved[1] += t;
                out.achieved[2] += u.x * t;
            }
        }
    }
    out
}

/// Pitch ratio for a thrust, from the inverse thrust–pitch relation.
pub fn pitch_for(u: &Unit, pd: &[f64], frac: &[f64], thrust: f64) -> f64 {
    let f = if thrust >= 0.0 {
        thrust / u.max_thrust
    } else {
        -thrust / (u.max_thrust * u.reverse_ratio)
    };
    let p = crate::data::interp(frac, pd, f.min(1.0)) * u.pd_max;
    (if thrust >= 0.0 { p } else { -p }).clamp(-u.pd_max, u.pd_max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::ControllerData;

    fn units() -> Vec<Unit> {
        let p = concat!(env!("CARGO_MANIFEST_DIR"), "/resources/controller.toml");
        ControllerData::load(std::path::Path::new(p)).unwrap().unit
    }

    #[test]
    fn both_tunnel_groups_give_force_and_moment_exactly() {
        let u = units();
        let a = allocate(&u, &[true; UNITS], [1e5, 2e5, 3e6], true);
        for (got, want) in a.achieved.iter().zip([1e5, 2e5, 3e6]) {
            assert!((got - want).abs() < 1e-6 * want, "{got} vs {want}");
        }
        assert!(!a.heading_priority);
    }

    #[test]
    fn with_the_stern_group_lost_heading_priority_keeps_the_moment() {
        let u = units();
        let mut avail = [true; UNITS];
        for (i, un) in u.iter().enumerate() {
            if un.group == Group::Stern {
                avail[i] = false;
            }
        }
        // A small demand the bow group can give either way.
        let d = [0.0, 5e4, 2e6];
        let hp = allocate(&u, &avail, d, true);
        assert!(
            (hp.achieved[2] - d[2]).abs() < 1e-6 * d[2],
            "moment kept: {:?}",
            hp.achieved
        );
        assert!(hp.heading_priority);
        let no = allocate(&u, &avail, d, false);
        assert!(
            (no.achieved[1] - d[1]).abs() < 1e-6 * d[1],
            "force kept: {:?}",
            no.achieved
        );
        // Not vacuous: the two differ.
        assert!((hp.achieved[1] - no.achieved[1]).abs() > 1e3);
    }
}
