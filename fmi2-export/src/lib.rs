//! # fmi2-export
//!
//! The FMI 2.0 Co-Simulation export layer shared by every FMU of this
//! project. A model implements [`Model`] (plain Rust: a variable table, an
//! initialization and a step) and invokes [`export_fmu!`]; this crate then
//! provides the 34 `fmi2*` C functions, the FMI state machine, logging
//! through the importer's callback, panic containment, parameter
//! validation, integer-step time keeping, FMU state get/set/serialize and
//! the generated `modelDescription.xml`.
//!
//! The same [`Instance`] that the C functions drive can be used in-process
//! (tests, benchmarks), with identical behaviour.

pub mod api;
pub mod codegen;
pub mod doc;
pub mod ffi;
mod instance;
pub mod log;
pub mod resources;
pub mod sampling;
mod vars;
pub mod xml;

pub use instance::{Instance, Mode, STATE_FORMAT};
pub use log::{Category, Logger, LOG_CATEGORIES};
pub use sampling::SampleClock;
pub use vars::*;

use serde::de::DeserializeOwned;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// The default experiment written into the model description.
#[derive(Clone, Copy, Debug)]
pub struct DefaultExperiment {
    /// Start time, s.
    pub start_time: f64,
    /// Stop time, s.
    pub stop_time: f64,
    /// Communication step, s.
    pub step_size: f64,
}

/// Everything the model description says about a model.
#[derive(Clone, Copy, Debug)]
pub struct ModelInfo {
    /// Model name.
    pub model_name: &'static str,
    /// modelIdentifier: the binary's file name without `.so`.
    pub model_identifier: &'static str,
    /// One-line description.
    pub description: &'static str,
    /// Author.
    pub author: &'static str,
    /// Model version.
    pub version: &'static str,
    /// The variable table.
    pub variables: &'static [Var],
    /// The unit table (only the units used are written).
    pub units: &'static [Unit],
    /// Default experiment.
    pub default_experiment: DefaultExperiment,
    /// Whether an output can change when an input is set, without a step
    /// (direct feedthrough). `false` for models whose outputs are states or
    /// held samples: the model description then declares that outputs
    /// depend on no input (`dependencies=""`), and no importer sees an
    /// algebraic loop through the FMU. Tested against the model's
    /// behaviour.
    pub direct_feedthrough: bool,
}

impl ModelInfo {
    /// Index of a variable by name.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.variables.iter().position(|v| v.name == name)
    }
    /// The model description XML.
    pub fn model_description(&self) -> String {
        xml::model_description(self)
    }
    /// The GUID (a hash of the description).
    pub fn guid(&self) -> String {
        xml::guid(self)
    }
}

/// Kind of a model failure, mapped to an FMI status.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ErrorKind {
    /// The step cannot be done as asked (fmi2Discard): a master may retry
    /// with a shorter step from a saved state.
    Discard,
    /// The instance cannot go on (fmi2Error).
    Error,
    /// The model ends the simulation here (fmi2Discard, and
    /// fmi2GetBooleanStatus(fmi2Terminated) answers true): a master stops
    /// normally with the results up to this step.
    Terminate,
}

/// A failure inside a model, with a message for the importer's log.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct ModelError {
    /// Status it maps to.
    pub kind: ErrorKind,
    /// Human-readable message naming file, variable, value and expectation.
    pub message: String,
}

impl ModelError {
    /// An error (fmi2Error).
    pub fn error(message: impl Into<String>) -> ModelError {
        ModelError {
            kind: ErrorKind::Error,
            message: message.into(),
        }
    }
    /// The end of the simulation, requested by the model (see
    /// [`ErrorKind::Terminate`]).
    pub fn terminate(message: impl Into<String>) -> ModelError {
        ModelError {
            kind: ErrorKind::Terminate,
            message: message.into(),
        }
    }
    /// A discarded step (fmi2Discard).
    pub fn discard(message: impl Into<String>) -> ModelError {
        ModelError {
            kind: ErrorKind::Discard,
            message: message.into(),
        }
    }
}

/// What a model gets besides its values: where its resources are and the
/// importer's logger.
pub struct Context<'a> {
    /// The unpacked `resources/` folder, if the importer gave one.
    pub resources: Option<&'a Path>,
    /// Logger of this instance.
    pub log: &'a Logger,
}

impl Context<'_> {
    /// Resolve a data file: an absolute path as is, a relative one inside
    /// the resources folder.
    pub fn resource_path(&self, rel: &str) -> Result<PathBuf, ModelError> {
        let p = Path::new(rel);
        if p.is_absolute() {
            return Ok(p.to_path_buf());
        }
        match self.resources {
            Some(r) => Ok(r.join(p)),
            None => Err(ModelError::error(format!(
                "cannot open {rel:?}: the importer gave no fmuResourceLocation"
            ))),
        }
    }
}

/// The largest data file a model reads (vessel data, controller data):
/// far above any real data set, far below what would exhaust memory.
pub const MAX_DATA_FILE_BYTES: u64 = 64 << 20;

/// Read a model's data file as text: only a regular file (never a device,
/// FIFO or folder, which could hang or never end), at most
/// [`MAX_DATA_FILE_BYTES`]; every error names the file and `what` it is.
pub fn read_data_file(path: &Path, what: &str) -> Result<String, String> {
    use std::io::Read;
    let f = path.display();
    let md = std::fs::metadata(path).map_err(|e| format!("{f}: cannot read the {what}: {e}"))?;
    if !md.is_file() {
        return Err(format!(
            "{f}: the {what} must be a regular file (this is a {})",
            if md.is_dir() {
                "folder"
            } else {
                "device, FIFO or socket"
            }
        ));
    }
    if md.len() > MAX_DATA_FILE_BYTES {
        return Err(format!(
            "{f}: the {what} has {} bytes, more than the limit of {MAX_DATA_FILE_BYTES}",
            md.len()
        ));
    }
    let file =
        std::fs::File::open(path).map_err(|e| format!("{f}: cannot read the {what}: {e}"))?;
    let mut text = String::new();
    file.take(MAX_DATA_FILE_BYTES + 1)
        .read_to_string(&mut text)
        .map_err(|e| format!("{f}: cannot read the {what}: {e}"))?;
    if text.len() as u64 > MAX_DATA_FILE_BYTES {
        return Err(format!(
            "{f}: the {what} grew past the limit of {MAX_DATA_FILE_BYTES} bytes while read"
        ));
    }
    Ok(text)
}

/// A model that can be exported as an FMI 2.0 Co-Simulation FMU.
///
/// Call order (enforced by the export layer): `instantiate` once per
/// instance (and again on reset); `initialize` when initialization mode
/// needs outputs or ends, after every parameter has passed the range checks
/// of the table; `step` for each communication step.
pub trait Model: Sized + Send + 'static {
    /// The dynamic state: everything `step` changes. It is what FMU state
    /// get/set/serialize saves, so it must hold every bit that matters.
    type State: Clone + Send + Serialize + DeserializeOwned;

    /// The model's description and variable table.
    fn info() -> &'static ModelInfo;

    /// Create the model (read static resources).
    fn instantiate(ctx: &Context) -> Result<Self, ModelError>;

    /// Compute the initial state and the initial values of all calculated
    /// variables from the parameters and inputs in `values`. A model without
    /// direct feedthrough ([`ModelInfo::direct_feedthrough`] false) declares
    /// that its outputs depend on no input, so its initialization may read
    /// parameters only: the layer does not run it again after an input is
    /// set in initialization mode (a master's initial exchange sets every
    /// connected input), only after a parameter is.
    fn initialize(
        &mut self,
        values: &mut Values,
        start_time: f64,
        ctx: &Context,
    ) -> Result<Self::State, ModelError>;

    /// Advance from `t` to `t + h`: read inputs from `values`, update the
    /// state, and write the outputs, unless the model writes them in
    /// [`Model::write_outputs`]. `t` is on the importer's step grid.
    fn step(
        &self,
        state: &mut Self::State,
        values: &mut Values,
        t: f64,
        h: f64,
        ctx: &Context,
    ) -> Result<(), ModelError>;

    /// Write the outputs of `state` into `values`: called by the layer when
    /// the importer first reads a value after a step (fmi2Get*, getting
    /// the FMU state), or sets a parameter, so that a step whose outputs
    /// nobody reads costs nothing for them (a master reading a plant every
    /// fifth step, say). Only for models without direct feedthrough
    /// ([`ModelInfo::direct_feedthrough`] false): setting an input cannot
    /// change the outputs. The outputs must depend on the state and the
    /// parameters only. Default: nothing (`step` writes them).
    fn write_outputs(&self, _state: &Self::State, _values: &mut Values, _ctx: &Context) {}
    /// Parameters in `values` may have changed since the model last heard
    /// (after its initialization, a set of a parameter, a restored FMU
    /// state, a reset): re-read what it keeps of them. The layer calls it
    /// before the next `step` or `write_outputs`, and only then, so that a
    /// model keeps its parameters between steps instead of reading them
    /// in every one. Default: nothing (a model that reads its parameters
    /// from `values` where it uses them).
    fn parameters_changed(&mut self, _values: &Values) {}

    /// Complete a state just restored (fmi2SetFMUstate, also after
    /// fmi2DeSerializeFMUstate): rebuild derived data the state does not
    /// carry. Default: nothing.
    fn restore_state(&self, _state: &mut Self::State, _values: &Values) {}

    /// Check a state about to be restored against the model as it is now
    /// initialized (after its parameters were applied): the sizes of its
    /// vectors, for instance. The default checks only its shape
    /// ([`Model::check_state_shape`]).
    fn check_state(&self, state: &Self::State, values: &Values) -> Result<(), String> {
        Self::check_state_shape(state, values)
    }

    /// After a step that ended the simulation ([`ModelError::terminate`]):
    /// the time it reached inside the step, when it got there (the FMU's
    /// `fmi2LastSuccessfulTime`, at which an importer takes its last
    /// sample, as the Reference FMU Stair reports its event time). Default:
    /// none (the step's start).
    fn time_reached(&self, _state: &Self::State) -> Option<f64> {
        None
    }

    /// The model's own rules among its parameters (beyond each variable's
    /// range, which the layer checks): checked at initialization, on a set
    /// of a tunable parameter between steps (which is refused, the value
    /// kept, when they fail) and on a restored FMU state. Default: none.
    fn check_parameters(_values: &Values) -> Result<(), String> {
        Ok(())
    }

    /// Check a deserialized state on its own (no model needed): lengths of
    /// vectors that follow from the table, finite numbers. Default: accept.
    fn check_state_shape(_state: &Self::State, _values: &Values) -> Result<(), String> {
        Ok(())
    }
}

/// Export the 34 FMI 2.0 Co-Simulation functions for a [`Model`].
///
/// Invoke once in a `cdylib` crate: `fmi2_export::export_fmu!(MyModel);`.
/// Every function is a one-line call into the generic [`api`] module.
#[macro_export]
macro_rules! export_fmu {
    ($m:ty) => {
        mod __fmi2_exports {
            #![allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
            use super::*;
            use $crate::api;
            use $crate::ffi::*;
            type M = $m;

            // One `#[no_mangle]` entry point per function of the shared
            // table (fmi2-sys), each calling the generic function of the
            // same name in `api`.
            use $crate::__fmi2_entry_points;
            $crate::ffi::fmi2_functions!(__fmi2_entry_points);
        }
    };
}

/// The entry points of [`export_fmu!`], from the shared table
/// [`fmi2_sys::fmi2_functions!`]: `M` is the model type of the module it
/// expands in.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_entry_points {
    ($($field:ident : $sym:ident => fn($($a:ident : $t:ty),*) $(-> $r:ty)?;)*) => {
        $(
            #[no_mangle]
            pub unsafe extern "C" fn $sym($($a: $t),*) $(-> $r)? {
                $crate::api::$field::<M>($($a),*)
            }
        )*
    };
}
