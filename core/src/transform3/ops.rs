//! `Mul` for every ordered pair of 3D transform classes (25 impls, generated): the product
//! widens both operands to the more general class (the [`crate::TransformClass::join`]) and
//! composes, `a * b` applying `b` first. Also `transform * Point3` for the affine classes and
//! `transform * Homog3` for all five.

use core::ops::Mul;

use crate::homog::Homog3;
use crate::linalg::Point3;
use crate::math::Real;
use crate::transform3::{Affine3, Projective3, Rigid3, Similarity3, Transform3, Translation3};

/// `impl Mul<$rhs> for $lhs { type Output = $out }` by widening both to `$out`.
macro_rules! mul_pairs {
    ($($lhs:ident * $rhs:ident => $out:ident;)*) => {$(
        impl<S: Real> Mul<$rhs<S>> for $lhs<S> {
            type Output = $out<S>;
            #[doc = concat!("`", stringify!($lhs), " ∘ ", stringify!($rhs), "` as a `",
                stringify!($out), "` (apply the right operand first).")]
            #[inline]
            fn mul(self, rhs: $rhs<S>) -> $out<S> {
                Transform3::compose(&<$out<S>>::from(self), &<$out<S>>::from(rhs))
            }
        }
    )*};
}

mul_pairs! {
    Translation3 * Translation3 => Translation3;
    Translation3 * Rigid3 => Rigid3;
    Translation3 * Similarity3 => Similarity3;
    Translation3 * Affine3 => Affine3;
    Translation3 * Projective3 => Projective3;
    Rigid3 * Translation3 => Rigid3;
    Rigid3 * Rigid3 => Rigid3;
    Rigid3 * Similarity3 => Similarity3;
    Rigid3 * Affine3 => Affine3;
    Rigid3 * Projective3 => Projective3;
    Similarity3 * Translation3 => Similarity3;
    Similarity3 * Rigid3 => Similarity3;
    Similarity3 * Similarity3 => Similarity3;
    Similarity3 * Affine3 => Affine3;
    Similarity3 * Projective3 => Projective3;
    Affine3 * Translation3 => Affine3;
    Affine3 * Rigid3 => Affine3;
    Affine3 * Similarity3 => Affine3;
    Affine3 * Affine3 => Affine3;
    Affine3 * Projective3 => Projective3;
    Projective3 * Translation3 => Projective3;
    Projective3 * Rigid3 => Projective3;
    Projective3 * Similarity3 => Projective3;
    Projective3 * Affine3 => Projective3;
    Projective3 * Projective3 => Projective3;
}

/// `transform * point` for the classes that map every point to a point.
macro_rules! mul_point {
    ($($t:ident),*) => {$(
        impl<S: Real> Mul<Point3<S>> for $t<S> {
            type Output = Point3<S>;
            /// The image of the point (`transform_point`).
            #[inline]
            fn mul(self, rhs: Point3<S>) -> Point3<S> {
                self.transform_point(&rhs)
            }
        }
    )*};
}

mul_point!(Translation3, Rigid3, Similarity3, Affine3);

/// `transform * homogeneous point` for every class.
macro_rules! mul_homog {
    ($($t:ident),*) => {$(
        impl<S: Real> Mul<Homog3<S>> for $t<S> {
            type Output = Homog3<S>;
            /// The image of the homogeneous point ([`Transform3::apply_homog`]).
            #[inline]
            fn mul(self, rhs: Homog3<S>) -> Homog3<S> {
                self.apply_homog(&rhs)
            }
        }
    )*};
}

mul_homog!(Translation3, Rigid3, Similarity3, Affine3, Projective3);
