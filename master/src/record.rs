//! Observers that record: a CSV streamed and flushed row by row (an
//! interrupted run leaves a valid file), and running statistics for the
//! JSON summary.

use crate::algorithm::Observer;
use serde::Serialize;
use std::io::Write;
use std::path::{Path, PathBuf};

pub use crate::algorithm::Signal;

/// Writes `time` and the signals to a CSV file as the run goes.
pub struct CsvRecorder {
    path: PathBuf,
    /// Unbuffered: each row is one write, so what is on disk is always
    /// whole rows (a kill or a full disk never leaves half a row).
    out: std::fs::File,
    /// Bytes of complete lines written.
    good_len: u64,
    line: String,
    signals: Vec<Signal>,
    /// Statistics of every signal over the recorded samples.
    pub stats: Vec<Stats>,
    /// Samples written.
    pub rows: u64,
}

/// Quote a CSV header name (always, as the FMI cross-check rules write them).
pub fn quote(s: &str) -> String {
    format!("\"{}\"", s.replace('"', "\"\""))
}

impl CsvRecorder {
    /// Create the file and write the header.
    pub fn create(path: &Path, signals: Vec<Signal>) -> Result<CsvRecorder, String> {
        if let Some(d) = path.parent() {
            if !d.as_os_str().is_empty() {
                std::fs::create_dir_all(d).map_err(|e| format!("{}: {e}", d.display()))?;
            }
        }
        let f = std::fs::File::create(path)
            .map_err(|e| format!("{}: cannot create: {e}", path.display()))?;
        let header: Vec<String> = std::iter::once(quote("time"))
            .chain(signals.iter().map(|s| quote(&s.column)))
            .collect();
        let stats = signals.iter().map(|s| Stats::new(&s.column)).collect();
        let mut rec = CsvRecorder {
            path: path.to_path_buf(),
            out: f,
            good_len: 0,
            signals,
            stats,
            rows: 0,
            line: String::new(),
        };
        rec.write_line(&format!("{}\n", header.join(",")))?;
        Ok(rec)
    }

    /// Write one whole line with one call. If the write fails (a full
    /// disk), the file is cut back to its last complete line, so it never
    /// ends in a partial row.
    fn write_line(&mut self, line: &str) -> Result<(), String> {
        match self.out.write_all(line.as_bytes()) {
            Ok(()) => {
                self.good_len += line.len() as u64;
                Ok(())
            }
            Err(e) => {
                let _ = self.out.set_len(self.good_len);
                let _ = std::io::Seek::seek(&mut self.out, std::io::SeekFrom::Start(self.good_len));
                Err(format!(
                    "{}: cannot write ({e}); the file keeps its {} complete rows",
                    self.path.display(),
                    self.rows
                ))
            }
        }
    }
    /// The signals.
    pub fn signals(&self) -> &[Signal] {
        &self.signals
    }
}

impl Observer for CsvRecorder {
    fn signals(&self) -> Vec<Signal> {
        self.signals.clone()
    }
    fn sample(&mut self, _tick: u64, t: f64, values: &[f64]) -> Result<(), String> {
        let mut line = std::mem::take(&mut self.line);
        line.clear();
        // Shortest round-trip form (ryu), with an exponent where that is
        // shorter: 7e-331 stays short, and every reader gets the same bits.
        let mut b = ryu::Buffer::new();
        line.push_str(b.format(t));
        for x in values {
            line.push(',');
            line.push_str(b.format(*x));
        }
        line.push('\n');
        let r = self.write_line(&line);
        self.line = line;
        r?;
        for (x, st) in values.iter().zip(self.stats.iter_mut()) {
            st.add(*x);
        }
        self.rows += 1;
        Ok(())
    }
    fn finish(&mut self) -> Result<(), String> {
        self.out
            .flush()
            .map_err(|e| format!("{}: {e}", self.path.display()))
    }
}

/// Running statistics of one signal (Welford).
#[derive(Clone, Debug, Serialize)]
pub struct Stats {
    /// Signal name.
    pub name: String,
    /// Number of samples taken (NaN ones included).
    pub n: u64,
    /// Smallest non-NaN sample so far (+∞ before the first; see [`Stats::summary`]).
    pub min: f64,
    /// Largest non-NaN sample so far (−∞ before the first).
    pub max: f64,
    /// Running mean (Welford); NaN once a sample was NaN.
    pub mean: f64,
    #[serde(skip)]
    m2: f64,
}

/// JSON has no NaN: serde_json writes it as null; read null back as NaN.
pub fn f64_or_nan<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    use serde::Deserialize;
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// [`f64_or_nan`] for the values of a map.
pub fn map_f64_or_nan<'de, D: serde::Deserializer<'de>>(
    d: D,
) -> Result<std::collections::BTreeMap<String, f64>, D::Error> {
    use serde::Deserialize;
    let m = std::collections::BTreeMap::<String, Option<f64>>::deserialize(d)?;
    Ok(m.into_iter()
        .map(|(k, v)| (k, v.unwrap_or(f64::NAN)))
        .collect())
}

/// The summary of a signal as written to JSON.
#[derive(Clone, Debug, Serialize, serde::Deserialize, PartialEq)]
pub struct SignalSummary {
    /// Smallest recorded value, in the variable's SI unit (null: no samples).
    #[serde(deserialize_with = "f64_or_nan")]
    pub min: f64,
    /// Largest recorded value, SI.
    #[serde(deserialize_with = "f64_or_nan")]
    pub max: f64,
    /// Mean over the recorded samples, SI.
    #[serde(deserialize_with = "f64_or_nan")]
    pub mean: f64,
    /// Population standard deviation over the recorded samples, SI.
    #[serde(deserialize_with = "f64_or_nan")]
    pub std: f64,
    /// Significant double amplitude, 4σ.
    #[serde(deserialize_with = "f64_or_nan")]
    pub sig_double_amplitude: f64,
}

impl Stats {
    /// Empty statistics.
    pub fn new(name: &str) -> Stats {
        Stats {
            name: name.into(),
            n: 0,
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
            mean: 0.0,
            m2: 0.0,
        }
    }
    /// Add a sample.
    pub fn add(&mut self, x: f64) {
        self.n += 1;
        self.min = self.min.min(x);
        self.max = self.max.max(x);
        let d = x - self.mean;
        self.mean += d / self.n as f64;
        self.m2 += d * (x - self.mean);
    }
    /// Population standard deviation.
    pub fn std(&self) -> f64 {
        if self.n > 0 {
            (self.m2 / self.n as f64).sqrt()
        } else {
            0.0
        }
    }
    /// As written to the summary: with no samples every figure is NaN
    /// (null in JSON), never ±inf or a mean of 0.
    pub fn summary(&self) -> SignalSummary {
        if self.n == 0 {
            return SignalSummary {
                min: f64::NAN,
                max: f64::NAN,
                mean: f64::NAN,
                std: f64::NAN,
                sig_double_amplitude: f64::NAN,
            };
        }
        SignalSummary {
            min: self.min,
            max: self.max,
            mean: self.mean,
            std: self.std(),
            sig_double_amplitude: 4.0 * self.std(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statistics_of_no_samples_are_nan() {
        let s = Stats::new("x").summary();
        for v in [s.min, s.max, s.mean, s.std, s.sig_double_amplitude] {
            assert!(v.is_nan(), "{s:?}");
        }
        // And JSON writes them as null.
        let j = serde_json::to_string(&s).unwrap();
        assert_eq!(j.matches("null").count(), 5, "{j}");
    }

    #[test]
    fn statistics_of_a_sine() {
        let mut s = Stats::new("x");
        for k in 0..100_000 {
            s.add((k as f64 * 0.001).sin() * 2.0 + 1.0);
        }
        let m = s.summary();
        // Over many whole periods: mean 1, σ = 2/√2, 4σ = 5.657.
        assert!((m.mean - 1.0).abs() < 1e-2, "{m:?}");
        assert!((m.std - 2.0f64.sqrt()).abs() < 1e-2, "{m:?}");
        assert!((m.sig_double_amplitude - 4.0 * 2.0f64.sqrt()).abs() < 4e-2);
        assert!((m.max - 3.0).abs() < 1e-6 && (m.min + 1.0).abs() < 1e-6);
    }

    #[test]
    fn summaries_with_nan_read_back() {
        let s = SignalSummary {
            min: f64::NAN,
            max: 1.0,
            mean: 0.5,
            std: 0.1,
            sig_double_amplitude: 0.4,
        };
        let j = serde_json::to_string(&s).unwrap();
        assert!(j.contains("\"min\":null"), "{j}");
        let back: SignalSummary = serde_json::from_str(&j).unwrap();
        assert!(back.min.is_nan() && back.max == 1.0);
    }

    #[test]
    fn header_names_are_quoted() {
        assert_eq!(quote("plant.ship.north"), "\"plant.ship.north\"");
        assert_eq!(quote("a\"b"), "\"a\"\"b\"");
    }
}
