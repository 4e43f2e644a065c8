//! The model descriptions: generated from the Rust variable tables, the
//! copies in modelDescription/ and in the packaged FMUs agree with them,
//! and they pass this project's own importer checks.

use dp_master::fmi::ModelDescription;
use dp_tests::{fmu, root};
use fmi2_export::ModelInfo;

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
        let f = dp_master::fmi::Fmu::load(fmu(info.model_identifier)).unwrap();
        let packaged = std::fs::read_to_string(f.dir.join("modelDescription.xml")).unwrap();
        assert!(
            packaged == info.model_description(),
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
