//! `dp-master`: the command line of the co-simulation master.

use anyhow::{anyhow, bail, Result};
use clap::{Parser, Subcommand};
use dp_master::campaign::Campaign;
use dp_master::scenario::Scenario;
use dp_master::simulate::{simulate, SimulateOptions};
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "dp-master",
    version,
    about = "Co-simulation master for FMI 2.0 Co-Simulation FMUs"
)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Simulate one FMU (like `fmpy simulate`).
    Simulate(SimulateArgs),
    /// Run a scenario (TOML, an SSP .ssd/.ssp, or an OspSystemStructure.xml) into a folder.
    Run(RunArgs),
    /// Write the system of a scenario as SSP (.ssd, or .ssp with the FMUs inside).
    ExportSsp {
        /// The scenario (TOML) whose system is written.
        scenario: PathBuf,
        /// The file to write: `.ssd` (FMU sources relative to it) or `.ssp`.
        output: PathBuf,
    },
    /// Write the system of a scenario as an OspSystemStructure.xml for
    /// libcosim's `cosim run` (start values in SI, FMU paths relative to it).
    ExportOsp {
        /// The scenario (TOML) whose system is written.
        scenario: PathBuf,
        /// The file to write (its folder is made if it is not there).
        output: PathBuf,
    },
    /// Show an FMU's interface.
    Info {
        /// The FMU (.fmu or unpacked folder).
        fmu: PathBuf,
    },
    /// Check an FMU without running it: its model description against the
    /// FMI 2.0 rules this master checks (and fmpy's ModelStructure rules),
    /// and a binary for this platform. Prints each problem and their
    /// number; exits 1 when there are any.
    Validate {
        /// The FMU (.fmu or unpacked folder).
        fmu: PathBuf,
    },
    /// Campaigns: plan, run, collect.
    Campaign {
        #[command(subcommand)]
        cmd: CampaignCmd,
    },
}

#[derive(Subcommand)]
enum CampaignCmd {
    /// Write the case list (cases.json).
    Plan {
        /// The campaign file (TOML).
        file: PathBuf,
        /// Output folder (default: the campaign file's `output`).
        #[arg(long, visible_alias = "output-dir")]
        out: Option<PathBuf>,
    },
    /// Run all incomplete cases in parallel, or exactly one with --index.
    Run(CampaignRunArgs),
    /// Aggregate case summaries into summary.csv.
    Collect {
        /// The campaign file (TOML).
        file: PathBuf,
        /// Output folder (default: the campaign file's `output`).
        #[arg(long, visible_alias = "output-dir")]
        out: Option<PathBuf>,
    },
}

/// The options of `simulate`.
#[derive(clap::Args)]
struct SimulateArgs {
    /// The FMU (.fmu or unpacked folder).
    fmu: PathBuf,
    /// Start time, s (default: the FMU's DefaultExperiment, else 0).
    #[arg(long)]
    start_time: Option<f64>,
    /// Stop time, s (default: the FMU's DefaultExperiment, else start + 1).
    #[arg(long)]
    stop_time: Option<f64>,
    /// Communication step (fmpy: --output-interval, which for a
    /// co-simulation FMU is the communication step).
    #[arg(long, visible_alias = "output-interval")]
    step_size: Option<f64>,
    /// Input CSV, time column first (fmpy: --input-file).
    #[arg(long, visible_alias = "input-file")]
    input: Option<PathBuf>,
    /// NAME=VALUE (units allowed: "env.wind_speed=45 kt").
    #[arg(long = "start-value", value_name = "NAME=VALUE")]
    start_values: Vec<String>,
    /// fmpy's form: NAME VALUE [NAME VALUE ...].
    #[arg(long = "start-values", num_args = 2.., value_names = ["NAME", "VALUE"])]
    start_values_pairs: Vec<String>,
    /// Output variables, space- or comma-separated (default: all outputs).
    #[arg(long, num_args = 1.., value_delimiter = ',')]
    output_variables: Vec<String>,
    /// Output CSV (fmpy: --output-file).
    #[arg(long, visible_alias = "output-file", default_value = "out.csv")]
    output: PathBuf,
    /// FMU messages shown: error, warning (default), info, debug.
    #[arg(long, default_value = "warning")]
    log_level: fmi2_import::LogLevel,
    /// fmpy's flags for the FMU's own logging: both show every message
    /// (log level debug).
    #[arg(long)]
    fmi_logging: bool,
    /// See --fmi-logging.
    #[arg(long)]
    debug_logging: bool,
    /// Validate the FMU first (as `validate`); stop if it has problems.
    #[arg(long)]
    validate: bool,
    /// Give up after this many seconds of wall time (the rows written
    /// so far stay in the output).
    #[arg(long)]
    timeout: Option<f64>,
}

/// The options of `run`.
#[derive(clap::Args)]
struct RunArgs {
    /// The scenario: TOML, an SSP .ssd/.ssp, or an OspSystemStructure.xml.
    scenario: PathBuf,
    /// Output folder (cosim: --output-dir).
    #[arg(long, visible_alias = "output-dir", short = 'o', default_value = "out")]
    out: PathBuf,
    /// Override a value: "instance.variable=VALUE".
    #[arg(long = "set", value_name = "NAME=VALUE")]
    set: Vec<String>,
    /// Start at this time instead of the scenario's, s (cosim's option).
    #[arg(long)]
    begin_time: Option<f64>,
    /// Stop at this time instead of the scenario's, s.
    #[arg(long, conflicts_with = "duration")]
    end_time: Option<f64>,
    /// Run for this long from the start, s.
    #[arg(long)]
    duration: Option<f64>,
    /// The base step, s, instead of the system's (needed for an SSD
    /// without an osp:FixedStepAlgorithm annotation).
    #[arg(long)]
    base_step: Option<f64>,
    /// Print "N % complete, t = ..." lines to stderr as the run goes
    /// (without it: a progress bar when stderr is a terminal).
    #[arg(long)]
    progress: bool,
    /// cosim's machine-readable progress: lines "@progress n t d" on stdout
    /// for n = 0..N (N the resolution, 10 when not given), t the time and d
    /// the time simulated, both with six decimals.
    #[arg(long, value_name = "RESOLUTION", num_args = 0..=1, default_missing_value = "10")]
    mr_progress: Option<u32>,
    /// Exit with code 5 when the run's verdict is not `pass` (fail, lost,
    /// incomplete), for a CI that gates on station keeping.
    #[arg(long)]
    fail_on_verdict: bool,
    /// End the run when its verdict becomes lost (a "lost" bound passed),
    /// as the scenario's `[verdict] stop_when_lost = true` does.
    #[arg(long)]
    stop_when_lost: bool,
    /// FMU messages shown: error, warning, info, debug (default: the
    /// scenario's log_level, else warning).
    #[arg(long)]
    log_level: Option<fmi2_import::LogLevel>,
}

/// The options of `campaign run`.
#[derive(clap::Args)]
struct CampaignRunArgs {
    /// The campaign file (TOML).
    file: PathBuf,
    /// Output folder (default: the campaign file's `output`).
    #[arg(long, visible_alias = "output-dir")]
    out: Option<PathBuf>,
    /// Run exactly this case (0-based), in this process: what a job array's
    /// task does.
    #[arg(long)]
    index: Option<usize>,
    /// Parallel cases (default: all cores).
    #[arg(long)]
    jobs: Option<usize>,
    /// Remove all case folders first and run every case again.
    #[arg(long)]
    fresh: bool,
}

fn kv(s: &str) -> Result<(String, String)> {
    s.split_once('=')
        .map(|(a, b)| (a.trim().to_string(), b.trim().to_string()))
        .ok_or_else(|| anyhow!("{s:?}: expected NAME=VALUE"))
}

/// Exit codes: 0 success; 1 an error (the message says which); 2 a usage
/// error (clap: an unknown option, a missing argument); 3 a campaign case
/// child that found its parent gone (internal); 4 a campaign that ran to
/// its end with failed cases (the other cases' results are complete), or a
/// `campaign collect` whose table has missing or stale cases.
const EXIT_FAILED_CASES: i32 = 4;

/// `run --fail-on-verdict`: the run completed but its verdict is not pass
/// (fail, lost, incomplete).
const EXIT_VERDICT: i32 = 5;

fn main() {
    dp_master::util::default_sigpipe();
    if let Err(e) = real_main() {
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}

fn real_main() -> Result<()> {
    let cli = Cli::parse();
    dp_master::signals::install();
    match cli.cmd {
        Cmd::Simulate(a) => simulate_cmd(a)?,
        Cmd::Run(a) => run_cmd(a)?,
        Cmd::ExportSsp { scenario, output } => {
            dp_master::export::ssp(&scenario, &output).map_err(anyhow::Error::msg)?;
            println!("wrote {}", output.display());
        }
        Cmd::ExportOsp { scenario, output } => {
            // Its folder made, as `run --out` makes its own.
            if let Some(d) = output.parent().filter(|d| !d.as_os_str().is_empty()) {
                std::fs::create_dir_all(d)?;
            }
            dp_master::export::osp(&scenario, &output).map_err(anyhow::Error::msg)?;
            println!("wrote {}", output.display());
        }
        Cmd::Info { fmu } => {
            let f = fmi2_import::Fmu::inspect(&fmu)?;
            print!("{}", fmi2_import::describe(&f.md, &f.platforms));
        }
        Cmd::Validate { fmu } => {
            let problems = fmi2_import::validate(&fmu);
            for p in &problems {
                println!("{p}");
            }
            println!(
                "{}: {} problem{}",
                fmu.display(),
                problems.len(),
                if problems.len() == 1 { "" } else { "s" }
            );
            if !problems.is_empty() {
                std::process::exit(1);
            }
        }
        Cmd::Campaign { cmd } => match cmd {
            CampaignCmd::Plan { file, out } => {
                let c = Campaign::load(&file, out.as_deref()).map_err(anyhow::Error::msg)?;
                let p = c.plan().map_err(anyhow::Error::msg)?;
                println!("{} cases; wrote {}", c.cases.len(), p.display());
            }
            CampaignCmd::Run(a) => campaign_run_cmd(a)?,
            CampaignCmd::Collect { file, out } => {
                let c = Campaign::load(&file, out.as_deref()).map_err(anyhow::Error::msg)?;
                let r = c.collect().map_err(anyhow::Error::msg)?;
                println!("wrote {}", r.path.display());
                // A table with holes is not a finished campaign.
                let list = |v: &[usize]| {
                    v.iter()
                        .map(|i| i.to_string())
                        .collect::<Vec<_>>()
                        .join(", ")
                };
                if !r.missing.is_empty() {
                    eprintln!(
                        "{} of {} cases have no results yet: {}",
                        r.missing.len(),
                        c.cases.len(),
                        list(&r.missing)
                    );
                }
                if !r.stale.is_empty() {
                    eprintln!(
                        "{} cases hold another case's results (stale): {}",
                        r.stale.len(),
                        list(&r.stale)
                    );
                }
                if !r.missing.is_empty() || !r.stale.is_empty() {
                    std::process::exit(EXIT_FAILED_CASES);
                }
            }
        },
    }
    Ok(())
}

fn simulate_cmd(a: SimulateArgs) -> Result<()> {
    let SimulateArgs {
        fmu,
        start_time,
        stop_time,
        step_size,
        input,
        start_values,
        start_values_pairs,
        output_variables,
        output,
        log_level,
        fmi_logging,
        debug_logging,
        validate,
        timeout,
    } = a;
    let mut sv = start_values
        .iter()
        .map(|s| kv(s))
        .collect::<Result<Vec<_>>>()?;
    if start_values_pairs.len() % 2 != 0 {
        bail!(
            "--start-values takes NAME VALUE pairs; {} words given",
            start_values_pairs.len()
        );
    }
    sv.extend(
        start_values_pairs
            .chunks(2)
            .map(|c| (c[0].clone(), c[1].clone())),
    );
    if validate {
        let problems = fmi2_import::validate(&fmu);
        for p in &problems {
            eprintln!("{p}");
        }
        if !problems.is_empty() {
            bail!(
                "{}: {} problems; not simulated",
                fmu.display(),
                problems.len()
            );
        }
    }
    let log_level = if fmi_logging || debug_logging {
        fmi2_import::LogLevel::Debug
    } else {
        log_level
    };
    if let Some(secs) = timeout {
        let out = output.clone();
        std::thread::spawn(move || {
            std::thread::sleep(std::time::Duration::from_secs_f64(secs.max(0.0)));
            eprintln!(
                "error: --timeout {secs} s passed; the rows written so far are in {}",
                out.display()
            );
            std::process::exit(1);
        });
    }
    let o = SimulateOptions {
        start: start_time,
        stop: stop_time,
        step: step_size,
        input: input.as_deref(),
        start_values: sv,
        outputs: output_variables,
        output: &output,
        log_level,
    };
    let rows = simulate(&fmu, &o).map_err(anyhow::Error::msg)?;
    println!("wrote {} ({rows} rows)", output.display());
    Ok(())
}

fn run_cmd(a: RunArgs) -> Result<()> {
    let RunArgs {
        scenario,
        out,
        set,
        begin_time,
        end_time,
        duration,
        progress,
        mr_progress,
        fail_on_verdict,
        stop_when_lost,
        base_step,
        log_level,
    } = a;
    let mut sc = Scenario::load(&scenario).map_err(anyhow::Error::msg)?;
    if stop_when_lost {
        match sc.verdict.as_mut() {
            Some(v) => v.stop_when_lost = true,
            None => bail!(
                "{}: --stop-when-lost, but the scenario has no [verdict] to become lost",
                scenario.display()
            ),
        }
    }
    if let Some(l) = log_level {
        sc.log_level = l;
    }
    if let Some(t) = begin_time {
        sc.system.start = t;
    }
    if let Some(t) = end_time {
        sc.system.stop = t;
    }
    if let Some(d) = duration {
        sc.system.stop = sc.system.start + d;
    }
    if let Some(h) = base_step {
        sc.system.base_step = h;
    }
    if sc.system.stop <= sc.system.start {
        bail!(
            "{}: the run would end at {} s, not after its start {} s",
            scenario.display(),
            sc.system.stop,
            sc.system.start
        );
    }
    sc.progress = match mr_progress {
        Some(n) => dp_master::progress::ProgressOutput::MachineReadable(n.max(1)),
        None => dp_master::progress::ProgressOutput::choose(
            progress,
            std::io::IsTerminal::is_terminal(&std::io::stderr()),
        ),
    };
    let mut ov = Vec::new();
    for s in &set {
        ov.push(dp_master::spec::parse_set(s).map_err(anyhow::Error::msg)?);
    }
    let r = dp_master::run::run_scenario(&sc, &ov, &out).map_err(anyhow::Error::msg)?;
    for f in &r.files {
        println!("wrote {}", f.display());
    }
    // In the scenario's order (the summary's map is sorted by name).
    for h in &sc.headlines {
        if let Some(v) = r.summary.headline.get(&h.name) {
            println!("{:>40}: {v:.4}", h.name);
        }
    }
    println!(
        "simulated {} s (t = {} s to {} s) in {:.2} s wall time",
        r.summary.last_time - sc.system.start,
        sc.system.start,
        r.summary.last_time,
        r.summary.wall_time
    );
    if let Some(v) = &r.summary.verdict {
        for l in v.describe() {
            println!("{l}");
        }
    }
    if let Some(e) = &r.summary.ended {
        println!("{e}; the results up to then are complete");
    }
    if let Some(e) = &r.summary.error {
        bail!("the run stopped early: {e}");
    }
    if fail_on_verdict {
        if let Some(v) = r.summary.verdict.as_ref().filter(|v| v.result != "pass") {
            eprintln!(
                "verdict {}: exit {EXIT_VERDICT} (--fail-on-verdict)",
                v.result
            );
            std::process::exit(EXIT_VERDICT);
        }
    }
    Ok(())
}

fn campaign_run_cmd(a: CampaignRunArgs) -> Result<()> {
    let CampaignRunArgs {
        file,
        out,
        index,
        jobs,
        fresh,
    } = a;
    if fresh && index.is_some() {
        bail!("--fresh removes every case folder; it cannot go with --index");
    }
    let c = Campaign::load(&file, out.as_deref()).map_err(anyhow::Error::msg)?;
    match index {
        Some(i) => {
            dp_master::campaign::die_with_parent();
            let s = c.run_case(i).map_err(anyhow::Error::msg)?;
            if let Some(e) = s.error {
                bail!("case {i} failed: {e}");
            }
            println!(
                "case {i}: {}{}; wrote {}",
                s.status,
                s.verdict
                    .as_ref()
                    .map(|v| format!(", verdict {}", v.result))
                    .unwrap_or_default(),
                c.case_dir(&c.cases[i]).display()
            );
        }
        None => {
            let jobs = jobs.unwrap_or_else(|| {
                std::thread::available_parallelism()
                    .map(|n| n.get())
                    .unwrap_or(1)
            });
            let exe = std::env::current_exe()?;
            let (ran, skipped, failures) = c
                .run_all(
                    &exe,
                    jobs,
                    std::io::IsTerminal::is_terminal(&std::io::stderr()),
                    fresh,
                )
                .map_err(anyhow::Error::msg)?;
            // The failed cases are listed whatever happens to the table.
            for f in &failures {
                eprintln!("failed: {f}");
            }
            let p = c.collect().map_err(anyhow::Error::msg)?.path;
            println!(
                "{ran} cases run, {skipped} already complete, {} failed; wrote {}",
                failures.len(),
                p.display()
            );
            if !failures.is_empty() {
                std::process::exit(EXIT_FAILED_CASES);
            }
        }
    }
    Ok(())
}
