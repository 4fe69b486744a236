//! Control capability (section 3.3.3): the wrench bounds I_b,Tmax / I_b,Tmin (eq. 3.10) by LP,
//! and the sampled boundary distances of LP 3.12 along N unit directions (eq. 3.11) with
//! I_d,min/max/avg/std (eq. 3.13), the minimal and maximal wrenches I_T,min / I_T,max (eq. 3.14)
//! and the envelope volume I_v.
//!
//! Distances are measured in the weighted norm `|W T|` with `W = diag(w_f, w_f, w_f, w_t, w_t, w_t)`
//! (the optional force/torque weighting of section 3.3.3; all ones by default): LP 3.12 runs on
//! `W B`, so `d_i` is the weighted distance and sampling the unit sphere of `W B` is sampling an
//! ellipsoid of wrenches.
//!
//! I_v method: unbiased Monte-Carlo estimate from the radial distances. For a body star-shaped
//! about the origin, `V = (1/m) int_{S^(m-1)} rho^m dS = V_ball(m) E[rho^m]` for uniform
//! directions, so `I_v = V_ball(m) mean(d_i^m)` with standard error
//! `V_ball(m) std(d_i^m) / sqrt(N)`. (The thesis takes the convex hull of the N boundary points,
//! which is biased low: the hull of boundary points lies inside the envelope.)

use super::lp::{self, CapabilityLp, LpBackend, LpResult};
use super::sampling::{unit_directions, SampleSet};
use super::stats::Summary;
use nalgebra::DMatrix;
use serde::Serialize;

/// Eq. 3.10: per wrench axis (all six, unweighted), the largest and smallest value of `B u`, in
/// the command frame of the other measures (body axes, torques about the centre of mass).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WrenchBounds {
    /// I_b,Tmax: [Fx, Fy, Fz, Tx, Ty, Tz] maxima.
    pub max: [f64; 6],
    /// I_b,Tmin: [Fx, Fy, Fz, Tx, Ty, Tz] minima.
    pub min: [f64; 6],
    /// LP solves that failed numerically (their entry is NaN).
    pub lp_failures: usize,
}

/// Sampled control capability.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Capability {
    /// Statistics of the distances (eq. 3.13); None when no LP succeeded.
    pub distances: Option<Summary>,
    /// I_T,min = d_min T_s,min (eq. 3.14), physical units, controlled axes.
    pub weakest_wrench: Vec<f64>,
    /// I_T,max = d_max T_s,max (eq. 3.14), physical units, controlled axes.
    pub strongest_wrench: Vec<f64>,
    /// I_v: Monte-Carlo envelope volume (weighted units^m).
    pub volume: f64,
    /// Standard error of `volume`.
    pub volume_se: f64,
    /// Directions whose LP failed numerically (left out of every statistic).
    pub lp_failures: usize,
    /// d_i per sampled direction (NaN where the LP failed).
    #[serde(skip)]
    pub samples: Vec<f64>,
}

/// Volume of the unit ball in m dimensions (V_0 = 1, V_1 = 2, V_m = V_(m-2) 2 pi / m).
pub fn unit_ball_volume(m: usize) -> f64 {
    match m {
        0 => 1.0,
        1 => 2.0,
        _ => unit_ball_volume(m - 2) * std::f64::consts::TAU / m as f64,
    }
}

/// Eq. 3.10 over a full 6 x n mapping matrix (`Geometry::b_body` in [`super::analyze`]).
pub fn wrench_bounds(b_full: &DMatrix<f64>, u_max: f64, backend: LpBackend) -> WrenchBounds {
    let mut bounds = WrenchBounds {
        max: [f64::NAN; 6],
        min: [f64::NAN; 6],
        lp_failures: 0,
    };
    for row in 0..6 {
        let (min, max) = lp::wrench_row_bounds(b_full, row, u_max, backend);
        for (result, slot) in [(min, &mut bounds.min[row]), (max, &mut bounds.max[row])] {
            match result {
                LpResult::Value(v) => *slot = v,
                _ => bounds.lp_failures += 1,
            }
        }
    }
    bounds
}

/// LP 3.12 along `samples` seeded directions for the weighted matrix `weighted_b` (= W B);
/// `weights` maps weighted wrenches back to physical ones.
pub fn capability(
    weighted_b: &DMatrix<f64>,
    weights: &[f64],
    u_max: f64,
    samples: usize,
    seed: u64,
    backend: LpBackend,
    progress: &indicatif::ProgressBar,
) -> Capability {
    let m = weighted_b.nrows();
    let directions = unit_directions(seed, SampleSet::Capability, samples, m);
    let results = lp::solve_each(
        &directions,
        m,
        &|| CapabilityLp::new(weighted_b, u_max, backend),
        &|lp, y| lp.distance(y),
        progress,
    );
    let samples: Vec<f64> = results
        .iter()
        .map(|r| match r {
            LpResult::Value(d) => *d,
            _ => f64::NAN,
        })
        .collect();
    let solved: Vec<usize> = (0..samples.len())
        .filter(|&i| samples[i].is_finite())
        .collect();
    let values: Vec<f64> = solved.iter().map(|&i| samples[i]).collect();
    let distances = Summary::of(&values, |k| solved[k]);
    let wrench_at = |sample: Option<usize>| -> Vec<f64> {
        let Some(i) = sample else {
            return vec![f64::NAN; m];
        };
        (0..m)
            .map(|r| samples[i] * directions[i * m + r] / weights[r])
            .collect()
    };
    let powers: Vec<f64> = values.iter().map(|d| d.powi(m as i32)).collect();
    let ball = unit_ball_volume(m);
    let (volume, volume_se) = match Summary::of(&powers, |k| k) {
        Some(p) => (ball * p.avg, ball * p.avg_se),
        None => (f64::NAN, f64::NAN),
    };
    Capability {
        weakest_wrench: wrench_at(distances.map(|d| d.argmin)),
        strongest_wrench: wrench_at(distances.map(|d| d.argmax)),
        distances,
        volume,
        volume_se,
        lp_failures: samples.len() - solved.len(),
        samples,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_ball_volumes() {
        assert!((unit_ball_volume(2) - std::f64::consts::PI).abs() < 1e-12);
        assert!((unit_ball_volume(3) - 4.0 / 3.0 * std::f64::consts::PI).abs() < 1e-12);
        assert!((unit_ball_volume(6) - std::f64::consts::PI.powi(3) / 6.0).abs() < 1e-12);
    }

    #[test]
    fn square_envelope_distances() {
        // +-x, +-y thrusters with u_max = 1: the square [-1, 1]^2. Along angle a the boundary is
        // at 1 / max(|cos a|, |sin a|): between 1 and sqrt 2, mean 4 ln(1 + sqrt 2) / pi.
        let b = DMatrix::from_row_slice(2, 4, &[1.0, -1.0, 0.0, 0.0, 0.0, 0.0, 1.0, -1.0]);
        let hidden = indicatif::ProgressBar::hidden();
        let c = capability(&b, &[1.0, 1.0], 1.0, 4000, 3, LpBackend::Simplex, &hidden);
        let d = c.distances.unwrap();
        let mean = 4.0 * (1.0 + 2f64.sqrt()).ln() / std::f64::consts::PI;
        assert!(d.min >= 1.0 - 1e-9 && d.max <= 2f64.sqrt() + 1e-9, "{d:?}");
        assert!((d.avg - mean).abs() < 4.0 * d.avg_se, "{} vs {mean}", d.avg);
        // Area 4: the Monte-Carlo estimate agrees within its standard error.
        assert!(
            (c.volume - 4.0).abs() < 4.0 * c.volume_se,
            "{} +- {}",
            c.volume,
            c.volume_se
        );
        let w = &c.weakest_wrench;
        assert!(((w[0] * w[0] + w[1] * w[1]).sqrt() - d.min).abs() < 1e-9);
    }
}
