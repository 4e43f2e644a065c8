//! `dp-studies`: station-keeping studies of the Pelican.

use anyhow::Result;
use clap::{Parser, Subcommand};
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "dp-studies",
    version,
    about = "Station-keeping studies of the Pelican drilling vessel"
)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Does the ship keep station? Seeds of the storm, a depth study and
    /// the literal-heading variant, written as a Markdown report.
    Report {
        /// Situation A.
        #[arg(default_value = "scenarios/storm.toml", value_parser = scenario_path)]
        scenario: PathBuf,
        /// The variant at the paper's literal heading.
        #[arg(long, default_value = "scenarios/storm-heading0.toml", value_parser = scenario_path)]
        variant: PathBuf,
        /// Output folder.
        #[arg(long, default_value = "out/report")]
        out: PathBuf,
        /// Seeds 1..=N (situation A, the literal heading, each depth and
        /// each convergence variant; 40 so that a pass fraction's 95 %
        /// interval is about ±15 %).
        #[arg(long, default_value_t = 40)]
        seeds: u64,
        /// Length of each storm, h.
        #[arg(long, default_value_t = 3.0)]
        hours: f64,
        /// Water depths of the depth study, m (comma-separated).
        #[arg(long, value_delimiter = ',', default_value = "50,75,100,150,200,300")]
        depths: Vec<f64>,
        /// Parallel runs (default: all cores).
        #[arg(long)]
        jobs: Option<usize>,
        /// Also the convergence study (plant step, wave components, seeds).
        #[arg(long)]
        convergence: bool,
        /// Seeds of the failure study (one unit and each group lost mid-storm; 0: none).
        #[arg(long, default_value_t = 5)]
        failure_seeds: u64,
        /// Headings of the heading sweep, deg (comma-separated; each
        /// warm-started at its own equilibrium).
        #[arg(
            long,
            value_delimiter = ',',
            allow_hyphen_values = true,
            default_value = "-40,-35,-30,-25,-20,-15,-10,-5,0,5,10"
        )]
        headings: Vec<f64>,
        /// Seeds per heading.
        #[arg(long, default_value_t = 5)]
        heading_seeds: u64,
        /// Seeds per variant of the design-parameter study (0: none).
        #[arg(long, default_value_t = 5)]
        design_seeds: u64,
        /// Seeds per end of each estimate's range in the sensitivity study
        /// (0: none).
        #[arg(long, default_value_t = 40)]
        sensitivity_seeds: u64,
        /// Seeds per candidate of the tuning search (0: none); the chosen
        /// tuning is confirmed on seeds N+1..2N.
        #[arg(long, default_value_t = 20)]
        tuning_seeds: u64,
        /// A second controller FMU run on the same storms and compared
        /// with the scenario's (the modern one; "none": no comparison).
        #[arg(long, default_value = "target/fmu/dp_controller_modern.fmu")]
        compare: PathBuf,
        /// Event scenarios run with both controllers on the failure
        /// study's seeds (comma-separated).
        #[arg(
            long,
            value_delimiter = ',',
            default_value = "scenarios/storm-dropout.toml,scenarios/storm-wind-failure.toml"
        )]
        events: Vec<PathBuf>,
    },
    /// Where equilibrium is possible (paper 4.2, figures 26-27): maps of
    /// wind against wave direction and of current against wind and waves,
    /// at the scenario's heading and at 0 deg, the utilisation of each
    /// group against heading and the least-loaded heading.
    Equilibrium {
        #[arg(default_value = "scenarios/storm.toml", value_parser = scenario_path)]
        scenario: PathBuf,
        /// Output folder.
        #[arg(long, default_value = "out/equilibrium")]
        out: PathBuf,
        /// Direction step of the maps, deg.
        #[arg(long, default_value_t = 10.0)]
        step: f64,
        /// Override a value: "instance.variable=VALUE".
        #[arg(long = "set", value_name = "NAME=VALUE")]
        set: Vec<String>,
    },
    /// DP capability as DNV-ST-0111 defines it: Level 1 (the standard's
    /// formulas) and Level 2 (the plant's loads and thrust losses), intact
    /// and with each unit lost; with --level 3 also Level 3 (time-domain
    /// runs), or Level 3-site with --site; polar plots and the numbers.
    Capability(CapabilityArgs),
    /// Wave-frequency motions (paper 4.3, figures 28-30): significant
    /// double amplitudes of surge, sway and yaw against wave direction in
    /// two long-crested seas, from the RAOs and the spectrum.
    WaveMotions {
        #[arg(default_value = "scenarios/storm.toml", value_parser = scenario_path)]
        scenario: PathBuf,
        /// Output folder.
        #[arg(long, default_value = "out/wave-motions")]
        out: PathBuf,
    },
    /// The controller design analysis (paper 2.5.1): per channel and zone
    /// the open loop with filter, PID, hold, delay, servo and the ship
    /// linearised at the scenario's weather; margins, closed-loop roots,
    /// Nyquist and disturbance-reduction plots.
    LoopAnalysis {
        #[arg(default_value = "scenarios/storm.toml", value_parser = scenario_path)]
        scenario: PathBuf,
        /// Output folder.
        #[arg(long, default_value = "out/loop")]
        out: PathBuf,
        /// Override a value: "instance.variable=VALUE" (as dp-master run --set).
        #[arg(long = "set", value_name = "NAME=VALUE")]
        set: Vec<String>,
    },
    /// The modern controller's observer and loop per axis (as loop-analysis
    /// for the paper's PID): estimator responses, margins with the plant's
    /// linearised damping, robustness to damping and mass, and the default
    /// tuning chosen from the admissible candidates on storms.
    ObserverDesign {
        #[arg(default_value = "scenarios/storm-modern.toml", value_parser = scenario_path)]
        scenario: PathBuf,
        /// Output folder.
        #[arg(long, default_value = "out/observer-design")]
        out: PathBuf,
        /// Seeds of the storm check, FIRST-LAST (others than the report's 1-N).
        #[arg(long, default_value = "41-60")]
        seeds: String,
        /// Length of each storm, h.
        #[arg(long, default_value_t = 3.0)]
        hours: f64,
        /// Parallel runs (default: all cores).
        #[arg(long)]
        jobs: Option<usize>,
    },
    /// Warm-start values (pitch per unit, controller integral terms) at the
    /// equilibrium of a scenario's mean loads, as TOML lines.
    WarmStart {
        scenario: PathBuf,
        /// Settling time, s.
        #[arg(long, default_value_t = 2400.0)]
        settle: f64,
        /// Averaging time after settling, s.
        #[arg(long, default_value_t = 1200.0)]
        average: f64,
        /// Write the values into the scenario file, replacing its lines
        /// `"init.pd_<unit>" = …` and `"init.integral_<channel>" = …`.
        #[arg(long)]
        write: bool,
    },
}

/// A scenario path as given, or, when it is not there and is relative,
/// the same path in the repository this binary was built from (so that
/// the defaults work from any folder); an error says where it looked.
/// The options of `capability`.
#[derive(clap::Args)]
struct CapabilityArgs {
    #[arg(default_value = "scenarios/storm.toml", value_parser = scenario_path)]
    scenario: PathBuf,
    /// Output folder.
    #[arg(long, default_value = "out/capability")]
    out: PathBuf,
    /// 3: the time-domain Level 3 as well (into OUT/level3/; its base
    /// scenario is --base); 1 or 2 (the default): Levels 1 and 2 only.
    #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u8).range(1..=3))]
    level: u8,
    /// Level 3: the base scenario (vessel heading north, the weather set per run).
    #[arg(long, default_value = "scenarios/level3.toml", value_parser = scenario_path)]
    base: PathBuf,
    /// Level 3: the controller FMU (default: the base scenario's, the paper's controller).
    #[arg(long)]
    controller: Option<PathBuf>,
    /// Level 3: directions the weather comes from, deg off the bow (comma-separated; default every 10°).
    #[arg(long, value_delimiter = ',')]
    directions: Vec<f64>,
    /// Level 3: the cases (comma-separated: intact and unit names; default intact and each unit).
    #[arg(long, value_delimiter = ',')]
    cases: Vec<String>,
    /// Level 3: realisations per case (default: the standard's data file, 3).
    #[arg(long)]
    seeds: Option<u64>,
    /// Level 3: length of each realisation after its start-up, h (default 3).
    #[arg(long)]
    hours: Option<f64>,
    /// Level 3: position limit, m (default: the data file's 5 m, unverified).
    #[arg(long)]
    max_position: Option<f64>,
    /// Level 3: heading limit, deg (default: the data file's 3°, unverified).
    #[arg(long)]
    max_heading: Option<f64>,
    /// Parallel runs (default: all cores).
    #[arg(long)]
    jobs: Option<usize>,
    /// Level 3: write each round's campaign and stop (exit code 3) until
    /// its runs are done elsewhere (a Slurm job array), then run again.
    #[arg(long)]
    plan_only: bool,
    /// Level 3-site instead: this scenario's own weather, depth and
    /// criterion, the wind turned to each direction, the limiting wind
    /// speed per direction by bisection (into OUT/level3-site/).
    #[arg(long, value_parser = scenario_path)]
    site: Option<PathBuf>,
    /// Level 3-site: the bisection's resolution and top, m/s.
    #[arg(long, default_value_t = 0.1)]
    site_resolution: f64,
    /// See --site-resolution.
    #[arg(long, default_value_t = 50.0)]
    site_top: f64,
}

fn scenario_path(s: &str) -> Result<PathBuf, String> {
    let p = PathBuf::from(s);
    if p.exists() || p.is_absolute() {
        return Ok(p);
    }
    let repo = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap_or(std::path::Path::new("."));
    let q = repo.join(&p);
    if q.exists() {
        return Ok(q);
    }
    let here = std::env::current_dir().unwrap_or_default();
    Err(format!(
        "{s}: not found in {} nor in the repository {}",
        here.display(),
        repo.display()
    ))
}

fn main() {
    dp_master::util::default_sigpipe();
    if let Err(e) = real_main() {
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}

/// `capability`: Levels 1 and 2, and with `--level 3` Level 3 (or
/// Level 3-site with `--site`).
fn capability_cmd(a: CapabilityArgs) -> Result<()> {
    let CapabilityArgs {
        scenario,
        out,
        level,
        base,
        controller,
        directions,
        cases,
        seeds,
        hours,
        max_position,
        max_heading,
        jobs,
        plan_only,
        site,
        site_resolution,
        site_top,
    } = a;
    let m = dp_studies::models::from_scenario(&scenario, &[], "plant", "controller")
        .map_err(anyhow::Error::msg)?;
    let md = dp_studies::capability::study(&m, &out).map_err(anyhow::Error::msg)?;
    print!("{md}");
    println!("wrote {}", out.join("capability.md").display());
    if level == 3 {
        let units = m.plant.vessel.unit_names();
        let cases = if cases.is_empty() {
            std::iter::once(None)
                .chain(units.into_iter().map(Some))
                .collect()
        } else {
            cases
                .into_iter()
                .map(|c| if c == "intact" { None } else { Some(c) })
                .collect()
        };
        let site_study = site.is_some();
        let o = dp_studies::level3::Options {
            scenario: site.unwrap_or(base),
            controller,
            out: out.join(if site_study { "level3-site" } else { "level3" }),
            directions: if directions.is_empty() {
                (0..36).map(|k| 10.0 * k as f64).collect()
            } else {
                directions
            },
            cases,
            seeds,
            hours,
            max_position,
            max_heading,
            jobs: jobs.unwrap_or_else(dp_studies::all_cores),
            progress: std::io::IsTerminal::is_terminal(&std::io::stderr()),
            master: dp_studies::level3::master_exe().map_err(anyhow::Error::msg)?,
            plan_only,
        };
        if site_study {
            if !(site_resolution > 0.0 && site_top > site_resolution) {
                anyhow::bail!("--site-resolution {site_resolution} and --site-top {site_top}: expected 0 < resolution < top");
            }
            let (md, _) = dp_studies::level3_site::study(&o, site_top, site_resolution)
                .map_err(anyhow::Error::msg)?;
            print!("{md}");
            println!("wrote {}", o.out.join("site.md").display());
            return Ok(());
        }
        let (md, _) = match dp_studies::level3::study(&o) {
            Ok(x) => x,
            Err(e) if e.starts_with(dp_studies::level3::PENDING) => {
                eprintln!("{e}");
                std::process::exit(3);
            }
            Err(e) => return Err(anyhow::Error::msg(e)),
        };
        print!("{md}");
        println!("wrote {}", o.out.join("level3.md").display());
    }
    Ok(())
}

fn real_main() -> Result<()> {
    match Cli::parse().cmd {
        Cmd::Report {
            scenario,
            variant,
            out,
            seeds,
            hours,
            depths,
            jobs,
            convergence,
            failure_seeds,
            headings,
            heading_seeds,
            design_seeds,
            sensitivity_seeds,
            tuning_seeds,
            compare,
            events,
        } => {
            let o = dp_studies::report::ReportOptions {
                scenario,
                variant: Some(variant),
                out,
                seeds,
                duration: hours * 3600.0,
                depths,
                convergence,
                failure_seeds,
                headings,
                heading_seeds,
                design_seeds,
                sensitivity_seeds,
                tuning_seeds,
                compare: (compare.to_str() != Some("none")).then_some(compare),
                events,
                jobs: jobs.unwrap_or_else(dp_studies::all_cores),
            };
            let p = dp_studies::report::report(&o).map_err(anyhow::Error::msg)?;
            println!("wrote {}", p.display());
        }
        Cmd::Equilibrium {
            scenario,
            out,
            step,
            set,
        } => {
            dp_studies::equilibrium::check_step(step).map_err(anyhow::Error::msg)?;
            let mut over = set
                .iter()
                .map(|s| dp_master::spec::parse_set(s))
                .collect::<Result<Vec<_>, _>>()
                .map_err(anyhow::Error::msg)?;
            over.push((
                "plant.env.wind_gusts".into(),
                dp_master::scenario::ValueSpec::Bool(false),
            ));
            let m = dp_studies::models::from_scenario(&scenario, &over, "plant", "controller")
                .map_err(anyhow::Error::msg)?;
            let md = dp_studies::equilibrium::study(&m, &scenario, &out, step)
                .map_err(anyhow::Error::msg)?;
            print!("{md}");
            println!("wrote {}", out.join("equilibrium.md").display());
        }
        Cmd::Capability(a) => capability_cmd(a)?,
        Cmd::WaveMotions { scenario, out } => {
            let m = dp_studies::models::from_scenario(&scenario, &[], "plant", "controller")
                .map_err(anyhow::Error::msg)?;
            let p = &m.plant.params;
            let md = dp_studies::wave_motions::study(&m.plant.vessel, p.hs, p.water_depth, &out)
                .map_err(anyhow::Error::msg)?;
            print!("{md}");
            println!("wrote {}", out.join("wave-motions.md").display());
        }
        Cmd::LoopAnalysis { scenario, out, set } => loop_analysis_cmd(&scenario, &out, &set)?,
        Cmd::ObserverDesign {
            scenario,
            out,
            seeds,
            hours,
            jobs,
        } => observer_design_cmd(scenario, &out, &seeds, hours, jobs)?,
        Cmd::WarmStart {
            scenario,
            settle,
            average,
            write,
        } => {
            let o = dp_studies::WarmStartOptions {
                settle,
                average,
                ..Default::default()
            };
            let w = dp_studies::warm_start(&scenario, &o).map_err(anyhow::Error::msg)?;
            print!("{}", w.toml());
            if write {
                let n = w
                    .write_into(&scenario, "plant", "controller")
                    .map_err(anyhow::Error::msg)?;
                println!("# wrote {n} values into {}", scenario.display());
            }
        }
    }
    Ok(())
}

/// `dp-studies loop-analysis`: margins and roots per channel and zone, the
/// Nyquist and sensitivity plots, loop.md and loop.csv.
fn observer_design_cmd(
    scenario: PathBuf,
    out: &std::path::Path,
    seeds: &str,
    hours: f64,
    jobs: Option<usize>,
) -> Result<()> {
    let (a, b) = seeds
        .split_once('-')
        .and_then(|(a, b)| Some((a.parse::<u64>().ok()?, b.parse::<u64>().ok()?)))
        .filter(|(a, b)| a <= b && *a >= 1)
        .ok_or_else(|| {
            anyhow::anyhow!("--seeds {seeds}: expected FIRST-LAST, 1 <= FIRST <= LAST")
        })?;
    if !(hours.is_finite() && hours > 0.0) {
        anyhow::bail!("--hours {hours}: expected a positive number");
    }
    let o = dp_studies::observer_design::Options {
        scenario,
        out: out.to_path_buf(),
        seeds: a..=b,
        duration: hours * 3600.0,
        jobs: jobs.unwrap_or_else(dp_studies::all_cores),
    };
    let md = dp_studies::observer_design::study(&o).map_err(anyhow::Error::msg)?;
    print!("{md}");
    println!("wrote {}", out.join("observer.md").display());
    Ok(())
}

fn loop_analysis_cmd(
    scenario: &std::path::Path,
    out: &std::path::Path,
    set: &[String],
) -> Result<()> {
    let over = set
        .iter()
        .map(|s| dp_master::spec::parse_set(s))
        .collect::<Result<Vec<_>, _>>()
        .map_err(anyhow::Error::msg)?;
    let mut over = over;
    // The mean weather: the linearisation is about the mean wind.
    over.push((
        "plant.env.wind_gusts".into(),
        dp_master::scenario::ValueSpec::Bool(false),
    ));
    let m = dp_studies::models::from_scenario(scenario, &over, "plant", "controller")
        .map_err(anyhow::Error::msg)?;
    let cases = dp_studies::loop_analysis::analyse(&m).map_err(anyhow::Error::msg)?;
    let table = dp_studies::loop_analysis::markdown(&cases);
    std::fs::create_dir_all(out)?;
    use dp_studies::loop_analysis::Channel;
    let mut md = format!(
        "# Loop analysis of {}\n\nCommand: `dp-studies loop-analysis {}{}`. The loop per channel and zone: wave filter, PID (zone gains), one-sample delay and zero-order hold, pitch servo, thrust gain g (delivered per asked-for thrust), the ship's mass with added mass m and its damping d linearised at rest in the scenario's mean weather (the plant's own force code). \"undamped\": the same loop with d = 0 (the paper's design model). Gain margins are factors on K at which a closed-loop root reaches the unit circle.\n\n{table}\n",
        scenario.display(),
        scenario.display(),
        set.iter().map(|s| format!(" --set {s}")).collect::<String>()
    );
    for ch in [Channel::X, Channel::Y, Channel::Psi] {
        let n = ch.name();
        dp_studies::loop_analysis::write_plots(&cases, ch, out).map_err(anyhow::Error::msg)?;
        md.push_str(&format!(
            "![Nyquist {n}](nyquist-{n}.svg) ![sensitivity {n}](sensitivity-{n}.svg)\n\n"
        ));
    }
    std::fs::write(out.join("loop.md"), &md)?;
    std::fs::write(out.join("loop.csv"), dp_studies::loop_analysis::csv(&cases))?;
    print!("{table}");
    println!("wrote {}", out.join("loop.md").display());
    Ok(())
}
