//! DNV-ST-0111 Level 3-site: the scenario's own weather, depth and
//! criterion (for the Pelican's storm: the radial error within 6 % of the
//! depth), turned so that its wind comes from each direction off the bow,
//! and for each direction the largest mean wind speed the vessel holds in
//! every realisation, by bisection. The rule that scales the rest of the
//! weather with the wind speed U (stated in every output): the waves of a
//! fully developed sea, Hs ∝ U² and T1 ∝ U from the scenario's (U0, Hs0,
//! T1 0) (Pierson–Moskowitz: Hs = 0.21 U²/g, T ∝ U/g); the current as the
//! scenario has it (not wind-driven); wave and current directions keep
//! their angles to the wind. The heading stays the scenario's.

use crate::level3::{run_round, Level3Data, Limits, Options};

/// One direction's bisection on the wind speed: the largest speed held
/// and the smallest not held so far (m/s).
#[derive(Clone, Debug, PartialEq)]
pub struct Bisection {
    /// Held (0: calm, held by definition).
    pub held: f64,
    /// Not held (None: none found up to the search's top).
    pub not_held: Option<f64>,
    /// The top of the search, m/s.
    pub top: f64,
    /// Resolution, m/s.
    pub tol: f64,
    /// The first speed to try (the scenario's own).
    pub first: f64,
    /// Speeds evaluated: held or not.
    pub results: Vec<(f64, bool)>,
}

impl Bisection {
    /// A bisection from the scenario's own speed `first` up to `top`.
    pub fn new(first: f64, top: f64, tol: f64) -> Bisection {
        Bisection {
            held: 0.0,
            not_held: None,
            top,
            tol,
            first: first.min(top),
            results: vec![],
        }
    }

    /// The next speed to evaluate, None when bracketed within `tol`.
    pub fn next(&self) -> Option<f64> {
        if self.results.is_empty() {
            return Some(self.first);
        }
        match self.not_held {
            None if self.held >= self.top => None,
            None => Some(self.top),
            Some(hi) if hi - self.held <= self.tol => None,
            // On the resolution's grid, so runs are reproducible numbers.
            Some(hi) => Some(((self.held + hi) / 2.0 / self.tol).round() * self.tol)
                .filter(|u| *u > self.held && *u < hi),
        }
    }

    /// Record an evaluation.
    pub fn record(&mut self, u: f64, held: bool) {
        self.results.push((u, held));
        if held {
            self.held = self.held.max(u);
        } else {
            self.not_held = Some(self.not_held.map_or(u, |h| h.min(u)));
        }
    }

    /// A speed held above one not held: the results are not monotone.
    pub fn non_monotone(&self) -> bool {
        self.results
            .iter()
            .any(|(u, h)| *h && self.results.iter().any(|(v, g)| !g && v < u))
    }
}

/// The weather of speed `u` with the wind from `dir_deg` off the bow, by
/// the stated rule from the scenario's own.
pub fn weather(p: &dp_plant::plant::Params, u: f64, dir_deg: f64) -> crate::level3::RunValues {
    let psi = p.init[2].to_degrees();
    let wind_to = psi + dir_deg + 180.0;
    let wave_to = wind_to + (p.wave_dir - p.wind_dir).to_degrees();
    let current_to = wind_to + (p.current_dir - p.wind_dir).to_degrees();
    let r = if p.wind_speed > 0.0 {
        u / p.wind_speed
    } else {
        1.0
    };
    let deg = |x: f64| toml::Value::String(format!("{} deg", x.rem_euclid(360.0)));
    vec![
        ("plant.env.wind_speed".into(), toml::Value::Float(u)),
        ("plant.env.wind_dir".into(), deg(wind_to)),
        ("plant.env.hs".into(), toml::Value::Float(p.hs * r * r)),
        (
            "plant.env.t_mean".into(),
            toml::Value::Float((p.t_mean * r).max(1.0)),
        ),
        ("plant.env.wave_dir".into(), deg(wave_to)),
        ("plant.env.current_dir".into(), deg(current_to)),
    ]
}

/// The site study's result per direction.
pub struct Site {
    /// Directions the wind comes from, deg off the bow.
    pub dirs: Vec<f64>,
    /// Per direction: its bisection.
    pub bisections: Vec<Bisection>,
    /// The scenario's own wind speed, m/s.
    pub own: f64,
    /// Runs, rounds.
    pub runs: usize,
    /// Rounds of campaigns.
    pub rounds: usize,
}

/// Run the site study for `o` (its `scenario` is the site's own), each
/// direction's bisection to `tol` m/s between calm and `top` m/s.
pub fn run(o: &Options, data: &Level3Data, top: f64, tol: f64) -> Result<Site, String> {
    let limits = Limits::of(o, data)?;
    let scenario = crate::level3::study_scenario(o, &limits, true)?;
    let m = crate::models::from_scenario(&o.scenario, &[], "plant", "controller")?;
    let p = m.plant.params.clone();
    let mut bis: Vec<Bisection> = o
        .directions
        .iter()
        .map(|_| Bisection::new(p.wind_speed, top, tol))
        .collect();
    let (mut runs, mut rounds) = (0, 0);
    loop {
        // Each open direction's next speed with its equilibrium start (None:
        // no equilibrium, not held without runs), on `o.jobs` threads.
        let next: Vec<(usize, f64)> = bis
            .iter()
            .enumerate()
            .filter_map(|(k, b)| b.next().map(|u| (k, u)))
            .collect();
        let asked = crate::parallel_map(next, o.jobs, |(k, u)| {
            let mut values = weather(&p, u, o.directions[k]);
            let init = crate::level3::equilibrium_start(&scenario, &values)?;
            Ok((
                k,
                u,
                init.map(|i| {
                    values.extend(i);
                    values
                }),
            ))
        })
        .into_iter()
        .collect::<Result<Vec<_>, String>>()?;
        if asked.is_empty() {
            break;
        }
        let mut cases = Vec::new();
        for (_, _, v) in &asked {
            if let Some(values) = v {
                for seed in 1..=limits.seeds {
                    let mut v = values.clone();
                    v.push(("plant.seed".into(), toml::Value::Integer(seed as i64)));
                    cases.push(v);
                }
            }
        }
        let mut summaries = Vec::new();
        if !cases.is_empty() {
            rounds += 1;
            eprintln!(
                "level 3-site: round {rounds}: {} directions, {} runs of {} h",
                asked.len(),
                cases.len(),
                limits.hours
            );
            let dir = o.out.join(format!("round-{rounds:02}"));
            summaries = run_round(o, &scenario, &dir, &cases)?.0;
            runs += summaries.len();
        }
        let mut next = 0;
        for (k, u, v) in asked {
            let held = match v {
                None => false,
                Some(_) => {
                    let ok = summaries[next..next + limits.seeds as usize]
                        .iter()
                        .all(|s| s.verdict.as_ref().is_some_and(|v| v.result == "pass"));
                    next += limits.seeds as usize;
                    ok
                }
            };
            bis[k].record(u, held);
        }
    }
    Ok(Site {
        dirs: o.directions.clone(),
        bisections: bis,
        own: p.wind_speed,
        runs,
        rounds,
    })
}

/// The study with its outputs (`site.csv`, `site.svg`, `site.md`) in
/// `o.out`; returns the Markdown.
pub fn study(o: &Options, top: f64, tol: f64) -> Result<(String, Site), String> {
    use std::fmt::Write as _;
    let st = crate::capability::Standard::load()?;
    let s = run(o, &st.level3, top, tol)?;
    let limits = Limits::of(o, &st.level3)?;
    let mut csv = dp_master::table::Table::new([
        "from_deg",
        "limiting_wind_ms",
        "not_held_ms",
        "non_monotone",
    ]);
    let mut md = format!(
        "# DP capability Level 3-site\n\nThe scenario `{}` with its own weather, depth and criterion, the wind turned to come from each direction off the bow (waves and current keep their angles to it; the heading stays the scenario's), and for each direction the largest mean wind speed held in every one of {} realisations of {} h (after {} s of start-up) — bisection to {tol} m/s between calm and {top} m/s, starting at the scenario's own {:.1} m/s. The rule for the rest of the weather: a fully developed sea, Hs ∝ U² and T1 ∝ U from the scenario's values (Pierson–Moskowitz); the current as the scenario has it. Realisations and length: {}.\n\n| from [°] | limiting wind [m/s] | first not held [m/s] |\n|---|---|---|\n",
        o.scenario.display(),
        limits.seeds,
        limits.hours,
        limits.data.discard,
        s.own,
        if o.seeds.is_some() || o.hours.is_some() {
            "set for this study"
        } else {
            "the data file's [level3], unverified"
        },
    );
    for (d, b) in s.dirs.iter().zip(&s.bisections) {
        let nh = b
            .not_held
            .map_or(format!("none up to {top}"), |x| format!("{x}"));
        let _ = writeln!(
            md,
            "| {d:.0} | {:.1}{} | {nh} |",
            b.held,
            if b.non_monotone() { " (!)" } else { "" }
        );
        csv.row([
            format!("{d}"),
            format!("{}", b.held),
            b.not_held.map_or(String::new(), |x| format!("{x}")),
            b.non_monotone().to_string(),
        ]);
    }
    let _ = writeln!(
        md,
        "\n![limiting wind speed](site.svg)\n\nRuns: {} in {} rounds.",
        s.runs, s.rounds
    );
    let p = o.out.join("site.csv");
    dp_master::campaign::write_whole(&p, &csv.finish())
        .map_err(|e| format!("{}: {e}", p.display()))?;
    dp_plot::polar(
        &o.out.join("site.svg"),
        &dp_plot::Polar {
            title: "DP capability Level 3-site: limiting mean wind speed, wind from off the bow"
                .into(),
            traces: vec![dp_plot::Trace {
                label: "intact".into(),
                points: s
                    .dirs
                    .iter()
                    .zip(&s.bisections)
                    .map(|(d, b)| (*d, b.held))
                    .collect(),
            }],
            unit: "m/s".into(),
            closed: s.dirs.len() > 2,
            mark: Some((s.own, "the scenario's wind".into())),
            r_max: Some(top),
        },
    )?;
    let p = o.out.join("site.md");
    dp_master::campaign::write_whole(&p, &md).map_err(|e| format!("{}: {e}", p.display()))?;
    Ok((md, s))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against a monotone oracle (held up to 23.3 m/s) the bisection ends
    /// bracketing it within its resolution, from a first guess above or
    /// below; nothing held: 0; everything: the top.
    #[test]
    fn the_bisection_brackets_the_limit() {
        for first in [10.0, 23.2, 40.0] {
            let mut b = Bisection::new(first, 60.0, 0.1);
            while let Some(u) = b.next() {
                b.record(u, u <= 23.3);
                assert!(b.results.len() < 40);
            }
            let hi = b.not_held.unwrap();
            assert!(
                b.held <= 23.3 && hi > 23.3 && hi - b.held <= 0.1 + 1e-9,
                "{b:?}"
            );
            assert!(!b.non_monotone());
        }
        let mut b = Bisection::new(20.0, 60.0, 0.1);
        while let Some(u) = b.next() {
            b.record(u, true);
        }
        assert_eq!((b.held, b.not_held), (60.0, None));
        let mut b = Bisection::new(20.0, 60.0, 0.5);
        while let Some(u) = b.next() {
            b.record(u, false);
        }
        assert!(b.held == 0.0 && b.not_held.unwrap() <= 0.5);
    }
}
