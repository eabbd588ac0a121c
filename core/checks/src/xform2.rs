//! Shared checks: group `xform2` (see the module docs of [`crate`]).
//!
//! Rotation2 accuracy and edge cases (ROT, 2D), the rigid inverse far from the origin (XFORM-1,
//! 2D part), ill-conditioned and singular affine maps and similarity scales (XFORM-2), and the
//! scale-invariant homography inverse (XFORM-3). References come from
//! `calib-data/references/homog/homog_refs.py` ([`data`]) or are exact by construction (stated
//! beside each check).

// Generated tables: kept as the script writes them; exact references may equal named
// constants such as π/4 by value.
#[rustfmt::skip]
#[allow(clippy::approx_constant)]
pub mod data;

use crate::{Checker, eps, tol};
use obscura_core::error::Error;
use obscura_core::linalg::{Matrix2, Matrix3, Point2, RCOND_FACTOR, Vector2, max_abs};
use obscura_core::math::{Real, c};
use obscura_core::rotation::Rotation2;
use obscura_core::transform2::{
    Affine2, Homography2, Rigid2, Similarity2, Transform2, Translation2, TryNarrow,
};

/// Runs every check of this group.
pub fn run<S: Real>(ck: &mut Checker<'_>) {
    rotation::<S>(ck);
    rigid_far::<S>(ck);
    affine_conditioning::<S>(ck);
    similarity_scale::<S>(ck);
    homography_inverse::<S>(ck);
    narrowing::<S>(ck);
}

fn m3<S: Real>(e: &[f64; 9]) -> Matrix3<S> {
    Matrix3::from_row_slice(&e.map(c::<S>))
}

fn max_diff<S: Real>(a: &Matrix3<S>, reference: &[f64; 9]) -> f64 {
    let mut worst = 0.0_f64;
    for i in 0..3 {
        for j in 0..3 {
            worst = worst.max((a[(i, j)].to_f64() - reference[3 * i + j]).abs());
        }
    }
    worst
}

fn rotation<S: Real>(ck: &mut Checker<'_>) {
    let f64_type = S::MANTISSA_DIGITS > 24;
    let angles = if f64_type {
        &data::ANGLE_COS_SIN_F64
    } else {
        &data::ANGLE_COS_SIN_F32
    };
    // |cos|, |sin| ≤ 1: an absolute error of 1 ε is ≤ 2 ulp of any result ≥ 1/2 and the
    // bound for the small ones (libm is ≤ 1 ulp; the reference is the exact value).
    let mut worst = 0.0_f64;
    for &[theta, cos, sin] in angles {
        let r = Rotation2::<S>::from_angle(S::from_f64(theta));
        worst = worst
            .max((r.cos().to_f64() - cos).abs())
            .max((r.sin().to_f64() - sin).abs());
    }
    ck.le("ROT2 from_angle vs mpmath (abs)", worst, eps::<S>());
    let pairs = if f64_type {
        &data::COS_SIN_ATAN2_F64
    } else {
        &data::COS_SIN_ATAN2_F32
    };
    let mut worst = 0.0_f64;
    let mut all_ok = true;
    for &[cs, sn, angle] in pairs {
        match Rotation2::try_from_cos_sin(S::from_f64(cs), S::from_f64(sn)) {
            Ok(r) => worst = worst.max((r.angle().to_f64() - angle).abs() / angle.abs()),
            Err(_) => all_ok = false,
        }
    }
    ck.holds("ROT2 try_from_cos_sin accepts the atan2 pairs", all_ok);
    // atan2 of a normalised pair: ≤ 1 ulp from the normalisation plus ≤ 1 ulp from atan2.
    ck.le("ROT2 angle vs mpmath atan2 (rel)", worst, 4.0 * eps::<S>());

    let r = Rotation2::<S>::from_angle(c::<S>(0.7));
    ck.holds(
        "ROT2 inverse is the exact transpose",
        r.inverse().matrix() == r.matrix().transpose(),
    );
    // Overflow-safe normalisation (HOMO-4 style): (3e20, 4e20) in f32 squares to ∞ naively;
    // the smallest subnormals (3·2⁻¹⁴⁹, 4·2⁻¹⁴⁹) square to 0. Both normalise to (0.6, 0.8).
    let tiny = S::MIN_POSITIVE * S::EPSILON;
    let mut worst = 0.0_f64;
    for (x, y) in [
        (c::<S>(3e20), c::<S>(4e20)),
        (tiny * c::<S>(3.0), tiny * c::<S>(4.0)),
    ] {
        match Rotation2::try_from_cos_sin(x, y) {
            Ok(r) => {
                worst = worst
                    .max((r.cos().to_f64() - 0.6).abs())
                    .max((r.sin().to_f64() - 0.8).abs());
            }
            Err(_) => worst = f64::INFINITY,
        }
    }
    ck.le(
        "ROT2 try_from_cos_sin huge and subnormal",
        worst,
        2.0 * eps::<S>(),
    );
    ck.holds(
        "ROT2 (0, 0) is Err(ZeroVector)",
        Rotation2::try_from_cos_sin(S::ZERO, S::ZERO) == Err(Error::ZeroVector),
    );
    ck.holds(
        "ROT2 NaN is Err(NotFinite)",
        Rotation2::try_from_cos_sin(S::NAN, S::ONE) == Err(Error::NotFinite),
    );
    let reflection = Matrix2::new(S::ONE, S::ZERO, S::ZERO, -S::ONE);
    ck.holds(
        "ROT2 reflection is Err(NotARotation)",
        Rotation2::try_from_matrix(&reflection, c::<S>(1e-3)) == Err(Error::NotARotation),
    );
    let stretched = Matrix2::new(c::<S>(1.1), S::ZERO, S::ZERO, S::ONE);
    ck.holds(
        "ROT2 non-orthonormal is Err(NotARotation)",
        Rotation2::try_from_matrix(&stretched, c::<S>(1e-3)) == Err(Error::NotARotation),
    );
}

/// XFORM-1, 2D: R(0.3), t = (1e6, 2e6); the rotation of the inverse is bitwise Rᵀ and the round
/// trip of p = t + (0.5, 0.25) is within 2·ulp(max|t|) per coordinate.
fn rigid_far<S: Real>(ck: &mut Checker<'_>) {
    let t = Rigid2::new(
        Rotation2::from_angle(c::<S>(0.3)),
        Vector2::new(c::<S>(1e6), c::<S>(2e6)),
    );
    let inv = t.inverse();
    ck.holds(
        "XFORM-1 2D rigid inverse rotation is bitwise Rᵀ",
        inv.rotation.matrix() == t.rotation.matrix().transpose(),
    );
    let p = Point2::new(c::<S>(1e6 + 0.5), c::<S>(2e6 + 0.25));
    let back = inv.transform_point(&t.transform_point(&p));
    let err = (back.x - p.x).abs().max((back.y - p.y).abs()).to_f64();
    ck.le(
        "XFORM-1 2D rigid round trip (units of ulp(2e6))",
        err / c::<S>(2e6).ulp().to_f64(),
        2.0,
    );
}

/// 2⁻⁵⁰.
const DELTA_F64: f64 = 1.0 / 1_125_899_906_842_624.0;
/// 2⁻²¹.
const DELTA_F32: f64 = 1.0 / 2_097_152.0;

fn affine_conditioning<S: Real>(ck: &mut Checker<'_>) {
    // [[1, 1], [1, 1 + δ]] with δ = 2⁻⁵⁰ (f64; cond 4.3e15) or 2⁻²¹ (f32; 2⁻⁵⁰ rounds away).
    let f64_type = S::MANTISSA_DIGITS > 24;
    let delta = if f64_type { DELTA_F64 } else { DELTA_F32 };
    let reference = if f64_type {
        data::ILL_RCOND_F64
    } else {
        data::ILL_RCOND_F32
    };
    ck.le(
        "XFORM-2 exact rcond of the ill-conditioned A is below the threshold",
        reference,
        RCOND_FACTOR * eps::<S>(),
    );
    let ill = Matrix2::new(S::ONE, S::ONE, S::ONE, c::<S>(1.0 + delta));
    ck.holds(
        "XFORM-2 ill-conditioned affine is Err(IllConditioned)",
        Affine2::try_new(ill, Vector2::zeros()) == Err(Error::IllConditioned),
    );
    let singular = Matrix2::new(S::ONE, S::TWO, S::TWO, c::<S>(4.0));
    ck.holds(
        "XFORM-2 singular affine is Err(Singular)",
        Affine2::try_new(singular, Vector2::zeros()) == Err(Error::Singular),
    );
    let a = Matrix2::from_row_slice(&data::AFFINE_LINEAR.map(c::<S>));
    let t = Vector2::from_row_slice(&data::AFFINE_TRANSLATION.map(c::<S>));
    let worst = match Affine2::try_new(a, t).and_then(|x| x.try_inverse()) {
        Ok(inv) => {
            let (l, u) = (inv.linear(), inv.translation());
            let mut w = 0.0_f64;
            for i in 0..2 {
                for j in 0..2 {
                    let r = data::AFFINE_INVERSE_LINEAR[2 * i + j];
                    w = w.max((l[(i, j)].to_f64() - r).abs());
                }
                w = w.max((u[i].to_f64() - data::AFFINE_INVERSE_TRANSLATION[i]).abs());
            }
            w
        }
        Err(_) => f64::INFINITY,
    };
    // cond₁(A) ≈ 2.3 and |A⁻¹t| ≈ 2: a few ε of backward error become ≤ 8ε absolute.
    ck.le("XFORM-2 affine inverse vs exact", worst, 8.0 * eps::<S>());
}

fn similarity_scale<S: Real>(ck: &mut Checker<'_>) {
    let (r, t) = (Rotation2::<S>::identity(), Vector2::new(S::ONE, S::TWO));
    ck.holds(
        "XFORM-2 similarity s = 0 is Err(InvalidParameter)",
        Similarity2::try_new(S::ZERO, r, t) == Err(Error::InvalidParameter),
    );
    // Subnormal s whose reciprocal overflows: 1e-40 in f32, 1e-310 in f64.
    let subnormal = c::<S>(tol::<S>(1e-310, 1e-40));
    ck.holds(
        "XFORM-2 similarity with subnormal s (1/s = ∞) is Err",
        Similarity2::try_new(subnormal, r, t) == Err(Error::InvalidParameter),
    );
    // A tiny but normal s: 1e-30 in f32 (hard-cases), 1e-300 in f64; the inverse scale is finite
    // and the translation of the inverse, −t/s ≈ 2e30 (2e300), is exactly representable range.
    let small = c::<S>(tol::<S>(1e-300, 1e-30));
    let ok = Similarity2::try_new(small, r, t)
        .and_then(|s| s.try_inverse())
        .map(|inv| {
            let rel = (inv.scale() * small - S::ONE).abs().to_f64();
            rel <= 2.0 * eps::<S>() && inv.translation().x.is_finite()
        })
        .unwrap_or(false);
    ck.holds("XFORM-2 similarity s = 1e-30 (f32) is Ok and inverts", ok);
}

fn homography_inverse<S: Real>(ck: &mut Checker<'_>) {
    // 1e-14·I in f32 (det 1e-42, subnormal) and 1e-120·I in f64 (det underflows to 0).
    let k = c::<S>(tol::<S>(1e-120, 1e-14));
    let worst = match Homography2::try_from_matrix(&(Matrix3::identity() * k))
        .and_then(|h| h.try_inverse())
    {
        Ok(inv) => {
            let m = inv.matrix();
            let m = m / max_abs(&m);
            max_abs(&(m - Matrix3::identity())).to_f64()
        }
        Err(_) => f64::INFINITY,
    };
    ck.le("XFORM-3 inverse of tiny·I is ∝ I", worst, 4.0 * eps::<S>());
    let singular = m3::<S>(&[1.0, 2.0, 3.0, 2.0, 4.0, 6.0, 0.0, 0.0, 1.0]);
    ck.holds(
        "XFORM-3 singular homography is Err(Singular)",
        Homography2::try_from_matrix(&singular) == Err(Error::Singular),
    );
    let worst = match Homography2::try_from_matrix(&m3::<S>(&data::HOMOGRAPHY))
        .and_then(|h| h.try_inverse())
    {
        Ok(inv) => max_diff(&inv.matrix(), &data::HOMOGRAPHY_INVERSE_CANONICAL),
        Err(_) => f64::INFINITY,
    };
    // Entries of a unit-norm matrix; adjugate minors carry ≈ 2ε, normalisation ≈ 2ε more.
    ck.le(
        "XFORM-3 homography inverse vs exact",
        worst,
        8.0 * eps::<S>(),
    );
    // w = x + 1 vanishes at x = −1: that point goes to the line at infinity.
    let h = m3::<S>(&[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 0.0, 1.0]);
    let at_infinity = Homography2::try_from_matrix(&h)
        .map(|h| h.try_apply_point(&Point2::new(-S::ONE, c::<S>(5.0))) == Err(Error::AtInfinity))
        .unwrap_or(false);
    ck.holds(
        "XFORM-3 point onto the line at infinity is Err(AtInfinity)",
        at_infinity,
    );
    // A regular pixel homography (the HOMOG-1 board: mm → px near (3900, 2950)) has
    // det(H/max|hᵢⱼ|) ≈ 1e-12 and must still be accepted (units-invariant test).
    let board = m3::<S>(&crate::homog_fit::data::BOARD_H_TRUE);
    ck.holds(
        "XFORM-3 pixel-unit homography is regular",
        Homography2::try_from_matrix(&board).is_ok(),
    );
}

fn narrowing<S: Real>(ck: &mut Checker<'_>) {
    let t = Translation2::new(c::<S>(3.0), c::<S>(-1.0));
    let a = Affine2::try_new(
        Matrix2::new(c::<S>(1.5), c::<S>(-0.25), c::<S>(0.5), S::TWO),
        Vector2::new(S::ONE, S::TWO),
    );
    let ok = a.is_ok_and(|a| {
        let h = Homography2::from(a);
        let back: obscura_core::Result<Affine2<S>> = h.try_narrow(c::<S>(16.0) * S::EPSILON);
        back.is_ok_and(|b| {
            max_abs(&(b.linear() - a.linear())).to_f64() <= 8.0 * eps::<S>()
                && max_abs(&(b.translation() - a.translation())).to_f64() <= 8.0 * eps::<S>()
        })
    });
    ck.holds("XFORM narrow Homography(affine) back to Affine2", ok);
    let rigid: obscura_core::Result<Rigid2<S>> =
        TryNarrow::<S, Rigid2<S>>::try_narrow(&Similarity2::from(t), S::EPSILON);
    ck.holds(
        "XFORM narrow Similarity(translation) to Rigid2 exactly",
        rigid == Ok(Rigid2::from(t)),
    );
    let scaled = Similarity2::try_new(S::TWO, Rotation2::identity(), Vector2::zeros());
    let not = scaled.map(|s| TryNarrow::<S, Rigid2<S>>::try_narrow(&s, c::<S>(0.5)));
    ck.holds(
        "XFORM narrow s = 2 to Rigid2 is Err(NotRepresentable)",
        not == Ok(Err(Error::NotRepresentable)),
    );
}
