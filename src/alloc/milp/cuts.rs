//! Combination row cuts separated at the root of stage 1 (see the module documentation of
//! [`super`]).
//!
//! The row cuts of [`super::bounds`] use one wrench row each. The same argument holds for any
//! combination `a^T` of the wrench rows (eq. 2.20, or the tolerated intervals of eq. 2.19): with
//! `g = B^T a`, every assignment without dead-zone thrust meets `sum_i g_i u_i = tau` for some
//! `tau` in the combined interval, every firing thruster contributes at least `u_dead |g_i|` to
//! its side, so `sum_i |g_i| u_i >= psi` with `psi` of `bounds::row_cut_positive`.
//! A combination in which many thrusters cancel (`g_i = 0`) isolates a few of them, and its cut
//! is much stronger than the single rows' on layouts with symmetric thrusters: on `ref24` with
//! uniform +-1 N / N m wrenches the root bound rises from about 64 % to about 84 % of the optimum.
//!
//! The candidates are every `a` in `{-1, 0, 1}^m` (one of each `+-a` pair) over the rows scaled
//! to unit largest entry, `(3^m - 1) / 2` of them (364 for six rows), with `g = B^T a` computed
//! once per matrix. At the root LP point the most violated candidates (violation over `|g|_2`)
//! replace cut rows whose slack is basic (non-binding cuts: the basis stays nonsingular and dual
//! feasible, so the re-solve takes a few dual pivots), for a few rounds. Every cut is valid for
//! every stage-1 assignment of the node's wrench and availability, so the search stays exact.

use super::bounds::row_cut_positive;
use super::MilpAllocator;
use crate::solver::Basis;
use nalgebra::DMatrix;

/// Separation rounds at the root (each one LP re-solve).
const ROUNDS: usize = 4;
/// Entries of `g` below this (relative to `|a|_1 max |B|`) are cancellation round-off: zero.
const ZERO_ENTRY: f64 = 1e-12;
/// A cut must be violated by more than this (relative to `1 + psi`) to be added.
const VIOLATION: f64 = 1e-7;
/// Most cuts one round adds (the cut rows of the node LP bound it further).
const MAX_PER_ROUND: usize = 6;

/// Number of candidates for `m` rows: `(3^m - 1) / 2`.
pub(super) fn family_size(m: usize) -> usize {
    (3usize.pow(m as u32) - 1) / 2
}

/// The candidate combinations and their thruster coefficients.
#[derive(Debug, Clone)]
pub(super) struct CutFamily {
    m: usize,
    n: usize,
    /// `a` of every candidate in units of the unscaled rows, row by row: row `r`'s weight of
    /// candidate `c` at `r count + c` (the combined intervals of all candidates are then
    /// computed in vector loops).
    by_row: Vec<f64>,
    /// Combined interval `[lo, hi]` of every candidate and its scale (scratch).
    combined_lo: Vec<f64>,
    combined_hi: Vec<f64>,
    combined_scale: Vec<f64>,
    /// `g = B^T a` of candidate `c` at `c n .. (c + 1) n`.
    coefficient: Vec<f64>,
    /// `|g_i|` of candidate `c` at `c n .. (c + 1) n` (the cut row's entries).
    magnitude: Vec<f64>,
    /// `|g|_2` of each candidate.
    norm: Vec<f64>,
    /// Sign pattern of each candidate (`{-1, 0, 1}` per row, before scaling).
    pattern: Vec<i8>,
    /// Smallest contribution `u_dead g_i` of one available firing thruster to the positive and
    /// to the negative side of each candidate, for the availability and `u_dead` they were
    /// computed for (`smallest_dead` NaN: not computed for this matrix).
    smallest_positive: Vec<f64>,
    smallest_negative: Vec<f64>,
    smallest_available: Vec<bool>,
    smallest_dead: f64,
}

impl CutFamily {
    pub(super) fn new(b: &DMatrix<f64>) -> CutFamily {
        let (m, n) = b.shape();
        let mut pattern = Vec::new();
        for code in 0..3usize.pow(m as u32) {
            let mut digits = [0i8; 8];
            let mut rest = code;
            for digit in digits.iter_mut().take(m) {
                *digit = (rest % 3) as i8 - 1;
                rest /= 3;
            }
            // One of each +-a pair: the first nonzero entry positive.
            if digits[..m].iter().find(|&&d| d != 0) == Some(&1) {
                pattern.extend_from_slice(&digits[..m]);
            }
        }
        let count = pattern.len() / m.max(1);
        let mut family = CutFamily {
            m,
            n,
            by_row: vec![0.0; count * m],
            combined_lo: vec![0.0; count],
            combined_hi: vec![0.0; count],
            combined_scale: vec![0.0; count],
            coefficient: vec![0.0; count * n],
            magnitude: vec![0.0; count * n],
            norm: vec![0.0; count],
            pattern,
            smallest_positive: vec![0.0; count],
            smallest_negative: vec![0.0; count],
            smallest_available: vec![false; n],
            smallest_dead: f64::NAN,
        };
        family.set_matrix(b);
        family
    }

    pub(super) fn len(&self) -> usize {
        self.norm.len()
    }

    /// Recomputes the combinations and coefficients for a new matrix of the same shape
    /// (allocation-free).
    pub(super) fn set_matrix(&mut self, b: &DMatrix<f64>) {
        if b.shape() != (self.m, self.n) {
            return;
        }
        let (m, n) = (self.m, self.n);
        let largest = b.iter().fold(0.0f64, |acc, v| acc.max(v.abs()));
        let count = self.len();
        for c in 0..count {
            let mut weight = 0.0;
            for r in 0..m {
                let row_scale = (0..n).fold(0.0f64, |acc, i| acc.max(b[(r, i)].abs()));
                let value = match row_scale > 0.0 {
                    true => f64::from(self.pattern[c * m + r]) / row_scale,
                    false => 0.0,
                };
                self.by_row[r * count + c] = value;
                weight += value.abs();
            }
            let zero = ZERO_ENTRY * weight * largest;
            let mut square = 0.0;
            for i in 0..n {
                let g: f64 = (0..m).map(|r| self.by_row[r * count + c] * b[(r, i)]).sum();
                let g = if g.abs() <= zero { 0.0 } else { g };
                self.coefficient[c * n + i] = g;
                self.magnitude[c * n + i] = g.abs();
                square += g * g;
            }
            self.norm[c] = square.sqrt();
        }
        self.smallest_dead = f64::NAN;
    }

    /// Fills the smallest one-thruster contributions for `available` (only when it or `u_dead`
    /// changed since the last call).
    fn prepare_smallest(&mut self, available: &[bool], u_dead: f64) {
        if available.len() != self.n
            || (self.smallest_dead == u_dead && self.smallest_available == available)
        {
            return;
        }
        let n = self.n;
        for c in 0..self.len() {
            let (mut dp, mut dn) = (f64::INFINITY, f64::INFINITY);
            for (&g, &on) in self.coefficient[c * n..(c + 1) * n].iter().zip(available) {
                if !on || g == 0.0 {
                    continue;
                }
                if g > 0.0 {
                    dp = dp.min(g * u_dead);
                } else {
                    dn = dn.min(-g * u_dead);
                }
            }
            self.smallest_positive[c] = dp;
            self.smallest_negative[c] = dn;
        }
        self.smallest_available.copy_from_slice(available);
        self.smallest_dead = u_dead;
    }

    /// Combined intervals of every candidate for the wrench row intervals `[row_lo, row_hi]`.
    fn combine_intervals(&mut self, row_lo: &[f64], row_hi: &[f64]) {
        let count = self.len();
        self.combined_lo.fill(0.0);
        self.combined_hi.fill(0.0);
        self.combined_scale.fill(1.0);
        if row_lo == row_hi {
            // Equality rows (MILP1): a plain weighted sum per candidate.
            for (r, &t) in row_lo.iter().enumerate() {
                let weights = &self.by_row[r * count..(r + 1) * count];
                for ((&w, tau), scale) in weights
                    .iter()
                    .zip(&mut self.combined_lo)
                    .zip(&mut self.combined_scale)
                {
                    *tau += w * t;
                    *scale += (w * t).abs();
                }
            }
            self.combined_hi.copy_from_slice(&self.combined_lo);
            return;
        }
        for (r, (&l, &h)) in row_lo.iter().zip(row_hi).enumerate() {
            let weights = &self.by_row[r * count..(r + 1) * count];
            for (((&w, lo), hi), scale) in weights
                .iter()
                .zip(&mut self.combined_lo)
                .zip(&mut self.combined_hi)
                .zip(&mut self.combined_scale)
            {
                let (x, y) = (w * l, w * h);
                let (low, high) = if x <= y { (x, y) } else { (y, x) };
                *lo += low;
                *hi += high;
                let size = if -low > high { -low } else { high };
                *scale = if size > *scale { size } else { *scale };
            }
        }
    }

    fn magnitudes(&self, c: usize) -> &[f64] {
        &self.magnitude[c * self.n..(c + 1) * self.n]
    }
}

/// Which combination each cut row of the node LP holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum CutRow {
    /// Wrench row `r` alone (the row cuts of [`super::bounds`]).
    Single,
    /// A candidate of the [`CutFamily`].
    Combination(usize),
}

impl MilpAllocator {
    /// The candidates whose cut is stronger than what the LP rows imply (`psi > |tau|` over the
    /// combined interval) for the current wrench and availability, with their `psi`; called at
    /// the start of stage 1.
    pub(super) fn prepare_cut_candidates(&mut self) {
        self.cut_candidates.clear();
        if self.lp.cut_rows == 0 {
            return;
        }
        self.cut_family
            .prepare_smallest(&self.available, self.u_dead);
        let m = self.lp.wrench_rows;
        let mut row_lo = [0.0; 8];
        let mut row_hi = [0.0; 8];
        for r in 0..m {
            (row_lo[r], row_hi[r]) = self.row_interval(r);
        }
        self.cut_family
            .combine_intervals(&row_lo[..m], &row_hi[..m]);
        for c in 0..self.cut_family.len() {
            if let Some(psi) = self.combination_cut(c) {
                self.cut_candidates.push((c, psi));
            }
        }
    }

    /// One separation round at the root LP point: the most violated candidates replace
    /// non-binding cut rows. Returns true when a row changed (the root is to be solved again).
    pub(super) fn separate_root_cuts(&mut self) -> bool {
        if self.cut_candidates.is_empty() {
            return false;
        }
        self.store_lp_thrusts();
        let mut chosen = [(0.0f64, 0usize, 0.0f64); MAX_PER_ROUND];
        let mut count = 0;
        for &(c, psi) in &self.cut_candidates {
            if self.lp.cut_kinds.contains(&CutRow::Combination(c)) {
                continue;
            }
            let violation = self.violation(c, psi, &self.node_u);
            if violation <= VIOLATION * (1.0 + psi) {
                continue;
            }
            let score = violation / self.cut_family.norm[c];
            insert_best(&mut chosen, &mut count, (score, c, psi));
        }
        let mut changed = false;
        for &(_, c, psi) in &chosen[..count] {
            let Some(r) = self.replaceable_cut_row() else {
                break;
            };
            self.write_combination_row(r, c, psi);
            changed = true;
        }
        changed
    }

    /// True when every combination candidate's cut holds at the thrusts `u`.
    pub(super) fn combination_cuts_hold_at(&self, u: &[f64]) -> bool {
        self.cut_candidates
            .iter()
            .all(|&(c, psi)| self.violation(c, psi, u) <= VIOLATION * (1.0 + psi))
    }

    /// By how much the thrusts `u` fall short of candidate `c`'s cut `sum_i |g_i| u_i >= psi`.
    fn violation(&self, c: usize, psi: f64, u: &[f64]) -> f64 {
        let lhs: f64 = self
            .cut_family
            .magnitudes(c)
            .iter()
            .zip(u)
            .map(|(g, u)| g * u)
            .sum();
        psi - lhs
    }

    /// `psi` of candidate `c` for its combined interval (see
    /// [`CutFamily::combine_intervals`]) and the current availability, when the interval
    /// excludes zero, some assignment fits, and the cut says more than
    /// `sum_i |g_i| u_i >= |tau|` (otherwise no cut).
    fn combination_cut(&self, c: usize) -> Option<f64> {
        let family = &self.cut_family;
        let (lo, hi) = (family.combined_lo[c], family.combined_hi[c]);
        let scale = family.combined_scale[c];
        let (dp, dn) = (family.smallest_positive[c], family.smallest_negative[c]);
        // A side whose interval reaches its smallest one-thruster contribution gives only the
        // implied `|tau|` (or nothing when the interval holds zero).
        let zero = 1e-9 * scale;
        let (lo, hi, dp, dn) = if lo > zero {
            (lo, hi, dp, dn)
        } else if hi < -zero {
            (-hi, -lo, dn, dp)
        } else {
            return None;
        };
        if lo >= dp {
            // Reachable from the positive side: only the implied `|tau|`.
            return None;
        }
        let psi = row_cut_positive(lo, hi, dp, dn);
        (psi.is_finite() && psi > lo + VIOLATION * (1.0 + psi)).then_some(psi)
    }

    /// A cut row whose slack is basic at the root optimum (the cut does not bind), or whose cut
    /// is trivial; None when every cut row binds.
    fn replaceable_cut_row(&self) -> Option<usize> {
        let m = self.lp.wrench_rows;
        let binding = |r: usize| {
            let slack = self.lp.cut_slack_start + r;
            let state = self.basis.state.get(slack).copied();
            state != Some(Basis::BASIC) && self.lp.b[m + r] > 0.0
        };
        (0..self.lp.cut_rows).find(|&r| !binding(r) && !self.just_written(r))
    }

    /// True when row `r` got its cut in this round (its slack is still basic in the old basis).
    fn just_written(&self, r: usize) -> bool {
        self.cut_written_round[r] == self.cut_round
    }

    /// Puts candidate `c` with right-hand side `psi` into cut row `r` (every column copy of a
    /// thruster carries `|g_i|`).
    fn write_combination_row(&mut self, r: usize, c: usize, psi: f64) {
        let (m, k) = (self.lp.wrench_rows, self.lp.columns_per_thruster);
        let mut reach = 0.0;
        for i in 0..self.n {
            let value = self.cut_family.magnitudes(c)[i];
            reach += value * self.u_max;
            for column in i * k..(i + 1) * k {
                self.lp.a[(m + r, column)] = value;
            }
        }
        self.solver_has_matrix = false;
        self.lp.b[m + r] = psi;
        let slack = self.lp.cut_slack_start + r;
        self.lp.hi[slack] = (reach - psi).max(0.0);
        self.lp.cut_kinds[r] = CutRow::Combination(c);
        self.cut_written_round[r] = self.cut_round;
    }

    /// Puts the single-row cuts back into every cut row of the active LP that holds a
    /// combination (each LP keeps what its rows hold, so a parked LP's combinations are restored
    /// when it is active again).
    pub(super) fn restore_single_cut_rows(&mut self) {
        let (m, k) = (self.lp.wrench_rows, self.lp.columns_per_thruster);
        for r in 0..self.lp.cut_rows {
            if self.lp.cut_kinds[r] == CutRow::Single {
                continue;
            }
            for i in 0..self.n {
                let value = self.lp.a[(r, i * k)].abs();
                for column in i * k..(i + 1) * k {
                    self.lp.a[(m + r, column)] = value;
                }
            }
            self.solver_has_matrix = false;
            self.lp.cut_kinds[r] = CutRow::Single;
        }
    }

    /// Separation rounds allowed at the root.
    pub(super) fn cut_rounds(&self) -> usize {
        match self.lp.cut_rows > 0 && self.cuts_enabled {
            true => ROUNDS,
            false => 0,
        }
    }
}

/// Keeps the `chosen.len()` highest scores, in descending order.
fn insert_best(chosen: &mut [(f64, usize, f64)], count: &mut usize, candidate: (f64, usize, f64)) {
    let capacity = chosen.len();
    let mut position = *count;
    while position > 0 && chosen[position - 1].0 < candidate.0 {
        position -= 1;
    }
    if position >= capacity {
        return;
    }
    let end = (*count + 1).min(capacity);
    for k in (position + 1..end).rev() {
        chosen[k] = chosen[k - 1];
    }
    chosen[position] = candidate;
    *count = end;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::alloc::{AllocContext, Method};
    use crate::geometry::Geometry;
    use crate::settings::TmfSettings;
    use nalgebra::DVector;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Every candidate cut of a wrench holds at every semi-continuous assignment producing it:
    /// random on-sets and thrusts in `[u_dead, u_max]` (many at exactly `u_dead`, where the cuts
    /// are tight), random failed thrusters, MILP1 and MILP3, four layouts.
    #[test]
    fn every_cut_holds_at_every_semi_continuous_assignment_of_its_wrench() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let mut checked = 0;
        for layout in ["ref24", "cube16", "pyth12", "cube8"] {
            let geometry = Geometry::load(layout).unwrap();
            let ctx = AllocContext::new(&geometry, &TmfSettings::default());
            let n = ctx.n();
            for method in [Method::Milp, Method::MilpTol] {
                let mut allocator = MilpAllocator::new(method, &ctx).unwrap();
                for _ in 0..300 {
                    let available: Vec<bool> = (0..n).map(|_| rng.gen_bool(0.9)).collect();
                    let u: Vec<f64> = (0..n)
                        .map(|i| match (available[i], rng.gen_range(0..4)) {
                            (false, _) | (_, 0 | 1) => 0.0,
                            (_, 2) => ctx.u_dead,
                            _ => rng.gen_range(ctx.u_dead..ctx.u_max.min(3.0 * ctx.u_dead)),
                        })
                        .collect();
                    let t = &ctx.b * DVector::from_column_slice(&u);
                    allocator.available.copy_from_slice(&available);
                    allocator.set_wrench_rows(&t);
                    if !allocator.set_row_cuts(true) {
                        panic!("{layout} {method}: a realisable wrench has no row cut solution");
                    }
                    allocator.prepare_cut_candidates();
                    for &(c, psi) in &allocator.cut_candidates {
                        let lhs: f64 = allocator
                            .cut_family
                            .magnitudes(c)
                            .iter()
                            .zip(&u)
                            .map(|(g, u)| g * u)
                            .sum();
                        assert!(
                            lhs >= psi - 1e-9 * (1.0 + psi),
                            "{layout} {method}: cut {c} needs {psi}, the assignment has {lhs}"
                        );
                        checked += 1;
                    }
                }
            }
        }
        assert!(checked > 10_000, "only {checked} cuts checked");
    }

    #[test]
    fn the_family_has_one_candidate_per_sign_pair() {
        for m in 1..=6 {
            let b = DMatrix::from_fn(m, 4, |r, i| (r + 2 * i) as f64 - 3.0);
            let family = CutFamily::new(&b);
            assert_eq!(family.len(), family_size(m));
        }
    }
}
