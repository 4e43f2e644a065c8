//! `dp-studies report` on a short version: the report is written, every
//! row links to a case folder that exists, the answer counts what the
//! case summaries say, and the plots are there.

use dp_tests::root;

#[test]
fn a_short_report_traces_every_number_to_a_case() {
    assert!(
        root().join("target/fmu/dp_plant.fmu").is_file(),
        "run `cargo xtask package` first"
    );
    let out = root().join("target/test-scratch/report");
    let _ = std::fs::remove_dir_all(&out);
    let o = dp_studies::report::ReportOptions {
        scenario: root().join("scenarios/storm.toml"),
        variant: Some(root().join("scenarios/storm-heading0.toml")),
        out: out.clone(),
        seeds: 2,
        duration: 600.0,
        depths: vec![100.0, 300.0],
        jobs: 2,
        convergence: true,
        failure_seeds: 1,
        headings: vec![-30.0, 0.0, 10.0],
        heading_seeds: 1,
        design_seeds: 1,
        sensitivity_seeds: 1,
        tuning_seeds: 1,
        compare: Some(root().join("target/fmu/dp_controller_modern.fmu")),
        events: vec![root().join("scenarios/storm-dropout.toml")],
    };
    let p = dp_studies::report::report(&o).unwrap();
    let md = std::fs::read_to_string(&p).unwrap();
    println!("{md}");
    // The sensitivity section: every estimate of the plant's data file
    // ranked, each run end's count with its interval, the reference first.
    let est =
        std::fs::read_to_string(root().join("fmu-plant/resources/vessels/pelican/estimates.toml"))
            .unwrap();
    let sens = &md[md
        .find("## Sensitivity to the estimated data")
        .expect("sensitivity section")..];
    let sens = &sens[..sens[3..].find("\n## ").map_or(sens.len(), |k| k + 3)];
    assert!(
        sens.contains("| | as modelled (reference) | 1 | "),
        "{sens}"
    );
    let names: Vec<&str> = est
        .lines()
        .filter_map(|l| l.strip_prefix("name = \""))
        .map(|l| l.trim_end_matches('"'))
        .collect();
    assert!(names.len() >= 10, "{names:?}");
    for n in &names {
        assert!(
            sens.contains(&format!(" | {n} | ")),
            "{n} missing from the ranked table"
        );
    }
    let rows = sens
        .lines()
        .filter(|l| l.contains(" of 1 (95 % CI "))
        .count();
    assert!(
        rows > names.len(),
        "a count with its interval per run end: {rows}"
    );
    // Every linked case folder exists with its summary.
    let mut links = 0;
    for part in md.split("](cases/").skip(1) {
        let rel = part.split(')').next().unwrap();
        assert!(out.join("cases").join(rel).is_file(), "{rel}");
        links += 1;
    }
    assert!(links >= 2 + 2 + 2, "case links in the report: {links}");
    // The answer is the count of `pass` verdicts in situation A's summaries.
    let mut pass = 0;
    for seed in 1..=2 {
        let s = std::fs::read_to_string(out.join(format!("cases/a-seed{seed:02}/summary.json")))
            .unwrap();
        if s.contains("\"result\": \"pass\"") {
            pass += 1;
        }
    }
    assert!(
        md.contains(&format!(
            "**Answer: {} seeds keep station**",
            dp_studies::stats::count(pass as u64, 2)
        )),
        "{md}"
    );
    for f in ["figure31.svg", "footprint.svg"] {
        assert!(out.join("cases/a-seed01").join(f).is_file(), "{f}");
    }
    // The 300 m row: the limit (6 %), the acoustic noise (0.3 m at 100 m,
    // in proportion to depth), the peak wave's k·h in deep water (above π),
    // the finite-depth factors there (1.00: deep water) and both seeds
    // within 18 m.
    let row = md
        .lines()
        .find(|l| l.starts_with("| 300 | 18.0 |"))
        .unwrap_or_else(|| panic!("no 300 m row: {md}"));
    let cells: Vec<&str> = row.split('|').map(str::trim).collect();
    assert_eq!(cells[3], "0.90", "{row}");
    let kh: f64 = cells[4].parse().unwrap();
    assert!(kh > std::f64::consts::PI, "{row}");
    assert_eq!((cells[5], cells[6]), ("1.00", "1.00"), "{row}");
    assert_eq!(cells[7], dp_studies::stats::count(2, 2), "{row}");
    assert!(md.contains("Command: `dp-studies report"));
    // The tuning search: a grid with margins, the chosen point within them,
    // confirmed on the seeds after those of the search beside the data
    // set's default and the point the phase margins alone would choose.
    let tune = &md[md.find("## Tuning by design").expect("tuning section")..];
    assert!(
        tune.contains("| no | not run |"),
        "candidates outside the margins are not run"
    );
    assert!(
        tune.contains("| phase only | "),
        "candidates within the phase margins only are run and marked"
    );
    assert!(tune.contains("Confirmed on seeds 3–4"), "{tune}");
    assert!(
        tune.contains("| the data set's default: ω_x 0.0300, ω_y 0.0300, zone C × 1.5 |"),
        "{tune}"
    );
    let chosen = tune
        .split("smallest phase margin ")
        .nth(1)
        .and_then(|t| t.split('°').next())
        .and_then(|x| x.parse::<f64>().ok())
        .expect("the chosen point's margin");
    // Every zone asks for 20° at least (30° in A and B).
    assert!(chosen >= 20.0, "{chosen}");
    assert!(
        md.contains("## Numerical convergence")
            && md.contains("| plant step 0.05 s, seeds 1–2 | 2 |")
            && md.contains("| plant step 0.05 s, seeds 3–4 | 2 |")
            && md.contains("on the two halves"),
        "{md}"
    );
    assert!(
        md.contains("## Design parameters")
            && md.contains("| position bandwidth × 1.5 (surge and sway ω_n) |")
            && md.contains("| sampling period 1.0 s |"),
        "{md}"
    );
    assert!(
        md.contains("## Heading") && md.contains("| -30 | 0.68 |"),
        "{md}"
    );
    // Beyond the balanced band (-34° to 4°) there is no equilibrium: the
    // warm start's means of a drifting run are not shown as one.
    assert!(
        md.contains("| 10 | — | — | — | no equilibrium | ")
            && md.contains("| 10 | — | — | — | — | — |"),
        "{md}"
    );
    assert!(
        md.contains("## Failure consequence") && md.contains("| bow_1, bow_2, bow_3 |"),
        "{md}"
    );
    // The comparison: both controllers' counts are the case summaries'
    // verdicts (m- the modern twins), and the goal is stated.
    let cmp = &md[md
        .find("## The modern controller beside the paper's")
        .expect("comparison section")..];
    let passes = |prefix: &str| {
        (1..=2)
            .filter(|s| {
                let f = out.join(format!("cases/{prefix}a-seed{s:02}/summary.json"));
                let j: serde_json::Value =
                    serde_json::from_str(&std::fs::read_to_string(f).unwrap()).unwrap();
                j["verdict"]["result"] == "pass"
            })
            .count()
    };
    let row = cmp
        .lines()
        .find(|l| l.starts_with("| storms within the limit |"))
        .unwrap();
    assert!(row.contains(&format!("| {} of 2 (", passes(""))), "{row}");
    assert!(
        row.contains(&format!("| {} of 2 (", passes("m-"))) && row.matches(" of 2 (").count() == 2,
        "{row}"
    );
    assert!(cmp.contains("**The goal**"), "{cmp}");
    // The event ran with both controllers, the paper's without the
    // modern-only headline.
    assert!(out.join("cases/ev-dropout-seed01/summary.json").is_file());
    assert!(out.join("cases/m-ev-dropout-seed01/summary.json").is_file());
}
