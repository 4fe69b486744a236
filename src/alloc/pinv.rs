//! PLACEHOLDER — being implemented (see helper task). Do not rely on it.
use super::{AllocContext, AllocStatus, Allocation, Allocator, Method};
use crate::settings::SettingsError;
use nalgebra::DVector;

/// Placeholder.
pub struct PinvAllocator {
    method: Method,
}

impl PinvAllocator {
    /// Placeholder constructor.
    pub fn new(method: Method, _ctx: &AllocContext) -> Result<Self, SettingsError> {
        Ok(PinvAllocator { method })
    }
}

impl Allocator for PinvAllocator {
    fn method(&self) -> Method {
        self.method
    }
    fn solve(&mut self, _t: &DVector<f64>, _available: &[bool], out: &mut Allocation) {
        out.set_zero(AllocStatus::SolverFallback);
    }
}
