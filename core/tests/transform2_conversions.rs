//! `Mul` for all 25 ordered pairs, the 10 widenings and the 10 narrowings, and `try_compose`,
//! for f32 and f64.

use crate::support_xform2;

use nalgebra::{Matrix2, Matrix3, Vector2};
use obscura_core::transform2::TryNarrow;
use obscura_core::{
    Affine2, Error, Homography2, Real, Rigid2, Rotation2, Similarity2, Transform2, TransformClass,
    Translation2,
};
use proptest::prelude::*;
use support_xform2::*;

/// `a * b` is the matrix product, in the class `join(A, B)`.
fn product<S: Real, A: Sample<S>, B: Sample<S>, O: Transform2<S>>(
    u: &[f64; 8],
    v: &[f64; 8],
    mul: fn(A, B) -> O,
) -> Result<(), TestCaseError> {
    let o = mul(A::sample(u), B::sample(v));
    prop_assert_eq!(O::CLASS, A::CLASS.join(B::CLASS));
    let want = A::sample_matrix(u) * B::sample_matrix(v);
    prop_assert!(map_distance(&m64(&o.matrix()), &want) <= tol::<S>(256.0, 1.0));
    Ok(())
}

/// The 25 ordered pairs.
macro_rules! pairs {
    ($u:ident, $v:ident; $($a:ident * $b:ident => $o:ident),* $(,)?) => {
        $( product::<S, $a<S>, $b<S>, $o<S>>(&$u, &$v, |a, b| a * b)?; )*
    };
}

fn all_pairs<S: Real>(u: [f64; 8], v: [f64; 8]) -> Result<(), TestCaseError> {
    pairs! { u, v;
        Translation2 * Translation2 => Translation2, Translation2 * Rigid2 => Rigid2,
        Translation2 * Similarity2 => Similarity2, Translation2 * Affine2 => Affine2,
        Translation2 * Homography2 => Homography2,
        Rigid2 * Translation2 => Rigid2, Rigid2 * Rigid2 => Rigid2,
        Rigid2 * Similarity2 => Similarity2, Rigid2 * Affine2 => Affine2,
        Rigid2 * Homography2 => Homography2,
        Similarity2 * Translation2 => Similarity2, Similarity2 * Rigid2 => Similarity2,
        Similarity2 * Similarity2 => Similarity2, Similarity2 * Affine2 => Affine2,
        Similarity2 * Homography2 => Homography2,
        Affine2 * Translation2 => Affine2, Affine2 * Rigid2 => Affine2,
        Affine2 * Similarity2 => Affine2, Affine2 * Affine2 => Affine2,
        Affine2 * Homography2 => Homography2,
        Homography2 * Translation2 => Homography2, Homography2 * Rigid2 => Homography2,
        Homography2 * Similarity2 => Homography2, Homography2 * Affine2 => Homography2,
        Homography2 * Homography2 => Homography2,
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    #[test]
    fn mul_is_the_matrix_product_in_the_joined_class_f32(u in params(), v in params()) {
        all_pairs::<f32>(u, v)?;
    }
    #[test]
    fn mul_is_the_matrix_product_in_the_joined_class_f64(u in params(), v in params()) {
        all_pairs::<f64>(u, v)?;
    }
}

/// Widening a member of N to W and narrowing back gives the same map; `N::CLASS < W::CLASS`.
fn round_trip<S: Real, N: Sample<S>, W: Transform2<S> + From<N> + TryNarrow<S, N>>(
    u: &[f64; 8],
) -> Result<(), TestCaseError> {
    let n = N::sample(u);
    let w = W::from(n);
    let back: N = w
        .try_narrow(s::<S>(64.0) * S::EPSILON)
        .map_err(|e| TestCaseError::fail(format!("{:?} → {:?}: {e:?}", W::CLASS, N::CLASS)))?;
    prop_assert!(N::CLASS < W::CLASS);
    prop_assert!(map_distance(&m64(&back.matrix()), &m64(&n.matrix())) <= tol::<S>(64.0, 1.0));
    Ok(())
}

/// A generic member of W (the sampled draw, which has no special structure) is not in N.
fn rejects<S: Real, N: Transform2<S>, W: Sample<S> + TryNarrow<S, N>>(
    u: &[f64; 8],
) -> Result<(), TestCaseError> {
    // A draw whose dropped part happens to be tiny is a member of N: require a margin, measured
    // as the distance of W's matrix (scaled to m₂₂ = 1) from the class N specifically.
    let w = W::sample(u);
    let m = W::sample_matrix(u);
    prop_assume!(m[(2, 2)].abs() > 0.1);
    let m = m / m[(2, 2)];
    let a = Matrix2::new(m[(0, 0)], m[(0, 1)], m[(1, 0)], m[(1, 1)]);
    let perspective = m[(2, 0)].abs() + m[(2, 1)].abs();
    let non_conformal = (a[(0, 0)] - a[(1, 1)]).abs() + (a[(0, 1)] + a[(1, 0)]).abs();
    let non_unit_scale = (a.determinant().abs().sqrt() - 1.0).abs();
    let non_identity = (a - Matrix2::identity()).abs().max();
    let distance = match N::CLASS {
        TransformClass::Affine => perspective,
        TransformClass::Similarity => perspective + non_conformal,
        TransformClass::Rigid => perspective + non_conformal + non_unit_scale,
        TransformClass::Translation => perspective + non_identity,
        TransformClass::Projective => 0.0,
    };
    prop_assume!(distance > 1e-2);
    let narrowed: Result<N, Error> = w.try_narrow(s(1e-4));
    prop_assert!(narrowed.is_err());
    Ok(())
}

macro_rules! narrowings {
    ($name:ident, $s:ty) => {
        mod $name {
            use super::*;
            type S = $s;
            proptest! {
                #![proptest_config(ProptestConfig::with_cases(64))]
                #[test]
                fn widen_then_narrow_is_the_identity(u in params()) {
                    round_trip::<S, Translation2<S>, Rigid2<S>>(&u)?;
                    round_trip::<S, Translation2<S>, Similarity2<S>>(&u)?;
                    round_trip::<S, Translation2<S>, Affine2<S>>(&u)?;
                    round_trip::<S, Translation2<S>, Homography2<S>>(&u)?;
                    round_trip::<S, Rigid2<S>, Similarity2<S>>(&u)?;
                    round_trip::<S, Rigid2<S>, Affine2<S>>(&u)?;
                    round_trip::<S, Rigid2<S>, Homography2<S>>(&u)?;
                    round_trip::<S, Similarity2<S>, Affine2<S>>(&u)?;
                    round_trip::<S, Similarity2<S>, Homography2<S>>(&u)?;
                    round_trip::<S, Affine2<S>, Homography2<S>>(&u)?;
                }
                #[test]
                fn generic_members_do_not_narrow(u in params()) {
                    rejects::<S, Translation2<S>, Rigid2<S>>(&u)?;
                    rejects::<S, Rigid2<S>, Similarity2<S>>(&u)?;
                    rejects::<S, Similarity2<S>, Affine2<S>>(&u)?;
                    rejects::<S, Affine2<S>, Homography2<S>>(&u)?;
                    rejects::<S, Translation2<S>, Homography2<S>>(&u)?;
                }
            }
        }
    };
}

narrowings!(narrow_f32, f32);
narrowings!(narrow_f64, f64);

fn special_cases<S: Real>() {
    // The dropped part exactly at the tolerance is accepted, beyond it is not.
    let sim = Similarity2::<S>::try_new(s(1.25), Rotation2::from_angle(s(0.5)), Vector2::zeros())
        .unwrap();
    assert!(TryNarrow::<S, Rigid2<S>>::try_narrow(&sim, s(0.25)).is_ok());
    assert_eq!(
        TryNarrow::<S, Rigid2<S>>::try_narrow(&sim, s(0.125)),
        Err(Error::NotRepresentable)
    );
    assert_eq!(
        TryNarrow::<S, Rigid2<S>>::try_narrow(&sim, s(-1.0)),
        Err(Error::InvalidParameter)
    );
    assert_eq!(
        TryNarrow::<S, Rigid2<S>>::try_narrow(&sim, S::NAN),
        Err(Error::InvalidParameter)
    );
    // h22 = 0 is not affine at any tolerance (the origin maps to infinity).
    let h = Homography2::<S>::try_from_matrix(&Matrix3::new(
        S::ONE,
        S::ZERO,
        S::ZERO,
        S::ZERO,
        S::ONE,
        S::ONE,
        S::ONE,
        S::ONE,
        S::ZERO,
    ))
    .unwrap();
    assert_eq!(
        TryNarrow::<S, Affine2<S>>::try_narrow(&h, s(1e3)),
        Err(Error::NotRepresentable)
    );
    // An affine map with a reflection is not a similarity.
    let refl = Affine2::<S>::try_new(
        Matrix2::new(S::ONE, S::ZERO, S::ZERO, -S::ONE),
        Vector2::zeros(),
    )
    .unwrap();
    assert_eq!(
        TryNarrow::<S, Similarity2<S>>::try_narrow(&refl, s(0.5)),
        Err(Error::NotRepresentable)
    );
    // Affine(sR) narrows to the exact similarity, then to nothing narrower.
    let a = Affine2::from(sim);
    let back: Similarity2<S> = a.try_narrow(s::<S>(8.0) * S::EPSILON).unwrap();
    assert!((back.scale() - s(1.25)).abs() <= s::<S>(4.0) * S::EPSILON);
    assert!((back.rotation().angle() - s(0.5)).abs() <= s::<S>(8.0) * S::EPSILON);
    assert!(TryNarrow::<S, Translation2<S>>::try_narrow(&a, s(1e-3)).is_err());
}

#[test]
fn narrowing_special_cases() {
    special_cases::<f32>();
    special_cases::<f64>();
}

fn try_compose_checks<S: Real>() {
    // Similarity: a scale product outside the range where s and 1/s are finite.
    let big = Similarity2::<S>::try_new(
        S::MAX.sqrt() * s(4.0),
        Rotation2::identity(),
        Vector2::zeros(),
    )
    .unwrap();
    assert_eq!(big.try_compose(&big).err(), Some(Error::NotFinite));
    let tiny = Similarity2::<S>::try_new(
        S::MAX.sqrt().recip() / s(4.0),
        Rotation2::identity(),
        Vector2::zeros(),
    )
    .unwrap();
    assert_eq!(tiny.try_compose(&tiny).err(), Some(Error::NotFinite));
    // Affine: two regular maps whose product is too ill-conditioned.
    let d = s::<S>(2.0).powf(s(f64::from(S::MANTISSA_DIGITS) * 0.4));
    let a =
        Affine2::<S>::try_new(Matrix2::new(d, S::ZERO, S::ZERO, S::ONE), Vector2::zeros()).unwrap();
    assert_eq!(a.try_compose(&a).err(), Some(Error::IllConditioned));
    assert!(a.try_compose(&a.try_inverse().unwrap()).is_ok());
    // Translation and rigid: finite products are always valid.
    let t = Translation2::<S>::new(s(1.0), s(2.0));
    assert_eq!(
        t.try_compose(&t).map(|x| x.vector),
        Ok(Vector2::new(s(2.0), s(4.0)))
    );
    let huge = Translation2::<S>::new(S::MAX, S::ZERO);
    assert_eq!(huge.try_compose(&huge).err(), Some(Error::NotFinite));
    // Homography: a regular product is Ok and equals compose.
    let h = Homography2::<S>::from(Rigid2::new(
        Rotation2::from_angle(s(0.2)),
        Vector2::new(s(1.0), S::ZERO),
    ));
    assert_eq!(
        h.try_compose(&h).map(|x| x.matrix()),
        Ok(h.compose(&h).matrix())
    );
}

#[test]
fn try_compose_validates_products() {
    try_compose_checks::<f32>();
    try_compose_checks::<f64>();
}

#[test]
fn class_order_matches_generality() {
    assert_eq!(
        TransformClass::Rigid.join(TransformClass::Similarity),
        TransformClass::Similarity
    );
    assert_eq!(
        TransformClass::Affine.join(TransformClass::Translation),
        TransformClass::Affine
    );
}
