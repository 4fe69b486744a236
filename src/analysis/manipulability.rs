//! Manipulability (section 3.3.2): I_m of eq. 3.8 and the force/torque indices I_m,f and I_m,tau
//! of eq. 3.9.
//!
//! I_m is the ratio of the smallest to the largest singular value of `B` (the thesis calls it the
//! condition number). Eq. 3.9 multiplies the singular values that belong to the force axes and
//! to the torque axes; that attribution exists when the left singular vectors can be taken as
//! signed unit vectors. Because `B B^T = U S^2 U^T`, this is the case exactly when `B B^T` is
//! diagonal; then the singular value of axis k is `sqrt((B B^T)_kk)`. Otherwise the indices are
//! `None` ("n/a"). With repeated singular values an SVD routine may return any rotation inside
//! the repeated subspace, so this test looks at `B B^T` rather than at one computed `U`.

use nalgebra::DMatrix;
use serde::Serialize;

/// Off-diagonal entries of `B B^T` below this fraction of its largest entry count as zero.
const DIAGONAL_TOLERANCE: f64 = 1e-9;

/// Manipulability measures of one layout.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Manipulability {
    /// Singular values of `B`, descending.
    pub singular_values: Vec<f64>,
    /// I_m = min(sigma) / max(sigma) (eq. 3.8).
    pub index: f64,
    /// Singular value of each controlled axis when `B B^T` is diagonal.
    pub axis_singular_values: Option<Vec<f64>>,
    /// I_m,f: product over the controlled force axes (eq. 3.9).
    pub force: Option<f64>,
    /// I_m,tau: product over the controlled torque axes (eq. 3.9).
    pub torque: Option<f64>,
}

/// Eqs. 3.8 and 3.9 for `b` whose rows are the wrench axes `axes` (indices into Fx..Tz).
pub fn manipulability(b: &DMatrix<f64>, axes: &[usize]) -> Manipulability {
    let mut singular_values: Vec<f64> = b.singular_values().iter().copied().collect();
    singular_values.sort_by(|x, y| y.total_cmp(x));
    let largest = singular_values.first().copied().unwrap_or(0.0);
    let smallest = singular_values.last().copied().unwrap_or(0.0);
    let index = if largest > 0.0 {
        smallest / largest
    } else {
        0.0
    };
    let axis_singular_values = axis_singular_values(b);
    let product_over = |is_force: bool| {
        let values = axis_singular_values.as_ref()?;
        let selected: Vec<f64> = axes
            .iter()
            .zip(values)
            .filter(|(&axis, _)| (axis < 3) == is_force)
            .map(|(_, &sigma)| sigma)
            .collect();
        (!selected.is_empty()).then(|| selected.iter().product())
    };
    Manipulability {
        force: product_over(true),
        torque: product_over(false),
        singular_values,
        index,
        axis_singular_values,
    }
}

/// `sqrt(diag(B B^T))` when `B B^T` is diagonal (the axes are left singular vectors).
fn axis_singular_values(b: &DMatrix<f64>) -> Option<Vec<f64>> {
    let gram = b * b.transpose();
    let scale = gram.amax().max(f64::MIN_POSITIVE);
    let m = gram.nrows();
    let off_diagonal = (0..m)
        .flat_map(|i| (0..m).filter(move |&j| j != i).map(move |j| (i, j)))
        .map(|(i, j)| gram[(i, j)].abs())
        .fold(0.0, f64::max);
    (off_diagonal <= DIAGONAL_TOLERANCE * scale)
        .then(|| (0..m).map(|k| gram[(k, k)].max(0.0).sqrt()).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn planar_b3_has_force_and_torque_values_of_table_3_1() {
        // Section 3.4, B_3 (rows Fx, Fy, Tz): Table 3.1 gives I_m = 0.71, I_m,f = 4 (force
        // product over Fx, Fy), I_m,tau = 1.41.
        let f = std::f64::consts::FRAC_1_SQRT_2;
        let cols = [
            [-f, -f, f],
            [-f, f, -f],
            [f, f, f],
            [f, -f, -f],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [-1.0, 0.0, 0.0],
            [0.0, -1.0, 0.0],
        ];
        let b = DMatrix::from_fn(3, 8, |r, c| cols[c][r]);
        let m = manipulability(&b, &[0, 1, 5]);
        assert!((m.index - 0.71).abs() < 0.005, "{m:?}");
        assert!((m.force.unwrap() - 4.0).abs() < 1e-9);
        assert!((m.torque.unwrap() - 1.41).abs() < 0.005);
    }

    #[test]
    fn coupled_axes_give_no_force_torque_split() {
        // Rotating B by 30 deg about z mixes Fx and Fy in every left singular vector of a
        // layout whose Fx and Fy singular values differ.
        let b = DMatrix::from_row_slice(2, 3, &[2.0, -2.0, 0.0, 1.0, 1.0, -2.0]);
        let (s, c) = 30_f64.to_radians().sin_cos();
        let rotation = DMatrix::from_row_slice(2, 2, &[c, -s, s, c]);
        let m = manipulability(&(rotation * b), &[0, 1]);
        assert!(m.axis_singular_values.is_none() && m.force.is_none() && m.torque.is_none());
    }
}
