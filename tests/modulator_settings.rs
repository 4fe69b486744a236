//! Modulators on settings beyond the defaults: f_pwm / f_ctrl ratios 1, 2, 7 and 1000, `t_mib`
//! of one slot, of the whole control period and not a multiple of the slot, assignments at the
//! dead-zone and full-thrust edges. References are the thesis' equations evaluated here:
//! eq. 2.49 (bang-bang), eqs. 2.50-2.54 with centring (PWM), section 2.4.4 (sigma-delta:
//! decisions held for `t_mib`, mean equal to the input), section 2.4.3 (PWPF: interlock, no
//! firing at zero input).

use tmf::modulate::{self, ModulatorKind, SlotPlan};
use tmf::TmfSettings;

const U_MAX: f64 = 10.0;
const F_CTRL: f64 = 10.0 / 3.0;

/// `t_mib` as a number of slots of `1 / f_pwm` (may be fractional).
fn settings(kind: ModulatorKind, n_disc: u64, t_mib_slots: f64) -> TmfSettings {
    let f_pwm = F_CTRL * n_disc as f64;
    let s = TmfSettings {
        t_mib: t_mib_slots / f_pwm,
        f_ctrl: F_CTRL,
        f_pwm,
        u_max: U_MAX,
        modulator: kind,
        ..Default::default()
    };
    s.validate().expect("test settings are valid");
    s
}

/// Timings of the brief: (n_disc, t_mib in slots).
fn timings() -> Vec<(u64, f64)> {
    let mut out = Vec::new();
    for n_disc in [1u64, 2, 7, 1000] {
        let whole = n_disc as f64;
        for t_mib_slots in [1.0, whole, 0.4, 0.5 * whole + 0.3, 2.5] {
            if t_mib_slots <= whole {
                out.push((n_disc, t_mib_slots));
            }
        }
    }
    out
}

/// One interval's levels of thruster 0 for the assignment `u`.
fn one_interval(settings: &TmfSettings, u: f64) -> Vec<f64> {
    let n_disc = settings.n_disc() as usize;
    let mut modulator = modulate::build(settings.modulator, settings, 1).unwrap();
    let mut plan = SlotPlan::new(1, n_disc);
    modulator.plan(&[u], &mut plan);
    (0..n_disc).map(|slot| plan.level(slot, 0)).collect()
}

/// Eq. 2.50 (cut below `u_dead = f_ctrl t_mib u_max`), eq. 2.54 (`floor(n_disc u / u_max)`),
/// lengthened to `ceil(t_mib f_pwm)` when `0 < n_on` is shorter than `t_mib`.
fn eq_2_54_slots(u: f64, n_disc: u64, t_mib_slots: f64) -> usize {
    let u_dead = t_mib_slots / n_disc as f64 * U_MAX;
    if u < u_dead * (1.0 - 1e-13) {
        return 0;
    }
    let n_on = (n_disc as f64 * u / U_MAX * (1.0 + 1e-13)).floor() as usize;
    let n_mib = (t_mib_slots - 1e-9).ceil() as usize;
    if n_on == 0 {
        0
    } else {
        n_on.max(n_mib).min(n_disc as usize)
    }
}

/// Assignments of the brief: 0, around `u_dead`, exactly `u_dead`, around `u_max`.
fn edge_assignments(u_dead: f64) -> Vec<f64> {
    vec![
        0.0,
        u_dead * (1.0 - 1e-9),
        u_dead * (1.0 - 1e-6),
        u_dead,
        u_dead * (1.0 + 1e-9),
        u_dead * 1.01,
        0.5 * U_MAX,
        U_MAX * (1.0 - 1e-10),
        U_MAX * (1.0 - 1e-6),
        U_MAX - 1e-9,
        U_MAX,
    ]
}

fn on_slots(levels: &[f64]) -> Vec<usize> {
    (0..levels.len()).filter(|&s| levels[s] == 1.0).collect()
}

#[test]
fn pwm_fires_eq_2_54_slots_centred_at_every_ratio_and_t_mib() {
    for (n_disc, t_mib_slots) in timings() {
        let s = settings(ModulatorKind::Pwm, n_disc, t_mib_slots);
        for u in edge_assignments(s.u_dead()) {
            let levels = one_interval(&s, u);
            assert!(levels.iter().all(|&l| l == 0.0 || l == 1.0));
            let on = on_slots(&levels);
            let expected = eq_2_54_slots(u, n_disc, t_mib_slots);
            let case = format!("n_disc {n_disc}, t_mib {t_mib_slots} slots, u = {u:e}");
            assert_eq!(on.len(), expected, "{case}: slot count");
            if expected > 0 {
                let first = (n_disc as usize - expected) / 2;
                assert_eq!(on, (first..first + expected).collect::<Vec<_>>(), "{case}");
                assert!(
                    expected as f64 >= t_mib_slots - 1e-9,
                    "{case}: shorter than t_mib"
                );
            }
        }
    }
}

#[test]
fn pwm_with_one_slot_per_interval_is_bang_bang_with_u_cut_u_max() {
    // Section 2.4.2, "Relating PWM and Bang-Bang": f_pwm = f_ctrl gives no or full firing and
    // only u = u_max fires (floor of eq. 2.54), whatever t_mib <= t_ctrl is.
    for t_mib_slots in [0.3, 0.5, 1.0] {
        let s = settings(ModulatorKind::Pwm, 1, t_mib_slots);
        let below_u_max = [s.u_dead(), 0.5 * (s.u_dead() + U_MAX), U_MAX * (1.0 - 1e-9)];
        for u in below_u_max.into_iter().filter(|&u| u < U_MAX) {
            assert_eq!(one_interval(&s, u), vec![0.0], "t_mib {t_mib_slots}, u {u}");
        }
        assert_eq!(one_interval(&s, U_MAX), vec![1.0]);
    }
}

#[test]
fn pwm_below_one_slot_fires_nothing_when_t_mib_is_shorter_than_a_slot() {
    // t_mib = 0.4 slot: u_dead = 0.4 u_disc, and floor(n_disc u / u_max) = 0 up to u_disc.
    for n_disc in [2u64, 7, 1000] {
        let s = settings(ModulatorKind::Pwm, n_disc, 0.4);
        let u_disc = U_MAX / n_disc as f64;
        for u in [s.u_dead(), 0.7 * u_disc, u_disc * (1.0 - 1e-9)] {
            assert!(
                on_slots(&one_interval(&s, u)).is_empty(),
                "n_disc {n_disc}, u {u}"
            );
        }
        assert_eq!(on_slots(&one_interval(&s, u_disc)).len(), 1);
    }
}

#[test]
fn bang_bang_fires_whole_intervals_strictly_above_u_cut() {
    for (n_disc, t_mib_slots) in timings() {
        for u_cut in [0.0, 2.5, U_MAX * (1.0 - 1e-9)] {
            let mut s = settings(ModulatorKind::BangBang, n_disc, t_mib_slots);
            s.modulation.u_cut = u_cut;
            for u in [0.0, u_cut, u_cut + 1e-9, U_MAX] {
                let expected = if u > u_cut { 1.0 } else { 0.0 };
                let levels = one_interval(&s, u);
                assert!(
                    levels.iter().all(|&l| l == expected),
                    "n_disc {n_disc}, u_cut {u_cut}, u {u}"
                );
            }
        }
    }
}

// ------------------------------------------------- availability changes mid-run (pipeline)

use tmf::{Geometry, Method, Tmf, Wrench};

/// Slot-by-slot valve states of thruster T1 of `line2` (pseudoinverse: u1 = Fx / 2) under
/// commands that charge the stateful modulators, with T1 unavailable in every second block of
/// three intervals. Returns (valve state per slot, availability per slot).
fn run_with_outages(s: &TmfSettings, intervals: u64) -> (Vec<bool>, Vec<bool>) {
    let mut tmf = Tmf::new(
        Geometry::load("line2").unwrap(),
        TmfSettings {
            method: Method::Pinv,
            ..s.clone()
        },
    )
    .unwrap();
    let n_disc = s.n_disc();
    let (mut on, mut available) = (Vec::new(), Vec::new());
    for k in 0..intervals {
        let up = (k / 3) % 2 == 0;
        tmf.set_available(0, up);
        let force = [20.0, 3.1, 12.7, 0.9, 7.3][k as usize % 5];
        tmf.set_command(&Wrench::new(force, 0.0, 0.0, 0.0, 0.0, 0.0));
        for slot in 0..n_disc {
            tmf.advance_to((k * n_disc + slot + 1) as f64 / s.f_pwm)
                .unwrap();
            on.push(tmf.outputs().on[0]);
            available.push(up);
        }
    }
    (on, available)
}

#[test]
fn an_unavailable_thruster_never_fires_with_any_modulator() {
    for kind in [
        ModulatorKind::BangBang,
        ModulatorKind::Pwm,
        ModulatorKind::Pwpf,
        ModulatorKind::SigmaDelta,
    ] {
        for (n_disc, t_mib_slots) in [(100, 5.0), (7, 2.5), (1000, 0.4), (2, 2.0)] {
            let mut s = settings(kind, n_disc, t_mib_slots);
            s.modulation.r_min = 0.3;
            let (on, available) = run_with_outages(&s, 36);
            let case = format!("{kind:?}, n_disc {n_disc}, t_mib {t_mib_slots} slots");
            let fired = on.iter().zip(&available).filter(|(&on, &up)| on && !up);
            assert_eq!(fired.count(), 0, "{case}: fired while unavailable");
            assert!(on.iter().any(|&on| on), "{case}: never fired at all");
            // Pulses that start while available last t_mib unless an outage cuts them.
            let mut start = None;
            for (slot, (&on, &up)) in on.iter().zip(&available).enumerate() {
                match (on, start) {
                    (true, None) => start = Some(slot),
                    (false, Some(first)) => {
                        let cut = !up;
                        assert!(
                            cut || (slot - first) as f64 >= t_mib_slots - 1e-9,
                            "{case}: pulse of {} slots at slot {first}",
                            slot - first
                        );
                        start = None;
                    }
                    _ => {}
                }
            }
        }
    }
}

/// Slot-by-slot valve states of T1 of `line2` (pseudoinverse, u1 = Fx / 2) and whether the
/// slot's interval had a NaN command: the charging commands of `run_with_outages` with every
/// third interval's command NaN (the FMU's "invalid input" interval, status 3).
fn run_with_nan_intervals(s: &TmfSettings, intervals: u64) -> (Vec<bool>, Vec<bool>) {
    let mut tmf = Tmf::new(
        Geometry::load("line2").unwrap(),
        TmfSettings {
            method: Method::Pinv,
            ..s.clone()
        },
    )
    .unwrap();
    let n_disc = s.n_disc();
    let (mut on, mut blank) = (Vec::new(), Vec::new());
    for k in 0..intervals {
        let nan = k % 3 == 2;
        let force = if nan {
            f64::NAN
        } else {
            [20.0, 3.1, 12.7, 0.9, 7.3, 16.0, 11.0][k as usize % 7]
        };
        tmf.set_command(&Wrench::new(force, 0.0, 0.0, 0.0, 0.0, 0.0));
        for slot in 0..n_disc {
            tmf.advance_to((k * n_disc + slot + 1) as f64 / s.f_pwm)
                .unwrap();
            on.push(tmf.outputs().on[0]);
            blank.push(nan);
        }
    }
    (on, blank)
}

#[test]
fn after_a_nan_interval_no_pulse_is_shorter_than_t_mib() {
    // A NaN command blanks its interval (all valves off). A PWPF or sigma-delta channel that
    // "fired" inside the blanked interval (its filter or integrator was charged, or its t_mib
    // block or interlock started there) must not carry the rest of that phantom pulse into the
    // next interval: that gave pulses of 1-2 slots at t_mib = 9 slots, and the modulator
    // counted impulse the valves never delivered.
    for kind in [ModulatorKind::Pwpf, ModulatorKind::SigmaDelta] {
        for (n_disc, t_mib_slots) in [(10, 8.5), (7, 4.5), (2, 2.0), (5, 3.5), (100, 5.0)] {
            let mut s = settings(kind, n_disc, t_mib_slots);
            s.modulation.r_min = 0.05;
            let (on, blank) = run_with_nan_intervals(&s, 63);
            let case = format!("{kind:?}, n_disc {n_disc}, t_mib {t_mib_slots} slots");
            assert!(on.iter().any(|&on| on), "{case}: never fired at all");
            let fired_blank = on.iter().zip(&blank).filter(|(&on, &nan)| on && nan);
            assert_eq!(fired_blank.count(), 0, "{case}: fired in a NaN interval");
            let mut start = None;
            for (slot, (&on, &nan)) in on.iter().zip(&blank).enumerate() {
                match (on, start) {
                    (true, None) => start = Some(slot),
                    (false, Some(first)) => {
                        // Only the NaN tick itself may cut a pulse (documented).
                        assert!(
                            nan || (slot - first) as f64 >= t_mib_slots - 1e-9,
                            "{case}: pulse of {} slots at slot {first}",
                            slot - first
                        );
                        start = None;
                    }
                    _ => {}
                }
            }
        }
    }
}

// ------------------------------------------------------------ long runs (library modulators)

/// Levels of thruster 0 over the intervals of `inputs` (one assignment per interval).
fn levels_over(s: &TmfSettings, inputs: &[f64]) -> Vec<f64> {
    let n_disc = s.n_disc() as usize;
    let mut modulator = modulate::build(s.modulator, s, 1).unwrap();
    let mut plan = SlotPlan::new(1, n_disc);
    let mut out = Vec::with_capacity(inputs.len() * n_disc);
    for &u in inputs {
        modulator.plan(&[u], &mut plan);
        out.extend((0..n_disc).map(|slot| plan.level(slot, 0)));
    }
    out
}

/// (first slot, length) of every on-run that ends before the sequence does.
fn closed_pulses(levels: &[f64]) -> Vec<(usize, usize)> {
    let mut pulses = Vec::new();
    let mut start = None;
    for (slot, &level) in levels.iter().enumerate() {
        match (level == 1.0, start) {
            (true, None) => start = Some(slot),
            (false, Some(first)) => {
                pulses.push((first, slot - first));
                start = None;
            }
            _ => {}
        }
    }
    pulses
}

/// A deterministic staircase of assignments in [0, u_max] with zeros, u_max and tiny values.
fn staircase(count: usize) -> Vec<f64> {
    let mut x = 0.271_f64;
    (0..count)
        .map(|k| match k % 7 {
            0 => 0.0,
            3 => U_MAX,
            5 => 1e-6,
            _ => {
                x = (x * 3.7 + 0.123).fract();
                x * U_MAX
            }
        })
        .collect()
}

#[test]
fn sigma_delta_holds_t_mib_blocks_and_bounds_the_impulse_error() {
    for (n_disc, t_mib_slots) in timings() {
        let s = settings(ModulatorKind::SigmaDelta, n_disc, t_mib_slots);
        let block = (t_mib_slots - 1e-9).ceil() as usize;
        let intervals = (20_000 / n_disc as usize).max(40);
        let constant: Vec<Vec<f64>> = [0.0, 1e-6, 0.37 * U_MAX, 0.5 * U_MAX, U_MAX]
            .iter()
            .map(|&u| vec![u; intervals])
            .collect();
        for inputs in constant.iter().chain([&staircase(intervals)]) {
            let levels = levels_over(&s, inputs);
            let case = format!(
                "n_disc {n_disc}, t_mib {t_mib_slots} slots, u0 {}",
                inputs[1]
            );
            for (first, length) in closed_pulses(&levels) {
                assert_eq!(first % block, 0, "{case}: pulse off the 1/t_mib clock");
                assert_eq!(length % block, 0, "{case}: pulse of {length} slots");
            }
            // Section 2.4.4: the output equals the input on average. The integrator of
            // r - U stays within [-block/2, 3 block/2), so the impulse error is below 1.5 blocks.
            let (mut commanded, mut delivered) = (0.0, 0.0);
            for (slot, &level) in levels.iter().enumerate() {
                commanded += inputs[slot / n_disc as usize] / U_MAX;
                delivered += level;
                let error = (commanded - delivered).abs();
                assert!(
                    error <= 1.5 * block as f64 + 1e-6,
                    "{case}: error {error} slots"
                );
            }
        }
    }
}

/// Eq. 2.64 (d = h = r_min, U_m = 1): static on and off times in units of t_mib.
fn eq_2_64_times(r_min: f64, r_c: f64) -> (f64, f64) {
    let scale = 1.0 / (1.0 - r_min).ln();
    let t_on = scale * (1.0 + r_min / (r_c - 1.0 - r_min)).ln();
    let t_off = scale * (1.0 - r_min / r_c).ln();
    (t_on, t_off)
}

#[test]
fn pwpf_at_extreme_r_min_keeps_t_mib_never_fires_at_zero_and_tracks_eq_2_61() {
    // Slot clock 20 x finer than t_mib, so eq. 2.64 holds to a few per cent.
    for r_min in [0.02, 0.3, 0.8] {
        let mut s = settings(ModulatorKind::Pwpf, 1000, 20.0);
        s.modulation.r_min = r_min;
        s.validate().unwrap();
        let zero = levels_over(&s, &[0.0; 20]);
        assert!(
            zero.iter().all(|&l| l == 0.0),
            "r_min {r_min}: fired at r = 0"
        );
        for r_c in [0.5 * (1.0 + r_min), r_min + 0.2 * (1.0 - r_min)] {
            let levels = levels_over(&s, &[r_c * U_MAX; 200]);
            let pulses = closed_pulses(&levels);
            assert!(
                pulses.len() > 3,
                "r_min {r_min}, r_c {r_c}: {} pulses",
                pulses.len()
            );
            assert!(
                pulses.iter().all(|&(_, length)| length >= 20),
                "r_min {r_min}"
            );
            // Modulation factor eq. 2.61 over whole periods after the first pulse.
            let (t_on, t_off) = eq_2_64_times(r_min, r_c);
            let mf = t_on / (t_on + t_off);
            let (first, last) = (pulses[0].0, pulses[pulses.len() - 1].0);
            let on: f64 = levels[first..last].iter().sum();
            let measured = on / (last - first) as f64;
            assert!(
                (measured - mf).abs() < 0.05 * mf + 0.02,
                "r_min {r_min}, r_c {r_c}: MF {measured} vs eq. 2.61 {mf}"
            );
        }
        // Below r_min: silent once settled (eq. 2.59 has no finite off-time).
        let below = levels_over(&s, &[0.9 * r_min * U_MAX; 200]);
        assert!(below[100_000..].iter().all(|&l| l == 0.0), "r_min {r_min}");
    }
}

#[test]
fn pwpf_pulses_last_t_mib_on_a_staircase_at_every_ratio() {
    for (n_disc, t_mib_slots) in timings() {
        for r_min in [0.05, 0.5] {
            let mut s = settings(ModulatorKind::Pwpf, n_disc, t_mib_slots);
            s.modulation.r_min = r_min;
            if modulate::build(s.modulator, &s, 1).is_err() {
                continue; // tau_m below half a slot: refused (tested in modulators.rs)
            }
            let intervals = (20_000 / n_disc as usize).max(40);
            let levels = levels_over(&s, &staircase(intervals));
            for (first, length) in closed_pulses(&levels) {
                assert!(
                    length as f64 >= t_mib_slots - 1e-9,
                    "n_disc {n_disc}, t_mib {t_mib_slots}, r_min {r_min}: {length} at {first}"
                );
            }
        }
    }
}
