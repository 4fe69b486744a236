//! The TMF as an FMI co-simulation [`Model`] of either version: parameters and inputs are stored
//! as the variable table describes them; ExitInitializationMode builds the [`Tmf`] pipeline;
//! DoStep advances it by the master's step ([`MasterStep`]: `t_start`,
//! `currentCommunicationPoint + h` and `h`), so the control ticks at `t_start + k / f_ctrl` and
//! the PWM slots come from its integer counters. A communication point must continue the last
//! one within the rounding of these times ([`time_rounding`]: a few ulps), else the step is
//! refused naming both times.
//!
//! Inputs are zero-order held: a value set before a step is the one in effect at every control
//! tick the step starts from or crosses. The centre of mass `com_x..com_z` is an input too
//! (start: the layout's `center_of_mass`); a non-finite value, or one beyond
//! [`MAX_CENTER_OF_MASS`], is refused by the setter with an Error naming it, and the previous
//! value stays in effect. A NaN or infinite command at a tick switches all thrusters off for
//! that interval (status 3) and turns the step's status into a Warning.
//!
//! With early return allowed (FMI 3), a step stops at the first valve edge it would cross
//! ([`Tmf::next_valve_edge`]; an edge on a control tick is found by processing the tick,
//! [`Tmf::process_due_tick`]); see the module documentation of [`super`].

use super::instance::{AccessError, Model, Seconds, StepOutcome};
use super::model_description::{self, ModelDescription};
use super::variables::{Access, Binding, Setting, ThrusterQuantity, Variable, VariableTable};
use super::{ExportOptions, FmiVersion};
use crate::config::Layout;
use crate::geometry::{Geometry, Wrench};
use crate::settings::TmfSettings;
use crate::tmf::{
    time_rounding, MasterStep, StepReport, Tmf, TmfState, MAX_CENTER_OF_MASS, MAX_SLOT_SNAP,
};
use serde::{Deserialize, Serialize};
use std::path::Path;
use thiserror::Error;

/// Name of the layout file inside the FMU's `resources/` directory.
pub const LAYOUT_RESOURCE: &str = "layout.json";

/// Name of the export options file inside `resources/` ([`ExportOptions`] as JSON; an FMU
/// without it has the default options).
pub const OPTIONS_RESOURCE: &str = "interface.json";

/// Relative distance past stopTime within which a step's end still counts as the stop instant:
/// the drift of a master clock summed over a few million steps (about one ulp per step).
pub const STOP_TIME_DRIFT: f64 = 1e-9;
/// Why a model could not be created.
#[derive(Debug, Error)]
pub enum ModelError {
    #[error("cannot read the layout resource '{path}': {message}")]
    MissingResource { path: String, message: String },
    #[error("the layout resource '{path}' is invalid: {message}")]
    BadLayout { path: String, message: String },
    #[error("the export options resource '{path}' is invalid: {message}")]
    BadOptions { path: String, message: String },
    #[error("{argument} {given} does not match this FMU's {kind} {expected} (layout, interface or FMI version changed: rebuild the FMU)")]
    GuidMismatch {
        argument: &'static str,
        kind: &'static str,
        given: String,
        expected: String,
    },
}

/// The TMF behind the FMI layer.
pub struct TmfModel {
    description: ModelDescription,
    table: VariableTable,
    geometry: Geometry,
    settings: TmfSettings,
    command: Wrench,
    available: Vec<bool>,
    /// The centre of mass as last set (body frame, m).
    center_of_mass: [f64; 3],
    tmf: Option<Tmf>,
    start_time: f64,
    /// The stop time the importer defined (no step may end past it), if any.
    stop_time: Option<f64>,
    /// The master's time at the end of the last successful step (`t + h` as it passed them).
    last_time: f64,
}

/// What fmi2GetFMUstate keeps of a [`TmfModel`]. Floats are stored as bit patterns so that NaN
/// inputs and every last bit survive serialization.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct TmfModelState {
    settings: Vec<u64>,
    command: Vec<u64>,
    available: Vec<bool>,
    center_of_mass: Vec<u64>,
    start_time: u64,
    last_time: u64,
    /// Absent in states serialized before the stop time was kept (none defined).
    #[serde(default)]
    stop_time: Option<u64>,
    tmf: Option<TmfState>,
}

impl TmfModel {
    /// The FMI 2 model for `layout` with default parameters and export options.
    pub fn new(layout: &Layout) -> Result<TmfModel, crate::config::ConfigError> {
        TmfModel::of_version(layout, FmiVersion::Fmi2, ExportOptions::default())
    }

    /// The model of the FMU of `version` with `options` for `layout`, default parameters.
    pub fn of_version(
        layout: &Layout,
        version: FmiVersion,
        options: ExportOptions,
    ) -> Result<TmfModel, crate::config::ConfigError> {
        let geometry = Geometry::from_layout(layout)?;
        let table = VariableTable::build(
            &geometry.thruster_names,
            geometry.center_of_mass(),
            version,
            options,
        );
        let description = model_description::generate(layout, &table);
        let n = geometry.n_thrusters();
        let center_of_mass = geometry.center_of_mass();
        Ok(TmfModel {
            description,
            table,
            geometry,
            settings: TmfSettings::default(),
            command: Wrench::zeros(),
            available: vec![true; n],
            center_of_mass,
            tmf: None,
            start_time: 0.0,
            stop_time: None,
            last_time: 0.0,
        })
    }

    /// The model of an unzipped FMU of `version`: reads `layout.json` (and `interface.json`)
    /// from its resources directory and checks that the importer's GUID (FMI 3: instantiation
    /// token) is this FMU's.
    pub fn from_resources(
        resources: &Path,
        guid: &str,
        version: FmiVersion,
    ) -> Result<TmfModel, ModelError> {
        let path = resources.join(LAYOUT_RESOURCE);
        let shown = path.display().to_string();
        let text = std::fs::read_to_string(&path).map_err(|e| ModelError::MissingResource {
            path: shown.clone(),
            message: e.to_string(),
        })?;
        let bad = |message: String| ModelError::BadLayout {
            path: shown.clone(),
            message,
        };
        let layout = Layout::from_json(&text).map_err(|e| bad(e.to_string()))?;
        let options = read_options(resources)?;
        let model =
            TmfModel::of_version(&layout, version, options).map_err(|e| bad(e.to_string()))?;
        if model.description.guid != guid {
            return Err(ModelError::GuidMismatch {
                argument: match version {
                    FmiVersion::Fmi2 => "fmuGUID",
                    FmiVersion::Fmi3 => "instantiationToken",
                },
                kind: match version {
                    FmiVersion::Fmi2 => "GUID",
                    FmiVersion::Fmi3 => "instantiation token",
                },
                given: guid.to_string(),
                expected: model.description.guid.clone(),
            });
        }
        Ok(model)
    }

    /// The generated model description.
    pub fn description(&self) -> &ModelDescription {
        &self.description
    }

    /// The variable table.
    pub fn table(&self) -> &VariableTable {
        &self.table
    }

    fn variable(&self, vr: u32) -> Result<&Variable, AccessError> {
        self.table
            .get(vr)
            .ok_or(AccessError::UnknownValueReference(vr))
    }

    /// The variable `vr`, checked to be accessible with functions of family `access`.
    fn typed(&self, vr: u32, access: Access) -> Result<&Variable, AccessError> {
        let v = self.variable(vr)?;
        let version = self.table.version();
        let family = v.var_type.access(version);
        if family == access {
            return Ok(v);
        }
        let prefix = version.prefix();
        let suffix = family.suffix(version);
        Err(AccessError::WrongType {
            name: v.name.clone(),
            vr,
            actual: v.var_type.element(version),
            functions: format!("{prefix}Get{suffix}/{prefix}Set{suffix}"),
        })
    }

    /// The binding of element `element` of `vr` once [`Model::set`] of `value` is known to
    /// succeed (settable now, a valid value): shared by [`Model::check_set`] and [`Model::set`],
    /// so a set looks the variable up once.
    fn checked_binding(
        &self,
        vr: u32,
        element: usize,
        access: Access,
        value: f64,
        initialized: bool,
    ) -> Result<Binding, AccessError> {
        let binding = self
            .settable(vr, access, initialized)?
            .binding
            .element(element);
        match binding {
            // Parameters are settable only before initialization ends (never on the per-tick
            // path), so trying the value on a copy of the settings allocates nothing later.
            Binding::Setting(setting) if setting.enumeration().is_some() => {
                let mut scratch = self.settings.clone();
                if !enumeration_item(value)
                    .is_some_and(|item| setting.set_enumeration(&mut scratch, item))
                {
                    return Err(TmfModel::not_an_item(self.variable(vr)?, setting, value));
                }
            }
            Binding::Setting(setting) => {
                let mut scratch = self.settings.clone();
                if !setting.set_value(&mut scratch, value) {
                    return Err(self.invalid_setting(vr, setting, value));
                }
            }
            Binding::NThrusters => {
                let n = self.available.len();
                if value != n as f64 {
                    return Err(AccessError::InvalidValue {
                        name: self.variable(vr)?.name.clone(),
                        vr,
                        value: value.to_string(),
                        reason: format!(
                            "the layout '{}' has {n} thrusters and the arrays are sized by it (build the FMU of another layout to change it)",
                            self.geometry.name
                        ),
                    });
                }
            }
            Binding::CenterOfMass(axis) => self.check_center_of_mass(vr, axis, value)?,
            _ => {}
        }
        Ok(binding)
    }

    fn settable(
        &self,
        vr: u32,
        access: Access,
        initialized: bool,
    ) -> Result<&Variable, AccessError> {
        let v = self.typed(vr, access)?;
        let refuse = |reason| AccessError::NotSettable {
            name: v.name.clone(),
            vr,
            reason,
        };
        match v.binding {
            Binding::Setting(_) if initialized => Err(refuse(
                "it is a fixed parameter and initialization has ended (set it before ExitInitializationMode)",
            )),
            Binding::NThrusters if initialized => Err(refuse(
                "it is a fixed structural parameter and initialization has ended (set it in Configuration Mode)",
            )),
            Binding::Setting(_)
            | Binding::Command(_)
            | Binding::CenterOfMass(_)
            | Binding::NThrusters
            | Binding::Thruster {
                quantity: ThrusterQuantity::Available,
                ..
            } => Ok(v),
            Binding::Time => Err(refuse("it is the independent variable")),
            _ => Err(refuse("it is an output")),
        }
    }

    /// The error for a value the (non-enumeration) parameter `setting` does not take.
    fn invalid_setting(&self, vr: u32, setting: Setting, value: f64) -> AccessError {
        AccessError::InvalidValue {
            name: self
                .variable(vr)
                .map_or_else(|_| setting.name().to_string(), |v| v.name.clone()),
            vr,
            value: value.to_string(),
            reason: match setting {
                Setting::MilpNodeLimit => "must be an integer >= 0 (0 = unlimited)".into(),
                _ => "is not a value of this parameter's type".into(),
            },
        }
    }

    /// The error for a value outside the items of the enumeration parameter `v`.
    fn not_an_item(v: &Variable, setting: Setting, value: f64) -> AccessError {
        let items = setting.enumeration().map_or_else(String::new, |e| {
            format!(
                "{} (1..={}: {})",
                e.type_name(),
                e.item_count(),
                e.item_list()
            )
        });
        AccessError::InvalidValue {
            name: v.name.clone(),
            vr: v.value_reference,
            value: value.to_string(),
            reason: format!("not an item of the enumeration {items}"),
        }
    }

    /// The value of an output binding (zero before initialization: nothing ran yet).
    fn output_value(&self, binding: Binding) -> f64 {
        let Some(tmf) = &self.tmf else {
            return 0.0;
        };
        let o = tmf.outputs();
        match binding {
            Binding::Thruster { quantity, first: i } => match quantity {
                ThrusterQuantity::On => f64::from(u8::from(o.on[i])),
                ThrusterQuantity::Thrust => o.thrust[i],
                ThrusterQuantity::Assigned => o.assigned[i],
                ThrusterQuantity::Impulse => o.impulse[i],
                ThrusterQuantity::Available => f64::from(u8::from(self.available[i])),
            },
            Binding::Applied(axis) => o.applied[axis],
            Binding::Planned(axis) => o.planned[axis],
            Binding::Fuel => o.fuel,
            Binding::NOn => f64::from(o.n_on),
            // saturates rather than wrapping (2^31 openings are years of firing)
            Binding::ValveOpenings => (o.valve_openings as f64).min(f64::from(i32::MAX)),
            Binding::Status => f64::from(o.status as i32),
            Binding::SolveTime => o.solve_time_us,
            Binding::Setting(_)
            | Binding::Command(_)
            | Binding::CenterOfMass(_)
            | Binding::NThrusters
            | Binding::Time => 0.0,
        }
    }

    fn value(&self, binding: Binding) -> f64 {
        match binding {
            Binding::Setting(setting) => setting.value(&self.settings),
            Binding::Command(axis) => self.command[axis],
            Binding::Thruster {
                quantity: ThrusterQuantity::Available,
                first: i,
            } => f64::from(u8::from(self.available[i])),
            Binding::NThrusters => self.available.len() as f64,
            Binding::Time => self.last_time,
            Binding::CenterOfMass(axis) => self.center_of_mass[axis],
            other => self.output_value(other),
        }
    }

    fn apply_inputs(&mut self) {
        if let Some(tmf) = &mut self.tmf {
            tmf.set_command(&self.command);
            for (i, &available) in self.available.iter().enumerate() {
                tmf.set_available(i, available);
            }
            // Every component was checked when it was set.
            let _ = tmf.set_center_of_mass(self.center_of_mass);
        }
    }

    /// Refuses a non-finite or far-off centre-of-mass component by name.
    fn check_center_of_mass(&self, vr: u32, axis: usize, value: f64) -> Result<(), AccessError> {
        if !(value.is_finite() && value.abs() <= MAX_CENTER_OF_MASS) {
            let name = self
                .variable(vr)
                .map_or_else(|_| String::new(), |v| v.name.clone());
            return Err(AccessError::InvalidValue {
                name,
                vr,
                value: value.to_string(),
                reason: format!(
                    "the centre of mass must be finite and within {MAX_CENTER_OF_MASS} m of the body origin; the previous value {} m stays in effect",
                    self.center_of_mass[axis]
                ),
            });
        }
        Ok(())
    }

    /// Checks that a step continues where the last one ended.
    fn check_continuity(&self, current_time: f64, step_size: f64) -> Result<(), String> {
        if !current_time.is_finite() {
            return Err(format!(
                "currentCommunicationPoint = {current_time} is not finite"
            ));
        }
        if !(step_size.is_finite() && step_size > 0.0) {
            return Err(format!(
                "communicationStepSize = {step_size} is invalid: it must be a finite number > 0"
            ));
        }
        // The master computes its points as `start + k h` or `t += h`: both round by a few ulps
        // of the times involved, and nothing else may separate two consecutive points.
        let scale = current_time.abs().max(self.last_time.abs()) + self.start_time.abs();
        let tolerance = time_rounding(scale);
        let gap = current_time - self.last_time;
        if gap.abs() > tolerance {
            return Err(format!(
                "currentCommunicationPoint = {} s does not continue the last communication point {} s: they differ by {gap:e} s, more than the rounding ({tolerance:e} s) of these times (a step was skipped or repeated)",
                Seconds(current_time),
                Seconds(self.last_time)
            ));
        }
        self.check_stop_time(current_time + step_size)
    }

    /// Refuses a step that ends past the importer's stopTime (beyond the rounding of the times):
    /// "if the environment tries to compute past stopTime the FMU has to return fmi2Error"
    /// (FMI 2.0 section 2.1.6; FMI 3.0 section 2.3.4 likewise). A master that sums its step
    /// sizes drifts by up to about one ulp per step, so an end within [`STOP_TIME_DRIFT`] of the
    /// stop time (relative) is the stop instant too.
    fn check_stop_time(&self, end: f64) -> Result<(), String> {
        let Some(stop) = self.stop_time else {
            return Ok(());
        };
        let scale = end.abs().max(stop.abs()) + self.start_time.abs();
        let tolerance = time_rounding(scale).max(STOP_TIME_DRIFT * scale);
        if end - stop > tolerance {
            return Err(format!(
                "the step ends at t = {} s, past stopTime = {} s: the importer defined the experiment to stop there (stopTimeDefined)",
                Seconds(end),
                Seconds(stop)
            ));
        }
        Ok(())
    }
}

impl Model for TmfModel {
    type State = TmfModelState;

    fn guid(&self) -> &str {
        &self.description.guid
    }

    fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Result<(), String> {
        if !start_time.is_finite() {
            return Err(format!("startTime = {start_time} is not finite"));
        }
        // +inf is accepted: some importers say "no stop time" that way.
        if let Some(stop) = stop_time.filter(|stop| stop.is_nan() || *stop < start_time) {
            return Err(format!(
                "stopTime = {} is invalid: it must be a time >= startTime = {}",
                Seconds(stop),
                Seconds(start_time)
            ));
        }
        self.start_time = start_time;
        self.stop_time = stop_time;
        self.last_time = start_time;
        Ok(())
    }

    fn exit_initialization(&mut self) -> Result<(), String> {
        let s = &self.settings;
        let tmf = Tmf::new(self.geometry.clone(), s.clone()).map_err(|e| {
            format!(
                "invalid parameters: {e} (u_max = {} N, t_mib = {} s, f_ctrl = {} Hz, f_pwm = {} Hz, allocator = {}, modulator = {})",
                s.u_max, s.t_mib, s.f_ctrl, s.f_pwm, s.method, s.modulator
            )
        })?;
        let resolution = time_rounding(2.0 * self.start_time.abs());
        if resolution * s.f_pwm > MAX_SLOT_SNAP {
            return Err(format!(
                "startTime = {} s is too far from 0 for f_pwm = {} Hz: doubles near it resolve only {resolution:e} s, more than {MAX_SLOT_SNAP} of a PWM slot of {:e} s",
                self.start_time,
                s.f_pwm,
                1.0 / s.f_pwm
            ));
        }
        self.tmf = Some(tmf);
        self.apply_inputs();
        self.last_time = self.start_time;
        Ok(())
    }

    fn do_step(
        &mut self,
        current_time: f64,
        step_size: f64,
        early_return_allowed: bool,
    ) -> Result<StepOutcome, String> {
        self.check_continuity(current_time, step_size)?;
        let Some(tmf) = &mut self.tmf else {
            return Err("the TMF is not initialized".into());
        };
        let end = current_time + step_size;
        let step = MasterStep {
            start: self.start_time,
            end,
            step: step_size,
        };
        // The pipeline snaps communication points onto the slot grid within their rounding.
        let (report, early_edge) = if early_return_allowed {
            advance_to_first_edge(tmf, step)?
        } else {
            (tmf.advance(step).map_err(|e| e.to_string())?, None)
        };
        self.last_time = early_edge.map_or(end, |edge| self.start_time + edge);
        let warning = report.first_invalid_tick_time.map(|tick| {
            format!(
                "the commanded wrench is NaN or infinite at {} control tick(s), the first at t = {} s: all thrusters off for those intervals (status 3)",
                report.invalid_input_ticks,
                rounded_to_nanoseconds(self.start_time + tick)
            )
        });
        Ok(StepOutcome {
            warning,
            events: report.ticks,
            early_return: early_edge.is_some(),
        })
    }

    fn last_successful_time(&self) -> f64 {
        self.last_time
    }

    fn reset(&mut self) {
        self.settings = TmfSettings::default();
        self.command = Wrench::zeros();
        self.available.fill(true);
        self.center_of_mass = self.geometry.center_of_mass();
        self.tmf = None;
        self.start_time = 0.0;
        self.stop_time = None;
        self.last_time = 0.0;
    }

    fn value_count(&self, vr: u32) -> usize {
        self.table.get(vr).map_or(1, Variable::len)
    }

    fn get(&self, vr: u32, element: usize, access: Access) -> Result<f64, AccessError> {
        let v = self.typed(vr, access)?;
        Ok(self.value(v.binding.element(element)))
    }

    fn check_set(
        &self,
        vr: u32,
        element: usize,
        access: Access,
        value: f64,
        initialized: bool,
    ) -> Result<(), AccessError> {
        self.checked_binding(vr, element, access, value, initialized)
            .map(|_| ())
    }

    fn set(
        &mut self,
        vr: u32,
        element: usize,
        access: Access,
        value: f64,
        initialized: bool,
    ) -> Result<(), AccessError> {
        match self.checked_binding(vr, element, access, value, initialized)? {
            Binding::Setting(setting) if setting.enumeration().is_some() => {
                if let Some(item) = enumeration_item(value) {
                    setting.set_enumeration(&mut self.settings, item);
                }
            }
            Binding::Setting(setting) => {
                setting.set_value(&mut self.settings, value);
            }
            Binding::Command(axis) => {
                self.command[axis] = value;
                if let Some(tmf) = &mut self.tmf {
                    tmf.set_command(&self.command);
                }
            }
            Binding::Thruster { first: i, .. } => {
                let available = value != 0.0;
                self.available[i] = available;
                if let Some(tmf) = &mut self.tmf {
                    tmf.set_available(i, available);
                }
            }
            Binding::CenterOfMass(axis) => {
                self.center_of_mass[axis] = value;
                if let Some(tmf) = &mut self.tmf {
                    let _ = tmf.set_center_of_mass(self.center_of_mass);
                }
            }
            // `checked_binding` returns only the bindings above and n_thrusters, which has its
            // one value (checked).
            _ => {}
        }
        Ok(())
    }

    fn settable_in_configuration_mode(&self, vr: u32) -> Result<(), AccessError> {
        match self.table.get(vr) {
            Some(v) if v.binding != Binding::NThrusters => Err(AccessError::NotSettable {
                name: v.name.clone(),
                vr,
                reason: "Configuration Mode admits only structural parameters (n_thrusters): set it after fmi3ExitConfigurationMode",
            }),
            _ => Ok(()),
        }
    }

    fn save_state(&self) -> TmfModelState {
        TmfModelState {
            settings: Setting::all()
                .into_iter()
                .map(|s| s.value(&self.settings).to_bits())
                .collect(),
            command: self.command.iter().map(|v| v.to_bits()).collect(),
            available: self.available.clone(),
            center_of_mass: self.center_of_mass.iter().map(|v| v.to_bits()).collect(),
            start_time: self.start_time.to_bits(),
            last_time: self.last_time.to_bits(),
            stop_time: self.stop_time.map(f64::to_bits),
            tmf: self.tmf.as_ref().map(Tmf::save_state),
        }
    }

    fn restore_state(&mut self, state: &TmfModelState) -> Result<(), String> {
        let settings = self.settings_of(state)?;
        if state.command.len() != 6
            || state.available.len() != self.available.len()
            || state.center_of_mass.len() != 3
        {
            return Err(format!(
                "the state has {} wrench components, {} centre-of-mass components and {} thrusters, this FMU has 6, 3 and {}",
                state.command.len(),
                state.center_of_mass.len(),
                state.available.len(),
                self.available.len()
            ));
        }
        let center_of_mass = [0, 1, 2].map(|axis| f64::from_bits(state.center_of_mass[axis]));
        if center_of_mass
            .iter()
            .any(|v| !(v.is_finite() && v.abs() <= MAX_CENTER_OF_MASS))
        {
            return Err(format!(
                "the state's centre of mass {center_of_mass:?} is not finite or beyond {MAX_CENTER_OF_MASS} m"
            ));
        }
        let (start_time, last_time, stop_time) = times_of(state)?;
        match &state.tmf {
            Some(saved) => self.restore_tmf(&settings, saved)?,
            None => self.tmf = None,
        }
        self.settings = settings;
        for (value, bits) in self.command.iter_mut().zip(&state.command) {
            *value = f64::from_bits(*bits);
        }
        self.available.copy_from_slice(&state.available);
        self.center_of_mass = center_of_mass;
        self.start_time = start_time;
        self.last_time = last_time;
        self.stop_time = stop_time;
        Ok(())
    }
}

/// The start, last and stop time of a state, checked as setup_experiment and doStep would
/// (a tampered serialized state must not restore a time no call could have set).
fn times_of(state: &TmfModelState) -> Result<(f64, f64, Option<f64>), String> {
    let start = f64::from_bits(state.start_time);
    let last = f64::from_bits(state.last_time);
    let stop = state.stop_time.map(f64::from_bits);
    let valid = start.is_finite()
        && last.is_finite()
        && last >= start
        && stop.map_or(true, |stop| stop >= start);
    if !valid {
        return Err(format!(
            "the state's times are inconsistent: start {} s, last communication point {} s, stop {} (finite, start <= last, stop >= start)",
            Seconds(start),
            Seconds(last),
            stop.map_or("none".to_string(), |stop| format!("{} s", Seconds(stop)))
        ));
    }
    Ok((start, last, stop))
}

impl TmfModel {
    fn settings_of(&self, state: &TmfModelState) -> Result<TmfSettings, String> {
        let all = Setting::all();
        if state.settings.len() != all.len() {
            return Err(format!(
                "the state has {} parameters, this FMU has {}",
                state.settings.len(),
                all.len()
            ));
        }
        let mut settings = TmfSettings::default();
        for (setting, bits) in all.into_iter().zip(&state.settings) {
            let value = f64::from_bits(*bits);
            if !setting.set_value(&mut settings, value) {
                return Err(format!(
                    "{} = {value} in the state is invalid",
                    setting.name()
                ));
            }
        }
        Ok(settings)
    }

    /// Puts the pipeline into the saved state: the current one when its settings match (a
    /// failed restore leaves it untouched), else a new one.
    fn restore_tmf(&mut self, settings: &TmfSettings, saved: &TmfState) -> Result<(), String> {
        if let Some(current) = self.tmf.as_mut().filter(|t| t.settings() == settings) {
            return current.restore_state(saved).map_err(|e| e.to_string());
        }
        let mut fresh =
            Tmf::new(self.geometry.clone(), settings.clone()).map_err(|e| e.to_string())?;
        fresh.restore_state(saved).map_err(|e| e.to_string())?;
        self.tmf = Some(fresh);
        Ok(())
    }
}

/// Advances `tmf` by `step` and stops at the first valve edge strictly inside it; returns the
/// merged report and the edge [s since the start], if the step stopped there. Allocates nothing.
fn advance_to_first_edge(
    tmf: &mut Tmf,
    step: MasterStep,
) -> Result<(StepReport, Option<f64>), String> {
    let mut report = StepReport::default();
    // The tick at the step's start, if due, is processed as `advance` would; an edge there is
    // not crossed by this step.
    tmf.process_due_tick(&mut report);
    let mut remaining = step;
    loop {
        if let Some(edge) = tmf.next_valve_edge(remaining) {
            merge(
                &mut report,
                tmf.advance_to(edge).map_err(|e| e.to_string())?,
            );
            return Ok((report, Some(edge)));
        }
        let Some(tick) = tmf.next_tick_before(remaining) else {
            break;
        };
        merge(
            &mut report,
            tmf.advance_to(tick).map_err(|e| e.to_string())?,
        );
        remaining.step = (step.end - step.start) - tick;
        match tmf.process_due_tick(&mut report) {
            Some(true) => return Ok((report, Some(tick))),
            Some(false) => {}
            None => break, // not on the tick (cannot happen): finish the step normally
        }
    }
    merge(
        &mut report,
        tmf.advance(remaining).map_err(|e| e.to_string())?,
    );
    Ok((report, None))
}

fn merge(total: &mut StepReport, part: StepReport) {
    total.ticks += part.ticks;
    total.invalid_input_ticks += part.invalid_input_ticks;
    total.first_invalid_tick_time = total
        .first_invalid_tick_time
        .or(part.first_invalid_tick_time);
}

/// The export options in `resources/interface.json`, the defaults without that file.
fn read_options(resources: &Path) -> Result<ExportOptions, ModelError> {
    let path = resources.join(OPTIONS_RESOURCE);
    let Ok(text) = std::fs::read_to_string(&path) else {
        return Ok(ExportOptions::default());
    };
    serde_json::from_str(&text).map_err(|e| ModelError::BadOptions {
        path: path.display().to_string(),
        message: e.to_string(),
    })
}

/// The enumeration item a value names, if it is a whole number in the range of Int32.
fn enumeration_item(value: f64) -> Option<i32> {
    (value.fract() == 0.0 && value.abs() <= f64::from(i32::MAX)).then_some(value as i32)
}

/// A time for messages: `0.3` rather than `0.30000000000000004`.
fn rounded_to_nanoseconds(t: f64) -> f64 {
    (t * 1e9).round() / 1e9
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inputs_and_parameters_are_checked_by_name() {
        let mut model = TmfModel::new(&Layout::builtin("line2").unwrap()).unwrap();
        let vr = |name: &str| model.table().by_name(name).unwrap().value_reference;
        let (u_max, fx, on, allocator) =
            (vr("u_max"), vr("Fx"), vr("thruster[1].on"), vr("allocator"));
        assert!(model.set(u_max, 0, Access::Float64, 5.0, false).is_ok());
        let late = model
            .set(u_max, 0, Access::Float64, 5.0, true)
            .unwrap_err()
            .to_string();
        assert!(
            late.contains("u_max") && late.contains("fixed parameter"),
            "{late}"
        );
        let output = model
            .set(on, 0, Access::Boolean, 1.0, true)
            .unwrap_err()
            .to_string();
        assert!(
            output.contains("thruster[1].on") && output.contains("output"),
            "{output}"
        );
        let wrong = model.get(fx, 0, Access::Int32).unwrap_err().to_string();
        assert!(
            wrong.contains("'Fx'")
                && wrong.contains("is a Real: access it with fmi2GetReal/fmi2SetReal"),
            "{wrong}"
        );
        let item = model
            .set(allocator, 0, Access::Int32, 13.0, false)
            .unwrap_err()
            .to_string();
        assert!(
            item.contains("allocator")
                && item.contains("13")
                && item.contains("12 = thr_force_mapping"),
            "{item}"
        );
        assert!(matches!(
            model.get(100_000, 0, Access::Float64),
            Err(AccessError::UnknownValueReference(100_000))
        ));
    }

    #[test]
    fn fmi3_arrays_and_the_structural_parameter() {
        let layout = Layout::builtin("line2").unwrap();
        let mut model =
            TmfModel::of_version(&layout, FmiVersion::Fmi3, ExportOptions::default()).unwrap();
        let vr = |name: &str| model.table().by_name(name).unwrap().value_reference;
        let (available, n, allocator) = (vr("available"), vr("n_thrusters"), vr("allocator"));
        assert_eq!(model.value_count(available), 2);
        model
            .set(available, 1, Access::Boolean, 0.0, false)
            .unwrap();
        assert_eq!(model.get(available, 0, Access::Boolean).unwrap(), 1.0);
        assert_eq!(model.get(available, 1, Access::Boolean).unwrap(), 0.0);
        assert_eq!(model.get(n, 0, Access::UInt64).unwrap(), 2.0);
        assert!(model.set(n, 0, Access::UInt64, 2.0, false).is_ok());
        let resized = model
            .set(n, 0, Access::UInt64, 3.0, false)
            .unwrap_err()
            .to_string();
        assert!(
            resized.contains("n_thrusters") && resized.contains("has 2 thrusters"),
            "{resized}"
        );
        let int32 = model
            .get(allocator, 0, Access::Int32)
            .unwrap_err()
            .to_string();
        assert!(int32.contains("fmi3GetInt64/fmi3SetInt64"), "{int32}");
        model.set(allocator, 0, Access::Int64, 5.0, false).unwrap();
        assert_eq!(model.get(allocator, 0, Access::Int64).unwrap(), 5.0);
    }

    #[test]
    fn the_centre_of_mass_is_an_input_refused_by_name_when_not_finite() {
        let mut layout = Layout::builtin("ref24").unwrap();
        layout.center_of_mass = Some([0.0, 0.1, 0.0]);
        let mut model = TmfModel::new(&layout).unwrap();
        let vr = |name: &str| model.table().by_name(name).unwrap().value_reference;
        let (com_x, com_y) = (vr("com_x"), vr("com_y"));
        assert_eq!(
            model.get(com_y, 0, Access::Float64).unwrap(),
            0.1,
            "start: the layout's"
        );
        model.exit_initialization().unwrap();
        model.set(com_x, 0, Access::Float64, 0.04, true).unwrap();
        for bad in [f64::NAN, f64::INFINITY, 1e300] {
            let message = model
                .set(com_x, 0, Access::Float64, bad, true)
                .unwrap_err()
                .to_string();
            assert!(message.contains("com_x"), "{message}");
        }
        assert_eq!(
            model.get(com_x, 0, Access::Float64).unwrap(),
            0.04,
            "the last good value stays"
        );
        model.do_step(0.0, 0.3, false).unwrap();
        assert_eq!(
            model.tmf.as_ref().unwrap().center_of_mass(),
            [0.04, 0.1, 0.0]
        );
        let state = model.save_state();
        model.set(com_x, 0, Access::Float64, -0.02, true).unwrap();
        model.restore_state(&state).unwrap();
        assert_eq!(model.get(com_x, 0, Access::Float64).unwrap(), 0.04);
        model.reset();
        assert_eq!(model.get(com_x, 0, Access::Float64).unwrap(), 0.0);
        assert_eq!(model.get(com_y, 0, Access::Float64).unwrap(), 0.1);
    }

    #[test]
    fn no_step_ends_past_the_stop_time_and_the_stop_time_follows_the_start() {
        let mut model = TmfModel::new(&Layout::builtin("line2").unwrap()).unwrap();
        for bad in [0.5, f64::NAN, f64::NEG_INFINITY] {
            let message = model.setup_experiment(1.0, Some(bad)).unwrap_err();
            assert!(
                message.contains("stopTime") && message.contains("startTime = 1"),
                "{message}"
            );
        }
        model.setup_experiment(0.0, Some(0.9)).unwrap();
        model.exit_initialization().unwrap();
        model.do_step(0.0, 0.3, false).unwrap();
        model.do_step(0.3, 0.3, false).unwrap();
        let state = model.save_state();
        // 0.6 + 0.3000000000000001 is one ulp above 0.9: the same instant as the stop time.
        model.do_step(0.6, 0.3000000000000001, false).unwrap();
        model.restore_state(&state).unwrap();
        // A summed clock's drift (here 1e-10 relative, a million steps' worth) is tolerated too.
        model.do_step(0.6, 0.3 + 0.9e-10, false).unwrap();
        model.restore_state(&state).unwrap();
        let past = model.do_step(0.6, 0.303, false).unwrap_err();
        assert!(
            past.contains("ends at t = 0.903 s, past stopTime = 0.9 s"),
            "{past}"
        );
        model.reset();
        model.setup_experiment(0.0, None).unwrap();
        model.restore_state(&state).unwrap();
        assert!(
            model.do_step(0.6, 0.303, false).is_err(),
            "the stop time is part of the state"
        );
        for no_stop in [None, Some(f64::INFINITY)] {
            model.reset();
            model.setup_experiment(0.0, no_stop).unwrap();
            model.exit_initialization().unwrap();
            model.do_step(0.0, 5.0, false).unwrap();
        }
    }

    #[test]
    fn a_state_with_times_no_call_could_set_is_refused() {
        let mut model = TmfModel::new(&Layout::builtin("line2").unwrap()).unwrap();
        model.setup_experiment(1.0, Some(2.0)).unwrap();
        model.exit_initialization().unwrap();
        model.do_step(1.0, 0.3, false).unwrap();
        let good = model.save_state();
        let nan = f64::NAN.to_bits();
        let tampered = [
            TmfModelState {
                start_time: nan,
                ..good.clone()
            },
            TmfModelState {
                last_time: nan,
                ..good.clone()
            },
            TmfModelState {
                last_time: 0.5f64.to_bits(),
                ..good.clone()
            },
            TmfModelState {
                stop_time: Some(nan),
                ..good.clone()
            },
        ];
        for state in tampered {
            let message = model.restore_state(&state).unwrap_err();
            assert!(message.contains("times are inconsistent"), "{message}");
        }
        model.restore_state(&good).unwrap();
        model.do_step(1.3, 0.3, false).unwrap();
    }

    #[test]
    fn invalid_parameters_fail_initialization_with_their_name_and_value() {
        let mut model = TmfModel::new(&Layout::builtin("ref24").unwrap()).unwrap();
        let t_mib = model.table().by_name("t_mib").unwrap().value_reference;
        model.set(t_mib, 0, Access::Float64, -0.5, false).unwrap();
        let message = model.exit_initialization().unwrap_err();
        assert!(
            message.contains("t_mib") && message.contains("-0.5"),
            "{message}"
        );
    }
}
