//! Wave-frequency motions (the paper's section 4.3, figures 28–30): the
//! significant double amplitudes of surge, sway and yaw against the wave
//! direction relative to the bow, in long-crested seas, in the frequency
//! domain from the vessel's RAOs and the ITTC spectrum:
//!
//! σ² = ∫ S(ω) |H(ω_e, μ)|² dω,  significant double amplitude = 4σ,
//!
//! with the RAOs H (the vessel data the plant uses) at the encounter
//! frequency ω_e = ω + k V_c cos(ψ_w − ψ_c) and interpolated in direction
//! as the plant does (real and imaginary parts, linearly). The DP system
//! cannot counteract these motions (the wave filter keeps them out of the
//! loop); they are what the riser and the drilling see on top of the
//! low-frequency excursion.

use dp_plant::data::{column, interp, Vessel};
use dp_plant::weather::{wave_number, IttcSpectrum, PeriodDef};

/// A sea state and the current the encounter frequency sees.
#[derive(Clone, Copy, Debug)]
pub struct Sea {
    /// Significant wave height, m.
    pub hs: f64,
    /// Mean period T1, s.
    pub t1: f64,
    /// Water depth, m.
    pub depth: f64,
    /// Current speed, m/s.
    pub current: f64,
    /// Angle between the waves' and the current's directions of travel, rad.
    pub current_angle: f64,
}

/// Significant double amplitudes at one relative direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motions {
    /// Direction the waves travel relative to the heading, deg (0:
    /// following seas; 90: from the port beam; 180: head seas).
    pub mu: f64,
    /// Surge, m.
    pub surge: f64,
    /// Sway, m.
    pub sway: f64,
    /// Yaw, deg.
    pub yaw: f64,
}

/// The RAO (re, im) of each motion at encounter frequency `we` on the
/// direction grid, then interpolated to `mu` (deg, 0..180).
fn rao(v: &Vessel, we: f64, mu: f64) -> [(f64, f64); 3] {
    let r = &v.motion_rao;
    let g = &r.mu_deg;
    let m = mu.abs().min(g[g.len() - 1]);
    let j = g.partition_point(|x| *x <= m).max(1) - 1;
    let j1 = (j + 1).min(g.len() - 1);
    let f = if j1 > j {
        (m - g[j]) / (g[j1] - g[j])
    } else {
        0.0
    };
    let tabs = [
        (&r.surge_amp, &r.surge_phase_deg),
        (&r.sway_amp, &r.sway_phase_deg),
        (&r.yaw_amp, &r.yaw_phase_deg),
    ];
    let at = |col: usize, amp: &Vec<Vec<f64>>, ph: &Vec<Vec<f64>>| {
        let a = interp(&r.omega, &column(amp, col), we);
        let p = interp(&r.omega, &column(ph, col), we).to_radians();
        (a * p.cos(), a * p.sin())
    };
    tabs.map(|(amp, ph)| {
        let (a0, b0) = at(j, amp, ph);
        let (a1, b1) = at(j1, amp, ph);
        (a0 + f * (a1 - a0), b0 + f * (b1 - b0))
    })
}

/// Standard deviations (m, m, rad) of surge, sway, yaw at relative
/// direction `mu` (deg), by the spectral integral over `lo`..`hi` rad/s,
/// with the RAOs scaled by the plant's finite-depth factor coth kh.
pub fn sigma(v: &Vessel, sea: &Sea, mu: f64, lo: f64, hi: f64) -> [f64; 3] {
    let s = IttcSpectrum::new(sea.hs, sea.t1, PeriodDef::T1);
    let n = 4000;
    let dw = (hi - lo) / n as f64;
    let mut var = [0.0; 3];
    for i in 0..=n {
        let w = lo + i as f64 * dw;
        let wt = if i == 0 || i == n { 0.5 } else { 1.0 };
        let k = wave_number(w, sea.depth, v.ship.g);
        let we = (w + k * sea.current * sea.current_angle.cos()).max(1e-3);
        let h = rao(v, we, mu);
        // The plant's finite-depth factor of the motions (coth kh).
        let (fm, _) = dp_plant::weather::depth_factors(k, sea.depth);
        let sw = s.density(w) * dw * wt * fm * fm;
        for q in 0..3 {
            var[q] += sw * (h[q].0 * h[q].0 + h[q].1 * h[q].1);
        }
    }
    var.map(f64::sqrt)
}

/// Significant double amplitudes over relative directions (deg).
pub fn table(v: &Vessel, sea: &Sea, mus: &[f64]) -> Vec<Motions> {
    mus.iter()
        .map(|&mu| {
            let s = sigma(v, sea, mu, 0.05, 4.0);
            Motions {
                mu,
                surge: 4.0 * s[0],
                sway: 4.0 * s[1],
                yaw: 4.0 * s[2].to_degrees(),
            }
        })
        .collect()
}

/// The study: two seas (T1 12 s and a swell-like 16 s), Hs as given, no
/// current; Markdown, CSV and one SVG per motion into `out`.
pub fn study(v: &Vessel, hs: f64, depth: f64, out: &std::path::Path) -> Result<String, String> {
    use dp_plot::{Lines, Series};
    use std::fmt::Write;
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let mus: Vec<f64> = (0..=12).map(|k| 15.0 * k as f64).collect();
    let seas = [
        (12.0, "T1 12 s (the storm)"),
        (16.0, "T1 16 s (swell-like)"),
    ];
    let tables: Vec<Vec<Motions>> = seas
        .iter()
        .map(|(t1, _)| {
            table(
                v,
                &Sea {
                    hs,
                    t1: *t1,
                    depth,
                    current: 0.0,
                    current_angle: 0.0,
                },
                &mus,
            )
        })
        .collect();
    // The finite-depth factor at the storm sea's peak, for the text.
    let peak = IttcSpectrum::new(hs, seas[0].0, PeriodDef::T1).peak();
    let (fm, _) = dp_plant::weather::depth_factors(wave_number(peak, depth, v.ship.g), depth);
    let mut md = format!(
        "# Wave-frequency motions\n\nSignificant double amplitudes (4σ) in long-crested ITTC seas of Hs {hs} m, water depth {depth} m, no current, from the vessel's RAOs (`{}`) by σ² = ∫ S(ω) coth²(kh) |H(ω, μ)|² dω (the RAOs are deep-water values; coth kh is the plant's finite-depth factor of the surface orbit, {fm:.2} at the storm sea's peak in {depth} m). μ: the direction the waves travel relative to the heading, as the plant defines it (0: following seas, from astern; 90: travelling to starboard, from the port beam; 180: head seas).\n\n| μ [deg] |",
        v.name
    );
    for (_, label) in &seas {
        let _ = write!(md, " surge [m] {label} | sway [m] | yaw [deg] |");
    }
    md.push_str("\n|---|---|---|---|---|---|---|\n");
    let mut csv = dp_master::table::Table::new([
        "mu_deg",
        "t1_s",
        "surge_sda_m",
        "sway_sda_m",
        "yaw_sda_deg",
    ]);
    for (i, mu) in mus.iter().enumerate() {
        let _ = write!(md, "| {mu:.0} |");
        for (k, t) in tables.iter().enumerate() {
            let m = t[i];
            let _ = write!(md, " {:.2} | {:.2} | {:.2} |", m.surge, m.sway, m.yaw);
            csv.row([
                mu.to_string(),
                seas[k].0.to_string(),
                format!("{:.5}", m.surge),
                format!("{:.5}", m.sway),
                format!("{:.5}", m.yaw),
            ]);
        }
        md.push('\n');
    }
    let write = |name: &str, text: &str| {
        let p = out.join(name);
        std::fs::write(&p, text).map_err(|e| format!("{}: {e}", p.display()))
    };
    write("wave-motions.csv", &csv.finish())?;
    for (q, (name, unit)) in [("surge", "m"), ("sway", "m"), ("yaw", "deg")]
        .iter()
        .enumerate()
    {
        let series = tables
            .iter()
            .enumerate()
            .map(|(k, t)| Series {
                label: seas[k].1.into(),
                points: t
                    .iter()
                    .map(|m| (m.mu, [m.surge, m.sway, m.yaw][q]))
                    .collect(),
                colour: k,
                dashed: false,
            })
            .collect();
        let plot = Lines {
            title: format!("Significant double amplitude of {name}, Hs {hs} m"),
            x_label: "wave direction relative to the bow μ [deg]".into(),
            y_label: format!("{name} [{unit}]"),
            log_x: false,
            log_y: false,
            range: None,
            equal: false,
            series,
            marks: vec![],
        };
        dp_plot::lines(&out.join(format!("wave-{name}.svg")), &plot)?;
        let _ = writeln!(md, "\n![{name}](wave-{name}.svg)");
    }
    write("wave-motions.md", &md)?;
    Ok(md)
}
