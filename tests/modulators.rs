//! Modulator tests (thesis section 2.4). Reference numbers come from the thesis formulas
//! (eqs. 2.50-2.54 for PWM, 2.55/2.64 for PWPF, section 2.4.4 for sigma-delta), evaluated here
//! independently of the code under test, plus properties every real valve must satisfy.

use proptest::prelude::*;
use tmf::modulate::{self, Modulator, ModulatorKind, SlotPlan};
use tmf::TmfSettings;

const REAL_VALVES: [ModulatorKind; 4] = [
    ModulatorKind::BangBang,
    ModulatorKind::Pwm,
    ModulatorKind::Pwpf,
    ModulatorKind::SigmaDelta,
];

/// Validated settings with `n_disc` slots per interval of `1/f_ctrl`.
fn timing(kind: ModulatorKind, t_mib: f64, f_ctrl: f64, n_disc: u64) -> TmfSettings {
    let settings = TmfSettings {
        t_mib,
        f_ctrl,
        f_pwm: f_ctrl * n_disc as f64,
        modulator: kind,
        ..Default::default()
    };
    settings.validate().expect("test settings are valid");
    settings
}

fn build(settings: &TmfSettings, n: usize) -> Box<dyn Modulator> {
    modulate::build(settings.modulator, settings, n).expect("modulator builds")
}

/// Plans the intervals one after the other; returns the concatenated levels per thruster.
fn run(
    modulator: &mut dyn Modulator,
    settings: &TmfSettings,
    intervals: &[Vec<f64>],
) -> Vec<Vec<f64>> {
    let n = intervals.first().map_or(0, Vec::len);
    let mut plan = SlotPlan::new(n, settings.n_disc() as usize);
    fill(&mut plan, 0.5); // stale content that `plan` must overwrite
    let mut levels = vec![Vec::new(); n];
    for u in intervals {
        modulator.plan(u, &mut plan);
        for (i, sequence) in levels.iter_mut().enumerate() {
            sequence.extend((0..plan.n_disc()).map(|slot| plan.level(slot, i)));
        }
    }
    levels
}

fn fill(plan: &mut SlotPlan, level: f64) {
    for slot in 0..plan.n_disc() {
        for i in 0..plan.n() {
            plan.set(slot, i, level);
        }
    }
}

/// The same constant assignment `u` for one thruster over `intervals` intervals.
fn constant(u: f64, intervals: usize) -> Vec<Vec<f64>> {
    vec![vec![u]; intervals]
}

/// A run of equal levels: first slot, length, and whether it ended before the sequence did.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Run {
    start: usize,
    len: usize,
    completed: bool,
}

/// Maximal runs of slots at `level`.
fn runs(sequence: &[f64], level: f64) -> Vec<Run> {
    let mut found = Vec::new();
    let mut start = None;
    for (slot, &l) in sequence.iter().enumerate() {
        match (l == level, start) {
            (true, None) => start = Some(slot),
            (false, Some(s)) => {
                found.push(Run {
                    start: s,
                    len: slot - s,
                    completed: true,
                });
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        found.push(Run {
            start: s,
            len: sequence.len() - s,
            completed: false,
        });
    }
    found
}

fn bits(levels: &[Vec<f64>]) -> Vec<Vec<u64>> {
    levels
        .iter()
        .map(|s| s.iter().map(|l| l.to_bits()).collect())
        .collect()
}

// ---------------------------------------------------------------- properties of real valves

/// How one assignment of the random sequence is drawn (relative to the settings).
#[derive(Debug, Clone, Copy)]
enum Draw {
    Zero,
    BelowDeadZone(f64),
    JustBelowDeadZone,
    DeadZone,
    JustAboveDeadZone,
    Full,
    Anywhere(f64),
}

impl Draw {
    fn newtons(self, settings: &TmfSettings) -> f64 {
        let u_dead = settings.f_ctrl * settings.t_mib * settings.u_max;
        match self {
            Draw::Zero => 0.0,
            Draw::BelowDeadZone(x) => x * u_dead,
            Draw::JustBelowDeadZone => u_dead * (1.0 - 1e-6),
            Draw::DeadZone => u_dead,
            Draw::JustAboveDeadZone => u_dead * (1.0 + 1e-6),
            Draw::Full => settings.u_max,
            Draw::Anywhere(x) => x * settings.u_max,
        }
    }
}

fn draw() -> impl Strategy<Value = Draw> {
    prop_oneof![
        Just(Draw::Zero),
        (0.0..1.0f64).prop_map(Draw::BelowDeadZone),
        Just(Draw::JustBelowDeadZone),
        Just(Draw::DeadZone),
        Just(Draw::JustAboveDeadZone),
        Just(Draw::Full),
        (0.0..=1.0f64).prop_map(Draw::Anywhere),
    ]
}

/// Random timing: `t_mib f_pwm` either an integer or any value in `[0.5, n_disc]`.
fn random_settings() -> impl Strategy<Value = TmfSettings> {
    (
        1u64..=40,
        0.5..20.0f64,
        0.0..1.0f64,
        any::<bool>(),
        0.02..0.6f64,
        0.0..0.9f64,
        0.5..20.0f64,
    )
        .prop_map(|(n_disc, f_ctrl, mib, integer_mib, r_min, u_cut, u_max)| {
            let f_pwm = f_ctrl * n_disc as f64;
            let mib_slots = if integer_mib {
                1.0 + (mib * n_disc as f64).floor().min(n_disc as f64 - 1.0)
            } else {
                0.5 + mib * (n_disc as f64 - 0.5)
            };
            let mut settings = TmfSettings {
                u_max,
                t_mib: mib_slots / f_pwm,
                f_ctrl,
                f_pwm,
                ..Default::default()
            };
            settings.modulation.r_min = r_min;
            settings.modulation.u_cut = u_cut * u_max;
            settings
        })
        .prop_filter("valid settings", |s| s.validate().is_ok())
}

fn random_case() -> impl Strategy<Value = (TmfSettings, Vec<Vec<Draw>>, prop::sample::Index)> {
    (random_settings(), 1usize..=3).prop_flat_map(|(settings, n)| {
        (
            Just(settings),
            prop::collection::vec(prop::collection::vec(draw(), n), 1..25),
            any::<prop::sample::Index>(),
        )
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn real_valves_respect_t_mib_and_restore_state_exactly(
        (settings, draws, split) in random_case()
    ) {
        for kind in REAL_VALVES {
            let settings = TmfSettings { modulator: kind, ..settings.clone() };
            let intervals: Vec<Vec<f64>> = draws
                .iter()
                .map(|row| row.iter().map(|d| d.newtons(&settings)).collect())
                .collect();
            let n_mib = (settings.t_mib * settings.f_pwm - 1e-9).ceil().max(1.0) as usize;

            let mut modulator = build(&settings, intervals[0].len());
            let levels = run(modulator.as_mut(), &settings, &intervals);
            for (i, sequence) in levels.iter().enumerate() {
                prop_assert!(sequence.iter().all(|&l| l == 0.0 || l == 1.0), "{kind}: level not 0/1");
                for pulse in runs(sequence, 1.0).into_iter().filter(|p| p.completed) {
                    prop_assert!(
                        pulse.len >= n_mib,
                        "{kind}: thruster {i} pulse of {} slots at slot {} < n_mib = {n_mib}",
                        pulse.len, pulse.start
                    );
                }
            }

            modulator.reset();
            prop_assert_eq!(bits(&run(modulator.as_mut(), &settings, &intervals)), bits(&levels));

            let m = split.index(intervals.len() + 1);
            let mut original = build(&settings, intervals[0].len());
            run(original.as_mut(), &settings, &intervals[..m]);
            let mut state = Vec::new();
            original.save_state(&mut state);
            let mut restored = build(&settings, intervals[0].len());
            prop_assert!(restored.load_state(&state), "{kind}: own state rejected");
            let continued = run(original.as_mut(), &settings, &intervals[m..]);
            let replayed = run(restored.as_mut(), &settings, &intervals[m..]);
            prop_assert_eq!(bits(&continued), bits(&replayed), "{}: restore at interval {}", kind, m);
        }
    }
}

#[test]
fn states_of_the_wrong_size_or_with_invalid_numbers_are_rejected() {
    for kind in ModulatorKind::ALL {
        let settings = TmfSettings {
            modulator: kind,
            ..Default::default()
        };
        let mut modulator = build(&settings, 2);
        let mut state = Vec::new();
        modulator.save_state(&mut state);
        state.push(0.0);
        assert!(
            !modulator.load_state(&state),
            "{kind}: accepted a longer state"
        );
        if state.len() > 1 {
            state.pop();
            state.iter_mut().for_each(|x| *x = 0.5);
            assert!(
                !modulator.load_state(&state),
                "{kind}: accepted 0.5 as an on/off flag"
            );
        }
    }
}

#[test]
fn mismatched_lengths_do_not_panic_and_leave_unplanned_thrusters_off() {
    for kind in ModulatorKind::ALL {
        let settings = TmfSettings {
            modulator: kind,
            ..Default::default()
        };
        let mut modulator = build(&settings, 2);
        let mut plan = SlotPlan::new(3, settings.n_disc() as usize);
        fill(&mut plan, 1.0);
        modulator.plan(&[10.0], &mut plan);
        for slot in 0..plan.n_disc() {
            assert_eq!(&plan.slot(slot)[1..], &[0.0, 0.0], "{kind}, slot {slot}");
        }
    }
}

// ---------------------------------------------------------------- ideal

#[test]
fn ideal_delivers_the_assignment_as_mean_thrust() {
    let settings = TmfSettings {
        modulator: ModulatorKind::Ideal,
        ..Default::default()
    };
    let u = vec![0.0, 0.123, 5.0, 10.0];
    let levels = run(
        build(&settings, 4).as_mut(),
        &settings,
        std::slice::from_ref(&u),
    );
    for (sequence, u_i) in levels.iter().zip(&u) {
        assert!(sequence.iter().all(|&l| l == u_i / settings.u_max));
    }
}

// ---------------------------------------------------------------- PWM (eqs. 2.50-2.54)

/// Thesis defaults (section 2.5.3): u_max = 10 N, t_mib = 15 ms, f_ctrl = 10/3 Hz,
/// n_disc = 100, so u_dead = 0.5 N (eq. 2.50) and u_disc = 0.1 N (eq. 2.53).
#[test]
fn pwm_fires_eq_2_54_slots_centred_with_mean_n_on_u_disc() {
    let settings = TmfSettings::default();
    let (n_disc, u_max) = (100usize, 10.0);
    let u_disc = settings.f_ctrl / settings.f_pwm * u_max;
    let assignments: Vec<f64> = (0..40)
        .map(|k| 0.5 + 0.2371 * k as f64)
        .chain([u_max])
        .collect();
    for u in assignments {
        let n_on = (n_disc as f64 * u / u_max).floor() as usize;
        let first = (n_disc - n_on) / 2;
        let levels = run(build(&settings, 1).as_mut(), &settings, &[vec![u]]);
        let pulses = runs(&levels[0], 1.0);
        assert_eq!(pulses.len(), 1, "u = {u}: one pulse");
        assert_eq!((pulses[0].start, pulses[0].len), (first, n_on), "u = {u}");
        let mean_thrust = levels[0].iter().sum::<f64>() / n_disc as f64 * u_max;
        assert!(
            (mean_thrust - n_on as f64 * u_disc).abs() < 1e-12,
            "u = {u}"
        );
    }
}

#[test]
fn pwm_multiples_of_u_disc_fire_exactly_that_many_slots() {
    // Eq. 2.54 in exact arithmetic: u = j u_disc = j * 0.1 N gives n_on = j, although e.g.
    // 100 * 2.3 / 10 evaluates to 22.999... in floating point.
    let settings = TmfSettings::default();
    for j in 5..=100 {
        let u = j as f64 / 10.0;
        let levels = run(build(&settings, 1).as_mut(), &settings, &[vec![u]]);
        assert_eq!(levels[0].iter().sum::<f64>(), j as f64, "u = {u} N");
    }
}

#[test]
fn pwm_dead_zone_edge_gives_exactly_t_mib() {
    // u = u_dead must fire n_disc f_ctrl t_mib = t_mib f_pwm = 5 slots; just below is zero.
    let settings = TmfSettings::default();
    let u_dead = settings.f_ctrl * settings.t_mib * settings.u_max;
    for (u, expected) in [
        (u_dead, 5.0),
        (0.5, 5.0),
        (0.4999, 0.0),
        (0.25, 0.0),
        (0.0, 0.0),
    ] {
        let levels = run(build(&settings, 1).as_mut(), &settings, &[vec![u]]);
        assert_eq!(levels[0].iter().sum::<f64>(), expected, "u = {u}");
    }
}

#[test]
fn pwm_lengthens_pulses_to_t_mib_when_t_mib_f_pwm_is_fractional() {
    // n_disc = 10, t_mib f_pwm = 2.5: u_dead gives floor(2.5) = 2 slots, too short; the pulse
    // must last ceil(2.5) = 3 slots. Above 3 slots eq. 2.54 applies unchanged.
    let settings = timing(ModulatorKind::Pwm, 0.025, 10.0, 10);
    let u_dead = 0.25 * settings.u_max;
    for (u, n_on) in [
        (u_dead, 3),
        (0.29 * settings.u_max, 3),
        (0.31 * settings.u_max, 3),
        (0.47 * settings.u_max, 4),
    ] {
        let levels = run(build(&settings, 1).as_mut(), &settings, &[vec![u]]);
        let pulses = runs(&levels[0], 1.0);
        assert_eq!(
            (pulses[0].start, pulses[0].len),
            ((10 - n_on) / 2, n_on),
            "u = {u}"
        );
    }
    let below = run(
        build(&settings, 1).as_mut(),
        &settings,
        &[vec![0.99 * u_dead]],
    );
    assert!(below[0].iter().all(|&l| l == 0.0));
}

// ---------------------------------------------------------------- PWPF (section 2.4.3)

/// Fine slot clock: t_mib = 15 ms, f_pwm = 10 kHz (n_mib = 150), f_ctrl = 10 Hz.
fn pwpf_settings(r_min: f64) -> TmfSettings {
    let mut settings = timing(ModulatorKind::Pwpf, 0.015, 10.0, 1000);
    settings.modulation.r_min = r_min;
    settings
}

/// Eq. 2.64: static on- and off-times [s] for d = h, in terms of r_min and r_c (U_m = 1).
fn eq_2_64(t_mib: f64, r_min: f64, r_c: f64) -> (f64, f64) {
    let scale = t_mib / (1.0 - r_min).ln();
    let t_on = scale * (1.0 + r_min / (r_c - 1.0 - r_min)).ln();
    let t_off = scale * (1.0 - r_min / r_c).ln();
    (t_on, t_off)
}

/// Slot-clock error of a run between two threshold crossings, in slots: the valve switches at
/// the first slot boundary after the continuous crossing (up to 1 slot late at either end), and
/// the overshoot during the late switch must be recovered at this run's own rate. Both rates are
/// |df/dt| of eq. 2.55 at the threshold, so the run lasts `[0, 1 + rate_before / rate_here)`
/// slots longer than eq. 2.64.
fn slot_clock_excess(rate_before: f64, rate_here: f64) -> f64 {
    1.0 + rate_before / rate_here
}

#[test]
fn pwpf_steady_state_on_and_off_times_follow_eq_2_64() {
    for r_min in [0.1, 0.3] {
        let settings = pwpf_settings(r_min);
        let d = r_min;
        for r_c in [r_min + 0.05, 0.4, 0.5, 0.7, 0.9] {
            let (t_on, t_off) = eq_2_64(settings.t_mib, r_min, r_c);
            // On: f falls from d toward r_c - 1 after rising toward r_c; off: f rises from 0
            // toward r_c after falling toward r_c - 1.
            let on_excess = slot_clock_excess(r_c - d, d - (r_c - 1.0));
            let off_excess = slot_clock_excess(1.0 - r_c, r_c);
            let levels = run(
                build(&settings, 1).as_mut(),
                &settings,
                &constant(r_c * settings.u_max, 40),
            );
            let on: Vec<Run> = runs(&levels[0], 1.0)
                .into_iter()
                .filter(|r| r.completed)
                .skip(2)
                .collect();
            let off: Vec<Run> = runs(&levels[0], 0.0)
                .into_iter()
                .filter(|r| r.completed)
                .skip(3)
                .collect();
            assert!(
                on.len() >= 3 && off.len() >= 3,
                "r_min {r_min}, r_c {r_c}: too few pulses"
            );
            for (runs, expected, excess) in [(&on, t_on, on_excess), (&off, t_off, off_excess)] {
                let expected_slots = expected * settings.f_pwm;
                for run in runs {
                    let deviation = run.len as f64 - expected_slots;
                    assert!(
                        (-0.25..excess + 0.25).contains(&deviation),
                        "r_min {r_min}, r_c {r_c}: run of {} slots vs eq. 2.64 {expected_slots:.1} \
                         (allowed excess {excess:.2})",
                        run.len
                    );
                }
            }
        }
    }
}

#[test]
fn pwpf_shortest_pulse_just_above_r_min_is_t_mib() {
    let settings = pwpf_settings(0.1);
    let n_mib = 150;
    let levels = run(
        build(&settings, 1).as_mut(),
        &settings,
        &constant(0.101 * settings.u_max, 60),
    );
    let pulses: Vec<Run> = runs(&levels[0], 1.0)
        .into_iter()
        .filter(|r| r.completed)
        .collect();
    assert!(pulses.len() >= 3);
    for pulse in pulses {
        assert!(
            (n_mib..=n_mib + 2).contains(&pulse.len),
            "pulse of {} slots",
            pulse.len
        );
    }
}

#[test]
fn pwpf_inputs_below_r_min_never_fire_once_settled() {
    let settings = pwpf_settings(0.1);
    for r_c in [0.0, 0.05, 0.099] {
        let levels = run(
            build(&settings, 1).as_mut(),
            &settings,
            &constant(r_c * settings.u_max, 50),
        );
        assert!(
            levels[0].iter().all(|&l| l == 0.0),
            "r_c = {r_c} fired from rest"
        );

        // After firing at r = 0.5 the trigger settles (< 1 s = 7 tau_m) and then stays off.
        let mut intervals = constant(0.5 * settings.u_max, 10);
        intervals.extend(constant(r_c * settings.u_max, 50));
        let levels = run(build(&settings, 1).as_mut(), &settings, &intervals);
        let settled = 20 * 1000;
        assert!(levels[0][..10_000].contains(&1.0));
        assert!(
            levels[0][settled..].iter().all(|&l| l == 0.0),
            "r_c = {r_c} fired after settling"
        );
    }
}

#[test]
fn pwpf_interlock_holds_a_pulse_for_t_mib_when_the_input_drops() {
    // f_ctrl = 1/t_mib: n_disc = n_mib = 150. r = 0.3 until the first pulse starts, then r = 0.
    let r_min = 0.1;
    let mut settings = timing(ModulatorKind::Pwpf, 0.015, 1.0 / 0.015, 150);
    settings.modulation.r_min = r_min;
    let (n_disc, n_mib, r_c) = (150usize, 150usize, 0.3);
    let mut modulator = build(&settings, 1);
    let mut plan = SlotPlan::new(1, n_disc);
    let mut sequence = Vec::new();
    while !sequence.contains(&1.0) {
        modulator.plan(&[r_c * settings.u_max], &mut plan);
        sequence.extend((0..n_disc).map(|s| plan.level(s, 0)));
    }
    let start = sequence.iter().position(|&l| l == 1.0).unwrap();
    for _ in 0..3 {
        modulator.plan(&[0.0], &mut plan);
        sequence.extend((0..n_disc).map(|s| plan.level(s, 0)));
    }

    // Without the interlock, eq. 2.55 (K_m = 1, d = h = r_min, tau_m of eq. 2.62) switches off
    // when f reaches 0: first decaying toward r_c - 1, then toward -1.
    let tau = -settings.t_mib / (1.0 - r_min).ln();
    let t_under_r_c = (sequence.len() - 3 * n_disc - start) as f64 / settings.f_pwm;
    let f_at_drop = (r_c - 1.0) + (r_min - (r_c - 1.0)) * (-t_under_r_c / tau).exp();
    assert!(
        f_at_drop > 0.0,
        "test setup: the pulse must still be on when r drops"
    );
    let natural_slots = (t_under_r_c + tau * (1.0 + f_at_drop).ln()) * settings.f_pwm;
    assert!(
        natural_slots < n_mib as f64 - 3.0,
        "test setup: natural pulse {natural_slots:.1}"
    );

    let pulses = runs(&sequence, 1.0);
    assert_eq!(pulses.len(), 1);
    assert_eq!(pulses[0].len, n_mib);
}

#[test]
fn pwpf_rejects_r_min_too_large_for_the_slot_clock() {
    // t_mib f_pwm = 1, r_min = 0.9: tau_m = t_mib / ln 10 < t_act / 2.
    let mut settings = timing(ModulatorKind::Pwpf, 0.1, 10.0, 1);
    settings.modulation.r_min = 0.9;
    let error = modulate::build(ModulatorKind::Pwpf, &settings, 1)
        .err()
        .expect("rejected");
    assert!(error.to_string().contains("r_min"), "{error}");
}

// ---------------------------------------------------------------- sigma-delta (section 2.4.4)

#[test]
fn sigma_delta_long_run_mean_equals_the_input_within_one_block() {
    // Defaults (n_mib = 5) and a fractional t_mib f_pwm = 10.5 (n_mib = 11, blocks straddle
    // control intervals of 70 slots).
    let cases = [
        (TmfSettings::default(), 5usize),
        (timing(ModulatorKind::SigmaDelta, 0.015, 10.0, 70), 11),
    ];
    for (settings, n_mib) in cases {
        let settings = TmfSettings {
            modulator: ModulatorKind::SigmaDelta,
            ..settings
        };
        for r_c in [0.0, 0.01, 0.123, 0.5, 0.618, 0.9, 1.0] {
            let levels = run(
                build(&settings, 1).as_mut(),
                &settings,
                &constant(r_c * settings.u_max, 40),
            );
            let blocks = levels[0].len() / n_mib;
            let mean = levels[0][..blocks * n_mib].iter().sum::<f64>() / (blocks * n_mib) as f64;
            assert!(
                (mean - r_c).abs() < 1.0 / blocks as f64,
                "r_c {r_c}: mean {mean} over {blocks} blocks"
            );
        }
    }
}

#[test]
fn sigma_delta_half_thrust_gives_a_regular_2_t_mib_period() {
    let settings = TmfSettings {
        modulator: ModulatorKind::SigmaDelta,
        ..Default::default()
    };
    let n_mib = 5;
    let levels = run(
        build(&settings, 1).as_mut(),
        &settings,
        &constant(0.5 * settings.u_max, 10),
    );
    let mut all: Vec<Run> = runs(&levels[0], 1.0);
    all.extend(runs(&levels[0], 0.0));
    all.sort_by_key(|r| r.start);
    let inner = &all[1..all.len() - 1];
    assert!(inner.len() > 100);
    assert!(
        inner.iter().all(|r| r.len == n_mib),
        "every on and off run lasts t_mib"
    );
}

#[test]
fn sigma_delta_pulses_are_whole_blocks_on_the_continuous_block_clock() {
    // Blocks of n_mib = 11 slots straddle the 70-slot control intervals; inputs change every
    // interval, and every pulse must start on the block grid (multiple of 11 from slot 0).
    let settings = timing(ModulatorKind::SigmaDelta, 0.015, 10.0, 70);
    let intervals: Vec<Vec<f64>> = (0..30).map(|k| vec![((k * 37) % 11) as f64]).collect();
    let levels = run(build(&settings, 1).as_mut(), &settings, &intervals);
    let pulses: Vec<Run> = runs(&levels[0], 1.0)
        .into_iter()
        .filter(|p| p.completed)
        .collect();
    assert!(pulses.len() > 5);
    for pulse in pulses {
        assert_eq!(pulse.start % 11, 0, "pulse at slot {}", pulse.start);
        assert_eq!(pulse.len % 11, 0, "pulse of {} slots", pulse.len);
    }
}
