//! The chapter-3 layouts (`cube8`, `cube8b`, `pyth12`, `cube16`, `cube16b`, `cube24`, `cube24b`)
//! against the mapping matrices the thesis prints in section 3.5, to their two decimals.
//!
//! The JSON files give positions and azimuth/elevation angles (eq. 2.1); `B` follows from
//! eqs. 2.1-2.3 in `config`/`geometry`. `cube8b` uses gamma_1 = -9.9 deg instead of the -15.5 deg
//! the text states (see its description): only -9.9 deg reproduces the printed matrix.

use tmf::config::BUILTIN_NAMES;
use tmf::Geometry;

/// B_8Thr,1 as printed in thesis section 3.5 (rows Fx, Fy, Fz, Tx, Ty, Tz).
const B_8THR_1: [[f64; 8]; 6] = [
    [-0.80, -0.80, 0.80, 0.80, -0.80, -0.80, 0.80, 0.80],
    [-0.53, 0.53, 0.53, -0.53, -0.53, 0.53, 0.53, -0.53],
    [-0.27, -0.27, -0.27, -0.27, 0.27, 0.27, 0.27, 0.27],
    [0.27, -0.27, -0.27, 0.27, -0.27, 0.27, 0.27, -0.27],
    [-0.53, -0.53, 0.53, 0.53, 0.53, 0.53, -0.53, -0.53],
    [0.27, -0.27, 0.27, -0.27, 0.27, -0.27, 0.27, -0.27],
];

/// B_8Thr,2 as printed in thesis section 3.5 (rows Fx, Fy, Fz, Tx, Ty, Tz).
const B_8THR_2: [[f64; 8]; 6] = [
    [-0.86, -0.86, 0.86, 0.86, -0.86, -0.86, 0.86, 0.86],
    [-0.47, 0.47, 0.47, -0.47, -0.47, 0.47, 0.47, -0.47],
    [-0.17, -0.17, -0.17, -0.17, 0.17, 0.17, 0.17, 0.17],
    [0.30, -0.30, -0.30, 0.30, -0.30, 0.30, 0.30, -0.30],
    [-0.69, -0.69, 0.69, 0.69, 0.69, 0.69, -0.69, -0.69],
    [0.39, -0.39, 0.39, -0.39, 0.39, -0.39, 0.39, -0.39],
];

/// B_12Thr,3 as printed in thesis section 3.5 (rows Fx, Fy, Fz, Tx, Ty, Tz).
const B_12THR_3: [[f64; 12]; 6] = [
    [
        0.0, 0.0, 0.53, 0.53, 0.85, -0.85, 0.0, 0.0, -0.53, -0.53, -0.85, 0.85,
    ],
    [
        0.85, -0.85, 0.0, 0.0, 0.53, 0.53, -0.85, 0.85, 0.0, 0.0, -0.53, -0.53,
    ],
    [
        0.53, 0.53, 0.85, -0.85, 0.0, 0.0, -0.53, -0.53, -0.85, 0.85, 0.0, 0.0,
    ],
    [
        0.0, 0.0, 0.85, 0.85, -0.53, 0.53, 0.0, 0.0, -0.85, -0.85, 0.53, -0.53,
    ],
    [
        -0.53, 0.53, 0.0, 0.0, 0.85, 0.85, 0.53, -0.53, 0.0, 0.0, -0.85, -0.85,
    ],
    [
        0.85, 0.85, -0.53, 0.53, 0.0, 0.0, -0.85, -0.85, 0.53, -0.53, 0.0, 0.0,
    ],
];

/// B_16Thr,4 as printed in thesis section 3.5 (rows Fx, Fy, Fz, Tx, Ty, Tz).
const B_16THR_4: [[f64; 16]; 6] = [
    [
        -0.71, -0.71, 0.71, 0.71, -0.71, -0.71, 0.71, 0.71, -0.71, -0.71, 0.71, 0.71, -0.71, -0.71,
        0.71, 0.71,
    ],
    [
        0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -0.71, 0.71, 0.71, -0.71, -0.71, 0.71, 0.71, -0.71,
    ],
    [
        -0.71, -0.71, -0.71, -0.71, 0.71, 0.71, 0.71, 0.71, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    ],
    [
        -0.71, 0.71, 0.71, -0.71, 0.71, -0.71, -0.71, 0.71, 0.71, -0.71, -0.71, 0.71, -0.71, 0.71,
        0.71, -0.71,
    ],
    [
        0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -0.71, -0.71, 0.71, 0.71, 0.71, 0.71, -0.71, -0.71,
    ],
    [
        0.71, -0.71, 0.71, -0.71, 0.71, -0.71, 0.71, -0.71, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    ],
];

/// B_16Thr,5 as printed in thesis section 3.5 (rows Fx, Fy, Fz, Tx, Ty, Tz).
const B_16THR_5: [[f64; 16]; 6] = [
    [
        -0.92, -0.92, 0.92, 0.92, -0.92, -0.92, 0.92, 0.92, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    ],
    [
        -0.38, 0.38, 0.38, -0.38, -0.38, 0.38, 0.38, -0.38, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    ],
    [
        0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -1.0, -1.0, -1.0, -1.0, 1.0, 1.0, 1.0, 1.0,
    ],
    [
        0.38, -0.38, -0.38, 0.38, -0.38, 0.38, 0.38, -0.38, -1.0, 1.0, 1.0, -1.0, 1.0, -1.0, -1.0,
        1.0,
    ],
    [
        -0.92, -0.92, 0.92, 0.92, 0.92, 0.92, -0.92, -0.92, 1.0, 1.0, -1.0, -1.0, -1.0, -1.0, 1.0,
        1.0,
    ],
    [
        0.54, -0.54, 0.54, -0.54, 0.54, -0.54, 0.54, -0.54, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    ],
];

/// B_24Thr,7 as printed in thesis section 3.5 (rows Fx, Fy, Fz, Tx, Ty, Tz).
const B_24THR_7: [[f64; 24]; 6] = [
    [
        -0.92, -0.92, 0.92, 0.92, -0.92, -0.92, 0.92, 0.92, -0.50, -0.50, 0.50, 0.50, -0.50, -0.50,
        0.50, 0.50, -0.38, -0.38, 0.38, 0.38, -0.38, -0.38, 0.38, 0.38,
    ],
    [
        -0.38, 0.38, 0.38, -0.38, -0.38, 0.38, 0.38, -0.38, -0.50, 0.50, 0.50, -0.50, -0.50, 0.50,
        0.50, -0.50, -0.92, 0.92, 0.92, -0.92, -0.92, 0.92, 0.92, -0.92,
    ],
    [
        0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -0.71, -0.71, -0.71, -0.71, 0.71, 0.71, 0.71, 0.71,
        0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    ],
    [
        0.38, -0.38, -0.38, 0.38, -0.38, 0.38, 0.38, -0.38, -0.21, 0.21, 0.21, -0.21, 0.21, -0.21,
        -0.21, 0.21, 0.92, -0.92, -0.92, 0.92, -0.92, 0.92, 0.92, -0.92,
    ],
    [
        -0.92, -0.92, 0.92, 0.92, 0.92, 0.92, -0.92, -0.92, 0.21, 0.21, -0.21, -0.21, -0.21, -0.21,
        0.21, 0.21, -0.38, -0.38, 0.38, 0.38, 0.38, 0.38, -0.38, -0.38,
    ],
    [
        0.54, -0.54, 0.54, -0.54, 0.54, -0.54, 0.54, -0.54, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
        -0.54, 0.54, -0.54, 0.54, -0.54, 0.54, -0.54, 0.54,
    ],
];

/// Half a unit of the printed second decimal.
const PRINT_TOLERANCE: f64 = 0.005 + 1e-12;

fn assert_matches_printed<const N: usize>(name: &str, printed: &[[f64; N]; 6]) {
    let geometry = Geometry::load(name).unwrap_or_else(|e| panic!("{name}: {e}"));
    assert_eq!(geometry.b_full.shape(), (6, N), "{name}: shape");
    for (row, printed_row) in printed.iter().enumerate() {
        for (col, &expected) in printed_row.iter().enumerate() {
            let actual = geometry.b_full[(row, col)];
            assert!(
                (actual - expected).abs() <= PRINT_TOLERANCE,
                "{name}: B[{row}][{col}] (row {}, thruster {}) = {actual:.4}, thesis prints {expected:.2}",
                tmf::config::WRENCH_AXES[row],
                col + 1
            );
        }
    }
}

#[test]
fn cube8_is_b_8thr_1() {
    assert_matches_printed("cube8", &B_8THR_1);
}

#[test]
fn cube8b_is_b_8thr_2() {
    assert_matches_printed("cube8b", &B_8THR_2);
}

#[test]
fn cube8b_with_the_stated_elevation_would_not_match() {
    // The text's gamma_1 = -15.5 deg gives Fz = -sin(15.5 deg) = -0.267 in column 1, the printed
    // matrix has -0.17: the documented typo is real, not a transcription slip of ours.
    let stated_fz = -(15.5_f64.to_radians().sin());
    assert!((stated_fz - B_8THR_2[2][0]).abs() > 0.09);
}

#[test]
fn pyth12_is_b_12thr_3() {
    assert_matches_printed("pyth12", &B_12THR_3);
}

#[test]
fn cube16_is_b_16thr_4() {
    assert_matches_printed("cube16", &B_16THR_4);
}

#[test]
fn cube16b_is_b_16thr_5() {
    assert_matches_printed("cube16b", &B_16THR_5);
}

#[test]
fn cube24b_is_b_24thr_7() {
    assert_matches_printed("cube24b", &B_24THR_7);
}

#[test]
fn cube24_is_ref24_with_d_one_metre() {
    // Section 3.5.4: B_24Thr,6 is the reference matrix of section 2.5.2 with d = 1 m instead of
    // 0.5 m: same forces, torques doubled, same thruster order.
    let cube = Geometry::load("cube24").unwrap();
    let reference = Geometry::load("ref24").unwrap();
    assert_eq!(cube.b_full.shape(), (6, 24));
    for col in 0..24 {
        for row in 0..6 {
            let scale = if row < 3 { 1.0 } else { 2.0 };
            let expected = scale * reference.b_full[(row, col)];
            assert!(
                (cube.b_full[(row, col)] - expected).abs() < 1e-12,
                "cube24 B[{row}][{col}] = {}, ref24 scaled gives {expected}",
                cube.b_full[(row, col)]
            );
        }
    }
}

#[test]
fn chapter3_layouts_are_builtin_and_symmetric() {
    // Mirror-symmetric layouts have all-ones in the null space (section 3.3.2), which also
    // gives I_c = 1.
    for name in [
        "cube8", "cube8b", "pyth12", "cube16", "cube16b", "cube24", "cube24b",
    ] {
        assert!(
            BUILTIN_NAMES.contains(&name),
            "{name} is not listed as built-in"
        );
        let geometry = Geometry::load(name).unwrap();
        let row_sums = geometry.b_full.column_sum();
        assert!(row_sums.amax() < 1e-12, "{name}: B 1 = {row_sums}");
    }
}
