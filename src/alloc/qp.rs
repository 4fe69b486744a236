//! Quadratic-programming allocation (thesis section 2.3.5) and the sign-preserving QP building block.
//!
//! [`SignPreservingQp`] solves eq. 2.41 in the inequality form of eq. 2.42:
//!
//! ```text
//! min  1/2 u^T (B^T W B) u + (k 1 - B^T W T)^T u
//! s.t. 0 <= u_i <= u_max,
//!      0 <= B_i u <= T_i  (T_i >= 0),   T_i <= B_i u <= 0  (T_i < 0)        (eq. 2.42)
//! ```
//!
//! so the delivered wrench never overshoots or flips the sign of a commanded component. It is the
//! `qp` method ([`QpAllocator`], QP1 with `k = 0.01`, QP2 with `k = 0.001`) and the fallback of the
//! LP and MILP methods outside the controllability envelope.
//!
//! The Clarabel solver is built once, with the full constraint pattern; each solve only rewrites
//! `q` (the wrench term) and `b` (the wrench bounds of eq. 2.42 and the availability bounds).

use super::{clip_and_cut, AllocContext, AllocStatus, Allocation, Allocator, Method};
use crate::alloc::pinv::PinvAllocator;
use crate::geometry::Geometry;
use crate::settings::SettingsError;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use nalgebra::{DMatrix, DVector};

/// Interior-point iterates reach the bounds 0 and u_max only asymptotically: entries this close
/// [N] are snapped onto them (the thesis rounds every assignment to 1e-6 N, section 2.5.1).
const BOUND_SNAP: f64 = 1e-6;

/// Sign-preserving QP of eqs. 2.41-2.42 for a fixed layout, fuel weight and wrench weights.
pub struct SignPreservingQp {
    /// `B` over the controlled axes (m x n).
    b: DMatrix<f64>,
    /// Diagonal of W over the controlled axes.
    weights: Vec<f64>,
    k: f64,
    u_max: f64,
    /// None when Clarabel rejected the problem data at construction (every solve then fails).
    solver: Option<DefaultSolver<f64>>,
    /// Linear cost `q = k 1 - B^T W t`, length n.
    q: Vec<f64>,
    /// Right-hand side `[upper; -lower; hi; 0]`, length 2m + 2n.
    rhs: Vec<f64>,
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
        let p = hessian_upper(&ctx.b, &weights);
        let a = constraint_matrix(&ctx.b);
        let q = vec![k; n];
        let mut rhs = vec![0.0; 2 * m + 2 * n];
        rhs[2 * m..2 * m + n].fill(ctx.u_max);
        let cones = [SupportedConeT::NonnegativeConeT(2 * m + 2 * n)];
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .presolve_enable(false)
            .input_sparse_dropzeros(false)
            .tol_gap_abs(1e-10)
            .tol_gap_rel(1e-10)
            .tol_feas(1e-10)
            .max_iter(100)
            .build()
            .expect("static clarabel settings are valid");
        let solver = DefaultSolver::new(&p, &q, &a, &rhs, &cones, settings).ok();
        SignPreservingQp {
            b: ctx.b.clone(),
            weights,
            k,
            u_max: ctx.u_max,
            solver,
            q,
            rhs,
        }
    }

    /// Solves for wrench t (geometry frame, controlled axes); unavailable thrusters fixed at 0.
    /// Writes u (length n, within [0, u_max]); returns false if the solver failed.
    pub fn solve(&mut self, t: &DVector<f64>, available: &[bool], u: &mut [f64]) -> bool {
        let (m, n) = self.b.shape();
        if t.len() != m || available.len() != n || u.len() != n {
            return false;
        }
        self.write_linear_cost(t);
        self.write_bounds(t, available);
        let Some(solver) = self.solver.as_mut() else {
            return false;
        };
        if solver.update_q(&self.q).is_err() || solver.update_b(&self.rhs).is_err() {
            return false;
        }
        solver.solve();
        let solved = matches!(
            solver.solution.status,
            SolverStatus::Solved | SolverStatus::AlmostSolved
        );
        if !solved || solver.solution.x.iter().any(|v| !v.is_finite()) {
            return false;
        }
        for (i, (ui, &x)) in u.iter_mut().zip(&solver.solution.x).enumerate() {
            *ui = if available[i] {
                snap_to_bounds(x, self.u_max)
            } else {
                0.0
            };
        }
        true
    }

    /// Takes a new allocation matrix of the same shape (the centre of mass moved). Clarabel's
    /// data updates rebuild the sparse values, so this allocates; only a CoM change calls it.
    pub fn set_matrix(&mut self, b: &DMatrix<f64>) {
        if b.shape() != self.b.shape() {
            return;
        }
        self.b.copy_from(b);
        let p = hessian_upper(&self.b, &self.weights);
        let a = constraint_matrix(&self.b);
        if let Some(solver) = self.solver.as_mut() {
            if solver.update_P(&p).is_err() || solver.update_A(&a).is_err() {
                self.solver = None;
            }
        }
    }

    /// The fuel weight k of eq. 2.41.
    pub fn k(&self) -> f64 {
        self.k
    }

    /// `q = k 1 - B^T W t` (eq. 2.41).
    fn write_linear_cost(&mut self, t: &DVector<f64>) {
        for (j, qj) in self.q.iter_mut().enumerate() {
            let wrench_term: f64 = (0..t.len())
                .map(|i| self.b[(i, j)] * self.weights[i] * t[i])
                .sum();
            *qj = self.k - wrench_term;
        }
    }

    /// Bounds of eq. 2.42 on `B u` and `0 <= u_i <= u_max` (0 for unavailable thrusters).
    fn write_bounds(&mut self, t: &DVector<f64>, available: &[bool]) {
        let m = t.len();
        for (i, &ti) in t.iter().enumerate() {
            let (lower, upper) = if ti >= 0.0 { (0.0, ti) } else { (ti, 0.0) };
            self.rhs[i] = upper;
            self.rhs[m + i] = -lower;
        }
        for (j, &on) in available.iter().enumerate() {
            self.rhs[2 * m + j] = if on { self.u_max } else { 0.0 };
        }
    }
}

/// Clamps to `[0, u_max]` and snaps values within [`BOUND_SNAP`] of a bound onto it.
fn snap_to_bounds(x: f64, u_max: f64) -> f64 {
    if x < BOUND_SNAP {
        0.0
    } else if x > u_max - BOUND_SNAP {
        u_max
    } else {
        x
    }
}

/// Upper triangle of `P = B^T W B`, every entry stored (a fixed pattern for data updates).
fn hessian_upper(b: &DMatrix<f64>, weights: &[f64]) -> CscMatrix<f64> {
    let n = b.ncols();
    let mut colptr = Vec::with_capacity(n + 1);
    let mut rowval = Vec::with_capacity(n * (n + 1) / 2);
    let mut nzval = Vec::with_capacity(n * (n + 1) / 2);
    colptr.push(0);
    for col in 0..n {
        for row in 0..=col {
            let value = (0..b.nrows())
                .map(|k| b[(k, row)] * weights[k] * b[(k, col)])
                .sum();
            rowval.push(row);
            nzval.push(value);
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(n, n, colptr, rowval, nzval)
}

/// Constraint matrix `[B; -B; I; -I]` (rows of eq. 2.42 and the thrust bounds), CSC.
fn constraint_matrix(b: &DMatrix<f64>) -> CscMatrix<f64> {
    let (m, n) = b.shape();
    let mut colptr = Vec::with_capacity(n + 1);
    let mut rowval = Vec::with_capacity(2 * m * n + 2 * n);
    let mut nzval = Vec::with_capacity(2 * m * n + 2 * n);
    colptr.push(0);
    for col in 0..n {
        for row in 0..m {
            rowval.push(row);
            nzval.push(b[(row, col)]);
        }
        for row in 0..m {
            rowval.push(m + row);
            nzval.push(-b[(row, col)]);
        }
        rowval.push(2 * m + col);
        nzval.push(1.0);
        rowval.push(2 * m + n + col);
        nzval.push(-1.0);
        colptr.push(rowval.len());
    }
    CscMatrix::new(2 * m + 2 * n, n, colptr, rowval, nzval)
}

/// The `qp` method: eq. 2.41 with `k = qp_k` (QP1 0.01, QP2 0.001), then clip and dead-zone cut.
pub struct QpAllocator {
    qp: SignPreservingQp,
    /// Fallback when Clarabel fails (plain clipped pseudoinverse, eq. 2.5).
    fallback: PinvAllocator,
    u_max: f64,
    u_dead: f64,
}

impl QpAllocator {
    /// QP allocator for a context; `ctx.settings.qp_k` and `qp_weights` parameterise eq. 2.41.
    pub fn new(ctx: &AllocContext) -> Result<Self, SettingsError> {
        Ok(QpAllocator {
            qp: SignPreservingQp::new(ctx, ctx.settings.qp_k),
            fallback: PinvAllocator::new(Method::Pinv, ctx)?,
            u_max: ctx.u_max,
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
        if !self.qp.solve(t, available, &mut out.u_raw) {
            self.fallback.solve(t, available, out);
            out.status = AllocStatus::SolverFallback;
            return;
        }
        out.corrected = clip_and_cut(&out.u_raw, &mut out.u, self.u_max, self.u_dead);
        out.status = if out.corrected > 0.0 {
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
