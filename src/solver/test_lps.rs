//! Random bounded LPs with a known status, shared by the tests of the LP kernels.

use super::LpProblem;
use nalgebra::DMatrix;
use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// An owned LP with the status it is known to have by construction.
pub struct Case {
    pub a: DMatrix<f64>,
    pub b: Vec<f64>,
    pub c: Vec<f64>,
    pub lo: Vec<f64>,
    pub hi: Vec<f64>,
    pub feasible: bool,
}

impl Case {
    /// The same LP with column `j` bounded to `[lo, hi]`.
    pub fn clone_with_bounds(&self, j: usize, lo: f64, hi: f64) -> Case {
        let mut case = Case {
            a: self.a.clone(),
            b: self.b.clone(),
            c: self.c.clone(),
            lo: self.lo.clone(),
            hi: self.hi.clone(),
            feasible: self.feasible,
        };
        case.lo[j] = lo;
        case.hi[j] = hi;
        case
    }

    pub fn problem(&self) -> LpProblem<'_> {
        LpProblem {
            a: &self.a,
            b: &self.b,
            c: &self.c,
            lo: &self.lo,
            hi: &self.hi,
        }
    }
}

/// Random LP. Feasible cases have `b = A x0` with `x0` inside the box. Infeasible cases put `b`
/// beyond a supporting hyperplane of the box image: for a direction `w`, every feasible x has
/// `w^T A x <= sum_j max(w^T a_j lo_j, w^T a_j hi_j) = h`, and `b` gets `w^T b = h + margin`.
pub fn random_case(rng: &mut ChaCha8Rng, feasible: bool) -> Case {
    let m = rng.gen_range(1..=6);
    let max_n = if rng.gen_bool(0.2) { 100 } else { 30 };
    let n = rng.gen_range(m..=max_n);
    let degenerate = rng.gen_bool(0.5);
    let mut a = DMatrix::from_fn(m, n, |_, _| {
        if degenerate {
            rng.gen_range(-2..=2) as f64 * 0.5
        } else {
            rng.gen_range(-1.0..1.0)
        }
    });
    if degenerate {
        // Antagonistic and duplicated columns, as in thruster layouts.
        for j in (1..n).step_by(3) {
            let sign = if rng.gen_bool(0.5) { -1.0 } else { 1.0 };
            let source = a.column(j - 1).clone_owned() * sign;
            a.set_column(j, &source);
        }
    }
    let lo: Vec<f64> = (0..n)
        .map(|_| {
            if rng.gen_bool(0.7) {
                0.0
            } else {
                rng.gen_range(-5.0..0.0)
            }
        })
        .collect();
    let hi: Vec<f64> = lo
        .iter()
        .map(|&l| {
            // Nearly fixed variables; exactly fixed ones (lo == hi) are tested separately because
            // the interior-point reference reports such LPs infeasible.
            if rng.gen_bool(0.05) {
                l + 1e-3
            } else {
                l + rng.gen_range(0.5..10.0)
            }
        })
        .collect();
    let c: Vec<f64> = (0..n)
        .map(|_| {
            if degenerate {
                1.0
            } else {
                rng.gen_range(-1.0..1.0)
            }
        })
        .collect();
    let x0: Vec<f64> = lo
        .iter()
        .zip(&hi)
        .map(|(&l, &h)| if h > l { rng.gen_range(l..=h) } else { l })
        .collect();
    let mut b: Vec<f64> = (0..m)
        .map(|i| (0..n).map(|j| a[(i, j)] * x0[j]).sum())
        .collect();
    if !feasible {
        let w: Vec<f64> = (0..m).map(|_| rng.gen_range(-1.0..1.0)).collect();
        let w_norm2: f64 = w.iter().map(|v| v * v).sum::<f64>().max(1e-3);
        let support: f64 = (0..n)
            .map(|j| {
                let wa: f64 = (0..m).map(|i| w[i] * a[(i, j)]).sum();
                (wa * lo[j]).max(wa * hi[j])
            })
            .sum();
        let wb: f64 = (0..m).map(|i| w[i] * b[i]).sum();
        let shift = (support - wb + rng.gen_range(0.5..5.0)) / w_norm2;
        for i in 0..m {
            b[i] += shift * w[i];
        }
    }
    Case {
        a,
        b,
        c,
        lo,
        hi,
        feasible,
    }
}

pub fn strictly_inside_count(x: &[f64], lo: &[f64], hi: &[f64]) -> usize {
    x.iter()
        .zip(lo.iter().zip(hi))
        .filter(|(&v, (&l, &h))| v > l + 1e-9 && v < h - 1e-9)
        .count()
}

pub fn max_residual(case: &Case, x: &[f64]) -> f64 {
    (0..case.a.nrows())
        .map(|i| {
            let ax: f64 = (0..case.a.ncols()).map(|j| case.a[(i, j)] * x[j]).sum();
            (ax - case.b[i]).abs()
        })
        .fold(0.0, f64::max)
}
