//! Settings of the TMF with documented defaults, their validation and the derived timing values.
//!
//! Derived quantities (thesis section 2.4.2):
//! - `u_dead = f_ctrl * t_mib * u_max` (eq. 2.50): the smallest assignment a PWM can fire for
//!   `t_mib`; zero for bang-bang (section 2.4.1, which fires whole intervals).
//! - `n_disc = f_pwm / f_ctrl` (eq. 2.52): PWM slots per control interval, an integer.
//! - `u_disc = u_max * f_ctrl / f_pwm` (eq. 2.53): thrust of one slot averaged over an interval.

use crate::kinds::{Method, ModulatorKind};
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Relative tolerance for `f_pwm / f_ctrl` to count as an integer.
const INTEGER_RATIO_TOLERANCE: f64 = 1e-9;

/// An invalid setting, naming it and its value.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SettingsError {
    #[error("{name} = {value} is invalid: {reason}")]
    Invalid {
        name: &'static str,
        value: f64,
        reason: String,
    },
    #[error("f_ctrl = {f_ctrl} Hz exceeds 1/t_mib = {max} Hz (eq. 2.48/2.51): a thruster could not stay open for t_mib within one control interval")]
    ControlTooFast { f_ctrl: f64, max: f64 },
    #[error("f_pwm = {f_pwm} Hz is below f_ctrl = {f_ctrl} Hz (eq. 2.52 needs f_pwm >= f_ctrl)")]
    PwmSlowerThanControl { f_pwm: f64, f_ctrl: f64 },
    #[error("n_disc = f_pwm / f_ctrl = {ratio} is not an integer (eq. 2.52): choose f_pwm as a whole multiple of f_ctrl")]
    NonIntegerSlots { ratio: f64 },
    #[error("{method} needs antagonistic thruster pairs and layout '{layout}' has none for thruster '{thruster}'")]
    NoAntagonist {
        method: &'static str,
        layout: String,
        thruster: String,
    },
}

/// Weights and tolerances of the allocation methods (thesis section 2.5.1 defaults).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AllocSettings {
    /// Fuel weight k1 per newton of thrust (eqs. 2.12, 2.16). Default 1.
    pub k1: f64,
    /// Weight k2 per active thruster in the MILP (eq. 2.16). Default 0.01.
    pub k2: f64,
    /// Fuel weight k of the QP (eq. 2.41): QP1 uses 0.01 (default), QP2 0.001.
    pub qp_k: f64,
    /// Diagonal of the QP wrench weight W (eq. 2.39), forces then torques. Default all ones.
    pub qp_weights: [f64; 6],
    /// MILP3 tolerated force deviation toward smaller magnitude [N] (eq. 2.19). Default 0.1.
    pub milp_tol_force: f64,
    /// MILP3 tolerated torque deviation toward smaller magnitude [N m] (eq. 2.19). Default 0.1.
    pub milp_tol_torque: f64,
    /// Small constant c_num of the big-M flags (eq. 2.23), as a fraction of u_disc. Default 0.01.
    pub c_num_fraction: f64,
    /// Work bound of the MILP search in branch-and-bound nodes (node LPs) per solve: 0 (the
    /// default) is unlimited and exact; when a limit is reached, the best assignment found so far
    /// is used with status `suboptimal` (or, if there is none yet, the sign-preserving QP).
    pub milp_node_limit: u64,
}

impl Default for AllocSettings {
    fn default() -> Self {
        AllocSettings {
            k1: 1.0,
            k2: 0.01,
            qp_k: 0.01,
            qp_weights: [1.0; 6],
            milp_tol_force: 0.1,
            milp_tol_torque: 0.1,
            c_num_fraction: 0.01,
            milp_node_limit: 0,
        }
    }
}

/// Tuning of the modulators.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ModSettings {
    /// Bang-bang cut-off u_cut [N] (eq. 2.49). Default 0: fire every positive assignment.
    pub u_cut: f64,
    /// PWPF minimal input r_min as a fraction of u_max (section 2.4.3, eq. 2.64). Default 0.1.
    pub r_min: f64,
}

impl Default for ModSettings {
    fn default() -> Self {
        ModSettings {
            u_cut: 0.0,
            r_min: 0.1,
        }
    }
}

/// Everything that parameterises a TMF instance. Defaults are the FMU's: 10 N thrusters with
/// t_mib = 15 ms, f_ctrl = 10/3 Hz, f_pwm = 1000/3 Hz, MILP1 allocation and PWM.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TmfSettings {
    /// Nominal thrust of every thruster [N]. Default 10.
    pub u_max: f64,
    /// Minimal valve-open time [s]. Default 0.015.
    pub t_mib: f64,
    /// Control (allocation) frequency [Hz]. Default 10/3.
    pub f_ctrl: f64,
    /// PWM slot frequency [Hz], a whole multiple of `f_ctrl`. Default 1000/3.
    pub f_pwm: f64,
    /// Allocation method. Default `milp`.
    pub method: Method,
    /// Modulator. Default `pwm`.
    pub modulator: ModulatorKind,
    pub alloc: AllocSettings,
    pub modulation: ModSettings,
}

impl Default for TmfSettings {
    fn default() -> Self {
        TmfSettings {
            u_max: 10.0,
            t_mib: 0.015,
            f_ctrl: 10.0 / 3.0,
            f_pwm: 1000.0 / 3.0,
            method: Method::Milp,
            modulator: ModulatorKind::Pwm,
            alloc: AllocSettings::default(),
            modulation: ModSettings::default(),
        }
    }
}

/// `Ok` when `value` is finite and > 0, else an error naming the setting.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<(), SettingsError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(SettingsError::Invalid {
            name,
            value,
            reason: "must be a finite number > 0".into(),
        })
    }
}

/// `Ok` when `value` is finite and >= 0, else an error naming the setting.
pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<(), SettingsError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(SettingsError::Invalid {
            name,
            value,
            reason: "must be a finite number >= 0".into(),
        })
    }
}

impl TmfSettings {
    /// Checks every setting and their combinations; the error names the offending setting.
    pub fn validate(&self) -> Result<(), SettingsError> {
        positive("u_max", self.u_max)?;
        positive("t_mib", self.t_mib)?;
        positive("f_ctrl", self.f_ctrl)?;
        positive("f_pwm", self.f_pwm)?;
        let max = 1.0 / self.t_mib;
        if self.f_ctrl > max * (1.0 + INTEGER_RATIO_TOLERANCE) {
            return Err(SettingsError::ControlTooFast {
                f_ctrl: self.f_ctrl,
                max,
            });
        }
        if self.f_pwm < self.f_ctrl * (1.0 - INTEGER_RATIO_TOLERANCE) {
            return Err(SettingsError::PwmSlowerThanControl {
                f_pwm: self.f_pwm,
                f_ctrl: self.f_ctrl,
            });
        }
        let ratio = self.f_pwm / self.f_ctrl;
        if (ratio - ratio.round()).abs() > INTEGER_RATIO_TOLERANCE * ratio {
            return Err(SettingsError::NonIntegerSlots { ratio });
        }
        let a = &self.alloc;
        non_negative("k1", a.k1)?;
        non_negative("k2", a.k2)?;
        non_negative("qp_k", a.qp_k)?;
        for w in a.qp_weights {
            positive("qp_weights", w)?;
        }
        non_negative("milp_tol_force", a.milp_tol_force)?;
        non_negative("milp_tol_torque", a.milp_tol_torque)?;
        positive("c_num_fraction", a.c_num_fraction)?;
        if a.c_num_fraction >= 1.0 {
            return Err(SettingsError::Invalid {
                name: "c_num_fraction",
                value: a.c_num_fraction,
                reason: "must be < 1 (eq. 2.23: c_num < u_dead)".into(),
            });
        }
        non_negative("u_cut", self.modulation.u_cut)?;
        if self.modulation.u_cut >= self.u_max {
            return Err(SettingsError::Invalid {
                name: "u_cut",
                value: self.modulation.u_cut,
                reason: format!("must be below u_max = {}", self.u_max),
            });
        }
        let r_min = self.modulation.r_min;
        if !(r_min.is_finite() && r_min > 0.0 && r_min < 1.0) {
            return Err(SettingsError::Invalid {
                name: "r_min",
                value: r_min,
                reason: "must lie in (0, 1) (fraction of u_max, eq. 2.64)".into(),
            });
        }
        Ok(())
    }

    /// `n_disc = f_pwm / f_ctrl` (eq. 2.52), rounded to the integer it must be.
    pub fn n_disc(&self) -> u64 {
        (self.f_pwm / self.f_ctrl).round().max(1.0) as u64
    }

    /// Slots a pulse of `t_mib` needs: `ceil(t_mib * f_pwm)` (robust to rounding of the product).
    pub fn n_mib(&self) -> u64 {
        let slots = self.t_mib * self.f_pwm;
        ((slots - 1e-9 * slots.max(1.0)).ceil()).max(1.0) as u64
    }

    /// The dead zone `u_dead` of the configured modulator: the smallest assignment it can carry
    /// out, below which allocators cut (section 2.1.2: "u_dead is also depending on the signal
    /// modulation"):
    /// - `pwm` and `ideal` (a PWM of infinite resolution): `f_ctrl t_mib u_max` (eq. 2.50);
    /// - `bang_bang`: 0, every positive assignment fires a whole interval (section 2.4.1);
    /// - `pwpf`: `r_min u_max`, the analogy of eq. 4.51; the interlock guarantees `t_mib`;
    /// - `sigma_delta`: 0, clocking at `1/t_mib` guarantees `t_mib` (eq. 2.66) and any
    ///   assignment is delivered on average.
    pub fn u_dead(&self) -> f64 {
        match self.modulator {
            ModulatorKind::BangBang | ModulatorKind::SigmaDelta => 0.0,
            ModulatorKind::Pwpf => self.modulation.r_min * self.u_max,
            ModulatorKind::Pwm | ModulatorKind::Ideal => self.f_ctrl * self.t_mib * self.u_max,
        }
    }

    /// `u_disc = u_max f_ctrl / f_pwm` (eq. 2.53).
    pub fn u_disc(&self) -> f64 {
        self.u_max / self.n_disc() as f64
    }

    /// Length of one control interval [s].
    pub fn t_ctrl(&self) -> f64 {
        1.0 / self.f_ctrl
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_give_the_thesis_numbers() {
        let s = TmfSettings::default();
        s.validate().unwrap();
        assert_eq!(s.n_disc(), 100);
        assert_eq!(s.n_mib(), 5);
        assert!(
            (s.u_dead() - 0.5).abs() < 1e-12,
            "section 2.5.3: u_dead = 0.5 N at 3.33 Hz"
        );
        assert!(
            (s.u_disc() - 0.1).abs() < 1e-12,
            "section 2.5.3: u_disc = 0.1 N"
        );
    }

    #[test]
    fn invalid_settings_name_the_setting() {
        let mut s = TmfSettings {
            u_max: -1.0,
            ..Default::default()
        };
        assert!(s.validate().unwrap_err().to_string().contains("u_max"));
        s.u_max = 10.0;
        s.f_ctrl = 100.0;
        assert!(matches!(
            s.validate(),
            Err(SettingsError::ControlTooFast { .. })
        ));
        s.f_ctrl = 10.0;
        s.f_pwm = 5.0;
        assert!(matches!(
            s.validate(),
            Err(SettingsError::PwmSlowerThanControl { .. })
        ));
        s.f_pwm = 25.0;
        assert!(matches!(
            s.validate(),
            Err(SettingsError::NonIntegerSlots { .. })
        ));
        s.f_pwm = f64::NAN;
        assert!(s.validate().unwrap_err().to_string().contains("f_pwm"));
    }
}
