//! `a * b` for all 25 ordered pairs of classes: `a ∘ b` (apply `b` first) in the more general
//! of the two classes ([`crate::TransformClass::join`]), computed by widening both operands and
//! composing with [`Transform2::compose`].
//!
//! ```
//! use obscura_core::{Rigid2, Rotation2, Similarity2, Transform2, Translation2};
//! use obscura_core::linalg::{Point2, Vector2};
//! let t = Translation2::new(1.0_f64, 0.0);
//! let s = Similarity2::try_new(2.0, Rotation2::identity(), Vector2::zeros()).unwrap();
//! let ts: Similarity2<f64> = t * s; // scale first, then translate
//! assert_eq!(ts.transform_point(&Point2::new(1.0, 1.0)), Point2::new(3.0, 2.0));
//! let r: Rigid2<f64> = t * Rigid2::identity();
//! assert_eq!(r.translation, Vector2::new(1.0, 0.0));
//! ```

use core::ops::Mul;

use crate::math::Real;
use crate::transform2::{Affine2, Homography2, Rigid2, Similarity2, Transform2, Translation2};

/// `impl Mul<Rhs> for Lhs { type Output = Out }` by widening both sides to `Out`.
macro_rules! compose_widened {
    ($($lhs:ident * $rhs:ident => $out:ident;)*) => {$(
        impl<S: Real> Mul<$rhs<S>> for $lhs<S> {
            type Output = $out<S>;
            #[doc = concat!("`", stringify!($lhs), " ∘ ", stringify!($rhs), "` as a [`", stringify!($out), "`].")]
            #[inline]
            fn mul(self, rhs: $rhs<S>) -> $out<S> {
                Transform2::compose(&<$out<S>>::from(self), &<$out<S>>::from(rhs))
            }
        }
    )*};
}

compose_widened! {
    Translation2 * Translation2 => Translation2;
    Translation2 * Rigid2 => Rigid2;
    Translation2 * Similarity2 => Similarity2;
    Translation2 * Affine2 => Affine2;
    Translation2 * Homography2 => Homography2;
    Rigid2 * Translation2 => Rigid2;
    Rigid2 * Rigid2 => Rigid2;
    Rigid2 * Similarity2 => Similarity2;
    Rigid2 * Affine2 => Affine2;
    Rigid2 * Homography2 => Homography2;
    Similarity2 * Translation2 => Similarity2;
    Similarity2 * Rigid2 => Similarity2;
    Similarity2 * Similarity2 => Similarity2;
    Similarity2 * Affine2 => Affine2;
    Similarity2 * Homography2 => Homography2;
    Affine2 * Translation2 => Affine2;
    Affine2 * Rigid2 => Affine2;
    Affine2 * Similarity2 => Affine2;
    Affine2 * Affine2 => Affine2;
    Affine2 * Homography2 => Homography2;
    Homography2 * Translation2 => Homography2;
    Homography2 * Rigid2 => Homography2;
    Homography2 * Similarity2 => Homography2;
    Homography2 * Affine2 => Homography2;
    Homography2 * Homography2 => Homography2;
}
