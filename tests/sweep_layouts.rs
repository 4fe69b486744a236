//! The static comparison (`tmf::sweep`) on layouts other than the thesis' ref24: layouts that
//! control a subset of the wrench axes.
//!
//! Reference: closed forms for the continuous LP1 assignment (ideal modulator, a dead zone far
//! below every assignment): `line2` (B = [1 -1] on Fx) needs `|Fx|` of fuel and delivers the
//! commanded Fx exactly; a wrench inside the envelope of any layout is delivered exactly on the
//! axes the layout controls.

use tmf::sweep::{self, Scenario, SweepConfig, Variant};
use tmf::{Geometry, Method, ModulatorKind, TmfSettings};

fn continuous_lp1(scenario: Scenario, samples: usize) -> SweepConfig {
    let base = TmfSettings {
        method: Method::Lp,
        modulator: ModulatorKind::Ideal,
        t_mib: 1e-7,
        f_ctrl: 10.0,
        f_pwm: 1000.0,
        ..TmfSettings::default()
    };
    SweepConfig {
        scenario,
        samples,
        seed: 11,
        variants: vec![Variant::parse("LP1").unwrap()],
        f_ctrl: vec![10.0],
        f_pwm: vec![1000.0],
        base,
    }
}

#[test]
fn errors_are_measured_on_the_controlled_axes() {
    // Found by an outside audit: the errors summed all six components of the scenario wrench,
    // so line2 (Fx only) was charged ~100 N m of "error" per wrench for the five components it
    // does not control, and LP1 looked wrong on every axis-subset layout.
    let geometry = Geometry::load("line2").unwrap();
    let config = continuous_lp1(Scenario::Uniform1, 301);
    let result = sweep::run(&geometry, &config, &|_| {}).unwrap();
    let cell = &result.cells[0];
    assert_eq!(cell.samples, 301);
    assert!(cell.force_error_assigned.mean < 1e-12, "{cell:?}");
    assert!(cell.force_error_modulated.mean < 1e-12, "{cell:?}");
    assert!(cell.torque_error_assigned.mean == 0.0 && cell.overactuated_torque.mean == 0.0);
    // No torque axis: no relative torque error to average.
    assert!(cell.relative_torque_error_pct.is_nan());
    // The same wrenches as the sweep drew (same seed and envelope test): LP1 fuel is |Fx|.
    let (wrenches, drawn) = sweep::sample_wrenches(&geometry, config.scenario, 301, 11, 10.0);
    assert_eq!(drawn, result.drawn);
    let fuel: f64 = wrenches.iter().map(|w| w[0].abs()).sum::<f64>() / 301.0;
    assert!(
        (cell.fuel.mean - fuel).abs() < 1e-9,
        "{} vs {fuel}",
        cell.fuel.mean
    );
}

#[test]
fn a_torque_only_layout_delivers_commanded_torques() {
    // ref24 controlling only the torques: pure-torque wrenches inside the envelope come out
    // exactly, and no force component is counted.
    let mut layout = tmf::Layout::builtin("ref24").unwrap();
    layout.axes = Some(vec!["Tx".into(), "Ty".into(), "Tz".into()]);
    let geometry = Geometry::from_layout(&layout).unwrap();
    for scenario in [
        Scenario::Uniform40,
        Scenario::ForceSphere,
        Scenario::TorqueSphere,
    ] {
        let result = sweep::run(&geometry, &continuous_lp1(scenario, 51), &|_| {}).unwrap();
        let cell = &result.cells[0];
        assert_eq!(cell.samples, 51);
        assert!(
            cell.torque_error_assigned.mean < 1e-9,
            "{scenario:?}: {cell:?}"
        );
        assert_eq!(cell.force_error_assigned.mean, 0.0, "{scenario:?}");
        assert!(cell.relative_force_error_pct.is_nan(), "{scenario:?}");
    }
}

#[test]
fn a_scenario_outside_the_envelope_is_refused_not_tabulated_as_zeros() {
    // cube8 with u_max = 1 mN reaches torques of a few mN m: none of the 10 N m pure torques of
    // scenario 4 is inside its envelope. sweep::run returned cells with 0 samples whose means
    // and standard deviations read 0 (a perfect score); only the CLI refused them.
    let geometry = Geometry::load("cube8").unwrap();
    let mut config = continuous_lp1(Scenario::TorqueSphere, 3);
    config.base.u_max = 1e-3;
    let error = sweep::run(&geometry, &config, &|_| {}).unwrap_err();
    assert_eq!(
        error,
        tmf::SettingsError::EmptyEnvelope {
            layout: "cube8".into(),
            scenario: 4,
            drawn: 3000,
            u_max: 1e-3
        }
    );
    let text = error.to_string();
    assert!(
        text.contains("cube8")
            && text.contains("scenario 4")
            && text.contains("3000")
            && text.contains("u_max = 0.001 N"),
        "{text}"
    );
}
