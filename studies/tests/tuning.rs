//! The tuning search's parts: the previous default kept as a named variant
//! in step with the storm scenario, and the margins the search keeps.

use dp_master::scenario::{Scenario, ValueSpec};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// `storm-fast-surge.toml` is `storm.toml` with the faster surge loop's
/// gains and nothing else changed (weather, warm start, criteria), and
/// those gains are the search grid's point ω_x 0.0375, ω_y 0.03, zone C
/// × 1: the variant measures the tuning alone.
#[test]
fn the_fast_surge_variant_differs_from_the_storm_only_in_its_gains() {
    let a = Scenario::load(&root().join("scenarios/storm.toml")).unwrap();
    let b = Scenario::load(&root().join("scenarios/storm-fast-surge.toml")).unwrap();
    assert_eq!(a.system.instances.len(), b.system.instances.len());
    for (ia, ib) in a.system.instances.iter().zip(&b.system.instances) {
        let rest = |v: &[(String, ValueSpec)]| -> Vec<String> {
            v.iter()
                .filter(|(k, _)| !k.starts_with("pid."))
                .map(|(k, x)| format!("{k} = {x:?}"))
                .collect()
        };
        assert_eq!(
            rest(&ia.values),
            rest(&ib.values),
            "instance {}: copy storm.toml's values",
            ia.name
        );
        assert!(!ia.values.iter().any(|(k, _)| k.starts_with("pid.")));
    }
    assert_eq!(format!("{:?}", a.verdict), format!("{:?}", b.verdict));
    let ctrl = b
        .system
        .instances
        .iter()
        .find(|i| i.name == "controller")
        .unwrap();
    let m = dp_studies::models::from_scenario(
        &root().join("scenarios/storm.toml"),
        &[],
        "plant",
        "controller",
    )
    .unwrap();
    let mm = m.plant.mass_matrix();
    let want = dp_studies::tuning::gains(mm[0][0], mm[1][1], 0.0375, 0.03, 1.0);
    assert_eq!(want.len(), 12);
    for (k, v) in &want {
        let k = k.strip_prefix("controller.").unwrap();
        let got = ctrl.values.iter().find(|(n, _)| n == k).map(|(_, x)| x);
        match (got, v) {
            (Some(ValueSpec::Num(g, _)), ValueSpec::Num(w, _)) => {
                assert!((g / w - 1.0).abs() < 1e-5, "{k}: {g} vs {w}")
            }
            _ => panic!("{k}: {got:?}"),
        }
    }
}

/// The candidates' margins: the FMU's default tuning is a grid point within
/// the required margins, the previous default too, and the grid holds
/// points outside them (the search's constraint acts). Tightening the
/// required margins keeps no candidate that the looser ones refused.
#[test]
fn the_search_keeps_only_candidates_within_the_margins() {
    use dp_studies::tuning::{candidates, Required};
    let storm = root().join("scenarios/storm.toml");
    let c = candidates(&storm, Required::default()).unwrap();
    let defaults = dp_studies::models::from_scenario(&storm, &[], "plant", "controller").unwrap();
    let cp = &defaults.paper().unwrap().params;
    let (kx, ky) = (cp.x.k_a, cp.y.k_a);
    let mm = defaults.plant.mass_matrix();
    let at_default = c
        .iter()
        .find(|k| {
            (mm[0][0] * k.wx * k.wx / kx - 1.0).abs() < 1e-4
                && (mm[1][1] * k.wy * k.wy / ky - 1.0).abs() < 1e-4
                && k.zone_c == cp.x.k_c / kx
        })
        .expect("the FMU's default tuning is a point of the grid");
    assert!(at_default.feasible, "{:?}", at_default.phase);
    assert!(c.iter().any(|k| k.is_default() && k.feasible));
    // The fast-surge variant's point: within the phase margins, not the gain margins.
    let fast = c
        .iter()
        .find(|k| k.wx == 0.0375 && k.wy == 0.03 && k.zone_c == 1.0)
        .unwrap();
    assert!(fast.phase_only && !fast.feasible, "{:?}", fast.gain);
    assert!(c.iter().any(|k| !k.feasible) && c.iter().filter(|k| k.feasible).count() >= 5);
    for k in c.iter().filter(|k| k.feasible) {
        for (_, zone, pm) in &k.phase {
            assert!(
                *pm >= if *zone == 'C' { 20.0 } else { 30.0 },
                "{}: {zone} {pm}",
                k.label()
            );
        }
    }
    for k in c.iter().filter(|k| k.feasible) {
        for (_, zone, gm) in &k.gain {
            let need = if *zone == 'C' { 1.4 } else { 2.0 };
            assert!(*gm >= need, "{}: {zone} × {gm}", k.label());
        }
    }
    let tight = candidates(
        &storm,
        Required {
            phase_ab: 40.0,
            phase_c: 40.0,
            ..Required::default()
        },
    )
    .unwrap();
    for (l, t) in c.iter().zip(&tight) {
        assert!(!t.feasible || l.feasible, "{}", t.label());
    }
    assert!(tight.iter().filter(|k| k.feasible).count() < c.iter().filter(|k| k.feasible).count());
}
