//! `cargo xtask package` builds the FMU binaries in release mode and writes
//! `target/fmu/<id>.fmu`; `cargo xtask md` regenerates `modelDescription/`;
//! `cargo xtask check-md` fails if `modelDescription/` is stale.
//!
//! The packaged linux64 binaries are built against glibc 2.17 (CentOS 7,
//! RHEL 7 and every later Linux) with `cargo zigbuild` from the build venv
//! that `scripts/setup-build.sh` creates (`.venv-build`, pinned in
//! `tools/build-requirements.txt`). `cargo xtask package --native` builds
//! with the host's toolchain instead: the binaries then need this machine's
//! glibc (2.34 or later here). On Windows and macOS the host build is the
//! only one (`binaries/win64/<id>.dll`, `binaries/darwin64/<id>.dylib`).

use anyhow::{bail, Context, Result};
use fmi2_export::ModelInfo;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

struct Fmu {
    package: &'static str,
    info: fn() -> &'static ModelInfo,
    resources: &'static str,
    /// The FMU's OspModelDescription (OSP-IS variable groups), written
    /// beside the .fmu as libcosim looks for it, from this template: each
    /// line with the unit placeholder repeated per unit (`units`); empty: none.
    osp: &'static str,
    /// The units the FMU was built with (its data set's).
    units: &'static [&'static str],
    /// The model's prose for `documentation/index.html` (an HTML fragment).
    about: &'static str,
}

const FMUS: &[Fmu] = &[
    Fmu {
        package: "fmu-plant",
        info: dp_plant::model_info,
        resources: "fmu-plant/resources",
        osp: "fmu-plant/osp/dp_plant_OspModelDescription.xml.in",
        units: &dp_plant::data::UNIT_NAMES,
        about: "fmu-plant/doc/about.html",
    },
    Fmu {
        package: "fmu-controller",
        info: dp_controller::model_info,
        resources: "fmu-controller/resources",
        osp: "fmu-controller/osp/dp_controller_OspModelDescription.xml.in",
        units: &dp_controller::data::UNIT_NAMES,
        about: "fmu-controller/doc/about.html",
    },
    Fmu {
        package: "fmu-controller-modern",
        info: dp_controller_modern::model_info,
        resources: "fmu-controller-modern/resources",
        osp: "fmu-controller-modern/osp/dp_controller_modern_OspModelDescription.xml.in",
        units: &dp_controller_modern::data::UNIT_NAMES,
        about: "fmu-controller-modern/doc/about.html",
    },
    Fmu {
        package: "fmi2-oscillator",
        info: oscillator::model_info,
        resources: "",
        osp: "",
        units: &[],
        about: "fmi2-export/oscillator/doc/about.html",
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

/// The glibc baseline of the packaged binaries (cargo-zigbuild's target suffix).
const GLIBC_BASELINE: &str = "2.17";
/// The Rust target of the packaged linux64 binaries.
const LINUX64: &str = "x86_64-unknown-linux-gnu";

/// `cargo-zigbuild` from the build venv, or from PATH.
fn zigbuild() -> Option<PathBuf> {
    let venv = root().join(".venv-build").join("bin");
    if venv.join("cargo-zigbuild").is_file() {
        return Some(venv);
    }
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path).find(|d| d.join("cargo-zigbuild").is_file())
}

/// The FMI 2.0 platform folder of this host and the name cargo gives the
/// cdylib of model identifier `id` there.
fn host_platform(id: &str) -> (&'static str, String) {
    if cfg!(windows) {
        ("win64", format!("{id}.dll"))
    } else if cfg!(target_os = "macos") {
        ("darwin64", format!("lib{id}.dylib"))
    } else {
        ("linux64", format!("lib{id}.so"))
    }
}

fn package(native: bool) -> Result<()> {
    // Only Linux has the glibc-baseline build; elsewhere the host build is it.
    let native = native || !cfg!(target_os = "linux");
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut cmd = Command::new(&cargo);
    cmd.current_dir(root());
    let so_dir = if native {
        cmd.args(["build", "--release", "--quiet"]);
        target_dir().join("release")
    } else {
        let Some(bin) = zigbuild() else {
            bail!(
                "cargo-zigbuild not found (in .venv-build/bin or on PATH): run \
                 scripts/setup-build.sh to install it, or `cargo xtask package --native` \
                 for binaries that need this machine's glibc"
            );
        };
        // python-zig and cargo-zigbuild must both be on PATH.
        let path = std::env::var_os("PATH").unwrap_or_default();
        let mut dirs = vec![bin];
        dirs.extend(std::env::split_paths(&path));
        cmd.env("PATH", std::env::join_paths(dirs)?);
        cmd.args(["zigbuild", "--release", "--quiet", "--target"])
            .arg(format!("{LINUX64}.{GLIBC_BASELINE}"));
        target_dir().join(LINUX64).join("release")
    };
    // One build per FMU: the export feature of one FMU crate must not reach
    // another that links it as a library (dp_controller_modern links
    // dp_controller; cargo unifies the features of one invocation).
    for f in FMUS {
        let mut c = Command::new(cmd.get_program());
        c.current_dir(root())
            .args(cmd.get_args())
            .envs(cmd.get_envs().filter_map(|(k, v)| v.map(|v| (k, v))))
            .args([
                "-p",
                f.package,
                "--features",
                &format!("{}/export", f.package),
            ]);
        if !c.status().context("running cargo build")?.success() {
            bail!("cargo build --release of {} failed", f.package);
        }
    }
    let out = target_dir().join("fmu");
    std::fs::create_dir_all(&out)?;
    for f in FMUS {
        let info = (f.info)();
        fmi2_export::xml::check_table(info).map_err(anyhow::Error::msg)?;
        let id = info.model_identifier;
        let (platform, built) = host_platform(id);
        let so = so_dir.join(&built);
        let ext = built.rsplit('.').next().unwrap_or_default();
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
        z.add_directory(format!("binaries/{platform}/"), opts)?;
        z.start_file(format!("binaries/{platform}/{id}.{ext}"), opts)?;
        z.write_all(&std::fs::read(&so).with_context(|| format!("reading {}", so.display()))?)?;
        // The FMU's documentation, generated from its variable table.
        z.add_directory("documentation/", opts)?;
        z.start_file("documentation/index.html", opts)?;
        let about = root().join(f.about);
        let about = std::fs::read_to_string(&about)
            .with_context(|| format!("reading {}", about.display()))?;
        z.write_all(fmi2_export::doc::index_html(info, &about).as_bytes())?;
        z.add_directory("resources/", opts)?;
        if !f.resources.is_empty() {
            add_dir(&mut z, &root().join(f.resources), "resources/")?;
            // The account of the data and their sources, which the data
            // files cite, goes with them (one text, in docs/).
            z.start_file("resources/modelling-data.md", opts)?;
            let doc = root().join("docs/modelling-data.md");
            z.write_all(
                &std::fs::read(&doc).with_context(|| format!("reading {}", doc.display()))?,
            )?;
        }
        z.finish()?;
        std::fs::rename(&tmp, &path)?;
        println!("wrote {}", path.display());
        if !f.osp.is_empty() {
            let src = root().join(f.osp);
            let name = src
                .file_name()
                .unwrap()
                .to_string_lossy()
                .replace(".xml.in", ".xml");
            let dst = out.join(name);
            let tpl = std::fs::read_to_string(&src)
                .with_context(|| format!("reading {}", src.display()))?;
            let units: Vec<String> = f.units.iter().map(|u| u.to_string()).collect();
            std::fs::write(&dst, fmi2_export::codegen::expand(&tpl, &units))
                .with_context(|| format!("writing {}", dst.display()))?;
            println!("wrote {}", dst.display());
        }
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
        Some("package") => match std::env::args().nth(2).as_deref() {
            None => package(false),
            Some("--native") => package(true),
            Some(a) => bail!("cargo xtask package: unknown option {a:?} (expected --native)"),
        },
        Some("md") => md(false),
        Some("check-md") => md(true),
        _ => bail!("usage: cargo xtask package [--native] | md | check-md"),
    }
}
