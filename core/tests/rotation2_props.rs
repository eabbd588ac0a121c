//! Rotation2 properties for f32 and f64: angle round trips (atan2 over the whole circle),
//! composition adds angles, the exact inverse, orthonormal matrices and `try_from_matrix`,
//! overflow- and underflow-safe normalisation, subnormal inputs (F32-5), plus a 1e5-rotation
//! sweep against f64 references.

use crate::support_xform2;

use nalgebra::{Matrix2, Vector2};
use obscura_core::{Error, Real, Rotation2};
use proptest::prelude::*;
use std::f64::consts::PI;
use support_xform2::{eps, s};

/// θ wrapped to (−π, π].
fn wrap(theta: f64) -> f64 {
    let t = theta.rem_euclid(2.0 * PI);
    if t > PI { t - 2.0 * PI } else { t }
}

/// Angular distance on the circle.
fn angle_diff(a: f64, b: f64) -> f64 {
    wrap(a - b).abs()
}

fn round_trip<S: Real>(theta: f64) -> Result<(), TestCaseError> {
    let t = s::<S>(theta);
    let r = Rotation2::from_angle(t);
    let exact = t.to_f64();
    // (cos, sin) against the host's f64 functions on the same binary angle (≤ 1 ulp each).
    prop_assert!((r.cos().to_f64() - exact.cos()).abs() <= 2.0 * eps::<S>());
    prop_assert!((r.sin().to_f64() - exact.sin()).abs() <= 2.0 * eps::<S>());
    // angle() ∈ [−π, π] names the same rotation: compared through cos/sin, no wrapping.
    let a = r.angle().to_f64();
    prop_assert!(a.abs() <= PI + eps::<S>());
    prop_assert!((a.cos() - r.cos().to_f64()).abs() <= 4.0 * eps::<S>());
    prop_assert!((a.sin() - r.sin().to_f64()).abs() <= 4.0 * eps::<S>());
    let n = r.cos().to_f64().hypot(r.sin().to_f64());
    prop_assert!((n - 1.0).abs() <= 2.0 * eps::<S>());
    Ok(())
}

fn composition<S: Real>(a: f64, b: f64) -> Result<(), TestCaseError> {
    let (ra, rb) = (
        Rotation2::from_angle(s::<S>(a)),
        Rotation2::from_angle(s::<S>(b)),
    );
    let sum = s::<S>(a).to_f64() + s::<S>(b).to_f64();
    let ab = ra * rb;
    prop_assert!((ab.cos().to_f64() - sum.cos()).abs() <= 8.0 * eps::<S>());
    prop_assert!((ab.sin().to_f64() - sum.sin()).abs() <= 8.0 * eps::<S>());
    prop_assert_eq!(ra * rb, ra.compose(&rb));
    // Commutative in 2D.
    prop_assert!(
        angle_diff((ra * rb).angle().to_f64(), (rb * ra).angle().to_f64()) <= 4.0 * eps::<S>()
    );
    // The inverse is the exact conjugate, and r·r⁻¹ = I to rounding.
    let inv = ra.inverse();
    prop_assert!(inv.cos().to_bits_u64() == ra.cos().to_bits_u64());
    prop_assert!(inv.sin().to_bits_u64() == (-ra.sin()).to_bits_u64());
    prop_assert!((ra * inv).angle().to_f64().abs() <= 4.0 * eps::<S>());
    Ok(())
}

fn matrices<S: Real>(theta: f64, v: (f64, f64)) -> Result<(), TestCaseError> {
    let r = Rotation2::from_angle(s::<S>(theta));
    let m = r.matrix();
    let m64 = m.map(|x| x.to_f64());
    prop_assert!((m64.transpose() * m64 - Matrix2::identity()).abs().max() <= 4.0 * eps::<S>());
    prop_assert!((m64.determinant() - 1.0).abs() <= 4.0 * eps::<S>());
    let back = Rotation2::try_from_matrix(&m, s::<S>(8.0) * S::EPSILON).unwrap();
    prop_assert!(angle_diff(back.angle().to_f64(), r.angle().to_f64()) <= 4.0 * eps::<S>());
    // rotate == matrix · v; norms preserved; inverse_rotate undoes it.
    let x = Vector2::new(s::<S>(v.0), s::<S>(v.1));
    let y = r.rotate(&x);
    let y_m = m * x;
    prop_assert!((y - y_m).map(|c| c.to_f64()).abs().max() <= 2.0 * eps::<S>());
    let nx = v.0.hypot(v.1);
    prop_assert!(
        (y.map(|c| c.to_f64()).norm() - x.map(|c| c.to_f64()).norm()).abs()
            <= 4.0 * eps::<S>() * nx.max(1.0)
    );
    let z = r.inverse_rotate(&y);
    prop_assert!((z - x).map(|c| c.to_f64()).abs().max() <= 4.0 * eps::<S>() * nx.max(1.0));
    // Reflections and scaled matrices are not rotations.
    let reflection = m * Matrix2::new(S::ONE, S::ZERO, S::ZERO, -S::ONE);
    prop_assert_eq!(
        Rotation2::try_from_matrix(&reflection, s::<S>(0.1)),
        Err(Error::NotARotation)
    );
    let scaled = m * s::<S>(1.01);
    prop_assert_eq!(
        Rotation2::try_from_matrix(&scaled, s::<S>(1e-3)),
        Err(Error::NotARotation)
    );
    // With a loose tolerance the nearest rotation (the polar factor) is returned.
    let near = Rotation2::try_from_matrix(&scaled, s::<S>(0.1)).unwrap();
    prop_assert!(angle_diff(near.angle().to_f64(), r.angle().to_f64()) <= 8.0 * eps::<S>());
    Ok(())
}

fn scale_invariance<S: Real>(c: f64, sn: f64, k: f64) -> Result<(), TestCaseError> {
    prop_assume!(c.hypot(sn) > 1e-3);
    let base = Rotation2::try_from_cos_sin(s::<S>(c), s::<S>(sn)).unwrap();
    let kk = s::<S>(k);
    let scaled = Rotation2::try_from_cos_sin(s::<S>(c) * kk, s::<S>(sn) * kk).unwrap();
    // Scaling by a power of two is exact, so the result is bit-identical.
    prop_assert_eq!(base, scaled);
    let reference = s::<S>(sn).to_f64().atan2(s::<S>(c).to_f64());
    prop_assert!(angle_diff(base.angle().to_f64(), reference) <= 4.0 * eps::<S>() * PI);
    Ok(())
}

macro_rules! suite {
    ($name:ident, $s:ty) => {
        mod $name {
            use super::*;
            type S = $s;
            proptest! {
                #![proptest_config(ProptestConfig::with_cases(256))]
                #[test]
                fn angle_round_trips(theta in -100.0f64..100.0) {
                    round_trip::<S>(theta)?;
                }
                #[test]
                fn composition_adds_angles(a in -4.0f64..4.0, b in -4.0f64..4.0) {
                    composition::<S>(a, b)?;
                }
                #[test]
                fn matrices_are_rotations(theta in -4.0f64..4.0, v in (-10.0f64..10.0, -10.0f64..10.0)) {
                    matrices::<S>(theta, v)?;
                }
                #[test]
                fn cos_sin_is_scale_invariant(c in -1.0f64..1.0, sn in -1.0f64..1.0, e in -100i32..100) {
                    scale_invariance::<S>(c, sn, 2f64.powi(e))?;
                }
            }
        }
    };
}

suite!(f32_suite, f32);
suite!(f64_suite, f64);

fn edge_cases<S: Real>() {
    assert_eq!(
        Rotation2::try_from_cos_sin(S::ZERO, S::ZERO),
        Err(Error::ZeroVector)
    );
    assert_eq!(
        Rotation2::try_from_cos_sin(S::INFINITY, S::ONE),
        Err(Error::NotFinite)
    );
    assert_eq!(
        Rotation2::try_from_cos_sin(S::ONE, S::NAN),
        Err(Error::NotFinite)
    );
    assert_eq!(
        Rotation2::try_from_angle(S::INFINITY),
        Err(Error::NotFinite)
    );
    assert_eq!(
        Rotation2::try_from_matrix(&Matrix2::identity(), -S::ONE),
        Err(Error::InvalidParameter)
    );
    assert_eq!(
        Rotation2::try_from_matrix(&Matrix2::from_element(S::NAN), S::ONE),
        Err(Error::NotFinite)
    );
    assert_eq!(
        Rotation2::try_from_matrix(&Matrix2::zeros(), S::ONE),
        Err(Error::NotARotation)
    );
    // Subnormal components (F32-5): no NaN, no inf, a unit result.
    let tiny = S::MIN_POSITIVE * S::EPSILON;
    for (c, sn) in [
        (tiny, S::ZERO),
        (tiny, tiny),
        (-tiny * s(3.0), tiny * s(4.0)),
        (S::MAX, S::MAX),
    ] {
        let r = Rotation2::try_from_cos_sin(c, sn).unwrap();
        let n = r.cos().to_f64().hypot(r.sin().to_f64());
        assert!((n - 1.0).abs() <= 2.0 * eps::<S>(), "{c} {sn}: {r:?}");
    }
    // Exact quadrants.
    assert_eq!(
        Rotation2::try_from_cos_sin(S::ZERO, s(5.0))
            .unwrap()
            .angle(),
        S::FRAC_PI_2
    );
    assert_eq!(
        Rotation2::try_from_cos_sin(s(-2.0), S::ZERO)
            .unwrap()
            .angle(),
        S::PI
    );
    // Renormalising after many compositions.
    let step = Rotation2::from_angle(s::<S>(0.001));
    let mut r = Rotation2::identity();
    for _ in 0..20_000 {
        r = r * step;
    }
    let r = r.renormalize();
    assert!((r.cos().to_f64().hypot(r.sin().to_f64()) - 1.0).abs() <= 2.0 * eps::<S>());
    assert!(angle_diff(r.angle().to_f64(), 20.0) <= 2e4 * 4.0 * eps::<S>());
    assert_eq!(Rotation2::<S>::default(), Rotation2::identity());
}

#[test]
fn edge_cases_f32() {
    edge_cases::<f32>();
}

#[test]
fn edge_cases_f64() {
    edge_cases::<f64>();
}

/// 1e5 random rotations in f32 against the f64 reference of the same binary angle θ ∈ [−π, π]:
/// cos/sin within 1 ε absolute, the angle round trip within 4 ε·π.
#[test]
fn sweep_1e5_f32_against_f64() {
    let mut rng = obscura_core::random::SplitMix64::new(0x005e_ed2d);
    let (mut worst_cs, mut worst_angle) = (0.0_f64, 0.0_f64);
    for _ in 0..100_000 {
        let theta = rng.uniform(-PI, PI) as f32;
        let r = Rotation2::from_angle(theta);
        let t = f64::from(theta);
        worst_cs = worst_cs
            .max((f64::from(r.cos()) - t.cos()).abs())
            .max((f64::from(r.sin()) - t.sin()).abs());
        worst_angle = worst_angle.max(angle_diff(f64::from(r.angle()), t));
    }
    assert!(worst_cs <= f64::from(f32::EPSILON), "cos/sin {worst_cs:e}");
    assert!(
        worst_angle <= 4.0 * f64::from(f32::EPSILON) * PI,
        "angle {worst_angle:e}"
    );
}
