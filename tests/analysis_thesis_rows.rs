//! `tmf analyze --thesis` prints the thesis' row of Tables 3.3-3.5 beside a layout only when the
//! two describe the same thing: the built-in matrix of that name, analysed with the thesis'
//! settings (u_max = 10 N, unit weights, fuel radius u_max). Found by an outside audit: the
//! row was looked up by name alone, so a layout file named `cube8` with its centre of mass moved
//! (I_m 0.18) or `--u-max 1` (I_d,max 1.89) was printed above the thesis' 0.33 and 27.17.

use indicatif::ProgressBar;
use tmf::analysis::thesis::ThesisComparison;
use tmf::analysis::{self, report, AnalysisOptions};
use tmf::config::Layout;
use tmf::Geometry;

fn quick() -> AnalysisOptions {
    AnalysisOptions {
        samples: 2,
        redundancy: false,
        exact: false,
        ..AnalysisOptions::default()
    }
}

fn tables(geometry: &Geometry, options: &AnalysisOptions) -> (ThesisComparison, String) {
    let report = analysis::analyze(geometry, options, &ProgressBar::hidden()).unwrap();
    let text = report::tables(std::slice::from_ref(&report), true);
    (report.thesis, text)
}

#[test]
fn the_thesis_row_stands_only_beside_the_same_layout_and_settings() {
    // Table 3.3 prints I_d,max = 27.17 for B_8Thr,1.
    let builtin = Geometry::load("cube8").unwrap();
    let (comparison, text) = tables(&builtin, &quick());
    assert!(matches!(comparison, ThesisComparison::Comparable(row) if row.layout == "cube8"));
    assert!(text.contains("27.17"), "{text}");

    let mut moved = Layout::builtin("cube8").unwrap();
    moved.center_of_mass = Some([0.5, 0.5, 0.5]);
    let (comparison, text) = tables(&Geometry::from_layout(&moved).unwrap(), &quick());
    assert!(
        matches!(&comparison, ThesisComparison::Differs { reason, .. } if reason.contains("matrix")),
        "{comparison:?}"
    );
    assert!(
        !text.contains("27.17") && text.contains("not comparable"),
        "{text}"
    );

    for options in [
        AnalysisOptions {
            u_max: 1.0,
            ..quick()
        },
        AnalysisOptions {
            torque_weight: 3.0,
            ..quick()
        },
        AnalysisOptions {
            fuel_radius: Some(5.0),
            ..quick()
        },
    ] {
        let (comparison, text) = tables(&builtin, &options);
        assert!(
            matches!(&comparison, ThesisComparison::Differs { reason, .. } if reason.contains("thesis used")),
            "{comparison:?}"
        );
        assert!(!text.contains("27.17"), "{text}");
    }

    // A layout the thesis does not tabulate has no row at all.
    let (comparison, text) = tables(&Geometry::load("ref24").unwrap(), &quick());
    assert_eq!(comparison, ThesisComparison::NotTabulated);
    assert!(!text.contains("thesis"), "{text}");
}

#[test]
fn failed_lp_solves_are_reported_in_the_tables() {
    // Found by an outside audit: with clarabel on a layout with 1e4 m arms, 382 of 1000 LP 3.12
    // solves failed and the torque bounds of eq. 3.10 were n/a; the text tables printed I_d
    // over the other 618 samples without a word (only the JSON had `lp_failures`).
    let mut report = analysis::analyze(
        &Geometry::load("cube8").unwrap(),
        &quick(),
        &ProgressBar::hidden(),
    )
    .unwrap();
    let clean = report::tables(std::slice::from_ref(&report), false);
    assert!(!clean.contains("warning"), "{clean}");
    assert!(clean.contains("lp_failures"), "{clean}");
    report.capability.lp_failures = 3;
    report.bounds.lp_failures = 2;
    let text = report::tables(std::slice::from_ref(&report), false);
    assert!(
        text.contains("warning: cube8: 5 LP solve(s) failed numerically")
            && text.contains("I_d samples 3")
            && text.contains("wrench bounds 2"),
        "{text}"
    );
}

#[test]
fn two_layouts_of_one_name_get_their_own_plots() {
    // Found by an outside audit: `--layout cube8 --layout my/cube8.json` kept both in the JSON
    // (`cube8`, `cube8#2`) but wrote both sets of plots to cube8_*.png, the second over the
    // first. The distance histograms differ (cube8's centre of mass moved in the copy).
    let dir = std::env::temp_dir().join(format!("tmf-plot-names-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut moved = Layout::builtin("cube8").unwrap();
    moved.center_of_mass = Some([0.5, 0.5, 0.5]);
    let file = dir.join("cube8_moved.json");
    std::fs::write(&file, moved.to_json_pretty()).unwrap();
    let output = std::process::Command::new(env!("CARGO_BIN_EXE_tmf"))
        .args(["analyze", "--layout", "cube8", "--layout"])
        .arg(&file)
        .args(["--samples", "200", "--plot-step", "30", "--plot"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let first = std::fs::read(dir.join("cube8_distances.png")).unwrap();
    let second = std::fs::read(dir.join("cube8_2_distances.png")).unwrap();
    assert_ne!(first, second);
    std::fs::remove_dir_all(&dir).ok();
}
