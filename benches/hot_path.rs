//! Benchmarks of the per-step hot path: one allocation per method on ref24 scenario-1 wrenches,
//! the LP kernel against the clarabel reference on the same LPs, one PWM/PWPF plan, and one
//! control interval of the whole pipeline. Run with `cargo bench --bench hot_path`; criterion
//! prints the median of each and its change against the previous run.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use nalgebra::DVector;
use std::hint::black_box;
use tmf::alloc::{self, AllocContext, Allocation, Method};
use tmf::modulate::{self, ModulatorKind, SlotPlan};
use tmf::solver::clarabel_lp::ClarabelLp;
use tmf::solver::dual_simplex::DualSimplex;
use tmf::solver::simplex::Simplex;
use tmf::solver::{LpProblem, LpSolver};
use tmf::sweep::{sample_wrenches, Scenario};
use tmf::{Geometry, TmfSettings, Wrench};

fn wrenches(geometry: &Geometry) -> Vec<DVector<f64>> {
    let (body, _) = sample_wrenches(geometry, Scenario::Uniform40, 64, 7, 10.0);
    body.iter()
        .map(|w: &Wrench| {
            let mut g = DVector::zeros(geometry.n_axes());
            geometry.command_to_allocation(w, &mut g);
            g
        })
        .collect()
}

fn allocation(c: &mut Criterion) {
    let geometry = Geometry::load("ref24").unwrap();
    let targets = wrenches(&geometry);
    let settings = TmfSettings::default();
    let mut group = c.benchmark_group("allocate_ref24");
    for method in Method::ALL {
        let ctx = AllocContext::new(&geometry, &settings);
        let mut allocator = alloc::build(method, &ctx).unwrap();
        let mut out = Allocation::new(geometry.n_thrusters());
        let available = vec![true; geometry.n_thrusters()];
        let mut k = 0;
        group.bench_function(BenchmarkId::from_parameter(method.name()), |b| {
            b.iter(|| {
                k = (k + 1) % targets.len();
                allocator.allocate(black_box(&targets[k]), &available, &mut out);
            })
        });
    }
    group.finish();
}

fn lp_kernel_vs_clarabel(c: &mut Criterion) {
    let geometry = Geometry::load("ref24").unwrap();
    let targets = wrenches(&geometry);
    let n = geometry.n_thrusters();
    let (cost, lo, hi) = (vec![1.0; n], vec![0.0; n], vec![10.0; n]);
    let mut x = vec![0.0; n];
    let mut group = c.benchmark_group("lp1_ref24");
    let mut solvers: Vec<(&str, Box<dyn LpSolver>)> = vec![
        (
            "dual_simplex",
            Box::new(DualSimplex::new(geometry.n_axes(), n)),
        ),
        ("simplex", Box::new(Simplex::new(geometry.n_axes(), n))),
        ("clarabel", Box::new(ClarabelLp::new())),
    ];
    for (name, solver) in solvers.iter_mut() {
        let mut k = 0;
        group.bench_function(*name, |b| {
            b.iter(|| {
                k = (k + 1) % targets.len();
                let problem = LpProblem {
                    a: &geometry.b,
                    b: targets[k].as_slice(),
                    c: &cost,
                    lo: &lo,
                    hi: &hi,
                };
                black_box(solver.solve(&problem, &mut x));
            })
        });
    }
    group.finish();
}

fn modulation(c: &mut Criterion) {
    let settings = TmfSettings::default();
    let n = 24;
    let u: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37) % 10.0).collect();
    let mut group = c.benchmark_group("modulate_24");
    for kind in ModulatorKind::ALL {
        let mut modulator = modulate::build(kind, &settings, n).unwrap();
        let mut plan = SlotPlan::new(n, settings.n_disc() as usize);
        group.bench_function(kind.name(), |b| {
            b.iter(|| modulator.plan(black_box(&u), &mut plan))
        });
    }
    group.finish();
}

fn pipeline(c: &mut Criterion) {
    let geometry = Geometry::load("ref24").unwrap();
    let (commands, _) = sample_wrenches(&geometry, Scenario::Uniform40, 64, 7, 10.0);
    let mut group = c.benchmark_group("pipeline_interval");
    for method in [Method::Pinv, Method::Lp, Method::Milp] {
        let settings = TmfSettings {
            method,
            ..TmfSettings::default()
        };
        let mut tmf = tmf::Tmf::new(geometry.clone(), settings.clone()).unwrap();
        let slot = 1.0 / settings.f_pwm;
        let mut t = 0.0;
        let mut k = 0;
        group.bench_function(method.name(), |b| {
            b.iter(|| {
                k = (k + 1) % commands.len();
                tmf.set_command(&commands[k]);
                // one control interval stepped slot by slot, as an importer with h = 1/f_pwm does
                for _ in 0..settings.n_disc() {
                    t += slot;
                    tmf.advance_to(t).unwrap();
                }
            })
        });
    }
    group.finish();
}

criterion_group!(
    benches,
    allocation,
    lp_kernel_vs_clarabel,
    modulation,
    pipeline
);
criterion_main!(benches);
