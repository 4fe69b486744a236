//! Acceptance tests of the chapter-3 quality measures (`tmf::analysis`, `tmf analyze`).
//!
//! References:
//! - Tables 3.3-3.5 of the thesis (as printed, `analysis::thesis`): I_c, I_m, I_m,f, I_m,tau and
//!   I_r are deterministic and must match to the printed digits; the sampled averages and
//!   standard deviations must agree within 4 combined standard errors (ours, and the same again
//!   for the thesis' unknown sample) plus the print rounding;
//! - exact properties of the envelope zonotope (facet inradius, vertex circumradius, Shephard
//!   volume), which bound the sampled extremes and calibrate the Monte-Carlo volume;
//! - closed forms: eq. 3.10 as sums of positive/negative parts, the clean-force fuel of cube24
//!   (|F|_1, section 2.5.5), the clarabel backend for the simplex one.
//!
//! Where the thesis disagrees with this code beyond noise, the test states why (see
//! docs/analysis.md): pyth12's I_m,f / I_m,tau (printed "/"), the convex-hull I_v.

use indicatif::ProgressBar;
use std::sync::OnceLock;
use tmf::analysis::{self, thesis, AnalysisOptions, LayoutReport, LpBackend};
use tmf::{Geometry, Layout};

const LAYOUTS: [&str; 7] = [
    "cube8", "cube8b", "pyth12", "cube16", "cube16b", "cube24", "cube24b",
];
const SAMPLES: usize = 4000;
/// Standard errors allowed between two independent estimates.
const SIGMAS: f64 = 4.0;

fn options() -> AnalysisOptions {
    AnalysisOptions {
        samples: SAMPLES,
        seed: 2020,
        ..AnalysisOptions::default()
    }
}

fn run(name: &str, options: &AnalysisOptions) -> LayoutReport {
    let geometry = Geometry::load(name).unwrap();
    analysis::analyze(&geometry, options, &ProgressBar::hidden()).unwrap()
}

/// The seven thesis layouts, analysed once for all tests of this file.
fn reports() -> &'static [LayoutReport] {
    static REPORTS: OnceLock<Vec<LayoutReport>> = OnceLock::new();
    REPORTS.get_or_init(|| LAYOUTS.iter().map(|name| run(name, &options())).collect())
}

fn number(report: &LayoutReport, symbol: &str) -> f64 {
    report
        .number(symbol)
        .unwrap_or_else(|| panic!("{}: {symbol} missing", report.layout))
}

#[test]
fn deterministic_indices_match_tables_3_3_and_3_5() {
    for report in reports() {
        let row = thesis::row(&report.layout).unwrap();
        for symbol in ["I_c", "I_m", "I_m_f", "I_m_tau", "I_r"] {
            let printed = row.printed(symbol).unwrap();
            let ours = report.number(symbol);
            if report.layout == "pyth12" && symbol.starts_with("I_m_") {
                // The thesis prints "/" because its SVD returned a rotated U. B B^T = 4 I, so
                // the axes are left singular vectors too and each axis' singular value is 2:
                // I_m,f = I_m,tau = 2^3 (see docs/analysis.md).
                assert_eq!(printed, "/");
                assert!((ours.unwrap() - 8.0).abs() < 1e-9, "{symbol} = {ours:?}");
                continue;
            }
            let (expected, half) = (row.value(symbol).unwrap(), row.half_unit(symbol).unwrap());
            let ours = ours.unwrap_or_else(|| panic!("{}: {symbol} is n/a", report.layout));
            assert!(
                (ours - expected).abs() <= half + 1e-9,
                "{}: {symbol} = {ours}, thesis prints {printed}",
                report.layout
            );
        }
        assert!(report.closure.positively_spanning, "{}", report.layout);
        assert!(
            (report.closure.index - 1.0).abs() < 1e-7,
            "symmetric: I_c = 1"
        );
    }
}

#[test]
fn sampled_averages_and_deviations_match_tables_3_3_to_3_5() {
    for report in reports() {
        let row = thesis::row(&report.layout).unwrap();
        for family in ["I_d", "I_f1", "I_f2", "I_f3"] {
            for stat in ["avg", "std"] {
                let symbol = format!("{family}_{stat}");
                let ours = number(report, &symbol);
                let se = number(report, &format!("{symbol}_se"));
                let tolerance = SIGMAS * se * 2f64.sqrt() + row.half_unit(&symbol).unwrap();
                let expected = row.value(&symbol).unwrap();
                assert!(
                    (ours - expected).abs() <= tolerance,
                    "{}: {symbol} = {ours:.3} (se {se:.3}), thesis {expected} (tolerance {tolerance:.3})",
                    report.layout
                );
            }
        }
    }
}

#[test]
fn sampled_distance_extremes_lie_inside_the_exact_envelope() {
    for report in reports() {
        let row = thesis::row(&report.layout).unwrap();
        let inradius = report.exact.inradius.unwrap();
        let circumradius = report.exact.circumradius.unwrap();
        let (min, max) = (number(report, "I_d_min"), number(report, "I_d_max"));
        assert!(
            inradius <= min + 1e-6 && max <= circumradius + 1e-6,
            "{}",
            report.layout
        );
        // The thesis' extremes obey the same bounds: the layouts are the thesis' ones.
        let half = row.half_unit("I_d_min").unwrap();
        assert!(
            row.value("I_d_min").unwrap() >= inradius - half,
            "{}",
            report.layout
        );
        assert!(
            row.value("I_d_max").unwrap() <= circumradius + half,
            "{}",
            report.layout
        );
        let exact_fuel_min = report.exact_fuel_sphere_min.unwrap();
        assert!(number(report, "I_f1_min") >= exact_fuel_min - 1e-6);
        assert!(row.value("I_f1_min").unwrap() >= exact_fuel_min - half);
        // The weakest and strongest wrenches of eq. 3.14 have the extreme lengths.
        let length = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
        assert!((length(&report.capability.weakest_wrench) - min).abs() < 1e-6);
        assert!((length(&report.capability.strongest_wrench) - max).abs() < 1e-6);
    }
    // With the thesis' (larger) sample the minima come close to the exact inradius.
    let cube8 = &reports()[0];
    assert!((cube8.exact.inradius.unwrap() - 6.06).abs() < 0.005);
}

#[test]
fn monte_carlo_volume_matches_the_exact_zonotope_volume() {
    for report in reports() {
        let exact = report.exact.volume.unwrap();
        let (estimate, se) = (report.capability.volume, report.capability.volume_se);
        assert!(
            (estimate - exact).abs() <= SIGMAS * se,
            "{}: I_v = {estimate:.4e} +- {se:.2e}, exact {exact:.4e}",
            report.layout
        );
        // The thesis' convex hull of boundary samples lies inside the envelope: never larger.
        let row = thesis::row(&report.layout).unwrap();
        assert!(row.value("I_v").unwrap() <= exact + row.half_unit("I_v").unwrap());
    }
}

/// `r / max_i |part of b_i|`: a lower bound of the fuel of any clean force (rows 0..3) or
/// clean torque (rows 3..6) of length r, as `|T| <= sum u_i |T_i| <= max_i |T_i| sum u_i`.
fn clean_fuel_lower_bound(layout: &str, rows: std::ops::Range<usize>, radius: f64) -> f64 {
    let b = Geometry::load(layout).unwrap().b_full;
    let longest = b
        .column_iter()
        .map(|c| rows.clone().map(|r| c[r] * c[r]).sum::<f64>().sqrt())
        .fold(0.0, f64::max);
    radius / longest
}

#[test]
fn clean_fuel_extremes_agree_with_the_thesis() {
    // On the 3-D spheres, N = 4000 samples cover every direction within a few degrees. Near an
    // extreme the LP1 fuel is piecewise linear in the angle, so the k-th most extreme sample
    // sits about sqrt(k) times farther from the true extreme than the most extreme one: the
    // spread of the 30 most extreme samples bounds how far our extreme (and the thesis' one,
    // from at least as many samples) can be from the truth.
    const K: usize = 30;
    for report in reports() {
        let row = thesis::row(&report.layout).unwrap();
        for (family, index, rows) in [
            ("I_f2", &report.fuel_forces, 0..3),
            ("I_f3", &report.fuel_torques, 3..6),
        ] {
            let bound = clean_fuel_lower_bound(&report.layout, rows, 10.0);
            let index = index.as_ref().unwrap();
            let mut values: Vec<f64> = index
                .values
                .iter()
                .copied()
                .filter(|v| v.is_finite())
                .collect();
            values.sort_by(f64::total_cmp);
            assert!(
                values[0] >= bound - 1e-6,
                "{}: {family} below its bound",
                report.layout
            );
            let last = values.len() - 1;
            for (stat, spread) in [
                ("min", values[K] - values[0]),
                ("max", values[last] - values[last - K]),
            ] {
                let symbol = format!("{family}_{stat}");
                let (ours, expected) = (number(report, &symbol), row.value(&symbol).unwrap());
                if report.layout == "cube16b" && symbol == "I_f3_min" {
                    // Thesis typo: it prints 7.00, below the bound 10 / sqrt 2 = 7.07 that no
                    // clean torque of 10 N m can undercut (|tau_i| <= sqrt 2 for every thruster).
                    assert!(expected < bound - 0.05 && (bound - 7.07).abs() < 0.005);
                    assert!((ours - bound).abs() < spread + 1e-9, "{ours} vs {bound}");
                    continue;
                }
                let tolerance = spread + row.half_unit(&symbol).unwrap() + 1e-9;
                assert!(
                    (ours - expected).abs() <= tolerance,
                    "{}: {symbol} = {ours:.3}, thesis {expected} (tolerance {tolerance:.3})",
                    report.layout
                );
                if stat == "min" {
                    assert!(expected >= bound - row.half_unit(&symbol).unwrap());
                }
            }
        }
    }
}

#[test]
fn cube24_clean_force_fuel_is_the_one_norm() {
    // Section 2.5.5: each axis force of cube24 costs its magnitude (two thrusters whose torques
    // cancel), so LP1's fuel for a clean force is |F|_1: on the 10 N sphere between 10 and
    // 10 sqrt 3.
    let cube24 = &reports()[5];
    let f = cube24.fuel_forces.as_ref().unwrap().fuel.unwrap();
    assert!(
        f.min >= 10.0 - 1e-6 && f.max <= 10.0 * 3f64.sqrt() + 1e-6,
        "{f:?}"
    );
    // E|F|_1 on the sphere of radius r is 3 r E|y_1| = 3 r / 2.
    assert!((f.avg - 15.0).abs() < SIGMAS * f.avg_se, "{f:?}");
}

#[test]
fn fuel_outside_the_envelope_is_counted() {
    // Section 3.6: for B_8Thr,1/2 "up to two thirds of the sampled wrenches become infeasible";
    // the redundant layouts reach every wrench of radius u_max.
    for report in reports() {
        for index in [
            &report.fuel_sphere,
            &report.fuel_forces,
            &report.fuel_torques,
        ] {
            let index = index.as_ref().unwrap();
            let inside = index.fuel.map_or(0, |s| s.count);
            assert_eq!(inside + index.outside + index.lp_failures, SAMPLES);
            assert_eq!(index.lp_failures, 0);
        }
        let outside = report.fuel_sphere.as_ref().unwrap().outside as f64 / SAMPLES as f64;
        if report.layout.starts_with("cube8") {
            assert!(
                (0.5..0.75).contains(&outside),
                "{}: {outside}",
                report.layout
            );
        } else {
            assert_eq!(outside, 0.0, "{}", report.layout);
        }
    }
}

#[test]
fn wrench_bounds_are_sums_of_positive_and_negative_parts() {
    // Eq. 3.10 over the box 0 <= u <= u_max: max_k (B u) = u_max sum_j max(0, B_kj).
    for report in reports() {
        let geometry = Geometry::load(&report.layout).unwrap();
        for axis in 0..6 {
            let row = geometry.b_full.row(axis);
            let max: f64 = 10.0 * row.iter().map(|v| v.max(0.0)).sum::<f64>();
            let min: f64 = 10.0 * row.iter().map(|v| v.min(0.0)).sum::<f64>();
            assert!(
                (report.bounds.max[axis] - max).abs() < 1e-6,
                "{}",
                report.layout
            );
            assert!(
                (report.bounds.min[axis] - min).abs() < 1e-6,
                "{}",
                report.layout
            );
        }
    }
}

#[test]
fn simplex_and_clarabel_agree_sample_by_sample() {
    let base = AnalysisOptions {
        samples: 200,
        redundancy: false,
        exact: false,
        ..options()
    };
    let simplex = run("cube16b", &base);
    let clarabel = run(
        "cube16b",
        &AnalysisOptions {
            backend: LpBackend::Clarabel,
            ..base
        },
    );
    let pairs = simplex
        .capability
        .samples
        .iter()
        .zip(&clarabel.capability.samples);
    for (s, c) in pairs {
        assert!((s - c).abs() < 1e-5 * s.abs().max(1.0), "I_d: {s} vs {c}");
    }
    let (s, c) = (simplex.fuel_sphere.unwrap(), clarabel.fuel_sphere.unwrap());
    for (s, c) in s.values.iter().zip(&c.values) {
        assert!((s - c).abs() < 1e-5 * s.abs().max(1.0), "I_f1: {s} vs {c}");
    }
    assert_eq!(simplex.closure.index, 1.0);
    assert!((clarabel.closure.index - 1.0).abs() < 1e-6);
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let options = AnalysisOptions {
        samples: 300,
        ..options()
    };
    let on_threads = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| run("cube8b", &options))
    };
    let (one, three) = (on_threads(1), on_threads(3));
    for ((key, a), (_, b)) in one.entries().iter().zip(three.entries().iter()) {
        assert_eq!(a, b, "{key}");
    }
    // Per-sample values bit for bit (NaN marks wrenches outside the envelope).
    let bits = |r: &LayoutReport| -> Vec<u64> {
        let fuel = [&r.fuel_sphere, &r.fuel_forces, &r.fuel_torques];
        let fuel_values = fuel
            .into_iter()
            .flat_map(|f| f.as_ref().unwrap().values.clone());
        r.capability
            .samples
            .iter()
            .copied()
            .chain(fuel_values)
            .map(f64::to_bits)
            .collect()
    };
    assert_eq!(bits(&one), bits(&three));
}

#[test]
fn torque_weighting_rescales_the_distance_measure() {
    // Section 3.3.3: weighting the torques by 1/2 measures cube24 (d = 1 m) exactly like ref24
    // (d = 0.5 m, torques halved) without weights; the same seed gives the same directions.
    let options = AnalysisOptions {
        samples: 300,
        redundancy: false,
        ..options()
    };
    let weighted = run(
        "cube24",
        &AnalysisOptions {
            torque_weight: 0.5,
            ..options.clone()
        },
    );
    let reference = run("ref24", &options);
    for (w, r) in weighted
        .capability
        .samples
        .iter()
        .zip(&reference.capability.samples)
    {
        assert!((w - r).abs() < 1e-6, "{w} vs {r}");
    }
    for (w, r) in [
        (weighted.exact.inradius, reference.exact.inradius),
        (weighted.exact.volume, reference.exact.volume),
        (weighted.exact.circumradius, reference.exact.circumradius),
    ] {
        let (w, r) = (w.unwrap(), r.unwrap());
        assert!((w - r).abs() < 1e-6 * r.max(1.0), "{w} vs {r}");
    }
    // The physical wrench of eq. 3.14 has cube24's torques: twice ref24's.
    let (wt, rt) = (
        &weighted.capability.weakest_wrench,
        &reference.capability.weakest_wrench,
    );
    assert!((wt[3] - 2.0 * rt[3]).abs() < 1e-6 && (wt[0] - rt[0]).abs() < 1e-6);
}

#[test]
fn coupled_layouts_report_no_force_torque_manipulability() {
    // cube8 with its columns rotated by 30 deg about z (forces and torques alike): the axes are
    // no longer left singular vectors, so eq. 3.9 does not apply.
    let geometry = Geometry::load("cube8").unwrap();
    let (s, c) = 30_f64.to_radians().sin_cos();
    let rotate = |x: f64, y: f64| (c * x - s * y, s * x + c * y);
    let thrusters: Vec<String> = (0..8)
        .map(|j| {
            let b = |r: usize| geometry.b_full[(r, j)];
            let (fx, fy) = rotate(b(0), b(1));
            let (tx, ty) = rotate(b(3), b(4));
            format!(
                r#"{{"name":"T{j}","column":[{fx},{fy},{},{tx},{ty},{}]}}"#,
                b(2),
                b(5)
            )
        })
        .collect();
    let json = format!(
        r#"{{"name":"rotated","thrusters":[{}]}}"#,
        thrusters.join(",")
    );
    let geometry = Geometry::from_layout(&Layout::from_json(&json).unwrap()).unwrap();
    let options = AnalysisOptions {
        samples: 50,
        ..options()
    };
    let report = analysis::analyze(&geometry, &options, &ProgressBar::hidden()).unwrap();
    assert!(
        (report.manipulability.index - 0.33).abs() < 0.005,
        "rotation keeps sigma"
    );
    assert_eq!(report.value("I_m_f"), Some(serde_json::Value::Null));
    assert_eq!(report.value("I_m_tau"), Some(serde_json::Value::Null));
}

#[test]
fn bad_options_are_named() {
    let geometry = Geometry::load("cube8").unwrap();
    for (options, name) in [
        (
            AnalysisOptions {
                samples: 1,
                ..options()
            },
            "samples",
        ),
        (
            AnalysisOptions {
                u_max: -1.0,
                ..options()
            },
            "u_max",
        ),
        (
            AnalysisOptions {
                torque_weight: 0.0,
                ..options()
            },
            "torque_weight",
        ),
        (
            AnalysisOptions {
                fuel_radius: Some(f64::NAN),
                ..options()
            },
            "fuel_radius",
        ),
    ] {
        let error = analysis::analyze(&geometry, &options, &ProgressBar::hidden()).unwrap_err();
        assert!(error.to_string().starts_with(name), "{error}");
    }
}

#[test]
fn cli_writes_json_keyed_by_layout_and_plots() {
    let dir = std::env::temp_dir().join(format!("tmf-analyze-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let json = dir.join("out.json");
    let output = std::process::Command::new(env!("CARGO_BIN_EXE_tmf"))
        .args([
            "analyze",
            "--layout",
            "cube8",
            "--layout",
            "pyth12",
            "--samples",
            "100",
        ])
        .args(["--plot-step", "15", "--thesis", "--json"])
        .arg(&json)
        .arg("--plot")
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let table = String::from_utf8(output.stdout).unwrap();
    assert!(
        table.contains("Part 1 (as Table 3.3)") && table.contains("  thesis"),
        "{table}"
    );
    let value: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    for layout in ["cube8", "pyth12"] {
        let object = value[layout].as_object().unwrap();
        for key in thesis::SYMBOLS
            .iter()
            .chain(&["I_b_Tmax", "I_b_Tmin", "I_v_method"])
        {
            assert!(object.contains_key(*key), "{layout}: {key} missing");
        }
        assert_eq!(object["I_b_Tmax"].as_array().unwrap().len(), 6);
        for kind in ["fuel_forces", "fuel_torques", "distances"] {
            let png = std::fs::read(dir.join(format!("{layout}_{kind}.png"))).unwrap();
            assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
        }
    }
    let bad = std::process::Command::new(env!("CARGO_BIN_EXE_tmf"))
        .args(["analyze", "--layout", "no_such_layout"])
        .output()
        .unwrap();
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("no_such_layout"));
    std::fs::remove_dir_all(&dir).ok();
}
