//! Clarabel (interior point) backend of [`LpSolver`]: the reference the simplex kernel is tested
//! against, and the solver for analysis LPs where only objective values matter.
//!
//! Interior-point solutions of degenerate LPs lie inside the optimal face (not at a vertex), so
//! allocation methods that need sparse assignments (LP1's behaviour in Table 2.10) use the
//! simplex kernel instead.

use super::{LpOutcome, LpProblem, LpSolver, LpStatus};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};

/// Clarabel settings of the reference backends: gap and feasibility tolerances 1e-10, at most 200
/// iterations, silent.
pub(crate) fn tight_settings() -> DefaultSettings<f64> {
    DefaultSettingsBuilder::default()
        .verbose(false)
        .tol_gap_abs(1e-10)
        .tol_gap_rel(1e-10)
        .tol_feas(1e-10)
        .max_iter(200)
        .build()
        .expect("static clarabel settings are valid")
}

/// Interior-point LP backend. Builds a Clarabel problem per solve (allocates).
#[derive(Debug, Clone)]
pub struct ClarabelLp {
    settings: DefaultSettings<f64>,
}

impl Default for ClarabelLp {
    fn default() -> Self {
        ClarabelLp::new()
    }
}

impl ClarabelLp {
    /// Backend with tight tolerances (1e-9), as the thesis' solver settings (section 2.5.1).
    pub fn new() -> ClarabelLp {
        let settings = tight_settings();
        ClarabelLp { settings }
    }
}

/// Builds `[A; E; I; -I]` in CSC form with the right-hand side `[b; lo_fixed; hi; -lo]` and the
/// cones `Zero(m + fixed) x Nonneg(2 free)`. A fixed variable (`lo == hi`) becomes an equality
/// row `x_j = lo_j`: as two opposite inequalities it would leave the interior point method no
/// strictly feasible interior and it reports such feasible problems as infeasible.
fn assemble(p: &LpProblem<'_>) -> (CscMatrix<f64>, Vec<f64>, Vec<SupportedConeT<f64>>) {
    let (m, n) = (p.m(), p.n());
    let fixed: Vec<bool> = (0..n).map(|j| p.lo[j] == p.hi[j]).collect();
    let n_fixed = fixed.iter().filter(|f| **f).count();
    let n_free = n - n_fixed;
    let mut colptr = Vec::with_capacity(n + 1);
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    let (mut fixed_row, mut free_row) = (m, m + n_fixed);
    colptr.push(0);
    for (j, &is_fixed) in fixed.iter().enumerate() {
        for i in 0..m {
            let v = p.a[(i, j)];
            if v != 0.0 {
                rowval.push(i);
                nzval.push(v);
            }
        }
        if is_fixed {
            rowval.push(fixed_row);
            nzval.push(1.0);
            fixed_row += 1;
        } else {
            rowval.push(free_row);
            nzval.push(1.0);
            rowval.push(free_row + n_free);
            nzval.push(-1.0);
            free_row += 1;
        }
        colptr.push(rowval.len());
    }
    let a = CscMatrix::new(m + n_fixed + 2 * n_free, n, colptr, rowval, nzval);
    let mut rhs = Vec::with_capacity(m + n_fixed + 2 * n_free);
    rhs.extend_from_slice(p.b);
    rhs.extend((0..n).filter(|&j| fixed[j]).map(|j| p.lo[j]));
    rhs.extend((0..n).filter(|&j| !fixed[j]).map(|j| p.hi[j]));
    rhs.extend((0..n).filter(|&j| !fixed[j]).map(|j| -p.lo[j]));
    let cones = vec![
        SupportedConeT::ZeroConeT(m + n_fixed),
        SupportedConeT::NonnegativeConeT(2 * n_free),
    ];
    (a, rhs, cones)
}

/// `max_i |(A x - b)_i|`.
fn equality_residual(p: &LpProblem<'_>, x: &[f64]) -> f64 {
    (0..p.m())
        .map(|i| ((0..p.n()).map(|j| p.a[(i, j)] * x[j]).sum::<f64>() - p.b[i]).abs())
        .fold(0.0, f64::max)
}

impl LpSolver for ClarabelLp {
    fn solve(&mut self, problem: &LpProblem<'_>, x: &mut [f64]) -> LpOutcome {
        let n = problem.n();
        let failed = LpOutcome {
            status: LpStatus::Failed,
            objective: f64::NAN,
            iterations: 0,
        };
        if problem.lo.iter().zip(problem.hi).any(|(l, h)| l > h) {
            return LpOutcome {
                status: LpStatus::Infeasible,
                ..failed
            };
        }
        let p = CscMatrix::<f64>::zeros((n, n));
        let (a, rhs, cones) = assemble(problem);
        let Ok(mut solver) =
            DefaultSolver::new(&p, problem.c, &a, &rhs, &cones, self.settings.clone())
        else {
            return failed;
        };
        solver.solve();
        let iterations = solver.info.iterations as usize;
        match solver.solution.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => {
                for (xi, (&s, (&lo, &hi))) in x.iter_mut().zip(
                    solver
                        .solution
                        .x
                        .iter()
                        .zip(problem.lo.iter().zip(problem.hi)),
                ) {
                    *xi = s.clamp(lo, hi);
                }
                // An interior-point "solved" on a nearly infeasible problem can leave a visible
                // equality residual; such an answer is not reliable.
                let scale = 1.0 + problem.b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                if equality_residual(problem, x) > 1e-6 * scale {
                    return LpOutcome {
                        iterations,
                        ..failed
                    };
                }
                let objective = problem.c.iter().zip(x.iter()).map(|(c, v)| c * v).sum();
                LpOutcome {
                    status: LpStatus::Optimal,
                    objective,
                    iterations,
                }
            }
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => LpOutcome {
                status: LpStatus::Infeasible,
                objective: f64::NAN,
                iterations,
            },
            _ => LpOutcome {
                iterations,
                ..failed
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    #[test]
    fn solves_a_small_lp() {
        // min x1 + 2 x2  s.t.  x1 - x2 = 1,  0 <= x <= 5  ->  x = (1, 0), objective 1
        let a = DMatrix::from_row_slice(1, 2, &[1.0, -1.0]);
        let problem = LpProblem {
            a: &a,
            b: &[1.0],
            c: &[1.0, 2.0],
            lo: &[0.0, 0.0],
            hi: &[5.0, 5.0],
        };
        let mut x = [0.0; 2];
        let out = ClarabelLp::new().solve(&problem, &mut x);
        assert_eq!(out.status, LpStatus::Optimal);
        assert!(
            (out.objective - 1.0).abs() < 1e-7 && (x[0] - 1.0).abs() < 1e-7,
            "{x:?}"
        );
    }

    #[test]
    fn reports_infeasibility() {
        let a = DMatrix::from_row_slice(1, 2, &[1.0, 1.0]);
        let problem = LpProblem {
            a: &a,
            b: &[20.0],
            c: &[1.0, 1.0],
            lo: &[0.0, 0.0],
            hi: &[5.0, 5.0],
        };
        let mut x = [0.0; 2];
        assert_eq!(
            ClarabelLp::new().solve(&problem, &mut x).status,
            LpStatus::Infeasible
        );
    }

    #[test]
    fn fixed_variables_stay_feasible() {
        // min x1 + x2 + x3  s.t.  x1 - x2 + x3 = 1,  x2 fixed at 2, x3 fixed at 0  ->  x1 = 3
        let a = DMatrix::from_row_slice(1, 3, &[1.0, -1.0, 1.0]);
        let problem = LpProblem {
            a: &a,
            b: &[1.0],
            c: &[1.0, 1.0, 1.0],
            lo: &[0.0, 2.0, 0.0],
            hi: &[5.0, 2.0, 0.0],
        };
        let mut x = [0.0; 3];
        let out = ClarabelLp::new().solve(&problem, &mut x);
        assert_eq!(out.status, LpStatus::Optimal);
        assert!(
            (x[0] - 3.0).abs() < 1e-7 && x[1] == 2.0 && x[2] == 0.0,
            "{x:?}"
        );
    }
}
