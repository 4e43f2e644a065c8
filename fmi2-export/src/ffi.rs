//! Raw FMI 2.0 C types, written by hand after `fmi2TypesPlatform.h` and
//! `fmi2FunctionTypes.h` (so that FMU builds need no bindgen).
#![allow(non_camel_case_types, non_snake_case)]

use std::os::raw::{c_char, c_int, c_uint, c_void};

/// Opaque instance pointer handed to the importer.
pub type fmi2Component = *mut c_void;
/// Opaque importer environment pointer passed back to callbacks.
pub type fmi2ComponentEnvironment = *mut c_void;
/// Opaque FMU state pointer.
pub type fmi2FMUstate = *mut c_void;
/// Value reference.
pub type fmi2ValueReference = c_uint;
/// Real.
pub type fmi2Real = f64;
/// Integer.
pub type fmi2Integer = c_int;
/// Boolean (a C int).
pub type fmi2Boolean = c_int;
/// Character.
pub type fmi2Char = c_char;
/// C string.
pub type fmi2String = *const fmi2Char;
/// Byte of a serialized FMU state.
pub type fmi2Byte = c_char;
/// Status code (an enum in C, passed as int).
pub type fmi2Status = c_int;
/// Status kind for fmi2Get*Status.
pub type fmi2StatusKind = c_int;
/// FMU type: model exchange (0) or co-simulation (1).
pub type fmi2Type = c_int;

/// fmi2True.
pub const FMI2_TRUE: fmi2Boolean = 1;
/// fmi2False.
pub const FMI2_FALSE: fmi2Boolean = 0;

/// fmi2OK.
pub const FMI2_OK: fmi2Status = 0;
/// fmi2Warning.
pub const FMI2_WARNING: fmi2Status = 1;
/// fmi2Discard.
pub const FMI2_DISCARD: fmi2Status = 2;
/// fmi2Error.
pub const FMI2_ERROR: fmi2Status = 3;
/// fmi2Fatal.
pub const FMI2_FATAL: fmi2Status = 4;
/// fmi2Pending.
pub const FMI2_PENDING: fmi2Status = 5;

/// fmi2ModelExchange.
pub const FMI2_MODEL_EXCHANGE: fmi2Type = 0;
/// fmi2CoSimulation.
pub const FMI2_CO_SIMULATION: fmi2Type = 1;

/// fmi2DoStepStatus.
pub const FMI2_DO_STEP_STATUS: fmi2StatusKind = 0;
/// fmi2PendingStatus.
pub const FMI2_PENDING_STATUS: fmi2StatusKind = 1;
/// fmi2LastSuccessfulTime.
pub const FMI2_LAST_SUCCESSFUL_TIME: fmi2StatusKind = 2;
/// fmi2Terminated.
pub const FMI2_TERMINATED: fmi2StatusKind = 3;

/// The importer's logger: C-variadic, `message` is a printf format.
pub type fmi2CallbackLogger = Option<
    unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        ...
    ),
>;
/// calloc-like allocator (may be NULL; we never use it).
pub type fmi2CallbackAllocateMemory = Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>;
/// free-like deallocator (may be NULL; we never use it).
pub type fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(*mut c_void)>;
/// Asynchronous step-finished callback (unused: we never return fmi2Pending).
pub type fmi2StepFinished = Option<unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2Status)>;

/// The callback struct given to fmi2Instantiate.
#[repr(C)]
#[derive(Clone, Copy)]
pub struct fmi2CallbackFunctions {
    /// Logger.
    pub logger: fmi2CallbackLogger,
    /// Allocator.
    pub allocateMemory: fmi2CallbackAllocateMemory,
    /// Deallocator.
    pub freeMemory: fmi2CallbackFreeMemory,
    /// Step finished.
    pub stepFinished: fmi2StepFinished,
    /// Environment pointer passed back to the logger.
    pub componentEnvironment: fmi2ComponentEnvironment,
}

/// Name of a status code, for log messages.
pub fn status_name(s: fmi2Status) -> &'static str {
    match s {
        FMI2_OK => "fmi2OK",
        FMI2_WARNING => "fmi2Warning",
        FMI2_DISCARD => "fmi2Discard",
        FMI2_ERROR => "fmi2Error",
        FMI2_FATAL => "fmi2Fatal",
        FMI2_PENDING => "fmi2Pending",
        _ => "fmi2Status(?)",
    }
}
