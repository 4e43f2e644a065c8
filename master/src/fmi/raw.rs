//! The 34 FMI 2.0 CS functions resolved from a binary.
#![allow(missing_docs)]

use std::ffi::c_void;
use std::os::raw::{c_char, c_int};
use std::path::Path;

type C = *mut c_void;
type Vr = *const u32;

/// fmi2CallbackFunctions as the C header lays it out.
#[repr(C)]
pub struct CallbackFunctions {
    pub logger: *const c_void,
    pub allocate: *const c_void,
    pub free: *const c_void,
    pub step_finished: *const c_void,
    pub env: *mut c_void,
}

macro_rules! api {
    ($($field:ident : $sym:literal => fn($($a:ty),*) $(-> $r:ty)?;)*) => {
        /// All 34 functions of an FMI 2.0 Co-Simulation binary.
        pub struct Api {
            _lib: libloading::Library,
            $(pub $field: unsafe extern "C" fn($($a),*) $(-> $r)?,)*
        }
        impl Api {
            /// Open a binary and resolve every function; names the missing ones.
            pub fn load(path: &Path) -> Result<Api, String> {
                let lib = unsafe { libloading::Library::new(path) }.map_err(|e| format!("cannot load: {e}"))?;
                let mut missing = Vec::new();
                $(
                    let $field = match unsafe { lib.get::<unsafe extern "C" fn($($a),*) $(-> $r)?>(concat!($sym, "\0").as_bytes()) } {
                        Ok(s) => Some(*s),
                        Err(_) => { missing.push($sym); None }
                    };
                )*
                if !missing.is_empty() {
                    return Err(format!("missing FMI 2.0 functions: {}", missing.join(", ")));
                }
                Ok(Api { _lib: lib, $($field: $field.unwrap(),)* })
            }
        }
    };
}

api! {
    get_types_platform: "fmi2GetTypesPlatform" => fn() -> *const c_char;
    get_version: "fmi2GetVersion" => fn() -> *const c_char;
    set_debug_logging: "fmi2SetDebugLogging" => fn(C, c_int, usize, *const *const c_char) -> c_int;
    instantiate: "fmi2Instantiate" => fn(*const c_char, c_int, *const c_char, *const c_char, *const CallbackFunctions, c_int, c_int) -> C;
    free_instance: "fmi2FreeInstance" => fn(C);
    setup_experiment: "fmi2SetupExperiment" => fn(C, c_int, f64, f64, c_int, f64) -> c_int;
    enter_initialization_mode: "fmi2EnterInitializationMode" => fn(C) -> c_int;
    exit_initialization_mode: "fmi2ExitInitializationMode" => fn(C) -> c_int;
    terminate: "fmi2Terminate" => fn(C) -> c_int;
    reset: "fmi2Reset" => fn(C) -> c_int;
    get_real: "fmi2GetReal" => fn(C, Vr, usize, *mut f64) -> c_int;
    get_integer: "fmi2GetInteger" => fn(C, Vr, usize, *mut c_int) -> c_int;
    get_boolean: "fmi2GetBoolean" => fn(C, Vr, usize, *mut c_int) -> c_int;
    get_string: "fmi2GetString" => fn(C, Vr, usize, *mut *const c_char) -> c_int;
    set_real: "fmi2SetReal" => fn(C, Vr, usize, *const f64) -> c_int;
    set_integer: "fmi2SetInteger" => fn(C, Vr, usize, *const c_int) -> c_int;
    set_boolean: "fmi2SetBoolean" => fn(C, Vr, usize, *const c_int) -> c_int;
    set_string: "fmi2SetString" => fn(C, Vr, usize, *const *const c_char) -> c_int;
    get_fmu_state: "fmi2GetFMUstate" => fn(C, *mut C) -> c_int;
    set_fmu_state: "fmi2SetFMUstate" => fn(C, C) -> c_int;
    free_fmu_state: "fmi2FreeFMUstate" => fn(C, *mut C) -> c_int;
    serialized_fmu_state_size: "fmi2SerializedFMUstateSize" => fn(C, C, *mut usize) -> c_int;
    serialize_fmu_state: "fmi2SerializeFMUstate" => fn(C, C, *mut c_char, usize) -> c_int;
    deserialize_fmu_state: "fmi2DeSerializeFMUstate" => fn(C, *const c_char, usize, *mut C) -> c_int;
    get_directional_derivative: "fmi2GetDirectionalDerivative" => fn(C, Vr, usize, Vr, usize, *const f64, *mut f64) -> c_int;
    set_real_input_derivatives: "fmi2SetRealInputDerivatives" => fn(C, Vr, usize, *const c_int, *const f64) -> c_int;
    get_real_output_derivatives: "fmi2GetRealOutputDerivatives" => fn(C, Vr, usize, *const c_int, *mut f64) -> c_int;
    do_step: "fmi2DoStep" => fn(C, f64, f64, c_int) -> c_int;
    cancel_step: "fmi2CancelStep" => fn(C) -> c_int;
    get_status: "fmi2GetStatus" => fn(C, c_int, *mut c_int) -> c_int;
    get_real_status: "fmi2GetRealStatus" => fn(C, c_int, *mut f64) -> c_int;
    get_integer_status: "fmi2GetIntegerStatus" => fn(C, c_int, *mut c_int) -> c_int;
    get_boolean_status: "fmi2GetBooleanStatus" => fn(C, c_int, *mut c_int) -> c_int;
    get_string_status: "fmi2GetStringStatus" => fn(C, c_int, *mut *const c_char) -> c_int;
}
