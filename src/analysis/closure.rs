//! Form-closure (section 3.1, LP 3.6), the positive-span test it replaces (eqs. 3.3-3.5) and the
//! level of redundancy I_r (section 3.3.5).
//!
//! A layout has form-closure when `B` has full row rank and LP 3.6 finds `d > 0`: then a strictly
//! positive null-space assignment exists and the unbounded thrusters positively span the wrench
//! space. I_r is the largest `r` such that every failure of `r` thrusters keeps form-closure, plus
//! the fraction of `(r+1)`-failures that still keep it (the thesis' examples: 16 of the 28
//! double failures of its 2-D layout B_2 keep it, I_r = 1.57; "half" gives 2.5).

use super::lp::{self, ClosureFeasibility, LpBackend, LpResult};
use nalgebra::DMatrix;
use rayon::prelude::*;
use serde::Serialize;

/// Relative singular-value threshold of the rank test.
const RANK_TOLERANCE: f64 = 1e-9;
/// `d` of LP 3.6 (and positive-span margins) at or below this count as zero.
pub const CLOSURE_TOLERANCE: f64 = 1e-7;

/// Form-closure measures of one layout.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Closure {
    /// Rank of `B` (needs to equal the number of controlled axes).
    pub rank: usize,
    /// I_c: optimal `d` of LP 3.6 (0 without form-closure, at most 1).
    pub index: f64,
    /// The positive-span test of section 3.1: full rank and every margin positive.
    pub positively_spanning: bool,
    /// Per thruster, `max x_i` of the homogenised eq. 3.5 (positive when `-b_i` is in the
    /// positive span of the other columns).
    pub span_margins: Vec<f64>,
    /// LP solves that failed numerically (counted as "no closure").
    pub lp_failures: usize,
}

/// Redundancy level of section 3.3.5.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Redundancy {
    /// I_r = r + (kept (r+1)-combinations) / (all (r+1)-combinations).
    pub level: f64,
    /// r: every failure of this many thrusters keeps form-closure.
    pub tolerated_failures: usize,
    /// (r+1)-combinations of failed thrusters that lose form-closure.
    pub failing_combinations: usize,
    /// Number of (r+1)-combinations checked.
    pub combinations: usize,
}

/// Rank of `b` by singular values.
pub fn rank(b: &DMatrix<f64>) -> usize {
    if b.ncols() == 0 {
        return 0;
    }
    b.clone()
        .svd(false, false)
        .rank(RANK_TOLERANCE * b.amax().max(1.0))
}

/// `b` with every row divided by its largest magnitude. Form-closure, the positive-span test,
/// I_c (LP 3.6) and the rank do not change when a row of `B u = 0` is scaled, but the LP
/// tolerances are absolute: with torque arms of 1e4 m the torque rows dwarf the force rows and
/// failures whose closure margin is small (I_c ~ 1e-4) were reported as losing form-closure
/// (I_r too low). Every closure LP therefore runs on the equilibrated matrix.
fn equilibrated(b: &DMatrix<f64>) -> DMatrix<f64> {
    let mut scaled = b.clone();
    for mut row in scaled.row_iter_mut() {
        let largest = row.amax();
        if largest > 0.0 {
            row /= largest;
        }
    }
    scaled
}

/// I_c (LP 3.6), the rank and the positive-span test of `b`.
pub fn closure(b: &DMatrix<f64>, backend: LpBackend) -> Closure {
    let b = &equilibrated(b);
    let rank = rank(b);
    let mut lp_failures = 0;
    let mut value_or_zero = |result: LpResult| match result {
        LpResult::Value(v) => v.max(0.0),
        LpResult::Infeasible => 0.0,
        LpResult::Failed => {
            lp_failures += 1;
            0.0
        }
    };
    let index = value_or_zero(lp::form_closure_index(b, backend));
    let span_margins: Vec<f64> = (0..b.ncols())
        .map(|i| value_or_zero(lp::positive_span_margin(b, i, backend)))
        .collect();
    let positively_spanning =
        rank == b.nrows() && span_margins.iter().all(|&m| m > CLOSURE_TOLERANCE);
    Closure {
        rank,
        index,
        positively_spanning,
        span_margins,
        lp_failures,
    }
}

/// True when `b` has full row rank and a positive I_c.
pub fn has_form_closure(b: &DMatrix<f64>, backend: LpBackend) -> bool {
    let b = &equilibrated(b);
    b.ncols() > b.nrows()
        && rank(b) == b.nrows()
        && matches!(lp::form_closure_index(b, backend), LpResult::Value(d) if d > CLOSURE_TOLERANCE)
}

/// Most failure combinations the redundancy level I_r ([`Redundancy`]) checks for one failure
/// count (one LP each, all held in memory): ref24 needs 10,626 (4 failures), cube24 42,504; a
/// layout of 72 thrusters would need 1.5e13 at 12 failures.
pub const REDUNDANCY_COMBINATION_LIMIT: usize = 1_000_000;

/// I_r of section 3.3.5; `None` when the intact layout has no form-closure, or when a failure
/// count it has to check has more than [`REDUNDANCY_COMBINATION_LIMIT`] combinations (the
/// enumeration would take unbounded time and memory). `on_level` is told the number of
/// combinations of each failure count before it is checked (for progress).
pub fn redundancy(
    b: &DMatrix<f64>,
    backend: LpBackend,
    on_level: &(dyn Fn(usize) + Sync),
    on_combination: &(dyn Fn() + Sync),
) -> Option<Redundancy> {
    redundancy_within(
        b,
        backend,
        REDUNDANCY_COMBINATION_LIMIT,
        on_level,
        on_combination,
    )
}

/// [`redundancy`] with the combination limit `limit` per failure count.
fn redundancy_within(
    b: &DMatrix<f64>,
    backend: LpBackend,
    limit: usize,
    on_level: &(dyn Fn(usize) + Sync),
    on_combination: &(dyn Fn() + Sync),
) -> Option<Redundancy> {
    let n = b.ncols();
    if !has_form_closure(b, backend) {
        return None;
    }
    // Once for every combination (has_form_closure equilibrates its own copy).
    let b = &equilibrated(b);
    for failures in 1..=n {
        if combination_count_exceeds(n, failures, limit) {
            return None;
        }
        let combinations = combinations_of(n, failures);
        on_level(combinations.len());
        let kept = n - failures;
        let failing = combinations
            .par_iter()
            .map_init(
                || ClosureFeasibility::new(b.nrows(), kept, CLOSURE_TOLERANCE, backend),
                |test, failed| {
                    on_combination();
                    !keeps_form_closure(test, b, failed)
                },
            )
            .filter(|&lost| lost)
            .count();
        if failing > 0 {
            let total = combinations.len();
            return Some(Redundancy {
                level: (failures - 1) as f64 + (total - failing) as f64 / total as f64,
                tolerated_failures: failures - 1,
                failing_combinations: failing,
                combinations: total,
            });
        }
    }
    unreachable!("removing all n thrusters always loses form-closure")
}

/// True when there are more than `limit` k-subsets of n elements. Computes `C(n, j)` for
/// growing `j <= min(k, n - k)` (increasing in `j`) and stops as soon as one exceeds `limit`, so
/// nothing overflows for any n and k.
fn combination_count_exceeds(n: usize, k: usize, limit: usize) -> bool {
    if k > n {
        return false;
    }
    let limit = limit as u128;
    let mut count: u128 = 1;
    for j in 0..k.min(n - k) {
        count = count * (n - j) as u128 / (j + 1) as u128;
        if count > limit {
            return true;
        }
    }
    false
}

/// All k-subsets of 0..n in lexicographic order.
fn combinations_of(n: usize, k: usize) -> Vec<Vec<usize>> {
    let mut out = Vec::new();
    let mut current: Vec<usize> = (0..k).collect();
    if k > n {
        return out;
    }
    loop {
        out.push(current.clone());
        // Advance the rightmost index that can still move.
        let Some(pos) = (0..k).rev().find(|&p| current[p] < n - k + p) else {
            return out;
        };
        current[pos] += 1;
        for p in pos + 1..k {
            current[p] = current[p - 1] + 1;
        }
    }
}

/// Form-closure of `b` without the columns `failed` (sorted): more columns than rows, full row
/// rank and a positive null vector (the feasibility form of LP 3.6 with [`CLOSURE_TOLERANCE`]);
/// a numerical failure counts as "no closure", as in [`has_form_closure`].
fn keeps_form_closure(test: &mut ClosureFeasibility, b: &DMatrix<f64>, failed: &[usize]) -> bool {
    let m = b.nrows();
    if b.ncols() - failed.len() <= m {
        return false;
    }
    let kept = test.select(
        b,
        (0..b.ncols()).filter(|c| failed.binary_search(c).is_err()),
    );
    rank(kept) == m && matches!(test.holds(), LpResult::Value(_))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The 2-D layouts of section 3.4 (rows Fx, Fy, Tz), f_t = cos 45 deg.
    fn planar(columns: &[[f64; 3]]) -> DMatrix<f64> {
        DMatrix::from_fn(3, columns.len(), |r, c| columns[c][r])
    }

    fn b1() -> Vec<[f64; 3]> {
        let f = std::f64::consts::FRAC_1_SQRT_2;
        vec![[-f, -f, f], [-f, f, -f], [f, f, f], [f, -f, -f]]
    }

    fn b2() -> DMatrix<f64> {
        let f = std::f64::consts::FRAC_1_SQRT_2;
        let mut cols = b1();
        cols.extend([[-f, -f, -f], [-f, f, f], [f, f, -f], [f, -f, f]]);
        planar(&cols)
    }

    #[test]
    fn combinations_are_complete() {
        assert_eq!(combinations_of(8, 2).len(), 28);
        assert_eq!(combinations_of(24, 4).len(), 10_626);
        assert_eq!(combinations_of(4, 4), vec![vec![0, 1, 2, 3]]);
    }

    #[test]
    fn planar_layouts_reproduce_tables_3_1_and_3_2() {
        // Table 3.1: I_c = 1 for B_1 and B_2. Table 3.2 / section 3.4: I_r = 0.00 for B_1,
        // I_r = 1.57 for B_2 (12 of the 28 double failures lose form-closure).
        for backend in [LpBackend::Simplex, LpBackend::Clarabel] {
            let c1 = closure(&planar(&b1()), backend);
            assert!(
                (c1.index - 1.0).abs() < 1e-7 && c1.positively_spanning,
                "{c1:?}"
            );
            let r1 = redundancy(&planar(&b1()), backend, &|_| {}, &|| {}).unwrap();
            assert_eq!((r1.tolerated_failures, r1.failing_combinations), (0, 4));
            let r2 = redundancy(&b2(), backend, &|_| {}, &|| {}).unwrap();
            assert_eq!(
                (
                    r2.tolerated_failures,
                    r2.failing_combinations,
                    r2.combinations
                ),
                (1, 12, 28)
            );
            assert!((r2.level - 1.57).abs() < 0.005);
        }
    }

    #[test]
    fn redundancy_gives_up_beyond_the_combination_limit() {
        // B_2 tolerates one failure; I_r needs the 28 double failures. With a limit of 27
        // combinations per failure count it is not computed instead of enumerating them.
        let within = redundancy_within(&b2(), LpBackend::Simplex, 28, &|_| {}, &|| {}).unwrap();
        assert_eq!((within.tolerated_failures, within.combinations), (1, 28));
        assert!(redundancy_within(&b2(), LpBackend::Simplex, 27, &|_| {}, &|| {}).is_none());
        // The count test stays exact and never overflows, whatever the layout size.
        assert!(!combination_count_exceeds(24, 4, 10_626));
        assert!(combination_count_exceeds(24, 4, 10_625));
        assert!(combination_count_exceeds(
            72,
            12,
            REDUNDANCY_COMBINATION_LIMIT
        ));
        assert!(combination_count_exceeds(10_000, 5_000, usize::MAX));
        assert!(!combination_count_exceeds(10_000, 10_000, 1));
        assert!(!combination_count_exceeds(3, 4, 0));
    }

    #[test]
    fn a_layout_that_cannot_push_one_way_has_no_closure() {
        // Every thruster pushes towards -x (full rank, but Fx > 0 is out of reach): no positive
        // null vector exists, the positive-span test fails and I_c is zero.
        let f = std::f64::consts::FRAC_1_SQRT_2;
        let b = planar(&[[-f, -f, f], [-f, f, -f], [-f, -f, -f], [-f, f, f]]);
        let c = closure(&b, LpBackend::Simplex);
        assert!(c.index < CLOSURE_TOLERANCE, "{c:?}");
        assert!(!c.positively_spanning);
        assert!(redundancy(&b, LpBackend::Simplex, &|_| {}, &|| {}).is_none());
    }
}
