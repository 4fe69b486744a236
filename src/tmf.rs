//! The TMF pipeline: command sampling, allocation, modulation and the slot-exact bookkeeping of
//! what the valves delivered. This is the pure-Rust core the FMU (`fmi`) wraps; it knows nothing
//! about FMI.
//!
//! # Time semantics (thesis section 2.4)
//!
//! - Control ticks happen at `k / f_ctrl` (k = 0, 1, ...). Each control interval holds
//!   `n_disc = f_pwm / f_ctrl` PWM slots of `1 / f_pwm` (eq. 2.52). All timing comes from integer
//!   counters (completed slots plus the fraction of the current slot), never from summed step
//!   sizes. A step ([`MasterStep`]: the caller's start time, the end of the step and its length
//!   `h`) becomes a slot position in two ways, `s_step = s_now + h f_pwm` and
//!   `s_abs = (end - start) f_pwm`; the target is the nearest slot boundary when either lies
//!   within the floating-point rounding of the times passed ([`time_rounding`]: a few ulps of
//!   `|end|` and `|start|`, in slots), else `s_step`. So a master that sums `t += h` (whose
//!   clock drifts from `start + k h` by an ulp per step, however large the start time) and one
//!   that computes `start + k h` both hit every slot boundary they mean, and a point that really
//!   lies inside a slot is never moved by more than the rounding of the times themselves.
//! - Tick k is processed lazily, when the simulation advances *from* the instant `k / f_ctrl`, so
//!   it samples the command in effect at that instant (zero-order hold: the master sets inputs,
//!   then steps). Processing takes the controlled components of the body-frame command as the
//!   right-hand side of the command-frame allocation (torques about the centre of mass; the
//!   matrix is the geometry-frame `B` mapped by the adjoint of eq. 2.4, see
//!   [`crate::geometry`]), allocates with the availability mask (section 2.3, dead-zone
//!   handling with `u_dead` of eq. 2.50) and lets the modulator plan the interval's slots
//!   (section 2.4, e.g. eq. 2.54 for the PWM).
//! - A NaN or infinite command switches all thrusters off for that interval with status
//!   [`AllocStatus::InvalidInput`]; the step report counts it and the simulation continues.
//!   Every modulator channel goes back to rest ([`Modulator::release`]), so the next interval
//!   starts from rest and no pulse shorter than `t_mib` follows the blanked interval.
//! - Thrust is piecewise constant per slot, so the impulse is exact: per thruster the sum of the
//!   levels of completed slots (exact integers for on/off valves) plus level x fraction of the
//!   current slot, times `u_max / f_pwm`. The mean thrust over an interval is eq. 2.46.
//!
//! # Outputs
//!
//! `on`, `thrust` and `n_on` describe the valves just before the communication point (the last
//! slot segment traversed); `assigned`, `planned`, `status` and `solve_time_us` belong to the
//! interval of the last processed tick; `impulse`, `fuel` and `valve_openings` are cumulative;
//! `applied` is the mean body-frame wrench over the last `advance_to` step. `solve_time_us` is
//! measured with [`std::time::Instant`] and is the only output that is not deterministic.
//! Torques, `applied` and `planned` are about the current centre of mass.
//!
//! # Centre of mass
//!
//! [`Tmf::set_center_of_mass`] moves the torque reference point (body frame; default the
//! layout's `center_of_mass`). Like the availability mask it takes effect at the next control
//! tick: the tick moves the geometry's allocation matrix to the new point (torque columns
//! `(r_i - c) x d_i`, [`Geometry::set_center_of_mass`]) and hands it to the allocator
//! ([`Allocator::update_geometry`]) before allocating.
//!
//! After [`Tmf::new`] nothing in [`Tmf::advance_to`] and [`Tmf::advance`] allocates memory.
//! A moving centre of mass is allocation-free for the pseudoinverse family; the clarabel QP
//! (`qp`, and the outside-envelope fallback of `lp*` and `milp*`) still allocates in
//! `update_geometry` until its dense replacement lands.

use crate::alloc::{self, AllocContext, AllocStatus, Allocation, Allocator};
use crate::config::ConfigError;
use crate::geometry::{Geometry, Wrench};
use crate::modulate::{self, Modulator, SlotPlan};
use crate::settings::{SettingsError, TmfSettings};
use nalgebra::DVector;
use serde::{Deserialize, Serialize};
use std::time::Instant;
use thiserror::Error;

/// Units of [`f64::EPSILON`] (about one to two ulps each) within which a time passed by the
/// caller is taken to be exact: the rounding of `start + k h` or `t + h` is at most a few ulps.
pub const TIME_ROUNDING_ULPS: f64 = 4.0;

/// A snap onto the slot boundary suggested by the absolute time (`s_abs`) never moves the
/// position more than this fraction of a slot away from the one the step length gives
/// (`s_step`), so that a master whose summed clock drifted far cannot pull the clock a slot.
pub const MAX_SLOT_SNAP: f64 = 0.01;

/// The floating-point resolution of times of magnitude up to `scale` \[s\]: how far apart two
/// communication points may lie and still be the same instant ([`TIME_ROUNDING_ULPS`] ulps).
pub fn time_rounding(scale: f64) -> f64 {
    TIME_ROUNDING_ULPS * f64::EPSILON * scale.abs()
}

/// Largest slot position the clock accepts: beyond 2^52 slots a double no longer resolves
/// fractions of a slot.
const MAX_SLOTS: f64 = 4_503_599_627_370_496.0;

/// Largest distance of the centre of mass from the body origin per component \[m\].
pub const MAX_CENTER_OF_MASS: f64 = crate::config::MAX_LENGTH;

/// Names of the centre-of-mass components (the FMU's input names).
pub const CENTER_OF_MASS_NAMES: [&str; 3] = ["com_x", "com_y", "com_z"];

/// One step as the caller's clock describes it, all in seconds: the simulation started at
/// `start`, the step ends at `end` (the caller's own `t + h`) and is `step` long (its `h`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MasterStep {
    pub start: f64,
    pub end: f64,
    pub step: f64,
}

/// The slot boundary nearest to `s`, if `s` lies within `tolerance` of it.
fn nearest_boundary(s: f64, tolerance: f64) -> Option<f64> {
    let nearest = s.round();
    ((s - nearest).abs() <= tolerance).then_some(nearest)
}

/// Errors of the pipeline. Each names the offending setting, field or value.
#[derive(Debug, Error)]
pub enum TmfError {
    #[error("invalid TMF settings: {0}")]
    Settings(#[from] SettingsError),
    #[error("invalid thruster layout: {0}")]
    Config(#[from] ConfigError),
    #[error("time reversal: cannot advance from t = {from} s back to t = {to} s")]
    TimeReversal { from: f64, to: f64 },
    #[error("{field} = {value} is not a finite number")]
    NotFinite { field: &'static str, value: f64 },
    #[error("t = {t} s is beyond the slot clock's exact range (t <= {max} s)")]
    TimeOutOfRange { t: f64, max: f64 },
    #[error("{field} = {value} m is invalid: the centre of mass must be finite and within {max} m of the body origin", max = MAX_CENTER_OF_MASS)]
    CenterOfMass { field: &'static str, value: f64 },
    #[error("cannot restore TMF state: {0}")]
    BadState(String),
}

/// What the TMF outputs after each step (see the module documentation for their timing).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Outputs {
    /// Valve open (level > 0) in the last slot segment traversed.
    pub on: Vec<bool>,
    /// Thrust in the last slot segment traversed, `level x u_max` \[N\].
    pub thrust: Vec<f64>,
    /// Assignment of the current interval after dead-zone handling \[N\].
    pub assigned: Vec<f64>,
    /// Cumulative impulse per thruster [N s].
    pub impulse: Vec<f64>,
    /// Mean body-frame wrench over the last `advance_to` step.
    pub applied: Wrench,
    /// Mean body-frame wrench the current interval's plan delivers (eq. 2.46).
    pub planned: Wrench,
    /// Fuel used, the sum of the impulses [N s].
    pub fuel: f64,
    /// Number of open valves in the last slot segment traversed.
    pub n_on: u32,
    /// Cumulative off-to-on switches over all thrusters.
    pub valve_openings: u64,
    /// Status of the current interval's allocation.
    pub status: AllocStatus,
    /// Wall-clock time of the current interval's allocation \[us\] (not deterministic).
    pub solve_time_us: f64,
}

/// Summary of one [`Tmf::advance_to`] call.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepReport {
    /// Control ticks processed during the step.
    pub ticks: u64,
    /// Of those, ticks whose command was NaN or infinite.
    pub invalid_input_ticks: u64,
    /// Time of the first such tick \[s\].
    pub first_invalid_tick_time: Option<f64>,
}

/// Everything needed to resume a [`Tmf`] bit-identically. Floats are stored as their IEEE bit
/// patterns, so the JSON round trip is exact and NaN commands survive it.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct TmfState {
    /// The settings as JSON, to reject a state from a differently configured instance.
    settings_json: String,
    geometry_name: String,
    #[serde(with = "float_bits")]
    b_full: Vec<f64>,
    #[serde(with = "float_bits")]
    geometry_to_body: Vec<f64>,
    slots_done: u64,
    #[serde(with = "float_bits")]
    slot_fraction: Vec<f64>,
    /// The caller's time of the current position (seconds since its start), as passed.
    #[serde(with = "float_bits")]
    caller_time: Vec<f64>,
    /// Centre of mass in effect (the allocation matrix's) and as last set (next tick's).
    #[serde(with = "float_bits")]
    center_of_mass: Vec<f64>,
    #[serde(with = "float_bits")]
    pending_center_of_mass: Vec<f64>,
    ticks_processed: u64,
    #[serde(with = "float_bits")]
    level_sums: Vec<f64>,
    #[serde(with = "float_bits")]
    entered_levels: Vec<f64>,
    valve_openings: u64,
    #[serde(with = "float_bits")]
    command: Vec<f64>,
    pending_available: Vec<bool>,
    active_available: Vec<bool>,
    #[serde(with = "float_bits")]
    plan_levels: Vec<f64>,
    #[serde(with = "float_bits")]
    assigned: Vec<f64>,
    #[serde(with = "float_bits")]
    assigned_raw: Vec<f64>,
    #[serde(with = "float_bits")]
    corrected: Vec<f64>,
    status: AllocStatus,
    #[serde(with = "float_bits")]
    applied: Vec<f64>,
    #[serde(with = "float_bits")]
    solve_time_us: Vec<f64>,
    #[serde(with = "float_bits")]
    modulator: Vec<f64>,
    /// What the allocator carries from tick to tick (warm-start basis, previous assignment).
    #[serde(default, with = "float_bits")]
    allocator: Vec<f64>,
}

/// Serializes `Vec<f64>` as the `u64` bit patterns of its elements.
mod float_bits {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(values: &[f64], serializer: S) -> Result<S::Ok, S::Error> {
        let bits: Vec<u64> = values.iter().map(|v| v.to_bits()).collect();
        bits.serialize(serializer)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(deserializer: D) -> Result<Vec<f64>, D::Error> {
        let bits = Vec::<u64>::deserialize(deserializer)?;
        Ok(bits.into_iter().map(f64::from_bits).collect())
    }
}

/// Position on the slot clock: completed slots plus the fraction of the current one.
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd)]
struct SlotPosition {
    slots: u64,
    fraction: f64,
}

impl SlotPosition {
    const START: SlotPosition = SlotPosition {
        slots: 0,
        fraction: 0.0,
    };

    /// Slots from `earlier` to `self` (as a float, for durations).
    fn slots_since(self, earlier: SlotPosition) -> f64 {
        (self.slots - earlier.slots) as f64 + (self.fraction - earlier.fraction)
    }
}

/// The Thruster Management Function: allocation plus modulation with slot-exact bookkeeping.
pub struct Tmf {
    geometry: Geometry,
    settings: TmfSettings,
    allocator: Box<dyn Allocator>,
    modulator: Box<dyn Modulator>,
    n_disc: u64,
    f_pwm: f64,
    u_max: f64,
    /// The layout's centre of mass: where [`Tmf::reset`] puts it back.
    layout_center_of_mass: [f64; 3],
    // --- state ---
    position: SlotPosition,
    /// The caller's time of `position` (seconds since its start), as it passed it.
    caller_time: f64,
    /// Centre of mass as last set; moved into the geometry at the next tick.
    pending_center_of_mass: [f64; 3],
    ticks_processed: u64,
    /// Per thruster: sum of the levels of all completed slots.
    level_sums: Vec<f64>,
    /// Per thruster: level of the most recently entered slot (for counting openings).
    entered_levels: Vec<f64>,
    valve_openings: u64,
    command: Wrench,
    /// Availability as last set; copied to `active_available` at each tick.
    pending_available: Vec<bool>,
    active_available: Vec<bool>,
    plan: SlotPlan,
    allocation: Allocation,
    applied: Wrench,
    solve_time_us: f64,
    // --- buffers ---
    command_allocation: DVector<f64>,
    impulse_before: Vec<f64>,
    thrust_scratch: Vec<f64>,
    outputs: Outputs,
}

impl Tmf {
    /// Validates the settings, builds the allocator and the modulator and sizes every buffer.
    pub fn new(geometry: Geometry, settings: TmfSettings) -> Result<Tmf, TmfError> {
        settings.validate()?;
        settings.check_plan_size(geometry.n_thrusters())?;
        let context = AllocContext::new(&geometry, &settings);
        let allocator = alloc::build(settings.method, &context)?;
        let n = geometry.n_thrusters();
        let modulator = modulate::build(settings.modulator, &settings, n)?;
        Ok(Tmf::from_parts(geometry, settings, allocator, modulator))
    }

    /// Assembles a pipeline from an already built allocator and modulator (settings validated).
    fn from_parts(
        geometry: Geometry,
        settings: TmfSettings,
        allocator: Box<dyn Allocator>,
        modulator: Box<dyn Modulator>,
    ) -> Tmf {
        let n = geometry.n_thrusters();
        let n_disc = settings.n_disc();
        let outputs = Outputs {
            on: vec![false; n],
            thrust: vec![0.0; n],
            assigned: vec![0.0; n],
            impulse: vec![0.0; n],
            ..Outputs::default()
        };
        let layout_center_of_mass = geometry.center_of_mass();
        let mut tmf = Tmf {
            layout_center_of_mass,
            caller_time: 0.0,
            pending_center_of_mass: layout_center_of_mass,
            command_allocation: DVector::zeros(geometry.n_axes()),
            n_disc,
            f_pwm: settings.f_pwm,
            u_max: settings.u_max,
            position: SlotPosition::START,
            ticks_processed: 0,
            level_sums: vec![0.0; n],
            entered_levels: vec![0.0; n],
            valve_openings: 0,
            command: Wrench::zeros(),
            pending_available: vec![true; n],
            active_available: vec![true; n],
            plan: SlotPlan::new(n, n_disc as usize),
            allocation: Allocation::new(n),
            applied: Wrench::zeros(),
            solve_time_us: 0.0,
            impulse_before: vec![0.0; n],
            thrust_scratch: vec![0.0; n],
            outputs,
            geometry,
            settings,
            allocator,
            modulator,
        };
        tmf.reset();
        tmf
    }

    /// The thruster geometry.
    pub fn geometry(&self) -> &Geometry {
        &self.geometry
    }

    /// The (validated) settings.
    pub fn settings(&self) -> &TmfSettings {
        &self.settings
    }

    /// Sets the body-frame wrench command. It is held (zero-order hold) and sampled at each
    /// control tick; NaN or infinite components are accepted here and handled at the tick.
    pub fn set_command(&mut self, body_wrench: &Wrench) {
        self.command = *body_wrench;
    }

    /// Marks a thruster as available or not, from the next control tick on. Indices outside
    /// `0..n` are ignored (the caller validates them).
    pub fn set_available(&mut self, thruster: usize, available: bool) {
        if let Some(flag) = self.pending_available.get_mut(thruster) {
            *flag = available;
        }
    }

    /// Moves the centre of mass (torque reference point, body frame, m) from the next control
    /// tick on: allocation, `planned` and `applied` then take torques about it. Rejects a
    /// non-finite component or one beyond [`MAX_CENTER_OF_MASS`], naming it (`com_x`, ...),
    /// and keeps the previous value. Allocates no memory.
    pub fn set_center_of_mass(&mut self, c: [f64; 3]) -> Result<(), TmfError> {
        check_center_of_mass(c)?;
        self.pending_center_of_mass = c;
        Ok(())
    }

    /// The centre of mass the current interval was allocated about (body frame, m).
    pub fn center_of_mass(&self) -> [f64; 3] {
        self.geometry.center_of_mass()
    }

    /// Simulation time \[s\], derived from the slot counters.
    pub fn time(&self) -> f64 {
        (self.position.slots as f64 + self.position.fraction) / self.f_pwm
    }

    /// Control ticks processed so far (every tick whose instant lies before [`Tmf::time`]).
    pub fn ticks_processed(&self) -> u64 {
        self.ticks_processed
    }

    /// The outputs after the last step.
    pub fn outputs(&self) -> &Outputs {
        &self.outputs
    }

    /// Back to the state right after [`Tmf::new`].
    pub fn reset(&mut self) {
        self.position = SlotPosition::START;
        self.caller_time = 0.0;
        self.pending_center_of_mass = self.layout_center_of_mass;
        self.move_center_of_mass();
        self.ticks_processed = 0;
        self.level_sums.fill(0.0);
        self.entered_levels.fill(0.0);
        self.valve_openings = 0;
        self.command = Wrench::zeros();
        self.pending_available.fill(true);
        self.active_available.fill(true);
        self.plan.clear();
        self.allocation.set_zero(AllocStatus::Ok);
        self.applied = Wrench::zeros();
        self.solve_time_us = 0.0;
        self.modulator.reset();
        self.allocator.reset();
        self.refresh_outputs();
        self.update_planned();
    }

    /// Advances the simulation to `t` seconds since the start (`t >= time()`), processing every
    /// control tick the step starts from or crosses: a step of `t - t_last` from the time last
    /// passed (see [`Tmf::advance`] for how the slot position is found). Allocates no memory.
    pub fn advance_to(&mut self, t: f64) -> Result<StepReport, TmfError> {
        if !t.is_finite() {
            return Err(TmfError::NotFinite {
                field: "t",
                value: t,
            });
        }
        self.advance(self.step_to(t))
    }

    /// The step from the time last passed to `t` seconds since the start, as
    /// [`Tmf::advance_to`] takes it.
    pub fn step_to(&self, t: f64) -> MasterStep {
        MasterStep {
            start: 0.0,
            end: t,
            step: t - self.caller_time,
        }
    }

    /// Advances the simulation by one step of a co-simulation master, processing every control
    /// tick the step starts from or crosses. The target slot position is the slot boundary
    /// nearest to `s_step = s_now + step f_pwm` or to `s_abs = (end - start) f_pwm` when one of
    /// them lies within the rounding of the times passed ([`time_rounding`] of `|end| + |start|`,
    /// plus that of the slot count, in slots; a boundary from `s_abs` at most [`MAX_SLOT_SNAP`]
    /// from `s_step`), else `s_step`. Allocates no memory.
    pub fn advance(&mut self, step: MasterStep) -> Result<StepReport, TmfError> {
        let target = self.target_position(step)?;
        self.caller_time = step.end - step.start;
        let mut report = StepReport::default();
        if target <= self.position {
            return Ok(report);
        }
        let start = self.position;
        self.impulse_before.copy_from_slice(&self.outputs.impulse);
        while self.position < target {
            if self.position.fraction == 0.0 {
                if self.position.slots == self.ticks_processed * self.n_disc {
                    self.process_tick(&mut report);
                }
                self.enter_slot();
            }
            if target.slots > self.position.slots {
                self.complete_slot();
            } else {
                self.position.fraction = target.fraction;
            }
        }
        let step_seconds = target.slots_since(start) / self.f_pwm;
        self.refresh_outputs();
        self.update_applied(step_seconds);
        Ok(report)
    }

    /// Time [s since the start] of the first valve edge strictly after the current position
    /// and strictly before the end of `step` (found as in [`Tmf::advance`]) inside the current
    /// control interval: a slot boundary at which a thruster's level changes. The boundary at
    /// the next tick is not known before that tick is processed ([`Tmf::process_due_tick`]).
    /// Allocates nothing.
    pub fn next_valve_edge(&self, step: MasterStep) -> Option<f64> {
        let target = self.target_position(step).ok()?;
        let plan_start = self.ticks_processed.checked_sub(1)? * self.n_disc;
        let last_before_target = if target.fraction > 0.0 {
            target.slots
        } else {
            target.slots.checked_sub(1)?
        };
        let last = last_before_target.min(plan_start + self.n_disc - 1);
        (self.position.slots + 1..=last)
            .find(|&boundary| {
                let slot = (boundary - plan_start) as usize;
                self.plan.slot(slot) != self.plan.slot(slot - 1)
            })
            .map(|boundary| boundary as f64 / self.f_pwm)
    }

    /// Time [s since the start] of the next unprocessed control tick if it lies strictly after
    /// the current position and strictly before the end of `step` (found as in [`Tmf::advance`]).
    pub fn next_tick_before(&self, step: MasterStep) -> Option<f64> {
        let target = self.target_position(step).ok()?;
        let tick = SlotPosition {
            slots: self.ticks_processed * self.n_disc,
            fraction: 0.0,
        };
        (self.position < tick && tick < target).then(|| self.tick_time(self.ticks_processed))
    }

    /// Processes the control tick at the current position now, if one is due there (the clock
    /// stands exactly on its instant and it is not processed yet), with the command held now,
    /// as [`Tmf::advance`] does when it leaves that instant. `None` when no tick is due; else
    /// whether a valve changes at this instant (the tick is a valve edge).
    pub fn process_due_tick(&mut self, report: &mut StepReport) -> Option<bool> {
        let due = self.position.fraction == 0.0
            && self.position.slots == self.ticks_processed * self.n_disc;
        if !due {
            return None;
        }
        self.process_tick(report);
        self.refresh_outputs();
        Some(self.plan.slot(0) != self.entered_levels.as_slice())
    }

    /// The slot position a step ends at (see [`Tmf::advance`]); rejects non-finite times, time
    /// reversal and positions beyond the clock's range.
    fn target_position(&self, step: MasterStep) -> Result<SlotPosition, TmfError> {
        for (field, value) in [("t", step.end), ("start", step.start), ("h", step.step)] {
            if !value.is_finite() {
                return Err(TmfError::NotFinite { field, value });
            }
        }
        let since_start = step.end - step.start;
        let s_abs = since_start * self.f_pwm;
        if s_abs > MAX_SLOTS {
            return Err(TmfError::TimeOutOfRange {
                t: since_start,
                max: MAX_SLOTS / self.f_pwm,
            });
        }
        let current = self.position.slots as f64 + self.position.fraction;
        let s_step = current + step.step * self.f_pwm;
        let tolerance = time_rounding(step.end.abs() + step.start.abs()) * self.f_pwm
            + time_rounding(s_abs.abs().max(s_step.abs()));
        if tolerance > MAX_SLOT_SNAP {
            // Doubles this large no longer resolve a hundredth of a PWM slot.
            return Err(TmfError::TimeOutOfRange {
                t: step.end,
                max: MAX_SLOT_SNAP / (2.0 * time_rounding(1.0) * self.f_pwm),
            });
        }
        let from_absolute = nearest_boundary(s_abs, tolerance)
            .filter(|boundary| (boundary - s_step).abs() <= MAX_SLOT_SNAP);
        let s = nearest_boundary(s_step, tolerance)
            .or(from_absolute)
            .unwrap_or(s_step);
        if s < current - tolerance || s < 0.0 {
            return Err(TmfError::TimeReversal {
                from: self.time(),
                to: since_start,
            });
        }
        if s <= current {
            return Ok(self.position);
        }
        if s > MAX_SLOTS {
            return Err(TmfError::TimeOutOfRange {
                t: s / self.f_pwm,
                max: MAX_SLOTS / self.f_pwm,
            });
        }
        let slots = s.floor();
        Ok(SlotPosition {
            slots: slots as u64,
            fraction: s - slots,
        })
    }

    /// Puts the geometry and the allocator on the pending centre of mass, if it moved.
    fn move_center_of_mass(&mut self) {
        let pending = self.pending_center_of_mass;
        let current = self.geometry.center_of_mass();
        if pending
            .iter()
            .zip(&current)
            .all(|(a, b)| a.to_bits() == b.to_bits())
        {
            return;
        }
        self.geometry.set_center_of_mass(pending);
        self.allocator.update_geometry(&self.geometry);
    }

    /// Tick `ticks_processed`: sample the held command, allocate, plan the interval's slots.
    fn process_tick(&mut self, report: &mut StepReport) {
        let tick = self.ticks_processed;
        self.ticks_processed += 1;
        report.ticks += 1;
        self.active_available
            .copy_from_slice(&self.pending_available);
        self.move_center_of_mass();
        let started = Instant::now();
        let command_is_finite = self.command.iter().all(|v| v.is_finite());
        if command_is_finite {
            self.geometry
                .command_to_allocation(&self.command, &mut self.command_allocation);
            self.allocator.allocate(
                &self.command_allocation,
                &self.active_available,
                &mut self.allocation,
            );
        } else {
            self.allocation.set_zero(AllocStatus::InvalidInput);
        }
        self.solve_time_us = started.elapsed().as_secs_f64() * 1e6;
        modulate::plan_interval(
            self.modulator.as_mut(),
            &self.allocation.u,
            &self.active_available,
            command_is_finite,
            &mut self.plan,
        );
        if !command_is_finite {
            report.invalid_input_ticks += 1;
            if report.first_invalid_tick_time.is_none() {
                report.first_invalid_tick_time = Some(self.tick_time(tick));
            }
        }
        self.update_planned();
    }

    /// Time of control tick `k` [s].
    fn tick_time(&self, k: u64) -> f64 {
        (k * self.n_disc) as f64 / self.f_pwm
    }

    /// Index in the current plan of slot number `slot` (counted from the start).
    fn plan_index(&self, slot: u64) -> usize {
        (slot - (self.ticks_processed - 1) * self.n_disc) as usize
    }

    /// The valves take the state of the slot starting now; counts off-to-on switches.
    fn enter_slot(&mut self) {
        let levels = self.plan.slot(self.plan_index(self.position.slots));
        for (entered, &level) in self.entered_levels.iter_mut().zip(levels) {
            if *entered == 0.0 && level > 0.0 {
                // Saturates: a restored state may carry any count (FMU states are external input).
                self.valve_openings = self.valve_openings.saturating_add(1);
            }
            *entered = level;
        }
    }

    /// Finishes the current slot: its full levels join the exact sums.
    fn complete_slot(&mut self) {
        let levels = self.plan.slot(self.plan_index(self.position.slots));
        for (sum, &level) in self.level_sums.iter_mut().zip(levels) {
            *sum += level;
        }
        self.position.slots += 1;
        self.position.fraction = 0.0;
    }

    /// Recomputes the outputs that change within an interval (`planned` changes only at ticks).
    fn refresh_outputs(&mut self) {
        let scale = self.u_max / self.f_pwm;
        let fraction = self.position.fraction;
        let current = self.current_slot_index();
        let mut fuel = 0.0;
        let mut n_on = 0;
        for i in 0..self.level_sums.len() {
            let partial_level = current.map_or(0.0, |slot| self.plan.level(slot, i));
            let impulse = (self.level_sums[i] + partial_level * fraction) * scale;
            self.outputs.impulse[i] = impulse;
            fuel += impulse;
            // The last slot segment traversed is the slot entered last.
            let level = self.entered_levels[i];
            self.outputs.on[i] = level > 0.0;
            self.outputs.thrust[i] = level * self.u_max;
            n_on += u32::from(level > 0.0);
        }
        self.outputs.fuel = fuel;
        self.outputs.n_on = n_on;
        self.outputs.assigned.copy_from_slice(&self.allocation.u);
        self.outputs.status = self.allocation.status;
        self.outputs.solve_time_us = self.solve_time_us;
        self.outputs.valve_openings = self.valve_openings;
        self.outputs.applied = self.applied;
    }

    /// Plan index of the partially traversed current slot, if the position is inside one.
    fn current_slot_index(&self) -> Option<usize> {
        (self.position.fraction > 0.0).then(|| self.plan_index(self.position.slots))
    }

    /// `planned` = body wrench of the plan's mean levels (eq. 2.46).
    fn update_planned(&mut self) {
        for (i, thrust) in self.thrust_scratch.iter_mut().enumerate() {
            *thrust = self.plan.mean_level(i) * self.u_max;
        }
        self.outputs.planned = self.geometry.wrench_of(&self.thrust_scratch);
    }

    /// `applied` = body wrench of the impulse delivered during the step, divided by its length.
    fn update_applied(&mut self, step_seconds: f64) {
        for ((delta, &now), &before) in self
            .thrust_scratch
            .iter_mut()
            .zip(&self.outputs.impulse)
            .zip(&self.impulse_before)
        {
            *delta = now - before;
        }
        self.applied = self.geometry.wrench_of(&self.thrust_scratch) / step_seconds;
        self.outputs.applied = self.applied;
    }

    /// Captures everything needed to resume later, also in another instance with the same
    /// geometry and settings.
    pub fn save_state(&self) -> TmfState {
        let n = self.level_sums.len();
        let n_disc = self.n_disc as usize;
        let mut plan_levels = Vec::with_capacity(n * n_disc);
        for slot in 0..n_disc {
            plan_levels.extend_from_slice(self.plan.slot(slot));
        }
        let mut modulator = Vec::new();
        self.modulator.save_state(&mut modulator);
        let mut allocator = Vec::new();
        self.allocator.save_state(&mut allocator);
        TmfState {
            settings_json: settings_fingerprint(&self.settings),
            geometry_name: self.geometry.name.clone(),
            b_full: self.geometry.b_full.as_slice().to_vec(),
            geometry_to_body: self.geometry.geometry_to_body.as_slice().to_vec(),
            slots_done: self.position.slots,
            slot_fraction: vec![self.position.fraction],
            caller_time: vec![self.caller_time],
            center_of_mass: self.geometry.center_of_mass().to_vec(),
            pending_center_of_mass: self.pending_center_of_mass.to_vec(),
            ticks_processed: self.ticks_processed,
            level_sums: self.level_sums.clone(),
            entered_levels: self.entered_levels.clone(),
            valve_openings: self.valve_openings,
            command: self.command.as_slice().to_vec(),
            pending_available: self.pending_available.clone(),
            active_available: self.active_available.clone(),
            plan_levels,
            assigned: self.allocation.u.clone(),
            assigned_raw: self.allocation.u_raw.clone(),
            corrected: vec![self.allocation.corrected],
            status: self.allocation.status,
            applied: self.applied.as_slice().to_vec(),
            solve_time_us: vec![self.solve_time_us],
            modulator,
            allocator,
        }
    }

    /// Restores a state from [`Tmf::save_state`]. A state of a different geometry or settings,
    /// or an inconsistent one, is rejected with [`TmfError::BadState`] and changes nothing.
    pub fn restore_state(&mut self, state: &TmfState) -> Result<(), TmfError> {
        self.check_state(state)?;
        let mut previous_modulator = Vec::new();
        self.modulator.save_state(&mut previous_modulator);
        if !self.modulator.load_state(&state.modulator) {
            self.modulator.load_state(&previous_modulator);
            return Err(bad_state("the modulator state does not fit this modulator"));
        }
        let mut previous_allocator = Vec::new();
        self.allocator.save_state(&mut previous_allocator);
        if !self.allocator.load_state(&state.allocator) {
            self.allocator.load_state(&previous_allocator);
            self.modulator.load_state(&previous_modulator);
            return Err(bad_state("the allocator state does not fit this allocator"));
        }
        self.position = SlotPosition {
            slots: state.slots_done,
            fraction: state.slot_fraction[0],
        };
        self.caller_time = state.caller_time[0];
        self.pending_center_of_mass = three(&state.center_of_mass);
        self.move_center_of_mass();
        self.pending_center_of_mass = three(&state.pending_center_of_mass);
        self.ticks_processed = state.ticks_processed;
        self.level_sums.copy_from_slice(&state.level_sums);
        self.entered_levels.copy_from_slice(&state.entered_levels);
        self.valve_openings = state.valve_openings;
        self.command = Wrench::from_column_slice(&state.command);
        self.pending_available
            .copy_from_slice(&state.pending_available);
        self.active_available
            .copy_from_slice(&state.active_available);
        let n = self.level_sums.len();
        for (index, &level) in state.plan_levels.iter().enumerate() {
            self.plan.set(index / n, index % n, level);
        }
        self.allocation.u.copy_from_slice(&state.assigned);
        self.allocation.u_raw.copy_from_slice(&state.assigned_raw);
        self.allocation.corrected = state.corrected[0];
        self.allocation.status = state.status;
        self.applied = Wrench::from_column_slice(&state.applied);
        self.solve_time_us = state.solve_time_us[0];
        self.refresh_outputs();
        self.update_planned();
        Ok(())
    }

    /// Checks that a state belongs to this configuration and is internally consistent.
    fn check_state(&self, state: &TmfState) -> Result<(), TmfError> {
        if state.settings_json != settings_fingerprint(&self.settings) {
            return Err(bad_state("it was saved with different settings"));
        }
        if state.geometry_name != self.geometry.name
            || !same_bits(&state.b_full, self.geometry.b_full.as_slice())
            || !same_bits(
                &state.geometry_to_body,
                self.geometry.geometry_to_body.as_slice(),
            )
        {
            return Err(bad_state(&format!(
                "it was saved for layout '{}', this instance uses a different geometry ('{}')",
                state.geometry_name, self.geometry.name
            )));
        }
        let n = self.level_sums.len();
        let lengths = [
            ("level_sums", state.level_sums.len(), n),
            ("entered_levels", state.entered_levels.len(), n),
            ("pending_available", state.pending_available.len(), n),
            ("active_available", state.active_available.len(), n),
            ("assigned", state.assigned.len(), n),
            ("assigned_raw", state.assigned_raw.len(), n),
            (
                "plan_levels",
                state.plan_levels.len(),
                n * self.n_disc as usize,
            ),
            ("command", state.command.len(), 6),
            ("applied", state.applied.len(), 6),
            ("slot_fraction", state.slot_fraction.len(), 1),
            ("caller_time", state.caller_time.len(), 1),
            ("center_of_mass", state.center_of_mass.len(), 3),
            (
                "pending_center_of_mass",
                state.pending_center_of_mass.len(),
                3,
            ),
            ("corrected", state.corrected.len(), 1),
            ("solve_time_us", state.solve_time_us.len(), 1),
        ];
        for (field, found, expected) in lengths {
            if found != expected {
                return Err(bad_state(&format!(
                    "field '{field}' has {found} entries, expected {expected}"
                )));
            }
        }
        for c in [&state.center_of_mass, &state.pending_center_of_mass] {
            check_center_of_mass(three(c)).map_err(|e| bad_state(&e.to_string()))?;
        }
        if !state.caller_time[0].is_finite() {
            return Err(bad_state("caller_time is not finite"));
        }
        let fraction = state.slot_fraction[0];
        if !(0.0..1.0).contains(&fraction) {
            return Err(bad_state(&format!(
                "slot_fraction = {fraction} is outside [0, 1)"
            )));
        }
        let expected_ticks = ticks_for_position(state.slots_done, fraction, self.n_disc);
        // A tick may also be processed on its instant (`process_due_tick`).
        let on_tick = fraction == 0.0 && state.slots_done % self.n_disc == 0;
        let processed_on_its_instant = on_tick && state.ticks_processed == expected_ticks + 1;
        if state.ticks_processed != expected_ticks && !processed_on_its_instant {
            return Err(bad_state(&format!(
                "ticks_processed = {} does not match slot {} (expected {expected_ticks})",
                state.ticks_processed, state.slots_done
            )));
        }
        Ok(())
    }
}

/// Number of ticks processed once the clock stands at `slots + fraction`: every tick whose
/// instant lies strictly before the position.
fn ticks_for_position(slots: u64, fraction: f64, n_disc: u64) -> u64 {
    let last_slot_touched = if fraction > 0.0 {
        Some(slots)
    } else {
        slots.checked_sub(1)
    };
    last_slot_touched.map_or(0, |slot| slot / n_disc + 1)
}

/// Rejects a centre of mass with a non-finite component or one beyond [`MAX_CENTER_OF_MASS`].
fn check_center_of_mass(c: [f64; 3]) -> Result<(), TmfError> {
    for (&value, field) in c.iter().zip(CENTER_OF_MASS_NAMES) {
        if !(value.is_finite() && value.abs() <= MAX_CENTER_OF_MASS) {
            return Err(TmfError::CenterOfMass { field, value });
        }
    }
    Ok(())
}

/// The first three values (the caller checked the length).
fn three(values: &[f64]) -> [f64; 3] {
    [values[0], values[1], values[2]]
}

fn settings_fingerprint(settings: &TmfSettings) -> String {
    serde_json::to_string(settings).unwrap_or_default()
}

fn same_bits(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

fn bad_state(reason: &str) -> TmfError {
    TmfError::BadState(reason.to_string())
}

#[cfg(test)]
mod tests {
    //! Pipeline bookkeeping with stand-in components whose behaviour is known exactly, so that
    //! the clock and the sums are checked independently of the real allocators and modulators.
    use super::*;

    #[test]
    fn the_rounding_of_the_times_passed_sets_the_snap() {
        // 4 ulps-ish: at 1e8 s the resolution is 1.5e-8 s, at 1 s it is 2.2e-16 s.
        assert_eq!(time_rounding(1e8), 4.0 * f64::EPSILON * 1e8);
        assert!(time_rounding(1e8) < 1e-7 && time_rounding(1e8) > 3e-8);
        assert_eq!(nearest_boundary(3.0 + 1e-12, 1e-11), Some(3.0));
        assert_eq!(nearest_boundary(3.0 - 1e-12, 1e-11), Some(3.0));
        assert_eq!(nearest_boundary(3.0 + 5e-7, 1e-11), None);
        assert_eq!(nearest_boundary(0.5, 0.1), None);
    }

    #[test]
    fn points_inside_a_slot_are_kept_and_boundaries_snap_within_rounding() {
        let mut tmf = stand_in();
        // 100 Hz slots. A point 5e-7 slot after a boundary is a real point inside the slot.
        let t = (3.0 + 5e-7) / 100.0;
        tmf.advance_to(t).unwrap();
        assert_eq!(tmf.position.slots, 3);
        assert!(tmf.position.fraction > 4e-7, "{:?}", tmf.position);
        // An absolute time one ulp off a boundary is that boundary.
        let boundary: f64 = 7.0 / 100.0;
        tmf.advance_to(f64::from_bits(boundary.to_bits() + 1))
            .unwrap();
        assert_eq!(
            tmf.position,
            SlotPosition {
                slots: 7,
                fraction: 0.0
            }
        );
        // A master far from its start: s_step is exact, s_abs carries the rounding of 1e8.
        let mut far = stand_in();
        let start = 1e8;
        let mut current = start;
        for k in 1..=35u32 {
            let end = start + f64::from(k) * 0.01;
            far.advance(MasterStep {
                start,
                end,
                step: end - current,
            })
            .unwrap();
            current = end;
            assert_eq!(far.position.fraction, 0.0, "step {k}");
            assert_eq!(far.position.slots, u64::from(k), "step {k}");
        }
        assert_eq!(far.ticks_processed(), 4);
    }

    use crate::alloc::Method;
    use crate::modulate::ModulatorKind;

    /// Assigns `|t_0|` newtons to thruster 0 when available, nothing to the others.
    struct FirstThruster;

    impl Allocator for FirstThruster {
        fn method(&self) -> Method {
            Method::Pinv
        }
        fn solve(&mut self, t: &DVector<f64>, available: &[bool], out: &mut Allocation) {
            out.set_zero(AllocStatus::Ok);
            if available[0] {
                out.u[0] = t[0].abs();
                out.u_raw[0] = t[0].abs();
            }
        }
        fn update_geometry(&mut self, _geometry: &Geometry) {}
    }

    /// Opens thruster i for the first `u_i` slots (u in newtons read as a slot count) and
    /// remembers how many intervals it planned (to exercise modulator state).
    struct LeadingSlots {
        intervals: f64,
    }

    impl Modulator for LeadingSlots {
        fn kind(&self) -> ModulatorKind {
            ModulatorKind::Pwm
        }
        fn plan(&mut self, u: &[f64], plan: &mut SlotPlan) {
            plan.clear();
            self.intervals += 1.0;
            for (i, &u_i) in u.iter().enumerate() {
                for slot in 0..(u_i as usize).min(plan.n_disc()) {
                    plan.set(slot, i, 1.0);
                }
            }
        }
        fn reset(&mut self) {
            self.intervals = 0.0;
        }
        fn save_state(&self, out: &mut Vec<f64>) {
            out.push(self.intervals);
        }
        fn load_state(&mut self, state: &[f64]) -> bool {
            match state {
                [intervals] => {
                    self.intervals = *intervals;
                    true
                }
                _ => false,
            }
        }
    }

    /// line2 with f_ctrl = 10 Hz and f_pwm = 100 Hz: 10 slots of 10 ms per interval.
    fn stand_in() -> Tmf {
        let settings = TmfSettings {
            f_ctrl: 10.0,
            f_pwm: 100.0,
            ..TmfSettings::default()
        };
        Tmf::from_parts(
            Geometry::load("line2").unwrap(),
            settings,
            Box::new(FirstThruster),
            Box::new(LeadingSlots { intervals: 0.0 }),
        )
    }

    #[test]
    fn ticks_are_processed_when_the_clock_leaves_their_instant() {
        assert_eq!(ticks_for_position(0, 0.0, 10), 0);
        assert_eq!(ticks_for_position(0, 0.5, 10), 1);
        assert_eq!(ticks_for_position(10, 0.0, 10), 1);
        assert_eq!(ticks_for_position(10, 1e-9, 10), 2);
        assert_eq!(ticks_for_position(25, 0.0, 10), 3);
    }

    #[test]
    fn leading_pulses_are_integrated_slot_by_slot() {
        let mut tmf = stand_in();
        tmf.set_command(&Wrench::new(3.0, 0.0, 0.0, 0.0, 0.0, 0.0));
        // 2.5 slots: slots 0, 1 on, half of slot 2 on -> 2.5 slots x 10 N / 100 Hz.
        let report = tmf.advance_to(0.025).unwrap();
        assert_eq!(report.ticks, 1);
        assert!((tmf.outputs().impulse[0] - 0.25).abs() < 1e-15);
        assert!(tmf.outputs().on[0]);
        // End of slot 3: slots 0-2 were on, slot 3 is off.
        tmf.advance_to(0.04).unwrap();
        assert!((tmf.outputs().impulse[0] - 0.3).abs() < 1e-15);
        assert!(!tmf.outputs().on[0]);
        assert_eq!(tmf.outputs().valve_openings, 1);
        // Mean over [0.025, 0.04]: 0.5 slot on out of 1.5 -> 10 N / 3.
        assert!((tmf.outputs().applied[0] - 10.0 / 3.0).abs() < 1e-12);
        assert!((tmf.outputs().planned[0] - 3.0).abs() < 1e-12);
    }

    #[test]
    fn valve_edges_are_found_inside_the_interval_and_on_ticks() {
        let mut tmf = stand_in();
        tmf.set_command(&Wrench::new(3.0, 0.0, 0.0, 0.0, 0.0, 0.0));
        let mut report = StepReport::default();
        assert_eq!(
            tmf.next_valve_edge(tmf.step_to(0.25)),
            None,
            "no plan before tick 0"
        );
        assert_eq!(
            tmf.process_due_tick(&mut report),
            Some(true),
            "opens at t = 0"
        );
        assert_eq!(tmf.process_due_tick(&mut report), None, "processed once");
        // Slots 0-2 on: the valve closes at the start of slot 3.
        assert_eq!(tmf.next_valve_edge(tmf.step_to(0.25)), Some(0.03));
        assert_eq!(
            tmf.next_valve_edge(tmf.step_to(0.03)),
            None,
            "an edge at the target is not crossed"
        );
        tmf.advance_to(0.03).unwrap();
        assert_eq!(
            tmf.next_valve_edge(tmf.step_to(0.25)),
            None,
            "the boundary at tick 1 is unknown"
        );
        assert_eq!(tmf.next_tick_before(tmf.step_to(0.25)), Some(0.1));
        assert_eq!(tmf.next_tick_before(tmf.step_to(0.1)), None);
        tmf.advance_to(0.1).unwrap();
        assert_eq!(
            tmf.process_due_tick(&mut report),
            Some(true),
            "reopens at tick 1"
        );
        assert_eq!((report.ticks, tmf.ticks_processed()), (2, 2));
        assert!(!tmf.outputs().on[0], "the last segment (slot 9) was off");
        let state = tmf.save_state();
        let mut other = stand_in();
        other.restore_state(&state).unwrap();
        assert_eq!(
            other.save_state(),
            state,
            "a tick processed on its instant round-trips"
        );
        assert_eq!(tmf.next_valve_edge(tmf.step_to(0.25)), Some(0.13));
        tmf.advance_to(0.25).unwrap();
        assert!(
            (tmf.outputs().impulse[0] - 0.9).abs() < 1e-15,
            "9 slots x 10 N x 10 ms"
        );
        assert_eq!(tmf.ticks_processed(), 3);
    }

    #[test]
    fn modulator_state_travels_with_the_tmf_state() {
        let mut tmf = stand_in();
        tmf.advance_to(0.35).unwrap();
        let state = tmf.save_state();
        assert_eq!(state.modulator, vec![4.0]);
        let mut other = stand_in();
        other.restore_state(&state).unwrap();
        assert_eq!(other.save_state(), state);
        let mut broken = state.clone();
        broken.modulator.clear();
        assert!(matches!(
            other.restore_state(&broken),
            Err(TmfError::BadState(_))
        ));
        assert_eq!(
            other.save_state(),
            state,
            "a rejected state changes nothing"
        );
    }

    #[test]
    fn a_restored_valve_opening_count_at_its_limit_saturates() {
        let mut tmf = stand_in();
        let mut state = tmf.save_state();
        state.valve_openings = u64::MAX;
        tmf.restore_state(&state).unwrap();
        tmf.set_command(&Wrench::new(3.0, 0.0, 0.0, 0.0, 0.0, 0.0));
        tmf.advance_to(0.025).unwrap();
        assert!(tmf.outputs().on[0], "a valve opened");
        assert_eq!(tmf.outputs().valve_openings, u64::MAX);
    }
}
