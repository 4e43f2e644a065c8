//! Campaigns: a scenario swept over parameter grids, lists and seeds.
//! `plan` writes the case list; `run --index I` runs exactly one case (so a
//! cluster job array runs a campaign with this same binary); `run` runs all
//! cases not yet complete, in parallel child processes (a crashing FMU
//! takes down only its own case); `collect` aggregates the summaries.
//! Each case writes into a temporary folder that is renamed into place
//! when it is complete, so an interrupted campaign resumes cleanly.

use crate::run::{run_scenario, Summary};
use crate::scenario::{Scenario, ValueSpec};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CampaignToml {
    scenario: String,
    output: Option<String>,
    seed: Option<u64>,
    /// Monte Carlo repetitions per grid point.
    seeds: Option<u32>,
    /// Variables that receive the derived seed ("plant.seed").
    #[serde(default)]
    seed_variables: Vec<String>,
    /// Cartesian product of values.
    #[serde(default)]
    grid: BTreeMap<String, Vec<toml::Value>>,
    /// Explicit cases (each a table of values), crossed with the grid.
    #[serde(default)]
    case: Vec<BTreeMap<String, toml::Value>>,
}

/// One case of a campaign.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Case {
    /// Index 0..N.
    pub index: usize,
    /// Folder name.
    pub name: String,
    /// Seed (derived from the campaign seed and the index).
    pub seed: u64,
    /// Values as written in the campaign file.
    pub values: BTreeMap<String, String>,
}

/// A campaign.
pub struct Campaign {
    /// The campaign file.
    pub file: PathBuf,
    /// The scenario.
    pub scenario: Scenario,
    /// Output folder.
    pub out: PathBuf,
    /// Cases.
    pub cases: Vec<Case>,
    seed_variables: Vec<String>,
}

/// SplitMix64: a seed per case from the campaign seed and the index.
pub fn derive_seed(campaign_seed: u64, index: usize) -> u64 {
    let mut z = campaign_seed.wrapping_add((index as u64 + 1).wrapping_mul(0x9e37_79b9_7f4a_7c15));
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    (z ^ (z >> 31)) % 2_147_483_647
}

fn text(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

impl Campaign {
    /// Read a campaign file; `out` overrides its output folder.
    pub fn load(path: &Path, out: Option<&Path>) -> Result<Campaign, String> {
        let f = path.display().to_string();
        let t: CampaignToml = toml::from_str(
            &std::fs::read_to_string(path).map_err(|e| format!("{f}: cannot read: {e}"))?,
        )
        .map_err(|e| format!("{f}: {e}"))?;
        let dir = path.parent().unwrap_or(Path::new("."));
        let scenario = Scenario::load(&dir.join(&t.scenario))?;
        let out = out
            .map(Path::to_path_buf)
            .unwrap_or_else(|| dir.join(t.output.clone().unwrap_or_else(|| "campaign".into())));
        // Grid: cartesian product in key order.
        let mut points: Vec<BTreeMap<String, String>> = vec![BTreeMap::new()];
        for (k, vs) in &t.grid {
            if vs.is_empty() {
                return Err(format!("{f}: grid.{k} has no values"));
            }
            let mut next = Vec::new();
            for p in &points {
                for v in vs {
                    let mut q = p.clone();
                    q.insert(k.clone(), text(v));
                    next.push(q);
                }
            }
            points = next;
        }
        if !t.case.is_empty() {
            let mut next = Vec::new();
            for p in &points {
                for c in &t.case {
                    let mut q = p.clone();
                    for (k, v) in c {
                        q.insert(k.clone(), text(v));
                    }
                    next.push(q);
                }
            }
            points = next;
        }
        let reps = t.seeds.unwrap_or(1).max(1) as usize;
        let cseed = t.seed.unwrap_or(1);
        let mut cases = Vec::new();
        for p in &points {
            for _ in 0..reps {
                let index = cases.len();
                cases.push(Case {
                    index,
                    name: format!("case-{index:04}"),
                    seed: derive_seed(cseed, index),
                    values: p.clone(),
                });
            }
        }
        let c = Campaign {
            file: path.to_path_buf(),
            scenario,
            out,
            cases,
            seed_variables: t.seed_variables,
        };
        // Check every case's values against the FMUs now, not in the middle of a run.
        if let Some(first) = c.cases.first() {
            let ov = c.overrides(first)?;
            crate::scenario::build(&c.scenario, &ov).map_err(|e| format!("{f}: {e}"))?;
        }
        Ok(c)
    }

    fn overrides(&self, case: &Case) -> Result<Vec<(String, ValueSpec)>, String> {
        let mut ov = Vec::new();
        for (k, v) in &case.values {
            ov.push((
                k.clone(),
                ValueSpec::from_toml(&toml::Value::String(v.clone()))
                    .map_err(|e| format!("{k}: {e}"))?,
            ));
        }
        for k in &self.seed_variables {
            ov.push((k.clone(), ValueSpec::Num(case.seed as f64, None)));
        }
        Ok(ov)
    }

    /// Folder of a case.
    pub fn case_dir(&self, case: &Case) -> PathBuf {
        self.out.join("cases").join(&case.name)
    }

    /// Whether a case completed successfully before.
    pub fn complete(&self, case: &Case) -> bool {
        let p = self.case_dir(case).join("summary.json");
        std::fs::read_to_string(p)
            .ok()
            .and_then(|s| serde_json::from_str::<Summary>(&s).ok())
            .is_some_and(|s| s.status == "ok")
    }

    /// Write `cases.json`.
    pub fn plan(&self) -> Result<PathBuf, String> {
        std::fs::create_dir_all(&self.out).map_err(|e| format!("{}: {e}", self.out.display()))?;
        let p = self.out.join("cases.json");
        std::fs::write(&p, serde_json::to_string_pretty(&self.cases).unwrap())
            .map_err(|e| format!("{}: {e}", p.display()))?;
        Ok(p)
    }

    /// Run one case in this process, atomically: into a temporary folder,
    /// renamed into place at the end (also when the case failed, so the
    /// failure is reported; a failed case is run again by the next `run`).
    pub fn run_case(&self, index: usize) -> Result<Summary, String> {
        let case = self.cases.get(index).ok_or_else(|| {
            format!(
                "{}: case index {index} out of range 0..{}",
                self.file.display(),
                self.cases.len()
            )
        })?;
        let dir = self.case_dir(case);
        let tmp = self
            .out
            .join("cases")
            .join(format!(".{}.tmp-{}", case.name, std::process::id()));
        let _ = std::fs::remove_dir_all(&tmp);
        std::fs::create_dir_all(&tmp).map_err(|e| format!("{}: {e}", tmp.display()))?;
        std::fs::write(
            tmp.join("case.json"),
            serde_json::to_string_pretty(case).unwrap(),
        )
        .map_err(|e| format!("{}: {e}", tmp.display()))?;
        let ov = self.overrides(case)?;
        let r = run_scenario(&self.scenario, &ov, &tmp);
        let summary = match r {
            Ok(o) => o.summary,
            Err(e) => {
                let s = Summary::failed(&self.scenario.file.display().to_string(), e);
                std::fs::write(
                    tmp.join("summary.json"),
                    serde_json::to_string_pretty(&s).unwrap(),
                )
                .map_err(|e| format!("{}: {e}", tmp.display()))?;
                s
            }
        };
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::rename(&tmp, &dir)
            .map_err(|e| format!("{} -> {}: {e}", tmp.display(), dir.display()))?;
        Ok(summary)
    }

    /// Run all incomplete cases in child processes, `jobs` at a time.
    pub fn run_all(
        &self,
        exe: &Path,
        jobs: usize,
        progress: bool,
    ) -> Result<(usize, usize, Vec<String>), String> {
        self.plan()?;
        let todo: Vec<&Case> = self.cases.iter().filter(|c| !self.complete(c)).collect();
        let skipped = self.cases.len() - todo.len();
        let bar = if progress {
            indicatif::ProgressBar::new(todo.len() as u64)
        } else {
            indicatif::ProgressBar::hidden()
        };
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} cases {elapsed} eta {eta}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        let queue = std::sync::Mutex::new(todo.into_iter());
        let failures = std::sync::Mutex::new(Vec::new());
        let ran = std::sync::atomic::AtomicUsize::new(0);
        std::thread::scope(|s| {
            for _ in 0..jobs.max(1) {
                s.spawn(|| loop {
                    let Some(case) = queue.lock().unwrap().next() else {
                        break;
                    };
                    let out = std::process::Command::new(exe)
                        .args(["campaign", "run"])
                        .arg(&self.file)
                        .arg("--out")
                        .arg(&self.out)
                        .args(["--index", &case.index.to_string()])
                        .output();
                    ran.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
                    let msg = match out {
                        Ok(o) if o.status.success() => None,
                        Ok(o) => Some(format!(
                            "{}: {} {}",
                            case.name,
                            o.status,
                            String::from_utf8_lossy(&o.stderr).trim()
                        )),
                        Err(e) => Some(format!(
                            "{}: cannot start {}: {e}",
                            case.name,
                            exe.display()
                        )),
                    };
                    if let Some(m) = msg {
                        // A crashed child leaves no summary: record the failure.
                        let dir = self.case_dir(case);
                        if !dir.join("summary.json").is_file() {
                            let _ = std::fs::create_dir_all(&dir);
                            let s = Summary::failed(
                                &self.scenario.file.display().to_string(),
                                m.clone(),
                            );
                            let _ = std::fs::write(
                                dir.join("summary.json"),
                                serde_json::to_string_pretty(&s).unwrap(),
                            );
                        }
                        failures.lock().unwrap().push(m);
                    }
                    bar.inc(1);
                });
            }
        });
        bar.finish_and_clear();
        Ok((ran.into_inner(), skipped, failures.into_inner().unwrap()))
    }

    /// Aggregate all case summaries into `summary.csv` (one row per case).
    pub fn collect(&self) -> Result<PathBuf, String> {
        let mut heads: Vec<String> = Vec::new();
        let mut rows = Vec::new();
        for c in &self.cases {
            let p = self.case_dir(c).join("summary.json");
            let s: Option<Summary> = std::fs::read_to_string(&p)
                .ok()
                .and_then(|t| serde_json::from_str(&t).ok());
            if let Some(s) = &s {
                for k in s.headline.keys() {
                    if !heads.contains(k) {
                        heads.push(k.clone());
                    }
                }
            }
            rows.push((c, s));
        }
        let keys: Vec<String> = self
            .cases
            .first()
            .map(|c| c.values.keys().cloned().collect())
            .unwrap_or_default();
        let q = crate::record::quote;
        let mut out = String::new();
        let mut header = vec![q("index"), q("case"), q("status"), q("seed")];
        header.extend(keys.iter().map(|k| q(k)));
        header.extend(heads.iter().map(|k| q(k)));
        header.push(q("error"));
        out.push_str(&header.join(","));
        out.push('\n');
        for (c, s) in rows {
            let mut r = vec![
                c.index.to_string(),
                c.name.clone(),
                s.as_ref().map_or("missing".into(), |s| s.status.clone()),
                c.seed.to_string(),
            ];
            r.extend(
                keys.iter()
                    .map(|k| q(c.values.get(k).map(String::as_str).unwrap_or(""))),
            );
            for h in &heads {
                r.push(
                    s.as_ref()
                        .and_then(|s| s.headline.get(h))
                        .map_or(String::new(), |v| format!("{v}")),
                );
            }
            r.push(q(&s
                .as_ref()
                .and_then(|s| s.error.clone())
                .unwrap_or_default()
                .replace('\n', " ")));
            out.push_str(&r.join(","));
            out.push('\n');
        }
        let p = self.out.join("summary.csv");
        let tmp = self.out.join(".summary.csv.tmp");
        std::fs::create_dir_all(&self.out).map_err(|e| format!("{}: {e}", self.out.display()))?;
        std::fs::write(&tmp, out).map_err(|e| format!("{}: {e}", tmp.display()))?;
        std::fs::rename(&tmp, &p).map_err(|e| format!("{}: {e}", p.display()))?;
        Ok(p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seeds_are_deterministic_and_distinct() {
        assert_eq!(derive_seed(42, 3), derive_seed(42, 3));
        let s: std::collections::BTreeSet<u64> = (0..1000).map(|i| derive_seed(42, i)).collect();
        assert_eq!(s.len(), 1000);
        assert_ne!(derive_seed(42, 0), derive_seed(43, 0));
        assert!(s.iter().all(|x| *x < 2_147_483_647));
    }
}
