//! Totality of `camera`: the pinhole, field of view, the thin lens, every distortion model
//! (constructed from adversarial coefficient sets: NaN, ±∞, huge, tiny, folding and pole-making
//! values as well as typical lenses), `AnyDistortion`, the undistortion options, `Camera`
//! and the world projection pipeline, in f32 and f64.
//!
//! Contract: every fallible call returns only its documented errors (and the *right* one where
//! the docs say when: `BehindCamera` exactly for finite points with Z ≤ 0, `InvalidParameter`
//! exactly for invalid intrinsics or options); every `Ok` value is finite (pixels, points, rays —
//! unit length —, Jacobians, angles in their documented ranges, valid regions with
//! non-negative radii); an undistortion returns a point inside the valid region whose
//! distortion is `Ok`, never more iterations than allowed, and terminates (wall-clock guard)
//! even with `max_iterations = u32::MAX`. For typical lenses the round trip distort ∘ undistort
//! is checked to a few ulps.
//!
//! Entry points (properties in parentheses):
//!
//! - `pinhole` (`pinhole_all`): `Pinhole::try_new`, `Pinhole::try_from_params`,
//!   `Pinhole::try_from_matrix`, `Pinhole::fx`, `Pinhole::fy`, `Pinhole::cx`, `Pinhole::cy`,
//!   `Pinhole::skew`, `Pinhole::params`, `Pinhole::matrix`, `Pinhole::try_inverse_matrix`,
//!   `Pinhole::pixel_from_normalized`, `Pinhole::normalized_from_pixel`,
//!   `Pinhole::d_pixel_d_normalized`, `Pinhole::d_pixel_d_params`,
//!   `Pinhole::d_normalized_d_pixel`, `Pinhole::d_normalized_d_params`, `Pinhole::project`,
//!   `Pinhole::project_accurate`, `Pinhole::project_with_jacobian`, `Pinhole::ray_from_pixel`,
//!   `Pinhole::field_of_view`.
//! - `fov` (`fov_all`): `fov::fov_from_focal`, `fov::focal_from_fov`,
//!   `FieldOfView::try_from_sensor`, `fov::angle_between`, `fov::one_minus_cos`,
//!   `fov::one_minus_cos_over_sq`.
//! - `thin_lens` (`thin_lens_all`): `ThinLens::try_new`, `ThinLens::focal_length`,
//!   `ThinLens::f_number`, `ThinLens::aperture_diameter`, `ThinLens::image_distance`,
//!   `ThinLens::object_distance`, `ThinLens::magnification`, `ThinLens::circle_of_confusion`,
//!   `ThinLens::blur_radius_px`, `ThinLens::hyperfocal_distance`, `ThinLens::depth_of_field`,
//!   `FarLimit::finite`, `DepthOfField::contains`, `DepthOfField::total`.
//! - `distortion` (`opencv4`, `opencv5`, `opencv8`, `opencv12`, `kannala_brandt`,
//!   `no_distortion`, `any_distortion`, `options_and_models`): `OpenCvDistortion::try_new`,
//!   `OpenCvDistortion::try_from_slice`, `OpenCvDistortion::coefficients`,
//!   `OpenCvDistortion::valid_region`, `OpenCvDistortion::is_valid`,
//!   `OpenCvDistortion::distort`, `OpenCvDistortion::distort_with_jacobians`,
//!   `OpenCvDistortion::undistort`, `OpenCvDistortion::max_squared_radius`,
//!   `OpenCvDistortion::from_precomputed_region` and `KannalaBrandt4::from_precomputed_region`
//!   (every model rebuilt from its coefficients and region equals it; a NaN radius is
//!   rejected), `KannalaBrandt4::try_new`, `KannalaBrandt4::try_from_slice`,
//!   `KannalaBrandt4::max_angle`, `KannalaBrandt4::max_distorted_angle`,
//!   `KannalaBrandt4::distorted_angle`, `KannalaBrandt4::undistort_angle`,
//!   `KannalaBrandt4::project_ray`, `KannalaBrandt4::project_ray_with_jacobians`,
//!   `KannalaBrandt4::unproject_ray`, `KannalaBrandt4::unproject_ray_with`,
//!   `KannalaBrandt4::coefficients`, `KannalaBrandt4::valid_region`,
//!   `KannalaBrandt4::is_valid`, `KannalaBrandt4::distort`,
//!   `KannalaBrandt4::distort_with_jacobians`, `KannalaBrandt4::undistort`,
//!   `NoDistortion::new`, `NoDistortion::coefficients`, `NoDistortion::valid_region`,
//!   `NoDistortion::is_valid`, `NoDistortion::distort`, `NoDistortion::distort_with_jacobians`,
//!   `NoDistortion::undistort`, `Distortion::coefficients`, `Distortion::valid_region`,
//!   `Distortion::max_valid_radius`, `Distortion::is_valid`, `Distortion::distort`,
//!   `Distortion::distort_with_jacobians`, `Distortion::undistort`, `AnyDistortion::try_new`,
//!   `AnyDistortion::model`, `AnyDistortion::coefficients`, `AnyDistortion::valid_region`,
//!   `AnyDistortion::is_valid`, `AnyDistortion::distort`,
//!   `AnyDistortion::distort_with_jacobians`, `AnyDistortion::undistort`,
//!   `UndistortOptions::default`, `UndistortOptions::new`, `UndistortOptions::from_pixels`,
//!   `UndistortOptions::with_max_iterations`, `LensModel::name`, `LensModel::mrcal_name`,
//!   `LensModel::n_distortion`, `LensModel::can_project_behind_camera`,
//!   `LensModel::n_intrinsics`, `LensModel::from_name`, `LensModel::opencv_with`,
//!   `LensModel::fmt`.
//! - `model` (`camera_all` for every model): `model::normalized`,
//!   `model::normalized_with_jacobian`, `Camera::new`, `Camera::project`,
//!   `Camera::project_with_jacobians`, `Camera::undistort_pixel`, `Camera::unproject`.
//! - `world_projection` (`camera_all`): `Camera::project_world`,
//!   `Camera::project_world_with_jacobians`, `world_projection::pose_from_rvec_tvec`.

use crate::support_total;

use obscura_core::camera::distortion::{
    DEFAULT_MAX_ITERATIONS, Distortion, LensModel, MAX_DISTORTION_COEFFICIENTS, NoDistortion,
    UndistortOptions, ValidRegion,
};
use obscura_core::camera::fov::{
    FieldOfView, angle_between, focal_from_fov, fov_from_focal, one_minus_cos,
    one_minus_cos_over_sq,
};
use obscura_core::camera::model::{normalized, normalized_with_jacobian};
use obscura_core::camera::world_projection::pose_from_rvec_tvec;
use obscura_core::linalg::{Matrix3, Point2, Point3, Vector3, norm};
use obscura_core::math::c;
use obscura_core::{
    AnyDistortion, Camera, Error, FarLimit, KannalaBrandt4, OpenCv4, OpenCv5, OpenCv8, OpenCv12,
    Pinhole, Real, Rigid3, ThinLens,
};
use proptest::prelude::*;
use support_total::*;

#[track_caller]
fn unit<S: Real>(what: &str, v: &Vector3<S>) {
    finite(what, [v.x, v.y, v.z]);
    let n = norm(v).to_f64();
    assert!((n - 1.0).abs() <= 16.0 * eps::<S>(), "{what}: |v| = {n}");
}

fn valid_intrinsics<S: Real>(p: &[S; 5]) -> bool {
    let [fx, fy, cx, cy, s] = *p;
    fx > S::ZERO
        && fx.is_finite()
        && fy > S::ZERO
        && fy.is_finite()
        && cx.is_finite()
        && cy.is_finite()
        && s.is_finite()
}

fn pinhole_all<S: Adv>(
    params: [S; 5],
    k: Matrix3<S>,
    n: Point2<S>,
    px: Point2<S>,
    p: Point3<S>,
    wh: [S; 2],
) {
    let r = Pinhole::try_new(params[0], params[1], params[2], params[3], params[4]);
    allowed("try_new", &r, &[Error::InvalidParameter]);
    assert_eq!(r.is_ok(), valid_intrinsics(&params));
    assert_eq!(Pinhole::try_from_params(params), r);
    let r2 = Pinhole::try_from_matrix(&k);
    allowed(
        "try_from_matrix",
        &r2,
        &[
            Error::NotFinite,
            Error::NotRepresentable,
            Error::InvalidParameter,
        ],
    );
    for cam in [r.ok(), r2.ok()].into_iter().flatten() {
        assert!(valid_intrinsics(&cam.params()));
        let _ = (cam.fx(), cam.fy(), cam.cx(), cam.cy(), cam.skew());
        finite_m("matrix", &cam.matrix());
        let r = cam.try_inverse_matrix();
        allowed("try_inverse_matrix", &r, &[Error::NotFinite]);
        if let Ok(m) = r {
            finite_m("try_inverse_matrix", &m);
        }
        let r = cam.pixel_from_normalized(&n);
        allowed("pixel_from_normalized", &r, &[Error::NotFinite]);
        if let Ok(q) = r {
            finite("pixel_from_normalized", [q.x, q.y]);
        }
        let r = cam.normalized_from_pixel(&px);
        allowed("normalized_from_pixel", &r, &[Error::NotFinite]);
        if let Ok(q) = r {
            finite("normalized_from_pixel", [q.x, q.y]);
        }
        finite_m("d_pixel_d_normalized", &cam.d_pixel_d_normalized());
        let j = cam.d_pixel_d_params(&n);
        if n.x.is_finite() && n.y.is_finite() {
            finite_m("d_pixel_d_params", &j);
        }
        let r = cam.d_normalized_d_pixel();
        allowed("d_normalized_d_pixel", &r, &[Error::NotFinite]);
        if let Ok(m) = r {
            finite_m("d_normalized_d_pixel", &m);
        }
        let r = cam.d_normalized_d_params(&px);
        allowed("d_normalized_d_params", &r, &[Error::NotFinite]);
        if let Ok(m) = r {
            finite_m("d_normalized_d_params", &m);
        }
        let point_finite = all_finite([p.x, p.y, p.z]);
        for (what, r) in [
            ("project", cam.project(&p)),
            ("project_accurate", cam.project_accurate(&p)),
        ] {
            allowed(what, &r, &[Error::NotFinite, Error::BehindCamera]);
            if let Ok(q) = r {
                finite(what, [q.x, q.y]);
            }
            if point_finite && !(p.z > S::ZERO) {
                assert_eq!(r, Err(Error::BehindCamera), "{what}");
            }
            if !point_finite {
                assert_eq!(r, Err(Error::NotFinite), "{what}");
            }
        }
        let r = cam.project_with_jacobian(&p);
        allowed(
            "project_with_jacobian",
            &r,
            &[Error::NotFinite, Error::BehindCamera],
        );
        if let Ok((q, j)) = r {
            finite("project_with_jacobian", [q.x, q.y]);
            finite_m("project_with_jacobian J", &j);
        }
        let r = cam.ray_from_pixel(&px);
        allowed("ray_from_pixel", &r, &[Error::NotFinite]);
        if let Ok(v) = r {
            unit("ray_from_pixel", &v);
            assert!(v.z > S::ZERO);
        }
        let r = cam.field_of_view(wh[0], wh[1]);
        allowed(
            "field_of_view",
            &r,
            &[Error::InvalidParameter, Error::NotFinite],
        );
        if let Ok(f) = r {
            for a in [f.horizontal, f.vertical, f.diagonal] {
                assert!(a.is_finite() && a >= S::ZERO && a <= S::PI, "fov {a:?}");
            }
        }
    }
}

fn fov_all<S: Adv>(focal: S, extent: S, fov: S, a: Vector3<S>, b: Vector3<S>, theta: S) {
    let r = fov_from_focal(focal, extent);
    allowed("fov_from_focal", &r, &[Error::InvalidParameter]);
    if let Ok(v) = r {
        assert!(v.is_finite() && v >= S::ZERO && v <= S::PI);
    }
    let r = focal_from_fov(fov, extent);
    allowed(
        "focal_from_fov",
        &r,
        &[Error::InvalidParameter, Error::NotFinite],
    );
    if let Ok(f) = r {
        assert!(f.is_finite() && f > S::ZERO, "focal {f:?}");
    }
    let r = FieldOfView::try_from_sensor(extent, fov, focal);
    allowed("try_from_sensor", &r, &[Error::InvalidParameter]);
    if let Ok(f) = r {
        for v in [f.horizontal, f.vertical, f.diagonal] {
            assert!(v.is_finite() && v >= S::ZERO && v <= S::PI);
        }
    }
    let r = angle_between(&a, &b);
    allowed("angle_between", &r, &[Error::NotFinite, Error::ZeroVector]);
    if let Ok(v) = r {
        assert!(v.is_finite() && v >= S::ZERO && v <= S::PI);
    }
    let (omc, omcs) = (one_minus_cos(theta), one_minus_cos_over_sq(theta));
    if theta.is_finite() {
        assert!(omc.is_finite() && omc >= S::ZERO && omc <= S::TWO * (S::ONE + S::EPSILON));
        assert!(
            omcs.is_finite()
                && omcs >= S::ZERO
                && omcs <= S::HALF * (S::ONE + c::<S>(4.0) * S::EPSILON)
        );
    }
}

fn thin_lens_all<S: Adv>(f: S, n: S, d: [S; 4]) {
    let r = ThinLens::try_new(f, n);
    allowed("ThinLens::try_new", &r, &[Error::InvalidParameter]);
    let Ok(lens) = r else { return };
    let _ = (lens.focal_length(), lens.f_number());
    assert!(lens.aperture_diameter().is_finite());
    let conj = [Error::InvalidParameter, Error::AtInfinity, Error::NotFinite];
    for (what, r) in [
        ("image_distance", lens.image_distance(d[0])),
        ("object_distance", lens.object_distance(d[0])),
        ("magnification", lens.magnification(d[0])),
        ("circle_of_confusion", lens.circle_of_confusion(d[0], d[1])),
        ("blur_radius_px", lens.blur_radius_px(d[0], d[1], d[2])),
        ("hyperfocal_distance", lens.hyperfocal_distance(d[3])),
    ] {
        allowed(what, &r, &conj);
        if let Ok(v) = r {
            assert!(v.is_finite(), "{what}: {v:?}");
        }
    }
    if let Ok(c) = lens.circle_of_confusion(d[0], d[1]) {
        assert!(c >= S::ZERO);
    }
    let r = lens.depth_of_field(d[1], d[3]);
    allowed(
        "depth_of_field",
        &r,
        &[Error::InvalidParameter, Error::NotFinite],
    );
    if let Ok(dof) = r {
        assert!(
            dof.near.is_finite() && dof.near >= S::ZERO,
            "near {:?}",
            dof.near
        );
        assert!(
            dof.near <= d[1] * (S::ONE + c::<S>(4.0) * S::EPSILON),
            "near beyond focus"
        );
        match dof.far {
            FarLimit::Finite(far) => {
                assert!(far.is_finite() && far >= d[1] * (S::ONE - c::<S>(4.0) * S::EPSILON));
                assert_eq!(dof.far.finite(), Some(far));
                assert!(dof.total().is_some());
            }
            FarLimit::Infinite => assert!(dof.total().is_none() && dof.far.finite().is_none()),
        }
        let _ = dof.contains(d[0]);
    }
}

/// The region of a model: radii non-negative (∞ allowed), none NaN, angle in (0, π].
fn check_region<S: Real>(r: &ValidRegion<S>) {
    assert!(r.max_radius > S::ZERO && !r.max_radius.is_nan(), "{r:?}");
    assert!(
        r.max_distorted_radius >= S::ZERO && !r.max_distorted_radius.is_nan(),
        "{r:?}"
    );
    assert!(
        r.inner_distorted_radius >= S::ZERO && !r.inner_distorted_radius.is_nan(),
        "{r:?}"
    );
    assert!(r.inner_distorted_radius <= r.max_distorted_radius, "{r:?}");
    assert!(r.max_angle > S::ZERO && r.max_angle <= S::PI, "{r:?}");
}

/// The contract of one distortion model at one point and one distorted point.
fn dist_contract<S: Adv + Send, D: Distortion<S, N> + Copy + Send + 'static, const N: usize>(
    d: &D,
    x: Point2<S>,
    xd: Point2<S>,
    options: UndistortOptions<S>,
    behind: bool,
    typical: bool,
) {
    let _ = d.coefficients();
    check_region(&d.valid_region());
    assert_eq!(d.max_valid_radius(), d.valid_region().max_radius);
    let valid = d.is_valid(&x);
    let r = d.distort(&x);
    allowed(
        "distort",
        &r,
        &[Error::NotFinite, Error::OutsideValidRegion],
    );
    if let Ok(q) = r {
        finite("distort", [q.x, q.y]);
        assert!(valid, "distort Ok outside is_valid");
    }
    let r = d.distort_with_jacobians(&x);
    allowed(
        "distort_with_jacobians",
        &r,
        &[Error::NotFinite, Error::OutsideValidRegion],
    );
    if let Ok(j) = r {
        finite("distort_with_jacobians", [j.point.x, j.point.y]);
        finite_m("d_point", &j.d_point);
        finite_m("d_coefficients", &j.d_coefficients);
    }
    let mut errs = vec![
        Error::NotFinite,
        Error::OutsideValidRegion,
        Error::NotConverged,
    ];
    if behind {
        errs.push(Error::BehindCamera);
    }
    for opts in [
        options,
        UndistortOptions::default(),
        options.with_max_iterations(u32::MAX),
    ] {
        let dd = *d;
        let u = guarded("undistort", move || dd.undistort(&xd, &opts));
        allowed("undistort", &u, &errs);
        if let Ok(u) = u {
            finite("undistort", [u.point.x, u.point.y, u.residual]);
            assert!(u.residual >= S::ZERO && u.iterations <= opts.max_iterations);
            assert!(
                d.is_valid(&u.point),
                "undistorted point outside the valid region"
            );
            let back = d.distort(&u.point);
            assert!(back.is_ok(), "distort of an undistorted point: {back:?}");
            if typical && opts.tolerance == S::ZERO {
                // The reported residual is the forward error as computed (next to a pole of a
                // rational model it is at the rounding noise of the evaluation, which is large).
                let b = back.unwrap_or(xd);
                let err = (b.x - xd.x).abs().max((b.y - xd.y).abs()).to_f64();
                let lim = 2.0 * u.residual.to_f64()
                    + 256.0 * eps::<S>() * (1.0 + xd.x.abs().max(xd.y.abs()).to_f64());
                assert!(
                    err <= lim,
                    "round trip error {err:e} > {lim:e} (residual {:e})",
                    u.residual.to_f64()
                );
            }
        }
    }
}

/// Coefficient sets: adversarial, typical lenses (|k| ≤ 0.3), stronger ones, and large.
fn coefficients<S: Adv, const N: usize>() -> BoxedStrategy<([S; N], bool)> {
    let typical = proptest::collection::vec(S::range(-0.3, 0.3), N).prop_map(|v| {
        let mut a = [S::ZERO; N];
        for (d, s) in a.iter_mut().zip(v) {
            *d = s;
        }
        (a, true)
    });
    let tangential_small = typical.clone().prop_map(|(mut a, t)| {
        // Keep p1, p2 (and the thin-prism terms) small, as real lenses have them.
        for (i, x) in a.iter_mut().enumerate() {
            if (2..4).contains(&i) || i >= 8 {
                *x *= c::<S>(0.01);
            }
        }
        (a, t)
    });
    let any = array::<S, N>().prop_map(|a| (a, false));
    let strong = proptest::collection::vec(S::range(-3.0, 3.0), N).prop_map(|v| {
        let mut a = [S::ZERO; N];
        for (d, s) in a.iter_mut().zip(v) {
            *d = s;
        }
        (a, false)
    });
    prop_oneof![3 => any, 2 => tangential_small, 2 => strong].boxed()
}

fn options<S: Adv>() -> BoxedStrategy<UndistortOptions<S>> {
    (0u32..64, S::adv(), any::<bool>())
        .prop_map(|(it, tol, big)| {
            let o = UndistortOptions::new(it, tol.abs()).unwrap_or_default();
            if big {
                o.with_max_iterations(u32::MAX)
            } else {
                o
            }
        })
        .boxed()
}

/// Normalised image points: adversarial, ordinary, or near the unit disc.
fn nimage<S: Adv>() -> BoxedStrategy<Point2<S>> {
    prop_oneof![
        1 => pt2::<S>(),
        2 => (S::range(-1.5, 1.5), S::range(-1.5, 1.5)).prop_map(|(x, y)| Point2::new(x, y)),
    ]
    .boxed()
}

fn pinhole_of<S: Adv>() -> BoxedStrategy<Pinhole<S>> {
    prop_oneof![
        3 => (S::range(50.0, 5000.0), S::range(50.0, 5000.0), S::range(0.0, 4000.0), S::range(0.0, 3000.0), S::range(-2.0, 2.0))
            .prop_map(|(fx, fy, cx, cy, s)| Pinhole::try_new(fx, fy, cx, cy, s).unwrap_or_else(|_| default_pinhole())),
        1 => array::<S, 5>().prop_map(|a| Pinhole::try_from_params(a).unwrap_or_else(|_| default_pinhole())),
    ]
    .boxed()
}

fn default_pinhole<S: Real>() -> Pinhole<S> {
    Pinhole::try_new(c(500.0), c(500.0), c(320.0), c(240.0), S::ZERO)
        .unwrap_or_else(|_| unreachable!())
}

/// The camera pipeline for one model.
#[allow(clippy::too_many_arguments)]
fn camera_all<S: Adv + Send, D: Distortion<S, N> + Copy + Send + 'static, const N: usize>(
    pin: Pinhole<S>,
    d: D,
    p: Point3<S>,
    px: Point2<S>,
    rv: Vector3<S>,
    tv: Vector3<S>,
    behind: bool,
    options: UndistortOptions<S>,
) {
    let cam = Camera::new(pin, d);
    let proj = [
        Error::BehindCamera,
        Error::OutsideValidRegion,
        Error::NotFinite,
    ];
    let r = cam.project(&p);
    allowed("Camera::project", &r, &proj);
    if let Ok(q) = r {
        finite("Camera::project", [q.x, q.y]);
    }
    let pf = all_finite([p.x, p.y, p.z]);
    if pf && !(p.z > S::ZERO) {
        assert_eq!(r, Err(Error::BehindCamera));
    }
    let r = cam.project_with_jacobians(&p);
    allowed("Camera::project_with_jacobians", &r, &proj);
    if let Ok(j) = r {
        finite(
            "pixel",
            [j.pixel.x, j.pixel.y, j.distorted.x, j.distorted.y],
        );
        finite_m("d_point", &j.d_point);
        finite_m("d_pinhole", &j.d_pinhole);
        finite_m("d_distortion", &j.d_distortion);
    }
    let mut und = vec![
        Error::NotFinite,
        Error::OutsideValidRegion,
        Error::NotConverged,
    ];
    if behind {
        und.push(Error::BehindCamera);
    }
    let c2 = cam;
    let u = guarded("undistort_pixel", move || c2.undistort_pixel(&px, &options));
    allowed("Camera::undistort_pixel", &u, &und);
    if let Ok(u) = u {
        finite("undistort_pixel", [u.point.x, u.point.y, u.residual]);
    }
    let c2 = cam;
    let u = guarded("unproject", move || c2.unproject(&px, &options));
    allowed("Camera::unproject", &u, &und);
    if let Ok(v) = u {
        unit("unproject", &v);
        assert!(v.z > S::ZERO);
    }
    for (what, r) in [
        ("normalized", normalized(&p)),
        (
            "normalized_with_jacobian",
            normalized_with_jacobian(&p).map(|x| x.0),
        ),
    ] {
        allowed(what, &r, &[Error::NotFinite, Error::BehindCamera]);
        if let Ok(q) = r {
            finite(what, [q.x, q.y]);
        }
    }
    if let Ok((_, j)) = normalized_with_jacobian(&p) {
        finite_m("normalized_with_jacobian J", &j);
    }
    // World projection.
    let pose = pose_from_rvec_tvec(&rv, &tv);
    allowed("pose_from_rvec_tvec", &pose, &[Error::NotFinite]);
    let finite_pose = all_finite([rv.x, rv.y, rv.z, tv.x, tv.y, tv.z]);
    assert_eq!(pose.is_ok(), finite_pose);
    if let Ok(pose) = pose {
        finite_m("pose rotation", pose.rotation.matrix());
        let r = cam.project_world(&pose, &p);
        allowed("project_world", &r, &proj);
        if let Ok(q) = r {
            finite("project_world", [q.x, q.y]);
        }
    }
    let _ = cam.project_world(&Rigid3::from_rvec_tvec(&rv, &tv), &p);
    let r = cam.project_world_with_jacobians(&rv, &tv, &p);
    allowed("project_world_with_jacobians", &r, &proj);
    if let Ok(j) = r {
        finite("world pixel", [j.pixel.x, j.pixel.y]);
        finite(
            "camera_point",
            [j.camera_point.x, j.camera_point.y, j.camera_point.z],
        );
        for (what, m) in [
            ("d_rvec", &j.d_rvec),
            ("d_tvec", &j.d_tvec),
            ("d_local_rotation", &j.d_local_rotation),
            ("d_world_point", &j.d_world_point),
        ] {
            finite_m(what, m);
        }
        finite_m("d_pinhole", &j.d_pinhole);
        finite_m("d_distortion", &j.d_distortion);
    }
}

fn kb_extras<S: Adv + Send>(
    d: KannalaBrandt4<S>,
    ray: Vector3<S>,
    xd: Point2<S>,
    theta: S,
    opts: UndistortOptions<S>,
) {
    let (tm, tdm) = (d.max_angle(), d.max_distorted_angle());
    assert!(tm > S::ZERO && tm <= S::PI && tdm > S::ZERO && tdm.is_finite());
    if theta >= S::ZERO && theta < tm {
        assert!(d.distorted_angle(theta).is_finite());
    }
    let r = d.undistort_angle(theta, &opts);
    allowed(
        "undistort_angle",
        &r,
        &[
            Error::OutsideValidRegion,
            Error::NotFinite,
            Error::NotConverged,
        ],
    );
    if let Ok(t) = r {
        assert!(t.is_finite() && t >= S::ZERO && t < tm, "θ = {t:?}");
    }
    let errs = [
        Error::NotFinite,
        Error::ZeroVector,
        Error::OutsideValidRegion,
    ];
    let r = d.project_ray(&ray);
    allowed("project_ray", &r, &errs);
    if let Ok(q) = r {
        finite("project_ray", [q.x, q.y]);
    }
    let r = d.project_ray_with_jacobians(&ray);
    allowed("project_ray_with_jacobians", &r, &errs);
    if let Ok(j) = r {
        finite("project_ray_with_jacobians", [j.point.x, j.point.y]);
        finite_m("d_ray", &j.d_ray);
        finite_m("d_coefficients", &j.d_coefficients);
    }
    let ue = [
        Error::NotFinite,
        Error::OutsideValidRegion,
        Error::NotConverged,
    ];
    let dd = d;
    let r = guarded("unproject_ray", move || dd.unproject_ray(&xd));
    allowed("unproject_ray", &r, &ue);
    if let Ok(v) = r {
        unit("unproject_ray", &v);
    }
    let r = guarded("unproject_ray_with", move || {
        dd.unproject_ray_with(&xd, &opts.with_max_iterations(u32::MAX))
    });
    allowed("unproject_ray_with", &r, &ue);
    if let Ok(v) = r {
        unit("unproject_ray_with", &v);
    }
}

fn options_and_models<S: Adv>(it: u32, tol: S, tol_px: S, focal: S, name: String, n: usize) {
    let r = UndistortOptions::new(it, tol);
    allowed("UndistortOptions::new", &r, &[Error::InvalidParameter]);
    assert_eq!(r.is_ok(), tol >= S::ZERO && tol.is_finite());
    if let Ok(o) = r {
        assert_eq!(o.with_max_iterations(7).max_iterations, 7);
    }
    let r = UndistortOptions::from_pixels(tol_px, focal);
    allowed(
        "UndistortOptions::from_pixels",
        &r,
        &[Error::InvalidParameter],
    );
    if let Ok(o) = r {
        assert!(o.tolerance >= S::ZERO && o.tolerance.is_finite());
        assert_eq!(o.max_iterations, DEFAULT_MAX_ITERATIONS);
    }
    assert_eq!(UndistortOptions::<S>::default().tolerance, S::ZERO);
    let r = LensModel::from_name(&name);
    allowed("from_name", &r, &[Error::InvalidParameter]);
    let r = LensModel::opencv_with(n);
    allowed("opencv_with", &r, &[Error::InvalidParameter]);
    for m in LensModel::ALL {
        let _ = (
            m.name(),
            m.mrcal_name(),
            m.can_project_behind_camera(),
            format!("{m}"),
        );
        assert!(m.n_distortion() <= MAX_DISTORTION_COEFFICIENTS);
        assert_eq!(m.n_intrinsics(), m.n_distortion() + 4);
        assert_eq!(LensModel::from_name(m.name()), Ok(m));
    }
}

fn any_distortion<S: Adv + Send>(
    coeffs: Vec<S>,
    model_index: usize,
    x: Point2<S>,
    xd: Point2<S>,
    opts: UndistortOptions<S>,
) {
    let model = LensModel::ALL[model_index % LensModel::ALL.len()];
    let r = AnyDistortion::try_new(model, &coeffs);
    allowed("AnyDistortion::try_new", &r, &[Error::InvalidParameter]);
    if coeffs.len() != model.n_distortion() {
        assert_eq!(r, Err(Error::InvalidParameter));
    }
    let Ok(d) = r else { return };
    assert_eq!(d.model(), model);
    assert_eq!(&d.coefficients()[..], &coeffs[..]);
    check_region(&d.valid_region());
    let _ = d.is_valid(&x);
    let r = d.distort(&x);
    allowed(
        "AnyDistortion::distort",
        &r,
        &[Error::NotFinite, Error::OutsideValidRegion],
    );
    let r = d.distort_with_jacobians(&x);
    allowed(
        "AnyDistortion::distort_with_jacobians",
        &r,
        &[Error::NotFinite, Error::OutsideValidRegion],
    );
    if let Ok(j) = r {
        finite_m("d_coefficients", &j.d_coefficients);
    }
    let u = guarded("AnyDistortion::undistort", move || d.undistort(&xd, &opts));
    allowed(
        "AnyDistortion::undistort",
        &u,
        &[
            Error::NotFinite,
            Error::OutsideValidRegion,
            Error::NotConverged,
            Error::BehindCamera,
        ],
    );
}

macro_rules! opencv_suite {
    ($name:ident, $ty:ident, $n:literal, $s:ty) => {
        #[test]
        fn $name() {
            let mut runner = proptest::test_runner::TestRunner::new(config_div(2));
            let strat = (
                coefficients::<$s, $n>(),
                nimage::<$s>(),
                nimage::<$s>(),
                options::<$s>(),
                pinhole_of::<$s>(),
                camera_point::<$s>(),
                pt2::<$s>(),
                (vec3::<$s>(), vec3::<$s>()),
            );
            runner
                .run(
                    &strat,
                    |((k, typical), x, xd, opts, pin, p, px, (rv, tv))| {
                        let r = $ty::<$s>::try_new(k);
                        allowed(stringify!($ty), &r, &[Error::InvalidParameter]);
                        assert_eq!($ty::<$s>::try_from_slice(&k), r);
                        if let Ok(d) = r {
                            assert_eq!(d.coefficients(), k);
                            let (region, u) = (d.valid_region(), d.max_squared_radius());
                            assert_eq!($ty::<$s>::from_precomputed_region(k, region, u), Ok(d));
                            let mut bad = region;
                            bad.max_radius = <$s>::NAN;
                            assert_eq!(
                                $ty::<$s>::from_precomputed_region(k, bad, u),
                                Err(Error::InvalidParameter)
                            );
                            dist_contract::<$s, _, $n>(&d, x, xd, opts, false, typical);
                            camera_all::<$s, _, $n>(pin, d, p, px, rv, tv, false, opts);
                        }
                        Ok(())
                    },
                )
                .unwrap_or_else(|e| panic!("{e}"));
        }
    };
}

macro_rules! suite {
    ($m:ident, $s:ty) => {
        mod $m {
            use super::*;
            type S = $s;
            proptest! {
                #![proptest_config(config())]

                #[test]
                fn pinhole_all_prop(
                    params in array::<S, 5>(), k in mat3::<S>(), n in nimage::<S>(), px in pt2::<S>(),
                    p in camera_point::<S>(), wh in array::<S, 2>(),
                ) {
                    pinhole_all::<S>(params, k, n, px, p, wh);
                }

                #[test]
                fn fov_all_prop(
                    focal in scalar::<S>(), extent in scalar::<S>(), fov in scalar::<S>(),
                    a in vec3::<S>(), b in vec3::<S>(), theta in scalar::<S>(),
                ) {
                    fov_all::<S>(focal, extent, fov, a, b, theta);
                }

                #[test]
                fn thin_lens_all_prop(f in scalar::<S>(), n in scalar::<S>(), d in array::<S, 4>()) {
                    thin_lens_all::<S>(f, n, d);
                }

                #[test]
                fn options_and_models_prop(
                    it in any::<u32>(), tol in scalar::<S>(), tol_px in scalar::<S>(), focal in scalar::<S>(),
                    name in "[a-zA-Z0-9_]{0,24}", n in any::<usize>(),
                ) {
                    options_and_models::<S>(it, tol, tol_px, focal, name, n);
                }
            }
            proptest! {
                #![proptest_config(config_div(2))]

                #[test]
                fn kannala_brandt(
                    (k, typical) in coefficients::<S, 4>(), x in nimage::<S>(), xd in nimage::<S>(),
                    opts in options::<S>(), ray in vec3::<S>(), theta in scalar::<S>(),
                    pin in pinhole_of::<S>(), p in camera_point::<S>(), px in pt2::<S>(),
                    (rv, tv) in (vec3::<S>(), vec3::<S>()),
                ) {
                    let r = KannalaBrandt4::<S>::try_new(k);
                    allowed("KannalaBrandt4::try_new", &r, &[Error::InvalidParameter]);
                    prop_assert_eq!(KannalaBrandt4::<S>::try_from_slice(&k), r);
                    if let Ok(d) = r {
                        prop_assert_eq!(KannalaBrandt4::<S>::from_precomputed_region(k, d.valid_region()), Ok(d));
                        let mut bad = d.valid_region();
                        bad.max_radius = S::NAN;
                        prop_assert_eq!(
                            KannalaBrandt4::<S>::from_precomputed_region(k, bad),
                            Err(Error::InvalidParameter)
                        );
                        dist_contract::<S, _, 4>(&d, x, xd, opts, true, typical);
                        kb_extras::<S>(d, ray, xd, theta, opts);
                        camera_all::<S, _, 4>(pin, d, p, px, rv, tv, true, opts);
                    }
                }

                #[test]
                fn no_distortion(
                    x in pt2::<S>(), xd in pt2::<S>(), opts in options::<S>(),
                    pin in pinhole_of::<S>(), p in camera_point::<S>(), px in pt2::<S>(),
                    (rv, tv) in (vec3::<S>(), vec3::<S>()),
                ) {
                    let d = NoDistortion::<S>::new();
                    dist_contract::<S, _, 0>(&d, x, xd, opts, false, true);
                    camera_all::<S, _, 0>(pin, d, p, px, rv, tv, false, opts);
                }

                #[test]
                fn any_distortion_prop(
                    coeffs in proptest::collection::vec(scalar::<S>(), 0..14), model in 0usize..6,
                    typical in proptest::collection::vec(S::range(-0.2, 0.2), 12),
                    x in nimage::<S>(), xd in nimage::<S>(), opts in options::<S>(), use_typical in any::<bool>(),
                ) {
                    let m = LensModel::ALL[model];
                    let coeffs = if use_typical { typical[..m.n_distortion()].to_vec() } else { coeffs };
                    any_distortion::<S>(coeffs, model, x, xd, opts);
                }
            }

            opencv_suite!(opencv4, OpenCv4, 4, S);
            opencv_suite!(opencv5, OpenCv5, 5, S);
            opencv_suite!(opencv8, OpenCv8, 8, S);
            opencv_suite!(opencv12, OpenCv12, 12, S);
        }
    };
}

suite!(f32_suite, f32);
suite!(f64_suite, f64);
