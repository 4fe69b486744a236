//! Seeded sampling of unit directions (eq. 3.11): a k-dimensional standard normal vector scaled
//! to unit length is uniform on the sphere, as the multivariate normal with identity covariance
//! is rotationally symmetric.
//!
//! Every sample set is drawn sequentially from its own ChaCha8 stream of the user's seed before
//! the (parallel) solves start, so results do not depend on the number of threads.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The independent sample sets of one analysis, each with its own stream of the seed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SampleSet {
    /// Directions of LP 3.12 (control capability).
    Capability = 0,
    /// Wrench directions of fuel index 1 (full 6-D sphere).
    FuelSphere = 1,
    /// Force directions of fuel index 2 (clean forces).
    FuelForces = 2,
    /// Torque directions of fuel index 3 (clean torques).
    FuelTorques = 3,
}

/// `count` unit vectors in `dim` dimensions, row after row (`count * dim` values).
pub fn unit_directions(seed: u64, set: SampleSet, count: usize, dim: usize) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(set as u64);
    let mut out = vec![0.0; count * dim];
    for direction in out.chunks_exact_mut(dim.max(1)) {
        unit_vector(&mut rng, direction);
    }
    out
}

/// Overwrites `direction` with a unit vector uniform on the sphere of its dimension.
pub fn unit_vector(rng: &mut ChaCha8Rng, direction: &mut [f64]) {
    loop {
        for value in direction.iter_mut() {
            *value = standard_normal(rng);
        }
        let norm = direction.iter().map(|v| v * v).sum::<f64>().sqrt();
        // A zero vector has probability zero; redraw rather than divide by it.
        if norm > 1e-12 {
            direction.iter_mut().for_each(|v| *v /= norm);
            return;
        }
    }
}

/// One N(0, 1) draw by the Box-Muller transform.
fn standard_normal(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = 1.0 - rng.gen::<f64>(); // in (0, 1]: ln is finite
    let u2: f64 = rng.gen();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn directions_are_unit_reproducible_and_isotropic() {
        let a = unit_directions(7, SampleSet::Capability, 20_000, 6);
        assert_eq!(a, unit_directions(7, SampleSet::Capability, 20_000, 6));
        assert_ne!(a[..6], unit_directions(7, SampleSet::FuelSphere, 1, 6)[..]);
        for d in a.chunks_exact(6) {
            assert!((d.iter().map(|v| v * v).sum::<f64>() - 1.0).abs() < 1e-12);
        }
        // Uniform on S^5: E[y_k] = 0 and E[y_k^2] = 1/6 (standard errors ~ 0.007 and 0.001).
        for k in 0..6 {
            let mean = a.chunks_exact(6).map(|d| d[k]).sum::<f64>() / 20_000.0;
            let second = a.chunks_exact(6).map(|d| d[k] * d[k]).sum::<f64>() / 20_000.0;
            assert!(mean.abs() < 0.03, "axis {k}: mean {mean}");
            assert!(
                (second - 1.0 / 6.0).abs() < 0.006,
                "axis {k}: E[y^2] = {second}"
            );
        }
    }
}
