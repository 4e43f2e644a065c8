//! # dp-master
//!
//! A co-simulation master for FMI 2.0 Co-Simulation FMUs. [`fmi`] imports
//! FMUs (any FMU, not only this project's).

pub mod fmi;
pub mod util;
