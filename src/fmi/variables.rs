//! The variable table of the FMU: the single source of truth for value references, names, types,
//! causality/variability/initial, units and start values of both FMI versions. Get/set dispatch
//! in [`super::model`] and both `modelDescription.xml` flavours in [`super::model_description`]
//! are generated from it, so they cannot disagree.
//!
//! Layout of the table (value reference = position in the table):
//! 1. parameters (`u_max`, `t_mib`, `f_ctrl`, `f_pwm`, `allocator`, `modulator` and the weights
//!    and tuning values of [`TmfSettings`], then the `thr_force_mapping` settings: the 3 x 3
//!    `control_axes[j,k]`, `thr_force_sign`, `use_2nd_loop`, `ang_err_thresh`, `epsilon`),
//!    causality `parameter`, variability `fixed`;
//! 2. the commanded wrench `Fx .. Tz` (inputs, body frame) and the centre of mass
//!    `com_x, com_y, com_z` (inputs, body frame, start = the layout's `center_of_mass`);
//! 3. the scalar outputs (`applied_*`, `planned_*`, `fuel`, `n_on`, `valve_openings`, `status`,
//!    `solve_time_us`);
//! 4. the per-thruster quantities ([`ThrusterQuantity`]: input `available`, outputs `on`,
//!    `thrust`, `assigned`, `impulse`): in FMI 2 one block `thruster[i].available`, `.on`, ...
//!    per thruster `i = 1..n`; in FMI 3 the structural parameter `n_thrusters` followed by one
//!    array of dimension `n_thrusters` per quantity, and the independent variable `time`.
//!
//! Parts 1-3 are the same in both versions (same names and value references), so a model can
//! switch versions without rewiring. To add a scalar input, output or parameter, push one more
//! [`Variable`] in `add_command_inputs` / `add_scalar_outputs` (or add a [`Setting`]): it appears
//! in both FMUs.

use super::{EnumerationStyle, ExportOptions, FmiVersion};
use crate::alloc::Method;
use crate::config::WRENCH_AXES;
use crate::modulate::ModulatorKind;
use crate::settings::TmfSettings;
use crate::tmf::CENTER_OF_MASS_NAMES;

/// FMI base type of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    Enumeration(EnumType),
    /// FMI 3 only: the structural parameter `n_thrusters`.
    UInt64,
}

impl VarType {
    /// The element name in `modelDescription.xml` (`Real` / `Float64`, `Integer` / `Int32`, ...).
    pub fn element(self, version: FmiVersion) -> &'static str {
        match (self, version) {
            (VarType::Real, FmiVersion::Fmi2) => "Real",
            (VarType::Real, FmiVersion::Fmi3) => "Float64",
            (VarType::Integer, FmiVersion::Fmi2) => "Integer",
            (VarType::Integer, FmiVersion::Fmi3) => "Int32",
            (VarType::Boolean, _) => "Boolean",
            (VarType::Enumeration(_), _) => "Enumeration",
            (VarType::UInt64, _) => "UInt64",
        }
    }

    /// The family of Get/Set functions that accesses this type in `version` (FMI 2 reads
    /// enumerations with fmi2GetInteger, FMI 3 with fmi3GetInt64).
    pub fn access(self, version: FmiVersion) -> Access {
        match (self, version) {
            (VarType::Real, _) => Access::Float64,
            (VarType::Integer, _) | (VarType::Enumeration(_), FmiVersion::Fmi2) => Access::Int32,
            (VarType::Enumeration(_), FmiVersion::Fmi3) => Access::Int64,
            (VarType::Boolean, _) => Access::Boolean,
            (VarType::UInt64, _) => Access::UInt64,
        }
    }
}

/// A family of Get/Set functions (`fmi2GetReal`/`fmi3GetFloat64` are both [`Access::Float64`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Access {
    Float64,
    Int32,
    Int64,
    UInt64,
    Boolean,
    String,
    /// An FMI 3 type the FMU has no variable of (Float32, Int8, ..., Binary, Clock).
    Other,
}

impl Access {
    /// The suffix of the Get/Set functions of this family in `version`.
    pub fn suffix(self, version: FmiVersion) -> &'static str {
        match (self, version) {
            (Access::Float64, FmiVersion::Fmi2) => "Real",
            (Access::Float64, FmiVersion::Fmi3) => "Float64",
            (Access::Int32, FmiVersion::Fmi2) => "Integer",
            (Access::Int32, FmiVersion::Fmi3) => "Int32",
            (Access::Int64, _) => "Int64",
            (Access::UInt64, _) => "UInt64",
            (Access::Boolean, _) => "Boolean",
            (Access::String, _) => "String",
            (Access::Other, _) => "?",
        }
    }
}

/// The two enumerations of the interface (declared as TypeDefinitions).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EnumType {
    Allocator,
    Modulator,
}

impl EnumType {
    pub const ALL: [EnumType; 2] = [EnumType::Allocator, EnumType::Modulator];

    /// Name of the SimpleType in `modelDescription.xml`.
    pub fn type_name(self) -> &'static str {
        match self {
            EnumType::Allocator => "Allocator",
            EnumType::Modulator => "Modulator",
        }
    }

    /// Items `(name, description)` in interface order; item `k` (0-based) has value `k + 1`.
    pub fn items(self) -> Vec<(&'static str, String)> {
        match self {
            EnumType::Allocator => Method::ALL
                .iter()
                .map(|m| (m.name(), allocator_description(*m)))
                .collect(),
            EnumType::Modulator => ModulatorKind::ALL
                .iter()
                .map(|m| (m.name(), modulator_description(*m).to_string()))
                .collect(),
        }
    }

    /// The items as `1 = pinv, 2 = pinv_shift, ...`, for descriptions of Integer parameters.
    pub fn item_list(self) -> String {
        let items: Vec<String> = self
            .items()
            .iter()
            .enumerate()
            .map(|(k, (name, _))| format!("{} = {name}", k + 1))
            .collect();
        items.join(", ")
    }

    /// Number of items; valid values are `1..=len`.
    pub fn item_count(self) -> i32 {
        match self {
            EnumType::Allocator => Method::ALL.len() as i32,
            EnumType::Modulator => ModulatorKind::ALL.len() as i32,
        }
    }
}

fn allocator_description(method: Method) -> String {
    match method {
        Method::ThrForceMapping => {
            "Basilisk's thrForceMapping (memo 000): torque only, the force is ignored".into()
        }
        _ => format!("{} of thesis section 2.3", method.thesis_label()),
    }
}

fn modulator_description(kind: ModulatorKind) -> &'static str {
    match kind {
        ModulatorKind::Ideal => "no modulation: the assignment is the delivered thrust",
        ModulatorKind::BangBang => "full-interval firing above u_cut (eq. 2.49)",
        ModulatorKind::Pwm => "centred pulse of whole PWM slots (eqs. 2.50-2.54)",
        ModulatorKind::Pwpf => "pulse-width pulse-frequency modulator (section 2.4.3)",
        ModulatorKind::SigmaDelta => "first-order sigma-delta modulator (section 2.4.4)",
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    Input,
    Output,
    /// FMI 3 only.
    StructuralParameter,
    /// FMI 3 only: the time variable.
    Independent,
}

impl Causality {
    pub fn name(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::StructuralParameter => "structuralParameter",
            Causality::Independent => "independent",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    Fixed,
    Discrete,
    Continuous,
}

impl Variability {
    pub fn name(self) -> &'static str {
        match self {
            Variability::Fixed => "fixed",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

/// The `initial` attribute; inputs have none (FMI 2.0 section 2.2.7 forbids it).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Calculated,
}

impl Initial {
    pub fn name(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Calculated => "calculated",
        }
    }
}

/// A settable TMF setting, i.e. one FMU parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Setting {
    UMax,
    TMib,
    FCtrl,
    FPwm,
    Allocator,
    Modulator,
    K1,
    K2,
    QpK,
    /// Diagonal entry of the QP wrench weight W (eq. 2.39), axis 0..6.
    QpWeight(usize),
    MilpTolForce,
    MilpTolTorque,
    CNumFraction,
    UCut,
    RMin,
    /// `milp_node_limit` (Integer, 0 = unlimited).
    MilpNodeLimit,
    /// Entry `(axis j, body component k)` of the `thr_force_mapping` control axes \[C\] (memo
    /// eq. 1), both 0..3.
    ControlAxis(usize, usize),
    ThrForceSign,
    Use2ndLoop,
    AngErrThresh,
    Epsilon,
}

/// Body components of a control axis in parameter descriptions.
const COMPONENTS: [&str; 3] = ["x", "y", "z"];

impl Setting {
    /// Every parameter in table order.
    pub fn all() -> Vec<Setting> {
        let mut all = vec![
            Setting::UMax,
            Setting::TMib,
            Setting::FCtrl,
            Setting::FPwm,
            Setting::Allocator,
            Setting::Modulator,
            Setting::K1,
            Setting::K2,
            Setting::QpK,
        ];
        all.extend((0..6).map(Setting::QpWeight));
        all.extend([
            Setting::MilpTolForce,
            Setting::MilpTolTorque,
            Setting::CNumFraction,
            Setting::UCut,
            Setting::RMin,
            Setting::MilpNodeLimit,
        ]);
        all.extend((0..9).map(|e| Setting::ControlAxis(e / 3, e % 3)));
        all.extend([
            Setting::ThrForceSign,
            Setting::Use2ndLoop,
            Setting::AngErrThresh,
            Setting::Epsilon,
        ]);
        all
    }

    /// The variable name (part of the interface contract).
    pub fn name(self) -> String {
        match self {
            Setting::UMax => "u_max".into(),
            Setting::TMib => "t_mib".into(),
            Setting::FCtrl => "f_ctrl".into(),
            Setting::FPwm => "f_pwm".into(),
            Setting::Allocator => "allocator".into(),
            Setting::Modulator => "modulator".into(),
            Setting::K1 => "k1".into(),
            Setting::K2 => "k2".into(),
            Setting::QpK => "qp_k".into(),
            Setting::QpWeight(axis) => format!("qp_w_{}", WRENCH_AXES[axis]),
            Setting::MilpTolForce => "milp_tol_force".into(),
            Setting::MilpTolTorque => "milp_tol_torque".into(),
            Setting::CNumFraction => "c_num_fraction".into(),
            Setting::UCut => "u_cut".into(),
            Setting::RMin => "r_min".into(),
            Setting::MilpNodeLimit => "milp_node_limit".into(),
            Setting::ControlAxis(j, k) => format!("control_axes[{},{}]", j + 1, k + 1),
            Setting::ThrForceSign => "thr_force_sign".into(),
            Setting::Use2ndLoop => "use_2nd_loop".into(),
            Setting::AngErrThresh => "ang_err_thresh".into(),
            Setting::Epsilon => "epsilon".into(),
        }
    }

    /// The enumeration of the setting's values, for `allocator` and `modulator`.
    pub fn enumeration(self) -> Option<EnumType> {
        match self {
            Setting::Allocator => Some(EnumType::Allocator),
            Setting::Modulator => Some(EnumType::Modulator),
            _ => None,
        }
    }

    /// The FMI type of the setting's variable with enumerations declared in `style`.
    pub fn var_type(self, style: EnumerationStyle) -> VarType {
        match (self.enumeration(), style) {
            (Some(enumeration), EnumerationStyle::Enumeration) => VarType::Enumeration(enumeration),
            (Some(_), EnumerationStyle::Integer) => VarType::Integer,
            (None, _) => match self {
                Setting::ThrForceSign | Setting::MilpNodeLimit => VarType::Integer,
                Setting::Use2ndLoop => VarType::Boolean,
                _ => VarType::Real,
            },
        }
    }

    fn unit(self) -> Option<&'static str> {
        match self {
            Setting::UMax | Setting::MilpTolForce | Setting::UCut => Some("N"),
            Setting::MilpTolTorque => Some("N.m"),
            Setting::TMib => Some("s"),
            Setting::FCtrl | Setting::FPwm => Some("Hz"),
            Setting::AngErrThresh => Some("rad"),
            _ => None,
        }
    }

    fn description(self) -> String {
        match self {
            Setting::UMax => "Nominal thrust of every thruster".into(),
            Setting::TMib => "Minimal valve-open time (minimum impulse bit)".into(),
            Setting::FCtrl => "Control (allocation) frequency".into(),
            Setting::FPwm => "PWM slot frequency, a whole multiple of f_ctrl (eq. 2.52)".into(),
            Setting::Allocator => "Allocation method (thesis section 2.3)".into(),
            Setting::Modulator => "Modulator (thesis section 2.4)".into(),
            Setting::K1 => "Fuel weight k1 per newton of thrust (eqs. 2.12, 2.16)".into(),
            Setting::K2 => "MILP weight k2 per active thruster (eq. 2.16)".into(),
            Setting::QpK => "QP fuel weight k (eq. 2.41)".into(),
            Setting::QpWeight(axis) => format!(
                "QP wrench weight W for {} (diagonal of W, eq. 2.39)",
                WRENCH_AXES[axis]
            ),
            Setting::MilpTolForce => "MILP3 tolerated force deviation (eq. 2.19)".into(),
            Setting::MilpTolTorque => "MILP3 tolerated torque deviation (eq. 2.19)".into(),
            Setting::CNumFraction => {
                "c_num of the big-M flags as a fraction of u_disc (eq. 2.23)".into()
            }
            Setting::UCut => "Bang-bang cut-off u_cut (eq. 2.49)".into(),
            Setting::RMin => "PWPF minimal input r_min as a fraction of u_max (eq. 2.64)".into(),
            Setting::MilpNodeLimit => "MILP work bound in node LPs per solve, 0 = unlimited (exact); when reached, the best assignment found so far is used (status 5 suboptimal)".into(),
            Setting::ControlAxis(j, k) => format!(
                "thr_force_mapping control axis {} ([C] row {}, memo eq. 1), body {} component; \
                 unit orthogonal rows first, unused rows zero",
                j + 1,
                j + 1,
                COMPONENTS[k]
            ),
            Setting::ThrForceSign => {
                "thr_force_mapping thrForceSign: +1 on-pulsing, -1 off-pulsing (memo section 1.4)"
                    .into()
            }
            Setting::Use2ndLoop => {
                "thr_force_mapping use2ndLoop: map again onto the used thrusters (memo section 1.3)"
                    .into()
            }
            Setting::AngErrThresh => {
                "thr_force_mapping angErrThresh: torque angle error above which saturated forces \
                 are scaled (memo section 1.5)"
                    .into()
            }
            Setting::Epsilon => {
                "thr_force_mapping epsilon: smallest det([CD][CD]^T) inverted (memo eqs. 22-25)"
                    .into()
            }
        }
    }

    /// The current value of the setting: Real settings as they are, enumerations as their
    /// 1-based item value.
    pub fn value(self, s: &TmfSettings) -> f64 {
        match self {
            Setting::UMax => s.u_max,
            Setting::TMib => s.t_mib,
            Setting::FCtrl => s.f_ctrl,
            Setting::FPwm => s.f_pwm,
            Setting::Allocator => (s.method.index() + 1) as f64,
            Setting::Modulator => (s.modulator.index() + 1) as f64,
            Setting::K1 => s.alloc.k1,
            Setting::K2 => s.alloc.k2,
            Setting::QpK => s.alloc.qp_k,
            Setting::QpWeight(axis) => s.alloc.qp_weights[axis],
            Setting::MilpTolForce => s.alloc.milp_tol_force,
            Setting::MilpTolTorque => s.alloc.milp_tol_torque,
            Setting::CNumFraction => s.alloc.c_num_fraction,
            Setting::UCut => s.modulation.u_cut,
            Setting::RMin => s.modulation.r_min,
            Setting::MilpNodeLimit => s.alloc.milp_node_limit as f64,
            Setting::ControlAxis(j, k) => s.alloc.thr_force_mapping.control_axes[j][k],
            Setting::ThrForceSign => f64::from(s.alloc.thr_force_mapping.thr_force_sign),
            Setting::Use2ndLoop => f64::from(u8::from(s.alloc.thr_force_mapping.use_2nd_loop)),
            Setting::AngErrThresh => s.alloc.thr_force_mapping.ang_err_thresh,
            Setting::Epsilon => s.alloc.thr_force_mapping.epsilon,
        }
    }

    /// Stores a Real setting. Range checks are left to [`TmfSettings::validate`] at
    /// fmi2ExitInitializationMode, so that parameters may be set in any order.
    pub fn set_real(self, s: &mut TmfSettings, value: f64) {
        match self {
            Setting::UMax => s.u_max = value,
            Setting::TMib => s.t_mib = value,
            Setting::FCtrl => s.f_ctrl = value,
            Setting::FPwm => s.f_pwm = value,
            Setting::Allocator
            | Setting::Modulator
            | Setting::ThrForceSign
            | Setting::Use2ndLoop => {}
            Setting::K1 => s.alloc.k1 = value,
            Setting::K2 => s.alloc.k2 = value,
            Setting::QpK => s.alloc.qp_k = value,
            Setting::QpWeight(axis) => s.alloc.qp_weights[axis] = value,
            Setting::MilpTolForce => s.alloc.milp_tol_force = value,
            Setting::MilpTolTorque => s.alloc.milp_tol_torque = value,
            Setting::CNumFraction => s.alloc.c_num_fraction = value,
            Setting::UCut => s.modulation.u_cut = value,
            Setting::RMin => s.modulation.r_min = value,
            Setting::MilpNodeLimit => {}
            Setting::ControlAxis(j, k) => s.alloc.thr_force_mapping.control_axes[j][k] = value,
            Setting::AngErrThresh => s.alloc.thr_force_mapping.ang_err_thresh = value,
            Setting::Epsilon => s.alloc.thr_force_mapping.epsilon = value,
        }
    }

    /// Stores an Integer setting (an enumeration item value, `thr_force_sign`, range-checked by
    /// [`TmfSettings::validate`], or `milp_node_limit` >= 0); `false` when it is not an Integer
    /// setting, not an enumeration item or a negative node limit.
    pub fn set_integer(self, s: &mut TmfSettings, value: i32) -> bool {
        match self {
            Setting::ThrForceSign => {
                s.alloc.thr_force_mapping.thr_force_sign = value;
                true
            }
            Setting::MilpNodeLimit => match u64::try_from(value) {
                Ok(limit) => {
                    s.alloc.milp_node_limit = limit;
                    true
                }
                Err(_) => false,
            },
            _ => self.set_enumeration(s, value),
        }
    }

    /// Stores a Boolean setting; `false` when it is not one.
    pub fn set_boolean(self, s: &mut TmfSettings, value: bool) -> bool {
        match self {
            Setting::Use2ndLoop => {
                s.alloc.thr_force_mapping.use_2nd_loop = value;
                true
            }
            _ => false,
        }
    }

    /// The inverse of [`Setting::value`] (restoring a saved state); `false` for a value that
    /// is not one of the setting's type.
    pub fn set_value(self, s: &mut TmfSettings, value: f64) -> bool {
        let integral =
            (value.fract() == 0.0 && value.abs() <= f64::from(i32::MAX)).then_some(value as i32);
        match self {
            Setting::Allocator
            | Setting::Modulator
            | Setting::ThrForceSign
            | Setting::MilpNodeLimit => {
                integral.is_some_and(|integer| self.set_integer(s, integer))
            }
            Setting::Use2ndLoop => self.set_boolean(s, value != 0.0),
            _ => {
                self.set_real(s, value);
                true
            }
        }
    }

    /// Stores an enumeration setting from its 1-based item value; `false` when out of range.
    pub fn set_enumeration(self, s: &mut TmfSettings, value: i32) -> bool {
        let Ok(index) = usize::try_from(value - 1) else {
            return false;
        };
        match self {
            Setting::Allocator => Method::ALL.get(index).map(|m| s.method = *m).is_some(),
            Setting::Modulator => ModulatorKind::ALL
                .get(index)
                .map(|m| s.modulator = *m)
                .is_some(),
            _ => false,
        }
    }
}

/// A per-thruster quantity: `thruster[i].<name>` in FMI 2, the array `<name>` in FMI 3.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ThrusterQuantity {
    Available,
    On,
    Thrust,
    Assigned,
    Impulse,
}

impl ThrusterQuantity {
    /// Every quantity in table order.
    pub const ALL: [ThrusterQuantity; 5] = [
        ThrusterQuantity::Available,
        ThrusterQuantity::On,
        ThrusterQuantity::Thrust,
        ThrusterQuantity::Assigned,
        ThrusterQuantity::Impulse,
    ];

    /// The FMI 3 array name and the FMI 2 member name.
    pub fn name(self) -> &'static str {
        match self {
            ThrusterQuantity::Available => "available",
            ThrusterQuantity::On => "on",
            ThrusterQuantity::Thrust => "thrust",
            ThrusterQuantity::Assigned => "assigned",
            ThrusterQuantity::Impulse => "impulse",
        }
    }

    fn var_type(self) -> VarType {
        match self {
            ThrusterQuantity::Available | ThrusterQuantity::On => VarType::Boolean,
            _ => VarType::Real,
        }
    }

    fn causality(self) -> Causality {
        match self {
            ThrusterQuantity::Available => Causality::Input,
            _ => Causality::Output,
        }
    }

    fn variability(self) -> Variability {
        match self {
            ThrusterQuantity::Thrust | ThrusterQuantity::Impulse => Variability::Continuous,
            _ => Variability::Discrete,
        }
    }

    fn unit(self) -> Option<&'static str> {
        match self {
            ThrusterQuantity::Thrust | ThrusterQuantity::Assigned => Some("N"),
            ThrusterQuantity::Impulse => Some("N.s"),
            _ => None,
        }
    }

    /// The description, about `subject` ("T3", or "each thruster").
    fn description(self, subject: &str) -> String {
        match self {
            ThrusterQuantity::Available => format!(
                "{subject} may be used (false: out of the allocation from the next control tick)"
            ),
            ThrusterQuantity::On => {
                format!("{subject} valve open just before the communication point")
            }
            ThrusterQuantity::Thrust => {
                format!("{subject} thrust just before the communication point")
            }
            ThrusterQuantity::Assigned => format!(
                "{subject} allocation of the current control interval after dead-zone handling"
            ),
            ThrusterQuantity::Impulse => format!("{subject} cumulative impulse"),
        }
    }

    fn start(self) -> Option<Start> {
        match self {
            ThrusterQuantity::Available => Some(Start::Boolean(true)),
            _ => None,
        }
    }
}

/// What a variable is bound to in the model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Binding {
    Setting(Setting),
    /// Commanded wrench component 0..6 (body frame).
    Command(usize),
    /// Centre-of-mass component 0..3 (body frame).
    CenterOfMass(usize),
    /// A per-thruster quantity, starting at thruster `first` (element `k` of the variable is
    /// thruster `first + k`).
    Thruster {
        quantity: ThrusterQuantity,
        first: usize,
    },
    /// Mean body wrench over the last communication step, component 0..6.
    Applied(usize),
    /// Mean body wrench the current control interval delivers, component 0..6.
    Planned(usize),
    Fuel,
    NOn,
    ValveOpenings,
    Status,
    SolveTime,
    /// FMI 3: the structural parameter `n_thrusters` (the array dimension).
    NThrusters,
    /// FMI 3: the independent variable `time`.
    Time,
}

impl Binding {
    /// The binding of element `k` of a variable with this binding (scalars have only `k = 0`).
    pub fn element(self, k: usize) -> Binding {
        match self {
            Binding::Thruster { quantity, first } => Binding::Thruster {
                quantity,
                first: first + k,
            },
            scalar => scalar,
        }
    }
}

/// Start value of a variable as it appears in `modelDescription.xml` (for an array, the value
/// of every element).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Start {
    Real(f64),
    Integer(i64),
    Boolean(bool),
}

/// One row of the table.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    pub name: String,
    pub value_reference: u32,
    pub var_type: VarType,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<Initial>,
    pub unit: Option<&'static str>,
    pub description: String,
    pub start: Option<Start>,
    /// `min` and `max` of an Integer parameter.
    pub range: Option<(i64, i64)>,
    pub binding: Binding,
    /// FMI 3 arrays: the number of elements (the value of `n_thrusters`); `None` for scalars.
    pub dimension: Option<usize>,
}

impl Variable {
    /// Number of values the variable holds (1 for a scalar).
    pub fn len(&self) -> usize {
        self.dimension.unwrap_or(1)
    }

    /// True for an array without elements (never: layouts have at least one thruster).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Unit definitions `(name, kg, m, s exponents, factor)` for every unit the table uses.
pub const UNITS: [(&str, i32, i32, i32, f64); 8] = [
    ("m", 0, 1, 0, 1.0),
    ("N", 1, 1, -2, 1.0),
    ("N.m", 1, 2, -2, 1.0),
    ("N.s", 1, 1, -1, 1.0),
    ("s", 0, 0, 1, 1.0),
    ("Hz", 0, 0, -1, 1.0),
    ("us", 0, 0, 1, 1e-6),
    ("rad", 0, 0, 0, 1.0),
];

/// The variables of an FMU for a layout with the given thruster names.
#[derive(Debug, Clone, PartialEq)]
pub struct VariableTable {
    version: FmiVersion,
    options: ExportOptions,
    variables: Vec<Variable>,
}

impl VariableTable {
    /// The FMI 2 table with default options for `thruster_names.len()` thrusters (names only
    /// go into descriptions) whose layout has its centre of mass at `center_of_mass` (the start
    /// of `com_x..com_z`).
    pub fn new(thruster_names: &[String], center_of_mass: [f64; 3]) -> VariableTable {
        VariableTable::build(
            thruster_names,
            center_of_mass,
            FmiVersion::Fmi2,
            ExportOptions::default(),
        )
    }

    /// The table of the FMU of `version` with `options`.
    pub fn build(
        thruster_names: &[String],
        center_of_mass: [f64; 3],
        version: FmiVersion,
        options: ExportOptions,
    ) -> VariableTable {
        let mut table = VariableTable {
            version,
            options,
            variables: Vec::new(),
        };
        table.add_parameters();
        table.add_command_inputs();
        table.add_center_of_mass_inputs(center_of_mass);
        table.add_scalar_outputs();
        match version {
            FmiVersion::Fmi2 => {
                for (i, name) in thruster_names.iter().enumerate() {
                    table.add_thruster_block(i, name);
                }
            }
            FmiVersion::Fmi3 => table.add_thruster_arrays(thruster_names),
        }
        table
    }

    /// The FMI version the table describes.
    pub fn version(&self) -> FmiVersion {
        self.version
    }

    /// The export options the table was built with.
    pub fn options(&self) -> ExportOptions {
        self.options
    }

    /// All variables in value-reference order.
    pub fn variables(&self) -> &[Variable] {
        &self.variables
    }

    /// Mutable rows, for tests that change the interface.
    #[cfg(test)]
    pub(crate) fn variables_mut(&mut self) -> &mut Vec<Variable> {
        &mut self.variables
    }

    /// The variable with value reference `vr`.
    pub fn get(&self, vr: u32) -> Option<&Variable> {
        self.variables.get(vr as usize)
    }

    /// The variable called `name` (linear search: for tests and tools, not the hot path).
    pub fn by_name(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// The value reference of the FMI 3 structural parameter `n_thrusters`.
    pub fn n_thrusters_vr(&self) -> Option<u32> {
        self.variables
            .iter()
            .find(|v| v.binding == Binding::NThrusters)
            .map(|v| v.value_reference)
    }

    fn push(&mut self, mut variable: Variable) {
        variable.value_reference = self.variables.len() as u32;
        self.variables.push(variable);
    }

    fn add_parameters(&mut self) {
        let defaults = TmfSettings::default();
        for setting in Setting::all() {
            let var_type = setting.var_type(self.options.enumerations);
            let value = setting.value(&defaults);
            let start = match var_type {
                VarType::Real => Start::Real(value),
                VarType::Boolean => Start::Boolean(value != 0.0),
                _ => Start::Integer(value as i64),
            };
            let (description, range) = match (var_type, setting.enumeration()) {
                (VarType::Integer, Some(enumeration)) => (
                    format!("{}: {}", setting.description(), enumeration.item_list()),
                    Some((1, i64::from(enumeration.item_count()))),
                ),
                _ => (setting.description(), None),
            };
            self.push(Variable {
                name: setting.name(),
                value_reference: 0,
                var_type,
                causality: Causality::Parameter,
                variability: Variability::Fixed,
                initial: Some(Initial::Exact),
                unit: setting.unit(),
                description,
                start: Some(start),
                range,
                binding: Binding::Setting(setting),
                dimension: None,
            });
        }
    }

    fn add_command_inputs(&mut self) {
        for (axis, name) in WRENCH_AXES.iter().enumerate() {
            let kind = if axis < 3 { "force" } else { "torque" };
            self.push(real_input(
                name,
                axis_unit(axis),
                format!("Commanded {kind} {name}, body frame (sampled at control ticks)"),
                0.0,
                Binding::Command(axis),
            ));
        }
    }

    fn add_center_of_mass_inputs(&mut self, center_of_mass: [f64; 3]) {
        for (axis, name) in CENTER_OF_MASS_NAMES.iter().enumerate() {
            let component = ["x", "y", "z"][axis];
            self.push(real_input(
                name,
                "m",
                format!(
                    "Centre of mass {component}, body frame: torques, allocation, applied and planned wrench are about it (taken at the next control tick)"
                ),
                center_of_mass[axis],
                Binding::CenterOfMass(axis),
            ));
        }
    }

    fn add_scalar_outputs(&mut self) {
        for (axis, name) in WRENCH_AXES.iter().enumerate() {
            self.push(output(
                format!("applied_{name}"),
                VarType::Real,
                Variability::Continuous,
                Some(axis_unit(axis)),
                format!("Mean applied {name} over the last communication step, body frame"),
                Binding::Applied(axis),
            ));
        }
        for (axis, name) in WRENCH_AXES.iter().enumerate() {
            self.push(output(
                format!("planned_{name}"),
                VarType::Real,
                Variability::Discrete,
                Some(axis_unit(axis)),
                format!("Mean {name} the current control interval delivers (eq. 2.46), body frame"),
                Binding::Planned(axis),
            ));
        }
        self.push(output(
            "fuel".into(),
            VarType::Real,
            Variability::Continuous,
            Some("N.s"),
            "Total impulse of all thrusters".into(),
            Binding::Fuel,
        ));
        self.push(output(
            "n_on".into(),
            VarType::Integer,
            Variability::Discrete,
            None,
            "Number of open valves just before the communication point".into(),
            Binding::NOn,
        ));
        self.push(output(
            "valve_openings".into(),
            VarType::Integer,
            Variability::Discrete,
            None,
            "Cumulative off-to-on valve switches, all thrusters".into(),
            Binding::ValveOpenings,
        ));
        self.push(output(
            "status".into(),
            VarType::Integer,
            Variability::Discrete,
            None,
            "Allocation status: 0 ok, 1 dead-zone corrected, 2 outside envelope, 3 invalid input, 4 solver fallback, 5 suboptimal (milp_node_limit reached)".into(),
            Binding::Status,
        ));
        self.push(output(
            "solve_time_us".into(),
            VarType::Real,
            Variability::Discrete,
            Some("us"),
            "Wall-clock time of the current interval's allocation (not deterministic)".into(),
            Binding::SolveTime,
        ));
    }

    /// FMI 2: `thruster[i].available`, `.on`, `.thrust`, `.assigned`, `.impulse`.
    fn add_thruster_block(&mut self, i: usize, thruster: &str) {
        for quantity in ThrusterQuantity::ALL {
            let name = format!("thruster[{}].{}", i + 1, quantity.name());
            self.push(thruster_variable(quantity, name, thruster, i, None));
        }
    }

    /// FMI 3: `n_thrusters`, one array per quantity, then `time`.
    fn add_thruster_arrays(&mut self, thruster_names: &[String]) {
        let n = thruster_names.len();
        self.push(Variable {
            name: "n_thrusters".into(),
            value_reference: 0,
            var_type: VarType::UInt64,
            causality: Causality::StructuralParameter,
            variability: Variability::Fixed,
            initial: Some(Initial::Exact),
            unit: None,
            description: format!(
                "Number of thrusters of the layout, the dimension of the per-thruster arrays (fixed: {n})"
            ),
            start: Some(Start::Integer(n as i64)),
            range: None,
            binding: Binding::NThrusters,
            dimension: None,
        });
        let order = format!(
            "each thruster, in layout order ({})",
            thruster_names.join(", ")
        );
        for quantity in ThrusterQuantity::ALL {
            let name = quantity.name().to_string();
            self.push(thruster_variable(quantity, name, &order, 0, Some(n)));
        }
        self.push(Variable {
            name: "time".into(),
            value_reference: 0,
            var_type: VarType::Real,
            causality: Causality::Independent,
            variability: Variability::Continuous,
            initial: None,
            unit: Some("s"),
            description: "Simulation time".into(),
            start: None,
            range: None,
            binding: Binding::Time,
            dimension: None,
        });
    }
}

/// The variable of `quantity` for thruster `first` (FMI 2) or for all `dimension` thrusters.
fn thruster_variable(
    quantity: ThrusterQuantity,
    name: String,
    subject: &str,
    first: usize,
    dimension: Option<usize>,
) -> Variable {
    let causality = quantity.causality();
    Variable {
        name,
        value_reference: 0,
        var_type: quantity.var_type(),
        causality,
        variability: quantity.variability(),
        initial: (causality == Causality::Output).then_some(Initial::Calculated),
        unit: quantity.unit(),
        description: quantity.description(subject),
        start: quantity.start(),
        range: None,
        binding: Binding::Thruster { quantity, first },
        dimension,
    }
}

fn input(
    name: String,
    var_type: VarType,
    variability: Variability,
    unit: Option<&'static str>,
    description: String,
    start: Start,
    binding: Binding,
) -> Variable {
    Variable {
        name,
        value_reference: 0,
        var_type,
        causality: Causality::Input,
        variability,
        initial: None,
        unit,
        description,
        start: Some(start),
        range: None,
        binding,
        dimension: None,
    }
}

/// A continuous Real input.
fn real_input(
    name: &str,
    unit: &'static str,
    description: String,
    start: f64,
    binding: Binding,
) -> Variable {
    input(
        name.to_string(),
        VarType::Real,
        Variability::Continuous,
        Some(unit),
        description,
        Start::Real(start),
        binding,
    )
}

fn axis_unit(axis: usize) -> &'static str {
    if axis < 3 {
        "N"
    } else {
        "N.m"
    }
}

fn output(
    name: String,
    var_type: VarType,
    variability: Variability,
    unit: Option<&'static str>,
    description: String,
    binding: Binding,
) -> Variable {
    Variable {
        name,
        value_reference: 0,
        var_type,
        causality: Causality::Output,
        variability,
        initial: Some(Initial::Calculated),
        unit,
        description,
        start: None,
        range: None,
        binding,
        dimension: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(n: usize) -> Vec<String> {
        (1..=n).map(|i| format!("T{i}")).collect()
    }

    #[test]
    fn value_references_are_table_positions_and_names_are_unique() {
        let table = VariableTable::new(&names(24), [0.0; 3]);
        let mut seen = std::collections::HashSet::new();
        for (index, v) in table.variables().iter().enumerate() {
            assert_eq!(v.value_reference as usize, index);
            assert!(seen.insert(v.name.clone()), "duplicate {}", v.name);
            assert_eq!(table.get(v.value_reference), Some(v));
        }
        assert!(table.get(table.variables().len() as u32).is_none());
    }

    #[test]
    fn one_block_of_five_variables_per_thruster() {
        let small = VariableTable::new(&names(2), [0.0; 3]).variables().len();
        let large = VariableTable::new(&names(24), [0.0; 3]).variables().len();
        assert_eq!(large - small, 22 * 5);
        let table = VariableTable::new(&names(24), [0.0; 3]);
        for suffix in ["available", "on", "thrust", "assigned", "impulse"] {
            assert!(table.by_name(&format!("thruster[24].{suffix}")).is_some());
        }
    }

    #[test]
    fn fmi3_has_the_same_scalars_and_one_array_per_thruster_quantity() {
        let fmi2 = VariableTable::new(&names(24), [0.0; 3]);
        let fmi3 = VariableTable::build(
            &names(24),
            [0.0; 3],
            FmiVersion::Fmi3,
            ExportOptions::default(),
        );
        let scalars: Vec<&Variable> = fmi2
            .variables()
            .iter()
            .filter(|v| !matches!(v.binding, Binding::Thruster { .. }))
            .collect();
        for v in &scalars {
            let same = fmi3
                .by_name(&v.name)
                .expect("every FMI 2 scalar exists in FMI 3");
            assert_eq!(same.value_reference, v.value_reference, "{}", v.name);
        }
        let n_vr = fmi3.n_thrusters_vr().unwrap();
        assert_eq!(fmi3.get(n_vr).unwrap().start, Some(Start::Integer(24)));
        for quantity in ThrusterQuantity::ALL {
            let array = fmi3.by_name(quantity.name()).unwrap();
            assert_eq!((array.dimension, array.len()), (Some(24), 24));
            assert_eq!(
                array.binding.element(23),
                Binding::Thruster {
                    quantity,
                    first: 23
                }
            );
        }
        assert_eq!(fmi3.variables().len(), scalars.len() + 1 + 5 + 1);
        assert_eq!(
            fmi3.by_name("time").unwrap().causality,
            Causality::Independent
        );
    }

    #[test]
    fn integer_style_declares_enumerations_as_integers_with_their_items() {
        let options = ExportOptions {
            enumerations: EnumerationStyle::Integer,
        };
        for version in [FmiVersion::Fmi2, FmiVersion::Fmi3] {
            let table = VariableTable::build(&names(2), [0.0; 3], version, options);
            let allocator = table.by_name("allocator").unwrap();
            assert_eq!(allocator.var_type, VarType::Integer);
            assert_eq!(allocator.range, Some((1, Method::ALL.len() as i64)));
            assert!(
                allocator.description.contains("8 = milp"),
                "{}",
                allocator.description
            );
            assert_eq!(allocator.var_type.access(version), Access::Int32);
            assert_eq!(table.by_name("modulator").unwrap().range, Some((1, 5)));
        }
    }

    #[test]
    fn start_values_are_the_documented_defaults() {
        let table = VariableTable::new(&names(2), [0.0; 3]);
        let start = |name: &str| table.by_name(name).unwrap().start;
        assert_eq!(start("u_max"), Some(Start::Real(10.0)));
        assert_eq!(start("t_mib"), Some(Start::Real(0.015)));
        assert_eq!(start("f_ctrl"), Some(Start::Real(10.0 / 3.0)));
        assert_eq!(start("f_pwm"), Some(Start::Real(1000.0 / 3.0)));
        // milp is item 8 of pinv, pinv_shift, pinv_double, ipi, lp, lp_round, lp_counter, milp, ...
        assert_eq!(start("allocator"), Some(Start::Integer(8)));
        // pwm is item 3 of ideal, bang_bang, pwm, pwpf, sigma_delta
        assert_eq!(start("modulator"), Some(Start::Integer(3)));
        assert_eq!(start("thruster[1].available"), Some(Start::Boolean(true)));
        let table = VariableTable::new(&names(2), [0.1, -0.2, 0.3]);
        let start = |name: &str| table.by_name(name).unwrap().start;
        assert_eq!(start("com_x"), Some(Start::Real(0.1)));
        assert_eq!(start("com_y"), Some(Start::Real(-0.2)));
        assert_eq!(start("com_z"), Some(Start::Real(0.3)));
        let com_y = table.by_name("com_y").unwrap();
        assert_eq!(com_y.causality, Causality::Input);
        assert_eq!(com_y.unit, Some("m"));
    }

    #[test]
    fn enumeration_setters_reject_values_outside_the_items() {
        let mut s = TmfSettings::default();
        assert!(Setting::Allocator.set_enumeration(&mut s, 1));
        assert_eq!(s.method, Method::Pinv);
        assert!(Setting::Allocator.set_enumeration(&mut s, 11));
        assert_eq!(s.method, Method::Qp);
        assert!(Setting::Allocator.set_enumeration(&mut s, 12));
        assert_eq!(s.method, Method::ThrForceMapping);
        assert!(!Setting::Allocator.set_enumeration(&mut s, 0));
        assert!(!Setting::Allocator.set_enumeration(&mut s, 13));
        assert!(!Setting::Modulator.set_enumeration(&mut s, 6));
        assert!(Setting::Modulator.set_enumeration(&mut s, 5));
        assert_eq!(s.modulator, ModulatorKind::SigmaDelta);
    }

    #[test]
    fn every_real_setting_round_trips_through_the_table() {
        for (k, setting) in Setting::all().into_iter().enumerate() {
            if setting.var_type(EnumerationStyle::Enumeration) != VarType::Real {
                continue;
            }
            let mut s = TmfSettings::default();
            let value = 0.125 + k as f64;
            assert!(setting.set_value(&mut s, value));
            assert_eq!(setting.value(&s), value, "{}", setting.name());
        }
    }
}
