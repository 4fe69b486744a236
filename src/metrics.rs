//! Per-wrench performance measures of the static comparison (thesis section 2.5.3).
//!
//! For one commanded body wrench, its allocation `u` (after dead-zone handling) and the mean
//! thrust `u_bar` the modulator delivers over the interval (eq. 2.46), this computes:
//! - the sums of absolute force and torque errors after assignment and after modulation
//!   (Tables 2.1, 2.2, B.1, B.2);
//! - the relative per-component errors after modulation (Tables 2.3, 2.4): `|e_j| / |T_j|` over
//!   the components with a non-zero command;
//! - the corrected thrust of the dead-zone handling (Table 2.6);
//! - the overactuation after modulation (Tables 2.7, 2.8): per component the part of the applied
//!   value beyond the command, and the whole applied value when its sign is opposite;
//! - fuel as the sum of delivered mean thrusts (Table 2.9), the number of assigned (Table 2.10)
//!   and actuated (Table 2.11) thrusters and the mean thrust of actuated thrusters (Table B.15).
//!
//! Errors, relative errors and overactuation are taken over the layout's controlled axes, the
//! components the allocators are asked to deliver: a layout that controls only `Fx` (`line2`) or
//! only torques is not charged for the components of a scenario wrench it was never meant to
//! produce (with all six axes controlled, as in the thesis, this is every component).

use crate::alloc::Allocation;
use crate::geometry::{Geometry, Wrench};
use serde::{Deserialize, Serialize};

/// A thrust below this counts as zero when counting thrusters \[N\].
pub const ZERO_THRUST: f64 = 1e-9;

/// Performance measures of one wrench.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct WrenchMetrics {
    /// Sum of |force error| over x, y, z after assignment \[N\].
    pub force_error_assigned: f64,
    /// Sum of |torque error| after assignment [N m].
    pub torque_error_assigned: f64,
    /// Sum of |force error| after modulation \[N\].
    pub force_error_modulated: f64,
    /// Sum of |torque error| after modulation [N m].
    pub torque_error_modulated: f64,
    /// Sum over force components with non-zero command of |e_j| / |T_j| after modulation.
    pub relative_force_error_sum: f64,
    /// Number of force components in `relative_force_error_sum`.
    pub relative_force_count: u32,
    /// Sum over torque components with non-zero command of |e_j| / |T_j| after modulation.
    pub relative_torque_error_sum: f64,
    /// Number of torque components in `relative_torque_error_sum`.
    pub relative_torque_count: u32,
    /// Thrust changed by the dead-zone handling \[N\].
    pub corrected_thrust: f64,
    /// Overactuated force after modulation, summed over x, y, z \[N\].
    pub overactuated_force: f64,
    /// Overactuated torque after modulation [N m].
    pub overactuated_torque: f64,
    /// Sum of delivered mean thrusts \[N\] (Table 2.9's fuel per interval).
    pub fuel: f64,
    /// Thrusters with a non-zero assignment from the method (before the final cut).
    pub assigned_thrusters: u32,
    /// Thrusters that fire during the interval.
    pub actuated_thrusters: u32,
    /// Mean delivered thrust of the actuated thrusters \[N\] (0 when none fires).
    pub mean_actuated_thrust: f64,
}

/// Overactuation of one component: the applied part beyond the command, or all of it when the
/// sign is wrong (section 2.5.3, "Average Overactuation").
pub fn overactuation(command: f64, applied: f64) -> f64 {
    if command * applied < 0.0 {
        applied.abs()
    } else {
        (applied.abs() - command.abs()).max(0.0)
    }
}

/// Measures one wrench. `ubar` is the delivered mean thrust per thruster \[N\].
pub fn evaluate(
    geometry: &Geometry,
    command: &Wrench,
    allocation: &Allocation,
    ubar: &[f64],
) -> WrenchMetrics {
    let assigned = geometry.wrench_of(&allocation.u);
    let modulated = geometry.wrench_of(ubar);
    let mut m = WrenchMetrics {
        corrected_thrust: allocation.corrected,
        fuel: ubar.iter().sum(),
        ..Default::default()
    };
    for &j in &geometry.axes {
        let e_assigned = (command[j] - assigned[j]).abs();
        let e_modulated = (command[j] - modulated[j]).abs();
        let over = overactuation(command[j], modulated[j]);
        let relative = (command[j].abs() > ZERO_THRUST).then(|| e_modulated / command[j].abs());
        if j < 3 {
            m.force_error_assigned += e_assigned;
            m.force_error_modulated += e_modulated;
            m.overactuated_force += over;
            if let Some(r) = relative {
                m.relative_force_error_sum += r;
                m.relative_force_count += 1;
            }
        } else {
            m.torque_error_assigned += e_assigned;
            m.torque_error_modulated += e_modulated;
            m.overactuated_torque += over;
            if let Some(r) = relative {
                m.relative_torque_error_sum += r;
                m.relative_torque_count += 1;
            }
        }
    }
    m.assigned_thrusters = allocation
        .u_raw
        .iter()
        .filter(|u| **u > ZERO_THRUST)
        .count() as u32;
    let actuated: Vec<f64> = ubar.iter().copied().filter(|u| *u > ZERO_THRUST).collect();
    m.actuated_thrusters = actuated.len() as u32;
    if !actuated.is_empty() {
        m.mean_actuated_thrust = actuated.iter().sum::<f64>() / actuated.len() as f64;
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overactuation_counts_excess_and_sign_flips() {
        assert_eq!(overactuation(1.0, 1.5), 0.5);
        assert_eq!(overactuation(1.0, 0.5), 0.0);
        assert_eq!(overactuation(-1.0, -1.25), 0.25);
        assert_eq!(overactuation(1.0, -0.5), 0.5);
        assert_eq!(overactuation(0.0, 0.3), 0.3);
    }

    #[test]
    fn errors_and_counts_for_a_hand_computed_case() {
        // ref24: u1 = u6 = 5 N gives a pure force of -10 N in x (section 2.5.5).
        let g = Geometry::load("ref24").unwrap();
        let mut alloc = Allocation::new(24);
        alloc.u[0] = 5.0;
        alloc.u[5] = 5.0;
        alloc.u_raw.copy_from_slice(&alloc.u);
        let mut ubar = alloc.u.clone();
        ubar[5] = 4.9; // modulation floor loses 0.1 N on one thruster
        let command = Wrench::new(-10.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        let m = evaluate(&g, &command, &alloc, &ubar);
        assert!(m.force_error_assigned.abs() < 1e-12 && m.torque_error_assigned.abs() < 1e-12);
        assert!((m.force_error_modulated - 0.1).abs() < 1e-12);
        // thruster 6 has torque column (0, d, -d) with d = 0.5: 0.1 N less gives 0.05 + 0.05 N m
        assert!((m.torque_error_modulated - 0.1).abs() < 1e-12, "{m:?}");
        assert!((m.relative_force_error_sum - 0.01).abs() < 1e-12 && m.relative_force_count == 1);
        assert_eq!((m.assigned_thrusters, m.actuated_thrusters), (2, 2));
        assert!((m.fuel - 9.9).abs() < 1e-12);
        assert!((m.mean_actuated_thrust - 4.95).abs() < 1e-12);
    }
}
