//! Property suite for the 3D homogeneous primitives ([`Homog3`], [`Plane3`], [`Line3`],
//! [`ParametricLine3`]), run for f32 and f64: joins and meets against a double-double reference
//! (componentwise), incidence, the Plücker constraint, scale invariance (bitwise, including
//! huge and tiny powers of two), parallel / coincident / contained cases, the normal and
//! spherical forms, distances and closest points against a naive f64 reference.

use crate::support_homog;

use obscura_core::homog::ParametricLine3;
use obscura_core::linalg::{Point3, Vector3};
use obscura_core::{Error, Homog3, Line3, Plane3, Real};
use proptest::prelude::*;
use proptest::test_runner::TestCaseResult;
use support_homog::*;

fn h3<S: Real>([x, y, z, w]: [f64; 4]) -> Homog3<S> {
    Homog3::new(s(x), s(y), s(z), s(w))
}

fn pl<S: Real>([a, b, c, d]: [f64; 4]) -> Plane3<S> {
    Plane3::new(s(a), s(b), s(c), s(d))
}

fn p3<S: Real>([x, y, z]: [f64; 3]) -> Point3<S> {
    Point3::new(s(x), s(y), s(z))
}

fn v3<S: Real>([x, y, z]: [f64; 3]) -> Vector3<S> {
    Vector3::new(s(x), s(y), s(z))
}

fn hh<S: Real>(p: &Homog3<S>) -> Vec<f64> {
    p.coords.iter().map(|&x| f(x)).collect()
}

fn hpl<S: Real>(p: &Plane3<S>) -> Vec<f64> {
    p.coords.iter().map(|&x| f(x)).collect()
}

fn hline<S: Real>(l: &Line3<S>) -> Vec<f64> {
    l.direction
        .iter()
        .chain(l.moment.iter())
        .map(|&x| f(x))
        .collect()
}

fn fail(e: Error) -> TestCaseError {
    TestCaseError::fail(format!("{e:?}"))
}

/// A result against an exact reference, componentwise: |gotₖ − exactₖ| ≤ k_err·ε·boundₖ, and
/// `Degenerate` only when every |exactₖ| ≤ k_degen·ε·boundₖ.
fn check_components<S: Real>(
    got: Result<Vec<f64>, Error>,
    exact: &[Dd],
    bound: &[f64],
    k_err: f64,
    k_degen: f64,
) -> TestCaseResult {
    let e = eps::<S>();
    match got {
        Ok(g) => {
            for ((g, x), b) in g.iter().zip(exact).zip(bound) {
                let err = ((g - x.hi) - x.lo).abs();
                prop_assert!(
                    err <= k_err * e * b,
                    "{g:e} vs {:e}: err {err:e} > {k_err}eps·{b:e}",
                    x.to_f64()
                );
            }
        }
        Err(Error::Degenerate) => {
            for (x, b) in exact.iter().zip(bound) {
                prop_assert!(
                    x.abs() <= k_degen * e * b,
                    "Degenerate but |{:e}| > bound {b:e}",
                    x.to_f64()
                );
            }
        }
        Err(other) => prop_assert!(false, "unexpected {other:?}"),
    }
    Ok(())
}

/// Plücker coordinates of the line through p, q (exact) and their bounds.
fn plucker_ref(p: [f64; 4], q: [f64; 4]) -> (Vec<Dd>, Vec<f64>) {
    let (pe, qe) = ([p[0], p[1], p[2]], [q[0], q[1], q[2]]);
    let mut exact: Vec<Dd> = (0..3).map(|i| det2(p[3], q[i], q[3], p[i])).collect();
    let mut bound: Vec<f64> = (0..3)
        .map(|i| (p[3] * q[i]).abs() + (q[3] * p[i]).abs())
        .collect();
    exact.extend(cross(pe, qe));
    bound.extend(cross_bound(pe, qe));
    (exact, bound)
}

fn line_through<S: Real>(p: [f64; 4], q: [f64; 4]) -> TestCaseResult {
    let (p, q) = (round::<S, 4>(p), round::<S, 4>(q));
    let (exact, bound) = plucker_ref(p, q);
    let got = Line3::through(&h3::<S>(p), &h3(q));
    check_components::<S>(got.map(|l| hline(&l)), &exact, &bound, 1.5, 4.0)?;
    if let Ok(l) = got {
        prop_assert!(f(l.plucker_residual()) <= 4.0 * eps::<S>());
        if sine(&p, &q) > 1e-6 {
            for x in [p, q] {
                prop_assert!(l.contains(&h3(x), s(8.0 * eps::<S>())));
            }
        }
    }
    Ok(())
}

fn plane_through<S: Real>(p: [f64; 4], q: [f64; 4], r: [f64; 4]) -> TestCaseResult {
    let (p, q, r) = (round::<S, 4>(p), round::<S, 4>(q), round::<S, 4>(r));
    let (exact, bound) = wedge3(p, q, r);
    let got = Plane3::through_points(&h3::<S>(p), &h3(q), &h3(r));
    check_components::<S>(got.map(|x| hpl(&x)), &exact, &bound, 3.0, 8.0)?;
    if let Ok(pi) = got {
        // Backward stable incidence: |π·X| ≤ 4ε Σₖ |Xₖ|·boundₖ for each of the three points.
        let pa = hpl(&pi);
        for x in [p, q, r] {
            let lim: f64 = x.iter().zip(bound).map(|(a, b)| a.abs() * b).sum();
            prop_assert!(dot(&pa, &x).abs() <= 4.0 * eps::<S>() * lim);
        }
        // The conditioned variant returns the same plane and a sine in [0, 1].
        let c = Plane3::through_points_conditioned(&h3::<S>(p), &h3(q), &h3(r)).map_err(fail)?;
        prop_assert_eq!(hpl(&c.value), pa);
        prop_assert!(c.sine >= S::ZERO && f(c.sine) <= 1.0 + 4.0 * eps::<S>());
    }
    // Duality: the point of three planes is the same kernel on the same coordinates.
    let dual = Plane3::meet3(&pl::<S>(p), &pl(q), &pl(r)).map(|x| hh(&x));
    prop_assert_eq!(dual, got.map(|x| hpl(&x)));
    Ok(())
}

fn plane_meet<S: Real>(a: [f64; 4], b: [f64; 4]) -> TestCaseResult {
    let (a, b) = (round::<S, 4>(a), round::<S, 4>(b));
    let (n1, n2) = ([a[0], a[1], a[2]], [b[0], b[1], b[2]]);
    let mut exact: Vec<Dd> = cross(n1, n2).to_vec();
    let mut bound: Vec<f64> = cross_bound(n1, n2).to_vec();
    exact.extend((0..3).map(|i| det2(a[3], b[i], b[3], a[i])));
    bound.extend((0..3).map(|i| (a[3] * b[i]).abs() + (b[3] * a[i]).abs()));
    let got = pl::<S>(a).meet(&pl(b));
    check_components::<S>(got.map(|l| hline(&l)), &exact, &bound, 1.5, 4.0)?;
    if let Ok(l) = got {
        prop_assert!(f(l.plucker_residual()) <= 4.0 * eps::<S>());
        // The line lies in both planes: meeting it with either is degenerate.
        prop_assert_eq!(l.meet_plane(&pl(a)), Err(Error::Degenerate));
        prop_assert_eq!(l.meet_plane(&pl(b)), Err(Error::Degenerate));
    }
    Ok(())
}

fn line_plane<S: Real>(p: [f64; 4], q: [f64; 4], plane: [f64; 4]) -> TestCaseResult {
    let Ok(line) = Line3::through(&h3::<S>(p), &h3(q)) else {
        return Ok(());
    };
    let l = hline(&line);
    let pi = round::<S, 4>(plane);
    let (d, m) = ([l[0], l[1], l[2]], [l[3], l[4], l[5]]);
    let n = [pi[0], pi[1], pi[2]];
    let delta = pi[3];
    // X = (n × m − δ d, n·d)
    let nxm = cross(n, m);
    let nxm_b = cross_bound(n, m);
    let mut exact: Vec<Dd> = (0..3).map(|i| nxm[i].sub(Dd::prod(delta, d[i]))).collect();
    let mut bound: Vec<f64> = (0..3).map(|i| nxm_b[i] + (delta * d[i]).abs()).collect();
    exact.push(dot(&n, &d));
    bound.push(abs_dot(&n, &d));
    let got = line.meet_plane(&pl(pi));
    check_components::<S>(got.map(|x| hh(&x)), &exact, &bound, 3.0, 8.0)?;
    if let Ok(x) = got {
        let xa = hh(&x);
        let lim: f64 = pi.iter().zip(&bound).map(|(a, b)| a.abs() * b).sum();
        prop_assert!(dot(&pi, &xa).abs() <= 4.0 * eps::<S>() * lim);
        // Well-conditioned intersections lie on both, normwise.
        if abs_dot(&n, &d) > 0.0 && dot(&n, &d).abs() > 0.1 * norm(&n) * norm(&d) {
            prop_assert!(pl::<S>(pi).contains(&x, s(16.0 * eps::<S>())));
            prop_assert!(line.contains(&x, s(16.0 * eps::<S>())));
        }
    }
    Ok(())
}

/// The near-parallel family of HOMO-2: the line through (0, 0, h) with direction (dx, 0, dz)
/// against z = 0 meets it at x = −h·dx/dz, finite and accurate however small dz is.
fn near_parallel<S: Real>(h: f64, dx: f64, dz: f64) -> TestCaseResult {
    let (h, dx, dz): (S, S, S) = (s(h), s(dx), s(dz));
    let line = Line3::from_point_direction(
        &Point3::new(S::ZERO, S::ZERO, h),
        &Vector3::new(dx, S::ZERO, dz),
    )
    .map_err(fail)?;
    let x = line
        .meet_plane(&Plane3::new(S::ZERO, S::ZERO, S::ONE, S::ZERO))
        .and_then(|x| x.try_to_point())
        .map_err(fail)?;
    let reference = -f(h) * f(dx) / f(dz);
    prop_assert!(((f(x.x) - reference) / reference).abs() <= 8.0 * eps::<S>());
    prop_assert_eq!((f(x.y), f(x.z)), (0.0, 0.0));
    Ok(())
}

fn scale_invariance<S: Real>(p: [f64; 4], q: [f64; 4], r: [f64; 4], k: [i32; 3]) -> TestCaseResult {
    let sc = |v: [f64; 4], k: i32| v.map(|x| x * pow2(k));
    let (ps, qs, rs) = (sc(p, k[0]), sc(q, k[1]), sc(r, k[2]));
    let pairs = [
        (
            Line3::through(&h3::<S>(p), &h3(q)).map(|l| hline(&l)),
            Line3::through(&h3::<S>(ps), &h3(qs)).map(|l| hline(&l)),
        ),
        (
            Plane3::through_points(&h3::<S>(p), &h3(q), &h3(r)).map(|x| hpl(&x)),
            Plane3::through_points(&h3::<S>(ps), &h3(qs), &h3(rs)).map(|x| hpl(&x)),
        ),
        (
            pl::<S>(p).meet(&pl(q)).map(|l| hline(&l)),
            pl::<S>(ps).meet(&pl(qs)).map(|l| hline(&l)),
        ),
    ];
    for (a, b) in pairs {
        match (a, b) {
            (Ok(a), Ok(b)) => prop_assert!(is_pow2_multiple(&a, &b), "{a:?} vs {b:?}"),
            (Err(a), Err(b)) => prop_assert_eq!(a, b),
            (a, b) => prop_assert!(false, "{a:?} vs {b:?}"),
        }
    }
    // Line ∩ plane with the line's own coordinates scaled (by half the exponent: the Plücker
    // coordinates are products of two inputs, so their range is twice as wide).
    if let Ok(line) = Line3::through(&h3::<S>(p), &h3(q)) {
        let c = hline(&line);
        let kl = pow2(k[0] / 2);
        let scaled = Line3::from_plucker_unchecked(
            v3::<S>([c[0], c[1], c[2]].map(|x| x * kl)),
            v3([c[3], c[4], c[5]].map(|x| x * kl)),
        );
        let a = line.meet_plane(&pl(r)).map(|x| hh(&x));
        let b = scaled.meet_plane(&pl(rs)).map(|x| hh(&x));
        match (a, b) {
            (Ok(a), Ok(b)) => prop_assert!(is_pow2_multiple(&a, &b), "{a:?} vs {b:?}"),
            (Err(a), Err(b)) => prop_assert_eq!(a, b),
            (a, b) => prop_assert!(false, "{a:?} vs {b:?}"),
        }
    }
    Ok(())
}

/// Parallel distinct planes meet at infinity; coincident planes are degenerate; a line parallel
/// to a plane meets it at its point at infinity (w == 0 exactly); a line in it is degenerate.
fn parallel_cases<S: Real>(
    n: [i32; 3],
    d1: i32,
    d2: i32,
    lambda: f64,
    p: [i32; 3],
    t: [i32; 3],
) -> TestCaseResult {
    prop_assume!(n.iter().any(|&x| x != 0));
    let n = n.map(f64::from);
    let (d1, d2) = (f64::from(d1), f64::from(d2));
    let a = pl::<S>([n[0], n[1], n[2], d1]);
    let b = pl::<S>([lambda * n[0], lambda * n[1], lambda * n[2], d2]);
    if d2 == lambda * d1 {
        prop_assert_eq!(a.meet(&b), Err(Error::Degenerate));
    } else {
        prop_assert!(matches!(a.meet(&b), Ok(l) if l.is_at_infinity()));
    }
    // A direction in the plane: t − (t·n / n·n)·n scaled to integers, i.e. (n·n)t − (t·n)n.
    let t = t.map(f64::from);
    let nn = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
    let tn = t[0] * n[0] + t[1] * n[1] + t[2] * n[2];
    let dir = [
        nn * t[0] - tn * n[0],
        nn * t[1] - tn * n[1],
        nn * t[2] - tn * n[2],
    ];
    prop_assume!(dir.iter().any(|&x| x != 0.0));
    let p = p.map(f64::from);
    let line = Line3::from_point_direction(&p3::<S>(p), &v3(dir)).map_err(fail)?;
    let x = line.meet_plane(&a);
    let on_plane = p[0] * n[0] + p[1] * n[1] + p[2] * n[2] + d1 == 0.0;
    if on_plane {
        prop_assert_eq!(x, Err(Error::Degenerate));
    } else {
        let x = x.map_err(fail)?;
        prop_assert_eq!(f(x.coords.w), 0.0);
        prop_assert!(x.is_same_point(&Homog3::at_infinity(&v3(dir)), s(8.0 * eps::<S>())));
        prop_assert_eq!(x.try_to_point(), Err(Error::AtInfinity));
    }
    Ok(())
}

fn spherical_round_trip<S: Real>(theta: f64, phi: f64, d: f64) -> TestCaseResult {
    let (t, p, dd): (S, S, S) = (s(theta), s(phi), s(d));
    let plane = Plane3::from_spherical(t, p, dd);
    let (t2, p2, d2) = plane.try_to_spherical().map_err(fail)?;
    let e = eps::<S>();
    prop_assert!(
        (f(t2) - f(t)).abs() <= 8.0 * e * f(t).abs().max(1.0),
        "theta {} vs {}",
        f(t2),
        f(t)
    );
    prop_assert!(
        (f(p2) - f(p)).abs() <= 8.0 * e * f(p).abs().max(1.0),
        "phi {} vs {}",
        f(p2),
        f(p)
    );
    prop_assert!((f(d2) - f(dd)).abs() <= 4.0 * e * f(dd).abs());
    Ok(())
}

fn plane_metric<S: Real>(plane: [f64; 4], x: [f64; 4]) -> TestCaseResult {
    let pi = round::<S, 4>(plane);
    let r = norm(&pi[..3]);
    prop_assume!(r > 1e-1);
    let n = pl::<S>(pi).try_normalized().map_err(fail)?;
    let na = hpl(&n);
    prop_assert!((norm(&na[..3]) - 1.0).abs() <= 3.0 * eps::<S>());
    prop_assert!(n.is_same_plane(&pl(pi), s(2.0 * eps::<S>())));
    let (normal, dist) = n.try_normal_distance().map_err(fail)?;
    let again = Plane3::from_normal_distance(&normal, dist).map_err(fail)?;
    prop_assert!(again.is_same_plane(&n, s(4.0 * eps::<S>())));
    // Signed distance of the Euclidean point against the naive f64 formula.
    let [xx, xy, xz, xw] = round::<S, 4>(x);
    let e = [
        f(s::<S>(xx) / s(xw)),
        f(s::<S>(xy) / s(xw)),
        f(s::<S>(xz) / s(xw)),
        1.0,
    ];
    let reference = dot(&pi, &e).to_f64() / r;
    let scale = abs_dot(&pi, &e) / r;
    let dist = pl::<S>(pi)
        .signed_distance(&p3([e[0], e[1], e[2]]))
        .map_err(fail)?;
    prop_assert!((f(dist) - reference).abs() <= 4.0 * eps::<S>() * scale);
    let dh = pl::<S>(pi).distance_homog(&h3(x)).map_err(fail)?;
    prop_assert!((f(dh) - reference).abs() <= 8.0 * eps::<S>() * scale);
    Ok(())
}

fn line_metric<S: Real>(p: [f64; 3], dir: [f64; 3], x: [f64; 3]) -> TestCaseResult {
    let (p, dir, x) = (round::<S, 3>(p), round::<S, 3>(dir), round::<S, 3>(x));
    prop_assume!(norm(&dir) > 1e-1);
    let line = Line3::from_point_direction(&p3::<S>(p), &v3(dir)).map_err(fail)?;
    prop_assert!(f(line.plucker_residual()) <= 4.0 * eps::<S>());
    let e = eps::<S>();
    let nd = norm(&dir);
    let u = dir.map(|v| v / nd);
    // Reference foot of the perpendicular from the origin and from x, and the distance, in f64.
    let foot = |y: [f64; 3]| {
        let t = (0..3).map(|i| (y[i] - p[i]) * u[i]).sum::<f64>();
        [
            p[0] + t * u[0] - y[0],
            p[1] + t * u[1] - y[1],
            p[2] + t * u[2] - y[2],
        ]
    };
    let scale = 1.0 + norm(&p) + norm(&x);
    let o = line.closest_point_to_origin().map_err(fail)?;
    let fo = foot([0.0; 3]);
    for (g, r) in [f(o.x), f(o.y), f(o.z)].iter().zip(fo) {
        prop_assert!((g - r).abs() <= 8.0 * e * scale, "{g} vs {r}");
    }
    let c = line.closest_point(&p3(x)).map_err(fail)?;
    let fx = foot(x);
    for ((g, r), xi) in [f(c.x), f(c.y), f(c.z)].iter().zip(fx).zip(x) {
        prop_assert!((g - (r + xi)).abs() <= 8.0 * e * scale, "{g} vs {}", r + xi);
    }
    let dist = line.distance_to(&p3(x)).map_err(fail)?;
    prop_assert!((f(dist) - norm(&fx)).abs() <= 8.0 * e * scale);
    // The foot is on the line.
    prop_assert!(line.contains(&Homog3::from_point(&c), s(64.0 * e * scale)));
    // The normalised line has a unit direction and ‖m‖ = distance from the origin.
    let n = line.try_normalized().map_err(fail)?;
    prop_assert!(
        (f(n.direction.x)
            .hypot(f(n.direction.y))
            .hypot(f(n.direction.z))
            - 1.0)
            .abs()
            <= 3.0 * e
    );
    let mnorm = f(n.moment.x).hypot(f(n.moment.y)).hypot(f(n.moment.z));
    prop_assert!((mnorm - norm(&fo)).abs() <= 8.0 * e * scale);
    Ok(())
}

fn parametric<S: Real>(p: [f64; 3], q: [f64; 3], t: f64) -> TestCaseResult {
    let seed = ParametricLine3::new(p3::<S>(p), p3(q));
    prop_assert_eq!(seed.point_at(S::ZERO), seed.p);
    prop_assert_eq!(seed.point_at(S::ONE), seed.q);
    let (pr, qr) = (round::<S, 3>(p), round::<S, 3>(q));
    prop_assume!(sine(&[pr[0], pr[1], pr[2], 1.0], &[qr[0], qr[1], qr[2], 1.0]) > 1e-4);
    let line = seed.to_plucker().map_err(fail)?;
    let r = seed.point_at(s(t));
    let e = eps::<S>();
    prop_assert!(line.contains(&Homog3::from_point(&r), s(64.0 * e)));
    // Back to a parametric form: the same line.
    let again = ParametricLine3::from_line(&line)
        .and_then(|x| x.to_plucker())
        .map_err(fail)?;
    let scale = 1.0 + norm(&pr) + norm(&qr);
    prop_assert!(again.is_same_line(&line, s(16.0 * e * scale)));
    Ok(())
}

fn homog3_basics<S: Real>(p: [f64; 4], lambda: f64) -> TestCaseResult {
    let h = h3::<S>(p);
    let e = h.try_to_point().map_err(fail)?;
    let [x, y, z, w] = round::<S, 4>(p);
    for (g, r) in [f(e.x), f(e.y), f(e.z)].iter().zip([x / w, y / w, z / w]) {
        prop_assert!((g - r).abs() <= 0.5 * ulp::<S>(r) * (1.0 + 1e-6));
    }
    let n = h.try_normalized().map_err(fail)?;
    prop_assert!((norm(&hh(&n)) - 1.0).abs() <= 3.0 * eps::<S>());
    prop_assert!(n.is_same_point(&h, s(2.0 * eps::<S>())));
    prop_assert!(h.is_same_point(&h3(p.map(|v| v * lambda)), s(4.0 * eps::<S>())));
    Ok(())
}

macro_rules! suite_3d {
    ($name:ident, $s:ty) => {
        mod $name {
            use super::*;
            type S = $s;

            fn dz_range() -> impl Strategy<Value = f64> {
                let lo = if <S as Real>::MANTISSA_DIGITS > 24 { -300.0 } else { -35.0 };
                (lo..-3.0_f64).prop_map(|e| 10f64.powf(e))
            }

            proptest! {
                #![proptest_config(config())]

                #[test]
                fn line_through_points(p in vec4(), q in vec4()) { line_through::<S>(p, q)?; }

                #[test]
                fn plane_through_points(p in vec4(), q in vec4(), r in vec4()) { plane_through::<S>(p, q, r)?; }

                #[test]
                fn plane_plane_meet(a in vec4(), b in vec4()) { plane_meet::<S>(a, b)?; }

                #[test]
                fn line_plane_meet(p in vec4(), q in vec4(), plane in vec4()) { line_plane::<S>(p, q, plane)?; }

                #[test]
                fn near_parallel_line_plane(h in 0.5_f64..10.0, dx in prop_oneof![0.1_f64..10.0, -10.0_f64..-0.1],
                                            dz in dz_range()) {
                    near_parallel::<S>(h, dx, dz)?;
                }

                #[test]
                fn scale_invariant(p in scalable_vec4(), q in scalable_vec4(), r in scalable_vec4(),
                                   k in [pow2_exponent::<S>(), pow2_exponent::<S>(), pow2_exponent::<S>()]) {
                    scale_invariance::<S>(p, q, r, k)?;
                }

                #[test]
                fn parallel_and_contained(n in [-9_i32..10, -9_i32..10, -9_i32..10], d1 in -9_i32..10, d2 in -9_i32..10,
                                          lambda in prop::sample::select(vec![1.0, -1.0, 2.0, 0.5, 3.0]),
                                          p in [-9_i32..10, -9_i32..10, -9_i32..10],
                                          t in [-9_i32..10, -9_i32..10, -9_i32..10]) {
                    parallel_cases::<S>(n, d1, d2, lambda, p, t)?;
                }

                #[test]
                fn spherical(theta in 0.05_f64..3.09, phi in -3.09_f64..3.09, d in -100.0_f64..100.0) {
                    spherical_round_trip::<S>(theta, phi, d)?;
                }

                #[test]
                fn plane_distances(plane in vec4(), x in finite_point3()) { plane_metric::<S>(plane, x)?; }

                #[test]
                fn line_distances(p in point3(), dir in point3(), x in point3()) { line_metric::<S>(p, dir, x)?; }

                #[test]
                fn parametric_form(p in point3(), q in point3(), t in -2.0_f64..3.0) { parametric::<S>(p, q, t)?; }

                #[test]
                fn homog3(p in finite_point3(), lambda in prop_oneof![1e-3_f64..1e3, -1e3_f64..-1e-3]) {
                    homog3_basics::<S>(p, lambda)?;
                }
            }
        }
    };
}

suite_3d!(f32_suite, f32);
suite_3d!(f64_suite, f64);
