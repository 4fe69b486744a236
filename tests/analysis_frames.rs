//! Chapter-3 measures of layouts whose geometry frame is rotated and offset against the body
//! frame, with a centre of mass away from the body origin: every measure describes the same
//! matrix, the command-frame `B` the allocators solve with (body axes, torques about the centre
//! of mass).
//!
//! Reference: the body-frame columns `[R d_i; (R (r_i - p) - c) x R d_i]` built by hand in
//! `body_frame` from the layout's positions and directions (not by `tmf::geometry`), and
//! eq. 3.10 in closed form: over `0 <= u <= u_max` the largest value of row k of `B u` is
//! `u_max` times the sum of its positive entries, the smallest `u_max` times the sum of its
//! negative ones.

mod body_frame;

use body_frame::{body_columns, rotation};
use indicatif::ProgressBar;
use tmf::analysis::{self, AnalysisOptions};
use tmf::config::{FrameSpec, Layout};
use tmf::Geometry;

/// ref24 in a geometry frame turned by 35 degrees and offset by 0.3 m, centre of mass 0.2 m
/// off the body origin.
fn offset_ref24() -> Layout {
    let mut layout = Layout::builtin("ref24").unwrap();
    layout.name = "ref24_offset".into();
    layout.center_of_mass = Some([0.2, -0.1, 0.15]);
    layout.frame = Some(FrameSpec {
        rotation: rotation([1.0, -2.0, 0.5], 35f64.to_radians()),
        body_origin: [0.3, 0.1, -0.2],
    });
    layout
}

fn options() -> AnalysisOptions {
    AnalysisOptions {
        u_max: 4.0,
        samples: 50,
        redundancy: false,
        exact: false,
        ..AnalysisOptions::default()
    }
}

#[test]
fn wrench_bounds_are_taken_in_the_command_frame() {
    // Found by an outside audit: I_b was computed on the geometry-frame matrix (torques about
    // the G origin) while I_d, I_f, I_c and I_m used the body-frame matrix about the centre of
    // mass, so a rotated or offset layout reported bounds of another envelope.
    let layout = offset_ref24();
    let geometry = Geometry::from_layout(&layout).unwrap();
    let options = options();
    let report = analysis::analyze(&geometry, &options, &ProgressBar::hidden()).unwrap();
    let columns = body_columns(&layout);
    for axis in 0..6 {
        let positive: f64 = columns.iter().map(|c| c[axis].max(0.0)).sum();
        let negative: f64 = columns.iter().map(|c| c[axis].min(0.0)).sum();
        let (max, min) = (options.u_max * positive, options.u_max * negative);
        assert!(
            (report.bounds.max[axis] - max).abs() < 1e-9 * max.abs().max(1.0),
            "I_b_Tmax[{axis}] = {}, body frame gives {max}",
            report.bounds.max[axis]
        );
        assert!(
            (report.bounds.min[axis] - min).abs() < 1e-9 * min.abs().max(1.0),
            "I_b_Tmin[{axis}] = {}, body frame gives {min}",
            report.bounds.min[axis]
        );
    }
    // The frame matters here: the geometry-frame bound of Fx differs from the body-frame one.
    let geometry_fx: f64 = (0..24).map(|j| geometry.b_full[(0, j)].max(0.0)).sum();
    assert!((options.u_max * geometry_fx - report.bounds.max[0]).abs() > 0.1);
}
