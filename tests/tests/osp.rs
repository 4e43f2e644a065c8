//! The Open Simulation Platform's files (issue 12 items 5 and 16): the
//! master reads and writes OspSystemStructure.xml, and each FMU ships an
//! OspModelDescription.xml whose variable groups connect plant and
//! controller. libcosim running the same files is tests/python.

use dp_master::osp;
use dp_master::scenario::{build, Built, Scenario};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

fn built(path: &Path) -> Built {
    let sc = Scenario::load(path).unwrap_or_else(|e| panic!("{e}"));
    build(&sc, &[]).unwrap_or_else(|e| panic!("{e}"))
}

/// The system of a build as comparable sets: start values (bits),
/// connections, step ratios, base step and times.
fn system_of(b: &Built) -> (BTreeSet<String>, BTreeSet<String>, Vec<u64>, u64, u64) {
    let values = b
        .system
        .start_values
        .iter()
        .map(|(i, v, x)| format!("{}.{} = {x:?}", b.names[*i], v.name))
        .collect();
    let conns = b
        .system
        .connections
        .iter()
        .map(|k| {
            format!(
                "{}.{} -> {}.{}",
                b.names[k.from], k.from_var.name, b.names[k.to], k.to_var.name
            )
        })
        .collect();
    (
        values,
        conns,
        b.stepping.ratios.clone(),
        b.stepping.base_ns,
        b.stepping.ticks,
    )
}

fn storm() -> PathBuf {
    dp_tests::root().join("scenarios/storm.toml")
}

#[test]
fn the_shipped_osp_file_is_the_storm_scenario_connected_by_groups() {
    dp_tests::fmu("dp_plant");
    let shipped = dp_tests::root().join("scenarios/osp/OspSystemStructure.xml");
    let a = system_of(&built(&storm()));
    let b = system_of(&built(&shipped));
    assert_eq!(
        a.0,
        b.0,
        "start values differ: after a warm-start refresh, regenerate {} with \
         `dp-master export-osp scenarios/storm.toml` and keep its <Connections> block",
        shipped.display()
    );
    // connect_by_name in the TOML, two VariableGroupConnections in the XML:
    // the same twelve connections.
    assert_eq!(a.1.len(), 12);
    assert_eq!(a.1, b.1);
    assert_eq!((a.2, a.3, a.4), (b.2, b.3, b.4));
}

#[test]
fn export_osp_writes_a_file_the_master_runs_bit_identically() {
    let dir = dp_tests::scratch("osp-export");
    let xml = dir.join("OspSystemStructure.xml");
    let exe = dp_tests::master_exe();
    let st = std::process::Command::new(&exe)
        .args(["export-osp"])
        .arg(storm())
        .arg(&xml)
        .status()
        .unwrap();
    assert!(st.success());
    let text = std::fs::read_to_string(&xml).unwrap();
    // Normalised relative sources (not ".../scenarios/../target/...").
    assert!(
        text.contains(r#"source="../../fmu/dp_plant.fmu""#),
        "{}",
        text.lines().find(|l| l.contains("source=")).unwrap()
    );
    assert_eq!(system_of(&built(&storm())), system_of(&built(&xml)));
    // The storm's recording and verdict over the exported system: the same
    // bytes as the TOML system (600 s).
    let toml = std::fs::read_to_string(storm()).unwrap();
    let tail = &toml[toml.find("[record]").unwrap()..];
    let verdict = &toml[toml.find("[verdict]").unwrap()..toml.find("[[instance]]").unwrap()];
    let sc = dir.join("over-osp.toml");
    std::fs::write(
        &sc,
        format!(
            r#"stop = 600.0
system = "OspSystemStructure.xml"
{verdict}
{tail}"#
        ),
    )
    .unwrap();
    for (s, out) in [(sc.as_path(), "a"), (storm().as_path(), "b")] {
        dp_tests::succeeded(
            std::process::Command::new(&exe)
                .arg("run")
                .arg(s)
                .args(["--duration", "600", "--out"])
                .arg(dir.join(out)),
        );
    }
    let ra = std::fs::read(dir.join("a/results.csv")).unwrap();
    let rb = std::fs::read(dir.join("b/results.csv")).unwrap();
    assert!(ra.len() > 100_000);
    assert!(
        ra == rb,
        "results.csv differ between the OSP and the TOML system"
    );
}

#[test]
fn each_fmu_ships_variable_groups_that_name_its_variables() {
    for id in ["dp_plant", "dp_controller", "dp_controller_modern"] {
        let fmu = dp_tests::fmu(id);
        let md = fmi2_import::Fmu::inspect(&fmu).unwrap().md;
        let file = osp::model_groups_file(&fmu, &md.model_name, &fmu).unwrap_or_else(|| {
            panic!(
                "no {}_OspModelDescription.xml beside {}",
                md.model_name,
                fmu.display()
            )
        });
        let text = std::fs::read_to_string(&file).unwrap();
        let doc = roxmltree::Document::parse(&text).unwrap();
        let defined: BTreeSet<&str> = doc
            .descendants()
            .filter(|n| n.has_tag_name("Unit"))
            .filter_map(|n| n.attribute("name"))
            .collect();
        fn walk(g: &osp::Group, out: &mut Vec<(String, Option<String>, String)>) {
            for (r, u) in &g.variables {
                out.push((r.clone(), u.clone(), g.name.clone()));
            }
            for s in &g.groups {
                walk(s, out);
            }
        }
        let mut vars = Vec::new();
        let groups = osp::read_model_groups(&file).unwrap();
        for g in &groups {
            walk(g, &mut vars);
        }
        assert!(vars.len() >= 12, "{id}: {} grouped variables", vars.len());
        for (r, u, g) in &vars {
            let v = md
                .variables
                .iter()
                .find(|v| &v.name == r)
                .unwrap_or_else(|| {
                    panic!(
                        "{}: group {g:?}: {r} is no variable of {id}",
                        file.display()
                    )
                });
            assert_eq!(u, &v.unit, "{}: {r}: unit", file.display());
            if let Some(u) = u {
                assert!(
                    defined.contains(u.as_str()),
                    "{}: unit {u} not in UnitDefinitions",
                    file.display()
                );
            }
            assert!(
                matches!(
                    v.causality,
                    fmi2_import::Causality::Input | fmi2_import::Causality::Output
                ),
                "{r}: causality {}",
                v.causality
            );
        }
    }
}

#[test]
fn plant_and_controller_groups_pair_output_to_input_by_name() {
    let groups = |id: &str| {
        let fmu = dp_tests::fmu(id);
        osp::read_model_groups(&osp::model_groups_file(&fmu, id, &fmu).unwrap()).unwrap()
    };
    let (p, c) = (groups("dp_plant"), groups("dp_controller"));
    for name in ["sensors", "pitch commands"] {
        let a = p.iter().find(|g| g.name == name).unwrap();
        let b = c.iter().find(|g| g.name == name).unwrap();
        let pairs = osp::pair_groups(a, b, &|| name.to_string()).unwrap();
        assert!(pairs.len() >= 5);
        for (x, y) in pairs {
            assert_eq!(x, y, "group {name:?} pairs {x} with {y}");
        }
    }
    // Groups of different shapes are refused, naming both.
    let a = p.iter().find(|g| g.name == "sensors").unwrap();
    let b = c.iter().find(|g| g.name == "pitch commands").unwrap();
    let e = osp::pair_groups(a, b, &|| "ctx".into()).unwrap_err();
    assert!(
        e.contains("\"sensors\"") && e.contains("\"pitch commands\""),
        "{e}"
    );
}

/// An OspSystemStructure beside the packaged FMUs, with `body` inside.
fn osp_file(name: &str, body: &str) -> PathBuf {
    let dir = dp_tests::scratch(&format!("osp-{name}"));
    let fmus = dp_tests::fmu("dp_plant").parent().unwrap().to_path_buf();
    let p = dir.join("OspSystemStructure.xml");
    std::fs::write(
        &p,
        format!(
            r#"<?xml version="1.0"?>
<OspSystemStructure xmlns="{}" version="0.1">
  <BaseStepSize>0.1</BaseStepSize>
  <Simulators>
    <Simulator name="plant" source="{}/dp_plant.fmu" stepSize="0.1"/>
    <Simulator name="controller" source="{}/dp_controller.fmu" stepSize="0.5"/>
  </Simulators>
  {body}
</OspSystemStructure>"#,
            osp::NS,
            fmus.display(),
            fmus.display()
        ),
    )
    .unwrap();
    p
}

#[test]
fn osp_input_the_master_cannot_run_gets_a_message_naming_it() {
    for (name, body, want) in [
        (
            "group",
            r#"<Connections><VariableGroupConnection><VariableGroup simulator="plant" name="sensor"/><VariableGroup simulator="controller" name="sensors"/></VariableGroupConnection></Connections>"#,
            "plant has no variable group \"sensor\"",
        ),
        (
            "var",
            r#"<Connections><VariableConnection><Variable simulator="plant" name="ship.nort"/><Variable simulator="controller" name="ref.north"/></VariableConnection></Connections>"#,
            "plant.ship.nort: no such variable in dp_plant",
        ),
        (
            "functions",
            r#"<Functions><Sum name="s" inputCount="2"/></Functions>"#,
            "<Functions> is not supported",
        ),
        (
            "signal",
            r#"<Connections><SignalConnection><Variable simulator="plant" name="ship.north"/><Signal function="f" name="in"/></SignalConnection></Connections>"#,
            "<SignalConnection> is not supported",
        ),
    ] {
        let p = osp_file(name, body);
        let e = osp::read(&p).unwrap_err().to_string();
        assert!(e.contains(want), "{name}: {e}");
        assert!(
            e.contains(&p.display().to_string()),
            "{name}: the file is named: {e}"
        );
    }
    // A step that is no whole multiple of the base step.
    let p = osp_file("step", "");
    let text = std::fs::read_to_string(&p)
        .unwrap()
        .replace(r#"stepSize="0.5""#, r#"stepSize="0.25""#);
    std::fs::write(&p, text).unwrap();
    let e = osp::read(&p).unwrap_err().to_string();
    assert!(
        e.contains("stepSize 0.25 is not a whole multiple of the base step 0.1"),
        "{e}"
    );
}

/// libcosim looks nested groups up by name among all groups of the file: a
/// name used twice wires the wrong variables there (the controller's
/// top-level reference group once shared the name of a nested sensor group,
/// and libcosim connected the acoustic position to `ref.north`). The master
/// refuses such a file.
#[test]
fn a_group_name_used_twice_is_refused() {
    let dir = dp_tests::scratch("osp-dup");
    let p = dir.join("x_OspModelDescription.xml");
    std::fs::write(
        &p,
        r#"<OspModelDescription version="1.0"><VariableGroups>
  <Generic name="sensors"><Generic name="position"><Variable ref="a"/></Generic></Generic>
  <LinearDisplacement name="position"><Variable ref="b"/></LinearDisplacement>
</VariableGroups></OspModelDescription>"#,
    )
    .unwrap();
    let e = osp::read_model_groups(&p).unwrap_err();
    assert!(e.contains("\"position\" is used twice"), "{e}");
    // The shipped files pass (each name once).
    for id in ["dp_plant", "dp_controller", "dp_controller_modern"] {
        let fmu = dp_tests::fmu(id);
        osp::read_model_groups(&osp::model_groups_file(&fmu, id, &fmu).unwrap()).unwrap();
    }
}
