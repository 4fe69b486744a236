//! The generic FMI 2.0 co-simulation layer, independent of the TMF: the call-sequence state
//! machine, logging with categories, value access loops and FMU-state handling. A concrete
//! model plugs in through the [`Model`] trait; [`super::ffi`] turns C calls into calls of
//! [`Instance`] methods.
//!
//! The state machine follows the FMI 2.0 standard (section 4.2.4, co-simulation state chart) as
//! the `modelica/Reference-FMUs` implement it: every call names the set of [`Phase`]s it is
//! allowed in (a bit mask) and is rejected with fmi2Error and a logged message elsewhere.

use super::model_description::LOG_CATEGORIES;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use std::ffi::{c_char, c_int, c_void, CString};
use thiserror::Error;

/// fmi2Status values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

impl Status {
    /// The numeric fmi2Status.
    pub fn code(self) -> c_int {
        self as c_int
    }
}

/// One phase of the co-simulation state chart, as a bit so that masks can combine them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Phase(u32);

impl Phase {
    pub const START_AND_END: Phase = Phase(1 << 0);
    pub const INSTANTIATED: Phase = Phase(1 << 1);
    pub const INITIALIZATION_MODE: Phase = Phase(1 << 2);
    pub const STEP_COMPLETE: Phase = Phase(1 << 3);
    pub const STEP_IN_PROGRESS: Phase = Phase(1 << 4);
    pub const STEP_FAILED: Phase = Phase(1 << 5);
    pub const STEP_CANCELED: Phase = Phase(1 << 6);
    pub const TERMINATED: Phase = Phase(1 << 7);
    pub const ERROR: Phase = Phase(1 << 8);
    pub const FATAL: Phase = Phase(1 << 9);

    const NAMES: [(Phase, &'static str); 10] = [
        (Phase::START_AND_END, "StartAndEnd"),
        (Phase::INSTANTIATED, "Instantiated"),
        (Phase::INITIALIZATION_MODE, "InitializationMode"),
        (Phase::STEP_COMPLETE, "StepComplete"),
        (Phase::STEP_IN_PROGRESS, "StepInProgress"),
        (Phase::STEP_FAILED, "StepFailed"),
        (Phase::STEP_CANCELED, "StepCanceled"),
        (Phase::TERMINATED, "Terminated"),
        (Phase::ERROR, "Error"),
        (Phase::FATAL, "Fatal"),
    ];

    const fn or(self, other: Phase) -> Phase {
        Phase(self.0 | other.0)
    }

    fn intersects(self, mask: Phase) -> bool {
        self.0 & mask.0 != 0
    }

    /// Names of the phases in this mask, `|`-separated.
    pub fn describe(self) -> String {
        let names: Vec<&str> = Phase::NAMES
            .iter()
            .filter(|(p, _)| self.intersects(*p))
            .map(|(_, n)| *n)
            .collect();
        names.join("|")
    }

    /// The raw bits (for saved states).
    pub fn bits(self) -> u32 {
        self.0
    }

    /// A single phase from its bits, if it is one.
    pub fn from_bits(bits: u32) -> Option<Phase> {
        Phase::NAMES.iter().map(|(p, _)| *p).find(|p| p.0 == bits)
    }

    /// True before fmi2ExitInitializationMode succeeded (parameters may still be set).
    pub fn is_before_initialization_end(self) -> bool {
        self.intersects(Phase::INSTANTIATED.or(Phase::INITIALIZATION_MODE))
    }
}

/// Where each FMI function may be called (Reference-FMUs' `MASK_fmi2...` for co-simulation).
pub mod mask {
    use super::Phase;

    const fn any(phases: &[Phase]) -> Phase {
        let mut bits = 0;
        let mut i = 0;
        while i < phases.len() {
            bits |= phases[i].0;
            i += 1;
        }
        Phase(bits)
    }

    pub const SET_DEBUG_LOGGING: Phase = any(&[
        Phase::INSTANTIATED,
        Phase::INITIALIZATION_MODE,
        Phase::STEP_COMPLETE,
        Phase::STEP_IN_PROGRESS,
        Phase::STEP_FAILED,
        Phase::STEP_CANCELED,
        Phase::TERMINATED,
        Phase::ERROR,
    ]);
    pub const SETUP_EXPERIMENT: Phase = Phase::INSTANTIATED;
    pub const ENTER_INITIALIZATION_MODE: Phase = Phase::INSTANTIATED;
    pub const EXIT_INITIALIZATION_MODE: Phase = Phase::INITIALIZATION_MODE;
    pub const TERMINATE: Phase = any(&[Phase::STEP_COMPLETE, Phase::STEP_FAILED]);
    pub const RESET: Phase = any(&[
        Phase::INSTANTIATED,
        Phase::INITIALIZATION_MODE,
        Phase::STEP_COMPLETE,
        Phase::STEP_FAILED,
        Phase::STEP_CANCELED,
        Phase::TERMINATED,
        Phase::ERROR,
    ]);
    pub const GET: Phase = any(&[
        Phase::INITIALIZATION_MODE,
        Phase::STEP_COMPLETE,
        Phase::STEP_FAILED,
        Phase::STEP_CANCELED,
        Phase::TERMINATED,
        Phase::ERROR,
    ]);
    pub const SET: Phase = any(&[
        Phase::INSTANTIATED,
        Phase::INITIALIZATION_MODE,
        Phase::STEP_COMPLETE,
    ]);
    pub const FMU_STATE: Phase = RESET;
    pub const INPUT_DERIVATIVES: Phase = any(&[
        Phase::INSTANTIATED,
        Phase::INITIALIZATION_MODE,
        Phase::STEP_COMPLETE,
    ]);
    pub const OUTPUT_DERIVATIVES: Phase = any(&[
        Phase::STEP_COMPLETE,
        Phase::STEP_FAILED,
        Phase::STEP_CANCELED,
        Phase::TERMINATED,
        Phase::ERROR,
    ]);
    pub const DIRECTIONAL_DERIVATIVE: Phase = GET;
    pub const DO_STEP: Phase = Phase::STEP_COMPLETE;
    pub const CANCEL_STEP: Phase = Phase::STEP_IN_PROGRESS;
    pub const GET_STATUS: Phase = any(&[
        Phase::STEP_COMPLETE,
        Phase::STEP_IN_PROGRESS,
        Phase::STEP_FAILED,
        Phase::TERMINATED,
    ]);
}

/// Log categories (the names are those of [`LOG_CATEGORIES`], in that order).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Category {
    Events = 0,
    StatusWarning = 1,
    StatusError = 2,
    All = 3,
}

impl Category {
    const ALL: [Category; 4] = [
        Category::Events,
        Category::StatusWarning,
        Category::StatusError,
        Category::All,
    ];

    pub fn name(self) -> &'static str {
        LOG_CATEGORIES[self as usize].0
    }

    fn from_name(name: &str) -> Option<Category> {
        Category::ALL.into_iter().find(|c| c.name() == name)
    }

    fn of_status(status: Status) -> Category {
        match status {
            Status::Ok => Category::Events,
            Status::Warning | Status::Discard => Category::StatusWarning,
            Status::Error | Status::Fatal => Category::StatusError,
        }
    }
}

/// The importer's logger: `void logger(env, instanceName, status, category, message, ...)`.
pub type LoggerFunction =
    unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, ...);

/// Where log messages go.
pub enum LogSink {
    /// The importer's callback and its component environment.
    Callback {
        function: LoggerFunction,
        environment: *mut c_void,
    },
    /// Kept in memory (Rust tests of this layer).
    Memory(Vec<(Status, &'static str, String)>),
}

/// Formats nothing itself: messages arrive formatted and are handed over as a `"%s"` argument,
/// so a `%` in a message can never be read as a format directive.
pub struct Logger {
    sink: LogSink,
    instance_name: CString,
    enabled: [bool; 4],
}

impl Logger {
    /// Errors and warnings are reported from the start; events only with `logging_on`.
    pub fn new(sink: LogSink, instance_name: &str, logging_on: bool) -> Logger {
        Logger {
            sink,
            instance_name: c_string(instance_name),
            enabled: [logging_on, true, true, logging_on],
        }
    }

    /// True when a message of `category` would be passed on.
    pub fn is_enabled(&self, category: Category) -> bool {
        self.enabled[category as usize] || self.enabled[Category::All as usize]
    }

    /// fmi2SetDebugLogging: no names means every category.
    pub fn set_categories(&mut self, on: bool, names: &[&str]) -> Result<(), String> {
        if names.is_empty() {
            self.enabled = [on; 4];
            return Ok(());
        }
        for name in names {
            let category = Category::from_name(name).ok_or_else(|| {
                let known: Vec<&str> = LOG_CATEGORIES.iter().map(|(n, _)| *n).collect();
                format!(
                    "unknown log category '{name}' (known: {})",
                    known.join(", ")
                )
            })?;
            self.enabled[category as usize] = on;
        }
        Ok(())
    }

    /// Passes `message` on when its status' category is enabled.
    pub fn log(&mut self, status: Status, message: &str) {
        let category = Category::of_status(status);
        if self.is_enabled(category) {
            self.emit(status, category, message);
        }
    }

    fn emit(&mut self, status: Status, category: Category, message: &str) {
        match &mut self.sink {
            LogSink::Callback {
                function,
                environment,
            } => {
                let category_name = c_string(category.name());
                let text = c_string(message);
                // SAFETY: `function` is the non-null logger the importer gave to fmi2Instantiate
                // (checked there) with the C signature of fmi2CallbackLogger; every string is a
                // NUL-terminated CString that outlives the call, and the variadic part is exactly
                // one `const char*` matching the "%s" format.
                unsafe {
                    function(
                        *environment,
                        self.instance_name.as_ptr(),
                        status.code(),
                        category_name.as_ptr(),
                        c"%s".as_ptr(),
                        text.as_ptr(),
                    );
                }
            }
            LogSink::Memory(records) => {
                records.push((status, category.name(), message.to_string()));
            }
        }
    }

    /// Messages kept by a [`LogSink::Memory`] sink.
    pub fn records(&self) -> &[(Status, &'static str, String)] {
        match &self.sink {
            LogSink::Memory(records) => records,
            LogSink::Callback { .. } => &[],
        }
    }
}

/// A CString of `text`, with interior NULs replaced (a message must never be lost to them).
fn c_string(text: &str) -> CString {
    CString::new(text.replace('\0', "\u{fffd}")).unwrap_or_default()
}

/// A failed access to one variable, naming it.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum AccessError {
    #[error("unknown value reference {0}")]
    UnknownValueReference(u32),
    #[error("variable '{name}' (value reference {vr}) is a {actual}, it cannot be accessed with fmi2{access}{requested}")]
    WrongType {
        name: String,
        vr: u32,
        actual: &'static str,
        requested: &'static str,
        access: &'static str,
    },
    #[error("variable '{name}' (value reference {vr}) cannot be set: {reason}")]
    NotSettable {
        name: String,
        vr: u32,
        reason: &'static str,
    },
    #[error("variable '{name}' (value reference {vr}): {value} is invalid: {reason}")]
    InvalidValue {
        name: String,
        vr: u32,
        value: String,
        reason: String,
    },
}

/// What a successful doStep reports back.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StepOutcome {
    /// A message for fmi2Warning (the step itself succeeded).
    pub warning: Option<String>,
    /// Events (control ticks) processed during the step, for the `logEvents` category.
    pub events: u64,
}

/// A co-simulation model behind the generic layer.
pub trait Model {
    /// Everything `fmi2GetFMUstate` must capture (besides the call phase).
    type State: Clone + Serialize + DeserializeOwned;

    /// The GUID of the model description this model implements.
    fn guid(&self) -> &str;
    fn setup_experiment(&mut self, start_time: f64) -> Result<(), String>;
    /// Checks the parameters and builds what the simulation needs.
    fn exit_initialization(&mut self) -> Result<(), String>;
    fn do_step(&mut self, current_time: f64, step_size: f64) -> Result<StepOutcome, String>;
    /// Time of the last successful communication point.
    fn last_successful_time(&self) -> f64;
    /// Back to the freshly instantiated state.
    fn reset(&mut self);

    fn get_real(&self, vr: u32) -> Result<f64, AccessError>;
    fn get_integer(&self, vr: u32) -> Result<i32, AccessError>;
    fn get_boolean(&self, vr: u32) -> Result<bool, AccessError>;
    /// String variables: none unless a model overrides this.
    fn get_string(&self, vr: u32) -> Result<&std::ffi::CStr, AccessError> {
        Err(self.string_access_error(vr))
    }
    /// `initialized` is false before fmi2ExitInitializationMode succeeded.
    fn set_real(&mut self, vr: u32, value: f64, initialized: bool) -> Result<(), AccessError>;
    fn set_integer(&mut self, vr: u32, value: i32, initialized: bool) -> Result<(), AccessError>;
    fn set_boolean(&mut self, vr: u32, value: bool, initialized: bool) -> Result<(), AccessError>;
    fn set_string(&mut self, vr: u32, _value: &str, _initialized: bool) -> Result<(), AccessError> {
        Err(self.string_access_error(vr))
    }
    /// The error for a String access to `vr` (unknown or wrong type).
    fn string_access_error(&self, vr: u32) -> AccessError;

    fn save_state(&self) -> Self::State;
    fn restore_state(&mut self, state: &Self::State) -> Result<(), String>;
}

const INSTANCE_MAGIC: u64 = 0x544d_465f_494e_5354; // "TMF_INST"
const STATE_MAGIC: u64 = 0x544d_465f_5354_4154; // "TMF_STAT"
const SERIALIZATION_FORMAT: u32 = 1;

/// A saved FMU state (what an fmi2FMUstate points to).
pub struct SavedState<S> {
    magic: u64,
    phase: Phase,
    model: S,
}

impl<S> SavedState<S> {
    /// True for a live state created by this layer (guards against foreign pointers).
    pub fn is_valid(&self) -> bool {
        self.magic == STATE_MAGIC
    }

    /// Marks the state as freed, so that a dangling second free is detected.
    pub fn invalidate(&mut self) {
        self.magic = 0;
    }
}

/// The serialized form: a versioned, GUID-tagged JSON document (the TMF state stores floats as
/// bit patterns, so the round trip is exact).
#[derive(Serialize, Deserialize)]
struct SerializedState<S> {
    format: u32,
    guid: String,
    phase: u32,
    model: S,
}

/// One FMU instance: phase, logger and model.
pub struct Instance<M: Model> {
    magic: u64,
    phase: Phase,
    logger: Logger,
    model: M,
}

impl<M: Model> Instance<M> {
    /// A new instance in phase Instantiated.
    pub fn new(model: M, logger: Logger) -> Instance<M> {
        Instance {
            magic: INSTANCE_MAGIC,
            phase: Phase::INSTANTIATED,
            logger,
            model,
        }
    }

    /// True for a live instance created by this layer.
    pub fn is_valid(&self) -> bool {
        self.magic == INSTANCE_MAGIC
    }

    /// Marks the instance as freed.
    pub fn invalidate(&mut self) {
        self.magic = 0;
    }

    pub fn phase(&self) -> Phase {
        self.phase
    }

    pub fn model(&self) -> &M {
        &self.model
    }

    pub fn logger(&self) -> &Logger {
        &self.logger
    }

    /// Logs an error of `function` and returns fmi2Error.
    pub fn error(&mut self, function: &str, message: &str) -> Status {
        self.logger
            .log(Status::Error, &format!("{function}: {message}"));
        Status::Error
    }

    /// Logs why `function` returns fmi2Discard and returns it.
    pub fn discard(&mut self, function: &str, message: &str) -> Status {
        self.logger
            .log(Status::Discard, &format!("{function}: {message}"));
        Status::Discard
    }

    /// Checks that `function` may be called now.
    pub fn check_phase(&mut self, function: &str, allowed: Phase) -> Result<(), Status> {
        if self.phase.intersects(allowed) {
            return Ok(());
        }
        let message = format!(
            "illegal call sequence: not allowed in state {} (allowed in: {})",
            self.phase.describe(),
            allowed.describe()
        );
        Err(self.error(function, &message))
    }

    /// Called after a panic was caught in an entry point: the instance can only be reset or
    /// freed from now on.
    pub fn panicked(&mut self, function: &str, message: &str) -> Status {
        self.phase = Phase::ERROR;
        self.error(function, &format!("internal error: {message}"))
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Status {
        const F: &str = "fmi2SetDebugLogging";
        if let Err(status) = self.check_phase(F, mask::SET_DEBUG_LOGGING) {
            return status;
        }
        match self.logger.set_categories(on, categories) {
            Ok(()) => Status::Ok,
            Err(message) => self.error(F, &message),
        }
    }

    pub fn setup_experiment(&mut self, start_time: f64) -> Status {
        const F: &str = "fmi2SetupExperiment";
        if let Err(status) = self.check_phase(F, mask::SETUP_EXPERIMENT) {
            return status;
        }
        match self.model.setup_experiment(start_time) {
            Ok(()) => Status::Ok,
            Err(message) => self.error(F, &message),
        }
    }

    pub fn enter_initialization_mode(&mut self) -> Status {
        const F: &str = "fmi2EnterInitializationMode";
        if let Err(status) = self.check_phase(F, mask::ENTER_INITIALIZATION_MODE) {
            return status;
        }
        self.phase = Phase::INITIALIZATION_MODE;
        Status::Ok
    }

    pub fn exit_initialization_mode(&mut self) -> Status {
        const F: &str = "fmi2ExitInitializationMode";
        if let Err(status) = self.check_phase(F, mask::EXIT_INITIALIZATION_MODE) {
            return status;
        }
        match self.model.exit_initialization() {
            Ok(()) => {
                self.phase = Phase::STEP_COMPLETE;
                Status::Ok
            }
            Err(message) => {
                self.phase = Phase::ERROR;
                self.error(F, &message)
            }
        }
    }

    pub fn terminate(&mut self) -> Status {
        if let Err(status) = self.check_phase("fmi2Terminate", mask::TERMINATE) {
            return status;
        }
        self.phase = Phase::TERMINATED;
        Status::Ok
    }

    pub fn reset(&mut self) -> Status {
        if let Err(status) = self.check_phase("fmi2Reset", mask::RESET) {
            return status;
        }
        self.model.reset();
        self.phase = Phase::INSTANTIATED;
        Status::Ok
    }

    pub fn do_step(&mut self, current_time: f64, step_size: f64) -> Status {
        const F: &str = "fmi2DoStep";
        if let Err(status) = self.check_phase(F, mask::DO_STEP) {
            return status;
        }
        match self.model.do_step(current_time, step_size) {
            Ok(outcome) => {
                if outcome.events > 0 && self.logger.is_enabled(Category::Events) {
                    let message = format!(
                        "{F}: t = {current_time} s + {step_size} s: {} control tick(s) processed",
                        outcome.events
                    );
                    self.logger.log(Status::Ok, &message);
                }
                match outcome.warning {
                    Some(warning) => {
                        self.logger.log(Status::Warning, &format!("{F}: {warning}"));
                        Status::Warning
                    }
                    None => Status::Ok,
                }
            }
            Err(message) => {
                self.phase = Phase::ERROR;
                self.error(F, &message)
            }
        }
    }

    /// Reads `vr[k]` into `values[k]` with `get`, stopping at the first failure.
    pub fn get_values<T>(
        &mut self,
        function: &str,
        vrs: &[u32],
        values: &mut [T],
        get: impl Fn(&M, u32) -> Result<T, AccessError>,
    ) -> Status {
        if let Err(status) = self.check_phase(function, mask::GET) {
            return status;
        }
        for (value, &vr) in values.iter_mut().zip(vrs) {
            match get(&self.model, vr) {
                Ok(v) => *value = v,
                Err(e) => return self.error(function, &e.to_string()),
            }
        }
        Status::Ok
    }

    /// Writes `values[k]` to `vr[k]` with `set`, stopping at the first failure.
    pub fn set_values<T: Copy>(
        &mut self,
        function: &str,
        vrs: &[u32],
        values: &[T],
        set: impl Fn(&mut M, u32, T, bool) -> Result<(), AccessError>,
    ) -> Status {
        if let Err(status) = self.check_phase(function, mask::SET) {
            return status;
        }
        let initialized = !self.phase.is_before_initialization_end();
        for (&value, &vr) in values.iter().zip(vrs) {
            if let Err(e) = set(&mut self.model, vr, value, initialized) {
                return self.error(function, &e.to_string());
            }
        }
        Status::Ok
    }

    /// fmi2GetFMUstate: a new saved state, or `reuse` overwritten.
    pub fn save_state(
        &mut self,
        reuse: Option<&mut SavedState<M::State>>,
    ) -> Result<Option<Box<SavedState<M::State>>>, Status> {
        self.check_phase("fmi2GetFMUstate", mask::FMU_STATE)?;
        let state = SavedState {
            magic: STATE_MAGIC,
            phase: self.phase,
            model: self.model.save_state(),
        };
        match reuse {
            Some(existing) => {
                *existing = state;
                Ok(None)
            }
            None => Ok(Some(Box::new(state))),
        }
    }

    /// fmi2SetFMUstate: the model state and the call phase of `state`.
    pub fn restore_state(&mut self, state: &SavedState<M::State>) -> Status {
        const F: &str = "fmi2SetFMUstate";
        if let Err(status) = self.check_phase(F, mask::FMU_STATE) {
            return status;
        }
        match self.model.restore_state(&state.model) {
            Ok(()) => {
                self.phase = state.phase;
                Status::Ok
            }
            Err(message) => self.error(F, &message),
        }
    }

    /// The bytes of fmi2SerializeFMUstate.
    pub fn serialize_state(
        &mut self,
        function: &str,
        state: &SavedState<M::State>,
    ) -> Result<Vec<u8>, Status> {
        self.check_phase(function, mask::FMU_STATE)?;
        let document = SerializedState {
            format: SERIALIZATION_FORMAT,
            guid: self.model.guid().to_string(),
            phase: state.phase.bits(),
            model: state.model.clone(),
        };
        serde_json::to_vec(&document)
            .map_err(|e| self.error(function, &format!("cannot serialize the FMU state: {e}")))
    }

    /// fmi2DeSerializeFMUstate: parses and checks bytes from [`Instance::serialize_state`].
    pub fn deserialize_state(&mut self, bytes: &[u8]) -> Result<SavedState<M::State>, Status> {
        const F: &str = "fmi2DeSerializeFMUstate";
        self.check_phase(F, mask::FMU_STATE)?;
        let document: SerializedState<M::State> = serde_json::from_slice(bytes)
            .map_err(|e| self.error(F, &format!("not a serialized state of this FMU: {e}")))?;
        if document.format != SERIALIZATION_FORMAT {
            let message = format!(
                "serialized state has format {}, this FMU reads format {SERIALIZATION_FORMAT}",
                document.format
            );
            return Err(self.error(F, &message));
        }
        if document.guid != self.model.guid() {
            let message = format!(
                "serialized state belongs to the FMU with GUID {}, this one has GUID {}",
                document.guid,
                self.model.guid()
            );
            return Err(self.error(F, &message));
        }
        let phase = Phase::from_bits(document.phase)
            .ok_or_else(|| self.error(F, &format!("invalid phase {} in state", document.phase)))?;
        Ok(SavedState {
            magic: STATE_MAGIC,
            phase,
            model: document.model,
        })
    }

    /// fmi2GetRealStatus(fmi2LastSuccessfulTime).
    pub fn last_successful_time(&mut self, function: &str) -> Result<f64, Status> {
        self.check_phase(function, mask::GET_STATUS)?;
        Ok(self.model.last_successful_time())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A model with one Real parameter (vr 0), one Real input (vr 1) and one Real output
    /// (vr 2) that integrates the input over time.
    #[derive(Default)]
    struct Integrator {
        gain: f64,
        input: f64,
        output: f64,
        time: f64,
        fail_init: bool,
    }

    impl Model for Integrator {
        type State = (f64, f64, f64, f64);
        fn guid(&self) -> &str {
            "{test}"
        }
        fn setup_experiment(&mut self, start_time: f64) -> Result<(), String> {
            self.time = start_time;
            Ok(())
        }
        fn exit_initialization(&mut self) -> Result<(), String> {
            if self.fail_init {
                Err("gain = 0 is invalid".into())
            } else {
                Ok(())
            }
        }
        fn do_step(&mut self, t: f64, h: f64) -> Result<StepOutcome, String> {
            self.output += self.gain * self.input * h;
            self.time = t + h;
            Ok(StepOutcome {
                warning: self.input.is_nan().then(|| "NaN input".to_string()),
                events: 1,
            })
        }
        fn last_successful_time(&self) -> f64 {
            self.time
        }
        fn reset(&mut self) {
            *self = Integrator::default();
        }
        fn get_real(&self, vr: u32) -> Result<f64, AccessError> {
            match vr {
                0 => Ok(self.gain),
                1 => Ok(self.input),
                2 => Ok(self.output),
                _ => Err(AccessError::UnknownValueReference(vr)),
            }
        }
        fn get_integer(&self, vr: u32) -> Result<i32, AccessError> {
            Err(AccessError::UnknownValueReference(vr))
        }
        fn get_boolean(&self, vr: u32) -> Result<bool, AccessError> {
            Err(AccessError::UnknownValueReference(vr))
        }
        fn set_real(&mut self, vr: u32, value: f64, initialized: bool) -> Result<(), AccessError> {
            match (vr, initialized) {
                (0, false) => self.gain = value,
                (1, _) => self.input = value,
                (0 | 2, _) => {
                    return Err(AccessError::NotSettable {
                        name: format!("v{vr}"),
                        vr,
                        reason: "no",
                    })
                }
                _ => return Err(AccessError::UnknownValueReference(vr)),
            }
            Ok(())
        }
        fn set_integer(&mut self, vr: u32, _: i32, _: bool) -> Result<(), AccessError> {
            Err(AccessError::UnknownValueReference(vr))
        }
        fn set_boolean(&mut self, vr: u32, _: bool, _: bool) -> Result<(), AccessError> {
            Err(AccessError::UnknownValueReference(vr))
        }
        fn string_access_error(&self, vr: u32) -> AccessError {
            AccessError::UnknownValueReference(vr)
        }
        fn save_state(&self) -> Self::State {
            (self.gain, self.input, self.output, self.time)
        }
        fn restore_state(&mut self, s: &Self::State) -> Result<(), String> {
            (self.gain, self.input, self.output, self.time) = *s;
            Ok(())
        }
    }

    fn instance() -> Instance<Integrator> {
        Instance::new(
            Integrator::default(),
            Logger::new(LogSink::Memory(Vec::new()), "test", false),
        )
    }

    fn initialized() -> Instance<Integrator> {
        let mut i = instance();
        assert_eq!(
            i.set_values("fmi2SetReal", &[0], &[2.0], M::set_real),
            Status::Ok
        );
        assert_eq!(i.enter_initialization_mode(), Status::Ok);
        assert_eq!(i.exit_initialization_mode(), Status::Ok);
        i
    }

    type M = Integrator;

    #[test]
    fn calls_out_of_sequence_are_rejected_and_logged() {
        let mut i = instance();
        assert_eq!(i.do_step(0.0, 1.0), Status::Error);
        assert_eq!(i.exit_initialization_mode(), Status::Error);
        assert_eq!(i.terminate(), Status::Error);
        let mut v = [0.0];
        assert_eq!(
            i.get_values("fmi2GetReal", &[2], &mut v, M::get_real),
            Status::Error
        );
        assert_eq!(
            i.phase(),
            Phase::INSTANTIATED,
            "a rejected call changes nothing"
        );
        let (status, category, message) = &i.logger().records()[0];
        assert_eq!((*status, *category), (Status::Error, "logStatusError"));
        assert!(
            message.starts_with("fmi2DoStep: illegal call sequence")
                && message.contains("Instantiated")
                && message.contains("StepComplete"),
            "{message}"
        );
        let mut i = initialized();
        assert_eq!(i.setup_experiment(0.0), Status::Error);
        assert_eq!(i.enter_initialization_mode(), Status::Error);
        assert_eq!(i.terminate(), Status::Ok);
        assert_eq!(i.do_step(0.0, 1.0), Status::Error);
        assert_eq!(
            i.get_values("fmi2GetReal", &[2], &mut v, M::get_real),
            Status::Ok
        );
    }

    #[test]
    fn parameters_are_settable_only_before_initialization_ends() {
        let mut i = initialized();
        assert_eq!(
            i.set_values("fmi2SetReal", &[1], &[1.0], M::set_real),
            Status::Ok
        );
        assert_eq!(
            i.set_values("fmi2SetReal", &[0], &[1.0], M::set_real),
            Status::Error
        );
        assert_eq!(
            i.set_values("fmi2SetReal", &[9], &[1.0], M::set_real),
            Status::Error
        );
        let records = i.logger().records();
        assert!(records[0].2.contains("cannot be set"), "{}", records[0].2);
        assert!(
            records[1].2.contains("unknown value reference 9"),
            "{}",
            records[1].2
        );
    }

    #[test]
    fn failed_initialization_leaves_only_reset() {
        let mut i = instance();
        i.model.fail_init = true;
        i.enter_initialization_mode();
        assert_eq!(i.exit_initialization_mode(), Status::Error);
        assert_eq!(i.phase(), Phase::ERROR);
        assert!(i.logger().records()[0].2.contains("gain = 0"));
        assert_eq!(i.do_step(0.0, 1.0), Status::Error);
        assert_eq!(i.reset(), Status::Ok);
        assert_eq!(i.phase(), Phase::INSTANTIATED);
    }

    #[test]
    fn warnings_pass_and_events_need_their_category() {
        let mut i = initialized();
        i.set_values("fmi2SetReal", &[1], &[f64::NAN], M::set_real);
        assert_eq!(i.do_step(0.0, 1.0), Status::Warning);
        assert_eq!(i.phase(), Phase::STEP_COMPLETE, "the simulation continues");
        assert_eq!(i.logger().records().len(), 1, "events are off by default");
        assert_eq!(i.set_debug_logging(true, &["logEvents"]), Status::Ok);
        assert_eq!(i.set_debug_logging(true, &["logNothing"]), Status::Error);
        i.set_values("fmi2SetReal", &[1], &[1.0], M::set_real);
        assert_eq!(i.do_step(1.0, 1.0), Status::Ok);
        let records = i.logger().records();
        assert_eq!(records[2].1, "logEvents", "{records:?}");
        assert_eq!(i.set_debug_logging(false, &[]), Status::Ok);
        i.do_step(2.0, 1.0);
        assert_eq!(i.logger().records().len(), 3, "all categories off");
    }

    #[test]
    fn saved_states_restore_and_serialize() {
        let mut i = initialized();
        i.set_values("fmi2SetReal", &[1], &[1.5], M::set_real);
        i.do_step(0.0, 1.0);
        let saved = i.save_state(None).unwrap().unwrap();
        i.do_step(1.0, 1.0);
        assert_eq!(i.model().output, 6.0);
        assert_eq!(i.restore_state(&saved), Status::Ok);
        assert_eq!(i.model().output, 3.0);
        let bytes = i.serialize_state("fmi2SerializeFMUstate", &saved).unwrap();
        let mut other = instance();
        let restored = other.deserialize_state(&bytes).unwrap();
        assert_eq!(other.restore_state(&restored), Status::Ok);
        assert_eq!(other.phase(), Phase::STEP_COMPLETE);
        assert_eq!(other.model().output, 3.0);
        assert!(other.deserialize_state(b"{}").is_err());
        let foreign = String::from_utf8(bytes)
            .unwrap()
            .replace("{test}", "{other}");
        assert!(other.deserialize_state(foreign.as_bytes()).is_err());
        assert!(other.logger().records()[1].2.contains("GUID"));
    }
}
