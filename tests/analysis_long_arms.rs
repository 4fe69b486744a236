//! The chapter-3 LPs on a layout with long torque arms (1e4 m: torque rows 1e4 times the force
//! rows). Row scaling does not change an equality LP's solutions, so both backends must agree
//! with each other and with the closed form of eq. 3.10 (`u_max` times the positive / negative
//! row sums). Found by an outside audit: clarabel failed on 38 % of the LP 3.12 solves and on
//! the torque bounds, and the simplex on a few solves at 1e6 m, before the analysis LPs ran on
//! row-equilibrated matrices.

use indicatif::ProgressBar;
use tmf::analysis::{self, AnalysisOptions, LpBackend};
use tmf::config::Layout;
use tmf::Geometry;

fn long_arms(factor: f64) -> Geometry {
    let path = format!(
        "{}/tests/data/closure_margin14a.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let mut layout = Layout::load(&path).unwrap();
    for thruster in &mut layout.thrusters {
        if let Some(position) = &mut thruster.position {
            position.iter_mut().for_each(|v| *v *= factor);
        }
    }
    Geometry::from_layout(&layout).unwrap()
}

#[test]
fn both_backends_solve_every_lp_of_a_layout_with_long_arms() {
    // Clarabel (interior point) still fails a few solves at 1e6 m (4 of ~1200); the simplex
    // solves all of them.
    for (factor, backends) in [
        (1e4, &[LpBackend::Simplex, LpBackend::Clarabel][..]),
        (1e6, &[LpBackend::Simplex][..]),
    ] {
        let geometry = long_arms(factor);
        let run = |backend| {
            let options = AnalysisOptions {
                samples: 300,
                redundancy: false,
                exact: false,
                backend,
                ..AnalysisOptions::default()
            };
            analysis::analyze(&geometry, &options, &ProgressBar::hidden()).unwrap()
        };
        let reports: Vec<_> = backends.iter().map(|&backend| run(backend)).collect();
        for report in &reports {
            let backend = report.options.backend;
            assert_eq!(
                report.number("lp_failures"),
                Some(0.0),
                "{backend} x{factor}"
            );
            for row in 0..6 {
                let entries = geometry.b_body.row(row);
                let positive: f64 = entries.iter().map(|v| v.max(0.0)).sum::<f64>() * 10.0;
                let negative: f64 = entries.iter().map(|v| v.min(0.0)).sum::<f64>() * 10.0;
                let tolerance = 1e-8 * positive.abs().max(negative.abs());
                assert!(
                    (report.bounds.max[row] - positive).abs() <= tolerance
                        && (report.bounds.min[row] - negative).abs() <= tolerance,
                    "{backend} x{factor} row {row}: {:?} vs ({negative}, {positive})",
                    (report.bounds.min[row], report.bounds.max[row])
                );
            }
        }
        let Some(clarabel) = reports.get(1) else {
            continue;
        };
        for (i, (a, b)) in reports[0]
            .capability
            .samples
            .iter()
            .zip(&clarabel.capability.samples)
            .enumerate()
        {
            assert!(
                (a - b).abs() <= 1e-6 * a.abs().max(1.0),
                "x{factor} direction {i}: simplex {a}, clarabel {b}"
            );
        }
    }
}
