//! The TMF as an FMI co-simulation [`Model`]: parameters and inputs are stored as the variable
//! table describes them; fmi2ExitInitializationMode builds the [`Tmf`] pipeline; fmi2DoStep
//! advances it to `currentCommunicationPoint + h - t_start` (never a summed time), so the control
//! ticks at `t_start + k / f_ctrl` and the PWM slots come from its integer counters.
//!
//! Inputs are zero-order held: a value set before a step is the one in effect at every control
//! tick the step starts from or crosses. A NaN or infinite command at a tick switches all
//! thrusters off for that interval (status 3) and turns the step's status into fmi2Warning.

use super::instance::{AccessError, Model, StepOutcome};
use super::model_description::{self, ModelDescription};
use super::variables::{Binding, Setting, VarType, Variable, VariableTable};
use crate::config::Layout;
use crate::geometry::{Geometry, Wrench};
use crate::settings::TmfSettings;
use crate::tmf::{Tmf, TmfState};
use serde::{Deserialize, Serialize};
use std::path::Path;
use thiserror::Error;

/// Name of the layout file inside the FMU's `resources/` directory.
pub const LAYOUT_RESOURCE: &str = "layout.json";

/// Relative tolerance on communication points: importers that compute them as `t += h` drift by
/// up to an ulp per step (2e-5 slots after one hour of 3 ms steps, measured in
/// `tests/python/test_fmu_timing.py`). Within it, a point continues the last one and a point
/// next to a slot boundary is that boundary.
const TIME_TOLERANCE: f64 = 1e-9;

/// Why a model could not be created.
#[derive(Debug, Error)]
pub enum ModelError {
    #[error("cannot read the layout resource '{path}': {message}")]
    MissingResource { path: String, message: String },
    #[error("the layout resource '{path}' is invalid: {message}")]
    BadLayout { path: String, message: String },
    #[error("fmuGUID {given} does not match this FMU's GUID {expected} (layout or interface changed: rebuild the FMU)")]
    GuidMismatch { given: String, expected: String },
}

/// The TMF behind the FMI layer.
pub struct TmfModel {
    description: ModelDescription,
    table: VariableTable,
    geometry: Geometry,
    settings: TmfSettings,
    command: Wrench,
    available: Vec<bool>,
    tmf: Option<Tmf>,
    start_time: f64,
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
    start_time: u64,
    last_time: u64,
    tmf: Option<TmfState>,
}

impl TmfModel {
    /// A model for `layout`, with default parameters.
    pub fn new(layout: &Layout) -> Result<TmfModel, crate::config::ConfigError> {
        let geometry = Geometry::from_layout(layout)?;
        let table = VariableTable::new(&geometry.thruster_names);
        let description = model_description::generate(layout, &table);
        let n = geometry.n_thrusters();
        Ok(TmfModel {
            description,
            table,
            geometry,
            settings: TmfSettings::default(),
            command: Wrench::zeros(),
            available: vec![true; n],
            tmf: None,
            start_time: 0.0,
            last_time: 0.0,
        })
    }

    /// The model of an unzipped FMU: reads `layout.json` from its resources directory and checks
    /// that the importer's GUID is this FMU's.
    pub fn from_resources(resources: &Path, guid: &str) -> Result<TmfModel, ModelError> {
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
        let model = TmfModel::new(&layout).map_err(|e| bad(e.to_string()))?;
        if model.description.guid != guid {
            return Err(ModelError::GuidMismatch {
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

    /// The variable `vr`, checked to be accessible with the fmi2Get/Set`family` functions.
    fn typed(
        &self,
        vr: u32,
        family: &'static str,
        access: &'static str,
    ) -> Result<&Variable, AccessError> {
        let v = self.variable(vr)?;
        if v.var_type.access_family() == family {
            Ok(v)
        } else {
            Err(AccessError::WrongType {
                name: v.name.clone(),
                vr,
                actual: v.var_type.element(),
                requested: family,
                access,
            })
        }
    }

    fn settable(
        &self,
        vr: u32,
        family: &'static str,
        initialized: bool,
    ) -> Result<Binding, AccessError> {
        let v = self.typed(vr, family, "Set")?;
        let refuse = |reason| AccessError::NotSettable {
            name: v.name.clone(),
            vr,
            reason,
        };
        match v.binding {
            Binding::Setting(_) if initialized => Err(refuse(
                "it is a fixed parameter and initialization has ended (set it before fmi2ExitInitializationMode)",
            )),
            Binding::Setting(_) | Binding::Command(_) | Binding::Available(_) => Ok(v.binding),
            _ => Err(refuse("it is an output")),
        }
    }

    /// The error for an enumeration value outside the items of the variable `vr`.
    fn not_an_item(&self, vr: u32, value: i32) -> AccessError {
        let (name, items) = match self.table.get(vr) {
            Some(Variable {
                name,
                var_type: VarType::Enumeration(enumeration),
                ..
            }) => (
                name.clone(),
                format!(
                    "{} (1..={})",
                    enumeration.type_name(),
                    enumeration.item_count()
                ),
            ),
            Some(Variable { name, .. }) => {
                return AccessError::InvalidValue {
                    name: name.clone(),
                    vr,
                    value: value.to_string(),
                    reason: "must be >= 0 (0 = unlimited)".into(),
                }
            }
            None => (String::new(), "?".into()),
        };
        AccessError::InvalidValue {
            name,
            vr,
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
            Binding::On(i) => f64::from(u8::from(o.on[i])),
            Binding::Thrust(i) => o.thrust[i],
            Binding::Assigned(i) => o.assigned[i],
            Binding::Impulse(i) => o.impulse[i],
            Binding::Applied(axis) => o.applied[axis],
            Binding::Planned(axis) => o.planned[axis],
            Binding::Fuel => o.fuel,
            Binding::NOn => f64::from(o.n_on),
            Binding::ValveOpenings => o.valve_openings as f64,
            Binding::Status => f64::from(o.status as i32),
            Binding::SolveTime => o.solve_time_us,
            Binding::Setting(_) | Binding::Command(_) | Binding::Available(_) => 0.0,
        }
    }

    fn value(&self, binding: Binding) -> f64 {
        match binding {
            Binding::Setting(setting) => setting.value(&self.settings),
            Binding::Command(axis) => self.command[axis],
            Binding::Available(i) => f64::from(u8::from(self.available[i])),
            other => self.output_value(other),
        }
    }

    fn apply_inputs(&mut self) {
        if let Some(tmf) = &mut self.tmf {
            tmf.set_command(&self.command);
            for (i, &available) in self.available.iter().enumerate() {
                tmf.set_available(i, available);
            }
        }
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
        let tolerance = TIME_TOLERANCE * current_time.abs().max(1.0);
        if (current_time - self.last_time).abs() > tolerance {
            return Err(format!(
                "currentCommunicationPoint = {current_time} s does not continue the last communication point {} s",
                self.last_time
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

    fn setup_experiment(&mut self, start_time: f64) -> Result<(), String> {
        if !start_time.is_finite() {
            return Err(format!("startTime = {start_time} is not finite"));
        }
        self.start_time = start_time;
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
        self.tmf = Some(tmf);
        self.apply_inputs();
        self.last_time = self.start_time;
        Ok(())
    }

    fn do_step(&mut self, current_time: f64, step_size: f64) -> Result<StepOutcome, String> {
        self.check_continuity(current_time, step_size)?;
        let Some(tmf) = &mut self.tmf else {
            return Err("the TMF is not initialized".into());
        };
        let end = current_time + step_size;
        // The pipeline snaps drifted communication points onto the slot grid itself.
        let target = end - self.start_time;
        let report = tmf.advance_to(target).map_err(|e| e.to_string())?;
        self.last_time = end;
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
        })
    }

    fn last_successful_time(&self) -> f64 {
        self.last_time
    }

    fn reset(&mut self) {
        self.settings = TmfSettings::default();
        self.command = Wrench::zeros();
        self.available.fill(true);
        self.tmf = None;
        self.start_time = 0.0;
        self.last_time = 0.0;
    }

    fn get_real(&self, vr: u32) -> Result<f64, AccessError> {
        let v = self.typed(vr, "Real", "Get")?;
        Ok(self.value(v.binding))
    }

    fn get_integer(&self, vr: u32) -> Result<i32, AccessError> {
        let v = self.typed(vr, "Integer", "Get")?;
        // valve_openings saturates rather than wrapping (2^31 openings are years of firing).
        Ok(self.value(v.binding).min(f64::from(i32::MAX)) as i32)
    }

    fn get_boolean(&self, vr: u32) -> Result<bool, AccessError> {
        let v = self.typed(vr, "Boolean", "Get")?;
        Ok(self.value(v.binding) != 0.0)
    }

    fn set_real(&mut self, vr: u32, value: f64, initialized: bool) -> Result<(), AccessError> {
        match self.settable(vr, "Real", initialized)? {
            Binding::Setting(setting) => setting.set_real(&mut self.settings, value),
            Binding::Command(axis) => {
                self.command[axis] = value;
                if let Some(tmf) = &mut self.tmf {
                    tmf.set_command(&self.command);
                }
            }
            // `settable` returns only settable bindings of the Real family.
            _ => {}
        }
        Ok(())
    }

    fn set_integer(&mut self, vr: u32, value: i32, initialized: bool) -> Result<(), AccessError> {
        // The only settable Integer variables are the enumeration parameters.
        if let Binding::Setting(setting) = self.settable(vr, "Integer", initialized)? {
            if !setting.set_enumeration(&mut self.settings, value) {
                return Err(self.not_an_item(vr, value));
            }
        }
        Ok(())
    }

    fn set_boolean(&mut self, vr: u32, value: bool, initialized: bool) -> Result<(), AccessError> {
        if let Binding::Available(i) = self.settable(vr, "Boolean", initialized)? {
            self.available[i] = value;
            if let Some(tmf) = &mut self.tmf {
                tmf.set_available(i, value);
            }
        }
        Ok(())
    }

    fn string_access_error(&self, vr: u32) -> AccessError {
        match self.variable(vr) {
            Ok(v) => AccessError::WrongType {
                name: v.name.clone(),
                vr,
                actual: v.var_type.element(),
                requested: "String",
                access: "Get/Set",
            },
            Err(e) => e,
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
            start_time: self.start_time.to_bits(),
            last_time: self.last_time.to_bits(),
            tmf: self.tmf.as_ref().map(Tmf::save_state),
        }
    }

    fn restore_state(&mut self, state: &TmfModelState) -> Result<(), String> {
        let settings = self.settings_of(state)?;
        if state.command.len() != 6 || state.available.len() != self.available.len() {
            return Err(format!(
                "the state has {} wrench components and {} thrusters, this FMU has 6 and {}",
                state.command.len(),
                state.available.len(),
                self.available.len()
            ));
        }
        match &state.tmf {
            Some(saved) => self.restore_tmf(&settings, saved)?,
            None => self.tmf = None,
        }
        self.settings = settings;
        for (value, bits) in self.command.iter_mut().zip(&state.command) {
            *value = f64::from_bits(*bits);
        }
        self.available.copy_from_slice(&state.available);
        self.start_time = f64::from_bits(state.start_time);
        self.last_time = f64::from_bits(state.last_time);
        Ok(())
    }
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
            match setting {
                Setting::Allocator | Setting::Modulator => {
                    if !setting.set_enumeration(&mut settings, value as i32) {
                        return Err(format!(
                            "{} = {value} in the state is invalid",
                            setting.name()
                        ));
                    }
                }
                _ => setting.set_real(&mut settings, value),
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
        assert!(model.set_real(u_max, 5.0, false).is_ok());
        let late = model.set_real(u_max, 5.0, true).unwrap_err().to_string();
        assert!(
            late.contains("u_max") && late.contains("fixed parameter"),
            "{late}"
        );
        let output = model.set_boolean(on, true, true).unwrap_err().to_string();
        assert!(
            output.contains("thruster[1].on") && output.contains("output"),
            "{output}"
        );
        let wrong = model.get_integer(fx).unwrap_err().to_string();
        assert!(wrong.contains("'Fx'") && wrong.contains("Real"), "{wrong}");
        let item = model
            .set_integer(allocator, 12, false)
            .unwrap_err()
            .to_string();
        assert!(item.contains("allocator") && item.contains("12"), "{item}");
        assert!(matches!(
            model.get_real(100_000),
            Err(AccessError::UnknownValueReference(100_000))
        ));
    }

    #[test]
    fn invalid_parameters_fail_initialization_with_their_name_and_value() {
        let mut model = TmfModel::new(&Layout::builtin("ref24").unwrap()).unwrap();
        let t_mib = model.table().by_name("t_mib").unwrap().value_reference;
        model.set_real(t_mib, -0.5, false).unwrap();
        let message = model.exit_initialization().unwrap_err();
        assert!(
            message.contains("t_mib") && message.contains("-0.5"),
            "{message}"
        );
    }
}
