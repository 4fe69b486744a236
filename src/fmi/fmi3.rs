//! The FMI 3.0 C ABI: every function of `fmi3Functions.h` (the common, co-simulation, model
//! exchange and scheduled execution functions), exported unmangled from the same cdylib as the
//! FMI 2 ABI. Each is a thin translation onto the shared
//! [`super::instance::Instance`]; the pointer checks and the panic barrier are in
//! [`super::ffi`] (see its safety contract). Model exchange and scheduled execution are not
//! offered: their Instantiate functions log why and return NULL, and their other functions
//! (exported because importers such as fmpy load all 75 functions of `fmi3Functions.h`) are
//! errors.
//!
//! Values: Float64, Int32, Boolean, Int64 (enumerations) and UInt64 (`n_thrusters`); the other
//! types have no variables, so their Get/Set functions report the variable's real type.
//! Arrays are read and written element by element in the order of the value references
//! (`nValues` must match). Booleans are read from C as bytes (any non-zero byte is true).
//!
//! The type names mirror `fmi3PlatformTypes.h` / `fmi3FunctionTypes.h` so that the cbindgen
//! header (build.rs) declares the functions with the official typedef names and a C compiler can
//! check them against the official `fmi3Functions.h`.

#![allow(non_camel_case_types, non_snake_case, clippy::not_unsafe_ptr_arg_deref)]

use super::ffi::{
    deserialize_from, free_instance, free_state, get_call, get_state, instantiate_guarded,
    serialize_into, set_call, slice, text, with_instance, write_out, TmfInstance,
};
use super::instance::{mask, Instance, LogSink, Logger, Phase, Status};
use super::model::TmfModel;
use super::resource::resource_path_directory;
use super::variables::Access;
use super::{FmiVersion, MODEL_IDENTIFIER};
use std::ffi::{c_char, c_int, c_void};
use std::ptr::null_mut;

pub type fmi3Instance = *mut c_void;
pub type fmi3InstanceEnvironment = *mut c_void;
pub type fmi3FMUState = *mut c_void;
pub type fmi3ValueReference = u32;
pub type fmi3Float32 = f32;
pub type fmi3Float64 = f64;
pub type fmi3Int8 = i8;
pub type fmi3UInt8 = u8;
pub type fmi3Int16 = i16;
pub type fmi3UInt16 = u16;
pub type fmi3Int32 = i32;
pub type fmi3UInt32 = u32;
pub type fmi3Int64 = i64;
pub type fmi3UInt64 = u64;
/// C `bool`. Arrays of it are read as bytes, see the module documentation.
pub type fmi3Boolean = bool;
pub type fmi3Char = c_char;
pub type fmi3String = *const fmi3Char;
pub type fmi3Byte = u8;
pub type fmi3Binary = *const fmi3Byte;
pub type fmi3Clock = bool;
/// The C enums, received and returned as plain ints (an out-of-range value from C must not
/// become an invalid Rust enum).
pub type fmi3Status = c_int;
pub type fmi3DependencyKind = c_int;
pub type fmi3IntervalQualifier = c_int;

pub type fmi3LogMessageCallback =
    Option<unsafe extern "C" fn(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String)>;
pub type fmi3IntermediateUpdateCallback = Option<
    unsafe extern "C" fn(
        fmi3InstanceEnvironment,
        fmi3Float64,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Float64,
    ),
>;
pub type fmi3ClockUpdateCallback = Option<unsafe extern "C" fn(fmi3InstanceEnvironment)>;
pub type fmi3LockPreemptionCallback = Option<unsafe extern "C" fn()>;
pub type fmi3UnlockPreemptionCallback = Option<unsafe extern "C" fn()>;

// ---------------------------------------------------------------------------------------------
// Inquire version numbers and set debug logging

#[no_mangle]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    FmiVersion::Fmi3.version_string().as_ptr()
}

#[no_mangle]
pub extern "C" fn fmi3SetDebugLogging(
    instance: fmi3Instance,
    loggingOn: fmi3Boolean,
    nCategories: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    const F: &str = "fmi3SetDebugLogging";
    with_instance(instance, F, |i| {
        // SAFETY: `categories` holds `nCategories` C strings (FMI 3.0 section 2.3.1).
        let pointers = match unsafe { slice(categories, nCategories, "categories[]") } {
            Ok(p) => p,
            Err(message) => return i.error(F, &message),
        };
        let mut names = Vec::with_capacity(pointers.len());
        for &pointer in pointers {
            // SAFETY: each entry is a NUL-terminated category name per the same contract.
            match unsafe { text(pointer, "a category name") } {
                Ok(name) => names.push(name),
                Err(message) => return i.error(F, &message),
            }
        }
        i.set_debug_logging(F, loggingOn, &names)
    })
}

// ---------------------------------------------------------------------------------------------
// Creation and destruction of FMU instances

/// A logger for the importer's callback (none: messages are dropped).
fn logger_of(
    log_message: fmi3LogMessageCallback,
    environment: fmi3InstanceEnvironment,
    name: &str,
    logging_on: bool,
) -> Logger {
    let sink = match log_message {
        Some(function) => LogSink::Fmi3Callback {
            function,
            environment,
        },
        None => LogSink::Discard,
    };
    Logger::new(sink, name, logging_on)
}

/// Logs why an interface type the FMU does not offer cannot be instantiated.
fn refuse_interface(
    function: &str,
    log_message: fmi3LogMessageCallback,
    environment: fmi3InstanceEnvironment,
) -> fmi3Instance {
    let mut logger = logger_of(log_message, environment, "?", false);
    logger.log(
        Status::Error,
        &format!("{function}: the FMU '{MODEL_IDENTIFIER}' supports only co-simulation (fmi3InstantiateCoSimulation)"),
    );
    null_mut()
}

#[no_mangle]
pub extern "C" fn fmi3InstantiateModelExchange(
    _instanceName: fmi3String,
    _instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    _loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
) -> fmi3Instance {
    refuse_interface(
        "fmi3InstantiateModelExchange",
        logMessage,
        instanceEnvironment,
    )
}

#[no_mangle]
pub extern "C" fn fmi3InstantiateScheduledExecution(
    _instanceName: fmi3String,
    _instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    _loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    _clockUpdate: fmi3ClockUpdateCallback,
    _lockPreemption: fmi3LockPreemptionCallback,
    _unlockPreemption: fmi3UnlockPreemptionCallback,
) -> fmi3Instance {
    refuse_interface(
        "fmi3InstantiateScheduledExecution",
        logMessage,
        instanceEnvironment,
    )
}

#[no_mangle]
pub extern "C" fn fmi3InstantiateCoSimulation(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    resourcePath: fmi3String,
    _visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    eventModeUsed: fmi3Boolean,
    earlyReturnAllowed: fmi3Boolean,
    _requiredIntermediateVariables: *const fmi3ValueReference,
    nRequiredIntermediateVariables: usize,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    _intermediateUpdate: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    const F: &str = "fmi3InstantiateCoSimulation";
    instantiate_guarded(|| {
        // SAFETY: instanceName is NULL or a NUL-terminated string (FMI 3.0 section 2.3.1).
        let name = unsafe { text(instanceName, "instanceName") };
        let mut logger = logger_of(
            logMessage,
            instanceEnvironment,
            name.as_ref().map_or("?", |n| n),
            loggingOn,
        );
        match name.and_then(|_| create_model(instantiationToken, resourcePath)) {
            Ok(model) => {
                if nRequiredIntermediateVariables > 0 {
                    logger.log(
                        Status::Warning,
                        &format!("{F}: {nRequiredIntermediateVariables} required intermediate variable(s) ignored: the FMU provides no intermediate update (providesIntermediateUpdate=\"false\")"),
                    );
                }
                let instance = Instance::new(model, logger, FmiVersion::Fmi3)
                    .with_fmi3_options(eventModeUsed, earlyReturnAllowed);
                Some(Box::new(instance))
            }
            Err(message) => {
                logger.log(Status::Error, &format!("{F}: {message}"));
                None
            }
        }
    })
}

/// The model for the arguments of fmi3InstantiateCoSimulation, or the reason why there is none.
fn create_model(token: fmi3String, resource_path: fmi3String) -> Result<TmfModel, String> {
    // SAFETY: both are NULL or NUL-terminated strings (FMI 3.0 section 2.3.1).
    let (token, path) = unsafe {
        (
            text(token, "instantiationToken")?,
            text(resource_path, "resourcePath")?,
        )
    };
    let directory = resource_path_directory(path)?;
    TmfModel::from_resources(&directory, token, FmiVersion::Fmi3).map_err(|e| e.to_string())
}

/// Frees the instance and every FMU state it handed out that the importer did not free.
#[no_mangle]
pub extern "C" fn fmi3FreeInstance(instance: fmi3Instance) {
    free_instance(instance);
}

// ---------------------------------------------------------------------------------------------
// Enter and exit initialization mode, enter event mode, terminate and reset

#[no_mangle]
pub extern "C" fn fmi3EnterInitializationMode(
    instance: fmi3Instance,
    _toleranceDefined: fmi3Boolean,
    _tolerance: fmi3Float64,
    startTime: fmi3Float64,
    stopTimeDefined: fmi3Boolean,
    stopTime: fmi3Float64,
) -> fmi3Status {
    const F: &str = "fmi3EnterInitializationMode";
    let stop_time = stopTimeDefined.then_some(stopTime);
    with_instance(instance, F, |i| {
        i.enter_initialization_mode(F, Some((startTime, stop_time)))
    })
}

#[no_mangle]
pub extern "C" fn fmi3ExitInitializationMode(instance: fmi3Instance) -> fmi3Status {
    const F: &str = "fmi3ExitInitializationMode";
    with_instance(instance, F, |i| i.exit_initialization_mode(F))
}

#[no_mangle]
pub extern "C" fn fmi3EnterEventMode(instance: fmi3Instance) -> fmi3Status {
    const F: &str = "fmi3EnterEventMode";
    with_instance(instance, F, |i| i.enter_event_mode(F))
}

#[no_mangle]
pub extern "C" fn fmi3Terminate(instance: fmi3Instance) -> fmi3Status {
    const F: &str = "fmi3Terminate";
    with_instance(instance, F, |i| i.terminate(F))
}

#[no_mangle]
pub extern "C" fn fmi3Reset(instance: fmi3Instance) -> fmi3Status {
    const F: &str = "fmi3Reset";
    with_instance(instance, F, |i| i.reset(F))
}

// ---------------------------------------------------------------------------------------------
// Getting and setting variable values

/// A Get or Set function of a type the FMU has no variable of.
fn no_variables_of_type(
    instance: fmi3Instance,
    function: &'static str,
    setting: bool,
    vr: *const fmi3ValueReference,
    nvr: usize,
) -> fmi3Status {
    with_instance(instance, function, |i| {
        // SAFETY: FMI 3.0 section 2.3.3: vr holds nvr elements.
        match unsafe { slice(vr, nvr, "vr[]") } {
            Ok(vrs) => i.reject_type(function, setting, vrs, Access::Other),
            Err(message) => i.error(function, &message),
        }
    })
}

#[no_mangle]
pub extern "C" fn fmi3GetFloat64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Float64,
    nValues: usize,
) -> fmi3Status {
    get_call(
        instance,
        "fmi3GetFloat64",
        valueReferences,
        nValueReferences,
        values,
        nValues,
        Access::Float64,
        |v| v,
    )
}

#[no_mangle]
pub extern "C" fn fmi3GetInt32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Int32,
    nValues: usize,
) -> fmi3Status {
    get_call(
        instance,
        "fmi3GetInt32",
        valueReferences,
        nValueReferences,
        values,
        nValues,
        Access::Int32,
        |v| v as fmi3Int32,
    )
}

#[no_mangle]
pub extern "C" fn fmi3GetInt64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Int64,
    nValues: usize,
) -> fmi3Status {
    get_call(
        instance,
        "fmi3GetInt64",
        valueReferences,
        nValueReferences,
        values,
        nValues,
        Access::Int64,
        |v| v as fmi3Int64,
    )
}

#[no_mangle]
pub extern "C" fn fmi3GetUInt64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3UInt64,
    nValues: usize,
) -> fmi3Status {
    get_call(
        instance,
        "fmi3GetUInt64",
        valueReferences,
        nValueReferences,
        values,
        nValues,
        Access::UInt64,
        |v| v as fmi3UInt64,
    )
}

#[no_mangle]
pub extern "C" fn fmi3GetBoolean(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3Boolean,
    nValues: usize,
) -> fmi3Status {
    get_call(
        instance,
        "fmi3GetBoolean",
        valueReferences,
        nValueReferences,
        values as *mut u8,
        nValues,
        Access::Boolean,
        |v| u8::from(v != 0.0),
    )
}

#[no_mangle]
pub extern "C" fn fmi3GetString(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *mut fmi3String,
    nValues: usize,
) -> fmi3Status {
    get_call(
        instance,
        "fmi3GetString",
        valueReferences,
        nValueReferences,
        values,
        nValues,
        Access::String,
        |_| std::ptr::null(),
    )
}

#[no_mangle]
pub extern "C" fn fmi3SetFloat64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Float64,
    nValues: usize,
) -> fmi3Status {
    set_call(
        instance,
        "fmi3SetFloat64",
        valueReferences,
        nValueReferences,
        values,
        nValues,
        Access::Float64,
        |v| v,
    )
}

#[no_mangle]
pub extern "C" fn fmi3SetInt32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Int32,
    nValues: usize,
) -> fmi3Status {
    set_call(
        instance,
        "fmi3SetInt32",
        valueReferences,
        nValueReferences,
        values,
        nValues,
        Access::Int32,
        f64::from,
    )
}

#[no_mangle]
pub extern "C" fn fmi3SetInt64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Int64,
    nValues: usize,
) -> fmi3Status {
    set_call(
        instance,
        "fmi3SetInt64",
        valueReferences,
        nValueReferences,
        values,
        nValues,
        Access::Int64,
        |v| v as f64,
    )
}

#[no_mangle]
pub extern "C" fn fmi3SetUInt64(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3UInt64,
    nValues: usize,
) -> fmi3Status {
    set_call(
        instance,
        "fmi3SetUInt64",
        valueReferences,
        nValueReferences,
        values,
        nValues,
        Access::UInt64,
        |v| v as f64,
    )
}

#[no_mangle]
pub extern "C" fn fmi3SetBoolean(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    values: *const fmi3Boolean,
    nValues: usize,
) -> fmi3Status {
    set_call(
        instance,
        "fmi3SetBoolean",
        valueReferences,
        nValueReferences,
        values as *const u8,
        nValues,
        Access::Boolean,
        |v| f64::from(u8::from(v != 0)),
    )
}

#[no_mangle]
pub extern "C" fn fmi3SetString(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _values: *const fmi3String,
    _nValues: usize,
) -> fmi3Status {
    no_variables_of_type(
        instance,
        "fmi3SetString",
        true,
        valueReferences,
        nValueReferences,
    )
}

// The types the FMU has no variable of.

#[no_mangle]
pub extern "C" fn fmi3GetFloat32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _values: *mut fmi3Float32,
    _nValues: usize,
) -> fmi3Status {
    no_variables_of_type(
        instance,
        "fmi3GetFloat32",
        false,
        valueReferences,
        nValueReferences,
    )
}

#[no_mangle]
pub extern "C" fn fmi3SetFloat32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _values: *const fmi3Float32,
    _nValues: usize,
) -> fmi3Status {
    no_variables_of_type(
        instance,
        "fmi3SetFloat32",
        true,
        valueReferences,
        nValueReferences,
    )
}

#[no_mangle]
pub extern "C" fn fmi3GetInt8(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _values: *mut fmi3Int8,
    _nValues: usize,
) -> fmi3Status {
    no_variables_of_type(
        instance,
        "fmi3GetInt8",
        false,
        valueReferences,
        nValueReferences,
    )
}

#[no_mangle]
pub extern "C" fn fmi3SetInt8(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _values: *const fmi3Int8,
    _nValues: usize,
) -> fmi3Status {
    no_variables_of_type(
        instance,
        "fmi3SetInt8",
        true,
        valueReferences,
        nValueReferences,
    )
}

#[no_mangle]
pub extern "C" fn fmi3GetUInt8(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _values: *mut fmi3UInt8,
    _nValues: usize,
) -> fmi3Status {
    no_variables_of_type(
        instance,
        "fmi3GetUInt8",
        false,
        valueReferences,
        nValueReferences,
    )
}

#[no_mangle]
pub extern "C" fn fmi3SetUInt8(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _values: *const fmi3UInt8,
    _nValues: usize,
) -> fmi3Status {
    no_variables_of_type(
        instance,
        "fmi3SetUInt8",
        true,
        valueReferences,
        nValueReferences,
    )
}

#[no_mangle]
pub extern "C" fn fmi3GetInt16(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _values: *mut fmi3Int16,
    _nValues: usize,
) -> fmi3Status {
    no_variables_of_type(
        instance,
        "fmi3GetInt16",
        false,
        valueReferences,
        nValueReferences,
    )
}

#[no_mangle]
pub extern "C" fn fmi3SetInt16(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _values: *const fmi3Int16,
    _nValues: usize,
) -> fmi3Status {
    no_variables_of_type(
        instance,
        "fmi3SetInt16",
        true,
        valueReferences,
        nValueReferences,
    )
}

#[no_mangle]
pub extern "C" fn fmi3GetUInt16(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _values: *mut fmi3UInt16,
    _nValues: usize,
) -> fmi3Status {
    no_variables_of_type(
        instance,
        "fmi3GetUInt16",
        false,
        valueReferences,
        nValueReferences,
    )
}

#[no_mangle]
pub extern "C" fn fmi3SetUInt16(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _values: *const fmi3UInt16,
    _nValues: usize,
) -> fmi3Status {
    no_variables_of_type(
        instance,
        "fmi3SetUInt16",
        true,
        valueReferences,
        nValueReferences,
    )
}

#[no_mangle]
pub extern "C" fn fmi3GetUInt32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _values: *mut fmi3UInt32,
    _nValues: usize,
) -> fmi3Status {
    no_variables_of_type(
        instance,
        "fmi3GetUInt32",
        false,
        valueReferences,
        nValueReferences,
    )
}

#[no_mangle]
pub extern "C" fn fmi3SetUInt32(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _values: *const fmi3UInt32,
    _nValues: usize,
) -> fmi3Status {
    no_variables_of_type(
        instance,
        "fmi3SetUInt32",
        true,
        valueReferences,
        nValueReferences,
    )
}

#[no_mangle]
pub extern "C" fn fmi3GetBinary(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _valueSizes: *mut usize,
    _values: *mut fmi3Binary,
    _nValues: usize,
) -> fmi3Status {
    no_variables_of_type(
        instance,
        "fmi3GetBinary",
        false,
        valueReferences,
        nValueReferences,
    )
}

#[no_mangle]
pub extern "C" fn fmi3SetBinary(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _valueSizes: *const usize,
    _values: *const fmi3Binary,
    _nValues: usize,
) -> fmi3Status {
    no_variables_of_type(
        instance,
        "fmi3SetBinary",
        true,
        valueReferences,
        nValueReferences,
    )
}

#[no_mangle]
pub extern "C" fn fmi3GetClock(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _values: *mut fmi3Clock,
) -> fmi3Status {
    no_variables_of_type(
        instance,
        "fmi3GetClock",
        false,
        valueReferences,
        nValueReferences,
    )
}

#[no_mangle]
pub extern "C" fn fmi3SetClock(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    _values: *const fmi3Clock,
) -> fmi3Status {
    no_variables_of_type(
        instance,
        "fmi3SetClock",
        true,
        valueReferences,
        nValueReferences,
    )
}

// ---------------------------------------------------------------------------------------------
// Getting variable dependency information: no output depends on an input at the same instant
// (the ModelStructure lists empty dependencies), so every known variable has none.

/// Checks that `vr` names a variable; Ok then (it has no dependencies).
fn known_variable(i: &mut TmfInstance, function: &str, vr: fmi3ValueReference) -> Status {
    if let Err(status) = i.check_phase(function, mask::fmi3::DEPENDENCIES) {
        return status;
    }
    if i.model().table().get(vr).is_none() {
        return i.error(function, &format!("unknown value reference {vr}"));
    }
    Status::Ok
}

#[no_mangle]
pub extern "C" fn fmi3GetNumberOfVariableDependencies(
    instance: fmi3Instance,
    valueReference: fmi3ValueReference,
    nDependencies: *mut usize,
) -> fmi3Status {
    const F: &str = "fmi3GetNumberOfVariableDependencies";
    with_instance(instance, F, |i| {
        match known_variable(i, F, valueReference) {
            // SAFETY: nDependencies is NULL or a writable size_t* from the importer.
            Status::Ok => unsafe { write_out(i, F, nDependencies, "nDependencies", 0) },
            status => status,
        }
    })
}

#[no_mangle]
pub extern "C" fn fmi3GetVariableDependencies(
    instance: fmi3Instance,
    dependent: fmi3ValueReference,
    _elementIndicesOfDependent: *mut usize,
    _independents: *mut fmi3ValueReference,
    _elementIndicesOfIndependents: *mut usize,
    _dependencyKinds: *mut fmi3DependencyKind,
    nDependencies: usize,
) -> fmi3Status {
    const F: &str = "fmi3GetVariableDependencies";
    with_instance(instance, F, |i| {
        match known_variable(i, F, dependent) {
        Status::Ok if nDependencies != 0 => i.error(
            F,
            &format!("nDependencies = {nDependencies}, but the variable has no dependencies (fmi3GetNumberOfVariableDependencies)"),
        ),
        status => status,
    }
    })
}

// ---------------------------------------------------------------------------------------------
// Getting and setting the internal FMU state

#[no_mangle]
pub extern "C" fn fmi3GetFMUState(
    instance: fmi3Instance,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    const F: &str = "fmi3GetFMUState";
    // SAFETY: FMUState is NULL or a readable and writable fmi3FMUState* from the importer.
    with_instance(instance, F, |i| unsafe { get_state(i, F, FMUState) })
}

#[no_mangle]
pub extern "C" fn fmi3SetFMUState(instance: fmi3Instance, FMUState: fmi3FMUState) -> fmi3Status {
    const F: &str = "fmi3SetFMUState";
    with_instance(instance, F, |i| i.restore_state(F, FMUState as usize))
}

#[no_mangle]
pub extern "C" fn fmi3FreeFMUState(
    instance: fmi3Instance,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    const F: &str = "fmi3FreeFMUState";
    // SAFETY: FMUState is NULL or a readable and writable fmi3FMUState* from the importer.
    with_instance(instance, F, |i| unsafe {
        free_state(i, F, mask::fmi3::FMU_STATE, FMUState)
    })
}

#[no_mangle]
pub extern "C" fn fmi3SerializedFMUStateSize(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    const F: &str = "fmi3SerializedFMUStateSize";
    with_instance(instance, F, |i| {
        match i.serialize_state(F, FMUState as usize) {
            // SAFETY: `size` is NULL or a writable size_t* from the importer.
            Ok(bytes) => unsafe { write_out(i, F, size, "size", bytes.len()) },
            Err(status) => status,
        }
    })
}

#[no_mangle]
pub extern "C" fn fmi3SerializeFMUState(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    serializedState: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    const F: &str = "fmi3SerializeFMUState";
    with_instance(instance, F, |i| {
        // SAFETY: the importer provides `size` writable bytes at serializedState.
        unsafe { serialize_into(i, F, FMUState as usize, serializedState, size) }
    })
}

#[no_mangle]
pub extern "C" fn fmi3DeserializeFMUState(
    instance: fmi3Instance,
    serializedState: *const fmi3Byte,
    size: usize,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    const F: &str = "fmi3DeserializeFMUState";
    with_instance(instance, F, |i| {
        // SAFETY: the importer provides `size` readable bytes and a valid fmi3FMUState*.
        unsafe { deserialize_from(i, F, serializedState, size, FMUState) }
    })
}

// ---------------------------------------------------------------------------------------------
// Getting partial derivatives (not provided: the capability flags say so)

#[no_mangle]
pub extern "C" fn fmi3GetDirectionalDerivative(
    instance: fmi3Instance,
    _unknowns: *const fmi3ValueReference,
    _nUnknowns: usize,
    _knowns: *const fmi3ValueReference,
    _nKnowns: usize,
    _seed: *const fmi3Float64,
    _nSeed: usize,
    _sensitivity: *mut fmi3Float64,
    _nSensitivity: usize,
) -> fmi3Status {
    const F: &str = "fmi3GetDirectionalDerivative";
    with_instance(instance, F, |i| {
        i.unsupported(
            F,
            mask::fmi3::DIRECTIONAL_DERIVATIVE,
            "providesDirectionalDerivatives=\"false\"",
        )
    })
}

#[no_mangle]
pub extern "C" fn fmi3GetAdjointDerivative(
    instance: fmi3Instance,
    _unknowns: *const fmi3ValueReference,
    _nUnknowns: usize,
    _knowns: *const fmi3ValueReference,
    _nKnowns: usize,
    _seed: *const fmi3Float64,
    _nSeed: usize,
    _sensitivity: *mut fmi3Float64,
    _nSensitivity: usize,
) -> fmi3Status {
    const F: &str = "fmi3GetAdjointDerivative";
    with_instance(instance, F, |i| {
        i.unsupported(
            F,
            mask::fmi3::DIRECTIONAL_DERIVATIVE,
            "providesAdjointDerivatives=\"false\"",
        )
    })
}

// ---------------------------------------------------------------------------------------------
// Entering and exiting the Configuration or Reconfiguration Mode: `n_thrusters` is a fixed
// structural parameter (its only valid value is the layout's thruster count), so only the
// Configuration Mode from Instantiated exists.

#[no_mangle]
pub extern "C" fn fmi3EnterConfigurationMode(instance: fmi3Instance) -> fmi3Status {
    const F: &str = "fmi3EnterConfigurationMode";
    with_instance(instance, F, |i| {
        i.transition(
            F,
            mask::fmi3::ENTER_CONFIGURATION_MODE,
            Phase::CONFIGURATION_MODE,
        )
    })
}

#[no_mangle]
pub extern "C" fn fmi3ExitConfigurationMode(instance: fmi3Instance) -> fmi3Status {
    const F: &str = "fmi3ExitConfigurationMode";
    with_instance(instance, F, |i| {
        i.transition(F, mask::fmi3::EXIT_CONFIGURATION_MODE, Phase::INSTANTIATED)
    })
}

// ---------------------------------------------------------------------------------------------
// Clock related functions: the FMU has no clocks.

/// The error of every clock function.
fn no_clocks(instance: fmi3Instance, function: &'static str) -> fmi3Status {
    with_instance(instance, function, |i| {
        i.unsupported(function, mask::fmi3::CLOCKS, "the FMU has no clocks")
    })
}

#[no_mangle]
pub extern "C" fn fmi3GetIntervalDecimal(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _intervals: *mut fmi3Float64,
    _qualifiers: *mut fmi3IntervalQualifier,
) -> fmi3Status {
    no_clocks(instance, "fmi3GetIntervalDecimal")
}

#[no_mangle]
pub extern "C" fn fmi3GetIntervalFraction(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _counters: *mut fmi3UInt64,
    _resolutions: *mut fmi3UInt64,
    _qualifiers: *mut fmi3IntervalQualifier,
) -> fmi3Status {
    no_clocks(instance, "fmi3GetIntervalFraction")
}

#[no_mangle]
pub extern "C" fn fmi3GetShiftDecimal(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _shifts: *mut fmi3Float64,
) -> fmi3Status {
    no_clocks(instance, "fmi3GetShiftDecimal")
}

#[no_mangle]
pub extern "C" fn fmi3GetShiftFraction(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _counters: *mut fmi3UInt64,
    _resolutions: *mut fmi3UInt64,
) -> fmi3Status {
    no_clocks(instance, "fmi3GetShiftFraction")
}

#[no_mangle]
pub extern "C" fn fmi3SetIntervalDecimal(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _intervals: *const fmi3Float64,
) -> fmi3Status {
    no_clocks(instance, "fmi3SetIntervalDecimal")
}

#[no_mangle]
pub extern "C" fn fmi3SetIntervalFraction(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _counters: *const fmi3UInt64,
    _resolutions: *const fmi3UInt64,
) -> fmi3Status {
    no_clocks(instance, "fmi3SetIntervalFraction")
}

#[no_mangle]
pub extern "C" fn fmi3SetShiftDecimal(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _shifts: *const fmi3Float64,
) -> fmi3Status {
    no_clocks(instance, "fmi3SetShiftDecimal")
}

#[no_mangle]
pub extern "C" fn fmi3SetShiftFraction(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _counters: *const fmi3UInt64,
    _resolutions: *const fmi3UInt64,
) -> fmi3Status {
    no_clocks(instance, "fmi3SetShiftFraction")
}

/// With `providesEvaluateDiscreteStates="false"` the call "is ignored" (FMI 3.0 section 2.3.5,
/// State: Event Mode): Ok in Event Mode, an illegal call elsewhere.
#[no_mangle]
pub extern "C" fn fmi3EvaluateDiscreteStates(instance: fmi3Instance) -> fmi3Status {
    const F: &str = "fmi3EvaluateDiscreteStates";
    with_instance(instance, F, |i| {
        match i.check_phase(F, mask::fmi3::UPDATE_DISCRETE_STATES) {
            Ok(()) => Status::Ok,
            Err(status) => status,
        }
    })
}

/// Event Mode has nothing to update: the TMF has no events of its own (inputs set in Event
/// Mode take effect at the next control tick, as in Step Mode).
#[no_mangle]
pub extern "C" fn fmi3UpdateDiscreteStates(
    instance: fmi3Instance,
    discreteStatesNeedUpdate: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    nominalsOfContinuousStatesChanged: *mut fmi3Boolean,
    valuesOfContinuousStatesChanged: *mut fmi3Boolean,
    nextEventTimeDefined: *mut fmi3Boolean,
    nextEventTime: *mut fmi3Float64,
) -> fmi3Status {
    const F: &str = "fmi3UpdateDiscreteStates";
    with_instance(instance, F, |i| {
        if let Err(status) = i.check_phase(F, mask::fmi3::UPDATE_DISCRETE_STATES) {
            return status;
        }
        let flags = [
            (discreteStatesNeedUpdate, "discreteStatesNeedUpdate"),
            (terminateSimulation, "terminateSimulation"),
            (
                nominalsOfContinuousStatesChanged,
                "nominalsOfContinuousStatesChanged",
            ),
            (
                valuesOfContinuousStatesChanged,
                "valuesOfContinuousStatesChanged",
            ),
            (nextEventTimeDefined, "nextEventTimeDefined"),
        ];
        for (flag, what) in flags {
            // SAFETY: each out argument is NULL or a writable fmi3Boolean* from the importer.
            let status = unsafe { write_out(i, F, flag as *mut u8, what, 0) };
            if status != Status::Ok {
                return status;
            }
        }
        // SAFETY: NULL or a writable fmi3Float64* from the importer.
        unsafe { write_out(i, F, nextEventTime, "nextEventTime", 0.0) }
    })
}

// ---------------------------------------------------------------------------------------------
// Functions for Co-Simulation

#[no_mangle]
pub extern "C" fn fmi3EnterStepMode(instance: fmi3Instance) -> fmi3Status {
    const F: &str = "fmi3EnterStepMode";
    with_instance(instance, F, |i| {
        i.transition(F, mask::fmi3::ENTER_STEP_MODE, Phase::STEP_MODE)
    })
}

#[no_mangle]
pub extern "C" fn fmi3GetOutputDerivatives(
    instance: fmi3Instance,
    _valueReferences: *const fmi3ValueReference,
    _nValueReferences: usize,
    _orders: *const fmi3Int32,
    _values: *mut fmi3Float64,
    _nValues: usize,
) -> fmi3Status {
    const F: &str = "fmi3GetOutputDerivatives";
    with_instance(instance, F, |i| {
        i.unsupported(
            F,
            mask::fmi3::OUTPUT_DERIVATIVES,
            "maxOutputDerivativeOrder=\"0\"",
        )
    })
}

/// Steps from `currentCommunicationPoint` by `communicationStepSize`, or, with
/// `earlyReturnAllowed`, to the first valve edge inside the step (`earlyReturn`,
/// `lastSuccessfulTime`). The TMF never needs event handling nor ends the simulation.
#[no_mangle]
pub extern "C" fn fmi3DoStep(
    instance: fmi3Instance,
    currentCommunicationPoint: fmi3Float64,
    communicationStepSize: fmi3Float64,
    _noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    eventHandlingNeeded: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    earlyReturn: *mut fmi3Boolean,
    lastSuccessfulTime: *mut fmi3Float64,
) -> fmi3Status {
    const F: &str = "fmi3DoStep";
    with_instance(instance, F, |i| {
        let outputs = [
            (eventHandlingNeeded.is_null(), "eventHandlingNeeded"),
            (terminateSimulation.is_null(), "terminateSimulation"),
            (earlyReturn.is_null(), "earlyReturn"),
            (lastSuccessfulTime.is_null(), "lastSuccessfulTime"),
        ];
        if let Some((_, what)) = outputs.iter().find(|(null, _)| *null) {
            return i.error(F, &format!("{what} is NULL"));
        }
        let (status, early) = i.do_step(F, currentCommunicationPoint, communicationStepSize);
        let time = i.model_time();
        // SAFETY: the four out arguments are non-null (checked above) and writable per the
        // FMI 3.0 calling rules; fmi3Boolean is a C bool (one byte, 0 or 1).
        unsafe {
            (eventHandlingNeeded as *mut u8).write(0);
            (terminateSimulation as *mut u8).write(0);
            (earlyReturn as *mut u8).write(u8::from(early));
            lastSuccessfulTime.write_unaligned(time);
        }
        status
    })
}

// ---------------------------------------------------------------------------------------------
// Functions for Model Exchange and Scheduled Execution: exported because importers (fmpy) load
// every function of `fmi3Functions.h`; an instance of this FMU is always a co-simulation one.

/// The error of every model exchange and scheduled execution function.
fn not_this_interface(
    instance: fmi3Instance,
    function: &'static str,
    interface: &str,
) -> fmi3Status {
    with_instance(instance, function, |i| {
        i.error(
            function,
            &format!("{interface} is not supported: this is a co-simulation instance"),
        )
    })
}

#[no_mangle]
pub extern "C" fn fmi3EnterContinuousTimeMode(instance: fmi3Instance) -> fmi3Status {
    not_this_interface(instance, "fmi3EnterContinuousTimeMode", "model exchange")
}

#[no_mangle]
pub extern "C" fn fmi3CompletedIntegratorStep(
    instance: fmi3Instance,
    _noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    _enterEventMode: *mut fmi3Boolean,
    _terminateSimulation: *mut fmi3Boolean,
) -> fmi3Status {
    not_this_interface(instance, "fmi3CompletedIntegratorStep", "model exchange")
}

#[no_mangle]
pub extern "C" fn fmi3SetTime(instance: fmi3Instance, _time: fmi3Float64) -> fmi3Status {
    not_this_interface(instance, "fmi3SetTime", "model exchange")
}

#[no_mangle]
pub extern "C" fn fmi3SetContinuousStates(
    instance: fmi3Instance,
    _continuousStates: *const fmi3Float64,
    _nContinuousStates: usize,
) -> fmi3Status {
    not_this_interface(instance, "fmi3SetContinuousStates", "model exchange")
}

#[no_mangle]
pub extern "C" fn fmi3GetContinuousStateDerivatives(
    instance: fmi3Instance,
    _derivatives: *mut fmi3Float64,
    _nContinuousStates: usize,
) -> fmi3Status {
    not_this_interface(
        instance,
        "fmi3GetContinuousStateDerivatives",
        "model exchange",
    )
}

#[no_mangle]
pub extern "C" fn fmi3GetEventIndicators(
    instance: fmi3Instance,
    _eventIndicators: *mut fmi3Float64,
    _nEventIndicators: usize,
) -> fmi3Status {
    not_this_interface(instance, "fmi3GetEventIndicators", "model exchange")
}

#[no_mangle]
pub extern "C" fn fmi3GetContinuousStates(
    instance: fmi3Instance,
    _continuousStates: *mut fmi3Float64,
    _nContinuousStates: usize,
) -> fmi3Status {
    not_this_interface(instance, "fmi3GetContinuousStates", "model exchange")
}

#[no_mangle]
pub extern "C" fn fmi3GetNominalsOfContinuousStates(
    instance: fmi3Instance,
    _nominals: *mut fmi3Float64,
    _nContinuousStates: usize,
) -> fmi3Status {
    not_this_interface(
        instance,
        "fmi3GetNominalsOfContinuousStates",
        "model exchange",
    )
}

#[no_mangle]
pub extern "C" fn fmi3GetNumberOfEventIndicators(
    instance: fmi3Instance,
    _nEventIndicators: *mut usize,
) -> fmi3Status {
    not_this_interface(instance, "fmi3GetNumberOfEventIndicators", "model exchange")
}

#[no_mangle]
pub extern "C" fn fmi3GetNumberOfContinuousStates(
    instance: fmi3Instance,
    _nContinuousStates: *mut usize,
) -> fmi3Status {
    not_this_interface(
        instance,
        "fmi3GetNumberOfContinuousStates",
        "model exchange",
    )
}

#[no_mangle]
pub extern "C" fn fmi3ActivateModelPartition(
    instance: fmi3Instance,
    _clockReference: fmi3ValueReference,
    _activationTime: fmi3Float64,
) -> fmi3Status {
    not_this_interface(
        instance,
        "fmi3ActivateModelPartition",
        "scheduled execution",
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Layout;
    use crate::fmi::ffi::{instance_ref, into_handle};
    use crate::fmi::ExportOptions;

    const ERROR: fmi3Status = 3;

    fn leaked_instance(early_return: bool) -> fmi3Instance {
        let layout = Layout::builtin("line2").unwrap();
        let model =
            TmfModel::of_version(&layout, FmiVersion::Fmi3, ExportOptions::default()).unwrap();
        let logger = Logger::new(LogSink::Memory(Vec::new()), "test", false);
        let instance =
            Instance::new(model, logger, FmiVersion::Fmi3).with_fmi3_options(false, early_return);
        into_handle(Box::new(instance))
    }

    fn messages(c: fmi3Instance) -> Vec<String> {
        instance_ref(c)
            .unwrap()
            .logger()
            .records()
            .iter()
            .map(|r| r.2.clone())
            .collect()
    }

    fn vr(c: fmi3Instance, name: &str) -> u32 {
        instance_ref(c)
            .unwrap()
            .model()
            .table()
            .by_name(name)
            .unwrap()
            .value_reference
    }

    fn initialize(c: fmi3Instance) {
        assert_eq!(
            fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
            0
        );
        assert_eq!(fmi3ExitInitializationMode(c), 0);
    }

    fn step(c: fmi3Instance, t: f64, h: f64) -> (fmi3Status, bool, f64) {
        let (mut event, mut terminate, mut early, mut last) = (true, true, true, -1.0);
        let status = fmi3DoStep(
            c,
            t,
            h,
            true,
            &mut event,
            &mut terminate,
            &mut early,
            &mut last,
        );
        if !c.is_null() {
            assert!(
                !event && !terminate,
                "written after every call with an instance"
            );
        }
        (status, early, last)
    }

    #[test]
    fn calls_out_of_order_name_the_fmi3_function_and_states() {
        let c = leaked_instance(false);
        let (status, _, _) = step(c, 0.0, 0.1);
        assert_eq!(status, ERROR);
        assert_eq!(fmi3EnterStepMode(c), ERROR);
        assert_eq!(fmi3ExitConfigurationMode(c), ERROR);
        let log = messages(c);
        assert_eq!(
            log[0],
            "fmi3DoStep: illegal call sequence: not allowed in state Instantiated (allowed in: StepMode)"
        );
        assert!(
            log[1].starts_with("fmi3EnterStepMode: illegal call sequence"),
            "{}",
            log[1]
        );
        initialize(c);
        assert_eq!(
            fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
            ERROR
        );
        assert_eq!(fmi3EnterEventMode(c), ERROR, "eventModeUsed = false");
        assert!(messages(c)
            .last()
            .unwrap()
            .contains("eventModeUsed = false"));
        assert_eq!(step(c, 0.0, 0.1), (0, false, 0.1));
        assert_eq!(fmi3Terminate(c), 0);
        assert_eq!(step(c, 0.1, 0.1).0, ERROR);
        assert_eq!(fmi3Reset(c), 0);
        fmi3FreeInstance(c);
    }

    #[test]
    fn null_pointers_and_bad_array_sizes_are_errors() {
        assert_eq!(step(null_mut(), 0.0, 0.1).0, ERROR);
        assert_eq!(
            fmi3GetFloat64(null_mut(), std::ptr::null(), 0, null_mut(), 0),
            ERROR
        );
        fmi3FreeInstance(null_mut());
        let c = leaked_instance(false);
        initialize(c);
        let (mut a, mut b, mut d) = (false, false, false);
        assert_eq!(
            fmi3DoStep(c, 0.0, 0.1, true, &mut a, &mut b, &mut d, null_mut()),
            ERROR
        );
        let thrust = [vr(c, "thrust")];
        let mut two = [0.0; 2];
        assert_eq!(
            fmi3GetFloat64(c, thrust.as_ptr(), 1, two.as_mut_ptr(), 2),
            0
        );
        let mut one = [0.0; 1];
        assert_eq!(
            fmi3GetFloat64(c, thrust.as_ptr(), 1, one.as_mut_ptr(), 1),
            ERROR
        );
        let mut three = [0.0; 3];
        assert_eq!(
            fmi3GetFloat64(c, thrust.as_ptr(), 1, three.as_mut_ptr(), 3),
            ERROR
        );
        assert_eq!(fmi3GetFloat64(c, thrust.as_ptr(), 1, null_mut(), 2), ERROR);
        assert_eq!(
            fmi3GetFloat64(c, std::ptr::null(), 1, two.as_mut_ptr(), 2),
            ERROR
        );
        let available = [vr(c, "available")];
        assert_eq!(
            fmi3SetBoolean(c, available.as_ptr(), 1, [true].as_ptr(), 1),
            ERROR
        );
        assert_eq!(
            fmi3SetBoolean(c, available.as_ptr(), 1, [true, false].as_ptr(), 2),
            0
        );
        let mut flags = [true; 2];
        assert_eq!(
            fmi3GetBoolean(c, available.as_ptr(), 1, flags.as_mut_ptr(), 2),
            0
        );
        assert_eq!(flags, [true, false]);
        let mut byte = [0i8; 1];
        assert_eq!(
            fmi3GetInt8(c, thrust.as_ptr(), 1, byte.as_mut_ptr(), 1),
            ERROR
        );
        assert_eq!(fmi3GetInt8(c, thrust.as_ptr(), 0, byte.as_mut_ptr(), 0), 0);
        let log = messages(c);
        assert_eq!(log[0], "fmi3DoStep: lastSuccessfulTime is NULL");
        assert!(log[1].contains("nValues = 1 is too small"), "{}", log[1]);
        assert!(
            log[2].contains("nValues = 3 does not match the 2 value(s)"),
            "{}",
            log[2]
        );
        assert_eq!(log[3], "fmi3GetFloat64: value[] is NULL");
        assert_eq!(log[4], "fmi3GetFloat64: vr[] is NULL");
        assert!(
            log[6].contains("'thrust'") && log[6].contains("is a Float64"),
            "{}",
            log[6]
        );
        fmi3FreeInstance(c);
    }

    #[test]
    fn configuration_mode_admits_only_the_structural_parameter() {
        let c = leaked_instance(false);
        let (u_max, fx, available, n) = (
            [vr(c, "u_max")],
            [vr(c, "Fx")],
            [vr(c, "available")],
            [vr(c, "n_thrusters")],
        );
        assert_eq!(fmi3EnterConfigurationMode(c), 0);
        assert_eq!(fmi3SetUInt64(c, n.as_ptr(), 1, [2].as_ptr(), 1), 0);
        assert_eq!(
            fmi3SetFloat64(c, u_max.as_ptr(), 1, [5.0].as_ptr(), 1),
            ERROR
        );
        assert_eq!(fmi3SetFloat64(c, fx.as_ptr(), 1, [1.0].as_ptr(), 1), ERROR);
        assert_eq!(
            fmi3SetBoolean(c, available.as_ptr(), 1, [false, false].as_ptr(), 2),
            ERROR
        );
        let log = messages(c);
        assert_eq!(log.len(), 3, "{log:?}");
        for (message, name) in log.iter().zip(["u_max", "Fx", "available"]) {
            assert!(
                message.starts_with("fmi3Set")
                    && message.contains(&format!("'{name}'"))
                    && message.contains("Configuration Mode admits only structural parameters"),
                "{message}"
            );
        }
        let mut value = [0.0];
        assert_eq!(fmi3ExitConfigurationMode(c), 0);
        assert_eq!(
            fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
            0
        );
        assert_eq!(
            fmi3GetFloat64(c, u_max.as_ptr(), 1, value.as_mut_ptr(), 1),
            0
        );
        assert_eq!(value, [10.0], "the refused value was not stored");
        assert_eq!(fmi3GetFloat64(c, fx.as_ptr(), 1, value.as_mut_ptr(), 1), 0);
        assert_eq!(value, [0.0], "the refused value was not stored");
        // Outside Configuration Mode the parameters are settable again.
        assert_eq!(fmi3SetFloat64(c, u_max.as_ptr(), 1, [5.0].as_ptr(), 1), 0);
        fmi3FreeInstance(c);
    }

    #[test]
    fn a_set_call_with_the_wrong_nvalues_writes_nothing() {
        let c = leaked_instance(false);
        initialize(c);
        let wrench = [vr(c, "Fx"), vr(c, "Fy")];
        let available = [vr(c, "available"), vr(c, "available")];
        assert_eq!(
            fmi3SetFloat64(c, wrench.as_ptr(), 2, [1.0].as_ptr(), 1),
            ERROR
        );
        assert_eq!(
            fmi3SetFloat64(c, wrench.as_ptr(), 2, [1.0, 2.0, 3.0].as_ptr(), 3),
            ERROR
        );
        assert_eq!(
            fmi3SetBoolean(c, available.as_ptr(), 2, [false, false, false].as_ptr(), 3),
            ERROR
        );
        let log = messages(c);
        assert!(log[0].contains("nValues = 1 is too small"), "{log:?}");
        assert!(
            log[1].contains("nValues = 3 does not match the 2"),
            "{log:?}"
        );
        assert!(log[2].contains("nValues = 3 is too small"), "{log:?}");
        let mut forces = [f64::NAN; 2];
        assert_eq!(
            fmi3GetFloat64(c, wrench.as_ptr(), 2, forces.as_mut_ptr(), 2),
            0
        );
        assert_eq!(forces, [0.0, 0.0], "nothing was written");
        let mut flags = [false; 2];
        assert_eq!(
            fmi3GetBoolean(c, available.as_ptr(), 1, flags.as_mut_ptr(), 2),
            0
        );
        assert_eq!(flags, [true, true], "nothing was written");
        fmi3FreeInstance(c);
    }

    #[test]
    fn misaligned_arrays_are_errors_and_single_outputs_may_be_misaligned() {
        let c = leaked_instance(false);
        initialize(c);
        let fx = vr(c, "Fx");
        // Byte buffers with room for a value one byte past an aligned address.
        let mut bytes = [0u64; 4];
        let odd = (bytes.as_mut_ptr() as *mut u8).wrapping_add(1);
        let odd_f64 = odd as *mut f64;
        let odd_vr = odd as *mut u32;
        // SAFETY: `odd` lies inside `bytes` with at least 24 bytes after it.
        unsafe { odd_vr.write_unaligned(fx) };
        assert_eq!(fmi3GetFloat64(c, [fx].as_ptr(), 1, odd_f64, 1), ERROR);
        assert_eq!(fmi3SetFloat64(c, [fx].as_ptr(), 1, odd_f64, 1), ERROR);
        let mut value = [0.0];
        assert_eq!(fmi3GetFloat64(c, odd_vr, 1, value.as_mut_ptr(), 1), ERROR);
        let log = messages(c);
        assert_eq!(log.len(), 3, "{log:?}");
        assert!(
            log[0].starts_with("fmi3GetFloat64: value[] at address 0x")
                && log[0].ends_with("is not aligned to the 8 bytes of its element type"),
            "{log:?}"
        );
        assert!(log[2].contains("vr[] at address"), "{log:?}");
        let (mut event, mut terminate, mut early) = (true, true, true);
        let status = fmi3DoStep(
            c,
            0.0,
            0.1,
            true,
            &mut event,
            &mut terminate,
            &mut early,
            odd_f64,
        );
        assert_eq!(status, 0);
        // SAFETY: as above.
        assert_eq!(unsafe { odd_f64.read_unaligned() }, 0.1);
        let odd_state = odd as *mut fmi3FMUState;
        // SAFETY: as above.
        unsafe { odd_state.write_unaligned(null_mut()) };
        assert_eq!(fmi3GetFMUState(c, odd_state), 0);
        // SAFETY: as above.
        assert!(!unsafe { odd_state.read_unaligned() }.is_null());
        assert_eq!(fmi3FreeFMUState(c, odd_state), 0);
        fmi3FreeInstance(c);
    }

    #[test]
    fn the_structural_parameter_is_fixed_after_initialization() {
        for event_mode in [false, true] {
            let layout = Layout::builtin("line2").unwrap();
            let model =
                TmfModel::of_version(&layout, FmiVersion::Fmi3, ExportOptions::default()).unwrap();
            let logger = Logger::new(LogSink::Memory(Vec::new()), "test", false);
            let instance =
                Instance::new(model, logger, FmiVersion::Fmi3).with_fmi3_options(event_mode, false);
            let c = into_handle(Box::new(instance));
            initialize(c);
            let n = [vr(c, "n_thrusters")];
            assert_eq!(fmi3SetUInt64(c, n.as_ptr(), 1, [2].as_ptr(), 1), ERROR);
            let log = messages(c);
            assert!(
                log[0].contains("'n_thrusters'")
                    && log[0].contains("structural parameter and initialization has ended"),
                "{log:?}"
            );
            let mut value = [0u64];
            assert_eq!(fmi3GetUInt64(c, n.as_ptr(), 1, value.as_mut_ptr(), 1), 0);
            assert_eq!(value, [2]);
            fmi3FreeInstance(c);
        }
    }

    #[test]
    fn early_return_stops_at_the_first_valve_edge() {
        let c = leaked_instance(true);
        initialize(c);
        let fx = [vr(c, "Fx")];
        assert_eq!(fmi3SetFloat64(c, fx.as_ptr(), 1, [4.0].as_ptr(), 1), 0);
        // 4 N on line2: a centred PWM pulse inside the first 0.3 s interval.
        let (status, early, opened) = step(c, 0.0, 0.3);
        assert_eq!((status, early), (0, true));
        assert!(opened > 0.0 && opened < 0.3, "{opened}");
        let (status, early, closed) = step(c, opened, 0.3 - opened);
        assert_eq!((status, early), (0, true));
        assert!(closed > opened && closed < 0.3, "{closed}");
        let f_pwm = 1000.0 / 3.0;
        for edge in [opened, closed] {
            let slots = edge * f_pwm;
            assert!(
                (slots - slots.round()).abs() < 1e-9,
                "{edge} is a slot boundary"
            );
        }
        let (status, early, end) = step(c, closed, 0.3 - closed);
        assert_eq!((status, early, end), (0, false, 0.3));
        fmi3FreeInstance(c);
    }

    #[test]
    fn states_are_freed_with_their_instance() {
        let before = crate::fmi::instance::live_saved_states();
        let c = leaked_instance(false);
        initialize(c);
        let mut state: fmi3FMUState = null_mut();
        assert_eq!(fmi3GetFMUState(c, &mut state), 0);
        let mut size = 0;
        assert_eq!(fmi3SerializedFMUStateSize(c, state, &mut size), 0);
        let mut bytes = vec![0u8; size];
        assert_eq!(fmi3SerializeFMUState(c, state, bytes.as_mut_ptr(), size), 0);
        let mut copy: fmi3FMUState = null_mut();
        assert_eq!(
            fmi3DeserializeFMUState(c, bytes.as_ptr(), size, &mut copy),
            0
        );
        assert_eq!(fmi3SetFMUState(c, copy), 0);
        assert_eq!(instance_ref(c).unwrap().live_states(), 2);
        assert!(crate::fmi::instance::live_saved_states() >= before + 2);
        fmi3FreeInstance(c);
    }
}
