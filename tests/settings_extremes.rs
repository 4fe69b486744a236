//! Every setting at extreme values (issue 9, items 4 and 5): building and running the pipeline,
//! and the FMU model's fmi2ExitInitializationMode, either work or fail with an error naming the
//! setting; nothing panics, aborts or allocates without bound. The settings are reached through
//! the FMU's variable table (`Setting::all()`), so a setting added there is covered here.

use proptest::prelude::*;
use std::panic::{catch_unwind, AssertUnwindSafe};
use tmf::fmi::instance::Model;
use tmf::fmi::model::TmfModel;
use tmf::fmi::variables::{Access, Setting, VarType};
use tmf::fmi::EnumerationStyle;
use tmf::settings::MAX_PLAN_CELLS;
use tmf::{Geometry, Layout, Method, ModulatorKind, Tmf, TmfSettings, Wrench};

const EXTREMES: [f64; 17] = [
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    0.0,
    -0.0,
    -1.0,
    5e-324,
    1e-300,
    1e-12,
    1e-7,
    0.5,
    1.0,
    1e7,
    1e9,
    1e12,
    1e308,
    f64::MAX,
];

/// Real settings of the FMU table.
fn real_settings() -> Vec<Setting> {
    Setting::all()
        .into_iter()
        .filter(|s| s.var_type(EnumerationStyle::Enumeration) == VarType::Real)
        .collect()
}

/// Builds the pipeline and runs two control intervals; `Err` with the message when refused.
/// Panics propagate (the caller catches them).
fn build_and_run(geometry: &Geometry, settings: TmfSettings) -> Result<(), String> {
    let mut tmf = Tmf::new(geometry.clone(), settings).map_err(|e| e.to_string())?;
    tmf.set_command(&Wrench::new(1.0, -0.5, 0.25, 0.1, 0.0, -0.1));
    let t = 2.0 / tmf.settings().f_ctrl;
    tmf.advance_to(t).map_err(|e| e.to_string())?;
    let out = tmf.outputs();
    assert!(
        out.impulse.iter().all(|v| v.is_finite()) && out.fuel.is_finite(),
        "non-finite impulses {:?}",
        out.impulse
    );
    Ok(())
}

/// Names a message may use for `setting`: its FMU name, or for combined conditions the
/// settings they combine.
fn names_setting(message: &str, setting: Setting) -> bool {
    let name = setting.name();
    message.contains(&name)
        || (matches!(setting, Setting::FCtrl | Setting::FPwm | Setting::TMib)
            && (message.contains("f_ctrl") || message.contains("f_pwm")))
}

fn check(geometry: &Geometry, method: Method, setting: Setting, value: f64) {
    let mut settings = TmfSettings {
        method,
        ..TmfSettings::default()
    };
    setting.set_real(&mut settings, value);
    let result = catch_unwind(AssertUnwindSafe(|| build_and_run(geometry, settings)));
    match result {
        Err(_) => panic!("{} = {value:e}: panicked", setting.name()),
        Ok(Err(message)) => assert!(
            names_setting(&message, setting),
            "{} = {value:e}: the error does not name it: {message}",
            setting.name()
        ),
        Ok(Ok(())) => {}
    }
}

#[test]
fn every_setting_at_every_extreme_is_used_or_refused_by_name() {
    // The MILP on the pair, the LP on ref24 (a debug-build MILP on ref24 takes 0.3 s a run).
    let cases = [
        (Geometry::load("line2").unwrap(), Method::Milp),
        (Geometry::load("ref24").unwrap(), Method::Lp),
    ];
    for (geometry, method) in &cases {
        let method = *method;
        for setting in real_settings() {
            for value in EXTREMES {
                check(geometry, method, setting, value);
            }
        }
    }
}

#[test]
fn the_pwm_slot_plan_is_refused_beyond_its_documented_size() {
    // Issue 9 item 4: f_pwm = 1e9 Hz at f_ctrl = 1 Hz would be 24 x 1e9 slot levels (192 GB).
    let settings = TmfSettings {
        f_ctrl: 1.0,
        f_pwm: 1e9,
        t_mib: 0.015,
        ..TmfSettings::default()
    };
    let message = Tmf::new(Geometry::load("ref24").unwrap(), settings)
        .err()
        .unwrap()
        .to_string();
    assert!(
        message.contains("f_pwm") && message.contains("f_ctrl") && message.contains("4194304"),
        "{message}"
    );
    // At the limit it is accepted: 24 thrusters x 174762 slots.
    let n_disc = MAX_PLAN_CELLS / 24;
    let at_limit = TmfSettings {
        f_ctrl: 1.0,
        f_pwm: n_disc as f64,
        ..TmfSettings::default()
    };
    Tmf::new(Geometry::load("ref24").unwrap(), at_limit.clone()).unwrap();
    let above = TmfSettings {
        f_pwm: (n_disc + 1) as f64,
        ..at_limit
    };
    assert!(Tmf::new(Geometry::load("ref24").unwrap(), above).is_err());
}

#[test]
fn every_method_and_modulator_runs_at_the_corners_of_the_ranges() {
    // The smallest and the largest thrust, weights and tolerances every range admits.
    let corners = [
        TmfSettings {
            u_max: 1e-9,
            t_mib: 1e-9,
            f_ctrl: 1e-6,
            f_pwm: 1e-6,
            ..TmfSettings::default()
        },
        TmfSettings {
            u_max: 1e9,
            t_mib: 1e-6,
            f_ctrl: 1e6,
            f_pwm: 1e6 * 100.0,
            ..TmfSettings::default()
        },
        {
            let mut s = TmfSettings::default();
            s.alloc.k1 = 1e9;
            s.alloc.k2 = 1e9;
            s.alloc.qp_k = 1e9;
            s.alloc.qp_weights = [1e-9; 6];
            s.alloc.milp_tol_force = 1e9;
            s.alloc.milp_tol_torque = 1e9;
            s.alloc.c_num_fraction = 1.0 - 1e-12;
            s.modulation.r_min = 1e-12;
            s
        },
    ];
    let ref24 = Geometry::load("ref24").unwrap();
    for corner in &corners {
        corner.validate().unwrap();
        for method in Method::ALL {
            for modulator in ModulatorKind::ALL {
                let settings = TmfSettings {
                    method,
                    modulator,
                    ..corner.clone()
                };
                let outcome = catch_unwind(AssertUnwindSafe(|| build_and_run(&ref24, settings)));
                let case = format!("{method} + {modulator} at {corner:?}");
                // Refusals must say why (e.g. bang-bang when n_disc < n_mib); nothing panics.
                match outcome {
                    Err(_) => panic!("{case}: panicked"),
                    Ok(Err(message)) => assert!(!message.is_empty(), "{case}"),
                    Ok(Ok(())) => {}
                }
            }
        }
    }
}

#[test]
fn the_fmu_model_refuses_extreme_parameters_at_exit_initialization_by_name() {
    let layout = Layout::builtin("ref24").unwrap();
    for setting in real_settings() {
        for value in [f64::NAN, f64::NEG_INFINITY, -1.0, 1e-300, 1e308] {
            let mut model = TmfModel::new(&layout).unwrap();
            let vr = model
                .table()
                .by_name(&setting.name())
                .unwrap()
                .value_reference;
            model.set(vr, 0, Access::Float64, value, false).unwrap();
            let outcome = catch_unwind(AssertUnwindSafe(|| model.exit_initialization()));
            let case = format!("{} = {value:e}", setting.name());
            match outcome {
                Err(_) => panic!("{case}: panicked"),
                Ok(Err(message)) => assert!(names_setting(&message, setting), "{case}: {message}"),
                // Some extremes are valid for some settings (1e-300 of a tolerance that may be 0).
                Ok(Ok(())) => {}
            }
        }
    }
    // f_pwm = 1e9 at f_ctrl = 1: refused with both names, no 192 GB allocation.
    let mut model = TmfModel::new(&layout).unwrap();
    for (name, value) in [("f_ctrl", 1.0), ("f_pwm", 1e9)] {
        let vr = model.table().by_name(name).unwrap().value_reference;
        model.set(vr, 0, Access::Float64, value, false).unwrap();
    }
    let message = model.exit_initialization().unwrap_err();
    assert!(
        message.contains("f_pwm") && message.contains("f_ctrl"),
        "{message}"
    );
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    /// Arbitrary doubles (NaN, infinities and subnormals included) for one setting at a time.
    #[test]
    fn arbitrary_values_never_panic(index in 0usize..64, value in any::<f64>()) {
        let settings = real_settings();
        let setting = settings[index % settings.len()];
        check(&Geometry::load("line2").unwrap(), Method::Milp, setting, value);
    }
}
