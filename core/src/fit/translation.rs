//! [`translation2`]: the least-squares translation.

use crate::error::{Error, Result};
use crate::fit::points::{check_pairs, count};
use crate::fit::{Fit2, residuals};
use crate::linalg::{Point2, Vector2};
use crate::math::Real;
use crate::math::compensated::CompensatedSum;
use crate::transform2::Translation2;

/// The translation t minimising Σ‖srcᵢ + t − dstᵢ‖²: t = mean(dstᵢ − srcᵢ) (compensated sums).
/// One correspondence determines it exactly; no configuration is degenerate.
///
/// # Errors
/// [`Error::LengthMismatch`], [`Error::TooFewPoints`] (none), [`Error::NotFinite`] (a
/// non-finite coordinate, or a difference that overflows).
///
/// ```
/// use obscura_core::fit::translation2;
/// use obscura_core::linalg::Point2;
/// let src = [Point2::new(0.0_f32, 0.0), Point2::new(1.0, 1.0)];
/// let dst = [Point2::new(2.0, 3.0), Point2::new(3.0, 4.0)];
/// let fit = translation2(&src, &dst).unwrap();
/// assert_eq!((fit.transform.vector.x, fit.transform.vector.y), (2.0, 3.0));
/// ```
pub fn translation2<S: Real>(
    src: &[Point2<S>],
    dst: &[Point2<S>],
) -> Result<Fit2<S, Translation2<S>>> {
    let n = check_pairs(src, dst, 1)?;
    let (mut sx, mut sy) = (CompensatedSum::new(), CompensatedSum::new());
    for (s, d) in src.iter().zip(dst) {
        sx.add(d.x - s.x);
        sy.add(d.y - s.y);
    }
    let n = count::<S>(n);
    let t = Vector2::new(sx.value() / n, sy.value() / n);
    if !(t.x.is_finite() && t.y.is_finite()) {
        return Err(Error::NotFinite);
    }
    let transform = Translation2::from_vector(t);
    Ok(Fit2 {
        transform,
        residuals: residuals(&transform, src, dst)?,
    })
}
