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
        #[arg(default_value = "scenarios/storm.toml")]
        scenario: PathBuf,
        /// The variant at the paper's literal heading.
        #[arg(long, default_value = "scenarios/storm-heading0.toml")]
        variant: PathBuf,
        /// Output folder.
        #[arg(long, default_value = "out/report")]
        out: PathBuf,
        /// Seeds 1..=N.
        #[arg(long, default_value_t = 10)]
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

fn main() {
    if let Err(e) = real_main() {
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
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
                jobs: jobs.unwrap_or_else(|| {
                    std::thread::available_parallelism()
                        .map(|n| n.get())
                        .unwrap_or(1)
                }),
            };
            let p = dp_studies::report::report(&o).map_err(anyhow::Error::msg)?;
            println!("wrote {}", p.display());
        }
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
                let n = w.write_into(&scenario).map_err(anyhow::Error::msg)?;
                println!("# wrote {n} values into {}", scenario.display());
            }
        }
    }
    Ok(())
}
