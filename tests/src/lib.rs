//! Helpers for the integration tests: where the packaged FMUs are, and an
//! in-process closed loop of plant and controller (the same models the
//! FMUs wrap) for quick studies.

use std::path::{Path, PathBuf};

/// The workspace root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

/// Path of a packaged FMU (`cargo xtask package` writes them).
pub fn fmu(id: &str) -> PathBuf {
    let t = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root().join("target"));
    let p = t.join("fmu").join(format!("{id}.fmu"));
    assert!(
        p.is_file(),
        "{} missing: run `cargo xtask package` first (the test command does)",
        p.display()
    );
    p
}

/// The release build of the master (the test command builds it).
pub fn master_exe() -> PathBuf {
    let t = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root().join("target"));
    let p = t.join("release").join("dp-master");
    assert!(
        p.is_file(),
        "{} missing: run `cargo build --release -p dp-master` (the test command does)",
        p.display()
    );
    p
}

/// `dp-master ARGS` run in `dir` with extra environment variables: whether
/// it succeeded, and its stdout followed by its stderr.
pub fn master_output(dir: &Path, args: &[&str], env: &[(&str, &str)]) -> (bool, String) {
    output_of(&master_exe(), dir, args, env)
}

/// A program run in `dir` with extra environment variables: whether it
/// succeeded, and its stdout followed by its stderr.
pub fn output_of(exe: &Path, dir: &Path, args: &[&str], env: &[(&str, &str)]) -> (bool, String) {
    let o = std::process::Command::new(exe)
        .args(args)
        .current_dir(dir)
        .envs(env.iter().copied())
        .output()
        .unwrap();
    (
        o.status.success(),
        format!(
            "{}{}",
            String::from_utf8_lossy(&o.stdout),
            String::from_utf8_lossy(&o.stderr)
        ),
    )
}

/// Run `cmd` to its end and assert that it succeeded (the panic shows its
/// standard error); its output.
#[track_caller]
pub fn succeeded(cmd: &mut std::process::Command) -> std::process::Output {
    let o = cmd.output().expect("start the command");
    assert!(
        o.status.success(),
        "{cmd:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

/// Run the master with arguments; returns (success, stdout, stderr).
pub fn master(args: &[&str], dir: &std::path::Path) -> (bool, String, String) {
    let o = std::process::Command::new(master_exe())
        .args(args)
        .current_dir(dir)
        .output()
        .expect("run dp-master");
    (
        o.status.success(),
        String::from_utf8_lossy(&o.stdout).to_string(),
        String::from_utf8_lossy(&o.stderr).to_string(),
    )
}

/// Read a CSV written by the master: header and rows of numbers.
pub fn read_csv(path: &std::path::Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(|s| s.trim_matches('"').to_string())
        .collect();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|x| x.parse::<f64>().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    (header, rows)
}

/// A fresh scratch folder under target/test-scratch.
pub fn scratch(name: &str) -> PathBuf {
    let p = root().join("target").join("test-scratch").join(name);
    let _ = std::fs::remove_dir_all(&p);
    std::fs::create_dir_all(&p).unwrap();
    p
}

/// Recorded time series of a run.
pub struct Series {
    /// Column names ("instance.variable").
    pub names: Vec<String>,
    /// Sample times.
    pub time: Vec<f64>,
    /// Columns.
    pub data: Vec<Vec<f64>>,
}

impl Series {
    /// A column by name.
    pub fn col(&self, name: &str) -> &[f64] {
        let i = self
            .names
            .iter()
            .position(|n| n == name)
            .unwrap_or_else(|| panic!("no column {name}; have {:?}", self.names));
        &self.data[i]
    }
}

struct Mem<'a>(&'a mut Series, Vec<dp_master::record::Signal>);

impl dp_master::algorithm::Observer for Mem<'_> {
    fn signals(&self) -> Vec<dp_master::record::Signal> {
        self.1.clone()
    }
    fn sample(&mut self, _tick: u64, t: f64, values: &[f64]) -> Result<(), String> {
        self.0.time.push(t);
        for (k, x) in values.iter().enumerate() {
            self.0.data[k].push(*x);
        }
        Ok(())
    }
}

/// Run a scenario given as TOML text in memory; `{plant}`, `{controller}`
/// and `{oscillator}` stand for the packaged FMUs. Panics with the
/// master's message on any error.
pub fn run_toml(toml: &str) -> Series {
    try_run_toml(toml).unwrap_or_else(|e| panic!("{e}"))
}

/// [`run_toml`] returning the error.
pub fn try_run_toml(toml: &str) -> Result<Series, String> {
    let text = toml
        .replace("{plant}", &fmu("dp_plant").display().to_string())
        .replace("{controller}", &fmu("dp_controller").display().to_string())
        .replace(
            "{modern}",
            &fmu("dp_controller_modern").display().to_string(),
        )
        .replace("{oscillator}", &fmu("oscillator").display().to_string());
    let sc = dp_master::scenario::Scenario::parse(&text, &root().join("tests/inline.toml"))?;
    let mut b = dp_master::scenario::build(&sc, &[])?;
    let mut s = Series {
        names: b.signals.iter().map(|x| x.column.clone()).collect(),
        time: vec![],
        data: vec![vec![]; b.signals.len()],
    };
    let sig = b.signals.clone();
    let mut m = Mem(&mut s, sig);
    dp_master::algorithm::run(
        &mut b.system,
        &b.stepping,
        &b.events,
        &mut [&mut m],
        b.interval,
    )
    .map_err(|e| e.to_string())?;
    Ok(s)
}

/// Plant and controller (`controller`: a placeholder, "{controller}" or
/// "{modern}") connected by name, stepped every 0.5 s, for `stop` s with
/// the `values` and `events` (TOML lines), recording `record` every 0.5 s.
pub fn closed_loop(
    controller: &str,
    stop: f64,
    values: &str,
    events: &str,
    record: &[&str],
) -> Series {
    run_toml(&format!(
        r#"stop = {stop}
base_step = 0.5
connect_by_name = true
[[instance]]
name = "plant"
fmu = "{{plant}}"
[[instance]]
name = "controller"
fmu = "{controller}"
[values]
{values}
{events}
[record]
interval = 0.5
variables = [{}]
"#,
        record
            .iter()
            .map(|v| format!("\"{v}\""))
            .collect::<Vec<_>>()
            .join(", ")
    ))
}

/// Mean of a slice.
pub fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

/// Population standard deviation.
pub fn std(x: &[f64]) -> f64 {
    let m = mean(x);
    (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / x.len() as f64).sqrt()
}

/// The Pelican data set.
pub fn vessel() -> dp_plant::data::Vessel {
    dp_plant::data::Vessel::load(&root().join("fmu-plant/resources/vessels/pelican/vessel.toml"))
        .unwrap()
}

/// The plant and controller models in-process (no FMI): the Pelican with
/// `p`, the controller with its default parameters.
pub fn models(
    p: dp_plant::plant::Params,
) -> (
    dp_plant::plant::Plant,
    dp_controller::controller::Controller,
    dp_controller::controller::Params,
) {
    let plant = dp_plant::plant::Plant::new(vessel(), p).unwrap();
    let data = dp_controller::data::ControllerData::load(
        &root().join("fmu-controller/resources/controller.toml"),
    )
    .unwrap();
    let cp = dp_controller::fmu::params(&fmi2_export::Values::from_table(dp_controller::fmu::VARS));
    (plant, dp_controller::controller::Controller::new(data), cp)
}

/// The controller's inputs from the plant's outputs, as the connections by
/// name carry them, with the reference at the well-head.
pub fn sensor_inputs(o: &dp_plant::plant::Outputs) -> dp_controller::controller::Inputs {
    dp_controller::controller::Inputs {
        pos: o.sensor_pos,
        heading: o.sensor_heading,
        wind_speed: o.sensor_wind_speed,
        wind_dir: o.sensor_wind_dir,
        reference: [0.0; 3],
    }
}

/// Assert that a failed FMI call logged a message holding every one of
/// `parts` (the panic shows the call's error and all its messages).
#[track_caller]
pub fn assert_logged(e: &fmi2_import::CallError, parts: &[&str]) {
    assert!(
        e.messages
            .iter()
            .any(|m| parts.iter().all(|p| m.contains(p))),
        "no message with all of {parts:?} in: {e}"
    );
}

/// Assert that an instance's log has a record holding every one of `parts`.
#[track_caller]
pub fn assert_in_log(log: &[fmi2_import::LogRecord], parts: &[&str]) {
    assert!(
        log.iter()
            .any(|r| parts.iter().all(|p| r.message.contains(p))),
        "no log record with all of {parts:?} in: {:?}",
        log.iter().map(|r| &r.message).collect::<Vec<_>>()
    );
}

/// An edit of an archive entry: new bytes, or `None` to drop it.
pub type Edit<'a> = &'a dyn Fn(&str, Vec<u8>) -> Option<Vec<u8>>;

/// Copy an FMU archive, changing entries: `edit(name, bytes)` returns the
/// new bytes (or `None` to drop the entry); `extra` entries are appended.
pub fn repack(src: &Path, dst: &Path, edit: Edit, extra: &[(&str, Vec<u8>)]) {
    use std::io::{Read, Write};
    let mut z = zip::ZipArchive::new(std::fs::File::open(src).unwrap()).unwrap();
    let mut w = zip::ZipWriter::new(std::fs::File::create(dst).unwrap());
    let o = zip::write::SimpleFileOptions::default();
    for k in 0..z.len() {
        let mut e = z.by_index(k).unwrap();
        let name = e.name().to_string();
        if e.is_dir() {
            continue;
        }
        let mut b = Vec::new();
        e.read_to_end(&mut b).unwrap();
        if let Some(b) = edit(&name, b) {
            w.start_file(name, o).unwrap();
            w.write_all(&b).unwrap();
        }
    }
    for (n, b) in extra {
        w.start_file(*n, o).unwrap();
        w.write_all(b).unwrap();
    }
    w.finish().unwrap();
}
