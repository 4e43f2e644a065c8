//! Sensitivity to the estimated data: the plant's data set with one
//! estimated input scaled to each end of its range (the ranges and their
//! reasons are data, `estimates.toml` beside the vessel data in the plant
//! FMU's resources). The report runs each variant's storms and balance and
//! ranks the inputs by what they do to its answer.

use dp_master::scenario::ValueSpec;
use serde::Deserialize;
use std::path::Path;

/// One estimated input and its range.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Estimate {
    /// What it is, as the report names it.
    pub name: String,
    /// Dotted keys of the vessel data (`table.field`) scaled together.
    pub keys: Vec<String>,
    /// Only this direction's column of a table with a `mu_deg` row.
    #[serde(default)]
    pub column_mu: Option<f64>,
    /// The factors of the range's two ends.
    pub low: f64,
    /// See `low`.
    pub high: f64,
    /// Why the range is what it is (its source or the reason).
    pub why: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    estimate: Vec<Estimate>,
}

/// The estimates of `path`, each checked against the vessel data `vessel`
/// (its keys exist and hold numbers; the factors are positive and finite,
/// low ≤ high; a column's direction is in the table's `mu_deg`).
pub fn load(path: &Path, vessel: &str) -> Result<Vec<Estimate>, String> {
    let f = path.display();
    let text = std::fs::read_to_string(path).map_err(|e| format!("{f}: {e}"))?;
    let file: File = toml::from_str(&text).map_err(|e| format!("{f}: {e}"))?;
    if file.estimate.is_empty() {
        return Err(format!("{f}: no [[estimate]]"));
    }
    for e in &file.estimate {
        if !(e.low.is_finite() && e.high.is_finite() && e.low > 0.0 && e.low <= e.high) {
            return Err(format!(
                "{f}: estimate {:?}: low {} and high {}; expected positive finite factors with low <= high",
                e.name, e.low, e.high
            ));
        }
        if e.keys.is_empty() {
            return Err(format!("{f}: estimate {:?} names no keys", e.name));
        }
        scaled(vessel, e, 1.0).map_err(|m| format!("{f}: estimate {:?}: {m}", e.name))?;
    }
    Ok(file.estimate)
}

/// The vessel data text with `e`'s keys multiplied by `factor`.
pub fn scaled(vessel: &str, e: &Estimate, factor: f64) -> Result<String, String> {
    let mut doc: toml_edit::DocumentMut = vessel
        .parse()
        .map_err(|err| format!("the vessel data does not parse: {err}"))?;
    for key in &e.keys {
        let (table, field) = key
            .split_once('.')
            .ok_or_else(|| format!("key {key:?}: expected table.field"))?;
        let t = doc
            .get_mut(table)
            .and_then(|t| t.as_table_like_mut())
            .ok_or_else(|| format!("key {key:?}: the vessel data has no table [{table}]"))?;
        let column = match e.column_mu {
            None => None,
            Some(mu) => {
                let grid = t
                    .get("mu_deg")
                    .and_then(|v| v.as_array())
                    .ok_or_else(|| format!("key {key:?}: [{table}] has no mu_deg row"))?;
                Some(
                    grid.iter()
                        .position(|v| number(v) == Some(mu))
                        .ok_or_else(|| format!("key {key:?}: mu_deg has no {mu}"))?,
                )
            }
        };
        let item = t
            .get_mut(field)
            .and_then(|i| i.as_value_mut())
            .ok_or_else(|| format!("key {key:?}: [{table}] has no value {field:?}"))?;
        scale_value(item, factor, column).map_err(|m| format!("key {key:?}: {m}"))?;
    }
    Ok(doc.to_string())
}

fn number(v: &toml_edit::Value) -> Option<f64> {
    v.as_float().or_else(|| v.as_integer().map(|i| i as f64))
}

/// Multiply a number, an array of numbers or an array of rows (only
/// `column` of each row when given) by `f`.
fn scale_value(v: &mut toml_edit::Value, f: f64, column: Option<usize>) -> Result<(), String> {
    if let Some(x) = number(v) {
        if column.is_some() {
            return Err("a column of a single number".into());
        }
        *v = toml_edit::Value::from(x * f);
        return Ok(());
    }
    let a = v
        .as_array_mut()
        .ok_or("expected a number or an array of numbers")?;
    let rows = a.iter().any(|x| x.is_array());
    for (i, x) in a.iter_mut().enumerate() {
        if rows {
            let row = x.as_array_mut().ok_or("expected rows of numbers")?;
            for (j, y) in row.iter_mut().enumerate() {
                if column.is_none_or(|c| c == j) {
                    let n = number(y).ok_or("expected rows of numbers")?;
                    *y = toml_edit::Value::from(n * f);
                }
            }
        } else {
            if column.is_some() {
                return Err("a column of a one-dimensional array".into());
            }
            let n = number(x).ok_or_else(|| format!("element {i} is not a number"))?;
            *x = toml_edit::Value::from(n * f);
        }
    }
    Ok(())
}

/// A file-name tag for the estimate at index `k` and one end of its range
/// (`None`: the reference).
pub fn tag(k: Option<usize>, high: bool) -> String {
    match k {
        None => "sens-ref".into(),
        Some(k) => format!("sens{k:02}{}", if high { "hi" } else { "lo" }),
    }
}

/// One end of one estimate's range, ready to run: its data file, the
/// values a run of it sets (the data file and the warm start at its own
/// equilibrium), and its quasi-static balance.
pub struct Variant {
    /// Index into the estimates (None: the reference, the data as it is,
    /// written and warm-started the same way, against which the others
    /// are paired).
    pub estimate: Option<usize>,
    /// The range's high end (else its low end).
    pub high: bool,
    /// The factor applied.
    pub factor: f64,
    /// The values of a run (the plant's data file, the warm start).
    pub set: Vec<(String, ValueSpec)>,
    /// The balance of the mean loads at the scenario's heading.
    pub equilibrium: crate::equilibrium::Equilibrium,
    /// The least-loaded heading of the balance (deg) and its largest share.
    pub optimum: Option<(f64, f64)>,
}

/// Headings searched for the least-loaded one, deg (every 2°).
fn optimum_headings() -> Vec<f64> {
    (0..180).map(|k| 2.0 * k as f64).collect()
}

/// The balance of `scenario` with `set`: its equilibrium at the scenario's
/// heading and its least-loaded heading (mean weather: gusts off).
pub fn balance(
    scenario: &Path,
    set: &[(String, ValueSpec)],
) -> Result<(crate::equilibrium::Equilibrium, Option<(f64, f64)>), String> {
    let mut over = set.to_vec();
    over.push(("plant.env.wind_gusts".into(), ValueSpec::Bool(false)));
    let m = crate::models::from_scenario(scenario, &over, "plant", "controller")?;
    let p = &m.plant.params;
    let e = crate::equilibrium::solve(&m, p, p.init[2]);
    let eqs = crate::equilibrium::over_headings(&m, p, &optimum_headings());
    let opt = crate::equilibrium::least_loaded(&eqs).map(|(h, e)| (h, e.most_loaded().1));
    Ok((e, opt))
}

/// The variants of the plant's estimates for `scenario`: the estimates file
/// beside the plant instance's vessel data (`plant_dir`: the unpacked
/// plant FMU; `data`: its `vessel.data` value), each end of each range
/// written as a data file under `out` and warm-started at its own
/// equilibrium, on `jobs` threads. Returns the estimates and the variants.
pub fn prepare(
    scenario: &Path,
    plant_dir: &Path,
    data: &str,
    out: &Path,
    jobs: usize,
) -> Result<(Vec<Estimate>, Vec<Variant>), String> {
    let vessel_file = plant_dir.join("resources").join(data);
    let est_file = vessel_file.with_file_name("estimates.toml");
    let vessel = std::fs::read_to_string(&vessel_file)
        .map_err(|e| format!("{}: {e}", vessel_file.display()))?;
    let estimates = load(&est_file, &vessel)?;
    let dir = out.join("sensitivity");
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let dir = std::path::absolute(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    // The reference (the data as it is, through the same writer and warm
    // start), then each end of each range that changes something (an end
    // at 1 is the reference).
    let mut todo = vec![(
        None,
        false,
        1.0,
        dir.join(format!("{}.toml", tag(None, false))),
    )];
    let reference = scaled(&vessel, &estimates[0], 1.0)?;
    std::fs::write(&todo[0].3, reference).map_err(|e| format!("{}: {e}", todo[0].3.display()))?;
    for (k, e) in estimates.iter().enumerate() {
        for high in [false, true] {
            let factor = if high { e.high } else { e.low };
            if factor == 1.0 {
                continue;
            }
            let text = scaled(&vessel, e, factor)?;
            let path = dir.join(format!("{}.toml", tag(Some(k), high)));
            std::fs::write(&path, text).map_err(|err| format!("{}: {err}", path.display()))?;
            todo.push((Some(k), high, factor, path));
        }
    }
    let results = crate::parallel_map(todo, jobs, |(k, high, factor, path)| {
        let data = vec![(
            "plant.vessel.data".to_string(),
            ValueSpec::Text(path.display().to_string()),
        )];
        crate::warm_start_with(scenario, &Default::default(), &data)
            .and_then(|w| {
                let mut set = data.clone();
                set.extend(w.overrides("plant", "controller"));
                let (equilibrium, optimum) = balance(scenario, &set)?;
                Ok(Variant {
                    estimate: k,
                    high,
                    factor,
                    set,
                    equilibrium,
                    optimum,
                })
            })
            .map_err(|e| format!("{}: {e}", path.display()))
    });
    let errors: Vec<String> = results
        .iter()
        .filter_map(|r| r.as_ref().err().cloned())
        .collect();
    if !errors.is_empty() {
        return Err(format!(
            "sensitivity variants failed:\n{}",
            errors.join("\n")
        ));
    }
    let v: Vec<Variant> = results.into_iter().filter_map(Result::ok).collect();
    Ok((estimates, v))
}

#[cfg(test)]
mod tests {
    use super::*;

    const V: &str = "[drift]\nmu_deg = [0, 90, 180]\nsurge = [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]\n[p]\nx = 0.2 # kept\ny = [1, 2]\n";

    fn est(keys: &[&str], mu: Option<f64>) -> Estimate {
        Estimate {
            name: "t".into(),
            keys: keys.iter().map(|s| s.to_string()).collect(),
            column_mu: mu,
            low: 0.5,
            high: 2.0,
            why: "test".into(),
        }
    }

    fn table(text: &str) -> toml::Table {
        toml::from_str(text).unwrap()
    }

    #[test]
    fn a_column_a_table_and_scalars_scale_and_nothing_else_moves() {
        let t = table(&scaled(V, &est(&["drift.surge"], Some(180.0)), 2.0).unwrap());
        let s = t["drift"]["surge"].as_array().unwrap();
        let row = |i: usize| -> Vec<f64> {
            s[i].as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_float().unwrap())
                .collect()
        };
        assert_eq!(row(0), [1.0, 2.0, 6.0]);
        assert_eq!(row(1), [4.0, 5.0, 12.0]);
        let t = table(&scaled(V, &est(&["p.x", "p.y"], None), 0.5).unwrap());
        assert_eq!(t["p"]["x"].as_float(), Some(0.1));
        assert_eq!(t["p"]["y"][1].as_float(), Some(1.0));
        assert_eq!(t["drift"]["surge"][0][2].as_float(), Some(3.0));
    }

    #[test]
    fn bad_keys_and_columns_are_named() {
        for (keys, mu, want) in [
            (vec!["drift.sway"], None, "no value \"sway\""),
            (vec!["nope.x"], None, "no table [nope]"),
            (vec!["drift.surge"], Some(45.0), "mu_deg has no 45"),
            (vec!["p.x"], Some(0.0), "no mu_deg row"),
            (vec!["nodot"], None, "expected table.field"),
        ] {
            let e = scaled(V, &est(&keys, mu), 1.0).unwrap_err();
            assert!(e.contains(want), "{e}");
        }
    }
}
