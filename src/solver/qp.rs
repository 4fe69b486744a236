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
//!   (`N = B_F^T W B_F`, at most 6 x 6, and its Schur complement for the active rows);
//! - the factorisation is kept, not rebuilt: `N`, its Cholesky factor `L`, `G = L^-1 B_F^T` and
//!   `L^-1 c_F` change only from the slot of the column that joined or left the free set on, so a
//!   subproblem costs one row update, the Schur system `S = Z^T Z` (`Z`: the columns of `G` of
//!   the active rows) and one triangular solve; `B u` over the fixed variables is kept up to
//!   date as they change (and recomputed exactly at the end);
//! - a step towards the subproblem optimum is cut by the ratio test (free bounds, inactive rows)
//!   and the blocking constraint joins the working set, so every iterate is feasible and active
//!   rows hold *exactly* (to rounding, not to an interior-point tolerance);
//! - at a subproblem optimum the multipliers are exact; the most violated one leaves (and the
//!   runner-up of the same pricing too when its column is independent of the free ones, which
//!   saves an iteration per pair while the free set fills up). Freeing a
//!   variable whose column depends on `B_F` is the semidefinite case: along the null direction
//!   `z` (`B z = 0`) the objective is linear and decreasing, so the kernel steps along `z` until a
//!   bound blocks and exchanges the two variables (an exact "zero-curvature" step);
//! - warm start: the previous optimum, clamped into the new box (a thruster switched off drops
//!   to 0) and scaled towards `u = 0` until the new rows hold, is a feasible start with the
//!   previous working set (variables left inside their box by the scaling are held there
//!   *temporarily* and released in either direction by their multipliers; rows still at a bound
//!   stay active). A re-solve after a few bounds changed therefore takes a few pivots, not a
//!   cold restart; a working set that became singular (new matrix) falls back to `u = 0`.
//!
//! The solution is an exact optimum of the QP (finite termination; no regularisation, no
//! proximal iterations). Everything is sized in [`ActiveSetQp::new`]: solves and
//! [`ActiveSetQp::set_matrix`] allocate nothing.
//!
//! A cold solve of a scenario-1 wrench takes some 20 working-set changes of a few thousand
//! instructions each, so branch mispredictions weigh as much as arithmetic: the small dense
//! kernels (factor rows, triangular solves, the Schur system) are compiled per size 0..=6
//! behind one dispatch (constant loop bounds, no loop exits to mispredict), the reduced costs
//! come from the rows of `B` in one pass, and the pricing scan and the ratio test use selects
//! instead of data-dependent branches. None of this changes an operation's result: pivots and
//! outputs are those of the plain loops, bit for bit.

// Dense linear algebra over the free slots indexes several arrays with one loop counter.
#![allow(clippy::needless_range_loop)]

use nalgebra::DMatrix;

/// Variables besides the most violated one freed at once when independent.
const RUNNERS_UP: usize = 1;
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
    /// Held at a value inside its box (a warm start scaled into the new rows); released in
    /// either direction.
    Fixed,
}

/// Calls `$kernel::<K>` for `K = $k` (0..=6): each size is compiled with constant loop bounds
/// (fully unrolled, no loop exits for the branch predictor to miss), at the price of one
/// dispatch per call.
macro_rules! sized {
    ($kernel:ident, $k:expr, $($arg:expr),*) => {
        match $k {
            0 => $kernel::<0>($($arg),*),
            1 => $kernel::<1>($($arg),*),
            2 => $kernel::<2>($($arg),*),
            3 => $kernel::<3>($($arg),*),
            4 => $kernel::<4>($($arg),*),
            5 => $kernel::<5>($($arg),*),
            _ => $kernel::<6>($($arg),*),
        }
    };
}

const _: () = assert!(MAX_ROWS == 6, "sized! dispatches sizes up to six");

/// Inline m x m scratch (m <= 6).
type Square = [[f64; MAX_ROWS]; MAX_ROWS];
/// A column of `B` (or an m-vector), zero-padded to [`MAX_ROWS`] so every product has a fixed
/// length.
type Column = [f64; MAX_ROWS];

fn dot(a: &Column, b: &Column) -> f64 {
    const _: () = assert!(MAX_ROWS == 6, "dot is written out for six rows");
    // Pairwise: three independent products-sums instead of one chain of six.
    (a[0] * b[0] + a[1] * b[1]) + (a[2] * b[2] + a[3] * b[3]) + (a[4] * b[4] + a[5] * b[5])
}

/// `out += s a`.
fn add_scaled(out: &mut Column, s: f64, a: &Column) {
    for (o, &v) in out.iter_mut().zip(a) {
        *o += s * v;
    }
}

/// The active-set QP solver for a fixed matrix shape, weights and linear cost.
#[derive(Debug, Clone)]
pub struct ActiveSetQp {
    m: usize,
    n: usize,
    /// Columns of `B`, zero-padded.
    cols: Vec<Column>,
    /// Columns of `W B` (`W b_j`), zero-padded.
    weighted: Vec<Column>,
    /// The rows of `B` (zero rows past m), so that the reduced costs of all variables are six
    /// passes over contiguous memory.
    rows_of_b: [Vec<f64>; MAX_ROWS],
    /// Scratch of the pricing: reduced costs `d = c + B^T y` of all variables.
    reduced_cost: Vec<f64>,
    weights: Column,
    /// Largest `|B_ij|` of each row (the scale of row directions).
    row_scale: Column,
    cost: Vec<f64>,
    // Data of the current solve.
    target: Column,
    row_lo: Column,
    row_hi: Column,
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
    value: Column,
    /// `B u` over the variables that are not free (kept up to date as they change).
    fixed: Column,
    // Subproblem results.
    x: Column,
    mu: Column,
    /// Active-row slots that depend on the other active rows (multiplier 0).
    redundant: [bool; MAX_ROWS],
    /// `N = B_F^T W B_F` over the free slots, kept up to date as the free set changes.
    normal: Square,
    /// Cholesky factor `L` of `N`; its leading `factored` rows are valid (a column joining or leaving the free set only invalidates the
    /// rows from its slot on).
    factor: Square,
    /// Reciprocals of the diagonal of `factor`.
    inverse_diagonal: Column,
    /// `G = L^-1 B_F^T` (row s: slot s, over the m rows of B) and `L^-1 c_F`, valid with the
    /// factor rows: the subproblem needs no triangular solve but the last one.
    projected: Square,
    projected_cost: Column,
    factored: usize,
    // Warm start: the working set and point of the last optimum.
    warm_valid: bool,
    warm_side: Vec<Side>,
    warm_u: Vec<f64>,
    warm_row_side: [Side; MAX_ROWS],
    max_iterations: usize,
    /// Variables with the next-largest sign violations of the last pricing.
    runners_up: [usize; RUNNERS_UP],
    /// Scratch of the Schur system (`Z` and `S`), kept to avoid clearing it every subproblem.
    scratch_z: Square,
    scratch_schur: Square,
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
            cols: vec![[0.0; MAX_ROWS]; n],
            weighted: vec![[0.0; MAX_ROWS]; n],
            rows_of_b: std::array::from_fn(|_| vec![0.0; n]),
            reduced_cost: vec![0.0; n],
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
            fixed: [0.0; MAX_ROWS],
            x: [0.0; MAX_ROWS],
            mu: [0.0; MAX_ROWS],
            redundant: [false; MAX_ROWS],
            normal: [[0.0; MAX_ROWS]; MAX_ROWS],
            factor: [[0.0; MAX_ROWS]; MAX_ROWS],
            inverse_diagonal: [1.0; MAX_ROWS],
            projected: [[0.0; MAX_ROWS]; MAX_ROWS],
            projected_cost: [0.0; MAX_ROWS],
            factored: 0,
            warm_valid: false,
            warm_side: vec![Side::Lower; n],
            warm_u: vec![0.0; n],
            warm_row_side: [Side::Free; MAX_ROWS],
            max_iterations: 6 * (n + m) + 60,
            runners_up: [usize::MAX; RUNNERS_UP],
            scratch_z: [[0.0; MAX_ROWS]; MAX_ROWS],
            scratch_schur: [[0.0; MAX_ROWS]; MAX_ROWS],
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
                self.cols[j][i] = b[(i, j)];
                self.rows_of_b[i][j] = b[(i, j)];
                self.weighted[j][i] = self.weights[i] * b[(i, j)];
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
        let quadratic: f64 = (0..self.m.min(target.len()))
            .map(|i| 0.5 * self.weights[i] * (value[i] - target[i]).powi(2))
            .sum();
        quadratic + self.cost.iter().zip(u).map(|(c, x)| c * x).sum::<f64>()
    }

    /// The objective at the iterate from its (exact) `B u`.
    fn objective_at_value(&self, target: &[f64]) -> f64 {
        let quadratic: f64 = (0..self.m.min(target.len()))
            .map(|i| 0.5 * self.weights[i] * (self.value[i] - target[i]).powi(2))
            .sum();
        quadratic
            + self
                .cost
                .iter()
                .zip(&self.u)
                .map(|(c, x)| c * x)
                .sum::<f64>()
    }

    /// Solves the QP, warm-started from the last optimum, writing `u` (length n).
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
        let mut result = self.iterate(false).filter(|_| self.verified());
        if result.is_none() && outcome.warm {
            outcome.warm = false;
            self.cold_start();
            result = self.iterate(false).filter(|_| self.verified());
        }
        if result.is_none() {
            // A degenerate cycle or a near-singular working set: once more from u = 0 with the
            // first violated multiplier leaving (Bland's rule) instead of the largest.
            self.cold_start();
            result = self.iterate(true).filter(|_| self.verified());
        }
        match result {
            Some(iterations) => {
                outcome.iterations = iterations;
                outcome.status = QpStatus::Optimal;
                u.copy_from_slice(&self.u);
                outcome.objective = self.objective_at_value(data.target);
                self.warm_side.copy_from_slice(&self.side);
                self.warm_u.copy_from_slice(&self.u);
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

    /// `out = B u`.
    fn multiply(&self, u: &[f64], out: &mut Column) {
        *out = [0.0; MAX_ROWS];
        for (column, &uj) in self.cols.iter().zip(u) {
            if uj != 0.0 {
                add_scaled(out, uj, column);
            }
        }
    }

    /// `value = fixed + B_F u_F`.
    fn refresh_value(&mut self) {
        let mut value = self.fixed;
        for f in 0..self.n_free {
            let j = self.free[f];
            add_scaled(&mut value, self.u[j], &self.cols[j]);
        }
        self.value = value;
    }

    /// `fixed` and `value` recomputed from `u`.
    fn recompute_products(&mut self) {
        let mut fixed = [0.0; MAX_ROWS];
        for j in 0..self.n {
            if self.side[j] != Side::Free && self.u[j] != 0.0 {
                add_scaled(&mut fixed, self.u[j], &self.cols[j]);
            }
        }
        self.fixed = fixed;
        self.refresh_value();
    }

    /// Sets the value of a variable that is not free, keeping `fixed` up to date.
    fn set_fixed_value(&mut self, j: usize, value: f64) {
        let change = value - self.u[j];
        if change != 0.0 {
            add_scaled(&mut self.fixed, change, &self.cols[j]);
        }
        self.u[j] = value;
    }

    /// The exact `B u` of the final iterate and the feasibility check.
    fn verified(&mut self) -> bool {
        let mut value = [0.0; MAX_ROWS];
        self.multiply(&self.u, &mut value);
        self.value = value;
        self.is_feasible()
    }

    /// `u = 0`, every variable at its lower bound, no active rows.
    fn cold_start(&mut self) {
        self.u.fill(0.0);
        self.side.fill(Side::Lower);
        self.row_side = [Side::Free; MAX_ROWS];
        self.n_free = 0;
        self.factored = 0;
        self.n_rows = 0;
        self.value = [0.0; MAX_ROWS];
        self.fixed = [0.0; MAX_ROWS];
    }

    /// Column `j` joins the free set (last slot); `N` gains its row.
    fn push_free(&mut self, j: usize) {
        // Its value stays; its part of B u moves from `fixed` to the free part.
        let value = self.u[j];
        self.set_fixed_value(j, 0.0);
        self.u[j] = value;
        let f = self.n_free;
        self.free[f] = j;
        self.side[j] = Side::Free;
        self.n_free += 1;
        self.fill_normal_row(f);
    }

    /// The free variable in slot `f` leaves the free set; the last slot moves into it.
    fn remove_free(&mut self, f: usize) {
        let last = self.n_free - 1;
        if f != last {
            self.free[f] = self.free[last];
            let moved = self.normal[last];
            for s in 0..last {
                if s != f {
                    self.normal[f][s] = moved[s];
                    self.normal[s][f] = moved[s];
                }
            }
            self.normal[f][f] = moved[last];
        }
        self.n_free -= 1;
        self.factored = self.factored.min(f);
    }

    /// Row and column `f` of `N` for the column now in slot `f`.
    fn fill_normal_row(&mut self, f: usize) {
        let bj = self.cols[self.free[f]];
        for s in 0..self.n_free {
            let v = dot(&bj, &self.weighted[self.free[s]]);
            self.normal[f][s] = v;
            self.normal[s][f] = v;
        }
        self.factored = self.factored.min(f);
    }

    /// Completes the Cholesky factor of `N` from row `factored` on; false when a pivot is not
    /// clearly positive (the free columns are numerically dependent).
    fn factorize(&mut self) -> bool {
        let k = self.n_free;
        if self.factored == k {
            return true;
        }
        let largest = (0..k).fold(0.0f64, |m, i| m.max(self.normal[i][i]));
        if k > 0 && (largest.is_nan() || largest <= 0.0) {
            return false;
        }
        for j in self.factored..k {
            let column = self.free[j];
            let row = FactorRow {
                normal: &self.normal[j],
                column: &self.cols[column],
                cost: self.cost[column],
                largest,
            };
            let factor = Factor {
                l: &mut self.factor,
                inverse_diagonal: &mut self.inverse_diagonal,
                projected: &mut self.projected,
                projected_cost: &mut self.projected_cost,
            };
            if !sized!(factor_row, j, row, factor) {
                self.factored = j;
                return false;
            }
        }
        self.factored = k;
        true
    }

    /// The previous optimum on the new data (thrust clamped into the new bounds, then scaled
    /// towards `u = 0` until the rows hold) with its working set as far as it still applies;
    /// false when it cannot be used.
    fn warm_start(&mut self) -> bool {
        self.n_free = 0;
        self.factored = 0;
        self.n_rows = 0;
        for j in 0..self.n {
            let hi = self.upper[j];
            let previous = self.warm_u[j].clamp(0.0, hi);
            let (side, value) = match self.warm_side[j] {
                _ if hi == 0.0 => (Side::Lower, 0.0),
                Side::Lower => (Side::Lower, 0.0),
                Side::Upper => (Side::Upper, hi),
                Side::Free if self.n_free < self.m => {
                    self.free[self.n_free] = j;
                    self.n_free += 1;
                    (Side::Free, previous)
                }
                Side::Free => return false,
                Side::Fixed => (Side::Fixed, previous),
            };
            self.side[j] = side;
            self.u[j] = value;
        }
        for f in 0..self.n_free {
            self.fill_normal_row(f);
        }
        self.recompute_products();
        // Largest s in [0, 1] with row_lo <= s B u <= row_hi (u = 0 is feasible).
        let mut scale = 1.0f64;
        let mut limiting = None;
        for i in 0..self.m {
            let v = self.value[i];
            let (bound, side) = if v > self.row_hi[i] {
                (self.row_hi[i], Side::Upper)
            } else if v < self.row_lo[i] {
                (self.row_lo[i], Side::Lower)
            } else {
                continue;
            };
            if bound / v < scale {
                scale = bound / v;
                limiting = Some((i, side));
            }
        }
        if scale < 1.0 {
            for j in 0..self.n {
                self.u[j] *= scale;
                if self.side[j] == Side::Upper {
                    self.side[j] = Side::Fixed;
                }
            }
        }
        for j in 0..self.n {
            if self.side[j] == Side::Fixed {
                if self.u[j] <= 0.0 {
                    (self.u[j], self.side[j]) = (0.0, Side::Lower);
                } else if self.u[j] >= self.upper[j] {
                    (self.u[j], self.side[j]) = (self.upper[j], Side::Upper);
                }
            }
        }
        self.recompute_products();
        self.row_side = [Side::Free; MAX_ROWS];
        if let Some((i, side)) = limiting {
            self.activate_row(i, side);
        }
        for i in 0..self.m {
            let side = self.warm_row_side[i];
            if side != Side::Free && self.row_side[i] == Side::Free && self.at_row_bound(i, side) {
                self.activate_row(i, side);
            }
        }
        true
    }

    /// Row `i` joins the working set at its bound `side` (while there are fewer active rows
    /// than free variables; more would be dependent).
    fn activate_row(&mut self, i: usize, side: Side) {
        if self.n_rows < self.n_free {
            self.row_side[i] = side;
            self.rows[self.n_rows] = i;
            self.n_rows += 1;
        }
    }

    /// Row `i` of the iterate is at its bound `side` (to rounding).
    fn at_row_bound(&self, i: usize, side: Side) -> bool {
        let bound = if side == Side::Upper {
            self.row_hi[i]
        } else {
            self.row_lo[i]
        };
        let slack =
            ROW_DIRECTION_TOLERANCE * (1.0 + self.row_lo[i].abs().max(self.row_hi[i].abs()));
        (self.value[i] - bound).abs() <= slack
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
                Some(Leaving::Variable(j, sigma)) => {
                    let before = self.n_free;
                    if !self.free_variable(j, sigma) {
                        return None;
                    }
                    if self.n_free > before && !bland {
                        self.free_runners_up();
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
        let blocking = if step_norm <= NEGLIGIBLE_STEP * size {
            // Already at the subproblem optimum (up to rounding).
            None
        } else {
            let mut row_step = [0.0; MAX_ROWS];
            for f in 0..self.n_free {
                add_scaled(&mut row_step, direction[f], &self.cols[self.free[f]]);
            }
            let (alpha, blocking) = self.ratio_test(&direction, step_norm, &row_step);
            if blocking.is_some() {
                for f in 0..self.n_free {
                    let j = self.free[f];
                    self.u[j] = (self.u[j] + alpha * direction[f]).clamp(0.0, self.upper[j]);
                }
            }
            blocking
        };
        match blocking {
            None => {
                for f in 0..self.n_free {
                    let j = self.free[f];
                    self.u[j] = self.x[f].clamp(0.0, self.upper[j]);
                }
                self.refresh_value();
                false
            }
            Some(Blocking::Variable(f, side)) => {
                self.fix_free(f, side);
                true
            }
            Some(Blocking::Row(i, side)) => {
                self.refresh_value();
                self.row_side[i] = side;
                self.rows[self.n_rows] = i;
                self.n_rows += 1;
                true
            }
        }
    }

    /// Largest step in `[0, 1]` along `direction` (free variables) and `row_step` (`B p`).
    /// Components negligible against the step do not block; among the constraints that block
    /// within [`TIE_TOLERANCE`] of the shortest step, the one with the largest relative pivot
    /// joins (the well-conditioned choice at degenerate points).
    fn ratio_test(
        &self,
        direction: &Column,
        step_norm: f64,
        row_step: &Column,
    ) -> (f64, Option<Blocking>) {
        // Candidates: limit, relative pivot, what blocks (in small separate arrays).
        let mut limits = [0.0; 2 * MAX_ROWS];
        let mut pivots = [0.0; 2 * MAX_ROWS];
        let mut blocks = [(0u8, Side::Lower); 2 * MAX_ROWS];
        // Every candidate is written and kept only when it blocks (count advances by 0 or 1):
        // selects instead of data-dependent branches.
        let mut count = 0;
        let mut shortest = 1.0f64;
        for f in 0..self.n_free {
            let (j, d) = (self.free[f], direction[f]);
            let (u, hi) = (self.u[j], self.upper[j]);
            let (room, side) = if d < 0.0 {
                (-u, Side::Lower)
            } else {
                (hi - u, Side::Upper)
            };
            let limit = room / d;
            let blocks_here = d.abs() > VARIABLE_DIRECTION_TOLERANCE * step_norm && limit < 1.0;
            let clamped = limit.max(0.0);
            limits[count] = clamped;
            pivots[count] = d.abs() / step_norm;
            blocks[count] = (f as u8, side);
            count += usize::from(blocks_here);
            shortest = if blocks_here && clamped < shortest {
                clamped
            } else {
                shortest
            };
        }
        for i in 0..self.m {
            let scale = self.row_scale[i];
            let d = row_step[i];
            let (room, side) = if d > 0.0 {
                (self.row_hi[i] - self.value[i], Side::Upper)
            } else {
                (self.row_lo[i] - self.value[i], Side::Lower)
            };
            let limit = room / d;
            let blocks_here = self.row_side[i] == Side::Free
                && d.abs() > ROW_DIRECTION_TOLERANCE * step_norm * scale
                && limit < 1.0;
            let clamped = limit.max(0.0);
            limits[count] = clamped;
            pivots[count] = d.abs() / (step_norm * scale);
            blocks[count] = ((MAX_ROWS + i) as u8, side);
            count += usize::from(blocks_here);
            shortest = if blocks_here && clamped < shortest {
                clamped
            } else {
                shortest
            };
        }
        if shortest >= 1.0 {
            return (1.0, None);
        }
        let reach = shortest + TIE_TOLERANCE * (1.0 + shortest);
        let mut chosen = usize::MAX;
        let mut best_pivot = f64::NEG_INFINITY;
        for c in 0..count {
            let better = limits[c] <= reach && (chosen == usize::MAX || best_pivot < pivots[c]);
            chosen = if better { c } else { chosen };
            best_pivot = if better { pivots[c] } else { best_pivot };
        }
        match (chosen != usize::MAX).then_some(chosen) {
            Some(c) => {
                let (index, side) = (usize::from(blocks[c].0), blocks[c].1);
                let blocking = if index < MAX_ROWS {
                    Blocking::Variable(index, side)
                } else {
                    Blocking::Row(index - MAX_ROWS, side)
                };
                (limits[c].min(1.0), Some(blocking))
            }
            None => (1.0, None),
        }
    }

    /// Fixes the free variable in slot `f` at its bound `side`.
    fn fix_free(&mut self, f: usize, side: Side) {
        let j = self.free[f];
        let bound = if side == Side::Upper {
            self.upper[j]
        } else {
            0.0
        };
        self.u[j] = 0.0;
        self.set_fixed_value(j, bound);
        self.side[j] = side;
        self.remove_free(f);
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
    /// tolerance. Requires the subproblem solution (`mu`) of the current iterate. The reduced
    /// cost of a fixed variable is `d_j = c_j + b_j^T y` with `y = W (B u - t) + C^T mu`.
    fn most_violated_multiplier(&mut self, bland: bool) -> Option<Leaving> {
        self.runners_up = [usize::MAX; RUNNERS_UP];
        let mut y = [0.0; MAX_ROWS];
        for i in 0..self.m {
            y[i] = self.weights[i] * (self.value[i] - self.target[i]);
        }
        for r in 0..self.n_rows {
            y[self.rows[r]] += self.mu[r];
        }
        // sigma: the direction in which releasing a bound lowers the objective (d < 0: up).
        let sigma = |d: f64| if d < 0.0 { 1.0 } else { -1.0 };
        self.price_all(&y);
        if bland {
            if let Some(j) = self.first_violated_variable() {
                return Some(Leaving::Variable(j, sigma(self.reduced_cost[j])));
            }
        }
        let (mut worst, leader, mut scale) = self.most_violated_variable();
        let mut leaving = (leader != usize::MAX)
            .then(|| Leaving::Variable(leader, sigma(self.reduced_cost[leader])));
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

    /// The variable with the largest sign violation of its reduced cost (`usize::MAX` if none is
    /// positive), that violation and the largest reduced cost in magnitude (over the variables
    /// that are not free and can move); the variables that led before it are the runners-up.
    fn most_violated_variable(&mut self) -> (f64, usize, f64) {
        const _: () = assert!(RUNNERS_UP == 1, "the scan tracks one runner-up");
        let (mut worst, mut leader, mut runner, mut scale) = (0.0, usize::MAX, usize::MAX, 0.0f64);
        let n = self.n;
        let (sides, upper, reduced) = (&self.side[..n], &self.upper[..n], &self.reduced_cost[..n]);
        for j in 0..n {
            // Selects only (no data-dependent branches, which a CPU mispredicts on such a short
            // scan): variables that cannot move count as 0.
            let (d, side) = (reduced[j], sides[j]);
            let movable = side != Side::Free && upper[j] != 0.0;
            let magnitude = if movable { d.abs() } else { 0.0 };
            let signed = if side == Side::Upper { d } else { -d };
            let violation = if side == Side::Fixed {
                magnitude
            } else if movable {
                signed
            } else {
                0.0
            };
            scale = if magnitude > scale { magnitude } else { scale };
            let leads = violation > worst;
            runner = if leads { leader } else { runner };
            leader = if leads { j } else { leader };
            worst = if leads { violation } else { worst };
        }
        self.runners_up = [runner];
        (worst, leader, scale)
    }

    /// Bland's rule: the first variable whose reduced cost violates its sign clearly.
    fn first_violated_variable(&self) -> Option<usize> {
        (0..self.n).find(|&j| {
            let d = self.reduced_cost[j];
            let violation = match self.side[j] {
                Side::Lower => -d,
                Side::Upper => d,
                Side::Fixed => d.abs(),
                Side::Free => return false,
            };
            self.upper[j] != 0.0 && violation > DUAL_TOLERANCE * (1.0 + d.abs()) * 1e3
        })
    }

    /// `reduced_cost = c + B^T y` for every variable, summed in the order of [`dot`] (so each
    /// entry is bit-identical to `c_j + dot(b_j, y)`).
    fn price_all(&mut self, y: &Column) {
        let [r0, r1, r2, r3, r4, r5] = &self.rows_of_b;
        let n = self.n;
        let (r0, r1, r2, r3, r4, r5) = (&r0[..n], &r1[..n], &r2[..n], &r3[..n], &r4[..n], &r5[..n]);
        let (cost, out) = (&self.cost[..n], &mut self.reduced_cost[..n]);
        for j in 0..n {
            out[j] = cost[j]
                + ((r0[j] * y[0] + r1[j] * y[1])
                    + (r2[j] * y[2] + r3[j] * y[3])
                    + (r4[j] * y[4] + r5[j] * y[5]));
        }
    }

    /// Frees the runners-up of the last pricing whose columns are independent of the free ones
    /// (their multipliers at the current point have the wrong sign too).
    fn free_runners_up(&mut self) {
        for k in 0..RUNNERS_UP {
            let j = self.runners_up[k];
            if j == usize::MAX || self.n_free >= self.m || self.side[j] == Side::Free {
                continue;
            }
            if self.dependence_on_free(j).is_none() {
                self.push_free(j);
            }
        }
    }

    /// Releases the bound of variable `j` in direction `sigma` (+1: up, -1: down; its
    /// multiplier has the wrong sign). When its column is independent of the free ones it
    /// simply becomes free; otherwise the objective is linear along the null direction and the
    /// exchange step is taken. False on numerical failure.
    fn free_variable(&mut self, j: usize, sigma: f64) -> bool {
        let Some(w) = self.dependence_on_free(j) else {
            self.push_free(j);
            return true;
        };
        let Some(w) = w else {
            return false;
        };
        // z_j = sigma, z_F = -sigma w: B z = 0, the objective falls linearly along z.
        let own_limit = if sigma > 0.0 {
            self.upper[j] - self.u[j]
        } else {
            self.u[j]
        };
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
                self.set_fixed_value(j, if sigma > 0.0 { self.upper[j] } else { 0.0 });
            }
            Some((f, side)) => {
                let released = self.u[j];
                self.set_fixed_value(j, 0.0);
                self.u[j] = (released + sigma * alpha).clamp(0.0, self.upper[j]);
                let i = self.free[f];
                let bound = if side == Side::Upper {
                    self.upper[i]
                } else {
                    0.0
                };
                self.u[i] = 0.0;
                self.set_fixed_value(i, bound);
                self.side[i] = side;
                self.side[j] = Side::Free;
                self.free[f] = j;
                self.fill_normal_row(f);
            }
        }
        self.refresh_value();
        true
    }

    /// None when column `j` is independent of the free columns, else Some(w) with `B_F w = b_j`
    /// (Some(None) is kept for a failed factorisation). Uses the factor of the last subproblem,
    /// whose free set is the current one.
    fn dependence_on_free(&mut self, j: usize) -> Option<Option<Column>> {
        let f = self.n_free;
        if f == 0 {
            return None;
        }
        if self.factored < f && !self.factorize() {
            return Some(None);
        }
        let bj = self.cols[j];
        let wbj = self.weighted[j];
        // w = N^-1 B_F^T W b_j = L^-T (G W b_j).
        let mut rhs = [0.0; MAX_ROWS];
        for a in 0..f {
            rhs[a] = dot(&self.projected[a], &wbj);
        }
        backward(&self.factor, &self.inverse_diagonal, f, &mut rhs);
        let mut fitted = [0.0; MAX_ROWS];
        for a in 0..f {
            add_scaled(&mut fitted, rhs[a], &self.cols[self.free[a]]);
        }
        let mut residual_norm = 0.0;
        let mut column_norm = 0.0;
        for i in 0..self.m {
            residual_norm += self.weights[i] * (bj[i] - fitted[i]).powi(2);
            column_norm += wbj[i] * bj[i];
        }
        let dependent = f >= self.m
            || residual_norm.sqrt() <= DEPENDENCE_TOLERANCE * column_norm.sqrt().max(f64::MIN);
        dependent.then_some(Some(rhs))
    }

    /// Solves the equality subproblem of the working set into `x` (free values) and `mu` (row
    /// multipliers); false when a factorisation fails.
    fn solve_subproblem(&mut self) -> bool {
        let f = self.n_free;
        self.mu = [0.0; MAX_ROWS];
        self.redundant = [false; MAX_ROWS];
        if f == 0 {
            // Active rows without free variables hold with the fixed ones (multiplier 0).
            self.redundant = [true; MAX_ROWS];
            return true;
        }
        if !self.factorize() {
            return false;
        }
        // q = L^-1 h with h = -(B_F^T W (fixed - t) + c_F), so q = -(G W (fixed - t) + L^-1 c_F)
        // and x0 = N^-1 h = L^-T q.
        let mut offset = [0.0; MAX_ROWS];
        for i in 0..self.m {
            offset[i] = self.weights[i] * (self.fixed[i] - self.target[i]);
        }
        // All six slots (constant bounds), the ones past f set to 0.
        let mut q = [0.0; MAX_ROWS];
        for s in 0..MAX_ROWS {
            let value = -(dot(&self.projected[s], &offset) + self.projected_cost[s]);
            q[s] = if s < f { value } else { 0.0 };
        }
        let mut x = [0.0; MAX_ROWS];
        let mut mu = [0.0; MAX_ROWS];
        loop {
            match self.apply_active_rows(&q, &mut x, &mut mu) {
                Ok(()) => break,
                // A row that depends on the others (a degenerate point) holds with them: it
                // stays in the working set with multiplier 0, outside the Schur system.
                Err(slot) => self.redundant[slot] = true,
            }
        }
        let a = self.n_rows;
        self.x = x;
        self.mu = mu;
        x[..f].iter().all(|v| v.is_finite()) && mu[..a].iter().all(|v| v.is_finite())
    }

    /// The subproblem optimum with the active rows `C x = d`: `Z = L^-1 C^T`, `S = Z^T Z`
    /// (`= C N^-1 C^T`), `mu = S^-1 (Z^T q - d)`, `x = L^-T (q - Z mu)`. Err(slot) names an
    /// active row that depends on the others.
    fn apply_active_rows(
        &mut self,
        q: &Column,
        x: &mut Column,
        mu: &mut Column,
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
        *mu = [0.0; MAX_ROWS];
        *x = *q;
        if a > 0 {
            // Z = L^-1 C^T: the columns of G of the active rows (scratch rows, zero past f),
            // and the row bounds relative to the fixed part.
            let z = &mut self.scratch_z;
            let mut shift = [0.0; MAX_ROWS];
            for r in 0..a {
                let i = self.rows[slots[r]];
                for s in 0..MAX_ROWS {
                    z[r][s] = if s < f { self.projected[s][i] } else { 0.0 };
                }
                let bound = if self.row_side[i] == Side::Upper {
                    self.row_hi[i]
                } else {
                    self.row_lo[i]
                };
                shift[r] = bound - self.fixed[i];
            }
            let schur = &mut self.scratch_schur;
            let mut rhs = [0.0; MAX_ROWS];
            sized!(
                schur_solve,
                a,
                &self.scratch_z,
                q,
                &shift,
                schur,
                &mut rhs,
                x
            )
            .map_err(|r| slots[r])?;
            for r in 0..a {
                mu[slots[r]] = rhs[r];
            }
        }
        backward(&self.factor, &self.inverse_diagonal, f, x);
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
    /// Variable and the direction (+1 up, -1 down) in which it is released.
    Variable(usize, f64),
}

/// In-place Cholesky `A = L L^T` of the leading K x K block (lower triangle used), naming the
/// first pivot that is not clearly positive: row `j` is (numerically) a combination of rows
/// `0..j`.
fn cholesky_pivot_sized<const K: usize>(
    a: &mut Square,
    inverse_diagonal: &mut Column,
) -> Result<(), usize> {
    let largest = (0..K).fold(0.0f64, |m, i| m.max(a[i][i]));
    if largest.is_nan() || largest <= 0.0 {
        return Err(0);
    }
    for j in 0..K {
        let mut d = a[j][j];
        for p in 0..j {
            d -= a[j][p] * a[j][p];
        }
        if d.is_nan() || d <= CHOLESKY_TOLERANCE * largest {
            return Err(j);
        }
        let d = d.sqrt();
        a[j][j] = d;
        let inverse = 1.0 / d;
        inverse_diagonal[j] = inverse;
        for i in j + 1..K {
            let mut s = a[i][j];
            for p in 0..j {
                s -= a[i][p] * a[j][p];
            }
            a[i][j] = s * inverse;
        }
    }
    Ok(())
}

/// Solves `L^T z = b` in place for the leading k x k block of a Cholesky factor `L`, given the
/// reciprocals of its diagonal (entries of `b` past k are left alone).
fn backward(l: &Square, inverse_diagonal: &Column, k: usize, b: &mut Column) {
    sized!(backward_sized, k, l, inverse_diagonal, b)
}

fn backward_sized<const K: usize>(l: &Square, inverse_diagonal: &Column, b: &mut Column) {
    for i in (0..K).rev() {
        let mut s = b[i];
        for p in i + 1..K {
            s -= l[p][i] * b[p];
        }
        b[i] = s * inverse_diagonal[i];
    }
}

/// Solves `L L^T x = b` in place (leading K x K block) with the factor of
/// [`cholesky_pivot_sized`] and the reciprocals of its diagonal.
fn cholesky_solve_sized<const K: usize>(l: &Square, inverse_diagonal: &Column, b: &mut Column) {
    for i in 0..K {
        let mut s = b[i];
        for p in 0..i {
            s -= l[i][p] * b[p];
        }
        b[i] = s * inverse_diagonal[i];
    }
    backward_sized::<K>(l, inverse_diagonal, b);
}

/// The data of row `J` of the factorisation: row `J` of `N`, the column of `B` and the cost of
/// the variable in slot `J`, and the largest diagonal entry of `N` (the pivot scale).
struct FactorRow<'a> {
    normal: &'a Column,
    column: &'a Column,
    cost: f64,
    largest: f64,
}

/// The factorisation kept by the kernel: `L`, the reciprocals of its diagonal, `G = L^-1 B_F^T`
/// and `L^-1 c_F` (rows `0..J` valid when row `J` is computed).
struct Factor<'a> {
    l: &'a mut Square,
    inverse_diagonal: &'a mut Column,
    projected: &'a mut Square,
    projected_cost: &'a mut Column,
}

/// Row `J` of `L` (from row `J` of `N` and rows `0..J` of `L`), of `G` and of `L^-1 c_F`; false
/// when the pivot is not clearly positive.
fn factor_row<const J: usize>(row: FactorRow<'_>, factor: Factor<'_>) -> bool {
    let a = factor.l;
    for q in 0..J {
        let mut s = row.normal[q];
        for p in 0..q {
            s -= a[J][p] * a[q][p];
        }
        a[J][q] = s * factor.inverse_diagonal[q];
    }
    let mut d = row.normal[J];
    for p in 0..J {
        d -= a[J][p] * a[J][p];
    }
    if d.is_nan() || d <= CHOLESKY_TOLERANCE * row.largest {
        return false;
    }
    a[J][J] = d.sqrt();
    let inverse = 1.0 / a[J][J];
    factor.inverse_diagonal[J] = inverse;
    // Row J of L G = B_F^T and of L g = c_F.
    let mut g = *row.column;
    let mut gc = row.cost;
    for p in 0..J {
        add_scaled(&mut g, -a[J][p], &factor.projected[p]);
        gc -= a[J][p] * factor.projected_cost[p];
    }
    for v in g.iter_mut() {
        *v *= inverse;
    }
    factor.projected[J] = g;
    factor.projected_cost[J] = gc * inverse;
    true
}

/// The multipliers of the `A` active rows: `S = Z^T Z` (lower triangle), `rhs = Z^T q - shift`,
/// `rhs <- S^-1 rhs`, then `x -= Z rhs`. Err(r): active row `r` depends on the others.
fn schur_solve<const A: usize>(
    z: &Square,
    q: &Column,
    shift: &Column,
    schur: &mut Square,
    rhs: &mut Column,
    x: &mut Column,
) -> Result<(), usize> {
    for r in 0..A {
        for p in 0..=r {
            schur[r][p] = dot(&z[r], &z[p]);
        }
        rhs[r] = dot(&z[r], q) - shift[r];
    }
    let mut inverse_pivot = [0.0; MAX_ROWS];
    cholesky_pivot_sized::<A>(schur, &mut inverse_pivot)?;
    cholesky_solve_sized::<A>(schur, &inverse_pivot, rhs);
    for r in 0..A {
        add_scaled(x, -rhs[r], &z[r]);
    }
    Ok(())
}
