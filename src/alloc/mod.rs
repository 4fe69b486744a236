//! Thruster allocation: turning the commanded wrench components into continuous thrusts
//! `0 <= u_i <= u_max` (thesis section 2.3), followed by the dead-zone handling each method
//! defines. Allocators solve `b u = T` with the allocation matrix of [`Geometry::b`]: the
//! controlled body-frame axes, torques about the centre of mass (see [`crate::geometry`]).
//!
//! One trait, [`Allocator`], and one file per method family:
//! - `pinv`: `pinv` (eq. 2.5, clipped), `pinv_shift` (PI1, eq. 2.10), `pinv_double` (PI2,
//!   eq. 2.11), `ipi` (redistributed pseudoinverse, Algorithm 1);
//! - `lp`: `lp` (LP1, eq. 2.12), `lp_round` (LP2, eq. 2.13), `lp_counter` (LP3, eqs. 2.34-2.37);
//! - `milp`: `milp` (MILP1, eqs. 2.14-2.32), `milp_band` (MILP2, eq. 2.33), `milp_tol` (MILP3,
//!   eq. 2.19 with tolerances);
//! - `qp`: `qp` (eqs. 2.41-2.42), also the sign-preserving fallback of LP and MILP methods
//!   outside the controllability envelope;
//! - `thr_force_mapping`: Basilisk's thrForceMapping module (memo 000, eqs. 1-25), torques only.
//!
//! Every method reports an [`AllocStatus`] instead of failing, and takes a mask of available
//! thrusters (unavailable ones get zero thrust).

pub mod lp;
pub mod milp;
pub mod pinv;
pub mod qp;
pub mod thr_force_mapping;

pub use crate::kinds::Method;

use crate::geometry::Geometry;
use crate::settings::{
    non_negative, positive, AllocSettings, SettingsError, TmfSettings, FORCE_RANGE,
};
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// Outcome of one allocation. The numeric values are the FMU's `status` output.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum AllocStatus {
    /// The method's solution was used as it is.
    #[default]
    Ok = 0,
    /// Dead-zone handling changed the assignment (cut, rounding or counter-thrust).
    DeadZoneCorrected = 1,
    /// The wrench is outside the controllability envelope; the sign-preserving QP was used.
    OutsideEnvelope = 2,
    /// The wrench was NaN or infinite: all thrusters off.
    InvalidInput = 3,
    /// The solver failed numerically; a fallback produced the assignment.
    SolverFallback = 4,
    /// The MILP search reached `milp_node_limit` before proving optimality: the best assignment
    /// found so far (semi-continuous, realising the wrench), or the sign-preserving QP when none
    /// was found yet.
    Suboptimal = 5,
}

impl AllocStatus {
    /// Short name as printed in CSV files.
    pub fn name(self) -> &'static str {
        match self {
            AllocStatus::Ok => "ok",
            AllocStatus::DeadZoneCorrected => "dead_zone_corrected",
            AllocStatus::OutsideEnvelope => "outside_envelope",
            AllocStatus::InvalidInput => "invalid_input",
            AllocStatus::SolverFallback => "solver_fallback",
            AllocStatus::Suboptimal => "suboptimal",
        }
    }
}

/// Everything an allocator needs to know, fixed at construction.
#[derive(Debug, Clone, PartialEq)]
pub struct AllocContext {
    /// The allocation matrix over the controlled axes (m x n): body-frame components as the
    /// controller commands them, torques about the centre of mass ([`Geometry::b`]).
    pub b: DMatrix<f64>,
    /// All six rows in the same frame ([`Geometry::b_body`]), for methods that need the full
    /// thruster geometry.
    pub b_body: DMatrix<f64>,
    /// Controlled axes (indices into Fx..Tz) of the rows of `b`.
    pub axes: Vec<usize>,
    /// Thruster positions in the body frame \[m\] ([`Geometry::positions_body`]), if known.
    pub positions_body: Option<Vec<[f64; 3]>>,
    /// The torque reference point of `b` and `b_body`, body frame \[m\].
    pub center_of_mass: [f64; 3],
    /// Layout name (for error messages).
    pub layout: String,
    /// Thruster names in column order (for error messages); when empty, a thruster is named by
    /// its 1-based column (`#3`).
    pub thruster_names: Vec<String>,
    /// Nominal thrust \[N\].
    pub u_max: f64,
    /// Dead-zone limit u_dead (eq. 2.50) \[N\].
    pub u_dead: f64,
    /// PWM resolution u_disc (eq. 2.53) \[N\].
    pub u_disc: f64,
    pub settings: AllocSettings,
}

impl AllocContext {
    /// Context for a geometry and TMF settings.
    pub fn new(geometry: &Geometry, settings: &TmfSettings) -> AllocContext {
        AllocContext {
            b: geometry.b.clone(),
            b_body: geometry.b_body.clone(),
            axes: geometry.axes.clone(),
            positions_body: geometry.positions_body().map(<[_]>::to_vec),
            center_of_mass: geometry.center_of_mass(),
            layout: geometry.name.clone(),
            thruster_names: geometry.thruster_names.clone(),
            u_max: settings.u_max,
            u_dead: settings.u_dead(),
            u_disc: settings.u_disc(),
            settings: settings.alloc.clone(),
        }
    }

    /// The same problem in `unit` newtons of thrust (`u = unit v`, `T = unit T'`): thrusts,
    /// thrust limits and wrench tolerances divided by `unit`, and the weights rescaled so that
    /// every objective keeps its minimisers: MILP's `k1 u + k2 y` divided by `unit` (`k2 / unit`,
    /// the dead-zone weight follows from the scaled values), the QP's objective of eq. 2.41
    /// divided by `unit^2` (`qp_k / unit`); LP1's costs are uniform and stay.
    fn in_thrust_unit(&self, unit: f64) -> AllocContext {
        let mut scaled = self.clone();
        scaled.u_max /= unit;
        scaled.u_dead /= unit;
        scaled.u_disc /= unit;
        scaled.settings.k2 /= unit;
        scaled.settings.qp_k /= unit;
        scaled.settings.milp_tol_force /= unit;
        scaled.settings.milp_tol_torque /= unit;
        scaled
    }

    /// Number of thrusters n.
    pub fn n(&self) -> usize {
        self.b.ncols()
    }

    /// Number of controlled axes m.
    pub fn m(&self) -> usize {
        self.b.nrows()
    }

    /// Checks what every allocator relies on, so that [`build`] refuses a context written by
    /// hand (its fields are public) instead of an allocator panicking or returning NaN later:
    /// an allocation matrix of 1 to 6 finite rows over at least one thruster, `axes` naming one
    /// distinct wrench axis per row, a finite 6 x n `b_body`, finite positions (one per thruster,
    /// if given) and centre of mass, `u_max` in the range of
    /// [`TmfSettings::validate`], finite `u_dead >= 0` and `u_disc > 0`, and allocation settings
    /// in their documented ranges. A context from [`AllocContext::new`] with validated settings
    /// always passes. The error names the offending field.
    pub fn validate(&self) -> Result<(), SettingsError> {
        let (m, n) = (self.m(), self.n());
        let shape_error = |name: &'static str, value: f64, reason: String| {
            Err(SettingsError::Invalid {
                name,
                value,
                reason,
            })
        };
        if n == 0 {
            return shape_error("b", 0.0, "has no thruster column".into());
        }
        if m == 0 || m > 6 {
            return shape_error(
                "b",
                m as f64,
                "must have 1 to 6 rows (controlled axes)".into(),
            );
        }
        if self.axes.len() != m {
            return shape_error(
                "axes",
                self.axes.len() as f64,
                format!("must name one axis per row of b ({m})"),
            );
        }
        for (k, &axis) in self.axes.iter().enumerate() {
            if axis >= 6 || self.axes[..k].contains(&axis) {
                return shape_error("axes", axis as f64, "must be distinct indices 0..6".into());
            }
        }
        if self.b_body.shape() != (6, n) {
            return shape_error(
                "b_body",
                self.b_body.nrows() as f64,
                format!("must be 6 x {n} like b's columns"),
            );
        }
        if let Some(&bad) = self
            .b
            .iter()
            .chain(self.b_body.iter())
            .find(|v| !v.is_finite())
        {
            return shape_error("b", bad, "entries must be finite".into());
        }
        if let Some(positions) = &self.positions_body {
            if positions.len() != n {
                return shape_error(
                    "positions_body",
                    positions.len() as f64,
                    format!("must hold one position per thruster ({n})"),
                );
            }
        }
        if let Some(&bad) = self
            .positions_body
            .iter()
            .flatten()
            .flatten()
            .chain(&self.center_of_mass)
            .find(|v| !v.is_finite())
        {
            return shape_error(
                "positions_body",
                bad,
                "positions and center_of_mass must be finite".into(),
            );
        }
        FORCE_RANGE.check("u_max", self.u_max)?;
        non_negative("u_dead", self.u_dead)?;
        positive("u_disc", self.u_disc)?;
        self.settings.validate()
    }

    /// c_num of eq. 2.23: a small fraction of u_disc, below u_dead.
    pub fn c_num(&self) -> f64 {
        let c = self.settings.c_num_fraction * self.u_disc;
        if self.u_dead > 0.0 {
            c.min(0.5 * self.u_dead)
        } else {
            c
        }
    }
}

/// Result of one allocation, written in place (buffers sized once, reused every tick).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Allocation {
    /// Final assignment after dead-zone handling: what the modulator receives \[N\].
    pub u: Vec<f64>,
    /// The method's own assignment before the final cut below `u_dead` \[N\]: the continuous
    /// solution clipped to `[0, u_max]`, including the method's own dead-zone logic where it has
    /// one (LP2 rounding, eq. 2.13; LP3 counter-thrust, eq. 2.36). Table 2.10 counts its non-zeros.
    pub u_raw: Vec<f64>,
    /// The signed output of `thr_force_mapping`: Basilisk's thrForce (memo eqs. 10, 20), negative
    /// values reduce an off-pulsing thruster below u_max; `u_raw` is then what tmf commands.
    /// Zero for every other method, whose own output is `u_raw`.
    #[serde(default)]
    pub signed_raw: Vec<f64>,
    pub status: AllocStatus,
    /// Thrust removed or added by dead-zone handling, sum over thrusters (Table 2.6) \[N\].
    pub corrected: f64,
}

impl Allocation {
    /// Buffers for n thrusters.
    pub fn new(n: usize) -> Allocation {
        Allocation {
            u: vec![0.0; n],
            u_raw: vec![0.0; n],
            signed_raw: vec![0.0; n],
            status: AllocStatus::Ok,
            corrected: 0.0,
        }
    }

    /// All thrusters off with the given status.
    pub fn set_zero(&mut self, status: AllocStatus) {
        self.u.fill(0.0);
        self.u_raw.fill(0.0);
        self.signed_raw.fill(0.0);
        self.status = status;
        self.corrected = 0.0;
    }
}

/// An allocation method. Implementations keep their workspaces so that `solve` allocates no
/// memory after construction (for a fixed availability mask).
pub trait Allocator: Send {
    /// Which method this is.
    fn method(&self) -> Method;

    /// Allocates the finite commanded wrench `t` (length m, the controlled axes) among the
    /// thrusters with `available[i] == true`, writing `out` (buffers of length n). Must not
    /// panic; unavailable thrusters get exactly zero.
    fn solve(&mut self, t: &DVector<f64>, available: &[bool], out: &mut Allocation);

    /// The centre of mass moved: takes the new allocation matrix `geometry.b` (same layout, same
    /// shape; see [`Geometry::set_center_of_mass`]) for every later solve. Allocates no memory.
    fn update_geometry(&mut self, geometry: &Geometry);

    /// Validates the input, then calls [`Allocator::solve`]. A NaN or infinite wrench gives all
    /// thrusters off and [`AllocStatus::InvalidInput`].
    fn allocate(&mut self, t: &DVector<f64>, available: &[bool], out: &mut Allocation) {
        if t.iter().any(|v| !v.is_finite()) {
            out.set_zero(AllocStatus::InvalidInput);
            return;
        }
        self.solve(t, available, out);
    }

    /// Forgets what the allocator carries from one solve to the next (the warm-start basis of
    /// the LP methods, the previous tick's assignment of the MILP methods), so that the next
    /// solve behaves like the first one after construction.
    fn reset(&mut self) {}

    /// Appends the carried state as numbers (for saved simulation states). Together with the
    /// inputs it determines the next result, also in optimum ties.
    fn save_state(&self, _out: &mut Vec<f64>) {}

    /// Restores a state written by [`Allocator::save_state`]; false (and a reset) when `state`
    /// does not fit this allocator. An empty state is a reset.
    fn load_state(&mut self, state: &[f64]) -> bool {
        state.is_empty()
    }
}

/// Builds the allocator for `method`. Fails when the context is invalid
/// ([`AllocContext::validate`]) or the layout does not support the method (e.g. no antagonistic
/// pairs for `lp_counter`).
///
/// The LP and MILP methods solve in a power-of-two unit of thrust (the QP's thrust unit) when
/// `u_max` is below 1/1024 N: their simplex tolerances have absolute parts of about 1e-9 units,
/// which at `u_max = 1e-9` N are the whole thrust (every command came out as all thrusters off
/// with status `ok`).
pub fn build(method: Method, ctx: &AllocContext) -> Result<Box<dyn Allocator>, SettingsError> {
    let allocator = build_in_newtons(method, ctx)?;
    let unit = qp::thrust_unit(ctx.u_max);
    // Large thrusters are fine in newtons: the simplex tolerances grow with the target.
    if !method.is_optimization() || unit >= 1.0 {
        return Ok(allocator);
    }
    // The allocator in newtons checked the context (its errors name the user's values); the
    // rescaled weights of the copy may pass the documented ranges (k2 = 1 at u_max = 1e-9 N is
    // 1.07e9 per unit), so it is not checked again.
    drop(allocator);
    let scaled = ctx.in_thrust_unit(unit);
    let inner: Box<dyn Allocator> = match method {
        Method::Milp | Method::MilpBand | Method::MilpTol => {
            Box::new(milp::MilpAllocator::for_valid_context(method, &scaled)?)
        }
        _ => Box::new(lp::LpAllocator::for_valid_context(method, &scaled)?),
    };
    Ok(Box::new(UnitScaled {
        inner,
        unit,
        scaled_target: DVector::zeros(ctx.m()),
    }))
}

/// Largest command component, in units of thrust, [`UnitScaled`] passes on.
const MAX_SCALED_TARGET: f64 = 1e300;

/// An allocator working in `unit` newtons of thrust (a power of two, so the rescaling of
/// wrenches and thrusts is exact): the command is divided by `unit` before the solve, the
/// thrusts are multiplied by it after.
struct UnitScaled {
    inner: Box<dyn Allocator>,
    unit: f64,
    /// `t / unit`, preallocated.
    scaled_target: DVector<f64>,
}

impl Allocator for UnitScaled {
    fn method(&self) -> Method {
        self.inner.method()
    }

    fn solve(&mut self, t: &DVector<f64>, available: &[bool], out: &mut Allocation) {
        if t.len() != self.scaled_target.len() {
            out.set_zero(AllocStatus::InvalidInput);
            return;
        }
        // A command that would overflow in the small unit is far outside the envelope (beyond
        // 1e300 units): it is halved along its direction, exactly, until it fits; the
        // sign-preserving fallback scales such targets down anyway.
        let mut factor = 1.0 / self.unit;
        while t.amax() * factor > MAX_SCALED_TARGET {
            factor *= 0.5;
        }
        for (scaled, &ti) in self.scaled_target.iter_mut().zip(t.iter()) {
            *scaled = ti * factor;
        }
        self.inner.solve(&self.scaled_target, available, out);
        for value in out.u.iter_mut().chain(out.u_raw.iter_mut()) {
            *value *= self.unit;
        }
        out.corrected *= self.unit;
    }

    fn update_geometry(&mut self, geometry: &Geometry) {
        self.inner.update_geometry(geometry);
    }

    fn reset(&mut self) {
        self.inner.reset();
    }

    fn save_state(&self, out: &mut Vec<f64>) {
        self.inner.save_state(out);
    }

    fn load_state(&mut self, state: &[f64]) -> bool {
        self.inner.load_state(state)
    }
}

/// [`build`] without the change of thrust unit.
fn build_in_newtons(
    method: Method,
    ctx: &AllocContext,
) -> Result<Box<dyn Allocator>, SettingsError> {
    Ok(match method {
        Method::Pinv | Method::PinvShift | Method::PinvDouble | Method::Ipi => {
            Box::new(pinv::PinvAllocator::new(method, ctx)?)
        }
        Method::Lp | Method::LpRound | Method::LpCounter => {
            Box::new(lp::LpAllocator::new(method, ctx)?)
        }
        Method::Milp | Method::MilpBand | Method::MilpTol => {
            Box::new(milp::MilpAllocator::new(method, ctx)?)
        }
        Method::Qp => Box::new(qp::QpAllocator::new(ctx)?),
        Method::ThrForceMapping => Box::new(thr_force_mapping::ThrForceMappingAllocator::new(ctx)?),
    })
}

/// Plain dead-zone cut used by methods without their own notion of it: clips to `[0, u_max]`
/// and sets assignments below `u_dead` to zero. Returns the corrected thrust (cut part only).
pub fn clip_and_cut(u_raw: &[f64], u: &mut [f64], u_max: f64, u_dead: f64) -> f64 {
    let mut corrected = 0.0;
    for (out, &raw) in u.iter_mut().zip(u_raw) {
        let clipped = raw.clamp(0.0, u_max);
        if clipped > 0.0 && clipped < u_dead {
            corrected += clipped;
            *out = 0.0;
        } else {
            *out = clipped;
        }
    }
    corrected
}

/// True when the allocation buffers have length n.
pub(crate) fn has_buffers_for(out: &Allocation, n: usize) -> bool {
    out.u.len() == n && out.u_raw.len() == n
}

/// The error for a layout without antagonistic pairs, naming the first thruster without one (by
/// its name, or by its 1-based column when the context has no names).
pub(crate) fn no_antagonist(method: &'static str, ctx: &AllocContext, i: usize) -> SettingsError {
    SettingsError::NoAntagonist {
        method,
        layout: ctx.layout.clone(),
        thruster: ctx
            .thruster_names
            .get(i)
            .cloned()
            .unwrap_or_else(|| format!("#{}", i + 1)),
    }
}
