//! The packaged linux64 binaries run on glibc 2.17 and later (issue 12
//! item 3): no symbol they import may need a newer glibc version.
//!
//! Read from the ELF's version-needs section (`.gnu.version_r`), which is
//! what the dynamic loader checks: a binary that needs `GLIBC_2.34` is
//! refused with "version `GLIBC_2.34' not found" on an older system.

use object::read::elf::ElfFile64;
use object::Endianness;
use std::io::Read;

/// The baseline: CentOS/RHEL 7, the oldest glibc still on clusters.
const BASELINE: (u32, u32) = (2, 17);

/// Every `GLIBC_x.y` version the library needs, as (x, y).
fn glibc_versions(so: &[u8]) -> Vec<(u32, u32)> {
    let elf = ElfFile64::<Endianness>::parse(so).expect("an ELF64 shared library");
    let endian = elf.endian();
    let sections = elf.elf_section_table();
    let (mut needs, link) = sections
        .gnu_verneed(endian, so)
        .expect("readable .gnu.version_r")
        .expect("a .gnu.version_r section (the library imports glibc symbols)");
    let strings = sections
        .strings(endian, so, link)
        .expect("the version names' string table");
    let mut out = Vec::new();
    while let Some((_, mut aux)) = needs.next().unwrap() {
        while let Some(a) = aux.next().unwrap() {
            let name = a.name(endian, strings).unwrap();
            let name = std::str::from_utf8(name).unwrap();
            if let Some(v) = name.strip_prefix("GLIBC_") {
                let mut p = v.split('.').map(|n| n.parse::<u32>().unwrap());
                out.push((p.next().unwrap(), p.next().unwrap_or(0)));
            }
        }
    }
    out
}

#[test]
fn packaged_binaries_need_at_most_glibc_2_17() {
    for id in [
        "dp_plant",
        "dp_controller",
        "dp_controller_modern",
        "oscillator",
    ] {
        let path = dp_tests::fmu(id);
        let mut z = zip::ZipArchive::new(std::fs::File::open(&path).unwrap()).unwrap();
        let mut so = Vec::new();
        z.by_name(&format!("binaries/linux64/{id}.so"))
            .unwrap_or_else(|e| panic!("{}: no linux64 binary: {e}", path.display()))
            .read_to_end(&mut so)
            .unwrap();
        let v = glibc_versions(&so);
        assert!(!v.is_empty(), "{id}: no GLIBC_ version read");
        let max = *v.iter().max().unwrap();
        assert!(
            max <= BASELINE,
            "{}: needs GLIBC_{}.{} (baseline {}.{}); package with `cargo xtask package` \
             (cargo-zigbuild from scripts/setup-build.sh), not --native",
            path.display(),
            max.0,
            max.1,
            BASELINE.0,
            BASELINE.1
        );
    }
}

/// The reader itself can see a violation: this test executable is linked by
/// the host toolchain (Debian 12, glibc 2.36) and needs a glibc newer than
/// the baseline (`GLIBC_2.34` for its thread-local destructors), so the check
/// above is not one that passes whatever the binary.
#[test]
fn the_version_reader_sees_the_host_glibc_in_a_native_binary() {
    let exe = std::env::current_exe().unwrap();
    let bytes = std::fs::read(&exe).unwrap();
    let max = *glibc_versions(&bytes).iter().max().unwrap();
    assert!(
        max > BASELINE,
        "{}: newest GLIBC_{}.{}",
        exe.display(),
        max.0,
        max.1
    );
}
