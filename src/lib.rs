//! # tmf — spacecraft Thruster Management Function
//!
//! Turns 6-D wrench commands (force + torque, body frame) into on/off pulses of n thrusters,
//! following F. Schmucker's thesis (TUM 2020, chapter 2) and the Basilisk `thrForceMapping` memo:
//!
//! 1. [`geometry`]: the allocation matrix in the command frame: geometry-frame thruster columns
//!    mapped to the body frame (adjoint, eq. 2.4), torques about the centre of mass;
//! 2. [`alloc`]: allocate continuous thrusts `0 <= u_i <= u_max` (pseudoinverse variants, LP,
//!    MILP and QP formulations of section 2.3) with dead-zone handling (`u_dead`, eq. 2.50);
//! 3. [`modulate`]: modulate into valve pulses (bang-bang, PWM, PWPF, sigma-delta, section 2.4);
//! 4. [`tmf`]: the pipeline with integer tick counting, fuel and applied-wrench bookkeeping.
//!
//! The [`fmi`] module wraps the pipeline as an FMI 2.0 and FMI 3.0 co-simulation FMU; [`analysis`] computes the
//! configuration quality measures of chapter 3 with the same solvers.
//!
//! ```
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! use tmf::{Geometry, Method, Tmf, TmfSettings, Wrench};
//!
//! let geometry = Geometry::load("ref24")?; // or the path of a layout JSON file
//! let settings = TmfSettings { method: Method::Lp, ..TmfSettings::default() };
//! let mut tmf = Tmf::new(geometry, settings)?;
//! tmf.set_command(&Wrench::new(2.0, 0.0, 0.0, 0.0, 0.5, 0.0)); // body frame, held
//! tmf.advance_to(0.3)?; // one control interval of 1/f_ctrl = 0.3 s
//! let out = tmf.outputs();
//! assert!((out.applied[0] - 2.0).abs() < 0.1); // the mean force delivered over the step
//! # Ok(())
//! # }
//! ```

pub mod alloc;
pub mod analysis;
pub mod config;
pub mod fmi;
pub mod geometry;
pub mod kinds;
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
