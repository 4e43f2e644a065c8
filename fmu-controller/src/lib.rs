//! # dp_controller
//!
//! The digital position and heading controller of "Automatic position and
//! heading control of a drilling vessel" (section 2.5) as an FMI 2.0
//! Co-Simulation FMU. [`controller`], [`filter`], [`pid`] and [`alloc`] are
//! plain Rust; [`fmu`] adapts them through the shared `fmi2-export` layer.

pub mod alloc;
pub mod controller;
pub mod data;
pub mod filter;
pub mod fmu;
pub mod pid;

pub use fmu::{model_info, ControllerFmu};

#[cfg(feature = "export")]
fmi2_export::export_fmu!(fmu::ControllerFmu);
