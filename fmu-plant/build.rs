//! The plant's per-unit FMI variables (`cmd.pd_*`, `pitch.*`, `thrust.*`,
//! `power.*`, `avail.*`, `limit.*`, `init.pd_*`) come from the propulsors of
//! the data set the FMU is packaged with: this writes `UNIT_NAMES`/`UNITS`
//! and the variable table from src/variables.rs.in (fmi2_export::codegen).

fn main() {
    let out = std::path::PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets OUT_DIR"));
    if let Err(e) = fmi2_export::codegen::generate(
        "resources/vessels/pelican/vessel.toml",
        "propulsor",
        "src/variables.rs.in",
        &out,
    ) {
        panic!("{e}");
    }
}
