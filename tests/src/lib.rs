//! Helpers for the integration tests: where the packaged FMUs are, and an
//! in-process closed loop of plant and controller (the same models the
//! FMUs wrap) for quick studies.

use std::path::PathBuf;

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
