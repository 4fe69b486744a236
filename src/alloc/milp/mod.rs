//! MILP allocation (thesis section 2.3.3): `milp` (MILP1, eqs. 2.14-2.32), `milp_band` (MILP2,
//! eq. 2.33) and `milp_tol` (MILP3, eq. 2.19 with tolerances), solved to proven optimality by a
//! branch-and-bound of our own over LP relaxations on the warm-started dual simplex.
//!
//! ## The formulation, per thruster ([`pieces`])
//!
//! The big-M rows of eqs. 2.25, 2.28 and 2.31 leave each thruster a few *pieces*, one per
//! consistent flag pair:
//!
//! | piece          | z | y | w | thrust interval              | cost `f^T x` (eq. 2.16)  |
//! |----------------|---|---|---|------------------------------|--------------------------|
//! | off            | 1 | 0 | 0 | `[0, b5]`                    | `k1 u`                   |
//! | dead (penalty) | 1 | 1 | 1 | `[c_num, u_dead - c_num]`    | `k1 u + k2 + P`          |
//! | on             | 0 | 1 | 0 | `[u_dead, u_max]`            | `k1 u + k2`              |
//!
//! with `b5 = 0` (eq. 2.29) for MILP1/MILP3 and `b5 = u_disc` (eq. 2.33) for MILP2. The weight `P`
//! of `w` is eq. 2.16's `n u_dead` plus `n (k1 u_max + k2)` ([`pieces::dead_zone_penalty`]): more
//! than any assignment without dead-zone thrust can cost, so the dead-zone piece is strictly worse
//! than every feasible alternative and every result is semi-continuous, `u_i in {0} u [u_dead,
//! u_max]` (MILP2: or in its band), whenever such an assignment realises the wrench. (With the
//! thesis' `n u_dead` alone it only ties with counter-thrust on `line2`.) The wrench rows are
//! eq. 2.20: equality for MILP1/MILP2; for MILP3, eq. 2.19 with `p` = the tolerances toward
//! *smaller* magnitude: row `j` lies in `[max(T_j - tol, 0), T_j]` for `T_j >= 0` and in
//! `[T_j, min(T_j + tol, 0)]` for `T_j < 0` (one bounded zero-cost slack column per row).
//!
//! ## Search ([`search`], [`bounds`])
//!
//! Because of `P`, the optimum is found lexicographically: first among assignments without the
//! dead-zone piece (stage 1, nearly always conclusive), and only if that set is proven empty among
//! all assignments (stage 2). Each stage is a branch-and-bound with plunging best-first node
//! selection (after a branching the most promising child is solved next, after a closed node the
//! open node with the lowest bound):
//!
//! - a node gives each thruster a set of allowed pieces; its LP relaxation prices a thruster with
//!   the lower convex envelope of its cost over them (one LP column per envelope segment), the
//!   tightest separable underestimator, so every node bound is valid;
//! - the node LP is solved by [`crate::solver::dual_simplex::DualSimplex`] from its parent's
//!   optimal basis (stored with the node), so a child costs a few dual pivots; the root starts
//!   cold, so that the result is a function of the wrench and the availability alone (in optimum
//!   ties the LP vertex, and with it the search path, depends on the start basis);
//! - before branching, the previous solve's piece assignment (closed-loop commands change
//!   slowly, so it is often still optimal) is re-solved for the new wrench; its cost is a ceiling
//!   that cuts every node which cannot hold an assignment as cheap (ties survive it, so it never
//!   decides which optimum is returned), and a rounding of the root LP vertex that lifts every
//!   dead-zone thrust and its antagonist by `u_dead` (the counter-thrust of eq. 2.36, which keeps
//!   the wrench), polished by the LP with those pieces fixed, is the first incumbent;
//! - stage 1's node LPs carry one row cut per wrench row (`sum_i |B_ri| u_i >= psi_r`, valid for
//!   every assignment without dead-zone thrust, [`bounds`]); at the root, combinations of the
//!   wrench rows whose cuts the root LP point violates replace the non-binding ones for a few
//!   rounds ([`cuts`]): on `ref24` with uniform +-1 wrenches the root bound rises from about 2/3
//!   to about 5/6 of the optimum and the node count halves;
//! - stage 1 first solves its root without cut rows; when that optimum meets every single-row
//!   and combination cut (large wrenches, rows far from the dead zone), the search runs on
//!   that smaller LP (the six-row kernel) from its root basis, otherwise on the LP with cuts;
//!   stage 1's LPs have only the columns its envelopes need (one per thruster for MILP1/MILP3);
//! - before its LP, each node's pieces are propagated over the wrench rows ([`propagate`]):
//!   pieces no thrust vector meeting the rows can use are removed, and a node whose rows cannot
//!   be met at all is closed without an LP (it halves the node LPs on large wrenches);
//! - the exact simplex duals `lambda` of each node give the Lagrangian bound
//!   `L = lambda^T b + sum_i min_{p allowed} min_{u in p} (cost_p(u) - lambda^T B_i u)` (plus the
//!   MILP3 slack terms), which removes every piece whose bound reaches the incumbent
//!   (reduced-cost fixing, valid for any `lambda` by weak duality) and bounds each child;
//! - the dual simplex penalties of the node ([`crate::solver::LpSolver::bound_change_penalty`]:
//!   the long-step dual ray of a basic column, the reduced cost of a nonbasic one) bound the
//!   rise of the LP optimum when a thruster is restricted to one piece; they remove the pieces of
//!   basic thrusters (whose Lagrangian piece bounds say nothing) that reach the incumbent, and
//!   bound every child before it is pushed ([`bounds`]; one LP column per thruster);
//! - the thruster with the largest envelope gap is branched on (on the plain LP: the one whose
//!   child penalties have the largest product), one child per allowed piece, the child closest
//!   to the LP thrust first.
//!
//! Nodes are pruned when their bound is within a relative 1e-9 of the incumbent. The node stack
//! is preallocated ([`MilpAllocator::new`]): 4,096 open nodes for the best-first selection plus
//! `n (P^2 - 1) + 1`, the most a depth-first search from any node adds; when only that reserve
//! is left the search goes on depth-first, so the stack never overflows. A node LP on which the
//! dual simplex fails is re-solved by the primal simplex, then by the interior-point backend
//! (which allocates); only if all fail is the result [`AllocStatus::SolverFallback`].
//!
//! With `milp_node_limit` > 0 (library settings, CLI `--milp-node-limit`, FMU parameter) the
//! search stops after that many node LPs and returns its best semi-continuous incumbent, never a
//! dead-zone one, with [`AllocStatus::Suboptimal`]; without an incumbent the sign-preserving QP.
//!
//! Outside the controllability envelope (root relaxation infeasible), or when no thrust vector of
//! the semi-continuous set realises the wrench, the sign-preserving QP of `qp` provides the
//! assignment ([`AllocStatus::OutsideEnvelope`]), followed by the plain dead-zone cut.
//!
//! Dead-zone handling of the result: thrusts of the `dead` piece and positive thrusts of MILP2's
//! band (`y = 0`) are set to zero ([`AllocStatus::DeadZoneCorrected`]); the rest is used as is.
//! The previous solve's pieces are the allocator's carried state ([`Allocator::save_state`]);
//! they speed up the search and change no result (unless `milp_node_limit` stops it before it
//! finds an assignment as cheap, which then is the carried one). No heap allocation happens in
//! `solve` (checked with a counting allocator).

pub mod bounds;
pub mod cuts;
pub mod pieces;
pub mod propagate;
pub mod search;

pub use pieces::{dead_zone_penalty, thrust_pieces, Piece};

use super::qp::SignPreservingQp;
use super::{has_buffers_for, AllocContext, AllocStatus, Allocation, Allocator, Method};
use crate::geometry::Geometry;
use crate::settings::SettingsError;
use crate::solver::clarabel_lp::ClarabelLp;
use crate::solver::dual_simplex::DualSimplex;
use crate::solver::simplex::Simplex;
use crate::solver::{Basis, LpSolver};
use bounds::Lagrangian;
use cuts::{CutFamily, CutRow};
use nalgebra::{DMatrix, DVector};
use pieces::{columns_per_thruster, envelopes_of, pieces_for, Envelope};
use search::{NodeStack, SearchEnd};

/// Relative tolerance of the incumbent cut-off (a node is pruned when its bound is within this
/// fraction of the incumbent).
const PRUNE_TOLERANCE: f64 = 1e-9;
/// A thrust within this fraction of `u_max` of a piece counts as inside it (LP round-off).
const SNAP_TOLERANCE: f64 = 1e-9;
/// Open nodes the best-first selection may hold beyond the depth-first reserve.
const BEST_FIRST_NODES: usize = 4096;
/// Node mask of an unavailable thruster: no piece, thrust exactly zero.
const FORCED_OFF: u8 = 0;
/// Incumbent piece of an unavailable thruster.
const NO_PIECE: u8 = u8::MAX;
/// Most pieces a thruster can have (flag pairs of eqs. 2.25, 2.28, 2.31).
const MAX_PIECES: usize = 4;
/// Marks a thruster whose LP columns are not known to match any mask.
const UNWRITTEN: u8 = u8::MAX;

/// Work counters of the last solve (for benchmarks and tests).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SearchStats {
    /// Node LPs solved in the branch-and-bound (what `milp_node_limit` bounds).
    pub nodes: usize,
    /// All LP solves, heuristics included.
    pub lp_solves: usize,
    /// Dual simplex pivots over all LP solves.
    pub pivots: usize,
    /// Largest stack depth reached.
    pub max_stack: usize,
    /// Pieces removed by the Lagrangian (reduced-cost) test.
    pub eliminated: usize,
    /// Pieces removed by the dual simplex penalties of basic thrusters ([`bounds`]).
    pub penalty_fixed: usize,
    /// Pieces removed by the bound propagation over the rows.
    pub propagated: usize,
    /// Nodes the bound propagation proved infeasible (closed without an LP).
    pub propagation_closed: usize,
    /// Node LPs the dual simplex failed on and a backup kernel solved.
    pub backup_solves: usize,
    /// Node LPs whose bound reached the cut-off (closed by the bound after the LP).
    pub cut_off: usize,
    /// Root re-solves after combination cuts were added ([`cuts`]).
    pub cut_rounds: usize,
    /// The search stopped at `milp_node_limit`.
    pub node_limit_reached: bool,
    /// The search needed stage 2 (no assignment without dead-zone thrust realises the wrench).
    pub dead_zone_stage: bool,
}

/// Which node LP a search runs on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum LpKind {
    /// Stage 1 with the row cuts (the columns stage 1's envelopes need).
    Cuts = 0,
    /// Stage 1 without cut rows, for wrenches whose cuts say nothing the LP rows do not (large
    /// components: every row target beyond one thruster's smallest contribution, no
    /// combination cut): the six-row kernel, no empty rows.
    Plain = 1,
    /// Stage 2 (the dead-zone piece allowed): more columns per thruster, cuts off.
    Stage2 = 2,
}

/// The node LP in the bounded equality form of [`crate::solver`]: `K` columns per thruster (its
/// envelope segments), then one slack column per wrench row for MILP3. `a` never changes.
#[derive(Debug, Clone)]
struct NodeLp {
    a: DMatrix<f64>,
    b: Vec<f64>,
    c: Vec<f64>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    x: Vec<f64>,
    columns_per_thruster: usize,
    /// Wrench rows `m`; rows `m..2m` (when present) are the row cuts of [`bounds`].
    wrench_rows: usize,
    /// Number of cut rows (0 or m).
    cut_rows: usize,
    /// What each cut row holds (kept with the LP: the separation writes combinations into the
    /// active LP only, and a parked LP keeps them until it is restored).
    cut_kinds: Vec<CutRow>,
    /// First column of the cut slacks.
    cut_slack_start: usize,
}

/// A thrust vector with its piece per thruster and its cost (eq. 2.16).
#[derive(Debug, Clone)]
struct Incumbent {
    u: Vec<f64>,
    piece: Vec<u8>,
    cost: f64,
}

/// What a solve leaves for the next one: its pieces (the first incumbent candidate) and the
/// availability they were found for.
#[derive(Debug, Clone)]
struct Carried {
    valid: bool,
    piece: Vec<u8>,
    available: Vec<bool>,
    /// Optimal basis of the last root relaxation (the next root's warm start).
    root_basis: Basis,
}

/// MILP1/MILP2/MILP3 allocator (section 2.3.3) with a preallocated branch-and-bound.
pub struct MilpAllocator {
    method: Method,
    n: usize,
    m: usize,
    k1: f64,
    u_max: f64,
    u_dead: f64,
    pieces: Vec<Piece>,
    /// Envelope of every set of allowed pieces, indexed by the bit mask.
    envelopes: Vec<Envelope>,
    full_mask: u8,
    /// Every piece but the dead-zone one (stage 1).
    clean_mask: u8,
    /// MILP3: tolerance of each wrench row (forces, then torques; eq. 2.19).
    row_tolerance: Option<Vec<f64>>,
    /// Antagonist of each thruster (`b_j = -b_i`), where it has one.
    antagonist: Vec<Option<usize>>,
    node_limit: u64,
    /// The node LP in use ([`LpKind`] `active`); the others are parked (`None` at the active
    /// kind's index).
    lp: NodeLp,
    parked_lps: Vec<Option<NodeLp>>,
    active_lp: LpKind,
    solver: Box<dyn LpSolver>,
    /// Used only when `solver` fails on a node: the primal simplex, then the interior point.
    backup: Simplex,
    backup_interior: ClarabelLp,
    stack: NodeStack,
    /// Basis of the node being solved (loaded from the stack, written back by the solver).
    basis: Basis,
    /// Scratch basis of the incumbent heuristics.
    heuristic_basis: Basis,
    node_masks: Vec<u8>,
    /// The masks whose columns are in `lp` ([`UNWRITTEN`]: unknown) and each thruster's constant
    /// cost term: a node rewrites only the thrusters whose mask changed.
    written_masks: Vec<u8>,
    written_constants: Vec<f64>,
    saved_masks: Vec<u8>,
    node_u: Vec<f64>,
    node_piece: Vec<u8>,
    heuristic_piece: Vec<u8>,
    lagrangian: Lagrangian,
    domains: propagate::Domains,
    child_order: Vec<(f64, f64, u8, u8)>,
    incumbent: Incumbent,
    /// The previous solve's assignment re-solved for this wrench (a ceiling and a fallback).
    carried_incumbent: Incumbent,
    /// Its cost: nodes whose bound exceeds it are cut before the search has an incumbent.
    ceiling: f64,
    /// An empty basis: the root starts cold.
    cold_basis: Basis,
    /// The last node LP stopped at the cut-off (its optimum is above it: the node is closed).
    node_lp_above_cutoff: bool,
    /// Optimal basis of the plain root LP solved to choose stage 1's LP; a search on the plain
    /// LP starts its root from it (a function of the wrench: it was solved cold).
    probe_basis: Basis,
    carried: Carried,
    available: Vec<bool>,
    qp: SignPreservingQp,
    stats: SearchStats,
    /// Stack slots kept free for a depth-first search from any node (the best-first selection
    /// pauses when fewer are left).
    stack_reserve: usize,
    /// Candidate combination cuts ([`cuts`]) and what each cut row of the node LP holds.
    cut_family: CutFamily,
    /// Candidates with a useful cut for this search's wrench, and their `psi`.
    cut_candidates: Vec<(usize, f64)>,
    /// Separation round in which each cut row was last written, and the current round.
    cut_written_round: Vec<usize>,
    cut_round: usize,
    /// Stage 1: the row cuts are on.
    cuts_enabled: bool,
    /// Child bound penalties of the branched thruster (slot 0) and its antagonist (slot 1), per
    /// piece ([`search`]).
    penalties: [[f64; MAX_PIECES]; 2],
    /// Node LP solves of this allocator's lifetime: identifies the LP point the penalties in
    /// `penalty_memo` belong to.
    lp_generation: u64,
    /// The solver's last solve had the active node LP's matrix as it is now (no entry written
    /// and no other LP made active since), so the next one can tell it so.
    solver_has_matrix: bool,
    /// Penalty of thruster `i` and piece `p` at `i * MAX_PIECES + p`, valid where
    /// `penalty_memo_generation` equals `lp_generation` (the branching penalties of a node
    /// repeat the penalty test's).
    penalty_memo: Vec<f64>,
    penalty_memo_generation: Vec<u64>,
}

impl MilpAllocator {
    /// Allocator for `method` (`milp`, `milp_band` or `milp_tol`) on the dual simplex kernel.
    pub fn new(method: Method, ctx: &AllocContext) -> Result<Self, SettingsError> {
        ctx.validate()?;
        Self::for_valid_context(method, ctx)
    }

    /// [`MilpAllocator::new`] for a context checked already: the thrust-unit copy that
    /// [`crate::alloc::build`] makes of a validated context, whose rescaled weights may lie beyond
    /// the documented ranges.
    pub(crate) fn for_valid_context(
        method: Method,
        ctx: &AllocContext,
    ) -> Result<Self, SettingsError> {
        let (rows, columns) = Self::lp_size(method, ctx);
        Self::with_solver(method, ctx, Box::new(DualSimplex::new(rows, columns)))
    }

    /// Allocator with a given LP backend (tests compare backends).
    pub fn with_solver(
        method: Method,
        ctx: &AllocContext,
        solver: Box<dyn LpSolver>,
    ) -> Result<Self, SettingsError> {
        if !matches!(method, Method::Milp | Method::MilpBand | Method::MilpTol) {
            return Err(SettingsError::Invalid {
                name: "method",
                value: method.index() as f64,
                reason: format!("'{method}' is not a MILP method (milp, milp_band, milp_tol)"),
            });
        }
        check_context(ctx)?;
        let (n, m) = (ctx.n(), ctx.m());
        let pieces = pieces_for(method, ctx);
        let envelopes = envelopes_of(&pieces, ctx.settings.k1);
        let stage2_columns = columns_per_thruster(&envelopes);
        let row_tolerance = (method == Method::MilpTol).then(|| {
            ctx.axes
                .iter()
                .map(|&axis| match axis < 3 {
                    true => ctx.settings.milp_tol_force,
                    false => ctx.settings.milp_tol_torque,
                })
                .collect()
        });
        let cuts = method != Method::MilpBand;
        let p = pieces.len();
        let full_mask = ((1u16 << p) - 1) as u8;
        let dead_bits = pieces
            .iter()
            .enumerate()
            .filter(|(_, piece)| piece.dead)
            .fold(0u8, |bits, (index, _)| bits | (1 << index));
        let clean_mask = full_mask & !dead_bits;
        // Stage 1 never allows the dead-zone piece: its envelopes need fewer columns (one per
        // thruster for MILP1/MILP3), which makes every stage-1 node LP smaller.
        let stage1_columns = columns_per_thruster(
            &envelopes
                .iter()
                .enumerate()
                .filter(|&(mask, _)| mask & !(clean_mask as usize) == 0)
                .map(|(_, envelope)| envelope.clone())
                .collect::<Vec<_>>(),
        );
        let slack = row_tolerance.is_some();
        let lp = node_lp(ctx, stage1_columns, slack, cuts);
        let plain_lp = node_lp(ctx, stage1_columns, slack, false);
        let stage2_lp = node_lp(ctx, stage2_columns, slack, cuts);
        let (rows, columns) = (stage2_lp.a.nrows(), stage2_lp.c.len());
        let cut_rows = lp.cut_rows;
        // Each level fixes at least one thruster and pushes at most P^2 children.
        let domains = propagate::Domains::new(&ctx.b, &pieces);
        let stack_reserve = n * (p * p - 1) + 1;
        let capacity = stack_reserve + BEST_FIRST_NODES;
        Ok(MilpAllocator {
            method,
            n,
            m,
            k1: ctx.settings.k1,
            u_max: ctx.u_max,
            u_dead: ctx.u_dead,
            full_mask,
            clean_mask,
            envelopes,
            pieces,
            row_tolerance,
            antagonist: crate::geometry::antagonist_partners(&ctx.b),
            node_limit: ctx.settings.milp_node_limit,
            lp,
            parked_lps: vec![None, Some(plain_lp), Some(stage2_lp)],
            active_lp: LpKind::Cuts,
            solver,
            backup: Simplex::new(rows, columns),
            backup_interior: ClarabelLp::new(),
            stack: NodeStack::new(n, capacity, rows, columns),
            basis: Basis::with_capacity(rows, columns),
            heuristic_basis: Basis::with_capacity(rows, columns),
            node_masks: vec![0; n],
            written_masks: vec![UNWRITTEN; n],
            written_constants: vec![0.0; n],
            saved_masks: vec![0; n],
            node_u: vec![0.0; n],
            node_piece: vec![0; n],
            heuristic_piece: vec![0; n],
            lagrangian: Lagrangian::new(n, rows, columns, p),
            domains,
            child_order: Vec::with_capacity(p * p),
            incumbent: Incumbent {
                u: vec![0.0; n],
                piece: vec![NO_PIECE; n],
                cost: f64::INFINITY,
            },
            carried_incumbent: Incumbent {
                u: vec![0.0; n],
                piece: vec![NO_PIECE; n],
                cost: f64::INFINITY,
            },
            ceiling: f64::INFINITY,
            cold_basis: Basis::default(),
            node_lp_above_cutoff: false,
            probe_basis: Basis::with_capacity(rows, columns),
            carried: Carried {
                valid: false,
                piece: vec![NO_PIECE; n],
                available: vec![false; n],
                root_basis: Basis::with_capacity(rows, columns),
            },
            available: vec![false; n],
            qp: SignPreservingQp::new(ctx, ctx.settings.qp_k),
            stats: SearchStats::default(),
            stack_reserve,
            cut_family: CutFamily::new(&ctx.b),
            cut_candidates: Vec::with_capacity(cuts::family_size(ctx.m())),
            cut_written_round: vec![0; cut_rows],
            cut_round: 0,
            cuts_enabled: false,
            penalties: [[0.0; MAX_PIECES]; 2],
            lp_generation: 1,
            solver_has_matrix: false,
            penalty_memo: vec![0.0; n * MAX_PIECES],
            penalty_memo_generation: vec![0; n * MAX_PIECES],
        })
    }

    /// Rows and columns of the node LP.
    fn lp_size(method: Method, ctx: &AllocContext) -> (usize, usize) {
        let envelopes = envelopes_of(&pieces_for(method, ctx), ctx.settings.k1);
        let lp = node_lp(
            ctx,
            columns_per_thruster(&envelopes),
            method == Method::MilpTol,
            method != Method::MilpBand,
        );
        (lp.a.nrows(), lp.c.len())
    }

    /// The thrust pieces of this method (see the module table).
    pub fn pieces(&self) -> &[Piece] {
        &self.pieces
    }

    /// Work counters of the last solve.
    pub fn stats(&self) -> SearchStats {
        self.stats
    }

    /// Cost of eq. 2.16 (`f^T x` with the cheapest flags consistent with `u`), or None when some
    /// thrust lies in no piece (violates the semi-continuous constraints).
    pub fn objective_of(&self, u: &[f64]) -> Option<f64> {
        u.iter()
            .map(|&ui| {
                self.cheapest_piece(ui, self.full_mask)
                    .map(|(_, cost, _)| cost)
            })
            .sum()
    }

    /// Cheapest piece of `mask` containing `u` (within the snap tolerance): (index, cost,
    /// snapped thrust).
    #[inline]
    fn cheapest_piece(&self, u: f64, mask: u8) -> Option<(u8, f64, f64)> {
        let snap = SNAP_TOLERANCE * self.u_max;
        let mut best: Option<(u8, f64, f64)> = None;
        for index in pieces_of(mask) {
            let piece = &self.pieces[index];
            if piece.distance(u) <= snap {
                let snapped = u.clamp(piece.lo, piece.hi);
                let cost = piece.cost(self.k1, snapped);
                if best.map_or(true, |(_, c, _)| cost < c) {
                    best = Some((index as u8, cost, snapped));
                }
            }
        }
        best
    }

    /// Writes the incumbent to `out` with the dead-zone handling of the pieces.
    fn write_incumbent(&self, out: &mut Allocation, status_if_clean: AllocStatus) {
        let mut corrected = 0.0;
        for i in 0..self.n {
            let u = self.incumbent.u[i];
            let delivered = match self.incumbent.piece[i] {
                NO_PIECE => 0.0,
                p => self.pieces[p as usize].delivered(u),
            };
            out.u_raw[i] = u;
            out.u[i] = delivered;
            corrected += u - delivered;
        }
        out.corrected = corrected;
        out.status = if corrected > 0.0 && status_if_clean == AllocStatus::Ok {
            AllocStatus::DeadZoneCorrected
        } else {
            status_if_clean
        };
    }

    /// Sign-preserving QP with its dead-zone handling that keeps eq. 2.42.
    fn qp_fallback(&mut self, t: &DVector<f64>, out: &mut Allocation, status: AllocStatus) {
        let result = self.qp.solve_clear_of_dead_zone(
            t,
            &self.available,
            self.u_dead,
            &mut out.u_raw,
            &mut out.u,
        );
        match result {
            Some(corrected) => {
                out.corrected = corrected;
                out.status = status;
            }
            None => out.set_zero(AllocStatus::SolverFallback),
        }
    }

    /// Remembers the used incumbent's pieces for the next solve (or forgets them).
    fn carry(&mut self, used_incumbent: bool) {
        self.carried.valid = used_incumbent;
        if used_incumbent {
            self.carried.piece.copy_from_slice(&self.incumbent.piece);
            self.carried.available.copy_from_slice(&self.available);
        }
    }
}

impl Allocator for MilpAllocator {
    fn method(&self) -> Method {
        self.method
    }

    /// Copies the new allocation matrix into every thruster column of the node LP (wrench rows
    /// and row cuts); the carried bases then belong to the old matrix and are refactorised (or
    /// dropped when singular) at the next solve. Allocation-free.
    fn update_geometry(&mut self, geometry: &Geometry) {
        if geometry.b.shape() != (self.m, self.n) {
            return;
        }
        write_thruster_columns(&mut self.lp, &geometry.b);
        for lp in self.parked_lps.iter_mut().flatten() {
            write_thruster_columns(lp, &geometry.b);
        }
        self.cut_family.set_matrix(&geometry.b);
        self.solver.matrix_changed();
        self.solver_has_matrix = false;
        self.domains.set_matrix(&geometry.b);
        self.qp.set_matrix(&geometry.b);
    }

    fn solve(&mut self, t: &DVector<f64>, available: &[bool], out: &mut Allocation) {
        // As the other allocators: wrongly sized arguments are invalid input, answered without
        // allocating.
        let sized = t.len() == self.m && available.len() == self.n && has_buffers_for(out, self.n);
        if !sized || t.iter().any(|v| !v.is_finite()) {
            out.set_zero(AllocStatus::InvalidInput);
            return;
        }
        self.available.copy_from_slice(available);
        let end = self.search(t);
        let has_incumbent = self.incumbent.cost.is_finite();
        let clean_incumbent = has_incumbent && !self.incumbent_has_dead_piece();
        match end {
            SearchEnd::Optimal => self.write_incumbent(out, AllocStatus::Ok),
            SearchEnd::NodeLimit if clean_incumbent => {
                self.write_incumbent(out, AllocStatus::Suboptimal)
            }
            SearchEnd::NodeLimit => self.qp_fallback(t, out, AllocStatus::Suboptimal),
            SearchEnd::LpFailed if has_incumbent => {
                self.write_incumbent(out, AllocStatus::SolverFallback)
            }
            SearchEnd::LpFailed => self.qp_fallback(t, out, AllocStatus::SolverFallback),
            SearchEnd::RootInfeasible | SearchEnd::NoSolution => {
                self.qp_fallback(t, out, AllocStatus::OutsideEnvelope)
            }
        }
        let used = match end {
            SearchEnd::Optimal => true,
            SearchEnd::NodeLimit => clean_incumbent,
            SearchEnd::LpFailed => has_incumbent,
            SearchEnd::RootInfeasible | SearchEnd::NoSolution => false,
        };
        self.carry(used);
    }

    fn reset(&mut self) {
        self.carried.valid = false;
        self.carried.root_basis.clear();
    }

    fn save_state(&self, out: &mut Vec<f64>) {
        if !self.carried.valid && self.carried.root_basis.is_empty() {
            return;
        }
        out.push(f64::from(u8::from(self.carried.valid)));
        out.extend(self.carried.piece.iter().map(|&p| f64::from(p)));
        out.extend(
            self.carried
                .available
                .iter()
                .map(|&a| f64::from(u8::from(a))),
        );
        self.carried.root_basis.encode(out);
    }

    fn load_state(&mut self, state: &[f64]) -> bool {
        self.reset();
        if state.is_empty() {
            return true;
        }
        let n = self.n;
        let p_count = self.pieces.len() as f64;
        let flag = |v: f64| v == 0.0 || v == 1.0;
        let fits = state.len() > 1 + 2 * n
            && flag(state[0])
            && state[1..=n].iter().all(|&p| {
                (p >= 0.0 && p < p_count && p.fract() == 0.0) || p == f64::from(NO_PIECE)
            })
            && state[1 + n..1 + 2 * n].iter().all(|&a| flag(a))
            && self.carried.root_basis.decode(&state[1 + 2 * n..]) == Some(state.len() - 1 - 2 * n);
        let basis_fits = self.carried.root_basis.is_empty()
            || (self.carried.root_basis.head.len() == self.lp.a.nrows()
                && self.carried.root_basis.state.len() == self.lp.c.len() + self.lp.a.nrows());
        if !fits || !basis_fits {
            self.reset();
            return false;
        }
        self.carried.valid = state[0] == 1.0;
        for i in 0..n {
            self.carried.piece[i] = state[1 + i] as u8;
            self.carried.available[i] = state[1 + n + i] == 1.0;
        }
        true
    }
}

/// The piece indices of `mask`, in increasing order.
fn pieces_of(mask: u8) -> PieceIndices {
    PieceIndices(mask)
}

/// Iterator over the set bits of a node mask ([`pieces_of`]).
struct PieceIndices(u8);

impl Iterator for PieceIndices {
    type Item = usize;

    #[inline]
    fn next(&mut self) -> Option<usize> {
        if self.0 == 0 {
            return None;
        }
        let p = self.0.trailing_zeros() as usize;
        self.0 &= self.0 - 1;
        Some(p)
    }
}

/// The constant constraint matrix: the wrench rows `[B .. B | -I]` (`K` copies of each thruster
/// column, then the MILP3 slacks) and, with `cuts`, one row cut per wrench row,
/// `sum_i |B_ri| u_i - s_r = psi_r` with its slack `s_r` ([`bounds`]).
fn node_lp(ctx: &AllocContext, columns_per_thruster: usize, slack: bool, cuts: bool) -> NodeLp {
    let (n, m) = (ctx.n(), ctx.m());
    let k = columns_per_thruster;
    let cut_rows = if cuts { m } else { 0 };
    let cut_slack_start = n * k + if slack { m } else { 0 };
    let columns = cut_slack_start + cut_rows;
    let mut a = DMatrix::zeros(m + cut_rows, columns);
    for i in 0..n {
        for copy in 0..k {
            let column = i * k + copy;
            for r in 0..m {
                a[(r, column)] = ctx.b[(r, i)];
            }
            for r in 0..cut_rows {
                a[(m + r, column)] = ctx.b[(r, i)].abs();
            }
        }
    }
    if slack {
        for j in 0..m {
            a[(j, n * k + j)] = -1.0;
        }
    }
    for r in 0..cut_rows {
        a[(m + r, cut_slack_start + r)] = -1.0;
    }
    NodeLp {
        a,
        b: vec![0.0; m + cut_rows],
        c: vec![0.0; columns],
        lo: vec![0.0; columns],
        hi: vec![0.0; columns],
        x: vec![0.0; columns],
        columns_per_thruster,
        wrench_rows: m,
        cut_rows,
        cut_kinds: vec![CutRow::Single; cut_rows],
        cut_slack_start,
    }
}

/// Copies `b` into every thruster column of `lp` (wrench rows and single-row cuts, which every
/// cut row then holds).
fn write_thruster_columns(lp: &mut NodeLp, b: &DMatrix<f64>) {
    lp.cut_kinds.fill(CutRow::Single);
    let (m, k) = (lp.wrench_rows, lp.columns_per_thruster);
    for i in 0..b.ncols() {
        for column in i * k..(i + 1) * k {
            for r in 0..m {
                let value = b[(r, i)];
                lp.a[(r, column)] = value;
                if r < lp.cut_rows {
                    lp.a[(m + r, column)] = value.abs();
                }
            }
        }
    }
}

fn check_context(ctx: &AllocContext) -> Result<(), SettingsError> {
    use crate::settings::{non_negative, positive};
    let s = &ctx.settings;
    non_negative("k1", s.k1)?;
    non_negative("k2", s.k2)?;
    non_negative("milp_tol_force", s.milp_tol_force)?;
    non_negative("milp_tol_torque", s.milp_tol_torque)?;
    non_negative("u_dead", ctx.u_dead)?;
    positive("u_max", ctx.u_max)?;
    if ctx.u_dead > ctx.u_max {
        return Err(SettingsError::Invalid {
            name: "u_dead",
            value: ctx.u_dead,
            reason: format!("must be at most u_max = {} (eq. 2.50)", ctx.u_max),
        });
    }
    let c_num = ctx.c_num();
    if !(c_num.is_finite() && c_num > 0.0) {
        return Err(SettingsError::Invalid {
            name: "c_num_fraction",
            value: s.c_num_fraction,
            reason: format!("gives c_num = {c_num}; eq. 2.23 needs 0 < c_num < u_dead"),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Geometry;
    use crate::settings::TmfSettings;
    use crate::solver::{LpProblem, LpStatus};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Thesis defaults (section 2.5.3): u_max = 10 N, t_mib = 15 ms, f_pwm = 333.3 Hz.
    fn context(layout: &str, f_ctrl: f64) -> AllocContext {
        let geometry = Geometry::load(layout).unwrap();
        let settings = TmfSettings {
            f_ctrl,
            ..Default::default()
        };
        AllocContext::new(&geometry, &settings)
    }

    fn allocate(method: Method, ctx: &AllocContext, t: &[f64], available: &[bool]) -> Allocation {
        let mut allocator = MilpAllocator::new(method, ctx).unwrap();
        let mut out = Allocation::new(ctx.n());
        allocator.allocate(&DVector::from_column_slice(t), available, &mut out);
        out
    }

    fn assert_close(actual: &[f64], expected: &[f64], what: &str) {
        let ok = actual
            .iter()
            .zip(expected)
            .all(|(a, e)| (a - e).abs() < 1e-7);
        assert!(ok, "{what}: got {actual:?}, expected {expected:?}");
    }

    #[test]
    fn pieces_follow_the_big_m_rows() {
        // 3.33 Hz: u_dead = 0.5 N, u_disc = 0.1 N, c_num = 0.001 N; for ref24 the dead-zone
        // weight is n u_dead = 12 plus n (k1 u_max + k2) = 240.24.
        let ctx = context("ref24", 10.0 / 3.0);
        let milp1 = MilpAllocator::new(Method::Milp, &ctx).unwrap();
        let expected = [
            (0.0, 0.0, 0.0, false, false),
            (0.001, 0.499, 0.01 + 12.0 + 240.24, true, true),
            (0.5, 10.0, 0.01, true, false),
        ];
        assert_eq!(milp1.pieces().len(), 3, "{:?}", milp1.pieces());
        for (piece, (lo, hi, fixed, active, dead)) in milp1.pieces().iter().zip(expected) {
            assert!((piece.lo - lo).abs() < 1e-12 && (piece.hi - hi).abs() < 1e-12);
            assert!((piece.fixed_cost - fixed).abs() < 1e-12);
            assert_eq!((piece.active, piece.dead), (active, dead));
        }
        // eq. 2.33: with y = 0 the thrust may reach u_disc unpenalised.
        let milp2 = MilpAllocator::new(Method::MilpBand, &ctx).unwrap();
        assert!((milp2.pieces()[0].hi - 0.1).abs() < 1e-12 && milp2.pieces()[0].fixed_cost == 0.0);
    }

    #[test]
    fn identical_pieces_keep_the_one_that_delivers_its_thrust() {
        // MILP2 with u_disc = u_max (f_pwm = f_ctrl, n_disc = 1) and k2 = 0: the band piece
        // z = y = 0 on [u_dead, u_max] costs what `on` costs; dropping both as dominated left
        // only `off`, and line2's T = 2.5 N (u_max 3 N, u_dead 1.5 N) became "outside the
        // envelope". HiGHS (tests/python/milp_reference.py): u = (2.5, 0), f^T x = 2.5.
        let geometry = Geometry::load("line2").unwrap();
        let mut settings = TmfSettings {
            u_max: 3.0,
            t_mib: 0.05,
            f_ctrl: 10.0,
            f_pwm: 10.0,
            ..Default::default()
        };
        settings.alloc.k2 = 0.0;
        let ctx = AllocContext::new(&geometry, &settings);
        let milp2 = MilpAllocator::new(Method::MilpBand, &ctx).unwrap();
        let on = milp2.pieces().iter().filter(|p| p.lo == 1.5 && p.hi == 3.0);
        assert_eq!(on.clone().count(), 1, "{:?}", milp2.pieces());
        assert!(on.clone().all(|p| p.active && !p.dead));
        let out = allocate(Method::MilpBand, &ctx, &[2.5], &[true, true]);
        assert_eq!(out.status, AllocStatus::Ok);
        assert_close(&out.u, &[2.5, 0.0], "line2 MILP2");
    }

    #[test]
    fn a_search_after_a_dead_zone_stage_keeps_valid_cuts() {
        // MILP3 on pyth12, u_max 100 N, u_dead 99 N (t_mib 50 ms, f_ctrl 19.8 Hz): the first
        // wrench separates combination cuts and then needs stage 2; the stage-2 LP's restore
        // used to mark the parked LP's combination rows single, so the next search put
        // single-row right-hand sides under combination coefficients. The second wrench is one
        // thruster at u_dead: HiGHS f^T x = 99.1 (k2 = 0.1); it was 297.3 after the first.
        let geometry = Geometry::load("pyth12").unwrap();
        let mut settings = TmfSettings {
            u_max: 100.0,
            t_mib: 0.05,
            f_ctrl: 19.799999999999997,
            f_pwm: 59.39999999999999,
            ..Default::default()
        };
        settings.alloc.k2 = 0.1;
        settings.alloc.milp_tol_force = 10.0;
        settings.alloc.milp_tol_torque = 1.0;
        let ctx = AllocContext::new(&geometry, &settings);
        let first = [
            49.90658878762699,
            -111.81286796256785,
            20.995475828549374,
            -83.01341953475169,
            -59.9964151112321,
            129.02752911622264,
        ];
        let second = [
            84.21443002685196,
            -52.04738009979421,
            0.0,
            -52.04738009979422,
            -84.21443002685194,
            0.0,
        ];
        let available = [true; 12];
        let mut allocator = MilpAllocator::new(Method::MilpTol, &ctx).unwrap();
        let mut out = Allocation::new(12);
        allocator.allocate(&DVector::from_column_slice(&first), &available, &mut out);
        assert!(allocator.stats().dead_zone_stage && allocator.stats().cut_rounds > 0);
        allocator.allocate(&DVector::from_column_slice(&second), &available, &mut out);
        let cost = allocator.objective_of(&out.u_raw).unwrap();
        assert!((cost - 99.1).abs() < 1e-6, "f^T x = {cost}, HiGHS 99.1");
    }

    #[test]
    fn envelopes_are_the_convex_underestimators() {
        let ctx = context("ref24", 10.0 / 3.0);
        let milp1 = MilpAllocator::new(Method::Milp, &ctx).unwrap();
        let root = &milp1.envelopes[milp1.full_mask as usize];
        assert_eq!(
            (root.start_u, root.start_cost, root.segments.len()),
            (0.0, 0.0, 1)
        );
        assert!((root.segments[0].slope - (1.0 + 0.01 / 10.0)).abs() < 1e-12);
        let milp2 = MilpAllocator::new(Method::MilpBand, &ctx).unwrap();
        let root = &milp2.envelopes[milp2.full_mask as usize];
        assert_eq!(root.segments.len(), 2);
        assert!((root.segments[0].slope - 1.0).abs() < 1e-12);
        assert!((root.segments[0].width - 0.1).abs() < 1e-12);
        assert!((root.segments[1].slope - (1.0 + 0.01 / 9.9)).abs() < 1e-12);
        // A single piece is its own envelope: `on` = [u_dead, u_max] at k1 u + k2.
        let on = &milp1.envelopes[1 << 2];
        assert!((on.start_u - 0.5).abs() < 1e-12 && (on.start_cost - 0.51).abs() < 1e-12);
        assert!((on.segments[0].slope - 1.0).abs() < 1e-12);
    }

    #[test]
    fn line2_milp1_never_takes_the_dead_zone_piece_when_counter_thrust_exists() {
        // Issue 9.2: B = [1 -1], T = 0.2 N, u_dead = 0.5 N. With eq. 2.16's penalty n u_dead = 1
        // alone, one dead-zone thrust (0.2 + k2 + 1 = 1.21) beat counter-thrust (0.7, 0.5)
        // (1.2 + 2 k2 = 1.22) and was cut to zero. The dead-zone piece is strictly worse than
        // every feasible alternative: the counter-thrust pair is the optimum (section 4.1).
        let ctx = context("line2", 10.0 / 3.0);
        for t in [0.2, 0.01, 0.3, -0.45] {
            let out = allocate(Method::Milp, &ctx, &[t], &[true, true]);
            let expected = if t > 0.0 {
                [t + 0.5, 0.5]
            } else {
                [0.5, 0.5 - t]
            };
            assert_close(&out.u_raw, &expected, "raw");
            assert_close(&out.u, &expected, "delivered");
            assert_eq!(out.status, AllocStatus::Ok, "T = {t}");
            assert_eq!(out.corrected, 0.0);
        }
        // Only when nothing else realises the wrench (thruster 2 unavailable) is the dead-zone
        // piece used, and then cut.
        let out = allocate(Method::Milp, &ctx, &[0.2], &[true, false]);
        assert_close(&out.u_raw, &[0.2, 0.0], "raw, one thruster");
        assert_close(&out.u, &[0.0, 0.0], "cut, one thruster");
        assert_eq!(out.status, AllocStatus::DeadZoneCorrected);
    }

    #[test]
    fn line2_milp1_uses_counter_thrust_inside_the_c_num_gap() {
        // T = 0.4995 N lies in (u_dead - c_num, u_dead): no dead-zone piece can carry it alone.
        // Cheapest: (0.9995, 0.5) at 1.4995 + 0.02; (0.5005, 0.001 dead) costs 1.5215.
        let ctx = context("line2", 10.0 / 3.0);
        let out = allocate(Method::Milp, &ctx, &[0.4995], &[true, true]);
        assert_close(&out.u_raw, &[0.9995, 0.5], "raw");
        assert_close(&out.u, &[0.9995, 0.5], "u");
        assert_eq!(out.status, AllocStatus::Ok);
        let out = allocate(Method::Milp, &ctx, &[-3.0], &[true, true]);
        assert_close(&out.u, &[0.0, 3.0], "T = -3");
        assert_eq!(out.status, AllocStatus::Ok);
    }

    #[test]
    fn line2_milp2_band_thrust_is_free_and_zeroed() {
        // T = 0.45 N: (0.5 on, 0.05 in the band [0, u_disc]) costs 0.55 + k2 = 0.56.
        let ctx = context("line2", 10.0 / 3.0);
        let out = allocate(Method::MilpBand, &ctx, &[0.45], &[true, true]);
        assert_close(&out.u_raw, &[0.5, 0.05], "raw");
        assert_close(&out.u, &[0.5, 0.0], "u");
        assert_eq!(out.status, AllocStatus::DeadZoneCorrected);
        assert!((out.corrected - 0.05).abs() < 1e-9);
        let out = allocate(Method::MilpBand, &ctx, &[0.05], &[true, true]);
        assert_close(&out.u_raw, &[0.05, 0.0], "raw, T = 0.05");
        assert_close(&out.u, &[0.0, 0.0], "u, T = 0.05");
    }

    #[test]
    fn line2_milp3_may_shrink_the_wrench_by_the_tolerance() {
        // T = 0.55 N, force tolerance 0.1 N toward zero: B u in [0.45, 0.55], u1 = u_dead.
        let ctx = context("line2", 10.0 / 3.0);
        let out = allocate(Method::MilpTol, &ctx, &[0.55], &[true, true]);
        assert_close(&out.u_raw, &[0.5, 0.0], "T = 0.55");
        assert_eq!(out.status, AllocStatus::Ok);
        // Negative row: B u in [-0.58, -0.48].
        let out = allocate(Method::MilpTol, &ctx, &[-0.58], &[true, true]);
        assert_close(&out.u_raw, &[0.0, 0.5], "T = -0.58");
        // Inside the tolerance of zero: nothing fires.
        let out = allocate(Method::MilpTol, &ctx, &[0.05], &[true, true]);
        assert_close(&out.u_raw, &[0.0, 0.0], "T = 0.05");
    }

    #[test]
    fn unavailable_thrusters_are_forced_off() {
        let ctx = context("line2", 10.0 / 3.0);
        let out = allocate(Method::Milp, &ctx, &[0.6], &[true, false]);
        assert_close(&out.u, &[0.6, 0.0], "T2 unavailable");
        // Without T1 no positive Fx exists: outside the envelope, and the sign-preserving QP
        // cannot push with T2 either.
        let out = allocate(Method::Milp, &ctx, &[0.2], &[false, true]);
        assert_eq!(out.status, AllocStatus::OutsideEnvelope);
        assert_close(&out.u, &[0.0, 0.0], "T1 unavailable");
    }

    #[test]
    fn a_wrench_of_thrusts_at_exactly_u_dead_is_allocated_to_those_thrusters() {
        // One thruster (or two) at exactly u_dead, the wrench rounded a few ulps below (as a
        // frame rotation leaves it): the row cuts must still count it reachable, so the optimum
        // is those thrusters, at u_dead + k2 each, not a costlier counter-thrust assignment.
        let ctx = context("ref24", 10.0 / 3.0);
        let k2 = ctx.settings.k2;
        for on in [vec![0], vec![5], vec![0, 9], vec![3, 17]] {
            let mut u = vec![0.0; 24];
            for &i in &on {
                u[i] = ctx.u_dead;
            }
            for shrink in [1.0, 1.0 - 1e-12, 1.0 - 1e-11] {
                let t: Vec<f64> = (&ctx.b * DVector::from_column_slice(&u) * shrink)
                    .iter()
                    .copied()
                    .collect();
                for method in [Method::Milp, Method::MilpTol] {
                    let mut allocator = MilpAllocator::new(method, &ctx).unwrap();
                    let mut out = Allocation::new(24);
                    allocator.allocate(&DVector::from_column_slice(&t), &[true; 24], &mut out);
                    let cost = allocator.objective_of(&out.u_raw).unwrap();
                    let expected = on.len() as f64 * (ctx.u_dead + k2);
                    // MILP3 may shrink the wrench by its tolerance: at most as expensive.
                    assert!(
                        cost <= expected + 1e-6,
                        "{method} on {on:?} shrink {shrink}: cost {cost} > {expected}"
                    );
                }
            }
        }
    }

    #[test]
    fn outside_the_envelope_the_qp_delivers_the_boundary_wrench() {
        // 60 N along x exceeds the 40 N of ref24's four +x thrusters (each 10 N).
        let ctx = context("ref24", 10.0 / 3.0);
        for method in [Method::Milp, Method::MilpBand, Method::MilpTol] {
            let out = allocate(method, &ctx, &[60.0, 0.0, 0.0, 0.0, 0.0, 0.0], &[true; 24]);
            assert_eq!(out.status, AllocStatus::OutsideEnvelope, "{method}");
            let produced = &ctx.b * DVector::from_column_slice(&out.u);
            assert!((produced[0] - 40.0).abs() < 1e-3, "{method}: {produced}");
            assert!(out
                .u
                .iter()
                .all(|&u| u == 0.0 || (u >= ctx.u_dead && u <= ctx.u_max)));
        }
    }

    #[test]
    fn bang_bang_without_dead_zone_keeps_only_the_c_num_gap() {
        // u_dead = 0 (bang-bang, section 2.4.1): the pieces are {0} and [c_num, u_max].
        let geometry = Geometry::load("line2").unwrap();
        let settings = TmfSettings {
            modulator: crate::modulate::ModulatorKind::BangBang,
            ..Default::default()
        };
        let ctx = AllocContext::new(&geometry, &settings);
        let milp = MilpAllocator::new(Method::Milp, &ctx).unwrap();
        let pieces: Vec<_> = milp.pieces().iter().map(|p| (p.lo, p.hi)).collect();
        assert_eq!(pieces, vec![(0.0, 0.0), (0.001, 10.0)]);
        let out = allocate(Method::Milp, &ctx, &[0.2], &[true, true]);
        assert_close(&out.u, &[0.2, 0.0], "bang-bang");
        assert_eq!(out.status, AllocStatus::Ok);
    }

    #[test]
    fn invalid_wrenches_switch_everything_off() {
        let ctx = context("ref24", 10.0 / 3.0);
        let mut t = [1.0; 6];
        t[2] = f64::NAN;
        let out = allocate(Method::Milp, &ctx, &t, &[true; 24]);
        assert_eq!(out.status, AllocStatus::InvalidInput);
        assert!(out.u.iter().chain(&out.u_raw).all(|v| *v == 0.0));
        let out = allocate(Method::Milp, &ctx, &[1.0, 2.0], &[true; 24]);
        assert_eq!(out.status, AllocStatus::InvalidInput, "wrong wrench length");
    }

    #[test]
    fn non_milp_methods_are_rejected() {
        let ctx = context("ref24", 10.0 / 3.0);
        let err = MilpAllocator::new(Method::Lp, &ctx).err().unwrap();
        assert!(err.to_string().contains("method"), "{err}");
    }

    /// Every raw thrust in a piece of eqs. 2.25-2.31, every delivered thrust in {0} u [u_dead,
    /// u_max], and the wrench rows of eq. 2.19/2.20 met.
    fn check_semicontinuous(
        method: Method,
        ctx: &AllocContext,
        t: &DVector<f64>,
        out: &Allocation,
    ) {
        let allocator = MilpAllocator::new(method, ctx).unwrap();
        assert!(
            allocator.objective_of(&out.u_raw).is_some(),
            "{method}: raw {:?} leaves the semi-continuous set",
            out.u_raw
        );
        for &u in &out.u {
            assert!(
                u == 0.0 || (u >= ctx.u_dead - 1e-9 && u <= ctx.u_max + 1e-9),
                "{method}: delivered {u} in the dead zone"
            );
        }
        let produced = &ctx.b * DVector::from_column_slice(&out.u_raw);
        for j in 0..ctx.m() {
            let tol = match method {
                Method::MilpTol if ctx.axes[j] < 3 => ctx.settings.milp_tol_force,
                Method::MilpTol => ctx.settings.milp_tol_torque,
                _ => 0.0,
            };
            let (lo, hi) = if t[j] >= 0.0 {
                ((t[j] - tol).max(0.0), t[j])
            } else {
                (t[j], (t[j] + tol).min(0.0))
            };
            assert!(
                produced[j] >= lo - 1e-6 && produced[j] <= hi + 1e-6,
                "{method}: row {j} = {} outside [{lo}, {hi}]",
                produced[j]
            );
        }
    }

    #[test]
    fn random_ref24_wrenches_stay_semicontinuous_with_and_without_masks() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        for f_ctrl in [10.0 / 3.0, 40.0 / 3.0] {
            let ctx = context("ref24", f_ctrl);
            for method in [Method::Milp, Method::MilpBand, Method::MilpTol] {
                let mut allocator = MilpAllocator::new(method, &ctx).unwrap();
                let mut out = Allocation::new(24);
                let mut solved = 0;
                while solved < 6 {
                    // Moderate wrenches (inside the envelope) so that masks keep them feasible.
                    let t = DVector::from_fn(6, |_, _| rng.gen_range(-8.0..8.0));
                    let mut available = [true; 24];
                    if solved % 2 == 1 {
                        available[rng.gen_range(0..24)] = false;
                    }
                    allocator.allocate(&t, &available, &mut out);
                    if matches!(out.status, AllocStatus::Ok | AllocStatus::DeadZoneCorrected) {
                        check_semicontinuous(method, &ctx, &t, &out);
                        for (i, a) in available.iter().enumerate() {
                            assert!(a | (out.u_raw[i] == 0.0 && out.u[i] == 0.0));
                        }
                        solved += 1;
                    }
                }
            }
        }
    }

    #[test]
    fn interior_point_backend_reaches_the_same_optimum() {
        // The search must not depend on vertex solutions: Clarabel's interior points give the
        // same optimal objective (tolerances 1e-10), only with more nodes.
        let ctx = context("ref24", 10.0 / 3.0);
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut simplex = MilpAllocator::new(Method::Milp, &ctx).unwrap();
        let clarabel = Box::new(crate::solver::clarabel_lp::ClarabelLp::new());
        let mut interior = MilpAllocator::with_solver(Method::Milp, &ctx, clarabel).unwrap();
        let (mut a, mut b) = (Allocation::new(24), Allocation::new(24));
        for _ in 0..3 {
            let t = DVector::from_fn(6, |_, _| rng.gen_range(-6.0..6.0));
            simplex.allocate(&t, &[true; 24], &mut a);
            interior.allocate(&t, &[true; 24], &mut b);
            assert_eq!(a.status, AllocStatus::Ok);
            assert_eq!(b.status, AllocStatus::Ok);
            let (fa, fb) = (
                simplex.objective_of(&a.u_raw).unwrap(),
                simplex.objective_of(&b.u_raw).unwrap(),
            );
            assert!(
                (fa - fb).abs() < 1e-6 * fa.max(1.0),
                "simplex {fa}, clarabel {fb}"
            );
        }
    }

    /// Independent reference: enumerate every assignment of thrusters to pieces and solve the
    /// resulting LP (exact per-piece cost), keeping the cheapest. Exponential, so tiny layouts.
    fn brute_force_optimum(ctx: &AllocContext, pieces: &[Piece], t: &[f64]) -> f64 {
        use crate::solver::clarabel_lp::ClarabelLp;
        let n = ctx.n();
        let mut best = f64::INFINITY;
        let mut choice = vec![0usize; n];
        let combos = pieces.len().pow(n as u32);
        let mut x = vec![0.0; n];
        for mut code in 0..combos {
            for c in choice.iter_mut() {
                *c = code % pieces.len();
                code /= pieces.len();
            }
            let lo: Vec<f64> = choice.iter().map(|&p| pieces[p].lo).collect();
            let hi: Vec<f64> = choice.iter().map(|&p| pieces[p].hi).collect();
            let c = vec![ctx.settings.k1; n];
            let fixed: f64 = choice.iter().map(|&p| pieces[p].fixed_cost).sum();
            let problem = LpProblem {
                a: &ctx.b,
                b: t,
                c: &c,
                lo: &lo,
                hi: &hi,
            };
            let outcome = ClarabelLp::new().solve(&problem, &mut x);
            if outcome.status == LpStatus::Optimal {
                best = best.min(outcome.objective + fixed);
            }
        }
        best
    }

    #[test]
    fn matches_exhaustive_piece_enumeration_on_a_small_layout() {
        // Five thrusters on two axes (Fx, Ty), mixed lever arms.
        let layout = crate::config::Layout::from_json(
            r#"{"name":"small5","axes":["Fx","Ty"],"thrusters":[
                {"name":"A","column":[1,0,0,0,0.5,0]},
                {"name":"B","column":[1,0,0,0,-0.5,0]},
                {"name":"C","column":[-1,0,0,0,0.3,0]},
                {"name":"D","column":[-1,0,0,0,-0.7,0]},
                {"name":"E","column":[0.2,0,0,0,1,0]}]}"#,
        )
        .unwrap();
        let geometry = Geometry::from_layout(&layout).unwrap();
        let settings = TmfSettings {
            f_ctrl: 40.0 / 3.0,
            ..Default::default()
        };
        let ctx = AllocContext::new(&geometry, &settings);
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut compared = 0;
        while compared < 12 {
            let t = [rng.gen_range(-3.0..3.0), rng.gen_range(-1.5..1.5)];
            for method in [Method::Milp, Method::MilpBand] {
                let mut allocator = MilpAllocator::new(method, &ctx).unwrap();
                let mut out = Allocation::new(5);
                allocator.allocate(&DVector::from_column_slice(&t), &[true; 5], &mut out);
                if !matches!(out.status, AllocStatus::Ok | AllocStatus::DeadZoneCorrected) {
                    continue;
                }
                let reference = brute_force_optimum(&ctx, allocator.pieces(), &t);
                let ours = allocator.objective_of(&out.u_raw).unwrap();
                assert!(
                    (ours - reference).abs() <= 1e-6 * reference.abs().max(1.0),
                    "{method} T = {t:?}: B&B {ours}, enumeration {reference}"
                );
                compared += 1;
            }
        }
    }
}
