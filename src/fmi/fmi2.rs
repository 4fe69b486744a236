//! The FMI 2.0 C ABI: exactly the 34 functions of FMI 2.0 for co-simulation (the common
//! functions of section 2.1 and those of section 4.2), exported unmangled from the cdylib. Each
//! is a thin translation onto the shared [`super::instance::Instance`]; the pointer checks and
//! the panic barrier are in [`super::ffi`] (see its safety contract).
//!
//! The type names mirror `fmi2TypesPlatform.h` / `fmi2FunctionTypes.h` so that the cbindgen
//! header (build.rs) declares the functions with the official typedef names and a C compiler can
//! check them against the official `fmi2Functions.h`.

#![allow(non_camel_case_types, non_snake_case, clippy::not_unsafe_ptr_arg_deref)]

use super::ffi::{
    deserialize_from, free_instance, free_state, get_call, get_state, instantiate_guarded,
    serialize_into, set_call, slice, text, with_instance, write_out, TmfInstance,
};
use super::instance::{mask, Instance, LogSink, Logger, Status};
use super::model::TmfModel;
use super::resource::resource_directory;
use super::variables::Access;
use super::{FmiVersion, MODEL_IDENTIFIER, TYPES_PLATFORM};
use std::ffi::{c_char, c_int, c_uint, c_void};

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

/// `fmi2CallbackFunctions` of `fmi2FunctionTypes.h`.
#[repr(C)]
pub struct fmi2CallbackFunctions {
    pub logger: Option<super::instance::LoggerFunction>,
    pub allocateMemory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    pub freeMemory: Option<unsafe extern "C" fn(*mut c_void)>,
    pub stepFinished: Option<unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2Status)>,
    pub componentEnvironment: fmi2ComponentEnvironment,
}

// ---------------------------------------------------------------------------------------------
// Inquire platform and version, logging

#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    TYPES_PLATFORM.as_ptr()
}

#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    FmiVersion::Fmi2.version_string().as_ptr()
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
        instance.set_debug_logging(F, loggingOn != 0, &names)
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
    instantiate_guarded(|| {
        instantiate(
            instanceName,
            fmuType,
            fmuGUID,
            fmuResourceLocation,
            functions,
            loggingOn != 0,
        )
    })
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
        Ok(model) => Some(Box::new(Instance::new(model, logger, FmiVersion::Fmi2))),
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
    TmfModel::from_resources(&directory, guid, FmiVersion::Fmi2).map_err(|e| e.to_string())
}

/// Frees the instance and every FMU state it handed out that the importer did not free.
#[no_mangle]
pub extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    free_instance(c);
}

// ---------------------------------------------------------------------------------------------
// Initialization, termination, reset

#[no_mangle]
pub extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    _toleranceDefined: fmi2Boolean,
    _tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2SetupExperiment";
    let stop_time = (stopTimeDefined != 0).then_some(stopTime);
    with_instance(c, F, |i| i.setup_experiment(F, startTime, stop_time))
}

#[no_mangle]
pub extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    const F: &str = "fmi2EnterInitializationMode";
    with_instance(c, F, |i| i.enter_initialization_mode(F, None))
}

#[no_mangle]
pub extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    const F: &str = "fmi2ExitInitializationMode";
    with_instance(c, F, |i| i.exit_initialization_mode(F))
}

#[no_mangle]
pub extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    const F: &str = "fmi2Terminate";
    with_instance(c, F, |i| i.terminate(F))
}

#[no_mangle]
pub extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    const F: &str = "fmi2Reset";
    with_instance(c, F, |i| i.reset(F))
}

// ---------------------------------------------------------------------------------------------
// Getting and setting variable values

#[no_mangle]
pub extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    get_call(
        c,
        "fmi2GetReal",
        vr,
        nvr,
        value,
        nvr,
        Access::Float64,
        |v| v,
    )
}

#[no_mangle]
pub extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    get_call(
        c,
        "fmi2GetInteger",
        vr,
        nvr,
        value,
        nvr,
        Access::Int32,
        |v| v as fmi2Integer,
    )
}

#[no_mangle]
pub extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    get_call(
        c,
        "fmi2GetBoolean",
        vr,
        nvr,
        value,
        nvr,
        Access::Boolean,
        |v| fmi2Boolean::from(v != 0.0),
    )
}

/// The FMU has no String variables: every non-empty call reports why.
#[no_mangle]
pub extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    get_call(
        c,
        "fmi2GetString",
        vr,
        nvr,
        value,
        nvr,
        Access::String,
        |_| std::ptr::null(),
    )
}

#[no_mangle]
pub extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    set_call(
        c,
        "fmi2SetReal",
        vr,
        nvr,
        value,
        nvr,
        Access::Float64,
        |v| v,
    )
}

#[no_mangle]
pub extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    set_call(
        c,
        "fmi2SetInteger",
        vr,
        nvr,
        value,
        nvr,
        Access::Int32,
        f64::from,
    )
}

#[no_mangle]
pub extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    set_call(
        c,
        "fmi2SetBoolean",
        vr,
        nvr,
        value,
        nvr,
        Access::Boolean,
        |v| f64::from(u8::from(v != 0)),
    )
}

/// The FMU has no String variables: every non-empty call reports why (the strings themselves
/// are never read).
#[no_mangle]
pub extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    set_call(
        c,
        "fmi2SetString",
        vr,
        nvr,
        value,
        nvr,
        Access::String,
        |_| 0.0,
    )
}

// ---------------------------------------------------------------------------------------------
// FMU state

#[no_mangle]
pub extern "C" fn fmi2GetFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
    const F: &str = "fmi2GetFMUstate";
    // SAFETY: FMUstate is NULL or a readable and writable fmi2FMUstate* from the importer.
    with_instance(c, F, |i| unsafe { get_state(i, F, FMUstate) })
}

#[no_mangle]
pub extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    const F: &str = "fmi2SetFMUstate";
    with_instance(c, F, |i| i.restore_state(F, FMUstate as usize))
}

#[no_mangle]
pub extern "C" fn fmi2FreeFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
    const F: &str = "fmi2FreeFMUstate";
    // SAFETY: FMUstate is NULL or a readable and writable fmi2FMUstate* from the importer.
    with_instance(c, F, |i| unsafe {
        free_state(i, F, mask::fmi2::FMU_STATE, FMUstate)
    })
}

#[no_mangle]
pub extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    const F: &str = "fmi2SerializedFMUstateSize";
    with_instance(c, F, |i| match i.serialize_state(F, FMUstate as usize) {
        // SAFETY: `size` is NULL or a writable size_t* from the importer.
        Ok(bytes) => unsafe { write_out(i, F, size, "size", bytes.len()) },
        Err(status) => status,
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
        // SAFETY: the importer provides `size` writable bytes at serializedState.
        unsafe { serialize_into(i, F, FMUstate as usize, serializedState as *mut u8, size) }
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
        // SAFETY: the importer provides `size` readable bytes and a valid fmi2FMUstate*.
        unsafe { deserialize_from(i, F, serializedState as *const u8, size, FMUstate) }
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
        i.unsupported(
            F,
            mask::fmi2::DIRECTIONAL_DERIVATIVE,
            "providesDirectionalDerivative=\"false\"",
        )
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
        i.unsupported(
            F,
            mask::fmi2::INPUT_DERIVATIVES,
            "canInterpolateInputs=\"false\"",
        )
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
        i.unsupported(
            F,
            mask::fmi2::OUTPUT_DERIVATIVES,
            "maxOutputDerivativeOrder=\"0\"",
        )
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
    const F: &str = "fmi2DoStep";
    with_instance(c, F, |i| {
        i.do_step(F, currentCommunicationPoint, communicationStepSize)
            .0
    })
}

#[no_mangle]
pub extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    const F: &str = "fmi2CancelStep";
    with_instance(c, F, |i| {
        if let Err(status) = i.check_phase(F, mask::fmi2::CANCEL_STEP) {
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
    if let Err(status) = i.check_phase(function, mask::fmi2::GET_STATUS) {
        return status;
    }
    if out.is_null() {
        return i.error(function, "value is NULL");
    }
    match value(i) {
        // SAFETY: `out` is a non-null, writable pointer provided by the importer.
        Ok(v) => unsafe { write_out(i, function, out, "value", v) },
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
    use crate::fmi::ffi::{instance_ref, into_handle};
    use crate::fmi::instance::Phase;
    use std::ptr::null_mut;

    const FMI2_ERROR: fmi2Status = 3;

    fn leaked_instance() -> fmi2Component {
        let model = TmfModel::new(&Layout::builtin("line2").unwrap()).unwrap();
        let logger = Logger::new(LogSink::Memory(Vec::new()), "test", false);
        into_handle(Box::new(Instance::new(model, logger, FmiVersion::Fmi2)))
    }

    fn messages(c: fmi2Component) -> Vec<String> {
        instance_ref(c)
            .unwrap()
            .logger()
            .records()
            .iter()
            .map(|r| r.2.clone())
            .collect()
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
    fn freed_and_garbage_components_are_errors_without_touching_memory() {
        // Found by an outside audit: a handle that is not a live instance was dereferenced to
        // read its magic number; an unmapped address (here 0x10) crashed the host.
        let garbage = 0x10 as fmi2Component;
        assert_eq!(fmi2DoStep(garbage, 0.0, 1.0, 1), FMI2_ERROR);
        assert_eq!(fmi2Terminate(garbage), FMI2_ERROR);
        fmi2FreeInstance(garbage);
        // A freed instance: every later call, and a second free, leave its memory alone.
        let c = leaked_instance();
        assert_eq!(fmi2EnterInitializationMode(c), 0);
        fmi2FreeInstance(c);
        assert!(instance_ref(c).is_none());
        assert_eq!(fmi2ExitInitializationMode(c), FMI2_ERROR);
        assert_eq!(fmi2Reset(c), FMI2_ERROR);
        fmi2FreeInstance(c);
        // Other instances are unaffected.
        let d = leaked_instance();
        assert_eq!(fmi2EnterInitializationMode(d), 0);
        assert_eq!(fmi2ExitInitializationMode(d), 0);
        fmi2FreeInstance(d);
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
        assert_eq!(
            messages(c),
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
        let mut dangling = 0x1234usize as fmi2FMUstate;
        assert_eq!(fmi2SetFMUstate(c, dangling), FMI2_ERROR, "a foreign handle");
        assert_eq!(fmi2FreeFMUstate(c, &mut dangling), FMI2_ERROR);
        assert!(messages(c)
            .last()
            .unwrap()
            .contains("not a live state of this instance"));
        fmi2FreeInstance(c);
    }
}
