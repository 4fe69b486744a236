//! Quadratic-programming allocation (thesis section 2.3.5) and the sign-preserving QP building block.
//!
//! [`SignPreservingQp`] solves eq. 2.41 in the inequality form of eq. 2.42:
//!
//! ```text
//! min  1/2 (B u - T)^T W (B u - T) + k 1^T u
//! s.t. 0 <= u_i <= u_max  (0 for unavailable thrusters),
//!      0 <= (B u)_i <= T_i  (T_i >= 0),   T_i <= (B u)_i <= 0  (T_i < 0)        (eq. 2.42)
//! ```
//!
//! so the delivered wrench never overshoots or flips the sign of a commanded component. `B` is
//! the allocation matrix of [`Geometry::b`]: the rows are the controlled body-frame components as
//! the controller commands them (torques about the centre of mass), so the guarantee holds in the
//! command frame, whatever the rotation and offset of the layout's geometry frame.
//!
//! It is the `qp` method ([`QpAllocator`], QP1 with `k = 0.01`, QP2 with `k = 0.001`) and the
//! fallback of the LP and MILP methods outside the controllability envelope. The kernel is the
//! dense active-set solver [`ActiveSetQp`] (exact optimum, rows of eq. 2.42 held to rounding,
//! warm-started, allocation-free); Clarabel is used only when the kernel reports a failure.
//!
//! Dead zone: cutting assignments below `u_dead` after the QP would change the wrench and could
//! flip or overshoot a component. [`SignPreservingQp::solve_clear_of_dead_zone`] instead fixes
//! every thruster with `0 < u_i < u_dead` off and re-solves, until no assignment is in the dead
//! zone (u = 0 is always feasible, so this ends after at most n solves): the final assignment
//! still satisfies eq. 2.42 and is the QP optimum over the thrusters left on.

use super::{has_buffers_for, AllocContext, AllocStatus, Allocation, Allocator, Method};
use crate::alloc::pinv::PinvAllocator;
use crate::geometry::Geometry;
use crate::settings::SettingsError;
use crate::solver::clarabel_qp::ClarabelQp;
use crate::solver::qp::{ActiveSetQp, QpData, QpStatus};
use nalgebra::{DMatrix, DVector};

/// A target more than this many times the largest reachable row magnitude is scaled down to it
/// (see [`SignPreservingQp::solve_on`]).
const TARGET_SCALE_LIMIT: f64 = 1e6;

/// Thrusts from `1 / THRUST_UNIT_BAND` to `THRUST_UNIT_BAND` newtons are solved in newtons.
const THRUST_UNIT_BAND: f64 = 1024.0;

/// The unit of thrust the kernel solves in: 1 N for `u_max` within [`THRUST_UNIT_BAND`] of 1 N,
/// else the power of two nearest to `u_max`. The kernel's tolerances have absolute parts of the
/// order of one unit, which for a 1e-6 N thruster are coarser than its whole thrust (a command
/// of 100 N came out with flipped signs) and for a 1e6 N thruster made it fail; a power of two
/// rescales thrusts, wrenches and the fuel weight exactly (no rounding), so the solution is the
/// same, and ordinary thrusts keep their results bit for bit.
pub(crate) fn thrust_unit(u_max: f64) -> f64 {
    if (1.0 / THRUST_UNIT_BAND..=THRUST_UNIT_BAND).contains(&u_max) {
        1.0
    } else {
        2f64.powi(u_max.log2().round() as i32)
    }
}

/// Sign-preserving QP of eqs. 2.41-2.42 for a fixed layout, fuel weight and wrench weights.
pub struct SignPreservingQp {
    /// `B` over the controlled axes (m x n), for the Clarabel fallback.
    b: DMatrix<f64>,
    /// Diagonal of W over the controlled axes.
    weights: Vec<f64>,
    /// `k 1` in kernel units (`k / unit`).
    cost: Vec<f64>,
    k: f64,
    u_max: f64,
    /// The thrust unit the kernel works in, a power of two ([`thrust_unit`]).
    unit: f64,
    kernel: ActiveSetQp,
    fallback: ClarabelQp,
    /// Bounds of eq. 2.42 (length m) and of u (length n) of the current solve.
    row_lo: Vec<f64>,
    row_hi: Vec<f64>,
    upper: Vec<f64>,
    /// The target of the current solve, scaled down when far beyond reach (see `solve_on`).
    target: Vec<f64>,
    /// Thrusters allowed on in the current solve (availability minus dead-zone cuts).
    on: Vec<bool>,
    /// Solves the kernel could not do (Clarabel was used).
    fallback_solves: usize,
}

impl SignPreservingQp {
    /// QP of eqs. 2.41-2.42 with fuel weight `k` and wrench weights W = diag(weights over ctx.axes).
    pub fn new(ctx: &AllocContext, k: f64) -> SignPreservingQp {
        let (m, n) = (ctx.m(), ctx.n());
        let weights: Vec<f64> = ctx
            .axes
            .iter()
            .map(|&axis| ctx.settings.qp_weights[axis])
            .collect();
        let unit = thrust_unit(ctx.u_max);
        let cost = vec![k / unit; n];
        SignPreservingQp {
            kernel: ActiveSetQp::new(&ctx.b, &weights, &cost),
            b: ctx.b.clone(),
            weights,
            cost,
            k,
            u_max: ctx.u_max,
            unit,
            fallback: ClarabelQp::new(),
            row_lo: vec![0.0; m],
            row_hi: vec![0.0; m],
            upper: vec![0.0; n],
            target: vec![0.0; m],
            on: vec![false; n],
            fallback_solves: 0,
        }
    }

    /// Solves for wrench t (controlled axes, command frame); unavailable thrusters fixed at 0.
    /// Writes u (length n, within [0, u_max]); returns false if the solver failed. Warm-started
    /// from the previous solve's active set.
    pub fn solve(&mut self, t: &DVector<f64>, available: &[bool], u: &mut [f64]) -> bool {
        if available.len() != self.on.len() {
            return false;
        }
        self.on.copy_from_slice(available);
        self.solve_on(t, u)
    }

    /// The QP, then dead-zone handling that keeps eq. 2.42: while some `0 < u_i < u_dead`, those
    /// thrusters are fixed off and the QP re-solved. `first` gets the first QP solution, `u` the
    /// final assignment; returns the thrust the dead-zone handling changed, `sum |first - u|`
    /// (Table 2.6's corrected thrust), or None if the solver failed. The first solve starts cold, so the result depends on the
    /// inputs only.
    pub fn solve_clear_of_dead_zone(
        &mut self,
        t: &DVector<f64>,
        available: &[bool],
        u_dead: f64,
        first: &mut [f64],
        u: &mut [f64],
    ) -> Option<f64> {
        self.kernel.reset();
        if !self.solve(t, available, first) || u.len() != first.len() {
            return None;
        }
        u.copy_from_slice(first);
        loop {
            let mut cut = false;
            for (ui, on) in u.iter().zip(self.on.iter_mut()) {
                if *ui > 0.0 && *ui < u_dead {
                    *on = false;
                    cut = true;
                }
            }
            if !cut {
                return Some(first.iter().zip(u.iter()).map(|(a, b)| (a - b).abs()).sum());
            }
            if !self.solve_on(t, u) {
                return None;
            }
        }
    }

    /// Solves with the thrusters of `self.on`, writing `u` in newtons.
    ///
    /// The kernel solves in units of [`thrust_unit`], and on the reachable scale of each row,
    /// which keeps its tolerances (relative to the row bounds, with absolute parts of about one
    /// unit) meaningful for any finite wrench: a component of 1e300 N, or of 100 N with
    /// u_max = 1e-6 N, made every row count as satisfied and broke eq. 2.42 by a sign flip.
    /// - a row bound beyond what the available thrusters can reach, `R_i = sum_j |B_ij| hi_j`,
    ///   is cut to `R_i`: `|(B u)_i| <= R_i` holds for every `u` of the box, so the feasible set
    ///   is the same;
    /// - a target more than [`TARGET_SCALE_LIMIT`] times the largest `R_i` is scaled down along
    ///   its direction to that size (the kernel failed beyond about 1e12). The objective of so
    ///   large a target is `-(W T)^T B u` up to terms of relative size `R / |T|`, so the optimum
    ///   moves by no more than that (1e-6 of the reach) and eq. 2.42 holds as for any target.
    fn solve_on(&mut self, t: &DVector<f64>, u: &mut [f64]) -> bool {
        if t.len() != self.row_lo.len() || u.len() != self.upper.len() {
            return false;
        }
        let unit = self.unit;
        for (upper, &on) in self.upper.iter_mut().zip(&self.on) {
            *upper = if on { self.u_max / unit } else { 0.0 };
        }
        let mut largest_reach = 0.0f64;
        for (i, &ti) in t.iter().enumerate() {
            let reach: f64 = (0..self.upper.len())
                .map(|j| self.b[(i, j)].abs() * self.upper[j])
                .sum();
            largest_reach = largest_reach.max(reach);
            let target = ti / unit;
            (self.row_lo[i], self.row_hi[i]) = if ti >= 0.0 {
                (0.0, target.min(reach))
            } else {
                (target.max(-reach), 0.0)
            };
        }
        // In newtons, so that a command near f64::MAX over a unit below 1 N cannot overflow.
        let target_size = t.amax();
        let target_limit = TARGET_SCALE_LIMIT * self.dominant_scale(t, largest_reach) * unit;
        for (scaled, &ti) in self.target.iter_mut().zip(t.iter()) {
            *scaled = if target_size > target_limit {
                ti * (target_limit / target_size) / unit
            } else {
                ti / unit
            };
        }
        let data = QpData {
            target: &self.target,
            row_lo: &self.row_lo,
            row_hi: &self.row_hi,
            upper: &self.upper,
        };
        let solved = self.kernel.solve(&data, u).status == QpStatus::Optimal || {
            self.fallback_solves += 1;
            self.fallback
                .solve(&self.b, &self.weights, &self.cost, &data, u)
                .is_some()
        };
        if unit != 1.0 {
            for uj in u.iter_mut() {
                *uj = (*uj * unit).min(self.u_max);
            }
        }
        solved
    }

    /// The size (in kernel units) a target far beyond reach must keep, before the factor
    /// [`TARGET_SCALE_LIMIT`], for its wrench term to dominate the objective: the reach, and
    /// the size at which the best-aligned available thruster's wrench gradient
    /// `(B^T W d)_j` (d the unit direction of the target) equals the fuel weight. The second
    /// matters when the fuel weight in kernel units is large against the reach (thrusters far
    /// below 1 N: at `u_max = 1e-9` N, `k = 0.01` is 1e7 units, and a 1e6 N command scaled to
    /// 1e6 times the reach of 4e-9 N switched every thruster off).
    fn dominant_scale(&self, t: &DVector<f64>, largest_reach: f64) -> f64 {
        let size = t.amax();
        let k_units = self.cost.first().copied().unwrap_or(0.0);
        if size == 0.0 || k_units == 0.0 {
            return largest_reach;
        }
        let mut best_alignment = 0.0f64;
        for (j, &upper) in self.upper.iter().enumerate() {
            if upper == 0.0 {
                continue;
            }
            let alignment: f64 = (0..t.len())
                .map(|i| self.b[(i, j)] * self.weights[i] * (t[i] / size))
                .sum();
            best_alignment = best_alignment.max(alignment);
        }
        if best_alignment > 0.0 {
            largest_reach.max(k_units / best_alignment)
        } else {
            largest_reach
        }
    }

    /// Takes a new allocation matrix of the same shape (the centre of mass moved).
    /// Allocation-free.
    pub fn set_matrix(&mut self, b: &DMatrix<f64>) {
        if b.shape() != self.b.shape() {
            return;
        }
        self.b.copy_from(b);
        self.kernel.set_matrix(b);
    }

    /// Forgets the warm-start active set.
    pub fn reset(&mut self) {
        self.kernel.reset();
    }

    /// The fuel weight k of eq. 2.41.
    pub fn k(&self) -> f64 {
        self.k
    }

    /// Number of solves so far that the active-set kernel failed and Clarabel did.
    pub fn fallback_solves(&self) -> usize {
        self.fallback_solves
    }

    /// Objective of eq. 2.41 for wrench `t` and assignment `u` (newtons).
    pub fn objective_of(&self, t: &DVector<f64>, u: &[f64]) -> f64 {
        let quadratic: f64 = (0..self.b.nrows().min(t.len()))
            .map(|i| {
                let value: f64 = (0..self.b.ncols().min(u.len()))
                    .map(|j| self.b[(i, j)] * u[j])
                    .sum();
                0.5 * self.weights[i] * (value - t[i]).powi(2)
            })
            .sum();
        quadratic + self.k * u.iter().sum::<f64>()
    }
}

/// The `qp` method: eq. 2.41 with `k = qp_k` (QP1 0.01, QP2 0.001), with the dead-zone handling
/// of [`SignPreservingQp::solve_clear_of_dead_zone`].
pub struct QpAllocator {
    qp: SignPreservingQp,
    /// Fallback when both QP solvers fail (plain clipped pseudoinverse, eq. 2.5).
    fallback: PinvAllocator,
    u_dead: f64,
}

impl QpAllocator {
    /// QP allocator for a context; `ctx.settings.qp_k` and `qp_weights` parameterise eq. 2.41.
    pub fn new(ctx: &AllocContext) -> Result<Self, SettingsError> {
        ctx.validate()?;
        Ok(QpAllocator {
            qp: SignPreservingQp::new(ctx, ctx.settings.qp_k),
            fallback: PinvAllocator::new(Method::Pinv, ctx)?,
            u_dead: ctx.u_dead,
        })
    }
}

impl Allocator for QpAllocator {
    fn method(&self) -> Method {
        Method::Qp
    }

    fn update_geometry(&mut self, geometry: &Geometry) {
        self.qp.set_matrix(&geometry.b);
        self.fallback.update_geometry(geometry);
    }

    fn solve(&mut self, t: &DVector<f64>, available: &[bool], out: &mut Allocation) {
        let (m, n) = self.qp.b.shape();
        if t.len() != m || available.len() != n || !has_buffers_for(out, n) {
            out.set_zero(AllocStatus::InvalidInput);
            return;
        }
        let result =
            self.qp
                .solve_clear_of_dead_zone(t, available, self.u_dead, &mut out.u_raw, &mut out.u);
        let Some(corrected) = result else {
            self.fallback.solve(t, available, out);
            out.status = AllocStatus::SolverFallback;
            return;
        };
        out.corrected = corrected;
        out.status = if corrected > 0.0 {
            AllocStatus::DeadZoneCorrected
        } else {
            AllocStatus::Ok
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Geometry, TmfSettings};

    fn context(layout: &str, settings: TmfSettings) -> AllocContext {
        AllocContext::new(&Geometry::load(layout).unwrap(), &settings)
    }

    #[test]
    fn line2_inside_the_envelope_gives_the_closed_form() {
        // line2: B = [1 -1]. For 0 < T < u_max the optimum of 1/2 w (u1 - u2 - T)^2 + k (u1 + u2)
        // is u2 = 0, u1 = T - k / w (stationarity of the u1 term).
        for (weight, k) in [(1.0, 0.01), (2.0, 0.01), (1.0, 0.001)] {
            let mut settings = TmfSettings::default();
            settings.alloc.qp_weights = [weight; 6];
            let mut qp = SignPreservingQp::new(&context("line2", settings), k);
            let mut u = [0.0; 2];
            assert!(qp.solve(&DVector::from_element(1, 5.0), &[true, true], &mut u));
            assert!((u[0] - (5.0 - k / weight)).abs() < 1e-6, "{u:?}");
            assert!(u[1].abs() < 1e-6, "{u:?}");
        }
    }

    #[test]
    fn line2_outside_the_envelope_saturates_without_overshoot() {
        let mut qp = SignPreservingQp::new(&context("line2", TmfSettings::default()), 0.01);
        let mut u = [0.0; 2];
        assert!(qp.solve(&DVector::from_element(1, -30.0), &[true, true], &mut u));
        assert!(u[0].abs() < 1e-6 && (u[1] - 10.0).abs() < 1e-6, "{u:?}");
    }

    #[test]
    fn ref24_single_thruster_wrench_is_shrunk_by_k_over_its_weight() {
        // T = b_4 = [1 0 0 0 0.5 -0.5] is produced by thruster 4 alone (the unique LP1 optimum,
        // fuel 1). The QP keeps that direction, u4 = s, and minimises 1/2 (1 - s)^2 |b_4|^2 + k s:
        // s = 1 - k / |b_4|^2 = 1 - k / 1.5 (also found by scipy's trust-constr).
        let mut qp = SignPreservingQp::new(&context("ref24", TmfSettings::default()), 0.01);
        let t = DVector::from_row_slice(&[1.0, 0.0, 0.0, 0.0, 0.5, -0.5]);
        let mut u = [0.0; 24];
        assert!(qp.solve(&t, &[true; 24], &mut u));
        assert!((u[3] - (1.0 - 0.01 / 1.5)).abs() < 1e-5, "{u:?}");
        let others: f64 = u
            .iter()
            .enumerate()
            .filter(|(i, _)| *i != 3)
            .map(|(_, v)| v)
            .sum();
        assert!(others < 1e-5, "{u:?}");
    }

    #[test]
    fn ref24_pure_force_beyond_the_envelope_is_scaled_to_its_boundary() {
        // Only thrusters 3, 4, 7, 8 push +x; at u_max = 10 they give Fx = 40 N with zero torque.
        // Eq. 2.42 forbids any other component, so Fx = 60 N comes out as exactly that.
        let mut qp = SignPreservingQp::new(&context("ref24", TmfSettings::default()), 0.01);
        let t = DVector::from_row_slice(&[60.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        let mut u = [0.0; 24];
        assert!(qp.solve(&t, &[true; 24], &mut u));
        for (i, &ui) in u.iter().enumerate() {
            let expected = if [2, 3, 6, 7].contains(&i) { 10.0 } else { 0.0 };
            assert!((ui - expected).abs() < 1e-5, "u{} = {ui}", i + 1);
        }
    }
}
