//! The `ideal` modulator: no modulation at all (thesis section 2.4, eq. 2.46 with
//! `ū_i = u_i`). Every slot carries the open fraction `u_i / u_max`, so the mean thrust of the
//! interval equals the assignment exactly.
//!
//! It models a throttleable thruster, not a valve: levels lie anywhere in `[0, 1]` and the
//! minimum-impulse-bit property (`t_mib`) does not apply. It is the reference against which the
//! real-valve modulators are compared.

use super::{Modulator, ModulatorKind, SlotPlan};
use crate::settings::{SettingsError, TmfSettings};

/// Assignment `u` [N] as a fraction `r = u / u_max` of full thrust, clamped to `[0, 1]`;
/// non-finite inputs count as 0 (off), so no bad input can open a valve or panic.
pub(super) fn thrust_fraction(u: f64, u_max: f64) -> f64 {
    let r = u / u_max;
    if r.is_nan() {
        0.0
    } else {
        r.clamp(0.0, 1.0)
    }
}

/// Writes `level_of(i)` into every slot for the thrusters `u` covers and zero for the rest.
/// Shared by the stateless modulators.
pub(super) fn fill_constant_levels(
    plan: &mut SlotPlan,
    thrusters: usize,
    level_of: impl Fn(usize) -> f64,
) {
    let planned = thrusters.min(plan.n());
    for slot in 0..plan.n_disc() {
        for i in 0..plan.n() {
            let level = if i < planned { level_of(i) } else { 0.0 };
            plan.set(slot, i, level);
        }
    }
}

/// No modulation: the assignment is delivered as a continuous open fraction.
#[derive(Debug, Clone)]
pub struct Ideal {
    u_max: f64,
    n: usize,
}

impl Ideal {
    /// The ideal modulator for `n` thrusters of `settings.u_max`.
    pub fn new(settings: &TmfSettings, n: usize) -> Result<Self, SettingsError> {
        Ok(Ideal {
            u_max: settings.u_max,
            n,
        })
    }
}

impl Modulator for Ideal {
    fn kind(&self) -> ModulatorKind {
        ModulatorKind::Ideal
    }

    fn plan(&mut self, u: &[f64], plan: &mut SlotPlan) {
        let thrusters = self.n.min(u.len());
        fill_constant_levels(plan, thrusters, |i| thrust_fraction(u[i], self.u_max));
    }

    fn reset(&mut self) {}

    fn save_state(&self, _out: &mut Vec<f64>) {}

    fn load_state(&mut self, state: &[f64]) -> bool {
        state.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_slot_carries_the_assignment_fraction() {
        let settings = TmfSettings::default();
        let mut ideal = Ideal::new(&settings, 4).unwrap();
        let mut plan = SlotPlan::new(4, settings.n_disc() as usize);
        ideal.plan(&[2.5, 0.0, 12.0, f64::NAN], &mut plan);
        for slot in 0..plan.n_disc() {
            assert_eq!(plan.slot(slot), &[0.25, 0.0, 1.0, 0.0]);
        }
        assert_eq!(plan.mean_level(0) * settings.u_max, 2.5);
    }
}
