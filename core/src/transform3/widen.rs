//! The 10 lossless widenings of the 3D hierarchy (`From`): every transform of a class is a
//! transform of each more general class. Only the representation changes (a rotation and scale
//! become a matrix; a matrix becomes a normalised projective matrix), so the results agree
//! with the originals to rounding.

use crate::linalg::Matrix3;
use crate::math::Real;
use crate::rotation::Rotation3;
use crate::transform3::{Affine3, Projective3, Rigid3, Similarity3, Transform3, Translation3};

impl<S: Real> From<Translation3<S>> for Rigid3<S> {
    #[inline]
    fn from(t: Translation3<S>) -> Self {
        Self::new(Rotation3::identity(), t.vector)
    }
}

impl<S: Real> From<Translation3<S>> for Similarity3<S> {
    #[inline]
    fn from(t: Translation3<S>) -> Self {
        Self::new_unchecked(S::ONE, Rotation3::identity(), t.vector)
    }
}

impl<S: Real> From<Translation3<S>> for Affine3<S> {
    #[inline]
    fn from(t: Translation3<S>) -> Self {
        Self::new_unchecked(Matrix3::identity(), t.vector)
    }
}

impl<S: Real> From<Translation3<S>> for Projective3<S> {
    #[inline]
    fn from(t: Translation3<S>) -> Self {
        Self::from_matrix_normalizing(&t.matrix())
    }
}

impl<S: Real> From<Rigid3<S>> for Similarity3<S> {
    #[inline]
    fn from(r: Rigid3<S>) -> Self {
        Self::new_unchecked(S::ONE, r.rotation, r.translation)
    }
}

impl<S: Real> From<Rigid3<S>> for Affine3<S> {
    #[inline]
    fn from(r: Rigid3<S>) -> Self {
        Self::new_unchecked(*r.rotation.matrix(), r.translation)
    }
}

impl<S: Real> From<Rigid3<S>> for Projective3<S> {
    #[inline]
    fn from(r: Rigid3<S>) -> Self {
        Self::from_matrix_normalizing(&r.matrix())
    }
}

impl<S: Real> From<Similarity3<S>> for Affine3<S> {
    #[inline]
    fn from(s: Similarity3<S>) -> Self {
        Self::new_unchecked(s.linear(), *s.translation())
    }
}

impl<S: Real> From<Similarity3<S>> for Projective3<S> {
    #[inline]
    fn from(s: Similarity3<S>) -> Self {
        Self::from_matrix_normalizing(&s.matrix())
    }
}

impl<S: Real> From<Affine3<S>> for Projective3<S> {
    #[inline]
    fn from(a: Affine3<S>) -> Self {
        Self::from_matrix_normalizing(&a.matrix())
    }
}
