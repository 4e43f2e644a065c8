//! Line plots as SVG: axes with ticks, units, a legend; linear or
//! logarithmic x axis. Enough for the studies' figures (Nyquist plots,
//! frequency responses, polar-free x–y curves), written by hand so the
//! output is small, diffable and the same on every machine.

use std::fmt::Write;

/// One curve.
pub struct Series {
    /// Legend entry.
    pub label: String,
    /// Points (x, y) in axis units.
    pub points: Vec<(f64, f64)>,
    /// SVG colour.
    pub color: &'static str,
    /// Dashed line.
    pub dashed: bool,
}

/// A plot.
pub struct Plot {
    /// Title drawn above the chart.
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// Logarithmic x axis (decades).
    pub log_x: bool,
    /// Logarithmic y axis (decades).
    pub log_y: bool,
    /// Axis ranges (x0, x1, y0, y1); `None`: from the data.
    pub range: Option<(f64, f64, f64, f64)>,
    /// Same scale on both axes (a Nyquist plot).
    pub equal: bool,
    /// The curves, each with its label and points.
    pub series: Vec<Series>,
    /// Marked points with a text (x, y, text).
    pub marks: Vec<(f64, f64, String)>,
}

/// Colours for successive curves.
pub const COLORS: [&str; 6] = [
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#555555",
];

use dp_master::plot::esc;

/// Tick positions for a linear axis: about `n` "nice" values.
fn ticks(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    let span = (hi - lo).abs().max(1e-300);
    let raw = span / n as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

fn fmt_tick(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        format!("{v:.0e}")
    } else if a >= 100.0 {
        format!("{v:.0}")
    } else {
        let s = format!("{v:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

impl Plot {
    /// Render as an SVG document.
    pub fn svg(&self) -> String {
        let (w, h) = (760.0, 520.0);
        let (left, right, top, bottom) = (80.0, 190.0, 40.0, 60.0);
        let (pw, ph) = (w - left - right, h - top - bottom);
        let tx = |x: f64| if self.log_x { x.log10() } else { x };
        let ty = |y: f64| if self.log_y { y.log10() } else { y };
        let pts = self
            .series
            .iter()
            .flat_map(|s| s.points.iter())
            .filter(|(x, y)| {
                x.is_finite()
                    && y.is_finite()
                    && (!self.log_x || *x > 0.0)
                    && (!self.log_y || *y > 0.0)
            });
        let (mut x0, mut x1, mut y0, mut y1) = self.range.unwrap_or_else(|| {
            let (a, b, c, d) = pts.fold(
                (
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                ),
                |(a, b, c, d), (x, y)| (a.min(*x), b.max(*x), c.min(*y), d.max(*y)),
            );
            (a, b, c, d)
        });
        if !(x0.is_finite() && x1.is_finite() && y0.is_finite() && y1.is_finite()) {
            (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
        }
        let (mut ax0, mut ax1, mut ay0, mut ay1) = (tx(x0), tx(x1), ty(y0), ty(y1));
        if ax1 - ax0 < 1e-12 {
            ax0 -= 1.0;
            ax1 += 1.0;
        }
        if ay1 - ay0 < 1e-12 {
            ay0 -= 1.0;
            ay1 += 1.0;
        }
        if self.range.is_none() && !self.log_y {
            let pad = 0.05 * (ay1 - ay0);
            ay0 -= pad;
            ay1 += pad;
        }
        if self.equal {
            // Same units per pixel on both axes.
            let sx = (ax1 - ax0) / pw;
            let sy = (ay1 - ay0) / ph;
            if sx > sy {
                let c = 0.5 * (ay0 + ay1);
                ay0 = c - 0.5 * sx * ph;
                ay1 = c + 0.5 * sx * ph;
            } else {
                let c = 0.5 * (ax0 + ax1);
                ax0 = c - 0.5 * sy * pw;
                ax1 = c + 0.5 * sy * pw;
            }
        }
        let px = |x: f64| left + (tx(x) - ax0) / (ax1 - ax0) * pw;
        let py = |y: f64| top + ph - (ty(y) - ay0) / (ay1 - ay0) * ph;
        let mut s = dp_master::plot::svg_open(w, h, 12, &self.title, (left + pw / 2.0, 22.0), 15);
        let _ = writeln!(
            s,
            r#"<defs><clipPath id="plot"><rect x="{left}" y="{top}" width="{pw}" height="{ph}"/></clipPath></defs>"#
        );
        // Grid and ticks.
        let xt: Vec<f64> = if self.log_x {
            (ax0.ceil() as i64..=ax1.floor() as i64)
                .map(|k| 10f64.powi(k as i32))
                .collect()
        } else {
            ticks(ax0, ax1, 8)
        };
        let yt: Vec<f64> = if self.log_y {
            (ay0.ceil() as i64..=ay1.floor() as i64)
                .map(|k| 10f64.powi(k as i32))
                .collect()
        } else {
            ticks(ay0, ay1, 7)
        };
        for x in &xt {
            let xp = px(*x);
            let _ = writeln!(
                s,
                r##"<line x1="{xp:.1}" y1="{top}" x2="{xp:.1}" y2="{:.1}" stroke="#ddd"/><text x="{xp:.1}" y="{:.1}" text-anchor="middle">{}</text>"##,
                top + ph,
                top + ph + 16.0,
                fmt_tick(*x)
            );
        }
        for y in &yt {
            let yp = py(*y);
            let _ = writeln!(
                s,
                r##"<line x1="{left}" y1="{yp:.1}" x2="{:.1}" y2="{yp:.1}" stroke="#ddd"/><text x="{:.1}" y="{:.1}" text-anchor="end">{}</text>"##,
                left + pw,
                left - 6.0,
                yp + 4.0,
                fmt_tick(*y)
            );
        }
        let _ = writeln!(
            s,
            r##"<rect x="{left}" y="{top}" width="{pw}" height="{ph}" fill="none" stroke="#333"/>"##
        );
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
            left + pw / 2.0,
            h - 18.0,
            esc(&self.x_label)
        );
        let _ = writeln!(
            s,
            r#"<text transform="translate(18,{:.1}) rotate(-90)" text-anchor="middle">{}</text>"#,
            top + ph / 2.0,
            esc(&self.y_label)
        );
        // Curves.
        for c in &self.series {
            let mut d = String::new();
            let mut pen = false;
            for (x, y) in &c.points {
                let ok = x.is_finite()
                    && y.is_finite()
                    && (!self.log_x || *x > 0.0)
                    && (!self.log_y || *y > 0.0);
                if !ok {
                    pen = false;
                    continue;
                }
                let (xp, yp) = (px(*x), py(*y));
                if !(xp.abs() < 1e6 && yp.abs() < 1e6) {
                    pen = false;
                    continue;
                }
                let _ = write!(d, "{}{xp:.1},{yp:.1} ", if pen { "L" } else { "M" });
                pen = true;
            }
            let dash = if c.dashed {
                r#" stroke-dasharray="6,4""#
            } else {
                ""
            };
            let _ = writeln!(
                s,
                r#"<path d="{d}" fill="none" stroke="{}" stroke-width="1.6"{dash} clip-path="url(#plot)"/>"#,
                c.color
            );
        }
        for (x, y, t) in &self.marks {
            let (xp, yp) = (px(*x), py(*y));
            let _ = writeln!(
                s,
                r#"<circle cx="{xp:.1}" cy="{yp:.1}" r="3.5" fill="black"/><text x="{:.1}" y="{:.1}">{}</text>"#,
                xp + 6.0,
                yp - 6.0,
                esc(t)
            );
        }
        // Legend.
        for (k, c) in self.series.iter().enumerate() {
            let y = top + 14.0 + 18.0 * k as f64;
            let x = left + pw + 14.0;
            let dash = if c.dashed {
                r#" stroke-dasharray="6,4""#
            } else {
                ""
            };
            let _ = writeln!(
                s,
                r#"<line x1="{x}" y1="{y}" x2="{}" y2="{y}" stroke="{}" stroke-width="2"{dash}/><text x="{}" y="{}">{}</text>"#,
                x + 24.0,
                c.color,
                x + 30.0,
                y + 4.0,
                esc(&c.label)
            );
        }
        s.push_str("</svg>\n");
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_and_inside() {
        // A span of 0.94 in about 8 steps: step 0.2 (the next of 1, 2, 5
        // × 10^k above 0.1175), ticks 0.2, 0.4, 0.6, 0.8.
        let t = ticks(0.03, 0.97, 8);
        assert_eq!(t, vec![0.2, 0.4, 0.6000000000000001, 0.8]);
        // −3 to 1.5 in about 8 steps: 0.5625 rounds up to 1.
        assert_eq!(ticks(-3.0, 1.5, 8), vec![-3.0, -2.0, -1.0, 0.0, 1.0]);
    }

    #[test]
    fn a_plot_has_its_curves_legend_and_labels() {
        let p = Plot {
            title: "T".into(),
            x_label: "ω [rad/s]".into(),
            y_label: "|S|".into(),
            log_x: true,
            log_y: false,
            range: None,
            equal: false,
            series: vec![Series {
                label: "zone A".into(),
                points: vec![(0.01, 1.0), (0.1, 2.0), (1.0, 1.5)],
                color: COLORS[0],
                dashed: false,
            }],
            marks: vec![(0.1, 2.0, "peak".into())],
        };
        let s = p.svg();
        assert!(s.contains("zone A") && s.contains("ω [rad/s]") && s.contains("peak"));
        assert_eq!(s.matches("<path").count(), 1);
        // Three decades from 0.01 to 1: ticks 0.01, 0.1, 1.
        assert!(s.contains(">0.01<") && s.contains(">0.1<") && s.contains(">1<"));
    }
}
