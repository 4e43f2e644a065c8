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
