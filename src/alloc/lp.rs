//! Linear-programming allocation (thesis sections 2.3.2 and 2.3.4), solved by the warm-started
//! dual simplex (vertex solutions).
//!
//! - `lp` (LP1, eq. 2.12): `min k1 1^T u  s.t.  B u = T,  0 <= u_i <= u_max`, then the plain
//!   dead-zone cut;
//! - `lp_round` (LP2): LP1 followed by the rounding of eq. 2.13 (below `u_dead / 2` to zero,
//!   above it up to `u_dead`);
//! - `lp_counter` (LP3): LP1 followed by the counter-thrust notion of eqs. 2.34-2.37: an
//!   assignment with `u_disc < u_i < u_dead` gets `u_dead` added to itself and to its antagonist,
//!   which keeps the wrench and lifts both out of the dead zone.
//!
//! LP1 is solved by [`DualSimplex`] starting from the previous solve's optimal basis: closed-loop
//! commands change slowly, so the basis usually stays optimal (only `x_B = B^-1 T` is recomputed)
//! or needs a few dual pivots. The basis is the allocator's carried state
//! ([`Allocator::save_state`]); [`Allocator::reset`] forgets it. Should the dual simplex fail
//! numerically, the primal kernel [`Simplex`] solves the LP from scratch.
//!
//! LP1's round-off of 0 and of `u_dead` is snapped onto those values before the dead-zone
//! handling (a degenerate vertex computes a basic thruster at zero as 1e-17 N, one at the
//! dead-zone limit as `u_dead - 1e-16`, which the cut would zero).
//!
//! Unavailable thrusters get the upper bound 0. Outside the controllability envelope (LP1
//! infeasible) the sign-preserving QP of eqs. 2.41-2.42 takes over ([`AllocStatus::OutsideEnvelope`]);
//! if both simplex kernels fail numerically the QP is used too ([`AllocStatus::SolverFallback`]).
//! The QP brings its own dead-zone handling, which keeps eq. 2.42
//! ([`SignPreservingQp::solve_clear_of_dead_zone`]); the method's handling applies to LP1.
//!
//! `Allocation::corrected` follows Table 2.6: the thrust of assignments still inside the dead zone
//! `0 < u_i < u_dead` after the method's own handling, which the final cut removes. LP2's rounding
//! and LP3's counter-thrust are part of the assignment (Table 2.6 lists LP2 with zero corrected
//! thrust).

use super::qp::SignPreservingQp;
use super::{
    clip_and_cut, has_buffers_for, no_antagonist, AllocContext, AllocStatus, Allocation, Allocator,
    Method,
};
use crate::geometry::antagonist_pairs;
use crate::geometry::Geometry;
use crate::settings::SettingsError;
use crate::solver::dual_simplex::DualSimplex;
use crate::solver::simplex::Simplex;
use crate::solver::{Basis, LpProblem, LpSolver, LpStatus};
use nalgebra::{DMatrix, DVector};

/// LP1 / LP2 / LP3 allocator with preallocated LP data and the QP fallback.
pub struct LpAllocator {
    method: Method,
    b: DMatrix<f64>,
    simplex: DualSimplex,
    /// The simplex's last solve had `b` as it is now (see [`LpSolver::matrix_unchanged`]).
    simplex_has_matrix: bool,
    /// Optimal basis of the last solve: the warm start of the next one.
    basis: Basis,
    /// Cold primal simplex for the rare case the dual simplex fails numerically.
    backup: Simplex,
    /// `k1 1` (eq. 2.12a).
    cost: Vec<f64>,
    lower: Vec<f64>,
    /// `u_max`, or 0 for unavailable thrusters.
    upper: Vec<f64>,
    /// The availability `upper` was set for.
    upper_availability: Vec<bool>,
    rhs: Vec<f64>,
    /// Antagonist of each thruster (LP3 only).
    antagonist: Vec<usize>,
    /// The assignment during dead-zone handling, length n.
    handled: Vec<f64>,
    qp: SignPreservingQp,
    u_max: f64,
    u_dead: f64,
    u_disc: f64,
}

impl LpAllocator {
    /// Allocator for `lp`, `lp_round` or `lp_counter`. `lp_counter` fails with
    /// [`SettingsError::NoAntagonist`] when some thruster has no antagonist.
    pub fn new(method: Method, ctx: &AllocContext) -> Result<Self, SettingsError> {
        ctx.validate()?;
        Self::for_valid_context(method, ctx)
    }

    /// [`LpAllocator::new`] for a context checked already: the thrust-unit copy that
    /// [`super::build`] makes of a validated context, whose rescaled weights may lie beyond the
    /// documented ranges.
    pub(crate) fn for_valid_context(
        method: Method,
        ctx: &AllocContext,
    ) -> Result<Self, SettingsError> {
        let (m, n) = (ctx.m(), ctx.n());
        let antagonist = if method == Method::LpCounter {
            antagonist_pairs(&ctx.b).map_err(|i| no_antagonist("lp_counter", ctx, i))?
        } else {
            Vec::new()
        };
        Ok(LpAllocator {
            method,
            b: ctx.b.clone(),
            simplex: DualSimplex::new(m, n),
            simplex_has_matrix: false,
            basis: Basis::with_capacity(m, n),
            backup: Simplex::new(m, n),
            cost: vec![ctx.settings.k1; n],
            lower: vec![0.0; n],
            upper: vec![ctx.u_max; n],
            upper_availability: vec![true; n],
            rhs: vec![0.0; m],
            antagonist,
            handled: vec![0.0; n],
            qp: SignPreservingQp::new(ctx, ctx.settings.qp_k),
            u_max: ctx.u_max,
            u_dead: ctx.u_dead,
            u_disc: ctx.u_disc,
        })
    }

    /// Solves LP1 (eq. 2.12) into `u`.
    fn solve_lp1(&mut self, t: &DVector<f64>, available: &[bool], u: &mut [f64]) -> LpStatus {
        let upper_changed = self.upper_availability[..] != *available;
        if upper_changed {
            for (upper, &on) in self.upper.iter_mut().zip(available) {
                *upper = if on { self.u_max } else { 0.0 };
            }
            self.upper_availability.copy_from_slice(available);
        }
        self.rhs.copy_from_slice(t.as_slice());
        let problem = LpProblem {
            a: &self.b,
            b: &self.rhs,
            c: &self.cost,
            lo: &self.lower,
            hi: &self.upper,
        };
        if self.simplex_has_matrix {
            self.simplex.matrix_unchanged();
        }
        self.simplex_has_matrix = true;
        // The costs and lower bounds never change, the upper bounds with the availability.
        if !upper_changed {
            self.simplex.bounds_and_costs_unchanged();
        }
        let mut status = self.simplex.solve_warm(&problem, &mut self.basis, u).status;
        if status == LpStatus::Failed {
            self.basis.clear();
            status = self.backup.solve(&problem, u).status;
        }
        if status == LpStatus::Optimal {
            // `max |T_i|` (finite: LP1 was solved) by a plain fold; nalgebra's `amax` costs more
            // than the whole snap.
            let largest_target = t.iter().fold(0.0f64, |acc, v| acc.max(v.abs()));
            snap_round_off(u, largest_target, self.u_dead);
        }
        status
    }

    /// The method's dead-zone handling on `out.u_raw` (the LP or QP solution), then the final clip
    /// and cut into `out.u`; `out.u_raw` then holds the handled assignment. Returns true when the
    /// final assignment differs from the LP (or QP) solution.
    fn handle_dead_zone(&mut self, available: &[bool], out: &mut Allocation) -> bool {
        self.handled.copy_from_slice(&out.u_raw);
        match self.method {
            Method::LpRound => round_dead_zone(&mut self.handled, self.u_dead),
            Method::LpCounter => add_counter_thrust(
                &self.antagonist,
                available,
                (self.u_disc, self.u_dead, self.u_max),
                &out.u_raw,
                &mut self.handled,
            ),
            _ => {}
        }
        out.corrected = clip_and_cut(&self.handled, &mut out.u, self.u_max, self.u_dead);
        let changed = out.u.iter().zip(&out.u_raw).any(|(a, b)| a != b);
        // `u_raw` reports the method's own assignment: for LP2 and LP3 the rounding (eq. 2.13)
        // and the counter-thrust (eq. 2.36) are part of it (Table 2.10 counts them).
        out.u_raw.copy_from_slice(&self.handled);
        changed
    }
}

/// Distance from zero or `u_dead`, relative to `1 + max |T|` (the dual simplex' primal
/// tolerance), within which an LP1 thrust is round-off of that value: a basic thruster at zero
/// computes as 1e-17 N, one at the dead-zone limit (a wrench made of `u_dead` thrusts) as
/// `u_dead - 1e-16`.
const ROUND_OFF: f64 = 1e-9;

/// Snaps LP1 round-off onto zero and onto `u_dead`: a thrust of `1e-17` N is no assignment
/// inside the dead zone, and one of `u_dead - 1e-16` is `u_dead`, so neither is cut (Table 2.6),
/// rounded (eq. 2.13) or given counter-thrust (eq. 2.36).
fn snap_round_off(u: &mut [f64], largest_target: f64, u_dead: f64) {
    let limit = ROUND_OFF * (1.0 + largest_target);
    for ui in u.iter_mut() {
        if ui.abs() <= limit {
            *ui = 0.0;
        } else if (*ui - u_dead).abs() <= limit {
            *ui = u_dead;
        }
    }
}

/// Eqs. 2.35-2.37: `u_add = u_dead` where `u_disc < u_i < u_dead`, applied to the thruster and its
/// antagonist (`u_new = u_old + B_count u_add`, eq. 2.36). Without an available antagonist
/// nothing is added. The sums are clipped to `u_max`: they exceed it only outside eq. 4.16
/// (`f_ctrl t_mib > 1/2`, so `u_i + u_dead` can pass `u_max`), where the pair then delivers
/// `u_max - u_dead` along the thruster instead of `u_i` (the thesis' condition for LP3 is not met).
/// A clipped pair whose net thrust along the thruster is below `u_disc` is not fired (the gate of
/// eq. 2.37 applied to what the pair delivers): the PWM would floor it to no net impulse, and at
/// `f_ctrl = 1/t_mib` (`u_dead = u_max`) every dead-zone thrust fired both thrusters at `u_max`
/// for the whole interval, a zero wrench for `2 u_max` of fuel per second.
fn add_counter_thrust(
    antagonist: &[usize],
    available: &[bool],
    (u_disc, u_dead, u_max): (f64, f64, f64),
    u_old: &[f64],
    u: &mut [f64],
) {
    for (i, &old) in u_old.iter().enumerate() {
        let partner = antagonist[i];
        if old > u_disc && old < u_dead && available[partner] {
            let lifted = (u[i] + u_dead).min(u_max);
            let partner_lifted = (u[partner] + u_dead).min(u_max);
            let clipped = lifted < u[i] + u_dead;
            if clipped && lifted - partner_lifted < u_disc {
                continue;
            }
            u[i] = lifted;
            u[partner] = partner_lifted;
        }
    }
}

/// Eq. 2.13: below `u_dead / 2` to zero, from `u_dead / 2` up to `u_dead`, the rest unchanged.
fn round_dead_zone(u: &mut [f64], u_dead: f64) {
    for ui in u.iter_mut() {
        if *ui < 0.5 * u_dead {
            *ui = 0.0;
        } else if *ui < u_dead {
            *ui = u_dead;
        }
    }
}

impl Allocator for LpAllocator {
    fn method(&self) -> Method {
        self.method
    }

    fn update_geometry(&mut self, geometry: &Geometry) {
        if geometry.b.shape() == self.b.shape() {
            self.b.copy_from(&geometry.b);
            self.qp.set_matrix(&geometry.b);
            // The warm-start basis is one of the old matrix: refactorise from it next time (it is
            // still a basis of the new one unless singular, in which case the solve starts cold).
            self.simplex.matrix_changed();
            self.simplex_has_matrix = false;
        }
    }

    fn solve(&mut self, t: &DVector<f64>, available: &[bool], out: &mut Allocation) {
        let n = self.b.ncols();
        if t.len() != self.b.nrows() || available.len() != n || !has_buffers_for(out, n) {
            out.set_zero(AllocStatus::InvalidInput);
            return;
        }
        let status = match self.solve_lp1(t, available, &mut out.u_raw) {
            LpStatus::Optimal => AllocStatus::Ok,
            LpStatus::Infeasible => AllocStatus::OutsideEnvelope,
            LpStatus::Failed => AllocStatus::SolverFallback,
        };
        if status != AllocStatus::Ok {
            // The sign-preserving QP with its own dead-zone handling (eq. 2.42 kept): nothing is
            // left in the dead zone for rounding or counter-thrust to act on.
            let u_dead = self.u_dead;
            match self
                .qp
                .solve_clear_of_dead_zone(t, available, u_dead, &mut out.u_raw, &mut out.u)
            {
                Some(corrected) => {
                    out.corrected = corrected;
                    out.status = status;
                }
                None => out.set_zero(AllocStatus::SolverFallback),
            }
            return;
        }
        let changed = self.handle_dead_zone(available, out);
        out.status = match status {
            AllocStatus::Ok if changed => AllocStatus::DeadZoneCorrected,
            other => other,
        };
    }

    fn reset(&mut self) {
        self.basis.clear();
    }

    fn save_state(&self, out: &mut Vec<f64>) {
        self.basis.encode(out);
    }

    fn load_state(&mut self, state: &[f64]) -> bool {
        if state.is_empty() {
            self.basis.clear();
            return true;
        }
        let (m, n) = self.b.shape();
        // An empty basis (no solve yet, or forgotten) is saved as `[0, 0]`: it restores as such.
        let decoded = self.basis.decode(state) == Some(state.len());
        let no_basis = self.basis.head.is_empty() && self.basis.state.is_empty();
        let fits = decoded
            && (no_basis || (self.basis.head.len() == m && self.basis.state.len() == n + m));
        if !fits {
            self.basis.clear();
        }
        fits
    }
}
