//! First-order sigma-delta modulator (thesis section 2.4.4, Fig. 2.9), one per thruster.
//!
//! An integrator accumulates the error `r - U` between the input `r = u / u_max` and the
//! output `U`, and a comparator decides the output. The decision clock is `f_act = 1 / t_mib`
//! (eq. 2.66): each decision is held for a block of `n_mib = ceil(t_mib f_pwm)` slots, so no
//! pulse is shorter than `t_mib` even for changing inputs (when `t_mib f_pwm` is not an integer
//! the block is slightly longer than `t_mib`). The block phase runs continuously across control
//! intervals; the integrator is updated every slot, so an input change in the middle of a block
//! is accounted for exactly.
//!
//! Comparator and initial state: the integrator is kept in slots, the output switches on at a
//! block start when the integrator is at least half a block (`n_mib / 2`, midway between the
//! two output levels), and everything starts at zero (integrator 0, off, block phase 0). Then
//! for a constant input the integrator stays within `[n_mib (r - 1/2), n_mib (r + 1/2))`, so the
//! mean output over `N` blocks differs from `r` by less than `1/N`, and `r = 1/2` gives the
//! regular on/off pattern with period `2 t_mib` stated in section 2.4.4.

use super::ideal::thrust_fraction;
use super::{Modulator, ModulatorKind, SlotPlan};
use crate::settings::{SettingsError, TmfSettings};

/// Sigma-delta modulators for n thrusters, sharing one block clock.
#[derive(Debug, Clone)]
pub struct SigmaDelta {
    u_max: f64,
    block_slots: usize,
    /// Slot index within the current block, `0..block_slots`.
    phase: usize,
    /// Integrated error `sum (r - U)` per thruster, in slots.
    integrators: Vec<f64>,
    /// Held comparator decision per thruster.
    outputs: Vec<bool>,
}

impl SigmaDelta {
    /// Sigma-delta modulators for `n` thrusters clocked at `f_act = f_pwm / n_mib` (eq. 2.66).
    pub fn new(settings: &TmfSettings, n: usize) -> Result<Self, SettingsError> {
        Ok(SigmaDelta {
            u_max: settings.u_max,
            block_slots: settings.n_mib() as usize,
            phase: 0,
            integrators: vec![0.0; n],
            outputs: vec![false; n],
        })
    }

    /// Comparator: on when the integrator holds at least half a block.
    fn decide(&self, integrator: f64) -> bool {
        integrator >= 0.5 * self.block_slots as f64
    }
}

impl Modulator for SigmaDelta {
    fn kind(&self) -> ModulatorKind {
        ModulatorKind::SigmaDelta
    }

    fn plan(&mut self, u: &[f64], plan: &mut SlotPlan) {
        plan.clear();
        for i in 0..self.integrators.len() {
            let r = u
                .get(i)
                .map_or(0.0, |&u_i| thrust_fraction(u_i, self.u_max));
            for slot in 0..plan.n_disc() {
                if (self.phase + slot) % self.block_slots == 0 {
                    self.outputs[i] = self.decide(self.integrators[i]);
                }
                let on = self.outputs[i];
                self.integrators[i] += r - if on { 1.0 } else { 0.0 };
                if on && i < plan.n() {
                    plan.set(slot, i, 1.0);
                }
            }
        }
        self.phase = (self.phase + plan.n_disc()) % self.block_slots;
    }

    /// Integrator of thruster `i` back to 0 and its output off; the shared block clock runs on.
    fn release(&mut self, i: usize) {
        if let (Some(integrator), Some(output)) =
            (self.integrators.get_mut(i), self.outputs.get_mut(i))
        {
            *integrator = 0.0;
            *output = false;
        }
    }

    fn reset(&mut self) {
        self.phase = 0;
        self.integrators.fill(0.0);
        self.outputs.fill(false);
    }

    /// Layout: block phase, then the integrators, then the outputs (0 or 1).
    fn save_state(&self, out: &mut Vec<f64>) {
        out.push(self.phase as f64);
        out.extend_from_slice(&self.integrators);
        out.extend(self.outputs.iter().map(|&on| if on { 1.0 } else { 0.0 }));
    }

    fn load_state(&mut self, state: &[f64]) -> bool {
        let n = self.integrators.len();
        if state.len() != 1 + 2 * n {
            return false;
        }
        let (phase, rest) = (state[0], &state[1..]);
        let (integrators, outputs) = rest.split_at(n);
        let valid = phase.fract() == 0.0
            && (0.0..self.block_slots as f64).contains(&phase)
            && integrators.iter().all(|v| v.is_finite())
            && outputs.iter().all(|&y| y == 0.0 || y == 1.0);
        if valid {
            self.phase = phase as usize;
            self.integrators.copy_from_slice(integrators);
            for (output, &y) in self.outputs.iter_mut().zip(outputs) {
                *output = y == 1.0;
            }
        }
        valid
    }
}
