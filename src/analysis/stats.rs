//! Summary statistics of sampled indices: min, max, mean and the N-1 standard deviation of
//! eqs. 3.13 and 3.16, plus the standard errors that size the tolerances of sampled results.

use serde::Serialize;

/// min / max / avg / std of a sample (eqs. 3.13, 3.16) with the standard errors of avg and std.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Summary {
    pub count: usize,
    pub min: f64,
    pub max: f64,
    pub avg: f64,
    /// Sample standard deviation with the 1/(N-1) of eq. 3.13.
    pub std: f64,
    /// Standard error of `avg`: std / sqrt(N).
    pub avg_se: f64,
    /// Large-sample standard error of `std` from the fourth central moment:
    /// SE(s) = sqrt((m4 - s^4 (N-3)/(N-1)) / N) / (2 s).
    pub std_se: f64,
    /// Index of the sample that gave `min` (first one on ties).
    pub argmin: usize,
    /// Index of the sample that gave `max` (first one on ties).
    pub argmax: usize,
}

impl Summary {
    /// Statistics of the finite `values`; `None` when there are none. `index_of[k]` is the
    /// sample number of `values[k]` (for `argmin`/`argmax`).
    pub fn of(values: &[f64], index_of: impl Fn(usize) -> usize) -> Option<Summary> {
        let count = values.len();
        if count == 0 {
            return None;
        }
        let (mut min_at, mut max_at) = (0, 0);
        for (k, &v) in values.iter().enumerate() {
            if v < values[min_at] {
                min_at = k;
            }
            if v > values[max_at] {
                max_at = k;
            }
        }
        let n = count as f64;
        let avg = values.iter().sum::<f64>() / n;
        let (m2, m4) = values.iter().fold((0.0, 0.0), |(m2, m4), v| {
            let d2 = (v - avg) * (v - avg);
            (m2 + d2, m4 + d2 * d2)
        });
        let variance = if count > 1 { m2 / (n - 1.0) } else { 0.0 };
        let std = variance.sqrt();
        let fourth_moment = m4 / n;
        let std_se = if count > 3 && std > 0.0 {
            let var_of_variance = (fourth_moment - variance * variance * (n - 3.0) / (n - 1.0)) / n;
            var_of_variance.max(0.0).sqrt() / (2.0 * std)
        } else {
            0.0
        };
        Some(Summary {
            count,
            min: values[min_at],
            max: values[max_at],
            avg,
            std,
            avg_se: std / n.sqrt(),
            std_se,
            argmin: index_of(min_at),
            argmax: index_of(max_at),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_hand_computed_values() {
        // 1, 2, 3, 4: mean 2.5, sample variance 5/3.
        let s = Summary::of(&[3.0, 1.0, 4.0, 2.0], |k| 10 + k).unwrap();
        assert_eq!((s.min, s.max, s.argmin, s.argmax), (1.0, 4.0, 11, 12));
        assert!((s.avg - 2.5).abs() < 1e-15);
        assert!((s.std - (5.0_f64 / 3.0).sqrt()).abs() < 1e-15);
        assert!((s.avg_se - s.std / 2.0).abs() < 1e-15);
        assert!(Summary::of(&[], |k| k).is_none());
    }
}
