//! Issue 9, item 1: outside the controllability envelope the fallback of every LP and MILP method
//! and the `qp` method deliver a wrench that keeps eq. 2.42 for each commanded body-frame
//! component, after dead-zone handling: `0 <= applied_i <= T_i` (T_i >= 0) or
//! `T_i <= applied_i <= 0`, within 1e-9, and no assignment in the dead zone `(0, u_dead)`.
//!
//! The layout is one of this test's own: 14 thrusters in 7 antagonistic pairs, in a geometry
//! frame rotated by 20 degrees and offset against the body frame, with an offset centre of
//! mass. `applied = B_body u` is computed here from the thruster positions and directions (eq.
//! 2.4 and the moment shift by hand), not by the code under test. The assignment's objective
//! (eq. 2.41) must equal an independent QP optimum (Clarabel called directly) over the
//! thrusters it uses: the dead-zone handling re-solves the QP with the dead-zone thrusters off,
//! so the result is the QP optimum over the thrusters left on, which include its support.

mod body_frame;
mod qp_oracle;

use body_frame::{body_columns, rotation, Vec3};

use nalgebra::{DMatrix, DVector};
use qp_oracle::clarabel_objective;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use tmf::alloc::{build, AllocContext, Allocation, Method};
use tmf::config::{FrameSpec, Layout, ThrusterSpec};
use tmf::{AllocStatus, Geometry, ModulatorKind, Tmf, TmfSettings, Wrench};

const METHODS: [Method; 7] = [
    Method::Lp,
    Method::LpRound,
    Method::LpCounter,
    Method::Milp,
    Method::MilpBand,
    Method::MilpTol,
    Method::Qp,
];

/// Seven lines of action, each carrying an antagonistic pair (the partner sits further along
/// the line and pushes the other way, so its column is exactly the negative).
fn pair_lines() -> [(Vec3, Vec3); 7] {
    let s = 1.0 / 3f64.sqrt();
    [
        ([0.5, 0.0, 0.0], [0.0, 1.0, 0.0]),
        ([0.0, 0.5, 0.0], [0.0, 0.0, 1.0]),
        ([0.0, 0.0, 0.5], [1.0, 0.0, 0.0]),
        ([-0.5, 0.2, 0.0], [0.0, 0.0, 1.0]),
        ([0.0, -0.5, 0.3], [1.0, 0.0, 0.0]),
        ([0.3, 0.0, -0.5], [0.0, 1.0, 0.0]),
        ([0.4, 0.4, 0.4], [s, -s, s]),
    ]
}

/// The 14-thruster layout in a geometry frame rotated by 20 degrees about (1, -2, 0.5) and
/// offset by (0.15, -0.1, 0.07) against the body frame, centre of mass (0.04, 0.02, -0.06).
fn pairs14(axes: Option<&[&str]>) -> Layout {
    let mut thrusters = vec![];
    for (k, (r, d)) in pair_lines().iter().enumerate() {
        let partner_position = [0, 1, 2].map(|i| r[i] + 0.3 * d[i]);
        thrusters.push(ThrusterSpec {
            name: format!("P{}a", k + 1),
            position: Some(*r),
            direction: Some(*d),
            azimuth_deg: None,
            elevation_deg: None,
            column: None,
        });
        thrusters.push(ThrusterSpec {
            name: format!("P{}b", k + 1),
            position: Some(partner_position),
            direction: Some(d.map(|v| -v)),
            azimuth_deg: None,
            elevation_deg: None,
            column: None,
        });
    }
    Layout {
        name: "pairs14_rotated".into(),
        description: String::new(),
        axes: axes.map(|a| a.iter().map(|s| s.to_string()).collect()),
        center_of_mass: Some([0.04, 0.02, -0.06]),
        frame: Some(FrameSpec {
            rotation: rotation([1.0, -2.0, 0.5], 20f64.to_radians()),
            body_origin: [0.15, -0.1, 0.07],
        }),
        thrusters,
    }
}

/// Commands well outside the envelope: random directions, 40-150 N / N m, some exact zeros.
fn outside_commands(count: usize, seed: u64) -> Vec<Wrench> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..count)
        .map(|case| {
            let mut w = Wrench::from_fn(|_, _| rng.gen_range(-1.0..1.0));
            if case % 5 == 0 {
                w[case % 6] = 0.0;
            }
            w * (rng.gen_range(40.0..150.0) / w.norm())
        })
        .collect()
}

/// Violation of eq. 2.42 by `applied` for command `t` (0 when kept).
fn sign_violation(t: f64, applied: f64) -> f64 {
    let (lo, hi) = if t >= 0.0 { (0.0, t) } else { (t, 0.0) };
    (lo - applied).max(applied - hi).max(0.0)
}

struct Reference {
    columns: Vec<[f64; 6]>,
    axes: Vec<usize>,
    weights: Vec<f64>,
    k: f64,
}

impl Reference {
    fn new(layout: &Layout, geometry: &Geometry, settings: &TmfSettings) -> Reference {
        Reference {
            columns: body_columns(layout),
            axes: geometry.axes.clone(),
            weights: geometry
                .axes
                .iter()
                .map(|&a| settings.alloc.qp_weights[a])
                .collect(),
            k: settings.alloc.qp_k,
        }
    }

    fn applied(&self, u: &[f64]) -> [f64; 6] {
        let mut w = [0.0; 6];
        for (column, &uj) in self.columns.iter().zip(u) {
            for row in 0..6 {
                w[row] += column[row] * uj;
            }
        }
        w
    }

    /// The commanded rows of the hand-built matrix.
    fn matrix(&self) -> DMatrix<f64> {
        DMatrix::from_fn(self.axes.len(), self.columns.len(), |r, c| {
            self.columns[c][self.axes[r]]
        })
    }

    /// Objective of eq. 2.41 of `u` for the commanded components `t`.
    fn objective(&self, t: &[f64], u: &[f64]) -> f64 {
        let applied = self.applied(u);
        let quadratic: f64 = self
            .axes
            .iter()
            .enumerate()
            .map(|(r, &axis)| 0.5 * self.weights[r] * (applied[axis] - t[r]).powi(2))
            .sum();
        quadratic + self.k * u.iter().sum::<f64>()
    }
}

/// Allocates every command with every method; returns the number of (method, command) pairs
/// that break eq. 2.42 by more than 1e-9 (printing them) and checks the objective.
fn check_layout(layout: &Layout, commands: &[Wrench], available: &[bool]) -> usize {
    let settings = TmfSettings::default();
    let geometry = Geometry::from_layout(layout).unwrap();
    let reference = Reference::new(layout, &geometry, &settings);
    let ctx = AllocContext::new(&geometry, &settings);
    let n = geometry.n_thrusters();
    let matrix = reference.matrix();
    let mut failures = 0;
    for method in METHODS {
        let mut allocator = build(method, &ctx).unwrap();
        let mut out = Allocation::new(n);
        let mut rhs = DVector::zeros(geometry.n_axes());
        for (case, command) in commands.iter().enumerate() {
            geometry.command_to_allocation(command, &mut rhs);
            allocator.allocate(&rhs, available, &mut out);
            if method != Method::Qp {
                assert_eq!(
                    out.status,
                    AllocStatus::OutsideEnvelope,
                    "{method} case {case}"
                );
            }
            let applied = reference.applied(&out.u);
            let worst = reference
                .axes
                .iter()
                .map(|&axis| sign_violation(command[axis], applied[axis]))
                .fold(0.0, f64::max);
            let in_dead_zone = out.u.iter().any(|&u| u > 0.0 && u < ctx.u_dead);
            if worst > 1e-9 || in_dead_zone {
                failures += 1;
                eprintln!(
                    "{method} case {case}: violation {worst:e}, dead zone {in_dead_zone}, \
                     commanded {:?} applied {applied:?}",
                    command.as_slice()
                );
                continue;
            }
            assert!(out.u.iter().zip(available).all(|(&u, &on)| on || u == 0.0));
            // The QP optimum over the thrusters used (Clarabel) equals the objective of u.
            let support: Vec<f64> = out
                .u
                .iter()
                .map(|&u| if u > 0.0 { settings.u_max } else { 0.0 })
                .collect();
            let t = rhs.as_slice();
            let optimum = clarabel_objective(&matrix, &reference.weights, reference.k, t, &support);
            let ours = reference.objective(t, &out.u);
            assert!(
                (ours - optimum).abs() <= 1e-7 * optimum.abs().max(1.0),
                "{method} case {case}: objective {ours} vs clarabel {optimum}"
            );
        }
    }
    failures
}

#[test]
fn the_fallback_keeps_the_commanded_signs_on_a_rotated_offset_layout() {
    let layout = pairs14(None);
    let failures = check_layout(&layout, &outside_commands(48, 91), &[true; 14]);
    assert_eq!(failures, 0, "{failures} of {} violate eq. 2.42", 48 * 7);
}

#[test]
fn the_fallback_keeps_the_signs_with_failed_thrusters_and_partial_axes() {
    let mut available = [true; 14];
    available[3] = false;
    available[10] = false;
    let layout = pairs14(Some(&["Fx", "Fy", "Tz"]));
    let failures = check_layout(&layout, &outside_commands(40, 92), &available);
    assert_eq!(failures, 0);
    let layout = pairs14(None);
    let failures = check_layout(&layout, &outside_commands(40, 93), &available);
    assert_eq!(failures, 0);
}

#[test]
fn the_pipeline_reports_outside_envelope_and_applies_a_sign_preserving_wrench() {
    let layout = pairs14(None);
    let settings = TmfSettings::default();
    let geometry = Geometry::from_layout(&layout).unwrap();
    let reference = Reference::new(&layout, &geometry, &settings);
    for method in [Method::Lp, Method::Milp, Method::LpCounter] {
        let mut run_settings = settings.clone();
        run_settings.method = method;
        run_settings.modulator = ModulatorKind::Pwm;
        let mut tmf = Tmf::new(geometry.clone(), run_settings).unwrap();
        for (k, command) in outside_commands(12, 94).iter().enumerate() {
            tmf.set_command(command);
            tmf.advance_to(0.3 * (k + 1) as f64).unwrap();
            let outputs = tmf.outputs();
            assert_eq!(outputs.status, AllocStatus::OutsideEnvelope, "{method} {k}");
            let applied = reference.applied(&outputs.assigned);
            for axis in 0..6 {
                let violation = sign_violation(command[axis], applied[axis]);
                assert!(
                    violation <= 1e-9,
                    "{method} tick {k}: axis {axis} commanded {} applied {}",
                    command[axis],
                    applied[axis]
                );
            }
        }
    }
}

/// Found by the outside audit: commands far beyond reach, or thrusters far from 1 N, broke
/// eq. 2.42 by a sign flip (or ended in `solver_fallback`, the clipped pseudoinverse): the QP
/// kernel's tolerances are relative to the row bounds (1e300 N made every row count as held)
/// and have absolute parts of about 1 N (coarser than the whole thrust of a 1e-6 N thruster, a
/// command of 100 N was enough). Every commanded component must keep its sign and not
/// overshoot, to 1e-9 of the thrusters' reach, at every thrust scale and command size the
/// settings and the input checks admit.
#[test]
fn the_fallback_keeps_the_signs_for_huge_commands_and_any_thrust_scale() {
    let layout = pairs14(None);
    let geometry = Geometry::from_layout(&layout).unwrap();
    let n = geometry.n_thrusters();
    let mut available = [true; 14];
    available[5] = false;
    let mut failures = 0;
    for u_max in [1e-6, 10.0, 1e6] {
        let settings = TmfSettings {
            u_max,
            ..TmfSettings::default()
        };
        let reference = Reference::new(&layout, &geometry, &settings);
        let ctx = AllocContext::new(&geometry, &settings);
        let tolerance = 1e-9 * u_max * n as f64;
        for method in METHODS {
            let mut allocator = build(method, &ctx).unwrap();
            let mut out = Allocation::new(n);
            let mut rhs = DVector::zeros(geometry.n_axes());
            for (case, direction) in outside_commands(6, 95).iter().enumerate() {
                for exponent in [2, 8, 13, 20, 100, 200, 300] {
                    let size = (u_max * 10f64.powi(exponent)).clamp(1e3, 1e300);
                    let command = direction / direction.amax() * size;
                    geometry.command_to_allocation(&command, &mut rhs);
                    let mask = if case % 2 == 0 {
                        &[true; 14]
                    } else {
                        &available
                    };
                    allocator.allocate(&rhs, mask, &mut out);
                    let applied = reference.applied(&out.u);
                    let worst = (0..6)
                        .map(|axis| sign_violation(command[axis], applied[axis]))
                        .fold(0.0, f64::max);
                    let in_box = out.u.iter().all(|&u| (0.0..=u_max).contains(&u));
                    let in_dead_zone = out.u.iter().any(|&u| u > 0.0 && u < ctx.u_dead);
                    let expected_status = if method == Method::Qp {
                        matches!(out.status, AllocStatus::Ok | AllocStatus::DeadZoneCorrected)
                    } else {
                        out.status == AllocStatus::OutsideEnvelope
                    };
                    if worst > tolerance || !in_box || in_dead_zone || !expected_status {
                        failures += 1;
                        eprintln!(
                            "u_max {u_max:e} {method} case {case} |T| {size:e}: status {:?}, \
                             violation {worst:e}, in box {in_box}, dead zone {in_dead_zone}",
                            out.status
                        );
                    }
                }
            }
        }
    }
    assert_eq!(failures, 0);
}
