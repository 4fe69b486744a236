//! Bound propagation over the wrench rows (eq. 2.20, or eq. 2.19 for MILP3) at every node, before
//! its LP (see the module documentation of [`super`]). (The row cuts of [`super::bounds`] add
//! too little to pay for their propagation.)
//!
//! Each available thruster's thrust lies in the hull `[lo_i, hi_i]` of its allowed pieces. A row
//! `sum_i a_i u_i` that must hit `[t_lo, t_hi]` can then only do so when
//! `sum_i min(a_i lo_i, a_i hi_i) <= t_hi` and `sum_i max(a_i lo_i, a_i hi_i) >= t_lo`; otherwise
//! the node is infeasible and closed without an LP. Otherwise every thruster's thrust is confined
//! to what the others leave (`a_i u_i >= t_lo - sum_{j != i} max_j` and
//! `a_i u_i <= t_hi - sum_{j != i} min_j`), and pieces outside that interval are removed. Both
//! steps only drop points that violate a row, so the node's optimum is kept (the search stays
//! exact); a few rounds run, each on the intervals the last one tightened. Stage 1 propagates
//! only on the plain node LP (large wrenches), not on the one with cut rows (small wrenches);
//! MILP2 (no cut rows) always.

use super::{MilpAllocator, Piece, FORCED_OFF};

/// Propagation rounds per node (each costs `O(rows n)`).
const ROUNDS: usize = 1;
/// Slack, relative to the row scale, granted to every comparison (LP round-off; only ever makes
/// the test weaker, never wrongly infeasible).
const TOLERANCE: f64 = 1e-7;

/// Thrust interval of every thruster during the propagation, and the nonzero entries of each
/// wrench row (row `r` holds `count[r]` entries from `r n`).
#[derive(Debug, Clone)]
pub(super) struct Domains {
    lo: Vec<f64>,
    hi: Vec<f64>,
    n: usize,
    count: Vec<usize>,
    thruster: Vec<usize>,
    coefficient: Vec<f64>,
    /// Hull `[mask_lo, mask_hi]` of the pieces of every mask (`[0, 0]` for no piece).
    mask_lo: Vec<f64>,
    mask_hi: Vec<f64>,
}

impl Domains {
    pub(super) fn new(b: &nalgebra::DMatrix<f64>, pieces: &[Piece]) -> Domains {
        let (m, n) = b.shape();
        let hull = |mask: usize| {
            let chosen = pieces
                .iter()
                .enumerate()
                .filter(|(p, _)| mask & (1 << p) != 0);
            let lo = chosen
                .clone()
                .map(|(_, q)| q.lo)
                .fold(f64::INFINITY, f64::min);
            let hi = chosen.map(|(_, q)| q.hi).fold(f64::NEG_INFINITY, f64::max);
            if mask == 0 {
                (0.0, 0.0)
            } else {
                (lo, hi)
            }
        };
        let masks = 1usize << pieces.len();
        let mut domains = Domains {
            lo: vec![0.0; n],
            hi: vec![0.0; n],
            n,
            count: vec![0; m],
            thruster: vec![0; m * n],
            coefficient: vec![0.0; m * n],
            mask_lo: (0..masks).map(|mask| hull(mask).0).collect(),
            mask_hi: (0..masks).map(|mask| hull(mask).1).collect(),
        };
        domains.set_matrix(b);
        domains
    }

    /// Stores the nonzero entries of `b` (allocation-free: same shape as at construction).
    pub(super) fn set_matrix(&mut self, b: &nalgebra::DMatrix<f64>) {
        let n = self.n;
        for r in 0..self.count.len() {
            let mut count = 0;
            for i in 0..n {
                let a = b[(r, i)];
                if a.abs() > 1e-12 {
                    self.thruster[r * n + count] = i;
                    self.coefficient[r * n + count] = a;
                    count += 1;
                }
            }
            self.count[r] = count;
        }
    }
}

impl MilpAllocator {
    /// Propagates the rows over the node in `node_masks`, removing pieces no feasible point can
    /// use. Returns false when the node is infeasible.
    pub(super) fn propagate(&mut self) -> bool {
        if self.active_lp == super::LpKind::Cuts && self.lp.cut_rows > 0 {
            // Small wrenches (the row cuts are on): every row is far inside its reach, and
            // propagating cost more than the pieces it removed (ref24 uniform +-1: 8 % more
            // instructions with it; scenario 1 runs on the plain LP and gains 13 %).
            return true;
        }
        self.load_domains();
        let mut tightened_any = false;
        for _ in 0..ROUNDS {
            let mut tightened = false;
            for r in 0..self.lp.wrench_rows {
                let (t_lo, t_hi) = self.row_interval(r);
                match self.propagate_row(r, false, t_lo, t_hi) {
                    None => return false,
                    Some(changed) => tightened |= changed,
                }
            }
            tightened_any |= tightened;
            if !tightened {
                break;
            }
        }
        // Untightened domains are the hulls of the allowed pieces: no piece lies outside.
        !tightened_any || self.drop_pieces_outside_domains()
    }

    /// The hull of every thruster's allowed pieces.
    fn load_domains(&mut self) {
        for i in 0..self.n {
            let mask = self.node_masks[i] as usize;
            self.domains.lo[i] = self.domains.mask_lo[mask];
            self.domains.hi[i] = self.domains.mask_hi[mask];
        }
    }

    /// One row: None when it cannot be met, else whether some domain shrank.
    fn propagate_row(&mut self, r: usize, absolute: bool, t_lo: f64, t_hi: f64) -> Option<bool> {
        let d = &mut self.domains;
        let terms = r * d.n..r * d.n + d.count[r];
        let (mut min_sum, mut max_sum, mut widest) = (0.0, 0.0, 0.0);
        for k in terms.clone() {
            let i = d.thruster[k];
            let a = if absolute {
                d.coefficient[k].abs()
            } else {
                d.coefficient[k]
            };
            let (x, y) = ordered(a * d.lo[i], a * d.hi[i]);
            min_sum += x;
            max_sum += y;
            widest = if y - x > widest { y - x } else { widest };
        }
        let target_scale = if t_hi.is_finite() { t_hi.abs() } else { 0.0 };
        let scale = 1.0 + max_sum.abs() + min_sum.abs() + t_lo.abs() + target_scale;
        let tol = TOLERANCE * scale;
        let (room_low, room_high) = (max_sum - t_lo + tol, t_hi + tol - min_sum);
        if room_low < 0.0 || room_high < 0.0 {
            return None;
        }
        // A thruster's interval shrinks only when the room is below its own swing.
        if room_low >= widest && room_high >= widest {
            return Some(false);
        }
        let mut changed = false;
        for k in terms {
            let i = d.thruster[k];
            let a = if absolute {
                d.coefficient[k].abs()
            } else {
                d.coefficient[k]
            };
            let (lo, hi) = (d.lo[i], d.hi[i]);
            let (x, y) = ordered(a * lo, a * hi);
            // a u_i >= y - room_low and a u_i <= x + room_high: what the others leave.
            let (low, high) = (y - room_low, x + room_high);
            let (u_low, u_high) = if a > 0.0 {
                (low / a, high / a)
            } else {
                (high / a, low / a)
            };
            if u_low > lo || u_high < hi {
                let new_lo = if u_low > lo { u_low } else { lo };
                let new_hi = if u_high < hi { u_high } else { hi };
                if new_lo > new_hi {
                    return None;
                }
                d.lo[i] = new_lo;
                d.hi[i] = new_hi;
                changed = true;
            }
        }
        Some(changed)
    }

    /// Removes every piece that misses its thruster's propagated interval. False when some
    /// thruster keeps none.
    fn drop_pieces_outside_domains(&mut self) -> bool {
        for i in 0..self.n {
            let mask = self.node_masks[i];
            if mask == FORCED_OFF {
                continue;
            }
            let (lo, hi) = (self.domains.lo[i], self.domains.hi[i]);
            let mut kept = mask;
            for p in super::pieces_of(mask) {
                let piece = &self.pieces[p];
                if piece.hi < lo || piece.lo > hi {
                    kept &= !(1 << p);
                }
            }
            if kept == 0 {
                return false;
            }
            if kept != mask {
                self.stats.propagated += (mask ^ kept).count_ones() as usize;
                self.node_masks[i] = kept;
            }
        }
        true
    }
}

/// `(min, max)` of two finite numbers.
fn ordered(x: f64, y: f64) -> (f64, f64) {
    if x <= y {
        (x, y)
    } else {
        (y, x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::alloc::{AllocContext, Method};
    use crate::geometry::Geometry;
    use crate::settings::TmfSettings;
    use nalgebra::DVector;

    fn milp1_ref24() -> MilpAllocator {
        let geometry = Geometry::load("ref24").unwrap();
        let ctx = AllocContext::new(&geometry, &TmfSettings::default());
        MilpAllocator::new(Method::Milp, &ctx).unwrap()
    }

    #[test]
    fn a_large_force_forces_every_pushing_thruster_on() {
        // Fx = 35 N from the four +x thrusters of ref24 (T3, T4, T7, T8; u_max = 10 N): the other
        // three give at most 30 N, so each must give at least 5 N, and none may be off.
        let mut milp = milp1_ref24();
        let mut t = DVector::zeros(6);
        t[0] = 35.0;
        milp.use_lp(crate::alloc::milp::LpKind::Plain);
        milp.available.fill(true);
        milp.set_wrench_rows(&t);
        milp.node_masks.fill(milp.clean_mask);
        assert!(milp.propagate());
        let off = 1u8 << milp.off_piece();
        for i in 0..24 {
            let pushing = [2, 3, 6, 7].contains(&i);
            assert_eq!(milp.node_masks[i] & off == 0, pushing, "thruster {}", i + 1);
        }
        assert!(
            (milp.domains.lo[2] - 5.0).abs() < 1e-4,
            "{}",
            milp.domains.lo[2]
        );
        // With T8 failed, 35 N is out of reach: the node is closed without an LP.
        milp.node_masks.fill(milp.clean_mask);
        milp.node_masks[7] = FORCED_OFF;
        assert!(!milp.propagate());
    }
}
