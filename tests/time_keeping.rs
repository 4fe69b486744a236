//! Time keeping of the FMU model at large start times (issue 9, items 6 and 7), driven through
//! `tmf::fmi::model::TmfModel` as fmi2DoStep drives it.
//!
//! A master computes its communication points either as `start + k h` or by summing `t += h`;
//! both round by an ulp of `|t|` per point, which at `t = 1e8 s` is 1.5e-8 s (5e-6 PWM slots of
//! 3 ms). Every control tick must still sample the command the master set for it, and a point
//! that skips time must be refused. References are computed by hand: on `line2` (B = [1 -1])
//! the pseudoinverse assigns `u_1 = Fx / 2` (eq. 2.5, clipped), the PWM fires
//! `floor(n_disc u / u_max)` slots (eq. 2.54).

use tmf::fmi::instance::Model;
use tmf::fmi::model::TmfModel;
use tmf::fmi::variables::Access;
use tmf::Layout;

const F_CTRL: f64 = 10.0 / 3.0;
const F_PWM: f64 = 1000.0 / 3.0;
const N_DISC: u64 = 100;
const TICKS: u64 = 20;

/// How the master computes its communication points.
#[derive(Clone, Copy, Debug)]
enum Clock {
    /// `t_k = start + k h`.
    StartPlusKh,
    /// `t += h`.
    Summing,
}

fn line2_pinv(start: f64) -> TmfModel {
    let mut model = TmfModel::new(&Layout::builtin("line2").unwrap()).unwrap();
    let allocator = model.table().by_name("allocator").unwrap().value_reference;
    model.set(allocator, 0, Access::Int32, 1.0, false).unwrap(); // pinv
    model.setup_experiment(start, None).unwrap();
    model.exit_initialization().unwrap();
    model
}

fn real(model: &TmfModel, name: &str) -> f64 {
    let vr = model.table().by_name(name).unwrap().value_reference;
    model.get(vr, 0, Access::Float64).unwrap()
}

fn set_real(model: &mut TmfModel, name: &str, value: f64) {
    let vr = model.table().by_name(name).unwrap().value_reference;
    model.set(vr, 0, Access::Float64, value, true).unwrap();
}

/// Fx of interval j: u_1 = 1 + 0.25 j N, every one a different PWM pulse.
fn command(j: u64) -> f64 {
    2.0 + 0.5 * j as f64
}

/// Runs TICKS intervals in steps of `N_DISC / steps_per_tick` slots, setting interval j's
/// command at the step the master believes to be tick j; returns per interval the assignment
/// of T1 after the interval's first step and T1's impulse at the end of the interval.
fn run(start: f64, clock: Clock, steps_per_tick: u64) -> Vec<(f64, f64)> {
    let mut model = line2_pinv(start);
    let h = 1.0 / F_CTRL / steps_per_tick as f64;
    let mut t = start;
    let mut intervals = Vec::new();
    for k in 0..TICKS * steps_per_tick {
        let first_of_interval = k % steps_per_tick == 0;
        if first_of_interval {
            set_real(&mut model, "Fx", command(k / steps_per_tick));
        }
        let current = match clock {
            Clock::StartPlusKh => start + k as f64 * h,
            Clock::Summing => t,
        };
        model
            .do_step(current, h, false)
            .unwrap_or_else(|e| panic!("{clock:?} start {start} step {k}: {e}"));
        t = current + h;
        if first_of_interval {
            intervals.push((real(&model, "thruster[1].assigned"), 0.0));
        }
        if (k + 1) % steps_per_tick == 0 {
            intervals.last_mut().unwrap().1 = real(&model, "thruster[1].impulse");
        }
    }
    intervals
}

#[test]
fn every_tick_uses_its_own_command_at_large_start_times() {
    let slot_impulse = 10.0 / F_PWM;
    for start in [0.0, 1e7, 1e8, 1e9] {
        for clock in [Clock::StartPlusKh, Clock::Summing] {
            for steps_per_tick in [1, 10, N_DISC] {
                let intervals = run(start, clock, steps_per_tick);
                let mut slots = 0;
                for (j, &(assigned, impulse)) in intervals.iter().enumerate() {
                    let u = command(j as u64) / 2.0;
                    let case = format!(
                        "{clock:?}, start {start}, h = 1/{steps_per_tick} interval, tick {j}"
                    );
                    assert_eq!(assigned, u, "{case}: the tick used another command");
                    slots += (N_DISC as f64 * u / 10.0).floor() as u64;
                    let expected = slots as f64 * slot_impulse;
                    assert!(
                        (impulse - expected).abs() < 1e-9,
                        "{case}: impulse {impulse}, expected {expected} ({slots} slots)"
                    );
                }
            }
        }
    }
}

#[test]
fn a_point_that_skips_time_is_an_error_naming_both_times() {
    let mut model = line2_pinv(1e9);
    model.do_step(1e9, 0.3, false).unwrap();
    let error = model.do_step(1e9 + 1.2, 0.3, false).unwrap_err();
    assert!(
        error.contains("1000000001.2") && error.contains("1000000000.3"),
        "{error}"
    );
    assert!(error.contains("does not continue"), "{error}");
    // The point the last step ended at, as the master rounds it, continues.
    let mut model = line2_pinv(1e9);
    model.do_step(1e9, 0.3, false).unwrap();
    model.do_step(1e9 + 0.3, 0.3, false).unwrap();
    model.do_step(1e9 + 2.0 * 0.3, 0.3, false).unwrap();
    // Near zero the resolution is far finer: 1 ns missing is a skipped interval too.
    let mut model = line2_pinv(0.0);
    model.do_step(0.0, 0.3, false).unwrap();
    let error = model.do_step(0.3 + 1e-9, 0.3, false).unwrap_err();
    assert!(error.contains("does not continue"), "{error}");
    // ... while 0.1 + 0.1 + 0.1 (one ulp above 0.3) is 0.3 as the master rounds it.
    model.do_step(0.1 + 0.1 + 0.1, 0.3, false).unwrap();
}

#[test]
fn start_times_beyond_the_resolution_of_a_slot_are_refused() {
    // Near 1e12 s an ulp is 1.2e-4 s: 4 % of a 3 ms slot. Refused at initialization, by name.
    let mut model = TmfModel::new(&Layout::builtin("line2").unwrap()).unwrap();
    model.setup_experiment(1e12, None).unwrap();
    let message = model.exit_initialization().unwrap_err();
    assert!(
        message.contains("startTime") && message.contains("f_pwm"),
        "{message}"
    );
    // 1e9 s (31 years) is fine, and so are its points (tested above).
    let mut model = TmfModel::new(&Layout::builtin("line2").unwrap()).unwrap();
    model.setup_experiment(1e9, None).unwrap();
    model.exit_initialization().unwrap();
    // The library clock refuses a time it cannot resolve instead of rounding it to slots.
    let mut tmf = tmf::Tmf::new(
        tmf::Geometry::load("line2").unwrap(),
        tmf::TmfSettings::default(),
    )
    .unwrap();
    let error = tmf.advance_to(1e12).unwrap_err();
    assert!(
        matches!(error, tmf::tmf::TmfError::TimeOutOfRange { .. }),
        "{error}"
    );
    assert_eq!(tmf.time(), 0.0, "a refused step changes nothing");
}
