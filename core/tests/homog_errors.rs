//! Failure behaviour of the homogeneous primitives, for f32 and f64: the documented error
//! variant for each kind of bad input (NaN, ±∞, zero vectors, elements at infinity, overflow),
//! and — over inputs drawn from special values (0, ±MAX, subnormals, ±∞, NaN, …) — no panic
//! and never an `Ok` holding a non-finite number.

use obscura_core::homog::ParametricLine3;
use obscura_core::linalg::{Point2, Point3, Vector2, Vector3};
use obscura_core::{Error, Homog2, Homog3, Line2, Line3, Plane3, Real};
use proptest::prelude::*;

fn finite<S: Real>(v: impl IntoIterator<Item = S>) -> bool {
    v.into_iter().all(Real::is_finite)
}

/// Every `Ok` of every operation on these inputs is finite (the operations must not panic).
fn all_ok_finite<S: Real>(a: [S; 4], b: [S; 4], c: [S; 4], t: S) -> bool {
    let [a0, a1, a2, a3] = a;
    let [b0, b1, b2, b3] = b;
    let [c0, c1, c2, c3] = c;
    let (p, q) = (Homog2::new(a0, a1, a2), Homog2::new(b0, b1, b2));
    let (l, m) = (Line2::new(a0, a1, a2), Line2::new(b0, b1, b2));
    let (h, g, k) = (
        Homog3::new(a0, a1, a2, a3),
        Homog3::new(b0, b1, b2, b3),
        Homog3::new(c0, c1, c2, c3),
    );
    let (pa, pb, pc) = (
        Plane3::new(a0, a1, a2, a3),
        Plane3::new(b0, b1, b2, b3),
        Plane3::new(c0, c1, c2, c3),
    );
    let pt2 = Point2::new(b0, b1);
    let pt3 = Point3::new(b0, b1, b2);
    let l3 = Line3::from_plucker_unchecked(Vector3::new(a0, a1, a2), Vector3::new(b0, b1, b2));
    let h2c = |x: Homog2<S>| finite(x.coords.iter().copied());
    let l2c = |x: Line2<S>| finite(x.coords.iter().copied());
    let h3c = |x: Homog3<S>| finite(x.coords.iter().copied());
    let p3c = |x: Plane3<S>| finite(x.coords.iter().copied());
    let l3c = |x: Line3<S>| finite(x.direction.iter().chain(x.moment.iter()).copied());
    let pc2 = |x: Point2<S>| finite([x.x, x.y]);
    let pc3 = |x: Point3<S>| finite([x.x, x.y, x.z]);
    let checks = [
        p.try_to_point().map_or(true, pc2),
        p.try_normalized().map_or(true, h2c),
        p.join(&q).map_or(true, l2c),
        p.join_conditioned(&q)
            .map_or(true, |c| l2c(c.value) && c.sine.is_finite()),
        l.meet(&m).map_or(true, h2c),
        l.meet_plain(&m).map_or(true, h2c),
        l.meet_conditioned(&m)
            .map_or(true, |c| h2c(c.value) && c.sine.is_finite()),
        l.try_normalized().map_or(true, l2c),
        l.try_to_polar().map_or(true, |(x, y)| finite([x, y])),
        l.try_normal_distance()
            .map_or(true, |(n, d)| finite([n.x, n.y, d])),
        l.signed_distance(&pt2).map_or(true, Real::is_finite),
        l.distance_homog(&q).map_or(true, Real::is_finite),
        Line2::from_normal_distance(&Vector2::new(a0, a1), a2).map_or(true, l2c),
        h.try_to_point().map_or(true, pc3),
        h.try_normalized().map_or(true, h3c),
        pa.try_normalized().map_or(true, p3c),
        pa.try_normal_distance()
            .map_or(true, |(n, d)| finite([n.x, n.y, n.z, d])),
        pa.try_to_spherical()
            .map_or(true, |(x, y, z)| finite([x, y, z])),
        pa.signed_distance(&pt3).map_or(true, Real::is_finite),
        pa.distance_homog(&g).map_or(true, Real::is_finite),
        pa.meet(&pb).map_or(true, l3c),
        Plane3::meet3(&pa, &pb, &pc).map_or(true, h3c),
        Plane3::through_points(&h, &g, &k).map_or(true, p3c),
        Plane3::through_points_conditioned(&h, &g, &k)
            .map_or(true, |c| p3c(c.value) && c.sine.is_finite()),
        Plane3::through_line_point(&l3, &k).map_or(true, p3c),
        Plane3::from_normal_distance(&Vector3::new(a0, a1, a2), a3).map_or(true, p3c),
        Line3::through(&h, &g).map_or(true, l3c),
        Line3::from_point_direction(&pt3, &Vector3::new(a0, a1, a2)).map_or(true, l3c),
        Line3::try_from_plucker(l3.direction, l3.moment, S::ONE).map_or(true, l3c),
        l3.try_normalized().map_or(true, l3c),
        l3.closest_point_to_origin().map_or(true, pc3),
        l3.closest_point(&Point3::new(c0, c1, c2)).map_or(true, pc3),
        l3.distance_to(&Point3::new(c0, c1, c2))
            .map_or(true, Real::is_finite),
        l3.meet_plane(&pc).map_or(true, h3c),
        ParametricLine3::new(Point3::new(a0, a1, a2), pt3)
            .to_plucker()
            .map_or(true, l3c),
        ParametricLine3::from_line(&l3).map_or(true, |x| pc3(x.p) && pc3(x.q)),
        // Predicates must simply not panic.
        {
            let _ = (
                p.is_same_point(&q, t),
                l.contains(&q, t),
                l.is_same_line(&m, t),
            );
            let _ = (
                h.is_same_point(&g, t),
                pa.contains(&g, t),
                pa.is_same_plane(&pb, t),
            );
            let _ = (
                l3.contains(&g, t),
                l3.is_same_line(&l3, t),
                l3.plucker_residual(),
            );
            true
        },
    ];
    checks.iter().all(|&ok| ok)
}

fn specials<S: Real>() -> Vec<S> {
    vec![
        S::ZERO,
        -S::ZERO,
        S::ONE,
        -S::ONE,
        S::TWO,
        S::from_f64(0.1),
        S::from_f64(-3.5),
        S::MAX,
        -S::MAX,
        S::MAX / S::from_f64(3.0),
        S::MIN_POSITIVE,
        -S::MIN_POSITIVE,
        S::MIN_POSITIVE * S::EPSILON, // smallest subnormal
        S::EPSILON,
        S::from_f64(1e30),
        S::from_f64(1e-30),
        S::INFINITY,
        -S::INFINITY,
        S::NAN,
    ]
}

macro_rules! suite_errors {
    ($name:ident, $s:ty) => {
        mod $name {
            use super::*;
            type S = $s;

            fn v(x: f64) -> S {
                S::from_f64(x)
            }

            #[test]
            fn non_finite_input_is_not_finite_error() {
                let nan = S::NAN;
                let inf = S::INFINITY;
                let one = v(1.0);
                assert_eq!(Homog2::new(nan, one, one).try_to_point(), Err(Error::NotFinite));
                assert_eq!(Homog2::new(one, inf, one).try_normalized(), Err(Error::NotFinite));
                assert_eq!(Homog2::new(nan, one, one).join(&Homog2::new(one, one, one)), Err(Error::NotFinite));
                assert_eq!(Line2::new(inf, one, one).meet(&Line2::new(one, v(2.0), one)), Err(Error::NotFinite));
                assert_eq!(Line2::new(one, one, nan).try_normalized(), Err(Error::NotFinite));
                assert_eq!(Line2::new(one, one, one).signed_distance(&Point2::new(nan, one)), Err(Error::NotFinite));
                assert_eq!(Line2::from_normal_distance(&Vector2::new(one, one), inf), Err(Error::NotFinite));
                assert_eq!(Homog3::new(one, one, inf, one).try_to_point(), Err(Error::NotFinite));
                assert_eq!(Plane3::new(one, nan, one, one).try_normalized(), Err(Error::NotFinite));
                assert_eq!(
                    Plane3::new(one, one, one, one).meet(&Plane3::new(one, one, nan, one)),
                    Err(Error::NotFinite)
                );
                let p = Homog3::new(one, v(2.0), v(3.0), one);
                assert_eq!(Line3::through(&p, &Homog3::new(nan, one, one, one)), Err(Error::NotFinite));
                assert_eq!(
                    Line3::from_point_direction(&Point3::new(inf, one, one), &Vector3::new(one, one, one)),
                    Err(Error::NotFinite)
                );
                assert!(Line3::from_plucker_unchecked(Vector3::new(nan, one, one), Vector3::new(one, one, one))
                    .plucker_residual()
                    .is_nan());
                assert!(!Homog2::new(nan, one, one).is_same_point(&Homog2::new(nan, one, one), one));
                assert!(!Line2::new(one, one, one).contains(&Homog2::new(inf, one, one), one));
            }

            #[test]
            fn zero_vectors_are_zero_vector_error() {
                let z = S::ZERO;
                let one = v(1.0);
                assert_eq!(Homog2::new(z, z, z).try_to_point(), Err(Error::ZeroVector));
                assert_eq!(Homog2::new(z, z, z).try_normalized(), Err(Error::ZeroVector));
                assert_eq!(Homog2::new(z, z, z).join(&Homog2::new(one, z, one)), Err(Error::ZeroVector));
                assert_eq!(Line2::new(z, z, z).try_normalized(), Err(Error::ZeroVector));
                assert_eq!(Line2::from_normal_distance(&Vector2::new(z, z), one), Err(Error::ZeroVector));
                assert_eq!(Homog3::new(z, z, z, z).try_to_point(), Err(Error::ZeroVector));
                assert_eq!(Plane3::new(z, z, z, z).try_normalized(), Err(Error::ZeroVector));
                assert_eq!(
                    Line3::from_point_direction(&Point3::new(one, one, one), &Vector3::new(z, z, z)),
                    Err(Error::ZeroVector)
                );
                let zero_line = Line3::from_plucker_unchecked(Vector3::zeros(), Vector3::zeros());
                assert_eq!(zero_line.try_normalized(), Err(Error::ZeroVector));
                assert_eq!(
                    zero_line.meet_plane(&Plane3::new(z, z, one, z)),
                    Err(Error::ZeroVector)
                );
                assert_eq!(
                    Line3::try_from_plucker(Vector3::zeros(), Vector3::zeros(), one),
                    Err(Error::ZeroVector)
                );
            }

            #[test]
            fn elements_at_infinity() {
                let (z, one) = (S::ZERO, v(1.0));
                // Points at infinity: first-class values, no Euclidean coordinates.
                let d = Homog2::at_infinity(one, v(2.0));
                assert!(d.is_at_infinity());
                assert_eq!(d.try_to_point(), Err(Error::AtInfinity));
                assert!(d.try_normalized().is_ok());
                assert_eq!(Homog3::at_infinity(&Vector3::new(one, z, z)).try_to_point(), Err(Error::AtInfinity));
                // Two points at infinity span the line at infinity.
                let l = d.join(&Homog2::at_infinity(v(-3.0), one)).unwrap();
                assert!(l.is_at_infinity());
                assert_eq!(l.try_normalized(), Err(Error::AtInfinity));
                assert_eq!(l.try_to_polar(), Err(Error::AtInfinity));
                assert_eq!(l.signed_distance(&Point2::new(one, one)), Err(Error::AtInfinity));
                // The line at infinity meets a finite line at that line's point at infinity.
                let x_axis = Line2::new(z, one, z);
                let p = Line2::<S>::at_infinity().meet(&x_axis).unwrap();
                assert!(p.is_at_infinity() && p.is_same_point(&Homog2::at_infinity(one, z), S::EPSILON));
                // Distances of points at infinity.
                assert_eq!(x_axis.distance_homog(&d), Err(Error::AtInfinity));
                let pi = Plane3::new(z, z, one, z);
                assert_eq!(pi.distance_homog(&Homog3::at_infinity(&Vector3::new(one, z, z))), Err(Error::AtInfinity));
                // The plane at infinity.
                let inf_plane = Plane3::<S>::at_infinity();
                assert!(inf_plane.is_at_infinity());
                assert_eq!(inf_plane.try_to_spherical(), Err(Error::AtInfinity));
                assert_eq!(inf_plane.signed_distance(&Point3::origin()), Err(Error::AtInfinity));
                // A finite plane meets the plane at infinity in a line at infinity.
                let l = pi.meet(&inf_plane).unwrap();
                assert!(l.is_at_infinity());
                assert_eq!(l.try_normalized(), Err(Error::AtInfinity));
                assert_eq!(l.closest_point_to_origin(), Err(Error::AtInfinity));
                assert_eq!(l.distance_to(&Point3::origin()), Err(Error::AtInfinity));
                assert_eq!(ParametricLine3::from_line(&l), Err(Error::AtInfinity));
                // The line through two directions is at infinity too.
                let l2 = Line3::through(
                    &Homog3::at_infinity(&Vector3::new(one, z, z)),
                    &Homog3::at_infinity(&Vector3::new(z, one, z)),
                )
                .unwrap();
                assert!(l2.is_at_infinity());
                assert!(l2.is_same_line(&l, S::EPSILON));
            }

            #[test]
            fn overflow_is_reported_never_infinite() {
                let one = v(1.0);
                let big = S::MAX / v(2.0);
                let tiny = S::MIN_POSITIVE * S::EPSILON;
                // x/w overflows: the point is at infinity for this type.
                assert_eq!(Homog2::new(big, one, tiny).try_to_point(), Err(Error::AtInfinity));
                assert_eq!(Homog3::new(one, big, one, tiny).try_to_point(), Err(Error::AtInfinity));
                // The distance of a line from the origin overflows.
                assert_eq!(Line2::new(tiny, S::ZERO, big).try_normalized(), Err(Error::NotFinite));
                assert_eq!(Plane3::new(S::ZERO, tiny, S::ZERO, big).try_normalized(), Err(Error::NotFinite));
                // A distance that overflows.
                let l = Line2::new(one, one, S::ZERO);
                assert_eq!(l.signed_distance(&Point2::new(S::MAX, S::MAX)), Err(Error::NotFinite));
                // But extreme magnitudes that fit are fine: joins and meets scale internally.
                let p = Homog2::new(big, big / v(3.0), one);
                let q = Homog2::new(-big, big, v(2.0));
                let line = p.join(&q).unwrap();
                assert!(line.contains(&p, v(4.0) * S::EPSILON) && line.contains(&q, v(4.0) * S::EPSILON));
                let small = Homog2::new(tiny, v(3.0) * tiny, tiny);
                let small2 = Homog2::new(v(2.0) * tiny, -tiny, tiny);
                assert!(small.join(&small2).is_ok());
            }

            #[test]
            fn plucker_validation() {
                let one = v(1.0);
                let d = Vector3::new(one, v(2.0), v(3.0));
                let m = Vector3::new(v(3.0), S::ZERO, -one); // d·m = 0
                assert!(Line3::try_from_plucker(d, m, v(4.0) * S::EPSILON).is_ok());
                let bad = Vector3::new(one, one, one);
                assert_eq!(Line3::try_from_plucker(d, bad, v(1e-3)), Err(Error::InvalidParameter));
            }

            proptest! {
                #![proptest_config(ProptestConfig { cases: 2000, failure_persistence: None, ..ProptestConfig::default() })]

                #[test]
                fn special_values_never_panic_or_give_non_finite_ok(
                    a in [0_usize..19, 0_usize..19, 0_usize..19, 0_usize..19],
                    b in [0_usize..19, 0_usize..19, 0_usize..19, 0_usize..19],
                    c in [0_usize..19, 0_usize..19, 0_usize..19, 0_usize..19],
                    t in 0_usize..19,
                ) {
                    let sp = specials::<S>();
                    let pick = |i: [usize; 4]| i.map(|k| sp[k]);
                    prop_assert!(all_ok_finite::<S>(pick(a), pick(b), pick(c), sp[t]));
                }
            }
        }
    };
}

suite_errors!(f32_suite, f32);
suite_errors!(f64_suite, f64);
