//! The small internal solver interface that allocation and analysis are written against.
//!
//! Every linear program here is brought to one bounded equality form
//!
//! ```text
//! min c^T x   subject to   A x = b,   lo <= x <= hi   (lo, hi finite)
//! ```
//!
//! which covers LP1 (eq. 2.12), the MILP node relaxations (eqs. 2.14-2.33, with slack columns
//! for the tolerances of eq. 2.19) and the analysis LPs of chapter 3. Three backends implement
//! [`LpSolver`]: [`clarabel_lp::ClarabelLp`] (interior point, the reference), the dense bounded
//! primal simplex in `simplex` (vertex solutions, the previous kernel, kept as a test oracle and a
//! fallback) and the warm-startable bounded dual simplex in `dual_simplex` (vertex solutions,
//! exact duals, a [`Basis`] handle to start from; the kernel of the LP and MILP allocators).
//!
//! Warm starts: [`LpSolver::solve_warm`] starts from a caller-owned [`Basis`] (a previous optimal
//! basis of a problem with the same `A`, different `b`, bounds or costs) and writes the final basis
//! back, so a branch-and-bound child re-solves from its parent's basis and an allocator from the
//! last control tick's. [`LpSolver::solve`] is always a cold start and depends on nothing but its
//! input.

pub mod clarabel_lp;
pub mod clarabel_qp;
pub mod dual_simplex;
pub mod qp;
pub mod simplex;
#[cfg(test)]
pub(crate) mod test_lps;

use nalgebra::DMatrix;

/// A bounded LP in equality form. Dimensions: `a` is m x n, `b` m, `c`, `lo`, `hi` n.
#[derive(Debug, Clone, Copy)]
pub struct LpProblem<'a> {
    pub a: &'a DMatrix<f64>,
    pub b: &'a [f64],
    pub c: &'a [f64],
    pub lo: &'a [f64],
    pub hi: &'a [f64],
}

impl LpProblem<'_> {
    /// Number of variables n.
    pub fn n(&self) -> usize {
        self.a.ncols()
    }
    /// Number of equality rows m.
    pub fn m(&self) -> usize {
        self.a.nrows()
    }
}

/// How a solve ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LpStatus {
    /// `x` holds an optimal solution.
    Optimal,
    /// No `x` satisfies the constraints.
    Infeasible,
    /// The solver stopped without a reliable answer (iteration limit, numerical trouble), or
    /// it stopped because the optimum provably exceeds the limit of
    /// [`LpSolver::set_objective_limit`] ([`LpSolver::stopped_above_limit`]).
    Failed,
}

/// Status plus objective value of a solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LpOutcome {
    pub status: LpStatus,
    /// `c^T x` at the returned point (NaN unless optimal).
    pub objective: f64,
    /// Iterations (pivots or interior-point steps) used.
    pub iterations: usize,
}

/// A simplex basis of an m x n problem in equality form, owned by the caller: which variable is
/// basic in each row and at which bound every nonbasic variable sits. Variables `0..n` are the
/// problem's columns, `n..n + m` the row logicals a kernel may use (column `e_i`, fixed at 0).
/// An empty basis means "no start information" (a cold start).
///
/// A kernel may also leave its factorisation of the basis in it (`Basis::factor`), so that a
/// later warm start from this basis (a branch-and-bound child starting from its parent's basis)
/// needs no refactorisation; it is only taken over for the very matrix it was computed for.
#[derive(Debug, Clone, Default)]
pub struct Basis {
    /// Basic variable of each row.
    pub(crate) head: Vec<usize>,
    /// Per variable: [`Basis::AT_LOWER`], [`Basis::AT_UPPER`] or [`Basis::BASIC`].
    pub(crate) state: Vec<u8>,
    /// The kernel's factorisation of this basis (for the dual simplex: `B^-1`, row-major, row
    /// `i` belonging to `head[i]`), valid when `factor_matrix != 0`.
    pub(crate) factor: Vec<f64>,
    /// Identity of the matrix `factor` belongs to (0: no factor).
    pub(crate) factor_matrix: u64,
    /// Updates applied to `factor` since it was computed from scratch.
    pub(crate) factor_age: usize,
}

impl PartialEq for Basis {
    /// Two bases are equal when they pick the same basic variables and bounds (a stored
    /// factorisation is a cache, not part of the basis).
    fn eq(&self, other: &Basis) -> bool {
        self.head == other.head && self.state == other.state
    }
}

impl Eq for Basis {}

impl Basis {
    pub(crate) const AT_LOWER: u8 = 0;
    pub(crate) const AT_UPPER: u8 = 1;
    pub(crate) const BASIC: u8 = 2;

    /// An empty basis whose buffers fit m rows and n columns (copies then allocate nothing).
    pub fn with_capacity(m: usize, n: usize) -> Basis {
        Basis {
            head: Vec::with_capacity(m),
            state: Vec::with_capacity(n + m),
            factor: Vec::with_capacity(m * m),
            factor_matrix: 0,
            factor_age: 0,
        }
    }

    /// Forgets the basis (the next warm solve starts cold).
    pub fn clear(&mut self) {
        self.head.clear();
        self.state.clear();
        self.factor_matrix = 0;
    }

    /// True when there is no start information.
    pub fn is_empty(&self) -> bool {
        self.head.is_empty()
    }

    /// Copies `other` without allocating when the capacity suffices.
    pub fn copy_from(&mut self, other: &Basis) {
        self.head.clear();
        self.head.extend_from_slice(&other.head);
        self.state.clear();
        self.state.extend_from_slice(&other.state);
        self.factor_matrix = other.factor_matrix;
        if other.factor_matrix != 0 {
            self.factor.clear();
            self.factor.extend_from_slice(&other.factor);
            self.factor_age = other.factor_age;
        }
    }

    /// Appends the basis as numbers (for saved simulation states): row count, variable count,
    /// the basic variable of each row, then each variable's state.
    pub fn encode(&self, out: &mut Vec<f64>) {
        out.push(self.head.len() as f64);
        out.push(self.state.len() as f64);
        out.extend(self.head.iter().map(|&j| j as f64));
        out.extend(self.state.iter().map(|&s| f64::from(s)));
    }

    /// Reads a basis written by [`Basis::encode`] from the front of `data`; returns the number
    /// of values used, or None (basis cleared) when `data` does not hold a consistent basis.
    pub fn decode(&mut self, data: &[f64]) -> Option<usize> {
        self.clear();
        let as_index = |v: f64| (v >= 0.0 && v.fract() == 0.0 && v < 1e9).then_some(v as usize);
        let rows = as_index(*data.first()?)?;
        let variables = as_index(*data.get(1)?)?;
        let used = 2 + rows + variables;
        let body = data.get(2..used)?;
        let head: Option<Vec<usize>> = body[..rows].iter().map(|&v| as_index(v)).collect();
        let state: Option<Vec<u8>> = body[rows..]
            .iter()
            .map(|&v| as_index(v).filter(|&s| s <= 2).map(|s| s as u8))
            .collect();
        let (head, state) = (head?, state?);
        let consistent = head.iter().all(|&j| state.get(j) == Some(&Basis::BASIC))
            && state.iter().filter(|&&s| s == Basis::BASIC).count() == rows;
        if !consistent {
            return None;
        }
        self.head = head;
        self.state = state;
        self.factor_matrix = 0;
        Some(used)
    }
}

/// A solver for [`LpProblem`]s of fixed maximal size, reused across solves.
pub trait LpSolver: Send {
    /// Solves `problem` from scratch, writing the solution into `x` (length n) when optimal.
    fn solve(&mut self, problem: &LpProblem<'_>, x: &mut [f64]) -> LpOutcome;

    /// Solves `problem` starting from `basis` (empty or unfit: a cold start) and, when optimal,
    /// writes the final basis back into it. Backends without warm starts solve cold and clear it.
    fn solve_warm(
        &mut self,
        problem: &LpProblem<'_>,
        basis: &mut Basis,
        x: &mut [f64],
    ) -> LpOutcome {
        basis.clear();
        self.solve(problem, x)
    }

    /// The duals `y` (length m, `c_B^T B^-1`) of the last optimal solve, for which every reduced
    /// cost `c_j - y^T a_j` is >= 0 at a lower and <= 0 at an upper bound; None when the backend
    /// does not provide them. (`&mut`: a backend may compute them only when asked.)
    fn duals(&mut self) -> Option<&[f64]> {
        None
    }

    /// Tells the solver that the entries of the constraint matrix it saw last changed in place
    /// (cached factorisations become invalid).
    fn matrix_changed(&mut self) {}

    /// For the next solve only: its matrix holds the same entries, in the same shape, as the
    /// matrix of the last solve (the caller wrote none since), so the solver need not compare
    /// it with its copy. A false promise gives wrong results.
    fn matrix_unchanged(&mut self) {}

    /// For the next solve only: its bounds `lo`, `hi` and costs `c` hold the same values, bit
    /// for bit, as those of the last solve (LP1 while the availability stays), so the solver
    /// may keep what it derived from them. A false promise gives wrong results.
    fn bounds_and_costs_unchanged(&mut self) {}

    /// For the next solve only: the caller has no use for an optimum above `limit` (a
    /// branch-and-bound cut-off), so the solver may stop once it has proven that, with status
    /// [`LpStatus::Failed`], [`LpSolver::stopped_above_limit`] true and as objective a lower
    /// bound above the limit (`x` not written). Backends that cannot prove it ignore the limit.
    fn set_objective_limit(&mut self, _limit: f64) {}

    /// True when the last solve stopped because its optimum exceeds the objective limit.
    fn stopped_above_limit(&self) -> bool {
        false
    }

    /// A lower bound on the rise of the last optimal solve's objective when column `j`'s bounds
    /// become `[lo, hi]` and nothing else changes (a branch-and-bound child): `+inf` when that
    /// LP is proven infeasible. None when the last solve was not optimal or the backend cannot
    /// tell (0 is then the valid bound).
    fn bound_change_penalty(&mut self, _j: usize, _lo: f64, _hi: f64) -> Option<f64> {
        None
    }

    /// `out[j] = sum_i weights[i] a_ij` for every column `j` of the last solve's matrix (m rows,
    /// `out.len()` columns), the terms summed in row order from the first on, as a sequential
    /// `map(..).sum()` over the rows gives them up to the sign of a zero result (zero weights may
    /// be skipped): the Lagrangian pricing of the branch-and-bound. False (and `out` untouched)
    /// when the backend keeps no copy of that matrix or the shapes differ.
    fn price_columns(&mut self, _weights: &[f64], _out: &mut [f64]) -> bool {
        false
    }
}
