//! PLACEHOLDER — being implemented (see helper task). Do not rely on it.
use super::{AllocContext, AllocStatus, Allocation, Allocator, Method};
use crate::settings::SettingsError;
use nalgebra::DVector;

/// Placeholder.
pub struct QpAllocator;

impl QpAllocator {
    /// Placeholder constructor.
    pub fn new(_ctx: &AllocContext) -> Result<Self, SettingsError> {
        Ok(QpAllocator)
    }
}

impl Allocator for QpAllocator {
    fn method(&self) -> Method {
        Method::Qp
    }
    fn solve(&mut self, _t: &DVector<f64>, _available: &[bool], out: &mut Allocation) {
        out.set_zero(AllocStatus::SolverFallback);
    }
}
