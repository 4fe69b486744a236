//! Pulse-width modulation adapted to thrusters (thesis section 2.4.2, eqs. 2.50-2.54).
//!
//! Per control interval and thruster:
//! 1. assignments below `u_dead = f_ctrl t_mib u_max` (eq. 2.50) are set to zero;
//! 2. the pulse length is `n_on = floor(n_disc u_i / u_max)` slots (eq. 2.54, `n_disc` of
//!    eq. 2.52), so the delivered mean thrust is `n_on u_disc` (eq. 2.53);
//! 3. when `t_mib f_pwm` is not an integer, `u_dead` can give `0 < n_on < n_mib`; such pulses
//!    are lengthened to `n_mib = ceil(t_mib f_pwm)` slots so that none is shorter than `t_mib`
//!    (`n_on = 0` stays 0: when `t_mib` is shorter than a slot, `[u_dead, u_disc)` fires nothing);
//! 4. the pulse is centred in the interval (recommended by the thesis' ref. \[34\]): slots
//!    `[floor((n_disc - n_on) / 2), floor((n_disc - n_on) / 2) + n_on)`.
//!
//! Intervals are independent, so the modulator has no state.

use super::ideal::thrust_fraction;
use super::{Modulator, ModulatorKind, SlotPlan};
use crate::settings::{SettingsError, TmfSettings};

/// Relative guard against floating error: `u = u_dead` must give exactly the `t_mib` slot count
/// although `f_ctrl t_mib u_max` and `n_disc u / u_max` round differently (a few ulps). Kept far
/// below any deliberate offset: at 1e-9, `u_dead (1 - 1e-9)` still fired `n_mib` slots and
/// `u_max (1 - 1e-10)` the whole interval at `n_disc = 1000` instead of eq. 2.54's floor.
const RELATIVE_GUARD: f64 = 1e-12;

/// Centred pulse-width modulation on the slot clock `f_pwm`.
#[derive(Debug, Clone)]
pub struct Pwm {
    u_max: f64,
    u_dead: f64,
    n_disc: usize,
    n_mib: usize,
    n: usize,
}

impl Pwm {
    /// PWM for `n` thrusters. The dead zone is the PWM one of eq. 2.50, whichever modulator
    /// `settings.modulator` names.
    pub fn new(settings: &TmfSettings, n: usize) -> Result<Self, SettingsError> {
        let as_pwm = TmfSettings {
            modulator: ModulatorKind::Pwm,
            ..settings.clone()
        };
        Ok(Pwm {
            u_max: settings.u_max,
            u_dead: as_pwm.u_dead(),
            n_disc: settings.n_disc() as usize,
            n_mib: settings.n_mib() as usize,
            n,
        })
    }

    /// Number of on-slots for the assignment `u` \[N\] (eqs. 2.50 and 2.54, lengthened to `n_mib`).
    pub fn on_slots(&self, u: f64) -> usize {
        let below_dead_zone = u.is_nan() || u < self.u_dead * (1.0 - RELATIVE_GUARD);
        if below_dead_zone || u <= 0.0 {
            return 0;
        }
        let exact = self.n_disc as f64 * thrust_fraction(u, self.u_max);
        let floored = (exact * (1.0 + RELATIVE_GUARD)).floor() as usize;
        if floored == 0 {
            // Eq. 2.54 rounds down to no pulse: with `t_mib` shorter than a slot, `u_dead`
            // lies below `u_disc`, and `[u_dead, u_disc)` must not become a whole slot (at
            // `n_disc = 1` that fired the full interval for any `u >= u_dead`, not the
            // bang-bang with `u_cut = u_max` of section 2.4.2).
            return 0;
        }
        // No pulse shorter than t_mib; `min` last so that nothing can exceed the interval.
        floored.max(self.n_mib).min(self.n_disc)
    }

    /// First on-slot of a centred pulse of `n_on` slots.
    pub fn first_on_slot(&self, n_on: usize) -> usize {
        (self.n_disc - n_on) / 2
    }
}

impl Modulator for Pwm {
    fn kind(&self) -> ModulatorKind {
        ModulatorKind::Pwm
    }

    fn plan(&mut self, u: &[f64], plan: &mut SlotPlan) {
        plan.clear();
        let thrusters = self.n.min(u.len()).min(plan.n());
        let slots = plan.n_disc().min(self.n_disc);
        for (i, &u_i) in u.iter().enumerate().take(thrusters) {
            let n_on = self.on_slots(u_i);
            let first = self.first_on_slot(n_on);
            for slot in first..(first + n_on).min(slots) {
                plan.set(slot, i, 1.0);
            }
        }
    }

    fn reset(&mut self) {}

    fn save_state(&self, _out: &mut Vec<f64>) {}

    fn load_state(&mut self, state: &[f64]) -> bool {
        state.is_empty()
    }
}
