//! Dense bounded dual simplex with warm starts: the [`LpSolver`] of the LP and MILP allocators.
//!
//! Solves `min c^T x  s.t.  A x = b,  lo <= x <= hi` (finite bounds, m <= 6 rows in the TMF) and
//! returns a vertex (basic) solution, the duals `y = c_B^T B^-1` of its basis and the basis itself.
//! LP1 (eq. 2.12), the MILP node relaxations (eqs. 2.14-2.33, with the MILP3 slack columns of
//! eq. 2.19) and the analysis LPs all have this form. A vertex matters: the LP1 polytope of a
//! redundant layout is highly degenerate and only a basic solution is as sparse as the thesis'
//! simplex results (Table 2.10).
//!
//! Why the dual simplex: with every variable boxed, *any* basis is made dual feasible by putting
//! each nonbasic variable at the bound its reduced cost points to. So there is no phase I, and a
//! solve can start from whatever basis the caller has: the previous control tick's (the wrench
//! `b` changed a little) or the parent node's in branch-and-bound (a few bounds and costs
//! changed). Only primal infeasibilities are left to remove, usually by a handful of pivots.
//!
//! Method (the textbook bounded dual simplex, see Koberstein, *The dual simplex method,
//! techniques for a fast and stable implementation*, 2005):
//! - variables `0..n` are the problem's columns, `n..n+m` one logical per row (column `e_i`, fixed
//!   at 0). The all-logical basis `B = I` is the cold start; a logical that stays basic (at 0) is
//!   how redundant rows are handled;
//! - leaving row: the largest primal infeasibility relative to the exact dual steepest-edge weight
//!   `|e_r^T B^-1|^2` (cheap for m <= 6);
//! - entering column: the bound-flipping ratio test (Harris' two passes with tolerance): boxed
//!   candidates whose breakpoints the dual step passes flip to their other bound as long as the
//!   leaving row stays infeasible, then the candidate with the largest `|alpha|` among the near
//!   ties enters;
//! - primal infeasibility is proven by a Farkas row: when every nonbasic variable pushed to the
//!   helpful bound still leaves `x_p` outside its bounds, no feasible point exists;
//! - the m x m basis inverse is kept explicitly, updated by one eta row operation per pivot and
//!   refactorised (Gauss-Jordan with partial pivoting) every `REFACTOR_INTERVAL` pivots and
//!   whenever the updated reduced costs or the final residual look doubtful, which also
//!   recomputes `x_B`, `y` and the reduced costs;
//! - after `DEGENERATE_STREAK_FOR_BLAND` dual-degenerate pivots in a row, Bland's rule (smallest
//!   index leaves, smallest index among the ratio ties enters, no flips) until a step makes
//!   progress, which rules out cycling.
//!
//! Speed (a cold LP1 of a 6 x 24 layout takes about ten pivots, a warm one usually none): the
//! kernel is compiled for exactly six rows (LP1) and twelve (the MILP node LPs: six wrench rows
//! and six row cuts), loops over rows unrolled and no bounds checks in the m x m algebra, and
//! once for any row count; the basis inverse is saved with the basis it belongs to (stamped with
//! the identity of the matrix), so that a branch-and-bound child started from its parent's basis
//! after other nodes were solved needs no refactorisation; the matrix is kept as a copy in both
//! column and row order, so that the pivot row `rho^T A` is a sum of the rows `rho_i A_i` with
//! `rho_i != 0` (vectorised over the columns, and only one row at the start of a cold solve).
//! Every sum is taken in the same order as in a straightforward implementation, so the pivot
//! sequence, and with it the vertex chosen among the many optima of a degenerate LP1, does not
//! depend on these measures. A changed matrix is recognised by comparing the copy with the
//! problem's matrix, unless the caller promised it unchanged ([`LpSolver::matrix_unchanged`]).
//!
//! Per pivot: the pivot row is summed over groups of up to six rows with `rho_i != 0` in one pass
//! over the columns (each column's sum kept in a register, the rows in order); the ratio test
//! reads a per-column `direction` (+1 at the lower bound, -1 at the upper, 0 basic or fixed), so
//! that a column is eligible by the sign of `alpha_rj * direction_j`, tested four columns at a
//! time; the logicals' reduced costs and pivot-row entries, never read, are not updated, nor are
//! the basic columns' entries zeroed; the eta update of `B^-1` and the pivot column `B^-1 a_q`
//! run vectorised for the specialised row counts. None of this changes a rounding.
//!
//! All workspace is sized in [`DualSimplex::new`]; a solve allocates only for problems larger than
//! that. [`crate::solver::simplex::Simplex`] (the previous primal kernel) is its test oracle.

use super::{Basis, LpOutcome, LpProblem, LpSolver, LpStatus};

/// Entries of a pivot row below this are not used as pivots.
const PIVOT_TOLERANCE: f64 = 1e-9;
/// Primal feasibility tolerance, relative to `1 + max |b|`.
const PRIMAL_TOLERANCE: f64 = 1e-9;
/// Dual feasibility (reduced cost) tolerance, relative to `1 + max |c|`.
const DUAL_TOLERANCE: f64 = 1e-9;
/// Dual steps below this count as degenerate.
const DEGENERATE_STEP: f64 = 1e-12;
/// Consecutive degenerate pivots after which Bland's rule takes over.
const DEGENERATE_STREAK_FOR_BLAND: usize = 30;
/// Pivots between two refactorisations of the basis inverse.
const REFACTOR_INTERVAL: usize = 24;
/// Smallest pivot accepted when refactorising (otherwise the basis counts as singular).
const SINGULAR_PIVOT: f64 = 1e-11;
/// Relative disagreement between the pivot computed from the row and from the column beyond
/// which the basis inverse is refactorised before the pivot is retried.
const PIVOT_AGREEMENT: f64 = 1e-7;
/// Rounds of "refactorise, repair dual infeasibilities" at an apparent optimum before giving up.
const MAX_CLEANUPS: usize = 4;
/// The row count with a kernel of its own (the six axes of a full 6-DoF layout).
const SPECIALISED_ROWS: usize = 6;
/// Relative margin above the objective limit before a solve stops at it.
const LIMIT_MARGIN: f64 = 1e-9;
/// The MILP node LPs: six wrench rows plus one row cut per wrench row (see `alloc::milp`).
const SPECIALISED_ROWS_WITH_CUTS: usize = 12;

const AT_LOWER: u8 = Basis::AT_LOWER;
const AT_UPPER: u8 = Basis::AT_UPPER;
const BASIC: u8 = Basis::BASIC;

/// A column the dual ratio test may bring into the basis.
#[derive(Debug, Clone, Copy)]
struct Candidate {
    j: usize,
    /// Dual step at which its reduced cost reaches zero.
    ratio: f64,
    /// `|alpha_rj|`.
    magnitude: f64,
    /// `hi_j - lo_j`.
    range: f64,
    /// Harris' relaxed ratio `(|d_j| + tol) / |alpha_rj|`.
    relaxed: f64,
}

/// What the ratio test decided for the leaving row.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Ratio {
    /// Flip the collected candidates, then `q` enters with dual step `step`.
    Enter { q: usize, step: f64 },
    /// Flipping the collected candidates makes the row feasible; no basis change.
    FlipsOnly,
    /// A Farkas row: the problem has no feasible point.
    Infeasible,
    /// No usable pivot (numerical trouble).
    Stalled,
}

/// Dense bounded dual simplex with preallocated workspace and a cached basis factorisation.
///
/// The methods generic over `const M: usize` run with `M` rows, or with the run-time row count
/// when `M == 0`.
#[derive(Debug, Clone)]
pub struct DualSimplex {
    m: usize,
    n: usize,
    max_iterations: Option<usize>,
    /// Row-major basis inverse, m x m; row `i` belongs to `head[i]`.
    binv: Vec<f64>,
    /// Row-major `[B | I]` scratch for refactorisation, m x 2m.
    factor: Vec<f64>,
    /// Column-major copy of the matrix of the last solve (m x n, checked finite).
    matrix: Vec<f64>,
    /// The same matrix row by row: row `i` is `matrix_rows[i * n..(i + 1) * n]`.
    matrix_rows: Vec<f64>,
    /// `matrix` and `matrix_rows` hold the matrix of an m x n problem.
    matrix_shape: Option<(usize, usize)>,
    /// [`LpSolver::matrix_unchanged`] was promised for the next solve.
    matrix_promised_unchanged: bool,
    /// The last solve reached [`DualSimplex::sync_matrix`] and its matrix is in `matrix`.
    matrix_synced: bool,
    /// Process-wide unique identity of the matrix in `matrix` (0: none), stamped on the
    /// factorisations saved into bases so that only the same matrix takes them back.
    matrix_id: u64,
    head: Vec<usize>,
    state: Vec<u8>,
    x: Vec<f64>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    /// `hi - lo` of the structural columns.
    range: Vec<f64>,
    cost: Vec<f64>,
    /// Reduced costs `c_j - y^T a_j` (zero for basic variables when computed; the pivots move
    /// only the structural columns', and those of basic ones are never read).
    d: Vec<f64>,
    y: Vec<f64>,
    /// `rho^T a_j` (`rho` = row `r` of `B^-1`) for every structural `j` (the logicals' entries
    /// are not kept).
    alpha_row: Vec<f64>,
    /// `B^-1 a_q`.
    alpha_col: Vec<f64>,
    /// Per structural column during [`DualSimplex::run`]: `+1` at its lower bound, `-1` at its
    /// upper bound, `0` when basic or fixed (`hi <= lo`). The ratio test's eligibility is then
    /// one sign test of `alpha_rj * direction_j`, and its reduced cost toward the bound is
    /// `d_j * direction_j` (exactly `d_j` or `-d_j`).
    direction: Vec<f64>,
    /// `direction` matches the states (set up at the first ratio test of a run).
    directions_valid: bool,
    /// The cold start set up `direction` for the run that follows it.
    directions_preset: bool,
    residual: Vec<f64>,
    candidates: Vec<Candidate>,
    /// `sum_j |hi_j - lo_j|` over the structural columns of the loaded problem.
    range_sum: f64,
    flips: Vec<usize>,
    /// `binv` is the inverse of the basis `head` of the matrix in `matrix`.
    factor_valid: bool,
    /// `y` and `d` are what [`DualSimplex::compute_duals`] gives for the current `binv`, `head`
    /// and costs (no pivot, refactorisation or cost change since): a warm solve whose basis is
    /// still optimal then skips recomputing them.
    duals_fresh: bool,
    /// No pivot since the nonbasic variables were placed by their fresh reduced costs: the basis
    /// is dual feasible by construction.
    placed_by_fresh_duals: bool,
    pivots_since_refactor: usize,
    iterations: usize,
    tol_primal: f64,
    tol_dual: f64,
    /// The column count of the costs `tol_dual` was computed from (None: not yet computed).
    tol_dual_columns: Option<usize>,
    /// Every cost is finite.
    costs_finite: bool,
    /// The column count of the bounds in `lo`, `hi`, `range` and `range_sum` (None: none yet).
    bounds_columns: Option<usize>,
    /// [`LpSolver::bounds_and_costs_unchanged`] was promised for the next solve.
    bounds_promised_unchanged: bool,
    /// The last solve reached [`DualSimplex::load_problem`]: its bounds and costs are loaded.
    bounds_loaded: bool,
    /// Every bound is finite (with `bounds_columns`).
    bounds_finite: bool,
    /// Some lower bound lies above its upper bound (with `bounds_columns`).
    bounds_crossed: bool,
    has_duals: bool,
    /// `y` is not yet computed for the last optimal solve's basis ([`LpSolver::duals`] does).
    duals_pending: bool,
    /// The last solve ended on a factorised basis worth handing back (optimal or infeasible).
    basis_usable: bool,
    /// [`LpSolver::set_objective_limit`] for the next solve (+inf: none).
    objective_limit: f64,
    /// The dual objective that proved the optimum above the limit (NaN: the last solve did
    /// not stop at the limit).
    bound_above_limit: f64,
    /// The basis row whose `alpha_row` a penalty of the last solve's basis computed (None:
    /// `alpha_row` belongs to no penalty row): the penalties of one basic column for several
    /// pieces share it.
    penalty_row: Option<usize>,
}

/// Entry `row` of column `j` of `[A | I]` (`a` column-major with m rows and n columns).
#[inline(always)]
fn entry(a: &[f64], m: usize, n: usize, row: usize, j: usize) -> f64 {
    if j < n {
        a[j * m + row]
    } else if j - n == row {
        1.0
    } else {
        0.0
    }
}

/// True when `a` and `b` hold the same numbers bit for bit (no early exit: vectorisable).
fn same_bits(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .fold(0u64, |acc, (x, y)| acc | (x.to_bits() ^ y.to_bits()))
            == 0
}

/// True when every value is finite: `v * 0` is NaN exactly for an infinite or NaN `v`, and a
/// NaN term makes its sum NaN (four independent sums, no early exit: vectorisable).
fn all_finite(values: &[f64]) -> bool {
    let mut lanes = [0.0f64; 4];
    let chunks = values.chunks_exact(4);
    let rest = chunks.remainder();
    for chunk in chunks {
        for (lane, &v) in lanes.iter_mut().zip(chunk) {
            *lane += v * 0.0;
        }
    }
    for &v in rest {
        lanes[0] += v * 0.0;
    }
    !(lanes[0] + lanes[1] + lanes[2] + lanes[3]).is_nan()
}

/// `sum_k row[k] * v[k]`, summed from the first term on (starting at 0).
#[inline(always)]
fn dot(row: &[f64], v: &[f64]) -> f64 {
    let mut value = 0.0;
    for (a, b) in row.iter().zip(v) {
        value += a * b;
    }
    value
}

/// The `direction` entry of a structural column: `+1` at its lower bound, `-1` at its upper, `0`
/// when basic or fixed (`range <= 0`: the ratio test never picks it).
#[inline(always)]
fn direction_of(state: u8, range: f64) -> f64 {
    // A table lookup and a mask: no branch, so `set_directions` runs straight through.
    let toward = DIRECTION_OF_STATE[usize::from(state & 3)];
    if range > 0.0 {
        toward
    } else {
        0.0
    }
}

/// [`direction_of`] a boxed column by its state (`BASIC` and the unused value 3: zero).
const DIRECTION_OF_STATE: [f64; 4] = {
    let mut table = [0.0; 4];
    table[AT_LOWER as usize] = 1.0;
    table[AT_UPPER as usize] = -1.0;
    table
};

/// The nested `zip` pattern `((value, &a0), &a1), ...` of [`row_group_kernels`].
macro_rules! zip_pattern {
    ($acc:tt ;) => { $acc };
    ($acc:tt ; $a:ident $($rest:ident)*) => { zip_pattern!(($acc, &$a) ; $($rest)*) };
}

/// Kernels for a group of rows: `$assign` sets `out[j] = rows[0][j] c[0] + rows[1][j] c[1] +
/// ...`, `$add` sets `out[j] = out[j] + rows[0][j] c[0] + ...` (both summed left to right).
/// One pass over `out` per group of rows, each column's sum kept in a register.
macro_rules! row_group_kernels {
    ($assign:ident, $add:ident, $first:ident $(, $a:ident: $k:tt)*) => {
        fn $assign(out: &mut [f64], rows: &[&[f64]], c: &[f64]) {
            let columns = out.iter_mut().zip(rows[0]);
            $(let columns = columns.zip(rows[$k]);)*
            for zip_pattern!((value, &$first) ; $($a)*) in columns {
                *value = $first * c[0] $(+ $a * c[$k])*;
            }
        }

        // `out[j] = out[j] + t0 + t1`, not `out[j] += t0 + t1`: the sum runs left to right.
        #[allow(clippy::assign_op_pattern)]
        fn $add(out: &mut [f64], rows: &[&[f64]], c: &[f64]) {
            let columns = out.iter_mut().zip(rows[0]);
            $(let columns = columns.zip(rows[$k]);)*
            for zip_pattern!((value, &$first) ; $($a)*) in columns {
                *value = *value + $first * c[0] $(+ $a * c[$k])*;
            }
        }
    };
}

row_group_kernels!(assign_1_row, add_1_row, a0);
row_group_kernels!(assign_2_rows, add_2_rows, a0, a1: 1);
row_group_kernels!(assign_3_rows, add_3_rows, a0, a1: 1, a2: 2);
row_group_kernels!(assign_4_rows, add_4_rows, a0, a1: 1, a2: 2, a3: 3);
row_group_kernels!(assign_5_rows, add_5_rows, a0, a1: 1, a2: 2, a3: 3, a4: 4);
row_group_kernels!(assign_6_rows, add_6_rows, a0, a1: 1, a2: 2, a3: 3, a4: 4, a5: 5);

/// Rows combined per pass of [`combine_rows`].
const ROW_GROUP: usize = 6;

/// One group of at most [`ROW_GROUP`] rows: assigned (the first group) or added to `out`.
fn combine_row_group(out: &mut [f64], rows: &[&[f64]], c: &[f64], first: bool) {
    match (rows.len(), first) {
        (1, true) => assign_1_row(out, rows, c),
        (2, true) => assign_2_rows(out, rows, c),
        (3, true) => assign_3_rows(out, rows, c),
        (4, true) => assign_4_rows(out, rows, c),
        (5, true) => assign_5_rows(out, rows, c),
        (6, true) => assign_6_rows(out, rows, c),
        (1, false) => add_1_row(out, rows, c),
        (2, false) => add_2_rows(out, rows, c),
        (3, false) => add_3_rows(out, rows, c),
        (4, false) => add_4_rows(out, rows, c),
        (5, false) => add_5_rows(out, rows, c),
        (6, false) => add_6_rows(out, rows, c),
        _ => {}
    }
}

/// `out[j] = sum_i rho_i rows_i[j]` over the rows `i` with `rho_i != 0`, in row order and from
/// the first term on, for the row-major `matrix_rows` (`rho.len()` rows of `out.len()`
/// columns); `-0.0` when every `rho_i` is zero: exactly the sums of `out.fill(-0.0)` followed
/// by `out[j] += rows_i[j] * rho_i` row by row (`-0.0 + t == t`).
fn combine_rows_any(matrix_rows: &[f64], rho: &[f64], out: &mut [f64]) {
    let n = out.len();
    out.fill(-0.0);
    for (&rho_i, row) in rho.iter().zip(matrix_rows.chunks_exact(n.max(1))) {
        if rho_i != 0.0 {
            for (value, &aij) in out.iter_mut().zip(row) {
                *value += aij * rho_i;
            }
        }
    }
}

/// [`combine_rows_any`] for `M` rows (0: any count): the rows with `weights_i != 0` in groups
/// of [`ROW_GROUP`] per pass over `out`.
#[inline(always)]
fn combine_nonzero_rows<const M: usize>(matrix_rows: &[f64], weights: &[f64], out: &mut [f64]) {
    if M == 0 {
        combine_rows_any(matrix_rows, weights, out);
        return;
    }
    let mut active = [0usize; M];
    let mut count = 0;
    for (i, &weight) in weights.iter().enumerate().take(M) {
        if weight != 0.0 {
            active[count] = i;
            count += 1;
        }
    }
    combine_rows(matrix_rows, &active[..count], weights, out);
}

/// [`combine_rows_any`] for the rows `active` (ascending, exactly those with `rho_i != 0`), in
/// groups of [`ROW_GROUP`] rows per pass over `out`.
fn combine_rows(matrix_rows: &[f64], active: &[usize], rho: &[f64], out: &mut [f64]) {
    let n = out.len();
    if active.is_empty() {
        out.fill(-0.0);
    }
    for (g, group) in active.chunks(ROW_GROUP).enumerate() {
        let mut rows: [&[f64]; ROW_GROUP] = [&[]; ROW_GROUP];
        let mut coefficients = [0.0; ROW_GROUP];
        for (k, &i) in group.iter().enumerate() {
            rows[k] = &matrix_rows[i * n..(i + 1) * n];
            coefficients[k] = rho[i];
        }
        combine_row_group(
            out,
            &rows[..group.len()],
            &coefficients[..group.len()],
            g == 0,
        );
    }
}

impl DualSimplex {
    /// A solver whose workspace fits problems up to `max_m` rows and `max_n` variables.
    pub fn new(max_m: usize, max_n: usize) -> DualSimplex {
        let mut solver = DualSimplex {
            m: 0,
            n: 0,
            max_iterations: None,
            binv: Vec::new(),
            factor: Vec::new(),
            matrix: Vec::with_capacity(max_m * max_n),
            matrix_rows: Vec::with_capacity(max_m * max_n),
            matrix_shape: None,
            matrix_id: 0,
            matrix_promised_unchanged: false,
            matrix_synced: false,
            head: Vec::new(),
            state: Vec::new(),
            x: Vec::new(),
            lo: Vec::new(),
            hi: Vec::new(),
            range: Vec::new(),
            cost: Vec::new(),
            d: Vec::new(),
            y: Vec::new(),
            alpha_row: Vec::new(),
            alpha_col: Vec::new(),
            direction: Vec::with_capacity(max_n),
            directions_valid: false,
            directions_preset: false,
            residual: Vec::new(),
            candidates: Vec::with_capacity(max_n + max_m),
            range_sum: 0.0,
            flips: Vec::with_capacity(max_n + max_m),
            factor_valid: false,
            duals_fresh: false,
            placed_by_fresh_duals: false,
            pivots_since_refactor: 0,
            iterations: 0,
            tol_primal: PRIMAL_TOLERANCE,
            tol_dual: DUAL_TOLERANCE,
            tol_dual_columns: None,
            costs_finite: false,
            bounds_columns: None,
            bounds_promised_unchanged: false,
            bounds_loaded: false,
            bounds_finite: false,
            bounds_crossed: false,
            has_duals: false,
            duals_pending: false,
            basis_usable: false,
            objective_limit: f64::INFINITY,
            bound_above_limit: f64::NAN,
            penalty_row: None,
        };
        solver.resize(max_m, max_n);
        solver
    }

    /// Overrides the iteration limit (default `max(500, 20 (n + m))` per solve).
    pub fn with_max_iterations(mut self, limit: usize) -> DualSimplex {
        self.max_iterations = Some(limit);
        self
    }

    /// Pivots (simplex iterations) of the last solve.
    pub fn iterations(&self) -> usize {
        self.iterations
    }

    /// The row count: `M`, or the run-time one for `M == 0`.
    #[inline(always)]
    fn rows<const M: usize>(&self) -> usize {
        if M == 0 {
            self.m
        } else {
            M
        }
    }

    /// Sets the working dimensions; reallocates only when they exceed the capacity.
    fn resize(&mut self, m: usize, n: usize) {
        if (m, n) == (self.m, self.n) && self.state.len() == n + m {
            return;
        }
        if (m, n) != (self.m, self.n) {
            self.factor_valid = false;
            self.duals_fresh = false;
        }
        self.m = m;
        self.n = n;
        self.binv.resize(m * m, 0.0);
        self.factor.resize(2 * m * m, 0.0);
        self.head.resize(m, 0);
        self.state.resize(n + m, AT_LOWER);
        for v in [
            &mut self.x,
            &mut self.lo,
            &mut self.hi,
            &mut self.range,
            &mut self.cost,
            &mut self.d,
            &mut self.alpha_row,
        ] {
            v.resize(n + m, 0.0);
        }
        for v in [&mut self.y, &mut self.alpha_col, &mut self.residual] {
            v.resize(m, 0.0);
        }
    }

    /// Makes `matrix` / `matrix_rows` the problem's matrix. False when a new matrix has a
    /// non-finite entry. A new matrix (other entries or shape) invalidates the factorisation.
    fn sync_matrix(&mut self, p: &LpProblem<'_>, promised_unchanged: bool) -> bool {
        let (m, n) = (p.m(), p.n());
        let a = p.a.as_slice();
        // Debug builds (the test suites) check every promise: a false one gives wrong results.
        debug_assert!(
            !promised_unchanged || self.matrix_shape != Some((m, n)) || same_bits(&self.matrix, a),
            "LpSolver::matrix_unchanged was promised, but the matrix changed"
        );
        if self.matrix_shape == Some((m, n)) && (promised_unchanged || same_bits(&self.matrix, a)) {
            self.matrix_synced = true;
            return true;
        }
        self.matrix_shape = None;
        self.matrix_id = 0;
        self.factor_valid = false;
        self.duals_fresh = false;
        if !all_finite(a) {
            return false;
        }
        self.matrix.clear();
        self.matrix.extend_from_slice(a);
        self.matrix_rows.resize(m * n, 0.0);
        for (j, column) in a.chunks_exact(m.max(1)).enumerate() {
            for (i, &value) in column.iter().enumerate() {
                self.matrix_rows[i * n + j] = value;
            }
        }
        self.matrix_shape = Some((m, n));
        self.matrix_id = next_matrix_id();
        self.matrix_synced = true;
        true
    }

    /// The all-logical basis `B = I` (always nonsingular).
    fn set_logical_basis<const M: usize>(&mut self) {
        let (m, n) = (self.rows::<M>(), self.n);
        self.state[..n].fill(AT_LOWER);
        for i in 0..m {
            self.head[i] = n + i;
            self.state[n + i] = BASIC;
        }
        let binv = &mut self.binv[..m * m];
        binv.fill(0.0);
        for i in 0..m {
            binv[i * m + i] = 1.0;
        }
        self.mark_factored();
    }

    /// [`DualSimplex::compute_duals`] followed by [`DualSimplex::place_nonbasics_and_solve_basics`]
    /// for the all-logical basis of [`DualSimplex::set_logical_basis`] (a cold start), with the
    /// same results bit for bit, plus `direction`: `y = 0` (the logicals cost nothing), so
    /// `d_j = c_j - y^T a_j` is `c_j - (-0.0)` (the empty sum is `-0.0`) for every structural
    /// column, all of them nonbasic at their lower bound until placed; every logical is basic.
    /// Passes without per-column branches, and none at all for what a cold start of the usual
    /// problem (no reduced cost below `-tol`, every lower bound 0) leaves unchanged.
    #[inline(never)]
    fn start_at_logical_basis<const M: usize>(&mut self, a: &[f64], b: &[f64]) {
        let (m, n) = (self.rows::<M>(), self.n);
        let tol = self.tol_dual;
        self.y[..m].fill(0.0);
        let (structural, logical) = self.d[..n + m].split_at_mut(n);
        for (d, &cost) in structural.iter_mut().zip(&self.cost[..n]) {
            *d = cost - (-0.0);
        }
        logical.fill(0.0);
        self.duals_fresh = true;
        self.direction.resize(n, 0.0);
        let (lo, hi, range) = (&self.lo[..n], &self.hi[..n], &self.range[..n]);
        let d = &self.d[..n];
        let (state, x) = (&mut self.state[..n], &mut self.x[..n]);
        let direction = &mut self.direction[..n];
        // No early exit: vectorisable.
        let some_below = d.iter().fold(false, |any, &dj| any | (dj < -tol));
        if some_below {
            // As the placement: at the upper bound exactly when the column is not fixed and
            // its reduced cost is below `-tol` (within the tolerance the current lower bound
            // is kept).
            for j in 0..n {
                let upper = !(hi[j] <= lo[j] || d[j] > tol) && d[j] < -tol;
                state[j] = if upper { AT_UPPER } else { AT_LOWER };
                x[j] = if upper { hi[j] } else { lo[j] };
            }
            for ((toward, &column_state), &column_range) in
                direction.iter_mut().zip(&*state).zip(range)
            {
                *toward = direction_of(column_state, column_range);
            }
        } else {
            // Every column stays at its lower bound (`set_logical_basis` put it there).
            x.copy_from_slice(lo);
            for (toward, &column_range) in direction.iter_mut().zip(range) {
                *toward = if column_range > 0.0 { 1.0 } else { 0.0 };
            }
        }
        self.directions_preset = true;
        let residual = &mut self.residual[..m];
        residual.copy_from_slice(&b[..m]);
        // Columns at zero subtract nothing (skipped as by the placement).
        if x.iter().fold(false, |any, &value| any | (value != 0.0)) {
            for (column, &value) in a.chunks_exact(m.max(1)).zip(&*x) {
                if value != 0.0 {
                    for (r, aij) in residual.iter_mut().zip(column) {
                        *r -= aij * value;
                    }
                }
            }
        }
        let binv = &self.binv[..m * m];
        let x = &mut self.x[..n + m];
        for (i, &p) in self.head[..m].iter().enumerate() {
            x[p] = dot(&binv[i * m..(i + 1) * m], residual);
        }
        // The logicals are basic: nothing to place among them.
        self.placed_by_fresh_duals = true;
    }

    fn mark_factored(&mut self) {
        self.factor_valid = true;
        self.duals_fresh = false;
        self.placed_by_fresh_duals = false;
        self.pivots_since_refactor = 0;
    }

    /// Takes over `basis` when it fits this problem; false otherwise.
    fn load_basis(&mut self, basis: &Basis) -> bool {
        if self.factor_valid && basis.head == self.head && basis.state == self.state {
            // The basis this solver ended on (a consistent one): nothing to check or copy.
            return true;
        }
        let total = self.n + self.m;
        if basis.head.len() != self.m || basis.state.len() != total {
            return false;
        }
        let heads_ok = basis
            .head
            .iter()
            .all(|&j| j < total && basis.state[j] == BASIC);
        let count = basis.state.iter().filter(|&&s| s == BASIC).count();
        if !heads_ok || count != self.m || basis.state.iter().any(|&s| s > BASIC) {
            return false;
        }
        if basis.head != self.head {
            self.factor_valid = false;
            self.duals_fresh = false;
            self.head.copy_from_slice(&basis.head);
            self.take_factor(basis);
        }
        self.state.copy_from_slice(&basis.state);
        true
    }

    /// Takes over the factorisation saved with `basis` when it was computed for this matrix
    /// (then no refactorisation is needed; its age keeps the refactorisation interval).
    fn take_factor(&mut self, basis: &Basis) {
        let mm = self.m * self.m;
        if self.matrix_id == 0 || basis.factor_matrix != self.matrix_id || basis.factor.len() != mm
        {
            return;
        }
        self.binv[..mm].copy_from_slice(&basis.factor);
        self.mark_factored();
        self.pivots_since_refactor = basis.factor_age;
    }

    /// Recomputes `B^-1` from the basic columns (Gauss-Jordan, partial pivoting). False when the
    /// basis is numerically singular.
    fn refactor<const M: usize>(&mut self, a: &[f64]) -> bool {
        if M != 0 {
            return self.refactor_fixed::<M>(a);
        }
        let (m, n) = (self.rows::<M>(), self.n);
        let w = 2 * m;
        let factor = &mut self.factor[..m * w];
        let head = &self.head[..m];
        for i in 0..m {
            for k in 0..m {
                factor[i * w + k] = entry(a, m, n, i, head[k]);
                factor[i * w + m + k] = if i == k { 1.0 } else { 0.0 };
            }
        }
        for col in 0..m {
            let mut pivot_row = col;
            for r in col + 1..m {
                if factor[r * w + col].abs() > factor[pivot_row * w + col].abs() {
                    pivot_row = r;
                }
            }
            let pivot = factor[pivot_row * w + col];
            if pivot.abs() < SINGULAR_PIVOT {
                self.factor_valid = false;
                return false;
            }
            if pivot_row != col {
                for k in 0..w {
                    factor.swap(col * w + k, pivot_row * w + k);
                }
            }
            let inverse = 1.0 / pivot;
            for k in 0..w {
                factor[col * w + k] *= inverse;
            }
            for i in 0..m {
                if i == col {
                    continue;
                }
                let f = factor[i * w + col];
                if f != 0.0 {
                    for k in col..w {
                        factor[i * w + k] -= f * factor[col * w + k];
                    }
                }
            }
        }
        let binv = &mut self.binv[..m * m];
        for i in 0..m {
            binv[i * m..(i + 1) * m].copy_from_slice(&factor[i * w + m..(i + 1) * w]);
        }
        self.mark_factored();
        true
    }

    /// [`DualSimplex::refactor`] for `M > 0` rows: the same Gauss-Jordan elimination, operation
    /// for operation, on local arrays of the exact size (`B` and the identity as two halves of
    /// each row), so that the row operations run unrolled and vectorised without bounds checks.
    // Index loops of constant length over the two halves: unrolled and vectorised.
    #[allow(clippy::needless_range_loop)]
    fn refactor_fixed<const M: usize>(&mut self, a: &[f64]) -> bool {
        let n = self.n;
        let mut left = [[0.0f64; M]; M];
        let mut right = [[0.0f64; M]; M];
        for (k, &j) in self.head[..M].iter().enumerate() {
            if j < n {
                for (row, &value) in left.iter_mut().zip(&a[j * M..(j + 1) * M]) {
                    row[k] = value;
                }
            } else {
                left[j - n][k] = 1.0;
            }
        }
        for (i, row) in right.iter_mut().enumerate() {
            row[i] = 1.0;
        }
        for col in 0..M {
            let mut pivot_row = col;
            for r in col + 1..M {
                if left[r][col].abs() > left[pivot_row][col].abs() {
                    pivot_row = r;
                }
            }
            let pivot = left[pivot_row][col];
            if pivot.abs() < SINGULAR_PIVOT {
                self.factor_valid = false;
                return false;
            }
            if pivot_row != col {
                left.swap(col, pivot_row);
                right.swap(col, pivot_row);
            }
            let inverse = 1.0 / pivot;
            for k in 0..M {
                left[col][k] *= inverse;
                right[col][k] *= inverse;
            }
            // Whole rows: the entries left of `col` in `left` are never read again (every later
            // step reads only columns from its own on), so updating them too changes no result
            // and gives fixed-length loops.
            let (pivot_left, pivot_right) = (left[col], right[col]);
            for i in 0..M {
                let f = left[i][col];
                if i == col || f == 0.0 {
                    continue;
                }
                for k in 0..M {
                    left[i][k] -= f * pivot_left[k];
                    right[i][k] -= f * pivot_right[k];
                }
            }
        }
        for (row, values) in self.binv[..M * M].chunks_exact_mut(M).zip(&right) {
            row.copy_from_slice(values);
        }
        self.mark_factored();
        true
    }

    /// `y = c_B^T B^-1` (rows of zero-cost basic variables contribute nothing).
    fn compute_dual_vector<const M: usize>(&mut self) {
        let m = self.rows::<M>();
        let (binv, head, cost) = (&self.binv[..m * m], &self.head[..m], &self.cost[..]);
        if M != 0 {
            // The sums in a local array of the exact length: the row updates run vectorised.
            let mut y = [0.0; M];
            accumulate_dual_vector(&mut y, binv, head, cost);
            self.y[..M].copy_from_slice(&y);
        } else {
            accumulate_dual_vector(&mut self.y[..m], binv, head, cost);
        }
    }

    /// `y = c_B^T B^-1` and the reduced costs of every variable.
    fn compute_duals<const M: usize>(&mut self) {
        self.compute_dual_vector::<M>();
        let (m, n) = (self.rows::<M>(), self.n);
        let (structural, logical) = self.d[..n + m].split_at_mut(n);
        // `y^T a_j` for all columns at once.
        combine_nonzero_rows::<M>(&self.matrix_rows[..m * n], &self.y[..m], structural);
        let states = &self.state[..n + m];
        let costs = &self.cost[..n + m];
        for ((d, &state), &cost) in structural.iter_mut().zip(states).zip(costs) {
            *d = if state == BASIC { 0.0 } else { cost - *d };
        }
        for (((d, &yi), &state), &cost) in logical
            .iter_mut()
            .zip(&self.y[..m])
            .zip(&states[n..])
            .zip(&costs[n..])
        {
            *d = if state == BASIC { 0.0 } else { cost - yi };
        }
        self.duals_fresh = true;
    }

    /// Puts every nonbasic variable at the bound its reduced cost points to (dual feasibility;
    /// within the tolerance the current bound is kept), then `x_B = B^-1 (b - A_N x_N)`.
    fn place_nonbasics_and_solve_basics<const M: usize>(&mut self, a: &[f64], b: &[f64]) {
        let (m, n) = (self.rows::<M>(), self.n);
        let tol = self.tol_dual;
        let residual = &mut self.residual[..m];
        residual.copy_from_slice(&b[..m]);
        let (lo, hi, d) = (&self.lo[..n], &self.hi[..n], &self.d[..n]);
        let (states, x) = (&mut self.state[..n + m], &mut self.x[..n + m]);
        for (j, column) in a.chunks_exact(m.max(1)).take(n).enumerate() {
            let state = &mut states[j];
            if *state == BASIC {
                continue;
            }
            if hi[j] <= lo[j] || d[j] > tol {
                *state = AT_LOWER;
            } else if d[j] < -tol {
                *state = AT_UPPER;
            }
            let value = if *state == AT_UPPER { hi[j] } else { lo[j] };
            x[j] = value;
            if value != 0.0 {
                for (r, aij) in residual.iter_mut().zip(column) {
                    *r -= aij * value;
                }
            }
        }
        // Logicals are fixed at 0: nonbasic ones sit at their lower bound and add nothing.
        for (state, value) in states[n..].iter_mut().zip(&mut x[n..]) {
            if *state != BASIC {
                *state = AT_LOWER;
                *value = 0.0;
            }
        }
        let binv = &self.binv[..m * m];
        for (i, &p) in self.head[..m].iter().enumerate() {
            x[p] = dot(&binv[i * m..(i + 1) * m], residual);
        }
        self.placed_by_fresh_duals = self.duals_fresh;
    }

    /// Fresh factorisation, duals, bound placement and basic values.
    fn refresh<const M: usize>(&mut self, a: &[f64], b: &[f64]) -> bool {
        if !self.refactor::<M>(a) {
            return false;
        }
        self.compute_duals::<M>();
        self.place_nonbasics_and_solve_basics::<M>(a, b);
        true
    }

    /// The leaving row and its infeasibility `x_p - bound` (negative below the lower bound), or
    /// None when the basis is primal feasible.
    fn choose_leaving<const M: usize>(&self, bland: bool) -> Option<(usize, f64)> {
        let m = self.rows::<M>();
        let total = self.n + m;
        let binv = &self.binv[..m * m];
        let head = &self.head[..m];
        // One length for the three: one bounds check per row.
        let (x, lo, hi) = (&self.x[..total], &self.lo[..total], &self.hi[..total]);
        let mut best: Option<(usize, f64, f64)> = None;
        for (i, &p) in head.iter().enumerate() {
            let value = x[p];
            let delta = if value < lo[p] - self.tol_primal {
                value - lo[p]
            } else if value > hi[p] + self.tol_primal {
                value - hi[p]
            } else {
                continue;
            };
            if bland {
                if best.map_or(true, |(r, _, _)| p < head[r]) {
                    best = Some((i, delta, 0.0));
                }
                continue;
            }
            let weight: f64 = binv[i * m..(i + 1) * m].iter().map(|v| v * v).sum();
            let score = delta * delta / weight.max(1e-300);
            if best.map_or(true, |(_, _, s)| score > s) {
                best = Some((i, delta, score));
            }
        }
        best.map(|(r, delta, _)| (r, delta))
    }

    /// `alpha_row[j] = (e_r^T B^-1) a_j` for every structural `j`.
    fn compute_alpha_row<const M: usize>(&mut self, r: usize) {
        let (m, n) = (self.rows::<M>(), self.n);
        combine_nonzero_rows::<M>(
            &self.matrix_rows[..m * n],
            &self.binv[r * m..(r + 1) * m],
            &mut self.alpha_row[..n],
        );
        // Basic columns keep their (nonzero) entries: the ratio test skips them by their zero
        // `direction`, and their reduced costs, which the pivots then move too, are never read
        // while they are basic (a column entering gets 0, one leaving `s * step`). The
        // logicals' entries are not computed: they never enter.
    }

    /// Bound-flipping dual ratio test for leaving row `r` with infeasibility `delta`; the columns
    /// to flip are left in `self.flips`.
    fn ratio_test(&mut self, delta: f64, bland: bool) -> Ratio {
        self.candidates.clear();
        self.flips.clear();
        let (reach, bound) = if delta < 0.0 {
            self.collect_candidates::<true>()
        } else {
            self.collect_candidates::<false>()
        };
        if delta.abs() > reach + self.tol_primal {
            return Ratio::Infeasible;
        }
        if bland {
            return self.bland_entering();
        }
        self.harris_with_flips(delta.abs(), bound)
    }

    /// The ratio test's candidates for a leaving row below its lower bound (`BELOW`, dual step
    /// sign `s = 1`) or above its upper bound (`s = -1`): the nonbasic boxed columns whose
    /// reduced cost moves toward zero along the step (`s alpha_rj < 0` at the lower bound,
    /// `> 0` at the upper), those with `|alpha_rj|` above the pivot tolerance pushed onto
    /// `self.candidates` in column order. Returns `reach = sum |alpha_rj| range_j` over every
    /// such column (in column order) and the smallest relaxed ratio of the candidates (Harris'
    /// first bound). Only structural columns: the logicals are fixed at 0 and never enter.
    fn collect_candidates<const BELOW: bool>(&mut self) -> (f64, f64) {
        let n = self.n;
        let tol_dual = self.tol_dual;
        let (direction, ranges) = (&self.direction[..n], &self.range[..n]);
        let (d, alpha_row) = (&self.d[..n], &self.alpha_row[..n]);
        let candidates = &mut self.candidates;
        let (mut reach, mut bound) = (0.0, f64::INFINITY);
        let mut consider = |j: usize, alpha: f64, toward: f64| {
            let magnitude = alpha.abs();
            let range = ranges[j];
            reach += magnitude * range;
            if magnitude > PIVOT_TOLERANCE {
                let inverse = 1.0 / magnitude;
                let reduced = (d[j] * toward).max(0.0);
                let relaxed = (reduced + tol_dual) * inverse;
                // The smallest relaxed ratio (all are positive, none NaN: as `f64::min`).
                if relaxed < bound {
                    bound = relaxed;
                }
                candidates.push(Candidate {
                    j,
                    ratio: reduced * inverse,
                    magnitude,
                    range,
                    relaxed,
                });
            }
        };
        // `alpha * toward` is `alpha_rj` at the lower bound, `-alpha_rj` at the upper and zero
        // for basic and fixed columns; four columns are tested at a time (vectorised), the
        // eligible ones then taken in column order.
        let eligible = |alpha: f64, toward: f64| {
            let signed = alpha * toward;
            if BELOW {
                signed < 0.0
            } else {
                signed > 0.0
            }
        };
        let blocks = alpha_row.chunks_exact(4).zip(direction.chunks_exact(4));
        for (block, (alphas, towards)) in blocks.enumerate() {
            let mut mask = 0u32;
            for k in 0..4 {
                mask |= u32::from(eligible(alphas[k], towards[k])) << k;
            }
            while mask != 0 {
                let k = mask.trailing_zeros() as usize & 3;
                mask &= mask - 1;
                consider(4 * block + k, alphas[k], towards[k]);
            }
        }
        let tail = n - n % 4;
        for j in tail..n {
            if eligible(alpha_row[j], direction[j]) {
                consider(j, alpha_row[j], direction[j]);
            }
        }
        (reach, bound)
    }

    /// `direction` from the states and ranges (see its doc).
    fn set_directions(&mut self) {
        let n = self.n;
        self.direction.resize(n, 0.0);
        let columns = self.state[..n].iter().zip(&self.range[..n]);
        for (toward, (&state, &range)) in self.direction.iter_mut().zip(columns) {
            *toward = direction_of(state, range);
        }
        self.directions_valid = true;
    }

    /// Largest rise of the dual objective along the dual simplex ray for a leaving row with
    /// infeasibility `delta` and its `alpha_row` (see [`LpSolver::bound_change_penalty`]):
    /// `+inf` when the slope stays above the primal tolerance past every breakpoint (dual
    /// unbounded, so the child is infeasible). Every eligible column counts, however small its
    /// `alpha`, so the bound is never too high.
    fn long_step_dual_rise(&mut self, delta: f64) -> f64 {
        let s = if delta < 0.0 { 1.0 } else { -1.0 };
        let n = self.n;
        self.candidates.clear();
        let (states, ranges) = (&self.state[..n], &self.range[..n]);
        let (d, alpha_row) = (&self.d[..n], &self.alpha_row[..n]);
        for j in 0..n {
            let alpha = s * alpha_row[j];
            let reduced = match states[j] {
                AT_LOWER if alpha < 0.0 => d[j],
                AT_UPPER if alpha > 0.0 => -d[j],
                _ => continue,
            };
            let range = ranges[j];
            if range <= 0.0 {
                continue;
            }
            let magnitude = alpha.abs();
            self.candidates.push(Candidate {
                j,
                ratio: reduced.max(0.0) / magnitude,
                magnitude,
                range,
                relaxed: 0.0,
            });
        }
        // Reduced costs on the wrong side by up to the tolerance can make the value exceed the
        // true dual bound by at most sum_j tol |range_j| (as in the objective limit).
        let slack = self.tol_dual * self.range_sum;
        let (mut slope, mut rise, mut at) = (delta.abs(), 0.0, 0.0);
        // Breakpoints in increasing order by selection: the slope is usually spent after one
        // or two, so a full sort would cost more.
        let mut remaining = self.candidates.len();
        while remaining > 0 {
            let live = &self.candidates[..remaining];
            let next = (0..remaining)
                .min_by(|&a, &b| live[a].ratio.total_cmp(&live[b].ratio))
                .unwrap_or(0);
            let c = live[next];
            rise += slope * (c.ratio - at);
            at = c.ratio;
            slope -= c.magnitude * c.range;
            if slope <= self.tol_primal {
                return (rise - slack).max(0.0);
            }
            self.candidates.swap(next, remaining - 1);
            remaining -= 1;
        }
        // Dual unbounded: the flips cannot absorb the row's infeasibility (as in the ratio
        // test's Farkas case), so the child has no feasible point.
        f64::INFINITY
    }

    /// Harris' two passes over the candidates, flipping every breakpoint the dual step passes
    /// while the leaving row's infeasibility `slope` stays positive.
    fn harris_with_flips(&mut self, mut slope: f64, first_bound: f64) -> Ratio {
        let mut remaining = self.candidates.len();
        // Harris' bound: the smallest relaxed ratio of the live candidates.
        let mut bound = first_bound;
        while remaining > 0 {
            let live = &self.candidates[..remaining];
            let mut passed_slope = 0.0;
            let mut entering: Option<&Candidate> = None;
            for c in live {
                if c.ratio <= bound {
                    passed_slope += c.magnitude * c.range;
                    if entering.map_or(true, |e| c.magnitude > e.magnitude) {
                        entering = Some(c);
                    }
                }
            }
            let Some(entering) = entering else {
                return Ratio::Stalled;
            };
            if slope - passed_slope <= self.tol_primal {
                return Ratio::Enter {
                    q: entering.j,
                    step: entering.ratio,
                };
            }
            // Every breakpoint up to `bound` is passed: those columns flip, the rest stay.
            slope -= passed_slope;
            let mut kept = 0;
            let mut next_bound = f64::INFINITY;
            for k in 0..remaining {
                let c = self.candidates[k];
                if c.ratio <= bound {
                    self.flips.push(c.j);
                } else {
                    next_bound = next_bound.min(c.relaxed);
                    self.candidates[kept] = c;
                    kept += 1;
                }
            }
            remaining = kept;
            bound = next_bound;
        }
        if self.flips.is_empty() {
            Ratio::Stalled
        } else {
            Ratio::FlipsOnly
        }
    }

    /// Bland's rule: the smallest index among the minimum-ratio candidates enters, no flips.
    fn bland_entering(&self) -> Ratio {
        let min_ratio = self
            .candidates
            .iter()
            .map(|c| c.ratio)
            .fold(f64::INFINITY, f64::min);
        self.candidates
            .iter()
            .filter(|c| c.ratio <= min_ratio + DEGENERATE_STEP)
            .map(|c| c.j)
            .min()
            .map_or(Ratio::Stalled, |q| Ratio::Enter { q, step: min_ratio })
    }

    /// Moves the columns in `self.flips` to their other bound and updates `x_B`.
    #[inline(never)]
    fn apply_flips<const M: usize>(&mut self, a: &[f64]) {
        if self.flips.is_empty() {
            return;
        }
        // Flipped columns sit at the bound their reduced cost does not point to (until the dual
        // step, if any, is taken).
        self.placed_by_fresh_duals = false;
        let (m, n) = (self.rows::<M>(), self.n);
        let residual = &mut self.residual[..m];
        residual.fill(0.0);
        for &j in &self.flips {
            let (state, value) = if self.state[j] == AT_LOWER {
                (AT_UPPER, self.hi[j])
            } else {
                (AT_LOWER, self.lo[j])
            };
            let change = value - self.x[j];
            self.state[j] = state;
            self.x[j] = value;
            if j < n {
                self.direction[j] = -self.direction[j];
                for (r, aij) in residual.iter_mut().zip(&a[j * m..(j + 1) * m]) {
                    *r += aij * change;
                }
            } else {
                residual[j - n] += change;
            }
        }
        let binv = &self.binv[..m * m];
        for (i, &p) in self.head[..m].iter().enumerate() {
            self.x[p] -= dot(&binv[i * m..(i + 1) * m], residual);
        }
    }

    /// `alpha_col = B^-1 a_q`.
    fn compute_alpha_col<const M: usize>(&mut self, a: &[f64], q: usize) {
        let (m, n) = (self.rows::<M>(), self.n);
        let binv = &self.binv[..m * m];
        let alpha_col = &mut self.alpha_col[..m];
        if q < n && M != 0 && M % 2 == 0 {
            // Two rows at a time (one vector lane each), each row's sum in order as in `dot`.
            let column = &a[q * M..(q + 1) * M];
            for (pair, values) in alpha_col.chunks_exact_mut(2).enumerate() {
                let upper = &binv[2 * pair * M..(2 * pair + 1) * M];
                let lower = &binv[(2 * pair + 1) * M..(2 * pair + 2) * M];
                let mut sums = [0.0; 2];
                for k in 0..M {
                    sums[0] += upper[k] * column[k];
                    sums[1] += lower[k] * column[k];
                }
                values.copy_from_slice(&sums);
            }
        } else if q < n {
            let column = &a[q * m..(q + 1) * m];
            for (i, value) in alpha_col.iter_mut().enumerate() {
                *value = dot(&binv[i * m..(i + 1) * m], column);
            }
        } else {
            for (i, value) in alpha_col.iter_mut().enumerate() {
                *value = binv[i * m + (q - n)];
            }
        }
    }

    /// One dual simplex pivot: `q` enters in row `r` with dual step `step` (flips already applied).
    /// False when the pivot element disagrees between row and column (refactorise and retry).
    fn pivot<const M: usize>(
        &mut self,
        a: &[f64],
        r: usize,
        delta: f64,
        q: usize,
        step: f64,
    ) -> bool {
        let (m, n) = (self.rows::<M>(), self.n);
        self.compute_alpha_col::<M>(a, q);
        let pivot = self.alpha_col[r];
        if pivot.abs() < PIVOT_TOLERANCE
            || (pivot - self.alpha_row[q]).abs() > PIVOT_AGREEMENT * (1.0 + pivot.abs())
        {
            return false;
        }
        let s = if delta < 0.0 { 1.0 } else { -1.0 };
        // Dual update: d_j += step * s * alpha_rj over the structural columns (basic ones
        // included: their d_j are not read; the logicals' are never read either, they are fixed
        // at 0 and never enter); the entering variable gets 0, the leaving one s * step.
        let leaving = self.head[r];
        let dual_step = step * s;
        let (d, alpha_row) = (&mut self.d[..n], &self.alpha_row[..n]);
        for j in 0..n {
            d[j] += dual_step * alpha_row[j];
        }
        self.d[q] = 0.0;
        self.d[leaving] = s * step;
        // Primal update.
        let (leaving_state, bound) = if s > 0.0 {
            (AT_LOWER, self.lo[leaving])
        } else {
            (AT_UPPER, self.hi[leaving])
        };
        let theta = (self.x[leaving] - bound) / pivot;
        let alpha_col = &self.alpha_col[..m];
        // Row r too: its variable leaves and is set to its bound below.
        let x = &mut self.x[..n + m];
        for (&p, &alpha) in self.head[..m].iter().zip(alpha_col) {
            x[p] -= theta * alpha;
        }
        self.x[q] += theta;
        self.x[leaving] = bound;
        self.state[leaving] = if self.hi[leaving] <= self.lo[leaving] {
            AT_LOWER
        } else {
            leaving_state
        };
        self.state[q] = BASIC;
        self.head[r] = q;
        if q < n {
            self.direction[q] = 0.0;
        }
        if leaving < n {
            self.direction[leaving] = direction_of(self.state[leaving], self.range[leaving]);
        }
        // Basis inverse: eta row operation.
        let inverse = 1.0 / pivot;
        if M != 0 {
            self.update_inverse::<M>(r, inverse);
        } else {
            self.update_inverse_any(r, inverse);
        }
        self.pivots_since_refactor += 1;
        self.duals_fresh = false;
        self.placed_by_fresh_duals = false;
        true
    }

    /// The eta row operation on `B^-1` for `M` rows: row `r` scaled by `inverse` (`1 /` the
    /// pivot), every other row `i` with `alpha_col[i] != 0` minus `alpha_col[i]` times it. The
    /// scaled row is a local array, so the row operations run vectorised.
    fn update_inverse<const M: usize>(&mut self, r: usize, inverse: f64) {
        let binv = &mut self.binv[..M * M];
        let mut pivot_row = [0.0; M];
        for (scaled, &value) in pivot_row.iter_mut().zip(&binv[r * M..(r + 1) * M]) {
            *scaled = value * inverse;
        }
        let alpha_col = &self.alpha_col[..M];
        for (i, &f) in alpha_col.iter().enumerate() {
            let row = &mut binv[i * M..(i + 1) * M];
            if i == r {
                row.copy_from_slice(&pivot_row);
            } else if f != 0.0 {
                for (value, &p) in row.iter_mut().zip(&pivot_row) {
                    *value -= f * p;
                }
            }
        }
    }

    /// [`DualSimplex::update_inverse`] for any row count (the scaled row kept in `residual`).
    fn update_inverse_any(&mut self, r: usize, inverse: f64) {
        let m = self.m;
        let alpha_col = &self.alpha_col[..m];
        let pivot_row = &mut self.residual[..m];
        for (scaled, &value) in pivot_row.iter_mut().zip(&self.binv[r * m..(r + 1) * m]) {
            *scaled = value * inverse;
        }
        for (i, row) in self.binv[..m * m].chunks_exact_mut(m).enumerate() {
            if i == r {
                row.copy_from_slice(pivot_row);
                continue;
            }
            let f = alpha_col[i];
            if f != 0.0 {
                for (value, &p) in row.iter_mut().zip(pivot_row.iter()) {
                    *value -= f * p;
                }
            }
        }
    }

    /// Dual simplex iterations from a dual feasible basis with current `x_B`.
    fn run<const M: usize>(&mut self, a: &[f64], b: &[f64], limit: usize) -> LpStatus {
        let mut degenerate_streak = 0;
        let mut cleanups = 0;
        let mut retried = false;
        // `direction` is set up at the first pivot (a warm solve often needs none), unless the
        // cold start just did.
        self.directions_valid = std::mem::take(&mut self.directions_preset);
        loop {
            if self.pivots_since_refactor >= REFACTOR_INTERVAL && !self.refresh_in_run::<M>(a, b) {
                return LpStatus::Failed;
            }
            let bland = degenerate_streak >= DEGENERATE_STREAK_FOR_BLAND;
            let Some((r, delta)) = self.choose_leaving::<M>(bland) else {
                // Apparent optimum. The updated reduced costs may have drifted across a bound
                // (Harris' tolerance): then refactorise, repair and go on.
                if self.placed_by_fresh_duals || !self.has_dual_infeasibility() {
                    return LpStatus::Optimal;
                }
                cleanups += 1;
                if cleanups > MAX_CLEANUPS || !self.refresh_in_run::<M>(a, b) {
                    return LpStatus::Failed;
                }
                continue;
            };
            if self.iterations >= limit {
                return LpStatus::Failed;
            }
            self.iterations += 1;
            self.compute_alpha_row::<M>(r);
            if !self.directions_valid {
                self.set_directions();
            }
            match self.ratio_test(delta, bland) {
                Ratio::Infeasible => return LpStatus::Infeasible,
                Ratio::Stalled => return LpStatus::Failed,
                Ratio::FlipsOnly => {
                    if !self.flips.is_empty() {
                        self.apply_flips::<M>(a);
                    }
                    self.pivots_since_refactor += 1;
                }
                Ratio::Enter { q, step } => {
                    if !self.flips.is_empty() {
                        self.apply_flips::<M>(a);
                    }
                    if !self.pivot::<M>(a, r, delta, q, step) {
                        if retried || !self.refresh_in_run::<M>(a, b) {
                            return LpStatus::Failed;
                        }
                        retried = true;
                        continue;
                    }
                    retried = false;
                    if self.objective_limit.is_finite() && self.dual_objective_exceeds_limit() {
                        return LpStatus::Failed;
                    }
                    degenerate_streak = if step <= DEGENERATE_STEP {
                        degenerate_streak + 1
                    } else {
                        0
                    };
                }
            }
        }
    }

    /// [`DualSimplex::refresh`] during [`DualSimplex::run`]: the placement may move nonbasic
    /// columns, so `direction` is set up again before the next ratio test.
    fn refresh_in_run<const M: usize>(&mut self, a: &[f64], b: &[f64]) -> bool {
        self.directions_valid = false;
        self.refresh::<M>(a, b)
    }

    /// True when the objective of the current basic solution, which after a dual simplex
    /// pivot is the objective of a dual feasible point and so a lower bound on the optimum,
    /// exceeds the objective limit by more than the dual tolerance could account for.
    fn dual_objective_exceeds_limit(&mut self) -> bool {
        if !self.objective_limit.is_finite() {
            return false;
        }
        let n = self.n;
        let objective: f64 = self.cost[..n]
            .iter()
            .zip(&self.x[..n])
            .map(|(c, x)| c * x)
            .sum();
        // Reduced costs on the wrong side by up to the tolerance can make the value exceed the
        // true dual bound by at most sum_j tol |range_j|.
        let slack = self.tol_dual * self.range_sum;
        let margin = slack + LIMIT_MARGIN * (1.0 + self.objective_limit.abs());
        if objective > self.objective_limit + margin {
            self.bound_above_limit = objective - slack;
            return true;
        }
        false
    }

    /// Some nonbasic structural column sits at the wrong bound for its reduced cost (the
    /// logicals are fixed and cannot be dual infeasible).
    fn has_dual_infeasibility(&mut self) -> bool {
        if !self.directions_valid {
            self.set_directions();
        }
        let n = self.n;
        let tol = self.tol_dual;
        // `d_j * direction_j` is `d_j` at the lower bound, `-d_j` at the upper and zero for basic
        // and fixed columns (`hi <= lo`); no early exit (vectorisable).
        self.d[..n]
            .iter()
            .zip(&self.direction[..n])
            .fold(false, |wrong, (&d, &toward)| wrong | (d * toward < -tol))
    }

    /// Copies bounds and costs and sets the tolerances (after [`DualSimplex::resize`] to the
    /// problem's dimensions). Returns (every value finite, some lower bound above its upper).
    fn load_problem(&mut self, p: &LpProblem<'_>, promised_unchanged: bool) -> (bool, bool) {
        let (m, n) = (self.m, self.n);
        let promised_unchanged = promised_unchanged && self.bounds_columns == Some(n);
        // Debug builds (the test suites) check every promise: a false one gives wrong results.
        debug_assert!(
            !promised_unchanged
                || (same_bits(&self.lo[..n], p.lo)
                    && same_bits(&self.hi[..n], p.hi)
                    && same_bits(&self.cost[..n], p.c)),
            "LpSolver::bounds_and_costs_unchanged was promised, but they changed"
        );
        // Kept from the last solve when promised: the copies, ranges, range sum, checks and
        // the dual tolerance.
        if !promised_unchanged {
            self.bounds_finite = all_finite(p.lo) & all_finite(p.hi);
            self.lo[..n].copy_from_slice(p.lo);
            self.hi[..n].copy_from_slice(p.hi);
            // Separate passes (each vectorisable); the range sum keeps its order.
            let mut crossed = false;
            for ((range, &l), &h) in self.range[..n].iter_mut().zip(p.lo).zip(p.hi) {
                crossed |= l > h;
                *range = h - l;
            }
            self.bounds_crossed = crossed;
            self.range_sum = self.range[..n].iter().fold(0.0, |sum, r| sum + r.abs());
            self.bounds_columns = Some(n);
            let cost_changed = !same_bits(&self.cost[..n], p.c);
            if cost_changed {
                self.cost[..n].copy_from_slice(p.c);
                self.duals_fresh = false;
            }
            // The dual tolerance and the finiteness of the costs are kept while the costs are.
            if cost_changed || self.tol_dual_columns != Some(n) {
                let c_scale = 1.0 + p.c.iter().fold(0.0f64, |acc, v| acc.max(v.abs()));
                self.tol_dual = DUAL_TOLERANCE * c_scale;
                self.tol_dual_columns = Some(n);
            }
            self.costs_finite = all_finite(p.c);
        }
        self.bounds_loaded = true;
        self.lo[n..n + m].fill(0.0);
        self.hi[n..n + m].fill(0.0);
        self.cost[n..n + m].fill(0.0);
        let b_scale = 1.0 + p.b.iter().fold(0.0f64, |acc, v| acc.max(v.abs()));
        self.tol_primal = PRIMAL_TOLERANCE * b_scale;
        let finite = all_finite(p.b) & self.costs_finite & self.bounds_finite;
        (finite, self.bounds_crossed)
    }

    /// Shared solve: validated input, basis loaded (or cold), then the dual simplex.
    fn solve_from(&mut self, p: &LpProblem<'_>, start: Option<&Basis>, x: &mut [f64]) -> LpOutcome {
        let mut outcome = LpOutcome {
            status: LpStatus::Failed,
            objective: f64::NAN,
            iterations: 0,
        };
        self.has_duals = false;
        self.basis_usable = false;
        self.penalty_row = None;
        self.iterations = 0;
        // The limit applies to this solve only, and only once the input is accepted.
        let limit = std::mem::replace(&mut self.objective_limit, f64::INFINITY);
        self.bound_above_limit = f64::NAN;
        // The promise holds only against the matrix the last solve actually took over.
        let promised_unchanged =
            std::mem::take(&mut self.matrix_promised_unchanged) && self.matrix_synced;
        self.matrix_synced = false;
        let bounds_promised_unchanged =
            std::mem::take(&mut self.bounds_promised_unchanged) && self.bounds_loaded;
        self.bounds_loaded = false;
        if !has_dimensions(p, x.len()) {
            return outcome;
        }
        self.resize(p.m(), p.n());
        let (finite, crossed) = self.load_problem(p, bounds_promised_unchanged);
        if !finite || !self.sync_matrix(p, promised_unchanged) {
            return outcome;
        }
        if crossed {
            outcome.status = LpStatus::Infeasible;
            return outcome;
        }
        self.objective_limit = limit;
        if self.m == SPECIALISED_ROWS {
            self.solve_loaded::<SPECIALISED_ROWS>(p, start, x, outcome)
        } else if self.m == SPECIALISED_ROWS_WITH_CUTS {
            self.solve_loaded::<SPECIALISED_ROWS_WITH_CUTS>(p, start, x, outcome)
        } else {
            self.solve_loaded::<0>(p, start, x, outcome)
        }
    }

    /// [`DualSimplex::solve_from`] once the problem is loaded, for `M` rows (0: any).
    fn solve_loaded<const M: usize>(
        &mut self,
        p: &LpProblem<'_>,
        start: Option<&Basis>,
        x: &mut [f64],
        mut outcome: LpOutcome,
    ) -> LpOutcome {
        let a = p.a.as_slice();
        let warm = start.is_some_and(|basis| self.load_basis(basis));
        let factored = warm && (self.factor_valid || self.refactor::<M>(a));
        if factored {
            if !self.duals_fresh {
                self.compute_duals::<M>();
            }
            self.place_nonbasics_and_solve_basics::<M>(a, p.b);
        } else {
            self.set_logical_basis::<M>();
            self.start_at_logical_basis::<M>(a, p.b);
        }
        let limit = self
            .max_iterations
            .unwrap_or_else(|| (20 * (self.n + self.m)).max(500));
        outcome.status = self.run::<M>(a, p.b, limit);
        let mut written = outcome.status == LpStatus::Optimal && self.write_solution::<M>(p, x);
        if outcome.status == LpStatus::Optimal && !written {
            // Round-off of the updated inverse: once more from a fresh factorisation.
            outcome.status = if self.refresh::<M>(a, p.b) {
                self.run::<M>(a, p.b, limit)
            } else {
                LpStatus::Failed
            };
            written = outcome.status == LpStatus::Optimal && self.write_solution::<M>(p, x);
        }
        outcome.iterations = self.iterations;
        self.objective_limit = f64::INFINITY;
        if self.bound_above_limit.is_finite() {
            outcome.objective = self.bound_above_limit;
        }
        self.basis_usable = matches!(outcome.status, LpStatus::Optimal | LpStatus::Infeasible);
        if outcome.status == LpStatus::Optimal && !written {
            outcome.status = LpStatus::Failed;
        }
        if outcome.status == LpStatus::Optimal {
            // `y` of the final basis is computed when asked for ([`LpSolver::duals`]): the LP
            // allocator never does.
            self.duals_pending = !self.duals_fresh;
            self.has_duals = true;
            outcome.objective = p.c.iter().zip(x.iter()).map(|(c, v)| c * v).sum();
        }
        outcome
    }

    /// Writes the structural values (clamped onto their bounds) and checks `A x = b`.
    fn write_solution<const M: usize>(&mut self, p: &LpProblem<'_>, x: &mut [f64]) -> bool {
        let (m, n) = (self.rows::<M>(), self.n);
        for (xj, ((&value, &lo), &hi)) in x
            .iter_mut()
            .zip(self.x[..n].iter().zip(&self.lo[..n]).zip(&self.hi[..n]))
        {
            *xj = value.clamp(lo, hi);
        }
        let tolerance = 10.0 * self.tol_primal;
        if M != 0 {
            // The residual in a local array of the exact length: each column's update runs
            // vectorised (the same operations, row by row).
            let mut residual = [0.0; M];
            residual.copy_from_slice(&p.b[..M]);
            return residual_within(&mut residual, p.a.as_slice(), x, tolerance);
        }
        let residual = &mut self.residual[..m];
        residual.copy_from_slice(&p.b[..m]);
        residual_within(residual, p.a.as_slice(), x, tolerance)
    }

    fn save_basis(&self, basis: &mut Basis) {
        basis.head.clear();
        basis.head.extend_from_slice(&self.head);
        basis.state.clear();
        basis.state.extend_from_slice(&self.state);
        basis.factor_matrix = 0;
        if self.factor_valid && self.matrix_id != 0 {
            basis.factor.clear();
            basis
                .factor
                .extend_from_slice(&self.binv[..self.m * self.m]);
            basis.factor_matrix = self.matrix_id;
            basis.factor_age = self.pivots_since_refactor;
        }
    }
}

/// A fresh process-wide matrix identity (never 0).
fn next_matrix_id() -> u64 {
    static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);
    NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
}

/// True when the dimensions agree (finiteness is checked by [`DualSimplex::load_problem`] and,
/// for a new matrix, [`DualSimplex::sync_matrix`]).
fn has_dimensions(p: &LpProblem<'_>, x_len: usize) -> bool {
    let (m, n) = (p.m(), p.n());
    p.b.len() == m && p.c.len() == n && p.lo.len() == n && p.hi.len() == n && x_len == n
}

/// `y = sum_i cost[head[i]] row_i(B^-1)` over the rows of nonzero basic cost, in row order
/// (`y.len()` rows; a fixed-size `y` makes the loops constant-length once inlined).
#[inline(always)]
fn accumulate_dual_vector(y: &mut [f64], binv: &[f64], head: &[usize], cost: &[f64]) {
    y.fill(0.0);
    for (row, &p) in binv.chunks_exact(y.len().max(1)).zip(head) {
        let c = cost[p];
        if c != 0.0 {
            for (yk, &b) in y.iter_mut().zip(row) {
                *yk += c * b;
            }
        }
    }
}

/// `residual -= A x` (columns of `a`, `residual.len()` rows each) and whether every entry is
/// then within `tolerance`. Zero entries of x (most thrusters of a node) are skipped: they could
/// only change the sign of a zero residual, which the test does not see.
#[inline(always)]
fn residual_within(residual: &mut [f64], a: &[f64], x: &[f64], tolerance: f64) -> bool {
    for (column, &xj) in a.chunks_exact(residual.len().max(1)).zip(x) {
        if xj != 0.0 {
            for (r, aij) in residual.iter_mut().zip(column) {
                *r -= aij * xj;
            }
        }
    }
    residual.iter().all(|r| r.abs() <= tolerance)
}

impl LpSolver for DualSimplex {
    fn solve(&mut self, problem: &LpProblem<'_>, x: &mut [f64]) -> LpOutcome {
        self.solve_from(problem, None, x)
    }

    fn solve_warm(
        &mut self,
        problem: &LpProblem<'_>,
        basis: &mut Basis,
        x: &mut [f64],
    ) -> LpOutcome {
        let outcome = self.solve_from(problem, Some(basis), x);
        if self.basis_usable {
            self.save_basis(basis);
        } else {
            basis.clear();
        }
        outcome
    }

    fn duals(&mut self) -> Option<&[f64]> {
        if !self.has_duals {
            return None;
        }
        if std::mem::take(&mut self.duals_pending) {
            // `binv`, `head` and the costs are still those of the last solve.
            if self.m == SPECIALISED_ROWS {
                self.compute_dual_vector::<SPECIALISED_ROWS>();
            } else if self.m == SPECIALISED_ROWS_WITH_CUTS {
                self.compute_dual_vector::<SPECIALISED_ROWS_WITH_CUTS>();
            } else {
                self.compute_dual_vector::<0>();
            }
        }
        Some(&self.y[..])
    }

    fn matrix_unchanged(&mut self) {
        self.matrix_promised_unchanged = true;
    }

    fn bounds_and_costs_unchanged(&mut self) {
        self.bounds_promised_unchanged = true;
    }

    fn matrix_changed(&mut self) {
        self.matrix_promised_unchanged = false;
        self.penalty_row = None;
        self.factor_valid = false;
        self.matrix_shape = None;
        self.matrix_id = 0;
    }

    fn set_objective_limit(&mut self, limit: f64) {
        self.objective_limit = if limit.is_nan() { f64::INFINITY } else { limit };
    }

    fn stopped_above_limit(&self) -> bool {
        self.bound_above_limit.is_finite()
    }

    /// From the last optimal basis: a nonbasic column moved onto a new bound changes the dual
    /// objective by `d_j` times the shift (same duals); a basic column outside `[lo, hi]` is the
    /// leaving row of a dual simplex step, and the dual objective along that step (with the
    /// bound flips of the long-step ratio test) is concave, rising at rate `|delta|` and
    /// losing `|alpha_rj| range_j` at each breakpoint `d_j / |alpha_rj|`; its maximum bounds the
    /// child's optimum (weak duality: every point of the ray is dual feasible). The
    /// Driebeek-Tomlin penalty is its first piece.
    fn bound_change_penalty(&mut self, j: usize, lo: f64, hi: f64) -> Option<f64> {
        if !self.has_duals || j >= self.n || lo.is_nan() || hi.is_nan() {
            return None;
        }
        if lo > hi {
            return Some(f64::INFINITY);
        }
        let value = self.x[j];
        if self.state[j] != BASIC {
            let shift = if value < lo {
                lo - value
            } else if value > hi {
                hi - value
            } else {
                return Some(0.0);
            };
            return Some((self.d[j] * shift).max(0.0));
        }
        // Within the primal tolerance the basis stays feasible for the child (as the solve
        // itself would judge it).
        let delta = if value < lo - self.tol_primal {
            value - lo
        } else if value > hi + self.tol_primal {
            value - hi
        } else {
            return Some(0.0);
        };
        let row = self.head[..self.m].iter().position(|&p| p == j)?;
        if self.penalty_row != Some(row) {
            self.compute_penalty_alpha_row(row);
        }
        Some(self.long_step_dual_rise(delta))
    }

    /// The rows of the matrix copy combined with the nonzero weights in row order, one
    /// vectorised pass over the columns per group of rows (as the pivot rows).
    fn price_columns(&mut self, weights: &[f64], out: &mut [f64]) -> bool {
        let Some((m, n)) = self.matrix_shape else {
            return false;
        };
        if weights.len() != m || out.len() != n {
            return false;
        }
        let rows = &self.matrix_rows[..m * n];
        if m == SPECIALISED_ROWS {
            combine_nonzero_rows::<SPECIALISED_ROWS>(rows, weights, out);
        } else if m == SPECIALISED_ROWS_WITH_CUTS {
            combine_nonzero_rows::<SPECIALISED_ROWS_WITH_CUTS>(rows, weights, out);
        } else {
            combine_nonzero_rows::<0>(rows, weights, out);
        }
        true
    }
}

impl DualSimplex {
    /// `alpha_row` of basis row `row` for the penalties of the last solve's basis.
    fn compute_penalty_alpha_row(&mut self, row: usize) {
        self.penalty_row = Some(row);
        if self.m == SPECIALISED_ROWS {
            self.compute_alpha_row::<SPECIALISED_ROWS>(row);
        } else if self.m == SPECIALISED_ROWS_WITH_CUTS {
            self.compute_alpha_row::<SPECIALISED_ROWS_WITH_CUTS>(row);
        } else {
            self.compute_alpha_row::<0>(row);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::clarabel_lp::ClarabelLp;
    use crate::solver::simplex::Simplex;
    use crate::solver::test_lps::{max_residual, random_case, strictly_inside_count, Case};
    use nalgebra::DMatrix;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn expected_status(case: &Case) -> LpStatus {
        if case.feasible {
            LpStatus::Optimal
        } else {
            LpStatus::Infeasible
        }
    }

    /// Weak duality made tight: `L(y) = y^T b + sum_j min_{lo_j <= x_j <= hi_j} (c_j - y^T a_j) x_j`
    /// is a lower bound for every `y`; for the simplex duals it must equal the optimum, and every
    /// reduced cost must have the sign its variable's position allows.
    fn check_duals(case: &Case, x: &[f64], y: &[f64], objective: f64, index: usize) {
        let m = case.a.nrows();
        let mut lagrangian: f64 = (0..m).map(|i| y[i] * case.b[i]).sum();
        let tolerance = 1e-7 * (1.0 + case.c.iter().fold(0.0f64, |a, v| a.max(v.abs())));
        for (j, &xj) in x.iter().enumerate() {
            let reduced = case.c[j] - (0..m).map(|i| y[i] * case.a[(i, j)]).sum::<f64>();
            lagrangian += (reduced * case.lo[j]).min(reduced * case.hi[j]);
            let at_lower = xj <= case.lo[j] + 1e-9;
            let at_upper = xj >= case.hi[j] - 1e-9;
            match (at_lower, at_upper) {
                (true, true) => {}
                (true, false) => assert!(reduced >= -tolerance, "case {index}: d_{j} = {reduced}"),
                (false, true) => assert!(reduced <= tolerance, "case {index}: d_{j} = {reduced}"),
                (false, false) => assert!(reduced.abs() <= tolerance, "case {index}: d_{j}"),
            }
        }
        let scale = 1.0f64.max(objective.abs());
        assert!(
            (lagrangian - objective).abs() <= 1e-7 * scale,
            "case {index}: L(y) = {lagrangian}, objective {objective}"
        );
    }

    #[test]
    fn agrees_with_the_primal_kernel_and_clarabel_and_returns_vertices_with_exact_duals() {
        let mut rng = ChaCha8Rng::seed_from_u64(21);
        let mut dual = DualSimplex::new(6, 100);
        let mut primal = Simplex::new(6, 100);
        let mut reference = ClarabelLp::new();
        for index in 0..600 {
            let case = random_case(&mut rng, index % 4 != 0);
            let problem = case.problem();
            let n = problem.n();
            let (mut x, mut x_primal, mut x_ref) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
            let ours = dual.solve(&problem, &mut x);
            let old = primal.solve(&problem, &mut x_primal);
            assert_eq!(
                ours.status,
                expected_status(&case),
                "case {index}: dual simplex"
            );
            assert_eq!(
                old.status,
                expected_status(&case),
                "case {index}: primal simplex"
            );
            if !case.feasible {
                assert!(dual.duals().is_none());
                continue;
            }
            let theirs = reference.solve(&problem, &mut x_ref);
            let scale = 1.0f64.max(old.objective.abs());
            assert!(
                (ours.objective - old.objective).abs() <= 1e-9 * scale,
                "case {index}: objective {} vs primal kernel {}",
                ours.objective,
                old.objective
            );
            assert!(
                (ours.objective - theirs.objective).abs() <= 1e-7 * scale,
                "case {index}: objective {} vs clarabel {}",
                ours.objective,
                theirs.objective
            );
            assert!(max_residual(&case, &x) < 1e-8, "case {index}: A x != b");
            assert!(x
                .iter()
                .zip(case.lo.iter().zip(&case.hi))
                .all(|(v, (l, h))| v >= l && v <= h));
            let inside = strictly_inside_count(&x, &case.lo, &case.hi);
            assert!(
                inside <= problem.m(),
                "case {index}: {inside} inside, not a vertex"
            );
            check_duals(&case, &x, dual.duals().unwrap(), ours.objective, index);
        }
    }

    /// A new right-hand side, new bounds on a few columns or new costs: what a control tick or a
    /// branch-and-bound child changes.
    fn perturb(case: &Case, rng: &mut ChaCha8Rng) -> Case {
        let (m, n) = case.a.shape();
        let mut next = Case {
            a: case.a.clone(),
            b: case.b.clone(),
            c: case.c.clone(),
            lo: case.lo.clone(),
            hi: case.hi.clone(),
            feasible: true,
        };
        match rng.gen_range(0..3) {
            0 => {
                let x0: Vec<f64> = (0..n)
                    .map(|j| rng.gen_range(next.lo[j]..=next.hi[j]))
                    .collect();
                next.b = (0..m)
                    .map(|i| (0..n).map(|j| next.a[(i, j)] * x0[j]).sum())
                    .collect();
            }
            1 => {
                for _ in 0..rng.gen_range(1..=3) {
                    let j = rng.gen_range(0..n);
                    next.c[j] = rng.gen_range(-1.0..2.0);
                }
            }
            _ => {
                for _ in 0..rng.gen_range(1..=3) {
                    let j = rng.gen_range(0..n);
                    let (l, h) = (next.lo[j], next.hi[j]);
                    let cut = rng.gen_range(l..=h);
                    if rng.gen_bool(0.5) {
                        next.lo[j] = cut;
                    } else {
                        next.hi[j] = cut;
                    }
                }
            }
        }
        next
    }

    #[test]
    fn priced_columns_are_the_row_order_sums_of_the_last_solved_matrix() {
        // 1..6 rows (the generic and the 6-row kernel) and 12 rows (the MILP node LPs), weights
        // with zeros among them; the reference is the plain per-column sum in row order.
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut solver = DualSimplex::new(12, 100);
        for index in 0..200 {
            let (m, n) = match index % 3 {
                0 => (12, rng.gen_range(12..=40)),
                _ => (rng.gen_range(1..=6), rng.gen_range(6..=40)),
            };
            let a = DMatrix::from_fn(m, n, |_, _| rng.gen_range(-1.0..1.0));
            let (lo, hi) = (vec![0.0; n], vec![1.0; n]);
            let c: Vec<f64> = (0..n).map(|_| rng.gen_range(0.0..1.0)).collect();
            let x0: Vec<f64> = (0..n).map(|_| rng.gen_range(0.0..1.0)).collect();
            let b: Vec<f64> = (0..m)
                .map(|i| (0..n).map(|j| a[(i, j)] * x0[j]).sum())
                .collect();
            let problem = LpProblem {
                a: &a,
                b: &b,
                c: &c,
                lo: &lo,
                hi: &hi,
            };
            let mut x = vec![0.0; n];
            solver.solve(&problem, &mut x);
            let weights: Vec<f64> = (0..m)
                .map(|_| match rng.gen_range(0..3) {
                    0 => 0.0,
                    _ => rng.gen_range(-2.0..2.0),
                })
                .collect();
            let mut priced = vec![f64::NAN; n];
            assert!(solver.price_columns(&weights, &mut priced));
            for (j, &value) in priced.iter().enumerate() {
                let expected: f64 = (0..m).map(|i| weights[i] * a[(i, j)]).sum();
                assert_eq!(value, expected, "case {index} column {j}");
            }
            // Wrong shapes are refused and leave the output alone.
            assert!(!solver.price_columns(&weights[..m - 1], &mut priced));
            assert!(!solver.price_columns(&weights, &mut priced[..n - 1]));
        }
    }

    #[test]
    fn a_stored_factor_is_reused_only_for_its_matrix_and_changes_no_result() {
        // Branch-and-bound style: a parent basis (with the factor saved in it) is the start of
        // several children solved one after another, and of a problem with another matrix.
        let mut rng = ChaCha8Rng::seed_from_u64(17);
        let mut tree = DualSimplex::new(6, 100);
        let mut reference = DualSimplex::new(6, 100);
        for sequence in 0..40 {
            let parent = random_case(&mut rng, true);
            let problem = parent.problem();
            let n = problem.n();
            let mut x = vec![0.0; n];
            let mut parent_basis = Basis::default();
            if tree.solve_warm(&problem, &mut parent_basis, &mut x).status != LpStatus::Optimal {
                continue;
            }
            assert_ne!(
                parent_basis.factor_matrix, 0,
                "an optimal basis carries its factor"
            );
            for child in 0..4 {
                let case = perturb(&parent, &mut rng);
                let problem = case.problem();
                let mut start = parent_basis.clone();
                let mut plain = parent_basis.clone();
                plain.factor_matrix = 0;
                let (mut xt, mut xr) = (vec![0.0; n], vec![0.0; n]);
                let t = tree.solve_warm(&problem, &mut start, &mut xt);
                let r = reference.solve_warm(&problem, &mut plain, &mut xr);
                assert_eq!(t.status, r.status, "sequence {sequence} child {child}");
                if r.status == LpStatus::Optimal {
                    let scale = 1.0f64.max(r.objective.abs());
                    assert!(
                        (t.objective - r.objective).abs() <= 1e-9 * scale,
                        "sequence {sequence} child {child}: {} vs {}",
                        t.objective,
                        r.objective
                    );
                }
            }
            // Another matrix of the same shape: the stored factor must not be taken over.
            let other = random_case(&mut rng, true);
            if other.problem().n() != n || other.problem().m() != problem.m() {
                continue;
            }
            let mut start = parent_basis.clone();
            let (mut xt, mut xr) = (vec![0.0; n], vec![0.0; n]);
            let t = tree.solve_warm(&other.problem(), &mut start, &mut xt);
            let r = reference.solve(&other.problem(), &mut xr);
            assert_eq!(t.status, r.status, "sequence {sequence}: other matrix");
            if r.status == LpStatus::Optimal {
                let scale = 1.0f64.max(r.objective.abs());
                assert!((t.objective - r.objective).abs() <= 1e-9 * scale);
            }
        }
    }

    #[test]
    fn an_objective_limit_stops_only_above_the_optimum_with_a_valid_bound() {
        let mut rng = ChaCha8Rng::seed_from_u64(23);
        let mut limited = DualSimplex::new(6, 100);
        let mut plain = DualSimplex::new(6, 100);
        let (mut stopped, mut finished) = (0, 0);
        for case_index in 0..300 {
            let case = random_case(&mut rng, true);
            let problem = case.problem();
            let n = problem.n();
            let (mut xl, mut xp) = (vec![0.0; n], vec![0.0; n]);
            let reference = plain.solve(&problem, &mut xp);
            if reference.status != LpStatus::Optimal {
                continue;
            }
            let optimum = reference.objective;
            let scale = 1.0 + optimum.abs();
            // A limit above the optimum changes nothing.
            limited.set_objective_limit(optimum + 1e-3 * scale);
            let out = limited.solve(&problem, &mut xl);
            assert_eq!(out.status, LpStatus::Optimal, "case {case_index}");
            assert!((out.objective - optimum).abs() <= 1e-9 * scale);
            // Below it the solve may stop, with a bound between the limit and the optimum.
            let limit = optimum - rng.gen_range(0.0..1.0) * scale;
            limited.set_objective_limit(limit);
            let out = limited.solve(&problem, &mut xl);
            match out.status {
                LpStatus::Failed if limited.stopped_above_limit() => {
                    stopped += 1;
                    assert!(out.objective > limit, "case {case_index}");
                    assert!(out.objective <= optimum + 1e-9 * scale, "case {case_index}");
                }
                LpStatus::Optimal => {
                    finished += 1;
                    assert!((out.objective - optimum).abs() <= 1e-9 * scale);
                }
                other => panic!("case {case_index}: {other:?}"),
            }
            // The limit applies to one solve only.
            let out = limited.solve(&problem, &mut xl);
            assert_eq!(out.status, LpStatus::Optimal, "case {case_index}");
            assert!(!limited.stopped_above_limit());
        }
        assert!(stopped > 20, "stopped {stopped}, finished {finished}");
    }

    #[test]
    fn warm_starts_change_no_status_and_no_objective() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut warm = DualSimplex::new(6, 100);
        let mut cold = DualSimplex::new(6, 100);
        let mut basis = Basis::default();
        let mut warm_iterations = 0;
        let mut cold_iterations = 0;
        for sequence in 0..60 {
            let mut case = random_case(&mut rng, true);
            basis.clear();
            for step in 0..15 {
                let problem = case.problem();
                let n = problem.n();
                let (mut xw, mut xc) = (vec![0.0; n], vec![0.0; n]);
                let w = warm.solve_warm(&problem, &mut basis, &mut xw);
                let c = cold.solve(&problem, &mut xc);
                assert_eq!(w.status, c.status, "sequence {sequence} step {step}");
                if c.status == LpStatus::Optimal {
                    let scale = 1.0f64.max(c.objective.abs());
                    assert!(
                        (w.objective - c.objective).abs() <= 1e-9 * scale,
                        "sequence {sequence} step {step}: warm {} cold {}",
                        w.objective,
                        c.objective
                    );
                    assert!(strictly_inside_count(&xw, &case.lo, &case.hi) <= problem.m());
                    assert_eq!(basis.head.len(), problem.m());
                    warm_iterations += w.iterations;
                    cold_iterations += c.iterations;
                }
                case = perturb(&case, &mut rng);
            }
        }
        assert!(
            warm_iterations < cold_iterations,
            "warm starts should save pivots: {warm_iterations} vs {cold_iterations}"
        );
    }

    /// `cargo test --lib dual_simplex -- --ignored`: 30,000 random LPs against the primal kernel,
    /// each also re-solved warm from the previous problem's basis.
    #[test]
    #[ignore]
    fn stress_against_the_primal_kernel() {
        let mut rng = ChaCha8Rng::seed_from_u64(77);
        let mut dual = DualSimplex::new(6, 100);
        let mut primal = Simplex::new(6, 100);
        let mut basis = Basis::default();
        for index in 0..30_000 {
            let case = random_case(&mut rng, index % 5 != 0);
            let problem = case.problem();
            let n = problem.n();
            let (mut x, mut xp) = (vec![0.0; n], vec![0.0; n]);
            let old = primal.solve(&problem, &mut xp);
            let cold = dual.solve(&problem, &mut x);
            let warm = dual.solve_warm(&problem, &mut basis, &mut x);
            for (what, ours) in [("cold", cold), ("warm", warm)] {
                assert_eq!(ours.status, old.status, "case {index} {what}");
                if old.status == LpStatus::Optimal {
                    let scale = 1.0f64.max(old.objective.abs());
                    assert!(
                        (ours.objective - old.objective).abs() <= 1e-9 * scale,
                        "case {index} {what}: {} vs {}",
                        ours.objective,
                        old.objective
                    );
                }
            }
        }
    }

    #[test]
    fn an_unfit_basis_means_a_cold_start() {
        let mut rng = ChaCha8Rng::seed_from_u64(8);
        let case = random_case(&mut rng, true);
        let problem = case.problem();
        let n = problem.n();
        let mut x = vec![0.0; n];
        let reference = DualSimplex::new(6, 100).solve(&problem, &mut x).objective;
        let mut garbage = Basis {
            head: vec![0; problem.m()],
            state: vec![Basis::BASIC; n + problem.m()],
            ..Basis::default()
        };
        let out = DualSimplex::new(6, 100).solve_warm(&problem, &mut garbage, &mut x);
        assert_eq!(out.status, LpStatus::Optimal);
        assert!((out.objective - reference).abs() <= 1e-9 * reference.abs().max(1.0));
        assert_eq!(
            garbage.head.len(),
            problem.m(),
            "the final basis is handed back"
        );
        let mut encoded = Vec::new();
        garbage.encode(&mut encoded);
        let mut decoded = Basis::default();
        assert_eq!(decoded.decode(&encoded), Some(encoded.len()));
        assert_eq!(decoded, garbage);
        encoded[2] = 1e12;
        assert_eq!(decoded.decode(&encoded), None);
        assert!(decoded.is_empty());
    }

    #[test]
    fn solves_beales_cycling_example() {
        // Beale's cycling example (Bertsimas & Tsitsiklis, Example 3.6): optimum -5/4 at
        // x1 = 3/4, x4 = 1, x6 = 1 (also scipy/HiGHS); the upper bounds 100 are never active.
        let a = DMatrix::from_row_slice(
            3,
            7,
            &[
                1.0, 0.0, 0.0, 0.25, -8.0, -1.0, 9.0, //
                0.0, 1.0, 0.0, 0.5, -12.0, -0.5, 3.0, //
                0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0,
            ],
        );
        let c = [0.0, 0.0, 0.0, -0.75, 20.0, -0.5, 6.0];
        let problem = LpProblem {
            a: &a,
            b: &[0.0, 0.0, 1.0],
            c: &c,
            lo: &[0.0; 7],
            hi: &[100.0; 7],
        };
        let mut x = [0.0; 7];
        let out = DualSimplex::new(3, 7).solve(&problem, &mut x);
        assert_eq!(out.status, LpStatus::Optimal);
        assert!((out.objective + 1.25).abs() < 1e-12, "{}", out.objective);
        assert!(
            (x[0] - 0.75).abs() < 1e-12 && (x[3] - 1.0).abs() < 1e-12 && (x[5] - 1.0).abs() < 1e-12,
            "{x:?}"
        );
    }

    #[test]
    fn redundant_rows_and_fixed_variables_are_handled() {
        // Row 2 = row 0 + row 1; x2 fixed at 1. min x0 + x1 + x2 with x0 + x2 = 2, x1 = 1.
        let a = DMatrix::from_row_slice(3, 3, &[1.0, 0.0, 1.0, 0.0, 1.0, 0.0, 1.0, 1.0, 1.0]);
        let problem = LpProblem {
            a: &a,
            b: &[2.0, 1.0, 3.0],
            c: &[1.0, 1.0, 1.0],
            lo: &[0.0, 0.0, 1.0],
            hi: &[5.0, 5.0, 1.0],
        };
        let mut x = [0.0; 3];
        let out = DualSimplex::new(3, 3).solve(&problem, &mut x);
        assert_eq!(out.status, LpStatus::Optimal);
        assert!((x[0] - 1.0).abs() < 1e-12 && (x[1] - 1.0).abs() < 1e-12 && x[2] == 1.0);
        // Inconsistent redundant row: infeasible.
        let out = DualSimplex::new(3, 3).solve(
            &LpProblem {
                b: &[2.0, 1.0, 3.5],
                ..problem
            },
            &mut x,
        );
        assert_eq!(out.status, LpStatus::Infeasible);
    }

    #[test]
    fn iteration_limit_gives_failed() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let case = random_case(&mut rng, true);
        let mut x = vec![0.0; case.a.ncols()];
        let out = DualSimplex::new(6, 100)
            .with_max_iterations(0)
            .solve(&case.problem(), &mut x);
        assert_eq!(out.status, LpStatus::Failed);
    }

    #[test]
    fn bad_input_gives_failed_or_infeasible_without_panicking() {
        let a = DMatrix::from_row_slice(1, 2, &[1.0, 1.0]);
        let mut x = [0.0; 2];
        let mut solver = DualSimplex::new(1, 2);
        let nan = LpProblem {
            a: &a,
            b: &[f64::NAN],
            c: &[1.0, 1.0],
            lo: &[0.0, 0.0],
            hi: &[1.0, 1.0],
        };
        assert_eq!(solver.solve(&nan, &mut x).status, LpStatus::Failed);
        let crossed = LpProblem {
            b: &[1.0],
            lo: &[2.0, 0.0],
            ..nan
        };
        assert_eq!(solver.solve(&crossed, &mut x).status, LpStatus::Infeasible);
        let mut short = [0.0; 1];
        let ok = LpProblem { b: &[1.0], ..nan };
        assert_eq!(solver.solve(&ok, &mut short).status, LpStatus::Failed);
        let mut basis = Basis::default();
        assert_eq!(
            solver.solve_warm(&nan, &mut basis, &mut x).status,
            LpStatus::Failed
        );
        assert!(basis.is_empty());
    }

    #[test]
    fn grows_beyond_its_initial_capacity() {
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let case = random_case(&mut rng, true);
        let mut x = vec![0.0; case.a.ncols()];
        let out = DualSimplex::new(1, 1).solve(&case.problem(), &mut x);
        assert_eq!(out.status, LpStatus::Optimal);
        assert!(max_residual(&case, &x) < 1e-8);
    }

    #[test]
    fn a_repeated_warm_solve_needs_no_pivot_and_gives_the_same_vertex_and_duals() {
        let mut rng = ChaCha8Rng::seed_from_u64(13);
        let mut solver = DualSimplex::new(6, 100);
        for index in 0..40 {
            let case = random_case(&mut rng, true);
            let problem = case.problem();
            let n = problem.n();
            let (mut cold_x, mut warm_x) = (vec![0.0; n], vec![0.0; n]);
            let cold = solver.solve(&problem, &mut cold_x);
            let cold_duals = solver.duals().unwrap().to_vec();
            let mut basis = Basis::default();
            solver.solve_warm(&problem, &mut basis, &mut warm_x);
            // Again from the basis just found: still optimal, x_B recomputed from B^-1 (equal to
            // the updated values up to round-off), the duals of the same inverse.
            let again = solver.solve_warm(&problem, &mut basis, &mut warm_x);
            assert_eq!(again.status, LpStatus::Optimal, "case {index}");
            assert_eq!(again.iterations, 0, "case {index}");
            let scale = 1.0f64.max(cold.objective.abs());
            assert!((again.objective - cold.objective).abs() <= 1e-9 * scale);
            for (w, c) in warm_x.iter().zip(&cold_x) {
                assert!(
                    (w - c).abs() <= 1e-9 * (1.0 + c.abs()),
                    "case {index}: {w} vs {c}"
                );
            }
            assert_eq!(solver.duals().unwrap(), &cold_duals[..], "case {index}");
            // A third time the kept duals are used: exactly the second solve's result.
            let second_x = warm_x.clone();
            let third = solver.solve_warm(&problem, &mut basis, &mut warm_x);
            assert_eq!(third, again, "case {index}");
            assert_eq!(warm_x, second_x, "case {index}");
            assert_eq!(solver.duals().unwrap(), &cold_duals[..], "case {index}");
        }
    }

    /// The two-row LP of the matrix-change tests: min x0 + x1 + 1.5 x2, x0 + x2 = 1,
    /// x1 + x2 = 1, 0 <= x <= 10 (optimum 1.5 at x2 = 1).
    fn two_row_matrix() -> DMatrix<f64> {
        DMatrix::from_row_slice(2, 3, &[1.0, 0.0, 1.0, 0.0, 1.0, 1.0])
    }

    /// Costs, lower and upper bounds of the two-row LP.
    const TWO_ROW_REST: [[f64; 3]; 3] = [[1.0, 1.0, 1.5], [0.0; 3], [10.0; 3]];
    const TWO_ROW_B: [f64; 2] = [1.0, 1.0];

    fn two_row_problem(a: &DMatrix<f64>) -> LpProblem<'_> {
        LpProblem {
            a,
            b: &TWO_ROW_B,
            c: &TWO_ROW_REST[0],
            lo: &TWO_ROW_REST[1],
            hi: &TWO_ROW_REST[2],
        }
    }

    #[test]
    fn a_matrix_changed_in_place_is_noticed_without_being_told() {
        // As `a_changed_matrix_is_refactorised`, but without `matrix_changed`: the solver keeps a
        // copy of the matrix and compares it on every solve.
        let mut a = two_row_matrix();
        let mut solver = DualSimplex::new(2, 3);
        let mut basis = Basis::default();
        let mut x = [0.0; 3];
        let out = solver.solve_warm(&two_row_problem(&a), &mut basis, &mut x);
        assert!((out.objective - 1.5).abs() < 1e-12, "{x:?}");
        a[(0, 2)] = 2.0;
        let out = solver.solve_warm(&two_row_problem(&a), &mut basis, &mut x);
        assert_eq!(out.status, LpStatus::Optimal);
        assert!((out.objective - 1.25).abs() < 1e-12, "{x:?}");
        let cold = solver.solve(&two_row_problem(&a), &mut x);
        assert!((cold.objective - 1.25).abs() < 1e-12, "{x:?}");
    }

    #[test]
    fn a_promised_unchanged_matrix_counts_only_against_the_matrix_last_taken_over() {
        let mut a = two_row_matrix();
        let mut solver = DualSimplex::new(2, 3);
        let mut basis = Basis::default();
        let mut x = [0.0; 3];
        solver.solve_warm(&two_row_problem(&a), &mut basis, &mut x);
        // A true promise: the same LP again, same optimum (x2 = 1 realises both rows).
        solver.matrix_unchanged();
        let out = solver.solve_warm(&two_row_problem(&a), &mut basis, &mut x);
        assert!((out.objective - 1.5).abs() < 1e-12, "{x:?}");
        // The matrix changes, but the solve that sees it is rejected before taking it over
        // (non-finite b): a promise then refers to a matrix the solver never copied.
        a[(0, 2)] = 2.0;
        let bad_b = [f64::NAN, 1.0];
        let rejected = LpProblem {
            b: &bad_b,
            ..two_row_problem(&a)
        };
        assert_eq!(solver.solve(&rejected, &mut x).status, LpStatus::Failed);
        solver.matrix_unchanged();
        let out = solver.solve_warm(&two_row_problem(&a), &mut basis, &mut x);
        assert_eq!(out.status, LpStatus::Optimal);
        // x = (0, 0.5, 0.5) costs 1.25 on the changed matrix.
        assert!((out.objective - 1.25).abs() < 1e-12, "{x:?}");
    }

    #[test]
    #[cfg(debug_assertions)]
    #[should_panic(expected = "matrix_unchanged was promised, but the matrix changed")]
    fn debug_builds_catch_a_false_unchanged_matrix_promise() {
        let mut a = two_row_matrix();
        let mut solver = DualSimplex::new(2, 3);
        let mut x = [0.0; 3];
        solver.solve(&two_row_problem(&a), &mut x);
        a[(0, 2)] = 2.0;
        solver.matrix_unchanged();
        solver.solve(&two_row_problem(&a), &mut x);
    }

    #[test]
    #[cfg(debug_assertions)]
    #[should_panic(expected = "bounds_and_costs_unchanged was promised, but they changed")]
    fn debug_builds_catch_a_false_unchanged_bounds_promise() {
        let a = two_row_matrix();
        let mut solver = DualSimplex::new(2, 3);
        let mut x = [0.0; 3];
        solver.solve(&two_row_problem(&a), &mut x);
        let hi = [10.0, 10.0, 0.5];
        solver.bounds_and_costs_unchanged();
        solver.solve(
            &LpProblem {
                hi: &hi,
                ..two_row_problem(&a)
            },
            &mut x,
        );
    }

    #[test]
    fn kept_bounds_and_costs_give_the_same_solve_and_changed_ones_are_taken_over() {
        // A true promise: the same optimum; then new bounds without a promise are used (x2 is
        // capped at 0.5, so x0 = x1 = 0.5 make up the rest: 0.5 + 0.5 + 0.75 = 1.75).
        let a = two_row_matrix();
        let mut solver = DualSimplex::new(2, 3);
        let mut x = [0.0; 3];
        let first = solver.solve(&two_row_problem(&a), &mut x);
        solver.bounds_and_costs_unchanged();
        let again = solver.solve(&two_row_problem(&a), &mut x);
        assert_eq!(first, again);
        let hi = [10.0, 10.0, 0.5];
        let capped = solver.solve(
            &LpProblem {
                hi: &hi,
                ..two_row_problem(&a)
            },
            &mut x,
        );
        assert!((capped.objective - 1.75).abs() < 1e-12, "{x:?}");
    }

    #[test]
    fn a_changed_matrix_is_refactorised() {
        // Same storage, entries changed in place (an allocator after update_geometry).
        let mut a = two_row_matrix();
        let mut solver = DualSimplex::new(2, 3);
        let mut basis = Basis::default();
        let mut x = [0.0; 3];
        let out = solver.solve_warm(&two_row_problem(&a), &mut basis, &mut x);
        assert_eq!(out.status, LpStatus::Optimal);
        assert!((x[2] - 1.0).abs() < 1e-12, "{x:?}");
        a[(0, 2)] = 2.0;
        solver.matrix_changed();
        let out = solver.solve_warm(&two_row_problem(&a), &mut basis, &mut x);
        assert_eq!(out.status, LpStatus::Optimal);
        // Now x2 = 0.5 would give (1, 0.5): x = (0, 0.5, 0.5) costs 1.25 < 1.5.
        assert!((out.objective - 1.25).abs() < 1e-12, "{x:?}");
    }
    #[test]
    fn bound_change_penalties_never_exceed_the_rise_of_the_child_optimum() {
        // Children of random LPs: one column's bounds narrowed past its optimal value. The
        // penalty must lie below the child's optimum rise (interior-point reference), be +inf
        // only for infeasible children, and be tight for some (one dual step is often all).
        let mut rng = ChaCha8Rng::seed_from_u64(41);
        let mut solver = DualSimplex::new(6, 100);
        let mut reference = ClarabelLp::new();
        let (mut positive, mut tight, mut infinite) = (0, 0, 0);
        for case_index in 0..150 {
            let case = random_case(&mut rng, true);
            let n = case.c.len();
            let mut x = vec![0.0; n];
            let parent = solver.solve(&case.problem(), &mut x);
            if parent.status != LpStatus::Optimal {
                continue;
            }
            for _ in 0..4 {
                let j = rng.gen_range(0..n);
                let (lo, hi, v) = (case.lo[j], case.hi[j], x[j]);
                let (new_lo, new_hi) = if rng.gen_bool(0.5) && v > lo + 1e-6 {
                    (lo, lo + rng.gen_range(0.0..0.9) * (v - lo))
                } else if v < hi - 1e-6 {
                    (hi - rng.gen_range(0.0..0.9) * (hi - v), hi)
                } else {
                    continue;
                };
                if new_hi - new_lo < 1e-6 {
                    continue;
                }
                let penalty = solver
                    .bound_change_penalty(j, new_lo, new_hi)
                    .expect("the last solve was optimal");
                let child = case.clone_with_bounds(j, new_lo, new_hi);
                let mut xc = vec![0.0; n];
                let out = reference.solve(&child.problem(), &mut xc);
                let scale = 1.0 + parent.objective.abs();
                if penalty.is_infinite() {
                    infinite += 1;
                    assert_eq!(
                        out.status,
                        LpStatus::Infeasible,
                        "case {case_index} col {j}"
                    );
                    continue;
                }
                if out.status != LpStatus::Optimal {
                    continue;
                }
                let rise = out.objective - parent.objective;
                assert!(penalty >= 0.0);
                assert!(
                    penalty <= rise + 1e-6 * scale,
                    "case {case_index} col {j}: penalty {penalty} above rise {rise}"
                );
                positive += usize::from(penalty > 1e-6 * scale);
                tight +=
                    usize::from(penalty > 1e-6 * scale && (rise - penalty).abs() <= 1e-6 * scale);
            }
        }
        assert!(
            positive > 50 && tight > 10,
            "positive {positive}, tight {tight}, inf {infinite}"
        );
    }
}
