//! FMI 2.0 co-simulation FMU of the TMF (modelIdentifier `tmf`).
//!
//! - [`variables`]: the one variable table (value references, names, types, units, starts);
//! - [`model_description`]: `modelDescription.xml` and the GUID, generated from that table;
//! - [`instance`]: the generic FMI layer (call-sequence state machine, logging, value access
//!   loops, FMU states), independent of the TMF;
//! - [`model`]: the TMF pipeline ([`crate::tmf::Tmf`]) behind that layer;
//! - [`ffi`]: the 34 exported C functions (the only `unsafe` code of the crate);
//! - [`resource`]: decoding of the `fmuResourceLocation` URI;
//! - [`package`]: writing the `.fmu` archive (used by `tmf fmu`).
//!
//! # Timing of the outputs
//!
//! Control ticks `k` lie at `t_start + k / f_ctrl`; each control interval holds `n_disc` PWM
//! slots of `1 / f_pwm` (thesis eq. 2.52). A tick is processed when a step starts from it or
//! crosses it, with the inputs held since the last `fmi2Set*` (zero-order hold):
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
//! After `fmi2DoStep(t1, h)` (so at `t2`):
//! - `on`, `thrust`, `n_on` describe the valves in the last slot segment before `t2`;
//! - `impulse`, `fuel`, `valve_openings` are cumulative and exact for any `t2`
//!   (whole slots plus the fraction of the current one), so
//!   `impulse(t2) - impulse(t1)` is what the valves delivered during the step;
//! - `applied_*` is that impulse as a mean body-frame wrench over `[t1, t2]`;
//! - `assigned`, `planned_*`, `status`, `solve_time_us` belong to the interval of tick `k`.

pub mod ffi;
pub mod instance;
pub mod model;
pub mod model_description;
pub mod package;
pub mod resource;
pub mod variables;

use std::ffi::CStr;

/// The FMI model identifier: the binary is `binaries/linux64/tmf.so`.
pub const MODEL_IDENTIFIER: &str = "tmf";

/// `fmi2TypesPlatform` of the standard headers.
pub const TYPES_PLATFORM: &CStr = c"default";

/// `fmi2Version`.
pub const VERSION: &CStr = c"2.0";
