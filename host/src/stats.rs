//! Error statistics — the one summary of a set of errors used by the comparison of cameras
//! ([`crate::compare`]), the report and the benchmarks — and the order statistics (median,
//! percentiles) behind their timings.

use serde::Serialize;

/// Worst and RMS of a set of non-negative errors; NaN errors (failed evaluations) count as
/// infinite — a failure is the worst outcome.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct ErrorStats {
    /// Largest error.
    pub max: f64,
    /// √(Σe²/n).
    pub rms: f64,
    /// Number of errors.
    pub count: usize,
}

impl ErrorStats {
    /// "Not measured": max = rms = NaN, count 0 (an evaluation that could not be made, as
    /// opposed to [`ErrorStats::of`] an empty set, which is 0).
    pub const NOT_MEASURED: Self = Self {
        max: f64::NAN,
        rms: f64::NAN,
        count: 0,
    };

    /// Statistics of `errors` (absolute values; NaN as +∞). An empty set has max = rms = 0.
    pub fn of(errors: impl IntoIterator<Item = f64>) -> Self {
        let (mut max, mut sum2, mut count) = (0.0_f64, 0.0_f64, 0usize);
        for e in errors {
            let e = if e.is_nan() { f64::INFINITY } else { e.abs() };
            max = max.max(e);
            sum2 += e * e;
            count += 1;
        }
        let rms = if count > 0 {
            (sum2 / count as f64).sqrt()
        } else {
            0.0
        };
        Self { max, rms, count }
    }

    /// Statistics of the lengths ‖e‖ = √(e_x² + e_y²) of 2-D errors (pixel offsets).
    pub fn of_vectors(errors: &[[f64; 2]]) -> Self {
        Self::of(errors.iter().map(|e| e[0].hypot(e[1])))
    }
}

/// The arithmetic mean of `values`; NaN for an empty slice.
#[must_use]
pub fn mean(values: &[f64]) -> f64 {
    if values.is_empty() {
        f64::NAN
    } else {
        values.iter().sum::<f64>() / values.len() as f64
    }
}

/// The median of `values` (the upper one of the two middle values for an even count, so
/// always one of the values); NaN for an empty slice. Sorts `values` (total order: NaN last).
pub fn median(values: &mut [f64]) -> f64 {
    percentile(values, 50.0)
}

/// The `p`-th percentile (0 ≤ p ≤ 100) of `values` by the nearest-rank-above rule: the value
/// at sorted index ⌊p/100 · n⌋ clamped to n − 1 (p = 50 is [`median`], p = 100 the maximum);
/// NaN for an empty slice or p outside [0, 100]. Sorts `values` (total order: NaN last).
pub fn percentile(values: &mut [f64], p: f64) -> f64 {
    if !(0.0..=100.0).contains(&p) {
        return f64::NAN;
    }
    values.sort_by(f64::total_cmp);
    let n = values.len();
    let k = ((p / 100.0 * n as f64) as usize).min(n.saturating_sub(1));
    values.get(k).copied().unwrap_or(f64::NAN)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rms_and_max_and_failures() {
        let s = ErrorStats::of([3.0, -4.0]);
        assert_eq!(s.max, 4.0);
        assert!((s.rms - (12.5_f64).sqrt()).abs() < 1e-15);
        assert_eq!(ErrorStats::of([1.0, f64::NAN]).max, f64::INFINITY);
        // A 3-4-5 offset has length 5.
        let v = ErrorStats::of_vectors(&[[3.0, 4.0], [0.0, 0.0]]);
        assert_eq!((v.max, v.count), (5.0, 2));
        assert!((v.rms - (12.5_f64).sqrt()).abs() < 1e-15);
    }

    #[test]
    fn median_of_odd_and_even_sets() {
        assert_eq!(median(&mut [3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&mut [4.0, 1.0, 3.0, 2.0]), 3.0);
        assert!(median(&mut []).is_nan());
    }

    #[test]
    fn percentiles_are_sorted_ranks() {
        let mut v: Vec<f64> = (1..=10).rev().map(f64::from).collect();
        assert_eq!(percentile(&mut v, 0.0), 1.0);
        assert_eq!(percentile(&mut v, 90.0), 10.0);
        assert_eq!(percentile(&mut v, 89.0), 9.0);
        assert_eq!(percentile(&mut v, 100.0), 10.0);
        assert!(percentile(&mut v, 101.0).is_nan());
        assert_eq!(mean(&[1.0, 2.0, 6.0]), 3.0);
        assert!(mean(&[]).is_nan());
    }
}
