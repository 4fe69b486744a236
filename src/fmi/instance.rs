//! The generic FMI co-simulation layer of both versions, independent of the TMF: the
//! call-sequence state machine, logging with categories, value access loops (scalars and
//! arrays) and FMU states. A concrete model plugs in through the [`Model`] trait; the ABI
//! modules [`super::fmi2`] and [`super::fmi3`] turn C calls into calls of [`Instance`] methods,
//! passing the name of their C function (used in every message).
//!
//! The state machine follows the co-simulation state charts of FMI 2.0 (section 4.2.4) and
//! FMI 3.0 (section 4.2.1) as the `modelica/Reference-FMUs` implement them: every call names the
//! set of [`Phase`]s it is allowed in (a bit mask, [`mask::fmi2`] / [`mask::fmi3`]) and is
//! rejected with an error status and a logged message elsewhere. The phases of both charts are
//! bits of one [`Phase`] type; an instance only ever enters those of its version.
//!
//! FMU states belong to the instance that handed them out: the C handle is the address of a
//! state the instance owns, looked up (never dereferenced) when the importer passes it back, so
//! a foreign or stale handle is an error, and freeing the instance frees every state it still
//! holds.

use super::model_description::LOG_CATEGORIES;
use super::variables::Access;
use super::FmiVersion;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use std::ffi::{c_char, c_int, c_void, CString};
use std::sync::atomic::{AtomicUsize, Ordering};
use thiserror::Error;

/// fmi2Status / fmi3Status values (the same numbers in both versions).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

impl Status {
    /// The numeric status.
    pub fn code(self) -> c_int {
        self as c_int
    }
}

/// One phase of a co-simulation state chart, as a bit so that masks can combine them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Phase(u32);

impl Phase {
    // Both versions.
    pub const START_AND_END: Phase = Phase(1 << 0);
    pub const INSTANTIATED: Phase = Phase(1 << 1);
    pub const INITIALIZATION_MODE: Phase = Phase(1 << 2);
    pub const TERMINATED: Phase = Phase(1 << 7);
    pub const ERROR: Phase = Phase(1 << 8);
    pub const FATAL: Phase = Phase(1 << 9);
    // FMI 2.0 only.
    pub const STEP_COMPLETE: Phase = Phase(1 << 3);
    pub const STEP_IN_PROGRESS: Phase = Phase(1 << 4);
    pub const STEP_FAILED: Phase = Phase(1 << 5);
    pub const STEP_CANCELED: Phase = Phase(1 << 6);
    // FMI 3.0 only.
    pub const CONFIGURATION_MODE: Phase = Phase(1 << 10);
    pub const EVENT_MODE: Phase = Phase(1 << 11);
    pub const STEP_MODE: Phase = Phase(1 << 12);
    pub const STEP_DISCARDED: Phase = Phase(1 << 13);

    const NAMES: [(Phase, &'static str); 14] = [
        (Phase::START_AND_END, "StartAndEnd"),
        (Phase::CONFIGURATION_MODE, "ConfigurationMode"),
        (Phase::INSTANTIATED, "Instantiated"),
        (Phase::INITIALIZATION_MODE, "InitializationMode"),
        (Phase::EVENT_MODE, "EventMode"),
        (Phase::STEP_MODE, "StepMode"),
        (Phase::STEP_DISCARDED, "StepDiscarded"),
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

    /// True before ExitInitializationMode succeeded (parameters may still be set).
    pub fn is_before_initialization_end(self) -> bool {
        self.intersects(
            Phase::INSTANTIATED
                .or(Phase::INITIALIZATION_MODE)
                .or(Phase::CONFIGURATION_MODE),
        )
    }
}

/// Where each function may be called: the co-simulation masks of Reference-FMUs'
/// `MASK_fmi2...` / `MASK_fmi3...`.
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

    /// FMI 2.0 co-simulation (standard section 4.2.4).
    pub mod fmi2 {
        use super::{any, Phase};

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

    /// FMI 3.0 co-simulation (standard section 4.2.1), without intermediate update and
    /// scheduled execution (the FMU offers neither).
    pub mod fmi3 {
        use super::{any, Phase};

        pub const SET_DEBUG_LOGGING: Phase = any(&[
            Phase::INSTANTIATED,
            Phase::CONFIGURATION_MODE,
            Phase::INITIALIZATION_MODE,
            Phase::EVENT_MODE,
            Phase::STEP_MODE,
            Phase::STEP_DISCARDED,
            Phase::TERMINATED,
            Phase::ERROR,
        ]);
        pub const ENTER_CONFIGURATION_MODE: Phase = Phase::INSTANTIATED;
        pub const EXIT_CONFIGURATION_MODE: Phase = Phase::CONFIGURATION_MODE;
        pub const ENTER_INITIALIZATION_MODE: Phase = Phase::INSTANTIATED;
        pub const EXIT_INITIALIZATION_MODE: Phase = Phase::INITIALIZATION_MODE;
        pub const ENTER_EVENT_MODE: Phase = Phase::STEP_MODE;
        pub const UPDATE_DISCRETE_STATES: Phase = Phase::EVENT_MODE;
        pub const ENTER_STEP_MODE: Phase = Phase::EVENT_MODE;
        pub const TERMINATE: Phase =
            any(&[Phase::EVENT_MODE, Phase::STEP_MODE, Phase::STEP_DISCARDED]);
        pub const RESET: Phase = any(&[
            Phase::INSTANTIATED,
            Phase::CONFIGURATION_MODE,
            Phase::INITIALIZATION_MODE,
            Phase::EVENT_MODE,
            Phase::STEP_MODE,
            Phase::STEP_DISCARDED,
            Phase::TERMINATED,
            Phase::ERROR,
        ]);
        /// Instantiated too: "Get variable start values as defined in modelDescription.xml"
        /// (FMI 3.0 section 2.3.3, modelica/fmi-standard#1278; FMI 2.0 did not allow it).
        pub const GET: Phase = any(&[
            Phase::INSTANTIATED,
            Phase::CONFIGURATION_MODE,
            Phase::INITIALIZATION_MODE,
            Phase::EVENT_MODE,
            Phase::STEP_MODE,
            Phase::STEP_DISCARDED,
            Phase::TERMINATED,
            Phase::ERROR,
        ]);
        pub const SET: Phase = any(&[
            Phase::INSTANTIATED,
            Phase::CONFIGURATION_MODE,
            Phase::INITIALIZATION_MODE,
            Phase::EVENT_MODE,
            Phase::STEP_MODE,
        ]);
        pub const FMU_STATE: Phase = RESET;
        pub const DEPENDENCIES: Phase = RESET;
        pub const INPUT_DERIVATIVES: Phase = any(&[
            Phase::INSTANTIATED,
            Phase::INITIALIZATION_MODE,
            Phase::STEP_MODE,
        ]);
        pub const OUTPUT_DERIVATIVES: Phase = any(&[
            Phase::STEP_MODE,
            Phase::STEP_DISCARDED,
            Phase::TERMINATED,
            Phase::ERROR,
        ]);
        pub const DIRECTIONAL_DERIVATIVE: Phase = any(&[
            Phase::INITIALIZATION_MODE,
            Phase::EVENT_MODE,
            Phase::STEP_MODE,
            Phase::STEP_DISCARDED,
            Phase::TERMINATED,
            Phase::ERROR,
        ]);
        /// Clock functions: the FMU has no clocks; they are errors wherever they are called.
        pub const CLOCKS: Phase = RESET;
        pub const DO_STEP: Phase = Phase::STEP_MODE;
    }
}

/// The masks and transitions of one FMI version.
struct Chart {
    set_debug_logging: Phase,
    enter_initialization_mode: Phase,
    exit_initialization_mode: Phase,
    terminate: Phase,
    reset: Phase,
    get: Phase,
    set: Phase,
    fmu_state: Phase,
    do_step: Phase,
    /// The phase after a successful ExitInitializationMode (without event mode).
    stepping: Phase,
}

impl Chart {
    fn of(version: FmiVersion) -> Chart {
        match version {
            FmiVersion::Fmi2 => Chart {
                set_debug_logging: mask::fmi2::SET_DEBUG_LOGGING,
                enter_initialization_mode: mask::fmi2::ENTER_INITIALIZATION_MODE,
                exit_initialization_mode: mask::fmi2::EXIT_INITIALIZATION_MODE,
                terminate: mask::fmi2::TERMINATE,
                reset: mask::fmi2::RESET,
                get: mask::fmi2::GET,
                set: mask::fmi2::SET,
                fmu_state: mask::fmi2::FMU_STATE,
                do_step: mask::fmi2::DO_STEP,
                stepping: Phase::STEP_COMPLETE,
            },
            FmiVersion::Fmi3 => Chart {
                set_debug_logging: mask::fmi3::SET_DEBUG_LOGGING,
                enter_initialization_mode: mask::fmi3::ENTER_INITIALIZATION_MODE,
                exit_initialization_mode: mask::fmi3::EXIT_INITIALIZATION_MODE,
                terminate: mask::fmi3::TERMINATE,
                reset: mask::fmi3::RESET,
                get: mask::fmi3::GET,
                set: mask::fmi3::SET,
                fmu_state: mask::fmi3::FMU_STATE,
                do_step: mask::fmi3::DO_STEP,
                stepping: Phase::STEP_MODE,
            },
        }
    }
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

/// The FMI 3 logger: `void logMessage(instanceEnvironment, status, category, message)`.
pub type Fmi3LoggerFunction =
    unsafe extern "C" fn(*mut c_void, c_int, *const c_char, *const c_char);

/// Where log messages go.
pub enum LogSink {
    /// The FMI 2 importer's callback and its component environment.
    Callback {
        function: LoggerFunction,
        environment: *mut c_void,
    },
    /// The FMI 3 importer's callback and its instance environment.
    Fmi3Callback {
        function: Fmi3LoggerFunction,
        environment: *mut c_void,
    },
    /// Kept in memory (Rust tests of this layer).
    Memory(Vec<(Status, &'static str, String)>),
    /// Dropped (an FMI 3 importer that passed no logMessage callback).
    Discard,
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

    /// SetDebugLogging: no names means every category. An unknown name changes no category
    /// (the names are all checked before any is switched).
    pub fn set_categories(&mut self, on: bool, names: &[&str]) -> Result<(), String> {
        if names.is_empty() {
            self.enabled = [on; 4];
            return Ok(());
        }
        let mut enabled = self.enabled;
        for name in names {
            let category = Category::from_name(name).ok_or_else(|| {
                let known: Vec<&str> = LOG_CATEGORIES.iter().map(|(n, _)| *n).collect();
                format!(
                    "unknown log category '{name}' (known: {})",
                    known.join(", ")
                )
            })?;
            enabled[category as usize] = on;
        }
        self.enabled = enabled;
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
            LogSink::Fmi3Callback {
                function,
                environment,
            } => {
                let category_name = c_string(category.name());
                let text = c_string(message);
                // SAFETY: `function` is the non-null logMessage callback the importer gave to
                // fmi3InstantiateCoSimulation (checked there) with the C signature of
                // fmi3LogMessageCallback; both strings are CStrings that outlive the call.
                unsafe {
                    function(
                        *environment,
                        status.code(),
                        category_name.as_ptr(),
                        text.as_ptr(),
                    );
                }
            }
            LogSink::Memory(records) => {
                records.push((status, category.name(), message.to_string()));
            }
            LogSink::Discard => {}
        }
    }

    /// Messages kept by a [`LogSink::Memory`] sink.
    pub fn records(&self) -> &[(Status, &'static str, String)] {
        match &self.sink {
            LogSink::Memory(records) => records,
            LogSink::Callback { .. } | LogSink::Fmi3Callback { .. } | LogSink::Discard => &[],
        }
    }
}

/// A CString of `text`, with interior NULs replaced (a message must never be lost to them).
fn c_string(text: &str) -> CString {
    CString::new(text.replace('\0', "\u{fffd}")).unwrap_or_default()
}

/// A time or duration in a message: plain decimals for everyday magnitudes, scientific
/// notation outside 1e-6..1e15 s (plain `Display` writes 1e300 with 301 digits).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Seconds(pub f64);

impl std::fmt::Display for Seconds {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let magnitude = self.0.abs();
        if magnitude != 0.0 && magnitude.is_finite() && !(1e-6..1e15).contains(&magnitude) {
            write!(f, "{:e}", self.0)
        } else {
            write!(f, "{}", self.0)
        }
    }
}

/// A failed access to one variable, naming it.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum AccessError {
    #[error("unknown value reference {0}")]
    UnknownValueReference(u32),
    #[error("variable '{name}' (value reference {vr}) is a {actual}: access it with {functions}")]
    WrongType {
        name: String,
        vr: u32,
        actual: &'static str,
        /// The functions that do access it, e.g. `fmi2GetReal/fmi2SetReal`.
        functions: String,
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
    /// A message for a Warning status (the step itself succeeded).
    pub warning: Option<String>,
    /// Events (control ticks) processed during the step, for the `logEvents` category.
    pub events: u64,
    /// The step ended before `t + h`, at [`Model::last_successful_time`] (FMI 3 early return).
    pub early_return: bool,
}

/// A co-simulation model behind the generic layer.
pub trait Model {
    /// Everything GetFMUState must capture (besides the call phase).
    type State: Clone + Serialize + DeserializeOwned;

    /// The GUID (FMI 3: instantiation token) of the model description this model implements.
    fn guid(&self) -> &str;
    /// The experiment's start time and, when the importer defined one, its stop time (no step
    /// may end past it: FMI 2.0 section 2.1.6, FMI 3.0 section 2.3.4).
    fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Result<(), String>;
    /// Checks the parameters and builds what the simulation needs.
    fn exit_initialization(&mut self) -> Result<(), String>;
    /// Advances from `current_time` by `step_size`; with `early_return_allowed` the model may
    /// stop earlier (reported in [`StepOutcome::early_return`]).
    fn do_step(
        &mut self,
        current_time: f64,
        step_size: f64,
        early_return_allowed: bool,
    ) -> Result<StepOutcome, String>;
    /// Time of the last successful communication point.
    fn last_successful_time(&self) -> f64;
    /// Back to the freshly instantiated state.
    fn reset(&mut self);

    /// Number of values of variable `vr` (its array length; 1 for scalars and unknown `vr`,
    /// whose access then reports the error).
    fn value_count(&self, vr: u32) -> usize;
    /// Element `element` of variable `vr` read with a function of family `access`, as a number
    /// (exact for every integer and Boolean the FMU has).
    fn get(&self, vr: u32, element: usize, access: Access) -> Result<f64, AccessError>;
    /// Writes element `element` of `vr`; `initialized` is false before ExitInitializationMode.
    fn set(
        &mut self,
        vr: u32,
        element: usize,
        access: Access,
        value: f64,
        initialized: bool,
    ) -> Result<(), AccessError>;
    /// Checks, without writing, that [`Model::set`] of the same arguments would succeed: a set
    /// call validates every value first and then writes them all, so a refused call changes
    /// nothing.
    fn check_set(
        &self,
        vr: u32,
        element: usize,
        access: Access,
        value: f64,
        initialized: bool,
    ) -> Result<(), AccessError>;
    /// Ok when `vr` may be set in FMI 3 Configuration Mode, which exists to set structural
    /// parameters and admits nothing else (FMI 3.0 section 3.2.2, as the Reference FMUs' state
    /// table has it); else the error naming the variable. An unknown `vr` is Ok here: its set
    /// call reports it.
    fn settable_in_configuration_mode(&self, vr: u32) -> Result<(), AccessError>;

    fn save_state(&self) -> Self::State;
    fn restore_state(&mut self, state: &Self::State) -> Result<(), String>;
}

const INSTANCE_MAGIC: u64 = 0x544d_465f_494e_5354; // "TMF_INST"
/// Format 2 added the checksum (format 1 states restored even when a digit was corrupted).
const SERIALIZATION_FORMAT: u32 = 2;

/// Saved states alive in this process (all instances), for leak tests.
static LIVE_SAVED_STATES: AtomicUsize = AtomicUsize::new(0);

/// Number of FMU states handed out and not yet freed, over all instances of the process.
pub fn live_saved_states() -> usize {
    LIVE_SAVED_STATES.load(Ordering::Relaxed)
}

/// A saved FMU state; the C handle is its address.
pub struct SavedState<S> {
    phase: Phase,
    model: S,
}

impl<S> SavedState<S> {
    fn new(phase: Phase, model: S) -> SavedState<S> {
        LIVE_SAVED_STATES.fetch_add(1, Ordering::Relaxed);
        SavedState { phase, model }
    }

    /// The handle the importer holds.
    fn handle(&self) -> usize {
        self as *const SavedState<S> as usize
    }
}

impl<S> Drop for SavedState<S> {
    fn drop(&mut self) {
        LIVE_SAVED_STATES.fetch_sub(1, Ordering::Relaxed);
    }
}

/// The serialized form: a versioned, GUID-tagged JSON document (the TMF state stores floats as
/// bit patterns, so the round trip is exact) with a checksum of its content: most of the state
/// is float bit patterns, of which every digit string is a valid value, so a corrupted blob
/// would otherwise restore silently with other thrust levels, impulses or counters.
#[derive(Serialize, Deserialize)]
struct SerializedState<S> {
    format: u32,
    guid: String,
    phase: u32,
    model: S,
    /// [`content_checksum`] of the fields above.
    checksum: u64,
}

/// What the checksum covers: every field of [`SerializedState`] but the checksum.
#[derive(Serialize)]
struct SerializedContent<'a, S> {
    format: u32,
    guid: &'a str,
    phase: u32,
    model: &'a S,
}

/// A blob as [`Instance::serialize_state`] writes it (the borrowed form of [`SerializedState`]).
#[derive(Serialize)]
struct SerializedDocument<'a, S> {
    #[serde(flatten)]
    content: SerializedContent<'a, S>,
    checksum: u64,
}

/// FNV-1a (64 bit) of the JSON of `content`. serde_json writes a value the same way every
/// time, so the content parsed back from a blob hashes as it did when it was written.
fn content_checksum<S: Serialize>(content: &SerializedContent<'_, S>) -> Result<u64, String> {
    let bytes = serde_json::to_vec(content).map_err(|e| e.to_string())?;
    Ok(bytes.iter().fold(0xcbf2_9ce4_8422_2325, |hash, &byte| {
        (hash ^ u64::from(byte)).wrapping_mul(0x0100_0000_01b3)
    }))
}

/// One FMU instance: version, phase, logger, model and the FMU states it handed out.
pub struct Instance<M: Model> {
    magic: u64,
    version: FmiVersion,
    chart: Chart,
    event_mode_used: bool,
    early_return_allowed: bool,
    phase: Phase,
    logger: Logger,
    model: M,
    states: Vec<Box<SavedState<M::State>>>,
}

impl<M: Model> Instance<M> {
    /// A new instance of `version` in phase Instantiated.
    pub fn new(model: M, logger: Logger, version: FmiVersion) -> Instance<M> {
        Instance {
            magic: INSTANCE_MAGIC,
            version,
            chart: Chart::of(version),
            event_mode_used: false,
            early_return_allowed: false,
            phase: Phase::INSTANTIATED,
            logger,
            model,
            states: Vec::new(),
        }
    }

    /// FMI 3 instantiation options: `eventModeUsed` (ExitInitializationMode then leads to Event
    /// Mode) and `earlyReturnAllowed` (doStep may stop at a valve edge).
    pub fn with_fmi3_options(mut self, event_mode_used: bool, early_return_allowed: bool) -> Self {
        self.event_mode_used = event_mode_used;
        self.early_return_allowed = early_return_allowed;
        self
    }

    /// True for a live instance created by this layer.
    pub fn is_valid(&self) -> bool {
        self.magic == INSTANCE_MAGIC
    }

    /// Marks the instance as freed.
    pub fn invalidate(&mut self) {
        self.magic = 0;
    }

    pub fn version(&self) -> FmiVersion {
        self.version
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

    /// FMU states handed out by this instance and not freed yet.
    pub fn live_states(&self) -> usize {
        self.states.len()
    }

    /// Logs an error of `function` and returns Error.
    pub fn error(&mut self, function: &str, message: &str) -> Status {
        self.logger
            .log(Status::Error, &format!("{function}: {message}"));
        Status::Error
    }

    /// Logs why `function` returns Discard and returns it.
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

    /// A function the FMU does not provide: Error with `reason`, after the phase check.
    pub fn unsupported(&mut self, function: &str, allowed: Phase, reason: &str) -> Status {
        match self.check_phase(function, allowed) {
            Ok(()) => self.error(function, &format!("not supported ({reason})")),
            Err(status) => status,
        }
    }

    /// Called after a panic was caught in an entry point: the instance can only be reset or
    /// freed from now on.
    pub fn panicked(&mut self, function: &str, message: &str) -> Status {
        self.phase = Phase::ERROR;
        self.error(function, &format!("internal error: {message}"))
    }

    pub fn set_debug_logging(&mut self, function: &str, on: bool, categories: &[&str]) -> Status {
        if let Err(status) = self.check_phase(function, self.chart.set_debug_logging) {
            return status;
        }
        match self.logger.set_categories(on, categories) {
            Ok(()) => Status::Ok,
            Err(message) => self.error(function, &message),
        }
    }

    /// fmi2SetupExperiment; `stop_time` is `Some` when stopTimeDefined.
    pub fn setup_experiment(
        &mut self,
        function: &str,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Status {
        if let Err(status) = self.check_phase(function, mask::fmi2::SETUP_EXPERIMENT) {
            return status;
        }
        match self.model.setup_experiment(start_time, stop_time) {
            Ok(()) => Status::Ok,
            Err(message) => self.error(function, &message),
        }
    }

    /// EnterInitializationMode; FMI 3 passes the start and (optional) stop time here (`Some`),
    /// FMI 2 passed them to fmi2SetupExperiment before (`None`).
    pub fn enter_initialization_mode(
        &mut self,
        function: &str,
        experiment: Option<(f64, Option<f64>)>,
    ) -> Status {
        if let Err(status) = self.check_phase(function, self.chart.enter_initialization_mode) {
            return status;
        }
        if let Some((start, stop)) = experiment {
            if let Err(message) = self.model.setup_experiment(start, stop) {
                return self.error(function, &message);
            }
        }
        self.phase = Phase::INITIALIZATION_MODE;
        Status::Ok
    }

    pub fn exit_initialization_mode(&mut self, function: &str) -> Status {
        if let Err(status) = self.check_phase(function, self.chart.exit_initialization_mode) {
            return status;
        }
        match self.model.exit_initialization() {
            Ok(()) => {
                self.phase = if self.event_mode_used {
                    Phase::EVENT_MODE
                } else {
                    self.chart.stepping
                };
                Status::Ok
            }
            Err(message) => {
                self.phase = Phase::ERROR;
                self.error(function, &message)
            }
        }
    }

    /// A transition of the FMI 3 chart that has no effect on the model (configuration, event
    /// and step mode): checks `allowed`, then moves to `to`.
    pub fn transition(&mut self, function: &str, allowed: Phase, to: Phase) -> Status {
        if let Err(status) = self.check_phase(function, allowed) {
            return status;
        }
        self.phase = to;
        Status::Ok
    }

    /// fmi3EnterEventMode (co-simulation with `eventModeUsed` only).
    pub fn enter_event_mode(&mut self, function: &str) -> Status {
        if let Err(status) = self.check_phase(function, mask::fmi3::ENTER_EVENT_MODE) {
            return status;
        }
        if !self.event_mode_used {
            return self.error(
                function,
                "the instance was created with eventModeUsed = false (fmi3InstantiateCoSimulation)",
            );
        }
        self.phase = Phase::EVENT_MODE;
        Status::Ok
    }

    /// Get or set calls of a type the FMU has no variable of: Ok for no value references, else
    /// the error for the first one (unknown, or of another type).
    pub fn reject_type(
        &mut self,
        function: &str,
        setting: bool,
        vrs: &[u32],
        access: Access,
    ) -> Status {
        let allowed = if setting {
            self.chart.set
        } else {
            self.chart.get
        };
        if let Err(status) = self.check_phase(function, allowed) {
            return status;
        }
        match vrs.first().map(|&vr| self.model.get(vr, 0, access)) {
            Some(Err(e)) => self.error(function, &e.to_string()),
            Some(Ok(_)) => self.error(function, "no variable of this type"),
            None => Status::Ok,
        }
    }

    pub fn terminate(&mut self, function: &str) -> Status {
        if let Err(status) = self.check_phase(function, self.chart.terminate) {
            return status;
        }
        self.phase = Phase::TERMINATED;
        Status::Ok
    }

    pub fn reset(&mut self, function: &str) -> Status {
        if let Err(status) = self.check_phase(function, self.chart.reset) {
            return status;
        }
        self.model.reset();
        self.phase = Phase::INSTANTIATED;
        Status::Ok
    }

    /// DoStep; the flag is true for an early return (at [`Model::last_successful_time`]).
    pub fn do_step(&mut self, function: &str, current_time: f64, step_size: f64) -> (Status, bool) {
        if let Err(status) = self.check_phase(function, self.chart.do_step) {
            return (status, false);
        }
        let early_return_allowed = self.early_return_allowed;
        match self
            .model
            .do_step(current_time, step_size, early_return_allowed)
        {
            Ok(outcome) => {
                if outcome.events > 0 && self.logger.is_enabled(Category::Events) {
                    let message = format!(
                        "{function}: t = {} s + {} s: {} control tick(s) processed{}",
                        Seconds(current_time),
                        Seconds(step_size),
                        outcome.events,
                        if outcome.early_return {
                            ", early return at a valve edge"
                        } else {
                            ""
                        }
                    );
                    self.logger.log(Status::Ok, &message);
                }
                let status = match outcome.warning {
                    Some(warning) => {
                        self.logger
                            .log(Status::Warning, &format!("{function}: {warning}"));
                        Status::Warning
                    }
                    None => Status::Ok,
                };
                (status, outcome.early_return)
            }
            Err(message) => {
                self.phase = Phase::ERROR;
                (self.error(function, &message), false)
            }
        }
    }

    /// Reads the values of `vrs` into `values` with `get(model, vr, element)`, element by
    /// element (an array contributes all its elements in order), stopping at the first
    /// failure. `values` must hold exactly as many values as the variables have.
    pub fn get_values<T>(
        &mut self,
        function: &str,
        vrs: &[u32],
        values: &mut [T],
        get: impl Fn(&M, u32, usize) -> Result<T, AccessError>,
    ) -> Status {
        if let Err(status) = self.check_phase(function, self.chart.get) {
            return status;
        }
        let mut index = 0;
        for &vr in vrs {
            for element in 0..self.model.value_count(vr) {
                let value = match get(&self.model, vr, element) {
                    Ok(value) => value,
                    Err(e) => return self.error(function, &e.to_string()),
                };
                match values.get_mut(index) {
                    Some(slot) => *slot = value,
                    None => return self.too_few_values(function, vrs, values.len()),
                }
                index += 1;
            }
        }
        self.check_value_count(function, index, values.len())
    }

    /// Writes `values` (converted by `convert`) to `vrs` with [`Model::set`] of family
    /// `access`, element by element. Every value is checked first ([`Model::check_set`]): a
    /// call refused for any of them writes none of them (no half-applied call).
    pub fn set_values<T: Copy>(
        &mut self,
        function: &str,
        vrs: &[u32],
        values: &[T],
        access: Access,
        convert: impl Fn(T) -> f64,
    ) -> Status {
        if let Err(status) = self.check_phase(function, self.chart.set) {
            return status;
        }
        // A wrong nValues is refused before anything is written.
        let needed: usize = vrs.iter().map(|&vr| self.model.value_count(vr)).sum();
        if values.len() < needed {
            return self.too_few_values(function, vrs, values.len());
        }
        if values.len() > needed {
            return self.check_value_count(function, needed, values.len());
        }
        let initialized = !self.phase.is_before_initialization_end();
        let configuring = self.phase == Phase::CONFIGURATION_MODE;
        let mut index = 0;
        for &vr in vrs {
            if configuring {
                if let Err(e) = self.model.settable_in_configuration_mode(vr) {
                    return self.error(function, &e.to_string());
                }
            }
            for element in 0..self.model.value_count(vr) {
                let value = convert(values[index]);
                if let Err(e) = self
                    .model
                    .check_set(vr, element, access, value, initialized)
                {
                    return self.error(function, &e.to_string());
                }
                index += 1;
            }
        }
        let mut index = 0;
        for &vr in vrs {
            for element in 0..self.model.value_count(vr) {
                let value = convert(values[index]);
                if let Err(e) = self.model.set(vr, element, access, value, initialized) {
                    return self.error(function, &e.to_string());
                }
                index += 1;
            }
        }
        Status::Ok
    }

    fn too_few_values(&mut self, function: &str, vrs: &[u32], given: usize) -> Status {
        let needed: usize = vrs.iter().map(|&vr| self.model.value_count(vr)).sum();
        let message = format!(
            "nValues = {given} is too small: the {} value reference(s) hold {needed} value(s)",
            vrs.len()
        );
        self.error(function, &message)
    }

    fn check_value_count(&mut self, function: &str, needed: usize, given: usize) -> Status {
        if needed == given {
            return Status::Ok;
        }
        let message = format!(
            "nValues = {given} does not match the {needed} value(s) of the value references"
        );
        self.error(function, &message)
    }

    /// The live state with handle `handle`, if this instance handed it out.
    fn state_position(&self, handle: usize) -> Option<usize> {
        self.states.iter().position(|s| s.handle() == handle)
    }

    fn unknown_state(&mut self, function: &str) -> Status {
        self.error(
            function,
            "FMUState is NULL or not a live state of this instance",
        )
    }

    /// GetFMUState: overwrites the live state `reuse` (a handle, 0 for none) or creates a new
    /// one; returns its handle.
    pub fn save_state(&mut self, function: &str, reuse: usize) -> Result<usize, Status> {
        self.check_phase(function, self.chart.fmu_state)?;
        let state = SavedState::new(self.phase, self.model.save_state());
        Ok(self.store_state(state, reuse))
    }

    /// Keeps `state`, in place of the live state `reuse` if there is one; returns its handle.
    fn store_state(&mut self, state: SavedState<M::State>, reuse: usize) -> usize {
        match self.state_position(reuse) {
            Some(position) => {
                *self.states[position] = state;
                reuse
            }
            None => {
                let boxed = Box::new(state);
                let handle = boxed.handle();
                self.states.push(boxed);
                handle
            }
        }
    }

    /// SetFMUState: the model state and the call phase of the live state `handle`.
    pub fn restore_state(&mut self, function: &str, handle: usize) -> Status {
        if let Err(status) = self.check_phase(function, self.chart.fmu_state) {
            return status;
        }
        let Some(position) = self.state_position(handle) else {
            return self.unknown_state(function);
        };
        let state = &self.states[position];
        let phase = state.phase;
        match self.model.restore_state(&state.model) {
            Ok(()) => {
                self.phase = phase;
                Status::Ok
            }
            Err(message) => self.error(function, &message),
        }
    }

    /// FreeFMUState of the live state `handle` (0: nothing to free).
    pub fn free_state(&mut self, function: &str, handle: usize) -> Status {
        if let Err(status) = self.check_phase(function, self.chart.fmu_state) {
            return status;
        }
        if handle == 0 {
            return Status::Ok;
        }
        match self.state_position(handle) {
            Some(position) => {
                self.states.swap_remove(position);
                Status::Ok
            }
            None => self.unknown_state(function),
        }
    }

    /// The bytes of SerializeFMUState for the live state `handle`.
    pub fn serialize_state(&mut self, function: &str, handle: usize) -> Result<Vec<u8>, Status> {
        self.check_phase(function, self.chart.fmu_state)?;
        let Some(position) = self.state_position(handle) else {
            return Err(self.unknown_state(function));
        };
        let state = &self.states[position];
        let content = SerializedContent {
            format: SERIALIZATION_FORMAT,
            guid: self.model.guid(),
            phase: state.phase.bits(),
            model: &state.model,
        };
        let bytes = content_checksum(&content).and_then(|checksum| {
            let document = SerializedDocument { content, checksum };
            serde_json::to_vec(&document).map_err(|e| e.to_string())
        });
        bytes.map_err(|e| self.error(function, &format!("cannot serialize the FMU state: {e}")))
    }

    /// DeserializeFMUState: parses and checks bytes from [`Instance::serialize_state`] into
    /// the live state `reuse` or a new one; returns its handle.
    pub fn deserialize_state(
        &mut self,
        function: &str,
        bytes: &[u8],
        reuse: usize,
    ) -> Result<usize, Status> {
        self.check_phase(function, self.chart.fmu_state)?;
        let document: SerializedState<M::State> = serde_json::from_slice(bytes).map_err(|e| {
            self.error(
                function,
                &format!("not a serialized state of this FMU: {e}"),
            )
        })?;
        if document.format != SERIALIZATION_FORMAT {
            let message = format!(
                "serialized state has format {}, this FMU reads format {SERIALIZATION_FORMAT}",
                document.format
            );
            return Err(self.error(function, &message));
        }
        if document.guid != self.model.guid() {
            let message = format!(
                "serialized state belongs to the FMU with GUID {}, this one has GUID {}",
                document.guid,
                self.model.guid()
            );
            return Err(self.error(function, &message));
        }
        let content = SerializedContent {
            format: document.format,
            guid: &document.guid,
            phase: document.phase,
            model: &document.model,
        };
        match content_checksum(&content) {
            Ok(checksum) if checksum == document.checksum => {}
            Ok(checksum) => {
                let message = format!(
                    "the serialized state is corrupted: its checksum {:#018x} does not match its content ({checksum:#018x})",
                    document.checksum
                );
                return Err(self.error(function, &message));
            }
            Err(e) => {
                return Err(self.error(function, &format!("cannot check the state: {e}")));
            }
        }
        let Some(phase) = Phase::from_bits(document.phase).filter(|p| self.chart_has(*p)) else {
            let message = format!("invalid phase {} in state", document.phase);
            return Err(self.error(function, &message));
        };
        if phase == Phase::EVENT_MODE && !self.event_mode_used {
            return Err(self.error(
                function,
                "the state was saved in Event Mode, but this instance was created with eventModeUsed = false (fmi3InstantiateCoSimulation) and never is in Event Mode",
            ));
        }
        Ok(self.store_state(SavedState::new(phase, document.model), reuse))
    }

    /// True for a phase of this instance's state chart.
    fn chart_has(&self, phase: Phase) -> bool {
        phase.intersects(self.chart.fmu_state)
    }

    /// fmi2GetRealStatus(fmi2LastSuccessfulTime).
    pub fn last_successful_time(&mut self, function: &str) -> Result<f64, Status> {
        self.check_phase(function, mask::fmi2::GET_STATUS)?;
        Ok(self.model.last_successful_time())
    }

    /// The last successful time without a phase check (fmi3DoStep's output argument).
    pub fn model_time(&self) -> f64 {
        self.model.last_successful_time()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A model with one Real parameter (vr 0), one Real input (vr 1), one Real output (vr 2)
    /// that integrates the input over time, and a Real array output of two elements (vr 3:
    /// the output and twice the output).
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
        fn setup_experiment(&mut self, start_time: f64, _: Option<f64>) -> Result<(), String> {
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
        fn do_step(&mut self, t: f64, h: f64, early: bool) -> Result<StepOutcome, String> {
            let h = if early { h / 2.0 } else { h };
            self.output += self.gain * self.input * h;
            self.time = t + h;
            Ok(StepOutcome {
                warning: self.input.is_nan().then(|| "NaN input".to_string()),
                events: 1,
                early_return: early,
            })
        }
        fn last_successful_time(&self) -> f64 {
            self.time
        }
        fn reset(&mut self) {
            *self = Integrator::default();
        }
        fn value_count(&self, vr: u32) -> usize {
            if vr == 3 {
                2
            } else {
                1
            }
        }
        fn get(&self, vr: u32, k: usize, access: Access) -> Result<f64, AccessError> {
            if access != Access::Float64 {
                return Err(AccessError::UnknownValueReference(vr));
            }
            match vr {
                0 => Ok(self.gain),
                1 => Ok(self.input),
                2 => Ok(self.output),
                3 => Ok(self.output * (k + 1) as f64),
                _ => Err(AccessError::UnknownValueReference(vr)),
            }
        }
        fn set(
            &mut self,
            vr: u32,
            _: usize,
            _: Access,
            value: f64,
            initialized: bool,
        ) -> Result<(), AccessError> {
            match (vr, initialized) {
                (0, false) => self.gain = value,
                (1, _) => self.input = value,
                (0 | 2 | 3, _) => {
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
        fn check_set(
            &self,
            vr: u32,
            _: usize,
            _: Access,
            _: f64,
            initialized: bool,
        ) -> Result<(), AccessError> {
            match (vr, initialized) {
                (0, false) | (1, _) => Ok(()),
                (0 | 2 | 3, _) => Err(AccessError::NotSettable {
                    name: format!("v{vr}"),
                    vr,
                    reason: "no",
                }),
                _ => Err(AccessError::UnknownValueReference(vr)),
            }
        }
        fn settable_in_configuration_mode(&self, vr: u32) -> Result<(), AccessError> {
            Err(AccessError::NotSettable {
                name: format!("v{vr}"),
                vr,
                reason: "not a structural parameter",
            })
        }
        fn save_state(&self) -> Self::State {
            (self.gain, self.input, self.output, self.time)
        }
        fn restore_state(&mut self, s: &Self::State) -> Result<(), String> {
            (self.gain, self.input, self.output, self.time) = *s;
            Ok(())
        }
    }

    fn get_real(m: &Integrator, vr: u32, k: usize) -> Result<f64, AccessError> {
        m.get(vr, k, Access::Float64)
    }

    fn instance_of(version: FmiVersion) -> Instance<Integrator> {
        Instance::new(
            Integrator::default(),
            Logger::new(LogSink::Memory(Vec::new()), "test", false),
            version,
        )
    }

    fn instance() -> Instance<Integrator> {
        instance_of(FmiVersion::Fmi2)
    }

    fn initialized() -> Instance<Integrator> {
        let mut i = instance();
        assert_eq!(
            i.set_values("fmi2SetReal", &[0], &[2.0], Access::Float64, |v| v),
            Status::Ok
        );
        assert_eq!(
            i.enter_initialization_mode("fmi2EnterInitializationMode", None),
            Status::Ok
        );
        assert_eq!(
            i.exit_initialization_mode("fmi2ExitInitializationMode"),
            Status::Ok
        );
        i
    }

    #[test]
    fn times_in_messages_stay_short_at_any_magnitude() {
        assert_eq!(Seconds(0.3).to_string(), "0.3");
        assert_eq!(Seconds(0.0).to_string(), "0");
        assert_eq!(Seconds(-1e9).to_string(), "-1000000000");
        assert_eq!(Seconds(1e300).to_string(), "1e300");
        assert_eq!(Seconds(1e-300).to_string(), "1e-300");
        assert_eq!(Seconds(f64::NAN).to_string(), "NaN");
    }

    #[test]
    fn calls_out_of_sequence_are_rejected_and_logged() {
        let mut i = instance();
        assert_eq!(i.do_step("fmi2DoStep", 0.0, 1.0).0, Status::Error);
        assert_eq!(
            i.exit_initialization_mode("fmi2ExitInitializationMode"),
            Status::Error
        );
        assert_eq!(i.terminate("fmi2Terminate"), Status::Error);
        let mut v = [0.0];
        assert_eq!(
            i.get_values("fmi2GetReal", &[2], &mut v, get_real),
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
        assert_eq!(
            i.setup_experiment("fmi2SetupExperiment", 0.0, None),
            Status::Error
        );
        assert_eq!(
            i.enter_initialization_mode("fmi2EnterInitializationMode", None),
            Status::Error
        );
        assert_eq!(i.terminate("fmi2Terminate"), Status::Ok);
        assert_eq!(i.do_step("fmi2DoStep", 0.0, 1.0).0, Status::Error);
        assert_eq!(
            i.get_values("fmi2GetReal", &[2], &mut v, get_real),
            Status::Ok
        );
    }

    #[test]
    fn the_fmi3_chart_has_step_mode_event_mode_and_configuration_mode() {
        let mut i = instance_of(FmiVersion::Fmi3).with_fmi3_options(true, true);
        let configure = |i: &mut Instance<Integrator>, f, allowed, to| i.transition(f, allowed, to);
        assert_eq!(
            configure(
                &mut i,
                "fmi3EnterConfigurationMode",
                mask::fmi3::ENTER_CONFIGURATION_MODE,
                Phase::CONFIGURATION_MODE
            ),
            Status::Ok
        );
        assert_eq!(
            i.enter_initialization_mode("fmi3EnterInitializationMode", Some((1.0, None))),
            Status::Error
        );
        let message = &i.logger().records()[0].2;
        assert!(
            message.contains("not allowed in state ConfigurationMode (allowed in: Instantiated)"),
            "{message}"
        );
        assert_eq!(
            configure(
                &mut i,
                "fmi3ExitConfigurationMode",
                mask::fmi3::EXIT_CONFIGURATION_MODE,
                Phase::INSTANTIATED
            ),
            Status::Ok
        );
        assert_eq!(
            i.enter_initialization_mode("fmi3EnterInitializationMode", Some((1.0, None))),
            Status::Ok
        );
        assert_eq!(
            i.model().time,
            1.0,
            "the start time of fmi3EnterInitializationMode"
        );
        assert_eq!(
            i.exit_initialization_mode("fmi3ExitInitializationMode"),
            Status::Ok
        );
        assert_eq!(i.phase(), Phase::EVENT_MODE, "eventModeUsed");
        assert_eq!(i.do_step("fmi3DoStep", 1.0, 1.0).0, Status::Error);
        assert!(i.logger().records()[1].2.contains("allowed in: StepMode"));
        assert_eq!(
            configure(
                &mut i,
                "fmi3EnterStepMode",
                mask::fmi3::ENTER_STEP_MODE,
                Phase::STEP_MODE
            ),
            Status::Ok
        );
        assert_eq!(
            i.do_step("fmi3DoStep", 1.0, 1.0),
            (Status::Ok, true),
            "earlyReturnAllowed"
        );
        assert_eq!(i.terminate("fmi3Terminate"), Status::Ok);
        assert_eq!(i.reset("fmi3Reset"), Status::Ok);
        assert_eq!(i.phase(), Phase::INSTANTIATED);
    }

    #[test]
    fn fmi3_reads_values_in_instantiated_and_fmi2_does_not() {
        let mut v = [f64::NAN];
        let mut fmi3 = instance_of(FmiVersion::Fmi3);
        assert_eq!(
            fmi3.set_values("fmi3SetFloat64", &[0], &[2.5], Access::Float64, |v| v),
            Status::Ok
        );
        assert_eq!(
            fmi3.get_values("fmi3GetFloat64", &[0], &mut v, get_real),
            Status::Ok
        );
        assert_eq!(v, [2.5]);
        let mut fmi2 = instance();
        assert_eq!(
            fmi2.get_values("fmi2GetReal", &[0], &mut v, get_real),
            Status::Error
        );
    }

    #[test]
    fn arrays_contribute_all_their_elements_and_counts_must_match() {
        let mut i = initialized();
        i.set_values("fmi2SetReal", &[1], &[1.0], Access::Float64, |v| v);
        i.do_step("fmi2DoStep", 0.0, 1.0);
        let mut four = [0.0; 4];
        assert_eq!(
            i.get_values("fmi3GetFloat64", &[2, 3, 1], &mut four, get_real),
            Status::Ok
        );
        assert_eq!(four, [2.0, 2.0, 4.0, 1.0]);
        let mut three = [0.0; 3];
        assert_eq!(
            i.get_values("fmi3GetFloat64", &[2, 3, 1], &mut three, get_real),
            Status::Error
        );
        let mut five = [0.0; 5];
        assert_eq!(
            i.get_values("fmi3GetFloat64", &[2, 3, 1], &mut five, get_real),
            Status::Error
        );
        let records = i.logger().records();
        assert!(
            records[0]
                .2
                .contains("nValues = 3 is too small: the 3 value reference(s) hold 4"),
            "{}",
            records[0].2
        );
        assert!(
            records[1]
                .2
                .contains("nValues = 5 does not match the 4 value(s)"),
            "{}",
            records[1].2
        );
    }

    #[test]
    fn parameters_are_settable_only_before_initialization_ends() {
        let mut i = initialized();
        assert_eq!(
            i.set_values("fmi2SetReal", &[1], &[1.0], Access::Float64, |v| v),
            Status::Ok
        );
        assert_eq!(
            i.set_values("fmi2SetReal", &[0], &[1.0], Access::Float64, |v| v),
            Status::Error
        );
        assert_eq!(
            i.set_values("fmi2SetReal", &[9], &[1.0], Access::Float64, |v| v),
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
    fn a_set_call_refused_for_one_variable_writes_none() {
        let mut i = initialized();
        assert_eq!(
            i.set_values("fmi2SetReal", &[1, 0], &[7.0, 1.0], Access::Float64, |v| v),
            Status::Error,
            "the parameter is fixed after initialization"
        );
        assert_eq!(i.model().input, 0.0, "the input before it was not written");
        assert_eq!(
            i.set_values("fmi2SetReal", &[1, 1], &[7.0, 8.0], Access::Float64, |v| v),
            Status::Ok
        );
        assert_eq!(i.model().input, 8.0);
    }

    #[test]
    fn set_debug_logging_with_an_unknown_category_changes_no_category() {
        let mut i = initialized();
        assert!(!i.logger().is_enabled(Category::Events));
        assert_eq!(
            i.set_debug_logging("fmi2SetDebugLogging", true, &["logEvents", "logNothing"]),
            Status::Error
        );
        assert!(
            !i.logger().is_enabled(Category::Events),
            "the known category before the unknown one stays off"
        );
        assert!(i.logger().records()[0].2.contains("'logNothing'"));
    }

    #[test]
    fn failed_initialization_leaves_only_reset() {
        let mut i = instance();
        i.model.fail_init = true;
        i.enter_initialization_mode("fmi2EnterInitializationMode", None);
        assert_eq!(
            i.exit_initialization_mode("fmi2ExitInitializationMode"),
            Status::Error
        );
        assert_eq!(i.phase(), Phase::ERROR);
        assert!(i.logger().records()[0].2.contains("gain = 0"));
        assert_eq!(i.do_step("fmi2DoStep", 0.0, 1.0).0, Status::Error);
        assert_eq!(i.reset("fmi2Reset"), Status::Ok);
        assert_eq!(i.phase(), Phase::INSTANTIATED);
    }

    #[test]
    fn warnings_pass_and_events_need_their_category() {
        let mut i = initialized();
        i.set_values("fmi2SetReal", &[1], &[f64::NAN], Access::Float64, |v| v);
        assert_eq!(i.do_step("fmi2DoStep", 0.0, 1.0).0, Status::Warning);
        assert_eq!(i.phase(), Phase::STEP_COMPLETE, "the simulation continues");
        assert_eq!(i.logger().records().len(), 1, "events are off by default");
        assert_eq!(
            i.set_debug_logging("fmi2SetDebugLogging", true, &["logEvents"]),
            Status::Ok
        );
        assert_eq!(
            i.set_debug_logging("fmi2SetDebugLogging", true, &["logNothing"]),
            Status::Error
        );
        i.set_values("fmi2SetReal", &[1], &[1.0], Access::Float64, |v| v);
        assert_eq!(i.do_step("fmi2DoStep", 1.0, 1.0).0, Status::Ok);
        let records = i.logger().records();
        assert_eq!(records[2].1, "logEvents", "{records:?}");
        assert_eq!(
            i.set_debug_logging("fmi2SetDebugLogging", false, &[]),
            Status::Ok
        );
        i.do_step("fmi2DoStep", 2.0, 1.0);
        assert_eq!(i.logger().records().len(), 3, "all categories off");
    }

    #[test]
    fn a_serialized_state_with_a_changed_value_is_refused_as_corrupted() {
        let mut i = initialized();
        i.set_values("fmi2SetReal", &[1], &[1.5], Access::Float64, |v| v);
        i.do_step("fmi2DoStep", 0.0, 1.0);
        let saved = i.save_state("fmi2GetFMUstate", 0).unwrap();
        let text =
            String::from_utf8(i.serialize_state("fmi2SerializeFMUstate", saved).unwrap()).unwrap();
        // The output 3.0 is the tuple's third element: change it to 4.0, a valid number.
        let corrupted = text.replacen("3.0", "4.0", 1);
        assert_ne!(corrupted, text);
        let mut other = instance();
        assert!(other
            .deserialize_state("fmi2DeSerializeFMUstate", corrupted.as_bytes(), 0)
            .is_err());
        let message = &other.logger().records()[0].2;
        assert!(
            message.starts_with("fmi2DeSerializeFMUstate: the serialized state is corrupted"),
            "{message}"
        );
        assert_eq!(other.live_states(), 0);
        let restored = other
            .deserialize_state("fmi2DeSerializeFMUstate", text.as_bytes(), 0)
            .unwrap();
        assert_eq!(other.restore_state("fmi2SetFMUstate", restored), Status::Ok);
        assert_eq!(other.model().output, 3.0);
    }

    #[test]
    fn saved_states_restore_serialize_and_belong_to_their_instance() {
        let mut i = initialized();
        i.set_values("fmi2SetReal", &[1], &[1.5], Access::Float64, |v| v);
        i.do_step("fmi2DoStep", 0.0, 1.0);
        let saved = i.save_state("fmi2GetFMUstate", 0).unwrap();
        i.do_step("fmi2DoStep", 1.0, 1.0);
        assert_eq!(i.model().output, 6.0);
        assert_eq!(i.restore_state("fmi2SetFMUstate", saved), Status::Ok);
        assert_eq!(i.model().output, 3.0);
        assert_eq!(
            i.save_state("fmi2GetFMUstate", saved),
            Ok(saved),
            "reused in place"
        );
        assert_eq!(i.live_states(), 1);
        let bytes = i.serialize_state("fmi2SerializeFMUstate", saved).unwrap();
        let mut other = instance();
        assert_eq!(
            other.restore_state("fmi2SetFMUstate", saved),
            Status::Error,
            "not its state"
        );
        let restored = other
            .deserialize_state("fmi2DeSerializeFMUstate", &bytes, 0)
            .unwrap();
        assert_eq!(other.restore_state("fmi2SetFMUstate", restored), Status::Ok);
        assert_eq!(other.phase(), Phase::STEP_COMPLETE);
        assert_eq!(other.model().output, 3.0);
        assert!(other
            .deserialize_state("fmi2DeSerializeFMUstate", b"{}", 0)
            .is_err());
        let foreign = String::from_utf8(bytes)
            .unwrap()
            .replace("{test}", "{other}");
        assert!(other
            .deserialize_state("fmi2DeSerializeFMUstate", foreign.as_bytes(), 0)
            .is_err());
        assert!(other.logger().records()[2].2.contains("GUID"));
        let mut fmi3 = instance_of(FmiVersion::Fmi3);
        let fmi2_bytes = i.serialize_state("fmi2SerializeFMUstate", saved).unwrap();
        assert!(
            fmi3.deserialize_state("fmi3DeserializeFMUState", &fmi2_bytes, 0)
                .is_err(),
            "an FMI 2 phase is no phase of the FMI 3 chart"
        );
        assert_eq!(i.free_state("fmi2FreeFMUstate", saved), Status::Ok);
        assert_eq!(
            i.free_state("fmi2FreeFMUstate", saved),
            Status::Error,
            "freed twice"
        );
        assert_eq!(i.live_states(), 0);
    }
}
