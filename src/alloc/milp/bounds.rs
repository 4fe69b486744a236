//! Lagrangian bounds of a node from the exact simplex duals, and the reduced-cost fixing they
//! allow (see the module documentation of [`super`]).
//!
//! For any multiplier `lambda` (weak duality),
//! `L = lambda^T b + sum_i min_{p allowed} min_{u in p} (cost_p(u) - lambda^T B_i u)`
//! (plus `min(0, lambda_j hi_j)` per MILP3 slack column) bounds every point of the node from
//! below, and restricting thruster `i` to piece `p` replaces its term by that piece's. At the
//! node LP's optimal duals, `L` equals the LP bound, so a piece whose restricted bound reaches the
//! incumbent can be removed without losing the optimum.

use super::{MilpAllocator, FORCED_OFF};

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
}

impl Lagrangian {
    pub(super) fn new(n: usize, m: usize, pieces: usize) -> Lagrangian {
        Lagrangian {
            lambda: vec![0.0; m],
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
        if self.row_tolerance.is_some() {
            let slack_start = self.n * self.lp.columns_per_thruster;
            for j in 0..self.m {
                // Slack column -e_j in [0, hi]: min over it of (0 - lambda^T (-e_j)) s.
                total += (lg.lambda[j] * self.lp.hi[slack_start + j]).min(0.0);
            }
        }
        let m = self.m;
        let a = self.lp.a.as_slice();
        for i in 0..self.n {
            let start = i * self.lp.columns_per_thruster * m;
            let priced: f64 = (0..m).map(|r| lg.lambda[r] * a[start + r]).sum();
            let reduced = self.k1 - priced;
            let mask = self.node_masks[i];
            let mut best = if mask == FORCED_OFF {
                0.0
            } else {
                f64::INFINITY
            };
            for (p, piece) in self.pieces.iter().enumerate() {
                let value = piece.fixed_cost + (reduced * piece.lo).min(reduced * piece.hi);
                lg.piece_bound[i * p_count + p] = value;
                if mask & (1 << p) != 0 {
                    best = best.min(value);
                }
            }
            lg.thruster_bound[i] = best;
            total += best;
        }
        lg.total = total;
    }

    /// Lagrangian bound of the node with thruster `i` restricted to piece `p`.
    pub(super) fn piece_lower_bound(&self, i: usize, p: usize) -> f64 {
        let lg = &self.lagrangian;
        lg.total - lg.thruster_bound[i] + lg.piece_bound[i * self.pieces.len() + p]
    }

    /// Removes the pieces whose Lagrangian bound reaches the cut-off. Returns (changed, empty):
    /// whether a mask shrank and whether some thruster has no piece left (node pruned).
    pub(super) fn eliminate_pieces(&mut self) -> (bool, bool) {
        let cutoff = self.cutoff();
        let mut changed = false;
        for i in 0..self.n {
            let mask = self.node_masks[i];
            if mask == FORCED_OFF {
                continue;
            }
            let mut kept = mask;
            for p in 0..self.pieces.len() {
                if mask & (1 << p) != 0 && self.piece_lower_bound(i, p) >= cutoff {
                    kept &= !(1 << p);
                }
            }
            if kept == 0 {
                return (true, true);
            }
            if kept != mask {
                self.stats.eliminated += (mask ^ kept).count_ones() as usize;
                self.node_masks[i] = kept;
                changed = true;
            }
        }
        (changed, false)
    }
}
