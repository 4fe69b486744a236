//! `thr_force_mapping`: Basilisk's `thrForceMapping` module (memo 000, "Algorithms to map desired
//! torque vector onto a set of thrusters", H. Schaub, rev. 2.1), step by step, so that a Basilisk
//! user gets the forces the module gives (checked against the real module, bit for bit on its
//! unit test's layouts and to 1e-9 N on random ones, `tests/thr_force_mapping.rs`).
//!
//! The method maps only the **torque** part of the command; the force part is ignored, as in
//! Basilisk. Per control tick, with `D = [d_1 .. d_N]`, `d_i = (r_i - r_COM) x g_i` the body-frame
//! torque arms about the centre of mass (eqs. 4-7, formed as the module forms them from
//! [`Geometry::positions_body`] and the directions, recomputed on a run-time centre-of-mass move)
//! and `F_max = u_max`:
//!
//! 1. off-pulsing (`thr_force_sign = -1`) only: `L_r <- L_r - sum_i F_max d_i`, the torque the
//!    nominally open thrusters already produce (the module's `Lr_offset`; not in the memo);
//! 2. `L_bar = [C] L_r` with the control axes as rows of `[C]` and zero rows for unused axes
//!    (eqs. 11-12; in control-axis coordinates, not the body-frame `[C]^T [C] L_r` of eq. 2);
//! 3. minimum-norm force `F = [CD]^T [M]^-1 L_bar`, `[CD] = [C][D]` (eqs. 13-15), where
//!    `[M] = [CD][CD]^T` on the `N_c x N_c` block and the identity elsewhere (eq. 15); when
//!    `det [M] <= epsilon` (eqs. 22-23) the inverse is taken as zero, so all forces are zero;
//! 4. on-pulsing only: `F <- F - min(0, min F)` (eq. 10, see the differences below);
//! 5. off-pulsing, or on-pulsing with `use_2nd_loop`: the thrusters with `s_F F_i > 0` (eq. 16)
//!    form `[D_bar]` (eqs. 17-19), step 3 is repeated on them (eq. 20, resp. eq. 23) and, for
//!    on-pulsing, step 4 on the result; all other thrusters get zero;
//! 6. saturation (section 1.5): the angle `theta` between `L_bar` and the torque `sum_i
//!    sat(F_i) d_i` of the forces clipped to `|F_i| <= F_max` (eq. 21); if `theta >
//!    ang_err_thresh` and some `|F_i| > F_max`, all `F_i` are scaled by `F_max / max |F_i|`.
//!
//! The output `F` is the module's `thrForce` ([`Allocation::signed_raw`]); tmf commands
//! `u_i = clip(F_i, 0, u_max)` for on-pulsing and `u_i = clip(u_max + F_i, 0, u_max)` for
//! off-pulsing thrusters, whose nominal state is on ([`Allocation::u`] = [`Allocation::u_raw`]; no
//! dead-zone cut, the modulators handle short pulses). An unavailable thruster is left out as if
//! it were not installed (also from the off-pulsing offset of step 1) and gets exactly zero.
//!
//! The arithmetic follows the module's C code operation by operation (the same sums in the same
//! order, the adjugate 3 x 3 inverse, multiplication by reciprocals), because steps 4-6 are
//! discontinuous: a force that rounds to `+1e-17` instead of `0` changes the second loop.
//!
//! # Where the memo and the module differ (the module is the reference)
//! Each difference has a reference case of the real module that shows it
//! (`tests/thr_force_mapping.rs`, case ids of `tests/data/thr_force_mapping/cases.csv`; more in
//! `docs/thr_force_mapping.md`):
//! - **Scalar/vector slip, eqs. 22-25.** The memo calls the guarded quantity "a scalar value"
//!   `D_2 = det([D][D]^T)` and sizes epsilon with `d_i / r_bar > sin(alpha)`, `epsilon ~ d_i^2`,
//!   treating the vector `d_i` of eq. 6 as a scalar. The module compares `det([CD][CD]^T)` of
//!   the `N_c x N_c` block (unit m^(2 N_c)) with epsilon: on the 8-thruster RCS layout it is
//!   12.8 m^2, 164.5 m^4 and 896.9 m^6 for 1, 2 and 3 body axes, so the memo's 0.000515 means a
//!   different tolerance for every N_c (and for every thruster subset of the second loop: an
//!   axis 2.956 deg off the DV thrust axis gets forces alone, case 703, and none together with
//!   the y axis, case 719).
//! - **Dangling reference.** Section 1.5 cites "the common 8-thruster solution used in section
//!   ??"; the memo has no such section. The 8-thruster RCS layout of the module's unit test is
//!   meant (`tests/data/thr_force_mapping/rcs8.json`, cases 36-71).
//! - **Off-pulsing with an offset centre of mass vs eq. 8.** Eq. 8 asks `[D] F = L_bar`. With
//!   `thr_force_sign = -1` the module maps `L_r - sum_i F_max d_i` (step 1), so that the nominally
//!   open thrusters plus the correction, `[D](F_max 1 + F)`, deliver the request. With the centre
//!   of mass on the thrust axis the offset is zero and both agree; with the unit test's offset
//!   (0.03, 0.001, 0.02) m, case 30, `[C][D] F = (1.06, -2.3)` for `[C] L_r = (1, -0.5)`.
//! - **Eq. 10** reads `F <- F - min(F)`; the module subtracts only a negative minimum (step 4).
//!   In the second loop the forces on the used thrusters can all be positive: case 51 (RCS,
//!   thruster 8 dropped) keeps them and meets `[D] F = L_r`, the literal eq. 10 would remove
//!   0.279 N from each and leave (0, 0, 0.47) N m of the requested (1, -0.5, 0.7).
//! - **Eq. 21 frames.** The memo compares two body-frame vectors; the module compares `L_bar`
//!   in control-axis coordinates with the body-frame torque. With control axes (z, x, y), case
//!   104, eq. 21 gives 7.9 deg (below angErrThresh = 40 deg: no scaling) and the module scales.
//! - **Defaults.** The memo gives angErrThresh = 0 ("scaling on by default") and the epsilon
//!   example 0.000515 (1.3 m, 1 deg); the module's own fields start at zero. tmf uses the memo's
//!   values. Epsilon must be below 1: the module counts a unit control axis only when its norm
//!   exceeds epsilon and refuses to run without one. Sections 2-3 of the memo describe a
//!   reaction-wheel null-motion module (copied text).
//!
//! Torque components the layout does not control reach the method as zero (a DV layout whose
//! thrusters are all parallel cannot declare `Tz`); the module would project them onto the
//! control axes, which matters only for control axes with a component along such an axis.

use super::{AllocContext, AllocStatus, Allocation, Allocator, Method};
use crate::config::WRENCH_AXES;
use crate::geometry::Geometry;
use crate::settings::{SettingsError, ThrForceMappingSettings};
use nalgebra::{DMatrix, DVector};

/// Basilisk's `DB0_EPS`: below this a norm or determinant counts as zero (`linearAlgebra.h`).
const DB0_EPS: f64 = 1e-30;

type Vec3 = [f64; 3];
type Mat3 = [[f64; 3]; 3];

/// The control frame `[C]` as the module's `Reset` sets it up.
#[derive(Debug, Clone, Copy, PartialEq)]
struct ControlFrame {
    /// Rows: the normalised control axes, zero beyond `n_axes` (eq. 11).
    c: Mat3,
    /// N_c: leading axes whose norm exceeds epsilon.
    n_axes: usize,
    epsilon: f64,
}

impl ControlFrame {
    /// `Reset_thrForceMapping`: count the leading axes with norm above epsilon, normalise them.
    fn new(settings: &ThrForceMappingSettings) -> ControlFrame {
        let mut c = [[0.0; 3]; 3];
        let mut n_axes = 0;
        for axis in &settings.control_axes {
            if norm(axis) > settings.epsilon {
                c[n_axes] = normalize(axis);
                n_axes += 1;
            } else {
                break;
            }
        }
        ControlFrame {
            c,
            n_axes,
            epsilon: settings.epsilon,
        }
    }

    /// `[C] v` (eq. 12).
    fn project(&self, v: &Vec3) -> Vec3 {
        mat_vec(&self.c, v)
    }

    /// `findMinimumNormForce` (eqs. 13-15, 20, 23): `f[k] = ([CD]^T [M]^-1 l_bar)_k` over the
    /// thrusters `columns` (`cd` is a workspace of at least `columns.len()` entries).
    fn minimum_norm_force(
        &self,
        arms: &[Vec3],
        columns: &[usize],
        l_bar: &Vec3,
        cd: &mut [Vec3],
        f: &mut [f64],
    ) {
        for (k, &i) in columns.iter().enumerate() {
            // mMultM(C, D): column k of [C][D], the torque arm in control-axis coordinates.
            cd[k] = self.project(&arms[i]);
        }
        let cd = &cd[..columns.len()];
        let mut m = IDENTITY;
        for i in 0..self.n_axes {
            for j in 0..self.n_axes {
                let mut sum = 0.0;
                for column in cd {
                    sum += column[i] * column[j];
                }
                m[i][j] = sum;
            }
        }
        let m_inv = if determinant(&m) > self.epsilon {
            inverse(&m)
        } else {
            [[0.0; 3]; 3]
        };
        let y = mat_vec(&m_inv, l_bar);
        for (fk, column) in f.iter_mut().zip(cd) {
            // mtMultV(CD, y)
            *fk = 0.0 + column[0] * y[0] + column[1] * y[1] + column[2] * y[2];
        }
    }
}

/// The thrForceMapping algorithm on a fixed set of torque arms, without the tmf plumbing: what
/// the module's `Update` computes. Allocation-free after construction.
#[derive(Debug, Clone)]
pub struct ThrForceMapping {
    frame: ControlFrame,
    /// s_F: +1 on-pulsing, -1 off-pulsing.
    sign: f64,
    use_2nd_loop: bool,
    ang_err_thresh: f64,
    /// F_max of every thruster [N].
    f_max: f64,
    /// d_i (eq. 6) about the centre of mass, body frame, per newton.
    arms: Vec<Vec3>,
    /// Available thrusters in column order (the module's thruster list).
    installed: Vec<usize>,
    /// Thrusters of the second loop (t_used of eq. 16, as indices).
    used: Vec<usize>,
    /// Loop forces over `installed` resp. `used`.
    first: Vec<f64>,
    second: Vec<f64>,
    cd: Vec<Vec3>,
    /// outTorqAngErr of the last call [rad].
    angle_error: f64,
}

impl ThrForceMapping {
    /// The mapping for torque arms `arms[i] = d_i` (m, eq. 6) and maximum thrust `f_max` (N).
    /// The settings must be valid ([`ThrForceMappingSettings::validate`]).
    pub fn new(arms: Vec<Vec3>, f_max: f64, settings: &ThrForceMappingSettings) -> Self {
        let n = arms.len();
        ThrForceMapping {
            frame: ControlFrame::new(settings),
            sign: f64::from(settings.thr_force_sign.signum()),
            use_2nd_loop: settings.use_2nd_loop,
            ang_err_thresh: settings.ang_err_thresh,
            f_max,
            arms,
            installed: Vec::with_capacity(n),
            used: Vec::with_capacity(n),
            first: vec![0.0; n],
            second: vec![0.0; n],
            cd: vec![[0.0; 3]; n],
            angle_error: 0.0,
        }
    }

    /// Number of thrusters.
    pub fn n(&self) -> usize {
        self.arms.len()
    }

    /// N_c, the number of control axes the module uses.
    pub fn n_control_axes(&self) -> usize {
        self.frame.n_axes
    }

    /// Replaces the torque arms (same count; a centre-of-mass move). Allocates nothing.
    pub fn set_arms(&mut self, arms: impl Iterator<Item = Vec3>) {
        for (slot, arm) in self.arms.iter_mut().zip(arms) {
            *slot = arm;
        }
    }

    /// The angle between the mapped torque request and the torque of the final forces
    /// (outTorqAngErr, eq. 21 as the module evaluates it) of the last [`ThrForceMapping::map`].
    pub fn torque_angle_error(&self) -> f64 {
        self.angle_error
    }

    /// The module's thrForce for the body-frame torque request `torque` [N m] about the centre of
    /// mass, over the thrusters with `available[i]`; others get zero. `thr_force.len() == n`.
    pub fn map(&mut self, torque: &Vec3, available: &[bool], thr_force: &mut [f64]) {
        self.installed.clear();
        self.installed
            .extend((0..self.arms.len()).filter(|&i| available.get(i).copied().unwrap_or(false)));
        let request = self.offset_request(torque);
        let l_bar = self.frame.project(&request);
        let count = self.installed.len();
        self.frame.minimum_norm_force(
            &self.arms,
            &self.installed,
            &l_bar,
            &mut self.cd,
            &mut self.first[..count],
        );
        if self.sign > 0.0 {
            subtract_min(&mut self.first[..count]);
        }
        thr_force.fill(0.0);
        if self.sign < 0.0 || self.use_2nd_loop {
            self.second_loop(&l_bar, thr_force);
        } else {
            for (&i, &f) in self.installed.iter().zip(&self.first) {
                thr_force[i] = f;
            }
        }
        self.scale_if_saturated(&l_bar, thr_force);
    }

    /// Step 1: off-pulsing subtracts the torque of all thrusters at F_max (Lr_offset).
    fn offset_request(&self, torque: &Vec3) -> Vec3 {
        if self.sign >= 0.0 {
            return *torque;
        }
        let mut offset = [0.0; 3];
        for &i in &self.installed {
            let local = scale(self.f_max, &self.arms[i]);
            offset = sub(&offset, &local);
        }
        add(&offset, torque)
    }

    /// Step 5 (eqs. 16-20): map again onto the thrusters with `s_F F_i > 0`.
    fn second_loop(&mut self, l_bar: &Vec3, thr_force: &mut [f64]) {
        self.used.clear();
        for (&i, &f) in self.installed.iter().zip(&self.first) {
            if f * self.sign > 0.0 {
                self.used.push(i);
            }
        }
        let count = self.used.len();
        self.frame.minimum_norm_force(
            &self.arms,
            &self.used,
            l_bar,
            &mut self.cd,
            &mut self.second[..count],
        );
        if self.sign > 0.0 {
            subtract_min(&mut self.second[..count]);
        }
        for (&i, &f) in self.used.iter().zip(&self.second) {
            thr_force[i] = f;
        }
    }

    /// Step 6 (section 1.5, eq. 21): uniform scaling into `|F_i| <= F_max`.
    fn scale_if_saturated(&mut self, l_bar: &Vec3, thr_force: &mut [f64]) {
        self.angle_error = self.angle_error_of(l_bar, thr_force);
        if self.angle_error <= self.ang_err_thresh || self.f_max <= 0.0 {
            return;
        }
        let mut max_fraction = 0.0;
        for f in thr_force.iter() {
            let fraction = f.abs() / self.f_max;
            if fraction > max_fraction {
                max_fraction = fraction;
            }
        }
        if max_fraction > 1.0 {
            let factor = 1.0 / max_fraction;
            for f in thr_force.iter_mut() {
                *f *= factor;
            }
            self.angle_error = self.angle_error_of(l_bar, thr_force);
        }
    }

    /// `computeTorqueAngErr`: the angle between `l_bar` and `sum_i sat(F_i) d_i`.
    fn angle_error_of(&self, l_bar: &Vec3, thr_force: &[f64]) -> f64 {
        if norm(l_bar) <= self.frame.epsilon {
            return 0.0;
        }
        let mut tau = [0.0; 3];
        for &i in &self.installed {
            let f = thr_force[i];
            let saturated = if f.abs() < self.f_max {
                f
            } else {
                self.f_max * f.abs() / f
            };
            tau = add(&tau, &scale(saturated, &self.arms[i]));
        }
        let cosine = dot(&normalize(l_bar), &normalize(&tau));
        if cosine < 1.0 {
            cosine.max(-1.0).acos()
        } else {
            0.0
        }
    }
}

/// The `thr_force_mapping` allocator: [`ThrForceMapping`] on the torque rows of the command.
pub struct ThrForceMappingAllocator {
    mapping: ThrForceMapping,
    /// Row of the command vector holding Tx, Ty, Tz (`None`: not a controlled axis).
    torque_rows: [Option<usize>; 3],
    n_rows: usize,
    u_max: f64,
    off_pulsing: bool,
}

impl ThrForceMappingAllocator {
    /// Fails when the settings are invalid or the layout controls no torque axis.
    pub fn new(ctx: &AllocContext) -> Result<Self, SettingsError> {
        ctx.validate()?;
        let settings = &ctx.settings.thr_force_mapping;
        settings.validate()?;
        let mut torque_rows = [None; 3];
        for (row, &axis) in ctx.axes.iter().enumerate() {
            if (3..6).contains(&axis) {
                torque_rows[axis - 3] = Some(row);
            }
        }
        if torque_rows.iter().all(Option::is_none) {
            let axes: Vec<&str> = ctx
                .axes
                .iter()
                .filter_map(|&a| WRENCH_AXES.get(a).copied())
                .collect();
            return Err(SettingsError::NoTorqueAxis {
                method: "thr_force_mapping",
                layout: ctx.layout.clone(),
                axes: axes.join(", "),
            });
        }
        Ok(ThrForceMappingAllocator {
            mapping: ThrForceMapping::new(
                torque_arms(
                    &ctx.b_body,
                    ctx.positions_body.as_deref(),
                    ctx.center_of_mass,
                )
                .collect(),
                ctx.u_max,
                settings,
            ),
            torque_rows,
            n_rows: ctx.m(),
            u_max: ctx.u_max,
            off_pulsing: settings.thr_force_sign < 0,
        })
    }

    /// The underlying mapping (for its angle error).
    pub fn mapping(&self) -> &ThrForceMapping {
        &self.mapping
    }

    /// The body torque request: the controlled torque components of `t`, zero for the others.
    fn torque_of(&self, t: &DVector<f64>) -> Vec3 {
        let mut torque = [0.0; 3];
        for (value, row) in torque.iter_mut().zip(self.torque_rows) {
            if let Some(row) = row {
                *value = t[row];
            }
        }
        torque
    }

    /// `u = clip(F, 0, u_max)`, or `clip(u_max + F, 0, u_max)` off-pulsing; unavailable: zero.
    fn commanded(&self, thr_force: f64, available: bool) -> f64 {
        if !available {
            0.0
        } else if self.off_pulsing {
            (self.u_max + thr_force).clamp(0.0, self.u_max)
        } else {
            thr_force.clamp(0.0, self.u_max)
        }
    }
}

/// d_i of eq. 6 for every thruster, as the module forms them: `(r_i - r_COM) x g_i` from the
/// body-frame positions `positions` and directions (the force rows of `b_body`), with
/// `v3Subtract` and `v3Cross` (a torque `r x g - r_COM x g` rounds differently, and the second
/// loop and a near-singular determinant guard turn such roundings into different forces). From the
/// torque rows of `b_body` (torques about the centre of mass) when the layout gives raw columns.
fn torque_arms<'a>(
    b_body: &'a DMatrix<f64>,
    positions: Option<&'a [[f64; 3]]>,
    center_of_mass: [f64; 3],
) -> impl Iterator<Item = Vec3> + 'a {
    b_body
        .column_iter()
        .enumerate()
        .map(move |(i, column)| match positions {
            Some(positions) => cross(
                &sub(&positions[i], &center_of_mass),
                &[column[0], column[1], column[2]],
            ),
            None => [column[3], column[4], column[5]],
        })
}

impl Allocator for ThrForceMappingAllocator {
    fn method(&self) -> Method {
        Method::ThrForceMapping
    }

    fn update_geometry(&mut self, geometry: &Geometry) {
        if geometry.b_body.ncols() == self.mapping.n() && geometry.b_body.nrows() == 6 {
            self.mapping.set_arms(torque_arms(
                &geometry.b_body,
                geometry.positions_body(),
                geometry.center_of_mass(),
            ));
        }
    }

    fn solve(&mut self, t: &DVector<f64>, available: &[bool], out: &mut Allocation) {
        let n = self.mapping.n();
        let buffers_fit = out.u.len() == n && out.u_raw.len() == n && out.signed_raw.len() == n;
        if t.len() != self.n_rows || available.len() != n || !buffers_fit {
            out.set_zero(AllocStatus::InvalidInput);
            return;
        }
        let torque = self.torque_of(t);
        self.mapping.map(&torque, available, &mut out.signed_raw);
        if out.signed_raw.iter().any(|f| !f.is_finite()) {
            // Only an overflow of a huge finite command gets here.
            out.set_zero(AllocStatus::SolverFallback);
            return;
        }
        for ((u, &f), &on) in out.u.iter_mut().zip(&out.signed_raw).zip(available) {
            *u = self.commanded(f, on);
        }
        out.u_raw.copy_from_slice(&out.u);
        out.status = AllocStatus::Ok;
        out.corrected = 0.0;
    }
}

/// `substractMin`: subtract the minimum if it is negative (eq. 10 as the module does it).
fn subtract_min(f: &mut [f64]) {
    let mut min = 0.0;
    for &v in f.iter() {
        if v < min {
            min = v;
        }
    }
    for v in f.iter_mut() {
        *v -= min;
    }
}

const IDENTITY: Mat3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

// The 3-vector and 3 x 3 helpers below reproduce Basilisk's linearAlgebra.c operation by
// operation (sums from 0.0 in index order, scaling by reciprocals).

fn dot(a: &Vec3, b: &Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn norm(a: &Vec3) -> f64 {
    dot(a, a).sqrt()
}

/// `v3Normalize`: zero for a norm at or below `DB0_EPS`.
fn normalize(a: &Vec3) -> Vec3 {
    let n = norm(a);
    if n > DB0_EPS {
        scale(1.0 / n, a)
    } else {
        [0.0; 3]
    }
}

fn scale(s: f64, a: &Vec3) -> Vec3 {
    [s * a[0], s * a[1], s * a[2]]
}

fn add(a: &Vec3, b: &Vec3) -> Vec3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn sub(a: &Vec3, b: &Vec3) -> Vec3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// `v3Cross`.
fn cross(a: &Vec3, b: &Vec3) -> Vec3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// `m33MultV3`.
fn mat_vec(m: &Mat3, v: &Vec3) -> Vec3 {
    let row = |r: &Vec3| 0.0 + r[0] * v[0] + r[1] * v[1] + r[2] * v[2];
    [row(&m[0]), row(&m[1]), row(&m[2])]
}

/// `m33Determinant`.
fn determinant(m: &Mat3) -> f64 {
    m[0][0] * m[1][1] * m[2][2] + m[0][1] * m[1][2] * m[2][0] + m[0][2] * m[1][0] * m[2][1]
        - m[0][0] * m[1][2] * m[2][1]
        - m[0][1] * m[1][0] * m[2][2]
        - m[0][2] * m[1][1] * m[2][0]
}

/// `m33Inverse`: adjugate times `1 / det`; zero when `|det| <= DB0_EPS`.
fn inverse(m: &Mat3) -> Mat3 {
    let det = determinant(m);
    if det.abs() <= DB0_EPS {
        return [[0.0; 3]; 3];
    }
    let inv = 1.0 / det;
    [
        [
            (m[1][1] * m[2][2] - m[1][2] * m[2][1]) * inv,
            -(m[0][1] * m[2][2] - m[0][2] * m[2][1]) * inv,
            (m[0][1] * m[1][2] - m[0][2] * m[1][1]) * inv,
        ],
        [
            -(m[1][0] * m[2][2] - m[1][2] * m[2][0]) * inv,
            (m[0][0] * m[2][2] - m[0][2] * m[2][0]) * inv,
            -(m[0][0] * m[1][2] - m[0][2] * m[1][0]) * inv,
        ],
        [
            (m[1][0] * m[2][1] - m[1][1] * m[2][0]) * inv,
            -(m[0][0] * m[2][1] - m[0][1] * m[2][0]) * inv,
            (m[0][0] * m[1][1] - m[0][1] * m[1][0]) * inv,
        ],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Layout;
    use crate::settings::TmfSettings;
    use nalgebra::{DMatrix, Matrix3};

    /// The 8-thruster RCS layout of the module's unit test: (position, direction).
    const RCS8: [(Vec3, Vec3); 8] = [
        ([-0.8636, -0.8255, 1.7907], [1.0, 0.0, 0.0]),
        ([-0.8255, -0.8636, 1.7907], [0.0, 1.0, 0.0]),
        ([0.8255, 0.8636, 1.7907], [0.0, -1.0, 0.0]),
        ([0.8636, 0.8255, 1.7907], [-1.0, 0.0, 0.0]),
        ([-0.8636, -0.8255, -1.7907], [1.0, 0.0, 0.0]),
        ([-0.8255, -0.8636, -1.7907], [0.0, 1.0, 0.0]),
        ([0.8255, 0.8636, -1.7907], [0.0, -1.0, 0.0]),
        ([0.8636, 0.8255, -1.7907], [-1.0, 0.0, 0.0]),
    ];

    /// Torque arms of `RCS8` about the origin, through the tmf geometry.
    fn rcs8_arms() -> Vec<Vec3> {
        let ctx = rcs8_context(ThrForceMappingSettings::default());
        torque_arms(
            &ctx.b_body,
            ctx.positions_body.as_deref(),
            ctx.center_of_mass,
        )
        .collect()
    }

    fn settings(rows: &[Vec3]) -> ThrForceMappingSettings {
        let mut control_axes = [[0.0; 3]; 3];
        control_axes[..rows.len()].copy_from_slice(rows);
        ThrForceMappingSettings {
            control_axes,
            ..Default::default()
        }
    }

    #[test]
    fn the_memo_example_of_section_1_2_1_projects_onto_the_control_axes() {
        // [C] = (1 0 0; 0 0 1; 0 0 0), L_r = (1, -0.5, 0.7): C L_r = (1, 0.7, 0).
        let frame = ControlFrame::new(&settings(&[[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]));
        assert_eq!(frame.n_axes, 2);
        assert_eq!(frame.project(&[1.0, -0.5, 0.7]), [1.0, 0.7, 0.0]);
    }

    #[test]
    fn the_default_epsilon_is_the_memo_example_of_eq_25() {
        // r_bar = 1.3 m, alpha = 1 deg: epsilon = sin^2(alpha) r_bar^2 = 0.000515.
        let memo = 1f64.to_radians().sin().powi(2) * 1.3f64.powi(2);
        assert!((ThrForceMappingSettings::default().epsilon - memo).abs() < 5e-7);
    }

    #[test]
    fn eq_15_is_the_minimum_norm_solution_on_the_control_subspace() {
        // Independent check with nalgebra's SVD pseudoinverse of [CD] (N_c x N).
        let arms = rcs8_arms();
        let columns: Vec<usize> = (0..8).collect();
        let axes: [&[Vec3]; 3] = [
            &[[0.0, 0.0, 1.0]],
            &[[0.6, 0.8, 0.0], [0.0, 0.0, -1.0]],
            &[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        ];
        for rows in axes {
            let frame = ControlFrame::new(&settings(rows));
            let torque = [0.3, -1.1, 0.45];
            let l_bar = frame.project(&torque);
            let mut f = vec![0.0; 8];
            let mut cd = vec![[0.0; 3]; 8];
            frame.minimum_norm_force(&arms, &columns, &l_bar, &mut cd, &mut f);
            let c = DMatrix::from_fn(rows.len(), 3, |j, k| rows[j][k]);
            let d = DMatrix::from_fn(3, 8, |k, i| arms[i][k]);
            let cd = &c * &d;
            let rhs = &c * nalgebra::DVector::from_column_slice(&torque);
            let expected = cd.clone().pseudo_inverse(1e-12).unwrap() * rhs.clone();
            for i in 0..8 {
                assert!((f[i] - expected[i]).abs() < 1e-12, "{rows:?}: {f:?}");
            }
            let achieved = cd * nalgebra::DVector::from_vec(f);
            assert!((achieved - rhs).amax() < 1e-12, "eq. 8 on the control axes");
        }
    }

    #[test]
    fn the_3x3_helpers_match_nalgebra() {
        let m = [[4.0, 1.0, -2.0], [1.0, 3.0, 0.5], [-2.0, 0.5, 5.0]];
        let n = Matrix3::from_fn(|i, j| m[i][j]);
        assert!((determinant(&m) - n.determinant()).abs() < 1e-12);
        let inv = inverse(&m);
        let expected = n.try_inverse().unwrap();
        for i in 0..3 {
            for j in 0..3 {
                assert!((inv[i][j] - expected[(i, j)]).abs() < 1e-14);
            }
        }
        assert_eq!(inverse(&[[0.0; 3]; 3]), [[0.0; 3]; 3]);
        assert_eq!(normalize(&[1e-31, 0.0, 0.0]), [0.0; 3]);
    }

    #[test]
    fn subtract_min_only_removes_a_negative_minimum() {
        let mut f = [0.5, -0.25, 1.0];
        subtract_min(&mut f);
        assert_eq!(f, [0.75, 0.0, 1.25]);
        let mut positive = [0.5, 0.25];
        subtract_min(&mut positive);
        assert_eq!(positive, [0.5, 0.25]);
    }

    #[test]
    fn the_second_loop_drops_the_thrusters_the_first_leaves_at_zero() {
        // Eq. 16: t_used marks the thrusters with s_F F_i > 0; the others get zero.
        let mut s = settings(&[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
        let mut first = ThrForceMapping::new(rcs8_arms(), 0.95, &s);
        s.use_2nd_loop = true;
        let mut second = ThrForceMapping::new(rcs8_arms(), 0.95, &s);
        let (mut f1, mut f2) = (vec![0.0; 8], vec![0.0; 8]);
        let request = [1.0, -0.5, 0.7];
        first.map(&request, &[true; 8], &mut f1);
        second.map(&request, &[true; 8], &mut f2);
        for i in 0..8 {
            if f1[i] <= 0.0 {
                assert_eq!(f2[i], 0.0, "thruster {} unused", i + 1);
            }
        }
        assert!(f1.iter().filter(|&&f| f == 0.0).count() >= 1);
    }

    fn rcs8_context(settings: ThrForceMappingSettings) -> AllocContext {
        let thrusters: Vec<String> = RCS8
            .iter()
            .enumerate()
            .map(|(i, (r, g))| {
                format!(
                    r#"{{"name":"T{}","position":{r:?},"direction":{g:?}}}"#,
                    i + 1
                )
            })
            .collect();
        let json = format!(
            r#"{{"name":"rcs8","axes":["Tx","Ty","Tz"],"thrusters":[{}]}}"#,
            thrusters.join(",")
        );
        let geometry = Geometry::from_layout(&Layout::from_json(&json).unwrap()).unwrap();
        let mut s = TmfSettings {
            u_max: 0.95,
            method: Method::ThrForceMapping,
            ..TmfSettings::default()
        };
        s.alloc.thr_force_mapping = settings;
        AllocContext::new(&geometry, &s)
    }

    #[test]
    fn huge_commands_and_wrong_buffers_give_a_documented_safe_state() {
        let ctx = rcs8_context(ThrForceMappingSettings::default());
        let mut allocator = ThrForceMappingAllocator::new(&ctx).unwrap();
        let mut out = Allocation::new(8);
        for torque in [1e300, f64::MAX, 1e-300] {
            let t = DVector::from_vec(vec![torque, -torque, torque]);
            allocator.allocate(&t, &[true; 8], &mut out);
            assert!(out.u.iter().all(|u| (0.0..=0.95).contains(u)), "{torque}");
            assert!(out.signed_raw.iter().all(|f| f.is_finite()), "{torque}");
            assert!(matches!(
                out.status,
                AllocStatus::Ok | AllocStatus::SolverFallback
            ));
        }
        allocator.allocate(&DVector::zeros(2), &[true; 8], &mut out);
        assert_eq!(out.status, AllocStatus::InvalidInput);
        allocator.allocate(&DVector::zeros(3), &[true; 7], &mut out);
        assert_eq!(out.status, AllocStatus::InvalidInput);
        let t = DVector::from_vec(vec![f64::NAN, 0.0, 0.0]);
        allocator.allocate(&t, &[true; 8], &mut out);
        assert_eq!(out.status, AllocStatus::InvalidInput);
        assert!(out.u.iter().all(|&u| u == 0.0));
    }

    #[test]
    fn no_available_thruster_gives_all_zero() {
        let ctx = rcs8_context(ThrForceMappingSettings::default());
        let mut allocator = ThrForceMappingAllocator::new(&ctx).unwrap();
        let mut out = Allocation::new(8);
        let t = DVector::from_vec(vec![1.0, 2.0, 3.0]);
        allocator.allocate(&t, &[false; 8], &mut out);
        assert_eq!(out.status, AllocStatus::Ok);
        assert!(out.u.iter().chain(&out.signed_raw).all(|&v| v == 0.0));
    }

    #[test]
    fn invalid_settings_are_rejected_when_the_allocator_is_built() {
        let s = ThrForceMappingSettings {
            thr_force_sign: 0,
            ..Default::default()
        };
        let e = ThrForceMappingAllocator::new(&rcs8_context(s))
            .err()
            .unwrap();
        assert!(e.to_string().contains("thr_force_sign"), "{e}");
    }
}
