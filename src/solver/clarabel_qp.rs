//! Clarabel (interior point) solver for the least-squares QP of [`super::qp`] (eqs. 2.41-2.42):
//! the test oracle of [`super::qp::ActiveSetQp`] and its numerical fallback.
//!
//! The problem is assembled on every solve (it allocates; the per-tick path uses it only when the
//! active-set kernel reports a failure). Fixed variables (`hi_j = 0`) and rows with
//! `row_lo = row_hi` become equalities (zero cone): as two opposite inequalities they would leave
//! the interior point method no strictly feasible interior. Interior-point iterates reach bounds
//! only asymptotically, so [`ClarabelQp::solve`] clamps `u` into its box.

use super::clarabel_lp::tight_settings;
use super::qp::QpData;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use nalgebra::DMatrix;

/// Interior-point QP backend with tight tolerances (1e-10).
#[derive(Debug, Clone)]
pub struct ClarabelQp {
    settings: DefaultSettings<f64>,
}

impl Default for ClarabelQp {
    fn default() -> Self {
        ClarabelQp::new()
    }
}

impl ClarabelQp {
    /// Backend with gap and feasibility tolerances of 1e-10.
    pub fn new() -> ClarabelQp {
        let settings = tight_settings();
        ClarabelQp { settings }
    }

    /// Solves `min 1/2 sum w_i ((B u)_i - t_i)^2 + c^T u` over the bounds of `data` into `u`;
    /// returns the objective, or None when Clarabel does not report a solution.
    pub fn solve(
        &self,
        b: &DMatrix<f64>,
        weights: &[f64],
        cost: &[f64],
        data: &QpData<'_>,
        u: &mut [f64],
    ) -> Option<f64> {
        let (m, n) = b.shape();
        if weights.len() != m || cost.len() != n || u.len() != n || data.upper.len() != n {
            return None;
        }
        let p = hessian_upper(b, weights);
        let q: Vec<f64> = (0..n)
            .map(|j| {
                cost[j]
                    - (0..m)
                        .map(|i| b[(i, j)] * weights[i] * data.target[i])
                        .sum::<f64>()
            })
            .collect();
        let (a, rhs, cones) = constraints(b, data);
        let mut solver =
            DefaultSolver::new(&p, &q, &a, &rhs, &cones, self.settings.clone()).ok()?;
        solver.solve();
        let solved = matches!(
            solver.solution.status,
            SolverStatus::Solved | SolverStatus::AlmostSolved
        );
        if !solved || solver.solution.x.iter().any(|v| !v.is_finite()) {
            return None;
        }
        for (j, (uj, &x)) in u.iter_mut().zip(&solver.solution.x).enumerate() {
            *uj = x.clamp(0.0, data.upper[j]);
        }
        let quadratic: f64 = (0..m)
            .map(|i| {
                let value: f64 = (0..n).map(|j| b[(i, j)] * u[j]).sum();
                0.5 * weights[i] * (value - data.target[i]).powi(2)
            })
            .sum();
        Some(quadratic + cost.iter().zip(u.iter()).map(|(c, x)| c * x).sum::<f64>())
    }
}

/// Upper triangle of `P = B^T W B`.
fn hessian_upper(b: &DMatrix<f64>, weights: &[f64]) -> CscMatrix<f64> {
    let n = b.ncols();
    let mut colptr = vec![0];
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    for col in 0..n {
        for row in 0..=col {
            let value: f64 = (0..b.nrows())
                .map(|k| b[(k, row)] * weights[k] * b[(k, col)])
                .sum();
            if value != 0.0 {
                rowval.push(row);
                nzval.push(value);
            }
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(n, n, colptr, rowval, nzval)
}

/// One constraint row: coefficients over u (dense), right-hand side, equality or `<=`.
struct Row {
    coefficients: Vec<f64>,
    rhs: f64,
}

/// `[equalities; inequalities]` with their cones: fixed variables and rows with equal bounds as
/// equalities, the rest as `a^T u <= rhs`.
fn constraints(
    b: &DMatrix<f64>,
    data: &QpData<'_>,
) -> (CscMatrix<f64>, Vec<f64>, Vec<SupportedConeT<f64>>) {
    let (m, n) = b.shape();
    let mut equalities = Vec::new();
    let mut inequalities = Vec::new();
    let unit = |j: usize, sign: f64| {
        let mut c = vec![0.0; n];
        c[j] = sign;
        c
    };
    for j in 0..n {
        if data.upper[j] == 0.0 {
            equalities.push(Row {
                coefficients: unit(j, 1.0),
                rhs: 0.0,
            });
        } else {
            inequalities.push(Row {
                coefficients: unit(j, 1.0),
                rhs: data.upper[j],
            });
            inequalities.push(Row {
                coefficients: unit(j, -1.0),
                rhs: 0.0,
            });
        }
    }
    for i in 0..m {
        let row: Vec<f64> = (0..n).map(|j| b[(i, j)]).collect();
        if data.row_lo[i] == data.row_hi[i] {
            equalities.push(Row {
                coefficients: row,
                rhs: data.row_hi[i],
            });
        } else {
            inequalities.push(Row {
                coefficients: row.iter().map(|v| -v).collect(),
                rhs: -data.row_lo[i],
            });
            inequalities.push(Row {
                coefficients: row,
                rhs: data.row_hi[i],
            });
        }
    }
    let mut cones = Vec::new();
    if !equalities.is_empty() {
        cones.push(SupportedConeT::ZeroConeT(equalities.len()));
    }
    if !inequalities.is_empty() {
        cones.push(SupportedConeT::NonnegativeConeT(inequalities.len()));
    }
    let rows: Vec<Row> = equalities.into_iter().chain(inequalities).collect();
    let mut colptr = vec![0];
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    for j in 0..n {
        for (r, row) in rows.iter().enumerate() {
            if row.coefficients[j] != 0.0 {
                rowval.push(r);
                nzval.push(row.coefficients[j]);
            }
        }
        colptr.push(rowval.len());
    }
    let rhs = rows.iter().map(|r| r.rhs).collect();
    (
        CscMatrix::new(rows.len(), n, colptr, rowval, nzval),
        rhs,
        cones,
    )
}
