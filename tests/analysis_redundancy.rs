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
