//! Lossless widenings: `From` for each of the 10 (narrower → wider) pairs of classes.
//!
//! A widening represents the same map in the more general class: the parameters are copied
//! (Translation → Rigid → Similarity) or multiplied by exact factors (sR for Similarity →
//! Affine, one rounding per entry), and the widening to [`Homography2`] divides by the
//! Frobenius norm (one rounding per entry; the map is the same up to scale). No widening can
//! fail: every narrower class satisfies the invariants of every wider one — with one limit of
//! the representation: a map whose matrix entries span more than the exponent range of `S`
//! (f32 A = 1e-30·I with t = (1e30, 0)) has entries that underflow in the unit-norm form of
//! [`Homography2`], which is then numerically singular (its `try_inverse` reports
//! [`crate::Error::Singular`]).
//!
//! ```
//! use obscura_core::{Affine2, Homography2, Rigid2, Rotation2, Transform2, Translation2};
//! use obscura_core::linalg::{Point2, Vector2};
//! let r = Rigid2::new(Rotation2::from_angle(0.4_f64), Vector2::new(1.0, 2.0));
//! let h = Homography2::from(r);
//! let p = Point2::new(0.5, -1.0);
//! let (a, b) = (r.transform_point(&p), h.try_apply_point(&p).unwrap());
//! assert!((a - b).norm() < 1e-14);
//! let a = Affine2::from(Translation2::new(3.0_f32, 4.0));
//! assert_eq!(a.translation(), Vector2::new(3.0, 4.0));
//! ```

use crate::math::Real;
use crate::rotation::Rotation2;
use crate::transform2::{
    Affine2, Homography2, Rigid2, Similarity2, Transform2, Translation2, affine_matrix,
};

impl<S: Real> From<Translation2<S>> for Rigid2<S> {
    /// (I, t).
    #[inline]
    fn from(t: Translation2<S>) -> Self {
        Rigid2::new(Rotation2::identity(), t.vector)
    }
}

impl<S: Real> From<Translation2<S>> for Similarity2<S> {
    /// (1, I, t).
    #[inline]
    fn from(t: Translation2<S>) -> Self {
        Similarity2::new_unchecked(S::ONE, Rotation2::identity(), t.vector)
    }
}

impl<S: Real> From<Translation2<S>> for Affine2<S> {
    /// (I, t).
    #[inline]
    fn from(t: Translation2<S>) -> Self {
        Affine2::new_unchecked(crate::linalg::Matrix2::identity(), t.vector)
    }
}

impl<S: Real> From<Translation2<S>> for Homography2<S> {
    /// [[1, 0, tx], [0, 1, ty], [0, 0, 1]], normalised.
    #[inline]
    fn from(t: Translation2<S>) -> Self {
        Homography2::from_matrix_unchecked(&t.matrix())
    }
}

impl<S: Real> From<Rigid2<S>> for Similarity2<S> {
    /// (1, R, t).
    #[inline]
    fn from(r: Rigid2<S>) -> Self {
        Similarity2::new_unchecked(S::ONE, r.rotation, r.translation)
    }
}

impl<S: Real> From<Rigid2<S>> for Affine2<S> {
    /// (R, t): rcond₁(R) = 1, far above the invertibility threshold.
    #[inline]
    fn from(r: Rigid2<S>) -> Self {
        Affine2::new_unchecked(r.rotation.matrix(), r.translation)
    }
}

impl<S: Real> From<Rigid2<S>> for Homography2<S> {
    /// [[R, t], [0, 0, 1]], normalised.
    #[inline]
    fn from(r: Rigid2<S>) -> Self {
        Homography2::from_matrix_unchecked(&r.matrix())
    }
}

impl<S: Real> From<Similarity2<S>> for Affine2<S> {
    /// (sR, t): rcond₁(sR) = 1.
    #[inline]
    fn from(s: Similarity2<S>) -> Self {
        Affine2::new_unchecked(s.rotation().matrix() * s.scale(), s.translation())
    }
}

impl<S: Real> From<Similarity2<S>> for Homography2<S> {
    /// [[sR, t], [0, 0, 1]], normalised.
    #[inline]
    fn from(s: Similarity2<S>) -> Self {
        Homography2::from_matrix_unchecked(&s.matrix())
    }
}

impl<S: Real> From<Affine2<S>> for Homography2<S> {
    /// [[A, t], [0, 0, 1]], normalised (negated if det A < 0, the canonical sign).
    #[inline]
    fn from(a: Affine2<S>) -> Self {
        Homography2::from_matrix_unchecked(&affine_matrix(&a.linear(), &a.translation()))
    }
}
