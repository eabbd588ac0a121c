//! Shared input checks and point-set statistics of the estimators.

use crate::error::{Error, Result};
use crate::fit::thresholds::COINCIDENT_FACTOR;
use crate::linalg::{Point2, Vector2};
use crate::math::compensated::CompensatedSum;
use crate::math::{Real, c};

/// Checks lengths (first), the minimum count and finiteness; returns the count.
pub(crate) fn check_pairs<S: Real>(
    src: &[Point2<S>],
    dst: &[Point2<S>],
    min: usize,
) -> Result<usize> {
    if src.len() != dst.len() {
        return Err(Error::LengthMismatch);
    }
    if src.len() < min {
        return Err(Error::TooFewPoints);
    }
    let finite = |p: &Point2<S>| p.x.is_finite() && p.y.is_finite();
    if !(src.iter().all(finite) && dst.iter().all(finite)) {
        return Err(Error::NotFinite);
    }
    Ok(src.len())
}

/// The count as a scalar (exact below 2²⁴ in f32, 2⁵³ in f64; beyond, rounded, which only
/// perturbs a mean by ≈ ε).
#[inline]
pub(crate) fn count<S: Real>(n: usize) -> S {
    c::<S>(n as f64)
}

/// Centroid, spread and magnitude of a finite, non-empty point set.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Spread<S: Real> {
    /// The mean point (compensated sums: accurate to ≈ 1 ulp of its coordinates).
    pub centroid: Point2<S>,
    /// max over points and coordinates of |pᵢ − c|: the scale used before forming products.
    pub extent: S,
    /// max |coordinate| over the set (and the centroid).
    pub magnitude: S,
}

impl<S: Real> Spread<S> {
    /// Two passes: the centroid, then the extent.
    pub(crate) fn of(points: &[Point2<S>]) -> Self {
        let (mut sx, mut sy) = (CompensatedSum::new(), CompensatedSum::new());
        let mut magnitude = S::ZERO;
        for p in points {
            sx.add(p.x);
            sy.add(p.y);
            magnitude = magnitude.max(p.x.abs()).max(p.y.abs());
        }
        let n = count::<S>(points.len());
        let centroid = Point2::new(sx.value() / n, sy.value() / n);
        let mut extent = S::ZERO;
        for p in points {
            extent = extent
                .max((p.x - centroid.x).abs())
                .max((p.y - centroid.y).abs());
        }
        Self {
            centroid,
            extent,
            magnitude,
        }
    }

    /// All points coincide to within rounding (see [`COINCIDENT_FACTOR`]).
    #[inline]
    pub(crate) fn is_coincident(&self) -> bool {
        !(self.extent > c::<S>(COINCIDENT_FACTOR) * S::EPSILON * self.magnitude)
    }

    /// (p − c)/extent: centred and scaled into [−1, 1]².
    #[inline]
    pub(crate) fn normalize(&self, p: &Point2<S>) -> Vector2<S> {
        (p - self.centroid) / self.extent
    }
}
