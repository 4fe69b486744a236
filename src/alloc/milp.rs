//! MILP allocation (thesis section 2.3.3): `milp` (MILP1, eqs. 2.14-2.32), `milp_band` (MILP2,
//! eq. 2.33) and `milp_tol` (MILP3, eq. 2.19 with tolerances), solved to proven optimality by a
//! branch-and-bound of our own over LP relaxations.
//!
//! ## The formulation, per thruster
//!
//! The big-M rows of eqs. 2.25 (flag `z_i = u_dead > u_i`, `M = u_max + c_num` of eq. 2.24),
//! 2.28 (flag `y_i = u_i > 0`) and 2.31 (`w_i = z_i & y_i`) leave each thruster a few *pieces*,
//! one per consistent flag pair (see [`thrust_pieces`]):
//!
//! | piece          | z | y | w | thrust interval              | cost `f^T x` (eq. 2.16)  |
//! |----------------|---|---|---|------------------------------|--------------------------|
//! | off            | 1 | 0 | 0 | `[0, b5]`                    | `k1 u`                   |
//! | dead (penalty) | 1 | 1 | 1 | `[c_num, u_dead - c_num]`    | `k1 u + k2 + n u_dead`   |
//! | on             | 0 | 1 | 0 | `[u_dead, u_max]`            | `k1 u + k2`              |
//!
//! with `b5 = 0` (eq. 2.29) for MILP1/MILP3 and `b5 = u_disc` (eq. 2.33) for MILP2. The wrench
//! rows are eq. 2.20: equality for MILP1/MILP2; for MILP3, eq. 2.19 with `p` = the tolerances
//! toward *smaller* magnitude: row `j` lies in `[max(T_j - tol, 0), T_j]` for `T_j >= 0` and in
//! `[T_j, min(T_j + tol, 0)]` for `T_j < 0` (one bounded zero-cost slack column per row).
//!
//! ## Branch-and-bound
//!
//! A node gives each thruster a set of allowed pieces (all of them at the root, none for an
//! unavailable thruster, which is held at zero). Its LP relaxation prices a thruster with the
//! lower convex envelope of its cost over the allowed pieces (one LP column per envelope
//! segment; MILP1 root: `(k1 + k2/u_max) u`; MILP2 root: `k1 u` up to `u_disc`, then slope
//! `k1 + k2/(u_max - u_disc)`; a single piece: its own bounds and exact cost). The envelope is the
//! tightest separable underestimator, so every node bound is valid. Per node:
//!
//! 1. the LP point is offered as incumbent at its true cost when every thrust lies in a piece;
//!    when also the envelope equals the true cost at every thrust, the node is solved exactly;
//! 2. otherwise duals `lambda` are estimated from the LP point (least squares over the columns
//!    strictly inside their bounds) and the Lagrangian bound
//!    `L = lambda^T b + sum_i min_{p allowed} min_{u in p} (cost_p(u) - lambda^T B_i u)` (plus the
//!    MILP3 slack terms) removes every piece `p` of thruster `i` whose bound
//!    `L - min_i + min_{u in p}(..)` reaches the incumbent (reduced-cost fixing; weak duality makes
//!    it valid for *any* `lambda`). If pieces were removed, the node is solved again;
//! 3. else the thruster with the largest envelope gap is branched on, one child per allowed
//!    piece; each child inherits `max(bound, Lagrangian child bound)`, and the child with the
//!    lowest `bound + k1 * distance(LP thrust, piece)` is explored first.
//!
//! Nodes are pruned when their bound is within a relative 1e-9 of the incumbent.
//!
//! The search is depth-first with an explicit stack: an expansion pops one node and pushes at
//! most `P` (pieces, `P <= 4`), every level fixes one more thruster, and a re-solve replaces the
//! node it pops, so the stack never holds more than `n (P - 1) + 1` nodes. It is sized for that
//! in [`MilpAllocator::new`] and cannot overflow: the search always runs to completion and returns
//! the true optimum (exact up to the LP tolerances). A node LP on which the simplex fails is
//! re-solved by the interior-point backend (which allocates); only if both fail is the result
//! reported as [`AllocStatus::SolverFallback`], because optimality is then not proven.
//!
//! Outside the controllability envelope (root relaxation infeasible), or when no thrust vector of
//! the semi-continuous set realises the wrench, the sign-preserving QP of `qp` provides the
//! assignment ([`AllocStatus::OutsideEnvelope`]), followed by the plain dead-zone cut.
//!
//! Dead-zone handling of the result: thrusts of the `dead` piece and positive thrusts of MILP2's
//! band (`y = 0`) are set to zero ([`AllocStatus::DeadZoneCorrected`]); the rest is used as is.
//!
//! ## Measured on ref24
//!
//! 1000 scenario-1 wrenches (uniform +-40 N / N m, inside the envelope), f_pwm = 333 Hz, release
//! build, simplex backend, on a shared and busy 2-core machine (times are indicative only; a
//! throwaway probe, nothing here is asserted in tests):
//!
//! | f_ctrl   | method      | node LPs mean / max | time mean / max [ms] | stack max (bound 49) |
//! |----------|-------------|---------------------|----------------------|----------------------|
//! | 3.33 Hz  | `milp`      | 67 / 614            | 1.3 / 13             | 19                   |
//! | 3.33 Hz  | `milp_band` | 59 / 480            | 2.1 / 16             | 17                   |
//! | 3.33 Hz  | `milp_tol`  | 65 / 648            | 1.5 / 14             | 18                   |
//! | 13.33 Hz | `milp`      | 79 / 1396           | 1.3 / 17             | 33                   |
//! | 13.33 Hz | `milp_band` | 50 / 494            | 1.9 / 20             | 23                   |
//! | 13.33 Hz | `milp_tol`  | 77 / 888            | 1.8 / 29             | 30                   |
//!
//! Step 2 removes about 60 (3.33 Hz) to 95 (13.33 Hz) pieces per solve; without it (and without
//! the Lagrangian child bounds) the same wrenches need 1.5-3.7 times as many node LPs. No heap allocation happens in `solve` (checked with a
//! counting allocator). Mean assigned thrusters: 9.18 (MILP1) and 9.11 (MILP3) at 3.33 Hz,
//! 9.27 and 9.19 at 13.33 Hz, against 9.24/9.16 and 9.32/9.23 in the thesis' Table 2.10, whose
//! `intlinprog` runs used MATLAB's default options (relative gap tolerance 1e-4).

use super::qp::SignPreservingQp;
use super::{clip_and_cut, AllocContext, AllocStatus, Allocation, Allocator, Method};
use crate::geometry::Geometry;
use crate::settings::SettingsError;
use crate::solver::clarabel_lp::ClarabelLp;
use crate::solver::simplex::Simplex;
use crate::solver::{LpProblem, LpSolver, LpStatus};
use nalgebra::{DMatrix, DVector};

/// Relative tolerance of the incumbent cut-off (a node is pruned when its bound is within this
/// fraction of the incumbent).
const PRUNE_TOLERANCE: f64 = 1e-9;
/// A thrust within this fraction of `u_max` of a piece counts as inside it (LP round-off).
const SNAP_TOLERANCE: f64 = 1e-9;
/// A column counts as strictly inside its bounds (basic) beyond this fraction of its range.
const INTERIOR_TOLERANCE: f64 = 1e-9;
/// Node mask of an unavailable thruster: no piece, thrust exactly zero.
const FORCED_OFF: u8 = 0;
/// Incumbent piece of an unavailable thruster.
const NO_PIECE: u8 = u8::MAX;

/// One consistent flag combination of eqs. 2.25, 2.28 and 2.31: a thrust interval and its cost
/// `fixed_cost + k1 u`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Piece {
    pub lo: f64,
    pub hi: f64,
    /// `k2 y + n u_dead w` (eq. 2.16).
    pub fixed_cost: f64,
    /// `y_i` (eq. 2.27): counted as an active thruster.
    pub active: bool,
    /// `w_i` (eq. 2.30): penalised dead-zone thrust.
    pub dead: bool,
}

impl Piece {
    fn cost(&self, k1: f64, u: f64) -> f64 {
        self.fixed_cost + k1 * u
    }

    /// Distance of `u` from the interval.
    fn distance(&self, u: f64) -> f64 {
        (self.lo - u).max(u - self.hi).max(0.0)
    }

    /// Thrust this piece hands to the modulator: zero for penalised dead-zone thrust and for
    /// MILP2's unpenalised band (eq. 2.33), the thrust itself otherwise.
    fn delivered(&self, u: f64) -> f64 {
        if self.dead || !self.active {
            0.0
        } else {
            u
        }
    }
}

/// The pieces every thruster may take (see the module table), dominated ones removed.
///
/// `z = 0` needs `u >= u_dead`, `z = 1` needs `u <= u_dead - c_num` (eq. 2.25 with
/// `M = u_max + c_num`, eq. 2.24); `y = 0` needs `u <= b5`, `y = 1` needs `u >= c_num`
/// (eq. 2.28, `b5` of eq. 2.29 or 2.33); `w = z y` (eq. 2.31).
pub fn thrust_pieces(
    u_max: f64,
    u_dead: f64,
    c_num: f64,
    band: f64,
    k2: f64,
    dead_penalty: f64,
) -> Vec<Piece> {
    let z_interval = |z: bool| {
        if z {
            (0.0, u_dead - c_num)
        } else {
            (u_dead, u_max)
        }
    };
    let y_interval = |y: bool| if y { (c_num, u_max) } else { (0.0, band) };
    let mut pieces = Vec::with_capacity(4);
    for z in [true, false] {
        for y in [false, true] {
            let (zl, zh) = z_interval(z);
            let (yl, yh) = y_interval(y);
            let (lo, hi) = (zl.max(yl).max(0.0), zh.min(yh).min(u_max));
            if lo <= hi {
                let dead = z && y;
                let fixed_cost = if y { k2 } else { 0.0 } + if dead { dead_penalty } else { 0.0 };
                pieces.push(Piece {
                    lo,
                    hi,
                    fixed_cost,
                    active: y,
                    dead,
                });
            }
        }
    }
    let dominated = |q: &Piece| {
        pieces
            .iter()
            .any(|p| p != q && p.lo <= q.lo && q.hi <= p.hi && p.fixed_cost <= q.fixed_cost)
    };
    pieces.iter().filter(|q| !dominated(q)).copied().collect()
}

/// One segment of a convex envelope: `width` newtons at `slope` per newton.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Segment {
    width: f64,
    slope: f64,
}

/// Lower convex envelope of `cost_p(u) = fixed_p + k1 u` over the union of some pieces: the
/// lower hull of their end points, from its leftmost point `(start_u, start_cost)`.
#[derive(Debug, Clone, PartialEq, Default)]
struct Envelope {
    start_u: f64,
    start_cost: f64,
    segments: Vec<Segment>,
}

impl Envelope {
    fn of<'a>(pieces: impl Iterator<Item = &'a Piece>, k1: f64) -> Envelope {
        let mut points: Vec<(f64, f64)> = pieces
            .flat_map(|p| [(p.lo, p.cost(k1, p.lo)), (p.hi, p.cost(k1, p.hi))])
            .collect();
        points.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
        points.dedup_by(|later, earlier| later.0 == earlier.0);
        let mut hull: Vec<(f64, f64)> = Vec::with_capacity(points.len());
        for point in points {
            while let [.., o, a] = hull[..] {
                let cross = (a.0 - o.0) * (point.1 - o.1) - (a.1 - o.1) * (point.0 - o.0);
                if cross > 0.0 {
                    break;
                }
                hull.pop();
            }
            hull.push(point);
        }
        let Some(&(start_u, start_cost)) = hull.first() else {
            return Envelope::default();
        };
        let segments = hull
            .windows(2)
            .map(|w| Segment {
                width: w[1].0 - w[0].0,
                slope: (w[1].1 - w[0].1) / (w[1].0 - w[0].0),
            })
            .collect();
        Envelope {
            start_u,
            start_cost,
            segments,
        }
    }

    /// Envelope value at `u` (inside its domain).
    fn at(&self, u: f64) -> f64 {
        let mut rest = u - self.start_u;
        let mut value = self.start_cost;
        for s in &self.segments {
            let part = rest.clamp(0.0, s.width);
            value += s.slope * part;
            rest -= part;
        }
        value
    }
}

/// Work counters of the last solve (for benchmarks and the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SearchStats {
    /// Node LPs solved.
    pub lp_solves: usize,
    /// Nodes taken from the stack (including those pruned without an LP).
    pub nodes: usize,
    /// Largest stack depth reached.
    pub max_stack: usize,
    /// Pieces removed by the Lagrangian (reduced-cost) test.
    pub eliminated: usize,
    /// Node LPs the simplex failed on and the interior-point backup solved.
    pub backup_solves: usize,
}

/// How the branch-and-bound ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum SearchEnd {
    /// Proven optimum in the incumbent.
    Optimal,
    /// The root relaxation is infeasible: outside the controllability envelope.
    RootInfeasible,
    /// The relaxation is feasible but no point of the semi-continuous set is.
    NoSolution,
    /// Some node LP failed on both backends; the incumbent (if any) is not proven optimal.
    LpFailed,
}

/// Depth-first node stack with preallocated storage: node `k` is `masks[k n .. (k + 1) n]`
/// (allowed pieces per thruster, one bit each) plus a lower bound.
#[derive(Debug, Clone)]
struct NodeStack {
    n: usize,
    masks: Vec<u8>,
    lower_bounds: Vec<f64>,
    len: usize,
}

impl NodeStack {
    fn new(n: usize, capacity: usize) -> NodeStack {
        NodeStack {
            n,
            masks: vec![0; n * capacity],
            lower_bounds: vec![0.0; capacity],
            len: 0,
        }
    }

    /// Pushes `masks`, optionally with thruster `i` fixed to `piece`. Returns false when full,
    /// which the documented capacity rules out.
    fn push(&mut self, masks: &[u8], fix: Option<(usize, u8)>, lower_bound: f64) -> bool {
        if self.len == self.lower_bounds.len() {
            return false;
        }
        let slot = &mut self.masks[self.len * self.n..(self.len + 1) * self.n];
        slot.copy_from_slice(masks);
        if let Some((i, piece)) = fix {
            slot[i] = 1 << piece;
        }
        self.lower_bounds[self.len] = lower_bound;
        self.len += 1;
        true
    }

    /// Pops the top node into `masks`, returning its lower bound.
    fn pop(&mut self, masks: &mut [u8]) -> Option<f64> {
        self.len = self.len.checked_sub(1)?;
        masks.copy_from_slice(&self.masks[self.len * self.n..(self.len + 1) * self.n]);
        Some(self.lower_bounds[self.len])
    }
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
}

/// Dual estimate and Lagrangian bounds of the current node (step 2 of the module doc).
#[derive(Debug, Clone)]
struct Lagrangian {
    lambda: Vec<f64>,
    normal: Vec<f64>,
    /// `min_{u in p} (cost_p(u) - lambda^T B_i u)` at `i * P + p`.
    piece_bound: Vec<f64>,
    /// Minimum of `piece_bound` over the allowed pieces of each thruster.
    thruster_bound: Vec<f64>,
    /// The Lagrangian bound `L`.
    total: f64,
}

/// The best point found so far: thrust and piece per thruster, and its cost (eq. 2.16).
#[derive(Debug, Clone)]
struct Incumbent {
    u: Vec<f64>,
    piece: Vec<u8>,
    cost: f64,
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
    /// MILP3: tolerance of each wrench row (forces, then torques; eq. 2.19).
    row_tolerance: Option<Vec<f64>>,
    lp: NodeLp,
    solver: Box<dyn LpSolver>,
    /// Used only when `solver` fails on a node.
    backup_solver: ClarabelLp,
    stack: NodeStack,
    node_masks: Vec<u8>,
    node_u: Vec<f64>,
    node_piece: Vec<u8>,
    lagrangian: Lagrangian,
    child_order: Vec<(f64, f64, u8)>,
    incumbent: Incumbent,
    available: Vec<bool>,
    qp: SignPreservingQp,
    stats: SearchStats,
}

impl MilpAllocator {
    /// Allocator for `method` (`milp`, `milp_band` or `milp_tol`) on the simplex kernel.
    pub fn new(method: Method, ctx: &AllocContext) -> Result<Self, SettingsError> {
        let (rows, columns) = Self::lp_size(method, ctx);
        Self::with_solver(method, ctx, Box::new(Simplex::new(rows, columns)))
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
        let columns_per_thruster = columns_per_thruster(&envelopes);
        let row_tolerance = (method == Method::MilpTol).then(|| {
            ctx.axes
                .iter()
                .map(|&axis| match axis < 3 {
                    true => ctx.settings.milp_tol_force,
                    false => ctx.settings.milp_tol_torque,
                })
                .collect()
        });
        let lp = node_lp(ctx, columns_per_thruster, row_tolerance.is_some());
        let capacity = n * (pieces.len() - 1) + 1;
        let p = pieces.len();
        Ok(MilpAllocator {
            method,
            n,
            m,
            k1: ctx.settings.k1,
            u_max: ctx.u_max,
            u_dead: ctx.u_dead,
            full_mask: ((1u16 << p) - 1) as u8,
            pieces,
            envelopes,
            row_tolerance,
            lp,
            solver,
            backup_solver: ClarabelLp::new(),
            stack: NodeStack::new(n, capacity),
            node_masks: vec![0; n],
            node_u: vec![0.0; n],
            node_piece: vec![0; n],
            lagrangian: Lagrangian {
                lambda: vec![0.0; m],
                normal: vec![0.0; m * m],
                piece_bound: vec![0.0; n * p],
                thruster_bound: vec![0.0; n],
                total: f64::NEG_INFINITY,
            },
            child_order: Vec::with_capacity(p),
            incumbent: Incumbent {
                u: vec![0.0; n],
                piece: vec![NO_PIECE; n],
                cost: f64::INFINITY,
            },
            available: vec![false; n],
            qp: SignPreservingQp::new(ctx, ctx.settings.qp_k),
            stats: SearchStats::default(),
        })
    }

    /// Rows and columns of the node LP.
    fn lp_size(method: Method, ctx: &AllocContext) -> (usize, usize) {
        let envelopes = envelopes_of(&pieces_for(method, ctx), ctx.settings.k1);
        let slack = if method == Method::MilpTol {
            ctx.m()
        } else {
            0
        };
        (ctx.m(), ctx.n() * columns_per_thruster(&envelopes) + slack)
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
            .map(|&ui| self.cheapest_piece(ui).map(|(_, cost, _)| cost))
            .sum()
    }

    /// Cheapest piece containing `u` (within the snap tolerance): (index, cost, snapped thrust).
    fn cheapest_piece(&self, u: f64) -> Option<(u8, f64, f64)> {
        let snap = SNAP_TOLERANCE * self.u_max;
        let mut best: Option<(u8, f64, f64)> = None;
        for (index, piece) in self.pieces.iter().enumerate() {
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

    /// Right-hand side of the wrench rows: `T` (eq. 2.20 with p = 0), or for MILP3 the lower end
    /// of each row's tolerated interval, the slack's upper bound being the interval's width.
    fn set_wrench_rows(&mut self, t: &DVector<f64>) {
        let slack_start = self.n * self.lp.columns_per_thruster;
        for j in 0..self.m {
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

    /// Writes bounds and costs of the node in `node_masks`; returns the constant cost term.
    fn set_node_columns(&mut self) -> f64 {
        let k = self.lp.columns_per_thruster;
        let mut constant = 0.0;
        for i in 0..self.n {
            let columns = i * k..(i + 1) * k;
            self.lp.lo[columns.clone()].fill(0.0);
            self.lp.hi[columns.clone()].fill(0.0);
            self.lp.c[columns].fill(0.0);
            let mask = self.node_masks[i];
            if mask == FORCED_OFF {
                continue;
            }
            let envelope = &self.envelopes[mask as usize];
            // The first column carries the envelope's start point as its lower bound.
            self.lp.lo[i * k] = envelope.start_u;
            self.lp.hi[i * k] = envelope.start_u;
            constant += envelope.start_cost;
            for (s, segment) in envelope.segments.iter().enumerate() {
                self.lp.hi[i * k + s] += segment.width;
                self.lp.c[i * k + s] = segment.slope;
            }
            if let Some(first) = envelope.segments.first() {
                constant -= first.slope * envelope.start_u;
            }
        }
        constant
    }

    /// Cut-off for node bounds: the incumbent minus the relative tolerance.
    fn cutoff(&self) -> f64 {
        let cost = self.incumbent.cost;
        if cost.is_finite() {
            cost - PRUNE_TOLERANCE * cost.abs().max(1.0)
        } else {
            f64::INFINITY
        }
    }

    /// Thrust of thruster `i` at the current LP point.
    fn lp_thrust(&self, i: usize) -> f64 {
        let k = self.lp.columns_per_thruster;
        self.lp.x[i * k..(i + 1) * k].iter().sum()
    }

    /// Step 1: offers the LP point as incumbent and returns the thruster to branch on (None when
    /// the envelope prices every thrust exactly).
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
            } else if let Some(found) = self.cheapest_piece(u) {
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
        }
        worst.map(|(i, _)| i)
    }

    /// Least-squares duals from the columns strictly inside their bounds (`B_F^T lambda = c_F`,
    /// regularised): exact at a non-degenerate optimal vertex, a valid multiplier in any case.
    fn estimate_duals(&mut self) {
        let m = self.m;
        let lg = &mut self.lagrangian;
        lg.normal.fill(0.0);
        lg.lambda.fill(0.0);
        for j in 0..self.lp.c.len() {
            let (lo, hi, x) = (self.lp.lo[j], self.lp.hi[j], self.lp.x[j]);
            let margin = INTERIOR_TOLERANCE * (hi - lo).max(1.0);
            if x <= lo + margin || x >= hi - margin {
                continue;
            }
            let column = self.lp.a.column(j);
            for r in 0..m {
                lg.lambda[r] += self.lp.c[j] * column[r];
                for s in 0..m {
                    lg.normal[r * m + s] += column[r] * column[s];
                }
            }
        }
        let trace: f64 = (0..m).map(|r| lg.normal[r * m + r]).sum();
        for r in 0..m {
            lg.normal[r * m + r] += 1e-12 * (1.0 + trace);
        }
        if !cholesky_solve(&mut lg.normal, &mut lg.lambda, m) {
            lg.lambda.fill(0.0);
        }
    }

    /// Step 2: Lagrangian bounds of every allowed piece for the current `lambda`.
    fn lagrangian_bounds(&mut self) {
        self.estimate_duals();
        let p_count = self.pieces.len();
        let lg = &mut self.lagrangian;
        let mut total: f64 = lg.lambda.iter().zip(&self.lp.b).map(|(l, b)| l * b).sum();
        if self.row_tolerance.is_some() {
            let slack_start = self.n * self.lp.columns_per_thruster;
            for j in 0..self.m {
                total += (lg.lambda[j] * self.lp.hi[slack_start + j]).min(0.0);
            }
        }
        for i in 0..self.n {
            let column = self.lp.a.column(i * self.lp.columns_per_thruster);
            let priced: f64 = (0..self.m).map(|r| lg.lambda[r] * column[r]).sum();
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
    fn piece_lower_bound(&self, i: usize, p: usize) -> f64 {
        let lg = &self.lagrangian;
        lg.total - lg.thruster_bound[i] + lg.piece_bound[i * self.pieces.len() + p]
    }

    /// Removes the pieces whose Lagrangian bound reaches the cut-off. Returns (changed, empty):
    /// whether a mask shrank and whether some thruster has no piece left (node pruned).
    fn eliminate_pieces(&mut self) -> (bool, bool) {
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

    /// Step 3: one child per allowed piece of thruster `i`; the one with the lowest estimate
    /// (Lagrangian bound plus `k1` times the distance of the LP thrust) is popped first.
    fn push_children(&mut self, i: usize, bound: f64) {
        let u = self.lp_thrust(i);
        let mask = self.node_masks[i];
        let cutoff = self.cutoff();
        self.child_order.clear();
        for (p, piece) in self.pieces.iter().enumerate() {
            if mask & (1 << p) != 0 {
                let lower_bound = bound.max(self.piece_lower_bound(i, p));
                let estimate = lower_bound + self.k1 * piece.distance(u);
                self.child_order.push((estimate, lower_bound, p as u8));
            }
        }
        // Pushed in reverse: the child with the lowest estimate is popped first.
        self.child_order
            .sort_unstable_by(|a, b| b.0.total_cmp(&a.0).then(b.1.total_cmp(&a.1)));
        for index in 0..self.child_order.len() {
            let (_, lower_bound, p) = self.child_order[index];
            if lower_bound < cutoff {
                let pushed = self.stack.push(&self.node_masks, Some((i, p)), lower_bound);
                debug_assert!(pushed, "stack capacity n (P - 1) + 1 is never exceeded");
            }
        }
        self.stats.max_stack = self.stats.max_stack.max(self.stack.len);
    }

    /// Solves the node LP on the simplex, falling back to the interior-point backend.
    fn solve_node_lp(&mut self) -> (LpStatus, f64) {
        let problem = LpProblem {
            a: &self.lp.a,
            b: &self.lp.b,
            c: &self.lp.c,
            lo: &self.lp.lo,
            hi: &self.lp.hi,
        };
        let mut outcome = self.solver.solve(&problem, &mut self.lp.x);
        if outcome.status == LpStatus::Failed {
            outcome = self.backup_solver.solve(&problem, &mut self.lp.x);
            self.stats.backup_solves += 1;
        }
        self.stats.lp_solves += 1;
        (outcome.status, outcome.objective)
    }

    /// Depth-first branch-and-bound from the root where unavailable thrusters are forced off.
    fn search(&mut self, t: &DVector<f64>) -> SearchEnd {
        self.stats = SearchStats::default();
        self.incumbent.cost = f64::INFINITY;
        self.set_wrench_rows(t);
        for (mask, &available) in self.node_masks.iter_mut().zip(&self.available) {
            *mask = if available {
                self.full_mask
            } else {
                FORCED_OFF
            };
        }
        self.stack.len = 0;
        self.stack.push(&self.node_masks, None, f64::NEG_INFINITY);
        let mut lp_failed = false;
        let mut is_root = true;
        while let Some(lower_bound) = self.stack.pop(&mut self.node_masks) {
            self.stats.nodes += 1;
            if lower_bound >= self.cutoff() {
                continue;
            }
            let constant = self.set_node_columns();
            let (status, objective) = self.solve_node_lp();
            match (status, std::mem::replace(&mut is_root, false)) {
                (LpStatus::Optimal, _) => {}
                (LpStatus::Infeasible, true) => return SearchEnd::RootInfeasible,
                (LpStatus::Infeasible, false) => continue,
                (LpStatus::Failed, _) => {
                    lp_failed = true;
                    continue;
                }
            }
            let bound = objective + constant;
            if bound >= self.cutoff() {
                continue;
            }
            let Some(branch_on) = self.examine_node(bound) else {
                continue;
            };
            if bound >= self.cutoff() {
                continue;
            }
            self.lagrangian_bounds();
            match self.eliminate_pieces() {
                (_, true) => continue,
                (true, false) => {
                    self.stack.push(&self.node_masks, None, bound);
                }
                (false, false) => self.push_children(branch_on, bound),
            }
        }
        match (lp_failed, self.incumbent.cost.is_finite()) {
            (true, _) => SearchEnd::LpFailed,
            (false, true) => SearchEnd::Optimal,
            (false, false) => SearchEnd::NoSolution,
        }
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

    /// Sign-preserving QP, then the plain dead-zone cut.
    fn qp_fallback(&mut self, t: &DVector<f64>, out: &mut Allocation, status: AllocStatus) {
        if !self.qp.solve(t, &self.available, &mut out.u_raw) {
            out.set_zero(AllocStatus::SolverFallback);
            return;
        }
        for (raw, &available) in out.u_raw.iter_mut().zip(&self.available) {
            if !available {
                *raw = 0.0;
            }
        }
        out.corrected = clip_and_cut(&out.u_raw, &mut out.u, self.u_max, self.u_dead);
        out.status = status;
    }
}

impl Allocator for MilpAllocator {
    fn method(&self) -> Method {
        self.method
    }

    fn update_geometry(&mut self, geometry: &Geometry) {
        if geometry.b.shape() != (self.m, self.n) {
            return;
        }
        let k = self.lp.columns_per_thruster;
        for i in 0..self.n {
            for column in i * k..(i + 1) * k {
                self.lp
                    .a
                    .column_mut(column)
                    .copy_from(&geometry.b.column(i));
            }
        }
        self.qp.set_matrix(&geometry.b);
    }

    fn solve(&mut self, t: &DVector<f64>, available: &[bool], out: &mut Allocation) {
        if out.u.len() != self.n || out.u_raw.len() != self.n {
            *out = Allocation::new(self.n);
        }
        if t.len() != self.m || t.iter().any(|v| !v.is_finite()) {
            out.set_zero(AllocStatus::InvalidInput);
            return;
        }
        for (i, slot) in self.available.iter_mut().enumerate() {
            *slot = available.get(i).copied().unwrap_or(false);
        }
        match self.search(t) {
            SearchEnd::Optimal => self.write_incumbent(out, AllocStatus::Ok),
            SearchEnd::LpFailed if self.incumbent.cost.is_finite() => {
                self.write_incumbent(out, AllocStatus::SolverFallback)
            }
            SearchEnd::LpFailed => self.qp_fallback(t, out, AllocStatus::SolverFallback),
            SearchEnd::RootInfeasible | SearchEnd::NoSolution => {
                self.qp_fallback(t, out, AllocStatus::OutsideEnvelope)
            }
        }
    }
}

fn pieces_for(method: Method, ctx: &AllocContext) -> Vec<Piece> {
    let band = if method == Method::MilpBand {
        ctx.u_disc
    } else {
        0.0
    };
    let dead_penalty = ctx.n() as f64 * ctx.u_dead; // eq. 2.16: 1 n u_dead per flagged thruster
    let (u_max, u_dead, c_num, k2) = (ctx.u_max, ctx.u_dead, ctx.c_num(), ctx.settings.k2);
    thrust_pieces(u_max, u_dead, c_num, band, k2, dead_penalty)
}

/// Envelope of every non-empty subset of the pieces, indexed by bit mask (index 0 unused).
fn envelopes_of(pieces: &[Piece], k1: f64) -> Vec<Envelope> {
    (0..1usize << pieces.len())
        .map(|mask| {
            let chosen = pieces
                .iter()
                .enumerate()
                .filter(|(p, _)| mask & (1 << p) != 0)
                .map(|(_, piece)| piece);
            Envelope::of(chosen, k1)
        })
        .collect()
}

fn columns_per_thruster(envelopes: &[Envelope]) -> usize {
    envelopes
        .iter()
        .map(|e| e.segments.len())
        .max()
        .unwrap_or(0)
        .max(1)
}

/// The constant constraint matrix `[B .. B | -I]`: `K` copies of each thruster column, then the
/// MILP3 slacks.
fn node_lp(ctx: &AllocContext, columns_per_thruster: usize, slack: bool) -> NodeLp {
    let (n, m) = (ctx.n(), ctx.m());
    let columns = n * columns_per_thruster + if slack { m } else { 0 };
    let mut a = DMatrix::zeros(m, columns);
    for i in 0..n {
        for k in 0..columns_per_thruster {
            a.column_mut(i * columns_per_thruster + k)
                .copy_from(&ctx.b.column(i));
        }
    }
    if slack {
        for j in 0..m {
            a[(j, n * columns_per_thruster + j)] = -1.0;
        }
    }
    NodeLp {
        a,
        b: vec![0.0; m],
        c: vec![0.0; columns],
        lo: vec![0.0; columns],
        hi: vec![0.0; columns],
        x: vec![0.0; columns],
        columns_per_thruster,
    }
}

/// In-place Cholesky solve of the symmetric positive definite `m x m` system `a x = rhs`
/// (row-major `a`, overwritten); false when `a` is not positive definite.
fn cholesky_solve(a: &mut [f64], rhs: &mut [f64], m: usize) -> bool {
    for j in 0..m {
        let mut diagonal = a[j * m + j];
        for k in 0..j {
            diagonal -= a[j * m + k] * a[j * m + k];
        }
        if diagonal.is_nan() || diagonal <= 0.0 {
            return false;
        }
        let pivot = diagonal.sqrt();
        a[j * m + j] = pivot;
        for i in j + 1..m {
            let mut value = a[i * m + j];
            for k in 0..j {
                value -= a[i * m + k] * a[j * m + k];
            }
            a[i * m + j] = value / pivot;
        }
    }
    for i in 0..m {
        let mut value = rhs[i];
        for k in 0..i {
            value -= a[i * m + k] * rhs[k];
        }
        rhs[i] = value / a[i * m + i];
    }
    for i in (0..m).rev() {
        let mut value = rhs[i];
        for k in i + 1..m {
            value -= a[k * m + i] * rhs[k];
        }
        rhs[i] = value / a[i * m + i];
    }
    true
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
    if ctx.u_dead >= ctx.u_max {
        return Err(SettingsError::Invalid {
            name: "u_dead",
            value: ctx.u_dead,
            reason: format!("must be below u_max = {} (eq. 2.50)", ctx.u_max),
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
        // 3.33 Hz: u_dead = 0.5 N, u_disc = 0.1 N, c_num = 0.001 N; n u_dead = 12 for ref24.
        let ctx = context("ref24", 10.0 / 3.0);
        let milp1 = MilpAllocator::new(Method::Milp, &ctx).unwrap();
        let expected = [
            (0.0, 0.0, 0.0, false, false),
            (0.001, 0.499, 0.01 + 12.0, true, true),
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
    fn line2_milp1_prefers_the_penalised_dead_zone_when_cheaper() {
        // B = [1 -1], T = 0.2 N, u_dead = 0.5 N, n u_dead = 1: the counter-thrust pair
        // (0.7, 0.5) costs 1.2 + 2 k2 = 1.22, one dead-zone thrust 0.2 + k2 + 1 = 1.21.
        let ctx = context("line2", 10.0 / 3.0);
        let out = allocate(Method::Milp, &ctx, &[0.2], &[true, true]);
        assert_close(&out.u_raw, &[0.2, 0.0], "raw");
        assert_close(&out.u, &[0.0, 0.0], "cut");
        assert_eq!(out.status, AllocStatus::DeadZoneCorrected);
        assert!((out.corrected - 0.2).abs() < 1e-9);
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
