//! # dp-master
//!
//! A co-simulation master for FMI 2.0 Co-Simulation FMUs. [`fmi`] imports
//! FMUs (any FMU, not only this project's).

pub mod algorithm;
pub mod campaign;
pub mod error;
pub mod export;
pub mod fmi;
pub mod osp;
pub mod plot;
pub mod record;
pub mod run;
pub mod scenario;
pub mod signals;
pub mod simulate;
pub mod slave;
pub mod spec;
pub mod ssp;
pub mod units;
pub mod util;
pub mod verdict;

pub use error::Error;
