//! Bang-bang modulation (thesis section 2.4.1, eq. 2.49): a thruster whose assignment exceeds
//! the cut-off `u_cut` fires for the whole control interval, otherwise it stays off.
//!
//! Pulses are whole intervals, so `f_ctrl <= 1/t_mib` (eq. 2.48) guarantees that none is
//! shorter than `t_mib`; the constructor re-checks this in slots (`n_disc >= n_mib`). The
//! modulator is stateless: every interval is decided from its own assignment.

use super::ideal::fill_constant_levels;
use super::{Modulator, ModulatorKind, SlotPlan};
use crate::settings::{SettingsError, TmfSettings};

/// Full-interval firing above `u_cut` (eq. 2.49).
#[derive(Debug, Clone)]
pub struct BangBang {
    u_cut: f64,
    n: usize,
}

impl BangBang {
    /// Bang-bang modulator for `n` thrusters with the cut-off `settings.modulation.u_cut`.
    pub fn new(settings: &TmfSettings, n: usize) -> Result<Self, SettingsError> {
        if settings.n_disc() < settings.n_mib() {
            return Err(SettingsError::ControlTooFast {
                f_ctrl: settings.f_ctrl,
                max: 1.0 / settings.t_mib,
            });
        }
        Ok(BangBang {
            u_cut: settings.modulation.u_cut,
            n,
        })
    }

    /// Eq. 2.49: on (1) when `u > u_cut`, else off; NaN is off.
    fn level(&self, u: f64) -> f64 {
        if u > self.u_cut {
            1.0
        } else {
            0.0
        }
    }
}

impl Modulator for BangBang {
    fn kind(&self) -> ModulatorKind {
        ModulatorKind::BangBang
    }

    fn plan(&mut self, u: &[f64], plan: &mut SlotPlan) {
        let thrusters = self.n.min(u.len());
        fill_constant_levels(plan, thrusters, |i| self.level(u[i]));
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
    fn fires_whole_intervals_strictly_above_the_cut_off() {
        let mut settings = TmfSettings::default();
        settings.modulation.u_cut = 1.0;
        let mut bang_bang = BangBang::new(&settings, 4).unwrap();
        let mut plan = SlotPlan::new(4, settings.n_disc() as usize);
        bang_bang.plan(&[1.0, 1.0 + 1e-12, 0.0, 10.0], &mut plan);
        for slot in 0..plan.n_disc() {
            assert_eq!(plan.slot(slot), &[0.0, 1.0, 0.0, 1.0]);
        }
    }
}
