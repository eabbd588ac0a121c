//! Totality of `homog`: every operation on points, lines and planes, for adversarial
//! homogeneous coordinates (NaN, ±∞, subnormal, huge, zero, exactly and nearly dependent
//! inputs), in f32 and f64.
//!
//! Contract asserted for every fallible operation: the error is one of its documented
//! variants, and the error is *the right one* where the docs say when it occurs (`NotFinite`
//! exactly for non-finite input of the point conversions, `ZeroVector` for the zero vector);
//! every `Ok` value is finite, and joins and meets are incident with their inputs to a few ε
//! (relative, `contains`), with unit norms where the docs promise them. Predicates never panic
//! and are `false` for non-finite input.
//!
//! Entry points, by type (properties in parentheses):
//!
//! - `Homog2` (`homog2_ops`): `Homog2::new`, `Homog2::from_point`, `Homog2::at_infinity`,
//!   `Homog2::is_at_infinity`, `Homog2::try_to_point`, `Homog2::try_normalized`,
//!   `Homog2::join`, `Homog2::join_conditioned`, `Homog2::is_same_point`.
//! - `Line2` (`line2_ops`, `line2_meets`): `Line2::new`, `Line2::at_infinity`,
//!   `Line2::is_at_infinity`, `Line2::from_polar`, `Line2::from_normal_distance`,
//!   `Line2::try_normalized`, `Line2::try_normal_distance`, `Line2::try_to_polar`,
//!   `Line2::meet`, `Line2::meet_conditioned`, `Line2::meet_plain`, `Line2::signed_distance`,
//!   `Line2::distance_homog`, `Line2::contains`, `Line2::is_same_line`.
//! - `Homog3` (`homog3_ops`): `Homog3::new`, `Homog3::from_point`, `Homog3::at_infinity`,
//!   `Homog3::is_at_infinity`, `Homog3::try_to_point`, `Homog3::try_normalized`,
//!   `Homog3::is_same_point`.
//! - `Line3` (`line3_ops`, `line3_through`): `Line3::from_plucker_unchecked` (any
//!   coordinates: every operation stays total on them), `Line3::try_from_plucker`,
//!   `Line3::through`, `Line3::from_point_direction`, `Line3::is_at_infinity`,
//!   `Line3::try_normalized`, `Line3::plucker_residual`, `Line3::closest_point_to_origin`,
//!   `Line3::closest_point`, `Line3::distance_to`, `Line3::contains`, `Line3::meet_plane`,
//!   `Line3::is_same_line`.
//! - `Plane3` (`plane3_ops`, `plane3_joins`): `Plane3::new`, `Plane3::at_infinity`,
//!   `Plane3::is_at_infinity`, `Plane3::from_normal_distance`, `Plane3::from_spherical`,
//!   `Plane3::through_points`, `Plane3::through_points_conditioned`,
//!   `Plane3::through_line_point`, `Plane3::try_normalized`, `Plane3::try_normal_distance`,
//!   `Plane3::try_to_spherical`, `Plane3::signed_distance`, `Plane3::distance_homog`,
//!   `Plane3::contains`, `Plane3::meet`, `Plane3::meet3`, `Plane3::is_same_plane`.
//! - `ParametricLine3` (`parametric_ops`): `ParametricLine3::new`,
//!   `ParametricLine3::point_at`, `ParametricLine3::direction`, `ParametricLine3::to_plucker`,
//!   `ParametricLine3::from_line`.
//! - `Conditioned` (with every `*_conditioned` call): `Conditioned::ill_conditioned_below`,
//!   `Conditioned::is_ill_conditioned`.

use crate::support_total;

use obscura_core::homog::{Conditioned, ParametricLine3};
use obscura_core::linalg::{Point2, Point3, Vector2, Vector3, norm};
use obscura_core::math::c;
use obscura_core::{Error, Homog2, Homog3, Line2, Line3, Plane3, Real};
use proptest::prelude::*;
use support_total::*;

/// Relative incidence tolerance for results of this module: the docs promise ≈ 2ε for a meet on
/// its lines; inputs whose entries span more than the safe exponent range lose their negligible
/// entries to the exact rescaling, which this still covers.
fn incidence_tol<S: Real>() -> S {
    c::<S>(64.0) * S::EPSILON
}

/// The generalised sine ‖a ∧ b ∧ c‖ / (‖a‖‖b‖‖c‖) of three 4-vectors, evaluated in f64 on the
/// unit-normalised inputs (accurate to ≈ 1e-15 absolute: an independent reference for the
/// kernel's conditioning).
fn sine3_f64<S: Real>(a: [S; 4], b: [S; 4], cc: [S; 4]) -> f64 {
    let unit = |v: [S; 4]| {
        let v = v.map(|x| x.to_f64());
        let m = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let v = v.map(|x| x / m);
        let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        v.map(|x| x / n)
    };
    let (a, b, cc) = (unit(a), unit(b), unit(cc));
    let minor = |i: usize, j: usize, k: usize| {
        a[i] * (b[j] * cc[k] - b[k] * cc[j]) - a[j] * (b[i] * cc[k] - b[k] * cc[i])
            + a[k] * (b[i] * cc[j] - b[j] * cc[i])
    };
    let m = [
        minor(1, 2, 3),
        minor(0, 2, 3),
        minor(0, 1, 3),
        minor(0, 1, 2),
    ];
    m.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// The incidence tolerance of a join or meet of three 4-vectors whose generalised sine is
/// `sine`: the kernels are accurate to a few ε of the magnitudes of the triple products, so
/// the relative incidence error grows as ε / sine (the problem's condition number). 64ε for
/// well-separated inputs.
fn incidence_tol_conditioned<S: Real>(sine: f64) -> S {
    let floor = S::EPSILON.to_f64();
    S::from_f64((incidence_tol::<S>().to_f64() / sine.max(floor)).min(1.0))
}

fn any_nonfinite<S: Real>(v: &[S]) -> bool {
    v.iter().any(|x| !x.is_finite())
}

fn all_zero<S: Real>(v: &[S]) -> bool {
    v.iter().all(|x| *x == S::ZERO)
}

fn h2_arr<S: Real>(p: &Homog2<S>) -> [S; 3] {
    [p.coords.x, p.coords.y, p.coords.z]
}

fn h3_arr<S: Real>(p: &Homog3<S>) -> [S; 4] {
    [p.coords.x, p.coords.y, p.coords.z, p.coords.w]
}

fn conditioned<T, S: Adv>(k: &Conditioned<T, S>) {
    assert!(
        k.sine.is_finite() && k.sine >= S::ZERO && k.sine <= S::ONE + c::<S>(8.0) * S::EPSILON,
        "sine = {:?}",
        k.sine
    );
    let _ = k.is_ill_conditioned();
    assert!(Conditioned::<T, S>::ill_conditioned_below() > S::ZERO);
}

fn homog2_ops<S: Adv>(p: Homog2<S>, q: Homog2<S>, tol: S) {
    let pa = h2_arr(&p);
    assert_eq!(p.is_at_infinity(), p.coords.z == S::ZERO);
    let r = p.try_to_point();
    allowed(
        "try_to_point",
        &r,
        &[Error::NotFinite, Error::ZeroVector, Error::AtInfinity],
    );
    match r {
        Ok(e) => finite("try_to_point", [e.x, e.y]),
        Err(Error::NotFinite) => assert!(any_nonfinite(&pa)),
        Err(Error::ZeroVector) => assert!(all_zero(&pa)),
        Err(_) => assert!(!any_nonfinite(&pa) && !all_zero(&pa)),
    }
    let r = p.try_normalized();
    allowed("try_normalized", &r, &[Error::NotFinite, Error::ZeroVector]);
    if let Ok(u) = r {
        finite_m("try_normalized", &u.coords);
        assert!((norm(&u.coords).to_f64() - 1.0).abs() <= 8.0 * eps::<S>());
        assert!(u.is_same_point(&p, incidence_tol()));
    }
    if !any_nonfinite(&pa) && !all_zero(&pa) {
        assert!(p.is_same_point(&p, S::ZERO), "a point differs from itself");
    } else {
        assert!(!p.is_same_point(&p, S::ONE));
    }
    let _ = p.is_same_point(&q, tol);
    let j = p.join(&q);
    allowed(
        "join",
        &j,
        &[Error::NotFinite, Error::ZeroVector, Error::Degenerate],
    );
    if let Ok(l) = j {
        finite_m("join", &l.coords);
        assert!(!all_zero(&[l.coords.x, l.coords.y, l.coords.z]));
        assert!(
            l.contains(&p, incidence_tol()) && l.contains(&q, incidence_tol()),
            "join not incident"
        );
    }
    let jc = p.join_conditioned(&q);
    assert_eq!(jc.map(|c| c.value), j);
    if let Ok(c) = jc {
        conditioned(&c);
    }
    let _ = Homog2::from_point(&Point2::new(p.coords.x, p.coords.y));
    let _ = Homog2::at_infinity(p.coords.x, p.coords.y).try_to_point();
}

fn line2_ops<S: Adv>(
    l: Line2<S>,
    p: Point2<S>,
    h: Homog2<S>,
    theta: S,
    d: S,
    n: Vector2<S>,
    tol: S,
) {
    let la = [l.coords.x, l.coords.y, l.coords.z];
    assert_eq!(
        l.is_at_infinity(),
        la[0] == S::ZERO && la[1] == S::ZERO && la[2] != S::ZERO
    );
    let polar = Line2::from_polar(theta, d);
    if theta.is_finite() && d.is_finite() {
        finite_m("from_polar", &polar.coords);
    }
    let r = Line2::from_normal_distance(&n, d);
    allowed(
        "from_normal_distance",
        &r,
        &[Error::NotFinite, Error::ZeroVector],
    );
    if let Ok(m) = r {
        finite_m("from_normal_distance", &m.coords);
        let nn = m.coords.x.hypot(m.coords.y).to_f64();
        assert!((nn - 1.0).abs() <= 8.0 * eps::<S>());
    }
    let metric = [Error::NotFinite, Error::AtInfinity, Error::ZeroVector];
    let r = l.try_normalized();
    allowed("try_normalized", &r, &metric);
    match r {
        Ok(m) => {
            finite_m("try_normalized", &m.coords);
            let nn = m.coords.x.hypot(m.coords.y).to_f64();
            assert!((nn - 1.0).abs() <= 8.0 * eps::<S>(), "normal length {nn}");
        }
        Err(Error::ZeroVector) => assert!(all_zero(&la)),
        Err(_) => {}
    }
    let r = l.try_normal_distance();
    allowed("try_normal_distance", &r, &metric);
    if let Ok((nv, dist)) = r {
        finite("try_normal_distance", [nv.x, nv.y, dist]);
    }
    let r = l.try_to_polar();
    allowed("try_to_polar", &r, &metric);
    if let Ok((t, dist)) = r {
        finite("try_to_polar", [t, dist]);
        assert!(t.abs() <= S::PI);
    }
    let r = l.signed_distance(&p);
    allowed("signed_distance", &r, &metric);
    if let Ok(v) = r {
        finite("signed_distance", [v]);
    }
    let r = l.distance_homog(&h);
    allowed("distance_homog", &r, &metric);
    if let Ok(v) = r {
        finite("distance_homog", [v]);
    }
    let _ = l.contains(&h, tol);
    assert!(!l.contains(&Homog2::new(S::NAN, S::ONE, S::ONE), S::ONE));
    let _ = l.is_same_line(&polar, tol);
}

fn line2_meets<S: Adv>(l: Line2<S>, m: Line2<S>) {
    let errs = [Error::NotFinite, Error::ZeroVector, Error::Degenerate];
    let r = l.meet(&m);
    allowed("meet", &r, &errs);
    if let Ok(x) = r {
        let xa = h2_arr(&x);
        finite("meet", xa);
        assert!(!all_zero(&xa));
        assert!(
            l.contains(&x, incidence_tol()) && m.contains(&x, incidence_tol()),
            "meet not on its lines"
        );
    }
    let rc = l.meet_conditioned(&m);
    assert_eq!(rc.map(|c| c.value), r);
    if let Ok(c) = rc {
        conditioned(&c);
    }
    let rp = l.meet_plain(&m);
    allowed("meet_plain", &rp, &errs);
    if let Ok(x) = rp {
        let xa = h2_arr(&x);
        finite("meet_plain", xa);
        assert!(!all_zero(&xa));
    }
}

fn homog3_ops<S: Adv>(p: Homog3<S>, q: Homog3<S>, tol: S) {
    let pa = h3_arr(&p);
    assert_eq!(p.is_at_infinity(), p.coords.w == S::ZERO);
    let r = p.try_to_point();
    allowed(
        "try_to_point",
        &r,
        &[Error::NotFinite, Error::ZeroVector, Error::AtInfinity],
    );
    match r {
        Ok(e) => finite("try_to_point", [e.x, e.y, e.z]),
        Err(Error::NotFinite) => assert!(any_nonfinite(&pa)),
        Err(Error::ZeroVector) => assert!(all_zero(&pa)),
        Err(_) => assert!(!any_nonfinite(&pa) && !all_zero(&pa)),
    }
    let r = p.try_normalized();
    allowed("try_normalized", &r, &[Error::NotFinite, Error::ZeroVector]);
    if let Ok(u) = r {
        finite_m("try_normalized", &u.coords);
        assert!((norm(&u.coords).to_f64() - 1.0).abs() <= 8.0 * eps::<S>());
    }
    if !any_nonfinite(&pa) && !all_zero(&pa) {
        assert!(p.is_same_point(&p, S::ZERO));
    }
    let _ = p.is_same_point(&q, tol);
    let _ = Homog3::from_point(&Point3::new(p.coords.x, p.coords.y, p.coords.z)).try_to_point();
    let _ = Homog3::at_infinity(&Vector3::new(p.coords.x, p.coords.y, p.coords.z)).try_normalized();
}

fn line3_checks<S: Adv>(l: &Line3<S>, p: &Point3<S>, h: &Homog3<S>, plane: &Plane3<S>, tol: S) {
    let la = [
        l.direction.x,
        l.direction.y,
        l.direction.z,
        l.moment.x,
        l.moment.y,
        l.moment.z,
    ];
    let d_zero = all_zero(&la[..3]);
    let m_zero = all_zero(&la[3..]);
    assert_eq!(l.is_at_infinity(), d_zero && !m_zero);
    let metric = [Error::NotFinite, Error::AtInfinity, Error::ZeroVector];
    let r = l.try_normalized();
    allowed("try_normalized", &r, &metric);
    if let Ok(n) = r {
        finite_m("try_normalized d", &n.direction);
        finite_m("try_normalized m", &n.moment);
        assert!((norm(&n.direction).to_f64() - 1.0).abs() <= 8.0 * eps::<S>());
    }
    let res = l.plucker_residual();
    if any_nonfinite(&la) {
        assert!(res.is_nan());
    } else {
        assert!(
            res.is_finite() && res >= S::ZERO && res <= S::ONE + c::<S>(8.0) * S::EPSILON,
            "residual {res:?}"
        );
    }
    let r = l.closest_point_to_origin();
    allowed("closest_point_to_origin", &r, &metric);
    if let Ok(q) = r {
        finite("closest_point_to_origin", [q.x, q.y, q.z]);
    }
    let r = l.closest_point(p);
    allowed("closest_point", &r, &metric);
    if let Ok(q) = r {
        finite("closest_point", [q.x, q.y, q.z]);
    }
    let r = l.distance_to(p);
    allowed("distance_to", &r, &metric);
    if let Ok(v) = r {
        finite("distance_to", [v]);
        assert!(v >= S::ZERO);
    }
    let _ = l.contains(h, tol);
    let r = l.meet_plane(plane);
    allowed(
        "meet_plane",
        &r,
        &[Error::NotFinite, Error::ZeroVector, Error::Degenerate],
    );
    if let Ok(x) = r {
        let xa = h3_arr(&x);
        finite("meet_plane", xa);
        assert!(!all_zero(&xa));
    }
    let _ = l.is_same_line(l, tol);
    let r = ParametricLine3::from_line(l);
    allowed("from_line", &r, &metric);
    if let Ok(s) = r {
        finite("from_line p", [s.p.x, s.p.y, s.p.z]);
        finite("from_line q", [s.q.x, s.q.y, s.q.z]);
    }
    let r = Plane3::through_line_point(l, h);
    allowed(
        "through_line_point",
        &r,
        &[Error::NotFinite, Error::ZeroVector, Error::Degenerate],
    );
    if let Ok(pl) = r {
        finite_m("through_line_point", &pl.coords);
    }
}

fn line3_ops<S: Adv>(
    d: Vector3<S>,
    m: Vector3<S>,
    p: Point3<S>,
    h: Homog3<S>,
    plane: Plane3<S>,
    tol: S,
) {
    // Unchecked coordinates: every operation stays total.
    let unchecked = Line3::from_plucker_unchecked(d, m);
    line3_checks(&unchecked, &p, &h, &plane, tol);
    let r = Line3::try_from_plucker(d, m, tol);
    allowed(
        "try_from_plucker",
        &r,
        &[Error::NotFinite, Error::ZeroVector, Error::InvalidParameter],
    );
    if let Ok(l) = r {
        assert!(l.plucker_residual() <= tol);
    }
    let r = Line3::from_point_direction(&p, &d);
    allowed(
        "from_point_direction",
        &r,
        &[Error::NotFinite, Error::ZeroVector],
    );
    if let Ok(l) = r {
        finite_m("from_point_direction d", &l.direction);
        finite_m("from_point_direction m", &l.moment);
        line3_checks(&l, &p, &h, &plane, tol);
    }
}

fn line3_through<S: Adv>(a: Homog3<S>, b: Homog3<S>, p: Point3<S>, plane: Plane3<S>, tol: S) {
    let r = Line3::through(&a, &b);
    allowed(
        "through",
        &r,
        &[Error::NotFinite, Error::ZeroVector, Error::Degenerate],
    );
    if let Ok(l) = r {
        finite_m("through d", &l.direction);
        finite_m("through m", &l.moment);
        assert!(
            l.contains(&a, incidence_tol()) && l.contains(&b, incidence_tol()),
            "through not incident"
        );
        line3_checks(&l, &p, &a, &plane, tol);
    }
    let seed = ParametricLine3::new(
        Point3::new(a.coords.x, a.coords.y, a.coords.z),
        Point3::new(b.coords.x, b.coords.y, b.coords.z),
    );
    let _ = seed.direction();
    for t in [S::ZERO, S::ONE, tol] {
        let q = seed.point_at(t);
        let inputs = [seed.p.x, seed.p.y, seed.p.z, seed.q.x, seed.q.y, seed.q.z];
        if !any_nonfinite(&inputs)
            && t.is_finite()
            && max_abs64(&inputs) * (1.0 + t.to_f64().abs()) < 0.25 * S::MAX.to_f64()
        {
            finite("point_at", [q.x, q.y, q.z]);
        }
    }
    let at0 = seed.point_at(S::ZERO);
    if all_finite([seed.p.x, seed.p.y, seed.p.z, seed.q.x, seed.q.y, seed.q.z]) {
        assert_eq!(at0, seed.p);
    }
    let r = seed.to_plucker();
    allowed("to_plucker", &r, &[Error::NotFinite, Error::Degenerate]);
}

fn plane3_ops<S: Adv>(pl: Plane3<S>, p: Point3<S>, h: Homog3<S>, n: Vector3<S>, a: [S; 3], tol: S) {
    let pa = [pl.coords.x, pl.coords.y, pl.coords.z, pl.coords.w];
    assert_eq!(pl.is_at_infinity(), all_zero(&pa[..3]) && pa[3] != S::ZERO);
    assert!(Plane3::<S>::at_infinity().is_at_infinity());
    let r = Plane3::from_normal_distance(&n, a[0]);
    allowed(
        "from_normal_distance",
        &r,
        &[Error::NotFinite, Error::ZeroVector],
    );
    if let Ok(q) = r {
        finite_m("from_normal_distance", &q.coords);
    }
    let sph = Plane3::from_spherical(a[0], a[1], a[2]);
    if a.iter().all(|x| x.is_finite()) {
        finite_m("from_spherical", &sph.coords);
    }
    let metric = [Error::NotFinite, Error::AtInfinity, Error::ZeroVector];
    let r = pl.try_normalized();
    allowed("try_normalized", &r, &metric);
    if let Ok(q) = r {
        finite_m("try_normalized", &q.coords);
        let nn = norm(&Vector3::new(q.coords.x, q.coords.y, q.coords.z)).to_f64();
        assert!((nn - 1.0).abs() <= 8.0 * eps::<S>());
    }
    let r = pl.try_normal_distance();
    allowed("try_normal_distance", &r, &metric);
    if let Ok((nv, d)) = r {
        finite("try_normal_distance", [nv.x, nv.y, nv.z, d]);
    }
    let r = pl.try_to_spherical();
    allowed("try_to_spherical", &r, &metric);
    if let Ok((t, f, d)) = r {
        finite("try_to_spherical", [t, f, d]);
        assert!(t >= S::ZERO && t <= S::PI && f.abs() <= S::PI);
    }
    let r = pl.signed_distance(&p);
    allowed("signed_distance", &r, &metric);
    if let Ok(v) = r {
        finite("signed_distance", [v]);
    }
    let r = pl.distance_homog(&h);
    allowed("distance_homog", &r, &metric);
    if let Ok(v) = r {
        finite("distance_homog", [v]);
    }
    let _ = pl.contains(&h, tol);
    let _ = pl.is_same_plane(&sph, tol);
    let r = pl.meet(&sph);
    allowed(
        "meet",
        &r,
        &[Error::NotFinite, Error::ZeroVector, Error::Degenerate],
    );
    if let Ok(l) = r {
        finite_m("meet d", &l.direction);
        finite_m("meet m", &l.moment);
    }
}

fn plane3_joins<S: Adv>(
    p: Homog3<S>,
    q: Homog3<S>,
    r: Homog3<S>,
    a: Plane3<S>,
    b: Plane3<S>,
    cc: Plane3<S>,
) {
    let errs = [Error::NotFinite, Error::ZeroVector, Error::Degenerate];
    let res = Plane3::through_points(&p, &q, &r);
    allowed("through_points", &res, &errs);
    if let Ok(pl) = res {
        finite_m("through_points", &pl.coords);
        let t = incidence_tol_conditioned::<S>(sine3_f64(h3_arr(&p), h3_arr(&q), h3_arr(&r)));
        assert!(
            pl.contains(&p, t) && pl.contains(&q, t) && pl.contains(&r, t),
            "plane not through its points"
        );
    }
    let rc = Plane3::through_points_conditioned(&p, &q, &r);
    assert_eq!(rc.map(|c| c.value), res);
    if let Ok(c) = rc {
        conditioned(&c);
    }
    let res = Plane3::meet3(&a, &b, &cc);
    allowed("meet3", &res, &errs);
    if let Ok(x) = res {
        let xa = h3_arr(&x);
        finite("meet3", xa);
        assert!(!all_zero(&xa));
        let planes = |p: &Plane3<S>| [p.coords.x, p.coords.y, p.coords.z, p.coords.w];
        let t = incidence_tol_conditioned::<S>(sine3_f64(planes(&a), planes(&b), planes(&cc)));
        assert!(
            a.contains(&x, t) && b.contains(&x, t) && cc.contains(&x, t),
            "meet3 not on its planes"
        );
    }
    let res = a.meet(&b);
    allowed("meet", &res, &errs);
    if let Ok(l) = res {
        finite_m("meet d", &l.direction);
        finite_m("meet m", &l.moment);
    }
}

fn homog2<S: Adv>() -> BoxedStrategy<Homog2<S>> {
    array::<S, 3>()
        .prop_map(|[x, y, w]| Homog2::new(x, y, w))
        .boxed()
}
fn line2<S: Adv>() -> BoxedStrategy<Line2<S>> {
    array::<S, 3>()
        .prop_map(|[a, b, cc]| Line2::new(a, b, cc))
        .boxed()
}
fn homog3<S: Adv>() -> BoxedStrategy<Homog3<S>> {
    array::<S, 4>()
        .prop_map(|[x, y, z, w]| Homog3::new(x, y, z, w))
        .boxed()
}
fn plane3<S: Adv>() -> BoxedStrategy<Plane3<S>> {
    array::<S, 4>()
        .prop_map(|[a, b, cc, d]| Plane3::new(a, b, cc, d))
        .boxed()
}

/// Pairs that are often (nearly) dependent: the second is the first scaled by a power of two,
/// shifted by one ulp in one coordinate, or independent.
fn near_pair<S: Adv, const N: usize>() -> BoxedStrategy<([S; N], [S; N])> {
    let indep = (array::<S, N>(), array::<S, N>());
    let scaled = (array::<S, N>(), S::pow2()).prop_map(|(a, k)| (a, a.map(|x| x * k)));
    let bumped = (array::<S, N>(), 0..N, any::<bool>()).prop_map(|(a, i, up)| {
        let mut b = a;
        let x = b[i];
        let step = x.ulp();
        b[i] = if up { x + step } else { x - step };
        (a, b)
    });
    prop_oneof![2 => indep, 1 => scaled, 1 => bumped].boxed()
}

macro_rules! suite {
    ($m:ident, $s:ty) => {
        mod $m {
            use super::*;
            type S = $s;
            proptest! {
                #![proptest_config(config())]

                #[test]
                fn homog2_ops_prop((a, b) in near_pair::<S, 3>(), tol in scalar::<S>()) {
                    homog2_ops::<S>(Homog2::new(a[0], a[1], a[2]), Homog2::new(b[0], b[1], b[2]), tol);
                }

                #[test]
                fn line2_ops_prop(
                    l in line2::<S>(), p in pt2::<S>(), h in homog2::<S>(),
                    theta in scalar::<S>(), d in scalar::<S>(), n in vec2::<S>(), tol in scalar::<S>(),
                ) {
                    line2_ops::<S>(l, p, h, theta, d, n, tol);
                }

                #[test]
                fn line2_meets_prop((a, b) in near_pair::<S, 3>()) {
                    line2_meets::<S>(Line2::new(a[0], a[1], a[2]), Line2::new(b[0], b[1], b[2]));
                }

                #[test]
                fn homog3_ops_prop((a, b) in near_pair::<S, 4>(), tol in scalar::<S>()) {
                    homog3_ops::<S>(Homog3::new(a[0], a[1], a[2], a[3]), Homog3::new(b[0], b[1], b[2], b[3]), tol);
                }

                #[test]
                fn line3_ops_prop(
                    d in vec3::<S>(), m in vec3::<S>(), p in pt3::<S>(), h in homog3::<S>(),
                    plane in plane3::<S>(), tol in scalar::<S>(),
                ) {
                    line3_ops::<S>(d, m, p, h, plane, tol);
                }

                #[test]
                fn line3_through_prop(
                    (a, b) in near_pair::<S, 4>(), p in pt3::<S>(), plane in plane3::<S>(), tol in scalar::<S>(),
                ) {
                    let ha = Homog3::new(a[0], a[1], a[2], a[3]);
                    let hb = Homog3::new(b[0], b[1], b[2], b[3]);
                    line3_through::<S>(ha, hb, p, plane, tol);
                }

                #[test]
                fn plane3_ops_prop(
                    pl in plane3::<S>(), p in pt3::<S>(), h in homog3::<S>(), n in vec3::<S>(),
                    a in array::<S, 3>(), tol in scalar::<S>(),
                ) {
                    plane3_ops::<S>(pl, p, h, n, a, tol);
                }

                #[test]
                fn plane3_joins_prop(
                    (p, q) in near_pair::<S, 4>(), r in array::<S, 4>(), (a, b) in near_pair::<S, 4>(), cc in plane3::<S>(),
                    collinear in any::<bool>(),
                ) {
                    let hp = Homog3::new(p[0], p[1], p[2], p[3]);
                    let hq = Homog3::new(q[0], q[1], q[2], q[3]);
                    // Sometimes r = p + q (exactly dependent when the sums are exact).
                    let r = if collinear { [p[0] + q[0], p[1] + q[1], p[2] + q[2], p[3] + q[3]] } else { r };
                    let hr = Homog3::new(r[0], r[1], r[2], r[3]);
                    let pa = Plane3::new(a[0], a[1], a[2], a[3]);
                    let pb = Plane3::new(b[0], b[1], b[2], b[3]);
                    plane3_joins::<S>(hp, hq, hr, pa, pb, cc);
                }
            }
        }
    };
}

suite!(f32_suite, f32);
suite!(f64_suite, f64);
