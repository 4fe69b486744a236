//! Lagrangian bounds of a node from the exact simplex duals, and the reduced-cost fixing they
//! allow (see the module documentation of [`super`]).
//!
//! For any multiplier `lambda` (weak duality),
//! `L = lambda^T b + sum_i min_{p allowed} min_{u in p} (cost_p(u) - lambda^T B_i u)`
//! (plus `min(0, lambda_j hi_j)` per MILP3 slack column) bounds every point of the node from
//! below, and restricting thruster `i` to piece `p` replaces its term by that piece's. At the
//! node LP's optimal duals, `L` equals the LP bound, so a piece whose restricted bound reaches the
//! incumbent can be removed without losing the optimum.

use super::{pieces_of, LpKind, MilpAllocator, FORCED_OFF, MAX_PIECES};
use crate::solver::Basis;

/// What the penalty test of a node decided ([`MilpAllocator::penalty_fixing`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum PenaltyOutcome {
    /// Some thruster has no piece left: the node holds nothing below the cut-off.
    Closed,
    /// Pieces were removed under the LP point: the node is solved again.
    Fixed,
    /// Nothing removed: branch on this thruster.
    Branch(usize),
}

/// Relative margin by which a row target must fall short of the smallest one-thruster
/// contribution before [`row_cut_positive`] counts it as unreachable from that side.
const ROW_CUT_TOLERANCE: f64 = 1e-8;

/// Duals and Lagrangian bounds of the current node.
#[derive(Debug, Clone)]
pub(super) struct Lagrangian {
    pub(super) lambda: Vec<f64>,
    /// `lambda` holds the duals of the last node LP.
    pub(super) has_duals: bool,
    /// `min_{u in p} (cost_p(u) - lambda^T B_i u)` at `i * P + p`.
    piece_bound: Vec<f64>,
    /// Minimum of `piece_bound` over the allowed pieces of each thruster.
    thruster_bound: Vec<f64>,
    /// The Lagrangian bound `L`.
    total: f64,
    /// `lambda^T a_j` of every LP column `j` (up to the sign of a zero).
    priced: Vec<f64>,
}

impl Lagrangian {
    /// Room for `m` rows, `columns` LP columns and `n` thrusters of `pieces` pieces.
    pub(super) fn new(n: usize, m: usize, columns: usize, pieces: usize) -> Lagrangian {
        Lagrangian {
            lambda: vec![0.0; m],
            priced: vec![0.0; columns],
            has_duals: false,
            piece_bound: vec![0.0; n * pieces],
            thruster_bound: vec![0.0; n],
            total: f64::NEG_INFINITY,
        }
    }
}

impl MilpAllocator {
    /// Lagrangian bounds of every allowed piece for the duals of the last node LP (without
    /// duals, `lambda = 0`, which is valid but weak).
    pub(super) fn lagrangian_bounds(&mut self) {
        let p_count = self.pieces.len();
        let lg = &mut self.lagrangian;
        if !lg.has_duals {
            lg.lambda.fill(0.0);
        }
        let mut total: f64 = lg.lambda.iter().zip(&self.lp.b).map(|(l, b)| l * b).sum();
        let m = self.lp.a.nrows();
        let columns = self.lp.c.len();
        let priced = &mut lg.priced[..columns];
        // `lambda^T a_j` for every column at once from the solver's row-major copy of the
        // matrix (vectorised over the columns); its sums are those of the per-column dot
        // products below up to the sign of a zero, which `c_j - priced` does not keep (every
        // cost is `+0` or positive).
        if !(lg.has_duals && self.solver.price_columns(&lg.lambda[..m], priced)) {
            let a = self.lp.a.as_slice();
            for (value, column) in priced.iter_mut().zip(a.chunks_exact(m.max(1))) {
                *value = column.iter().zip(&lg.lambda).map(|(x, l)| x * l).sum();
            }
        }
        let k = self.lp.columns_per_thruster;
        // Slack columns (MILP3 tolerances, row cuts): min over [lo, hi] of their reduced cost.
        let slacks = self.n * k..columns;
        let slack_bounds = self.lp.lo[slacks.clone()]
            .iter()
            .zip(&self.lp.hi[slacks.clone()]);
        let slack_costs = self.lp.c[slacks.clone()].iter().zip(&priced[slacks]);
        for ((&cost, &priced), (&lo, &hi)) in slack_costs.zip(slack_bounds) {
            let reduced = cost - priced;
            total += (reduced * lo).min(reduced * hi);
        }
        for i in 0..self.n {
            let priced = priced[i * k];
            let reduced = self.k1 - priced;
            let mask = self.node_masks[i];
            let mut best = if mask == FORCED_OFF {
                0.0
            } else {
                f64::INFINITY
            };
            // Only the allowed pieces: later masks of this node are subsets.
            for p in pieces_of(mask) {
                let piece = &self.pieces[p];
                let value = piece.fixed_cost + (reduced * piece.lo).min(reduced * piece.hi);
                lg.piece_bound[i * p_count + p] = value;
                best = best.min(value);
            }
            lg.thruster_bound[i] = best;
            total += best;
        }
        lg.total = total;
    }

    /// The Lagrangian bound `L` of the node.
    pub(super) fn lagrangian_total(&self) -> f64 {
        self.lagrangian.total
    }

    /// Lagrangian bound of the node with thruster `i` restricted to piece `p`.
    pub(super) fn piece_lower_bound(&self, i: usize, p: usize) -> f64 {
        let lg = &self.lagrangian;
        lg.total - lg.thruster_bound[i] + lg.piece_bound[i * self.pieces.len() + p]
    }

    /// Removes the pieces whose Lagrangian bound reaches the cut-off. Returns (changed, empty):
    /// whether a removal moved the LP optimum (some mask shrank under its LP thrust: the node is
    /// solved again) and whether some thruster has no piece left (node pruned).
    pub(super) fn eliminate_pieces(&mut self) -> (bool, bool) {
        let cutoff = self.cutoff();
        let mut changed = false;
        for i in 0..self.n {
            let mask = self.node_masks[i];
            if mask == FORCED_OFF {
                continue;
            }
            let mut kept = mask;
            for p in pieces_of(mask) {
                if self.piece_lower_bound(i, p) >= cutoff {
                    kept &= !(1 << p);
                }
            }
            if kept == 0 {
                return (true, true);
            }
            if kept != mask {
                self.stats.eliminated += (mask ^ kept).count_ones() as usize;
                self.node_masks[i] = kept;
                changed |= !self.prices_alike(i, mask, kept);
            }
        }
        (changed, false)
    }

    /// True when the envelope of `kept` contains thruster `i`'s LP thrust and prices it as the
    /// envelope of `mask` did: the LP point is then feasible for the restricted node at the same
    /// cost, so it stays optimal and the node need not be solved again.
    fn prices_alike(&self, i: usize, mask: u8, kept: u8) -> bool {
        let u = self.lp_thrust(i);
        let tol = super::SNAP_TOLERANCE * self.u_max;
        let (old, new) = (
            &self.envelopes[mask as usize],
            &self.envelopes[kept as usize],
        );
        let end = new.start_u + new.segments.iter().map(|s| s.width).sum::<f64>();
        u >= new.start_u - tol && u <= end + tol && (new.at(u) - old.at(u)).abs() <= tol
    }
}

impl MilpAllocator {
    /// Penalty test of the thrusters that are basic in the node LP (their reduced cost is zero,
    /// so the Lagrangian bound of each piece is the node bound and says nothing): restricting
    /// thruster `i` to piece `p` raises the node's LP optimum by at least the dual simplex
    /// penalty of moving its column into `[p.lo, p.hi]` ([`crate::solver::LpSolver::
    /// bound_change_penalty`]; the child's own cost is at least this node's envelope there, so
    /// the penalty bounds the child). A piece whose bound reaches the cut-off is removed. On the
    /// plain LP (large wrenches) the branching thruster becomes the one whose smaller and larger
    /// child penalties have the largest product (Driebeek-Tomlin penalties as a cheap strong
    /// branching); with cut rows (small wrenches) they rank worse than the envelope gap, which
    /// `default` comes from. Only for one LP column per thruster.
    pub(super) fn penalty_fixing(&mut self, default: usize, bound: f64) -> PenaltyOutcome {
        if self.lp.columns_per_thruster != 1 {
            return PenaltyOutcome::Branch(default);
        }
        let cutoff = self.cutoff();
        let eps = 1e-9 * (1.0 + bound.abs());
        let choose = self.active_lp == LpKind::Plain;
        let mut best = (default, f64::NEG_INFINITY);
        let mut fixed = false;
        for i in 0..self.n {
            let mask = self.node_masks[i];
            if mask.count_ones() < 2 || self.basis.state.get(i) != Some(&Basis::BASIC) {
                continue;
            }
            let (mut smallest, mut largest) = (f64::INFINITY, 0.0f64);
            let mut kept = mask;
            for p in pieces_of(mask) {
                let penalty = self.piece_penalty(i, p);
                if bound + penalty >= cutoff {
                    kept &= !(1 << p);
                }
                smallest = smallest.min(penalty);
                largest = largest.max(penalty);
            }
            if kept == 0 {
                return PenaltyOutcome::Closed;
            }
            if kept != mask {
                self.stats.penalty_fixed += (mask ^ kept).count_ones() as usize;
                self.node_masks[i] = kept;
                fixed = true;
                continue;
            }
            let score = smallest.max(eps) * largest.max(eps);
            if choose && self.priced_above_envelope(i, eps) && score > best.1 {
                best = (i, score);
            }
        }
        match fixed {
            true => PenaltyOutcome::Fixed,
            false => PenaltyOutcome::Branch(best.0),
        }
    }

    /// True when thruster `i`'s LP thrust lies outside its allowed pieces or costs more there
    /// than its envelope says (a branching candidate).
    fn priced_above_envelope(&self, i: usize, tolerance: f64) -> bool {
        let u = self.lp_thrust(i);
        let mask = self.node_masks[i];
        match self.cheapest_piece(u, mask) {
            None => true,
            Some((_, cost, _)) => cost - self.envelopes[mask as usize].at(u) > tolerance,
        }
    }

    /// Penalty of restricting thruster `i`'s (single) LP column to piece `p`; 0 when the
    /// solver cannot tell. Computed once per node LP and piece.
    fn piece_penalty(&mut self, i: usize, p: usize) -> f64 {
        let slot = i * MAX_PIECES + p;
        if self.penalty_memo_generation[slot] == self.lp_generation {
            return self.penalty_memo[slot];
        }
        let (lo, hi) = (self.pieces[p].lo, self.pieces[p].hi);
        let penalty = self.solver.bound_change_penalty(i, lo, hi).unwrap_or(0.0);
        self.penalty_memo[slot] = penalty;
        self.penalty_memo_generation[slot] = self.lp_generation;
        penalty
    }

    /// Fills `penalties[slot][p]` with the penalty of restricting thruster `i` to piece `p` (a
    /// lower bound on the child's rise, see [`MilpAllocator::penalty_fixing`]); zero (no
    /// information) when a thruster has several LP columns.
    pub(super) fn branching_penalties(&mut self, slot: usize, i: usize) {
        self.penalties[slot].fill(0.0);
        if self.lp.columns_per_thruster != 1 {
            return;
        }
        let mask = self.node_masks[i];
        for p in pieces_of(mask) {
            self.penalties[slot][p] = self.piece_penalty(i, p);
        }
    }
}

/// Lower bound on `sum_i |a_i| u_i` for `sum_i a_i u_i = tau` with `tau in [lo, hi]`, `0 < lo`,
/// and every `u_i` in `{0} u [u_dead, u_max]`, where `dp = u_dead min_{a_i > 0} a_i` and
/// `dn = u_dead min_{a_i < 0} |a_i|` are the smallest contributions one firing thruster makes to
/// each side. A `tau` below `dp` cannot come from the positive side alone (its smallest
/// contribution overshoots), so the negative side fires too, by at least `max(dn, dp - tau)`, and
/// `sum |a_i| u_i = tau + 2 (negative side)`. Infinite when no assignment fits.
///
/// A `tau` within [`ROW_CUT_TOLERANCE`] below `dp` counts as reachable from the positive side
/// (a wrench made of thrusts of exactly `u_dead` is `dp` up to rounding, and the node LPs hold
/// their rows only to a tolerance), so the cut never excludes such an assignment.
pub(super) fn row_cut_positive(lo: f64, hi: f64, dp: f64, dn: f64) -> f64 {
    if !dp.is_finite() {
        return f64::INFINITY;
    }
    let reach = dp - ROW_CUT_TOLERANCE * (1.0 + dp + hi.abs());
    let mut best = f64::INFINITY;
    if hi >= reach {
        best = lo.max(dp.min(hi));
    }
    if lo < reach && dn.is_finite() {
        // tau + 2 max(dn, dp - tau) falls until dp - dn, then rises.
        let t = (dp - dn).clamp(lo, hi.min(dp));
        best = best.min(t + 2.0 * dn.max(dp - t));
    }
    best
}

impl MilpAllocator {
    /// Row cuts of stage 1 (`enabled`): for each wrench row `r` with target interval `[lo, hi]`
    /// (eq. 2.20, or eq. 2.19 for MILP3) that excludes zero, `sum_i |B_ri| u_i >= psi_r` with
    /// `psi_r` from [`row_cut_positive`] over the available thrusters; valid for every assignment
    /// without dead-zone thrust, so it never removes a stage-1 optimum, while the LP relaxation
    /// alone only knows `sum_i |B_ri| u_i >= |tau_r|`. Returns false when some row has no
    /// semi-continuous solution at all. Disabled (stage 2), every `psi_r` is 0.
    pub(super) fn set_row_cuts(&mut self, enabled: bool) -> bool {
        self.restore_single_cut_rows();
        self.cuts_enabled = enabled;
        let (m, k) = (self.lp.wrench_rows, self.lp.columns_per_thruster);
        let scale = 1.0
            + self.lp.b[..m]
                .iter()
                .fold(0.0f64, |acc, v| acc.max(v.abs()));
        let zero = 1e-9 * scale;
        let mut feasible = true;
        for r in 0..self.lp.cut_rows {
            let (lo, hi) = self.row_interval(r);
            let mut reach = 0.0;
            let (mut dp, mut dn) = (f64::INFINITY, f64::INFINITY);
            for i in 0..self.n {
                let a = self.lp.a[(r, i * k)];
                reach += a.abs() * self.u_max;
                if !self.available[i] || a.abs() <= 1e-12 {
                    continue;
                }
                if a > 0.0 {
                    dp = dp.min(a * self.u_dead);
                } else {
                    dn = dn.min(-a * self.u_dead);
                }
            }
            let psi = if !enabled || (lo <= zero && hi >= -zero) {
                0.0
            } else if lo > 0.0 {
                row_cut_positive(lo, hi, dp, dn)
            } else {
                row_cut_positive(-hi, -lo, dn, dp)
            };
            let psi = if psi.is_finite() {
                psi
            } else {
                feasible = false;
                0.0
            };
            self.lp.b[m + r] = psi;
            let slack = self.lp.cut_slack_start + r;
            self.lp.lo[slack] = 0.0;
            self.lp.hi[slack] = (reach - psi).max(0.0);
            self.lp.c[slack] = 0.0;
        }
        feasible
    }

    /// The interval wrench row `r` must hit: `[T_r, T_r]`, or MILP3's tolerated interval.
    pub(super) fn row_interval(&self, r: usize) -> (f64, f64) {
        let lower = self.lp.b[r];
        match &self.row_tolerance {
            None => (lower, lower),
            Some(_) => {
                let slack = self.n * self.lp.columns_per_thruster + r;
                (lower, lower + self.lp.hi[slack])
            }
        }
    }
}
