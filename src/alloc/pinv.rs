//! Pseudoinverse allocation (thesis section 2.3.1).
//!
//! - `pinv` (PI): `u = B^+ T` (eq. 2.5) with the Moore-Penrose inverse from the SVD (eq. 2.8);
//! - `pinv_shift` (PI1): `u = B^+ T + u_low 1`, `u_low = |min(B^+ T)|` (eqs. 2.9-2.10); needs a
//!   symmetric layout (all-ones in the null space of B) so that the shift does not change the wrench;
//! - `pinv_double` (PI2): `u = 2 B^+ T` with negative entries clipped (eq. 2.11); needs antagonistic
//!   pairs, whose assignments are equal and opposite, so dropping the negative half keeps the wrench;
//! - `ipi`: the redistributed pseudoinverse of Algorithm 1: saturated thrusters are fixed at
//!   `u_max` and removed, the rest re-solved; negative ones are only removed in an iteration where
//!   none exceeds `u_max`.
//!
//! Every result is clipped to `[0, u_max]` (that is `Allocation::u_raw`) and cut below `u_dead`.
//! An unavailable thruster has its column removed: B^+ is recomputed, as `B^T (B B^T)^+` (eq. 2.6
//! with eps = 0) on a stack-allocated 6 x 6 eigendecomposition, when the availability mask or the
//! allocation matrix (a moving centre of mass) changes. With thrusters missing, PI1 shifts along the
//! projection of the all-ones vector onto the null space of the reduced B (all-ones itself when
//! every thruster is available); if that projection is not strictly positive, no shift is applied.
//! IPI computes its per-iteration pseudoinverses as `B^T (B B^T)^+` (eq. 2.6 with eps = 0, valid for
//! any rank) on a stack-allocated 6 x 6 eigendecomposition, so it does not allocate either.

use super::{
    clip_and_cut, has_buffers_for, no_antagonist, AllocContext, AllocStatus, Allocation, Allocator,
    Method,
};
use crate::geometry::antagonist_pairs;
use crate::geometry::Geometry;
use crate::settings::SettingsError;
use nalgebra::{DMatrix, DVector, Matrix6, SymmetricEigen, Vector6};

/// Singular values (and Gram eigenvalues) below this fraction of the largest count as zero.
const RANK_TOLERANCE: f64 = 1e-10;
/// Largest allowed `|B 1|` relative to `max |B|` for a layout to count as symmetric (PI1).
const SYMMETRY_TOLERANCE: f64 = 1e-9;
/// A null-space shift direction must exceed this on every available thruster (PI1).
const MIN_SHIFT_COMPONENT: f64 = 1e-9;

/// The four pseudoinverse methods.
pub struct PinvAllocator {
    method: Method,
    b: DMatrix<f64>,
    /// B with the columns of unavailable thrusters zeroed (m x n).
    reduced: DMatrix<f64>,
    /// Moore-Penrose inverse of `reduced` (n x m).
    pinv: DMatrix<f64>,
    /// Availability mask `pinv` and `shift_direction` were computed for.
    mask: Vec<bool>,
    /// PI1 null-space direction (eq. 2.10: all-ones when every thruster is available).
    shift_direction: DVector<f64>,
    /// Thrust before clipping, length n.
    unclipped: Vec<f64>,
    ipi: IpiWorkspace,
    u_max: f64,
    u_dead: f64,
}

/// Buffers of Algorithm 1.
struct IpiWorkspace {
    /// `B_clip`: B with the columns of removed thrusters zeroed.
    b_clip: DMatrix<f64>,
    /// Whether a column of `b_clip` is still in use.
    active: Vec<bool>,
    /// Thrusters fixed at `u_max`.
    u_full: Vec<f64>,
    /// `T - B u_full`.
    residual: Vector6<f64>,
}

impl PinvAllocator {
    /// Allocator for `pinv`, `pinv_shift`, `pinv_double` or `ipi`. `pinv_shift` rejects layouts
    /// whose all-ones vector is not in the null space of B, `pinv_double` layouts without
    /// antagonistic pairs.
    pub fn new(method: Method, ctx: &AllocContext) -> Result<Self, SettingsError> {
        ctx.validate()?;
        let (m, n) = (ctx.m(), ctx.n());
        if m > 6 {
            return Err(SettingsError::Invalid {
                name: "axes",
                value: m as f64,
                reason: format!("layout '{}' has more than 6 wrench rows", ctx.layout),
            });
        }
        match method {
            Method::PinvShift => check_symmetric(ctx)?,
            Method::PinvDouble => {
                antagonist_pairs(&ctx.b).map_err(|i| no_antagonist("pinv_double", ctx, i))?;
            }
            _ => {}
        }
        let mut allocator = PinvAllocator {
            method,
            b: ctx.b.clone(),
            reduced: ctx.b.clone(),
            pinv: DMatrix::zeros(n, m),
            mask: vec![true; n],
            shift_direction: DVector::from_element(n, 1.0),
            unclipped: vec![0.0; n],
            ipi: IpiWorkspace {
                b_clip: ctx.b.clone(),
                active: vec![true; n],
                u_full: vec![0.0; n],
                residual: Vector6::zeros(),
            },
            u_max: ctx.u_max,
            u_dead: ctx.u_dead,
        };
        allocator.reconfigure(&vec![true; n]);
        Ok(allocator)
    }

    /// Recomputes B^+ (eq. 2.8, as `B^T (B B^T)^+`) and the PI1 shift direction for a new
    /// availability mask or a new B, without allocating.
    fn reconfigure(&mut self, available: &[bool]) {
        self.mask.copy_from_slice(available);
        self.refresh_pseudoinverse();
    }

    /// B^+ and the PI1 direction for the current `b` and `mask`.
    fn refresh_pseudoinverse(&mut self) {
        let available = self.mask.as_slice();
        self.reduced.copy_from(&self.b);
        for (j, &on) in available.iter().enumerate() {
            if !on {
                self.reduced.column_mut(j).fill(0.0);
            }
        }
        let gram_inverse = gram_pseudoinverse(&self.reduced);
        let m = self.reduced.nrows();
        for j in 0..self.reduced.ncols() {
            for i in 0..m {
                self.pinv[(j, i)] = (0..m)
                    .map(|k| self.reduced[(k, j)] * gram_inverse[(k, i)])
                    .sum();
            }
        }
        null_space_ones(
            &self.reduced,
            &self.pinv,
            available,
            &mut self.shift_direction,
        );
    }

    /// Eq. 2.5 (scaled by `factor`: 2 for eq. 2.11) into `unclipped`.
    fn pseudoinverse_assignment(&mut self, t: &DVector<f64>, factor: f64) {
        for (j, u) in self.unclipped.iter_mut().enumerate() {
            *u = factor * (0..t.len()).map(|i| self.pinv[(j, i)] * t[i]).sum::<f64>();
        }
    }

    /// Eqs. 2.9-2.10: shift along the null-space direction until the smallest entry is zero.
    fn shift_into_positive(&mut self) {
        let direction = &self.shift_direction;
        let shift = self
            .unclipped
            .iter()
            .zip(direction.iter())
            .filter(|(_, &v)| v > 0.0)
            .map(|(&u, &v)| -u / v)
            .fold(0.0f64, f64::max);
        for (u, &v) in self.unclipped.iter_mut().zip(direction.iter()) {
            *u += shift * v;
        }
    }

    /// Algorithm 1 into `unclipped`.
    fn redistributed_pseudoinverse(&mut self, t: &DVector<f64>) {
        let u_max = self.u_max;
        let ws = &mut self.ipi;
        let n = self.b.ncols();
        ws.b_clip.copy_from(&self.b);
        ws.u_full.fill(0.0);
        for j in 0..n {
            ws.active[j] = self.mask[j];
            if !self.mask[j] {
                ws.b_clip.column_mut(j).fill(0.0);
            }
        }
        let u_run = &mut self.unclipped;
        for _ in 0..=n {
            // Line 8: u_run = pinv(B_clip) (T - B u_full).
            residual_after(&self.b, t, &ws.u_full, &mut ws.residual);
            gram_pseudoinverse_apply(&ws.b_clip, &ws.residual, u_run);
            // Lines 9-12: fix thrusters above u_max at u_max and drop their columns.
            let saturated = remove_columns(ws, u_run, |u| u > u_max, u_max);
            // Lines 13-17: only when none saturated, drop the negative ones.
            let converged = saturated == 0 && remove_columns(ws, u_run, |u| u < 0.0, 0.0) == 0;
            // Lines 19-20: stop when B_clip is zero.
            if converged || ws.active.iter().all(|a| !a) {
                break;
            }
        }
        // Line 22: u_full + u_run.
        for (u, &full) in u_run.iter_mut().zip(&ws.u_full) {
            *u += full;
        }
    }
}

/// Rejects layouts whose all-ones vector is not in the null space of B (PI1, eq. 2.10).
fn check_symmetric(ctx: &AllocContext) -> Result<(), SettingsError> {
    let imbalance = ctx.b.column_sum().amax();
    if imbalance <= SYMMETRY_TOLERANCE * ctx.b.amax() {
        return Ok(());
    }
    Err(SettingsError::NotSymmetric {
        method: "pinv_shift",
        layout: ctx.layout.clone(),
        imbalance,
    })
}

/// Projection of the all-ones vector (over available thrusters) onto the null space of `reduced`,
/// `(I - B^+ B) 1`, into `direction`. Zero when it is not strictly positive on every available
/// thruster.
fn null_space_ones(
    reduced: &DMatrix<f64>,
    pinv: &DMatrix<f64>,
    available: &[bool],
    direction: &mut DVector<f64>,
) {
    let m = reduced.nrows();
    let mut wrench_of_ones = Vector6::<f64>::zeros();
    for i in 0..m {
        wrench_of_ones[i] = (0..reduced.ncols()).map(|j| reduced[(i, j)]).sum();
    }
    for (j, v) in direction.iter_mut().enumerate() {
        *v = if available[j] {
            1.0 - (0..m)
                .map(|i| pinv[(j, i)] * wrench_of_ones[i])
                .sum::<f64>()
        } else {
            0.0
        };
    }
    let positive = direction
        .iter()
        .zip(available)
        .all(|(&v, &on)| !on || v > MIN_SHIFT_COMPONENT);
    if !positive {
        direction.fill(0.0);
    }
}

/// `residual = T - B u_full` (padded to 6 rows with zeros).
fn residual_after(b: &DMatrix<f64>, t: &DVector<f64>, u_full: &[f64], residual: &mut Vector6<f64>) {
    residual.fill(0.0);
    for i in 0..b.nrows() {
        residual[i] = t[i] - (0..b.ncols()).map(|j| b[(i, j)] * u_full[j]).sum::<f64>();
    }
}

/// `(B B^T)^+` for `B` with at most 6 rows, embedded in a 6 x 6 matrix (padding rows are zero
/// and land in its null space), from stack-allocated eigendecompositions.
///
/// The eigenvalues of the Gram matrix are the squared singular values of `B`, so a layout whose
/// force and torque rows differ in scale by 1e5 (torque arms of 1e5 m, or positions in
/// micrometres) has Gram eigenvalues 1e10 apart: the relative threshold dropped the weaker rows
/// and every pseudoinverse method delivered no force at all. When the plain decomposition finds
/// `B` rank-deficient, the Gram matrix with unit diagonal `S G S` (`S = diag(G_ii^-1/2)`, rows of
/// `B` scaled to unit norm) decides again; if it is of full rank over the non-zero rows, `S (S G
/// S)^-1 S` is the inverse, exactly (`G^-1` of a full-rank `G`). Otherwise (a truly rank-deficient
/// `B`, e.g. after a mask) the plain Moore-Penrose result stands, so every layout whose rows are
/// of comparable scale gets bit-identical results.
fn gram_pseudoinverse(b: &DMatrix<f64>) -> Matrix6<f64> {
    let (m, n) = b.shape();
    let mut gram = Matrix6::<f64>::zeros();
    for i in 0..m {
        for k in i..m {
            let value: f64 = (0..n).map(|j| b[(i, j)] * b[(k, j)]).sum();
            gram[(i, k)] = value;
            gram[(k, i)] = value;
        }
    }
    let (inverse, rank) = eigen_pseudoinverse(&gram);
    let nonzero_rows = (0..6).filter(|&i| gram[(i, i)] > 0.0).count();
    if rank == nonzero_rows {
        return inverse;
    }
    let scale = Vector6::from_fn(|i, _| {
        let d = gram[(i, i)];
        if d > 0.0 {
            1.0 / d.sqrt()
        } else {
            0.0
        }
    });
    let equilibrated = Matrix6::from_fn(|i, k| scale[i] * gram[(i, k)] * scale[k]);
    let (scaled_inverse, scaled_rank) = eigen_pseudoinverse(&equilibrated);
    if scaled_rank < nonzero_rows {
        return inverse;
    }
    Matrix6::from_fn(|i, k| scale[i] * scaled_inverse[(i, k)] * scale[k])
}

/// Pseudoinverse of a symmetric positive semidefinite 6 x 6 matrix from its eigendecomposition
/// (eigenvalues below [`RANK_TOLERANCE`] times the largest count as zero), and its rank.
fn eigen_pseudoinverse(gram: &Matrix6<f64>) -> (Matrix6<f64>, usize) {
    let eigen = SymmetricEigen::new(*gram);
    let largest = eigen.eigenvalues.amax();
    let mut inverse = Matrix6::<f64>::zeros();
    let mut rank = 0;
    for (l, &lambda) in eigen.eigenvalues.iter().enumerate() {
        if lambda > RANK_TOLERANCE * largest {
            let v = eigen.eigenvectors.column(l);
            inverse += v * v.transpose() / lambda;
            rank += 1;
        }
    }
    (inverse, rank)
}

/// `u = B^T (B B^T)^+ r`, the Moore-Penrose solution for any rank, without heap allocation.
fn gram_pseudoinverse_apply(b: &DMatrix<f64>, r: &Vector6<f64>, u: &mut [f64]) {
    let y = gram_pseudoinverse(b) * r;
    for (j, uj) in u.iter_mut().enumerate() {
        *uj = (0..b.nrows()).map(|i| b[(i, j)] * y[i]).sum();
    }
}

/// Removes the active columns whose `u_run` satisfies `flag`: their column of `B_clip` is zeroed,
/// `u_full` gets `fixed_value` and `u_run` zero. Returns how many were removed.
fn remove_columns(
    ws: &mut IpiWorkspace,
    u_run: &mut [f64],
    flag: impl Fn(f64) -> bool,
    fixed_value: f64,
) -> usize {
    let mut removed = 0;
    for (j, run) in u_run.iter_mut().enumerate() {
        if ws.active[j] && flag(*run) {
            ws.active[j] = false;
            ws.b_clip.column_mut(j).fill(0.0);
            ws.u_full[j] = fixed_value;
            *run = 0.0;
            removed += 1;
        }
    }
    removed
}

impl Allocator for PinvAllocator {
    fn method(&self) -> Method {
        self.method
    }

    fn update_geometry(&mut self, geometry: &Geometry) {
        if geometry.b.shape() != self.b.shape() {
            return;
        }
        self.b.copy_from(&geometry.b);
        self.refresh_pseudoinverse();
    }

    fn solve(&mut self, t: &DVector<f64>, available: &[bool], out: &mut Allocation) {
        let n = self.b.ncols();
        if t.len() != self.b.nrows() || available.len() != n || !has_buffers_for(out, n) {
            out.set_zero(AllocStatus::InvalidInput);
            return;
        }
        if available != self.mask.as_slice() {
            self.reconfigure(available);
        }
        match self.method {
            Method::PinvDouble => self.pseudoinverse_assignment(t, 2.0),
            Method::PinvShift => {
                self.pseudoinverse_assignment(t, 1.0);
                self.shift_into_positive();
            }
            Method::Ipi => self.redistributed_pseudoinverse(t),
            _ => self.pseudoinverse_assignment(t, 1.0),
        }
        for ((raw, &u), &on) in out.u_raw.iter_mut().zip(&self.unclipped).zip(available) {
            *raw = if on { u.clamp(0.0, self.u_max) } else { 0.0 };
        }
        out.corrected = clip_and_cut(&out.u_raw, &mut out.u, self.u_max, self.u_dead);
        out.status = if out.corrected > 0.0 {
            AllocStatus::DeadZoneCorrected
        } else {
            AllocStatus::Ok
        };
    }
}
