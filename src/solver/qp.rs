//! Dense primal active-set kernel for the box- and row-bounded least-squares QP of the
//! sign-preserving allocation (thesis eqs. 2.41-2.42):
//!
//! ```text
//! min  1/2 sum_i w_i ((B u)_i - t_i)^2 + c^T u
//! s.t. 0 <= u_j <= hi_j                  (hi_j = 0: thruster unavailable)
//!      row_lo_i <= (B u)_i <= row_hi_i   (row_lo_i <= 0 <= row_hi_i, so u = 0 is feasible)
//! ```
//!
//! `B` is m x n with m <= [`MAX_ROWS`] and any n. The Hessian `B^T W B` has rank <= m, so it is
//! only positive semidefinite; the method is the inertia-controlling primal active-set method
//! (Gill, Murray, Saunders and Wright) specialised to this low-rank form:
//!
//! - the working set fixes every variable that is not *free* at one of its bounds and holds some
//!   rows at one of theirs. The free columns `B_F` are kept linearly independent, so `|F| <= m`
//!   and the reduced Hessian is positive definite: each equality subproblem is a tiny KKT system
//!   (`N = B_F^T W B_F`, at most 6 x 6, and its Schur complement for the active rows) solved by two
//!   Cholesky factorisations on the stack;
//! - a step towards the subproblem optimum is cut by the ratio test (free bounds, inactive rows)
//!   and the blocking constraint joins the working set, so every iterate is feasible and active
//!   rows hold *exactly* (to rounding, not to an interior-point tolerance);
//! - at a subproblem optimum the multipliers are exact; the most violated one leaves. Freeing a
//!   variable whose column depends on `B_F` is the semidefinite case: along the null direction
//!   `z` (`B z = 0`) the objective is linear and decreasing, so the kernel steps along `z` until a
//!   bound blocks and exchanges the two variables (an exact "zero-curvature" step);
//! - warm start: the working set of the previous optimum is tried first (one subproblem solve);
//!   when its point is infeasible for the new data the solve starts cold from `u = 0`.
//!
//! The solution is an exact optimum of the QP (finite termination; no regularisation, no
//! proximal iterations). Everything is sized in [`ActiveSetQp::new`]: solves and
//! [`ActiveSetQp::set_matrix`] allocate nothing.

// Dense linear algebra over the free slots indexes several arrays with one loop counter.
#![allow(clippy::needless_range_loop)]

use nalgebra::DMatrix;

/// Largest number of rows (controlled wrench axes).
pub const MAX_ROWS: usize = 6;
/// A free column whose least-squares residual against the other free columns is below this
/// (relative to its own norm) counts as dependent (the semidefinite exchange step is used).
const DEPENDENCE_TOLERANCE: f64 = 1e-9;
/// Multipliers violating their sign by less than this (relative to the gradient scale) count
/// as optimal.
const DUAL_TOLERANCE: f64 = 1e-11;
/// Row directions below this (relative to the step and the row scale) do not block.
const ROW_DIRECTION_TOLERANCE: f64 = 1e-13;
/// Free-variable directions below this (relative to the step) are rounding noise of a
/// degenerate point: they do not block, and the variable is kept in its box by clamping (which
/// moves `B u` by rounding only).
const VARIABLE_DIRECTION_TOLERANCE: f64 = 1e-9;
/// A step to the subproblem optimum this small (relative to the thrust scale) is rounding: the
/// iterate already is the optimum.
const NEGLIGIBLE_STEP: f64 = 1e-12;
/// Steps this close (relative) to the shortest blocking step count as ties.
const TIE_TOLERANCE: f64 = 1e-12;
/// Relative tolerance of the final feasibility check (far looser than what the method keeps).
const FEASIBILITY_CHECK: f64 = 1e-10;
/// Smallest Cholesky pivot relative to the largest diagonal entry.
const CHOLESKY_TOLERANCE: f64 = 1e-13;

/// How a solve ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum QpStatus {
    /// `u` is an optimal solution.
    Optimal,
    /// Bad data (sizes, bounds excluding `u = 0`, non-finite values), singular subproblems or
    /// the iteration limit: `u` is not to be used.
    Failed,
}

/// Status, objective and work of a solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QpOutcome {
    pub status: QpStatus,
    /// Objective at the returned point (NaN unless optimal).
    pub objective: f64,
    /// Working-set changes.
    pub iterations: usize,
    /// True when the previous working set was a feasible start.
    pub warm: bool,
}

/// The per-solve data: target `t` and row bounds (length m), upper bounds of `u` (length n).
#[derive(Debug, Clone, Copy)]
pub struct QpData<'a> {
    pub target: &'a [f64],
    pub row_lo: &'a [f64],
    pub row_hi: &'a [f64],
    pub upper: &'a [f64],
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Side {
    Lower,
    Upper,
    Free,
}

/// Inline m x m scratch (m <= 6).
type Square = [[f64; MAX_ROWS]; MAX_ROWS];

/// The active-set QP solver for a fixed matrix shape, weights and linear cost.
#[derive(Debug, Clone)]
pub struct ActiveSetQp {
    m: usize,
    n: usize,
    /// `B`, column-major (`b[j * m + i]`).
    b: Vec<f64>,
    weights: [f64; MAX_ROWS],
    /// Largest `|B_ij|` of each row (the scale of row directions).
    row_scale: [f64; MAX_ROWS],
    cost: Vec<f64>,
    // Data of the current solve.
    target: [f64; MAX_ROWS],
    row_lo: [f64; MAX_ROWS],
    row_hi: [f64; MAX_ROWS],
    upper: Vec<f64>,
    // Working set and iterate.
    u: Vec<f64>,
    side: Vec<Side>,
    row_side: [Side; MAX_ROWS],
    free: [usize; MAX_ROWS],
    n_free: usize,
    rows: [usize; MAX_ROWS],
    n_rows: usize,
    /// `B u` of the iterate.
    value: [f64; MAX_ROWS],
    // Subproblem results.
    x: [f64; MAX_ROWS],
    mu: [f64; MAX_ROWS],
    /// Active-row slots that depend on the other active rows (multiplier 0).
    redundant: [bool; MAX_ROWS],
    /// Cholesky factor of `N = B_F^T W B_F` of the last subproblem.
    factor: Square,
    // Warm start: the working set of the last optimum.
    warm_valid: bool,
    warm_side: Vec<Side>,
    warm_row_side: [Side; MAX_ROWS],
    max_iterations: usize,
}

impl ActiveSetQp {
    /// Solver for `B` (m x n, m <= [`MAX_ROWS`]), row weights `w` (length m, positive) and
    /// linear cost `c` (length n). Larger m is clipped to a solver whose solves all fail.
    pub fn new(b: &DMatrix<f64>, weights: &[f64], cost: &[f64]) -> ActiveSetQp {
        let (m, n) = b.shape();
        let usable = m <= MAX_ROWS && weights.len() == m && cost.len() == n;
        let m = if usable { m } else { 0 };
        let mut qp = ActiveSetQp {
            m,
            n,
            b: vec![0.0; m * n],
            weights: [1.0; MAX_ROWS],
            row_scale: [0.0; MAX_ROWS],
            cost: if usable { cost.to_vec() } else { vec![0.0; n] },
            target: [0.0; MAX_ROWS],
            row_lo: [0.0; MAX_ROWS],
            row_hi: [0.0; MAX_ROWS],
            upper: vec![0.0; n],
            u: vec![0.0; n],
            side: vec![Side::Lower; n],
            row_side: [Side::Free; MAX_ROWS],
            free: [0; MAX_ROWS],
            n_free: 0,
            rows: [0; MAX_ROWS],
            n_rows: 0,
            value: [0.0; MAX_ROWS],
            x: [0.0; MAX_ROWS],
            mu: [0.0; MAX_ROWS],
            redundant: [false; MAX_ROWS],
            factor: [[0.0; MAX_ROWS]; MAX_ROWS],
            warm_valid: false,
            warm_side: vec![Side::Lower; n],
            warm_row_side: [Side::Free; MAX_ROWS],
            max_iterations: 6 * (n + m) + 60,
        };
        if usable {
            qp.weights[..m].copy_from_slice(weights);
            qp.set_matrix(b);
        } else {
            qp.max_iterations = 0;
        }
        qp
    }

    /// Takes new entries of `B` (same shape; otherwise ignored). Allocation-free. The warm-start
    /// working set is kept (a singular one is detected and the solve starts cold).
    pub fn set_matrix(&mut self, b: &DMatrix<f64>) {
        if b.shape() != (self.m, self.n) {
            return;
        }
        self.row_scale = [0.0; MAX_ROWS];
        for j in 0..self.n {
            for i in 0..self.m {
                self.b[j * self.m + i] = b[(i, j)];
                self.row_scale[i] = self.row_scale[i].max(b[(i, j)].abs());
            }
        }
    }

    /// Forgets the warm-start working set.
    pub fn reset(&mut self) {
        self.warm_valid = false;
    }

    /// Number of variables n.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Objective `1/2 sum w_i ((B u)_i - t_i)^2 + c^T u` of any `u` (length n) for target `t`.
    pub fn objective_of(&self, target: &[f64], u: &[f64]) -> f64 {
        let mut value = [0.0; MAX_ROWS];
        self.multiply(u, &mut value);
        let quadratic: f64 = (0..self.m)
            .map(|i| 0.5 * self.weights[i] * (value[i] - target[i]).powi(2))
            .sum();
        quadratic + self.cost.iter().zip(u).map(|(c, x)| c * x).sum::<f64>()
    }

    /// Solves the QP, warm-started from the last optimal working set, writing `u` (length n).
    pub fn solve(&mut self, data: &QpData<'_>, u: &mut [f64]) -> QpOutcome {
        let mut outcome = QpOutcome {
            status: QpStatus::Failed,
            objective: f64::NAN,
            iterations: 0,
            warm: false,
        };
        if !self.load(data) || u.len() != self.n {
            return outcome;
        }
        outcome.warm = self.warm_valid && self.warm_start();
        if !outcome.warm {
            self.cold_start();
        }
        let mut result = self.iterate(false).filter(|_| self.is_feasible());
        if result.is_none() && outcome.warm {
            outcome.warm = false;
            self.cold_start();
            result = self.iterate(false).filter(|_| self.is_feasible());
        }
        if result.is_none() {
            // A degenerate cycle or a near-singular working set: once more from u = 0 with the
            // first violated multiplier leaving (Bland's rule) instead of the largest.
            self.cold_start();
            result = self.iterate(true).filter(|_| self.is_feasible());
        }
        match result {
            Some(iterations) => {
                outcome.iterations = iterations;
                outcome.status = QpStatus::Optimal;
                u.copy_from_slice(&self.u);
                outcome.objective = self.objective_of(data.target, u);
                self.warm_side.copy_from_slice(&self.side);
                self.warm_row_side = self.row_side;
                self.warm_valid = true;
            }
            _ => self.warm_valid = false,
        }
        outcome
    }

    /// Copies and checks the data: sizes, finiteness, `u = 0` feasible.
    fn load(&mut self, data: &QpData<'_>) -> bool {
        let m = self.m;
        let sized = data.target.len() == m
            && data.row_lo.len() == m
            && data.row_hi.len() == m
            && data.upper.len() == self.n
            && self.max_iterations > 0;
        if !sized {
            return false;
        }
        for i in 0..m {
            let (t, lo, hi) = (data.target[i], data.row_lo[i], data.row_hi[i]);
            if !(t.is_finite() && lo.is_finite() && hi.is_finite() && lo <= 0.0 && hi >= 0.0) {
                return false;
            }
            self.target[i] = t;
            self.row_lo[i] = lo;
            self.row_hi[i] = hi;
        }
        for (slot, &hi) in self.upper.iter_mut().zip(data.upper) {
            if !(hi.is_finite() && hi >= 0.0) {
                return false;
            }
            *slot = hi;
        }
        true
    }

    fn column(&self, j: usize) -> &[f64] {
        &self.b[j * self.m..(j + 1) * self.m]
    }

    /// `out = B u`.
    fn multiply(&self, u: &[f64], out: &mut [f64; MAX_ROWS]) {
        out.fill(0.0);
        for (j, &uj) in u.iter().enumerate() {
            if uj != 0.0 {
                for (o, &bij) in out.iter_mut().zip(self.column(j)) {
                    *o += bij * uj;
                }
            }
        }
    }

    fn refresh_value(&mut self) {
        let mut value = [0.0; MAX_ROWS];
        self.multiply(&self.u, &mut value);
        self.value = value;
    }

    /// `u = 0`, every variable at its lower bound, no active rows.
    fn cold_start(&mut self) {
        self.u.fill(0.0);
        self.side.fill(Side::Lower);
        self.row_side = [Side::Free; MAX_ROWS];
        self.n_free = 0;
        self.n_rows = 0;
        self.value = [0.0; MAX_ROWS];
    }

    /// The previous working set on the new data; true when its subproblem optimum is feasible
    /// (it then is the iterate).
    fn warm_start(&mut self) -> bool {
        self.n_free = 0;
        self.n_rows = 0;
        for j in 0..self.n {
            let side = match self.warm_side[j] {
                _ if self.upper[j] == 0.0 => Side::Lower,
                Side::Free if self.n_free < self.m => {
                    self.free[self.n_free] = j;
                    self.n_free += 1;
                    Side::Free
                }
                Side::Free => return false,
                other => other,
            };
            self.side[j] = side;
            self.u[j] = if side == Side::Upper {
                self.upper[j]
            } else {
                0.0
            };
        }
        self.row_side = [Side::Free; MAX_ROWS];
        for i in 0..self.m {
            if self.warm_row_side[i] != Side::Free && self.n_rows < self.n_free {
                self.row_side[i] = self.warm_row_side[i];
                self.rows[self.n_rows] = i;
                self.n_rows += 1;
            }
        }
        if !self.solve_subproblem() {
            return false;
        }
        for f in 0..self.n_free {
            let j = self.free[f];
            if !(self.x[f] >= 0.0 && self.x[f] <= self.upper[j]) {
                return false;
            }
            self.u[j] = self.x[f];
        }
        self.refresh_value();
        // Inactive rows must hold; active ones hold by construction unless redundant (dependent
        // on the others, which on new data need not be consistent).
        (0..self.m).all(|i| {
            let slack =
                ROW_DIRECTION_TOLERANCE * (1.0 + self.row_lo[i].abs().max(self.row_hi[i].abs()));
            let active = self.row_side[i] != Side::Free;
            let lo = if active {
                self.row_lo[i] - slack
            } else {
                self.row_lo[i]
            };
            let hi = if active {
                self.row_hi[i] + slack
            } else {
                self.row_hi[i]
            };
            self.value[i] >= lo && self.value[i] <= hi
        })
    }

    /// The active-set loop from a feasible iterate; Some(iterations) at an optimum. `bland`:
    /// the first violated multiplier leaves rather than the largest.
    fn iterate(&mut self, bland: bool) -> Option<usize> {
        for iteration in 0..self.max_iterations {
            if !self.solve_subproblem() {
                return None;
            }
            if self.step_to_subproblem_optimum() {
                continue;
            }
            match self.most_violated_multiplier(bland) {
                None => return Some(iteration),
                Some(Leaving::Row(r)) => self.drop_row(r),
                Some(Leaving::Variable(j)) => {
                    if !self.free_variable(j) {
                        return None;
                    }
                }
            }
        }
        None
    }

    /// Moves towards the subproblem optimum `x`; true when a constraint blocked the step (it
    /// then joined the working set), false at the optimum.
    fn step_to_subproblem_optimum(&mut self) -> bool {
        let mut direction = [0.0; MAX_ROWS];
        let (mut step_norm, mut size) = (0.0f64, 1.0f64);
        for f in 0..self.n_free {
            let j = self.free[f];
            direction[f] = self.x[f] - self.u[j];
            step_norm = step_norm.max(direction[f].abs());
            size = size.max(self.u[j].abs()).max(self.upper[j]);
        }
        if step_norm <= NEGLIGIBLE_STEP * size {
            // Already at the subproblem optimum (up to rounding).
            for f in 0..self.n_free {
                let j = self.free[f];
                self.u[j] = self.x[f].clamp(0.0, self.upper[j]);
            }
            self.refresh_value();
            return false;
        }
        let mut row_step = [0.0; MAX_ROWS];
        for f in 0..self.n_free {
            for (r, &bij) in row_step.iter_mut().zip(self.column(self.free[f])) {
                *r += bij * direction[f];
            }
        }
        let (alpha, blocking) = self.ratio_test(&direction, &row_step);
        if blocking.is_none() {
            for f in 0..self.n_free {
                let j = self.free[f];
                self.u[j] = self.x[f].clamp(0.0, self.upper[j]);
            }
            self.refresh_value();
            return false;
        }
        for f in 0..self.n_free {
            let j = self.free[f];
            self.u[j] = (self.u[j] + alpha * direction[f]).clamp(0.0, self.upper[j]);
        }
        self.refresh_value();
        match blocking {
            Some(Blocking::Variable(f, side)) => self.fix_free(f, side),
            Some(Blocking::Row(i, side)) => {
                self.row_side[i] = side;
                self.rows[self.n_rows] = i;
                self.n_rows += 1;
            }
            None => {}
        }
        true
    }

    /// Largest step in `[0, 1]` along `direction` (free variables) and `row_step` (`B p`).
    /// Components negligible against the step do not block; among the constraints that block
    /// within [`TIE_TOLERANCE`] of the shortest step, the one with the largest relative pivot
    /// joins (the well-conditioned choice at degenerate points).
    fn ratio_test(
        &self,
        direction: &[f64; MAX_ROWS],
        row_step: &[f64; MAX_ROWS],
    ) -> (f64, Option<Blocking>) {
        let step_norm = direction[..self.n_free]
            .iter()
            .fold(0.0f64, |a, d| a.max(d.abs()));
        let mut candidates = [(0.0, 0.0, Blocking::Variable(0, Side::Lower)); 2 * MAX_ROWS];
        let mut count = 0;
        for f in 0..self.n_free {
            let (j, d) = (self.free[f], direction[f]);
            if d.abs() <= VARIABLE_DIRECTION_TOLERANCE * step_norm {
                continue;
            }
            let (limit, side) = if d < 0.0 {
                (-self.u[j] / d, Side::Lower)
            } else {
                ((self.upper[j] - self.u[j]) / d, Side::Upper)
            };
            candidates[count] = (
                limit.max(0.0),
                d.abs() / step_norm,
                Blocking::Variable(f, side),
            );
            count += 1;
        }
        for i in 0..self.m {
            if self.row_side[i] != Side::Free {
                continue;
            }
            let scale = self.row_scale[i];
            let d = row_step[i];
            if d.abs() <= ROW_DIRECTION_TOLERANCE * step_norm * scale {
                continue;
            }
            let (limit, side) = if d > 0.0 {
                ((self.row_hi[i] - self.value[i]) / d, Side::Upper)
            } else {
                ((self.row_lo[i] - self.value[i]) / d, Side::Lower)
            };
            let pivot = d.abs() / (step_norm * scale);
            candidates[count] = (limit.max(0.0), pivot, Blocking::Row(i, side));
            count += 1;
        }
        let shortest = candidates[..count].iter().fold(1.0f64, |a, c| a.min(c.0));
        if shortest >= 1.0 {
            return (1.0, None);
        }
        let reach = shortest + TIE_TOLERANCE * (1.0 + shortest);
        let chosen = candidates[..count].iter().filter(|c| c.0 <= reach).fold(
            None::<&(f64, f64, Blocking)>,
            |best, c| match best {
                Some(b) if b.1 >= c.1 => Some(b),
                _ => Some(c),
            },
        );
        match chosen {
            Some(&(limit, _, blocking)) => (limit.min(1.0), Some(blocking)),
            None => (1.0, None),
        }
    }

    /// Fixes the free variable in slot `f` at its bound `side`.
    fn fix_free(&mut self, f: usize, side: Side) {
        let j = self.free[f];
        self.u[j] = if side == Side::Upper {
            self.upper[j]
        } else {
            0.0
        };
        self.side[j] = side;
        self.free[f] = self.free[self.n_free - 1];
        self.n_free -= 1;
        self.refresh_value();
    }

    fn drop_row(&mut self, r: usize) {
        let i = self.rows[r];
        self.row_side[i] = Side::Free;
        self.rows[r] = self.rows[self.n_rows - 1];
        self.redundant[r] = self.redundant[self.n_rows - 1];
        self.n_rows -= 1;
    }

    /// The multiplier of the working set with the largest sign violation, if any beyond the
    /// tolerance. Requires the subproblem solution (`mu`) of the current iterate.
    fn most_violated_multiplier(&self, bland: bool) -> Option<Leaving> {
        let mut residual = [0.0; MAX_ROWS];
        let mut scale = 0.0f64;
        for (i, r) in residual.iter_mut().enumerate().take(self.m) {
            *r = self.weights[i] * (self.value[i] - self.target[i]);
        }
        let mut worst = 0.0;
        let mut leaving = None;
        for j in 0..self.n {
            let side = self.side[j];
            if side == Side::Free || self.upper[j] == 0.0 {
                continue;
            }
            let column = self.column(j);
            let mut d = self.cost[j];
            for (i, &bij) in column.iter().enumerate() {
                d += bij * residual[i];
            }
            for r in 0..self.n_rows {
                d += self.mu[r] * column[self.rows[r]];
            }
            scale = scale.max(d.abs());
            let violation = if side == Side::Lower { -d } else { d };
            if bland && violation > DUAL_TOLERANCE * (1.0 + d.abs()) * 1e3 {
                return Some(Leaving::Variable(j));
            }
            if violation > worst {
                worst = violation;
                leaving = Some(Leaving::Variable(j));
            }
        }
        for r in 0..self.n_rows {
            let i = self.rows[r];
            if self.row_lo[i] == self.row_hi[i] || self.redundant[r] {
                continue;
            }
            scale = scale.max(self.mu[r].abs());
            let violation = if self.row_side[i] == Side::Upper {
                -self.mu[r]
            } else {
                self.mu[r]
            };
            if bland && violation > DUAL_TOLERANCE * (1.0 + self.mu[r].abs()) * 1e3 {
                return Some(Leaving::Row(r));
            }
            if violation > worst {
                worst = violation;
                leaving = Some(Leaving::Row(r));
            }
        }
        let tolerance = DUAL_TOLERANCE * (1.0 + scale);
        (worst > tolerance).then_some(leaving).flatten()
    }

    /// Releases the bound of variable `j` (its multiplier has the wrong sign). When its column
    /// is independent of the free ones it simply becomes free; otherwise the objective is linear
    /// along the null direction and the exchange step is taken. False on numerical failure.
    fn free_variable(&mut self, j: usize) -> bool {
        let Some(w) = self.dependence_on_free(j) else {
            self.side[j] = Side::Free;
            self.free[self.n_free] = j;
            self.n_free += 1;
            return true;
        };
        let Some(w) = w else {
            return false;
        };
        // z_j = sigma, z_F = -sigma w: B z = 0, the objective falls linearly along z.
        let sigma = if self.side[j] == Side::Lower {
            1.0
        } else {
            -1.0
        };
        let own_limit = self.upper[j];
        let mut alpha = own_limit;
        let mut blocking: Option<(usize, Side)> = None;
        for f in 0..self.n_free {
            let i = self.free[f];
            let d = -sigma * w[f];
            let (limit, side) = if d < 0.0 {
                (-self.u[i] / d, Side::Lower)
            } else if d > 0.0 {
                ((self.upper[i] - self.u[i]) / d, Side::Upper)
            } else {
                continue;
            };
            if limit.max(0.0) < alpha {
                alpha = limit.max(0.0);
                blocking = Some((f, side));
            }
        }
        for f in 0..self.n_free {
            let i = self.free[f];
            self.u[i] = (self.u[i] - sigma * alpha * w[f]).clamp(0.0, self.upper[i]);
        }
        match blocking {
            None => {
                // j runs to its other bound.
                self.side[j] = if sigma > 0.0 {
                    Side::Upper
                } else {
                    Side::Lower
                };
                self.u[j] = if sigma > 0.0 { self.upper[j] } else { 0.0 };
                self.refresh_value();
            }
            Some((f, side)) => {
                self.u[j] = (self.u[j] + sigma * alpha).clamp(0.0, self.upper[j]);
                let i = self.free[f];
                self.u[i] = if side == Side::Upper {
                    self.upper[i]
                } else {
                    0.0
                };
                self.side[i] = side;
                self.side[j] = Side::Free;
                self.free[f] = j;
                self.refresh_value();
            }
        }
        true
    }

    /// None when column `j` is independent of the free columns, else Some(w) with `B_F w = b_j`
    /// (Some(None) is kept for a failed factorisation). Uses the factor of the last subproblem,
    /// whose free set is the current one.
    fn dependence_on_free(&self, j: usize) -> Option<Option<[f64; MAX_ROWS]>> {
        let (m, f) = (self.m, self.n_free);
        let bj = self.column(j);
        if f == 0 {
            return None;
        }
        // The factor of N = B_F^T W B_F from the subproblem just solved (same free set).
        let normal = &self.factor;
        let mut rhs = [0.0; MAX_ROWS];
        for (a, r) in rhs.iter_mut().enumerate().take(f) {
            let ca = self.column(self.free[a]);
            *r = (0..m).map(|i| ca[i] * self.weights[i] * bj[i]).sum();
        }
        cholesky_solve(normal, f, &mut rhs);
        let mut residual_norm = 0.0;
        let mut column_norm = 0.0;
        for i in 0..m {
            let fitted: f64 = (0..f).map(|a| self.column(self.free[a])[i] * rhs[a]).sum();
            residual_norm += self.weights[i] * (bj[i] - fitted).powi(2);
            column_norm += self.weights[i] * bj[i] * bj[i];
        }
        let dependent = f >= m
            || residual_norm.sqrt() <= DEPENDENCE_TOLERANCE * column_norm.sqrt().max(f64::MIN);
        dependent.then_some(Some(rhs))
    }

    /// `N = B_F^T W B_F` into the leading f x f block.
    fn normal_matrix(&self, normal: &mut Square) {
        let f = self.n_free;
        for a in 0..f {
            let ca = self.column(self.free[a]);
            for b in 0..=a {
                let cb = self.column(self.free[b]);
                let v: f64 = (0..self.m).map(|i| ca[i] * self.weights[i] * cb[i]).sum();
                normal[a][b] = v;
                normal[b][a] = v;
            }
        }
    }

    /// Solves the equality subproblem of the working set into `x` (free values) and `mu` (row
    /// multipliers); false when a factorisation fails.
    fn solve_subproblem(&mut self) -> bool {
        let (m, f, a) = (self.m, self.n_free, self.n_rows);
        if f == 0 {
            return a == 0;
        }
        // Fixed part of B u.
        let mut fixed = [0.0; MAX_ROWS];
        for j in 0..self.n {
            if self.side[j] == Side::Upper && self.u[j] != 0.0 {
                for (o, &bij) in fixed.iter_mut().zip(self.column(j)) {
                    *o += bij * self.u[j];
                }
            }
        }
        let mut normal: Square = [[0.0; MAX_ROWS]; MAX_ROWS];
        self.normal_matrix(&mut normal);
        if !cholesky(&mut normal, f) {
            return false;
        }
        // h = -(B_F^T W (fixed - t) + c_F); x0 = N^-1 h.
        let mut x = [0.0; MAX_ROWS];
        for (s, xs) in x.iter_mut().enumerate().take(f) {
            let j = self.free[s];
            let cj = self.column(j);
            let g: f64 = (0..m)
                .map(|i| cj[i] * self.weights[i] * (fixed[i] - self.target[i]))
                .sum();
            *xs = -(g + self.cost[j]);
        }
        cholesky_solve(&normal, f, &mut x);
        let mut mu = [0.0; MAX_ROWS];
        self.redundant = [false; MAX_ROWS];
        loop {
            match self.apply_active_rows(&normal, &fixed, &mut x, &mut mu) {
                Ok(()) => break,
                // A row that depends on the others (a degenerate point) holds with them: it
                // stays in the working set with multiplier 0, outside the Schur system.
                Err(slot) => self.redundant[slot] = true,
            }
        }
        let a = self.n_rows;
        self.x = x;
        self.mu = mu;
        self.factor = normal;
        x[..f].iter().all(|v| v.is_finite()) && mu[..a].iter().all(|v| v.is_finite())
    }

    /// Corrects the unconstrained subproblem optimum `x` (in: `N^-1 h`) for the active rows:
    /// `Y = N^-1 C^T`, `S = C Y`, `mu = S^-1 (C x - d)`, `x -= Y mu`. Err(slot) names an active
    /// row that depends on the others.
    fn apply_active_rows(
        &self,
        normal: &Square,
        fixed: &[f64; MAX_ROWS],
        x: &mut [f64; MAX_ROWS],
        mu: &mut [f64; MAX_ROWS],
    ) -> Result<(), usize> {
        let f = self.n_free;
        let mut slots = [0usize; MAX_ROWS];
        let mut a = 0;
        for slot in 0..self.n_rows {
            if !self.redundant[slot] {
                slots[a] = slot;
                a += 1;
            }
        }
        mu.fill(0.0);
        if a == 0 {
            return Ok(());
        }
        let mut y: Square = [[0.0; MAX_ROWS]; MAX_ROWS];
        for (r, yr) in y.iter_mut().enumerate().take(a) {
            let i = self.rows[slots[r]];
            for (s, v) in yr.iter_mut().enumerate().take(f) {
                *v = self.column(self.free[s])[i];
            }
            cholesky_solve(normal, f, yr);
        }
        let mut schur: Square = [[0.0; MAX_ROWS]; MAX_ROWS];
        let mut rhs = [0.0; MAX_ROWS];
        for r in 0..a {
            let i = self.rows[slots[r]];
            let bound = if self.row_side[i] == Side::Upper {
                self.row_hi[i]
            } else {
                self.row_lo[i]
            };
            let mut cx = 0.0;
            for s in 0..f {
                let c = self.column(self.free[s])[i];
                cx += c * x[s];
                for q in 0..=r {
                    schur[r][q] += c * y[q][s];
                }
            }
            rhs[r] = cx - (bound - fixed[i]);
        }
        cholesky_pivot(&mut schur, a).map_err(|r| slots[r])?;
        cholesky_solve(&schur, a, &mut rhs);
        for r in 0..a {
            for s in 0..f {
                x[s] -= y[r][s] * rhs[r];
            }
            mu[slots[r]] = rhs[r];
        }
        Ok(())
    }

    /// Every bound and row holds (the final guard; the iterates keep them by construction).
    fn is_feasible(&self) -> bool {
        let bounds = (0..self.n).all(|j| self.u[j] >= 0.0 && self.u[j] <= self.upper[j]);
        let rows = (0..self.m).all(|i| {
            let slack = FEASIBILITY_CHECK * (1.0 + self.row_lo[i].abs().max(self.row_hi[i].abs()));
            self.value[i] >= self.row_lo[i] - slack && self.value[i] <= self.row_hi[i] + slack
        });
        bounds && rows
    }
}

#[derive(Debug, Clone, Copy)]
enum Blocking {
    /// Free slot and the bound it hits.
    Variable(usize, Side),
    /// Row and the bound it hits.
    Row(usize, Side),
}

#[derive(Debug, Clone, Copy)]
enum Leaving {
    /// Slot in the active-row list.
    Row(usize),
    Variable(usize),
}

/// In-place Cholesky `A = L L^T` of the leading k x k block (lower triangle used); false when
/// a pivot is not clearly positive.
fn cholesky(a: &mut Square, k: usize) -> bool {
    cholesky_pivot(a, k).is_ok()
}

/// [`cholesky`], naming the first pivot that is not clearly positive: row `j` is (numerically)
/// a combination of rows `0..j`.
fn cholesky_pivot(a: &mut Square, k: usize) -> Result<(), usize> {
    let largest = (0..k).fold(0.0f64, |m, i| m.max(a[i][i]));
    if largest.is_nan() || largest <= 0.0 {
        return Err(0);
    }
    for j in 0..k {
        let mut d = a[j][j];
        for p in 0..j {
            d -= a[j][p] * a[j][p];
        }
        if d.is_nan() || d <= CHOLESKY_TOLERANCE * largest {
            return Err(j);
        }
        let d = d.sqrt();
        a[j][j] = d;
        for i in j + 1..k {
            let mut s = a[i][j];
            for p in 0..j {
                s -= a[i][p] * a[j][p];
            }
            a[i][j] = s / d;
        }
    }
    Ok(())
}

/// Solves `L L^T x = b` in place with the factor of [`cholesky`].
fn cholesky_solve(l: &Square, k: usize, b: &mut [f64; MAX_ROWS]) {
    for i in 0..k {
        let mut s = b[i];
        for p in 0..i {
            s -= l[i][p] * b[p];
        }
        b[i] = s / l[i][i];
    }
    for i in (0..k).rev() {
        let mut s = b[i];
        for p in i + 1..k {
            s -= l[p][i] * b[p];
        }
        b[i] = s / l[i][i];
    }
}
