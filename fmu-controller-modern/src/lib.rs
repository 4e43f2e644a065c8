//! # dp_controller_modern
//!
//! A model-based dynamic positioning controller for the drilling vessel
//! Pelican, interchangeable with the paper's `dp_controller` (same inputs,
//! pitch commands and diagnostic outputs): the nonlinear passive observer
//! of Fossen & Strand (1999) ([`observer`]), PD control on the estimates
//! with bias and wind feed-forward ([`control`]), position-reference checks
//! and dead reckoning ([`posref`]), and thrust allocation as a quadratic
//! program with thrust and rate limits and heading priority ([`qp`]).
//! [`controller`] runs one sample; [`fmu`] adapts it through the shared
//! `fmi2-export` layer.

// Loops over the three axes and the seven units index several arrays at
// once, as the equations do.
#![allow(clippy::needless_range_loop)]

pub mod control;
pub mod controller;
pub mod data;
pub mod fmu;
pub mod observer;
pub mod posref;
pub mod qp;

pub use fmu::{model_info, ModernFmu};

#[cfg(feature = "export")]
fmi2_export::export_fmu!(fmu::ModernFmu);
