//! Continuous allocators (pseudoinverse family, LP1-3, QP) on the thesis' reference layout ref24.
//!
//! References: hand derivations on ref24 (section 2.5.2 matrix), the thesis' Table 2.10 averages
//! for scenario 1 (section 2.5.3), and the interior-point LP backend (Clarabel) as an independent
//! solver for LP optima and envelope membership.

use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::alloc::{GlobalAlloc, Layout as MemLayout, System};
use std::cell::Cell;
use tmf::alloc::qp::SignPreservingQp;
use tmf::alloc::{build, AllocContext, AllocStatus, Allocation, Allocator, Method};
use tmf::config::Layout;
use tmf::solver::clarabel_lp::ClarabelLp;
use tmf::solver::{LpProblem, LpSolver, LpStatus};
use tmf::{Geometry, SettingsError, TmfSettings};

/// Counts heap allocations of the current thread (to check the per-step hot path).
struct CountingAllocator;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: MemLayout) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        System.alloc(layout)
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: MemLayout) {
        System.dealloc(ptr, layout)
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: MemLayout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        System.realloc(ptr, layout, new_size)
    }
}

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

fn allocations() -> usize {
    ALLOCATIONS.with(|c| c.get())
}

const N: usize = 24;
const ALL: [bool; N] = [true; N];

/// Settings of scenario 1 (u_max = 10 N, t_mib = 15 ms) at control frequency `f_ctrl`.
fn settings(f_ctrl: f64) -> TmfSettings {
    TmfSettings {
        f_ctrl,
        f_pwm: 1000.0 / 3.0,
        ..TmfSettings::default()
    }
}

fn ref24() -> Geometry {
    Geometry::load("ref24").unwrap()
}

fn context(f_ctrl: f64) -> AllocContext {
    AllocContext::new(&ref24(), &settings(f_ctrl))
}

fn wrench(values: [f64; 6]) -> DVector<f64> {
    DVector::from_row_slice(&values)
}

fn allocate(
    method: Method,
    ctx: &AllocContext,
    t: &DVector<f64>,
    available: &[bool],
) -> Allocation {
    let mut allocator = build(method, ctx).unwrap();
    let mut out = Allocation::new(ctx.n());
    allocator.allocate(t, available, &mut out);
    out
}

fn b_times(b: &DMatrix<f64>, u: &[f64]) -> DVector<f64> {
    b * DVector::from_row_slice(u)
}

fn assigned(u: &[f64]) -> usize {
    u.iter().filter(|&&v| v > 1e-9).count()
}

/// LP1 optimum by the interior-point reference, with unavailable columns removed (not fixed at
/// zero bounds, which that backend handles badly). None when the wrench is outside the envelope.
fn reference_fuel(
    b: &DMatrix<f64>,
    t: &DVector<f64>,
    available: &[bool],
    u_max: f64,
) -> Option<f64> {
    let columns: Vec<usize> = (0..b.ncols()).filter(|&j| available[j]).collect();
    let reduced = b.select_columns(&columns);
    let n = columns.len();
    let problem = LpProblem {
        a: &reduced,
        b: t.as_slice(),
        c: &vec![1.0; n],
        lo: &vec![0.0; n],
        hi: &vec![u_max; n],
    };
    let mut x = vec![0.0; n];
    let outcome = ClarabelLp::new().solve(&problem, &mut x);
    match outcome.status {
        LpStatus::Optimal => Some(outcome.objective),
        LpStatus::Infeasible => None,
        LpStatus::Failed => panic!("reference LP failed for {t}"),
    }
}

/// Scenario 1 (section 2.5.3): entries uniform in [-40, 40], kept when inside the envelope.
fn scenario1_wrenches(count: usize, seed: u64) -> Vec<(DVector<f64>, f64)> {
    let b = ref24().b;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut kept = Vec::new();
    while kept.len() < count {
        let t = DVector::from_fn(6, |_, _| rng.gen_range(-40.0..40.0));
        if let Some(fuel) = reference_fuel(&b, &t, &ALL, 10.0) {
            kept.push((t, fuel));
        }
    }
    kept
}

#[test]
fn lp1_of_a_single_thruster_wrench_is_that_thruster_and_dies_in_the_dead_zone() {
    // Section 2.5.4: a wrench that LP1 assigns to thruster 4 alone with u4 = 1 N. With the matrix of
    // section 2.5.2 that wrench is b_4 = [1 0 0 0 0.5 -0.5] (the text prints [1 0 0 -0.5 0.5 0],
    // which that matrix cannot produce with one thruster). Uniqueness by hand: Fx = 1 needs at
    // least 1 N from the +x thrusters 3, 4, 7, 8, so fuel 1 means only those; Ty = 0.5 gives
    // u7 = u8 = 0 and u3 + u4 = 1, Tz = -0.5 gives u4 - u3 = 1.
    let t = wrench([1.0, 0.0, 0.0, 0.0, 0.5, -0.5]);
    let slow = allocate(Method::Lp, &context(10.0 / 3.0), &t, &ALL);
    for (i, &u) in slow.u.iter().enumerate() {
        let expected = if i == 3 { 1.0 } else { 0.0 };
        assert!((u - expected).abs() < 1e-9, "u{} = {u}", i + 1);
    }
    assert_eq!(slow.status, AllocStatus::Ok);
    // At f_ctrl = 13.33 Hz, u_dead = 2 N: LP1 fires nothing (u4 = 1 is cut, Table 2.6 counts
    // 1 N of corrected thrust).
    let fast = context(40.0 / 3.0);
    assert!((fast.u_dead - 2.0).abs() < 1e-12);
    let lp1 = allocate(Method::Lp, &fast, &t, &ALL);
    assert!(lp1.u.iter().all(|&u| u == 0.0), "{:?}", lp1.u);
    assert_eq!(lp1.status, AllocStatus::DeadZoneCorrected);
    assert!((lp1.u_raw[3] - 1.0).abs() < 1e-9 && (lp1.corrected - 1.0).abs() < 1e-9);
    // LP2, eq. 2.13b: u4 = 1 = u_dead / 2 is rounded up to u_dead. (The thesis' sentence that LP2
    // fires nothing holds for its printed wrench, whose LP1 optimum is 0.5 N on four thrusters,
    // but not for a 1 N assignment; the rounding rule is followed here.)
    let lp2 = allocate(Method::LpRound, &fast, &t, &ALL);
    for (i, &u) in lp2.u.iter().enumerate() {
        let expected = if i == 3 { 2.0 } else { 0.0 };
        assert!((u - expected).abs() < 1e-9, "u{} = {u}", i + 1);
    }
    assert_eq!(lp2.status, AllocStatus::DeadZoneCorrected);
    assert_eq!(lp2.corrected, 0.0, "Table 2.6: LP2 has no corrected thrust");
}

#[test]
fn lp2_rounds_half_a_dead_zone_down() {
    // Eq. 2.13a: the same direction at 0.9 N (u4 = 0.9 < u_dead / 2 = 1) is rounded to zero.
    let fast = context(40.0 / 3.0);
    let t = wrench([0.9, 0.0, 0.0, 0.0, 0.45, -0.45]);
    let lp2 = allocate(Method::LpRound, &fast, &t, &ALL);
    assert!(lp2.u.iter().all(|&u| u == 0.0), "{:?}", lp2.u);
    // u_raw is LP2's own assignment, i.e. after the rounding of eq. 2.13.
    assert!(lp2.u_raw.iter().all(|&u| u == 0.0), "{:?}", lp2.u_raw);
}

#[test]
fn lp3_adds_counter_thrust_on_the_antagonist() {
    // Eqs. 2.35-2.36 on the wrench above at u_dead = 2 N, u_disc = 10 / 25 = 0.4 N: u4 = 1 is in
    // (u_disc, u_dead), so u4 = 3 and its antagonist u1 = 2; B u still equals T.
    let ctx = context(40.0 / 3.0);
    let t = wrench([1.0, 0.0, 0.0, 0.0, 0.5, -0.5]);
    let out = allocate(Method::LpCounter, &ctx, &t, &ALL);
    for (i, &u) in out.u.iter().enumerate() {
        let expected = match i {
            3 => 3.0,
            0 => 2.0,
            _ => 0.0,
        };
        assert!((u - expected).abs() < 1e-9, "u{} = {u}", i + 1);
    }
    assert!((b_times(&ctx.b, &out.u) - &t).amax() < 1e-9);
    assert_eq!(out.status, AllocStatus::DeadZoneCorrected);
    assert_eq!(out.corrected, 0.0);
}

/// Outside eq. 4.16 (`f_ctrl t_mib > 1/2`, here 2/3: u_dead = 6.67 N of u_max = 10 N) eq. 2.36
/// lifts a dead-zone thrust of 3.5 N to 10.17 N, beyond the thruster. The method's assignment
/// `u_raw` is documented as clipped to `[0, u_max]`; it reported 10.17 N.
#[test]
fn lp3_counter_thrust_never_reports_more_than_u_max() {
    let line2 = Geometry::load("line2").unwrap();
    let s = TmfSettings {
        t_mib: 0.2,
        f_ctrl: 10.0 / 3.0,
        f_pwm: 1000.0 / 3.0,
        ..TmfSettings::default()
    };
    let ctx = AllocContext::new(&line2, &s);
    for force in [1.0, 3.5, 6.0] {
        let t = DVector::from_row_slice(&[force]);
        let out = allocate(Method::LpCounter, &ctx, &t, &[true, true]);
        for (i, (&raw, &u)) in out.u_raw.iter().zip(&out.u).enumerate() {
            assert!(
                (0.0..=s.u_max).contains(&raw),
                "F = {force}: raw{} = {raw}",
                i + 1
            );
            assert!(
                u == 0.0 || (s.u_dead()..=s.u_max).contains(&u),
                "F = {force}: u = {u}"
            );
        }
        // Eq. 2.36 where it fits: 1 N becomes 7.67 N against 6.67 N.
        if force == 1.0 {
            assert!((b_times(&ctx.b, &out.u)[0] - force).abs() < 1e-9);
        }
    }
}

/// At `f_ctrl = 1/t_mib` (eq. 2.48's limit, far outside eq. 4.16) `u_dead = u_max`: every command
/// below `u_max` is a dead-zone thrust, and eq. 2.36 clipped to `u_max` gives the pair
/// (u_max, u_max), a zero net force. LP3 fired it: 20 N s of fuel per second on `line2` for no
/// wrench, where cutting (LP1) gives the same zero force for nothing. Halfway, at
/// `f_ctrl t_mib = 3/4`, the clipped pair still nets `u_max - u_dead = 2.5 N` (more than
/// `u_disc` = 0.5 N) and is kept.
#[test]
fn lp3_does_not_fire_a_counter_thrust_pair_with_no_net_thrust() {
    let line2 = Geometry::load("line2").unwrap();
    let t_mib = 0.015;
    for (f_ctrl, force, expected) in [
        (1.0 / t_mib, 3.0, [0.0, 0.0]),
        (1.0 / t_mib, 9.0, [0.0, 0.0]),
        (50.0, 3.0, [10.0, 7.5]),
        (50.0, 1.0, [8.5, 7.5]),
    ] {
        let s = TmfSettings {
            t_mib,
            f_ctrl,
            f_pwm: 20.0 * f_ctrl,
            ..TmfSettings::default()
        };
        let ctx = AllocContext::new(&line2, &s);
        let t = DVector::from_row_slice(&[force]);
        let out = allocate(Method::LpCounter, &ctx, &t, &[true, true]);
        for (u, e) in out.u.iter().zip(expected) {
            assert!(
                (u - e).abs() < 1e-9,
                "f_ctrl {f_ctrl}, F = {force}: {:?}",
                out.u
            );
        }
        assert_eq!(out.status, AllocStatus::DeadZoneCorrected);
    }
}

/// `u_max` down to its documented minimum of 1e-9 N: LP1 (eq. 2.12) and MILP1 (eqs. 2.14-2.32)
/// still realise a wrench made of semi-continuous thrusts, at no more cost than those thrusts.
/// At 1e-9 N the simplex tolerances (about 1e-9 in absolute terms) were the whole thrust: LP1
/// and MILP1 returned status ok with the wrench entirely missed.
#[test]
fn tiny_thrusters_take_every_documented_weight() {
    // k2 = 1 N and MILP3 tolerances of 5 N are in their documented ranges (TmfSettings::validate
    // accepts them); at u_max = 1e-9 N the thrust-unit copy holds them as 1.07e9 and 5.4e9 per
    // unit, which the allocators built from it must not refuse as out of range.
    let mut s = TmfSettings {
        u_max: 1e-9,
        ..settings(10.0 / 3.0)
    };
    s.alloc.k2 = 1.0;
    s.alloc.milp_tol_force = 5.0;
    s.alloc.milp_tol_torque = 5.0;
    s.validate().expect("documented ranges");
    let ctx = AllocContext::new(&ref24(), &s);
    let generator: Vec<f64> = (0..N)
        .map(|i| if i % 5 == 0 { 0.8e-9 } else { 0.0 })
        .collect();
    let t = b_times(&ctx.b, &generator);
    for method in Method::ALL.into_iter().filter(|m| m.is_optimization()) {
        let out = allocate(method, &ctx, &t, &ALL);
        assert!(
            out.u.iter().all(|&u| (0.0..=1e-9).contains(&u)),
            "{method:?}: {:?}",
            out.u
        );
    }
    let milp = allocate(Method::Milp, &ctx, &t, &ALL);
    assert_eq!(milp.status, AllocStatus::Ok);
    let error = (b_times(&ctx.b, &milp.u) - &t).amax();
    assert!(error <= 1e-9 * t.amax(), "MILP1 misses T by {error}");
}

#[test]
fn lp_and_milp_realise_wrenches_down_to_the_smallest_u_max() {
    let pattern = [(0, 0.3), (5, 0.7), (9, 1.0), (17, 0.55), (22, 0.9)];
    for u_max in [1e-9, 3e-8, 1e-6, 1e-4] {
        let s = TmfSettings {
            u_max,
            ..settings(10.0 / 3.0)
        };
        let ctx = AllocContext::new(&ref24(), &s);
        let mut generator = vec![0.0; N];
        for &(i, fraction) in &pattern {
            generator[i] = fraction * u_max;
        }
        let t = b_times(&ctx.b, &generator);
        let tolerance = 1e-9 * t.amax();
        let lp = allocate(Method::Lp, &ctx, &t, &ALL);
        let lp_error = (b_times(&ctx.b, &lp.u_raw) - &t).amax();
        assert!(
            lp_error <= tolerance,
            "u_max {u_max}: LP1 misses T by {lp_error}"
        );
        let lp_fuel: f64 = lp.u_raw.iter().sum();
        let generator_fuel: f64 = generator.iter().sum();
        assert!(
            lp_fuel <= generator_fuel * (1.0 + 1e-9),
            "u_max {u_max}: LP1 fuel {lp_fuel}"
        );
        let milp = allocate(Method::Milp, &ctx, &t, &ALL);
        assert_eq!(milp.status, AllocStatus::Ok, "u_max {u_max}");
        let milp_error = (b_times(&ctx.b, &milp.u) - &t).amax();
        assert!(
            milp_error <= tolerance,
            "u_max {u_max}: MILP1 misses T by {milp_error}"
        );
        let cost = |u: &[f64]| -> f64 {
            u.iter().sum::<f64>() + s.alloc.k2 * u.iter().filter(|&&v| v > 0.0).count() as f64
        };
        assert!(
            cost(&milp.u) <= cost(&generator) * (1.0 + 1e-9),
            "u_max {u_max}"
        );
        assert!(milp
            .u
            .iter()
            .all(|&u| u == 0.0 || (u >= s.u_dead() * (1.0 - 1e-9) && u <= u_max)));
    }
}

/// Commands far beyond the reach of thrusters of 1e-9 N: the sign-preserving QP (eq. 2.42)
/// answers and, as the minimiser of eq. 2.41 for a command a billion times the reach, pushes
/// along it. Before, a 1e6 N command was scaled to 1e6 times the reach (4e-3 N), where the fuel
/// weight (0.01 per N) outweighed it and every thruster stayed off with status ok; near
/// `f64::MAX` the command overflowed in the thrust unit (2^-30 N), `qp` ended in its numerical
/// fallback (`solver_fallback`) and the LP and MILP methods with all thrusters off.
#[test]
fn huge_commands_to_tiny_thrusters_get_the_sign_preserving_qp() {
    let s = TmfSettings {
        u_max: 1e-9,
        ..settings(10.0 / 3.0)
    };
    let ctx = AllocContext::new(&ref24(), &s);
    let methods = Method::ALL
        .into_iter()
        .filter(|&m| m.is_optimization() || m == Method::Qp);
    let commands = [
        [1e6, 0.0, 0.0, 0.0, 0.0, 0.0],
        [1e300, 0.0, 0.0, 0.0, 0.0, -1e300],
        [f64::MAX, 1.0, 0.0, 0.0, 0.0, 0.0],
    ];
    for values in commands {
        let t = wrench(values);
        for method in methods.clone() {
            let out = allocate(method, &ctx, &t, &ALL);
            let expected = match method {
                Method::Qp => [AllocStatus::Ok, AllocStatus::DeadZoneCorrected],
                _ => [AllocStatus::OutsideEnvelope; 2],
            };
            assert!(
                expected.contains(&out.status),
                "{method:?}: {:?}",
                out.status
            );
            let applied = b_times(&ctx.b, &out.u);
            for (i, (&a, &ti)) in applied.iter().zip(t.iter()).enumerate() {
                assert!(a * ti >= 0.0, "{method:?}: component {i} flips sign");
            }
            assert!(applied[0] > 0.0, "{method:?}: nothing along Fx");
        }
    }
}

#[test]
fn lp1_is_fuel_optimal_exact_and_sparse_on_scenario1() {
    let ctx = context(10.0 / 9.0);
    let mut lp = build(Method::Lp, &ctx).unwrap();
    let mut out = Allocation::new(N);
    let samples = scenario1_wrenches(300, 1);
    let mut total_assigned = 0;
    for (t, fuel) in &samples {
        lp.allocate(t, &ALL, &mut out);
        let ours: f64 = out.u_raw.iter().sum();
        assert!(
            (ours - fuel).abs() <= 1e-7 * fuel.max(1.0),
            "fuel {ours} vs {fuel}"
        );
        assert!((b_times(&ctx.b, &out.u_raw) - t).amax() < 1e-8);
        total_assigned += assigned(&out.u_raw);
    }
    // Table 2.10: LP1 assigns 9.86 thrusters on average (a vertex has at most 6 thrusters strictly
    // between 0 and u_max; an interior-point solution would spread over ~24).
    let mean = total_assigned as f64 / samples.len() as f64;
    eprintln!("LP1 mean assigned thrusters: {mean}");
    assert!(
        (mean - 9.86).abs() < 0.4,
        "LP1 assigns {mean} thrusters on average"
    );
}

#[test]
fn pseudoinverse_variants_assign_the_thesis_thruster_counts() {
    // Table 2.10: PI1 assigns 23 thrusters (the minimum is shifted to exactly zero), PI2 12 (one of
    // each antagonistic pair is negative and clipped), IPI 11.70 on average.
    let ctx = context(10.0 / 9.0);
    let samples = scenario1_wrenches(300, 2);
    let mut allocators: Vec<(Method, Box<dyn Allocator>)> =
        [Method::PinvShift, Method::PinvDouble, Method::Ipi]
            .into_iter()
            .map(|m| (m, build(m, &ctx).unwrap()))
            .collect();
    let mut out = Allocation::new(N);
    let mut ipi_total = 0;
    for (t, _) in &samples {
        for (method, allocator) in allocators.iter_mut() {
            allocator.allocate(t, &ALL, &mut out);
            assert!(out
                .u_raw
                .iter()
                .chain(&out.u)
                .all(|&u| (0.0..=10.0).contains(&u)));
            let count = assigned(&out.u_raw);
            match method {
                Method::PinvShift => assert_eq!(count, 23, "PI1 for {t}"),
                Method::PinvDouble => assert_eq!(count, 12, "PI2 for {t}"),
                _ => ipi_total += count,
            }
        }
    }
    let ipi_mean = ipi_total as f64 / samples.len() as f64;
    eprintln!("IPI mean assigned thrusters: {ipi_mean}");
    assert!(
        (ipi_mean - 11.70).abs() < 0.4,
        "IPI assigns {ipi_mean} on average"
    );
}

#[test]
fn dead_zone_handling_matches_tables_2_6_2_10_and_2_11_at_13_hz() {
    // Scenario 1 at f_ctrl = 13.33 Hz, f_pwm = 333 Hz (u_dead = 2 N, u_disc = 0.4 N). Thesis values
    // (assigned = before, actuated = after the dead-zone handling; corrected thrust of Table 2.6):
    // LP1 actuates 8.65, LP2 9.26 with zero corrected thrust, LP3 10.58 with 0.049 N corrected,
    // QP1 assigns 11.96 thrusters. The thesis' dual simplex and ours may pick different vertices of
    // the degenerate optimal faces, hence the bands.
    let ctx = context(40.0 / 3.0);
    let samples = scenario1_wrenches(400, 6);
    let mut out = Allocation::new(N);
    let mean_of = |method: Method, out: &mut Allocation| {
        let mut allocator = build(method, &ctx).unwrap();
        let (mut actuated, mut assigned_total, mut corrected) = (0, 0, 0.0);
        for (t, _) in &samples {
            allocator.allocate(t, &ALL, out);
            actuated += assigned(&out.u);
            assigned_total += assigned(&out.u_raw);
            corrected += out.corrected;
        }
        let k = samples.len() as f64;
        (
            actuated as f64 / k,
            assigned_total as f64 / k,
            corrected / k,
        )
    };
    let (lp1_actuated, _, lp1_corrected) = mean_of(Method::Lp, &mut out);
    let (lp2_actuated, _, lp2_corrected) = mean_of(Method::LpRound, &mut out);
    let (lp3_actuated, _, lp3_corrected) = mean_of(Method::LpCounter, &mut out);
    let (_, qp_assigned, _) = mean_of(Method::Qp, &mut out);
    eprintln!(
        "LP1 {lp1_actuated} / {lp1_corrected}, LP2 {lp2_actuated}, LP3 {lp3_actuated} / \
         {lp3_corrected}, QP1 assigned {qp_assigned}"
    );
    assert!(
        (lp1_actuated - 8.65).abs() < 0.4,
        "LP1 actuates {lp1_actuated}"
    );
    assert!(
        (lp1_corrected - 1.206).abs() < 0.25,
        "LP1 corrects {lp1_corrected}"
    );
    assert!(
        (lp2_actuated - 9.26).abs() < 0.4,
        "LP2 actuates {lp2_actuated}"
    );
    assert_eq!(lp2_corrected, 0.0);
    assert!(
        (lp3_actuated - 10.58).abs() < 0.4,
        "LP3 actuates {lp3_actuated}"
    );
    assert!(lp3_corrected < 0.1, "LP3 corrects {lp3_corrected}");
    // QP1's assigned count (11.96 in Table 2.10) is not asserted: B^T W B is singular, so the QP
    // optimum is a face, not a point, and the count depends on the solver. The thesis' interior
    // point (like Clarabel) returns the centre of that face (every thruster the face allows on);
    // the active-set kernel returns a sparser optimum of the same objective (about 9.9 here).
    // Its objective is checked against Clarabel in tests/qp_kernel.rs.
    assert!(qp_assigned > 0.0);
}

#[test]
fn pseudoinverse_variants_follow_their_equations_for_a_small_wrench() {
    // Independent B^+ from eq. 2.6 with eps = 0: B^T (B B^T)^-1 (the allocator uses the SVD, eq. 2.8).
    let ctx = context(10.0 / 9.0);
    let b = &ctx.b;
    let pinv = b.transpose() * (b * b.transpose()).try_inverse().unwrap();
    let t = wrench([0.3, -0.2, 0.1, 0.05, -0.1, 0.2]);
    let u0 = &pinv * &t;
    let shifted = u0.add_scalar(-u0.min()); // eq. 2.10
    let doubled = &u0 * 2.0; // eq. 2.11
    for (method, expected) in [
        (Method::Pinv, &u0),
        (Method::PinvShift, &shifted),
        (Method::PinvDouble, &doubled),
    ] {
        let out = allocate(method, &ctx, &t, &ALL);
        for (raw, e) in out.u_raw.iter().zip(expected.iter()) {
            assert!(
                (raw - e.clamp(0.0, 10.0)).abs() < 1e-12,
                "{method}: {raw} vs {e}"
            );
        }
    }
    // Nothing saturates at this size: the shift moves along the null space (B 1 = 0) and the
    // doubled positive half replaces the antagonistic pairs, so PI1, PI2 and IPI keep T exactly.
    for method in [Method::PinvShift, Method::PinvDouble, Method::Ipi] {
        let out = allocate(method, &ctx, &t, &ALL);
        assert!((b_times(b, &out.u_raw) - &t).amax() < 1e-12, "{method}");
    }
}

#[test]
fn ipi_stays_in_bounds_and_reproduces_reachable_wrenches() {
    let ctx = context(10.0 / 3.0);
    let mut ipi = build(Method::Ipi, &ctx).unwrap();
    let mut out = Allocation::new(N);
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut exact = 0;
    for _ in 0..300 {
        let scale = if rng.gen_bool(0.5) { 5.0 } else { 80.0 };
        let t = DVector::from_fn(6, |_, _| rng.gen_range(-scale..scale));
        ipi.allocate(&t, &ALL, &mut out);
        assert!(out.u_raw.iter().all(|&u| (0.0..=10.0).contains(&u)), "{t}");
        if (b_times(&ctx.b, &out.u_raw) - &t).amax() < 1e-9 {
            exact += 1;
        }
    }
    // Small wrenches (half the samples) need no saturation: B^+ restricted to the positive
    // thrusters reproduces them.
    assert!(exact >= 140, "only {exact} of 300 reproduced");
}

#[test]
fn qp_respects_the_sign_constraints_and_never_overshoots() {
    // Eq. 2.42: 0 <= (B u)_i <= T_i for T_i >= 0 and T_i <= (B u)_i <= 0 otherwise, for wrenches
    // inside and far outside the envelope.
    let ctx = context(10.0 / 3.0);
    let mut qp = SignPreservingQp::new(&ctx, 0.01);
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    let mut u = [0.0; N];
    for _ in 0..200 {
        let scale = if rng.gen_bool(0.5) { 40.0 } else { 200.0 };
        let mut t = DVector::from_fn(6, |_, _| rng.gen_range(-scale..scale));
        if rng.gen_bool(0.3) {
            t[rng.gen_range(0..6)] = 0.0;
        }
        assert!(qp.solve(&t, &ALL, &mut u), "QP failed for {t}");
        let applied = b_times(&ctx.b, &u);
        for i in 0..6 {
            let tolerance = 1e-6 * (1.0 + t[i].abs());
            assert!(
                applied[i].abs() <= t[i].abs() + tolerance,
                "overshoot on axis {i}: {applied} vs {t}"
            );
            assert!(
                applied[i] * t[i] >= -tolerance,
                "sign flip on axis {i}: {applied} vs {t}"
            );
        }
        assert!(u.iter().all(|&v| (0.0..=10.0).contains(&v)));
    }
}

#[test]
fn qp_with_tiny_fuel_weight_reproduces_reachable_wrenches() {
    let ctx = context(10.0 / 3.0);
    let mut qp = SignPreservingQp::new(&ctx, 1e-7);
    let mut u = [0.0; N];
    for (t, _) in scenario1_wrenches(40, 3) {
        assert!(qp.solve(&t, &ALL, &mut u));
        let error = (b_times(&ctx.b, &u) - &t).amax();
        assert!(error < 1e-3, "QP error {error} for {t}");
    }
}

#[test]
fn wrenches_outside_the_envelope_fall_back_to_the_qp() {
    // 60 N along x exceeds the 40 N of the four +x thrusters: LP1 is infeasible and the
    // sign-preserving QP delivers the boundary wrench [40 0 0 0 0 0].
    let ctx = context(10.0 / 3.0);
    let t = wrench([60.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    for method in [Method::Lp, Method::LpRound, Method::LpCounter] {
        let out = allocate(method, &ctx, &t, &ALL);
        assert_eq!(out.status, AllocStatus::OutsideEnvelope, "{method}");
        let applied = b_times(&ctx.b, &out.u);
        assert!(
            (applied - wrench([40.0, 0.0, 0.0, 0.0, 0.0, 0.0])).amax() < 1e-4,
            "{method}"
        );
    }
}

#[test]
fn qp_allocator_cuts_the_dead_zone() {
    let ctx = context(40.0 / 3.0);
    let out = allocate(
        Method::Qp,
        &ctx,
        &wrench([1.0, 0.0, 0.0, 0.0, 0.5, -0.5]),
        &ALL,
    );
    // u4 = 1 - 0.01 / 1.5 (see the qp module tests) lies below u_dead = 2 N and is cut.
    assert_eq!(out.status, AllocStatus::DeadZoneCorrected);
    assert!(out.u.iter().all(|&u| u == 0.0));
    assert!(
        (out.corrected - (1.0 - 0.01 / 1.5)).abs() < 1e-4,
        "{}",
        out.corrected
    );
}

#[test]
fn unavailable_thrusters_get_exact_zeros_and_lp_still_reproduces_the_wrench() {
    let ctx = context(10.0 / 9.0);
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut allocators: Vec<(Method, Box<dyn Allocator>)> = [
        Method::Pinv,
        Method::PinvShift,
        Method::PinvDouble,
        Method::Ipi,
        Method::Lp,
        Method::LpRound,
        Method::LpCounter,
        Method::Qp,
    ]
    .into_iter()
    .map(|m| (m, build(m, &ctx).unwrap()))
    .collect();
    let mut out = Allocation::new(N);
    let mut reproduced = 0;
    for _ in 0..60 {
        let mut available = ALL;
        for _ in 0..rng.gen_range(1..=2) {
            available[rng.gen_range(0..N)] = false;
        }
        let t = DVector::from_fn(6, |_, _| rng.gen_range(-15.0..15.0));
        let reachable = reference_fuel(&ctx.b, &t, &available, 10.0);
        for (method, allocator) in allocators.iter_mut() {
            allocator.allocate(&t, &available, &mut out);
            for j in (0..N).filter(|&j| !available[j]) {
                assert_eq!(out.u[j], 0.0, "{method}: failed thruster {} fires", j + 1);
                assert_eq!(out.u_raw[j], 0.0, "{method}");
            }
            if *method == Method::Lp {
                match reachable {
                    Some(fuel) => {
                        assert!((b_times(&ctx.b, &out.u_raw) - &t).amax() < 1e-8);
                        assert!(
                            (out.u_raw.iter().sum::<f64>() - fuel).abs() < 1e-7 * fuel.max(1.0)
                        );
                        reproduced += 1;
                    }
                    None => assert_eq!(out.status, AllocStatus::OutsideEnvelope),
                }
            }
        }
    }
    assert!(reproduced > 20, "too few reachable samples ({reproduced})");
}

#[test]
fn nan_input_gives_invalid_input_for_every_method() {
    let ctx = context(10.0 / 3.0);
    let t = wrench([1.0, f64::NAN, 0.0, 0.0, 0.0, 0.0]);
    for method in [
        Method::Pinv,
        Method::PinvShift,
        Method::PinvDouble,
        Method::Ipi,
        Method::Lp,
        Method::LpRound,
        Method::LpCounter,
        Method::Qp,
    ] {
        let out = allocate(method, &ctx, &t, &ALL);
        assert_eq!(out.status, AllocStatus::InvalidInput, "{method}");
        assert!(out.u.iter().all(|&u| u == 0.0));
    }
}

/// A 6-axis layout: the six thrusters of one corner pair that only push +x, +y, +z and their
/// torques, plus three opposing ones; neither symmetric nor fully antagonistic.
fn lopsided_layout() -> Geometry {
    let thrusters: Vec<String> = [
        ([0.5, 0.5, 0.5], [-1.0, 0.0, 0.0]),
        ([-0.5, -0.5, 0.5], [1.0, 0.0, 0.0]),
        ([0.5, 0.5, 0.5], [0.0, -1.0, 0.0]),
        ([-0.5, -0.5, 0.5], [0.0, 1.0, 0.0]),
        ([0.5, 0.5, 0.5], [0.0, 0.0, -1.0]),
        ([-0.5, -0.5, -0.5], [0.0, 0.0, 1.0]),
        ([0.5, -0.5, -0.5], [0.0, 1.0, 0.0]),
    ]
    .iter()
    .enumerate()
    .map(|(i, (p, d))| format!(r#"{{"name":"L{i}","position":{p:?},"direction":{d:?}}}"#))
    .collect();
    let json = format!(
        r#"{{"name":"lopsided","thrusters":[{}]}}"#,
        thrusters.join(",")
    );
    Geometry::from_layout(&Layout::from_json(&json).unwrap()).unwrap()
}

#[test]
fn layouts_without_symmetry_or_antagonists_are_rejected_by_name() {
    let geometry = lopsided_layout();
    let ctx = AllocContext::new(&geometry, &settings(10.0 / 3.0));
    match build(Method::PinvShift, &ctx).err() {
        Some(error @ SettingsError::NotSymmetric { .. }) => {
            let text = error.to_string();
            assert!(
                text.contains("lopsided") && text.starts_with("pinv_shift"),
                "{text}"
            );
        }
        other => panic!("pinv_shift: expected NotSymmetric, got {other:?}"),
    }
    for method in [Method::PinvDouble, Method::LpCounter] {
        match build(method, &ctx).err() {
            Some(SettingsError::NoAntagonist {
                layout,
                method: name,
                thruster,
            }) => {
                assert_eq!(layout, "lopsided");
                assert_eq!(name, method.name());
                // Named as in the layout file (was its column, '#1', found by an outside audit).
                assert!(geometry.thruster_names.contains(&thruster), "{thruster}");
            }
            other => panic!("{method}: expected NoAntagonist, got {other:?}"),
        }
    }
    assert!(build(Method::Lp, &ctx).is_ok() && build(Method::Ipi, &ctx).is_ok());
}

#[test]
fn thr_force_mapping_refuses_a_layout_without_torque_axes_by_name() {
    let json = r#"{"name":"line_x","axes":["Fx"],"thrusters":[
        {"name":"A","position":[0,0,0],"direction":[1,0,0]},
        {"name":"B","position":[0,0,0],"direction":[-1,0,0]}]}"#;
    let geometry = Geometry::from_layout(&Layout::from_json(json).unwrap()).unwrap();
    let ctx = AllocContext::new(&geometry, &settings(10.0 / 3.0));
    match build(Method::ThrForceMapping, &ctx).err() {
        Some(error @ SettingsError::NoTorqueAxis { .. }) => {
            let text = error.to_string();
            assert!(
                text.contains("line_x") && text.contains("(its axes: Fx)"),
                "{text}"
            );
        }
        other => panic!("expected NoTorqueAxis, got {other:?}"),
    }
}

#[test]
fn hot_path_does_not_allocate() {
    // In-envelope wrenches, so the LP methods never reach the (allocating) Clarabel QP fallback.
    let ctx = context(10.0 / 3.0);
    let samples = scenario1_wrenches(20, 4);
    let mut out = Allocation::new(N);
    let mut one_failed = ALL;
    one_failed[5] = false;
    let cases = [
        (Method::Pinv, one_failed),
        (Method::PinvShift, one_failed),
        (Method::PinvDouble, one_failed),
        (Method::Ipi, one_failed),
        (Method::Ipi, ALL),
        (Method::Lp, ALL),
        (Method::LpRound, ALL),
        (Method::LpCounter, ALL),
        (Method::ThrForceMapping, one_failed),
        (Method::ThrForceMapping, ALL),
    ];
    for (method, mask) in cases {
        let mut allocator = build(method, &ctx).unwrap();
        // The first call with a new mask may reconfigure (allowed to allocate).
        allocator.allocate(&samples[0].0, &mask, &mut out);
        let before = allocations();
        for (t, _) in &samples {
            allocator.allocate(t, &mask, &mut out);
        }
        assert_eq!(allocations() - before, 0, "{method} allocates per step");
    }
}

#[test]
fn thr_force_mapping_takes_a_moved_centre_of_mass_without_allocating() {
    let mut geometry = ref24();
    let ctx = AllocContext::new(&geometry, &settings(10.0 / 3.0));
    let mut allocator = build(Method::ThrForceMapping, &ctx).unwrap();
    let t = wrench([1.0, -2.0, 0.5, 0.4, -0.3, 0.8]);
    let mut out = Allocation::new(N);
    allocator.allocate(&t, &ALL, &mut out);
    let before = allocations();
    for k in 0..20 {
        geometry.set_center_of_mass([0.002 * k as f64, -0.01, 0.03]);
        allocator.update_geometry(&geometry);
        allocator.allocate(&t, &ALL, &mut out);
    }
    assert_eq!(allocations() - before, 0);
    // The torque about the moved centre of mass is delivered (ref24 is pure-couple symmetric).
    let delivered = geometry.wrench_of(&out.u);
    for axis in 3..6 {
        assert!((delivered[axis] - t[axis]).abs() < 1e-9, "{delivered}");
    }
}

/// Wrenches produced by thrusts of exactly 0, u_dead or u_max (degenerate LP1 vertices, where a
/// basic thruster at zero computes as round-off such as 1e-17 N, one at u_dead as u_dead -
/// 1e-16, which the cut would zero): solved in sequence (warm starts) on every built-in layout,
/// LP1 never returns round-off of 0 or u_dead, and the status is
/// dead-zone corrected exactly when some LP thrust lies inside `(0, u_dead)` (Table 2.6).
#[test]
fn lp1_reports_no_round_off_thrust_as_a_dead_zone_correction() {
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    let mut degenerate = 0;
    for name in [
        "ref24", "cube8", "cube8b", "pyth12", "cube16", "cube16b", "cube24", "cube24b",
    ] {
        let geometry = Geometry::load(name).unwrap();
        let ctx = AllocContext::new(&geometry, &settings(10.0 / 3.0));
        let n = ctx.n();
        let mut allocator = build(Method::Lp, &ctx).unwrap();
        let mut out = Allocation::new(n);
        let available = vec![true; n];
        for _ in 0..200 {
            let levels = [0.0, ctx.u_dead, ctx.u_max];
            let u: Vec<f64> = (0..n).map(|_| levels[rng.gen_range(0..3)]).collect();
            let t = b_times(&ctx.b, &u);
            allocator.allocate(&t, &available, &mut out);
            assert!(matches!(
                out.status,
                AllocStatus::Ok | AllocStatus::DeadZoneCorrected
            ));
            let limit = 1e-9 * (1.0 + t.amax());
            let round_off = |v: f64| {
                (v != 0.0 && v.abs() <= limit)
                    || (v != ctx.u_dead && (v - ctx.u_dead).abs() <= limit)
            };
            assert!(
                !out.u_raw.iter().any(|&v| round_off(v)),
                "{name}: round-off of 0 or u_dead in {:?}",
                out.u_raw
            );
            let inside = out.u_raw.iter().any(|&v| v > 0.0 && v < ctx.u_dead);
            let expected = if inside {
                AllocStatus::DeadZoneCorrected
            } else {
                AllocStatus::Ok
            };
            assert_eq!(out.status, expected, "{name}: T = {t}, raw {:?}", out.u_raw);
            degenerate += out.u_raw.iter().filter(|&&v| v == 0.0).count();
        }
    }
    assert!(degenerate > 0);
}

/// Every method answers wrongly sized arguments (wrench, availability, output buffers) with
/// `invalid_input` and all thrusters off, instead of a panic, a resize or a guess.
#[test]
fn wrongly_sized_arguments_give_invalid_input_for_every_method() {
    let ctx = context(10.0 / 3.0);
    let n = ctx.n();
    let t = wrench([1.0, -2.0, 0.5, 0.0, 0.3, 0.0]);
    let short_t = DVector::from_row_slice(&[1.0, -2.0, 0.5, 0.0, 0.3]);
    let short_mask = vec![true; n - 1];
    for method in Method::ALL {
        let mut allocator = build(method, &ctx).unwrap();
        for (what, t, available, buffers) in [
            ("wrench of 5", &short_t, &ALL[..], n),
            ("availability of n - 1", &t, &short_mask[..], n),
            ("buffers of n - 1", &t, &ALL[..], n - 1),
        ] {
            let mut out = Allocation::new(buffers);
            out.u.fill(1.0);
            allocator.allocate(t, available, &mut out);
            assert_eq!(out.status, AllocStatus::InvalidInput, "{method}: {what}");
            assert!(out.u.iter().all(|&u| u == 0.0), "{method}: {what}");
            assert_eq!(out.u.len(), buffers, "{method}: {what}: buffers resized");
        }
    }
}

#[test]
fn pseudoinverse_methods_keep_rows_of_very_different_scale() {
    // Found by an outside audit: with torque arms of 1e5 m (or positions in micrometres) the
    // Gram eigenvalues of the force and torque rows are 1e10 apart, the relative threshold
    // dropped the force row, and pinv, pinv_shift, pinv_double and ipi delivered no force at all
    // (status ok). Pairs at y = +-arm firing along +-x, axes Fx and Tz:
    // B = [[1, 1, -1, -1], [-arm, arm, arm, -arm]] has orthogonal rows, so
    // B^+ T = B^T diag(1/4, 1/(4 arm^2)) T (eq. 2.5), PI1 adds |min| 1 (eq. 2.10), PI2 doubles and
    // drops negatives (eq. 2.11), and Algorithm 1 re-solves on the thrusters left positive.
    for arm in [1.0, 1e3, 1e5, 1e6] {
        let thrusters: Vec<String> = [(arm, 1.0), (-arm, 1.0), (arm, -1.0), (-arm, -1.0)]
            .iter()
            .enumerate()
            .map(|(i, (y, d))| {
                format!(r#"{{"name":"P{i}","position":[0,{y:?},0],"direction":[{d:?},0,0]}}"#)
            })
            .collect();
        let json = format!(
            r#"{{"name":"long_arms","axes":["Fx","Tz"],"thrusters":[{}]}}"#,
            thrusters.join(",")
        );
        let geometry = Geometry::from_layout(&Layout::from_json(&json).unwrap()).unwrap();
        let ctx = AllocContext::new(&geometry, &settings(10.0 / 3.0));
        let cases: [([f64; 2], [[f64; 4]; 4]); 2] = [
            (
                [2.0, 0.0],
                [
                    [0.5, 0.5, 0.0, 0.0], // pinv
                    [1.0, 1.0, 0.0, 0.0], // pinv_shift
                    [1.0, 1.0, 0.0, 0.0], // pinv_double
                    [1.0, 1.0, 0.0, 0.0], // ipi
                ],
            ),
            (
                [1.0, -3.0 * arm],
                [
                    [1.0, 0.0, 0.0, 0.5],
                    [2.0, 0.5, 0.0, 1.5],
                    [2.0, 0.0, 0.0, 1.0],
                    [2.0, 0.0, 0.0, 1.0],
                ],
            ),
        ];
        for (t, expected) in cases {
            let methods = [
                Method::Pinv,
                Method::PinvShift,
                Method::PinvDouble,
                Method::Ipi,
            ];
            for (method, want) in methods.iter().zip(expected) {
                let out = allocate(*method, &ctx, &DVector::from_row_slice(&t), &[true; 4]);
                for (got, want) in out.u_raw.iter().zip(want) {
                    assert!(
                        (got - want).abs() < 1e-9,
                        "{method} arm {arm:e} T {t:?}: {:?}, expected {want:?}",
                        out.u_raw
                    );
                }
            }
        }
    }
}
