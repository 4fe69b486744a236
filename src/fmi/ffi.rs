//! The C ABI of the FMU: exactly the 34 functions of FMI 2.0 for co-simulation (the common
//! functions of section 2.1 and those of section 4.2), exported unmangled from the cdylib.
//!
//! Every entry point
//! - rejects a null or foreign `fmi2Component` (the instance carries a magic number),
//! - checks every pointer and array length before building a slice from it,
//! - runs the body inside `catch_unwind`, so no panic crosses the ABI: a panic becomes
//!   fmi2Error with a logged message and the instance goes to the Error phase.
//!
//! The type names mirror `fmi2TypesPlatform.h` / `fmi2FunctionTypes.h` so that the cbindgen
//! header (build.rs) declares the functions with the official typedef names and a C compiler can
//! check them against the official `fmi2Functions.h`.

//!
//! # Safety contract
//! The exports are called from C under the FMI 2.0 calling rules: a component comes from
//! fmi2Instantiate and is used by one thread at a time, and every array argument holds the
//! stated number of elements. That contract, not the Rust signature, is their precondition,
//! which is why clippy's `not_unsafe_ptr_arg_deref` is allowed here (the C signatures are fixed
//! by the standard); each dereference is behind a null/length check and a `SAFETY:` comment.

#![allow(non_camel_case_types, non_snake_case, clippy::not_unsafe_ptr_arg_deref)]

use super::instance::{AccessError, Instance, LogSink, Logger, Model, SavedState, Status};
use super::model::{TmfModel, TmfModelState};
use super::resource::resource_directory;
use super::{MODEL_IDENTIFIER, TYPES_PLATFORM, VERSION};
use std::ffi::{c_char, c_int, c_uint, c_void, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr::null_mut;

pub type fmi2Component = *mut c_void;
pub type fmi2ComponentEnvironment = *mut c_void;
pub type fmi2FMUstate = *mut c_void;
pub type fmi2ValueReference = c_uint;
pub type fmi2Real = f64;
pub type fmi2Integer = c_int;
pub type fmi2Boolean = c_int;
pub type fmi2Char = c_char;
pub type fmi2String = *const fmi2Char;
pub type fmi2Byte = c_char;
/// Received and returned as a plain int: an out-of-range value from C must not become an
/// invalid Rust enum.
pub type fmi2Status = c_int;
pub type fmi2Type = c_int;
pub type fmi2StatusKind = c_int;

const FMI2_CO_SIMULATION: fmi2Type = 1;
const FMI2_LAST_SUCCESSFUL_TIME: fmi2StatusKind = 2;
const FMI2_TERMINATED: fmi2StatusKind = 3;
const FMI2_ERROR: fmi2Status = 3;

/// `fmi2CallbackFunctions` of `fmi2FunctionTypes.h`.
#[repr(C)]
pub struct fmi2CallbackFunctions {
    pub logger: Option<super::instance::LoggerFunction>,
    pub allocateMemory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    pub freeMemory: Option<unsafe extern "C" fn(*mut c_void)>,
    pub stepFinished: Option<unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2Status)>,
    pub componentEnvironment: fmi2ComponentEnvironment,
}

type TmfInstance = Instance<TmfModel>;
type TmfSavedState = SavedState<TmfModelState>;

/// Runs `body` on the instance behind `c`, converting a caught panic into fmi2Error.
fn with_instance(
    c: fmi2Component,
    function: &'static str,
    body: impl FnOnce(&mut TmfInstance) -> Status,
) -> fmi2Status {
    let Some(instance) = instance_ref(c) else {
        return FMI2_ERROR;
    };
    match catch_unwind(AssertUnwindSafe(|| body(&mut *instance))) {
        Ok(status) => status.code(),
        Err(payload) => instance
            .panicked(function, &panic_message(&*payload))
            .code(),
    }
}

/// The live instance behind `c`, or `None` for a null or foreign pointer.
fn instance_ref<'a>(c: fmi2Component) -> Option<&'a mut TmfInstance> {
    if c.is_null() {
        return None;
    }
    // SAFETY: a non-null fmi2Component is, by the FMI 2.0 calling rules, a pointer returned by
    // fmi2Instantiate (a leaked `Box<TmfInstance>`) that has not been passed to
    // fmi2FreeInstance; the importer never calls into one instance from two threads at once,
    // so this exclusive borrow is the only one. The magic number catches stale pointers.
    let instance = unsafe { &mut *(c as *mut TmfInstance) };
    instance.is_valid().then_some(instance)
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(text) = payload.downcast_ref::<&str>() {
        format!("panic: {text}")
    } else if let Some(text) = payload.downcast_ref::<String>() {
        format!("panic: {text}")
    } else {
        "panic".into()
    }
}

/// `ptr[..len]` as a slice; `Err` names the null pointer or the impossible length.
///
/// # Safety
/// When non-null, `ptr` must point to `len` initialized values that stay valid and unaliased
/// for `'a` (the FMI caller's guarantee for the arrays it passes).
unsafe fn slice<'a, T>(ptr: *const T, len: usize, what: &str) -> Result<&'a [T], String> {
    if len == 0 {
        return Ok(&[]);
    }
    if ptr.is_null() {
        return Err(format!("{what} is NULL"));
    }
    if len > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return Err(format!("array length {len} of {what} is impossible"));
    }
    // SAFETY: non-null, length checked against isize::MAX bytes, validity per the contract.
    Ok(unsafe { std::slice::from_raw_parts(ptr, len) })
}

/// Mutable counterpart of [`slice`].
///
/// # Safety
/// As for [`slice`], and the memory must be writable.
unsafe fn slice_mut<'a, T>(ptr: *mut T, len: usize, what: &str) -> Result<&'a mut [T], String> {
    if len == 0 {
        return Ok(&mut []);
    }
    if ptr.is_null() {
        return Err(format!("{what} is NULL"));
    }
    if len > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return Err(format!("array length {len} of {what} is impossible"));
    }
    // SAFETY: non-null, length checked against isize::MAX bytes, validity per the contract.
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, len) })
}

/// A C string argument as UTF-8 text.
///
/// # Safety
/// When non-null, `text` must point to a NUL-terminated string valid for `'a`.
unsafe fn text<'a>(text: fmi2String, what: &str) -> Result<&'a str, String> {
    if text.is_null() {
        return Err(format!("{what} is NULL"));
    }
    // SAFETY: non-null and NUL-terminated per the contract.
    let c_text = unsafe { CStr::from_ptr(text) };
    c_text
        .to_str()
        .map_err(|_| format!("{what} is not valid UTF-8"))
}

// ---------------------------------------------------------------------------------------------
// Inquire platform and version, logging

#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    TYPES_PLATFORM.as_ptr()
}

#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    VERSION.as_ptr()
}

#[no_mangle]
pub extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    const F: &str = "fmi2SetDebugLogging";
    with_instance(c, F, |instance| {
        // SAFETY: `categories` holds `nCategories` C strings (FMI 2.0 section 2.1.5).
        let pointers = match unsafe { slice(categories, nCategories, "categories[]") } {
            Ok(p) => p,
            Err(message) => return instance.error(F, &message),
        };
        let mut names = Vec::with_capacity(pointers.len());
        for &pointer in pointers {
            // SAFETY: each entry is a NUL-terminated category name per the same contract.
            match unsafe { text(pointer, "a category name") } {
                Ok(name) => names.push(name),
                Err(message) => return instance.error(F, &message),
            }
        }
        instance.set_debug_logging(loggingOn != 0, &names)
    })
}

// ---------------------------------------------------------------------------------------------
// Creation and destruction

#[no_mangle]
pub extern "C" fn fmi2Instantiate(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    let created = catch_unwind(AssertUnwindSafe(|| {
        instantiate(
            instanceName,
            fmuType,
            fmuGUID,
            fmuResourceLocation,
            functions,
            loggingOn != 0,
        )
    }));
    match created {
        Ok(Some(instance)) => Box::into_raw(instance) as fmi2Component,
        _ => null_mut(),
    }
}

fn instantiate(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    logging_on: bool,
) -> Option<Box<TmfInstance>> {
    if functions.is_null() {
        return None;
    }
    // SAFETY: non-null, and the importer passes a valid fmi2CallbackFunctions that lives at
    // least until fmi2FreeInstance (FMI 2.0 section 2.1.5); we copy out what we keep.
    let functions = unsafe { &*functions };
    let function = functions.logger?;
    // SAFETY: instanceName is NULL or a NUL-terminated string per the same section.
    let name = unsafe { text(instance_name, "instanceName") };
    let mut logger = Logger::new(
        LogSink::Callback {
            function,
            environment: functions.componentEnvironment,
        },
        name.as_ref().map_or("?", |n| n),
        logging_on,
    );
    match name.and_then(|_| create_model(fmu_type, guid, resource_location)) {
        Ok(model) => Some(Box::new(Instance::new(model, logger))),
        Err(message) => {
            logger.log(Status::Error, &format!("fmi2Instantiate: {message}"));
            None
        }
    }
}

/// The model for the arguments of fmi2Instantiate, or the reason why there is none.
fn create_model(
    fmu_type: fmi2Type,
    guid: fmi2String,
    resource_location: fmi2String,
) -> Result<TmfModel, String> {
    if fmu_type != FMI2_CO_SIMULATION {
        return Err(format!(
            "fmuType = {fmu_type}: the FMU '{MODEL_IDENTIFIER}' supports only co-simulation (fmi2CoSimulation = {FMI2_CO_SIMULATION})"
        ));
    }
    // SAFETY: fmuGUID and fmuResourceLocation are NULL or NUL-terminated strings (section 2.1.5).
    let (guid, location) = unsafe {
        (
            text(guid, "fmuGUID")?,
            text(resource_location, "fmuResourceLocation")?,
        )
    };
    let directory = resource_directory(location).map_err(|e| e.to_string())?;
    TmfModel::from_resources(&directory, guid).map_err(|e| e.to_string())
}

#[no_mangle]
pub extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    let Some(instance) = instance_ref(c) else {
        return;
    };
    instance.invalidate();
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `c` is the live `Box<TmfInstance>` leaked by fmi2Instantiate (checked by
        // instance_ref); ownership returns here exactly once, the magic is cleared above.
        drop(unsafe { Box::from_raw(c as *mut TmfInstance) });
    }));
}

// ---------------------------------------------------------------------------------------------
// Initialization, termination, reset

#[no_mangle]
pub extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    _toleranceDefined: fmi2Boolean,
    _tolerance: fmi2Real,
    startTime: fmi2Real,
    _stopTimeDefined: fmi2Boolean,
    _stopTime: fmi2Real,
) -> fmi2Status {
    with_instance(c, "fmi2SetupExperiment", |i| i.setup_experiment(startTime))
}

#[no_mangle]
pub extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    with_instance(c, "fmi2EnterInitializationMode", |i| {
        i.enter_initialization_mode()
    })
}

#[no_mangle]
pub extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    with_instance(c, "fmi2ExitInitializationMode", |i| {
        i.exit_initialization_mode()
    })
}

#[no_mangle]
pub extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    with_instance(c, "fmi2Terminate", |i| i.terminate())
}

#[no_mangle]
pub extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    with_instance(c, "fmi2Reset", |i| i.reset())
}

// ---------------------------------------------------------------------------------------------
// Getting and setting variable values

/// The `vr[]` and `value[]` arrays of a get call as slices, or fmi2Error.
///
/// # Safety
/// `vr` and `value` must be NULL or arrays of `nvr` elements (the FMI caller's guarantee).
unsafe fn get_arrays<'a, T>(
    instance: &mut TmfInstance,
    function: &str,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut T,
) -> Result<(&'a [u32], &'a mut [T]), Status> {
    // SAFETY: forwarded contract of this function.
    let arrays = unsafe { (slice(vr, nvr, "vr[]"), slice_mut(value, nvr, "value[]")) };
    match arrays {
        (Ok(vrs), Ok(values)) => Ok((vrs, values)),
        (Err(message), _) | (_, Err(message)) => Err(instance.error(function, &message)),
    }
}

/// The `vr[]` and `value[]` arrays of a set call as slices, or fmi2Error.
///
/// # Safety
/// `vr` and `value` must be NULL or arrays of `nvr` elements (the FMI caller's guarantee).
unsafe fn set_arrays<'a, T>(
    instance: &mut TmfInstance,
    function: &str,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const T,
) -> Result<(&'a [u32], &'a [T]), Status> {
    // SAFETY: forwarded contract of this function.
    let arrays = unsafe { (slice(vr, nvr, "vr[]"), slice(value, nvr, "value[]")) };
    match arrays {
        (Ok(vrs), Ok(values)) => Ok((vrs, values)),
        (Err(message), _) | (_, Err(message)) => Err(instance.error(function, &message)),
    }
}

#[no_mangle]
pub extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2GetReal";
    with_instance(c, F, |i| {
        // SAFETY: FMI 2.0 section 2.1.7: vr and value are arrays of nvr elements.
        match unsafe { get_arrays(i, F, vr, nvr, value) } {
            Ok((vrs, values)) => i.get_values(F, vrs, values, |m, r| m.get_real(r)),
            Err(status) => status,
        }
    })
}

#[no_mangle]
pub extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    const F: &str = "fmi2GetInteger";
    with_instance(c, F, |i| {
        // SAFETY: FMI 2.0 section 2.1.7: vr and value are arrays of nvr elements.
        match unsafe { get_arrays(i, F, vr, nvr, value) } {
            Ok((vrs, values)) => i.get_values(F, vrs, values, |m, r| m.get_integer(r)),
            Err(status) => status,
        }
    })
}

#[no_mangle]
pub extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    const F: &str = "fmi2GetBoolean";
    with_instance(c, F, |i| {
        // SAFETY: FMI 2.0 section 2.1.7: vr and value are arrays of nvr elements.
        match unsafe { get_arrays(i, F, vr, nvr, value) } {
            Ok((vrs, values)) => i.get_values(F, vrs, values, |m, r| {
                m.get_boolean(r).map(fmi2Boolean::from)
            }),
            Err(status) => status,
        }
    })
}

#[no_mangle]
pub extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    const F: &str = "fmi2GetString";
    with_instance(c, F, |i| {
        // SAFETY: FMI 2.0 section 2.1.7: vr and value are arrays of nvr elements.
        match unsafe { get_arrays(i, F, vr, nvr, value) } {
            Ok((vrs, values)) => {
                i.get_values(F, vrs, values, |m, r| m.get_string(r).map(CStr::as_ptr))
            }
            Err(status) => status,
        }
    })
}

#[no_mangle]
pub extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2SetReal";
    with_instance(c, F, |i| {
        // SAFETY: FMI 2.0 section 2.1.7: vr and value are arrays of nvr elements.
        match unsafe { set_arrays(i, F, vr, nvr, value) } {
            Ok((vrs, values)) => {
                i.set_values(F, vrs, values, |m, r, v, init| m.set_real(r, v, init))
            }
            Err(status) => status,
        }
    })
}

#[no_mangle]
pub extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    const F: &str = "fmi2SetInteger";
    with_instance(c, F, |i| {
        // SAFETY: FMI 2.0 section 2.1.7: vr and value are arrays of nvr elements.
        match unsafe { set_arrays(i, F, vr, nvr, value) } {
            Ok((vrs, values)) => {
                i.set_values(F, vrs, values, |m, r, v, init| m.set_integer(r, v, init))
            }
            Err(status) => status,
        }
    })
}

#[no_mangle]
pub extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    const F: &str = "fmi2SetBoolean";
    with_instance(c, F, |i| {
        // SAFETY: FMI 2.0 section 2.1.7: vr and value are arrays of nvr elements.
        match unsafe { set_arrays(i, F, vr, nvr, value) } {
            Ok((vrs, values)) => i.set_values(F, vrs, values, |m, r, v, init| {
                m.set_boolean(r, v != 0, init)
            }),
            Err(status) => status,
        }
    })
}

#[no_mangle]
pub extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    const F: &str = "fmi2SetString";
    with_instance(c, F, |i| {
        // SAFETY: FMI 2.0 section 2.1.7: vr and value are arrays of nvr elements.
        match unsafe { set_arrays(i, F, vr, nvr, value) } {
            Ok((vrs, values)) => i.set_values(F, vrs, values, |m, r, v: fmi2String, init| {
                // SAFETY: each value is NULL or a NUL-terminated string (section 2.1.7).
                match unsafe { text(v, "the string") } {
                    Ok(s) => m.set_string(r, s, init),
                    Err(reason) => Err(AccessError::InvalidValue {
                        name: format!("value reference {r}"),
                        vr: r,
                        value: "NULL".into(),
                        reason,
                    }),
                }
            }),
            Err(status) => status,
        }
    })
}

// ---------------------------------------------------------------------------------------------
// FMU state

/// The live saved state behind `state`, or `None` for a null or foreign pointer.
fn state_ref<'a>(state: fmi2FMUstate) -> Option<&'a mut TmfSavedState> {
    if state.is_null() {
        return None;
    }
    // SAFETY: a non-null fmi2FMUstate handed back by the importer is one this FMU returned from
    // fmi2GetFMUstate/fmi2DeSerializeFMUstate (a leaked `Box<TmfSavedState>`) and has not freed
    // (FMI 2.0 section 2.1.8); the magic number catches stale or foreign pointers.
    let saved = unsafe { &mut *(state as *mut TmfSavedState) };
    saved.is_valid().then_some(saved)
}

/// Stores `saved` at `*target`, reusing the state already there if any.
///
/// # Safety
/// `target` must be a valid, writable `fmi2FMUstate*`.
unsafe fn store_state(target: *mut fmi2FMUstate, saved: TmfSavedState) {
    // SAFETY: per the contract `target` is valid for reads and writes.
    let current = unsafe { *target };
    match state_ref(current) {
        Some(existing) => *existing = saved,
        // SAFETY: as above.
        None => unsafe { *target = Box::into_raw(Box::new(saved)) as fmi2FMUstate },
    }
}

#[no_mangle]
pub extern "C" fn fmi2GetFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
    const F: &str = "fmi2GetFMUstate";
    with_instance(c, F, |i| {
        if FMUstate.is_null() {
            return i.error(F, "FMUstate is NULL");
        }
        // SAFETY: FMUstate is a non-null fmi2FMUstate* provided by the importer.
        let reuse = state_ref(unsafe { *FMUstate });
        match i.save_state(reuse) {
            Ok(Some(fresh)) => {
                // SAFETY: as above; a previous state, if any, was overwritten in place instead.
                unsafe { *FMUstate = Box::into_raw(fresh) as fmi2FMUstate };
                Status::Ok
            }
            Ok(None) => Status::Ok,
            Err(status) => status,
        }
    })
}

#[no_mangle]
pub extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    const F: &str = "fmi2SetFMUstate";
    with_instance(c, F, |i| match state_ref(FMUstate) {
        Some(saved) => i.restore_state(saved),
        None => i.error(F, "FMUstate is NULL or not a state of this FMU"),
    })
}

#[no_mangle]
pub extern "C" fn fmi2FreeFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
    const F: &str = "fmi2FreeFMUstate";
    with_instance(c, F, |i| {
        if let Err(status) = i.check_phase(F, super::instance::mask::FMU_STATE) {
            return status;
        }
        if FMUstate.is_null() {
            return i.error(F, "FMUstate is NULL");
        }
        // SAFETY: FMUstate is a non-null fmi2FMUstate* provided by the importer.
        let pointer = unsafe { *FMUstate };
        if pointer.is_null() {
            return Status::Ok;
        }
        let Some(saved) = state_ref(pointer) else {
            return i.error(F, "*FMUstate is not a state of this FMU");
        };
        saved.invalidate();
        // SAFETY: `pointer` is a live Box<TmfSavedState> leaked by this FMU (checked above);
        // ownership comes back exactly once and the importer's handle is cleared.
        unsafe {
            drop(Box::from_raw(pointer as *mut TmfSavedState));
            *FMUstate = null_mut();
        }
        Status::Ok
    })
}

#[no_mangle]
pub extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    const F: &str = "fmi2SerializedFMUstateSize";
    with_instance(c, F, |i| {
        let Some(saved) = state_ref(FMUstate) else {
            return i.error(F, "FMUstate is NULL or not a state of this FMU");
        };
        if size.is_null() {
            return i.error(F, "size is NULL");
        }
        match i.serialize_state(F, saved) {
            Ok(bytes) => {
                // SAFETY: `size` is a non-null, writable size_t* from the importer.
                unsafe { *size = bytes.len() };
                Status::Ok
            }
            Err(status) => status,
        }
    })
}

#[no_mangle]
pub extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    const F: &str = "fmi2SerializeFMUstate";
    with_instance(c, F, |i| {
        let Some(saved) = state_ref(FMUstate) else {
            return i.error(F, "FMUstate is NULL or not a state of this FMU");
        };
        let bytes = match i.serialize_state(F, saved) {
            Ok(bytes) => bytes,
            Err(status) => return status,
        };
        if size < bytes.len() {
            let message = format!(
                "size = {size} is too small: the state needs {} bytes (fmi2SerializedFMUstateSize)",
                bytes.len()
            );
            return i.error(F, &message);
        }
        // SAFETY: the importer provides `size` writable bytes at serializedState.
        match unsafe { slice_mut(serializedState as *mut u8, size, "serializedState") } {
            Ok(buffer) => {
                buffer[..bytes.len()].copy_from_slice(&bytes);
                buffer[bytes.len()..].fill(0);
                Status::Ok
            }
            Err(message) => i.error(F, &message),
        }
    })
}

#[no_mangle]
pub extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    const F: &str = "fmi2DeSerializeFMUstate";
    with_instance(c, F, |i| {
        if FMUstate.is_null() {
            return i.error(F, "FMUstate is NULL");
        }
        // SAFETY: the importer provides `size` readable bytes at serializedState.
        let bytes = match unsafe { slice(serializedState as *const u8, size, "serializedState") } {
            Ok(bytes) => bytes,
            Err(message) => return i.error(F, &message),
        };
        // fmi2SerializeFMUstate pads a larger buffer with NULs.
        let end = bytes.iter().rposition(|&b| b != 0).map_or(0, |p| p + 1);
        match i.deserialize_state(&bytes[..end]) {
            Ok(saved) => {
                // SAFETY: FMUstate is a non-null, writable fmi2FMUstate* from the importer.
                unsafe { store_state(FMUstate, saved) };
                Status::Ok
            }
            Err(status) => status,
        }
    })
}

// ---------------------------------------------------------------------------------------------
// Derivatives (not provided: the capability flags say so)

#[no_mangle]
pub extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    _vUnknown_ref: *const fmi2ValueReference,
    _nUnknown: usize,
    _vKnown_ref: *const fmi2ValueReference,
    _nKnown: usize,
    _dvKnown: *const fmi2Real,
    _dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2GetDirectionalDerivative";
    with_instance(c, F, |i| {
        if let Err(status) = i.check_phase(F, super::instance::mask::DIRECTIONAL_DERIVATIVE) {
            return status;
        }
        i.error(F, "not supported (providesDirectionalDerivative=\"false\")")
    })
}

#[no_mangle]
pub extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2SetRealInputDerivatives";
    with_instance(c, F, |i| {
        if let Err(status) = i.check_phase(F, super::instance::mask::INPUT_DERIVATIVES) {
            return status;
        }
        i.error(F, "not supported (canInterpolateInputs=\"false\")")
    })
}

#[no_mangle]
pub extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2GetRealOutputDerivatives";
    with_instance(c, F, |i| {
        if let Err(status) = i.check_phase(F, super::instance::mask::OUTPUT_DERIVATIVES) {
            return status;
        }
        i.error(F, "not supported (maxOutputDerivativeOrder=\"0\")")
    })
}

// ---------------------------------------------------------------------------------------------
// Stepping and status

#[no_mangle]
pub extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    with_instance(c, "fmi2DoStep", |i| {
        i.do_step(currentCommunicationPoint, communicationStepSize)
    })
}

#[no_mangle]
pub extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    const F: &str = "fmi2CancelStep";
    with_instance(c, F, |i| {
        if let Err(status) = i.check_phase(F, super::instance::mask::CANCEL_STEP) {
            return status;
        }
        i.error(
            F,
            "doStep never runs asynchronously (canRunAsynchronuously=\"false\")",
        )
    })
}

/// Writes `value` through `out` after the phase check, or reports a NULL `out`.
fn write_status<T>(
    i: &mut TmfInstance,
    function: &str,
    out: *mut T,
    value: impl FnOnce(&mut TmfInstance) -> Result<T, Status>,
) -> Status {
    if let Err(status) = i.check_phase(function, super::instance::mask::GET_STATUS) {
        return status;
    }
    if out.is_null() {
        return i.error(function, "value is NULL");
    }
    match value(i) {
        Ok(v) => {
            // SAFETY: `out` is a non-null, writable pointer provided by the importer.
            unsafe { *out = v };
            Status::Ok
        }
        Err(status) => status,
    }
}

/// fmi2Discard with a message: this status kind is not available (FMI 2.0 section 4.2.3).
fn not_available(i: &mut TmfInstance, function: &str, kind: fmi2StatusKind) -> Status {
    i.discard(
        function,
        &format!("status kind {kind} is not available for this FMU"),
    )
}

#[no_mangle]
pub extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    const F: &str = "fmi2GetStatus";
    with_instance(c, F, |i| {
        // No asynchronous doStep: fmi2DoStepStatus and fmi2PendingStatus never apply.
        write_status(i, F, value, |i| Err(not_available(i, F, s)))
    })
}

#[no_mangle]
pub extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2GetRealStatus";
    with_instance(c, F, |i| {
        write_status(i, F, value, |i| match s {
            FMI2_LAST_SUCCESSFUL_TIME => i.last_successful_time(F),
            _ => Err(not_available(i, F, s)),
        })
    })
}

#[no_mangle]
pub extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    const F: &str = "fmi2GetIntegerStatus";
    with_instance(c, F, |i| {
        write_status(i, F, value, |i| Err(not_available(i, F, s)))
    })
}

#[no_mangle]
pub extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    const F: &str = "fmi2GetBooleanStatus";
    with_instance(c, F, |i| {
        write_status(i, F, value, |i| match s {
            // The TMF never asks the master to end the simulation.
            FMI2_TERMINATED => Ok(0),
            _ => Err(not_available(i, F, s)),
        })
    })
}

#[no_mangle]
pub extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    const F: &str = "fmi2GetStringStatus";
    with_instance(c, F, |i| {
        write_status(i, F, value, |i| Err(not_available(i, F, s)))
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Layout;
    use crate::fmi::instance::Phase;

    fn leaked_instance() -> fmi2Component {
        let model = TmfModel::new(&Layout::builtin("line2").unwrap()).unwrap();
        let logger = Logger::new(LogSink::Memory(Vec::new()), "test", false);
        Box::into_raw(Box::new(Instance::new(model, logger))) as fmi2Component
    }

    #[test]
    fn a_panic_inside_an_entry_point_becomes_fmi2_error() {
        let c = leaked_instance();
        let status = with_instance(c, "fmi2Test", |_| panic!("boom"));
        assert_eq!(status, FMI2_ERROR);
        let instance = instance_ref(c).unwrap();
        assert_eq!(instance.phase(), Phase::ERROR);
        let (_, category, message) = &instance.logger().records()[0];
        assert_eq!(*category, "logStatusError");
        assert_eq!(message, "fmi2Test: internal error: panic: boom");
        assert_eq!(fmi2Reset(c), Status::Ok.code(), "reset still works");
        fmi2FreeInstance(c);
    }

    #[test]
    fn null_components_and_arrays_are_rejected() {
        assert_eq!(fmi2DoStep(null_mut(), 0.0, 1.0, 1), FMI2_ERROR);
        assert_eq!(
            fmi2GetReal(null_mut(), std::ptr::null(), 0, null_mut()),
            FMI2_ERROR
        );
        fmi2FreeInstance(null_mut());
        let c = leaked_instance();
        assert_eq!(fmi2EnterInitializationMode(c), 0);
        let vr = [0u32];
        assert_eq!(fmi2GetReal(c, vr.as_ptr(), 1, null_mut()), FMI2_ERROR);
        assert_eq!(
            fmi2GetReal(c, std::ptr::null(), 1, [0.0].as_mut_ptr()),
            FMI2_ERROR
        );
        let mut value = [0.0];
        assert_eq!(fmi2GetReal(c, vr.as_ptr(), 1, value.as_mut_ptr()), 0);
        assert_eq!(value[0], 10.0, "u_max defaults to 10 N");
        assert_eq!(
            fmi2GetReal(c, std::ptr::null(), 0, null_mut()),
            0,
            "nvr = 0 needs no arrays"
        );
        let messages: Vec<String> = instance_ref(c)
            .unwrap()
            .logger()
            .records()
            .iter()
            .map(|r| r.2.clone())
            .collect();
        assert_eq!(
            messages,
            ["fmi2GetReal: value[] is NULL", "fmi2GetReal: vr[] is NULL"]
        );
        assert_eq!(
            fmi2Instantiate(
                null_mut(),
                1,
                null_mut(),
                null_mut(),
                std::ptr::null(),
                0,
                0
            ),
            null_mut()
        );
        fmi2FreeInstance(c);
    }

    #[test]
    fn fmu_states_survive_a_round_trip_through_the_abi() {
        let c = leaked_instance();
        assert_eq!(fmi2EnterInitializationMode(c), 0);
        assert_eq!(fmi2ExitInitializationMode(c), 0);
        let fx = [instance_ref(c)
            .unwrap()
            .model()
            .table()
            .by_name("Fx")
            .unwrap()
            .value_reference];
        assert_eq!(fmi2SetReal(c, fx.as_ptr(), 1, [f64::NAN].as_ptr()), 0);
        let mut state: fmi2FMUstate = null_mut();
        assert_eq!(fmi2GetFMUstate(c, &mut state), 0);
        assert!(!state.is_null());
        let mut size = 0usize;
        assert_eq!(fmi2SerializedFMUstateSize(c, state, &mut size), 0);
        let mut bytes = vec![0 as fmi2Byte; size + 8];
        assert_eq!(
            fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr(), size - 1),
            FMI2_ERROR
        );
        assert_eq!(
            fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr(), bytes.len()),
            0
        );
        assert_eq!(fmi2SetReal(c, fx.as_ptr(), 1, [1.0].as_ptr()), 0);
        let mut copy: fmi2FMUstate = null_mut();
        assert_eq!(
            fmi2DeSerializeFMUstate(c, bytes.as_ptr(), bytes.len(), &mut copy),
            0
        );
        assert_eq!(fmi2SetFMUstate(c, copy), 0);
        let mut value = [0.0];
        assert_eq!(fmi2GetReal(c, fx.as_ptr(), 1, value.as_mut_ptr()), 0);
        assert!(value[0].is_nan(), "a NaN input survives serialization");
        assert_eq!(fmi2FreeFMUstate(c, &mut copy), 0);
        assert!(copy.is_null());
        assert_eq!(fmi2FreeFMUstate(c, &mut state), 0);
        assert_eq!(fmi2SetFMUstate(c, null_mut()), FMI2_ERROR);
        fmi2FreeInstance(c);
    }
}
