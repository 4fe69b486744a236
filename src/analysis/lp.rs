//! The linear programs of chapter 3, brought to the crate's bounded equality form
//! (`min c'x, A x = b, lo <= x <= hi`, see [`crate::solver`]) with slack columns for inequalities:
//!
//! - LP 3.6 (form-closure index): `x = [u, d, s]`, `B u = 0`, `u - d 1 - s = 0`, `-1 <= u <= 1`,
//!   `0 <= d <= 1`, `0 <= s <= 2`, minimise `-d` (the slack `s` turns `u - d >= 0` of eq. 3.6c
//!   into an equality; eq. 3.6e with `A = [-I I]^T`, `h = -1` is the box on `u`);
//! - eq. 3.10 (wrench bounds): `x = [u, t]`, `B_k u - t = 0`, minimise `-+t`;
//! - LP 3.12 (control capability): `x = [u, d]`, `B u - d T_s = 0`, `0 <= u <= u_max`, minimise `-d`;
//! - LP1 / eq. 3.16 (minimum fuel): `B u = T`, `0 <= u <= u_max`, minimise `1'u`.
//!
//! Each program owns its matrices and vectors (built once per worker) and a solver of the chosen
//! [`LpBackend`]; a solve only overwrites the right-hand side or one column.

use crate::solver::clarabel_lp::ClarabelLp;
use crate::solver::simplex::Simplex;
use crate::solver::{LpOutcome, LpProblem, LpSolver, LpStatus};
use nalgebra::DMatrix;
use serde::Serialize;
use std::fmt;
use std::str::FromStr;

/// Which LP solver the analysis uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum LpBackend {
    /// The crate's dense bounded simplex (vertex solutions, no allocation per solve).
    #[default]
    Simplex,
    /// Clarabel interior point, the reference backend.
    Clarabel,
}

impl LpBackend {
    /// A solver for problems up to `max_m` rows and `max_n` variables.
    pub fn solver(self, max_m: usize, max_n: usize) -> Box<dyn LpSolver> {
        match self {
            LpBackend::Simplex => Box::new(Simplex::new(max_m, max_n)),
            LpBackend::Clarabel => Box::new(ClarabelLp::new()),
        }
    }

    /// The interface name.
    pub fn name(self) -> &'static str {
        match self {
            LpBackend::Simplex => "simplex",
            LpBackend::Clarabel => "clarabel",
        }
    }
}

impl fmt::Display for LpBackend {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for LpBackend {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "simplex" => Ok(LpBackend::Simplex),
            "clarabel" => Ok(LpBackend::Clarabel),
            _ => Err(format!(
                "unknown LP backend '{s}' (one of: simplex, clarabel)"
            )),
        }
    }
}

/// Result of one analysis LP.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LpResult {
    /// Optimal objective value of the quantity the program measures.
    Value(f64),
    /// The constraints cannot be met (e.g. a wrench outside the envelope for LP1).
    Infeasible,
    /// Both the chosen backend and the clarabel fallback failed numerically.
    Failed,
}

/// Owned data of one bounded equality LP plus its solvers (the chosen one and clarabel as the
/// fallback when the first reports a numerical failure).
struct OwnedLp {
    a: DMatrix<f64>,
    b: Vec<f64>,
    c: Vec<f64>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    x: Vec<f64>,
    /// `a` and `b` with every row divided by its largest magnitude (what is solved).
    scaled_a: DMatrix<f64>,
    scaled_b: Vec<f64>,
    solver: Box<dyn LpSolver>,
    backend: LpBackend,
}

impl OwnedLp {
    fn new(
        a: DMatrix<f64>,
        c: Vec<f64>,
        lo: Vec<f64>,
        hi: Vec<f64>,
        backend: LpBackend,
    ) -> OwnedLp {
        let (m, n) = a.shape();
        OwnedLp {
            solver: backend.solver(m, n),
            b: vec![0.0; m],
            x: vec![0.0; n],
            scaled_a: a.clone(),
            scaled_b: vec![0.0; m],
            a,
            c,
            lo,
            hi,
            backend,
        }
    }

    /// Solves `A x = b` as `D A x = D b` with `D` scaling every row to a largest magnitude of
    /// one: the same feasible set and optimum, but the solvers' absolute tolerances then mean
    /// the same on force rows and on the torque rows of long arms (with 1e4 m arms, clarabel
    /// failed on 38 % of the LP 3.12 solves and on the torque bounds of eq. 3.10).
    fn solve(&mut self) -> LpOutcome {
        self.scaled_a.copy_from(&self.a);
        self.scaled_b.copy_from_slice(&self.b);
        for (r, mut row) in self.scaled_a.row_iter_mut().enumerate() {
            let largest = row.amax();
            if largest > 0.0 {
                row /= largest;
                self.scaled_b[r] /= largest;
            }
        }
        let problem = LpProblem {
            a: &self.scaled_a,
            b: &self.scaled_b,
            c: &self.c,
            lo: &self.lo,
            hi: &self.hi,
        };
        let outcome = self.solver.solve(&problem, &mut self.x);
        if outcome.status == LpStatus::Failed && self.backend != LpBackend::Clarabel {
            return ClarabelLp::new().solve(&problem, &mut self.x);
        }
        outcome
    }

    /// Solves and maps the outcome through `value` (applied to the optimal objective).
    fn result(&mut self, value: impl Fn(f64) -> f64) -> LpResult {
        let outcome = self.solve();
        match outcome.status {
            LpStatus::Optimal => LpResult::Value(value(outcome.objective)),
            LpStatus::Infeasible => LpResult::Infeasible,
            LpStatus::Failed => LpResult::Failed,
        }
    }
}

/// LP 3.12: the distance `d` to the envelope boundary along a unit direction.
pub struct CapabilityLp {
    lp: OwnedLp,
    n: usize,
}

impl CapabilityLp {
    /// For mapping matrix `b` (m x n) and thrust bound `u_max`.
    pub fn new(b: &DMatrix<f64>, u_max: f64, backend: LpBackend) -> CapabilityLp {
        let (m, n) = b.shape();
        let mut a = DMatrix::zeros(m, n + 1);
        a.view_mut((0, 0), (m, n)).copy_from(b);
        let mut c = vec![0.0; n + 1];
        c[n] = -1.0;
        let mut hi = vec![u_max; n + 1];
        // |B u| <= u_max sum_i |b_i| bounds every reachable distance.
        hi[n] = u_max * b.column_iter().map(|col| col.norm()).sum::<f64>() + 1.0;
        CapabilityLp {
            lp: OwnedLp::new(a, c, vec![0.0; n + 1], hi, backend),
            n,
        }
    }

    /// `max d` subject to `B u = d y`, `0 <= u <= u_max` (eq. 3.12) for the unit direction `y`.
    pub fn distance(&mut self, direction: &[f64]) -> LpResult {
        for (row, &value) in direction.iter().enumerate() {
            self.lp.a[(row, self.n)] = -value;
        }
        self.lp.result(|objective| -objective)
    }
}

/// LP1 (eq. 2.12) as used by eq. 3.16: the minimum fuel `1'u` that produces a wrench.
pub struct FuelLp {
    lp: OwnedLp,
}

impl FuelLp {
    /// For mapping matrix `b` (m x n) and thrust bound `u_max`.
    pub fn new(b: &DMatrix<f64>, u_max: f64, backend: LpBackend) -> FuelLp {
        let n = b.ncols();
        FuelLp {
            lp: OwnedLp::new(
                b.clone(),
                vec![1.0; n],
                vec![0.0; n],
                vec![u_max; n],
                backend,
            ),
        }
    }

    /// `min 1'u` subject to `B u = wrench`, `0 <= u <= u_max`; infeasible outside the envelope.
    pub fn fuel(&mut self, wrench: &[f64]) -> LpResult {
        self.lp.b.copy_from_slice(wrench);
        self.lp.result(|objective| objective)
    }
}

/// LP 3.6: the form-closure index of a mapping matrix.
pub fn form_closure_index(b: &DMatrix<f64>, backend: LpBackend) -> LpResult {
    let (m, n) = b.shape();
    // Columns: u (0..n), d (n), s (n+1..2n+1). Rows: B u = 0 (0..m), u_i - d - s_i = 0 (m..m+n).
    let mut a = DMatrix::zeros(m + n, 2 * n + 1);
    a.view_mut((0, 0), (m, n)).copy_from(b);
    for i in 0..n {
        a[(m + i, i)] = 1.0;
        a[(m + i, n)] = -1.0;
        a[(m + i, n + 1 + i)] = -1.0;
    }
    let mut c = vec![0.0; 2 * n + 1];
    c[n] = -1.0;
    let mut lo = vec![-1.0; n];
    lo.extend(std::iter::repeat(0.0).take(n + 1));
    let mut hi = vec![1.0; n + 1];
    hi.extend(std::iter::repeat(2.0).take(n));
    OwnedLp::new(a, c, lo, hi, backend).result(|objective| -objective)
}

/// The form-closure test of the failure enumeration (section 3.3.5) in feasibility form: does
/// a null vector `B_K u = 0` with every `u_i` in `[1, 1 / tolerance]` exist for the kept columns
/// `K`? Dividing such a `u` by its largest entry gives a point of LP 3.6 with
/// `d >= tolerance`, and an optimum `d >= tolerance` of LP 3.6 divided by `d` gives such a `u`,
/// so the answer is "I_c >= tolerance" without LP 3.6's n extra rows and 2n extra columns
/// (m x k instead of (m + k) x (2k + 1)). One workspace per thread and failure count.
pub struct ClosureFeasibility {
    kept: DMatrix<f64>,
    zeros_m: Vec<f64>,
    zeros_k: Vec<f64>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    x: Vec<f64>,
    solver: Box<dyn LpSolver>,
    backend: LpBackend,
}

impl ClosureFeasibility {
    /// For `m` rows and `k` kept columns, with the closure threshold `tolerance` (> 0).
    pub fn new(m: usize, k: usize, tolerance: f64, backend: LpBackend) -> ClosureFeasibility {
        ClosureFeasibility {
            kept: DMatrix::zeros(m, k),
            zeros_m: vec![0.0; m],
            zeros_k: vec![0.0; k],
            lo: vec![1.0; k],
            hi: vec![1.0 / tolerance; k],
            x: vec![0.0; k],
            solver: backend.solver(m, k),
            backend,
        }
    }

    /// The kept columns `kept` of `b` (exactly k of them), ready for [`Self::holds`].
    pub fn select(&mut self, b: &DMatrix<f64>, kept: impl Iterator<Item = usize>) -> &DMatrix<f64> {
        for (slot, column) in kept.enumerate() {
            self.kept.set_column(slot, &b.column(column));
        }
        &self.kept
    }

    /// `Value(1)` when the selected columns admit such a positive null vector, `Infeasible`
    /// when they do not, `Failed` when both backends fail numerically.
    pub fn holds(&mut self) -> LpResult {
        let problem = LpProblem {
            a: &self.kept,
            b: &self.zeros_m,
            c: &self.zeros_k,
            lo: &self.lo,
            hi: &self.hi,
        };
        let mut outcome = self.solver.solve(&problem, &mut self.x);
        if outcome.status == LpStatus::Failed && self.backend != LpBackend::Clarabel {
            outcome = ClarabelLp::new().solve(&problem, &mut self.x);
        }
        match outcome.status {
            LpStatus::Optimal => LpResult::Value(1.0),
            LpStatus::Infeasible => LpResult::Infeasible,
            LpStatus::Failed => LpResult::Failed,
        }
    }
}

/// The positive-span margin of thruster `i` (eq. 3.5, homogenised): `max x_i` subject to
/// `B x = 0`, `1'x = 1`, `0 <= x <= 1`. It is positive exactly when `-b_i` is a positive
/// combination of the other columns.
pub fn positive_span_margin(b: &DMatrix<f64>, i: usize, backend: LpBackend) -> LpResult {
    let (m, n) = b.shape();
    let mut a = DMatrix::zeros(m + 1, n);
    a.view_mut((0, 0), (m, n)).copy_from(b);
    a.row_mut(m).fill(1.0);
    let mut c = vec![0.0; n];
    c[i] = -1.0;
    let mut lp = OwnedLp::new(a, c, vec![0.0; n], vec![1.0; n], backend);
    lp.b[m] = 1.0;
    lp.result(|objective| -objective)
}

/// Eq. 3.10 for one wrench row `row` of `b`: `(min, max)` of `(B u)_row` over `0 <= u <= u_max`.
pub fn wrench_row_bounds(
    b: &DMatrix<f64>,
    row: usize,
    u_max: f64,
    backend: LpBackend,
) -> (LpResult, LpResult) {
    let n = b.ncols();
    let mut a = DMatrix::zeros(1, n + 1);
    for col in 0..n {
        a[(0, col)] = b[(row, col)];
    }
    a[(0, n)] = -1.0;
    let reach = u_max * b.row(row).abs().sum() + 1.0;
    let mut lo = vec![0.0; n];
    lo.push(-reach);
    let mut hi = vec![u_max; n];
    hi.push(reach);
    let mut c = vec![0.0; n + 1];
    c[n] = 1.0;
    let mut lp = OwnedLp::new(a, c, lo, hi, backend);
    let min = lp.result(|objective| objective);
    lp.c[n] = -1.0;
    let max = lp.result(|objective| -objective);
    (min, max)
}

/// Solves one LP per row of `points` (each `dim` long) in parallel, in order, with one LP
/// workspace per rayon job (`make`), ticking `progress` per finished chunk.
pub fn solve_each<W>(
    points: &[f64],
    dim: usize,
    make: &(dyn Fn() -> W + Sync),
    solve: &(dyn Fn(&mut W, &[f64]) -> LpResult + Sync),
    progress: &indicatif::ProgressBar,
) -> Vec<LpResult> {
    use rayon::prelude::*;
    const CHUNK: usize = 64;
    if dim == 0 {
        return Vec::new();
    }
    points
        .par_chunks(dim * CHUNK)
        .map_init(make, |workspace, chunk| {
            let results: Vec<LpResult> = chunk
                .chunks_exact(dim)
                .map(|point| solve(workspace, point))
                .collect();
            progress.inc(results.len() as u64);
            results
        })
        .collect::<Vec<_>>()
        .into_iter()
        .flatten()
        .collect()
}
