//! Independent QP oracle for tests: Clarabel called directly on eqs. 2.41-2.42 with its own
//! assembly of the problem (not the crate's fallback wrapper), in the least-squares form
//! `min 1/2 |r|^2 + k 1^T u  s.t.  r = W^(1/2) (B u - t)` (variables u and r), which keeps the
//! interior point well conditioned although `B^T W B` is singular.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use nalgebra::DMatrix;

/// Clarabel's optimum of `min 1/2 (Bu - t)^T W (Bu - t) + k 1^T u` with `0 <= u <= upper` and
/// the sign rows of eq. 2.42 (`0 <= (Bu)_i <= t_i` or `t_i <= (Bu)_i <= 0`).
pub fn clarabel_objective(b: &DMatrix<f64>, w: &[f64], k: f64, t: &[f64], upper: &[f64]) -> f64 {
    let (m, n) = b.shape();
    let nv = n + m;
    // P = diag(0_n, I_m).
    let mut colptr = vec![0; n + 1];
    let (mut rowval, mut nzval) = (vec![], vec![]);
    for i in 0..m {
        rowval.push(n + i);
        nzval.push(1.0);
        colptr.push(rowval.len());
    }
    let p = CscMatrix::new(nv, nv, colptr, rowval, nzval);
    let mut q = vec![k; n];
    q.extend(std::iter::repeat(0.0).take(m));
    let unit = |j: usize, sign: f64| {
        let mut e = vec![0.0; nv];
        e[j] = sign;
        e
    };
    let mut eq: Vec<(Vec<f64>, f64)> = vec![];
    let mut ineq: Vec<(Vec<f64>, f64)> = vec![];
    for i in 0..m {
        // sqrt(w_i) (B u)_i - r_i = sqrt(w_i) t_i
        let mut row: Vec<f64> = (0..n).map(|j| w[i].sqrt() * b[(i, j)]).collect();
        row.extend((0..m).map(|r| if r == i { -1.0 } else { 0.0 }));
        eq.push((row, w[i].sqrt() * t[i]));
    }
    for (j, &hi) in upper.iter().enumerate() {
        if hi == 0.0 {
            eq.push((unit(j, 1.0), 0.0));
        } else {
            ineq.push((unit(j, 1.0), hi));
            ineq.push((unit(j, -1.0), 0.0));
        }
    }
    for i in 0..m {
        let mut row: Vec<f64> = (0..n).map(|j| b[(i, j)]).collect();
        row.extend(std::iter::repeat(0.0).take(m));
        let neg: Vec<f64> = row.iter().map(|v| -v).collect();
        if t[i] == 0.0 {
            eq.push((row, 0.0));
        } else if t[i] > 0.0 {
            ineq.push((row, t[i]));
            ineq.push((neg, 0.0));
        } else {
            ineq.push((neg, -t[i]));
            ineq.push((row, 0.0));
        }
    }
    let cones = vec![
        SupportedConeT::ZeroConeT(eq.len()),
        SupportedConeT::NonnegativeConeT(ineq.len()),
    ];
    let rows: Vec<(Vec<f64>, f64)> = eq.into_iter().chain(ineq).collect();
    let mut colptr = vec![0];
    let (mut rowval, mut nzval) = (vec![], vec![]);
    for c in 0..nv {
        for (r, row) in rows.iter().enumerate() {
            if row.0[c] != 0.0 {
                rowval.push(r);
                nzval.push(row.0[c]);
            }
        }
        colptr.push(rowval.len());
    }
    let a = CscMatrix::new(rows.len(), nv, colptr, rowval, nzval);
    let rhs: Vec<f64> = rows.iter().map(|r| r.1).collect();
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .tol_gap_abs(1e-10)
        .tol_gap_rel(1e-10)
        .tol_feas(1e-10)
        .max_iter(300)
        .build()
        .unwrap();
    let mut solver = DefaultSolver::new(&p, &q, &a, &rhs, &cones, settings).unwrap();
    solver.solve();
    assert!(
        matches!(solver.solution.status, SolverStatus::Solved),
        "clarabel: {:?}",
        solver.solution.status
    );
    let x = &solver.solution.x[..n];
    let bx = b * nalgebra::DVector::from_column_slice(x);
    let quadratic: f64 = (0..m).map(|i| 0.5 * w[i] * (bx[i] - t[i]).powi(2)).sum();
    quadratic + k * x.iter().sum::<f64>()
}
