//! Property suite of the pinhole camera, run for f32 and f64: round trips, unit rays, the
//! behind-camera and overflow rules (hard-cases PROJ-1, PROJ-2, F32-4), every analytic
//! Jacobian against central differences (worst relative error printed), K and K⁻¹, and the
//! field of view from edge rays against the closed form.
//!
//! References are independent of the code under test: exact identities, the f64
//! instantiation for f32 (≈ 2⁻²⁹ more precise), closed forms with `std`'s f64 functions, and
//! central differences in f64.

use crate::support_optics;

use obscura_core::camera::fov::FieldOfView;
use obscura_core::camera::pinhole::Pinhole;
use obscura_core::linalg::{Matrix3, Point2, Point3, max_abs, norm};
use obscura_core::{Error, Real};
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use support_optics::{Dd, Worst, central_difference};

/// Camera parameters (fx, fy, cx, cy, skew): focal lengths 50–20000 px, principal points on
/// a 4000 × 3000 sensor, skew zero half of the time.
fn camera() -> impl Strategy<Value = [f64; 5]> {
    (
        50.0..20000.0f64,
        0.9..1.1f64,
        0.0..4000.0f64,
        0.0..3000.0f64,
        prop_oneof![Just(0.0), -5.0..5.0f64],
    )
        .prop_map(|(fx, r, cx, cy, s)| [fx, fx * r, cx, cy, s])
}

/// The camera in `S` and the f64 camera with exactly the same (S-rounded) parameters.
fn cams<S: Real>(k: [f64; 5]) -> (Pinhole<S>, Pinhole<f64>) {
    let ks = k.map(S::from_f64);
    let k64 = ks.map(Real::to_f64);
    (
        Pinhole::try_from_params(ks).expect("valid camera"),
        Pinhole::try_from_params(k64).expect("valid camera"),
    )
}

fn eps<S: Real>() -> f64 {
    S::EPSILON.to_f64()
}

fn p2<S: Real>(x: f64, y: f64) -> Point2<S> {
    Point2::new(S::from_f64(x), S::from_f64(y))
}

/// normalised → pixel → normalised returns the point to a few ε of the pixel's magnitude.
fn normalized_round_trip<S: Real>(k: [f64; 5], x: f64, y: f64) -> Result<(), TestCaseError> {
    let (cam, _) = cams::<S>(k);
    let n = p2::<S>(x, y);
    let back = cam
        .normalized_from_pixel(&cam.pixel_from_normalized(&n).expect("finite"))
        .expect("finite");
    let (fx, fy) = (cam.fx().to_f64(), cam.fy().to_f64());
    let (nx, ny) = (n.x.to_f64(), n.y.to_f64());
    let su = (fx * nx).abs() + (cam.skew().to_f64() * ny).abs() + cam.cx().to_f64().abs();
    let sv = (fy * ny).abs() + cam.cy().to_f64().abs();
    let ey = (back.y - n.y).abs().to_f64() / (eps::<S>() * sv / fy);
    let ex = (back.x - n.x).abs().to_f64() / (eps::<S>() * (su + sv) / fx);
    prop_assert!(ex <= 8.0 && ey <= 8.0, "ex {ex}, ey {ey}");
    Ok(())
}

/// pixel → unit ray → pixel, to a few ε of the pixel's magnitude; the ray is unit, in front,
/// and through the normalised point.
fn ray_round_trip<S: Real>(k: [f64; 5], u: f64, v: f64) -> Result<f64, TestCaseError> {
    let (cam, cam64) = cams::<S>(k);
    let px = p2::<S>(u, v);
    let ray = cam.ray_from_pixel(&px).expect("finite");
    prop_assert!(ray.z > S::ZERO);
    let unit_err = (norm(&ray).to_f64() - 1.0).abs() / eps::<S>();
    prop_assert!(unit_err <= 4.0, "|ray| - 1 = {unit_err} eps");
    // Direction against the f64 normalised point of the same pixel.
    let n = cam64
        .normalized_from_pixel(&Point2::new(px.x.to_f64(), px.y.to_f64()))
        .expect("finite");
    let r = [ray.x.to_f64(), ray.y.to_f64(), ray.z.to_f64()];
    let len = (n.x * n.x + n.y * n.y + 1.0).sqrt();
    let dir_err = (r[0] - n.x / len)
        .abs()
        .max((r[1] - n.y / len).abs())
        .max((r[2] - 1.0 / len).abs());
    prop_assert!(
        dir_err <= 4.0 * eps::<S>(),
        "ray direction off by {dir_err}"
    );
    let back = cam.project(&Point3::from(ray)).expect("in front");
    let scale = u.abs() + v.abs() + (u - k[2]).abs() + (v - k[3]).abs();
    let e = max_diff(&back, &px) / (eps::<S>() * scale);
    prop_assert!(e <= 8.0, "round trip: {e} eps*scale");
    // Any positive multiple of the ray projects to the same pixel.
    let far = cam
        .project(&Point3::from(ray * S::from_f64(1.0e3)))
        .expect("in front");
    let e_far = max_diff(&far, &px) / (eps::<S>() * scale);
    prop_assert!(e_far <= 16.0, "scaled ray: {e_far}");
    Ok(e)
}

/// max(|a.x − b.x|, |a.y − b.y|) in f64.
fn max_diff<S: Real>(a: &Point2<S>, b: &Point2<S>) -> f64 {
    (a.x - b.x).abs().max((a.y - b.y).abs()).to_f64()
}

/// F32-4: the round trip at (4000, 3000) with c = (2000, 1500), any focal length, through
/// the accurate and the plain projection, and at random pixels of the sensor.
fn quantisation_round_trip<S: Real>(
    f: f64,
    u: f64,
    v: f64,
    worst: &mut [Worst; 3],
) -> Result<(), TestCaseError> {
    let (cam, _) = cams::<S>([f, f, 2000.0, 1500.0, 0.0]);
    let [accurate, plain, anywhere] = worst;
    for (px, with_accurate) in [(p2::<S>(4000.0, 3000.0), true), (p2::<S>(u, v), false)] {
        let ray = cam.ray_from_pixel(&px).expect("ray");
        let p = Point3::from(ray);
        let ctx = (f, px.x.to_f64(), px.y.to_f64());
        let back = cam.project(&p).expect("in front");
        let acc = cam.project_accurate(&p).expect("in front");
        if with_accurate {
            accurate.add(max_diff(&acc, &px), ctx);
            plain.add(max_diff(&back, &px), ctx);
        } else {
            anywhere.add(max_diff(&acc, &px), ctx);
        }
    }
    Ok(())
}

/// project_accurate is within 1 ulp of the exact projection of the binary inputs
/// (double-double reference), and project within a few ε of the pixel's scale.
fn accurate_projection<S: Real>(k: [f64; 5], p: [f64; 3]) -> Result<f64, TestCaseError> {
    let (cam, cam64) = cams::<S>(k);
    let ps = Point3::new(S::from_f64(p[0]), S::from_f64(p[1]), S::from_f64(p[2]));
    let [fx, fy, cx, cy, sk] = cam64.params().map(Dd::from);
    let [x, y, z] = [ps.x, ps.y, ps.z].map(|c| Dd::from(c.to_f64()));
    let (xn, yn) = (x.div(z), y.div(z));
    let u = fx.mul(xn).add(sk.mul(yn)).add(cx).value();
    let v = fy.mul(yn).add(cy).value();
    let acc = cam.project_accurate(&ps).expect("in front");
    let mut worst_ulps = 0.0_f64;
    for (got, r) in [(acc.x, u), (acc.y, v)] {
        let unit = S::from_f64(r).ulp().to_f64();
        let e = (got.to_f64() - r).abs() / unit;
        prop_assert!(e <= 1.0, "project_accurate {e} ulp off");
        worst_ulps = worst_ulps.max(e);
    }
    let plain = cam.project(&ps).expect("in front");
    let scale = u.abs().max(v.abs()) + cx.value().abs() + cy.value().abs();
    prop_assert!(
        ((plain.x.to_f64() - u)
            .abs()
            .max((plain.y.to_f64() - v).abs()))
            <= 4.0 * eps::<S>() * scale
    );
    Ok(worst_ulps)
}

/// PROJ-1: every point with Z ≤ 0 is BehindCamera (also through the Jacobian variant).
fn behind_camera<S: Real>(k: [f64; 5], x: f64, y: f64, z: f64) -> Result<(), TestCaseError> {
    let (cam, _) = cams::<S>(k);
    let p = Point3::new(S::from_f64(x), S::from_f64(y), S::from_f64(z));
    prop_assert_eq!(cam.project(&p), Err(Error::BehindCamera));
    prop_assert_eq!(
        cam.project_with_jacobian(&p).err(),
        Some(Error::BehindCamera)
    );
    Ok(())
}

/// PROJ-2: arbitrary bit patterns (NaN, ±∞, subnormals, huge values) never give an Ok
/// non-finite result, and the errors are the documented ones.
fn never_non_finite<S: Real>(k: [f64; 5], bits: [u64; 3]) -> Result<(), TestCaseError> {
    let (cam, _) = cams::<S>(k);
    let [x, y, z] = bits.map(|b| S::from_f64(f64::from_bits(b)));
    let p = Point3::new(x, y, z);
    let finite = x.is_finite() && y.is_finite() && z.is_finite();
    match cam.project(&p) {
        Ok(px) => prop_assert!(px.x.is_finite() && px.y.is_finite() && z > S::ZERO),
        Err(Error::NotFinite) => {}
        Err(Error::BehindCamera) => prop_assert!(finite && !(z > S::ZERO)),
        Err(e) => prop_assert!(false, "unexpected {e:?}"),
    }
    if let Ok((px, j)) = cam.project_with_jacobian(&p) {
        prop_assert!(px.x.is_finite() && px.y.is_finite());
        prop_assert!(j.iter().all(|v| v.is_finite()));
    }
    let q = Point2::new(x, y);
    for r in [cam.normalized_from_pixel(&q), cam.pixel_from_normalized(&q)]
        .into_iter()
        .flatten()
    {
        prop_assert!(r.x.is_finite() && r.y.is_finite());
    }
    if let Ok(r) = cam.ray_from_pixel(&q) {
        prop_assert!(r.iter().all(|v| v.is_finite()));
        prop_assert!((norm(&r).to_f64() - 1.0).abs() <= 4.0 * eps::<S>());
    }
    Ok(())
}

/// Relative error of an analytic Jacobian entry against a numeric one, relative to the
/// largest entry of the row (entries that are exactly 0 by structure included).
fn jac_err(analytic: f64, numeric: f64, row_scale: f64) -> f64 {
    (analytic - numeric).abs() / row_scale.max(f64::MIN_POSITIVE)
}

/// Every analytic Jacobian of the camera against central differences of the f64 camera.
fn jacobians<S: Real>(
    k: [f64; 5],
    p: [f64; 3],
    worst: &mut [Worst; 5],
) -> Result<(), TestCaseError> {
    let (cam, cam64) = cams::<S>(k);
    let ps = p.map(S::from_f64);
    let p64 = ps.map(Real::to_f64);
    let k64 = cam64.params();

    // d(u, v)/d(X, Y, Z).
    let (_, j) = cam
        .project_with_jacobian(&Point3::new(ps[0], ps[1], ps[2]))
        .expect("in front");
    let f = |q: &[f64; 3]| {
        cam64
            .project(&Point3::new(q[0], q[1], q[2]))
            .ok()
            .map(|x| [x.x, x.y])
    };
    let numeric: Vec<[f64; 2]> = (0..3)
        .map(|i| central_difference(f, &p64, i, p64[2].abs()).expect("in front"))
        .collect();
    for row in 0..2 {
        let scale = (0..3).map(|c| numeric[c][row].abs()).fold(0.0, f64::max);
        for col in 0..3 {
            worst[0].add(
                jac_err(j[(row, col)].to_f64(), numeric[col][row], scale),
                (k, p),
            );
        }
    }

    let n = Point2::new(p64[0] / p64[2], p64[1] / p64[2]);
    let ns = Point2::new(S::from_f64(n.x), S::from_f64(n.y));
    let n64 = Point2::new(ns.x.to_f64(), ns.y.to_f64());
    // d(u, v)/d(params) at the normalised point.
    let jp = cam.d_pixel_d_params(&ns);
    let fp = |q: &[f64; 5]| {
        let c = Pinhole::try_from_params(*q).ok()?;
        c.pixel_from_normalized(&n64).ok().map(|x| [x.x, x.y])
    };
    // d(u, v)/d(x, y).
    let jn = cam.d_pixel_d_normalized();
    let fnorm = |q: &[f64; 2]| {
        cam64
            .pixel_from_normalized(&Point2::new(q[0], q[1]))
            .ok()
            .map(|x| [x.x, x.y])
    };
    // d(x, y)/d(u, v) and d(x, y)/d(params) at the pixel of the point.
    let px64 = cam64.pixel_from_normalized(&n64).expect("finite");
    let pxs = Point2::new(S::from_f64(px64.x), S::from_f64(px64.y));
    let px64 = Point2::new(pxs.x.to_f64(), pxs.y.to_f64());
    let jinv = cam.d_normalized_d_pixel().expect("finite");
    let finv = |q: &[f64; 2]| {
        cam64
            .normalized_from_pixel(&Point2::new(q[0], q[1]))
            .ok()
            .map(|x| [x.x, x.y])
    };
    let jq = cam.d_normalized_d_params(&pxs).expect("finite");
    let fq = |q: &[f64; 5]| {
        let c = Pinhole::try_from_params(*q).ok()?;
        c.normalized_from_pixel(&px64).ok().map(|x| [x.x, x.y])
    };
    // Steps of at least 1e3·ε^(1/3) (≈ 6e-3): these maps are linear (or, for the focal
    // lengths, smooth on the scale of fx ≥ 50), so a larger step only shrinks the rounding
    // error of the difference quotient.
    let num_p: Vec<[f64; 2]> = (0..5)
        .map(|i| central_difference(fp, &k64, i, 1.0e3).expect("finite"))
        .collect();
    let num_n: Vec<[f64; 2]> = (0..2)
        .map(|i| central_difference(fnorm, &[n64.x, n64.y], i, 1.0e3).expect("finite"))
        .collect();
    let num_inv: Vec<[f64; 2]> = (0..2)
        .map(|i| central_difference(finv, &[px64.x, px64.y], i, 1.0e3).expect("finite"))
        .collect();
    let num_q: Vec<[f64; 2]> = (0..5)
        .map(|i| central_difference(fq, &k64, i, 1.0e3).expect("finite"))
        .collect();
    for row in 0..2 {
        let check = |w: &mut Worst, cols: usize, a: &dyn Fn(usize) -> f64, num: &[[f64; 2]]| {
            let scale = (0..cols).map(|c| num[c][row].abs()).fold(0.0, f64::max);
            for c in 0..cols {
                w.add(jac_err(a(c), num[c][row], scale), (k, p, row, c));
            }
        };
        let [_, w_params, w_norm, w_inv, w_q] = &mut *worst;
        check(w_params, 5, &|c| jp[(row, c)].to_f64(), &num_p);
        check(w_norm, 2, &|c| jn[(row, c)].to_f64(), &num_n);
        check(w_inv, 2, &|c| jinv[(row, c)].to_f64(), &num_inv);
        check(w_q, 5, &|c| jq[(row, c)].to_f64(), &num_q);
    }
    Ok(())
}

/// K·K⁻¹ = I; K round-trips through `try_from_matrix`, also scaled by a power of two.
fn intrinsic_matrix<S: Real>(k: [f64; 5]) -> Result<(), TestCaseError> {
    let (cam, _) = cams::<S>(k);
    let km = cam.matrix();
    let id = km * cam.try_inverse_matrix().expect("finite");
    // Entries of K·K⁻¹ carry rounding of |cx|·(1/fx)-sized products.
    // The (0, 2) and (1, 2) entries of K·K⁻¹ cancel terms of magnitude |cx| and |cy|.
    let scale = 1.0 + cam.cx().to_f64().abs() + cam.cy().to_f64().abs();
    let e = max_abs(&(id - Matrix3::identity())).to_f64() / (eps::<S>() * scale);
    prop_assert!(e <= 8.0, "K K^-1 - I: {e} eps");
    prop_assert_eq!(Pinhole::try_from_matrix(&km), Ok(cam));
    prop_assert_eq!(Pinhole::try_from_matrix(&(km * S::from_f64(4.0))), Ok(cam));
    let mut bad = km;
    bad[(1, 0)] = S::from_f64(1e-3);
    prop_assert_eq!(Pinhole::try_from_matrix(&bad), Err(Error::NotRepresentable));
    Ok(())
}

/// Invalid parameters are rejected.
fn invalid_params<S: Real>(k: [f64; 5], which: usize, bad: f64) -> Result<(), TestCaseError> {
    let mut ks = k.map(S::from_f64);
    let b = S::from_f64(bad);
    // Focal lengths must be > 0 and finite; the rest finite.
    let rejects = if which < 2 {
        !(b > S::ZERO && b.is_finite())
    } else {
        !b.is_finite()
    };
    ks[which] = b;
    prop_assert_eq!(Pinhole::try_from_params(ks).is_err(), rejects);
    Ok(())
}

/// The field of view from edge rays against closed forms: the centred camera equals
/// `FieldOfView::try_from_sensor`; an off-centre one (no skew) equals
/// atan((cx + ½)/fx) + atan((W − ½ − cx)/fx) per axis (std f64 atan as the reference).
fn field_of_view<S: Real>(f: f64, w: f64, h: f64, ox: f64, oy: f64) -> Result<(), TestCaseError> {
    let (w, h) = (w.round(), h.round());
    let cam = Pinhole::<S>::try_new(
        S::from_f64(f),
        S::from_f64(f),
        S::from_f64((w - 1.0) / 2.0),
        S::from_f64((h - 1.0) / 2.0),
        S::ZERO,
    )
    .expect("camera");
    let (ws, hs) = (S::from_f64(w), S::from_f64(h));
    let a = cam.field_of_view(ws, hs).expect("fov");
    let b = FieldOfView::try_from_sensor(ws, hs, cam.fx()).expect("fov");
    let tol = 8.0 * eps::<S>() * 4.0;
    prop_assert!((a.horizontal - b.horizontal).abs().to_f64() <= tol);
    prop_assert!((a.vertical - b.vertical).abs().to_f64() <= tol);
    prop_assert!((a.diagonal - b.diagonal).abs().to_f64() <= tol);
    // Off-centre principal point.
    let (cx, cy) = (S::from_f64(ox * w), S::from_f64(oy * h));
    let cam = Pinhole::<S>::try_new(cam.fx(), cam.fy(), cx, cy, S::ZERO).expect("camera");
    let a = cam.field_of_view(ws, hs).expect("fov");
    let (fx, cx, cy) = (cam.fx().to_f64(), cx.to_f64(), cy.to_f64());
    let hor = ((cx + 0.5) / fx).atan() + ((w - 0.5 - cx) / fx).atan();
    let fy = cam.fy().to_f64();
    let ver = ((cy + 0.5) / fy).atan() + ((h - 0.5 - cy) / fy).atan();
    prop_assert!(
        (a.horizontal.to_f64() - hor).abs() <= tol,
        "{} vs {hor}",
        a.horizontal
    );
    prop_assert!(
        (a.vertical.to_f64() - ver).abs() <= tol,
        "{} vs {ver}",
        a.vertical
    );
    Ok(())
}

macro_rules! pinhole_suite {
    ($m:ident, $S:ty) => {
        mod $m {
            use super::*;

            type S = $S;

            proptest! {
                #![proptest_config(ProptestConfig { cases: 1024, failure_persistence: None, ..ProptestConfig::default() })]

                #[test]
                fn normalized_round_trip_holds(k in camera(), x in -4.0..4.0f64, y in -4.0..4.0f64) {
                    normalized_round_trip::<S>(k, x, y)?;
                }

                #[test]
                fn ray_round_trip_holds(k in camera(), u in -1.0e4..1.0e4f64, v in -1.0e4..1.0e4f64) {
                    ray_round_trip::<S>(k, u, v)?;
                }

                #[test]
                fn accurate_projection_within_one_ulp(
                    k in camera(),
                    x in -3.0..3.0f64,
                    y in -3.0..3.0f64,
                    z in prop_oneof![1.0e-3..1.0e3f64, (-12.0..12.0f64).prop_map(|e| 10f64.powf(e))],
                ) {
                    accurate_projection::<S>(k, [x * z, y * z, z])?;
                }

                #[test]
                fn behind_camera_is_an_error(
                    k in camera(),
                    x in -1.0e6..1.0e6f64,
                    y in -1.0e6..1.0e6f64,
                    z in prop_oneof![Just(0.0), Just(-0.0), -1.0e6..0.0f64],
                ) {
                    behind_camera::<S>(k, x, y, z)?;
                }

                #[test]
                fn never_non_finite_holds(k in camera(), bits in any::<[u64; 3]>()) {
                    never_non_finite::<S>(k, bits)?;
                }

                #[test]
                fn intrinsic_matrix_round_trips(k in camera()) {
                    intrinsic_matrix::<S>(k)?;
                }

                #[test]
                fn invalid_params_rejected(
                    k in camera(),
                    which in 0usize..5,
                    bad in prop_oneof![
                        Just(0.0), Just(-0.0), Just(-1.0), Just(f64::NAN),
                        Just(f64::INFINITY), Just(f64::NEG_INFINITY), -1.0e3..1.0e3f64,
                    ],
                ) {
                    invalid_params::<S>(k, which, bad)?;
                }

                #[test]
                fn field_of_view_matches_closed_form(
                    f in 100.0..5000.0f64,
                    w in 16.0..8000.0f64,
                    h in 16.0..6000.0f64,
                    ox in -0.5..1.5f64,
                    oy in -0.5..1.5f64,
                ) {
                    field_of_view::<S>(f, w, h, ox, oy)?;
                }
            }

            /// The worst round-trip error over a deterministic sample, reported.
            #[test]
            fn ray_round_trip_worst_reported() {
                let mut worst = Worst::new(concat!(stringify!($S), " pixel->ray->pixel: max err / (eps*scale)"), 8.0);
                let mut runner = proptest::test_runner::TestRunner::deterministic();
                let strategy = (camera(), -1.0e4..1.0e4f64, -1.0e4..1.0e4f64);
                for _ in 0..20000 {
                    let (k, u, v) = strategy.new_tree(&mut runner).expect("tree").current();
                    worst.add(ray_round_trip::<S>(k, u, v).expect("round trip"), (k, u, v));
                }
            }

            #[test]
            fn jacobians_match_central_differences() {
                let limit = if <S as Real>::MANTISSA_DIGITS > 24 { 1.0e-7 } else { 2.0e-6 };
                let names = ["d(u,v)/d(X,Y,Z)", "d(u,v)/d(params)", "d(u,v)/d(x,y)", "d(x,y)/d(u,v)", "d(x,y)/d(params)"];
                let mut worst = names.map(|w| Worst::new(format!("{} jacobian {w}: max rel err", stringify!($S)), limit));
                let mut runner = proptest::test_runner::TestRunner::deterministic();
                let strategy = (camera(), -3.0..3.0f64, -3.0..3.0f64, 0.1..100.0f64);
                for _ in 0..2000 {
                    let (k, x, y, z) = strategy.new_tree(&mut runner).expect("tree").current();
                    jacobians::<S>(k, [x * z, y * z, z], &mut worst).expect("jacobian");
                }
            }

            #[test]
            fn f32_4_quantisation_floor() {
                let wide = <S as Real>::MANTISSA_DIGITS > 24;
                let pick = |f64_tol: f64, f32_tol: f64| if wide { f64_tol } else { f32_tol };
                let name = |what: &str| format!("{} F32-4 {what}: max px", stringify!($S));
                let mut worst = [
                    Worst::new(name("(4000, 3000) via project_accurate"), pick(1.0e-9, 3.0e-4)),
                    // 2 ulp of a coordinate in [2048, 4096): 4.88e-4.
                    Worst::new(name("(4000, 3000) via project"), pick(1.0e-9, 4.9e-4)),
                    // Anywhere on the sensor, accurate: 2·2⁻²⁴·|offset| + half an ulp < 3e-4.
                    Worst::new(name("anywhere on 4000x3000 via project_accurate"), pick(1.0e-9, 3.0e-4)),
                ];
                let mut runner = proptest::test_runner::TestRunner::deterministic();
                let strategy = (300.0..30000.0f64, -0.5..3999.5f64, -0.5..2999.5f64);
                for _ in 0..20000 {
                    let (f, u, v) = strategy.new_tree(&mut runner).expect("tree").current();
                    quantisation_round_trip::<S>(f, u, v, &mut worst).expect("round trip");
                }
            }
        }
    };
}

pinhole_suite!(f32_suite, f32);
pinhole_suite!(f64_suite, f64);
