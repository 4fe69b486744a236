//! The small internal solver interface that allocation and analysis are written against.
//!
//! Every linear program here is brought to one bounded equality form
//!
//! ```text
//! min c^T x   subject to   A x = b,   lo <= x <= hi   (lo, hi finite)
//! ```
//!
//! which covers LP1 (eq. 2.12), the MILP node relaxations (eqs. 2.14-2.33, with slack columns
//! for the tolerances of eq. 2.19) and the analysis LPs of chapter 3. Two backends implement
//! [`LpSolver`]: [`clarabel_lp::ClarabelLp`] (interior point, the reference) and the dense
//! bounded simplex kernel in `simplex` (vertex solutions, no allocation per solve).

pub mod clarabel_lp;
pub mod simplex;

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
    /// The solver stopped without a reliable answer (iteration limit, numerical trouble).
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

/// A solver for [`LpProblem`]s of fixed maximal size, reused across solves.
pub trait LpSolver: Send {
    /// Solves `problem`, writing the solution into `x` (length n) when optimal.
    fn solve(&mut self, problem: &LpProblem<'_>, x: &mut [f64]) -> LpOutcome;
}
