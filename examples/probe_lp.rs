use std::time::Instant;
use tmf::solver::dual_simplex::DualSimplex;
use tmf::solver::simplex::Simplex;
use tmf::solver::{Basis, LpProblem, LpSolver};
use tmf::sweep::{sample_wrenches, Scenario};
use tmf::Geometry;
fn main() {
    let g = Geometry::load("ref24").unwrap();
    let (w, _) = sample_wrenches(&g, Scenario::Uniform40, 2000, 1, 10.0);
    let ts: Vec<Vec<f64>> = w
        .iter()
        .map(|w| {
            let mut t = nalgebra::DVector::zeros(6);
            g.command_to_geometry(w, &mut t);
            t.as_slice().to_vec()
        })
        .collect();
    let (c, lo, hi) = (vec![1.0; 24], vec![0.0; 24], vec![10.0; 24]);
    let mut x = vec![0.0; 24];
    let mut d = DualSimplex::new(6, 24);
    let mut p = Simplex::new(6, 24);
    for round in 0..3 {
        let mut it = 0;
        let s = Instant::now();
        for t in &ts {
            let pr = LpProblem {
                a: &g.b,
                b: t,
                c: &c,
                lo: &lo,
                hi: &hi,
            };
            it += d.solve(&pr, &mut x).iterations;
        }
        println!(
            "dual cold: {:.2} us/solve, {:.2} it",
            s.elapsed().as_secs_f64() * 1e6 / ts.len() as f64,
            it as f64 / ts.len() as f64
        );
        let mut basis = Basis::default();
        let mut it = 0;
        let s = Instant::now();
        for t in &ts {
            let pr = LpProblem {
                a: &g.b,
                b: t,
                c: &c,
                lo: &lo,
                hi: &hi,
            };
            it += d.solve_warm(&pr, &mut basis, &mut x).iterations;
        }
        println!(
            "dual warm(random seq): {:.2} us/solve, {:.2} it",
            s.elapsed().as_secs_f64() * 1e6 / ts.len() as f64,
            it as f64 / ts.len() as f64
        );
        let mut it = 0;
        let s = Instant::now();
        for t in &ts {
            let pr = LpProblem {
                a: &g.b,
                b: t,
                c: &c,
                lo: &lo,
                hi: &hi,
            };
            it += p.solve(&pr, &mut x).iterations;
        }
        println!(
            "primal: {:.2} us/solve, {:.2} it  round {round}",
            s.elapsed().as_secs_f64() * 1e6 / ts.len() as f64,
            it as f64 / ts.len() as f64
        );
    }
}
