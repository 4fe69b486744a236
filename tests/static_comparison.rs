//! The static comparison of thesis section 2.5 against the appendix-B tables of scenarios 2-4
//! (ref24; Tables B.3-B.15, B.17-B.29, B.31-B.43), cell by cell, with the differences the
//! project explains listed explicitly in `tests/data/thesis_exceptions.json` (each with its
//! reason; evidence in docs/static_comparison.md).
//!
//! The thesis' numbers come from `tests/data/thesis_tables.json` (transcribed by
//! docs/thesis_tables_extract.py). A cell deviates when the difference exceeds `SIGMAS` standard
//! errors of the difference (tmf's standard error at this test's sample count times
//! `sqrt(1 + N / N_thesis)`), 2 % of the thesis' value and half a unit of its last printed digit
//! (the rule of docs/static_compare.py, whose documented runs use 3 standard errors). Each test fails if an unlisted cell deviates, or if a
//! listed exception entry that is not marked `weak` has no deviating cell any more.
//!
//! Default runs: the fast rows (LP1-3, QP1-2, PI1-2, IPI) at `SAMPLES` wrenches over the full
//! 4 x 2 frequency grid. The MILP rows (about 15 ms per solve on scenario 2) run behind
//! `#[ignore]` at the sample counts of the documented runs:
//! `cargo test --release --test static_comparison -- --ignored`.

use serde_json::Value;
use std::collections::BTreeMap;
use tmf::sweep::{self, CellResult, Scenario, SweepConfig, Variant};
use tmf::{Geometry, Method, TmfSettings};

/// Wrenches per cell of the default runs (about a minute on two cores; the 33.3 kHz PWM plans
/// and the QPs dominate). The standard errors are then about 4.5 times those of the
/// 20,000-sample comparison; listed entries that do not deviate at this size are marked `weak`
/// in the exceptions file (they are required to deviate only by the full runs).
const SAMPLES: usize = 1000;
const SEED: u64 = 1;
/// Standard errors a deviation must exceed. The documented 20,000-sample comparison uses 3 per
/// cell; over the ~2,000 cells compared here that alone would flag about 5 cells by chance
/// (0.27 % each), so the test uses 4.5 (Bonferroni: about 1 in 70 runs has a chance flag).
const SIGMAS: f64 = 4.5;
const FAST_ROWS: [&str; 8] = ["LP1", "LP2", "LP3", "QP1", "QP2", "PI1", "PI2", "IPI"];
const MILP_ROWS: [&str; 3] = ["MILP1", "MILP2", "MILP3"];

fn load(path: &str) -> Value {
    let text = std::fs::read_to_string(format!("{}/{path}", env!("CARGO_MANIFEST_DIR"))).unwrap();
    serde_json::from_str(&text).unwrap()
}

fn run(scenario: u32, rows: &[&str], samples: usize) -> Vec<CellResult> {
    let geometry = Geometry::load("ref24").unwrap();
    let base = TmfSettings {
        method: Method::Lp,
        ..TmfSettings::default()
    };
    let config = SweepConfig {
        scenario: Scenario::from_number(scenario).unwrap(),
        samples,
        seed: SEED,
        variants: rows.iter().map(|v| Variant::parse(v).unwrap()).collect(),
        f_ctrl: sweep::thesis_control_frequencies(base.t_mib),
        f_pwm: sweep::thesis_pwm_frequencies(base.t_mib),
        base,
    };
    let result = sweep::run(&geometry, &config, &|_| {}).unwrap();
    assert!(result.cells.iter().all(|c| c.samples == samples));
    result.cells
}

/// Column 0-7 of the thesis' tables: f_ctrl index times 2 plus 1 for f_pwm = 33.3 kHz.
fn column_of(cell: &CellResult) -> usize {
    let f_ctrl = [1.11, 3.33, 6.67, 13.33]
        .iter()
        .position(|f| (cell.f_ctrl - f).abs() < 0.01)
        .unwrap();
    2 * f_ctrl + usize::from(cell.f_pwm > 1000.0)
}

/// tmf's value and standard error for a table's measure.
fn measure(cell: &CellResult, field: &str, statistic: &str) -> (f64, f64) {
    let json = serde_json::to_value(cell).unwrap();
    let n = cell.samples as f64;
    match statistic {
        "mean" => {
            let stat = &json[field];
            let (mean, std) = (
                stat["mean"].as_f64().unwrap(),
                stat["std"].as_f64().unwrap(),
            );
            (mean, std / n.sqrt())
        }
        "std" => (
            json[field]["std"].as_f64().unwrap(),
            json[field]["std_se"].as_f64().unwrap(),
        ),
        _ => (
            json[field].as_f64().unwrap_or(f64::NAN),
            json[&field.replace("_pct", "_se_pct")]
                .as_f64()
                .unwrap_or(f64::NAN),
        ),
    }
}

/// One compared cell: table, row, column and whether it deviates.
#[derive(Debug)]
struct Check {
    table: String,
    label: String,
    column: usize,
    tmf: f64,
    thesis: f64,
    sigmas: f64,
    deviates: bool,
}

fn compare(scenario: u32, cells: &[CellResult]) -> Vec<Check> {
    let tables = load("tests/data/thesis_tables.json");
    let n_thesis = tables["thesis_samples"][scenario.to_string()]
        .as_f64()
        .unwrap();
    let mut checks = Vec::new();
    for (number, table) in tables["tables"].as_object().unwrap() {
        let field = table["field"].as_str().unwrap();
        if table["scenario"].as_u64() != Some(scenario.into()) || field == "solve_ms_median" {
            continue;
        }
        let statistic = table["statistic"].as_str().unwrap();
        let half_digit = 0.5 * 10f64.powi(-(table["decimals"].as_i64().unwrap() as i32));
        for cell in cells {
            let Some(thesis) = table["rows"][&cell.label][column_of(cell)].as_f64() else {
                continue; // the thesis prints Inf
            };
            let (tmf, se) = measure(cell, field, statistic);
            if !tmf.is_finite() {
                continue; // no commanded component to relate the error to
            }
            let se_diff = if se.is_finite() {
                se * (1.0 + cell.samples as f64 / n_thesis).sqrt()
            } else {
                0.0
            };
            let diff = (tmf - thesis).abs();
            checks.push(Check {
                table: number.clone(),
                label: cell.label.clone(),
                column: column_of(cell),
                tmf,
                thesis,
                sigmas: if se_diff > 0.0 {
                    diff / se_diff
                } else {
                    f64::INFINITY
                },
                deviates: diff > SIGMAS * se_diff
                    && diff > 0.02 * thesis.abs()
                    && diff > half_digit,
            });
        }
    }
    checks
}

/// A cell of the thesis' tables: (table number, row label, column 0-7).
type CellKey = (String, String, usize);

/// Listed exceptions of a scenario: cell -> entry id, and the entries.
fn exceptions(scenario: u32) -> (BTreeMap<CellKey, String>, Vec<Value>) {
    let all = load("tests/data/thesis_exceptions.json");
    let entries: Vec<Value> = all["exceptions"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|e| e["scenario"].as_u64() == Some(scenario.into()))
        .cloned()
        .collect();
    let mut cells = BTreeMap::new();
    for entry in &entries {
        assert!(
            entry["reason"].as_str().is_some_and(|r| r.len() > 20),
            "exception {} needs a reason",
            entry["id"]
        );
        for label in entry["rows"].as_array().unwrap() {
            for column in entry["columns"].as_array().unwrap() {
                cells.insert(
                    (
                        entry["table"].as_str().unwrap().to_string(),
                        label.as_str().unwrap().to_string(),
                        column.as_u64().unwrap() as usize,
                    ),
                    entry["id"].as_str().unwrap().to_string(),
                );
            }
        }
    }
    (cells, entries)
}

/// Fails on unlisted deviating cells and on non-weak listed entries without a deviating cell.
fn assert_matches_thesis(scenario: u32, rows: &[&str], samples: usize) {
    let cells = run(scenario, rows, samples);
    let checks = compare(scenario, &cells);
    let (listed, entries) = exceptions(scenario);
    let unlisted: Vec<String> = checks
        .iter()
        .filter(|c| c.deviates)
        .filter(|c| !listed.contains_key(&(c.table.clone(), c.label.clone(), c.column)))
        .map(|c| {
            format!(
                "Table {} {} column {}: tmf {:.4} vs thesis {} ({:.1} SE)",
                c.table, c.label, c.column, c.tmf, c.thesis, c.sigmas
            )
        })
        .collect();
    let mut stale = Vec::new();
    for entry in &entries {
        let id = entry["id"].as_str().unwrap();
        let mine: Vec<&Check> = checks
            .iter()
            .filter(|c| {
                listed.get(&(c.table.clone(), c.label.clone(), c.column)) == Some(&id.to_string())
            })
            .collect();
        let weak = entry["weak"].as_bool().unwrap_or(false);
        if !mine.is_empty() && !weak && !mine.iter().any(|c| c.deviates) {
            stale.push(id.to_string());
        }
    }
    assert!(
        unlisted.is_empty() && stale.is_empty(),
        "scenario {scenario}, {samples} samples: {} unlisted deviating cells:\n{}\nlisted exceptions that no longer deviate: {stale:?}",
        unlisted.len(),
        unlisted.join("\n")
    );
}

#[test]
fn scenario2_fast_rows_match_tables_b3_to_b15_up_to_the_listed_exceptions() {
    assert_matches_thesis(2, &FAST_ROWS, SAMPLES);
}

#[test]
fn scenario3_fast_rows_match_tables_b17_to_b29_up_to_the_listed_exceptions() {
    assert_matches_thesis(3, &FAST_ROWS, SAMPLES);
}

#[test]
fn scenario4_fast_rows_match_tables_b31_to_b43_up_to_the_listed_exceptions() {
    assert_matches_thesis(4, &FAST_ROWS, SAMPLES);
}

// The MILP rows at the sample counts of docs/static_comparison.md: scenario 2 (about 20 ms per
// solve, several times that at 13.33 Hz) at 300 wrenches, scenario 3 at 1,000, scenario 4
// (below 1 ms) at 20,000.

#[test]
#[ignore = "MILP rows: several minutes in release on two cores"]
fn scenario2_milp_rows_match_the_thesis_up_to_the_listed_exceptions() {
    assert_matches_thesis(2, &MILP_ROWS, 300);
}

#[test]
#[ignore = "MILP rows: several minutes in release"]
fn scenario3_milp_rows_match_the_thesis_up_to_the_listed_exceptions() {
    assert_matches_thesis(3, &MILP_ROWS, 1000);
}

#[test]
#[ignore = "MILP rows at 20,000 samples: several minutes in release"]
fn scenario4_milp_rows_match_the_thesis_up_to_the_listed_exceptions() {
    assert_matches_thesis(4, &MILP_ROWS, 20_000);
}

/// Table B.15, scenario 2, f_ctrl = 13.33 Hz: LP2 fires one thruster of about 2 N in a few
/// percent of the samples and nothing in the others; the thesis' 0.14 N equals its fuel
/// (Table B.13, 0.14 N), i.e. it averages over all samples with 0 for the silent ones (LP1:
/// 0.00 and 0.00). Averaged over firing samples only (tmf before issue 9 item 13) the cell is
/// about 2 N. The test checks the definition, not the sampling: the cell equals the fuel where
/// the thesis' two tables agree, and lies within half of the thesis' value of it.
#[test]
fn mean_actuated_thrust_counts_samples_without_firing_as_zero() {
    let cells = run(2, &["LP1", "LP2"], SAMPLES);
    let thesis = load("tests/data/thesis_tables.json");
    for cell in cells.iter().filter(|c| column_of(c) >= 6) {
        let column = column_of(cell);
        let table = |t: &str| {
            thesis["tables"][t]["rows"][&cell.label][column]
                .as_f64()
                .unwrap()
        };
        let (b15, b13) = (table("B.15"), table("B.13"));
        assert_eq!(
            b15, b13,
            "the thesis' Tables B.15 and B.13 agree in this column"
        );
        let mean = cell.mean_actuated_thrust.mean;
        assert!(
            (mean - cell.fuel.mean).abs() <= 0.02 * cell.fuel.mean + 1e-9
                && (mean - b15).abs() <= 0.5 * b15 + 0.01,
            "{} column {column}: mean actuated thrust {mean:.4} vs fuel {:.4} and Table B.15 {b15}",
            cell.label,
            cell.fuel.mean
        );
    }
}
