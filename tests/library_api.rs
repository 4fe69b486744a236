//! The public library API called directly, as a crate user does: inputs built with struct
//! literals (bypassing the CLI's and `Tmf::new`'s validation), wrong lengths and huge sizes must
//! give a typed error naming the offending field, never a panic or NaN thrusts.

use ::tmf::alloc::{self, AllocContext};
use ::tmf::settings::SettingsError;
use ::tmf::{Allocation, Geometry, Method, TmfSettings};
use nalgebra::DVector;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// The name of the setting an error blames.
fn blamed(error: &SettingsError) -> &'static str {
    match error {
        SettingsError::Invalid { name, .. } => name,
        other => panic!("expected an Invalid error naming the field, got {other}"),
    }
}

/// `alloc::build` with the context of `layout` after `edit`.
fn build_edited(
    layout: &str,
    method: Method,
    edit: impl Fn(&mut AllocContext),
) -> Result<Box<dyn alloc::Allocator>, SettingsError> {
    let geometry = Geometry::load(layout).unwrap();
    let mut ctx = AllocContext::new(&geometry, &TmfSettings::default());
    edit(&mut ctx);
    catch_unwind(AssertUnwindSafe(|| alloc::build(method, &ctx)))
        .unwrap_or_else(|_| panic!("alloc::build panicked for {layout} {method:?}"))
}

#[test]
fn hand_written_context_with_bad_thrust_bounds_is_refused_naming_the_field() {
    type Edit = fn(&mut AllocContext);
    let cases: [(&str, Edit); 8] = [
        ("u_max", |c| c.u_max = f64::NAN),
        ("u_max", |c| c.u_max = -1.0),
        ("u_max", |c| c.u_max = 0.0),
        ("u_max", |c| c.u_max = f64::INFINITY),
        ("u_dead", |c| c.u_dead = f64::NAN),
        ("u_dead", |c| c.u_dead = -0.5),
        ("u_disc", |c| c.u_disc = 0.0),
        ("k1", |c| c.settings.k1 = f64::NAN),
    ];
    for layout in ["ref24", "line2"] {
        for method in Method::ALL {
            for (field, edit) in cases {
                match build_edited(layout, method, edit) {
                    Ok(_) => panic!("{layout} {method:?}: a bad {field} was accepted"),
                    Err(e) => assert_eq!(blamed(&e), field, "{layout} {method:?}: {e}"),
                }
            }
        }
    }
}

#[test]
fn hand_written_context_with_inconsistent_matrix_is_refused() {
    type Edit = fn(&mut AllocContext);
    let cases: [(&str, Edit); 8] = [
        ("axes", |c| c.axes.pop().map(drop).unwrap_or(())),
        ("axes", |c| c.axes[0] = 9),
        ("b", |c| c.b = nalgebra::DMatrix::zeros(c.b.nrows(), 0)),
        ("b", |c| c.b[(0, 0)] = f64::NAN),
        ("b_body", |c| c.b_body = c.b_body.rows(0, 3).into_owned()),
        ("positions_body", |c| {
            c.positions_body = Some(vec![[0.0; 3]; 3])
        }),
        ("positions_body", |c| {
            if let Some(p) = c.positions_body.as_mut() {
                p[1][2] = f64::INFINITY
            }
        }),
        ("positions_body", |c| c.center_of_mass[0] = f64::NAN),
    ];
    for method in Method::ALL {
        for (field, edit) in cases {
            match build_edited("ref24", method, edit) {
                Ok(_) => panic!("ref24 {method:?}: an inconsistent {field} was accepted"),
                Err(e) => assert_eq!(blamed(&e), field, "ref24 {method:?}: {e}"),
            }
        }
    }
}

/// A validated context still builds, and the allocation it gives realises a wrench inside the
/// envelope: `b u = T` checked by matrix product, `0 <= u <= u_max`.
#[test]
fn context_from_validated_settings_still_builds_and_allocates() {
    let geometry = Geometry::load("ref24").unwrap();
    let settings = TmfSettings::default();
    let ctx = AllocContext::new(&geometry, &settings);
    let t = DVector::from_vec(vec![3.0, -2.0, 1.0, 0.5, 0.0, -0.5]);
    for method in [Method::Lp, Method::Ipi] {
        let mut allocator = alloc::build(method, &ctx).unwrap();
        let mut out = Allocation::new(geometry.n_thrusters());
        allocator.allocate(&t, &[true; 24], &mut out);
        let produced = &geometry.b * DVector::from_column_slice(&out.u_raw);
        assert!((produced - &t).amax() < 1e-6, "{method:?}");
        assert!(out.u.iter().all(|&u| (0.0..=settings.u_max).contains(&u)));
    }
}

/// A sweep configuration for `samples` wrenches of scenario 2 with one LP cell.
fn lp_sweep(samples: usize) -> ::tmf::sweep::SweepConfig {
    ::tmf::sweep::SweepConfig {
        scenario: ::tmf::sweep::Scenario::Uniform1,
        samples,
        seed: 1,
        variants: vec![::tmf::sweep::Variant::parse("lp").unwrap()],
        f_ctrl: vec![10.0 / 3.0],
        f_pwm: vec![1000.0 / 3.0],
        base: TmfSettings::default(),
    }
}

/// `sweep::run` used to reserve `samples` wrenches up front: `usize::MAX / 2` panicked with
/// "capacity overflow", 10^10 aborted the process on allocation failure. It now refuses what the
/// CLI refuses (`--samples` in 1..=10^7), naming `samples`, and 0 samples too (every mean 0/0).
#[test]
fn sweep_refuses_sample_counts_outside_the_documented_range() {
    let geometry = Geometry::load("cube8").unwrap();
    for samples in [
        0,
        ::tmf::sweep::MAX_SAMPLES + 1,
        10_000_000_000,
        usize::MAX / 2,
    ] {
        let result = catch_unwind(AssertUnwindSafe(|| {
            ::tmf::sweep::run(&geometry, &lp_sweep(samples), &|_| {})
        }))
        .unwrap_or_else(|_| panic!("sweep::run panicked for samples = {samples}"));
        match result {
            Ok(_) => panic!("samples = {samples} was accepted"),
            Err(e) => assert_eq!(blamed(&e), "samples", "{e}"),
        }
    }
    let result = ::tmf::sweep::run(&geometry, &lp_sweep(3), &|_| {}).unwrap();
    assert_eq!(result.cells[0].samples, 3);
}

/// `save_state` then `restore_state` is the identity (the FMI get/set FMU state contract) also
/// when the LP allocator carries no warm-start basis: right after `Tmf::new` or `reset`, or when
/// the last command was NaN. The empty basis was saved as `[0, 0]` and then refused ("the
/// allocator state does not fit this allocator").
#[test]
fn lp_state_without_a_basis_restores() {
    for method in [Method::Lp, Method::LpRound, Method::LpCounter] {
        let geometry = Geometry::load("ref24").unwrap();
        let settings = TmfSettings {
            method,
            ..TmfSettings::default()
        };
        let mut tmf = ::tmf::Tmf::new(geometry, settings).unwrap();
        let fresh = tmf.save_state();
        tmf.restore_state(&fresh)
            .unwrap_or_else(|e| panic!("{method:?} fresh: {e}"));
        tmf.set_command(&::tmf::Wrench::new(2.0, 0.0, 0.0, 0.0, 0.5, 0.0));
        tmf.advance_to(0.3).unwrap();
        let warm = tmf.save_state();
        tmf.reset();
        let after_reset = tmf.save_state();
        tmf.restore_state(&after_reset)
            .unwrap_or_else(|e| panic!("{method:?} after reset: {e}"));
        tmf.restore_state(&warm)
            .unwrap_or_else(|e| panic!("{method:?} warm: {e}"));
        assert_eq!(tmf.save_state(), warm, "{method:?}");
    }
}

/// `modulate::build` is public and took unvalidated settings on trust: a NaN `t_mib` or a
/// negative `u_max` built a modulator whose slot counts came from NaN. It now refuses them,
/// naming the setting, for every modulator.
#[test]
fn modulator_build_refuses_unvalidated_settings() {
    use ::tmf::modulate;
    use ::tmf::ModulatorKind;
    type Edit = fn(&mut TmfSettings);
    let cases: [(&str, Edit); 4] = [
        ("t_mib", |s| s.t_mib = f64::NAN),
        ("u_max", |s| s.u_max = -1.0),
        ("f_pwm", |s| s.f_pwm = f64::INFINITY),
        ("r_min", |s| s.modulation.r_min = 2.0),
    ];
    for kind in [
        ModulatorKind::Ideal,
        ModulatorKind::BangBang,
        ModulatorKind::Pwm,
        ModulatorKind::Pwpf,
        ModulatorKind::SigmaDelta,
    ] {
        for (field, edit) in cases {
            let mut settings = TmfSettings {
                modulator: kind,
                ..TmfSettings::default()
            };
            edit(&mut settings);
            match modulate::build(kind, &settings, 8) {
                Ok(_) => panic!("{kind:?}: a bad {field} was accepted"),
                Err(e) => assert_eq!(blamed(&e), field, "{kind:?}: {e}"),
            }
        }
        let settings = TmfSettings {
            f_pwm: 1e12,
            f_ctrl: 1.0,
            ..TmfSettings::default()
        };
        assert!(matches!(
            modulate::build(kind, &settings, 8),
            Err(SettingsError::PlanTooLarge { .. })
        ));
    }
}

/// README "Library use": the two snippets as written compile and do what the text claims
/// (the command is delivered over the step; the centre of mass takes effect at the next tick).
#[test]
fn readme_library_snippets_run_as_documented() -> Result<(), Box<dyn std::error::Error>> {
    use ::tmf::{Tmf, Wrench};
    let geometry = Geometry::load("ref24")?; // or a layout JSON path
    let settings = TmfSettings {
        method: Method::MilpBand,
        ..TmfSettings::default()
    };
    let mut tmf = Tmf::new(geometry, settings)?; // validates, sizes every buffer
    tmf.set_command(&Wrench::new(2.0, 0.0, 0.0, 0.0, 0.5, 0.0)); // body frame, held until the next tick
    tmf.advance_to(0.3)?; // seconds since start, any step
    let out = tmf.outputs(); // on, thrust, assigned, impulse, applied, ...
    let expected = [2.0, 0.0, 0.0, 0.0, 0.5, 0.0];
    for (axis, want) in expected.iter().enumerate() {
        // MILP2 realises the command up to the PWM resolution u_disc = 0.1 N per thruster.
        assert!(
            (out.applied[axis] - want).abs() < 0.2,
            "axis {axis}: {}",
            out.applied[axis]
        );
    }
    assert_eq!(out.on.len(), 24);

    tmf.set_center_of_mass([0.03, -0.02, 0.05])?; // from the next control tick on
    assert_eq!(
        tmf.center_of_mass(),
        [0.0; 3],
        "takes effect only at the next tick"
    );
    tmf.advance_to(0.6)?;
    assert_eq!(tmf.center_of_mass(), [0.03, -0.02, 0.05]);
    Ok(())
}

/// `Allocator::allocate` with a wrench, mask or output buffers of the wrong length: all thrusters
/// off with status `invalid_input`, for every method (the documented safe state).
#[test]
fn allocate_with_wrong_lengths_gives_all_off_invalid_input() {
    use ::tmf::AllocStatus;
    let geometry = Geometry::load("ref24").unwrap();
    let (m, n) = (geometry.n_axes(), geometry.n_thrusters());
    let ctx = AllocContext::new(&geometry, &TmfSettings::default());
    let t = DVector::from_element(m, 1.0);
    for method in Method::ALL {
        let Ok(mut allocator) = alloc::build(method, &ctx) else {
            continue;
        };
        let cases = [
            (DVector::from_element(m - 1, 1.0), vec![true; n], n),
            (DVector::from_element(m + 1, 1.0), vec![true; n], n),
            (t.clone(), vec![true; n - 1], n),
            (t.clone(), vec![true; n + 1], n),
            (t.clone(), vec![true; n], n - 1),
            (t.clone(), vec![true; n], n + 1),
        ];
        for (case, (t, available, out_len)) in cases.into_iter().enumerate() {
            let mut out = Allocation::new(out_len);
            out.u.fill(1.0);
            allocator.allocate(&t, &available, &mut out);
            assert_eq!(
                out.status,
                AllocStatus::InvalidInput,
                "{method:?} case {case}"
            );
            assert!(out.u.iter().all(|&u| u == 0.0), "{method:?} case {case}");
        }
    }
}

/// `SlotPlan::new(n, n_disc)` reserved `n * n_disc` levels unchecked: `usize::MAX / 2` threads
/// panicked with "capacity overflow" and 10^5 x 10^5 would abort the process asking for 80 GB.
/// `try_new` refuses more than `MAX_PLAN_CELLS` cells, naming `n_disc`.
#[test]
fn slot_plan_refuses_more_than_the_documented_cells() {
    use ::tmf::settings::MAX_PLAN_CELLS;
    use ::tmf::SlotPlan;
    for (n, n_disc) in [
        (usize::MAX / 2, 4),
        (100_000, 100_000),
        (1, MAX_PLAN_CELLS as usize + 1),
    ] {
        match SlotPlan::try_new(n, n_disc) {
            Ok(_) => panic!("{n} x {n_disc} was accepted"),
            Err(e) => assert_eq!(blamed(&e), "n_disc", "{e}"),
        }
    }
    let plan = SlotPlan::try_new(24, 100).unwrap();
    assert_eq!(
        (plan.n(), plan.n_disc(), plan.mean_level(23)),
        (24, 100, 0.0)
    );
}

/// README "Layout format": the example layout, copied from the page, loads and allocates
/// (it used to declare all six axes for three thrusters of rank 2 and was refused as
/// rank-deficient). LP1 of `Fx = -2 N` is T1 + T2 at 1 N each (hand computation: their Tz
/// arms are +0.5 and -0.5 N m per N), `Fx = 1 N, Tz = -0.5 N m` is T3 alone.
#[test]
fn readme_layout_example_loads() -> Result<(), Box<dyn std::error::Error>> {
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md"))?;
    let section = &readme[readme.find("## Layout format").ok_or("no layout section")?..];
    let start = section.find("```json\n").ok_or("no json block")? + "```json\n".len();
    let end = start
        + section[start..]
            .find("```")
            .ok_or("unterminated json block")?;
    let layout = ::tmf::config::Layout::from_json(&section[start..end])?;
    let geometry = Geometry::from_layout(&layout)?;
    assert_eq!(geometry.n_thrusters(), 3);
    assert_eq!(geometry.n_axes(), 2);
    let settings = TmfSettings {
        method: Method::Lp,
        ..TmfSettings::default()
    };
    let ctx = AllocContext::new(&geometry, &settings);
    let mut allocator = alloc::build(Method::Lp, &ctx)?;
    let mask = vec![true; 3];
    for (wrench, want) in [
        ([-2.0, 0.0], [1.0, 1.0, 0.0]),
        ([1.0, -0.5], [0.0, 0.0, 1.0]),
    ] {
        let mut out = Allocation::new(3);
        allocator.allocate(&DVector::from_row_slice(&wrench), &mask, &mut out);
        for (got, want) in out.u.iter().zip(want) {
            assert!((got - want).abs() < 1e-9, "{wrench:?}: {:?}", out.u);
        }
    }
    Ok(())
}
