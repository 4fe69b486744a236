//! Exact properties of the controllability envelope, used as independent references for the
//! sampled indices of section 3.3.3.
//!
//! The envelope `Z = {B u : 0 <= u <= u_max}` is a zonotope with generators `u_max b_i`:
//! - its support function is `h(n) = u_max sum_i max(0, n'b_i)`;
//! - every facet normal is orthogonal to m-1 linearly independent generators, so the distance from
//!   the origin to the boundary (the infimum of the I_d of eq. 3.13) is the smallest `h(+-n)`
//!   over those normals (inradius);
//! - the largest boundary distance (the supremum of I_d) is attained at a vertex of the box
//!   `u in {0, u_max}^n` (circumradius);
//! - its volume is `u_max^m sum_{|S| = m} |det B_S|` (Shephard's formula for zonotopes), which
//!   the Monte-Carlo I_v estimates.
//!
//! The enumerations grow combinatorially, so each is skipped (None) above a work limit.

use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;
use serde::Serialize;

/// Most subsets enumerated for the facet and volume formulas.
const SUBSET_LIMIT: u128 = 20_000_000;
/// Most thrusters for the 2^n vertex enumeration.
const VERTEX_LIMIT: usize = 26;
/// Subsets whose smallest singular value is below this (relative) span no hyperplane.
const DEGENERATE_TOLERANCE: f64 = 1e-10;

/// Exact envelope quantities (None where the enumeration would be too large).
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct ExactEnvelope {
    /// Distance from the origin to the envelope boundary: the infimum of I_d.
    pub inradius: Option<f64>,
    /// Largest distance of an envelope point from the origin: the supremum of I_d.
    pub circumradius: Option<f64>,
    /// Volume of the envelope (what I_v estimates).
    pub volume: Option<f64>,
}

/// Number of k-subsets of n elements.
pub fn binomial(n: usize, k: usize) -> u128 {
    if k > n {
        return 0;
    }
    (0..k.min(n - k)).fold(1u128, |acc, i| acc * (n - i) as u128 / (i + 1) as u128)
}

/// All three exact quantities of the envelope of `b` (m x n) with thrust bound `u_max`.
pub fn exact_envelope(b: &DMatrix<f64>, u_max: f64) -> ExactEnvelope {
    ExactEnvelope {
        inradius: inradius(b, u_max),
        circumradius: circumradius(b, u_max),
        volume: volume(b, u_max),
    }
}

/// Calls `visit` with every k-subset of 0..n whose first element is `first`.
fn for_subsets_starting_at(n: usize, k: usize, first: usize, visit: &mut dyn FnMut(&[usize])) {
    let mut subset: Vec<usize> = (first..first + k).collect();
    if k == 0 || first + k > n {
        return;
    }
    loop {
        visit(&subset);
        let Some(pos) = (1..k).rev().find(|&p| subset[p] < n - k + p) else {
            return;
        };
        subset[pos] += 1;
        for p in pos + 1..k {
            subset[p] = subset[p - 1] + 1;
        }
    }
}

/// Reduces `f(subset)` over all k-subsets in parallel (split on the first element).
fn reduce_subsets(
    n: usize,
    k: usize,
    identity: f64,
    f: &(dyn Fn(&[usize]) -> Option<f64> + Sync),
    combine: fn(f64, f64) -> f64,
) -> f64 {
    (0..n)
        .into_par_iter()
        .map(|first| {
            let mut acc = identity;
            for_subsets_starting_at(n, k, first, &mut |s| {
                if let Some(v) = f(s) {
                    acc = combine(acc, v);
                }
            });
            acc
        })
        // Combine the per-first-element partial results in a fixed order: a parallel reduce
        // would add the volume terms in an order that depends on the thread count.
        .collect::<Vec<f64>>()
        .into_iter()
        .fold(identity, combine)
}

fn support(b: &DMatrix<f64>, normal: &DVector<f64>, u_max: f64) -> f64 {
    u_max
        * b.column_iter()
            .map(|col| col.dot(normal).max(0.0))
            .sum::<f64>()
}

/// Distance from the origin to the boundary: min over facet normals n of h(n), h(-n).
pub fn inradius(b: &DMatrix<f64>, u_max: f64) -> Option<f64> {
    let (m, n) = b.shape();
    if m < 2 || binomial(n, m - 1) > SUBSET_LIMIT {
        return (m == 1).then(|| {
            let pos = support(b, &DVector::from_element(1, 1.0), u_max);
            let neg = support(b, &DVector::from_element(1, -1.0), u_max);
            pos.min(neg)
        });
    }
    let scale = b.amax().max(f64::MIN_POSITIVE);
    let facet_distance = |subset: &[usize]| {
        let normal = hyperplane_normal(b, subset, scale)?;
        Some(support(b, &normal, u_max).min(support(b, &-normal, u_max)))
    };
    let best = reduce_subsets(n, m - 1, f64::INFINITY, &facet_distance, f64::min);
    best.is_finite().then_some(best)
}

/// Unit normal of the hyperplane spanned by the columns `subset` (m-1 of them), if they span one.
fn hyperplane_normal(b: &DMatrix<f64>, subset: &[usize], scale: f64) -> Option<DVector<f64>> {
    let m = b.nrows();
    // The normal is the left null vector of the m x (m-1) block: the last left singular vector.
    let block = DMatrix::from_fn(m, m, |r, c| {
        if c < subset.len() {
            b[(r, subset[c])]
        } else {
            0.0
        }
    });
    let svd = block.svd(true, false);
    let u = svd.u?;
    let (mut order, values) = ((0..m).collect::<Vec<_>>(), &svd.singular_values);
    order.sort_by(|&i, &j| values[j].total_cmp(&values[i]));
    // Rank m-1: the (m-1)-th largest value is clearly nonzero.
    if values[order[m - 2]] <= DEGENERATE_TOLERANCE * scale {
        return None;
    }
    Some(u.column(order[m - 1]).into_owned())
}

/// Largest |B u| over the vertices of the thrust box (Gray-code walk over 2^n vertices).
pub fn circumradius(b: &DMatrix<f64>, u_max: f64) -> Option<f64> {
    let (m, n) = b.shape();
    if n > VERTEX_LIMIT {
        return None;
    }
    let prefix_bits = n.min(6);
    let walk_bits = n - prefix_bits;
    let best_sq = (0u64..1 << prefix_bits)
        .into_par_iter()
        .map(|prefix| {
            // Start vertex: the prefix bits on the last `prefix_bits` thrusters, the rest off.
            let mut wrench = vec![0.0; m];
            for bit in 0..prefix_bits {
                if (prefix >> bit) & 1 == 1 {
                    let col = walk_bits + bit;
                    (0..m).for_each(|r| wrench[r] += u_max * b[(r, col)]);
                }
            }
            let mut on = vec![false; walk_bits];
            let mut best = wrench.iter().map(|v| v * v).sum::<f64>();
            for step in 1u64..1 << walk_bits {
                let col = step.trailing_zeros() as usize;
                on[col] = !on[col];
                let sign = if on[col] { u_max } else { -u_max };
                (0..m).for_each(|r| wrench[r] += sign * b[(r, col)]);
                best = best.max(wrench.iter().map(|v| v * v).sum::<f64>());
            }
            best
        })
        .reduce(|| 0.0, f64::max);
    Some(best_sq.sqrt())
}

/// Envelope volume by Shephard's formula: u_max^m sum over m-subsets of |det B_S|.
pub fn volume(b: &DMatrix<f64>, u_max: f64) -> Option<f64> {
    let (m, n) = b.shape();
    if binomial(n, m) > SUBSET_LIMIT {
        return None;
    }
    let determinant = |subset: &[usize]| {
        let block = DMatrix::from_fn(m, m, |r, c| b[(r, subset[c])]);
        Some(block.determinant().abs())
    };
    let sum = reduce_subsets(n, m, 0.0, &determinant, |a, b| a + b);
    Some(sum * u_max.powi(m as i32))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_cube_generators() {
        // B = I_3, u_max = 2: the envelope is the cube [0, 2]^3, which does not contain the
        // origin in its interior (inradius 0), reaches sqrt(12) and has volume 8.
        let b = DMatrix::identity(3, 3);
        let exact = exact_envelope(&b, 2.0);
        assert!(exact.inradius.unwrap().abs() < 1e-12);
        assert!((exact.circumradius.unwrap() - 12f64.sqrt()).abs() < 1e-12);
        assert!((exact.volume.unwrap() - 8.0).abs() < 1e-12);
    }

    #[test]
    fn symmetric_square_in_the_plane() {
        // +-x and +-y thrusters, u_max = 1: the envelope is the square [-1, 1]^2 (area 4,
        // inradius 1, circumradius sqrt 2).
        let b = DMatrix::from_row_slice(2, 4, &[1.0, -1.0, 0.0, 0.0, 0.0, 0.0, 1.0, -1.0]);
        let exact = exact_envelope(&b, 1.0);
        assert!((exact.inradius.unwrap() - 1.0).abs() < 1e-12);
        assert!((exact.circumradius.unwrap() - 2f64.sqrt()).abs() < 1e-12);
        assert!((exact.volume.unwrap() - 4.0).abs() < 1e-12);
        assert_eq!(binomial(24, 6), 134_596);
    }
}
