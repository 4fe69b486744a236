//! # tmf — spacecraft Thruster Management Function
//!
//! Turns 6-D wrench commands (force + torque, body frame) into on/off pulses of n thrusters,
//! following F. Schmucker's thesis (TUM 2020, chapter 2) and the Basilisk `thrForceMapping` memo:
//!
//! 1. [`geometry`]: map the command from body to thruster-geometry frame (adjoint, eq. 2.4);
//! 2. [`alloc`]: allocate continuous thrusts `0 <= u_i <= u_max` (pseudoinverse variants, LP,
//!    MILP and QP formulations of section 2.3) with dead-zone handling (`u_dead`, eq. 2.50);
//! 3. [`modulate`]: modulate into valve pulses (bang-bang, PWM, PWPF, sigma-delta, section 2.4);
//! 4. [`tmf`]: the pipeline with integer tick counting, fuel and applied-wrench bookkeeping.
//!
//! The [`fmi`] module wraps the pipeline as an FMI 2.0 co-simulation FMU; [`analysis`] computes the
//! configuration quality measures of chapter 3 with the same solvers.

pub mod alloc;
pub mod analysis;
pub mod config;
pub mod fmi;
pub mod geometry;
pub mod metrics;
pub mod modulate;
pub mod settings;
pub mod solver;
pub mod sweep;
pub mod tmf;

pub use alloc::{AllocStatus, Allocation, Allocator, Method};
pub use config::{ConfigError, Layout};
pub use geometry::{Geometry, Wrench};
pub use modulate::{Modulator, ModulatorKind, SlotPlan};
pub use settings::{SettingsError, TmfSettings};
pub use tmf::{Outputs, Tmf};
