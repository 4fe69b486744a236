//! Pulse-width pulse-frequency modulator (thesis section 2.4.3), one per thruster, stepped on
//! the PWM slot clock (`t_act = 1 / f_pwm`).
//!
//! Structure (Fig. 2.5/2.8): the error `e = r - U` between the input `r = u / u_max` and the
//! fed-back output `U` drives the first-order pre-filter `K_m / (tau_m s + 1)` (eq. 2.55) whose
//! value `f` feeds a Schmitt trigger: on when `f > d`, off when `f < d - h`.
//!
//! Tuning (one parameter, `r_min`):
//! - `U_m = 1` for inputs `r` in `[0, 1]`;
//! - `K_m = 1`, so `d = K_m r_min = r_min` (eq. 2.56);
//! - `h = d` (eq. 2.63): the off threshold is 0 and `r_max = U_m` (eq. 2.57);
//! - `tau_m = -t_mib / ln(1 - h / (K_m U_m))` (eq. 2.62), so the shortest static pulse (at
//!   `r_c -> r_min`) lasts exactly `t_mib`; static on/off times then follow eq. 2.64.
//!
//! The filter is discretised with Tustin (eq. 2.65) at `t_act`:
//! `f_k = a f_(k-1) + b (e_k + e_(k-1))`, `a = (c - 1)/(c + 1)`, `b = K_m/(c + 1)`,
//! `c = 2 tau_m / t_act`. Valves switch only at slot boundaries, so the error is constant over
//! a slot and both trapezoid samples of slot `k-1` are its held value `r_(k-1) - U_(k-1)`:
//! `f_k = a f_(k-1) + (1 - a) K_m (r_(k-1) - U_(k-1))`. The trigger decides `U_k` from `f_k`, the
//! filter value at the start of slot `k`. (Taking the second sample from the slot before
//! would add half a slot of feedback delay; the algebraic loop never arises.)
//!
//! Dynamic interlock (section 2.4.3, "Dynamic PWPF Modulator"): after a rising edge the output
//! stays on for at least `n_mib = ceil(t_mib f_pwm)` slots even if the off condition is met
//! earlier, so changing inputs cannot produce pulses shorter than `t_mib`.
//!
//! State per thruster (filter value, output, slots on since the rising edge)
//! carries across control intervals; it starts at rest (`f = 0`, off), which with `d = h` is
//! already the tuned-in state of eq. 2.59.

use super::ideal::thrust_fraction;
use super::{Modulator, ModulatorKind, SlotPlan};
use crate::settings::{SettingsError, Shown, TmfSettings};

/// Pre-filter gain `K_m` (our choice, see module doc).
pub const FILTER_GAIN: f64 = 1.0;
/// Trigger output `U_m` when on (inputs are fractions of `u_max`).
pub const OUTPUT_ON: f64 = 1.0;

/// Numbers saved per thruster by `save_state`.
const STATE_PER_THRUSTER: usize = 3;

/// State of one thruster's modulator.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Channel {
    filter: f64,
    on: bool,
    /// Slots on since the rising edge, saturating at `n_mib`.
    slots_on: usize,
}

/// Discrete pre-filter and Schmitt trigger with interlock, shared by all thrusters.
#[derive(Debug, Clone)]
struct Trigger {
    n_mib: usize,
    switch_on: f64,
    switch_off: f64,
    pole: f64,
}

/// PWPF modulators for n thrusters.
#[derive(Debug, Clone)]
pub struct Pwpf {
    u_max: f64,
    trigger: Trigger,
    channels: Vec<Channel>,
}

impl Pwpf {
    /// PWPF with `d = h = r_min`, `K_m = 1`, `tau_m` from eq. 2.62. Fails with `r_min` named when
    /// the Tustin pole would be negative (`tau_m < t_act / 2`): the discrete filter would ring
    /// instead of approximating eq. 2.55.
    pub fn new(settings: &TmfSettings, n: usize) -> Result<Self, SettingsError> {
        let r_min = settings.modulation.r_min;
        let switch_on = FILTER_GAIN * r_min;
        let hysteresis = switch_on;
        let tau_m = Self::time_constant(settings.t_mib, hysteresis);
        let t_act = 1.0 / settings.f_pwm;
        let c = 2.0 * tau_m / t_act;
        if !c.is_finite() {
            return Err(SettingsError::Invalid {
                name: "r_min",
                value: r_min,
                reason: format!(
                    "gives tau_m = {} s (eq. 2.62), too long to discretise at the slot period \
                     1/f_pwm = {} s: raise r_min",
                    Shown(tau_m),
                    Shown(t_act)
                ),
            });
        }
        if c < 1.0 {
            return Err(SettingsError::Invalid {
                name: "r_min",
                value: r_min,
                reason: format!(
                    "gives tau_m = {} s (eq. 2.62), below half the slot period 1/f_pwm = {} s: \
                     lower r_min or raise f_pwm",
                    Shown(tau_m),
                    Shown(t_act)
                ),
            });
        }
        Ok(Pwpf {
            u_max: settings.u_max,
            trigger: Trigger {
                n_mib: settings.n_mib() as usize,
                switch_on,
                switch_off: switch_on - hysteresis,
                pole: (c - 1.0) / (c + 1.0),
            },
            channels: vec![Channel::default(); n],
        })
    }

    /// `tau_m = -t_mib / ln(1 - h / (K_m U_m))` (eq. 2.62). Below `x = h / (K_m U_m) = 1e-3`,
    /// `ln(1 - x)` is taken as `ln_1p(-x)`: `1 - x` rounds to 1 for tiny `x`, which gave
    /// `ln = 0` and `tau_m = -inf` at `r_min = 1e-300` (and a relative error of 1e-4 at
    /// `r_min = 1e-12`); above, the plain formula is accurate to 2e-13 and keeps the results of
    /// ordinary settings bit for bit.
    pub fn time_constant(t_mib: f64, hysteresis: f64) -> f64 {
        let x = hysteresis / (FILTER_GAIN * OUTPUT_ON);
        let ln_one_minus_x = if x < 1e-3 {
            (-x).ln_1p()
        } else {
            (1.0 - x).ln()
        };
        -t_mib / ln_one_minus_x
    }
}

impl Trigger {
    /// Plays one slot with input `r`: the trigger decides the valve from the filter value at the
    /// slot start, then the filter integrates the slot's held error. Returns whether it is open.
    fn step(&self, channel: &mut Channel, r: f64) -> bool {
        self.switch(channel);
        let applied = if channel.on { OUTPUT_ON } else { 0.0 };
        let held_error = r - applied;
        channel.filter = self.pole * channel.filter + (1.0 - self.pole) * FILTER_GAIN * held_error;
        channel.on
    }

    /// Schmitt trigger (on above `d`, off below `d - h`) with the `n_mib` interlock.
    fn switch(&self, channel: &mut Channel) {
        if channel.on {
            let interlocked = channel.slots_on < self.n_mib;
            if !interlocked && channel.filter < self.switch_off {
                channel.on = false;
                channel.slots_on = 0;
            } else {
                channel.slots_on = (channel.slots_on + 1).min(self.n_mib);
            }
        } else if channel.filter > self.switch_on {
            channel.on = true;
            channel.slots_on = 1;
        }
    }

    /// A channel from the numbers `save_state` wrote, or `None` when they are not a valid state.
    fn channel_from(&self, numbers: &[f64]) -> Option<Channel> {
        let [filter, on, slots_on] = numbers else {
            return None;
        };
        let valid = filter.is_finite()
            && (*on == 0.0 || *on == 1.0)
            && slots_on.fract() == 0.0
            && (0.0..=self.n_mib as f64).contains(slots_on);
        valid.then_some(Channel {
            filter: *filter,
            on: *on == 1.0,
            slots_on: *slots_on as usize,
        })
    }
}

impl Modulator for Pwpf {
    fn kind(&self) -> ModulatorKind {
        ModulatorKind::Pwpf
    }

    fn plan(&mut self, u: &[f64], plan: &mut SlotPlan) {
        plan.clear();
        for (i, channel) in self.channels.iter_mut().enumerate() {
            let r = u
                .get(i)
                .map_or(0.0, |&u_i| thrust_fraction(u_i, self.u_max));
            for slot in 0..plan.n_disc() {
                if self.trigger.step(channel, r) && i < plan.n() {
                    plan.set(slot, i, 1.0);
                }
            }
        }
    }

    fn reset(&mut self) {
        self.channels.fill(Channel::default());
    }

    /// Filter, trigger and interlock of thruster `i` back to rest (a pulse in progress ends).
    fn release(&mut self, i: usize) {
        if let Some(channel) = self.channels.get_mut(i) {
            *channel = Channel::default();
        }
    }

    fn save_state(&self, out: &mut Vec<f64>) {
        for channel in &self.channels {
            let on = if channel.on { 1.0 } else { 0.0 };
            out.extend_from_slice(&[channel.filter, on, channel.slots_on as f64]);
        }
    }

    fn load_state(&mut self, state: &[f64]) -> bool {
        if state.len() != STATE_PER_THRUSTER * self.channels.len() {
            return false;
        }
        let parsed: Option<Vec<Channel>> = state
            .chunks_exact(STATE_PER_THRUSTER)
            .map(|numbers| self.trigger.channel_from(numbers))
            .collect();
        match parsed {
            Some(channels) => {
                self.channels.copy_from_slice(&channels);
                true
            }
            None => false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn settings(r_min: f64, t_mib: f64, f_pwm: f64) -> TmfSettings {
        let mut s = TmfSettings {
            t_mib,
            f_pwm,
            modulator: ModulatorKind::Pwpf,
            ..TmfSettings::default()
        };
        s.modulation.r_min = r_min;
        s
    }

    #[test]
    fn the_time_constant_is_accurate_for_tiny_r_min() {
        // -ln(1 - h) = h + h^2/2 + h^3/3 + ..., so tau_m = t_mib / (h (1 + h/2 + ...)).
        for h in [1e-300, 1e-100, 1e-12, 1e-8] {
            let series = 0.015 / (h * (1.0 + h / 2.0 + h * h / 3.0));
            let tau = Pwpf::time_constant(0.015, h);
            assert!(
                ((tau - series) / series).abs() < 1e-12,
                "h = {h}: {tau} vs {series}"
            );
        }
        // and the plain formula where it is exact enough
        for h in [1e-3_f64, 0.1, 0.5] {
            let exact = -0.015 / (-h).ln_1p();
            let tau = Pwpf::time_constant(0.015, h);
            assert!(
                ((tau - exact) / exact).abs() < 1e-12,
                "h = {h}: {tau} vs {exact}"
            );
        }
    }

    #[test]
    fn tiny_r_min_is_accepted_or_refused_with_the_right_advice() {
        // r_min = 1e-300 used to be refused with "tau_m = -inf s ... lower r_min".
        let mut pwpf = Pwpf::new(&settings(1e-300, 0.015, 1000.0), 1).unwrap();
        let mut plan = SlotPlan::new(1, 1);
        for _ in 0..10 {
            pwpf.plan(&[5.0], &mut plan);
            assert!(plan.slot(0).iter().all(|v| v.is_finite()));
        }
        // A time constant beyond the doubles: refused, naming r_min, advising to raise it.
        let e = Pwpf::new(&settings(1e-320, 1e6, 1e12), 1)
            .unwrap_err()
            .to_string();
        assert!(e.contains("r_min") && e.contains("raise r_min"), "{e}");
        assert!(!e.contains("lower r_min"), "{e}");
        // A time constant below half a slot: refused, advising to lower r_min.
        let e = Pwpf::new(&settings(0.9999, 0.015, 100.0), 1)
            .unwrap_err()
            .to_string();
        assert!(e.contains("lower r_min or raise f_pwm"), "{e}");
    }
}
