//! # dp_plant
//!
//! The drilling vessel Pelican of "Automatic position and heading control
//! of a drilling vessel" as an FMI 2.0 Co-Simulation FMU. The model
//! ([`plant`], [`weather`], [`data`]) is plain Rust; [`fmu`] adapts it to FMI
//! through the shared `fmi2-export` layer.

pub mod data;
pub mod fmu;
pub mod plant;
pub mod weather;

pub use fmu::{model_info, PlantFmu};

#[cfg(feature = "export")]
fmi2_export::export_fmu!(fmu::PlantFmu);
