//! The variable table of the FMU: the single source of truth for value references, names, types,
//! causality/variability/initial, units and start values. Get/set dispatch in [`super::model`]
//! and `modelDescription.xml` in [`super::model_description`] are both generated from it, so
//! they cannot disagree.
//!
//! Layout of the table (value reference = position in the table):
//! 1. parameters (`u_max`, `t_mib`, `f_ctrl`, `f_pwm`, `allocator`, `modulator` and the weights
//!    and tuning values of [`TmfSettings`]), causality `parameter`, variability `fixed`;
//! 2. the commanded wrench `Fx .. Tz` (inputs, body frame);
//! 3. the scalar outputs (`applied_*`, `planned_*`, `fuel`, `n_on`, `valve_openings`, `status`,
//!    `solve_time_us`);
//! 4. one block per thruster `i = 1..n`: `thruster[i].available` (input) and `.on`, `.thrust`,
//!    `.assigned`, `.impulse` (outputs).

use crate::alloc::Method;
use crate::config::WRENCH_AXES;
use crate::modulate::ModulatorKind;
use crate::settings::TmfSettings;

/// FMI base type of a variable. Enumerations are accessed through the Integer functions.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    Enumeration(EnumType),
}

impl VarType {
    /// The FMI element name (`Real`, `Integer`, ...).
    pub fn element(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::Enumeration(_) => "Enumeration",
        }
    }

    /// The fmi2Get/fmi2Set function family that accesses this type.
    pub fn access_family(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer | VarType::Enumeration(_) => "Integer",
            VarType::Boolean => "Boolean",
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
                .map(|m| {
                    (
                        m.name(),
                        format!("{} of thesis section 2.3", m.thesis_label()),
                    )
                })
                .collect(),
            EnumType::Modulator => ModulatorKind::ALL
                .iter()
                .map(|m| (m.name(), modulator_description(*m).to_string()))
                .collect(),
        }
    }

    /// Number of items; valid values are `1..=len`.
    pub fn item_count(self) -> i32 {
        match self {
            EnumType::Allocator => Method::ALL.len() as i32,
            EnumType::Modulator => ModulatorKind::ALL.len() as i32,
        }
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
}

impl Causality {
    pub fn name(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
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
}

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
        }
    }

    fn var_type(self) -> VarType {
        match self {
            Setting::Allocator => VarType::Enumeration(EnumType::Allocator),
            Setting::Modulator => VarType::Enumeration(EnumType::Modulator),
            Setting::MilpNodeLimit => VarType::Integer,
            _ => VarType::Real,
        }
    }

    fn unit(self) -> Option<&'static str> {
        match self {
            Setting::UMax | Setting::MilpTolForce | Setting::UCut => Some("N"),
            Setting::MilpTolTorque => Some("N.m"),
            Setting::TMib => Some("s"),
            Setting::FCtrl | Setting::FPwm => Some("Hz"),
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
            Setting::Allocator | Setting::Modulator => {}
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
        }
    }

    /// Stores an enumeration setting from its 1-based item value, or the Integer setting
    /// `milp_node_limit` (>= 0); `false` when out of range.
    pub fn set_enumeration(self, s: &mut TmfSettings, value: i32) -> bool {
        if self == Setting::MilpNodeLimit {
            s.alloc.milp_node_limit = u64::try_from(value).unwrap_or(0);
            return value >= 0;
        }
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

/// What a variable is bound to in the model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Binding {
    Setting(Setting),
    /// Commanded wrench component 0..6 (body frame).
    Command(usize),
    Available(usize),
    On(usize),
    Thrust(usize),
    Assigned(usize),
    Impulse(usize),
    /// Mean body wrench over the last communication step, component 0..6.
    Applied(usize),
    /// Mean body wrench the current control interval delivers, component 0..6.
    Planned(usize),
    Fuel,
    NOn,
    ValveOpenings,
    Status,
    SolveTime,
}

/// Start value of a variable as it appears in `modelDescription.xml`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Start {
    Real(f64),
    Integer(i32),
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
    pub binding: Binding,
}

/// Unit definitions `(name, kg, m, s exponents, factor)` for every unit the table uses.
pub const UNITS: [(&str, i32, i32, i32, f64); 6] = [
    ("N", 1, 1, -2, 1.0),
    ("N.m", 1, 2, -2, 1.0),
    ("N.s", 1, 1, -1, 1.0),
    ("s", 0, 0, 1, 1.0),
    ("Hz", 0, 0, -1, 1.0),
    ("us", 0, 0, 1, 1e-6),
];

/// The variables of an FMU for a layout with the given thruster names.
#[derive(Debug, Clone, PartialEq)]
pub struct VariableTable {
    variables: Vec<Variable>,
}

impl VariableTable {
    /// Builds the table for `thruster_names.len()` thrusters (names only go into descriptions).
    pub fn new(thruster_names: &[String]) -> VariableTable {
        let mut table = VariableTable {
            variables: Vec::new(),
        };
        table.add_parameters();
        table.add_command_inputs();
        table.add_scalar_outputs();
        for (i, name) in thruster_names.iter().enumerate() {
            table.add_thruster(i, name);
        }
        table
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

    fn push(&mut self, mut variable: Variable) {
        variable.value_reference = self.variables.len() as u32;
        self.variables.push(variable);
    }

    fn add_parameters(&mut self) {
        let defaults = TmfSettings::default();
        for setting in Setting::all() {
            let var_type = setting.var_type();
            let start = match var_type {
                VarType::Real => Start::Real(setting.value(&defaults)),
                _ => Start::Integer(setting.value(&defaults) as i32),
            };
            self.push(Variable {
                name: setting.name(),
                value_reference: 0,
                var_type,
                causality: Causality::Parameter,
                variability: Variability::Fixed,
                initial: Some(Initial::Exact),
                unit: setting.unit(),
                description: setting.description(),
                start: Some(start),
                binding: Binding::Setting(setting),
            });
        }
    }

    fn add_command_inputs(&mut self) {
        for (axis, name) in WRENCH_AXES.iter().enumerate() {
            let kind = if axis < 3 { "force" } else { "torque" };
            self.push(Variable {
                name: (*name).to_string(),
                value_reference: 0,
                var_type: VarType::Real,
                causality: Causality::Input,
                variability: Variability::Continuous,
                initial: None,
                unit: Some(axis_unit(axis)),
                description: format!(
                    "Commanded {kind} {name}, body frame (sampled at control ticks)"
                ),
                start: Some(Start::Real(0.0)),
                binding: Binding::Command(axis),
            });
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

    fn add_thruster(&mut self, i: usize, thruster: &str) {
        let prefix = format!("thruster[{}]", i + 1);
        self.push(Variable {
            name: format!("{prefix}.available"),
            value_reference: 0,
            var_type: VarType::Boolean,
            causality: Causality::Input,
            variability: Variability::Discrete,
            initial: None,
            unit: None,
            description: format!(
                "{thruster} may be used (false: out of the allocation from the next control tick)"
            ),
            start: Some(Start::Boolean(true)),
            binding: Binding::Available(i),
        });
        self.push(output(
            format!("{prefix}.on"),
            VarType::Boolean,
            Variability::Discrete,
            None,
            format!("{thruster} valve open just before the communication point"),
            Binding::On(i),
        ));
        self.push(output(
            format!("{prefix}.thrust"),
            VarType::Real,
            Variability::Continuous,
            Some("N"),
            format!("{thruster} thrust just before the communication point"),
            Binding::Thrust(i),
        ));
        self.push(output(
            format!("{prefix}.assigned"),
            VarType::Real,
            Variability::Discrete,
            Some("N"),
            format!(
                "{thruster} allocation of the current control interval after dead-zone handling"
            ),
            Binding::Assigned(i),
        ));
        self.push(output(
            format!("{prefix}.impulse"),
            VarType::Real,
            Variability::Continuous,
            Some("N.s"),
            format!("{thruster} cumulative impulse"),
            Binding::Impulse(i),
        ));
    }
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
        binding,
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
        let table = VariableTable::new(&names(24));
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
        let small = VariableTable::new(&names(2)).variables().len();
        let large = VariableTable::new(&names(24)).variables().len();
        assert_eq!(large - small, 22 * 5);
        let table = VariableTable::new(&names(24));
        for suffix in ["available", "on", "thrust", "assigned", "impulse"] {
            assert!(table.by_name(&format!("thruster[24].{suffix}")).is_some());
        }
    }

    #[test]
    fn start_values_are_the_documented_defaults() {
        let table = VariableTable::new(&names(2));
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
    }

    #[test]
    fn enumeration_setters_reject_values_outside_the_items() {
        let mut s = TmfSettings::default();
        assert!(Setting::Allocator.set_enumeration(&mut s, 1));
        assert_eq!(s.method, Method::Pinv);
        assert!(Setting::Allocator.set_enumeration(&mut s, 11));
        assert_eq!(s.method, Method::Qp);
        assert!(!Setting::Allocator.set_enumeration(&mut s, 0));
        assert!(!Setting::Allocator.set_enumeration(&mut s, 12));
        assert!(!Setting::Modulator.set_enumeration(&mut s, 6));
        assert!(Setting::Modulator.set_enumeration(&mut s, 5));
        assert_eq!(s.modulator, ModulatorKind::SigmaDelta);
    }

    #[test]
    fn every_real_setting_round_trips_through_the_table() {
        for (k, setting) in Setting::all().into_iter().enumerate() {
            if setting.var_type() != VarType::Real {
                continue;
            }
            let mut s = TmfSettings::default();
            let value = 0.125 + k as f64;
            setting.set_real(&mut s, value);
            assert_eq!(setting.value(&s), value, "{}", setting.name());
        }
    }
}
