//! The Pareto front of (cost, error) points: the points no other point beats on both.
//!
//! A point `a` dominates `b` when `a.cost ≤ b.cost` and `a.error ≤ b.error` with at least one
//! strict. The front is returned sorted by increasing cost, and along it the error strictly
//! decreases (each further point buys accuracy with time). Points with a non-finite or negative
//! coordinate are not candidates (a failed measurement is never "optimal"); among exact
//! duplicates the first index is kept.
//!
//! ```
//! use obscura::report::pareto::pareto_front;
//! // (cost, error): the second point is dominated by the first.
//! let pts = [(1.0, 0.5), (2.0, 0.6), (3.0, 0.1)];
//! assert_eq!(pareto_front(&pts), vec![0, 2]);
//! ```

/// Indices of the non-dominated points of `points` (`(cost, error)` pairs), sorted by
/// increasing cost; the errors strictly decrease along the result.
#[must_use]
pub fn pareto_front(points: &[(f64, f64)]) -> Vec<usize> {
    let valid = |&(c, e): &(f64, f64)| c.is_finite() && e.is_finite() && c >= 0.0 && e >= 0.0;
    let mut order: Vec<usize> = (0..points.len()).filter(|&i| valid(&points[i])).collect();
    // By cost, then by error, then by index: the first of equal-cost points is the most
    // accurate one, and a sweep keeps a point only if it improves on every cheaper point.
    order.sort_by(|&a, &b| {
        points[a]
            .0
            .total_cmp(&points[b].0)
            .then(points[a].1.total_cmp(&points[b].1))
            .then(a.cmp(&b))
    });
    let mut front = Vec::new();
    let mut best_error = f64::INFINITY;
    for i in order {
        if points[i].1 < best_error {
            best_error = points[i].1;
            front.push(i);
        }
    }
    front
}

/// Whether `front` (indices into `points`) is sorted by strictly increasing cost with strictly
/// decreasing error: the shape [`pareto_front`] guarantees, checked by the report's tests.
#[must_use]
pub fn is_monotone(points: &[(f64, f64)], front: &[usize]) -> bool {
    front.windows(2).all(|w| {
        let (a, b) = (points[w[0]], points[w[1]]);
        a.0 < b.0 && a.1 > b.1
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Brute force: a point is on the front iff no other point dominates it.
    fn dominated(points: &[(f64, f64)], i: usize) -> bool {
        points.iter().enumerate().any(|(j, &(c, e))| {
            j != i
                && c <= points[i].0
                && e <= points[i].1
                && (c < points[i].0 || e < points[i].1 || j < i)
        })
    }

    #[test]
    fn matches_brute_force_on_a_pseudo_random_cloud() {
        let mut rng = crate::random::SplitMix64::new(12345);
        let mut next = || (rng.next_u64() % 50) as f64;
        for _ in 0..50 {
            let pts: Vec<(f64, f64)> = (0..30).map(|_| (next(), next())).collect();
            let front = pareto_front(&pts);
            let mut expected: Vec<usize> =
                (0..pts.len()).filter(|&i| !dominated(&pts, i)).collect();
            expected.sort_by(|&a, &b| pts[a].0.total_cmp(&pts[b].0));
            assert_eq!(front, expected, "{pts:?}");
            assert!(is_monotone(&pts, &front));
        }
    }

    #[test]
    fn skips_failed_measurements_and_keeps_first_duplicate() {
        let pts = [
            (1.0, f64::NAN),
            (2.0, 1.0),
            (2.0, 1.0),
            (f64::INFINITY, 0.0),
            (3.0, 0.5),
        ];
        assert_eq!(pareto_front(&pts), vec![1, 4]);
        assert!(pareto_front(&[]).is_empty());
        assert_eq!(pareto_front(&[(5.0, 5.0)]), vec![0]);
    }

    #[test]
    fn equal_cost_keeps_the_more_accurate() {
        let pts = [(1.0, 0.3), (1.0, 0.1), (0.5, 0.3)];
        assert_eq!(pareto_front(&pts), vec![2, 1]);
        assert!(!is_monotone(&pts, &[0, 1]));
    }
}
