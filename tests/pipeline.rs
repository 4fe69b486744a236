//! Contract tests of the TMF pipeline (`tmf::Tmf`): tick timing on the integer slot clock,
//! zero-order hold, exact impulse bookkeeping, availability, invalid input, state save/restore,
//! reset, a one-hour run without drift and the no-allocation promise of `advance_to`.
//!
//! Expectations are computed by hand from the thesis: the 1-D pair `line2` (B = [1 -1]) has the
//! pseudoinverse B+ = [1/2, -1/2]^T (eq. 2.5), so a command Fx = F > 0 assigns u = (F/2, 0) after
//! clipping; LP1 (eq. 2.12) assigns u = (F, 0). The PWM fires floor(n_disc u / u_max) slots
//! (eq. 2.54) per interval, bang-bang fires the whole interval for u > 0 (eq. 2.49 with u_cut = 0).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::alloc::{GlobalAlloc, Layout as AllocLayout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicU64, Ordering};
use tmf::tmf::{StepReport, TmfError, TmfState};
use tmf::{AllocStatus, Geometry, Method, ModulatorKind, Outputs, Tmf, TmfSettings, Wrench};

// ---------------------------------------------------------------------------------------------
// Counting allocator: counts allocations of the current thread while it is armed.

struct CountingAllocator;

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}
static COUNTED_ALLOCATIONS: AtomicU64 = AtomicU64::new(0);

fn count_if_armed() {
    let armed = COUNTING.try_with(|c| c.get()).unwrap_or(false);
    if armed {
        COUNTED_ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
    }
}

unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: AllocLayout) -> *mut u8 {
        count_if_armed();
        System.alloc(layout)
    }
    unsafe fn alloc_zeroed(&self, layout: AllocLayout) -> *mut u8 {
        count_if_armed();
        System.alloc_zeroed(layout)
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: AllocLayout, new_size: usize) -> *mut u8 {
        count_if_armed();
        System.realloc(ptr, layout, new_size)
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: AllocLayout) {
        System.dealloc(ptr, layout)
    }
}

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

/// Allocations made by this thread while running `f`.
fn allocations_during(f: impl FnOnce()) -> u64 {
    let before = COUNTED_ALLOCATIONS.load(Ordering::SeqCst);
    COUNTING.with(|c| c.set(true));
    f();
    COUNTING.with(|c| c.set(false));
    COUNTED_ALLOCATIONS.load(Ordering::SeqCst) - before
}

// ---------------------------------------------------------------------------------------------
// Hand-computed references.

/// Thesis defaults: u_max = 10 N, t_mib = 15 ms, f_ctrl = 10/3 Hz, f_pwm = 1000/3 Hz, so
/// n_disc = 100 slots of 3 ms per 0.3 s interval and u_dead = 0.5 N (eq. 2.50).
fn settings(method: Method, modulator: ModulatorKind) -> TmfSettings {
    TmfSettings {
        method,
        modulator,
        ..TmfSettings::default()
    }
}

const N_DISC: u64 = 100;

fn line2(method: Method, modulator: ModulatorKind) -> Tmf {
    Tmf::new(
        Geometry::load("line2").unwrap(),
        settings(method, modulator),
    )
    .unwrap()
}

fn fx(force: f64) -> Wrench {
    Wrench::new(force, 0.0, 0.0, 0.0, 0.0, 0.0)
}

/// Pseudoinverse assignment of thruster T1 of line2 (eq. 2.5, clipped to [0, u_max] and cut
/// below u_dead of eq. 2.50).
fn pinv_line2_t1(force: f64, s: &TmfSettings) -> f64 {
    let u = (force / 2.0).clamp(0.0, s.u_max);
    if u < s.u_dead() {
        0.0
    } else {
        u
    }
}

/// PWM on-slots of one interval, eq. 2.54.
fn pwm_slots(u: f64, s: &TmfSettings) -> u64 {
    (s.n_disc() as f64 * u / s.u_max).floor() as u64
}

/// Impulse of `slots` full slots of one thruster [N s].
fn impulse_of_slots(slots: f64, s: &TmfSettings) -> f64 {
    slots * s.u_max / s.f_pwm
}

fn assert_close(actual: f64, expected: f64, what: &str) {
    let tolerance = 1e-9 * expected.abs().max(1.0);
    assert!(
        (actual - expected).abs() <= tolerance,
        "{what}: got {actual}, expected {expected}"
    );
}

/// Outputs without the one non-deterministic field.
fn deterministic(outputs: &Outputs) -> Outputs {
    Outputs {
        solve_time_us: 0.0,
        ..outputs.clone()
    }
}

fn bits(values: &[f64]) -> Vec<u64> {
    values.iter().map(|v| v.to_bits()).collect()
}

/// The tick count the contract promises after standing at slot position `s`: every tick whose
/// instant k n_disc lies strictly before `s` has been processed.
fn ticks_before(s: f64) -> u64 {
    if s <= 0.0 {
        0
    } else {
        (s / N_DISC as f64).ceil() as u64
    }
}

// ---------------------------------------------------------------------------------------------
// Tick timing.

#[test]
fn drifting_communication_points_hit_every_tick_once() {
    // An importer stepping one slot at a time accumulates t += h with h = 0.003 s, which is not
    // representable: the communication points drift off the slot grid by far less than 1e-6 slot.
    let mut tmf = line2(Method::Pinv, ModulatorKind::Pwm);
    let s = tmf.settings().clone();
    let force = 7.14; // u1 = 3.57 N -> 35 slots per interval
    let slots_per_interval = pwm_slots(pinv_line2_t1(force, &s), &s);
    assert_eq!(slots_per_interval, 35);
    tmf.set_command(&fx(force));
    let h = 1.0 / s.f_pwm;
    let mut t = 0.0;
    let mut total_ticks = 0;
    for step in 1..=20 * N_DISC {
        let starts_at_tick = (step - 1) % N_DISC == 0;
        t += h;
        let report = tmf.advance_to(t).unwrap();
        assert_eq!(report.ticks, u64::from(starts_at_tick), "step {step}");
        total_ticks += report.ticks;
        assert_eq!(total_ticks, (step - 1) / N_DISC + 1, "step {step}");
        assert_close(tmf.time(), step as f64 / s.f_pwm, "time()");
        if step % N_DISC == 0 {
            let k = step / N_DISC;
            let expected = impulse_of_slots((k * slots_per_interval) as f64, &s);
            assert_close(tmf.outputs().impulse[0], expected, "impulse T1 at tick");
            assert_eq!(tmf.outputs().impulse[1], 0.0, "T2 never fires");
            assert_eq!(tmf.outputs().valve_openings, k, "one pulse per interval");
        }
    }
}

#[test]
fn steps_may_end_on_tick_instants_computed_as_k_over_f_ctrl() {
    // k / f_ctrl and k n_disc / f_pwm differ in the last bits; both must mean "tick k".
    let mut tmf = line2(Method::Pinv, ModulatorKind::Pwm);
    let s = tmf.settings().clone();
    tmf.set_command(&fx(7.14));
    for k in 1..=50u64 {
        let report = tmf.advance_to(k as f64 / s.f_ctrl).unwrap();
        assert_eq!(report.ticks, 1, "interval {k}");
        assert_close(
            tmf.outputs().impulse[0],
            impulse_of_slots((35 * k) as f64, &s),
            "impulse",
        );
    }
}

#[test]
fn random_step_sizes_give_bit_identical_impulses_at_every_tick() {
    let s = settings(Method::Pinv, ModulatorKind::Pwm);
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let intervals = 40;
    let commands: Vec<f64> = (0..intervals).map(|_| rng.gen_range(-25.0..25.0)).collect();

    let mut slot_by_slot = line2(Method::Pinv, ModulatorKind::Pwm);
    let mut at_ticks_reference = Vec::new();
    for (k, &force) in commands.iter().enumerate() {
        slot_by_slot.set_command(&fx(force));
        for j in 1..=N_DISC {
            let slot = k as u64 * N_DISC + j;
            slot_by_slot.advance_to(slot as f64 / s.f_pwm).unwrap();
        }
        at_ticks_reference.push(deterministic(slot_by_slot.outputs()));
    }

    let mut random = line2(Method::Pinv, ModulatorKind::Pwm);
    for (k, &force) in commands.iter().enumerate() {
        random.set_command(&fx(force));
        let start = (k as u64 * N_DISC) as f64;
        let mut position = start;
        loop {
            // Sub-slot, slot-sized and multi-slot steps with arbitrary fractions.
            let step = match rng.gen_range(0..3) {
                0 => rng.gen_range(0.01..1.0),
                1 => 1.0,
                _ => rng.gen_range(1.0..30.0),
            };
            position = (position + step).min(start + N_DISC as f64);
            let t = if position == start + N_DISC as f64 {
                (k + 1) as f64 / s.f_ctrl
            } else {
                position / s.f_pwm
            };
            random.advance_to(t).unwrap();
            if position == start + N_DISC as f64 {
                break;
            }
        }
        let reference = &at_ticks_reference[k];
        let got = random.outputs();
        assert_eq!(
            bits(&got.impulse),
            bits(&reference.impulse),
            "tick {}",
            k + 1
        );
        assert_eq!(got.fuel.to_bits(), reference.fuel.to_bits());
        assert_eq!(got.valve_openings, reference.valve_openings);
        assert_eq!(got.on, reference.on);
        assert_eq!(got.assigned, reference.assigned);
        assert_eq!(got.planned, reference.planned);
    }
    // And the reference itself follows eqs. 2.5 and 2.54.
    let expected_t1: u64 = commands
        .iter()
        .map(|&f| pwm_slots(pinv_line2_t1(f, &s), &s))
        .sum();
    let expected_t2: u64 = commands
        .iter()
        .map(|&f| pwm_slots(pinv_line2_t1(-f, &s), &s))
        .sum();
    let last = at_ticks_reference.last().unwrap();
    assert_close(
        last.impulse[0],
        impulse_of_slots(expected_t1 as f64, &s),
        "T1",
    );
    assert_close(
        last.impulse[1],
        impulse_of_slots(expected_t2 as f64, &s),
        "T2",
    );
}

#[test]
fn one_step_may_span_several_intervals_with_the_held_command() {
    let mut tmf = line2(Method::Pinv, ModulatorKind::Pwm);
    let s = tmf.settings().clone();
    tmf.set_command(&fx(7.14)); // 35 slots per interval, centred: separate pulses
    let report = tmf.advance_to(5.0 / s.f_ctrl).unwrap();
    assert_eq!(report.ticks, 5);
    assert_eq!(report.invalid_input_ticks, 0);
    assert_close(
        tmf.outputs().impulse[0],
        impulse_of_slots(175.0, &s),
        "impulse",
    );
    assert_eq!(tmf.outputs().valve_openings, 5);
    // Mean force over the step: 35 slots of 100 at 10 N = 3.5 N (eq. 2.46).
    assert_close(tmf.outputs().applied[0], 3.5, "applied Fx");
    assert_close(tmf.outputs().planned[0], 3.5, "planned Fx");
    assert!(tmf.outputs().applied.rows(1, 5).iter().all(|v| *v == 0.0));

    // Full firing (u = u_max -> n_disc slots): one continuous pulse is one opening.
    let mut full = line2(Method::Pinv, ModulatorKind::Pwm);
    full.set_command(&fx(20.0));
    let report = full.advance_to(7.0 / s.f_ctrl).unwrap();
    assert_eq!(report.ticks, 7);
    assert_eq!(full.outputs().valve_openings, 1);
    assert_close(full.outputs().applied[0], 10.0, "applied Fx at full firing");
    assert_close(full.outputs().fuel, 7.0 * s.u_max / s.f_ctrl, "fuel");
}

#[test]
fn steps_shorter_than_a_slot_integrate_exactly() {
    let mut tmf = line2(Method::Lp, ModulatorKind::BangBang);
    let s = tmf.settings().clone();
    tmf.set_command(&fx(4.0)); // LP1: u = (4, 0); bang-bang fires T1 for the whole interval
    let quarter = 0.25 / s.f_pwm;
    let report = tmf.advance_to(quarter).unwrap();
    assert_eq!(report.ticks, 1);
    assert_close(
        tmf.outputs().impulse[0],
        impulse_of_slots(0.25, &s),
        "quarter",
    );
    assert!(tmf.outputs().on[0] && !tmf.outputs().on[1]);
    assert_eq!(tmf.outputs().thrust, vec![s.u_max, 0.0]);
    assert_eq!(tmf.outputs().n_on, 1);
    assert_close(tmf.outputs().applied[0], s.u_max, "applied while open");
    for q in 2..=7 {
        let report = tmf.advance_to(q as f64 * quarter).unwrap();
        assert_eq!(report.ticks, 0);
        assert_close(
            tmf.outputs().impulse[0],
            impulse_of_slots(0.25 * q as f64, &s),
            "partial slots",
        );
    }
    assert_eq!(tmf.outputs().valve_openings, 1);

    // A PWM pulse of 35 slots centred in 100 leaves the first slot off.
    let mut pwm = line2(Method::Pinv, ModulatorKind::Pwm);
    pwm.set_command(&fx(7.14));
    pwm.advance_to(0.5 / s.f_pwm).unwrap();
    assert_eq!(pwm.outputs().impulse[0], 0.0);
    assert!(!pwm.outputs().on[0]);
    assert_close(
        pwm.outputs().assigned[0],
        pinv_line2_t1(7.14, &s),
        "assigned",
    );
}

#[test]
fn the_command_is_sampled_at_the_tick_the_step_starts_from() {
    let mut tmf = line2(Method::Lp, ModulatorKind::BangBang);
    let s = tmf.settings().clone();
    let t_ctrl = 1.0 / s.f_ctrl;
    tmf.set_command(&fx(3.0));
    tmf.advance_to(0.4 * t_ctrl).unwrap();
    assert_close(tmf.outputs().assigned[0], 3.0, "LP1 assignment");
    // A new command mid-interval is held until the next tick.
    tmf.set_command(&fx(-3.0));
    tmf.advance_to(t_ctrl).unwrap();
    assert_close(tmf.outputs().assigned[0], 3.0, "still the sampled command");
    assert_close(
        tmf.outputs().impulse[0],
        s.u_max * t_ctrl,
        "T1 fired all interval",
    );
    assert_eq!(tmf.outputs().impulse[1], 0.0);
    assert!(tmf.outputs().on[0], "valves just before the tick instant");
    // At the tick instant the master has set the input: it is what tick 1 uses.
    let report = tmf.advance_to(1.5 * t_ctrl).unwrap();
    assert_eq!(report.ticks, 1);
    assert_eq!(tmf.outputs().assigned[0], 0.0);
    assert_close(tmf.outputs().assigned[1], 3.0, "LP1 assignment of T2");
    assert!(!tmf.outputs().on[0] && tmf.outputs().on[1]);
    assert_close(tmf.outputs().impulse[1], s.u_max * 0.5 * t_ctrl, "T2");
    assert_close(tmf.outputs().planned[0], -s.u_max, "planned Fx");
}

#[test]
fn availability_changes_take_effect_at_the_next_tick() {
    let mut tmf = line2(Method::Pinv, ModulatorKind::Pwm);
    let s = tmf.settings().clone();
    tmf.set_command(&fx(20.0)); // u1 = u_max: T1 fires all 100 slots
    tmf.advance_to(30.5 / s.f_pwm).unwrap();
    tmf.set_available(0, false);
    tmf.advance_to(1.0 / s.f_ctrl).unwrap();
    assert_close(
        tmf.outputs().impulse[0],
        impulse_of_slots(100.0, &s),
        "the current interval still fires",
    );
    tmf.advance_to(2.0 / s.f_ctrl).unwrap();
    assert_close(
        tmf.outputs().impulse[0],
        impulse_of_slots(100.0, &s),
        "T1 is off once unavailable",
    );
    assert_eq!(tmf.outputs().assigned[0], 0.0);
    assert!(!tmf.outputs().on[0]);
    tmf.set_available(0, true);
    tmf.set_available(99, false); // out of range: ignored, no panic
    tmf.advance_to(3.0 / s.f_ctrl).unwrap();
    assert_close(
        tmf.outputs().impulse[0],
        impulse_of_slots(200.0, &s),
        "available again",
    );
    assert_eq!(tmf.outputs().valve_openings, 2);
}

#[test]
fn a_nan_command_switches_everything_off_for_its_interval() {
    let mut tmf = line2(Method::Pinv, ModulatorKind::Pwm);
    let s = tmf.settings().clone();
    let t_ctrl = 1.0 / s.f_ctrl;
    tmf.set_command(&fx(20.0));
    tmf.advance_to(2.0 * t_ctrl).unwrap();
    tmf.set_command(&Wrench::new(f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0));
    let report = tmf.advance_to(2.5 * t_ctrl).unwrap();
    assert_eq!(report.ticks, 1);
    assert_eq!(report.invalid_input_ticks, 1);
    assert_close(
        report.first_invalid_tick_time.unwrap(),
        2.0 * t_ctrl,
        "time of the invalid tick",
    );
    assert_eq!(tmf.outputs().status, AllocStatus::InvalidInput);
    assert_eq!(tmf.outputs().n_on, 0);
    assert_eq!(tmf.outputs().assigned, vec![0.0, 0.0]);
    assert_eq!(tmf.outputs().applied, Wrench::zeros());
    assert_eq!(tmf.outputs().planned, Wrench::zeros());
    // Infinite torque counts too, and a step over several bad ticks counts each of them.
    tmf.set_command(&Wrench::new(1.0, 0.0, 0.0, 0.0, 0.0, f64::INFINITY));
    let report = tmf.advance_to(5.0 * t_ctrl).unwrap();
    assert_eq!(
        report.ticks, 2,
        "ticks 3 and 4; tick 5 starts the next step"
    );
    assert_eq!(report.invalid_input_ticks, 2);
    assert_close(
        report.first_invalid_tick_time.unwrap(),
        3.0 * t_ctrl,
        "first invalid tick of the step",
    );
    assert_close(
        tmf.outputs().impulse[0],
        impulse_of_slots(200.0, &s),
        "nothing fired",
    );
    tmf.set_command(&fx(20.0));
    let report = tmf.advance_to(6.0 * t_ctrl).unwrap();
    assert_eq!(
        report,
        StepReport {
            ticks: 1,
            ..StepReport::default()
        }
    );
    assert_ne!(tmf.outputs().status, AllocStatus::InvalidInput);
    assert_close(
        tmf.outputs().impulse[0],
        impulse_of_slots(300.0, &s),
        "fires again",
    );
}

#[test]
fn bad_times_are_typed_errors() {
    let mut tmf = line2(Method::Pinv, ModulatorKind::Pwm);
    tmf.advance_to(1.0).unwrap();
    assert!(matches!(
        tmf.advance_to(0.5),
        Err(TmfError::TimeReversal { .. })
    ));
    assert!(matches!(
        tmf.advance_to(f64::NAN),
        Err(TmfError::NotFinite { field: "t", .. })
    ));
    assert!(matches!(
        tmf.advance_to(f64::INFINITY),
        Err(TmfError::NotFinite { .. })
    ));
    assert!(matches!(
        tmf.advance_to(1e300),
        Err(TmfError::TimeOutOfRange { .. })
    ));
    // A zero-length step is no error and changes nothing.
    let before = deterministic(tmf.outputs());
    assert_eq!(tmf.advance_to(1.0).unwrap(), StepReport::default());
    assert_eq!(deterministic(tmf.outputs()), before);
    let bad = TmfSettings {
        f_pwm: 1001.0 / 3.0,
        ..TmfSettings::default()
    };
    let error = Tmf::new(Geometry::load("line2").unwrap(), bad)
        .err()
        .unwrap();
    assert!(matches!(error, TmfError::Settings(_)), "{error}");
    assert!(error.to_string().contains("n_disc"), "{error}");
}

#[test]
fn commands_and_wrenches_pass_through_the_body_frame() {
    // line2 rotated by +90 deg about z (R_G^B maps the geometry x-axis to body y, eq. 2.4): the
    // pair pushes along body y, so the controlled (body-frame) axis is Fy.
    let layout = tmf::Layout::from_json(
        r#"{"name":"line2_rotated","axes":["Fy"],
            "frame":{"rotation":[[0,-1,0],[1,0,0],[0,0,1]]},
            "thrusters":[{"name":"T1","column":[1,0,0,0,0,0]},
                         {"name":"T2","column":[-1,0,0,0,0,0]}]}"#,
    )
    .unwrap();
    let s = settings(Method::Pinv, ModulatorKind::Pwm);
    let mut tmf = Tmf::new(Geometry::from_layout(&layout).unwrap(), s.clone()).unwrap();
    tmf.set_command(&Wrench::new(0.0, 7.14, 0.0, 0.0, 0.0, 0.0));
    tmf.advance_to(1.0 / s.f_ctrl).unwrap();
    // 35 slots of 100 at 10 N (eqs. 2.5, 2.54, 2.46): 3.5 N along body y.
    let expected = Wrench::new(0.0, 3.5, 0.0, 0.0, 0.0, 0.0);
    assert!(
        (tmf.outputs().applied - expected).norm() < 1e-9,
        "{}",
        tmf.outputs().applied
    );
    assert!(
        (tmf.outputs().planned - expected).norm() < 1e-9,
        "{}",
        tmf.outputs().planned
    );
}

#[test]
fn ref24_interval_wrench_follows_the_pseudoinverse_and_eq_2_54() {
    let s = settings(Method::Pinv, ModulatorKind::Pwm);
    let geometry = Geometry::load("ref24").unwrap();
    let command = Wrench::new(6.0, -4.0, 3.0, 0.8, -0.5, 1.2);
    // Independent reference: B+ by SVD, clip to [0, u_max], cut below u_dead, floor to slots.
    let b_plus = geometry.b.clone().pseudo_inverse(1e-12).unwrap();
    let u = b_plus * nalgebra::DVector::from_column_slice(command.as_slice());
    let slots: Vec<f64> = u
        .iter()
        .map(|&u_i| {
            let clipped = u_i.clamp(0.0, s.u_max);
            let kept = if clipped < s.u_dead() { 0.0 } else { clipped };
            pwm_slots(kept, &s) as f64
        })
        .collect();
    let mut expected = Wrench::zeros();
    for (i, &n_on) in slots.iter().enumerate() {
        for axis in 0..6 {
            expected[axis] += geometry.b_full[(axis, i)] * n_on * s.u_max / s.n_disc() as f64;
        }
    }
    assert!(
        slots.iter().any(|&n| n > 0.0 && n < 100.0),
        "partial pulses: {slots:?}"
    );

    let mut tmf = Tmf::new(geometry, s.clone()).unwrap();
    tmf.set_command(&command);
    tmf.advance_to(1.0 / s.f_ctrl).unwrap();
    for (i, &n_on) in slots.iter().enumerate() {
        assert_close(
            tmf.outputs().impulse[i],
            impulse_of_slots(n_on, &s),
            "impulse",
        );
    }
    assert!(
        (tmf.outputs().applied - expected).norm() < 1e-9,
        "{}",
        tmf.outputs().applied
    );
    assert!((tmf.outputs().planned - expected).norm() < 1e-9);
    let pulses = slots.iter().filter(|&&n| n > 0.0).count() as u64;
    assert_eq!(tmf.outputs().valve_openings, pulses);
}

// ---------------------------------------------------------------------------------------------
// State.

/// Drives `tmf` through a fixed irregular schedule of commands, availability and step sizes,
/// returning the outputs after every step.
fn scripted_run(tmf: &mut Tmf, from_step: usize, steps: usize) -> Vec<Outputs> {
    let f_pwm = tmf.settings().f_pwm;
    let n = tmf.geometry().n_thrusters();
    let mut outputs = Vec::new();
    for step in from_step..from_step + steps {
        let phase = step as f64;
        tmf.set_command(&Wrench::new(
            12.0 * (0.37 * phase).sin(),
            3.0 * (0.11 * phase).cos(),
            -2.0,
            0.4 * (0.23 * phase).sin(),
            0.3,
            -0.2 * (0.05 * phase).cos(),
        ));
        if step % 17 == 3 {
            tmf.set_available(step % n, step % 2 == 0);
        }
        // 37.3 slots per step: crosses ticks mid-step and ends inside slots.
        tmf.advance_to(phase * 37.3 / f_pwm + 37.3 / f_pwm).unwrap();
        outputs.push(deterministic(tmf.outputs()));
    }
    outputs
}

fn ref24(method: Method, modulator: ModulatorKind) -> Tmf {
    Tmf::new(
        Geometry::load("ref24").unwrap(),
        settings(method, modulator),
    )
    .unwrap()
}

#[test]
fn save_and_restore_resume_bit_identically() {
    for modulator in [ModulatorKind::Pwm, ModulatorKind::BangBang] {
        let mut original = ref24(Method::Pinv, modulator);
        scripted_run(&mut original, 0, 11);
        let saved_time = original.time();
        let state = original.save_state();
        let json = serde_json::to_string(&state).unwrap();
        let continued = scripted_run(&mut original, 11, 15);

        let restored_state: TmfState = serde_json::from_str(&json).unwrap();
        assert_eq!(restored_state, state);
        let mut other = ref24(Method::Pinv, modulator);
        scripted_run(&mut other, 0, 3); // some unrelated history that restore must overwrite
        other.restore_state(&restored_state).unwrap();
        assert_eq!(other.time().to_bits(), saved_time.to_bits());
        let resumed = scripted_run(&mut other, 11, 15);
        for (a, b) in continued.iter().zip(&resumed) {
            assert_eq!(bits(&a.impulse), bits(&b.impulse));
            assert_eq!(a, b);
        }
        // And the same instance can go back in time to the saved state.
        original.restore_state(&state).unwrap();
        assert_eq!(scripted_run(&mut original, 11, 15), continued);
    }
}

#[test]
fn a_held_nan_command_survives_serialization() {
    let mut tmf = line2(Method::Pinv, ModulatorKind::Pwm);
    tmf.set_command(&fx(f64::NAN));
    tmf.advance_to(0.1).unwrap();
    let json = serde_json::to_string(&tmf.save_state()).unwrap();
    let mut other = line2(Method::Pinv, ModulatorKind::Pwm);
    other
        .restore_state(&serde_json::from_str(&json).unwrap())
        .unwrap();
    let report = other.advance_to(0.7).unwrap();
    assert_eq!(
        report.invalid_input_ticks, 2,
        "the NaN command is still held"
    );
}

#[test]
fn mismatching_states_are_rejected_and_change_nothing() {
    let mut source = line2(Method::Pinv, ModulatorKind::Pwm);
    source.set_command(&fx(7.14));
    source.advance_to(1.0).unwrap();
    let state = source.save_state();

    let mut other_settings = line2(Method::Lp, ModulatorKind::Pwm);
    other_settings.advance_to(0.2).unwrap();
    let before = deterministic(other_settings.outputs());
    assert!(matches!(
        other_settings.restore_state(&state),
        Err(TmfError::BadState(_))
    ));
    assert_eq!(deterministic(other_settings.outputs()), before);
    assert_close(other_settings.time(), 0.2, "time unchanged");

    let mut other_geometry = ref24(Method::Pinv, ModulatorKind::Pwm);
    let error = other_geometry.restore_state(&state).unwrap_err();
    assert!(error.to_string().contains("line2"), "{error}");

    // A tampered state (tick counter inconsistent with the clock) is rejected as well.
    let mut json: serde_json::Value = serde_json::to_value(&state).unwrap();
    json["ticks_processed"] = serde_json::json!(1);
    let tampered: TmfState = serde_json::from_value(json).unwrap();
    let mut target = line2(Method::Pinv, ModulatorKind::Pwm);
    assert!(matches!(
        target.restore_state(&tampered),
        Err(TmfError::BadState(_))
    ));
}

#[test]
fn reset_returns_to_the_state_after_new() {
    let fresh = ref24(Method::Pinv, ModulatorKind::Pwm);
    let mut used = ref24(Method::Pinv, ModulatorKind::Pwm);
    scripted_run(&mut used, 0, 9);
    used.reset();
    assert_eq!(used.time(), 0.0);
    assert_eq!(
        deterministic(used.outputs()),
        deterministic(fresh.outputs())
    );
    assert_eq!(used.save_state(), fresh.save_state());
    let mut fresh = fresh;
    assert_eq!(
        scripted_run(&mut used, 0, 9),
        scripted_run(&mut fresh, 0, 9)
    );
}

// ---------------------------------------------------------------------------------------------
// Long run and allocation.

#[test]
fn one_hour_slot_by_slot_keeps_exact_tick_count() {
    let mut tmf = line2(Method::Pinv, ModulatorKind::Pwm);
    let s = tmf.settings().clone();
    tmf.set_command(&fx(7.14));
    let h = 1.0 / s.f_pwm;
    let steps = (3600.0 * s.f_pwm).round() as u64;
    let mut t = 0.0;
    let mut ticks = 0;
    for _ in 0..steps {
        t += h; // as an importer does: the error grows to ~1e-5 slot over the hour
        ticks += tmf.advance_to(t).unwrap().ticks;
        assert_eq!(ticks, ticks_before(snapped_slots(t, s.f_pwm)), "t = {t}");
    }
    let intervals = (3600.0 * s.f_ctrl).round() as u64;
    let drift = t * s.f_pwm - steps as f64;
    assert!(drift.abs() < 1e-3, "importer drift {drift} slots");
    // Each step is one slot long (h f_pwm is 1 within an ulp), whatever the drift of the
    // summed clock: no early tick.
    let expected = intervals;
    assert_eq!(ticks, expected, "drift {drift} slots");
    // Half a slot later the tick at t = 1 h has been processed: floor(t f_ctrl) + 1.
    let t_end = t + 0.5 * h;
    ticks += tmf.advance_to(t_end).unwrap().ticks;
    assert_eq!(ticks, (t_end * s.f_ctrl).floor() as u64 + 1);
    assert_close(
        tmf.outputs().impulse[0],
        impulse_of_slots((intervals * 35) as f64, &s),
        "one hour of 35-slot pulses",
    );
    assert_eq!(tmf.outputs().valve_openings, intervals);
}

/// `t f_pwm` of a communication point that is meant to be a slot boundary: the summed clock
/// drifts (a relative ~1e-10 here), but every step of `t - t_last` is a whole slot within the
/// rounding of `t`, so the pipeline sees the whole slot.
fn snapped_slots(t: f64, f_pwm: f64) -> f64 {
    (t * f_pwm).round()
}

#[test]
fn advance_to_allocates_nothing_for_pinv_and_pwm() {
    let mut tmf = ref24(Method::Pinv, ModulatorKind::Pwm);
    tmf.set_available(5, false);
    tmf.set_command(&Wrench::new(1.0, 2.0, 3.0, 0.1, 0.2, 0.3));
    tmf.advance_to(0.01).unwrap();
    let f_pwm = tmf.settings().f_pwm;
    let mut step = 0u64;
    let mut position = 0.01 * f_pwm;
    let mut ticks = 0;
    let counted = allocations_during(|| {
        while step < 3000 {
            step += 1;
            let phase = step as f64;
            tmf.set_command(&Wrench::new(
                5.0 * (0.1 * phase).sin(),
                -3.0 * (0.07 * phase).cos(),
                2.0,
                0.5 * (0.03 * phase).sin(),
                -0.4,
                0.2,
            ));
            if step == 2000 {
                tmf.set_command(&Wrench::new(f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0));
            }
            // Irregular steps from a fraction of a slot to about half an interval.
            position += 0.3 + 40.0 * (phase * 0.9).sin().abs();
            ticks += tmf.advance_to(position / f_pwm).unwrap().ticks;
        }
    });
    assert!(ticks > 50, "the window must contain many ticks ({ticks})");
    let probe = allocations_during(|| {
        std::hint::black_box(Vec::<u8>::with_capacity(16));
    });
    assert_eq!(probe, 1, "the counting allocator must see allocations");
    assert_eq!(counted, 0, "advance_to allocated {counted} times");
}

#[test]
fn advance_to_allocates_nothing_for_thr_force_mapping_with_every_modulator() {
    // The DV layout of Basilisk's thrForceMapping unit test, off-pulsing with the second loop,
    // an offset centre of mass and a failed thruster.
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/thr_force_mapping/dv6.json"
    );
    let mut layout = tmf::Layout::load(path).unwrap();
    layout.center_of_mass = Some([0.03, 0.001, 0.02]);
    for modulator in ModulatorKind::ALL {
        let mut s = settings(Method::ThrForceMapping, modulator);
        s.alloc.thr_force_mapping.thr_force_sign = -1;
        s.alloc.thr_force_mapping.use_2nd_loop = true;
        s.alloc.thr_force_mapping.control_axes = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0; 3]];
        let mut tmf = Tmf::new(Geometry::from_layout(&layout).unwrap(), s).unwrap();
        tmf.set_available(4, false);
        tmf.set_command(&Wrench::new(0.0, 0.0, 0.0, 1.0, -0.5, 0.0));
        tmf.advance_to(0.01).unwrap();
        let counted = allocations_during(|| {
            for k in 1..=40 {
                tmf.set_command(&Wrench::new(
                    0.0,
                    0.0,
                    0.0,
                    (0.1 * k as f64).sin(),
                    -0.5,
                    0.0,
                ));
                tmf.advance_to(0.07 * k as f64).unwrap();
            }
        });
        assert_eq!(counted, 0, "{modulator}: {counted} allocations");
        assert_eq!(tmf.outputs().status, AllocStatus::Ok);
        assert_eq!(
            tmf.outputs().impulse[4],
            0.0,
            "{modulator}: the failed thruster fired"
        );
        assert!(
            tmf.outputs().fuel > 0.0,
            "{modulator}: off-pulsing thrusters are nominally on"
        );
    }
}

/// Eq. 2.48 admits `f_ctrl = 1/t_mib`, and validation takes a rounded `1/t_mib` (66.66666667 Hz
/// for 15 ms, 5e-11 above it) as that limit. There `t_mib` fills the interval, so eq. 2.50's
/// dead zone is `u_max` itself and a full-thrust assignment fires the whole interval, as at the
/// exact limit. Before, `u_dead` came out 5e-10 N above `u_max`: every assignment counted as
/// dead zone and nothing ever fired.
#[test]
fn f_ctrl_rounded_to_one_over_t_mib_still_fires_full_intervals() {
    for (f_ctrl, f_pwm) in [(1.0 / 0.015, 1000.0 / 1.5), (66.66666667, 666.6666667)] {
        let s = TmfSettings {
            t_mib: 0.015,
            f_ctrl,
            f_pwm,
            method: Method::Lp,
            modulator: ModulatorKind::Pwm,
            ..TmfSettings::default()
        };
        s.validate()
            .expect("f_ctrl within rounding of 1/t_mib is accepted (eq. 2.48)");
        assert!(s.u_dead() <= s.u_max, "u_dead {} above u_max", s.u_dead());
        let mut tmf = Tmf::new(Geometry::load("line2").unwrap(), s.clone()).unwrap();
        tmf.set_command(&fx(s.u_max));
        tmf.advance_to(1.0 / f_ctrl).unwrap();
        let out = tmf.outputs();
        assert_eq!(out.assigned, vec![s.u_max, 0.0], "f_ctrl = {f_ctrl}");
        assert_close(
            out.impulse[0],
            s.u_max * s.n_disc() as f64 / f_pwm,
            "T1 impulse",
        );
        assert_eq!(out.impulse[1], 0.0);
    }
}
