//! Hand-built body-frame geometry for the integration tests: the allocation columns
//! `[d; (r - c) x d]` of a layout, computed here from its positions, directions and frame, not by
//! the code under test.

use tmf::config::Layout;

pub type Vec3 = [f64; 3];

pub fn cross(a: Vec3, b: Vec3) -> Vec3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

pub fn rotate(r: &[[f64; 3]; 3], v: Vec3) -> Vec3 {
    [0, 1, 2].map(|i| (0..3).map(|j| r[i][j] * v[j]).sum())
}

/// Rotation by `angle` about the unit vector along `axis` (Rodrigues).
pub fn rotation(axis: Vec3, angle: f64) -> [[f64; 3]; 3] {
    let norm = axis.iter().map(|v| v * v).sum::<f64>().sqrt();
    let k = axis.map(|v| v / norm);
    let (s, c) = angle.sin_cos();
    let mut r = [[0.0; 3]; 3];
    for (i, row) in r.iter_mut().enumerate() {
        for (j, value) in row.iter_mut().enumerate() {
            let skew = match (i, j) {
                (0, 1) => -k[2],
                (0, 2) => k[1],
                (1, 0) => k[2],
                (1, 2) => -k[0],
                (2, 0) => -k[1],
                (2, 1) => k[0],
                _ => 0.0,
            };
            let identity = if i == j { 1.0 } else { 0.0 };
            *value = c * identity + s * skew + (1.0 - c) * k[i] * k[j];
        }
    }
    r
}

/// Body-frame wrench columns about `com`, from the layout's positions and directions.
pub fn body_columns(layout: &Layout) -> Vec<[f64; 6]> {
    let frame = layout.frame.clone().unwrap();
    let com = layout.center_of_mass.unwrap();
    layout
        .thrusters
        .iter()
        .map(|t| {
            let (r, d) = (t.position.unwrap(), t.direction.unwrap());
            let offset = [0, 1, 2].map(|k| r[k] - frame.body_origin[k]);
            let r_body = rotate(&frame.rotation, offset);
            let d_body = rotate(&frame.rotation, d);
            let arm = [0, 1, 2].map(|k| r_body[k] - com[k]);
            let torque = cross(arm, d_body);
            [
                d_body[0], d_body[1], d_body[2], torque[0], torque[1], torque[2],
            ]
        })
        .collect()
}
