//! FMI 2.0 and FMI 3.0 co-simulation FMUs of the TMF (modelIdentifier `tmf`), from one core.
//!
//! - [`variables`]: the one variable table (value references, names, types, units, starts) for
//!   both versions: per-thruster quantities are `thruster[i].x` scalars in FMI 2 and arrays of
//!   dimension `n_thrusters` in FMI 3, every other variable is the same in both;
//! - [`model_description`]: `modelDescription.xml` of either version (and FMI 3's
//!   `terminalsAndIcons.xml`) and the GUID / instantiation token, generated from that table;
//! - [`instance`]: the generic FMI layer (bit-mask state machine of both co-simulation state
//!   charts, logging, value access loops, FMU states owned by their instance), independent of
//!   the TMF;
//! - [`model`]: the TMF pipeline ([`crate::tmf::Tmf`]) behind that layer, with early return at
//!   valve edges;
//! - [`fmi2`], [`fmi3`]: the thin C ABIs (34 `fmi2*` and the `fmi3*` co-simulation functions);
//!   both live in the same cdylib, so one binary serves both FMUs; [`ffi`] holds what they
//!   share (pointer checks, panic barrier). These three are the only `unsafe` code of the crate;
//! - [`resource`]: decoding of the resource location (an FMI 2 URI or an FMI 3 path);
//! - [`package`]: writing the `.fmu` archive (used by `tmf fmu`).
//!
//! # Timing of the outputs
//!
//! Control ticks `k` lie at `t_start + k / f_ctrl`; each control interval holds `n_disc` PWM
//! slots of `1 / f_pwm` (thesis eq. 2.52). A tick is processed when a step starts from it or
//! crosses it, with the inputs held since the last `fmi2Set*`/`fmi3Set*` (zero-order hold):
//!
//! ```text
//!  tick k                                            tick k+1
//!    |  slot 0 | slot 1 | ...              | slot n_disc-1 |
//!    |________ ######## ######## __________|_______________|     valve of thruster i
//!    ^ inputs sampled, allocation, plan     (centred pulse of whole slots, PWM)
//!         |<-- h -->|<------ h ------>|<h>|
//!        t0        t1                t2  t3                      communication points
//! ```
//!
//! After `DoStep(t1, h)` (so at `t2`):
//! - `on`, `thrust`, `n_on` describe the valves in the last slot segment before `t2`;
//! - `impulse`, `fuel`, `valve_openings` are cumulative and exact for any `t2`
//!   (whole slots plus the fraction of the current one), so
//!   `impulse(t2) - impulse(t1)` is what the valves delivered during the step;
//! - `applied_*` is that impulse as a mean body-frame wrench over `[t1, t2]`;
//! - `assigned`, `planned_*`, `status`, `solve_time_us` belong to the interval of tick `k`.
//!
//! # Early return (FMI 3)
//!
//! With `earlyReturnAllowed`, an `fmi3DoStep` that would cross a valve edge (a slot boundary at
//! which any valve opens, closes or changes level) stops exactly there: `earlyReturn = true`,
//! `lastSuccessfulTime` = the edge. Between two communication points the thrust of every
//! thruster is then constant, so a plant can integrate it exactly. An edge on a control tick is
//! found by processing that tick with the inputs held during the step (as a step crossing it
//! would); inputs set after such a return take effect from the next tick. Without
//! `earlyReturnAllowed` every step behaves as in FMI 2.

pub mod ffi;
pub mod fmi2;
pub mod fmi3;
pub mod instance;
pub mod model;
pub mod model_description;
pub mod package;
pub mod resource;
pub mod variables;

use serde::{Deserialize, Serialize};
use std::ffi::CStr;
use std::fmt;

/// The FMI model identifier: the binary is `binaries/<platform>/tmf.so`.
pub const MODEL_IDENTIFIER: &str = "tmf";

/// `fmi2TypesPlatform` of the standard headers.
pub const TYPES_PLATFORM: &CStr = c"default";

/// The FMI version of an FMU: which ABI, state chart, variable layout and description it has.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
pub enum FmiVersion {
    /// FMI 2.0 co-simulation (the default).
    #[default]
    Fmi2,
    /// FMI 3.0 co-simulation with arrays, early return and terminals.
    Fmi3,
}

impl FmiVersion {
    /// The `fmiVersion` attribute and the string `fmiXGetVersion` returns.
    pub fn version_string(self) -> &'static CStr {
        match self {
            FmiVersion::Fmi2 => c"2.0",
            FmiVersion::Fmi3 => c"3.0",
        }
    }

    /// The prefix of the C functions (`fmi2`, `fmi3`).
    pub fn prefix(self) -> &'static str {
        match self {
            FmiVersion::Fmi2 => "fmi2",
            FmiVersion::Fmi3 => "fmi3",
        }
    }

    /// The major version number (2 or 3), as `tmf fmu --fmi-version` takes it.
    pub fn major(self) -> u32 {
        match self {
            FmiVersion::Fmi2 => 2,
            FmiVersion::Fmi3 => 3,
        }
    }

    /// The version for a major number, if tmf exports it.
    pub fn from_major(major: u32) -> Option<FmiVersion> {
        match major {
            2 => Some(FmiVersion::Fmi2),
            3 => Some(FmiVersion::Fmi3),
            _ => None,
        }
    }
}

impl fmt::Display for FmiVersion {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "FMI {}.0", self.major())
    }
}

/// How the `allocator` and `modulator` parameters are declared (`tmf fmu --enumerations`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum EnumerationStyle {
    /// As Enumeration variables with their item lists as type definitions (the default).
    #[default]
    Enumeration,
    /// As Integer (FMI 2) / Int32 (FMI 3) parameters with `min`/`max` and the items listed in
    /// the description, for importers that ignore enumerations (libcosim).
    Integer,
}

impl EnumerationStyle {
    /// The option's value on the command line.
    pub fn name(self) -> &'static str {
        match self {
            EnumerationStyle::Enumeration => "enumeration",
            EnumerationStyle::Integer => "integer",
        }
    }
}

/// Everything besides the layout that shapes the interface of an FMU (written to
/// `resources/interface.json`, so that the binary rebuilds the same description at
/// instantiation and checks the GUID against it).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct ExportOptions {
    pub enumerations: EnumerationStyle,
}
