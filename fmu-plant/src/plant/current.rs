//! The current: its tables and the slow variation of speed and direction.

use super::*;

/// Harmonics of the slow current variation (speed and direction each),
/// over [`CURRENT_BAND`] × 1/τ: the first-order spectrum's corner 1/τ sits
/// mid-band, two decades wide (0.1/τ to 10/τ).
pub(super) const CURRENT_HARMONICS: usize = 30;

/// The current variation's band in units of 1/τ (τ = `env.current_tau`).
pub(super) const CURRENT_BAND: (f64, f64) = (0.1, 10.0);

pub(super) struct CurrentTables {
    pub(super) beta: Vec<f64>,
    pub(super) cx: Vec<f64>,
    pub(super) cy: Vec<f64>,
    pub(super) cn: Vec<f64>,
}

impl Plant {
    pub(super) fn current_at(&self, s: &State, p: &Params, t: f64) -> (f64, f64) {
        if p.current_var > 0.0 {
            let sp = p.current_speed * (1.0 + p.current_var * s.current_var[0].value(t)).max(0.0);
            let dir = p.current_dir + p.current_var * s.current_var[1].value(t);
            (sp, dir)
        } else {
            (p.current_speed, p.current_dir)
        }
    }
}
