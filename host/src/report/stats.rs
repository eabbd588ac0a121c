//! Error statistics over a point set.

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
    }
}
