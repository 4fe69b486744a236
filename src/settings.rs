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

/// A number as messages show it: as Rust prints it for ordinary magnitudes, in scientific
/// notation for very large or very small ones (`1e-300`, not 300 digits).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shown(pub f64);

impl std::fmt::Display for Shown {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let v = self.0;
        if v == 0.0 || !v.is_finite() || (1e-4..1e9).contains(&v.abs()) {
            write!(f, "{v}")
        } else {
            write!(f, "{v:e}")
        }
    }
}

/// An invalid setting, naming it and its value.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SettingsError {
    #[error("{name} = {} is invalid: {reason}", Shown(*value))]
    Invalid {
        name: &'static str,
        value: f64,
        reason: String,
    },
    #[error("f_ctrl = {} Hz exceeds 1/t_mib = {} Hz (eq. 2.48/2.51): a thruster could not stay open for t_mib within one control interval", Shown(*f_ctrl), Shown(*max))]
    ControlTooFast { f_ctrl: f64, max: f64 },
    #[error("f_pwm = {} Hz is below f_ctrl = {} Hz (eq. 2.52 needs f_pwm >= f_ctrl)", Shown(*f_pwm), Shown(*f_ctrl))]
    PwmSlowerThanControl { f_pwm: f64, f_ctrl: f64 },
    #[error("n_disc = f_pwm / f_ctrl = {} is not an integer (eq. 2.52): choose f_pwm as a whole multiple of f_ctrl", Shown(*ratio))]
    NonIntegerSlots { ratio: f64 },
    #[error("f_pwm = {} Hz and f_ctrl = {} Hz give n_disc = {} PWM slots per control interval, {} slot-plan cells for {n} thruster(s): more than the limit of {max} (MAX_PLAN_CELLS); lower f_pwm or raise f_ctrl", Shown(*f_pwm), Shown(*f_ctrl), Shown(*n_disc), Shown(*cells), max = MAX_PLAN_CELLS)]
    PlanTooLarge {
        f_pwm: f64,
        f_ctrl: f64,
        n_disc: f64,
        n: usize,
        cells: f64,
    },
    #[error("control axis {row} = ({}, {}, {}) (control_axes[{row},1], control_axes[{row},2], control_axes[{row},3]) is invalid: {reason}", axis[0], axis[1], axis[2])]
    ControlAxis {
        row: usize,
        axis: [f64; 3],
        reason: String,
    },
    #[error("{method} needs antagonistic thruster pairs and layout '{layout}' has none for thruster '{thruster}'")]
    NoAntagonist {
        method: &'static str,
        layout: String,
        thruster: String,
    },
    #[error("{method} needs a symmetric layout (all-ones in the null space of B, eq. 2.10), but firing all thrusters of layout '{layout}' gives a wrench of max |B 1| = {}", Shown(*imbalance))]
    NotSymmetric {
        method: &'static str,
        layout: String,
        imbalance: f64,
    },
    #[error("{method} maps torques, but layout '{layout}' controls none of Tx, Ty, Tz (its axes: {axes})")]
    NoTorqueAxis {
        method: &'static str,
        layout: String,
        axes: String,
    },
    /// `sweep::run`: no drawn wrench of the scenario lies inside the layout's envelope at this
    /// `u_max`, so there is nothing to average.
    #[error("none of the {drawn} wrenches drawn for scenario {scenario} lies inside the envelope of layout '{layout}' at u_max = {} N: nothing to tabulate", Shown(*u_max))]
    EmptyEnvelope {
        layout: String,
        scenario: u32,
        drawn: usize,
        u_max: f64,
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
    /// MILP3 tolerated force deviation toward smaller magnitude \[N\] (eq. 2.19). Default 0.1.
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

    /// 1 to 3 leading unit rows, mutually orthogonal, the rest exactly zero. The error names the
    /// offending element, or the row with its three elements (FMU names, [`CONTROL_AXIS_NAMES`]).
    fn validate_control_axes(&self) -> Result<(), SettingsError> {
        let rows = &self.control_axes;
        let invalid = |j: usize, reason: String| SettingsError::ControlAxis {
            row: j + 1,
            axis: rows[j],
            reason,
        };
        for (j, row) in rows.iter().enumerate() {
            if let Some(k) = row.iter().position(|v| !v.is_finite()) {
                return Err(SettingsError::Invalid {
                    name: CONTROL_AXIS_NAMES[j][k],
                    value: row[k],
                    reason: "a control-axis component must be finite".into(),
                });
            }
        }
        let n = self.n_control_axes();
        if n == 0 {
            return Err(invalid(
                0,
                "needs at least one non-zero control axis (row 1 is zero)".into(),
            ));
        }
        if let Some(j) = (n..3).find(|&j| rows[j].iter().any(|v| *v != 0.0)) {
            return Err(invalid(
                n,
                format!(
                    "is zero but axis {} after it is not: give the used axes first, unused rows zero",
                    j + 1
                ),
            ));
        }
        for (j, row) in rows.iter().enumerate().take(n) {
            let norm = norm3(row);
            if (norm - 1.0).abs() > AXIS_TOLERANCE {
                return Err(invalid(
                    j,
                    format!("axis {} has norm {norm}, it must be a unit vector", j + 1),
                ));
            }
            for (i, other) in rows.iter().enumerate().take(j) {
                let dot = dot3(row, other);
                if dot.abs() > AXIS_TOLERANCE {
                    return Err(invalid(
                        j,
                        format!(
                            "axes {i1} and {j1} are not orthogonal (dot product {dot}; axis {i1} = \
                             ({}, {}, {}), control_axes[{i1},1], control_axes[{i1},2], \
                             control_axes[{i1},3])",
                            other[0],
                            other[1],
                            other[2],
                            i1 = i + 1,
                            j1 = j + 1,
                        ),
                    ));
                }
            }
        }
        Ok(())
    }
}

/// FMU names of the `control_axes` elements (row j = control axis j, column k = body axis k).
pub const CONTROL_AXIS_NAMES: [[&str; 3]; 3] = [
    [
        "control_axes[1,1]",
        "control_axes[1,2]",
        "control_axes[1,3]",
    ],
    [
        "control_axes[2,1]",
        "control_axes[2,2]",
        "control_axes[2,3]",
    ],
    [
        "control_axes[3,1]",
        "control_axes[3,2]",
        "control_axes[3,3]",
    ],
];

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
    /// Bang-bang cut-off u_cut \[N\] (eq. 2.49). Default 0: fire every positive assignment.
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
    /// Nominal thrust of every thruster \[N\]. Default 10.
    pub u_max: f64,
    /// Minimal valve-open time \[s\]. Default 0.015.
    pub t_mib: f64,
    /// Control (allocation) frequency \[Hz\]. Default 10/3.
    pub f_ctrl: f64,
    /// PWM slot frequency \[Hz\], a whole multiple of `f_ctrl`. Default 1000/3.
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

/// The documented range of a scalar setting: `[min, max]`, either end possibly open.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    pub min: f64,
    pub max: f64,
    /// `min` itself is excluded.
    pub min_open: bool,
    /// `max` itself is excluded.
    pub max_open: bool,
}

impl Range {
    /// `[min, max]`.
    pub const fn closed(min: f64, max: f64) -> Range {
        Range {
            min,
            max,
            min_open: false,
            max_open: false,
        }
    }

    /// `(min, max)`.
    pub const fn open(min: f64, max: f64) -> Range {
        Range {
            min,
            max,
            min_open: true,
            max_open: true,
        }
    }

    /// True when `value` is a finite number inside the range.
    pub fn contains(&self, value: f64) -> bool {
        let above_min = if self.min_open {
            value > self.min
        } else {
            value >= self.min
        };
        let below_max = if self.max_open {
            value < self.max
        } else {
            value <= self.max
        };
        value.is_finite() && above_min && below_max
    }

    /// `Ok` inside the range, else an error naming the setting, its value and the range.
    pub fn check(&self, name: &'static str, value: f64) -> Result<(), SettingsError> {
        if self.contains(value) {
            return Ok(());
        }
        Err(SettingsError::Invalid {
            name,
            value,
            reason: format!("must be a finite number in {self}"),
        })
    }
}

impl std::fmt::Display for Range {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let open = if self.min_open { '(' } else { '[' };
        let close = if self.max_open { ')' } else { ']' };
        write!(f, "{open}{}, {}{close}", Shown(self.min), Shown(self.max))
    }
}

/// Thrusts, cut-offs and tolerances [N, N m]: from a nano-newton thruster to far beyond any
/// spacecraft. Outside, the squares and products the solvers form leave the range of doubles.
pub const FORCE_RANGE: Range = Range::closed(1e-9, 1e9);
/// Durations \[s\].
pub const DURATION_RANGE: Range = Range::closed(1e-9, 1e6);
/// Frequencies \[Hz\]: one tick per 11.6 days up to 1 THz (`n_disc` is limited separately, by
/// [`MAX_PLAN_CELLS`]).
pub const FREQUENCY_RANGE: Range = Range::closed(1e-6, 1e12);
/// Cost weights and tolerances that may be zero.
pub const WEIGHT_RANGE: Range = Range::closed(0.0, 1e9);
/// Weights that must be positive.
pub const POSITIVE_WEIGHT_RANGE: Range = Range::closed(1e-9, 1e9);
/// Fractions strictly between 0 and 1.
pub const FRACTION_RANGE: Range = Range::open(0.0, 1.0);

/// Largest slot plan `n x n_disc` (thrusters times PWM slots per control interval) a TMF
/// builds: 2^22 = 4,194,304 cells (32 MiB). The plan of an interval holds one level per slot and
/// thruster, and the modulators and the slot clock walk it slot by slot, so both memory and the
/// work per tick grow with `n_disc`; the thesis' finest setting (24 thrusters, 33.3 kHz PWM at
/// 1.11 Hz) needs 720,000 cells. Larger settings are refused up front
/// ([`SettingsError::PlanTooLarge`]) rather than letting an FMU abort its host on an allocation
/// of many gigabytes (issue 9: `f_pwm = 1e9` at `f_ctrl = 1` asked for 192 GB).
pub const MAX_PLAN_CELLS: u64 = 1 << 22;

/// Names of the entries of `qp_weights` in messages (with the FMU parameter names).
const QP_WEIGHT_NAMES: [&str; 6] = [
    "qp_weights[0] (qp_w_Fx)",
    "qp_weights[1] (qp_w_Fy)",
    "qp_weights[2] (qp_w_Fz)",
    "qp_weights[3] (qp_w_Tx)",
    "qp_weights[4] (qp_w_Ty)",
    "qp_weights[5] (qp_w_Tz)",
];

impl AllocSettings {
    /// Every scalar allocation setting with its name and documented range (part of
    /// [`TmfSettings::scalar_ranges`]).
    pub fn scalar_ranges(&self) -> Vec<(&'static str, f64, Range)> {
        let mut ranges = vec![
            ("k1", self.k1, WEIGHT_RANGE),
            ("k2", self.k2, WEIGHT_RANGE),
            ("qp_k", self.qp_k, WEIGHT_RANGE),
            ("milp_tol_force", self.milp_tol_force, WEIGHT_RANGE),
            ("milp_tol_torque", self.milp_tol_torque, WEIGHT_RANGE),
            ("c_num_fraction", self.c_num_fraction, FRACTION_RANGE),
        ];
        ranges.extend(
            QP_WEIGHT_NAMES
                .iter()
                .zip(self.qp_weights)
                .map(|(&name, w)| (name, w, POSITIVE_WEIGHT_RANGE)),
        );
        ranges
    }

    /// Checks every allocation setting against its documented range and the
    /// `thr_force_mapping` settings; the error names the offending setting.
    pub fn validate(&self) -> Result<(), SettingsError> {
        for (name, value, range) in self.scalar_ranges() {
            range.check(name, value)?;
        }
        self.thr_force_mapping.validate()
    }
}

impl TmfSettings {
    /// Every scalar setting with its name and documented range, the first thing
    /// [`TmfSettings::validate`] checks. A new setting is one more line here.
    pub fn scalar_ranges(&self) -> Vec<(&'static str, f64, Range)> {
        let m = &self.modulation;
        let mut ranges = vec![
            ("u_max", self.u_max, FORCE_RANGE),
            ("t_mib", self.t_mib, DURATION_RANGE),
            ("f_ctrl", self.f_ctrl, FREQUENCY_RANGE),
            ("f_pwm", self.f_pwm, FREQUENCY_RANGE),
        ];
        ranges.extend(self.alloc.scalar_ranges());
        ranges.extend([
            ("u_cut", m.u_cut, WEIGHT_RANGE),
            ("r_min", m.r_min, FRACTION_RANGE),
        ]);
        ranges
    }

    /// Checks every setting against its documented range ([`TmfSettings::scalar_ranges`]),
    /// then their combinations (eqs. 2.48-2.52) and the derived counts; the error names the
    /// offending setting. Settings that pass are safe for every part of the crate (no overflow,
    /// no unbounded memory); [`TmfSettings::check_plan_size`] adds the limit that depends on the
    /// number of thrusters.
    pub fn validate(&self) -> Result<(), SettingsError> {
        for (name, value, range) in self.scalar_ranges() {
            range.check(name, value)?;
        }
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
        self.alloc.thr_force_mapping.validate()?;
        self.check_plan_size(1)?;
        if self.modulation.u_cut >= self.u_max {
            return Err(SettingsError::Invalid {
                name: "u_cut",
                value: self.modulation.u_cut,
                reason: format!("must be below u_max = {}", self.u_max),
            });
        }
        Ok(())
    }

    /// Refuses a slot plan of more than [`MAX_PLAN_CELLS`] cells for `n` thrusters.
    pub fn check_plan_size(&self, n: usize) -> Result<(), SettingsError> {
        let n_disc = (self.f_pwm / self.f_ctrl).round();
        let cells = n_disc * n.max(1) as f64;
        if n_disc.is_finite() && cells <= MAX_PLAN_CELLS as f64 {
            return Ok(());
        }
        Err(SettingsError::PlanTooLarge {
            f_pwm: self.f_pwm,
            f_ctrl: self.f_ctrl,
            n_disc,
            n,
            cells,
        })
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
    /// - `pwm` and `ideal` (a PWM of infinite resolution): `f_ctrl t_mib u_max` (eq. 2.50), at
    ///   most `u_max`: [`TmfSettings::validate`] accepts `f_ctrl` up to `1/t_mib` within a
    ///   relative 1e-9 (eq. 2.48, so that a rounded `1/t_mib` such as 66.66666667 Hz for 15 ms
    ///   passes), and such an `f_ctrl` is the limit itself, where `t_mib` fills the interval;
    /// - `bang_bang`: 0, every positive assignment fires a whole interval (section 2.4.1);
    /// - `pwpf`: `r_min u_max`, the analogy of eq. 4.51; the interlock guarantees `t_mib`;
    /// - `sigma_delta`: 0, clocking at `1/t_mib` guarantees `t_mib` (eq. 2.66) and any
    ///   assignment is delivered on average.
    pub fn u_dead(&self) -> f64 {
        match self.modulator {
            ModulatorKind::BangBang | ModulatorKind::SigmaDelta => 0.0,
            ModulatorKind::Pwpf => self.modulation.r_min * self.u_max,
            ModulatorKind::Pwm | ModulatorKind::Ideal => {
                (self.f_ctrl * self.t_mib).min(1.0) * self.u_max
            }
        }
    }

    /// `u_disc = u_max f_ctrl / f_pwm` (eq. 2.53).
    pub fn u_disc(&self) -> f64 {
        self.u_max / self.n_disc() as f64
    }

    /// Length of one control interval \[s\].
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
        let axis_error = |t: ThrForceMappingSettings, row: usize| {
            let mut s = TmfSettings::default();
            s.alloc.thr_force_mapping = t;
            let e = s.validate().unwrap_err();
            assert!(
                matches!(&e, SettingsError::ControlAxis { row: r, .. } if *r == row),
                "{e}"
            );
            let e = e.to_string();
            assert!(e.contains(&format!("control_axes[{row},1]")), "{e}");
            e
        };
        let zero = [0.0; 3];
        let e = axis_error(with_axes([zero; 3]), 1);
        assert!(e.contains("at least one"), "{e}");
        let e = axis_error(with_axes([[2.0, 0.0, 0.0], zero, zero]), 1);
        assert!(e.contains("axis 1") && e.contains("unit"), "{e}");
        let e = axis_error(with_axes([[1.0, 0.0, 0.0], [0.6, 0.8, 0.0], zero]), 2);
        assert!(e.contains("not orthogonal"), "{e}");
        // A tilt of axis 2 small enough to keep it a unit vector is caught as non-orthogonal to
        // axis 3: the message names the elements of both (found by tests/settings_extremes.rs).
        let tilted = [[1.0, 0.0, 0.0], [0.0, 1.0, -1.4e-4], [0.0, 0.0, 1.0]];
        let e = axis_error(with_axes(tilted), 3);
        assert!(e.contains("control_axes[2,3]"), "{e}");
        let e = axis_error(with_axes([[1.0, 0.0, 0.0], zero, [0.0, 0.0, 1.0]]), 2);
        assert!(e.contains("axis 3 after it is not"), "{e}");
        named(
            with_axes([[f64::NAN, 0.0, 0.0], zero, zero]),
            "control_axes[1,1]",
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
