//! The `Transform2` contract, one generic property suite run for all five classes × {f32, f64}:
//! group axioms, inverse round trips, compose = matrix product, apply_homog and try_apply_point
//! against the matrix, apply_line against points, widening commutes with composition, DOF and
//! class constants, and the invariants each class preserves (with a witness for each invariant
//! it does not).

use crate::support_xform2;

use nalgebra::{Matrix3, Vector3};
use obscura_core::homog::{Homog2, Line2};
use obscura_core::{
    Affine2, Homography2, Real, Rigid2, Similarity2, Transform2, TransformClass, Translation2,
};
use proptest::prelude::*;
use support_xform2::*;

/// Absolute tolerance on canonical (unit-norm) matrices and on coordinates of magnitude ≲ 10:
/// a few dozen roundings of well-conditioned products.
const K: f64 = 512.0;

fn identity_neutral<S: Real, T: Sample<S>>(u: &[f64; 8]) -> Result<(), TestCaseError> {
    let a = T::sample(u);
    let i = T::identity();
    let ma = m64(&a.matrix());
    prop_assert!(map_distance(&m64(&a.compose(&i).matrix()), &ma) <= tol::<S>(K, 1.0));
    prop_assert!(map_distance(&m64(&i.compose(&a).matrix()), &ma) <= tol::<S>(K, 1.0));
    prop_assert!(map_distance(&m64(&i.matrix()), &Matrix3::identity()) <= tol::<S>(4.0, 1.0));
    Ok(())
}

fn associative<S: Real, T: Sample<S>>(
    u: &[f64; 8],
    v: &[f64; 8],
    w: &[f64; 8],
) -> Result<(), TestCaseError> {
    let (a, b, c) = (T::sample(u), T::sample(v), T::sample(w));
    let left = m64(&a.compose(&b).compose(&c).matrix());
    let right = m64(&a.compose(&b.compose(&c)).matrix());
    prop_assert!(map_distance(&left, &right) <= tol::<S>(K, 1.0));
    Ok(())
}

fn inverse_round_trip<S: Real, T: Sample<S>>(
    u: &[f64; 8],
    v: &[f64; 8],
    p: (f64, f64),
) -> Result<(), TestCaseError> {
    let (a, b) = (T::sample(u), T::sample(v));
    let inv = a
        .try_inverse()
        .map_err(|e| TestCaseError::fail(format!("{e:?}")))?;
    let id = Matrix3::identity();
    prop_assert!(map_distance(&m64(&inv.compose(&a).matrix()), &id) <= tol::<S>(K, 1.0));
    prop_assert!(map_distance(&m64(&a.compose(&inv).matrix()), &id) <= tol::<S>(K, 1.0));
    let back = inv.try_inverse().unwrap();
    prop_assert!(map_distance(&m64(&back.matrix()), &m64(&a.matrix())) <= tol::<S>(K, 1.0));
    // (ab)⁻¹ = b⁻¹a⁻¹
    let lhs = a.compose(&b).try_inverse().unwrap();
    let rhs = b.try_inverse().unwrap().compose(&inv);
    prop_assert!(map_distance(&m64(&lhs.matrix()), &m64(&rhs.matrix())) <= tol::<S>(K, 1.0));
    let x = pt::<S>(p.0, p.1);
    let y = inv
        .try_apply_point(&a.try_apply_point(&x).unwrap())
        .unwrap();
    prop_assert!((p64(&y) - p64(&x)).norm() <= tol::<S>(K, 1.0));
    Ok(())
}

fn compose_is_matrix_product<S: Real, T: Sample<S>>(
    u: &[f64; 8],
    v: &[f64; 8],
) -> Result<(), TestCaseError> {
    let (a, b) = (T::sample(u), T::sample(v));
    let product = T::sample_matrix(u) * T::sample_matrix(v);
    prop_assert!(map_distance(&m64(&a.compose(&b).matrix()), &product) <= tol::<S>(K, 1.0));
    prop_assert!(map_distance(&m64(&a.matrix()), &T::sample_matrix(u)) <= tol::<S>(16.0, 1.0));
    if T::CLASS != TransformClass::Projective {
        let m = a.matrix();
        prop_assert!(m[(2, 0)] == S::ZERO && m[(2, 1)] == S::ZERO && m[(2, 2)] == S::ONE);
    }
    // try_compose agrees with compose on well-conditioned factors.
    prop_assert_eq!(
        a.try_compose(&b).map(|x| x.matrix()),
        Ok(a.compose(&b).matrix())
    );
    Ok(())
}

fn apply_matches_matrix<S: Real, T: Sample<S>>(
    u: &[f64; 8],
    p: (f64, f64),
    w: f64,
) -> Result<(), TestCaseError> {
    let a = T::sample(u);
    let m = m64(&a.matrix());
    let x = Vector3::new(p.0 * w, p.1 * w, w);
    let got = a
        .apply_homog(&Homog2::new(s(x.x), s(x.y), s(x.z)))
        .coords
        .map(|c| c.to_f64());
    let want = m * x;
    // Same homogeneous point: the cross product vanishes relative to the norms.
    prop_assert!(got.cross(&want).norm() <= tol::<S>(K, 1.0) * got.norm() * want.norm());
    if T::CLASS != TransformClass::Projective {
        prop_assert!((got - want).norm() <= tol::<S>(K, want.norm()));
    }
    let q = a.try_apply_point(&pt::<S>(p.0, p.1)).unwrap();
    let exact = apply64(&T::sample_matrix(u), &nalgebra::Point2::new(p.0, p.1));
    prop_assert!((p64(&q) - exact).norm() <= tol::<S>(K, exact.coords.norm()));
    // A point at infinity (w = 0) stays homogeneous: no error, no division.
    let d = a.apply_homog(&Homog2::new(s(p.0), s(p.1), S::ZERO)).coords;
    prop_assert!(d.iter().all(|c| c.is_finite()));
    Ok(())
}

fn apply_line_consistent<S: Real, T: Sample<S>>(
    u: &[f64; 8],
    p: (f64, f64),
    q: (f64, f64),
) -> Result<(), TestCaseError> {
    prop_assume!((p.0 - q.0).hypot(p.1 - q.1) > 0.05);
    let a = T::sample(u);
    let (hp, hq) = (Vector3::new(p.0, p.1, 1.0), Vector3::new(q.0, q.1, 1.0));
    let l = hp.cross(&hq);
    let mapped = a
        .apply_line(&Line2::new(s(l.x), s(l.y), s(l.z)))
        .coords
        .map(|c| c.to_f64());
    for x in [hp, hq, (hp + hq) * 0.5, hp * 2.0 - hq] {
        let image = a
            .apply_homog(&Homog2::new(s(x.x), s(x.y), s(x.z)))
            .coords
            .map(|c| c.to_f64());
        prop_assert!(mapped.dot(&image).abs() <= tol::<S>(K, 1.0) * mapped.norm() * image.norm());
    }
    Ok(())
}

/// Widening to `W` commutes with composition and preserves the map.
fn widens_to<S: Real, T: Sample<S>, W: Transform2<S> + From<T>>(
    u: &[f64; 8],
    v: &[f64; 8],
    p: (f64, f64),
) -> Result<(), TestCaseError> {
    let (a, b) = (T::sample(u), T::sample(v));
    let lhs = W::from(a.compose(&b));
    let rhs = W::from(a).compose(&W::from(b));
    prop_assert!(map_distance(&m64(&lhs.matrix()), &m64(&rhs.matrix())) <= tol::<S>(K, 1.0));
    prop_assert!(map_distance(&m64(&W::from(a).matrix()), &m64(&a.matrix())) <= tol::<S>(4.0, 1.0));
    let x = pt::<S>(p.0, p.1);
    let (pa, pw) = (
        a.try_apply_point(&x).unwrap(),
        W::from(a).try_apply_point(&x).unwrap(),
    );
    prop_assert!((p64(&pa) - p64(&pw)).norm() <= tol::<S>(K, p64(&pa).coords.norm()));
    prop_assert!(W::CLASS > T::CLASS);
    Ok(())
}

fn preserved_invariants<S: Real, T: Sample<S>>(
    u: &[f64; 8],
    p: (f64, f64),
    q: (f64, f64),
    r: (f64, f64),
) -> Result<(), TestCaseError> {
    let (p, q, r) = (
        nalgebra::Point2::new(p.0, p.1),
        nalgebra::Point2::new(q.0, q.1),
        nalgebra::Point2::new(r.0, r.1),
    );
    prop_assume!((q - p).norm() > 0.1 && (r - p).norm() > 0.1 && orient(&p, &q, &r).abs() > 0.05);
    let a = T::sample(u);
    let f = |x: &nalgebra::Point2<f64>| p64(&a.try_apply_point(&pt::<S>(x.x, x.y)).unwrap());
    let (fp, fq, fr) = (f(&p), f(&q), f(&r));
    let inv = T::PRESERVES;
    let t = tol::<S>(K, 10.0);
    if inv.lengths {
        prop_assert!(((fq - fp).norm() - (q - p).norm()).abs() <= t);
    }
    if inv.angles {
        let angle = |u: nalgebra::Vector2<f64>, v: nalgebra::Vector2<f64>| {
            (u.x * v.y - u.y * v.x).atan2(u.dot(&v))
        };
        prop_assert!((angle(fq - fp, fr - fp) - angle(q - p, r - p)).abs() <= t);
    }
    if inv.parallelism {
        // p→q and r→r + (q − p) are parallel; so are their images.
        let fs = f(&(r + (q - p)));
        let (d1, d2) = (fq - fp, fs - fr);
        prop_assert!((d1.x * d2.y - d1.y * d2.x).abs() <= t * d1.norm() * d2.norm());
    }
    if inv.straight_lines {
        let mid = f(&(p + (q - p) * 0.3));
        prop_assert!(orient(&fp, &fq, &mid).abs() <= t * (fq - fp).norm() * (mid - fp).norm());
    }
    if inv.orientation {
        prop_assert!(orient(&fp, &fq, &fr) * orient(&p, &q, &r) > 0.0);
    }
    Ok(())
}

macro_rules! contract_suite {
    ($name:ident, $s:ty, $t:ident, [$($wider:ident),*]) => {
        mod $name {
            use super::*;
            type S = $s;
            type T = $t<$s>;
            proptest! {
                #![proptest_config(ProptestConfig::with_cases(96))]
                #[test]
                fn identity_is_neutral(u in params()) {
                    identity_neutral::<S, T>(&u)?;
                }
                #[test]
                fn composition_is_associative(u in params(), v in params(), w in params()) {
                    associative::<S, T>(&u, &v, &w)?;
                }
                #[test]
                fn inverse_round_trips(u in params(), v in params(), p in unit_point()) {
                    inverse_round_trip::<S, T>(&u, &v, p)?;
                }
                #[test]
                fn compose_is_the_matrix_product(u in params(), v in params()) {
                    compose_is_matrix_product::<S, T>(&u, &v)?;
                }
                #[test]
                fn apply_matches_the_matrix(u in params(), p in unit_point(), w in 0.25f64..4.0) {
                    apply_matches_matrix::<S, T>(&u, p, w)?;
                }
                #[test]
                fn lines_map_with_their_points(u in params(), p in unit_point(), q in unit_point()) {
                    apply_line_consistent::<S, T>(&u, p, q)?;
                }
                #[test]
                fn widening_commutes_with_composition(u in params(), v in params(), p in unit_point()) {
                    let _ = (&u, &v, &p); // the most general class has nothing to widen to
                    $( widens_to::<S, T, $wider<S>>(&u, &v, p)?; )*
                }
                #[test]
                fn invariants_hold(u in params(), p in unit_point(), q in unit_point(), r in unit_point()) {
                    preserved_invariants::<S, T>(&u, p, q, r)?;
                }
            }
        }
    };
}

contract_suite!(
    translation_f32,
    f32,
    Translation2,
    [Rigid2, Similarity2, Affine2, Homography2]
);
contract_suite!(
    translation_f64,
    f64,
    Translation2,
    [Rigid2, Similarity2, Affine2, Homography2]
);
contract_suite!(rigid_f32, f32, Rigid2, [Similarity2, Affine2, Homography2]);
contract_suite!(rigid_f64, f64, Rigid2, [Similarity2, Affine2, Homography2]);
contract_suite!(similarity_f32, f32, Similarity2, [Affine2, Homography2]);
contract_suite!(similarity_f64, f64, Similarity2, [Affine2, Homography2]);
contract_suite!(affine_f32, f32, Affine2, [Homography2]);
contract_suite!(affine_f64, f64, Affine2, [Homography2]);
contract_suite!(homography_f32, f32, Homography2, []);
contract_suite!(homography_f64, f64, Homography2, []);

#[test]
fn degrees_of_freedom_and_classes() {
    fn check<S: Real>() {
        assert_eq!(<Translation2<S> as Transform2<S>>::DOF, 2);
        assert_eq!(<Rigid2<S> as Transform2<S>>::DOF, 3);
        assert_eq!(<Similarity2<S> as Transform2<S>>::DOF, 4);
        assert_eq!(<Affine2<S> as Transform2<S>>::DOF, 6);
        assert_eq!(<Homography2<S> as Transform2<S>>::DOF, 8);
        assert_eq!(
            <Translation2<S> as Transform2<S>>::CLASS,
            TransformClass::Translation
        );
        assert_eq!(<Rigid2<S> as Transform2<S>>::CLASS, TransformClass::Rigid);
        assert_eq!(
            <Similarity2<S> as Transform2<S>>::CLASS,
            TransformClass::Similarity
        );
        assert_eq!(<Affine2<S> as Transform2<S>>::CLASS, TransformClass::Affine);
        assert_eq!(
            <Homography2<S> as Transform2<S>>::CLASS,
            TransformClass::Projective
        );
    }
    check::<f32>();
    check::<f64>();
}

/// Whether a map (given on points, in f64) keeps each invariant on a fixed set of test figures.
fn observed(f: &dyn Fn(nalgebra::Point2<f64>) -> nalgebra::Point2<f64>) -> [bool; 5] {
    use nalgebra::Point2 as P;
    let (p, q, r) = (P::new(0.1, 0.2), P::new(0.9, 0.3), P::new(0.3, 0.8));
    let (fp, fq, fr) = (f(p), f(q), f(r));
    let orientation = orient(&fp, &fq, &fr) * orient(&p, &q, &r) > 0.0;
    let lengths = ((fq - fp).norm() - (q - p).norm()).abs() < 1e-6;
    let angle = |u: nalgebra::Vector2<f64>, v: nalgebra::Vector2<f64>| {
        (u.x * v.y - u.y * v.x).atan2(u.dot(&v))
    };
    let angles = (angle(fq - fp, fr - fp) - angle(q - p, r - p)).abs() < 1e-6;
    let fs = f(r + (q - p));
    let (d1, d2) = (fq - fp, fs - fr);
    let parallelism = (d1.x * d2.y - d1.y * d2.x).abs() < 1e-6 * d1.norm() * d2.norm();
    let mid = f(p + (q - p) * 0.3);
    let straight = orient(&fp, &fq, &mid).abs() < 1e-6;
    [orientation, lengths, angles, parallelism, straight]
}

fn flags(t: TransformClass) -> [bool; 5] {
    let i = t.invariants();
    [
        i.orientation,
        i.lengths,
        i.angles,
        i.parallelism,
        i.straight_lines,
    ]
}

/// For every class and every invariant it does not preserve, a member of the class that breaks
/// it; every member listed keeps the invariants its class does preserve.
fn witnesses<S: Real>() {
    use nalgebra::{Matrix2, Vector2};
    use obscura_core::Rotation2;
    let h = |m: Matrix3<f64>| Homography2::<S>::try_from_matrix(&m.map(s)).unwrap();
    let a =
        |m: Matrix2<f64>| Affine2::<S>::try_new(m.map(s), Vector2::new(s(0.5), s(-0.25))).unwrap();
    let on = |t: &dyn Fn(&nalgebra::Point2<S>) -> nalgebra::Point2<S>| {
        observed(&|p| p64(&t(&pt::<S>(p.x, p.y))))
    };
    let sim =
        Similarity2::<S>::try_new(s(2.0), Rotation2::from_angle(s(0.3)), Vector2::zeros()).unwrap();
    let cases: Vec<(TransformClass, [bool; 5])> = vec![
        (
            TransformClass::Similarity,
            on(&|p| sim.try_apply_point(p).unwrap()),
        ),
        (
            TransformClass::Affine,
            on(&|p| {
                a(Matrix2::new(-1.0, 0.0, 0.0, 1.0))
                    .try_apply_point(p)
                    .unwrap()
            }),
        ),
        (
            TransformClass::Affine,
            on(&|p| {
                a(Matrix2::new(1.0, 1.0, 0.0, 1.0))
                    .try_apply_point(p)
                    .unwrap()
            }),
        ),
        (
            TransformClass::Projective,
            on(&|p| {
                h(Matrix3::new(-1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0))
                    .try_apply_point(p)
                    .unwrap()
            }),
        ),
        (
            TransformClass::Projective,
            on(&|p| {
                h(Matrix3::new(1.0, 0.5, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0))
                    .try_apply_point(p)
                    .unwrap()
            }),
        ),
        (
            TransformClass::Projective,
            on(&|p| {
                h(Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.4, 0.2, 1.0))
                    .try_apply_point(p)
                    .unwrap()
            }),
        ),
    ];
    for class in [
        TransformClass::Translation,
        TransformClass::Rigid,
        TransformClass::Similarity,
        TransformClass::Affine,
        TransformClass::Projective,
    ] {
        let promised = flags(class);
        for (k, &kept) in promised.iter().enumerate() {
            let members: Vec<&[bool; 5]> = cases
                .iter()
                .filter(|(c, _)| *c == class)
                .map(|(_, o)| o)
                .collect();
            for o in &members {
                if kept {
                    assert!(o[k], "{class:?} member breaks invariant {k} it promises");
                }
            }
            if !kept {
                assert!(
                    members.iter().any(|o| !o[k]),
                    "{class:?}: no witness breaking invariant {k}"
                );
            }
        }
    }
}

#[test]
fn each_false_invariant_has_a_witness_f32() {
    witnesses::<f32>();
}

#[test]
fn each_false_invariant_has_a_witness_f64() {
    witnesses::<f64>();
}
