//! A centre of mass that moves at run time (issue 11): `Tmf::set_center_of_mass` takes effect
//! at the next control tick; allocation, `planned` and `applied` then refer to the new point;
//! moving it back restores the original assignments bit for bit; the move survives state
//! save/restore; a bad value is refused by name; and the tick that moves it allocates nothing.
//!
//! The reference is the allocation matrix about the new centre of mass built here by hand from
//! the layout's thruster positions and directions: column `[d_i; (r_i - c) x d_i]`. With the
//! `ideal` modulator the impulse of interval k is `u t_ctrl`, and MILP1/LP1 realise a wrench
//! inside the envelope exactly (equality rows of eqs. 2.12 and 2.20) with no assignment in the
//! dead zone, so `B(c) impulse / t_ctrl` must equal the command.

use std::alloc::{GlobalAlloc, Layout as AllocLayout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicU64, Ordering};
use tmf::tmf::TmfError;
use tmf::{AllocStatus, Geometry, Layout, Method, ModulatorKind, Tmf, TmfSettings, Wrench};

struct CountingAllocator;

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}
static COUNTED: AtomicU64 = AtomicU64::new(0);

fn count_if_armed() {
    if COUNTING.try_with(|c| c.get()).unwrap_or(false) {
        COUNTED.fetch_add(1, Ordering::SeqCst);
    }
}

// SAFETY: forwards to the system allocator unchanged; only counts calls.
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: AllocLayout) -> *mut u8 {
        count_if_armed();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: AllocLayout) -> *mut u8 {
        count_if_armed();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: AllocLayout, new_size: usize) -> *mut u8 {
        count_if_armed();
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: AllocLayout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

fn allocations_during(f: impl FnOnce()) -> u64 {
    let before = COUNTED.load(Ordering::SeqCst);
    COUNTING.with(|c| c.set(true));
    f();
    COUNTING.with(|c| c.set(false));
    COUNTED.load(Ordering::SeqCst) - before
}

const MOVED: [f64; 3] = [0.03, -0.02, 0.05];
/// A wrench inside the envelope of ref24 about either point whose LP1 optimum has no
/// assignment in the dead zone about either point (MILP1 never has one).
const COMMAND: [f64; 6] = [6.0, -5.0, 4.0, -2.0, 1.5, -1.0];

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// `B(c)` of ref24 from its JSON positions and directions (no frame: body = geometry frame).
fn b_about(c: [f64; 3]) -> Vec<[f64; 6]> {
    let layout = Layout::builtin("ref24").unwrap();
    layout
        .thrusters
        .iter()
        .map(|t| {
            let (r, d) = (t.position.unwrap(), t.direction.unwrap());
            let arm = [r[0] - c[0], r[1] - c[1], r[2] - c[2]];
            let tau = cross(arm, d);
            [d[0], d[1], d[2], tau[0], tau[1], tau[2]]
        })
        .collect()
}

fn wrench_of(b: &[[f64; 6]], u: &[f64]) -> [f64; 6] {
    let mut w = [0.0; 6];
    for (column, &ui) in b.iter().zip(u) {
        for (row, value) in w.iter_mut().enumerate() {
            *value += column[row] * ui;
        }
    }
    w
}

fn assert_wrench(actual: [f64; 6], expected: [f64; 6], what: &str) {
    for (a, e) in actual.iter().zip(expected) {
        assert!((a - e).abs() < 1e-9, "{what}: {actual:?} != {expected:?}");
    }
}

fn ref24(method: Method, modulator: ModulatorKind) -> Tmf {
    let settings = TmfSettings {
        method,
        modulator,
        ..TmfSettings::default()
    };
    Tmf::new(Geometry::load("ref24").unwrap(), settings).unwrap()
}

/// Runs one control interval; returns (assignment, impulse of the interval / t_ctrl).
fn interval(tmf: &mut Tmf, k: u64) -> (Vec<f64>, Vec<f64>) {
    let t_ctrl = 1.0 / tmf.settings().f_ctrl;
    let before = tmf.outputs().impulse.clone();
    tmf.advance_to((k + 1) as f64 * t_ctrl).unwrap();
    let out = tmf.outputs();
    let mean: Vec<f64> = out
        .impulse
        .iter()
        .zip(&before)
        .map(|(now, then)| (now - then) / t_ctrl)
        .collect();
    (out.assigned.clone(), mean)
}

#[test]
fn impulses_realise_the_command_about_the_moved_centre_of_mass() {
    for method in [Method::Milp, Method::Lp] {
        let mut tmf = ref24(method, ModulatorKind::Ideal);
        let command = Wrench::from_row_slice(&COMMAND);
        tmf.set_command(&command);
        let (original, mean) = interval(&mut tmf, 0);
        assert_eq!(tmf.outputs().status, AllocStatus::Ok, "{method}");
        assert_wrench(wrench_of(&b_about([0.0; 3]), &mean), COMMAND, "origin");

        tmf.set_center_of_mass(MOVED).unwrap();
        assert_eq!(
            tmf.center_of_mass(),
            [0.0; 3],
            "takes effect at the next tick"
        );
        let (moved, mean) = interval(&mut tmf, 1);
        assert_eq!(tmf.center_of_mass(), MOVED);
        assert_eq!(tmf.outputs().status, AllocStatus::Ok, "{method}");
        assert_ne!(
            moved, original,
            "{method}: the assignment follows the centre of mass"
        );
        let b = b_about(MOVED);
        assert_wrench(
            wrench_of(&b, &mean),
            COMMAND,
            "impulses about the moved CoM",
        );
        assert_wrench(tmf.outputs().planned.into(), COMMAND, "planned");
        assert_wrench(
            tmf.outputs().applied.into(),
            COMMAND,
            "applied over the interval",
        );
        // Torque about the moved point = torque about the origin - c x F.
        let about_origin = wrench_of(&b_about([0.0; 3]), &mean);
        assert!(
            (about_origin[3] - COMMAND[3]).abs() > 1e-3,
            "the move matters"
        );

        tmf.set_center_of_mass([0.0; 3]).unwrap();
        let (back, _) = interval(&mut tmf, 2);
        assert_eq!(
            back, original,
            "{method}: moving back restores the assignment"
        );
    }
}

#[test]
fn a_move_set_inside_an_interval_waits_for_the_next_tick() {
    let mut tmf = ref24(Method::Lp, ModulatorKind::Ideal);
    tmf.set_command(&Wrench::from_row_slice(&COMMAND));
    tmf.advance_to(0.1).unwrap();
    let assigned = tmf.outputs().assigned.clone();
    let planned = tmf.outputs().planned;
    tmf.set_center_of_mass(MOVED).unwrap();
    tmf.advance_to(0.2999).unwrap();
    assert_eq!(tmf.outputs().assigned, assigned);
    assert_eq!(tmf.outputs().planned, planned);
    tmf.advance_to(0.3001).unwrap();
    assert_ne!(tmf.outputs().assigned, assigned);
    assert_eq!(tmf.center_of_mass(), MOVED);
}

#[test]
fn bad_centres_of_mass_are_refused_by_name_and_change_nothing() {
    let mut tmf = ref24(Method::Pinv, ModulatorKind::Pwm);
    tmf.set_center_of_mass(MOVED).unwrap();
    for (axis, name) in ["com_x", "com_y", "com_z"].iter().enumerate() {
        for bad in [f64::NAN, f64::INFINITY, -1e7] {
            let mut c = [0.0; 3];
            c[axis] = bad;
            let error = tmf.set_center_of_mass(c).unwrap_err();
            assert!(matches!(error, TmfError::CenterOfMass { .. }));
            assert!(error.to_string().contains(name), "{error}");
        }
    }
    tmf.advance_to(0.01).unwrap();
    assert_eq!(tmf.center_of_mass(), MOVED);
}

#[test]
fn the_centre_of_mass_travels_with_the_state_and_reset_restores_the_layouts() {
    let mut tmf = ref24(Method::Lp, ModulatorKind::Pwm);
    tmf.set_command(&Wrench::from_row_slice(&COMMAND));
    tmf.set_center_of_mass(MOVED).unwrap();
    tmf.advance_to(0.45).unwrap();
    tmf.set_center_of_mass([-0.01, 0.0, 0.02]).unwrap(); // pending at the save
    let state = tmf.save_state();
    let json = serde_json::to_string(&state).unwrap();
    let mut other = ref24(Method::Lp, ModulatorKind::Pwm);
    other
        .restore_state(&serde_json::from_str(&json).unwrap())
        .unwrap();
    assert_eq!(other.center_of_mass(), MOVED);
    for t in [0.6, 0.9] {
        tmf.advance_to(t).unwrap();
        other.advance_to(t).unwrap();
        assert_eq!(other.outputs().assigned, tmf.outputs().assigned, "t = {t}");
        assert_eq!(other.outputs().impulse, tmf.outputs().impulse, "t = {t}");
        assert_eq!(other.outputs().planned, tmf.outputs().planned, "t = {t}");
    }
    assert_eq!(other.center_of_mass(), [-0.01, 0.0, 0.02]);
    tmf.reset();
    assert_eq!(tmf.center_of_mass(), [0.0; 3]);
    // The layout's own centre of mass is the default.
    let mut layout = Layout::builtin("ref24").unwrap();
    layout.center_of_mass = Some([0.1, 0.0, 0.0]);
    let mut offset = Tmf::new(
        Geometry::from_layout(&layout).unwrap(),
        TmfSettings::default(),
    )
    .unwrap();
    assert_eq!(offset.center_of_mass(), [0.1, 0.0, 0.0]);
    offset.set_center_of_mass([0.0; 3]).unwrap();
    offset.advance_to(0.01).unwrap();
    offset.reset();
    assert_eq!(offset.center_of_mass(), [0.1, 0.0, 0.0]);
}

/// Methods whose `update_geometry` still allocates: none since the sign-preserving QP (eq. 2.41,
/// also the outside-envelope fallback of the LP and MILP families) runs on the dense active-set
/// kernel.
const QP_UPDATE_ALLOCATES: [Method; 0] = [];

#[test]
fn moving_the_centre_of_mass_at_every_tick_allocates_nothing() {
    let mut checked = 0;
    for method in Method::ALL {
        if QP_UPDATE_ALLOCATES.contains(&method) {
            continue;
        }
        let mut tmf = ref24(method, ModulatorKind::Pwm);
        tmf.set_command(&Wrench::from_row_slice(&COMMAND));
        tmf.advance_to(0.3).unwrap();
        let t_ctrl = 0.3;
        let counted = allocations_during(|| {
            for k in 1..8u32 {
                let phase = f64::from(k);
                let c = [0.02 * phase.sin(), -0.03 * phase.cos(), 0.01 * phase];
                tmf.set_center_of_mass(c).unwrap();
                tmf.advance_to(f64::from(k + 1) * t_ctrl).unwrap();
            }
        });
        assert_eq!(counted, 0, "{method}: {counted} allocations");
        assert!(tmf.outputs().fuel > 0.0);
        checked += 1;
    }
    assert_eq!(checked, Method::ALL.len(), "every method");
}

#[test]
fn the_sign_preserving_fallback_allocates_nothing_while_the_centre_of_mass_moves() {
    // Far outside ref24's envelope (at most 40 N along x): every LP and MILP method falls back to
    // the sign-preserving QP with its dead-zone re-solves, and `qp` solves the same QP.
    let outside = [60.0, -50.0, 40.0, -20.0, 15.0, -10.0];
    for method in [
        Method::Lp,
        Method::LpRound,
        Method::LpCounter,
        Method::Milp,
        Method::MilpBand,
        Method::MilpTol,
        Method::Qp,
    ] {
        let mut tmf = ref24(method, ModulatorKind::Pwm);
        tmf.set_command(&Wrench::from_row_slice(&outside));
        tmf.advance_to(0.3).unwrap();
        let t_ctrl = 0.3;
        let counted = allocations_during(|| {
            for k in 1..8u32 {
                let phase = f64::from(k);
                let c = [0.02 * phase.sin(), -0.03 * phase.cos(), 0.01 * phase];
                tmf.set_center_of_mass(c).unwrap();
                let scaled = Wrench::from_row_slice(&outside) * (1.0 + 0.1 * phase);
                tmf.set_command(&scaled);
                tmf.advance_to(f64::from(k + 1) * t_ctrl).unwrap();
            }
        });
        assert_eq!(counted, 0, "{method}: {counted} allocations");
        if method != Method::Qp {
            assert_eq!(
                tmf.outputs().status,
                AllocStatus::OutsideEnvelope,
                "{method}"
            );
        }
        assert!(tmf.outputs().fuel > 0.0);
    }
}
