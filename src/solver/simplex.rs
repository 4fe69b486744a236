//! Dense bounded-variable primal simplex: the [`LpSolver`] that returns vertex (basic) solutions.
//!
//! Solves `min c^T x  s.t.  A x = b,  lo <= x <= hi` (finite bounds) for the small LPs of the TMF:
//! LP1 (eq. 2.12), the MILP node relaxations (eqs. 2.14-2.33) and the analysis LPs of chapter 3.
//! A vertex matters here: the LP1 polytope of a redundant layout such as ref24 is highly degenerate,
//! and only a basic solution is as sparse as the thesis' simplex results (Table 2.10, LP1 assigns
//! 9.86 thrusters on average); an interior-point solution spreads thrust over the optimal face.
//!
//! Method (revised simplex with an explicit m x m basis inverse, m <= 6 in practice):
//! - Phase I: every structural variable starts at the bound of smaller magnitude and one artificial
//!   per row absorbs the residual `b - A x_N`; minimising the sum of artificials either reaches zero
//!   (feasible) or proves infeasibility. Phase II fixes the artificials at zero and minimises `c^T x`.
//! - Bounded variables: nonbasic variables sit at a bound, the ratio test includes the entering
//!   variable's own bound flip.
//! - Dantzig pricing; after `DEGENERATE_STREAK_FOR_BLAND` degenerate pivots in a row, Bland's rule
//!   (smallest index enters and leaves) until a step makes progress, which prevents cycling.
//! - The basis inverse is updated by an elementary (eta) row operation per pivot and refactorised
//!   from the original columns every `REFACTOR_INTERVAL` pivots, which also recomputes `x_B`.
//!
//! All workspace is sized in [`Simplex::new`]; `solve` allocates only for problems larger than that.

use super::{LpOutcome, LpProblem, LpSolver, LpStatus};

/// Entries of the pivot column smaller than this are not used as pivots.
const PIVOT_TOLERANCE: f64 = 1e-9;
/// Reduced-cost tolerance, relative to `1 + max |c|`.
const OPTIMALITY_TOLERANCE: f64 = 1e-9;
/// Primal feasibility tolerance, relative to `1 + max |b|`.
const FEASIBILITY_TOLERANCE: f64 = 1e-9;
/// Step lengths below this count as degenerate pivots.
const DEGENERATE_STEP: f64 = 1e-12;
/// Ratios this close to the minimum count as ties in the ratio test.
const RATIO_TIE: f64 = 1e-12;
/// Consecutive degenerate pivots after which Bland's rule takes over.
const DEGENERATE_STREAK_FOR_BLAND: usize = 25;
/// Pivots between two refactorisations of the basis inverse.
const REFACTOR_INTERVAL: usize = 20;
/// Smallest pivot accepted when refactorising the basis (otherwise the basis counts as singular).
const SINGULAR_PIVOT: f64 = 1e-11;

/// Where a variable is in the current basis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum VarState {
    Basic,
    AtLower,
    AtUpper,
}

/// How one simplex phase ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum PhaseEnd {
    Optimal,
    /// Iteration limit, singular basis or an unbounded ray (impossible with finite bounds).
    Failed,
}

/// The entering variable's step: either a basic variable leaves (row) or the entering one flips
/// to its other bound.
#[derive(Debug, Clone, Copy)]
struct Step {
    theta: f64,
    leaving_row: Option<usize>,
}

/// Dense bounded primal simplex with preallocated workspace. Variables `0..n` are the problem's,
/// `n..n+m` the Phase I artificials (artificial `i` has column `sign_i e_i`).
#[derive(Debug, Clone)]
pub struct Simplex {
    m: usize,
    n: usize,
    max_iterations: Option<usize>,
    /// Row-major basis inverse, m x m.
    binv: Vec<f64>,
    /// Row-major `[B | I]` scratch for Gauss-Jordan refactorisation, m x 2m.
    factor: Vec<f64>,
    /// Basic variable of each row.
    head: Vec<usize>,
    state: Vec<VarState>,
    x: Vec<f64>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    cost: Vec<f64>,
    artificial_sign: Vec<f64>,
    /// Duals `y^T = c_B^T B^-1`.
    y: Vec<f64>,
    /// Pivot column `B^-1 a_q`.
    alpha: Vec<f64>,
    /// Scratch of length m.
    residual: Vec<f64>,
    pivots_since_refactor: usize,
    iterations: usize,
}

impl Simplex {
    /// A solver whose workspace fits problems up to `max_m` rows and `max_n` variables.
    pub fn new(max_m: usize, max_n: usize) -> Simplex {
        let mut simplex = Simplex {
            m: 0,
            n: 0,
            max_iterations: None,
            binv: Vec::new(),
            factor: Vec::new(),
            head: Vec::new(),
            state: Vec::new(),
            x: Vec::new(),
            lo: Vec::new(),
            hi: Vec::new(),
            cost: Vec::new(),
            artificial_sign: Vec::new(),
            y: Vec::new(),
            alpha: Vec::new(),
            residual: Vec::new(),
            pivots_since_refactor: 0,
            iterations: 0,
        };
        simplex.resize(max_m, max_n);
        simplex
    }

    /// Overrides the iteration limit (default `max(500, 20 (n + m))` per solve).
    pub fn with_max_iterations(mut self, limit: usize) -> Simplex {
        self.max_iterations = Some(limit);
        self
    }

    /// Sets the working dimensions; reallocates only when they exceed the capacity.
    fn resize(&mut self, m: usize, n: usize) {
        self.m = m;
        self.n = n;
        self.binv.resize(m * m, 0.0);
        self.factor.resize(2 * m * m, 0.0);
        self.head.resize(m, 0);
        self.state.resize(n + m, VarState::AtLower);
        for v in [&mut self.x, &mut self.lo, &mut self.hi, &mut self.cost] {
            v.resize(n + m, 0.0);
        }
        for v in [
            &mut self.artificial_sign,
            &mut self.y,
            &mut self.alpha,
            &mut self.residual,
        ] {
            v.resize(m, 0.0);
        }
    }

    /// Entry `row` of column `j` (structural or artificial).
    fn entry(&self, p: &LpProblem<'_>, row: usize, j: usize) -> f64 {
        if j < self.n {
            p.a[(row, j)]
        } else if j - self.n == row {
            self.artificial_sign[row]
        } else {
            0.0
        }
    }

    /// `y^T a_j`.
    fn dual_times_column(&self, p: &LpProblem<'_>, j: usize) -> f64 {
        if j < self.n {
            (0..self.m).map(|i| self.y[i] * p.a[(i, j)]).sum()
        } else {
            let row = j - self.n;
            self.y[row] * self.artificial_sign[row]
        }
    }

    /// Phase I start: structurals at their smaller-magnitude bound, artificials basic.
    fn initialise(&mut self, p: &LpProblem<'_>) {
        let (m, n) = (self.m, self.n);
        for j in 0..n {
            self.lo[j] = p.lo[j];
            self.hi[j] = p.hi[j];
            let at_upper = p.hi[j].abs() < p.lo[j].abs();
            self.state[j] = if at_upper {
                VarState::AtUpper
            } else {
                VarState::AtLower
            };
            self.x[j] = if at_upper { p.hi[j] } else { p.lo[j] };
            self.cost[j] = 0.0;
        }
        for i in 0..m {
            let r = p.b[i] - (0..n).map(|j| p.a[(i, j)] * self.x[j]).sum::<f64>();
            let k = n + i;
            self.artificial_sign[i] = if r >= 0.0 { 1.0 } else { -1.0 };
            self.lo[k] = 0.0;
            self.hi[k] = f64::INFINITY;
            self.x[k] = r.abs();
            self.cost[k] = 1.0;
            self.state[k] = VarState::Basic;
            self.head[i] = k;
        }
        self.binv.fill(0.0);
        for i in 0..m {
            self.binv[i * m + i] = self.artificial_sign[i];
        }
        self.pivots_since_refactor = 0;
    }

    /// Recomputes `B^-1` from the basic columns (Gauss-Jordan, partial pivoting) and `x_B` from
    /// the nonbasic values. False when the basis is numerically singular.
    fn refactor(&mut self, p: &LpProblem<'_>) -> bool {
        let m = self.m;
        let w = 2 * m;
        for i in 0..m {
            for k in 0..m {
                self.factor[i * w + k] = self.entry(p, i, self.head[k]);
                self.factor[i * w + m + k] = if i == k { 1.0 } else { 0.0 };
            }
        }
        for col in 0..m {
            let pivot_row = (col..m)
                .max_by(|&a, &b| {
                    self.factor[a * w + col]
                        .abs()
                        .total_cmp(&self.factor[b * w + col].abs())
                })
                .unwrap_or(col);
            let pivot = self.factor[pivot_row * w + col];
            if pivot.abs() < SINGULAR_PIVOT {
                return false;
            }
            for k in 0..w {
                self.factor.swap(col * w + k, pivot_row * w + k);
            }
            for k in 0..w {
                self.factor[col * w + k] /= pivot;
            }
            for i in (0..m).filter(|&i| i != col) {
                let f = self.factor[i * w + col];
                if f != 0.0 {
                    for k in 0..w {
                        self.factor[i * w + k] -= f * self.factor[col * w + k];
                    }
                }
            }
        }
        // Row `col` of the reduced factor belongs to basis position `col`, so rows of B^-1 match head.
        for i in 0..m {
            for k in 0..m {
                self.binv[i * m + k] = self.factor[i * w + m + k];
            }
        }
        self.recompute_basic_values(p);
        self.pivots_since_refactor = 0;
        true
    }

    /// `x_B = B^-1 (b - A_N x_N)`.
    fn recompute_basic_values(&mut self, p: &LpProblem<'_>) {
        let m = self.m;
        for i in 0..m {
            let mut r = p.b[i];
            for j in 0..self.n + m {
                if self.state[j] != VarState::Basic && self.x[j] != 0.0 {
                    r -= self.entry(p, i, j) * self.x[j];
                }
            }
            self.residual[i] = r;
        }
        for i in 0..m {
            let value = (0..m)
                .map(|k| self.binv[i * m + k] * self.residual[k])
                .sum();
            self.x[self.head[i]] = value;
        }
    }

    fn compute_duals(&mut self) {
        let m = self.m;
        for k in 0..m {
            self.y[k] = (0..m)
                .map(|i| self.cost[self.head[i]] * self.binv[i * m + k])
                .sum();
        }
    }

    /// The entering variable and its direction (+1 increase, -1 decrease), or None at optimality.
    fn price(&self, p: &LpProblem<'_>, bland: bool, tolerance: f64) -> Option<(usize, f64)> {
        let mut best: Option<(usize, f64, f64)> = None;
        for j in 0..self.n + self.m {
            let state = self.state[j];
            if state == VarState::Basic || self.hi[j] <= self.lo[j] {
                continue;
            }
            let reduced = self.cost[j] - self.dual_times_column(p, j);
            let direction = match state {
                VarState::AtLower if reduced < -tolerance => 1.0,
                VarState::AtUpper if reduced > tolerance => -1.0,
                _ => continue,
            };
            if bland {
                return Some((j, direction));
            }
            let improves = match best {
                None => true,
                Some((_, _, score)) => reduced.abs() > score,
            };
            if improves {
                best = Some((j, direction, reduced.abs()));
            }
        }
        best.map(|(j, direction, _)| (j, direction))
    }

    /// `alpha = B^-1 a_q`.
    fn compute_pivot_column(&mut self, p: &LpProblem<'_>, q: usize) {
        let m = self.m;
        for i in 0..m {
            self.alpha[i] = if q < self.n {
                (0..m).map(|k| self.binv[i * m + k] * p.a[(k, q)]).sum()
            } else {
                let row = q - self.n;
                self.binv[i * m + row] * self.artificial_sign[row]
            };
        }
    }

    /// Ratio test for entering `q` moving in `direction`; None if the step is unbounded.
    fn ratio_test(&self, q: usize, direction: f64, bland: bool) -> Option<Step> {
        let flip = self.hi[q] - self.lo[q];
        let mut min_ratio = flip;
        for i in 0..self.m {
            if let Some(ratio) = self.row_ratio(i, direction) {
                min_ratio = min_ratio.min(ratio);
            }
        }
        if !min_ratio.is_finite() {
            return None;
        }
        if flip <= min_ratio + RATIO_TIE {
            return Some(Step {
                theta: flip,
                leaving_row: None,
            });
        }
        let mut chosen: Option<usize> = None;
        for i in 0..self.m {
            let Some(ratio) = self.row_ratio(i, direction) else {
                continue;
            };
            if ratio > min_ratio + RATIO_TIE {
                continue;
            }
            let better = match chosen {
                None => true,
                Some(c) if bland => self.head[i] < self.head[c],
                Some(c) => self.alpha[i].abs() > self.alpha[c].abs(),
            };
            if better {
                chosen = Some(i);
            }
        }
        chosen.map(|row| Step {
            theta: min_ratio.max(0.0),
            leaving_row: Some(row),
        })
    }

    /// Step length at which basic variable of `row` reaches a bound, if it moves.
    fn row_ratio(&self, row: usize, direction: f64) -> Option<f64> {
        let rate = -direction * self.alpha[row];
        let basic = self.head[row];
        let value = self.x[basic];
        if rate < -PIVOT_TOLERANCE {
            Some(((value - self.lo[basic]) / -rate).max(0.0))
        } else if rate > PIVOT_TOLERANCE && self.hi[basic].is_finite() {
            Some(((self.hi[basic] - value) / rate).max(0.0))
        } else {
            None
        }
    }

    /// Moves along the edge by `step` and updates the basis.
    fn apply_step(&mut self, q: usize, direction: f64, step: Step) {
        let m = self.m;
        self.x[q] += direction * step.theta;
        for i in 0..m {
            self.x[self.head[i]] -= direction * step.theta * self.alpha[i];
        }
        let Some(r) = step.leaving_row else {
            let (state, value) = if direction > 0.0 {
                (VarState::AtUpper, self.hi[q])
            } else {
                (VarState::AtLower, self.lo[q])
            };
            self.state[q] = state;
            self.x[q] = value;
            return;
        };
        let leaving = self.head[r];
        let moving_down = -direction * self.alpha[r] < 0.0;
        let (state, value) = if moving_down {
            (VarState::AtLower, self.lo[leaving])
        } else {
            (VarState::AtUpper, self.hi[leaving])
        };
        self.state[leaving] = state;
        self.x[leaving] = value;
        self.state[q] = VarState::Basic;
        self.head[r] = q;
        let pivot = self.alpha[r];
        for k in 0..m {
            self.binv[r * m + k] /= pivot;
        }
        for i in (0..m).filter(|&i| i != r) {
            let f = self.alpha[i];
            if f != 0.0 {
                for k in 0..m {
                    self.binv[i * m + k] -= f * self.binv[r * m + k];
                }
            }
        }
        self.pivots_since_refactor += 1;
    }

    /// Runs simplex iterations on the current cost until optimal or the iteration budget is spent.
    fn run_phase(&mut self, p: &LpProblem<'_>, limit: usize, tolerance: f64) -> PhaseEnd {
        let mut degenerate_streak = 0;
        loop {
            if self.pivots_since_refactor >= REFACTOR_INTERVAL && !self.refactor(p) {
                return PhaseEnd::Failed;
            }
            self.compute_duals();
            let bland = degenerate_streak >= DEGENERATE_STREAK_FOR_BLAND;
            let Some((q, direction)) = self.price(p, bland, tolerance) else {
                return PhaseEnd::Optimal;
            };
            if self.iterations >= limit {
                return PhaseEnd::Failed;
            }
            self.iterations += 1;
            self.compute_pivot_column(p, q);
            let Some(step) = self.ratio_test(q, direction, bland) else {
                return PhaseEnd::Failed;
            };
            if step.theta < DEGENERATE_STEP {
                degenerate_streak += 1;
            } else {
                degenerate_streak = 0;
            }
            self.apply_step(q, direction, step);
        }
    }

    /// Sum of the artificials (the Phase I objective).
    fn infeasibility(&self) -> f64 {
        (self.n..self.n + self.m).map(|k| self.x[k].abs()).sum()
    }

    /// True when every variable is within its bounds and `A x = b`, up to `tolerance`.
    fn is_primal_feasible(&self, p: &LpProblem<'_>, tolerance: f64) -> bool {
        let bounds_ok = (0..self.n + self.m)
            .all(|j| self.x[j] >= self.lo[j] - tolerance && self.x[j] <= self.hi[j] + tolerance);
        let rows_ok = (0..self.m).all(|i| {
            let ax: f64 = (0..self.n).map(|j| p.a[(i, j)] * self.x[j]).sum();
            (ax - p.b[i]).abs() <= tolerance
        });
        bounds_ok && rows_ok
    }

    /// Two-phase solve on validated input.
    fn solve_checked(&mut self, p: &LpProblem<'_>, x: &mut [f64]) -> LpStatus {
        let b_scale = 1.0 + p.b.iter().fold(0.0f64, |acc, v| acc.max(v.abs()));
        let c_scale = 1.0 + p.c.iter().fold(0.0f64, |acc, v| acc.max(v.abs()));
        let feasibility = FEASIBILITY_TOLERANCE * b_scale;
        let limit = self
            .max_iterations
            .unwrap_or_else(|| (20 * (self.n + self.m)).max(500));
        self.initialise(p);
        if self.run_phase(p, limit, OPTIMALITY_TOLERANCE) == PhaseEnd::Failed || !self.refactor(p) {
            return LpStatus::Failed;
        }
        if self.infeasibility() > feasibility {
            return LpStatus::Infeasible;
        }
        for k in self.n..self.n + self.m {
            self.hi[k] = 0.0;
            self.cost[k] = 0.0;
        }
        self.cost[..self.n].copy_from_slice(p.c);
        if self.run_phase(p, limit, OPTIMALITY_TOLERANCE * c_scale) == PhaseEnd::Failed
            || !self.refactor(p)
            || !self.is_primal_feasible(p, 10.0 * feasibility)
        {
            return LpStatus::Failed;
        }
        for (j, xj) in x.iter_mut().enumerate() {
            *xj = self.x[j].clamp(self.lo[j], self.hi[j]);
        }
        LpStatus::Optimal
    }
}

/// True when the dimensions agree and the data are finite (bounds included).
fn is_well_formed(p: &LpProblem<'_>, x_len: usize) -> bool {
    let (m, n) = (p.m(), p.n());
    p.b.len() == m
        && p.c.len() == n
        && p.lo.len() == n
        && p.hi.len() == n
        && x_len == n
        && p.a
            .iter()
            .chain(p.b)
            .chain(p.c)
            .chain(p.lo)
            .chain(p.hi)
            .all(|v| v.is_finite())
}

impl LpSolver for Simplex {
    fn solve(&mut self, problem: &LpProblem<'_>, x: &mut [f64]) -> LpOutcome {
        let mut outcome = LpOutcome {
            status: LpStatus::Failed,
            objective: f64::NAN,
            iterations: 0,
        };
        if !is_well_formed(problem, x.len()) {
            return outcome;
        }
        if problem.lo.iter().zip(problem.hi).any(|(l, h)| l > h) {
            outcome.status = LpStatus::Infeasible;
            return outcome;
        }
        self.resize(problem.m(), problem.n());
        self.iterations = 0;
        outcome.status = self.solve_checked(problem, x);
        outcome.iterations = self.iterations;
        if outcome.status == LpStatus::Optimal {
            outcome.objective = problem.c.iter().zip(x.iter()).map(|(c, v)| c * v).sum();
        }
        outcome
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::clarabel_lp::ClarabelLp;
    use crate::solver::test_lps::{max_residual, random_case, strictly_inside_count};
    use nalgebra::DMatrix;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn agrees_with_clarabel_on_random_lps_and_returns_vertices() {
        let mut rng = ChaCha8Rng::seed_from_u64(20);
        let mut simplex = Simplex::new(6, 100);
        let mut reference = ClarabelLp::new();
        for index in 0..400 {
            let case = random_case(&mut rng, index % 4 != 0);
            let problem = case.problem();
            let n = problem.n();
            let mut x = vec![0.0; n];
            let mut x_ref = vec![0.0; n];
            let ours = simplex.solve(&problem, &mut x);
            let theirs = reference.solve(&problem, &mut x_ref);
            let expected = if case.feasible {
                LpStatus::Optimal
            } else {
                LpStatus::Infeasible
            };
            assert_eq!(theirs.status, expected, "case {index}: clarabel");
            assert_eq!(ours.status, expected, "case {index}: simplex");
            if !case.feasible {
                continue;
            }
            let scale = 1.0f64.max(theirs.objective.abs());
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
                "case {index}: {inside} variables strictly inside their bounds, m = {}",
                problem.m()
            );
        }
    }

    #[test]
    fn solves_beales_cycling_example() {
        // Beale's cycling example as given by Bertsimas & Tsitsiklis (Example 3.6): Dantzig's rule
        // with the textbook tie-break cycles on it. Optimum -5/4 at x1 = 3/4, x4 = 1, x6 = 1
        // (also scipy/HiGHS); the upper bounds 100 are never active.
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
        let out = Simplex::new(3, 7).solve(&problem, &mut x);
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
        let out = Simplex::new(3, 3).solve(&problem, &mut x);
        assert_eq!(out.status, LpStatus::Optimal);
        assert!((x[0] - 1.0).abs() < 1e-12 && (x[1] - 1.0).abs() < 1e-12 && x[2] == 1.0);
    }

    #[test]
    fn iteration_limit_gives_failed() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let case = random_case(&mut rng, true);
        let mut x = vec![0.0; case.a.ncols()];
        let out = Simplex::new(6, 100)
            .with_max_iterations(0)
            .solve(&case.problem(), &mut x);
        assert_eq!(out.status, LpStatus::Failed);
    }

    #[test]
    fn bad_input_gives_failed_or_infeasible_without_panicking() {
        let a = DMatrix::from_row_slice(1, 2, &[1.0, 1.0]);
        let mut x = [0.0; 2];
        let mut simplex = Simplex::new(1, 2);
        let nan = LpProblem {
            a: &a,
            b: &[f64::NAN],
            c: &[1.0, 1.0],
            lo: &[0.0, 0.0],
            hi: &[1.0, 1.0],
        };
        assert_eq!(simplex.solve(&nan, &mut x).status, LpStatus::Failed);
        let crossed = LpProblem {
            b: &[1.0],
            lo: &[2.0, 0.0],
            ..nan
        };
        assert_eq!(simplex.solve(&crossed, &mut x).status, LpStatus::Infeasible);
        let mut short = [0.0; 1];
        let ok = LpProblem { b: &[1.0], ..nan };
        assert_eq!(simplex.solve(&ok, &mut short).status, LpStatus::Failed);
    }

    #[test]
    fn grows_beyond_its_initial_capacity() {
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let case = random_case(&mut rng, true);
        let mut x = vec![0.0; case.a.ncols()];
        let out = Simplex::new(1, 1).solve(&case.problem(), &mut x);
        assert_eq!(out.status, LpStatus::Optimal);
        assert!(max_residual(&case, &x) < 1e-8);
    }
}
