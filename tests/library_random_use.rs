//! Randomised use of the public `Tmf` API on random layouts (random thruster columns, random
//! subsets of controlled axes, random centres of mass), random valid and invalid settings built
//! as struct literals, random masks of failed thrusters, random commands (finite, huge, NaN) and
//! random step sequences (forwards, backwards, resets, state save/restore). Every call must
//! return (Ok or a typed error), never panic, and every output must stay physical: thrusts in
//! `[0, u_max]`, failed thrusters off, no NaN outputs for finite commands.

use ::tmf::config::{Layout, ThrusterSpec};
use ::tmf::{Geometry, Method, ModulatorKind, Tmf, TmfSettings, Wrench};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::panic::{catch_unwind, AssertUnwindSafe};

const AXES: [&str; 6] = ["Fx", "Fy", "Fz", "Tx", "Ty", "Tz"];

/// A random layout of 1-14 thrusters with raw columns, a random non-empty axis subset and
/// centre of mass; `None` when the geometry is refused (rank-deficient), which is fine.
fn random_geometry(rng: &mut ChaCha8Rng) -> Option<Geometry> {
    let n = rng.gen_range(1..=14);
    let mut axes: Vec<String> = AXES
        .iter()
        .filter(|_| rng.gen_bool(0.6))
        .map(|a| a.to_string())
        .collect();
    if axes.is_empty() {
        axes.push("Fx".into());
    }
    let thrusters = (0..n)
        .map(|i| ThrusterSpec {
            name: format!("t{i}"),
            position: None,
            direction: None,
            azimuth_deg: None,
            elevation_deg: None,
            column: Some(std::array::from_fn(|_| rng.gen_range(-1.0..1.0))),
        })
        .collect();
    let layout = Layout {
        name: "random".into(),
        description: String::new(),
        axes: Some(axes),
        center_of_mass: Some(std::array::from_fn(|_| rng.gen_range(-0.5..0.5))),
        frame: None,
        thrusters,
    };
    Geometry::from_layout(&layout).ok()
}

fn random_settings(rng: &mut ChaCha8Rng) -> TmfSettings {
    let mut s = TmfSettings {
        method: Method::ALL[rng.gen_range(0..Method::ALL.len())],
        modulator: ModulatorKind::ALL[rng.gen_range(0..ModulatorKind::ALL.len())],
        ..TmfSettings::default()
    };
    s.alloc.milp_node_limit = 200;
    match rng.gen_range(0..8) {
        0 => s.u_max = [f64::NAN, -1.0, 0.0, f64::INFINITY, 1e-12][rng.gen_range(0..5)],
        1 => s.f_pwm = [f64::NAN, 1e15, 1.0, 0.0][rng.gen_range(0..4)],
        2 => s.t_mib = [f64::NAN, 0.0, 10.0][rng.gen_range(0..3)],
        3 => s.alloc.qp_weights[rng.gen_range(0..6)] = [0.0, f64::NAN, -1.0][rng.gen_range(0..3)],
        4 => {
            s.f_ctrl = 1.0 / s.t_mib;
            s.f_pwm = s.f_ctrl * rng.gen_range(1..20) as f64;
        }
        _ => {}
    }
    s
}

fn random_command(rng: &mut ChaCha8Rng) -> Wrench {
    match rng.gen_range(0..10) {
        0 => Wrench::from_element(f64::NAN),
        1 => Wrench::from_fn(|_, _| rng.gen_range(-1e12..1e12)),
        2 => Wrench::zeros(),
        _ => Wrench::from_fn(|_, _| rng.gen_range(-5.0..5.0)),
    }
}

/// Checks the outputs are physical: thrusts in [0, u_max], failed thrusters off.
fn check_outputs(tmf: &Tmf, failed: &[bool], context: &str) {
    let out = tmf.outputs();
    let u_max = tmf.settings().u_max;
    for (i, &u) in out.thrust.iter().enumerate() {
        assert!((0.0..=u_max).contains(&u), "{context}: thrust[{i}] = {u}");
    }
    for (i, &u) in out.assigned.iter().enumerate() {
        assert!((0.0..=u_max).contains(&u), "{context}: assigned[{i}] = {u}");
        assert!(
            !(failed[i] && u > 0.0),
            "{context}: failed thruster {i} assigned {u}"
        );
    }
}

/// Runs one random session; returns how many steps processed a tick (0 when refused).
fn exercise(seed: u64) -> usize {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let Some(geometry) = random_geometry(&mut rng) else {
        return 0;
    };
    let n = geometry.n_thrusters();
    let settings = random_settings(&mut rng);
    let context = format!(
        "seed {seed}: {:?}/{:?}",
        settings.method, settings.modulator
    );
    let Ok(mut tmf) = Tmf::new(geometry, settings) else {
        return 0;
    };
    let t_ctrl = tmf.settings().t_ctrl();
    // Availability as set (pending) and as in effect since the last processed tick.
    let mut pending = vec![false; n];
    let mut failed = vec![false; n];
    let mut t = 0.0;
    let mut ticks = 0;
    for _ in 0..12 {
        match rng.gen_range(0..10) {
            0 => {
                tmf.reset();
                pending.fill(false);
                failed.fill(false);
                t = 0.0;
            }
            1 => {
                let state = tmf.save_state();
                if let Err(e) = tmf.restore_state(&state) {
                    panic!("{context}: restoring its own saved state failed: {e}");
                }
            }
            2 => {
                let c = std::array::from_fn(|_| rng.gen_range(-2.0..2.0));
                tmf.set_center_of_mass(c).unwrap();
            }
            _ => {}
        }
        let i = rng.gen_range(0..n + 2);
        let available = rng.gen_bool(0.7);
        tmf.set_available(i, available);
        if i < n {
            pending[i] = !available;
        }
        tmf.set_command(&random_command(&mut rng));
        t = match rng.gen_range(0..6) {
            0 => t - rng.gen_range(0.0..t_ctrl),
            1 => t + rng.gen_range(0.0..0.5 * t_ctrl),
            _ => t + t_ctrl * rng.gen_range(1..3) as f64,
        };
        let before = tmf.ticks_processed();
        if tmf.advance_to(t).is_ok() && tmf.ticks_processed() > before {
            failed.copy_from_slice(&pending);
            ticks += 1;
        }
        check_outputs(&tmf, &failed, &context);
    }
    ticks
}

#[test]
fn random_library_use_never_panics_and_stays_physical() {
    let mut sessions_with_ticks = 0;
    for seed in 0..1000 {
        let ticks = catch_unwind(AssertUnwindSafe(|| exercise(seed)))
            .unwrap_or_else(|_| panic!("seed {seed} panicked"));
        sessions_with_ticks += usize::from(ticks > 0);
    }
    // The random layouts and settings must exercise the pipeline, not only its refusals.
    assert!(
        sessions_with_ticks > 250,
        "{sessions_with_ticks} sessions ticked"
    );
}
