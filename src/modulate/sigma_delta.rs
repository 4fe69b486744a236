//! PLACEHOLDER — being implemented (see helper task). Do not rely on it.
use super::{Modulator, ModulatorKind, SlotPlan};
use crate::settings::{SettingsError, TmfSettings};

/// Placeholder.
pub struct SigmaDelta;

impl SigmaDelta {
    /// Placeholder constructor.
    pub fn new(_settings: &TmfSettings, _n: usize) -> Result<Self, SettingsError> {
        Ok(SigmaDelta)
    }
}

impl Modulator for SigmaDelta {
    fn kind(&self) -> ModulatorKind {
        ModulatorKind::SigmaDelta
    }
    fn plan(&mut self, _u: &[f64], plan: &mut SlotPlan) {
        plan.clear();
    }
    fn reset(&mut self) {}
    fn save_state(&self, _out: &mut Vec<f64>) {}
    fn load_state(&mut self, _state: &[f64]) -> bool {
        true
    }
}
