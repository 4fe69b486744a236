//! The Rust side of `scripts/bench.sh`: per-solve times of one allocation method on a fixed list
//! of wrenches, so that the Python peer script (HiGHS, daqp) times the very same inputs.
//!
//! ```text
//! cargo run --release --example bench_solve -- generate --set scenario1 --count 2000 --seed 1 --output W.csv
//! cargo run --release --example bench_solve -- solve --method milp --wrenches W.csv --mode cold --output T.csv
//! ```
//!
//! `generate` writes command-frame wrenches, the controlled components (header `t1..tm`):
//! `scenario1` (every body component uniform in +-40 N / N m, kept inside the envelope exactly as
//! `tmf sweep` draws them), `uniform1` (+-1, likewise) or `closed_loop` (a slowly varying command
//! sequence: per component a sum of two sinusoids with periods of 40-400 control ticks and
//! amplitudes up to 3 N / N m plus 1 % noise, what a settling controller sends).
//!
//! `uniform:S` draws every component uniform in +-S and keeps what LP1 can produce with the
//! available thrusters (`--mask 3,11` makes thrusters 3 and 11 unavailable); `--matrix FILE` also
//! writes the allocation matrix (one row per controlled axis).
//!
//! `solve` allocates every wrench once (`--mode cold`: the allocator is reset before each solve,
//! no warm start; `--mode warm`: the wrenches are one sequence of control ticks) and writes one
//! row per wrench: `index, status, ns, nodes, lp_solves, objective` (nodes and the eq. 2.16
//! objective for the MILP methods; LP1's fuel for `lp`), then `u1..un` (raw assignment).
//! `--method qp_kernel` times one sign-preserving QP solve (eqs. 2.41-2.42, the active-set
//! kernel, cold in `cold` mode) without the dead-zone re-solves of `qp`: exactly the QP the
//! peer (daqp) solves; its objective column is the eq. 2.41 objective.

use nalgebra::DVector;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::io::Write;
use std::time::Instant;
use tmf::alloc::milp::MilpAllocator;
use tmf::alloc::qp::SignPreservingQp;
use tmf::alloc::{self, AllocContext, Allocation, Allocator, Method};
use tmf::sweep::{sample_wrenches, Scenario};
use tmf::{Geometry, TmfSettings, Wrench};

fn arg<'a>(args: &'a [String], name: &str) -> Option<&'a str> {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .map(String::as_str)
}

fn parse<T: std::str::FromStr>(args: &[String], name: &str, default: T) -> T {
    arg(args, name).map_or(default, |v| {
        v.parse()
            .unwrap_or_else(|_| panic!("{name}: cannot parse '{v}'"))
    })
}

fn settings(args: &[String], method: Method) -> TmfSettings {
    let mut s = TmfSettings {
        method,
        f_ctrl: parse(args, "--f-ctrl", 10.0 / 3.0),
        f_pwm: parse(args, "--f-pwm", 1000.0 / 3.0),
        ..TmfSettings::default()
    };
    s.alloc.milp_node_limit = parse(args, "--node-limit", 0);
    s.validate().expect("valid settings");
    s
}

fn to_command_frame(geometry: &Geometry, body: &[Wrench]) -> Vec<DVector<f64>> {
    body.iter()
        .map(|w| {
            let mut g = DVector::zeros(geometry.n_axes());
            geometry.command_to_allocation(w, &mut g);
            g
        })
        .collect()
}

/// A slowly varying command sequence (see the module documentation).
fn closed_loop(count: usize, seed: u64) -> Vec<Wrench> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let waves: Vec<[(f64, f64, f64); 2]> = (0..6)
        .map(|_| {
            [0, 1].map(|_| {
                (
                    rng.gen_range(0.3..3.0),
                    rng.gen_range(40.0..400.0),
                    rng.gen_range(0.0..std::f64::consts::TAU),
                )
            })
        })
        .collect();
    (0..count)
        .map(|k| {
            Wrench::from_fn(|c, _| {
                let smooth: f64 = waves[c]
                    .iter()
                    .map(|(a, p, phase)| a * (std::f64::consts::TAU * k as f64 / p + phase).sin())
                    .sum();
                smooth * (1.0 + rng.gen_range(-0.01..0.01))
            })
        })
        .collect()
}

/// `--mask 3,11`: 1-based thrusters that are unavailable.
fn availability(args: &[String], n: usize) -> Vec<bool> {
    let mut available = vec![true; n];
    if let Some(list) = arg(args, "--mask") {
        for item in list.split(',').filter(|s| !s.is_empty()) {
            let i: usize = item.trim().parse().expect("--mask: thruster numbers");
            available[i - 1] = false;
        }
    }
    available
}

/// `count` body wrenches with every component uniform in +-`scale`, kept when LP1 with the
/// available thrusters can produce them (inside the envelope).
fn uniform_inside(
    geometry: &Geometry,
    available: &[bool],
    scale: f64,
    count: usize,
    seed: u64,
) -> Vec<Wrench> {
    let settings = TmfSettings {
        method: Method::Lp,
        ..TmfSettings::default()
    };
    let ctx = AllocContext::new(geometry, &settings);
    let mut lp = alloc::build(Method::Lp, &ctx).unwrap();
    let mut out = Allocation::new(geometry.n_thrusters());
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut kept = Vec::new();
    while kept.len() < count {
        let w = Wrench::from_fn(|_, _| rng.gen_range(-scale..=scale));
        let mut g = DVector::zeros(geometry.n_axes());
        geometry.command_to_allocation(&w, &mut g);
        lp.allocate(&g, available, &mut out);
        if out.status != tmf::AllocStatus::OutsideEnvelope {
            kept.push(w);
        }
    }
    kept
}

fn generate(args: &[String]) {
    let geometry = Geometry::load(arg(args, "--layout").unwrap_or("ref24")).unwrap();
    let count: usize = parse(args, "--count", 2000);
    let seed: u64 = parse(args, "--seed", 1);
    let available = availability(args, geometry.n_thrusters());
    let set = arg(args, "--set").unwrap_or("scenario1");
    let body = match set {
        "scenario1" => sample_wrenches(&geometry, Scenario::Uniform40, count, seed, 10.0).0,
        "uniform1" => sample_wrenches(&geometry, Scenario::Uniform1, count, seed, 10.0).0,
        "closed_loop" => closed_loop(count, seed),
        other => match other.strip_prefix("uniform:") {
            Some(scale) => {
                uniform_inside(&geometry, &available, scale.parse().unwrap(), count, seed)
            }
            None => panic!("unknown wrench set '{other}'"),
        },
    };
    let mut out = std::fs::File::create(arg(args, "--output").expect("--output")).unwrap();
    let m = geometry.n_axes();
    let header: Vec<String> = (1..=m).map(|i| format!("t{i}")).collect();
    writeln!(out, "{}", header.join(",")).unwrap();
    for t in to_command_frame(&geometry, &body) {
        let row: Vec<String> = t.iter().map(|v| format!("{v:.17e}")).collect();
        writeln!(out, "{}", row.join(",")).unwrap();
    }
    if let Some(path) = arg(args, "--matrix") {
        // The allocation matrix the allocators use (rows: controlled axes), one row per line.
        let ctx = AllocContext::new(&geometry, &settings(args, Method::Lp));
        let mut file = std::fs::File::create(path).unwrap();
        for r in 0..ctx.b.nrows() {
            let row: Vec<String> = ctx.b.row(r).iter().map(|v| format!("{v:.17e}")).collect();
            writeln!(file, "{}", row.join(",")).unwrap();
        }
    }
}

fn read_wrenches(path: &str) -> Vec<DVector<f64>> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| DVector::from_vec(l.split(',').map(|v| v.trim().parse().unwrap()).collect()))
        .collect()
}

/// `--method qp_kernel`: times [`SignPreservingQp::solve`] alone.
/// `--mode warm` (consecutive control ticks) or `cold` (the default: reset before each solve).
fn warm_mode(args: &[String]) -> bool {
    match arg(args, "--mode").unwrap_or("cold") {
        "cold" => false,
        "warm" => true,
        other => panic!("unknown mode '{other}'"),
    }
}

/// Header of the `solve` output: the per-solve columns, then `u1..un`.
fn output_header(n: usize) -> String {
    ["index", "status", "ns", "nodes", "lp_solves", "objective"]
        .iter()
        .map(|s| s.to_string())
        .chain((1..=n).map(|i| format!("u{i}")))
        .collect::<Vec<_>>()
        .join(",")
}

/// `row` followed by the thrusts `u`.
fn with_thrusts(mut row: String, u: &[f64]) -> String {
    for v in u {
        row.push_str(&format!(",{v:.12e}"));
    }
    row
}

fn solve_qp_kernel(args: &[String]) {
    let geometry = Geometry::load(arg(args, "--layout").unwrap_or("ref24")).unwrap();
    let s = settings(args, Method::Qp);
    let ctx = AllocContext::new(&geometry, &s);
    let wrenches = read_wrenches(arg(args, "--wrenches").expect("--wrenches"));
    let warm = warm_mode(args);
    let n = geometry.n_thrusters();
    let available = availability(args, n);
    let mut qp = SignPreservingQp::new(&ctx, s.alloc.qp_k);
    let mut u = vec![0.0; n];
    let mut out = std::fs::File::create(arg(args, "--output").expect("--output")).unwrap();
    writeln!(out, "{}", output_header(n)).unwrap();
    for (index, t) in wrenches.iter().enumerate() {
        if !warm {
            qp.reset();
        }
        let start = Instant::now();
        let ok = qp.solve(t, &available, &mut u);
        let ns = start.elapsed().as_nanos();
        let status = if ok { "ok" } else { "solver_fallback" };
        let row = format!("{index},{status},{ns},0,0,{:.12e}", qp.objective_of(t, &u));
        writeln!(out, "{}", with_thrusts(row, &u)).unwrap();
    }
    eprintln!("qp_kernel: {} Clarabel fallbacks", qp.fallback_solves());
}

fn solve(args: &[String]) {
    if arg(args, "--method") == Some("qp_kernel") {
        return solve_qp_kernel(args);
    }
    let geometry = Geometry::load(arg(args, "--layout").unwrap_or("ref24")).unwrap();
    let method: Method = arg(args, "--method").expect("--method").parse().unwrap();
    let s = settings(args, method);
    let ctx = AllocContext::new(&geometry, &s);
    let wrenches = read_wrenches(arg(args, "--wrenches").expect("--wrenches"));
    let warm = warm_mode(args);
    let n = geometry.n_thrusters();
    let available = availability(args, n);
    let mut out_rows = Vec::with_capacity(wrenches.len());
    let mut allocation = Allocation::new(n);
    let is_milp = matches!(method, Method::Milp | Method::MilpBand | Method::MilpTol);
    let mut milp = is_milp.then(|| MilpAllocator::new(method, &ctx).unwrap());
    let mut other = (!is_milp).then(|| alloc::build(method, &ctx).unwrap());
    for (index, t) in wrenches.iter().enumerate() {
        let allocator: &mut dyn Allocator = match (&mut milp, &mut other) {
            (Some(a), _) => a,
            (_, Some(a)) => a.as_mut(),
            _ => unreachable!(),
        };
        if !warm {
            allocator.reset();
        }
        let start = Instant::now();
        allocator.allocate(t, &available, &mut allocation);
        let ns = start.elapsed().as_nanos();
        let (nodes, lp_solves, objective) = match &milp {
            Some(a) => {
                let stats = a.stats();
                let objective = a.objective_of(&allocation.u_raw).unwrap_or(f64::NAN);
                (stats.nodes, stats.lp_solves, objective)
            }
            None => (0, 0, allocation.u_raw.iter().sum::<f64>() * s.alloc.k1),
        };
        let row = format!(
            "{index},{},{ns},{nodes},{lp_solves},{objective:.12e}",
            allocation.status.name()
        );
        out_rows.push(with_thrusts(row, &allocation.u_raw));
    }
    let mut out = std::fs::File::create(arg(args, "--output").expect("--output")).unwrap();
    writeln!(out, "{}", output_header(n)).unwrap();
    for row in out_rows {
        writeln!(out, "{row}").unwrap();
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("generate") => generate(&args),
        Some("solve") => solve(&args),
        _ => {
            eprintln!("usage: bench_solve generate|solve [options] (see the source)");
            std::process::exit(2);
        }
    }
}
