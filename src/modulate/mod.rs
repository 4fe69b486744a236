//! Signal modulation: turning the assignment of one control interval into valve pulses on the
//! PWM slot clock `f_pwm` (thesis section 2.4).
//!
//! One trait, [`Modulator`], and one file per modulator:
//! - `ideal`: no modulation, the assignment is the delivered mean thrust;
//! - `bang_bang`: full-interval firing above the cut-off `u_cut` (eq. 2.49);
//! - `pwm`: centred pulse of `floor(n_disc u / u_max)` slots (eqs. 2.50-2.54);
//! - `pwpf`: pulse-width pulse-frequency modulator with Schmitt trigger (section 2.4.3);
//! - `sigma_delta`: first-order sigma-delta modulator (section 2.4.4).
//!
//! Every modulator guarantees that no on-pulse is shorter than `t_mib`, also across control
//! intervals, and carries its internal state from one interval to the next. The one exception
//! is [`Modulator::release`]: a thruster that becomes unavailable stops at the tick, even in the
//! middle of a PWPF interlock, because an unavailable thruster must never fire (the pipeline
//! releases every thruster at a tick whose command is NaN or infinite, which is all-off).

pub mod bang_bang;
pub mod ideal;
pub mod pwm;
pub mod pwpf;
pub mod sigma_delta;

pub use crate::kinds::ModulatorKind;

use crate::settings::{SettingsError, TmfSettings, MAX_PLAN_CELLS};
use serde::{Deserialize, Serialize};

/// The valve schedule of one control interval: `n_disc` slots of `1 / f_pwm` for `n` thrusters.
/// `level(slot, i)` is the open fraction of thruster `i` during `slot`: 0 or 1 for real valves,
/// anything in `[0, 1]` for the `ideal` modulator.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SlotPlan {
    n: usize,
    n_disc: usize,
    levels: Vec<f64>,
}

impl SlotPlan {
    /// An all-off plan (allocated once, at initialisation).
    ///
    /// # Panics
    /// When `n * n_disc` exceeds [`MAX_PLAN_CELLS`] (rather than reserving gigabytes or
    /// aborting on allocation failure); [`SlotPlan::try_new`] returns the error instead.
    pub fn new(n: usize, n_disc: usize) -> SlotPlan {
        SlotPlan::try_new(n, n_disc).unwrap_or_else(|e| panic!("{e}"))
    }

    /// An all-off plan, or an error naming `n_disc` when `n * n_disc` exceeds
    /// [`MAX_PLAN_CELLS`] (the limit [`TmfSettings::check_plan_size`] applies to settings).
    pub fn try_new(n: usize, n_disc: usize) -> Result<SlotPlan, SettingsError> {
        let cells = n
            .checked_mul(n_disc)
            .filter(|&c| c as u64 <= MAX_PLAN_CELLS);
        let Some(cells) = cells else {
            return Err(SettingsError::Invalid {
                name: "n_disc",
                value: n_disc as f64,
                reason: format!(
                    "{n} thruster(s) x {n_disc} slots is more than the limit of {MAX_PLAN_CELLS} \
                     slot-plan cells (MAX_PLAN_CELLS)"
                ),
            });
        };
        Ok(SlotPlan {
            n,
            n_disc,
            levels: vec![0.0; cells],
        })
    }
    /// Thrusters.
    pub fn n(&self) -> usize {
        self.n
    }
    /// Slots per control interval.
    pub fn n_disc(&self) -> usize {
        self.n_disc
    }
    /// Open fraction of thruster `i` in `slot`.
    pub fn level(&self, slot: usize, i: usize) -> f64 {
        self.levels[slot * self.n + i]
    }
    /// Sets the open fraction of thruster `i` in `slot`.
    pub fn set(&mut self, slot: usize, i: usize, level: f64) {
        self.levels[slot * self.n + i] = level;
    }
    /// Open fractions of all thrusters in `slot`.
    pub fn slot(&self, slot: usize) -> &[f64] {
        &self.levels[slot * self.n..(slot + 1) * self.n]
    }
    /// All off.
    pub fn clear(&mut self) {
        self.levels.fill(0.0);
    }
    /// Thruster `i` off in every slot (indices outside the plan are ignored).
    pub fn clear_thruster(&mut self, i: usize) {
        if i < self.n {
            for slot in 0..self.n_disc {
                self.set(slot, i, 0.0);
            }
        }
    }
    /// Mean thrust of thruster `i` over the interval, as a fraction of u_max (eq. 2.46).
    pub fn mean_level(&self, i: usize) -> f64 {
        (0..self.n_disc).map(|s| self.level(s, i)).sum::<f64>() / self.n_disc as f64
    }
}

/// A modulator for n thrusters on the slot clock. Holds its state between intervals and
/// allocates no memory in `plan`.
pub trait Modulator: Send {
    /// Which modulator this is.
    fn kind(&self) -> ModulatorKind;

    /// Plans the next control interval for the assignment `u` (after dead-zone handling, newtons,
    /// length n), continuing from the internal state, and overwrites `plan` completely.
    fn plan(&mut self, u: &[f64], plan: &mut SlotPlan);

    /// Back to the state after construction.
    fn reset(&mut self);

    /// Thruster `i` is unavailable for the coming interval (or the interval's command is
    /// invalid, which blanks every thruster): its channel goes back to rest, so
    /// that it does not fire on state charged while it was available (a sigma-delta integrator
    /// or a PWPF filter above its threshold, a PWPF interlock running into the interval) nor
    /// pay that impulse back when it returns, after the allocator has already given its share
    /// to the others. Stateless modulators need nothing (their assignment of 0 is off).
    fn release(&mut self, _i: usize) {}

    /// Appends the internal state as numbers (for FMU state save/serialize).
    fn save_state(&self, out: &mut Vec<f64>);

    /// Restores a state written by `save_state`; false when `state` does not fit.
    fn load_state(&mut self, state: &[f64]) -> bool;
}

/// Plans one control interval the way the pipeline does ([`crate::Tmf`], `tmf allocate`): an
/// unavailable thruster never fires (its channel rests, [`Modulator::release`], and its slots are
/// off), and an interval whose command was invalid (NaN or infinite, `valid = false`) is all-off
/// with every channel at rest, so that nothing a PWPF filter or sigma-delta integrator would have
/// fired inside it runs on into the next interval as a pulse shorter than `t_mib`. The modulator
/// still plans the interval's assignment `u` (zero for an invalid one), so that its clock (the
/// sigma-delta block phase) keeps step. Allocates nothing.
pub fn plan_interval(
    modulator: &mut dyn Modulator,
    u: &[f64],
    available: &[bool],
    valid: bool,
    plan: &mut SlotPlan,
) {
    for (i, &up) in available.iter().enumerate() {
        if !valid || !up {
            modulator.release(i);
        }
    }
    modulator.plan(u, plan);
    if !valid {
        plan.clear();
        return;
    }
    for (i, &up) in available.iter().enumerate() {
        if !up {
            plan.clear_thruster(i);
        }
    }
}

/// Builds the modulator `kind` for `n` thrusters. Validates the settings first
/// ([`TmfSettings::validate`], [`TmfSettings::check_plan_size`]) so that a library caller's
/// unvalidated settings give an error naming the setting, not a modulator computing with NaN
/// slot counts; checks that only concern one modulator are done here too.
pub fn build(
    kind: ModulatorKind,
    settings: &TmfSettings,
    n: usize,
) -> Result<Box<dyn Modulator>, SettingsError> {
    settings.validate()?;
    settings.check_plan_size(n)?;
    Ok(match kind {
        ModulatorKind::Ideal => Box::new(ideal::Ideal::new(settings, n)?),
        ModulatorKind::BangBang => Box::new(bang_bang::BangBang::new(settings, n)?),
        ModulatorKind::Pwm => Box::new(pwm::Pwm::new(settings, n)?),
        ModulatorKind::Pwpf => Box::new(pwpf::Pwpf::new(settings, n)?),
        ModulatorKind::SigmaDelta => Box::new(sigma_delta::SigmaDelta::new(settings, n)?),
    })
}
