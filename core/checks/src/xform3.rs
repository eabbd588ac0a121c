//! Shared checks: group `xform3` — the 3D transform hard cases XFORM-1 … XFORM-3 of
//! docs/hard-cases.md and a few cheap identities of the hierarchy (composition across classes,
//! widening, planes), on deterministic inputs with exact or closed-form references.

use crate::{Checker, eps};
use obscura_core::error::Error;
use obscura_core::homog::{Homog3, Plane3};
use obscura_core::linalg::{Matrix3, Matrix4, Point3, Vector3, max_abs};
use obscura_core::math::Real;
use obscura_core::rotation::Rotation3;
use obscura_core::transform3::{
    Affine3, Projective3, Rigid3, Similarity3, Transform3, Translation3,
};

/// XFORM-1: T⁻¹(T(p)) = p within 2·ulp(max|t|) per coordinate.
const ROUND_TRIP_ULP: f64 = 2.0;
/// XFORM-3: inverse(c·I) ∝ I, max|entry − I| ≤ 4ε after max-abs normalisation.
const SCALED_IDENTITY_LIMIT: f64 = 4.0;
/// A product of a transform and its inverse (or of widened operands) agrees with the
/// reference to this many ε times the size of the coordinates (well-conditioned inputs).
const PRODUCT_LIMIT: f64 = 32.0;

/// Runs every check of this group.
pub fn run<S: Real>(c: &mut Checker<'_>) {
    xform1::<S>(c);
    xform2::<S>(c);
    xform3::<S>(c);
    hierarchy::<S>(c);
}

/// `x` as a scalar of type `S` (rounded to nearest).
#[inline]
fn s<S: Real>(x: f64) -> S {
    S::from_f64(x)
}

fn v3<S: Real>(x: f64, y: f64, z: f64) -> Vector3<S> {
    Vector3::new(s(x), s(y), s(z))
}

fn p3<S: Real>(x: f64, y: f64, z: f64) -> Point3<S> {
    Point3::new(s(x), s(y), s(z))
}

/// max |a − b| over the coordinates, in f64, NaN-propagating.
fn max_diff<S: Real>(a: &Point3<S>, b: &Point3<S>) -> f64 {
    let d = max_abs(&(a.coords - b.coords)).to_f64();
    if d.is_nan() { f64::NAN } else { d }
}

fn xform1<S: Real>(c: &mut Checker<'_>) {
    let t = Rigid3::new(Rotation3::exp(&v3::<S>(0.0, 0.0, 0.3)), v3(1e6, 2e6, 50.0));
    let inv = t.inverse();
    let transposed = t.rotation.matrix().transpose();
    c.holds(
        "XFORM-1 inverse rotation block is bitwise Rᵀ",
        inv.rotation
            .matrix()
            .iter()
            .zip(transposed.iter())
            .all(|(a, b)| a.to_bits_u64() == b.to_bits_u64()),
    );
    let p = Point3::from(t.translation + v3(0.5, 0.25, 0.0));
    let ulp = s::<S>(2e6).ulp().to_f64();
    let y = t.transform_point(&p);
    c.le(
        "XFORM-1 T⁻¹(T(p)) = p, p = t + (0.5, 0.25, 0), in ulp(max|t|)",
        max_diff(&inv.transform_point(&y), &p) / ulp,
        ROUND_TRIP_ULP,
    );
    // Rᵀ(y − t) inherits the rounding of y = T(p) itself (½ ulp of |y| ≈ 4.2e6, twice the
    // ulp of t here), so its limit is in ulp(max|T(p)|).
    let ulp_y = max_abs(&y.coords).ulp().to_f64();
    c.le(
        "XFORM-1 Rᵀ(T(p) − t) = p, in ulp(max|T(p)|)",
        max_diff(&t.inverse_transform_point(&y), &p) / ulp_y,
        ROUND_TRIP_ULP,
    );
    let via_trait = t.try_inverse().and_then(|i| i.try_apply_point(&y));
    c.le(
        "XFORM-1 try_inverse and try_apply_point round trip, in ulp(max|t|)",
        via_trait.map_or(f64::INFINITY, |b| max_diff(&b, &p) / ulp),
        ROUND_TRIP_ULP,
    );
    let id = t * inv;
    let e = eps::<S>();
    let rot_err = max_abs(&(id.rotation.matrix() - Matrix3::identity())).to_f64();
    c.le(
        "XFORM-1 T·T⁻¹: rotation block = I (in ε)",
        rot_err / e,
        PRODUCT_LIMIT,
    );
    c.le(
        "XFORM-1 T·T⁻¹: translation = 0 (in ulp(max|t|))",
        max_abs(&id.translation).to_f64() / ulp,
        PRODUCT_LIMIT,
    );
}

fn xform2<S: Real>(c: &mut Checker<'_>) {
    let singular = Matrix3::new(
        s(1.0),
        s(2.0),
        s(3.0),
        s(2.0),
        s(4.0),
        s(6.0),
        S::ZERO,
        S::ZERO,
        S::ONE,
    );
    c.holds(
        "XFORM-2 singular affine [[1,2,3],[2,4,6],[0,0,1]] is Err(Singular)",
        Affine3::try_new(singular, Vector3::zeros()) == Err(Error::Singular),
    );
    // [[1, 1, 0], [1, 1 + δ, 0], [0, 0, 1]] with δ = 4ε (2⁻⁵⁰ in f64): cond ≈ 4/δ = 1/ε.
    let delta = S::EPSILON * s(4.0);
    let ill = Matrix3::new(
        S::ONE,
        S::ONE,
        S::ZERO,
        S::ONE,
        S::ONE + delta,
        S::ZERO,
        S::ZERO,
        S::ZERO,
        S::ONE,
    );
    c.holds(
        "XFORM-2 affine with cond ≈ 1/ε is Err(IllConditioned)",
        Affine3::try_new(ill, Vector3::zeros()) == Err(Error::IllConditioned),
    );
    // Two well-conditioned factors whose product is not: diag(1, d, 1)², d² = 250ε.
    let d = (S::EPSILON * s(250.0)).sqrt();
    let factor = Affine3::try_new(
        Matrix3::from_diagonal(&Vector3::new(S::ONE, d, S::ONE)),
        v3(1.0, 2.0, 3.0),
    );
    match factor {
        Ok(a) => {
            c.holds("XFORM-2 diag(1, √(250ε), 1) is accepted", true);
            c.holds(
                "XFORM-2 its square (rcond = 250ε) has try_inverse Err(IllConditioned)",
                (a * a).try_inverse() == Err(Error::IllConditioned),
            );
        }
        Err(_) => {
            c.holds("XFORM-2 diag(1, √(250ε), 1) is accepted", false);
        }
    }
    let well = Matrix3::<S>::new(
        s(2.0),
        s(1.0),
        s(0.0),
        s(-1.0),
        s(3.0),
        s(0.5),
        s(0.25),
        s(0.0),
        s(1.5),
    );
    let round_trip = Affine3::try_new(well, v3(4.0, -1.0, 0.5)).and_then(|a| {
        let inv = a.try_inverse()?;
        let p = p3(0.3, -2.0, 5.0);
        Ok(max_diff(&inv.transform_point(&a.transform_point(&p)), &p))
    });
    c.le(
        "XFORM-2 well-conditioned affine: A⁻¹(A(p)) = p (in ε·|p|)",
        round_trip.map_or(f64::INFINITY, |d| d / (eps::<S>() * 5.0)),
        PRODUCT_LIMIT,
    );
    let rot = Rotation3::identity();
    let zero = Vector3::zeros();
    let (tiny_ok, subnormal) = if S::MANTISSA_DIGITS > 24 {
        (1e-300, 1e-310)
    } else {
        (1e-30, 1e-40)
    };
    c.holds(
        "XFORM-2 similarity scale 0 is Err(InvalidParameter)",
        Similarity3::try_new(S::ZERO, rot, zero) == Err(Error::InvalidParameter),
    );
    c.holds(
        "XFORM-2 similarity scale subnormal (1/s = ∞) is Err(InvalidParameter)",
        Similarity3::try_new(s(subnormal), rot, zero) == Err(Error::InvalidParameter),
    );
    c.holds(
        "XFORM-2 similarity scale negative, NaN or ∞ is Err(InvalidParameter)",
        [s::<S>(-1.0), S::NAN, S::INFINITY]
            .iter()
            .all(|&k| Similarity3::try_new(k, rot, zero) == Err(Error::InvalidParameter)),
    );
    let tiny = Similarity3::try_new(s(tiny_ok), rot, v3(1.0, 0.0, 0.0))
        .and_then(|sim| Ok((sim, sim.try_inverse()?)));
    let inverse_scale_ok = tiny.is_ok_and(|(sim, inv)| {
        let expected = sim.scale().recip();
        inv.scale() == expected && inv.scale().is_finite()
    });
    c.holds(
        "XFORM-2 similarity scale 1e-30 (f32) / 1e-300 (f64) is Ok and inverts",
        inverse_scale_ok,
    );
}

fn xform3<S: Real>(c: &mut Checker<'_>) {
    let k = if S::MANTISSA_DIGITS > 24 {
        1e-120
    } else {
        1e-14
    };
    let e = eps::<S>();
    let h = Projective3::try_from_matrix(&Matrix4::<S>::identity().map(|x| x * s::<S>(k)));
    let err = h
        .and_then(|h| h.try_inverse())
        .map_or(f64::INFINITY, |inv: Projective3<S>| {
            let m: Matrix4<S> = inv.matrix();
            let scale = max_abs(&m);
            max_abs(&(m.map(|x| x / scale) - Matrix4::identity())).to_f64()
        });
    c.le(
        "XFORM-3 inverse(1e-14·I) (f32) / inverse(1e-120·I) (f64) ∝ I, in ε",
        err / e,
        SCALED_IDENTITY_LIMIT,
    );
    let singular = Matrix4::new(
        s(1.0),
        s(2.0),
        s(3.0),
        s(4.0),
        s(2.0),
        s(4.0),
        s(6.0),
        s(8.0),
        S::ZERO,
        S::ZERO,
        S::ONE,
        S::ZERO,
        S::ZERO,
        S::ZERO,
        S::ZERO,
        S::ONE,
    );
    c.holds(
        "XFORM-3 singular 4×4 (rows 0 and 1 proportional) is Err(Singular)",
        Projective3::try_from_matrix(&singular) == Err(Error::Singular)
            && Projective3::try_from_matrix(&(singular * s::<S>(1e-20))) == Err(Error::Singular),
    );
    // A perspective map with w' = x + 1: x = −1 maps to the plane at infinity.
    let mut m = Matrix4::<S>::identity();
    m[(3, 0)] = S::ONE;
    m[(0, 3)] = s(0.5);
    let persp = Projective3::try_from_matrix(&m);
    c.holds(
        "XFORM-3 a point mapped onto the plane at infinity is Err(AtInfinity)",
        persp.is_ok_and(|h| h.try_apply_point(&p3(-1.0, 2.0, 3.0)) == Err(Error::AtInfinity)),
    );
    // H·H⁻¹ ∝ I for a generic, well-conditioned H.
    let generic = Matrix4::<S>::new(
        s(2.0),
        s(0.5),
        s(-1.0),
        s(3.0),
        s(0.25),
        s(1.5),
        s(0.5),
        s(-2.0),
        s(-0.5),
        s(1.0),
        s(2.5),
        s(1.0),
        s(0.1),
        s(-0.2),
        s(0.3),
        s(1.0),
    );
    let err = Projective3::try_from_matrix(&generic)
        .and_then(|h| Ok((h, h.try_inverse()?)))
        .map_or(
            f64::INFINITY,
            |(h, inv): (Projective3<S>, Projective3<S>)| {
                let prod: Matrix4<S> = (h * inv).matrix();
                let scale = max_abs(&prod);
                max_abs(&(prod.map(|x| x / scale) - Matrix4::identity())).to_f64()
            },
        );
    c.le("XFORM-3 generic H: H·H⁻¹ ∝ I, in ε", err / e, PRODUCT_LIMIT);
}

/// π·x̃ (the incidence residual of a homogeneous point and a plane).
fn incidence<S: Real>(plane: &Plane3<S>, p: &Homog3<S>) -> S {
    plane.coords.dot(&p.coords)
}

fn hierarchy<S: Real>(c: &mut Checker<'_>) {
    let e = eps::<S>();
    let rigid = Rigid3::new(Rotation3::exp(&v3::<S>(0.4, -0.3, 0.2)), v3(1.0, -2.0, 0.5));
    let sim = Similarity3::try_new(
        s(1.5),
        Rotation3::exp(&v3::<S>(-0.1, 0.6, 0.0)),
        v3(0.0, 0.3, -1.0),
    );
    let trans = Translation3::new(s(0.25), s(0.5), s(-0.75));
    let p = p3::<S>(0.7, -1.1, 2.3);
    let ok = sim.is_ok_and(|sim| {
        let composed: Similarity3<S> = rigid * sim;
        let direct = rigid.transform_point(&sim.transform_point(&p));
        let as_affine: Affine3<S> = Affine3::from(rigid) * Affine3::from(sim);
        let widened = Affine3::from(composed);
        max_diff(&composed.transform_point(&p), &direct) <= PRODUCT_LIMIT * e * 4.0
            && max_abs(&(widened.linear() - as_affine.linear())).to_f64() <= PRODUCT_LIMIT * e
    });
    c.holds(
        "XFORM rigid·similarity is a similarity, = applying both; widening commutes",
        ok,
    );
    let tr: Rigid3<S> = trans * rigid;
    c.le(
        "XFORM translation·rigid as a rigid transform = applying both",
        max_diff(
            &tr.transform_point(&p),
            &trans.transform_point(&rigid.transform_point(&p)),
        ),
        PRODUCT_LIMIT * e * 4.0,
    );
    // A plane through three points maps to a plane through their images (for each class).
    let pts = [p3::<S>(1.0, 0.0, 0.0), p3(0.0, 2.0, 0.0), p3(0.0, 0.0, 3.0)];
    // The plane x + y/2 + z/3 = 1 through them.
    let plane = Plane3::new(S::ONE, s(0.5), s(1.0 / 3.0), -S::ONE);
    let persp = Projective3::try_from_matrix(&Matrix4::new(
        s(1.0),
        s(0.1),
        s(0.0),
        s(0.2),
        s(0.0),
        s(1.2),
        s(0.1),
        s(-0.3),
        s(0.1),
        s(0.0),
        s(0.9),
        s(0.4),
        s(0.05),
        s(-0.02),
        s(0.01),
        s(1.0),
    ));
    let worst = persp.map_or(f64::INFINITY, |h| {
        let mapped = h.apply_plane(&plane);
        let scale = max_abs(&mapped.coords).to_f64();
        pts.iter()
            .map(|q| {
                let img = h.apply_homog(&Homog3::from_point(q));
                incidence(&mapped, &img).to_f64().abs() / (scale * max_abs(&img.coords).to_f64())
            })
            .fold(0.0f64, |a, b| if b.is_nan() { f64::NAN } else { a.max(b) })
    });
    c.le(
        "XFORM projective: image points lie on the mapped plane (relative, in ε)",
        worst / e,
        PRODUCT_LIMIT,
    );
}
