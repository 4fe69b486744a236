//! Acceptance of the static comparison against the thesis' scenario-1 tables (section 2.5.3):
//! ref24, f_ctrl = 1/(20 t_mib) = 3.33 Hz, f_pwm = 500/t_mib = 33.3 kHz (modulation error
//! negligible). Reference values are the thesis' (150,000 samples); tolerances are three standard
//! errors of our smaller sample plus the thesis' own rounding.

use tmf::sweep::{self, CellResult, Scenario, SweepConfig, Variant};
use tmf::{Geometry, Method, TmfSettings};

const SAMPLES: usize = 1500;

fn run_cells(variants: &[&str], f_pwm: f64) -> Vec<CellResult> {
    let geometry = Geometry::load("ref24").unwrap();
    let base = TmfSettings {
        method: Method::Lp,
        ..TmfSettings::default()
    };
    let config = SweepConfig {
        scenario: Scenario::Uniform40,
        samples: SAMPLES,
        seed: 20_200_715,
        variants: variants
            .iter()
            .map(|v| Variant::parse(v).unwrap())
            .collect(),
        f_ctrl: vec![1.0 / (20.0 * base.t_mib)],
        f_pwm: vec![f_pwm],
        base,
    };
    let result = sweep::run(&geometry, &config, &|_| {}).unwrap();
    assert!(result.cells.iter().all(|c| c.samples == SAMPLES));
    result.cells
}

fn cell<'a>(cells: &'a [CellResult], label: &str) -> &'a CellResult {
    cells.iter().find(|c| c.label == label).unwrap()
}

fn assert_near(what: &str, value: f64, thesis: f64, tolerance: f64) {
    assert!(
        (value - thesis).abs() <= tolerance,
        "{what}: {value:.4} vs thesis {thesis} (tolerance {tolerance:.4})"
    );
}

#[test]
fn scenario1_fuel_and_thruster_counts_match_tables_2_9_and_2_10() {
    let cells = run_cells(&["LP1", "MILP1", "PI1", "PI2"], 500.0 / 0.015);
    let lp = cell(&cells, "LP1");
    let milp = cell(&cells, "MILP1");
    let se = |c: &CellResult| 3.0 * c.fuel.standard_error(SAMPLES) + 0.01;
    // Table 2.9, column f_ctrl = 3.33 Hz, f_pwm = 33.3 kHz.
    assert_near("LP1 fuel", lp.fuel.mean, 68.45, se(lp));
    assert_near("MILP1 fuel", milp.fuel.mean, 68.57, se(milp));
    assert_near(
        "PI1 fuel",
        cell(&cells, "PI1").fuel.mean,
        136.90,
        se(cell(&cells, "PI1")),
    );
    assert_near(
        "PI2 fuel",
        cell(&cells, "PI2").fuel.mean,
        62.50,
        se(cell(&cells, "PI2")),
    );
    // MILP1 pays a little fuel for respecting the dead zone, never less than LP1's optimum.
    assert!(milp.fuel.mean >= lp.fuel.mean - 1e-6);
    // Table 2.10.
    let count_tol = |c: &CellResult| (3.0 * c.assigned_thrusters.standard_error(SAMPLES)).max(0.1);
    assert_near(
        "LP1 assigned",
        lp.assigned_thrusters.mean,
        9.86,
        count_tol(lp),
    );
    assert_near(
        "MILP1 assigned",
        milp.assigned_thrusters.mean,
        9.24,
        count_tol(milp),
    );
    assert_near(
        "PI1 assigned",
        cell(&cells, "PI1").assigned_thrusters.mean,
        23.0,
        0.1,
    );
    assert_near(
        "PI2 assigned",
        cell(&cells, "PI2").assigned_thrusters.mean,
        12.0,
        0.1,
    );
    // Table 2.1: MILP1's assignment reproduces the wrench.
    assert!(
        milp.force_error_assigned.mean < 1e-3,
        "{}",
        milp.force_error_assigned.mean
    );
    assert!(milp.torque_error_assigned.mean < 1e-3);
}

#[test]
fn scenario1_lp_rounding_halves_the_dead_zone_error_of_table_2_1() {
    let cells = run_cells(&["LP1", "LP2", "LP3"], 500.0 / 0.015);
    let lp1 = cell(&cells, "LP1").force_error_assigned;
    let lp2 = cell(&cells, "LP2").force_error_assigned;
    // Table 2.1: 0.074 N and 0.037 N. Dead-zone cuts are rare events, so the standard error is
    // large relative to the mean.
    assert_near(
        "LP1 force error",
        lp1.mean,
        0.074,
        3.0 * lp1.standard_error(SAMPLES) + 0.002,
    );
    let ratio = lp2.mean / lp1.mean;
    assert!((0.3..=0.7).contains(&ratio), "LP2/LP1 = {ratio}");
    // LP3 moves dead-zone assignments onto u_dead with counter-thrust: only sub-u_disc cuts remain.
    let lp3 = cell(&cells, "LP3").force_error_assigned;
    assert!(
        lp3.mean < 0.25 * lp1.mean,
        "LP3 {} vs LP1 {}",
        lp3.mean,
        lp1.mean
    );
}

/// Every result of a cell except its timing, for comparing runs.
fn without_times(cells: &[CellResult]) -> Vec<CellResult> {
    cells
        .iter()
        .map(|c| CellResult {
            solve_ms_median: 0.0,
            solve_ms_p99: 0.0,
            ..c.clone()
        })
        .collect()
}

fn run_on_threads(threads: usize, config: &SweepConfig) -> Vec<CellResult> {
    let geometry = Geometry::load("ref24").unwrap();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let result = pool.install(|| sweep::run(&geometry, config, &|_| {}).unwrap());
    without_times(&result.cells)
}

/// `tmf sweep` splits the wrenches over rayon's threads, one evaluator per split: its results
/// must not depend on that split (every wrench is allocated from a cold start), for the LP, the
/// MILP (whose carried incumbent is only a ceiling) and the QP alike, on large and small wrenches.
#[test]
fn sweep_results_do_not_depend_on_the_thread_count() {
    for scenario in [Scenario::Uniform40, Scenario::Uniform1] {
        let config = SweepConfig {
            scenario,
            samples: 60,
            seed: 5,
            variants: ["LP1", "LP3", "MILP1", "MILP2", "MILP3", "QP1", "IPI"]
                .iter()
                .map(|v| Variant::parse(v).unwrap())
                .collect(),
            f_ctrl: vec![10.0 / 3.0],
            f_pwm: vec![1000.0 / 3.0],
            base: TmfSettings::default(),
        };
        let one = run_on_threads(1, &config);
        assert_eq!(
            one,
            run_on_threads(3, &config),
            "{scenario:?}: 1 vs 3 threads"
        );
        assert_eq!(
            one,
            run_on_threads(2, &config),
            "{scenario:?}: 1 vs 2 threads"
        );
    }
}
