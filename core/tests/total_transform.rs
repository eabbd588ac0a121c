//! Totality of the 2D and 3D transform hierarchies: every constructor, accessor, the
//! `Transform2`/`Transform3` contract, the widenings (`From`), the checked narrowings
//! (`TryNarrow`) and the `Mul` compositions, for transforms built from adversarial parameters
//! (checked constructors fed NaN, ±∞, subnormal and huge values, singular and nearly singular
//! matrices, graded matrices spanning the exponent range) and for the raw public fields
//! (`Translation2::vector`, `Rigid2`, `Translation3::vector`, `Rigid3`), in f32 and f64.
//!
//! Contract: checked constructors return only their documented errors and, when `Ok`, a value
//! with its class invariant (finite; s and 1/s finite; rcond ≥ 1e3·ε; a homography of unit
//! Frobenius norm with det > 0); widenings of valid transforms are valid in the wider class;
//! `try_inverse`, `try_compose`, `try_apply_point` and `try_narrow` return only their
//! documented errors, with finite `Ok` values (valid transforms for the first two and the
//! last); the infallible operations never panic, on valid or arbitrary values.
//!
//! Entry points (properties in parentheses):
//!
//! - `Translation2` (`transform2_all`): `Translation2::new`, `Translation2::from_vector`,
//!   `Translation2::identity`, `Translation2::default`, `Translation2::inverse`,
//!   `Translation2::compose`, `Translation2::transform_point`,
//!   `Translation2::transform_vector`, `Translation2::matrix`, `Translation2::try_inverse`,
//!   `Translation2::apply_homog`, `Translation2::try_apply_point`, `Translation2::apply_line`,
//!   `Translation2::mul`, `Translation2::from`.
//! - `Rigid2`: `Rigid2::new`, `Rigid2::identity`, `Rigid2::default`, `Rigid2::inverse`,
//!   `Rigid2::compose`, `Rigid2::transform_point`, `Rigid2::transform_vector`,
//!   `Rigid2::matrix`, `Rigid2::try_inverse`, `Rigid2::apply_homog`, `Rigid2::try_apply_point`,
//!   `Rigid2::apply_line`, `Rigid2::mul`, `Rigid2::from`, `Rigid2::try_narrow`.
//! - `Similarity2`: `Similarity2::try_new`, `Similarity2::identity`, `Similarity2::default`,
//!   `Similarity2::scale`, `Similarity2::rotation`, `Similarity2::translation`,
//!   `Similarity2::compose`, `Similarity2::transform_point`, `Similarity2::transform_vector`,
//!   `Similarity2::matrix`, `Similarity2::try_inverse`, `Similarity2::apply_homog`,
//!   `Similarity2::try_apply_point`, `Similarity2::apply_line`, `Similarity2::try_compose`,
//!   `Similarity2::mul`, `Similarity2::from`, `Similarity2::try_narrow`.
//! - `Affine2`: `Affine2::try_new`, `Affine2::identity`, `Affine2::default`,
//!   `Affine2::linear`, `Affine2::translation`, `Affine2::compose`, `Affine2::transform_point`,
//!   `Affine2::transform_vector`, `Affine2::determinant`, `Affine2::matrix`,
//!   `Affine2::try_inverse`, `Affine2::apply_homog`, `Affine2::try_apply_point`,
//!   `Affine2::apply_line`, `Affine2::try_compose`, `Affine2::mul`, `Affine2::from`,
//!   `Affine2::try_narrow`.
//! - `Homography2`: `Homography2::try_from_matrix`, `Homography2::is_affine`,
//!   `Homography2::compose`, `Homography2::identity`, `Homography2::default`,
//!   `Homography2::matrix`, `Homography2::try_inverse`, `Homography2::apply_homog`,
//!   `Homography2::try_apply_point`, `Homography2::apply_line`, `Homography2::try_compose`,
//!   `Homography2::mul`, `Homography2::from`, `Homography2::try_narrow`.
//! - `Transform2` (generic contract, every class): `Transform2::identity`,
//!   `Transform2::matrix`, `Transform2::compose`, `Transform2::try_inverse`,
//!   `Transform2::apply_homog`, `Transform2::try_apply_point`, `Transform2::apply_line`,
//!   `Transform2::try_compose`; `TryNarrow::try_narrow` (all ten pairs).
//! - `Translation3` (`transform3_all`): `Translation3::new`, `Translation3::from_vector`,
//!   `Translation3::identity`, `Translation3::default`, `Translation3::inverse`,
//!   `Translation3::compose`, `Translation3::transform_point`,
//!   `Translation3::transform_vector`, `Translation3::matrix`, `Translation3::try_inverse`,
//!   `Translation3::apply_homog`, `Translation3::try_apply_point`,
//!   `Translation3::apply_plane`, `Translation3::mul`, `Translation3::from`.
//! - `Rigid3`: `Rigid3::new`, `Rigid3::identity`, `Rigid3::default`, `Rigid3::from_rvec_tvec`,
//!   `Rigid3::try_from_rvec_tvec`, `Rigid3::rvec`, `Rigid3::tvec`, `Rigid3::inverse`,
//!   `Rigid3::compose`, `Rigid3::transform_point`, `Rigid3::transform_vector`,
//!   `Rigid3::inverse_transform_point`, `Rigid3::renormalize`, `Rigid3::matrix`,
//!   `Rigid3::try_inverse`, `Rigid3::apply_homog`, `Rigid3::try_apply_point`,
//!   `Rigid3::apply_plane`, `Rigid3::from`, `Rigid3::mul`, `Rigid3::try_narrow`.
//! - `Similarity3`: `Similarity3::try_new`, `Similarity3::identity`, `Similarity3::default`,
//!   `Similarity3::scale`, `Similarity3::rotation`, `Similarity3::translation`,
//!   `Similarity3::linear`, `Similarity3::compose`, `Similarity3::transform_point`,
//!   `Similarity3::transform_vector`, `Similarity3::renormalize`, `Similarity3::matrix`,
//!   `Similarity3::try_inverse`, `Similarity3::apply_homog`, `Similarity3::try_apply_point`,
//!   `Similarity3::apply_plane`, `Similarity3::mul`, `Similarity3::from`,
//!   `Similarity3::try_narrow`.
//! - `Affine3`: `Affine3::try_new`, `Affine3::identity`, `Affine3::default`,
//!   `Affine3::linear`, `Affine3::translation`, `Affine3::compose`, `Affine3::transform_point`,
//!   `Affine3::transform_vector`, `Affine3::try_inverse_with_rcond`, `Affine3::matrix`,
//!   `Affine3::try_inverse`, `Affine3::apply_homog`, `Affine3::try_apply_point`,
//!   `Affine3::apply_plane`, `Affine3::mul`, `Affine3::from`, `Affine3::try_narrow`.
//! - `Projective3`: `Projective3::try_from_matrix`, `Projective3::identity`,
//!   `Projective3::default`, `Projective3::as_matrix`, `Projective3::compose`,
//!   `Projective3::try_transform_point`, `Projective3::matrix`, `Projective3::try_inverse`,
//!   `Projective3::apply_homog`, `Projective3::try_apply_point`, `Projective3::apply_plane`,
//!   `Projective3::mul`, `Projective3::from`, `Projective3::try_narrow`.
//! - `Transform3` (generic contract): `Transform3::identity`, `Transform3::matrix`,
//!   `Transform3::compose`, `Transform3::try_inverse`, `Transform3::apply_homog`,
//!   `Transform3::try_apply_point`, `Transform3::apply_plane`, `Transform3::class`.

use crate::support_total;

use obscura_core::linalg::{
    Matrix2, Matrix3, Matrix4, Point2, Point3, RCOND_FACTOR, Vector2, Vector3, norm,
    try_inverse_with_rcond,
};
use obscura_core::math::c;
use obscura_core::{
    Affine2, Affine3, Error, Homog2, Homog3, Homography2, Line2, Plane3, Projective3, Real, Rigid2,
    Rigid3, Rotation2, Rotation3, Similarity2, Similarity3, Transform2, Transform3, Translation2,
    Translation3, TryNarrow,
};
use proptest::prelude::*;
use support_total::*;

/// |‖H‖_F − 1| a stored homography or projective matrix keeps.
fn unit_norm<S: Real>(what: &str, m: impl Iterator<Item = S>) {
    let n2: f64 = m.map(|x| x.to_f64().powi(2)).sum();
    assert!(
        (n2.sqrt() - 1.0).abs() <= 16.0 * eps::<S>(),
        "{what}: ‖H‖_F = {}",
        n2.sqrt()
    );
}

fn moderate<S: Real>(v: &[S], limit: f64) -> bool {
    v.iter().all(|x| x.is_finite()) && max_abs64(v) < limit * S::MAX.to_f64()
}

/// The shared contract of every 2D class. `valid`: the value satisfies its class invariant.
fn t2_contract<S: Adv, T: Transform2<S>>(
    t: &T,
    valid: bool,
    p: &Point2<S>,
    h: &Homog2<S>,
    l: &Line2<S>,
    inv_errs: &[Error],
    compose_errs: &[Error],
) {
    let _ = (T::CLASS, T::DOF, T::PRESERVES, T::identity().matrix());
    let m = t.matrix();
    if valid {
        finite_m("matrix", &m);
    }
    let inv = t.try_inverse();
    allowed("try_inverse", &inv, inv_errs);
    if let Ok(i) = &inv
        && valid
    {
        finite_m("inverse matrix", &i.matrix());
    }
    let _ = t.compose(t);
    let tc = t.try_compose(t);
    allowed("try_compose", &tc, compose_errs);
    if let Ok(x) = &tc {
        finite_m("try_compose", &x.matrix());
    }
    let _ = (t.apply_homog(h), t.apply_line(l));
    let r = t.try_apply_point(p);
    allowed(
        "try_apply_point",
        &r,
        &[Error::AtInfinity, Error::NotFinite],
    );
    if let Ok(q) = r {
        finite("try_apply_point", [q.x, q.y]);
    }
}

/// The sign of det m, computed in f64 after scaling every row and then every column of m to a
/// largest entry of 1 (powers of two: the sign is kept, and the determinant of a regular but
/// badly scaled matrix does not underflow).
fn det_sign<S: Real>(m: &Matrix3<S>) -> f64 {
    let mut e = m.map(|x| x.to_f64());
    // Positive scalings keep the sign of the determinant (divisions: never overflow here).
    for i in 0..3 {
        let a = e.row(i).amax();
        if a > 0.0 {
            for j in 0..3 {
                e[(i, j)] /= a;
            }
        }
    }
    for j in 0..3 {
        let a = e.column(j).amax();
        if a > 0.0 {
            for i in 0..3 {
                e[(i, j)] /= a;
            }
        }
    }
    obscura_core::linalg::det3(&e).signum()
}

/// A checked homography: finite, unit norm, det > 0.
fn valid_homography2<S: Adv>(what: &str, h: &Homography2<S>) {
    let m = h.matrix();
    finite_m(what, &m);
    unit_norm(what, m.iter().copied());
    assert!(det_sign(&m) > 0.0, "{what}: det ≤ 0");
}

/// A widened homography: finite and unit norm; det > 0 unless the unit-norm form lost entries
/// to underflow (the documented limit of the widenings), which `try_inverse` then reports.
fn widened_homography2<S: Adv>(what: &str, h: &Homography2<S>) {
    let m = h.matrix();
    finite_m(what, &m);
    unit_norm(what, m.iter().copied());
    if h.try_inverse().is_ok() {
        assert!(det_sign(&m) > 0.0, "{what}: det ≤ 0");
    }
}

fn valid_affine2<S: Adv>(what: &str, a: &Affine2<S>) {
    finite_m(what, &a.linear());
    finite("translation", [a.translation().x, a.translation().y]);
}

fn valid_similarity2<S: Adv>(what: &str, s: &Similarity2<S>) {
    let k = s.scale();
    assert!(
        k > S::ZERO && k.is_finite() && k.recip().is_finite(),
        "{what}: scale {k:?}"
    );
    finite(
        what,
        [
            s.translation().x,
            s.translation().y,
            s.rotation().cos(),
            s.rotation().sin(),
        ],
    );
}

#[allow(clippy::too_many_arguments)]
fn transform2_all<S: Adv>(
    tv: Vector2<S>,
    angle: S,
    scale: S,
    a: Matrix2<S>,
    hm: Matrix3<S>,
    p: Point2<S>,
    h: Homog2<S>,
    l: Line2<S>,
    tol: S,
) {
    let basic = [
        Error::Singular,
        Error::IllConditioned,
        Error::NotFinite,
        Error::InvalidParameter,
    ];
    let rot = Rotation2::try_from_angle(angle).unwrap_or_default();
    let t_ok = all_finite([tv.x, tv.y]);
    // Translation2 and Rigid2: public fields, any value.
    let t = Translation2::from_vector(tv);
    if t_ok {
        assert_eq!(Translation2::new(tv.x, tv.y), t);
    }
    assert_eq!(Translation2::<S>::default(), Translation2::identity());
    let _ = (
        t.inverse(),
        t.compose(&t),
        t.transform_point(&p),
        t.transform_vector(&tv),
    );
    t2_contract(&t, t_ok, &p, &h, &l, &[], &[Error::NotFinite]);
    let rg = Rigid2::new(rot, tv);
    assert_eq!(Rigid2::<S>::default(), Rigid2::identity());
    let _ = (
        rg.inverse(),
        rg.compose(&rg),
        rg.transform_point(&p),
        rg.transform_vector(&tv),
    );
    t2_contract(
        &rg,
        t_ok,
        &p,
        &h,
        &l,
        &[Error::NotFinite],
        &[Error::NotFinite],
    );
    // Similarity2.
    let s = Similarity2::try_new(scale, rot, tv);
    allowed(
        "Similarity2::try_new",
        &s,
        &[Error::NotFinite, Error::InvalidParameter],
    );
    let s_ok = s.is_ok();
    let s = s.unwrap_or_default();
    if s_ok {
        valid_similarity2("Similarity2::try_new", &s);
    }
    let _ = (
        s.compose(&s),
        s.transform_point(&p),
        s.transform_vector(&tv),
    );
    t2_contract(
        &s,
        true,
        &p,
        &h,
        &l,
        &[Error::NotFinite],
        &[Error::NotFinite],
    );
    if let Ok(i) = s.try_inverse() {
        valid_similarity2("Similarity2 inverse", &i);
    }
    if let Ok(x) = s.try_compose(&s) {
        valid_similarity2("Similarity2 try_compose", &x);
    }
    // Affine2.
    let af = Affine2::try_new(a, tv);
    allowed(
        "Affine2::try_new",
        &af,
        &[Error::NotFinite, Error::Singular, Error::IllConditioned],
    );
    if let Ok(x) = af {
        valid_affine2("Affine2::try_new", &x);
        let (_, rcond) = try_inverse_with_rcond(&x.linear()).expect("accepted A is invertible");
        assert!(rcond >= c::<S>(RCOND_FACTOR) * S::EPSILON);
    }
    let af = af.unwrap_or_default();
    let _ = (
        af.compose(&af),
        af.transform_point(&p),
        af.transform_vector(&tv),
        af.determinant(),
    );
    t2_contract(&af, true, &p, &h, &l, &basic, &basic);
    if let Ok(i) = af.try_inverse() {
        valid_affine2("Affine2 inverse", &i);
    }
    // Homography2.
    let hg = Homography2::try_from_matrix(&hm);
    allowed(
        "Homography2::try_from_matrix",
        &hg,
        &[Error::NotFinite, Error::Singular],
    );
    if let Ok(x) = hg {
        valid_homography2("Homography2::try_from_matrix", &x);
        let _ = x.is_affine();
    }
    let hg = hg.unwrap_or_default();
    // compose does not re-check (a product can be numerically singular): finite only.
    finite_m("compose", &hg.compose(&hg).matrix());
    t2_contract(
        &hg,
        true,
        &p,
        &h,
        &l,
        &[Error::Singular],
        &[Error::NotFinite, Error::Singular],
    );
    if let Ok(i) = hg.try_inverse() {
        valid_homography2("Homography2 inverse", &i);
    }
    // Widenings of valid values are valid.
    if t_ok {
        widened_homography2("from Translation2", &Homography2::from(t));
        widened_homography2("from Rigid2", &Homography2::from(rg));
        valid_affine2("Affine2 from Rigid2", &Affine2::from(rg));
        valid_affine2("Affine2 from Translation2", &Affine2::from(t));
        valid_similarity2("Similarity2 from Rigid2", &Similarity2::from(rg));
        valid_similarity2("Similarity2 from Translation2", &Similarity2::from(t));
        let _ = Rigid2::from(t);
    }
    widened_homography2("from Similarity2", &Homography2::from(s));
    widened_homography2("from Affine2", &Homography2::from(af));
    valid_affine2("Affine2 from Similarity2", &Affine2::from(s));
    // Narrowings: documented errors only.
    let narrow = [
        Error::NotRepresentable,
        Error::InvalidParameter,
        Error::NotFinite,
        Error::Singular,
        Error::IllConditioned,
    ];
    let r: Result<Affine2<S>, _> = hg.try_narrow(tol);
    allowed("H→A", &r, &narrow);
    if let Ok(x) = r {
        valid_affine2("H→A", &x);
    }
    let r: Result<Similarity2<S>, _> = hg.try_narrow(tol);
    allowed("H→S", &r, &narrow);
    let r: Result<Rigid2<S>, _> = hg.try_narrow(tol);
    allowed("H→R", &r, &narrow);
    let r: Result<Translation2<S>, _> = hg.try_narrow(tol);
    allowed("H→T", &r, &narrow);
    let r: Result<Similarity2<S>, _> = af.try_narrow(tol);
    allowed("A→S", &r, &narrow);
    if let Ok(x) = r {
        valid_similarity2("A→S", &x);
    }
    let r: Result<Rigid2<S>, _> = af.try_narrow(tol);
    allowed("A→R", &r, &narrow);
    let r: Result<Translation2<S>, _> = af.try_narrow(tol);
    allowed("A→T", &r, &narrow);
    let r: Result<Rigid2<S>, _> = s.try_narrow(tol);
    allowed("S→R", &r, &narrow);
    let r: Result<Translation2<S>, _> = s.try_narrow(tol);
    allowed("S→T", &r, &narrow);
    let r: Result<Translation2<S>, _> = rg.try_narrow(tol);
    allowed("R→T", &r, &narrow);
    // All 25 products (no panic; the infallible composition does not re-check).
    let _ = (t * t, t * rg, t * s, t * af, t * hg);
    let _ = (rg * t, rg * rg, rg * s, rg * af, rg * hg);
    let _ = (s * t, s * rg, s * s, s * af, s * hg);
    let _ = (af * t, af * rg, af * s, af * af, af * hg);
    let _ = (hg * t, hg * rg, hg * s, hg * af, hg * hg);
}

fn t3_contract<S: Adv, T: Transform3<S>>(
    t: &T,
    valid: bool,
    p: &Point3<S>,
    h: &Homog3<S>,
    pl: &Plane3<S>,
    inv_errs: &[Error],
) {
    let _ = (
        T::CLASS,
        T::DOF,
        T::PRESERVES,
        T::identity().matrix(),
        t.class(),
    );
    let m = t.matrix();
    if valid {
        finite_m("matrix", &m);
    }
    let inv = t.try_inverse();
    allowed("try_inverse", &inv, inv_errs);
    if let Ok(i) = &inv
        && valid
    {
        finite_m("inverse matrix", &i.matrix());
    }
    let _ = (t.compose(t), t.apply_homog(h), t.apply_plane(pl));
    let r = t.try_apply_point(p);
    allowed(
        "try_apply_point",
        &r,
        &[Error::AtInfinity, Error::NotFinite],
    );
    if let Ok(q) = r {
        finite("try_apply_point", [q.x, q.y, q.z]);
    }
}

fn valid_projective3<S: Adv>(what: &str, h: &Projective3<S>) {
    let m = h.as_matrix();
    finite_m(what, m);
    unit_norm(what, m.iter().copied());
}

#[allow(clippy::too_many_arguments)]
fn transform3_all<S: Adv + Send>(
    tv: Vector3<S>,
    rv: Vector3<S>,
    scale: S,
    a: Matrix3<S>,
    pm: Matrix4<S>,
    p: Point3<S>,
    h: Homog3<S>,
    pl: Plane3<S>,
    tol: S,
) {
    let t_ok = all_finite([tv.x, tv.y, tv.z]);
    let t = Translation3::from_vector(tv);
    if t_ok {
        assert_eq!(Translation3::new(tv.x, tv.y, tv.z), t);
    }
    assert_eq!(Translation3::<S>::default(), Translation3::identity());
    let _ = (
        t.inverse(),
        t.compose(&t),
        t.transform_point(&p),
        t.transform_vector(&tv),
        t * p,
        t * h,
    );
    t3_contract(&t, t_ok, &p, &h, &pl, &[]);
    // Rigid3 from rvec/tvec.
    let r = Rigid3::try_from_rvec_tvec(&rv, &tv);
    allowed("try_from_rvec_tvec", &r, &[Error::NotFinite]);
    let rigid_ok = r.is_ok();
    assert_eq!(rigid_ok, t_ok && all_finite([rv.x, rv.y, rv.z]));
    let rg = Rigid3::from_rvec_tvec(&rv, &tv);
    if let Ok(x) = r {
        finite_m("Rigid3 rotation", x.rotation.matrix());
        let lg = x.rvec();
        finite("rvec", [lg.x, lg.y, lg.z]);
        let _ = x.tvec();
    }
    assert_eq!(Rigid3::<S>::default(), Rigid3::identity());
    let _ = (
        rg.inverse(),
        rg.compose(&rg),
        rg.transform_point(&p),
        rg.transform_vector(&tv),
    );
    let _ = (
        rg.inverse_transform_point(&p),
        rg.renormalize(),
        rg.rvec(),
        rg * p,
        rg * h,
    );
    t3_contract(&rg, rigid_ok, &p, &h, &pl, &[Error::NotFinite]);
    let rot = r.map(|x| x.rotation).unwrap_or_default();
    // Similarity3.
    let s = Similarity3::try_new(scale, rot, tv);
    allowed(
        "Similarity3::try_new",
        &s,
        &[Error::NotFinite, Error::InvalidParameter],
    );
    let s = s.unwrap_or_default();
    assert!(s.scale() > S::ZERO && s.scale().is_finite() && s.scale().recip().is_finite());
    let _ = (
        s.rotation(),
        s.translation(),
        s.linear(),
        s.compose(&s),
        s.transform_point(&p),
    );
    let _ = (s.transform_vector(&tv), s.renormalize(), s * p, s * h);
    t3_contract(
        &s,
        true,
        &p,
        &h,
        &pl,
        &[Error::InvalidParameter, Error::NotFinite],
    );
    // Affine3.
    let af = Affine3::try_new(a, tv);
    allowed(
        "Affine3::try_new",
        &af,
        &[Error::NotFinite, Error::Singular, Error::IllConditioned],
    );
    let af = af.unwrap_or_default();
    finite_m("Affine3 linear", af.linear());
    let _ = (
        af.translation(),
        af.compose(&af),
        af.transform_point(&p),
        af.transform_vector(&tv),
    );
    let _ = (af * p, af * h);
    let inv_errs = [Error::Singular, Error::IllConditioned, Error::NotFinite];
    let ir = af.try_inverse_with_rcond();
    allowed("try_inverse_with_rcond", &ir, &inv_errs);
    if let Ok((i, rc)) = ir {
        finite_m("Affine3 inverse", i.linear());
        assert!(rc.is_finite() && rc > S::ZERO);
    }
    t3_contract(&af, true, &p, &h, &pl, &inv_errs);
    // Projective3.
    let pr = Projective3::try_from_matrix(&pm);
    allowed(
        "Projective3::try_from_matrix",
        &pr,
        &[Error::NotFinite, Error::Singular],
    );
    if let Ok(x) = pr {
        valid_projective3("Projective3::try_from_matrix", &x);
    }
    let pr = pr.unwrap_or_default();
    let _ = (pr.compose(&pr), pr * h);
    let r = pr.try_transform_point(&p);
    allowed(
        "try_transform_point",
        &r,
        &[Error::AtInfinity, Error::NotFinite],
    );
    t3_contract(&pr, true, &p, &h, &pl, &[Error::Singular]);
    if let Ok(i) = pr.try_inverse() {
        valid_projective3("Projective3 inverse", &i);
    }
    // Widenings.
    if t_ok {
        valid_projective3("from Translation3", &Projective3::from(t));
    }
    if rigid_ok {
        valid_projective3("from Rigid3", &Projective3::from(rg));
        let _ = (
            Rigid3::from(t),
            Similarity3::from(t),
            Affine3::from(t),
            Affine3::from(rg),
        );
        let _ = Similarity3::from(rg);
    }
    valid_projective3("from Similarity3", &Projective3::from(s));
    valid_projective3("from Affine3", &Projective3::from(af));
    let _ = Affine3::from(s);
    // Narrowings (the polar iteration of Affine → Similarity is guarded).
    let narrow = [
        Error::NotRepresentable,
        Error::InvalidParameter,
        Error::NotFinite,
        Error::Singular,
        Error::IllConditioned,
    ];
    let r: Result<Affine3<S>, _> = pr.try_narrow(tol);
    allowed("P→A", &r, &narrow);
    let r = guarded("P→S", move || {
        TryNarrow::<S, Similarity3<S>>::try_narrow(&pr, tol)
    });
    allowed("P→S", &r, &narrow);
    let r = guarded("P→R", move || {
        TryNarrow::<S, Rigid3<S>>::try_narrow(&pr, tol)
    });
    allowed("P→R", &r, &narrow);
    let r = guarded("P→T", move || {
        TryNarrow::<S, Translation3<S>>::try_narrow(&pr, tol)
    });
    allowed("P→T", &r, &narrow);
    let r = guarded("A→S", move || {
        TryNarrow::<S, Similarity3<S>>::try_narrow(&af, tol)
    });
    allowed("A→S", &r, &narrow);
    if let Ok(x) = r {
        assert!(x.scale() > S::ZERO && x.scale().is_finite());
        finite_m("A→S rotation", x.rotation().matrix());
    }
    let r = guarded("A→R", move || {
        TryNarrow::<S, Rigid3<S>>::try_narrow(&af, tol)
    });
    allowed("A→R", &r, &narrow);
    let r = guarded("A→T", move || {
        TryNarrow::<S, Translation3<S>>::try_narrow(&af, tol)
    });
    allowed("A→T", &r, &narrow);
    let r: Result<Rigid3<S>, _> = s.try_narrow(tol);
    allowed("S→R", &r, &narrow);
    let r: Result<Translation3<S>, _> = s.try_narrow(tol);
    allowed("S→T", &r, &narrow);
    let r: Result<Translation3<S>, _> = rg.try_narrow(tol);
    allowed("R→T", &r, &narrow);
    // All 25 products.
    let _ = (t * t, t * rg, t * s, t * af, t * pr);
    let _ = (rg * t, rg * rg, rg * s, rg * af, rg * pr);
    let _ = (s * t, s * rg, s * s, s * af, s * pr);
    let _ = (af * t, af * rg, af * s, af * af, af * pr);
    let _ = (pr * t, pr * rg, pr * s, pr * af, pr * pr);
    let _ = norm(&Vector3::new(S::ONE, S::ONE, S::ONE));
    let _ = Rotation3::<S>::identity();
    let _ = moderate(&[S::ONE], 1.0);
}

macro_rules! suite {
    ($m:ident, $s:ty) => {
        mod $m {
            use super::*;
            type S = $s;
            proptest! {
                #![proptest_config(config())]

                #[test]
                fn transform2_all_prop(
                    tv in vec2::<S>(), angle in scalar::<S>(), scale in scalar::<S>(), a in mat2::<S>(),
                    hm in mat3::<S>(), p in pt2::<S>(), h in array::<S, 3>(), l in array::<S, 3>(),
                    tol in scalar::<S>(),
                ) {
                    transform2_all::<S>(
                        tv, angle, scale, a, hm, p, Homog2::new(h[0], h[1], h[2]),
                        Line2::new(l[0], l[1], l[2]), tol,
                    );
                }

                #[test]
                fn transform3_all_prop(
                    tv in vec3::<S>(), rv in vec3::<S>(), scale in scalar::<S>(), a in mat3::<S>(),
                    pm in mat4::<S>(), p in pt3::<S>(), h in array::<S, 4>(), pl in array::<S, 4>(),
                    tol in scalar::<S>(),
                ) {
                    transform3_all::<S>(
                        tv, rv, scale, a, pm, p, Homog3::new(h[0], h[1], h[2], h[3]),
                        Plane3::new(pl[0], pl[1], pl[2], pl[3]), tol,
                    );
                }
            }
        }
    };
}

suite!(f32_suite, f32);
suite!(f64_suite, f64);
