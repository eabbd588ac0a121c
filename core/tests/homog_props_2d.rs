//! Property suite for the 2D homogeneous primitives ([`Homog2`], [`Line2`]), run for f32 and
//! f64: incidence, duality, exactness against a double-double reference, scale invariance
//! (bitwise, including huge and tiny powers of two), parallel and coincident cases, normal and
//! polar forms, distances against a naive f64 reference.

use crate::support_homog;

use obscura_core::linalg::Point2;
use obscura_core::{Error, Homog2, Line2, Real};
use proptest::prelude::*;
use proptest::test_runner::TestCaseResult;
use support_homog::*;

fn h2<S: Real>([x, y, w]: [f64; 3]) -> Homog2<S> {
    Homog2::new(s(x), s(y), s(w))
}

fn l2<S: Real>([a, b, c]: [f64; 3]) -> Line2<S> {
    Line2::new(s(a), s(b), s(c))
}

fn hp<S: Real>(p: &Homog2<S>) -> [f64; 3] {
    [f(p.coords.x), f(p.coords.y), f(p.coords.z)]
}

fn hl<S: Real>(l: &Line2<S>) -> [f64; 3] {
    [f(l.coords.x), f(l.coords.y), f(l.coords.z)]
}

/// The result of a cross-product operation against the exact cross product of the rounded
/// inputs: each component within 1.5 ulp plus ε²·(sum of the magnitudes of its products) (the
/// slack of the compensated 2×2 determinant); `Degenerate` only when every exact component is
/// within 4ε of its bound.
fn check_cross<S: Real>(u: [f64; 3], v: [f64; 3], got: Result<[f64; 3], Error>) -> TestCaseResult {
    let exact = cross(u, v);
    let bound = cross_bound(u, v);
    let e = eps::<S>();
    match got {
        Ok(r) => {
            for ((g, x), b) in r.iter().zip(exact).zip(bound) {
                let err = ((g - x.hi) - x.lo).abs();
                let limit = 1.5 * ulp::<S>(x.to_f64()) + e * e * b;
                prop_assert!(
                    err <= limit,
                    "component {g} vs exact {:e}: err {err:e} > {limit:e}",
                    x.to_f64()
                );
            }
        }
        Err(Error::Degenerate) => {
            for (x, b) in exact.iter().zip(bound) {
                prop_assert!(
                    x.abs() <= 4.0 * e * b * (1.0 + 1e-9),
                    "Degenerate but |{:e}| > 4eps·{b:e}",
                    x.to_f64()
                );
            }
        }
        Err(other) => prop_assert!(false, "unexpected {other:?}"),
    }
    Ok(())
}

fn join_matches_exact<S: Real>(p: [f64; 3], q: [f64; 3]) -> TestCaseResult {
    let (p, q) = (round::<S, 3>(p), round::<S, 3>(q));
    check_cross::<S>(p, q, h2::<S>(p).join(&h2(q)).map(|l| hl(&l)))
}

fn meet_matches_exact<S: Real>(l: [f64; 3], m: [f64; 3]) -> TestCaseResult {
    let (l, m) = (round::<S, 3>(l), round::<S, 3>(m));
    check_cross::<S>(l, m, l2::<S>(l).meet(&l2(m)).map(|p| hp(&p)))
}

/// The plain kernel is backward stable only: |error| ≤ ε·(|ab| + |cd|) per component.
fn meet_plain_stable<S: Real>(l: [f64; 3], m: [f64; 3]) -> TestCaseResult {
    let (l, m) = (round::<S, 3>(l), round::<S, 3>(m));
    let exact = cross(l, m);
    let bound = cross_bound(l, m);
    if let Ok(p) = l2::<S>(l).meet_plain(&l2(m)) {
        for ((g, x), b) in hp(&p).iter().zip(exact).zip(bound) {
            prop_assert!(((g - x.hi) - x.lo).abs() <= 1.01 * eps::<S>() * b);
        }
    }
    Ok(())
}

/// |l·p| ≤ 2ε‖l‖‖p‖ for the join of p, q (evaluated exactly), and `contains` agrees.
fn join_incidence<S: Real>(p: [f64; 3], q: [f64; 3]) -> TestCaseResult {
    let (p, q) = (round::<S, 3>(p), round::<S, 3>(q));
    prop_assume!(sine(&p, &q) > 1e-6);
    let l = h2::<S>(p)
        .join(&h2(q))
        .map_err(|e| TestCaseError::fail(format!("{e:?}")))?;
    let la = hl(&l);
    for x in [p, q] {
        let r = dot(&la, &x).abs();
        prop_assert!(
            r <= 2.0 * eps::<S>() * norm(&la) * norm(&x),
            "|l·p| = {r:e}"
        );
        prop_assert!(l.contains(&h2(x), s(4.0 * eps::<S>())));
    }
    Ok(())
}

/// The meet of l, m lies on both: |l·p| ≤ 2ε‖l‖‖p‖.
fn meet_incidence<S: Real>(l: [f64; 3], m: [f64; 3]) -> TestCaseResult {
    let (l, m) = (round::<S, 3>(l), round::<S, 3>(m));
    prop_assume!(sine(&l, &m) > 1e-6);
    let p = l2::<S>(l)
        .meet(&l2(m))
        .map_err(|e| TestCaseError::fail(format!("{e:?}")))?;
    let pa = hp(&p);
    for x in [l, m] {
        prop_assert!(dot(&x, &pa).abs() <= 2.0 * eps::<S>() * norm(&x) * norm(&pa));
        prop_assert!(l2::<S>(x).contains(&p, s(4.0 * eps::<S>())));
    }
    Ok(())
}

/// Join and meet are the same operation on the coordinate vectors (duality), bit for bit, and
/// report the same conditioning.
fn duality<S: Real>(u: [f64; 3], v: [f64; 3]) -> TestCaseResult {
    let join = h2::<S>(u).join_conditioned(&h2(v));
    let meet = l2::<S>(u).meet_conditioned(&l2(v));
    match (join, meet) {
        (Ok(j), Ok(m)) => {
            prop_assert_eq!(hl(&j.value), hp(&m.value));
            prop_assert_eq!(f(j.sine), f(m.sine));
            prop_assert!(j.sine >= S::ZERO && f(j.sine) <= 1.0 + 4.0 * eps::<S>());
        }
        (Err(a), Err(b)) => prop_assert_eq!(a, b),
        (j, m) => prop_assert!(false, "join {j:?} vs meet {m:?}"),
    }
    Ok(())
}

/// Scaling the inputs by powers of two scales the results by a power of two, exactly.
fn scale_invariance<S: Real>(u: [f64; 3], v: [f64; 3], ku: i32, kv: i32) -> TestCaseResult {
    let (su, sv) = (pow2(ku), pow2(kv));
    let us = u.map(|x| x * su);
    let vs = v.map(|x| x * sv);
    let pairs = [
        (
            l2::<S>(u).meet(&l2(v)).map(|p| hp(&p)),
            l2::<S>(us).meet(&l2(vs)).map(|p| hp(&p)),
        ),
        (
            l2::<S>(u).meet_plain(&l2(v)).map(|p| hp(&p)),
            l2::<S>(us).meet_plain(&l2(vs)).map(|p| hp(&p)),
        ),
        (
            h2::<S>(u).join(&h2(v)).map(|l| hl(&l)),
            h2::<S>(us).join(&h2(vs)).map(|l| hl(&l)),
        ),
    ];
    for (a, b) in pairs {
        match (a, b) {
            (Ok(a), Ok(b)) => prop_assert!(is_pow2_multiple(&a, &b), "{a:?} vs {b:?}"),
            (Err(a), Err(b)) => prop_assert_eq!(a, b),
            (a, b) => prop_assert!(false, "{a:?} vs {b:?}"),
        }
    }
    // Normalisation and distances do not change at all.
    let (a, b) = (l2::<S>(u).try_normalized(), l2::<S>(us).try_normalized());
    prop_assert_eq!(a.map(|l| hl(&l)), b.map(|l| hl(&l)));
    Ok(())
}

/// Parallel distinct lines meet at the common point at infinity, w == 0 exactly.
fn parallel_lines<S: Real>(a: i32, b: i32, c1: i32, c2: i32, lambda: f64) -> TestCaseResult {
    prop_assume!(a != 0 || b != 0);
    let (a, b, c1, c2) = (f64::from(a), f64::from(b), f64::from(c1), f64::from(c2));
    prop_assume!(c2 != lambda * c1);
    let l = l2::<S>([a, b, c1]);
    let m = l2::<S>([lambda * a, lambda * b, c2]);
    for p in [l.meet(&m), l.meet_plain(&m)] {
        let p = p.map_err(|e| TestCaseError::fail(format!("{e:?}")))?;
        prop_assert_eq!(f(p.coords.z), 0.0);
        prop_assert!(p.is_same_point(&Homog2::at_infinity(s(b), s(-a)), s(4.0 * eps::<S>())));
        prop_assert_eq!(p.try_to_point(), Err(Error::AtInfinity));
    }
    Ok(())
}

/// Proportional lines (exactly, in binary) and coincident points are degenerate.
fn coincident<S: Real>(u: [f64; 3], lambda: f64) -> TestCaseResult {
    let v = u.map(|x| x * lambda);
    let (l, m) = (l2::<S>(u), l2::<S>(v));
    prop_assert_eq!(l.meet(&m), Err(Error::Degenerate));
    prop_assert_eq!(l.meet_plain(&m), Err(Error::Degenerate));
    prop_assert_eq!(h2::<S>(u).join(&h2(v)), Err(Error::Degenerate));
    Ok(())
}

/// Points a few dozen ulps apart (relative to their own coordinates) are distinct, however
/// far from the origin, and their join is the exact line through them.
fn close_points_distinct<S: Real>(x: f64, y: f64, ulps: f64) -> TestCaseResult {
    let x: S = s(x);
    let y: S = s(y);
    let q_x = x + s::<S>(ulps) * x.ulp();
    let p = Homog2::new(x, y, S::ONE);
    let q = Homog2::new(q_x, y, S::ONE);
    let l = p
        .join(&q)
        .map_err(|e| TestCaseError::fail(format!("{e:?}")))?;
    // p × q = (0, h, −h·y) ∝ (0, 1, −y): the line Y = y.
    prop_assert!(l.is_same_line(&Line2::new(S::ZERO, S::ONE, -y), s(4.0 * eps::<S>())));
    Ok(())
}

/// from_polar → try_to_polar round trip, and the normal form has a unit normal.
fn polar_round_trip<S: Real>(theta: f64, d: f64) -> TestCaseResult {
    let (theta_s, d_s): (S, S) = (s(theta), s(d));
    let l = Line2::from_polar(theta_s, d_s);
    let (t2, d2) = l
        .try_to_polar()
        .map_err(|e| TestCaseError::fail(format!("{e:?}")))?;
    let e = eps::<S>();
    prop_assert!((f(t2) - f(theta_s)).abs() <= 4.0 * e * f(theta_s).abs().max(1.0));
    prop_assert!((f(d2) - f(d_s)).abs() <= 4.0 * e * f(d_s).abs());
    let (n, dist) = l
        .try_normal_distance()
        .map_err(|e| TestCaseError::fail(format!("{e:?}")))?;
    prop_assert!((f(n.x).hypot(f(n.y)) - 1.0).abs() <= 2.0 * e);
    prop_assert!((f(dist) - f(d_s)).abs() <= 4.0 * e * f(d_s).abs());
    Ok(())
}

/// The normal form against the f64 reference (a, b, c)/hypot(a, b): ≤ 1.25 ulp (plus the
/// reference's own rounding for f64), unit normal, same line.
fn normal_form<S: Real>(l: [f64; 3]) -> TestCaseResult {
    let l = round::<S, 3>(l);
    prop_assume!(l[0] != 0.0 || l[1] != 0.0);
    let n = l2::<S>(l)
        .try_normalized()
        .map_err(|e| TestCaseError::fail(format!("{e:?}")))?;
    let r = l[0].hypot(l[1]);
    for (g, x) in hl(&n).iter().zip(l) {
        let reference = x / r;
        let slack = if S::MANTISSA_DIGITS > 24 {
            2.0 * f64::EPSILON * reference.abs()
        } else {
            0.0
        };
        prop_assert!(
            (g - reference).abs() <= 1.25 * ulp::<S>(reference) + slack,
            "{g} vs {reference}"
        );
    }
    prop_assert!(n.is_same_line(&l2::<S>(l), s(2.0 * eps::<S>())));
    Ok(())
}

/// Signed distances against the naive f64 formula on well-conditioned inputs.
fn distances<S: Real>(l: [f64; 3], p: [f64; 3]) -> TestCaseResult {
    let (l, p) = (round::<S, 3>(l), round::<S, 3>(p));
    let [a, b, c] = l;
    let r = a.hypot(b);
    prop_assume!(r > 1e-1);
    let [x, y, w] = p;
    let (ex, ey) = (f(s::<S>(x) / s(w)), f(s::<S>(y) / s(w)));
    let reference = dot(&[a, b, c], &[ex, ey, 1.0]).to_f64() / r;
    let scale = (abs_dot(&[a, b, c], &[ex, ey, 1.0])) / r;
    let e = eps::<S>();
    let d = l2::<S>(l).signed_distance(&Point2::new(s(ex), s(ey)));
    let d = d.map_err(|e| TestCaseError::fail(format!("{e:?}")))?;
    prop_assert!(
        (f(d) - reference).abs() <= 4.0 * e * scale,
        "{} vs {reference}",
        f(d)
    );
    // The homogeneous version agrees (it skips the rounding of x/w, so compare loosely).
    let dh = l2::<S>(l)
        .distance_homog(&h2(p))
        .map_err(|e| TestCaseError::fail(format!("{e:?}")))?;
    prop_assert!((f(dh) - reference).abs() <= 8.0 * e * scale);
    Ok(())
}

/// Dehomogenisation is one correctly rounded division; normalisation gives unit norm.
fn dehomogenise<S: Real>(p: [f64; 3]) -> TestCaseResult {
    let h = h2::<S>(p);
    let e = h
        .try_to_point()
        .map_err(|e| TestCaseError::fail(format!("{e:?}")))?;
    let [x, y, w] = round::<S, 3>(p);
    prop_assert!((f(e.x) - x / w).abs() <= 0.5 * ulp::<S>(x / w) * (1.0 + 1e-6));
    prop_assert!((f(e.y) - y / w).abs() <= 0.5 * ulp::<S>(y / w) * (1.0 + 1e-6));
    let n = h
        .try_normalized()
        .map_err(|e| TestCaseError::fail(format!("{e:?}")))?;
    prop_assert!((norm(&hp(&n)) - 1.0).abs() <= 3.0 * eps::<S>());
    prop_assert!(n.is_same_point(&h, s(2.0 * eps::<S>())));
    Ok(())
}

/// A point so far away that x/w overflows is at infinity for the type, never ∞.
fn overflow_is_at_infinity<S: Real>(x: f64, y: f64, k: i32) -> TestCaseResult {
    // w = 2^−k with k beyond the exponent range: x/w > MAX for |x| ≥ 1.
    let w: S = s(pow2(-k));
    prop_assume!(w > S::ZERO);
    let p = Homog2::new(s(x), s(y), w);
    prop_assert_eq!(p.try_to_point(), Err(Error::AtInfinity));
    Ok(())
}

/// Projective equality ignores the scale and its sign.
fn same_point<S: Real>(p: [f64; 3], lambda: f64) -> TestCaseResult {
    let q = p.map(|x| x * lambda);
    prop_assert!(h2::<S>(p).is_same_point(&h2(q), s(4.0 * eps::<S>())));
    // p plus a vector orthogonal to it of the same length: 45° away.
    let k = (0..3)
        .min_by(|&i, &j| p[i].abs().total_cmp(&p[j].abs()))
        .unwrap_or(0);
    let mut axis = [0.0; 3];
    axis[k] = 1.0;
    let o = cross(p, axis).map(|x| x.to_f64());
    let scale = norm(&p) / norm(&o);
    let moved = [
        p[0] + scale * o[0],
        p[1] + scale * o[1],
        p[2] + scale * o[2],
    ];
    prop_assert!(!h2::<S>(p).is_same_point(&h2(moved), s(0.5)));
    Ok(())
}

macro_rules! suite_2d {
    ($name:ident, $s:ty) => {
        mod $name {
            use super::*;
            type S = $s;

            fn overflow_exponent() -> i32 {
                if <S as Real>::MANTISSA_DIGITS > 24 { 1060 } else { 135 }
            }

            proptest! {
                #![proptest_config(config())]

                #[test]
                fn join_exact(p in vec3(), q in vec3()) { join_matches_exact::<S>(p, q)?; }

                #[test]
                fn meet_exact(l in vec3(), m in vec3()) { meet_matches_exact::<S>(l, m)?; }

                #[test]
                fn meet_plain_backward_stable(l in vec3(), m in vec3()) { meet_plain_stable::<S>(l, m)?; }

                #[test]
                fn join_lies_on_points(p in finite_point2(), q in finite_point2()) { join_incidence::<S>(p, q)?; }

                #[test]
                fn meet_lies_on_lines(l in vec3(), m in vec3()) { meet_incidence::<S>(l, m)?; }

                #[test]
                fn join_meet_duality(u in vec3(), v in vec3()) { duality::<S>(u, v)?; }

                #[test]
                fn scale_invariant(u in scalable_vec3(), v in scalable_vec3(),
                                   ku in pow2_exponent::<S>(), kv in pow2_exponent::<S>()) {
                    scale_invariance::<S>(u, v, ku, kv)?;
                }

                #[test]
                fn parallel_meet_at_infinity(a in -50_i32..50, b in -50_i32..50, c1 in -50_i32..50,
                                             c2 in -50_i32..50,
                                             lambda in prop::sample::select(vec![1.0, -1.0, 2.0, 3.0, 0.5, -4.0])) {
                    parallel_lines::<S>(a, b, c1, c2, lambda)?;
                }

                #[test]
                fn coincident_degenerate(u in [-50_i32..50, -50_i32..50, -50_i32..50]
                                            .prop_filter("non-zero", |v| v.iter().any(|&x| x != 0)),
                                         lambda in prop::sample::select(vec![1.0, -1.0, 2.0, 3.0, -7.0, 0.25, 1024.0])) {
                    coincident::<S>(u.map(f64::from), lambda)?;
                }

                #[test]
                fn close_points_are_distinct(x in prop_oneof![-1e6_f64..1e6, -1.0_f64..1.0],
                                             y in -1e3_f64..1e3, ulps in 32.0_f64..1000.0) {
                    close_points_distinct::<S>(x, y, ulps.floor())?;
                }

                #[test]
                fn polar(theta in -3.1_f64..3.1, d in -100.0_f64..100.0) { polar_round_trip::<S>(theta, d)?; }

                #[test]
                fn normal(l in vec3()) { normal_form::<S>(l)?; }

                #[test]
                fn signed_distance(l in vec3(), p in finite_point2()) { distances::<S>(l, p)?; }

                #[test]
                fn to_point(p in finite_point2()) { dehomogenise::<S>(p)?; }

                #[test]
                fn overflow(x in 1.0_f64..100.0, y in -100.0_f64..100.0, extra in 0_i32..10) {
                    overflow_is_at_infinity::<S>(x, y, overflow_exponent() + extra)?;
                }

                #[test]
                fn projective_equality(p in vec3(),
                                       lambda in prop_oneof![1e-3_f64..1e3, -1e3_f64..-1e-3]) {
                    same_point::<S>(p, lambda)?;
                }
            }
        }
    };
}

suite_2d!(f32_suite, f32);
suite_2d!(f64_suite, f64);
