use tmf::solver::dual_simplex::DualSimplex;
use tmf::solver::{LpProblem, LpSolver};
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
    let mut s = 0.0;
    for _ in 0..50 {
        for t in &ts {
            let pr = LpProblem {
                a: &g.b,
                b: t,
                c: &c,
                lo: &lo,
                hi: &hi,
            };
            s += d.solve(&pr, &mut x).objective;
        }
    }
    println!("{s}");
}
