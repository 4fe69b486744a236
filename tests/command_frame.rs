//! The allocation matrix is built in the command frame: body-frame components as the controller
//! commands them, torques about the centre of mass (issue 9, items 1 and 3).
//!
//! Reference: the body-frame columns `[R d_i; (R (r_i - p) - c) x R d_i]` computed here by hand
//! from each thruster's geometry-frame position `r_i` and direction `d_i`, the frame rotation
//! `R = R_G^B`, the body origin `p` seen from G and the centre of mass `c` (eq. 2.4 and the
//! moment shift), independently of `tmf::geometry`.

mod body_frame;

use body_frame::{body_columns, rotation, Vec3};
use nalgebra::DVector;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use tmf::alloc::{build, AllocContext, Allocation, Method};
use tmf::config::{FrameSpec, Layout};
use tmf::{Geometry, TmfSettings};

/// ref24's thrusters in a geometry frame rotated by 20 degrees and offset against the body
/// frame, controlling `axes`, with the centre of mass `com`.
fn rotated_ref24(axes: &[&str], com: Vec3) -> Layout {
    let mut layout = Layout::builtin("ref24").unwrap();
    layout.name = "ref24_rotated".into();
    layout.axes = Some(axes.iter().map(|a| a.to_string()).collect());
    layout.center_of_mass = Some(com);
    layout.frame = Some(FrameSpec {
        rotation: rotation([1.0, 2.0, 3.0], 20f64.to_radians()),
        body_origin: [0.12, -0.07, 0.05],
    });
    layout
}

/// Small dead zone so that the continuous assignment reaches the modulator unchanged.
fn settings() -> TmfSettings {
    TmfSettings {
        t_mib: 1e-5,
        ..TmfSettings::default()
    }
}

/// Allocates body-frame commands with every `method`; the delivered wrench, from the columns
/// built in the test, must equal every commanded component.
fn assert_commanded_components_delivered(layout: &Layout, methods: &[Method], scale: f64) {
    let geometry = Geometry::from_layout(layout).unwrap();
    let columns = body_columns(layout);
    let axes = geometry.axes.clone();
    let ctx = AllocContext::new(&geometry, &settings());
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for &method in methods {
        let mut allocator = build(method, &ctx).unwrap();
        let mut out = Allocation::new(columns.len());
        let mut rhs = DVector::zeros(axes.len());
        for case in 0..50 {
            let command = tmf::Wrench::from_fn(|_, _| rng.gen_range(-scale..scale));
            geometry.command_to_allocation(&command, &mut rhs);
            allocator.allocate(&rhs, &[true; 24], &mut out);
            for &axis in &axes {
                let delivered: f64 = columns
                    .iter()
                    .zip(&out.u)
                    .map(|(column, u)| column[axis] * u)
                    .sum();
                assert!(
                    (delivered - command[axis]).abs() < 1e-9,
                    "{method} case {case}: axis {axis} commanded {} delivered {delivered} ({:?})",
                    command[axis],
                    out.status
                );
            }
        }
    }
}

#[test]
fn torque_only_layout_delivers_the_torque_about_an_offset_centre_of_mass() {
    let layout = rotated_ref24(&["Tx", "Ty", "Tz"], [0.1, -0.05, 0.2]);
    let methods = [
        Method::Ipi,
        Method::Lp,
        Method::Milp,
        Method::ThrForceMapping,
    ];
    assert_commanded_components_delivered(&layout, &methods, 2.0);
}

#[test]
fn partial_axes_of_a_rotated_frame_are_body_frame_components() {
    let layout = rotated_ref24(&["Fx", "Fy", "Tz"], [0.0, 0.0, 0.0]);
    let methods = [Method::Ipi, Method::Lp, Method::Milp];
    assert_commanded_components_delivered(&layout, &methods, 3.0);
}

#[test]
fn all_axes_of_a_rotated_frame_with_offset_centre_of_mass() {
    let layout = rotated_ref24(&["Fx", "Fy", "Fz", "Tx", "Ty", "Tz"], [0.03, 0.2, -0.1]);
    let methods = [Method::Ipi, Method::Lp, Method::LpCounter, Method::Milp];
    assert_commanded_components_delivered(&layout, &methods, 3.0);
}

#[test]
fn geometry_matrix_equals_the_hand_built_columns_and_follows_the_centre_of_mass() {
    let layout = rotated_ref24(&["Fx", "Fy", "Fz", "Tx", "Ty", "Tz"], [0.03, 0.2, -0.1]);
    let mut geometry = Geometry::from_layout(&layout).unwrap();
    let check = |geometry: &Geometry, layout: &Layout| {
        for (col, column) in body_columns(layout).iter().enumerate() {
            for (row, expected) in column.iter().enumerate() {
                let actual = geometry.b_body[(row, col)];
                assert!((actual - expected).abs() < 1e-12, "[{row}][{col}] {actual}");
                assert_eq!(geometry.b[(row, col)], actual);
            }
        }
    };
    check(&geometry, &layout);
    let mut moved = layout.clone();
    moved.center_of_mass = Some([-0.2, 0.05, 0.3]);
    geometry.set_center_of_mass([-0.2, 0.05, 0.3]);
    check(&geometry, &moved);
    geometry.set_center_of_mass([0.03, 0.2, -0.1]);
    check(&geometry, &layout);
}
