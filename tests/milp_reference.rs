//! The MILP methods against optima computed by HiGHS (an independent solver) on the thesis' own
//! formulation x = [u, z, y, w], stored in `tests/data/milp_reference_<set>.json` like golden
//! files (generator and regeneration: `scripts/milp_reference_data.py`). Every stored case is
//! compared: the objective f^T x of eq. 2.16 of tmf's assignment must equal HiGHS' optimum within
//! 1e-6 relative, the assignment must be semi-continuous and realise the wrench rows, and where
//! HiGHS proves the semi-continuous set empty, tmf must use the QP fallback.
//!
//! The allocation context is built from the stored matrix (the allocator's frame), so the test
//! checks the MILP search alone, independent of frame conventions.

use nalgebra::{DMatrix, DVector};
use serde_json::Value;
use std::path::PathBuf;
use tmf::alloc::milp::MilpAllocator;
use tmf::alloc::{AllocContext, AllocStatus, Allocation, Allocator, Method};
use tmf::TmfSettings;

const RELATIVE_TOLERANCE: f64 = 1e-6;

fn data_files() -> Vec<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("milp_reference_") && n.ends_with(".json"))
        })
        .collect();
    files.sort();
    files
}

fn context(matrix: &DMatrix<f64>) -> AllocContext {
    let settings = TmfSettings::default();
    AllocContext {
        b: matrix.clone(),
        b_body: matrix.clone(),
        axes: (0..matrix.nrows()).collect(),
        positions_body: None,
        center_of_mass: [0.0; 3],
        layout: "reference".into(),
        thruster_names: Vec::new(),
        u_max: settings.u_max,
        u_dead: settings.u_dead(),
        u_disc: settings.u_disc(),
        settings: settings.alloc.clone(),
    }
}

/// Row interval of eq. 2.20 (equality) or eq. 2.19 (MILP3, toward smaller magnitude).
fn row_interval(method: Method, ctx: &AllocContext, j: usize, t: f64) -> (f64, f64) {
    let tol = match method {
        Method::MilpTol if ctx.axes[j] < 3 => ctx.settings.milp_tol_force,
        Method::MilpTol => ctx.settings.milp_tol_torque,
        _ => 0.0,
    };
    if t >= 0.0 {
        ((t - tol).max(0.0), t)
    } else {
        (t, (t + tol).min(0.0))
    }
}

/// Cases per method of the small-wrench set in the default run (HiGHS' hard cases are tmf's
/// hard cases too: all of them take minutes in the test profile); all with `--ignored`.
const SMALL_WRENCH_CASES: usize = 150;

fn check_set(path: &PathBuf, limit: Option<usize>) -> usize {
    let data: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let name = data["name"].as_str().unwrap().to_string();
    let rows: Vec<Vec<f64>> = serde_json::from_value(data["matrix"].clone()).unwrap();
    let (m, n) = (rows.len(), rows[0].len());
    let matrix = DMatrix::from_fn(m, n, |r, c| rows[r][c]);
    let ctx = context(&matrix);
    let mut available = vec![true; n];
    for failed in data["failed"].as_array().unwrap() {
        available[failed.as_u64().unwrap() as usize - 1] = false;
    }
    let wrenches: Vec<Vec<f64>> = serde_json::from_value(data["wrenches"].clone()).unwrap();
    let mut compared = 0;
    for method in [Method::Milp, Method::MilpBand, Method::MilpTol] {
        let optima: Vec<Option<f64>> =
            serde_json::from_value(data["objectives"][method.name()].clone()).unwrap();
        let mut allocator = MilpAllocator::new(method, &ctx).unwrap();
        let mut out = Allocation::new(n);
        let cases = limit.unwrap_or(usize::MAX);
        for (index, (t, optimum)) in wrenches.iter().zip(&optima).enumerate().take(cases) {
            let t = DVector::from_column_slice(t);
            allocator.allocate(&t, &available, &mut out);
            let what = format!("{name} {method} wrench {index}");
            let Some(optimum) = optimum else {
                // HiGHS proves the set empty; at the envelope boundary (within the kernels'
                // tolerances) tmf may also report the LP undecided: either way the QP fallback.
                assert!(
                    matches!(
                        out.status,
                        AllocStatus::OutsideEnvelope | AllocStatus::SolverFallback
                    ),
                    "{what}: {:?}",
                    out.status
                );
                continue;
            };
            assert!(
                matches!(out.status, AllocStatus::Ok | AllocStatus::DeadZoneCorrected),
                "{what}: {:?}",
                out.status
            );
            let ours = allocator
                .objective_of(&out.u_raw)
                .unwrap_or_else(|| panic!("{what}: {:?} is not semi-continuous", out.u_raw));
            assert!(
                (ours - optimum).abs() <= RELATIVE_TOLERANCE * optimum.abs().max(1.0),
                "{what}: f^T x = {ours:.9}, HiGHS {optimum:.9}"
            );
            let produced = &ctx.b * DVector::from_column_slice(&out.u_raw);
            for j in 0..m {
                let (lo, hi) = row_interval(method, &ctx, j, t[j]);
                assert!(
                    produced[j] >= lo - 1e-6 && produced[j] <= hi + 1e-6,
                    "{what}: row {j}"
                );
            }
            for (i, &on) in available.iter().enumerate() {
                assert!(
                    on || out.u_raw[i] == 0.0,
                    "{what}: failed thruster {}",
                    i + 1
                );
            }
            compared += 1;
        }
    }
    compared
}

fn is_small_wrench_set(path: &std::path::Path) -> bool {
    path.to_string_lossy().contains("uniform1")
}

#[test]
fn milp_objectives_equal_the_stored_highs_optima() {
    let files = data_files();
    assert!(files.len() >= 3, "tests/data/milp_reference_*.json missing");
    let mut total = 0;
    for path in &files {
        let limit = is_small_wrench_set(path).then_some(SMALL_WRENCH_CASES);
        total += check_set(path, limit);
    }
    assert!(total >= 3 * 4000, "only {total} cases compared");
}

/// `cargo test --release --test milp_reference -- --ignored`: every stored small-wrench case.
#[test]
#[ignore]
fn every_stored_small_wrench_case_equals_highs() {
    for path in data_files().iter().filter(|p| is_small_wrench_set(p)) {
        check_set(path, None);
    }
}
