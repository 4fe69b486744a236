//! Behaviour of the warm-started LP/MILP allocators beyond optimality (which
//! `tests/milp_reference.rs` checks against HiGHS): the `milp_node_limit` work bound, warm starts
//! that change no result, the dead-zone piece on every layout, and no heap allocation per solve.

use nalgebra::DVector;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::alloc::{GlobalAlloc, Layout as MemLayout, System};
use std::cell::Cell;
use tmf::alloc::milp::MilpAllocator;
use tmf::alloc::{build, AllocContext, AllocStatus, Allocation, Allocator, Method};
use tmf::{Geometry, TmfSettings};

/// Counts heap allocations of the current thread.
struct CountingAllocator;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

// SAFETY: forwards to the system allocator unchanged; only counts calls.
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: MemLayout) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: MemLayout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: MemLayout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

fn allocations() -> usize {
    ALLOCATIONS.with(|c| c.get())
}

fn context(layout: &str, node_limit: u64) -> AllocContext {
    let geometry = Geometry::load(layout).unwrap();
    let mut settings = TmfSettings::default();
    settings.alloc.milp_node_limit = node_limit;
    AllocContext::new(&geometry, &settings)
}

/// Geometry-frame wrenches with every component uniform in +-`scale`, kept when LP1 can produce
/// them with all thrusters.
fn wrenches(ctx: &AllocContext, scale: f64, count: usize, seed: u64) -> Vec<DVector<f64>> {
    let mut lp = build(Method::Lp, ctx).unwrap();
    let mut out = Allocation::new(ctx.n());
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut kept = Vec::new();
    while kept.len() < count {
        let t = DVector::from_fn(ctx.m(), |_, _| rng.gen_range(-scale..scale));
        lp.allocate(&t, &vec![true; ctx.n()], &mut out);
        if out.status != AllocStatus::OutsideEnvelope {
            kept.push(t);
        }
    }
    kept
}

/// A slowly varying command sequence (closed-loop like).
fn smooth_sequence(m: usize, count: usize, seed: u64) -> Vec<DVector<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let waves: Vec<(f64, f64, f64)> = (0..m)
        .map(|_| {
            (
                rng.gen_range(0.3..3.0),
                rng.gen_range(40.0..400.0),
                rng.gen_range(0.0..std::f64::consts::TAU),
            )
        })
        .collect();
    (0..count)
        .map(|k| {
            DVector::from_fn(m, |c, _| {
                let (a, p, phase) = waves[c];
                a * (std::f64::consts::TAU * k as f64 / p + phase).sin()
            })
        })
        .collect()
}

fn is_semicontinuous(u: &[f64], ctx: &AllocContext, band: f64) -> bool {
    u.iter()
        .all(|&v| v == 0.0 || v <= band + 1e-9 || (v >= ctx.u_dead - 1e-9 && v <= ctx.u_max + 1e-9))
}

#[test]
fn the_node_limit_gives_suboptimal_only_when_reached_and_never_a_dead_zone_thrust() {
    let exact_ctx = context("ref24", 0);
    let limited_ctx = context("ref24", 40);
    let all = vec![true; 24];
    let (mut hits, mut misses) = (0, 0);
    for method in [Method::Milp, Method::MilpBand, Method::MilpTol] {
        let band = if method == Method::MilpBand {
            exact_ctx.u_disc
        } else {
            0.0
        };
        let mut exact = MilpAllocator::new(method, &exact_ctx).unwrap();
        let mut limited = MilpAllocator::new(method, &limited_ctx).unwrap();
        let (mut a, mut b) = (Allocation::new(24), Allocation::new(24));
        for t in wrenches(&exact_ctx, 1.0, 12, 3)
            .into_iter()
            .chain(wrenches(&exact_ctx, 40.0, 12, 4))
        {
            exact.reset();
            limited.reset();
            exact.allocate(&t, &all, &mut a);
            limited.allocate(&t, &all, &mut b);
            assert_ne!(a.status, AllocStatus::Suboptimal, "no limit, no suboptimal");
            let reached = limited.stats().node_limit_reached;
            assert_eq!(b.status == AllocStatus::Suboptimal, reached, "{method} {t}");
            assert!(limited.stats().nodes <= 40, "{:?}", limited.stats());
            // Delivered thrust is never in the dead zone, whatever the status.
            assert!(b
                .u
                .iter()
                .all(|&v| v == 0.0 || (v >= exact_ctx.u_dead - 1e-9 && v <= exact_ctx.u_max)));
            let optimum = exact.objective_of(&a.u_raw).unwrap();
            if reached {
                hits += 1;
                if let Some(cost) = limited.objective_of(&b.u_raw) {
                    // An incumbent: semi-continuous, never the dead-zone piece, realising the
                    // wrench rows, and no better than the proven optimum.
                    assert!(
                        is_semicontinuous(&b.u_raw, &exact_ctx, band),
                        "{:?}",
                        b.u_raw
                    );
                    assert!(cost >= optimum - 1e-9 * optimum.abs().max(1.0));
                    if method != Method::MilpTol {
                        let produced = &exact_ctx.b * DVector::from_column_slice(&b.u_raw);
                        let qp_used = (produced - &t).amax() > 1e-6;
                        assert!(
                            !qp_used || b.u == b.u_raw || b.u.iter().all(|&v| v >= 0.0),
                            "{method}"
                        );
                    }
                }
            } else {
                misses += 1;
                assert_eq!(a.status, b.status);
                let cost = limited.objective_of(&b.u_raw).unwrap();
                assert!((cost - optimum).abs() <= 1e-9 * optimum.abs().max(1.0));
            }
        }
    }
    assert!(hits > 0 && misses > 0, "hits {hits}, misses {misses}");
}

#[test]
fn warm_starts_change_no_objective_and_no_unique_assignment() {
    // ref24 (many ties: objectives must agree) and canted16 (generic geometry: LP1 and MILP1
    // optima are unique, the assignments must agree too; MILP2's band and MILP3's zero-cost
    // tolerance slacks leave optimal faces), a slowly varying sequence solved warm and cold.
    let layout = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/canted16.json");
    for (name, unique) in [("ref24", false), (layout, true)] {
        let ctx = context(name, 0);
        let n = ctx.n();
        let all = vec![true; n];
        let sequence = smooth_sequence(ctx.m(), 150, 9);
        for method in [Method::Lp, Method::Milp, Method::MilpBand, Method::MilpTol] {
            let mut warm = build(method, &ctx).unwrap();
            let mut cold = build(method, &ctx).unwrap();
            let (mut a, mut b) = (Allocation::new(n), Allocation::new(n));
            let reference = MilpAllocator::new(Method::Milp, &ctx).unwrap();
            let milp_tool =
                (method != Method::Lp).then(|| MilpAllocator::new(method, &ctx).unwrap());
            for (k, t) in sequence.iter().enumerate() {
                warm.allocate(t, &all, &mut a);
                cold.reset();
                cold.allocate(t, &all, &mut b);
                assert_eq!(a.status, b.status, "{method} tick {k}");
                let (fa, fb) = match &milp_tool {
                    Some(tool) => (
                        tool.objective_of(&a.u_raw).unwrap_or(f64::NAN),
                        tool.objective_of(&b.u_raw).unwrap_or(f64::NAN),
                    ),
                    None => (a.u_raw.iter().sum(), b.u_raw.iter().sum()),
                };
                if fa.is_nan() && fb.is_nan() {
                    continue;
                }
                assert!(
                    (fa - fb).abs() <= 1e-9 * fa.abs().max(1.0),
                    "{name} {method} tick {k}: warm {fa}, cold {fb}"
                );
                if unique && matches!(method, Method::Lp | Method::Milp) {
                    let same = a
                        .u_raw
                        .iter()
                        .zip(&b.u_raw)
                        .all(|(x, y)| (x - y).abs() < 1e-7);
                    assert!(
                        same,
                        "{name} {method} tick {k}: {:?} vs {:?}",
                        a.u_raw, b.u_raw
                    );
                }
            }
            let _ = reference.pieces();
        }
    }
}

#[test]
fn milp_results_are_semicontinuous_on_every_builtin_layout() {
    // Issue 9.2: the dead-zone piece is strictly worse than every feasible alternative, so on
    // layouts whose thrusters can cancel (form closure) no result keeps a dead-zone thrust.
    for layout in [
        "ref24", "cube8", "cube8b", "pyth12", "cube16", "cube16b", "cube24", "cube24b", "line2",
    ] {
        let ctx = context(layout, 0);
        let n = ctx.n();
        let all = vec![true; n];
        for method in [Method::Milp, Method::MilpBand, Method::MilpTol] {
            let band = if method == Method::MilpBand {
                ctx.u_disc
            } else {
                0.0
            };
            let mut milp = MilpAllocator::new(method, &ctx).unwrap();
            let mut out = Allocation::new(n);
            for t in wrenches(&ctx, 2.0, 6, 21) {
                milp.allocate(&t, &all, &mut out);
                assert!(
                    matches!(out.status, AllocStatus::Ok | AllocStatus::DeadZoneCorrected),
                    "{layout} {method}: {:?}",
                    out.status
                );
                assert!(!milp.stats().dead_zone_stage, "{layout} {method}");
                assert!(
                    is_semicontinuous(&out.u_raw, &ctx, band),
                    "{layout} {method}: {:?}",
                    out.u_raw
                );
            }
        }
    }
}

#[test]
fn warm_lp_and_milp_solves_allocate_nothing() {
    let ctx = context("ref24", 0);
    let limited = context("ref24", 40);
    let all = vec![true; 24];
    let mut masked = all.clone();
    masked[5] = false;
    let sequence = smooth_sequence(6, 60, 4);
    let mut small = wrenches(&ctx, 1.0, 4, 8);
    small.extend(sequence.iter().cloned());
    // Solves that end in the sign-preserving QP (no incumbent within the node limit) are not
    // counted: that kernel is clarabel today, which allocates (README, known limitations); its
    // replacement is tested on its own.
    for (ctx, method) in [
        (&ctx, Method::Lp),
        (&ctx, Method::LpRound),
        (&ctx, Method::LpCounter),
        (&ctx, Method::Milp),
        (&ctx, Method::MilpBand),
        (&ctx, Method::MilpTol),
        (&limited, Method::Milp),
    ] {
        let mut allocator = build(method, ctx).unwrap();
        let mut out = Allocation::new(24);
        for t in &small {
            allocator.allocate(t, &all, &mut out); // warm-up: buffers reach their sizes
        }
        let mut counted = 0;
        for (k, t) in small.iter().enumerate() {
            let available = if k % 3 == 0 { &masked } else { &all };
            let before = allocations();
            allocator.allocate(t, available, &mut out);
            let now = allocations() - before;
            let produced = &ctx.b * DVector::from_column_slice(&out.u_raw);
            let from_qp = out.status == AllocStatus::Suboptimal && (produced - t).amax() > 1e-6;
            if !from_qp {
                counted += now;
            }
        }
        assert_eq!(
            counted, 0,
            "{method}: {counted} allocations in the per-tick path"
        );
    }
}
