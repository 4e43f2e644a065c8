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
