//! The redundancy level I_r (section 3.3.5) on layouts beyond the thesis' ones, against closed
//! forms: a minimal layout (m + 1 thrusters with one positive null vector) loses form-closure
//! with any thruster, and the same layout with every thruster mounted c times loses it exactly
//! when all c copies of one thruster fail. So with c copies I_r = (c - 1) + (1 - (m + 1) /
//! C(c (m + 1), c)).

use indicatif::ProgressBar;
use tmf::analysis::{self, AnalysisOptions, LpBackend};
use tmf::config::{Layout, ThrusterSpec};
use tmf::Geometry;

/// Six independent columns and their negated positive combination: the minimal 6-D layout.
fn minimal_columns() -> Vec<[f64; 6]> {
    let basis: [[f64; 6]; 6] = [
        [1.0, 0.2, -0.3, 0.1, 0.0, 0.4],
        [-0.2, 1.0, 0.5, 0.0, 0.3, -0.1],
        [0.3, -0.4, 1.0, 0.2, -0.2, 0.0],
        [0.0, 0.1, 0.2, 1.0, 0.4, -0.3],
        [0.4, 0.0, -0.1, -0.3, 1.0, 0.2],
        [-0.1, 0.3, 0.0, 0.2, -0.4, 1.0],
    ];
    let weights = [0.5, 0.8, 0.3, 1.0, 0.6, 0.7];
    let mut last = [0.0; 6];
    for (column, w) in basis.iter().zip(weights) {
        for (sum, value) in last.iter_mut().zip(column) {
            *sum -= w * value;
        }
    }
    let mut columns = basis.to_vec();
    columns.push(last);
    columns
}

fn copies_layout(copies: usize) -> Layout {
    let thrusters = (0..copies)
        .flat_map(|copy| {
            minimal_columns()
                .into_iter()
                .enumerate()
                .map(move |(i, column)| ThrusterSpec {
                    name: format!("T{i}_{copy}"),
                    position: None,
                    direction: None,
                    azimuth_deg: None,
                    elevation_deg: None,
                    column: Some(column),
                })
        })
        .collect();
    Layout {
        name: format!("minimal_x{copies}"),
        description: String::new(),
        axes: None,
        center_of_mass: None,
        frame: None,
        thrusters,
    }
}

fn binomial(n: usize, k: usize) -> f64 {
    (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
}

fn redundancy(copies: usize, backend: LpBackend) -> analysis::Redundancy {
    let geometry = Geometry::from_layout(&copies_layout(copies)).unwrap();
    let options = AnalysisOptions {
        samples: 2,
        exact: false,
        backend,
        ..AnalysisOptions::default()
    };
    analysis::analyze(&geometry, &options, &ProgressBar::hidden())
        .unwrap()
        .redundancy
        .unwrap()
}

#[test]
fn repeated_minimal_layouts_have_the_closed_form_redundancy() {
    // Clarabel (the reference backend) on the smaller enumerations only: it is slow in debug
    // builds.
    for (backend, most_copies) in [(LpBackend::Simplex, 3), (LpBackend::Clarabel, 2)] {
        let single = redundancy(1, backend);
        assert_eq!(
            (
                single.tolerated_failures,
                single.failing_combinations,
                single.combinations
            ),
            (0, 7, 7),
            "{backend}"
        );
        assert_eq!(single.level, 0.0);
        for copies in 2..=most_copies {
            let r = redundancy(copies, backend);
            let total = binomial(7 * copies, copies);
            assert_eq!(r.tolerated_failures, copies - 1, "{backend} x{copies}");
            assert_eq!(r.failing_combinations, 7, "{backend} x{copies}");
            assert_eq!(r.combinations as f64, total, "{backend} x{copies}");
            let expected = (copies - 1) as f64 + (total - 7.0) / total;
            assert!(
                (r.level - expected).abs() < 1e-12,
                "{} vs {expected}",
                r.level
            );
        }
    }
}

/// Scales every thruster position of a layout by `factor` (torque rows of `B` times `factor`).
fn scaled_positions(mut layout: Layout, factor: f64) -> Layout {
    for thruster in &mut layout.thrusters {
        if let Some(position) = &mut thruster.position {
            position.iter_mut().for_each(|v| *v *= factor);
        }
    }
    layout
}

#[test]
fn redundancy_does_not_depend_on_the_length_unit_of_the_arms() {
    // Two random 14-thruster layouts whose closure margins after single failures are small
    // (I_c down to 8.7e-5). Scaling the positions scales the torque rows of B u = 0, which
    // changes neither form-closure nor I_r. HiGHS (LP 3.6 per failure, rows scaled to unit
    // norm, tests/data/closure_margin14*.json's descriptions) gives I_r = 9/14 and 13/14 at
    // every scale; with arms of 1e4 m and more the enumeration reported 8/14 .. 0 and 12/14 ..
    // 10/14 before the closure LPs ran on the row-equilibrated matrix.
    for (file, kept_single_failures) in [("closure_margin14a", 9.0), ("closure_margin14b", 13.0)] {
        let path = format!("{}/tests/data/{file}.json", env!("CARGO_MANIFEST_DIR"));
        let layout = Layout::load(&path).unwrap();
        for factor in [1.0, 1e4, 1e5, 1e6] {
            let geometry =
                Geometry::from_layout(&scaled_positions(layout.clone(), factor)).unwrap();
            let options = AnalysisOptions {
                samples: 2,
                exact: false,
                ..AnalysisOptions::default()
            };
            let report = analysis::analyze(&geometry, &options, &ProgressBar::hidden()).unwrap();
            let r = report
                .redundancy
                .expect("the intact layouts have form-closure");
            assert_eq!(
                (r.tolerated_failures, r.combinations),
                (0, 14),
                "{file} x{factor}"
            );
            assert!(
                (r.level - kept_single_failures / 14.0).abs() < 1e-12,
                "{file} x{factor}: I_r = {} instead of {kept_single_failures}/14",
                r.level
            );
            assert!(report.closure.positively_spanning, "{file} x{factor}");
        }
    }
}
