//! The model descriptions: generated from the Rust variable tables, the
//! copies in modelDescription/ and in the packaged FMUs agree with them,
//! and they pass this project's own importer checks.

use dp_tests::{fmu, root};
use fmi2_export::ModelInfo;
use fmi2_import::ModelDescription;

fn infos() -> Vec<&'static ModelInfo> {
    vec![dp_plant::model_info(), dp_controller::model_info()]
}

#[test]
fn committed_model_descriptions_match_the_variable_tables() {
    for info in infos() {
        let path = root()
            .join("modelDescription")
            .join(format!("{}.xml", info.model_identifier));
        let committed = std::fs::read_to_string(&path).unwrap();
        assert!(
            committed == info.model_description(),
            "{} differs from the variable table in the code: run `cargo xtask md` and commit",
            path.display()
        );
    }
}

#[test]
fn packaged_fmus_carry_the_generated_description() {
    for info in infos() {
        let f = fmi2_import::Fmu::load(fmu(info.model_identifier)).unwrap();
        let packaged = std::fs::read_to_string(f.dir.join("modelDescription.xml")).unwrap();
        // The packaged one carries generationDateAndTime; nothing else differs.
        let undated = match packaged.find(" generationDateAndTime=\"") {
            Some(i) => {
                let end = packaged[i + 24..].find('"').unwrap() + i + 25;
                format!("{}{}", &packaged[..i], &packaged[end..])
            }
            None => packaged.clone(),
        };
        assert!(
            undated == info.model_description(),
            "{}: the packaged description is stale: rebuild with `cargo xtask package`",
            info.model_identifier
        );
        assert!(f.dir.join("resources").is_dir());
    }
}

#[test]
fn tables_follow_the_fmi_rules_and_declare_units() {
    for info in infos() {
        fmi2_export::xml::check_table(info).unwrap();
        let md = ModelDescription::parse(&info.model_description(), info.model_identifier).unwrap();
        assert_eq!(md.variables.len(), info.variables.len());
        for v in &md.variables {
            assert!(
                !v.description.is_empty(),
                "{}: {} has no description",
                info.model_identifier,
                v.name
            );
        }
        // Display units people think in are declared.
        for (u, d) in [
            ("rad", "deg"),
            ("m/s", "kt"),
            ("N", "kN"),
            ("N", "t"),
            ("W", "kW"),
        ] {
            if md.units.contains_key(u) {
                assert!(
                    md.units[u].display.contains_key(d),
                    "{}: unit {u} lacks display unit {d}",
                    info.model_identifier
                );
            }
        }
        assert!(md.default_stop.is_some() && md.default_step.is_some());
    }
}

#[test]
fn the_interface_names_of_the_issues_exist() {
    let plant = dp_plant::model_info();
    for n in [
        "cmd.pd_prop_1",
        "cmd.pd_prop_2",
        "cmd.pd_bow_1",
        "cmd.pd_bow_2",
        "cmd.pd_bow_3",
        "cmd.pd_stern_1",
        "cmd.pd_stern_2",
        "sensor.pos_x",
        "sensor.pos_y",
        "sensor.heading",
        "sensor.wind_speed",
        "sensor.wind_dir",
        "ship.north",
        "ship.east",
        "ship.heading",
        "ship.u",
        "ship.v",
        "ship.r",
        "ship.radial_error",
        "power.total",
        "env.hs",
        "env.t_mean",
        "env.wave_dir",
        "env.current_speed",
        "env.current_dir",
        "env.wind_speed",
        "env.wind_dir",
        "env.wind_dir_var",
        "site.water_depth",
        "seed",
        "wave.elevation",
    ] {
        assert!(plant.index_of(n).is_some(), "dp_plant lacks {n}");
    }
    let ctrl = dp_controller::model_info();
    for n in [
        "sensor.pos_x",
        "sensor.pos_y",
        "sensor.heading",
        "sensor.wind_speed",
        "sensor.wind_dir",
        "ref.north",
        "ref.east",
        "ref.heading",
        "cmd.pd_prop_1",
        "cmd.pd_stern_2",
        "demand.fx",
        "demand.fy",
        "demand.mz",
        "zone.x",
        "zone.y",
        "hp.active",
    ] {
        assert!(ctrl.index_of(n).is_some(), "dp_controller lacks {n}");
    }
    // Wiring by name: every controller input that the plant outputs has the same unit.
    for v in ctrl
        .variables
        .iter()
        .filter(|v| v.causality == fmi2_export::Causality::Input && v.name.starts_with("sensor."))
    {
        let p = &plant.variables[plant.index_of(v.name).unwrap()];
        assert_eq!(p.causality, fmi2_export::Causality::Output, "{}", v.name);
        assert_eq!(p.unit, v.unit, "{}", v.name);
    }
    for v in plant
        .variables
        .iter()
        .filter(|v| v.causality == fmi2_export::Causality::Input)
    {
        let c = &ctrl.variables[ctrl.index_of(v.name).unwrap()];
        assert_eq!(c.causality, fmi2_export::Causality::Output, "{}", v.name);
    }
}

/// Issue 13 item 4: the units and their FMI variables come from the data
/// sets the FMUs are packaged with. Read independently here (the TOML
/// files), the plant's propulsors and the controller's units are the same
/// list, and each FMU has exactly one variable of each per-unit kind per
/// unit, in the data set's order, and no other.
#[test]
fn the_per_unit_variables_are_those_of_the_packaged_data_sets() {
    let names = |file: &str, key: &str| -> Vec<String> {
        let text = std::fs::read_to_string(root().join(file)).unwrap();
        let doc: toml::Table = text.parse().unwrap();
        doc[key]
            .as_array()
            .unwrap()
            .iter()
            .map(|e| e["name"].as_str().unwrap().to_string())
            .collect()
    };
    let plant_units = names(
        "fmu-plant/resources/vessels/pelican/vessel.toml",
        "propulsor",
    );
    let ctrl_units = names("fmu-controller/resources/controller.toml", "unit");
    assert_eq!(plant_units, ctrl_units);
    assert_eq!(plant_units.len(), 7, "the Pelican's seven propulsors");
    assert_eq!(dp_plant::data::UNIT_NAMES.to_vec(), plant_units);
    assert_eq!(dp_controller::data::UNIT_NAMES.to_vec(), ctrl_units);
    let check = |info: &ModelInfo, kinds: &[&str]| {
        for kind in kinds {
            let (prefix, rest) = kind.split_once('*').unwrap();
            let found: Vec<&str> = info
                .variables
                .iter()
                .filter_map(|v| v.name.strip_prefix(prefix)?.strip_suffix(rest))
                .filter(|n| *n != "total") // power.total: the sum, not a unit
                .collect();
            assert_eq!(found, plant_units, "{}: {kind}", info.model_name);
        }
    };
    check(
        dp_plant::model_info(),
        &[
            "init.pd_*",
            "avail.*",
            "limit.*",
            "cmd.pd_*",
            "pitch.*",
            "thrust.*",
            "power.*",
        ],
    );
    check(
        dp_controller::model_info(),
        &["avail.*", "cmd.pd_*", "thrust_req.*"],
    );
}

/// Issue 12 item 1: the model descriptions declare that no output depends
/// directly on an input (`dependencies=""`), and the FMUs behave so: set
/// every input to another value and read every output without stepping —
/// nothing moves, in initialization mode and between steps.
#[test]
fn outputs_do_not_depend_directly_on_inputs() {
    use fmi2_import::{Fmu, VarType};
    for id in [
        "oscillator",
        "dp_plant",
        "dp_controller",
        "dp_controller_modern",
    ] {
        let f = Fmu::load(dp_tests::fmu(id)).unwrap();
        let xml = std::fs::read_to_string(f.dir.join("modelDescription.xml")).unwrap();
        let outs = xml
            .split("<Outputs>")
            .nth(1)
            .unwrap()
            .split("</Outputs>")
            .next()
            .unwrap();
        assert!(
            outs.matches("<Unknown").count() == outs.matches("dependencies=\"\"").count(),
            "{id}: every output declares dependencies=\"\""
        );
        // Each input with two values inside its range.
        let inputs: Vec<(u32, [f64; 2])> =
            f.md.variables
                .iter()
                .filter(|v| v.causality == fmi2_import::Causality::Input && v.ty == VarType::Real)
                .map(|v| {
                    let (lo, hi) = (v.min.unwrap_or(-1.0), v.max.unwrap_or(1.0));
                    (v.vr, [lo + 0.3 * (hi - lo), lo + 0.6 * (hi - lo)])
                })
                .collect();
        let outputs: Vec<u32> =
            f.md.variables
                .iter()
                .filter(|v| v.causality == fmi2_import::Causality::Output && v.ty == VarType::Real)
                .map(|v| v.vr)
                .collect();
        assert!(!inputs.is_empty() && !outputs.is_empty(), "{id}");
        let mut i = f.instantiate("dep", false).unwrap();
        i.setup_experiment(0.0, None).unwrap();
        i.enter_initialization_mode().unwrap();
        let read = |i: &mut fmi2_import::Instance| {
            let mut v = vec![0.0; outputs.len()];
            i.get_real(&outputs, &mut v).unwrap();
            v.iter().map(|x| x.to_bits()).collect::<Vec<u64>>()
        };
        let kick = |i: &mut fmi2_import::Instance, k: usize| {
            for (vr, x) in &inputs {
                i.set_real(&[*vr], &[x[k]]).unwrap();
            }
        };
        let before = read(&mut i);
        kick(&mut i, 0);
        assert_eq!(
            before,
            read(&mut i),
            "{id}: an input moved an output in initialization mode"
        );
        i.exit_initialization_mode().unwrap();
        i.do_step(0.0, 0.5).unwrap();
        let before = read(&mut i);
        kick(&mut i, 1);
        assert_eq!(
            before,
            read(&mut i),
            "{id}: an input moved an output between steps"
        );
        // Not vacuous: the next step does see the inputs.
        i.do_step(0.5, 0.5).unwrap();
        i.do_step(1.0, 0.5).unwrap();
        assert_ne!(before, read(&mut i), "{id}: the outputs never change");
    }
}

/// Issue 12 item 2: the packaged model descriptions carry the licence and a
/// generation date (the last commit's, or SOURCE_DATE_EPOCH), outside the
/// GUID: the packaged and the checked-in description have the same GUID.
#[test]
fn packaged_descriptions_carry_date_and_licence_outside_the_guid() {
    for id in ["dp_plant", "dp_controller", "dp_controller_modern"] {
        let f = fmi2_import::Fmu::load(fmu(id)).unwrap();
        let xml = std::fs::read_to_string(f.dir.join("modelDescription.xml")).unwrap();
        assert!(xml.contains("license=\"MIT OR Apache-2.0\""), "{id}");
        let date = xml
            .split("generationDateAndTime=\"")
            .nth(1)
            .map(|r| r.split('"').next().unwrap().to_string());
        let date = date.unwrap_or_else(|| panic!("{id}: no generationDateAndTime"));
        assert!(
            date.len() == 20 && date.ends_with('Z') && date.as_bytes()[10] == b'T',
            "{id}: {date}"
        );
        let kept =
            std::fs::read_to_string(root().join(format!("modelDescription/{id}.xml"))).unwrap();
        let md_kept = ModelDescription::parse(&kept, id).unwrap();
        assert_eq!(
            f.md.guid, md_kept.guid,
            "{id}: the date is outside the GUID"
        );
    }
}

/// Each FMU carries `documentation/index.html` (the FMI 2.0 place), and
/// its variable table agrees with the model description: every variable
/// with its value reference, causality, variability, unit, start and range;
/// the plant's and the controller's pages state their stepping rule.
#[test]
fn every_fmu_documents_its_variables() {
    use std::io::Read;
    for id in [
        "dp_plant",
        "dp_controller",
        "dp_controller_modern",
        "oscillator",
    ] {
        let path = fmu(id);
        let mut z = zip::ZipArchive::new(std::fs::File::open(&path).unwrap()).unwrap();
        let mut html = String::new();
        z.by_name("documentation/index.html")
            .unwrap_or_else(|_| panic!("{id}: no documentation/index.html"))
            .read_to_string(&mut html)
            .unwrap();
        let md = fmi2_import::Fmu::inspect(&path).unwrap().md;
        let rows: Vec<&str> = html.split("<tr><td><code>").skip(1).collect();
        for v in &md.variables {
            let row = rows
                .iter()
                .find(|r| {
                    r.starts_with(&format!(
                        "{}</code></td><td>{}</td>",
                        fmi2_sys::xml::escape(&v.name),
                        v.vr
                    ))
                })
                .unwrap_or_else(|| panic!("{id}: no row for {}", v.name));
            let cells: Vec<&str> = row.split("</td><td>").collect();
            assert_eq!(cells[2], v.causality.xml_name(), "{id} {}", v.name);
            if let Some(u) = &v.unit {
                assert!(
                    cells[5].starts_with(u.as_str()),
                    "{id} {}: unit {u} in {:?}",
                    v.name,
                    cells[5]
                );
            }
            let num = |x: Option<f64>| x.map(|x| x.to_string()).unwrap_or_default();
            assert_eq!(
                (cells[7], cells[8]),
                (num(v.min).as_str(), num(v.max).as_str()),
                "{id} {}",
                v.name
            );
        }
        assert!(html.contains("Stepping"), "{id}: the stepping rule");
        if id == "dp_controller" {
            assert!(
                html.contains("--output-interval 0.5"),
                "fmpy's default step explained"
            );
        }
        if id == "dp_plant" {
            assert!(
                html.contains("modelling-data.md"),
                "the data's sources named"
            );
        }
    }
}
