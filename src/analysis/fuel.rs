//! Distribution of fuel consumption (section 3.3.4): the minimum fuel `L_i = 1'u_i` of LP1 for
//! sampled wrenches of one radius, on three surfaces, with min/max/avg/std of eq. 3.16:
//!
//! - I_f1: the full wrench sphere (weighted like the distances, `|W T| = r`);
//! - I_f2: clean forces, `|F| = r`, torques zero;
//! - I_f3: clean torques, `|tau| = r`, forces zero.
//!
//! Wrenches outside the envelope make LP1 infeasible; they are counted (`outside`) and left out
//! of the statistics, as the thesis does for B_8Thr,1/2 ("up to two thirds ... infeasible").

use super::lp::{self, FuelLp, LpBackend, LpResult};
use super::sampling::{unit_directions, SampleSet};
use super::stats::Summary;
use nalgebra::DMatrix;
use serde::Serialize;

/// One fuel index family (eq. 3.16).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FuelIndex {
    /// Radius r of the sampled surface.
    pub radius: f64,
    /// Number of sampled wrenches.
    pub samples: usize,
    /// Statistics over the wrenches inside the envelope; None if there are none.
    pub fuel: Option<Summary>,
    /// Sampled wrenches outside the envelope (LP1 infeasible).
    pub outside: usize,
    /// LP solves that failed numerically.
    pub lp_failures: usize,
    /// Fuel per sample (NaN outside the envelope or on failure).
    #[serde(skip)]
    pub values: Vec<f64>,
}

/// Which surface a fuel index samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FuelSurface {
    /// All controlled axes (I_f1).
    Sphere,
    /// The controlled force axes only (I_f2).
    CleanForces,
    /// The controlled torque axes only (I_f3).
    CleanTorques,
}

impl FuelSurface {
    /// Rows of `B` (positions in `axes`) the surface spans.
    pub fn rows(self, axes: &[usize]) -> Vec<usize> {
        (0..axes.len())
            .filter(|&r| match self {
                FuelSurface::Sphere => true,
                FuelSurface::CleanForces => axes[r] < 3,
                FuelSurface::CleanTorques => axes[r] >= 3,
            })
            .collect()
    }

    fn sample_set(self) -> SampleSet {
        match self {
            FuelSurface::Sphere => SampleSet::FuelSphere,
            FuelSurface::CleanForces => SampleSet::FuelForces,
            FuelSurface::CleanTorques => SampleSet::FuelTorques,
        }
    }
}

/// Everything a fuel index needs besides the surface.
pub struct FuelSetup<'a> {
    /// `B` over the controlled axes (unweighted).
    pub b: &'a DMatrix<f64>,
    /// Controlled axes of the rows of `b`.
    pub axes: &'a [usize],
    /// Per-row weights of the distance measure (the sphere surface is `|W T| = r`).
    pub weights: &'a [f64],
    pub u_max: f64,
    pub radius: f64,
    pub samples: usize,
    pub seed: u64,
    pub backend: LpBackend,
}

/// The wrench (controlled axes) of radius `radius` along the unit `direction` of the surface
/// spanned by `rows`, mapped back through the weights.
pub fn surface_wrench(
    rows: &[usize],
    weights: &[f64],
    radius: f64,
    direction: &[f64],
    out: &mut [f64],
) {
    out.fill(0.0);
    for (&row, &y) in rows.iter().zip(direction) {
        out[row] = radius * y / weights[row];
    }
}

/// I_f of one surface; None when the layout controls no axis of it.
pub fn fuel_index(
    setup: &FuelSetup<'_>,
    surface: FuelSurface,
    progress: &indicatif::ProgressBar,
) -> Option<FuelIndex> {
    let rows = surface.rows(setup.axes);
    if rows.is_empty() {
        return None;
    }
    // Clean forces and torques are unweighted (each lives in one unit).
    let weights: Vec<f64> = match surface {
        FuelSurface::Sphere => setup.weights.to_vec(),
        _ => vec![1.0; setup.axes.len()],
    };
    let m = setup.b.nrows();
    let directions = unit_directions(setup.seed, surface.sample_set(), setup.samples, rows.len());
    let results = lp::solve_each(
        &directions,
        rows.len(),
        &|| {
            (
                FuelLp::new(setup.b, setup.u_max, setup.backend),
                vec![0.0; m],
            )
        },
        &|(lp, wrench), y| {
            surface_wrench(&rows, &weights, setup.radius, y, wrench);
            lp.fuel(wrench)
        },
        progress,
    );
    let mut index = FuelIndex {
        radius: setup.radius,
        samples: setup.samples,
        fuel: None,
        outside: 0,
        lp_failures: 0,
        values: vec![f64::NAN; results.len()],
    };
    for (value, result) in index.values.iter_mut().zip(&results) {
        match result {
            LpResult::Value(v) => *value = *v,
            LpResult::Infeasible => index.outside += 1,
            LpResult::Failed => index.lp_failures += 1,
        }
    }
    let inside: Vec<usize> = (0..results.len())
        .filter(|&i| index.values[i].is_finite())
        .collect();
    let values: Vec<f64> = inside.iter().map(|&i| index.values[i]).collect();
    index.fuel = Summary::of(&values, |k| inside[k]);
    Some(index)
}

/// Exact minimum of I_f1 over the weighted sphere: `r / max_i |W b_i|`, reached by firing the
/// longest column alone, provided that needs at most u_max (else None). Lower bound because
/// `|W T| = |sum u_i W b_i| <= max_i |W b_i| sum u_i`.
pub fn sphere_fuel_min_exact(weighted_b: &DMatrix<f64>, u_max: f64, radius: f64) -> Option<f64> {
    let longest = weighted_b
        .column_iter()
        .map(|c| c.norm())
        .fold(0.0, f64::max);
    let fuel = radius / longest;
    (longest > 0.0 && fuel <= u_max).then_some(fuel)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_layout_fuel_is_the_one_norm() {
        // +-x, +-y thrusters: the minimum fuel of (Fx, Fy) is |Fx| + |Fy|. On the circle of
        // radius 1 that is |cos a| + |sin a|: min 1, max sqrt 2, mean 4 / pi.
        let b = DMatrix::from_row_slice(2, 4, &[1.0, -1.0, 0.0, 0.0, 0.0, 0.0, 1.0, -1.0]);
        let setup = FuelSetup {
            b: &b,
            axes: &[0, 1],
            weights: &[1.0, 1.0],
            u_max: 10.0,
            radius: 1.0,
            samples: 3000,
            seed: 5,
            backend: LpBackend::Simplex,
        };
        let hidden = indicatif::ProgressBar::hidden();
        let index = fuel_index(&setup, FuelSurface::CleanForces, &hidden).unwrap();
        let f = index.fuel.unwrap();
        assert_eq!(index.outside, 0);
        assert!(f.min >= 1.0 - 1e-9 && f.max <= 2f64.sqrt() + 1e-9);
        let mean = 4.0 / std::f64::consts::PI;
        assert!((f.avg - mean).abs() < 4.0 * f.avg_se, "{} vs {mean}", f.avg);
        assert!(fuel_index(&setup, FuelSurface::CleanTorques, &hidden).is_none());
        // u_max = 1 bounds the envelope to the square [-1, 1]^2: the circle of radius 1.2
        // leaves it near the axes and stays inside near the diagonals.
        let tight = FuelSetup {
            u_max: 1.0,
            radius: 1.2,
            ..setup
        };
        let index = fuel_index(&tight, FuelSurface::Sphere, &hidden).unwrap();
        assert!(
            index.outside > 0 && index.outside < 3000,
            "{}",
            index.outside
        );
        assert_eq!(index.outside + index.fuel.unwrap().count, 3000);
    }
}
