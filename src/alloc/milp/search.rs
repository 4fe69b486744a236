//! The branch-and-bound of the MILP allocator: node stack, node LPs on warm bases, incumbent
//! heuristics and branching (see the module documentation of [`super`]).

use super::bounds::PenaltyOutcome;
use super::{LpKind, MilpAllocator, FORCED_OFF, NO_PIECE, PRUNE_TOLERANCE};
use crate::solver::{Basis, LpProblem, LpSolver, LpStatus};
use nalgebra::DVector;

/// How a solve's search ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum SearchEnd {
    /// Proven optimum in the incumbent.
    Optimal,
    /// The root relaxation is infeasible: outside the controllability envelope.
    RootInfeasible,
    /// The relaxation is feasible but no point of the semi-continuous set is.
    NoSolution,
    /// Some node LP failed on every backend; the incumbent (if any) is not proven optimal.
    LpFailed,
    /// `milp_node_limit` node LPs were solved before optimality was proven.
    NodeLimit,
}

/// How one stage (one branch-and-bound over a root mask) ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum StageEnd {
    /// Every node was solved or pruned.
    Complete,
    RootInfeasible,
    NodeLimit,
}

/// How the processing of one node ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum NodeEnd {
    /// Pruned, infeasible or solved exactly.
    Closed,
    /// Children were pushed.
    Branched,
    RootInfeasible,
    /// The node budget ran out before this node was finished.
    OutOfBudget,
}

/// Node stack with preallocated storage: node `k` is `masks[k n .. (k + 1) n]`
/// (allowed pieces per thruster, one bit each), a lower bound and the basis to start from.
/// The bounds are kept in blocks of [`BLOCK`] slots with each block's minimum, so that finding the
/// open node with the smallest bound scans the block minima and one block rather than every open
/// node (a full scan per node was a sixth of the search on hard small wrenches, with thousands of
/// open nodes). Slots at and above `len` hold `+inf`.
#[derive(Debug, Clone)]
pub(super) struct NodeStack {
    n: usize,
    masks: Vec<u8>,
    lower_bounds: Vec<f64>,
    block_minima: Vec<f64>,
    bases: Vec<Basis>,
    len: usize,
}

/// Slots per block of [`NodeStack`]'s bounds.
const BLOCK: usize = 64;

impl NodeStack {
    pub(super) fn new(n: usize, capacity: usize, rows: usize, columns: usize) -> NodeStack {
        NodeStack {
            n,
            masks: vec![0; n * capacity],
            lower_bounds: vec![f64::INFINITY; capacity],
            block_minima: vec![f64::INFINITY; capacity.div_ceil(BLOCK)],
            bases: (0..capacity)
                .map(|_| Basis::with_capacity(rows, columns))
                .collect(),
            len: 0,
        }
    }

    pub(super) fn len(&self) -> usize {
        self.len
    }

    /// Drops every open node.
    pub(super) fn clear(&mut self) {
        self.lower_bounds[..self.len].fill(f64::INFINITY);
        self.block_minima[..self.len.div_ceil(BLOCK)].fill(f64::INFINITY);
        self.len = 0;
    }

    /// Pushes `masks` with the thrusters in `fix` fixed to their pieces. Returns false when
    /// full, which the documented capacity rules out.
    fn push(&mut self, masks: &[u8], fix: &[(usize, u8)], bound: f64, basis: &Basis) -> bool {
        if self.len == self.lower_bounds.len() {
            return false;
        }
        let slot = &mut self.masks[self.len * self.n..(self.len + 1) * self.n];
        slot.copy_from_slice(masks);
        for &(i, piece) in fix {
            slot[i] = 1 << piece;
        }
        self.lower_bounds[self.len] = bound;
        let block = &mut self.block_minima[self.len / BLOCK];
        *block = block.min(bound);
        self.bases[self.len].copy_from(basis);
        self.len += 1;
        true
    }

    pub(super) fn capacity(&self) -> usize {
        self.lower_bounds.len()
    }

    /// Moves the open node with the smallest lower bound (the most recently pushed among equal
    /// ones) to the top of the stack.
    fn raise_best(&mut self) {
        let Some(top) = self.len.checked_sub(1) else {
            return;
        };
        let minima = &self.block_minima[..=top / BLOCK];
        let smallest = smallest_value(minima);
        let block = minima.iter().rposition(|&v| v == smallest).unwrap_or(0);
        let start = block * BLOCK;
        let end = (start + BLOCK).min(self.len);
        let best = self.lower_bounds[start..end]
            .iter()
            .rposition(|&v| v == smallest)
            .map_or(top, |k| start + k);
        if best >= top {
            return;
        }
        let n = self.n;
        let (head, tail) = self.masks.split_at_mut(top * n);
        head[best * n..(best + 1) * n].swap_with_slice(&mut tail[..n]);
        self.lower_bounds.swap(best, top);
        self.bases.swap(best, top);
        self.refresh_block(best / BLOCK);
        self.refresh_block(top / BLOCK);
    }

    /// Pops the top node into `masks` and `basis`, returning its lower bound.
    fn pop(&mut self, masks: &mut [u8], basis: &mut Basis) -> Option<f64> {
        self.len = self.len.checked_sub(1)?;
        let bound = std::mem::replace(&mut self.lower_bounds[self.len], f64::INFINITY);
        self.refresh_block(self.len / BLOCK);
        masks.copy_from_slice(&self.masks[self.len * self.n..(self.len + 1) * self.n]);
        // The slot is free now: its buffers take the caller's old basis (same capacity).
        std::mem::swap(basis, &mut self.bases[self.len]);
        Some(bound)
    }

    /// Recomputes the minimum of `block` over its open slots.
    fn refresh_block(&mut self, block: usize) {
        let start = block * BLOCK;
        let end = (start + BLOCK).min(self.len.max(start));
        self.block_minima[block] = smallest_value(&self.lower_bounds[start..end]);
    }
}

/// The smallest of `values` (+inf for none; no NaN expected), in four lanes so that the
/// compiler can use vector minima.
fn smallest_value(values: &[f64]) -> f64 {
    let mut lanes = [f64::INFINITY; 4];
    let chunks = values.chunks_exact(4);
    let rest = chunks.remainder();
    for chunk in chunks {
        for (lane, &v) in lanes.iter_mut().zip(chunk) {
            *lane = if v < *lane { v } else { *lane };
        }
    }
    for &v in rest {
        lanes[0] = if v < lanes[0] { v } else { lanes[0] };
    }
    lanes
        .into_iter()
        .fold(f64::INFINITY, |a, b| if b < a { b } else { a })
}

impl MilpAllocator {
    /// Lexicographic branch-and-bound: stage 1 without the dead-zone piece, stage 2 with it only
    /// when stage 1 proves that no assignment without it exists.
    pub(super) fn search(&mut self, t: &DVector<f64>) -> SearchEnd {
        self.stats = Default::default();
        self.use_lp(LpKind::Cuts);
        self.incumbent.cost = f64::INFINITY;
        self.incumbent.piece.fill(NO_PIECE);
        self.set_wrench_rows(t);
        let mut lp_failed = false;
        // Stage 1: no dead-zone piece, row cuts on. A root infeasible only because of the cuts
        // (or outside the envelope, which stage 2 then shows) goes on to stage 2.
        self.ceiling = f64::INFINITY;
        self.carried_incumbent.cost = f64::INFINITY;
        if self.set_row_cuts(true) {
            self.prepare_cut_candidates();
            self.choose_stage1_lp(t);
            self.try_carried_assignment();
            match self.branch_and_bound(self.clean_mask, &mut lp_failed) {
                StageEnd::NodeLimit => {
                    self.fall_back_to_carried();
                    return SearchEnd::NodeLimit;
                }
                StageEnd::RootInfeasible | StageEnd::Complete => {}
            }
        }
        if !self.incumbent.cost.is_finite() && !lp_failed {
            self.stats.dead_zone_stage = true;
            self.use_lp(LpKind::Stage2);
            self.set_wrench_rows(t);
            self.set_row_cuts(false);
            match self.branch_and_bound(self.full_mask, &mut lp_failed) {
                StageEnd::RootInfeasible => return SearchEnd::RootInfeasible,
                StageEnd::NodeLimit => return SearchEnd::NodeLimit,
                StageEnd::Complete => {}
            }
        }
        self.fall_back_to_carried();
        if tracing() {
            eprintln!("stats {:?}", self.stats);
        }
        match (lp_failed, self.incumbent.cost.is_finite()) {
            (true, _) => SearchEnd::LpFailed,
            (false, true) => SearchEnd::Optimal,
            (false, false) => SearchEnd::NoSolution,
        }
    }

    /// Makes the node LP of `kind` the running one; its thruster columns are rewritten at the
    /// next node.
    pub(super) fn use_lp(&mut self, kind: LpKind) {
        if kind != self.active_lp {
            let next = self.parked_lps[kind as usize]
                .take()
                .expect("every inactive node LP is parked");
            let previous = std::mem::replace(&mut self.lp, next);
            self.parked_lps[self.active_lp as usize] = Some(previous);
            self.active_lp = kind;
            self.solver_has_matrix = false;
        }
        self.written_masks.fill(super::UNWRITTEN);
    }

    /// Chooses stage 1's node LP (after the row cuts and the cut candidates are set on the
    /// LP with cut rows): the root relaxation is solved without cut rows, and when its optimum
    /// meets every single-row and combination cut, the cuts would not change the root and the
    /// search runs on the smaller LP (large wrenches, whose rows are far from the dead zone),
    /// starting from that root basis; otherwise on the LP with the cut rows, from a cold root.
    fn choose_stage1_lp(&mut self, t: &DVector<f64>) {
        if self.lp.cut_rows == 0 {
            return;
        }
        self.use_lp(LpKind::Plain);
        self.set_wrench_rows(t);
        self.set_root_masks(self.clean_mask);
        self.probe_basis.clear();
        std::mem::swap(&mut self.basis, &mut self.probe_basis);
        self.set_node_columns();
        let optimal = self.solve_node_lp().0 == LpStatus::Optimal;
        std::mem::swap(&mut self.basis, &mut self.probe_basis);
        if !(optimal && self.probe_point_meets_the_cuts()) {
            self.use_lp(LpKind::Cuts);
        }
    }

    /// True when the plain LP's point meets every row cut of the (parked) LP with cut rows and
    /// every combination candidate.
    fn probe_point_meets_the_cuts(&mut self) -> bool {
        self.store_lp_thrusts();
        let Some(cuts_lp) = self.parked_lps[LpKind::Cuts as usize].as_ref() else {
            return false;
        };
        let (m, k) = (cuts_lp.wrench_rows, cuts_lp.columns_per_thruster);
        let holds = |lhs: f64, psi: f64| lhs >= psi - 1e-9 * (1.0 + psi);
        let single_rows_hold = (0..cuts_lp.cut_rows).all(|r| {
            let lhs: f64 = (0..self.n)
                .map(|i| cuts_lp.a[(m + r, i * k)] * self.node_u[i])
                .sum();
            holds(lhs, cuts_lp.b[m + r])
        });
        single_rows_hold && self.combination_cuts_hold_at(&self.node_u)
    }

    /// One branch-and-bound from the root where every available thruster may take
    /// the pieces of `root_mask`.
    fn branch_and_bound(&mut self, root_mask: u8, lp_failed: &mut bool) -> StageEnd {
        self.set_root_masks(root_mask);
        self.stack.clear();
        // The root starts cold, or on the plain LP from the probe's basis, itself solved cold:
        // the result must not depend on earlier solves (in optimum ties the LP vertex, and with
        // it the search path, depends on the start basis).
        let start = match self.active_lp {
            LpKind::Plain => &self.probe_basis,
            LpKind::Cuts | LpKind::Stage2 => &self.cold_basis,
        };
        self.stack
            .push(&self.node_masks, &[], f64::NEG_INFINITY, start);
        let mut is_root = true;
        let mut last = NodeEnd::Closed;
        loop {
            // Plunging best-first: after a branching the best child (on top) is next; after a
            // closed node the open node with the lowest bound, while the stack keeps room for a
            // depth-first search from any node.
            if last != NodeEnd::Branched
                && self.stack.len() + self.stack_reserve <= self.stack.capacity()
            {
                self.stack.raise_best();
            }
            let Some(lower_bound) = self.stack.pop(&mut self.node_masks, &mut self.basis) else {
                break;
            };
            if lower_bound >= self.cutoff() {
                continue;
            }
            if self.node_limit > 0 && self.stats.nodes as u64 >= self.node_limit {
                self.stats.node_limit_reached = true;
                return StageEnd::NodeLimit;
            }
            last = self.process_node(std::mem::replace(&mut is_root, false), lp_failed);
            match last {
                NodeEnd::RootInfeasible => return StageEnd::RootInfeasible,
                NodeEnd::OutOfBudget => return StageEnd::NodeLimit,
                NodeEnd::Closed | NodeEnd::Branched => {}
            }
        }
        StageEnd::Complete
    }

    /// Solves one node (again after each reduced-cost fixing) and branches or closes it.
    ///
    /// Only the root's first relaxation can show that the wrench is outside the envelope: once
    /// pieces were removed against the cut-off, an infeasible root means that no assignment is
    /// cheaper than the incumbent (with `u_dead = u_max` every fixing leaves a point piece, so
    /// this is common there), and the node is closed like any other.
    fn process_node(&mut self, is_root: bool, lp_failed: &mut bool) -> NodeEnd {
        let mut rounded = !is_root;
        let mut cut_rounds = if is_root { self.cut_rounds() } else { 0 };
        let mut first_pass = true;
        loop {
            let envelope_test = is_root && std::mem::replace(&mut first_pass, false);
            if self.node_limit > 0 && self.stats.nodes as u64 >= self.node_limit {
                // Re-solves count as nodes: out of budget, the node stays unexplored.
                self.stats.node_limit_reached = true;
                return NodeEnd::OutOfBudget;
            }
            if !self.propagate() {
                self.stats.propagation_closed += 1;
                return match envelope_test {
                    true => NodeEnd::RootInfeasible,
                    false => NodeEnd::Closed,
                };
            }
            self.stats.nodes += 1;
            let constant = self.set_node_columns();
            self.solver.set_objective_limit(self.cutoff() - constant);
            let (status, objective) = self.solve_node_lp();
            match status {
                LpStatus::Optimal => {}
                LpStatus::Failed if self.node_lp_above_cutoff => {
                    self.stats.cut_off += 1;
                    return NodeEnd::Closed;
                }
                LpStatus::Infeasible if envelope_test => return NodeEnd::RootInfeasible,
                LpStatus::Infeasible => return NodeEnd::Closed,
                LpStatus::Failed => {
                    *lp_failed = true;
                    return NodeEnd::Closed;
                }
            }
            let bound = objective + constant;
            if is_root && tracing() {
                eprintln!("root bound {bound:.6}");
            }
            if bound >= self.cutoff() {
                self.stats.cut_off += 1;
                return NodeEnd::Closed;
            }
            if cut_rounds > 0 {
                cut_rounds -= 1;
                self.cut_round += 1;
                if self.separate_root_cuts() {
                    self.stats.cut_rounds += 1;
                    continue;
                }
                cut_rounds = 0;
            }
            let branch_on = self.examine_node(bound);
            if !rounded && branch_on.is_some() {
                // The heuristic's LP overwrites the point and the duals: solve the root again
                // (from its restored optimal basis, no pivots) with the new incumbent.
                rounded = true;
                self.round_root_vertex();
                continue;
            }
            let Some(i) = branch_on else {
                return NodeEnd::Closed;
            };
            if bound >= self.cutoff() {
                return NodeEnd::Closed;
            }
            self.lagrangian_bounds();
            match self.eliminate_pieces() {
                (_, true) => return NodeEnd::Closed,
                (true, false) => continue,
                (false, false) => match self.penalty_fixing(i, bound) {
                    PenaltyOutcome::Closed => return NodeEnd::Closed,
                    PenaltyOutcome::Fixed => continue,
                    PenaltyOutcome::Branch(i) => {
                        self.push_children(i, bound);
                        return NodeEnd::Branched;
                    }
                },
            }
        }
    }
    /// Cut-off for node bounds: the incumbent minus the relative tolerance, or the previous
    /// solve's assignment plus the tolerance when that is lower (a ceiling that only removes
    /// nodes which cannot hold an assignment as cheap as it, so ties are still found).
    pub(super) fn cutoff(&self) -> f64 {
        let cost = self.incumbent.cost;
        let own = if cost.is_finite() {
            cost - PRUNE_TOLERANCE * cost.abs().max(1.0)
        } else {
            f64::INFINITY
        };
        let ceiling = if self.ceiling.is_finite() {
            self.ceiling + PRUNE_TOLERANCE * self.ceiling.abs().max(1.0)
        } else {
            f64::INFINITY
        };
        own.min(ceiling)
    }

    /// Without an own incumbent, the search falls back to the previous solve's assignment (only
    /// possible when the node limit stopped it: otherwise it finds one at most as expensive).
    fn fall_back_to_carried(&mut self) {
        if !self.incumbent.cost.is_finite() && self.carried_incumbent.cost.is_finite() {
            std::mem::swap(&mut self.incumbent, &mut self.carried_incumbent);
        }
    }

    /// True when some thruster of the incumbent is in the dead-zone piece.
    pub(super) fn incumbent_has_dead_piece(&self) -> bool {
        self.incumbent
            .piece
            .iter()
            .any(|&p| p != NO_PIECE && self.pieces[p as usize].dead)
    }

    /// Right-hand side of the wrench rows: `T` (eq. 2.20 with p = 0), or for MILP3 the lower end
    /// of each row's tolerated interval, the slack's upper bound being the interval's width.
    pub(super) fn set_wrench_rows(&mut self, t: &DVector<f64>) {
        let slack_start = self.n * self.lp.columns_per_thruster;
        for j in 0..self.lp.wrench_rows {
            let target = t[j];
            let Some(tolerance) = &self.row_tolerance else {
                self.lp.b[j] = target;
                continue;
            };
            let tol = tolerance[j];
            let (lower, upper) = if target >= 0.0 {
                ((target - tol).max(0.0), target)
            } else {
                (target, (target + tol).min(0.0))
            };
            self.lp.b[j] = lower;
            let column = slack_start + j;
            self.lp.lo[column] = 0.0;
            self.lp.hi[column] = upper - lower;
            self.lp.c[column] = 0.0;
        }
    }

    /// Writes bounds and costs of the node in `node_masks` (only for thrusters whose mask
    /// changed since the last write); returns the constant cost term.
    fn set_node_columns(&mut self) -> f64 {
        let mut constant = 0.0;
        for i in 0..self.n {
            let mask = self.node_masks[i];
            if mask != self.written_masks[i] {
                self.written_constants[i] = self.write_thruster_columns(i, mask);
                self.written_masks[i] = mask;
            }
            constant += self.written_constants[i];
        }
        constant
    }

    /// Writes the columns of thruster `i` for the allowed pieces `mask`; returns their constant
    /// cost term.
    fn write_thruster_columns(&mut self, i: usize, mask: u8) -> f64 {
        let k = self.lp.columns_per_thruster;
        let columns = i * k..(i + 1) * k;
        let lo = &mut self.lp.lo[columns.clone()];
        let hi = &mut self.lp.hi[columns.clone()];
        let c = &mut self.lp.c[columns];
        if mask == FORCED_OFF {
            lo.fill(0.0);
            hi.fill(0.0);
            c.fill(0.0);
            return 0.0;
        }
        let envelope = &self.envelopes[mask as usize];
        // The first column carries the envelope's start point as its lower bound; column `s`
        // spans segment `s` (columns beyond the envelope's segments are fixed at zero).
        for (s, ((lo, hi), c)) in lo.iter_mut().zip(hi).zip(c).enumerate() {
            let start = if s == 0 { envelope.start_u } else { 0.0 };
            *lo = start;
            (*hi, *c) = match envelope.segments.get(s) {
                Some(segment) => (start + segment.width, segment.slope),
                None => (start, 0.0),
            };
        }
        let mut constant = envelope.start_cost;
        if let Some(first) = envelope.segments.first() {
            constant -= first.slope * envelope.start_u;
        }
        constant
    }

    /// Every available thruster may take the pieces of `root_mask`.
    fn set_root_masks(&mut self, root_mask: u8) {
        for (mask, &available) in self.node_masks.iter_mut().zip(&self.available) {
            *mask = if available { root_mask } else { FORCED_OFF };
        }
    }

    /// Copies every thruster's thrust at the current LP point into `node_u`.
    pub(super) fn store_lp_thrusts(&mut self) {
        for i in 0..self.n {
            self.node_u[i] = self.lp_thrust(i);
        }
    }

    /// Thrust of thruster `i` at the current LP point.
    pub(super) fn lp_thrust(&self, i: usize) -> f64 {
        let k = self.lp.columns_per_thruster;
        if k == 1 {
            // The one-term sum `-0.0 + x_i` is `x_i`, bit for bit.
            return self.lp.x[i];
        }
        self.lp.x[i * k..(i + 1) * k].iter().sum()
    }

    /// Solves the node LP from `self.basis` on the dual simplex, falling back to the primal
    /// simplex and then to the interior-point backend.
    fn solve_node_lp(&mut self) -> (LpStatus, f64) {
        let problem = LpProblem {
            a: &self.lp.a,
            b: &self.lp.b,
            c: &self.lp.c,
            lo: &self.lp.lo,
            hi: &self.lp.hi,
        };
        self.lp_generation += 1;
        if self.solver_has_matrix {
            self.solver.matrix_unchanged();
        }
        self.solver_has_matrix = true;
        let mut outcome = self
            .solver
            .solve_warm(&problem, &mut self.basis, &mut self.lp.x);
        self.stats.lp_solves += 1;
        self.stats.pivots += outcome.iterations;
        self.lagrangian.has_duals = false;
        self.node_lp_above_cutoff = self.solver.stopped_above_limit();
        if self.node_lp_above_cutoff {
            return (outcome.status, outcome.objective);
        }
        if outcome.status == LpStatus::Optimal {
            if let Some(duals) = self.solver.duals() {
                self.lagrangian.lambda[..duals.len()].copy_from_slice(duals);
                self.lagrangian.has_duals = true;
            }
        } else if outcome.status == LpStatus::Failed {
            self.stats.backup_solves += 1;
            outcome = self.backup.solve(&problem, &mut self.lp.x);
            if outcome.status == LpStatus::Failed {
                outcome = self.backup_interior.solve(&problem, &mut self.lp.x);
            }
        }
        (outcome.status, outcome.objective)
    }

    /// Offers the LP point as incumbent and returns the thruster to branch on (None when the
    /// envelope prices every thrust exactly, i.e. the node is solved).
    fn examine_node(&mut self, bound: f64) -> Option<usize> {
        let exact_tolerance = PRUNE_TOLERANCE * bound.abs().max(1.0);
        let mut all_in_pieces = true;
        let mut true_cost = 0.0;
        let mut worst: Option<(usize, f64)> = None;
        for i in 0..self.n {
            let u = self.lp_thrust(i);
            let mask = self.node_masks[i];
            let (piece, cost, snapped) = if mask == FORCED_OFF {
                (NO_PIECE, 0.0, 0.0)
            } else if let Some(found) = self.cheapest_piece(u, mask) {
                found
            } else if mask.count_ones() == 1 {
                // A fixed thruster is inside its piece up to LP round-off beyond the snap.
                let p = mask.trailing_zeros() as usize;
                let snapped = u.clamp(self.pieces[p].lo, self.pieces[p].hi);
                (p as u8, self.pieces[p].cost(self.k1, snapped), snapped)
            } else {
                all_in_pieces = false;
                (NO_PIECE, 0.0, u)
            };
            if mask.count_ones() > 1 {
                let gap = match piece {
                    NO_PIECE => f64::INFINITY,
                    _ => cost - self.envelopes[mask as usize].at(u),
                };
                if gap > exact_tolerance && worst.map_or(true, |(_, g)| gap > g) {
                    worst = Some((i, gap));
                }
            }
            self.node_u[i] = snapped;
            self.node_piece[i] = piece;
            true_cost += cost;
        }
        if all_in_pieces && true_cost < self.incumbent.cost {
            self.incumbent.u.copy_from_slice(&self.node_u);
            self.incumbent.piece.copy_from_slice(&self.node_piece);
            self.incumbent.cost = true_cost;
            if tracing() {
                eprintln!(
                    "incumbent {true_cost:.6} at node {} lp {}",
                    self.stats.nodes, self.stats.lp_solves
                );
            }
        }
        worst.map(|(i, _)| i)
    }

    /// Solves the LP with every available thruster fixed to the piece in `heuristic_piece` and
    /// offers the result as incumbent (the node masks are restored afterwards).
    fn try_fixed_pieces(&mut self) {
        self.saved_masks.copy_from_slice(&self.node_masks);
        for i in 0..self.n {
            let p = self.heuristic_piece[i];
            self.node_masks[i] = if self.available[i] && p != NO_PIECE {
                1 << p
            } else {
                FORCED_OFF
            };
        }
        std::mem::swap(&mut self.basis, &mut self.heuristic_basis);
        self.set_node_columns();
        if self.solve_node_lp().0 == LpStatus::Optimal {
            self.examine_node(0.0);
        }
        std::mem::swap(&mut self.basis, &mut self.heuristic_basis);
        self.node_masks.copy_from_slice(&self.saved_masks);
    }

    /// First incumbent candidate: the previous solve's pieces, for the same availability.
    fn try_carried_assignment(&mut self) {
        let carried = &self.carried;
        let fits = carried.valid
            && carried.available == self.available
            && carried
                .piece
                .iter()
                .all(|&p| p == NO_PIECE || !self.pieces[p as usize].dead);
        if !fits {
            return;
        }
        self.heuristic_piece.copy_from_slice(&self.carried.piece);
        self.heuristic_basis.clear();
        self.try_fixed_pieces();
        // Kept aside as a ceiling, not as the incumbent: which of several equally cheap optima
        // is returned must not depend on the previous solve.
        if self.incumbent.cost.is_finite() {
            self.ceiling = self.incumbent.cost;
            std::mem::swap(&mut self.incumbent, &mut self.carried_incumbent);
            self.incumbent.cost = f64::INFINITY;
        }
    }

    /// Rounds the root LP vertex: thrusts in a piece keep it; a thrust below `u_dead` outside
    /// every piece is lifted by `u_dead` together with its antagonist (counter-thrust, eq. 2.36:
    /// the wrench is unchanged), or switched off without one; the LP with those pieces fixed
    /// polishes the result.
    fn round_root_vertex(&mut self) {
        let on = self.on_piece();
        self.heuristic_piece.fill(NO_PIECE);
        for i in 0..self.n {
            if !self.available[i] {
                continue;
            }
            let u = self.lp_thrust(i);
            let inside = self.cheapest_piece(u, self.node_masks[i]);
            self.heuristic_piece[i] = match inside {
                Some((p, _, _)) => p,
                None => self.off_piece(),
            };
        }
        for i in 0..self.n {
            let u = self.lp_thrust(i);
            let in_dead_zone =
                self.available[i] && self.cheapest_piece(u, self.node_masks[i]).is_none();
            if !in_dead_zone {
                continue;
            }
            if let Some(j) = self.antagonist[i].filter(|&j| self.available[j]) {
                self.heuristic_piece[i] = on;
                self.heuristic_piece[j] = on;
            }
        }
        self.heuristic_basis.copy_from(&self.basis);
        self.try_fixed_pieces();
    }

    /// Index of the `on` piece (`[u_dead, u_max]`, active and not dead).
    fn on_piece(&self) -> u8 {
        self.pieces
            .iter()
            .position(|p| p.active && !p.dead && p.hi >= self.u_max)
            .unwrap_or(self.pieces.len() - 1) as u8
    }

    /// Index of the piece containing zero thrust (`off`, or MILP2's band).
    pub(super) fn off_piece(&self) -> u8 {
        self.pieces.iter().position(|p| p.lo <= 0.0).unwrap_or(0) as u8
    }

    /// One child per allowed piece of thruster `i` or, when `i` has an antagonist `j` that is not
    /// fixed yet, per allowed piece pair of both (antagonist-pair branching: the LP relaxation
    /// never fires a pair against itself, so fixing one of them alone mostly moves the dead-zone
    /// thrust onto the other). The child with the lowest estimate (Lagrangian bound plus `k1`
    /// times the distance of the LP thrusts) is popped first. Children start from this node's
    /// optimal basis.
    fn push_children(&mut self, i: usize, bound: f64) {
        let partner = self.antagonist[i].filter(|&j| self.node_masks[j].count_ones() > 1);
        let (ui, mask_i) = (self.lp_thrust(i), self.node_masks[i]);
        let (j, uj, mask_j) = match partner {
            Some(j) => (j, self.lp_thrust(j), self.node_masks[j]),
            None => (i, 0.0, 1u8),
        };
        self.branching_penalties(0, i);
        if let Some(j) = partner {
            self.branching_penalties(1, j);
        }
        let cutoff = self.cutoff();
        self.child_order.clear();
        for p in super::pieces_of(mask_i) {
            let piece_i = &self.pieces[p];
            for q in super::pieces_of(mask_j) {
                let (mut lower_bound, mut distance) =
                    (self.piece_lower_bound(i, p), piece_i.distance(ui));
                if partner.is_some() {
                    lower_bound += self.piece_lower_bound(j, q) - self.lagrangian_total();
                    distance += self.pieces[q].distance(uj);
                }
                let penalty = match partner {
                    Some(_) => self.penalties[0][p].max(self.penalties[1][q]),
                    None => self.penalties[0][p],
                };
                let lower_bound = bound.max(lower_bound).max(bound + penalty);
                let estimate = lower_bound + self.k1 * distance;
                self.child_order
                    .push((estimate, lower_bound, p as u8, q as u8));
            }
        }
        // Pushed in reverse: the child with the lowest estimate is popped first.
        self.child_order
            .sort_unstable_by(|a, b| b.0.total_cmp(&a.0).then(b.1.total_cmp(&a.1)));
        for index in 0..self.child_order.len() {
            let (_, lower_bound, p, q) = self.child_order[index];
            if lower_bound >= cutoff {
                continue;
            }
            let fixes = [(i, p), (j, q)];
            let fix = if partner.is_some() {
                &fixes[..]
            } else {
                &fixes[..1]
            };
            let pushed = self
                .stack
                .push(&self.node_masks, fix, lower_bound, &self.basis);
            debug_assert!(pushed, "stack capacity n (P^2 - 1) + 1 is never exceeded");
        }
        self.stats.max_stack = self.stats.max_stack.max(self.stack.len());
    }
}

/// `MILP_TRACE` set: the search prints its root bounds and incumbents to stderr (read once).
fn tracing() -> bool {
    static TRACE: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *TRACE.get_or_init(|| std::env::var_os("MILP_TRACE").is_some())
}
