//! Every reader on mutated inputs never panics, and every error names the
//! file it is about: the model description, scenarios, SSP (with the
//! features it implements: linear transformations, parameter units, an
//! external .ssv), OSP system structures, campaigns, the FMUs' data sets
//! and `simulate`'s input files; the studies' options on generated values
//! are refused or taken, never a panic.

use dp_master::scenario::Scenario;
use dp_tests::{fmu, root};
use fmi2_import::ModelDescription;
use proptest::prelude::*;
use std::io::Read;

/// An edit of a document: delete, insert or replace a byte, or cut it.
#[derive(Clone, Debug)]
enum Edit {
    Delete(usize),
    Insert(usize, u8),
    Replace(usize, u8),
    Truncate(usize),
    /// Duplicate a slice (repeats elements, attributes, tables).
    Repeat(usize, usize),
}

fn edits() -> impl Strategy<Value = Vec<Edit>> {
    let byte = prop_oneof![
        Just(b'<'),
        Just(b'>'),
        Just(b'"'),
        Just(b'='),
        Just(b'/'),
        Just(b'['),
        Just(b']'),
        Just(b'\n'),
        Just(0u8),
        Just(0xffu8),
        any::<u8>()
    ];
    let e = prop_oneof![
        any::<usize>().prop_map(Edit::Delete),
        (any::<usize>(), byte.clone()).prop_map(|(p, b)| Edit::Insert(p, b)),
        (any::<usize>(), byte).prop_map(|(p, b)| Edit::Replace(p, b)),
        any::<usize>().prop_map(Edit::Truncate),
        (any::<usize>(), 1usize..200).prop_map(|(p, n)| Edit::Repeat(p, n)),
    ];
    proptest::collection::vec(e, 1..6)
}

fn apply(doc: &[u8], edits: &[Edit]) -> Vec<u8> {
    let mut d = doc.to_vec();
    for e in edits {
        let n = d.len().max(1);
        match *e {
            Edit::Delete(p) if !d.is_empty() => {
                d.remove(p % n);
            }
            Edit::Insert(p, b) => d.insert(p % (d.len() + 1), b),
            Edit::Replace(p, b) if !d.is_empty() => d[p % n] = b,
            Edit::Truncate(p) => d.truncate(p % n),
            Edit::Repeat(p, k) if !d.is_empty() => {
                let a = p % n;
                let b = (a + k).min(d.len());
                let s: Vec<u8> = d[a..b].to_vec();
                d.splice(b..b, s);
            }
            _ => {}
        }
    }
    d
}

fn model_description() -> String {
    let mut z = zip::ZipArchive::new(std::fs::File::open(fmu("oscillator")).unwrap()).unwrap();
    let mut s = String::new();
    z.by_name("modelDescription.xml")
        .unwrap()
        .read_to_string(&mut s)
        .unwrap();
    s
}

fn ssd_text() -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" xmlns:osp="http://opensimulationplatform.com/SSP/OSPAnnotations" version="1.0" name="s">
  <ssd:System name="s">
    <ssd:Elements>
      <ssd:Component name="a" source="{0}"><ssd:Annotations><ssc:Annotation type="com.opensimulationplatform"><osp:StepSizeHint value="0.1"/></ssc:Annotation></ssd:Annotations>
        <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues><ssv:ParameterSet version="1.0" name="p"><ssv:Parameters><ssv:Parameter name="mass"><ssv:Real value="2" unit="t"/></ssv:Parameter></ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>
      </ssd:Component>
      <ssd:Component name="b" source="{0}"><ssd:ParameterBindings><ssd:ParameterBinding source="b.ssv"/></ssd:ParameterBindings></ssd:Component>
    </ssd:Elements>
    <ssd:Connections><ssd:Connection startElement="a" startConnector="x" endElement="b" endConnector="force"><ssc:LinearTransformation factor="2" offset="0.5"/></ssd:Connection></ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="1">
    <ssd:Annotations><ssc:Annotation type="com.opensimulationplatform"><osp:Algorithm><osp:FixedStepAlgorithm baseStepSize="0.01"/></osp:Algorithm></ssc:Annotation></ssd:Annotations>
  </ssd:DefaultExperiment>
</ssd:SystemStructureDescription>"#,
        fmu("oscillator").display()
    )
}

/// The external parameter set the SSD binds (written beside it).
const SSV: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="b">
  <ssv:Parameters><ssv:Parameter name="x0"><ssv:Real value="20" unit="cm"/></ssv:Parameter></ssv:Parameters>
</ssv:ParameterSet>"#;

fn osp_text() -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<OspSystemStructure xmlns="http://opensimulationplatform.com/MSMI/OSPSystemStructure" version="0.1">
  <StartTime>0.0</StartTime><EndTime>1.0</EndTime><BaseStepSize>0.01</BaseStepSize><Algorithm>fixedStep</Algorithm>
  <Simulators>
    <Simulator name="a" source="{0}" stepSize="0.02"><InitialValues><InitialValue variable="x0"><Real value="2"/></InitialValue></InitialValues></Simulator>
    <Simulator name="b" source="{0}"/>
  </Simulators>
  <Connections><VariableConnection><Variable simulator="a" name="x"/><Variable simulator="b" name="force"/></VariableConnection></Connections>
</OspSystemStructure>"#,
        fmu("oscillator").display()
    )
}

const CAMPAIGN: &str = "scenario = \"base.toml\"\noutput = \"c\"\nseed = 7\nseeds = 2\ncase_timeout = 30.0\n[grid]\n\"o.c\" = [0.1, 0.2]\n[[case]]\n\"o.mass\" = 1.0\n";

/// A folder for one reader's files (the SSD's .ssv, the campaign's
/// scenario beside them).
fn scratch_with(name: &str) -> std::path::PathBuf {
    let dir = root().join("target/test-scratch").join(name);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("b.ssv"), SSV).unwrap();
    std::fs::write(
        dir.join("base.toml"),
        format!(
            "stop = 1.0\nbase_step = 0.1\n[[instance]]\nname = \"o\"\nfmu = \"{}\"\n",
            fmu("oscillator").display()
        ),
    )
    .unwrap();
    dir
}

/// The unmutated documents are valid: the mutations start from something
/// the parsers accept.
#[test]
fn the_starting_documents_parse() {
    ModelDescription::parse(&model_description(), "md.xml").unwrap();
    let base = std::fs::read_to_string(root().join("scenarios/storm.toml")).unwrap();
    Scenario::parse(&base, &root().join("scenarios/storm.toml")).unwrap();
    let dir = scratch_with("proptest_ssd_base");
    let p = dir.join("base.ssd");
    std::fs::write(&p, ssd_text()).unwrap();
    let sys = dp_master::ssp::read(&p).unwrap();
    assert_eq!(sys.instances.len(), 2);
    assert_eq!(sys.connections[0].linear, Some((2.0, 0.5)));
    assert_eq!(sys.instances[1].values.len(), 1, "the external set's value");
    let p = dir.join("OspSystemStructure.xml");
    std::fs::write(&p, osp_text()).unwrap();
    assert_eq!(dp_master::osp::read(&p).unwrap().instances.len(), 2);
    let p = dir.join("camp.toml");
    std::fs::write(&p, CAMPAIGN).unwrap();
    assert_eq!(
        dp_master::campaign::Campaign::load(&p, None)
            .unwrap()
            .cases
            .len(),
        4
    );
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, .. ProptestConfig::default() })]

    #[test]
    fn model_descriptions(e in edits()) {
        let doc = apply(model_description().as_bytes(), &e);
        let text = String::from_utf8_lossy(&doc);
        let r = std::panic::catch_unwind(|| ModelDescription::parse(&text, "mutated.xml"));
        let r = r.map_err(|_| "panicked").unwrap();
        if let Err(err) = r {
            prop_assert!(err.to_string().starts_with("mutated.xml: "), "{err}");
        }
    }

    #[test]
    fn scenarios(e in edits()) {
        let base = std::fs::read(root().join("scenarios/storm.toml")).unwrap();
        let doc = apply(&base, &e);
        let text = String::from_utf8_lossy(&doc);
        let path = root().join("scenarios/mutated.toml");
        let r = std::panic::catch_unwind(|| Scenario::parse(&text, &path));
        let r = r.map_err(|_| "panicked").unwrap();
        if let Err(err) = r {
            prop_assert!(err.to_string().contains("mutated.toml"), "{err}");
        }
    }

    #[test]
    fn osp_system_structures(e in edits()) {
        let dir = scratch_with("proptest_osp");
        let doc = apply(osp_text().as_bytes(), &e);
        let path = dir.join("mutated.xml");
        std::fs::write(&path, &doc).unwrap();
        let r = std::panic::catch_unwind(|| dp_master::osp::read(&path));
        let r = r.map_err(|_| "panicked").unwrap();
        if let Err(err) = r {
            prop_assert!(err.to_string().contains("mutated.xml"), "{err}");
        }
    }

    #[test]
    fn campaigns(e in edits()) {
        let dir = scratch_with("proptest_campaign");
        let doc = apply(CAMPAIGN.as_bytes(), &e);
        let path = dir.join("mutated.toml");
        std::fs::write(&path, &doc).unwrap();
        let r = std::panic::catch_unwind(|| dp_master::campaign::Campaign::load(&path, None));
        let r = r.map_err(|_| "panicked").unwrap();
        if let Err(err) = r {
            prop_assert!(err.to_string().contains("mutated.toml"), "{err}");
        }
    }

    #[test]
    fn study_options(
        seeds in any::<u64>(),
        hours in prop_oneof![any::<f64>(), Just(f64::NAN), Just(-1.0), Just(0.0), Just(3.0)],
        depth in prop_oneof![any::<f64>(), Just(f64::INFINITY), Just(100.0)],
        heading in prop_oneof![any::<f64>(), Just(f64::NAN), Just(330.0)],
        step in prop_oneof![any::<f64>(), Just(0.0), Just(-5.0), Just(f64::NAN), Just(10.0), Just(7.0)],
    ) {
        let o = dp_studies::report::ReportOptions {
            scenario: root().join("scenarios/storm.toml"),
            variant: None,
            out: root().join("target/test-scratch/never-written"),
            seeds,
            duration: hours * 3600.0,
            depths: vec![depth],
            jobs: 1,
            convergence: false,
            failure_seeds: 0,
            headings: vec![heading],
            heading_seeds: 0,
            design_seeds: 0,
            sensitivity_seeds: 0,
            tuning_seeds: 0,
            compare: None,
            events: vec![],
        };
        let ok = std::panic::catch_unwind(|| o.check().is_ok()).map_err(|_| "panicked").unwrap();
        let valid = (hours * 3600.0).is_finite() && hours > 0.0
            && depth.is_finite() && depth > 0.0 && heading.is_finite();
        // Taken only when every value is valid; always for a valid one with
        // few seeds (the case bound refuses the very many).
        prop_assert!(!ok || (valid && seeds > 0), "taken: {seeds} {hours} {depth} {heading}");
        prop_assert!(ok || !valid || seeds == 0 || seeds > 1000, "refused: {seeds} {hours} {depth} {heading}");
        let s = std::panic::catch_unwind(|| dp_studies::equilibrium::check_step(step).is_ok())
            .map_err(|_| "panicked").unwrap();
        prop_assert_eq!(s, step > 0.0 && step <= 90.0 && ((360.0 / step) - (360.0 / step).round()).abs() < 1e-9);
    }

    #[test]
    fn vessel_data_sets(e in edits()) {
        let base = std::fs::read(root().join("fmu-plant/resources/vessels/pelican/vessel.toml")).unwrap();
        let doc = apply(&base, &e);
        let text = String::from_utf8_lossy(&doc);
        let r = std::panic::catch_unwind(|| dp_plant::data::Vessel::parse(&text, "mutated-vessel.toml"));
        let r = r.map_err(|_| "panicked").unwrap();
        if let Err(err) = r {
            prop_assert!(err.contains("mutated-vessel.toml"), "{err}");
        }
    }

    #[test]
    fn controller_data_sets(e in edits()) {
        let dir = scratch_with("proptest_controller_data");
        let base = std::fs::read(root().join("fmu-controller/resources/controller.toml")).unwrap();
        let path = dir.join("mutated-controller.toml");
        std::fs::write(&path, apply(&base, &e)).unwrap();
        let r = std::panic::catch_unwind(|| dp_controller::data::ControllerData::load(&path));
        let r = r.map_err(|_| "panicked").unwrap();
        if let Err(err) = r {
            prop_assert!(err.contains("mutated-controller.toml"), "{err}");
        }
    }

    #[test]
    fn simulate_input_files(e in edits()) {
        let dir = scratch_with("proptest_input_csv");
        let base = b"time,force\n0,0.5\n0.1,1\n0.2,-1e3\n";
        let path = dir.join("mutated-input.csv");
        std::fs::write(&path, apply(base, &e)).unwrap();
        let f = fmi2_import::Fmu::load(fmu("oscillator")).unwrap();
        let r = std::panic::catch_unwind(|| dp_master::simulate::InputTable::read(&path, &f));
        let r = r.map_err(|_| "panicked").unwrap();
        if let Err(err) = r {
            prop_assert!(err.contains("mutated-input.csv"), "{err}");
        }
    }

    #[test]
    fn system_descriptions(e in edits()) {
        let dir = scratch_with("proptest_ssd");
        let ssd = ssd_text();
        let doc = apply(ssd.as_bytes(), &e);
        let path = dir.join("mutated.ssd");
        std::fs::write(&path, &doc).unwrap();
        let r = std::panic::catch_unwind(|| dp_master::ssp::read(&path));
        let r = r.map_err(|_| "panicked").unwrap();
        if let Err(err) = r {
            prop_assert!(err.to_string().contains("mutated.ssd"), "{err}");
        }
    }
}
