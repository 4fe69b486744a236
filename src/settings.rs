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
    /// Settings of `thr_force_mapping` (Basilisk's thrForceMapping, memo 000).
    pub thr_force_mapping: ThrForceMappingSettings,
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
            thr_force_mapping: ThrForceMappingSettings::default(),
        }
    }
}

/// Settings of `thr_force_mapping`, named as in Basilisk's thrForceMapping module (memo 000,
/// section 4 "User Guide"). Every default is the memo's.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ThrForceMappingSettings {
    /// The control-axis matrix `[C]` (memo eqs. 1, 26), body frame: row j is the unit axis c_j
    /// about which torque is controlled. 1 to 3 mutually orthogonal unit rows come first; unused
    /// rows are exactly zero (eq. 11). Default the identity: all three body axes.
    pub control_axes: [[f64; 3]; 3],
    /// thrForceSign s_F: +1 on-pulsing (ACS thrusters, nominally off), -1 off-pulsing (DV
    /// thrusters, nominally on at u_max; memo section 1.4). Default +1.
    pub thr_force_sign: i32,
    /// use2ndLoop: map again onto the thrusters the first solution uses (memo section 1.3).
    /// Off-pulsing always runs the second loop. Default false.
    pub use_2nd_loop: bool,
    /// angErrThresh (rad, memo section 1.5): when the saturated torque is more than this angle
    /// off the request, all forces are scaled down so that none exceeds u_max. Default 0: scale
    /// whenever saturation turns the torque at all; a value above pi never scales.
    pub ang_err_thresh: f64,
    /// epsilon (memo eqs. 22-25), in [0, 1): the smallest determinant of `[CD][CD]^T` that is
    /// inverted (else all forces are zero), also the smallest control-axis and torque norm used.
    /// Default 0.000515, the memo's value for a mean thruster distance of 1.3 m and alpha = 1 deg.
    pub epsilon: f64,
}

impl Default for ThrForceMappingSettings {
    fn default() -> Self {
        ThrForceMappingSettings {
            control_axes: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            thr_force_sign: 1,
            use_2nd_loop: false,
            ang_err_thresh: 0.0,
            epsilon: 0.000515,
        }
    }
}

/// Tolerance on the unit norm and the orthogonality of the control axes.
const AXIS_TOLERANCE: f64 = 1e-6;

impl ThrForceMappingSettings {
    /// Number N_c of control axes: the non-zero leading rows of `control_axes`.
    pub fn n_control_axes(&self) -> usize {
        self.control_axes
            .iter()
            .take_while(|row| row.iter().any(|v| *v != 0.0))
            .count()
    }

    /// Checks the settings; the error names the offending one.
    pub fn validate(&self) -> Result<(), SettingsError> {
        self.validate_control_axes()?;
        if self.thr_force_sign != 1 && self.thr_force_sign != -1 {
            return Err(SettingsError::Invalid {
                name: "thr_force_sign",
                value: f64::from(self.thr_force_sign),
                reason: "must be +1 (on-pulsing) or -1 (off-pulsing)".into(),
            });
        }
        non_negative("ang_err_thresh", self.ang_err_thresh)?;
        non_negative("epsilon", self.epsilon)?;
        if self.epsilon >= 1.0 {
            return Err(SettingsError::Invalid {
                name: "epsilon",
                value: self.epsilon,
                reason: "must be < 1: the module counts only control axes whose norm (1) exceeds \
                         epsilon, and refuses to run without one"
                    .into(),
            });
        }
        Ok(())
    }

    /// 1 to 3 leading unit rows, mutually orthogonal, the rest exactly zero.
    fn validate_control_axes(&self) -> Result<(), SettingsError> {
        let invalid = |value: f64, reason: String| SettingsError::Invalid {
            name: "control_axes",
            value,
            reason,
        };
        let rows = &self.control_axes;
        if let Some(v) = rows.iter().flatten().find(|v| !v.is_finite()) {
            return Err(invalid(*v, "has a component that is not finite".into()));
        }
        let n = self.n_control_axes();
        if n == 0 {
            return Err(invalid(
                0.0,
                "needs at least one non-zero axis (row 1 is zero)".into(),
            ));
        }
        if let Some(j) = (n..3).find(|&j| rows[j].iter().any(|v| *v != 0.0)) {
            return Err(invalid(
                norm3(&rows[j]),
                format!(
                    "axis {} follows a zero axis: give the used axes first, unused rows zero",
                    j + 1
                ),
            ));
        }
        for (j, row) in rows.iter().enumerate().take(n) {
            let norm = norm3(row);
            if (norm - 1.0).abs() > AXIS_TOLERANCE {
                return Err(invalid(
                    norm,
                    format!("axis {} has norm {norm}, it must be a unit vector", j + 1),
                ));
            }
            for (k, other) in rows.iter().enumerate().take(j) {
                let dot = dot3(row, other);
                if dot.abs() > AXIS_TOLERANCE {
                    return Err(invalid(
                        dot,
                        format!(
                            "axes {} and {} are not orthogonal (dot product {dot})",
                            k + 1,
                            j + 1
                        ),
                    ));
                }
            }
        }
        Ok(())
    }
}

fn dot3(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn norm3(a: &[f64; 3]) -> f64 {
    dot3(a, a).sqrt()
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
        a.thr_force_mapping.validate()?;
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

    #[test]
    fn thr_force_mapping_defaults_are_the_memo_values_and_validate() {
        let t = ThrForceMappingSettings::default();
        t.validate().unwrap();
        assert_eq!(t.n_control_axes(), 3);
        assert_eq!(
            (t.thr_force_sign, t.use_2nd_loop, t.ang_err_thresh),
            (1, false, 0.0)
        );
        assert_eq!(t.epsilon, 0.000515);
    }

    #[test]
    fn bad_thr_force_mapping_settings_name_the_setting() {
        let named = |t: ThrForceMappingSettings, name: &str| {
            let mut s = TmfSettings::default();
            s.alloc.thr_force_mapping = t;
            let e = s.validate().unwrap_err();
            assert!(
                matches!(&e, SettingsError::Invalid { name: n, .. } if *n == name),
                "{e}"
            );
            e.to_string()
        };
        let with_axes = |rows: [[f64; 3]; 3]| ThrForceMappingSettings {
            control_axes: rows,
            ..Default::default()
        };
        let zero = [0.0; 3];
        let e = named(with_axes([zero; 3]), "control_axes");
        assert!(e.contains("at least one"), "{e}");
        let e = named(with_axes([[2.0, 0.0, 0.0], zero, zero]), "control_axes");
        assert!(e.contains("axis 1") && e.contains("unit"), "{e}");
        let e = named(
            with_axes([[1.0, 0.0, 0.0], [0.6, 0.8, 0.0], zero]),
            "control_axes",
        );
        assert!(e.contains("not orthogonal"), "{e}");
        let e = named(
            with_axes([[1.0, 0.0, 0.0], zero, [0.0, 0.0, 1.0]]),
            "control_axes",
        );
        assert!(e.contains("axis 3 follows a zero axis"), "{e}");
        named(
            with_axes([[f64::NAN, 0.0, 0.0], zero, zero]),
            "control_axes",
        );
        for sign in [0, 2, -2] {
            let t = ThrForceMappingSettings {
                thr_force_sign: sign,
                ..Default::default()
            };
            assert!(named(t, "thr_force_sign").contains(&sign.to_string()));
        }
        for epsilon in [-1e-6, f64::NAN, 1.0, 5.0] {
            let t = ThrForceMappingSettings {
                epsilon,
                ..Default::default()
            };
            named(t, "epsilon");
        }
        for angle in [-0.1, f64::INFINITY] {
            let t = ThrForceMappingSettings {
                ang_err_thresh: angle,
                ..Default::default()
            };
            named(t, "ang_err_thresh");
        }
        // One or two axes, rotated, and nearly unit within the tolerance are fine.
        let s = std::f64::consts::FRAC_1_SQRT_2;
        with_axes([[s, s, 0.0], [0.0, 0.0, -1.0], zero])
            .validate()
            .unwrap();
        with_axes([[0.0, 1.0 + 1e-9, 0.0], zero, zero])
            .validate()
            .unwrap();
    }
}
