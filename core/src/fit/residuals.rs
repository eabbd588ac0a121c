//! [`Residuals`]: how well a transform maps `src` onto `dst`, in the destination frame.

use crate::error::Result;
use crate::fit::points::{check_pairs, count};
use crate::linalg::Point2;
use crate::math::Real;
use crate::math::compensated::CompensatedSum;
use crate::transform2::Transform2;

/// Distances ‖T(srcᵢ) − dstᵢ‖ in the units of the destination frame.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Residuals<S: Real> {
    /// √(Σ dᵢ²/n), computed as m·√(Σ(dᵢ/m)²/n) with m the maximum (no overflow or underflow)
    /// and a compensated sum (hard-cases F32-3).
    pub rms: S,
    /// max dᵢ.
    pub max: S,
    /// n, the number of correspondences.
    pub count: usize,
}

/// The residuals of `transform` on the correspondences `src[i] ↦ dst[i]`.
///
/// A source point that the transform sends to infinity (a homography) or beyond the range of
/// `S` has residual +∞: `max` and `rms` are then +∞, which is the truthful value.
///
/// # Errors
/// [`crate::Error::LengthMismatch`], [`crate::Error::TooFewPoints`] (no points),
/// [`crate::Error::NotFinite`] for a non-finite coordinate.
///
/// ```
/// use obscura_core::fit::residuals;
/// use obscura_core::linalg::Point2;
/// use obscura_core::Translation2;
/// let t = Translation2::new(1.0_f64, 0.0);
/// let src = [Point2::new(0.0, 0.0), Point2::new(0.0, 1.0)];
/// let dst = [Point2::new(1.0, 0.0), Point2::new(1.0, 4.0)];
/// let r = residuals(&t, &src, &dst).unwrap();
/// assert_eq!(r.max, 3.0);
/// assert!((r.rms - (4.5_f64).sqrt()).abs() < 1e-15);
/// ```
pub fn residuals<S: Real, T: Transform2<S>>(
    transform: &T,
    src: &[Point2<S>],
    dst: &[Point2<S>],
) -> Result<Residuals<S>> {
    let n = check_pairs(src, dst, 1)?;
    let distance = |s: &Point2<S>, d: &Point2<S>| match transform.try_apply_point(s) {
        Ok(p) => {
            let r = (p.x - d.x).hypot(p.y - d.y);
            if r.is_finite() { r } else { S::INFINITY }
        }
        Err(_) => S::INFINITY,
    };
    let mut max = S::ZERO;
    for (s, d) in src.iter().zip(dst) {
        max = max.max(distance(s, d));
    }
    let rms = if max == S::ZERO || !max.is_finite() {
        max
    } else {
        let mut sum = CompensatedSum::new();
        for (s, d) in src.iter().zip(dst) {
            sum.add((distance(s, d) / max).sq());
        }
        max * (sum.value() / count::<S>(n)).sqrt()
    };
    Ok(Residuals { rms, max, count: n })
}
