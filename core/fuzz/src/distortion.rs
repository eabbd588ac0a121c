//! Target `distortion_f32` / `distortion_f64`: projection and undistortion through a
//! [`Camera`] for every distortion model (OpenCV 4, 5, 8, 12 coefficients and Kannala-Brandt 4).
//!
//! Decoded: the model (one byte), its coefficients (typical lenses with |k| ≤ 0.3 and small
//! tangential/prism terms, strong ones in [−3, 3], or adversarial scalars), the intrinsics
//! (mostly a valid 800 px pinhole, sometimes adversarial: construction errors are fine), a
//! camera-frame point, a pixel (the projection of the point, or any), and the undistortion
//! options (cap 0…255, the default, or `u32::MAX`; tolerance 0 or any accepted value).
//!
//! Contract asserted:
//! - `Camera::project`, `Camera::project_with_jacobians`: only `BehindCamera`,
//!   `OutsideValidRegion`, `NotFinite`; `BehindCamera` for every finite point with Z ≤ 0; `Ok`
//!   values (pixel, distorted point, every Jacobian entry) finite; `Ok` only inside the valid
//!   region.
//! - `Distortion::undistort`, `Camera::undistort_pixel`, `Camera::unproject`: only
//!   `NotFinite`, `OutsideValidRegion`, `NotConverged` (and `BehindCamera` for the fisheye);
//!   `Ok` is finite with residual ≥ 0 and at most the allowed iterations, inside the valid
//!   region, its distortion is `Ok`, the ray is unit length with z > 0; with tolerance 0 the
//!   round trip ‖distort(undistort(x_d)) − x_d‖∞ ≤ 2·residual + 256ε(1 + ‖x_d‖∞) for typical
//!   lenses (as the totality suite `total_camera` asserts).
//! - Termination: libFuzzer's per-input timeout (the run script sets it) catches an
//!   undistortion that does not stop, even with a cap of `u32::MAX`.

use obscura_core::camera::distortion::{Distortion, UndistortOptions};
use obscura_core::linalg::{Point2, Point3};
use obscura_core::{Camera, Error, KannalaBrandt4, OpenCv4, OpenCv5, OpenCv8, OpenCv12, Pinhole};

use crate::{FuzzReal, Input, allowed, finite};

/// Decodes one input and checks the contract for the model it selects.
pub fn run<S: FuzzReal>(data: &[u8]) {
    let mut inp = Input::new(data);
    let model = inp.byte() % 5;
    match model {
        0 => with_coefficients::<S, 4, _>(&mut inp, false, |k| OpenCv4::try_new(k).ok()),
        1 => with_coefficients::<S, 5, _>(&mut inp, false, |k| OpenCv5::try_new(k).ok()),
        2 => with_coefficients::<S, 8, _>(&mut inp, false, |k| OpenCv8::try_new(k).ok()),
        3 => with_coefficients::<S, 12, _>(&mut inp, false, |k| OpenCv12::try_new(k).ok()),
        _ => with_coefficients::<S, 4, _>(&mut inp, true, |k| KannalaBrandt4::try_new(k).ok()),
    }
}

/// Typical, strong or adversarial coefficients; `true` with typical ones.
fn coefficients<S: FuzzReal, const N: usize>(inp: &mut Input<'_>, fisheye: bool) -> ([S; N], bool) {
    let mode = inp.byte() % 4;
    let mut k = [S::ZERO; N];
    for (i, slot) in k.iter_mut().enumerate() {
        *slot = match mode {
            0 | 1 => {
                // Real lenses: small tangential (p1, p2) and thin-prism terms.
                let small = !fisheye && ((2..4).contains(&i) || i >= 8);
                inp.range(
                    if small { -3e-3 } else { -0.3 },
                    if small { 3e-3 } else { 0.3 },
                )
            }
            2 => inp.range(-3.0, 3.0),
            _ => inp.scalar(),
        };
    }
    (k, mode < 2)
}

fn with_coefficients<S: FuzzReal, const N: usize, D>(
    inp: &mut Input<'_>,
    fisheye: bool,
    make: impl FnOnce([S; N]) -> Option<D>,
) where
    D: Distortion<S, N> + Copy,
{
    let (k, typical) = coefficients::<S, N>(inp, fisheye);
    let Some(d) = make(k) else { return };
    let pinhole = if inp.byte() % 8 == 0 {
        let p: [S; 5] = core::array::from_fn(|_| inp.scalar());
        match Pinhole::try_new(p[0], p[1], p[2], p[3], p[4]) {
            Ok(p) => p,
            Err(_) => return,
        }
    } else {
        let c = S::from_f64;
        match Pinhole::try_new(c(800.0), c(790.0), c(640.0), c(480.0), S::ZERO) {
            Ok(p) => p,
            Err(e) => panic!("the reference pinhole is rejected: {e:?}"),
        }
    };
    let cam = Camera::new(pinhole, d);
    let p = Point3::new(
        inp.mostly(-3.0, 3.0),
        inp.mostly(-3.0, 3.0),
        inp.mostly(0.05, 10.0),
    );
    let options = match inp.byte() % 8 {
        0 => UndistortOptions::default().with_max_iterations(u32::MAX),
        1 => UndistortOptions::new(u32::from(inp.byte()), inp.scalar::<S>().abs())
            .unwrap_or_default(),
        2 => UndistortOptions::default().with_max_iterations(u32::from(inp.byte())),
        _ => UndistortOptions::default(),
    };

    let projection_errors = [
        Error::BehindCamera,
        Error::OutsideValidRegion,
        Error::NotFinite,
    ];
    let px = cam.project(&p);
    allowed("Camera::project", &px, &projection_errors);
    let p_finite = p.x.is_finite() && p.y.is_finite() && p.z.is_finite();
    if p_finite && !(p.z > S::ZERO) {
        assert_eq!(
            px,
            Err(Error::BehindCamera),
            "finite point with Z ≤ 0: {p:?}"
        );
    }
    if let Ok(u) = px {
        finite("Camera::project", &[u.x, u.y]);
        let x = Point2::new(p.x / p.z, p.y / p.z);
        assert!(
            d.is_valid(&x),
            "projection Ok outside the valid region: {x:?}"
        );
    }
    let pj = cam.project_with_jacobians(&p);
    allowed("Camera::project_with_jacobians", &pj, &projection_errors);
    if let Ok(j) = &pj {
        finite(
            "pixel",
            &[j.pixel.x, j.pixel.y, j.distorted.x, j.distorted.y],
        );
        finite("d_point", j.d_point.as_slice());
        finite("d_pinhole", j.d_pinhole.as_slice());
        finite("d_distortion", j.d_distortion.as_slice());
    }

    // The pixel to undistort: the projection (round trip) or any.
    let pixel = match (inp.byte() % 4, px) {
        (0, _) | (_, Err(_)) => {
            Point2::new(inp.mostly(-2000.0, 3000.0), inp.mostly(-2000.0, 3000.0))
        }
        (_, Ok(u)) => u,
    };
    let mut undistort_errors = vec![
        Error::NotFinite,
        Error::OutsideValidRegion,
        Error::NotConverged,
    ];
    if fisheye {
        undistort_errors.push(Error::BehindCamera);
    }
    let up = cam.undistort_pixel(&pixel, &options);
    allowed("Camera::undistort_pixel", &up, &undistort_errors);
    if let Ok(u) = up {
        finite("undistort_pixel", &[u.point.x, u.point.y, u.residual]);
        assert!(u.residual >= S::ZERO, "negative residual {u:?}");
        assert!(
            u.iterations <= options.max_iterations,
            "{u:?} with {options:?}"
        );
        assert!(
            d.is_valid(&u.point),
            "undistorted point outside the valid region: {u:?}"
        );
        let back = d.distort(&u.point);
        let Ok(back) = back else {
            panic!("distort of an undistorted point: {back:?} (from {u:?})")
        };
        if typical && options.tolerance == S::ZERO {
            if let Ok(xd) = cam.pinhole.normalized_from_pixel(&pixel) {
                let err = (back.x - xd.x).abs().max((back.y - xd.y).abs()).to_f64();
                let scale = 1.0 + xd.x.abs().max(xd.y.abs()).to_f64();
                let eps = S::EPSILON.to_f64();
                let lim = 2.0 * u.residual.to_f64() + 256.0 * eps * scale;
                assert!(
                    err <= lim,
                    "round trip: |distort(undistort(xd)) - xd| = {err:e} > {lim:e} for xd {xd:?}, {u:?}"
                );
            }
        }
    }
    let ray = cam.unproject(&pixel, &options);
    allowed("Camera::unproject", &ray, &undistort_errors);
    if let Ok(v) = ray {
        finite("unproject", &[v.x, v.y, v.z]);
        let n = (v.x.to_f64().powi(2) + v.y.to_f64().powi(2) + v.z.to_f64().powi(2)).sqrt();
        assert!(
            (n - 1.0).abs() <= 8.0 * S::EPSILON.to_f64(),
            "ray not unit: {v:?}"
        );
        assert!(v.z > S::ZERO, "ray behind the camera: {v:?}");
    }
}
