//! Thruster geometry: the mapping matrix `B` (eq. 2.3), the body/geometry frame change (eq. 2.4)
//! and the allocation matrix the allocators solve with.
//!
//! A layout gives each thruster's wrench column in its geometry frame G (eqs. 2.1-2.3), torques
//! about the G origin: that is `b_full`. The
//! controller commands a wrench in the body frame, torques about the centre of mass `c` (the
//! body origin when the layout gives none). The adjoint of eq. 2.4, `(Ad_B^G)^T`, followed by the
//! moment shift to `c`, maps every G column into that *command frame*:
//!
//! ```text
//! b_body = S(c) (Ad_B^G)^T b_full,     S(c) = [[I, 0], [-c^, I]]   (torque about c = tau - c x F)
//! ```
//!
//! whose columns are `[d_i; (r_i - c) x d_i]` in body coordinates. The allocation matrix `b` keeps
//! the rows of the controlled axes (`axes`, body-frame components as the controller commands
//! them; `line2` controls only `Fx`), so allocators solve `b u = T` directly on the commanded
//! components: the sign constraints of eq. 2.42 and the MILP3 tolerances of eq. 2.19 hold for
//! each component as commanded, and a layout that controls only torques delivers them about the
//! centre of mass. With all six axes controlled this is the thesis' geometry-frame allocation
//! (eq. 2.4 maps the command with the inverse adjoint; `b u = T^G` and `b_body u = T^B` have the
//! same solutions because the adjoint is invertible). The centre of mass can move at run time
//! ([`Geometry::set_center_of_mass`]) without allocating.

use crate::config::{ConfigError, Layout, WRENCH_AXES};
use nalgebra::{DMatrix, DVector, Matrix3, Matrix6, Vector3, Vector6};

/// A 6-D wrench `[Fx, Fy, Fz, Tx, Ty, Tz]`.
pub type Wrench = Vector6<f64>;

/// Relative singular-value threshold used for the rank test.
const RANK_TOLERANCE: f64 = 1e-9;

/// The validated geometry of a layout.
#[derive(Debug, Clone, PartialEq)]
pub struct Geometry {
    /// Layout name.
    pub name: String,
    /// Thruster names in column order.
    pub thruster_names: Vec<String>,
    /// Full 6 x n mapping matrix in the geometry frame (eq. 2.3), per newton of thrust, torques
    /// about the G origin.
    pub b_full: DMatrix<f64>,
    /// Controlled wrench axes (indices into `Fx..Tz` of the body-frame command), sorted.
    pub axes: Vec<usize>,
    /// Full 6 x n matrix in the command frame: body axes, torques about the centre of mass
    /// (what the chapter-3 measures use: `b` for all of them, this for the 6-vector bounds).
    pub b_body: DMatrix<f64>,
    /// The allocation matrix: rows `axes` of `b_body` (m x n, m = `axes.len()`).
    pub b: DMatrix<f64>,
    /// `(Ad_B^G)^T` of eq. 2.4: maps G wrenches to body wrenches about the body origin.
    pub geometry_to_body: Matrix6<f64>,
    /// `b_body` with torques about the body origin (`(Ad_B^G)^T b_full`).
    b_body_origin: DMatrix<f64>,
    /// Current torque reference point in the body frame [m].
    center_of_mass: Vector3<f64>,
    /// Thruster positions in the body frame `R_G^B (r_i - p_B^G)` \[m\], when every thruster
    /// of the layout has a position (`None` when some are given as raw columns).
    positions_body: Option<Vec<[f64; 3]>>,
}

impl Geometry {
    /// Builds and validates the geometry of a layout (eqs. 2.1-2.4), rejecting an allocation
    /// matrix that is rank-deficient over the controlled axes.
    pub fn from_layout(layout: &Layout) -> Result<Geometry, ConfigError> {
        let columns = layout.columns()?;
        let frame = layout.frame_or_default()?;
        let axes = layout.controlled_axes()?;
        let n = columns.len();
        let b_full = DMatrix::from_fn(6, n, |row, col| columns[col][row]);
        let rotation = Matrix3::from_fn(|i, j| frame.rotation[i][j]);
        let origin = Vector3::from(frame.body_origin);
        let geometry_to_body = adjoint_transpose(&rotation, &origin);
        let b_body_origin = DMatrix::from_fn(6, n, |row, col| {
            (0..6)
                .map(|k| geometry_to_body[(row, k)] * b_full[(k, col)])
                .sum()
        });
        let positions_body = layout
            .thrusters
            .iter()
            .map(|thruster| {
                thruster.position.map(|r| {
                    let body = rotation * (Vector3::from(r) - origin);
                    [body.x, body.y, body.z]
                })
            })
            .collect();
        let mut geometry = Geometry {
            name: layout.name.clone(),
            thruster_names: layout.thrusters.iter().map(|t| t.name.clone()).collect(),
            b_full,
            b: DMatrix::zeros(axes.len(), n),
            axes,
            b_body: b_body_origin.clone(),
            geometry_to_body,
            b_body_origin,
            center_of_mass: Vector3::zeros(),
            positions_body,
        };
        geometry.set_center_of_mass(layout.center_of_mass.unwrap_or([0.0; 3]));
        geometry.check_rank()?;
        Ok(geometry)
    }

    /// Rejects an allocation matrix of rank below the number of controlled axes.
    fn check_rank(&self) -> Result<(), ConfigError> {
        let rank = self
            .b
            .clone()
            .svd(false, false)
            .rank(RANK_TOLERANCE * self.b.amax().max(1.0));
        if rank < self.axes.len() {
            return Err(ConfigError::RankDeficient {
                rank,
                needed: self.axes.len(),
                axes: self
                    .axes
                    .iter()
                    .map(|&a| WRENCH_AXES[a].to_string())
                    .collect(),
            });
        }
        Ok(())
    }

    /// Geometry of a built-in layout or a layout file.
    pub fn load(name_or_path: &str) -> Result<Geometry, ConfigError> {
        Geometry::from_layout(&Layout::load(name_or_path)?)
    }

    /// Number of thrusters n.
    pub fn n_thrusters(&self) -> usize {
        self.b.ncols()
    }

    /// Number of controlled axes m (rows of `b`).
    pub fn n_axes(&self) -> usize {
        self.axes.len()
    }

    /// The current torque reference point (body frame) \[m\].
    pub fn center_of_mass(&self) -> [f64; 3] {
        self.center_of_mass.into()
    }

    /// Thruster positions in the body frame \[m\] (`R_G^B (r_i - p_B^G)`, eq. 2.4), or `None`
    /// when the layout gives some thrusters as raw wrench columns.
    pub fn positions_body(&self) -> Option<&[[f64; 3]]> {
        self.positions_body.as_deref()
    }

    /// Moves the torque reference point to `c` (body frame, m): recomputes `b_body` and `b` in
    /// place (torque columns `(r_i - c) x d_i`), without allocating. The caller checks that `c`
    /// is finite; a non-finite `c` is ignored.
    pub fn set_center_of_mass(&mut self, c: [f64; 3]) {
        if c.iter().any(|v| !v.is_finite()) {
            return;
        }
        let c = Vector3::from(c);
        self.center_of_mass = c;
        for col in 0..self.b_body.ncols() {
            let force = Vector3::new(
                self.b_body_origin[(0, col)],
                self.b_body_origin[(1, col)],
                self.b_body_origin[(2, col)],
            );
            let shifted = c.cross(&force);
            for row in 0..6 {
                let value = self.b_body_origin[(row, col)];
                self.b_body[(row, col)] = if row < 3 {
                    value
                } else {
                    value - shifted[row - 3]
                };
            }
        }
        for (row, &axis) in self.axes.iter().enumerate() {
            for col in 0..self.b.ncols() {
                self.b[(row, col)] = self.b_body[(axis, col)];
            }
        }
    }

    /// Picks the controlled components of a body-frame command (torques about the centre of
    /// mass): the right-hand side `T` of `b u = T`. Writes `out` (length m) without allocating.
    ///
    /// # Panics
    /// When `out` is shorter than [`Geometry::n_axes`] (a caller's buffer-size bug).
    pub fn command_to_allocation(&self, body: &Wrench, out: &mut DVector<f64>) {
        for (row, &axis) in self.axes.iter().enumerate() {
            out[row] = body[axis];
        }
    }

    /// The body-frame wrench (torques about the centre of mass) that thrusts `u` (newtons,
    /// length n) produce: `b_body u`.
    ///
    /// # Panics
    /// When `u` is longer than [`Geometry::n_thrusters`]; a shorter `u` leaves the missing
    /// thrusters off.
    pub fn wrench_of(&self, u: &[f64]) -> Wrench {
        let mut w = Wrench::zeros();
        for (col, &thrust) in u.iter().enumerate() {
            if thrust != 0.0 {
                for row in 0..6 {
                    w[row] += self.b_body[(row, col)] * thrust;
                }
            }
        }
        w
    }

    /// The wrench over the controlled axes that thrusts `u` produce (`b u`).
    ///
    /// # Panics
    /// When `u` is longer than [`Geometry::n_thrusters`] or `out` shorter than
    /// [`Geometry::n_axes`] (a caller's buffer-size bug).
    pub fn controlled_wrench_of(&self, u: &[f64], out: &mut DVector<f64>) {
        out.fill(0.0);
        for (col, &thrust) in u.iter().enumerate() {
            if thrust != 0.0 {
                for row in 0..self.b.nrows() {
                    out[row] += self.b[(row, col)] * thrust;
                }
            }
        }
    }
}

/// `(Ad_B^G)^T = [[R, 0], [-R p^, R]]` of eq. 2.4 with `R = R_G^B` and `p = p_B^G`.
pub fn adjoint_transpose(rotation: &Matrix3<f64>, body_origin: &Vector3<f64>) -> Matrix6<f64> {
    let mut m = Matrix6::zeros();
    let lower_left = -rotation * body_origin.cross_matrix();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(rotation);
    m.fixed_view_mut::<3, 3>(3, 3).copy_from(rotation);
    m.fixed_view_mut::<3, 3>(3, 0).copy_from(&lower_left);
    m
}

/// Relative tolerance (of the column norm) for two columns to be antagonists.
const ANTAGONIST_TOLERANCE: f64 = 1e-9;

/// Antagonistic pairs, a property of the geometry used by PI2 (eq. 2.11), LP3 (eq. 2.34) and the
/// MILP search: pairs every thruster with an antagonist (a column with `b_j = -b_i` within
/// `ANTAGONIST_TOLERANCE` of the column norm), greedily in column order so that the pairing is
/// one-to-one (eq. 2.34). `Err(i)` names the first thruster without an unpaired antagonist.
pub fn antagonist_pairs(b: &DMatrix<f64>) -> Result<Vec<usize>, usize> {
    let partners = antagonist_partners(b);
    match partners.iter().position(Option::is_none) {
        Some(i) => Err(i),
        None => Ok(partners.into_iter().flatten().collect()),
    }
}

/// The same greedy one-to-one pairing as [`antagonist_pairs`] for layouts where only some
/// thrusters have an antagonist: `None` for the others.
pub fn antagonist_partners(b: &DMatrix<f64>) -> Vec<Option<usize>> {
    let n = b.ncols();
    let mut partner: Vec<Option<usize>> = vec![None; n];
    for i in 0..n {
        if partner[i].is_some() {
            continue;
        }
        let column = b.column(i);
        let tolerance = ANTAGONIST_TOLERANCE * column.norm();
        let found = (0..n).find(|&j| {
            j != i && partner[j].is_none() && (b.column(j) + column).amax() <= tolerance
        });
        if let Some(j) = found {
            partner[i] = Some(j);
            partner[j] = Some(i);
        }
    }
    partner
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn adjoint_takes_torques_about_the_body_origin() {
        // One thruster at r = (1, 0, 0) pushing +y: tau about the G origin is (0, 0, 1).
        // Body origin at p = (1, 0, 0): no lever arm, no torque.
        let layout = Layout::from_json(
            r#"{"name":"t","axes":["Fy"],"frame":{"body_origin":[1,0,0]},
                "thrusters":[{"name":"A","position":[1,0,0],"direction":[0,1,0]}]}"#,
        )
        .unwrap();
        let g = Geometry::from_layout(&layout).unwrap();
        let w = g.wrench_of(&[2.0]);
        assert!(
            (w - Wrench::new(0.0, 2.0, 0.0, 0.0, 0.0, 0.0)).norm() < 1e-12,
            "{w}"
        );
    }

    #[test]
    fn rotation_maps_geometry_to_body() {
        // R_G^B rotates G vectors by +90 deg about z: G x-axis becomes body y-axis, so the
        // controlled body axis is Fy (a body-frame Fx would be uncontrollable).
        let text = r#"{"name":"t","axes":["AXIS"],"frame":{"rotation":[[0,-1,0],[1,0,0],[0,0,1]]},
                "thrusters":[{"name":"A","position":[0,0,0],"direction":[1,0,0]}]}"#;
        let layout = Layout::from_json(&text.replace("AXIS", "Fy")).unwrap();
        let g = Geometry::from_layout(&layout).unwrap();
        let w = g.wrench_of(&[1.0]);
        assert!(
            (w - Wrench::new(0.0, 1.0, 0.0, 0.0, 0.0, 0.0)).norm() < 1e-12,
            "{w}"
        );
        let mut back = DVector::zeros(1);
        g.command_to_allocation(&w, &mut back);
        assert!((back[0] - 1.0).abs() < 1e-12);
        assert_eq!(g.b[(0, 0)], 1.0);
        let body_fx = Layout::from_json(&text.replace("AXIS", "Fx")).unwrap();
        assert!(matches!(
            Geometry::from_layout(&body_fx),
            Err(ConfigError::RankDeficient { rank: 0, .. })
        ));
    }

    #[test]
    fn ref24_is_symmetric_and_full_rank() {
        let g = Geometry::load("ref24").unwrap();
        assert_eq!(g.b.shape(), (6, 24));
        let ones = DVector::from_element(24, 1.0);
        assert!(
            (&g.b * ones).amax() < 1e-12,
            "all-ones must be in the null space"
        );
        // Thesis section 2.5.2 with the documented typo fixed: Tx of columns 9-12 = +d, -d, -d, +d.
        let d = 0.5;
        for (col, tx) in [(8, d), (9, -d), (10, -d), (11, d)] {
            assert_eq!(g.b[(3, col)], tx, "column {}", col + 1);
        }
    }

    #[test]
    fn ref24_matches_the_printed_matrix_of_section_2_5_2() {
        // B_1 as printed in the thesis (d = 0.5 m), with the one documented typo fixed: Tx of
        // columns 9-12 reads +d, -d, -d, +d (printed 0, d, -d, -d, which breaks B 1 = 0).
        let d = 0.5;
        #[rustfmt::skip]
        let printed: [[f64; 24]; 6] = [
            [-1., -1., 1., 1., -1., -1., 1., 1., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0.],
            [0., 0., 0., 0., 0., 0., 0., 0., -1., 1., 1., -1., -1., 1., 1., -1., 0., 0., 0., 0., 0., 0., 0., 0.],
            [0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., -1., -1., -1., -1., 1., 1., 1., 1.],
            [0., 0., 0., 0., 0., 0., 0., 0., d, -d, -d, d, -d, d, d, -d, -d, d, d, -d, d, -d, -d, d],
            [-d, -d, d, d, d, d, -d, -d, 0., 0., 0., 0., 0., 0., 0., 0., d, d, -d, -d, -d, -d, d, d],
            [d, -d, d, -d, d, -d, d, -d, -d, d, -d, d, -d, d, -d, d, 0., 0., 0., 0., 0., 0., 0., 0.],
        ];
        let g = Geometry::load("ref24").unwrap();
        for (row, values) in printed.iter().enumerate() {
            for (col, value) in values.iter().enumerate() {
                assert_eq!(g.b[(row, col)], *value, "B[{row}][{col}]");
            }
        }
    }

    #[test]
    fn rank_deficient_layouts_are_rejected() {
        let layout = Layout::from_json(
            r#"{"name":"t","thrusters":[{"name":"A","column":[1,0,0,0,0,0]},{"name":"B","column":[-1,0,0,0,0,0]}]}"#,
        )
        .unwrap();
        assert!(matches!(
            Geometry::from_layout(&layout),
            Err(ConfigError::RankDeficient {
                rank: 1,
                needed: 6,
                ..
            })
        ));
        assert_eq!(Geometry::load("line2").unwrap().b.shape(), (1, 2));
    }

    #[test]
    fn ref24_pairs_every_thruster_with_its_opposite() {
        let g = Geometry::load("ref24").unwrap();
        let pairs = antagonist_pairs(&g.b).unwrap();
        for (i, &j) in pairs.iter().enumerate() {
            assert_eq!(pairs[j], i);
            assert!((g.b.column(i) + g.b.column(j)).amax() < 1e-12);
        }
        // Thruster 1 (-x at (d, d, d)) is cancelled by thruster 4 (+x at (-d, d, d)).
        assert_eq!(pairs[0], 3);
    }

    #[test]
    fn a_lone_thruster_has_no_antagonist() {
        let b = DMatrix::from_row_slice(1, 3, &[1.0, -1.0, 1.0]);
        assert_eq!(antagonist_pairs(&b), Err(2));
    }
}
