//! The report's comparison of two controllers on the same storms: the
//! paper's `dp_controller` and a second controller FMU (the modern one),
//! each storm run with both (same seed: the same sea, wind and current),
//! only the controller FMU differing. Plain data in, Markdown out: the
//! report builds the rows from its runs.
//!
//! What a class submission needs to defend the comparison: the pass
//! counts with their 95 % intervals, the paired differences of the
//! continuous figures with their standard errors, the discordant storms
//! (held by one, lost by the other) with an exact sign test, the goal
//! stated and met or not, and — if not — whether the storms are lost to
//! capacity (the units saturated before the excursion) or to control.

use std::fmt::Write as _;

/// One storm of one controller.
#[derive(Clone, Debug)]
pub struct Storm {
    /// Seed.
    pub seed: u64,
    /// Within the scenario's limit (its verdict passes).
    pub pass: bool,
    /// Headline figures by name ("largest radial error [m]", …).
    pub figures: std::collections::BTreeMap<String, f64>,
    /// The largest excursion.
    pub excursion: Option<Excursion>,
}

/// A storm's largest excursion as the comparison reads it.
#[derive(Clone, Copy, Debug)]
pub struct Excursion {
    /// Where it went, ship axes (x forward, y starboard), m.
    pub at: [f64; 2],
    /// Share of the 120 s before the peak each group (props, bow, stern)
    /// was saturated.
    pub before: [f64; 3],
    /// Share of the final rise (from the last sample under half the limit
    /// to the peak) each group was saturated, and the rise's length, s.
    pub rise: [f64; 3],
    /// Length of the rise, s.
    pub rise_s: f64,
}

impl Storm {
    fn fig(&self, k: &str) -> f64 {
        self.figures.get(k).copied().unwrap_or(f64::NAN)
    }
}

/// Paired storms (same seed) of the two controllers.
pub fn pairs<'a>(a: &'a [Storm], b: &'a [Storm]) -> Vec<(&'a Storm, &'a Storm)> {
    a.iter()
        .filter_map(|x| b.iter().find(|y| y.seed == x.seed).map(|y| (x, y)))
        .collect()
}

/// Mean and standard error of `v`.
pub fn mean_se(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    if v.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let m = v.iter().sum::<f64>() / n;
    if v.len() < 2 {
        return (m, f64::NAN);
    }
    let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0);
    (m, (var / n).sqrt())
}

/// Two-sided exact sign test of `k` successes in `n` discordant pairs
/// (McNemar's exact test): P(as extreme | p = ½).
pub fn sign_test(k: u64, n: u64) -> f64 {
    if n == 0 {
        return 1.0;
    }
    let m = k.min(n - k);
    // Σ_{i ≤ m} C(n, i) / 2ⁿ in logs (n up to a few hundred).
    let ln_c = |i: u64| -> f64 {
        (1..=i)
            .map(|j| ((n - i + j) as f64).ln() - (j as f64).ln())
            .sum()
    };
    let tail: f64 = (0..=m)
        .map(|i| (ln_c(i) - n as f64 * std::f64::consts::LN_2).exp())
        .sum();
    (2.0 * tail).min(1.0)
}

/// The names of the two controllers for the tables.
pub struct Names<'a> {
    /// The reference (the paper's).
    pub a: &'a str,
    /// The other.
    pub b: &'a str,
}

const R_MAX: &str = "largest radial error [m]";
const R_MEAN: &str = "mean radial error [m]";
const POWER: &str = "mean power [kW]";
const HEADING: &str = "largest heading error [deg]";
const SAT: [(&str, &str); 3] = [
    ("propellers", "share of time propellers saturated"),
    ("bow group", "share of time bow group saturated"),
    ("stern group", "share of time stern group saturated"),
];

/// The side-by-side table of one set of storms (situation A) with the
/// goal's verdict and the reasons of the other controller's lost storms.
/// `goal`: the share within the limit aimed at, and the largest extra
/// mean power allowed (0.9, 0.05).
pub fn situation(r: &mut String, n: &Names, a: &[Storm], b: &[Storm], goal: (f64, f64)) {
    let p = pairs(a, b);
    let count = |s: &[Storm]| s.iter().filter(|x| x.pass).count() as u64;
    let (ka, kb, nn) = (count(a), count(b), p.len() as u64);
    let (la, ha) = crate::stats::wilson(ka, a.len() as u64);
    let (lb, hb) = crate::stats::wilson(kb, b.len() as u64);
    let _ = writeln!(
        r,
        "| | {} | {} | paired difference ({} − {}) |\n|---|---|---|---|",
        n.a, n.b, n.b, n.a
    );
    let _ = writeln!(
        r,
        "| storms within the limit | {ka} of {} ({:.0}–{:.0} %) | {kb} of {} ({:.0}–{:.0} %) | {:+} |",
        a.len(),
        100.0 * la,
        100.0 * ha,
        b.len(),
        100.0 * lb,
        100.0 * hb,
        kb as i64 - ka as i64
    );
    let row = |r: &mut String, label: &str, key: &str, f: f64, unit: &str, digits: usize| {
        let va: Vec<f64> = p.iter().map(|(x, _)| x.fig(key) * f).collect();
        let vb: Vec<f64> = p.iter().map(|(_, y)| y.fig(key) * f).collect();
        let d: Vec<f64> = p
            .iter()
            .map(|(x, y)| (y.fig(key) - x.fig(key)) * f)
            .collect();
        let ((ma, sa), (mb, sb), (md, sd)) = (mean_se(&va), mean_se(&vb), mean_se(&d));
        let _ = writeln!(
            r,
            "| {label} | {ma:.digits$} ± {sa:.digits$}{unit} | {mb:.digits$} ± {sb:.digits$}{unit} | {md:+.digits$} ± {sd:.digits$}{unit} |"
        );
    };
    row(
        r,
        "largest radial error, mean of the storms",
        R_MAX,
        1.0,
        " m",
        2,
    );
    row(r, "mean radial error", R_MEAN, 1.0, " m", 3);
    row(
        r,
        "largest heading error, mean of the storms",
        HEADING,
        1.0,
        "°",
        2,
    );
    for (g, key) in SAT {
        row(
            r,
            &format!("time with the {g} saturated"),
            key,
            100.0,
            " %",
            1,
        );
    }
    row(r, "mean power", POWER, 1.0, " kW", 0);
    // Discordant storms and the sign test.
    let b_only = p.iter().filter(|(x, y)| !x.pass && y.pass).count() as u64;
    let a_only = p.iter().filter(|(x, y)| x.pass && !y.pass).count() as u64;
    let pv = sign_test(b_only, a_only + b_only);
    let _ = writeln!(
        r,
        "\nMean ± standard error over the {nn} storms (paired: the same seed for both). Of the storms one controller holds and the other loses, {b_only} are held by {} only and {a_only} by {} only (exact sign test, two-sided: p = {pv:.3}{}).\n",
        n.b,
        n.a,
        if pv < 0.05 { ", a difference the seeds' sampling does not explain" } else { ", within what the seeds' sampling can give" }
    );
    // The goal.
    let share = kb as f64 / b.len().max(1) as f64;
    let pa: Vec<f64> = p.iter().map(|(x, _)| x.fig(POWER)).collect();
    let pb: Vec<f64> = p.iter().map(|(_, y)| y.fig(POWER)).collect();
    let extra = mean_se(&pb).0 / mean_se(&pa).0 - 1.0;
    let met = share >= goal.0 && extra <= goal.1;
    let _ = writeln!(
        r,
        "**The goal** — at least {:.0} % of the storms within the limit with {} at no more than {:.0} % more mean power than {}: **{}**. {} holds {:.0} % (95 % interval {:.0}–{:.0} %) at {:+.1} % mean power{}.\n",
        100.0 * goal.0,
        n.b,
        100.0 * goal.1,
        n.a,
        if met { "met" } else { "not met" },
        n.b,
        100.0 * share,
        100.0 * lb,
        100.0 * hb,
        100.0 * extra,
        if met {
            String::new()
        } else if share < goal.0 {
            format!(
                "; {:.0} storms short of {:.0} %",
                (goal.0 * b.len() as f64).ceil() - kb as f64,
                100.0 * goal.0
            )
        } else {
            format!("; {:.1} % over the power allowance", 100.0 * (extra - goal.1))
        }
    );
    capacity_or_control(r, n, b);
}

/// Why the lost storms were lost: the largest excursion's axis, the share
/// of its final rise (from half the limit to the peak) and of the two
/// minutes before the peak each group spent saturated. A storm whose final
/// rise runs at least half the time with the group that acts along it at
/// its limit is lost at full thrust (capacity); the others to control.
fn capacity_or_control(r: &mut String, n: &Names, b: &[Storm]) {
    let lost: Vec<(&Storm, Excursion)> = b
        .iter()
        .filter(|s| !s.pass)
        .filter_map(|s| s.excursion.map(|e| (s, e)))
        .collect();
    if lost.is_empty() {
        return;
    }
    let _ = writeln!(
        r,
        "Why {} loses the storms it loses — each lost storm's largest excursion (ship axes), the share of its final rise (from half the limit to the peak) and of the 120 s before the peak each group spent at its limit:\n\n| seed | largest R [m] | x [m] | y [m] | rise [s] | propellers in the rise | bow | stern | propellers in the 120 s before | lost |\n|---|---|---|---|---|---|---|---|---|---|",
        n.b
    );
    let (mut capacity, mut before) = (0, vec![]);
    for (s, e) in &lost {
        let [x, y] = e.at;
        // Surge: the propellers; sway: the tunnel group more saturated.
        let g = if x.abs() >= y.abs() {
            0
        } else if e.rise[1] >= e.rise[2] {
            1
        } else {
            2
        };
        let cap = e.rise[g] >= 0.5;
        capacity += usize::from(cap);
        before.push(e.before[g]);
        let _ =
            writeln!(
            r,
            "| {} | {:.2} | {x:.2} | {y:.2} | {:.0} | {:.0} % | {:.0} % | {:.0} % | {:.0} % | {} |",
            s.seed,
            s.fig(R_MAX),
            e.rise_s,
            100.0 * e.rise[0],
            100.0 * e.rise[1],
            100.0 * e.rise[2],
            100.0 * e.before[0],
            if cap { "at full thrust (capacity)" } else { "with thrust to spare (control)" }
        );
    }
    let lo = before.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = before.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let _ = writeln!(
        r,
        "\nRead off this table: {capacity} of the {} lost storms make their final rise with the group acting along it at its limit for at least half of it (capacity: the last metres are made at full thrust); {} with thrust to spare (control). In the two minutes before the peak that group was at its limit {:.0}–{:.0} % of the time.\n",
        lost.len(),
        lost.len() - capacity,
        100.0 * lo,
        100.0 * hi
    );
}

/// A compact table of several configurations (depths, headings, events):
/// per row label, both controllers' pass counts with intervals and mean
/// largest radial errors.
pub fn rows_table(
    r: &mut String,
    n: &Names,
    head: &str,
    rows: &[(String, Vec<Storm>, Vec<Storm>)],
) {
    let _ = writeln!(
        r,
        "| {head} | {a} within the limit | {b} within the limit | {a} mean largest R [m] | {b} mean largest R [m] | paired difference [m] |\n|---|---|---|---|---|---|",
        a = n.a,
        b = n.b
    );
    for (label, a, b) in rows {
        let c = |s: &[Storm]| {
            let k = s.iter().filter(|x| x.pass).count() as u64;
            let (lo, hi) = crate::stats::wilson(k, s.len() as u64);
            format!("{k} of {} ({:.0}–{:.0} %)", s.len(), 100.0 * lo, 100.0 * hi)
        };
        let m = |s: &[Storm]| mean_se(&s.iter().map(|x| x.fig(R_MAX)).collect::<Vec<_>>()).0;
        let d: Vec<f64> = pairs(a, b)
            .iter()
            .map(|(x, y)| y.fig(R_MAX) - x.fig(R_MAX))
            .collect();
        let (md, sd) = mean_se(&d);
        let _ = writeln!(
            r,
            "| {label} | {} | {} | {:.2} | {:.2} | {md:+.2} ± {sd:.2} |",
            c(a),
            c(b),
            m(a),
            m(b)
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sign_test_is_the_binomial_tail() {
        // 0 of 5 discordant pairs one way: 2 · (1/2)^5 = 0.0625.
        assert!((sign_test(0, 5) - 0.0625).abs() < 1e-12);
        // 1 of 10: 2 · (1 + 10) / 1024.
        assert!((sign_test(1, 10) - 22.0 / 1024.0).abs() < 1e-12);
        // Symmetric, and 1 at the middle.
        assert_eq!(sign_test(9, 10), sign_test(1, 10));
        assert_eq!(sign_test(5, 10), 1.0);
        assert_eq!(sign_test(0, 0), 1.0);
    }

    #[test]
    fn mean_and_standard_error() {
        let (m, se) = mean_se(&[1.0, 2.0, 3.0, 4.0]);
        assert!((m - 2.5).abs() < 1e-12);
        // s = sqrt(5/3), se = s / 2.
        assert!((se - (5.0f64 / 3.0).sqrt() / 2.0).abs() < 1e-12);
    }
}
