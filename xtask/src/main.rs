//! `cargo xtask package` builds the FMU binaries in release mode and writes
//! `target/fmu/<id>.fmu`; `cargo xtask md` regenerates `modelDescription/`;
//! `cargo xtask check-md` fails if `modelDescription/` is stale.

use anyhow::{bail, Context, Result};
use fmi2_export::ModelInfo;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

struct Fmu {
    package: &'static str,
    info: fn() -> &'static ModelInfo,
    resources: &'static str,
}

const FMUS: &[Fmu] = &[
    Fmu {
        package: "fmu-plant",
        info: dp_plant::model_info,
        resources: "fmu-plant/resources",
    },
    Fmu {
        package: "fmu-controller",
        info: dp_controller::model_info,
        resources: "fmu-controller/resources",
    },
    Fmu {
        package: "fmi2-oscillator",
        info: oscillator::model_info,
        resources: "",
    },
];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root().join("target"))
}

fn add_dir(z: &mut zip::ZipWriter<std::fs::File>, dir: &Path, prefix: &str) -> Result<()> {
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    let mut entries: Vec<_> = std::fs::read_dir(dir)?.filter_map(|e| e.ok()).collect();
    entries.sort_by_key(|e| e.file_name());
    for e in entries {
        let name = format!("{prefix}{}", e.file_name().to_string_lossy());
        if e.path().is_dir() {
            z.add_directory(format!("{name}/"), opts)?;
            add_dir(z, &e.path(), &format!("{name}/"))?;
        } else {
            z.start_file(name, opts)?;
            z.write_all(&std::fs::read(e.path())?)?;
        }
    }
    Ok(())
}

/// The time the FMUs are stamped with: SOURCE_DATE_EPOCH (reproducible
/// builds) or the last commit's time; none outside a git checkout.
fn build_time() -> Option<i64> {
    if let Ok(v) = std::env::var("SOURCE_DATE_EPOCH") {
        return v.trim().parse().ok();
    }
    let o = std::process::Command::new("git")
        .args(["log", "-1", "--format=%ct"])
        .output()
        .ok()?;
    String::from_utf8_lossy(&o.stdout).trim().parse().ok()
}

fn package() -> Result<()> {
    let mut cmd = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
    cmd.current_dir(root())
        .args(["build", "--release", "--quiet"]);
    for f in FMUS {
        cmd.args([
            "-p",
            f.package,
            "--features",
            &format!("{}/export", f.package),
        ]);
    }
    if !cmd.status().context("running cargo build")?.success() {
        bail!("cargo build --release of the FMU crates failed");
    }
    let out = target_dir().join("fmu");
    std::fs::create_dir_all(&out)?;
    for f in FMUS {
        let info = (f.info)();
        fmi2_export::xml::check_table(info).map_err(anyhow::Error::msg)?;
        let id = info.model_identifier;
        let so = target_dir().join("release").join(format!("lib{id}.so"));
        let path = out.join(format!("{id}.fmu"));
        let tmp = out.join(format!(".{id}.fmu.tmp"));
        let file =
            std::fs::File::create(&tmp).with_context(|| format!("creating {}", tmp.display()))?;
        let mut z = zip::ZipWriter::new(file);
        let opts = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Deflated);
        z.start_file("modelDescription.xml", opts)?;
        z.write_all(fmi2_export::xml::model_description_at(info, build_time()).as_bytes())?;
        z.add_directory("binaries/", opts)?;
        z.add_directory("binaries/linux64/", opts)?;
        z.start_file(format!("binaries/linux64/{id}.so"), opts)?;
        z.write_all(&std::fs::read(&so).with_context(|| format!("reading {}", so.display()))?)?;
        z.add_directory("resources/", opts)?;
        if !f.resources.is_empty() {
            add_dir(&mut z, &root().join(f.resources), "resources/")?;
        }
        z.finish()?;
        std::fs::rename(&tmp, &path)?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

fn md(check: bool) -> Result<()> {
    let dir = root().join("modelDescription");
    let mut stale = Vec::new();
    for f in FMUS.iter().filter(|f| !f.resources.is_empty()) {
        let info = (f.info)();
        let p = dir.join(format!("{}.xml", info.model_identifier));
        let want = info.model_description();
        if check {
            if std::fs::read_to_string(&p).ok().as_deref() != Some(want.as_str()) {
                stale.push(p.display().to_string());
            }
        } else {
            std::fs::write(&p, want)?;
            println!("wrote {}", p.display());
        }
    }
    if !stale.is_empty() {
        bail!(
            "stale model descriptions (run `cargo xtask md`): {}",
            stale.join(", ")
        );
    }
    Ok(())
}

fn main() -> Result<()> {
    match std::env::args().nth(1).as_deref() {
        Some("package") => package(),
        Some("md") => md(false),
        Some("check-md") => md(true),
        _ => bail!("usage: cargo xtask package | md | check-md"),
    }
}
