//! The FMI 2.0 CS functions as generic Rust functions; [`crate::export_fmu!`]
//! exports each under its C name. Every entry point checks its pointers,
//! catches panics (→ fmi2Fatal with a log message) and maps results to
//! FMI status codes.
#![allow(clippy::missing_safety_doc)]

use crate::ffi::*;
use crate::instance::{Instance, Snapshot, Status};
use crate::log::{cstring, Category, Logger};
use crate::resources::resource_dir;
use crate::vars::VarType;
use crate::Model;
use std::ffi::CStr;
use std::panic::{catch_unwind, AssertUnwindSafe};

fn panic_text(p: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic payload".to_string()
    }
}

fn code(r: Result<(), Status>) -> fmi2Status {
    match r {
        Ok(()) => FMI2_OK,
        Err(Status::Warning) => FMI2_WARNING,
        Err(Status::Discard) => FMI2_DISCARD,
        Err(Status::Error) => FMI2_ERROR,
        Err(Status::Fatal) => FMI2_FATAL,
    }
}

/// Run `f` on the instance behind `c`, with panics turned into fmi2Fatal.
unsafe fn with<M: Model>(
    c: fmi2Component,
    name: &str,
    f: impl FnOnce(&mut Instance<M>) -> Result<(), Status>,
) -> fmi2Status {
    if c.is_null() {
        return FMI2_ERROR;
    }
    let inst = &mut *(c as *mut Instance<M>);
    match catch_unwind(AssertUnwindSafe(|| f(inst))) {
        Ok(r) => code(r),
        Err(p) => {
            let msg = format!(
                "{}: panic inside {name}: {}; the instance is now unusable (fmi2Fatal)",
                M::info().model_identifier,
                panic_text(&*p)
            );
            inst.fatal(&msg);
            FMI2_FATAL
        }
    }
}

unsafe fn opt_str<'a>(p: fmi2String) -> Option<&'a str> {
    if p.is_null() {
        None
    } else {
        Some(CStr::from_ptr(p).to_str().unwrap_or(""))
    }
}

unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if p.is_null() {
        None
    } else {
        Some(std::slice::from_raw_parts(p, n))
    }
}

unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if p.is_null() {
        None
    } else {
        Some(std::slice::from_raw_parts_mut(p, n))
    }
}

fn null_arg<M: Model>(inst: &mut Instance<M>, call: &str) -> Status {
    inst.fail(&format!(
        "{call}: a NULL array was passed with a non-zero length"
    ))
}

/// fmi2GetTypesPlatform.
pub fn get_types_platform<M: Model>() -> *const fmi2Char {
    c"default".as_ptr()
}

/// fmi2GetVersion.
pub fn get_version<M: Model>() -> *const fmi2Char {
    c"2.0".as_ptr()
}

/// fmi2Instantiate.
pub unsafe fn instantiate<M: Model>(
    name: fmi2String,
    ty: fmi2Type,
    guid: fmi2String,
    res: fmi2String,
    cb: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let r = catch_unwind(AssertUnwindSafe(|| {
        // Copy everything: importers may pass temporaries.
        let callbacks = if cb.is_null() { None } else { Some(*cb) };
        let name = opt_str(name).unwrap_or("").to_string();
        let log = Logger::new(
            callbacks.and_then(|c| c.logger),
            callbacks.map_or(std::ptr::null_mut(), |c| c.componentEnvironment),
            &name,
            logging_on != 0,
        );
        let info = M::info();
        let id = info.model_identifier;
        if name.is_empty() {
            log.log(
                Category::Error,
                &format!("{id}: fmi2Instantiate: instanceName is NULL or empty"),
            );
            return std::ptr::null_mut();
        }
        if ty != FMI2_CO_SIMULATION {
            log.log(
                Category::Error,
                &format!("{id}: fmi2Instantiate: fmuType = {ty}, but this FMU supports only Co-Simulation (1)"),
            );
            return std::ptr::null_mut();
        }
        if guid.is_null() {
            log.log(
                Category::Error,
                &format!("{id}: fmi2Instantiate: fmuGUID is NULL; it must be the GUID of modelDescription.xml ({})", info.guid()),
            );
            return std::ptr::null_mut();
        }
        if let Some(g) = opt_str(guid) {
            if g != info.guid() {
                log.log(
                    Category::Error,
                    &format!("{id}: fmi2Instantiate: GUID {g} does not match this binary's {} (modelDescription.xml and binary are from different builds)", info.guid()),
                );
                return std::ptr::null_mut();
            }
        }
        let resources = match resource_dir(opt_str(res)) {
            Ok(r) => r,
            Err(e) => {
                log.log(Category::Error, &format!("{id}: fmi2Instantiate: {e}"));
                return std::ptr::null_mut();
            }
        };
        match Instance::<M>::new(log, resources) {
            Ok(inst) => Box::into_raw(Box::new(inst)) as fmi2Component,
            Err(e) => {
                // The logger moved into the failed constructor; log anew.
                let log = Logger::new(
                    callbacks.and_then(|c| c.logger),
                    callbacks.map_or(std::ptr::null_mut(), |c| c.componentEnvironment),
                    &name,
                    true,
                );
                log.log(Category::Error, &format!("{id}: fmi2Instantiate: {e}"));
                std::ptr::null_mut()
            }
        }
    }));
    r.unwrap_or(std::ptr::null_mut())
}

/// fmi2FreeInstance.
pub unsafe fn free_instance<M: Model>(c: fmi2Component) {
    if !c.is_null() {
        let _ = catch_unwind(AssertUnwindSafe(|| {
            drop(Box::from_raw(c as *mut Instance<M>))
        }));
    }
}

/// fmi2SetDebugLogging.
pub unsafe fn set_debug_logging<M: Model>(
    c: fmi2Component,
    on: fmi2Boolean,
    n: usize,
    cats: *const fmi2String,
) -> fmi2Status {
    with::<M>(c, "fmi2SetDebugLogging", |i| {
        let Some(cats) = slice(cats, n) else {
            return Err(null_arg(i, "fmi2SetDebugLogging"));
        };
        let names: Vec<String> = cats
            .iter()
            .map(|p| opt_str(*p).unwrap_or("").to_string())
            .collect();
        i.set_debug_logging(on != 0, &names)
    })
}

/// fmi2SetupExperiment.
pub unsafe fn setup_experiment<M: Model>(
    c: fmi2Component,
    _tol_defined: fmi2Boolean,
    _tol: fmi2Real,
    start: fmi2Real,
    stop_defined: fmi2Boolean,
    stop: fmi2Real,
) -> fmi2Status {
    with::<M>(c, "fmi2SetupExperiment", |i| {
        i.setup_experiment(start, (stop_defined != 0).then_some(stop))
    })
}

/// fmi2EnterInitializationMode.
pub unsafe fn enter_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    with::<M>(c, "fmi2EnterInitializationMode", |i| {
        i.enter_initialization_mode()
    })
}

/// fmi2ExitInitializationMode.
pub unsafe fn exit_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    with::<M>(c, "fmi2ExitInitializationMode", |i| {
        i.exit_initialization_mode()
    })
}

/// fmi2Terminate.
pub unsafe fn terminate<M: Model>(c: fmi2Component) -> fmi2Status {
    with::<M>(c, "fmi2Terminate", |i| i.terminate())
}

/// fmi2Reset.
pub unsafe fn reset<M: Model>(c: fmi2Component) -> fmi2Status {
    with::<M>(c, "fmi2Reset", |i| i.reset())
}

unsafe fn get_numeric<M: Model, T: Copy>(
    c: fmi2Component,
    call: &str,
    ty: VarType,
    vr: *const fmi2ValueReference,
    n: usize,
    v: *mut T,
    conv: impl Fn(f64) -> T,
) -> fmi2Status {
    with::<M>(c, call, |i| {
        let (Some(vrs), Some(out)) = (slice(vr, n), slice_mut(v, n)) else {
            return Err(null_arg(i, call));
        };
        let mut buf = [0.0f64; 64];
        for (chunk_vr, chunk_out) in vrs.chunks(64).zip(out.chunks_mut(64)) {
            let b = &mut buf[..chunk_vr.len()];
            i.get_num(ty, chunk_vr, b)?;
            for (o, x) in chunk_out.iter_mut().zip(b.iter()) {
                *o = conv(*x);
            }
        }
        Ok(())
    })
}

unsafe fn set_numeric<M: Model, T: Copy>(
    c: fmi2Component,
    call: &str,
    ty: VarType,
    vr: *const fmi2ValueReference,
    n: usize,
    v: *const T,
    conv: impl Fn(T) -> f64,
) -> fmi2Status {
    with::<M>(c, call, |i| {
        let (Some(vrs), Some(vals)) = (slice(vr, n), slice(v, n)) else {
            return Err(null_arg(i, call));
        };
        let mut buf = [0.0f64; 64];
        for (chunk_vr, chunk_v) in vrs.chunks(64).zip(vals.chunks(64)) {
            let b = &mut buf[..chunk_vr.len()];
            for (o, x) in b.iter_mut().zip(chunk_v.iter()) {
                *o = conv(*x);
            }
            i.set_num(ty, chunk_vr, b)?;
        }
        Ok(())
    })
}

/// fmi2GetReal.
pub unsafe fn get_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    v: *mut fmi2Real,
) -> fmi2Status {
    // Reals are the instance's own type: read straight into the caller's
    // array (no conversion buffer).
    with::<M>(c, "fmi2GetReal", |i| {
        let (Some(vrs), Some(out)) = (slice(vr, n), slice_mut(v, n)) else {
            return Err(null_arg(i, "fmi2GetReal"));
        };
        i.get_num(VarType::Real, vrs, out)
    })
}
/// fmi2GetInteger.
pub unsafe fn get_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    v: *mut fmi2Integer,
) -> fmi2Status {
    get_numeric::<M, i32>(c, "fmi2GetInteger", VarType::Integer, vr, n, v, |x| {
        x as i32
    })
}
/// fmi2GetBoolean.
pub unsafe fn get_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    v: *mut fmi2Boolean,
) -> fmi2Status {
    get_numeric::<M, i32>(c, "fmi2GetBoolean", VarType::Boolean, vr, n, v, |x| {
        (x != 0.0) as i32
    })
}
/// fmi2SetReal.
pub unsafe fn set_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    v: *const fmi2Real,
) -> fmi2Status {
    with::<M>(c, "fmi2SetReal", |i| {
        let (Some(vrs), Some(vals)) = (slice(vr, n), slice(v, n)) else {
            return Err(null_arg(i, "fmi2SetReal"));
        };
        i.set_num(VarType::Real, vrs, vals)
    })
}
/// fmi2SetInteger.
pub unsafe fn set_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    v: *const fmi2Integer,
) -> fmi2Status {
    set_numeric::<M, i32>(c, "fmi2SetInteger", VarType::Integer, vr, n, v, |x| {
        x as f64
    })
}
/// fmi2SetBoolean.
pub unsafe fn set_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    v: *const fmi2Boolean,
) -> fmi2Status {
    set_numeric::<M, i32>(c, "fmi2SetBoolean", VarType::Boolean, vr, n, v, |x| {
        if x != 0 {
            1.0
        } else {
            0.0
        }
    })
}

/// fmi2GetString: the strings stay valid until the next call on the instance.
pub unsafe fn get_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    v: *mut fmi2String,
) -> fmi2Status {
    with::<M>(c, "fmi2GetString", |i| {
        let (Some(vrs), Some(out)) = (slice(vr, n), slice_mut(v, n)) else {
            return Err(null_arg(i, "fmi2GetString"));
        };
        let s = i.get_str(vrs)?;
        i.string_cache = s.iter().map(|x| cstring(x)).collect();
        for (o, cs) in out.iter_mut().zip(i.string_cache.iter()) {
            *o = cs.as_ptr();
        }
        Ok(())
    })
}

/// fmi2SetString.
pub unsafe fn set_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    v: *const fmi2String,
) -> fmi2Status {
    with::<M>(c, "fmi2SetString", |i| {
        let (Some(vrs), Some(vals)) = (slice(vr, n), slice(v, n)) else {
            return Err(null_arg(i, "fmi2SetString"));
        };
        let mut s: Vec<String> = Vec::with_capacity(vals.len());
        for (k, p) in vals.iter().enumerate() {
            if p.is_null() {
                return Err(i.fail(&format!(
                    "fmi2SetString: value {k} (value reference {}) is NULL",
                    vrs[k]
                )));
            }
            match CStr::from_ptr(*p).to_str() {
                Ok(t) => s.push(t.to_string()),
                Err(e) => {
                    return Err(i.fail(&format!(
                        "fmi2SetString: value {k} (value reference {}) is not UTF-8 text ({e}); FMI 2.0 strings are UTF-8",
                        vrs[k]
                    )))
                }
            }
        }
        i.set_str(vrs, &s)
    })
}

/// fmi2GetFMUstate: allocates a new state or overwrites the one given.
pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status {
    with::<M>(c, "fmi2GetFMUstate", |i| {
        if s.is_null() {
            return Err(i.fail("fmi2GetFMUstate: FMUstate pointer is NULL"));
        }
        let snap = i.get_state()?;
        if (*s).is_null() {
            *s = Box::into_raw(Box::new(snap)) as fmi2FMUstate;
        } else {
            *(*s as *mut Snapshot<M>) = snap;
        }
        Ok(())
    })
}

/// fmi2SetFMUstate.
pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, s: fmi2FMUstate) -> fmi2Status {
    with::<M>(c, "fmi2SetFMUstate", |i| {
        if s.is_null() {
            return Err(i.fail("fmi2SetFMUstate: FMUstate is NULL"));
        }
        let snap = &*(s as *const Snapshot<M>);
        i.set_state(snap)
    })
}

/// fmi2FreeFMUstate.
pub unsafe fn free_fmu_state<M: Model>(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status {
    with::<M>(c, "fmi2FreeFMUstate", |_| {
        if !s.is_null() && !(*s).is_null() {
            drop(Box::from_raw(*s as *mut Snapshot<M>));
            *s = std::ptr::null_mut();
        }
        Ok(())
    })
}

/// fmi2SerializedFMUstateSize.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi2Component,
    s: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    with::<M>(c, "fmi2SerializedFMUstateSize", |i| {
        if s.is_null() || size.is_null() {
            return Err(i.fail("fmi2SerializedFMUstateSize: NULL argument"));
        }
        let b = i.serialize_state(&*(s as *const Snapshot<M>))?;
        *size = b.len();
        Ok(())
    })
}

/// fmi2SerializeFMUstate.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi2Component,
    s: fmi2FMUstate,
    bytes: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    with::<M>(c, "fmi2SerializeFMUstate", |i| {
        if s.is_null() || bytes.is_null() {
            return Err(i.fail("fmi2SerializeFMUstate: NULL argument"));
        }
        let b = i.serialize_state(&*(s as *const Snapshot<M>))?;
        if b.len() != size {
            return Err(i.fail(&format!(
                "fmi2SerializeFMUstate: buffer of {size} bytes given, the state needs {} (ask fmi2SerializedFMUstateSize)",
                b.len()
            )));
        }
        std::ptr::copy_nonoverlapping(b.as_ptr(), bytes as *mut u8, size);
        Ok(())
    })
}

/// fmi2DeSerializeFMUstate.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    s: *mut fmi2FMUstate,
) -> fmi2Status {
    with::<M>(c, "fmi2DeSerializeFMUstate", |i| {
        if s.is_null() || (bytes.is_null() && size > 0) {
            return Err(i.fail("fmi2DeSerializeFMUstate: NULL argument"));
        }
        let b = if size == 0 {
            &[][..]
        } else {
            std::slice::from_raw_parts(bytes as *const u8, size)
        };
        let snap = i.deserialize_state(b)?;
        if (*s).is_null() {
            *s = Box::into_raw(Box::new(snap)) as fmi2FMUstate;
        } else {
            *(*s as *mut Snapshot<M>) = snap;
        }
        Ok(())
    })
}

/// A function this FMU declares it does not provide.
pub unsafe fn unsupported<M: Model>(c: fmi2Component, call: &str, why: &str) -> fmi2Status {
    with::<M>(c, call, |i| {
        i.log.log(
            Category::Error,
            &format!(
                "{}: {call} is not supported: {why}",
                M::info().model_identifier
            ),
        );
        Err(Status::Error)
    })
}

/// fmi2DoStep.
pub unsafe fn do_step<M: Model>(
    c: fmi2Component,
    t: fmi2Real,
    h: fmi2Real,
    _no_prior: fmi2Boolean,
) -> fmi2Status {
    with::<M>(c, "fmi2DoStep", |i| i.do_step(t, h))
}

/// fmi2GetStatus: only fmi2DoStepStatus, which is never pending.
pub unsafe fn get_status<M: Model>(
    c: fmi2Component,
    k: fmi2StatusKind,
    v: *mut fmi2Status,
) -> fmi2Status {
    with::<M>(c, "fmi2GetStatus", |i| {
        i.status_check()?;
        if k != FMI2_DO_STEP_STATUS || v.is_null() {
            return Err(i.fail(&format!(
                "fmi2GetStatus: status kind {k} is not available (only fmi2DoStepStatus)"
            )));
        }
        *v = i.last_status();
        Ok(())
    })
}

/// fmi2GetRealStatus: fmi2LastSuccessfulTime.
pub unsafe fn get_real_status<M: Model>(
    c: fmi2Component,
    k: fmi2StatusKind,
    v: *mut fmi2Real,
) -> fmi2Status {
    with::<M>(c, "fmi2GetRealStatus", |i| {
        i.status_check()?;
        if k != FMI2_LAST_SUCCESSFUL_TIME || v.is_null() {
            return Err(i.fail(&format!(
                "fmi2GetRealStatus: status kind {k} is not available (only fmi2LastSuccessfulTime)"
            )));
        }
        *v = i.time();
        Ok(())
    })
}

/// fmi2GetIntegerStatus: no integer status exists in FMI 2.0.
pub unsafe fn get_integer_status<M: Model>(
    c: fmi2Component,
    k: fmi2StatusKind,
    _v: *mut fmi2Integer,
) -> fmi2Status {
    with::<M>(c, "fmi2GetIntegerStatus", |i| {
        i.status_check()?;
        Err(i.fail(&format!(
            "fmi2GetIntegerStatus: status kind {k} is not available"
        )))
    })
}

/// fmi2GetBooleanStatus: fmi2Terminated (true after a step in which the
/// model ended the simulation).
pub unsafe fn get_boolean_status<M: Model>(
    c: fmi2Component,
    k: fmi2StatusKind,
    v: *mut fmi2Boolean,
) -> fmi2Status {
    with::<M>(c, "fmi2GetBooleanStatus", |i| {
        i.status_check()?;
        if k != FMI2_TERMINATED || v.is_null() {
            return Err(i.fail(&format!(
                "fmi2GetBooleanStatus: status kind {k} is not available (only fmi2Terminated)"
            )));
        }
        *v = if i.terminated() {
            FMI2_TRUE
        } else {
            FMI2_FALSE
        };
        Ok(())
    })
}

/// fmi2GetStringStatus: pending status text, never pending.
pub unsafe fn get_string_status<M: Model>(
    c: fmi2Component,
    k: fmi2StatusKind,
    _v: *mut fmi2String,
) -> fmi2Status {
    with::<M>(c, "fmi2GetStringStatus", |i| {
        i.status_check()?;
        Err(i.fail(&format!(
            "fmi2GetStringStatus: status kind {k} is not available (no step is ever pending)"
        )))
    })
}

/// fmi2GetDirectionalDerivative: not provided (providesDirectionalDerivative is false).
pub unsafe fn get_directional_derivative<M: Model>(
    c: fmi2Component,
    _u: *const fmi2ValueReference,
    _nu: usize,
    _z: *const fmi2ValueReference,
    _nz: usize,
    _du: *const fmi2Real,
    _dz: *mut fmi2Real,
) -> fmi2Status {
    unsupported::<M>(
        c,
        "fmi2GetDirectionalDerivative",
        "providesDirectionalDerivative is false",
    )
}

/// fmi2SetRealInputDerivatives: not supported (canInterpolateInputs is false).
pub unsafe fn set_real_input_derivatives<M: Model>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _n: usize,
    _order: *const fmi2Integer,
    _v: *const fmi2Real,
) -> fmi2Status {
    unsupported::<M>(
        c,
        "fmi2SetRealInputDerivatives",
        "canInterpolateInputs is false",
    )
}

/// fmi2GetRealOutputDerivatives: not supported (maxOutputDerivativeOrder is 0).
pub unsafe fn get_real_output_derivatives<M: Model>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _n: usize,
    _order: *const fmi2Integer,
    _v: *mut fmi2Real,
) -> fmi2Status {
    unsupported::<M>(
        c,
        "fmi2GetRealOutputDerivatives",
        "maxOutputDerivativeOrder is 0",
    )
}

/// fmi2CancelStep: steps are never asynchronous.
pub unsafe fn cancel_step<M: Model>(c: fmi2Component) -> fmi2Status {
    unsupported::<M>(
        c,
        "fmi2CancelStep",
        "steps are never asynchronous (canRunAsynchronuously is false)",
    )
}
