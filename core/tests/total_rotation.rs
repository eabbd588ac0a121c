//! Totality of `rotation`: every constructor, conversion, group operation, interpolation and
//! Jacobian of `Rotation2`, `Rotation3` and `UnitQuaternion`, for adversarial inputs (huge,
//! tiny, subnormal and non-finite rotation vectors; singular, nearly singular, reflected,
//! graded and non-finite matrices; quaternions of any norm), in f32 and f64.
//!
//! Contract: fallible operations return only their documented errors; every value built by a
//! checked constructor (or by `exp` of a finite vector, or by `exp`/`from_angle` as documented)
//! is a rotation — finite, orthonormal to a few ε (unit norm for quaternions, cos² + sin² = 1
//! for `Rotation2`) — and so is everything derived from it (compose, inverse, renormalize,
//! slerp/nlerp for finite t, conversions); derived scalars (angles in [0, π] or [−π, π], logs
//! with |log| ≤ π, unit axes, Jacobians) are finite. Operations with a documented precondition
//! (`Rotation3::from_matrix_unchecked`, `UnitQuaternion::new_unchecked`) are run on arbitrary
//! data and only required not to panic, plus what their docs promise (`UnitQuaternion::angle`,
//! `UnitQuaternion::log`, `UnitQuaternion::axis_angle` finite for any finite q with
//! ‖q‖ ∈ [0.5, 2]). The iterative `Rotation3::try_nearest_rotation` runs under the wall-clock
//! guard.
//!
//! Entry points (properties in parentheses):
//!
//! - `Rotation2` (`rotation2_all`): `Rotation2::identity`, `Rotation2::default`,
//!   `Rotation2::from_angle`, `Rotation2::try_from_angle`, `Rotation2::try_from_cos_sin`,
//!   `Rotation2::try_from_matrix`, `Rotation2::cos`, `Rotation2::sin`, `Rotation2::angle`,
//!   `Rotation2::matrix`, `Rotation2::inverse`, `Rotation2::compose`, `Rotation2::rotate`,
//!   `Rotation2::inverse_rotate`, `Rotation2::renormalize`, `Rotation2::mul` (rotation,
//!   vector and point).
//! - `Rotation3` (`rotation3_exp_log`, `rotation3_matrices`, `rotation3_jacobians`,
//!   `rotation_arcs`): `Rotation3::identity`, `Rotation3::default`,
//!   `Rotation3::from_matrix_unchecked`, `Rotation3::matrix`, `Rotation3::inverse`,
//!   `Rotation3::compose`, `Rotation3::rotate`, `Rotation3::inverse_rotate`,
//!   `Rotation3::angle`, `Rotation3::angle_to`, `Rotation3::to_quaternion`,
//!   `Rotation3::from_quaternion`, `Rotation3::is_finite`, `Rotation3::mul`,
//!   `Rotation3::from` (quaternion → rotation, rotation → matrix, rotation → `Rigid3`),
//!   `Rotation3::exp`, `Rotation3::try_exp`, `Rotation3::log`, `Rotation3::from_axis_angle`,
//!   `Rotation3::axis_angle`, `Rotation3::try_from_matrix`,
//!   `Rotation3::try_from_matrix_default`, `Rotation3::try_nearest_rotation`,
//!   `Rotation3::orthonormality_defect`, `Rotation3::renormalize`, `Rotation3::try_from`,
//!   `Rotation3::right_jacobian`, `Rotation3::try_right_jacobian_inverse`,
//!   `Rotation3::exp_jacobian`, `Rotation3::exp_with_jacobian`,
//!   `Rotation3::rotation_between`.
//! - `UnitQuaternion` (`quaternion_all`, `quaternion_interpolation`, `rotation_arcs`):
//!   `UnitQuaternion::identity`, `UnitQuaternion::default`, `UnitQuaternion::try_new`,
//!   `UnitQuaternion::new_unchecked`, `UnitQuaternion::w`, `UnitQuaternion::x`,
//!   `UnitQuaternion::y`, `UnitQuaternion::z`, `UnitQuaternion::vector`,
//!   `UnitQuaternion::to_array`, `UnitQuaternion::norm`, `UnitQuaternion::dot`,
//!   `UnitQuaternion::conjugate`, `UnitQuaternion::inverse`, `UnitQuaternion::compose`,
//!   `UnitQuaternion::renormalize`, `UnitQuaternion::rotate`, `UnitQuaternion::angle`,
//!   `UnitQuaternion::angle_to`, `UnitQuaternion::canonical`, `UnitQuaternion::is_finite`,
//!   `UnitQuaternion::try_from_unit`, `UnitQuaternion::neg`, `UnitQuaternion::mul`,
//!   `UnitQuaternion::from_rotation`, `UnitQuaternion::to_rotation`, `UnitQuaternion::exp`,
//!   `UnitQuaternion::try_exp`, `UnitQuaternion::log`, `UnitQuaternion::from_axis_angle`,
//!   `UnitQuaternion::axis_angle`, `UnitQuaternion::from`, `UnitQuaternion::slerp`,
//!   `UnitQuaternion::nlerp`, `UnitQuaternion::from_rotation_arc`.
//! - free functions (`rotation_scalars`): `coefficients::sinc`, `coefficients::versine_sq`,
//!   `coefficients::sine_defect`, `coefficients::jr_inv_coef`, `coefficients::half_cot_half`,
//!   `orthonormal::default_orthonormal_tol`, `orthonormal::orthonormality_defect`.

use crate::support_total;

use obscura_core::linalg::{Matrix2, Matrix3, Point2, Point3, Vector2, Vector3, Vector4, norm};
use obscura_core::math::c;
use obscura_core::rotation::coefficients::{
    SERIES_MAX_ANGLE, half_cot_half, jr_inv_coef, sinc, sine_defect, versine_sq,
};
use obscura_core::rotation::{default_orthonormal_tol, orthonormality_defect};
use obscura_core::{Error, Real, Rigid3, Rotation2, Rotation3, UnitQuaternion};
use proptest::prelude::*;
use support_total::*;

/// Orthonormality a fresh or derived rotation keeps (the type docs: ≤ ≈ 17ε for a fresh
/// rotation, ≤ 8ε after `renormalize`, ≈ 1ε per product): 64ε covers a few products.
fn rot_tol<S: Real>() -> f64 {
    64.0 * eps::<S>()
}

#[track_caller]
fn valid_rotation2<S: Adv>(what: &str, r: &Rotation2<S>) {
    finite(what, [r.cos(), r.sin()]);
    let n = (r.cos().to_f64().powi(2) + r.sin().to_f64().powi(2) - 1.0).abs();
    assert!(n <= 16.0 * eps::<S>(), "{what}: |cos² + sin² − 1| = {n:e}");
}

#[track_caller]
fn valid_rotation3<S: Adv>(what: &str, r: &Rotation3<S>) {
    finite_m(what, r.matrix());
    let d = orthonormality_defect(r.matrix()).to_f64();
    assert!(d <= rot_tol::<S>(), "{what}: orthonormality defect {d:e}");
    let det = obscura_core::linalg::det3(&r.matrix().map(|x| x.to_f64()));
    assert!(det > 0.5, "{what}: det {det}");
}

#[track_caller]
fn valid_quaternion<S: Adv>(what: &str, q: &UnitQuaternion<S>) {
    finite(what, q.to_array());
    let n = q.norm().to_f64();
    assert!((n - 1.0).abs() <= 16.0 * eps::<S>(), "{what}: ‖q‖ = {n}");
}

fn rotation2_all<S: Adv>(angle: S, cs: [S; 2], m: Matrix2<S>, tol: S, v: Vector2<S>) {
    let id = Rotation2::<S>::identity();
    assert_eq!(Rotation2::<S>::default(), id);
    let a = Rotation2::from_angle(angle);
    if angle.is_finite() {
        valid_rotation2("from_angle", &a);
    }
    let r = Rotation2::try_from_angle(angle);
    allowed("try_from_angle", &r, &[Error::NotFinite]);
    assert_eq!(r.is_ok(), angle.is_finite());
    let r = Rotation2::try_from_cos_sin(cs[0], cs[1]);
    allowed(
        "try_from_cos_sin",
        &r,
        &[Error::NotFinite, Error::ZeroVector],
    );
    let mut valid = vec![id];
    if angle.is_finite() {
        valid.push(a);
    }
    if let Ok(b) = r {
        valid_rotation2("try_from_cos_sin", &b);
        valid.push(b);
    }
    let r = Rotation2::try_from_matrix(&m, tol);
    allowed(
        "try_from_matrix",
        &r,
        &[
            Error::NotFinite,
            Error::InvalidParameter,
            Error::NotARotation,
        ],
    );
    if let Ok(b) = r {
        valid_rotation2("try_from_matrix", &b);
        valid.push(b);
    }
    let moderate = all_finite([v.x, v.y]) && max_abs64(&[v.x, v.y]) < 0.5 * S::MAX.to_f64();
    for x in &valid {
        let ang = x.angle();
        assert!(ang.is_finite() && ang.abs() <= S::PI, "angle {ang:?}");
        finite_m("matrix", &x.matrix());
        valid_rotation2("inverse", &x.inverse());
        valid_rotation2("renormalize", &x.renormalize());
        for y in &valid {
            valid_rotation2("compose", &x.compose(y));
            valid_rotation2("mul", &(*x * *y));
        }
        let (rv, iv) = (x.rotate(&v), x.inverse_rotate(&v));
        let (mv, mp) = (*x * v, *x * Point2::from(v));
        if moderate {
            finite("rotate", [rv.x, rv.y, iv.x, iv.y, mv.x, mv.y, mp.x, mp.y]);
        }
    }
    // Arbitrary (cos, sin) pairs are unreachable through the public constructors; renormalize
    // of non-finite values (from_angle of ∞) must still not panic.
    let _ = Rotation2::from_angle(S::INFINITY).renormalize();
}

fn rotation3_exp_log<S: Adv>(r: Vector3<S>, axis: Vector3<S>, angle: S, p: Vector3<S>) {
    let e = Rotation3::exp(&r);
    let t = Rotation3::try_exp(&r);
    allowed("try_exp", &t, &[Error::NotFinite]);
    let finite_r = all_finite([r.x, r.y, r.z]);
    assert_eq!(t.is_ok(), finite_r);
    let mut valid = vec![Rotation3::<S>::identity(), Rotation3::default()];
    if finite_r {
        valid_rotation3("exp", &e);
        valid.push(e);
    }
    let fa = Rotation3::from_axis_angle(&axis, angle);
    allowed(
        "from_axis_angle",
        &fa,
        &[Error::ZeroVector, Error::NotFinite],
    );
    if let Ok(x) = fa {
        valid_rotation3("from_axis_angle", &x);
        valid.push(x);
    }
    let fq = UnitQuaternion::from_axis_angle(&axis, angle);
    allowed(
        "quaternion from_axis_angle",
        &fq,
        &[Error::ZeroVector, Error::NotFinite],
    );
    assert_eq!(fq.is_ok(), fa.is_ok());
    if let Ok(q) = fq {
        valid_quaternion("quaternion from_axis_angle", &q);
        valid.push(Rotation3::from_quaternion(&q));
    }
    rotation3_derived(&valid, p);
}

fn rotation3_derived<S: Adv>(valid: &[Rotation3<S>], p: Vector3<S>) {
    let moderate =
        all_finite([p.x, p.y, p.z]) && max_abs64(&[p.x, p.y, p.z]) < 0.25 * S::MAX.to_f64();
    for x in valid {
        let ang = x.angle();
        assert!(
            ang.is_finite() && ang >= S::ZERO && ang <= S::PI,
            "angle {ang:?}"
        );
        let l = x.log();
        finite("log", [l.x, l.y, l.z]);
        assert!(
            norm(&l).to_f64() <= S::PI.to_f64() * (1.0 + 8.0 * eps::<S>()),
            "|log| > π"
        );
        valid_rotation3("exp(log)", &Rotation3::exp(&l));
        let (ax, an) = x.axis_angle();
        finite("axis_angle", [ax.x, ax.y, ax.z, an]);
        assert!((norm(&ax).to_f64() - 1.0).abs() <= 8.0 * eps::<S>());
        let q = x.to_quaternion();
        valid_quaternion("to_quaternion", &q);
        assert!(q.w() >= S::ZERO);
        assert_eq!(UnitQuaternion::from(*x), q);
        valid_rotation3("inverse", &x.inverse());
        valid_rotation3("renormalize", &x.renormalize());
        assert!(x.is_finite());
        let _ = Matrix3::from(*x);
        let rig = Rigid3::from(*x);
        valid_rotation3("rigid from rotation", &rig.rotation);
        let d = x.orthonormality_defect();
        assert!(d.is_finite() && d.to_f64() <= rot_tol::<S>());
        for y in valid {
            valid_rotation3("compose", &x.compose(y));
            valid_rotation3("mul", &(*x * *y));
            let at = x.angle_to(y);
            assert!(at.is_finite() && at >= S::ZERO && at <= S::PI);
        }
        let (a, b, cc) = (x.rotate(&p), x.inverse_rotate(&p), *x * p);
        let pp = *x * Point3::from(p);
        if moderate {
            finite(
                "rotate",
                [
                    a.x, a.y, a.z, b.x, b.y, b.z, cc.x, cc.y, cc.z, pp.x, pp.y, pp.z,
                ],
            );
        }
    }
}

fn rotation3_matrices<S: Adv + Send>(m: Matrix3<S>, tol: S) {
    let errs = [
        Error::NotFinite,
        Error::NotARotation,
        Error::Singular,
        Error::IllConditioned,
        Error::NotConverged,
    ];
    let r = guarded("try_from_matrix", move || {
        Rotation3::try_from_matrix(&m, tol)
    });
    allowed("try_from_matrix", &r, &errs);
    let mut valid = Vec::new();
    if let Ok(x) = r {
        valid_rotation3("try_from_matrix", &x);
        valid.push(x);
    }
    let r = guarded("try_from_matrix_default", move || {
        Rotation3::try_from_matrix_default(&m)
    });
    allowed("try_from_matrix_default", &r, &errs);
    assert_eq!(Rotation3::try_from(m), r);
    let r = guarded("try_nearest_rotation", move || {
        Rotation3::try_nearest_rotation(&m)
    });
    allowed("try_nearest_rotation", &r, &errs);
    if let Ok(x) = r {
        valid_rotation3("try_nearest_rotation", &x);
        valid.push(x);
    }
    // The unchecked wrapper of arbitrary data: no panic anywhere (its precondition is void).
    let u = Rotation3::from_matrix_unchecked(m);
    let _ = (
        u.angle(),
        u.log(),
        u.axis_angle(),
        u.to_quaternion(),
        u.renormalize(),
    );
    let _ = (
        u.orthonormality_defect(),
        u.is_finite(),
        u.inverse(),
        u.compose(&u),
    );
    let _ = orthonormality_defect(&m);
    rotation3_derived(&valid, Vector3::new(S::ONE, S::TWO, -S::ONE));
}

fn rotation3_jacobians<S: Adv>(r: Vector3<S>, p: Vector3<S>) {
    let finite_r = all_finite([r.x, r.y, r.z]);
    let j = Rotation3::right_jacobian(&r);
    if finite_r {
        finite_m("right_jacobian", &j);
    }
    let ji = Rotation3::try_right_jacobian_inverse(&r);
    allowed(
        "try_right_jacobian_inverse",
        &ji,
        &[Error::NotFinite, Error::OutsideValidRegion],
    );
    if let Ok(m) = ji {
        finite_m("try_right_jacobian_inverse", &m);
    }
    if !finite_r {
        assert_eq!(ji, Err(Error::NotFinite));
    } else if norm(&r).to_f64() < 6.0 {
        assert!(ji.is_ok(), "J_r⁻¹ rejected at θ = {}", norm(&r));
    }
    let (rot, rp, jr) = Rotation3::exp_with_jacobian(&r, &p);
    let je = Rotation3::exp_jacobian(&r, &p);
    let moderate =
        all_finite([p.x, p.y, p.z]) && max_abs64(&[p.x, p.y, p.z]) < 1e-3 * S::MAX.to_f64();
    if finite_r {
        valid_rotation3("exp_with_jacobian", &rot);
        if moderate {
            finite("exp_with_jacobian point", [rp.x, rp.y, rp.z]);
            finite_m("exp_with_jacobian J", &jr);
            finite_m("exp_jacobian", &je);
        }
    }
}

fn quaternion_all<S: Adv>(a: [S; 4], r: Vector3<S>, tol: S, v: Vector3<S>) {
    let id = UnitQuaternion::<S>::identity();
    assert_eq!(UnitQuaternion::<S>::default(), id);
    let mut valid = vec![id];
    let t = UnitQuaternion::try_new(a[0], a[1], a[2], a[3]);
    allowed("try_new", &t, &[Error::NotFinite, Error::ZeroVector]);
    if let Ok(q) = t {
        valid_quaternion("try_new", &q);
        valid.push(q);
    }
    let t = UnitQuaternion::try_from_unit(a[0], a[1], a[2], a[3], tol);
    allowed(
        "try_from_unit",
        &t,
        &[Error::NotFinite, Error::InvalidParameter],
    );
    let e = UnitQuaternion::exp(&r);
    let te = UnitQuaternion::try_exp(&r);
    allowed("try_exp", &te, &[Error::NotFinite]);
    if all_finite([r.x, r.y, r.z]) {
        valid_quaternion("exp", &e);
        valid.push(e);
        assert!(te.is_ok());
    }
    // new_unchecked: the scale-invariant accessors are finite for finite q with ‖q‖ ∈ [½, 2].
    let raw = UnitQuaternion::new_unchecked(a[0], a[1], a[2], a[3]);
    let n = norm(&Vector4::new(a[0], a[1], a[2], a[3])).to_f64();
    let (ang, lg, (ax, an)) = (raw.angle(), raw.log(), raw.axis_angle());
    if all_finite(a) && (0.5..=2.0).contains(&n) {
        assert!(ang.is_finite() && lg.iter().all(|x| x.is_finite()));
        finite("axis_angle", [ax.x, ax.y, ax.z, an]);
    }
    let _ = (
        raw.renormalize(),
        raw.canonical(),
        raw.compose(&raw),
        raw.rotate(&v),
        -raw,
    );
    let _ = (
        raw.to_rotation(),
        raw.dot(&raw),
        raw.is_finite(),
        raw.vector(),
        raw.norm(),
    );
    let moderate =
        all_finite([v.x, v.y, v.z]) && max_abs64(&[v.x, v.y, v.z]) < 0.1 * S::MAX.to_f64();
    for q in &valid {
        let _ = (q.w(), q.x(), q.y(), q.z(), q.vector(), q.to_array());
        valid_quaternion("conjugate", &q.conjugate());
        valid_quaternion("inverse", &q.inverse());
        valid_quaternion("renormalize", &q.renormalize());
        valid_quaternion("canonical", &q.canonical());
        valid_quaternion("neg", &-*q);
        assert!(q.is_finite());
        let ang = q.angle();
        assert!(ang.is_finite() && ang >= S::ZERO && ang <= S::PI);
        let l = q.log();
        finite("log", [l.x, l.y, l.z]);
        let (ax, an) = q.axis_angle();
        finite("axis_angle", [ax.x, ax.y, ax.z, an]);
        valid_rotation3("to_rotation", &q.to_rotation());
        valid_rotation3("from", &Rotation3::from(*q));
        valid_quaternion(
            "from_rotation",
            &UnitQuaternion::from_rotation(&q.to_rotation()),
        );
        for p in &valid {
            valid_quaternion("compose", &q.compose(p));
            valid_quaternion("mul", &(*q * *p));
            let at = q.angle_to(p);
            assert!(at.is_finite() && at >= S::ZERO && at <= S::PI);
            assert!(q.dot(p).is_finite());
        }
        let (a, b) = (q.rotate(&v), *q * v);
        let pp = *q * Point3::from(v);
        if moderate {
            finite("rotate", [a.x, a.y, a.z, b.x, b.y, b.z, pp.x, pp.y, pp.z]);
        }
    }
}

fn quaternion_interpolation<S: Adv>(ra: Vector3<S>, rb: Vector3<S>, t: S) {
    let qa = UnitQuaternion::try_exp(&ra).unwrap_or_default();
    let qb = UnitQuaternion::try_exp(&rb).unwrap_or_default();
    for (a, b) in [(qa, qb), (qa, -qa), (qa, qa), (qb, qa)] {
        let s = a.slerp(&b, t);
        let n = a.nlerp(&b, t);
        if t.is_finite() {
            valid_quaternion("slerp", &s);
            valid_quaternion("nlerp", &n);
        }
    }
}

fn rotation_arcs<S: Adv>(a: Vector3<S>, b: Vector3<S>) {
    let q = UnitQuaternion::from_rotation_arc(&a, &b);
    allowed(
        "from_rotation_arc",
        &q,
        &[Error::ZeroVector, Error::NotFinite],
    );
    if let Ok(q) = q {
        valid_quaternion("from_rotation_arc", &q);
    }
    let r = Rotation3::rotation_between(&a, &b);
    allowed(
        "rotation_between",
        &r,
        &[Error::ZeroVector, Error::NotFinite],
    );
    assert_eq!(r.is_ok(), q.is_ok());
    if let Ok(r) = r {
        valid_rotation3("rotation_between", &r);
    }
}

fn rotation_scalars<S: Adv>(theta: S) {
    let (s, v) = (sinc(theta), versine_sq(theta));
    if theta.is_finite() {
        assert!(
            s.is_finite() && s.abs() <= S::ONE,
            "sinc({theta:?}) = {s:?}"
        );
        assert!(
            v.is_finite() && v >= S::ZERO && v <= S::HALF * (S::ONE + c::<S>(8.0) * S::EPSILON)
        );
    } else {
        let _ = (s, v);
    }
    let (cd, jd) = (sine_defect(theta), jr_inv_coef(theta));
    if theta.abs() <= c::<S>(SERIES_MAX_ANGLE) {
        assert!(cd.is_finite() && jd.is_finite());
    }
    let h = half_cot_half(theta);
    if theta.abs() < c::<S>(core::f64::consts::TAU - 3e-3) {
        assert!(h.is_finite(), "half_cot_half({theta:?}) = {h:?}");
    }
    let tol = default_orthonormal_tol::<S>();
    assert!(tol > S::ZERO && tol.is_finite());
}

/// Rotation vectors: adversarial, near θ = π, tiny, or huge.
fn rvec<S: Adv>() -> BoxedStrategy<Vector3<S>> {
    let near_pi = (vec3::<S>(), S::range(-1e-3, 1e-3)).prop_map(|(v, d)| {
        let n = norm(&v);
        if n > S::ZERO && n.is_finite() {
            v * ((S::PI + d) / n)
        } else {
            v
        }
    });
    prop_oneof![3 => vec3::<S>(), 1 => near_pi].boxed()
}

/// Matrices: the adversarial ones of `mat3`, and perturbed, scaled or reflected rotations.
fn rot_matrix<S: Adv>() -> BoxedStrategy<Matrix3<S>> {
    let perturbed =
        (vec3::<S>(), mat3::<S>(), S::pow2(), any::<bool>()).prop_map(|(r, n, k, flip)| {
            let base = *Rotation3::try_exp(&r).unwrap_or_default().matrix();
            let noise = n.map(|x| if x.is_finite() { x } else { S::ZERO }) * (k * c::<S>(1e-3));
            let m = base + noise;
            if flip { -m } else { m }
        });
    let scaled = (vec3::<S>(), S::adv())
        .prop_map(|(r, s)| *Rotation3::try_exp(&r).unwrap_or_default().matrix() * s);
    prop_oneof![2 => mat3::<S>(), 2 => perturbed, 1 => scaled].boxed()
}

macro_rules! suite {
    ($m:ident, $s:ty) => {
        mod $m {
            use super::*;
            type S = $s;
            proptest! {
                #![proptest_config(config())]

                #[test]
                fn rotation2_all_prop(
                    angle in scalar::<S>(), cs in array::<S, 2>(), m in mat2::<S>(), tol in scalar::<S>(),
                    v in vec2::<S>(),
                ) {
                    rotation2_all::<S>(angle, cs, m, tol, v);
                }

                #[test]
                fn rotation3_exp_log_prop(r in rvec::<S>(), axis in vec3::<S>(), angle in scalar::<S>(), p in vec3::<S>()) {
                    rotation3_exp_log::<S>(r, axis, angle, p);
                }

                #[test]
                fn rotation3_matrices_prop(m in rot_matrix::<S>(), tol in scalar::<S>()) {
                    rotation3_matrices::<S>(m, tol);
                }

                #[test]
                fn rotation3_jacobians_prop(r in rvec::<S>(), p in vec3::<S>()) {
                    rotation3_jacobians::<S>(r, p);
                }

                #[test]
                fn quaternion_all_prop(a in array::<S, 4>(), r in rvec::<S>(), tol in scalar::<S>(), v in vec3::<S>()) {
                    quaternion_all::<S>(a, r, tol, v);
                }

                #[test]
                fn quaternion_interpolation_prop(ra in rvec::<S>(), rb in rvec::<S>(), t in scalar::<S>()) {
                    quaternion_interpolation::<S>(ra, rb, t);
                }

                #[test]
                fn rotation_arcs_prop(a in vec3::<S>(), b in vec3::<S>(), anti in any::<bool>()) {
                    let b = if anti { -a } else { b };
                    rotation_arcs::<S>(a, b);
                }

                #[test]
                fn rotation_scalars_prop(theta in scalar::<S>()) {
                    rotation_scalars::<S>(theta);
                }
            }
        }
    };
}

suite!(f32_suite, f32);
suite!(f64_suite, f64);
