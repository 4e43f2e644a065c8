//! The FMI 2.0 C types the exported functions use: the shared vocabulary
//! of `fmi2-sys` (one copy for the export layer and the importer).
pub use fmi2_sys::*;
